//! `fix nve/sphere` (`src/fix_nve_sphere.cpp`): velocity Verlet for position, velocity and spin
//! of solid spheres (inertia 0.4 m R²), in LAMMPS's operation order; chunks of atoms run in parallel
//! (each atom's update is its own, so threads change no bit).

use crate::engine::atoms::Atoms;
use crate::engine::parallel::{for_chunks2, for_chunks3};

#[derive(Clone, Debug, Default)]
pub struct NveSphere;

/// Solid-sphere moment of inertia prefactor.
const INERTIA: f64 = 0.4;

impl NveSphere {
    pub fn initial_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let dtv = dt;
        let dtf = 0.5 * dt;
        let dtfrotate = dtf / INERTIA;
        let Atoms { x, v, f, omega, torque, radius, rmass, mask, .. } = atoms;
        let (f, torque, radius, rmass, mask) = (&*f, &*torque, &*radius, &*rmass, &*mask);
        for_chunks3(x, v, omega, |base, x, v, omega| {
            for k in 0..x.len() {
                let i = base + k;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                let dtfm = dtf / rmass[i];
                v[k][0] += dtfm * f[i][0];
                v[k][1] += dtfm * f[i][1];
                v[k][2] += dtfm * f[i][2];
                x[k][0] += dtv * v[k][0];
                x[k][1] += dtv * v[k][1];
                x[k][2] += dtv * v[k][2];
                let dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i]);
                omega[k][0] += dtirotate * torque[i][0];
                omega[k][1] += dtirotate * torque[i][1];
                omega[k][2] += dtirotate * torque[i][2];
            }
        });
    }

    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let dtf = 0.5 * dt;
        let dtfrotate = dtf / INERTIA;
        let Atoms { v, f, omega, torque, radius, rmass, mask, .. } = atoms;
        let (f, torque, radius, rmass, mask) = (&*f, &*torque, &*radius, &*rmass, &*mask);
        for_chunks2(v, omega, |base, v, omega| {
            for k in 0..v.len() {
                let i = base + k;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                let dtfm = dtf / rmass[i];
                v[k][0] += dtfm * f[i][0];
                v[k][1] += dtfm * f[i][1];
                v[k][2] += dtfm * f[i][2];
                let dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i]);
                omega[k][0] += dtirotate * torque[i][0];
                omega[k][1] += dtirotate * torque[i][1];
                omega[k][2] += dtirotate * torque[i][2];
            }
        });
    }
}
