//! The order of convergence of the RK4 integrator, through the coupling's
//! ODE hook and through the fluid particles' own state.

use sph_fluid::kernels::{DVec2, GridBox};
use sph_fluid::{
    Coupling, FluidRates, FluidSettings, HookError, Particles, Solver, Stage, TimeStepLimits,
};

const OMEGA: f64 = 2.0;

/// A damped oscillator `ẍ = −ω² x − 0.3 ẋ` integrated as extra ODE state, and
/// the same force applied along x to every fluid particle.
struct Oscillator {
    y: [f64; 2],
}

impl Coupling for Oscillator {
    fn ode_len(&self) -> usize {
        2
    }
    fn read_ode(&self, y: &mut [f64]) {
        y.copy_from_slice(&self.y);
    }
    fn write_ode(&mut self, _t: f64, y: &[f64]) {
        self.y.copy_from_slice(y);
    }
    fn stage_rates(
        &mut self,
        stage: &Stage<'_>,
        rates: &mut FluidRates,
        ode: &mut [f64],
    ) -> Result<(), HookError> {
        ode[0] = self.y[1];
        ode[1] = -OMEGA * OMEGA * self.y[0] - 0.3 * self.y[1];
        for ((a, x), u) in rates
            .dvel
            .iter_mut()
            .zip(&stage.particles.pos)
            .zip(&stage.particles.vel)
        {
            a.x += -OMEGA * OMEGA * x.x - 0.3 * u.x;
        }
        Ok(())
    }
}

/// The exact damped oscillator from x(0) = 1, ẋ(0) = 0.
fn exact(t: f64) -> f64 {
    let g = 0.15;
    let wd = (OMEGA * OMEGA - g * g).sqrt();
    (-g * t).exp() * ((wd * t).cos() + g / wd * (wd * t).sin())
}

/// Errors at t = 2 of the ODE state and of one fluid particle, for step `dt`.
fn errors(dt: f64) -> (f64, f64) {
    let settings = FluidSettings {
        dx: 0.1,
        gravity: DVec2::ZERO,
        time_step: TimeStepLimits {
            fixed: Some(dt),
            ..TimeStepLimits::default()
        },
        ..FluidSettings::default()
    };
    // Two particles 20 h apart: no SPH interaction, only the coupling's force.
    let pos = vec![DVec2::new(1.0, 0.0), DVec2::new(1.0, 3.0)];
    let particles = Particles::uniform(
        pos,
        vec![DVec2::ZERO; 2],
        settings.rho0,
        settings.particle_mass(),
    );
    let bbox = GridBox::new(DVec2::splat(-5.0), DVec2::splat(5.0));
    let mut solver = Solver::new(settings, bbox, particles).unwrap();
    let mut osc = Oscillator { y: [1.0, 0.0] };
    let steps = (2.0 / dt).round() as usize;
    for _ in 0..steps {
        solver.step(&mut osc).unwrap();
    }
    let t = solver.clock().time;
    let fluid_x =
        solver.particles().pos[solver.particles().id.iter().position(|&i| i == 0).unwrap()].x;
    ((osc.y[0] - exact(t)).abs(), (fluid_x - exact(t)).abs())
}

/// Halving dt divides the error by 2⁴ = 16 for a fourth-order method; the
/// observed order over dt = 0.1, 0.05, 0.025 must lie in [3.8, 4.2].
#[test]
fn rk4_converges_at_fourth_order() {
    let dts = [0.1, 0.05, 0.025];
    let e: Vec<(f64, f64)> = dts.iter().map(|&dt| errors(dt)).collect();
    for k in 0..2 {
        let ode_order = (e[k].0 / e[k + 1].0).log2();
        let fluid_order = (e[k].1 / e[k + 1].1).log2();
        println!(
            "dt {} → {}: ODE order {ode_order:.3}, fluid order {fluid_order:.3}",
            dts[k],
            dts[k + 1]
        );
        assert!(
            (3.8..=4.2).contains(&ode_order),
            "ODE state order {ode_order}"
        );
        assert!(
            (3.8..=4.2).contains(&fluid_order),
            "fluid state order {fluid_order}"
        );
    }
}
