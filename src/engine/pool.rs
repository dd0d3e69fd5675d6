//! The step loop's worker threads: a fixed pool whose workers spin between parallel sections instead of
//! sleeping (only after milliseconds of idleness do they nap).
//!
//! Why not rayon here: a step of the thesis decks takes 0.2-0.6 ms and has five parallel sections (the two
//! half-kicks, the rebuild check, the two sweeps of the force loop, the per-atom sums). Rayon's idle workers go to
//! sleep within microseconds and each section then pays a futex wake-up, which on this project's VM costs tens of
//! microseconds (measured: `--threads 2` ran at half the speed of one thread, at every size). These workers spin
//! (then yield) while the run goes on, so a section starts within a cache miss. Tasks are numbered and the
//! caller decides what each number computes, so the results never depend on which thread ran what.
//!
//! The pool is process-wide (`init` from `--threads`); with one thread `run` is a plain loop.

use std::cell::UnsafeCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;

/// A section's body, its lifetime erased while `run` waits for every worker to be done with it.
type Job = *const (dyn Fn(usize) + Sync);

struct Shared {
    /// Bumped by `run` to start a section (the job and task count are written before, with Release).
    epoch: AtomicUsize,
    /// Next task number to hand out in the current section.
    next: AtomicUsize,
    /// Workers that have finished the current section.
    done: AtomicUsize,
    /// A task panicked in a worker; `run` re-raises it.
    panicked: AtomicBool,
    ntasks: AtomicUsize,
    /// The current section is `run_pinned`: thread t runs task t, instead of taking the next free number.
    pinned: AtomicBool,
    job: UnsafeCell<Option<Job>>,
}

// SAFETY: `job` is written only by `run` while no worker reads it (between sections: every worker has counted
// itself done), and read by workers only after observing the new epoch (Acquire), which follows the write.
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

pub struct Pool {
    threads: usize,
    shared: &'static Shared,
}

static POOL: OnceLock<Pool> = OnceLock::new();

/// Starts the pool with `threads` threads in all (the caller's included). Later calls keep the first pool.
pub fn init(threads: usize) {
    POOL.get_or_init(|| Pool::new(threads.max(1)));
}

/// The process-wide pool (one thread if `init` was never called).
pub fn pool() -> &'static Pool {
    POOL.get_or_init(|| Pool::new(1))
}

/// Spins before a waiting thread starts yielding its core.
const SPINS: u32 = 1 << 14;
/// Yields before it starts sleeping in short naps: a worker idle for longer than a few milliseconds (between runs,
/// while output is written) stops holding its core; the next section then waits at most one nap for it.
const YIELDS: u32 = SPINS + 2000;
const NAP: std::time::Duration = std::time::Duration::from_micros(200);

impl Pool {
    fn new(threads: usize) -> Pool {
        let shared: &'static Shared = Box::leak(Box::new(Shared {
            epoch: AtomicUsize::new(0),
            next: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
            panicked: AtomicBool::new(false),
            ntasks: AtomicUsize::new(0),
            pinned: AtomicBool::new(false),
            job: UnsafeCell::new(None),
        }));
        for w in 1..threads {
            std::thread::Builder::new().name(format!("sablier-worker-{w}")).spawn(move || worker(shared, w)).expect("cannot start a worker thread");
        }
        Pool { threads, shared }
    }

    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Calls `f(k)` for every k in 0..ntasks, spread over the pool's threads, and returns when all are done.
    pub fn run(&self, ntasks: usize, f: &(dyn Fn(usize) + Sync)) {
        if self.threads == 1 || ntasks <= 1 {
            for k in 0..ntasks {
                f(k);
            }
            return;
        }
        self.section(ntasks, false, f);
    }

    /// Calls `f(t)` once on each thread t of the pool (the caller is thread 0) and returns when all are done:
    /// for work split in one share per thread that should stay on the same core from step to step (its atoms
    /// then stay in that core's cache).
    pub fn run_pinned(&self, f: &(dyn Fn(usize) + Sync)) {
        if self.threads == 1 {
            return f(0);
        }
        self.section(self.threads, true, f);
    }

    fn section(&self, ntasks: usize, pinned: bool, f: &(dyn Fn(usize) + Sync)) {
        let s = self.shared;
        // SAFETY: no worker reads `job` now (all counted themselves done in the previous section); the erased
        // lifetime is not outlived: this function waits below until every worker is done with `f`.
        unsafe {
            let job: Job = std::mem::transmute::<&(dyn Fn(usize) + Sync), &'static (dyn Fn(usize) + Sync)>(f);
            *s.job.get() = Some(job);
        }
        s.ntasks.store(ntasks, Ordering::Relaxed);
        s.pinned.store(pinned, Ordering::Relaxed);
        s.next.store(0, Ordering::Relaxed);
        s.done.store(0, Ordering::Relaxed);
        s.epoch.fetch_add(1, Ordering::Release);
        let mine = catch_unwind(AssertUnwindSafe(|| if pinned { f(0) } else { take_tasks(s, f) }));
        let workers = self.threads - 1;
        let mut spins = 0u32;
        while s.done.load(Ordering::Acquire) < workers {
            wait(&mut spins);
        }
        if let Err(p) = mine {
            std::panic::resume_unwind(p);
        }
        if s.panicked.swap(false, Ordering::Relaxed) {
            panic!("a worker thread panicked in a parallel section");
        }
    }
}

fn take_tasks(s: &Shared, f: &(dyn Fn(usize) + Sync)) {
    let n = s.ntasks.load(Ordering::Relaxed);
    loop {
        let k = s.next.fetch_add(1, Ordering::Relaxed);
        if k >= n {
            break;
        }
        f(k);
    }
}

fn wait(spins: &mut u32) {
    if *spins < SPINS {
        *spins += 1;
        std::hint::spin_loop();
    } else if *spins < YIELDS {
        *spins += 1;
        std::thread::yield_now();
    } else {
        std::thread::sleep(NAP);
    }
}

fn worker(s: &'static Shared, id: usize) {
    let mut seen = 0usize;
    loop {
        let mut spins = 0u32;
        let mut e = s.epoch.load(Ordering::Acquire);
        while e == seen {
            wait(&mut spins);
            e = s.epoch.load(Ordering::Acquire);
        }
        seen = e;
        // SAFETY: set by `run` before this epoch was published; `run` keeps it alive until `done` counts us.
        let job = unsafe { (*s.job.get()).expect("a section without a job") };
        let f: &(dyn Fn(usize) + Sync) = unsafe { &*job };
        let pinned = s.pinned.load(Ordering::Relaxed);
        if catch_unwind(AssertUnwindSafe(|| if pinned { f(id) } else { take_tasks(s, f) })).is_err() {
            s.panicked.store(true, Ordering::Relaxed);
        }
        s.done.fetch_add(1, Ordering::Release);
    }
}

/// A raw pointer that may cross threads: for handing disjoint pieces of one slice to numbered tasks.
#[derive(Clone, Copy)]
pub struct SharedMut<T>(*mut T);

// SAFETY: users only form disjoint sub-slices from it (see `chunk`), each used by one task.
unsafe impl<T: Send> Send for SharedMut<T> {}
unsafe impl<T: Send> Sync for SharedMut<T> {}

impl<T> SharedMut<T> {
    pub fn new(s: &mut [T]) -> SharedMut<T> {
        SharedMut(s.as_mut_ptr())
    }

    /// Elements `start..end` of the slice this was made from.
    ///
    /// # Safety
    /// `start <= end <= len` of that slice, the slice outlives the use, and no two live sub-slices overlap.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn chunk(&self, start: usize, end: usize) -> &mut [T] {
        unsafe { std::slice::from_raw_parts_mut(self.0.add(start), end - start) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    #[test]
    fn every_task_runs_once_in_every_section() {
        let pool = Pool::new(2);
        for section in 0..2000u64 {
            let hits: Vec<AtomicU64> = (0..37).map(|_| AtomicU64::new(0)).collect();
            pool.run(hits.len(), &|k| {
                hits[k].fetch_add(section + 1, Ordering::Relaxed);
            });
            assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == section + 1), "section {section}");
        }
    }

    #[test]
    fn writes_of_the_tasks_are_seen_after_run() {
        let pool = Pool::new(2);
        let mut v = vec![0u64; 10_000];
        for round in 1..=50u64 {
            let p = SharedMut::new(&mut v);
            pool.run(10, &|k| {
                // SAFETY: task k alone takes elements 1000k..1000(k+1).
                for x in unsafe { p.chunk(1000 * k, 1000 * (k + 1)) } {
                    *x += round;
                }
            });
            let want = round * (round + 1) / 2;
            assert!(v.iter().all(|&x| x == want), "round {round}");
        }
    }

    /// `run_pinned`: each thread runs its own number once per section, the caller 0, and the same thread keeps
    /// the same number from section to section (what keeps a share's atoms in one core's cache); sections
    /// alternate with plain ones.
    #[test]
    fn pinned_sections_give_each_thread_its_own_number() {
        let pool = Pool::new(3);
        let ids: Vec<std::sync::Mutex<Option<std::thread::ThreadId>>> = (0..3).map(|_| std::sync::Mutex::new(None)).collect();
        for section in 0..500 {
            let hits: Vec<AtomicU64> = (0..3).map(|_| AtomicU64::new(0)).collect();
            pool.run_pinned(&|t| {
                hits[t].fetch_add(1, Ordering::Relaxed);
                let me = std::thread::current().id();
                let mut id = ids[t].lock().unwrap();
                assert_eq!(*id.get_or_insert(me), me, "thread {t} changed in section {section}");
            });
            assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1), "section {section}");
            pool.run(7, &|_| {});
        }
        assert_eq!(*ids[0].lock().unwrap(), Some(std::thread::current().id()));
    }

    #[test]
    fn a_panicking_task_is_reported_and_the_pool_goes_on() {
        let pool = Pool::new(2);
        let r = catch_unwind(AssertUnwindSafe(|| {
            pool.run(64, &|k| {
                if k == 63 {
                    panic!("task 63");
                }
            })
        }));
        assert!(r.is_err());
        let n = AtomicU64::new(0);
        pool.run(64, &|_| {
            n.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(n.load(Ordering::Relaxed), 64);
    }
}
