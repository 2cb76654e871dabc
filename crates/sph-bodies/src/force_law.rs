//! The fluid–solid force laws: Monaghan–Kajtar (Eq. 14) and the paper's
//! modified force (Eq. 17–18).

use glam::DVec2;
use serde::{Deserialize, Serialize};
use sph_fluid::kernels::Lane;

/// Inside `(1 + GAP_FLOOR)·dx/β` of a solid particle the repulsion is held
/// at its value there: the paper's `(|r| − dx/β)²` would otherwise reach
/// zero (infinity) and then change sign.
pub const GAP_FLOOR: f64 = 0.1;

/// Which law a wall or body uses against the fluid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ForceLaw {
    /// Monaghan & Kajtar (2009) as the paper writes it, Eq. 14.
    Unmodified,
    /// The paper's modified force exactly as printed, Eq. 17, with
    /// `α_x = φ α_y` (Eq. 18): the inertial term `(b − a_i) W_bi m_i/ρ_i`
    /// with `b` gravity. It does not vanish for water at rest: it loads a
    /// solid with the weight of the water within `2h` of it on every side,
    /// so floating bodies sit deep (docs/bodies.md). `Modified` in a case
    /// file is this form.
    #[serde(alias = "Modified")]
    ModifiedAsPrinted {
        /// `φ ≥ 1` (1.10 in all the paper's cases).
        phi: f64,
        /// Which fluid acceleration `a_i` Eq. 17's term uses (the previous
        /// evaluation's when left out).
        #[serde(default)]
        acceleration: Eq17Acceleration,
    },
    /// Not the paper's printed form but its stated intent: Eq. 17 with the
    /// inertial term written in the solid particle's frame and only its
    /// relative part kept, `(a_b − a_i) W_bi m_i/ρ_i` with `a_b` the solid
    /// particle's acceleration ([`inertial_term_eq17_lanes`] with `a_b` for
    /// `b`). Zero for water at rest beside a resting solid, so statics are
    /// Eq. 14's; a pair force, so momentum is kept (docs/bodies.md).
    ModifiedRelative {
        /// `φ ≥ 1`, as in [`ForceLaw::ModifiedAsPrinted`].
        phi: f64,
        /// Which fluid acceleration `a_i` the term uses.
        #[serde(default)]
        acceleration: Eq17Acceleration,
    },
    /// Not the paper's: dummy particles that carry a pressure extrapolated
    /// from the fluid (Adami et al. 2012, [`crate::wall_pressure`]) and take
    /// part in the fluid's Eq. 3 and Eq. 4; no repulsion. For walls and for
    /// floating bodies (the body's load is then the pressure and viscous
    /// force on its dummy particles), with at least
    /// [`pressure_wall_layers`] rows so that the dummy particles fill the
    /// kernel's support.
    Pressure,
}

/// The fewest rows of dummy particles a [`ForceLaw::Pressure`] wall needs
/// at `h = h_over_dx · dx`: rows sit at 0.5 dx, 1.5 dx, … behind the wall,
/// and together they must reach the kernel's support `2h` (3 rows at the
/// paper's h = 1.33 dx, 4 at 1.6–2 dx).
pub fn pressure_wall_layers(h_over_dx: f64) -> usize {
    (2.0 * h_over_dx).ceil().max(3.0) as usize
}

impl Default for ForceLaw {
    fn default() -> Self {
        ForceLaw::modified(1.10)
    }
}

/// Which fluid acceleration `a_i` the term `(b − a_i) W_bi m_i/ρ_i` of
/// Eq. 17 uses. The paper does not say; `a_i` includes the term itself.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Eq17Acceleration {
    /// The fluid particle's total acceleration at the previous evaluation
    /// (the previous RK4 stage). Cheap, but a lag of one evaluation: the
    /// results change with the time step where `a_i` changes fast, as at
    /// a slam (docs/bodies.md).
    #[default]
    Lagged,
    /// The current evaluation's total acceleration, the term included:
    /// the term is linear in `a_i`, so each fluid particle's is solved for
    /// exactly ([`consistent_acceleration`]), with no lag and no iteration.
    Consistent,
}

impl ForceLaw {
    /// The paper's modified law as printed, with `φ` and the lagged `a_i`.
    pub fn modified(phi: f64) -> Self {
        ForceLaw::ModifiedAsPrinted {
            phi,
            acceleration: Eq17Acceleration::Lagged,
        }
    }

    /// The relative form of the modified law, with `φ` and the lagged `a_i`.
    pub fn modified_relative(phi: f64) -> Self {
        ForceLaw::ModifiedRelative {
            phi,
            acceleration: Eq17Acceleration::Lagged,
        }
    }

    /// A short name for tables and messages.
    pub fn label(&self) -> &'static str {
        match self {
            ForceLaw::Unmodified => "unmodified",
            ForceLaw::ModifiedAsPrinted {
                acceleration: Eq17Acceleration::Lagged,
                ..
            } => "modified-as-printed",
            ForceLaw::ModifiedAsPrinted { .. } => "modified-as-printed-consistent",
            ForceLaw::ModifiedRelative {
                acceleration: Eq17Acceleration::Lagged,
                ..
            } => "modified-relative",
            ForceLaw::ModifiedRelative { .. } => "modified-relative-consistent",
            ForceLaw::Pressure => "pressure",
        }
    }
}

impl ForceLaw {
    /// Checks `φ ≥ 1`.
    pub fn validate(&self) -> Result<(), String> {
        match *self {
            ForceLaw::ModifiedAsPrinted { phi, .. } | ForceLaw::ModifiedRelative { phi, .. }
                if !(phi.is_finite() && phi >= 1.0) =>
            {
                Err(format!("phi must be finite and at least 1, got {phi}"))
            }
            _ => Ok(()),
        }
    }
}

/// What one solid–fluid pair needs for Eq. 14 and Eq. 17.
#[derive(Debug, Clone, Copy)]
pub struct SolidFluidPair {
    /// `r_bi = r_b − r_i`, from the fluid particle to the solid particle.
    pub r_bi: DVec2,
    /// `|r_bi|`.
    pub r: f64,
    /// `K(|r_bi|/h)`, Eq. 15.
    pub k: f64,
    /// The 2D kernel `W_bi` (Eq. 6), for the modified term.
    pub w: f64,
    /// Fluid particle mass `m_i`.
    pub m_i: f64,
    /// Fluid particle density `ρ_i`.
    pub rho_i: f64,
    /// Solid particle mass `m_b`.
    pub m_b: f64,
    /// The fluid particle's acceleration `a_i` (Eq. 17).
    pub a_i: DVec2,
}

/// [`SolidFluidPair`] for one pair or for several in SIMD lanes ([`Lane`]),
/// vectors as their x and y.
#[derive(Debug, Clone, Copy)]
pub struct SolidFluidLanes<T> {
    /// `r_bi`, x and y.
    pub r_bi: (T, T),
    /// `|r_bi|`.
    pub r: T,
    /// `K(|r_bi|/h)`, Eq. 15.
    pub k: T,
    /// `W_bi`.
    pub w: T,
    /// `m_i`.
    pub m_i: T,
    /// `ρ_i`.
    pub rho_i: T,
    /// `m_b`.
    pub m_b: T,
    /// `a_i`, x and y.
    pub a_i: (T, T),
}

impl From<&SolidFluidPair> for SolidFluidLanes<f64> {
    fn from(p: &SolidFluidPair) -> Self {
        Self {
            r_bi: (p.r_bi.x, p.r_bi.y),
            r: p.r,
            k: p.k,
            w: p.w,
            m_i: p.m_i,
            rho_i: p.rho_i,
            m_b: p.m_b,
            a_i: (p.a_i.x, p.a_i.y),
        }
    }
}

/// The Eq. 14 term, per unit mass of the solid particle `b`, due to fluid
/// particle `i`: `(α/β) r_bi/(|r_bi| − dx/β)² K(|r_bi|/h) 2m_i/(m_b + m_i)`,
/// with a per-axis `α` (Eq. 18) and the gap floored at `GAP_FLOOR · dx/β`.
///
/// It pushes `b` away from `i`; coincident particles (`r = 0`) have no
/// direction and get no force.
#[inline]
pub fn repulsion_eq14(alpha: DVec2, beta: f64, dx: f64, pair: &SolidFluidPair) -> DVec2 {
    let (x, y) = repulsion_eq14_lanes((alpha.x, alpha.y), beta, dx, &pair.into());
    DVec2::new(x, y)
}

/// [`repulsion_eq14`] for one pair or for several in SIMD lanes, as x and
/// y: the same operations in the same order, so each lane has the scalar
/// bits. A lane with `r ≤ 0` gets `+0.0`.
#[inline(always)]
pub fn repulsion_eq14_lanes<T: Lane>(
    alpha: (f64, f64),
    beta: f64,
    dx: f64,
    pair: &SolidFluidLanes<T>,
) -> (T, T) {
    let c = |x| pair.r.splat(x);
    let ds = dx / beta;
    let r_eff = pair.r.max(c((1.0 + GAP_FLOOR) * ds));
    let gap = r_eff - c(ds);
    let magnitude =
        r_eff / (gap * gap) * pair.k * c(2.0) * pair.m_i / (pair.m_b + pair.m_i) / c(beta);
    let x = c(alpha.0) * (pair.r_bi.0 / pair.r) * magnitude;
    let y = c(alpha.1) * (pair.r_bi.1 / pair.r) * magnitude;
    (pair.r.positive_or_zero(x), pair.r.positive_or_zero(y))
}

/// The paper's additional term of Eq. 17, per unit mass of `b`:
/// `(b − a_i) W_bi m_i/ρ_i`, with `b` the body force per unit mass (gravity)
/// as printed, or the solid particle's acceleration `a_b` in the relative
/// form ([`ForceLaw::ModifiedRelative`]): `b − a_i = (b − a_b) − (a_i − a_b)`,
/// and the relative form keeps only the second part.
#[inline]
pub fn inertial_term_eq17(body_force: DVec2, pair: &SolidFluidPair) -> DVec2 {
    let (x, y) = inertial_term_eq17_lanes((body_force.x, body_force.y), &pair.into());
    DVec2::new(x, y)
}

/// [`inertial_term_eq17`] for one pair or for several in SIMD lanes, as x
/// and y, with each lane the scalar bits.
#[inline(always)]
pub fn inertial_term_eq17_lanes<T: Lane>(
    body_force: (f64, f64),
    pair: &SolidFluidLanes<T>,
) -> (T, T) {
    let c = |x| pair.r.splat(x);
    let s = pair.w * pair.m_i / pair.rho_i;
    (
        (c(body_force.0) - pair.a_i.0) * s,
        (c(body_force.1) - pair.a_i.1) * s,
    )
}

/// Eq. 17 solved for the fluid particle's own acceleration: with
/// `a_i = A_i − Σ_b q_b (b_b − a_i)`, where `A_i` is everything else on the
/// particle, `q_b = m_b W_bi/ρ_i` and `s_i = Σ_b q_b`,
/// `a_i = (A_i − s_i b − Σ_b q_b (b_b − b))/(1 − s_i)`. `b` is gravity and
/// `offset = Σ_b q_b (b_b − b)` is zero for the printed form (every
/// `b_b = b`); the relative form has `b_b = a_b`, each solid particle's
/// acceleration.
///
/// `None` when `s_i ≥ 1`, where the equation has no meaningful solution (a
/// fluid particle inside a solid's lattice; `s_i` is about 0.2 at a wall).
#[inline]
pub fn consistent_acceleration(
    a_rest: DVec2,
    s: f64,
    body_force: DVec2,
    offset: DVec2,
) -> Option<DVec2> {
    (s < 1.0).then(|| (a_rest - s * body_force - offset) / (1.0 - s))
}

/// A fluid–solid force law: `f_bi`, the acceleration of solid particle `b`
/// due to fluid particle `i`, per unit mass of `b`. The fluid particle feels
/// `−(m_b/m_i) f_bi`. Chosen per wall and per body through [`ForceLaw`].
pub trait BoundaryForce: Copy + Send + Sync {
    /// Whether Eq. 17's inertial term is left out of
    /// [`BoundaryForce::solid_acceleration`], to be added once the fluid's
    /// accelerations are known ([`Eq17Acceleration::Consistent`]).
    const DEFERS_INERTIA: bool = false;

    /// The law at a solid particle that accelerates at `a_b` (the last
    /// evaluation's). Only the relative form of Eq. 17 reads it.
    #[inline(always)]
    fn at_solid(self, _a_b: DVec2) -> Self {
        self
    }

    /// The `b` of Eq. 17's `(b − a_i)` that a deferred inertial term uses
    /// ([`BoundaryForce::DEFERS_INERTIA`]); unused otherwise.
    #[inline(always)]
    fn inertia_reference(&self) -> DVec2 {
        DVec2::ZERO
    }

    /// `f_bi` for one pair.
    #[inline]
    fn solid_acceleration(&self, pair: &SolidFluidPair) -> DVec2 {
        let (x, y) = self.solid_acceleration_lanes(&pair.into());
        DVec2::new(x, y)
    }

    /// [`BoundaryForce::solid_acceleration`] for one pair or for several in
    /// SIMD lanes ([`Lane`]), as x and y: the same operations in the same
    /// order, so each lane has the scalar bits.
    fn solid_acceleration_lanes<T: Lane>(&self, pair: &SolidFluidLanes<T>) -> (T, T);
}

/// Monaghan & Kajtar's force as the paper writes it, Eq. 14.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unmodified {
    /// `α`, m²/s².
    pub alpha: f64,
    /// `β`.
    pub beta: f64,
    /// Fluid spacing `dx`.
    pub dx: f64,
}

impl BoundaryForce for Unmodified {
    #[inline(always)]
    fn solid_acceleration_lanes<T: Lane>(&self, pair: &SolidFluidLanes<T>) -> (T, T) {
        repulsion_eq14_lanes((self.alpha, self.alpha), self.beta, self.dx, pair)
    }
}

/// The paper's modified force, Eq. 17, with `α_x = φ α_y` (Eq. 18), as
/// printed (`relative: false`) or in its relative form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modified {
    /// `α_y`, m²/s².
    pub alpha: f64,
    /// `φ`, so that `α_x = φ α_y`.
    pub phi: f64,
    /// `β`.
    pub beta: f64,
    /// Fluid spacing `dx`.
    pub dx: f64,
    /// The `b` of `(b − a_i)`: gravity as printed, or the solid
    /// particle's acceleration in the relative form (set per particle by
    /// [`BoundaryForce::at_solid`]).
    pub body_force: DVec2,
    /// The relative form ([`ForceLaw::ModifiedRelative`]).
    pub relative: bool,
}

impl Modified {
    /// Eq. 14 with `α_x = φ α_y` (Eq. 18): Eq. 17 without its inertial term.
    #[inline]
    pub fn repulsion(&self, pair: &SolidFluidPair) -> DVec2 {
        let (x, y) = self.repulsion_lanes(&pair.into());
        DVec2::new(x, y)
    }

    /// [`Modified::repulsion`] for one pair or for several in SIMD lanes.
    #[inline(always)]
    pub fn repulsion_lanes<T: Lane>(&self, pair: &SolidFluidLanes<T>) -> (T, T) {
        let alpha = (self.phi * self.alpha, self.alpha);
        repulsion_eq14_lanes(alpha, self.beta, self.dx, pair)
    }
}

impl BoundaryForce for Modified {
    #[inline(always)]
    fn at_solid(self, a_b: DVec2) -> Self {
        if self.relative {
            Self {
                body_force: a_b,
                ..self
            }
        } else {
            self
        }
    }

    #[inline(always)]
    fn inertia_reference(&self) -> DVec2 {
        self.body_force
    }

    #[inline(always)]
    fn solid_acceleration_lanes<T: Lane>(&self, pair: &SolidFluidLanes<T>) -> (T, T) {
        let (rx, ry) = self.repulsion_lanes(pair);
        let (ix, iy) = inertial_term_eq17_lanes((self.body_force.x, self.body_force.y), pair);
        (rx + ix, ry + iy)
    }
}

/// [`Modified`] with [`Eq17Acceleration::Consistent`]: the repulsion here,
/// the inertial term added by the caller once `a_i` is solved for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModifiedConsistent(pub Modified);

impl BoundaryForce for ModifiedConsistent {
    const DEFERS_INERTIA: bool = true;

    #[inline(always)]
    fn at_solid(self, a_b: DVec2) -> Self {
        Self(self.0.at_solid(a_b))
    }

    #[inline(always)]
    fn inertia_reference(&self) -> DVec2 {
        self.0.body_force
    }

    #[inline(always)]
    fn solid_acceleration_lanes<T: Lane>(&self, pair: &SolidFluidLanes<T>) -> (T, T) {
        self.0.repulsion_lanes(pair)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rows reach the support: `(layers − 1) dx + 0.5 dx` behind the
    /// wall, plus the half spacing a fluid particle keeps from it, covers `2h`.
    #[test]
    fn pressure_wall_rows_cover_the_support() {
        assert_eq!(pressure_wall_layers(1.33), 3);
        for h_over_dx in [1.0, 1.33, 1.5, 1.6, 2.0, 2.4] {
            let rows = pressure_wall_layers(h_over_dx) as f64;
            assert!(
                rows >= 3.0 && rows >= 2.0 * h_over_dx,
                "{h_over_dx}: {rows}"
            );
            assert!(
                rows - 1.0 < (2.0 * h_over_dx).max(3.0),
                "{h_over_dx}: too many"
            );
        }
    }

    fn pair_at(r_bi: DVec2) -> SolidFluidPair {
        SolidFluidPair {
            r_bi,
            r: r_bi.length(),
            k: 0.5,
            w: 100.0,
            m_i: 0.1,
            rho_i: 1000.0,
            m_b: 0.05,
            a_i: DVec2::ZERO,
        }
    }

    /// Pushes the solid away from the fluid (so the fluid away from the
    /// solid), is finite at and inside the barrier and never attracts.
    #[test]
    fn repulsion_is_finite_and_repulsive_everywhere() {
        let (dx, beta) = (0.01, 2.0);
        let ds = dx / beta;
        let mut prev = f64::INFINITY;
        for n in 0..=400 {
            let r = ds * n as f64 / 100.0; // 0 to 4 ds, through the barrier
            let r_bi = DVec2::new(0.6, 0.8) * r;
            let f = repulsion_eq14(DVec2::splat(5.0), beta, dx, &pair_at(r_bi));
            assert!(f.is_finite(), "not finite at r = {r}");
            if r > 0.0 {
                assert!(f.dot(r_bi) > 0.0, "attracting or zero at r = {r}: {f}");
                assert!(
                    f.length() <= prev * (1.0 + 1e-12),
                    "not monotone at r = {r}"
                );
                prev = f.length();
            } else {
                assert_eq!(f, DVec2::ZERO);
            }
        }
    }

    #[test]
    fn modified_law_scales_x_by_phi_and_adds_the_inertial_term() {
        let (dx, beta) = (0.01, 2.0);
        let p = pair_at(DVec2::new(0.006, 0.008));
        let g = DVec2::new(0.0, -9.81);
        let un = Unmodified {
            alpha: 5.0,
            beta,
            dx,
        }
        .solid_acceleration(&p);
        let md = Modified {
            alpha: 5.0,
            phi: 1.1,
            beta,
            dx,
            body_force: g,
            relative: false,
        }
        .solid_acceleration(&p);
        let extra = g * (100.0 * 0.1 / 1000.0);
        assert!((md.x - 1.1 * un.x).abs() < 1e-12 * un.x.abs());
        assert!((md.y - (un.y + extra.y)).abs() < 1e-12 * un.y.abs());
        assert!(ForceLaw::modified(0.9).validate().is_err());
        assert!(ForceLaw::modified_relative(0.9).validate().is_err());
    }

    /// The relative form is the printed one less its apparent-weight part:
    /// `(b − a_i) − (a_b − a_i) = b − a_b` times `W_bi m_i/ρ_i`, exactly; it
    /// vanishes for water that moves with the solid (at rest beside a resting
    /// wall, or accelerating with an accelerating one), where the printed
    /// form still loads the solid with `b W_bi m_i/ρ_i`.
    #[test]
    fn the_relative_form_drops_the_apparent_weight() {
        let g = DVec2::new(0.0, -9.81);
        let law = |relative| Modified {
            alpha: 5.0,
            phi: 1.1,
            beta: 2.0,
            dx: 0.01,
            body_force: g,
            relative,
        };
        let a_b = DVec2::new(0.7, -2.0);
        let printed = law(false).at_solid(a_b);
        let relative = law(true).at_solid(a_b);
        assert_eq!(printed.body_force, g, "the printed form ignores a_b");
        let mut p = pair_at(DVec2::new(0.006, 0.008));
        p.a_i = DVec2::new(-3.0, 4.0);
        let s = p.w * p.m_i / p.rho_i;
        let diff = printed.solid_acceleration(&p) - relative.solid_acceleration(&p);
        let want = (g - a_b) * s;
        assert!(
            (diff - want).length() < 1e-12 * want.length(),
            "{diff} {want}"
        );
        // Water moving with the solid: only the repulsion is left.
        p.a_i = a_b;
        let rest = relative.solid_acceleration(&p) - relative.repulsion(&p);
        assert!(rest.length() < 1e-15, "{rest}");
        assert_eq!(relative.inertia_reference(), a_b);
        assert_eq!(
            ModifiedConsistent(relative).at_solid(g).inertia_reference(),
            g
        );
    }
}
