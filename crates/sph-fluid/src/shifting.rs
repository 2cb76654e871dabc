//! Particle shifting (Lind et al. 2012), an optional regulariser of the
//! particle distribution. It is not part of the paper's scheme and is off by
//! default.

use crate::Particles;
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::{CubicSpline, GridBox, Kernel, KernelKind, NeighbourList, WendlandC2};

/// The shifting displacement of Lind et al. (2012), their Eq. 8:
/// `δr_i = −D ∇C_i`, `∇C_i = Σ_j (m_j/ρ_j) ∇_i W_ij`, with
/// `D = A h U_max dt`.
///
/// Particles drift down the gradient of the particle concentration `C`,
/// which undoes the clustering and stretching a shear flow imposes on the
/// particle arrangement. Lind et al. scale `D` with the particle's own
/// speed; that vanishes at stagnation points, which is exactly where a
/// strain flow stretches the arrangement most, so `D` uses the largest speed
/// in the flow, as Xu et al. (2009) do. Writes one displacement per particle
/// into `out`.
#[allow(clippy::too_many_arguments)]
pub fn shifting_displacements(
    kind: KernelKind,
    h: f64,
    a: f64,
    dt: f64,
    particles: &Particles,
    list: &NeighbourList,
    bbox: &GridBox,
    out: &mut Vec<DVec2>,
) {
    match kind {
        KernelKind::CubicSpline => {
            shift_with(CubicSpline::new(h), a, dt, particles, list, bbox, out)
        }
        KernelKind::WendlandC2 => shift_with(WendlandC2::new(h), a, dt, particles, list, bbox, out),
    }
}

fn shift_with<K: Kernel>(
    kernel: K,
    a: f64,
    dt: f64,
    particles: &Particles,
    list: &NeighbourList,
    bbox: &GridBox,
    out: &mut Vec<DVec2>,
) {
    let (pos, vel, rho, mass) = (
        &particles.pos,
        &particles.vel,
        &particles.rho,
        &particles.mass,
    );
    let support2 = kernel.support_radius().powi(2);
    let h = kernel.h();
    let u_max = vel
        .par_iter()
        .map(|u| u.length_squared())
        .reduce(|| 0.0, f64::max)
        .sqrt();
    let d = a * h * u_max * dt;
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
                -d * grad_c
            }),
    );
}
