//! Pressure on a body, as the paper's Section 4.2 measures it.

use glam::DVec2;
use sph_fluid::kernels::{CellGrid, Kernel};

/// The Shepard-weighted fluid pressure at a point (a solid particle or any
/// point on a hull): `P_s = Σ_f P_f W_sf / Σ_f W_sf` over the fluid particles
/// within the kernel's support. `None` when no fluid is near (a dry gauge).
pub fn pressure_at<K: Kernel>(
    kernel: &K,
    point: DVec2,
    positions: &[DVec2],
    pressure: &[f64],
    grid: &CellGrid,
) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    grid.for_each_within(positions, point, kernel.support_radius(), |j, _, r| {
        let w = kernel.value(r);
        num += pressure[j] * w;
        den += w;
    });
    (den > 0.0).then(|| num / den)
}

/// The Shepard-weighted fluid velocity at a point, `Σ_f v_f W / Σ_f W`, the
/// same interpolation as [`pressure_at`]: used for velocity profiles (the
/// cavity's centrelines). `None` when no fluid is within the kernel's reach.
pub fn velocity_at<K: Kernel>(
    kernel: &K,
    point: DVec2,
    positions: &[DVec2],
    velocity: &[DVec2],
    grid: &CellGrid,
) -> Option<DVec2> {
    let (mut num, mut den) = (DVec2::ZERO, 0.0);
    grid.for_each_within(positions, point, kernel.support_radius(), |j, _, r| {
        let w = kernel.value(r);
        num += velocity[j] * w;
        den += w;
    });
    (den > 0.0).then(|| num / den)
}
