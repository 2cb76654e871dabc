//! Eq. 3 and Eq. 4 with each pair evaluated once ([`PairLoop::EachPairOnce`]):
//! particle `i` takes its neighbours `j > i` ([`NeighbourList::upper`]),
//! keeps its own terms in four lanes and adds `j`'s share to `j`'s rates
//! at once. The rates are summed in 32-byte rows `(du/dt, dv/dt, dρ/dt,
//! 0)`, one 256-bit add a share, and copied out as each block's rows are
//! finished.
//!
//! `j`'s share is `i`'s terms with `m_i` for `m_j`: the pressure and
//! viscous accelerations negated (they are odd in `r_ij` and `u_ij`), the
//! density rate not (Eq. 3 is even in both). So the pair terms are
//! evaluated with a unit mass and multiplied by `m_j` for `i` and by
//! `m_i` for `j`.
//!
//! **Threads without locks.** Particles go in blocks of `S ≥ span`
//! particles (the list's largest `|j − i|`), so block `b` writes only into
//! blocks `b` and `b + 1`. The even blocks run in parallel, then the odd
//! ones; each even block first sets its two blocks' rates to gravity and
//! zero. Every particle's rates therefore sum the same terms in the same
//! order for any number of threads.
//!
//! **One order, two builds.** The AVX2 loop and the portable one take the
//! neighbours four at a time (a short chunk padded with `i` itself, whose
//! self-pair adds exactly zero) and add the same lanes in the same order,
//! so they give the same bits (a test compares them).
//!
//! [`PairLoop::EachPairOnce`]: crate::PairLoop::EachPairOnce

use crate::fluid_pair::{ArtificialTerm, PairGeometry, PairParticle, fluid_pair};
use crate::loop_plan::Blocks;
use crate::neighbour_lanes::padded_indices;
use crate::pair_data::{FluidRates, PairConstants, PairInput, RateRow};
use crate::viscosity::ViscousTerm;
use glam::DVec2;
use multiversion::multiversion;
#[cfg(target_arch = "x86_64")]
use multiversion::target::target_cfg_f;
use rayon::prelude::*;
use sph_kernels::{Kernel, NeighbourList};

/// Neighbours a chunk: four `f64` lanes, one AVX2 register a field.
const LANES: usize = 4;

/// Eq. 3 and Eq. 4 (with gravity) for every particle into `rates`
/// (sized to the particles), each pair once, in `blocks` (the plan's,
/// `loop_plan::block_size` of the list's span). `list` must be built upper first.
pub(crate) fn pair_once_loop<K: Kernel, V: ViscousTerm, const N: u32>(
    kernel: K,
    visc: V,
    c: &PairConstants,
    packed: &[PairInput],
    list: &NeighbourList,
    blocks: Blocks,
    rates: &mut FluidRates,
) {
    debug_assert!(list.is_upper_first() && blocks.size * (blocks.colours - 1) >= list.span());
    let FluidRates {
        dvel, drho, rows, ..
    } = rates;
    rows.resize(packed.len(), RateRow::default());
    in_blocks(c, packed.len(), blocks, rows, dvel, drho, |range, rates| {
        rates_of_block::<K, V, N>(kernel, visc, c, packed, list, range, rates)
    });
}

/// The blocks of `blocks`, a colour at a time (blocks `0, colours, 2
/// colours, …` at once, then `1, colours + 1, …`), each given to `rates_of`
/// with the window of the rows it may add to: itself and the next
/// `colours − 1` blocks. The first colour's blocks first set their windows
/// to gravity and zero, which covers every particle.
///
/// A block's rows are final once the `colours` blocks that write them
/// (itself and the `colours − 1` before it) are done: the first
/// `colours − 1` blocks' in their own colour, every other one's in the
/// last colour. Each is copied into `dvel` and `drho` there, by the block
/// that finished it, while its rows are in cache.
fn in_blocks(
    c: &PairConstants,
    n: usize,
    blocks: Blocks,
    rows: &mut [RateRow],
    dvel: &mut [DVec2],
    drho: &mut [f64],
    rates_of: impl Fn(std::ops::Range<usize>, Window<'_>) + Sync,
) {
    let Blocks {
        size: block,
        colours,
    } = blocks;
    let window = colours * block;
    let start_row = RateRow([c.gravity.x, c.gravity.y, 0.0, 0.0]);
    // Colour `c`: the blocks `c`, `c + colours`, …, each with its window.
    for colour in 0..colours {
        let start = colour * block;
        if start >= n {
            break;
        }
        let last_colour = colour + 1 == colours;
        rows[start..]
            .par_chunks_mut(window)
            .zip(dvel[start..].par_chunks_mut(window))
            .zip(drho[start..].par_chunks_mut(window))
            .enumerate()
            .for_each(|(k, ((rows, dvel), drho))| {
                if colour == 0 {
                    rows.fill(start_row);
                }
                let first = start + k * window;
                let last = (first + block).min(n);
                rates_of(first..last, Window { first, rows });
                let done = if last_colour {
                    rows.len()
                } else if k == 0 {
                    last - first
                } else {
                    0
                };
                finish(&rows[..done], &mut dvel[..done], &mut drho[..done]);
            });
    }
}

/// The rates of finished `rows` into `dvel` and `drho`.
fn finish(rows: &[RateRow], dvel: &mut [DVec2], drho: &mut [f64]) {
    for (RateRow([x, y, d, _]), (v, r)) in rows.iter().zip(dvel.iter_mut().zip(drho)) {
        *v = DVec2::new(*x, *y);
        *r = *d;
    }
}

/// The rows of particles `first..`, the range one block may add to.
struct Window<'a> {
    first: usize,
    rows: &'a mut [RateRow],
}

/// The particles `range` of one block, into `rates`.
///
/// Compiled also for AVX2 and chosen at run time by the CPU's features.
#[multiversion(targets("x86_64+avx2+fma"))]
fn rates_of_block<K: Kernel, V: ViscousTerm, const N: u32>(
    kernel: K,
    visc: V,
    c: &PairConstants,
    packed: &[PairInput],
    list: &NeighbourList,
    range: std::ops::Range<usize>,
    rates: Window<'_>,
) {
    #[cfg(target_arch = "x86_64")]
    if target_cfg_f!(target_feature = "avx2") {
        // SAFETY: this arm runs only in the clone compiled for, and chosen
        // on, CPUs with AVX2.
        unsafe { avx2::block::<K, V, N>(&kernel, &visc, c, packed, list, range, rates) };
        return;
    }
    portable_block::<K, V, N>(&kernel, &visc, c, packed, list, range, rates);
}

/// The artificial-pressure exponent: `N` when known at compile time.
#[inline(always)]
fn exponent<const N: u32>(c: &PairConstants) -> u32 {
    if N > 0 { N } else { c.n.unsigned_abs() }
}

/// [`rates_of_block`] one lane at a time, in the AVX2 loop's order.
fn portable_block<K: Kernel, V: ViscousTerm, const N: u32>(
    kernel: &K,
    visc: &V,
    c: &PairConstants,
    packed: &[PairInput],
    list: &NeighbourList,
    range: std::ops::Range<usize>,
    rates: Window<'_>,
) {
    let Window { first, rows } = rates;
    let art = ArtificialTerm {
        on: c.artificial,
        inv_w_dx: c.inv_w_dx,
        n: exponent::<N>(c),
    };
    let last = packed.len() - 1;
    for i in range {
        let own = PairParticle::splat(0.0, &packed[i]);
        let mut acc = [[0.0; LANES]; 3];
        for chunk in list.upper(i).chunks(LANES) {
            let idx = padded_indices::<LANES>(chunk, i as u32);
            for (l, &j) in idx.iter().enumerate() {
                let j = (j as usize).min(last);
                let b = PairParticle {
                    mass: 1.0,
                    ..PairParticle::splat(0.0, &packed[j])
                };
                let (rx, ry) = (own.x - b.x, own.y - b.y);
                let g = PairGeometry::of_pair(rx, ry, kernel, visc, own.rho, b.rho);
                let t = fluid_pair(visc, &own, &b, (rx, ry), &g, &art, None).terms();
                let m_j = packed[j].mass;
                for q in 0..3 {
                    acc[q][l] += t[q] * m_j;
                }
                let row = &mut rows[j - first].0;
                row[0] += t[0] * -own.mass;
                row[1] += t[1] * -own.mass;
                row[2] += t[2] * own.mass;
            }
        }
        let sum = |a: [f64; LANES]| a[0] + a[1] + a[2] + a[3];
        let row = &mut rows[i - first].0;
        row[0] += sum(acc[0]);
        row[1] += sum(acc[1]);
        row[2] += sum(acc[2]);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::*;
    use crate::rates_avx2::rows_in_lanes;
    use sph_kernels::F64x4;
    use std::arch::x86_64::*;

    /// [`rates_of_block`] in AVX2 registers.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2. Not a `#[target_feature]` function, so that
    /// it inlines into the multiversioned AVX2 clone.
    #[inline(always)]
    pub(super) unsafe fn block<K: Kernel, V: ViscousTerm, const N: u32>(
        kernel: &K,
        visc: &V,
        c: &PairConstants,
        packed: &[PairInput],
        list: &NeighbourList,
        range: std::ops::Range<usize>,
        rates: Window<'_>,
    ) {
        // SAFETY (all): the caller guarantees AVX2.
        if c.artificial {
            unsafe { particles::<K, V, N, true>(kernel, visc, c, packed, list, range, rates) }
        } else {
            unsafe { particles::<K, V, N, false>(kernel, visc, c, packed, list, range, rates) }
        }
    }

    /// [`block`] with `ARTIFICIAL` whether the artificial pressure is on.
    ///
    /// # Safety
    ///
    /// As for [`block`].
    #[inline(always)]
    unsafe fn particles<K: Kernel, V: ViscousTerm, const N: u32, const ARTIFICIAL: bool>(
        kernel: &K,
        visc: &V,
        c: &PairConstants,
        packed: &[PairInput],
        list: &NeighbourList,
        range: std::ops::Range<usize>,
        rates: Window<'_>,
    ) {
        let Window { first, rows } = rates;
        let last = packed.len() - 1;
        // SAFETY (these three): the caller guarantees AVX2.
        let zero = unsafe { F64x4::broadcast(0.0) };
        let one = unsafe { F64x4::broadcast(1.0) };
        let art = ArtificialTerm {
            on: ARTIFICIAL,
            inv_w_dx: unsafe { F64x4::broadcast(c.inv_w_dx) },
            n: exponent::<N>(c),
        };
        for i in range {
            let own = PairParticle::splat(zero, &packed[i]);
            let neg_mass = -own.mass;
            let mut acc = [zero; 3];
            for chunk in list.upper(i).chunks(LANES) {
                let idx = padded_indices::<LANES>(chunk, i as u32);
                // Clamped, so the compiler drops the bounds checks (a
                // valid index is unchanged).
                let inputs: [*const f64; LANES] = std::array::from_fn(|l| {
                    &packed[(idx[l] as usize).min(last)] as *const PairInput as *const f64
                });
                // SAFETY: each pointer is a `PairInput`; the caller
                // guarantees AVX2. The terms are taken with a unit mass.
                let b = unsafe { rows_in_lanes(inputs) };
                let b_mass = b.mass;
                let b = PairParticle { mass: one, ..b };
                let (rx, ry) = (own.x - b.x, own.y - b.y);
                let g = PairGeometry::of_pair(rx, ry, kernel, visc, own.rho, b.rho);
                let t = fluid_pair(visc, &own, &b, (rx, ry), &g, &art, None).terms();
                acc = [
                    acc[0] + t[0] * b_mass,
                    acc[1] + t[1] * b_mass,
                    acc[2] + t[2] * b_mass,
                ];
                // SAFETY: the caller guarantees AVX2; `scatter` checks the
                // indices against the window.
                unsafe {
                    scatter(
                        rows,
                        idx.map(|j| j as usize - first),
                        [t[0] * neg_mass, t[1] * neg_mass, t[2] * own.mass],
                    )
                };
            }
            let (ax, ay, ar) = (acc[0].to_array(), acc[1].to_array(), acc[2].to_array());
            let sum = |a: [f64; LANES]| a[0] + a[1] + a[2] + a[3];
            let row = &mut rows[i - first].0;
            row[0] += sum(ax);
            row[1] += sum(ay);
            row[2] += sum(ar);
        }
    }

    /// `rows[k_l] += (x_l, y_l, d_l, 0)` for the four lanes `l` in order,
    /// `[x, y, d] = terms`: a 4×4 transpose, then one 256-bit add a lane.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2.
    #[inline(always)]
    unsafe fn scatter(rows: &mut [RateRow], k: [usize; LANES], terms: [F64x4; 3]) {
        let [x, y, d] = terms.map(F64x4::into_register);
        // SAFETY: the caller guarantees AVX2.
        let lanes = unsafe {
            let zero = _mm256_setzero_pd();
            // [x0, y0, x2, y2], [x1, y1, x3, y3], [d0, 0, d2, 0], [d1, 0, d3, 0].
            let xy_even = _mm256_unpacklo_pd(x, y);
            let xy_odd = _mm256_unpackhi_pd(x, y);
            let d_even = _mm256_unpacklo_pd(d, zero);
            let d_odd = _mm256_unpackhi_pd(d, zero);
            [
                _mm256_permute2f128_pd::<0x20>(xy_even, d_even),
                _mm256_permute2f128_pd::<0x20>(xy_odd, d_odd),
                _mm256_permute2f128_pd::<0x31>(xy_even, d_even),
                _mm256_permute2f128_pd::<0x31>(xy_odd, d_odd),
            ]
        };
        for l in 0..LANES {
            let p = rows[k[l]].0.as_mut_ptr();
            // SAFETY: `p` points at a `RateRow`, four `f64` aligned to 32
            // bytes, borrowed mutably here; the caller guarantees AVX2.
            unsafe { _mm256_store_pd(p, _mm256_add_pd(_mm256_load_pd(p), lanes[l])) };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loop_plan::block_size;
    use crate::pair_data::PressureFields;
    use crate::rates::evaluate_fluid_rates;
    use crate::{FluidSettings, NeighbourCache, PairLoop, Particles, Tait, Viscosity};
    use sph_kernels::{CubicSpline, GridBox, KernelKind, WendlandC2};

    /// A jittered `nx` by `ny` block of water in a closed box, moving and
    /// compressed unevenly, its list built upper first, with its pressure
    /// fields.
    fn scene(
        settings: &FluidSettings,
        nx: usize,
        ny: usize,
    ) -> (Particles, PressureFields, NeighbourCache) {
        let dx = settings.dx;
        let jitter = |k: usize, a: f64| 0.2 * ((k as f64 * a).sin() * 43758.5453).fract();
        let pos: Vec<DVec2> = (0..nx * ny)
            .map(|k| {
                DVec2::new(
                    ((k % nx) as f64 + 0.5 + jitter(k, 12.9898)) * dx,
                    ((k / nx) as f64 + 0.5 + jitter(k, 78.233)) * dx,
                )
            })
            .collect();
        let vel = pos
            .iter()
            .map(|p| DVec2::new((p.y * 37.0).sin(), 0.5 * (p.x * 23.0).cos()))
            .collect();
        let mut particles = Particles::uniform(pos, vel, settings.rho0, settings.particle_mass());
        for (k, (rho, p)) in particles.rho.iter_mut().zip(&particles.pos).enumerate() {
            *rho *= 1.0 + 0.01 * (p.x * 51.0).sin();
            // Masses that differ, so that m_i and m_j are not interchangeable.
            particles.mass[k] *= 1.0 + 0.1 * (k as f64 * 0.7).sin();
        }
        let bbox = GridBox::new(DVec2::ZERO, DVec2::new(nx as f64, ny as f64) * dx);
        let h = settings.h();
        let mut cache = NeighbourCache::new(bbox, 2.0 * h, 0.2 * h).unwrap();
        cache.set_upper_first(true);
        cache.rebuild(&particles.pos).unwrap();
        let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
        let mut pressure = PressureFields::default();
        pressure.update(&particles, &eos, settings, bbox.min);
        (particles, pressure, cache)
    }

    fn rates(
        settings: &FluidSettings,
        scene: &(Particles, PressureFields, NeighbourCache),
    ) -> FluidRates {
        let (particles, pressure, cache) = scene;
        let mut rates = FluidRates::default();
        evaluate_fluid_rates(
            settings,
            particles,
            pressure,
            cache.list(),
            cache.bbox(),
            &mut rates,
        );
        rates
    }

    fn bits(r: &FluidRates) -> Vec<[u64; 3]> {
        r.dvel
            .iter()
            .zip(&r.drho)
            .map(|(v, d)| [v.x.to_bits(), v.y.to_bits(), d.to_bits()])
            .collect()
    }

    /// Every combination of kernel, viscosity and artificial pressure
    /// (the paper's exponent 4, compiled in, and 3, read at run time).
    fn variants() -> Vec<FluidSettings> {
        let mut out = Vec::new();
        for kernel in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            for viscosity in [
                Viscosity::LoShao { eta_over_h: 0.1 },
                Viscosity::Artificial { alpha: 0.05 },
            ] {
                for (enabled, n) in [(true, 4), (true, 3), (false, 4)] {
                    let mut s = FluidSettings {
                        kernel,
                        viscosity,
                        ..FluidSettings::default()
                    };
                    s.artificial_pressure.enabled = enabled;
                    s.artificial_pressure.n = n;
                    out.push(s);
                }
            }
        }
        out
    }

    /// Each pair once gives the gather's rates up to rounding: the same
    /// terms, added in another order. About 30 terms a particle, each
    /// rounded to 1.1e-16 of itself, against rates of the size of the
    /// largest term: 1e-12 of the largest rate leaves three orders of
    /// margin, and one pair missed or counted twice moves a rate by about
    /// a thirtieth of it.
    #[test]
    fn each_pair_once_gives_the_gathers_rates() {
        // 12 and 11 blocks of 256: the last block is odd, then even, and
        // so finished by its own colour's window or by the one before it.
        for (gather, ny) in variants()
            .into_iter()
            .flat_map(|s| [(s.clone(), 48), (s, 44)])
        {
            let once = FluidSettings {
                pair_loop: PairLoop::EachPairOnce,
                ..gather.clone()
            };
            let scene = scene(&gather, 64, ny);
            assert!(block_size(scene.2.list().span(), scene.0.len()).is_some());
            let (want, got) = (rates(&gather, &scene), rates(&once, &scene));
            let a_max = want.dvel.iter().map(|a| a.length()).fold(0.0, f64::max);
            let r_max = want.drho.iter().map(|r| r.abs()).fold(0.0, f64::max);
            for i in 0..scene.0.len() {
                let (da, dr) = (
                    (got.dvel[i] - want.dvel[i]).length(),
                    (got.drho[i] - want.drho[i]).abs(),
                );
                assert!(
                    da <= 1e-12 * a_max,
                    "{:?}: dv of {i} off by {da:e} of {a_max:e}",
                    gather.viscosity
                );
                assert!(
                    dr <= 1e-12 * r_max,
                    "{:?}: drho of {i} off by {dr:e} of {r_max:e}",
                    gather.viscosity
                );
            }
            assert_ne!(bits(&got), bits(&want), "the pair-once loop did not run");
        }
    }

    /// Newton's third law pair by pair: the pressure and viscous forces sum
    /// to zero over the particles, `Σ m_i (a_i − g) = 0`, to the rounding
    /// of the sum (1e-13 of `Σ m_i |a_i − g|`; the gather's sums, rounded
    /// separately at each end of a pair, need not do as well).
    #[test]
    fn the_forces_sum_to_zero() {
        for gather in variants() {
            let once = FluidSettings {
                pair_loop: PairLoop::EachPairOnce,
                ..gather.clone()
            };
            let scene = scene(&gather, 64, 48);
            let r = rates(&once, &scene);
            let (mut net, mut scale) = (DVec2::ZERO, 0.0);
            for (a, m) in r.dvel.iter().zip(&scene.0.mass) {
                net += *m * (*a - once.gravity);
                scale += m * (*a - once.gravity).length();
            }
            assert!(
                net.length() <= 1e-13 * scale,
                "{:?}: net force {net} of {scale:e}",
                once.viscosity
            );
        }
    }

    /// One, two and three threads give the same bits.
    #[test]
    fn threads_do_not_change_the_bits() {
        let once = FluidSettings {
            pair_loop: PairLoop::EachPairOnce,
            ..FluidSettings::default()
        };
        let scene = scene(&once, 64, 48);
        let on = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| bits(&rates(&once, &scene)))
        };
        let one = on(1);
        assert_eq!(on(2), one);
        assert_eq!(on(3), one);
    }

    /// [`portable_block`] in [`in_blocks`] with `settings`' viscosity.
    fn portable<K: Kernel>(
        kernel: K,
        settings: &FluidSettings,
        scene: &(Particles, PressureFields, NeighbourCache),
    ) -> FluidRates {
        let (particles, pressure, cache) = scene;
        let n = particles.len();
        let h = settings.h();
        let block = block_size(cache.list().span(), n).unwrap();
        let c = crate::pair_data::pair_constants(settings, &kernel);
        let (mut dvel, mut drho) = (vec![DVec2::ZERO; n], vec![0.0; n]);
        let mut rows = vec![RateRow::default(); n];
        let (packed, list) = (&pressure.packed, cache.list());
        match settings.viscosity {
            Viscosity::LoShao { eta_over_h } => {
                let visc = crate::viscosity::LoShao::new(settings.nu, eta_over_h, h);
                in_blocks(&c, n, block, &mut rows, &mut dvel, &mut drho, |range, w| {
                    portable_block::<_, _, 0>(&kernel, &visc, &c, packed, list, range, w)
                });
            }
            Viscosity::Artificial { alpha } => {
                let visc = crate::viscosity::ArtificialViscosity::new(alpha, settings.c0, h);
                in_blocks(&c, n, block, &mut rows, &mut dvel, &mut drho, |range, w| {
                    portable_block::<_, _, 0>(&kernel, &visc, &c, packed, list, range, w)
                });
            }
        }
        FluidRates {
            dvel,
            drho,
            rows,
            plan: None,
        }
    }

    /// The portable loop gives the AVX2 loop's bits (skipped on a CPU
    /// without AVX2), for every variant.
    #[test]
    #[cfg_attr(
        not(host_avx2),
        ignore = "this CPU has no AVX2: the AVX2 loop cannot run here"
    )]
    fn portable_loop_gives_the_avx2_bits() {
        assert!(
            std::arch::is_x86_feature_detected!("avx2"),
            "built on a CPU with AVX2, run on one without"
        );
        for settings in variants() {
            let once = FluidSettings {
                pair_loop: PairLoop::EachPairOnce,
                ..settings.clone()
            };
            let scene = scene(&once, 64, 48);
            let h = once.h();
            let slow = match once.kernel {
                KernelKind::CubicSpline => portable(CubicSpline::new(h), &once, &scene),
                KernelKind::WendlandC2 => portable(WendlandC2::new(h), &once, &scene),
            };
            assert_eq!(
                bits(&slow),
                bits(&rates(&once, &scene)),
                "{:?}",
                once.viscosity
            );
        }
    }

    /// A list whose span leaves fewer than two blocks a colour falls back
    /// to the gather, bit for bit.
    #[test]
    fn a_wide_span_falls_back_to_the_gather() {
        let gather = FluidSettings::default();
        let once = FluidSettings {
            pair_loop: PairLoop::EachPairOnce,
            ..gather.clone()
        };
        let scene = scene(&gather, 20, 20);
        assert!(block_size(scene.2.list().span(), scene.0.len()).is_none());
        assert_eq!(bits(&rates(&once, &scene)), bits(&rates(&gather, &scene)));
    }
}
