//! Which pair loop a fluid evaluation runs (docs/performance.md, "Which
//! pair loop runs"): chosen here, once an evaluation, from the settings,
//! the box, the neighbour list and the CPU, and reported by `summary.json`
//! and `sph-cli check`.

use crate::{FluidSettings, PairLoop, PairPrecision};
use serde::Serialize;
use sph_kernels::{GridBox, NeighbourList};
use std::fmt;

/// The loop that sums Eq. 3 and Eq. 4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum LoopKind {
    /// Each pair once, by the lower index (`rates_pair_once.rs`).
    EachPairOnce,
    /// The gather in SIMD registers (`rates_avx512.rs`, `rates_avx2.rs`).
    RegisterGather,
    /// The gather in lane arrays (`rates.rs`): a periodic box, δ-SPH, or a
    /// CPU without AVX2. The reference the SIMD loops are tested against.
    LaneGather,
    /// The gather in single precision (`rates_f32.rs`).
    F32Gather,
}

/// The instruction set the loop's code was compiled for and picked on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Simd {
    /// Baseline x86-64 or another architecture.
    Portable,
    /// AVX2 with FMA available (no fused multiply-adds are formed).
    Avx2,
    /// AVX-512F and VL, with AVX2 and FMA.
    Avx512,
}

/// The pair loop of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct LoopPlan {
    /// Which loop.
    pub kind: LoopKind,
    /// Compiled for which instructions.
    pub simd: Simd,
}

impl LoopPlan {
    /// The loop for `n` particles with `settings` in `bbox` over `list`,
    /// and the blocks each pair once splits them into when it is the one.
    ///
    /// Each pair once needs `F64`, no periodic axis, no δ-SPH, a list built
    /// upper first and at least two blocks of the list's span per colour;
    /// otherwise the gather runs. The SIMD choice follows the
    /// `multiversion` clones of the loops, which read the same CPU features.
    pub(crate) fn choose(
        settings: &FluidSettings,
        bbox: &GridBox,
        list: &NeighbourList,
        n: usize,
    ) -> (Self, Option<Blocks>) {
        let cpu = cpu_simd();
        if settings.pair_precision == PairPrecision::F32 {
            let plan = Self {
                kind: LoopKind::F32Gather,
                simd: cpu,
            };
            return (plan, None);
        }
        let delta_sph = settings.delta_h_c0() != 0.0;
        let plain_box = !bbox.is_periodic() && !delta_sph;
        let once = settings.pair_loop == PairLoop::EachPairOnce && plain_box;
        if once
            && list.is_upper_first()
            && let Some(blocks) = block_size(list.span(), n)
        {
            // Its loop has an AVX2 clone and a portable one.
            let simd = if cpu == Simd::Portable {
                Simd::Portable
            } else {
                Simd::Avx2
            };
            let plan = Self {
                kind: LoopKind::EachPairOnce,
                simd,
            };
            return (plan, Some(blocks));
        }
        let kind = if plain_box && cpu != Simd::Portable {
            LoopKind::RegisterGather
        } else {
            LoopKind::LaneGather
        };
        (Self { kind, simd: cpu }, None)
    }
}

impl fmt::Display for LoopPlan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self.kind {
            LoopKind::EachPairOnce => "each pair once, f64",
            LoopKind::RegisterGather => "gather in registers, f64",
            LoopKind::LaneGather => "gather in lanes, f64",
            LoopKind::F32Gather => "gather in lanes, f32",
        };
        let simd = match self.simd {
            Simd::Portable => "portable",
            Simd::Avx2 => "AVX2",
            Simd::Avx512 => "AVX-512",
        };
        write!(f, "{kind}, {simd}")
    }
}

/// The widest of the loops' `multiversion` targets this CPU runs:
/// `x86_64+avx512f+avx512vl+avx2+fma`, then `x86_64+avx2+fma`.
fn cpu_simd() -> Simd {
    #[cfg(target_arch = "x86_64")]
    {
        let avx2 = is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma");
        if avx2 && is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl") {
            return Simd::Avx512;
        }
        if avx2 {
            return Simd::Avx2;
        }
    }
    Simd::Portable
}

/// The smallest block, so that a list with a small span still makes
/// blocks worth a thread's time.
const MIN_BLOCK: usize = 256;

/// The blocks for a list of span `span` over `n` particles, or `None`
/// when they would be too few to share between two threads (fewer than
/// two a colour), where the gather serves better.
///
/// A block is at least the span, so its window is itself and the next
/// block: two colours (one, blocks independent, without pairs). Blocks
/// of half the span in three colours made no difference that the wedge's
/// bench could resolve (docs/perf-log/2026-12.md, step 22).
pub(crate) fn block_size(span: usize, n: usize) -> Option<Blocks> {
    let size = span.max(MIN_BLOCK);
    let colours = span.div_ceil(size) + 1;
    (n.div_ceil(size) >= 2 * colours).then_some(Blocks { size, colours })
}

/// How each pair once splits the particles (`rates_pair_once.rs`,
/// `in_blocks`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Blocks {
    /// Particles a block.
    pub(crate) size: usize,
    /// Blocks a window: a block writes into its own and the next
    /// `colours - 1`, so blocks `colours` apart run at once.
    pub(crate) colours: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DensityFilter;
    use glam::DVec2;

    fn lattice(n_side: usize, dx: f64) -> Vec<DVec2> {
        (0..n_side * n_side)
            .map(|k| DVec2::new((k % n_side) as f64 + 0.5, (k / n_side) as f64 + 0.5) * dx)
            .collect()
    }

    fn list_of(positions: &[DVec2], bbox: &GridBox, radius: f64, upper: bool) -> NeighbourList {
        let mut grid = sph_kernels::CellGrid::new(*bbox, radius).unwrap();
        grid.rebuild(positions).unwrap();
        let mut list = NeighbourList::default();
        list.set_upper_first(upper);
        list.rebuild(&grid, positions, radius).unwrap();
        list
    }

    /// Each pair once where it was asked for and can run; the gather, in
    /// registers where the CPU has them and in lanes where the box is
    /// periodic, δ-SPH is on, or the block is too small.
    #[test]
    fn the_plan_follows_the_settings_the_box_and_the_list() {
        let dx = 0.01;
        let positions = lattice(60, dx);
        let n = positions.len();
        let bbox = GridBox::new(DVec2::ZERO, DVec2::splat(0.6));
        let settings = FluidSettings {
            dx,
            ..FluidSettings::default()
        };
        let radius = 2.0 * settings.h() * 1.1;
        let gather_list = list_of(&positions, &bbox, radius, false);
        let upper_list = list_of(&positions, &bbox, radius, true);
        let cpu = cpu_simd();
        let registers = if cpu == Simd::Portable {
            LoopKind::LaneGather
        } else {
            LoopKind::RegisterGather
        };

        let (plan, blocks) = LoopPlan::choose(&settings, &bbox, &gather_list, n);
        assert_eq!(
            (plan.kind, plan.simd, blocks.is_none()),
            (registers, cpu, true)
        );

        let once = FluidSettings {
            pair_loop: PairLoop::EachPairOnce,
            ..settings.clone()
        };
        let (plan, blocks) = LoopPlan::choose(&once, &bbox, &upper_list, n);
        assert_eq!(plan.kind, LoopKind::EachPairOnce);
        assert!(blocks.is_some());
        // A list not built upper first, or too few particles for the
        // blocks, falls back to the gather.
        let (plan, _) = LoopPlan::choose(&once, &bbox, &gather_list, n);
        assert_eq!(plan.kind, registers);
        let few = lattice(6, dx);
        let few_list = list_of(&few, &bbox, radius, true);
        let (plan, blocks) = LoopPlan::choose(&once, &bbox, &few_list, few.len());
        assert_eq!((plan.kind, blocks.is_none()), (registers, true));

        let delta = FluidSettings {
            density_filter: DensityFilter::DeltaSph { delta: 0.1 },
            ..once.clone()
        };
        let (plan, _) = LoopPlan::choose(&delta, &bbox, &upper_list, n);
        assert_eq!(plan.kind, LoopKind::LaneGather);

        let f32 = FluidSettings {
            pair_precision: PairPrecision::F32,
            ..settings.clone()
        };
        let (plan, _) = LoopPlan::choose(&f32, &bbox, &gather_list, n);
        assert_eq!((plan.kind, plan.simd), (LoopKind::F32Gather, cpu));
        assert!(plan.to_string().starts_with("gather in lanes, f32, "));
    }
}
