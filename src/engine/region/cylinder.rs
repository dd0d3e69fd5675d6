//! Surface contacts of `region cylinder` (`src/region_cylinder.cpp`): the curved side and the two
//! caps seen from inside, and the closest point of the outer surface seen from outside (with open
//! faces, over the closed faces only, rims included). Faces: 0 = lo cap, 1 = hi cap, 2 = side.

use super::{other_axes, Contact, CMAX};
use crate::engine::Vec3;

const BIG: f64 = 1.0e20;

/// The shape's numbers (axis 0/1/2; c1, c2 = the other two coordinates of the axis, in x,y,z order).
pub struct Cyl {
    pub axis: usize,
    pub c1: f64,
    pub c2: f64,
    pub radius: f64,
    pub lo: f64,
    pub hi: f64,
}

/// `RegCylinder::surface_interior`: contacts with the side (not for a point on the axis) and the
/// caps, for a point inside or on the surface.
pub fn surface_interior(c: &Cyl, open: &[bool; 6], x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    let ax = c.axis;
    let (a, b) = other_axes(ax);
    let del1 = x[a] - c.c1;
    let del2 = x[b] - c.c2;
    let r = (del1 * del1 + del2 * del2).sqrt();
    if r > c.radius || x[ax] < c.lo || x[ax] > c.hi {
        return 0;
    }
    let mut n = 0;
    let delta = c.radius - r;
    if delta < cutoff && r > 0.0 && !open[2] {
        let mut del = Vec3::zeros();
        del[a] = del1 * (1.0 - c.radius / r);
        del[b] = del2 * (1.0 - c.radius / r);
        // LAMMPS's curvature radius of the inner side: -2 R (concave).
        buf[n] = Contact { r: delta, del, iwall: 2, radius: -2.0 * c.radius };
        n += 1;
    }
    let delta = x[ax] - c.lo;
    if delta < cutoff && !open[0] {
        let mut del = Vec3::zeros();
        del[ax] = delta;
        buf[n] = Contact { r: delta, del, iwall: 0, radius: 0.0 };
        n += 1;
    }
    let delta = c.hi - x[ax];
    if delta < cutoff && !open[1] {
        let mut del = Vec3::zeros();
        del[ax] = -delta;
        buf[n] = Contact { r: delta, del, iwall: 1, radius: 0.0 };
        n += 1;
    }
    n
}

/// `RegCylinder::surface_exterior`: at most one contact, with the nearest point of the outer
/// surface, for a point outside or on the surface; `iwall` is always 0, as in LAMMPS.
pub fn surface_exterior(c: &Cyl, open: &[bool; 6], x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    let ax = c.axis;
    let (a, b) = other_axes(ax);
    let (radius, lo, hi) = (c.radius, c.lo, c.hi);
    let del1 = x[a] - c.c1;
    let del2 = x[b] - c.c2;
    let r = (del1 * del1 + del2 * del2).sqrt();
    if r >= radius + cutoff || x[ax] <= lo - cutoff || x[ax] >= hi + cutoff {
        return 0;
    }
    if r < radius && x[ax] > lo && x[ax] < hi {
        return 0;
    }
    // The nearest point: radial coordinates (pa, pb) and axial coordinate pz.
    let rim = (c.c1 + del1 * radius / r, c.c2 + del2 * radius / r);
    let (mut pa, mut pb, mut pz);
    // LAMMPS's curvature radius: 2 R on the side of a closed cylinder seen from outside, 0 on the caps and, with
    // open faces, everywhere (`crad` is only set in the closed branch).
    let mut crad = 0.0;
    if !open.iter().any(|&o| o) {
        (pa, pb) = if r > radius {
            crad = 2.0 * radius;
            rim
        } else {
            (x[a], x[b])
        };
        pz = if x[ax] < lo {
            lo
        } else if x[ax] > hi {
            hi
        } else {
            x[ax]
        };
    } else {
        let dr = r - radius;
        let dr2 = dr * dr;
        let mut d2prev = BIG;
        // LAMMPS leaves the radial point unset when the side is open and the point is radially
        // outside; the nearest point of a cap is then its rim, which is what we use.
        (pa, pb) = rim;
        pz = x[ax];
        let mut found = false;
        if !open[2] {
            let dx;
            if x[ax] < lo {
                dx = lo - x[ax];
                pz = lo;
            } else if x[ax] > hi {
                dx = x[ax] - hi;
                pz = hi;
            } else {
                dx = 0.0;
                pz = x[ax];
            }
            d2prev = dr2 + dx * dx;
            found = true;
        }
        if !open[0] {
            let dx = lo - x[ax];
            let d2 = if r < radius { dx * dx } else { dr2 + dx * dx };
            if d2 < d2prev {
                pz = lo;
                if r < radius {
                    (pa, pb) = (x[a], x[b]);
                }
                d2prev = d2;
                found = true;
            }
        }
        if !open[1] {
            let dx = hi - x[ax];
            let d2 = if r < radius { dx * dx } else { dr2 + dx * dx };
            if d2 < d2prev {
                pz = hi;
                if r < radius {
                    (pa, pb) = (x[a], x[b]);
                }
                found = true;
            }
        }
        // Every face open: LAMMPS would use an unset point; there is no surface to touch.
        if !found {
            return 0;
        }
    }
    let mut p = Vec3::zeros();
    p[a] = pa;
    p[b] = pb;
    p[ax] = pz;
    buf[0] = super::contact_from_point(x, &p, 0);
    buf[0].radius = crad;
    if buf[0].r < cutoff {
        1
    } else {
        0
    }
}
