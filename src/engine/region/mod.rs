//! Geometric regions (`src/region.cpp`): the shapes, inside tests for groups and counts, and
//! `Region::surface`, which hands out to the shape modules (`block.rs`, `cylinder.rs`) the
//! surface contacts `fix wall/gran/region` uses.

use super::Vec3;

mod block;
mod cylinder;

/// Size of the contact buffer: a block can be near all six planes (`cmax` in LAMMPS).
pub const CMAX: usize = 6;

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis 0/1/2 = x/y/z; (c1, c2) are the other two coordinates of the axis, in x,y,z order.
    Cylinder { axis: usize, c1: f64, c2: f64, radius: f64, lo: f64, hi: f64 },
    Block { lo: Vec3, hi: Vec3 },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub id: String,
    pub shape: Shape,
    /// `side in` (default) or `out`.
    pub interior: bool,
    /// `open` faces; numbering as in the region doc (cylinder: 1 lo cap, 2 hi cap, 3 side;
    /// block: 1..6 = xlo xhi ylo yhi zlo zhi), stored 0-based.
    pub open: [bool; 6],
}

/// One wall contact: distance `r` from the surface, vector from the surface point to the
/// centre, and which face (`iwall`), as `Region::contact` in LAMMPS.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    pub r: f64,
    pub del: Vec3,
    pub iwall: usize,
}

impl Region {
    pub fn open_any(&self) -> bool {
        self.open.iter().any(|&o| o)
    }

    /// Closed inside test of the shape.
    pub fn inside(&self, x: &Vec3) -> bool {
        match &self.shape {
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                let (a, b) = other_axes(*axis);
                let d1 = x[a] - c1;
                let d2 = x[b] - c2;
                let r = (d1 * d1 + d2 * d2).sqrt();
                r <= *radius && x[*axis] >= *lo && x[*axis] <= *hi
            }
            Shape::Block { lo, hi } => (0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k]),
        }
    }

    /// `Region::match`: inside XOR side out; with open faces everything matches.
    pub fn matches(&self, x: &Vec3) -> bool {
        if self.open_any() {
            return true;
        }
        self.inside(x) != !self.interior
    }

    /// `Region::surface`: the surfaces within `cutoff` of `x`, written into `buf` from index 0;
    /// returns how many. Interior regions see their inner faces, `side out` regions the outer
    /// surface. With open faces LAMMPS calls `surface_exterior` and then `surface_interior`, both
    /// writing from slot 0, and returns the sum: a particle inside sees the inner faces, one that
    /// left through an open face sees the outside of the closed faces and the rims of the open
    /// ones. `buf` persists between calls as `Region::contact` does, so the count and slots agree
    /// with LAMMPS even in the on-the-surface case where both report a contact.
    pub fn surface(&self, x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
        let open = self.open_any();
        let exterior = |buf: &mut [Contact; CMAX]| match &self.shape {
            Shape::Block { lo, hi } => block::surface_exterior(lo, hi, &self.open, x, cutoff, buf),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                cylinder::surface_exterior(&cylinder::Cyl { axis: *axis, c1: *c1, c2: *c2, radius: *radius, lo: *lo, hi: *hi }, &self.open, x, cutoff, buf)
            }
        };
        let interior = |buf: &mut [Contact; CMAX]| match &self.shape {
            Shape::Block { lo, hi } => block::surface_interior(lo, hi, &self.open, x, cutoff, buf),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                cylinder::surface_interior(&cylinder::Cyl { axis: *axis, c1: *c1, c2: *c2, radius: *radius, lo: *lo, hi: *hi }, &self.open, x, cutoff, buf)
            }
        };
        if !open {
            if self.interior {
                interior(buf)
            } else {
                exterior(buf)
            }
        } else {
            let n = exterior(buf);
            n + interior(buf)
        }
    }

    /// Most contacts one particle can have (`tmax` in LAMMPS).
    pub fn tmax(&self) -> usize {
        match (&self.shape, self.interior) {
            (Shape::Cylinder { .. }, true) => 2,
            (Shape::Block { .. }, true) => 3,
            _ => 1,
        }
    }

    /// Volume of the shape, for validation warnings (zero-volume regions).
    pub fn volume(&self) -> f64 {
        match &self.shape {
            Shape::Cylinder { radius, lo, hi, .. } => std::f64::consts::PI * radius * radius * (hi - lo).max(0.0),
            Shape::Block { lo, hi } => (0..3).map(|k| (hi[k] - lo[k]).max(0.0)).product(),
        }
    }
}

/// `Region::add_contact`: the contact with surface point `p`, del = x - p.
fn contact_from_point(x: &Vec3, p: &Vec3, iwall: usize) -> Contact {
    let del = Vec3::new(x[0] - p[0], x[1] - p[1], x[2] - p[2]);
    Contact { r: (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt(), del, iwall }
}

fn other_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}
