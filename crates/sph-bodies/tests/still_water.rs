//! Still water in a tank: the pressure is hydrostatic, the walls carry the
//! water's weight, no particle crosses a wall, and the free surface stays at
//! its level. Both of the paper's force laws, and the `Pressure` walls.

mod common;

use common::{G, hydrostatic_block, laws, setup, tank_walls};
use sph_bodies::fluid::kernels::DVec2;
use sph_bodies::fluid::{FluidSettings, Viscosity};
use sph_bodies::gauge::pressure_at;
use sph_bodies::{BodySpec, BoundarySettings, ForceLaw, Shape, Surface};

const DX: f64 = 0.01;
const W: f64 = 0.4;
/// Water depth above the floor as the fluid sees it: the fluid fills
/// [dx/2, W − dx/2] × [dx/2, dx/2 + D], one spacing clear of the wall lines,
/// so the walls it feels sit half a spacing inside them.
const D: f64 = 0.2;
const FLOOR: f64 = 0.5 * DX;
const SURFACE: f64 = FLOOR + D;
const T_END: f64 = 1.2;
/// Averaging window at the end of the run, s.
const WINDOW: f64 = 0.4;

/// Least-squares line `p = a + b y`.
fn fit_line(y: &[f64], p: &[f64]) -> (f64, f64) {
    let n = y.len() as f64;
    let (my, mp) = (y.iter().sum::<f64>() / n, p.iter().sum::<f64>() / n);
    let syp: f64 = y.iter().zip(p).map(|(a, b)| (a - my) * (b - mp)).sum();
    let syy: f64 = y.iter().map(|a| (a - my).powi(2)).sum();
    let b = syp / syy;
    (mp - b * my, b)
}

struct Measured {
    /// The paper's pressure gauge (Section 4.2) at mid-depth on the centreline.
    gauge: f64,
    p_floor: f64,
    slope: f64,
    load: f64,
    level: f64,
    min: DVec2,
    max_x: f64,
}

fn settings_h() -> f64 {
    FluidSettings {
        dx: DX,
        ..FluidSettings::default()
    }
    .h()
}

/// The tank for `law`. The paper's walls are one row on the outline, and the
/// fluid keeps about a spacing from them. The `Pressure` walls are three
/// rows continuing the fluid's lattice into the solid, so their outline is
/// the water's edge, half a spacing from the fluid's outer particles.
fn tank_for(law: ForceLaw) -> BodySpec {
    if law != ForceLaw::Pressure {
        return tank_walls(W, 2.0 * D, law);
    }
    let points = vec![
        DVec2::new(FLOOR, 2.0 * D),
        DVec2::splat(FLOOR),
        DVec2::new(W - FLOOR, FLOOR),
        DVec2::new(W - FLOOR, 2.0 * D),
    ];
    BodySpec {
        surface: Surface::SolidRight,
        layers: 3,
        ..BodySpec::wall("tank", Shape::Polyline { points }, law)
    }
}

fn settle(law: ForceLaw) -> Measured {
    // Monaghan's artificial viscosity (α = 0.1) damps the column's bounce on
    // the wall's repulsion within the run; with ν = 1e-6 it rings for seconds.
    let settings = FluidSettings {
        dx: DX,
        c0: 20.0,
        viscosity: Viscosity::Artificial { alpha: 0.1 },
        ..FluidSettings::default()
    };
    let particles = hydrostatic_block(
        &settings,
        DVec2::splat(FLOOR),
        DVec2::new(W - FLOOR, SURFACE),
    );
    let (mut solver, mut bodies) = setup(
        settings,
        BoundarySettings::for_depth(D, G),
        particles,
        vec![tank_for(law)],
        DVec2::new(-0.1, -0.1),
        DVec2::new(W + 0.1, 3.0 * D),
    );
    let (mut ys, mut ps, mut levels, mut loads) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut gauges = Vec::new();
    let kernel = sph_bodies::fluid::kernels::CubicSpline::new(settings_h());
    let (mut min, mut max_x) = (DVec2::splat(f64::INFINITY), f64::NEG_INFINITY);
    let central = |x: DVec2| (x.x - 0.5 * W).abs() < 0.25 * W;
    while solver.clock().time < T_END {
        solver.step(&mut bodies).unwrap();
        let pos = &solver.particles().pos;
        for p in pos {
            min = min.min(*p);
            max_x = max_x.max(p.x);
        }
        if solver.clock().time > T_END - WINDOW && solver.clock().step % 20 == 0 {
            let pressure = solver.pressures();
            for (x, p) in pos.iter().zip(&pressure) {
                // The interior, where the kernel is not truncated by the
                // free surface or the floor.
                if central(*x) && x.y > FLOOR + 3.0 * DX && x.y < SURFACE - 3.0 * DX {
                    ys.push(x.y);
                    ps.push(*p);
                }
            }
            let top = pos
                .iter()
                .filter(|x| central(**x))
                .map(|x| x.y)
                .fold(f64::MIN, f64::max);
            levels.push(top + 0.5 * DX);
            // The tank's load (Eq. 13, RK4-weighted over the step) over the
            // width the water covers.
            loads.push(-bodies.body("tank").unwrap().step_force.y / (W - 2.0 * FLOOR));
            let grid = solver.current_grid().unwrap().clone();
            let gauge_point = DVec2::new(0.5 * W, FLOOR + 0.5 * D);
            gauges.push(
                pressure_at(
                    &kernel,
                    gauge_point,
                    &solver.particles().pos,
                    &pressure,
                    &grid,
                )
                .unwrap(),
            );
        }
    }
    let (a, slope) = fit_line(&ys, &ps);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    Measured {
        gauge: mean(&gauges),
        p_floor: a + slope * FLOOR,
        slope,
        load: mean(&loads),
        level: mean(&levels),
        min,
        max_x,
    }
}

/// Tolerances: 2% on the floor pressure and the wall load (the issue's
/// figure; measured 0.2–1.1% and 0.2–0.4%), 3% on the interior gradient
/// (measured 0.6–1.6%: it includes the ≈ 0.5% mean compression of the Tait
/// fluid at c0 = 20 m/s and the residual slow sloshing of a 1.2 s run), and
/// dx on the surface level.
#[test]
fn still_water_is_hydrostatic_with_every_force_law() {
    let rho_g_d = 1000.0 * G * D;
    for (name, law) in laws().into_iter().chain([("pressure", ForceLaw::Pressure)]) {
        let m = settle(law);
        let err = |v: f64| (v - rho_g_d) / rho_g_d;
        println!(
            "{name}: floor pressure {:.1} Pa ({:+.2}% of ρgD = {rho_g_d:.1}), wall load {:.1} Pa ({:+.2}%), \
             dp/dy {:.1} ({:+.2}% of −ρg), surface {:.4} m ({:+.2} dx), lowest y {:.4}, x in [{:.4}, {:.4}]",
            m.p_floor,
            100.0 * err(m.p_floor),
            m.load,
            100.0 * err(m.load),
            m.slope,
            100.0 * (-m.slope / (1000.0 * G) - 1.0),
            m.level,
            (m.level - SURFACE) / DX,
            m.min.y,
            m.min.x,
            m.max_x
        );
        assert!(
            m.min.y > 0.0 && m.min.x > 0.0 && m.max_x < W,
            "{name}: a particle crossed a wall"
        );
        assert!(
            err(m.p_floor).abs() < 0.02,
            "{name}: floor pressure off by more than 2%"
        );
        assert!(
            err(m.load).abs() < 0.02,
            "{name}: wall load off by more than 2%"
        );
        assert!(
            (-m.slope / (1000.0 * G) - 1.0).abs() < 0.03,
            "{name}: pressure gradient off by more than 3%"
        );
        assert!(
            (m.level - SURFACE).abs() < DX,
            "{name}: the free surface moved by more than dx"
        );
        // The paper's gauge at mid-depth reads ρg D/2 to 2%.
        let hydro = 0.5 * rho_g_d;
        let gauge_err = m.gauge / hydro - 1.0;
        println!(
            "{name}: gauge at mid-depth {:.1} Pa vs ρgD/2 = {hydro:.1} Pa ({:+.2}%)",
            m.gauge,
            100.0 * gauge_err
        );
        assert!(
            gauge_err.abs() < 0.02,
            "{name}: mid-depth gauge off by more than 2%"
        );
    }
}
