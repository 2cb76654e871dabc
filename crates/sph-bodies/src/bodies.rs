//! Walls and bodies as one coupling to the fluid: the forces of Eq. 13–18 at
//! every stage, and the rigid-body ODEs of Eq. 11–12 in the same RK4 stages.

use crate::alpha_rule::floating_alpha;
use crate::boundary::{BoundaryParticles, rotate};
use crate::force_law::{
    BoundaryForce, Eq17Acceleration, Modified, ModifiedConsistent, Unmodified, pressure_wall_layers,
};
use crate::inertia::{InertialShare, add_consistent_inertia, singular_inertia};
use crate::restoring::Restoring;
use crate::solid_neighbours::SolidNeighbours;
use crate::solid_pair_terms::{
    FluidFields, Near, PairShares, SolidSide, each_pair, grad_w_ib_lanes,
};
use crate::wall_pressure::PressureSums;
use crate::{BodyError, BodyState, BoundarySettings, Dof, ForceLaw, RigidBody, Shape};
use glam::DVec2;
use rayon::prelude::*;
use sph_fluid::continuity::continuity_pair;
use sph_fluid::kernels::{CubicSpline, Kernel, KernelKind, WendlandC2, WendlandQuintic1D};
use sph_fluid::momentum::pressure_pair;
use sph_fluid::shepard::ShepardSum;
use sph_fluid::viscosity::{ArtificialViscosity, LoShao, ViscousPair, ViscousTerm};
use sph_fluid::{Coupling, FluidRates, FluidSettings, HookError, Stage, Tait, Viscosity};

/// How to build one wall or body.
#[derive(Debug, Clone)]
pub struct BodySpec {
    /// Name, for probes and messages.
    pub name: String,
    /// Outline in metres.
    pub shape: Shape,
    /// Degrees of freedom.
    pub dof: Dof,
    /// Force law against the fluid.
    pub force_law: ForceLaw,
    /// Mass per metre of span (ignored for fixed and prescribed bodies).
    pub mass: f64,
    /// Moment of inertia about the centre of gravity (roll and free bodies).
    pub inertia: f64,
    /// Centre of gravity; the outline's centroid if `None`.
    pub cog: Option<DVec2>,
    /// Initial velocity of the centre of gravity.
    pub velocity: DVec2,
    /// Initial angular velocity.
    pub omega: f64,
    /// Where the boundary particles go relative to the outline.
    pub surface: Surface,
    /// This body's `α` in Eq. 14, overriding [`BoundarySettings::alpha`].
    /// The repulsion balances the local pressure at a gap that grows as the
    /// pressure falls, so a hull near the surface wants `α ≈ g T` (draft
    /// `T`) where a tank floor wants `g D` (depth `D`).
    pub alpha: Option<f64>,
    /// Rows of boundary particles, one fluid spacing apart, going into the
    /// solid from the first (1: the paper's single line). More rows fill
    /// the fluid's kernel support on the solid side, so the viscous sum sees
    /// a whole wall: a no-slip wall where the wall drives the flow, such as
    /// the cavity's lid (docs/bodies.md, "Viscous walls").
    pub layers: usize,
    /// Springs and dampers on its degrees of freedom (none by default).
    pub restoring: Restoring,
}

/// Where boundary particles are laid relative to a closed outline.
///
/// The fluid keeps about one spacing from boundary particles, so the water's
/// edge lies about `dx/2` beyond them. Laying them `dx/2` on the solid side
/// of the outline puts the water's edge on the outline, so a hull of width
/// `B` displaces water over `B` (Archimedes) and a tank of width `W` holds
/// water `W` wide.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Surface {
    /// On the outline itself.
    #[default]
    OnOutline,
    /// `dx/2` inside a closed outline: a body, with the water outside.
    SolidInside,
    /// `dx/2` outside a closed outline: a container, with the water inside.
    SolidOutside,
    /// `dx/2` to the left of an open polyline's direction of travel, where the solid is.
    SolidLeft,
    /// `dx/2` to the right of an open polyline's direction of travel, where the solid is.
    SolidRight,
}

impl BodySpec {
    /// A fixed wall along `shape`, with the given force law.
    pub fn wall(name: &str, shape: Shape, force_law: ForceLaw) -> Self {
        Self {
            name: name.into(),
            shape,
            dof: Dof::Fixed,
            force_law,
            mass: 0.0,
            inertia: 0.0,
            cog: None,
            velocity: DVec2::ZERO,
            omega: 0.0,
            surface: Surface::OnOutline,
            alpha: None,
            layers: 1,
            restoring: Restoring::default(),
        }
    }
}

/// The boundary particles of `spec`: its first row placed as its
/// [`Surface`] says, and `spec.layers − 1` more rows, each one fluid spacing
/// further into the solid.
fn layer_points(spec: &BodySpec, closed: bool, dx: f64, ds: f64) -> Result<Vec<DVec2>, BodyError> {
    let bad = |reason: String| BodyError::InvalidShape {
        body: spec.name.clone(),
        reason,
    };
    if spec.layers == 0 {
        return Err(bad("layers must be at least 1".into()));
    }
    let half = 0.5 * dx;
    let mut points = Vec::new();
    for row in 0..spec.layers {
        let depth = half + row as f64 * dx;
        let row_points = match (spec.surface, closed) {
            (Surface::OnOutline, _) if spec.layers > 1 => {
                return Err(bad(
                    "layers > 1 needs a surface that says which side the solid is on \
                     (SolidInside, SolidOutside, SolidLeft or SolidRight)"
                        .into(),
                ));
            }
            (Surface::OnOutline, _) => spec.shape.boundary_points(ds),
            (Surface::SolidInside, true) => spec.shape.inset_points(depth, ds),
            (Surface::SolidOutside, true) => spec.shape.inset_points(-depth, ds),
            (Surface::SolidLeft, false) => spec.shape.shifted_points(depth, ds),
            (Surface::SolidRight, false) => spec.shape.shifted_points(-depth, ds),
            (surface, _) => {
                return Err(bad(format!(
                    "surface {surface:?} needs {} outline",
                    if closed {
                        "an open (Polyline)"
                    } else {
                        "a closed (Box, Polygon, Wedge)"
                    }
                )));
            }
        };
        points.extend(row_points);
    }
    Ok(points)
}

/// Solid particles per [`SolidChunk`]: enough work per task for the threads,
/// few enough that the chunks spread over them. Only the wetted part of a
/// wall has work, often a few hundred particles in a row: with 128 a chunk,
/// the 10k dam break's solid–fluid pass ran no faster on two threads than on
/// one; with 32 it runs 1.7 times faster.
const CHUNK: usize = 32;

/// One chunk of one body's solid particles and what an evaluation gives it:
/// each particle's force from the fluid, and the accelerations the chunk
/// gives its fluid neighbours, in particle order. The buffers are kept from
/// stage to stage, so a step allocates nothing once they have grown.
#[derive(Debug, Clone, Default)]
pub(crate) struct SolidChunk {
    /// Index of the body in [`Bodies::bodies`].
    pub(crate) body: usize,
    /// The chunk's solid particles.
    pub(crate) range: std::ops::Range<usize>,
    /// Force on each of them, `range.len()` entries.
    pub(crate) forces: Vec<DVec2>,
    /// `(fluid index, acceleration, density rate)` triples.
    pub(crate) on_fluid: Vec<(u32, DVec2, f64)>,
    /// One wall particle's fluid neighbours `(i, r_bi, |r_bi|, dW/dr)`,
    /// kept between the two passes of the `Pressure` law.
    pub(crate) scratch: Vec<(u32, DVec2, f64, f64)>,
    /// Eq. 17's inertial terms left until `a_i` is known
    /// ([`crate::force_law::Eq17Acceleration::Consistent`]).
    pub(crate) inertia: Vec<InertialShare>,
    /// The chunk's particles' fluid candidates, kept between stages.
    pub(crate) neighbours: SolidNeighbours,
    /// One solid particle's fluid neighbours within the support, gathered
    /// before their pair terms are taken four at a time.
    pub(crate) near: Vec<Near>,
}

/// Calls `f(i, r_bi, r)` for every fluid particle `i` within `radius` of the
/// chunk's `k`-th solid particle at `x_b`, from the chunk's kept lists where
/// they are good (`listed`, [`SolidNeighbours::refresh`]) and from the grid
/// otherwise: the same pairs in the same order either way.
#[inline]
fn fluid_within(
    stage: &Stage<'_>,
    listed: Option<&SolidNeighbours>,
    k: usize,
    x_b: DVec2,
    radius: f64,
    f: impl FnMut(usize, DVec2, f64),
) {
    match listed {
        Some(lists) => lists.for_each_within(stage, k, x_b, radius, f),
        None => stage
            .grid
            .for_each_within(&stage.particles.pos, x_b, radius, f),
    }
}

/// The pressure a `Pressure` wall particle at `x_b` extrapolates from its
/// fluid neighbours (Adami et al. 2012, Eq. 27, with `body_force = g − a_w`),
/// calling `visit(i, r_bi, r, W, dW/dr)` for each neighbour on the way.
///
/// `listed` and `k` choose where the neighbours come from ([`fluid_within`]).
fn extrapolated_pressure<K: Kernel>(
    kernel: &K,
    stage: &Stage<'_>,
    (listed, k): (Option<&SolidNeighbours>, usize),
    x_b: DVec2,
    body_force: DVec2,
    mut visit: impl FnMut(usize, DVec2, f64, f64, f64),
) -> f64 {
    let fluid = stage.particles;
    let mut sums = PressureSums::default();
    fluid_within(
        stage,
        listed,
        k,
        x_b,
        kernel.support_radius(),
        |i, r_bi, r| {
            let (w, dw) = kernel.value_and_derivative(r);
            sums.add(stage.pressure[i], fluid.rho[i], r_bi, w);
            visit(i, r_bi, r, w, dw);
        },
    );
    sums.pressure(body_force)
}

/// `∇_i W_ib` of a fluid particle `i` and a solid particle `b`, from
/// `r_bi = r_b − r_i`, its length and the kernel's `dW/dr` there (so
/// `r_ib = −r_bi`); zero for coincident particles, which have no direction.
#[inline]
fn grad_w_ib(r_bi: DVec2, r: f64, dw: f64) -> DVec2 {
    let (x, y) = grad_w_ib_lanes((r_bi.x, r_bi.y), r, dw);
    DVec2::new(x, y)
}

/// Every body's particle ranges cut into [`SolidChunk`]s.
fn chunks_of(bodies: &[RigidBody]) -> Vec<SolidChunk> {
    let mut chunks = Vec::new();
    for (k, body) in bodies.iter().enumerate() {
        let r = body.particles.clone();
        let mut start = r.start;
        while start < r.end {
            let end = (start + CHUNK).min(r.end);
            chunks.push(SolidChunk {
                body: k,
                range: start..end,
                ..SolidChunk::default()
            });
            start = end;
        }
    }
    chunks
}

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
            spec.shape
                .validate()
                .map_err(|reason| BodyError::InvalidShape {
                    body: spec.name.clone(),
                    reason,
                })?;
            spec.force_law
                .validate()
                .map_err(|reason| BodyError::InvalidBody {
                    body: spec.name.clone(),
                    reason,
                })?;
            if let Some(alpha) = spec.alpha
                && !(alpha.is_finite() && alpha > 0.0)
            {
                return Err(BodyError::InvalidBody {
                    body: spec.name,
                    reason: format!("alpha must be finite and positive, got {alpha}"),
                });
            }
            if spec.force_law == ForceLaw::Pressure {
                let needed = pressure_wall_layers(fluid.h_over_dx);
                if spec.layers < needed {
                    return Err(BodyError::InvalidBody {
                        body: spec.name,
                        reason: format!(
                            "the Pressure force law needs layers ≥ {needed} (its dummy particles \
                             must fill the kernel's support, 2h = {:.2} dx), got {}",
                            2.0 * fluid.h_over_dx,
                            spec.layers
                        ),
                    });
                }
            }
            alphas.push(spec.alpha.unwrap_or_else(|| {
                floating_alpha(&spec, fluid, &settings).unwrap_or(settings.alpha)
            }));
            spec.restoring
                .validate()
                .map_err(|reason| BodyError::InvalidBody {
                    body: spec.name.clone(),
                    reason,
                })?;
            if !spec.restoring.is_empty() && !spec.dof.is_dynamic() {
                return Err(BodyError::InvalidBody {
                    body: spec.name,
                    reason: "springs and dampers (restoring) need a body that moves with the \
                             fluid: Heave, Roll or Free"
                        .into(),
                });
            }
            if spec.dof.is_dynamic() && !(spec.mass.is_finite() && spec.mass > 0.0) {
                return Err(BodyError::InvalidBody {
                    body: spec.name,
                    reason: format!("a moving body needs a positive mass, got {}", spec.mass),
                });
            }
            if matches!(spec.dof, Dof::Roll | Dof::Free)
                && !(spec.inertia.is_finite() && spec.inertia > 0.0)
            {
                return Err(BodyError::InvalidBody {
                    body: spec.name,
                    reason: format!(
                        "a rotating body needs a positive inertia, got {}",
                        spec.inertia
                    ),
                });
            }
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

    /// Every chunk's solid–fluid pair sums at `stage` (Eq. 13–18), with
    /// `a_fluid` as Eq. 17's `a_i`, into the chunks' buffers.
    fn pair_sums(&mut self, stage: &Stage<'_>, a_fluid: &[DVec2]) {
        let h = stage.settings.h();
        let mut chunks = std::mem::take(&mut self.chunks);
        match stage.settings.kernel {
            KernelKind::CubicSpline => {
                self.with_viscosity(CubicSpline::new(h), stage, a_fluid, &mut chunks)
            }
            KernelKind::WendlandC2 => {
                self.with_viscosity(WendlandC2::new(h), stage, a_fluid, &mut chunks)
            }
        }
        self.chunks = chunks;
    }

    /// Chooses the fluid's viscous model for the solid–fluid interactions.
    fn with_viscosity<K: Kernel>(
        &self,
        kernel: K,
        stage: &Stage<'_>,
        a_fluid: &[DVec2],
        chunks: &mut [SolidChunk],
    ) {
        let (s, h) = (stage.settings, kernel.h());
        match s.viscosity {
            Viscosity::LoShao { eta_over_h } => self.interact(
                kernel,
                LoShao::new(s.nu, eta_over_h, h),
                stage,
                a_fluid,
                chunks,
            ),
            Viscosity::Artificial { alpha } => self.interact(
                kernel,
                ArtificialViscosity::new(alpha, s.c0, h),
                stage,
                a_fluid,
                chunks,
            ),
        }
    }

    /// The solid–fluid interactions of every boundary particle, chunk by
    /// chunk in parallel; each chunk dispatches its body's force law once.
    fn interact<K: Kernel, V: ViscousTerm>(
        &self,
        kernel: K,
        visc: V,
        stage: &Stage<'_>,
        a_fluid: &[DVec2],
        chunks: &mut [SolidChunk],
    ) {
        let (beta, dx, g) = (self.settings.beta, stage.settings.dx, self.gravity);
        // One task per chunk: their work differs by orders of magnitude.
        chunks.par_iter_mut().with_max_len(1).for_each(|chunk| {
            let alpha = self.alphas[chunk.body];
            match self.bodies[chunk.body].force_law {
                ForceLaw::Unmodified => self.interact_chunk(
                    kernel,
                    visc,
                    Unmodified { alpha, beta, dx },
                    chunk,
                    stage,
                    a_fluid,
                ),
                ForceLaw::ModifiedAsPrinted { phi, acceleration }
                | ForceLaw::ModifiedRelative { phi, acceleration } => {
                    let law = Modified {
                        alpha,
                        phi,
                        beta,
                        dx,
                        body_force: g,
                        relative: matches!(
                            self.bodies[chunk.body].force_law,
                            ForceLaw::ModifiedRelative { .. }
                        ),
                    };
                    match acceleration {
                        Eq17Acceleration::Lagged => {
                            self.interact_chunk(kernel, visc, law, chunk, stage, a_fluid)
                        }
                        Eq17Acceleration::Consistent => self.interact_chunk(
                            kernel,
                            visc,
                            ModifiedConsistent(law),
                            chunk,
                            stage,
                            a_fluid,
                        ),
                    }
                }
                ForceLaw::Pressure => self.pressure_chunk(kernel, visc, chunk, stage),
            }
        });
    }

    /// The `Pressure` law for the wall particles of `chunk`: each one's
    /// pressure extrapolated from its fluid neighbours (Adami et al. 2012,
    /// Eq. 27), then its share of their Eq. 3 and Eq. 4 as a neighbour with
    /// that pressure, and the reaction on the wall.
    fn pressure_chunk<K: Kernel, V: ViscousTerm>(
        &self,
        kernel: K,
        visc: V,
        chunk: &mut SolidChunk,
        stage: &Stage<'_>,
    ) {
        let fluid = stage.particles;
        let s = stage.settings;
        let tait = Tait::new(s.rho0, s.c0, s.gamma);
        let p_bg = s.background_pressure;
        let sp = &self.particles;
        let accel = self.bodies[chunk.body].acceleration_field(stage.time);
        chunk.forces.clear();
        chunk.on_fluid.clear();
        chunk.inertia.clear();
        let range = chunk.range.clone();
        let listed = chunk
            .neighbours
            .refresh(stage, &sp.pos[range.clone()])
            .then_some(&chunk.neighbours);
        for (k, b) in range.clone().enumerate() {
            let (x_b, u_b) = (sp.pos[b], sp.vel[b]);
            // Eq. 27's g − a_w: a prescribed wall's translation (its
            // rotation, if any, left out), a floating body's last evaluation.
            let body_force = self.gravity - accel.at(x_b);
            let near = &mut chunk.scratch;
            near.clear();
            let p_b = extrapolated_pressure(
                &kernel,
                stage,
                (listed, k),
                x_b,
                body_force,
                |i, r_bi, r, _, dw| {
                    near.push((i as u32, r_bi, r, dw));
                },
            );
            let rho_b = tait.density(p_b);
            // The wall particle stands for its area dx·dx/β of water at ρ_b.
            let m_b = rho_b * sp.mass[b] / s.rho0;
            let p_rho2_b = (p_b + p_bg) / (rho_b * rho_b);
            let mut force = DVec2::ZERO;
            for &(i, r_bi, r, dw) in near.iter() {
                let i = i as usize;
                let (m_i, rho_i) = (fluid.mass[i], fluid.rho[i]);
                let grad_w = grad_w_ib(r_bi, r, dw);
                let p_rho2_i = (stage.pressure[i] + p_bg) / (rho_i * rho_i);
                let u_ib = fluid.vel[i] - u_b;
                let a_i = pressure_pair(m_b, p_rho2_i, p_rho2_b, 0.0, grad_w)
                    + visc.pair(&ViscousPair {
                        m_j: m_b,
                        rho_i,
                        rho_j: rho_b,
                        r_ij: -r_bi,
                        r2: r * r,
                        u_ij: u_ib,
                        grad_w,
                    });
                force -= m_i * a_i;
                chunk
                    .on_fluid
                    .push((i as u32, a_i, continuity_pair(m_b, u_ib, grad_w)));
            }
            chunk.forces.push(force);
        }
    }

    /// Each solid particle's share of its fluid neighbours' concentration
    /// gradient, `(m_b/ρ0) ∇_i W_ib` (Lind et al. 2012, Eq. 7, with the wall
    /// counted as the fluid it displaces).
    /// Each `Pressure` wall particle's share of its fluid neighbours'
    /// Shepard sums (Eq. 7–8): `(i, ρ_b V_b W_ib, V_b W_ib)`, with `ρ_b` the
    /// density of the pressure it extrapolates (Adami et al. 2012, Eq. 27)
    /// and `V_b = m_b/ρ0` the water it stands for. From the last stage's
    /// pressures, one list per chunk, in chunk order.
    fn wall_shepard_shares<K: Kernel>(
        &self,
        kernel: K,
        stage: &Stage<'_>,
    ) -> Vec<Vec<(u32, f64, f64)>> {
        let s = stage.settings;
        let tait = Tait::new(s.rho0, s.c0, s.gamma);
        let sp = &self.particles;
        self.chunks
            .par_iter()
            .with_max_len(1)
            .filter(|c| self.bodies[c.body].force_law == ForceLaw::Pressure)
            .map(|chunk| {
                let accel = self.bodies[chunk.body].acceleration_field(stage.time);
                let mut part = Vec::new();
                for b in chunk.range.clone() {
                    let first = part.len();
                    let body_force = self.gravity - accel.at(sp.pos[b]);
                    let p_b = extrapolated_pressure(
                        &kernel,
                        stage,
                        (None, 0),
                        sp.pos[b],
                        body_force,
                        |i, _, _, w, _| {
                            part.push((i as u32, w, 0.0));
                        },
                    );
                    let rho_b = tait.density(p_b);
                    let volume = sp.mass[b] / s.rho0;
                    for entry in &mut part[first..] {
                        let w = entry.1;
                        *entry = (entry.0, rho_b * volume * w, volume * w);
                    }
                }
                part
            })
            .collect()
    }

    fn solid_concentration<K: Kernel>(
        &self,
        kernel: K,
        stage: &Stage<'_>,
    ) -> Vec<Vec<(u32, DVec2)>> {
        let fluid = stage.particles;
        let support = kernel.support_radius();
        let rho0 = stage.settings.rho0;
        let sp = &self.particles;
        (0..sp.len())
            .into_par_iter()
            .with_min_len(64)
            .map(|b| {
                let volume = sp.mass[b] / rho0;
                let mut part = Vec::new();
                stage
                    .grid
                    .for_each_within(&fluid.pos, sp.pos[b], support, |i, r_bi, r| {
                        // ∇_i W_ib with r_ib = −r_bi.
                        part.push((i as u32, kernel.gradient(-r_bi, r) * volume));
                    });
                part
            })
            .collect()
    }

    /// Eq. 13's per-particle sums for the solid particles of `chunk`, into
    /// its buffers.
    fn interact_chunk<K: Kernel, V: ViscousTerm, L: BoundaryForce>(
        &self,
        kernel: K,
        visc: V,
        law: L,
        chunk: &mut SolidChunk,
        stage: &Stage<'_>,
        a_fluid: &[DVec2],
    ) {
        let fluid = stage.particles;
        let k1d = WendlandQuintic1D::new(self.settings.repulsion_h(stage.settings.dx, kernel.h()));
        let support = kernel.support_radius();
        let rho0 = stage.settings.rho0;
        let sp = &self.particles;
        let body = &self.bodies[chunk.body];
        // Only the relative form of Eq. 17 reads the solid's acceleration.
        let relative = matches!(body.force_law, ForceLaw::ModifiedRelative { .. });
        let accel = body.acceleration_field(stage.time);
        chunk.forces.clear();
        chunk.on_fluid.clear();
        chunk.inertia.clear();
        let range = chunk.range.clone();
        let SolidChunk {
            forces,
            on_fluid,
            inertia,
            neighbours,
            near,
            ..
        } = chunk;
        let listed = neighbours
            .refresh(stage, &sp.pos[range.clone()])
            .then_some(&*neighbours);
        let fields = FluidFields {
            mass: &fluid.mass,
            rho: &fluid.rho,
            vel: &fluid.vel,
            accel: a_fluid,
        };
        for (k, b) in range.clone().enumerate() {
            let (x_b, u_b, m_b) = (sp.pos[b], sp.vel[b], sp.mass[b]);
            near.clear();
            fluid_within(stage, listed, k, x_b, support, |i, r_bi, r| {
                near.push((i as u32, r_bi, r));
            });
            let mut force = DVec2::ZERO;
            if near.is_empty() {
                // Most of a tank's wall is dry: no pairs to take.
                forces.push(force);
                continue;
            }
            let law = if relative {
                law.at_solid(accel.at(x_b))
            } else {
                law
            };
            let reference = law.inertia_reference();
            let side = SolidSide {
                kernel,
                k1d,
                visc,
                law,
                rho0,
                m_b,
                u_b,
            };
            each_pair(&side, &fields, near, |i, s: PairShares| {
                force += s.on_solid;
                on_fluid.push((i, s.on_fluid, 0.0));
                if L::DEFERS_INERTIA {
                    inertia.push(InertialShare {
                        b: (b - range.start) as u32,
                        i,
                        q: s.q,
                        reference,
                    });
                }
            });
            forces.push(force);
        }
    }
}

impl Coupling for Bodies {
    fn ode_len(&self) -> usize {
        6 * self.bodies.iter().filter(|b| b.dof.is_dynamic()).count()
    }

    fn read_ode(&self, y: &mut [f64]) {
        for (body, y) in self
            .bodies
            .iter()
            .filter(|b| b.dof.is_dynamic())
            .zip(y.chunks_exact_mut(6))
        {
            let s = body.state;
            y.copy_from_slice(&[s.cog.x, s.cog.y, s.angle, s.vel.x, s.vel.y, s.omega]);
        }
    }

    fn write_ode(&mut self, t: f64, y: &[f64]) {
        for (body, y) in self
            .bodies
            .iter_mut()
            .filter(|b| b.dof.is_dynamic())
            .zip(y.chunks_exact(6))
        {
            body.state = BodyState {
                cog: DVec2::new(y[0], y[1]),
                angle: y[2],
                vel: DVec2::new(y[3], y[4]),
                omega: y[5],
            };
        }
        self.place_prescribed(t);
        self.place_particles();
    }

    fn stage_rates(
        &mut self,
        stage: &Stage<'_>,
        rates: &mut FluidRates,
        ode_rates: &mut [f64],
    ) -> Result<(), HookError> {
        // a_i for Eq. 17: the total acceleration at the previous evaluation,
        // or the fluid-only one at the very first.
        let a_fluid = if stage.previous_accel.len() == stage.particles.len() {
            stage.previous_accel
        } else {
            &rates.dvel
        };
        self.pair_sums(stage, a_fluid);
        let mut chunks = std::mem::take(&mut self.chunks);
        // Scatter to the fluid, add the consistent Eq. 17 terms where a law
        // defers them, and reduce per body, all in a fixed order (chunks are
        // in particle order), so the threads do not change the sums.
        let mut loads = std::mem::take(&mut self.loads);
        loads.clear();
        loads.resize(self.bodies.len(), (DVec2::ZERO, 0.0));
        for c in &chunks {
            for &(i, a, d) in &c.on_fluid {
                rates.dvel[i as usize] += a;
                rates.drho[i as usize] += d;
            }
        }
        if chunks.iter().any(|c| !c.inertia.is_empty()) {
            let solved = add_consistent_inertia(
                &mut chunks,
                &stage.particles.mass,
                self.gravity,
                &mut rates.dvel,
                &mut self.inertia_weights,
            );
            if let Err((i, s_i)) = solved {
                (self.chunks, self.loads) = (chunks, loads);
                return Err(singular_inertia(i, s_i, stage));
            }
        }
        for c in &chunks {
            let cog = self.bodies[c.body].state.cog;
            let (force, torque) = &mut loads[c.body];
            for (b, &f) in c.range.clone().zip(&c.forces) {
                *force += f;
                *torque += (self.particles.pos[b] - cog).perp_dot(f);
            }
        }
        self.chunks = chunks;
        let weights = stage.settings.integrator.load_weights();
        for (body, &(force, torque)) in self.bodies.iter_mut().zip(&loads) {
            body.record_stage_load(stage.index, weights, force, torque);
        }
        self.loads = loads;
        for (body, dy) in self
            .bodies
            .iter()
            .filter(|b| b.dof.is_dynamic())
            .zip(ode_rates.chunks_exact_mut(6))
        {
            let (accel, alpha) = body.accelerations(self.gravity);
            let s = body.state;
            dy.copy_from_slice(&[s.vel.x, s.vel.y, s.omega, accel.x, accel.y, alpha]);
        }
        for body in self.bodies.iter_mut().filter(|b| b.dof.is_dynamic()) {
            body.last_acceleration = body.accelerations(self.gravity);
        }
        Ok(())
    }

    fn add_concentration_gradient(&self, stage: &Stage<'_>, grad_c: &mut [DVec2]) {
        let h = stage.settings.h();
        let parts = match stage.settings.kernel {
            KernelKind::CubicSpline => self.solid_concentration(CubicSpline::new(h), stage),
            KernelKind::WendlandC2 => self.solid_concentration(WendlandC2::new(h), stage),
        };
        // Scattered in a fixed order, so the result does not depend on the threads.
        for part in &parts {
            for &(i, g) in part {
                grad_c[i as usize] += g;
            }
        }
    }

    fn add_shepard_sums(&self, stage: &Stage<'_>, sums: &mut [ShepardSum]) {
        if !self.settings.pressure_walls_in_filter {
            return;
        }
        let h = stage.settings.h();
        let parts = match stage.settings.kernel {
            KernelKind::CubicSpline => self.wall_shepard_shares(CubicSpline::new(h), stage),
            KernelKind::WendlandC2 => self.wall_shepard_shares(WendlandC2::new(h), stage),
        };
        // Scattered in a fixed order, so the result does not depend on the threads.
        for part in &parts {
            for &(i, mass_w, volume_w) in part {
                let sum = &mut sums[i as usize];
                sum.mass_w += mass_w;
                sum.volume_w += volume_w;
            }
        }
    }
}
