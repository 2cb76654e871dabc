//! Errors of the fluid solver.

use glam::DVec2;
use sph_kernels::NeighbourError;
use thiserror::Error;

/// What a coupling hook may fail with.
pub type HookError = Box<dyn std::error::Error + Send + Sync>;

/// What can go wrong in the fluid solver. Blow-ups name the step, the time,
/// the particle (by its stable id) and where it was.
#[derive(Debug, Error)]
pub enum FluidError {
    /// A setting is out of range.
    #[error("invalid fluid setting `{field}`: {reason}")]
    InvalidSetting {
        /// The setting's path, e.g. `time_step.cfl`.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },

    /// The particle arrays do not fit together.
    #[error("inconsistent particle arrays: {0}")]
    Inconsistent(String),

    /// A particle left the search box along a bounded axis.
    #[error(
        "step {step}, t = {time:.6} s: particle {id} left the domain at ({x:.6}, {y:.6}) m",
        x = position.x, y = position.y
    )]
    LeftDomain {
        /// The step being taken.
        step: u64,
        /// Simulated time at the start of that step.
        time: f64,
        /// Stable particle id.
        id: u32,
        /// Where it was.
        position: DVec2,
    },

    /// A particle's state became NaN or infinite.
    #[error(
        "step {step}, t = {time:.6} s: particle {id} has a {field} \
         (position ({x}, {y}) m); the run has blown up, try a smaller time step, a larger c0 \
         or, for a droplet torn off the flow, a density floor (fluid.density_floor, docs/fluid.md)",
        x = position.x, y = position.y
    )]
    NonFinite {
        /// The step being taken.
        step: u64,
        /// Simulated time at the start of that step.
        time: f64,
        /// Stable particle id.
        id: u32,
        /// What is wrong: a non-finite position, velocity or density, or a
        /// non-positive density.
        field: &'static str,
        /// Its position (possibly non-finite itself).
        position: DVec2,
    },

    /// The neighbour search rejected its input for another reason.
    #[error("neighbour search: {0}")]
    Neighbour(#[from] NeighbourError),

    /// A coupling hook (boundaries, bodies, sponge) failed.
    #[error("step {step}, t = {time:.6} s: {source}")]
    Hook {
        /// The step being taken.
        step: u64,
        /// Simulated time at the start of that step.
        time: f64,
        /// What the hook said.
        source: HookError,
    },
}
