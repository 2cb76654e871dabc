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

/// Per-particle quantities computed once per evaluation, before the pair loop.
#[derive(Debug, Clone, Default)]
pub struct PressureFields {
    /// `p_i` from Eq. 9.
    pub p: Vec<f64>,
    /// `(p_i + p_b)/ρ_i²`, with the background pressure `p_b`.
    pub p_rho2: Vec<f64>,
    /// `R_i` of the artificial pressure.
    pub r_art: Vec<f64>,
}

impl PressureFields {
    /// Evaluates the equation of state and the artificial-pressure
    /// coefficients for every particle.
    pub fn update(&mut self, rho: &[f64], eos: &Tait, settings: &FluidSettings) {
        let n = rho.len();
        self.p.resize(n, 0.0);
        self.p_rho2.resize(n, 0.0);
        self.r_art.resize(n, 0.0);
        let ap = &settings.artificial_pressure;
        let p_b = settings.background_pressure;
        (&mut self.p, &mut self.p_rho2, &mut self.r_art)
            .into_par_iter()
            .zip(rho.par_iter())
            .with_min_len(1024)
            .for_each(|((p, p_rho2, r_art), &rho)| {
                *p = eos.pressure(rho);
                *p_rho2 = (*p + p_b) / (rho * rho);
                *r_art = artificial_pressure_coefficient(*p, rho, ap);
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
    let h = settings.h();
    match settings.kernel {
        KernelKind::CubicSpline => with_viscosity(
            CubicSpline::new(h),
            settings,
            particles,
            pressure,
            list,
            bbox,
            rates,
        ),
        KernelKind::WendlandC2 => with_viscosity(
            WendlandC2::new(h),
            settings,
            particles,
            pressure,
            list,
            bbox,
            rates,
        ),
    }
}

fn with_viscosity<K: Kernel>(
    kernel: K,
    settings: &FluidSettings,
    particles: &Particles,
    pressure: &PressureFields,
    list: &NeighbourList,
    bbox: &GridBox,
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
            pair_loop(kernel, visc, consts, particles, pressure, list, bbox, rates)
        }
        Viscosity::Artificial { alpha } => {
            let visc = ArtificialViscosity::new(alpha, settings.c0, h);
            pair_loop(kernel, visc, consts, particles, pressure, list, bbox, rates)
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn pair_loop<K: Kernel, V: ViscousTerm>(
    kernel: K,
    visc: V,
    c: PairConstants,
    particles: &Particles,
    pressure: &PressureFields,
    list: &NeighbourList,
    bbox: &GridBox,
    rates: &mut FluidRates,
) {
    let n = particles.len();
    rates.resize(n);
    let (pos, vel, rho, mass) = (
        &particles.pos,
        &particles.vel,
        &particles.rho,
        &particles.mass,
    );
    rates
        .dvel
        .par_iter_mut()
        .zip(rates.drho.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (dvel, drho))| {
            let (pi, ui, rho_i) = (pos[i], vel[i], rho[i]);
            let (p_rho2_i, r_i) = (pressure.p_rho2[i], pressure.r_art[i]);
            let mut acc = DVec2::ZERO;
            let mut drho_i = 0.0;
            for &j in list.neighbours(i) {
                let j = j as usize;
                let r_ij = bbox.min_image(pi - pos[j]);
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
                let u_ij = ui - vel[j];
                let m_j = mass[j];
                drho_i += continuity_pair(m_j, u_ij, grad_w);
                if c.delta_h_c0 > 0.0 {
                    let rho_h = hydrostatic_density_difference(
                        c.rho0,
                        c.tait_b,
                        c.inv_gamma,
                        -c.gravity.dot(r_ij),
                    );
                    let psi_ji = rho[j] - rho_i - rho_h;
                    drho_i += density_diffusion_pair(
                        c.delta_h_c0,
                        psi_ji,
                        r_ij,
                        r2 + c.eta2,
                        grad_w,
                        m_j / rho[j],
                    );
                }
                let artificial = if c.artificial {
                    (r_i + pressure.r_art[j]) * artificial_pressure_factor(w, c.inv_w_dx, c.n)
                } else {
                    0.0
                };
                acc += pressure_pair(m_j, p_rho2_i, pressure.p_rho2[j], artificial, grad_w);
                acc += visc.pair(&ViscousPair {
                    m_j,
                    rho_i,
                    rho_j: rho[j],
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
