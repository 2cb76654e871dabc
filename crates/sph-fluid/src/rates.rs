//! The fluid's time derivatives: Eq. 3 and Eq. 4 summed over neighbours.

use crate::artificial_pressure::{artificial_pressure_coefficient, artificial_pressure_factor};
use crate::continuity::continuity_pair;
use crate::density_diffusion::{density_diffusion_pair, hydrostatic_density_difference};
use crate::momentum::pressure_pair;
use crate::viscosity::{ArtificialViscosity, LoShao, ViscousPair, ViscousTerm};
use crate::{DensityFilter, FluidSettings, Particles, Tait, Viscosity};
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::{CubicSpline, GridBox, Kernel, KernelKind, NeighbourList, WendlandC2};

/// `du/dt` and `dρ/dt` for every fluid particle (`dr/dt` is the velocity).
#[derive(Debug, Clone, Default)]
pub struct FluidRates {
    /// Accelerations, m/s².
    pub dvel: Vec<DVec2>,
    /// Density rates, kg/(m³ s).
    pub drho: Vec<f64>,
}

impl FluidRates {
    /// Resizes to `n` particles (contents unspecified until evaluated).
    pub fn resize(&mut self, n: usize) {
        self.dvel.resize(n, DVec2::ZERO);
        self.drho.resize(n, 0.0);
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
    /// The pair loop's inputs, one per particle.
    pub packed: Vec<PairInput>,
}

impl PressureFields {
    /// Evaluates the equation of state and the artificial-pressure
    /// coefficients for every particle and packs the pair loop's inputs.
    pub fn update(&mut self, particles: &Particles, eos: &Tait, settings: &FluidSettings) {
        let n = particles.len();
        self.p.resize(n, 0.0);
        self.packed.resize(n, PairInput::default());
        let ap = &settings.artificial_pressure;
        let p_b = settings.background_pressure;
        let (pos, vel, rho, mass) = (
            &particles.pos,
            &particles.vel,
            &particles.rho,
            &particles.mass,
        );
        (&mut self.p, &mut self.packed)
            .into_par_iter()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (p, packed))| {
                let rho = rho[i];
                *p = eos.pressure(rho);
                *packed = PairInput {
                    pos: pos[i],
                    vel: vel[i],
                    rho,
                    mass: mass[i],
                    p_rho2: (*p + p_b) / (rho * rho),
                    r_art: artificial_pressure_coefficient(*p, rho, ap),
                };
            });
    }
}

/// Constants of one evaluation, shared by all pairs.
#[derive(Debug, Clone, Copy)]
struct PairConstants {
    support2: f64,
    gravity: DVec2,
    artificial: bool,
    n: i32,
    inv_w_dx: f64,
    /// `δ h c0` of the δ-SPH term; 0 when it is off.
    delta_h_c0: f64,
    rho0: f64,
    tait_b: f64,
    inv_gamma: f64,
    /// `η² = 0.01 h²`, keeping the δ-SPH term finite for close pairs.
    eta2: f64,
}

/// Evaluates Eq. 3 and Eq. 4 (with gravity) for every particle into `rates`.
///
/// The kernel and viscosity are chosen here, once, and the particle loop is
/// generic over them. The loop is a gather: each particle writes only its own
/// rates, so the result does not depend on the thread count.
pub fn evaluate_fluid_rates(
    settings: &FluidSettings,
    particles: &Particles,
    pressure: &PressureFields,
    list: &NeighbourList,
    bbox: &GridBox,
    rates: &mut FluidRates,
) {
    debug_assert_eq!(
        pressure.packed.len(),
        particles.len(),
        "PressureFields::update was not called"
    );
    let inputs = PairInputs {
        packed: &pressure.packed,
        list,
        bbox,
    };
    let h = settings.h();
    match settings.kernel {
        KernelKind::CubicSpline => with_viscosity(CubicSpline::new(h), settings, inputs, rates),
        KernelKind::WendlandC2 => with_viscosity(WendlandC2::new(h), settings, inputs, rates),
    }
}

/// What the pair loop reads: the packed particles, their neighbours, the box.
#[derive(Clone, Copy)]
struct PairInputs<'a> {
    packed: &'a [PairInput],
    list: &'a NeighbourList,
    bbox: &'a GridBox,
}

fn with_viscosity<K: Kernel>(
    kernel: K,
    settings: &FluidSettings,
    inputs: PairInputs<'_>,
    rates: &mut FluidRates,
) {
    let h = settings.h();
    let consts = PairConstants {
        support2: kernel.support_radius().powi(2),
        gravity: settings.gravity,
        artificial: settings.artificial_pressure.enabled,
        n: settings.artificial_pressure.n,
        inv_w_dx: 1.0 / kernel.value(settings.dx),
        delta_h_c0: match settings.density_filter {
            DensityFilter::DeltaSph { delta } => delta * h * settings.c0,
            _ => 0.0,
        },
        rho0: settings.rho0,
        tait_b: settings.tait_b(),
        inv_gamma: 1.0 / settings.gamma,
        eta2: 0.01 * h * h,
    };
    match settings.viscosity {
        Viscosity::LoShao { eta_over_h } => {
            let visc = LoShao::new(settings.nu, eta_over_h, h);
            with_exponent(kernel, visc, consts, inputs, rates)
        }
        Viscosity::Artificial { alpha } => {
            let visc = ArtificialViscosity::new(alpha, settings.c0, h);
            with_exponent(kernel, visc, consts, inputs, rates)
        }
    }
}

/// The paper's artificial-pressure exponent `n = 4` gets a loop of its own,
/// where `f^4` compiles to two multiplications.
fn with_exponent<K: Kernel, V: ViscousTerm>(
    kernel: K,
    visc: V,
    c: PairConstants,
    inputs: PairInputs<'_>,
    rates: &mut FluidRates,
) {
    if c.n == 4 {
        pair_loop::<K, V, 4>(kernel, visc, c, inputs, rates)
    } else {
        pair_loop::<K, V, 0>(kernel, visc, c, inputs, rates)
    }
}

/// The pair loop; `N` is the artificial-pressure exponent when it is known
/// at compile time, 0 for "read it from `c.n`".
fn pair_loop<K: Kernel, V: ViscousTerm, const N: u32>(
    kernel: K,
    visc: V,
    c: PairConstants,
    inputs: PairInputs<'_>,
    rates: &mut FluidRates,
) {
    let PairInputs { packed, list, bbox } = inputs;
    rates.resize(packed.len());
    rates
        .dvel
        .par_iter_mut()
        .zip(rates.drho.par_iter_mut())
        .zip(packed.par_iter())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, ((dvel, drho), a))| {
            let mut acc = DVec2::ZERO;
            let mut drho_i = 0.0;
            for &j in list.neighbours(i) {
                let b = &packed[j as usize];
                let r_ij = bbox.min_image(a.pos - b.pos);
                let r2 = r_ij.length_squared();
                if r2 >= c.support2 {
                    continue;
                }
                let r = r2.sqrt();
                let (w, dw) = kernel.value_and_derivative(r);
                let grad_w = if r > 0.0 {
                    r_ij * (dw / r)
                } else {
                    DVec2::ZERO
                };
                let u_ij = a.vel - b.vel;
                let m_j = b.mass;
                drho_i += continuity_pair(m_j, u_ij, grad_w);
                if c.delta_h_c0 > 0.0 {
                    let rho_h = hydrostatic_density_difference(
                        c.rho0,
                        c.tait_b,
                        c.inv_gamma,
                        -c.gravity.dot(r_ij),
                    );
                    let psi_ji = b.rho - a.rho - rho_h;
                    drho_i += density_diffusion_pair(
                        c.delta_h_c0,
                        psi_ji,
                        r_ij,
                        r2 + c.eta2,
                        grad_w,
                        m_j / b.rho,
                    );
                }
                let artificial = if c.artificial {
                    let n = if N > 0 { N as i32 } else { c.n };
                    (a.r_art + b.r_art) * artificial_pressure_factor(w, c.inv_w_dx, n)
                } else {
                    0.0
                };
                acc += pressure_pair(m_j, a.p_rho2, b.p_rho2, artificial, grad_w);
                acc += visc.pair(&ViscousPair {
                    m_j,
                    rho_i: a.rho,
                    rho_j: b.rho,
                    r_ij,
                    r2,
                    u_ij,
                    grad_w,
                });
            }
            *dvel = acc + c.gravity;
            *drho = drho_i;
        });
}
