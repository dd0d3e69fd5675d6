//! `group ID dynamic PARENT [region R] [var V] [every N]` (`src/fix_group.cpp`): LAMMPS makes the group a fix,
//! `GROUP_ID`, which at the run's setup and at its post_integrate steps (multiples of N) puts in the group the
//! atoms of the parent group that are inside the region and whose atom-style variable is non-zero, and takes the
//! others out. The interpreter evaluates the variable and places the region; this applies the rule.

use crate::engine::atoms::Atoms;
use crate::engine::region::Region;

#[derive(Clone, Debug)]
pub struct GroupDynamic {
    /// The dynamic group's bit (the fix's group is the parent, `Fix::groupbit`).
    pub gbit: u32,
    pub region: Option<String>,
    pub var: Option<String>,
    pub every: i64,
}

impl GroupDynamic {
    /// `FixGroup::post_integrate`: whether this step updates the group.
    pub fn due(&self, step: i64) -> bool {
        step % self.every == 0
    }

    /// `FixGroup::set_group`: membership from the parent group, the region (placed for this step) and the
    /// variable's values (one per atom, storage order).
    pub fn set_group(&self, atoms: &mut Atoms, parent: u32, region: Option<&Region>, var: Option<&[f64]>) {
        for i in 0..atoms.len() {
            let mut inflag = atoms.mask[i] & parent != 0;
            if inflag {
                if region.is_some_and(|r| !r.matches(&atoms.x[i])) {
                    inflag = false;
                }
                if var.is_some_and(|v| v[i] == 0.0) {
                    inflag = false;
                }
            }
            if inflag {
                atoms.mask[i] |= self.gbit;
            } else {
                atoms.mask[i] &= !self.gbit;
            }
        }
    }
}
