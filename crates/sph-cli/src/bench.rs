//! `sph-cli bench [CASE]`: a fixed, reproducible throughput measurement.
//!
//! The case is built as for a run, stepped a few times untimed (the first
//! neighbour build, the first touch of memory), then stepped `steps` times
//! on the clock with no output or probes. One particle-evaluation is the
//! full rate computation of one fluid particle at one stage (continuity,
//! momentum with artificial pressure, viscosity, the solid–fluid forces and
//! the neighbour search amortised over the steps), as in `summary.json`.
//!
//! The case's first steps have the water at rest, on its lattice, where
//! every interior particle has the same neighbours. `--from RUN` starts
//! instead from the last snapshot of a run, so that the timed steps are a
//! flowing state's, with the neighbour counts and list rebuilds a run has.

use crate::case::{self, Case};
use crate::core_probe::{self, CoreProbes};
use crate::stolen_time;
use anyhow::{Context, Result};
use serde::Serialize;
use sph_waves::bodies::fluid::{PhaseTimes, Solver};
use sph_waves::flume::Flume;
use std::path::Path;
use std::time::Instant;

/// Untimed steps before the clock starts.
const WARM_UP: u64 = 5;

/// One benchmark's figures.
#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    /// Case name.
    pub case: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Wall and body particles.
    pub boundary_particles: usize,
    /// The simulated time the timed steps start from (after the warm-up):
    /// near 0 for a fresh case, a run's last snapshot with `--from`.
    pub start_time: f64,
    /// Timed steps.
    pub steps: u64,
    /// Timed rate evaluations (4 per RK4 step, 2 per symplectic one).
    pub evaluations: u64,
    /// Wall time of the timed steps, s.
    pub wall_seconds: f64,
    /// Fluid particles × evaluations / wall seconds.
    pub particle_evaluations_per_second: f64,
    /// Worker threads.
    pub threads: usize,
    /// The timed steps' wall seconds by phase.
    pub phase_seconds: PhaseTimes,
    /// How much of a core the process got just before and after the timed
    /// steps.
    pub core_probes: CoreProbes,
    /// The share of the time the machine's processors had work during the
    /// timed steps that the host gave to other machines
    /// (`stolen_time.rs`); none where it cannot be read.
    pub stolen_share: Option<f64>,
    /// The processor (`cpu.rs`), when known.
    pub cpu: Option<String>,
}

/// What [`time_steps`] measured.
#[derive(Debug, Clone, Copy)]
pub struct Timed {
    /// The simulated time the timed steps started from (after the warm-up).
    pub start_time: f64,
    /// Rate evaluations.
    pub evaluations: u64,
    /// Wall seconds.
    pub wall_seconds: f64,
    /// Wall seconds by phase.
    pub phases: PhaseTimes,
    /// The share of the processors' busy time the host took
    /// (`stolen_time.rs`).
    pub stolen_share: Option<f64>,
}

/// Steps `solver` `warm_up` times untimed, then `steps` times on the clock.
pub fn time_steps(
    solver: &mut Solver,
    coupling: &mut Flume,
    warm_up: u64,
    steps: u64,
) -> Result<Timed> {
    for _ in 0..warm_up {
        solver.step(coupling).context("warm-up step")?;
    }
    let start_time = solver.clock().time;
    let (before, phases_before) = (solver.clock().evaluations, solver.phase_times());
    let start = Instant::now();
    let (stepped, stolen_share) = stolen_time::around(|| {
        (0..steps).try_for_each(|_| solver.step(coupling).context("timed step").map(drop))
    });
    stepped?;
    Ok(Timed {
        start_time,
        evaluations: solver.clock().evaluations - before,
        wall_seconds: start.elapsed().as_secs_f64(),
        phases: solver.phase_times().since(&phases_before),
        stolen_share,
    })
}

/// Builds `case`, or restores the last snapshot of the run in `from` (whose
/// case `case` must be), and times `steps` steps of it.
pub fn bench(case: &Case, from: Option<&Path>, steps: u64) -> Result<BenchResult> {
    anyhow::ensure!(steps > 0, "--steps must be at least 1");
    let (mut solver, mut flume) = match from {
        Some(dir) => crate::run::restored_last(case, dir)?,
        None => {
            let built = case::build(case)?;
            (built.solver, built.flume)
        }
    };
    let (timed, core_probes) =
        core_probe::around(|| time_steps(&mut solver, &mut flume, WARM_UP, steps));
    let Timed {
        start_time,
        evaluations,
        wall_seconds,
        phases,
        stolen_share,
    } = timed?;
    let fluid_particles = solver.particles().len();
    Ok(BenchResult {
        case: case.name.clone(),
        fluid_particles,
        boundary_particles: flume.bodies.particles().len(),
        start_time,
        steps,
        evaluations,
        wall_seconds,
        particle_evaluations_per_second: fluid_particles as f64 * evaluations as f64 / wall_seconds,
        threads: rayon::current_num_threads(),
        phase_seconds: phases,
        core_probes,
        stolen_share,
        cpu: crate::cpu::description(),
    })
}

/// The result as the lines `sph-cli bench` prints.
pub fn format_bench(r: &BenchResult) -> String {
    let mut out = format!(
        "case        {}\nparticles   {} fluid, {} boundary\nsteps       {} ({} evaluations, after {WARM_UP} untimed, from t = {:.4} s)\n\
         wall        {:.3} s\nthroughput  {:.3e} particle-evaluations/s\nthreads     {}\ncore probe  {}\nstolen      {}\ncpu         {}\n",
        r.case,
        r.fluid_particles,
        r.boundary_particles,
        r.steps,
        r.evaluations,
        r.start_time,
        r.wall_seconds,
        r.particle_evaluations_per_second,
        r.threads,
        r.core_probes.text(),
        stolen_time::text(r.stolen_share),
        r.cpu.as_deref().unwrap_or("unknown")
    );
    out += &format_phases(&r.phase_seconds, r.wall_seconds);
    out
}

/// One line a phase, its seconds and share of `wall_seconds`, and the rest.
pub fn format_phases(phases: &PhaseTimes, wall_seconds: f64) -> String {
    let share = |s: f64| 100.0 * s / wall_seconds.max(1e-12);
    let mut out = String::from("phases\n");
    for (name, s) in phases.named() {
        out += &format!("  {name:<17}{s:>9.3} s {:>5.1}%\n", share(s));
    }
    let rest = wall_seconds - phases.total();
    out += &format!("  {:<17}{rest:>9.3} s {:>5.1}%\n", "other", share(rest));
    out
}

/// How many times `sph-cli bench --max-stolen` takes a run again before it
/// keeps the last one whatever its stolen share: the host's spells of steal
/// last minutes, so a few tries either find a quiet moment or show there is
/// none.
pub const RETRIES: usize = 3;

/// Whether the host took more of `r`'s processor time than `limit` (a
/// share, 0–1). A run whose share could not be read is kept: there is
/// nothing to judge it by.
pub fn too_stolen(r: &BenchResult, limit: Option<f64>) -> bool {
    matches!((r.stolen_share, limit), (Some(s), Some(m)) if s > m)
}

/// The median throughput of repeated runs at one thread count.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BenchMedian {
    /// Worker threads.
    pub threads: usize,
    /// Each run's particle-evaluations per second, in run order.
    pub runs: Vec<f64>,
    /// Their median.
    pub median: f64,
    /// `median / (threads × the 1-thread median)`, when 1 thread was timed too.
    pub parallel_efficiency: Option<f64>,
    /// The largest stolen share among the runs (`stolen_time.rs`), where
    /// any could be read.
    pub most_stolen: Option<f64>,
}

/// Groups `results` by thread count (in order of first appearance) and takes
/// each group's median throughput.
pub fn summarise(results: &[BenchResult]) -> Vec<BenchMedian> {
    let mut groups: Vec<BenchMedian> = Vec::new();
    for r in results {
        let rate = r.particle_evaluations_per_second;
        let k = groups
            .iter()
            .position(|g| g.threads == r.threads)
            .unwrap_or_else(|| {
                groups.push(BenchMedian {
                    threads: r.threads,
                    runs: Vec::new(),
                    median: 0.0,
                    parallel_efficiency: None,
                    most_stolen: None,
                });
                groups.len() - 1
            });
        let g = &mut groups[k];
        g.runs.push(rate);
        g.most_stolen = match (g.most_stolen, r.stolen_share) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
    }
    for g in &mut groups {
        g.median = median(&g.runs);
    }
    let one = groups.iter().find(|g| g.threads == 1).map(|g| g.median);
    for g in &mut groups {
        g.parallel_efficiency = one.map(|m1| g.median / (g.threads as f64 * m1));
    }
    groups
}

/// The median of `values` (the mean of the middle two for an even count).
fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The medians as the lines `sph-cli bench --repeat` prints last.
pub fn format_summary(medians: &[BenchMedian]) -> String {
    let mut out = String::from(
        "medians
",
    );
    for g in medians {
        let runs: Vec<String> = g.runs.iter().map(|r| format!("{r:.3e}")).collect();
        out += &format!(
            "  {} thread(s): {:.3e} particle-evaluations/s (runs {})",
            g.threads,
            g.median,
            runs.join(", ")
        );
        if let Some(e) = g.parallel_efficiency.filter(|_| g.threads > 1) {
            out += &format!(", parallel efficiency {:.1}%", 100.0 * e);
        }
        if let Some(s) = g.most_stolen {
            out += &format!(", up to {:.1}% stolen", 100.0 * s);
        }
        out += "\n";
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core_probe::CoreProbe;

    #[test]
    fn a_bench_counts_its_own_steps_and_particles() {
        let path = case::find_case("dambreak", &crate::cases_dir()).unwrap();
        let (mut c, _) = case::load_case_file(&path).unwrap();
        c.fluid.dx = 0.05;
        let r = bench(&c, None, 3).unwrap();
        // 0.5 m × 1 m of water at dx = 0.05: 10 × 20 particles.
        assert_eq!(r.fluid_particles, 200);
        assert_eq!((r.steps, r.evaluations), (3, 12));
        assert!(r.wall_seconds > 0.0 && r.particle_evaluations_per_second.is_finite());
        // The phases are parts of the timed steps' wall time.
        let p = r.phase_seconds;
        assert!(p.named().iter().all(|&(_, s)| s >= 0.0), "{p:?}");
        assert!(p.fluid_rates > 0.0 && p.stage_update > 0.0, "{p:?}");
        assert!(p.total() <= r.wall_seconds, "{p:?} in {} s", r.wall_seconds);
        assert!(format_bench(&r).contains("fluid rates"));
        assert!(bench(&c, None, 0).is_err());
    }

    /// `--from` times the steps after a run's last snapshot: its clock and
    /// its particles, not the case's first steps.
    #[test]
    fn a_bench_from_a_run_starts_at_its_last_snapshot() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("db");
        let out = dir.to_str().unwrap();
        let args = ["dambreak", "--dx", "0.05", "--t-end", "0.1", "--quiet"];
        crate::run(["sph-cli"].into_iter().chain(args).chain(["--out", out])).unwrap();
        let (c, _) = case::load_case_file(&dir.join("case.ron")).unwrap();

        let fresh = bench(&c, None, 2).unwrap();
        let from = bench(&c, Some(&dir), 2).unwrap();
        // The last snapshot is at t = 0.1 s; the warm-up's five steps of
        // about 0.4 ms each follow it. A fresh case starts at 0.
        assert!(
            (0.1..0.11).contains(&from.start_time),
            "{}",
            from.start_time
        );
        assert!(fresh.start_time < 0.01, "{}", fresh.start_time);
        assert_eq!((from.fluid_particles, from.evaluations), (200, 8));
        assert!(format_bench(&from).contains("from t = 0.10"));

        // A folder with no snapshots is an error that names it.
        let empty = tmp.path().join("empty");
        std::fs::create_dir_all(&empty).unwrap();
        let e = bench(&c, Some(&empty), 1).unwrap_err().to_string();
        assert!(e.contains("no snapshots") && e.contains("empty"), "{e}");
    }

    fn result(threads: usize, rate: f64) -> BenchResult {
        let probe = CoreProbe {
            latency_ns: 1.0,
            throughput_ns: 0.5,
        };
        BenchResult {
            case: "x".into(),
            fluid_particles: 1,
            boundary_particles: 0,
            start_time: 0.0,
            steps: 1,
            evaluations: 4,
            wall_seconds: 1.0,
            particle_evaluations_per_second: rate,
            threads,
            phase_seconds: PhaseTimes::default(),
            core_probes: CoreProbes {
                before: vec![probe],
                after: vec![probe],
            },
            stolen_share: None,
            cpu: None,
        }
    }

    #[test]
    fn only_a_run_more_stolen_than_the_limit_is_too_stolen() {
        let mut r = result(2, 1.0);
        assert!(!too_stolen(&r, Some(0.05)), "an unread share is kept");
        r.stolen_share = Some(0.05);
        assert!(!too_stolen(&r, Some(0.05)));
        assert!(!too_stolen(&r, None));
        r.stolen_share = Some(0.43);
        assert!(too_stolen(&r, Some(0.05)));
    }

    #[test]
    fn medians_group_by_thread_count_and_give_the_efficiency() {
        let runs = [
            result(1, 5.0),
            result(2, 9.0),
            result(1, 4.0),
            result(2, 8.0),
            result(1, 6.0),
            result(2, 10.0),
            result(2, 12.0),
        ];
        let mut runs = runs;
        // One 2-thread run read its stolen share, another did not.
        runs[1].stolen_share = Some(0.25);
        runs[3].stolen_share = Some(0.125);
        let s = summarise(&runs);
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].most_stolen, s[1].most_stolen), (None, Some(0.25)));
        assert!(format_summary(&s).contains("efficiency 95.0%, up to 25.0% stolen"));
        assert_eq!((s[0].threads, s[0].median), (1, 5.0));
        // Even count: the mean of the middle two of 8, 9, 10, 12.
        assert_eq!((s[1].threads, s[1].median), (2, 9.5));
        assert_eq!(s[1].runs, vec![9.0, 8.0, 10.0, 12.0]);
        assert_eq!(s[1].parallel_efficiency, Some(0.95));
        assert_eq!(s[0].parallel_efficiency, Some(1.0));
        // Without a 1-thread run there is no efficiency.
        assert_eq!(summarise(&runs[1..2])[0].parallel_efficiency, None);
    }
}
