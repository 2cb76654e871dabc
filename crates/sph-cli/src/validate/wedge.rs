//! The wedge water entry (paper Section 4.2) against momentum theory (von
//! Kármán and Wagner wetting, with gravity) and Wagner's peak pressure, with
//! the modified and the unmodified fluid–solid force side by side.

use super::plot::{Axes, Series, line_plot};
use super::report::{Check, checks_table, fmt, table};
use super::{Runner, Section, Tier, column, read_csv};
use anyhow::Result;
use sph_waves::bodies::wedge_entry::{EntryState, EntryTheory, Wetting, wagner_peak_pressure};

const MASS: f64 = 60.0;
pub(super) const V0: f64 = 1.83;
const G: f64 = 9.81;
/// P1's distance from the centreline, m.
const P1_OFFSET: f64 = 0.05;

pub(super) fn theory(wetting: Wetting) -> EntryTheory {
    EntryTheory {
        deadrise: 10f64.to_radians(),
        width: 0.6,
        mass: MASS,
        rho: 1000.0,
        g: G,
        wetting,
    }
}

/// One SPH run's time series: t, penetration, velocity and acceleration
/// (down positive), P1.
pub(super) struct Record {
    pub(super) label: &'static str,
    pub(super) t: Vec<f64>,
    pub(super) depth: Vec<f64>,
    pub(super) velocity: Vec<f64>,
    pub(super) accel: Vec<f64>,
    pub(super) p1: Vec<f64>,
}

pub(super) fn record(label: &'static str, dir: &std::path::Path) -> Result<Record> {
    let (h, rows) = read_csv(&dir.join("probes.csv"))?;
    let t = column(&h, &rows, "t")?;
    let y = column(&h, &rows, "wedge.y")?;
    let v = column(&h, &rows, "wedge.v")?;
    let fy = column(&h, &rows, "wedge.fy")?;
    let p1 = column(&h, &rows, "P1")?;
    Ok(Record {
        label,
        depth: y.iter().map(|yk| y[0] - yk).collect(),
        velocity: v.iter().map(|v| -v).collect(),
        accel: fy.iter().map(|f| G - f / MASS).collect(),
        t,
        p1,
    })
}

/// Linear interpolation of a series at `t`.
pub(super) fn at(t: &[f64], y: &[f64], x: f64) -> f64 {
    let k = t.partition_point(|&s| s < x).clamp(1, t.len() - 1);
    y[k - 1] + (y[k] - y[k - 1]) * (x - t[k - 1]) / (t[k] - t[k - 1])
}

/// A theory quantity at `t`, interpolated; NaN past the chine-wetting time.
pub(super) fn along(path: &[EntryState], f: impl Fn(&EntryState) -> f64, t: f64) -> f64 {
    let ts: Vec<f64> = path.iter().map(|s| s.t).collect();
    if t > ts.last().copied().unwrap_or(0.0) + 1e-12 {
        return f64::NAN;
    }
    let ys: Vec<f64> = path.iter().map(f).collect();
    at(&ts, &ys, t)
}

/// Wagner's state when the spray root passes P1 (when c = 0.05 m) on the
/// Wagner path `wg`, and his peak pressure there, Pa.
pub(super) fn wagner_at_p1(wg: &[EntryState]) -> (EntryState, f64) {
    let z_p1 = theory(Wetting::Wagner).depth_at_half_width(P1_OFFSET);
    let at_p1 = wg
        .iter()
        .find(|s| s.depth >= z_p1)
        .copied()
        .unwrap_or(wg[0]);
    let p = wagner_peak_pressure(1000.0, at_p1.velocity, 10f64.to_radians());
    (at_p1, p)
}

/// Every 20th state of a theory's path as (t in ms, `f`), for a plot.
pub(super) fn series_of(path: &[EntryState], f: impl Fn(&EntryState) -> f64) -> Vec<(f64, f64)> {
    path.iter().step_by(20).map(|s| (s.t * 1e3, f(s))).collect()
}

/// Runs the wedge with both force laws and compares.
pub fn suite(runner: &Runner, tier: Tier) -> Result<Section> {
    let dx = match tier {
        Tier::Quick => 0.01,
        Tier::Full => 0.004,
    };
    let common = ["time.probe_interval=0.0002", "time.output_interval=0.005"];
    let modified = runner.case("wedge", dx, &common)?;
    let unmodified_sets: Vec<&str> = common
        .iter()
        .copied()
        .chain([
            "bodies.0.force_law=\"Unmodified\"",
            "bodies.1.force_law=\"Unmodified\"",
        ])
        .collect();
    let unmodified = runner.case("wedge", dx, &unmodified_sets)?;
    let (dir_m, sum_m) = runner.run(&format!("wedge-modified-{dx}"), &modified)?;
    let (dir_u, sum_u) = runner.run(&format!("wedge-unmodified-{dx}"), &unmodified)?;
    // The probes' y is the centre of gravity; penetration is its drop.
    let runs = [record("modified", &dir_m)?, record("unmodified", &dir_u)?];

    let vk = theory(Wetting::VonKarman).solve(V0, 1e-6, 1.0);
    let wg = theory(Wetting::Wagner).solve(V0, 1e-6, 1.0);
    let t_vk = vk.last().map_or(0.0, |s| s.t);
    let t_wg = wg.last().map_or(0.0, |s| s.t);
    let (at_p1, p_wagner) = wagner_at_p1(&wg);

    // The comparison table: at the Wagner chine-wetting time and at the
    // von Kármán one, V and depth; P1's peak.
    let times = [0.5 * t_wg, t_wg, t_vk];
    let mut rows = Vec::new();
    for &t in &times {
        let mut row = vec![
            format!("V at t = {:.1} ms (m/s)", t * 1e3),
            fmt(along(&vk, |s| s.velocity, t)),
            fmt(along(&wg, |s| s.velocity, t)),
        ];
        for r in &runs {
            row.push(fmt(at(&r.t, &r.velocity, t)));
        }
        rows.push(row);
    }
    let peak = |r: &Record| {
        r.p1.iter()
            .copied()
            .filter(|p| p.is_finite())
            .fold(0.0, f64::max)
    };
    let mut prow = vec!["P1 peak (kPa)".to_string(), "–".into(), fmt(p_wagner / 1e3)];
    for r in &runs {
        prow.push(fmt(peak(r) / 1e3));
    }
    rows.push(prow);
    let mut erow = vec![
        "P1 peak error vs Wagner".to_string(),
        "–".into(),
        "–".into(),
    ];
    for r in &runs {
        erow.push(format!("{:+.0}%", (peak(r) / p_wagner - 1.0) * 100.0));
    }
    rows.push(erow);
    rows.push(vec![
        "paper: P1 peak error vs experiment".into(),
        "–".into(),
        "–".into(),
        "11%".into(),
        "35%".into(),
    ]);

    // Checks. The momentum theories bracket the entry: von Kármán's wetted
    // width is the smallest a wedge can have (no pile-up), Wagner's the
    // largest of the classical models, so the penetration at the Wagner
    // chine-wetting time lies between theirs unless the force law is wrong.
    let (z_wg, z_vk) = (along(&wg, |s| s.depth, t_wg), along(&vk, |s| s.depth, t_wg));
    let mut checks = Vec::new();
    for r in &runs {
        let z = at(&r.t, &r.depth, t_wg);
        checks.push(Check::within(
            format!("wedge {} dx = {dx}: penetration at t = {:.1} ms (m)", r.label, t_wg * 1e3),
            z,
            (0.8 * z_wg, 1.1 * z_vk),
            format!(
                "between Wagner ({}) and von Kármán ({}), 20% below and 10% above: the wetted width at this dx is resolved to ±2 dx",
                fmt(z_wg),
                fmt(z_vk)
            ),
        ));
    }

    let mut v_series = vec![
        Series::line("von Kármán", series_of(&vk, |s| s.velocity)),
        Series::line("Wagner", series_of(&wg, |s| s.velocity)),
    ];
    let mut a_series = vec![
        Series::line("von Kármán", series_of(&vk, |s| s.acceleration)),
        Series::line("Wagner", series_of(&wg, |s| s.acceleration)),
    ];
    let mut p_series = Vec::new();
    let t_max = 1.5 * t_vk;
    for r in &runs {
        let keep = |y: &[f64]| -> Vec<(f64, f64)> {
            r.t.iter()
                .zip(y)
                .filter(|(t, _)| **t <= t_max)
                .map(|(t, y)| (t * 1e3, *y))
                .collect()
        };
        v_series.push(Series::line(
            format!("wavesph {}", r.label),
            keep(&r.velocity),
        ));
        a_series.push(Series::line(format!("wavesph {}", r.label), keep(&r.accel)));
        p_series.push(Series::line(
            format!("wavesph {}", r.label),
            keep(&r.p1.iter().map(|p| p / 1e3).collect::<Vec<_>>()),
        ));
    }
    p_series.push(Series::points(
        "Wagner peak",
        vec![(at_p1.t * 1e3, p_wagner / 1e3)],
    ));
    let out = &runner.out;
    line_plot(
        &out.join("wedge_velocity.svg"),
        &Axes {
            title: "Wedge entry: velocity",
            x: "t (ms)",
            y: "V (m/s, down)",
        },
        &v_series,
    )?;
    line_plot(
        &out.join("wedge_acceleration.svg"),
        &Axes {
            title: "Wedge entry: acceleration",
            x: "t (ms)",
            y: "a (m/s², down)",
        },
        &a_series,
    )?;
    line_plot(
        &out.join("wedge_p1.svg"),
        &Axes {
            title: "Wedge entry: pressure at P1",
            x: "t (ms)",
            y: "p (kPa)",
        },
        &p_series,
    )?;
    let mut md = format!(
        "### Wedge water entry (paper Section 4.2), dx = {dx} m\n\n\
         `cases/wedge.ron`: 10° deadrise, 0.6 m wide, 60 kg/m, 1.83 m/s at touch-down; probes every 0.2 ms. \
         Momentum theory `d/dt[(M + ½πρc²)V] = Mg − ρgζ²/tan β` with `c = ζ/tan β` (von Kármán) or \
         `c = (π/2)ζ/tan β` (Wagner), until the chines wet (Wagner at {:.1} ms, von Kármán at {:.1} ms); \
         Wagner's `p = ½ρV²π²/(4 tan²β)` = {} kPa when the spray root passes P1 (t = {:.2} ms, V = {} m/s). \
         Runs: modified {} steps in {:.0} s, unmodified {} steps in {:.0} s.\n\n",
        t_wg * 1e3,
        t_vk * 1e3,
        fmt(p_wagner / 1e3),
        at_p1.t * 1e3,
        fmt(at_p1.velocity),
        sum_m.steps,
        sum_m.wall_seconds,
        sum_u.steps,
        sum_u.wall_seconds,
    );
    md += &table(
        &["quantity", "von Kármán", "Wagner", "modified", "unmodified"],
        &rows,
    );
    md += "\n![velocity](wedge_velocity.svg) ![acceleration](wedge_acceleration.svg) ![P1](wedge_p1.svg)\n\n";
    md += &checks_table(&checks);
    Ok(Section {
        markdown: md,
        checks,
    })
}
