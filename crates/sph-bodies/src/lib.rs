//! # sph-bodies
//!
//! Walls and rigid bodies made of boundary particles (paper Section 3,
//! Eq. 11–18):
//!
//! | piece | where |
//! |---|---|
//! | Monaghan–Kajtar repulsion, Eq. 14 | [`force_law::repulsion_eq14`] |
//! | 1D Wendland quintic, Eq. 15 | [`sph_fluid::kernels::WendlandQuintic1D`] |
//! | modified force, Eq. 17–18 | [`force_law::Modified`], [`force_law::inertial_term_eq17`] |
//! | Eq. 17 with the current `a_i`, solved for exactly | [`force_law::consistent_acceleration`] (`inertia.rs`) |
//! | walls with the fluid's pressure (Adami et al. 2012, not the paper's) | [`wall_pressure`] |
//! | `α` of a floating body left without one | [`alpha_rule::hull_alpha`] |
//! | the force-law trait | [`force_law::BoundaryForce`] ([`force_law::Unmodified`], [`force_law::Modified`]) |
//! | one solid–fluid pair's terms, four pairs to an AVX2 register | `solid_pair_terms.rs` |
//! | force and torque on a body, Eq. 13 | [`Bodies`] (`stage_rates`) |
//! | rigid-body motion, Eq. 11–12 | [`RigidBody::accelerations`] |
//! | springs and dampers on a body's sway, heave, roll | [`restoring::Restoring`] |
//! | pressure on a body (Section 4.2) | [`gauge::pressure_at`] |
//! | a hull floating in still water, every law | [`still_float::StillFloat`] |
//! | wedge entry momentum theory (von Kármán, Wagner) | [`wedge_entry`] |
//!
//! [`Bodies`] implements the fluid's [`sph_fluid::Coupling`], so walls, bodies
//! and fluid advance together in the same RK4 stages.

pub mod alpha_rule;
mod bodies;
mod body;
mod boundary;
mod error;
pub mod force_law;
pub mod gauge;
mod geometry;
mod inertia;
pub mod restoring;
pub mod scenes;
mod settings;
mod solid_neighbours;
mod solid_pair_terms;
pub mod still_float;
#[cfg(test)]
mod test_noise;
pub mod wall_pressure;
pub mod wedge_entry;

pub use bodies::{Bodies, BodySpec, Surface};
pub use body::{AccelerationField, BodyState, Dof, Motion, RigidBody, SinusoidalMotion};
pub use boundary::{BoundaryParticles, rotate};
pub use error::BodyError;
pub use force_law::ForceLaw;
pub use geometry::{Shape, lattice_in_box, offset_polygon, polyline_points};
pub use restoring::{Restoring, SpringDamper};
pub use settings::BoundarySettings;

pub use sph_fluid as fluid;
