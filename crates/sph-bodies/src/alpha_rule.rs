//! The rule for a floating body's `α` (Eq. 14) when the case leaves it
//! unset (docs/bodies.md, "α for a floating body").
//!
//! Per unit length, a flat row of solid particles `dx/β` apart pushes a
//! resting half lattice of fluid (rows `dx, 2 dx, …` from it: a
//! `SolidInside` hull with the water's edge on its outline) with `ρ α S`,
//! where `S` sums Eq. 14 without `α` over the lattice
//! ([`lattice_repulsion_sum`]). `S` depends only on `β` and on Eq. 15's
//! `h/dx`, not on `dx`: 1.145 at the paper's 1.33 and 2.565 at the wave
//! flume's 2, where `K` reaches 4 dx instead of 2.66 dx. The paper's
//! hulls use `α = g T` (draught `T`) with its kernel, and float within 1%
//! with it (docs/bodies.md); the rule keeps the push of that lattice the
//! same at any kernel: `α = g T · S(1.33)/S(h/dx)`.

use crate::force_law::{SolidFluidPair, repulsion_eq14};
use crate::{BodySpec, BoundarySettings, Shape};
use glam::DVec2;
use sph_fluid::FluidSettings;
use sph_fluid::kernels::WendlandQuintic1D;

/// Lattice offsets averaged along the wall in [`lattice_repulsion_sum`].
const OFFSETS: usize = 20;

/// `S`: the normal force per unit length of a flat wall of solid particles
/// `dx/β` apart on a half lattice of fluid of spacing `dx` whose first row
/// is `dx` from them (a `SolidInside` hull with the water's edge on its
/// outline), over `ρ α`, with Eq. 15's `K` at `h = repulsion_h_over_dx · dx`.
/// Dimensionless: the same at every `dx`. Averaged over where the wall's
/// particles fall between the fluid's columns.
pub fn lattice_repulsion_sum(repulsion_h_over_dx: f64, beta: f64) -> f64 {
    // dx = 1 and ρ = 1: m_i = 1, m_b = 1/β; one solid particle per 1/β of wall.
    let k1d = WendlandQuintic1D::new(repulsion_h_over_dx);
    let reach = (2.0 * repulsion_h_over_dx).ceil() as i32 + 1;
    let (m_i, m_b) = (1.0, 1.0 / beta);
    let mut total = 0.0;
    for o in 0..OFFSETS {
        let offset = (o as f64 + 0.5) / OFFSETS as f64;
        for row in 0..reach {
            for col in -reach..=reach {
                // r_bi from the fluid particle to the solid particle at the origin.
                let r_bi = -DVec2::new(col as f64 + offset, 1.0 + row as f64);
                let r = r_bi.length();
                let pair = SolidFluidPair {
                    r_bi,
                    r,
                    k: k1d.value(r),
                    w: 0.0,
                    m_i,
                    rho_i: 1.0,
                    m_b,
                    a_i: DVec2::ZERO,
                };
                // The force on the solid, downwards (away from the fluid).
                let f = repulsion_eq14(DVec2::ONE, beta, 1.0, &pair);
                total += -f.y * m_b * beta;
            }
        }
    }
    total / OFFSETS as f64
}

/// Eq. 15's `h/dx` in the paper, at which its hulls use `α = g T`.
pub const PAPER_H_OVER_DX: f64 = 1.33;

/// `α = g T · S(1.33, β)/S(h/dx, β)` ([`lattice_repulsion_sum`]) for a
/// hull of design draught `draught`: `g T` at the paper's kernel.
pub fn hull_alpha(g: f64, draught: f64, repulsion_h_over_dx: f64, beta: f64) -> f64 {
    g * draught * lattice_repulsion_sum(PAPER_H_OVER_DX, beta)
        / lattice_repulsion_sum(repulsion_h_over_dx, beta)
}

/// The rule's `α` for `spec` in `fluid` with boundary `settings`: `None`
/// for a body the fluid does not move, without gravity (nothing floats), or
/// for a section that cannot float ([`design_draught`]).
pub fn floating_alpha(
    spec: &BodySpec,
    fluid: &FluidSettings,
    settings: &BoundarySettings,
) -> Option<f64> {
    let g = fluid.gravity.length();
    if !(spec.dof.is_dynamic() && g > 0.0) {
        return None;
    }
    let draught = design_draught(&spec.shape, spec.mass, fluid.rho0)?;
    let h_over_dx = settings.repulsion_h_over_dx.unwrap_or(fluid.h_over_dx);
    Some(hull_alpha(g, draught, h_over_dx, settings.beta))
}

/// The design draught of a closed `shape` of mass `mass` per metre in water
/// of density `rho0`, upright: the depth below the waterline at which the
/// section displaces `mass/ρ0`, measured from its lowest point. `None` for
/// an open outline or a body that cannot float (heavier than its own
/// volume of water).
pub fn design_draught(shape: &Shape, mass: f64, rho0: f64) -> Option<f64> {
    let (v, closed) = shape.outline();
    let (area, _) = shape.area_centroid()?;
    let target = mass / rho0;
    if !(closed && target > 0.0 && target < area) {
        return None;
    }
    let bottom = v.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    let top = v.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    let (mut lo, mut hi) = (bottom, top);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if area_below(&v, mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi) - bottom)
}

/// The area of the closed polygon `v` below the line `y = level`
/// (Sutherland–Hodgman clipping, then the shoelace formula).
fn area_below(v: &[DVec2], level: f64) -> f64 {
    let n = v.len();
    let mut clipped = Vec::with_capacity(n + 2);
    for k in 0..n {
        let (a, b) = (v[k], v[(k + 1) % n]);
        let (a_in, b_in) = (a.y <= level, b.y <= level);
        if a_in {
            clipped.push(a);
        }
        if a_in != b_in {
            let t = (level - a.y) / (b.y - a.y);
            clipped.push(a + (b - a) * t);
        }
    }
    let m = clipped.len();
    let twice: f64 = (0..m)
        .map(|k| clipped[k].perp_dot(clipped[(k + 1) % m]))
        .sum();
    0.5 * twice.abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The lattice sum at the paper's kernel and at the flume's `h = 2 dx`,
    /// against an independent evaluation of the same sum (Python, 20
    /// offsets, 21 columns and 10 rows: 1.1453 and 2.5653); the rule gives
    /// the paper's `g T` at its own kernel.
    #[test]
    fn the_lattice_sum_at_the_papers_and_the_flumes_kernel() {
        let paper = lattice_repulsion_sum(1.33, 2.0);
        let flume = lattice_repulsion_sum(2.0, 2.0);
        assert_relative_eq!(paper, 1.1453, max_relative = 1e-3);
        assert_relative_eq!(flume, 2.5653, max_relative = 1e-3);
        assert_relative_eq!(
            hull_alpha(9.81, 0.1, 1.33, 2.0),
            0.981,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            hull_alpha(9.81, 0.1, 2.0, 2.0),
            0.981 * paper / flume,
            max_relative = 1e-12
        );
    }

    /// A box floats at `M/(ρ B)`; a round-bilge hull deeper, by the bilges'
    /// missing area `2 r² (1 − π/4)` spread over the beam.
    #[test]
    fn design_draught_displaces_the_mass() {
        let b = Shape::Box {
            min: DVec2::new(1.0, 0.3),
            max: DVec2::new(1.3, 0.5),
        };
        assert_relative_eq!(
            design_draught(&b, 15.0, 1000.0).unwrap(),
            0.05,
            max_relative = 1e-9
        );
        let r = 0.03;
        let round = Shape::RoundBilge {
            min: DVec2::new(1.0, 0.3),
            max: DVec2::new(1.3, 0.5),
            bilge_radius: r,
        };
        let mass = 1000.0 * (0.3 * 0.1 - 2.0 * r * r * (1.0 - std::f64::consts::FRAC_PI_4));
        assert_relative_eq!(
            design_draught(&round, mass, 1000.0).unwrap(),
            0.1,
            max_relative = 2e-3
        );
        assert!(design_draught(&b, 61.0, 1000.0).is_none(), "sinks");
    }
}
