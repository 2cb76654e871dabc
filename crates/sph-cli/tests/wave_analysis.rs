//! `sph-cli waves` on a synthetic run: the bundled `flume-tolba-a` case with
//! a `probes.csv` holding the target wave of linear theory exactly.

use sph_cli::wave_analysis::{WaveOptions, analyse};
use sph_cli::waves::dispersion::LinearWave;
use std::f64::consts::TAU;
use std::fmt::Write;

#[test]
fn the_target_wave_reads_back_its_height_wavelength_and_no_reflection() {
    let dir = tempfile::tempdir().unwrap();
    let case = sph_cli::cases_dir().join("flume-tolba-a.ron");
    std::fs::copy(&case, dir.path().join("case.ron")).unwrap();
    // The case's target: H = 0.0462 m, T = 0.8 s, d = 0.3 m; its surface
    // gauges are at x = 0.961, 1.921 and 2.161 m.
    let (h, period, depth) = (0.0462, 0.8, 0.3);
    let wave = LinearWave::new(period, depth, 9.81).unwrap();
    let gauges = [("eta_1L", 0.961), ("eta_g1", 1.921), ("eta_g2", 2.161)];
    let mut csv = String::from("t,eta_1L,eta_g1,eta_g2\n");
    for n in 0..=200 {
        let t = n as f64 * 0.05;
        write!(csv, "{t:.9e}").unwrap();
        for (_, x) in gauges {
            // Still water at t = 0, as in a run, the wave after.
            let eta = if n == 0 {
                depth
            } else {
                depth + 0.5 * h * (TAU / period * t - wave.k * x).cos()
            };
            write!(csv, ",{eta:.9e}").unwrap();
        }
        csv.push('\n');
    }
    std::fs::write(dir.path().join("probes.csv"), csv).unwrap();
    let report = analyse(dir.path(), WaveOptions::default()).unwrap();
    // Defaults: the paddle's wave, the last five periods.
    assert_eq!(
        (report.period, report.depth, report.target_height),
        (0.8, 0.3, Some(h))
    );
    assert!((report.window.0 - 6.0).abs() < 1e-9 && (report.window.1 - 10.0).abs() < 1e-9);
    for g in &report.gauges {
        // 10 significant digits in the CSV.
        assert!((g.height - h).abs() < 1e-8, "{}: {}", g.name, g.height);
        assert!(g.mean_change.abs() < 1e-8, "{}: {}", g.name, g.mean_change);
    }
    for p in &report.pairs {
        assert!((p.wavelength - wave.length).abs() < 1e-6, "{:?}", p.gauges);
    }
    // eta_g1 → eta_g2 is 0.24 m = 0.25 L apart: Goda–Suzuki applies.
    let last = report.pairs.last().unwrap();
    assert!(last.reflection.unwrap().abs() < 1e-6);
    assert!((last.incident_height.unwrap() - h).abs() < 1e-6);
    // eta_1L → eta_g1 is one wavelength apart: it cannot separate the waves.
    assert!(report.pairs[0].reflection.is_none());
}
