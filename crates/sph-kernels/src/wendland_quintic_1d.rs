//! The 1D Wendland quintic of the paper's Eq. 15, used by the boundary force.

use crate::Lane;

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
        Self::of_q_lanes(q)
    }

    /// [`WendlandQuintic1D::of_q`] for one `q` or for several in SIMD lanes
    /// ([`Lane`]): the same operations in the same order, so that each lane
    /// has the scalar bits. Zero where `2 − q` is not positive.
    #[inline(always)]
    pub fn of_q_lanes<T: Lane>(q: T) -> T {
        let c = |x| q.splat(x);
        let t = c(2.0) - q;
        let t2 = t * t;
        let k = c(Self::W5) * (c(1.0) + c(2.5) * q + c(2.0) * q * q) * t2 * t2 * t;
        t.positive_or_zero(k)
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
        self.value_lanes(r)
    }

    /// [`WendlandQuintic1D::value`] for one distance or for several in SIMD
    /// lanes, with each lane the scalar bits.
    #[inline(always)]
    pub fn value_lanes<T: Lane>(&self, r: T) -> T {
        Self::of_q_lanes(r * r.splat(self.inv_h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. 15 as it was written before the lanes, with its branch.
    fn branchy(q: f64) -> f64 {
        if q < 2.0 {
            let t = 2.0 - q;
            let t2 = t * t;
            WendlandQuintic1D::W5 * (1.0 + 2.5 * q + 2.0 * q * q) * t2 * t2 * t
        } else {
            0.0
        }
    }

    /// The one formula gives the branchy one's bits at every `q`, the
    /// support's edge and beyond included.
    #[test]
    fn the_lanes_formula_gives_the_branchy_bits() {
        let k = WendlandQuintic1D::new(0.013);
        let rs: Vec<f64> = (0..=2000).map(|n| n as f64 * 1.5e-5).collect();
        for &r in &rs {
            let q = r * (1.0 / 0.013);
            assert_eq!(k.value(r).to_bits(), branchy(q).to_bits(), "r = {r}");
        }
        assert_eq!(WendlandQuintic1D::of_q(2.0).to_bits(), 0.0f64.to_bits());
    }

    /// Four AVX2 lanes give the scalar bits lane by lane, over the same `r`
    /// as above.
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[cfg_attr(
        not(host_avx2),
        ignore = "this CPU has no AVX2: the AVX2 lanes cannot run here"
    )]
    fn four_lanes_give_the_scalar_bits() {
        assert!(
            std::arch::is_x86_feature_detected!("avx2"),
            "built on a CPU with AVX2, run on one without"
        );
        let k = WendlandQuintic1D::new(0.013);
        let rs: Vec<f64> = (0..=2000).map(|n| n as f64 * 1.5e-5).collect();
        for four in rs.chunks_exact(4) {
            let r = [four[0], four[1], four[2], four[3]];
            // SAFETY: the CPU was checked for AVX2 above.
            let lanes = k.value_lanes(unsafe { crate::F64x4::from_array(r) });
            for (got, r) in lanes.to_array().into_iter().zip(r) {
                assert_eq!(got.to_bits(), k.value(r).to_bits());
            }
        }
    }
}
