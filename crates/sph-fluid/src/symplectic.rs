//! Symplectic position Verlet (Leimkuhler, Reich & Skeel 1996; the
//! `Symplectic` scheme of DualSPHysics), two evaluations a step.
//!
//! Not the paper's integrator (RK4, `rk4.rs`), and never the default: a
//! cheaper choice. Per step it evaluates the rates at the start of the
//! step and at its midpoint:
//!
//! - predictor: `r½ = r0 + dt/2 u0`, `u½ = u0 + dt/2 a0`, `ρ½ = ρ0 + dt/2 dρ0/dt`;
//! - corrector: `u1 = u0 + dt a½`, `r1 = r0 + dt/2 (u0 + u1)`, `ρ1 = ρ0 + dt dρ½/dt`.
//!
//! For positions and velocities this is position Verlet, which is
//! symplectic (no energy drift on a conservative system) and second order.
//! The coupling's ODE state (the rigid bodies) is a generic vector that
//! does not say which entries are positions, so it takes the explicit
//! midpoint step `y1 = y0 + dt f(y½)` with the same two evaluations, also
//! second order. That rule is not symplectic: it multiplies an
//! oscillation's energy by `1 + (ω dt)⁴/4` a step, which at the fluid's
//! step is nothing for a body (a heave at ω = 10 rad/s with dt = 1e-4 s:
//! 2.5e-13 a step, 2.5e-7 over a million steps).

use crate::FluidError;
use crate::fluid_state::FluidState;
use crate::hooks::Coupling;
use crate::integrator::Integrator;
use crate::phase_times::seconds_since;
use crate::stage_pass::StepBuffers;
use crate::stage_update::Sums;
use crate::timestep::TimeStep;
use std::time::Instant;

/// Symplectic position Verlet, two evaluations a step (module docs).
#[derive(Debug, Clone, Default)]
pub(crate) struct Symplectic {
    buffers: StepBuffers,
}

impl Integrator for Symplectic {
    /// One symplectic step: the predictor from the rates at `t`, the
    /// corrector from those at `t + dt/2` (module docs). The step size
    /// comes from the limits evaluated on the first.
    fn step(
        &mut self,
        fluid: &mut FluidState,
        coupling: &mut dyn Coupling,
    ) -> Result<TimeStep, FluidError> {
        let t = fluid.clock.time;
        let b = &mut self.buffers;
        fluid.start_step(b, coupling);

        fluid.evaluate(t, 0, coupling, &mut b.ode_rates)?;
        let ts = fluid.choose_time_step(coupling);
        let (dt, half) = (ts.dt, 0.5 * ts.dt);
        let start = Instant::now();
        // The predictor is RK4's stage update with the node dt/2, keeping
        // no running sums.
        fluid.advance_stage(b, 0.0, half, Sums::Skip);
        b.advance_ode(half);
        coupling.write_ode(t + half, &b.ode);
        fluid.phases.stage_update += seconds_since(start);

        fluid.evaluate(t + half, 1, coupling, &mut b.ode_rates)?;
        let start = Instant::now();
        fluid.finish_symplectic(b, dt);
        b.advance_ode(dt);
        coupling.write_ode(t + dt, &b.ode);
        fluid.phases.stage_update += seconds_since(start);
        Ok(ts)
    }
}
