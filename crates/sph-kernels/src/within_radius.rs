//! Which candidates from the grid lie within the list radius: the inner loop
//! of the neighbour-list build, as a scalar loop and as AVX2 lanes that keep
//! the same candidates in the same order.
//!
//! Both compute `d = p_i − x_j` and `d_x d_x + d_y d_y` with the same
//! operations (a multiply, a multiply, an add; Rust does not fuse them), so
//! they agree bit for bit on every comparison, NaN included (never within).
//! The lanes test four consecutive candidates at once and pack the kept ones
//! to the front with one shuffle from a table, where the scalar loop writes
//! every candidate and advances past the kept ones.

use glam::DVec2;

/// How many entries past the count it returns an append may overwrite
/// (four would do; eight leaves room for wider lanes):
/// `slots` must hold `candidates.len() + SLACK`.
pub(crate) const SLACK: usize = 8;

/// Appends to the front of `slots` every `j` of `candidates`, in order, with
/// `j ≠ own` and `|p_i − positions[j]|² < r2_max`, and returns how many
/// (the reference of the tests).
#[cfg(test)]
fn append_within(
    positions: &[DVec2],
    candidates: &[u32],
    pi: DVec2,
    own: u32,
    r2_max: f64,
    slots: &mut [u32],
) -> usize {
    let image = |d| d;
    append_within_image::<false>(
        positions,
        candidates,
        pi,
        own,
        r2_max,
        slots,
        &mut [],
        image,
    )
    .0
}

/// [`append_within`] for the separations `image(p_i − x_j)` (a periodic
/// box's minimum image). With `SPLIT` the neighbours `j > own` go to
/// `slots` and the others to `lower`, each in order, and the two counts
/// come back; without it every neighbour goes to `slots` (and the second
/// count is 0). `lower` must then hold as many as `slots`.
///
/// Branch-free: every candidate is written to the next free slot, which
/// only advances for a neighbour. A data-dependent branch here is
/// mispredicted for about a third of the candidates.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn append_within_image<const SPLIT: bool>(
    positions: &[DVec2],
    candidates: &[u32],
    pi: DVec2,
    own: u32,
    r2_max: f64,
    slots: &mut [u32],
    lower: &mut [u32],
    image: impl Fn(DVec2) -> DVec2,
) -> (usize, usize) {
    let slots = &mut slots[..candidates.len()];
    let (mut n, mut m) = (0, 0);
    if SPLIT {
        let lower = &mut lower[..candidates.len()];
        for &j in candidates {
            let d = image(pi - positions[j as usize]);
            let keep = (j != own) & (d.length_squared() < r2_max);
            slots[n] = j;
            lower[m] = j;
            n += usize::from(keep & (j > own));
            m += usize::from(keep & (j < own));
        }
        return (n, m);
    }
    for &j in candidates {
        let d = image(pi - positions[j as usize]);
        slots[n] = j;
        n += usize::from((j != own) & (d.length_squared() < r2_max));
    }
    (n, m)
}

/// For each 4-bit keep mask, the lanes to move to the front, in order.
#[cfg(target_arch = "x86_64")]
static PACK_4: [[i32; 4]; 16] = pack_table();

#[cfg(target_arch = "x86_64")]
const fn pack_table() -> [[i32; 4]; 16] {
    let mut table = [[0; 4]; 16];
    let mut mask = 0;
    while mask < 16 {
        let (mut lane, mut n) = (0, 0);
        while lane < 4 {
            if mask & (1 << lane) != 0 {
                table[mask][n] = lane;
                n += 1;
            }
            lane += 1;
        }
        mask += 1;
    }
    table
}

/// [`append_within`] four candidates at a time in AVX2 where the four are
/// consecutive particles, as most are (the grid's cells hold runs of the
/// particles sorted by cell at the last reordering); other fours go through
/// the scalar loop. Consecutive particles' positions are two plain loads; a
/// gather instead was twice as slow as the scalar loop on the Intel machine
/// of docs/perf-log/2026-12.md (step 16).
///
/// With `SPLIT`, as for [`append_within_image`]: the neighbours `j > own`
/// to `slots`, the others to `lower`.
///
/// # Safety
/// The CPU must have AVX2, and `slots` (and with `SPLIT`, `lower`) must
/// hold `candidates.len() + SLACK`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(crate) unsafe fn append_within_avx2<const SPLIT: bool>(
    positions: &[DVec2],
    candidates: &[u32],
    pi: DVec2,
    own: u32,
    r2_max: f64,
    slots: &mut [u32],
    lower: &mut [u32],
) -> (usize, usize) {
    use std::arch::x86_64::*;
    assert!(slots.len() >= candidates.len() + SLACK);
    assert!(!SPLIT || lower.len() >= candidates.len() + SLACK);
    let pxy = _mm256_setr_pd(pi.x, pi.y, pi.x, pi.y);
    let r2 = _mm256_set1_pd(r2_max);
    let own4 = _mm_set1_epi32(own as i32);
    let steps = _mm_setr_epi32(0, 1, 2, 3);
    // The scalar loop for candidates the lanes do not take, appended at
    // `(n, m)`.
    let scalar = |cands: &[u32], slots: &mut [u32], lower: &mut [u32], (n, m): (usize, usize)| {
        let lower = if SPLIT { &mut lower[m..] } else { &mut [] };
        let image = |d| d;
        let (a, b) = append_within_image::<SPLIT>(
            positions,
            cands,
            pi,
            own,
            r2_max,
            &mut slots[n..],
            lower,
            image,
        );
        (n + a, m + b)
    };
    let (mut n, mut m) = (0, 0);
    let mut fours = candidates.chunks_exact(4);
    for four in &mut fours {
        let first = four[0] as usize;
        // SAFETY: AVX2 is guaranteed by the caller, and the load reads the
        // four candidates.
        let (j, consecutive) = unsafe {
            let j = _mm_loadu_si128(four.as_ptr() as *const __m128i);
            let run = _mm_add_epi32(_mm_set1_epi32(four[0] as i32), steps);
            (j, _mm_movemask_epi8(_mm_cmpeq_epi32(j, run)) == 0xFFFF)
        };
        let Some(run) = positions.get(first..first + 4).filter(|_| consecutive) else {
            (n, m) = scalar(four, slots, lower, (n, m));
            continue;
        };
        // SAFETY: AVX2 as above; the loads read the four positions of
        // `run`; the stores write four slots at `n ≤` (and `m ≤`) the
        // candidates seen, inside the slack asserted above.
        unsafe {
            let xy = run.as_ptr() as *const f64;
            let d01 = _mm256_sub_pd(pxy, _mm256_loadu_pd(xy));
            let d23 = _mm256_sub_pd(pxy, _mm256_loadu_pd(xy.add(4)));
            // [|d0|², |d2|², |d1|², |d3|²], each `d_x d_x + d_y d_y`, then
            // in candidate order.
            let sums = _mm256_hadd_pd(_mm256_mul_pd(d01, d01), _mm256_mul_pd(d23, d23));
            let d2 = _mm256_permute4x64_pd::<0b11_01_10_00>(sums);
            let near = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(d2, r2)) as usize;
            let same = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(j, own4))) as usize;
            let keep = near & !same & 0xF;
            // Particle indices are below 2³¹ (the list's count is a `u32`
            // and the grid's below it), so the signed compare is `j > own`.
            let above = if SPLIT {
                _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(j, own4))) as usize
            } else {
                0xF
            };
            let (up, down) = (keep & above, keep & !above);
            let order = _mm_loadu_si128(PACK_4[up].as_ptr() as *const __m128i);
            let packed = _mm_castps_si128(_mm_permutevar_ps(_mm_castsi128_ps(j), order));
            _mm_storeu_si128(slots.as_mut_ptr().add(n) as *mut __m128i, packed);
            n += up.count_ones() as usize;
            if SPLIT {
                let order = _mm_loadu_si128(PACK_4[down].as_ptr() as *const __m128i);
                let packed = _mm_castps_si128(_mm_permutevar_ps(_mm_castsi128_ps(j), order));
                _mm_storeu_si128(lower.as_mut_ptr().add(m) as *mut __m128i, packed);
                m += down.count_ones() as usize;
            }
        }
    }
    scalar(fours.remainder(), slots, lower, (n, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Candidates around a point: some inside the radius, some outside, one
    /// at exactly the radius, the particle itself, a NaN position, repeats,
    /// scattered and in runs of consecutive particles (the lanes' fast
    /// path), the special ones in both.
    fn scene() -> (Vec<DVec2>, Vec<u32>, DVec2, f64) {
        let positions: Vec<DVec2> = (0..64)
            .map(|k| {
                let t = k as f64;
                DVec2::new((0.37 * t).sin() * 1.5, (0.91 * t).cos() * 1.5)
            })
            .chain([DVec2::new(1.5, 0.0), DVec2::NAN])
            .collect();
        let mut candidates = vec![65, 64, 5];
        candidates.extend(0..20);
        candidates.extend((0..41u32).map(|k| (k * 7) % 64));
        candidates.extend(58..66);
        candidates.extend(30..39);
        (positions, candidates, DVec2::ZERO, 1.5 * 1.5)
    }

    fn scalar(positions: &[DVec2], c: &[u32], pi: DVec2, own: u32, r2: f64) -> Vec<u32> {
        let mut slots = vec![0; c.len()];
        let n = append_within(positions, c, pi, own, r2, &mut slots);
        slots.truncate(n);
        slots
    }

    #[test]
    fn the_scalar_append_keeps_the_candidates_within_in_order() {
        let (positions, candidates, pi, r2) = scene();
        let expected: Vec<u32> = candidates
            .iter()
            .copied()
            .filter(|&j| j != 5 && (pi - positions[j as usize]).length_squared() < r2)
            .collect();
        assert!(expected.len() > 5 && expected.len() < candidates.len() - 5);
        assert!(
            candidates[..2] == [65, 64] && !expected.contains(&64) && !expected.contains(&65),
            "a NaN position and one exactly at the radius are outside"
        );
        assert_eq!(scalar(&positions, &candidates, pi, 5, r2), expected);
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    #[cfg_attr(
        not(host_avx2),
        ignore = "this CPU has no AVX2: the AVX2 append cannot run here"
    )]
    fn the_lanes_keep_what_the_scalar_loop_keeps() {
        assert!(
            is_x86_feature_detected!("avx2"),
            "built on a CPU with AVX2, run on one without"
        );
        let (positions, candidates, pi, r2) = scene();
        for (start, len) in (0..4).flat_map(|s| (0..=candidates.len() - s).map(move |l| (s, l))) {
            let c = &candidates[start..start + len];
            for own in [5, 64, 1000] {
                let expected = scalar(&positions, c, pi, own, r2);
                let mut slots = vec![u32::MAX; len + SLACK];
                // SAFETY: AVX2 detected; the candidates index `positions`.
                let (n, _) = unsafe {
                    append_within_avx2::<false>(&positions, c, pi, own, r2, &mut slots, &mut [])
                };
                assert_eq!(&slots[..n], expected, "candidates {start}..+{len}");
                // Split: `j > own` then `j < own`, each in order, from
                // the lanes and from the scalar loop alike.
                let (up, down): (Vec<u32>, Vec<u32>) = expected.iter().partition(|&&j| j > own);
                let mut lower = vec![u32::MAX; len + SLACK];
                // SAFETY: as above; `lower` holds the candidates and the slack.
                let (a, b) = unsafe {
                    append_within_avx2::<true>(&positions, c, pi, own, r2, &mut slots, &mut lower)
                };
                assert_eq!(
                    (&slots[..a], &lower[..b]),
                    (&up[..], &down[..]),
                    "split {start}..+{len}"
                );
                let (mut s2, mut l2) = (vec![0; len], vec![0; len]);
                let (a, b) = append_within_image::<true>(
                    &positions,
                    c,
                    pi,
                    own,
                    r2,
                    &mut s2,
                    &mut l2,
                    |d| d,
                );
                assert_eq!(
                    (&s2[..a], &l2[..b]),
                    (&up[..], &down[..]),
                    "scalar split {start}..+{len}"
                );
            }
        }
    }
}
