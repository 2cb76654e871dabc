//! The wedge entry against the time step: the same case at several CFL
//! numbers, for each force law, with and without the paper's Shepard filter.
//!
//! RK4 itself converges fast in `dt`; what does not converge is anything done
//! once an evaluation or once a step whatever the step's length. Two such
//! things are in the paper's method: the Shepard filter every 20 steps
//! (Eq. 7–8), and Eq. 17's `a_i` when it is the previous evaluation's
//! ([`Eq17Acceleration::Lagged`](sph_waves::bodies::force_law::Eq17Acceleration)).

use super::plot::{Axes, Series, line_plot};
use super::report::{Check, checks_table, fmt, table};
use super::wedge::{Record, V0, at, record, theory};
use super::{Runner, Section, Tier};
use anyhow::Result;
use sph_waves::bodies::wedge_entry::Wetting;

/// A force-law set-up of the wedge and its basin.
struct Variant {
    label: &'static str,
    /// The label in run-folder names.
    slug: &'static str,
    /// The `force_law` of both bodies, as `--set` JSON.
    law: &'static str,
}

const VARIANTS: [Variant; 3] = [
    Variant {
        label: "unmodified",
        slug: "unmodified",
        law: r#""Unmodified""#,
    },
    Variant {
        label: "modified, lagged a_i",
        slug: "modified-lagged-a_i",
        law: r#"{"Modified":{"phi":1.1,"acceleration":"Lagged"}}"#,
    },
    Variant {
        label: "modified, consistent a_i",
        slug: "modified-consistent-a_i",
        law: r#"{"Modified":{"phi":1.1,"acceleration":"Consistent"}}"#,
    },
];

/// The largest minus the smallest, over the first (the smallest step's).
fn spread(values: &[f64]) -> f64 {
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    (max - min) / values[0].abs()
}

/// One variant's runs at every CFL number: V at `t_v` and penetration at `t_z`.
struct Sweep {
    velocity: Vec<f64>,
    depth: Vec<f64>,
    steps: Vec<u64>,
    /// Each run's V(t) in ms and m/s, for the plot.
    series: Vec<Vec<(f64, f64)>>,
}

/// Runs the wedge at each CFL number for each force law, with the filter
/// (and, in the quick tier, without it), and compares.
pub fn suite(runner: &Runner, tier: Tier) -> Result<Section> {
    let (dx, cfls, filters): (f64, &[f64], &[bool]) = match tier {
        Tier::Quick => (0.01, &[0.1, 0.25, 0.4], &[true, false]),
        Tier::Full => (0.004, &[0.1, 0.25], &[true]),
    };
    let t_wg = theory(Wetting::Wagner)
        .solve(V0, 1e-6, 1.0)
        .last()
        .map_or(0.0, |s| s.t);
    let (t_v, t_z) = (0.5 * t_wg, t_wg);
    let mut sweeps = Vec::new();
    for &filtered in filters {
        for v in &VARIANTS {
            let mut sweep = Sweep {
                velocity: Vec::new(),
                depth: Vec::new(),
                steps: Vec::new(),
                series: Vec::new(),
            };
            for &cfl in cfls {
                let law0 = format!("bodies.0.force_law={}", v.law);
                let law1 = format!("bodies.1.force_law={}", v.law);
                let cfl_set = format!("fluid.time_step.cfl={cfl}");
                let end = format!("time.end={}", t_z + 0.002);
                // The sound speed its published figures ran at (the case's
                // before 2026-12-24): the step's share is what is studied.
                let mut sets = vec![
                    "fluid.c0=40",
                    "time.probe_interval=0.0002",
                    "time.output_interval=0.01",
                    &end,
                    &cfl_set,
                    &law0,
                    &law1,
                ];
                if !filtered {
                    sets.push(r#"fluid.density_filter="None""#);
                }
                let case = runner.case("wedge", dx, &sets)?;
                let filter = if filtered { "shepard" } else { "nofilter" };
                let label = format!("dt-{}-{filter}-cfl{cfl}-{dx}", v.slug);
                let (dir, summary) = runner.run(&label, &case)?;
                let r: Record = record("run", &dir)?;
                sweep.velocity.push(at(&r.t, &r.velocity, t_v));
                sweep.depth.push(at(&r.t, &r.depth, t_z));
                sweep.steps.push(summary.steps);
                sweep
                    .series
                    .push(r.t.iter().map(|t| t * 1e3).zip(r.velocity).collect());
            }
            sweeps.push((filtered, v.label, sweep));
        }
    }

    let cfl_list = |f: &dyn Fn(f64) -> String| cfls.iter().map(|&c| f(c)).collect::<Vec<_>>();
    let mut header = vec!["force law".to_string(), "filter".to_string()];
    header.extend(cfl_list(&|c| format!("V, CFL {c}")));
    header.push("V spread".into());
    header.extend(cfl_list(&|c| format!("depth, CFL {c}")));
    header.push("depth spread".into());
    let mut rows = Vec::new();
    for (filtered, label, s) in &sweeps {
        let mut row = vec![
            label.to_string(),
            if *filtered {
                "Shepard, every 20 steps"
            } else {
                "none"
            }
            .to_string(),
        ];
        row.extend(s.velocity.iter().map(|&x| fmt(x)));
        row.push(format!("{:.1}%", 100.0 * spread(&s.velocity)));
        row.extend(s.depth.iter().map(|&x| fmt(x)));
        row.push(format!("{:.1}%", 100.0 * spread(&s.depth)));
        rows.push(row);
    }
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();

    // Checks. Without the filter nothing is done once a step: a law with no
    // lag must then be converged in the step. With it (the paper's set-up)
    // the consistent a_i must at least depend on the step less than the
    // lagged one.
    let find = |filtered: bool, label: &str| {
        sweeps
            .iter()
            .find(|(f, l, _)| *f == filtered && *l == label)
            .map(|(_, _, s)| s)
    };
    let range = format!("CFL {}–{}", cfls[0], cfls[cfls.len() - 1]);
    let quantities = |s: &Sweep| {
        [
            (format!("V at {:.1} ms", t_v * 1e3), spread(&s.velocity)),
            (
                format!("penetration at {:.1} ms", t_z * 1e3),
                spread(&s.depth),
            ),
        ]
    };
    let mut checks = Vec::new();
    for v in [&VARIANTS[0], &VARIANTS[2]] {
        if let Some(s) = find(false, v.label) {
            for (what, value) in quantities(s) {
                checks.push(Check::at_most(
                    format!("wedge dx = {dx}, no filter, {}: spread of {what} over {range}", v.label),
                    value,
                    0.01,
                    "1%: with nothing done once a step or an evaluation, RK4's own error at these steps is far smaller; what is left is the spray's particle-scale noise (the lagged a_i moves by 8% here)",
                ));
            }
        }
    }
    if let (Some(lagged), Some(consistent)) =
        (find(true, VARIANTS[1].label), find(true, VARIANTS[2].label))
    {
        for ((what, value), (_, lag)) in quantities(consistent).into_iter().zip(quantities(lagged))
        {
            checks.push(Check::at_most(
                format!(
                    "wedge dx = {dx}, Shepard filter, consistent a_i: spread of {what} over {range}"
                ),
                value,
                lag,
                "below the lagged a_i's: the lag's share goes, the filter's stays",
            ));
        }
    }

    // V(t) of both readings of Eq. 17 at every step, filter on (the paper's).
    let mut plotted = Vec::new();
    for (filtered, label, s) in &sweeps {
        if *filtered && label.starts_with("modified") {
            for (cfl, series) in cfls.iter().zip(&s.series) {
                plotted.push(Series::line(format!("{label}, CFL {cfl}"), series.clone()));
            }
        }
    }
    line_plot(
        &runner.out.join("time_step_velocity.svg"),
        &Axes {
            title: "Wedge entry, modified law: velocity at each time step",
            x: "t (ms)",
            y: "V (m/s, down)",
        },
        &plotted,
    )?;

    let steps: Vec<String> = sweeps
        .first()
        .map(|(_, _, s)| s.steps.iter().map(u64::to_string).collect())
        .unwrap_or_default();
    let mut md = format!(
        "### Wedge entry against the time step, dx = {dx} m\n\n\
         `cases/wedge.ron` at c0 = 40 m/s to t = {:.1} ms at CFL {} ({} steps for the first force law), each force law on the \
         wedge and the basin alike. V (m/s, down) at {:.1} ms, half Wagner's chine-wetting time, and the \
         penetration (m) at {:.1} ms; spread = (largest − smallest)/value at CFL {}. RK4 converges fast in \
         the step; what does not is what is done once an evaluation or a step whatever its length: the \
         Shepard filter every 20 steps (Eq. 7–8, the paper's), and Eq. 17's `a_i` when it is the previous \
         evaluation's (`Lagged`, the default).\n\n",
        (t_z + 0.002) * 1e3,
        cfls.iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        steps.join(", "),
        t_v * 1e3,
        t_z * 1e3,
        cfls[0],
    );
    md += &table(&header_refs, &rows);
    md += "\n![V against t at each time step](time_step_velocity.svg)\n\n";
    md += &checks_table(&checks);
    Ok(Section {
        markdown: md,
        checks,
    })
}
