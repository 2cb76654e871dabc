//! The two-gauge reflection analysis of Goda & Suzuki (1976).

/// Incident and reflected amplitudes of a regular wave from two gauges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reflection {
    /// Incident amplitude a_I, m.
    pub incident: f64,
    /// Reflected amplitude a_R, m.
    pub reflected: f64,
}

impl Reflection {
    /// The reflection coefficient K_r = a_R/a_I.
    pub fn coefficient(&self) -> f64 {
        self.reflected / self.incident
    }
}

/// Goda & Suzuki (1976): with each gauge's record fitted as
/// `η_j(t) = A_j cos ωt + B_j sin ωt`, gauge 2 a distance `dl` downstream
/// of gauge 1 and wavenumber `k`,
///
/// ```text
/// a_I = √[(A2 − A1 cos kΔl − B1 sin kΔl)² + (B2 + A1 sin kΔl − B1 cos kΔl)²] / (2|sin kΔl|)
/// a_R = √[(A2 − A1 cos kΔl + B1 sin kΔl)² + (B2 − A1 sin kΔl − B1 cos kΔl)²] / (2|sin kΔl|)
/// ```
///
/// `None` when the gauges are a multiple of half a wavelength apart
/// (sin kΔl = 0), where the method cannot separate the waves; Goda & Suzuki
/// advise 0.05 < Δl/L < 0.45.
pub fn goda_suzuki(a1: f64, b1: f64, a2: f64, b2: f64, k: f64, dl: f64) -> Option<Reflection> {
    let (s, c) = (k * dl).sin_cos();
    if s.abs() < 1e-9 {
        return None;
    }
    let incident =
        ((a2 - a1 * c - b1 * s).powi(2) + (b2 + a1 * s - b1 * c).powi(2)).sqrt() / (2.0 * s.abs());
    let reflected =
        ((a2 - a1 * c + b1 * s).powi(2) + (b2 - a1 * s - b1 * c).powi(2)).sqrt() / (2.0 * s.abs());
    Some(Reflection {
        incident,
        reflected,
    })
}

/// The least-squares fit `η(t) ≈ A cos ωt + B sin ωt + C` of a record, over
/// whole samples: returns `(A, B)`.
pub fn harmonic_fit(t: &[f64], eta: &[f64], omega: f64) -> Option<(f64, f64)> {
    let (x, _) = least_squares3(t, eta, |ti| [(omega * ti).cos(), (omega * ti).sin(), 1.0])?;
    Some((x[0], x[1]))
}

/// The least-squares coefficients `x` of `y(t) ≈ Σ_k x_k f_k(t)` for three
/// basis functions `f(t) = [f_0, f_1, f_2]`, and the sum of squared
/// residuals. `None` for mismatched or too short records or a singular fit.
pub fn least_squares3(
    t: &[f64],
    y: &[f64],
    basis: impl Fn(f64) -> [f64; 3],
) -> Option<([f64; 3], f64)> {
    if t.len() != y.len() || t.len() < 3 {
        return None;
    }
    // Normal equations.
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for (&ti, &e) in t.iter().zip(y) {
        let f = basis(ti);
        for a in 0..3 {
            r[a] += f[a] * e;
            for b in 0..3 {
                m[a][b] += f[a] * f[b];
            }
        }
    }
    let x = solve3(m, r)?;
    let residual = t
        .iter()
        .zip(y)
        .map(|(&ti, &e)| {
            let f = basis(ti);
            (e - (x[0] * f[0] + x[1] * f[1] + x[2] * f[2])).powi(2)
        })
        .sum();
    Some((x, residual))
}

/// Solves a 3×3 system by Cramer's rule.
fn solve3(m: [[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    if d.abs() < 1e-300 {
        return None;
    }
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let mut a = m;
        for row in 0..3 {
            a[row][c] = r[row];
        }
        *o = det(a) / d;
    }
    Some(out)
}
