//! The step loop's worker threads: a fixed pool whose sections start within a cache miss while the machine has a
//! core for each thread, and never wait for a thread the operating system has descheduled.
//!
//! Why not rayon here: a step of the thesis decks takes 0.2-0.6 ms and has five parallel sections (the two
//! half-kicks, the rebuild check, the two sweeps of the force loop, the per-atom sums). Rayon's idle workers go to
//! sleep within microseconds and each section then pays a futex wake-up, which on this project's VM costs tens of
//! microseconds (measured: `--threads 2` ran at half the speed of one thread, at every size). Idle workers here
//! spin for a short while before they sleep, so back-to-back sections find them awake.
//!
//! Why tasks are claimed, not assigned: on a machine where another process keeps a core busy, a worker is
//! descheduled for whole scheduler slices (milliseconds). A section that waited for every worker to check in
//! then waited for those slices at every section (measured: 5000 tap steps of the full box went from 2.5 s on one
//! thread to 33-40 s on two with one `yes` beside it). Every task of a section, pinned ones included, is claimed
//! by the first thread that gets to it (a thread tries its own pinned share first, so shares stay in their
//! core's cache when all threads run), and the caller waits only for tasks that a worker has started, asleep (a
//! parked thread gives its core to the one it waits for) once a short spin has not seen them end. This is what
//! OpenMP runtimes do (libgomp's GOMP_SPINCOUNT, then a futex). Tasks are numbered and the caller decides what
//! each number computes, so the results never depend on which thread ran what.
//!
//! The pool is process-wide (`init` from `--threads`); with one thread `run` is a plain loop.

use std::cell::UnsafeCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};
use std::thread::Thread;
use std::time::{Duration, Instant};

/// A section's body, its lifetime erased while `section` waits for every started task to end.
type Job = *const (dyn Fn(usize) + Sync);

/// How long an idle worker spins on the section counter before it parks: longer than the serial gaps between the
/// sections of a step (a few to tens of microseconds), so a running step never wakes a worker; short enough that a
/// worker on an oversubscribed machine hands its core back within a fraction of a scheduler slice.
const WORKER_SPIN: Duration = Duration::from_micros(200);
/// How long the caller spins for started tasks to end before it parks (the tasks of a balanced section end
/// within microseconds of each other; a task still running after this was most likely descheduled).
const CALLER_SPIN: Duration = Duration::from_micros(50);
/// Parked threads look again after this, whatever the wake-ups: a safety net, not a clock anyone waits on.
const PARK_LIMIT: Duration = Duration::from_millis(50);

/// The sections' shared state. Task claims are lock-free and cannot be confused between sections: a pinned
/// section's tasks are claimed by moving `claimed[k]` from the previous pinned section's number to this one's
/// (only possible while section p is open, as every task of p is claimed before p ends), a plain section's by
/// moving `next_ticket` past a ticket below `end_ticket` (tickets are numbered across all sections and never
/// reused, so a ticket names its section). A thread that read a stale section number simply fails to claim.
struct Shared {
    /// Bumped by `section` at every start (after the section is published): what idle workers watch.
    epoch: AtomicU64,
    /// The number of the current (or last) pinned section; every pinned section has one task per thread.
    pinned_epoch: AtomicU64,
    /// Per pinned task: the pinned section in which it was last claimed.
    claimed: Box<[AtomicU64]>,
    /// Next ticket of plain sections to hand out; the current plain section's tickets are
    /// `base_ticket..end_ticket`, task k being ticket `base_ticket + k`.
    next_ticket: AtomicU64,
    base_ticket: AtomicU64,
    end_ticket: AtomicU64,
    /// Tasks ended, over all sections (the caller waits for its section's total).
    done: AtomicU64,
    /// A task panicked in a worker; `section` re-raises it.
    panicked: AtomicBool,
    /// The caller is parked (or about to be) waiting for `done`: the worker ending a task wakes it.
    caller_waiting: AtomicBool,
    caller: Mutex<Option<Thread>>,
    /// Per worker (index w - 1): parked or about to be, waiting for a section.
    sleeping: Box<[AtomicBool]>,
    workers: OnceLock<Vec<Thread>>,
    /// Whether lateness may switch the workers off (`SABLIER_POOL=parallel` keeps them: the thread-count tests
    /// must exercise the parallel passes on a loaded test machine too).
    may_fall_back: bool,
    /// While the machine is oversubscribed (`LATE_SHARE`): nanoseconds since `Pool::start` until which the
    /// pool runs without workers; 0 when it runs with them.
    serial_until: AtomicU64,
    /// Held by the thread running a section; a nested or concurrent call runs its tasks itself instead.
    busy: Mutex<Issued>,
    job: UnsafeCell<Option<Job>>,
}

/// What the sections so far have handed out, and how the last ones went (kept under `busy`, so only the running
/// caller touches it).
#[derive(Default)]
struct Issued {
    tasks: u64,
    tickets: u64,
    pinned: u64,
    /// Sections in the current window, and those of them where a worker was late (see `LATE_SHARE`).
    window: u32,
    late: u32,
    /// The length of the next stretch without workers.
    backoff: Duration,
}

/// Sections per window over which lateness is counted.
const WINDOW: u32 = 64;
/// A window in which more than this share of sections had a late worker (the caller ran another thread's pinned
/// share because that thread had not claimed it, or parked waiting for a started task) means the machine has
/// fewer free cores than the pool has threads. The caller then runs the next sections alone (the same tasks, the
/// same bits) and `threads()` answers 1, so the callers take their serial paths: a loaded machine makes more
/// threads no slower than one. The stretch lasts `SERIAL_FIRST`, doubled at each consecutive bad window up to
/// `SERIAL_MOST`, back to the first length after a good one; a window of parallel sections after it is the probe
/// (64 sections are a dozen steps of the thesis decks, a few milliseconds). On an idle machine a worker is late
/// only after it parked in a long serial stretch (a neighbor rebuild, an output), far fewer sections than this.
const LATE_SHARE: u32 = WINDOW / 4;
const SERIAL_FIRST: Duration = Duration::from_millis(50);
const SERIAL_MOST: Duration = Duration::from_secs(3);

// SAFETY: `job` is written only by the thread holding `busy`, while no task of a section is claimed and not yet
// ended (every section waits for `done` to count all its tasks before it returns, and a task can only be claimed
// while its section is open), and read only by a thread that has just claimed a task of the open section: the
// write happened before the claim (the section is published with Release after it, claims Acquire).
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

pub struct Pool {
    threads: usize,
    shared: &'static Shared,
    start: Instant,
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

impl Pool {
    fn new(threads: usize) -> Pool {
        Pool::with_workers(threads, threads - 1)
    }

    /// A pool of `threads` task shares served by `spawn` worker threads besides the caller (fewer than
    /// `threads - 1` only when the system refuses threads, and in tests).
    fn with_workers(threads: usize, spawn: usize) -> Pool {
        let shared: &'static Shared = Box::leak(Box::new(Shared {
            epoch: AtomicU64::new(0),
            pinned_epoch: AtomicU64::new(0),
            claimed: (0..threads).map(|_| AtomicU64::new(0)).collect(),
            next_ticket: AtomicU64::new(0),
            base_ticket: AtomicU64::new(0),
            end_ticket: AtomicU64::new(0),
            done: AtomicU64::new(0),
            panicked: AtomicBool::new(false),
            caller_waiting: AtomicBool::new(false),
            caller: Mutex::new(None),
            sleeping: (1..threads).map(|_| AtomicBool::new(false)).collect(),
            workers: OnceLock::new(),
            may_fall_back: std::env::var("SABLIER_POOL").as_deref() != Ok("parallel"),
            serial_until: AtomicU64::new(0),
            busy: Mutex::new(Issued::default()),
            job: UnsafeCell::new(None),
        }));
        let mut handles = Vec::new();
        for w in 1..=spawn.min(threads - 1) {
            match std::thread::Builder::new().name(format!("sablier-worker-{w}")).spawn(move || worker(shared, w)) {
                Ok(h) => handles.push(h.thread().clone()),
                // Fewer threads than asked: the tasks are claimed, so the threads there are take them all.
                Err(_) => break,
            }
        }
        let _ = shared.workers.set(handles);
        Pool { threads, shared, start: Instant::now() }
    }

    /// How many shares a parallel pass should make now: the pool's size, or 1 while the machine has no free core
    /// for the workers (`LATE_SHARE`). A caller reads it once per pass and sizes its shares with that value; it
    /// calls `run_pinned` only when it read the pool's size (it can change from 1 back to the size at any time,
    /// from the size to 1 only at the end of a section).
    pub fn threads(&self) -> usize {
        if self.threads > 1 && self.serial_now() {
            1
        } else {
            self.threads
        }
    }

    /// The thread count asked for (`--threads`), whatever the machine's load.
    pub fn size(&self) -> usize {
        self.threads
    }

    fn serial_now(&self) -> bool {
        let until = self.shared.serial_until.load(Ordering::Relaxed);
        until != 0 && (self.start.elapsed().as_nanos() as u64) < until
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

    /// Calls `f(t)` for each t in 0..threads and returns when all are done: for work split in one share per
    /// thread that should stay on the same core from step to step (its atoms then stay in that core's cache).
    /// Thread t runs share t when it is free to; a share whose thread is late is run by another thread, so what
    /// `f(t)` computes must not depend on the thread that runs it.
    pub fn run_pinned(&self, f: &(dyn Fn(usize) + Sync)) {
        if self.threads == 1 {
            return f(0);
        }
        self.section(self.threads, true, f);
    }

    fn section(&self, ntasks: usize, pinned: bool, f: &(dyn Fn(usize) + Sync)) {
        let s = self.shared;
        let mut issued = match s.busy.try_lock() {
            Ok(g) => g,
            Err(std::sync::TryLockError::Poisoned(p)) => p.into_inner(),
            // A task that runs a section itself, or two threads sharing the pool: this one does its own tasks.
            Err(std::sync::TryLockError::WouldBlock) => {
                for k in 0..ntasks {
                    f(k);
                }
                return;
            }
        };
        // A caller that sized its shares just before a window ended in a stretch without workers.
        if self.serial_now() {
            for k in 0..ntasks {
                f(k);
            }
            return;
        }
        {
            let mut c = s.caller.lock().unwrap_or_else(|e| e.into_inner());
            if c.as_ref().is_none_or(|t| t.id() != std::thread::current().id()) {
                *c = Some(std::thread::current());
            }
        }
        // SAFETY: no task is claimed and running (the previous section waited for all of them); the erased
        // lifetime is not outlived: this function waits below until every claimed task has ended.
        unsafe {
            let job: Job = std::mem::transmute::<&(dyn Fn(usize) + Sync), &'static (dyn Fn(usize) + Sync)>(f);
            *s.job.get() = Some(job);
        }
        let target = issued.tasks + ntasks as u64;
        issued.tasks = target;
        if pinned {
            issued.pinned += 1;
            s.pinned_epoch.store(issued.pinned, Ordering::Release);
        } else {
            let base = issued.tickets;
            issued.tickets += ntasks as u64;
            s.base_ticket.store(base, Ordering::Relaxed);
            s.end_ticket.store(issued.tickets, Ordering::Release);
        }
        s.epoch.fetch_add(1, Ordering::SeqCst);
        if let Some(ws) = s.workers.get() {
            for (w, t) in ws.iter().enumerate() {
                if s.sleeping[w].load(Ordering::SeqCst) {
                    t.unpark();
                }
            }
        }
        // The caller takes tasks too (its own share first), then waits for the ones others started.
        let mut mine: Option<Box<dyn std::any::Any + Send>> = None;
        let mut ran = 0usize;
        while let Some(k) = claim(s, 0) {
            if let Err(p) = catch_unwind(AssertUnwindSafe(|| f(k))) {
                mine.get_or_insert(p);
            }
            s.done.fetch_add(1, Ordering::SeqCst);
            ran += 1;
        }
        let mut late = pinned && ran > 1;
        let began = Instant::now();
        while s.done.load(Ordering::Acquire) < target {
            if began.elapsed() < CALLER_SPIN {
                std::hint::spin_loop();
                continue;
            }
            // Parked, the caller gives its core to the worker it waits for (which may be queued behind another
            // process on the other core). The flag and the counter are read and written SeqCst on both sides, so
            // either the worker sees the flag or the caller sees the count.
            late = true;
            s.caller_waiting.store(true, Ordering::SeqCst);
            if s.done.load(Ordering::SeqCst) < target {
                std::thread::park_timeout(PARK_LIMIT);
            }
            s.caller_waiting.store(false, Ordering::Relaxed);
        }
        issued.window += 1;
        issued.late += late as u32;
        if issued.window == WINDOW {
            if issued.late > LATE_SHARE && s.may_fall_back {
                let stretch = issued.backoff.clamp(SERIAL_FIRST, SERIAL_MOST);
                let until = (self.start.elapsed() + stretch).as_nanos() as u64;
                s.serial_until.store(until.max(1), Ordering::Relaxed);
                issued.backoff = stretch * 2;
            } else {
                issued.backoff = SERIAL_FIRST;
            }
            (issued.window, issued.late) = (0, 0);
        }
        drop(issued);
        if let Some(p) = mine {
            std::panic::resume_unwind(p);
        }
        if s.panicked.swap(false, Ordering::Relaxed) {
            panic!("a worker thread panicked in a parallel section");
        }
    }
}

/// A task of the open section for thread `me` (pinned: its own share first, then the others in turn), or None
/// when every task is claimed or no section is open.
fn claim(s: &Shared, me: usize) -> Option<usize> {
    let p = s.pinned_epoch.load(Ordering::Acquire);
    if p > 0 {
        let n = s.claimed.len();
        for i in 0..n {
            let k = (me + i) % n;
            let c = &s.claimed[k];
            if c.load(Ordering::Relaxed) == p - 1 && c.compare_exchange(p - 1, p, Ordering::AcqRel, Ordering::Relaxed).is_ok() {
                return Some(k);
            }
        }
    }
    let end = s.end_ticket.load(Ordering::Acquire);
    let mut t = s.next_ticket.load(Ordering::Acquire);
    while t < end {
        match s.next_ticket.compare_exchange_weak(t, t + 1, Ordering::AcqRel, Ordering::Acquire) {
            // The ticket is below the end of the section published last and not ended, so that section is open
            // and `base_ticket` is still its own.
            Ok(_) => return Some((t - s.base_ticket.load(Ordering::Relaxed)) as usize),
            Err(now) => t = now,
        }
    }
    None
}

fn worker(s: &'static Shared, id: usize) {
    let mut seen = 0u64;
    loop {
        let mut idle: Option<Instant> = None;
        let mut e = s.epoch.load(Ordering::Acquire);
        while e == seen {
            let since = *idle.get_or_insert_with(Instant::now);
            if since.elapsed() < WORKER_SPIN {
                std::hint::spin_loop();
            } else {
                // Same pairing as the caller's: the section's start bumps `epoch` then reads `sleeping`.
                s.sleeping[id - 1].store(true, Ordering::SeqCst);
                if s.epoch.load(Ordering::SeqCst) == seen {
                    std::thread::park_timeout(PARK_LIMIT);
                }
                s.sleeping[id - 1].store(false, Ordering::Relaxed);
            }
            e = s.epoch.load(Ordering::Acquire);
        }
        seen = e;
        while let Some(k) = claim(s, id) {
            // SAFETY: the task just claimed belongs to the open section, whose job was set before it was published.
            let job = unsafe { *s.job.get() };
            if let Some(job) = job {
                let f: &(dyn Fn(usize) + Sync) = unsafe { &*job };
                if catch_unwind(AssertUnwindSafe(|| f(k))).is_err() {
                    s.panicked.store(true, Ordering::Relaxed);
                }
            }
            s.done.fetch_add(1, Ordering::SeqCst);
            if s.caller_waiting.load(Ordering::SeqCst) {
                if let Some(c) = s.caller.lock().unwrap_or_else(|e| e.into_inner()).as_ref() {
                    c.unpark();
                }
            }
        }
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

    /// `run_pinned`: every share runs exactly once per section, whichever thread takes it (a share is its
    /// thread's by preference only: on a busy machine another thread runs it rather than wait), with sections
    /// alternating with plain ones.
    #[test]
    fn pinned_sections_run_every_share_once() {
        let pool = Pool::new(3);
        for section in 0..500 {
            let hits: Vec<AtomicU64> = (0..3).map(|_| AtomicU64::new(0)).collect();
            pool.run_pinned(&|t| {
                hits[t].fetch_add(1, Ordering::Relaxed);
            });
            assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1), "section {section}");
            pool.run(7, &|_| {});
        }
    }

    /// A section never waits for a thread that has not come: with no worker running at all, the caller claims and
    /// runs every share of a pinned section and every task of a plain one (what a descheduled worker looks like
    /// from the caller's side).
    #[test]
    fn the_caller_runs_the_tasks_no_worker_claims() {
        let pool = Pool::with_workers(4, 0);
        for _ in 0..100 {
            let hits: Vec<AtomicU64> = (0..4).map(|_| AtomicU64::new(0)).collect();
            pool.run_pinned(&|t| {
                hits[t].fetch_add(1, Ordering::Relaxed);
            });
            assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1));
            let n = AtomicU64::new(0);
            pool.run(9, &|_| {
                n.fetch_add(1, Ordering::Relaxed);
            });
            assert_eq!(n.load(Ordering::Relaxed), 9);
        }
    }

    /// A task that starts a section of its own (or a second thread using the pool while a section runs) gets its
    /// tasks run in place instead of overwriting the open section.
    #[test]
    fn a_nested_section_runs_in_place() {
        let pool = Pool::new(2);
        let n = AtomicU64::new(0);
        pool.run(8, &|_| {
            pool.run(3, &|_| {
                n.fetch_add(1, Ordering::Relaxed);
            });
        });
        assert_eq!(n.load(Ordering::Relaxed), 24);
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
