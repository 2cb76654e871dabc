//! The bundled wave flume (`cases/flume.ron`: d = 0.9 m, T = 1.2 s,
//! H = 0.06 m) at a spacing coarse enough for CI, dx = 0.05 m (18 particles
//! over the depth, H/dx = 1.2), run for its 15 s and read by `sph-cli waves`:
//! the paddle makes a wave of about the asked-for height, it keeps most of
//! it one wavelength on, and the sponge absorbs what reaches it. The paper's
//! resolution is in `sph-cli validate --suite waves` (docs/validation.md).

use sph_cli::wave_analysis::{WaveOptions, analyse};

#[test]
fn the_coarse_flume_makes_its_wave_and_the_sponge_absorbs_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("flume");
    sph_cli::run([
        "sph-cli",
        "flume",
        "--dx",
        "0.05",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        "time.output_interval=15.0",
    ])
    .unwrap();
    // The last five periods, 9–15 s: the full-height waves have passed every
    // gauge and what the sponge reflects has come back to them.
    let report = analyse(&out, WaveOptions::default()).unwrap();
    let target = report.target_height.unwrap();
    let at = |name: &str| {
        report
            .gauges
            .iter()
            .find(|g| g.name == name)
            .unwrap_or_else(|| panic!("no gauge {name}"))
    };
    let h_half = at("eta_0.5L").height / target;
    let h_one = at("eta_1L").height / target;
    let reflection: Vec<f64> = report.pairs.iter().filter_map(|p| p.reflection).collect();
    let k_r = reflection.iter().sum::<f64>() / reflection.len() as f64;
    println!("H/target at 0.5 L {h_half:.3}, at 1 L {h_one:.3}; mean K_r {k_r:.3}");
    // Measured 0.970 and 0.920 (1.037 and 1.037 with the paper's Shepard
    // filter, which lets the water settle; the paper's cubic spline at
    // h = 1.33 dx read 0.91 and 0.82 here: the flume's Wendland C2 at
    // h = 2 dx is what keeps the height, docs/waves.md). At H/dx = 1.2 a
    // gauge reads the surface to about dx/4 = 12 mm of 60 mm at any one
    // time; the first-harmonic fit over five periods (300 samples) averages
    // most of that away, so 10% either side. A kernel that damps the wave
    // as the cubic spline does fails the check at 1 L.
    assert!(
        (0.90..=1.10).contains(&h_half),
        "H at 0.5 L is {h_half:.3} of the target"
    );
    assert!(
        (0.90..=1.10).contains(&h_one),
        "H at 1 L is {h_one:.3} of the target"
    );
    // Measured 0.009 (0.065 with the cubic spline); without the sponge the
    // end wall gives 0.5–0.7 at dx = 0.03 m. The 5% at the paper's
    // spacing, with room for the coarse gauges.
    assert!(
        reflection.len() >= 4 && k_r < 0.08,
        "reflection {k_r:.3} over {} pairs",
        reflection.len()
    );
    // The mean level at the gauges, read literally (no allowance for the
    // -0.80 mm set-down of generation). With the paper's Shepard filter the
    // water settled onto the floor and the gauges sank by millimetres; the
    // case's filter on the departure from hydrostatics holds it.
    let level = report
        .gauges
        .iter()
        .map(|g| g.mean_change.abs())
        .fold(0.0, f64::max);
    println!(
        "gauges' mean level changes (mm): {:?}",
        report
            .gauges
            .iter()
            .map(|g| (1e4 * g.mean_change).round() / 10.0)
            .collect::<Vec<_>>()
    );
    // Measured -0.3 to +0.2 mm; with Eq. 7–8 (`--set
    // 'fluid.density_filter={"Shepard":{"every":20}}'`) the same run's gauges
    // read -9.3 to -9.1 mm. The 1 mm: a gauge reads the surface to
    // about dx/4 at a time, and the mean over five periods (300 samples)
    // averages most of that away, as the measurement shows.
    assert!(
        level < 1e-3,
        "a gauge's mean level moved {:.2} mm",
        1e3 * level
    );
    // Mass: the masses are fixed, so the fluid's volume Σ m/ρ (the `volume`
    // probe) is the flume's mean level times its length, and it moves only
    // with the density. The 1 mm over the run; δρ/ρ0 of 1e-3 (a
    // hundredth of the Tait equation's 1% design compression) would be
    // 0.9 mm. Measured 0.15 mm here.
    let drift = report.volume_level_drift();
    println!(
        "largest change of the level from the volume {:.3} mm",
        1e3 * drift
    );
    assert!(
        report.volume_level.len() > 700 && drift < 1e-3,
        "the level from the fluid's volume moved {:.3} mm ({} samples)",
        1e3 * drift,
        report.volume_level.len()
    );
}
