//! Two couplings taking part in a step as one, so that a coupling made of
//! parts (a flume's bodies and its sponges) does not forward the stage
//! protocol by hand.

use crate::shepard::ShepardSum;
use crate::{Coupling, FluidRates, HookError, Particles, Stage};
use glam::DVec2;
use sph_kernels::Permutation;

/// A coupling made of two parts that take their turn in order: the first's
/// ODE state comes first in the solver's vector, its forces are added first
/// and its [`Coupling::after_step`] runs first. Implementing this trait gives
/// the type [`Coupling`]; `(A, B)` implements it, so parts nest as tuples.
pub trait Composite: Send {
    /// The part that goes first.
    type First: Coupling;
    /// The part that goes second.
    type Second: Coupling;

    /// Both parts, to read.
    fn parts(&self) -> (&Self::First, &Self::Second);

    /// Both parts, to change.
    fn parts_mut(&mut self) -> (&mut Self::First, &mut Self::Second);
}

impl<A: Coupling, B: Coupling> Composite for (A, B) {
    type First = A;
    type Second = B;

    fn parts(&self) -> (&A, &B) {
        (&self.0, &self.1)
    }

    fn parts_mut(&mut self) -> (&mut A, &mut B) {
        (&mut self.0, &mut self.1)
    }
}

impl<T: Composite> Coupling for T {
    fn ode_len(&self) -> usize {
        let (a, b) = self.parts();
        a.ode_len() + b.ode_len()
    }

    fn read_ode(&self, y: &mut [f64]) {
        let (a, b) = self.parts();
        let (ya, yb) = y.split_at_mut(a.ode_len());
        a.read_ode(ya);
        b.read_ode(yb);
    }

    fn write_ode(&mut self, t: f64, y: &[f64]) {
        let (a, b) = self.parts_mut();
        let (ya, yb) = y.split_at(a.ode_len());
        a.write_ode(t, ya);
        b.write_ode(t, yb);
    }

    fn stage_rates(
        &mut self,
        stage: &Stage<'_>,
        rates: &mut FluidRates,
        ode_rates: &mut [f64],
    ) -> Result<(), HookError> {
        let (a, b) = self.parts_mut();
        let (ra, rb) = ode_rates.split_at_mut(a.ode_len());
        a.stage_rates(stage, rates, ra)?;
        b.stage_rates(stage, rates, rb)
    }

    fn max_time_step(&self) -> f64 {
        let (a, b) = self.parts();
        a.max_time_step().min(b.max_time_step())
    }

    fn after_step(&mut self, t: f64, dt: f64, particles: &mut Particles) -> Result<(), HookError> {
        let (a, b) = self.parts_mut();
        a.after_step(t, dt, particles)?;
        b.after_step(t, dt, particles)
    }

    fn add_concentration_gradient(&self, stage: &Stage<'_>, grad_c: &mut [DVec2]) {
        let (a, b) = self.parts();
        a.add_concentration_gradient(stage, grad_c);
        b.add_concentration_gradient(stage, grad_c);
    }

    fn add_shepard_sums(&self, stage: &Stage<'_>, sums: &mut [ShepardSum]) {
        let (a, b) = self.parts();
        a.add_shepard_sums(stage, sums);
        b.add_shepard_sums(stage, sums);
    }

    fn fluid_reordered(&mut self, perm: &Permutation) {
        let (a, b) = self.parts_mut();
        a.fluid_reordered(perm);
        b.fluid_reordered(perm);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A part with `n` ODE entries that records what it was given: its
    /// state is `base + k`, its rates `10 base + k`, and its time-step bound.
    struct Part {
        n: usize,
        base: f64,
        written: Vec<f64>,
        bound: f64,
        after: Vec<&'static str>,
        name: &'static str,
    }

    impl Part {
        fn new(n: usize, base: f64, bound: f64, name: &'static str) -> Self {
            Part {
                n,
                base,
                written: Vec::new(),
                bound,
                after: Vec::new(),
                name,
            }
        }
    }

    impl Coupling for Part {
        fn ode_len(&self) -> usize {
            self.n
        }
        fn read_ode(&self, y: &mut [f64]) {
            assert_eq!(y.len(), self.n);
            for (k, v) in y.iter_mut().enumerate() {
                *v = self.base + k as f64;
            }
        }
        fn write_ode(&mut self, _t: f64, y: &[f64]) {
            self.written = y.to_vec();
        }
        fn max_time_step(&self) -> f64 {
            self.bound
        }
        fn after_step(&mut self, _t: f64, _dt: f64, p: &mut Particles) -> Result<(), HookError> {
            // Each part moves the first particle by its base: the order shows.
            p.pos[0].x = 2.0 * p.pos[0].x + self.base;
            self.after.push(self.name);
            Ok(())
        }
    }

    #[test]
    fn parts_share_the_ode_vector_in_order_and_the_smaller_step() {
        let mut both = (Part::new(2, 1.0, 0.3, "a"), Part::new(3, 100.0, 0.2, "b"));
        assert_eq!(both.ode_len(), 5);
        let mut y = vec![0.0; 5];
        both.read_ode(&mut y);
        assert_eq!(y, [1.0, 2.0, 100.0, 101.0, 102.0]);
        both.write_ode(0.0, &[5.0, 6.0, 7.0, 8.0, 9.0]);
        assert_eq!(both.0.written, [5.0, 6.0]);
        assert_eq!(both.1.written, [7.0, 8.0, 9.0]);
        assert_eq!(both.max_time_step(), 0.2);
    }

    #[test]
    fn the_first_part_acts_first_after_a_step() {
        let mut both = (Part::new(0, 1.0, 1.0, "a"), Part::new(0, 10.0, 1.0, "b"));
        let mut p = Particles::uniform(vec![DVec2::ZERO], vec![DVec2::ZERO], 1000.0, 1.0);
        both.after_step(0.0, 0.1, &mut p).unwrap();
        // a then b: 2 (2·0 + 1) + 10 = 12; b then a would give 2·10 + 1 = 21.
        assert_eq!(p.pos[0].x, 12.0);
        assert_eq!((both.0.after.len(), both.1.after.len()), (1, 1));
    }

    #[test]
    fn three_parts_nest_as_tuples() {
        let mut three = (
            Part::new(1, 1.0, 0.5, "a"),
            (Part::new(2, 10.0, 0.4, "b"), Part::new(1, 20.0, 0.6, "c")),
        );
        assert_eq!(three.ode_len(), 4);
        let mut y = vec![0.0; 4];
        three.read_ode(&mut y);
        assert_eq!(y, [1.0, 10.0, 11.0, 20.0]);
        three.write_ode(0.0, &[4.0, 3.0, 2.0, 1.0]);
        assert_eq!(three.1.1.written, [1.0]);
        assert_eq!(three.max_time_step(), 0.4);
    }
}
