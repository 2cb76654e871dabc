//! Long validation runs of walls and bodies, one per invocation, printing a
//! Markdown table row. Driven by `validation/bodies.sh`.
//!
//! ```text
//! bodies_validation dam-break A_OVER_DX unmodified|modified [gather|each-pair-once]
//! ```
//!
//! The pair loop defaults to the gather.

use sph_bodies::ForceLaw;
use sph_bodies::scenes::DamBreak;
use sph_fluid::PairLoop;
use std::process::ExitCode;
use std::time::Instant;

fn martin_moyce() -> Vec<(f64, f64)> {
    include_str!("../tests/data/dambreak_martin_moyce_1952_n2_2_a225in_pysph.csv")
        .lines()
        .skip(1)
        .filter_map(|l| {
            let mut v = l.split(',').map(|x| x.trim().parse::<f64>().ok());
            Some((v.next()??, v.next()??))
        })
        .collect()
}

const USAGE: &str =
    "usage: bodies_validation dam-break A_OVER_DX unmodified|modified [gather|each-pair-once]";

fn run(args: &[String]) -> Result<(), String> {
    let started = Instant::now();
    let (kind, res, law, pair_loop) = match args {
        [kind, res, law] => (kind, res, law, "gather"),
        [kind, res, law, pair_loop] => (kind, res, law, pair_loop.as_str()),
        _ => return Err(USAGE.into()),
    };
    if kind != "dam-break" {
        return Err(format!("unknown run `{kind}`"));
    }
    let resolution: usize = res
        .parse()
        .map_err(|_| format!("A_OVER_DX = {res:?} is not a whole number"))?;
    let law_kind = match law.as_str() {
        "unmodified" => ForceLaw::Unmodified,
        "modified" => ForceLaw::modified(1.10),
        other => return Err(format!("unknown force law `{other}`")),
    };
    let pair_loop_kind = match pair_loop {
        "gather" => PairLoop::Gather,
        "each-pair-once" => PairLoop::EachPairOnce,
        other => return Err(format!("unknown pair loop `{other}`")),
    };
    let reference: Vec<(f64, f64)> = martin_moyce()
        .into_iter()
        .filter(|&(_, z)| z < 4.5)
        .collect();
    let t_end = reference.last().map(|r| r.0).ok_or("no reference data")?;
    let result = DamBreak {
        a: 0.1,
        resolution,
        law: law_kind,
        pair_loop: pair_loop_kind,
    }
    .run(t_end)
    .map_err(|e| e.to_string())?;
    let (errors, mean) = result.front_errors(&reference);
    let cells: Vec<String> = errors
        .iter()
        .map(|e| format!("{:+.1}%", 100.0 * e))
        .collect();
    println!(
        "| {resolution} | {law} | {pair_loop} | {} | {:.1}% | {} | {:.0} |",
        cells.join(" | "),
        100.0 * mean,
        result.steps,
        started.elapsed().as_secs_f64()
    );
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
