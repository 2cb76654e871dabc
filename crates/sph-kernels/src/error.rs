//! Errors of the neighbour search.

use glam::DVec2;
use thiserror::Error;

/// What can go wrong when particles are binned or searched.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NeighbourError {
    /// A particle lies outside the grid's box along a non-periodic axis.
    ///
    /// The grid does not grow: in a bounded flume a particle out of the box
    /// has escaped through a wall, which is a blow-up the caller must report.
    #[error(
        "particle {index} at ({x:.6}, {y:.6}) m is outside the search box \
         [{min_x:.6}, {max_x:.6}] × [{min_y:.6}, {max_y:.6}] m; it has left the domain",
        x = position.x, y = position.y, min_x = min.x, max_x = max.x, min_y = min.y, max_y = max.y
    )]
    OutsideBox {
        /// Index of the particle in the array passed to the search.
        index: usize,
        /// Its position.
        position: DVec2,
        /// Lower corner of the box.
        min: DVec2,
        /// Upper corner of the box.
        max: DVec2,
    },

    /// A particle position is NaN or infinite.
    #[error("particle {index} has a non-finite position ({x}, {y})", x = position.x, y = position.y)]
    NonFinite {
        /// Index of the particle.
        index: usize,
        /// Its position.
        position: DVec2,
    },

    /// The box or search radius cannot make a grid.
    #[error("invalid search grid: {0}")]
    InvalidGrid(String),

    /// More particles than a `u32` index can address.
    #[error("{0} particles exceed the neighbour search's limit of u32::MAX")]
    TooManyParticles(usize),
}
