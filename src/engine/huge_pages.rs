//! Large allocations on transparent huge pages: the global allocator of the `sablier` binary.
//!
//! Why: on scenes of 10^6 atoms the per-atom arrays and the pair list span hundreds of megabytes, and the force
//! pass reads each partner from a dozen places along them (the rows of the next two bin layers up, in LAMMPS's
//! sort order). With 4 KiB pages that is more pages than the TLB holds. This machine's kernel (like Debian's
//! default) gives huge pages only to memory that asks for them (`transparent_hugepage/enabled` = `madvise`), so
//! allocations of at least `MIN_BYTES` are advised `MADV_HUGEPAGE` right after the system allocator returns
//! them, before they are first touched. Measured on the 10^6-atom box (one thread, tap from the shipped packing,
//! 100 steps, alternating runs): see reference/bench.md. Smaller scenes allocate nothing that large and run as before.
//!
//! The advice is only advice: where the kernel declines (THP `never`, no free huge page) memory stays as it was.
//! Nothing computed depends on it.

use std::alloc::{GlobalAlloc, Layout, System};

/// The system allocator, asking for huge pages for blocks of `MIN_BYTES` or more.
pub struct HugePages;

/// A huge page on x86-64 Linux.
const HUGE_PAGE: usize = 2 << 20;
/// Blocks below this stay on normal pages: a block spans at least one whole huge page only from 2 MiB, and small
/// scenes (10^4 atoms: 1.7 MB of pair history, the largest array) should not change at all.
const MIN_BYTES: usize = 4 << 20;

#[cfg(target_os = "linux")]
fn advise(p: *mut u8, len: usize) {
    let start = (p as usize).next_multiple_of(HUGE_PAGE);
    let end = (p as usize + len) / HUGE_PAGE * HUGE_PAGE;
    if end > start {
        // SAFETY: [start, end) lies inside the block just returned by the system allocator (mapped, ours);
        // madvise with MADV_HUGEPAGE changes no content and its failure is harmless, so the result is ignored.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_p: *mut u8, _len: usize) {}

// SAFETY: every call is forwarded to `System` with the caller's arguments; `advise` only adds a hint on the
// returned block's interior.
unsafe impl GlobalAlloc for HugePages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if layout.size() >= MIN_BYTES && !p.is_null() {
            advise(p, layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if layout.size() >= MIN_BYTES && !p.is_null() {
            advise(p, layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) }
    }

    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, layout, new_size) };
        if new_size >= MIN_BYTES && !q.is_null() {
            advise(q, new_size);
        }
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blocks above and below the threshold come back usable, zeroed when asked, and keep their contents when
    /// grown and shrunk across it (realloc may move them; the advice must then follow the new block).
    #[test]
    fn blocks_across_the_threshold_keep_their_contents() {
        let a = HugePages;
        for &(size, grown) in &[(4096usize, MIN_BYTES + 12345), (MIN_BYTES, 3 * MIN_BYTES), (MIN_BYTES + 1, 100)] {
            let layout = Layout::from_size_align(size, 64).unwrap();
            unsafe {
                let p = a.alloc_zeroed(layout);
                assert!(!p.is_null());
                let s = std::slice::from_raw_parts_mut(p, size);
                assert!(s.iter().all(|&b| b == 0), "alloc_zeroed of {size} bytes");
                for (k, b) in s.iter_mut().enumerate() {
                    *b = (k % 251) as u8;
                }
                let q = a.realloc(p, layout, grown);
                assert!(!q.is_null());
                let kept = size.min(grown);
                let t = std::slice::from_raw_parts(q, kept);
                assert!(t.iter().enumerate().all(|(k, &b)| b == (k % 251) as u8), "realloc {size} -> {grown}");
                a.dealloc(q, Layout::from_size_align(grown, 64).unwrap());
            }
        }
    }
}
