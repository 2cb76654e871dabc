//! The Tait equation of state, the paper's Eq. 9.

use crate::artificial_pressure::integer_power;

/// The Tait equation of state (Monaghan 1994), Eq. 9:
/// `p = (c0² ρ0/γ) [(ρ/ρ0)^γ − 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tait {
    rho0: f64,
    inv_rho0: f64,
    /// `B = c0² ρ0 / γ`.
    b: f64,
    gamma: f64,
    /// `γ` when it is a small integer (7 for water), for repeated squaring.
    gamma_int: Option<u32>,
}

impl Tait {
    /// The equation of state for reference density `rho0`, sound speed `c0`
    /// and exponent `gamma`.
    pub fn new(rho0: f64, c0: f64, gamma: f64) -> Self {
        let gamma_int =
            (gamma.fract() == 0.0 && (1.0..=16.0).contains(&gamma)).then_some(gamma as u32);
        Self {
            rho0,
            inv_rho0: 1.0 / rho0,
            b: c0 * c0 * rho0 / gamma,
            gamma,
            gamma_int,
        }
    }

    /// `p(ρ)`, Eq. 9.
    #[inline]
    pub fn pressure(&self, rho: f64) -> f64 {
        let ratio = rho * self.inv_rho0;
        let pow = match self.gamma_int {
            // Bit for bit `powi`, without its library call per particle.
            Some(g) => integer_power(ratio, g),
            None => ratio.powf(self.gamma),
        };
        self.b * (pow - 1.0)
    }

    /// The density at which Eq. 9 gives pressure `p`: `ρ0 (1 + p/B)^(1/γ)`.
    /// Used to start a column of water in hydrostatic equilibrium.
    pub fn density(&self, p: f64) -> f64 {
        self.rho0 * (1.0 + p / self.b).max(0.0).powf(1.0 / self.gamma)
    }

    /// The stiffness `B`.
    pub fn b(&self) -> f64 {
        self.b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn pressure_and_density_are_inverse() {
        let eos = Tait::new(1000.0, 20.0, 7.0);
        assert_eq!(eos.pressure(1000.0), 0.0);
        assert_relative_eq!(eos.b(), 400.0 * 1000.0 / 7.0);
        for p in [-2000.0, 0.0, 5886.0, 1.0e5] {
            assert_relative_eq!(
                eos.pressure(eos.density(p)),
                p,
                max_relative = 1e-12,
                epsilon = 1e-9
            );
        }
        // Linearised: dp/dρ at ρ0 is c0².
        let d = 1e-6;
        assert_relative_eq!(
            (eos.pressure(1000.0 + d) - eos.pressure(1000.0 - d)) / (2.0 * d),
            400.0,
            max_relative = 1e-6
        );
        let non_integer = Tait::new(1000.0, 20.0, 7.5);
        assert_relative_eq!(
            non_integer.pressure(1010.0),
            400.0 * 1000.0 / 7.5 * (1.01f64.powf(7.5) - 1.0)
        );
    }
}
