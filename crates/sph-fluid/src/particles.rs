//! Fluid particle state: one array per field.

use glam::DVec2;
use sph_kernels::Permutation;

/// The fluid particles, one array per field (structure of arrays).
///
/// The ODE state is position, velocity and density; mass is constant; `id`
/// is a stable name that survives the reordering by cell.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Stable particle names, `0..n` at creation.
    pub id: Vec<u32>,
    /// Positions, m.
    pub pos: Vec<DVec2>,
    /// Velocities, m/s.
    pub vel: Vec<DVec2>,
    /// Densities, kg/m³.
    pub rho: Vec<f64>,
    /// Masses, kg (per metre of span in 2D).
    pub mass: Vec<f64>,
}

impl Particles {
    /// Particles at `pos` with velocity `vel`, density `rho0` and equal mass `mass`.
    pub fn uniform(pos: Vec<DVec2>, vel: Vec<DVec2>, rho0: f64, mass: f64) -> Self {
        let n = pos.len();
        Self {
            id: (0..n as u32).collect(),
            pos,
            vel,
            rho: vec![rho0; n],
            mass: vec![mass; n],
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Checks that all arrays have the same length, naming the first that does not.
    pub fn check_lengths(&self) -> Result<(), String> {
        let n = self.pos.len();
        for (name, len) in [
            ("id", self.id.len()),
            ("vel", self.vel.len()),
            ("rho", self.rho.len()),
            ("mass", self.mass.len()),
        ] {
            if len != n {
                return Err(format!("{name} has {len} entries but pos has {n}"));
            }
        }
        Ok(())
    }

    /// Reorders every array by `perm`.
    pub fn permute(&mut self, perm: &Permutation) {
        let mut scratch_v = Vec::new();
        perm.apply(&mut self.pos, &mut scratch_v);
        perm.apply(&mut self.vel, &mut scratch_v);
        let mut scratch_f = Vec::new();
        perm.apply(&mut self.rho, &mut scratch_f);
        perm.apply(&mut self.mass, &mut scratch_f);
        let mut scratch_u = Vec::new();
        perm.apply(&mut self.id, &mut scratch_u);
    }

    /// Total linear momentum `Σ m u`, summed in index order.
    pub fn momentum(&self) -> DVec2 {
        self.mass.iter().zip(&self.vel).map(|(&m, &u)| m * u).sum()
    }

    /// Total kinetic energy `Σ ½ m |u|²`.
    pub fn kinetic_energy(&self) -> f64 {
        self.mass
            .iter()
            .zip(&self.vel)
            .map(|(&m, u)| 0.5 * m * u.length_squared())
            .sum()
    }

    /// Total mass.
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }
}
