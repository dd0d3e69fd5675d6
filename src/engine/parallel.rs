//! Per-atom loops over fixed chunks, on the rayon pool when it pays. Each atom's update depends only on
//! its own entries, so the chunking never changes a bit; it only decides who computes what.

use rayon::prelude::*;

/// Atoms per chunk: large enough that scheduling is negligible next to the work.
const CHUNK: usize = 1024;
/// Below this many atoms a per-atom loop is too short to share.
const PARALLEL_MIN: usize = 4 * CHUNK;

/// Calls `body(first_index, a, b, c)` on matching chunks of three per-atom arrays of equal length.
pub fn for_chunks3<A: Send, B: Send, C: Send>(a: &mut [A], b: &mut [B], c: &mut [C], body: impl Fn(usize, &mut [A], &mut [B], &mut [C]) + Sync) {
    debug_assert!(a.len() == b.len() && b.len() == c.len());
    if a.len() < PARALLEL_MIN || rayon::current_num_threads() <= 1 {
        for (k, ((a, b), c)) in a.chunks_mut(CHUNK).zip(b.chunks_mut(CHUNK)).zip(c.chunks_mut(CHUNK)).enumerate() {
            body(k * CHUNK, a, b, c);
        }
    } else {
        a.par_chunks_mut(CHUNK).zip(b.par_chunks_mut(CHUNK)).zip(c.par_chunks_mut(CHUNK)).enumerate().for_each(|(k, ((a, b), c))| body(k * CHUNK, a, b, c));
    }
}

/// Calls `body(first_index, a, b)` on matching chunks of two per-atom arrays of equal length.
pub fn for_chunks2<A: Send, B: Send>(a: &mut [A], b: &mut [B], body: impl Fn(usize, &mut [A], &mut [B]) + Sync) {
    debug_assert!(a.len() == b.len());
    if a.len() < PARALLEL_MIN || rayon::current_num_threads() <= 1 {
        for (k, (a, b)) in a.chunks_mut(CHUNK).zip(b.chunks_mut(CHUNK)).enumerate() {
            body(k * CHUNK, a, b);
        }
    } else {
        a.par_chunks_mut(CHUNK).zip(b.par_chunks_mut(CHUNK)).enumerate().for_each(|(k, (a, b))| body(k * CHUNK, a, b));
    }
}
