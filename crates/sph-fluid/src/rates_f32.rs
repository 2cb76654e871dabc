//! The fluid pair loop in single precision ([`PairPrecision::F32`]): Eq. 3
//! and Eq. 4 as in `rates.rs`, with each neighbour's terms in `f32`.
//!
//! On AVX2 an `f32` register holds eight lanes where an `f64` one holds
//! four, a particle's inputs fit 32 bytes instead of 64, and the lane loop's
//! temporaries fit the sixteen registers without spilling
//! (docs/perf-log/2026-12.md, steps 13 and 15).
//!
//! [`PairPrecision::F32`]: crate::PairPrecision::F32

// Lane loops index several arrays by the lane number `l`, as in `rates.rs`.
#![allow(clippy::needless_range_loop)]

use crate::fluid_pair::{ArtificialTerm, DiffusionTerm, PairGeometry, PairParticle, fluid_pair};
use crate::lanes_f32::{LANES, Lanes32};
use crate::pair_data::{FluidRates, PairInput32};
use crate::viscosity::{ArtificialViscosity, LoShao, ViscousTerm};
use crate::{FluidSettings, Viscosity};
use glam::{DVec2, Vec2};
use multiversion::multiversion;
#[cfg(target_arch = "x86_64")]
use multiversion::target::target_cfg_f;
use rayon::prelude::*;
use sph_kernels::{
    CubicSpline, GridBox, Kernel, KernelKind, NeighbourList, WendlandC2, shift_once,
};

/// Constants of one evaluation, shared by all pairs, in `f32`.
#[derive(Debug, Clone, Copy)]
struct Constants {
    gravity: DVec2,
    gravity32: Vec2,
    artificial: bool,
    n: u32,
    inv_w_dx: f32,
    /// `δ h c0`; 0 when δ-SPH is off.
    delta_h_c0: f32,
    rho0: f32,
    tait_b: f32,
    inv_gamma: f32,
    /// `η² = 0.01 h²` of the δ-SPH term.
    eta2: f32,
    /// The box's side lengths, for the minimum image.
    size: Vec2,
    periodic_x: bool,
    periodic_y: bool,
}

/// What the loop reads: the packed particles and their neighbours.
#[derive(Clone, Copy)]
struct Inputs<'a> {
    packed: &'a [PairInput32],
    list: &'a NeighbourList,
}

/// Eq. 3 and Eq. 4 (with gravity) for every particle into `rates`, from
/// the inputs packed by [`PairInput32::new`] with `bbox.min` as the origin.
/// The kernel, viscosity, exponent and periodicity are dispatched once, as
/// in `rates.rs`.
pub(crate) fn evaluate_fluid_rates_f32(
    settings: &FluidSettings,
    packed: &[PairInput32],
    list: &NeighbourList,
    bbox: &GridBox,
    rates: &mut FluidRates,
) {
    let inputs = Inputs { packed, list };
    let h = settings.h();
    match settings.kernel {
        KernelKind::CubicSpline => {
            with_viscosity(CubicSpline::new(h), settings, bbox, inputs, rates)
        }
        KernelKind::WendlandC2 => with_viscosity(WendlandC2::new(h), settings, bbox, inputs, rates),
    }
}

fn with_viscosity<K: Kernel>(
    kernel: K,
    settings: &FluidSettings,
    bbox: &GridBox,
    inputs: Inputs<'_>,
    rates: &mut FluidRates,
) {
    let h = settings.h();
    let c = Constants {
        gravity: settings.gravity,
        gravity32: settings.gravity.as_vec2(),
        artificial: settings.artificial_pressure.enabled,
        n: settings.artificial_pressure.n.unsigned_abs(),
        inv_w_dx: (1.0 / kernel.value(settings.dx)) as f32,
        delta_h_c0: settings.delta_h_c0() as f32,
        rho0: settings.rho0 as f32,
        tait_b: settings.tait_b() as f32,
        inv_gamma: (1.0 / settings.gamma) as f32,
        eta2: (0.01 * h * h) as f32,
        size: bbox.size().as_vec2(),
        periodic_x: bbox.periodic_x,
        periodic_y: bbox.periodic_y,
    };
    match settings.viscosity {
        Viscosity::LoShao { eta_over_h } => {
            let visc = LoShao::new(settings.nu, eta_over_h, h);
            with_exponent(kernel, visc, c, inputs, rates)
        }
        Viscosity::Artificial { alpha } => {
            let visc = ArtificialViscosity::new(alpha, settings.c0, h);
            with_exponent(kernel, visc, c, inputs, rates)
        }
    }
}

/// `n = 4`, the paper's exponent, gets a loop of its own.
fn with_exponent<K: Kernel, V: ViscousTerm>(
    kernel: K,
    visc: V,
    c: Constants,
    inputs: Inputs<'_>,
    rates: &mut FluidRates,
) {
    let periodic = c.periodic_x || c.periodic_y;
    match (c.n == 4, periodic) {
        (true, false) => pair_loop::<K, V, 4, false>(kernel, visc, c, inputs, rates),
        (true, true) => pair_loop::<K, V, 4, true>(kernel, visc, c, inputs, rates),
        (false, false) => pair_loop::<K, V, 0, false>(kernel, visc, c, inputs, rates),
        (false, true) => pair_loop::<K, V, 0, true>(kernel, visc, c, inputs, rates),
    }
}

/// The particles in blocks, one [`rates_of_block`] call each.
fn pair_loop<K: Kernel, V: ViscousTerm, const N: u32, const PERIODIC: bool>(
    kernel: K,
    visc: V,
    c: Constants,
    inputs: Inputs<'_>,
    rates: &mut FluidRates,
) {
    const BLOCK: usize = 256;
    rates.resize(inputs.packed.len());
    rates
        .dvel
        .par_chunks_mut(BLOCK)
        .zip(rates.drho.par_chunks_mut(BLOCK))
        .enumerate()
        .for_each(|(k, (dvel, drho))| {
            let (first, c) = (k * BLOCK, &c);
            if c.delta_h_c0 > 0.0 {
                rates_of_block::<K, V, N, PERIODIC, true>(
                    kernel, visc, c, inputs, first, dvel, drho,
                )
            } else {
                rates_of_block::<K, V, N, PERIODIC, false>(
                    kernel, visc, c, inputs, first, dvel, drho,
                )
            }
        });
}

/// Eq. 3 and Eq. 4 for the particles `first..first + dvel.len()`, in
/// `f32` per pair, with the same branch-free lanes as the `f64` loop
/// (`rates.rs`), and `DELTA` whether the δ-SPH term is on. Everything is
/// one lane loop, so that its temporaries stay in registers. Each lane keeps its own `f32` partial sums (a few
/// neighbours each), added up in `f64` at the end.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn rates_of_block<
    K: Kernel,
    V: ViscousTerm,
    const N: u32,
    const PERIODIC: bool,
    const DELTA: bool,
>(
    kernel: K,
    visc: V,
    c: &Constants,
    inputs: Inputs<'_>,
    first: usize,
    dvel: &mut [DVec2],
    drho: &mut [f64],
) {
    let Inputs { packed, list } = inputs;
    let art = ArtificialTerm {
        on: c.artificial,
        inv_w_dx: c.inv_w_dx,
        n: if N > 0 { N } else { c.n },
    };
    let diffusion = DELTA.then_some(DiffusionTerm {
        delta_h_c0: c.delta_h_c0,
        rho0: c.rho0,
        tait_b: c.tait_b,
        inv_gamma: c.inv_gamma,
        gravity: (c.gravity32.x, c.gravity32.y),
        eta2: c.eta2,
    });
    for (k, (dvel, drho)) in dvel.iter_mut().zip(drho.iter_mut()).enumerate() {
        let i = first + k;
        let a = packed[i];
        let own = PairParticle::from(&a);
        let mut acc_x = [0.0f32; LANES];
        let mut acc_y = [0.0f32; LANES];
        let mut acc_rho = [0.0f32; LANES];
        for chunk in list.neighbours(i).chunks(LANES) {
            #[cfg(target_arch = "x86_64")]
            let b = if target_cfg_f!(target_feature = "avx") {
                // SAFETY: this arm runs only in the clones compiled for, and
                // chosen on, CPUs with AVX (both have it).
                unsafe { Lanes32::gather_avx(packed, chunk, i as u32) }
            } else {
                Lanes32::gather(packed, chunk, i as u32)
            };
            #[cfg(not(target_arch = "x86_64"))]
            let b = Lanes32::gather(packed, chunk, i as u32);
            for l in 0..LANES {
                let mut r_ij = Vec2::new(a.x - b.x[l], a.y - b.y[l]);
                if PERIODIC {
                    if c.periodic_x {
                        r_ij.x = shift_once(r_ij.x, c.size.x);
                    }
                    if c.periodic_y {
                        r_ij.y = shift_once(r_ij.y, c.size.y);
                    }
                }
                // The geometry and terms are the generic ones at `T = f32`:
                // the same formulas with their constants rounded.
                let r_ij = (r_ij.x, r_ij.y);
                let g = PairGeometry::of_pair(r_ij.0, r_ij.1, &kernel, &visc, a.rho, b.rho[l]);
                let mut sums = [acc_x[l], acc_y[l], acc_rho[l]];
                fluid_pair(&visc, &own, &b.lane(l), r_ij, &g, &art, diffusion.as_ref())
                    .add_to(&mut sums);
                [acc_x[l], acc_y[l], acc_rho[l]] = sums;
            }
        }
        let sum = |v: [f32; LANES]| v.iter().map(|&x| f64::from(x)).sum::<f64>();
        *dvel = DVec2::new(sum(acc_x), sum(acc_y)) + c.gravity;
        *drho = sum(acc_rho);
    }
}
