//! The free-surface gauge on a still tank and on a prescribed wavy surface.

use sph_waves::bodies::fluid::kernels::{CellGrid, CubicSpline, DVec2, GridBox, Kernel};
use sph_waves::gauge::surface_height;

const DX: f64 = 0.01;

/// Lattice particles (cell centres) below `surface(x)`, volume dx² each.
fn water(surface: impl Fn(f64) -> f64) -> (Vec<DVec2>, Vec<f64>) {
    let mut pos = Vec::new();
    for i in 0..200 {
        for j in 0..80 {
            let p = DVec2::new((i as f64 + 0.5) * DX, (j as f64 + 0.5) * DX);
            if p.y < surface(p.x) {
                pos.push(p);
            }
        }
    }
    let vol = vec![DX * DX; pos.len()];
    (pos, vol)
}

fn gauge_at(x: f64, pos: &[DVec2], vol: &[f64]) -> f64 {
    let kernel = CubicSpline::new(1.33 * DX);
    let grid = CellGrid::build(
        GridBox::new(DVec2::splat(-0.1), DVec2::new(2.1, 1.0)),
        kernel.support_radius(),
        pos,
    )
    .unwrap();
    surface_height(&kernel, x, 0.0, 0.9, DX / 4.0, pos, vol, &grid).unwrap()
}

/// A flat surface at 0.5 m: the gauge reads it to 0.1 dx anywhere away from the ends.
#[test]
fn still_surface_is_read_to_a_tenth_of_dx() {
    let (pos, vol) = water(|_| 0.5);
    for x in [0.3, 0.735, 1.0, 1.52] {
        let y = gauge_at(x, &pos, &vol);
        assert!((y - 0.5).abs() < 0.1 * DX, "x = {x}: {y}");
    }
}

/// A prescribed surface 0.5 + 0.03 sin(2πx/0.8): the gauge follows it to
/// 0.3 dx (measured 0.23 dx). The lattice itself places each column's
/// water edge anywhere in the dx below the surface, up to dx/2 from it on
/// average over a kernel's width; the kernel average brings that down.
#[test]
fn prescribed_wavy_surface_is_followed() {
    let eta = |x: f64| 0.5 + 0.03 * (2.0 * std::f64::consts::PI * x / 0.8).sin();
    let (pos, vol) = water(eta);
    let mut worst: f64 = 0.0;
    for k in 0..30 {
        let x = 0.2 + 0.05 * k as f64;
        worst = worst.max((gauge_at(x, &pos, &vol) - eta(x)).abs());
    }
    println!("worst gauge error {:.3} dx", worst / DX);
    assert!(worst < 0.3 * DX, "worst error {worst}");
}
