//! The continuity equation, the paper's Eq. 3.

use glam::{DVec2, Vec2};

/// One neighbour's contribution to `dρ_i/dt` in Eq. 3:
/// `m_j (u_i − u_j) · ∇_i W_ij`.
#[inline]
pub fn continuity_pair(m_j: f64, u_ij: DVec2, grad_w: DVec2) -> f64 {
    m_j * u_ij.dot(grad_w)
}

/// [`continuity_pair`] (Eq. 3) in `f32`.
#[inline]
pub fn continuity_pair_f32(m_j: f32, u_ij: Vec2, grad_w: Vec2) -> f32 {
    m_j * u_ij.dot(grad_w)
}
