//! Dam break: a column 2a high and a wide collapses along a dry floor. The
//! surge front is compared with Martin & Moyce (1952), and no particle may
//! leak through a wall. Both force laws, and both pair loops.

mod common;

use common::laws;
use sph_bodies::ForceLaw;
use sph_bodies::fluid::PairLoop;
use sph_bodies::scenes::{DamBreak, DamBreakResult};

/// Martin & Moyce (1952), n² = 2: `(T, Z)` with `T = t √(2g/a)`, `Z = x/a`.
pub fn martin_moyce() -> Vec<(f64, f64)> {
    include_str!("data/dambreak_martin_moyce_1952_n2_2_a225in_pysph.csv")
        .lines()
        .skip(1)
        .map(|l| {
            let mut v = l.split(',').map(|x| x.trim().parse::<f64>().unwrap());
            (v.next().unwrap(), v.next().unwrap())
        })
        .collect()
}

/// The data with the front still inside the tank (`Z < 4.5`; it is 5.5 a
/// long).
fn reference() -> Vec<(f64, f64)> {
    martin_moyce()
        .into_iter()
        .filter(|&(_, z)| z < 4.5)
        .collect()
}

/// Runs `case` to the last reference time, checks that no particle left
/// the tank and that the front follows the data (see the tolerances on
/// [`dam_break_front_follows_martin_moyce`]), and returns the run.
fn run_and_check(name: &str, case: DamBreak) -> DamBreakResult {
    let reference = reference();
    let run = case.run(reference.last().unwrap().0).unwrap();
    let (errors, mean) = run.front_errors(&reference);
    let listed: Vec<String> = errors
        .iter()
        .map(|e| format!("{:+.1}%", 100.0 * e))
        .collect();
    println!(
        "{name}: front error against Martin & Moyce at T = {:?}: {} (mean |error| {:.1}%)",
        reference.iter().map(|r| r.0).collect::<Vec<_>>(),
        listed.join(", "),
        100.0 * mean
    );
    let length = DamBreak::LENGTH * case.a;
    assert!(
        run.min.x > 0.0 && run.min.y > 0.0 && run.max_x < length,
        "{name}: a particle leaked through a wall"
    );
    assert!(
        mean < 0.20,
        "{name}: mean front error {:.1}% exceeds 20%",
        100.0 * mean
    );
    let last = errors.last().unwrap().abs();
    assert!(
        last < 0.12,
        "{name}: front error {:.1}% at the last point exceeds 12%",
        100.0 * last
    );
    run
}

/// Martin & Moyce's column was released by lifting a gate and ran over a real
/// floor, so the measured front lags an inviscid, instantly released column
/// early on; SPH codes generally run ahead of these data by 10–20% at
/// T < 2, converging later (the digitisation is of medium confidence too).
/// At a/dx = 20 we measure +19% to +22% for T ≤ 1.2, falling to +8–9% at
/// T = 3.3. The test asserts a mean |error| below 20% over the data with
/// Z < 4.5 (the tank is 5.5 a long) and below 12% at the last point, where
/// the release no longer dominates; either fails if the front stalls (a
/// leaking or sticky wall) or runs away (a wall that pushes).
#[test]
fn dam_break_front_follows_martin_moyce() {
    for (name, law) in laws() {
        let case = DamBreak {
            a: 0.1,
            resolution: 20,
            law,
            pair_loop: PairLoop::Gather,
        };
        run_and_check(name, case);
    }
}

/// `cases/dambreak.ron` takes each pair once. That loop sums the same
/// terms as the gather in another order, so the front must meet the same
/// tolerances and stay with the gather's. The two differ by rounding, about
/// 1e-16 of a sum a step; over the run's 3,700 steps the fronts drift
/// 5.7e-8 of `Z` apart at most (measured, 2026-12-23), and the test allows
/// 1e-5. A fault in the loop shows far above that: `j`'s share of Eq. 3
/// made a tenth of a per cent too large (tried) moves the front 1.4e-4 of
/// `Z` by T = 0.83.
/// At a/dx = 24 (1,152 particles) the particles make enough blocks for the
/// pair-once loop; at 20 it would fall back to the gather. The fronts must
/// also differ somewhere, or the pair-once loop did not run.
#[test]
fn each_pair_once_keeps_the_gathers_front() {
    let case = |pair_loop| DamBreak {
        a: 0.1,
        resolution: 24,
        law: ForceLaw::modified(1.10),
        pair_loop,
    };
    let gather = run_and_check("gather, a/dx = 24", case(PairLoop::Gather));
    let once = run_and_check("each pair once, a/dx = 24", case(PairLoop::EachPairOnce));
    let mut largest = 0.0_f64;
    for &(t, z) in &reference() {
        let gap = (once.front_at(t) - gather.front_at(t)).abs() / z;
        largest = largest.max(gap);
        assert!(gap < 1e-5, "the fronts differ by {gap:.2e} of Z at T = {t}");
    }
    println!("largest gap between the loops' fronts: {largest:.2e} of Z");
    assert!(
        once.front != gather.front,
        "each pair once gave the gather's bits: it did not run"
    );
}
