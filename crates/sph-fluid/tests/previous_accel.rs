//! The `Stage::previous_accel` contract: at every evaluation it holds each
//! fluid particle's total acceleration of the evaluation before (the
//! fluid's own and the coupling's share), in the current particle order,
//! also after the particles were re-sorted by cell. The modified force law
//! (Eq. 17) reads its `a_i` from it.

use sph_fluid::kernels::{DVec2, GridBox, Permutation};
use sph_fluid::{Coupling, FluidRates, FluidSettings, HookError, Particles, Solver, Stage};
use std::collections::HashMap;

/// Adds a force that differs from particle to particle, and checks what the
/// solver hands back one evaluation later.
#[derive(Default)]
struct Recorder {
    /// The total acceleration of each particle id at the last evaluation.
    last: HashMap<u32, DVec2>,
    evaluations: usize,
    checked: usize,
    reorders: usize,
    reordered_since_check: bool,
    reordered_and_checked: usize,
}

impl Coupling for Recorder {
    fn stage_rates(
        &mut self,
        stage: &Stage<'_>,
        rates: &mut FluidRates,
        _ode: &mut [f64],
    ) -> Result<(), HookError> {
        let ids = &stage.particles.id;
        if self.evaluations == 0 {
            assert!(stage.previous_accel.is_empty());
        } else {
            assert_eq!(stage.previous_accel.len(), ids.len());
            for (id, a) in ids.iter().zip(stage.previous_accel) {
                // Exactly the stored value: it is moved, never recomputed.
                assert_eq!(*a, self.last[id], "particle {id}");
            }
            self.checked += 1;
            if std::mem::take(&mut self.reordered_since_check) {
                self.reordered_and_checked += 1;
            }
        }
        for (a, &id) in rates.dvel.iter_mut().zip(ids) {
            *a += DVec2::new(0.01 * (id % 7) as f64, -0.02 * (id % 5) as f64);
        }
        self.last = ids
            .iter()
            .copied()
            .zip(rates.dvel.iter().copied())
            .collect();
        self.evaluations += 1;
        Ok(())
    }

    fn fluid_reordered(&mut self, perm: &Permutation) {
        if !perm.is_identity() && self.evaluations > 0 {
            self.reorders += 1;
            self.reordered_since_check = true;
        }
    }
}

#[test]
fn previous_accelerations_are_the_last_evaluations_totals_in_the_current_order() {
    let settings = FluidSettings {
        dx: 0.02,
        ..FluidSettings::default()
    };
    // A patch of water, 0.2 m square, spinning at 2 m/s at its edge, so
    // particles change cells. Listed top row first, so the first sort
    // permutes too.
    let n = 10;
    let mut pos = Vec::new();
    for row in (0..n).rev() {
        for col in 0..n {
            pos.push(DVec2::new(
                0.5 + (col as f64 + 0.5) * settings.dx,
                0.5 + (row as f64 + 0.5) * settings.dx,
            ));
        }
    }
    let centre = DVec2::splat(0.5 + 0.1);
    let vel = pos.iter().map(|&x| 20.0 * (x - centre).perp()).collect();
    let particles = Particles::uniform(pos.clone(), vel, settings.rho0, settings.particle_mass());
    let bbox = GridBox::new(DVec2::ZERO, DVec2::splat(1.5));
    let mut solver = Solver::new(settings, bbox, particles).unwrap();
    let mut recorder = Recorder::default();
    for _ in 0..60 {
        // Every step re-sorts, so a moved particle gets a new index.
        solver.invalidate_neighbours();
        solver.step(&mut recorder).unwrap();
    }
    assert_eq!(recorder.evaluations, 240);
    assert_eq!(recorder.checked, 239);
    assert!(
        recorder.reordered_and_checked > 0,
        "no re-sort between two evaluations ({} re-sorts): the test did not test the reordering",
        recorder.reorders
    );
    // What a snapshot saves for a restart is the last evaluation's.
    let ids = &solver.particles().id;
    for (id, a) in ids.iter().zip(solver.accelerations()) {
        assert_eq!(*a, recorder.last[id]);
    }
}
