//! How `fix move` integrates the dimensions its style leaves free (a NULL component): a plain
//! velocity-Verlet update of that one component of v and x, as `FixMove::initial_integrate` and
//! `final_integrate` do. Spin is never integrated by fix move linear/wiggle/variable in LAMMPS
//! 29Sep2021, so omega keeps its value and torque is ignored.

use crate::engine::atoms::Atoms;

/// First half-kick and drift of component `k` of atom `i` (`dtf = dt/2`, `dtv = dt`).
#[inline]
pub fn kick_drift(atoms: &mut Atoms, i: usize, k: usize, dtf: f64, dtv: f64) {
    let (f, m) = (atoms.f[i][k], atoms.rmass[i]);
    kick_drift_one(&mut atoms.x[i][k], &mut atoms.v[i][k], f, m, dtf, dtv);
}

/// `kick_drift` on one component given as its x, v, force and the atom's mass.
#[inline]
pub fn kick_drift_one(x: &mut f64, v: &mut f64, f: f64, rmass: f64, dtf: f64, dtv: f64) {
    let dtfm = dtf / rmass;
    *v += dtfm * f;
    *x += dtv * *v;
}

/// Second half-kick of component `k` of atom `i`.
#[inline]
pub fn kick(atoms: &mut Atoms, i: usize, k: usize, dtf: f64) {
    let dtfm = dtf / atoms.rmass[i];
    atoms.v[i][k] += dtfm * atoms.f[i][k];
}

/// `FixMove::final_integrate` for the components marked free.
pub fn final_integrate(atoms: &mut Atoms, groupbit: u32, dt: f64, free: [bool; 3]) {
    if !free.iter().any(|&f| f) {
        return;
    }
    let dtf = 0.5 * dt;
    for i in 0..atoms.len() {
        if atoms.mask[i] & groupbit == 0 {
            continue;
        }
        for (k, _) in free.iter().enumerate().filter(|(_, &f)| f) {
            kick(atoms, i, k, dtf);
        }
    }
}
