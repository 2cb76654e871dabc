//! The `f64` pair loop of Eq. 3 and Eq. 4 in AVX2 registers, for a box
//! without periodicity and without the δ-SPH term (the paper's cases), any
//! kernel and viscosity.
//!
//! It is `rates_avx512.rs` with each chunk of eight neighbours taken as two
//! halves of four, one [`F64x4`] a field: a field of eight `f64` fills two
//! AVX2 registers, and the array loop of `rates.rs` that the AVX2 build ran
//! before kept its lane arrays on the stack (docs/perf-log/2026-12.md, steps 11
//! and 20). Each half keeps its own partial sums, so lane `l` of the chunk
//! sums exactly what lane `l` of the array loop sums, and the eight are
//! added in the same order: the same bits (a test compares them). The
//! terms are `fluid_pair.rs`'s, as in the AVX-512 block.

use crate::fluid_pair::{ArtificialTerm, PairGeometry, PairParticle, fluid_pair};
use crate::neighbour_lanes::{LANES, lane_inputs};
use crate::pair_data::{PairConstants, PairInput, PairInputs};
use crate::viscosity::ViscousTerm;
use glam::DVec2;
use sph_kernels::{F64x4, Kernel};

/// Eq. 3 and Eq. 4 for the particles `first..first + dvel.len()`, as
/// `rates_of_block` in `rates.rs` computes them for a box without
/// periodicity and without δ-SPH. `N` is the artificial-pressure exponent
/// when known at compile time, 0 for `c.n`.
///
/// # Safety
///
/// The CPU must have AVX2. Not a `#[target_feature]` function, so that it
/// inlines into the pair loop's AVX2 clone.
#[inline(always)]
pub(crate) unsafe fn rates_of_block_avx2<K: Kernel, V: ViscousTerm, const N: u32>(
    kernel: &K,
    visc: &V,
    c: &PairConstants,
    inputs: PairInputs<'_>,
    first: usize,
    dvel: &mut [DVec2],
    drho: &mut [f64],
) {
    // SAFETY (both): the caller guarantees AVX2.
    if c.artificial {
        unsafe { particles::<K, V, N, true>(kernel, visc, c, inputs, first, dvel, drho) }
    } else {
        unsafe { particles::<K, V, N, false>(kernel, visc, c, inputs, first, dvel, drho) }
    }
}

/// [`rates_of_block_avx2`] with `ARTIFICIAL` whether the artificial
/// pressure is on (a constant, as in `rates_avx512.rs`).
///
/// # Safety
///
/// As for [`rates_of_block_avx2`].
#[inline(always)]
unsafe fn particles<K: Kernel, V: ViscousTerm, const N: u32, const ARTIFICIAL: bool>(
    kernel: &K,
    visc: &V,
    c: &PairConstants,
    inputs: PairInputs<'_>,
    first: usize,
    dvel: &mut [DVec2],
    drho: &mut [f64],
) {
    let PairInputs { packed, list, .. } = inputs;
    // SAFETY (both): the caller guarantees AVX2.
    let zero = unsafe { F64x4::broadcast(0.0) };
    let art = ArtificialTerm {
        on: ARTIFICIAL,
        inv_w_dx: unsafe { F64x4::broadcast(c.inv_w_dx) },
        n: if N > 0 { N } else { c.n.unsigned_abs() },
    };
    for (k, (dvel, drho)) in dvel.iter_mut().zip(drho.iter_mut()).enumerate() {
        let i = first + k;
        let own = PairParticle::splat(zero, &packed[i]);
        // Lanes 0–3 and 4–7 of the chunk.
        let (mut lo, mut hi) = ([zero; 3], [zero; 3]);
        for chunk in list.neighbours(i).chunks(LANES) {
            let [r0, r1, r2, r3, r4, r5, r6, r7] = lane_inputs(packed, chunk, i as u32);
            // SAFETY (both): the caller guarantees AVX2.
            let t = unsafe { half(kernel, visc, &own, [r0, r1, r2, r3], &art) };
            add(&mut lo, t);
            // A last chunk of at most four neighbours has only padding in
            // its upper half: self-pairs, whose terms are ±0 and leave a
            // lane's sum as it was (a sum that starts at +0 is never −0).
            // Skipping them keeps the bits and takes 7.5% off the pair
            // loop's instructions in a flowing run, where the neighbour
            // counts no longer fill whole chunks of eight as they do on the
            // lattice at rest (docs/perf-log/2026-12.md, step 25).
            if chunk.len() > LANES / 2 {
                let t = unsafe { half(kernel, visc, &own, [r4, r5, r6, r7], &art) };
                add(&mut hi, t);
            }
        }
        // The eight lanes' sums, added in lane order as the array loop does.
        let mut sums = [0.0; 3];
        for q in 0..3 {
            let (l, h) = (lo[q].to_array(), hi[q].to_array());
            sums[q] = [l[0], l[1], l[2], l[3], h[0], h[1], h[2], h[3]]
                .iter()
                .sum::<f64>();
        }
        *dvel = DVec2::new(sums[0], sums[1]) + c.gravity;
        *drho = sums[2];
    }
}

/// `acc += t`, field by field.
#[inline(always)]
fn add(acc: &mut [F64x4; 3], t: [F64x4; 3]) {
    *acc = [acc[0] + t[0], acc[1] + t[1], acc[2] + t[2]];
}

/// [`fluid_pair`] of particle `own` with four neighbours `rows`, a lane
/// each.
///
/// # Safety
///
/// The CPU must have AVX2.
#[inline(always)]
unsafe fn half<K: Kernel, V: ViscousTerm>(
    kernel: &K,
    visc: &V,
    own: &PairParticle<F64x4>,
    rows: [&PairInput; 4],
    art: &ArtificialTerm<F64x4>,
) -> [F64x4; 3] {
    // `PairInput` is `repr(C)` with eight `f64` in field order: position x
    // and y, velocity x and y, density, mass, `(p + p_b)/ρ²`, `R`.
    // No closures here: called more than once, a closure stays a function
    // of its own, compiled without AVX2, and every intrinsic in it a call
    // (docs/perf-log/2026-12.md, step 20).
    let rows = [
        rows[0] as *const PairInput as *const f64,
        rows[1] as *const PairInput as *const f64,
        rows[2] as *const PairInput as *const f64,
        rows[3] as *const PairInput as *const f64,
    ];
    // SAFETY: each row is a `PairInput`; the caller guarantees AVX2.
    let b = unsafe { rows_in_lanes(rows) };
    let (rx, ry) = (own.x - b.x, own.y - b.y);
    let g = PairGeometry::of_pair(rx, ry, kernel, visc, own.rho, b.rho);
    fluid_pair(visc, own, &b, (rx, ry), &g, art, None).terms()
}

/// Four [`PairInput`] rows, a field a register: lane `l` holds `rows[l]`.
/// Values are moved, never rounded.
///
/// # Safety
///
/// The CPU must have AVX2, and each pointer must point at a `PairInput`.
#[inline(always)]
pub(crate) unsafe fn rows_in_lanes(rows: [*const f64; 4]) -> PairParticle<F64x4> {
    // `PairInput` is `repr(C)` with eight `f64` in field order: position x
    // and y, velocity x and y, density, mass, `(p + p_b)/ρ²`, `R`.
    let [r0, r1, r2, r3] = rows;
    // SAFETY (all four): each pointer plus 0, 2, 4 or 6 is two `f64` of its
    // `PairInput`; the caller guarantees AVX2.
    let (x, y) = unsafe { F64x4::transpose_pairs(rows) };
    let (vx, vy) = unsafe { F64x4::transpose_pairs([r0.add(2), r1.add(2), r2.add(2), r3.add(2)]) };
    let (rho, mass) =
        unsafe { F64x4::transpose_pairs([r0.add(4), r1.add(4), r2.add(4), r3.add(4)]) };
    let (p_rho2, r_art) =
        unsafe { F64x4::transpose_pairs([r0.add(6), r1.add(6), r2.add(6), r3.add(6)]) };
    PairParticle {
        x,
        y,
        vx,
        vy,
        rho,
        mass,
        p_rho2,
        r_art,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rates_avx512::tests::{BlockUnderTest, block_gives_the_scalar_lanes_bits};

    struct Avx2;

    impl BlockUnderTest for Avx2 {
        const FEATURE: &'static str = "avx2";

        fn available() -> bool {
            std::arch::is_x86_feature_detected!("avx2")
        }

        unsafe fn run<K: Kernel, V: ViscousTerm, const N: u32>(
            kernel: &K,
            visc: &V,
            c: &PairConstants,
            inputs: PairInputs<'_>,
            dvel: &mut [DVec2],
            drho: &mut [f64],
        ) {
            // SAFETY: the caller checked `available`.
            unsafe { rates_of_block_avx2::<K, V, N>(kernel, visc, c, inputs, 0, dvel, drho) }
        }
    }

    /// Both kernels, both viscosities, with and without the artificial
    /// pressure: the AVX2 block gives the scalar lanes' rates bit for bit
    /// (ignored where the building CPU lacks AVX2: build.rs).
    #[test]
    #[cfg_attr(
        not(host_avx2),
        ignore = "this CPU has no AVX2: the AVX2 block cannot run here"
    )]
    fn avx2_block_gives_the_scalar_lanes_bits() {
        block_gives_the_scalar_lanes_bits::<Avx2>();
    }
}
