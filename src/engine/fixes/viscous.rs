//! `fix viscous gamma [scale type s]` (`src/fix_viscous.cpp`): a drag force -gamma_type * v on every atom of
//! the group, in post_force, which fill decks use to calm a falling packing.

use crate::engine::atoms::Atoms;

#[derive(Clone, Debug)]
pub struct Viscous {
    /// Drag coefficient per atom type (index 0 unused).
    pub gamma: Vec<f64>,
}

impl Viscous {
    pub fn post_force(&self, atoms: &mut Atoms, groupbit: u32) {
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                let drag = self.gamma.get(atoms.kind[i]).copied().unwrap_or(0.0);
                let v = atoms.v[i];
                let f = &mut atoms.f[i];
                f[0] -= drag * v[0];
                f[1] -= drag * v[1];
                f[2] -= drag * v[2];
            }
        }
    }
}
