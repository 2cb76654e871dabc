//! The fluid's neighbour search: a cell grid and a skinned list, rebuilt on demand.

use sph_kernels::{CellGrid, DVec2, GridBox, NeighbourError, NeighbourList, SkinTracker};

/// The grid and neighbour list of the fluid particles, with the skin that
/// lets one build serve several stages.
#[derive(Debug, Clone)]
pub struct NeighbourCache {
    grid: CellGrid,
    list: NeighbourList,
    tracker: SkinTracker,
    radius: f64,
    builds: u64,
    fresh: bool,
}

impl NeighbourCache {
    /// A cache for kernel support `support` and skin `skin` over `bbox`.
    pub fn new(bbox: GridBox, support: f64, skin: f64) -> Result<Self, NeighbourError> {
        let radius = support + skin;
        Ok(Self {
            grid: CellGrid::new(bbox, radius)?,
            list: NeighbourList::default(),
            tracker: SkinTracker::new(skin),
            radius,
            builds: 0,
            fresh: false,
        })
    }

    /// True when the list still holds every pair within the support at `positions`.
    pub fn is_valid(&self, positions: &[DVec2]) -> bool {
        self.fresh && self.tracker.is_valid(positions, self.grid.bbox())
    }

    /// [`NeighbourCache::is_valid`] for the largest displacement since the
    /// last build, computed by the caller against [`NeighbourCache::reference`]
    /// (∞ when unknown).
    pub fn is_valid_after(&self, max_displacement: f64) -> bool {
        self.fresh && self.tracker.allows(max_displacement)
    }

    /// The largest displacement of `positions` since the last build (∞
    /// when the counts differ or one is NaN).
    pub fn max_displacement(&self, positions: &[DVec2]) -> f64 {
        self.tracker.max_displacement(positions, self.grid.bbox())
    }

    /// The positions of the last build (empty before the first).
    pub fn reference(&self) -> &[DVec2] {
        self.tracker.reference()
    }

    /// Rebuilds the grid and the list at `positions`.
    pub fn rebuild(&mut self, positions: &[DVec2]) -> Result<(), NeighbourError> {
        self.bin(positions)?;
        self.build_list(positions)
    }

    /// Bins `positions` into the grid only, so that the sorting permutation
    /// can be read before the list is built. The cache is stale until
    /// [`NeighbourCache::build_list`] at the same positions.
    pub fn bin(&mut self, positions: &[DVec2]) -> Result<(), NeighbourError> {
        self.fresh = false;
        self.grid.rebuild(positions)
    }

    /// Builds the list from the grid, which must have been binned at
    /// `positions` by the last [`NeighbourCache::bin`].
    pub fn build_list(&mut self, positions: &[DVec2]) -> Result<(), NeighbourError> {
        self.fresh = false;
        self.list.rebuild(&self.grid, positions, self.radius)?;
        self.tracker.record(positions);
        self.builds += 1;
        self.fresh = true;
        Ok(())
    }

    /// Rebuilds only if the skin has been used up. Returns whether it rebuilt.
    pub fn refresh(&mut self, positions: &[DVec2]) -> Result<bool, NeighbourError> {
        if self.is_valid(positions) {
            return Ok(false);
        }
        self.rebuild(positions)?;
        Ok(true)
    }

    /// Whether the list's builds put each particle's neighbours `j > i`
    /// first ([`NeighbourList::set_upper_first`]); marks the cache stale.
    pub fn set_upper_first(&mut self, upper_first: bool) {
        self.list.set_upper_first(upper_first);
        self.fresh = false;
    }

    /// Marks the cache stale (after the particles were reordered or replaced).
    pub fn invalidate(&mut self) {
        self.fresh = false;
    }

    /// The cell grid (built at the last rebuild's positions).
    pub fn grid(&self) -> &CellGrid {
        &self.grid
    }

    /// The neighbour list.
    pub fn list(&self) -> &NeighbourList {
        &self.list
    }

    /// The box.
    pub fn bbox(&self) -> &GridBox {
        self.grid.bbox()
    }

    /// How many times the list was built.
    pub fn builds(&self) -> u64 {
        self.builds
    }
}
