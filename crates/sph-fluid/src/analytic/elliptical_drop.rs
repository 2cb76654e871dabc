//! Monaghan's (1994) elliptical drop.

use super::disc_lattice;
use crate::{FluidError, FluidSettings, Particles, Solver};
use glam::DVec2;
use sph_kernels::GridBox;

/// A free circular drop of radius 1 m with velocity `(−A0 x, +A0 y)` and no
/// gravity (Monaghan 1994). It stays an ellipse with a linear velocity field
/// `u = (−A x, A y)`, with `ȧ = −A a`, `ḃ = A b` and
/// `Ȧ = A² (a² − b²)/(a² + b²)`, the last from requiring the free surface to
/// stay an isobar.
#[derive(Debug, Clone, Copy)]
pub struct EllipticalDrop {
    /// The initial strain rate `A0`, 1/s (100 in Monaghan 1994).
    pub a0: f64,
}

impl EllipticalDrop {
    /// The semi-axes `(a, b)` of the exact solution at `t`, by RK4 with
    /// 100 000 steps (far below the solver's error).
    pub fn exact_semi_axes(&self, t: f64) -> (f64, f64) {
        let f = |y: [f64; 3]| {
            let [a, b, big_a] = y;
            [
                -big_a * a,
                big_a * b,
                big_a * big_a * (a * a - b * b) / (a * a + b * b),
            ]
        };
        let add =
            |y: [f64; 3], k: [f64; 3], s: f64| [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]];
        let n = 100_000;
        let dt = t / n as f64;
        let mut y = [1.0, 1.0, self.a0];
        for _ in 0..n {
            let k1 = f(y);
            let k2 = f(add(y, k1, 0.5 * dt));
            let k3 = f(add(y, k2, 0.5 * dt));
            let k4 = f(add(y, k3, dt));
            for i in 0..3 {
                y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        (y[0], y[1])
    }

    /// Semi-axes of a uniformly filled ellipse from its second moments,
    /// `⟨x²⟩ = a²/4`, `⟨y²⟩ = b²/4`. Unlike the extreme particle positions
    /// this does not depend on how far the outermost particles sit inside
    /// the surface.
    pub fn moment_semi_axes(pos: &[DVec2]) -> (f64, f64) {
        let n = pos.len() as f64;
        let sx = pos.iter().map(|p| p.x * p.x).sum::<f64>() / n;
        let sy = pos.iter().map(|p| p.y * p.y).sum::<f64>() / n;
        (2.0 * sx.sqrt(), 2.0 * sy.sqrt())
    }

    /// A solver holding the drop at `t = 0` on a square lattice of spacing
    /// `settings.dx`, in a box of ±4 m (the drop reaches b ≈ 2 m at 8 ms).
    pub fn solver(&self, settings: FluidSettings) -> Result<Solver, FluidError> {
        let pos = disc_lattice(1.0, settings.dx);
        let vel = pos
            .iter()
            .map(|p| DVec2::new(-self.a0 * p.x, self.a0 * p.y))
            .collect();
        let particles = Particles::uniform(pos, vel, settings.rho0, settings.particle_mass());
        Solver::new(
            settings,
            GridBox::new(DVec2::splat(-4.0), DVec2::splat(4.0)),
            particles,
        )
    }

    /// Runs to `t_end`; returns the relative errors of the moment semi-axes
    /// (normalised by their initial values) against the exact solution, and
    /// the solver at the end.
    pub fn run(
        &self,
        settings: FluidSettings,
        t_end: f64,
    ) -> Result<((f64, f64), Solver), FluidError> {
        let mut solver = self.solver(settings)?;
        let (a_init, b_init) = Self::moment_semi_axes(&solver.particles().pos);
        while solver.clock().time < t_end {
            solver.step(&mut ())?;
        }
        let (a_exact, b_exact) = self.exact_semi_axes(solver.clock().time);
        let (a, b) = Self::moment_semi_axes(&solver.particles().pos);
        let errors = (
            (a / a_init - a_exact).abs() / a_exact,
            (b / b_init - b_exact).abs() / b_exact,
        );
        Ok((errors, solver))
    }
}
