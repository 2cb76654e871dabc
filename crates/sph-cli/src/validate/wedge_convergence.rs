//! The wedge entry (paper Section 4.2) converged in the sound speed and the
//! particle spacing: a grid of c0 × dx, each point compared with Wagner's and
//! von Kármán's momentum theories, with the compression the Tait equation
//! lets the slam cause.
//!
//! A weakly compressible run is only as incompressible as `c0` makes it:
//! the Tait equation gives `Δρ/ρ0 ≈ p/(ρ0 c0²)`, so Wagner's 121 kPa at P1
//! compresses the water by 7.6% at c0 = 40, 1.9% at 80 and 0.5% at 160. The
//! paper's own rule is below 1%.

use super::plot::{Axes, Series, line_plot};
use super::report::{Check, checks_table, fmt, table};
use super::wedge::{Record, V0, along, at, record, series_of, theory, wagner_at_p1};
use super::{Runner, Section, Tier, column, read_csv};
use anyhow::Result;
use sph_waves::bodies::fluid::Tait;
use sph_waves::bodies::wedge_entry::{EntryState, Wetting};
use std::path::Path;

/// The times V is reported at, s.
const TIMES: [f64; 5] = [0.005, 0.010, 0.015, 0.020, 0.025];
/// The sound speeds of the grid, m/s.
const C0S: [f64; 3] = [40.0, 80.0, 160.0];
/// The bundled case's sound speed, chosen from this grid (docs/validation.md).
const C0_DEFAULT: f64 = 160.0;
/// The paper's limit on the density's departure from ρ0.
const COMPRESSION_LIMIT: f64 = 0.01;
/// The half-width of the window the deceleration is averaged over, in
/// probe intervals (0.2 ms each): 1 ms in all, the slam's rise time is
/// about 3 ms.
const SMOOTH: usize = 2;

/// A force-law set-up of the wedge and its basin.
struct Law {
    label: &'static str,
    /// The `force_law` of both bodies, as `--set` JSON.
    set: &'static str,
}

const MODIFIED: Law = Law {
    label: "modified",
    set: r#"{"Modified":{"phi":1.1}}"#,
};
const UNMODIFIED: Law = Law {
    label: "unmodified",
    set: r#""Unmodified""#,
};

/// What a run's slam measures, until Wagner's chine wetting.
struct Slam {
    /// The largest deceleration, m/s² (the force's, averaged over 1 ms).
    decel: f64,
    /// The penetration at Wagner's chine wetting, m.
    depth: f64,
    p1_peak: f64,
    p1_time: f64,
    /// ρ/ρ0 − 1 at P1 at its peak, from the gauge's pressure by the Tait
    /// equation (Eq. 9).
    compression_at_gauge: f64,
    /// The fluid's largest ρ/ρ0 − 1 at the probe time of P1's peak, and
    /// over the slam.
    compression_at_peak: f64,
    compression_max: f64,
    /// The worst of V/(0.95 V_Wagner) (below 1: under the band) and
    /// V/(1.05 V_von Kármán) (above 1: over it).
    band_low: f64,
    band_high: f64,
}

/// One grid point's results.
struct Point {
    law: &'static str,
    dx: f64,
    c0: f64,
    v: Vec<f64>,
    slam: Slam,
    series: Vec<(f64, f64)>,
    steps: u64,
    wall: f64,
}

/// The grid of the tier: (dx, c0, law) with the modified law (the bundled
/// case's) at every point and the unmodified at the bundled c0.
fn grid(tier: Tier) -> Vec<(f64, f64, &'static Law)> {
    let dxs: &[f64] = match tier {
        Tier::Quick => &[0.01, 0.004],
        Tier::Full => &[0.01, 0.004, 0.002],
    };
    let mut g = Vec::new();
    for &dx in dxs {
        for c0 in C0S {
            g.push((dx, c0, &MODIFIED));
        }
        g.push((dx, C0_DEFAULT, &UNMODIFIED));
    }
    g
}

/// The centred moving average over `2 k + 1` samples.
fn smoothed(y: &[f64], k: usize) -> Vec<f64> {
    (0..y.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(k), (i + k + 1).min(y.len()));
            y[a..b].iter().sum::<f64>() / (b - a) as f64
        })
        .collect()
}

/// The largest compression `ρ/ρ0 − 1` over the fluid at each probe time.
fn compression(dir: &Path) -> Result<Vec<f64>> {
    let (h, rows) = read_csv(&dir.join("probes.csv"))?;
    column(&h, &rows, "density.max")
}

/// The density ratio minus one that the Tait equation (Eq. 9) gives
/// pressure `p`, about `p/(ρ0 c0²)`.
fn tait_compression(p: f64, rho0: f64, c0: f64, gamma: f64) -> f64 {
    Tait::new(rho0, c0, gamma).density(p) / rho0 - 1.0
}

fn measure(
    r: &Record,
    comp: &[f64],
    (wg, vk): (&[EntryState], &[EntryState]),
    t_wg: f64,
    fluid: &sph_waves::bodies::fluid::FluidSettings,
) -> Slam {
    let slam: Vec<usize> = (0..r.t.len()).filter(|&k| r.t[k] <= t_wg).collect();
    let decel = smoothed(&r.accel, SMOOTH);
    let peak_decel = slam.iter().map(|&k| -decel[k]).fold(0.0, f64::max);
    let k_peak = slam
        .iter()
        .copied()
        .filter(|&k| r.p1[k].is_finite())
        .max_by(|&a, &b| r.p1[a].total_cmp(&r.p1[b]))
        .unwrap_or(0);
    let comp_max = slam
        .iter()
        .map(|&k| comp[k])
        .filter(|c| c.is_finite())
        .fold(0.0, f64::max);
    let (mut low, mut high) = (f64::INFINITY, 0.0f64);
    for &k in &slam {
        let t = r.t[k];
        low = low.min(r.velocity[k] / (0.95 * along(wg, |s| s.velocity, t)));
        high = high.max(r.velocity[k] / (1.05 * along(vk, |s| s.velocity, t)));
    }
    Slam {
        decel: peak_decel,
        depth: at(&r.t, &r.depth, t_wg),
        p1_peak: r.p1[k_peak],
        p1_time: r.t[k_peak],
        compression_at_gauge: tait_compression(r.p1[k_peak], fluid.rho0, fluid.c0, fluid.gamma),
        compression_at_peak: comp[k_peak],
        compression_max: comp_max,
        band_low: low,
        band_high: high,
    }
}

/// Runs the grid and compares.
pub fn suite(runner: &Runner, tier: Tier) -> Result<Section> {
    let wg = theory(Wetting::Wagner).solve(V0, 1e-6, 1.0);
    let vk = theory(Wetting::VonKarman).solve(V0, 1e-6, 1.0);
    let t_wg = wg.last().map_or(0.0, |s| s.t);
    let end = format!("time.end={}", t_wg + 0.002);
    let mut points = Vec::new();
    let mut checks = Vec::new();
    for (dx, c0, law) in grid(tier) {
        let law0 = format!("bodies.0.force_law={}", law.set);
        let law1 = format!("bodies.1.force_law={}", law.set);
        let c0_set = format!("fluid.c0={c0}");
        let sets = [
            "time.probe_interval=0.0002",
            "time.output_interval=0.01",
            &end,
            &c0_set,
            &law0,
            &law1,
        ];
        let case = runner.case("wedge", dx, &sets)?;
        let label = format!("wedge-{}-c{c0}-{dx}", law.label);
        let Some((dir, summary)) = runner.run_or_record(&label, &case, &mut checks)? else {
            continue;
        };
        let r = record(law.label, &dir)?;
        let comp = compression(&dir)?;
        let slam = measure(&r, &comp, (&wg, &vk), t_wg, &case.fluid);
        points.push(Point {
            law: law.label,
            dx,
            c0,
            v: TIMES.iter().map(|&t| at(&r.t, &r.velocity, t)).collect(),
            slam,
            series: r
                .t
                .iter()
                .zip(&r.velocity)
                .filter(|(t, _)| **t <= t_wg + 0.002)
                .map(|(t, v)| (t * 1e3, *v))
                .collect(),
            steps: summary.steps,
            wall: summary.wall_seconds,
        });
    }

    // The theories' row: V at the times, their peak deceleration, the
    // penetration at Wagner's chine wetting, Wagner's P1 peak.
    let decel_of = |path: &[EntryState]| path.iter().map(|s| -s.acceleration).fold(0.0, f64::max);
    let (at_p1, p_wagner) = wagner_at_p1(&wg);
    let mut header: Vec<String> = vec!["law".into(), "dx (m)".into(), "c0 (m/s)".into()];
    header.extend(TIMES.iter().map(|t| format!("V {:.0} ms", t * 1e3)));
    header.extend(
        [
            "peak decel. (m/s²)",
            &format!("depth {:.1} ms (m)", t_wg * 1e3),
            "P1 peak (kPa)",
            "at (ms)",
            "ρ/ρ0 − 1 at P1, its peak",
            "fluid's max ρ/ρ0 − 1 then",
            "fluid's max ρ/ρ0 − 1, slam",
            "steps",
            "wall s",
        ]
        .map(String::from),
    );
    let mut rows = Vec::new();
    for (name, path, p) in [("von Kármán", &vk, None), ("Wagner", &wg, Some(p_wagner))] {
        let mut row = vec![name.to_string(), "–".into(), "∞".into()];
        row.extend(TIMES.iter().map(|&t| fmt(along(path, |s| s.velocity, t))));
        row.push(fmt(decel_of(path)));
        row.push(fmt(along(path, |s| s.depth, t_wg)));
        row.push(p.map_or("–".into(), |p| fmt(p / 1e3)));
        row.push(p.map_or("–".into(), |_| format!("{:.2}", at_p1.t * 1e3)));
        row.push(p.map_or("–".into(), |p| {
            format!(
                "{:.2}% at c0 = {C0_DEFAULT:.0}",
                100.0 * tait_compression(p, 1000.0, C0_DEFAULT, 7.0)
            )
        }));
        row.extend(["–", "–", "–", "–"].map(String::from));
        rows.push(row);
    }
    for p in &points {
        let mut row = vec![p.law.to_string(), p.dx.to_string(), format!("{:.0}", p.c0)];
        row.extend(p.v.iter().map(|&v| fmt(v)));
        row.push(fmt(p.slam.decel));
        row.push(fmt(p.slam.depth));
        row.push(fmt(p.slam.p1_peak / 1e3));
        row.push(format!("{:.2}", p.slam.p1_time * 1e3));
        row.push(format!("{:.2}%", 100.0 * p.slam.compression_at_gauge));
        row.push(format!("{:.2}%", 100.0 * p.slam.compression_at_peak));
        row.push(format!("{:.2}%", 100.0 * p.slam.compression_max));
        row.push(p.steps.to_string());
        row.push(format!("{:.0}", p.wall));
        rows.push(row);
    }
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();

    // Checks.
    let finest = points.iter().map(|p| p.dx).fold(f64::INFINITY, f64::min);
    let find = |law: &str, dx: f64, c0: f64| {
        points
            .iter()
            .find(|p| p.law == law && p.dx == dx && p.c0 == c0)
    };
    // The bundled sound speed keeps the slam's compression below 1%.
    for p in points.iter().filter(|p| p.c0 == C0_DEFAULT) {
        checks.push(Check::at_most(
            format!(
                "wedge {} dx = {} c0 = {:.0}: ρ/ρ0 − 1 at P1 at its peak",
                p.law, p.dx, p.c0
            ),
            p.slam.compression_at_gauge,
            COMPRESSION_LIMIT,
            "the paper's rule for a weakly compressible run, below 1%, where the slam is measured",
        ));
    }
    // Converging in c0: at the finest dx, halving the Mach number again
    // moves V and P1 less than the halving before.
    if let (Some(a), Some(b), Some(c)) = (
        find("modified", finest, C0S[0]),
        find("modified", finest, C0S[1]),
        find("modified", finest, C0S[2]),
    ) {
        let k15 = 2;
        checks.push(Check::at_most(
            format!("wedge modified dx = {finest}: |ΔV at 15 ms|, c0 80 → 160, over c0 40 → 80"),
            (c.v[k15] - b.v[k15]).abs() / (b.v[k15] - a.v[k15]).abs().max(1e-12),
            1.0,
            "convergence in c0: each halving of the Mach number must move V less than the one before",
        ));
        checks.push(Check::at_most(
            format!("wedge modified dx = {finest}: |ΔP1 peak|, c0 80 → 160, over c0 40 → 80"),
            (c.slam.p1_peak - b.slam.p1_peak).abs()
                / (b.slam.p1_peak - a.slam.p1_peak).abs().max(1e-12),
            1.0,
            "as for V",
        ));
    }
    // The paper's dx, both laws: V inside the Wagner–von Kármán band, ±5%,
    // until Wagner's chine wetting.
    if tier == Tier::Full {
        for law in [&MODIFIED, &UNMODIFIED] {
            if let Some(p) = find(law.label, finest, C0_DEFAULT) {
                checks.push(Check::within(
                    format!(
                        "wedge {} dx = {finest} c0 = {C0_DEFAULT:.0}: lowest V/(0.95 V_Wagner) to {:.1} ms",
                        p.law,
                        t_wg * 1e3
                    ),
                    p.slam.band_low,
                    (1.0, f64::INFINITY),
                    "Wagner's wetting is the widest, so its V the lowest, of the classical theories; 5% for the spray root's particle scale",
                ));
                checks.push(Check::at_most(
                    format!(
                        "wedge {} dx = {finest} c0 = {C0_DEFAULT:.0}: highest V/(1.05 V_von Kármán) to {:.1} ms",
                        p.law,
                        t_wg * 1e3
                    ),
                    p.slam.band_high,
                    1.0,
                    "von Kármán's wetting is the narrowest: no pile-up",
                ));
            }
        }
    }

    // V(t): every c0 at the finest dx, and every dx at the bundled c0.
    let theory_series = || {
        vec![
            Series::line("von Kármán", series_of(&vk, |s| s.velocity)),
            Series::line("Wagner", series_of(&wg, |s| s.velocity)),
        ]
    };
    let mut by_c0 = theory_series();
    let mut by_dx = theory_series();
    for p in points.iter().filter(|p| p.law == "modified") {
        if p.dx == finest {
            by_c0.push(Series::line(format!("c0 = {:.0}", p.c0), p.series.clone()));
        }
        if p.c0 == C0_DEFAULT {
            by_dx.push(Series::line(format!("dx = {}", p.dx), p.series.clone()));
        }
    }
    for (file, title, series) in [
        (
            "wedge_convergence_c0.svg",
            format!("Wedge entry, modified law, dx = {finest} m: V at each c0"),
            &by_c0,
        ),
        (
            "wedge_convergence_dx.svg",
            format!("Wedge entry, modified law, c0 = {C0_DEFAULT:.0} m/s: V at each dx"),
            &by_dx,
        ),
    ] {
        let axes = Axes {
            title: &title,
            x: "t (ms)",
            y: "V (m/s, down)",
        };
        line_plot(&runner.out.join(file), &axes, series)?;
    }

    let mut md = format!(
        "### Wedge entry converged in c0 and dx (paper Section 4.2)\n\n\
         `cases/wedge.ron` to t = {:.1} ms, probes every 0.2 ms, the modified law on the wedge and the \
         basin at every point and the unmodified at c0 = {C0_DEFAULT:.0}. V (m/s, down); the deceleration \
         is the hydrodynamic force's, averaged over 1 ms; the depth is the penetration at Wagner's chine \
         wetting ({:.1} ms). The compression `ρ/ρ0 − 1` is given three ways: at P1 at its peak, from the \
         gauge's pressure by the Tait equation (Eq. 9; about p/(ρ0 c0²)); the largest over the fluid's \
         particles (the `Density` probe) at that probe time; and the largest over the slam (t ≤ {:.1} ms). \
         A still basin 0.6 m deep starts at gD/c0² = {:.2}% (c0 = 40), {:.2}% (80), {:.3}% (160).\n\n",
        (t_wg + 0.002) * 1e3,
        t_wg * 1e3,
        t_wg * 1e3,
        100.0 * 9.81 * 0.6 / 1600.0,
        100.0 * 9.81 * 0.6 / 6400.0,
        100.0 * 9.81 * 0.6 / 25600.0,
    );
    md += &table(&header_refs, &rows);
    md +=
        "\n![V at each c0](wedge_convergence_c0.svg) ![V at each dx](wedge_convergence_dx.svg)\n\n";
    md += &checks_table(&checks);
    Ok(Section {
        markdown: md,
        checks,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothing_keeps_a_constant_and_averages_a_spike() {
        let flat = smoothed(&[2.0; 7], SMOOTH);
        assert!(flat.iter().all(|&v| (v - 2.0).abs() < 1e-15));
        let mut spike = vec![0.0; 9];
        spike[4] = 5.0;
        let s = smoothed(&spike, SMOOTH);
        // 5 over 2·2 + 1 samples, spread over the window.
        assert!((s[4] - 1.0).abs() < 1e-15 && (s[2] - 1.0).abs() < 1e-15);
        assert_eq!(s[1], 0.0);
    }

    #[test]
    fn the_compression_of_a_pressure_is_about_p_over_rho0_c0_squared() {
        // Wagner's 121 kPa at P1: 0.47% at c0 = 160, 1.9% at 80, 7.3% at 40
        // (the linear estimate 7.6% overshoots at this size).
        let x = tait_compression(121e3, 1000.0, 160.0, 7.0);
        approx::assert_relative_eq!(x, 121e3 / (1000.0 * 160.0 * 160.0), max_relative = 0.02);
        assert!(tait_compression(121e3, 1000.0, 40.0, 7.0) < 121e3 / 1.6e6);
    }

    #[test]
    fn the_grid_runs_the_unmodified_law_at_the_bundled_c0_only() {
        let g = grid(Tier::Full);
        assert_eq!(g.len(), 12);
        assert!(
            g.iter()
                .filter(|(_, _, l)| l.label == "unmodified")
                .all(|(_, c0, _)| *c0 == C0_DEFAULT)
        );
    }
}
