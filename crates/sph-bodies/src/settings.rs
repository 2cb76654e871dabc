//! Settings shared by every wall and body.

use serde::{Deserialize, Serialize};

/// How boundary particles are laid out and how hard they push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BoundarySettings {
    /// `β`, the ratio of the fluid spacing to the solid spacing: boundary
    /// particles sit `dx/β` apart. 2 is the paper's Fig. 2 and a fine default:
    /// a fluid particle then always has several solid particles within its
    /// kernel, so the wall is smooth to it.
    pub beta: f64,
    /// `α` of Eq. 14, m²/s². The paper says only that it depends on the
    /// largest fluid velocity; Monaghan & Kajtar (2009) use about `g D` for a
    /// tank of depth `D`, which lets the wall hold the hydrostatic pressure at
    /// the bottom with a gap of about `dx/β` ([`BoundarySettings::for_depth`]).
    pub alpha: f64,
    /// Whether `Pressure` walls take part in the Shepard filter (Eq. 7–8)
    /// with the density of their extrapolated pressure, as they do in the
    /// fluid's Eq. 3–4. Off by default (the paper's filter sums over the
    /// fluid only). Without them a fluid particle next to a wall averages
    /// only the lighter water above it, which lowers its density; the water
    /// then settles onto the floor (docs/waves.md, "The mean level").
    pub pressure_walls_in_filter: bool,
    /// The smoothing length of Eq. 15's repulsion kernel `K`, over `dx`.
    /// `None` (the default) is the fluid's `h`, as the paper writes Eq. 14.
    /// A fluid run at a wider kernel than the paper's (Wendland C2 at
    /// `h = 2 dx`, for the waves) can keep the paper's `1.33` here, so the
    /// walls and bodies push over the range their `α` was chosen for. At
    /// most the fluid's `h_over_dx`: the neighbour search reaches no further.
    pub repulsion_h_over_dx: Option<f64>,
}

impl Default for BoundarySettings {
    fn default() -> Self {
        Self::for_depth(1.0, 9.81)
    }
}

impl BoundarySettings {
    /// `β = 2` and `α = g D` for water of depth `D`.
    pub fn for_depth(depth: f64, g: f64) -> Self {
        Self {
            beta: 2.0,
            alpha: g * depth,
            pressure_walls_in_filter: false,
            repulsion_h_over_dx: None,
        }
    }

    /// Checks the numbers, naming the first bad field. `fluid_h_over_dx`
    /// bounds [`BoundarySettings::repulsion_h_over_dx`].
    pub fn validate(&self, fluid_h_over_dx: f64) -> Result<(), (&'static str, String)> {
        if !(self.beta.is_finite() && self.beta >= 1.0) {
            return Err((
                "beta",
                format!("must be finite and at least 1, got {}", self.beta),
            ));
        }
        if !(self.alpha.is_finite() && self.alpha > 0.0) {
            return Err((
                "alpha",
                format!("must be finite and positive, got {}", self.alpha),
            ));
        }
        if let Some(r) = self.repulsion_h_over_dx
            && !(r.is_finite() && r > 0.0 && r <= fluid_h_over_dx)
        {
            return Err((
                "repulsion_h_over_dx",
                format!(
                    "must be positive and at most the fluid's h_over_dx ({fluid_h_over_dx}), got {r}"
                ),
            ));
        }
        Ok(())
    }

    /// The smoothing length of Eq. 15's `K` for a fluid of spacing `dx`
    /// and smoothing length `h`.
    pub fn repulsion_h(&self, dx: f64, h: f64) -> f64 {
        self.repulsion_h_over_dx.map_or(h, |r| r * dx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_repulsion_kernel_defaults_to_the_fluids_h() {
        let s = BoundarySettings::default();
        assert_eq!(s.repulsion_h(0.01, 0.02), 0.02);
        let s = BoundarySettings {
            repulsion_h_over_dx: Some(1.33),
            ..s
        };
        approx::assert_relative_eq!(s.repulsion_h(0.01, 0.02), 0.0133, max_relative = 1e-12);
    }

    #[test]
    fn a_repulsion_kernel_wider_than_the_fluids_is_refused() {
        let s = BoundarySettings {
            repulsion_h_over_dx: Some(2.5),
            ..BoundarySettings::default()
        };
        assert!(s.validate(2.5).is_ok());
        let (field, reason) = s.validate(2.0).unwrap_err();
        assert_eq!(field, "repulsion_h_over_dx");
        assert!(reason.contains("at most"), "{reason}");
        let s = BoundarySettings {
            repulsion_h_over_dx: Some(0.0),
            ..s
        };
        assert!(s.validate(2.0).is_err());
    }
}
