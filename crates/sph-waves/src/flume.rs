//! Walls, bodies and sponge layers as one coupling to the fluid.

use crate::sponge::SpongeLayer;
use sph_bodies::Bodies;
use sph_bodies::fluid::{Composite, Coupling, HookError, Particles};

/// A numerical wave flume: the walls and bodies (the paddle among them) and
/// the sponge layers that absorb the waves after each step. It takes part in
/// the step as its two parts in order ([`Composite`]): the bodies first, then
/// the sponges.
#[derive(Debug, Clone)]
pub struct Flume {
    /// Walls, bodies, the paddle.
    pub bodies: Bodies,
    /// Sponge layers.
    pub sponges: Sponges,
}

impl Flume {
    /// The bodies `bodies` and the sponge layers `layers` of a flume whose
    /// fluid spacing is `dx`.
    pub fn new(bodies: Bodies, layers: Vec<SpongeLayer>, dx: f64) -> Self {
        Flume {
            bodies,
            sponges: Sponges { layers, dx },
        }
    }
}

impl Composite for Flume {
    type First = Bodies;
    type Second = Sponges;

    fn parts(&self) -> (&Bodies, &Sponges) {
        (&self.bodies, &self.sponges)
    }

    fn parts_mut(&mut self) -> (&mut Bodies, &mut Sponges) {
        (&mut self.bodies, &mut self.sponges)
    }
}

/// Sponge layers (Eq. 19–21), which damp the fluid after each step.
#[derive(Debug, Clone)]
pub struct Sponges {
    /// The layers, applied in order.
    pub layers: Vec<SpongeLayer>,
    /// The fluid spacing (Δx of Eq. 19).
    pub dx: f64,
}

impl Coupling for Sponges {
    fn after_step(&mut self, _t: f64, dt: f64, particles: &mut Particles) -> Result<(), HookError> {
        for s in &self.layers {
            s.apply(particles, self.dx, dt);
        }
        Ok(())
    }
}
