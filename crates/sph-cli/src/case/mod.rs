//! The case file: RON, read into serde types that reject unknown fields.

pub mod build;
mod load;

pub use build::{Built, build};
pub use load::{
    CaseError, check_case, find_case, known_cases, load_case_file, load_unchecked, parse_case,
    shown,
};

use glam::DVec2;
use serde::{Deserialize, Serialize};
use sph_waves::bodies::fluid::FluidSettings;
use sph_waves::bodies::{BoundarySettings, ForceLaw, Restoring, Shape, SinusoidalMotion, Surface};
use sph_waves::paddle::PaddleStroke;
use sph_waves::sponge::SpongeLayer;

/// A whole simulation: the domain, the water, the solids, what to record.
/// Geometry is in metres; particles are generated at `fluid.dx`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Short name, used in messages and summaries.
    pub name: String,
    /// What the case is, in a sentence or two.
    #[serde(default)]
    pub description: String,
    /// The box particles must stay in.
    pub domain: Domain,
    /// Fluid constants and numerical choices (every field has a default).
    #[serde(default)]
    pub fluid: FluidSettings,
    /// Boundary-particle layout and stiffness.
    #[serde(default)]
    pub boundary: BoundarySettings,
    /// Rectangles filled with water at rest, hydrostatic below their top.
    pub fill: Vec<Fill>,
    /// Walls and bodies.
    #[serde(default)]
    pub bodies: Vec<BodyCase>,
    /// A piston wave maker.
    #[serde(default)]
    pub paddle: Option<PaddleCase>,
    /// Sponge layers (paper Eq. 19–21).
    #[serde(default)]
    pub sponges: Vec<SpongeLayer>,
    /// What to sample into `probes.csv`.
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// Run length and output interval.
    pub time: TimeCase,
}

impl Case {
    /// The free-surface gauges among the probes, in the case's order.
    pub fn surface_gauges(&self) -> impl Iterator<Item = &SurfaceGauge> {
        self.probes.iter().filter_map(|p| match p {
            Probe::Surface(g) => Some(g),
            _ => None,
        })
    }
}

/// The domain box.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lower-left corner, m.
    pub min: DVec2,
    /// Upper-right corner, m.
    pub max: DVec2,
    /// Periodic along x.
    #[serde(default)]
    pub periodic_x: bool,
    /// Periodic along y.
    #[serde(default)]
    pub periodic_y: bool,
}

/// A rectangle of water: particles at cell centres of a lattice of spacing
/// `dx` filling `[min, max]`, at rest, with hydrostatic density below a free
/// surface at `max.y`. Particles inside a closed body outline are left out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fill {
    /// Lower-left corner, m.
    pub min: DVec2,
    /// Upper-right corner (its y is the free surface), m.
    pub max: DVec2,
}

/// How a body may move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Motion {
    /// A wall or pile.
    Fixed,
    /// A fixed wall whose surface slides at `velocity` (a cavity's lid).
    Sliding {
        /// Surface velocity, m/s.
        velocity: DVec2,
    },
    /// A forced sinusoidal translation (a paddle).
    Sinusoidal(SinusoidalMotion),
    /// Vertical translation only.
    Heave,
    /// Rotation about its centre of gravity only.
    Roll,
    /// Surge, heave and pitch.
    Free,
}

fn default_force_law() -> ForceLaw {
    ForceLaw::default()
}

/// A wall or a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyCase {
    /// Name, used by probes.
    pub name: String,
    /// Outline in metres.
    pub shape: Shape,
    /// Degrees of freedom.
    pub motion: Motion,
    /// `Unmodified` (Eq. 14) or `Modified(phi: 1.1)` (Eq. 17–18).
    #[serde(default = "default_force_law")]
    pub force_law: ForceLaw,
    /// Mass per metre of span, kg/m (moving bodies).
    #[serde(default)]
    pub mass: f64,
    /// Moment of inertia about the centre of gravity, kg m²/m (rotating bodies).
    #[serde(default)]
    pub inertia: f64,
    /// Centre of gravity; the outline's centroid when absent.
    #[serde(default)]
    pub cog: Option<DVec2>,
    /// Initial velocity, m/s.
    #[serde(default)]
    pub velocity: DVec2,
    /// Initial angular velocity, rad/s.
    #[serde(default)]
    pub omega: f64,
    /// Where the boundary particles go relative to the outline.
    #[serde(default)]
    pub surface: Surface,
    /// This body's `α` of Eq. 14, m²/s² (default: `boundary.alpha`).
    #[serde(default)]
    pub alpha: Option<f64>,
    /// Rows of boundary particles, one `dx` apart into the solid (default 1,
    /// the paper's single line). 3 rows fill the kernel support on the solid
    /// side, which a no-slip wall that drives the flow needs (the cavity).
    #[serde(default = "one_layer")]
    pub layers: usize,
    /// Linear springs and dampers on sway, heave and roll:
    /// `restoring: (sway: Some((stiffness: 20.0, damping: 0.5)))`, each on
    /// the centre of gravity's displacement from `anchor` (default: where it
    /// starts) or on the roll angle (docs/bodies.md, "Springs and dampers").
    #[serde(default)]
    pub restoring: Restoring,
}

fn one_layer() -> usize {
    1
}

fn default_ramp() -> f64 {
    2.0
}

/// A piston paddle: a vertical wall at `x` from `bottom` to `top`, with the
/// water on its right, moving as `(S/2) sin ωt` after a smooth ramp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaddleCase {
    /// Rest position of the paddle face, m.
    pub x: f64,
    /// Lower end, m.
    pub bottom: f64,
    /// Upper end, m.
    pub top: f64,
    /// `Target(height, period, depth)` (Biésel) or `Explicit(stroke, period)`.
    pub stroke: PaddleStroke,
    /// Ramp length in periods.
    #[serde(default = "default_ramp")]
    pub ramp_periods: f64,
    /// Force law of the paddle.
    #[serde(default = "default_force_law")]
    pub force_law: ForceLaw,
}

/// A quantity sampled into `probes.csv` at every output time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Probe {
    /// A body's position, velocity, acceleration-free kinematics and load:
    /// columns `<body>.x`, `.y`, `.angle`, `.u`, `.v`, `.omega`, `.fx`, `.fy`, `.torque`.
    Body {
        /// The body's name.
        body: String,
    },
    /// The paper's pressure gauge `Σ P W / Σ W` at a point, Pa; `nan` when
    /// no water is within the kernel's reach.
    Pressure {
        /// Column name.
        name: String,
        /// Where, m (at t = 0 when attached to a body).
        point: DVec2,
        /// A body the gauge moves with (a gauge on a hull).
        #[serde(default)]
        body: Option<String>,
    },
    /// The free-surface height on the vertical line at `x`, m.
    Surface(SurfaceGauge),
    /// The fluid's volume `Σ m/ρ`, m² per metre of width. The particles'
    /// masses never change, so this moves only with the density: its
    /// relative change times the depth is the level change that compression
    /// causes, whatever waves and currents do.
    Volume {
        /// Column name.
        name: String,
    },
    /// The fluid's density extremes: columns `<name>.max` and `<name>.min`,
    /// the largest and the smallest `ρ/ρ0 − 1` over its particles. The
    /// largest is the weak compressibility's error, which the paper keeps
    /// below 1% by its choice of c0 (Section 2).
    Density {
        /// Column name prefix.
        name: String,
    },
    /// Velocity and pressure along a straight line, written at every output
    /// time to `lines/<name>.csv` (not to `probes.csv`).
    Line(LineProbe),
}

/// A profile along the segment `from` → `to` at `points` evenly spaced
/// points (ends included): rows `t, s, x, y, u, v, p` in `lines/<name>.csv`,
/// `s` the distance from `from`. A dry point reads `nan`. The interpolation
/// is Shepard's, `Σ f W / Σ W`, as for the pressure gauges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineProbe {
    /// File name (without `.csv`).
    pub name: String,
    /// First point, m.
    pub from: DVec2,
    /// Last point, m.
    pub to: DVec2,
    /// Number of points, at least 2.
    pub points: usize,
}

impl TimeCase {
    /// The interval between probe samples: `probe_interval`, capped at the
    /// snapshot interval.
    pub fn probe_interval(&self) -> f64 {
        self.probe_interval
            .map_or(self.output_interval, |p| p.min(self.output_interval))
    }
}

impl LineProbe {
    /// The sample points, `from` to `to`.
    pub fn samples(&self) -> impl Iterator<Item = DVec2> + '_ {
        let n = self.points.max(2);
        (0..n).map(move |k| self.from.lerp(self.to, k as f64 / (n - 1) as f64))
    }
}

/// The free-surface gauge at `x`: the surface height, m (see `sph_waves::gauge`).
/// Recorded as column `name`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceGauge {
    /// Column name.
    pub name: String,
    /// Where, m.
    pub x: f64,
}

/// Run length and output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeCase {
    /// Simulated end time, s.
    pub end: f64,
    /// Interval between snapshots (and probe samples), s.
    pub output_interval: f64,
    /// Sample the probes more often than the snapshots, every this many
    /// seconds (a pressure peak lasts a fraction of a millisecond).
    #[serde(default)]
    pub probe_interval: Option<f64>,
}
