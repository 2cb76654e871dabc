//! A prescribed motion moves a body's particles exactly as given, and a free
//! body in a fluid exchanges momentum with it exactly (action and reaction).

mod common;

use common::{laws, setup};
use sph_bodies::fluid::kernels::DVec2;
use sph_bodies::fluid::{FluidSettings, IntegratorKind, Particles};
use sph_bodies::{
    BodySpec, BoundarySettings, Dof, ForceLaw, Shape, SinusoidalMotion, lattice_in_box, rotate,
};
use std::sync::Arc;

/// Every particle of a prescribed body sits at `cog(t) + local` with
/// `cog(t) = cog0 + A (sin(ωt + φ) − sin φ)`, to rounding, at the end of
/// every step; its velocity is the motion's.
#[test]
fn prescribed_motion_moves_particles_exactly() {
    let settings = FluidSettings {
        dx: 0.01,
        c0: 20.0,
        gravity: DVec2::ZERO,
        ..FluidSettings::default()
    };
    let motion = SinusoidalMotion {
        amplitude: DVec2::new(0.05, 0.0),
        period: 0.3,
        phase: 0.4,
    };
    let shape = Shape::Polyline {
        points: vec![DVec2::new(0.2, 0.0), DVec2::new(0.2, 0.3)],
    };
    let spec = BodySpec {
        dof: Dof::Prescribed(Arc::new(motion)),
        ..BodySpec::wall("paddle", shape, ForceLaw::Unmodified)
    };
    // A little water beside the paddle so the coupling does real work.
    let pos = lattice_in_box(DVec2::new(0.21, 0.005), DVec2::new(0.4, 0.1), 0.01);
    let n = pos.len();
    let particles = Particles::uniform(pos, vec![DVec2::ZERO; n], 1000.0, 0.1);
    let (mut solver, mut bodies) = setup(
        settings,
        BoundarySettings::for_depth(0.1, 9.81),
        particles,
        vec![spec],
        DVec2::splat(-0.5),
        DVec2::splat(1.0),
    );
    let local0: Vec<DVec2> = bodies.particles().local.clone();
    let cog0 = bodies.bodies()[0].cog0;
    while solver.clock().time < 1.1 * motion.period {
        solver.step(&mut bodies).unwrap();
        let t = solver.clock().time;
        let w = 2.0 * std::f64::consts::PI / motion.period;
        let expected_cog =
            cog0 + motion.amplitude * ((w * t + motion.phase).sin() - motion.phase.sin());
        let expected_vel = motion.amplitude * (w * (w * t + motion.phase).cos());
        let bp = bodies.particles();
        for (k, ((pos, vel), local)) in bp.pos.iter().zip(&bp.vel).zip(&local0).enumerate() {
            assert!(
                (*pos - (expected_cog + *local)).length() < 1e-12,
                "particle {k} at t = {t}"
            );
            assert!(
                (*vel - expected_vel).length() < 1e-12,
                "particle {k} velocity at t = {t}"
            );
        }
    }
    assert!(solver.clock().time > motion.period, "covers a whole period");
}

/// With no gravity and no walls, a free body and the fluid around it keep
/// their total linear momentum: every pair force is applied to both sides in
/// the same stages, with RK4 and with the symplectic integrator (whose
/// fluid and body take their velocities from the same midpoint stage). The
/// bound, 1e-12 of Σ m|u|, is rounding over 150 steps; a missing reaction
/// would show at the size of the body's momentum.
#[test]
fn free_body_and_fluid_conserve_momentum() {
    for integrator in [IntegratorKind::Rk4, IntegratorKind::Symplectic] {
        let more = [
            ("modified-relative", ForceLaw::modified_relative(1.1)),
            (
                "modified-relative-consistent",
                ForceLaw::ModifiedRelative {
                    phi: 1.1,
                    acceleration: sph_bodies::force_law::Eq17Acceleration::Consistent,
                },
            ),
            ("pressure", ForceLaw::Pressure),
        ];
        for (law_name, law) in laws().into_iter().chain(more) {
            free_body_and_fluid_conserve_momentum_with(
                integrator,
                &format!("{integrator:?}, {law_name}"),
                law,
            );
        }
    }
}

fn free_body_and_fluid_conserve_momentum_with(
    integrator: IntegratorKind,
    name: &str,
    law: ForceLaw,
) {
    {
        let settings = FluidSettings {
            dx: 0.01,
            c0: 20.0,
            gravity: DVec2::ZERO,
            integrator,
            ..FluidSettings::default()
        };
        let shape = Shape::Box {
            min: DVec2::new(0.15, 0.15),
            max: DVec2::new(0.25, 0.21),
        };
        let body = BodySpec {
            name: "box".into(),
            dof: Dof::Free,
            mass: 3.0,
            inertia: 3.0 * (0.1f64.powi(2) + 0.06f64.powi(2)) / 12.0,
            velocity: DVec2::new(0.4, -0.3),
            omega: 2.0,
            // Dummy particles that carry the fluid's pressure fill the
            // kernel's support with three rows inside the hull.
            surface: if law == ForceLaw::Pressure {
                sph_bodies::Surface::SolidInside
            } else {
                sph_bodies::Surface::OnOutline
            },
            layers: if law == ForceLaw::Pressure { 3 } else { 1 },
            ..BodySpec::wall("box", shape.clone(), law)
        };
        let pos: Vec<DVec2> = lattice_in_box(DVec2::ZERO, DVec2::splat(0.4), 0.01)
            .into_iter()
            .filter(|p| {
                let inflated = Shape::Box {
                    min: DVec2::new(0.14, 0.14),
                    max: DVec2::new(0.26, 0.22),
                };
                !inflated.contains(*p)
            })
            .collect();
        let n = pos.len();
        let particles = Particles::uniform(pos, vec![DVec2::ZERO; n], 1000.0, 0.1);
        let (mut solver, mut bodies) = setup(
            settings,
            BoundarySettings::for_depth(0.4, 9.81),
            particles,
            vec![body],
            DVec2::splat(-1.0),
            DVec2::splat(1.5),
        );
        let total = |s: &sph_bodies::fluid::Solver, b: &sph_bodies::Bodies| {
            s.particles().momentum() + b.momentum()
        };
        let p0 = total(&solver, &bodies);
        let scale = bodies.momentum().length() + 1e-3;
        for _ in 0..150 {
            solver.step(&mut bodies).unwrap();
        }
        let drift = (total(&solver, &bodies) - p0).length();
        let body_change = (bodies.momentum() - DVec2::new(1.2, -0.9)).length();
        println!(
            "{name}: momentum drift {drift:.2e} kg m/s; the body's own momentum changed by {body_change:.3e}"
        );
        assert!(
            body_change > 1e-3,
            "{name}: the fluid should have pushed the body"
        );
        assert!(
            drift < 1e-12 * scale.max(1.0),
            "{name}: total momentum drifted by {drift:e}"
        );
        let s = bodies.bodies()[0].state;
        let bp = bodies.particles();
        for k in bodies.bodies()[0].particles.clone() {
            assert!(
                (bp.pos[k] - (s.cog + rotate(bp.local[k], s.angle))).length() < 1e-12,
                "rigid"
            );
        }
        // The step's load is the weighted mean of its stages': with the
        // symplectic integrator, the midpoint stage's alone.
        let body = &bodies.bodies()[0];
        if integrator == IntegratorKind::Symplectic {
            assert_eq!(body.step_force, body.fluid_force, "{name}");
            assert_eq!(body.step_torque, body.fluid_torque, "{name}");
        }
    }
}
