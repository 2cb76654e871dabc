//! How much of the processor time a run asked for the host gave to other
//! virtual machines: Linux's "steal" column of `/proc/stat`.
//!
//! On a shared virtual machine a virtual processor that has work can still
//! wait for the host to run it. The guest kernel counts that wait as steal.
//! On the AMD machine of docs/perf-log/2026-12.md (step 24) a two-thread bench of
//! the 10k dam break ran no faster than one thread while steal was 40–47% of
//! the time its processors wanted, so a figure taken then is the host's, not
//! the code's. (The Intel machines of steps 15–18 showed no steal while they
//! were slow: there a neighbour on the physical core, which the core probes
//! see, was the cause.)
//!
//! The share is `Δsteal / (Δsteal + Δbusy)` over every processor of the
//! machine, where busy is user, nice, system, irq and softirq time: the
//! fraction of the time that runnable work waited for the host. Idle
//! processors accrue no steal, so a one-thread run's share is not diluted
//! by the idle one. Other processes' work on the machine counts too, so the
//! share is a reading of the machine, as the core probes are.

use serde::{Deserialize, Serialize};

/// The machine's processor time so far, in the kernel's clock ticks
/// (`USER_HZ`, 100 a second), summed over its processors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CpuTicks {
    /// User, nice, system, irq and softirq time: work that ran.
    pub busy: u64,
    /// Time a processor with work waited for the host.
    pub steal: u64,
}

impl CpuTicks {
    /// The machine's ticks now; none where `/proc/stat` is missing or
    /// unreadable (not Linux).
    pub fn now() -> Option<Self> {
        Self::parse(&std::fs::read_to_string("/proc/stat").ok()?)
    }

    /// The ticks in the text of a `/proc/stat`: its first line, `cpu` and
    /// then user, nice, system, idle, iowait, irq, softirq and steal. A
    /// kernel too old to report steal (before 2.6.11) gives none.
    pub fn parse(stat: &str) -> Option<Self> {
        let line = stat.lines().next()?;
        let mut fields = line.split_whitespace();
        (fields.next()? == "cpu").then_some(())?;
        let v: Vec<u64> = fields
            .take(8)
            .map(|f| f.parse().ok())
            .collect::<Option<_>>()?;
        (v.len() == 8).then_some(())?;
        Some(Self {
            busy: v[0] + v[1] + v[2] + v[5] + v[6],
            steal: v[7],
        })
    }

    /// The share of the time from `self` to `later` that work waited for the
    /// host, 0–1; none when no processor had work in between (a stretch
    /// shorter than a tick).
    pub fn stolen_share_until(&self, later: &Self) -> Option<f64> {
        let steal = later.steal.checked_sub(self.steal)?;
        let busy = later.busy.checked_sub(self.busy)?;
        let wanted = steal + busy;
        (wanted > 0).then(|| steal as f64 / wanted as f64)
    }
}

/// The stolen share from the reading `before` (taken with
/// [`CpuTicks::now`]) until now; none where either cannot be read.
pub fn stolen_share_since(before: Option<CpuTicks>) -> Option<f64> {
    before
        .zip(CpuTicks::now())
        .and_then(|(b, a)| b.stolen_share_until(&a))
}

/// The stolen share over `work`, and what `work` returned; none where
/// `/proc/stat` cannot be read.
pub fn around<T>(work: impl FnOnce() -> T) -> (T, Option<f64>) {
    let before = CpuTicks::now();
    let out = work();
    (out, stolen_share_since(before))
}

/// A share for the lines `sph-cli` prints: "47.5% of the time the
/// processors had work", or "not measured". The kernel counts in ticks of
/// 10 ms, so a share is only as fine as the work is long: a second on two
/// processors is 200 ticks, half a percent each.
pub fn text(share: Option<f64>) -> String {
    match share {
        Some(s) => format!(
            "{:.1}% of the time the processors had work (the host ran other machines then)",
            100.0 * s
        ),
        None => "not measured (no /proc/stat, or less than a clock tick of work)".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two readings of a real `/proc/stat` taken here, 1 s of a two-thread
    /// bench apart (the `cpu0`/`cpu1` lines and the rest of the file cut).
    const BEFORE: &str = "cpu  1234171 0 119997 386061 2657 0 722 186534 0 0\ncpu0 616300 0 58242 195786 790 0 69 93719 0 0\n";
    const AFTER: &str = "cpu  1234380 0 120022 386139 2659 0 723 186747 0 0\n";

    #[test]
    fn the_share_is_steal_over_steal_and_busy_time() {
        let (b, a) = (
            CpuTicks::parse(BEFORE).unwrap(),
            CpuTicks::parse(AFTER).unwrap(),
        );
        assert_eq!(
            b,
            CpuTicks {
                busy: 1234171 + 119997 + 722,
                steal: 186534
            }
        );
        // 213 ticks stolen, 209 user + 25 system + 1 softirq ran; the 78
        // idle and 2 iowait ticks count in neither.
        let share = b.stolen_share_until(&a).unwrap();
        approx::assert_relative_eq!(share, 213.0 / 448.0, max_relative = 1e-12);
        assert!(text(Some(share)).starts_with("47.5% of the time"));
    }

    #[test]
    fn an_idle_stretch_or_a_counter_that_went_back_gives_none() {
        let b = CpuTicks::parse(BEFORE).unwrap();
        assert_eq!(b.stolen_share_until(&b), None);
        let a = CpuTicks::parse(AFTER).unwrap();
        assert_eq!(a.stolen_share_until(&b), None);
        assert!(text(None).starts_with("not measured"));
    }

    #[test]
    fn a_file_that_is_not_a_proc_stat_gives_none() {
        for bad in [
            "",
            "intr 1 2 3\n",
            "cpu  1 2 3 4 5 6 7\n",
            "cpu  1 2 x 4 5 6 7 8\n",
        ] {
            assert_eq!(CpuTicks::parse(bad), None, "{bad:?}");
        }
        // The machine running the tests: Linux in CI and here.
        if std::path::Path::new("/proc/stat").exists() {
            assert!(CpuTicks::now().is_some());
        }
    }
}
