//! One solid–fluid pair's terms at a stage: the force law (Eq. 14, or
//! Eq. 17–18), the kernels (Eq. 6 and 15) and the viscous term (Eq. 10),
//! written once for one pair and for four in an AVX2 register.
//!
//! A solid particle's pairs are independent until they are summed, so four
//! are computed side by side, and the sums are then taken lane by lane in
//! the pairs' order: the force on the solid particle and every share on the
//! fluid have the bits of the pair-by-pair loop. A pair costs about nine
//! divisions, which four lanes share; pair by pair they held the
//! boundary's sums to a quarter of the fluid's pair rate
//! (docs/perf-log/2026-12.md, step 24).

use crate::force_law::{BoundaryForce, SolidFluidLanes};
use glam::DVec2;
use multiversion::multiversion;
#[cfg(target_arch = "x86_64")]
use multiversion::target::target_cfg_f;
use sph_fluid::kernels::{Kernel, Lane, WendlandQuintic1D};
use sph_fluid::viscosity::{ViscousLanes, ViscousTerm};

/// One fluid neighbour of a solid particle within the kernel's support:
/// its index, `r_bi = x_b − x_i` and `|r_bi|`.
pub(crate) type Near = (u32, DVec2, f64);

/// What every pair of one solid particle shares.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SolidSide<K, V, L> {
    /// The fluid's kernel, for `W_bi` and `∇W_bi`.
    pub(crate) kernel: K,
    /// Eq. 15's `K`.
    pub(crate) k1d: WendlandQuintic1D,
    /// The fluid's viscous law.
    pub(crate) visc: V,
    /// The body's force law.
    pub(crate) law: L,
    /// The reference density, the solid particle's in the viscous term.
    pub(crate) rho0: f64,
    /// The solid particle's mass `m_b`.
    pub(crate) m_b: f64,
    /// Its velocity (no-slip in `u_ij`).
    pub(crate) u_b: DVec2,
}

/// The fluid fields a pair reads.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FluidFields<'a> {
    /// `m_i`.
    pub(crate) mass: &'a [f64],
    /// `ρ_i`.
    pub(crate) rho: &'a [f64],
    /// `u_i`.
    pub(crate) vel: &'a [DVec2],
    /// Eq. 17's `a_i`.
    pub(crate) accel: &'a [DVec2],
}

/// One pair's results.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PairShares {
    /// Its share of the force on the solid particle,
    /// `m_b f_bi − m_i (viscous acceleration of i)`.
    pub(crate) on_solid: DVec2,
    /// The fluid particle's acceleration from the pair,
    /// `−(m_b/m_i) f_bi + (viscous acceleration of i)`.
    pub(crate) on_fluid: DVec2,
    /// `m_b W_bi/ρ_i`, the weight of Eq. 17's inertial term.
    pub(crate) q: f64,
}

/// [`PairShares`] for one pair or for several in lanes.
struct SharesLanes<T> {
    on_solid: (T, T),
    on_fluid: (T, T),
    q: T,
}

/// The pair's fields, for one pair or for several in lanes.
struct PairLanes<T> {
    r_bi: (T, T),
    r: T,
    m_i: T,
    rho_i: T,
    a_i: (T, T),
    vel_i: (T, T),
}

/// `∇_i W_ib = −r_bi W'(r)/r` of a fluid particle `i` and a solid particle
/// `b`, for one pair or for several in lanes, as x and y; zero for
/// coincident particles, which have no direction.
#[inline(always)]
pub(crate) fn grad_w_ib_lanes<T: Lane>(r_bi: (T, T), r: T, dw: T) -> (T, T) {
    let g = dw / r;
    (
        r.positive_or_zero(-r_bi.0 * g),
        r.positive_or_zero(-r_bi.1 * g),
    )
}

/// The shares of the pairs in `p` (Eq. 6, 10, 14/17, 15), in the order of
/// operations of the pair-by-pair loop, so each lane has its bits.
#[inline(always)]
fn shares<T: Lane, K: Kernel, V: ViscousTerm, L: BoundaryForce>(
    s: &SolidSide<K, V, L>,
    p: &PairLanes<T>,
) -> SharesLanes<T> {
    let r = p.r;
    let c = |x| r.splat(x);
    let (w, dw) = s.kernel.value_and_derivative_lanes(r);
    let m_b = c(s.m_b);
    let pair = SolidFluidLanes {
        r_bi: p.r_bi,
        r,
        k: s.k1d.value_lanes(r),
        w,
        m_i: p.m_i,
        rho_i: p.rho_i,
        m_b,
        a_i: p.a_i,
    };
    let f = s.law.solid_acceleration_lanes(&pair);
    let grad_w = grad_w_ib_lanes(p.r_bi, r, dw);
    // The solid particle as a neighbour at ρ0 with its own velocity.
    let rho_b = c(s.rho0);
    let d = s.visc.denominator_lanes(p.rho_i, rho_b, r * r);
    let v = s.visc.pair_with_inverse_lanes(
        &ViscousLanes {
            m_j: m_b,
            rho_i: p.rho_i,
            rho_j: rho_b,
            r_ij: (-p.r_bi.0, -p.r_bi.1),
            u_ij: (p.vel_i.0 - c(s.u_b.x), p.vel_i.1 - c(s.u_b.y)),
            grad_w,
        },
        c(1.0) / d,
    );
    let reaction = -(m_b / p.m_i);
    SharesLanes {
        on_solid: (m_b * f.0 - p.m_i * v.0, m_b * f.1 - p.m_i * v.1),
        on_fluid: (reaction * f.0 + v.0, reaction * f.1 + v.1),
        q: m_b * w / p.rho_i,
    }
}

/// Calls `sink(i, shares)` for each pair of `near`, in order.
///
/// Compiled also for AVX2 and chosen at run time: that clone takes the
/// pairs four at a time (the last group padded with copies of its last
/// pair, whose results are dropped); the others take them one by one. Both
/// give the same bits.
#[multiversion(targets("x86_64+avx2+fma"))]
pub(crate) fn each_pair<K, V, L, F>(
    s: &SolidSide<K, V, L>,
    fluid: &FluidFields<'_>,
    near: &[Near],
    mut sink: F,
) where
    K: Kernel,
    V: ViscousTerm,
    L: BoundaryForce,
    F: FnMut(u32, PairShares),
{
    #[cfg(target_arch = "x86_64")]
    if target_cfg_f!(target_feature = "avx2") {
        for group in near.chunks(4) {
            // SAFETY: this arm runs only in the clone compiled for, and
            // chosen on, CPUs with AVX2.
            let out = unsafe { four(s, fluid, group) };
            for (l, &(i, _, _)) in group.iter().enumerate() {
                sink(i, out[l]);
            }
        }
        return;
    }
    for &(i, r_bi, r) in near {
        let k = i as usize;
        let p = PairLanes {
            r_bi: (r_bi.x, r_bi.y),
            r,
            m_i: fluid.mass[k],
            rho_i: fluid.rho[k],
            a_i: (fluid.accel[k].x, fluid.accel[k].y),
            vel_i: (fluid.vel[k].x, fluid.vel[k].y),
        };
        let o = shares(s, &p);
        sink(
            i,
            PairShares {
                on_solid: DVec2::new(o.on_solid.0, o.on_solid.1),
                on_fluid: DVec2::new(o.on_fluid.0, o.on_fluid.1),
                q: o.q,
            },
        );
    }
}

/// The shares of up to four pairs, `group[l]` in lane `l`.
///
/// # Safety
///
/// The CPU must have AVX2. `group` holds one to four pairs.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn four<K: Kernel, V: ViscousTerm, L: BoundaryForce>(
    s: &SolidSide<K, V, L>,
    fluid: &FluidFields<'_>,
    group: &[Near],
) -> [PairShares; 4] {
    let last = group.len() - 1;
    let pairs: [Near; 4] = std::array::from_fn(|l| group[l.min(last)]);
    let FluidFields {
        mass,
        rho,
        vel,
        accel,
    } = *fluid;
    let at = |n: Near| n.0 as usize;
    // SAFETY (every call): the caller guarantees AVX2.
    let p = unsafe {
        PairLanes {
            r_bi: (gather(&pairs, |n| n.1.x), gather(&pairs, |n| n.1.y)),
            r: gather(&pairs, |n| n.2),
            m_i: gather(&pairs, |n| mass[at(n)]),
            rho_i: gather(&pairs, |n| rho[at(n)]),
            a_i: (
                gather(&pairs, |n| accel[at(n)].x),
                gather(&pairs, |n| accel[at(n)].y),
            ),
            vel_i: (
                gather(&pairs, |n| vel[at(n)].x),
                gather(&pairs, |n| vel[at(n)].y),
            ),
        }
    };
    let o = shares(s, &p);
    let (sx, sy) = (o.on_solid.0.to_array(), o.on_solid.1.to_array());
    let (fx, fy) = (o.on_fluid.0.to_array(), o.on_fluid.1.to_array());
    let q = o.q.to_array();
    std::array::from_fn(|l| PairShares {
        on_solid: DVec2::new(sx[l], sy[l]),
        on_fluid: DVec2::new(fx[l], fy[l]),
        q: q[l],
    })
}

/// `field` of four pairs in the lanes of one register.
///
/// # Safety
///
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn gather(pairs: &[Near; 4], field: impl Fn(Near) -> f64) -> sph_fluid::kernels::F64x4 {
    let v = [
        field(pairs[0]),
        field(pairs[1]),
        field(pairs[2]),
        field(pairs[3]),
    ];
    // SAFETY: the caller guarantees AVX2.
    unsafe { sph_fluid::kernels::F64x4::from_array(v) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::force_law::{Modified, ModifiedConsistent, SolidFluidPair, Unmodified};
    use sph_fluid::kernels::{CubicSpline, WendlandC2};
    use sph_fluid::viscosity::{ArtificialViscosity, LoShao, ViscousPair};

    use crate::test_noise::noise;

    /// One pair's shares as the loop wrote them before the lanes, through
    /// the scalar calls of each law.
    fn by_hand<K: Kernel, V: ViscousTerm, L: BoundaryForce>(
        s: &SolidSide<K, V, L>,
        fluid: &FluidFields<'_>,
        (i, r_bi, r): Near,
    ) -> PairShares {
        let k = i as usize;
        let (m_i, rho_i) = (fluid.mass[k], fluid.rho[k]);
        let (w, dw) = s.kernel.value_and_derivative(r);
        let f_bi = s.law.solid_acceleration(&SolidFluidPair {
            r_bi,
            r,
            k: s.k1d.value(r),
            w,
            m_i,
            rho_i,
            m_b: s.m_b,
            a_i: fluid.accel[k],
        });
        let grad_w = if r > 0.0 {
            -r_bi * (dw / r)
        } else {
            DVec2::ZERO
        };
        let viscous = s.visc.pair(&ViscousPair {
            m_j: s.m_b,
            rho_i,
            rho_j: s.rho0,
            r_ij: -r_bi,
            r2: r * r,
            u_ij: fluid.vel[k] - s.u_b,
            grad_w,
        });
        PairShares {
            on_solid: s.m_b * f_bi - m_i * viscous,
            on_fluid: -(s.m_b / m_i) * f_bi + viscous,
            q: s.m_b * w / rho_i,
        }
    }

    fn bits(s: &PairShares) -> [u64; 5] {
        [
            s.on_solid.x.to_bits(),
            s.on_solid.y.to_bits(),
            s.on_fluid.x.to_bits(),
            s.on_fluid.y.to_bits(),
            s.q.to_bits(),
        ]
    }

    /// Every pair's shares, in the pairs' order, with the bits of the
    /// pair-by-pair loop: for one to nine pairs (so every padding of the
    /// last group of four), a coincident pair and pairs at the support's
    /// edge, and each force law, kernel and viscous law.
    fn check<K: Kernel, V: ViscousTerm, L: BoundaryForce>(kernel: K, visc: V, law: L) {
        let n = 40;
        let mass: Vec<f64> = (0..n).map(|k| 0.1 * (1.0 + 0.01 * noise(k))).collect();
        let rho: Vec<f64> = (0..n).map(|k| 1000.0 + 30.0 * noise(k + 100)).collect();
        let vec2 = |k: u64, scale: f64| scale * DVec2::new(noise(2 * k), noise(2 * k + 1));
        let vel: Vec<DVec2> = (0..n).map(|k| vec2(k + 300, 2.0)).collect();
        let accel: Vec<DVec2> = (0..n).map(|k| vec2(k + 600, 50.0)).collect();
        let fluid = FluidFields {
            mass: &mass,
            rho: &rho,
            vel: &vel,
            accel: &accel,
        };
        let support = kernel.support_radius();
        let side = SolidSide {
            kernel,
            k1d: WendlandQuintic1D::new(kernel.h()),
            visc,
            law,
            rho0: 1000.0,
            m_b: 0.05,
            u_b: DVec2::new(0.3, -0.1),
        };
        for len in 1..=9 {
            let near: Vec<Near> = (0..len as u64)
                .map(|k| {
                    let r_bi = match k {
                        0 if len == 5 => DVec2::ZERO,
                        1 => DVec2::new(support * (1.0 - 1e-12), 0.0),
                        _ => vec2(k * 7 + len as u64, 0.7 * support),
                    };
                    ((k * 3 % n) as u32, r_bi, r_bi.length())
                })
                .collect();
            let mut got = Vec::new();
            each_pair(&side, &fluid, &near, |i, s| got.push((i, s)));
            assert_eq!(got.len(), len);
            for (&pair, &(i, s)) in near.iter().zip(&got) {
                assert_eq!(i, pair.0);
                let want = by_hand(&side, &fluid, pair);
                assert_eq!(bits(&s), bits(&want), "{len} pairs, pair {pair:?}");
                assert!(s.on_solid.is_finite() && s.on_fluid.is_finite());
            }
        }
    }

    #[test]
    fn four_lanes_give_the_pair_by_pair_bits() {
        if cfg!(target_arch = "x86_64") && !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: only the pair-by-pair loop is compared");
        }
        let h = 0.013;
        let modified = Modified {
            alpha: 9.81,
            phi: 1.1,
            beta: 2.0,
            dx: 0.01,
            body_force: DVec2::new(0.0, -9.81),
            relative: false,
        };
        let unmodified = Unmodified {
            alpha: 9.81,
            beta: 2.0,
            dx: 0.01,
        };
        let lo_shao = LoShao::new(1e-6, 0.1, h);
        let artificial = ArtificialViscosity::new(0.01, 40.0, h);
        check(CubicSpline::new(h), lo_shao, modified);
        check(CubicSpline::new(h), lo_shao, ModifiedConsistent(modified));
        check(CubicSpline::new(h), artificial, unmodified);
        check(WendlandC2::new(h), lo_shao, modified);
        check(WendlandC2::new(h), artificial, ModifiedConsistent(modified));
    }
}
