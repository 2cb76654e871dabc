//! One pair's terms of Eq. 3 and Eq. 4, for one `f64` or several in SIMD
//! lanes ([`Lane`]): the same operations in the same order either way, so
//! the AVX2 and AVX-512 blocks and the scalar reference of their tests give
//! each lane the same bits.

use crate::artificial_pressure::artificial_pressure_factor_lanes;
use crate::continuity::continuity_pair_lanes;
use crate::momentum::pressure_pair_lanes;
use crate::neighbour_lanes::PairGeometry;
use crate::pair_data::PairInput;
use crate::viscosity::{ViscousLanes, ViscousTerm};
use sph_kernels::Lane;

/// A particle's pair-loop inputs ([`PairInput`]'s fields, in its order),
/// one a lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneParticle<T> {
    pub x: T,
    pub y: T,
    pub vx: T,
    pub vy: T,
    pub rho: T,
    pub mass: T,
    pub p_rho2: T,
    pub r_art: T,
}

impl<T: Lane> LaneParticle<T> {
    /// `p` in every lane of `like`'s kind (a method call, not a closure,
    /// so that it inlines into a clone for a wider instruction set).
    #[inline(always)]
    pub(crate) fn splat(like: T, p: &PairInput) -> Self {
        Self {
            x: like.splat(p.pos.x),
            y: like.splat(p.pos.y),
            vx: like.splat(p.vel.x),
            vy: like.splat(p.vel.y),
            rho: like.splat(p.rho),
            mass: like.splat(p.mass),
            p_rho2: like.splat(p.p_rho2),
            r_art: like.splat(p.r_art),
        }
    }
}

/// Particle `a`'s terms from neighbour `b` at `r_ij = (rx, ry)` with the
/// geometry `g`: the acceleration's x and y (Eq. 4, the pressure with
/// Monaghan's artificial pressure where `artificial`, exponent `n`, and
/// the viscous term) and the density rate (Eq. 3).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn pair_terms<T: Lane, V: ViscousTerm>(
    visc: &V,
    a: &LaneParticle<T>,
    b: &LaneParticle<T>,
    (rx, ry): (T, T),
    g: &PairGeometry<T>,
    artificial: bool,
    inv_w_dx: T,
    n: u32,
) -> [T; 3] {
    let artificial = if artificial {
        (a.r_art + b.r_art) * artificial_pressure_factor_lanes(g.w, inv_w_dx, n)
    } else {
        inv_w_dx.splat(0.0)
    };
    let (ux, uy) = (a.vx - b.vx, a.vy - b.vy);
    let (px, py) = pressure_pair_lanes(b.mass, a.p_rho2, b.p_rho2, artificial, g.gx, g.gy);
    let pair = ViscousLanes {
        m_j: b.mass,
        rho_i: a.rho,
        rho_j: b.rho,
        r_ij: (rx, ry),
        u_ij: (ux, uy),
        grad_w: (g.gx, g.gy),
    };
    let (visc_x, visc_y) = visc.pair_with_inverse_lanes(&pair, g.inv_d);
    [
        px + visc_x,
        py + visc_y,
        continuity_pair_lanes(b.mass, ux, uy, g.gx, g.gy),
    ]
}
