//! `FluidSettings::density_floor` in the solver: a block of water pulled
//! apart thins by continuity (Eq. 3); a floor stops it there and counts the
//! particles it held, and a floor that never acts changes no bit.

use sph_fluid::kernels::{DVec2, GridBox};
use sph_fluid::{FluidSettings, IntegratorKind, Particles, Solver};

/// A 16 × 16 block at rest in density, moving apart at `u = k (x − x_c)`
/// with `k` = 20 1/s: `∇·u = 2k`, so `dρ/dt ≈ −40,000 kg/(m³ s)` inside,
/// about 7 kg/m³ a step at this spacing and sound speed.
fn run(integrator: IntegratorKind, floor: Option<f64>, steps: usize) -> (Particles, u64) {
    let settings = FluidSettings {
        dx: 0.01,
        c0: 20.0,
        gravity: DVec2::ZERO,
        integrator,
        density_floor: floor,
        ..FluidSettings::default()
    };
    let pos = sph_fluid::analytic::square_lattice(16, settings.dx);
    let centre = pos.iter().sum::<DVec2>() / pos.len() as f64;
    let vel = pos.iter().map(|&p| 20.0 * (p - centre)).collect();
    let particles = Particles::uniform(pos, vel, settings.rho0, settings.particle_mass());
    let bbox = GridBox::new(DVec2::splat(-1.0), DVec2::splat(1.2));
    let mut solver = Solver::new(settings, bbox, particles).unwrap();
    for _ in 0..steps {
        solver.step(&mut ()).unwrap();
    }
    (solver.particles().clone(), solver.density_floor_hits())
}

fn lowest(p: &Particles) -> f64 {
    p.rho.iter().copied().fold(f64::INFINITY, f64::min)
}

#[test]
fn the_floor_holds_the_thinning_block_and_counts_what_it_held() {
    for integrator in [IntegratorKind::Rk4, IntegratorKind::Symplectic] {
        let (free, hits) = run(integrator, None, 3);
        // Without a floor the block thins past 995 kg/m³, and nothing is
        // counted.
        assert!(lowest(&free) < 990.0, "{integrator:?}: {}", lowest(&free));
        assert_eq!(hits, 0);

        let (held, hits) = run(integrator, Some(0.995), 3);
        let at_floor = held.rho.iter().filter(|&&r| r == 995.0).count() as u64;
        assert_eq!(lowest(&held), 995.0, "{integrator:?}");
        assert!(at_floor > 0, "{integrator:?}");
        // The count sums the particles at the floor over the steps, the
        // last step's among them.
        assert!(hits >= at_floor, "{integrator:?}: {hits} < {at_floor}");

        // A floor below every density the run reaches is the same bits as
        // none.
        let (low, hits) = run(integrator, Some(0.5), 3);
        assert_eq!((low.pos, low.vel, low.rho), (free.pos, free.vel, free.rho));
        assert_eq!(hits, 0);
    }
}
