//! Dam break: a column 2a high and a wide collapses along a dry floor. The
//! surge front is compared with Martin & Moyce (1952), and no particle may
//! leak through a wall. Both force laws.

mod common;

use common::laws;
use sph_bodies::scenes::DamBreak;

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
    let reference: Vec<(f64, f64)> = martin_moyce()
        .into_iter()
        .filter(|&(_, z)| z < 4.5)
        .collect();
    let t_end = reference.last().unwrap().0;
    for (name, law) in laws() {
        let case = DamBreak {
            a: 0.1,
            resolution: 20,
            law,
        };
        let run = case.run(t_end).unwrap();
        let errors: Vec<f64> = reference
            .iter()
            .map(|&(t, z)| (run.front_at(t) - z) / z)
            .collect();
        let mean = errors.iter().map(|e| e.abs()).sum::<f64>() / errors.len() as f64;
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
    }
}
