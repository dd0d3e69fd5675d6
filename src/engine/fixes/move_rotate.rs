//! `fix move rotate Px Py Pz Rx Ry Rz period` (`src/fix_move.cpp`, style ROTATE): every group atom
//! turns rigidly about the axis through P along R, at angular rate w = 2 pi / period from the fix's
//! creation. With d = x0 - P split into c (along the unit axis r) and a (across it), and b = r x a,
//! the atom sits at P + c + a cos(wt) + b sin(wt) with v = w r x (a cos + b sin), and a finite sphere
//! spins with omega = w r. No component is left free: forces and torques on the group are ignored.
//!
//! `trans/rot Vx Vy Vz Px Py Pz Rx Ry Rz period` (LAMMPS after 29Sep2021, which the oracle lacks) is
//! the same rotation about an axis whose point P moves at V: x gains V t and v gains V.

use super::move_origin::{Backtrack, MoveOrigin};
use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::Vec3;

#[derive(Clone, Debug)]
pub struct MoveRotate {
    /// A point of the axis at the fix's creation, in box units (lattice scaling applied).
    pub point: [f64; 3],
    /// The axis as given, and normalised (`runit`): the rotation uses the unit vector.
    pub axis: [f64; 3],
    runit: [f64; 3],
    pub period: f64,
    /// `omega_rotate` = 2 pi / period.
    omega: f64,
    /// trans/rot: the velocity of the axis point; None for plain rotate.
    pub translate: Option<[f64; 3]>,
    pub origin: MoveOrigin,
}

impl MoveRotate {
    /// `axis` must not be zero (the parser refuses it, as LAMMPS does).
    pub fn new(point: [f64; 3], axis: [f64; 3], period: f64, translate: Option<[f64; 3]>, atoms: &Atoms, domain: &Domain, groupbit: u32, step: i64) -> MoveRotate {
        let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let runit = [axis[0] / len, axis[1] / len, axis[2] / len];
        let omega = std::f64::consts::TAU / period;
        MoveRotate { point, axis, runit, period, omega, translate, origin: MoveOrigin::capture(atoms, domain, groupbit, step) }
    }

    /// Called after the step counter has advanced, as `FixMove::initial_integrate`. The arithmetic follows
    /// LAMMPS's order term by term so that positions agree to the bit.
    pub fn initial_integrate(&self, atoms: &mut Atoms, domain: &Domain, groupbit: u32, dt: f64, step: i64) {
        let delta = self.origin.elapsed(step, dt);
        let arg = self.omega * delta;
        let (cosine, sine) = (arg.cos(), arg.sin());
        let (r, w) = (self.runit, self.omega);
        // trans/rot: the axis point's displacement and velocity, added to the rotation's.
        let carried = self.translate.map(|v| (Vec3::new(v[0] * delta, v[1] * delta, v[2] * delta), Vec3::new(v[0], v[1], v[2])));
        let spin = [w * r[0], w * r[1], w * r[2]];
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let xold = atoms.x[i];
            let (mut x, disp) = self.turn(&self.origin.x0_at(atoms, i), cosine, sine);
            let mut v = Vec3::new(w * (r[1] * disp[2] - r[2] * disp[1]), w * (r[2] * disp[0] - r[0] * disp[2]), w * (r[0] * disp[1] - r[1] * disp[0]));
            if let Some((shift, vp)) = carried {
                x += shift;
                v += vp;
            }
            atoms.x[i] = x;
            atoms.v[i] = v;
            // LAMMPS gives the rotation's spin to finite spheres only (`radius > 0`); point particles keep theirs.
            if atoms.radius[i] > 0.0 {
                atoms.omega[i] = Vec3::new(spin[0], spin[1], spin[2]);
            }
            domain.remap_near(&mut atoms.x[i], &xold);
        }
    }

    /// The position of `x0` turned by the angle of `cosine` and `sine` about the axis, and its displacement from
    /// the axis (the lever arm of the velocity): `FixMove`'s arithmetic in its order, shared by the motion and by
    /// `Backtrack::back_to_origin`.
    fn turn(&self, x0: &Vec3, cosine: f64, sine: f64) -> (Vec3, [f64; 3]) {
        let (r, p) = (self.runit, self.point);
        let d = [x0[0] - p[0], x0[1] - p[1], x0[2] - p[2]];
        let ddotr = d[0] * r[0] + d[1] * r[1] + d[2] * r[2];
        let c = [ddotr * r[0], ddotr * r[1], ddotr * r[2]];
        let a = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
        let b = [r[1] * a[2] - r[2] * a[1], r[2] * a[0] - r[0] * a[2], r[0] * a[1] - r[1] * a[0]];
        let disp = [a[0] * cosine + b[0] * sine, a[1] * cosine + b[1] * sine, a[2] * cosine + b[2] * sine];
        (Vec3::new(p[0] + c[0] + disp[0], p[1] + c[1] + disp[1], p[2] + c[2] + disp[2]), disp)
    }

    /// The unit axis the rotation turns about.
    pub fn unit_axis(&self) -> [f64; 3] {
        self.runit
    }
}

impl Backtrack for MoveRotate {
    fn origin_mut(&mut self) -> &mut MoveOrigin {
        &mut self.origin
    }

    /// `FixMove::set_arrays`: the position turned back by w delta. LAMMPS turns the wrapped position `x`, not the
    /// unwrapped one (the same in a box without periodic sides); we follow it. trans/rot first takes back the
    /// axis point's travel V delta (29Sep2021 has no trans/rot to compare with: this inverts the motion above).
    fn back_to_origin(&self, x: &Vec3, _: Vec3, delta: f64) -> Option<Vec3> {
        let arg = -self.omega * delta;
        let (cosine, sine) = (arg.cos(), arg.sin());
        let x = match self.translate {
            Some(v) => Vec3::new(x[0] - v[0] * delta, x[1] - v[1] * delta, x[2] - v[2] * delta),
            None => *x,
        };
        Some(self.turn(&x, cosine, sine).0)
    }
}
