//! Classical fourth-order Runge–Kutta for the fluid and the coupling together
//! (the paper's integrator).

use crate::FluidError;
use crate::fluid_state::FluidState;
use crate::hooks::Coupling;
use crate::integrator::Integrator;
use crate::phase_times::seconds_since;
use crate::stage_pass::StepBuffers;
use crate::stage_update::Sums;
use crate::timestep::TimeStep;
use std::time::Instant;

/// The RK4 stage weights of `k1..k4` in the final combination.
const WEIGHTS: [f64; 4] = [1.0, 2.0, 2.0, 1.0];
/// Where each stage sits in the step, as a fraction of `dt`.
const NODES: [f64; 4] = [0.0, 0.5, 0.5, 1.0];

/// Classical RK4, four evaluations a step.
#[derive(Debug, Clone, Default)]
pub(crate) struct Rk4 {
    buffers: StepBuffers,
}

impl Integrator for Rk4 {
    /// One classical RK4 step: four evaluations at `t`, `t + dt/2` (twice) and
    /// `t + dt`, with `y ← y0 + dt/6 (k1 + 2k2 + 2k3 + k4)` for fluid positions,
    /// velocities, densities and the coupling's ODE state alike.
    ///
    /// The step size comes from the limits evaluated on `k1`.
    fn step(
        &mut self,
        fluid: &mut FluidState,
        coupling: &mut dyn Coupling,
    ) -> Result<TimeStep, FluidError> {
        let t = fluid.clock.time;
        let b = &mut self.buffers;
        fluid.start_step(b, coupling);

        let mut ts = None;
        for stage in 0..4 {
            let dt_guess = ts.map_or(0.0, |s: TimeStep| s.dt);
            let t_stage = t + NODES[stage] * dt_guess;
            fluid.evaluate(t_stage, stage, coupling, &mut b.ode_rates)?;
            if stage == 0 {
                ts = Some(fluid.choose_time_step(coupling));
            }
            let dt = ts.map_or(0.0, |s| s.dt);
            let w = WEIGHTS[stage];
            let start = Instant::now();
            if stage < 3 {
                // Advance to the next stage's state, y0 + a dt k.
                let a = NODES[stage + 1] * dt;
                let sums = if stage == 0 { Sums::Set } else { Sums::Add };
                fluid.advance_stage(b, w, a, sums);
                b.advance_ode(a);
                coupling.write_ode(t + NODES[stage + 1] * dt, &b.ode);
            } else {
                fluid.finish_stage(b, w, dt / 6.0);
            }
            fluid.phases.stage_update += seconds_since(start);
        }
        let dt = ts.map_or(0.0, |s| s.dt);
        for k in 0..b.ode.len() {
            b.ode[k] = b.ode0[k] + dt / 6.0 * b.sum_ode[k];
        }
        coupling.write_ode(t + dt, &b.ode);
        Ok(ts.expect("stage 0 chooses the step"))
    }
}
