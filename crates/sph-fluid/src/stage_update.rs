//! The integrators' stage updates (RK4's and the symplectic step's), one
//! chunk of particles at a time.
//!
//! A stage update is a few multiply-adds a particle over a dozen arrays, so
//! it is bound by memory and by the work around it: it is written here as
//! plain loops over each chunk's slices, compiled also for AVX2 and AVX-512
//! and chosen at run time (as the pair loop is), with the box's periodicity
//! and what becomes of the running sums as constants. A closure called per particle from
//! rayon's zipped iterators was a call with its register saves per particle
//! (docs/perf-log/2026-12.md, step 16). The arithmetic is the same, operation by
//! operation, as the per-particle formulas in the docs below: the results
//! are the same bits on every CPU (Rust does not fuse a multiply and an add).

use glam::DVec2;
use multiversion::multiversion;
use rayon::prelude::*;
use sph_kernels::GridBox;

/// Particles per parallel task of a stage update.
pub(crate) const CHUNK: usize = 1024;

/// The arrays a stage update writes: the state and the running sums of the
/// stage derivatives.
pub(crate) struct StateArrays<'a> {
    pub pos: &'a mut [DVec2],
    pub vel: &'a mut [DVec2],
    pub rho: &'a mut [f64],
    pub sum_pos: &'a mut [DVec2],
    pub sum_vel: &'a mut [DVec2],
    pub sum_rho: &'a mut [f64],
}

/// The arrays a stage update reads: the state at the start of the step and
/// the current stage's rates.
#[derive(Clone, Copy)]
pub(crate) struct StartArrays<'a> {
    pub pos0: &'a [DVec2],
    pub vel0: &'a [DVec2],
    pub rho0: &'a [f64],
    pub dvel: &'a [DVec2],
    pub drho: &'a [f64],
}

/// What the update after a stage other than the last does with it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Advance {
    /// The stage's weight in the final combination (1, 2, 2, 1).
    pub w: f64,
    /// `y ← y0 + a k`: the next stage's node times `dt`.
    pub a: f64,
    /// What becomes of the running sums of the stage derivatives.
    pub sums: Sums,
    /// The density floor, kg/m³ ([`FluidSettings::min_density`]; −∞ for
    /// none).
    ///
    /// [`FluidSettings::min_density`]: crate::FluidSettings::min_density
    pub rho_min: f64,
}

/// `rho`, or `rho_min` where it is lower ([`crate::FluidSettings::density_floor`]).
/// A NaN stays NaN, so that the step's check still reports it.
#[inline(always)]
fn floored(rho: f64, rho_min: f64) -> f64 {
    if rho < rho_min { rho_min } else { rho }
}

/// The running sums `Σ` of the weighted stage derivatives in an update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sums {
    /// `Σ ← w k`: RK4's first stage.
    Set,
    /// `Σ ← Σ + w k`: RK4's second and third.
    Add,
    /// Not kept: the symplectic predictor, whose corrector does not read
    /// them, writes three arrays fewer.
    Skip,
}

/// The same arrays cut into [`CHUNK`]s, paired chunk by chunk.
pub(crate) fn chunks<'a>(
    s: StateArrays<'a>,
    k: StartArrays<'a>,
) -> impl IndexedParallelIterator<Item = (StateArrays<'a>, StartArrays<'a>)> + 'a {
    let state = (
        s.pos.par_chunks_mut(CHUNK),
        s.vel.par_chunks_mut(CHUNK),
        s.rho.par_chunks_mut(CHUNK),
        s.sum_pos.par_chunks_mut(CHUNK),
        s.sum_vel.par_chunks_mut(CHUNK),
        s.sum_rho.par_chunks_mut(CHUNK),
    )
        .into_par_iter()
        .map(|(pos, vel, rho, sum_pos, sum_vel, sum_rho)| StateArrays {
            pos,
            vel,
            rho,
            sum_pos,
            sum_vel,
            sum_rho,
        });
    let start = (
        k.pos0.par_chunks(CHUNK),
        k.vel0.par_chunks(CHUNK),
        k.rho0.par_chunks(CHUNK),
        k.dvel.par_chunks(CHUNK),
        k.drho.par_chunks(CHUNK),
    )
        .into_par_iter()
        .map(|(pos0, vel0, rho0, dvel, drho)| StartArrays {
            pos0,
            vel0,
            rho0,
            dvel,
            drho,
        });
    state.zip(start)
}

/// What a stage update does with each particle's new state in the same
/// loop (`i` within the chunk): a trait with an always-inlined method, so
/// that the work joins the loop in its AVX2 or AVX-512 clone. A closure
/// stayed a call per particle there.
pub(crate) trait EachNewState {
    fn visit(&mut self, i: usize, x: DVec2, v: DVec2, rho: f64);
}

/// Nothing more to do.
struct Nothing;

impl EachNewState for Nothing {
    #[inline(always)]
    fn visit(&mut self, _: usize, _: DVec2, _: DVec2, _: f64) {}
}

/// After stages 1–3, for one chunk: `Σ ← Σ + w k` (`Σ ← w k` at the
/// first, nothing with [`Sums::Skip`]) and `y ← y0 + a k`, where `k` is
/// (velocity, acceleration, density rate).
pub(crate) fn advance(bbox: &GridBox, step: Advance, s: StateArrays<'_>, k: StartArrays<'_>) {
    advance_then(bbox, step, s, k, &mut Nothing);
}

/// [`advance`], handing each particle's new state to `then` in the same
/// loop.
pub(crate) fn advance_then<F: EachNewState>(
    bbox: &GridBox,
    step: Advance,
    s: StateArrays<'_>,
    k: StartArrays<'_>,
    then: &mut F,
) {
    match (bbox.is_periodic(), step.sums) {
        (false, Sums::Add) => advance_chunk::<false, true, false, F>(bbox, step, s, k, then),
        (false, Sums::Set) => advance_chunk::<false, true, true, F>(bbox, step, s, k, then),
        (false, Sums::Skip) => advance_chunk::<false, false, false, F>(bbox, step, s, k, then),
        (true, Sums::Add) => advance_chunk::<true, true, false, F>(bbox, step, s, k, then),
        (true, Sums::Set) => advance_chunk::<true, true, true, F>(bbox, step, s, k, then),
        (true, Sums::Skip) => advance_chunk::<true, false, false, F>(bbox, step, s, k, then),
    }
}

#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn advance_chunk<const PERIODIC: bool, const SUMS: bool, const FIRST: bool, F: EachNewState>(
    bbox: &GridBox,
    step: Advance,
    s: StateArrays<'_>,
    k: StartArrays<'_>,
    then: &mut F,
) {
    let n = s.pos.len();
    let (pos, vel, rho) = (&mut s.pos[..n], &mut s.vel[..n], &mut s.rho[..n]);
    let (sum_pos, sum_vel) = (&mut s.sum_pos[..n], &mut s.sum_vel[..n]);
    let sum_rho = &mut s.sum_rho[..n];
    let (pos0, vel0, rho0) = (&k.pos0[..n], &k.vel0[..n], &k.rho0[..n]);
    let (dvel, drho) = (&k.dvel[..n], &k.drho[..n]);
    let Advance { w, a, rho_min, .. } = step;
    for i in 0..n {
        let k_pos = vel[i];
        if SUMS && FIRST {
            sum_pos[i] = w * k_pos;
            sum_vel[i] = w * dvel[i];
            sum_rho[i] = w * drho[i];
        } else if SUMS {
            sum_pos[i] += w * k_pos;
            sum_vel[i] += w * dvel[i];
            sum_rho[i] += w * drho[i];
        }
        let x = pos0[i] + a * k_pos;
        pos[i] = if PERIODIC { bbox.wrap(x) } else { x };
        vel[i] = vel0[i] + a * dvel[i];
        rho[i] = floored(rho0[i] + a * drho[i], rho_min);
        then.visit(i, pos[i], vel[i], rho[i]);
    }
}

/// After the last stage, for one chunk: `Σ ← Σ + w k` and the step's end,
/// `y ← y0 + c Σ` (`c = dt/6`), the density no lower than `rho_min`.
pub(crate) fn finish(
    bbox: &GridBox,
    w: f64,
    c: f64,
    rho_min: f64,
    s: StateArrays<'_>,
    k: StartArrays<'_>,
) {
    if bbox.is_periodic() {
        finish_chunk::<true>(bbox, w, c, rho_min, s, k);
    } else {
        finish_chunk::<false>(bbox, w, c, rho_min, s, k);
    }
}

#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn finish_chunk<const PERIODIC: bool>(
    bbox: &GridBox,
    w: f64,
    c: f64,
    rho_min: f64,
    s: StateArrays<'_>,
    k: StartArrays<'_>,
) {
    let n = s.pos.len();
    let (pos, vel, rho) = (&mut s.pos[..n], &mut s.vel[..n], &mut s.rho[..n]);
    let (sum_pos, sum_vel) = (&mut s.sum_pos[..n], &mut s.sum_vel[..n]);
    let sum_rho = &mut s.sum_rho[..n];
    let (pos0, vel0, rho0) = (&k.pos0[..n], &k.vel0[..n], &k.rho0[..n]);
    let (dvel, drho) = (&k.dvel[..n], &k.drho[..n]);
    for i in 0..n {
        sum_pos[i] += w * vel[i];
        sum_vel[i] += w * dvel[i];
        sum_rho[i] += w * drho[i];
        let x = pos0[i] + c * sum_pos[i];
        pos[i] = if PERIODIC { bbox.wrap(x) } else { x };
        vel[i] = vel0[i] + c * sum_vel[i];
        rho[i] = floored(rho0[i] + c * sum_rho[i], rho_min);
    }
}

/// The symplectic step's end for one chunk, from the midpoint rates `k`:
/// `v ← v0 + dt a`, `r ← r0 + dt/2 (v0 + v)`, `ρ ← ρ0 + dt dρ/dt`
/// (position Verlet's corrector; the running sums are not used), the
/// density no lower than `rho_min`.
pub(crate) fn finish_symplectic(
    bbox: &GridBox,
    dt: f64,
    rho_min: f64,
    s: StateArrays<'_>,
    k: StartArrays<'_>,
) {
    if bbox.is_periodic() {
        finish_symplectic_chunk::<true>(bbox, dt, rho_min, s, k);
    } else {
        finish_symplectic_chunk::<false>(bbox, dt, rho_min, s, k);
    }
}

#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn finish_symplectic_chunk<const PERIODIC: bool>(
    bbox: &GridBox,
    dt: f64,
    rho_min: f64,
    s: StateArrays<'_>,
    k: StartArrays<'_>,
) {
    let n = s.pos.len();
    let (pos, vel, rho) = (&mut s.pos[..n], &mut s.vel[..n], &mut s.rho[..n]);
    let (pos0, vel0, rho0) = (&k.pos0[..n], &k.vel0[..n], &k.rho0[..n]);
    let (dvel, drho) = (&k.dvel[..n], &k.drho[..n]);
    let half = 0.5 * dt;
    for i in 0..n {
        let v = vel0[i] + dt * dvel[i];
        let x = pos0[i] + half * (vel0[i] + v);
        pos[i] = if PERIODIC { bbox.wrap(x) } else { x };
        vel[i] = v;
        rho[i] = floored(rho0[i] + dt * drho[i], rho_min);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four particles' densities after one update of each kind, with
    /// `y ← y0 + 1e-3 k` in all three: 1000 − 1, 800 − 1000 (below any
    /// floor over −200), 1000 + 1, and a NaN.
    fn updated(update: impl Fn(&GridBox, StateArrays<'_>, StartArrays<'_>)) -> Vec<f64> {
        let bbox = GridBox::new(DVec2::splat(-1.0), DVec2::splat(1.0));
        let n = 4;
        let (mut pos, mut vel, mut rho) =
            (vec![DVec2::ZERO; n], vec![DVec2::ZERO; n], vec![0.0; n]);
        let (mut sum_pos, mut sum_vel, mut sum_rho) =
            (vec![DVec2::ZERO; n], vec![DVec2::ZERO; n], vec![0.0; n]);
        let zeros = vec![DVec2::ZERO; n];
        let rho0 = [1000.0, 800.0, 1000.0, f64::NAN];
        let drho = [-1.0e3, -1.0e6, 1.0e3, 0.0];
        let s = StateArrays {
            pos: &mut pos,
            vel: &mut vel,
            rho: &mut rho,
            sum_pos: &mut sum_pos,
            sum_vel: &mut sum_vel,
            sum_rho: &mut sum_rho,
        };
        let k = StartArrays {
            pos0: &zeros,
            vel0: &zeros,
            rho0: &rho0,
            dvel: &zeros,
            drho: &drho,
        };
        update(&bbox, s, k);
        rho
    }

    /// [`crate::FluidSettings::density_floor`]: in each of the three
    /// updates a density driven below the floor stops at it, the others
    /// are the same bits as without a floor, and a NaN stays NaN (so the
    /// step still reports it).
    #[test]
    fn the_density_floor_holds_in_every_update() {
        let (a, floor) = (1e-3, 700.0);
        let free = [1000.0 + a * -1.0e3, 800.0 + a * -1.0e6, 1000.0 + a * 1.0e3];
        type Update = fn(&GridBox, f64, StateArrays<'_>, StartArrays<'_>);
        let updates: [(&str, Update); 3] = [
            ("advance", |b, m, s, k| {
                let step = Advance {
                    w: 1.0,
                    a: 1e-3,
                    sums: Sums::Set,
                    rho_min: m,
                };
                advance(b, step, s, k)
            }),
            ("finish", |b, m, s, k| finish(b, 1.0, 1e-3, m, s, k)),
            ("finish_symplectic", |b, m, s, k| {
                finish_symplectic(b, 1e-3, m, s, k)
            }),
        ];
        for (name, update) in updates {
            let without = updated(|b, s, k| update(b, f64::NEG_INFINITY, s, k));
            assert_eq!(without[..3], free, "{name} without a floor");
            let with = updated(|b, s, k| update(b, floor, s, k));
            assert_eq!(with[..3], [free[0], floor, free[2]], "{name} with a floor");
            assert!(
                with[3].is_nan() && without[3].is_nan(),
                "{name}: a NaN must stay NaN"
            );
        }
    }
}
