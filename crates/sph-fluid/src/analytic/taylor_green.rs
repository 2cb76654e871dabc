//! The Taylor–Green vortex in a periodic unit box.

use super::{fitted_slope, square_lattice};
use crate::{FluidError, FluidSettings, Particles, Solver, Tait};
use glam::DVec2;
use sph_kernels::GridBox;
use std::f64::consts::PI;

/// The Taylor–Green vortex `u = −U cos(kx) sin(ky)`, `v = U sin(kx) cos(ky)`,
/// `k = 2π`, in the periodic unit box; an exact Navier–Stokes solution whose
/// kinetic energy decays as `exp(−16π²νt)`.
#[derive(Debug, Clone, Copy)]
pub struct TaylorGreen {
    /// Velocity scale `U`, m/s.
    pub u: f64,
    /// Particles along each side.
    pub side: usize,
}

impl TaylorGreen {
    /// The exact kinetic-energy decay rate `16π²ν` (for `KE ∝ exp(−rate t)`).
    pub fn exact_decay_rate(nu: f64) -> f64 {
        16.0 * PI * PI * nu
    }

    /// A solver holding the vortex at `t = 0`, with the exact pressure field
    /// `p = −ρU²/4 (cos 2kx + cos 2ky)` turned into densities by Eq. 9 and
    /// masses `ρ_i dx²`. `settings.dx` is set to `1/side`.
    pub fn solver(&self, mut settings: FluidSettings) -> Result<Solver, FluidError> {
        let dx = 1.0 / self.side as f64;
        settings.dx = dx;
        let k = 2.0 * PI;
        let pos = square_lattice(self.side, dx);
        let vel = pos
            .iter()
            .map(|p| {
                self.u
                    * DVec2::new(
                        -(k * p.x).cos() * (k * p.y).sin(),
                        (k * p.x).sin() * (k * p.y).cos(),
                    )
            })
            .collect();
        let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
        let mut particles = Particles::uniform(pos, vel, settings.rho0, 0.0);
        for ((rho, m), p) in particles
            .rho
            .iter_mut()
            .zip(particles.mass.iter_mut())
            .zip(&particles.pos)
        {
            let pressure = -0.25
                * settings.rho0
                * self.u
                * self.u
                * ((2.0 * k * p.x).cos() + (2.0 * k * p.y).cos());
            *rho = eos.density(pressure);
            *m = *rho * dx * dx;
        }
        let bbox = GridBox::new(DVec2::ZERO, DVec2::ONE).with_periodic(true, true);
        Solver::new(settings, bbox, particles)
    }

    /// Runs to `t_end` and returns the decay rate fitted to `ln KE(t)`,
    /// sampled every `t_end/20`, and the number of steps.
    pub fn measured_decay_rate(
        &self,
        settings: FluidSettings,
        t_end: f64,
    ) -> Result<(f64, u64), FluidError> {
        let mut solver = self.solver(settings)?;
        let (mut ts, mut log_ke) = (vec![0.0], vec![solver.particles().kinetic_energy().ln()]);
        let interval = t_end / 20.0;
        let mut next = interval;
        while solver.clock().time < t_end {
            solver.step(&mut ())?;
            if solver.clock().time >= next {
                ts.push(solver.clock().time);
                log_ke.push(solver.particles().kinetic_energy().ln());
                next += interval;
            }
        }
        Ok((-fitted_slope(&ts, &log_ke), solver.clock().step))
    }
}
