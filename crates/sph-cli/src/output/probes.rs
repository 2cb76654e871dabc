//! `probes.csv`: one row per output time, one column per probed quantity.

use crate::case::{Case, Probe};
use anyhow::Result;
use sph_waves::bodies::fluid::Solver;
use sph_waves::bodies::fluid::kernels::{CubicSpline, Kernel, KernelKind, WendlandC2};
use sph_waves::bodies::gauge::pressure_at;
use sph_waves::bodies::{Bodies, rotate};
use sph_waves::gauge::surface_height;
use std::io::Write;

/// The column names, after `t`.
pub fn header(probes: &[Probe]) -> Vec<String> {
    let mut cols = vec!["t".to_string()];
    for p in probes {
        match p {
            Probe::Body { body } => {
                for q in ["x", "y", "angle", "u", "v", "omega", "fx", "fy", "torque"] {
                    cols.push(format!("{body}.{q}"));
                }
            }
            Probe::Pressure { name, .. } => cols.push(name.clone()),
            Probe::Surface(g) => cols.push(g.name.clone()),
        }
    }
    cols
}

/// One row of values at the solver's current time. A dry pressure gauge
/// reads `nan`.
pub fn sample(case: &Case, solver: &mut Solver, bodies: &Bodies) -> Result<Vec<f64>> {
    let probes = &case.probes;
    let mut row = vec![solver.clock().time];
    let pressure = solver.pressures();
    let settings = solver.settings().clone();
    let h = settings.h();
    for p in probes {
        match p {
            Probe::Body { body } => {
                let b = bodies
                    .body(body)
                    .ok_or_else(|| anyhow::anyhow!("no body `{body}`"))?;
                let s = b.state;
                row.extend([
                    s.cog.x,
                    s.cog.y,
                    s.angle,
                    s.vel.x,
                    s.vel.y,
                    s.omega,
                    b.step_force.x,
                    b.step_force.y,
                    b.step_torque,
                ]);
            }
            Probe::Surface(g) => {
                let grid = solver.current_grid()?.clone();
                let p = solver.particles();
                let volumes: Vec<f64> = p.mass.iter().zip(&p.rho).map(|(m, r)| m / r).collect();
                let (y0, y1, dy) = (case.domain.min.y, case.domain.max.y, 0.25 * settings.dx);
                let height = match settings.kernel {
                    KernelKind::CubicSpline => surface_height(
                        &CubicSpline::new(h),
                        g.x,
                        y0,
                        y1,
                        dy,
                        &p.pos,
                        &volumes,
                        &grid,
                    ),
                    KernelKind::WendlandC2 => surface_height(
                        &WendlandC2::new(h),
                        g.x,
                        y0,
                        y1,
                        dy,
                        &p.pos,
                        &volumes,
                        &grid,
                    ),
                };
                row.push(height.unwrap_or(f64::NAN));
            }
            Probe::Pressure { point, body, .. } => {
                // A gauge on a body moves with it: the point keeps its place in
                // the body's frame.
                let point = match body {
                    Some(name) => {
                        let b = bodies
                            .body(name)
                            .ok_or_else(|| anyhow::anyhow!("no body `{name}`"))?;
                        b.state.cog + rotate(*point - b.cog0, b.state.angle)
                    }
                    None => *point,
                };
                let point = &point;
                let grid = solver.current_grid()?.clone();
                let pos = &solver.particles().pos;
                let value = match settings.kernel {
                    KernelKind::CubicSpline => {
                        gauge(CubicSpline::new(h), *point, pos, &pressure, &grid)
                    }
                    KernelKind::WendlandC2 => {
                        gauge(WendlandC2::new(h), *point, pos, &pressure, &grid)
                    }
                };
                row.push(value);
            }
        }
    }
    Ok(row)
}

fn gauge<K: Kernel>(
    k: K,
    point: glam::DVec2,
    pos: &[glam::DVec2],
    p: &[f64],
    grid: &sph_waves::bodies::fluid::kernels::CellGrid,
) -> f64 {
    pressure_at(&k, point, pos, p, grid).unwrap_or(f64::NAN)
}

/// Writes a CSV line.
pub fn write_row(out: &mut impl Write, values: &[f64]) -> Result<()> {
    let line: Vec<String> = values.iter().map(|v| format!("{v:.9e}")).collect();
    writeln!(out, "{}", line.join(","))?;
    Ok(())
}
