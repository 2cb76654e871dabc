//! The Shepard filter (Eq. 7–8) next to a `Pressure` floor. The fluid's own
//! sums see only the water above a bottom particle, which is lighter, so the
//! paper's filter lowers the bottom row's density and the water settles onto
//! the floor a little at every application (docs/waves.md, "The mean
//! level"). With `pressure_walls_in_filter` the wall's dummy particles fill
//! the kernel with the density of the pressure they extrapolate, and a
//! column at rest keeps its bottom densities.

mod common;

use common::{G, hydrostatic_block};
use sph_bodies::fluid::kernels::{DVec2, GridBox};
use sph_bodies::fluid::shepard::shepard_sums;
use sph_bodies::fluid::{Coupling, FluidSettings, NeighbourCache, Stage, Tait};
use sph_bodies::{Bodies, BodySpec, BoundarySettings, ForceLaw, Shape, Surface};

const DX: f64 = 0.01;
const W: f64 = 0.4;
const D: f64 = 0.2;
const FLOOR: f64 = 0.5 * DX;

/// The largest change of a bottom-row density (kg/m³) that one application
/// of the filter makes, with the walls in its sums or not.
fn bottom_row_change(walls_in_filter: bool) -> f64 {
    let settings = FluidSettings {
        dx: DX,
        ..FluidSettings::default()
    };
    let particles = hydrostatic_block(
        &settings,
        DVec2::splat(FLOOR),
        DVec2::new(W - FLOOR, FLOOR + D),
    );
    // Three rows continuing the lattice into the floor and the side walls.
    let points = vec![
        DVec2::new(FLOOR, 2.0 * D),
        DVec2::splat(FLOOR),
        DVec2::new(W - FLOOR, FLOOR),
        DVec2::new(W - FLOOR, 2.0 * D),
    ];
    let tank = BodySpec {
        surface: Surface::SolidRight,
        layers: 3,
        ..BodySpec::wall("tank", Shape::Polyline { points }, ForceLaw::Pressure)
    };
    let boundary = BoundarySettings {
        pressure_walls_in_filter: walls_in_filter,
        ..BoundarySettings::for_depth(D, G)
    };
    let bodies = Bodies::new(boundary, &settings, vec![tank]).unwrap();
    let bbox = GridBox::new(DVec2::new(-0.1, -0.1), DVec2::new(W + 0.1, 3.0 * D));
    let mut cache = NeighbourCache::new(bbox, 2.0 * settings.h(), 0.0).unwrap();
    cache.rebuild(&particles.pos).unwrap();
    let tait = Tait::new(settings.rho0, settings.c0, settings.gamma);
    let pressure: Vec<f64> = particles.rho.iter().map(|&r| tait.pressure(r)).collect();
    let mut sums = Vec::new();
    shepard_sums(
        settings.kernel,
        settings.h(),
        None,
        &particles,
        cache.list(),
        &bbox,
        &mut sums,
    );
    let stage = Stage {
        time: 0.0,
        index: 0,
        particles: &particles,
        pressure: &pressure,
        grid: cache.grid(),
        bbox: &bbox,
        settings: &settings,
        previous_accel: &[],
        reference: &[],
    };
    bodies.add_shepard_sums(&stage, &mut sums);
    // The bottom row away from the side walls' corners.
    (0..particles.len())
        .filter(|&k| {
            let x = particles.pos[k];
            x.y < FLOOR + DX && (x.x - 0.5 * W).abs() < 0.25 * W
        })
        .map(|k| sums[k].density() - particles.rho[k])
        .fold(
            0.0,
            |worst: f64, d| if d.abs() > worst.abs() { d } else { worst },
        )
}

/// Without the walls the paper's filter lowers the bottom row (measured
/// −0.080 kg/m³ here, the density of water some millimetres higher up); the
/// check asks for at least −0.05, so a filter that stopped seeing the bias
/// would fail it. With the walls the change must be under a tenth of that
/// (measured +0.0007): the dummies' extrapolated pressures are the
/// hydrostatic ones up to the extrapolation's error.
#[test]
fn pressure_walls_in_the_filter_keep_the_bottom_densities() {
    let without = bottom_row_change(false);
    let with = bottom_row_change(true);
    println!("bottom-row density change: without walls {without:.4}, with {with:.4} kg/m³");
    assert!(
        without < -0.05,
        "the paper's filter lowered it by {without}"
    );
    assert!(
        with.abs() < 0.1 * without.abs(),
        "with the walls it still moved by {with} (without: {without})"
    );
}
