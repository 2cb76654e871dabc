//! Monaghan's (2000) artificial pressure, the `R_ij f_ij^n` term of Eq. 4.

use crate::ArtificialPressure;

/// `R_i` of Monaghan (2000): `ε |p_i|/ρ_i²`, with `ε = eps_negative` when
/// `p_i < 0` and `eps_positive` otherwise. `R_ij = R_i + R_j`.
#[inline]
pub fn artificial_pressure_coefficient(p: f64, rho: f64, ap: &ArtificialPressure) -> f64 {
    if !ap.enabled {
        return 0.0;
    }
    let eps = if p < 0.0 {
        ap.eps_negative
    } else {
        ap.eps_positive
    };
    eps * p.abs() / (rho * rho)
}

/// `f_ij^n` with `f_ij = W(r_ij)/W(dx)`.
#[inline]
pub fn artificial_pressure_factor(w_r: f64, inv_w_dx: f64, n: i32) -> f64 {
    (w_r * inv_w_dx).powi(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficient_follows_the_sign_of_pressure() {
        let ap = ArtificialPressure::default();
        assert_eq!(
            artificial_pressure_coefficient(-1000.0, 1000.0, &ap),
            0.2 * 1e-3
        );
        assert_eq!(
            artificial_pressure_coefficient(1000.0, 1000.0, &ap),
            0.01 * 1e-3
        );
        let off = ArtificialPressure {
            enabled: false,
            ..ap
        };
        assert_eq!(artificial_pressure_coefficient(-1000.0, 1000.0, &off), 0.0);
        assert_eq!(
            artificial_pressure_factor(2.0, 0.5, 4),
            1.0,
            "f = 1 at r = dx"
        );
        assert_eq!(artificial_pressure_factor(1.0, 0.5, 4), 0.0625);
    }
}
