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
        }
    }

    /// Checks the numbers, naming the first bad field.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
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
        Ok(())
    }
}
