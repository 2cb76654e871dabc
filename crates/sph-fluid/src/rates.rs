//! The fluid's time derivatives: Eq. 3 and Eq. 4 summed over neighbours,
//! dispatched to the loop [`LoopPlan::choose`] picks. What the loops read
//! and write is in `pair_data.rs`.

// Lane loops index several arrays by the lane number `l`; that is the form
// the vectoriser reads best, and clearer than zipping six iterators.
#![allow(clippy::needless_range_loop)]

use crate::fluid_pair::{PairParticle, fluid_pair};
use crate::loop_plan::LoopPlan;
use crate::neighbour_lanes::{LANES, LaneGeometry, NeighbourLanes};
use crate::pair_data::{FluidRates, PairConstants, PairInputs, PressureFields, pair_constants};
#[cfg(target_arch = "x86_64")]
use crate::rates_avx2::rates_of_block_avx2;
#[cfg(target_arch = "x86_64")]
use crate::rates_avx512::rates_of_block_avx512;
use crate::rates_f32::evaluate_fluid_rates_f32;
use crate::rates_pair_once::pair_once_loop;
use crate::viscosity::{ArtificialViscosity, LoShao, ViscousTerm};
use crate::{FluidSettings, PairPrecision, Particles, Viscosity};
use glam::DVec2;
use multiversion::multiversion;
#[cfg(target_arch = "x86_64")]
use multiversion::target::target_cfg_f;
use rayon::prelude::*;
use sph_kernels::{CubicSpline, GridBox, Kernel, KernelKind, NeighbourList, WendlandC2};

/// Evaluates Eq. 3 and Eq. 4 (with gravity) for every particle into `rates`.
///
/// The loop is [`LoopPlan::choose`]'s, recorded in `rates` ([`FluidRates::plan`]);
/// the kernel and viscosity are chosen here, once, and the loop is generic
/// over them. Every loop gives the same sums whatever the thread count.
pub fn evaluate_fluid_rates(
    settings: &FluidSettings,
    particles: &Particles,
    pressure: &PressureFields,
    list: &NeighbourList,
    bbox: &GridBox,
    rates: &mut FluidRates,
) {
    let (plan, blocks) = LoopPlan::choose(settings, bbox, list, particles.len());
    rates.plan = Some(plan);
    if settings.pair_precision == PairPrecision::F32 {
        debug_assert_eq!(
            pressure.packed32.len(),
            particles.len(),
            "PressureFields::update was not called"
        );
        return evaluate_fluid_rates_f32(settings, &pressure.packed32, list, bbox, rates);
    }
    debug_assert_eq!(
        pressure.packed.len(),
        particles.len(),
        "PressureFields::update was not called"
    );
    let inputs = PairInputs {
        packed: &pressure.packed,
        list,
        bbox,
        blocks,
    };
    let h = settings.h();
    match settings.kernel {
        KernelKind::CubicSpline => with_viscosity(CubicSpline::new(h), settings, inputs, rates),
        KernelKind::WendlandC2 => with_viscosity(WendlandC2::new(h), settings, inputs, rates),
    }
}

fn with_viscosity<K: Kernel>(
    kernel: K,
    settings: &FluidSettings,
    inputs: PairInputs<'_>,
    rates: &mut FluidRates,
) {
    let h = settings.h();
    let consts = pair_constants(settings, &kernel);
    match settings.viscosity {
        Viscosity::LoShao { eta_over_h } => {
            let visc = LoShao::new(settings.nu, eta_over_h, h);
            with_exponent(kernel, visc, consts, inputs, rates)
        }
        Viscosity::Artificial { alpha } => {
            let visc = ArtificialViscosity::new(alpha, settings.c0, h);
            with_exponent(kernel, visc, consts, inputs, rates)
        }
    }
}

/// The paper's artificial-pressure exponent `n = 4` gets a loop of its own,
/// where `f^4` compiles to two multiplications.
fn with_exponent<K: Kernel, V: ViscousTerm>(
    kernel: K,
    visc: V,
    c: PairConstants,
    inputs: PairInputs<'_>,
    rates: &mut FluidRates,
) {
    if c.n == 4 {
        with_periodicity::<K, V, 4>(kernel, visc, c, inputs, rates)
    } else {
        with_periodicity::<K, V, 0>(kernel, visc, c, inputs, rates)
    }
}

/// A loop of its own for a box periodic along either axis, so that the
/// minimum-image code stays out of the others (see [`LaneGeometry::new`]).
fn with_periodicity<K: Kernel, V: ViscousTerm, const N: u32>(
    kernel: K,
    visc: V,
    c: PairConstants,
    inputs: PairInputs<'_>,
    rates: &mut FluidRates,
) {
    if inputs.bbox.is_periodic() {
        pair_loop::<K, V, N, true>(kernel, visc, c, inputs, rates)
    } else {
        pair_loop::<K, V, N, false>(kernel, visc, c, inputs, rates)
    }
}

/// The pair loop; `N` is the artificial-pressure exponent when it is known
/// at compile time, 0 for "read it from `c.n`", and `PERIODIC` whether the
/// box is periodic ([`GridBox::is_periodic`]). Particles go to the threads in blocks;
/// each block is one call of [`rates_of_block`]. Where the plan is each
/// pair once (its `blocks`, [`LoopPlan::choose`]), `rates_pair_once.rs`
/// takes the pairs instead.
fn pair_loop<K: Kernel, V: ViscousTerm, const N: u32, const PERIODIC: bool>(
    kernel: K,
    visc: V,
    c: PairConstants,
    inputs: PairInputs<'_>,
    rates: &mut FluidRates,
) {
    const BLOCK: usize = 256;
    rates.resize(inputs.packed.len());
    if let Some(blocks) = inputs.blocks {
        return pair_once_loop::<K, V, N>(
            kernel,
            visc,
            &c,
            inputs.packed,
            inputs.list,
            blocks,
            rates,
        );
    }
    rates
        .dvel
        .par_chunks_mut(BLOCK)
        .zip(rates.drho.par_chunks_mut(BLOCK))
        .enumerate()
        .for_each(|(k, (dvel, drho))| {
            rates_of_block::<K, V, N, PERIODIC>(kernel, visc, &c, inputs, k * BLOCK, dvel, drho)
        });
}

/// Eq. 3 and Eq. 4 for the particles `first..first + dvel.len()`.
///
/// Neighbours are evaluated [`LANES`] at a time with no cut-off test (the
/// kernel is exactly zero beyond its support, and padded lanes are
/// self-pairs), so the lane loop has no branches and LLVM vectorises it.
/// Each lane keeps its own partial sums, added up at the end.
///
/// Compiled also for AVX-512 and AVX2 and chosen at run time by the CPU's
/// features. In those two clones a box without periodicity or δ-SPH takes
/// the register blocks of `rates_avx512.rs` and `rates_avx2.rs`; this
/// array loop serves the rest. No fused multiply-adds are formed (Rust does
/// not contract `a * b + c`), so every version gives the same bits.
///
/// The lane arithmetic is written out here on purpose: moved into a helper
/// (returning lane arrays, taking a closure, or taking the accumulators) it
/// still vectorised but ran 20–25% slower (docs/perf-log/2026-12.md, step 5).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn rates_of_block<K: Kernel, V: ViscousTerm, const N: u32, const PERIODIC: bool>(
    kernel: K,
    visc: V,
    c: &PairConstants,
    inputs: PairInputs<'_>,
    first: usize,
    dvel: &mut [DVec2],
    drho: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if target_cfg_f!(target_feature = "avx512f") && !PERIODIC && c.delta_h_c0 == 0.0 {
        // SAFETY: this arm runs only in the clone compiled for, and chosen
        // on, CPUs with AVX-512F.
        unsafe { rates_of_block_avx512::<K, V, N>(&kernel, &visc, c, inputs, first, dvel, drho) };
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if target_cfg_f!(target_feature = "avx2") && !PERIODIC && c.delta_h_c0 == 0.0 {
        // SAFETY: this arm runs only in the clones compiled for, and chosen
        // on, CPUs with AVX2 (the AVX-512 clone has taken the arm above).
        unsafe { rates_of_block_avx2::<K, V, N>(&kernel, &visc, c, inputs, first, dvel, drho) };
        return;
    }
    let PairInputs {
        packed, list, bbox, ..
    } = inputs;
    let art = c.artificial_term::<N>();
    let diffusion = c.diffusion_term();
    for (k, (dvel, drho)) in dvel.iter_mut().zip(drho.iter_mut()).enumerate() {
        let i = first + k;
        let a = &packed[i];
        let own = PairParticle::splat(0.0, a);
        let mut acc_x = [0.0; LANES];
        let mut acc_y = [0.0; LANES];
        let mut acc_rho = [0.0; LANES];
        for chunk in list.neighbours(i).chunks(LANES) {
            #[cfg(target_arch = "x86_64")]
            let b = if target_cfg_f!(target_feature = "avx512f") {
                // SAFETY: this arm runs only in the clone compiled for, and
                // chosen on, CPUs with AVX-512F.
                unsafe { NeighbourLanes::gather_avx512(packed, chunk, i as u32) }
            } else {
                NeighbourLanes::gather(packed, chunk, i as u32)
            };
            #[cfg(not(target_arch = "x86_64"))]
            let b = NeighbourLanes::gather(packed, chunk, i as u32);
            let g = LaneGeometry::new::<K, PERIODIC>(&kernel, bbox, a.pos, &b, |l, r2| {
                visc.denominator(a.rho, b.rho[l], r2)
            });
            for l in 0..LANES {
                let mut sums = [acc_x[l], acc_y[l], acc_rho[l]];
                fluid_pair(
                    &visc,
                    &own,
                    &b.lane(l),
                    (g.rx[l], g.ry[l]),
                    &g.lane(l),
                    &art,
                    diffusion.as_ref(),
                )
                .add_to(&mut sums);
                [acc_x[l], acc_y[l], acc_rho[l]] = sums;
            }
        }
        *dvel = DVec2::new(acc_x.iter().sum(), acc_y.iter().sum()) + c.gravity;
        *drho = acc_rho.iter().sum();
    }
}
