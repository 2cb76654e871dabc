//! [`Bodies`] as the fluid's [`Coupling`]: the rigid-body ODEs of
//! Eq. 11–12 in the fluid's stages, the loads of Eq. 13 reduced per body,
//! and the walls' shares of the shifting and the Shepard filter.

use super::Bodies;
use crate::BodyState;
use crate::inertia::{add_consistent_inertia, singular_inertia};
use glam::DVec2;
use rayon::prelude::*;
use sph_fluid::kernels::{CubicSpline, Kernel, KernelKind, WendlandC2};
use sph_fluid::shepard::ShepardSum;
use sph_fluid::{Coupling, FluidRates, HookError, Stage};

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

impl Bodies {
    /// Each solid particle's share of its fluid neighbours' concentration
    /// gradient, `(m_b/ρ0) ∇_i W_ib` (Lind et al. 2012, Eq. 7, with the wall
    /// counted as the fluid it displaces).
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
}
