//! The text LAMMPS prints after a run's loop (`Finish::end` with dynamics), byte for byte where it does not
//! depend on the clock: the loop time, the performance line, CPU use, the timing breakdown by section, the
//! per-process statistics of owned atoms, ghost atoms and neighbors, and the list summary.
//!
//! One process: LAMMPS's min, avg and max over processes are the one value, its %varavg 0.0 and each histogram
//! "1 0 0 0 0 0 0 0 0 0" (its single value in the first bin). sablier's threads stand where LAMMPS's OpenMP
//! threads do (`Loop time ... on N procs` counts tasks times threads, as LAMMPS does).

use crate::engine::system::Performance;
use crate::engine::timer::{Section, Timer, TimerLevel, TimerSettings};
use crate::formats::cfmt;

/// Everything the summary reports, gathered by the run loop.
pub struct RunSummary<'a> {
    pub loop_wall: f64,
    /// CPU seconds of the whole process during the loop.
    pub loop_cpu: f64,
    pub threads: usize,
    pub steps: i64,
    pub natoms: usize,
    /// The unit system's speed line, if LAMMPS prints one for it.
    pub performance: Option<Performance>,
    pub dt: f64,
    pub timer: &'a Timer,
    /// The `timer` command's settings: which parts of the summary are printed.
    pub settings: TimerSettings,
    pub nghost: usize,
    /// Pairs in the list (LAMMPS's half list).
    pub neighbors: usize,
    pub builds: u64,
    /// Dangerous builds, or None without `neigh_modify check yes`.
    pub dangerous: Option<u64>,
}

/// One printf conversion; the specifications are this module's own, all valid.
fn f(spec: &str, v: f64) -> String {
    cfmt::format_f64(spec, v).expect("a valid conversion")
}

/// The {fmt} 7.1.3 bundled with LAMMPS 2021 writing a count as `{:11.6}`: mostly `%#11.6g` (6 significant
/// digits, trailing zeros kept: 10625.0, 2607.00, 1.00000e+06), except on its branch for a value whose digits
/// all lie before the point (zero and the six-digit integers), which writes one trailing zero ("100000.0",
/// "0.00000") and leaves the point out of the padding width: those come out in 12 columns (lmp: `Nghost:
/// 0.00000` with 9 spaces, `Nlocal:        100000.0`).
fn count_field(v: f64) -> String {
    if v == 0.0 {
        format!("{:>12}", "0.00000")
    } else if (1.0e5..1.0e6).contains(&v) && v.fract() == 0.0 {
        format!("{:>12}", format!("{v:.1}"))
    } else {
        f("%#11.6g", v)
    }
}

impl RunSummary<'_> {
    pub fn text(&self) -> String {
        let mut out = String::new();
        if self.settings.level >= TimerLevel::Loop {
            self.loop_lines(&mut out);
        }
        if self.settings.level >= TimerLevel::Normal {
            self.breakdown(&mut out);
        }
        self.statistics(&mut out);
        out
    }

    /// `Loop time`, the performance line and CPU use (`timer loop` and above).
    fn loop_lines(&self, out: &mut String) {
        let ntasks = self.threads.max(1);
        *out += &format!("Loop time of {} on {} procs for {} steps with {} atoms\n\n", cfmt::g(self.loop_wall, 6), ntasks, self.steps, self.natoms);
        // Gromacs/NAMD-style speed for the unit systems LAMMPS gives one (lj here; si has none).
        if let (Some(Performance::TauPerDay), true) = (self.performance, self.steps > 0 && self.dt != 0.0) {
            let t_step = self.loop_wall / self.steps as f64;
            let one_fs = 1.0;
            let tau_day = 24.0 * 3600.0 / t_step * self.dt / one_fs;
            *out += &format!("Performance: {} tau/day, {} timesteps/s\n", f("%.3f", tau_day), f("%.3f", 1.0 / t_step));
        }
        let cpu = if self.loop_wall > 0.0 { self.loop_cpu / self.loop_wall * 100.0 } else { self.loop_cpu };
        *out += &format!("{}% CPU use with 1 MPI tasks x {} OpenMP threads\n", f("%.1f", cpu), ntasks);
    }

    /// The timing breakdown by section (`timer normal`, the default), with LAMMPS's Sync row under `timer sync`.
    fn breakdown(&self, out: &mut String) {
        // Shares of the loop time; a zero loop time counts as 1 s, as in LAMMPS (no division by zero).
        let total = if self.loop_wall == 0.0 { 1.0 } else { self.loop_wall };
        *out += "\nMPI task timing breakdown:\nSection |  min time  |  avg time  |  max time  |%varavg| %total\n";
        *out += "---------------------------------------------------------------\n";
        let row = |out: &mut String, label: &str, t: f64| {
            let g = f("%-10.5g", t);
            *out += &format!("{label:<8}| {g} | {g} | {g} |{} |{}\n", f("%6.1f", 0.0), f("%6.2f", t / total * 100.0));
        };
        for s in Section::ALL {
            row(out, s.label(), self.timer.wall(s));
        }
        if self.settings.sync {
            row(out, "Sync", 0.0);
        }
        let other = self.loop_wall - self.timer.all();
        *out += &format!("Other   |            | {} |            |       |{}\n", f("%-10.4g", other), f("%6.2f", other / total * 100.0));
    }

    /// The per-process statistics and the list summary (always printed).
    fn statistics(&self, out: &mut String) {
        *out += "\n";
        for (label, v) in [("Nlocal", self.natoms), ("Nghost", self.nghost), ("Neighs", self.neighbors)] {
            let v = v as f64;
            *out += &format!("{label}:    {} ave {} max {} min\nHistogram: 1 0 0 0 0 0 0 0 0 0\n", count_field(v), f("%11.6g", v), f("%11.6g", v));
        }
        *out += "\n";
        // `{:.8g}` (an integer below 10^8 pairs), then `{:.8}`, which in LAMMPS 2021's {fmt} keeps trailing zeros
        // (1.0625000): %#.8g; no average without atoms.
        *out += &format!("Total # of neighbors = {}\n", cfmt::g(self.neighbors as f64, 8));
        if self.natoms > 0 {
            *out += &format!("Ave neighs/atom = {}\n", f("%#.8g", self.neighbors as f64 / self.natoms as f64));
        }
        // Without `check yes` LAMMPS cannot tell dangerous builds; nothing follows the line.
        let danger = match self.dangerous {
            Some(n) => format!("Dangerous builds = {n}"),
            None => "Dangerous builds not checked".to_string(),
        };
        *out += &format!("Neighbor list builds = {}\n{danger}\n", self.builds);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clock-free lines against lmp 29Sep2021's, from `lmp -in` of the thesis box (200 steps: 10,625 atoms,
    /// 2,607 ghosts, 47,569 pairs) and of a two-atom lj box (no ghosts, no pairs).
    #[test]
    fn counts_print_as_lmp() {
        let timer = Timer::start();
        let s = RunSummary { loop_wall: 0.434654, loop_cpu: 0.434654, threads: 1, steps: 200, natoms: 10625, performance: None, dt: 1e-4, timer: &timer, settings: TimerSettings::default(), nghost: 2607, neighbors: 47569, builds: 0, dangerous: Some(0) };
        let t = s.text();
        assert!(t.starts_with("Loop time of 0.434654 on 1 procs for 200 steps with 10625 atoms\n\n100.0% CPU use with 1 MPI tasks x 1 OpenMP threads\n\nMPI task timing breakdown:\n"), "{t}");
        assert!(t.contains("\nNlocal:        10625.0 ave       10625 max       10625 min\nHistogram: 1 0 0 0 0 0 0 0 0 0\nNghost:        2607.00 ave        2607 max        2607 min\n"), "{t}");
        assert!(t.contains("\nNeighs:        47569.0 ave       47569 max       47569 min\nHistogram: 1 0 0 0 0 0 0 0 0 0\n\nTotal # of neighbors = 47569\nAve neighs/atom = 4.4770824\nNeighbor list builds = 0\nDangerous builds = 0\n"), "{t}");
        assert!(t.contains("\nPair    | 0          | 0          | 0          |   0.0 |  0.00\n"), "{t}");
        assert!(t.contains("\nOther   |            | 0.4347     |            |       |100.00\n"), "{t}");
        let s = RunSummary { loop_wall: 4.695e-05, loop_cpu: 2.1e-05, threads: 1, steps: 100, natoms: 2, performance: Some(Performance::TauPerDay), dt: 0.005, timer: &timer, settings: TimerSettings::default(), nghost: 0, neighbors: 0, builds: 0, dangerous: Some(0) };
        let t = s.text();
        assert!(t.contains("\n\nPerformance: 920127795.527 tau/day, 2129925.453 timesteps/s\n44.7% CPU use"), "{t}");
        assert!(t.contains("\nNlocal:        2.00000 ave           2 max           2 min\n"), "{t}");
        assert!(t.contains("\nNghost:         0.00000 ave           0 max           0 min\n"), "{t}");
        assert!(t.contains("\nAve neighs/atom = 0.0000000\n"), "{t}");
    }

    /// A million atoms: `%#11.6g` goes to the exponent form, as lmp's `Nlocal:    1.00000e+06 ave       1e+06 max`.
    #[test]
    fn large_counts_use_the_exponent() {
        let timer = Timer::start();
        let s = RunSummary { loop_wall: 0.0, loop_cpu: 0.0, threads: 2, steps: 0, natoms: 1_000_000, performance: Some(Performance::TauPerDay), dt: 0.005, timer: &timer, settings: TimerSettings::default(), nghost: 0, neighbors: 0, builds: 0, dangerous: None };
        let t = s.text();
        assert!(t.contains("\nNlocal:    1.00000e+06 ave       1e+06 max       1e+06 min\n"), "{t}");
        assert!(t.starts_with("Loop time of 0 on 2 procs for 0 steps with 1000000 atoms\n\n0.0% CPU use with 1 MPI tasks x 2 OpenMP threads\n"), "{t}");
        assert!(!t.contains("Performance"), "no steps, no performance line");
        assert!(t.ends_with("Dangerous builds not checked\n"), "{t}");
    }

    /// {fmt}'s branch for values with all digits before the point, as lmp printed them (a 100x100x10 lattice,
    /// and 123,000 neighbors), and an empty box: Nlocal 0 in 12 columns and no "Ave neighs/atom" line.
    #[test]
    fn six_digit_counts_and_empty_boxes_print_as_lmp() {
        let timer = Timer::start();
        let summary = |natoms, neighbors| RunSummary { loop_wall: 0.1, loop_cpu: 0.1, threads: 1, steps: 10, natoms, performance: None, dt: 1e-4, timer: &timer, settings: TimerSettings::default(), nghost: 0, neighbors, builds: 0, dangerous: Some(0) }.text();
        let t = summary(100_000, 123_000);
        assert!(t.contains("\nNlocal:        100000.0 ave      100000 max      100000 min\n"), "{t}");
        assert!(t.contains("\nNeighs:        123000.0 ave      123000 max      123000 min\n"), "{t}");
        let t = summary(0, 0);
        assert!(t.contains("\nNlocal:         0.00000 ave           0 max           0 min\n"), "{t}");
        assert!(t.contains("\nTotal # of neighbors = 0\nNeighbor list builds = 0\n"), "{t}");
    }
}
