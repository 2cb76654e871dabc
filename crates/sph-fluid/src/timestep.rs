//! The time-step limits.

use crate::TimeStepLimits;
use serde::Serialize;

/// The three limits and the step taken.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimeStep {
    /// The step used.
    pub dt: f64,
    /// Acoustic limit `cfl · h/(c0 + |u|max)`.
    pub acoustic: f64,
    /// Force limit `force · √(h/|a|max)`.
    pub force: f64,
    /// Viscous limit `viscous · h²/ν`.
    pub viscous: f64,
}

/// The stable step for smoothing length `h`, sound speed `c0`, the largest
/// speed and acceleration, and viscosity `ν` (Monaghan 1992; Morris et al.
/// 1997). An extra limit from the coupling (for example a boundary force's
/// stiffness) is folded in with `external`.
pub fn stable_time_step(
    limits: &TimeStepLimits,
    h: f64,
    c0: f64,
    max_speed: f64,
    max_accel: f64,
    nu: f64,
    external: f64,
) -> TimeStep {
    let acoustic = limits.cfl * h / (c0 + max_speed);
    let force = if max_accel > 0.0 {
        limits.force * (h / max_accel).sqrt()
    } else {
        f64::INFINITY
    };
    let viscous = if nu > 0.0 {
        limits.viscous * h * h / nu
    } else {
        f64::INFINITY
    };
    let dt = limits
        .fixed
        .unwrap_or(acoustic.min(force).min(viscous).min(external));
    TimeStep {
        dt,
        acoustic,
        force,
        viscous,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smallest_limit_wins() {
        let limits = TimeStepLimits::default();
        let ts = stable_time_step(&limits, 0.01, 20.0, 0.0, 0.0, 1e-6, f64::INFINITY);
        assert_eq!(ts.dt, 0.25 * 0.01 / 20.0);
        let ts = stable_time_step(&limits, 0.01, 20.0, 0.0, 1.0e6, 1e-6, f64::INFINITY);
        assert_eq!(ts.dt, 0.25 * (0.01f64 / 1.0e6).sqrt());
        let ts = stable_time_step(&limits, 0.01, 20.0, 0.0, 0.0, 1.0, f64::INFINITY);
        assert_eq!(ts.dt, 0.125 * 1e-4);
        let fixed = TimeStepLimits {
            fixed: Some(1e-5),
            ..limits
        };
        assert_eq!(
            stable_time_step(&fixed, 0.01, 20.0, 0.0, 0.0, 1e-6, 1e-9).dt,
            1e-5
        );
    }
}
