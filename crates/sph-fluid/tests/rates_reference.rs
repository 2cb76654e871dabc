//! The lane pair loop against a brute-force sum over all pairs, written
//! straight from Eq. 3, Eq. 4, Eq. 10, Monaghan's artificial pressure and
//! the δ-SPH term with the per-pair functions: same physics, different
//! order of summation, no neighbour list and no lanes. Agreement to
//! rounding (1e-9 of the largest term) shows the gather, the padding, the
//! minimum image and the support cut-off are right.

use sph_fluid::artificial_pressure::{artificial_pressure_coefficient, artificial_pressure_factor};
use sph_fluid::continuity::continuity_pair;
use sph_fluid::density_diffusion::{density_diffusion_pair, hydrostatic_density_difference};
use sph_fluid::kernels::{CubicSpline, DVec2, GridBox, Kernel};
use sph_fluid::momentum::pressure_pair;
use sph_fluid::viscosity::{ArtificialViscosity, LoShao, ViscousPair, ViscousTerm};
use sph_fluid::{
    DensityFilter, FluidRates, FluidSettings, NeighbourCache, Particles, PressureFields, Tait,
    Viscosity, evaluate_fluid_rates,
};

/// A jittered 20 × 14 block with a velocity and density field, so that
/// neighbour counts vary and no lane count is a multiple of eight.
fn scene(settings: &FluidSettings, periodic: bool) -> (Particles, GridBox) {
    let (nx, ny) = (20usize, 14usize);
    let dx = settings.dx;
    let mut seed = 12345u64;
    let mut rand = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let pos: Vec<DVec2> = (0..nx * ny)
        .map(|k| {
            let base = DVec2::new((k % nx) as f64 + 0.5, (k / nx) as f64 + 0.5);
            (base + DVec2::new(0.3 * rand(), 0.3 * rand())) * dx
        })
        .collect();
    let vel = pos
        .iter()
        .map(|p| DVec2::new((p.y * 37.0).sin(), 0.5 * (p.x * 23.0).cos()))
        .collect();
    let mut particles = Particles::uniform(pos, vel, settings.rho0, settings.particle_mass());
    for (rho, p) in particles.rho.iter_mut().zip(&particles.pos) {
        *rho *= 1.0 + 0.01 * (p.x * 51.0).sin() - 0.004 * (p.y * 17.0).cos();
    }
    let bbox = GridBox::new(DVec2::ZERO, DVec2::new(nx as f64, ny as f64) * dx)
        .with_periodic(periodic, periodic);
    (particles, bbox)
}

/// Σ_j over every other particle, directly.
fn brute_force<V: ViscousTerm>(
    settings: &FluidSettings,
    visc: V,
    particles: &Particles,
    bbox: &GridBox,
) -> (Vec<DVec2>, Vec<f64>) {
    let kernel = CubicSpline::new(settings.h());
    let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
    let ap = &settings.artificial_pressure;
    let n = particles.len();
    let p: Vec<f64> = particles.rho.iter().map(|&r| eos.pressure(r)).collect();
    let inv_w_dx = 1.0 / kernel.value(settings.dx);
    let delta_h_c0 = match settings.density_filter {
        DensityFilter::DeltaSph { delta } => delta * settings.h() * settings.c0,
        _ => 0.0,
    };
    let (mut dvel, mut drho) = (vec![settings.gravity; n], vec![0.0; n]);
    for i in 0..n {
        for j in 0..n {
            let r_ij = bbox.min_image(particles.pos[i] - particles.pos[j]);
            let r = r_ij.length();
            if i == j || r >= kernel.support_radius() {
                continue;
            }
            let grad_w = kernel.gradient(r_ij, r);
            let u_ij = particles.vel[i] - particles.vel[j];
            let (rho_i, rho_j, m_j) = (particles.rho[i], particles.rho[j], particles.mass[j]);
            drho[i] += continuity_pair(m_j, u_ij, grad_w);
            if delta_h_c0 > 0.0 {
                let rho_h = hydrostatic_density_difference(
                    settings.rho0,
                    settings.tait_b(),
                    1.0 / settings.gamma,
                    -settings.gravity.dot(r_ij),
                );
                drho[i] += density_diffusion_pair(
                    delta_h_c0,
                    rho_j - rho_i - rho_h,
                    r_ij,
                    r * r + 0.01 * settings.h().powi(2),
                    grad_w,
                    m_j / rho_j,
                );
            }
            let r_art = artificial_pressure_coefficient(p[i], rho_i, ap)
                + artificial_pressure_coefficient(p[j], rho_j, ap);
            let artificial = if ap.enabled {
                r_art * artificial_pressure_factor(kernel.value(r), inv_w_dx, ap.n)
            } else {
                0.0
            };
            dvel[i] += pressure_pair(
                m_j,
                p[i] / (rho_i * rho_i),
                p[j] / (rho_j * rho_j),
                artificial,
                grad_w,
            );
            dvel[i] += visc.pair(&ViscousPair {
                m_j,
                rho_i,
                rho_j,
                r_ij,
                r2: r * r,
                u_ij,
                grad_w,
            });
        }
    }
    (dvel, drho)
}

fn lanes(settings: &FluidSettings, particles: &Particles, bbox: &GridBox) -> FluidRates {
    let h = settings.h();
    let mut cache =
        NeighbourCache::new(*bbox, 2.0 * h, settings.neighbour_skin_over_h * h).unwrap();
    cache.rebuild(&particles.pos).unwrap();
    let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
    let mut pressure = PressureFields::default();
    pressure.update(particles, &eos, settings);
    let mut rates = FluidRates::default();
    evaluate_fluid_rates(
        settings,
        particles,
        &pressure,
        cache.list(),
        bbox,
        &mut rates,
    );
    rates
}

fn assert_agree(settings: &FluidSettings, periodic: bool) {
    let (particles, bbox) = scene(settings, periodic);
    let h = settings.h();
    let reference = match settings.viscosity {
        Viscosity::LoShao { eta_over_h } => brute_force(
            settings,
            LoShao::new(settings.nu, eta_over_h, h),
            &particles,
            &bbox,
        ),
        Viscosity::Artificial { alpha } => brute_force(
            settings,
            ArtificialViscosity::new(alpha, settings.c0, h),
            &particles,
            &bbox,
        ),
    };
    let rates = lanes(settings, &particles, &bbox);
    // Rounding of sums of ~20 terms in another order: 1e-9 of the largest
    // value is a thousand times the expected difference and a millionth of
    // any one missing or doubled neighbour.
    let a_scale = reference.0.iter().map(|a| a.length()).fold(0.0, f64::max);
    let r_scale = reference.1.iter().map(|d| d.abs()).fold(0.0, f64::max);
    assert!(a_scale > 0.0 && r_scale > 0.0);
    for i in 0..particles.len() {
        let (da, dr) = (
            (rates.dvel[i] - reference.0[i]).length(),
            (rates.drho[i] - reference.1[i]).abs(),
        );
        assert!(
            da <= 1e-9 * a_scale && dr <= 1e-9 * r_scale,
            "particle {i} (periodic {periodic}): dv/dt {} vs {}, dρ/dt {} vs {}",
            rates.dvel[i],
            reference.0[i],
            rates.drho[i],
            reference.1[i]
        );
    }
}

fn settings() -> FluidSettings {
    FluidSettings {
        dx: 0.01,
        c0: 20.0,
        nu: 1e-3,
        ..FluidSettings::default()
    }
}

#[test]
fn lane_loop_matches_brute_force_with_the_papers_terms() {
    for periodic in [false, true] {
        assert_agree(&settings(), periodic);
    }
}

#[test]
fn lane_loop_matches_brute_force_with_delta_sph_and_artificial_viscosity() {
    let s = FluidSettings {
        density_filter: DensityFilter::DeltaSph { delta: 0.1 },
        viscosity: Viscosity::Artificial { alpha: 0.05 },
        ..settings()
    };
    for periodic in [false, true] {
        assert_agree(&s, periodic);
    }
}
