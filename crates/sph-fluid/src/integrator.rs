//! Time integrators as types behind one trait: each owns its buffers and
//! advances the fluid's state through the state's own methods (an
//! evaluation, the time-step choice, the stage passes).

use crate::FluidError;
use crate::fluid_state::FluidState;
use crate::hooks::Coupling;
use crate::timestep::TimeStep;

/// One time step of the fluid and the coupling's ODE state together.
pub(crate) trait Integrator: Send + Sync + std::fmt::Debug {
    /// Advances `fluid` and `coupling` by one step whose size the integrator
    /// chooses from the first evaluation, and returns it. The clock's time
    /// and step count are the caller's to advance; an evaluation counts
    /// itself. On error the state is that of the failed step.
    fn step(
        &mut self,
        fluid: &mut FluidState,
        coupling: &mut dyn Coupling,
    ) -> Result<TimeStep, FluidError>;
}
