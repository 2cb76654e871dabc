//! The integrators' passes over the whole fluid between evaluations: saving
//! the start of the step, advancing to a stage's state, and finishing the
//! step, with the buffers they keep (the per-chunk arithmetic is in
//! `stage_update.rs`).

use crate::fluid_state::FluidState;
use crate::hooks::Coupling;
use crate::pair_data::FluidRates;
use crate::phase_times::seconds_since;
use crate::prepare::PrepareFrom;
use crate::stage_update::{self, Advance, StartArrays, StateArrays, Sums};
use glam::DVec2;
use rayon::prelude::*;
use std::time::Instant;

/// The state at the start of the step and the running weighted sum of the
/// stage derivatives (RK4's; the symplectic step uses the start and the
/// coupling's ODE buffers only). An integrator owns one.
#[derive(Debug, Clone, Default)]
pub(crate) struct StepBuffers {
    pos0: Vec<DVec2>,
    vel0: Vec<DVec2>,
    rho0: Vec<f64>,
    sum_pos: Vec<DVec2>,
    sum_vel: Vec<DVec2>,
    sum_rho: Vec<f64>,
    pub(crate) ode0: Vec<f64>,
    pub(crate) ode: Vec<f64>,
    pub(crate) ode_rates: Vec<f64>,
    pub(crate) sum_ode: Vec<f64>,
}

impl FluidState {
    /// Saves the start-of-step state, the coupling's ODE state included, in
    /// `b` (timed as a stage update).
    pub(crate) fn start_step(&mut self, b: &mut StepBuffers, coupling: &dyn Coupling) {
        let start = Instant::now();
        b.save(
            &self.particles.pos,
            &self.particles.vel,
            &self.particles.rho,
            coupling,
        );
        self.phases.stage_update += seconds_since(start);
    }

    /// A stage other than the last: adds `w k` to the running sums and sets
    /// the state to `y0 + a k`, where `k` is the current stage's (velocity,
    /// acceleration, density rate).
    ///
    /// The same pass also prepares the next evaluation when there is a
    /// neighbour build to measure against
    /// ([`PressureFields::advance_and_pack`](crate::pair_data::PressureFields)):
    /// the equation of state, the packed pair inputs and the largest
    /// displacement since the build, so the next evaluation reads the
    /// particles once instead of three times.
    ///
    /// The stage's total accelerations become `previous_accel` (the next
    /// evaluation's `Stage::previous_accel`) by a swap of the two buffers:
    /// the next evaluation writes every `rates.dvel` anew.
    pub(crate) fn advance_stage(&mut self, b: &mut StepBuffers, w: f64, a: f64, sums: Sums) {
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
            let from = PrepareFrom {
                mass: &p.mass,
                reference,
                eos: &self.eos,
                settings: &self.settings,
                bbox: &bbox,
            };
            let max2 = self.pressure.advance_and_pack(state, start, step, from);
            self.prepared = Some(max2.sqrt());
        }
        std::mem::swap(&mut self.previous_accel, &mut self.rates.dvel);
        b.accumulate_ode(w, sums);
    }

    /// RK4's last stage: adds `w k` to the running sums and finishes the
    /// step, `y ← y0 + c · Σ w k`, in one pass over the particles (the
    /// same operations, in the same order, as a stage update followed by a
    /// separate final pass). The accelerations become `previous_accel` as
    /// in [`FluidState::advance_stage`].
    pub(crate) fn finish_stage(&mut self, b: &mut StepBuffers, w: f64, c: f64) {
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

    /// The symplectic corrector over every particle, from the midpoint
    /// rates; the accelerations become `previous_accel`, as after an RK4
    /// stage.
    pub(crate) fn finish_symplectic(&mut self, b: &mut StepBuffers, dt: f64) {
        let bbox = *self.neighbours.bbox();
        let rho_min = self.settings.min_density();
        let p = &mut self.particles;
        let (state, start) = stage_arrays(&mut p.pos, &mut p.vel, &mut p.rho, b, &self.rates);
        stage_update::chunks(state, start)
            .for_each(|(s, k)| stage_update::finish_symplectic(&bbox, dt, rho_min, s, k));
        std::mem::swap(&mut self.previous_accel, &mut self.rates.dvel);
        self.prepared = None;
    }
}

/// What a stage update walks: the state and running sums it writes, and the
/// start-of-step state and stage rates it reads.
fn stage_arrays<'a>(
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

    fn save(&mut self, pos: &[DVec2], vel: &[DVec2], rho: &[f64], coupling: &dyn Coupling) {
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
    use crate::neighbours::NeighbourCache;
    use crate::pair_data::PressureFields;
    use crate::{FluidSettings, PairPrecision, Particles};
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
        let h = settings.h();
        let neighbours =
            NeighbourCache::new(bbox, 2.0 * h, settings.neighbour_skin_over_h * h).unwrap();
        let mut fluid = FluidState::new(settings, particles, neighbours);
        fluid.rebuild_sorted(&mut ()).unwrap();
        // One whole stage moves the particles off the build's positions.
        let mut b = StepBuffers::default();
        let mut ode_rates = Vec::new();
        fluid.start_step(&mut b, &());
        fluid.evaluate(0.0, 0, &mut (), &mut ode_rates).unwrap();
        fluid.finish_stage(&mut b, 1.0, 1e-3);

        fluid.start_step(&mut b, &());
        fluid.evaluate(0.0, 0, &mut (), &mut ode_rates).unwrap();
        let totals = fluid.rates.dvel.clone();
        fluid.advance_stage(&mut b, 1.0, 1e-3, Sums::Set);
        // The stage's accelerations are the next evaluation's previous ones.
        assert_eq!(fluid.previous_accel, totals);
        let prepared = fluid
            .prepared
            .expect("the update prepares the next evaluation");

        let mut separate = PressureFields::default();
        separate.update(&fluid.particles, &fluid.eos, &fluid.settings, bbox.min);
        assert_eq!(separate.p, fluid.pressure.p);
        assert_eq!(separate.packed, fluid.pressure.packed);
        assert_eq!(separate.packed32, fluid.pressure.packed32);
        let filled = match fluid.settings.pair_precision {
            PairPrecision::F64 => separate.packed.len(),
            PairPrecision::F32 => separate.packed32.len(),
        };
        assert_eq!(filled, fluid.particles.len());
        let moved = fluid.neighbours.max_displacement(&fluid.particles.pos);
        assert!(moved > 0.0, "the particles must have moved");
        assert_eq!(prepared, moved);

        // The next evaluation, as in a step, then the last stage's update:
        // it prepares nothing and finishes the step, y0 + c (Σ + w k),
        // exactly.
        fluid.evaluate(0.0, 1, &mut (), &mut ode_rates).unwrap();
        let totals = fluid.rates.dvel.clone();
        let (w, c) = (1.0, 2e-3);
        let expected: Vec<(DVec2, DVec2, f64)> = (0..fluid.particles.len())
            .map(|i| {
                let s_pos = b.sum_pos[i] + w * fluid.particles.vel[i];
                let s_vel = b.sum_vel[i] + w * fluid.rates.dvel[i];
                let s_rho = b.sum_rho[i] + w * fluid.rates.drho[i];
                (
                    bbox.wrap(b.pos0[i] + c * s_pos),
                    b.vel0[i] + c * s_vel,
                    b.rho0[i] + c * s_rho,
                )
            })
            .collect();
        fluid.finish_stage(&mut b, w, c);
        assert_eq!(fluid.prepared, None);
        assert_eq!(fluid.previous_accel, totals);
        for (i, &(pos, vel, rho)) in expected.iter().enumerate() {
            let p = &fluid.particles;
            assert_eq!(
                (p.pos[i], p.vel[i], p.rho[i]),
                (pos, vel, rho),
                "particle {i}"
            );
        }
    }
}
