//! `fix nve/sphere` (`src/fix_nve_sphere.cpp`): velocity Verlet for position, velocity and spin
//! of solid spheres (inertia 0.4 m R²), in LAMMPS's operation order; chunks of atoms run in parallel
//! (each atom's update is its own, so threads change no bit).

use crate::engine::atoms::Atoms;
use crate::engine::parallel::{for_chunks2, for_chunks3};

/// The per-atom factors of the half-kicks for one timestep, `dtf / m` and `dtfrotate / (r² m)`, each the
/// very division LAMMPS performs at every half-kick, so reading them changes no bit. They depend only on
/// dt, mass and radius, which change between runs or when atoms are reordered, never inside a step: the
/// four divisions per atom and step they replace were most of this fix's time (perf, full box: 19 % of a step).
#[derive(Clone, Debug, Default)]
pub struct NveSphere {
    kick: Vec<[f64; 2]>,
    /// The timestep `kick` was computed for (None before the first `refresh`).
    kick_dt: Option<f64>,
    /// Thread shares with equal numbers of integrated atoms (the group may be a part of the atoms, e.g. all
    /// but the wall spheres at the bottom, which would leave one thread idle half the time).
    shares: Vec<usize>,
}

/// Solid-sphere moment of inertia prefactor.
const INERTIA: f64 = 0.4;

impl NveSphere {
    /// Recomputes the half-kick factors for the atoms as they are now stored; the system calls it whenever
    /// their order, number, masses or radii may have changed (run setup, sort, lost atoms).
    pub fn refresh(&mut self, atoms: &Atoms, groupbit: u32, dt: f64) {
        self.shares = crate::engine::parallel::balanced_bounds(atoms.len(), |i| atoms.mask[i] & groupbit != 0);
        let dtf = 0.5 * dt;
        let dtfrotate = dtf / INERTIA;
        self.kick.clear();
        self.kick.extend(atoms.rmass.iter().zip(&atoms.radius).map(|(&m, &r)| [dtf / m, dtfrotate / (r * r * m)]));
        self.kick_dt = Some(dt);
    }

    /// The factors for these atoms and dt; recomputed here if `refresh` was not called for them (a safety
    /// net: the count and dt are checked, masses and radii are the system's to report).
    fn factors(&mut self, atoms: &Atoms, groupbit: u32, dt: f64) -> (&[[f64; 2]], &[usize]) {
        if self.kick.len() != atoms.len() || self.kick_dt != Some(dt) {
            self.refresh(atoms, groupbit, dt);
        }
        (&self.kick, &self.shares)
    }

    pub fn initial_integrate(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let dtv = dt;
        let (kick, shares) = self.factors(atoms, groupbit, dt);
        let Atoms { x, v, f, omega, torque, mask, .. } = atoms;
        let (f, torque, mask) = (&*f, &*torque, &*mask);
        for_chunks3(x, v, omega, Some(shares), |base, x, v, omega| {
            for k in 0..x.len() {
                let i = base + k;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                let [dtfm, dtirotate] = kick[i];
                v[k][0] += dtfm * f[i][0];
                v[k][1] += dtfm * f[i][1];
                v[k][2] += dtfm * f[i][2];
                x[k][0] += dtv * v[k][0];
                x[k][1] += dtv * v[k][1];
                x[k][2] += dtv * v[k][2];
                omega[k][0] += dtirotate * torque[i][0];
                omega[k][1] += dtirotate * torque[i][1];
                omega[k][2] += dtirotate * torque[i][2];
            }
        });
    }

    pub fn final_integrate(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let (kick, shares) = self.factors(atoms, groupbit, dt);
        let Atoms { v, f, omega, torque, mask, .. } = atoms;
        let (f, torque, mask) = (&*f, &*torque, &*mask);
        for_chunks2(v, omega, Some(shares), |base, v, omega| {
            for k in 0..v.len() {
                let i = base + k;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                let [dtfm, dtirotate] = kick[i];
                v[k][0] += dtfm * f[i][0];
                v[k][1] += dtfm * f[i][1];
                v[k][2] += dtfm * f[i][2];
                omega[k][0] += dtirotate * torque[i][0];
                omega[k][1] += dtirotate * torque[i][1];
                omega[k][2] += dtirotate * torque[i][2];
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::Vec3;

    fn atoms() -> Atoms {
        let mut a = Atoms::default();
        a.push(1, 1, Vec3::new(0.0, 0.0, 0.0), 0.5, 1.0, [0; 3]);
        a.push(2, 1, Vec3::new(1.0, 0.0, 0.0), 0.35, 0.37, [0; 3]);
        a.f[0] = Vec3::new(0.3, -0.7, 1.1);
        a.f[1] = Vec3::new(-0.2, 0.9, 0.4);
        a.torque[0] = Vec3::new(0.05, 0.01, -0.3);
        a.torque[1] = Vec3::new(-0.4, 0.2, 0.6);
        a
    }

    /// The cached factors give LAMMPS's expressions (`dtf / rmass`, `dtfrotate / (r*r*rmass)`, divided at
    /// each half-kick) to the bit, and follow a change of dt and of the atoms without a `refresh`.
    #[test]
    fn cached_kicks_are_lammps_divisions() {
        let mut nve = NveSphere::default();
        for dt in [1e-4, 3e-4] {
            let mut a = atoms();
            nve.initial_integrate(&mut a, 1, dt);
            let b = atoms();
            let dtf = 0.5 * dt;
            for i in 0..2 {
                let dtfm = dtf / b.rmass[i];
                let dtirotate = (dtf / INERTIA) / (b.radius[i] * b.radius[i] * b.rmass[i]);
                for d in 0..3 {
                    let v = b.v[i][d] + dtfm * b.f[i][d];
                    assert_eq!(a.v[i][d].to_bits(), v.to_bits());
                    assert_eq!(a.x[i][d].to_bits(), (b.x[i][d] + dt * v).to_bits());
                    assert_eq!(a.omega[i][d].to_bits(), (b.omega[i][d] + dtirotate * b.torque[i][d]).to_bits());
                }
            }
        }
        // One atom fewer: the factors are recomputed for the atoms now stored.
        let mut a = atoms();
        a.permute(&[1]);
        nve.final_integrate(&mut a, 1, 3e-4);
        assert_eq!(a.v[0][1].to_bits(), (0.0 + (1.5e-4 / 0.37) * 0.9f64).to_bits());
    }
}
