//! `fix freeze` (`src/GRANULAR/fix_freeze.cpp`): the group's force and torque are zeroed in post_force (and at the
//! setup's force pass), so integrated atoms keep their velocity and spin. The pair style reads the fix too: a
//! contact with a frozen atom takes the other's mass as its effective mass (`PairGranular::freeze`), and the
//! neighbor cutoff leaves out pairs of two frozen atoms (`System::pair_cutoff`).

use crate::engine::atoms::Atoms;

#[derive(Clone, Debug, Default)]
pub struct Freeze;

impl Freeze {
    pub fn post_force(&self, atoms: &mut Atoms, groupbit: u32) {
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                atoms.f[i] = crate::engine::Vec3::zeros();
                atoms.torque[i] = crate::engine::Vec3::zeros();
            }
        }
    }
}
