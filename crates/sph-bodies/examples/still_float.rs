//! A hull floating in still water with one force law: the draught, heel
//! and keel-gauge statistics (docs/bodies.md, "Floating at the design
//! draught"; `validation/floating-laws.sh`).
//!
//! `cargo run --release -p sph-bodies --example still_float -- LAW DX
//! [paper|flume] [box|round] [heave|free] [T_END] [ALPHA] [artificial|laminar]`
//! (ALPHA `-` for the rule; the viscosity artificial 0.1 by default, or the
//! cases' laminar Lo & Shao)

use sph_bodies::force_law::Eq17Acceleration;
use sph_bodies::still_float::{Scheme, StillFloat, mean_std};
use sph_bodies::{Dof, ForceLaw};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize, d: &str| args.get(k).cloned().unwrap_or_else(|| d.to_string());
    let law = match arg(0, "pressure").as_str() {
        "unmodified" => ForceLaw::Unmodified,
        "as-printed" => ForceLaw::modified(1.1),
        "relative" => ForceLaw::modified_relative(1.1),
        "relative-consistent" => ForceLaw::ModifiedRelative {
            phi: 1.1,
            acceleration: Eq17Acceleration::Consistent,
        },
        "pressure" => ForceLaw::Pressure,
        other => return Err(format!("unknown law {other}").into()),
    };
    let dx: f64 = arg(1, "0.02").parse()?;
    let scheme = match arg(2, "flume").as_str() {
        "paper" => Scheme::Paper,
        _ => Scheme::Flume,
    };
    let round = arg(3, "box") == "round";
    let dof = match arg(4, "heave").as_str() {
        "free" => Dof::Free,
        "roll" => Dof::Roll,
        _ => Dof::Heave,
    };
    let t_end: f64 = arg(5, "2.0").parse()?;
    let alpha: Option<f64> = match args.get(6).map(String::as_str) {
        None | Some("-") => None,
        Some(a) => Some(a.parse()?),
    };
    let viscosity = match arg(7, "artificial").as_str() {
        "laminar" => sph_bodies::fluid::Viscosity::default(),
        _ => sph_bodies::fluid::Viscosity::Artificial { alpha: 0.1 },
    };
    let float = StillFloat {
        dx,
        beam: 0.3,
        height: 0.2,
        bilge_radius: if round { 0.03 } else { 0.0 },
        draught: 0.1,
        kg: 0.06,
        gyradius: 0.35 * 0.3,
        depth: 0.4,
        dof,
        law,
        alpha,
        scheme,
        c0: 20.0,
        viscosity,
    };
    let start = std::time::Instant::now();
    let r = float.run(t_end, 0.5 * t_end)?;
    let (t, st) = mean_std(&r.draught);
    let (p, sp) = mean_std(&r.keel_pressure);
    let (heel, _) = mean_std(&r.heel);
    let rgt = 1000.0 * 9.81 * float.draught;
    println!(
        "{} dx {dx} {:?}: draught {t:.5} m ({:+.2}% of {}), std {st:.5}; keel gauge {p:.1} Pa \
         ({:.3} ρgT), std {sp:.1} Pa ({:.2}% of ρgT); heel {:.3}°; {:.0} s",
        law.label(),
        scheme,
        100.0 * (t / float.draught - 1.0),
        float.draught,
        p / rgt,
        100.0 * sp / rgt,
        heel.to_degrees(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
