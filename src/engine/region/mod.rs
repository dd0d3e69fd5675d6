//! Geometric regions (`src/region.cpp`, `region_{block,cylinder,sphere,plane,union,intersect}.cpp`):
//! the shapes, inside tests for groups and counts, and `Region::surface`, which hands out to the
//! shape modules (`block.rs`, `cylinder.rs`) the surface contacts `fix wall/gran/region` uses.

use super::Vec3;

mod block;
mod cylinder;

/// Size of the contact buffer: a block can be near all six planes (`cmax` in LAMMPS).
pub const CMAX: usize = 6;

/// LAMMPS's starting value for the union's bounding box (`BIG` in `region_union.cpp`).
const BIG: f64 = 1.0e20;

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis 0/1/2 = x/y/z; (c1, c2) are the other two coordinates of the axis, in x,y,z order.
    Cylinder { axis: usize, c1: f64, c2: f64, radius: f64, lo: f64, hi: f64 },
    Block { lo: Vec3, hi: Vec3 },
    Sphere { centre: Vec3, radius: f64 },
    /// A half space: the side the unit `normal` points into, the plane itself included.
    Plane { point: Vec3, normal: Vec3 },
    /// Copies of the sub-regions as they were when this one was defined (LAMMPS keeps their
    /// indices, but a region cannot change after it is defined, so a copy behaves the same).
    Union(Vec<Region>),
    Intersect(Vec<Region>),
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
            Shape::Sphere { centre, radius } => {
                // The square root as LAMMPS takes it, so a point exactly on the sphere is decided alike.
                let d = x - centre;
                (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() <= *radius
            }
            Shape::Plane { point, normal } => (x[0] - point[0]) * normal[0] + (x[1] - point[1]) * normal[1] + (x[2] - point[2]) * normal[2] >= 0.0,
            // The sub-regions' own `match`, so their `side out` counts.
            Shape::Union(subs) => subs.iter().any(|r| r.matches(x)),
            Shape::Intersect(subs) => subs.iter().all(|r| r.matches(x)),
        }
    }

    /// Whether `fix wall/gran/region` can use this region: sablier has surface contacts for
    /// blocks and cylinders only.
    pub fn has_surface(&self) -> bool {
        matches!(self.shape, Shape::Block { .. } | Shape::Cylinder { .. })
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
    /// Regions without `has_surface` have no contacts (the fix refuses them).
    pub fn surface(&self, x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
        let open = self.open_any();
        let exterior = |buf: &mut [Contact; CMAX]| match &self.shape {
            Shape::Block { lo, hi } => block::surface_exterior(lo, hi, &self.open, x, cutoff, buf),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                cylinder::surface_exterior(&cylinder::Cyl { axis: *axis, c1: *c1, c2: *c2, radius: *radius, lo: *lo, hi: *hi }, &self.open, x, cutoff, buf)
            }
            _ => 0,
        };
        let interior = |buf: &mut [Contact; CMAX]| match &self.shape {
            Shape::Block { lo, hi } => block::surface_interior(lo, hi, &self.open, x, cutoff, buf),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                cylinder::surface_interior(&cylinder::Cyl { axis: *axis, c1: *c1, c2: *c2, radius: *radius, lo: *lo, hi: *hi }, &self.open, x, cutoff, buf)
            }
            _ => 0,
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

    /// The bounding box LAMMPS gives a region (`extent_xlo` ...), which only `side in` regions have.
    pub fn extent(&self) -> Option<(Vec3, Vec3)> {
        if !self.interior {
            return None;
        }
        Some(match &self.shape {
            Shape::Block { lo, hi } => (*lo, *hi),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                let (a, b) = other_axes(*axis);
                let mut l = Vec3::zeros();
                let mut h = Vec3::zeros();
                l[a] = c1 - radius;
                h[a] = c1 + radius;
                l[b] = c2 - radius;
                h[b] = c2 + radius;
                l[*axis] = *lo;
                h[*axis] = *hi;
                (l, h)
            }
            Shape::Sphere { centre, radius } => (centre - Vec3::repeat(*radius), centre + Vec3::repeat(*radius)),
            Shape::Plane { .. } => return None,
            // A union is bounded only if every part is; the box of the parts' boxes.
            Shape::Union(subs) => {
                let boxes: Option<Vec<(Vec3, Vec3)>> = subs.iter().map(|r| r.extent()).collect();
                let boxes = boxes?;
                let mut l = Vec3::repeat(BIG);
                let mut h = Vec3::repeat(-BIG);
                for (bl, bh) in boxes {
                    l = l.inf(&bl);
                    h = h.sup(&bh);
                }
                (l, h)
            }
            // An intersection is bounded if any part is; the overlap of the bounded parts' boxes.
            Shape::Intersect(subs) => {
                let mut boxes = subs.iter().filter_map(|r| r.extent());
                let (mut l, mut h) = boxes.next()?;
                for (bl, bh) in boxes {
                    l = l.sup(&bl);
                    h = h.inf(&bh);
                }
                (l, h)
            }
        })
    }

    /// Volume of a simple shape, for validation warnings (zero-volume regions); `None` for
    /// half spaces and combinations, whose volume we do not compute.
    pub fn volume(&self) -> Option<f64> {
        match &self.shape {
            Shape::Cylinder { radius, lo, hi, .. } => Some(std::f64::consts::PI * radius * radius * (hi - lo).max(0.0)),
            Shape::Block { lo, hi } => Some((0..3).map(|k| (hi[k] - lo[k]).max(0.0)).product()),
            Shape::Sphere { radius, .. } => Some(4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)),
            _ => None,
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

#[cfg(test)]
mod tests {
    use super::*;

    fn block(open: &[usize], interior: bool) -> Region {
        let mut o = [false; 6];
        for &f in open {
            o[f] = true;
        }
        Region { id: "b".into(), shape: Shape::Block { lo: Vec3::repeat(-1.0), hi: Vec3::repeat(1.0) }, interior, open: o }
    }

    fn cylinder(open: &[usize]) -> Region {
        let mut o = [false; 6];
        for &f in open {
            o[f] = true;
        }
        Region { id: "c".into(), shape: Shape::Cylinder { axis: 2, c1: 0.0, c2: 0.0, radius: 1.0, lo: -1.0, hi: 1.0 }, interior: true, open: o }
    }

    #[test]
    fn block_corner_touches_three_faces() {
        let mut buf = [Contact::default(); CMAX];
        let n = block(&[], true).surface(&Vec3::new(0.9, 0.95, -0.9), 0.2, &mut buf);
        assert_eq!(n, 3);
        assert_eq!([buf[0].iwall, buf[1].iwall, buf[2].iwall], [1, 3, 4]);
        assert!((buf[1].del[1] + 0.05).abs() < 1e-15);
    }

    #[test]
    fn open_block_top_lets_a_particle_out_and_its_rim_is_an_edge() {
        let b = block(&[5], true);
        let mut buf = [Contact::default(); CMAX];
        // Above the open top, beyond the xhi face: the nearest closed surface is the edge x = 1, z = 1.
        let n = b.surface(&Vec3::new(1.06, 0.0, 1.08), 0.2, &mut buf);
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(0.06, 0.0, 0.08)).norm() < 1e-15);
        assert!((buf[0].r - 0.1).abs() < 1e-15);
        // Right above the open face, nothing is near.
        assert_eq!(b.surface(&Vec3::new(0.0, 0.0, 1.1), 0.2, &mut buf), 0);
        // Inside, the top face is not a wall.
        assert_eq!(b.surface(&Vec3::new(0.0, 0.0, 0.95), 0.2, &mut buf), 0);
        // With open faces every point matches the region.
        assert!(b.matches(&Vec3::new(5.0, 5.0, 5.0)));
    }

    #[test]
    fn open_bottom_cylinder_rim_from_below() {
        let c = cylinder(&[0]);
        let mut buf = [Contact::default(); CMAX];
        // Below the open bottom, just inside the radius: the rim point (1, 0, -1).
        let n = c.surface(&Vec3::new(0.9, 0.0, -1.05), 0.2, &mut buf);
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(-0.1, 0.0, -0.05)).norm() < 1e-15);
        // Outside the side wall: the closest point is on the side.
        let n = c.surface(&Vec3::new(1.1, 0.0, 0.0), 0.2, &mut buf);
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(0.1, 0.0, 0.0)).norm() < 1e-15);
        // Inside near the bottom: only the side is near enough, the open cap is not a wall.
        let n = c.surface(&Vec3::new(0.85, 0.0, -0.95), 0.2, &mut buf);
        assert_eq!((n, buf[0].iwall), (1, 2));
    }

    #[test]
    fn side_out_block_sees_one_contact_at_the_nearest_point() {
        let b = block(&[], false);
        let mut buf = [Contact::default(); CMAX];
        let n = b.surface(&Vec3::new(1.1, 1.1, 0.0), 0.2, &mut buf);
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(0.1, 0.1, 0.0)).norm() < 1e-15);
        assert_eq!(b.surface(&Vec3::new(0.0, 0.0, 0.0), 0.2, &mut buf), 0);
    }
}
