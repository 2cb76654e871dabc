//! # sph-fluid
//!
//! The paper's weakly compressible SPH fluid (Section 2, Eq. 3–10):
//!
//! | piece | where |
//! |---|---|
//! | continuity, Eq. 3 | [`continuity::continuity_pair`] |
//! | momentum, Eq. 4 | [`momentum::pressure_pair`] |
//! | one pair's Eq. 3 and Eq. 4, and δ-SPH, assembled once for every loop | [`fluid_pair::fluid_pair`] |
//! | artificial pressure (Monaghan 2000) | [`artificial_pressure`] |
//! | Tait equation of state, Eq. 9 | [`Tait`] |
//! | Lo & Shao viscosity, Eq. 10 | [`viscosity::LoShao`] |
//! | Shepard filter, Eq. 7–8 | [`shepard::shepard_sums`], [`shepard::ShepardSum`] |
//! | RK4 (the paper's), or symplectic position Verlet | [`Solver::step`], [`IntegratorKind`] |
//!
//! It stands on [`sph_kernels`] and names no crate above it; boundaries,
//! bodies and sponges take part through the [`Coupling`] trait.

pub mod analytic;
pub mod artificial_pressure;
mod composite;
pub mod continuity;
pub mod density_diffusion;
mod eos;
mod error;
pub mod fluid_pair;
mod fluid_state;
mod hooks;
mod integrator;
mod lanes_f32;
mod loop_plan;
pub mod momentum;
mod neighbour_lanes;
mod neighbours;
mod pair_data;
mod particles;
mod phase_times;
mod prepare;
mod rates;
#[cfg(target_arch = "x86_64")]
mod rates_avx2;
#[cfg(target_arch = "x86_64")]
mod rates_avx512;
mod rates_f32;
mod rates_pair_once;
mod rk4;
mod settings;
pub mod shepard;
pub mod shifting;
mod solver;
mod stage_pass;
mod stage_update;
mod symplectic;
mod timestep;
pub mod viscosity;

pub use composite::Composite;
pub use eos::Tait;
pub use error::{FluidError, HookError};
pub use fluid_state::Clock;
pub use hooks::{Coupling, Stage};
pub use loop_plan::{LoopKind, LoopPlan, Simd};
pub use neighbours::NeighbourCache;
pub use pair_data::{FluidRates, PressureFields};
pub use particles::Particles;
pub use phase_times::PhaseTimes;
pub use rates::evaluate_fluid_rates;
pub use settings::{
    ArtificialPressure, DensityFilter, FluidSettings, IntegratorKind, PairLoop, PairPrecision,
    Shifting, TimeStepLimits, Viscosity,
};
pub use solver::Solver;
pub use timestep::{TimeStep, stable_time_step};

pub use sph_kernels as kernels;
