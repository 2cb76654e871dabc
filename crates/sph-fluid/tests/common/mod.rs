//! Helpers shared by the fluid's integration tests.
#![allow(dead_code)]

use sph_fluid::kernels::DVec2;

/// Square-lattice points at spacing `dx` with `|p| ≤ radius − dx/2`,
/// centred on the origin.
pub fn disc(radius: f64, dx: f64) -> Vec<DVec2> {
    let n = (radius / dx).ceil() as i64 + 1;
    let mut out = Vec::new();
    for j in -n..=n {
        for i in -n..=n {
            let p = DVec2::new(i as f64, j as f64) * dx;
            if p.length() <= radius - 0.5 * dx {
                out.push(p);
            }
        }
    }
    out
}

/// A `side × side` lattice filling `[0, side·dx)²`, points at cell centres.
pub fn square(side: usize, dx: f64) -> Vec<DVec2> {
    (0..side * side)
        .map(|k| DVec2::new((k % side) as f64 + 0.5, (k / side) as f64 + 0.5) * dx)
        .collect()
}

/// A deterministic pseudo-random number in [−1, 1) from an integer (SplitMix64).
pub fn noise(k: u64) -> f64 {
    let mut z = k.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}
