//! `probes.csv`: one row per output time, one column per probed quantity.

use crate::case::{Case, Probe};
use anyhow::Result;
use glam::DVec2;
use sph_waves::bodies::fluid::Solver;
use sph_waves::bodies::fluid::kernels::{CellGrid, CubicSpline, Kernel, KernelKind, WendlandC2};
use sph_waves::bodies::gauge::{pressure_at, velocity_at};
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
            Probe::Volume { name } => cols.push(name.clone()),
            Probe::Density { name } => cols.extend([format!("{name}.max"), format!("{name}.min")]),
            Probe::Line(_) => {}
        }
    }
    cols
}

/// What the probes read at one output time.
pub struct Sample {
    /// The `probes.csv` row.
    pub row: Vec<f64>,
    /// For each line probe in order, its rows `t, s, x, y, u, v, p`.
    pub lines: Vec<Vec<[f64; 7]>>,
}

/// The probes at the solver's current time. A dry pressure gauge, surface
/// gauge or line point reads `nan`.
pub fn sample(case: &Case, solver: &mut Solver, bodies: &Bodies) -> Result<Sample> {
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
) -> Result<Sample> {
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
    let t = solver.clock().time;
    let mut row = vec![t];
    let mut lines = Vec::new();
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
            Probe::Volume { .. } => row.push(volumes.iter().sum()),
            Probe::Density { .. } => {
                let rho0 = solver.settings().rho0;
                let (lo, hi) = fluid
                    .rho
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
                        (lo.min(*r), hi.max(*r))
                    });
                row.extend([hi / rho0 - 1.0, lo / rho0 - 1.0]);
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
            Probe::Line(line) => {
                let rows = line
                    .samples()
                    .map(|point| {
                        let v = velocity_at(kernel, point, &fluid.pos, &fluid.vel, grid)
                            .unwrap_or(DVec2::NAN);
                        let p = pressure_at(kernel, point, &fluid.pos, &pressure, grid)
                            .unwrap_or(f64::NAN);
                        let s = point.distance(line.from);
                        [t, s, point.x, point.y, v.x, v.y, p]
                    })
                    .collect();
                lines.push(rows);
            }
        }
    }
    Ok(Sample { row, lines })
}

/// Writes a CSV line.
pub fn write_row(out: &mut impl Write, values: &[f64]) -> Result<()> {
    let line: Vec<String> = values.iter().map(|v| format!("{v:.9e}")).collect();
    writeln!(out, "{}", line.join(","))?;
    Ok(())
}

/// Keeps a CSV's header and the rows whose first field (the time) is at most
/// `t`: what a run resumed at `t` keeps of what the interrupted run wrote.
pub fn keep_rows_up_to(path: &std::path::Path, t: f64) -> Result<()> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default();
    let columns = header.split(',').count();
    let kept: Vec<&str> = std::iter::once(header)
        .chain(lines.filter(|row| {
            // A row cut short by a kill has fewer columns: dropped.
            row.split(',').count() == columns
                && row
                    .split(',')
                    .next()
                    .and_then(|v| v.parse::<f64>().ok())
                    // Rows carry 10 significant digits: allow their rounding.
                    .is_some_and(|time| time <= t + 1e-9 * t.abs() + 1e-12)
        }))
        .collect();
    // Written aside and renamed, so a kill here leaves the old file whole.
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, kept.join("\n") + "\n")?;
    std::fs::rename(&tmp, path)?;
    Ok(())
}
