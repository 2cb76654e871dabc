//! # sph-fluid
//!
//! The paper's weakly compressible SPH fluid (Section 2, Eq. 3–10): particle
//! state, continuity, momentum with artificial pressure, the Tait equation of
//! state, Lo & Shao viscosity, the Shepard filter and RK4 time integration.
//!
//! It stands on [`sph_kernels`] for the kernels and the neighbour search, and
//! names no crate above it; the upper crates reach in through hooks.

pub use sph_kernels as kernels;
