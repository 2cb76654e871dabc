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
use crate::hooks::Coupling;
use crate::phase_times::seconds_since;
use crate::rk4::{StepBuffers, stage_arrays};
use crate::solver::Solver;
use crate::stage_update::{self, Sums};
use crate::timestep::TimeStep;
use rayon::prelude::*;
use std::time::Instant;

impl Solver {
    /// One symplectic step: the predictor from the rates at `t`, the
    /// corrector from those at `t + dt/2` (module docs). The step size
    /// comes from the limits evaluated on the first.
    pub(crate) fn symplectic_step(
        &mut self,
        coupling: &mut dyn Coupling,
    ) -> Result<TimeStep, FluidError> {
        let t = self.clock.time;
        let mut b = self.start_step(coupling);

        if let Err(e) = self.evaluate(t, 0, coupling, &mut b.ode_rates) {
            self.buffers = b;
            return Err(e);
        }
        let ts = self.choose_time_step(coupling);
        let (dt, half) = (ts.dt, 0.5 * ts.dt);
        let start = Instant::now();
        // The predictor is RK4's stage update with the node dt/2, keeping
        // no running sums.
        self.accumulate_and_advance(&mut b, 0.0, half, Sums::Skip);
        b.advance_ode(half);
        coupling.write_ode(t + half, &b.ode);
        self.phases.stage_update += seconds_since(start);

        if let Err(e) = self.evaluate(t + half, 1, coupling, &mut b.ode_rates) {
            self.buffers = b;
            return Err(e);
        }
        let start = Instant::now();
        self.finish_symplectic(&mut b, dt);
        b.advance_ode(dt);
        coupling.write_ode(t + dt, &b.ode);
        self.phases.stage_update += seconds_since(start);
        self.buffers = b;
        Ok(ts)
    }

    /// The corrector over every particle, from the midpoint rates; the
    /// accelerations become `previous_accel`, as after an RK4 stage.
    fn finish_symplectic(&mut self, b: &mut StepBuffers, dt: f64) {
        let bbox = *self.neighbours.bbox();
        let rho_min = self.settings.min_density();
        let p = &mut self.particles;
        let (state, start) = stage_arrays(&mut p.pos, &mut p.vel, &mut p.rho, b, &self.rates);
        stage_update::chunks(state, start)
            .for_each(|(s, k)| stage_update::finish_symplectic(&bbox, dt, rho_min, s, k));
        std::mem::swap(&mut self.previous_accel, &mut self.rates.dvel);
        self.prepared = None;
    }
}
