//! A dense cell-linked list filled by counting sort.

use crate::{GridBox, NeighbourError, Permutation};
use glam::DVec2;
use multiversion::multiversion;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

/// Relative margin by which a cell side exceeds the search radius, so that
/// rounding in the cell index can never hide a pair closer than the radius.
const CELL_MARGIN: f64 = 1e-9;

/// Marks a particle that could not be binned in the first pass.
const BAD_CELL: u32 = u32::MAX;

/// Particles per parallel task of the binning.
const BIN_CHUNK: usize = 4096;

/// The cell of each of `positions` into `cells` ([`BAD_CELL`] for one that
/// cannot be binned), and the index of the first such one.
///
/// Compiled also for AVX2 (and AVX-512) and chosen at run time, as the list
/// build is: there the cell index's `floor` is one `vroundsd`, on baseline
/// x86-64 a library call, with the same result.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn cells_of(grid: &CellGrid, positions: &[DVec2], cells: &mut [u32]) -> Option<usize> {
    let mut first_bad = None;
    for (k, (&p, c)) in positions.iter().zip(cells.iter_mut()).enumerate() {
        *c = match grid.particle_cell(p) {
            Some(cell) => cell as u32,
            None => {
                first_bad = first_bad.or(Some(k));
                BAD_CELL
            }
        };
    }
    first_bad
}

/// A dense grid of square-ish cells with side ≥ the search radius, holding
/// the particles of each cell contiguously (a cell-linked list in CSR form).
///
/// Built by a stable counting sort: particles of one cell appear in
/// increasing index order, so everything derived from the grid is
/// deterministic and independent of the thread count. Queries visit only the
/// 3×3 block of cells around a point.
#[derive(Debug, Clone)]
pub struct CellGrid {
    bbox: GridBox,
    radius: f64,
    dims: [usize; 2],
    cell_size: DVec2,
    inv_cell_size: DVec2,
    /// `cell_start[c]..cell_start[c + 1]` is the range of `sorted` in cell `c`.
    cell_start: Vec<u32>,
    /// Particle indices ordered by cell, stable within a cell.
    sorted: Vec<u32>,
    /// The cell of each particle.
    cell_of: Vec<u32>,
    /// Changes at every rebuild (see [`CellGrid::generation`]).
    generation: u64,
}

/// Where the grids' generations come from: unique in the process.
static GENERATIONS: AtomicU64 = AtomicU64::new(0);

fn next_generation() -> u64 {
    GENERATIONS.fetch_add(1, Ordering::Relaxed)
}

impl CellGrid {
    /// An empty grid over `bbox` whose cells are at least `radius` wide.
    ///
    /// Along a periodic axis the period must be at least `2 × radius`, so that
    /// a particle sees at most one image of another.
    pub fn new(bbox: GridBox, radius: f64) -> Result<Self, NeighbourError> {
        bbox.validate()?;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(NeighbourError::InvalidGrid(format!(
                "search radius {radius} must be finite and positive"
            )));
        }
        let size = bbox.size();
        let periodic = [bbox.periodic_x, bbox.periodic_y];
        let mut dims = [1usize; 2];
        for axis in 0..2 {
            let length = size[axis];
            if periodic[axis] && length < 2.0 * radius {
                return Err(NeighbourError::InvalidGrid(format!(
                    "periodic length {length} along axis {axis} is shorter than twice the search radius {radius}"
                )));
            }
            let n = (length / (radius * (1.0 + CELL_MARGIN))).floor();
            dims[axis] = n.clamp(1.0, 1e8) as usize;
        }
        let ncells = dims[0]
            .checked_mul(dims[1])
            .filter(|&n| n < u32::MAX as usize)
            .ok_or_else(|| {
                NeighbourError::InvalidGrid(format!(
                    "{} × {} cells are too many; increase the search radius or shrink the box",
                    dims[0], dims[1]
                ))
            })?;
        let cell_size = DVec2::new(size.x / dims[0] as f64, size.y / dims[1] as f64);
        Ok(Self {
            bbox,
            radius,
            dims,
            cell_size,
            inv_cell_size: DVec2::ONE / cell_size,
            cell_start: vec![0; ncells + 1],
            sorted: Vec::new(),
            cell_of: Vec::new(),
            generation: next_generation(),
        })
    }

    /// A grid over `bbox` filled with `positions`.
    pub fn build(bbox: GridBox, radius: f64, positions: &[DVec2]) -> Result<Self, NeighbourError> {
        let mut grid = Self::new(bbox, radius)?;
        grid.rebuild(positions)?;
        Ok(grid)
    }

    /// Re-bins `positions` by counting sort, reusing the allocations.
    ///
    /// Fails on the lowest-indexed particle that is non-finite or outside the
    /// box along a non-periodic axis; the grid is then left empty.
    pub fn rebuild(&mut self, positions: &[DVec2]) -> Result<(), NeighbourError> {
        let n = positions.len();
        self.generation = next_generation();
        if n >= u32::MAX as usize {
            return Err(NeighbourError::TooManyParticles(n));
        }
        let mut cell_of = std::mem::take(&mut self.cell_of);
        cell_of.resize(n, 0);
        // One pass finds the cells and the first particle without one
        // (`reduce` combines the chunks in order, so `or` keeps the first).
        let first_bad = positions
            .par_chunks(BIN_CHUNK)
            .zip(cell_of.par_chunks_mut(BIN_CHUNK))
            .enumerate()
            .map(|(k, (p, c))| cells_of(self, p, c).map(|j| k * BIN_CHUNK + j))
            .reduce(|| None, Option::or);
        self.cell_of = cell_of;
        if let Some(bad) = first_bad {
            self.clear();
            let position = positions[bad];
            return Err(self.binning_error(bad, position));
        }

        // Counting sort: histogram, exclusive prefix sum, stable scatter.
        self.cell_start.fill(0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 1..self.cell_start.len() {
            self.cell_start[c] += self.cell_start[c - 1];
        }
        self.sorted.resize(n, 0);
        let mut next: Vec<u32> = self.cell_start[..self.cell_start.len() - 1].to_vec();
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut next[c as usize];
            self.sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
        Ok(())
    }

    fn clear(&mut self) {
        self.cell_of.clear();
        self.sorted.clear();
        self.cell_start.fill(0);
    }

    fn binning_error(&self, index: usize, position: DVec2) -> NeighbourError {
        if position.is_finite() {
            NeighbourError::OutsideBox {
                index,
                position,
                min: self.bbox.min,
                max: self.bbox.max,
            }
        } else {
            NeighbourError::NonFinite { index, position }
        }
    }

    /// The linear cell of a particle, or `None` if it cannot be binned.
    #[inline(always)]
    fn particle_cell(&self, p: DVec2) -> Option<usize> {
        let cx = self.axis_cell(p.x, 0, self.bbox.periodic_x, false)?;
        let cy = self.axis_cell(p.y, 1, self.bbox.periodic_y, false)?;
        Some(cy * self.dims[0] + cx)
    }

    /// The cell along one axis. Along a periodic axis any finite coordinate
    /// wraps. Along a bounded axis, a coordinate in `[min, max]` is binned
    /// (the top edge goes into the last cell); outside it is `None` unless
    /// `clamp` is set, as it is for query points.
    #[inline(always)]
    fn axis_cell(&self, x: f64, axis: usize, periodic: bool, clamp: bool) -> Option<usize> {
        if !x.is_finite() {
            return None;
        }
        let n = self.dims[axis] as i64;
        let (lo, hi) = (self.bbox.min[axis], self.bbox.max[axis]);
        let c = ((x - lo) * self.inv_cell_size[axis]).floor();
        if periodic {
            let c = c.clamp(-9e15, 9e15) as i64;
            return Some(c.rem_euclid(n) as usize);
        }
        if !clamp && !(lo..=hi).contains(&x) {
            return None;
        }
        Some((c.clamp(0.0, (n - 1) as f64)) as usize)
    }

    /// The ranges of [`CellGrid::sorted_indices`] holding the 3×3 block of
    /// cells around the cell containing `p`, as at most nine ranges (fewer
    /// where neighbouring cells are contiguous, at a bounded edge, or where a
    /// short periodic axis has fewer than three cells).
    #[inline(always)]
    pub fn stencil_ranges(&self, p: DVec2) -> Stencil {
        let mut stencil = Stencil::default();
        let Some([cx, cy]) = self.query_cell(p) else {
            return stencil;
        };
        let ys = axis_stencil(cy, self.dims[1], self.bbox.periodic_y);
        if !self.bbox.periodic_x {
            // A row's cells lie next to each other in the sorted array, so
            // its up to three cells are one range: two lookups a row, and the
            // same ranges as the cell-by-cell loop below would merge.
            let (x_lo, x_hi) = (cx.saturating_sub(1), (cx + 1).min(self.dims[0] - 1));
            for &y in ys.as_slice() {
                let row = y * self.dims[0];
                let range =
                    self.cell_start[row + x_lo] as usize..self.cell_start[row + x_hi + 1] as usize;
                stencil.push(range);
            }
            return stencil;
        }
        let xs = axis_stencil(cx, self.dims[0], self.bbox.periodic_x);
        for &y in ys.as_slice() {
            let row = y * self.dims[0];
            for &x in xs.as_slice() {
                let c = row + x;
                let range = self.cell_start[c] as usize..self.cell_start[c + 1] as usize;
                stencil.push(range);
            }
        }
        stencil
    }

    /// Calls `f(j, r_pj, r)` for every particle `j` with `|r_pj| < radius`,
    /// where `r_pj = p − r_j` is the minimum-image separation.
    ///
    /// `positions` must be the array the grid was built from and `radius` at
    /// most [`CellGrid::radius`]. Used for probes and gauges at arbitrary points.
    pub fn for_each_within(
        &self,
        positions: &[DVec2],
        p: DVec2,
        radius: f64,
        mut f: impl FnMut(usize, DVec2, f64),
    ) {
        debug_assert!(radius <= self.radius, "query radius exceeds the cell size");
        let r2_max = radius * radius;
        for range in self.stencil_ranges(p).as_slice() {
            for &j in &self.sorted[range.clone()] {
                let j = j as usize;
                let d = self.bbox.min_image(p - positions[j]);
                let r2 = d.length_squared();
                if r2 < r2_max {
                    f(j, d, r2.sqrt());
                }
            }
        }
    }

    /// The cell `[cx, cy]` whose 3×3 block a query at `p` visits (a point
    /// outside a bounded axis is clamped to its edge cell); `None` for a
    /// non-finite point. Two points in the same cell see the same
    /// [`CellGrid::stencil_ranges`].
    #[inline(always)]
    pub fn query_cell(&self, p: DVec2) -> Option<[usize; 2]> {
        Some([
            self.axis_cell(p.x, 0, self.bbox.periodic_x, true)?,
            self.axis_cell(p.y, 1, self.bbox.periodic_y, true)?,
        ])
    }

    /// A number that changes at every [`CellGrid::rebuild`] and that no
    /// other grid of the process has had: what a cache built on the grid's
    /// contents compares to know they are still the same.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The box the grid covers.
    pub fn bbox(&self) -> &GridBox {
        &self.bbox
    }

    /// The largest search radius the grid supports (its construction radius).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Number of cells along x and y.
    pub fn dims(&self) -> [usize; 2] {
        self.dims
    }

    /// Cell side along x and y, each ≥ [`CellGrid::radius`].
    pub fn cell_size(&self) -> DVec2 {
        self.cell_size
    }

    /// Number of particles binned.
    pub fn len(&self) -> usize {
        self.sorted.len()
    }

    /// True when no particle is binned.
    pub fn is_empty(&self) -> bool {
        self.sorted.is_empty()
    }

    /// Particle indices in cell order.
    pub fn sorted_indices(&self) -> &[u32] {
        &self.sorted
    }

    /// The linear cell index (`cy × nx + cx`) of each particle.
    pub fn cells(&self) -> &[u32] {
        &self.cell_of
    }

    /// The particles of linear cell `c`.
    pub fn cell_particles(&self, c: usize) -> &[u32] {
        &self.sorted[self.cell_start[c] as usize..self.cell_start[c + 1] as usize]
    }

    /// The permutation that sorts the particles by cell. Applying it to every
    /// per-particle array makes neighbours close in memory.
    pub fn sorting_permutation(&self) -> Permutation {
        Permutation::from_order(self.sorted.clone())
    }
}

/// Up to three distinct cells along one axis around cell `c` of `n`.
#[inline(always)]
fn axis_stencil(c: usize, n: usize, periodic: bool) -> AxisCells {
    let mut cells = AxisCells::default();
    if periodic {
        for d in [n - 1, 0, 1] {
            let x = (c + d) % n;
            if !cells.as_slice().contains(&x) {
                cells.push(x);
            }
        }
    } else {
        for x in c.saturating_sub(1)..=(c + 1).min(n - 1) {
            cells.push(x);
        }
    }
    cells
}

#[derive(Default, Clone, Copy)]
struct AxisCells {
    cells: [usize; 3],
    len: usize,
}

impl AxisCells {
    fn push(&mut self, c: usize) {
        self.cells[self.len] = c;
        self.len += 1;
    }

    fn as_slice(&self) -> &[usize] {
        &self.cells[..self.len]
    }
}

/// The ranges of the sorted index array that a query must visit: at most nine
/// cells, with ranges of cells adjacent in memory merged.
#[derive(Debug, Default, Clone)]
pub struct Stencil {
    ranges: [Range<usize>; 9],
    len: usize,
}

impl Stencil {
    fn push(&mut self, range: Range<usize>) {
        if range.is_empty() {
            return;
        }
        if self.len > 0 && self.ranges[self.len - 1].end == range.start {
            self.ranges[self.len - 1].end = range.end;
        } else {
            self.ranges[self.len] = range;
            self.len += 1;
        }
    }

    /// The ranges, in visiting order.
    pub fn as_slice(&self) -> &[Range<usize>] {
        &self.ranges[..self.len]
    }
}
