//! The flume is the coupling a run hands the solver: each hook the bodies
//! implement must reach them through it. A hook left to the trait's
//! do-nothing default would switch a setting off without a word (it did,
//! once, for `pressure_walls_in_filter`).

use glam::DVec2;
use sph_bodies::fluid::kernels::GridBox;
use sph_bodies::fluid::shepard::ShepardSum;
use sph_bodies::fluid::{Coupling, FluidSettings, NeighbourCache, Stage, Tait};
use sph_bodies::scenes::hydrostatic_block;
use sph_bodies::{Bodies, BodySpec, BoundarySettings, ForceLaw, Shape, Surface};
use sph_waves::flume::Flume;

#[test]
fn the_flume_passes_the_walls_share_of_the_filter_and_the_shifting_on() {
    let settings = FluidSettings {
        dx: 0.02,
        ..FluidSettings::default()
    };
    let dx = settings.dx;
    let fluid = hydrostatic_block(
        &settings,
        DVec2::splat(0.5 * dx),
        DVec2::new(0.4, 0.2),
        9.81,
    );
    let floor = BodySpec {
        surface: Surface::SolidRight,
        layers: 3,
        ..BodySpec::wall(
            "floor",
            Shape::Polyline {
                points: vec![DVec2::new(0.0, 0.5 * dx), DVec2::new(0.45, 0.5 * dx)],
            },
            ForceLaw::Pressure,
        )
    };
    let boundary = BoundarySettings {
        pressure_walls_in_filter: true,
        ..BoundarySettings::for_depth(0.2, 9.81)
    };
    let bodies = Bodies::new(boundary, &settings, vec![floor]).unwrap();
    let flume = Flume::new(bodies.clone(), Vec::new(), dx);
    let bbox = GridBox::new(DVec2::new(-0.2, -0.2), DVec2::new(0.7, 0.5));
    let mut cache = NeighbourCache::new(bbox, 2.0 * settings.h(), 0.0).unwrap();
    cache.rebuild(&fluid.pos).unwrap();
    let tait = Tait::new(settings.rho0, settings.c0, settings.gamma);
    let pressure: Vec<f64> = fluid.rho.iter().map(|&r| tait.pressure(r)).collect();
    let stage = Stage {
        time: 0.0,
        index: 0,
        particles: &fluid,
        pressure: &pressure,
        grid: cache.grid(),
        bbox: &bbox,
        settings: &settings,
        previous_accel: &[],
        reference: &[],
    };
    let n = fluid.len();
    let (mut direct, mut through) = (
        vec![ShepardSum::default(); n],
        vec![ShepardSum::default(); n],
    );
    bodies.add_shepard_sums(&stage, &mut direct);
    flume.add_shepard_sums(&stage, &mut through);
    assert!(
        direct.iter().any(|s| s.volume_w > 0.0),
        "the floor added nothing"
    );
    assert_eq!(direct, through);
    let (mut direct, mut through) = (vec![DVec2::ZERO; n], vec![DVec2::ZERO; n]);
    bodies.add_concentration_gradient(&stage, &mut direct);
    flume.add_concentration_gradient(&stage, &mut through);
    assert!(
        direct.iter().any(|g| g.length() > 0.0),
        "the floor added no gradient"
    );
    assert_eq!(direct, through);
}
