//! How the upper crates take part in a step without the fluid naming them.

use crate::shepard::ShepardSum;
use crate::{FluidRates, FluidSettings, HookError, Particles};
use glam::DVec2;
use sph_kernels::{CellGrid, GridBox, Permutation};

/// The fluid at one stage of a step, as a coupling sees it.
#[derive(Debug, Clone, Copy)]
pub struct Stage<'a> {
    /// Time of the stage.
    pub time: f64,
    /// Which evaluation of the step: 0–3 with RK4, 0–1 with the symplectic
    /// integrator (`settings.integrator`).
    pub index: usize,
    /// Fluid particles at the stage's state.
    pub particles: &'a Particles,
    /// Fluid pressures `p_i` at the stage (Eq. 9).
    pub pressure: &'a [f64],
    /// The fluid's cell grid, binned at the last rebuild. A query of radius
    /// `2h` around a point finds every fluid particle within `2h` of it (the
    /// grid's radius includes the skin, which covers the motion since).
    pub grid: &'a CellGrid,
    /// The fluid positions `grid` was binned at (empty when unknown). A
    /// query of radius up to the grid's own radius around a point is exact
    /// on these, where on the current positions it is exact only up to `2h`.
    pub reference: &'a [DVec2],
    /// The search box (for minimum-image separations).
    pub bbox: &'a GridBox,
    /// The fluid's settings.
    pub settings: &'a FluidSettings,
    /// Every fluid particle's total acceleration at the previous evaluation
    /// (the fluid's own and every coupling's share), in the current particle
    /// order; empty before the first evaluation and in the post-step views.
    pub previous_accel: &'a [DVec2],
}

/// A participant in the fluid's time step: boundaries, rigid bodies, wave
/// makers, sponges. Every method has a do-nothing default and `()`
/// implements the trait, so a pure fluid passes `&mut ()`.
///
/// # The stage protocol
///
/// At every stage of the integrator the solver
/// 1. writes the coupling's ODE state for that stage with [`Coupling::write_ode`],
/// 2. evaluates the fluid's own rates (Eq. 3–4),
/// 3. calls [`Coupling::stage_rates`], which may add to the fluid rates
///    (boundary forces) and must fill the derivative of its ODE state.
///
/// When `stage_rates` runs, `rates.dvel` holds the fluid-only accelerations of
/// this stage, and [`Stage::previous_accel`] the total ones of the previous
/// evaluation, which is what the paper's modified force (Eq. 17) calls `a_i`.
pub trait Coupling: Send {
    /// Length of the extra ODE state integrated with the fluid (rigid bodies).
    fn ode_len(&self) -> usize {
        0
    }

    /// Copies the current ODE state into `y` (`ode_len()` entries).
    fn read_ode(&self, _y: &mut [f64]) {}

    /// Sets the ODE state to `y` at time `t` (a stage or the end of a step).
    fn write_ode(&mut self, _t: f64, _y: &[f64]) {}

    /// Adds the coupling's forces to the fluid rates and writes its ODE rates.
    fn stage_rates(
        &mut self,
        _stage: &Stage<'_>,
        _rates: &mut FluidRates,
        _ode_rates: &mut [f64],
    ) -> Result<(), HookError> {
        Ok(())
    }

    /// An upper bound on the next time step from the coupling's own physics.
    fn max_time_step(&self) -> f64 {
        f64::INFINITY
    }

    /// Runs after a complete step, with the fluid at its new state: filters
    /// such as a sponge layer act here.
    fn after_step(
        &mut self,
        _t: f64,
        _dt: f64,
        _particles: &mut Particles,
    ) -> Result<(), HookError> {
        Ok(())
    }

    /// Adds the solids' share of the particle concentration gradient
    /// `∇C_i = Σ_j V_j ∇_i W_ij` used by particle shifting: without it the
    /// fluid next to a wall sees a concentration that falls towards the wall
    /// and is shifted into it. `grad_c` holds the fluid's own sum, one entry
    /// per fluid particle.
    fn add_concentration_gradient(&self, _stage: &Stage<'_>, _grad_c: &mut [DVec2]) {}

    /// Adds the solids' share to the Shepard filter's sums (Eq. 7–8), one
    /// entry per fluid particle, which hold the fluid's own sums. Walls that
    /// carry a density can fill the kernel that they truncate.
    fn add_shepard_sums(&self, _stage: &Stage<'_>, _sums: &mut [ShepardSum]) {}

    /// The fluid particles were reordered by `perm` (new `k` ← old `perm[k]`);
    /// a coupling that keeps per-fluid-particle data reorders it too.
    fn fluid_reordered(&mut self, _perm: &Permutation) {}
}

impl Coupling for () {}
