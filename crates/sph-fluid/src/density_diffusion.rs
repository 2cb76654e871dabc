//! δ-SPH density diffusion, an alternative to the paper's Shepard filter:
//! a diffusive term in the continuity equation (Molteni & Colagrossi 2009)
//! that acts only on the density's departure from hydrostatics (Fourtakas et
//! al. 2019), so a column at rest is left alone.

use glam::DVec2;
use sph_kernels::Lane;

/// The hydrostatic density difference `ρ^H_ji = ρ0 [(1 + ρ0 g·r_ji / B)^(1/γ) − 1]`
/// between particle `j` and particle `i` (Fourtakas et al. 2019, Eq. 14), with
/// `r_ji = r_j − r_i` and `g` the gravity vector: the Tait density of the
/// pressure difference `p_j − p_i = ρ0 g·r_ji` of fluid at rest.
#[inline]
pub fn hydrostatic_density_difference(rho0: f64, b: f64, inv_gamma: f64, g_dot_r_ji: f64) -> f64 {
    hydrostatic_density_difference_lanes(rho0, b, inv_gamma, g_dot_r_ji)
}

/// [`hydrostatic_density_difference`] (Fourtakas et al. 2019, Eq. 14) for
/// one pair in `f64` or `f32`, or for several in SIMD lanes: the same
/// operations in the same order.
#[inline(always)]
pub fn hydrostatic_density_difference_lanes<T: Lane>(
    rho0: T,
    b: T,
    inv_gamma: T,
    g_dot_r_ji: T,
) -> T {
    let one = rho0.splat(1.0);
    rho0 * ((one + rho0 * g_dot_r_ji / b).powf(inv_gamma) - one)
}

/// One neighbour's δ-SPH term in `dρ_i/dt` (Molteni & Colagrossi 2009, Eq. 9):
/// `2 δ h c0 ψ_ji (r_ji · ∇_i W_ij) / (r_ij² + η²) · m_j/ρ_j`, with
/// `ψ_ji = ρ_j − ρ_i − ρ^H_ji` the dynamic part of the density difference.
/// In the continuum it is `δ h c0 ∇²ρ`: the density diffuses, damping the
/// acoustic noise that weak compressibility makes.
#[inline]
pub fn density_diffusion_pair(
    delta_h_c0: f64,
    psi_ji: f64,
    r_ij: DVec2,
    r2_plus_eta2: f64,
    grad_w: DVec2,
    volume_j: f64,
) -> f64 {
    density_diffusion_pair_lanes(
        delta_h_c0,
        psi_ji,
        (r_ij.x, r_ij.y),
        r2_plus_eta2,
        (grad_w.x, grad_w.y),
        volume_j,
    )
}

/// [`density_diffusion_pair`] (Molteni & Colagrossi 2009, Eq. 9) for one
/// pair in `f64` or `f32`, or for several in SIMD lanes, with
/// `r_ij = (rx, ry)` and `∇_i W_ij = (gx, gy)`: the same operations in the
/// same order.
#[inline(always)]
pub fn density_diffusion_pair_lanes<T: Lane>(
    delta_h_c0: T,
    psi_ji: T,
    (rx, ry): (T, T),
    r2_plus_eta2: T,
    (gx, gy): (T, T),
    volume_j: T,
) -> T {
    // r_ji · ∇_i W_ij = −r_ij · ∇_i W_ij ≥ 0.
    delta_h_c0.splat(-2.0) * delta_h_c0 * psi_ji * (rx * gx + ry * gy) / r2_plus_eta2 * volume_j
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_denser_neighbour_raises_the_density_and_a_lighter_one_lowers_it() {
        // j to the right of i: r_ij = r_i − r_j points left, and W falls
        // with distance, so ∇_i W_ij = (dW/dr) r_ij/r points right.
        let r_ij = DVec2::new(-0.01, 0.0);
        let grad_w = DVec2::new(3.0, 0.0);
        assert!(density_diffusion_pair(1.0, 2.0, r_ij, 1e-4, grad_w, 1e-4) > 0.0);
        assert!(density_diffusion_pair(1.0, -2.0, r_ij, 1e-4, grad_w, 1e-4) < 0.0);
    }

    #[test]
    fn the_hydrostatic_difference_is_the_tait_density_of_rho_g_dz() {
        // Water, c0 = 20: j 0.1 m below i has p_j − p_i = 0.1 ρ0 g.
        let (rho0, c0, gamma) = (1000.0, 20.0, 7.0);
        let b = c0 * c0 * rho0 / gamma;
        let g_dot_r = -9.81 * -0.1;
        let d = hydrostatic_density_difference(rho0, b, 1.0 / gamma, g_dot_r);
        let exact = rho0 * ((1.0 + rho0 * 0.981 / b).powf(1.0 / gamma) - 1.0);
        assert_relative_eq!(d, exact, max_relative = 1e-14);
        // To first order, Δρ = Δp / c0²; the next order is (1 − 1/γ) Δp/(2B) ≈ 0.7%.
        assert_relative_eq!(d, rho0 * 0.981 / (c0 * c0), max_relative = 0.01);
        assert!(hydrostatic_density_difference(rho0, b, 1.0 / gamma, 0.0).abs() < 1e-15);
    }
}
