//! The sponge layer of the paper's Eq. 19–21 (Delavari & Gharabaghi 2014,
//! after Yoon & Choi 2001).

use glam::DVec2;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sph_bodies::fluid::Particles;

/// Which edge of the domain a layer lines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// Its end is the smallest x of the layer.
    Left,
    /// Its end is the largest x.
    Right,
    /// Its end is the smallest y.
    Bottom,
    /// Its end is the largest y.
    Top,
}

/// How the per-step multiplier is applied.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SpongeModel {
    /// The paper's: velocities multiplied by `v(x)` after every step. The
    /// absorption per second then grows as the step shrinks.
    PerStep,
    /// `v(x)^(dt/reference_dt)` after a step `dt`: the same damping per second
    /// whatever the step, equal to `PerStep` when `dt = reference_dt`.
    TimeConsistent {
        /// The step at which the two models agree, s.
        reference_dt: f64,
    },
}

/// A sponge layer of width `x_s` against an edge of the domain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpongeLayer {
    /// Which edge.
    pub side: Side,
    /// The coordinate of the edge (the layer's end, x = 0 in Eq. 19), m.
    pub end: f64,
    /// Layer width `x_s`, m (the paper: about one wavelength).
    pub width: f64,
    /// The wavelength the layer is tuned for, m: `i_s = L/dx` particles.
    pub wavelength: f64,
    /// `a` of Eq. 19 (the paper: 2).
    #[serde(default = "default_a")]
    pub a: f64,
    /// `b` of Eq. 19; default `1 + r_s` with `r_s = r/i_s` (Eq. 21 without
    /// its garbled `exp(1/r_s)` term, see docs/waves.md).
    #[serde(default)]
    pub b: Option<f64>,
    /// `r` in `r_s = r/i_s` (Eq. 20; the paper's 10), when `b` is not given:
    /// the profile falls by a factor e over `1/r` of a wavelength, so a
    /// smaller `r` spreads the damping over more of the layer.
    #[serde(default)]
    pub r: Option<f64>,
    /// Per step (the paper's) or time-consistent.
    #[serde(default = "default_model")]
    pub model: SpongeModel,
}

fn default_a() -> f64 {
    2.0
}

fn default_model() -> SpongeModel {
    SpongeModel::PerStep
}

/// Eq. 19 for one layer at one particle spacing.
#[derive(Debug, Clone, Copy)]
struct Profile {
    b: f64,
    dx: f64,
    /// `b^(−x_s/Δx)`.
    inner: f64,
    /// `ln(a i_s)`.
    ln_a_is: f64,
}

impl Profile {
    /// `v(x)` of Eq. 19.
    fn multiplier(&self, x: f64) -> f64 {
        (-(self.b.powf(-x / self.dx) - self.inner) * self.ln_a_is).exp()
    }
}

impl SpongeLayer {
    /// `i_s`, particles along one wavelength.
    pub fn particles_per_wavelength(&self, dx: f64) -> f64 {
        self.wavelength / dx
    }

    /// `b`, the given one or `1 + r/i_s` (`r` = 10 unless given).
    pub fn b(&self, dx: f64) -> f64 {
        self.b
            .unwrap_or(1.0 + self.r.unwrap_or(10.0) / self.particles_per_wavelength(dx))
    }

    /// Distance from the layer's end, or `None` outside the layer.
    pub fn depth_into(&self, p: DVec2) -> Option<f64> {
        let x = match self.side {
            Side::Left => p.x - self.end,
            Side::Right => self.end - p.x,
            Side::Bottom => p.y - self.end,
            Side::Top => self.end - p.y,
        };
        (x < self.width).then_some(x.max(0.0))
    }

    /// The per-step velocity multiplier of Eq. 19 at distance `x` from the
    /// end: `v = exp[−(b^(−x/Δx) − b^(−x_s/Δx)) ln(a i_s)]`, 1 at the inner
    /// edge `x = x_s`, smallest at the end `x = 0`.
    pub fn multiplier(&self, x: f64, dx: f64) -> f64 {
        self.profile(dx).multiplier(x)
    }

    /// The parts of Eq. 19 that do not depend on `x`, computed once a pass.
    fn profile(&self, dx: f64) -> Profile {
        let b = self.b(dx);
        Profile {
            b,
            dx,
            inner: b.powf(-self.width / dx),
            ln_a_is: (self.a * self.particles_per_wavelength(dx)).ln(),
        }
    }

    /// Damps the velocities of the particles inside the layer after a step `dt`.
    pub fn apply(&self, particles: &mut Particles, dx: f64, dt: f64) {
        let exponent = match self.model {
            SpongeModel::PerStep => 1.0,
            SpongeModel::TimeConsistent { reference_dt } => dt / reference_dt,
        };
        let per_step = matches!(self.model, SpongeModel::PerStep);
        let profile = self.profile(dx);
        // In parallel: a layer is a pass over every particle after every step
        // (the wedge basin has three).
        particles
            .pos
            .par_iter()
            .zip(particles.vel.par_iter_mut())
            .with_min_len(4096)
            .for_each(|(p, u)| {
                if let Some(x) = self.depth_into(*p) {
                    let m = profile.multiplier(x);
                    // `powf(1.0)` is the identity; the call is not free.
                    *u *= if per_step { m } else { m.powf(exponent) };
                }
            });
    }

    /// Checks the numbers, naming the first bad field.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        for (name, v) in [
            ("width", self.width),
            ("wavelength", self.wavelength),
            ("a", self.a),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err((name, format!("must be finite and positive, got {v}")));
            }
        }
        if !self.end.is_finite() {
            return Err(("end", format!("must be finite, got {}", self.end)));
        }
        if let Some(b) = self.b
            && !(b.is_finite() && b > 1.0)
        {
            return Err(("b", format!("must be finite and above 1, got {b}")));
        }
        if let Some(r) = self.r
            && !(r.is_finite() && r > 0.0)
        {
            return Err(("r", format!("must be finite and positive, got {r}")));
        }
        if let SpongeModel::TimeConsistent { reference_dt } = self.model
            && !(reference_dt.is_finite() && reference_dt > 0.0)
        {
            return Err((
                "model.reference_dt",
                format!("must be finite and positive, got {reference_dt}"),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layer(model: SpongeModel) -> SpongeLayer {
        SpongeLayer {
            side: Side::Right,
            end: 10.0,
            width: 2.2,
            wavelength: 2.2,
            a: 2.0,
            b: None,
            r: None,
            model,
        }
    }

    #[test]
    fn multiplier_is_one_at_the_inner_edge_and_smallest_at_the_end() {
        let (s, dx) = (layer(SpongeModel::PerStep), 0.01);
        assert!((s.multiplier(s.width, dx) - 1.0).abs() < 1e-15);
        let at_end = s.multiplier(0.0, dx);
        // (a i_s)^−(1 − b^(−x_s/Δx)), with i_s = 220, b = 1 + 10/220.
        let b: f64 = 1.0 + 10.0 / 220.0;
        let expected = (2.0f64 * 220.0).powf(-(1.0 - b.powf(-220.0)));
        assert!((at_end - expected).abs() < 1e-12, "{at_end} vs {expected}");
        let mut prev = at_end;
        for n in 1..=220 {
            let v = s.multiplier(0.01 * n as f64, dx);
            assert!(
                v >= prev && v <= 1.0,
                "not monotone at x = {}",
                0.01 * n as f64
            );
            prev = v;
        }
        assert_eq!(
            s.depth_into(DVec2::new(7.0, 0.0)),
            None,
            "outside the layer"
        );
        assert_eq!(s.depth_into(DVec2::new(9.0, 0.0)), Some(1.0));
    }

    /// `r` sets `b = 1 + r/i_s`, and with it how far into the layer the
    /// damping reaches: the multiplier's exponent falls by e over `1/r` of
    /// a wavelength (to first order in `r/i_s`).
    #[test]
    fn r_spreads_the_profile_over_the_layer() {
        let dx = 0.01;
        let spread = SpongeLayer {
            r: Some(3.0),
            ..layer(SpongeModel::PerStep)
        };
        assert!((spread.b(dx) - (1.0 + 3.0 / 220.0)).abs() < 1e-15);
        let steep = layer(SpongeModel::PerStep);
        // Half-way into the layer the spread profile still damps, the
        // paper's r = 10 hardly does.
        let half = 0.5 * steep.width;
        let exponent = |s: &SpongeLayer| -s.multiplier(half, dx).ln();
        assert!(exponent(&spread) > 20.0 * exponent(&steep));
        assert!(spread.validate().is_ok());
        let bad = SpongeLayer {
            r: Some(0.0),
            ..spread
        };
        assert_eq!(bad.validate().unwrap_err().0, "r");
    }

    /// Two half steps of the time-consistent model damp exactly as one full
    /// step; the per-step model damps twice as much.
    #[test]
    fn time_consistent_model_does_not_depend_on_the_step() {
        let dx = 0.01;
        let make = || {
            Particles::uniform(
                vec![DVec2::new(9.5, 0.0)],
                vec![DVec2::new(1.0, 0.5)],
                1000.0,
                0.1,
            )
        };
        let tc = layer(SpongeModel::TimeConsistent { reference_dt: 1e-3 });
        let (mut once, mut twice) = (make(), make());
        tc.apply(&mut once, dx, 1e-3);
        tc.apply(&mut twice, dx, 5e-4);
        tc.apply(&mut twice, dx, 5e-4);
        assert!((once.vel[0] - twice.vel[0]).length() < 1e-14);
        let ps = layer(SpongeModel::PerStep);
        let (mut one, mut two) = (make(), make());
        ps.apply(&mut one, dx, 1e-3);
        ps.apply(&mut two, dx, 5e-4);
        ps.apply(&mut two, dx, 5e-4);
        assert!(
            two.vel[0].length() < one.vel[0].length(),
            "per-step damping grows as dt shrinks"
        );
    }
}
