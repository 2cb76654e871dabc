//! Monaghan's (2000) artificial pressure, the `R_ij f_ij^n` term of Eq. 4.

use crate::ArtificialPressure;
use sph_kernels::Lane;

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
    artificial_pressure_factor_lanes(w_r, inv_w_dx, n.unsigned_abs())
}

/// [`artificial_pressure_factor`] for one pair or for several in SIMD
/// lanes, with the same operations.
#[inline(always)]
pub fn artificial_pressure_factor_lanes<T: Lane>(w_r: T, inv_w_dx: T, n: u32) -> T {
    integer_power_from(w_r.splat(1.0), w_r * inv_w_dx, n)
}

/// `x^n` for `n ≥ 0` by repeated squaring, inline. The same operations in
/// the same order as the `powi` library routine (`__powidf2`), so bit for
/// bit the same result; `powi` was a call per pair and a tenth of the pair
/// loop (LLVM turns a special case for `n = 4` back into the call). The
/// setting requires `n ≥ 1`. For `f64` and `f32` alike.
#[inline]
pub fn integer_power<T: Copy + std::ops::MulAssign + From<u8>>(x: T, n: u32) -> T {
    integer_power_from(T::from(1), x, n)
}

/// [`integer_power`] with the caller's `one`, for types that cannot make
/// one by themselves (SIMD lanes, [`Lane::splat`]).
#[inline(always)]
pub fn integer_power_from<T: Copy + std::ops::MulAssign>(one: T, mut x: T, n: u32) -> T {
    let mut e = n;
    let mut acc = one;
    loop {
        if e & 1 != 0 {
            acc *= x;
        }
        e >>= 1;
        if e == 0 {
            break;
        }
        x *= x;
    }
    acc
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
        // Bit for bit the library's powi, for every n the setting allows.
        for n in 0..=12 {
            for k in 1..1000 {
                let f = k as f64 * 1.234_567e-3;
                assert_eq!(integer_power(f, n), f.powi(n as i32), "{f}^{n}");
            }
        }
    }
}
