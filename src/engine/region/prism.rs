//! `region prism` (`src/region_prism.cpp`): a parallelepiped with one edge along x and its bottom face in the xy
//! plane, the shape of a tilted simulation box. Inside test in tilt coordinates, the inner faces seen from inside,
//! and the nearest point of the closed faces (triangle by triangle, edges included) seen from outside. Operation
//! order follows LAMMPS, so contacts agree bit for bit.

use super::{Contact, CMAX};
use crate::engine::Vec3;

const BIG: f64 = 1.0e20;

/// The 12 surface triangles as corner numbers, two per face, in LAMMPS's face order (xy, xz, yz planes); the right-hand
/// rule gives the inward normal.
const TRI: [[usize; 3]; 12] = [[0, 1, 3], [0, 3, 2], [4, 7, 5], [4, 6, 7], [0, 4, 5], [0, 5, 1], [2, 7, 6], [2, 3, 7], [2, 6, 4], [2, 4, 0], [1, 5, 7], [1, 7, 3]];

/// LAMMPS numbers the prism's faces zlo zhi ylo yhi xlo xhi internally (`face`, `iwall`) but the `open` keyword as
/// xlo xhi ylo yhi zlo zhi: face `i` is open when user face `USER_FACE[i]` is.
const USER_FACE: [usize; 6] = [4, 5, 2, 3, 0, 1];

#[derive(Clone, Debug, PartialEq)]
pub struct Prism {
    pub lo: Vec3,
    pub hi: Vec3,
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
    /// Upper-triangular inverse of the edge matrix (`hinv`), as LAMMPS writes each entry.
    hinv: [[f64; 3]; 3],
    /// The 8 corners, x varying fastest, then y, then z.
    corners: [Vec3; 8],
    /// Inward unit normals, in LAMMPS's face order.
    face: [Vec3; 6],
}

fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    Vec3::new(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
}

fn dot(a: &Vec3, b: &Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: &Vec3, b: &Vec3) -> Vec3 {
    Vec3::new(a[0] - b[0], a[1] - b[1], a[2] - b[2])
}

/// `MathExtra::norm3`: scaled by one reciprocal square root.
fn normalised(v: Vec3) -> Vec3 {
    let val = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if val > 0.0 {
        let scale = 1.0 / val.sqrt();
        Vec3::new(v[0] * scale, v[1] * scale, v[2] * scale)
    } else {
        v
    }
}

impl Prism {
    pub fn new(lo: Vec3, hi: Vec3, xy: f64, xz: f64, yz: f64) -> Prism {
        let h = [[hi[0] - lo[0], xy, xz], [0.0, hi[1] - lo[1], yz], [0.0, 0.0, hi[2] - lo[2]]];
        let mut hinv = [[0.0; 3]; 3];
        hinv[0][0] = 1.0 / h[0][0];
        hinv[0][1] = -h[0][1] / (h[0][0] * h[1][1]);
        hinv[0][2] = (h[0][1] * h[1][2] - h[0][2] * h[1][1]) / (h[0][0] * h[1][1] * h[2][2]);
        hinv[1][1] = 1.0 / h[1][1];
        hinv[1][2] = -h[1][2] / (h[1][1] * h[2][2]);
        hinv[2][2] = 1.0 / h[2][2];
        let a = Vec3::new(h[0][0], 0.0, 0.0);
        let b = Vec3::new(xy, h[1][1], 0.0);
        let c = Vec3::new(xz, yz, h[2][2]);
        // Each corner is lo plus its edges added left to right, as LAMMPS sums them.
        let corners = [
            lo,
            Vec3::new(lo[0] + a[0], lo[1] + a[1], lo[2] + a[2]),
            Vec3::new(lo[0] + b[0], lo[1] + b[1], lo[2] + b[2]),
            Vec3::new(lo[0] + a[0] + b[0], lo[1] + a[1] + b[1], lo[2] + a[2] + b[2]),
            Vec3::new(lo[0] + c[0], lo[1] + c[1], lo[2] + c[2]),
            Vec3::new(lo[0] + a[0] + c[0], lo[1] + a[1] + c[1], lo[2] + a[2] + c[2]),
            Vec3::new(lo[0] + b[0] + c[0], lo[1] + b[1] + c[1], lo[2] + b[2] + c[2]),
            Vec3::new(lo[0] + a[0] + b[0] + c[0], lo[1] + a[1] + b[1] + c[1], lo[2] + a[2] + b[2] + c[2]),
        ];
        let face = [cross(&a, &b), cross(&b, &a), cross(&c, &a), cross(&a, &c), cross(&b, &c), cross(&c, &b)].map(normalised);
        Prism { lo, hi, xy, xz, yz, hinv, corners, face }
    }

    /// `RegPrism::inside`: tilt coordinates all in [0, 1].
    pub fn inside(&self, x: &Vec3) -> bool {
        let (h, lo) = (&self.hinv, &self.lo);
        let a = h[0][0] * (x[0] - lo[0]) + h[0][1] * (x[1] - lo[1]) + h[0][2] * (x[2] - lo[2]);
        let b = h[1][1] * (x[1] - lo[1]) + h[1][2] * (x[2] - lo[2]);
        let c = h[2][2] * (x[2] - lo[2]);
        (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b) && (0.0..=1.0).contains(&c)
    }

    /// The lo corner for even faces, the hi corner for odd ones (`clo`, `chi`).
    fn face_corner(&self, i: usize) -> &Vec3 {
        if i % 2 == 1 {
            &self.corners[7]
        } else {
            &self.corners[0]
        }
    }

    /// Signed distance of `x` inside face `i`'s plane.
    fn depth(&self, i: usize, x: &Vec3) -> f64 {
        let c = self.face_corner(i);
        let f = &self.face[i];
        (x[0] - c[0]) * f[0] + (x[1] - c[1]) * f[1] + (x[2] - c[2]) * f[2]
    }

    /// The bounding box LAMMPS gives a `side in` prism (`extent_xlo` ...).
    pub fn extent(&self) -> (Vec3, Vec3) {
        let (lo, hi) = (&self.lo, &self.hi);
        let xlo = lo[0].min(lo[0] + self.xy);
        let xlo = xlo.min(xlo + self.xz);
        let xhi = hi[0].max(hi[0] + self.xy);
        let xhi = xhi.max(xhi + self.xz);
        (Vec3::new(xlo, lo[1].min(lo[1] + self.yz), lo[2]), Vec3::new(xhi, hi[1].max(hi[1] + self.yz), hi[2]))
    }

    pub fn volume(&self) -> f64 {
        (0..3).map(|k| self.hi[k] - self.lo[k]).product()
    }
}

/// `RegPrism::surface_interior`: for a point inside or on the surface, one contact per closed face nearer than
/// `cutoff`; `iwall` is LAMMPS's face number (zlo zhi ylo yhi xlo xhi).
pub fn surface_interior(p: &Prism, open: &[bool; 6], x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    if (0..6).any(|i| p.depth(i, x) < 0.0) {
        return 0;
    }
    let mut n = 0;
    for i in (0..6).filter(|&i| !open[USER_FACE[i]]) {
        let d = p.depth(i, x);
        if d < cutoff {
            let f = &p.face[i];
            buf[n] = Contact { r: d, del: Vec3::new(d * f[0], d * f[1], d * f[2]), iwall: i, radius: 0.0 };
            n += 1;
        }
    }
    n
}

/// `RegPrism::surface_exterior`: for a point outside or on the surface, one contact with the nearest point of the
/// closed faces, `iwall` 0.
pub fn surface_exterior(p: &Prism, open: &[bool; 6], x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    if (0..6).any(|i| p.depth(i, x) <= -cutoff) {
        return 0;
    }
    if (0..6).all(|i| p.depth(i, x) > 0.0) {
        return 0;
    }
    let nearest = find_nearest(p, open, x);
    buf[0] = super::contact_from_point(x, &nearest, 0);
    if buf[0].r < cutoff {
        1
    } else {
        0
    }
}

/// `RegPrism::find_nearest`: over the closed faces' triangles, the projection of `x` when it falls in the triangle,
/// else the nearest points of the triangle's three edges to that projection; the first strictly nearest wins. With
/// every face open LAMMPS reads an unset point; we answer the far-away origin of `BIG`, which no cutoff reaches.
fn find_nearest(p: &Prism, open: &[bool; 6], x: &Vec3) -> Vec3 {
    let mut distsq = BIG;
    let mut nearest = Vec3::repeat(BIG);
    let mut closest = |near: Vec3, distsq: &mut f64| {
        let d = sub(x, &near);
        let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if rsq < *distsq {
            nearest = near;
            *distsq = rsq;
        }
    };
    for (itri, t) in TRI.iter().enumerate() {
        let iface = itri / 2;
        if open[USER_FACE[iface]] {
            continue;
        }
        let (vi, vj, vk) = (&p.corners[t[0]], &p.corners[t[1]], &p.corners[t[2]]);
        let f = &p.face[iface];
        let d = (x[0] - vi[0]) * f[0] + (x[1] - vi[1]) * f[1] + (x[2] - vi[2]) * f[2];
        let xproj = Vec3::new(x[0] - d * f[0], x[1] - d * f[1], x[2] - d * f[2]);
        if inside_tri(&xproj, vi, vj, vk, f) {
            closest(xproj, &mut distsq);
        } else {
            closest(super::block::point_on_segment(vi, vj, &xproj), &mut distsq);
            closest(super::block::point_on_segment(vj, vk, &xproj), &mut distsq);
            closest(super::block::point_on_segment(vi, vk, &xproj), &mut distsq);
        }
    }
    nearest
}

/// `RegPrism::inside_tri`: on the inner side of each of the three edges (the boundary counts as inside).
fn inside_tri(x: &Vec3, v1: &Vec3, v2: &Vec3, v3: &Vec3, norm: &Vec3) -> bool {
    [(v1, v2), (v2, v3), (v3, v1)].iter().all(|(a, b)| dot(&cross(&sub(b, a), &sub(x, a)), norm) >= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sheared() -> Prism {
        Prism::new(Vec3::zeros(), Vec3::new(2.0, 2.0, 2.0), 1.0, 0.0, 0.0)
    }

    #[test]
    fn the_tilted_faces_decide_inside() {
        let p = sheared();
        // At y = 2 the prism spans x in [1, 3].
        assert!(p.inside(&Vec3::new(2.9, 1.9, 1.0)));
        assert!(!p.inside(&Vec3::new(0.2, 1.9, 1.0)));
    }

    #[test]
    fn a_point_near_the_tilted_face_touches_it_along_its_normal() {
        let p = sheared();
        let mut buf = [Contact::default(); CMAX];
        // Near the xlo face (the plane x = y / 2), inside: the contact points along (2, -1, 0) / sqrt 5.
        let x = Vec3::new(0.6, 1.0, 1.0);
        let n = surface_interior(&p, &[false; 6], &x, 0.2, &mut buf);
        assert_eq!(n, 1);
        assert_eq!(buf[0].iwall, 4);
        assert!((buf[0].r - 0.1 * 2.0 / 5f64.sqrt()).abs() < 1e-12);
        // Outside past the same face: the nearest point lies on it.
        let x = Vec3::new(0.4, 1.0, 1.0);
        let n = surface_exterior(&p, &[false; 6], &x, 0.2, &mut buf);
        assert_eq!(n, 1);
        assert!((buf[0].r - 0.1 * 2.0 / 5f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn an_open_xlo_face_is_lammps_face_4() {
        let p = sheared();
        let mut buf = [Contact::default(); CMAX];
        let mut open = [false; 6];
        open[0] = true;
        assert_eq!(surface_interior(&p, &open, &Vec3::new(0.6, 1.0, 1.0), 0.2, &mut buf), 0);
    }
}
