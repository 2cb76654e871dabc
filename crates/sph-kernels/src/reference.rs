//! The naive O(N²) neighbour search, the reference the fast search is
//! tested against. Do not use it in a solver.

use crate::GridBox;
use glam::DVec2;

/// For each particle, the sorted indices of all other particles `j` with
/// minimum-image distance `|r_i − r_j| < radius`.
pub fn brute_force_neighbours(positions: &[DVec2], bbox: &GridBox, radius: f64) -> Vec<Vec<u32>> {
    let r2_max = radius * radius;
    positions
        .iter()
        .enumerate()
        .map(|(i, &pi)| {
            positions
                .iter()
                .enumerate()
                .filter(|&(j, &pj)| j != i && bbox.min_image(pi - pj).length_squared() < r2_max)
                .map(|(j, _)| j as u32)
                .collect()
        })
        .collect()
}
