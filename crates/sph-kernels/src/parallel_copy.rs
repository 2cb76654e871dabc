//! A per-particle array copied in parallel chunks.

use rayon::prelude::*;

/// Particles per task of [`parallel_copy`].
const CHUNK: usize = 4096;

/// `dst ← src`, resizing `dst`, in parallel chunks: a serial copy of a
/// particle array is a few per cent of a stage on two threads.
pub fn parallel_copy<T: Copy + Default + Send + Sync>(dst: &mut Vec<T>, src: &[T]) {
    dst.resize(src.len(), T::default());
    dst.par_chunks_mut(CHUNK)
        .zip(src.par_chunks(CHUNK))
        .for_each(|(d, s)| d.copy_from_slice(s));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn copies_and_resizes_both_ways() {
        let src: Vec<u32> = (0..10_000).collect();
        let mut dst = vec![7; 3];
        parallel_copy(&mut dst, &src);
        assert_eq!(dst, src);
        parallel_copy(&mut dst, &src[..5]);
        assert_eq!(dst, [0, 1, 2, 3, 4]);
    }
}
