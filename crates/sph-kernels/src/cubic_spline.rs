//! The 2D cubic B-spline kernel of the paper's Eq. 6.

use crate::{Kernel, Lane};
use std::f64::consts::PI;

/// The cubic spline of Monaghan & Lattanzio (1985), the paper's Eq. 6:
///
/// ```text
/// W(q, h) = α_d · { 1 − 3/2 q² + 3/4 q³   0 ≤ q < 1
///                 { 1/4 (2 − q)³           1 ≤ q < 2
///                 { 0                      q ≥ 2
/// ```
///
/// with `q = r/h` and `α_d = 10/(7πh²)` in 2D. The support is `2h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicSpline {
    h: f64,
    inv_h: f64,
    /// `α_d = 10/(7πh²)`.
    alpha_d: f64,
}

impl CubicSpline {
    /// A cubic spline with smoothing length `h > 0`.
    pub fn new(h: f64) -> Self {
        debug_assert!(h > 0.0, "smoothing length must be positive");
        Self {
            h,
            inv_h: 1.0 / h,
            alpha_d: 10.0 / (7.0 * PI * h * h),
        }
    }

    /// The bracket of Eq. 6 as a function of `q` (without `α_d`).
    #[inline]
    pub fn shape(q: f64) -> f64 {
        if q < 1.0 {
            1.0 - 1.5 * q * q + 0.75 * q * q * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            0.25 * t * t * t
        } else {
            0.0
        }
    }

    /// `d(shape)/dq`.
    #[inline]
    pub fn shape_derivative(q: f64) -> f64 {
        if q < 1.0 {
            -3.0 * q + 2.25 * q * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            -0.75 * t * t
        } else {
            0.0
        }
    }
}

impl Kernel for CubicSpline {
    #[inline]
    fn h(&self) -> f64 {
        self.h
    }

    #[inline]
    fn support_radius(&self) -> f64 {
        2.0 * self.h
    }

    #[inline]
    fn value(&self, r: f64) -> f64 {
        self.alpha_d * Self::shape(r * self.inv_h)
    }

    #[inline]
    fn derivative(&self, r: f64) -> f64 {
        self.alpha_d * self.inv_h * Self::shape_derivative(r * self.inv_h)
    }

    /// Eq. 6 in the branch-free form `α_d [(2 − q)₊³/4 − (1 − q)₊³]`, with
    /// `x₊ = max(x, 0)`: the same polynomial on each piece (equal to
    /// rounding), and exactly zero from `q = 2` on, so a loop over
    /// neighbours needs no cut-off test and vectorises.
    #[inline(always)]
    fn value_and_derivative_lanes<T: Lane>(&self, r: T) -> (T, T) {
        let c = |x| r.splat(x);
        let q = r * c(self.inv_h);
        let t = (c(2.0) - q).max(c(0.0));
        let s = (c(1.0) - q).max(c(0.0));
        let w = c(0.25) * t * t * t - s * s * s;
        let dw = c(3.0) * s * s - c(0.75) * t * t;
        // `α_d / h` is one constant, as `α_d * inv_h * dw` groups it.
        (c(self.alpha_d) * w, c(self.alpha_d * self.inv_h) * dw)
    }
}
