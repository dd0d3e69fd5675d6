//! `fix nve/sphere` (`src/fix_nve_sphere.cpp`): velocity Verlet for position, velocity and spin
//! of solid spheres (inertia 0.4 m R²), in LAMMPS's operation order.

use crate::engine::atoms::Atoms;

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
        for i in 0..x.len() {
            if mask[i] & groupbit == 0 {
                continue;
            }
            let dtfm = dtf / rmass[i];
            v[i][0] += dtfm * f[i][0];
            v[i][1] += dtfm * f[i][1];
            v[i][2] += dtfm * f[i][2];
            x[i][0] += dtv * v[i][0];
            x[i][1] += dtv * v[i][1];
            x[i][2] += dtv * v[i][2];
            let dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i]);
            omega[i][0] += dtirotate * torque[i][0];
            omega[i][1] += dtirotate * torque[i][1];
            omega[i][2] += dtirotate * torque[i][2];
        }
    }

    pub fn final_integrate(&self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        let dtf = 0.5 * dt;
        let dtfrotate = dtf / INERTIA;
        let Atoms { v, f, omega, torque, radius, rmass, mask, .. } = atoms;
        for i in 0..v.len() {
            if mask[i] & groupbit == 0 {
                continue;
            }
            let dtfm = dtf / rmass[i];
            v[i][0] += dtfm * f[i][0];
            v[i][1] += dtfm * f[i][1];
            v[i][2] += dtfm * f[i][2];
            let dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i]);
            omega[i][0] += dtirotate * torque[i][0];
            omega[i][1] += dtirotate * torque[i][1];
            omega[i][2] += dtirotate * torque[i][2];
        }
    }
}
