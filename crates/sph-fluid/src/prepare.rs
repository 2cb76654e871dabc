//! The next evaluation's pressure fields packed inside a stage update's loop
//! over the particles: the rates code's own method, which an integrator
//! calls instead of a separate pass.

use crate::pair_data::{PairInput, PairInput32, PressureFields, pack_particle};
use crate::stage_update::{self, Advance, CHUNK, EachNewState, StartArrays, StateArrays};
use crate::{FluidSettings, PairPrecision, Tait};
use glam::DVec2;
use rayon::prelude::*;
use sph_kernels::GridBox;

/// What a stage update that prepares the next evaluation reads beside its
/// state and rates.
pub(crate) struct PrepareFrom<'a> {
    pub(crate) mass: &'a [f64],
    /// The positions the neighbour list was built at, one per particle.
    pub(crate) reference: &'a [DVec2],
    pub(crate) eos: &'a Tait,
    pub(crate) settings: &'a FluidSettings,
    pub(crate) bbox: &'a GridBox,
}

impl PressureFields {
    /// Runs the stage update `step` over `state` and `start` and, for each
    /// new state in the same loop, evaluates the equation of state (Eq. 9)
    /// and packs the pair loop's inputs in the settings' precision: the same
    /// fields as [`PressureFields::update`] on the new state. Returns the
    /// largest squared displacement since the neighbour build (infinite when
    /// one is NaN).
    pub(crate) fn advance_and_pack(
        &mut self,
        state: StateArrays<'_>,
        start: StartArrays<'_>,
        step: Advance,
        from: PrepareFrom<'_>,
    ) -> f64 {
        let (eos, settings, bbox) = (from.eos, from.settings, from.bbox);
        let (ap, p_b) = (&settings.artificial_pressure, settings.background_pressure);
        let n = from.mass.len();
        self.p.resize(n, 0.0);
        let pack = |x, v, rho, mass| pack_particle(x, v, rho, mass, eos, ap, p_b);
        let stage = StagePass {
            state,
            start,
            mass: from.mass,
            reference: from.reference,
        };
        match settings.pair_precision {
            PairPrecision::F64 => {
                self.packed32.clear();
                self.packed.resize(n, PairInput::default());
                stage.run(bbox, step, &mut self.p, &mut self.packed, pack)
            }
            PairPrecision::F32 => {
                self.packed.clear();
                self.packed32.resize(n, PairInput32::default());
                let origin = bbox.min;
                stage.run(
                    bbox,
                    step,
                    &mut self.p,
                    &mut self.packed32,
                    |x, v, rho, mass| {
                        let (p, input) = pack(x, v, rho, mass);
                        (p, PairInput32::new(&input, origin))
                    },
                )
            }
        }
    }
}

/// A stage update that also packs the pair loop's inputs for the new state
/// (into `f64` or `f32` inputs, `T`) and measures the largest squared
/// displacement since the neighbour build (infinite when one is NaN).
struct StagePass<'a> {
    state: StateArrays<'a>,
    start: StartArrays<'a>,
    mass: &'a [f64],
    reference: &'a [DVec2],
}

impl StagePass<'_> {
    fn run<T: Send, P: Fn(DVec2, DVec2, f64, f64) -> (f64, T) + Sync>(
        self,
        bbox: &GridBox,
        step: Advance,
        pressure: &mut [f64],
        packed: &mut [T],
        pack: P,
    ) -> f64 {
        let extra = (
            pressure.par_chunks_mut(CHUNK),
            packed.par_chunks_mut(CHUNK),
            self.mass.par_chunks(CHUNK),
            self.reference.par_chunks(CHUNK),
        );
        let (max2, nan) = stage_update::chunks(self.state, self.start)
            .zip(extra.into_par_iter())
            .map(|((s, k), (pressure, packed, mass, reference))| {
                let mut prepare = Prepare {
                    bbox,
                    pack: &pack,
                    pressure,
                    packed,
                    mass,
                    reference,
                    max2: 0.0,
                    nan: false,
                };
                stage_update::advance_then(bbox, step, s, k, &mut prepare);
                (prepare.max2, prepare.nan)
            })
            .reduce(|| (0.0, false), |x, y| (x.0.max(y.0), x.1 | y.1));
        if nan { f64::INFINITY } else { max2 }
    }
}

/// One chunk's next evaluation prepared in the stage update's loop: the
/// pressure and packed pair inputs of each new state, and the largest
/// squared displacement since the neighbour build.
struct Prepare<'a, T, P> {
    bbox: &'a GridBox,
    pack: &'a P,
    pressure: &'a mut [f64],
    packed: &'a mut [T],
    mass: &'a [f64],
    reference: &'a [DVec2],
    max2: f64,
    nan: bool,
}

impl<T, P: Fn(DVec2, DVec2, f64, f64) -> (f64, T)> EachNewState for Prepare<'_, T, P> {
    #[inline(always)]
    fn visit(&mut self, i: usize, x: DVec2, v: DVec2, rho: f64) {
        (self.pressure[i], self.packed[i]) = (self.pack)(x, v, rho, self.mass[i]);
        let d2 = self.bbox.min_image(x - self.reference[i]).length_squared();
        self.max2 = if d2 > self.max2 { d2 } else { self.max2 };
        self.nan |= d2.is_nan();
    }
}
