//! Monaghan's (1994) elliptical drop: a free circular drop of radius 1 m with
//! initial velocity (−100x, +100y) m/s and no gravity stretches into an
//! ellipse whose semi-axes follow an ODE (incompressible, inviscid theory).

mod common;

use sph_fluid::kernels::{DVec2, GridBox};
use sph_fluid::{FluidSettings, Particles, Solver};

const A0: f64 = 100.0;
const T_END: f64 = 0.008;

/// The analytic semi-axes at `t`. The velocity field stays linear,
/// u = (−A x, A y), with `ȧ = −A a`, `ḃ = A b` and
/// `Ȧ = A² (a² − b²)/(a² + b²)` (from requiring the free surface to stay an
/// isobar), integrated here with RK4 at a step far below the solver's.
fn analytic_semi_axes(t_end: f64) -> (f64, f64) {
    let f = |y: [f64; 3]| {
        let [a, b, big_a] = y;
        [
            -big_a * a,
            big_a * b,
            big_a * big_a * (a * a - b * b) / (a * a + b * b),
        ]
    };
    let n = 100_000;
    let dt = t_end / n as f64;
    let mut y = [1.0, 1.0, A0];
    let add =
        |y: [f64; 3], k: [f64; 3], s: f64| [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]];
    for _ in 0..n {
        let k1 = f(y);
        let k2 = f(add(y, k1, 0.5 * dt));
        let k3 = f(add(y, k2, 0.5 * dt));
        let k4 = f(add(y, k3, dt));
        for i in 0..3 {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    (y[0], y[1])
}

/// Semi-axes of a uniformly filled ellipse from its second moments:
/// ⟨x²⟩ = a²/4, ⟨y²⟩ = b²/4. Unlike the extreme particle positions, this does
/// not depend on how far the outermost particles sit inside the surface.
fn moment_semi_axes(pos: &[DVec2]) -> (f64, f64) {
    let n = pos.len() as f64;
    let sx = pos.iter().map(|p| p.x * p.x).sum::<f64>() / n;
    let sy = pos.iter().map(|p| p.y * p.y).sum::<f64>() / n;
    (2.0 * sx.sqrt(), 2.0 * sy.sqrt())
}

#[test]
fn elliptical_drop_semi_axes_match_theory_within_one_percent() {
    let dx = 0.04;
    let settings = FluidSettings {
        dx,
        // The drop stretches 2:1, so the particle spacing along y grows to
        // 2 dx. With the paper's h = 1.33 dx that is 1.5 h at t = 0.008 s and the
        // minor axis comes out 6.9% long (at dx = 0.04 and 0.02 alike: it is the
        // kernel's sampling, not resolution). h = 1.6 dx keeps it resolved.
        h_over_dx: 1.6,
        c0: 1400.0,
        gravity: DVec2::ZERO,
        ..FluidSettings::default()
    };
    let pos = common::disc(1.0, dx);
    let vel = pos
        .iter()
        .map(|p| DVec2::new(-A0 * p.x, A0 * p.y))
        .collect();
    let particles = Particles::uniform(pos, vel, settings.rho0, settings.particle_mass());
    let mass0 = particles.mass.clone();
    let (a_init, b_init) = moment_semi_axes(&particles.pos);
    let bbox = GridBox::new(DVec2::splat(-4.0), DVec2::splat(4.0));
    let mut solver = Solver::new(settings, bbox, particles).unwrap();
    while solver.clock().time < T_END {
        solver.step(&mut ()).unwrap();
    }
    let t = solver.clock().time;
    let (a_exact, b_exact) = analytic_semi_axes(t);
    let (a, b) = moment_semi_axes(&solver.particles().pos);
    let (a, b) = (a / a_init, b / b_init);
    let (err_a, err_b) = ((a - a_exact).abs() / a_exact, (b - b_exact).abs() / b_exact);
    println!(
        "t = {t:.5} s, {} steps: a = {a:.5} (theory {a_exact:.5}, error {:.3}%), b = {b:.5} (theory {b_exact:.5}, error {:.3}%)",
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
