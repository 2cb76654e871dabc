//! The CSR neighbour list, built in parallel, with an optional Verlet skin.

use crate::{CellGrid, GridBox, NeighbourError};
use glam::DVec2;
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
    found: Vec<u32>,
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
                block.counts.clear();
                block.found.clear();
                for (k, &pi) in chunk.iter().enumerate() {
                    let i = (b * BLOCK + k) as u32;
                    let before = block.found.len();
                    collect_neighbours(grid, bbox, positions, i, pi, r2_max, &mut block.found);
                    block.counts.push((block.found.len() - before) as u32);
                }
            });

        let total: usize = self.blocks.iter().map(|b| b.found.len()).sum();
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
            let (ix, ix_rest) = indices_rest.split_at_mut(block.found.len());
            parts.push((o, ix, start));
            start += block.found.len() as u32;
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
                indices.copy_from_slice(&block.found);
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

#[inline]
fn collect_neighbours(
    grid: &CellGrid,
    bbox: &GridBox,
    positions: &[DVec2],
    i: u32,
    pi: DVec2,
    r2_max: f64,
    found: &mut Vec<u32>,
) {
    let sorted = grid.sorted_indices();
    for range in grid.stencil_ranges(pi).as_slice() {
        let candidates = &sorted[range.clone()];
        // Branch-free append: every candidate is written to the next free
        // slot, which only advances for a neighbour. A data-dependent branch
        // here is mispredicted for about a third of the candidates.
        let mut len = found.len();
        found.resize(len + candidates.len(), 0);
        for &j in candidates {
            let d = bbox.min_image(pi - positions[j as usize]);
            found[len] = j;
            len += usize::from((j != i) & (d.length_squared() < r2_max));
        }
        found.truncate(len);
    }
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
