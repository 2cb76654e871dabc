//! The zero-order Shepard density filter, the paper's Eq. 7–8, and its
//! variant on the density's departure from hydrostatics.

use crate::{FluidSettings, Particles, Tait};
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::{CubicSpline, GridBox, Kernel, KernelKind, NeighbourList, WendlandC2};

/// The two sums of the zero-order Shepard filter for one particle, Eq. 7–8:
/// `Σ_j m_j W_ij` and `Σ_j (m_j/ρ_j) W_ij`; their ratio is the new density.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShepardSum {
    /// `Σ_j m_j W_ij` (with the hydrostatic correction, if any).
    pub mass_w: f64,
    /// `Σ_j (m_j/ρ_j) W_ij`.
    pub volume_w: f64,
}

impl ShepardSum {
    /// Adds a neighbour of mass `m` and density `rho` at kernel weight `w`.
    #[inline]
    pub fn add(&mut self, m: f64, rho: f64, w: f64) {
        self.mass_w += m * w;
        self.volume_w += m / rho * w;
    }

    /// Eq. 7–8: `ρ_i = Σ_j m_j W̃_ij` with `W̃_ij = W_ij / Σ_j W_ij m_j/ρ_j`.
    pub fn density(&self) -> f64 {
        self.mass_w / self.volume_w
    }
}

/// The zero-order Shepard filter's sums, Eq. 7–8, over each particle's
/// fluid neighbours and itself, into `out` (a gather, so the result does not
/// depend on the thread count). A coupling may add the walls' share
/// ([`Coupling::add_shepard_sums`](crate::Coupling::add_shepard_sums)) before
/// [`ShepardSum::density`] gives the new densities.
///
/// With `hydrostatic`, the filter acts on the density's departure from
/// hydrostatics instead (not the paper's):
/// `ρ_i = Σ_j (ρ_j − ρ^H_ji) (m_j/ρ_j) W_ij / Σ_j (m_j/ρ_j) W_ij`, with
/// `ρ^H_ji` the density difference of water at rest from `i` to `j`
/// ([`Hydrostatic`]; the idea is δ-SPH's, Fourtakas et al. 2019). Eq. 7–8
/// is the same sum without `ρ^H_ji`; where the kernel is truncated, at a
/// free surface or a wall the filter does not see, it averages the density
/// of water at other depths. With the correction a column at rest keeps its
/// densities exactly.
pub fn shepard_sums(
    kind: KernelKind,
    h: f64,
    hydrostatic: Option<Hydrostatic>,
    particles: &Particles,
    list: &NeighbourList,
    bbox: &GridBox,
    out: &mut Vec<ShepardSum>,
) {
    match kind {
        KernelKind::CubicSpline => {
            shepard_with(CubicSpline::new(h), hydrostatic, particles, list, bbox, out)
        }
        KernelKind::WendlandC2 => {
            shepard_with(WendlandC2::new(h), hydrostatic, particles, list, bbox, out)
        }
    }
}

/// What the hydrostatic density difference needs: the equation of state,
/// `ρ0` and gravity.
#[derive(Debug, Clone, Copy)]
pub struct Hydrostatic {
    eos: Tait,
    rho0: f64,
    gravity: DVec2,
}

impl Hydrostatic {
    /// The fluid's constants.
    pub fn of(s: &FluidSettings) -> Self {
        Self {
            eos: Tait::new(s.rho0, s.c0, s.gamma),
            rho0: s.rho0,
            gravity: s.gravity,
        }
    }

    /// `ρ^H_ji`: the Tait density at `p_i + ρ0 g·r_ji` less `ρ_i`, for
    /// `r_ji = r_j − r_i` and `p_i` the pressure of `ρ_i` (Eq. 9). It is the
    /// density difference of water at rest between the two places, exact at
    /// any depth; δ-SPH's
    /// [`hydrostatic_density_difference`](crate::density_diffusion::hydrostatic_density_difference)
    /// is its linearisation about `p_i = 0` (off by 3% of the filter's
    /// surface correction 0.2 m down, which is why it is not used here).
    fn difference(&self, rho_i: f64, p_i: f64, r_ji: DVec2) -> f64 {
        self.eos.density(p_i + self.rho0 * self.gravity.dot(r_ji)) - rho_i
    }
}

fn shepard_with<K: Kernel>(
    kernel: K,
    hydrostatic: Option<Hydrostatic>,
    particles: &Particles,
    list: &NeighbourList,
    bbox: &GridBox,
    out: &mut Vec<ShepardSum>,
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
                let mut sum = ShepardSum::default();
                sum.add(mass[i], rho[i], w0);
                let p_i = hydrostatic.map_or(0.0, |hs| hs.eos.pressure(rho[i]));
                for &j in list.neighbours(i) {
                    let j = j as usize;
                    let r_ij = bbox.min_image(pos[i] - pos[j]);
                    let r2 = r_ij.length_squared();
                    if r2 < support2 {
                        let w = kernel.value(r2.sqrt());
                        sum.add(mass[j], rho[j], w);
                        if let Some(hs) = &hydrostatic {
                            let volume_w = mass[j] / rho[j] * w;
                            sum.mass_w -= hs.difference(rho[i], p_i, -r_ij) * volume_w;
                        }
                    }
                }
                sum
            }),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NeighbourCache;

    /// A column at rest, periodic in x, 10 particles deep, with Tait
    /// densities of the hydrostatic pressure; the filter's new densities.
    fn filtered(hydrostatic: bool) -> (Vec<f64>, Vec<f64>, Vec<DVec2>) {
        let s = FluidSettings {
            dx: 0.02,
            ..FluidSettings::default()
        };
        let (width, depth) = (0.4, 0.2);
        let eos = Tait::new(s.rho0, s.c0, s.gamma);
        let mut pos = Vec::new();
        for iy in 0..10 {
            for ix in 0..20 {
                pos.push(DVec2::new(
                    (ix as f64 + 0.5) * s.dx,
                    (iy as f64 + 0.5) * s.dx,
                ));
            }
        }
        let n = pos.len();
        let mut p =
            Particles::uniform(pos.clone(), vec![DVec2::ZERO; n], s.rho0, s.particle_mass());
        for (rho, x) in p.rho.iter_mut().zip(&p.pos) {
            *rho = eos.density(s.rho0 * 9.81 * (depth - x.y));
        }
        let bbox =
            GridBox::new(DVec2::new(0.0, -1.0), DVec2::new(width, 1.0)).with_periodic(true, false);
        let mut cache = NeighbourCache::new(bbox, 2.0 * s.h(), 0.0).unwrap();
        cache.rebuild(&p.pos).unwrap();
        let mut out = Vec::new();
        let hs = hydrostatic.then(|| Hydrostatic::of(&s));
        shepard_sums(s.kernel, s.h(), hs, &p, cache.list(), &bbox, &mut out);
        (p.rho, out.iter().map(ShepardSum::density).collect(), pos)
    }

    /// Eq. 7–8 raises the top row's density towards the deeper water's
    /// (it compresses the surface); on the departure from hydrostatics the
    /// filter leaves the resting column as it is, to round-off.
    #[test]
    fn the_hydrostatic_variant_leaves_a_resting_column_alone() {
        let (before, plain, pos) = filtered(false);
        let top = |k: usize| pos[k].y > 0.18;
        let raised = (0..before.len())
            .filter(|&k| top(k))
            .map(|k| plain[k] - before[k])
            .fold(f64::INFINITY, f64::min);
        // The top row sits dx/2 below the surface, 0.12 kg/m³ above ρ0; its
        // kernel reaches water up to 2.66 dx deeper. Measured: raised by 0.164.
        assert!(raised > 0.1, "Eq. 7–8 raised the top row by {raised}");
        // And the bottom row, with no wall below it in the sums, averages
        // the lighter water above: lowered by as much (measured −0.164).
        let lowered = (0..before.len())
            .filter(|&k| pos[k].y < 0.02)
            .map(|k| plain[k] - before[k])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            lowered < -0.1,
            "Eq. 7–8 lowered the bottom row by {lowered}"
        );
        let (before, corrected, _) = filtered(true);
        let worst = before
            .iter()
            .zip(&corrected)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // Measured 9e-13: round-off on ρ ≈ 1000.
        assert!(worst < 1e-9, "moved a density by {worst}");
    }
}
