//! Walls that carry the fluid's pressure (Adami et al. 2012; not the
//! paper's): the pressure each wall particle extrapolates from the water,
//! its share of the fluid's Eq. 3 and Eq. 4 (the fluid pair sum's one
//! assembly, [`fluid_pair`], with the wall particle as the neighbour), and
//! its share of the Shepard filter's sums.

use super::Bodies;
use super::chunks::{SolidChunk, fluid_within};
use crate::ForceLaw;
use crate::solid_neighbours::SolidNeighbours;
use crate::solid_pair_terms::grad_w_ib_lanes;
use crate::wall_pressure::PressureSums;
use glam::DVec2;
use rayon::prelude::*;
use sph_fluid::fluid_pair::{ArtificialTerm, PairGeometry, PairParticle, fluid_pair};
use sph_fluid::kernels::Kernel;
use sph_fluid::viscosity::ViscousTerm;
use sph_fluid::{Stage, Tait};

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

impl Bodies {
    /// The `Pressure` law for the wall particles of `chunk`: each one's
    /// pressure extrapolated from its fluid neighbours (Adami et al. 2012,
    /// Eq. 27), then its share of their Eq. 3 and Eq. 4 as a neighbour with
    /// that pressure, and the reaction on the wall.
    pub(super) fn pressure_chunk<K: Kernel, V: ViscousTerm>(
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
        // Walls take no artificial pressure and no δ-SPH term.
        let no_artificial = ArtificialTerm::off(0.0);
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
                |i, r_bi, r, w, dw| {
                    near.push((i as u32, r_bi, r, w, dw));
                },
            );
            let rho_b = tait.density(p_b);
            // The wall particle stands for its area dx·dx/β of water at ρ_b.
            let m_b = rho_b * sp.mass[b] / s.rho0;
            let p_rho2_b = (p_b + p_bg) / (rho_b * rho_b);
            // The wall particle as the fluid pair sum's neighbour `b`.
            let wall = PairParticle {
                x: x_b.x,
                y: x_b.y,
                vx: u_b.x,
                vy: u_b.y,
                rho: rho_b,
                mass: m_b,
                p_rho2: p_rho2_b,
                r_art: 0.0,
            };
            let mut force = DVec2::ZERO;
            for &(i, r_bi, r, w, dw) in near.iter() {
                let i = i as usize;
                let (m_i, rho_i) = (fluid.mass[i], fluid.rho[i]);
                let water = PairParticle {
                    x: fluid.pos[i].x,
                    y: fluid.pos[i].y,
                    vx: fluid.vel[i].x,
                    vy: fluid.vel[i].y,
                    rho: rho_i,
                    mass: m_i,
                    p_rho2: (stage.pressure[i] + p_bg) / (rho_i * rho_i),
                    r_art: 0.0,
                };
                let grad_w = grad_w_ib(r_bi, r, dw);
                let r2 = r * r;
                let geometry = PairGeometry {
                    r2,
                    w,
                    gx: grad_w.x,
                    gy: grad_w.y,
                    inv_d: 1.0 / visc.denominator(rho_i, rho_b, r2),
                };
                let rates = fluid_pair(
                    &visc,
                    &water,
                    &wall,
                    (-r_bi.x, -r_bi.y),
                    &geometry,
                    &no_artificial,
                    None,
                );
                let a_i = DVec2::new(rates.ax, rates.ay);
                force -= m_i * a_i;
                chunk.on_fluid.push((i as u32, a_i, rates.continuity));
            }
            chunk.forces.push(force);
        }
    }

    /// Each `Pressure` wall particle's share of its fluid neighbours'
    /// Shepard sums (Eq. 7–8): `(i, ρ_b V_b W_ib, V_b W_ib)`, with `ρ_b` the
    /// density of the pressure it extrapolates (Adami et al. 2012, Eq. 27)
    /// and `V_b = m_b/ρ0` the water it stands for. From the last stage's
    /// pressures, one list per chunk, in chunk order.
    pub(super) fn wall_shepard_shares<K: Kernel>(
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
}
