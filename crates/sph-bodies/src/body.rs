//! Rigid bodies and their degrees of freedom (Eq. 11–12).

use crate::ForceLaw;
use crate::restoring::Restoring;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::sync::Arc;

/// Position and velocity of a body's centre of gravity, and its rotation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BodyState {
    /// Centre of gravity, m.
    pub cog: DVec2,
    /// Rotation from the reference outline, rad (anticlockwise).
    pub angle: f64,
    /// Velocity of the centre of gravity, m/s.
    pub vel: DVec2,
    /// Angular velocity, rad/s.
    pub omega: f64,
}

/// A motion given as a function of time: the wave paddle, a forced oscillation.
pub trait Motion: Send + Sync + std::fmt::Debug {
    /// The body's state at time `t`; `cog0` is its initial centre of gravity.
    fn state(&self, t: f64, cog0: DVec2) -> BodyState;
}

/// `x(t) = x0 + A sin(ωt + φ)`: a translation along `amplitude`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidalMotion {
    /// Displacement amplitude vector, m.
    pub amplitude: DVec2,
    /// Period, s.
    pub period: f64,
    /// Phase, rad.
    pub phase: f64,
}

impl Motion for SinusoidalMotion {
    fn state(&self, t: f64, cog0: DVec2) -> BodyState {
        let w = 2.0 * std::f64::consts::PI / self.period;
        let arg = w * t + self.phase;
        BodyState {
            cog: cog0 + self.amplitude * (arg.sin() - self.phase.sin()),
            angle: 0.0,
            vel: self.amplitude * (w * arg.cos()),
            omega: 0.0,
        }
    }
}

/// A rigid body's acceleration at any of its points, `a_g + α × r − ω² r`
/// with `r = x − x_g` ([`RigidBody::acceleration_field`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelerationField {
    a_g: DVec2,
    alpha: f64,
    omega2: f64,
    cog: DVec2,
}

impl AccelerationField {
    /// The acceleration of the material point at `x`.
    #[inline]
    pub fn at(&self, x: DVec2) -> DVec2 {
        let arm = x - self.cog;
        self.a_g + self.alpha * arm.perp() - self.omega2 * arm
    }
}

/// A body's degrees of freedom.
#[derive(Debug, Clone)]
pub enum Dof {
    /// Does not move (walls, piles).
    Fixed,
    /// Does not move, but its surface slides at this velocity (a cavity's
    /// lid, a belt): the no-slip viscous term sees it.
    Sliding(DVec2),
    /// Moves as given; feels the fluid but is not pushed by it (a paddle).
    Prescribed(Arc<dyn Motion>),
    /// Vertical translation only (the wedge, the pile-supported breakwater).
    Heave,
    /// Rotation about a fixed axis through the centre of gravity (the barge).
    Roll,
    /// Surge, heave and pitch.
    Free,
}

impl Dof {
    /// Integrated with the fluid as ODE state.
    pub fn is_dynamic(&self) -> bool {
        matches!(self, Dof::Heave | Dof::Roll | Dof::Free)
    }

    /// Masks an acceleration and angular acceleration to the free directions.
    pub fn mask(&self, accel: DVec2, alpha: f64) -> (DVec2, f64) {
        match self {
            Dof::Fixed | Dof::Prescribed(_) | Dof::Sliding(_) => (DVec2::ZERO, 0.0),
            Dof::Heave => (DVec2::new(0.0, accel.y), 0.0),
            Dof::Roll => (DVec2::ZERO, alpha),
            Dof::Free => (accel, alpha),
        }
    }
}

/// A rigid body (or wall) made of boundary particles.
#[derive(Debug, Clone)]
pub struct RigidBody {
    /// Name, for probes and messages.
    pub name: String,
    /// Mass per metre of span, kg/m.
    pub mass: f64,
    /// Moment of inertia about the centre of gravity, kg m²/m.
    pub inertia: f64,
    /// Degrees of freedom.
    pub dof: Dof,
    /// Force law against the fluid.
    pub force_law: ForceLaw,
    /// Current state.
    pub state: BodyState,
    /// Initial centre of gravity (the reference of a prescribed motion).
    pub cog0: DVec2,
    /// Its boundary particles, as a range of the boundary arrays.
    pub particles: Range<usize>,
    /// Hydrodynamic force (Eq. 13) at the last evaluation (one stage).
    pub fluid_force: DVec2,
    /// Torque about the centre of gravity at the last evaluation.
    pub fluid_torque: f64,
    /// The force over the last complete step: the integrator's weighted mean
    /// of its stage forces, `(F1 + 2F2 + 2F3 + F4)/6` with RK4 and the
    /// second (midpoint) stage's with the symplectic integrator. This is
    /// the force that changed the body's momentum (and, reversed, the
    /// fluid's) in that step, so it is the one to report; a single stage's
    /// force can be biased.
    pub step_force: DVec2,
    /// The same weighted mean of the torque.
    pub step_torque: f64,
    /// The acceleration of the centre of gravity and the angular
    /// acceleration at the last evaluation (zero before the first), masked
    /// to the degrees of freedom: what the relative form of Eq. 17 and the
    /// `Pressure` law's extrapolation read as the body's acceleration.
    pub last_acceleration: (DVec2, f64),
    /// Springs and dampers on its degrees of freedom.
    pub restoring: Restoring,
    /// Where those springs hold the centre of gravity at rest.
    pub anchor: DVec2,
    stage_force: DVec2,
    stage_torque: f64,
}

impl RigidBody {
    /// The acceleration of a prescribed body's centre of gravity at `t`, by
    /// a central difference of its velocity; zero for fixed and sliding
    /// walls (and, as a wall, for bodies the fluid moves).
    pub fn wall_acceleration(&self, t: f64) -> DVec2 {
        match &self.dof {
            Dof::Prescribed(motion) => {
                let e = 1e-6;
                (motion.state(t + e, self.cog0).vel - motion.state(t - e, self.cog0).vel)
                    / (2.0 * e)
            }
            _ => DVec2::ZERO,
        }
    }
}

impl RigidBody {
    /// The acceleration field of the body's material points at time `t`
    /// ([`AccelerationField::at`]): a prescribed body's translation
    /// ([`RigidBody::wall_acceleration`], a central difference, so taken
    /// once for all its particles), zero for fixed and sliding walls, and
    /// for a body the fluid moves its last evaluation's `a_g + α × r − ω² r`.
    pub fn acceleration_field(&self, t: f64) -> AccelerationField {
        let (a_g, alpha, omega) = if self.dof.is_dynamic() {
            let (a_g, alpha) = self.last_acceleration;
            (a_g, alpha, self.state.omega)
        } else {
            (self.wall_acceleration(t), 0.0, 0.0)
        };
        AccelerationField {
            a_g,
            alpha,
            omega2: omega * omega,
            cog: self.state.cog,
        }
    }

    /// A body at rest in `state` owning `particles`, without springs
    /// ([`RigidBody::with_restoring`]).
    pub(crate) fn new(
        name: String,
        mass: f64,
        inertia: f64,
        dof: Dof,
        force_law: ForceLaw,
        state: BodyState,
        particles: Range<usize>,
    ) -> Self {
        Self {
            restoring: Restoring::default(),
            anchor: state.cog,
            name,
            mass,
            inertia,
            dof,
            force_law,
            cog0: state.cog,
            state,
            particles,
            fluid_force: DVec2::ZERO,
            fluid_torque: 0.0,
            step_force: DVec2::ZERO,
            step_torque: 0.0,
            last_acceleration: (DVec2::ZERO, 0.0),
            stage_force: DVec2::ZERO,
            stage_torque: 0.0,
        }
    }

    /// The body with `restoring`'s springs, anchored where it says or at
    /// the body's present centre of gravity.
    pub(crate) fn with_restoring(mut self, restoring: Restoring) -> Self {
        self.anchor = restoring.anchor.unwrap_or(self.state.cog);
        self.restoring = restoring;
        self
    }

    /// Records the force and torque of stage `stage` of a step whose
    /// stages weigh `weights` in its mean load
    /// ([`sph_fluid::IntegratorKind::load_weights`]).
    pub(crate) fn record_stage_load(
        &mut self,
        stage: usize,
        weights: &[f64],
        force: DVec2,
        torque: f64,
    ) {
        self.fluid_force = force;
        self.fluid_torque = torque;
        let last = weights.len() - 1;
        let w = weights[stage.min(last)];
        if stage == 0 {
            self.stage_force = DVec2::ZERO;
            self.stage_torque = 0.0;
        }
        self.stage_force += w * force;
        self.stage_torque += w * torque;
        if stage == last {
            self.step_force = self.stage_force;
            self.step_torque = self.stage_torque;
        }
    }

    /// The body's acceleration and angular acceleration, Eq. 11–12, from the
    /// fluid force and torque and its springs' and dampers' loads
    /// ([`Restoring::load`]), masked to its degrees of freedom.
    pub fn accelerations(&self, gravity: DVec2) -> (DVec2, f64) {
        let (spring_force, spring_moment) = self.restoring.load(&self.state, self.anchor);
        let accel = gravity + (self.fluid_force + spring_force) / self.mass;
        let alpha = if self.inertia > 0.0 {
            (self.fluid_torque + spring_moment) / self.inertia
        } else {
            0.0
        };
        self.dof.mask(accel, alpha)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The central difference gives `x'' = −ω² A sin(ωt + φ)` of a sinusoid
    /// (its truncation, ω² e²/6, and the rounding of the velocities over
    /// 2e = 2 µs are both below 1e-9 relative); a fixed wall does not
    /// accelerate.
    #[test]
    fn a_prescribed_wall_accelerates_as_its_motion_says() {
        let motion = SinusoidalMotion {
            amplitude: DVec2::new(0.03, 0.0),
            period: 1.2,
            phase: 0.3,
        };
        let body = |dof| {
            RigidBody::new(
                "paddle".into(),
                0.0,
                0.0,
                dof,
                ForceLaw::Pressure,
                BodyState {
                    cog: DVec2::new(0.0, 0.5),
                    angle: 0.0,
                    vel: DVec2::ZERO,
                    omega: 0.0,
                },
                0..0,
            )
        };
        let paddle = body(Dof::Prescribed(Arc::new(motion)));
        let w = std::f64::consts::TAU / motion.period;
        for t in [0.1, 0.7, 2.05] {
            let exact = -w * w * motion.amplitude.x * (w * t + motion.phase).sin();
            let got = paddle.wall_acceleration(t);
            assert_relative_eq!(got.x, exact, max_relative = 1e-6);
            assert_eq!(got.y, 0.0);
        }
        assert_eq!(body(Dof::Fixed).wall_acceleration(0.4), DVec2::ZERO);
    }
}
