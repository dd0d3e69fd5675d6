//! `fix move wiggle Ax Ay Az period` (`src/fix_move.cpp`, style WIGGLE): each given component
//! follows x = x0 + A sin(w (t - t0)) with v = A w cos(w (t - t0)), w = 2 pi / period; a NULL
//! component is integrated freely (`move_free.rs`). The origin is the fix's creation step, not
//! the run's start (unlike `swiggle()` in a variable, which restarts each run).

use super::move_free;
use super::move_origin::{Backtrack, MoveOrigin};
use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::Vec3;

#[derive(Clone, Debug)]
pub struct MoveWiggle {
    /// Amplitude per dimension; None for NULL.
    pub amplitude: [Option<f64>; 3],
    pub period: f64,
    /// `omega_rotate` = MY_2PI / period.
    omega: f64,
    pub origin: MoveOrigin,
}

impl MoveWiggle {
    pub fn new(amplitude: [Option<f64>; 3], period: f64, atoms: &Atoms, domain: &Domain, groupbit: u32, step: i64) -> MoveWiggle {
        MoveWiggle { amplitude, period, omega: std::f64::consts::TAU / period, origin: MoveOrigin::capture(atoms, domain, groupbit, step) }
    }

    pub fn initial_integrate(&self, atoms: &mut Atoms, domain: &Domain, groupbit: u32, dt: f64, step: i64) {
        let arg = self.omega * self.origin.elapsed(step, dt);
        let sine = arg.sin();
        let cosine = arg.cos();
        let (dtf, dtv) = (0.5 * dt, dt);
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let xold = atoms.x[i];
            let x0 = self.origin.x0_at(atoms, i);
            for k in 0..3 {
                match self.amplitude[k] {
                    Some(a) => {
                        // Same association as LAMMPS: (A * w) * cos.
                        atoms.v[i][k] = a * self.omega * cosine;
                        atoms.x[i][k] = x0[k] + a * sine;
                    }
                    None => move_free::kick_drift(atoms, i, k, dtf, dtv),
                }
            }
            domain.remap_near(&mut atoms.x[i], &xold);
        }
    }

    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        move_free::final_integrate(atoms, groupbit, dt, self.amplitude.map(|a| a.is_none()));
    }
}

impl Backtrack for MoveWiggle {
    fn origin_mut(&mut self) -> &mut MoveOrigin {
        &mut self.origin
    }

    /// `FixMove::set_arrays`: the unwrapped position less A sin(w delta) in each prescribed component.
    fn back_to_origin(&self, _: &Vec3, unwrapped: Vec3, delta: f64) -> Option<Vec3> {
        let sine = (self.omega * delta).sin();
        let mut x0 = unwrapped;
        for k in 0..3 {
            if let Some(a) = self.amplitude[k] {
                x0[k] -= a * sine;
            }
        }
        Some(x0)
    }
}
