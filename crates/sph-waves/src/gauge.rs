//! Free-surface gauges.

use glam::DVec2;
use sph_bodies::fluid::kernels::{CellGrid, Kernel};

/// The free-surface height on the vertical line at `x`: the highest `y` in
/// `[y_min, y_max]` where the kernel-interpolated fluid fraction
/// `C(y) = Σ_j (m_j/ρ_j) W(|r − r_j|)` crosses 0.5, found by scanning down in
/// steps of `dy` from `y_max` and interpolating linearly between the two
/// samples that bracket the crossing. `None` when the line is dry.
///
/// For a flat surface of particles on a lattice of spacing dx whose top row
/// sits dx/2 below the surface, `C` falls through 0.5 within a few per cent
/// of dx of it (tested).
#[allow(clippy::too_many_arguments)]
pub fn surface_height<K: Kernel>(
    kernel: &K,
    x: f64,
    y_min: f64,
    y_max: f64,
    dy: f64,
    positions: &[DVec2],
    volumes: &[f64],
    grid: &CellGrid,
) -> Option<f64> {
    let fraction = |y: f64| {
        let mut c = 0.0;
        grid.for_each_within(
            positions,
            DVec2::new(x, y),
            kernel.support_radius(),
            |j, _, r| {
                c += volumes[j] * kernel.value(r);
            },
        );
        c
    };
    let n = ((y_max - y_min) / dy).ceil().max(1.0) as usize;
    let mut above = (y_max, fraction(y_max));
    for k in 1..=n {
        let y = (y_max - k as f64 * dy).max(y_min);
        let c = fraction(y);
        if c >= 0.5 {
            let (ya, ca) = above;
            if ca >= 0.5 {
                return Some(ya); // wet to the top of the scan
            }
            return Some(y + (ya - y) * (c - 0.5) / (c - ca));
        }
        above = (y, c);
    }
    None
}
