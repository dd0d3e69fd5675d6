//! `fix move variable` (`src/fix_move.cpp`): per dimension, x = xoriginal + d(t) and/or v = v(t)
//! from equal-style variables evaluated by the interpreter at each step (after the step
//! counter increments). A dimension with neither is integrated freely (`move_free.rs`); spin and
//! torque are never touched, as in LAMMPS.

use super::move_free;
use super::move_origin::MoveOrigin;
use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;

#[derive(Clone, Debug)]
pub struct MoveVariable {
    /// Which of dx, dy, dz, vx, vy, vz were given (not NULL).
    pub given: [bool; 6],
    pub origin: MoveOrigin,
}

impl MoveVariable {
    pub fn new(given: [bool; 6], atoms: &Atoms, domain: &Domain, groupbit: u32, step: i64) -> MoveVariable {
        MoveVariable { given, origin: MoveOrigin::capture(atoms, domain, groupbit, step) }
    }

    /// `values` holds the six evaluated variables (only entries marked in `given` are read).
    pub fn initial_integrate(&self, atoms: &mut Atoms, domain: &Domain, groupbit: u32, dt: f64, values: &[f64; 6]) {
        let (dtf, dtv) = (0.5 * dt, dt);
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let xold = atoms.x[i];
            let x0 = self.origin.x0_at(atoms, i, xold);
            for k in 0..3 {
                let (dg, vg) = (self.given[k], self.given[k + 3]);
                if dg && vg {
                    atoms.v[i][k] = values[k + 3];
                    atoms.x[i][k] = x0[k] + values[k];
                } else if dg {
                    atoms.x[i][k] = x0[k] + values[k];
                } else if vg {
                    atoms.v[i][k] = values[k + 3];
                    atoms.x[i][k] += dtv * atoms.v[i][k];
                } else {
                    move_free::kick_drift(atoms, i, k, dtf, dtv);
                }
            }
            domain.remap_near(&mut atoms.x[i], &xold);
        }
    }

    /// Second half-kick for the dimensions no variable controls.
    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let free = [0, 1, 2].map(|k| !self.given[k] && !self.given[k + 3]);
        move_free::final_integrate(atoms, groupbit, dt, free);
    }
}
