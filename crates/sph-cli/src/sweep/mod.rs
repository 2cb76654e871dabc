//! `sph-cli sweep`: response curves in one command. Every combination of
//! the swept values (`--set-list`, `--periods`) and force laws (`--law`) is
//! an independent run in its own folder, beside an empty-flume twin for the
//! incident wave; finished runs are reused and unfinished ones resumed, as
//! the validation suites do. The runs go `--jobs` at a time here, or to a
//! cluster as a Slurm job array or a command list (`--emit`), and
//! `--collect` builds the report (docs/cases.md, "Sweeps").

pub mod collect;
pub mod emit;
pub mod plan;

use crate::validate::Runner;
use anyhow::{Context, Result, bail, ensure};
use collect::{ERROR_FILE, Extras};
use plan::{Axis, Plan, PlannedRun, Request, Response};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Where a sweep's runs go when asked to run elsewhere.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Emit {
    /// A Slurm job-array script, `sweep.slurm`.
    Slurm,
    /// One command a line, `sweep.commands`, for GNU parallel or xargs.
    List,
}

/// `sph-cli sweep`'s arguments.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The case (a name from cases/ or a .ron path); with --collect or
    /// --run-index, the sweep's folder.
    pub target: String,
    /// Sweep a field over values: `--set-list bodies.1.mass=14,15,16`
    /// (repeatable; every combination runs; values are JSON, as --set).
    #[arg(long = "set-list", value_name = "PATH=V1,V2,…")]
    pub set_lists: Vec<String>,
    /// Shorthand for `--set-list` on the paddle's period, s.
    #[arg(long, value_delimiter = ',', value_name = "T1,T2,…")]
    pub periods: Vec<String>,
    /// Force laws of the swept body (repeatable or comma-separated):
    /// modified-as-printed, modified-relative, unmodified, pressure
    /// (default: the case's own).
    #[arg(long = "law", value_delimiter = ',', value_name = "LAW")]
    pub laws: Vec<String>,
    /// The body whose response is reported (default: the only moving one).
    #[arg(long)]
    pub body: Option<String>,
    /// Particle spacing, m, of every run.
    #[arg(long)]
    pub dx: Option<f64>,
    /// End time, s, of every run (default: derived from each period).
    #[arg(long = "t-end")]
    pub t_end: Option<f64>,
    /// Override a field of every run, as for `run` (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// The sweep's folder (default: runs/sweep-<case>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Runs at once on this machine, each on threads/N worker threads.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Worker threads in all (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write a cluster script instead of running.
    #[arg(long, value_enum)]
    pub emit: Option<Emit>,
    /// Build the report from the runs in the folder TARGET.
    #[arg(long, conflicts_with = "run_index")]
    pub collect: bool,
    /// Run the plan's run I in the folder TARGET (a cluster task).
    #[arg(long, value_name = "I")]
    pub run_index: Option<usize>,
    /// Plan (and write sweep.json) but run nothing: print each run's index,
    /// folder and case; with --run-index, print what that task would run.
    #[arg(long)]
    pub dry_run: bool,
    /// Allow more than 1,000 runs.
    #[arg(long)]
    pub yes: bool,
    /// A potential-flow curve to plot with the response: CSV
    /// `period,dof,rao,lag_deg` (validation/potential_flow.py curve).
    #[arg(long, value_name = "CSV")]
    pub potential_flow: Option<PathBuf>,
    /// A free-decay run whose natural period and damping mark the plots:
    /// `roll=DIR` (repeatable; sway, heave or roll).
    #[arg(long, value_name = "DOF=DIR")]
    pub decay: Vec<String>,
}

/// Runs `sph-cli sweep`.
pub fn sweep(args: SweepArgs, stop: Arc<AtomicBool>, command: String) -> Result<()> {
    ensure!(args.jobs >= 1, "--jobs must be at least 1");
    if args.collect {
        let dir = PathBuf::from(&args.target);
        let plan = Plan::read(&dir)?;
        return report(&plan, &dir, &args);
    }
    if let Some(i) = args.run_index {
        let dir = PathBuf::from(&args.target);
        let plan = Plan::read(&dir)?;
        let run = plan.run_at(i)?;
        if args.dry_run {
            println!("{i} {} {}", run.label, run.case.name);
            return Ok(());
        }
        return crate::in_pool(args.threads, || {
            run_one(&Runner::new(dir.clone(), stop), run)
        });
    }
    let plan = make_plan(&args, command)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("sweep-{}", plan.case)));
    if let Ok(old) = Plan::read(&dir) {
        ensure!(
            old.runs == plan.runs,
            "{} holds a different sweep ({}); choose another --out, or delete it",
            dir.display(),
            old.command
        );
    }
    plan.write(&dir)?;
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let per_job = (threads / args.jobs).max(1);
    if let Some(emit) = args.emit {
        let exe = std::env::current_exe()
            .ok()
            .and_then(|p| p.to_str().map(String::from))
            .unwrap_or_else(|| "sph-cli".into());
        let abs = std::path::absolute(&dir).unwrap_or(dir.clone());
        let (file, text) = match emit {
            Emit::Slurm => (
                "sweep.slurm",
                emit::slurm_script(&plan, &exe, &abs, per_job),
            ),
            Emit::List => (
                "sweep.commands",
                emit::command_list(&plan, &exe, &abs, per_job),
            ),
        };
        let path = dir.join(file);
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        println!(
            "{} runs planned in {}; {}: {}\nthen: sph-cli sweep --collect {}",
            plan.runs.len(),
            dir.display(),
            match emit {
                Emit::Slurm => "submit with sbatch",
                Emit::List => "run with GNU parallel (parallel -j N < FILE) or xargs",
            },
            path.display(),
            dir.display()
        );
        return Ok(());
    }
    if args.dry_run {
        for (i, r) in plan.runs.iter().enumerate() {
            println!("{i} {} {}", r.label, r.case.name);
        }
        return Ok(());
    }
    println!(
        "{} runs ({} points) in {}, {} at a time on {per_job} threads each",
        plan.runs.len(),
        plan.points.len(),
        dir.display(),
        args.jobs
    );
    run_all(&plan, &dir, args.jobs, per_job, &stop)?;
    ensure!(
        !stop.load(Ordering::Relaxed),
        "interrupted; run the same command again to continue"
    );
    report(&plan, &dir, &args)
}

/// The plan from the command line.
fn make_plan(args: &SweepArgs, command: String) -> Result<Plan> {
    let path =
        crate::case::find_case(&args.target, &crate::cases_dir()).map_err(anyhow::Error::msg)?;
    let (mut base, _) = crate::case::load_case_file(&path)?;
    let mut explicit = Vec::new();
    if let Some(dx) = args.dx {
        base.fluid.dx = dx;
    }
    if let Some(t) = args.t_end {
        base.time.end = t;
        explicit.push("time.end".to_string());
    }
    for s in &args.set {
        base = crate::overrides::apply_set(&base, s)?;
        if let Some((p, _)) = s.split_once('=') {
            explicit.push(p.trim().to_string());
        }
    }
    let mut axes = Vec::new();
    if !args.periods.is_empty() {
        axes.push(Axis {
            path: plan::period_path(&base)?,
            values: args.periods.iter().map(|v| v.trim().to_string()).collect(),
        });
    }
    for s in &args.set_lists {
        axes.push(plan::parse_axis(s)?);
    }
    ensure!(
        !axes.is_empty(),
        "nothing to sweep: give --periods or --set-list PATH=V1,V2,…"
    );
    let mut seen = Vec::new();
    for a in &axes {
        ensure!(
            !seen.contains(&a.path),
            "{} is swept twice (--periods is --set-list {0})",
            a.path
        );
        seen.push(a.path.clone());
    }
    plan::plan(&Request {
        base,
        axes,
        laws: args.laws.clone(),
        body: args.body.clone(),
        explicit,
        yes: args.yes,
        command,
    })
    .with_context(|| format!("planning the sweep of {}", crate::case::shown(&path)))
}

/// Runs one planned run, keeping its error in the run's folder for the
/// report.
fn run_one(runner: &Runner, run: &PlannedRun) -> Result<()> {
    let dir = runner.out.join(&run.label);
    let _ = std::fs::remove_file(dir.join(ERROR_FILE));
    match runner.run(&run.label, &run.case) {
        Ok(_) => Ok(()),
        Err(e) => {
            if !runner.stop.load(Ordering::Relaxed) {
                std::fs::create_dir_all(&dir).ok();
                std::fs::write(dir.join(ERROR_FILE), format!("{e:#}\n"))
                    .with_context(|| format!("writing {}", dir.join(ERROR_FILE).display()))?;
            }
            Err(e)
        }
    }
}

/// Runs every planned run, `jobs` at a time; a failed run is reported and
/// the others go on.
fn run_all(
    plan: &Plan,
    dir: &Path,
    jobs: usize,
    per_job: usize,
    stop: &Arc<AtomicBool>,
) -> Result<()> {
    let next = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..jobs.min(plan.runs.len()) {
            scope.spawn(|| {
                let runner = Runner {
                    quiet: jobs > 1,
                    ..Runner::new(dir.to_path_buf(), stop.clone())
                };
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= plan.runs.len() || stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let run = &plan.runs[i];
                    if let Err(e) = crate::in_pool(Some(per_job), || run_one(&runner, run)) {
                        failed.fetch_add(1, Ordering::Relaxed);
                        eprintln!("{}: failed: {e:#}", run.label);
                    }
                }
            });
        }
    });
    let failed = failed.into_inner();
    if failed > 0 {
        eprintln!("{failed} run(s) failed; the report lists their errors");
    }
    Ok(())
}

/// Builds the report with what the arguments add to it.
fn report(plan: &Plan, dir: &Path, args: &SweepArgs) -> Result<()> {
    let mut extras = Extras::default();
    if let Some(p) = &args.potential_flow {
        extras.theory = collect::read_theory(p)?;
    } else if dir.join("potential_flow.csv").exists() {
        extras.theory = collect::read_theory(&dir.join("potential_flow.csv"))?;
    }
    for d in &args.decay {
        let (dof, path) = d
            .split_once('=')
            .with_context(|| format!("--decay `{d}` must look like roll=DIR"))?;
        let response = match dof.trim() {
            "sway" => Response::Sway,
            "heave" => Response::Heave,
            "roll" => Response::Roll,
            other => bail!("--decay {d}: `{other}` is not sway, heave or roll"),
        };
        let path = PathBuf::from(path);
        let omega = collect::omega_of(collect::median_period(plan));
        let (tn, zeta) = collect::decay_of(&path, &plan.body, response, omega)
            .with_context(|| format!("--decay {d}"))?;
        extras.decays.push((response, tn, zeta, path));
    }
    let rows = collect::collect(plan, dir, &extras)?;
    let bad: Vec<String> = rows
        .iter()
        .filter(|r| r.status != "ok")
        .map(|r| format!("point {} ({}): {}", r.point, r.law, r.status))
        .collect();
    println!("report: {}", dir.join("report.md").display());
    println!("points: {}", dir.join("sweep.csv").display());
    ensure!(
        bad.is_empty(),
        "{} of {} runs have no figures:\n  {}",
        bad.len(),
        rows.len(),
        bad.join("\n  ")
    );
    Ok(())
}
