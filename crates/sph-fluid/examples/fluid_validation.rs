//! Long fluid validation runs, one per invocation, printing one Markdown
//! table row. Driven by `validation/fluid.sh`.
//!
//! ```text
//! fluid_validation taylor-green SIDE SHIFT_A [NU]  # SHIFT_A = 0 for none; NU = 0.01 (Re 100)
//! fluid_validation drop DX H_OVER_DX
//! ```
//!
//! `PAIR_PRECISION=F32` in the environment runs the pair loop in `f32`
//! (`FluidSettings::pair_precision`), to compare the two precisions.

use sph_fluid::analytic::{EllipticalDrop, TaylorGreen};
use sph_fluid::kernels::DVec2;
use sph_fluid::{FluidSettings, PairPrecision, Shifting};
use std::process::ExitCode;
use std::time::Instant;

fn arg<T: std::str::FromStr>(args: &[String], i: usize, name: &str) -> Result<T, String> {
    args.get(i)
        .ok_or_else(|| format!("missing argument {name}"))?
        .parse()
        .map_err(|_| format!("argument {name} = {:?} is not a number", args[i]))
}

/// `PAIR_PRECISION` from the environment: `F64` (the default) or `F32`.
fn pair_precision() -> Result<PairPrecision, String> {
    match std::env::var("PAIR_PRECISION").as_deref() {
        Err(_) | Ok("F64") => Ok(PairPrecision::F64),
        Ok("F32") => Ok(PairPrecision::F32),
        Ok(other) => Err(format!("PAIR_PRECISION = {other:?}: use F64 or F32")),
    }
}

fn run(args: &[String]) -> Result<(), String> {
    let started = Instant::now();
    let pair_precision = pair_precision()?;
    match args.first().map(String::as_str) {
        Some("taylor-green") => {
            let side: usize = arg(args, 1, "SIDE")?;
            let a: f64 = arg(args, 2, "SHIFT_A")?;
            let nu: f64 = if args.len() > 3 {
                arg(args, 3, "NU")?
            } else {
                0.01
            };
            let settings = FluidSettings {
                rho0: 1.0,
                c0: 10.0,
                nu,
                gravity: DVec2::ZERO,
                shifting: if a > 0.0 {
                    Shifting::Lind {
                        a,
                        max_shift_over_dx: None,
                    }
                } else {
                    Shifting::None
                },
                pair_precision,
                ..FluidSettings::default()
            };
            let (rate, steps) = TaylorGreen { u: 1.0, side }
                .measured_decay_rate(settings, 1.0)
                .map_err(|e| e.to_string())?;
            let exact = TaylorGreen::exact_decay_rate(nu);
            let shift = if a > 0.0 {
                format!("Lind, A = {a}")
            } else {
                "none (paper)".into()
            };
            println!(
                "| {side}² | {shift} | {rate:.4} | {exact:.4} | {:+.1}% | {steps} | {:.0} |",
                100.0 * (rate - exact) / exact,
                started.elapsed().as_secs_f64()
            );
        }
        Some("drop") => {
            let dx: f64 = arg(args, 1, "DX")?;
            let h_over_dx: f64 = arg(args, 2, "H_OVER_DX")?;
            let settings = FluidSettings {
                dx,
                h_over_dx,
                c0: 1400.0,
                gravity: DVec2::ZERO,
                pair_precision,
                ..FluidSettings::default()
            };
            let ((ea, eb), solver) = EllipticalDrop { a0: 100.0 }
                .run(settings, 0.008)
                .map_err(|e| e.to_string())?;
            println!(
                "| {dx} | {h_over_dx} | {} | {:.2}% | {:.2}% | {} | {:.0} |",
                solver.particles().len(),
                100.0 * ea,
                100.0 * eb,
                solver.clock().step,
                started.elapsed().as_secs_f64()
            );
        }
        _ => {
            return Err(
                "usage: fluid_validation taylor-green SIDE SHIFT_A | drop DX H_OVER_DX".into(),
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
