//! Boundary particles: one array per field.

use glam::DVec2;

/// The solid particles of every wall and body, one array per field. Each
/// body owns a contiguous range (see `RigidBody::particles`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BoundaryParticles {
    /// Positions, m.
    pub pos: Vec<DVec2>,
    /// Velocities (of the body at the particle), m/s.
    pub vel: Vec<DVec2>,
    /// Position relative to the body's centre of gravity in the body's
    /// reference orientation (angle 0), m.
    pub local: Vec<DVec2>,
    /// Index of the owning body.
    pub body: Vec<u32>,
    /// Interaction mass `m_b`, kg/m (see `docs/bodies.md`).
    pub mass: Vec<f64>,
}

impl BoundaryParticles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}

/// `R(θ) v`.
#[inline]
pub fn rotate(v: DVec2, angle: f64) -> DVec2 {
    DVec2::from_angle(angle).rotate(v)
}
