//! The cell-linked list and the CSR neighbour list against brute force.

use proptest::prelude::*;
use sph_kernels::reference::brute_force_neighbours;
use sph_kernels::{CellGrid, DVec2, GridBox, NeighbourError, NeighbourList, SkinTracker};

/// How one particle of a generated set is placed.
#[derive(Debug, Clone)]
enum Place {
    /// Uniformly inside the box, as fractions of its sides.
    Uniform(f64, f64),
    /// Exactly on a cell corner: integer multiples of the cell side, up to and
    /// including the box's upper edge.
    CellEdge(usize, usize),
    /// On a cell edge in x only, uniform in y.
    CellEdgeX(usize, f64),
    /// A copy of an earlier particle (coincident pair).
    Duplicate(usize),
    /// Within 1e-3 radius of an earlier particle (a tight cluster).
    Cluster(usize, f64, f64),
}

fn place() -> impl Strategy<Value = Place> {
    prop_oneof![
        3 => (0.0..=1.0f64, 0.0..=1.0f64).prop_map(|(x, y)| Place::Uniform(x, y)),
        2 => (0usize..40, 0usize..40).prop_map(|(i, j)| Place::CellEdge(i, j)),
        1 => (0usize..40, 0.0..=1.0f64).prop_map(|(i, y)| Place::CellEdgeX(i, y)),
        1 => (0usize..1000).prop_map(Place::Duplicate),
        2 => (0usize..1000, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(k, x, y)| Place::Cluster(k, x, y)),
    ]
}

#[derive(Debug, Clone)]
struct Scene {
    bbox: GridBox,
    radius: f64,
    places: Vec<Place>,
}

fn scene() -> impl Strategy<Value = Scene> {
    (
        (0.3..3.0f64, 0.3..3.0f64),
        (-1.0..1.0f64, -1.0..1.0f64),
        0.05..0.7f64,
        any::<(bool, bool)>(),
        prop::collection::vec(place(), 0..160),
    )
        .prop_map(|((lx, ly), (ox, oy), radius, (px, py), places)| {
            let min = DVec2::new(ox, oy);
            let mut bbox = GridBox::new(min, min + DVec2::new(lx, ly));
            // A periodic axis must be at least twice the radius long.
            bbox = bbox.with_periodic(px && lx >= 2.0 * radius, py && ly >= 2.0 * radius);
            Scene {
                bbox,
                radius,
                places,
            }
        })
}

fn positions(scene: &Scene, grid: &CellGrid) -> Vec<DVec2> {
    let (min, size, cell) = (scene.bbox.min, scene.bbox.size(), grid.cell_size());
    let dims = grid.dims();
    let mut out: Vec<DVec2> = Vec::with_capacity(scene.places.len());
    for place in &scene.places {
        let p = match *place {
            Place::Uniform(x, y) => min + DVec2::new(x, y) * size,
            Place::CellEdge(i, j) => {
                let (i, j) = (i % (dims[0] + 1), j % (dims[1] + 1));
                let p = min + DVec2::new(i as f64 * cell.x, j as f64 * cell.y);
                p.min(scene.bbox.max)
            }
            Place::CellEdgeX(i, y) => {
                let x = min.x + (i % (dims[0] + 1)) as f64 * cell.x;
                DVec2::new(x.min(scene.bbox.max.x), min.y + y * size.y)
            }
            Place::Duplicate(k) if !out.is_empty() => out[k % out.len()],
            Place::Cluster(k, dx, dy) if !out.is_empty() => {
                let q = out[k % out.len()] + DVec2::new(dx, dy) * 1e-3 * scene.radius;
                q.clamp(min, scene.bbox.max)
            }
            Place::Duplicate(_) | Place::Cluster(..) => min + 0.5 * size,
        };
        out.push(p);
    }
    out
}

fn sorted(mut v: Vec<u32>) -> Vec<u32> {
    v.sort_unstable();
    v
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Every particle's list holds exactly the particles brute force finds,
    /// on cell edges, coincident, clustered, and across periodic edges.
    #[test]
    fn neighbour_list_equals_brute_force(scene in scene()) {
        let mut grid = CellGrid::new(scene.bbox, scene.radius).unwrap();
        let pos = positions(&scene, &grid);
        grid.rebuild(&pos).unwrap();
        let list = NeighbourList::build(&grid, &pos, scene.radius).unwrap();
        let reference = brute_force_neighbours(&pos, &scene.bbox, scene.radius);
        prop_assert_eq!(list.len(), pos.len());
        for (i, expected) in reference.iter().enumerate() {
            let found = list.neighbours(i).to_vec();
            let n_found = found.len();
            prop_assert_eq!(n_found, sorted(found.clone()).len());
            prop_assert_eq!(sorted(found), expected.clone(), "particle {} at {}", i, pos[i]);
        }
    }

    /// Built upper first, each particle's list is the default list's
    /// neighbours `j > i` in their order, then its `j < i` in theirs;
    /// `upper` is the first part and `span` the largest `|j − i|`.
    #[test]
    fn upper_first_reorders_each_list_and_measures_the_span(scene in scene()) {
        let mut grid = CellGrid::new(scene.bbox, scene.radius).unwrap();
        let pos = positions(&scene, &grid);
        grid.rebuild(&pos).unwrap();
        let plain = NeighbourList::build(&grid, &pos, scene.radius).unwrap();
        prop_assert!(!plain.is_upper_first());
        let mut list = NeighbourList::default();
        list.set_upper_first(true);
        list.rebuild(&grid, &pos, scene.radius).unwrap();
        prop_assert!(list.is_upper_first());
        let mut span = 0;
        for i in 0..pos.len() {
            let all = plain.neighbours(i);
            let upper: Vec<u32> = all.iter().copied().filter(|&j| j as usize > i).collect();
            let lower: Vec<u32> = all.iter().copied().filter(|&j| (j as usize) < i).collect();
            prop_assert_eq!(list.upper(i), &upper[..], "particle {}", i);
            prop_assert_eq!(list.neighbours(i), &[upper, lower].concat()[..], "particle {}", i);
            span = all.iter().map(|&j| (j as usize).abs_diff(i)).fold(span, usize::max);
        }
        prop_assert_eq!(list.span(), span);
        list.set_upper_first(false);
        list.rebuild(&grid, &pos, scene.radius).unwrap();
        prop_assert!(!list.is_upper_first());
        prop_assert_eq!(list.indices(), plain.indices());
    }

    /// A smaller list radius than the grid's gives the brute-force set for
    /// that radius, and point queries agree with brute force too.
    #[test]
    fn smaller_radius_and_point_queries_equal_brute_force(scene in scene(), frac in 0.1..1.0f64, qx in 0.0..1.0f64, qy in 0.0..1.0f64) {
        let grid0 = CellGrid::new(scene.bbox, scene.radius).unwrap();
        let pos = positions(&scene, &grid0);
        let grid = CellGrid::build(scene.bbox, scene.radius, &pos).unwrap();
        let r = frac * scene.radius;
        let list = NeighbourList::build(&grid, &pos, r).unwrap();
        let reference = brute_force_neighbours(&pos, &scene.bbox, r);
        for (i, expected) in reference.iter().enumerate() {
            prop_assert_eq!(sorted(list.neighbours(i).to_vec()), expected.clone());
        }
        let q = scene.bbox.min + DVec2::new(qx, qy) * scene.bbox.size();
        let mut near = Vec::new();
        grid.for_each_within(&pos, q, r, |j, d, dist| {
            assert!((d.length() - dist).abs() <= 1e-12 * (1.0 + dist));
            near.push(j as u32);
        });
        let expected: Vec<u32> = (0..pos.len() as u32)
            .filter(|&j| scene.bbox.min_image(q - pos[j as usize]).length_squared() < r * r)
            .collect();
        prop_assert_eq!(sorted(near), expected);
    }

    /// The sorting permutation orders particles by non-decreasing cell.
    #[test]
    fn sorting_permutation_orders_by_cell(scene in scene()) {
        let grid0 = CellGrid::new(scene.bbox, scene.radius).unwrap();
        let pos = positions(&scene, &grid0);
        let grid = CellGrid::build(scene.bbox, scene.radius, &pos).unwrap();
        let perm = grid.sorting_permutation();
        let mut sorted_pos = Vec::new();
        perm.apply_into(&pos, &mut sorted_pos);
        let regrid = CellGrid::build(scene.bbox, scene.radius, &sorted_pos).unwrap();
        prop_assert!(regrid.cells().windows(2).all(|w| w[0] <= w[1]));
        prop_assert!(regrid.sorting_permutation().is_identity());
    }
}

fn unit_box() -> GridBox {
    GridBox::new(DVec2::ZERO, DVec2::ONE)
}

#[test]
fn empty_set_gives_empty_lists() {
    let grid = CellGrid::build(unit_box(), 0.1, &[]).unwrap();
    let list = NeighbourList::build(&grid, &[], 0.1).unwrap();
    assert!(grid.is_empty() && list.is_empty());
    assert_eq!(list.pair_count(), 0);
    assert_eq!(list.offsets(), &[0]);
}

#[test]
fn single_particle_has_no_neighbours() {
    let pos = [DVec2::splat(0.5)];
    let grid = CellGrid::build(unit_box(), 0.1, &pos).unwrap();
    let list = NeighbourList::build(&grid, &pos, 0.1).unwrap();
    assert_eq!(list.len(), 1);
    assert!(list.neighbours(0).is_empty());
}

#[test]
fn particle_outside_the_box_is_named() {
    let pos = [
        DVec2::splat(0.5),
        DVec2::new(1.25, 0.5),
        DVec2::new(-3.0, 0.0),
    ];
    let err = CellGrid::build(unit_box(), 0.1, &pos).unwrap_err();
    match &err {
        NeighbourError::OutsideBox {
            index, position, ..
        } => {
            assert_eq!(*index, 1, "the lowest-indexed offender is reported");
            assert_eq!(*position, DVec2::new(1.25, 0.5));
        }
        other => panic!("wrong error {other:?}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("particle 1") && msg.contains("1.250000"),
        "{msg}"
    );
}

#[test]
fn periodic_axis_accepts_and_wraps_outside_particles() {
    let bbox = unit_box().with_periodic(true, false);
    let pos = [DVec2::new(0.02, 0.5), DVec2::new(1.97, 0.5)];
    let grid = CellGrid::build(bbox, 0.1, &pos).unwrap();
    let list = NeighbourList::build(&grid, &pos, 0.1).unwrap();
    assert_eq!(
        list.neighbours(0),
        &[1],
        "0.02 and 1.97 are 0.05 apart through the wrap"
    );
    assert!(
        CellGrid::build(bbox, 0.1, &[DVec2::new(0.5, 1.5)]).is_err(),
        "y is bounded"
    );
}

/// Among offenders in several of the binning's parallel chunks (4,096
/// particles each), the lowest-indexed one is named, whichever chunk
/// finishes first.
#[test]
fn the_first_offender_is_named_across_chunks() {
    let mut pos = vec![DVec2::splat(0.5); 20_000];
    for (k, &i) in [17_000usize, 9_100, 4_500, 12_345].iter().enumerate() {
        pos[i] = DVec2::new(2.0 + k as f64, 0.5);
    }
    for _ in 0..20 {
        match CellGrid::build(unit_box(), 0.1, &pos).unwrap_err() {
            NeighbourError::OutsideBox {
                index, position, ..
            } => assert_eq!((index, position), (4_500, DVec2::new(4.0, 0.5))),
            other => panic!("wrong error {other:?}"),
        }
    }
}

#[test]
fn non_finite_position_is_an_error() {
    let pos = [DVec2::splat(0.5), DVec2::new(f64::NAN, 0.5)];
    let err = CellGrid::build(unit_box().with_periodic(true, true), 0.1, &pos).unwrap_err();
    assert!(
        matches!(err, NeighbourError::NonFinite { index: 1, .. }),
        "{err:?}"
    );
}

#[test]
fn invalid_grids_are_rejected() {
    assert!(CellGrid::new(unit_box(), 0.0).is_err());
    assert!(CellGrid::new(unit_box(), f64::NAN).is_err());
    assert!(CellGrid::new(GridBox::new(DVec2::ONE, DVec2::ZERO), 0.1).is_err());
    let short = unit_box().with_periodic(true, false);
    assert!(
        CellGrid::new(short, 0.6).is_err(),
        "period shorter than 2 × radius"
    );
    let grid = CellGrid::build(unit_box(), 0.1, &[DVec2::splat(0.5)]).unwrap();
    assert!(
        NeighbourList::build(&grid, &[DVec2::splat(0.5)], 0.2).is_err(),
        "radius above the grid's"
    );
    assert!(
        NeighbourList::build(&grid, &[], 0.1).is_err(),
        "positions do not match the grid"
    );
}

#[test]
fn cells_are_at_least_the_radius_wide() {
    for &(l, r) in &[(1.0, 0.1), (1.0, 0.3), (0.7, 0.7), (2.0, 0.0266)] {
        let grid = CellGrid::new(GridBox::new(DVec2::ZERO, DVec2::splat(l)), r).unwrap();
        let side = grid.cell_size();
        assert!(side.x >= r && side.y >= r, "l = {l}, r = {r}: side {side}");
    }
}

/// A list built with a skin still contains every pair within the support
/// after particles move less than half the skin, and the tracker says when
/// that stops being true.
#[test]
fn skin_list_covers_moved_particles() {
    let (support, skin) = (0.1, 0.02);
    let bbox = unit_box().with_periodic(true, true);
    let mut pos: Vec<DVec2> = (0..400)
        .map(|k| DVec2::new((k % 20) as f64 * 0.05 + 0.01, (k / 20) as f64 * 0.05 + 0.01))
        .collect();
    let grid = CellGrid::build(bbox, support + skin, &pos).unwrap();
    let list = NeighbourList::build(&grid, &pos, support + skin).unwrap();
    let mut tracker = SkinTracker::new(skin);
    tracker.record(&pos);
    // Move each particle by just under skin/2 in a varying direction.
    for (k, p) in pos.iter_mut().enumerate() {
        let a = k as f64 * 2.399;
        *p = bbox.wrap(*p + DVec2::new(a.cos(), a.sin()) * 0.499 * skin);
    }
    assert!(tracker.is_valid(&pos, &bbox));
    let truth = brute_force_neighbours(&pos, &bbox, support);
    for (i, expected) in truth.iter().enumerate() {
        let listed = list.neighbours(i);
        for j in expected {
            assert!(
                listed.contains(j),
                "pair ({i}, {j}) lost after moving within the skin"
            );
        }
    }
    pos[7].x += 0.02 * skin + 0.5 * skin;
    assert!(
        !tracker.is_valid(&pos, &bbox),
        "moving past skin/2 invalidates the list"
    );
    pos[7].x = f64::NAN;
    assert!(!tracker.is_valid(&pos, &bbox), "NaN invalidates the list");
}

/// The list is identical, element for element, for 1 and 2 threads.
#[test]
fn list_is_identical_for_any_thread_count() {
    let pos: Vec<DVec2> = (0..5000u64)
        .map(|k| {
            let x = (k.wrapping_mul(2_654_435_761) % 10_007) as f64 / 10_007.0;
            let y = (k.wrapping_mul(40_503) % 9_973) as f64 / 9_973.0;
            DVec2::new(x, y)
        })
        .collect();
    let build = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let grid = CellGrid::build(unit_box(), 0.03, &pos).unwrap();
            let list = NeighbourList::build(&grid, &pos, 0.03).unwrap();
            (
                grid.sorted_indices().to_vec(),
                list.offsets().to_vec(),
                list.indices().to_vec(),
            )
        })
    };
    assert_eq!(build(1), build(2));
}
