//! Walls and bodies as one coupling to the fluid: the forces of Eq. 13–18 at
//! every stage, and the rigid-body ODEs of Eq. 11–12 in the same RK4 stages.
//!
//! | piece | file |
//! |---|---|
//! | a wall or body's spec, its particles' placement, its checks | `spec.rs` |
//! | the solid particles in parallel chunks with their buffers | `chunks.rs` |
//! | the kernel, viscosity and force law chosen per evaluation | `pair_sums.rs` |
//! | the paper's repulsive laws, Eq. 13–18 | `repulsive.rs` |
//! | walls with the fluid's pressure (Adami et al. 2012) | `pressure_walls.rs` |
//! | the `Coupling`: body ODEs, loads, filter and shifting shares | `coupling.rs` |

mod chunks;
mod coupling;
mod pair_sums;
mod pressure_walls;
mod repulsive;
mod spec;

pub(crate) use chunks::SolidChunk;
pub use spec::{BodySpec, Surface};

use crate::alpha_rule::floating_alpha;
use crate::boundary::{BoundaryParticles, rotate};
use crate::{BodyError, BodyState, BoundarySettings, Dof, RigidBody};
use chunks::chunks_of;
use glam::DVec2;
use spec::layer_points;
use sph_fluid::FluidSettings;

/// Every wall and body of a case, coupled to the fluid.
#[derive(Debug, Clone)]
pub struct Bodies {
    settings: BoundarySettings,
    bodies: Vec<RigidBody>,
    /// Each body's `α` (Eq. 14).
    alphas: Vec<f64>,
    particles: BoundaryParticles,
    gravity: DVec2,
    /// The solid particles in chunks, with their per-stage buffers.
    chunks: Vec<SolidChunk>,
    /// Each body's force and torque at the current stage (a kept buffer).
    loads: Vec<(DVec2, f64)>,
    /// `s_i` of the consistent Eq. 17 per fluid particle (a kept buffer,
    /// zero between evaluations).
    inertia_weights: Vec<(f64, DVec2)>,
}

impl Bodies {
    /// Builds the boundary particles of every body at spacing `dx/β`.
    pub fn new(
        settings: BoundarySettings,
        fluid: &FluidSettings,
        specs: Vec<BodySpec>,
    ) -> Result<Self, BodyError> {
        settings
            .validate(fluid.h_over_dx)
            .map_err(|(field, reason)| BodyError::InvalidSetting { field, reason })?;
        let ds = fluid.dx / settings.beta;
        // m_b = ρ0 dx²/β: the fluid that one solid spacing of wall displaces
        // over one fluid layer (docs/bodies.md).
        let m_b = fluid.rho0 * fluid.dx * fluid.dx / settings.beta;
        let mut particles = BoundaryParticles::default();
        let mut bodies = Vec::with_capacity(specs.len());
        let mut alphas = Vec::with_capacity(specs.len());
        for (k, spec) in specs.into_iter().enumerate() {
            spec.check(fluid)?;
            alphas.push(spec.alpha.unwrap_or_else(|| {
                floating_alpha(&spec, fluid, &settings).unwrap_or(settings.alpha)
            }));
            let closed = spec.shape.area_centroid().is_some();
            let points = layer_points(&spec, closed, fluid.dx, ds)?;
            let cog = spec
                .cog
                .unwrap_or_else(|| match spec.shape.area_centroid() {
                    Some((_, c)) => c,
                    None => points.iter().copied().sum::<DVec2>() / points.len() as f64,
                });
            let start = particles.len();
            let surface_velocity = if let Dof::Sliding(v) = spec.dof {
                v
            } else {
                DVec2::ZERO
            };
            for p in points {
                particles.pos.push(p);
                particles.vel.push(surface_velocity);
                particles.local.push(p - cog);
                particles.body.push(k as u32);
                particles.mass.push(m_b);
            }
            let (vel, omega) = match spec.dof {
                Dof::Fixed | Dof::Prescribed(_) | Dof::Sliding(_) => (DVec2::ZERO, 0.0),
                Dof::Heave => (DVec2::new(0.0, spec.velocity.y), 0.0),
                Dof::Roll => (DVec2::ZERO, spec.omega),
                Dof::Free => (spec.velocity, spec.omega),
            };
            bodies.push(
                RigidBody::new(
                    spec.name,
                    spec.mass,
                    spec.inertia,
                    spec.dof,
                    spec.force_law,
                    BodyState {
                        cog,
                        angle: 0.0,
                        vel,
                        omega,
                    },
                    start..particles.len(),
                )
                .with_restoring(spec.restoring),
            );
        }
        let chunks = chunks_of(&bodies);
        let mut this = Self {
            settings,
            bodies,
            alphas,
            particles,
            gravity: fluid.gravity,
            chunks,
            loads: Vec::new(),
            inertia_weights: Vec::new(),
        };
        this.place_prescribed(0.0);
        this.place_particles();
        Ok(this)
    }

    /// The bodies.
    pub fn bodies(&self) -> &[RigidBody] {
        &self.bodies
    }

    /// A body by name.
    pub fn body(&self, name: &str) -> Option<&RigidBody> {
        self.bodies.iter().find(|b| b.name == name)
    }

    /// The boundary particles.
    pub fn particles(&self) -> &BoundaryParticles {
        &self.particles
    }

    /// Each body's `α` of Eq. 14, in case order: the case's, or for a
    /// floating body left without one the rule of `alpha_rule.rs`.
    pub fn alphas(&self) -> &[f64] {
        &self.alphas
    }

    /// The boundary settings.
    pub fn settings(&self) -> &BoundarySettings {
        &self.settings
    }

    /// Restores a saved state at time `t`: each body's state (in order; fixed
    /// and prescribed bodies take theirs from their motion). The modified
    /// law's `a_i` are the fluid solver's
    /// ([`sph_fluid::Solver::set_accelerations`]).
    pub fn restore(&mut self, t: f64, states: &[BodyState]) {
        for (body, s) in self.bodies.iter_mut().zip(states) {
            if body.dof.is_dynamic() {
                body.state = *s;
            }
        }
        self.place_prescribed(t);
        self.place_particles();
    }

    /// Restores each body's last-evaluation acceleration
    /// ([`RigidBody::last_acceleration`], in case order) with a saved state,
    /// so that the next evaluation reads what it would have read.
    pub fn set_last_accelerations(&mut self, accels: &[(DVec2, f64)]) {
        for (body, &a) in self.bodies.iter_mut().zip(accels) {
            if body.dof.is_dynamic() {
                body.last_acceleration = a;
            }
        }
    }

    /// Total linear momentum of the dynamic bodies, `Σ M V_g`.
    pub fn momentum(&self) -> DVec2 {
        self.bodies
            .iter()
            .filter(|b| b.dof.is_dynamic())
            .map(|b| b.mass * b.state.vel)
            .sum()
    }

    fn place_prescribed(&mut self, t: f64) {
        for body in &mut self.bodies {
            if let Dof::Prescribed(motion) = &body.dof {
                body.state = motion.state(t, body.cog0);
            }
        }
    }

    /// Moves every moving body's particles to its current state.
    fn place_particles(&mut self) {
        let p = &mut self.particles;
        for body in &self.bodies {
            if matches!(body.dof, Dof::Fixed | Dof::Sliding(_)) {
                continue;
            }
            let s = body.state;
            for k in body.particles.clone() {
                let arm = rotate(p.local[k], s.angle);
                p.pos[k] = s.cog + arm;
                p.vel[k] = s.vel + s.omega * arm.perp();
            }
        }
    }
}
