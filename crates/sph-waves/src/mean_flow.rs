//! Second-order mean quantities of a linear wave train: the mass it carries
//! and the long wave a first-order wave maker sends ahead with it.
//!
//! A piston moving as `(S/2) sin ωt` has no mean velocity, so it puts no
//! net volume into the flume, while the wave train it makes carries the
//! Stokes drift's volume flux `q` downstream. The difference leaves as a
//! long wave travelling at `√(gd)` whose Eulerian return current `−q/d`
//! cancels the drift; by the long-wave relation `u = η √(g/d)` it lowers
//! the mean level by `q/√(gd)` (the set-down of first-order generation,
//! e.g. Schäffer 1996). The flume's gauges see it; the fluid's volume does
//! not change.

/// The Stokes drift's volume flux per metre of crest of a linear wave of
/// height `H` and phase speed `C`: `q = E/(ρC) = g H²/(8C)`, m²/s.
/// (Equal to the depth integral of `a²ωk cosh 2k(z+d) / (2 sinh² kd)`.)
pub fn stokes_volume_flux(height: f64, celerity: f64, g: f64) -> f64 {
    g * height * height / (8.0 * celerity)
}

/// The mean-level change `−q/√(gd)` of the long wave that carries the
/// return current `−q/d` in depth `d`, m.
pub fn generation_set_down(flux: f64, depth: f64, g: f64) -> f64 {
    -flux / (g * depth).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dispersion::LinearWave;
    use approx::assert_relative_eq;

    /// The closed form against the depth integral of the Stokes drift
    /// profile (Simpson's rule, 2000 intervals: error far below 1e-9).
    #[test]
    fn flux_is_the_depth_integral_of_the_stokes_drift() {
        let (g, d, h) = (9.81, 0.9, 0.06);
        let w = LinearWave::new(1.2, d, g).unwrap();
        let a = h / 2.0;
        let drift = |z: f64| {
            a * a * w.omega * w.k * (2.0 * w.k * (z + d)).cosh() / (2.0 * (w.k * d).sinh().powi(2))
        };
        let n = 2000;
        let dz = d / n as f64;
        let integral: f64 = (0..=n)
            .map(|j| {
                let weight = if j == 0 || j == n {
                    1.0
                } else if j % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                weight * drift(-d + j as f64 * dz)
            })
            .sum::<f64>()
            * dz
            / 3.0;
        assert_relative_eq!(
            stokes_volume_flux(h, w.celerity, g),
            integral,
            max_relative = 1e-9
        );
    }

    /// The barge flume's wave (d = 0.9 m, T = 1.2 s, H = 0.06 m): q =
    /// 2.385e-3 m²/s and a set-down of 0.80 mm, by hand from C = 1.8507 m/s.
    #[test]
    fn set_down_of_the_barge_flume() {
        let g = 9.81;
        let w = LinearWave::new(1.2, 0.9, g).unwrap();
        let q = stokes_volume_flux(0.06, w.celerity, g);
        assert_relative_eq!(q, 9.81 * 0.0036 / (8.0 * 1.8507), max_relative = 1e-3);
        assert_relative_eq!(
            generation_set_down(q, 0.9, g),
            -0.000803,
            max_relative = 2e-3
        );
    }
}
