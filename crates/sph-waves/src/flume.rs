//! Walls, bodies and sponge layers as one coupling to the fluid.

use crate::sponge::SpongeLayer;
use sph_bodies::Bodies;
use sph_bodies::fluid::kernels::Permutation;
use sph_bodies::fluid::shepard::ShepardSum;
use sph_bodies::fluid::{Coupling, FluidRates, HookError, Particles, Stage};

/// A numerical wave flume: the walls and bodies (the paddle among them) and
/// the sponge layers that absorb the waves after each step.
#[derive(Debug, Clone)]
pub struct Flume {
    /// Walls, bodies, the paddle.
    pub bodies: Bodies,
    /// Sponge layers.
    pub sponges: Vec<SpongeLayer>,
    /// The fluid spacing (Δx of Eq. 19).
    pub dx: f64,
}

impl Coupling for Flume {
    fn ode_len(&self) -> usize {
        self.bodies.ode_len()
    }

    fn read_ode(&self, y: &mut [f64]) {
        self.bodies.read_ode(y);
    }

    fn write_ode(&mut self, t: f64, y: &[f64]) {
        self.bodies.write_ode(t, y);
    }

    fn stage_rates(
        &mut self,
        stage: &Stage<'_>,
        rates: &mut FluidRates,
        ode_rates: &mut [f64],
    ) -> Result<(), HookError> {
        self.bodies.stage_rates(stage, rates, ode_rates)
    }

    fn max_time_step(&self) -> f64 {
        self.bodies.max_time_step()
    }

    fn after_step(&mut self, t: f64, dt: f64, particles: &mut Particles) -> Result<(), HookError> {
        self.bodies.after_step(t, dt, particles)?;
        for s in &self.sponges {
            s.apply(particles, self.dx, dt);
        }
        Ok(())
    }

    fn add_concentration_gradient(&self, stage: &Stage<'_>, grad_c: &mut [glam::DVec2]) {
        self.bodies.add_concentration_gradient(stage, grad_c);
    }

    fn add_shepard_sums(&self, stage: &Stage<'_>, sums: &mut [ShepardSum]) {
        self.bodies.add_shepard_sums(stage, sums);
    }

    fn fluid_reordered(&mut self, perm: &Permutation) {
        self.bodies.fluid_reordered(perm);
    }
}
