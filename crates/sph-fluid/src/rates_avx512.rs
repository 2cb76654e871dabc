//! The `f64` pair loop of Eq. 3 and Eq. 4 in AVX-512 registers, for a box
//! without periodicity and without the δ-SPH term (the paper's cases), any
//! kernel and viscosity.
//!
//! It is the lane loop of `rates.rs` with each field held in one [`F64x8`]
//! instead of an array of eight `f64`. The terms are the same functions,
//! generic over [`sph_kernels::Lane`] (`fluid_pair.rs`), so every lane gets
//! the bits of the array loop (a test compares them). Written with arrays, LLVM computed
//! the separations two lanes at a time from the rows before the transpose
//! and moved values through the stack between the loop's blocks
//! (docs/perf-log/2026-12.md, step 17).

use crate::fluid_pair::{ArtificialTerm, PairGeometry, PairParticle, fluid_pair};
use crate::neighbour_lanes::{LANES, NeighbourLanes};
use crate::pair_data::{PairConstants, PairInputs};
use crate::viscosity::ViscousTerm;
use glam::DVec2;
use sph_kernels::{F64x8, Kernel, Lane};

/// Eq. 3 and Eq. 4 for the particles `first..first + dvel.len()`, as
/// `rates_of_block` in `rates.rs` computes them for a box without
/// periodicity and without δ-SPH. `N` is the artificial-pressure exponent
/// when known at compile time, 0 for `c.n`.
///
/// # Safety
///
/// The CPU must have AVX-512F. Not a `#[target_feature]` function, so
/// that it inlines into the pair loop's AVX-512 clone.
#[inline(always)]
pub(crate) unsafe fn rates_of_block_avx512<K: Kernel, V: ViscousTerm, const N: u32>(
    kernel: &K,
    visc: &V,
    c: &PairConstants,
    inputs: PairInputs<'_>,
    first: usize,
    dvel: &mut [DVec2],
    drho: &mut [f64],
) {
    // SAFETY (both): the caller guarantees AVX-512F.
    if c.artificial {
        unsafe { particles::<K, V, N, true>(kernel, visc, c, inputs, first, dvel, drho) }
    } else {
        unsafe { particles::<K, V, N, false>(kernel, visc, c, inputs, first, dvel, drho) }
    }
}

/// [`rates_of_block_avx512`] with `ARTIFICIAL` whether the artificial
/// pressure is on: a constant, so that the loop has one block and its
/// values stay in registers (tested at run time, the compiler moved a
/// dozen registers around at each test).
///
/// # Safety
///
/// As for [`rates_of_block_avx512`].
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
    // SAFETY: the caller guarantees AVX-512F.
    let zero = unsafe { F64x8::broadcast(0.0) };
    let art = ArtificialTerm {
        on: ARTIFICIAL,
        inv_w_dx: zero.splat(c.inv_w_dx),
        n: if N > 0 { N } else { c.n.unsigned_abs() },
    };
    for (k, (dvel, drho)) in dvel.iter_mut().zip(drho.iter_mut()).enumerate() {
        let i = first + k;
        let own = PairParticle::splat(zero, &packed[i]);
        let (mut acc_x, mut acc_y, mut acc_rho) = (zero, zero, zero);
        for chunk in list.neighbours(i).chunks(LANES) {
            // SAFETY: the caller guarantees AVX-512F.
            let [x, y, vx, vy, rho, mass, p_rho2, r_art] =
                unsafe { NeighbourLanes::transpose_avx512(packed, chunk, i as u32) };
            let b = PairParticle {
                x,
                y,
                vx,
                vy,
                rho,
                mass,
                p_rho2,
                r_art,
            };
            let (rx, ry) = (own.x - b.x, own.y - b.y);
            let g = PairGeometry::new(
                rx,
                ry,
                |r| kernel.value_and_derivative_lanes(r),
                |r2| visc.denominator_lanes(own.rho, b.rho, r2),
            );
            let [tx, ty, t_rho] = fluid_pair(visc, &own, &b, (rx, ry), &g, &art, None).terms();
            acc_x = acc_x + tx;
            acc_y = acc_y + ty;
            acc_rho = acc_rho + t_rho;
        }
        let sum = |v: F64x8| v.to_array().iter().sum::<f64>();
        *dvel = DVec2::new(sum(acc_x), sum(acc_y)) + c.gravity;
        *drho = sum(acc_rho);
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::pair_data::{PairInput, pack_particle};
    use crate::viscosity::{ArtificialViscosity, LoShao};
    use crate::{FluidSettings, NeighbourCache, Tait};
    use sph_kernels::{CubicSpline, GridBox, WendlandC2};

    /// A jittered 17 × 11 block with varied velocities and densities, so
    /// that the neighbour counts vary and few are multiples of eight.
    fn scene(settings: &FluidSettings) -> (Vec<PairInput>, NeighbourCache) {
        let (nx, ny, dx) = (17usize, 11usize, settings.dx);
        let jitter = |k: usize, s: f64| 0.3 * ((k as f64 * s).sin());
        let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
        let packed: Vec<PairInput> = (0..nx * ny)
            .map(|k| {
                let pos = DVec2::new(
                    ((k % nx) as f64 + 0.5 + jitter(k, 12.9898)) * dx,
                    ((k / nx) as f64 + 0.5 + jitter(k, 78.233)) * dx,
                );
                let vel = DVec2::new((pos.y * 37.0).sin(), 0.5 * (pos.x * 23.0).cos());
                let rho = settings.rho0 * (1.0 + 0.01 * (pos.x * 51.0).sin());
                let ap = &settings.artificial_pressure;
                let (_, input) = pack_particle(pos, vel, rho, 1.3, &eos, ap, 0.0);
                input
            })
            .collect();
        let bbox = GridBox::new(DVec2::ZERO, DVec2::new(nx as f64, ny as f64) * dx);
        let h = settings.h();
        let mut cache = NeighbourCache::new(bbox, 2.0 * h, 0.2 * h).unwrap();
        cache
            .rebuild(&packed.iter().map(|p| p.pos).collect::<Vec<_>>())
            .unwrap();
        (packed, cache)
    }

    /// The array loop of `rates.rs`, lane by lane in scalar code: the same
    /// functions with `f64` for the lane type, the same padding with the
    /// particle itself, the same per-lane sums added in lane order.
    fn scalar_lanes<K: Kernel, V: ViscousTerm>(
        kernel: &K,
        visc: &V,
        c: &PairConstants,
        packed: &[PairInput],
        cache: &NeighbourCache,
    ) -> (Vec<DVec2>, Vec<f64>) {
        let art = ArtificialTerm {
            on: c.artificial,
            inv_w_dx: c.inv_w_dx,
            n: c.n.unsigned_abs(),
        };
        (0..packed.len())
            .map(|i| {
                let a = &packed[i];
                let mut acc = [[0.0f64; LANES]; 3];
                for chunk in cache.list().neighbours(i).chunks(LANES) {
                    for l in 0..LANES {
                        let b = &packed[chunk.get(l).map_or(i, |&j| j as usize)];
                        let (a, b) = (PairParticle::splat(0.0, a), PairParticle::splat(0.0, b));
                        let (rx, ry) = (a.x - b.x, a.y - b.y);
                        let g = PairGeometry::new(
                            rx,
                            ry,
                            |r| kernel.value_and_derivative_lanes(r),
                            |r2| visc.denominator_lanes(a.rho, b.rho, r2),
                        );
                        let t = fluid_pair(visc, &a, &b, (rx, ry), &g, &art, None).terms();
                        for q in 0..3 {
                            acc[q][l] += t[q];
                        }
                    }
                }
                let [x, y, rho] = acc.map(|lanes| lanes.iter().sum::<f64>());
                (DVec2::new(x, y) + c.gravity, rho)
            })
            .unzip()
    }

    /// A lane block of the pair loop, for [`block_gives_the_scalar_lanes_bits`].
    pub(crate) trait BlockUnderTest {
        /// The CPU feature it needs, for the message when it is missing.
        const FEATURE: &'static str;

        /// Whether this CPU can run it.
        fn available() -> bool;

        /// The block's rates of every particle of `inputs`.
        ///
        /// # Safety
        ///
        /// [`BlockUnderTest::available`] must be true.
        unsafe fn run<K: Kernel, V: ViscousTerm, const N: u32>(
            kernel: &K,
            visc: &V,
            c: &PairConstants,
            inputs: PairInputs<'_>,
            dvel: &mut [DVec2],
            drho: &mut [f64],
        );
    }

    /// Both kernels, both viscosities, with and without the artificial
    /// pressure: block `B` gives the scalar lanes' rates bit for bit
    /// (ignored, with the reason, where the building CPU lacks its feature: build.rs).
    pub(crate) fn block_gives_the_scalar_lanes_bits<B: BlockUnderTest>() {
        assert!(
            B::available(),
            "built on a CPU with {}, run on one without",
            B::FEATURE
        );
        let settings = FluidSettings::default();
        let (packed, cache) = scene(&settings);
        let h = settings.h();
        let n = packed.len();
        // Both kinds of last chunk occur: one of at most four neighbours,
        // whose upper half the AVX2 block skips, and a longer one.
        let lanes = crate::neighbour_lanes::LANES;
        let tails: Vec<usize> = (0..n)
            .map(|i| cache.list().neighbours(i).len() % lanes)
            .collect();
        assert!(tails.iter().any(|t| (1..=lanes / 2).contains(t)));
        assert!(tails.iter().any(|&t| t > lanes / 2));
        for artificial in [true, false] {
            let c = PairConstants {
                gravity: DVec2::new(0.0, -9.81),
                artificial,
                n: 4,
                inv_w_dx: 1.0 / CubicSpline::new(h).value(settings.dx),
                delta_h_c0: 0.0,
                rho0: settings.rho0,
                tait_b: settings.tait_b(),
                inv_gamma: 1.0 / settings.gamma,
                eta2: 0.01 * h * h,
            };
            let compare =
                |name: &str, got: (Vec<DVec2>, Vec<f64>), want: (Vec<DVec2>, Vec<f64>)| {
                    for i in 0..n {
                        assert_eq!(
                            got.0[i].x.to_bits(),
                            want.0[i].x.to_bits(),
                            "{name}: dv_x of {i}"
                        );
                        assert_eq!(
                            got.0[i].y.to_bits(),
                            want.0[i].y.to_bits(),
                            "{name}: dv_y of {i}"
                        );
                        assert_eq!(
                            got.1[i].to_bits(),
                            want.1[i].to_bits(),
                            "{name}: drho of {i}"
                        );
                    }
                };
            let inputs = PairInputs {
                packed: &packed,
                list: cache.list(),
                bbox: cache.bbox(),
                blocks: None,
            };
            let block = |rates: &dyn Fn(&mut [DVec2], &mut [f64])| {
                let (mut dvel, mut drho) = (vec![DVec2::ZERO; n], vec![0.0; n]);
                rates(&mut dvel, &mut drho);
                (dvel, drho)
            };
            let lo_shao = LoShao::new(1e-6, 0.1, h);
            let artificial_visc = ArtificialViscosity::new(0.05, settings.c0, h);
            let (cubic, wendland) = (CubicSpline::new(h), WendlandC2::new(h));
            // SAFETY (every call below): `available` was checked above.
            compare(
                "cubic, Lo-Shao",
                block(&|v, r| unsafe { B::run::<_, _, 4>(&cubic, &lo_shao, &c, inputs, v, r) }),
                scalar_lanes(&cubic, &lo_shao, &c, &packed, &cache),
            );
            compare(
                "Wendland, artificial viscosity, exponent at run time",
                block(&|v, r| unsafe {
                    B::run::<_, _, 0>(&wendland, &artificial_visc, &c, inputs, v, r)
                }),
                scalar_lanes(&wendland, &artificial_visc, &c, &packed, &cache),
            );
        }
        // The scene exercises short chunks and separating pairs.
        assert!((0..n).any(|i| cache.list().neighbours(i).len() % LANES != 0));
    }

    struct Avx512;

    impl BlockUnderTest for Avx512 {
        const FEATURE: &'static str = "AVX-512F";

        fn available() -> bool {
            std::arch::is_x86_feature_detected!("avx512f")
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
            unsafe { rates_of_block_avx512::<K, V, N>(kernel, visc, c, inputs, 0, dvel, drho) }
        }
    }

    /// The AVX-512 block against the scalar lanes (skipped on a CPU
    /// without AVX-512F).
    #[test]
    #[cfg_attr(
        not(host_avx512f),
        ignore = "this CPU has no AVX-512F: the AVX-512 block cannot run here"
    )]
    fn avx512_block_gives_the_scalar_lanes_bits() {
        block_gives_the_scalar_lanes_bits::<Avx512>();
    }
}
