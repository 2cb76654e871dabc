//! Linear wave theory: the dispersion relation and what follows from it.

use std::f64::consts::PI;

/// The wavenumber `k` of a linear wave of angular frequency `ω` in depth `d`:
/// the root of the dispersion relation `ω² = g k tanh(kd)`, by Newton
/// iteration from Fenton's explicit approximation (converges to machine
/// precision in a few steps). `None` for non-positive or non-finite input.
pub fn wavenumber(omega: f64, depth: f64, g: f64) -> Option<f64> {
    if !(omega.is_finite()
        && depth.is_finite()
        && g.is_finite()
        && omega > 0.0
        && depth > 0.0
        && g > 0.0)
    {
        return None;
    }
    let k0 = omega * omega / g; // deep water
    // Fenton & McKee (1990): kd ≈ k0 d coth((k0 d)^(3/4))^(2/3).
    let x = k0 * depth;
    let mut k = k0 / x.powf(0.75).tanh().powf(1.5);
    for _ in 0..50 {
        let t = (k * depth).tanh();
        let f = g * k * t - omega * omega;
        let df = g * t + g * k * depth * (1.0 - t * t);
        let step = f / df;
        k -= step;
        if step.abs() <= 1e-15 * k {
            break;
        }
    }
    Some(k)
}

/// The properties of a linear wave of period `T` in depth `d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearWave {
    /// Angular frequency ω = 2π/T, rad/s.
    pub omega: f64,
    /// Wavenumber k, rad/m.
    pub k: f64,
    /// Wavelength L = 2π/k, m.
    pub length: f64,
    /// Phase speed C = ω/k, m/s.
    pub celerity: f64,
    /// Group velocity Cg = n C with n = ½(1 + 2kd/sinh 2kd), m/s.
    pub group_velocity: f64,
}

impl LinearWave {
    /// The wave of period `period` in `depth` under gravity `g`.
    pub fn new(period: f64, depth: f64, g: f64) -> Option<Self> {
        let omega = 2.0 * PI / period;
        let k = wavenumber(omega, depth, g)?;
        let kd2 = 2.0 * k * depth;
        let n = 0.5 * (1.0 + kd2 / kd2.sinh());
        Some(Self {
            omega,
            k,
            length: 2.0 * PI / k,
            celerity: omega / k,
            group_velocity: n * omega / k,
        })
    }
}

/// The piston wave maker's height-to-stroke ratio (Biésel 1951):
/// `H/S = 2(cosh 2kd − 1)/(sinh 2kd + 2kd)`.
pub fn piston_height_over_stroke(kd: f64) -> f64 {
    let x = 2.0 * kd;
    2.0 * (x.cosh() - 1.0) / (x.sinh() + x)
}
