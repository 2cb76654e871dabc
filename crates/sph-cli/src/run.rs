//! Running a case: the time loop, its outputs and its progress bar.

use crate::case::{Case, build};
use crate::core_probe::{CoreProbes, measure_each_thread};
use crate::output::lines::LineFiles;
use crate::output::probes;
use crate::output::snapshot::{
    CHECKPOINT, read_restart, snapshot_indices, snapshot_name, write_checkpoint, write_snapshot,
};
use crate::output::summary::{EarlierTotals, Summary};
use crate::output::xdmf::{Entry, write_xdmf};
use crate::stolen_time::{CpuTicks, stolen_share_since};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sph_waves::bodies::fluid::Solver;
use sph_waves::flume::Flume;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Options of one run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// No progress bar.
    pub quiet: bool,
    /// Continue the run in `out` from its last snapshot.
    pub resume: bool,
    /// Set (by Ctrl-C) to stop after the current step with a final snapshot.
    pub stop: Arc<AtomicBool>,
}

/// A run in progress: the simulation and what it has written.
struct Progress {
    solver: Solver,
    flume: Flume,
    entries: Vec<Entry>,
    /// The next snapshot's index (one past the last on disk).
    next_index: usize,
    probe_file: BufWriter<std::fs::File>,
    line_files: LineFiles,
    next_output: f64,
    next_probe: f64,
    /// What the earlier invocations of a resumed run took.
    earlier: EarlierTotals,
}

/// The first multiple of `interval` after `t` (a time within 1e-12 s of a
/// multiple counts as on it).
fn next_after(interval: f64, t: f64) -> f64 {
    (((t + 1e-12) / interval).floor() + 1.0) * interval
}

/// Runs `case` to its end time, writing everything into `opts.out`, or
/// continues it from the last snapshot there.
///
/// On a blow-up the error names the step, time, particle and position; the
/// snapshots written so far stay, and `summary.json` records the failure.
/// Every snapshot forces a neighbour rebuild at the next step, so a resumed
/// run repeats the uninterrupted one bit for bit.
pub fn run_case(case: &Case, opts: &RunOptions) -> Result<Summary> {
    let dir = &opts.out;
    let snap_dir = dir.join("snapshots");
    std::fs::create_dir_all(&snap_dir)
        .with_context(|| format!("creating {}", snap_dir.display()))?;
    // One process a folder, for the whole run.
    let _lock = crate::output::lock::lock_run_dir(dir)?;
    let case_text = ron::ser::to_string_pretty(case, ron::ser::PrettyConfig::default())?;
    let mut run = if opts.resume {
        resume(case, dir)?
    } else {
        start(case, dir, &case_text)?
    };

    let bar = progress_bar(case.time.end, opts.quiet);
    let probe_before = measure_each_thread();
    let ticks_before = CpuTicks::now();
    let started = Instant::now();
    let first_step = run.solver.clock().step;
    let mut failure = None;
    let mut interrupted = false;
    while run.solver.clock().time < case.time.end {
        // A stop (Ctrl-C, SIGTERM) takes effect at the end of the step. Between
        // snapshots the state goes to the checkpoint file, outside the
        // numbered series, with the positions the neighbour list was built
        // at, so the resumed run builds the same list and goes on bit for
        // bit; at a snapshot nothing more is needed.
        if opts.stop.load(Ordering::Relaxed) {
            let now = run.solver.clock().time;
            if run.entries.last().is_none_or(|e| e.time < now)
                && let Err(e) = write_checkpoint(
                    &dir.join("snapshots"),
                    &run.solver,
                    &run.flume.bodies,
                    &case_text,
                )
            {
                failure = Some(format!("{e:#}"));
                break;
            }
            interrupted = true;
            break;
        }
        if let Err(e) = run.solver.step(&mut run.flume) {
            failure = Some(e.to_string());
            break;
        }
        let clock = run.solver.clock();
        let rate = (clock.step - first_step) as f64 / started.elapsed().as_secs_f64().max(1e-9);
        bar.set_position((clock.time / case.time.end * 1000.0) as u64);
        bar.set_message(format!(
            "t = {:.4} s, step {}, {rate:.0} steps/s",
            clock.time, clock.step
        ));
        if clock.time >= run.next_output - 1e-12 || clock.time >= case.time.end {
            if let Err(e) = write_output(case, dir, &case_text, &mut run) {
                failure = Some(format!("{e:#}"));
                break;
            }
            run.next_output = next_after(case.time.output_interval, clock.time);
            run.next_probe = next_after(case.time.probe_interval(), clock.time);
        } else if clock.time >= run.next_probe - 1e-12 {
            if let Err(e) = write_probes(case, &mut run) {
                failure = Some(format!("{e:#}"));
                break;
            }
            run.next_probe = next_after(case.time.probe_interval(), clock.time);
        }
    }
    bar.finish_and_clear();
    let earlier = run.earlier;
    let wall = earlier.wall_seconds + started.elapsed().as_secs_f64();
    let stolen_share = stolen_share_since(ticks_before);
    let core_probes = CoreProbes {
        before: probe_before,
        after: measure_each_thread(),
    };
    let clock = run.solver.clock();
    let timed_steps = earlier.timed_steps + (clock.step - first_step);
    let nf = run.solver.particles().len();
    let summary = Summary {
        case: case.name.clone(),
        fluid_particles: nf,
        boundary_particles: run.flume.bodies.particles().len(),
        steps: clock.step,
        evaluations: clock.evaluations,
        simulated_time: clock.time,
        wall_seconds: wall,
        particle_evaluations_per_second: case.fluid.integrator.stages() as f64
            * timed_steps as f64
            * nf as f64
            / wall.max(1e-9),
        neighbour_builds: earlier.neighbour_builds + run.solver.neighbour_builds(),
        density_floor_hits: earlier.density_floor_hits + run.solver.density_floor_hits(),
        timed_steps: Some(timed_steps),
        invocations: earlier.invocations + 1,
        phase_seconds: earlier.phases_with(run.solver.phase_times()),
        snapshots: run.entries.len(),
        threads: rayon::current_num_threads(),
        core_probes: Some(core_probes),
        stolen_share,
        cpu: crate::cpu::description(),
        pair_loop: run.solver.pair_loop_plan().map(|plan| plan.to_string()),
        exit_state: match (&failure, interrupted) {
            (Some(_), _) => "failed",
            (None, true) => "interrupted",
            (None, false) => "completed",
        }
        .into(),
        error: failure.clone(),
    };
    write_summary(dir, &summary)?;
    if let Some(e) = failure {
        let last = run.entries.last().map_or_else(
            || "none".to_string(),
            |entry| snap_dir.join(&entry.file).display().to_string(),
        );
        anyhow::bail!("{e}\nthe last good snapshot is {last}");
    }
    Ok(summary)
}

/// A fresh run: the resolved case, the particles, snapshot 0.
fn start(case: &Case, dir: &Path, case_text: &str) -> Result<Progress> {
    std::fs::write(dir.join("case.ron"), case_text)?;
    let built = build(case)?;
    let mut probe_file = BufWriter::new(std::fs::File::create(dir.join("probes.csv"))?);
    writeln!(probe_file, "{}", probes::header(&case.probes).join(","))?;
    let mut run = Progress {
        solver: built.solver,
        flume: built.flume,
        entries: Vec::new(),
        next_index: 0,
        probe_file,
        line_files: LineFiles::create(dir, &case.probes)?,
        next_output: case.time.output_interval,
        next_probe: case.time.probe_interval(),
        earlier: EarlierTotals::default(),
    };
    write_output(case, dir, case_text, &mut run)?;
    Ok(run)
}

/// Continues from the last complete snapshot in `dir`; earlier ones may
/// have been deleted.
fn resume(case: &Case, dir: &Path) -> Result<Progress> {
    let snap_dir = dir.join("snapshots");
    let mut indices = snapshot_indices(&snap_dir);
    // The last snapshots that cannot be read back (a disk that failed
    // under another program, a file cut short) are named, set aside as
    // `.damaged`, and the run goes on from the one before: it writes them
    // again.
    let restored = loop {
        let Some(&last) = indices.last() else {
            anyhow::bail!(
                "nothing to resume: {} has no readable snapshot",
                snap_dir.display()
            );
        };
        let path = snap_dir.join(snapshot_name(last));
        match restored_from(case, &path) {
            Ok(r) => break r,
            Err(e) => {
                let aside = path.with_extension("h5.damaged");
                eprintln!(
                    "warning: {} cannot be read back ({e:#}); it is kept as {} and the run \
                     resumes from the snapshot before",
                    path.display(),
                    aside.display()
                );
                std::fs::rename(&path, &aside)
                    .with_context(|| format!("setting aside {}", path.display()))?;
                indices.pop();
            }
        }
    };
    let last = *indices.last().expect("a snapshot was restored");
    let mut entries = Vec::with_capacity(indices.len());
    for &k in &indices {
        let path = snap_dir.join(snapshot_name(k));
        let time: f64 = hdf5::File::open(&path)
            .and_then(|f| f.attr("time")?.read_scalar())
            .with_context(|| format!("reading the time of {}", path.display()))?;
        entries.push(Entry {
            time,
            file: snapshot_name(k),
            count: 0,
        });
    }
    // A stopped run's checkpoint, when it is later than the last snapshot.
    let checkpoint = snap_dir.join(CHECKPOINT);
    let from_checkpoint = checkpoint.is_file()
        && hdf5::File::open(&checkpoint)
            .and_then(|f| f.attr("time")?.read_scalar::<f64>())
            .is_ok_and(|t| entries.last().is_none_or(|e| t > e.time));
    let (solver, flume) = if from_checkpoint {
        restored_from(case, &checkpoint)?
    } else {
        restored
    };
    let n_total = solver.particles().len() + flume.bodies.particles().len();
    for e in &mut entries {
        e.count = n_total;
    }
    // Keep the probe rows up to the snapshot, then append.
    let t = solver.clock().time;
    let probe_path = dir.join("probes.csv");
    probes::keep_rows_up_to(&probe_path, t)?;
    let probe_file = BufWriter::new(std::fs::OpenOptions::new().append(true).open(&probe_path)?);
    let next_output = next_after(case.time.output_interval, t);
    let next_probe = next_after(case.time.probe_interval(), t);
    Ok(Progress {
        solver,
        flume,
        entries,
        next_index: last + 1,
        probe_file,
        line_files: LineFiles::resume(dir, &case.probes, t)?,
        next_output,
        next_probe,
        earlier: earlier_totals(dir),
    })
}

/// `case` built and put in the state of snapshot `index` in `snap_dir`:
/// the fluid particles, the clock, Eq. 17's remembered accelerations and
/// the bodies' states, so that stepping on gives the run's own steps bit
/// for bit.
pub(crate) fn restored(case: &Case, snap_dir: &Path, index: usize) -> Result<(Solver, Flume)> {
    restored_from(case, &snap_dir.join(snapshot_name(index)))
}

/// [`restored`] from the snapshot or checkpoint file at `path`.
fn restored_from(case: &Case, path: &Path) -> Result<(Solver, Flume)> {
    let built = build(case)?;
    let (mut solver, mut flume) = (built.solver, built.flume);
    let names: Vec<String> = case.bodies.iter().map(|b| b.name.clone()).collect();
    let restart = read_restart(path, &names)?;
    *solver.particles_mut() = restart.fluid;
    solver.set_clock(restart.clock);
    solver.set_accelerations(restart.last_accel);
    flume.bodies.restore(restart.clock.time, &restart.bodies);
    flume.bodies.set_last_accelerations(&restart.body_accel);
    if let Some(reference) = &restart.neighbour_reference
        && !solver.restore_neighbours(reference)?
    {
        eprintln!(
            "warning: {} keeps a neighbour list that does not fit its particles; the run \
             rebuilds it and matches an uninterrupted one to rounding, not bit for bit",
            path.display()
        );
    }
    Ok((solver, flume))
}

/// The last complete snapshot of the run in `dir`, restored as by
/// [`restored`].
pub(crate) fn restored_last(case: &Case, dir: &Path) -> Result<(Solver, Flume)> {
    let snap_dir = dir.join("snapshots");
    let Some(&last) = snapshot_indices(&snap_dir).last() else {
        anyhow::bail!("{} has no snapshots to start from", snap_dir.display());
    };
    restored(case, &snap_dir, last)
}

/// The totals of the invocations before a resume, from the `summary.json`
/// the last one wrote; none when it is missing or unreadable (a killed run
/// writes none), so that only the time that was recorded is counted.
fn earlier_totals(dir: &Path) -> EarlierTotals {
    Summary::read(dir).map_or_else(EarlierTotals::default, |s| s.earlier_totals())
}

/// Snapshot, index and probe row at the current time.
fn write_output(case: &Case, dir: &Path, case_text: &str, run: &mut Progress) -> Result<()> {
    // The probe row first: a run killed between the two resumes from the
    // snapshot before, dropping the row and writing it again. (The other
    // way round, the row at the new snapshot would be lost for good.)
    write_probes(case, run)?;
    let index = run.next_index;
    run.next_index += 1;
    write_snapshot(
        &dir.join("snapshots"),
        index,
        &run.solver,
        &run.flume.bodies,
        case_text,
    )?;
    let count = run.solver.particles().len() + run.flume.bodies.particles().len();
    run.entries.push(Entry {
        time: run.solver.clock().time,
        file: snapshot_name(index),
        count,
    });
    write_xdmf(dir, &run.entries)?;
    run.solver.invalidate_neighbours();
    // A checkpoint from an earlier stop is behind this snapshot now.
    let checkpoint = dir.join("snapshots").join(CHECKPOINT);
    if checkpoint.exists() {
        std::fs::remove_file(&checkpoint)
            .with_context(|| format!("removing {}", checkpoint.display()))?;
    }
    Ok(())
}

/// A probe row (and the line profiles) at the current time. Between
/// snapshots this leaves the run's trajectory alone: the grid it may rebuild
/// is the one the next step would rebuild at the same positions.
fn write_probes(case: &Case, run: &mut Progress) -> Result<()> {
    let sample = probes::sample(case, &mut run.solver, &run.flume.bodies)?;
    probes::write_row(&mut run.probe_file, &sample.row)?;
    run.probe_file.flush()?;
    run.line_files.write(&sample.lines)
}

fn write_summary(dir: &Path, summary: &Summary) -> Result<()> {
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(summary)? + "\n",
    )?;
    Ok(())
}

fn progress_bar(t_end: f64, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stdout().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stdout());
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {percent:>3}% {msg} [{elapsed_precise} elapsed, ETA {eta}]",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("t = 0 of {t_end} s"));
    bar
}
