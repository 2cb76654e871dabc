//! The pressure part of the momentum equation, the paper's Eq. 4.

use glam::DVec2;
use sph_kernels::Lane;

/// One neighbour's pressure contribution to `du_i/dt` in Eq. 4:
/// `−m_j (p_i/ρ_i² + p_j/ρ_j² + R_ij f_ij^n) ∇_i W_ij`.
///
/// `p_rho2_i = p_i/ρ_i²`, `p_rho2_j = p_j/ρ_j²`, and `artificial = R_ij f_ij^n`
/// (zero when artificial pressure is off). The bracket is symmetric in `i`
/// and `j` and `∇_i W_ij = −∇_j W_ji`, so the pair forces are equal and
/// opposite and momentum is conserved.
#[inline]
pub fn pressure_pair(
    m_j: f64,
    p_rho2_i: f64,
    p_rho2_j: f64,
    artificial: f64,
    grad_w: DVec2,
) -> DVec2 {
    let (x, y) = pressure_pair_lanes(m_j, p_rho2_i, p_rho2_j, artificial, grad_w.x, grad_w.y);
    DVec2::new(x, y)
}

/// [`pressure_pair`] (Eq. 4) for one pair in `f64` or `f32`, or for several in SIMD lanes,
/// with `∇_i W_ij = (gx, gy)`: the same operations in the same order.
#[inline(always)]
pub fn pressure_pair_lanes<T: Lane>(
    m_j: T,
    p_rho2_i: T,
    p_rho2_j: T,
    artificial: T,
    gx: T,
    gy: T,
) -> (T, T) {
    let k = -m_j * (p_rho2_i + p_rho2_j + artificial);
    (gx * k, gy * k)
}
