//! The lid-driven cavity at Re = 1000 (paper Section 4.1) against Ghia, Ghia
//! & Shin (1982): u on x = 0.5 and v on y = 0.5.

use super::plot::{Axes, Series, line_plot};
use super::report::{Check, fmt, max_rms, table};
use super::{Runner, Section, Tier, column, parse_csv, read_csv};
use anyhow::{Context, Result};
use sph_waves::bodies::fluid::Shifting;
use std::path::Path;

const GHIA_U: &str = include_str!("../../data/ghia1982_Re1000_u_vertical_centreline_x0.5.csv");
const GHIA_V: &str = include_str!("../../data/ghia1982_Re1000_v_horizontal_centreline_y0.5.csv");

/// Ghia's table: (coordinate, velocity), walls excluded (there the wall's
/// velocity is imposed, not computed).
fn ghia(text: &str, coord: &str, value: &str) -> Result<Vec<(f64, f64)>> {
    let (h, rows) = parse_csv(text)?;
    let x = column(&h, &rows, coord)?;
    let v = column(&h, &rows, value)?;
    Ok(x.into_iter()
        .zip(v)
        .filter(|(x, _)| *x > 1e-9 && *x < 1.0 - 1e-9)
        .collect())
}

/// The last profile in `lines/<name>.csv`: (s, velocity component).
fn last_profile(path: &Path, component: &str) -> Result<Vec<(f64, f64)>> {
    let (h, rows) = read_csv(path)?;
    let t = column(&h, &rows, "t")?;
    let s = column(&h, &rows, "s")?;
    let v = column(&h, &rows, component)?;
    let t_last = t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok((0..t.len())
        .filter(|&k| (t[k] - t_last).abs() < 1e-9)
        .map(|k| (s[k], v[k]))
        .collect())
}

/// Linear interpolation in a sorted profile.
fn interpolate(profile: &[(f64, f64)], x: f64) -> f64 {
    let k = profile
        .partition_point(|p| p.0 < x)
        .clamp(1, profile.len() - 1);
    let ((x0, y0), (x1, y1)) = (profile[k - 1], profile[k]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// Max and RMS of SPH − Ghia at Ghia's interior points.
fn errors(sph: &[(f64, f64)], reference: &[(f64, f64)]) -> (f64, f64) {
    max_rms(reference.iter().map(|&(x, v)| interpolate(sph, x) - v))
}

/// The RMS error of a fluid at rest: the RMS of the reference itself.
fn resting_rms(reference: &[(f64, f64)]) -> f64 {
    errors(&[(0.0, 0.0), (1.0, 0.0)], reference).1
}

struct Resolution {
    scheme: &'static Scheme,
    n: usize,
    u: Vec<(f64, f64)>,
    v: Vec<(f64, f64)>,
    wall: f64,
    steps: u64,
}

/// A set-up of the cavity: the bundled case, or it with overrides.
pub(super) struct Scheme {
    pub(super) label: &'static str,
    /// In run-folder names.
    slug: &'static str,
    /// `--set` overrides of `cases/cavity.ron`.
    sets: &'static [&'static str],
    /// The RMS error each centreline must reach, by resolution: (n, bound, why).
    targets: &'static [(usize, f64, &'static str)],
}

/// The paper's scheme: one row of Monaghan–Kajtar wall particles (Eq. 14),
/// no shifting; the paper reports "good agreement" at 100² and 200².
pub(super) const PAPER: Scheme = Scheme {
    label: "paper's",
    slug: "paper",
    sets: &[
        r#"fluid.shifting="None""#,
        r#"bodies.0.force_law="Unmodified""#,
        r#"bodies.1.force_law="Unmodified""#,
        "bodies.0.layers=1",
        "bodies.1.layers=1",
    ],
    targets: &[(
        100,
        0.1,
        "10% of the lid speed: the paper's 'good agreement' at 100²",
    )],
};

/// The project's recommended scheme: `cases/cavity.ron` as bundled.
pub(super) const RECOMMENDED: Scheme = Scheme {
    label: "recommended",
    slug: "recommended",
    sets: &[],
    targets: &[
        (100, 0.05, "issue 44's target at 100²: 5% of the lid speed"),
        (200, 0.03, "issue 44's target at 200²: 3% of the lid speed"),
    ],
};

/// Runs the cavity at the tier's resolutions, with each scheme, and compares.
pub fn suite(runner: &Runner, tier: Tier) -> Result<Section> {
    let ghia_u = ghia(GHIA_U, "y_table", "u_Re1000")?;
    let ghia_v = ghia(GHIA_V, "x_table", "v_Re1000")?;
    let ns: &[usize] = match tier {
        Tier::Quick => &[25, 50],
        Tier::Full => &[100, 200],
    };
    let mut res = Vec::new();
    let mut described = Vec::new();
    let mut checks = Vec::new();
    // Every scheme at the coarser resolution before the finer one, so that
    // a tier stopped part-way has compared the schemes at one of them.
    for &n in ns {
        for scheme in [&RECOMMENDED, &PAPER] {
            let case = runner.case("cavity", 1.0 / n as f64, scheme.sets)?;
            if n == ns[0] {
                described.push(format!("{}: {}", scheme.label, describe_scheme(&case)));
            }
            let label = format!("cavity-{}-{n}", scheme.slug);
            let Some((dir, summary)) = runner.run_or_record(&label, &case, &mut checks)? else {
                continue;
            };
            let lines = dir.join("lines");
            res.push(Resolution {
                scheme,
                n,
                u: last_profile(&lines.join("u_vertical.csv"), "u").context("cavity u profile")?,
                v: last_profile(&lines.join("v_horizontal.csv"), "v")
                    .context("cavity v profile")?,
                wall: summary.wall_seconds,
                steps: summary.steps,
            });
        }
    }
    in_report_order(&mut res);
    let mut rows = Vec::new();
    let mut previous: Option<(&str, f64, f64)> = None;
    for r in &res {
        let (umax, urms) = errors(&r.u, &ghia_u);
        let (vmax, vrms) = errors(&r.v, &ghia_v);
        rows.push(vec![
            r.scheme.label.to_string(),
            format!("{}²", r.n),
            fmt(umax),
            fmt(urms),
            fmt(vmax),
            fmt(vrms),
            r.steps.to_string(),
            format!("{:.0}", r.wall),
        ]);
        let name = format!("cavity {}², {} scheme", r.n, r.scheme.label);
        if r.n == ns[0] {
            // The sanity floor: closer to Ghia than no flow at all.
            checks.push(Check::at_most(
                format!("{name}: RMS error of u on x = 0.5, below a resting fluid's"),
                urms,
                resting_rms(&ghia_u),
                "a fluid at rest scores the RMS of Ghia's profile; the flow must beat that",
            ));
            checks.push(Check::at_most(
                format!("{name}: RMS error of v on y = 0.5, below a resting fluid's"),
                vrms,
                resting_rms(&ghia_v),
                "as for u",
            ));
        }
        for &(n, bound, why) in r.scheme.targets.iter().filter(|t| t.0 == r.n) {
            for (what, err) in [("u on x = 0.5", urms), ("v on y = 0.5", vrms)] {
                checks.push(Check::at_most(
                    format!(
                        "cavity {n}², {} scheme: RMS error of {what}",
                        r.scheme.label
                    ),
                    err,
                    bound,
                    why,
                ));
            }
        }
        if let Some((_, pu, pv)) = previous.filter(|p| p.0 == r.scheme.label) {
            checks.push(Check::at_most(
                format!("{name}: RMS error of u + v below the coarser run's"),
                urms + vrms,
                pu + pv,
                "convergence: refining must bring the profiles closer to Ghia",
            ));
        }
        previous = Some((r.scheme.label, urms, vrms));
    }
    let mut u_series = vec![Series::points("Ghia et al. 1982", ghia_u.clone())];
    let mut v_series = vec![Series::points("Ghia et al. 1982", ghia_v.clone())];
    for r in &res {
        let name = format!("{} {}²", r.scheme.label, r.n);
        u_series.push(Series::line(name.clone(), r.u.clone()));
        v_series.push(Series::line(name, r.v.clone()));
    }
    // u against y, drawn as (u, y) the way Ghia plots it.
    let flip = |s: Series| Series {
        points: s.points.iter().map(|&(y, u)| (u, y)).collect(),
        ..s
    };
    line_plot(
        &runner.out.join("cavity_u.svg"),
        &Axes {
            title: "Cavity Re = 1000: u on x = 0.5",
            x: "u / U",
            y: "y / L",
        },
        &u_series.into_iter().map(flip).collect::<Vec<_>>(),
    )?;
    line_plot(
        &runner.out.join("cavity_v.svg"),
        &Axes {
            title: "Cavity Re = 1000: v on y = 0.5",
            x: "x / L",
            y: "v / U",
        },
        &v_series,
    )?;
    let mut md = format!(
        "### Lid-driven cavity, Re = 1000 (paper Section 4.1)\n\n\
         `cases/cavity.ron` at t = 60 (L = 1, U = 1, ν = 0.001, c0 = 10, h = 1.33 dx, RK4, \
         Shepard filter every 20 steps) with two schemes. {}. \
         The last centreline profiles (`lines/*.csv`, Shepard-interpolated) against Ghia et al. (1982) \
         at their interior points. Errors in units of the lid speed.\n\n",
        described.join("; "),
    );
    md += &table(
        &[
            "scheme",
            "particles",
            "max err u",
            "RMS err u",
            "max err v",
            "RMS err v",
            "steps",
            "wall s",
        ],
        &rows,
    );
    md += "\n![u on x = 0.5](cavity_u.svg) ![v on y = 0.5](cavity_v.svg)\n\n";
    md += &super::report::checks_table(&checks);
    Ok(Section {
        markdown: md,
        checks,
    })
}

/// Each scheme's resolutions together, coarse to fine, the recommended
/// scheme's first: the order the convergence checks compare in.
fn in_report_order(res: &mut [Resolution]) {
    res.sort_by_key(|r| (r.scheme.slug != RECOMMENDED.slug, r.n));
}

/// The case's walls and shifting, in words for the report.
fn describe_scheme(case: &crate::case::Case) -> String {
    let walls = case
        .bodies
        .first()
        .map(|b| {
            let law = match b.force_law {
                sph_waves::bodies::force_law::ForceLaw::Pressure => {
                    "dummy wall particles carrying the fluid's pressure (Adami et al. 2012)"
                }
                _ => "Monaghan–Kajtar wall particles (Eq. 14)",
            };
            let rows = if b.layers == 1 { "row" } else { "rows" };
            format!("{} {rows} of {law}", b.layers)
        })
        .unwrap_or_default();
    let shifting = match case.fluid.shifting {
        Shifting::None => "no particle shifting".into(),
        Shifting::Lind {
            a,
            max_shift_over_dx: None,
        } => format!("Lind et al. (2012) shifting with A = {a}"),
        Shifting::Lind {
            a,
            max_shift_over_dx: Some(cap),
        } => format!("Lind et al. (2012) shifting with A = {a}, at most {cap} dx a step"),
    };
    format!("{walls}, {shifting}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_schemes_resolutions_are_reported_together() {
        let run = |scheme, n| Resolution {
            scheme,
            n,
            u: Vec::new(),
            v: Vec::new(),
            wall: 0.0,
            steps: 0,
        };
        // The order they run in: each resolution with both schemes.
        let mut res = vec![
            run(&RECOMMENDED, 25),
            run(&PAPER, 25),
            run(&RECOMMENDED, 50),
            run(&PAPER, 50),
        ];
        in_report_order(&mut res);
        let order: Vec<(&str, usize)> = res.iter().map(|r| (r.scheme.slug, r.n)).collect();
        assert_eq!(
            order,
            [
                ("recommended", 25),
                ("recommended", 50),
                ("paper", 25),
                ("paper", 50)
            ]
        );
    }

    #[test]
    fn ghia_tables_load_without_the_walls() {
        let u = ghia(GHIA_U, "y_table", "u_Re1000").unwrap();
        let v = ghia(GHIA_V, "x_table", "v_Re1000").unwrap();
        assert!(u.len() >= 15 && v.len() >= 15);
        assert!(u.iter().all(|p| p.0 > 0.0 && p.0 < 1.0));
        // Ghia's minimum u at Re 1000 is −0.38289 near y = 0.17.
        let umin = u.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert!((umin + 0.38289).abs() < 1e-5, "{umin}");
    }

    #[test]
    fn interpolation_and_errors_of_an_exact_profile_vanish() {
        let u = ghia(GHIA_U, "y_table", "u_Re1000").unwrap();
        let mut dense = vec![(0.0, 0.0)];
        dense.extend(u.iter().copied());
        dense.push((1.0, 1.0));
        let (max, rms) = errors(&dense, &u);
        assert!(max < 1e-12 && rms < 1e-12);
        // A resting fluid scores the reference's own RMS.
        let rms0 = resting_rms(&u);
        let direct = (u.iter().map(|p| p.1 * p.1).sum::<f64>() / u.len() as f64).sqrt();
        assert!((rms0 - direct).abs() < 1e-12 && rms0 > 0.3, "{rms0}");
    }
}
