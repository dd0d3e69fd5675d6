//! `fix move linear Vx Vy Vz` (`src/fix_move.cpp`, style LINEAR): each given component follows
//! x = x0 + V (t - t0) with v = V; a NULL component is integrated freely (`move_free.rs`).
//! Lattice scaling is 1 (no `lattice` command exists in sablier), so `units box|lattice` agree.

use super::move_free;
use super::move_origin::{Backtrack, MoveOrigin};
use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::Vec3;

#[derive(Clone, Debug)]
pub struct MoveLinear {
    /// Prescribed velocity per dimension; None for NULL.
    pub velocity: [Option<f64>; 3],
    pub origin: MoveOrigin,
}

impl MoveLinear {
    pub fn new(velocity: [Option<f64>; 3], atoms: &Atoms, domain: &Domain, groupbit: u32, step: i64) -> MoveLinear {
        MoveLinear { velocity, origin: MoveOrigin::capture(atoms, domain, groupbit, step) }
    }

    /// Called after the step counter has advanced, as `FixMove::initial_integrate`.
    pub fn initial_integrate(&self, atoms: &mut Atoms, domain: &Domain, groupbit: u32, dt: f64, step: i64) {
        let delta = self.origin.elapsed(step, dt);
        let (dtf, dtv) = (0.5 * dt, dt);
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let xold = atoms.x[i];
            let x0 = self.origin.x0_at(atoms, i);
            for k in 0..3 {
                match self.velocity[k] {
                    Some(vk) => {
                        atoms.v[i][k] = vk;
                        atoms.x[i][k] = x0[k] + vk * delta;
                    }
                    None => move_free::kick_drift(atoms, i, k, dtf, dtv),
                }
            }
            domain.remap_near(&mut atoms.x[i], &xold);
        }
    }

    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        move_free::final_integrate(atoms, groupbit, dt, self.velocity.map(|v| v.is_none()));
    }
}

impl Backtrack for MoveLinear {
    fn origin_mut(&mut self) -> &mut MoveOrigin {
        &mut self.origin
    }

    /// `FixMove::set_arrays`: the unwrapped position less V delta in each prescribed component.
    fn back_to_origin(&self, _: &Vec3, unwrapped: Vec3, delta: f64) -> Option<Vec3> {
        let mut x0 = unwrapped;
        for k in 0..3 {
            if let Some(vk) = self.velocity[k] {
                x0[k] -= vk * delta;
            }
        }
        Some(x0)
    }
}
