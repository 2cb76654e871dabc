//! The order of convergence of the integrators (RK4 and symplectic
//! position Verlet), through the coupling's ODE hook and through the fluid
//! particles' own state, and the symplectic one's bounded energy error.

use sph_fluid::kernels::{DVec2, GridBox};
use sph_fluid::{
    Coupling, FluidRates, FluidSettings, HookError, IntegratorKind, Particles, Solver, Stage,
    TimeStepLimits,
};

const OMEGA: f64 = 2.0;

/// A damped oscillator `ẍ = −ω² x − c ẋ` integrated as extra ODE state, and
/// the same force applied along x to every fluid particle.
struct Oscillator {
    y: [f64; 2],
    /// The damping `c`.
    damping: f64,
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
        ode[1] = -OMEGA * OMEGA * self.y[0] - self.damping * self.y[1];
        for ((a, x), u) in rates
            .dvel
            .iter_mut()
            .zip(&stage.particles.pos)
            .zip(&stage.particles.vel)
        {
            a.x += -OMEGA * OMEGA * x.x - self.damping * u.x;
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

/// Two particles 20 h apart, at x = 1 and at rest: no SPH interaction, only
/// the coupling's force, with step `dt` and `integrator`.
fn two_particles(dt: f64, integrator: IntegratorKind) -> Solver {
    let settings = FluidSettings {
        dx: 0.1,
        gravity: DVec2::ZERO,
        integrator,
        time_step: TimeStepLimits {
            fixed: Some(dt),
            ..TimeStepLimits::default()
        },
        ..FluidSettings::default()
    };
    let pos = vec![DVec2::new(1.0, 0.0), DVec2::new(1.0, 3.0)];
    let particles = Particles::uniform(
        pos,
        vec![DVec2::ZERO; 2],
        settings.rho0,
        settings.particle_mass(),
    );
    let bbox = GridBox::new(DVec2::splat(-5.0), DVec2::splat(5.0));
    Solver::new(settings, bbox, particles).unwrap()
}

/// Particle 0's position and velocity along x.
fn first_particle(solver: &Solver) -> (f64, f64) {
    let p = solver.particles();
    let k = p.id.iter().position(|&i| i == 0).unwrap();
    (p.pos[k].x, p.vel[k].x)
}

/// Errors at t = 2 of the ODE state and of one fluid particle, for step `dt`.
fn errors(dt: f64, integrator: IntegratorKind) -> (f64, f64) {
    let mut solver = two_particles(dt, integrator);
    let mut osc = Oscillator {
        y: [1.0, 0.0],
        damping: 0.3,
    };
    let steps = (2.0 / dt).round() as usize;
    for _ in 0..steps {
        solver.step(&mut osc).unwrap();
    }
    let t = solver.clock().time;
    let (fluid_x, _) = first_particle(&solver);
    ((osc.y[0] - exact(t)).abs(), (fluid_x - exact(t)).abs())
}

/// The observed orders over dt = 0.1, 0.05, 0.025 lie within 0.2 of
/// `order`: halving dt divides the error by 2^order, and 0.2 leaves room
/// for the next term of the error at these steps.
fn converges_at(integrator: IntegratorKind, order: f64) {
    let dts = [0.1, 0.05, 0.025];
    let e: Vec<(f64, f64)> = dts.iter().map(|&dt| errors(dt, integrator)).collect();
    let range = order - 0.2..=order + 0.2;
    for k in 0..2 {
        let ode_order = (e[k].0 / e[k + 1].0).log2();
        let fluid_order = (e[k].1 / e[k + 1].1).log2();
        println!(
            "{integrator:?}, dt {} → {}: ODE order {ode_order:.3}, fluid order {fluid_order:.3}",
            dts[k],
            dts[k + 1]
        );
        assert!(range.contains(&ode_order), "ODE state order {ode_order}");
        assert!(
            range.contains(&fluid_order),
            "fluid state order {fluid_order}"
        );
    }
}

#[test]
fn rk4_converges_at_fourth_order() {
    converges_at(IntegratorKind::Rk4, 4.0);
}

/// Position Verlet for the fluid and the explicit midpoint rule for the
/// ODE state: both second order.
#[test]
fn symplectic_converges_at_second_order() {
    converges_at(IntegratorKind::Symplectic, 2.0);
}

/// The undamped oscillator over 200 periods at ω dt = 0.5 (2,513 steps):
/// position Verlet keeps a shadow energy exactly, so the energy error of
/// the fluid particle oscillates (by about (ω dt)²/4 = 6%) without
/// growing. The test asks that the largest error over the last ten periods
/// be within 1% of that over the first ten. The explicit midpoint rule
/// (which the ODE state takes) multiplies the energy by 1 + (ω dt)⁴/4 a
/// step, 10¹⁷ in all here (measured 8.3e16), and RK4 at this step loses
/// 0.26% of it a period (measured: 41% in all).
#[test]
fn symplectic_energy_error_stays_bounded() {
    let dt = 0.5 / OMEGA;
    let period = 2.0 * std::f64::consts::PI / OMEGA;
    let steps_per_period = period / dt;
    let steps = (200.0 * steps_per_period).round() as usize;
    let energy = |x: f64, u: f64| 0.5 * u * u + 0.5 * OMEGA * OMEGA * x * x;
    let e0 = energy(1.0, 0.0);
    let run = |integrator| {
        let mut solver = two_particles(dt, integrator);
        let mut osc = Oscillator {
            y: [1.0, 0.0],
            damping: 0.0,
        };
        let window = (10.0 * steps_per_period) as usize;
        let (mut first, mut last) = (0.0f64, 0.0f64);
        for step in 0..steps {
            solver.step(&mut osc).unwrap();
            let (x, u) = first_particle(&solver);
            let error = (energy(x, u) / e0 - 1.0).abs();
            if step < window {
                first = first.max(error);
            }
            if step >= steps - window {
                last = last.max(error);
            }
        }
        let (x, u) = first_particle(&solver);
        let ode_energy = energy(osc.y[0], osc.y[1]) / e0;
        (first, last, ode_energy, energy(x, u) / e0)
    };
    let (first, last, ode_energy, _) = run(IntegratorKind::Symplectic);
    let (.., rk4_energy) = run(IntegratorKind::Rk4);
    println!(
        "symplectic: largest energy error {first:.4} over the first ten periods, {last:.4} over the last ten; \
         the midpoint ODE state ends at {ode_energy:.3e} of its energy; RK4 at {rk4_energy:.4}"
    );
    assert!(first > 1e-3, "the energy error should be visible: {first}");
    assert!(
        (last - first).abs() <= 0.01 * first,
        "energy error grew from {first} to {last}"
    );
}
