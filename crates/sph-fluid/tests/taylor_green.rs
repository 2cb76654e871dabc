//! The Taylor–Green vortex in a periodic unit box at Re = 100: the kinetic
//! energy of the exact Navier–Stokes solution decays as exp(−16π²νt).

mod common;

use sph_fluid::kernels::{DVec2, GridBox};
use sph_fluid::{FluidSettings, Particles, Shifting, Solver, Tait};
use std::f64::consts::PI;

const U: f64 = 1.0;
const NU: f64 = 0.01; // Re = U L / ν = 100 with L = 1
/// Lind shifting coefficient `A` (D = A h U_max dt, about 0.9 h² a step here).
const SHIFT_A: f64 = 40.0;

/// Least-squares slope of `y` against `x`.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

#[test]
fn taylor_green_energy_decays_at_the_viscous_rate() {
    let side = 50;
    let dx = 1.0 / side as f64;
    let settings = FluidSettings {
        dx,
        rho0: 1.0,
        c0: 10.0 * U,
        nu: NU,
        gravity: DVec2::ZERO,
        // Plain WCSPH (the paper's scheme) decays 3.4× too fast here: the
        // saddle points stretch the particle lattice without bound until it
        // breaks up into noise that the viscosity then dissipates. Shifting
        // keeps the arrangement regular; see docs/validation.md for the
        // figures with and without it.
        shifting: Shifting::Lind { a: SHIFT_A },
        ..FluidSettings::default()
    };
    let pos = common::square(side, dx);
    let k = 2.0 * PI;
    let vel: Vec<DVec2> = pos
        .iter()
        .map(|p| {
            U * DVec2::new(
                -(k * p.x).cos() * (k * p.y).sin(),
                (k * p.x).sin() * (k * p.y).cos(),
            )
        })
        .collect();
    let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
    let mut particles = Particles::uniform(pos, vel, settings.rho0, settings.particle_mass());
    // Start from the exact pressure field, p = −ρU²/4 (cos 2kx + cos 2ky), through Eq. 9.
    for (rho, p) in particles.rho.iter_mut().zip(&particles.pos) {
        let pressure =
            -0.25 * settings.rho0 * U * U * ((2.0 * k * p.x).cos() + (2.0 * k * p.y).cos());
        *rho = eos.density(pressure);
    }
    // Mass from the initial density, so that Σ m/ρ is the box's area.
    for (m, rho) in particles.mass.iter_mut().zip(&particles.rho) {
        *m = rho * dx * dx;
    }
    let bbox = GridBox::new(DVec2::ZERO, DVec2::ONE).with_periodic(true, true);
    let mut solver = Solver::new(settings, bbox, particles).unwrap();

    let (mut ts, mut log_ke) = (vec![0.0], vec![solver.particles().kinetic_energy().ln()]);
    let mut next = 0.05;
    while solver.clock().time < 1.0 {
        solver.step(&mut ()).unwrap();
        if solver.clock().time >= next {
            ts.push(solver.clock().time);
            log_ke.push(solver.particles().kinetic_energy().ln());
            next += 0.05;
        }
    }
    let measured = -slope(&ts, &log_ke);
    let exact = 16.0 * PI * PI * NU;
    let error = (measured - exact).abs() / exact;
    println!(
        "Taylor–Green Re = 100, {side}²: decay rate {measured:.4} vs exact {exact:.4} ({:+.2}%), KE(1)/KE(0) = {:.4} vs {:.4}, {} steps",
        100.0 * (measured - exact) / exact,
        (log_ke.last().unwrap() - log_ke[0]).exp(),
        (-exact * ts.last().unwrap()).exp(),
        solver.clock().step
    );
    assert!(error < 0.10, "decay rate off by {:.1}%", 100.0 * error);
}
