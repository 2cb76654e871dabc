//! Rows of wall particles (`BodySpec::layers`) and the wall's share of the
//! particle concentration gradient that shifting follows.

use glam::DVec2;
use sph_bodies::fluid::kernels::{CellGrid, CubicSpline, GridBox, Kernel};
use sph_bodies::fluid::{Coupling, FluidSettings, Particles, Stage};
use sph_bodies::{Bodies, BodySpec, BoundarySettings, ForceLaw, Shape, Surface};

const DX: f64 = 0.02;

fn settings() -> FluidSettings {
    FluidSettings {
        dx: DX,
        rho0: 1.0,
        ..FluidSettings::default()
    }
}

/// A floor along y = 0 with the solid below it, `layers` rows deep.
fn floor(layers: usize) -> BodySpec {
    BodySpec {
        surface: Surface::SolidRight,
        layers,
        ..BodySpec::wall(
            "floor",
            Shape::Polyline {
                points: vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0)],
            },
            ForceLaw::Unmodified,
        )
    }
}

#[test]
fn each_row_lies_one_spacing_deeper_into_the_solid() {
    let bodies = Bodies::new(BoundarySettings::default(), &settings(), vec![floor(3)]).unwrap();
    let pos = &bodies.particles().pos;
    // 1 m at spacing dx/β = 0.01: 101 particles a row.
    assert_eq!(pos.len(), 3 * 101);
    for (row, depth) in [0.5, 1.5, 2.5].into_iter().enumerate() {
        for p in &pos[row * 101..(row + 1) * 101] {
            assert!((p.y + depth * DX).abs() < 1e-12, "row {row}: {p}");
        }
    }
}

#[test]
fn extra_rows_need_to_know_where_the_solid_is() {
    let on_outline = BodySpec {
        surface: Surface::OnOutline,
        ..floor(2)
    };
    let err = Bodies::new(BoundarySettings::default(), &settings(), vec![on_outline]).unwrap_err();
    assert!(err.to_string().contains("layers"), "{err}");
    assert!(Bodies::new(BoundarySettings::default(), &settings(), vec![floor(0)]).is_err());
}

/// `∇C_y` of the fluid's first row above the floor (mid-span), fluid only
/// and with the wall's share added.
fn first_row_gradient(layers: usize) -> (f64, f64) {
    let s = settings();
    let (nx, ny) = (50, 20);
    let pos: Vec<DVec2> = (0..nx * ny)
        .map(|k| DVec2::new((k % nx) as f64 + 0.5, (k / nx) as f64 + 0.5) * DX)
        .collect();
    let particles = Particles::uniform(pos.clone(), vec![DVec2::ZERO; pos.len()], 1.0, DX * DX);
    let kernel = CubicSpline::new(s.h());
    let bbox = GridBox::new(DVec2::splat(-0.1), DVec2::new(1.1, 0.5));
    let grid = CellGrid::build(bbox, kernel.support_radius(), &pos).unwrap();
    // The fluid's own sum, by brute force.
    let mut grad: Vec<DVec2> = pos
        .iter()
        .map(|&x_i| {
            pos.iter()
                .map(|&x_j| {
                    let r = (x_i - x_j).length();
                    kernel.gradient(x_i - x_j, r) * (DX * DX)
                })
                .sum()
        })
        .collect();
    let middle = nx / 2; // first row, x = 0.51
    let fluid_only = grad[middle].y;
    let bodies = Bodies::new(BoundarySettings::default(), &s, vec![floor(layers)]).unwrap();
    let pressure = vec![0.0; pos.len()];
    let stage = Stage {
        time: 0.0,
        index: 0,
        particles: &particles,
        pressure: &pressure,
        grid: &grid,
        bbox: &bbox,
        settings: &s,
        previous_accel: &[],
        reference: &[],
    };
    bodies.add_concentration_gradient(&stage, &mut grad);
    (fluid_only, grad[middle].y)
}

#[test]
fn a_deep_wall_completes_the_concentration_so_shifting_leaves_the_first_row_alone() {
    let (fluid_only, one) = first_row_gradient(1);
    let (_, three) = first_row_gradient(3);
    println!("first-row ∇C_y: fluid only {fluid_only:.3}/m, 1 row {one:.3}/m, 3 rows {three:.3}/m");
    // The fluid alone: C falls towards the wall by about half over one
    // spacing, so ∇C ≈ 0.5/dx = 25 /m points away from it and shifting
    // (δr = −D ∇C) pulls the row into the wall.
    assert!(fluid_only > 10.0, "{fluid_only}");
    // Three rows reach past the kernel's 2.66 dx: the lattice continues into
    // the wall at the fluid's own volume density, and what is left is the
    // quadrature difference of the finer wall spacing (0.5% measured).
    assert!(three.abs() < 0.02 * fluid_only, "{three}");
    // One row covers only the nearest spacing of the support.
    assert!(one.abs() > three.abs());
}
