//! The 2D Wendland C2 kernel.

use crate::{Kernel, Lane};
use std::f64::consts::PI;

/// Wendland's C2 kernel in 2D with support `2h` (Dehnen & Aly 2012 scaling):
///
/// ```text
/// W(q, h) = α_d (1 − q/2)⁴ (2q + 1),   0 ≤ q ≤ 2,   α_d = 7/(4πh²)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WendlandC2 {
    h: f64,
    inv_h: f64,
    /// `α_d = 7/(4πh²)`.
    alpha_d: f64,
}

impl WendlandC2 {
    /// A Wendland C2 kernel with smoothing length `h > 0`.
    pub fn new(h: f64) -> Self {
        debug_assert!(h > 0.0, "smoothing length must be positive");
        Self {
            h,
            inv_h: 1.0 / h,
            alpha_d: 7.0 / (4.0 * PI * h * h),
        }
    }

    /// `(1 − q/2)⁴ (2q + 1)` for `q < 2`, else 0.
    #[inline]
    pub fn shape(q: f64) -> f64 {
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            let t2 = t * t;
            t2 * t2 * (2.0 * q + 1.0)
        } else {
            0.0
        }
    }

    /// `d(shape)/dq = −5q (1 − q/2)³`.
    #[inline]
    pub fn shape_derivative(q: f64) -> f64 {
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            -5.0 * q * t * t * t
        } else {
            0.0
        }
    }
}

impl Kernel for WendlandC2 {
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

    #[inline(always)]
    fn value_and_derivative_lanes<T: Lane>(&self, r: T) -> (T, T) {
        let c = |x| r.splat(x);
        let q = r * c(self.inv_h);
        // Branch-free: `t` is clamped at 0, so both vanish from q = 2 on.
        let t = (c(1.0) - c(0.5) * q).max(c(0.0));
        let t3 = t * t * t;
        (
            c(self.alpha_d) * t3 * t * (c(2.0) * q + c(1.0)),
            c(self.alpha_d * self.inv_h) * (c(-5.0) * q * t3),
        )
    }
}
