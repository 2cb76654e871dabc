//! Still-water hydrostatics and free decay of the paper's floating bodies
//! (Sections 4.3–4.4), with the modified and the unmodified force side by
//! side.
//!
//! Each body of `cases/barge.ron`, `breakwater-a.ron` and `breakwater-b.ron`
//! is put alone in a still tank with sponges at both ends, given a small
//! kick (a heave velocity or a roll rate) and left to ring down. Two things
//! have known answers:
//!
//! - **It floats at its draught.** A heaving body's mean keel depth below
//!   the measured still level, once the motion has died away, must be the
//!   design draught; for the roll-only barge (heave held) the mean vertical
//!   fluid force must be its weight. The issue asks for 2%.
//! - **Its natural period** against the hydrostatic estimate without added
//!   inertia, `2π √(m/(ρ g B))` in heave and `2π √(I/(m g GM))` in roll with
//!   `GM = KB + BM − KG`. Added mass (inertia) can only lengthen the period;
//!   the ratio gives it: `m_a/m = (T/T0)² − 1`.

use super::decay::{DampedFit, fit_damped, tail_mean};
use super::plot::{Series, motion_plot, motion_points};
use super::report::{Check, checks_table, fmt, table};
use super::{Runner, Section, Tier, column, read_csv};
use crate::case::{BodyCase, Case, Domain, Fill, Motion, Probe, SurfaceGauge, TimeCase};
use anyhow::{Context, Result};
use glam::DVec2;
use sph_waves::bodies::force_law::pressure_wall_layers;
use sph_waves::bodies::{ForceLaw, Shape, Surface};
use sph_waves::dispersion::wavenumber;
use sph_waves::sponge::{Side, SpongeLayer, SpongeModel};
use std::f64::consts::PI;

const RHO: f64 = 1000.0;
const G: f64 = 9.81;

/// A floating body of the paper with its section and mass properties.
struct Floater {
    /// The bundled case and the body's name in it.
    case: &'static str,
    body: &'static str,
    /// Rolls (about its centre of gravity) or heaves.
    roll: bool,
    /// Tank depth, m.
    depth: f64,
    /// Beam `B` and design draught `D`, m.
    beam: f64,
    draft: f64,
    /// Mass, kg/m; roll inertia about G, kg m²/m; KG, m.
    mass: f64,
    inertia: f64,
    kg: f64,
    /// Particle spacing for the quick and the full tier, m.
    dx: (f64, f64),
}

/// The paper's three bodies and the round-bilge hull, as their case files
/// document them.
const FLOATERS: [Floater; 4] = [
    Floater {
        case: "barge",
        body: "barge",
        roll: true,
        // The flume is 0.9 m deep; the barge's roll waves (≈ 0.6 s, 0.55 m
        // long) feel no bottom below about 0.3 m, so 0.5 m does.
        depth: 0.5,
        beam: 0.3,
        draft: 0.05,
        mass: 15.0,
        inertia: 0.125,
        kg: 0.05,
        // 0.02 m would give the draught only 2.5 spacings, too few to roll.
        dx: (0.0125, 0.01),
    },
    Floater {
        case: "breakwater-a",
        body: "breakwater",
        roll: false,
        depth: 0.3,
        beam: 0.15,
        draft: 0.1,
        mass: 15.0,
        inertia: 0.0,
        kg: 0.0,
        dx: (0.01, 0.006),
    },
    Floater {
        case: "breakwater-b",
        body: "breakwater",
        roll: false,
        depth: 0.3,
        beam: 0.3,
        draft: 0.084,
        mass: 25.2,
        inertia: 0.0,
        kg: 0.0,
        dx: (0.01, 0.006),
    },
    // Free in sway, heave and roll, kicked in heave: the body no parameter
    // was chosen on (docs/bodies.md). Its bilges make the section
    // B T − 2 r² (1 − π/4) = 0.029614 m²; the dry heave period uses B.
    Floater {
        case: "round-bilge",
        body: "hull",
        roll: false,
        depth: 0.5,
        beam: 0.3,
        draft: 0.1,
        mass: 29.614,
        inertia: 0.3265,
        kg: 0.06,
        dx: (0.0125, 0.01),
    },
];

/// The force laws every body is run with: the paper's two, the relative
/// form of Eq. 17, and dummy particles with the fluid's pressure. The
/// consistent-acceleration variants have the same steady states as the
/// lagged ones (docs/bodies.md), so statics do not tell them apart.
pub(crate) fn laws() -> [(&'static str, ForceLaw); 4] {
    [
        ("modified-as-printed", ForceLaw::modified(1.1)),
        ("modified-relative", ForceLaw::modified_relative(1.1)),
        ("unmodified", ForceLaw::Unmodified),
        ("pressure", ForceLaw::Pressure),
    ]
}

/// `body` with `force_law`: the rows that law needs (the case's for
/// `Pressure`, at least [`pressure_wall_layers`]; the paper's one for the
/// repulsive laws) and, for a repulsive law, `α` from the rule of
/// docs/bodies.md unless the case sets it.
pub(crate) fn with_law(body: BodyCase, force_law: ForceLaw, h_over_dx: f64) -> BodyCase {
    let layers = match force_law {
        ForceLaw::Pressure => body.layers.max(pressure_wall_layers(h_over_dx)),
        _ => 1,
    };
    BodyCase {
        force_law,
        layers,
        ..body
    }
}

impl Floater {
    /// `GM = KB + BM − KG` of a rectangular section, `KB = D/2`, `BM = B²/(12 D)`.
    fn metacentric_height(&self) -> f64 {
        0.5 * self.draft + self.beam * self.beam / (12.0 * self.draft) - self.kg
    }

    /// The natural period without added inertia, s.
    fn dry_period(&self) -> f64 {
        if self.roll {
            2.0 * PI * (self.inertia / (self.mass * G * self.metacentric_height())).sqrt()
        } else {
            2.0 * PI * (self.mass / (RHO * G * self.beam)).sqrt()
        }
    }

    /// The length of a wave of the body's own period (lengthened by a guessed
    /// 20% of added inertia), which the tank's sponges are tuned for.
    fn radiated_wavelength(&self) -> f64 {
        let omega = 2.0 * PI / (1.2 * self.dry_period());
        wavenumber(omega, self.depth, G).map_or(1.0, |k| 2.0 * PI / k)
    }
}

fn mode(f: &Floater) -> &'static str {
    if f.roll { "roll" } else { "heave" }
}

/// The body of `floater`'s case alone in a still tank, kicked, with the
/// force law `force_law`. Its keel is at `depth − draft`.
fn tank(floater: &Floater, mut case: Case, force_law: ForceLaw) -> Result<Case> {
    let body = case
        .bodies
        .iter()
        .find(|b| b.name == floater.body)
        .cloned()
        .with_context(|| format!("{}: no body `{}`", floater.case, floater.body))?;
    let (min, max) = match body.shape {
        Shape::Box { min, max } | Shape::RoundBilge { min, max, .. } => (min, max),
        _ => anyhow::bail!(
            "{}: body `{}` is not a box or a round-bilge hull",
            floater.case,
            floater.body
        ),
    };
    let (x_c, d) = (0.5 * (min.x + max.x), floater.depth);
    let keel = d - floater.draft;
    let lift = keel - min.y;
    let sponge = floater.radiated_wavelength();
    let gap = 0.3;
    let half = 0.5 * floater.beam + gap + sponge;
    let (left, right, top) = (x_c - half, x_c + half, d + 0.25);
    let lifted = DVec2::new(0.0, lift);
    let shape = match body.shape {
        Shape::RoundBilge { bilge_radius, .. } => Shape::RoundBilge {
            min: min + lifted,
            max: max + lifted,
            bilge_radius,
        },
        _ => Shape::Box {
            min: min + lifted,
            max: max + lifted,
        },
    };
    // The tank's walls as the case's floor (the first body): the flume's
    // `Pressure` rows, or the paper's repulsive line.
    let floor = case.bodies.first().cloned();
    let (wall_law, wall_layers) =
        floor.map_or((ForceLaw::Unmodified, 1), |f| (f.force_law, f.layers));
    let mut body = with_law(
        BodyCase {
            shape,
            cog: body.cog.map(|c| c + lifted),
            ..body
        },
        force_law,
        case.fluid.h_over_dx,
    );
    // A kick worth a tenth of the draught in heave, or 2° in roll.
    let omega_n = 2.0 * PI / floater.dry_period();
    if floater.roll {
        body.omega = 2f64.to_radians() * omega_n;
    } else {
        body.velocity = DVec2::new(0.0, -0.1 * floater.draft * omega_n);
    }
    case.name = format!("{}-decay", floater.case);
    case.description = format!("{} alone in still water, free decay", floater.body);
    case.domain = Domain {
        min: DVec2::new(left - 0.1, -0.05),
        max: DVec2::new(right + 0.1, top + 0.1),
        ..case.domain
    };
    case.fill = vec![Fill {
        min: DVec2::new(left, 0.0),
        max: DVec2::new(right, d),
    }];
    case.bodies = vec![
        BodyCase {
            name: "tank".into(),
            // Down the left wall, along the floor, up the right wall.
            shape: Shape::Polyline {
                points: vec![
                    DVec2::new(left, top),
                    DVec2::new(left, 0.0),
                    DVec2::new(right, 0.0),
                    DVec2::new(right, top),
                ],
            },
            motion: Motion::Fixed,
            force_law: wall_law,
            mass: 0.0,
            inertia: 0.0,
            cog: None,
            velocity: DVec2::ZERO,
            omega: 0.0,
            surface: Surface::SolidRight,
            alpha: None,
            layers: wall_layers,
            restoring: Default::default(),
        },
        body,
    ];
    case.paddle = None;
    // The paper's sponge (Eq. 19–21 with r = 10, applied every step) at both
    // ends of the tank, as docs/validation.md's decay figures were made;
    // the case's own sponge is tuned for its incident waves.
    let template = case
        .sponges
        .first()
        .copied()
        .with_context(|| format!("{}: no sponge to copy", floater.case))?;
    let layer = |side, end| SpongeLayer {
        side,
        end,
        width: sponge,
        wavelength: sponge,
        r: None,
        b: None,
        model: SpongeModel::PerStep,
        ..template
    };
    case.sponges = vec![layer(Side::Left, left), layer(Side::Right, right)];
    case.probes = vec![
        Probe::Body {
            body: floater.body.into(),
        },
        Probe::Surface(SurfaceGauge {
            name: "level".into(),
            x: x_c - 0.5 * floater.beam - 0.5 * gap,
        }),
    ];
    case.time = TimeCase {
        end: 8.0 * floater.dry_period(),
        output_interval: 0.5,
        probe_interval: Some(0.005),
    };
    Ok(case)
}

/// One run's figures.
struct Figures {
    label: String,
    law: &'static str,
    dx: f64,
    /// Heave: draught below the measured still level over the design
    /// draught. Roll (heave held): vertical fluid force over `ρ g B` times
    /// the depth of the keel below the measured still level.
    floats: f64,
    /// The fitted free oscillation.
    fit: Option<DampedFit>,
    /// `roll` or `heave`, and the dry period, s.
    mode: &'static str,
    t0: f64,
}

/// A run's still-water ratio, fitted oscillation, and its motion for the
/// plot: heave in mm from the start, or roll in degrees.
type Analysis = (f64, Option<DampedFit>, Vec<(f64, f64)>);

fn analyse(floater: &Floater, dir: &std::path::Path) -> Result<Analysis> {
    let (h, rows) = read_csv(&dir.join("probes.csv"))?;
    let t = column(&h, &rows, "t")?;
    let b = floater.body;
    let t0 = floater.dry_period();
    let window = 1.5 * t0;
    let still = tail_mean(&t, &column(&h, &rows, "level")?, window);
    // Where `tank` put the keel.
    let keel0 = floater.depth - floater.draft;
    // The ring-down is fitted over its first four dry periods.
    let early = t.partition_point(|&tk| tk <= 4.0 * t0);
    let omega0 = 2.0 * PI / t0;
    if floater.roll {
        let angle = column(&h, &rows, &format!("{b}.angle"))?;
        let fy = column(&h, &rows, &format!("{b}.fy"))?;
        let buoyancy = RHO * G * floater.beam * (still - keel0);
        let fit = fit_damped(&t[..early], &angle[..early], omega0);
        let motion = motion_points(&t, &angle, true);
        Ok((tail_mean(&t, &fy, window) / buoyancy, fit, motion))
    } else {
        let y = column(&h, &rows, &format!("{b}.y"))?;
        // The keel moves with the centre of gravity.
        let keel = keel0 + tail_mean(&t, &y, window) - y[0];
        let fit = fit_damped(&t[..early], &y[..early], omega0);
        let motion = motion_points(&t, &y, false);
        Ok(((still - keel) / floater.draft, fit, motion))
    }
}

/// Runs every body with every force law and compares.
pub fn suite(runner: &Runner, tier: Tier) -> Result<Section> {
    let mut results = Vec::new();
    let mut checks = Vec::new();
    let mut plots = String::new();
    for f in FLOATERS.iter().filter(|f| runner.includes(f.case)) {
        let mut series = Vec::new();
        let dx = match tier {
            Tier::Quick => f.dx.0,
            Tier::Full => f.dx.1,
        };
        for (law, force_law) in laws().into_iter().filter(|(l, _)| runner.includes_law(l)) {
            let case = tank(f, runner.case(f.case, dx, &[])?, force_law)?;
            crate::case::build::check(&case)
                .map_err(|(field, msg)| anyhow::anyhow!("{}: field `{field}`: {msg}", f.case))?;
            // The spacing in use, which `--set fluid.dx=…` may have changed.
            let dx = case.fluid.dx;
            let label = format!("{}-decay-{law}-{dx}", f.case);
            let Some((dir, _)) = runner.run_or_record(&label, &case, &mut checks)? else {
                continue;
            };
            let (floats, fit, motion) = analyse(f, &dir)?;
            series.push(Series::line(law, motion));
            let what = if f.roll {
                "fluid force / buoyancy at the still level"
            } else {
                "draught / design draught"
            };
            checks.push(Check::within(
                format!("{} ({law}): {what}", f.case),
                floats,
                (0.99, 1.01),
                "issue 40's 1%: a body at rest floats at its design draught",
            ));
            checks.push(Check::within(
                format!("{} ({law}): natural period / dry estimate", f.case),
                fit.map_or(f64::NAN, |x| x.natural_period()) / f.dry_period(),
                (0.98, f64::INFINITY),
                "added inertia only lengthens the period; 2% for the fit",
            ));
            results.push(Figures {
                label: f.case.to_string(),
                law,
                dx,
                floats,
                fit,
                mode: mode(f),
                t0: f.dry_period(),
            });
        }
        let file = format!("floating_{}.svg", f.case);
        let title = format!("{}: free {} in still water", f.case, mode(f));
        motion_plot(&runner.out.join(&file), &title, f.roll, &series)?;
        plots += &format!("![{title}]({file}) ");
    }
    let rows: Vec<Vec<String>> = results
        .iter()
        .map(|r| {
            let t0 = r.t0;
            let tn = r.fit.map_or(f64::NAN, |x| x.natural_period());
            vec![
                r.label.clone(),
                r.mode.into(),
                r.law.into(),
                format!("{}", r.dx),
                fmt(r.floats),
                fmt(tn),
                fmt(r.fit.map_or(f64::NAN, |x| x.damping_ratio())),
                fmt(t0),
                fmt(tn / t0),
                fmt((tn / t0).powi(2) - 1.0),
            ]
        })
        .collect();
    let mut md = String::from(
        "### Floating bodies in still water (paper Sections 4.3–4.4)\n\n\
         Each body of `cases/barge.ron`, `breakwater-a.ron`, `breakwater-b.ron` and \
         `round-bilge.ron` alone in a still tank with sponges at both ends, in the case's \
         scheme and with the case floor's walls, kicked (a heave velocity worth 10% of the draught, \
         or a 2° roll) and left to ring down for 8 dry periods. *Floats*: in heave, the mean keel \
         depth below the measured still level over the last 1.5 periods, over the design \
         draught; for the barge, whose heave is held, the mean vertical fluid force over \
         ρgB × (still level − keel). *T*, *ζ*: the undamped natural period 2π/√(ω_d² + σ²) and \
         damping ratio of the least-squares damped oscillation over the first 4 dry periods. \
         *T0*: the hydrostatic estimate without added inertia, 2π√(m/(ρgB)) in heave, \
         2π√(I/(m g GM)) in roll with GM = KB + BM − KG. *m_a/m* = (T/T0)² − 1, the added mass \
         (inertia) the period implies. The experiments (Jung 2004, Tolba 1998) are not available \
         to us; these are the checks that have known answers.\n\n",
    );
    md += &table(
        &[
            "case",
            "mode",
            "force law",
            "dx (m)",
            "floats (ratio)",
            "T (s)",
            "ζ",
            "T0 (s)",
            "T/T0",
            "m_a/m",
        ],
        &rows,
    );
    md += "\n";
    md += plots.trim_end();
    md += "\n\n";
    md += &checks_table(&checks);
    Ok(Section {
        markdown: md,
        checks,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn dry_periods_match_the_case_files() {
        // The case headers: barge GM 0.125 m, roll 0.52 s; breakwaters
        // 0.63 s and 0.58 s in heave.
        assert_relative_eq!(FLOATERS[0].metacentric_height(), 0.125, epsilon = 1e-12);
        assert!((FLOATERS[0].dry_period() - 0.52).abs() < 0.005);
        assert!((FLOATERS[1].dry_period() - 0.63).abs() < 0.005);
        assert!((FLOATERS[2].dry_period() - 0.58).abs() < 0.005);
        assert!((FLOATERS[3].dry_period() - 0.63).abs() < 0.005);
    }

    #[test]
    fn the_tank_holds_the_body_at_its_draught() {
        let dir = crate::cases_dir();
        for f in &FLOATERS {
            let path = crate::case::find_case(f.case, &dir).unwrap();
            let (c, _) = crate::case::load_case_file(&path).unwrap();
            let t = tank(f, c, ForceLaw::Unmodified).unwrap();
            crate::case::build::check(&t).unwrap();
            let body = t.bodies.iter().find(|b| b.name == f.body).unwrap();
            let (Shape::Box { min, .. } | Shape::RoundBilge { min, .. }) = body.shape else {
                panic!("not a box")
            };
            assert_eq!(body.layers, 1, "the paper's single row for a repulsive law");
            assert_relative_eq!(body.mass, f.mass, epsilon = 1e-12);
            assert_relative_eq!(t.fill[0].max.y - min.y, f.draft, epsilon = 1e-12);
            // `analyse` reads the keel from here.
            assert_relative_eq!(min.y, f.depth - f.draft, epsilon = 1e-12);
            assert_eq!(body.force_law, ForceLaw::Unmodified);
            assert!(t.paddle.is_none());
            assert_eq!(t.sponges.len(), 2);
        }
    }
}
