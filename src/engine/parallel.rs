//! Per-atom loops over fixed chunks, on the step loop's pool (`pool.rs`) when it pays. Each atom's update
//! depends only on its own entries, so the chunking never changes a bit; it only decides who computes what.

use super::pool::{pool, SharedMut};

/// Atoms per chunk: large enough that handing out a chunk is negligible next to its work.
const CHUNK: usize = 1024;
/// Below this many atoms a per-atom loop is too short to share.
const PARALLEL_MIN: usize = 4 * CHUNK;

/// Calls `body(first_index, a, b, c)` on matching chunks of three per-atom arrays of equal length.
pub fn for_chunks3<A: Send, B: Send, C: Send>(a: &mut [A], b: &mut [B], c: &mut [C], body: impl Fn(usize, &mut [A], &mut [B], &mut [C]) + Sync) {
    assert!(a.len() == b.len() && b.len() == c.len());
    let n = a.len();
    if n < PARALLEL_MIN || pool().threads() <= 1 {
        for (k, ((a, b), c)) in a.chunks_mut(CHUNK).zip(b.chunks_mut(CHUNK)).zip(c.chunks_mut(CHUNK)).enumerate() {
            body(k * CHUNK, a, b, c);
        }
        return;
    }
    let (pa, pb, pc) = (SharedMut::new(a), SharedMut::new(b), SharedMut::new(c));
    pool().run(n.div_ceil(CHUNK), &|k| {
        let (s, e) = (k * CHUNK, ((k + 1) * CHUNK).min(n));
        // SAFETY: task k alone takes elements s..e of each array, all within their common length n.
        unsafe { body(s, pa.chunk(s, e), pb.chunk(s, e), pc.chunk(s, e)) }
    });
}

/// Calls `body(first_index, a, b)` on matching chunks of two per-atom arrays of equal length.
pub fn for_chunks2<A: Send, B: Send>(a: &mut [A], b: &mut [B], body: impl Fn(usize, &mut [A], &mut [B]) + Sync) {
    assert!(a.len() == b.len());
    let n = a.len();
    if n < PARALLEL_MIN || pool().threads() <= 1 {
        for (k, (a, b)) in a.chunks_mut(CHUNK).zip(b.chunks_mut(CHUNK)).enumerate() {
            body(k * CHUNK, a, b);
        }
        return;
    }
    let (pa, pb) = (SharedMut::new(a), SharedMut::new(b));
    pool().run(n.div_ceil(CHUNK), &|k| {
        let (s, e) = (k * CHUNK, ((k + 1) * CHUNK).min(n));
        // SAFETY: task k alone takes elements s..e of each array, all within their common length n.
        unsafe { body(s, pa.chunk(s, e), pb.chunk(s, e)) }
    });
}

/// Whether `pred` holds for any index in 0..n (the rebuild check), shared over the pool on large systems.
pub fn any_index(n: usize, pred: impl Fn(usize) -> bool + Sync) -> bool {
    if n < PARALLEL_MIN || pool().threads() <= 1 {
        return any_in(0..n, &pred);
    }
    let found = std::sync::atomic::AtomicBool::new(false);
    pool().run(n.div_ceil(CHUNK), &|k| {
        if !found.load(std::sync::atomic::Ordering::Relaxed) && any_in(k * CHUNK..((k + 1) * CHUNK).min(n), &pred) {
            found.store(true, std::sync::atomic::Ordering::Relaxed);
        }
    });
    found.into_inner()
}

/// Whether `pred` holds in `range`: tested without a branch per index, a block of indices at a time, stopping
/// after the first block where it holds. The answer is almost always no (the rebuild check every step), and
/// a short-circuiting test per atom cost a branch and a loop exit per atom (5 % of a step, perf).
#[inline]
fn any_in(range: std::ops::Range<usize>, pred: &impl Fn(usize) -> bool) -> bool {
    const BLOCK: usize = 64;
    let mut s = range.start;
    while s < range.end {
        let e = (s + BLOCK).min(range.end);
        if (s..e).fold(false, |acc, i| acc | pred(i)) {
            return true;
        }
        s = e;
    }
    false
}
