//! The solid particles cut into chunks, one parallel task each, with the
//! buffers an evaluation fills.

use crate::RigidBody;
use crate::inertia::InertialShare;
use crate::solid_neighbours::SolidNeighbours;
use crate::solid_pair_terms::Near;
use glam::DVec2;
use sph_fluid::Stage;

/// Solid particles per [`SolidChunk`]: enough work per task for the threads,
/// few enough that the chunks spread over them. Only the wetted part of a
/// wall has work, often a few hundred particles in a row: with 128 a chunk,
/// the 10k dam break's solid–fluid pass ran no faster on two threads than on
/// one; with 32 it runs 1.7 times faster.
const CHUNK: usize = 32;

/// One chunk of one body's solid particles and what an evaluation gives it:
/// each particle's force from the fluid, and the accelerations the chunk
/// gives its fluid neighbours, in particle order. The buffers are kept from
/// stage to stage, so a step allocates nothing once they have grown.
#[derive(Debug, Clone, Default)]
pub(crate) struct SolidChunk {
    /// Index of the body in [`super::Bodies::bodies`].
    pub(crate) body: usize,
    /// The chunk's solid particles.
    pub(crate) range: std::ops::Range<usize>,
    /// Force on each of them, `range.len()` entries.
    pub(crate) forces: Vec<DVec2>,
    /// `(fluid index, acceleration, density rate)` triples.
    pub(crate) on_fluid: Vec<(u32, DVec2, f64)>,
    /// One wall particle's fluid neighbours `(i, r_bi, |r_bi|, W, dW/dr)`,
    /// kept between the two passes of the `Pressure` law.
    pub(crate) scratch: Vec<(u32, DVec2, f64, f64, f64)>,
    /// Eq. 17's inertial terms left until `a_i` is known
    /// ([`crate::force_law::Eq17Acceleration::Consistent`]).
    pub(crate) inertia: Vec<InertialShare>,
    /// The chunk's particles' fluid candidates, kept between stages.
    pub(crate) neighbours: SolidNeighbours,
    /// One solid particle's fluid neighbours within the support, gathered
    /// before their pair terms are taken four at a time.
    pub(crate) near: Vec<Near>,
}

/// Calls `f(i, r_bi, r)` for every fluid particle `i` within `radius` of the
/// chunk's `k`-th solid particle at `x_b`, from the chunk's kept lists where
/// they are good (`listed`, [`SolidNeighbours::refresh`]) and from the grid
/// otherwise: the same pairs in the same order either way.
#[inline]
pub(super) fn fluid_within(
    stage: &Stage<'_>,
    listed: Option<&SolidNeighbours>,
    k: usize,
    x_b: DVec2,
    radius: f64,
    f: impl FnMut(usize, DVec2, f64),
) {
    match listed {
        Some(lists) => lists.for_each_within(stage, k, x_b, radius, f),
        None => stage
            .grid
            .for_each_within(&stage.particles.pos, x_b, radius, f),
    }
}
/// Every body's particle ranges cut into [`SolidChunk`]s.
pub(super) fn chunks_of(bodies: &[RigidBody]) -> Vec<SolidChunk> {
    let mut chunks = Vec::new();
    for (k, body) in bodies.iter().enumerate() {
        let r = body.particles.clone();
        let mut start = r.start;
        while start < r.end {
            let end = (start + CHUNK).min(r.end);
            chunks.push(SolidChunk {
                body: k,
                range: start..end,
                ..SolidChunk::default()
            });
            start = end;
        }
    }
    chunks
}
