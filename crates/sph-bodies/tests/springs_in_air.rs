//! A body on linear springs and dampers with no water near it is a damped
//! oscillator per degree of freedom, `m q̈ + c q̇ + k q = F` (sway, heave
//! under gravity, roll with `I` for `m`), whose exact solution the solver's
//! RK4 must follow.
//!
//! The tolerance, 1e-6 of the initial displacement, is RK4's global error
//! at `ω dt = 0.006`, about `T (ω dt)⁴ ω / 120 ≈ 1e-10` of it, with room for
//! the rounding of some thousand steps; a spring or damper with the wrong
//! sign, size or anchor would miss it by orders of magnitude.

mod common;

use common::setup;
use sph_bodies::fluid::kernels::DVec2;
use sph_bodies::fluid::{FluidSettings, Particles, TimeStepLimits};
use sph_bodies::{BodySpec, BoundarySettings, Dof, ForceLaw, Restoring, Shape, SpringDamper};

/// `q(t)` of `q̈ + 2ζω q̇ + ω² q = 0` from `q(0) = q0`, `q̇(0) = 0`
/// (underdamped, ζ < 1).
fn damped(q0: f64, omega: f64, zeta: f64, t: f64) -> f64 {
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    q0 * (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin())
}

struct Dof1 {
    name: &'static str,
    gravity: f64,
    restoring: Restoring,
    /// The measured coordinate of the state: x, y or the angle.
    coordinate: fn(&sph_bodies::BodyState) -> f64,
    /// Its rest value and its initial displacement from rest.
    rest: f64,
    q0: f64,
    /// The mass or inertia that the spring drives.
    inertia: fn(f64, f64) -> f64,
    spring: SpringDamper,
}

#[test]
fn a_body_on_springs_in_air_oscillates_as_the_analytic_oscillator() {
    let (mass, inertia) = (2.0, 0.05);
    let anchor = DVec2::new(0.5, 0.5);
    let spring = SpringDamper {
        stiffness: 40.0,
        damping: 0.8,
    };
    let roll = SpringDamper {
        stiffness: 2.0,
        damping: 0.03,
    };
    let g = 9.81;
    let cases = [
        Dof1 {
            name: "sway",
            gravity: 0.0,
            restoring: Restoring {
                anchor: Some(anchor),
                sway: Some(spring),
                ..Restoring::default()
            },
            coordinate: |s| s.cog.x,
            rest: anchor.x,
            q0: 0.55 - anchor.x,
            inertia: |m, _| m,
            spring,
        },
        Dof1 {
            name: "heave",
            gravity: g,
            restoring: Restoring {
                anchor: Some(anchor),
                heave: Some(spring),
                ..Restoring::default()
            },
            coordinate: |s| s.cog.y,
            // The spring carries the weight: rest m g / k below the anchor.
            rest: anchor.y - mass * g / spring.stiffness,
            q0: 0.5 - (anchor.y - mass * g / spring.stiffness),
            inertia: |m, _| m,
            spring,
        },
        Dof1 {
            name: "roll",
            gravity: 0.0,
            restoring: Restoring {
                roll: Some(roll),
                ..Restoring::default()
            },
            coordinate: |s| s.angle,
            rest: 0.0,
            q0: 0.2,
            inertia: |_, i| i,
            spring: roll,
        },
    ];
    for c in cases {
        let m = (c.inertia)(mass, inertia);
        let omega = (c.spring.stiffness / m).sqrt();
        let zeta = c.spring.damping / (2.0 * (c.spring.stiffness * m).sqrt());
        let dt = 0.006 / omega;
        let settings = FluidSettings {
            dx: 0.01,
            gravity: DVec2::new(0.0, -c.gravity),
            time_step: TimeStepLimits {
                fixed: Some(dt),
                ..TimeStepLimits::default()
            },
            ..FluidSettings::default()
        };
        // The body starts at x = 0.55 (sway's displacement) or at y = 0.5,
        // the anchor's height, which is not where the heave spring rests,
        // or turned by q0 (roll).
        let start = DVec2::new(if c.name == "sway" { 0.55 } else { 0.5 }, 0.5);
        let shape = Shape::Box {
            min: start - DVec2::splat(0.05),
            max: start + DVec2::splat(0.05),
        };
        let spec = BodySpec {
            dof: Dof::Free,
            mass,
            inertia,
            omega: 0.0,
            restoring: c.restoring,
            ..BodySpec::wall(c.name, shape, ForceLaw::Unmodified)
        };
        let (mut solver, mut bodies) = setup(
            settings,
            BoundarySettings::for_depth(0.1, 9.81),
            Particles::uniform(Vec::new(), Vec::new(), 1000.0, 0.1),
            vec![spec],
            DVec2::splat(-1.0),
            DVec2::splat(2.0),
        );
        if c.name == "roll" {
            // Turn it by q0 at rest: the state, then the particles with it.
            let mut s = bodies.bodies()[0].state;
            s.angle = c.q0;
            bodies.restore(0.0, &[s]);
        }
        let period = std::f64::consts::TAU / omega;
        let mut worst: f64 = 0.0;
        while solver.clock().time < 2.5 * period {
            solver.step(&mut bodies).unwrap();
            let t = solver.clock().time;
            let s = bodies.bodies()[0].state;
            let q = (c.coordinate)(&s) - c.rest;
            worst = worst.max((q - damped(c.q0, omega, zeta, t)).abs());
        }
        assert!(
            worst < 1e-6 * c.q0.abs(),
            "{}: largest departure {worst:e} from the analytic oscillator (q0 = {})",
            c.name,
            c.q0
        );
        // The other degrees of freedom stay at rest.
        let s = bodies.bodies()[0].state;
        if c.name != "sway" {
            assert!(
                (s.cog.x - start.x).abs() < 1e-12,
                "{}: drifted in x",
                c.name
            );
        }
        if c.name != "roll" {
            assert!(s.angle.abs() < 1e-12, "{}: turned", c.name);
        }
    }
}
