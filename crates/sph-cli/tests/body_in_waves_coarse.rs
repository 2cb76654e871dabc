//! The bundled heaving breakwater in waves (`cases/breakwater-b.ron`:
//! d = 0.3 m, T = 1.0 s, H = 0.055 m, its hull of dummy particles with the
//! fluid's pressure) at a spacing coarse enough for CI, dx = 0.02 m (4.2
//! spacings per draught, H/dx = 2.75), run for its 14 s: issue 40's
//! quantities at a coarse resolution. The paper's dx = 0.006 m is
//! `validation/in-waves.sh full breakwater-b` (docs/validation.md).

use sph_cli::validate::{column, read_csv};
use sph_cli::wave_analysis::{WaveOptions, analyse};
use sph_waves::reflection::least_squares3;
use std::f64::consts::TAU;

/// Linear potential flow's heave RAO of breakwater B at T = 1.0 s
/// (`validation/potential-flow.sh full`, Capytaine; docs/validation.md).
const POTENTIAL_FLOW_RAO: f64 = 1.39;

#[test]
fn the_coarse_breakwater_heaves_near_potential_flow_and_keeps_energy_bounded() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("breakwater-b");
    sph_cli::run([
        "sph-cli",
        "breakwater-b",
        "--dx",
        "0.02",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--set",
        "time.output_interval=14.0",
        "--set",
        "time.probe_interval=0.0166667",
    ])
    .unwrap();
    // The last five periods: the full-height wave has passed every gauge
    // and what the body reflects has come back to the upstream pair.
    let window = WaveOptions {
        from: Some(9.0),
        to: Some(14.0),
        ..WaveOptions::default()
    };
    let report = analyse(&out, window).unwrap();
    let target = report.target_height.unwrap();
    let up = report
        .pairs
        .iter()
        .find(|p| p.gauges.0 == "eta_up1" && p.gauges.1 == "eta_up2")
        .unwrap();
    let incident = up.incident_height.unwrap();
    let k_r = up.reflection.unwrap();
    let down = report
        .gauges
        .iter()
        .find(|g| g.name == "eta_down")
        .unwrap()
        .height;
    let k_t = down / incident;
    let (h, rows) = read_csv(&out.join("probes.csv")).unwrap();
    let t = column(&h, &rows, "t").unwrap();
    let y = column(&h, &rows, "breakwater.y").unwrap();
    let (tw, yw): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(&y)
        .filter(|(t, _)| (9.0..=14.0).contains(*t))
        .map(|(t, y)| (*t, *y))
        .unzip();
    let omega = TAU / 1.0;
    let ([a, b, _], _) =
        least_squares3(&tw, &yw, |t| [(omega * t).cos(), (omega * t).sin(), 1.0]).unwrap();
    let rao = a.hypot(b) / (0.5 * incident);
    println!(
        "H_I/target {:.3}, K_r {k_r:.3}, K_t {k_t:.3}, K_r² + K_t² {:.3}, heave RAO {rao:.3} \
         (potential flow {POTENTIAL_FLOW_RAO})",
        incident / target,
        k_r * k_r + k_t * k_t
    );
    // Measured 1.024 with the case's stroke gain (its calibration at the
    // paper's dx, 1.039), 0.982 at Biésel's stroke: the flume's scheme
    // delivers the wave at height even at H/dx = 2.75; 5% either side for
    // the coarse gauges.
    assert!(
        (0.95..=1.05).contains(&(incident / target)),
        "incident H {incident:.4} m against {target} m"
    );
    // Measured 0.64. A passive body sends on no more than it receives; the
    // gauges' heights are good to about 5% each, so the sum of squares to 10%.
    assert!(k_r * k_r + k_t * k_t <= 1.1, "K_r {k_r:.3}, K_t {k_t:.3}");
    // Measured 1.13 (1.14 at Biésel's stroke), 19% under potential flow at 4.2 spacings per draught
    // (issue 40 asks for 10% at the paper's resolution). 25% below and
    // 15% above, so that a hull that stops following the wave, or one that
    // resonates, fails.
    assert!(
        (0.75..=1.15).contains(&(rao / POTENTIAL_FLOW_RAO)),
        "heave RAO {rao:.3} against potential flow's {POTENTIAL_FLOW_RAO}"
    );
}
