//! The empty wave flume (`cases/flume.ron`, the barge's waves: d = 0.9 m,
//! T = 1.2 s, H = 0.06 m): the piston's wave height along the flume, the
//! wavelength from the phase lag, the sponge's reflection coefficient by
//! Goda & Suzuki, and the mean water level, with the sponge and without.

use super::plot::{Axes, Series, line_plot};
use super::report::{Check, checks_table, fmt, table};
use super::{Runner, Section, Tier, column, read_csv};
use crate::wave_analysis::{WaveOptions, WaveReport, analyse, wavelength_between};
use anyhow::{Context, Result};
use std::f64::consts::TAU;

/// The gauge one wavelength from the paddle, where the issue asks for the height.
const ONE_WAVELENGTH: &str = "eta_1L";

/// The figures of one flume run.
struct Figures {
    height_1l: f64,
    wavelength: f64,
    /// Mean and largest reflection coefficient over the gauge pairs
    /// downstream of 1 L.
    reflection: (f64, f64),
    /// Smallest and largest change of a gauge's mean level, m.
    gauge_level: (f64, f64),
    /// Largest |change| of the level from the fluid's volume over the run, m.
    volume_drift: f64,
}

fn figures(r: &WaveReport) -> Result<Figures> {
    let target = r.target_height.context("the flume's paddle has a target")?;
    let k = TAU / r.theory_wavelength;
    let start = r
        .gauges
        .iter()
        .position(|g| g.name == ONE_WAVELENGTH)
        .with_context(|| format!("the flume has no gauge {ONE_WAVELENGTH}"))?;
    let last = r.gauges.last().context("no gauges")?;
    let refl: Vec<f64> = r
        .pairs
        .iter()
        .skip(start)
        .filter_map(|p| p.reflection)
        .collect();
    anyhow::ensure!(!refl.is_empty(), "no gauge pair for Goda–Suzuki");
    Ok(Figures {
        height_1l: r.gauges[start].height / target,
        wavelength: wavelength_between(&r.gauges[start], last, k) / r.theory_wavelength,
        reflection: (
            refl.iter().sum::<f64>() / refl.len() as f64,
            refl.iter().copied().fold(0.0, f64::max),
        ),
        gauge_level: r
            .gauges
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), g| {
                (lo.min(g.mean_change), hi.max(g.mean_change))
            }),
        volume_drift: if r.volume_level.is_empty() {
            f64::NAN
        } else {
            r.volume_level_drift()
        },
    })
}

/// Runs the flume with and without its sponge and compares with linear theory.
pub fn suite(runner: &Runner, tier: Tier) -> Result<Section> {
    // Without the sponge only the reflection is read, at a coarser spacing:
    // the end wall's K_r is about 0.8 against the sponge's 0.01, a contrast
    // no resolution changes.
    let (dx, dx_bare) = match tier {
        Tier::Quick => (0.02, 0.03),
        Tier::Full => (0.01, 0.03),
    };
    let common = ["time.output_interval=1.0", "time.probe_interval=0.02"];
    let with = runner.case("flume", dx, &common)?;
    let bare_sets: Vec<&str> = common
        .iter()
        .copied()
        .chain(["sponges=[]", "time.end=22.0"])
        .collect();
    let bare = runner.case("flume", dx_bare, &bare_sets)?;
    let (dir, sum) = runner.run(&format!("flume-{dx}"), &with)?;
    let (dir_bare, sum_bare) = runner.run(&format!("flume-no-sponge-{dx_bare}"), &bare)?;
    // The last five periods: the full-height waves have passed every gauge
    // (the ramp ends at 2.4 s, the group speed is 0.98 m/s) and what the
    // sponge or the end wall reflects has come back to them.
    let report = analyse(&dir, WaveOptions::default())?;
    let report_bare = analyse(&dir_bare, WaveOptions::default())?;
    let f = figures(&report)?;
    let fb = figures(&report_bare)?;

    let height_band = match tier {
        Tier::Full => ((0.95, 1.05), "the issue's 5% at the paper's dx = 0.01 m"),
        Tier::Quick => (
            (0.85, 1.05),
            "at dx = 0.02 m (H/dx = 3) a gauge reads the surface to about dx/4 = 5 mm of \
             H = 60 mm, and the wave travels about 1.9 periods to 1 L; the flume's Wendland C2 at \
             h = 2 dx loses under 1% of a standing wave's amplitude a period, the paper's cubic \
             spline 4–9% (docs/waves.md); 15% below, 5% above",
        ),
    };
    let reflection_max = match tier {
        Tier::Full => 0.05,
        Tier::Quick => 0.10,
    };
    // The gauges' own mean levels, read literally: no allowance for the
    // set-down of generation (reported beside them).
    let gauge_change = f.gauge_level.0.abs().max(f.gauge_level.1.abs());
    let checks = vec![
        Check::within(
            "H at 1 L / target H",
            f.height_1l,
            height_band.0,
            height_band.1,
        ),
        Check::within(
            "wavelength from 1 L to 2.25 L / linear theory",
            f.wavelength,
            (0.97, 1.03),
            "the issue's 3%",
        ),
        Check::at_most(
            "reflection coefficient with the sponge (mean of the pairs)",
            f.reflection.0,
            reflection_max,
            if tier == Tier::Full {
                "the issue's 5%"
            } else {
                "the issue's 5% doubled at H/dx = 3, where a gauge's ±5 mm is a tenth of H"
            },
        ),
        Check::within(
            "reflection without the sponge / with it",
            fb.reflection.0 / f.reflection.0,
            (3.0, f64::INFINITY),
            "the sponge is what absorbs: the bare end wall must reflect several times more",
        ),
        Check::at_most(
            "largest change of a gauge's mean level since t = 0 (mm)",
            1e3 * gauge_change,
            1.0,
            if tier == Tier::Full {
                "the issue's 1 mm, read at the gauges with no allowance for the set-down of \
                 generation (-0.80 mm here, reported above)"
            } else {
                "the issue's 1 mm. At dx = 0.02 m a gauge reads the surface to about dx/4 = 5 mm \
                 at a time; the mean over five periods (300 samples) is good to a few tenths of a \
                 millimetre. With the paper's Shepard filter the water settled onto the floor and \
                 the gauges read -3.0 to -3.5 mm here (docs/waves.md, \"The mean level\")"
            },
        ),
        Check::at_most(
            "largest change of the mean level from the fluid's volume (mm)",
            1e3 * f.volume_drift,
            1.0,
            "the issue's 1 mm. The masses never change, so the volume Σ m/ρ is the flume's mean \
             level times its length, and it moves only with the density; a gauge's mean level also \
             moves with the waves' own mean flow (the table)",
        ),
    ];

    let rows: Vec<Vec<String>> = report
        .gauges
        .iter()
        .map(|g| {
            let bare = report_bare.gauges.iter().find(|b| b.name == g.name);
            vec![
                g.name.clone(),
                format!("{:.3}", g.x),
                format!("{:.3}", g.x / report.theory_wavelength),
                fmt(1e3 * g.height),
                fmt(g.height / report.target_height.unwrap_or(f64::NAN)),
                fmt(1e3 * g.mean_change),
                bare.map_or("–".into(), |b| fmt(1e3 * b.height)),
            ]
        })
        .collect();
    let pair_rows: Vec<Vec<String>> = report
        .pairs
        .iter()
        .zip(&report_bare.pairs)
        .map(|(p, b)| {
            vec![
                format!("{} → {}", p.gauges.0, p.gauges.1),
                fmt(p.wavelength / report.theory_wavelength),
                p.incident_height.map_or("–".into(), |h| fmt(1e3 * h)),
                p.reflection.map_or("–".into(), fmt),
                b.reflection.map_or("–".into(), fmt),
            ]
        })
        .collect();

    let file = "waves_height.svg";
    let along = |r: &WaveReport| -> Vec<(f64, f64)> {
        let target = r.target_height.unwrap_or(f64::NAN);
        r.gauges
            .iter()
            .map(|g| (g.x / r.theory_wavelength, g.height / target))
            .collect()
    };
    line_plot(
        &runner.out.join(file),
        &Axes {
            title: "flume: first-harmonic wave height along the flume",
            x: "x / L",
            y: "H / target",
        },
        &[
            Series::points(format!("sponge, dx = {dx} m"), along(&report)),
            Series::points(format!("no sponge, dx = {dx_bare} m"), along(&report_bare)),
        ],
    )?;
    let trace_file = "waves_eta_1L.svg";
    let (header, rows_csv) = read_csv(&dir.join("probes.csv"))?;
    let t = column(&header, &rows_csv, "t")?;
    let eta = column(&header, &rows_csv, ONE_WAVELENGTH)?;
    let still = eta.first().copied().unwrap_or(0.9);
    let trace: Vec<(f64, f64)> = t
        .iter()
        .zip(&eta)
        .map(|(&t, &e)| (t, 1e3 * (e - still)))
        .collect();
    line_plot(
        &runner.out.join(trace_file),
        &Axes {
            title: "flume: surface elevation one wavelength from the paddle",
            x: "t (s)",
            y: "eta (mm)",
        },
        &[Series::line(format!("dx = {dx} m"), trace)],
    )?;

    let mut md = String::from("### The empty wave flume (issue 6), `cases/flume.ron`\n\n");
    md += &format!(
        "d = 0.9 m, T = 1.2 s, target H = 0.06 m (linear theory L = {:.4} m), piston paddle with \
         the Biésel stroke, sponge over the last wavelength (2.5–3.5 L). Run with the sponge at \
         dx = {dx} m ({} fluid particles, {} steps, {}) and without it at dx = \
         {dx_bare} m ({} particles, {}). First-harmonic fit over t = {:.1}–{:.1} s (with the \
         sponge) and {:.1}–{:.1} s (without); `sph-cli waves RUN` prints the same tables for \
         any run.\n\n",
        report.theory_wavelength,
        sum.fluid_particles,
        sum.steps,
        sum.wall_text(),
        sum_bare.fluid_particles,
        sum_bare.wall_text(),
        report.window.0,
        report.window.1,
        report_bare.window.0,
        report_bare.window.1,
    );
    md += &table(
        &[
            "gauge",
            "x (m)",
            "x / L",
            "H (mm)",
            "H / target",
            "mean level change (mm)",
            "H without sponge (mm)",
        ],
        &rows,
    );
    md += "\n";
    md += &table(
        &[
            "pair (0.25 L apart)",
            "L / theory",
            "incident H (mm)",
            "K_r, sponge",
            "K_r, no sponge",
        ],
        &pair_rows,
    );
    md += &format!(
        "\nWavelength over the 1.25 L from `{ONE_WAVELENGTH}` to the last gauge: {} of linear \
         theory (with the sponge), {} (without). Reflection coefficient, mean (largest) over the \
         pairs from 1 L on: {} ({}) with the sponge, {} ({}) without. Mass: the particles \
         and their masses never change, and a particle leaving the domain stops a run, so the \
         fluid mass is conserved exactly; its volume is what can drift (density changes).\n\n\
         **Mean level.** From the fluid's volume (the `volume` probe, `(V/V₀ − 1) d`), the level \
         moved by at most {} mm over the run (with the sponge) and {} mm (without). The gauges' \
         mean levels moved by {} to {} mm. A gauge need not follow the volume: a piston moving as \
         (S/2) sin ωt puts no net volume in, while the wave train carries the Stokes drift's \
         q = gH²/(8C) = {:.3e} m²/s downstream, and the long wave that carries the return current \
         −q/d lowers the level by q/√(gd) = {} mm (`sph_waves::mean_flow`; the set-down of \
         first-order generation). The check below reads the gauges as they are, with no allowance \
         for it. The flume cases filter the density's departure from hydrostatics \
         (`HydrostaticShepard`), not the density itself as the paper's Eq. 7–8 does, which lets \
         the water settle onto the floor; docs/waves.md, \"The mean level\".\n\n",
        fmt(f.wavelength),
        fmt(fb.wavelength),
        fmt(f.reflection.0),
        fmt(f.reflection.1),
        fmt(fb.reflection.0),
        fmt(fb.reflection.1),
        fmt(1e3 * f.volume_drift),
        fmt(1e3 * fb.volume_drift),
        fmt(1e3 * f.gauge_level.0),
        fmt(1e3 * f.gauge_level.1),
        report.stokes_flux.unwrap_or(f64::NAN),
        fmt(1e3 * report.generation_set_down.unwrap_or(f64::NAN)),
    );
    md += &format!("![wave height along the flume]({file}) ![elevation at 1 L]({trace_file})\n\n");
    md += &checks_table(&checks);
    Ok(Section {
        markdown: md,
        checks,
    })
}
