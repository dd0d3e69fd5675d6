//! `fix enforce2d` (`src/fix_enforce2d.cpp`): keeps a 2-D simulation in its plane by zeroing, for the group's
//! atoms, the z components of velocity and force and the x, y components of angular velocity and torque. It is a
//! post_force fix (and its setup calls post_force), so it acts where it stands in the definition order among
//! the post_force fixes: forces added by fixes defined after it keep their out-of-plane part, as in LAMMPS.

use crate::engine::atoms::Atoms;

/// `FixEnforce2D::post_force` for the atoms in `groupbit` (atom_style sphere has omega and torque, no angmom).
pub fn post_force(atoms: &mut Atoms, groupbit: u32) {
    for i in 0..atoms.len() {
        if atoms.mask[i] & groupbit != 0 {
            atoms.v[i][2] = 0.0;
            atoms.f[i][2] = 0.0;
            atoms.omega[i][0] = 0.0;
            atoms.omega[i][1] = 0.0;
            atoms.torque[i][0] = 0.0;
            atoms.torque[i][1] = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::Vec3;

    /// Only the group's atoms lose their out-of-plane parts; the in-plane ones are untouched.
    #[test]
    fn zeroes_out_of_plane_components_of_the_group() {
        let mut a = Atoms::default();
        a.push(1, 1, Vec3::zeros(), 0.5, 1.0, [0; 3]);
        a.push(2, 1, Vec3::zeros(), 0.5, 1.0, [0; 3]);
        a.mask[1] = 0b11;
        for i in 0..2 {
            a.v[i] = Vec3::new(1.0, 2.0, 3.0);
            a.f[i] = Vec3::new(4.0, 5.0, 6.0);
            a.omega[i] = Vec3::new(7.0, 8.0, 9.0);
            a.torque[i] = Vec3::new(10.0, 11.0, 12.0);
        }
        post_force(&mut a, 0b10);
        assert_eq!((a.v[0], a.f[0]), (Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0)));
        assert_eq!((a.v[1], a.f[1]), (Vec3::new(1.0, 2.0, 0.0), Vec3::new(4.0, 5.0, 0.0)));
        assert_eq!((a.omega[1], a.torque[1]), (Vec3::new(0.0, 0.0, 9.0), Vec3::new(0.0, 0.0, 12.0)));
    }
}
