//! The piston wave maker: a vertical wall of boundary particles driven by a
//! prescribed motion.

use crate::dispersion::{LinearWave, piston_height_over_stroke};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use sph_bodies::{BodyState, Motion};
use std::f64::consts::PI;

/// What the paddle is asked to make.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum PaddleStroke {
    /// A target wave: height H (m) and period T (s) in the flume's depth d
    /// (m); the stroke is `gain` times the Biésel transfer function's.
    Target {
        /// Wave height, m.
        height: f64,
        /// Period, s.
        period: f64,
        /// Still-water depth, m.
        depth: f64,
        /// The empty flume's calibration: the stroke's factor over Biésel's,
        /// target height over the height the uncalibrated paddle delivers
        /// where it is wanted, as a laboratory calibrates its wave maker
        /// (docs/waves.md, "Calibrating the paddle"). 1 when left out. It
        /// belongs to one period, depth and spacing.
        #[serde(default = "unit_gain")]
        gain: f64,
    },
    /// An explicit full stroke S (m) at period T (s).
    Explicit {
        /// Full stroke (peak to peak), m.
        stroke: f64,
        /// Period, s.
        period: f64,
    },
}

fn unit_gain() -> f64 {
    1.0
}

/// A piston paddle moving as `X(t) = r(t) (S/2) sin(ωt)`, where the ramp
/// `r(t) = ½(1 − cos(π t/t_r))` for `t < t_r` (then 1) starts it smoothly
/// over `ramp_periods` periods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistonPaddle {
    /// Full stroke S, m.
    pub stroke: f64,
    /// Angular frequency ω, rad/s.
    pub omega: f64,
    /// Ramp duration t_r, s.
    pub ramp: f64,
}

impl PistonPaddle {
    /// The paddle for a requested stroke, ramped over `ramp_periods` periods.
    /// `None` for unusable numbers.
    pub fn new(request: PaddleStroke, ramp_periods: f64, g: f64) -> Option<Self> {
        let (stroke, period) = match request {
            PaddleStroke::Target {
                height,
                period,
                depth,
                gain,
            } => {
                let wave = LinearWave::new(period, depth, g)?;
                if !(gain > 0.0 && gain.is_finite()) {
                    return None;
                }
                (
                    gain * height / piston_height_over_stroke(wave.k * depth),
                    period,
                )
            }
            PaddleStroke::Explicit { stroke, period } => (stroke, period),
        };
        (stroke.is_finite() && period > 0.0 && ramp_periods >= 0.0).then_some(Self {
            stroke,
            omega: 2.0 * PI / period,
            ramp: ramp_periods * period,
        })
    }

    /// Displacement and velocity of the paddle at `t`.
    pub fn displacement_velocity(&self, t: f64) -> (f64, f64) {
        let a = 0.5 * self.stroke;
        let (s, c) = (self.omega * t).sin_cos();
        let (r, dr) = if t < self.ramp && self.ramp > 0.0 {
            let phase = PI * t / self.ramp;
            (
                0.5 * (1.0 - phase.cos()),
                0.5 * PI / self.ramp * phase.sin(),
            )
        } else {
            (1.0, 0.0)
        };
        (r * a * s, dr * a * s + r * a * self.omega * c)
    }
}

impl Motion for PistonPaddle {
    fn state(&self, t: f64, cog0: DVec2) -> BodyState {
        let (x, u) = self.displacement_velocity(t.max(0.0));
        BodyState {
            cog: cog0 + DVec2::new(x, 0.0),
            angle: 0.0,
            vel: DVec2::new(u, 0.0),
            omega: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn target(gain: f64) -> PaddleStroke {
        PaddleStroke::Target {
            height: 0.0462,
            period: 0.8,
            depth: 0.3,
            gain,
        }
    }

    /// The calibration multiplies Biésel's stroke, and nothing else moves.
    #[test]
    fn the_gain_scales_the_biesel_stroke() {
        let plain = PistonPaddle::new(target(1.0), 2.0, 9.81).unwrap();
        let calibrated = PistonPaddle::new(target(1.065), 2.0, 9.81).unwrap();
        approx::assert_relative_eq!(
            calibrated.stroke,
            1.065 * plain.stroke,
            max_relative = 1e-14
        );
        assert_eq!(calibrated.omega, plain.omega);
        assert_eq!(calibrated.ramp, plain.ramp);
    }

    #[test]
    fn a_gain_that_is_not_positive_is_refused() {
        for g in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(
                PistonPaddle::new(target(g), 2.0, 9.81).is_none(),
                "gain {g}"
            );
        }
    }
}
