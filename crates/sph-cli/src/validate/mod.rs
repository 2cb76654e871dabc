//! `sph-cli validate`: runs the paper's cases and the empty flume, compares them
//! with independent references and writes a Markdown report with SVG plots.
//!
//! Two tiers: `quick` (coarse, under 20 minutes on 2 cores) and `full` (the
//! resolutions `docs/validation.md` reports). Every comparison that has a
//! defensible tolerance is a [`report::Check`]; the command fails when one
//! does not hold. A run whose folder already holds a completed run of the
//! identical case is reused, so a report can be rebuilt without rerunning.

pub mod cavity;
pub mod decay;
pub mod floating;
pub mod in_waves;
pub mod plot;
pub mod report;
pub mod time_step;
pub mod waves;
pub mod wedge;
pub mod wedge_convergence;

use crate::case::{self, Case};
use crate::output::summary::Summary;
use crate::run::{RunOptions, run_case};
use anyhow::{Context, Result};
use report::Check;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// How much to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Tier {
    /// Coarse resolutions, minutes.
    Quick,
    /// The resolutions of docs/validation.md, hours.
    Full,
}

/// The comparisons `validate` can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Suite {
    /// The lid-driven cavity against Ghia et al. (1982), Section 4.1.
    Cavity,
    /// The wedge entry against momentum theory and Wagner, Section 4.2.
    Wedge,
    /// The wedge entry at several time steps: the lag of Eq. 17's `a_i`
    /// and the per-step Shepard filter.
    TimeStep,
    /// The wedge entry on a grid of sound speeds and spacings: convergence
    /// and the slam's compression.
    WedgeConvergence,
    /// The floating bodies' still-water draught and natural periods,
    /// Sections 4.3–4.4.
    Floating,
    /// The empty wave flume: height, wavelength, reflection, mean level.
    Waves,
    /// The floating bodies in regular waves: response, reflection,
    /// transmission and hull pressures, Sections 4.3–4.4.
    InWaves,
}

/// One suite's part of the report.
pub struct Section {
    /// Markdown, plots referenced by file name.
    pub markdown: String,
    /// Its asserted checks.
    pub checks: Vec<Check>,
}

/// Where runs go and how they are run.
pub struct Runner {
    /// The report's folder; each run gets a subfolder.
    pub out: PathBuf,
    /// Ctrl-C.
    pub stop: Arc<AtomicBool>,
    /// `--only`: the bundled cases to run (empty: all of them).
    pub only: Vec<String>,
    /// `--law`: the floating bodies' force laws to run (empty: all of them).
    pub laws: Vec<String>,
    /// `--set`: overrides applied to every case after the suite's own.
    pub sets: Vec<String>,
    /// No progress bars (several runs at once would interleave them).
    pub quiet: bool,
    /// `--reuse-only`: run nothing; a run not completed is an error.
    pub reuse_only: bool,
}

/// What of the suites to run: `--only`, `--law` and `--set`.
#[derive(Debug, Clone, Default)]
pub struct Selection {
    /// The bundled cases to run (empty: all of them).
    pub only: Vec<String>,
    /// The floating bodies' force laws to run (empty: all of them).
    pub laws: Vec<String>,
    /// Overrides applied to every case after the suite's own.
    pub sets: Vec<String>,
    /// Run nothing; report from the completed runs only.
    pub reuse_only: bool,
}

impl Runner {
    /// Runs into `out`, every case, until Ctrl-C sets `stop`.
    pub fn new(out: PathBuf, stop: Arc<AtomicBool>) -> Self {
        Self {
            out,
            stop,
            only: Vec::new(),
            laws: Vec::new(),
            sets: Vec::new(),
            quiet: false,
            reuse_only: false,
        }
    }

    /// Whether the force law labelled `label` is to be run (`--law`).
    pub fn includes_law(&self, label: &str) -> bool {
        self.laws.is_empty() || self.laws.iter().any(|l| l == label)
    }

    /// `runner.run`, but a run that fails for any reason other than a stop
    /// (Ctrl-C) becomes a failed check in `checks`, and `None`, so that one
    /// blow-up does not stop a suite that compares several laws.
    pub fn run_or_record(
        &self,
        label: &str,
        case: &Case,
        checks: &mut Vec<Check>,
    ) -> Result<Option<(PathBuf, Summary)>> {
        match self.run(label, case) {
            Ok(r) => Ok(Some(r)),
            Err(e) if !self.stop.load(std::sync::atomic::Ordering::Relaxed) => {
                println!("{label}: did not complete: {e:#}");
                checks.push(Check::completed(format!("{label}: completes"), &e));
                Ok(None)
            }
            Err(e) => Err(e),
        }
    }

    /// Whether the bundled case `name` is to be run (`--only`).
    pub fn includes(&self, name: &str) -> bool {
        self.only.is_empty() || self.only.iter().any(|o| o == name)
    }

    /// A bundled case with `dx`, and `--set`-style overrides.
    pub fn case(&self, name: &str, dx: f64, sets: &[&str]) -> Result<Case> {
        let path = case::find_case(name, &crate::cases_dir()).map_err(anyhow::Error::msg)?;
        let (mut c, _) = case::load_case_file(&path)?;
        c.fluid.dx = dx;
        for s in sets
            .iter()
            .copied()
            .chain(self.sets.iter().map(String::as_str))
        {
            c = crate::overrides::apply_set(&c, s)?;
        }
        case::build::check(&c)
            .map_err(|(field, msg)| anyhow::anyhow!("{name}: field `{field}`: {msg}"))?;
        Ok(c)
    }

    /// Runs `case` into `out/<label>`, or reuses a completed run of the same
    /// case there, or continues an unfinished one (interrupted, or killed
    /// with its snapshots on disk) from its last snapshot, so a long tier
    /// can be run a piece at a time. Returns the run's folder and summary.
    pub fn run(&self, label: &str, case: &Case) -> Result<(PathBuf, Summary)> {
        let dir = self.out.join(label);
        if let Some(summary) = reusable(&dir, case) {
            println!("{label}: reusing the completed run in {}", dir.display());
            return Ok((dir, summary));
        }
        anyhow::ensure!(
            !self.reuse_only,
            "{label}: not run yet (--reuse-only; {} holds no completed run of this case)",
            dir.display()
        );
        let resume = resumable(&dir, case);
        if resume {
            println!(
                "{label}: continuing the unfinished run in {}",
                dir.display()
            );
        } else {
            if dir.exists() {
                std::fs::remove_dir_all(&dir)
                    .with_context(|| format!("clearing {}", dir.display()))?;
            }
            println!("{label}: running {} at dx = {} m", case.name, case.fluid.dx);
        }
        let opts = RunOptions {
            out: dir.clone(),
            quiet: self.quiet,
            resume,
            stop: self.stop.clone(),
        };
        let summary = run_case(case, &opts).with_context(|| format!("validation run {label}"))?;
        anyhow::ensure!(
            summary.exit_state == "completed",
            "validation run {label} was {}",
            summary.exit_state
        );
        Ok((dir, summary))
    }
}

/// The summary of a completed run in `dir` of a case equal to `case` (as
/// parsed, so fields added since with their defaults still match).
fn reusable(dir: &Path, case: &Case) -> Option<Summary> {
    let (old, _) = case::load_case_file(&dir.join("case.ron")).ok()?;
    let summary = Summary::read(dir)?;
    (old == *case && summary.exit_state == "completed").then_some(summary)
}

/// Whether `dir` holds an unfinished run of a case equal to `case` with a
/// snapshot to continue from: no summary (the process was killed) or an
/// interrupted one. A failed run is not continued; it would fail again.
fn resumable(dir: &Path, case: &Case) -> bool {
    let same = case::load_case_file(&dir.join("case.ron")).is_ok_and(|(old, _)| old == *case);
    let state = Summary::read(dir).map(|s| s.exit_state);
    let snapshots = crate::output::snapshot::snapshot_indices(&dir.join("snapshots"));
    same && !snapshots.is_empty() && state.is_none_or(|s| s == "interrupted")
}

/// Reads a CSV of numbers with a header: (column names, rows).
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    parse_csv(&text).with_context(|| format!("parsing {}", path.display()))
}

/// Parses CSV text with a header; empty and text fields read as NaN (the
/// reference tables carry a notes column).
pub fn parse_csv(text: &str) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .context("empty file")?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Ok((header, rows))
}

/// The column called `name`.
pub fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Result<Vec<f64>> {
    let k = header
        .iter()
        .position(|h| h == name)
        .with_context(|| format!("no column `{name}`"))?;
    Ok(rows
        .iter()
        .map(|r| r.get(k).copied().unwrap_or(f64::NAN))
        .collect())
}

/// Runs the tier, writes `out/report.md`, and fails if a check fails.
pub fn validate(
    tier: Tier,
    suites: &[Suite],
    selection: &Selection,
    out: &Path,
    stop: Arc<AtomicBool>,
) -> Result<()> {
    let only = &selection.only;
    for o in only {
        case::find_case(o, &crate::cases_dir()).map_err(|e| anyhow::anyhow!("--only {o}: {e}"))?;
    }
    let known: Vec<&str> = floating::laws().iter().map(|(l, _)| *l).collect();
    if let Some(bad) = selection.laws.iter().find(|l| !known.contains(&l.as_str())) {
        anyhow::bail!("--law {bad}: not one of {}", known.join(", "));
    }
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let runner = Runner {
        only: only.clone(),
        laws: selection.laws.clone(),
        sets: selection.sets.clone(),
        reuse_only: selection.reuse_only,
        ..Runner::new(out.to_path_buf(), stop)
    };
    let mut sections = Vec::new();
    for suite in suites {
        sections.push(match suite {
            Suite::Cavity => cavity::suite(&runner, tier)?,
            Suite::Wedge => wedge::suite(&runner, tier)?,
            Suite::TimeStep => time_step::suite(&runner, tier)?,
            Suite::WedgeConvergence => wedge_convergence::suite(&runner, tier)?,
            Suite::Floating => floating::suite(&runner, tier)?,
            Suite::Waves => waves::suite(&runner, tier)?,
            Suite::InWaves => in_waves::suite(&runner, tier)?,
        });
    }
    let machine = machine();
    let tier_name = match tier {
        Tier::Quick => "quick",
        Tier::Full => "full",
    };
    let suite_flags: String = suites
        .iter()
        .map(|s| {
            let name = clap::ValueEnum::to_possible_value(s).map(|v| v.get_name().to_string());
            format!(" --suite {}", name.unwrap_or_default())
        })
        .collect();
    let only_flags: String = only
        .iter()
        .map(|o| format!(" --only {o}"))
        .chain(selection.laws.iter().map(|l| format!(" --law {l}")))
        .chain(selection.sets.iter().map(|s| format!(" --set {s}")))
        .chain(selection.reuse_only.then(|| " --reuse-only".to_string()))
        .collect();
    let mut md = format!(
        "Command: `sph-cli validate --tier {tier_name}{suite_flags}{only_flags}` ({tier_name} tier), wavesph {}, {machine}, release build.\n\n",
        env!("CARGO_PKG_VERSION")
    );
    let mut failed = Vec::new();
    for s in &sections {
        md += &s.markdown;
        md += "\n";
        failed.extend(
            s.checks
                .iter()
                .filter(|c| !c.passed())
                .map(|c| c.what.clone()),
        );
    }
    let path = out.join("report.md");
    std::fs::write(&path, md)?;
    println!("report: {}", path.display());
    anyhow::ensure!(failed.is_empty(), "failed checks: {}", failed.join("; "));
    Ok(())
}

/// CPU model and core count, for the report.
fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!("{model}, {} threads", rayon::current_num_threads())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reuse_only_runs_nothing_and_fails_each_missing_run() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("v");
        let err = validate(
            Tier::Quick,
            &[Suite::Cavity],
            &Selection {
                reuse_only: true,
                ..Selection::default()
            },
            &out,
            Arc::new(AtomicBool::new(false)),
        )
        .unwrap_err();
        // Both schemes at both resolutions are named as not run, and the
        // report says so; no run folder was made.
        let msg = format!("{err:#}");
        for label in ["cavity-recommended-25", "cavity-paper-50"] {
            assert!(msg.contains(&format!("{label}: completes")), "{msg}");
        }
        let report = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(report.contains("not run yet (--reuse-only"), "{report}");
        let folders = std::fs::read_dir(&out)
            .unwrap()
            .filter(|e| e.as_ref().unwrap().path().is_dir())
            .count();
        assert_eq!(folders, 0);
    }

    #[test]
    fn only_a_bundled_case_can_be_selected() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("v");
        let stop = Arc::new(AtomicBool::new(false));
        let err = validate(
            Tier::Quick,
            &[Suite::InWaves],
            &Selection {
                only: vec!["breakwater-c".to_string()],
                ..Selection::default()
            },
            &out,
            stop,
        )
        .unwrap_err();
        assert!(
            format!("{err:#}").contains("--only breakwater-c"),
            "{err:#}"
        );
        // Refused before anything is run or written.
        assert!(!out.exists());
        let runner = Runner {
            only: vec!["barge".into()],
            ..Runner::new(out.clone(), Arc::new(AtomicBool::new(false)))
        };
        assert!(runner.includes("barge") && !runner.includes("breakwater-a"));
        let err = validate(
            Tier::Quick,
            &[Suite::Floating],
            &Selection {
                laws: vec!["modified".to_string()],
                ..Selection::default()
            },
            &out,
            Arc::new(AtomicBool::new(false)),
        )
        .unwrap_err();
        assert!(
            format!("{err:#}").contains("--law modified: not one of"),
            "{err:#}"
        );
        assert!(!out.exists());
    }

    /// `--set` goes after the suite's own overrides, so it wins, and a bad
    /// path is an error that names it.
    #[test]
    fn a_validation_override_applies_after_the_suites_own() {
        let mut runner = Runner::new(PathBuf::from("unused"), Arc::new(AtomicBool::new(false)));
        runner.sets = vec!["fluid.c0=33".into(), "time.end=2.5".into()];
        let c = runner.case("flume", 0.05, &["time.end=1.0"]).unwrap();
        assert_eq!((c.fluid.c0, c.time.end), (33.0, 2.5));
        runner.sets = vec!["fluid.speed=1".into()];
        let err = runner.case("flume", 0.05, &[]).unwrap_err();
        assert!(format!("{err:#}").contains("no field `speed`"), "{err:#}");
    }
}
