//! The fluid solver: state, neighbours and the step, composed from the small pieces.

use crate::hooks::{Coupling, Stage};
use crate::loop_plan::LoopPlan;
use crate::neighbours::NeighbourCache;
use crate::pair_data::{FluidRates, PressureFields};
use crate::phase_times::{PhaseTimes, seconds_since};
use crate::rates::evaluate_fluid_rates;
use crate::rk4::StepBuffers;
use crate::shepard::{Hydrostatic, ShepardSum, shepard_sums};
use crate::shifting::{concentration_gradient, shifting_diffusivity};
use crate::timestep::TimeStep;
use crate::{
    DensityFilter, FluidError, FluidSettings, IntegratorKind, PairLoop, PairPrecision, Particles,
    Shifting, Tait,
};
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::{CellGrid, GridBox, NeighbourError};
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

/// The WCSPH fluid solver of the paper's Section 2.
///
/// It owns the fluid particles and advances them, together with whatever a
/// [`Coupling`] adds (boundaries, bodies), by one step at a time.
#[derive(Debug, Clone)]
pub struct Solver {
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
    pub(crate) buffers: StepBuffers,
    pub(crate) clock: Clock,
    pub(crate) last_step: Option<TimeStep>,
    shepard_scratch: Vec<ShepardSum>,
    shift_scratch: Vec<DVec2>,
    /// Set by the RK4 stage update when it has already packed the pressure
    /// fields of the new state, to the largest displacement since the
    /// neighbour build it measured; taken by the next evaluation.
    pub(crate) prepared: Option<f64>,
    /// Positions were handed out mutably and may lie outside a periodic box.
    unwrapped: bool,
    /// Wall time by phase so far.
    pub(crate) phases: PhaseTimes,
    /// Particles found at the density floor at the end of a step, summed
    /// over the steps ([`FluidSettings::density_floor`]).
    floor_hits: u64,
}

impl Solver {
    /// A solver for `particles` inside `bbox` (which also sets periodicity).
    pub fn new(
        settings: FluidSettings,
        bbox: GridBox,
        mut particles: Particles,
    ) -> Result<Self, FluidError> {
        wrap_positions(&bbox, &mut particles);
        settings
            .validate()
            .map_err(|(field, reason)| FluidError::InvalidSetting { field, reason })?;
        particles
            .check_lengths()
            .map_err(FluidError::Inconsistent)?;
        let h = settings.h();
        let mut neighbours =
            NeighbourCache::new(bbox, 2.0 * h, settings.neighbour_skin_over_h * h)?;
        // Each pair once reads each list's `j > i` (rates_pair_once.rs).
        neighbours.set_upper_first(
            settings.pair_loop == PairLoop::EachPairOnce
                && settings.pair_precision == PairPrecision::F64,
        );
        let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
        Ok(Self {
            settings,
            eos,
            particles,
            neighbours,
            pressure: PressureFields::default(),
            rates: FluidRates::default(),
            previous_accel: Vec::new(),
            accel_scratch: Vec::new(),
            buffers: StepBuffers::default(),
            clock: Clock::default(),
            last_step: None,
            shepard_scratch: Vec::new(),
            shift_scratch: Vec::new(),
            prepared: None,
            unwrapped: false,
            phases: PhaseTimes::default(),
            floor_hits: 0,
        })
    }

    /// Advances fluid and coupling by one step; returns the step taken.
    ///
    /// On error the solver's state is that of the failed step and should not
    /// be continued; the caller keeps its last good output.
    pub fn step(&mut self, coupling: &mut dyn Coupling) -> Result<TimeStep, FluidError> {
        if std::mem::take(&mut self.unwrapped) {
            wrap_positions(self.neighbours.bbox(), &mut self.particles);
        }
        if !self.neighbours.is_valid(&self.particles.pos) {
            self.rebuild_sorted(coupling)?;
        }
        let ts = match self.settings.integrator {
            IntegratorKind::Rk4 => self.rk4_step(coupling)?,
            IntegratorKind::Symplectic => self.symplectic_step(coupling)?,
        };
        self.clock.step += 1;
        self.clock.time += ts.dt;
        match self.settings.density_filter {
            DensityFilter::Shepard { every } | DensityFilter::HydrostaticShepard { every }
                if self.clock.step.is_multiple_of(u64::from(every)) =>
            {
                self.apply_shepard_filter(coupling)?;
            }
            _ => {}
        }
        if let Shifting::Lind {
            a,
            max_shift_over_dx,
        } = self.settings.shifting
        {
            let cap = max_shift_over_dx.map_or(f64::INFINITY, |m| m * self.settings.dx);
            self.apply_shifting(a, cap, ts.dt, coupling)?;
        }
        let (t, dt) = (self.clock.time, ts.dt);
        let start = Instant::now();
        let after = coupling.after_step(t, dt, &mut self.particles);
        self.phases.coupling += seconds_since(start);
        after.map_err(|source| self.hook_error(source))?;
        self.check_state()?;
        self.last_step = Some(ts);
        Ok(ts)
    }

    /// Rebuilds the neighbours and reorders the particles by cell.
    fn rebuild_sorted(&mut self, coupling: &mut dyn Coupling) -> Result<(), FluidError> {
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

    fn rebuild_neighbours(&mut self) -> Result<(), FluidError> {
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
        // the stage update that follows (`rk4.rs`), which reads them anyway:
        // a separate copy was one more parallel region an evaluation
        // (docs/perf-log/2026-12.md, step 11).
        self.clock.evaluations += 1;
        result.map_err(|source| self.hook_error(source))
    }

    /// The fluid after a complete step, as the post-step filters show it to
    /// a coupling: the pressures are the last stage's (what a wall
    /// extrapolates its own from), the grid the last rebuild's.
    fn settled_view(&self) -> Stage<'_> {
        Stage {
            time: self.clock.time,
            index: 0,
            particles: &self.particles,
            pressure: &self.pressure.p,
            grid: self.neighbours.grid(),
            reference: self.neighbours.reference(),
            bbox: self.neighbours.bbox(),
            settings: &self.settings,
            previous_accel: &[],
        }
    }

    fn apply_shepard_filter(&mut self, coupling: &mut dyn Coupling) -> Result<(), FluidError> {
        if !self.neighbours.is_valid(&self.particles.pos) {
            self.rebuild_neighbours()?;
        }
        let start = Instant::now();
        let hydrostatic = match self.settings.density_filter {
            DensityFilter::HydrostaticShepard { .. } => Some(Hydrostatic::of(&self.settings)),
            _ => None,
        };
        let mut sums = std::mem::take(&mut self.shepard_scratch);
        shepard_sums(
            self.settings.kernel,
            self.settings.h(),
            hydrostatic,
            &self.particles,
            self.neighbours.list(),
            self.neighbours.bbox(),
            &mut sums,
        );
        let view = self.settled_view();
        coupling.add_shepard_sums(&view, &mut sums);
        self.particles
            .rho
            .par_iter_mut()
            .zip(sums.par_iter())
            .for_each(|(rho, sum)| *rho = sum.density());
        self.shepard_scratch = sums;
        self.phases.filters += seconds_since(start);
        Ok(())
    }

    fn apply_shifting(
        &mut self,
        a: f64,
        cap: f64,
        dt: f64,
        coupling: &mut dyn Coupling,
    ) -> Result<(), FluidError> {
        if !self.neighbours.is_valid(&self.particles.pos) {
            self.rebuild_neighbours()?;
        }
        let start = Instant::now();
        let h = self.settings.h();
        let mut grad_c = std::mem::take(&mut self.shift_scratch);
        concentration_gradient(
            self.settings.kernel,
            h,
            &self.particles,
            self.neighbours.list(),
            self.neighbours.bbox(),
            &mut grad_c,
        );
        let view = self.settled_view();
        coupling.add_concentration_gradient(&view, &mut grad_c);
        let d = shifting_diffusivity(a, h, dt, &self.particles);
        let bbox = *self.neighbours.bbox();
        self.particles
            .pos
            .par_iter_mut()
            .zip(grad_c.par_iter())
            .for_each(|(p, g)| {
                let shift = -d * *g;
                let len = shift.length();
                let shift = if len > cap {
                    shift * (cap / len)
                } else {
                    shift
                };
                *p = bbox.wrap(*p + shift)
            });
        self.shift_scratch = grad_c;
        self.phases.filters += seconds_since(start);
        Ok(())
    }

    /// Fails on the lowest-indexed particle with a non-finite state or
    /// outside the box along a bounded axis.
    ///
    /// The same pass counts the particles at the density floor into
    /// [`Solver::density_floor_hits`].
    fn check_state(&mut self) -> Result<(), FluidError> {
        let p = &self.particles;
        let bbox = *self.neighbours.bbox();
        let inside = |x: DVec2| {
            (bbox.periodic_x || (bbox.min.x..=bbox.max.x).contains(&x.x))
                && (bbox.periodic_y || (bbox.min.y..=bbox.max.y).contains(&x.y))
        };
        let is_bad = |i: usize| {
            !(p.pos[i].is_finite()
                && p.vel[i].is_finite()
                && p.rho[i].is_finite()
                && p.rho[i] > 0.0
                && inside(p.pos[i]))
        };
        // Without a floor, `floor` is −∞, which no good density equals.
        let floor = self.settings.min_density();
        let (first_bad, hits) = (0..p.len())
            .into_par_iter()
            .map(|i| match is_bad(i) {
                true => (i, 0),
                false => (usize::MAX, u64::from(p.rho[i] == floor)),
            })
            .reduce(|| (usize::MAX, 0), |(a, m), (b, n)| (a.min(b), m + n));
        self.floor_hits += hits;
        let bad = (first_bad != usize::MAX).then_some(first_bad);
        let Some(i) = bad else { return Ok(()) };
        let (step, time, id, position) = (self.clock.step, self.clock.time, p.id[i], p.pos[i]);
        let field = if !position.is_finite() {
            "non-finite position"
        } else if !p.vel[i].is_finite() {
            "non-finite velocity"
        } else if !p.rho[i].is_finite() {
            "non-finite density"
        } else if p.rho[i] <= 0.0 {
            "non-positive density"
        } else {
            return Err(FluidError::LeftDomain {
                step,
                time,
                id,
                position,
            });
        };
        Err(FluidError::NonFinite {
            step,
            time,
            id,
            field,
            position,
        })
    }

    fn neighbour_error(&self, e: NeighbourError) -> FluidError {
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

    fn hook_error(&self, source: crate::HookError) -> FluidError {
        FluidError::Hook {
            step: self.clock.step,
            time: self.clock.time,
            source,
        }
    }

    /// The fluid particles.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// Mutable access to the particles (for example to set an initial
    /// field); the neighbour lists are rebuilt at the next step.
    pub fn particles_mut(&mut self) -> &mut Particles {
        self.neighbours.invalidate();
        self.unwrapped = true;
        &mut self.particles
    }

    /// The settings.
    pub fn settings(&self) -> &FluidSettings {
        &self.settings
    }

    /// The equation of state in use.
    pub fn eos(&self) -> &Tait {
        &self.eos
    }

    /// The pressure of every particle from its current density (Eq. 9).
    pub fn pressures(&self) -> Vec<f64> {
        self.particles
            .rho
            .par_iter()
            .map(|&rho| self.eos.pressure(rho))
            .collect()
    }

    /// Every fluid particle's total acceleration at the last evaluation,
    /// with every coupling's share (empty before the first). The modified
    /// force law (Eq. 17) reads it at the next one, so a restart needs it.
    pub fn accelerations(&self) -> &[DVec2] {
        &self.previous_accel
    }

    /// Sets the last evaluation's accelerations, for a resumed run (one per
    /// fluid particle, or empty).
    pub fn set_accelerations(&mut self, accel: Vec<DVec2>) {
        self.previous_accel = accel;
    }

    /// Time, steps and evaluations.
    pub fn clock(&self) -> Clock {
        self.clock
    }

    /// Forces a neighbour rebuild (and re-sort) at the next step. A run does
    /// this at every snapshot, so that a run resumed from that snapshot, which
    /// must rebuild, repeats the uninterrupted run bit for bit.
    pub fn invalidate_neighbours(&mut self) {
        self.neighbours.invalidate();
    }

    /// Whether the next step starts with a neighbour rebuild (and re-sort),
    /// as a run resumed from the present state must: the state a stopped
    /// run saves so that its resumption repeats the uninterrupted run bit
    /// for bit. `false` when the positions are to be wrapped first.
    pub fn next_step_rebuilds_neighbours(&self) -> bool {
        !self.unwrapped && !self.neighbours.is_valid(&self.particles.pos)
    }

    /// The positions the neighbour list was built at, when the next step
    /// keeps that list (`None` when it rebuilds it anyway). A run stopped
    /// between rebuilds saves them, and [`Solver::restore_neighbours`] builds
    /// the same list from them, so that the resumed run repeats the
    /// uninterrupted one bit for bit.
    pub fn kept_neighbour_reference(&self) -> Option<&[DVec2]> {
        (!self.next_step_rebuilds_neighbours() && !self.unwrapped)
            .then(|| self.neighbours.reference())
    }

    /// Builds the neighbour list at `reference`, the positions
    /// [`Solver::kept_neighbour_reference`] returned when the state was
    /// saved, after the particles were restored in their saved order: the
    /// same grid and list as when they were built (a build depends only on
    /// the positions and their order). Returns `false`, leaving the list to
    /// be rebuilt at the next step, when `reference` does not fit: a
    /// different count, or positions the skin no longer covers.
    pub fn restore_neighbours(&mut self, reference: &[DVec2]) -> Result<bool, FluidError> {
        if reference.len() != self.particles.len() {
            return Ok(false);
        }
        self.neighbours
            .rebuild(reference)
            .map_err(|e| self.neighbour_error(e))?;
        // The particles were saved inside the box: nothing to wrap.
        self.unwrapped = false;
        Ok(self.neighbours.is_valid(&self.particles.pos))
    }

    /// Sets the clock, for a resumed run.
    pub fn set_clock(&mut self, clock: Clock) {
        self.clock = clock;
    }

    /// The last step's time-step limits.
    pub fn last_time_step(&self) -> Option<TimeStep> {
        self.last_step
    }

    /// How many times the neighbour list was built.
    pub fn neighbour_builds(&self) -> u64 {
        self.neighbours.builds()
    }

    /// Particles at the density floor at the end of a step, summed over the
    /// steps since the solver was made: zero where the floor never acted
    /// (and always without one, [`FluidSettings::density_floor`]).
    pub fn density_floor_hits(&self) -> u64 {
        self.floor_hits
    }

    /// The pair loop the last rate evaluation ran (docs/performance.md,
    /// "Which pair loop runs"); none before the first step.
    pub fn pair_loop_plan(&self) -> Option<LoopPlan> {
        self.rates.plan()
    }

    /// Wall time by phase since the solver was made.
    pub fn phase_times(&self) -> PhaseTimes {
        self.phases
    }

    /// The fluid's cell grid, brought up to date with the current positions
    /// if the particles have used up the skin since it was built. For point
    /// queries such as gauges: `grid.for_each_within(&particles.pos, p, 2h, …)`
    /// then finds every fluid particle within `2h` of `p`.
    pub fn current_grid(&mut self) -> Result<&CellGrid, FluidError> {
        if !self.neighbours.is_valid(&self.particles.pos) {
            self.rebuild_neighbours()?;
        }
        Ok(self.neighbours.grid())
    }

    /// The search box.
    pub fn bbox(&self) -> &GridBox {
        self.neighbours.bbox()
    }
}

/// Wraps positions into the box along its periodic axes: the pair loop's
/// minimum image assumes it (the steps keep them there).
fn wrap_positions(bbox: &GridBox, particles: &mut Particles) {
    let bbox = *bbox;
    for p in &mut particles.pos {
        *p = bbox.wrap(*p);
    }
}
