//! Helpers shared by the bodies' integration tests.
#![allow(dead_code)]

use sph_bodies::fluid::kernels::{DVec2, GridBox};
use sph_bodies::fluid::{FluidSettings, Particles, Solver, Tait};
use sph_bodies::{Bodies, BodySpec, BoundarySettings, ForceLaw, Shape, lattice_in_box};

pub const G: f64 = 9.81;

/// Both force laws, as the paper compares them.
pub fn laws() -> [(&'static str, ForceLaw); 2] {
    [
        ("unmodified", ForceLaw::Unmodified),
        ("modified", ForceLaw::Modified { phi: 1.10 }),
    ]
}

/// Fluid particles filling `[min, max]`, with densities in hydrostatic
/// balance below the free surface at `max.y` (Eq. 9 inverted).
pub fn hydrostatic_block(settings: &FluidSettings, min: DVec2, max: DVec2) -> Particles {
    let pos = lattice_in_box(min, max, settings.dx);
    let n = pos.len();
    let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
    let mut p = Particles::uniform(
        pos,
        vec![DVec2::ZERO; n],
        settings.rho0,
        settings.particle_mass(),
    );
    for (rho, x) in p.rho.iter_mut().zip(&p.pos) {
        *rho = eos.density(settings.rho0 * G * (max.y - x.y));
    }
    p
}

/// An open-topped tank: left wall, floor and right wall, `width` wide and `height` tall.
pub fn tank_walls(width: f64, height: f64, law: ForceLaw) -> BodySpec {
    let shape = Shape::Polyline {
        points: vec![
            DVec2::new(0.0, height),
            DVec2::ZERO,
            DVec2::new(width, 0.0),
            DVec2::new(width, height),
        ],
    };
    BodySpec::wall("tank", shape, law)
}

/// A solver and its bodies for fluid `particles` in a box around the tank.
pub fn setup(
    settings: FluidSettings,
    boundary: BoundarySettings,
    particles: Particles,
    specs: Vec<BodySpec>,
    box_min: DVec2,
    box_max: DVec2,
) -> (Solver, Bodies) {
    let bodies = Bodies::new(boundary, &settings, specs).unwrap();
    let solver = Solver::new(settings, GridBox::new(box_min, box_max), particles).unwrap();
    (solver, bodies)
}
