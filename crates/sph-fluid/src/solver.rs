//! The fluid solver: state, neighbours and the step, composed from the small pieces.

use crate::fluid_state::FluidState;
use crate::hooks::{Coupling, Stage};
use crate::integrator::Integrator;
use crate::loop_plan::LoopPlan;
use crate::neighbours::NeighbourCache;
use crate::phase_times::{PhaseTimes, seconds_since};
use crate::rk4::Rk4;
use crate::shepard::{Hydrostatic, ShepardSum, shepard_sums};
use crate::shifting::{concentration_gradient, shifting_diffusivity};
use crate::symplectic::Symplectic;
use crate::timestep::TimeStep;
use crate::{
    Clock, DensityFilter, FluidError, FluidSettings, IntegratorKind, PairLoop, PairPrecision,
    Particles, Shifting, Tait,
};
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::{CellGrid, GridBox};
use std::time::Instant;

/// The WCSPH fluid solver of the paper's Section 2.
///
/// It owns the fluid particles and advances them, together with whatever a
/// [`Coupling`] adds (boundaries, bodies), by one step at a time: the
/// integrator the settings name takes the step, then the filters and the
/// coupling's `after_step` act on the new state.
#[derive(Debug)]
pub struct Solver {
    /// The particles, neighbours, pressures, rates, clock and phase timers.
    fluid: FluidState,
    integrator: Box<dyn Integrator>,
    last_step: Option<TimeStep>,
    shepard_scratch: Vec<ShepardSum>,
    shift_scratch: Vec<DVec2>,
    /// Positions were handed out mutably and may lie outside a periodic box.
    unwrapped: bool,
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
        let integrator = integrator(settings.integrator);
        Ok(Self {
            fluid: FluidState::new(settings, particles, neighbours),
            integrator,
            last_step: None,
            shepard_scratch: Vec::new(),
            shift_scratch: Vec::new(),
            unwrapped: false,
            floor_hits: 0,
        })
    }

    /// Advances fluid and coupling by one step; returns the step taken.
    ///
    /// On error the solver's state is that of the failed step and should not
    /// be continued; the caller keeps its last good output.
    pub fn step(&mut self, coupling: &mut dyn Coupling) -> Result<TimeStep, FluidError> {
        if std::mem::take(&mut self.unwrapped) {
            wrap_positions(self.fluid.neighbours.bbox(), &mut self.fluid.particles);
        }
        if !self.fluid.neighbours.is_valid(&self.fluid.particles.pos) {
            self.fluid.rebuild_sorted(coupling)?;
        }
        let ts = self.integrator.step(&mut self.fluid, coupling)?;
        self.fluid.clock.step += 1;
        self.fluid.clock.time += ts.dt;
        match self.fluid.settings.density_filter {
            DensityFilter::Shepard { every } | DensityFilter::HydrostaticShepard { every }
                if self.fluid.clock.step.is_multiple_of(u64::from(every)) =>
            {
                self.apply_shepard_filter(coupling)?;
            }
            _ => {}
        }
        if let Shifting::Lind {
            a,
            max_shift_over_dx,
        } = self.fluid.settings.shifting
        {
            let cap = max_shift_over_dx.map_or(f64::INFINITY, |m| m * self.fluid.settings.dx);
            self.apply_shifting(a, cap, ts.dt, coupling)?;
        }
        let (t, dt) = (self.fluid.clock.time, ts.dt);
        let start = Instant::now();
        let after = coupling.after_step(t, dt, &mut self.fluid.particles);
        self.fluid.phases.coupling += seconds_since(start);
        after.map_err(|source| self.fluid.hook_error(source))?;
        self.check_state()?;
        self.last_step = Some(ts);
        Ok(ts)
    }

    /// The fluid after a complete step, as the post-step filters show it to
    /// a coupling: the pressures are the last stage's (what a wall
    /// extrapolates its own from), the grid the last rebuild's.
    fn settled_view(&self) -> Stage<'_> {
        Stage {
            time: self.fluid.clock.time,
            index: 0,
            particles: &self.fluid.particles,
            pressure: &self.fluid.pressure.p,
            grid: self.fluid.neighbours.grid(),
            reference: self.fluid.neighbours.reference(),
            bbox: self.fluid.neighbours.bbox(),
            settings: &self.fluid.settings,
            previous_accel: &[],
        }
    }

    fn apply_shepard_filter(&mut self, coupling: &mut dyn Coupling) -> Result<(), FluidError> {
        if !self.fluid.neighbours.is_valid(&self.fluid.particles.pos) {
            self.fluid.rebuild_neighbours()?;
        }
        let start = Instant::now();
        let hydrostatic = match self.fluid.settings.density_filter {
            DensityFilter::HydrostaticShepard { .. } => Some(Hydrostatic::of(&self.fluid.settings)),
            _ => None,
        };
        let mut sums = std::mem::take(&mut self.shepard_scratch);
        shepard_sums(
            self.fluid.settings.kernel,
            self.fluid.settings.h(),
            hydrostatic,
            &self.fluid.particles,
            self.fluid.neighbours.list(),
            self.fluid.neighbours.bbox(),
            &mut sums,
        );
        let view = self.settled_view();
        coupling.add_shepard_sums(&view, &mut sums);
        self.fluid
            .particles
            .rho
            .par_iter_mut()
            .zip(sums.par_iter())
            .for_each(|(rho, sum)| *rho = sum.density());
        self.shepard_scratch = sums;
        self.fluid.phases.filters += seconds_since(start);
        Ok(())
    }

    fn apply_shifting(
        &mut self,
        a: f64,
        cap: f64,
        dt: f64,
        coupling: &mut dyn Coupling,
    ) -> Result<(), FluidError> {
        if !self.fluid.neighbours.is_valid(&self.fluid.particles.pos) {
            self.fluid.rebuild_neighbours()?;
        }
        let start = Instant::now();
        let h = self.fluid.settings.h();
        let mut grad_c = std::mem::take(&mut self.shift_scratch);
        concentration_gradient(
            self.fluid.settings.kernel,
            h,
            &self.fluid.particles,
            self.fluid.neighbours.list(),
            self.fluid.neighbours.bbox(),
            &mut grad_c,
        );
        let view = self.settled_view();
        coupling.add_concentration_gradient(&view, &mut grad_c);
        let d = shifting_diffusivity(a, h, dt, &self.fluid.particles);
        let bbox = *self.fluid.neighbours.bbox();
        self.fluid
            .particles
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
        self.fluid.phases.filters += seconds_since(start);
        Ok(())
    }

    /// Fails on the lowest-indexed particle with a non-finite state or
    /// outside the box along a bounded axis.
    ///
    /// The same pass counts the particles at the density floor into
    /// [`Solver::density_floor_hits`].
    fn check_state(&mut self) -> Result<(), FluidError> {
        let p = &self.fluid.particles;
        let bbox = *self.fluid.neighbours.bbox();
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
        let floor = self.fluid.settings.min_density();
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
        let (step, time, id, position) = (
            self.fluid.clock.step,
            self.fluid.clock.time,
            p.id[i],
            p.pos[i],
        );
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

    /// The fluid particles.
    pub fn particles(&self) -> &Particles {
        &self.fluid.particles
    }

    /// Mutable access to the particles (for example to set an initial
    /// field); the neighbour lists are rebuilt at the next step.
    pub fn particles_mut(&mut self) -> &mut Particles {
        self.fluid.neighbours.invalidate();
        self.unwrapped = true;
        &mut self.fluid.particles
    }

    /// The settings.
    pub fn settings(&self) -> &FluidSettings {
        &self.fluid.settings
    }

    /// The equation of state in use.
    pub fn eos(&self) -> &Tait {
        &self.fluid.eos
    }

    /// The pressure of every particle from its current density (Eq. 9).
    pub fn pressures(&self) -> Vec<f64> {
        self.fluid
            .particles
            .rho
            .par_iter()
            .map(|&rho| self.fluid.eos.pressure(rho))
            .collect()
    }

    /// Every fluid particle's total acceleration at the last evaluation,
    /// with every coupling's share (empty before the first). The modified
    /// force law (Eq. 17) reads it at the next one, so a restart needs it.
    pub fn accelerations(&self) -> &[DVec2] {
        &self.fluid.previous_accel
    }

    /// Sets the last evaluation's accelerations, for a resumed run (one per
    /// fluid particle, or empty).
    pub fn set_accelerations(&mut self, accel: Vec<DVec2>) {
        self.fluid.previous_accel = accel;
    }

    /// Time, steps and evaluations.
    pub fn clock(&self) -> Clock {
        self.fluid.clock
    }

    /// Forces a neighbour rebuild (and re-sort) at the next step. A run does
    /// this at every snapshot, so that a run resumed from that snapshot, which
    /// must rebuild, repeats the uninterrupted run bit for bit.
    pub fn invalidate_neighbours(&mut self) {
        self.fluid.neighbours.invalidate();
    }

    /// Whether the next step starts with a neighbour rebuild (and re-sort),
    /// as a run resumed from the present state must: the state a stopped
    /// run saves so that its resumption repeats the uninterrupted run bit
    /// for bit. `false` when the positions are to be wrapped first.
    pub fn next_step_rebuilds_neighbours(&self) -> bool {
        !self.unwrapped && !self.fluid.neighbours.is_valid(&self.fluid.particles.pos)
    }

    /// The positions the neighbour list was built at, when the next step
    /// keeps that list (`None` when it rebuilds it anyway). A run stopped
    /// between rebuilds saves them, and [`Solver::restore_neighbours`] builds
    /// the same list from them, so that the resumed run repeats the
    /// uninterrupted one bit for bit.
    pub fn kept_neighbour_reference(&self) -> Option<&[DVec2]> {
        (!self.next_step_rebuilds_neighbours() && !self.unwrapped)
            .then(|| self.fluid.neighbours.reference())
    }

    /// Builds the neighbour list at `reference`, the positions
    /// [`Solver::kept_neighbour_reference`] returned when the state was
    /// saved, after the particles were restored in their saved order: the
    /// same grid and list as when they were built (a build depends only on
    /// the positions and their order). Returns `false`, leaving the list to
    /// be rebuilt at the next step, when `reference` does not fit: a
    /// different count, or positions the skin no longer covers.
    pub fn restore_neighbours(&mut self, reference: &[DVec2]) -> Result<bool, FluidError> {
        if reference.len() != self.fluid.particles.len() {
            return Ok(false);
        }
        self.fluid
            .neighbours
            .rebuild(reference)
            .map_err(|e| self.fluid.neighbour_error(e))?;
        // The particles were saved inside the box: nothing to wrap.
        self.unwrapped = false;
        Ok(self.fluid.neighbours.is_valid(&self.fluid.particles.pos))
    }

    /// Sets the clock, for a resumed run.
    pub fn set_clock(&mut self, clock: Clock) {
        self.fluid.clock = clock;
    }

    /// The last step's time-step limits.
    pub fn last_time_step(&self) -> Option<TimeStep> {
        self.last_step
    }

    /// How many times the neighbour list was built.
    pub fn neighbour_builds(&self) -> u64 {
        self.fluid.neighbours.builds()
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
        self.fluid.rates.plan()
    }

    /// Wall time by phase since the solver was made.
    pub fn phase_times(&self) -> PhaseTimes {
        self.fluid.phases
    }

    /// The fluid's cell grid, brought up to date with the current positions
    /// if the particles have used up the skin since it was built. For point
    /// queries such as gauges: `grid.for_each_within(&particles.pos, p, 2h, …)`
    /// then finds every fluid particle within `2h` of `p`.
    pub fn current_grid(&mut self) -> Result<&CellGrid, FluidError> {
        if !self.fluid.neighbours.is_valid(&self.fluid.particles.pos) {
            self.fluid.rebuild_neighbours()?;
        }
        Ok(self.fluid.neighbours.grid())
    }

    /// The search box.
    pub fn bbox(&self) -> &GridBox {
        self.fluid.neighbours.bbox()
    }
}

/// The integrator a case's settings name.
fn integrator(kind: IntegratorKind) -> Box<dyn Integrator> {
    match kind {
        IntegratorKind::Rk4 => Box::new(Rk4::default()),
        IntegratorKind::Symplectic => Box::new(Symplectic::default()),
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
