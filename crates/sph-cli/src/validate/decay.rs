//! Reading a free decay: the damped oscillation a body rings down with, and
//! the level it settles at.

use sph_waves::reflection::least_squares3;
use std::f64::consts::PI;

/// A damped oscillation `s(t) ≈ c + e^{−σt} (a cos ω_d t + b sin ω_d t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedFit {
    /// The damped angular frequency `ω_d`, rad/s.
    pub omega_d: f64,
    /// The decay rate `σ`, 1/s.
    pub sigma: f64,
    /// The level `c` it rings about.
    pub offset: f64,
    /// The initial amplitude `√(a² + b²)`.
    pub amplitude: f64,
}

impl DampedFit {
    /// The undamped natural period `2π/ω_n`, `ω_n = √(ω_d² + σ²)`: what the
    /// hydrostatic estimate (plus added inertia) predicts.
    pub fn natural_period(&self) -> f64 {
        2.0 * PI / self.omega_d.hypot(self.sigma)
    }

    /// The damping ratio `ζ = σ/ω_n`.
    pub fn damping_ratio(&self) -> f64 {
        self.sigma / self.omega_d.hypot(self.sigma)
    }
}

/// The least-squares damped oscillation of a record whose frequency is
/// within a factor 2.5 of `omega_guess`: a grid search over `(ω_d, σ)`,
/// each point a linear fit of `c, a, b`, then a finer grid about the best.
pub fn fit_damped(t: &[f64], s: &[f64], omega_guess: f64) -> Option<DampedFit> {
    let fit = |omega: f64, sigma: f64| {
        least_squares3(t, s, |ti| {
            let e = (-sigma * ti).exp();
            [e * (omega * ti).cos(), e * (omega * ti).sin(), 1.0]
        })
    };
    // The best (ω_d, σ, [a, b, c], residual) over a grid, starting from `best`.
    type Best = Option<(f64, f64, [f64; 3], f64)>;
    let search = |mut best: Best, omegas: Vec<f64>, sigmas: Vec<f64>| -> Best {
        for &w in &omegas {
            for &z in &sigmas {
                if let Some((x, res)) = fit(w, z)
                    && best.is_none_or(|b| res < b.3)
                {
                    best = Some((w, z, x, res));
                }
            }
        }
        best
    };
    let grid = |lo: f64, hi: f64, n: usize| -> Vec<f64> {
        (0..=n)
            .map(|k| lo + (hi - lo) * k as f64 / n as f64)
            .collect()
    };
    let (w_lo, w_hi, z_hi) = (0.4 * omega_guess, 2.5 * omega_guess, omega_guess);
    let (nw, nz) = (210, 50);
    let best = search(None, grid(w_lo, w_hi, nw), grid(0.0, z_hi, nz));
    let (w0, z0, _, _) = best?;
    let (dw, dz) = ((w_hi - w_lo) / nw as f64, z_hi / nz as f64);
    let best = search(
        best,
        grid(w0 - dw, w0 + dw, 40),
        grid((z0 - dz).max(0.0), z0 + dz, 40),
    );
    let (omega_d, sigma, x, _) = best?;
    Some(DampedFit {
        omega_d,
        sigma,
        offset: x[2],
        amplitude: x[0].hypot(x[1]),
    })
}

/// The mean of `s` over the last `window` seconds of the record.
pub fn tail_mean(t: &[f64], s: &[f64], window: f64) -> f64 {
    let t_end = t.last().copied().unwrap_or(0.0);
    let tail: Vec<f64> = t
        .iter()
        .zip(s)
        .filter(|&(&tk, sk)| tk >= t_end - window && sk.is_finite())
        .map(|(_, &sk)| sk)
        .collect();
    tail.iter().sum::<f64>() / tail.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_fit_reads_a_damped_oscillation() {
        // s = 0.3 + 0.01 e^{−0.8 t} sin(2π t / 0.7 + 0.4), sampled every 5 ms.
        let omega = 2.0 * PI / 0.7;
        let t: Vec<f64> = (0..600).map(|k| k as f64 * 0.005).collect();
        let s: Vec<f64> = t
            .iter()
            .map(|&t| 0.3 + 0.01 * (-0.8 * t).exp() * (omega * t + 0.4).sin())
            .collect();
        // A guess 30% off still finds it.
        let fit = fit_damped(&t, &s, 1.3 * omega).unwrap();
        assert_relative_eq!(fit.omega_d, omega, max_relative = 2e-3);
        assert_relative_eq!(fit.sigma, 0.8, max_relative = 2e-2);
        assert_relative_eq!(fit.offset, 0.3, max_relative = 1e-4);
        assert_relative_eq!(fit.amplitude, 0.01, max_relative = 2e-2);
        assert_relative_eq!(
            fit.natural_period(),
            2.0 * PI / (omega * omega + 0.64).sqrt(),
            max_relative = 2e-3
        );
    }

    #[test]
    fn tail_mean_averages_the_last_window() {
        let t = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(tail_mean(&t, &[9.0, 9.0, 1.0, 3.0], 1.0), 2.0);
    }
}
