//! Ready-made set-ups with known answers (still water, dam break), shared by
//! the tests, the validation runs and the examples.

use crate::{Bodies, BodyError, BodySpec, BoundarySettings, ForceLaw, Shape, lattice_in_box};
use glam::DVec2;
use sph_fluid::kernels::GridBox;
use sph_fluid::{FluidError, FluidSettings, PairLoop, Particles, Solver, Tait};
use thiserror::Error;

/// Either layer's error, for set-ups that build both.
#[derive(Debug, Error)]
pub enum SceneError {
    /// Building walls or bodies failed.
    #[error(transparent)]
    Body(#[from] BodyError),
    /// The fluid failed.
    #[error(transparent)]
    Fluid(#[from] FluidError),
}

/// Fluid particles filling `[min, max]` on a lattice of spacing `settings.dx`,
/// with densities in hydrostatic balance below a free surface at `max.y`
/// (Eq. 9 inverted) under gravity of magnitude `g`.
pub fn hydrostatic_block(settings: &FluidSettings, min: DVec2, max: DVec2, g: f64) -> Particles {
    let pos = lattice_in_box(min, max, settings.dx);
    let n = pos.len();
    let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);
    let mut p = Particles::uniform(
        pos,
        vec![DVec2::ZERO; n],
        settings.rho0,
        settings.particle_mass(),
    );
    for (rho, x) in p.rho.iter_mut().zip(&p.pos) {
        *rho = eos.density(settings.rho0 * g * (max.y - x.y));
    }
    p
}

/// An open-topped tank: left wall, floor and right wall as one fixed body.
pub fn open_tank(width: f64, height: f64, law: ForceLaw) -> BodySpec {
    let shape = Shape::Polyline {
        points: vec![
            DVec2::new(0.0, height),
            DVec2::ZERO,
            DVec2::new(width, 0.0),
            DVec2::new(width, height),
        ],
    };
    BodySpec::wall("tank", shape, law)
}

/// The dam break of Martin & Moyce (1952): a column `a` wide and `2a` high
/// against the left wall of a tank `5.5 a` long, released at `t = 0`.
#[derive(Debug, Clone, Copy)]
pub struct DamBreak {
    /// Column width `a`, m.
    pub a: f64,
    /// Particles across the column, `a/dx`.
    pub resolution: usize,
    /// Force law of the tank.
    pub law: ForceLaw,
    /// How the fluid's pair terms are summed. The two loops give the same
    /// sums but for rounding. `EachPairOnce` is the gather when the
    /// particles make fewer than four blocks of 256 (`rates_pair_once.rs`),
    /// as at `a/dx = 20` (800 particles).
    pub pair_loop: PairLoop,
}

/// The surge front and the extent of the fluid over a dam-break run.
#[derive(Debug, Clone, Default)]
pub struct DamBreakResult {
    /// `(T, Z)` with `T = t √(2g/a)` and `Z = x_front/a`, every step.
    pub front: Vec<(f64, f64)>,
    /// Smallest x and y any fluid particle reached.
    pub min: DVec2,
    /// Largest x any fluid particle reached.
    pub max_x: f64,
    /// Steps taken.
    pub steps: u64,
}

impl DamBreak {
    /// Tank length in units of `a`.
    pub const LENGTH: f64 = 5.5;

    /// Runs until `T = t_end_scaled`. The fluid fills
    /// `[dx/2, a + dx/2] × [dx/2, 2a + dx/2]`: the walls as the fluid sees
    /// them sit half a spacing inside their lines, so the front is measured
    /// from `x = dx/2`.
    pub fn run(&self, t_end_scaled: f64) -> Result<DamBreakResult, SceneError> {
        let (a, g) = (self.a, 9.81);
        let dx = a / self.resolution as f64;
        let edge = 0.5 * dx;
        let length = Self::LENGTH * a;
        let settings = FluidSettings {
            dx,
            c0: 10.0 * (2.0 * g * 2.0 * a).sqrt(),
            pair_loop: self.pair_loop,
            ..FluidSettings::default()
        };
        let particles = hydrostatic_block(
            &settings,
            DVec2::splat(edge),
            DVec2::new(a + edge, 2.0 * a + edge),
            g,
        );
        let mut bodies = Bodies::new(
            BoundarySettings::for_depth(2.0 * a, g),
            &settings,
            vec![open_tank(length, 3.0 * a, self.law)],
        )?;
        let bbox = GridBox::new(DVec2::splat(-a), DVec2::new(length + a, 4.0 * a));
        let mut solver = Solver::new(settings, bbox, particles)?;
        let t_scale = (2.0 * g / a).sqrt();
        let mut out = DamBreakResult {
            front: vec![(0.0, 1.0)],
            min: DVec2::splat(f64::INFINITY),
            max_x: f64::NEG_INFINITY,
            steps: 0,
        };
        while solver.clock().time * t_scale < t_end_scaled {
            solver.step(&mut bodies)?;
            let pos = &solver.particles().pos;
            let x_front = pos.iter().map(|p| p.x).fold(f64::MIN, f64::max);
            for p in pos {
                out.min = out.min.min(*p);
                out.max_x = out.max_x.max(p.x);
            }
            out.front.push((
                solver.clock().time * t_scale,
                (x_front + 0.5 * dx - edge) / a,
            ));
        }
        out.steps = solver.clock().step;
        Ok(out)
    }
}

impl DamBreakResult {
    /// `(Z(T) − Z_ref) / Z_ref` at each `(T, Z_ref)` of `reference`, and
    /// the mean of their magnitudes (0 for no points).
    pub fn front_errors(&self, reference: &[(f64, f64)]) -> (Vec<f64>, f64) {
        let errors: Vec<f64> = reference
            .iter()
            .map(|&(t, z)| (self.front_at(t) - z) / z)
            .collect();
        let mean = errors.iter().map(|e| e.abs()).sum::<f64>() / errors.len().max(1) as f64;
        (errors, mean)
    }

    /// `Z` at `T`, interpolated linearly between steps.
    pub fn front_at(&self, t: f64) -> f64 {
        let s = &self.front;
        if s.len() < 2 {
            return s.last().map_or(1.0, |p| p.1);
        }
        let k = s.partition_point(|&(tt, _)| tt < t).clamp(1, s.len() - 1);
        let ((t0, z0), (t1, z1)) = (s[k - 1], s[k]);
        z0 + (z1 - z0) * (t - t0) / (t1 - t0)
    }
}
