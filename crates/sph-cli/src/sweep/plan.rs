//! A sweep's plan: every combination of the swept values, each force law,
//! and the empty-flume twins, as complete cases, checked before anything
//! runs and written to `sweep.json` so that cluster tasks and `--collect`
//! read the same runs.

use crate::case::{self, Case, Probe};
use crate::validate::floating;
use crate::validate::in_waves::{FIT_PERIODS, centre, cut_flume, end_time, wave_of, without_body};
use anyhow::{Context, Result, bail, ensure};
use serde::{Deserialize, Serialize};
use sph_waves::bodies::Shape;
use sph_waves::dispersion::LinearWave;
use sph_waves::paddle::PaddleStroke;
use std::f64::consts::TAU;
use std::path::Path;

/// More runs than this need `--yes`.
pub const MAX_RUNS_UNASKED: usize = 1000;

/// The plan's file in the sweep's folder.
pub const PLAN_FILE: &str = "sweep.json";

/// One swept quantity: a `--set` path and its values (JSON, as `--set`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Dot path into the case, as for `--set`.
    pub path: String,
    /// The values, as typed.
    pub values: Vec<String>,
}

/// A degree of freedom whose response the report shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Response {
    /// Horizontal motion of the centre of gravity over `a_I`.
    Sway,
    /// Vertical motion of the centre of gravity over `a_I`.
    Heave,
    /// Rotation over the incident slope `k a_I`.
    Roll,
}

impl Response {
    /// Its column in `probes.csv` for body `body`.
    pub fn column(self, body: &str) -> String {
        match self {
            Response::Sway => format!("{body}.x"),
            Response::Heave => format!("{body}.y"),
            Response::Roll => format!("{body}.angle"),
        }
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Response::Sway => "sway",
            Response::Heave => "heave",
            Response::Roll => "roll",
        }
    }
}

/// What a run is for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum RunKind {
    /// The body at point `point` with force law `law` (the case's own law
    /// when `None`).
    Body {
        /// Index into [`Plan::points`].
        point: usize,
        /// A label of [`floating::laws`], or `None` for the case's law.
        law: Option<String>,
    },
    /// The same flume without the body, for the incident wave at it.
    Empty,
}

/// One run of the sweep: its folder's name and its whole case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedRun {
    /// The folder under the sweep's `--out`.
    pub label: String,
    /// What it is for.
    pub kind: RunKind,
    /// The case it runs.
    pub case: Case,
}

/// One combination of the swept values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// One value per axis, in the axes' order.
    pub values: Vec<String>,
    /// The paddle's period there, s.
    pub period: f64,
    /// The label of its empty-flume twin (shared by points whose flume is
    /// the same).
    pub empty: Option<String>,
    /// What the sweep derived from the period, for the report.
    pub derived: Vec<String>,
}

/// The whole sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The case swept (its name).
    pub case: String,
    /// The body whose response is reported.
    pub body: String,
    /// Its degrees of freedom's responses.
    pub responses: Vec<Response>,
    /// The swept quantities.
    pub axes: Vec<Axis>,
    /// The force laws run at every point (empty: the case's own).
    pub laws: Vec<String>,
    /// The combinations.
    pub points: Vec<Point>,
    /// Every run, in the order of cluster tasks: index `i` is task `i`.
    pub runs: Vec<PlannedRun>,
    /// The command that made the plan.
    pub command: String,
}

/// What the user asked for.
#[derive(Debug, Clone)]
pub struct Request {
    /// The base case, after `--dx`, `--set` and `--t-end`.
    pub base: Case,
    /// `--set-list` and `--periods`.
    pub axes: Vec<Axis>,
    /// `--law`.
    pub laws: Vec<String>,
    /// `--body` (default: the case's only moving body).
    pub body: Option<String>,
    /// Paths the user set explicitly (`--set`, `--t-end`): the sweep does
    /// not derive them.
    pub explicit: Vec<String>,
    /// `--yes`: more than [`MAX_RUNS_UNASKED`] runs.
    pub yes: bool,
    /// The command line, for the report.
    pub command: String,
}

/// `PATH=V1,V2,…`: the commas between values, not those inside JSON
/// brackets, braces or strings.
pub fn parse_axis(text: &str) -> Result<Axis> {
    let (path, list) = text
        .split_once('=')
        .with_context(|| format!("--set-list `{text}` must look like path.to.field=v1,v2,…"))?;
    let path = path.trim();
    ensure!(!path.is_empty(), "--set-list `{text}`: no path before `=`");
    let mut values = Vec::new();
    let (mut depth, mut quoted, mut current) = (0i32, false, String::new());
    for c in list.chars() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                values.push(std::mem::take(&mut current).trim().to_string());
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    values.push(current.trim().to_string());
    ensure!(
        depth == 0 && !quoted,
        "--set-list {path}: unbalanced brackets or quotes in `{list}`"
    );
    if let Some(k) = values.iter().position(String::is_empty) {
        bail!("--set-list {path}: value {} of `{list}` is empty", k + 1);
    }
    Ok(Axis {
        path: path.to_string(),
        values,
    })
}

/// The path of the paddle's period in `case` (the stroke's variant).
pub fn period_path(case: &Case) -> Result<String> {
    let paddle = case
        .paddle
        .as_ref()
        .with_context(|| format!("{}: --periods needs a paddle", case.name))?;
    Ok(match paddle.stroke {
        PaddleStroke::Target { .. } => "paddle.stroke.Target.period",
        PaddleStroke::Explicit { .. } => "paddle.stroke.Explicit.period",
    }
    .to_string())
}

/// The moving body to report: `--body`, or the case's only moving one.
fn body_of(case: &Case, asked: Option<&str>) -> Result<(String, Vec<Response>)> {
    use crate::case::Motion;
    let moving: Vec<_> = case
        .bodies
        .iter()
        .filter(|b| matches!(b.motion, Motion::Heave | Motion::Roll | Motion::Free))
        .collect();
    let body = match asked {
        Some(name) => case
            .bodies
            .iter()
            .find(|b| b.name == name)
            .with_context(|| format!("--body {name}: {} has no body `{name}`", case.name))?,
        None => match moving.as_slice() {
            [one] => *one,
            [] => bail!("{}: no body moves with the fluid to sweep", case.name),
            _ => bail!(
                "{}: several moving bodies ({}); name one with --body",
                case.name,
                moving
                    .iter()
                    .map(|b| b.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
    };
    let responses = match body.motion {
        Motion::Heave => vec![Response::Heave],
        Motion::Roll => vec![Response::Roll],
        Motion::Free => vec![Response::Sway, Response::Heave, Response::Roll],
        _ => bail!(
            "--body {}: the body does not move with the fluid",
            body.name
        ),
    };
    ensure!(
        matches!(body.shape, Shape::Box { .. } | Shape::RoundBilge { .. }),
        "body `{}`: the sweep measures the incident wave at a box's or round-bilge hull's centre",
        body.name
    );
    Ok((body.name.clone(), responses))
}

/// Whether the user set `path` (or a field inside it) explicitly.
fn is_explicit(explicit: &[String], path: &str) -> bool {
    explicit.iter().any(|e| {
        e == path || e.starts_with(&format!("{path}.")) || path.starts_with(&format!("{e}."))
    })
}

/// Sets what the case derives from the paddle's period, unless the user set
/// it: each sponge's tuned wavelength and its width (the base case's width
/// in wavelengths; the flume is lengthened where a wider sponge would reach
/// over the gauges), the
/// Goda–Suzuki pair's spacing (`eta_up1` a quarter wavelength before
/// `eta_up2`, kept a depth from the paddle), the end time (the in-waves
/// suite's: the ramp, the fronts past every gauge and back, five periods to
/// fit) and a probe interval of T/60. The Biésel stroke of a `Target`
/// paddle follows its period by itself. Returns what it set.
pub fn derive_from_period(
    case: &mut Case,
    base: &Case,
    body: &str,
    explicit: &[String],
) -> Result<Vec<String>> {
    let (wave, _) = wave_of(case)?;
    let (base_wave, _) = wave_of(base)?;
    let period = TAU / wave.omega;
    let mut notes = Vec::new();
    // A right-hand sponge a wavelength wide (as many as the base's) that
    // would reach over the gauges gets the room it needs: the flume is
    // lengthened at the sponge's start, behind every gauge and body.
    for k in 0..case.sponges.len() {
        let s = case.sponges[k];
        let b = base.sponges.get(k).copied().unwrap_or(s);
        if !is_explicit(explicit, &format!("sponges.{k}.wavelength")) {
            case.sponges[k].wavelength = wave.length;
        }
        if !is_explicit(explicit, &format!("sponges.{k}.width")) {
            let wanted = b.width / base_wave.length * wave.length;
            let start = s.end - s.width;
            if matches!(s.side, sph_waves::sponge::Side::Right) && wanted > s.width {
                let extra = wanted - s.width;
                *case = cut_flume(case.clone(), start, -extra)?;
                notes.push(format!("the flume {extra:.3} m longer"));
            }
            case.sponges[k].width = wanted;
        }
        let s = case.sponges[k];
        notes.push(format!(
            "sponge {k}: {:.3} m = {:.2} L",
            s.width,
            s.width / wave.length
        ));
    }
    let x_paddle = case.paddle.as_ref().map_or(0.0, |p| p.x);
    let depth = case
        .fill
        .iter()
        .map(|f| f.max.y - f.min.y)
        .fold(0.0, f64::max);
    let up2 = case
        .surface_gauges()
        .find(|g| g.name == "eta_up2")
        .map(|g| g.x);
    if let Some(up2) = up2 {
        let index = case
            .probes
            .iter()
            .position(|p| matches!(p, Probe::Surface(g) if g.name == "eta_up1"));
        if let Some(k) = index
            && !is_explicit(explicit, &format!("probes.{k}"))
        {
            let x = (up2 - 0.25 * wave.length).max(x_paddle + depth);
            if let Probe::Surface(g) = &mut case.probes[k] {
                g.x = x;
            }
            notes.push(format!(
                "eta_up1 at {x:.3} m, {:.2} L before eta_up2",
                (up2 - x) / wave.length
            ));
        }
    }
    if !is_explicit(explicit, "time.end") {
        let x_body = centre(case, body)?.x;
        case.time.end = end_time(case, x_body, &wave, FIT_PERIODS.1);
        notes.push(format!("to t = {:.1} s", case.time.end));
    }
    if !is_explicit(explicit, "time.probe_interval") {
        case.time.probe_interval = Some(period / 60.0);
    }
    // A stroke gain is the empty flume's calibration at the base case's
    // period (docs/waves.md, "Calibrating the paddle"): another period
    // starts from Biésel's stroke. Its empty-flume twin measures the wave
    // that arrives, which the response is divided by.
    let gain_path = "paddle.stroke.Target.gain";
    if wave.omega != base_wave.omega
        && !is_explicit(explicit, gain_path)
        && let Some(PaddleStroke::Target { gain, .. }) = case.paddle.as_mut().map(|p| &mut p.stroke)
        && *gain != 1.0
    {
        notes.push(format!(
            "Biésel's stroke (the case's gain {gain} is its period's)"
        ));
        *gain = 1.0;
    }
    Ok(notes)
}

/// The window fitted: the last five periods of the run.
pub fn fit_from(case: &Case, period: f64) -> f64 {
    case.time.end - FIT_PERIODS.1 * period
}

/// Builds and checks every run: refuses an unknown path, a value that does
/// not fit, an unknown law and more than [`MAX_RUNS_UNASKED`] runs without
/// `--yes`, before anything runs.
pub fn plan(request: &Request) -> Result<Plan> {
    let base = &request.base;
    let (body, responses) = body_of(base, request.body.as_deref())?;
    let known: Vec<&str> = floating::laws().iter().map(|(l, _)| *l).collect();
    for law in &request.laws {
        ensure!(
            known.contains(&law.as_str()),
            "--law {law}: not one of {}",
            known.join(", ")
        );
    }
    let combinations: usize = request.axes.iter().map(|a| a.values.len()).product();
    let laws = request.laws.len().max(1);
    let total = combinations * laws;
    ensure!(
        total <= MAX_RUNS_UNASKED || request.yes,
        "the sweep makes {total} runs ({combinations} combinations × {laws} laws, and their \
         empty-flume twins); more than {MAX_RUNS_UNASKED} need --yes"
    );
    // Every path and value against the base case first, one at a time, so
    // the error names the first bad one and not a combination.
    for axis in &request.axes {
        for v in &axis.values {
            crate::overrides::apply_set(base, &format!("{}={v}", axis.path))
                .with_context(|| format!("--set-list {}: value `{v}`", axis.path))?;
        }
    }
    let mut points = Vec::new();
    let mut runs: Vec<PlannedRun> = Vec::new();
    let mut index = vec![0usize; request.axes.len()];
    loop {
        let values: Vec<String> = request
            .axes
            .iter()
            .zip(&index)
            .map(|(a, &i)| a.values[i].clone())
            .collect();
        let mut case = base.clone();
        for (a, v) in request.axes.iter().zip(&values) {
            case = crate::overrides::apply_set(&case, &format!("{}={v}", a.path))?;
        }
        let p = points.len();
        let (wave, _) = wave_of(&case).with_context(|| {
            format!(
                "point {p} ({}): the sweep needs a paddle with a period",
                values.join(", ")
            )
        })?;
        let period = TAU / wave.omega;
        let mut explicit = request.explicit.clone();
        // A swept path is the user's, not derived.
        explicit.extend(request.axes.iter().map(|a| a.path.clone()));
        let derived = derive_from_period(&mut case, base, &body, &explicit)?;
        case.name = format!("{}-sweep-{p:03}", base.name);
        case::build::check(&case).map_err(|(field, msg)| {
            anyhow::anyhow!("point {p} ({}): field `{field}`: {msg}", values.join(", "))
        })?;
        // The twin: the same flume without the body; points whose flumes
        // are equal share one.
        let mut empty = without_body(case.clone(), &body)?;
        empty.name = format!("{}-sweep-empty", base.name);
        let twin = match runs
            .iter()
            .find(|r| r.kind == RunKind::Empty && r.case == empty)
        {
            Some(r) => r.label.clone(),
            None => {
                let label = format!("empty-{p:03}");
                runs.push(PlannedRun {
                    label: label.clone(),
                    kind: RunKind::Empty,
                    case: empty,
                });
                label
            }
        };
        let law_list: Vec<Option<String>> = if request.laws.is_empty() {
            vec![None]
        } else {
            request.laws.iter().cloned().map(Some).collect()
        };
        for law in law_list {
            let mut c = case.clone();
            if let Some(label) = &law {
                let (_, force_law) = floating::laws()
                    .into_iter()
                    .find(|(l, _)| l == label)
                    .expect("checked above");
                let h_over_dx = c.fluid.h_over_dx;
                for b in c.bodies.iter_mut().filter(|b| b.name == body) {
                    *b = floating::with_law(b.clone(), force_law, h_over_dx);
                }
            }
            case::build::check(&c).map_err(|(field, msg)| {
                anyhow::anyhow!("point {p}, law {law:?}: field `{field}`: {msg}")
            })?;
            runs.push(PlannedRun {
                label: format!("point-{p:03}-{}", law.as_deref().unwrap_or("case-law")),
                kind: RunKind::Body { point: p, law },
                case: c,
            });
        }
        points.push(Point {
            values,
            period,
            empty: Some(twin),
            derived,
        });
        // The next combination, the last axis fastest.
        let mut k = request.axes.len();
        loop {
            if k == 0 {
                return Ok(Plan {
                    case: base.name.clone(),
                    body,
                    responses,
                    axes: request.axes.clone(),
                    laws: request.laws.clone(),
                    points,
                    runs,
                    command: request.command.clone(),
                });
            }
            k -= 1;
            index[k] += 1;
            if index[k] < request.axes[k].values.len() {
                break;
            }
            index[k] = 0;
        }
    }
}

impl Plan {
    /// Writes the plan to `dir/sweep.json`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let path = dir.join(PLAN_FILE);
        let tmp = dir.join(format!("{PLAN_FILE}.tmp"));
        std::fs::write(&tmp, serde_json::to_string_pretty(self)?)
            .with_context(|| format!("writing {}", tmp.display()))?;
        std::fs::rename(&tmp, &path).with_context(|| format!("writing {}", path.display()))?;
        Ok(())
    }

    /// Reads `dir/sweep.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(PLAN_FILE);
        let text = std::fs::read_to_string(&path).with_context(|| {
            format!(
                "reading {}: is {} a sweep's folder (made by `sph-cli sweep CASE --out {}`)?",
                path.display(),
                dir.display(),
                dir.display()
            )
        })?;
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
    }

    /// The run at index `i` (a cluster task's).
    pub fn run_at(&self, i: usize) -> Result<&PlannedRun> {
        self.runs.get(i).with_context(|| {
            format!(
                "--index {i}: the sweep has {} runs, indices 0–{}",
                self.runs.len(),
                self.runs.len().saturating_sub(1)
            )
        })
    }
}

/// The incident linear wave of a point's case.
pub fn wave_at(case: &Case) -> Result<LinearWave> {
    Ok(wave_of(case)?.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn barge() -> Case {
        let path = crate::case::find_case("barge", &crate::cases_dir()).unwrap();
        crate::case::load_case_file(&path).unwrap().0
    }

    fn gauge_x(case: &Case, name: &str) -> f64 {
        case.surface_gauges().find(|g| g.name == name).unwrap().x
    }

    #[test]
    fn values_split_at_top_level_commas_only() {
        let a = parse_axis(r#"bodies.1.restoring.sway={"stiffness":1,"damping":2},null"#).unwrap();
        assert_eq!(a.path, "bodies.1.restoring.sway");
        assert_eq!(a.values, [r#"{"stiffness":1,"damping":2}"#, "null"]);
        let a = parse_axis(r#"name="a,b", c"#).unwrap();
        assert_eq!(a.values, [r#""a,b""#, "c"]);
        assert!(
            parse_axis("fluid.c0=30,,40")
                .unwrap_err()
                .to_string()
                .contains("empty")
        );
        assert!(parse_axis("fluid.c0=[1,2").is_err());
        assert!(parse_axis("=1,2").is_err());
    }

    /// The base case's own period derives the base case's sponge and
    /// gauges; another period scales the sponge with the wavelength (the
    /// flume lengthened where it would reach the gauges) and keeps the
    /// Goda–Suzuki pair a quarter wavelength apart. What the user set stays.
    #[test]
    fn the_period_carries_the_sponge_the_gauge_pair_and_the_end_time() {
        let base = barge();
        let (w0, _) = wave_of(&base).unwrap();
        let mut same = base.clone();
        derive_from_period(&mut same, &base, "barge", &[]).unwrap();
        assert_relative_eq!(
            same.sponges[0].width,
            base.sponges[0].width,
            max_relative = 1e-12
        );
        assert_relative_eq!(same.sponges[0].wavelength, w0.length, max_relative = 1e-4);
        assert_relative_eq!(
            gauge_x(&same, "eta_up2") - gauge_x(&same, "eta_up1"),
            0.25 * w0.length,
            max_relative = 1e-9
        );
        let ratio = base.sponges[0].width / w0.length;
        for period in [0.8, 2.0] {
            let mut c = apply(&base, period);
            let notes = derive_from_period(&mut c, &base, "barge", &[]).unwrap();
            let wave = LinearWave::new(period, 0.9, 9.81).unwrap();
            let s = c.sponges[0];
            assert_relative_eq!(s.wavelength, wave.length, max_relative = 1e-12);
            assert_relative_eq!(s.width / wave.length, ratio, max_relative = 1e-12);
            // The sponge starts behind the last gauge, as in the base case.
            let last = c.surface_gauges().map(|g| g.x).fold(0.0, f64::max);
            assert!(s.end - s.width >= last, "T = {period}: {notes:?}");
            let longer = s.end - base.sponges[0].end;
            if period > 1.2 {
                let extra = s.width - base.sponges[0].width;
                assert_relative_eq!(longer, extra, max_relative = 1e-12);
                assert_relative_eq!(
                    c.fill[0].max.x - base.fill[0].max.x,
                    extra,
                    max_relative = 1e-12
                );
                assert_relative_eq!(
                    c.domain.max.x - base.domain.max.x,
                    extra,
                    max_relative = 1e-12
                );
            } else {
                assert_eq!(longer, 0.0, "a shorter wave keeps the flume");
            }
            assert_relative_eq!(
                gauge_x(&c, "eta_up2") - gauge_x(&c, "eta_up1"),
                0.25 * wave.length,
                max_relative = 1e-9
            );
            assert_eq!(c.time.probe_interval, Some(period / 60.0));
            crate::case::build::check(&c).unwrap();
        }
        // Set by the user: kept.
        let mut c = apply(&base, 2.0);
        c.sponges[0].width = 1.5;
        c.time.end = 7.0;
        derive_from_period(
            &mut c,
            &base,
            "barge",
            &["sponges.0.width".into(), "time.end".into()],
        )
        .unwrap();
        assert_eq!((c.sponges[0].width, c.time.end), (1.5, 7.0));
    }

    /// A calibrated paddle's gain belongs to its period: another period
    /// goes back to Biésel's stroke unless the user sets the gain.
    #[test]
    fn the_stroke_gain_stays_with_its_own_period() {
        let gain = crate::validate::in_waves::stroke_gain;
        let base = crate::overrides::apply_set(&barge(), "paddle.stroke.Target.gain=1.04").unwrap();
        let mut same = base.clone();
        derive_from_period(&mut same, &base, "barge", &[]).unwrap();
        assert_eq!(gain(&same), 1.04);
        let mut other = apply(&base, 1.6);
        derive_from_period(&mut other, &base, "barge", &[]).unwrap();
        assert_eq!(gain(&other), 1.0);
        let mut kept = apply(&base, 1.6);
        derive_from_period(
            &mut kept,
            &base,
            "barge",
            &["paddle.stroke.Target.gain".into()],
        )
        .unwrap();
        assert_eq!(gain(&kept), 1.04);
    }

    fn apply(base: &Case, period: f64) -> Case {
        crate::overrides::apply_set(base, &format!("paddle.stroke.Target.period={period}")).unwrap()
    }
}
