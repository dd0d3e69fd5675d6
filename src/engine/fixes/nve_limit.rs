//! `fix nve/limit xmax` (`src/fix_nve_limit.cpp`): velocity Verlet of the translational motion whose speed is
//! capped after each half kick so that no atom moves more than xmax in a step; spins are not integrated.

use crate::engine::atoms::Atoms;

#[derive(Clone, Debug)]
pub struct NveLimit {
    pub xlimit: f64,
    /// How many times a speed was capped in the current run (the fix's scalar), reset at each run's setup.
    pub ncount: u64,
}

impl NveLimit {
    pub fn new(xlimit: f64) -> NveLimit {
        NveLimit { xlimit, ncount: 0 }
    }

    /// `FixNVELimit::init`, at each run's setup.
    pub fn init(&mut self) {
        self.ncount = 0;
    }

    /// The half kick and the cap, as both halves of the step do them.
    fn kick(&mut self, atoms: &mut Atoms, i: usize, dtf: f64, vlimitsq: f64) {
        let dtfm = dtf / atoms.rmass[i];
        let f = atoms.f[i];
        let v = &mut atoms.v[i];
        v[0] += dtfm * f[0];
        v[1] += dtfm * f[1];
        v[2] += dtfm * f[2];
        let vsq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        if vsq > vlimitsq {
            self.ncount += 1;
            let scale = (vlimitsq / vsq).sqrt();
            v[0] *= scale;
            v[1] *= scale;
            v[2] *= scale;
        }
    }

    fn limits(&self, dt: f64) -> (f64, f64) {
        // ftm2v is 1 in the unit systems sablier has (lj, si).
        let dtf = 0.5 * dt;
        (dtf, (self.xlimit / dt) * (self.xlimit / dt))
    }

    pub fn initial_integrate(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let (dtf, vlimitsq) = self.limits(dt);
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                self.kick(atoms, i, dtf, vlimitsq);
                let v = atoms.v[i];
                let x = &mut atoms.x[i];
                x[0] += dt * v[0];
                x[1] += dt * v[1];
                x[2] += dt * v[2];
            }
        }
    }

    pub fn final_integrate(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let (dtf, vlimitsq) = self.limits(dt);
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                self.kick(atoms, i, dtf, vlimitsq);
            }
        }
    }
}
