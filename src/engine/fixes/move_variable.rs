//! `fix move variable` (`src/fix_move.cpp`): per dimension, x = xoriginal + d(t) and/or v = v(t)
//! from equal-style variables evaluated by the interpreter at each step (after the step
//! counter increments). A dimension with neither is integrated freely (`move_free.rs`); spin and
//! torque are never touched, as in LAMMPS.

use super::move_free;
use super::move_origin::{Backtrack, MoveOrigin};
use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::Vec3;

/// Below this many moving atoms the loop is shorter than a parallel section's start.
const PARALLEL_MIN_MEMBERS: usize = 1024;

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

    /// `values` holds the six evaluated variables (only entries marked in `given` are read). Visits the group's
    /// atoms from the origin's member list (the base and walls: thousands of atoms, shared between threads above
    /// `PARALLEL_MIN_MEMBERS`), or tests every atom's mask when the list is not current.
    pub fn initial_integrate(&self, atoms: &mut Atoms, domain: &Domain, groupbit: u32, dt: f64, values: &[f64; 6]) {
        let (dtf, dtv) = (0.5 * dt, dt);
        let n = atoms.len();
        let all: Vec<u32>;
        let members = match self.origin.members(n) {
            Some(m) => m,
            None => {
                all = (0..n as u32).filter(|&i| atoms.mask[i as usize] & groupbit != 0).collect();
                &all
            }
        };
        let Atoms { x, v, f, rmass, tag, .. } = atoms;
        let x0 = self.origin.slots(tag);
        // One atom's update: it reads and writes only that atom's entries, so any split of the members gives the
        // same bits.
        let one = |i: usize, x: &mut Vec3, v: &mut Vec3| {
            let xold = *x;
            let x0 = x0.get(i);
            for d in 0..3 {
                let (dg, vg) = (self.given[d], self.given[d + 3]);
                if dg && vg {
                    v[d] = values[d + 3];
                    x[d] = x0[d] + values[d];
                } else if dg {
                    x[d] = x0[d] + values[d];
                } else if vg {
                    v[d] = values[d + 3];
                    x[d] += dtv * v[d];
                } else {
                    move_free::kick_drift_one(&mut x[d], &mut v[d], f[i][d], rmass[i], dtf, dtv);
                }
            }
            domain.remap_near(x, &xold);
        };
        let pool = crate::engine::pool::pool();
        if members.len() < PARALLEL_MIN_MEMBERS || pool.threads() <= 1 {
            for &i in members {
                let i = i as usize;
                one(i, &mut x[i], &mut v[i]);
            }
            return;
        }
        // Serial, this loop was 4.8 % of a one-thread tap step on the cylinder of spheres (its walls move with
        // the base) and all of it waited for by the other thread.
        // The members are increasing slots (both sources filter 0..n in order), so the last bounds them all.
        assert!(members.last().is_none_or(|&i| (i as usize) < x.len().min(v.len())), "fix move members out of range");
        debug_assert!(members.windows(2).all(|w| w[0] < w[1]), "fix move members not increasing");
        let (px, pv) = (crate::engine::pool::SharedMut::new(x), crate::engine::pool::SharedMut::new(v));
        // `run_pinned` runs one share per thread of the pool, whatever `threads()` says now.
        let nt = pool.size();
        pool.run_pinned(&|t| {
            for &i in &members[members.len() * t / nt..members.len() * (t + 1) / nt] {
                let i = i as usize;
                // SAFETY: the members are distinct atoms (increasing slots of one group), the last in range (above),
                // and the threads take disjoint parts of the list, so atom i's x and v are this thread's alone.
                let (x, v) = unsafe { (&mut px.chunk(i, i + 1)[0], &mut pv.chunk(i, i + 1)[0]) };
                one(i, x, v);
            }
        });
    }

    /// Second half-kick for the dimensions no variable controls.
    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let free = [0, 1, 2].map(|k| !self.given[k] && !self.given[k + 3]);
        move_free::final_integrate(atoms, groupbit, dt, free);
    }
}

impl Backtrack for MoveVariable {
    fn origin_mut(&mut self) -> &mut MoveOrigin {
        &mut self.origin
    }

    /// The variables' past values are not kept, so an atom cannot be taken back along them (`FixMove::set_arrays`
    /// stops the run: "Cannot add atoms to fix move variable").
    fn back_to_origin(&self, _: &Vec3, _: Vec3, _: f64) -> Option<Vec3> {
        None
    }
}
