//! The paper's floating bodies in regular waves (Sections 4.3–4.4): the
//! rolling barge and the heaving pile-supported breakwaters, each with the
//! modified and the unmodified force, and the same flume without the body.
//!
//! From each run's gauges (harmonic fits over the last periods, as
//! `sph-cli waves` does):
//!
//! - the incident wave at the body: height and phase at the body's centre in
//!   the run without it;
//! - the body's response: roll amplitude over the incident wave slope
//!   `k a_I`, or heave amplitude over `a_I`, and its phase lag behind the
//!   incident crest at the body's centre;
//! - the reflection coefficient, Goda–Suzuki on the two upstream gauges, and
//!   the transmission coefficient, the downstream height over the incident
//!   height of the same analysis;
//! - the hull pressure gauges' mean and first-harmonic amplitude.
//!
//! The experiments (Jung 2004, Tolba 1998) are not available to us. What is
//! asserted has a known answer: the flume delivers the asked-for wave to the
//! body, and a passive body cannot send on more energy than it receives,
//! `K_r² + K_t² ≤ 1`.

use super::plot::{Series, motion_plot, motion_points};
use super::report::{Check, checks_table, fmt, table};
use super::{Runner, Section, Tier, column, read_csv};
use crate::case::{Case, Probe, SurfaceGauge};
use crate::wave_analysis::{WaveOptions, WaveReport, analyse};
use anyhow::{Context, Result};
use glam::DVec2;
use sph_waves::bodies::Shape;
use sph_waves::dispersion::LinearWave;
use sph_waves::reflection::least_squares3;
use std::f64::consts::TAU;
use std::path::Path;

/// A floating body of the paper in its flume.
struct WaveBody {
    /// The bundled case and the body's name in it.
    case: &'static str,
    body: &'static str,
    /// Rolls (the barge) or heaves (the breakwaters).
    roll: bool,
    /// Particle spacing, m: quick and full tier (`None`: not in that tier).
    dx: (Option<f64>, f64),
    /// Quick tier only: stretches of flume cut out, `(x, length)`, so the
    /// body sits nearer the paddle and the sponge nearer the body.
    quick_cuts: &'static [(f64, f64)],
    /// The paper's errors against its experiment, modified / unmodified
    /// (roll amplitude, peak pressures), where it reports them.
    paper: &'static [(&'static str, &'static str)],
}

const BODIES: [WaveBody; 4] = [
    WaveBody {
        case: "barge",
        body: "barge",
        roll: true,
        // Draught 0.05 m: three spacings at 1/60 m.
        dx: (Some(1.0 / 60.0), 0.01),
        // The case file's flume is already short (the barge 1.35 L from
        // the paddle, the sponge 1.2 m behind the last gauge).
        quick_cuts: &[],
        paper: &[
            ("roll amplitude", "9% / 19%"),
            ("PG2 peak pressure", "48% / 58%"),
            ("PG3 peak pressure", "35% / 62%"),
        ],
    },
    WaveBody {
        case: "breakwater-a",
        body: "breakwater",
        roll: false,
        // H/dx = 3.7 as the quick barge's 3.6; the draught is 8 spacings.
        dx: (Some(0.0125), 0.006),
        // At this dx the shallow flume loses about 11% of H a wavelength, so
        // the body moves from 2.08 L to 1.46 L from the paddle (the upstream
        // pair to 0.38 L and 0.63 L, where the paddle's evanescent mode,
        // e^(−k₁x) with k₁ ≈ 8.3 m⁻¹, is down to 5% and 0.7%).
        quick_cuts: &[(0.3, 0.6)],
        paper: &[],
    },
    WaveBody {
        case: "breakwater-b",
        body: "breakwater",
        roll: false,
        // H/dx = 4.4, the draught 6.7 spacings. The body moves from 2.04 L
        // to 1.46 L, the upstream pair to 0.42 L and 0.67 L (the evanescent
        // mode, k₁ ≈ 9.1 m⁻¹, down to 0.6% and 0.03%).
        dx: (Some(0.0125), 0.006),
        quick_cuts: &[(0.45, 0.8)],
        paper: &[("PG1 peak pressure", "72% / 171%")],
    },
    // Not the paper's: free in sway, heave and roll in the barge's flume,
    // the body no parameter was chosen on. Its heave is reported.
    WaveBody {
        case: "round-bilge",
        body: "hull",
        roll: false,
        // The draught is 6 spacings at 1/60 m, 10 at 0.01 m.
        dx: (Some(1.0 / 60.0), 0.01),
        quick_cuts: &[],
        paper: &[],
    },
];

/// Bodies whose hulls should send on at least this share of the incident
/// energy, `K_r² + K_t²` (issue 40): the barge and the round-bilge hull,
/// whose rounded or shallow sections shed little.
const ENERGY_KEPT: (f64, &[&str]) = (0.85, &["barge", "round-bilge"]);

/// Cuts the stretch `x..x + length` out of the flume: everything beyond it
/// (bodies, gauges, sponges, the fill, the domain's end) moves upstream by
/// `length`. A body or gauge in the stretch is an error. A negative
/// `length` lengthens the flume instead: everything at or beyond `x` moves
/// downstream by `−length`, and the floor and fill stretch over the gap.
pub(crate) fn cut_flume(mut case: Case, x: f64, length: f64) -> Result<Case> {
    let from = x + length.max(0.0);
    let shift = |p: DVec2| {
        if p.x >= from {
            p - DVec2::new(length, 0.0)
        } else {
            p
        }
    };
    let inside = |px: f64| length > 0.0 && px > x && px < x + length;
    for b in &mut case.bodies {
        let points: Vec<DVec2> = match &b.shape {
            Shape::Box { min, max } | Shape::RoundBilge { min, max, .. } => vec![*min, *max],
            Shape::Polyline { points } => points.clone(),
            Shape::Polygon { vertices } => vertices.clone(),
            Shape::Wedge { keel, width, .. } => {
                vec![
                    *keel - DVec2::X * (0.5 * width),
                    *keel + DVec2::X * (0.5 * width),
                ]
            }
        };
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.x), hi.max(p.x))
            });
        let overlaps = match &b.shape {
            Shape::Polyline { points } => points.iter().any(|p| inside(p.x)),
            _ => length > 0.0 && lo < x + length && hi > x,
        };
        anyhow::ensure!(
            !overlaps,
            "body `{}` lies in the cut x = {x}–{} m",
            b.name,
            x + length
        );
        b.shape = match &b.shape {
            Shape::Box { min, max } => Shape::Box {
                min: shift(*min),
                max: shift(*max),
            },
            Shape::RoundBilge {
                min,
                max,
                bilge_radius,
            } => Shape::RoundBilge {
                min: shift(*min),
                max: shift(*max),
                bilge_radius: *bilge_radius,
            },
            Shape::Polyline { points } => Shape::Polyline {
                points: points.iter().map(|&p| shift(p)).collect(),
            },
            Shape::Polygon { vertices } => Shape::Polygon {
                vertices: vertices.iter().map(|&p| shift(p)).collect(),
            },
            Shape::Wedge {
                keel,
                width,
                deadrise_deg,
                height,
            } => Shape::Wedge {
                keel: shift(*keel),
                width: *width,
                deadrise_deg: *deadrise_deg,
                height: *height,
            },
        };
        b.cog = b.cog.map(shift);
    }
    for p in &mut case.probes {
        match p {
            Probe::Surface(g) => {
                anyhow::ensure!(!inside(g.x), "gauge `{}` is inside the cut", g.name);
                g.x = shift(DVec2::new(g.x, 0.0)).x;
            }
            Probe::Pressure { point, .. } => *point = shift(*point),
            Probe::Line(l) => {
                l.from = shift(l.from);
                l.to = shift(l.to);
            }
            Probe::Body { .. } | Probe::Volume { .. } | Probe::Density { .. } => {}
        }
    }
    for s in &mut case.sponges {
        s.end = shift(DVec2::new(s.end, 0.0)).x;
    }
    for f in &mut case.fill {
        f.max = shift(f.max);
    }
    case.domain.max = shift(case.domain.max);
    Ok(case)
}

/// The body's centre (its box's), m.
pub(crate) fn centre(case: &Case, body: &str) -> Result<DVec2> {
    let b = case
        .bodies
        .iter()
        .find(|b| b.name == body)
        .with_context(|| format!("{}: no body `{body}`", case.name))?;
    match b.shape {
        Shape::Box { min, max } | Shape::RoundBilge { min, max, .. } => Ok(0.5 * (min + max)),
        _ => anyhow::bail!("{}: body `{body}` is not a box", case.name),
    }
}

/// The same flume without `body` (and its probes), with a gauge at the
/// body's centre for the incident wave there.
pub(crate) fn without_body(mut case: Case, body: &str) -> Result<Case> {
    let x_c = centre(&case, body)?.x;
    case.name = format!("{}-empty", case.name);
    case.bodies.retain(|b| b.name != body);
    case.probes.retain(|p| match p {
        Probe::Body { body: b } => b != body,
        Probe::Pressure { body: b, .. } => b.as_deref() != Some(body),
        _ => true,
    });
    case.probes.push(Probe::Surface(SurfaceGauge {
        name: "eta_body".into(),
        x: x_c,
    }));
    Ok(case)
}

/// The paddle's stroke gain (`PaddleStroke::Target`'s `gain`; 1 for an
/// explicit stroke or none).
pub(crate) fn stroke_gain(case: &Case) -> f64 {
    use sph_waves::paddle::PaddleStroke;
    match case.paddle.as_ref().map(|p| p.stroke) {
        Some(PaddleStroke::Target { gain, .. }) => gain,
        _ => 1.0,
    }
}

/// `case` with its paddle at Biésel's stroke: the gain set to 1.
pub(crate) fn uncalibrated(mut case: Case) -> Case {
    use sph_waves::paddle::PaddleStroke;
    if let Some(PaddleStroke::Target { gain, .. }) = case.paddle.as_mut().map(|p| &mut p.stroke) {
        *gain = 1.0;
    }
    case
}

/// The flume's wave: period, wavelength, wavenumber, target height.
pub(crate) fn wave_of(case: &Case) -> Result<(LinearWave, f64)> {
    use sph_waves::paddle::PaddleStroke;
    let paddle = case.paddle.as_ref().context("no paddle")?;
    let PaddleStroke::Target {
        height,
        period,
        depth,
        ..
    } = paddle.stroke
    else {
        anyhow::bail!("{}: the paddle's stroke is not a target wave", case.name);
    };
    let wave = LinearWave::new(period, depth, case.fluid.gravity.length())
        .context("no linear wave for the paddle's target")?;
    Ok((wave, height))
}

/// Periods fitted: quick and full tier.
pub(crate) const FIT_PERIODS: (f64, f64) = (3.0, 5.0);

/// The full tier runs at least this many periods (issue 8).
const FULL_MIN_PERIODS: f64 = 10.0;

/// A run's end time: the ramp, then until the full-height front has
/// reached the farthest gauge and what the body reflects has come back to
/// the nearest (at the group speed), and `fit` periods to fit.
pub(crate) fn end_time(case: &Case, x_body: f64, wave: &LinearWave, fit: f64) -> f64 {
    let xs: Vec<f64> = case.surface_gauges().map(|g| g.x).collect();
    let far = xs.iter().copied().fold(0.0, f64::max);
    let near = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let ramp = case.paddle.as_ref().map_or(0.0, |p| p.ramp_periods);
    let travel = far.max(2.0 * x_body - near) / wave.group_velocity;
    (ramp + fit) * (TAU / wave.omega) + travel
}

/// The full tier's end time: `end_time` with its fitted periods, and at
/// least `FULL_MIN_PERIODS` periods.
fn full_end(case: &Case, x_body: f64, wave: &LinearWave) -> f64 {
    end_time(case, x_body, wave, FIT_PERIODS.1).max(FULL_MIN_PERIODS * TAU / wave.omega)
}

/// One run with the body: what the table shows.
struct BodyFigures {
    /// Response amplitude operator: roll / (k a_I), or heave / a_I.
    rao: f64,
    /// Lag of the motion behind the incident crest at the body, deg.
    lag_deg: f64,
    /// Goda–Suzuki on the upstream pair: incident height (m) and `K_r`.
    incident: f64,
    reflection: f64,
    /// Downstream height over the incident height.
    transmission: f64,
    /// Per hull pressure gauge: name, mean (Pa), first-harmonic amplitude
    /// (Pa), peak over the window (Pa).
    pressures: Vec<(String, f64, f64, f64)>,
    /// The whole record of the motion, for the plot (see `motion_points`).
    motion: Vec<(f64, f64)>,
    /// RAO and lag over the clean window (`clean_window`), where the record
    /// has one.
    clean: Option<CleanResponse>,
}

/// The response before the paddle returns the body's own reflection.
struct CleanResponse {
    /// The window, s.
    window: (f64, f64),
    rao: f64,
    lag_deg: f64,
}

/// The *clean window* of a body's record, s: from the steady incident wave's
/// arrival at the body, `x_b/c_g` after the paddle's ramp, to the arrival of
/// the body's own reflection re-reflected by the paddle, `3 x_b/c_g` (`x_b`
/// the body's centre from the paddle, `c_g` linear theory's group velocity).
/// The paddle does not absorb (docs/waves.md), so in this window alone the
/// body sees the empty flume's wave. `None` without a paddle, or where the
/// window (cut at the record's end) is shorter than 1.5 periods, too short
/// for a first-harmonic fit that separates the mean.
pub(crate) fn clean_window(case: &Case, x_body: f64, wave: &LinearWave) -> Option<(f64, f64)> {
    let paddle = case.paddle.as_ref()?;
    let period = TAU / wave.omega;
    let x_b = x_body - paddle.x;
    let from = x_b / wave.group_velocity + paddle.ramp_periods * period;
    let to = (3.0 * x_b / wave.group_velocity).min(case.time.end);
    (to - from >= 1.5 * period).then_some((from, to))
}

/// The motion's RAO (roll over `k a_I`, heave over `a_I`) and its lag
/// behind the incident crest (deg) over `r`'s window, against the empty
/// flume's wave at the body, `incident` = (height, phase) over the same
/// window.
fn rao_and_lag(
    f: &WaveBody,
    t: &[f64],
    motion: &[f64],
    r: &WaveReport,
    incident: (f64, f64),
) -> Option<(f64, f64)> {
    let (amp, phase, _, _) = harmonic(t, motion, r)?;
    let a_i = 0.5 * incident.0;
    let k = TAU / r.theory_wavelength;
    let rao = if f.roll { amp / (k * a_i) } else { amp / a_i };
    // η = R cos(ωt − φ): a larger φ is later.
    Some((rao, wrap_deg((phase - incident.1).to_degrees())))
}

/// The body column of the motion the suite reports: roll angle or heave.
fn motion_column(f: &WaveBody) -> String {
    if f.roll {
        format!("{}.angle", f.body)
    } else {
        format!("{}.y", f.body)
    }
}

/// The body run in `dir` over the clean `window`, against the empty flume's
/// wave at the body over the same window.
fn clean_response(
    f: &WaveBody,
    dir: &Path,
    window: WaveOptions,
    incident: (f64, f64),
) -> Result<CleanResponse> {
    let r = analyse(dir, window)?;
    let (h, rows) = read_csv(&dir.join("probes.csv"))?;
    let name = motion_column(f);
    let (rao, lag_deg) = rao_and_lag(
        f,
        &column(&h, &rows, "t")?,
        &column(&h, &rows, &name)?,
        &r,
        incident,
    )
    .with_context(|| format!("{}: too few samples of {name}", dir.display()))?;
    Ok(CleanResponse {
        window: r.window,
        rao,
        lag_deg,
    })
}

/// The first-harmonic amplitude and phase `atan2(B, A)` of the record `s`
/// over the report's window, its mean there (the fit's constant) and its
/// largest value. `None` with too few samples in the window.
pub(crate) fn harmonic(t: &[f64], s: &[f64], r: &WaveReport) -> Option<(f64, f64, f64, f64)> {
    let (tw, sw): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(s)
        .filter(|(t, v)| **t >= r.window.0 && **t <= r.window.1 && v.is_finite())
        .map(|(t, v)| (*t, *v))
        .unzip();
    let omega = TAU / r.period;
    // The fit's constant is the mean, unbiased by a part period in the window.
    let ([a, b, mean], _) =
        least_squares3(&tw, &sw, |t| [(omega * t).cos(), (omega * t).sin(), 1.0])?;
    let peak = sw.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((a.hypot(b), b.atan2(a), mean, peak))
}

/// Wraps an angle to (−180°, 180°].
pub(crate) fn wrap_deg(mut a: f64) -> f64 {
    while a > 180.0 {
        a -= 360.0;
    }
    while a <= -180.0 {
        a += 360.0;
    }
    a
}

pub(crate) fn gauge<'a>(
    r: &'a WaveReport,
    name: &str,
) -> Result<&'a crate::wave_analysis::GaugeWave> {
    r.gauges
        .iter()
        .find(|g| g.name == name)
        .with_context(|| format!("no gauge `{name}`"))
}

/// The figures of the body run in `dir`, against the empty run's incident
/// wave at the body (`eta_body`: height, phase).
fn body_figures(
    f: &WaveBody,
    case: &Case,
    dir: &Path,
    window: WaveOptions,
    incident_at_body: (f64, f64),
) -> Result<BodyFigures> {
    let r = analyse(dir, window)?;
    let up = r
        .pairs
        .iter()
        .find(|p| p.gauges == ("eta_up1".to_string(), "eta_up2".to_string()))
        .context("no eta_up1 → eta_up2 pair")?;
    let incident = up
        .incident_height
        .context("the upstream pair is not 0.05–0.45 L apart")?;
    let reflection = up
        .reflection
        .context("no reflection from the upstream pair")?;
    let transmission = gauge(&r, "eta_down")?.height / incident;
    let (h, rows) = read_csv(&dir.join("probes.csv"))?;
    let t = column(&h, &rows, "t")?;
    let fit = |s: &[f64], name: &str| {
        harmonic(&t, s, &r).with_context(|| format!("{}: too few samples of {name}", dir.display()))
    };
    let name = motion_column(f);
    let motion = column(&h, &rows, &name)?;
    let (rao, lag_deg) = rao_and_lag(f, &t, &motion, &r, incident_at_body)
        .with_context(|| format!("{}: too few samples of {name}", dir.display()))?;
    let mut pressures = Vec::new();
    for p in &case.probes {
        if let Probe::Pressure { name, .. } = p {
            let (amp, _, mean, peak) = fit(&column(&h, &rows, name)?, name)?;
            pressures.push((name.clone(), mean, amp, peak));
        }
    }
    Ok(BodyFigures {
        rao,
        lag_deg,
        incident,
        reflection,
        transmission,
        pressures,
        motion: motion_points(&t, &motion, f.roll),
        clean: None,
    })
}

/// Runs every body of the tier with both force laws and without the body.
pub fn suite(runner: &Runner, tier: Tier) -> Result<Section> {
    let mut checks = Vec::new();
    let mut md = String::from(
        "### Floating bodies in regular waves (paper Sections 4.3–4.4)\n\n\
         Each body in its flume (`cases/barge.ron`, `breakwater-a.ron`, `breakwater-b.ron`, \
         `round-bilge.ron`) with every force law: Eq. 17 as printed and in its relative form \
         (φ = 1.1), the unmodified force (Eq. 14), and dummy particles with the fluid's pressure, \
         and the same flume without the body. First-harmonic fits over the last periods of each record. *Incident H at the \
         body*: the run without it, at the body's centre. *RAO*: roll amplitude over the incident \
         wave slope k a_I, or heave amplitude over a_I, with a_I from the run without the body. \
         *Lag*: the motion's phase behind the incident crest at the body's centre (roll positive \
         anticlockwise, heave positive up). *Clean window*: the same two fitted from the \
         steady incident wave's arrival at the body (x_b/c_g after the ramp) to that of the \
         body's own reflection, re-reflected by the paddle, which does not absorb \
         (3 x_b/c_g): the only stretch of the record in which the body answers the empty \
         flume's wave alone. *K_r*, *H_I*: Goda–Suzuki on the two upstream gauges. \
         *K_t*: the downstream gauge's height over H_I. Pressures: the hull gauges' mean, \
         first-harmonic amplitude and peak over the window. The experiments (Jung 2004, Tolba \
         1998) are not available to us, so the paper's errors against them are quoted beside \
         ours, not recomputed.\n\n",
    );
    for f in BODIES.iter().filter(|f| runner.includes(f.case)) {
        let dx = match tier {
            Tier::Quick => match f.dx.0 {
                Some(dx) => dx,
                None => continue,
            },
            Tier::Full => f.dx.1,
        };
        let mut base = runner.case(f.case, dx, &["time.output_interval=1.0"])?;
        // The spacing in use, which `--set fluid.dx=…` may have changed.
        let dx = base.fluid.dx;
        let (wave, target) = wave_of(&base)?;
        let period = TAU / wave.omega;
        let x_body = |c: &Case| centre(c, f.body).map(|c| c.x);
        let periods = match tier {
            Tier::Quick => {
                for &(x, len) in f.quick_cuts {
                    base = cut_flume(base, x, len)?;
                }
                base.time.end = end_time(&base, x_body(&base)?, &wave, FIT_PERIODS.0);
                FIT_PERIODS.0
            }
            Tier::Full => {
                base.time.end = full_end(&base, x_body(&base)?, &wave);
                FIT_PERIODS.1
            }
        };
        base.time.probe_interval = Some(period / 60.0);
        let window = WaveOptions {
            from: Some(base.time.end - periods * period),
            ..WaveOptions::default()
        };
        let empty = without_body(base.clone(), f.body)?;
        crate::case::build::check(&empty)
            .map_err(|(field, msg)| anyhow::anyhow!("{}: field `{field}`: {msg}", empty.name))?;
        // A calibrated paddle (docs/waves.md, "Calibrating the paddle"): the
        // flume's own figure is the one at Biésel's stroke, so run that too.
        let gain = stroke_gain(&base);
        let at_biesel = if gain == 1.0 {
            None
        } else {
            let plain = uncalibrated(empty.clone());
            let (dir, _) = runner.run(&format!("{}-empty-uncalibrated-{dx}", f.case), &plain)?;
            Some(gauge(&analyse(&dir, window)?, "eta_body")?.height)
        };
        let (empty_dir, _) = runner.run(&format!("{}-empty-{dx}", f.case), &empty)?;
        let r = analyse(&empty_dir, window)?;
        let at_body = gauge(&r, "eta_body")?;
        let incident_at_body = (at_body.height, at_body.phase);
        let clean = match clean_window(&base, x_body(&base)?, &wave) {
            Some(w) => {
                let clean = WaveOptions {
                    from: Some(w.0),
                    to: Some(w.1),
                    ..WaveOptions::default()
                };
                let r = analyse(&empty_dir, clean)?;
                let at_body = gauge(&r, "eta_body")?;
                Some((clean, (at_body.height, at_body.phase)))
            }
            None => None,
        };

        let mut figures = Vec::new();
        let mut series = Vec::new();
        for (law, force_law) in super::floating::laws()
            .into_iter()
            .filter(|(l, _)| runner.includes_law(l))
        {
            let mut case = base.clone();
            let h_over_dx = case.fluid.h_over_dx;
            for b in case.bodies.iter_mut().filter(|b| b.name == f.body) {
                *b = super::floating::with_law(b.clone(), force_law, h_over_dx);
            }
            crate::case::build::check(&case)
                .map_err(|(field, msg)| anyhow::anyhow!("{}: field `{field}`: {msg}", f.case))?;
            let label = format!("{}-{law}-{dx}", f.case);
            let Some((dir, _)) = runner.run_or_record(&label, &case, &mut checks)? else {
                continue;
            };
            let mut fig = body_figures(f, &case, &dir, window, incident_at_body)?;
            if let Some((w, incident)) = clean {
                fig.clean = Some(clean_response(f, &dir, w, incident)?);
            }
            series.push(Series::line(law, fig.motion.clone()));
            checks.push(Check::at_most(
                format!("{} ({law}): K_r² + K_t²", f.case),
                fig.reflection.powi(2) + fig.transmission.powi(2),
                1.1,
                "a passive body sends on no more energy than it receives; 10% for the gauges \
                 (each height to about 5%, so its square to 10%)",
            ));
            if ENERGY_KEPT.1.contains(&f.case) {
                checks.push(Check::within(
                    format!("{} ({law}): K_r² + K_t² kept", f.case),
                    fig.reflection.powi(2) + fig.transmission.powi(2),
                    (ENERGY_KEPT.0, f64::INFINITY),
                    "issue 40: a hull that sheds little vorticity loses under 15% of the \
                     incident energy",
                ));
            }
            figures.push((law, fig));
        }
        let band = match tier {
            Tier::Quick => (
                (0.80, 1.05),
                "the empty flume at H/dx = 3 loses 5–12% by 1–2 L (docs/validation.md, waves); \
                 20% below, 5% above",
            ),
            Tier::Full => (
                (0.97, 1.03),
                "issue 40's 3%, with the paddle as the case calibrates it (the stroke gain; \
                 docs/waves.md)",
            ),
        };
        checks.push(Check::within(
            format!("{}: incident H at the body / target", f.case),
            incident_at_body.0 / target,
            band.0,
            band.1,
        ));
        md += &section_table(f, dx, &base, &wave, target, incident_at_body, &figures);
        if let Some(h) = at_biesel {
            md += &format!(
                "The paddle's stroke is {gain} times Biésel's, the case's calibration. At Biésel's \
                 stroke the same empty flume delivers {} mm to the body's centre ({} of the \
                 target), so the calibration needs the gain {}.\n\n",
                fmt(1e3 * h),
                fmt(h / target),
                fmt(target / h),
            );
        }
        let file = format!("in_waves_{}.svg", f.case);
        let title = format!(
            "{}: {} in waves",
            f.case,
            if f.roll { "roll" } else { "heave" }
        );
        motion_plot(&runner.out.join(&file), &title, f.roll, &series)?;
        md += &format!("![{title}]({file})\n\n");
    }
    md += &checks_table(&checks);
    Ok(Section {
        markdown: md,
        checks,
    })
}

/// One body's table: modified against unmodified, row by quantity.
fn section_table(
    f: &WaveBody,
    dx: f64,
    case: &Case,
    wave: &LinearWave,
    target: f64,
    incident_at_body: (f64, f64),
    figures: &[(&str, BodyFigures)],
) -> String {
    let x_c = centre(case, f.body).map_or(f64::NAN, |c| c.x);
    let mut md = format!(
        "**{}** ({}, dx = {dx:.4} m, to t = {:.1} s; body centre {:.2} m = {:.2} L from the \
         paddle; T = {:.2} s, L = {:.3} m, target H = {:.1} mm). Incident H at the body {} mm \
         ({} of the target).\n\n",
        f.case,
        if f.roll { "roll only" } else { "heave only" },
        case.time.end,
        x_c,
        x_c / wave.length,
        (TAU / wave.omega),
        wave.length,
        1e3 * target,
        fmt(1e3 * incident_at_body.0),
        fmt(incident_at_body.0 / target),
    );
    let mut rows: Vec<Vec<String>> = Vec::new();
    let motion = if f.roll {
        "roll RAO θ/(k a_I)"
    } else {
        "heave RAO z/a_I"
    };
    let row = |name: &str, get: &dyn Fn(&BodyFigures) -> String| -> Vec<String> {
        let mut r = vec![name.to_string()];
        r.extend(figures.iter().map(|(_, fig)| get(fig)));
        r
    };
    rows.push(row(motion, &|g| fmt(g.rao)));
    rows.push(row("lag behind the incident crest (deg)", &|g| {
        format!("{:.0}", g.lag_deg)
    }));
    if let Some(w) = figures.iter().find_map(|(_, g)| g.clean.as_ref()) {
        let when = format!("{:.2}–{:.2} s", w.window.0, w.window.1);
        rows.push(row(&format!("{motion}, clean window {when}"), &|g| {
            g.clean.as_ref().map_or("–".into(), |c| fmt(c.rao))
        }));
        rows.push(row(&format!("lag, clean window {when} (deg)"), &|g| {
            g.clean
                .as_ref()
                .map_or("–".into(), |c| format!("{:.0}", c.lag_deg))
        }));
    }
    rows.push(row("H_I upstream (mm)", &|g| fmt(1e3 * g.incident)));
    rows.push(row("K_r", &|g| fmt(g.reflection)));
    rows.push(row("K_t", &|g| fmt(g.transmission)));
    rows.push(row("K_r² + K_t²", &|g| {
        fmt(g.reflection.powi(2) + g.transmission.powi(2))
    }));
    if let Some((_, first)) = figures.first() {
        for (k, (name, ..)) in first.pressures.iter().enumerate() {
            rows.push(row(&format!("{name} mean (Pa)"), &|g| {
                format!("{:.0}", g.pressures[k].1)
            }));
            rows.push(row(&format!("{name} amplitude (Pa)"), &|g| {
                format!("{:.0}", g.pressures[k].2)
            }));
            rows.push(row(&format!("{name} peak (Pa)"), &|g| {
                format!("{:.0}", g.pressures[k].3)
            }));
        }
    }
    let mut header = vec!["quantity"];
    header.extend(figures.iter().map(|(law, _)| *law));
    md += &table(&header, &rows);
    if !f.paper.is_empty() {
        md += "\nThe paper's errors against the experiment, modified / unmodified: ";
        md += &f
            .paper
            .iter()
            .map(|(what, e)| format!("{what} {e}"))
            .collect::<Vec<_>>()
            .join("; ");
        md += ".\n";
    }
    md += "\n";
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn load(name: &str) -> Case {
        let path = crate::case::find_case(name, &crate::cases_dir()).unwrap();
        crate::case::load_case_file(&path).unwrap().0
    }

    #[test]
    fn a_cut_moves_the_barge_and_its_gauges_and_keeps_the_sponge() {
        let c = load("barge");
        let q = cut_flume(c.clone(), 1.0, 0.5).unwrap();
        crate::case::build::check(&q).unwrap();
        // The barge and every gauge behind the cut move by its length.
        let shift = |c: &Case| centre(c, "barge").unwrap().x;
        assert_relative_eq!(shift(&c) - shift(&q), 0.5, epsilon = 1e-12);
        let xs = |c: &Case| -> Vec<f64> { c.surface_gauges().map(|g| g.x).collect() };
        let (a, b) = (xs(&c), xs(&q));
        for k in 0..a.len() {
            assert_relative_eq!(a[k] - b[k], 0.5, epsilon = 1e-12);
        }
        // The sponge keeps its width and ends where the flume now ends,
        // behind the last gauge.
        assert_relative_eq!(q.sponges[0].end, q.fill[0].max.x, epsilon = 1e-12);
        assert_relative_eq!(c.fill[0].max.x - q.fill[0].max.x, 0.5, epsilon = 1e-12);
        assert!(q.sponges[0].end - q.sponges[0].width > b[4]);
        // A cut through the body or a gauge is refused.
        assert!(cut_flume(c.clone(), 3.0, 0.5).is_err());
        assert!(
            cut_flume(c, 2.79, 0.05).is_err(),
            "the front gauge at 2.81 m"
        );
    }

    #[test]
    fn the_quick_breakwaters_keep_their_gauges_in_order() {
        for (f, cut) in [(&BODIES[1], 0.6), (&BODIES[2], 0.8)] {
            let c = load(f.case);
            let mut q = c.clone();
            for &(x, len) in f.quick_cuts {
                q = cut_flume(q, x, len).unwrap();
            }
            crate::case::build::check(&q).unwrap();
            let x_c = |c: &Case| centre(c, f.body).unwrap().x;
            assert_relative_eq!(x_c(&c) - x_c(&q), cut, epsilon = 1e-12);
            // Every gauge moves with the body, so the upstream pair, the
            // hull's neighbours and the downstream gauge keep their order
            // and spacing.
            let xs = |c: &Case| -> Vec<f64> { c.surface_gauges().map(|g| g.x).collect() };
            let (a, b) = (xs(&c), xs(&q));
            for (a, b) in a.iter().zip(&b) {
                assert_relative_eq!(a - b, cut, epsilon = 1e-12);
            }
            assert!(b[0] > 0.3, "the first gauge stays clear of the paddle");
            assert!(q.sponges[0].end - q.sponges[0].width > b[b.len() - 1]);
        }
    }

    #[test]
    fn the_full_tier_fits_five_periods_after_every_front_has_passed() {
        for f in &BODIES {
            let c = load(f.case);
            let (wave, _) = wave_of(&c).unwrap();
            let period = TAU / wave.omega;
            let x_c = centre(&c, f.body).unwrap().x;
            let end = full_end(&c, x_c, &wave);
            let from = end - FIT_PERIODS.1 * period;
            let ramp = c.paddle.as_ref().unwrap().ramp_periods * period;
            // The wave's front at the group speed: past the last gauge, and
            // the body's reflection back at the first, before the window.
            let xs: Vec<f64> = c.surface_gauges().map(|g| g.x).collect();
            let (near, far) = (xs[0], xs[xs.len() - 1]);
            assert!(
                from >= ramp + far / wave.group_velocity - 1e-9,
                "{}",
                f.case
            );
            assert!(from >= ramp + (2.0 * x_c - near) / wave.group_velocity - 1e-9);
            assert!(end >= 10.0 * period);
            // No longer than the case file's own run.
            assert!(end <= c.time.end, "{}: {end} s", f.case);
        }
    }

    #[test]
    fn the_empty_flume_has_a_gauge_where_the_body_was() {
        for f in &BODIES {
            let c = load(f.case);
            let x_c = centre(&c, f.body).unwrap().x;
            let e = without_body(c, f.body).unwrap();
            crate::case::build::check(&e).unwrap();
            assert!(e.bodies.iter().all(|b| b.name != f.body));
            assert!(
                e.probes
                    .iter()
                    .all(|p| !matches!(p, Probe::Pressure { .. }))
            );
            assert!(e.probes.iter().any(|p| matches!(
                p,
                Probe::Surface(g) if g.name == "eta_body" && g.x == x_c
            )));
        }
    }

    #[test]
    fn the_figures_of_a_prescribed_record_are_recovered() {
        // An incident wave a_I cos(kx − ωt) and a reflected one a_R cos(kx +
        // ωt + δ) upstream, a transmitted a_T cos(kx − ωt) downstream, the
        // roll θ_a cos(ωt − φ), a hull pressure p0 + p_a cos ωt.
        let f = &BODIES[0];
        let case = load(f.case);
        let (wave, _) = wave_of(&case).unwrap();
        let (k, omega) = (wave.k, wave.omega);
        let (a_i, a_r, delta, a_t) = (0.03, 0.006, 0.7, 0.024);
        let (theta, phi) = (0.05, 1.0);
        let tmp = tempfile::tempdir().unwrap();
        let text = ron::ser::to_string_pretty(&case, ron::ser::PrettyConfig::default()).unwrap();
        std::fs::write(tmp.path().join("case.ron"), text).unwrap();
        let gauges: Vec<(String, f64)> = case
            .surface_gauges()
            .map(|g| (g.name.clone(), g.x))
            .collect();
        let mut csv = String::from("t");
        for (name, _) in &gauges {
            csv += &format!(",{name}");
        }
        csv += ",barge.angle,PG2,PG3\n";
        let dt = 0.01;
        for n in 0..=2000 {
            let t = n as f64 * dt;
            csv += &format!("{t}");
            for (name, x) in &gauges {
                let eta = if name == "eta_down" {
                    a_t * (k * x - omega * t).cos()
                } else {
                    a_i * (k * x - omega * t).cos() + a_r * (k * x + omega * t + delta).cos()
                };
                csv += &format!(",{eta}");
            }
            let roll = theta * (omega * t - phi).cos();
            csv += &format!(",{roll},{},{}\n", 250.0 + 40.0 * (omega * t).cos(), 500.0);
        }
        std::fs::write(tmp.path().join("probes.csv"), csv).unwrap();
        // The incident crest at the body: phase k x_c of a_I cos(ωt − k x_c).
        let x_c = centre(&case, f.body).unwrap().x;
        let window = WaveOptions {
            from: Some(10.0),
            ..WaveOptions::default()
        };
        let fig = body_figures(f, &case, tmp.path(), window, (2.0 * a_i, k * x_c)).unwrap();
        assert_relative_eq!(fig.reflection, a_r / a_i, max_relative = 1e-6);
        assert_relative_eq!(fig.incident, 2.0 * a_i, max_relative = 1e-6);
        assert_relative_eq!(fig.transmission, a_t / a_i, max_relative = 1e-6);
        assert_relative_eq!(fig.rao, theta / (k * a_i), max_relative = 1e-6);
        let lag = wrap_deg((phi - k * x_c).to_degrees());
        assert_relative_eq!(fig.lag_deg, lag, epsilon = 1e-4);
        let (name, mean, amp, peak) = &fig.pressures[0];
        assert_eq!(name, "PG2");
        assert_relative_eq!(*mean, 250.0, max_relative = 1e-9);
        assert_relative_eq!(*amp, 40.0, max_relative = 1e-6);
        assert_relative_eq!(*peak, 290.0, max_relative = 1e-3);
    }

    #[test]
    fn the_clean_window_fits_the_response_before_the_paddle_returns_the_reflection() {
        // The barge rolls θ₁ cos(ωt − φ₁) until the re-reflected wave
        // arrives, then θ₂ cos(ωt − φ₂); the empty flume's wave at the body
        // is a_I cos(ωt − ψ) throughout.
        let f = &BODIES[0];
        let case = load(f.case);
        let (wave, _) = wave_of(&case).unwrap();
        let (k, omega) = (wave.k, wave.omega);
        let period = TAU / omega;
        let x_c = centre(&case, f.body).unwrap().x;
        let (from, to) = clean_window(&case, x_c, &wave).unwrap();
        let x_b = x_c - case.paddle.as_ref().unwrap().x;
        assert_relative_eq!(from, x_b / wave.group_velocity + 2.0 * period);
        assert_relative_eq!(to, 3.0 * x_b / wave.group_velocity);
        // Every gauge of the empty flume, eta_body among them, reads the
        // incident wave a_I cos(kx − ωt): at the body, phase ψ = k x_c.
        let empty = without_body(case.clone(), f.body).unwrap();
        let gauges: Vec<f64> = empty.surface_gauges().map(|g| g.x).collect();
        let names: Vec<String> = empty.surface_gauges().map(|g| g.name.clone()).collect();
        let (a_i, psi) = (0.03, k * x_c);
        let ((theta1, phi1), (theta2, phi2)) = ((0.04, 1.2), (0.02, 2.0));
        let tmp = tempfile::tempdir().unwrap();
        let text = ron::ser::to_string_pretty(&empty, ron::ser::PrettyConfig::default()).unwrap();
        std::fs::write(tmp.path().join("case.ron"), text).unwrap();
        let mut csv = format!("t,{},barge.angle\n", names.join(","));
        for n in 0..=1500 {
            let t = n as f64 * 0.01;
            let (theta, phi) = if t < to {
                (theta1, phi1)
            } else {
                (theta2, phi2)
            };
            csv += &format!("{t}");
            for x in &gauges {
                csv += &format!(",{}", a_i * (k * x - omega * t).cos());
            }
            csv += &format!(",{}\n", theta * (omega * t - phi).cos());
        }
        std::fs::write(tmp.path().join("probes.csv"), csv).unwrap();
        let w = WaveOptions {
            from: Some(from),
            to: Some(to),
            ..WaveOptions::default()
        };
        let at_body = gauge(&analyse(tmp.path(), w).unwrap(), "eta_body")
            .map(|g| (g.height, g.phase))
            .unwrap();
        let c = clean_response(f, tmp.path(), w, at_body).unwrap();
        assert_eq!(c.window, (from, to));
        // The samples are exact: only rounding separates the fit from θ₁, φ₁.
        assert_relative_eq!(c.rao, theta1 / (k * a_i), max_relative = 1e-6);
        assert_relative_eq!(
            c.lag_deg,
            wrap_deg((phi1 - psi).to_degrees()),
            epsilon = 1e-4
        );
        // A window shorter than 1.5 periods is none.
        let mut short = case.clone();
        short.time.end = from + period;
        assert!(clean_window(&short, x_c, &wave).is_none());
    }

    #[test]
    fn angles_wrap_to_a_half_turn() {
        assert_relative_eq!(wrap_deg(190.0), -170.0);
        assert_relative_eq!(wrap_deg(-180.0), 180.0);
        assert_relative_eq!(wrap_deg(720.0 + 45.0), 45.0);
        assert!((wrap_deg(std::f64::consts::PI.to_degrees()) - 180.0).abs() < 1e-9);
    }
}
