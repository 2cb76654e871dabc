//! Each solid particle's fluid neighbours, kept from stage to stage.
//!
//! A solid particle's pair sums need the fluid particles within the kernel's
//! support `2h`. A grid query finds them, but it scans the 3×3 block of cells
//! around the particle (cells of `2h` plus the fluid list's skin), about four
//! candidates for each neighbour, and works the block out again at every
//! stage. A [`SolidNeighbours`] keeps each particle's candidates instead: the
//! fluid particles within the grid's whole radius `2h + s`, found on the
//! positions the grid was binned at, in the order the grid query visits them.
//!
//! Those candidates hold every fluid particle within `2h` while the fluid
//! has moved at most `s/2` since the binning (the fluid solver rebuilds the
//! grid before that) and the solid particle at most `s/2` since its list was
//! made. As long as it also stays in the same grid cell, a grid query at its
//! position visits the same cells in the same order, so the pairs it finds
//! come in the same order from the list and every sum is the same, bit for
//! bit. Otherwise, or when the grid has been rebuilt, the lists are made
//! again.

use glam::DVec2;
use sph_fluid::Stage;

/// The fluid candidates of the solid particles of one chunk.
#[derive(Debug, Clone, Default)]
pub(crate) struct SolidNeighbours {
    /// The grid generation the lists were made on; `None` before the first.
    generation: Option<u64>,
    /// Particle `k`'s candidates are `candidates[offsets[k]..offsets[k + 1]]`.
    offsets: Vec<u32>,
    candidates: Vec<u32>,
    /// Each particle's grid cell and position when its list was made.
    cells: Vec<Option<[usize; 2]>>,
    made_at: Vec<DVec2>,
}

impl SolidNeighbours {
    /// Makes the lists good for the solid particles at `positions` (one
    /// chunk's) at `stage`. Returns `false`, and leaves the lists unusable,
    /// when the stage does not say where its grid was binned.
    pub(crate) fn refresh(&mut self, stage: &Stage<'_>, positions: &[DVec2]) -> bool {
        let grid = stage.grid;
        if stage.reference.len() != stage.particles.len() {
            self.generation = None;
            return false;
        }
        // The fluid list's skin `s`: the grid's radius is `2h + s`.
        let settings = stage.settings;
        let half_skin = 0.5 * settings.neighbour_skin_over_h * settings.h();
        // A particle that has not moved since its list was made (a fixed
        // wall's, at every stage) is in the same cell of the same grid and
        // within the skin: the tests below would pass, so they are skipped.
        let still_good = self.generation == Some(grid.generation())
            && self.made_at.len() == positions.len()
            && positions.iter().enumerate().all(|(k, &x)| {
                x == self.made_at[k]
                    || (grid.query_cell(x) == self.cells[k]
                        && grid.bbox().min_image(x - self.made_at[k]).length_squared()
                            <= half_skin * half_skin)
            });
        if still_good {
            return true;
        }
        self.offsets.clear();
        self.candidates.clear();
        self.cells.clear();
        self.made_at.clear();
        self.offsets.push(0);
        for &x in positions {
            grid.for_each_within(stage.reference, x, grid.radius(), |j, _, _| {
                self.candidates.push(j as u32);
            });
            self.offsets.push(self.candidates.len() as u32);
            self.cells.push(grid.query_cell(x));
            self.made_at.push(x);
        }
        self.generation = Some(grid.generation());
        true
    }

    /// Calls `f(i, r_bi, r)` for every fluid particle `i` within `radius`
    /// (at most the kernel's support) of the chunk's `k`-th solid particle at
    /// `x_b`, with `r_bi = x_b − x_i` (minimum image): what
    /// `stage.grid.for_each_within(fluid, x_b, radius, f)` calls, in the same
    /// order. Only after [`SolidNeighbours::refresh`] returned `true` for
    /// this stage.
    ///
    /// The loop is `CellGrid::for_each_within`'s test written out again on
    /// purpose: called through one shared function from both places, the
    /// caller's closure (the force law) was no longer inlined and the
    /// wedge ran 3% more instructions. The unit test below holds the two to
    /// the same bits.
    #[inline]
    pub(crate) fn for_each_within(
        &self,
        stage: &Stage<'_>,
        k: usize,
        x_b: DVec2,
        radius: f64,
        mut f: impl FnMut(usize, DVec2, f64),
    ) {
        let fluid = &stage.particles.pos;
        let bbox = stage.bbox;
        let r2_max = radius * radius;
        let list = &self.candidates[self.offsets[k] as usize..self.offsets[k + 1] as usize];
        for &i in list {
            let i = i as usize;
            let d = bbox.min_image(x_b - fluid[i]);
            let r2 = d.length_squared();
            if r2 < r2_max {
                f(i, d, r2.sqrt());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_fluid::kernels::{CellGrid, GridBox};
    use sph_fluid::{FluidSettings, Particles};

    use crate::test_noise::noise;

    /// Everything the grid query would call, as exact bits.
    type Calls = Vec<(usize, [u64; 3])>;

    fn record(mut visit: impl FnMut(&mut dyn FnMut(usize, DVec2, f64))) -> Calls {
        let mut calls = Vec::new();
        visit(&mut |i, d: DVec2, r: f64| {
            calls.push((i, [d.x.to_bits(), d.y.to_bits(), r.to_bits()]));
        });
        calls
    }

    /// The kept lists give the grid query's pairs, in its order and to the
    /// bit, while the fluid and the solid particles each move up to half
    /// the skin, and again after the solid particles have moved on (some
    /// across a cell) and the lists were made anew.
    #[test]
    fn lists_give_the_grid_querys_pairs_in_its_order() {
        let settings = FluidSettings {
            dx: 0.01,
            ..FluidSettings::default()
        };
        let (h, s) = (settings.h(), settings.neighbour_skin_over_h * settings.h());
        let bbox = GridBox::new(DVec2::splat(-0.1), DVec2::splat(0.5));
        // A jittered 30 × 30 block of water.
        let reference: Vec<DVec2> = (0..900u64)
            .map(|k| {
                let lattice = DVec2::new((k % 30) as f64, (k / 30) as f64) * 0.01;
                lattice + 0.002 * DVec2::new(noise(2 * k), noise(2 * k + 1))
            })
            .collect();
        let grid = CellGrid::build(bbox, 2.0 * h + s, &reference).unwrap();
        // Every fluid particle moved by up to s/2 since the binning.
        let moved: Vec<DVec2> = reference
            .iter()
            .enumerate()
            .map(|(k, &x)| {
                let k = k as u64 + 5000;
                x + 0.7 * 0.5 * s * DVec2::new(noise(2 * k), noise(2 * k + 1))
            })
            .collect();
        let n = moved.len();
        let particles = Particles::uniform(moved, vec![DVec2::ZERO; n], 1000.0, 0.1);
        let pressure = vec![0.0; n];
        let stage = Stage {
            time: 0.0,
            index: 0,
            particles: &particles,
            pressure: &pressure,
            grid: &grid,
            bbox: &bbox,
            settings: &settings,
            previous_accel: &[],
            reference: &reference,
        };
        // Solid particles at cell centres, inside, at the edge of and
        // outside the block, and one just left of a cell's edge.
        let (cell, origin) = (grid.cell_size(), bbox.min);
        let mut solids: Vec<DVec2> = (0..12)
            .flat_map(|cy| (0..12).map(move |cx| DVec2::new(cx as f64, cy as f64)))
            .map(|c| origin + (c + 1.5) * cell)
            .collect();
        let edge = origin + DVec2::new(6.0 * cell.x - 1e-6, 6.5 * cell.y);
        solids.push(edge);
        let last = solids.len() - 1;
        let mut lists = SolidNeighbours::default();
        let check = |lists: &SolidNeighbours, solids: &[DVec2], what: &str| {
            for (k, &x) in solids.iter().enumerate() {
                let support = 2.0 * h;
                let from_grid = record(|f| grid.for_each_within(&particles.pos, x, support, f));
                let from_list = record(|f| lists.for_each_within(&stage, k, x, support, f));
                assert_eq!(from_list, from_grid, "{what}: solid {k} at {x}");
            }
        };
        let made = |lists: &SolidNeighbours, solids: &[DVec2]| lists.made_at == solids;
        assert!(lists.refresh(&stage, &solids));
        assert!(made(&lists, &solids));
        check(&lists, &solids, "made");
        assert!(solids.iter().any(|&x| {
            record(|f| grid.for_each_within(&particles.pos, x, 2.0 * h, f)).len() > 10
        }));
        // All but the last move by s/5 a round: kept twice, made again at
        // 3s/5 > s/2.
        for round in 1..=3 {
            for x in &mut solids[..last] {
                *x += DVec2::new(0.2 * s, 0.0);
            }
            assert!(lists.refresh(&stage, &solids));
            assert_eq!(made(&lists, &solids), round == 3, "round {round}");
            check(&lists, &solids, "moved");
        }
        // The last one steps 2e-6 m into the next cell: made again.
        solids[last] += DVec2::new(2e-6, 0.0);
        assert!(lists.refresh(&stage, &solids));
        assert!(made(&lists, &solids));
        check(&lists, &solids, "across a cell");
        // Without the binning positions the lists refuse.
        let blind = Stage {
            reference: &[],
            ..stage
        };
        assert!(!lists.refresh(&blind, &solids));
    }

    /// Solid particles that do not move (a fixed wall) keep their lists
    /// stage after stage without being tested, and have them made again,
    /// from the new binning, once the grid is rebuilt.
    #[test]
    fn still_particles_keep_their_lists_until_the_grid_is_rebuilt() {
        let settings = FluidSettings {
            dx: 0.01,
            ..FluidSettings::default()
        };
        let radius = 2.0 * settings.h() + settings.neighbour_skin_over_h * settings.h();
        let bbox = GridBox::new(DVec2::splat(-0.1), DVec2::splat(0.5));
        let water = |shift: f64| -> Vec<DVec2> {
            (0..400u64)
                .map(|k| DVec2::new((k % 20) as f64, (k / 20) as f64) * 0.01 + DVec2::splat(shift))
                .collect()
        };
        let wall: Vec<DVec2> = (0..25)
            .map(|k| DVec2::new(k as f64 * 0.008, -0.01))
            .collect();
        let stage_on = |grid: &CellGrid,
                        particles: &Particles,
                        reference: &[DVec2],
                        lists: &mut SolidNeighbours| {
            let pressure = vec![0.0; particles.len()];
            let stage = Stage {
                time: 0.0,
                index: 0,
                particles,
                pressure: &pressure,
                grid,
                bbox: &bbox,
                settings: &settings,
                previous_accel: &[],
                reference,
            };
            assert!(lists.refresh(&stage, &wall));
            wall.iter()
                .enumerate()
                .map(|(k, &x)| {
                    record(|f| lists.for_each_within(&stage, k, x, 2.0 * settings.h(), f))
                })
                .collect::<Vec<Calls>>()
        };
        let (first, second) = (water(0.0), water(0.004));
        let grid1 = CellGrid::build(bbox, radius, &first).unwrap();
        let p1 = Particles::uniform(first.clone(), vec![DVec2::ZERO; 400], 1000.0, 0.1);
        let mut lists = SolidNeighbours::default();
        let made = stage_on(&grid1, &p1, &first, &mut lists);
        let candidates = lists.candidates.clone();
        assert!(made.iter().any(|calls| !calls.is_empty()));
        // The same grid: kept, the same pairs.
        assert_eq!(stage_on(&grid1, &p1, &first, &mut lists), made);
        assert_eq!(lists.candidates, candidates);
        // The water moved and was binned again: made anew from it, as the
        // grid query on the new binning finds them.
        let grid2 = CellGrid::build(bbox, radius, &second).unwrap();
        let p2 = Particles::uniform(second.clone(), vec![DVec2::ZERO; 400], 1000.0, 0.1);
        let again = stage_on(&grid2, &p2, &second, &mut lists);
        assert_ne!(lists.candidates, candidates);
        for (k, &x) in wall.iter().enumerate() {
            let from_grid = record(|f| grid2.for_each_within(&p2.pos, x, 2.0 * settings.h(), f));
            assert_eq!(again[k], from_grid, "wall particle {k}");
        }
    }
}
