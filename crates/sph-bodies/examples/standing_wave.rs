//! How fast does the scheme damp a linear standing wave? A diagnostic for the
//! wave flume's height loss (docs/waves.md, "Where the height goes").
//!
//! ```text
//! cargo run --release -p sph-bodies --example standing_wave -- DX [key=value ...]
//! ```
//!
//! Water of `depth` in a tank half a `length` long (walls at both ends), or
//! with `periodic=1` one `length` long and periodic in x (floor only). The
//! particles settle with their velocities damped for `settle` seconds; then
//! they get the velocity field of linear theory's standing wave of amplitude
//! `amp` at the phase where the surface is flat, and run for `periods`
//! periods. Printed every twentieth of a period: t/T, kinetic and potential
//! energy over the initial kinetic energy, their sum, and the projection `q`
//! of the velocity field on the initial one (1 at the start; an undamped wave
//! swings between +1 and −1 each period), and the level change the fluid's
//! volume `Σ m/ρ` gives, `(V/V₀ − 1) d` in mm.
//!
//! Keys (defaults in brackets): depth [0.3], length [0.96], amp [0.0231],
//! c0 [20], nu [1e-6], periods [6], settle [1], periodic [0], cfl [0.25],
//! hdx [1.33], kernel=cubic|wendland, filter=shepard:N|none|delta:D,
//! visc=art:A (Lo–Shao by default), ap=off, eps_pos [0.01], eps_neg [0.2]
//! (the artificial pressure's ε for p ≥ 0 and p < 0), shift=A (Lind), law=mod|pressure
//! (the latter with three layers of wall particles),
//! beta [2], alpha_scale [1], wallfilter [0] (1: `Pressure` walls take part in
//! the Shepard filter).

use glam::DVec2;
use sph_bodies::scenes::hydrostatic_block;
use sph_bodies::{Bodies, BodySpec, BoundarySettings, ForceLaw, Shape, Surface};
use sph_fluid::kernels::GridBox;
use sph_fluid::{DensityFilter, FluidSettings, Solver, Viscosity};

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dx: f64 = args
        .first()
        .and_then(|a| a.parse().ok())
        .ok_or("usage: standing_wave DX [key=value ...] (see the file's header)")?;
    let mut kv = std::collections::HashMap::new();
    for a in &args[1..] {
        let (k, v) = a
            .split_once('=')
            .ok_or_else(|| format!("`{a}` is not key=value"))?;
        kv.insert(k.to_string(), v.to_string());
    }
    let number = |k: &str, v: &str| -> Result<f64, String> {
        v.parse()
            .map_err(|_| format!("{k} = `{v}` is not a number"))
    };
    let get = |k: &str, d: f64| kv.get(k).map_or(Ok(d), |v| number(k, v));
    let (g, depth, wl) = (9.81, get("depth", 0.3)?, get("length", 0.96)?);
    let amp = get("amp", 0.0231)?;
    let periods = get("periods", 6.0)?;
    let k = 2.0 * std::f64::consts::PI / wl;
    let omega = (g * k * (k * depth).tanh()).sqrt();
    let period = 2.0 * std::f64::consts::PI / omega;
    let periodic = kv.get("periodic").is_some_and(|v| v == "1");
    let width = if periodic { wl } else { wl / 2.0 };
    let mut s = FluidSettings {
        dx,
        c0: get("c0", 20.0)?,
        nu: get("nu", 1e-6)?,
        ..FluidSettings::default()
    };
    s.time_step.cfl = get("cfl", 0.25)?;
    s.h_over_dx = get("hdx", 1.33)?;
    if kv.get("kernel").is_some_and(|v| v == "wendland") {
        s.kernel = sph_fluid::kernels::KernelKind::WendlandC2;
    }
    if let Some(a) = kv.get("shift") {
        s.shifting = sph_fluid::Shifting::Lind {
            a: number("shift", a)?,
            max_shift_over_dx: Some(0.1),
        };
    }
    if let Some(f) = kv.get("filter") {
        s.density_filter = match f.split_once(':') {
            Some(("shepard", n)) => DensityFilter::Shepard {
                every: number("filter", n)? as u32,
            },
            Some(("hshepard", n)) => DensityFilter::HydrostaticShepard {
                every: number("filter", n)? as u32,
            },
            Some(("delta", d)) => DensityFilter::DeltaSph {
                delta: number("filter", d)?,
            },
            _ => DensityFilter::None,
        };
    }
    if let Some(v) = kv.get("visc")
        && let Some(("art", a)) = v.split_once(':')
    {
        s.viscosity = Viscosity::Artificial {
            alpha: number("visc", a)?,
        };
    }
    if kv.get("ap").is_some_and(|v| v == "off") {
        s.artificial_pressure.enabled = false;
    }
    s.artificial_pressure.eps_positive = get("eps_pos", s.artificial_pressure.eps_positive)?;
    s.artificial_pressure.eps_negative = get("eps_neg", s.artificial_pressure.eps_negative)?;
    let law = match kv.get("law").map(String::as_str) {
        Some("mod") => ForceLaw::modified(1.1),
        Some("pressure") => ForceLaw::Pressure,
        _ => ForceLaw::Unmodified,
    };
    let p = hydrostatic_block(&s, DVec2::ZERO, DVec2::new(width, depth), g);
    let mass: Vec<f64> = p.mass.clone();
    let mut bs = BoundarySettings::for_depth(depth, g);
    bs.beta = get("beta", 2.0)?;
    bs.pressure_walls_in_filter = get("wallfilter", 0.0)? != 0.0;
    bs.alpha *= get("alpha_scale", 1.0)?;
    let mut bodies = make_bodies(&s, bs, width, depth, law, periodic)?;
    let bbox = if periodic {
        GridBox::new(DVec2::new(0.0, -0.1), DVec2::new(width, 2.0 * depth + 0.1))
            .with_periodic(true, false)
    } else {
        GridBox::new(
            DVec2::splat(-0.1),
            DVec2::new(width + 0.1, 2.0 * depth + 0.1),
        )
    };
    let mut solver = Solver::new(s, bbox, p).map_err(|e| e.to_string())?;
    // Settle: damp velocities for `settle` seconds.
    let settle = get("settle", 1.0)?;
    while solver.clock().time < settle {
        solver.step(&mut bodies).map_err(|e| e.to_string())?;
        let tau = 0.05;
        let dt = solver.last_time_step().map_or(0.0, |s| s.dt);
        for v in solver.particles_mut().vel.iter_mut() {
            *v *= 1.0 - dt / tau;
        }
    }
    let t_start = solver.clock().time;
    let ke_left = solver.particles().kinetic_energy();
    let p = solver.particles_mut();
    // Standing wave eta = a cos kx cos wt, started at wt = pi/2 (flat, fastest).
    let c = amp * g * k / omega / (k * depth).cosh();
    let mode = move |x: DVec2| {
        let z = k * x.y; // y measured from the floor
        DVec2::new(
            -c * z.cosh() * (k * x.x).sin(),
            c * z.sinh() * (k * x.x).cos(),
        )
    };
    for (v, x) in p.vel.iter_mut().zip(&p.pos) {
        *v = mode(*x);
    }
    let project = move |pp: &sph_fluid::Particles| {
        let (mut num, mut den) = (0.0, 0.0);
        for ((x, v), m) in pp.pos.iter().zip(&pp.vel).zip(&pp.mass) {
            let f = mode(*x);
            num += m * v.dot(f);
            den += m * f.dot(f);
        }
        num / den
    };
    let pe = |pos: &[DVec2]| -> f64 { pos.iter().zip(&mass).map(|(x, m)| m * g * x.y).sum() };
    let volume = |pp: &sph_fluid::Particles| -> f64 {
        pp.mass.iter().zip(&pp.rho).map(|(m, r)| m / r).sum()
    };
    let v0 = volume(p);
    let pe0 = pe(&p.pos);
    let e0 = p.kinetic_energy();
    // Linear theory: energy per unit width of a standing wave = rho g a^2 / 4 * width
    let e_theory = 1000.0 * g * amp * amp / 4.0 * width;
    println!(
        "# n={} T={period:.4} E0={e0:.4} E_theory={e_theory:.4} ke_after_settle={ke_left:.3e}",
        p.len()
    );
    let mut next = t_start;
    while solver.clock().time < t_start + periods * period {
        solver.step(&mut bodies).map_err(|e| e.to_string())?;
        let t = solver.clock().time;
        if t >= next {
            let pp = solver.particles();
            let ek = pp.kinetic_energy();
            let ep = pe(&pp.pos) - pe0;
            println!(
                "{:.4} {:.5} {:.5} {:.5} {:.5} {:.4}",
                (t - t_start) / period,
                ek / e0,
                ep / e0,
                (ek + ep) / e0,
                project(pp),
                1e3 * (volume(pp) / v0 - 1.0) * depth
            );
            next += period / 20.0;
        }
    }
    Ok(())
}

fn make_bodies(
    s: &FluidSettings,
    bs: BoundarySettings,
    width: f64,
    depth: f64,
    law: ForceLaw,
    periodic: bool,
) -> Result<Bodies, String> {
    let ds = s.dx / bs.beta;
    let points = if periodic {
        vec![DVec2::ZERO, DVec2::new(width - ds, 0.0)]
    } else {
        vec![
            DVec2::new(0.0, 2.0 * depth),
            DVec2::ZERO,
            DVec2::new(width, 0.0),
            DVec2::new(width, 2.0 * depth),
        ]
    };
    let mut tank = BodySpec::wall("tank", Shape::Polyline { points }, law);
    tank.surface = Surface::SolidRight;
    if law == ForceLaw::Pressure {
        tank.layers = sph_bodies::force_law::pressure_wall_layers(s.h_over_dx);
    }
    Bodies::new(bs, s, vec![tank]).map_err(|e| e.to_string())
}
