//! The continuity equation, the paper's Eq. 3.

use glam::DVec2;
use sph_kernels::Lane;

/// One neighbour's contribution to `dρ_i/dt` in Eq. 3:
/// `m_j (u_i − u_j) · ∇_i W_ij`.
#[inline]
pub fn continuity_pair(m_j: f64, u_ij: DVec2, grad_w: DVec2) -> f64 {
    continuity_pair_lanes(m_j, u_ij.x, u_ij.y, grad_w.x, grad_w.y)
}

/// [`continuity_pair`] (Eq. 3) for one pair in `f64` or `f32`, or for several in SIMD lanes,
/// with `u_ij = (ux, uy)` and `∇_i W_ij = (gx, gy)`.
#[inline(always)]
pub fn continuity_pair_lanes<T: Lane>(m_j: T, ux: T, uy: T, gx: T, gy: T) -> T {
    m_j * (ux * gx + uy * gy)
}
