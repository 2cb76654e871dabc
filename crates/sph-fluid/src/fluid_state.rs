//! The fluid's state and one evaluation of its rates (Eq. 3–4 and the
//! coupling's share): what an integrator advances.

use crate::hooks::{Coupling, Stage};
use crate::neighbours::NeighbourCache;
use crate::pair_data::{FluidRates, PressureFields};
use crate::phase_times::{PhaseTimes, seconds_since};
use crate::rates::evaluate_fluid_rates;
use crate::timestep::{TimeStep, stable_time_step};
use crate::{FluidError, FluidSettings, HookError, Particles, Tait};
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::NeighbourError;
use std::time::Instant;

/// Where the run is in time.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Clock {
    /// Simulated time, s.
    pub time: f64,
    /// Completed steps.
    pub step: u64,
    /// Rate evaluations so far (four per RK4 step, two per symplectic one).
    pub evaluations: u64,
}

/// The fluid particles with their neighbours, pressures and rates, the clock
/// and the phase timers. The [`Solver`](crate::Solver) owns one; an
/// [`Integrator`](crate::integrator::Integrator) advances it through
/// [`FluidState::evaluate`], [`FluidState::choose_time_step`] and the stage
/// updates (`stage_pass.rs`).
#[derive(Debug)]
pub(crate) struct FluidState {
    pub(crate) settings: FluidSettings,
    pub(crate) eos: Tait,
    pub(crate) particles: Particles,
    pub(crate) neighbours: NeighbourCache,
    pub(crate) pressure: PressureFields,
    pub(crate) rates: FluidRates,
    /// The last evaluation's total accelerations, every coupling's share
    /// included (empty before the first): during an evaluation, the previous
    /// one's.
    pub(crate) previous_accel: Vec<DVec2>,
    /// The other buffer of `previous_accel`'s reordering.
    accel_scratch: Vec<DVec2>,
    pub(crate) clock: Clock,
    /// Set by a stage update when it has already packed the pressure fields
    /// of the new state, to the largest displacement since the neighbour
    /// build it measured; taken by the next evaluation.
    pub(crate) prepared: Option<f64>,
    /// Wall time by phase so far.
    pub(crate) phases: PhaseTimes,
}

impl FluidState {
    /// `particles` with `settings`' equation of state, searched in
    /// `neighbours`; nothing evaluated yet.
    pub(crate) fn new(
        settings: FluidSettings,
        particles: Particles,
        neighbours: NeighbourCache,
    ) -> Self {
        let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
        Self {
            settings,
            eos,
            particles,
            neighbours,
            pressure: PressureFields::default(),
            rates: FluidRates::default(),
            previous_accel: Vec::new(),
            accel_scratch: Vec::new(),
            clock: Clock::default(),
            prepared: None,
            phases: PhaseTimes::default(),
        }
    }

    /// Rebuilds the neighbours and reorders the particles by cell.
    pub(crate) fn rebuild_sorted(&mut self, coupling: &mut dyn Coupling) -> Result<(), FluidError> {
        let start = Instant::now();
        let sorted = self.bin_sort_and_build(coupling);
        self.phases.neighbour_search += seconds_since(start);
        sorted
    }

    fn bin_sort_and_build(&mut self, coupling: &mut dyn Coupling) -> Result<(), FluidError> {
        // Bin, sort, then build the list once, on the sorted particles.
        self.bin_neighbours()?;
        let perm = self.neighbours.grid().sorting_permutation();
        if !perm.is_identity() {
            self.particles.permute(&perm);
            if self.previous_accel.len() == perm.len() {
                perm.apply(&mut self.previous_accel, &mut self.accel_scratch);
            }
            coupling.fluid_reordered(&perm);
            self.bin_neighbours()?;
        }
        self.neighbours
            .build_list(&self.particles.pos)
            .map_err(|e| self.neighbour_error(e))
    }

    fn bin_neighbours(&mut self) -> Result<(), FluidError> {
        self.neighbours
            .bin(&self.particles.pos)
            .map_err(|e| self.neighbour_error(e))
    }

    /// Rebuilds the neighbour list without reordering (timed as the search).
    pub(crate) fn rebuild_neighbours(&mut self) -> Result<(), FluidError> {
        let start = Instant::now();
        let built = self.neighbours.rebuild(&self.particles.pos);
        self.phases.neighbour_search += seconds_since(start);
        built.map_err(|e| self.neighbour_error(e))
    }

    /// One evaluation of all rates at the current (stage) state and time `t`.
    pub(crate) fn evaluate(
        &mut self,
        t: f64,
        stage: usize,
        coupling: &mut dyn Coupling,
        ode_rates: &mut [f64],
    ) -> Result<(), FluidError> {
        // Stage 0 evaluates the positions `step` has just checked; before
        // the others the stage update may have done the skin check and the
        // equation of state already.
        let prepared = self.prepared.take().filter(|_| stage > 0);
        if stage > 0 {
            let valid = match prepared {
                Some(max_displacement) => self.neighbours.is_valid_after(max_displacement),
                None => self.neighbours.is_valid(&self.particles.pos),
            };
            if !valid {
                self.rebuild_neighbours()?;
            }
        }
        let start = Instant::now();
        if prepared.is_none() {
            let origin = self.neighbours.bbox().min;
            self.pressure
                .update(&self.particles, &self.eos, &self.settings, origin);
        }
        evaluate_fluid_rates(
            &self.settings,
            &self.particles,
            &self.pressure,
            self.neighbours.list(),
            self.neighbours.bbox(),
            &mut self.rates,
        );
        self.phases.fluid_rates += seconds_since(start);
        let start = Instant::now();
        let view = Stage {
            time: t,
            index: stage,
            particles: &self.particles,
            pressure: &self.pressure.p,
            grid: self.neighbours.grid(),
            reference: self.neighbours.reference(),
            bbox: self.neighbours.bbox(),
            settings: &self.settings,
            previous_accel: &self.previous_accel,
        };
        let result = coupling.stage_rates(&view, &mut self.rates, ode_rates);
        self.phases.coupling += seconds_since(start);
        // This evaluation's totals become the next one's `previous_accel` in
        // the stage update that follows (`stage_pass.rs`), which reads them
        // anyway: a separate copy was one more parallel region an evaluation
        // (docs/perf-log/2026-12.md, step 11).
        self.clock.evaluations += 1;
        result.map_err(|source| self.hook_error(source))
    }

    /// The step size from the limits (Section 2.4) on the last evaluation's
    /// velocities and accelerations and the coupling's own bound.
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

    /// A neighbour search's failure as the particle and step it names.
    pub(crate) fn neighbour_error(&self, e: NeighbourError) -> FluidError {
        let (step, time) = (self.clock.step, self.clock.time);
        match e {
            NeighbourError::OutsideBox {
                index, position, ..
            } => FluidError::LeftDomain {
                step,
                time,
                id: self.particles.id[index],
                position,
            },
            NeighbourError::NonFinite { index, position } => FluidError::NonFinite {
                step,
                time,
                id: self.particles.id[index],
                field: "non-finite position",
                position,
            },
            other => FluidError::Neighbour(other),
        }
    }

    /// A coupling's failure at the current step.
    pub(crate) fn hook_error(&self, source: HookError) -> FluidError {
        FluidError::Hook {
            step: self.clock.step,
            time: self.clock.time,
            source,
        }
    }
}
