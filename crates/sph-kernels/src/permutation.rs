//! Reordering per-particle arrays.

use rayon::prelude::*;

/// A reordering of particles: new index `k` holds old particle `order[k]`.
///
/// The fluid keeps its particles sorted by cell by applying the permutation
/// from [`crate::CellGrid::sorting_permutation`] to every per-particle array.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Permutation {
    order: Vec<u32>,
}

impl Permutation {
    /// Wraps an order; `order` must be a permutation of `0..order.len()`.
    pub fn from_order(order: Vec<u32>) -> Self {
        debug_assert!(is_permutation(&order), "not a permutation");
        Self { order }
    }

    /// The identity on `n` particles.
    pub fn identity(n: usize) -> Self {
        Self {
            order: (0..n as u32).collect(),
        }
    }

    /// `order[k]` is the old index of the particle now at `k`.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// True for the permutation of no particles.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// True when the permutation changes nothing.
    pub fn is_identity(&self) -> bool {
        self.order.iter().enumerate().all(|(k, &o)| k == o as usize)
    }

    /// The inverse: `inverse.order()[old] = new`.
    pub fn inverse(&self) -> Self {
        let mut inv = vec![0u32; self.order.len()];
        for (new, &old) in self.order.iter().enumerate() {
            inv[old as usize] = new as u32;
        }
        Self { order: inv }
    }

    /// `dst[k] = src[order[k]]`, reusing `dst`'s allocation.
    pub fn apply_into<T: Copy + Send + Sync>(&self, src: &[T], dst: &mut Vec<T>) {
        assert_eq!(
            src.len(),
            self.order.len(),
            "array length differs from the permutation"
        );
        dst.clear();
        dst.par_extend(self.order.par_iter().map(|&o| src[o as usize]));
    }

    /// Reorders `data` in place, using `scratch` as the temporary buffer.
    pub fn apply<T: Copy + Send + Sync>(&self, data: &mut Vec<T>, scratch: &mut Vec<T>) {
        self.apply_into(data, scratch);
        std::mem::swap(data, scratch);
    }
}

fn is_permutation(order: &[u32]) -> bool {
    let mut seen = vec![false; order.len()];
    order.iter().all(|&o| {
        let o = o as usize;
        o < seen.len() && !std::mem::replace(&mut seen[o], true)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apply_then_inverse_restores_the_data() {
        let p = Permutation::from_order(vec![2, 0, 3, 1]);
        let mut data = vec![10, 11, 12, 13];
        let mut scratch = Vec::new();
        p.apply(&mut data, &mut scratch);
        assert_eq!(data, vec![12, 10, 13, 11]);
        p.inverse().apply(&mut data, &mut scratch);
        assert_eq!(data, vec![10, 11, 12, 13]);
        assert!(!p.is_identity());
        assert!(Permutation::identity(5).is_identity());
    }
}
