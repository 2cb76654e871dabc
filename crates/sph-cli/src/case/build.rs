//! From a checked case to a solver and its bodies.

use super::{Case, Motion, Probe};
use glam::DVec2;
use sph_waves::bodies::fluid::kernels::GridBox;
use sph_waves::bodies::fluid::{Particles, Solver};
use sph_waves::bodies::force_law::pressure_wall_layers;
use sph_waves::bodies::scenes::hydrostatic_block;
use sph_waves::bodies::{Bodies, BodySpec, Dof, ForceLaw, Shape, Surface};
use sph_waves::flume::Flume;
use sph_waves::paddle::PistonPaddle;
use std::sync::Arc;

/// What a run needs: the fluid solver and the flume (walls, bodies, the
/// paddle, sponges) coupled to it.
#[derive(Debug)]
pub struct Built {
    /// The fluid.
    pub solver: Solver,
    /// Walls, bodies, paddle and sponges.
    pub flume: Flume,
}

/// The paddle's body name.
pub const PADDLE: &str = "paddle";

type Problem = (String, String);

fn positive(field: &str, v: f64) -> Result<(), Problem> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((
            field.into(),
            format!("must be a finite positive number, got {v}"),
        ))
    }
}

fn finite(field: &str, v: DVec2) -> Result<(), Problem> {
    if v.is_finite() {
        Ok(())
    } else {
        Err((field.into(), format!("must be finite, got {v}")))
    }
}

/// Checks everything serde cannot: ranges, geometry, references between
/// fields. Returns the first problem as (field path, message).
pub fn check(case: &Case) -> Result<(), Problem> {
    let plain = |c: char| c.is_ascii_alphanumeric() || "-_.".contains(c);
    if case.name.is_empty() || case.name.starts_with('.') || !case.name.chars().all(plain) {
        return Err((
            "name".into(),
            format!(
                "`{}` is not a plain name (letters, digits, `-`, `_` and `.`, not starting with \
                 `.`): it names the run's folder, runs/<name>",
                case.name
            ),
        ));
    }
    case.fluid
        .validate()
        .map_err(|(f, m)| (format!("fluid.{f}"), m))?;
    case.boundary
        .validate(case.fluid.h_over_dx)
        .map_err(|(f, m)| (format!("boundary.{f}"), m))?;
    let d = &case.domain;
    finite("domain.min", d.min)?;
    finite("domain.max", d.max)?;
    if !(d.max.x > d.min.x && d.max.y > d.min.y) {
        return Err((
            "domain.max".into(),
            format!("must exceed domain.min {} in x and y, got {}", d.min, d.max),
        ));
    }
    if case.fill.is_empty() {
        return Err(("fill".into(), "needs at least one region of water".into()));
    }
    for (k, f) in case.fill.iter().enumerate() {
        finite(&format!("fill[{k}].min"), f.min)?;
        finite(&format!("fill[{k}].max"), f.max)?;
        if !(f.max.x > f.min.x && f.max.y > f.min.y) {
            return Err((
                format!("fill[{k}].max"),
                format!("must exceed min {} in x and y, got {}", f.min, f.max),
            ));
        }
        if f.min.x < d.min.x || f.min.y < d.min.y || f.max.x > d.max.x || f.max.y > d.max.y {
            return Err((
                format!("fill[{k}]"),
                format!(
                    "the water [{}, {}] lies partly outside the domain [{}, {}]",
                    f.min, f.max, d.min, d.max
                ),
            ));
        }
    }
    let mut names = std::collections::HashSet::new();
    for (k, b) in case.bodies.iter().enumerate() {
        let at = |f: &str| format!("bodies[{k}].{f}");
        if !names.insert(b.name.as_str()) {
            return Err((at("name"), format!("`{}` is used by two bodies", b.name)));
        }
        b.shape.validate().map_err(|m| (at("shape"), m))?;
        b.force_law.validate().map_err(|m| (at("force_law"), m))?;
        let moving = matches!(b.motion, Motion::Heave | Motion::Roll | Motion::Free);
        if moving {
            positive(&at("mass"), b.mass)?;
        }
        if matches!(b.motion, Motion::Roll | Motion::Free) {
            positive(&at("inertia"), b.inertia)?;
        }
        if let Motion::Sinusoidal(m) = b.motion {
            positive(&at("motion.period"), m.period)?;
        }
        b.restoring.validate().map_err(|m| (at("restoring"), m))?;
        if !moving && !b.restoring.is_empty() {
            return Err((
                at("restoring"),
                "springs and dampers need a body that moves with the fluid (Heave, Roll or Free)"
                    .into(),
            ));
        }
        if let Some(alpha) = b.alpha {
            positive(&at("alpha"), alpha)?;
        }
        if b.layers == 0 {
            return Err((at("layers"), "must be at least 1".into()));
        }
        if b.force_law == ForceLaw::Pressure {
            let needed = pressure_wall_layers(case.fluid.h_over_dx);
            if b.layers < needed {
                return Err((
                    at("layers"),
                    format!(
                        "the Pressure force law needs at least {needed} rows of wall particles \
                         to fill the kernel's support (2h = {:.2} dx), got {}",
                        2.0 * case.fluid.h_over_dx,
                        b.layers
                    ),
                ));
            }
        }
        if b.layers > 1 && b.surface == Surface::OnOutline {
            return Err((
                at("layers"),
                "more than one row needs `surface` to say where the solid is \
                 (SolidInside, SolidOutside, SolidLeft or SolidRight)"
                    .into(),
            ));
        }
        let (outline, _) = b.shape.outline();
        if outline
            .iter()
            .any(|p| p.x < d.min.x || p.y < d.min.y || p.x > d.max.x || p.y > d.max.y)
        {
            return Err((
                at("shape"),
                format!(
                    "`{}` reaches outside the domain [{}, {}]",
                    b.name, d.min, d.max
                ),
            ));
        }
    }
    check_overlaps(case)?;
    let has_body = |name: &str| {
        case.bodies.iter().any(|b| b.name == name) || (name == PADDLE && case.paddle.is_some())
    };
    for (k, p) in case.probes.iter().enumerate() {
        match p {
            Probe::Body { body } if !has_body(body) => {
                return Err((
                    format!("probes[{k}].body"),
                    format!("no body named `{body}`"),
                ));
            }
            Probe::Pressure {
                body: Some(body), ..
            } if !has_body(body) => {
                return Err((
                    format!("probes[{k}].body"),
                    format!("no body named `{body}`"),
                ));
            }
            Probe::Pressure { point, .. } => finite(&format!("probes[{k}].point"), *point)?,
            Probe::Line(l) if l.points < 2 => {
                return Err((
                    format!("probes[{k}].points"),
                    format!("a line needs at least 2 points, got {}", l.points),
                ));
            }
            Probe::Line(l) if l.name.is_empty() || l.name.contains(['/', '\\']) => {
                return Err((
                    format!("probes[{k}].name"),
                    format!("`{}` is not usable as a file name", l.name),
                ));
            }
            Probe::Line(l) => {
                finite(&format!("probes[{k}].from"), l.from)?;
                finite(&format!("probes[{k}].to"), l.to)?;
            }
            Probe::Surface(g) if !(g.x > d.min.x && g.x < d.max.x) => {
                return Err((
                    format!("probes[{k}].x"),
                    format!("{} lies outside the domain", g.x),
                ));
            }
            _ => {}
        }
    }
    for (k, s) in case.sponges.iter().enumerate() {
        s.validate()
            .map_err(|(f, m)| (format!("sponges[{k}].{f}"), m))?;
    }
    if let Some(p) = &case.paddle {
        if p.top.partial_cmp(&p.bottom) != Some(std::cmp::Ordering::Greater) || !p.x.is_finite() {
            return Err((
                "paddle.top".into(),
                format!("must exceed paddle.bottom {}, got {}", p.bottom, p.top),
            ));
        }
        if PistonPaddle::new(p.stroke, p.ramp_periods, case.fluid.gravity.length()).is_none() {
            return Err((
                "paddle.stroke".into(),
                "needs positive height, period and depth and a positive gain (or stroke and period)".into(),
            ));
        }
        if case.bodies.iter().any(|b| b.name == PADDLE) {
            return Err((
                "paddle".into(),
                format!("a body is already named `{PADDLE}`"),
            ));
        }
    }
    positive("time.end", case.time.end)?;
    positive("time.output_interval", case.time.output_interval)?;
    if let Some(p) = case.time.probe_interval {
        positive("time.probe_interval", p)?;
    }
    Ok(())
}

/// A moving body must start clear of every fixed wall: none of its outline's
/// boundary points may lie within one fluid spacing of a wall's.
fn check_overlaps(case: &Case) -> Result<(), Problem> {
    let dx = case.fluid.dx;
    let walls: Vec<(usize, Vec<DVec2>)> = case
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| matches!(b.motion, Motion::Fixed | Motion::Sliding { .. }))
        .map(|(k, b)| (k, b.shape.boundary_points(dx)))
        .collect();
    for (k, b) in case
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| !matches!(b.motion, Motion::Fixed | Motion::Sliding { .. }))
    {
        let points = b.shape.boundary_points(dx);
        for (w, wall_points) in &walls {
            let touching = points
                .iter()
                .any(|p| wall_points.iter().any(|q| (*p - *q).length() < dx));
            let inside = wall_points.iter().any(|q| b.shape.contains(*q));
            if touching || inside {
                return Err((
                    format!("bodies[{k}].shape"),
                    format!(
                        "`{}` overlaps the fixed wall `{}`; move it at least dx = {dx} m clear",
                        b.name, case.bodies[*w].name
                    ),
                ));
            }
        }
    }
    // Moving bodies among themselves.
    let moving: Vec<(usize, Vec<DVec2>)> = case
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| !matches!(b.motion, Motion::Fixed | Motion::Sliding { .. }))
        .map(|(k, b)| (k, b.shape.boundary_points(dx)))
        .collect();
    for (i, (a, pa)) in moving.iter().enumerate() {
        for (b, pb) in &moving[i + 1..] {
            let touching = pa
                .iter()
                .any(|p| pb.iter().any(|q| (*p - *q).length() < dx));
            let inside = pb.iter().any(|q| case.bodies[*a].shape.contains(*q))
                || pa.iter().any(|q| case.bodies[*b].shape.contains(*q));
            if touching || inside {
                return Err((
                    format!("bodies[{b}].shape"),
                    format!(
                        "`{}` overlaps `{}`; move them at least dx = {dx} m apart",
                        case.bodies[*b].name, case.bodies[*a].name
                    ),
                ));
            }
        }
    }
    // A one-sided wall through a fill would put water on its solid side.
    for b in &case.bodies {
        if !matches!(b.surface, Surface::SolidLeft | Surface::SolidRight) {
            continue;
        }
        for (j, f) in case.fill.iter().enumerate() {
            let (lo, hi) = (f.min + DVec2::splat(dx), f.max - DVec2::splat(dx));
            let crossing = b
                .shape
                .boundary_points(dx)
                .into_iter()
                .find(|p| p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y);
            if let Some(p) = crossing {
                return Err((
                    format!("fill[{j}]"),
                    format!(
                        "the fill {}–{} crosses the wall `{}` (at {p}), so water would start on its \
                         solid side; end the fill at the wall",
                        f.min, f.max, b.name
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Generates the particles and builds the solver and bodies.
pub fn build(case: &Case) -> anyhow::Result<Built> {
    let g = case.fluid.gravity.length();
    // Water is left out of closed outlines that are solid inside (bodies),
    // not out of containers.
    let solid: Vec<&Shape> = case
        .bodies
        .iter()
        .filter(|b| b.surface != Surface::SolidOutside)
        .map(|b| &b.shape)
        .filter(|s| s.area_centroid().is_some())
        .collect();
    let mut fluid = Particles::default();
    for f in &case.fill {
        let block = hydrostatic_block(&case.fluid, f.min, f.max, g);
        for k in 0..block.len() {
            if solid.iter().any(|s| s.contains(block.pos[k])) {
                continue;
            }
            fluid.pos.push(block.pos[k]);
            fluid.vel.push(block.vel[k]);
            fluid.rho.push(block.rho[k]);
            fluid.mass.push(block.mass[k]);
        }
    }
    fluid.id = (0..fluid.pos.len() as u32).collect();
    anyhow::ensure!(
        !fluid.pos.is_empty(),
        "no fluid particles: at dx = {} m the fill regions {} hold none (outside the bodies); \
         use a smaller dx",
        case.fluid.dx,
        case.fill
            .iter()
            .map(|f| format!("{}–{}", f.min, f.max))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut specs: Vec<BodySpec> = case
        .bodies
        .iter()
        .map(|b| BodySpec {
            name: b.name.clone(),
            shape: b.shape.clone(),
            dof: match b.motion {
                Motion::Fixed => Dof::Fixed,
                Motion::Sliding { velocity } => Dof::Sliding(velocity),
                Motion::Sinusoidal(m) => Dof::Prescribed(Arc::new(m)),
                Motion::Heave => Dof::Heave,
                Motion::Roll => Dof::Roll,
                Motion::Free => Dof::Free,
            },
            force_law: b.force_law,
            mass: b.mass,
            inertia: b.inertia,
            cog: b.cog,
            velocity: b.velocity,
            omega: b.omega,
            surface: b.surface,
            alpha: b.alpha,
            layers: b.layers,
            restoring: b.restoring,
        })
        .collect();
    if let Some(p) = &case.paddle {
        let motion = PistonPaddle::new(p.stroke, p.ramp_periods, g)
            .ok_or_else(|| anyhow::anyhow!("paddle: bad stroke"))?;
        specs.push(BodySpec {
            dof: Dof::Prescribed(Arc::new(motion)),
            // Going up the face, the paddle is on the left and the water on the right.
            surface: Surface::SolidLeft,
            // Dummy particles must fill the kernel's support behind the face.
            layers: if p.force_law == ForceLaw::Pressure {
                pressure_wall_layers(case.fluid.h_over_dx)
            } else {
                1
            },
            ..BodySpec::wall(
                PADDLE,
                Shape::Polyline {
                    points: vec![DVec2::new(p.x, p.bottom), DVec2::new(p.x, p.top)],
                },
                p.force_law,
            )
        });
    }
    let bodies = Bodies::new(case.boundary, &case.fluid, specs)?;
    let flume = Flume::new(bodies, case.sponges.clone(), case.fluid.dx);
    let d = case.domain;
    let bbox = GridBox::new(d.min, d.max).with_periodic(d.periodic_x, d.periodic_y);
    let solver = Solver::new(case.fluid.clone(), bbox, fluid)?;
    Ok(Built { solver, flume })
}

#[cfg(test)]
mod overlap_tests {
    use super::*;

    fn barge() -> Case {
        let path = crate::case::find_case("barge", &crate::cases_dir()).unwrap();
        crate::case::load_case_file(&path).unwrap().0
    }

    /// Two floating hulls that overlap, or that come within dx of each
    /// other, are refused; a second hull well clear is accepted.
    #[test]
    fn moving_bodies_may_not_overlap() {
        let mut c = barge();
        let hull = c.bodies[1].clone();
        let shifted = |dx: f64| {
            let mut h = hull.clone();
            h.name = "second".into();
            if let Shape::Box { min, max } = h.shape {
                h.shape = Shape::Box {
                    min: min + DVec2::new(dx, 0.0),
                    max: max + DVec2::new(dx, 0.0),
                };
            }
            h.cog = h.cog.map(|g| g + DVec2::new(dx, 0.0));
            h
        };
        c.bodies.push(shifted(0.1));
        let (field, msg) = check(&c).unwrap_err();
        assert_eq!(field, "bodies[2].shape");
        assert!(msg.contains("overlaps `barge`"), "{msg}");
        c.bodies[2] = shifted(0.305);
        assert!(check(&c).unwrap_err().1.contains("at least dx"));
        c.bodies[2] = shifted(1.0);
        check(&c).unwrap();
    }
}
