//! The fluid's physical constants and numerical choices, as a case file names them.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use sph_kernels::KernelKind;

/// Everything the fluid solver needs to know that is not particle data.
///
/// Every field has a default (the paper's choices for water), so a case
/// names only what it changes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidSettings {
    /// Initial particle spacing `dx` (the paper's `dp`), m.
    pub dx: f64,
    /// Smoothing length over spacing, `h = h_over_dx · dx` (paper: 1.33).
    pub h_over_dx: f64,
    /// Reference density `ρ0`, kg/m³ (Eq. 9).
    pub rho0: f64,
    /// Numerical sound speed `c0`, m/s (Eq. 9); at least 10 × the largest
    /// expected flow speed.
    pub c0: f64,
    /// Tait exponent `γ` (Eq. 9).
    pub gamma: f64,
    /// Background pressure `p_b`, Pa, added to Eq. 9 in the momentum
    /// equation (0 in the paper). A uniform pressure exerts no force in the
    /// continuum, but in SPH it keeps particles ordered in flows without a
    /// free surface (Morris et al. 1997; Adami et al. 2013). Never use it
    /// with a free surface, where it would push particles apart.
    pub background_pressure: f64,
    /// Kinematic viscosity `ν`, m²/s (Eq. 10).
    pub nu: f64,
    /// Body force per unit mass, m/s².
    pub gravity: DVec2,
    /// Smoothing kernel.
    pub kernel: KernelKind,
    /// Viscous term of Eq. 4.
    pub viscosity: Viscosity,
    /// Monaghan's (2000) artificial pressure in Eq. 4.
    pub artificial_pressure: ArtificialPressure,
    /// Density re-initialisation, Eq. 7–8.
    pub density_filter: DensityFilter,
    /// Optional particle shifting after each step (not in the paper; off).
    pub shifting: Shifting,
    /// Time integrator.
    pub integrator: IntegratorKind,
    /// Time-step limits.
    pub time_step: TimeStepLimits,
    /// Verlet skin of the neighbour list, in units of `h`. A list built with
    /// radius `2h + skin` serves every stage until some particle has moved
    /// `skin/2`.
    pub neighbour_skin_over_h: f64,
    /// The floating-point precision of the fluid's pair loop (Eq. 3–4 and
    /// the viscous term): `F64` (the default) or `F32`, faster on CPUs
    /// without AVX-512 (docs/perf-log/2026-12.md, step 15).
    pub pair_precision: PairPrecision,
    /// How the `f64` pair loop visits the pairs: `Gather` (the default)
    /// evaluates each pair from both sides, `EachPairOnce` once, its terms
    /// given to both particles (docs/perf-log/2026-12.md, step 22).
    pub pair_loop: PairLoop,
    /// The lowest density the integrators' stage updates give a particle,
    /// as a fraction of `ρ0` (not the paper's; `None`, no floor, by
    /// default). Eq. 3 has no lower bound: a small droplet torn from the
    /// flow can thin without limit while the Tait pressure holds it at
    /// `−B`, and the `p/ρ²` of Eq. 4 then grows until the run blows up
    /// (docs/validation.md, "Walls and bodies"). Weakly compressible water
    /// stays within a few percent of `ρ0`, so a floor such as 0.7 acts only
    /// on such droplets; where it never acts, the results are the same bits
    /// as without it.
    pub density_floor: Option<f64>,
}

impl Default for FluidSettings {
    fn default() -> Self {
        Self {
            dx: 0.01,
            h_over_dx: 1.33,
            rho0: 1000.0,
            c0: 20.0,
            gamma: 7.0,
            background_pressure: 0.0,
            nu: 1.0e-6,
            gravity: DVec2::new(0.0, -9.81),
            kernel: KernelKind::CubicSpline,
            viscosity: Viscosity::default(),
            artificial_pressure: ArtificialPressure::default(),
            density_filter: DensityFilter::default(),
            shifting: Shifting::None,
            integrator: IntegratorKind::Rk4,
            time_step: TimeStepLimits::default(),
            neighbour_skin_over_h: 0.2,
            pair_precision: PairPrecision::F64,
            pair_loop: PairLoop::Gather,
            density_floor: None,
        }
    }
}

impl FluidSettings {
    /// The smoothing length `h`.
    pub fn h(&self) -> f64 {
        self.h_over_dx * self.dx
    }

    /// The Tait stiffness `B = c0² ρ0 / γ` (Eq. 9).
    pub fn tait_b(&self) -> f64 {
        self.c0 * self.c0 * self.rho0 / self.gamma
    }

    /// `δ h c0` of the δ-SPH term (Molteni & Colagrossi 2009, Eq. 9), 0 when
    /// the density filter is not [`DensityFilter::DeltaSph`]. The pair loops
    /// add the term, and the loop plan keeps the SIMD loops out, only where
    /// it is not 0.
    pub fn delta_h_c0(&self) -> f64 {
        match self.density_filter {
            DensityFilter::DeltaSph { delta } => delta * self.h() * self.c0,
            _ => 0.0,
        }
    }

    /// The density floor in kg/m³ ([`FluidSettings::density_floor`] times
    /// `ρ0`), or −∞ without one.
    pub fn min_density(&self) -> f64 {
        self.density_floor
            .map_or(f64::NEG_INFINITY, |f| f * self.rho0)
    }

    /// The mass of a fluid particle on a square lattice of spacing `dx`.
    pub fn particle_mass(&self) -> f64 {
        self.rho0 * self.dx * self.dx
    }

    /// Checks the settings, returning the name of the first bad field and why.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let positive = [
            ("dx", self.dx),
            ("h_over_dx", self.h_over_dx),
            ("rho0", self.rho0),
            ("c0", self.c0),
            ("gamma", self.gamma),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((name, format!("must be finite and positive, got {v}")));
            }
        }
        if !(self.nu.is_finite() && self.nu >= 0.0) {
            return Err((
                "nu",
                format!("must be finite and non-negative, got {}", self.nu),
            ));
        }
        if !(self.background_pressure.is_finite() && self.background_pressure >= 0.0) {
            return Err((
                "background_pressure",
                format!(
                    "must be finite and non-negative, got {}",
                    self.background_pressure
                ),
            ));
        }
        if !self.gravity.is_finite() {
            return Err(("gravity", format!("must be finite, got {}", self.gravity)));
        }
        if !(self.neighbour_skin_over_h.is_finite() && self.neighbour_skin_over_h >= 0.0) {
            return Err((
                "neighbour_skin_over_h",
                format!(
                    "must be finite and non-negative, got {}",
                    self.neighbour_skin_over_h
                ),
            ));
        }
        if let Some(f) = self.density_floor
            && !(f.is_finite() && f > 0.0 && f < 1.0)
        {
            return Err((
                "density_floor",
                format!("must be a fraction of rho0 between 0 and 1, got {f}"),
            ));
        }
        self.viscosity.validate()?;
        self.artificial_pressure.validate()?;
        if let Shifting::Lind { a, .. } = self.shifting
            && !(a.is_finite() && a >= 0.0)
        {
            return Err((
                "shifting.a",
                format!("must be finite and non-negative, got {a}"),
            ));
        }
        if let Shifting::Lind {
            max_shift_over_dx: Some(m),
            ..
        } = self.shifting
            && !(m.is_finite() && m > 0.0)
        {
            return Err((
                "shifting.max_shift_over_dx",
                format!("must be finite and positive, got {m}"),
            ));
        }
        if let DensityFilter::Shepard { every: 0 }
        | DensityFilter::HydrostaticShepard { every: 0 } = self.density_filter
        {
            return Err(("density_filter.every", "must be at least 1".into()));
        }
        if let DensityFilter::DeltaSph { delta } = self.density_filter
            && !(delta.is_finite() && delta >= 0.0)
        {
            return Err((
                "density_filter.delta",
                format!("must be finite and non-negative, got {delta}"),
            ));
        }
        self.time_step.validate()
    }
}

/// The viscous term of the momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Viscosity {
    /// Lo & Shao (2002) laminar viscosity, the paper's Eq. 10, with the
    /// physical `ν`. `η = eta_over_h · h` (paper: 0.1).
    LoShao {
        /// `η / h`.
        eta_over_h: f64,
    },
    /// Monaghan's (1992) artificial viscosity with coefficient `α`
    /// (`ν` is then unused).
    Artificial {
        /// `α`, typically 0.01–0.1.
        alpha: f64,
    },
}

impl Default for Viscosity {
    fn default() -> Self {
        Viscosity::LoShao { eta_over_h: 0.1 }
    }
}

impl Viscosity {
    fn validate(&self) -> Result<(), (&'static str, String)> {
        match *self {
            Viscosity::LoShao { eta_over_h } if !(eta_over_h.is_finite() && eta_over_h > 0.0) => {
                Err((
                    "viscosity.eta_over_h",
                    format!("must be finite and positive, got {eta_over_h}"),
                ))
            }
            Viscosity::Artificial { alpha } if !(alpha.is_finite() && alpha >= 0.0) => Err((
                "viscosity.alpha",
                format!("must be finite and non-negative, got {alpha}"),
            )),
            _ => Ok(()),
        }
    }
}

/// Monaghan's (2000) artificial pressure: an extra repulsion `R_ij f_ij^n`
/// in Eq. 4, with `f_ij = W(r_ij)/W(dx)`, against the tensile instability.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArtificialPressure {
    /// Switch it off entirely.
    pub enabled: bool,
    /// The exponent `n` (paper: 4).
    pub n: i32,
    /// `ε` for a particle in tension, `p < 0` (paper: 0.2).
    pub eps_negative: f64,
    /// `ε` for a particle in compression, `p ≥ 0` (paper: 0.01).
    pub eps_positive: f64,
}

impl Default for ArtificialPressure {
    fn default() -> Self {
        Self {
            enabled: true,
            n: 4,
            eps_negative: 0.2,
            eps_positive: 0.01,
        }
    }
}

impl ArtificialPressure {
    fn validate(&self) -> Result<(), (&'static str, String)> {
        if self.n < 1 {
            return Err((
                "artificial_pressure.n",
                format!("must be at least 1, got {}", self.n),
            ));
        }
        for (name, v) in [
            ("artificial_pressure.eps_negative", self.eps_negative),
            ("artificial_pressure.eps_positive", self.eps_positive),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err((name, format!("must be finite and non-negative, got {v}")));
            }
        }
        Ok(())
    }
}

/// How the density noise of weak compressibility is kept down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum DensityFilter {
    /// No filter.
    None,
    /// The zero-order Shepard filter of Eq. 7–8 every `every` steps (paper: 20).
    Shepard {
        /// Steps between filters.
        every: u32,
    },
    /// Not the paper's: the Shepard filter of the density's departure from
    /// hydrostatics, every `every` steps (`shepard.rs`). A column at rest is
    /// left alone, so the kernel truncated at a free surface or by a wall
    /// does not bias the densities there as Eq. 7–8 does.
    HydrostaticShepard {
        /// Steps between filters.
        every: u32,
    },
    /// δ-SPH density diffusion in the continuity equation (not the paper's):
    /// Molteni & Colagrossi (2009) with the hydrostatic correction of
    /// Fourtakas et al. (2019); see `density_diffusion.rs`.
    DeltaSph {
        /// The dimensionless coefficient `δ` (0.1 is the usual value).
        delta: f64,
    },
}

impl Default for DensityFilter {
    fn default() -> Self {
        DensityFilter::Shepard { every: 20 }
    }
}

/// Particle shifting, an optional regulariser of the particle arrangement.
///
/// The paper does not shift particles; this exists for flows without a free
/// surface where plain WCSPH's particle disorder dominates the result (the
/// Taylor–Green vortex, see `docs/validation.md`). It has no free-surface
/// treatment: do not use it on flows with a free surface.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shifting {
    /// No shifting (the paper's scheme).
    #[default]
    None,
    /// Lind et al. (2012): `δr = −A h U_max dt ∇C` after every step.
    Lind {
        /// The dimensionless coefficient `A` (Lind et al. suggest 1–6; 2 here).
        a: f64,
        /// The longest shift of one step, in units of `dx` (none by default).
        /// A large `A` moves particles next to a wall by a sizeable part of a
        /// spacing in one step, through the repulsion; a cap keeps the shift
        /// a correction.
        #[serde(default)]
        max_shift_over_dx: Option<f64>,
    },
}

/// The precision of the fluid's pair arithmetic.
///
/// ```ron
/// pair_precision: F32
/// ```
///
/// With `F32` the pair loop reads each particle's inputs rounded to `f32`
/// (positions relative to the domain's lower corner) and sums each
/// neighbour's terms in `f32`; the per-particle totals, the time
/// integration, the equation of state and the bodies stay `f64`. Rounding
/// a position to `f32` moves a particle by at most 6e-8 of its distance
/// from the corner, far below its spacing in any practical case, and every
/// pair sees the same rounded positions, so Newton's third law holds pair
/// by pair as before.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum PairPrecision {
    /// Double precision throughout (the default).
    #[default]
    F64,
    /// Single precision for the pair loop only.
    F32,
}

/// How the `f64` pair loop of Eq. 3 and Eq. 4 visits the pairs. Both give
/// the same sums up to rounding: the terms are the same, added in another
/// order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum PairLoop {
    /// Each particle gathers its terms from all its neighbours, so every
    /// pair is evaluated twice (the default).
    #[default]
    Gather,
    /// Each pair once, by the particle with the lower index, whose terms
    /// go to both particles (Newton's third law holds pair by pair): half
    /// the arithmetic. Used where the gather's SIMD blocks are (`F64`, a
    /// box without periodicity, no δ-SPH); the gather elsewhere.
    EachPairOnce,
}

/// The time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum IntegratorKind {
    /// Classical fourth-order Runge–Kutta, four evaluations a step (the paper's).
    #[default]
    Rk4,
    /// Symplectic position Verlet (Leimkuhler et al. 1996, as in
    /// DualSPHysics), two evaluations a step and second order: not the
    /// paper's, and so never the default (docs/fluid.md).
    Symplectic,
}

impl IntegratorKind {
    /// RK4's weights of its four stages in the step's mean load.
    const RK4_LOAD_WEIGHTS: [f64; 4] = [1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0];
    /// The symplectic step moves the velocities by its second (midpoint)
    /// evaluation only.
    const SYMPLECTIC_LOAD_WEIGHTS: [f64; 2] = [0.0, 1.0];

    /// Rate evaluations a step.
    pub fn stages(self) -> usize {
        self.load_weights().len()
    }

    /// The weight of each evaluation's load (a body's fluid force) in the
    /// load that changes the momentum over the whole step. They add up
    /// to 1.
    pub fn load_weights(self) -> &'static [f64] {
        match self {
            Self::Rk4 => &Self::RK4_LOAD_WEIGHTS,
            Self::Symplectic => &Self::SYMPLECTIC_LOAD_WEIGHTS,
        }
    }
}

/// The time-step limits (Monaghan 1992; Morris et al. 1997):
/// `dt = min(cfl · h/(c0 + |u|max), force · √(h/|a|max), viscous · h²/ν)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeStepLimits {
    /// Acoustic Courant number.
    pub cfl: f64,
    /// Force-limit coefficient.
    pub force: f64,
    /// Viscous-diffusion coefficient.
    pub viscous: f64,
    /// A fixed step in seconds that overrides the limits (for convergence
    /// studies); the limits are still checked and reported.
    pub fixed: Option<f64>,
}

impl Default for TimeStepLimits {
    fn default() -> Self {
        Self {
            cfl: 0.25,
            force: 0.25,
            viscous: 0.125,
            fixed: None,
        }
    }
}

impl TimeStepLimits {
    fn validate(&self) -> Result<(), (&'static str, String)> {
        for (name, v) in [
            ("time_step.cfl", self.cfl),
            ("time_step.force", self.force),
            ("time_step.viscous", self.viscous),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err((name, format!("must be finite and positive, got {v}")));
            }
        }
        match self.fixed {
            Some(dt) if !(dt.is_finite() && dt > 0.0) => Err((
                "time_step.fixed",
                format!("must be finite and positive, got {dt}"),
            )),
            _ => Ok(()),
        }
    }
}
