//! Neighbours taken eight at a time, one array per field, so the pair
//! arithmetic runs in SIMD lanes.

// Lane loops index several arrays by the lane number `l`; that is the form
// the vectoriser reads best, and clearer than zipping six iterators.
#![allow(clippy::needless_range_loop)]

use crate::fluid_pair::{PairGeometry, PairParticle};
use crate::pair_data::PairInput;
#[cfg(target_arch = "x86_64")]
use sph_kernels::F64x8;
use sph_kernels::{GridBox, Kernel};

/// How many neighbours the pair loop evaluates together: eight `f64` fill
/// an AVX-512 register or two AVX2 ones.
pub const LANES: usize = 8;

/// Up to [`LANES`] neighbours' pair inputs, structure-of-arrays, in
/// `f64` ([`NeighbourLanes`]) or `f32` (the single-precision loop's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneArrays<T> {
    /// Position x.
    pub x: [T; LANES],
    /// Position y.
    pub y: [T; LANES],
    /// Velocity x.
    pub vx: [T; LANES],
    /// Velocity y.
    pub vy: [T; LANES],
    /// Density.
    pub rho: [T; LANES],
    /// Mass.
    pub mass: [T; LANES],
    /// `(p + p_b)/ρ²`.
    pub p_rho2: [T; LANES],
    /// `R` of the artificial pressure.
    pub r_art: [T; LANES],
}

impl<T: Copy> LaneArrays<T> {
    /// Lane `l`'s neighbour.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> PairParticle<T> {
        PairParticle {
            x: self.x[l],
            y: self.y[l],
            vx: self.vx[l],
            vy: self.vy[l],
            rho: self.rho[l],
            mass: self.mass[l],
            p_rho2: self.p_rho2[l],
            r_art: self.r_art[l],
        }
    }
}

/// The `f64` pair loop's neighbours, eight at a time.
pub type NeighbourLanes = LaneArrays<f64>;

impl NeighbourLanes {
    /// Gathers the neighbours `chunk` (at most [`LANES`] indices into
    /// `packed`). Lanes past the chunk's end hold particle `own` itself: a
    /// self-pair has `r = 0` and `u_ij = 0`, so it adds exactly nothing.
    ///
    /// The index array is padded first, so the gather has a fixed trip count
    /// and each field is assembled in a register, not through memory.
    #[inline(always)]
    pub fn gather(packed: &[PairInput], chunk: &[u32], own: u32) -> Self {
        debug_assert!(chunk.len() <= LANES);
        debug_assert!(
            chunk
                .iter()
                .chain([&own])
                .all(|&j| (j as usize) < packed.len())
        );
        let p = lane_inputs(packed, chunk, own);
        Self {
            x: std::array::from_fn(|l| p[l].pos.x),
            y: std::array::from_fn(|l| p[l].pos.y),
            vx: std::array::from_fn(|l| p[l].vel.x),
            vy: std::array::from_fn(|l| p[l].vel.y),
            rho: std::array::from_fn(|l| p[l].rho),
            mass: std::array::from_fn(|l| p[l].mass),
            p_rho2: std::array::from_fn(|l| p[l].p_rho2),
            r_art: std::array::from_fn(|l| p[l].r_art),
        }
    }
}

/// The indices of `chunk` (at most `L`), padded to `L` with particle
/// `own`. A full chunk is copied as one array and a short one lane by lane
/// (see [`lane_inputs`]).
#[inline(always)]
pub(crate) fn padded_indices<const L: usize>(chunk: &[u32], own: u32) -> [u32; L] {
    match <&[u32; L]>::try_from(chunk) {
        Ok(full) => *full,
        Err(_) => std::array::from_fn(|l| chunk.get(l).copied().unwrap_or(own)),
    }
}

/// The inputs of `chunk`'s neighbours, one a lane, padded with particle
/// `own`. The index array is padded first, so the gathers have a fixed trip
/// count.
///
/// A full chunk is copied as one array and a short one lane by lane: copying
/// a slice of unknown length into the padded array compiled to a call of
/// `memcpy` (with a `vzeroupper`) for every chunk.
///
/// Generic over the row type, so the `f32` loop's gather (`lanes_f32.rs`)
/// pads its chunks the same way.
#[inline(always)]
pub(crate) fn lane_inputs<'a, T>(packed: &'a [T], chunk: &[u32], own: u32) -> [&'a T; LANES] {
    let idx: [u32; LANES] = padded_indices(chunk, own);
    // The list only holds valid indices; clamping lets the compiler drop
    // the eight bounds checks (it changes nothing for a valid index).
    let last = packed.len() - 1;
    std::array::from_fn(|l| &packed[(idx[l] as usize).min(last)])
}

#[cfg(target_arch = "x86_64")]
impl NeighbourLanes {
    /// [`NeighbourLanes::gather`] with AVX-512: each neighbour's
    /// [`PairInput`] is one 64-byte register, and the eight are transposed
    /// into the eight fields in 24 shuffles, where the portable gather
    /// assembles every field lane by lane (64 loads and inserts). The same
    /// values, bit for bit.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX-512F. Not a `#[target_feature]` function, so
    /// that it inlines into the pair loop's AVX-512 clone (a target-feature
    /// function would stay a call); the intrinsics inline there.
    #[inline(always)]
    pub unsafe fn gather_avx512(packed: &[PairInput], chunk: &[u32], own: u32) -> Self {
        // SAFETY: the caller guarantees AVX-512F.
        let [x, y, vx, vy, rho, mass, p_rho2, r_art] =
            unsafe { Self::transpose_avx512(packed, chunk, own) };
        Self {
            x: x.to_array(),
            y: y.to_array(),
            vx: vx.to_array(),
            vy: vy.to_array(),
            rho: rho.to_array(),
            mass: mass.to_array(),
            p_rho2: p_rho2.to_array(),
            r_art: r_art.to_array(),
        }
    }

    /// The fields of [`NeighbourLanes::gather_avx512`] in registers, in the
    /// order of [`PairInput`]'s fields: position x and y, velocity x and
    /// y, density, mass, `(p + p_b)/ρ²`, `R`.
    ///
    /// # Safety
    ///
    /// As for [`NeighbourLanes::gather_avx512`].
    #[inline(always)]
    pub unsafe fn transpose_avx512(packed: &[PairInput], chunk: &[u32], own: u32) -> [F64x8; 8] {
        use std::arch::x86_64::*;
        debug_assert!(chunk.len() <= LANES);
        let p = lane_inputs(packed, chunk, own);
        // SAFETY: `PairInput` is `repr(C, align(64))` and eight `f64`s, so
        // each `p[l]` is a valid, aligned 64-byte load; the caller
        // guarantees AVX-512F.
        let row = |l: usize| unsafe {
            F64x8::from_register(_mm512_load_pd(p[l] as *const PairInput as *const f64))
        };
        F64x8::transpose([
            row(0),
            row(1),
            row(2),
            row(3),
            row(4),
            row(5),
            row(6),
            row(7),
        ])
    }
}

/// The kernel geometry of particle `i` against each lane's neighbour.
#[derive(Debug, Clone, Copy)]
pub struct LaneGeometry {
    /// `r_ij = r_i − r_j` (minimum image), x.
    pub rx: [f64; LANES],
    /// `r_ij`, y.
    pub ry: [f64; LANES],
    /// `|r_ij|²`.
    pub r2: [f64; LANES],
    /// `W(r_ij)`.
    pub w: [f64; LANES],
    /// `∇_i W_ij`, x.
    pub gx: [f64; LANES],
    /// `∇_i W_ij`, y.
    pub gy: [f64; LANES],
    /// `1/d_ij` of the caller's denominator `d_ij` (see [`PairGeometry::new`]),
    /// 0 for a pair at `r = 0`.
    pub inv_d: [f64; LANES],
}

impl LaneGeometry {
    /// Lane `l`'s pair.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> PairGeometry<f64> {
        PairGeometry {
            r2: self.r2[l],
            w: self.w[l],
            gx: self.gx[l],
            gy: self.gy[l],
            inv_d: self.inv_d[l],
        }
    }

    /// Separations, kernel values and gradients of `pos` against `b`'s
    /// lanes, both wrapped into `bbox`, and the inverse of the caller's
    /// positive denominator `denominator(lane, r²)`. Every loop here has the
    /// same control flow in every lane, so each compiles to vector
    /// instructions.
    ///
    /// Each lane is [`PairGeometry::new`], with its one division for `1/r`
    /// and `1/d`.
    ///
    /// `PERIODIC` must be [`GridBox::is_periodic`] of `bbox`. As a
    /// constant it keeps the minimum-image code out of the loops of boxes
    /// without periodicity; tested at run time, it made LLVM compute the
    /// separations lane by lane in scalar code for every box.
    #[inline(always)]
    pub fn new<K: Kernel, const PERIODIC: bool>(
        kernel: &K,
        bbox: &GridBox,
        pos: glam::DVec2,
        b: &NeighbourLanes,
        denominator: impl Fn(usize, f64) -> f64,
    ) -> Self {
        let mut g = LaneGeometry {
            rx: [0.0; LANES],
            ry: [0.0; LANES],
            r2: [0.0; LANES],
            w: [0.0; LANES],
            gx: [0.0; LANES],
            gy: [0.0; LANES],
            inv_d: [0.0; LANES],
        };
        for l in 0..LANES {
            g.rx[l] = pos.x - b.x[l];
            g.ry[l] = pos.y - b.y[l];
        }
        debug_assert_eq!(PERIODIC, bbox.is_periodic());
        if PERIODIC {
            for l in 0..LANES {
                let d = bbox.min_image_wrapped(glam::DVec2::new(g.rx[l], g.ry[l]));
                g.rx[l] = d.x;
                g.ry[l] = d.y;
            }
        }
        for l in 0..LANES {
            let p = PairGeometry::new(
                g.rx[l],
                g.ry[l],
                |r| kernel.value_and_derivative(r),
                |r2| denominator(l, r2),
            );
            g.r2[l] = p.r2;
            g.w[l] = p.w;
            g.gx[l] = p.gx;
            g.gy[l] = p.gy;
            g.inv_d[l] = p.inv_d;
        }
        g
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use glam::DVec2;

    /// A row whose fields are `k` times 1 to 8, in field order (shared with
    /// the `f32` gather's tests).
    pub(crate) fn input(k: f64) -> PairInput {
        PairInput {
            pos: DVec2::new(k, 2.0 * k),
            vel: DVec2::new(3.0 * k, 4.0 * k),
            rho: 5.0 * k,
            mass: 6.0 * k,
            p_rho2: 7.0 * k,
            r_art: 8.0 * k,
        }
    }

    #[test]
    fn gather_fills_named_lanes_and_pads_with_the_particle_itself() {
        let packed: Vec<PairInput> = (0..10).map(|k| input(k as f64)).collect();
        let lanes = NeighbourLanes::gather(&packed, &[7, 2, 9], 4);
        assert_eq!(lanes.x[..3], [7.0, 2.0, 9.0]);
        assert_eq!(lanes.r_art[..3], [56.0, 16.0, 72.0]);
        assert!(lanes.x[3..].iter().all(|&x| x == 4.0));
        assert!(lanes.vy[3..].iter().all(|&v| v == 16.0));
    }

    /// The AVX-512 transpose gives the portable gather's lanes exactly, for
    /// full and partial chunks (ignored where the building CPU lacks AVX-512F: build.rs).
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[cfg_attr(
        not(host_avx512f),
        ignore = "this CPU has no AVX-512F: the AVX-512 transpose cannot run here"
    )]
    fn avx512_gather_equals_the_portable_one() {
        assert!(
            std::arch::is_x86_feature_detected!("avx512f"),
            "built on a CPU with AVX-512F, run on one without"
        );
        let packed: Vec<PairInput> = (0..20).map(|k| input(1.0 + k as f64)).collect();
        for chunk in [&[3u32, 17, 0, 5, 9, 11, 2, 19][..], &[7, 2, 9], &[], &[4]] {
            let portable = NeighbourLanes::gather(&packed, chunk, 13);
            // SAFETY: the CPU was checked for AVX-512F above.
            let fast = unsafe { NeighbourLanes::gather_avx512(&packed, chunk, 13) };
            let fields =
                |g: &NeighbourLanes| [g.x, g.y, g.vx, g.vy, g.rho, g.mass, g.p_rho2, g.r_art];
            assert_eq!(fields(&fast), fields(&portable), "chunk {chunk:?}");
        }
    }
}
