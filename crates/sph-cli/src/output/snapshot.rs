//! HDF5 snapshots, written atomically.

use anyhow::{Context, Result};
use glam::DVec2;
use hdf5::types::VarLenUnicode;
use sph_waves::bodies::fluid::{Clock, Particles, Solver};
use sph_waves::bodies::{Bodies, BodyState};
use std::path::{Path, PathBuf};

/// The file name of snapshot `index`.
pub fn snapshot_name(index: usize) -> String {
    format!("snap_{index:06}.h5")
}

/// Writes snapshot `index` of the run into `dir` (the `snapshots` folder):
/// first to a temporary file, then renamed, so that a crash never leaves a
/// half-written file as the last snapshot.
///
/// Layout: `/particles/{id, kind, body, position (N×2), velocity (N×2),
/// density, pressure, mass}` with fluid particles first (`kind` 0, `body`
/// −1) and boundary particles after (`kind` 1, `body` its index);
/// `/bodies/<name>` groups with the body's state and load as attributes;
/// root attributes `time`, `step`, `dt`, `evaluations`, `fluid_count`, `case`.
pub fn write_snapshot(
    dir: &Path,
    index: usize,
    solver: &Solver,
    bodies: &Bodies,
    case_text: &str,
) -> Result<PathBuf> {
    // A snapshot forces a neighbour rebuild at the next step (run.rs), so
    // it keeps no neighbour list.
    write_named(dir, &snapshot_name(index), solver, bodies, case_text, false)
}

/// The checkpoint a stopped run leaves between its snapshots
/// ([`write_checkpoint`]).
pub const CHECKPOINT: &str = "checkpoint.h5";

/// Writes the state of a run stopped between snapshots as
/// `dir/checkpoint.h5`: the same fields as a snapshot, outside the
/// numbered series and the XDMF index, so the resumed run numbers its
/// snapshots as the uninterrupted one. It also keeps the positions the
/// neighbour list was built at, when the next step would keep that list
/// (`/state/neighbour_reference`), so that the resumed run builds the same
/// list and repeats the uninterrupted one bit for bit.
pub fn write_checkpoint(
    dir: &Path,
    solver: &Solver,
    bodies: &Bodies,
    case_text: &str,
) -> Result<PathBuf> {
    write_named(dir, CHECKPOINT, solver, bodies, case_text, true)
}

fn write_named(
    dir: &Path,
    name: &str,
    solver: &Solver,
    bodies: &Bodies,
    case_text: &str,
    with_neighbours: bool,
) -> Result<PathBuf> {
    let path = dir.join(name);
    let tmp = dir.join(format!("{name}.tmp"));
    if let Err(e) = write_file(&tmp, solver, bodies, case_text, with_neighbours) {
        // Nothing half-written stays behind; the last good file is untouched.
        let _ = std::fs::remove_file(&tmp);
        return Err(e.context(format!("writing {}", tmp.display())));
    }
    std::fs::rename(&tmp, &path)
        .with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))?;
    Ok(path)
}

/// Creates `path`, writes the snapshot into it and closes it, every error
/// checked: a full disk fails here, before the rename that would publish
/// the file under its final name.
fn write_file(
    path: &Path,
    solver: &Solver,
    bodies: &Bodies,
    case_text: &str,
    with_neighbours: bool,
) -> Result<()> {
    if let Some(reason) = injected_write_failure() {
        anyhow::bail!("{reason}");
    }
    let file = hdf5::File::create(path)?;
    write_contents(&file, solver, bodies, case_text, with_neighbours)?;
    file.flush()?;
    file.close()?;
    Ok(())
}

/// A write failure asked for by `WAVESPH_FAIL_SNAPSHOT_AFTER=N` (test only):
/// the snapshot writes after the first N fail, as on a full disk.
fn injected_write_failure() -> Option<String> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static WRITES: AtomicUsize = AtomicUsize::new(0);
    let limit: usize = std::env::var("WAVESPH_FAIL_SNAPSHOT_AFTER")
        .ok()?
        .parse()
        .ok()?;
    let n = WRITES.fetch_add(1, Ordering::Relaxed);
    (n >= limit).then(|| {
        format!(
            "injected write failure (WAVESPH_FAIL_SNAPSHOT_AFTER={limit}): No space left on device"
        )
    })
}

fn write_contents(
    file: &hdf5::File,
    solver: &Solver,
    bodies: &Bodies,
    case_text: &str,
    with_neighbours: bool,
) -> Result<()> {
    let fluid = solver.particles();
    let solid = bodies.particles();
    let (nf, ns) = (fluid.len(), solid.len());
    let n = nf + ns;
    let pressure = solver.pressures();
    let rho0 = solver.settings().rho0;
    let clock = solver.clock();
    scalar(file, "time", clock.time)?;
    scalar(file, "step", clock.step)?;
    scalar(file, "evaluations", clock.evaluations)?;
    scalar(file, "dt", solver.last_time_step().map_or(0.0, |t| t.dt))?;
    scalar(file, "fluid_count", nf as u64)?;
    let text: VarLenUnicode = case_text
        .parse()
        .map_err(|e| anyhow::anyhow!("case text: {e:?}"))?;
    file.new_attr::<VarLenUnicode>()
        .create("case")?
        .write_scalar(&text)?;

    let g = file.create_group("particles")?;
    let ids: Vec<u32> = fluid.id.iter().copied().chain(0..ns as u32).collect();
    let kind: Vec<u8> = std::iter::repeat_n(0u8, nf)
        .chain(std::iter::repeat_n(1u8, ns))
        .collect();
    let body: Vec<i32> = std::iter::repeat_n(-1, nf)
        .chain(solid.body.iter().map(|&b| b as i32))
        .collect();
    let flat = |a: &[glam::DVec2], b: &[glam::DVec2]| -> Vec<f64> {
        a.iter().chain(b).flat_map(|v| [v.x, v.y]).collect()
    };
    dataset1(&g, "id", &ids)?;
    // The polyvertex topology's connectivity, 0..n, which readers such as
    // meshio need as a data item (snapshots.xdmf).
    let vertex: Vec<u32> = (0..n as u32).collect();
    dataset1(&g, "vertex", &vertex)?;
    dataset1(&g, "kind", &kind)?;
    dataset1(&g, "body", &body)?;
    dataset2(&g, "position", &flat(&fluid.pos, &solid.pos), n)?;
    dataset2(&g, "velocity", &flat(&fluid.vel, &solid.vel), n)?;
    let density: Vec<f64> = fluid
        .rho
        .iter()
        .copied()
        .chain(std::iter::repeat_n(rho0, ns))
        .collect();
    dataset1(&g, "density", &density)?;
    let all_pressure: Vec<f64> = pressure
        .iter()
        .copied()
        .chain(std::iter::repeat_n(0.0, ns))
        .collect();
    dataset1(&g, "pressure", &all_pressure)?;
    let mass: Vec<f64> = fluid.mass.iter().chain(&solid.mass).copied().collect();
    dataset1(&g, "mass", &mass)?;

    // What a restart needs beyond the particles: the modified law's memory,
    // the last evaluation's accelerations.
    let state = file.create_group("state")?;
    let accel = solver.accelerations();
    let flat_accel: Vec<f64> = accel.iter().flat_map(|v| [v.x, v.y]).collect();
    dataset2(&state, "last_fluid_acceleration", &flat_accel, accel.len())?;
    if let Some(reference) = solver
        .kept_neighbour_reference()
        .filter(|_| with_neighbours)
    {
        let flat: Vec<f64> = reference.iter().flat_map(|v| [v.x, v.y]).collect();
        dataset2(&state, "neighbour_reference", &flat, reference.len())?;
    }

    let bg = file.create_group("bodies")?;
    for b in bodies.bodies() {
        let group = bg.create_group(&b.name)?;
        let s = b.state;
        vector(&group, "cog", [s.cog.x, s.cog.y])?;
        scalar(&group, "angle", s.angle)?;
        vector(&group, "velocity", [s.vel.x, s.vel.y])?;
        scalar(&group, "omega", s.omega)?;
        vector(&group, "force", [b.step_force.x, b.step_force.y])?;
        scalar(&group, "torque", b.step_torque)?;
        // The last evaluation's acceleration, which the relative form of
        // Eq. 17 and a floating `Pressure` body read at the next one.
        let (a, alpha) = b.last_acceleration;
        vector(&group, "acceleration", [a.x, a.y])?;
        scalar(&group, "angular_acceleration", alpha)?;
    }
    Ok(())
}

/// A snapshot read back for a restart.
#[derive(Debug, Clone)]
pub struct Restart {
    /// Fluid particles, in their stored order.
    pub fluid: Particles,
    /// Each body's state, in case order.
    pub bodies: Vec<BodyState>,
    /// The modified law's remembered fluid accelerations.
    pub last_accel: Vec<DVec2>,
    /// Each body's last-evaluation acceleration and angular acceleration
    /// (zero where a snapshot predates them).
    pub body_accel: Vec<(DVec2, f64)>,
    /// The clock at the snapshot.
    pub clock: Clock,
    /// The positions the neighbour list was built at, which the next step
    /// keeps (a checkpoint between rebuilds; `None` in a snapshot).
    pub neighbour_reference: Option<Vec<DVec2>>,
}

/// Reads snapshot `path` for a restart; `names` are the case's bodies in order.
pub fn read_restart(path: &Path, names: &[String]) -> Result<Restart> {
    let file = hdf5::File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let nf = file.attr("fluid_count")?.read_scalar::<u64>()? as usize;
    let g = file.group("particles")?;
    let vec2 = |name: &str, rows: usize| -> Result<Vec<DVec2>> {
        let raw: Vec<f64> = g.dataset(name)?.read_raw()?;
        Ok(raw
            .chunks_exact(2)
            .take(rows)
            .map(|c| DVec2::new(c[0], c[1]))
            .collect())
    };
    let take = |v: Vec<f64>| v.into_iter().take(nf).collect::<Vec<f64>>();
    let fluid = Particles {
        id: g
            .dataset("id")?
            .read_raw::<u32>()?
            .into_iter()
            .take(nf)
            .collect(),
        pos: vec2("position", nf)?,
        vel: vec2("velocity", nf)?,
        rho: take(g.dataset("density")?.read_raw()?),
        mass: take(g.dataset("mass")?.read_raw()?),
    };
    let state = file.group("state")?;
    let ds = state.dataset("last_fluid_acceleration")?;
    let rows = ds.shape().first().copied().unwrap_or(0);
    let raw: Vec<f64> = if rows > 0 { ds.read_raw()? } else { Vec::new() };
    let last_accel = raw
        .chunks_exact(2)
        .map(|c| DVec2::new(c[0], c[1]))
        .collect();
    let neighbour_reference = match state.dataset("neighbour_reference") {
        Ok(ds) => {
            let raw: Vec<f64> = ds.read_raw()?;
            Some(
                raw.chunks_exact(2)
                    .map(|c| DVec2::new(c[0], c[1]))
                    .collect(),
            )
        }
        Err(_) => None,
    };
    let bg = file.group("bodies")?;
    let mut bodies = Vec::with_capacity(names.len());
    let mut body_accel = Vec::with_capacity(names.len());
    for name in names {
        let b = bg
            .group(name)
            .with_context(|| format!("{} has no body `{name}`", path.display()))?;
        let v = |a: &str| -> Result<DVec2> {
            let x: Vec<f64> = b.attr(a)?.read_raw()?;
            Ok(DVec2::new(x[0], x[1]))
        };
        bodies.push(BodyState {
            cog: v("cog")?,
            angle: b.attr("angle")?.read_scalar()?,
            vel: v("velocity")?,
            omega: b.attr("omega")?.read_scalar()?,
        });
        let accel = v("acceleration").unwrap_or(DVec2::ZERO);
        let alpha = b
            .attr("angular_acceleration")
            .and_then(|a| a.read_scalar())
            .unwrap_or(0.0);
        body_accel.push((accel, alpha));
    }
    let clock = Clock {
        time: file.attr("time")?.read_scalar()?,
        step: file.attr("step")?.read_scalar()?,
        evaluations: file.attr("evaluations")?.read_scalar()?,
    };
    Ok(Restart {
        fluid,
        bodies,
        last_accel,
        body_accel,
        clock,
        neighbour_reference,
    })
}

/// The fluid's volume `Σ m/ρ` (m² per metre of width) in snapshot `path`,
/// with the snapshot's time: `(t, V)`.
pub fn fluid_volume(path: &Path) -> Result<(f64, f64)> {
    let r = read_restart(path, &[])?;
    let volume = r
        .fluid
        .mass
        .iter()
        .zip(&r.fluid.rho)
        .map(|(m, rho)| m / rho)
        .sum();
    Ok((r.clock.time, volume))
}

/// The indices of the snapshots `snap_NNNNNN.h5` in `dir`, in order. They
/// run from 0 without a gap unless some were deleted (a run kept with only
/// its last snapshot, `validation/keep-records`); a resumed run continues
/// from the last.
pub fn snapshot_indices(dir: &Path) -> Vec<usize> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut indices: Vec<usize> = entries
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            let digits = name.strip_prefix("snap_")?.strip_suffix(".h5")?;
            let index = digits.parse::<usize>().ok()?;
            // Only the names `snapshot_name` writes (six digits, no sign).
            (snapshot_name(index) == name).then_some(index)
        })
        .collect();
    indices.sort_unstable();
    indices
}

/// The snapshot files in `dir`, in order ([`snapshot_indices`]).
pub fn snapshot_files(dir: &Path) -> Vec<PathBuf> {
    snapshot_indices(dir)
        .into_iter()
        .map(|k| dir.join(snapshot_name(k)))
        .filter(|p| p.is_file())
        .collect()
}

fn scalar<T: hdf5::H5Type>(loc: &hdf5::Location, name: &str, v: T) -> Result<()> {
    loc.new_attr::<T>().create(name)?.write_scalar(&v)?;
    Ok(())
}

fn vector(loc: &hdf5::Location, name: &str, v: [f64; 2]) -> Result<()> {
    loc.new_attr::<f64>()
        .shape([2])
        .create(name)?
        .write_raw(&v[..])?;
    Ok(())
}

fn dataset1<T: hdf5::H5Type>(g: &hdf5::Group, name: &str, data: &[T]) -> Result<()> {
    g.new_dataset::<T>()
        .shape([data.len()])
        .create(name)?
        .write_raw(data)?;
    Ok(())
}

fn dataset2(g: &hdf5::Group, name: &str, data: &[f64], rows: usize) -> Result<()> {
    g.new_dataset::<f64>()
        .shape([rows, 2])
        .create(name)?
        .write_raw(data)?;
    Ok(())
}
