//! Neighbours of the single-precision pair loop taken eight at a time, one
//! `f32` array per field: the gather of `rates_f32.rs`.

use crate::neighbour_lanes::{LaneArrays, lane_inputs};
use crate::pair_data::PairInput32;

/// Neighbours evaluated together: eight `f32` fill an AVX2 register, as
/// eight `f64` fill an AVX-512 one.
pub(crate) use crate::neighbour_lanes::LANES;

/// Up to [`LANES`] neighbours' inputs in `f32`; lanes past the chunk's
/// end hold particle `own` itself, a self-pair that adds nothing.
pub(crate) type Lanes32 = LaneArrays<f32>;

impl Lanes32 {
    /// Gathers the neighbours `chunk` (at most [`LANES`] indices into
    /// `packed`) field by field, lane by lane.
    #[inline(always)]
    pub fn gather(packed: &[PairInput32], chunk: &[u32], own: u32) -> Self {
        let p = lane_inputs(packed, chunk, own);
        Self {
            x: std::array::from_fn(|l| p[l].x),
            y: std::array::from_fn(|l| p[l].y),
            vx: std::array::from_fn(|l| p[l].vx),
            vy: std::array::from_fn(|l| p[l].vy),
            rho: std::array::from_fn(|l| p[l].rho),
            mass: std::array::from_fn(|l| p[l].mass),
            p_rho2: std::array::from_fn(|l| p[l].p_rho2),
            r_art: std::array::from_fn(|l| p[l].r_art),
        }
    }
}

#[cfg(target_arch = "x86_64")]
impl Lanes32 {
    /// [`Lanes32::gather`] with AVX: each neighbour's [`PairInput32`] is one
    /// 32-byte register, and the eight are transposed into the eight fields
    /// in 24 shuffles, where the portable gather assembles every field lane
    /// by lane (64 loads and inserts). The same values, bit for bit.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX. Not a `#[target_feature]` function, so that it
    /// inlines into the pair loop's AVX2 and AVX-512 clones.
    #[inline(always)]
    pub unsafe fn gather_avx(packed: &[PairInput32], chunk: &[u32], own: u32) -> Self {
        use std::arch::x86_64::*;
        let p = lane_inputs(packed, chunk, own);
        let row = |l: usize| {
            // SAFETY: `PairInput32` is `repr(C, align(32))` and eight `f32`s,
            // so `p[l]` is a valid, aligned 32-byte load; AVX as above.
            unsafe { _mm256_load_ps(p[l] as *const PairInput32 as *const f32) }
        };
        // SAFETY (for every intrinsic below): the caller guarantees AVX.
        unsafe {
            let (r0, r1, r2, r3) = (row(0), row(1), row(2), row(3));
            let (r4, r5, r6, r7) = (row(4), row(5), row(6), row(7));
            // Pairs of rows: t0 = [r0.0, r1.0, r0.1, r1.1 | r0.4, r1.4, r0.5, r1.5].
            let t0 = _mm256_unpacklo_ps(r0, r1);
            let t1 = _mm256_unpackhi_ps(r0, r1);
            let t2 = _mm256_unpacklo_ps(r2, r3);
            let t3 = _mm256_unpackhi_ps(r2, r3);
            let t4 = _mm256_unpacklo_ps(r4, r5);
            let t5 = _mm256_unpackhi_ps(r4, r5);
            let t6 = _mm256_unpacklo_ps(r6, r7);
            let t7 = _mm256_unpackhi_ps(r6, r7);
            // Four rows: s0 = [r0..r3 field 0 | r0..r3 field 4].
            let s0 = _mm256_shuffle_ps::<0x44>(t0, t2);
            let s1 = _mm256_shuffle_ps::<0xEE>(t0, t2);
            let s2 = _mm256_shuffle_ps::<0x44>(t1, t3);
            let s3 = _mm256_shuffle_ps::<0xEE>(t1, t3);
            let s4 = _mm256_shuffle_ps::<0x44>(t4, t6);
            let s5 = _mm256_shuffle_ps::<0xEE>(t4, t6);
            let s6 = _mm256_shuffle_ps::<0x44>(t5, t7);
            let s7 = _mm256_shuffle_ps::<0xEE>(t5, t7);
            // Eight rows: the low halves of s0 and s4 are field 0, the high
            // halves field 4, and so on.
            let field = |a, b, high: bool| -> [f32; LANES] {
                let v = if high {
                    _mm256_permute2f128_ps::<0x31>(a, b)
                } else {
                    _mm256_permute2f128_ps::<0x20>(a, b)
                };
                let mut out = [0.0; LANES];
                // `out` is eight `f32`s; an unaligned store.
                _mm256_storeu_ps(out.as_mut_ptr(), v);
                out
            };
            Self {
                x: field(s0, s4, false),
                y: field(s1, s5, false),
                vx: field(s2, s6, false),
                vy: field(s3, s7, false),
                rho: field(s0, s4, true),
                mass: field(s1, s5, true),
                p_rho2: field(s2, s6, true),
                r_art: field(s3, s7, true),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    /// The `f64` gather tests' row `k`, rounded to `f32` (exact: small
    /// integers), from the origin.
    fn input(k: f32) -> PairInput32 {
        PairInput32::new(
            &crate::neighbour_lanes::tests::input(f64::from(k)),
            DVec2::ZERO,
        )
    }

    #[test]
    fn gather_fills_named_lanes_and_pads_with_the_particle_itself() {
        let packed: Vec<PairInput32> = (0..10).map(|k| input(k as f32)).collect();
        let lanes = Lanes32::gather(&packed, &[7, 2, 9], 4);
        assert_eq!(lanes.x[..3], [7.0, 2.0, 9.0]);
        assert_eq!(lanes.r_art[..3], [56.0, 16.0, 72.0]);
        assert!(lanes.x[3..].iter().all(|&x| x == 4.0));
        assert!(lanes.vy[3..].iter().all(|&v| v == 16.0));
    }

    /// The AVX transpose gives the portable gather's lanes exactly, for full
    /// and partial chunks (ignored where the building CPU lacks AVX: build.rs).
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[cfg_attr(
        not(host_avx),
        ignore = "this CPU has no AVX: the AVX transpose cannot run here"
    )]
    fn avx_gather_equals_the_portable_one() {
        assert!(
            std::arch::is_x86_feature_detected!("avx"),
            "built on a CPU with AVX, run on one without"
        );
        let packed: Vec<PairInput32> = (0..20).map(|k| input(1.0 + k as f32)).collect();
        for chunk in [&[3u32, 17, 0, 5, 9, 11, 2, 19][..], &[7, 2, 9], &[], &[4]] {
            let portable = Lanes32::gather(&packed, chunk, 13);
            // SAFETY: the CPU was checked for AVX above.
            let fast = unsafe { Lanes32::gather_avx(&packed, chunk, 13) };
            assert_eq!(fast, portable, "chunk {chunk:?}");
        }
    }
}
