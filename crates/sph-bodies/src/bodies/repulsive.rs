//! The paper's repulsive boundary particles (Eq. 13–18): each solid
//! particle's pair sums with its fluid neighbours under a
//! [`BoundaryForce`] law.

use super::Bodies;
use super::chunks::{SolidChunk, fluid_within};
use crate::ForceLaw;
use crate::force_law::BoundaryForce;
use crate::inertia::InertialShare;
use crate::solid_pair_terms::{FluidFields, PairShares, SolidSide, each_pair};
use glam::DVec2;
use sph_fluid::Stage;
use sph_fluid::kernels::{Kernel, WendlandQuintic1D};
use sph_fluid::viscosity::ViscousTerm;

impl Bodies {
    /// Eq. 13's per-particle sums for the solid particles of `chunk`, into
    /// its buffers.
    pub(super) fn interact_chunk<K: Kernel, V: ViscousTerm, L: BoundaryForce>(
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
