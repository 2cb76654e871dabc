//! Eq. 17's inertial term with the current evaluation's fluid accelerations
//! ([`crate::force_law::Eq17Acceleration::Consistent`]).

use crate::bodies::SolidChunk;
use crate::force_law::consistent_acceleration;
use glam::DVec2;
use sph_fluid::{HookError, Stage};

/// One solid–fluid pair's share of Eq. 17's inertial term, left until the
/// fluid particle's acceleration is known.
#[derive(Debug, Clone, Copy)]
pub(crate) struct InertialShare {
    /// The solid particle, as an offset into its chunk.
    pub b: u32,
    /// The fluid particle.
    pub i: u32,
    /// `m_b W_bi/ρ_i`: the pair's share of `s_i`.
    pub q: f64,
    /// The `b` of the pair's `(b − a_i)`: gravity as printed, the solid
    /// particle's acceleration in the relative form.
    pub reference: DVec2,
}

/// Solves every fluid particle with shares for its acceleration
/// ([`consistent_acceleration`]), `dvel` holding everything else on it
/// (`A_i`) on entry and `a_i` on return, and adds each pair's inertial term
/// `m_i q (b_b − a_i)` to its solid particle's force (`b_b` the share's
/// reference, `body_force` gravity).
///
/// Each chunk's `inertia` holds its shares, `forces` its solid particles'
/// forces; `weights` (`s_i` and `Σ q (b_b − b)` per fluid particle) is a
/// buffer of zeros, left zero. In a fixed order (chunks in
/// particle order), so the threads do not change the sums. On `s_i ≥ 1`
/// returns the first such `(i, s_i)`, the forces untouched.
pub(crate) fn add_consistent_inertia(
    chunks: &mut [SolidChunk],
    mass: &[f64],
    body_force: DVec2,
    dvel: &mut [DVec2],
    weights: &mut Vec<(f64, DVec2)>,
) -> Result<(), (usize, f64)> {
    weights.resize(dvel.len(), (0.0, DVec2::ZERO));
    for chunk in chunks.iter() {
        for share in &chunk.inertia {
            let w = &mut weights[share.i as usize];
            w.0 += share.q;
            // Exactly zero for the printed form, whose reference is gravity.
            w.1 += share.q * (share.reference - body_force);
        }
    }
    let mut singular = None;
    for chunk in chunks.iter() {
        for share in &chunk.inertia {
            let i = share.i as usize;
            // The first visit solves and clears; s_i = 0 leaves A_i as it is.
            let (s, offset) = std::mem::take(&mut weights[i]);
            if s != 0.0 {
                match consistent_acceleration(dvel[i], s, body_force, offset) {
                    Some(a) => dvel[i] = a,
                    None => singular = singular.or(Some((i, s))),
                }
            }
        }
    }
    if let Some(bad) = singular {
        return Err(bad);
    }
    for chunk in chunks.iter_mut() {
        for share in &chunk.inertia {
            let i = share.i as usize;
            chunk.forces[share.b as usize] += mass[i] * share.q * (share.reference - dvel[i]);
        }
    }
    Ok(())
}

/// The error of a consistent Eq. 17 that has no solution at fluid particle
/// `i` (`s_i ≥ 1`, see [`consistent_acceleration`]).
pub(crate) fn singular_inertia(i: usize, s_i: f64, stage: &Stage<'_>) -> HookError {
    let p = stage.particles.pos[i];
    format!(
        "Eq. 17 with the consistent acceleration has no solution at fluid particle {i} \
         at ({:.6}, {:.6}) m: its weight s_i = Σ m_b W_bi/ρ_i = {s_i:.3} is not below 1 \
         (the particle is inside a solid's lattice)",
        p.x, p.y
    )
    .into()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn chunk(range: std::ops::Range<usize>, shares: Vec<InertialShare>) -> SolidChunk {
        let n = range.len();
        SolidChunk {
            range,
            forces: vec![DVec2::ZERO; n],
            inertia: shares,
            ..SolidChunk::default()
        }
    }

    /// The solved `a_i` satisfies Eq. 17's balance `a_i = A_i − s_i (b − a_i)`
    /// with `s_i` summed over every chunk, and what the fluid gains the solids
    /// lose: `Σ_b F_b + Σ_i m_i (a_i − A_i) = 0` (the term is a pair force).
    #[test]
    fn solved_accelerations_balance_and_the_pair_forces_cancel() {
        let g = DVec2::new(0.0, -9.81);
        let share = |b, i, q| InertialShare {
            b,
            i,
            q,
            reference: g,
        };
        // Fluid particle 1 is near solids in both chunks, 3 in one, 0 and 2 in none.
        let mut chunks = vec![
            chunk(
                0..2,
                vec![share(0, 1, 0.05), share(1, 1, 0.08), share(1, 3, 0.11)],
            ),
            chunk(2..3, vec![share(0, 1, 0.04)]),
        ];
        let rest = vec![
            DVec2::new(1.0, 2.0),
            DVec2::new(-30.0, 250.0),
            DVec2::new(0.5, 0.0),
            DVec2::new(4.0, -7.0),
        ];
        let mass = [0.1, 0.2, 0.3, 0.4];
        let mut dvel = rest.clone();
        let mut weights = Vec::new();
        add_consistent_inertia(&mut chunks, &mass, g, &mut dvel, &mut weights).unwrap();
        assert!(
            weights.iter().all(|w| w.0 == 0.0 && w.1 == DVec2::ZERO),
            "the buffer is left zero"
        );
        assert_eq!(
            (dvel[0], dvel[2]),
            (rest[0], rest[2]),
            "no shares, no change"
        );
        for (i, s) in [(1, 0.05 + 0.08 + 0.04), (3, 0.11)] {
            let balance = rest[i] - s * (g - dvel[i]);
            assert_relative_eq!(dvel[i].x, balance.x, max_relative = 1e-14);
            assert_relative_eq!(dvel[i].y, balance.y, max_relative = 1e-14);
        }
        let on_solids: DVec2 = chunks.iter().flat_map(|c| c.forces.iter()).sum();
        let on_fluid: DVec2 = (0..4).map(|i| mass[i] * (dvel[i] - rest[i])).sum();
        let sum = on_solids + on_fluid;
        assert!(sum.length() < 1e-13 * on_fluid.length(), "{sum}");
    }

    /// A fluid particle with nothing but the body force on it (`A_i = b`,
    /// free fall) keeps `a_i = b`, and the term loads nothing: `b − a_i = 0`.
    #[test]
    fn free_fall_gets_no_inertial_load() {
        let g = DVec2::new(0.0, -9.81);
        let mut chunks = vec![chunk(
            0..1,
            vec![InertialShare {
                b: 0,
                i: 0,
                q: 0.2,
                reference: g,
            }],
        )];
        let mut dvel = vec![g];
        add_consistent_inertia(&mut chunks, &[0.1], g, &mut dvel, &mut Vec::new()).unwrap();
        assert_relative_eq!(dvel[0].y, g.y, max_relative = 1e-15);
        assert!(chunks[0].forces[0].length() < 1e-15);
    }

    /// `s_i ≥ 1` has no solution: the first such particle is named, the
    /// forces are left alone and the weights are cleared.
    #[test]
    fn a_weight_of_one_or_more_is_refused() {
        let g = DVec2::new(0.0, -9.81);
        let mut chunks = vec![chunk(
            0..1,
            vec![
                InertialShare {
                    b: 0,
                    i: 2,
                    q: 0.6,
                    reference: g,
                },
                InertialShare {
                    b: 0,
                    i: 2,
                    q: 0.4,
                    reference: g,
                },
            ],
        )];
        let mut dvel = vec![DVec2::ZERO; 3];
        let mut weights = Vec::new();
        let err = add_consistent_inertia(&mut chunks, &[0.1; 3], g, &mut dvel, &mut weights);
        assert_eq!(err, Err((2, 1.0)));
        assert_eq!(chunks[0].forces[0], DVec2::ZERO);
        assert!(weights.iter().all(|w| w.0 == 0.0));
        assert!(consistent_acceleration(DVec2::ZERO, 0.999, g, DVec2::ZERO).is_some());
    }

    /// The relative form (each share's reference the solid particle's
    /// acceleration): the solved `a_i` satisfies `a_i = A_i − Σ q (a_b − a_i)`
    /// and the pair forces still cancel; a fluid particle moving with the
    /// solids (`A_i` such that `a_i = a_b`) loads them with nothing.
    #[test]
    fn the_relative_form_balances_against_each_solids_acceleration() {
        let g = DVec2::new(0.0, -9.81);
        let (a1, a2) = (DVec2::new(0.3, -1.2), DVec2::new(-0.7, 2.5));
        let share = |b, i, q, reference| InertialShare { b, i, q, reference };
        let mut chunks = vec![
            chunk(0..2, vec![share(0, 0, 0.07, a1), share(1, 0, 0.05, a2)]),
            chunk(2..3, vec![share(0, 1, 0.2, a1)]),
        ];
        let rest = vec![DVec2::new(4.0, -3.0), a1];
        let mass = [0.1, 0.2];
        let mut dvel = rest.clone();
        add_consistent_inertia(&mut chunks, &mass, g, &mut dvel, &mut Vec::new()).unwrap();
        let balance = rest[0] - 0.07 * (a1 - dvel[0]) - 0.05 * (a2 - dvel[0]);
        assert_relative_eq!(dvel[0].x, balance.x, max_relative = 1e-14);
        assert_relative_eq!(dvel[0].y, balance.y, max_relative = 1e-14);
        assert_relative_eq!(dvel[1].x, a1.x, max_relative = 1e-14);
        assert_relative_eq!(dvel[1].y, a1.y, max_relative = 1e-14);
        assert!(chunks[1].forces[0].length() < 1e-15);
        let on_solids: DVec2 = chunks.iter().flat_map(|c| c.forces.iter()).sum();
        let on_fluid: DVec2 = (0..2).map(|i| mass[i] * (dvel[i] - rest[i])).sum();
        assert!((on_solids + on_fluid).length() < 1e-13 * on_fluid.length());
    }
}
