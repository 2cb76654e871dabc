//! Classical fourth-order Runge–Kutta for the fluid and the coupling together.

use crate::FluidError;
use crate::PairPrecision;
use crate::hooks::Coupling;
use crate::pair_data::{FluidRates, PairInput, PairInput32, pack_particle};
use crate::phase_times::seconds_since;
use crate::solver::Solver;
use crate::stage_update::{self, Advance, CHUNK, EachNewState, StartArrays, StateArrays, Sums};
use crate::timestep::{TimeStep, stable_time_step};
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::GridBox;
use std::time::Instant;

/// The RK4 stage weights of `k1..k4` in the final combination.
const WEIGHTS: [f64; 4] = [1.0, 2.0, 2.0, 1.0];
/// Where each stage sits in the step, as a fraction of `dt`.
const NODES: [f64; 4] = [0.0, 0.5, 0.5, 1.0];

/// The state at the start of the step and the running weighted sum of the
/// stage derivatives (RK4's; the symplectic step uses the start and the
/// coupling's ODE buffers only).
#[derive(Debug, Clone, Default)]
pub struct StepBuffers {
    pos0: Vec<DVec2>,
    vel0: Vec<DVec2>,
    rho0: Vec<f64>,
    sum_pos: Vec<DVec2>,
    sum_vel: Vec<DVec2>,
    sum_rho: Vec<f64>,
    ode0: Vec<f64>,
    pub(crate) ode: Vec<f64>,
    pub(crate) ode_rates: Vec<f64>,
    sum_ode: Vec<f64>,
}

impl Solver {
    /// One classical RK4 step: four evaluations at `t`, `t + dt/2` (twice) and
    /// `t + dt`, with `y ← y0 + dt/6 (k1 + 2k2 + 2k3 + k4)` for fluid positions,
    /// velocities, densities and the coupling's ODE state alike.
    ///
    /// The step size comes from the limits evaluated on `k1`.
    pub(crate) fn rk4_step(&mut self, coupling: &mut dyn Coupling) -> Result<TimeStep, FluidError> {
        let t = self.clock.time;
        let mut b = self.start_step(coupling);

        let mut ts = None;
        for stage in 0..4 {
            let dt_guess = ts.map_or(0.0, |s: TimeStep| s.dt);
            let t_stage = t + NODES[stage] * dt_guess;
            let result = self.evaluate(t_stage, stage, coupling, &mut b.ode_rates);
            if let Err(e) = result {
                self.buffers = b;
                return Err(e);
            }
            if stage == 0 {
                ts = Some(self.choose_time_step(coupling));
            }
            let dt = ts.map_or(0.0, |s| s.dt);
            let w = WEIGHTS[stage];
            let start = Instant::now();
            if stage < 3 {
                // Advance to the next stage's state, y0 + a dt k.
                let a = NODES[stage + 1] * dt;
                let sums = if stage == 0 { Sums::Set } else { Sums::Add };
                self.accumulate_and_advance(&mut b, w, a, sums);
                b.advance_ode(a);
                coupling.write_ode(t + NODES[stage + 1] * dt, &b.ode);
            } else {
                self.accumulate_and_finish(&mut b, w, dt / 6.0);
            }
            self.phases.stage_update += seconds_since(start);
        }
        let dt = ts.map_or(0.0, |s| s.dt);
        for k in 0..b.ode.len() {
            b.ode[k] = b.ode0[k] + dt / 6.0 * b.sum_ode[k];
        }
        coupling.write_ode(t + dt, &b.ode);
        self.buffers = b;
        Ok(ts.expect("stage 0 chooses the step"))
    }

    /// Takes the step's buffers with the start-of-step state saved in them
    /// (timed as a stage update); the step puts them back.
    pub(crate) fn start_step(&mut self, coupling: &dyn Coupling) -> StepBuffers {
        let mut b = std::mem::take(&mut self.buffers);
        let start = Instant::now();
        b.save(
            &self.particles.pos,
            &self.particles.vel,
            &self.particles.rho,
            coupling,
        );
        self.phases.stage_update += seconds_since(start);
        b
    }

    pub(crate) fn choose_time_step(&self, coupling: &dyn Coupling) -> TimeStep {
        // One pass for both maxima, in whole chunks per task.
        const CHUNK: usize = 4096;
        let (max_speed2, max_accel2) = self
            .particles
            .vel
            .par_chunks(CHUNK)
            .zip(self.rates.dvel.par_chunks(CHUNK))
            .map(|(v, a)| {
                v.iter().zip(a).fold((0.0f64, 0.0f64), |(sv, sa), (v, a)| {
                    (sv.max(v.length_squared()), sa.max(a.length_squared()))
                })
            })
            .reduce(|| (0.0, 0.0), |x, y| (x.0.max(y.0), x.1.max(y.1)));
        let s = &self.settings;
        stable_time_step(
            &s.time_step,
            s.h(),
            s.c0,
            max_speed2.sqrt(),
            max_accel2.sqrt(),
            s.nu,
            coupling.max_time_step(),
        )
    }

    /// Stages 1–3: adds `w k` to the running sums and sets the state to
    /// `y0 + a k`, where `k` is the current stage's (velocity, acceleration,
    /// density rate).
    ///
    /// The same pass also evaluates the equation of state and packs the pair
    /// loop's inputs for the new state, and measures the largest displacement
    /// since the neighbour build (when there has been one), so the next
    /// evaluation reads the particles once instead of three times.
    ///
    /// The stage's total accelerations become `previous_accel` (the next
    /// evaluation's `Stage::previous_accel`) by a swap of the two buffers:
    /// the next evaluation writes every `rates.dvel` anew.
    pub(crate) fn accumulate_and_advance(
        &mut self,
        b: &mut StepBuffers,
        w: f64,
        a: f64,
        sums: Sums,
    ) {
        let bbox = *self.neighbours.bbox();
        let step = Advance {
            w,
            a,
            sums,
            rho_min: self.settings.min_density(),
        };
        let p = &mut self.particles;
        let (state, start) = stage_arrays(&mut p.pos, &mut p.vel, &mut p.rho, b, &self.rates);
        let reference = self.neighbours.reference();
        self.prepared = None;
        if reference.len() != p.mass.len() {
            stage_update::chunks(state, start)
                .for_each(|(s, k)| stage_update::advance(&bbox, step, s, k));
        } else {
            let (eos, settings) = (&self.eos, &self.settings);
            let (ap, p_b) = (&settings.artificial_pressure, settings.background_pressure);
            let n = p.mass.len();
            let pf = &mut self.pressure;
            pf.p.resize(n, 0.0);
            let pack = |x, v, rho, mass| pack_particle(x, v, rho, mass, eos, ap, p_b);
            let stage = StagePass {
                state,
                start,
                mass: &p.mass,
                reference,
            };
            let max2 = match settings.pair_precision {
                PairPrecision::F64 => {
                    pf.packed32.clear();
                    pf.packed.resize(n, PairInput::default());
                    stage.run(&bbox, step, &mut pf.p, &mut pf.packed, pack)
                }
                PairPrecision::F32 => {
                    pf.packed.clear();
                    pf.packed32.resize(n, PairInput32::default());
                    let origin = bbox.min;
                    stage.run(
                        &bbox,
                        step,
                        &mut pf.p,
                        &mut pf.packed32,
                        |x, v, rho, mass| {
                            let (p, input) = pack(x, v, rho, mass);
                            (p, PairInput32::new(&input, origin))
                        },
                    )
                }
            };
            self.prepared = Some(max2.sqrt());
        }
        std::mem::swap(&mut self.previous_accel, &mut self.rates.dvel);
        b.accumulate_ode(w, sums);
    }

    /// The last stage: adds `w k` to the running sums and finishes the
    /// step, `y ← y0 + c · Σ w k`, in one pass over the particles (the
    /// same operations, in the same order, as a stage update followed by a
    /// separate final pass). The accelerations become `previous_accel` as
    /// in [`Solver::accumulate_and_advance`].
    fn accumulate_and_finish(&mut self, b: &mut StepBuffers, w: f64, c: f64) {
        let bbox = *self.neighbours.bbox();
        let rho_min = self.settings.min_density();
        let p = &mut self.particles;
        let (state, start) = stage_arrays(&mut p.pos, &mut p.vel, &mut p.rho, b, &self.rates);
        stage_update::chunks(state, start)
            .for_each(|(s, k)| stage_update::finish(&bbox, w, c, rho_min, s, k));
        std::mem::swap(&mut self.previous_accel, &mut self.rates.dvel);
        self.prepared = None;
        b.accumulate_ode(w, Sums::Add);
    }
}

/// What a stage update walks: the state and running sums it writes, and the
/// start-of-step state and stage rates it reads.
pub(crate) fn stage_arrays<'a>(
    pos: &'a mut [DVec2],
    vel: &'a mut [DVec2],
    rho: &'a mut [f64],
    b: &'a mut StepBuffers,
    r: &'a FluidRates,
) -> (StateArrays<'a>, StartArrays<'a>) {
    (
        StateArrays {
            pos,
            vel,
            rho,
            sum_pos: &mut b.sum_pos,
            sum_vel: &mut b.sum_vel,
            sum_rho: &mut b.sum_rho,
        },
        StartArrays {
            pos0: &b.pos0,
            vel0: &b.vel0,
            rho0: &b.rho0,
            dvel: &r.dvel,
            drho: &r.drho,
        },
    )
}

/// A stage update that also packs the pair loop's inputs for the new state
/// (into `f64` or `f32` inputs, `T`) and measures the largest squared
/// displacement since the neighbour build (infinite when one is NaN).
struct StagePass<'a> {
    state: StateArrays<'a>,
    start: StartArrays<'a>,
    mass: &'a [f64],
    reference: &'a [DVec2],
}

impl StagePass<'_> {
    fn run<T: Send, P: Fn(DVec2, DVec2, f64, f64) -> (f64, T) + Sync>(
        self,
        bbox: &GridBox,
        step: Advance,
        pressure: &mut [f64],
        packed: &mut [T],
        pack: P,
    ) -> f64 {
        let extra = (
            pressure.par_chunks_mut(CHUNK),
            packed.par_chunks_mut(CHUNK),
            self.mass.par_chunks(CHUNK),
            self.reference.par_chunks(CHUNK),
        );
        let (max2, nan) = stage_update::chunks(self.state, self.start)
            .zip(extra.into_par_iter())
            .map(|((s, k), (pressure, packed, mass, reference))| {
                let mut prepare = Prepare {
                    bbox,
                    pack: &pack,
                    pressure,
                    packed,
                    mass,
                    reference,
                    max2: 0.0,
                    nan: false,
                };
                stage_update::advance_then(bbox, step, s, k, &mut prepare);
                (prepare.max2, prepare.nan)
            })
            .reduce(|| (0.0, false), |x, y| (x.0.max(y.0), x.1 | y.1));
        if nan { f64::INFINITY } else { max2 }
    }
}

/// One chunk's next evaluation prepared in the stage update's loop: the
/// pressure and packed pair inputs of each new state, and the largest
/// squared displacement since the neighbour build.
struct Prepare<'a, T, P> {
    bbox: &'a GridBox,
    pack: &'a P,
    pressure: &'a mut [f64],
    packed: &'a mut [T],
    mass: &'a [f64],
    reference: &'a [DVec2],
    max2: f64,
    nan: bool,
}

impl<T, P: Fn(DVec2, DVec2, f64, f64) -> (f64, T)> EachNewState for Prepare<'_, T, P> {
    #[inline(always)]
    fn visit(&mut self, i: usize, x: DVec2, v: DVec2, rho: f64) {
        (self.pressure[i], self.packed[i]) = (self.pack)(x, v, rho, self.mass[i]);
        let d2 = self.bbox.min_image(x - self.reference[i]).length_squared();
        self.max2 = if d2 > self.max2 { d2 } else { self.max2 };
        self.nan |= d2.is_nan();
    }
}

impl StepBuffers {
    /// Adds `w` times the coupling's ODE rates to their running sum.
    fn accumulate_ode(&mut self, w: f64, sums: Sums) {
        for k in 0..self.ode_rates.len() {
            let term = w * self.ode_rates[k];
            match sums {
                Sums::Set => self.sum_ode[k] = term,
                Sums::Add => self.sum_ode[k] += term,
                Sums::Skip => {}
            }
        }
    }

    /// The coupling's ODE state at the next stage, `y ← y0 + a f`, with `f`
    /// its rates at the last evaluation.
    pub(crate) fn advance_ode(&mut self, a: f64) {
        for k in 0..self.ode.len() {
            self.ode[k] = self.ode0[k] + a * self.ode_rates[k];
        }
    }

    pub(crate) fn save(
        &mut self,
        pos: &[DVec2],
        vel: &[DVec2],
        rho: &[f64],
        coupling: &dyn Coupling,
    ) {
        let n = pos.len();
        self.pos0.resize(n, DVec2::ZERO);
        self.vel0.resize(n, DVec2::ZERO);
        self.rho0.resize(n, 0.0);
        // One parallel pass (a serial copy of the state is a few per cent of
        // a step on two threads).
        (&mut self.pos0, &mut self.vel0, &mut self.rho0)
            .into_par_iter()
            .zip((pos, vel, rho).into_par_iter())
            .with_min_len(1024)
            .for_each(|((p0, v0, r0), (p, v, r))| {
                *p0 = *p;
                *v0 = *v;
                *r0 = *r;
            });
        self.sum_pos.resize(n, DVec2::ZERO);
        self.sum_vel.resize(n, DVec2::ZERO);
        self.sum_rho.resize(n, 0.0);
        let m = coupling.ode_len();
        self.ode0.resize(m, 0.0);
        coupling.read_ode(&mut self.ode0);
        self.ode.clone_from(&self.ode0);
        self.ode_rates.clear();
        self.ode_rates.resize(m, 0.0);
        self.sum_ode.resize(m, 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pair_data::PressureFields;
    use crate::{FluidSettings, Particles};
    use sph_kernels::GridBox;

    /// The fused stage update leaves exactly what the separate passes give:
    /// the new state's pressure fields (Eq. 9 and the packed pair inputs)
    /// and the largest displacement since the neighbour build.
    #[test]
    fn the_fused_stage_update_matches_the_separate_passes() {
        for pair_precision in [PairPrecision::F64, PairPrecision::F32] {
            fused_stage_update_matches_the_separate_passes(FluidSettings {
                dx: 0.01,
                c0: 20.0,
                pair_precision,
                ..FluidSettings::default()
            });
        }
    }

    fn fused_stage_update_matches_the_separate_passes(settings: FluidSettings) {
        let pos = crate::analytic::square_lattice(12, settings.dx);
        let vel = (0..pos.len())
            .map(|k| DVec2::new((0.37 * k as f64).sin(), (0.91 * k as f64).cos()))
            .collect();
        let particles = Particles::uniform(pos, vel, settings.rho0, settings.particle_mass());
        let bbox = GridBox::new(DVec2::splat(-0.5), DVec2::splat(0.7));
        let mut solver = Solver::new(settings, bbox, particles).unwrap();
        // One whole step builds the neighbours and moves the particles.
        solver.step(&mut ()).unwrap();

        let mut b = std::mem::take(&mut solver.buffers);
        b.save(
            &solver.particles.pos,
            &solver.particles.vel,
            &solver.particles.rho,
            &(),
        );
        let mut ode_rates = Vec::new();
        solver.evaluate(0.0, 0, &mut (), &mut ode_rates).unwrap();
        let totals = solver.rates.dvel.clone();
        solver.accumulate_and_advance(&mut b, 1.0, 1e-3, Sums::Set);
        // The stage's accelerations are the next evaluation's previous ones.
        assert_eq!(solver.previous_accel, totals);
        let prepared = solver
            .prepared
            .expect("the update prepares the next evaluation");

        let mut separate = PressureFields::default();
        separate.update(&solver.particles, &solver.eos, &solver.settings, bbox.min);
        assert_eq!(separate.p, solver.pressure.p);
        assert_eq!(separate.packed, solver.pressure.packed);
        assert_eq!(separate.packed32, solver.pressure.packed32);
        let filled = match solver.settings.pair_precision {
            PairPrecision::F64 => separate.packed.len(),
            PairPrecision::F32 => separate.packed32.len(),
        };
        assert_eq!(filled, solver.particles.len());
        let moved = solver.neighbours.max_displacement(&solver.particles.pos);
        assert!(moved > 0.0, "the particles must have moved");
        assert_eq!(prepared, moved);

        // The next evaluation, as in a step, then the last stage's update:
        // it prepares nothing and finishes the step, y0 + c (Σ + w k),
        // exactly.
        solver.evaluate(0.0, 1, &mut (), &mut ode_rates).unwrap();
        let totals = solver.rates.dvel.clone();
        let (w, c) = (1.0, 2e-3);
        let expected: Vec<(DVec2, DVec2, f64)> = (0..solver.particles.len())
            .map(|i| {
                let s_pos = b.sum_pos[i] + w * solver.particles.vel[i];
                let s_vel = b.sum_vel[i] + w * solver.rates.dvel[i];
                let s_rho = b.sum_rho[i] + w * solver.rates.drho[i];
                (
                    bbox.wrap(b.pos0[i] + c * s_pos),
                    b.vel0[i] + c * s_vel,
                    b.rho0[i] + c * s_rho,
                )
            })
            .collect();
        solver.accumulate_and_finish(&mut b, w, c);
        assert_eq!(solver.prepared, None);
        assert_eq!(solver.previous_accel, totals);
        for (i, &(pos, vel, rho)) in expected.iter().enumerate() {
            let p = &solver.particles;
            assert_eq!(
                (p.pos[i], p.vel[i], p.rho[i]),
                (pos, vel, rho),
                "particle {i}"
            );
        }
    }
}
