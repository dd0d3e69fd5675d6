//! Where a run's wall time goes, section by section, as LAMMPS's `Timer` (`src/timer.cpp`, level `normal`)
//! splits it for the run summary's "MPI task timing breakdown": each `stamp` adds the time since the previous
//! stamp to a section, or to none (LAMMPS's bare `stamp()`: that time ends up in "Other", the loop time minus
//! every section).
//!
//! The stamps sit where `Verlet::run` puts LAMMPS's, so a user can read sablier's table against lmp's for the
//! same deck: the rebuild decision and pbc are in Other in both. Where the two programs do the work in different
//! places, it lands in different sections: LAMMPS's force clear is in Other, sablier's in Pair (the pair pass
//! clears as it packs); under `newton on` LAMMPS's reverse communication of ghost forces is Comm, sablier's
//! summing of its ghost terms Pair; the contact history's hand-over at a rebuild is Modify in LAMMPS (fix
//! NEIGH_HISTORY) and Neigh here. sablier's own runtime guard is in Other. About ten clock reads a step cost
//! ~0.3 us against ~600 us per step on the thesis box.

use std::time::Instant;

/// The `timer` command's levels (`Timer::modify_params`), which decide what the run summary reports: the loop
/// time and CPU use from `loop` on, the breakdown by section from `normal` (the default) on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Default)]
pub enum TimerLevel {
    Off,
    Loop,
    #[default]
    Normal,
}

/// The `timer` command's settings: the level, `sync` (LAMMPS's Sync row, the time spent waiting at MPI barriers,
/// none on one process) and the wall-time limit (`Timer::check_timeout`: looked at every `every` steps of a run,
/// from the `every`-th; once reached, the run stops there with LAMMPS's warning and every later run is skipped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimerSettings {
    pub level: TimerLevel,
    pub sync: bool,
    /// `timeout`: the wall time in seconds from the last `timer` command after which runs stop, LAMMPS's
    /// `_timeout`: negative is off, 0 means reached (every later run is then skipped).
    pub timeout: f64,
    /// `every`: how many steps between two looks at the clock.
    pub every: i64,
    /// When the last `timer` command was read (`timeout_start`).
    pub since: Option<Instant>,
}

impl Default for TimerSettings {
    fn default() -> TimerSettings {
        TimerSettings { level: TimerLevel::Normal, sync: false, timeout: -1.0, every: 10, since: None }
    }
}

impl TimerSettings {
    /// LAMMPS's `is_timeout`: the limit was reached (or set to 0), so runs are skipped.
    pub fn timed_out(&self) -> bool {
        self.timeout == 0.0
    }

    /// Seconds since the last `timer` command.
    fn elapsed(&self) -> f64 {
        self.since.map(|t| t.elapsed().as_secs_f64()).unwrap_or(0.0)
    }

    /// `Timer::check_timeout(i)` at the start of a run's i-th step (from 0), with `next` the run's next step to
    /// look at the clock (`init_timeout`: `every`, or -1 without a timeout): whether the run stops here, and
    /// whether it does because the limit was reached now (LAMMPS then warns "Wall time limit reached").
    pub fn check(&mut self, i: i64, next: &mut i64) -> (bool, bool) {
        if self.timeout == 0.0 {
            return (true, false);
        }
        if *next != i {
            return (false, false);
        }
        if self.elapsed() < self.timeout {
            *next += self.every;
            (false, false)
        } else {
            self.timeout = 0.0;
            (true, true)
        }
    }

    /// `init_timeout`: the first step of a run at which to look at the clock.
    pub fn first_check(&self) -> i64 {
        if self.timeout < 0.0 {
            -1
        } else {
            self.every
        }
    }

    /// `Timer::print_timeout`: the "  Walltime left : H:MM:SS.hh" line of a run's setup, with a timeout running.
    pub fn walltime_left(&self) -> Option<String> {
        if self.timeout <= 0.0 {
            return None;
        }
        let left = self.timeout - self.elapsed();
        // C's int conversions truncate toward zero.
        let mut s = left as i64;
        let hs = (100.0 * (left - s as f64)) as i64;
        let seconds = s % 60;
        s = (s - seconds) / 60;
        let minutes = s % 60;
        let hours = (s - minutes) / 60;
        Some(format!("  Walltime left : {hours}:{minutes:02}:{seconds:02}.{hs:02}\n"))
    }

    /// The timeout as `New timer settings` prints it: `{:%H:%M:%S}` of the whole seconds, or "off".
    pub fn timeout_words(&self) -> String {
        if self.timeout < 0.0 {
            return "off".to_string();
        }
        let t = self.timeout as i64;
        format!("{:02}:{:02}:{:02}", (t / 3600) % 24, (t / 60) % 60, t % 60)
    }

    /// LAMMPS's words for the settings, as `New timer settings: style=... mode=...` prints them.
    pub fn words(&self) -> (&'static str, &'static str) {
        let style = match self.level {
            TimerLevel::Off => "off",
            TimerLevel::Loop => "loop",
            TimerLevel::Normal => "normal",
        };
        (style, if self.sync { "sync" } else { "nosync" })
    }
}

/// LAMMPS's timed sections, in the table's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    Pair,
    Neigh,
    Comm,
    Output,
    Modify,
}

impl Section {
    pub const ALL: [Section; 5] = [Section::Pair, Section::Neigh, Section::Comm, Section::Output, Section::Modify];

    pub fn label(self) -> &'static str {
        match self {
            Section::Pair => "Pair",
            Section::Neigh => "Neigh",
            Section::Comm => "Comm",
            Section::Output => "Output",
            Section::Modify => "Modify",
        }
    }
}

/// Wall seconds per section since `start`.
#[derive(Clone, Debug)]
pub struct Timer {
    last: Instant,
    wall: [f64; 5],
}

impl Timer {
    /// All sections at zero, the clock running from now (LAMMPS's `timer->init()` before the loop).
    pub fn start() -> Timer {
        Timer { last: Instant::now(), wall: [0.0; 5] }
    }

    /// Adds the time since the last stamp to `section`, or to none (it then counts as Other).
    #[inline]
    pub fn stamp(&mut self, section: Option<Section>) {
        let now = Instant::now();
        if let Some(s) = section {
            self.wall[s as usize] += (now - self.last).as_secs_f64();
        }
        self.last = now;
    }

    pub fn wall(&self, s: Section) -> f64 {
        self.wall[s as usize]
    }

    /// The sections' sum (LAMMPS's `Timer::ALL`).
    pub fn all(&self) -> f64 {
        self.wall.iter().sum()
    }
}

/// User CPU seconds of the whole process so far, all threads (LAMMPS 29Sep2021's `CPU_Time` in timer.cpp:
/// `getrusage`'s user time only), for the summary's "% CPU use". 0 if the system refuses.
pub fn process_cpu_seconds() -> f64 {
    // SAFETY: getrusage writes one rusage struct, which lives on this stack for the call.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut ru) } != 0 {
        return 0.0;
    }
    ru.ru_utime.tv_sec as f64 + 1.0e-6 * ru.ru_utime.tv_usec as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stamps go to the section named and bare stamps to none; the sum is what Other is taken from.
    #[test]
    fn stamps_accumulate_per_section() {
        let mut t = Timer::start();
        std::thread::sleep(std::time::Duration::from_millis(5));
        t.stamp(Some(Section::Pair));
        std::thread::sleep(std::time::Duration::from_millis(5));
        t.stamp(None);
        t.stamp(Some(Section::Output));
        assert!(t.wall(Section::Pair) >= 0.005);
        assert!(t.wall(Section::Output) < 0.005, "a bare stamp resets the clock");
        assert_eq!(t.wall(Section::Neigh), 0.0);
        assert!((t.all() - (t.wall(Section::Pair) + t.wall(Section::Output))).abs() < 1e-12);
    }

    /// Busy work shows as CPU time: 25 ms of it arrive within 10 s of wall time however loaded the machine
    /// (Linux accounts in ticks of at most 10 ms), and never on a broken reading (always 0, or system time).
    #[test]
    fn cpu_time_counts_busy_work() {
        let (a, t0) = (process_cpu_seconds(), Instant::now());
        let mut x = 0u64;
        while process_cpu_seconds() - a < 0.025 {
            assert!(t0.elapsed().as_secs_f64() < 10.0, "no user CPU time counted for 10 s of busy work");
            for k in 0..100_000u64 {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(k);
            }
        }
        std::hint::black_box(x);
    }
}
