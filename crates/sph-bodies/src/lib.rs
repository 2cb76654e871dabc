//! # sph-bodies
//!
//! Walls and rigid bodies made of boundary particles (paper Section 3,
//! Eq. 11–18): the Monaghan–Kajtar repulsive force (Eq. 14), the paper's
//! modified force (Eq. 17–18), forces and torques on bodies (Eq. 13) and
//! rigid-body motion with 1 or 3 degrees of freedom (Eq. 11–12).
//!
//! It stands on [`sph_fluid`] and couples to it through the fluid's hooks.

pub use sph_fluid as fluid;
