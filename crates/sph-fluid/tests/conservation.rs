//! Conservation and determinism of the fluid solver.

mod common;

use sph_fluid::kernels::{DVec2, GridBox};
use sph_fluid::{FluidSettings, PairPrecision, Particles, Solver};

/// A jittered 24 × 24 block with random velocities of order 1 m/s.
fn random_block(settings: &FluidSettings) -> Particles {
    let dx = settings.dx;
    let pos: Vec<DVec2> = sph_fluid::analytic::square_lattice(24, dx)
        .into_iter()
        .enumerate()
        .map(|(k, p)| {
            p + 0.2 * dx * DVec2::new(common::noise(2 * k as u64), common::noise(2 * k as u64 + 1))
        })
        .collect();
    let vel = (0..pos.len())
        .map(|k| {
            DVec2::new(
                common::noise(1000 + 2 * k as u64),
                common::noise(1001 + 2 * k as u64),
            )
        })
        .collect();
    Particles::uniform(pos, vel, settings.rho0, settings.particle_mass())
}

fn settings() -> FluidSettings {
    FluidSettings {
        dx: 0.01,
        c0: 20.0,
        nu: 1.0e-4,
        gravity: DVec2::ZERO,
        ..FluidSettings::default()
    }
}

/// With no gravity and no boundaries every pair force is equal and opposite
/// (Eq. 4's bracket is symmetric and ∇_i W_ij = −∇_j W_ji; Lo–Shao is
/// symmetric too), so Σ m u is constant up to rounding. The bound is
/// 1e-12 of Σ m|u|: about 100 steps × 4 stages of sums of ~600 terms, each
/// rounded at 1e-16 relative, stays well inside it, while any asymmetric
/// term (a one-sided kernel, a missing reaction) would show at 1e-3 or more.
#[test]
fn linear_momentum_is_conserved_to_rounding() {
    momentum_drift_is_below(settings(), 1e-12);
}

/// The same with the pair loop in `f32` ([`PairPrecision::F32`]): a pair's
/// two forces are then equal and opposite only to `f32` rounding (each
/// evaluated in its own order, about 1e-7 of a term), and these residues
/// add up with random signs: measured 2e-10 of Σ m|u| after the 100 steps.
/// 1e-8 leaves a factor 50 for other seeds and CPUs and still catches any
/// asymmetric term, which shows at 1e-3.
#[test]
fn linear_momentum_is_conserved_to_single_precision_with_f32_pairs() {
    let s = FluidSettings {
        pair_precision: PairPrecision::F32,
        ..settings()
    };
    momentum_drift_is_below(s, 1e-8);
}

fn momentum_drift_is_below(settings: FluidSettings, bound: f64) {
    let particles = random_block(&settings);
    let scale: f64 = particles
        .mass
        .iter()
        .zip(&particles.vel)
        .map(|(m, u)| m * u.length())
        .sum();
    let p0 = particles.momentum();
    let bbox = GridBox::new(DVec2::splat(-1.0), DVec2::splat(1.5));
    let mut solver = Solver::new(settings, bbox, particles).unwrap();
    for _ in 0..100 {
        solver.step(&mut ()).unwrap();
    }
    let drift = (solver.particles().momentum() - p0).length();
    println!(
        "momentum drift {drift:.3e} of Σm|u| = {scale:.3e} ({:.2e} relative)",
        drift / scale
    );
    assert!(
        drift < bound * scale,
        "momentum drifted by {drift:e} (scale {scale:e})"
    );
    let mass: f64 = solver.particles().total_mass();
    assert_eq!(
        mass,
        settings_mass(),
        "mass is carried by particles and never changes"
    );
}

fn settings_mass() -> f64 {
    let s = settings();
    random_block(&s).total_mass()
}

fn run_with_threads(threads: usize) -> Particles {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let settings = settings();
        let particles = random_block(&settings);
        let l = 24.0 * settings.dx;
        let bbox = GridBox::new(DVec2::ZERO, DVec2::splat(l)).with_periodic(true, true);
        let mut solver = Solver::new(settings, bbox, particles).unwrap();
        // 45 steps: two Shepard filters, several neighbour rebuilds and re-sorts.
        for _ in 0..45 {
            solver.step(&mut ()).unwrap();
        }
        assert!(
            solver.neighbour_builds() > 2,
            "the test should exercise rebuilds"
        );
        solver.particles().clone()
    })
}

/// Every loop is a gather and every reduction is a max, so one and two
/// threads give the same bits.
#[test]
fn results_are_identical_for_one_and_two_threads() {
    let one = run_with_threads(1);
    let two = run_with_threads(2);
    assert!(one == two, "1-thread and 2-thread runs differ");
}
