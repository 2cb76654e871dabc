//! Monaghan's (1994) elliptical drop: a free circular drop of radius 1 m with
//! initial velocity (−100x, +100y) m/s and no gravity stretches into an
//! ellipse whose semi-axes follow an ODE (incompressible, inviscid theory).

use sph_fluid::analytic::EllipticalDrop;
use sph_fluid::kernels::DVec2;
use sph_fluid::{FluidSettings, IntegratorKind, PairLoop, PairPrecision};

#[test]
fn elliptical_drop_semi_axes_match_theory_within_one_percent() {
    drop_matches_theory(PairPrecision::F64, IntegratorKind::Rk4);
}

/// The same drop, with the same tolerance, with the pair loop in `f32`.
#[test]
fn elliptical_drop_matches_theory_with_f32_pairs() {
    drop_matches_theory(PairPrecision::F32, IntegratorKind::Rk4);
}

/// The same drop, with the same tolerance, with the symplectic integrator
/// at the same time-step limits.
#[test]
fn elliptical_drop_matches_theory_with_the_symplectic_integrator() {
    drop_matches_theory(PairPrecision::F64, IntegratorKind::Symplectic);
}

/// The same drop, with the same tolerance, each pair evaluated once.
#[test]
fn elliptical_drop_matches_theory_with_each_pair_once() {
    drop_matches_theory_with(
        PairPrecision::F64,
        IntegratorKind::Rk4,
        PairLoop::EachPairOnce,
    );
}

fn drop_matches_theory(pair_precision: PairPrecision, integrator: IntegratorKind) {
    drop_matches_theory_with(pair_precision, integrator, PairLoop::Gather);
}

fn drop_matches_theory_with(
    pair_precision: PairPrecision,
    integrator: IntegratorKind,
    pair_loop: PairLoop,
) {
    let settings = FluidSettings {
        pair_precision,
        integrator,
        pair_loop,
        dx: 0.04,
        // The drop stretches 2:1, so the particle spacing along y grows to
        // 2 dx. With the paper's h = 1.33 dx that is 1.5 h at t = 0.008 s and the
        // minor axis comes out 6.7% long at dx = 0.04 and 5.6% at 0.02: it is the
        // kernel's sampling, not resolution. h = 1.6 dx keeps it resolved.
        h_over_dx: 1.6,
        c0: 1400.0,
        gravity: DVec2::ZERO,
        ..FluidSettings::default()
    };
    let drop = EllipticalDrop { a0: 100.0 };
    let mass0 = drop
        .solver(settings.clone())
        .unwrap()
        .particles()
        .mass
        .clone();
    let ((err_a, err_b), solver) = drop.run(settings, 0.008).unwrap();
    println!(
        "{pair_precision:?}, {integrator:?}, {pair_loop:?}: t = {:.5} s, {} steps: semi-axis errors a {:.3}%, b {:.3}%",
        solver.clock().time,
        solver.clock().step,
        100.0 * err_a,
        100.0 * err_b
    );
    assert!(
        err_a < 0.01 && err_b < 0.01,
        "semi-axis errors {err_a:.4}, {err_b:.4} exceed 1%"
    );
    // Mass: particle masses are constants of the method, so the total is exact.
    let mut by_id = vec![0.0; mass0.len()];
    for (&id, &m) in solver.particles().id.iter().zip(&solver.particles().mass) {
        by_id[id as usize] = m;
    }
    assert_eq!(by_id, mass0, "particle masses changed");
}
