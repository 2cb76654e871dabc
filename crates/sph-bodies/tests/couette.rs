//! Plane Couette flow between a fixed floor and a sliding lid (the cavity's
//! wall treatment: `Dof::Sliding`, walls 3 rows deep): the steady profile is
//! the straight line from 0 to U, through the viscous sum across the walls.

use sph_bodies::fluid::kernels::{DVec2, GridBox};
use sph_bodies::fluid::{FluidSettings, Particles, Solver};
use sph_bodies::{
    Bodies, BodySpec, BoundarySettings, Dof, ForceLaw, Shape, Surface, lattice_in_box,
};

const DX: f64 = 0.02;
const GAP: f64 = 0.2;
const LENGTH: f64 = 0.4;
const U: f64 = 1.0;
const NU: f64 = 0.01;

fn wall(name: &str, y: f64, surface: Surface, dof: Dof) -> BodySpec {
    BodySpec {
        surface,
        dof,
        layers: 3,
        // One period of the x-periodic box: the last point stops one solid
        // spacing short of the first's image.
        ..BodySpec::wall(
            name,
            Shape::Polyline {
                points: vec![DVec2::new(0.0, y), DVec2::new(LENGTH - 0.5 * DX, y)],
            },
            ForceLaw::Unmodified,
        )
    }
}

#[test]
fn the_steady_profile_is_linear_with_the_no_slip_lines_at_the_first_wall_rows() {
    let settings = FluidSettings {
        dx: DX,
        rho0: 1.0,
        c0: 10.0,
        nu: NU,
        gravity: DVec2::ZERO,
        ..FluidSettings::default()
    };
    let pos = lattice_in_box(DVec2::ZERO, DVec2::new(LENGTH, GAP), DX);
    let n = pos.len();
    let particles = Particles::uniform(pos, vec![DVec2::ZERO; n], 1.0, DX * DX);
    let boundary = BoundarySettings {
        beta: 2.0,
        alpha: 1.0,
        ..BoundarySettings::default()
    };
    let specs = vec![
        wall("floor", 0.0, Surface::SolidRight, Dof::Fixed),
        wall(
            "lid",
            GAP,
            Surface::SolidLeft,
            Dof::Sliding(DVec2::new(U, 0.0)),
        ),
    ];
    let mut bodies = Bodies::new(boundary, &settings, specs).unwrap();
    let bbox = GridBox::new(DVec2::new(0.0, -0.1), DVec2::new(LENGTH, GAP + 0.1))
        .with_periodic(true, false);
    let mut solver = Solver::new(settings, bbox, particles).unwrap();
    // The slowest transient decays as exp(−π²νt/GAP²): 0.7% of U left at t = 2 s.
    while solver.clock().time < 2.0 {
        solver.step(&mut bodies).unwrap();
    }
    // Least-squares line u = a + b y through the particles of the middle
    // 60% of the gap (the walls' own rows are where slip would show).
    let p = solver.particles();
    let (ys, us): (Vec<f64>, Vec<f64>) = p
        .pos
        .iter()
        .zip(&p.vel)
        .filter(|(x, _)| (x.y - 0.5 * GAP).abs() < 0.3 * GAP)
        .map(|(x, v)| (x.y, v.x))
        .unzip();
    let m = ys.len() as f64;
    let (my, mu) = (ys.iter().sum::<f64>() / m, us.iter().sum::<f64>() / m);
    let syu: f64 = ys.iter().zip(&us).map(|(y, u)| (y - my) * (u - mu)).sum();
    let syy: f64 = ys.iter().map(|y| (y - my).powi(2)).sum();
    let slope = syu / syy;
    let residual = ys
        .iter()
        .zip(&us)
        .map(|(y, u)| (u - (mu + slope * (y - my))).abs())
        .fold(0.0_f64, f64::max);
    let effective_gap = U / slope;
    println!(
        "Couette: slope {slope:.3}/s (exact for no slip at the surfaces: {:.3}), effective gap \
         {effective_gap:.4} m = gap + {:.2} dx, mid-gap u {:.3}, max deviation from the line {residual:.4}",
        U / GAP,
        (effective_gap - GAP) / DX,
        mu + slope * (0.5 * GAP - my)
    );
    // The sums impose each wall's velocity at its particles, and the first
    // row sits dx/2 beyond the surface: the no-slip lines are there, so the
    // effective gap is GAP + dx (measured: + 0.97 dx; at dx = 0.01, + 0.83 dx).
    // Allowed: between the surfaces themselves and 3/4 dx beyond each.
    assert!(
        (0.99 * GAP..=GAP + 1.5 * DX).contains(&effective_gap),
        "{effective_gap}"
    );
    // Symmetric walls: u = U/2 at mid-gap, within 3% of U (measured 1.4%).
    assert!((mu + slope * (0.5 * GAP - my) - 0.5 * U).abs() < 0.03 * U);
    // A straight line: no particle strays more than 3% of U from it (0.45%).
    assert!(residual < 0.03 * U, "{residual}");
}
