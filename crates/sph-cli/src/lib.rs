//! # sph-cli
//!
//! The wavesph command line. [`run`] is the whole program, so that tests can
//! drive it without spawning a process.

pub mod bench;
pub mod case;
pub mod core_probe;
pub mod cpu;
pub mod memory;
pub mod output;
pub mod overrides;
pub mod run;
pub mod stolen_time;
pub mod sweep;
pub mod validate;
pub mod wave_analysis;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

pub use sph_waves as waves;

/// wavesph: a 2D WCSPH solver for waves hitting structures.
///
/// `sph-cli CASE` runs a case: a name from `cases/` or a path to a RON file.
/// `sph-cli CASE …` is short for `sph-cli run CASE …`.
#[derive(Debug, Parser)]
#[command(name = "sph-cli", version = version_line())]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a case.
    Run(RunArgs),
    /// Check a case and print its particle counts, h, dt, steps and cost.
    Check(CaseArgs),
    /// List the bundled cases.
    List,
    /// Run the cavity and wedge validation, compare with the references and
    /// write a Markdown report with SVG plots; fails if a check fails.
    Validate(ValidateArgs),
    /// Time a fixed number of steps of a case (no output): particles, steps,
    /// wall time, particle-evaluations per second, threads.
    Bench(BenchArgs),
    /// Wave heights, mean levels, wavelength and Goda–Suzuki reflection from
    /// a run's surface gauges (also written to RUN/waves.json).
    Waves(WavesArgs),
    /// Run a case over lists of values (wave periods, masses, laws) and
    /// report the body's response against period: `sweep barge --periods
    /// 0.8,1.0,1.2 --law pressure`, `--jobs N` here, `--emit slurm|list`
    /// for a cluster, then `--collect DIR`.
    Sweep(sweep::SweepArgs),
}

#[derive(Debug, Args)]
struct BenchArgs {
    /// A case name from cases/ or a path to a .ron file.
    #[arg(default_value = "dambreak")]
    case: String,
    /// Particle spacing, m (default: the case's).
    #[arg(long)]
    dx: Option<f64>,
    /// Start from the last snapshot of the run in DIR, with its own
    /// case.ron (CASE is then not used), so that the timed steps are those
    /// of a flowing state rather than the case's first steps at rest.
    #[arg(long, value_name = "DIR", conflicts_with = "dx")]
    from: Option<PathBuf>,
    /// Override any case field, as for `run`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
    /// Timed steps.
    #[arg(long, default_value_t = 50)]
    steps: u64,
    /// Worker threads (default: all cores); a list such as `1,2` times each
    /// thread count in turn.
    #[arg(long, value_delimiter = ',')]
    threads: Vec<usize>,
    /// Repeat the measurement this many times (each thread count in turn,
    /// every repeat from a freshly built case) and report the medians: on a
    /// shared machine single runs vary by 10% or more.
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Take a run again, up to three times, when the host took more than
    /// this percentage of the time the processors had work (Linux's steal,
    /// printed as `stolen`); the runs set aside are printed and counted, not
    /// used in the medians.
    #[arg(long, value_name = "PERCENT")]
    max_stolen: Option<f64>,
    /// Also print the result as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct WavesArgs {
    /// The run's output folder.
    run: PathBuf,
    /// Window start, s (default: five periods before the end of the record).
    #[arg(long)]
    from: Option<f64>,
    /// Window end, s (default: the end of the record).
    #[arg(long)]
    to: Option<f64>,
    /// Wave period, s (default: the paddle's).
    #[arg(long)]
    period: Option<f64>,
    /// Still-water depth, m (default: the paddle's target depth).
    #[arg(long)]
    depth: Option<f64>,
}

#[derive(Debug, Args)]
struct ValidateArgs {
    /// Quick (coarse, minutes) or full (the resolutions of docs/validation.md).
    #[arg(long, value_enum, default_value = "quick")]
    tier: validate::Tier,
    /// Which comparisons (repeat the flag; default: all of them).
    #[arg(long = "suite", value_enum)]
    suites: Vec<validate::Suite>,
    /// Report and run folder (default: runs/validation-<tier>). Completed
    /// runs of the same case there are reused.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Only these bundled cases (repeat the flag), in the suites that run
    /// several (floating, in-waves), so a long tier can be run and
    /// published one case at a time.
    #[arg(long = "only", value_name = "CASE")]
    only: Vec<String>,
    /// Only these force laws of a floating body (repeat the flag), in the
    /// suites that run each body with every law (floating, in-waves):
    /// modified-as-printed, modified-relative, unmodified or pressure.
    #[arg(long = "law", value_name = "LAW")]
    laws: Vec<String>,
    /// Override a field of every case the suites run, after their own
    /// settings: `--set fluid.kernel=WendlandC2` (repeatable; as for `run`).
    /// Runs made so are reused only by a validation with the same overrides.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
    /// Run nothing: report from the completed runs in the folder, and list
    /// each run not yet completed as a failed check (a long tier part-way).
    #[arg(long)]
    reuse_only: bool,
}

#[derive(Debug, Args)]
struct CaseArgs {
    /// A case name from cases/ or a path to a .ron file (with --resume: the
    /// run's own case.ron is used and this may be left out).
    #[arg(required_unless_present = "resume")]
    case: Option<String>,
    /// Continue the run in DIR from its last snapshot (bit for bit).
    #[arg(long, value_name = "DIR")]
    resume: Option<PathBuf>,
    /// Particle spacing, m (overrides fluid.dx; particles are regenerated).
    #[arg(long, allow_negative_numbers = true)]
    dx: Option<f64>,
    /// End time, s (overrides time.end).
    #[arg(long = "t-end", allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Override any case field: --set fluid.c0=30 (repeatable; the value is JSON).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
    /// Run or check a case whose estimated memory is above what this
    /// machine has available (refused otherwise, before allocating).
    #[arg(long)]
    allow_large: bool,
}

#[derive(Debug, Args)]
struct RunArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Output folder (default: runs/<case name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Replace a previous run in the output folder (its snapshots are deleted).
    #[arg(long)]
    overwrite: bool,
}

fn version_line() -> String {
    format!("{} (HDF5 {})", env!("CARGO_PKG_VERSION"), hdf5_version())
}

/// A run stopped by a signal (Ctrl-C, SIGTERM) after writing its final
/// snapshot: `main` exits with 130 or 143.
#[derive(Debug)]
pub struct Interrupted {
    /// The simulated time it stopped at, s.
    pub time: f64,
    /// The run's folder.
    pub out: PathBuf,
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "interrupted at t = {:.4} s; a final snapshot is written. Continue with: sph-cli run --resume {}",
            self.time,
            self.out.display()
        )
    }
}

impl std::error::Error for Interrupted {}

/// The version of the HDF5 C library wavesph is linked against.
pub fn hdf5_version() -> String {
    let (major, minor, release) = hdf5::library_version();
    format!("{major}.{minor}.{release}")
}

/// Where the bundled cases live: `WAVESPH_CASES`, else `cases/` of the workspace.
pub fn cases_dir() -> PathBuf {
    std::env::var_os("WAVESPH_CASES")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases"))
}

/// Loads a case and applies the command-line overrides.
fn resolve(args: &CaseArgs) -> Result<case::Case> {
    let path = match (&args.resume, &args.case) {
        (Some(dir), _) => dir.join("case.ron"),
        (None, Some(name)) => case::find_case(name, &cases_dir()).map_err(anyhow::Error::msg)?,
        (None, None) => anyhow::bail!("name a case, or --resume a run"),
    };
    // The file's values are checked after the overrides, so that `--set`
    // and `--dx` can fix a bad one, and the error quotes the value in use.
    let (mut c, text) = case::load_unchecked(&path)?;
    if let Some(dx) = args.dx {
        c.fluid.dx = dx;
    }
    if let Some(t) = args.t_end {
        c.time.end = t;
    }
    for s in &args.set {
        c = overrides::apply_set(&c, s)?;
    }
    memory::refuse_if_too_large(&c, args.allow_large)?;
    let overridden = args.dx.is_some() || args.t_end.is_some() || !args.set.is_empty();
    case::check_case(&c, &text, &path).map_err(|e| {
        if overridden {
            anyhow::anyhow!("{e} (with the command line's --dx, --t-end and --set applied)")
        } else {
            anyhow::Error::new(e)
        }
    })?;
    Ok(c)
}

/// Runs the program with the given arguments (the first is the program name).
pub fn run<I, T>(args: I) -> Result<()>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    run_until(args, Arc::new(AtomicBool::new(false)))
}

/// [`run`], stopping a simulation cleanly (final snapshot, `interrupted`
/// in the summary) once `stop` is set; `main` sets it on Ctrl-C.
pub fn run_until<I, T>(args: I, stop: Arc<AtomicBool>) -> Result<()>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let mut args: Vec<std::ffi::OsString> = args.into_iter().map(Into::into).collect();
    // `sph-cli CASE …` means `sph-cli run CASE …`.
    let first = args.get(1).and_then(|a| a.to_str()).unwrap_or("");
    let known = [
        "run", "check", "list", "validate", "waves", "bench", "sweep", "help",
    ];
    if args.len() > 1 && !first.starts_with('-') && !known.contains(&first) {
        args.insert(1, "run".into());
    }
    let command_line = args
        .iter()
        .skip(1)
        .map(|a| sweep::emit::shell_quote(&a.to_string_lossy()))
        .collect::<Vec<_>>()
        .join(" ");
    let cli = Cli::try_parse_from(args)?;
    match cli.command {
        Command::Sweep(args) => sweep::sweep(args, stop, format!("sph-cli {command_line}")),
        Command::List => {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            for name in case::known_cases(&cases_dir()) {
                let path = cases_dir().join(format!("{name}.ron"));
                let about = case::load_case_file(&path)
                    .map(|(c, _)| c.description)
                    .unwrap_or_else(|e| format!("(invalid: {e})"));
                match writeln!(out, "{name:<14} {about}") {
                    // `sph-cli list | head` closes the pipe early: not an error.
                    Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(()),
                    r => r?,
                }
            }
            Ok(())
        }
        // On a pool of its own, as a run is, so that its timed steps cost
        // what a run's do.
        Command::Check(args) => {
            let case = resolve(&args)?;
            in_pool(None, || check(&case))
        }
        Command::Run(args) => run_with(args, stop),
        Command::Bench(args) => {
            let case = resolve(&CaseArgs {
                case: Some(args.case),
                resume: args.from.clone(),
                dx: args.dx,
                t_end: None,
                set: args.set,
                allow_large: false,
            })?;
            anyhow::ensure!(args.repeat > 0, "--repeat must be at least 1");
            anyhow::ensure!(
                args.threads.iter().all(|&t| t > 0),
                "--threads must be at least 1"
            );
            let pools: Vec<Option<usize>> = if args.threads.is_empty() {
                vec![None]
            } else {
                args.threads.iter().map(|&t| Some(t)).collect()
            };
            if let Some(m) = args.max_stolen {
                anyhow::ensure!(
                    m > 0.0 && m <= 100.0,
                    "--max-stolen must be a percentage above 0 and at most 100, not {m}"
                );
            }
            let limit = args.max_stolen.map(|m| m / 100.0);
            let (mut results, mut set_aside) = (Vec::new(), Vec::new());
            for _ in 0..args.repeat {
                for &threads in &pools {
                    for attempt in 0..=bench::RETRIES {
                        let result = in_pool(threads, || {
                            bench::bench(&case, args.from.as_deref(), args.steps)
                        })?;
                        print!("{}", bench::format_bench(&result));
                        if attempt < bench::RETRIES && bench::too_stolen(&result, limit) {
                            println!("(set aside: more stolen than --max-stolen; taken again)");
                            set_aside.push(result);
                        } else {
                            results.push(result);
                            break;
                        }
                    }
                }
            }
            let summary = bench::summarise(&results);
            if results.len() > 1 {
                print!("{}", bench::format_summary(&summary));
            }
            if !set_aside.is_empty() {
                println!(
                    "{} run(s) set aside for stolen time above {}%",
                    set_aside.len(),
                    args.max_stolen.unwrap_or_default()
                );
            }
            if args.json {
                let json = serde_json::json!({
                    "runs": results,
                    "medians": summary,
                    "set_aside": set_aside,
                });
                println!("{}", serde_json::to_string_pretty(&json)?);
            }
            Ok(())
        }
        Command::Waves(args) => {
            let report = wave_analysis::analyse(
                &args.run,
                wave_analysis::WaveOptions {
                    from: args.from,
                    to: args.to,
                    period: args.period,
                    depth: args.depth,
                },
            )?;
            print!("{}", wave_analysis::format_report(&report));
            let path = args.run.join("waves.json");
            std::fs::write(&path, serde_json::to_string_pretty(&report)?)
                .with_context(|| format!("writing {}", path.display()))?;
            Ok(())
        }
        Command::Validate(args) => {
            let out = args.out.unwrap_or_else(|| {
                PathBuf::from("runs").join(match args.tier {
                    validate::Tier::Quick => "validation-quick",
                    validate::Tier::Full => "validation-full",
                })
            });
            let suites = if args.suites.is_empty() {
                <validate::Suite as clap::ValueEnum>::value_variants().to_vec()
            } else {
                args.suites
            };
            in_pool(args.threads, || {
                validate::validate(
                    args.tier,
                    &suites,
                    &validate::Selection {
                        only: args.only,
                        laws: args.laws,
                        sets: args.sets,
                        reuse_only: args.reuse_only,
                    },
                    &out,
                    stop,
                )
            })
        }
    }
}

/// The process's resident memory (Linux `VmRSS`), bytes.
fn resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Runs `f` on a pool of `threads` worker threads (default: rayon's choice,
/// one per core or `RAYON_NUM_THREADS`). `f` itself runs on one of the
/// workers, so each parallel loop of a step is a join among the workers:
/// called from outside a pool, every loop would be injected into it and the
/// caller woken afterwards, which costs a 10k-particle run 8–15% of its
/// speed (docs/perf-log/2026-12.md, step 7).
pub(crate) fn in_pool<R: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> Result<R> + Send,
) -> Result<R> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        anyhow::ensure!(n > 0, "--threads must be at least 1");
        let cores = std::thread::available_parallelism().map_or(n, usize::from);
        if n > cores {
            eprintln!(
                "warning: --threads {n} is more than this machine's {cores} cores; using {cores}"
            );
        }
        builder = builder.num_threads(n.min(cores));
    }
    builder
        .build()
        .context("building the thread pool")?
        .install(f)
}

/// Above this stolen share a run's timings are noted as the host's: a few
/// percent is ordinary on a shared machine, a tenth slows every phase.
const NOTED_STOLEN_SHARE: f64 = 0.1;

fn run_with(args: RunArgs, stop: Arc<AtomicBool>) -> Result<()> {
    let case = resolve(&args.case)?;
    if let Some(w) = low_sound_speed(&case) {
        eprintln!("{w}");
    }
    let out = match (&args.case.resume, &args.out) {
        (Some(dir), _) => dir.clone(),
        (None, Some(out)) => out.clone(),
        (None, None) => PathBuf::from("runs").join(&case.name),
    };
    let resume = args.case.resume.is_some();
    let old = out.join("snapshots");
    let old_snapshots = std::fs::read_dir(&old)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter(|e| e.path().extension().is_some_and(|x| x == "h5"))
                .count()
        })
        .unwrap_or(0);
    if let Some(dir) = &args.case.resume {
        resume_overrides(&args.case, dir, &case)?;
    }
    if !resume && old_snapshots > 0 {
        // Not while another process writes there.
        let _lock = output::lock::lock_run_dir(&out)?;
        if !args.overwrite {
            anyhow::bail!(
                "{} already holds a run ({old_snapshots} snapshots). Continue it with --resume {}, write elsewhere with --out, or replace it with --overwrite",
                out.display(),
                out.display()
            );
        }
        std::fs::remove_dir_all(&old).with_context(|| format!("removing {}", old.display()))?;
    }
    let opts = run::RunOptions {
        out: out.clone(),
        quiet: args.quiet,
        resume,
        stop,
    };
    let summary = in_pool(args.threads, || run::run_case(&case, &opts))?;
    if summary.density_floor_hits > 0 {
        eprintln!(
            "note: the density floor (fluid.density_floor) held {} particle-steps; see summary.json",
            summary.density_floor_hits
        );
    }
    if let Some(share) = summary.stolen_share.filter(|&s| s > NOTED_STOLEN_SHARE) {
        eprintln!(
            "note: the host took {:.0}% of the time this machine's processors had work (stolen_share in summary.json); the wall time and throughput are slower than the code",
            100.0 * share
        );
    }
    if summary.exit_state == "interrupted" {
        return Err(Interrupted {
            time: summary.simulated_time,
            out: out.clone(),
        }
        .into());
    }
    // The summary line even with --quiet, which hides only the progress bar
    // and the phase breakdown.
    println!(
        "{}: {} fluid + {} boundary particles, {} steps to t = {:.4} s in {:.1} s ({:.2e} particle-evaluations/s); output in {}",
        summary.case,
        summary.fluid_particles,
        summary.boundary_particles,
        summary.steps,
        summary.simulated_time,
        summary.wall_seconds,
        summary.particle_evaluations_per_second,
        out.display()
    );
    if !args.quiet
        && let Some(phases) = &summary.phase_seconds
    {
        print!("{}", bench::format_phases(phases, summary.wall_seconds));
    }
    println!(
        "open {} in ParaView (File > Open, then Apply) to see the particles over time",
        out.join("snapshots.xdmf").display()
    );
    Ok(())
}

/// The case's speed scale: free fall over the water's depth, `√(2gD)`, or
/// the fastest moving wall or body.
fn speed_scale(case: &case::Case) -> f64 {
    let g = case.fluid.gravity.length();
    let depth = case
        .fill
        .iter()
        .map(|f| f.max.y - f.min.y)
        .fold(0.0, f64::max);
    let body_speed = case
        .bodies
        .iter()
        .map(|b| match b.motion {
            case::Motion::Sliding { velocity } => velocity.length(),
            case::Motion::Sinusoidal(m) => {
                m.amplitude.length() * 2.0 * std::f64::consts::PI / m.period
            }
            _ => b.velocity.length(),
        })
        .fold(0.0, f64::max);
    (2.0 * g * depth).sqrt().max(body_speed)
}

/// A warning for a sound speed far below the case's speed scale: at
/// `c0 = 5 u` the density varies by about 4% where the water moves at `u`,
/// against the 1% that `c0 = 10 u` keeps.
fn low_sound_speed(case: &case::Case) -> Option<String> {
    let u = speed_scale(case);
    (case.fluid.c0 < 5.0 * u).then(|| {
        format!(
            "warning: c0 = {} m/s is below 5 × {u:.2} m/s (the speed scale, √(2gD) or the fastest \
             wall): where the water moves that fast its density varies by more than 4% (10 × keeps \
             it under 1%)",
            case.fluid.c0
        )
    })
}

/// What `--resume` may change: a later `--t-end` and `--threads`. Any
/// other override that changes the case recorded in `dir/case.ron` is
/// refused, naming the fields; an allowed `--t-end` is written into
/// `case.ron` and noted in `dir/resume.log`.
fn resume_overrides(args: &CaseArgs, dir: &Path, case: &case::Case) -> Result<()> {
    let path = dir.join("case.ron");
    let (recorded, _) = case::load_case_file(&path)?;
    if let Some(name) = &args.case
        && name != &recorded.name
    {
        anyhow::bail!(
            "--resume {} continues its own case `{}` (its case.ron); leave out `{name}`",
            dir.display(),
            recorded.name
        );
    }
    let mut same_end = case.clone();
    same_end.time.end = recorded.time.end;
    let differs = overrides::differences(&recorded, &same_end)?;
    if !differs.is_empty() {
        anyhow::bail!(
            "--resume {} cannot change the run's physics; these differ from its case.ron: {}. \
             Start a new run with --out for that",
            dir.display(),
            differs.join(", ")
        );
    }
    if case.time.end != recorded.time.end {
        // Where the run is: its summary's time, or (killed, with none) its
        // last snapshot's.
        let snaps = dir.join("snapshots");
        let last_snapshot = output::snapshot::snapshot_indices(&snaps)
            .last()
            .and_then(|&k| {
                let f = hdf5::File::open(snaps.join(output::snapshot::snapshot_name(k))).ok()?;
                f.attr("time").ok()?.read_scalar::<f64>().ok()
            })
            .unwrap_or(0.0);
        let now = output::summary::Summary::read(dir)
            .map_or(0.0, |s| s.simulated_time)
            .max(last_snapshot);
        anyhow::ensure!(
            case.time.end > now,
            "--t-end {} is not later than the run's present time, {now} s",
            case.time.end
        );
        let text = ron::ser::to_string_pretty(case, ron::ser::PrettyConfig::default())?;
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        use std::io::Write;
        let mut log = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(dir.join("resume.log"))?;
        writeln!(
            log,
            "resumed at t = {now} s with --t-end {} (was {})",
            case.time.end, recorded.time.end
        )?;
    }
    Ok(())
}

fn check(case: &case::Case) -> Result<()> {
    let resident_before = resident_bytes();
    let built = case::build(case)?;
    let (mut solver, mut flume) = (built.solver, built.flume);
    // One step to allocate every buffer, then a few on the clock.
    bench::time_steps(&mut solver, &mut flume, 1, 0)?;
    let resident_after = resident_bytes();
    // The median of single steps, timed for at least 5 steps and 1 s (at
    // most 2,000): three steps on the clock read up to 1.6 times apart
    // from one call to the next on a shared machine, and a window of 0.3 s
    // now and then caught a slow spell and read 1.4–1.7 times high.
    let mut times = Vec::new();
    let started = std::time::Instant::now();
    let mut blew_up = None;
    while times.len() < 2000 && (times.len() < 5 || started.elapsed().as_secs_f64() < 1.0) {
        match bench::time_steps(&mut solver, &mut flume, 0, 1) {
            Ok(t) => times.push(t.wall_seconds),
            // A case that fails within its first steps is worth knowing
            // about; the estimate uses the steps before.
            Err(e) if !times.is_empty() => {
                blew_up = Some(format!("{e:#}"));
                break;
            }
            Err(e) => return Err(e),
        }
    }
    if let Some(e) = &blew_up {
        eprintln!("warning: the case failed while check timed its steps: {e}");
    }
    times.sort_by(f64::total_cmp);
    let timed_steps = times.len();
    let step_seconds = times[timed_steps / 2];
    let bodies = &flume.bodies;
    let s = solver.settings();
    let h = s.h();
    let u_ref = speed_scale(case);
    let dt = s
        .time_step
        .fixed
        .unwrap_or(s.time_step.cfl * h / (s.c0 + u_ref));
    let steps = (case.time.end / dt).ceil();
    let nf = solver.particles().len();
    let nb = bodies.particles().len();
    println!("case        {}", case.name);
    println!(
        "particles   {nf} fluid, {nb} boundary in {} bodies",
        bodies.bodies().len()
    );
    // Each wall's and body's force law, and the α of Eq. 14 a repulsive
    // one uses (a floating body's from the rule of docs/bodies.md when the
    // case leaves it unset).
    for (body, alpha) in bodies.bodies().iter().zip(bodies.alphas()) {
        let law = body.force_law.label();
        let stiffness = match body.force_law {
            sph_waves::bodies::ForceLaw::Pressure => String::new(),
            _ => format!(", α = {alpha:.4} m²/s²"),
        };
        let springs: String = [
            ("sway", body.restoring.sway),
            ("heave", body.restoring.heave),
            ("roll", body.restoring.roll),
        ]
        .iter()
        .filter_map(|(dof, s)| {
            s.map(|s| format!(", {dof} spring k = {} c = {}", s.stiffness, s.damping))
        })
        .collect();
        println!("body        {}: {law}{stiffness}{springs}", body.name);
    }
    println!(
        "dx, h       {} m, {:.5} m (h/dx = {})",
        s.dx, h, s.h_over_dx
    );
    println!(
        "c0          {} m/s (10 × √(2gD) = {:.2} m/s)",
        s.c0,
        10.0 * u_ref
    );
    println!("dt          ≈ {dt:.3e} s (acoustic limit at |u| = √(2gD))");
    println!(
        "integrator  {:?}, {} evaluations a step",
        s.integrator,
        s.integrator.stages()
    );
    if let Some(plan) = solver.pair_loop_plan() {
        println!("pair loop   {plan}");
    }
    println!(
        "steps       ≈ {steps:.0} to t = {} s, output every {} s",
        case.time.end, case.time.output_interval
    );
    println!(
        "cost        ≈ {} on {} threads ({:.2e} s a step, the median of {timed_steps} steps here)",
        memory::duration(steps * step_seconds),
        rayon::current_num_threads(),
        step_seconds
    );
    match (resident_before, resident_after) {
        (Some(b), Some(a)) => println!(
            "memory      {:.1} MB resident for the run, {:.0} B per particle",
            a.saturating_sub(b) as f64 / 1e6,
            a.saturating_sub(b) as f64 / (nf + nb) as f64
        ),
        _ => println!("memory      (not measurable here: no /proc/self/status)"),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::in_pool;

    /// A case runs on one of its pool's workers, with or without
    /// `--threads`, so a step's parallel loops are joins among the workers
    /// and not injections from outside the pool.
    #[test]
    fn a_run_executes_on_a_worker_of_its_pool() {
        for threads in [None, Some(1), Some(2)] {
            let (index, count) = in_pool(threads, || {
                Ok((rayon::current_thread_index(), rayon::current_num_threads()))
            })
            .unwrap();
            assert!(index.is_some(), "{threads:?}: not on a worker");
            if let Some(n) = threads {
                assert_eq!(count, n);
            }
        }
    }
}
