//! `probes.csv`: one row per output time, one column per probed quantity.

use crate::case::{Case, Probe};
use anyhow::Result;
use sph_waves::bodies::fluid::Solver;
use sph_waves::bodies::fluid::kernels::{CellGrid, CubicSpline, Kernel, KernelKind, WendlandC2};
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
/// or surface gauge reads `nan`.
pub fn sample(case: &Case, solver: &mut Solver, bodies: &Bodies) -> Result<Vec<f64>> {
    // One up-to-date grid for every gauge of this row.
    let grid = solver.current_grid()?.clone();
    let h = solver.settings().h();
    match solver.settings().kernel {
        KernelKind::CubicSpline => sample_with(&CubicSpline::new(h), case, solver, bodies, &grid),
        KernelKind::WendlandC2 => sample_with(&WendlandC2::new(h), case, solver, bodies, &grid),
    }
}

fn sample_with<K: Kernel>(
    kernel: &K,
    case: &Case,
    solver: &Solver,
    bodies: &Bodies,
    grid: &CellGrid,
) -> Result<Vec<f64>> {
    let fluid = solver.particles();
    let pressure = solver.pressures();
    let volumes: Vec<f64> = fluid
        .mass
        .iter()
        .zip(&fluid.rho)
        .map(|(m, r)| m / r)
        .collect();
    let body = |name: &str| {
        bodies
            .body(name)
            .ok_or_else(|| anyhow::anyhow!("no body `{name}`"))
    };
    let mut row = vec![solver.clock().time];
    for p in &case.probes {
        match p {
            Probe::Body { body: name } => {
                let b = body(name)?;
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
                let (y0, y1, dy) = (
                    case.domain.min.y,
                    case.domain.max.y,
                    0.25 * solver.settings().dx,
                );
                let height = surface_height(kernel, g.x, y0, y1, dy, &fluid.pos, &volumes, grid);
                row.push(height.unwrap_or(f64::NAN));
            }
            Probe::Pressure {
                point, body: on, ..
            } => {
                // A gauge on a body moves with it: the point keeps its place in
                // the body's frame.
                let point = match on {
                    Some(name) => {
                        let b = body(name)?;
                        b.state.cog + rotate(*point - b.cog0, b.state.angle)
                    }
                    None => *point,
                };
                row.push(
                    pressure_at(kernel, point, &fluid.pos, &pressure, grid).unwrap_or(f64::NAN),
                );
            }
        }
    }
    Ok(row)
}

/// Writes a CSV line.
pub fn write_row(out: &mut impl Write, values: &[f64]) -> Result<()> {
    let line: Vec<String> = values.iter().map(|v| format!("{v:.9e}")).collect();
    writeln!(out, "{}", line.join(","))?;
    Ok(())
}
