//! Neighbour-search benchmarks on uniform lattices at h = 1.33 dx.
//!
//! `cargo bench -p sph-kernels --bench neighbours`
//!
//! Three phases per lattice size (10k, 100k, 1M particles) and thread count
//! (1, 2): the counting-sort grid build, the CSR neighbour-list build (on
//! the lattice as generated, sorted by cell, and sorted with each
//! particle's `j > i` first), and a pair loop that sums W over each particle's neighbours (a stand-in for one
//! SPH evaluation).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rayon::prelude::*;
use sph_kernels::{CellGrid, CubicSpline, DVec2, GridBox, Kernel, NeighbourList};
use std::hint::black_box;
use std::time::Duration;

const DX: f64 = 0.01;
const H_OVER_DX: f64 = 1.33;

struct Lattice {
    positions: Vec<DVec2>,
    bbox: GridBox,
    kernel: CubicSpline,
}

fn lattice(n: usize) -> Lattice {
    let side = (n as f64).sqrt().round() as usize;
    let positions: Vec<DVec2> = (0..side * side)
        .map(|k| DVec2::new((k % side) as f64 + 0.5, (k / side) as f64 + 0.5) * DX)
        .collect();
    let length = side as f64 * DX;
    Lattice {
        positions,
        bbox: GridBox::new(DVec2::ZERO, DVec2::splat(length)),
        kernel: CubicSpline::new(H_OVER_DX * DX),
    }
}

fn sum_w(kernel: &CubicSpline, list: &NeighbourList, positions: &[DVec2], out: &mut [f64]) {
    out.par_iter_mut().enumerate().for_each(|(i, s)| {
        let pi = positions[i];
        let mut acc = kernel.value(0.0);
        for &j in list.neighbours(i) {
            acc += kernel.value((pi - positions[j as usize]).length());
        }
        *s = acc;
    });
}

fn bench_neighbours(c: &mut Criterion) {
    for &n in &[10_000usize, 100_000, 1_000_000] {
        let lat = lattice(n);
        let radius = lat.kernel.support_radius();
        let grid = CellGrid::build(lat.bbox, radius, &lat.positions).expect("lattice fits its box");
        // The same lattice sorted by cell, as the solver keeps its particles
        // (the list build's fast path for consecutive candidates).
        let mut sorted = lat.positions.clone();
        grid.sorting_permutation()
            .apply(&mut sorted, &mut Vec::new());
        let sorted_grid = CellGrid::build(lat.bbox, radius, &sorted).expect("lattice fits its box");
        let list = NeighbourList::build(&grid, &lat.positions, radius).expect("list builds");
        eprintln!(
            "lattice {n}: {} particles, {:.2} neighbours per particle",
            lat.positions.len(),
            list.pair_count() as f64 / lat.positions.len() as f64
        );

        let mut group = c.benchmark_group(format!("neighbours/{n}"));
        group.throughput(Throughput::Elements(lat.positions.len() as u64));
        if n >= 1_000_000 {
            group
                .sample_size(10)
                .measurement_time(Duration::from_secs(8));
        } else {
            group
                .sample_size(20)
                .measurement_time(Duration::from_secs(3));
        }
        group.warm_up_time(Duration::from_secs(1));

        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool");
            let mut g = grid.clone();
            group.bench_function(BenchmarkId::new("grid_build", threads), |b| {
                pool.install(|| b.iter(|| g.rebuild(black_box(&lat.positions)).unwrap()))
            });
            let mut l = list.clone();
            group.bench_function(BenchmarkId::new("list_build", threads), |b| {
                pool.install(|| {
                    b.iter(|| l.rebuild(&grid, black_box(&lat.positions), radius).unwrap())
                })
            });
            let mut l = list.clone();
            group.bench_function(BenchmarkId::new("list_build_sorted", threads), |b| {
                pool.install(|| {
                    b.iter(|| l.rebuild(&sorted_grid, black_box(&sorted), radius).unwrap())
                })
            });
            // Each particle's `j > i` first, as each pair once reads it.
            let mut l = list.clone();
            l.set_upper_first(true);
            group.bench_function(
                BenchmarkId::new("list_build_sorted_upper_first", threads),
                |b| {
                    pool.install(|| {
                        b.iter(|| l.rebuild(&sorted_grid, black_box(&sorted), radius).unwrap())
                    })
                },
            );
            let mut out = vec![0.0; lat.positions.len()];
            group.bench_function(BenchmarkId::new("pair_sum_w", threads), |b| {
                pool.install(|| {
                    b.iter(|| sum_w(&lat.kernel, &list, black_box(&lat.positions), &mut out))
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench_neighbours);
criterion_main!(benches);
