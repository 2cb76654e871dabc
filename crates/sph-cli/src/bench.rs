//! `sph-cli bench [CASE]`: a fixed, reproducible throughput measurement.
//!
//! The case is built as for a run, stepped a few times untimed (the first
//! neighbour build, the first touch of memory), then stepped `steps` times
//! on the clock with no output or probes. One particle-evaluation is the
//! full rate computation of one fluid particle at one RK4 stage (continuity,
//! momentum with artificial pressure, viscosity, the solid–fluid forces and
//! the neighbour search amortised over the steps), as in `summary.json`.

use crate::case::{self, Case};
use anyhow::{Context, Result};
use serde::Serialize;
use sph_waves::bodies::fluid::Solver;
use sph_waves::flume::Flume;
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
    /// Timed steps.
    pub steps: u64,
    /// Timed rate evaluations (4 per RK4 step).
    pub evaluations: u64,
    /// Wall time of the timed steps, s.
    pub wall_seconds: f64,
    /// Fluid particles × evaluations / wall seconds.
    pub particle_evaluations_per_second: f64,
    /// Worker threads.
    pub threads: usize,
}

/// Steps `solver` `warm_up` times untimed, then `steps` times on the clock.
/// Returns the timed evaluations and wall seconds.
pub fn time_steps(
    solver: &mut Solver,
    coupling: &mut Flume,
    warm_up: u64,
    steps: u64,
) -> Result<(u64, f64)> {
    for _ in 0..warm_up {
        solver.step(coupling).context("warm-up step")?;
    }
    let before = solver.clock().evaluations;
    let start = Instant::now();
    for _ in 0..steps {
        solver.step(coupling).context("timed step")?;
    }
    Ok((
        solver.clock().evaluations - before,
        start.elapsed().as_secs_f64(),
    ))
}

/// Builds `case` and times `steps` steps of it.
pub fn bench(case: &Case, steps: u64) -> Result<BenchResult> {
    anyhow::ensure!(steps > 0, "--steps must be at least 1");
    let built = case::build(case)?;
    let (mut solver, mut flume) = (built.solver, built.flume);
    let (evaluations, wall_seconds) = time_steps(&mut solver, &mut flume, WARM_UP, steps)?;
    let fluid_particles = solver.particles().len();
    Ok(BenchResult {
        case: case.name.clone(),
        fluid_particles,
        boundary_particles: flume.bodies.particles().len(),
        steps,
        evaluations,
        wall_seconds,
        particle_evaluations_per_second: fluid_particles as f64 * evaluations as f64 / wall_seconds,
        threads: rayon::current_num_threads(),
    })
}

/// The result as the lines `sph-cli bench` prints.
pub fn format_bench(r: &BenchResult) -> String {
    format!(
        "case        {}\nparticles   {} fluid, {} boundary\nsteps       {} ({} evaluations, after {WARM_UP} untimed)\n\
         wall        {:.3} s\nthroughput  {:.3e} particle-evaluations/s\nthreads     {}\n",
        r.case,
        r.fluid_particles,
        r.boundary_particles,
        r.steps,
        r.evaluations,
        r.wall_seconds,
        r.particle_evaluations_per_second,
        r.threads
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bench_counts_its_own_steps_and_particles() {
        let path = case::find_case("dambreak", &crate::cases_dir()).unwrap();
        let (mut c, _) = case::load_case_file(&path).unwrap();
        c.fluid.dx = 0.05;
        let r = bench(&c, 3).unwrap();
        // 0.5 m × 1 m of water at dx = 0.05: 10 × 20 particles.
        assert_eq!(r.fluid_particles, 200);
        assert_eq!((r.steps, r.evaluations), (3, 12));
        assert!(r.wall_seconds > 0.0 && r.particle_evaluations_per_second.is_finite());
        assert!(bench(&c, 0).is_err());
    }
}
