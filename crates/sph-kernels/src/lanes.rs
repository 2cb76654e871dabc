//! Arithmetic written once for one `f64`, for four in an AVX2 register and
//! for eight in an AVX-512 one, and for one `f32`.
//!
//! A formula generic over [`Lane`] compiles to the same operations, in the
//! same order, for `f64` and for [`F64x8`]: so the vector form gives each
//! lane exactly the bits of the scalar one. For `f32` it is the same
//! formula with its constants rounded to `f32` ([`Lane::splat`]), which
//! the fluid's single-precision pair loop runs lane by lane in arrays that
//! LLVM vectorises. The fluid's pair loop uses
//! [`F64x8`] in its AVX-512 build; written with arrays of eight `f64`,
//! LLVM split parts of it back into scalar and two-lane code.

use std::ops::{Add, Div, Mul, MulAssign, Neg, Sub};

/// One `f64` or `f32`, or several `f64` in SIMD lanes, with IEEE
/// arithmetic lane by lane (no fused multiply-adds).
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + MulAssign
{
    /// `x` in every lane, of the same kind as `self` (a method, so that a
    /// vector value is made only from one that exists); rounded to the
    /// nearest `f32` for `f32`.
    fn splat(self, x: f64) -> Self;

    /// The larger of `self` and `floor`, and `floor` where `self` is NaN
    /// (`f64::max` with a constant that is not NaN).
    fn max(self, floor: Self) -> Self;

    /// The square root.
    fn sqrt(self) -> Self;

    /// `value` where `self > 0`, and `+0.0` elsewhere (NaN included).
    fn positive_or_zero(self, value: Self) -> Self;

    /// `+0.0` where `self ≥ 0`, and `value` elsewhere (NaN included).
    fn zero_unless_negative(self, value: Self) -> Self;

    /// `self` to the power `e`, lane by lane, as `f64::powf` (or
    /// `f32::powf`) gives it: the vector types have no power instruction and
    /// take each lane through the scalar one.
    fn powf(self, e: Self) -> Self;
}

/// [`Lane`] for a scalar float: one lane, the type's own operations
/// (`splat` rounds to the type, which for `f64` is the value itself).
macro_rules! scalar_lane {
    ($t:ident) => {
        impl Lane for $t {
            #[inline(always)]
            fn splat(self, x: f64) -> Self {
                x as $t
            }

            #[inline(always)]
            fn max(self, floor: Self) -> Self {
                $t::max(self, floor)
            }

            #[inline(always)]
            fn sqrt(self) -> Self {
                $t::sqrt(self)
            }

            #[inline(always)]
            fn positive_or_zero(self, value: Self) -> Self {
                if self > 0.0 { value } else { 0.0 }
            }

            #[inline(always)]
            fn zero_unless_negative(self, value: Self) -> Self {
                if self >= 0.0 { 0.0 } else { value }
            }

            #[inline(always)]
            fn powf(self, e: Self) -> Self {
                $t::powf(self, e)
            }
        }
    };
}

scalar_lane!(f64);
scalar_lane!(f32);

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
pub use avx2::F64x4;
#[cfg(target_arch = "x86_64")]
pub use avx512::F64x8;

#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::Lane;
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, MulAssign, Neg, Sub};

    /// Eight `f64` in one AVX-512 register.
    ///
    /// A value exists only on a CPU with AVX-512F: every constructor is
    /// `unsafe` and asks the caller for that. The operations are
    /// `#[inline(always)]`, not `#[target_feature]` functions, so that they
    /// inline into a caller compiled for AVX-512 (such as a `multiversion`
    /// clone); called from code compiled without it they would be calls
    /// to intrinsics the compiler cannot inline.
    #[derive(Debug, Clone, Copy)]
    pub struct F64x8(__m512d);

    impl F64x8 {
        /// The lanes of `v`.
        ///
        /// # Safety
        ///
        /// The CPU must have AVX-512F.
        #[inline(always)]
        pub unsafe fn from_register(v: __m512d) -> Self {
            Self(v)
        }

        /// `x` in every lane.
        ///
        /// # Safety
        ///
        /// The CPU must have AVX-512F.
        #[inline(always)]
        pub unsafe fn broadcast(x: f64) -> Self {
            // SAFETY: the caller guarantees AVX-512F.
            Self(unsafe { _mm512_set1_pd(x) })
        }

        /// The 8 × 8 transpose: lane `l` of output `k` is lane `k` of
        /// `rows[l]`. 24 shuffles (`vunpcklpd`/`vunpckhpd`, `vpermt2pd`,
        /// `vshuff64x2`); values are moved, never rounded.
        #[inline(always)]
        pub fn transpose(rows: [F64x8; 8]) -> [F64x8; 8] {
            let [r0, r1, r2, r3, r4, r5, r6, r7] = rows;
            let (r0, r1, r2, r3) = (r0.0, r1.0, r2.0, r3.0);
            let (r4, r5, r6, r7) = (r4.0, r5.0, r6.0, r7.0);
            // SAFETY (every intrinsic): a value exists only on a CPU with
            // AVX-512F.
            unsafe {
                // Pairs of rows interleaved: t0 = [r0.0, r1.0, r0.2, r1.2, …].
                let t0 = _mm512_unpacklo_pd(r0, r1);
                let t1 = _mm512_unpackhi_pd(r0, r1);
                let t2 = _mm512_unpacklo_pd(r2, r3);
                let t3 = _mm512_unpackhi_pd(r2, r3);
                let t4 = _mm512_unpacklo_pd(r4, r5);
                let t5 = _mm512_unpackhi_pd(r4, r5);
                let t6 = _mm512_unpacklo_pd(r6, r7);
                let t7 = _mm512_unpackhi_pd(r6, r7);
                // Four rows: u0 = [r0..r3 lane 0, r0..r3 lane 4].
                let lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
                let hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
                let u0 = _mm512_permutex2var_pd(t0, lo, t2);
                let u1 = _mm512_permutex2var_pd(t0, hi, t2);
                let u2 = _mm512_permutex2var_pd(t1, lo, t3);
                let u3 = _mm512_permutex2var_pd(t1, hi, t3);
                let u4 = _mm512_permutex2var_pd(t4, lo, t6);
                let u5 = _mm512_permutex2var_pd(t4, hi, t6);
                let u6 = _mm512_permutex2var_pd(t5, lo, t7);
                let u7 = _mm512_permutex2var_pd(t5, hi, t7);
                // Eight rows: the low halves of u0 and u4 are lane 0, the
                // high halves lane 4, and so on.
                let low = |a, b| Self(_mm512_shuffle_f64x2::<0x44>(a, b));
                let high = |a, b| Self(_mm512_shuffle_f64x2::<0xEE>(a, b));
                [
                    low(u0, u4),
                    low(u2, u6),
                    low(u1, u5),
                    low(u3, u7),
                    high(u0, u4),
                    high(u2, u6),
                    high(u1, u5),
                    high(u3, u7),
                ]
            }
        }

        /// The lanes `x`, in order.
        ///
        /// # Safety
        ///
        /// The CPU must have AVX-512F.
        #[inline(always)]
        pub unsafe fn from_array(x: [f64; 8]) -> Self {
            // SAFETY: the caller guarantees AVX-512F; `x` holds eight `f64`
            // (an unaligned load).
            Self(unsafe { _mm512_loadu_pd(x.as_ptr()) })
        }

        /// The eight lanes in order.
        #[inline(always)]
        pub fn to_array(self) -> [f64; 8] {
            let mut out = [0.0; 8];
            // SAFETY: a value exists only on a CPU with AVX-512F; `out`
            // holds eight `f64` (an unaligned store).
            unsafe { _mm512_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
    }

    /// One binary operator, lane by lane, through its intrinsic.
    macro_rules! lane_op {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for F64x8 {
                type Output = Self;
                #[inline(always)]
                fn $method(self, other: Self) -> Self {
                    // SAFETY: a value exists only on a CPU with AVX-512F.
                    Self(unsafe { $intrinsic(self.0, other.0) })
                }
            }
        };
    }

    lane_op!(Add, add, _mm512_add_pd);
    lane_op!(Sub, sub, _mm512_sub_pd);
    lane_op!(Mul, mul, _mm512_mul_pd);
    lane_op!(Div, div, _mm512_div_pd);

    impl Neg for F64x8 {
        type Output = Self;
        #[inline(always)]
        fn neg(self) -> Self {
            // SAFETY: a value exists only on a CPU with AVX-512F. Flipping
            // the sign bit is what `-x` does to an `f64`.
            unsafe {
                let sign = _mm512_set1_epi64(i64::MIN);
                Self(_mm512_castsi512_pd(_mm512_xor_si512(
                    _mm512_castpd_si512(self.0),
                    sign,
                )))
            }
        }
    }

    impl MulAssign for F64x8 {
        #[inline(always)]
        fn mul_assign(&mut self, other: Self) {
            *self = *self * other;
        }
    }

    impl Lane for F64x8 {
        #[inline(always)]
        fn splat(self, x: f64) -> Self {
            // SAFETY: `self` exists, so the CPU has AVX-512F.
            unsafe { Self::broadcast(x) }
        }

        #[inline(always)]
        fn max(self, floor: Self) -> Self {
            // SAFETY: a value exists only on a CPU with AVX-512F.
            // `vmaxpd` returns its second operand where either is NaN,
            // as `f64::max` returns the one that is not.
            Self(unsafe { _mm512_max_pd(self.0, floor.0) })
        }

        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: a value exists only on a CPU with AVX-512F.
            Self(unsafe { _mm512_sqrt_pd(self.0) })
        }

        #[inline(always)]
        fn positive_or_zero(self, value: Self) -> Self {
            // SAFETY: a value exists only on a CPU with AVX-512F. An
            // ordered comparison is false for NaN.
            unsafe {
                let positive = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, _mm512_setzero_pd());
                Self(_mm512_maskz_mov_pd(positive, value.0))
            }
        }

        #[inline(always)]
        fn zero_unless_negative(self, value: Self) -> Self {
            // SAFETY: a value exists only on a CPU with AVX-512F. "Not
            // greater or equal", unordered, is true for NaN.
            unsafe {
                let keep = _mm512_cmp_pd_mask::<_CMP_NGE_UQ>(self.0, _mm512_setzero_pd());
                Self(_mm512_maskz_mov_pd(keep, value.0))
            }
        }

        #[inline(always)]
        fn powf(self, e: Self) -> Self {
            let (x, e) = (self.to_array(), e.to_array());
            // SAFETY: `self` exists, so the CPU has AVX-512F.
            unsafe { Self::from_array(std::array::from_fn(|l| x[l].powf(e[l]))) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane of every operation has the scalar operation's bits, for
    /// ordinary values, signed zeros, infinities and NaN (ignored
    /// where the building CPU lacks AVX-512F: build.rs).
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[cfg_attr(
        not(host_avx512f),
        ignore = "this CPU has no AVX-512F: the AVX-512 lanes cannot run here"
    )]
    fn lanes_give_the_scalar_bits() {
        assert!(
            std::arch::is_x86_feature_detected!("avx512f"),
            "built on a CPU with AVX-512F, run on one without"
        );
        let a = [
            1.5,
            -0.0,
            0.0,
            3.0e-200,
            f64::INFINITY,
            -7.25,
            f64::NAN,
            2.0,
        ];
        let b = [
            0.1,
            0.0,
            -0.0,
            1.0e150,
            2.0,
            f64::NEG_INFINITY,
            1.0,
            f64::NAN,
        ];
        // SAFETY: the CPU was checked for AVX-512F above.
        let load = |x: [f64; 8]| unsafe {
            F64x8::from_register(std::arch::x86_64::_mm512_loadu_pd(x.as_ptr()))
        };
        let (va, vb) = (load(a), load(b));
        let bits = |x: [f64; 8]| x.map(f64::to_bits);
        let check = |name: &str, lanes: F64x8, scalar: &dyn Fn(f64, f64) -> f64| {
            let want: [f64; 8] = std::array::from_fn(|l| scalar(a[l], b[l]));
            let got = lanes.to_array();
            // NaN payloads aside, the bits agree.
            for l in 0..8 {
                if want[l].is_nan() {
                    assert!(got[l].is_nan(), "{name}, lane {l}: {} is not NaN", got[l]);
                } else {
                    assert_eq!(bits(got)[l], bits(want)[l], "{name}, lane {l}");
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
        let rows: [F64x8; 8] =
            std::array::from_fn(|l| load(std::array::from_fn(|k| (10 * l + k) as f64)));
        for (k, column) in F64x8::transpose(rows).iter().enumerate() {
            let want: [f64; 8] = std::array::from_fn(|l| (10 * l + k) as f64);
            assert_eq!(column.to_array(), want, "transposed lane {k}");
        }
    }
}
