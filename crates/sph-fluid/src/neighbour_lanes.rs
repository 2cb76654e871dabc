//! Neighbours taken eight at a time, one array per field, so the pair
//! arithmetic runs in SIMD lanes.

// Lane loops index several arrays by the lane number `l`; that is the form
// the vectoriser reads best, and clearer than zipping six iterators.
#![allow(clippy::needless_range_loop)]

use crate::rates::PairInput;
use sph_kernels::{GridBox, Kernel};

/// How many neighbours the pair loop evaluates together: eight `f64` fill
/// an AVX-512 register or two AVX2 ones.
pub const LANES: usize = 8;

/// Up to [`LANES`] neighbours' pair inputs, structure-of-arrays.
#[derive(Debug, Clone, Copy)]
pub struct NeighbourLanes {
    /// Position x.
    pub x: [f64; LANES],
    /// Position y.
    pub y: [f64; LANES],
    /// Velocity x.
    pub vx: [f64; LANES],
    /// Velocity y.
    pub vy: [f64; LANES],
    /// Density.
    pub rho: [f64; LANES],
    /// Mass.
    pub mass: [f64; LANES],
    /// `(p + p_b)/ρ²`.
    pub p_rho2: [f64; LANES],
    /// `R` of the artificial pressure.
    pub r_art: [f64; LANES],
}

impl NeighbourLanes {
    /// Gathers the neighbours `chunk` (at most [`LANES`] indices into
    /// `packed`). Lanes past the chunk's end hold particle `own` itself: a
    /// self-pair has `r = 0` and `u_ij = 0`, so it adds exactly nothing.
    ///
    /// The index array is padded first, so the gather has a fixed trip count
    /// and each field is assembled in a register, not through memory.
    #[inline(always)]
    pub fn gather(packed: &[PairInput], chunk: &[u32], own: u32) -> Self {
        debug_assert!(chunk.len() <= LANES);
        debug_assert!(
            chunk
                .iter()
                .chain([&own])
                .all(|&j| (j as usize) < packed.len())
        );
        let mut idx = [own; LANES];
        for (d, &j) in idx.iter_mut().zip(chunk) {
            *d = j;
        }
        // The list only holds valid indices; clamping lets the compiler drop
        // the eight bounds checks (it changes nothing for a valid index).
        let last = packed.len() - 1;
        let p: [&PairInput; LANES] = std::array::from_fn(|l| &packed[(idx[l] as usize).min(last)]);
        Self {
            x: std::array::from_fn(|l| p[l].pos.x),
            y: std::array::from_fn(|l| p[l].pos.y),
            vx: std::array::from_fn(|l| p[l].vel.x),
            vy: std::array::from_fn(|l| p[l].vel.y),
            rho: std::array::from_fn(|l| p[l].rho),
            mass: std::array::from_fn(|l| p[l].mass),
            p_rho2: std::array::from_fn(|l| p[l].p_rho2),
            r_art: std::array::from_fn(|l| p[l].r_art),
        }
    }
}

/// The kernel geometry of particle `i` against each lane's neighbour.
#[derive(Debug, Clone, Copy)]
pub struct LaneGeometry {
    /// `r_ij = r_i − r_j` (minimum image), x.
    pub rx: [f64; LANES],
    /// `r_ij`, y.
    pub ry: [f64; LANES],
    /// `|r_ij|²`.
    pub r2: [f64; LANES],
    /// `W(r_ij)`.
    pub w: [f64; LANES],
    /// `∇_i W_ij`, x.
    pub gx: [f64; LANES],
    /// `∇_i W_ij`, y.
    pub gy: [f64; LANES],
    /// `1/d_ij` of the caller's denominator `d_ij` (see [`LaneGeometry::new`]),
    /// 0 for a pair at `r = 0`.
    pub inv_d: [f64; LANES],
}

/// Below this separation a pair counts as `r = 0` in the shared division:
/// far below any particle spacing, and far enough above the smallest `f64`
/// that `r d` cannot underflow.
const R_FLOOR: f64 = 1e-150;

impl LaneGeometry {
    /// Separations, kernel values and gradients of `pos` against `b`'s
    /// lanes, both wrapped into `bbox`, and the inverse of the caller's
    /// positive denominator `denominator(lane, r²)`. Every loop here has the
    /// same control flow in every lane, so each compiles to vector
    /// instructions.
    ///
    /// The gradient needs `1/r` and the caller `1/d`; both come from one
    /// division, `1/(r d)`, multiplied back by `d` and by `r` (the pair loop
    /// is bound by its divisions). At `r = 0`, a self-pair, the gradient and
    /// `1/d` are 0; every pair term that uses `1/d` there also has a factor
    /// `r_ij · ∇W = 0`, so this changes none of them.
    #[inline(always)]
    pub fn new<K: Kernel>(
        kernel: &K,
        bbox: &GridBox,
        pos: glam::DVec2,
        b: &NeighbourLanes,
        denominator: impl Fn(usize, f64) -> f64,
    ) -> Self {
        let mut g = LaneGeometry {
            rx: [0.0; LANES],
            ry: [0.0; LANES],
            r2: [0.0; LANES],
            w: [0.0; LANES],
            gx: [0.0; LANES],
            gy: [0.0; LANES],
            inv_d: [0.0; LANES],
        };
        for l in 0..LANES {
            g.rx[l] = pos.x - b.x[l];
            g.ry[l] = pos.y - b.y[l];
        }
        if bbox.periodic_x || bbox.periodic_y {
            for l in 0..LANES {
                let d = bbox.min_image_wrapped(glam::DVec2::new(g.rx[l], g.ry[l]));
                g.rx[l] = d.x;
                g.ry[l] = d.y;
            }
        }
        for l in 0..LANES {
            let r2 = g.rx[l] * g.rx[l] + g.ry[l] * g.ry[l];
            let r = r2.sqrt();
            let (w, dw) = kernel.value_and_derivative(r);
            let d = denominator(l, r2);
            let inv_rd = 1.0 / (r.max(R_FLOOR) * d);
            // ∇W = r_ij (dW/dr)/r, zero for a self-pair.
            let f = if r > 0.0 { dw * (inv_rd * d) } else { 0.0 };
            g.r2[l] = r2;
            g.w[l] = w;
            g.gx[l] = g.rx[l] * f;
            g.gy[l] = g.ry[l] * f;
            g.inv_d[l] = inv_rd * r;
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn input(k: f64) -> PairInput {
        PairInput {
            pos: DVec2::new(k, 2.0 * k),
            vel: DVec2::new(3.0 * k, 4.0 * k),
            rho: 5.0 * k,
            mass: 6.0 * k,
            p_rho2: 7.0 * k,
            r_art: 8.0 * k,
        }
    }

    #[test]
    fn gather_fills_named_lanes_and_pads_with_the_particle_itself() {
        let packed: Vec<PairInput> = (0..10).map(|k| input(k as f64)).collect();
        let lanes = NeighbourLanes::gather(&packed, &[7, 2, 9], 4);
        assert_eq!(lanes.x[..3], [7.0, 2.0, 9.0]);
        assert_eq!(lanes.r_art[..3], [56.0, 16.0, 72.0]);
        assert!(lanes.x[3..].iter().all(|&x| x == 4.0));
        assert!(lanes.vy[3..].iter().all(|&v| v == 16.0));
    }
}
