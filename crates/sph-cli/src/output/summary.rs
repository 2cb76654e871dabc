//! `summary.json`: what the run did and how fast.

use crate::core_probe::CoreProbes;
use serde::{Deserialize, Serialize};
use sph_waves::bodies::fluid::PhaseTimes;
use std::path::Path;

fn one() -> u32 {
    1
}

/// The run's totals.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Summary {
    /// Case name.
    pub case: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Rate evaluations (four per RK4 step, two per symplectic one).
    pub evaluations: u64,
    /// Simulated time reached, s.
    pub simulated_time: f64,
    /// Wall-clock seconds of the time loop, summed over the invocations of a
    /// resumed run (those whose `summary.json` was there to resume from).
    pub wall_seconds: f64,
    /// Fluid particle-evaluations per wall second: fluid particles × the
    /// integrator's evaluations a step (four with RK4, two symplectic) ×
    /// [`Summary::timed_steps`] / [`Summary::wall_seconds`].
    pub particle_evaluations_per_second: f64,
    /// Neighbour-list builds, summed like [`Summary::wall_seconds`] (a list
    /// with a skin serves the steps until some particle has moved half the
    /// skin; moving water rebuilds more often than water at rest).
    #[serde(default)]
    pub neighbour_builds: u64,
    /// Particles found at the density floor at the end of a step, summed
    /// over the steps and like [`Summary::wall_seconds`]: 0 where the floor
    /// never acted, and always without one (`fluid.density_floor`).
    #[serde(default)]
    pub density_floor_hits: u64,
    /// Steps taken within [`Summary::wall_seconds`]: [`Summary::steps`] for
    /// a run in one go; steps redone after a resume count again. Absent
    /// from older files, where it was `steps`.
    #[serde(default)]
    pub timed_steps: Option<u64>,
    /// How many invocations of `sph-cli` ran it: 1, plus one a resume.
    #[serde(default = "one")]
    pub invocations: u32,
    /// The solver's wall seconds by phase (neighbour search, fluid rates,
    /// coupling, stage update, filters), summed like
    /// [`Summary::wall_seconds`]; the rest of the wall time is output,
    /// probes and checks. Absent from older files, and from a run resumed
    /// from one.
    #[serde(default)]
    pub phase_seconds: Option<PhaseTimes>,
    /// Snapshots written.
    pub snapshots: usize,
    /// Threads used.
    pub threads: usize,
    /// How much of its core each thread of the pool got at the start and
    /// the end of this invocation's time loop (`core_probe.rs`): a slow
    /// machine, not slow code, when these are high. Absent from older files.
    #[serde(default)]
    pub core_probes: Option<CoreProbes>,
    /// The share of the time the machine's processors had work during this
    /// invocation's time loop that the host gave to other virtual machines
    /// (Linux's steal, `stolen_time.rs`): above a few percent the wall time
    /// and the throughput are the host's, not the code's. Absent from older
    /// files and where `/proc/stat` cannot be read.
    #[serde(default)]
    pub stolen_share: Option<f64>,
    /// The processor (`cpu.rs`): its name, family, model and stepping.
    /// Absent from older files.
    #[serde(default)]
    pub cpu: Option<String>,
    /// The fluid pair loop the last evaluation ran, for example "each pair
    /// once, f64, AVX2" (docs/performance.md, "Which pair loop runs").
    /// Absent from older files and from a run that took no step.
    #[serde(default)]
    pub pair_loop: Option<String>,
    /// `completed`, `interrupted` or `failed`.
    pub exit_state: String,
    /// The error, when failed.
    pub error: Option<String>,
}

impl Summary {
    /// The `summary.json` in the run folder `dir`; none when it is missing
    /// or unreadable (a killed run writes none).
    pub fn read(dir: &Path) -> Option<Self> {
        let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// The wall time for a report: "644 s wall", or "7237 s wall over 2
    /// invocations" for a resumed run.
    pub fn wall_text(&self) -> String {
        match self.invocations {
            0 | 1 => format!("{:.0} s wall", self.wall_seconds),
            n => format!("{:.0} s wall over {n} invocations", self.wall_seconds),
        }
    }

    /// What an earlier invocation of a resumed run adds to this one's
    /// totals: its wall seconds, timed steps, neighbour builds, density
    /// floor hits and invocations.
    pub fn earlier_totals(&self) -> EarlierTotals {
        EarlierTotals {
            wall_seconds: self.wall_seconds,
            timed_steps: self.timed_steps.unwrap_or(self.steps),
            neighbour_builds: self.neighbour_builds,
            density_floor_hits: self.density_floor_hits,
            invocations: self.invocations,
            phase_seconds: self.phase_seconds,
        }
    }
}

/// The timing totals a resumed run carries over from its earlier
/// invocations ([`Summary::earlier_totals`]); zero for a fresh run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EarlierTotals {
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// Steps taken in them.
    pub timed_steps: u64,
    /// Neighbour-list builds.
    pub neighbour_builds: u64,
    /// Particles at the density floor at the end of a step.
    pub density_floor_hits: u64,
    /// Invocations.
    pub invocations: u32,
    /// Wall seconds by phase, when the earlier summary had them.
    pub phase_seconds: Option<PhaseTimes>,
}

impl EarlierTotals {
    /// The run's phase totals with this invocation's `phases`: unknown when
    /// an earlier invocation's are.
    pub fn phases_with(&self, phases: PhaseTimes) -> Option<PhaseTimes> {
        match (self.invocations, self.phase_seconds) {
            (0, _) => Some(phases),
            (_, earlier) => earlier.map(|e| e.plus(&phases)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_older_summary_reads_as_one_invocation_with_every_step_timed() {
        let text = r#"{"case": "demo", "fluid_particles": 10, "boundary_particles": 2,
            "steps": 7, "evaluations": 28, "simulated_time": 0.1, "wall_seconds": 2.4,
            "particle_evaluations_per_second": 116.7, "snapshots": 2, "threads": 2,
            "exit_state": "interrupted", "error": null}"#;
        let old: Summary = serde_json::from_str(text).unwrap();
        let totals = old.earlier_totals();
        assert_eq!((totals.timed_steps, totals.invocations), (7, 1));
        assert_eq!(totals.wall_seconds, 2.4);
        assert_eq!(old.wall_text(), "2 s wall");
        let resumed = Summary {
            invocations: 2,
            ..old
        };
        assert_eq!(resumed.wall_text(), "2 s wall over 2 invocations");
        // Its phases are unknown, so a run resumed from it has none.
        assert_eq!(totals.phase_seconds, None);
        assert_eq!(totals.phases_with(PhaseTimes::default()), None);
        let phases = PhaseTimes {
            fluid_rates: 1.5,
            ..PhaseTimes::default()
        };
        let fresh = EarlierTotals::default();
        assert_eq!(fresh.phases_with(phases), Some(phases));
        let known = EarlierTotals {
            invocations: 1,
            phase_seconds: Some(phases),
            ..fresh
        };
        assert_eq!(known.phases_with(phases).unwrap().fluid_rates, 3.0);
    }
}
