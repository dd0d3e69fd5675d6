//! Per-atom loops, on the step loop's pool (`pool.rs`) when it pays: one contiguous share of the atoms per
//! thread, the same at every pass. Each atom's update depends only on its own entries, so the split never
//! changes a bit; it only decides who computes what.

use super::pool::{pool, SharedMut};

/// Atoms per chunk of the serial loops.
const CHUNK: usize = 1024;
/// Below this many atoms a per-atom loop is too short to share.
const PARALLEL_MIN: usize = 4 * CHUNK;

/// Calls `body(first_index, a, b, c)` on matching chunks of three per-atom arrays of equal length; with
/// `bounds` (one more than the pool's threads, from 0 to the length), thread t takes `bounds[t]..bounds[t + 1]`,
/// else an equal share.
pub fn for_chunks3<A: Send, B: Send, C: Send>(a: &mut [A], b: &mut [B], c: &mut [C], bounds: Option<&[usize]>, body: impl Fn(usize, &mut [A], &mut [B], &mut [C]) + Sync) {
    assert!(a.len() == b.len() && b.len() == c.len());
    let n = a.len();
    // Read once: the shares below must all be cut for the same count (`Pool::threads`).
    let nt = pool().threads();
    if n < PARALLEL_MIN || nt <= 1 {
        for (k, ((a, b), c)) in a.chunks_mut(CHUNK).zip(b.chunks_mut(CHUNK)).zip(c.chunks_mut(CHUNK)).enumerate() {
            body(k * CHUNK, a, b, c);
        }
        return;
    }
    let (pa, pb, pc) = (SharedMut::new(a), SharedMut::new(b), SharedMut::new(c));
    pool().run_pinned(&|t| {
        let (s, e) = share_of(n, t, nt, bounds);
        // SAFETY: thread t alone takes elements s..e of each array, all within their common length n.
        unsafe { body(s, pa.chunk(s, e), pb.chunk(s, e), pc.chunk(s, e)) }
    });
}

/// Calls `body(first_index, a, b)` on matching chunks of two per-atom arrays of equal length (`bounds` as
/// for `for_chunks3`).
pub fn for_chunks2<A: Send, B: Send>(a: &mut [A], b: &mut [B], bounds: Option<&[usize]>, body: impl Fn(usize, &mut [A], &mut [B]) + Sync) {
    assert!(a.len() == b.len());
    let n = a.len();
    // Read once: the shares below must all be cut for the same count (`Pool::threads`).
    let nt = pool().threads();
    if n < PARALLEL_MIN || nt <= 1 {
        for (k, (a, b)) in a.chunks_mut(CHUNK).zip(b.chunks_mut(CHUNK)).enumerate() {
            body(k * CHUNK, a, b);
        }
        return;
    }
    let (pa, pb) = (SharedMut::new(a), SharedMut::new(b));
    pool().run_pinned(&|t| {
        let (s, e) = share_of(n, t, nt, bounds);
        // SAFETY: thread t alone takes elements s..e of each array, all within their common length n.
        unsafe { body(s, pa.chunk(s, e), pb.chunk(s, e)) }
    });
}

/// Share t of `nt`: from `bounds` when they fit (monotone, 0 to n, one per thread), else an equal share.
fn share_of(n: usize, t: usize, nt: usize, bounds: Option<&[usize]>) -> (usize, usize) {
    match bounds {
        Some(b) if b.len() == nt + 1 && b[0] == 0 && b[b.len() - 1] == n && b.windows(2).all(|w| w[0] <= w[1]) => (b[t], b[t + 1]),
        _ => share(n, t, nt),
    }
}

/// Bounds of `pool().threads()` shares of 0..n with about equal numbers of indices where `counts` holds
/// (the atoms a fix integrates), for `for_chunks2/3`.
pub fn balanced_bounds(n: usize, counts: impl Fn(usize) -> bool) -> Vec<usize> {
    let nt = pool().threads();
    let total = (0..n).filter(|&i| counts(i)).count();
    let mut bounds = vec![0];
    let mut seen = 0;
    for i in 0..n {
        if bounds.len() < nt && seen >= total * bounds.len() / nt.max(1) && seen > 0 {
            bounds.push(i);
        }
        seen += counts(i) as usize;
    }
    while bounds.len() < nt {
        bounds.push(n);
    }
    bounds.push(n);
    bounds
}

/// Calls `body(first_index, a)` on chunks of one per-atom array.
pub fn for_chunks1<A: Send>(a: &mut [A], body: impl Fn(usize, &mut [A]) + Sync) {
    let n = a.len();
    // Read once: the shares below must all be cut for the same count (`Pool::threads`).
    let nt = pool().threads();
    if n < PARALLEL_MIN || nt <= 1 {
        for (k, a) in a.chunks_mut(CHUNK).enumerate() {
            body(k * CHUNK, a);
        }
        return;
    }
    let pa = SharedMut::new(a);
    pool().run_pinned(&|t| {
        let (s, e) = share(n, t, nt);
        // SAFETY: thread t alone takes elements s..e, within the array's length n.
        unsafe { body(s, pa.chunk(s, e)) }
    });
}

/// `f` of each block of `CHUNK` indices of 0..n (the last one shorter), in block order: a reduction whose
/// blocks, and so whose result, are the same for any thread count.
pub fn map_blocks<R: Send + Copy + Default>(n: usize, f: impl Fn(std::ops::Range<usize>) -> R + Sync) -> Vec<R> {
    let nb = n.div_ceil(CHUNK);
    let mut out = vec![R::default(); nb];
    let block = |b: usize| f(b * CHUNK..((b + 1) * CHUNK).min(n));
    // Read once: the shares below must all be cut for the same count (`Pool::threads`).
    let nt = pool().threads();
    if n < PARALLEL_MIN || nt <= 1 {
        out.iter_mut().enumerate().for_each(|(b, o)| *o = block(b));
        return out;
    }
    let po = SharedMut::new(&mut out);
    pool().run_pinned(&|t| {
        let (s, e) = share(nb, t, nt);
        // SAFETY: thread t alone takes blocks s..e, within the nb results.
        for (o, b) in unsafe { po.chunk(s, e) }.iter_mut().zip(s..e) {
            *o = block(b);
        }
    });
    out
}

/// Whether `pred` holds for any index in 0..n (the rebuild check), shared over the pool on large systems.
pub fn any_index(n: usize, pred: impl Fn(usize) -> bool + Sync) -> bool {
    // Read once: the shares below must all be cut for the same count (`Pool::threads`).
    let nt = pool().threads();
    if n < PARALLEL_MIN || nt <= 1 {
        return any_in(0..n, &pred);
    }
    let found = std::sync::atomic::AtomicBool::new(false);
    pool().run_pinned(&|t| {
        let (s, e) = share(n, t, nt);
        if any_in(s..e, &pred) {
            found.store(true, std::sync::atomic::Ordering::Relaxed);
        }
    });
    found.into_inner()
}

/// Thread t's contiguous share of n atoms: the same atoms in every per-atom pass, so they stay in its core's
/// cache (chunks handed to whichever thread was free moved atoms between the cores' caches at every pass).
fn share(n: usize, t: usize, nt: usize) -> (usize, usize) {
    (n * t / nt, n * (t + 1) / nt)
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
