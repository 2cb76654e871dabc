//! `sph-cli sweep --collect`: each finished run's response against the
//! incident wave of its empty-flume twin, into `sweep.csv`, `report.md` and
//! SVG plots of amplitude and phase against period, with potential flow
//! and a free decay's natural period where they are given.

use super::plan::{Plan, PlannedRun, Response, RunKind, fit_from, wave_at};
use crate::output::summary::Summary;
use crate::validate::decay::fit_damped;
use crate::validate::in_waves::{centre, gauge, harmonic, wrap_deg};
use crate::validate::plot::{Axes, Series, line_plot};
use crate::validate::report::{fmt, table};
use crate::validate::{column, read_csv};
use crate::wave_analysis::{WaveOptions, analyse};
use anyhow::{Context, Result};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

/// Where a run's error is kept when it fails, for the report.
pub const ERROR_FILE: &str = "sweep-error.txt";

/// One body run's figures, or why there are none.
#[derive(Debug, Clone)]
pub struct Row {
    /// Index into the plan's points.
    pub point: usize,
    /// The force law's label.
    pub law: String,
    /// The point's period, s.
    pub period: f64,
    /// `ok`, `failed: …` or `not run`.
    pub status: String,
    /// Incident height at the body's centre, from the twin, m.
    pub incident_at_body: f64,
    /// Goda–Suzuki on `eta_up1`/`eta_up2`: incident height (m) and `K_r`.
    pub incident_upstream: f64,
    /// Reflection coefficient.
    pub reflection: f64,
    /// `eta_down`'s height over the upstream incident height.
    pub transmission: f64,
    /// Per response: (RAO, lag behind the incident crest, deg).
    pub responses: Vec<(f64, f64)>,
}

impl Row {
    /// A row with its status and no figures (NaN).
    fn empty(plan: &Plan, run: &PlannedRun, point: usize, status: String) -> Self {
        Row {
            point,
            law: law_of(run),
            period: plan.points[point].period,
            status,
            incident_at_body: f64::NAN,
            incident_upstream: f64::NAN,
            reflection: f64::NAN,
            transmission: f64::NAN,
            responses: vec![(f64::NAN, f64::NAN); plan.responses.len()],
        }
    }
}

/// A potential-flow point: period, response, RAO and lag (deg).
pub type TheoryPoint = (f64, Response, f64, f64);

/// The run's status: its error file, its summary's exit state, or not run.
fn status_of(dir: &Path) -> String {
    if let Ok(e) = std::fs::read_to_string(dir.join(ERROR_FILE)) {
        return format!("failed: {}", e.trim().replace('\n', " "));
    }
    match Summary::read(dir) {
        Some(s) if s.exit_state == "completed" => "ok".into(),
        Some(s) => s.exit_state,
        None => "not run".into(),
    }
}

fn law_of(run: &PlannedRun) -> String {
    match &run.kind {
        RunKind::Body { law, .. } => law.clone().unwrap_or_else(|| "case law".into()),
        RunKind::Empty => "empty".into(),
    }
}

/// The figures of one body run against its twin.
fn figures(plan: &Plan, out: &Path, run: &PlannedRun, point: usize) -> Result<Row> {
    let p = &plan.points[point];
    let mut row = Row::empty(plan, run, point, status_of(&out.join(&run.label)));
    let twin = p.empty.as_deref().context("no empty twin")?;
    let twin_status = status_of(&out.join(twin));
    if row.status != "ok" {
        return Ok(row);
    }
    if twin_status != "ok" {
        row.status = format!("its empty twin {twin}: {twin_status}");
        return Ok(row);
    }
    let window = WaveOptions {
        from: Some(fit_from(&run.case, p.period)),
        period: Some(p.period),
        ..WaveOptions::default()
    };
    let empty = analyse(&out.join(twin), window)?;
    let at_body = gauge(&empty, "eta_body")?;
    row.incident_at_body = at_body.height;
    let dir = out.join(&run.label);
    let r = analyse(&dir, window)?;
    if let Some(up) = r
        .pairs
        .iter()
        .find(|g| g.gauges == ("eta_up1".to_string(), "eta_up2".to_string()))
    {
        row.incident_upstream = up.incident_height.unwrap_or(f64::NAN);
        row.reflection = up.reflection.unwrap_or(f64::NAN);
    }
    if let Ok(down) = gauge(&r, "eta_down") {
        row.transmission = down.height / row.incident_upstream;
    }
    let (h, rows) = read_csv(&dir.join("probes.csv"))?;
    let t = column(&h, &rows, "t")?;
    let k = wave_at(&run.case)?.k;
    let a_i = 0.5 * at_body.height;
    for (slot, response) in row.responses.iter_mut().zip(&plan.responses) {
        let name = response.column(&plan.body);
        let s = column(&h, &rows, &name)?;
        let (amp, phase, _, _) = harmonic(&t, &s, &r)
            .with_context(|| format!("{}: too few samples of {name}", dir.display()))?;
        let rao = match response {
            Response::Roll => amp / (k * a_i),
            Response::Sway | Response::Heave => amp / a_i,
        };
        *slot = (rao, wrap_deg((phase - at_body.phase).to_degrees()));
    }
    Ok(row)
}

/// Every body run's row, in plan order.
pub fn rows(plan: &Plan, out: &Path) -> Vec<Row> {
    plan.runs
        .iter()
        .filter_map(|run| match &run.kind {
            RunKind::Body { point, .. } => {
                Some(figures(plan, out, run, *point).unwrap_or_else(|e| {
                    Row::empty(plan, run, *point, format!("analysis failed: {e:#}"))
                }))
            }
            RunKind::Empty => None,
        })
        .collect()
}

/// `sweep.csv`: one line a body run.
pub fn csv(plan: &Plan, rows: &[Row]) -> String {
    let mut s = String::from("point");
    for a in &plan.axes {
        s += &format!(",{}", a.path);
    }
    s += ",period,law,incident_H_at_body,incident_H_upstream,K_r,K_t";
    for r in &plan.responses {
        s += &format!(",{0}_rao,{0}_lag_deg", r.name());
    }
    // Last, as it is free text.
    s += ",status\n";
    for row in rows {
        s += &row.point.to_string();
        for v in &plan.points[row.point].values {
            s += &format!(",\"{}\"", v.replace('"', "\"\""));
        }
        s += &format!(
            ",{},{},{},{},{},{}",
            row.period,
            row.law,
            row.incident_at_body,
            row.incident_upstream,
            row.reflection,
            row.transmission
        );
        for (rao, lag) in &row.responses {
            s += &format!(",{rao},{lag}");
        }
        s += &format!(",\"{}\"\n", row.status.replace('"', "'"));
    }
    s
}

/// Reads a potential-flow curve: CSV `period,dof,rao,lag_deg` after a
/// header, `#` lines ignored (`validation/potential_flow.py curve`).
pub fn read_theory(path: &Path) -> Result<Vec<TheoryPoint>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut points = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        // Comments, the header and a solver's stray log lines.
        if line.starts_with('#') || f.len() < 4 || f[0] == "period" {
            continue;
        }
        let dof = match f[1] {
            "sway" => Response::Sway,
            "heave" => Response::Heave,
            "roll" => Response::Roll,
            other => anyhow::bail!("{}:{}: unknown dof `{other}`", path.display(), n + 1),
        };
        let num = |s: &str| {
            s.parse::<f64>()
                .with_context(|| format!("{}:{}: `{s}` is not a number", path.display(), n + 1))
        };
        points.push((num(f[0])?, dof, num(f[2])?, num(f[3])?));
    }
    Ok(points)
}

/// A free decay's natural period and damping ratio for `response`, from
/// the first half of the run in `dir` (its body column), the frequency
/// sought within a factor 2.5 of `omega_guess`.
pub fn decay_of(
    dir: &Path,
    body: &str,
    response: Response,
    omega_guess: f64,
) -> Result<(f64, f64)> {
    let (h, rows) = read_csv(&dir.join("probes.csv"))?;
    let t = column(&h, &rows, "t")?;
    let s = column(&h, &rows, &response.column(body))?;
    let none = || {
        format!(
            "{}: no damped oscillation in {}",
            dir.display(),
            response.name()
        )
    };
    // The record's first half, where the ring-down stands above the noise
    // (the floating suite's decay runs 8 dry periods and fits the first 4).
    let t0 = t.first().copied().unwrap_or(0.0);
    let t1 = t.last().copied().unwrap_or(0.0);
    let (tw, sw): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(&s)
        .filter(|(tk, v)| **tk <= 0.5 * (t0 + t1) && v.is_finite())
        .map(|(tk, v)| (*tk, *v))
        .unzip();
    let fit = fit_damped(&tw, &sw, omega_guess).with_context(none)?;
    Ok((fit.natural_period(), fit.damping_ratio()))
}

/// What the report shows beside the runs.
#[derive(Debug, Default)]
pub struct Extras {
    /// Potential flow's curve.
    pub theory: Vec<TheoryPoint>,
    /// A free decay per response: natural period (s), damping ratio, source.
    pub decays: Vec<(Response, f64, f64, PathBuf)>,
}

/// Writes `sweep.csv`, `report.md` and the plots into `out`; returns the
/// rows.
pub fn collect(plan: &Plan, out: &Path, extras: &Extras) -> Result<Vec<Row>> {
    let rows = rows(plan, out);
    std::fs::write(out.join("sweep.csv"), csv(plan, &rows))
        .with_context(|| format!("writing {}", out.join("sweep.csv").display()))?;
    let laws: Vec<String> = {
        let mut l: Vec<String> = rows.iter().map(|r| r.law.clone()).collect();
        l.dedup();
        l.sort();
        l.dedup();
        l
    };
    // A body run's case (the twins have no body).
    let x_body = plan
        .runs
        .iter()
        .find(|r| matches!(r.kind, RunKind::Body { .. }))
        .and_then(|r| centre(&r.case, &plan.body).ok())
        .map_or(f64::NAN, |c| c.x);
    let mut md = format!(
        "## Sweep of `{}`: body `{}`\n\nCommand: `{}`\n\n{} points × {} law(s), {} runs with the \
         empty-flume twins. *RAO*: sway and heave amplitude over a_I, roll amplitude over k a_I, \
         a_I half the incident height at the body's centre (x = {x_body:.3} m) measured in the \
         twin without the body; *lag*: the motion's phase behind the incident crest there. \
         *K_r*: Goda–Suzuki on `eta_up1`/`eta_up2`; *K_t*: `eta_down`'s height over that \
         incident height. First-harmonic fits over each run's last five periods.\n\n",
        plan.case,
        plan.body,
        plan.command,
        plan.points.len(),
        plan.laws.len().max(1),
        plan.runs.len(),
    );
    let mut header: Vec<String> = vec!["point".into()];
    header.extend(plan.axes.iter().map(|a| format!("`{}`", a.path)));
    header.extend(
        ["T (s)", "law", "H at body (mm)", "K_r", "K_t"]
            .iter()
            .map(|s| s.to_string()),
    );
    for r in &plan.responses {
        header.push(format!("{} RAO", r.name()));
        header.push(format!("{} lag (deg)", r.name()));
    }
    header.push("status".into());
    let table_rows: Vec<Vec<String>> = rows
        .iter()
        .map(|row| {
            let mut v = vec![row.point.to_string()];
            v.extend(plan.points[row.point].values.iter().cloned());
            v.push(format!("{:.3}", row.period));
            v.push(row.law.clone());
            v.push(fmt(1e3 * row.incident_at_body));
            v.push(fmt(row.reflection));
            v.push(fmt(row.transmission));
            for (rao, lag) in &row.responses {
                v.push(fmt(*rao));
                v.push(if lag.is_finite() {
                    format!("{lag:.0}")
                } else {
                    "–".into()
                });
            }
            v.push(row.status.clone());
            v
        })
        .collect();
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    md += &table(&header_refs, &table_rows);
    md += "\nWhat the sweep derived from each point's period:\n\n";
    for (k, p) in plan.points.iter().enumerate() {
        md += &format!(
            "- point {k} (T = {:.3} s): {}\n",
            p.period,
            p.derived.join("; ")
        );
    }
    md += "\n";
    if !extras.decays.is_empty() {
        md += "Free decay in still water (markers on the plots):\n\n";
        for (r, tn, zeta, dir) in &extras.decays {
            md += &format!(
                "- {}: T_n = {tn:.3} s, ζ = {zeta:.3} ({})\n",
                r.name(),
                dir.display()
            );
        }
        md += "\n";
    }
    let wall: f64 = plan
        .runs
        .iter()
        .filter_map(|r| Summary::read(&out.join(&r.label)))
        .map(|s| s.wall_seconds)
        .sum();
    md += &format!("Wall time of the runs, summed: {:.0} min.\n\n", wall / 60.0);
    for (k, response) in plan.responses.iter().enumerate() {
        for (what, pick, y) in [
            ("amplitude", 0usize, "RAO"),
            ("phase", 1usize, "lag behind the incident crest (deg)"),
        ] {
            let mut series: Vec<Series> = laws
                .iter()
                .map(|law| {
                    let mut pts: Vec<(f64, f64)> = rows
                        .iter()
                        .filter(|r| &r.law == law)
                        .map(|r| {
                            let (rao, lag) = r.responses[k];
                            (r.period, if pick == 0 { rao } else { lag })
                        })
                        .collect();
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    Series::line(format!("wavesph, {law}"), pts)
                })
                .collect();
            let mut theory: Vec<(f64, f64)> = extras
                .theory
                .iter()
                .filter(|p| p.1 == *response)
                .map(|p| (p.0, if pick == 0 { p.2 } else { p.3 }))
                .collect();
            theory.sort_by(|a, b| a.0.total_cmp(&b.0));
            if !theory.is_empty() {
                series.push(Series::line("potential flow (Capytaine)", theory));
            }
            for (r, tn, zeta, _) in &extras.decays {
                if r == response {
                    let ys: Vec<f64> = series
                        .iter()
                        .flat_map(|s| s.points.iter().map(|p| p.1))
                        .filter(|v| v.is_finite())
                        .collect();
                    let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
                    let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    if lo.is_finite() {
                        series.push(Series::points(
                            format!("free decay T_n (ζ = {zeta:.3})"),
                            vec![(*tn, lo), (*tn, 0.5 * (lo + hi)), (*tn, hi)],
                        ));
                    }
                }
            }
            let file = format!("{}_{what}.svg", response.name());
            let title = format!("{}: {} {what} against period", plan.body, response.name());
            line_plot(
                &out.join(&file),
                &Axes {
                    title: &title,
                    x: "wave period T (s)",
                    y,
                },
                &series,
            )?;
            md += &format!("![{title}]({file})\n\n");
        }
    }
    let mut series = Vec::new();
    for law in &laws {
        for (name, get) in [
            ("K_r", (|r: &Row| r.reflection) as fn(&Row) -> f64),
            ("K_t", |r: &Row| r.transmission),
        ] {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| &r.law == law)
                .map(|r| (r.period, get(r)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            series.push(Series::line(format!("{name}, {law}"), pts));
        }
    }
    line_plot(
        &out.join("coefficients.svg"),
        &Axes {
            title: "reflection and transmission against period",
            x: "wave period T (s)",
            y: "coefficient",
        },
        &series,
    )?;
    md += "![reflection and transmission against period](coefficients.svg)\n";
    std::fs::write(out.join("report.md"), md)
        .with_context(|| format!("writing {}", out.join("report.md").display()))?;
    Ok(rows)
}

/// The period of a point, for the decay fit's first guess: the sweep's
/// median.
pub fn median_period(plan: &Plan) -> f64 {
    let mut p: Vec<f64> = plan.points.iter().map(|p| p.period).collect();
    p.sort_by(f64::total_cmp);
    p.get(p.len() / 2).copied().unwrap_or(1.0)
}

/// `2π / T`.
pub fn omega_of(period: f64) -> f64 {
    TAU / period
}
