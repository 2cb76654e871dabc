//! The one assembly of the fluid pair sum: particle `a`'s rates from
//! neighbour `b`, Eq. 4's pressure term (with Monaghan's artificial
//! pressure) and viscous term, Eq. 3's continuity term, and the δ-SPH
//! density diffusion where it is on. For one `f64` or `f32`, or for several
//! pairs in SIMD lanes ([`Lane`]): the same operations in the same order
//! either way, so every loop, and the scalar reference of their tests, gives
//! each pair the same bits.
//!
//! Every fluid loop calls [`fluid_pair`]: the `f64` array loop
//! (`rates.rs`), the AVX2 and AVX-512 register blocks, each-pair-once, the
//! `f32` loop, and the walls that carry the fluid's pressure (sph-bodies).
//! A new pair term goes here and in its own file; the loops own only the
//! memory layout and the threads.

use crate::artificial_pressure::artificial_pressure_factor_lanes;
use crate::continuity::continuity_pair_lanes;
use crate::density_diffusion::{
    density_diffusion_pair_lanes, hydrostatic_density_difference_lanes,
};
use crate::momentum::pressure_pair_lanes;
use crate::viscosity::{ViscousLanes, ViscousTerm};
use sph_kernels::{Kernel, Lane};

/// A particle's pair-loop inputs (`PairInput`'s fields, in its order),
/// one a lane.
#[derive(Debug, Clone, Copy)]
pub struct PairParticle<T> {
    /// Position x.
    pub x: T,
    /// Position y.
    pub y: T,
    /// Velocity x.
    pub vx: T,
    /// Velocity y.
    pub vy: T,
    /// Density.
    pub rho: T,
    /// Mass.
    pub mass: T,
    /// `(p + p_b)/ρ²`.
    pub p_rho2: T,
    /// `R` of the artificial pressure.
    pub r_art: T,
}

/// Below this separation a pair counts as `r = 0` in the shared division
/// `1/(r d)`: far below any particle spacing, and high enough that `1/(r d)`
/// stays finite in `f32` as in `f64` for every denominator `d` above 1e-26
/// (the viscosity laws' `d` include `η²`). The same constant for both
/// precisions, so the geometry is one function; a pair at `r = 0` gets a
/// zero gradient and `1/d` whatever the floor.
const R_FLOOR: f64 = 1e-12;

/// The kernel geometry of one pair, or of several in SIMD lanes
/// ([`Lane`]): the same operations in the same order either way.
#[derive(Debug, Clone, Copy)]
pub struct PairGeometry<T> {
    /// `|r_ij|²`.
    pub r2: T,
    /// `W(r_ij)`.
    pub w: T,
    /// `∇_i W_ij`, x.
    pub gx: T,
    /// `∇_i W_ij`, y.
    pub gy: T,
    /// `1/d_ij` of the denominator `d_ij`, 0 for a pair at `r = 0`.
    pub inv_d: T,
}

impl<T: Lane> PairGeometry<T> {
    /// The geometry of the separation `(rx, ry)`, with the kernel's
    /// `(W, dW/dr)` and the caller's positive denominator `d(r²)`.
    ///
    /// The gradient needs `1/r` and the viscous term `1/d`; both come from
    /// one division, `1/(r d)`, multiplied back by `d` and by `r` (the pair
    /// loop is bound by its divisions). At `r = 0`, a self-pair, the
    /// gradient and `1/d` are 0; every pair term that uses `1/d` there also
    /// has a factor `r_ij · ∇W = 0`, so this changes none of them.
    #[inline(always)]
    pub fn new(rx: T, ry: T, kernel: impl Fn(T) -> (T, T), denominator: impl Fn(T) -> T) -> Self {
        let r2 = rx * rx + ry * ry;
        let r = r2.sqrt();
        Self::from_parts(rx, ry, r2, r, kernel(r), denominator(r2))
    }

    /// [`PairGeometry::new`] with `kernel`'s `(W, dW/dr)` and `visc`'s
    /// denominator for the densities `rho_i` and `rho_j`, called directly:
    /// no closures, which, where the caller is inlined more than once in a
    /// function compiled for a wider instruction set, can stay functions of
    /// their own compiled without it (docs/perf-log/2026-12.md, step 20).
    #[inline(always)]
    pub fn of_pair<K: Kernel, V: ViscousTerm>(
        rx: T,
        ry: T,
        kernel: &K,
        visc: &V,
        rho_i: T,
        rho_j: T,
    ) -> Self {
        let r2 = rx * rx + ry * ry;
        let r = r2.sqrt();
        let kernel_terms = kernel.value_and_derivative_lanes(r);
        Self::from_parts(
            rx,
            ry,
            r2,
            r,
            kernel_terms,
            visc.denominator_lanes(rho_i, rho_j, r2),
        )
    }

    /// The rest of [`PairGeometry::new`] from `r² `, `r`, `(W, dW/dr)` and
    /// the denominator `d`.
    #[inline(always)]
    fn from_parts(rx: T, ry: T, r2: T, r: T, (w, dw): (T, T), d: T) -> Self {
        let inv_rd = r.splat(1.0) / (r.max(r.splat(R_FLOOR)) * d);
        // ∇W = r_ij (dW/dr)/r, zero for a self-pair.
        let f = r.positive_or_zero(dw * (inv_rd * d));
        Self {
            r2,
            w,
            gx: rx * f,
            gy: ry * f,
            inv_d: inv_rd * r,
        }
    }
}

/// Monaghan's (2000) artificial pressure as the pair sum takes it: whether
/// it is on, `1/W(dx)` and the exponent `n` of `f_ij^n`.
#[derive(Debug, Clone, Copy)]
pub struct ArtificialTerm<T> {
    /// Whether the term is on.
    pub on: bool,
    /// `1/W(dx)`.
    pub inv_w_dx: T,
    /// The exponent `n ≥ 1`.
    pub n: u32,
}

impl<T: Lane> ArtificialTerm<T> {
    /// No artificial pressure (the pressure walls'), in `like`'s kind.
    #[inline(always)]
    pub fn off(like: T) -> Self {
        Self {
            on: false,
            inv_w_dx: like.splat(0.0),
            n: 1,
        }
    }
}

/// The constants of the δ-SPH term (Molteni & Colagrossi 2009, with
/// Fourtakas et al. 2019's hydrostatic correction).
#[derive(Debug, Clone, Copy)]
pub struct DiffusionTerm<T> {
    /// `δ h c0`.
    pub delta_h_c0: T,
    /// Reference density `ρ0`.
    pub rho0: T,
    /// Tait's `B`.
    pub tait_b: T,
    /// `1/γ`.
    pub inv_gamma: T,
    /// Gravity, x and y.
    pub gravity: (T, T),
    /// `η² = 0.01 h²`.
    pub eta2: T,
}

/// One pair's share of `a`'s rates.
#[derive(Debug, Clone, Copy)]
pub struct PairRates<T> {
    /// Eq. 4: the pressure and viscous acceleration, x.
    pub ax: T,
    /// Eq. 4, y.
    pub ay: T,
    /// Eq. 3: the density rate.
    pub continuity: T,
    /// δ-SPH's density rate, where the term is on.
    pub diffusion: Option<T>,
}

impl<T: Lane> PairRates<T> {
    /// The pair's `(du/dt, dv/dt, dρ/dt)`.
    #[inline(always)]
    pub fn terms(&self) -> [T; 3] {
        let drho = match self.diffusion {
            Some(d) => self.continuity + d,
            None => self.continuity,
        };
        [self.ax, self.ay, drho]
    }

    /// Adds the pair's rates into `sums` = `(du/dt, dv/dt, dρ/dt)`: the
    /// density rate's continuity term first, then the diffusion term, each
    /// into the sum.
    #[inline(always)]
    pub fn add_to(&self, sums: &mut [T; 3]) {
        sums[0] = sums[0] + self.ax;
        sums[1] = sums[1] + self.ay;
        sums[2] = sums[2] + self.continuity;
        if let Some(d) = self.diffusion {
            sums[2] = sums[2] + d;
        }
    }
}

/// Particle `a`'s rates from neighbour `b` at `r_ij = (rx, ry)` with the
/// geometry `g`: Eq. 4's acceleration (the pressure, with `artificial`'s
/// term where it is on, and `visc`'s viscous term), Eq. 3's density rate,
/// and the δ-SPH term (Molteni & Colagrossi 2009, Eq. 9) where `diffusion`
/// is given.
#[inline(always)]
pub fn fluid_pair<T: Lane, V: ViscousTerm>(
    visc: &V,
    a: &PairParticle<T>,
    b: &PairParticle<T>,
    (rx, ry): (T, T),
    g: &PairGeometry<T>,
    artificial: &ArtificialTerm<T>,
    diffusion: Option<&DiffusionTerm<T>>,
) -> PairRates<T> {
    let r_f = if artificial.on {
        (a.r_art + b.r_art)
            * artificial_pressure_factor_lanes(g.w, artificial.inv_w_dx, artificial.n)
    } else {
        rx.splat(0.0)
    };
    let (ux, uy) = (a.vx - b.vx, a.vy - b.vy);
    let (px, py) = pressure_pair_lanes(b.mass, a.p_rho2, b.p_rho2, r_f, g.gx, g.gy);
    let pair = ViscousLanes {
        m_j: b.mass,
        rho_i: a.rho,
        rho_j: b.rho,
        r_ij: (rx, ry),
        u_ij: (ux, uy),
        grad_w: (g.gx, g.gy),
    };
    let (visc_x, visc_y) = visc.pair_with_inverse_lanes(&pair, g.inv_d);
    let diffusion = diffusion.map(|d| {
        // ρ^H_ji with g · r_ji = −g · r_ij.
        let g_dot_r_ji = -(d.gravity.0 * rx + d.gravity.1 * ry);
        let rho_h = hydrostatic_density_difference_lanes(d.rho0, d.tait_b, d.inv_gamma, g_dot_r_ji);
        density_diffusion_pair_lanes(
            d.delta_h_c0,
            b.rho - a.rho - rho_h,
            (rx, ry),
            g.r2 + d.eta2,
            (g.gx, g.gy),
            b.mass / b.rho,
        )
    });
    PairRates {
        ax: px + visc_x,
        ay: py + visc_y,
        continuity: continuity_pair_lanes(b.mass, ux, uy, g.gx, g.gy),
        diffusion,
    }
}
