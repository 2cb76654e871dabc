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
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    radius: f64,
    offsets: Vec<u32>,
    indices: Vec<u32>,
    /// Each block's counts and neighbours, kept between rebuilds so that a
    /// rebuild allocates nothing once the sizes have settled.
    blocks: Vec<BlockList>,
}

/// The neighbours found for one block of [`BLOCK`] particles.
#[derive(Debug, Clone, Default)]
struct BlockList {
    counts: Vec<u32>,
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
                if bbox.is_periodic() {
                    collect_block::<true>(grid, positions, first, chunk, r2_max, block);
                } else {
                    collect_block::<false>(grid, positions, first, chunk, r2_max, block);
                }
            });

        let total: usize = self.blocks.iter().map(|b| b.len).sum();
        if total >= u32::MAX as usize {
            return Err(NeighbourError::TooManyParticles(total));
        }
        // Concatenate in parallel: each block writes its own slices of the
        // CSR arrays (growing them writes only the new tail).
        self.offsets.resize(positions.len() + 1, 0);
        self.indices.resize(total, 0);
        self.offsets[0] = 0;
        // (offsets, indices, first index) of each block.
        let mut parts = Vec::with_capacity(nblocks);
        let (mut offsets_rest, mut indices_rest) = (&mut self.offsets[1..], &mut self.indices[..]);
        let mut start = 0u32;
        for block in &self.blocks {
            let (o, o_rest) = offsets_rest.split_at_mut(block.counts.len());
            let (ix, ix_rest) = indices_rest.split_at_mut(block.len);
            parts.push((o, ix, start));
            start += block.len as u32;
            (offsets_rest, indices_rest) = (o_rest, ix_rest);
        }
        self.blocks
            .par_iter()
            .zip(parts)
            .for_each(|(block, (offsets, indices, start))| {
                let mut running = start;
                for (o, &c) in offsets.iter_mut().zip(&block.counts) {
                    running += c;
                    *o = running;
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
fn collect_block<const PERIODIC: bool>(
    grid: &CellGrid,
    positions: &[DVec2],
    first: u32,
    chunk: &[DVec2],
    r2_max: f64,
    block: &mut BlockList,
) {
    let bbox = grid.bbox();
    let sorted = grid.sorted_indices();
    let found = &mut block.found;
    block.counts.clear();
    // Whether this clone was compiled for AVX2 (and so the CPU has it).
    #[cfg(target_arch = "x86_64")]
    let avx2 = !PERIODIC && target_cfg_f!(target_feature = "avx2");
    // `found` past `len` is scratch space: it grows when a particle's
    // candidates might not fit.
    let mut len = 0;
    for (i, &pi) in (first..).zip(chunk) {
        let before = len;
        for range in grid.stencil_ranges(pi).as_slice() {
            let candidates = &sorted[range.clone()];
            let need = len + candidates.len() + within_radius::SLACK;
            if found.len() < need {
                found.resize(need.max(2 * found.len()), 0);
            }
            let slots = &mut found[len..];
            #[cfg(target_arch = "x86_64")]
            if avx2 {
                // SAFETY: this clone was compiled for, and chosen on, a CPU
                // with AVX2; `slots` holds the candidates and the slack.
                len += unsafe {
                    within_radius::append_within_avx2(positions, candidates, pi, i, r2_max, slots)
                };
                continue;
            }
            let image = |d| if PERIODIC { bbox.min_image(d) } else { d };
            len += within_radius::append_within_image(
                positions, candidates, pi, i, r2_max, slots, image,
            );
        }
        block.counts.push((len - before) as u32);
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
