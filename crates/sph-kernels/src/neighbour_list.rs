//! The CSR neighbour list, built in parallel, with an optional Verlet skin.

use crate::{CellGrid, GridBox, NeighbourError, within_radius};
use glam::DVec2;
use multiversion::multiversion;
#[cfg(target_arch = "x86_64")]
use multiversion::target::target_cfg_f;
use rayon::prelude::*;

/// Particles per parallel work unit of the list build.
const BLOCK: usize = 1024;

/// For every particle `i`, the particles `j ≠ i` closer than the list radius,
/// stored as CSR: `indices[offsets[i]..offsets[i + 1]]`.
///
/// Each particle's list is in the grid's visiting order (cells row by row,
/// particles by index within a cell), so the list is the same for any number
/// of threads. With a skin `s` the list radius is `support + s`, and the list
/// stays valid while no particle has moved more than `s/2` since it was built
/// (see [`SkinTracker`]): one build can serve all four RK4 stages.
///
/// With [`NeighbourList::set_upper_first`] each particle's list holds its
/// neighbours `j > i` first, each part in the visiting order, so that a
/// loop that takes each pair once reads [`NeighbourList::upper`].
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    radius: f64,
    offsets: Vec<u32>,
    indices: Vec<u32>,
    /// Whether each list holds its `j > i` first.
    upper_first: bool,
    /// Where each particle's `j > i` end (absolute, into `indices`);
    /// empty unless `upper_first`.
    upper_ends: Vec<u32>,
    /// The largest `|j − i|` of any pair of an upper-first build (0
    /// without pairs or otherwise).
    span: u32,
    /// Each block's counts and neighbours, kept between rebuilds so that a
    /// rebuild allocates nothing once the sizes have settled.
    blocks: Vec<BlockList>,
}

/// The neighbours found for one block of [`BLOCK`] particles.
#[derive(Debug, Clone, Default)]
struct BlockList {
    counts: Vec<u32>,
    /// Each particle's count of neighbours `j > i` (when upper first).
    upper_counts: Vec<u32>,
    /// The block's largest `|j − i|` (when upper first).
    span: u32,
    /// Scratch for one particle's neighbours `j < i` (when upper first).
    lower: Vec<u32>,
    /// The block's neighbours are `found[..len]`; the rest is scratch
    /// space, kept between rebuilds so that it is not zeroed again.
    found: Vec<u32>,
    len: usize,
}

impl BlockList {
    /// The block's neighbours, particle by particle.
    fn neighbours(&self) -> &[u32] {
        &self.found[..self.len]
    }
}

impl NeighbourList {
    /// Builds the list of all pairs closer than `radius`, which must not
    /// exceed the grid's radius. `positions` must be the array the grid was
    /// built from.
    pub fn build(
        grid: &CellGrid,
        positions: &[DVec2],
        radius: f64,
    ) -> Result<Self, NeighbourError> {
        let mut list = Self::default();
        list.rebuild(grid, positions, radius)?;
        Ok(list)
    }

    /// Rebuilds in place, reusing the allocations.
    pub fn rebuild(
        &mut self,
        grid: &CellGrid,
        positions: &[DVec2],
        radius: f64,
    ) -> Result<(), NeighbourError> {
        if !(radius > 0.0 && radius <= grid.radius()) {
            return Err(NeighbourError::InvalidGrid(format!(
                "list radius {radius} must be positive and at most the grid radius {}",
                grid.radius()
            )));
        }
        if positions.len() != grid.len() {
            return Err(NeighbourError::InvalidGrid(format!(
                "{} positions given but the grid holds {} particles",
                positions.len(),
                grid.len()
            )));
        }
        self.radius = radius;
        let upper_first = self.upper_first;
        let r2_max = radius * radius;
        let bbox = grid.bbox();
        let nblocks = positions.len().div_ceil(BLOCK);
        self.blocks.resize_with(nblocks, BlockList::default);
        positions
            .par_chunks(BLOCK)
            .zip(self.blocks.par_iter_mut())
            .enumerate()
            .for_each(|(b, (chunk, block))| {
                let first = (b * BLOCK) as u32;
                let collect = if upper_first {
                    collect_either::<true>
                } else {
                    collect_either::<false>
                };
                collect(
                    bbox.is_periodic(),
                    grid,
                    positions,
                    first,
                    chunk,
                    r2_max,
                    block,
                );
            });
        self.span = self.blocks.iter().map(|b| b.span).max().unwrap_or(0);

        let total: usize = self.blocks.iter().map(|b| b.len).sum();
        if total >= u32::MAX as usize {
            return Err(NeighbourError::TooManyParticles(total));
        }
        // Concatenate in parallel: each block writes its own slices of the
        // CSR arrays (growing them writes only the new tail).
        self.offsets.resize(positions.len() + 1, 0);
        self.indices.resize(total, 0);
        self.offsets[0] = 0;
        self.upper_ends
            .resize(if upper_first { positions.len() } else { 0 }, 0);
        // (offsets, upper ends, indices, first index) of each block.
        let mut parts = Vec::with_capacity(nblocks);
        let (mut offsets_rest, mut indices_rest) = (&mut self.offsets[1..], &mut self.indices[..]);
        let mut ends_rest = &mut self.upper_ends[..];
        let mut start = 0u32;
        for block in &self.blocks {
            let (o, o_rest) = offsets_rest.split_at_mut(block.counts.len());
            let (ix, ix_rest) = indices_rest.split_at_mut(block.len);
            let (e, e_rest) =
                ends_rest.split_at_mut(if upper_first { block.counts.len() } else { 0 });
            parts.push((o, e, ix, start));
            start += block.len as u32;
            (offsets_rest, indices_rest, ends_rest) = (o_rest, ix_rest, e_rest);
        }
        self.blocks
            .par_iter()
            .zip(parts)
            .for_each(|(block, (offsets, ends, indices, start))| {
                let mut running = start;
                for (o, &c) in offsets.iter_mut().zip(&block.counts) {
                    running += c;
                    *o = running;
                }
                // Each particle's upper part ends `upper_count` past its start.
                let mut begin = start;
                for ((e, &c), &u) in ends.iter_mut().zip(&block.counts).zip(&block.upper_counts) {
                    *e = begin + u;
                    begin += c;
                }
                indices.copy_from_slice(block.neighbours());
            });
        Ok(())
    }

    /// The neighbours of particle `i`.
    #[inline]
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Whether the next builds put each particle's neighbours `j > i`
    /// first ([`NeighbourList::upper`]); off by default. It changes the
    /// order of each list, not its contents.
    pub fn set_upper_first(&mut self, upper_first: bool) {
        self.upper_first = upper_first;
    }

    /// Whether the list was built with its neighbours `j > i` first.
    pub fn is_upper_first(&self) -> bool {
        self.upper_first && self.upper_ends.len() == self.len()
    }

    /// The neighbours `j > i` of particle `i`, in the visiting order: the
    /// front of [`NeighbourList::neighbours`] when the list was built
    /// upper first, empty otherwise.
    #[inline]
    pub fn upper(&self, i: usize) -> &[u32] {
        match self.upper_ends.get(i) {
            Some(&end) => &self.indices[self.offsets[i] as usize..end as usize],
            None => &[],
        }
    }

    /// The largest `|j − i|` of any pair of an upper-first build (0
    /// without pairs, and not measured otherwise): particle `i`'s
    /// neighbours all lie in `i − span..=i + span`.
    pub fn span(&self) -> usize {
        self.span as usize
    }

    /// The radius the list was built with (support plus skin).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True for a list of no particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of directed pairs `(i, j)` stored.
    pub fn pair_count(&self) -> usize {
        self.indices.len()
    }

    /// CSR offsets, `len() + 1` of them.
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }

    /// CSR neighbour indices.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }
}

/// [`collect_block`] for a box periodic or not.
fn collect_either<const UPPER_FIRST: bool>(
    periodic: bool,
    grid: &CellGrid,
    positions: &[DVec2],
    first: u32,
    chunk: &[DVec2],
    r2_max: f64,
    block: &mut BlockList,
) {
    if periodic {
        collect_block::<true, UPPER_FIRST>(grid, positions, first, chunk, r2_max, block)
    } else {
        collect_block::<false, UPPER_FIRST>(grid, positions, first, chunk, r2_max, block)
    }
}

/// The neighbours of the particles `chunk` (`first`, `first + 1`, …) into
/// `block`. `PERIODIC` is [`GridBox::is_periodic`] of the grid's box: as a
/// constant it keeps the minimum image out of the candidate loop of a box
/// without periodicity, where it returns the separation unchanged.
///
/// Compiled also for AVX2 (and AVX-512) and chosen at run time: the grid
/// lookups' `floor` is an instruction there and a library call on baseline
/// x86-64, and a bounded box's candidates are tested four at a time
/// (`within_radius`), with the same list.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn collect_block<const PERIODIC: bool, const UPPER_FIRST: bool>(
    grid: &CellGrid,
    positions: &[DVec2],
    first: u32,
    chunk: &[DVec2],
    r2_max: f64,
    block: &mut BlockList,
) {
    let bbox = grid.bbox();
    let sorted = grid.sorted_indices();
    let BlockList {
        counts,
        upper_counts,
        found,
        lower,
        span,
        ..
    } = block;
    counts.clear();
    upper_counts.clear();
    *span = 0;
    // Whether this clone was compiled for AVX2 (and so the CPU has it).
    #[cfg(target_arch = "x86_64")]
    let avx2 = !PERIODIC && target_cfg_f!(target_feature = "avx2");
    // `found` past `len` is scratch space: it grows when a particle's
    // candidates might not fit. Upper first, a particle's `j < i` go to
    // `lower` and follow its `j > i` once all its cells are seen.
    let mut len = 0;
    for (i, &pi) in (first..).zip(chunk) {
        let before = len;
        let mut below = 0;
        for range in grid.stencil_ranges(pi).as_slice() {
            let candidates = &sorted[range.clone()];
            let need = len + candidates.len() + within_radius::SLACK;
            if found.len() < need {
                found.resize(need.max(2 * found.len()), 0);
            }
            let slots = &mut found[len..];
            let lower_slots: &mut [u32] = if UPPER_FIRST {
                let need = below + candidates.len() + within_radius::SLACK;
                if lower.len() < need {
                    lower.resize(need.max(2 * lower.len()), 0);
                }
                &mut lower[below..]
            } else {
                &mut []
            };
            #[cfg(target_arch = "x86_64")]
            if avx2 {
                // SAFETY: this clone was compiled for, and chosen on, a CPU
                // with AVX2; `slots` (and `lower_slots`) hold the candidates
                // and the slack.
                let (a, b) = unsafe {
                    within_radius::append_within_avx2::<UPPER_FIRST>(
                        positions,
                        candidates,
                        pi,
                        i,
                        r2_max,
                        slots,
                        lower_slots,
                    )
                };
                (len, below) = (len + a, below + b);
                continue;
            }
            let image = |d| if PERIODIC { bbox.min_image(d) } else { d };
            let (a, b) = within_radius::append_within_image::<UPPER_FIRST>(
                positions,
                candidates,
                pi,
                i,
                r2_max,
                slots,
                lower_slots,
                image,
            );
            (len, below) = (len + a, below + b);
        }
        if UPPER_FIRST {
            // The largest `j − i` of the upper part is the span: the
            // relation is symmetric, so the lower parts hold the same gaps.
            let upper = &found[before..len];
            *span = upper.iter().fold(*span, |s, &j| s.max(j - i));
            upper_counts.push((len - before) as u32);
            if found.len() < len + below {
                found.resize((len + below).max(2 * found.len()), 0);
            }
            found[len..len + below].copy_from_slice(&lower[..below]);
            len += below;
        }
        counts.push((len - before) as u32);
    }
    block.len = len;
}

/// Tracks how far particles have moved since a neighbour list was built, to
/// decide when a list with a skin must be rebuilt.
#[derive(Debug, Clone)]
pub struct SkinTracker {
    skin: f64,
    reference: Vec<DVec2>,
}

impl SkinTracker {
    /// A tracker for lists built with radius `support + skin`.
    pub fn new(skin: f64) -> Self {
        Self {
            skin: skin.max(0.0),
            reference: Vec::new(),
        }
    }

    /// The skin width.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Records the positions at which the list was built.
    pub fn record(&mut self, positions: &[DVec2]) {
        crate::parallel_copy(&mut self.reference, positions);
    }

    /// The positions recorded at the last build.
    pub fn reference(&self) -> &[DVec2] {
        &self.reference
    }

    /// The largest displacement since [`SkinTracker::record`], using the
    /// minimum image along periodic axes.
    pub fn max_displacement(&self, positions: &[DVec2], bbox: &GridBox) -> f64 {
        if positions.len() != self.reference.len() {
            return f64::INFINITY;
        }
        // Whole chunks per task and a plain loop inside: this runs at every
        // stage, and a per-element reduction cost more than the loop itself.
        const CHUNK: usize = 4096;
        positions
            .par_chunks(CHUNK)
            .zip(self.reference.par_chunks(CHUNK))
            .map(|(p, q)| {
                let (mut max, mut nan) = (0.0f64, false);
                for (&p, &q) in p.iter().zip(q) {
                    let d2 = bbox.min_image(p - q).length_squared();
                    nan |= d2.is_nan();
                    max = if d2 > max { d2 } else { max };
                }
                if nan { f64::INFINITY } else { max }
            })
            .reduce(|| 0.0, f64::max)
            .sqrt()
    }

    /// True while every pair closer than `radius − skin` at the current
    /// positions is guaranteed to be in the list: no particle has moved more
    /// than half the skin. A NaN displacement counts as invalid.
    pub fn is_valid(&self, positions: &[DVec2], bbox: &GridBox) -> bool {
        self.allows(self.max_displacement(positions, bbox))
    }

    /// [`SkinTracker::is_valid`] for a largest displacement the caller has
    /// computed itself (as [`SkinTracker::max_displacement`] does).
    pub fn allows(&self, max_displacement: f64) -> bool {
        max_displacement <= 0.5 * self.skin
    }
}
