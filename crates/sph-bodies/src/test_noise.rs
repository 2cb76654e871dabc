//! Reproducible noise for the unit tests.

/// A reproducible number in [−1, 1) for each `k`.
pub(crate) fn noise(k: u64) -> f64 {
    let x = k
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((x >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}
