//! Particle shifting (Lind et al. 2012), an optional regulariser of the
//! particle distribution. It is not part of the paper's scheme and is off by
//! default.

use crate::Particles;
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::{CubicSpline, GridBox, Kernel, KernelKind, NeighbourList, WendlandC2};

/// The fluid's particle concentration gradient, Lind et al. (2012) Eq. 7:
/// `∇C_i = Σ_j (m_j/ρ_j) ∇_i W_ij`, one entry per particle into `out`.
/// Walls add their own share through
/// [`Coupling::add_concentration_gradient`](crate::Coupling::add_concentration_gradient).
pub fn concentration_gradient(
    kind: KernelKind,
    h: f64,
    particles: &Particles,
    list: &NeighbourList,
    bbox: &GridBox,
    out: &mut Vec<DVec2>,
) {
    match kind {
        KernelKind::CubicSpline => gradient_with(CubicSpline::new(h), particles, list, bbox, out),
        KernelKind::WendlandC2 => gradient_with(WendlandC2::new(h), particles, list, bbox, out),
    }
}

/// The shifting diffusivity of Lind et al. (2012), their Eq. 8,
/// `D = A h U_max dt`: the displacement is `δr_i = −D ∇C_i`.
///
/// Particles drift down the gradient of the particle concentration `C`,
/// which undoes the clustering and stretching a shear flow imposes on the
/// particle arrangement. Lind et al. scale `D` with the particle's own
/// speed; that vanishes at stagnation points, which is exactly where a
/// strain flow stretches the arrangement most, so `D` uses the largest speed
/// in the flow, as Xu et al. (2009) do.
pub fn shifting_diffusivity(a: f64, h: f64, dt: f64, particles: &Particles) -> f64 {
    let u_max = particles
        .vel
        .par_iter()
        .map(|u| u.length_squared())
        .reduce(|| 0.0, f64::max)
        .sqrt();
    a * h * u_max * dt
}

fn gradient_with<K: Kernel>(
    kernel: K,
    particles: &Particles,
    list: &NeighbourList,
    bbox: &GridBox,
    out: &mut Vec<DVec2>,
) {
    let (pos, rho, mass) = (&particles.pos, &particles.rho, &particles.mass);
    let support2 = kernel.support_radius().powi(2);
    out.clear();
    out.par_extend(
        (0..particles.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|i| {
                let mut grad_c = DVec2::ZERO;
                for &j in list.neighbours(i) {
                    let j = j as usize;
                    let r_ij = bbox.min_image(pos[i] - pos[j]);
                    let r2 = r_ij.length_squared();
                    if r2 < support2 {
                        grad_c += kernel.gradient(r_ij, r2.sqrt()) * (mass[j] / rho[j]);
                    }
                }
                grad_c
            }),
    );
}
