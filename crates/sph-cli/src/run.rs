//! Running a case: the time loop, its outputs and its progress bar.

use crate::case::{Case, build};
use crate::output::probes;
use crate::output::snapshot::{snapshot_name, write_snapshot};
use crate::output::summary::Summary;
use crate::output::xdmf::{Entry, write_xdmf};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::{BufWriter, IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

/// Options of one run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out: std::path::PathBuf,
    /// No progress bar.
    pub quiet: bool,
}

/// Runs `case` to its end time, writing everything into `opts.out`.
/// On a blow-up the error names the step, time, particle and position; the
/// snapshots written so far stay, and `summary.json` records the failure.
pub fn run_case(case: &Case, opts: &RunOptions) -> Result<Summary> {
    let dir = &opts.out;
    let snap_dir = dir.join("snapshots");
    std::fs::create_dir_all(&snap_dir)
        .with_context(|| format!("creating {}", snap_dir.display()))?;
    let case_text = ron::ser::to_string_pretty(case, ron::ser::PrettyConfig::default())?;
    std::fs::write(dir.join("case.ron"), &case_text)?;

    let built = build(case)?;
    let (mut solver, mut bodies) = (built.solver, built.bodies);
    let mut probe_file = BufWriter::new(std::fs::File::create(dir.join("probes.csv"))?);
    writeln!(probe_file, "{}", probes::header(&case.probes).join(","))?;

    let bar = progress_bar(case.time.end, opts.quiet);
    let mut entries = Vec::new();
    let n_total = solver.particles().len() + bodies.particles().len();
    let output = |solver: &mut sph_waves::bodies::fluid::Solver,
                  bodies: &sph_waves::bodies::Bodies,
                  entries: &mut Vec<Entry>,
                  probe_file: &mut BufWriter<std::fs::File>|
     -> Result<()> {
        let index = entries.len();
        write_snapshot(&snap_dir, index, solver, bodies, &case_text)?;
        entries.push(Entry {
            time: solver.clock().time,
            file: snapshot_name(index),
            count: n_total,
        });
        write_xdmf(dir, entries)?;
        let row = probes::sample(&case.probes, solver, bodies)?;
        probes::write_row(probe_file, &row)?;
        probe_file.flush()?;
        Ok(())
    };
    output(&mut solver, &bodies, &mut entries, &mut probe_file)?;

    let started = Instant::now();
    let mut next_output = case.time.output_interval;
    let mut failure = None;
    while solver.clock().time < case.time.end {
        if let Err(e) = solver.step(&mut bodies) {
            failure = Some(e.to_string());
            break;
        }
        let t = solver.clock().time;
        bar.set_position((t / case.time.end * 1000.0) as u64);
        bar.set_message(format!("t = {t:.4} s, step {}", solver.clock().step));
        if t >= next_output - 1e-12 || t >= case.time.end {
            output(&mut solver, &bodies, &mut entries, &mut probe_file)?;
            while next_output <= t + 1e-12 {
                next_output += case.time.output_interval;
            }
        }
    }
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let clock = solver.clock();
    let summary = Summary {
        case: case.name.clone(),
        fluid_particles: solver.particles().len(),
        boundary_particles: bodies.particles().len(),
        steps: clock.step,
        evaluations: clock.evaluations,
        simulated_time: clock.time,
        wall_seconds: wall,
        particle_evaluations_per_second: clock.evaluations as f64 * solver.particles().len() as f64
            / wall.max(1e-9),
        snapshots: entries.len(),
        threads: rayon::current_num_threads(),
        exit_state: if failure.is_some() {
            "failed"
        } else {
            "completed"
        }
        .into(),
        error: failure.clone(),
    };
    write_summary(dir, &summary)?;
    if let Some(e) = failure {
        anyhow::bail!(
            "{e}\nthe last good snapshot is {}",
            dir.join("snapshots")
                .join(snapshot_name(entries.len() - 1))
                .display()
        );
    }
    Ok(summary)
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
