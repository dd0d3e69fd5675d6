//! `fix nve/sphere` (`src/fix_nve_sphere.cpp`): velocity Verlet for position, velocity and spin
//! of solid spheres (inertia 0.4 m R²), in LAMMPS's operation order; chunks of atoms run in parallel
//! (each atom's update is its own, so threads change no bit).

use crate::engine::atoms::Atoms;
use crate::engine::parallel::{for_chunks2, for_chunks3};
use crate::engine::runs::{group_runs, runs_within};
use crate::engine::{components, components_mut};

/// The per-atom factors of the half-kicks for one timestep, `dtf / m` and `dtfrotate / (r² m)`, each the
/// very division LAMMPS performs at every half-kick, so reading them changes no bit. They depend only on
/// dt, mass and radius, which change between runs or when atoms are reordered, never inside a step: the
/// four divisions per atom and step they replace were most of this fix's time (perf, full box: 19 % of a step).
///
/// Each factor is stored once per component (3n values), so that a half-kick is `v[c] += k[c] * f[c]` over the
/// 3n components of a run of the group's atoms: a loop the compiler turns into 256-bit operations (AVX2, chosen
/// at run time), the same multiply and add per component as LAMMPS's. Per atom and step that reads 32 bytes more
/// than one pair of factors; measured on the box's relaxation (3,000 steps, alternating runs) the Modify section
/// went from 0.078-0.084 to 0.063-0.065 ms per step and the step by -2.8 % on one thread, -4.6 % on two (min of 5;
/// callgrind: 593 k -> 97 k instructions per step for initial_integrate, 474 k -> 66 k for final_integrate). The
/// scalar loop (the group bit tested and nine scalar updates per atom) was bound by its instructions, not by
/// memory.
#[derive(Clone, Debug, Default)]
pub struct NveSphere {
    /// `dtf / m` of each atom, three times.
    kick: Vec<f64>,
    /// `dtfrotate / (r² m)` of each atom, three times.
    spin: Vec<f64>,
    /// The timestep the factors were computed for (None before the first `refresh`).
    kick_dt: Option<f64>,
    /// The group's atoms as index ranges [start, end), in storage order (after LAMMPS's spatial sort the grains
    /// and the base spheres each come in long runs).
    runs: Vec<(usize, usize)>,
    /// Thread shares with equal numbers of integrated atoms (the group may be a part of the atoms, e.g. all
    /// but the wall spheres at the bottom, which would leave one thread idle half the time).
    shares: Vec<usize>,
}

/// Solid-sphere moment of inertia prefactor.
const INERTIA: f64 = 0.4;

impl NveSphere {
    /// Recomputes the half-kick factors and the group's runs for the atoms as they are now stored; the system
    /// calls it whenever their order, number, masses, radii or groups may have changed (run setup, sort, lost
    /// atoms).
    pub fn refresh(&mut self, atoms: &Atoms, groupbit: u32, dt: f64) {
        let member = |i: usize| atoms.mask[i] & groupbit != 0;
        self.shares = crate::engine::parallel::balanced_bounds(atoms.len(), member);
        let dtf = 0.5 * dt;
        let dtfrotate = dtf / INERTIA;
        self.kick.clear();
        self.spin.clear();
        for (&m, &r) in atoms.rmass.iter().zip(&atoms.radius) {
            self.kick.extend([dtf / m; 3]);
            self.spin.extend([dtfrotate / (r * r * m); 3]);
        }
        self.kick_dt = Some(dt);
        self.runs = group_runs(&atoms.mask, groupbit);
    }

    /// Recomputes the factors if `refresh` was not called for these atoms and dt (a safety net: the count and dt
    /// are checked, masses, radii and groups are the system's to report).
    fn ensure(&mut self, atoms: &Atoms, groupbit: u32, dt: f64) {
        if self.kick.len() != 3 * atoms.len() || self.kick_dt != Some(dt) {
            self.refresh(atoms, groupbit, dt);
        }
    }

    pub fn initial_integrate(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        self.ensure(atoms, groupbit, dt);
        let (kick, spin, runs) = (&self.kick[..], &self.spin[..], &self.runs[..]);
        let Atoms { x, v, f, omega, torque, .. } = atoms;
        let (f, torque) = (components(f), components(torque));
        for_chunks3(x, v, omega, Some(&self.shares), |base, x, v, omega| {
            let (x, v, omega) = (components_mut(x), components_mut(v), components_mut(omega));
            for (s, e) in runs_within(runs, base, base + v.len() / 3) {
                let (g, l) = (3 * s..3 * e, 3 * (s - base)..3 * (e - base));
                kick_drift(&mut v[l.clone()], &f[g.clone()], &kick[g.clone()], &mut x[l.clone()], dt, &mut omega[l], &torque[g.clone()], &spin[g]);
            }
        });
    }

    pub fn final_integrate(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64) {
        self.ensure(atoms, groupbit, dt);
        let (kick, spin, runs) = (&self.kick[..], &self.spin[..], &self.runs[..]);
        let Atoms { v, f, omega, torque, .. } = atoms;
        let (f, torque) = (components(f), components(torque));
        for_chunks2(v, omega, Some(&self.shares), |base, v, omega| {
            let (v, omega) = (components_mut(v), components_mut(omega));
            for (s, e) in runs_within(runs, base, base + v.len() / 3) {
                let (g, l) = (3 * s..3 * e, 3 * (s - base)..3 * (e - base));
                kick_only(&mut v[l.clone()], &f[g.clone()], &kick[g.clone()], &mut omega[l], &torque[g.clone()], &spin[g]);
            }
        });
    }
}

/// initial_integrate on the components of a run of atoms: v += kick f, x += dt v, omega += spin torque (LAMMPS's
/// operations per component; components are independent, so their order is free).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn kick_drift_body(v: &mut [f64], f: &[f64], kick: &[f64], x: &mut [f64], dt: f64, omega: &mut [f64], torque: &[f64], spin: &[f64]) {
    let n = v.len();
    let (f, kick, x, omega, torque, spin) = (&f[..n], &kick[..n], &mut x[..n], &mut omega[..n], &torque[..n], &spin[..n]);
    for c in 0..n {
        v[c] += kick[c] * f[c];
        x[c] += dt * v[c];
        omega[c] += spin[c] * torque[c];
    }
}

/// final_integrate on the components of a run of atoms: v += kick f, omega += spin torque.
#[inline(always)]
fn kick_body(v: &mut [f64], f: &[f64], kick: &[f64], omega: &mut [f64], torque: &[f64], spin: &[f64]) {
    let n = v.len();
    let (f, kick, omega, torque, spin) = (&f[..n], &kick[..n], &mut omega[..n], &torque[..n], &spin[..n]);
    for c in 0..n {
        v[c] += kick[c] * f[c];
        omega[c] += spin[c] * torque[c];
    }
}

#[allow(clippy::too_many_arguments)]
fn kick_drift(v: &mut [f64], f: &[f64], kick: &[f64], x: &mut [f64], dt: f64, omega: &mut [f64], torque: &[f64], spin: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn wide(v: &mut [f64], f: &[f64], kick: &[f64], x: &mut [f64], dt: f64, omega: &mut [f64], torque: &[f64], spin: &[f64]) {
            kick_drift_body(v, f, kick, x, dt, omega, torque, spin)
        }
        // SAFETY: the processor has AVX2 (tested just above).
        return unsafe { wide(v, f, kick, x, dt, omega, torque, spin) };
    }
    kick_drift_body(v, f, kick, x, dt, omega, torque, spin)
}

fn kick_only(v: &mut [f64], f: &[f64], kick: &[f64], omega: &mut [f64], torque: &[f64], spin: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        unsafe fn wide(v: &mut [f64], f: &[f64], kick: &[f64], omega: &mut [f64], torque: &[f64], spin: &[f64]) {
            kick_body(v, f, kick, omega, torque, spin)
        }
        // SAFETY: the processor has AVX2 (tested just above).
        return unsafe { wide(v, f, kick, omega, torque, spin) };
    }
    kick_body(v, f, kick, omega, torque, spin)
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

    /// A group of scattered atoms and long runs over more than one chunk of the per-atom loops (1,024 atoms):
    /// every member gets LAMMPS's per-atom updates to the bit, every other atom is left untouched.
    #[test]
    fn only_the_group_moves_across_chunks_and_runs() {
        let n = 5000;
        let mut a = Atoms::default();
        for i in 0..n {
            let t = i as f64;
            a.push(i as i64 + 1, 1, Vec3::new(0.1 * t, -0.3 * t, 1.0 + t), 0.4 + 1e-4 * t, 0.9 + 1e-3 * t, [0; 3]);
            a.v[i] = Vec3::new(0.01 * t, 0.02, -0.03 * t);
            a.omega[i] = Vec3::new(-0.5, 0.001 * t, 0.25);
            a.f[i] = Vec3::new(1.0 / (t + 1.0), -2.0, 0.5 * t);
            a.torque[i] = Vec3::new(0.3, -0.001 * t, 1.0 / (t + 2.0));
            // Members: scattered ones below 1,500, none from 1,500 to 2,999, all from 3,000 (across chunks).
            let member = if i < 1500 { i % 7 != 3 } else { i >= 3000 };
            a.mask[i] = if member { 0b11 } else { 0b01 };
        }
        let before = a.clone();
        let dt = 2e-4;
        let mut nve = NveSphere::default();
        nve.refresh(&a, 0b10, dt);
        nve.initial_integrate(&mut a, 0b10, dt);
        nve.final_integrate(&mut a, 0b10, dt);
        let dtf = 0.5 * dt;
        for i in 0..n {
            let b = &before;
            if b.mask[i] & 0b10 == 0 {
                assert_eq!((a.x[i], a.v[i], a.omega[i]), (b.x[i], b.v[i], b.omega[i]), "atom {i} is not in the group");
                continue;
            }
            let dtfm = dtf / b.rmass[i];
            let dtirotate = (dtf / INERTIA) / (b.radius[i] * b.radius[i] * b.rmass[i]);
            for d in 0..3 {
                let v1 = b.v[i][d] + dtfm * b.f[i][d];
                assert_eq!(a.x[i][d].to_bits(), (b.x[i][d] + dt * v1).to_bits(), "x of atom {i}");
                assert_eq!(a.v[i][d].to_bits(), (v1 + dtfm * b.f[i][d]).to_bits(), "v of atom {i}");
                let o1 = b.omega[i][d] + dtirotate * b.torque[i][d];
                assert_eq!(a.omega[i][d].to_bits(), (o1 + dtirotate * b.torque[i][d]).to_bits(), "omega of atom {i}");
            }
        }
    }
}
