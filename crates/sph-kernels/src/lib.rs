//! # sph-kernels
//!
//! The two primitives every other wavesph crate stands on:
//!
//! * **Smoothing kernels** ([`Kernel`]): the paper's 2D cubic spline (Eq. 6),
//!   a 2D Wendland C2 so that swapping kernels is real, and the 1D Wendland
//!   quintic of Eq. 15 used by the Monaghan–Kajtar boundary force.
//! * **Neighbour search**: a dense cell-linked list filled by counting sort
//!   ([`CellGrid`]), a CSR neighbour list built in parallel with an optional
//!   Verlet skin ([`NeighbourList`]), the permutation that sorts particles by
//!   cell ([`Permutation`]), and optional periodicity along x and y
//!   ([`GridBox`]).
//!
//! Everything is `f64` and 2D. Positions are [`glam::DVec2`].

mod cell_grid;
mod cubic_spline;
mod error;
mod grid_box;
mod kernel;
mod lanes;
mod neighbour_list;
mod parallel_copy;
mod permutation;
pub mod reference;
mod wendland_c2;
mod wendland_quintic_1d;
mod within_radius;

pub use cell_grid::{CellGrid, Stencil};
pub use cubic_spline::CubicSpline;
pub use error::NeighbourError;
pub use grid_box::{GridBox, shift_once};
pub use kernel::{Kernel, KernelKind};
#[cfg(target_arch = "x86_64")]
pub use lanes::F64x4;
#[cfg(target_arch = "x86_64")]
pub use lanes::F64x8;
pub use lanes::Lane;
pub use neighbour_list::{NeighbourList, SkinTracker};
pub use parallel_copy::parallel_copy;
pub use permutation::Permutation;
pub use wendland_c2::WendlandC2;
pub use wendland_quintic_1d::WendlandQuintic1D;

pub use glam::DVec2;
