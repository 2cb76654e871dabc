//! Flows with exact answers, set up as particles, for tests and validation.

mod elliptical_drop;
mod taylor_green;

pub use elliptical_drop::EllipticalDrop;
pub use taylor_green::TaylorGreen;

use glam::DVec2;

/// A `side × side` lattice filling `[0, side·dx)²`, points at cell centres.
pub fn square_lattice(side: usize, dx: f64) -> Vec<DVec2> {
    (0..side * side)
        .map(|k| DVec2::new((k % side) as f64 + 0.5, (k / side) as f64 + 0.5) * dx)
        .collect()
}

/// Square-lattice points at spacing `dx` with `|p| ≤ radius − dx/2`,
/// centred on the origin.
pub fn disc_lattice(radius: f64, dx: f64) -> Vec<DVec2> {
    let n = (radius / dx).ceil() as i64 + 1;
    let mut out = Vec::new();
    for j in -n..=n {
        for i in -n..=n {
            let p = DVec2::new(i as f64, j as f64) * dx;
            if p.length() <= radius - 0.5 * dx {
                out.push(p);
            }
        }
    }
    out
}

/// Least-squares slope of `y` against `x`.
pub fn fitted_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}
