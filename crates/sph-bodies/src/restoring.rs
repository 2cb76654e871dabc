//! Linear springs and dampers on a body's degrees of freedom: a test rig's
//! springs, a soft mooring that keeps a free hull from drifting off.
//!
//! Each acts on one degree of freedom of the centre of gravity, measured
//! from an anchor: sway on `x_g − x_a`, heave on `y_g − y_a`, roll on the
//! angle `θ` from the reference outline. So each adds `−k q − c q̇` to its
//! own equation of motion (Eq. 11–12) and the three stay uncoupled, as the
//! linear theory they are compared with assumes. A mooring line attached
//! away from the centre of gravity, which would couple sway and roll, is
//! not modelled.

use crate::BodyState;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A linear spring and dashpot on one degree of freedom, per metre of span.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringDamper {
    /// Stiffness: N/m per metre of span (sway, heave) or N m/rad per metre
    /// (roll).
    pub stiffness: f64,
    /// Damping: N s/m per metre of span (sway, heave) or N m s/rad per
    /// metre (roll).
    #[serde(default)]
    pub damping: f64,
}

impl SpringDamper {
    /// `−k q − c q̇`: the spring's and the dashpot's load at displacement
    /// `q` and rate `q_dot`.
    pub fn load(&self, q: f64, q_dot: f64) -> f64 {
        -self.stiffness * q - self.damping * q_dot
    }

    fn validate(&self, dof: &str) -> Result<(), String> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !ok(self.stiffness) || !ok(self.damping) {
            return Err(format!(
                "restoring.{dof}: stiffness and damping must be finite and not negative, got \
                 ({}, {})",
                self.stiffness, self.damping
            ));
        }
        Ok(())
    }
}

/// The springs and dampers on one body (all optional).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Restoring {
    /// Where the springs hold the centre of gravity at rest, m (default:
    /// its initial position).
    #[serde(default)]
    pub anchor: Option<DVec2>,
    /// On the horizontal displacement `x_g − x_a`.
    #[serde(default)]
    pub sway: Option<SpringDamper>,
    /// On the vertical displacement `y_g − y_a`.
    #[serde(default)]
    pub heave: Option<SpringDamper>,
    /// On the rotation `θ` from the reference outline.
    #[serde(default)]
    pub roll: Option<SpringDamper>,
}

impl Restoring {
    /// Whether it has any spring or damper.
    pub fn is_empty(&self) -> bool {
        self.sway.is_none() && self.heave.is_none() && self.roll.is_none()
    }

    /// The force on the centre of gravity and the moment about it, for a
    /// body in `state` whose springs rest at `anchor`.
    pub fn load(&self, state: &BodyState, anchor: DVec2) -> (DVec2, f64) {
        let d = state.cog - anchor;
        let on = |s: &Option<SpringDamper>, q: f64, q_dot: f64| s.map_or(0.0, |s| s.load(q, q_dot));
        (
            DVec2::new(
                on(&self.sway, d.x, state.vel.x),
                on(&self.heave, d.y, state.vel.y),
            ),
            on(&self.roll, state.angle, state.omega),
        )
    }

    /// Every stiffness and damping finite and not negative.
    pub fn validate(&self) -> Result<(), String> {
        for (dof, s) in [
            ("sway", self.sway),
            ("heave", self.heave),
            ("roll", self.roll),
        ] {
            if let Some(s) = s {
                s.validate(dof)?;
            }
        }
        if let Some(a) = self.anchor
            && !a.is_finite()
        {
            return Err(format!("restoring.anchor must be finite, got {a}"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_spring_acts_on_its_own_degree_of_freedom() {
        let r = Restoring {
            anchor: None,
            sway: Some(SpringDamper {
                stiffness: 10.0,
                damping: 1.0,
            }),
            heave: None,
            roll: Some(SpringDamper {
                stiffness: 3.0,
                damping: 0.5,
            }),
        };
        let state = BodyState {
            cog: DVec2::new(1.2, 0.7),
            angle: 0.1,
            vel: DVec2::new(0.3, -2.0),
            omega: 0.4,
        };
        let (f, m) = r.load(&state, DVec2::new(1.0, 0.5));
        assert_eq!(f.x, -10.0 * (1.2 - 1.0) - 1.0 * 0.3);
        assert_eq!(f.y, 0.0, "no heave spring");
        assert_eq!(m, -3.0 * 0.1 - 0.5 * 0.4);
        assert!(!r.is_empty() && Restoring::default().is_empty());
        let bad = Restoring {
            heave: Some(SpringDamper {
                stiffness: -1.0,
                damping: 0.0,
            }),
            ..r
        };
        assert!(bad.validate().unwrap_err().contains("restoring.heave"));
    }
}
