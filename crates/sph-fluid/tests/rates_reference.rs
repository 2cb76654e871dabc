//! The lane pair loop against a brute-force sum over all pairs, written
//! straight from Eq. 3, Eq. 4, Eq. 10, Monaghan's artificial pressure and
//! the δ-SPH term with the per-pair functions: same physics, different
//! order of summation, no neighbour list and no lanes. Agreement to
//! rounding (1e-9 of the largest term) shows the gather, the padding, the
//! minimum image and the support cut-off are right.

use sph_fluid::artificial_pressure::{artificial_pressure_coefficient, artificial_pressure_factor};
use sph_fluid::continuity::continuity_pair;
use sph_fluid::density_diffusion::{density_diffusion_pair, hydrostatic_density_difference};
use sph_fluid::kernels::{CubicSpline, DVec2, GridBox, Kernel, KernelKind, WendlandC2};
use sph_fluid::momentum::pressure_pair;
use sph_fluid::viscosity::{ArtificialViscosity, LoShao, ViscousPair, ViscousTerm};
use sph_fluid::{
    ArtificialPressure, DensityFilter, FluidRates, FluidSettings, NeighbourCache, PairPrecision,
    Particles, PressureFields, Tait, Viscosity, evaluate_fluid_rates,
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

/// Σ_j over every other particle, directly: the rates and, per particle,
/// the sums of the terms' magnitudes (the scale of their rounding errors).
struct Reference {
    dvel: Vec<DVec2>,
    drho: Vec<f64>,
    dvel_abs: Vec<f64>,
    drho_abs: Vec<f64>,
}

fn brute_force<K: Kernel, V: ViscousTerm>(
    settings: &FluidSettings,
    kernel: K,
    visc: V,
    particles: &Particles,
    bbox: &GridBox,
) -> Reference {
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
    let (mut dvel_abs, mut drho_abs) = (vec![0.0; n], vec![0.0; n]);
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
            let continuity = continuity_pair(m_j, u_ij, grad_w);
            drho[i] += continuity;
            drho_abs[i] += continuity.abs();
            if delta_h_c0 > 0.0 {
                let rho_h = hydrostatic_density_difference(
                    settings.rho0,
                    settings.tait_b(),
                    1.0 / settings.gamma,
                    -settings.gravity.dot(r_ij),
                );
                let diffusion = density_diffusion_pair(
                    delta_h_c0,
                    rho_j - rho_i - rho_h,
                    r_ij,
                    r * r + 0.01 * settings.h().powi(2),
                    grad_w,
                    m_j / rho_j,
                );
                drho[i] += diffusion;
                drho_abs[i] += diffusion.abs();
            }
            let r_art = artificial_pressure_coefficient(p[i], rho_i, ap)
                + artificial_pressure_coefficient(p[j], rho_j, ap);
            let artificial = if ap.enabled {
                r_art * artificial_pressure_factor(kernel.value(r), inv_w_dx, ap.n)
            } else {
                0.0
            };
            let pressure = pressure_pair(
                m_j,
                p[i] / (rho_i * rho_i),
                p[j] / (rho_j * rho_j),
                artificial,
                grad_w,
            );
            let viscous = visc.pair(&ViscousPair {
                m_j,
                rho_i,
                rho_j,
                r_ij,
                r2: r * r,
                u_ij,
                grad_w,
            });
            dvel[i] += pressure + viscous;
            dvel_abs[i] += pressure.length() + viscous.length();
        }
    }
    Reference {
        dvel,
        drho,
        dvel_abs,
        drho_abs,
    }
}

fn lanes(settings: &FluidSettings, particles: &Particles, bbox: &GridBox) -> FluidRates {
    let h = settings.h();
    let mut cache =
        NeighbourCache::new(*bbox, 2.0 * h, settings.neighbour_skin_over_h * h).unwrap();
    cache.rebuild(&particles.pos).unwrap();
    let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
    let mut pressure = PressureFields::default();
    pressure.update(particles, &eos, settings, bbox.min);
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

/// How close the pair loop must come to the brute-force sum.
#[derive(Clone, Copy)]
enum Tolerance {
    /// A fraction of the largest value of each rate over all particles.
    OfLargest(f64),
    /// A fraction of each particle's sum of its terms' magnitudes.
    OfTerms(f64),
}

fn assert_agree(settings: &FluidSettings, periodic: bool, tolerance: Tolerance) {
    let (particles, bbox) = scene(settings, periodic);
    let h = settings.h();
    let reference = match (settings.kernel, settings.viscosity) {
        (KernelKind::CubicSpline, visc) => {
            with_viscosity(settings, CubicSpline::new(h), visc, &particles, &bbox)
        }
        (KernelKind::WendlandC2, visc) => {
            with_viscosity(settings, WendlandC2::new(h), visc, &particles, &bbox)
        }
    };
    let rates = lanes(settings, &particles, &bbox);
    let a_scale = reference
        .dvel
        .iter()
        .map(|a| a.length())
        .fold(0.0, f64::max);
    let r_scale = reference.drho.iter().map(|d| d.abs()).fold(0.0, f64::max);
    assert!(a_scale > 0.0 && r_scale > 0.0);
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..particles.len() {
        let (da, dr) = (
            (rates.dvel[i] - reference.dvel[i]).length(),
            (rates.drho[i] - reference.drho[i]).abs(),
        );
        let (allowed_a, allowed_r, scale_a, scale_r) = match tolerance {
            Tolerance::OfLargest(t) => (t * a_scale, t * r_scale, a_scale, r_scale),
            Tolerance::OfTerms(t) => (
                t * reference.dvel_abs[i],
                t * reference.drho_abs[i],
                reference.dvel_abs[i],
                reference.drho_abs[i],
            ),
        };
        worst = (worst.0.max(da / scale_a), worst.1.max(dr / scale_r));
        assert!(
            da <= allowed_a && dr <= allowed_r,
            "particle {i} (periodic {periodic}): dv/dt {} vs {}, dρ/dt {} vs {}",
            rates.dvel[i],
            reference.dvel[i],
            rates.drho[i],
            reference.drho[i]
        );
    }
    eprintln!(
        "{:?} periodic {periodic}: worst relative error {worst:?}",
        settings.pair_precision
    );
}

fn with_viscosity<K: Kernel>(
    settings: &FluidSettings,
    kernel: K,
    viscosity: Viscosity,
    particles: &Particles,
    bbox: &GridBox,
) -> Reference {
    let h = settings.h();
    match viscosity {
        Viscosity::LoShao { eta_over_h } => brute_force(
            settings,
            kernel,
            LoShao::new(settings.nu, eta_over_h, h),
            particles,
            bbox,
        ),
        Viscosity::Artificial { alpha } => brute_force(
            settings,
            kernel,
            ArtificialViscosity::new(alpha, settings.c0, h),
            particles,
            bbox,
        ),
    }
}

/// Rounding of sums of ~20 terms in another order: 1e-9 of the largest
/// value is a thousand times the expected difference and a millionth of
/// any one missing or doubled neighbour.
const F64_TOLERANCE: Tolerance = Tolerance::OfLargest(1e-9);

/// In `f32` each term carries the rounding of its inputs and of some twenty
/// operations, 6e-8 each, and the rounded positions change `r_ij` by up to
/// 1.5e-8 m (the ulp at 0.2 m) in 1e-2 m; ∇W changes about three times as
/// fast as `r`, so each term is good to a few 1e-6 of itself (measured: at
/// most 1.8e-6 of the sum of magnitudes for dv/dt). δ-SPH's `ψ_ji = ρ_j −
/// ρ_i − ρ^H_ji` is a difference of densities near 1000 kg/m³, each rounded
/// to 3e-5 kg/m³, a few 1e-5 of ψ itself (measured: 1.1e-5 for dρ/dt). 3e-5
/// of each particle's sum of its terms' magnitudes holds both; one missing
/// or doubled neighbour is several per cent of that sum.
const F32_TOLERANCE: Tolerance = Tolerance::OfTerms(3e-5);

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
        assert_agree(&settings(), periodic, F64_TOLERANCE);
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
        assert_agree(&s, periodic, F64_TOLERANCE);
    }
}

#[test]
fn lane_loop_matches_brute_force_with_wendland_c2() {
    let s = FluidSettings {
        kernel: KernelKind::WendlandC2,
        ..settings()
    };
    assert_agree(&s, false, F64_TOLERANCE);
}

/// The single-precision loop, with every kernel, viscosity, exponent,
/// density filter and periodicity it dispatches on.
#[test]
fn f32_lane_loop_matches_brute_force_to_single_precision() {
    for kernel in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
        for (viscosity, density_filter) in [
            (Viscosity::default(), DensityFilter::default()),
            (
                Viscosity::Artificial { alpha: 0.05 },
                DensityFilter::DeltaSph { delta: 0.1 },
            ),
        ] {
            for n in [4, 3] {
                let base = settings();
                let s = FluidSettings {
                    kernel,
                    viscosity,
                    density_filter,
                    artificial_pressure: ArtificialPressure {
                        n,
                        ..base.artificial_pressure
                    },
                    pair_precision: PairPrecision::F32,
                    ..base
                };
                for periodic in [false, true] {
                    assert_agree(&s, periodic, F32_TOLERANCE);
                }
            }
        }
    }
}
