//! The kernel trait shared by every 2D smoothing kernel.

use crate::Lane;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A radially symmetric 2D smoothing kernel `W(r, h)` with compact support.
///
/// Implementations are small `Copy` values holding `h` and their precomputed
/// normalisation, so that solver loops can be generic over `K: Kernel` and the
/// choice of kernel is dispatched once, outside the particle loops.
pub trait Kernel: Copy + Send + Sync + std::fmt::Debug {
    /// The smoothing length `h` in metres.
    fn h(&self) -> f64;

    /// The radius beyond which `W` and `∇W` are exactly zero.
    fn support_radius(&self) -> f64;

    /// `W(r)` in 1/m² for a distance `r ≥ 0`.
    fn value(&self, r: f64) -> f64;

    /// `dW/dr` in 1/m³ for a distance `r ≥ 0`. Zero at `r = 0` and beyond the support.
    fn derivative(&self, r: f64) -> f64;

    /// `∇_i W(r_ij)` for `r_ij = r_i − r_j` and its length `r = |r_ij|`.
    ///
    /// The caller passes `r` because it has already computed it to test the
    /// support. Returns zero for coincident particles (`r = 0`).
    #[inline]
    fn gradient(&self, r_ij: DVec2, r: f64) -> DVec2 {
        if r > 0.0 {
            r_ij * (self.derivative(r) / r)
        } else {
            DVec2::ZERO
        }
    }

    /// `(W(r), dW/dr)` together, from [`Kernel::value_and_derivative_lanes`]
    /// with one lane, where each kernel shares the work between the two.
    ///
    /// Both must be exactly zero from the support radius on: the fluid's
    /// pair loop evaluates every listed neighbour without a cut-off test
    /// (so that it vectorises) and relies on far ones adding nothing.
    #[inline]
    fn value_and_derivative(&self, r: f64) -> (f64, f64) {
        self.value_and_derivative_lanes(r)
    }

    /// [`Kernel::value_and_derivative`] for one distance or for several in
    /// SIMD lanes ([`Lane`]): the same operations in the same order, so
    /// that each lane has the scalar result's bits. With `T = f32` it is
    /// the single-precision pair loop's kernel: the same formula with the
    /// constants rounded to `f32`, also exactly zero from the support
    /// radius on.
    fn value_and_derivative_lanes<T: Lane>(&self, r: T) -> (T, T);
}

/// The 2D kernels a case file can name.
///
/// ```ron
/// kernel: CubicSpline
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum KernelKind {
    /// The paper's choice, Eq. 6 (Monaghan & Lattanzio 1985).
    #[default]
    CubicSpline,
    /// Wendland C2 (Wendland 1995), support 2h. Free of the pairing instability.
    WendlandC2,
}
