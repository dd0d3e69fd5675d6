//! The runtime stability guard: stops a run whose state has gone unphysical (non-finite numbers, an atom
//! moving a sizeable part of its radius per step) with a diagnosis, where LAMMPS only says "Non-numeric atom
//! coords - simulation unstable" (`src/domain.cpp`) or "Lost atoms" (`src/thermo.cpp`) once the numbers are
//! garbage. A contact overlapping by more than the smaller radius is reported once per run, as a warning with
//! the same diagnosis, and the run goes on: the law still gives LAMMPS's numbers there, and LAMMPS's own
//! examples/granular/in.pour.flatwall (soft JKR grains) reaches 2.6 R and runs to its end in lmp.
//!
//! Cost: one pass over the atoms per step (speed, finiteness, Σ m v²), no work per pair in the force
//! loop; contacts are scanned only at neighbor rebuilds (which an unstable run triggers every step,
//! since its atoms move more than half the skin) and when a per-step check has already failed.

use super::system::System;
use super::Vec3;

/// An atom moving its own radius in one step passes through contacts: no contact law holds any more.
/// Normal granular flow moves ~1e-4 R per step; an impact from a fast `fix move` wall in a probe deck
/// (tests/move_walls_lmp.rs) reaches 0.26 R per step and is still computed exactly as LAMMPS does, so the
/// limit sits well above that. (A run whose atoms start faster gets 2x their initial speed instead.)
pub const MAX_STEP_FRACTION: f64 = 1.0;
/// A contact overlapping more than this fraction of the smaller radius (the smaller particle's centre reaching
/// the other's surface) is far outside any contact law's validity (typical overlaps are 1e-4..1e-2 R): sablier
/// warns. Soft decks go deep on purpose: LAMMPS's examples/pour/in.pour.2d (k = 4000 "to produce a quick
/// simulation") reaches 0.64 R at its floor impacts, so the limit is not lower.
pub const MAX_OVERLAP_FRACTION: f64 = 1.0;
/// Steps of Σ m v² kept to locate where the growth began.
const HISTORY: usize = 64;

#[derive(Debug, Clone, PartialEq)]
pub enum Trouble {
    NonFinite,
    Runaway,
    DeepOverlap,
}

/// What the guard found, ready for the user.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{headline}")]
pub struct Instability {
    pub trouble: Trouble,
    pub step: i64,
    /// The last step that passed every check.
    pub last_healthy: i64,
    pub headline: String,
    /// Multi-line detail: atoms, contact, energy history, what to change.
    pub detail: String,
    /// Atom ids involved, for tests and scripts.
    pub atoms: Vec<i64>,
}

/// The deepest contact found by a scan.
#[derive(Debug, Clone, Copy)]
struct Deepest {
    i: usize,
    j: usize,
    overlap: f64,
    fraction: f64,
}

#[derive(Debug, Clone)]
pub struct Guard {
    last_healthy: i64,
    /// Σ m v² of the last steps, with their step numbers (ring buffer).
    mv2: Vec<(i64, f64)>,
    overlap_limit: f64,
    /// The deep-overlap finding of this run not yet handed to the caller (`take_warning`), and whether one was.
    warning: Option<Instability>,
    warned: bool,
    /// Largest (v/R)² allowed, per unit R²: (0.2/dt)², raised to 4x the fastest atom at the run's start so that
    /// a deck that starts fast (an atom shot out of the box on purpose) is not mistaken for a blow-up.
    speed_limit: f64,
}

impl Guard {
    /// Starts guarding a run whose setup has computed forces: checks the initial state once. A data file
    /// that already overlaps deeply raises this run's overlap limit to 1.5 x its deepest contact.
    pub fn start(sys: &System) -> Result<Guard, Instability> {
        let a = &sys.atoms;
        let fastest = (0..a.len()).map(|i| a.v[i].norm_squared() / (a.radius[i] * a.radius[i])).filter(|s| s.is_finite()).fold(0.0, f64::max);
        let base = MAX_STEP_FRACTION * MAX_STEP_FRACTION / (sys.dt * sys.dt);
        let mut g = Guard { last_healthy: sys.step - 1, mv2: Vec::with_capacity(HISTORY), overlap_limit: MAX_OVERLAP_FRACTION, warning: None, warned: false, speed_limit: base.max(4.0 * fastest) };
        if let Some(d) = deepest_contact(sys) {
            g.overlap_limit = MAX_OVERLAP_FRACTION.max(1.5 * d.fraction);
        }
        g.after_step(sys, false)?;
        Ok(g)
    }

    /// Checks the state at the end of a step; `rebuilt` tells whether the neighbor list was rebuilt
    /// this step (then contacts are scanned too).
    pub fn after_step(&mut self, sys: &System, rebuilt: bool) -> Result<(), Instability> {
        let a = &sys.atoms;
        // Blocks of atoms, shared between threads, each with four partial sums of m v² (a diagnostic: any fixed
        // order will do), so the additions do not wait on each other: one running sum was a chain of 10^4
        // dependent additions per step (4.6 % of a step, perf). The blocks make the sum the same for any thread count.
        let speed_limit = self.speed_limit;
        let blocks = crate::engine::parallel::map_blocks(a.len(), |r| {
            let (mut s4, mut bad) = ([0.0f64; 4], false);
            let (v, x, rad, m) = (&a.v[r.clone()], &a.x[r.clone()], &a.radius[r.clone()], &a.rmass[r]);
            // Four atoms at a time: four independent sums, and the compiler sees four-wide loops.
            let quads = v.chunks_exact(4).zip(x.chunks_exact(4)).zip(rad.chunks_exact(4).zip(m.chunks_exact(4)));
            let tail = v.len() - v.len() % 4;
            let mut check = |l: usize, v: &Vec3, x: &Vec3, rad: f64, m: f64| {
                let s = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
                // Written so that NaN fails the test.
                bad |= !(s <= speed_limit * rad * rad) | !(x[0] + x[1] + x[2]).is_finite();
                s4[l] += m * s;
            };
            for ((v, x), (rad, m)) in quads {
                for l in 0..4 {
                    check(l, &v[l], &x[l], rad[l], m[l]);
                }
            }
            for k in tail..v.len() {
                check(0, &v[k], &x[k], rad[k], m[k]);
            }
            (bad, (s4[0] + s4[1]) + (s4[2] + s4[3]))
        });
        let bad = blocks.iter().any(|b| b.0);
        let sum = blocks.iter().fold(0.0, |s, b| s + b.1);
        if self.mv2.len() == HISTORY {
            self.mv2.remove(0);
        }
        self.mv2.push((sys.step, sum));
        if bad {
            return Err(self.diagnose(sys));
        }
        if rebuilt && !self.warned {
            if let Some(d) = deepest_contact(sys) {
                if d.fraction > self.overlap_limit {
                    self.warning = Some(self.diagnose(sys));
                    self.warned = true;
                }
            }
        }
        self.last_healthy = sys.step;
        Ok(())
    }

    /// The deep overlap found by the last `after_step`, once per run: a warning, not an error.
    pub fn take_warning(&mut self) -> Option<Instability> {
        self.warning.take()
    }

    /// The step where Σ m v² began its run-away growth: going back from the last entry, the earliest
    /// step of an uninterrupted growth by more than 1.5x per step.
    fn growth_onset(&self) -> Option<i64> {
        let mut k = self.mv2.len().checked_sub(1)?;
        while k > 0 {
            let (prev, cur) = (self.mv2[k - 1].1, self.mv2[k].1);
            if !(cur > 1.5 * prev) && cur.is_finite() {
                break;
            }
            k -= 1;
        }
        (k + 1 < self.mv2.len()).then(|| self.mv2[k].0)
    }

    fn diagnose(&self, sys: &System) -> Instability {
        let a = &sys.atoms;
        let step = sys.step;
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        let nonfinite: Vec<usize> = (0..a.len()).filter(|&i| !(finite(&a.x[i]) && finite(&a.v[i]) && finite(&a.f[i]))).collect();
        let g = |x: f64| crate::formats::cfmt::g(x, 4);
        let mut detail = String::new();
        let mut ids = Vec::new();
        let (trouble, headline);
        let deepest = deepest_contact(sys);
        if !nonfinite.is_empty() {
            trouble = Trouble::NonFinite;
            headline = format!(
                "Non-numeric atom coords - simulation unstable: {} atom(s) with non-finite position, velocity or force at step {}",
                nonfinite.len(),
                step
            );
            for &i in nonfinite.iter().take(5) {
                ids.push(a.tag[i]);
                detail += &format!("atom {} (type {}): x {:?} v {:?} f {:?}\n", a.tag[i], a.kind[i], a.x[i].as_slice(), a.v[i].as_slice(), a.f[i].as_slice());
            }
        } else {
            // The fastest atom relative to its radius.
            let ratio = |i: usize| a.v[i].norm() * sys.dt / a.radius[i];
            let fastest = (0..a.len()).max_by(|&p, &q| ratio(p).total_cmp(&ratio(q)));
            let limit = self.speed_limit.sqrt() * sys.dt;
            match fastest {
                Some(i) if ratio(i) > limit => {
                    trouble = Trouble::Runaway;
                    headline = format!(
                        "Simulation unstable: runaway kinetic energy at step {}, atom {} moves {} of its radius per step",
                        step,
                        a.tag[i],
                        g(ratio(i))
                    );
                    ids.push(a.tag[i]);
                    detail += &format!(
                        "atom {} (type {}, radius {}): speed {} (limit {} R/dt), x {:?}\n",
                        a.tag[i],
                        a.kind[i],
                        g(a.radius[i]),
                        g(a.v[i].norm()),
                        g(limit),
                        a.x[i].as_slice()
                    );
                }
                _ => {
                    trouble = Trouble::DeepOverlap;
                    let d = deepest.unwrap_or(Deepest { i: 0, j: 0, overlap: 0.0, fraction: 0.0 });
                    headline = format!(
                        "Contact outside any law's validity: atoms {} and {} overlap by {} of the smaller radius at step {} (limit {})",
                        a.tag[d.i],
                        a.tag[d.j],
                        g(d.fraction),
                        step,
                        g(self.overlap_limit)
                    );
                }
            }
        }
        if let Some(d) = deepest {
            ids.push(a.tag[d.i]);
            ids.push(a.tag[d.j]);
            detail += &format!(
                "deepest contact: atoms {} (type {}) and {} (type {}), overlap {} = {} of the smaller radius\n",
                a.tag[d.i],
                a.kind[d.i],
                a.tag[d.j],
                a.kind[d.j],
                g(d.overlap),
                g(d.fraction)
            );
        }
        let ke: Vec<String> = self.mv2.iter().rev().take(6).rev().map(|(s, e)| format!("{}: {}", s, g(0.5 * e))).collect();
        detail += &format!("kinetic energy (step: 1/2 sum m v^2): {}\n", ke.join(", "));
        match self.growth_onset() {
            Some(s) => detail += &format!("last healthy step: {} (guard passed); kinetic energy grows > 1.5x per step since step {}\n", self.last_healthy, s),
            None => detail += &format!("last healthy step: {} (guard passed)\n", self.last_healthy),
        }
        detail += &format!("timestep {}: run `sablier check` on the deck for the contacts' stable timesteps", g(sys.dt));
        ids.dedup();
        let detail = detail.replace('\n', "\n    ");
        Instability { trouble, step, last_healthy: self.last_healthy, headline, detail, atoms: ids }
    }
}

/// The deepest listed contact relative to the smaller radius (O(pairs); not for every step).
fn deepest_contact(sys: &System) -> Option<Deepest> {
    let a = &sys.atoms;
    let list = &sys.neighbor.list;
    if list.start.len() != a.len() + 1 {
        return None;
    }
    let mut best: Option<Deepest> = None;
    for i in 0..a.len() {
        for p in list.start[i]..list.start[i + 1] {
            let j = list.j[p] as usize;
            let sh = list.shifts[list.shift[p] as usize];
            let d = a.x[i] - (a.x[j] + sh);
            let radsum = a.radius[i] + a.radius[j];
            let r = d.norm();
            if r >= radsum {
                continue;
            }
            let overlap = radsum - r;
            let fraction = overlap / a.radius[i].min(a.radius[j]);
            if best.is_none_or(|b| fraction > b.fraction || !fraction.is_finite()) {
                best = Some(Deepest { i, j, overlap, fraction });
            }
        }
    }
    best
}
