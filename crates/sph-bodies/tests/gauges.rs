//! The point gauges (`sph_bodies::gauge`) on fields whose interpolant is known.

use approx::assert_abs_diff_eq;
use glam::DVec2;
use sph_bodies::fluid::kernels::{CellGrid, CubicSpline, GridBox, Kernel};
use sph_bodies::gauge::{pressure_at, velocity_at};

/// A 40 × 40 lattice of spacing dx on [0, 1]², with h = 1.33 dx.
fn lattice() -> (Vec<DVec2>, CubicSpline, CellGrid) {
    let (n, dx) = (40, 1.0 / 40.0);
    let pos: Vec<DVec2> = (0..n * n)
        .map(|k| DVec2::new((k % n) as f64 + 0.5, (k / n) as f64 + 0.5) * dx)
        .collect();
    let kernel = CubicSpline::new(1.33 * dx);
    let bbox = GridBox::new(DVec2::splat(-0.1), DVec2::splat(1.1));
    let grid = CellGrid::build(bbox, kernel.support_radius(), &pos).expect("lattice fits");
    (pos, kernel, grid)
}

#[test]
fn a_uniform_flow_is_read_exactly_and_a_dry_point_reads_none() {
    let (pos, kernel, grid) = lattice();
    let vel = vec![DVec2::new(0.3, -1.2); pos.len()];
    // Anywhere, even near the edge where the support is cut: Shepard
    // normalisation reproduces a constant to rounding.
    for p in [
        DVec2::new(0.5, 0.5),
        DVec2::new(0.013, 0.77),
        DVec2::new(0.99, 0.99),
    ] {
        let v = velocity_at(&kernel, p, &pos, &vel, &grid).expect("wet");
        assert_abs_diff_eq!(v.x, 0.3, epsilon = 1e-12);
        assert_abs_diff_eq!(v.y, -1.2, epsilon = 1e-12);
    }
    assert!(velocity_at(&kernel, DVec2::new(1.09, 0.5), &pos, &vel, &grid).is_none());
}

#[test]
fn a_linear_field_is_exact_where_the_lattice_is_symmetric() {
    let (pos, kernel, grid) = lattice();
    // u = y (a shear flow) and p = 2 + 3x.
    let vel: Vec<DVec2> = pos.iter().map(|p| DVec2::new(p.y, 0.0)).collect();
    let pressure: Vec<f64> = pos.iter().map(|p| 2.0 + 3.0 * p.x).collect();
    // Interior points that are centres of symmetry of the lattice (a particle
    // or a cell centre): the weights are symmetric, so the first moment
    // cancels and a linear field is reproduced to rounding.
    for p in [
        DVec2::new(0.5, 0.5),
        DVec2::new(0.3125, 0.6875),
        DVec2::new(0.25, 0.75),
    ] {
        let v = velocity_at(&kernel, p, &pos, &vel, &grid).expect("wet");
        assert_abs_diff_eq!(v.x, p.y, epsilon = 1e-12);
        let q = pressure_at(&kernel, p, &pos, &pressure, &grid).expect("wet");
        assert_abs_diff_eq!(q, 2.0 + 3.0 * p.x, epsilon = 1e-12);
    }
}
