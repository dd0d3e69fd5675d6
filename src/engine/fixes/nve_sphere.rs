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
/// A half-kick runs over a run of the group's atoms as `v[c] += k[c/3] * f[c]` on its components: with AVX2 four
/// atoms' twelve components are three 256-bit operations, each atom's factor spread over its three components by
/// a permute (the same multiply and add per component as LAMMPS's). Measured on the box's relaxation (3,000 steps,
/// alternating runs): the step -2.8 % on one thread, -4.6 % on two against the per-atom loop with its group-bit
/// test (callgrind: 593 k -> 97 k instructions per step for initial_integrate, 474 k -> 66 k for final_integrate),
/// with the factors then stored once per component; one factor per atom (32 bytes less read per atom and
/// half-kick) then took the Modify section from 0.057 to 0.044 ms per step (3 alternating runs each): the passes
/// right after the force pass wait on memory.
#[derive(Clone, Debug, Default)]
pub struct NveSphere {
    /// `dtf / m` of each atom.
    kick: Vec<f64>,
    /// `dtfrotate / (r² m)` of each atom.
    spin: Vec<f64>,
    /// The timestep the factors were computed for (None before the first `refresh`).
    kick_dt: Option<f64>,
    /// The group's atoms as index ranges (`runs::group_runs`).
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
        self.shares = crate::engine::parallel::balanced_bounds(atoms.len(), |i| atoms.mask[i] & groupbit != 0);
        let dtf = 0.5 * dt;
        let dtfrotate = dtf / INERTIA;
        self.kick.clear();
        self.kick.extend(atoms.rmass.iter().map(|&m| dtf / m));
        self.spin.clear();
        self.spin.extend(atoms.rmass.iter().zip(&atoms.radius).map(|(&m, &r)| dtfrotate / (r * r * m)));
        self.kick_dt = Some(dt);
        self.runs = group_runs(&atoms.mask, groupbit);
    }

    /// Recomputes the factors if `refresh` was not called for these atoms and dt (a safety net: the count and dt
    /// are checked, masses, radii and groups are the system's to report).
    fn ensure(&mut self, atoms: &Atoms, groupbit: u32, dt: f64) {
        if self.kick.len() != atoms.len() || self.kick_dt != Some(dt) {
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
                let run = Run { f: &f[3 * s..3 * e], torque: &torque[3 * s..3 * e], kick: &kick[s..e], spin: &spin[s..e] };
                let l = 3 * (s - base)..3 * (e - base);
                half_kick::<true>(&run, &mut v[l.clone()], &mut omega[l.clone()], &mut x[l], dt);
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
                let run = Run { f: &f[3 * s..3 * e], torque: &torque[3 * s..3 * e], kick: &kick[s..e], spin: &spin[s..e] };
                let l = 3 * (s - base)..3 * (e - base);
                half_kick::<false>(&run, &mut v[l.clone()], &mut omega[l], &mut [], dt);
            }
        });
    }
}

/// What a half-kick of a run of atoms reads: their force and torque components and their two factors.
struct Run<'a> {
    f: &'a [f64],
    torque: &'a [f64],
    kick: &'a [f64],
    spin: &'a [f64],
}

/// v += kick f and omega += spin torque on a run's components, then with `DRIFT` x += dt v (initial_integrate;
/// without, final_integrate): LAMMPS's operations per component, whose order across components is free.
fn half_kick<const DRIFT: bool>(run: &Run, v: &mut [f64], omega: &mut [f64], x: &mut [f64], dt: f64) {
    let n = run.kick.len();
    assert!(v.len() == 3 * n && omega.len() == 3 * n && run.f.len() == 3 * n && run.torque.len() == 3 * n && run.spin.len() == n && (!DRIFT || x.len() == 3 * n));
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2 (tested just above); the lengths are asserted above.
        done = unsafe { half_kick_avx2::<DRIFT>(run, v, omega, x, dt) };
    }
    for a in done..n {
        for c in 3 * a..3 * a + 3 {
            v[c] += run.kick[a] * run.f[c];
            if DRIFT {
                x[c] += dt * v[c];
            }
            omega[c] += run.spin[a] * run.torque[c];
        }
    }
}

/// `half_kick` on the run's whole quads of atoms; returns how many atoms it did.
///
/// # Safety
/// The processor must have AVX2; the slices must have the lengths `half_kick` asserts.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn half_kick_avx2<const DRIFT: bool>(run: &Run, v: &mut [f64], omega: &mut [f64], x: &mut [f64], dt: f64) -> usize {
    use std::arch::x86_64::*;
    let quads = run.kick.len() / 4 * 4;
    let dtv = _mm256_set1_pd(dt);
    // Four atoms' factors [k0 k1 k2 k3] over their twelve components: [k0 k0 k0 k1], [k1 k1 k2 k2], [k2 k3 k3 k3].
    let spread = |k: __m256d| [_mm256_permute4x64_pd::<0x40>(k), _mm256_permute4x64_pd::<0xA5>(k), _mm256_permute4x64_pd::<0xFE>(k)];
    for a in (0..quads).step_by(4) {
        let (k, w) = (spread(_mm256_loadu_pd(run.kick.as_ptr().add(a))), spread(_mm256_loadu_pd(run.spin.as_ptr().add(a))));
        for j in 0..3 {
            let c = 3 * a + 4 * j;
            let pv = v.as_mut_ptr().add(c);
            let nv = _mm256_add_pd(_mm256_loadu_pd(pv), _mm256_mul_pd(k[j], _mm256_loadu_pd(run.f.as_ptr().add(c))));
            _mm256_storeu_pd(pv, nv);
            if DRIFT {
                let px = x.as_mut_ptr().add(c);
                _mm256_storeu_pd(px, _mm256_add_pd(_mm256_loadu_pd(px), _mm256_mul_pd(dtv, nv)));
            }
            let po = omega.as_mut_ptr().add(c);
            _mm256_storeu_pd(po, _mm256_add_pd(_mm256_loadu_pd(po), _mm256_mul_pd(w[j], _mm256_loadu_pd(run.torque.as_ptr().add(c)))));
        }
    }
    quads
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
