//! Four `f64` in one AVX2 register: [`super::Lane`] for the pair loop's
//! AVX2 build, as [`super::F64x8`] is for its AVX-512 build.

use super::Lane;
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, MulAssign, Neg, Sub};

/// Four `f64` in one AVX register.
///
/// A value exists only on a CPU with AVX2: every constructor is `unsafe`
/// and asks the caller for that. The operations are `#[inline(always)]`,
/// not `#[target_feature]` functions, so that they inline into a caller
/// compiled for AVX2 (such as a `multiversion` clone).
#[derive(Debug, Clone, Copy)]
pub struct F64x4(__m256d);

impl F64x4 {
    /// The lanes of `v`.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2.
    #[inline(always)]
    pub unsafe fn from_register(v: __m256d) -> Self {
        Self(v)
    }

    /// The register.
    #[inline(always)]
    pub fn into_register(self) -> __m256d {
        self.0
    }

    /// `x` in every lane.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2.
    #[inline(always)]
    pub unsafe fn broadcast(x: f64) -> Self {
        // SAFETY: the caller guarantees AVX2.
        Self(unsafe { _mm256_set1_pd(x) })
    }

    /// Two fields of four rows: lane `l` of the first output is
    /// `rows[l][0]`, of the second `rows[l][1]`, where each `rows[l]`
    /// points at two consecutive `f64`. Two 16-byte loads, two inserts from
    /// memory and two unpacks; values are moved, never rounded.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2, and every pointer must be valid for reading
    /// two `f64` (unaligned is fine).
    #[inline(always)]
    pub unsafe fn transpose_pairs(rows: [*const f64; 4]) -> (Self, Self) {
        // SAFETY: the caller guarantees AVX2 and the four reads.
        unsafe {
            // [r0.0, r0.1, r2.0, r2.1] and [r1.0, r1.1, r3.0, r3.1].
            let even = _mm256_insertf128_pd::<1>(
                _mm256_castpd128_pd256(_mm_loadu_pd(rows[0])),
                _mm_loadu_pd(rows[2]),
            );
            let odd = _mm256_insertf128_pd::<1>(
                _mm256_castpd128_pd256(_mm_loadu_pd(rows[1])),
                _mm_loadu_pd(rows[3]),
            );
            (
                Self(_mm256_unpacklo_pd(even, odd)),
                Self(_mm256_unpackhi_pd(even, odd)),
            )
        }
    }

    /// Four values, lane `l` from `x[l]`.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2.
    #[inline(always)]
    pub unsafe fn from_array(x: [f64; 4]) -> Self {
        // SAFETY: the caller guarantees AVX2; `x` holds four `f64` (an
        // unaligned load).
        Self(unsafe { _mm256_loadu_pd(x.as_ptr()) })
    }

    /// The four lanes in order.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 4] {
        let mut out = [0.0; 4];
        // SAFETY: a value exists only on a CPU with AVX2; `out` holds four
        // `f64` (an unaligned store).
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
        out
    }
}

/// One binary operator, lane by lane, through its intrinsic.
macro_rules! lane_op {
    ($trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for F64x4 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                // SAFETY: a value exists only on a CPU with AVX2.
                Self(unsafe { $intrinsic(self.0, other.0) })
            }
        }
    };
}

lane_op!(Add, add, _mm256_add_pd);
lane_op!(Sub, sub, _mm256_sub_pd);
lane_op!(Mul, mul, _mm256_mul_pd);
lane_op!(Div, div, _mm256_div_pd);

impl Neg for F64x4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: a value exists only on a CPU with AVX2. Flipping the sign
        // bit is what `-x` does to an `f64`.
        Self(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

impl MulAssign for F64x4 {
    #[inline(always)]
    fn mul_assign(&mut self, other: Self) {
        *self = *self * other;
    }
}

impl Lane for F64x4 {
    #[inline(always)]
    fn splat(self, x: f64) -> Self {
        // SAFETY: `self` exists, so the CPU has AVX2.
        unsafe { Self::broadcast(x) }
    }

    #[inline(always)]
    fn max(self, floor: Self) -> Self {
        // SAFETY: a value exists only on a CPU with AVX2. `vmaxpd` returns
        // its second operand where either is NaN, as `f64::max` returns the
        // one that is not.
        Self(unsafe { _mm256_max_pd(self.0, floor.0) })
    }

    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: a value exists only on a CPU with AVX2.
        Self(unsafe { _mm256_sqrt_pd(self.0) })
    }

    #[inline(always)]
    fn positive_or_zero(self, value: Self) -> Self {
        // SAFETY: a value exists only on a CPU with AVX2. An ordered
        // comparison is false for NaN; the mask's zero lanes give +0.0.
        unsafe {
            let positive = _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, _mm256_setzero_pd());
            Self(_mm256_and_pd(positive, value.0))
        }
    }

    #[inline(always)]
    fn zero_unless_negative(self, value: Self) -> Self {
        // SAFETY: a value exists only on a CPU with AVX2. "Not greater or
        // equal", unordered, is true for NaN.
        unsafe {
            let keep = _mm256_cmp_pd::<_CMP_NGE_UQ>(self.0, _mm256_setzero_pd());
            Self(_mm256_and_pd(keep, value.0))
        }
    }

    #[inline(always)]
    fn powf(self, e: Self) -> Self {
        let (x, e) = (self.to_array(), e.to_array());
        // SAFETY: `self` exists, so the CPU has AVX2.
        unsafe { Self::from_array(std::array::from_fn(|l| x[l].powf(e[l]))) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane of every operation has the scalar operation's bits, for
    /// ordinary values, signed zeros, infinities and NaN, and the
    /// transpose moves the fields unchanged (ignored where the building CPU lacks AVX2: build.rs).
    #[test]
    #[cfg_attr(
        not(host_avx2),
        ignore = "this CPU has no AVX2: the AVX2 lanes cannot run here"
    )]
    fn lanes_give_the_scalar_bits() {
        assert!(
            std::arch::is_x86_feature_detected!("avx2"),
            "built on a CPU with AVX2, run on one without"
        );
        let cases = [
            ([1.5, -0.0, 0.0, 3.0e-200], [0.1, 0.0, -0.0, 1.0e150]),
            (
                [f64::INFINITY, -7.25, f64::NAN, 2.0],
                [2.0, f64::NEG_INFINITY, 1.0, f64::NAN],
            ),
        ];
        for (a, b) in cases {
            // SAFETY: the CPU was checked for AVX2 above.
            let load = |x: [f64; 4]| unsafe { F64x4::from_register(_mm256_loadu_pd(x.as_ptr())) };
            let (va, vb) = (load(a), load(b));
            let check = |name: &str, lanes: F64x4, scalar: &dyn Fn(f64, f64) -> f64| {
                let got = lanes.to_array();
                for l in 0..4 {
                    let want = scalar(a[l], b[l]);
                    if want.is_nan() {
                        assert!(got[l].is_nan(), "{name}, lane {l}: {} is not NaN", got[l]);
                    } else {
                        assert_eq!(got[l].to_bits(), want.to_bits(), "{name}, lane {l}");
                    }
                }
            };
            check("add", va + vb, &|x, y| x + y);
            check("sub", va - vb, &|x, y| x - y);
            check("mul", va * vb, &|x, y| x * y);
            check("div", va / vb, &|x, y| x / y);
            check("neg", -va, &|x, _| -x);
            check("sqrt", va.sqrt(), &|x, _| x.sqrt());
            check("powf", va.powf(vb), &|x, y| x.powf(y));
            check("positive_or_zero", va.positive_or_zero(vb), &|x, y| {
                x.positive_or_zero(y)
            });
            check(
                "zero_unless_negative",
                va.zero_unless_negative(vb),
                &|x, y| x.zero_unless_negative(y),
            );
            let floor = va.splat(0.5);
            check("max", va.max(floor), &|x, _| Lane::max(x, 0.5));
        }
        let rows: [[f64; 3]; 4] =
            std::array::from_fn(|l| [10.0 * l as f64, 1.0, 2.0].map(|k| k + l as f64));
        // SAFETY: AVX2 checked; each row has at least two `f64`.
        let (first, second) =
            unsafe { F64x4::transpose_pairs(std::array::from_fn(|l| rows[l].as_ptr())) };
        assert_eq!(first.to_array(), std::array::from_fn(|l| rows[l][0]));
        assert_eq!(second.to_array(), std::array::from_fn(|l| rows[l][1]));
    }
}
