//! Walls as dummy particles that carry the fluid's pressure (Adami, Hu &
//! Adams 2012), the `Pressure` force law: not the paper's, an alternative
//! for fixed walls where the repulsive law damps the flow along them.
//!
//! A repulsive wall (Eq. 14) is not in the fluid's pressure sum, so a fluid
//! particle within `2h` of it sees only the fluid side of its kernel: the
//! tangential pressure gradient that drives the flow along the wall comes
//! out at about half its value there (for a linear pressure field the
//! missing half of the kernel's second moment is exactly half). The dummy
//! particles fill the missing half with a pressure extrapolated from the
//! fluid, so the sums of Eq. 3 and Eq. 4 see a whole kernel (docs/waves.md,
//! "Where the height goes").

use glam::DVec2;

/// The sums of Adami et al. (2012) Eq. 27 over a wall particle's fluid
/// neighbours `f`: `Σ p_f W_wf`, `Σ ρ_f r_wf W_wf` and `Σ W_wf`, with
/// `r_wf = r_w − r_f`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PressureSums {
    p_w: f64,
    rho_r_w: DVec2,
    w: f64,
}

impl PressureSums {
    /// Adds fluid neighbour `f`.
    #[inline]
    pub fn add(&mut self, p_f: f64, rho_f: f64, r_wf: DVec2, w: f64) {
        self.p_w += p_f * w;
        self.rho_r_w += r_wf * (rho_f * w);
        self.w += w;
    }

    /// Adami et al. (2012) Eq. 27, the wall particle's pressure
    /// `p_w = (Σ p_f W_wf + (g − a_w)·Σ ρ_f r_wf W_wf) / Σ W_wf`, with
    /// `g − a_w = body_force` (gravity less the wall's acceleration). Zero
    /// for a wall particle with no fluid near it, and never negative: a wall
    /// does not pull the fluid onto itself.
    pub fn pressure(&self, body_force: DVec2) -> f64 {
        if self.w > 0.0 {
            ((self.p_w + body_force.dot(self.rho_r_w)) / self.w).max(0.0)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A hydrostatic column extrapolates to the hydrostatic pressure at the
    /// wall: `p(y) = ρ g (d − y)` sampled at fluid points above a wall point
    /// at `y = 0` gives `ρ g d` whatever the weights.
    #[test]
    fn a_hydrostatic_column_extrapolates_exactly() {
        let (rho, g, d) = (1000.0, 9.81, 0.5);
        let wall = DVec2::new(0.3, 0.0);
        let mut sums = PressureSums::default();
        for (k, y) in [0.01, 0.02, 0.03, 0.015].into_iter().enumerate() {
            let f = DVec2::new(0.3 + 0.004 * k as f64, y);
            let w = 1.0 / (1.0 + k as f64);
            sums.add(rho * g * (d - y), rho, wall - f, w);
        }
        assert_relative_eq!(
            sums.pressure(DVec2::new(0.0, -g)),
            rho * g * d,
            max_relative = 1e-12
        );
    }

    #[test]
    fn no_fluid_and_suction_give_zero() {
        assert_eq!(
            PressureSums::default().pressure(DVec2::new(0.0, -9.81)),
            0.0
        );
        let mut sums = PressureSums::default();
        sums.add(-500.0, 1000.0, DVec2::ZERO, 1.0);
        assert_eq!(sums.pressure(DVec2::ZERO), 0.0);
    }
}
