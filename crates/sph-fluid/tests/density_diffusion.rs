//! δ-SPH density diffusion against linear acoustics: a standing sound wave
//! `ρ' = ε cos kx` in a periodic box. With `∂ρ/∂t = −ρ0 ∇·u + D ∇²ρ` and
//! `D = δ h c0`, the mode's amplitude decays at `D k²/2` on top of whatever
//! the scheme itself dissipates.

use sph_fluid::kernels::{DVec2, GridBox};
use sph_fluid::{ArtificialPressure, DensityFilter, FluidSettings, Particles, Solver, Viscosity};
use std::f64::consts::PI;

const NX: usize = 50;
const NY: usize = 8;
const C0: f64 = 10.0;
const EPS: f64 = 1e-3;

/// The decay rate of the mode's amplitude, from a straight-line fit of the
/// log of its energy `A_ρ² + A_u²/c0²` over t ∈ [0, 2] s.
fn decay_rate(filter: DensityFilter) -> f64 {
    let dx = 1.0 / NX as f64;
    let k = 2.0 * PI;
    let settings = FluidSettings {
        dx,
        rho0: 1.0,
        c0: C0,
        nu: 0.0,
        gravity: DVec2::ZERO,
        viscosity: Viscosity::LoShao { eta_over_h: 0.1 },
        artificial_pressure: ArtificialPressure {
            enabled: false,
            ..ArtificialPressure::default()
        },
        density_filter: filter,
        ..FluidSettings::default()
    };
    let pos: Vec<DVec2> = (0..NX * NY)
        .map(|n| DVec2::new((n % NX) as f64 + 0.5, (n / NX) as f64 + 0.5) * dx)
        .collect();
    let mut particles = Particles::uniform(pos, vec![DVec2::ZERO; NX * NY], 1.0, dx * dx);
    for (rho, p) in particles.rho.iter_mut().zip(&particles.pos) {
        *rho = 1.0 + EPS * (k * p.x).cos();
    }
    let bbox = GridBox::new(DVec2::ZERO, DVec2::new(1.0, NY as f64 * dx)).with_periodic(true, true);
    let mut solver = Solver::new(settings, bbox, particles).unwrap();
    let energy = |s: &Solver| {
        let p = s.particles();
        let n = p.len() as f64;
        let (mut a_rho, mut a_u) = (0.0, 0.0);
        for i in 0..p.len() {
            a_rho += 2.0 / n * (p.rho[i] - 1.0) * (k * p.pos[i].x).cos();
            a_u += 2.0 / n * p.vel[i].x * (k * p.pos[i].x).sin();
        }
        a_rho * a_rho + (a_u / C0).powi(2)
    };
    let mut samples = vec![(0.0, energy(&solver).ln())];
    while solver.clock().time < 2.0 {
        solver.step(&mut ()).unwrap();
        samples.push((solver.clock().time, energy(&solver).ln()));
    }
    let n = samples.len() as f64;
    let (st, se) = samples
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, e)| (a + t, b + e));
    let (mt, me) = (st / n, se / n);
    let (num, den) = samples.iter().fold((0.0, 0.0), |(a, b), &(t, e)| {
        (a + (t - mt) * (e - me), b + (t - mt) * (t - mt))
    });
    // The energy decays at twice the amplitude's rate.
    -0.5 * num / den
}

#[test]
fn delta_sph_damps_a_sound_wave_at_the_diffusion_rate() {
    let delta = 0.1;
    let h = 1.33 / NX as f64;
    let k = 2.0 * PI;
    let expected = delta * h * C0 * k * k / 2.0;
    let base = decay_rate(DensityFilter::None);
    let with = decay_rate(DensityFilter::DeltaSph { delta });
    let added = with - base;
    println!(
        "sound wave decay: scheme alone {base:.4}/s, with δ = {delta}: {with:.4}/s; \
         added {added:.4}/s vs D k²/2 = {expected:.4}/s ({:+.1}%)",
        100.0 * (added - expected) / expected
    );
    // The scheme alone (RK4, no viscosity) keeps the wave.
    assert!(base.abs() < 0.1 * expected, "{base}");
    // The SPH Laplacian of cos kx errs by O((k h)²) ≈ 3% at k h = 0.17
    // (measured: 0.1%); the energy fit's ripple at 2ω adds about λ/ω ≈ 1%.
    assert!(
        (added - expected).abs() < 0.03 * expected,
        "added {added} vs {expected}"
    );
}

/// `dρ/dt` of every particle of a water block at rest, `ρ` set to the Tait
/// density of the hydrostatic pressure: at rest the continuity term
/// vanishes, so what is left is the δ-SPH term alone.
#[test]
fn the_hydrostatic_correction_leaves_a_column_at_rest_alone() {
    use sph_fluid::density_diffusion::density_diffusion_pair;
    use sph_fluid::kernels::{CubicSpline, Kernel};
    use sph_fluid::{NeighbourCache, PressureFields, Tait, evaluate_fluid_rates};
    let (dx, depth, width) = (0.01, 0.2, 0.3);
    let delta = 0.1;
    let settings = FluidSettings {
        dx,
        density_filter: DensityFilter::DeltaSph { delta },
        ..FluidSettings::default()
    };
    let (nx, ny) = ((width / dx) as usize, (depth / dx) as usize);
    let pos: Vec<DVec2> = (0..nx * ny)
        .map(|n| DVec2::new((n % nx) as f64 + 0.5, (n / nx) as f64 + 0.5) * dx)
        .collect();
    let (rho0, b, g) = (settings.rho0, settings.tait_b(), -settings.gravity.y);
    let mut particles = Particles::uniform(
        pos.clone(),
        vec![DVec2::ZERO; pos.len()],
        rho0,
        rho0 * dx * dx,
    );
    for (rho, p) in particles.rho.iter_mut().zip(&pos) {
        *rho = rho0 * (1.0 + rho0 * g * (depth - p.y) / b).powf(1.0 / settings.gamma);
    }
    let h = settings.h();
    let bbox = GridBox::new(DVec2::splat(-0.1), DVec2::new(width + 0.1, depth + 0.1));
    let mut cache = NeighbourCache::new(bbox, 2.0 * h, 0.0).unwrap();
    cache.rebuild(&pos).unwrap();
    let mut pressure = PressureFields::default();
    pressure.update(
        &particles,
        &Tait::new(rho0, settings.c0, settings.gamma),
        &settings,
        bbox.min,
    );
    let mut rates = sph_fluid::FluidRates::default();
    evaluate_fluid_rates(
        &settings,
        &particles,
        &pressure,
        cache.list(),
        cache.bbox(),
        &mut rates,
    );
    // The same sum without the hydrostatic correction (Molteni & Colagrossi
    // alone), by brute force: one-sided at the surface and the bottom.
    let kernel = CubicSpline::new(h);
    let uncorrected: Vec<f64> = (0..pos.len())
        .map(|i| {
            (0..pos.len())
                .filter(|&j| j != i)
                .map(|j| {
                    let r_ij = pos[i] - pos[j];
                    let r = r_ij.length();
                    let psi = particles.rho[j] - particles.rho[i];
                    density_diffusion_pair(
                        delta * h * settings.c0,
                        psi,
                        r_ij,
                        r * r + 0.01 * h * h,
                        kernel.gradient(r_ij, r),
                        particles.mass[j] / particles.rho[j],
                    )
                })
                .sum()
        })
        .collect();
    let max_abs = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let (with, without) = (max_abs(&rates.drho), max_abs(&uncorrected));
    println!("hydrostatic block: max |dρ/dt| {with:.3e} corrected, {without:.3e} uncorrected");
    // Uncorrected, the one-sided sums at the surface see only denser water
    // below and push the density up: the column would creep.
    assert!(without > 1.0, "{without}");
    // Corrected, what is left is that ρ^H_ji is taken from the surface's
    // density, not particle i's: a relative error of (1 − 1/γ) ρ0 g (D − y)/B,
    // 2.9% at the bottom (measured 2.8%).
    assert!(with < 0.04 * without, "{with} vs {without}");
}
