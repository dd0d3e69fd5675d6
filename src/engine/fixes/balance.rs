//! `fix balance` on one process (`src/fix_balance.cpp`): there is nothing to balance, but LAMMPS still forces a
//! re-neighboring every `nevery` steps (`force_reneighbor`, `next_reneighbor`), and a rebuild decides the order of
//! the force sums and when atoms are sorted, so sablier re-neighbors at those steps too.

/// The schedule of a `fix balance`.
#[derive(Clone, Debug)]
pub struct Balance {
    /// `Nfreq`: 0 balances only at the re-neighborings that happen anyway (and forces none).
    pub nevery: i64,
    /// The next forced re-neighboring (LAMMPS's `next_reneighbor`; -1 before the first run's setup).
    pub next_reneighbor: i64,
}

impl Balance {
    pub fn new(nevery: i64) -> Balance {
        Balance { nevery, next_reneighbor: -1 }
    }

    /// The next multiple of `nevery` after `step` (`FixBalance::setup_pre_exchange` and `pre_exchange`).
    fn schedule(&mut self, step: i64) {
        if self.nevery > 0 {
            self.next_reneighbor = (step / self.nevery) * self.nevery + self.nevery;
        }
    }

    /// At each run's setup.
    pub fn setup_pre_exchange(&mut self, step: i64) {
        self.schedule(step);
    }

    /// At a re-neighboring step, before the atoms are wrapped: a balancing step (the forced one, or any
    /// re-neighboring when `nevery` is 0) schedules the next. Balancing one process moves nothing.
    pub fn pre_exchange(&mut self, step: i64) {
        if self.nevery > 0 && step < self.next_reneighbor {
            return;
        }
        self.schedule(step);
    }

    /// Whether `Neighbor::decide` re-neighbors at `step` for this fix.
    pub fn forces_rebuild(&self, step: i64) -> bool {
        self.nevery > 0 && self.next_reneighbor == step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every 100 steps from a run starting at 250: 300, then 400 (not 350), and a re-neighboring in between
    /// (at 320, for distance) leaves the schedule alone.
    #[test]
    fn forced_steps_are_multiples_of_nevery() {
        let mut b = Balance::new(100);
        b.setup_pre_exchange(250);
        assert!(b.forces_rebuild(300) && !b.forces_rebuild(250));
        b.pre_exchange(300);
        b.pre_exchange(320);
        assert_eq!(b.next_reneighbor, 400);
        let mut none = Balance::new(0);
        none.setup_pre_exchange(0);
        assert!(!none.forces_rebuild(-1) && !none.forces_rebuild(0));
    }
}
