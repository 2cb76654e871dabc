//! A hull floating in a tank of still water, started at its design draught:
//! the hydrostatic check of every force law (docs/bodies.md, "Floating at
//! the design draught"), shared by the tests and the validation examples.

use crate::force_law::pressure_wall_layers;
use crate::gauge::pressure_at;
use crate::scenes::{SceneError, hydrostatic_block};
use crate::{Bodies, BodySpec, BoundarySettings, Dof, ForceLaw, Shape, Surface};
use glam::DVec2;
use sph_fluid::kernels::{CubicSpline, GridBox, KernelKind, WendlandC2};
use sph_fluid::{DensityFilter, FluidSettings, Solver};

/// Which numerical scheme the water and walls use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// The paper's: cubic spline at `h = 1.33 dx`, Shepard filter every 20
    /// steps (Eq. 7–8), repulsive tank walls (Eq. 14).
    Paper,
    /// The wave flume's (`cases/flume.ron`): Wendland C2 at `h = 2 dx`, the
    /// hydrostatic Shepard filter every 20 steps, and `Pressure` walls.
    Flume,
}

impl Scheme {
    /// The fluid's settings at spacing `dx` and sound speed `c0`.
    pub fn fluid(self, dx: f64, c0: f64) -> FluidSettings {
        let paper = FluidSettings {
            dx,
            c0,
            ..FluidSettings::default()
        };
        match self {
            Scheme::Paper => paper,
            Scheme::Flume => FluidSettings {
                kernel: KernelKind::WendlandC2,
                h_over_dx: 2.0,
                density_filter: DensityFilter::HydrostaticShepard { every: 20 },
                ..paper
            },
        }
    }

    /// The tank walls' force law.
    fn walls(self) -> ForceLaw {
        match self {
            Scheme::Paper => ForceLaw::Unmodified,
            Scheme::Flume => ForceLaw::Pressure,
        }
    }
}

/// A round-bilge (or, with radius 0, rectangular) hull free in the given
/// degrees of freedom, in a tank `1 m + B` wide of water `depth` deep.
#[derive(Debug, Clone)]
pub struct StillFloat {
    /// Fluid spacing, m.
    pub dx: f64,
    /// Beam `B`, m.
    pub beam: f64,
    /// Hull height, keel to deck, m.
    pub height: f64,
    /// Bilge radius, m (0: a box).
    pub bilge_radius: f64,
    /// Design draught `T`, m: the mass is the water displaced at `T`.
    pub draught: f64,
    /// Height of the centre of gravity above the keel, m.
    pub kg: f64,
    /// Roll gyradius, m (for `Roll` and `Free`).
    pub gyradius: f64,
    /// Water depth, m.
    pub depth: f64,
    /// Degrees of freedom of the hull.
    pub dof: Dof,
    /// The hull's force law.
    pub law: ForceLaw,
    /// The hull's `α` (Eq. 14); `None` leaves it to [`Bodies::new`].
    pub alpha: Option<f64>,
    /// Scheme of the water and walls.
    pub scheme: Scheme,
    /// Numerical sound speed, m/s.
    pub c0: f64,
    /// Viscous term (the test damps the settling with artificial viscosity).
    pub viscosity: sph_fluid::Viscosity,
}

/// What a still-water float run measured, every 20 steps after `settle`.
#[derive(Debug, Clone, Default)]
pub struct StillFloatResult {
    /// `(t, draught)`: the mean far-field level less the keel's height.
    pub draught: Vec<(f64, f64)>,
    /// `(t, p)`: the pressure gauge at the middle of the keel, riding with
    /// the hull ([`pressure_at`], the paper's `P_s`).
    pub keel_pressure: Vec<(f64, f64)>,
    /// `(t, heel)`, rad.
    pub heel: Vec<(f64, f64)>,
    /// The hull's mass per metre, kg/m.
    pub mass: f64,
}

/// Mean and standard deviation of the second entries.
pub fn mean_std(series: &[(f64, f64)]) -> (f64, f64) {
    let n = series.len().max(1) as f64;
    let mean = series.iter().map(|s| s.1).sum::<f64>() / n;
    let var = series.iter().map(|s| (s.1 - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}

impl StillFloat {
    /// The hull's outline at its design draught in a tank of width `width`.
    fn hull(&self, width: f64) -> Shape {
        let keel = self.depth - self.draught;
        let x0 = 0.5 * (width - self.beam);
        Shape::RoundBilge {
            min: DVec2::new(x0, keel),
            max: DVec2::new(x0 + self.beam, keel + self.height),
            bilge_radius: self.bilge_radius,
        }
    }

    /// The area of the hull's section below the design waterline.
    pub fn displaced_area(&self) -> f64 {
        let r = self.bilge_radius;
        self.beam * self.draught - 2.0 * r * r * (1.0 - std::f64::consts::FRAC_PI_4)
    }

    /// Runs to `t_end`, recording from `settle` on.
    pub fn run(&self, t_end: f64, settle: f64) -> Result<StillFloatResult, SceneError> {
        let g = 9.81;
        let dx = self.dx;
        let width = (1.0 + self.beam).max(3.0 * self.beam);
        let settings = FluidSettings {
            viscosity: self.viscosity,
            ..self.scheme.fluid(dx, self.c0)
        };
        let hull = self.hull(width);
        let mut particles =
            hydrostatic_block(&settings, DVec2::ZERO, DVec2::new(width, self.depth), g);
        retain(&mut particles, |p| !hull.contains(p));
        let rho0 = settings.rho0;
        let mass = rho0 * self.displaced_area();
        let keel = self.depth - self.draught;
        let cog = DVec2::new(0.5 * width, keel + self.kg);
        let layers = match self.law {
            ForceLaw::Pressure => pressure_wall_layers(settings.h_over_dx),
            _ => 1,
        };
        let walls_law = self.scheme.walls();
        let wall_layers = match walls_law {
            ForceLaw::Pressure => pressure_wall_layers(settings.h_over_dx),
            _ => 1,
        };
        let tank = BodySpec {
            surface: match walls_law {
                ForceLaw::Pressure => Surface::SolidRight,
                _ => Surface::OnOutline,
            },
            layers: wall_layers,
            ..crate::scenes::open_tank(width, 2.0 * self.depth, walls_law)
        };
        let tank = match walls_law {
            // The repulsive wall keeps the water about dx/2 off its line.
            ForceLaw::Pressure => tank,
            _ => BodySpec {
                shape: offset_tank(width, 2.0 * self.depth, 0.5 * dx),
                ..tank
            },
        };
        let body = BodySpec {
            name: "hull".into(),
            dof: self.dof.clone(),
            mass,
            inertia: mass * self.gyradius * self.gyradius,
            cog: Some(cog),
            surface: Surface::SolidInside,
            alpha: self.alpha,
            layers,
            ..BodySpec::wall("hull", hull, self.law)
        };
        let boundary = BoundarySettings::for_depth(self.depth, g);
        let mut bodies = Bodies::new(boundary, &settings, vec![tank, body])?;
        let kernel_h = settings.h();
        let kind = settings.kernel;
        let bbox = GridBox::new(
            DVec2::new(-0.1, -0.1),
            DVec2::new(width + 0.1, 2.0 * self.depth + 0.1),
        );
        let mut solver = Solver::new(settings, bbox, particles)?;
        let mut out = StillFloatResult {
            mass,
            ..StillFloatResult::default()
        };
        while solver.clock().time < t_end {
            solver.step(&mut bodies)?;
            let t = solver.clock().time;
            if t < settle || solver.clock().step % 20 != 0 {
                continue;
            }
            let body = bodies.body("hull").expect("the hull was built");
            let s = body.state;
            let keel_now = s.cog + crate::rotate(DVec2::new(0.0, -self.kg), s.angle);
            let level = mean_level(&solver.particles().pos, width, self.beam, s.cog.x, dx);
            out.draught.push((t, level - keel_now.y));
            out.heel.push((t, s.angle));
            let pressure = solver.pressures();
            let pos = solver.particles().pos.clone();
            let grid = solver.current_grid()?;
            let p = match kind {
                KernelKind::CubicSpline => {
                    pressure_at(&CubicSpline::new(kernel_h), keel_now, &pos, &pressure, grid)
                }
                KernelKind::WendlandC2 => {
                    pressure_at(&WendlandC2::new(kernel_h), keel_now, &pos, &pressure, grid)
                }
            };
            if let Some(p) = p {
                out.keel_pressure.push((t, p));
            }
        }
        Ok(out)
    }
}

/// An open tank `width` wide whose walls stand `gap` outside the water.
fn offset_tank(width: f64, height: f64, gap: f64) -> Shape {
    Shape::Polyline {
        points: vec![
            DVec2::new(-gap, height),
            DVec2::new(-gap, -gap),
            DVec2::new(width + gap, -gap),
            DVec2::new(width + gap, height),
        ],
    }
}

/// Keeps the fluid particles whose position passes `keep`.
fn retain(p: &mut sph_fluid::Particles, keep: impl Fn(DVec2) -> bool) {
    let flags: Vec<bool> = p.pos.iter().map(|&x| keep(x)).collect();
    let mut k = flags.iter();
    p.pos.retain(|_| *k.next().unwrap_or(&true));
    let mut k = flags.iter();
    p.vel.retain(|_| *k.next().unwrap_or(&true));
    let mut k = flags.iter();
    p.rho.retain(|_| *k.next().unwrap_or(&true));
    let mut k = flags.iter();
    p.mass.retain(|_| *k.next().unwrap_or(&true));
    p.id = (0..p.pos.len() as u32).collect();
}

/// The free-surface height away from the hull: the top particle of every
/// `dx`-wide column more than `B/2 + 4 dx` from the hull's centre and `4 dx`
/// from the walls, plus `dx/2`, averaged.
fn mean_level(pos: &[DVec2], width: f64, beam: f64, centre: f64, dx: f64) -> f64 {
    let columns = (width / dx).round() as usize;
    let mut top = vec![f64::MIN; columns];
    for p in pos {
        let c = ((p.x / dx).floor().max(0.0) as usize).min(columns - 1);
        top[c] = top[c].max(p.y);
    }
    let far: Vec<f64> = (0..columns)
        .filter(|&c| {
            let x = (c as f64 + 0.5) * dx;
            (x - centre).abs() > 0.5 * beam + 4.0 * dx && x > 4.0 * dx && x < width - 4.0 * dx
        })
        .map(|c| top[c] + 0.5 * dx)
        .collect();
    far.iter().sum::<f64>() / far.len().max(1) as f64
}
