//! What the pair loops read and write, apart from the loops themselves:
//! each particle's packed inputs (`f64` and `f32`), the constants of an
//! evaluation, and the rates the loops sum into. `rates.rs` dispatches to
//! the loops; the loops and the integrator take their types from here.

use crate::artificial_pressure::artificial_pressure_coefficient;
use crate::fluid_pair::{ArtificialTerm, DiffusionTerm, PairParticle};
use crate::loop_plan::{Blocks, LoopPlan};
use crate::{FluidSettings, PairPrecision, Particles, Tait};
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::{GridBox, Kernel, Lane, NeighbourList};

/// `du/dt` and `dρ/dt` for every fluid particle (`dr/dt` is the velocity).
#[derive(Debug, Clone, Default)]
pub struct FluidRates {
    /// Accelerations, m/s².
    pub dvel: Vec<DVec2>,
    /// Density rates, kg/(m³ s).
    pub drho: Vec<f64>,
    /// The rows [`PairLoop::EachPairOnce`] sums in, kept between
    /// evaluations so that one allocates nothing.
    ///
    /// [`PairLoop::EachPairOnce`]: crate::PairLoop::EachPairOnce
    pub(crate) rows: Vec<RateRow>,
    /// The loop the last evaluation ran; none before the first.
    pub(crate) plan: Option<LoopPlan>,
}

/// One particle's `(du/dt, dv/dt, dρ/dt, 0)`, 32 bytes and aligned to
/// them, so that [`PairLoop::EachPairOnce`] adds a neighbour's share with
/// one 256-bit load, add and store.
///
/// [`PairLoop::EachPairOnce`]: crate::PairLoop::EachPairOnce
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct RateRow(pub [f64; 4]);

impl FluidRates {
    /// Resizes to `n` particles (contents unspecified until evaluated).
    pub fn resize(&mut self, n: usize) {
        self.dvel.resize(n, DVec2::ZERO);
        self.drho.resize(n, 0.0);
    }

    /// The pair loop the last evaluation ran ([`LoopPlan::choose`]); none
    /// before the first.
    pub fn plan(&self) -> Option<LoopPlan> {
        self.plan
    }
}

/// One particle's inputs to the pair loop, packed into one 64-byte cache
/// line so that a neighbour costs one load and one bounds check.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(64))]
pub struct PairInput {
    /// Position.
    pub pos: DVec2,
    /// Velocity.
    pub vel: DVec2,
    /// Density.
    pub rho: f64,
    /// Mass.
    pub mass: f64,
    /// `(p + p_b)/ρ²`, with the background pressure `p_b`.
    pub p_rho2: f64,
    /// `R` of the artificial pressure.
    pub r_art: f64,
}

/// Per-particle quantities computed once per evaluation, before the pair loop.
#[derive(Debug, Clone, Default)]
pub struct PressureFields {
    /// `p_i` from Eq. 9.
    pub p: Vec<f64>,
    /// The pair loop's inputs, one per particle ([`PairPrecision::F64`];
    /// empty otherwise).
    pub packed: Vec<PairInput>,
    /// The same rounded to `f32` ([`PairPrecision::F32`]; empty otherwise).
    pub packed32: Vec<PairInput32>,
}

impl PressureFields {
    /// Evaluates the equation of state and the artificial-pressure
    /// coefficients for every particle and packs the pair loop's inputs in
    /// the settings' precision, `f32` positions taken from `origin` (the
    /// box's lower corner).
    pub fn update(
        &mut self,
        particles: &Particles,
        eos: &Tait,
        settings: &FluidSettings,
        origin: DVec2,
    ) {
        let n = particles.len();
        self.p.resize(n, 0.0);
        let ap = &settings.artificial_pressure;
        let p_b = settings.background_pressure;
        let (pos, vel, rho, mass) = (
            &particles.pos,
            &particles.vel,
            &particles.rho,
            &particles.mass,
        );
        let pack = |i: usize| pack_particle(pos[i], vel[i], rho[i], mass[i], eos, ap, p_b);
        match settings.pair_precision {
            PairPrecision::F64 => {
                self.packed32.clear();
                fill(&mut self.p, &mut self.packed, n, pack);
            }
            PairPrecision::F32 => {
                self.packed.clear();
                fill(&mut self.p, &mut self.packed32, n, |i| {
                    let (pressure, input) = pack(i);
                    (pressure, PairInput32::new(&input, origin))
                });
            }
        }
    }
}

/// Sets `p[i]` and `packed[i]` to `pack(i)` for each of `n` particles, in parallel.
fn fill<T: Send + Default + Clone>(
    p: &mut [f64],
    packed: &mut Vec<T>,
    n: usize,
    pack: impl Fn(usize) -> (f64, T) + Sync,
) {
    packed.resize(n, T::default());
    (p, packed.as_mut_slice())
        .into_par_iter()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, (p, packed))| (*p, *packed) = pack(i));
}

/// One particle's pressure (Eq. 9) and pair-loop inputs, with the
/// background pressure `p_b`.
#[inline]
pub fn pack_particle(
    pos: DVec2,
    vel: DVec2,
    rho: f64,
    mass: f64,
    eos: &Tait,
    ap: &crate::ArtificialPressure,
    p_b: f64,
) -> (f64, PairInput) {
    let p = eos.pressure(rho);
    let packed = PairInput {
        pos,
        vel,
        rho,
        mass,
        p_rho2: (p + p_b) / (rho * rho),
        r_art: artificial_pressure_coefficient(p, rho, ap),
    };
    (p, packed)
}

/// Constants of one evaluation, shared by all pairs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairConstants {
    pub(crate) gravity: DVec2,
    pub(crate) artificial: bool,
    pub(crate) n: i32,
    pub(crate) inv_w_dx: f64,
    /// `δ h c0` of the δ-SPH term; 0 when it is off.
    pub(crate) delta_h_c0: f64,
    pub(crate) rho0: f64,
    pub(crate) tait_b: f64,
    pub(crate) inv_gamma: f64,
    /// `η² = 0.01 h²`, keeping the δ-SPH term finite for close pairs.
    pub(crate) eta2: f64,
}

impl PairConstants {
    /// The artificial pressure's constants, with the exponent `N` where it
    /// is known at compile time (0: `n`).
    #[inline(always)]
    pub(crate) fn artificial_term<const N: u32>(&self) -> ArtificialTerm<f64> {
        ArtificialTerm {
            on: self.artificial,
            inv_w_dx: self.inv_w_dx,
            n: if N > 0 { N } else { self.n.unsigned_abs() },
        }
    }

    /// The δ-SPH term's constants, `None` when it is off.
    #[inline(always)]
    pub(crate) fn diffusion_term(&self) -> Option<DiffusionTerm<f64>> {
        (self.delta_h_c0 > 0.0).then_some(DiffusionTerm {
            delta_h_c0: self.delta_h_c0,
            rho0: self.rho0,
            tait_b: self.tait_b,
            inv_gamma: self.inv_gamma,
            gravity: (self.gravity.x, self.gravity.y),
            eta2: self.eta2,
        })
    }
}

/// [`PairInput`] rounded to `f32`, with the position relative to the
/// domain's lower corner: 32 bytes, one AVX2 register.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(32))]
pub struct PairInput32 {
    /// Position relative to the domain's lower corner, x.
    pub x: f32,
    /// Position relative to the domain's lower corner, y.
    pub y: f32,
    /// Velocity x.
    pub vx: f32,
    /// Velocity y.
    pub vy: f32,
    /// Density.
    pub rho: f32,
    /// Mass.
    pub mass: f32,
    /// `(p + p_b)/ρ²`.
    pub p_rho2: f32,
    /// `R` of the artificial pressure.
    pub r_art: f32,
}

impl PairInput32 {
    /// `input` rounded to `f32`, its position taken from `origin`.
    #[inline]
    pub fn new(input: &PairInput, origin: DVec2) -> Self {
        let rel = input.pos - origin;
        Self {
            x: rel.x as f32,
            y: rel.y as f32,
            vx: input.vel.x as f32,
            vy: input.vel.y as f32,
            rho: input.rho as f32,
            mass: input.mass as f32,
            p_rho2: input.p_rho2 as f32,
            r_art: input.r_art as f32,
        }
    }
}

/// What the pair loop reads: the packed particles, their neighbours, the
/// box, and the blocks each pair once takes them in when the plan is that.
#[derive(Clone, Copy)]
pub(crate) struct PairInputs<'a> {
    pub(crate) packed: &'a [PairInput],
    pub(crate) list: &'a NeighbourList,
    pub(crate) bbox: &'a GridBox,
    pub(crate) blocks: Option<Blocks>,
}

/// The constants of one evaluation with `settings` and `kernel`.
pub(crate) fn pair_constants<K: Kernel>(settings: &FluidSettings, kernel: &K) -> PairConstants {
    let h = settings.h();
    PairConstants {
        gravity: settings.gravity,
        artificial: settings.artificial_pressure.enabled,
        n: settings.artificial_pressure.n,
        inv_w_dx: 1.0 / kernel.value(settings.dx),
        delta_h_c0: settings.delta_h_c0(),
        rho0: settings.rho0,
        tait_b: settings.tait_b(),
        inv_gamma: 1.0 / settings.gamma,
        eta2: 0.01 * h * h,
    }
}

impl<T: Lane> PairParticle<T> {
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

impl From<&PairInput32> for PairParticle<f32> {
    #[inline(always)]
    fn from(p: &PairInput32) -> Self {
        Self {
            x: p.x,
            y: p.y,
            vx: p.vx,
            vy: p.vy,
            rho: p.rho,
            mass: p.mass,
            p_rho2: p.p_rho2,
            r_art: p.r_art,
        }
    }
}
