//! `sph-cli waves RUN`: wave heights, mean levels, wavelength and the
//! Goda–Suzuki reflection coefficient from a run's surface gauges.
//!
//! Each gauge's record over the window is fitted as
//! `η(t) = A cos ωt + B sin ωt + c` (least squares), so `H = 2√(A² + B²)`.
//! For consecutive gauges the phase lag gives the wavenumber
//! (`k = Δφ/Δx`, unwrapped onto the branch nearest linear theory) and, where
//! they are 0.05–0.45 wavelengths apart, Goda & Suzuki (1976) split the
//! incident and reflected waves.

use crate::case::{self, Case, Probe};
use crate::output::snapshot::{fluid_volume, snapshot_files};
use crate::validate::{column, read_csv};
use anyhow::{Context, Result};
use serde::Serialize;
use sph_waves::dispersion::LinearWave;
use sph_waves::mean_flow::{generation_set_down, stokes_volume_flux};
use sph_waves::paddle::PaddleStroke;
use sph_waves::reflection::{goda_suzuki, harmonic_fit};
use std::f64::consts::TAU;
use std::path::Path;

/// The analysis window and wave, as given on the command line.
#[derive(Debug, Clone, Copy, Default)]
pub struct WaveOptions {
    /// Window start, s (default: five periods before the end).
    pub from: Option<f64>,
    /// Window end, s (default: the end of the record).
    pub to: Option<f64>,
    /// Period, s (default: the paddle's).
    pub period: Option<f64>,
    /// Still-water depth, m (default: the paddle's target depth).
    pub depth: Option<f64>,
}

/// One surface gauge over the window.
#[derive(Debug, Clone, Serialize)]
pub struct GaugeWave {
    /// Column name.
    pub name: String,
    /// Position, m.
    pub x: f64,
    /// First-harmonic wave height `2√(A² + B²)`, m.
    pub height: f64,
    /// Mean level over the window (the fit's constant) minus the level at t = 0, m.
    pub mean_change: f64,
    /// Phase `atan2(B, A)`, rad.
    pub phase: f64,
}

/// Two consecutive gauges.
#[derive(Debug, Clone, Serialize)]
pub struct GaugePair {
    /// Upstream and downstream gauge names.
    pub gauges: (String, String),
    /// Their distance, m.
    pub spacing: f64,
    /// Wavelength from the phase lag, m.
    pub wavelength: f64,
    /// Goda–Suzuki incident height, m (spacing 0.05–0.45 L only).
    pub incident_height: Option<f64>,
    /// Goda–Suzuki reflected over incident amplitude.
    pub reflection: Option<f64>,
}

/// The whole analysis, as printed and written to `waves.json`.
#[derive(Debug, Clone, Serialize)]
pub struct WaveReport {
    /// Period, s.
    pub period: f64,
    /// Depth, m.
    pub depth: f64,
    /// The paddle's target height, m, where it has one.
    pub target_height: Option<f64>,
    /// The paddle's stroke gain over Biésel's (`PaddleStroke::Target`'s
    /// `gain`; 1 where the case has none).
    pub stroke_gain: f64,
    /// Linear-theory wavelength, m.
    pub theory_wavelength: f64,
    /// The window, s.
    pub window: (f64, f64),
    /// Per gauge, in x order.
    pub gauges: Vec<GaugeWave>,
    /// Per consecutive pair.
    pub pairs: Vec<GaugePair>,
    /// At each snapshot `(t, ΔV/V₀ · d)`: the change of the level the fluid's
    /// volume `Σ m/ρ` gives the still flume, m. Density changes move it;
    /// waves and currents do not.
    pub volume_level: Vec<(f64, f64)>,
    /// The mean-level change the gauges should see from first-order
    /// generation, `−q/√(gd)` for the target height, m (see
    /// [`sph_waves::mean_flow`]).
    pub generation_set_down: Option<f64>,
    /// The Stokes drift's volume flux `gH²/(8C)` for the target height, m²/s.
    pub stokes_flux: Option<f64>,
}

impl WaveReport {
    /// The stroke gain that would bring `gauge`'s height to the target: the
    /// case's gain times target over measured, as a wave maker is calibrated
    /// in the empty flume (docs/waves.md, "Calibrating the paddle"). `None`
    /// without a target or a wave at the gauge.
    pub fn gain_for_target(&self, gauge: &GaugeWave) -> Option<f64> {
        let target = self.target_height?;
        (gauge.height > 0.0).then(|| self.stroke_gain * target / gauge.height)
    }

    /// The largest |change| of the volume level over the run, m.
    pub fn volume_level_drift(&self) -> f64 {
        self.volume_level
            .iter()
            .map(|&(_, l)| l.abs())
            .fold(0.0, f64::max)
    }
}

/// Analyses the surface gauges of the run in `dir`.
pub fn analyse(dir: &Path, opts: WaveOptions) -> Result<WaveReport> {
    let (case, _) = case::load_case_file(&dir.join("case.ron"))?;
    let (period, depth, target_height) = wave_of(&case, opts)?;
    let stroke_gain = match case.paddle.as_ref().map(|p| p.stroke) {
        Some(PaddleStroke::Target { gain, .. }) => gain,
        _ => 1.0,
    };
    let g = case.fluid.gravity.length();
    let theory = LinearWave::new(period, depth, g)
        .with_context(|| format!("no linear wave for T = {period} s, d = {depth} m"))?;
    let (header, rows) = read_csv(&dir.join("probes.csv"))?;
    let t = column(&header, &rows, "t")?;
    let t_end = t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let window = (
        opts.from.unwrap_or(t_end - 5.0 * period),
        opts.to.unwrap_or(t_end),
    );
    anyhow::ensure!(
        window.1 - window.0 >= period,
        "the window {:?} s is shorter than one period ({period} s)",
        window
    );
    let mut surface: Vec<(String, f64)> = case
        .surface_gauges()
        .map(|g| (g.name.clone(), g.x))
        .collect();
    anyhow::ensure!(!surface.is_empty(), "the case has no Surface probes");
    surface.sort_by(|a, b| a.1.total_cmp(&b.1));
    let inside: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= window.0 && t[k] <= window.1)
        .collect();
    let tw: Vec<f64> = inside.iter().map(|&k| t[k]).collect();
    let omega = TAU / period;
    let mut gauges = Vec::new();
    let mut fits = Vec::new();
    for (name, x) in &surface {
        let eta = column(&header, &rows, name)?;
        let ew: Vec<f64> = inside.iter().map(|&k| eta[k]).collect();
        anyhow::ensure!(
            ew.iter().all(|e| e.is_finite()),
            "gauge {name} is dry somewhere in the window"
        );
        let (a, b) = harmonic_fit(&tw, &ew, omega)
            .with_context(|| format!("gauge {name}: too few samples in the window"))?;
        // The fit's constant: the record's mean less the harmonic's over the
        // window (the normal equation of `c`), so a window that is not a
        // whole number of periods does not bias the level.
        let m = ew.len() as f64;
        let (mc, ms) = tw.iter().fold((0.0, 0.0), |(c, s), &t| {
            (c + (omega * t).cos() / m, s + (omega * t).sin() / m)
        });
        let mean = ew.iter().sum::<f64>() / m - a * mc - b * ms;
        gauges.push(GaugeWave {
            name: name.clone(),
            x: *x,
            height: 2.0 * a.hypot(b),
            mean_change: mean - eta[0],
            phase: b.atan2(a),
        });
        fits.push((a, b));
    }
    let pairs = (1..gauges.len())
        .map(|j| pair(&gauges[j - 1], &gauges[j], fits[j - 1], fits[j], theory.k))
        .collect();
    let volume_level = volume_level(&case, dir, (&header, &rows), depth)?;
    let stokes_flux = target_height.map(|h| stokes_volume_flux(h, theory.celerity, g));
    let generation_set_down = stokes_flux.map(|q| generation_set_down(q, depth, g));
    Ok(WaveReport {
        period,
        depth,
        target_height,
        stroke_gain,
        theory_wavelength: theory.length,
        window,
        gauges,
        pairs,
        volume_level,
        generation_set_down,
        stokes_flux,
    })
}

/// `(t, (V/V₀ − 1) d)` over the run, `V = Σ m/ρ` over the fluid: from the
/// case's `Volume` probe where `probes.csv` has its column, else from the
/// snapshots (a run made before the probe existed, or a record written by
/// hand); empty when neither is there.
fn volume_level(
    case: &Case,
    dir: &Path,
    probes: (&[String], &[Vec<f64>]),
    depth: f64,
) -> Result<Vec<(f64, f64)>> {
    let probe = case.probes.iter().find_map(|p| match p {
        Probe::Volume { name } => Some(name),
        _ => None,
    });
    let (header, rows) = probes;
    let recorded = probe.and_then(|name| {
        let t = column(header, rows, "t").ok()?;
        let v = column(header, rows, name).ok()?;
        Some(t.into_iter().zip(v).collect::<Vec<_>>())
    });
    let volumes: Vec<(f64, f64)> = match recorded {
        Some(v) => v,
        None => snapshot_files(&dir.join("snapshots"))
            .iter()
            .map(|p| fluid_volume(p))
            .collect::<Result<_>>()?,
    };
    let Some(&(_, v0)) = volumes.first() else {
        return Ok(Vec::new());
    };
    Ok(volumes
        .into_iter()
        .map(|(t, v)| (t, (v / v0 - 1.0) * depth))
        .collect())
}

/// Period, depth and target height: the command line's, else the paddle's.
fn wave_of(case: &Case, opts: WaveOptions) -> Result<(f64, f64, Option<f64>)> {
    let stroke = case.paddle.as_ref().map(|p| p.stroke);
    let (period, depth, target) = match stroke {
        Some(PaddleStroke::Target {
            height,
            period,
            depth,
            ..
        }) => (Some(period), Some(depth), Some(height)),
        Some(PaddleStroke::Explicit { period, .. }) => (Some(period), None, None),
        None => (None, None, None),
    };
    let period = opts
        .period
        .or(period)
        .context("no paddle period in the case: give --period")?;
    let depth = opts
        .depth
        .or(depth)
        .context("no paddle target depth in the case: give --depth")?;
    Ok((period, depth, target))
}

/// The wavelength from the phase lag between gauges `a` and `b` (any
/// distance apart), on the branch nearest linear theory's wavenumber `k`.
pub fn wavelength_between(a: &GaugeWave, b: &GaugeWave, k: f64) -> f64 {
    let dl = b.x - a.x;
    // η ∝ cos(ωt − kx): the phase grows by k Δx downstream, modulo 2π.
    let lag = (b.phase - a.phase).rem_euclid(TAU);
    let turns = ((k * dl - lag) / TAU).round();
    TAU * dl / (lag + TAU * turns)
}

fn pair(a: &GaugeWave, b: &GaugeWave, fa: (f64, f64), fb: (f64, f64), k: f64) -> GaugePair {
    let dl = b.x - a.x;
    let fraction = dl * k / TAU;
    let gs = (0.05..=0.45)
        .contains(&fraction)
        .then(|| goda_suzuki(fa.0, fa.1, fb.0, fb.1, k, dl))
        .flatten();
    GaugePair {
        gauges: (a.name.clone(), b.name.clone()),
        spacing: dl,
        wavelength: wavelength_between(a, b, k),
        incident_height: gs.map(|r| 2.0 * r.incident),
        reflection: gs.map(|r| r.coefficient()),
    }
}

/// The report as a plain-text table.
pub fn format_report(r: &WaveReport) -> String {
    let mut s = format!(
        "T = {} s, d = {} m, linear theory L = {:.4} m; window t = {:.3}–{:.3} s\n\n",
        r.period, r.depth, r.theory_wavelength, r.window.0, r.window.1
    );
    if r.stroke_gain != 1.0 {
        s += &format!("paddle stroke gain over Biésel's: {}\n\n", r.stroke_gain);
    }
    s += "gauge          x (m)     H (m)   H/target   mean change (mm)   gain for the target\n";
    for g in &r.gauges {
        let rel = r
            .target_height
            .map(|h| format!("{:>8.1}%", 100.0 * g.height / h))
            .unwrap_or_else(|| "       –".into());
        let gain = r
            .gain_for_target(g)
            .map(|k| format!("{k:>9.4}"))
            .unwrap_or_else(|| "        –".into());
        s += &format!(
            "{:<12} {:>7.3} {:>9.4} {rel} {:>12.2}          {gain}\n",
            g.name,
            g.x,
            g.height,
            1e3 * g.mean_change
        );
    }
    if let Some(&(t, last)) = r.volume_level.last() {
        s += &format!(
            "\nlevel from the fluid's volume: {:.2} mm at t = {t:.2} s, largest |change| {:.2} mm\n",
            1e3 * last,
            1e3 * r.volume_level_drift()
        );
    }
    if let Some(sd) = r.generation_set_down {
        s += &format!(
            "set-down expected at the gauges from first-order generation: {:.2} mm\n",
            1e3 * sd
        );
    }
    s += "\npair                       Δx (m)   L (m)   L/theory   H_I (m)   K_r\n";
    for p in &r.pairs {
        let (hi, kr) = match (p.incident_height, p.reflection) {
            (Some(h), Some(k)) => (format!("{h:.4}"), format!("{k:.3}")),
            _ => ("–".into(), "– (spacing outside 0.05–0.45 L)".into()),
        };
        s += &format!(
            "{:<26} {:>6.3} {:>7.4} {:>9.1}% {:>9} {:>5}\n",
            format!("{} → {}", p.gauges.0, p.gauges.1),
            p.spacing,
            p.wavelength,
            100.0 * p.wavelength / r.theory_wavelength,
            hi,
            kr
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gauge(name: &str, x: f64, a: f64, b: f64) -> GaugeWave {
        GaugeWave {
            name: name.into(),
            x,
            height: 2.0 * a.hypot(b),
            mean_change: 0.0,
            phase: b.atan2(a),
        }
    }

    /// η = a_I cos(ωt − kx) + a_R cos(ωt + kx): A = a_I cos kx + a_R cos kx,
    /// B = a_I sin kx − a_R sin kx.
    fn fit_at(x: f64, k: f64, ai: f64, ar: f64) -> (f64, f64) {
        let (s, c) = (k * x).sin_cos();
        (ai * c + ar * c, ai * s - ar * s)
    }

    #[test]
    fn a_progressive_wave_gives_its_wavelength_and_no_reflection() {
        let k = TAU / 1.2;
        for (x1, x2) in [(0.5, 0.8), (1.0, 2.9), (0.0, 0.1)] {
            let (f1, f2) = (fit_at(x1, k, 0.03, 0.0), fit_at(x2, k, 0.03, 0.0));
            let p = pair(
                &gauge("a", x1, f1.0, f1.1),
                &gauge("b", x2, f2.0, f2.1),
                f1,
                f2,
                k,
            );
            assert!(
                (p.wavelength - 1.2).abs() < 1e-9,
                "{x1}–{x2}: {}",
                p.wavelength
            );
            if let Some(kr) = p.reflection {
                assert!(kr.abs() < 1e-9);
                assert!((p.incident_height.unwrap() - 0.06).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn goda_suzuki_separates_a_partial_standing_wave() {
        let k = TAU / 1.2;
        let (x1, x2) = (1.0, 1.3); // a quarter wavelength apart
        let (f1, f2) = (fit_at(x1, k, 0.03, 0.006), fit_at(x2, k, 0.03, 0.006));
        let p = pair(
            &gauge("a", x1, f1.0, f1.1),
            &gauge("b", x2, f2.0, f2.1),
            f1,
            f2,
            k,
        );
        assert!((p.reflection.unwrap() - 0.2).abs() < 1e-9);
        assert!((p.incident_height.unwrap() - 0.06).abs() < 1e-9);
    }

    /// A wave 3.6% longer than theory, read over 1.25 of its lengths: the
    /// lag wraps past 2π and the branch nearest theory is the right one.
    #[test]
    fn a_wavelength_off_theory_comes_back_over_a_wrapped_lag() {
        let (l, l_theory) = (2.3, 2.2208);
        let k = TAU / l;
        let (x1, x2) = (2.221, 2.221 + 1.25 * l);
        let (f1, f2) = (fit_at(x1, k, 0.03, 0.0), fit_at(x2, k, 0.03, 0.0));
        let got = wavelength_between(
            &gauge("a", x1, f1.0, f1.1),
            &gauge("b", x2, f2.0, f2.1),
            TAU / l_theory,
        );
        assert!((got - l).abs() < 1e-9, "{got}");
    }
}
