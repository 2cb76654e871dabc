//! The 1D Wendland quintic of the paper's Eq. 15, used by the boundary force.

/// The 1D Wendland quintic of the paper's Eq. 15 (Monaghan & Kajtar 2009):
///
/// ```text
/// K(q) = w5 (1 + 5/2 q + 2q²)(2 − q)⁵,   0 ≤ q ≤ 2
/// ```
///
/// with `w5 = 1/32` so that `K(0) = 1`, as the paper states. It is a shape
/// factor, not a normalised kernel: it multiplies the repulsive force of
/// Eq. 14 and 17 and is dimensionless.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WendlandQuintic1D {
    h: f64,
    inv_h: f64,
}

impl WendlandQuintic1D {
    /// `w5`, chosen so that `K(0) = 1`.
    pub const W5: f64 = 1.0 / 32.0;

    /// The kernel for smoothing length `h > 0`; its support is `2h`.
    pub fn new(h: f64) -> Self {
        debug_assert!(h > 0.0, "smoothing length must be positive");
        Self { h, inv_h: 1.0 / h }
    }

    /// The smoothing length `h`.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The support radius `2h`.
    pub fn support_radius(&self) -> f64 {
        2.0 * self.h
    }

    /// `K(q)`, Eq. 15, for `q ≥ 0` (zero for `q ≥ 2`).
    #[inline]
    pub fn of_q(q: f64) -> f64 {
        if q < 2.0 {
            let t = 2.0 - q;
            let t2 = t * t;
            Self::W5 * (1.0 + 2.5 * q + 2.0 * q * q) * t2 * t2 * t
        } else {
            0.0
        }
    }

    /// `dK/dq = −7 w5 q (1 + 2q)(2 − q)⁴`, the derivative of Eq. 15, for `q ≥ 0`.
    #[inline]
    pub fn derivative_of_q(q: f64) -> f64 {
        if q < 2.0 {
            let t = 2.0 - q;
            let t2 = t * t;
            -7.0 * Self::W5 * q * (1.0 + 2.0 * q) * t2 * t2
        } else {
            0.0
        }
    }

    /// `K(r/h)` for a distance `r ≥ 0`.
    #[inline]
    pub fn value(&self, r: f64) -> f64 {
        Self::of_q(r * self.inv_h)
    }
}
