//! The zero-order Shepard density filter, the paper's Eq. 7–8.

use crate::Particles;
use rayon::prelude::*;
use sph_kernels::{CubicSpline, GridBox, Kernel, KernelKind, NeighbourList, WendlandC2};

/// Re-initialises the densities with the zero-order Shepard filter,
/// Eq. 7–8: `ρ_i = Σ_j m_j W̃_ij`, `W̃_ij = W_ij / Σ_j W_ij m_j/ρ_j`, where the
/// sums run over the neighbours and `i` itself.
///
/// Writes the new densities into `out` (a gather, so the result does not
/// depend on the thread count); the caller swaps them in.
pub fn shepard_densities(
    kind: KernelKind,
    h: f64,
    particles: &Particles,
    list: &NeighbourList,
    bbox: &GridBox,
    out: &mut Vec<f64>,
) {
    match kind {
        KernelKind::CubicSpline => shepard_with(CubicSpline::new(h), particles, list, bbox, out),
        KernelKind::WendlandC2 => shepard_with(WendlandC2::new(h), particles, list, bbox, out),
    }
}

fn shepard_with<K: Kernel>(
    kernel: K,
    particles: &Particles,
    list: &NeighbourList,
    bbox: &GridBox,
    out: &mut Vec<f64>,
) {
    let (pos, rho, mass) = (&particles.pos, &particles.rho, &particles.mass);
    let support2 = kernel.support_radius().powi(2);
    let w0 = kernel.value(0.0);
    out.clear();
    out.par_extend(
        (0..particles.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|i| {
                let mut num = mass[i] * w0;
                let mut den = mass[i] / rho[i] * w0;
                for &j in list.neighbours(i) {
                    let j = j as usize;
                    let r2 = bbox.min_image(pos[i] - pos[j]).length_squared();
                    if r2 < support2 {
                        let w = kernel.value(r2.sqrt());
                        num += mass[j] * w;
                        den += mass[j] / rho[j] * w;
                    }
                }
                num / den
            }),
    );
}
