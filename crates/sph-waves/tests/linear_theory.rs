//! Dispersion, Biésel and the paddle against the reference tables; the
//! Goda–Suzuki analysis against its self-test vectors.

use sph_waves::dispersion::{LinearWave, piston_height_over_stroke, wavenumber};
use sph_waves::paddle::{PaddleStroke, PistonPaddle};
use sph_waves::reflection::{goda_suzuki, harmonic_fit};

const G: f64 = 9.81;

/// Rows of a CSV as name → value maps.
fn rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

fn num(row: &std::collections::HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .trim()
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

/// The table holds 6 significant figures; 1e-5 relative is its rounding.
#[test]
fn dispersion_and_stroke_match_linear_theory_table() {
    for row in rows(include_str!("data/linear_wave_theory_cases.csv")) {
        let (d, t, h) = (
            num(&row, "depth_m"),
            num(&row, "period_s"),
            num(&row, "height_m"),
        );
        let wave = LinearWave::new(t, d, G).unwrap();
        for (ours, key) in [
            (wave.k, "k_rad_m"),
            (wave.length, "L_m"),
            (wave.celerity, "C_m_s"),
            (wave.group_velocity, "Cg_m_s"),
        ] {
            let reference = num(&row, key);
            assert!(
                (ours / reference - 1.0).abs() < 1e-5,
                "{}: {key} = {ours} vs {reference}",
                row["case"]
            );
        }
        let ratio = piston_height_over_stroke(wave.k * d);
        assert!(
            (ratio / num(&row, "piston_H_over_S") - 1.0).abs() < 1e-5,
            "{}: H/S",
            row["case"]
        );
        let paddle = PistonPaddle::new(
            PaddleStroke::Target {
                height: h,
                period: t,
                depth: d,
                gain: 1.0,
            },
            2.0,
            G,
        )
        .unwrap();
        let stroke = num(&row, "piston_stroke_S_m");
        assert!(
            (paddle.stroke / stroke - 1.0).abs() < 1e-5,
            "{}: stroke {} vs {stroke}",
            row["case"],
            paddle.stroke
        );
    }
}

/// The transfer table has 6 decimals: 1e-6 absolute.
#[test]
fn biesel_matches_the_transfer_table() {
    for row in rows(include_str!("data/piston_biesel_transfer_function.csv")) {
        let kd = num(&row, "kd");
        let reference = num(&row, "H_over_S_piston");
        assert!(
            (piston_height_over_stroke(kd) - reference).abs() < 1e-6,
            "kd = {kd}"
        );
    }
}

#[test]
fn newton_solves_the_dispersion_relation_everywhere() {
    for &(omega, d) in &[
        (0.1, 0.1),
        (1.0, 10.0),
        (5.236, 0.9),
        (30.0, 0.05),
        (30.0, 1000.0),
    ] {
        let k = wavenumber(omega, d, G).unwrap();
        let residual = G * k * (k * d).tanh() - omega * omega;
        assert!(
            residual.abs() < 1e-10 * omega * omega,
            "ω = {omega}, d = {d}: residual {residual}"
        );
    }
    assert!(wavenumber(-1.0, 1.0, G).is_none() && wavenumber(1.0, 0.0, G).is_none());
}

/// The ramp starts from rest and the velocity is the displacement's derivative.
#[test]
fn paddle_ramps_smoothly_and_moves_consistently() {
    let paddle = PistonPaddle::new(
        PaddleStroke::Explicit {
            stroke: 0.1,
            period: 1.2,
        },
        2.0,
        G,
    )
    .unwrap();
    assert_eq!(paddle.displacement_velocity(0.0), (0.0, 0.0));
    let eps = 1e-6;
    for n in 1..200 {
        let t = 0.03 * n as f64;
        let (x0, _) = paddle.displacement_velocity(t - eps);
        let (x1, _) = paddle.displacement_velocity(t + eps);
        let (x, u) = paddle.displacement_velocity(t);
        assert!((u - (x1 - x0) / (2.0 * eps)).abs() < 1e-6, "t = {t}");
        assert!(x.abs() <= 0.05 + 1e-12);
    }
    // After the ramp, the full amplitude S/2.
    let peak = (0..1000)
        .map(|k| {
            paddle
                .displacement_velocity(2.4 + 1.2 * k as f64 / 1000.0)
                .0
                .abs()
        })
        .fold(0.0, f64::max);
    assert!((peak - 0.05).abs() < 1e-5);
}

/// The vectors' recovered amplitudes are given to 8 significant figures.
#[test]
fn goda_suzuki_recovers_the_selftest_vectors() {
    for row in rows(include_str!("data/goda_suzuki_selftest_vectors.csv")) {
        let r = goda_suzuki(
            num(&row, "A1"),
            num(&row, "B1"),
            num(&row, "A2"),
            num(&row, "B2"),
            num(&row, "k_rad_m"),
            num(&row, "dl_m"),
        )
        .unwrap();
        for (ours, key) in [
            (r.incident, "aI_goda_m"),
            (r.reflected, "aR_goda_m"),
            (r.coefficient(), "Kr_goda"),
        ] {
            let reference = num(&row, key);
            assert!(
                (ours - reference).abs() < 1e-6 * reference.max(1e-3),
                "{}: {key} = {ours} vs {reference}",
                row["case"]
            );
        }
    }
    assert!(
        goda_suzuki(1.0, 0.0, 1.0, 0.0, std::f64::consts::PI, 1.0).is_none(),
        "half a wavelength apart"
    );
}

/// The harmonic fit recovers a synthetic record exactly, with an offset.
#[test]
fn harmonic_fit_recovers_amplitudes() {
    let omega = 2.0 * std::f64::consts::PI / 1.2;
    let t: Vec<f64> = (0..600).map(|k| k as f64 * 0.01).collect();
    let eta: Vec<f64> = t
        .iter()
        .map(|&t| 0.02 * (omega * t).cos() - 0.013 * (omega * t).sin() + 0.004)
        .collect();
    let (a, b) = harmonic_fit(&t, &eta, omega).unwrap();
    assert!(
        (a - 0.02).abs() < 1e-12 && (b + 0.013).abs() < 1e-12,
        "{a} {b}"
    );
}
