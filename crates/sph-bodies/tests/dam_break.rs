//! Dam break: a column 2a high and a wide collapses along a dry floor. The
//! surge front is compared with Martin & Moyce (1952), and no particle may
//! leak through a wall. Both force laws.

mod common;

use common::{G, hydrostatic_block, laws, setup};
use sph_bodies::fluid::FluidSettings;
use sph_bodies::fluid::kernels::DVec2;
use sph_bodies::{BodySpec, BoundarySettings, Shape};

const A: f64 = 0.1;
const DX: f64 = A / 20.0;
const L: f64 = 5.5 * A;
/// The fluid sees the walls half a spacing inside their lines (as in the still-water test).
const EDGE: f64 = 0.5 * DX;

fn martin_moyce() -> Vec<(f64, f64)> {
    include_str!("data/dambreak_martin_moyce_1952_n2_2_a225in_pysph.csv")
        .lines()
        .skip(1)
        .map(|l| {
            let mut v = l.split(',').map(|x| x.trim().parse::<f64>().unwrap());
            (v.next().unwrap(), v.next().unwrap())
        })
        .collect()
}

/// Front positions Z(T) of the SPH run at the given T, by linear interpolation.
fn interpolate(series: &[(f64, f64)], t: f64) -> f64 {
    let k = series
        .partition_point(|&(tt, _)| tt < t)
        .clamp(1, series.len() - 1);
    let ((t0, z0), (t1, z1)) = (series[k - 1], series[k]);
    z0 + (z1 - z0) * (t - t0) / (t1 - t0)
}

/// Martin & Moyce's column was released by lifting a gate and ran over a real
/// floor, so the measured front lags an inviscid, instantly released column
/// early on; SPH codes generally run ahead of these data by 10–20% at
/// T < 2, converging later (the digitisation is of medium confidence too).
/// At a/dx = 20 we measure +19% to +22% for T ≤ 1.2, falling to +8–9% at
/// T = 3.3. The test asserts a mean |error| below 20% over the data with
/// Z < 4.5 (the tank is 5.5 a long) and below 12% at the last point, where
/// the release no longer dominates; either fails if the front stalls (a
/// leaking or sticky wall) or runs away (a wall that pushes).
#[test]
fn dam_break_front_follows_martin_moyce() {
    let reference: Vec<(f64, f64)> = martin_moyce()
        .into_iter()
        .filter(|&(_, z)| z < 4.5)
        .collect();
    let t_scale = (2.0 * G / A).sqrt();
    let t_end = reference.last().unwrap().0 / t_scale;
    for (name, law) in laws() {
        let settings = FluidSettings {
            dx: DX,
            c0: 20.0,
            ..FluidSettings::default()
        };
        let particles = hydrostatic_block(
            &settings,
            DVec2::splat(EDGE),
            DVec2::new(A + EDGE, 2.0 * A + EDGE),
        );
        let tank = Shape::Polyline {
            points: vec![
                DVec2::new(0.0, 3.0 * A),
                DVec2::ZERO,
                DVec2::new(L, 0.0),
                DVec2::new(L, 3.0 * A),
            ],
        };
        let (mut solver, mut bodies) = setup(
            settings,
            BoundarySettings::for_depth(2.0 * A, G),
            particles,
            vec![BodySpec::wall("tank", tank, law)],
            DVec2::new(-0.1, -0.1),
            DVec2::new(L + 0.1, 4.0 * A),
        );
        let mut front = vec![(0.0, 1.0)];
        let (mut min, mut max_x) = (DVec2::splat(f64::INFINITY), f64::NEG_INFINITY);
        while solver.clock().time < t_end {
            solver.step(&mut bodies).unwrap();
            let pos = &solver.particles().pos;
            let x_front = pos.iter().map(|p| p.x).fold(f64::MIN, f64::max);
            for p in pos {
                min = min.min(*p);
                max_x = max_x.max(p.x);
            }
            front.push((
                solver.clock().time * t_scale,
                (x_front + 0.5 * DX - EDGE) / A,
            ));
        }
        let errors: Vec<f64> = reference
            .iter()
            .map(|&(t, z)| (interpolate(&front, t) - z) / z)
            .collect();
        let mean = errors.iter().map(|e| e.abs()).sum::<f64>() / errors.len() as f64;
        let listed: Vec<String> = errors
            .iter()
            .map(|e| format!("{:+.1}%", 100.0 * e))
            .collect();
        println!(
            "{name}: front error against Martin & Moyce at T = {:?}: {} (mean |error| {:.1}%)",
            reference.iter().map(|r| r.0).collect::<Vec<_>>(),
            listed.join(", "),
            100.0 * mean
        );
        assert!(
            min.x > 0.0 && min.y > 0.0 && max_x < L,
            "{name}: a particle leaked through a wall"
        );
        assert!(
            mean < 0.20,
            "{name}: mean front error {:.1}% exceeds 20%",
            100.0 * mean
        );
        let last = errors.last().unwrap().abs();
        assert!(
            last < 0.12,
            "{name}: front error {:.1}% at the last point exceeds 12%",
            100.0 * last
        );
    }
}
