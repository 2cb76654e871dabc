//! Helpers shared by the bodies' integration tests.
#![allow(dead_code)]

use sph_bodies::fluid::kernels::{DVec2, GridBox};
use sph_bodies::fluid::{FluidSettings, Particles, Solver};
use sph_bodies::force_law::Eq17Acceleration;
use sph_bodies::{Bodies, BodySpec, BoundarySettings, ForceLaw};

pub const G: f64 = 9.81;

/// Both force laws, as the paper compares them, and the modified one with
/// the current evaluation's `a_i` in Eq. 17.
pub fn laws() -> [(&'static str, ForceLaw); 3] {
    [
        ("unmodified", ForceLaw::Unmodified),
        ("modified", ForceLaw::modified(1.10)),
        (
            "modified-consistent",
            ForceLaw::ModifiedAsPrinted {
                phi: 1.10,
                acceleration: Eq17Acceleration::Consistent,
            },
        ),
    ]
}

/// Fluid filling `[min, max]` in hydrostatic balance under `G`.
pub fn hydrostatic_block(settings: &FluidSettings, min: DVec2, max: DVec2) -> Particles {
    sph_bodies::scenes::hydrostatic_block(settings, min, max, G)
}

/// An open-topped tank `width` wide and `height` tall.
pub fn tank_walls(width: f64, height: f64, law: ForceLaw) -> BodySpec {
    sph_bodies::scenes::open_tank(width, height, law)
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
