//! How much of a core this process gets right now, so that timings taken on
//! a shared virtual machine can be told apart from changes in the code.
//!
//! On a shared virtual machine the same binary can run a third slower from
//! one run to the next with no stolen time reported (docs/perf-log/2026-12.md,
//! step 18). Two probes tell the two usual causes apart:
//! - **latency**: a chain of dependent `f64` multiply–adds. Each link waits
//!   for the one before, so a link takes a fixed number of cycles and
//!   follows the clock the core runs at.
//! - **throughput**: sixteen such chains side by side (the compiler packs
//!   them two to an SSE2 register). They keep the arithmetic units busy, so
//!   a link takes a fraction of a cycle, and twice as long when another
//!   virtual machine's thread shares the physical core (a hyperthread
//!   sibling). The latency probe barely notices such a
//!   neighbour; the pair loop, which is bound by the arithmetic units, does.
//!
//! Each thread of the pool reads both probes at once, so a core that is
//! shared shows as such when the other is not. Compare probes only on one
//! machine: the cycles a link takes differ between processors (`cpu.rs`
//! names the processor).

use serde::{Deserialize, Serialize};
use std::hint::black_box;
use std::time::Instant;

/// Links a chain in one timed slice: a few milliseconds at any clock.
const LINKS: u32 = 400_000;

/// The chains of the throughput probe: enough independent work to fill the
/// arithmetic units of any current core.
const CHAINS: usize = 16;

/// Slices timed; the fastest counts, so a slice that the operating system
/// interrupted does not.
const SLICES: usize = 5;

/// One reading of both probes, nanoseconds a link (lower is faster).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoreProbe {
    /// A link of one dependent chain: the clock.
    pub latency_ns: f64,
    /// A link of [`CHAINS`] independent chains: the clock and the share of
    /// the core's arithmetic units.
    pub throughput_ns: f64,
}

impl CoreProbe {
    /// Both probes, about 20 ms at the slowest readings seen here.
    pub fn measure() -> Self {
        Self {
            latency_ns: fastest_slice(chains::<1>) / f64::from(LINKS) * 1e9,
            throughput_ns: fastest_slice(chains::<CHAINS>) / (f64::from(LINKS) * CHAINS as f64)
                * 1e9,
        }
    }
}

/// The probes on every thread of the current rayon pool, all at once, so
/// each reads its core under the load the work puts on the machine (one
/// core of two can be shared when the other is not).
pub fn measure_each_thread() -> Vec<CoreProbe> {
    rayon::broadcast(|_| CoreProbe::measure())
}

/// The probes before and after some work, one a thread of the pool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoreProbes {
    /// Measured before the work.
    pub before: Vec<CoreProbe>,
    /// Measured after it.
    pub after: Vec<CoreProbe>,
}

impl CoreProbes {
    /// The line `sph-cli bench` prints: each probe's readings, thread by
    /// thread, before and after.
    pub fn text(&self) -> String {
        let readings = |probes: &[CoreProbe], ns: fn(&CoreProbe) -> f64| {
            let v: Vec<String> = probes.iter().map(|p| format!("{:.3}", ns(p))).collect();
            v.join(" ")
        };
        let (b, a) = (&self.before, &self.after);
        format!(
            "latency {} / {} ns, throughput {} / {} ns a multiply-add (before / after, a thread each; lower is faster)",
            readings(b, |p| p.latency_ns),
            readings(a, |p| p.latency_ns),
            readings(b, |p| p.throughput_ns),
            readings(a, |p| p.throughput_ns),
        )
    }
}

/// [`measure_each_thread`] before and after `work`, and what `work`
/// returned.
pub fn around<T>(work: impl FnOnce() -> T) -> (T, CoreProbes) {
    let before = measure_each_thread();
    let out = work();
    let after = measure_each_thread();
    (out, CoreProbes { before, after })
}

/// The fastest of [`SLICES`] runs of `slice`, seconds.
fn fastest_slice(slice: impl Fn()) -> f64 {
    (0..SLICES)
        .map(|_| {
            let start = Instant::now();
            slice();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// `N` independent chains of [`LINKS`] multiply–adds `x ← x f + c`.
///
/// The inputs go through `black_box`, so the compiler can neither fold the
/// chains nor drop them as unused; without fast-math it keeps every
/// multiply and add of a chain, in order.
#[inline(never)]
fn chains<const N: usize>() {
    let (factor, offset) = black_box((0.999_999_9_f64, 1e-9_f64));
    let mut x: [f64; N] = black_box(std::array::from_fn(|k| 1.0 + k as f64 * 1e-3));
    for _ in 0..LINKS {
        for x in &mut x {
            *x = *x * factor + offset;
        }
    }
    black_box(x);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_probes_run_the_work_between_their_two_readings() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let (out, probes) = pool.install(|| around(|| 42));
        assert_eq!(out, 42);
        assert_eq!((probes.before.len(), probes.after.len()), (2, 2));
        for p in probes.before.iter().chain(&probes.after) {
            // A link is a few cycles: far above a picosecond at any clock,
            // and far below a microsecond unless the chains were not run as
            // written (folded away, or the work taken into the slices).
            for ns in [p.latency_ns, p.throughput_ns] {
                assert!(ns > 1e-3 && ns < 1e3, "{p:?}");
            }
        }
        assert!(probes.text().contains("before / after"));
    }
}
