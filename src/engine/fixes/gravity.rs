//! `fix gravity g vector x y z` (`src/fix_gravity.cpp`): f += m a with a = g * unit(direction).

use crate::engine::atoms::Atoms;
use crate::engine::Vec3;

#[derive(Clone, Debug)]
pub struct Gravity {
    /// Acceleration vector, computed once as LAMMPS's `set_acceleration` does.
    pub acc: Vec3,
}

impl Gravity {
    pub fn new(magnitude: f64, dir: Vec3) -> Gravity {
        let length = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        let unit = Vec3::new(dir[0] / length, dir[1] / length, dir[2] / length);
        Gravity { acc: Vec3::new(magnitude * unit[0], magnitude * unit[1], magnitude * unit[2]) }
    }

    pub fn post_force(&self, atoms: &mut Atoms, groupbit: u32) {
        let Atoms { f, rmass, mask, .. } = atoms;
        let (rmass, mask, acc) = (&*rmass, &*mask, self.acc);
        crate::engine::parallel::for_chunks1(f, |base, f| {
            for (k, f) in f.iter_mut().enumerate() {
                let i = base + k;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                let m = rmass[i];
                f[0] += m * acc[0];
                f[1] += m * acc[1];
                f[2] += m * acc[2];
            }
        });
    }
}
