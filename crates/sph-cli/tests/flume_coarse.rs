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
    // Measured 0.91 and 0.82 on this machine. At H/dx = 1.2 a gauge reads
    // the surface to about dx/4 = 12 mm of 60 mm, and the height decays by
    // 5–10% a wavelength at this spacing (docs/validation.md has the dx =
    // 0.02 and 0.01 m figures); a paddle or sponge that goes wrong moves
    // these by far more.
    assert!(
        (0.80..=1.10).contains(&h_half),
        "H at 0.5 L is {h_half:.3} of the target"
    );
    assert!(
        (0.72..=1.05).contains(&h_one),
        "H at 1 L is {h_one:.3} of the target"
    );
    // Measured 0.065 (0.044–0.081 over the five pairs); without the sponge
    // the end wall gives 0.5–0.7 at dx = 0.03 m.
    assert!(
        reflection.len() >= 4 && k_r < 0.12,
        "reflection {k_r:.3} over {} pairs",
        reflection.len()
    );
}
