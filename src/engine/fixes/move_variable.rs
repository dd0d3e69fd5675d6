//! `fix move variable` (`src/fix_move.cpp`): per dimension, x = xoriginal + d(t) and/or v = v(t)
//! from equal-style variables evaluated by the interpreter at each step (after the step
//! counter increments). Spin and torque are never touched, as in LAMMPS.

use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::Vec3;

#[derive(Clone, Debug)]
pub struct MoveVariable {
    /// Which of dx, dy, dz, vx, vy, vz were given (not NULL).
    pub given: [bool; 6],
    /// Unwrapped positions at fix creation, by atom tag, so they survive reordering.
    pub xoriginal: std::collections::HashMap<i64, Vec3>,
}

impl MoveVariable {
    pub fn new(given: [bool; 6], atoms: &Atoms, domain: &Domain, groupbit: u32) -> MoveVariable {
        let mut xoriginal = std::collections::HashMap::new();
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                xoriginal.insert(atoms.tag[i], domain.unmap(&atoms.x[i], &atoms.image[i]));
            }
        }
        MoveVariable { given, xoriginal }
    }

    /// `values` holds the six evaluated variables (only entries marked in `given` are read).
    pub fn initial_integrate(&self, atoms: &mut Atoms, domain: &Domain, groupbit: u32, dt: f64, values: &[f64; 6]) {
        let dtv = dt;
        let dtf = 0.5 * dt;
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let xold = atoms.x[i];
            let x0 = self.xoriginal.get(&atoms.tag[i]).copied().unwrap_or(xold);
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
                    let dtfm = dtf / atoms.rmass[i];
                    atoms.v[i][k] += dtfm * atoms.f[i][k];
                    atoms.x[i][k] += dtv * atoms.v[i][k];
                }
            }
            let mut xn = atoms.x[i];
            domain.remap_near(&mut xn, &xold);
            atoms.x[i] = xn;
        }
    }

    /// Second half-kick for the dimensions no variable controls.
    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let dtf = 0.5 * dt;
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            for k in 0..3 {
                if !self.given[k] && !self.given[k + 3] {
                    let dtfm = dtf / atoms.rmass[i];
                    atoms.v[i][k] += dtfm * atoms.f[i][k];
                }
            }
        }
    }
}
