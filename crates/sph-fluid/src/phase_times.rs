//! Where the solver's wall time goes, phase by phase.

use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Wall-clock seconds the solver has spent in each phase of its steps,
/// measured on the thread that drives them (a phase's parallel loops
/// included). What a run spends besides these is its output and probes, the
/// choice of the time step and the state checks.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseTimes {
    /// Binning the particles into the grid, sorting them by cell and
    /// building the neighbour list.
    pub neighbour_search: f64,
    /// The fluid's rates, Eq. 3 and Eq. 4 summed over neighbours, with the
    /// equation of state where the stage update has not done it.
    pub fluid_rates: f64,
    /// What the couplings add: the walls' and bodies' forces, the bodies'
    /// motion, the sponge layers and the wave maker.
    pub coupling: f64,
    /// The RK4 stage updates, with the equation of state and the skin check
    /// done in the same pass.
    pub stage_update: f64,
    /// The density filter and the particle shifting after a step.
    pub filters: f64,
}

impl PhaseTimes {
    /// The phases' names and seconds, in a fixed order, for reports.
    pub fn named(&self) -> [(&'static str, f64); 5] {
        [
            ("neighbour search", self.neighbour_search),
            ("fluid rates", self.fluid_rates),
            ("coupling", self.coupling),
            ("stage update", self.stage_update),
            ("filters", self.filters),
        ]
    }

    /// The sum of the phases.
    pub fn total(&self) -> f64 {
        self.named().iter().map(|(_, s)| s).sum()
    }

    /// Phase by phase, `self + other` (a resumed run's totals).
    pub fn plus(&self, other: &Self) -> Self {
        self.combine(other, |a, b| a + b)
    }

    /// Phase by phase, `self − earlier`: the time spent since `earlier` was
    /// read from the same solver.
    pub fn since(&self, earlier: &Self) -> Self {
        self.combine(earlier, |a, b| a - b)
    }

    /// `f` of each phase of `self` and the same phase of `other`.
    fn combine(&self, other: &Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Self {
            neighbour_search: f(self.neighbour_search, other.neighbour_search),
            fluid_rates: f(self.fluid_rates, other.fluid_rates),
            coupling: f(self.coupling, other.coupling),
            stage_update: f(self.stage_update, other.stage_update),
            filters: f(self.filters, other.filters),
        }
    }
}

/// Seconds since `start`, to add to a phase.
pub(crate) fn seconds_since(start: Instant) -> f64 {
    start.elapsed().as_secs_f64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_and_differences_go_phase_by_phase() {
        let a = PhaseTimes {
            neighbour_search: 1.0,
            fluid_rates: 2.0,
            coupling: 3.0,
            stage_update: 4.0,
            filters: 5.0,
        };
        let b = PhaseTimes {
            neighbour_search: 0.5,
            ..PhaseTimes::default()
        };
        assert_eq!(a.total(), 15.0);
        assert_eq!(a.plus(&b).neighbour_search, 1.5);
        assert_eq!(a.plus(&b).since(&b), a);
        assert_eq!(a.named()[1], ("fluid rates", 2.0));
    }
}
