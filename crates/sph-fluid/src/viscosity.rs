//! The viscous term of Eq. 4: Lo & Shao (Eq. 10), or Monaghan's artificial viscosity.

use glam::DVec2;
use sph_kernels::Lane;

/// What a viscous model needs to know about a pair `i, j`.
#[derive(Debug, Clone, Copy)]
pub struct ViscousPair {
    /// Mass of `j`.
    pub m_j: f64,
    /// Densities.
    pub rho_i: f64,
    /// Density of `j`.
    pub rho_j: f64,
    /// `r_ij = r_i − r_j`.
    pub r_ij: DVec2,
    /// `|r_ij|²`.
    pub r2: f64,
    /// `u_ij = u_i − u_j`.
    pub u_ij: DVec2,
    /// `∇_i W_ij`.
    pub grad_w: DVec2,
}

/// [`ViscousPair`] for one pair in `f64` or `f32`, or for several in SIMD
/// lanes ([`Lane`]), component by component (without `r²`, which no law needs here).
#[derive(Debug, Clone, Copy)]
pub struct ViscousLanes<T> {
    /// Mass of `j`.
    pub m_j: T,
    /// Density of `i`.
    pub rho_i: T,
    /// Density of `j`.
    pub rho_j: T,
    /// `r_ij`, x and y.
    pub r_ij: (T, T),
    /// `u_ij`, x and y.
    pub u_ij: (T, T),
    /// `∇_i W_ij`, x and y.
    pub grad_w: (T, T),
}

impl From<&ViscousPair> for ViscousLanes<f64> {
    fn from(p: &ViscousPair) -> Self {
        Self {
            m_j: p.m_j,
            rho_i: p.rho_i,
            rho_j: p.rho_j,
            r_ij: (p.r_ij.x, p.r_ij.y),
            u_ij: (p.u_ij.x, p.u_ij.y),
            grad_w: (p.grad_w.x, p.grad_w.y),
        }
    }
}

/// `a · b` of two vectors given by their components, as `DVec2::dot`.
#[inline(always)]
fn dot<T: Lane>(a: (T, T), b: (T, T)) -> T {
    a.0 * b.0 + a.1 * b.1
}

/// A viscous acceleration law, evaluated pair by pair. Implementations are
/// small `Copy` values, so the evaluation loop is generic over them.
pub trait ViscousTerm: Copy + Send + Sync {
    /// The one quantity the law divides by, so that a caller can fold the
    /// division into another one (the fluid pair loop shares it with `1/r`).
    /// Positive for every pair (it includes `η²`).
    #[inline]
    fn denominator(&self, rho_i: f64, rho_j: f64, r2: f64) -> f64 {
        self.denominator_lanes(rho_i, rho_j, r2)
    }

    /// `j`'s contribution to the viscous acceleration of `i`, given
    /// `inv_denominator = 1/denominator(ρ_i, ρ_j, r²)`.
    #[inline]
    fn pair_with_inverse(&self, pair: &ViscousPair, inv_denominator: f64) -> DVec2 {
        let (x, y) = self.pair_with_inverse_lanes(&pair.into(), inv_denominator);
        DVec2::new(x, y)
    }

    /// [`ViscousTerm::denominator`] for one pair (in `f64`, or in `f32`
    /// for the single-precision loop) or for several in SIMD lanes: the
    /// same operations, so each lane has the scalar bits.
    fn denominator_lanes<T: Lane>(&self, rho_i: T, rho_j: T, r2: T) -> T;

    /// [`ViscousTerm::pair_with_inverse`] for one pair or for several in
    /// SIMD lanes, as x and y.
    fn pair_with_inverse_lanes<T: Lane>(&self, pair: &ViscousLanes<T>, inv_d: T) -> (T, T);

    /// `j`'s contribution to the viscous acceleration of `i`.
    #[inline]
    fn pair(&self, p: &ViscousPair) -> DVec2 {
        let d = self.denominator(p.rho_i, p.rho_j, p.r2);
        self.pair_with_inverse(p, 1.0 / d)
    }
}

/// Lo & Shao (2002), the paper's Eq. 10, with `μ = ρν`:
/// `ν(∇²u)_i = Σ_j m_j 4(μ_i + μ_j)/(ρ_i + ρ_j)² · (r_ij·∇_i W_ij)/(r_ij² + η²) · u_ij`.
#[derive(Debug, Clone, Copy)]
pub struct LoShao {
    /// Kinematic viscosity.
    pub nu: f64,
    /// `η²`, with `η = 0.1 h` in the paper.
    pub eta2: f64,
}

impl LoShao {
    /// Eq. 10 with kinematic viscosity `nu` and `η = eta_over_h · h`.
    pub fn new(nu: f64, eta_over_h: f64, h: f64) -> Self {
        Self {
            nu,
            eta2: (eta_over_h * h).powi(2),
        }
    }
}

impl LoShao {
    /// Eq. 10's factor of `u_ij` for one pair or for several in SIMD
    /// lanes, `m_j 4(μ_i + μ_j) (r_ij·∇_i W_ij) / d_ij` with `μ = ρν`,
    /// from `r_dot_grad = r_ij·∇_i W_ij` and `inv_d = 1/d_ij`.
    #[inline(always)]
    fn coefficient_lanes<T: Lane>(&self, m_j: T, rho_i: T, rho_j: T, r_dot_grad: T, inv_d: T) -> T {
        let nu = m_j.splat(self.nu);
        let (mu_i, mu_j) = (rho_i * nu, rho_j * nu);
        m_j * m_j.splat(4.0) * (mu_i + mu_j) * r_dot_grad * inv_d
    }
}

impl ViscousTerm for LoShao {
    /// `(ρ_i + ρ_j)² (r_ij² + η²)`.
    #[inline(always)]
    fn denominator_lanes<T: Lane>(&self, rho_i: T, rho_j: T, r2: T) -> T {
        let rho_sum = rho_i + rho_j;
        rho_sum * rho_sum * (r2 + r2.splat(self.eta2))
    }

    #[inline(always)]
    fn pair_with_inverse_lanes<T: Lane>(&self, p: &ViscousLanes<T>, inv_d: T) -> (T, T) {
        let coeff = self.coefficient_lanes(p.m_j, p.rho_i, p.rho_j, dot(p.r_ij, p.grad_w), inv_d);
        (p.u_ij.0 * coeff, p.u_ij.1 * coeff)
    }
}

/// Monaghan's (1992) artificial viscosity:
/// `−m_j Π_ij ∇_i W_ij`, `Π_ij = −α c0 h (u_ij·r_ij)/((r_ij² + η²) ρ̄_ij)` for
/// approaching pairs (`u_ij·r_ij < 0`), zero otherwise.
#[derive(Debug, Clone, Copy)]
pub struct ArtificialViscosity {
    /// `α`.
    pub alpha: f64,
    /// Sound speed `c0`.
    pub c0: f64,
    /// Smoothing length.
    pub h: f64,
    /// `η² = 0.01 h²`.
    pub eta2: f64,
}

impl ArtificialViscosity {
    /// Coefficient `alpha`, sound speed `c0`, smoothing length `h`, `η = 0.1 h`.
    pub fn new(alpha: f64, c0: f64, h: f64) -> Self {
        Self {
            alpha,
            c0,
            h,
            eta2: 0.01 * h * h,
        }
    }
}

impl ViscousTerm for ArtificialViscosity {
    /// `(r_ij² + η²) ρ̄_ij`, with `ρ̄_ij = (ρ_i + ρ_j)/2`.
    #[inline(always)]
    fn denominator_lanes<T: Lane>(&self, rho_i: T, rho_j: T, r2: T) -> T {
        (r2 + r2.splat(self.eta2)) * (r2.splat(0.5) * (rho_i + rho_j))
    }

    /// Zero for separating pairs (`u_ij · r_ij ≥ 0`).
    #[inline(always)]
    fn pair_with_inverse_lanes<T: Lane>(&self, p: &ViscousLanes<T>, inv_d: T) -> (T, T) {
        let ur = dot(p.u_ij, p.r_ij);
        let pi_ij = ur.splat(-self.alpha * self.c0 * self.h) * ur * inv_d;
        let k = -p.m_j * pi_ij;
        (
            ur.zero_unless_negative(p.grad_w.0 * k),
            ur.zero_unless_negative(p.grad_w.1 * k),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(u_ij: DVec2) -> ViscousPair {
        let r_ij = DVec2::new(0.01, 0.0);
        ViscousPair {
            m_j: 0.1,
            rho_i: 1000.0,
            rho_j: 1000.0,
            r_ij,
            r2: r_ij.length_squared(),
            u_ij,
            // A kernel gradient points along r_ij with a negative slope.
            grad_w: -r_ij * 1.0e4,
        }
    }

    #[test]
    fn both_models_oppose_the_relative_velocity_of_approach() {
        let approaching = DVec2::new(-1.0, 0.0);
        let ls = LoShao {
            nu: 1e-6,
            eta2: 1e-6,
        };
        let av = ArtificialViscosity {
            alpha: 0.1,
            c0: 20.0,
            h: 0.0133,
            eta2: 1e-6,
        };
        for a in [ls.pair(&pair(approaching)), av.pair(&pair(approaching))] {
            assert!(
                a.dot(approaching) < 0.0,
                "{a} does not oppose {approaching}"
            );
        }
        assert_eq!(
            av.pair(&pair(-approaching)),
            DVec2::ZERO,
            "no artificial viscosity when separating"
        );
        let shear = DVec2::new(0.0, 1.0);
        assert!(
            ls.pair(&pair(shear)).dot(shear) < 0.0,
            "Lo–Shao damps shear"
        );
    }
}
