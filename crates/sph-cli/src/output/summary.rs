//! `summary.json`: what the run did and how fast.

use serde::{Deserialize, Serialize};

/// The run's totals.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    /// Case name.
    pub case: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Rate evaluations (four per RK4 step).
    pub evaluations: u64,
    /// Simulated time reached, s.
    pub simulated_time: f64,
    /// Wall-clock seconds of the time loop.
    pub wall_seconds: f64,
    /// Fluid particle-evaluations per wall second.
    pub particle_evaluations_per_second: f64,
    /// Neighbour-list builds in this invocation (a list with a skin serves
    /// the steps until some particle has moved half the skin; moving water
    /// rebuilds more often than water at rest).
    #[serde(default)]
    pub neighbour_builds: u64,
    /// Snapshots written.
    pub snapshots: usize,
    /// Threads used.
    pub threads: usize,
    /// `completed`, `interrupted` or `failed`.
    pub exit_state: String,
    /// The error, when failed.
    pub error: Option<String>,
}
