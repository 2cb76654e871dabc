//! The Taylor–Green vortex in a periodic unit box at Re = 100: the kinetic
//! energy of the exact Navier–Stokes solution decays as exp(−16π²νt).

use sph_fluid::analytic::TaylorGreen;
use sph_fluid::kernels::DVec2;
use sph_fluid::{FluidSettings, Shifting};

const U: f64 = 1.0;
const NU: f64 = 0.01; // Re = U L / ν = 100 with L = 1
/// Lind shifting coefficient `A` (D = A h U_max dt, about 0.9 h² a step here).
const SHIFT_A: f64 = 40.0;

#[test]
fn taylor_green_energy_decays_at_the_viscous_rate() {
    let settings = FluidSettings {
        rho0: 1.0,
        c0: 10.0 * U,
        nu: NU,
        gravity: DVec2::ZERO,
        // Plain WCSPH (the paper's scheme) decays 3.4× too fast here: the
        // saddle points stretch the particle lattice without bound until it
        // breaks up into noise that the viscosity then dissipates. Shifting
        // keeps the arrangement regular; see docs/validation.md for the
        // figures with and without it.
        shifting: Shifting::Lind {
            a: SHIFT_A,
            max_shift_over_dx: None,
        },
        ..FluidSettings::default()
    };
    let tg = TaylorGreen { u: U, side: 50 };
    let (measured, steps) = tg.measured_decay_rate(settings, 1.0).unwrap();
    let exact = TaylorGreen::exact_decay_rate(NU);
    let error = (measured - exact).abs() / exact;
    println!(
        "Taylor–Green Re = 100, 50²: decay rate {measured:.4} vs exact {exact:.4} ({:+.2}%), {steps} steps",
        100.0 * (measured - exact) / exact
    );
    assert!(error < 0.10, "decay rate off by {:.1}%", 100.0 * error);
}
