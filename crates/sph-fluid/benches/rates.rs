//! One full fluid rate evaluation (EOS pre-pass, Eq. 3 and Eq. 4 with
//! artificial pressure and Lo–Shao viscosity) on a 100k-particle periodic
//! block, with the pair loop in `f64` (`fluid_rates`) and in `f32`
//! (`fluid_rates_f32`). `cargo bench -p sph-fluid --bench rates`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sph_fluid::kernels::{DVec2, GridBox};
use sph_fluid::{
    FluidRates, FluidSettings, NeighbourCache, PairPrecision, Particles, PressureFields, Tait,
    evaluate_fluid_rates,
};
use std::hint::black_box;
use std::time::Duration;

fn block(side: usize, settings: &FluidSettings) -> (Particles, GridBox) {
    let dx = settings.dx;
    let pos: Vec<DVec2> = (0..side * side)
        .map(|k| DVec2::new((k % side) as f64 + 0.5, (k / side) as f64 + 0.5) * dx)
        .collect();
    // A smooth velocity and density perturbation so that every term does work.
    let vel = pos
        .iter()
        .map(|p| DVec2::new((p.y * 7.0).sin(), (p.x * 5.0).cos()))
        .collect();
    let mut particles = Particles::uniform(pos, vel, settings.rho0, settings.particle_mass());
    for (rho, p) in particles.rho.iter_mut().zip(&particles.pos) {
        *rho *= 1.0 + 0.002 * (p.x * 11.0).sin();
    }
    let l = side as f64 * dx;
    (
        particles,
        GridBox::new(DVec2::ZERO, DVec2::splat(l)).with_periodic(true, true),
    )
}

fn bench_rates(c: &mut Criterion) {
    for pair_precision in [PairPrecision::F64, PairPrecision::F32] {
        bench_precision(
            c,
            FluidSettings {
                pair_precision,
                ..FluidSettings::default()
            },
        );
    }
}

fn bench_precision(c: &mut Criterion, settings: FluidSettings) {
    let (particles, bbox) = block(316, &settings);
    let n = particles.len();
    let h = settings.h();
    let mut cache = NeighbourCache::new(bbox, 2.0 * h, settings.neighbour_skin_over_h * h).unwrap();
    cache.rebuild(&particles.pos).unwrap();
    let eos = Tait::new(settings.rho0, settings.c0, settings.gamma);

    let name = match settings.pair_precision {
        PairPrecision::F64 => "fluid_rates",
        PairPrecision::F32 => "fluid_rates_f32",
    };
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(n as u64));
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(5));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut pressure = PressureFields::default();
        let mut rates = FluidRates::default();
        group.bench_function(BenchmarkId::new(format!("{n}"), threads), |b| {
            pool.install(|| {
                b.iter(|| {
                    pressure.update(&particles, &eos, &settings, bbox.min);
                    evaluate_fluid_rates(
                        &settings,
                        black_box(&particles),
                        &pressure,
                        cache.list(),
                        &bbox,
                        &mut rates,
                    );
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_rates);
criterion_main!(benches);
