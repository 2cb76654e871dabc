//! Archimedes: a free-floating box of density 500 kg/m³ with heave only
//! settles at the draft M/(ρB). Both force laws.

mod common;

use common::{G, hydrostatic_block, laws, setup, tank_walls};
use sph_bodies::fluid::kernels::DVec2;
use sph_bodies::fluid::{FluidSettings, Viscosity};
use sph_bodies::{BodySpec, BoundarySettings, Dof, ForceLaw, Shape, Surface};

const DX: f64 = 0.01;
/// Tank width: the box's sides then fall half-way between fluid columns.
const W: f64 = 0.61;
const D: f64 = 0.2;
const FLOOR: f64 = 0.5 * DX;
const SURFACE: f64 = FLOOR + D;
const B: f64 = 0.2;
const HEIGHT: f64 = 0.1;
const DENSITY: f64 = 500.0;

/// The free-surface height away from the box: the top particle of every
/// dx-wide column more than 3 dx from the hull and the walls, plus dx/2, averaged.
fn mean_level(pos: &[DVec2]) -> f64 {
    let columns = (W / DX).round() as usize;
    let mut top = vec![f64::MIN; columns];
    for p in pos {
        let c = ((p.x / DX).floor() as usize).min(columns - 1);
        top[c] = top[c].max(p.y);
    }
    let far: Vec<f64> = (0..columns)
        .filter(|&c| {
            let x = (c as f64 + 0.5) * DX;
            (x - 0.5 * W).abs() > 0.5 * B + 3.0 * DX && x > 3.0 * DX && x < W - 3.0 * DX
        })
        .map(|c| top[c] + 0.5 * DX)
        .collect();
    far.iter().sum::<f64>() / far.len() as f64
}

/// Tolerance 3% of the draft (1.5 mm, 0.15 dx), the figure, for the
/// unmodified law (measured +0.9%) and the relative form of Eq. 17, whose
/// added term vanishes at rest. The modified law's extra term of Eq. 17,
/// `(g − a_i) W_bi m_i/ρ_i`, loads the hull with the weight of the water
/// within 2h *below* it as well as beside it, so the box floats deeper:
/// measured +7.3%. It is held to 10% so that a change shows, and the
/// difference is reported in docs/bodies.md.
#[test]
fn floating_box_settles_at_the_archimedes_draft() {
    let mass = DENSITY * B * HEIGHT;
    let draft = mass / (1000.0 * B);
    let relative = ("modified-relative", ForceLaw::modified_relative(1.10));
    for (name, law) in laws().into_iter().chain([relative]) {
        let settings = FluidSettings {
            dx: DX,
            c0: 20.0,
            viscosity: Viscosity::Artificial { alpha: 0.1 },
            ..FluidSettings::default()
        };
        // The box starts at its expected draft; the water it displaces is removed.
        let bottom = SURFACE - draft;
        let hull = Shape::Box {
            min: DVec2::new(0.5 * (W - B), bottom),
            max: DVec2::new(0.5 * (W + B), bottom + HEIGHT),
        };
        let mut particles = hydrostatic_block(
            &settings,
            DVec2::splat(FLOOR),
            DVec2::new(W - FLOOR, SURFACE),
        );
        let keep: Vec<bool> = particles.pos.iter().map(|p| !hull.contains(*p)).collect();
        for field in [&mut particles.pos, &mut particles.vel] {
            let mut k = keep.iter();
            field.retain(|_| *k.next().unwrap());
        }
        for field in [&mut particles.rho, &mut particles.mass] {
            let mut k = keep.iter();
            field.retain(|_| *k.next().unwrap());
        }
        particles.id = (0..particles.pos.len() as u32).collect();
        let body = BodySpec {
            name: "box".into(),
            dof: Dof::Heave,
            mass,
            surface: Surface::SolidInside,
            // α = g T for a hull at draft T (see BodySpec::alpha).
            alpha: Some(G * draft),
            ..BodySpec::wall("box", hull, law)
        };
        let (mut solver, mut bodies) = setup(
            settings,
            BoundarySettings::for_depth(D, G),
            particles,
            vec![tank_walls(W, 2.0 * D, law), body],
            DVec2::new(-0.1, -0.1),
            DVec2::new(W + 0.1, 3.0 * D),
        );
        let mut drafts = Vec::new();
        while solver.clock().time < 1.5 {
            solver.step(&mut bodies).unwrap();
            if solver.clock().time > 1.0 && solver.clock().step % 20 == 0 {
                let level = mean_level(&solver.particles().pos);
                let cog = bodies.body("box").unwrap().state.cog;
                drafts.push(level - (cog.y - 0.5 * HEIGHT));
            }
        }
        let measured = drafts.iter().sum::<f64>() / drafts.len() as f64;
        let err = (measured - draft) / draft;
        println!(
            "{name}: draft {measured:.5} m vs M/(ρB) = {draft:.5} m ({:+.2}%)",
            100.0 * err
        );
        let tolerance = match law {
            ForceLaw::Unmodified => 0.03,
            ForceLaw::ModifiedAsPrinted { .. } => 0.10,
            ForceLaw::ModifiedRelative { .. } => 0.03,
            ForceLaw::Pressure => unreachable!("a floating body cannot have Pressure walls"),
        };
        assert!(
            err.abs() < tolerance,
            "{name}: draft off by {:.1}%",
            100.0 * err
        );
    }
}
