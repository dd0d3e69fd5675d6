//! `fix gravity g vector x y z | spherical phi theta | chute angle` (`src/fix_gravity.cpp`): f += m a with
//! a = g * (unit direction), the direction as `FixGravity::set_acceleration` derives it.

use crate::engine::atoms::Atoms;
use crate::engine::runs::{group_runs, runs_within};
use crate::engine::{components_mut, Vec3};

#[derive(Clone, Debug)]
pub struct Gravity {
    /// Acceleration vector, computed once as LAMMPS's `set_acceleration` does.
    pub acc: Vec3,
    /// The magnitude as given (`FixGravity::magnitude`, which fix pour reads for its fall time).
    pub magnitude: f64,
    /// The unit direction (LAMMPS's xgrav, ygrav, zgrav), which fix pour checks points down.
    pub unit: Vec3,
    /// Per component of each atom, `m * a`: the product LAMMPS forms at every step (`massone*xacc`), the same
    /// each time, so adding it is `f[c] += force[c]` over the components of the group's runs, a loop of vector
    /// additions instead of a test of the group bit and three scalar updates per atom (the box's relaxation:
    /// Modify section 0.064-0.082 -> 0.061-0.066 ms per step, 4 alternating runs on a noisy machine).
    force: Vec<f64>,
    /// The group's atoms (`runs::group_runs`).
    runs: Vec<(usize, usize)>,
    /// `disable`: no force (the magnitude stays for fix pour's schedule).
    pub disabled: bool,
}

impl Gravity {
    pub fn new(magnitude: f64, dir: Vec3) -> Gravity {
        let length = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        let unit = Vec3::new(dir[0] / length, dir[1] / length, dir[2] / length);
        Gravity::along(magnitude, unit)
    }

    /// `vector x y z` of a 2-D box: the direction normalised in the plane, z dropped (`set_acceleration`).
    pub fn in_plane(magnitude: f64, dir: Vec3) -> Gravity {
        let length = (dir[0] * dir[0] + dir[1] * dir[1]).sqrt();
        Gravity::along(magnitude, Vec3::new(dir[0] / length, dir[1] / length, 0.0))
    }

    /// `spherical phi theta` (degrees): in 3-D the direction at polar angle theta from +z and azimuth phi from
    /// +x; in 2-D (`dimension` 2) phi is ignored and theta is the angle from +y: (sin theta, cos theta, 0).
    /// So examples/pour/in.pour.2d's `spherical 0.0 -180.0` pulls along -y with an x component of
    /// sin(-pi) = -1.2e-16, which LAMMPS adds to every force, and so do we.
    pub fn spherical(magnitude: f64, phi: f64, theta: f64, dimension: usize) -> Gravity {
        // LAMMPS converts with MY_PI/180 once and multiplies each angle by it.
        let degree2rad = std::f64::consts::PI / 180.0;
        let unit = if dimension == 2 {
            Vec3::new((degree2rad * theta).sin(), (degree2rad * theta).cos(), 0.0)
        } else {
            Vec3::new((degree2rad * theta).sin() * (degree2rad * phi).cos(), (degree2rad * theta).sin() * (degree2rad * phi).sin(), (degree2rad * theta).cos())
        };
        Gravity::along(magnitude, unit)
    }

    /// `chute angle`: `spherical 0 (180 - angle)`, gravity tilted by `angle` from -z towards +x.
    pub fn chute(magnitude: f64, angle: f64, dimension: usize) -> Gravity {
        Gravity::spherical(magnitude, 0.0, 180.0 - angle, dimension)
    }

    fn along(magnitude: f64, unit: Vec3) -> Gravity {
        Gravity { acc: Vec3::new(magnitude * unit[0], magnitude * unit[1], magnitude * unit[2]), magnitude, unit, force: Vec::new(), runs: Vec::new(), disabled: false }
    }

    /// A variable magnitude's value at this step (`FixGravity::post_force` then `set_acceleration`): the
    /// acceleration and the per-atom forces follow it.
    pub fn set_magnitude(&mut self, magnitude: f64, atoms: &Atoms, groupbit: u32) {
        if magnitude.to_bits() == self.magnitude.to_bits() && self.force.len() == 3 * atoms.len() {
            return;
        }
        let u = self.unit;
        self.magnitude = magnitude;
        self.acc = Vec3::new(magnitude * u[0], magnitude * u[1], magnitude * u[2]);
        self.refresh(atoms, groupbit);
    }

    /// Recomputes the forces and the group's runs for the atoms as they are now stored (the system calls it
    /// whenever their order, number, masses or groups may have changed).
    pub fn refresh(&mut self, atoms: &Atoms, groupbit: u32) {
        let acc = self.acc;
        self.force.clear();
        self.force.extend(atoms.rmass.iter().flat_map(|&m| [m * acc[0], m * acc[1], m * acc[2]]));
        self.runs = group_runs(&atoms.mask, groupbit);
    }

    pub fn post_force(&mut self, atoms: &mut Atoms, groupbit: u32) {
        if self.disabled {
            return;
        }
        // A safety net: the count is checked, masses and groups are the system's to report.
        if self.force.len() != 3 * atoms.len() {
            self.refresh(atoms, groupbit);
        }
        let (force, runs) = (&self.force[..], &self.runs[..]);
        crate::engine::parallel::for_chunks1(&mut atoms.f, |base, f| {
            let f = components_mut(f);
            for (s, e) in runs_within(runs, base, base + f.len() / 3) {
                add(&mut f[3 * (s - base)..3 * (e - base)], &force[3 * s..3 * e]);
            }
        });
    }
}

/// f[c] += g[c].
#[inline(always)]
fn add_body(f: &mut [f64], g: &[f64]) {
    let g = &g[..f.len()];
    for c in 0..f.len() {
        f[c] += g[c];
    }
}

fn add(f: &mut [f64], g: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        unsafe fn wide(f: &mut [f64], g: &[f64]) {
            add_body(f, g)
        }
        // SAFETY: the processor has AVX2 (tested just above).
        return unsafe { wide(f, g) };
    }
    add_body(f, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// LAMMPS's `f += massone * acc` per component of the group's atoms, to the bit; the others untouched; a
    /// change in the atoms' number is followed without a refresh.
    #[test]
    fn adds_m_times_a_to_the_group() {
        let mut a = Atoms::default();
        for i in 0..3000 {
            a.push(i as i64 + 1, 1, Vec3::zeros(), 0.5, 0.7 + 1e-3 * i as f64, [0; 3]);
            a.f[i] = Vec3::new(0.1, -0.2 * i as f64, 3.0);
            a.mask[i] = if i % 5 == 1 || i > 2000 { 0b11 } else { 0b01 };
        }
        let before = a.clone();
        let mut g = Gravity::new(9.81, Vec3::new(0.3, -0.1, -1.0));
        g.post_force(&mut a, 0b10);
        for i in 0..3000 {
            for d in 0..3 {
                let want = if before.mask[i] & 0b10 != 0 { before.f[i][d] + before.rmass[i] * g.acc[d] } else { before.f[i][d] };
                assert_eq!(a.f[i][d].to_bits(), want.to_bits(), "atom {i}");
            }
        }
        a.permute(&(0..2999).collect::<Vec<_>>());
        g.post_force(&mut a, 0b10);
        assert_eq!(a.f[2998][2].to_bits(), ((3.0 + before.rmass[2998] * g.acc[2]) + before.rmass[2998] * g.acc[2]).to_bits());
    }
}
