//! `region cone` (`src/region_cone.cpp`): a truncated cone about an axis, radius `rlo` at `lo` growing linearly to
//! `rhi` at `hi`. Faces: 0 = lo cap, 1 = hi cap, 2 = the conical side. Operation order follows LAMMPS, including
//! two of its quirks: the caps of a y-axis cone seen from inside push along z (`region_cone.cpp` writes `delz`),
//! and the side seen from outside has the inner side's (negative) curvature radius.

use super::{other_axes, Contact, CMAX};
use crate::engine::Vec3;

const BIG: f64 = 1.0e20;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    pub axis: usize,
    pub c1: f64,
    pub c2: f64,
    pub rlo: f64,
    pub rhi: f64,
    pub lo: f64,
    pub hi: f64,
}

impl Cone {
    fn radius_at(&self, z: f64) -> f64 {
        self.rlo + (z - self.lo) * (self.rhi - self.rlo) / (self.hi - self.lo)
    }

    pub fn maxradius(&self) -> f64 {
        if self.rlo > self.rhi {
            self.rlo
        } else {
            self.rhi
        }
    }

    pub fn inside(&self, x: &Vec3) -> bool {
        let (a, b) = other_axes(self.axis);
        let d1 = x[a] - self.c1;
        let d2 = x[b] - self.c2;
        let dist = (d1 * d1 + d2 * d2).sqrt();
        let z = x[self.axis];
        dist <= self.radius_at(z) && z >= self.lo && z <= self.hi
    }

    /// The point at radial fraction `s` of the generatrix through `x`'s azimuth, at axial coordinate `z`.
    fn point(&self, d1: f64, d2: f64, rad: f64, r: f64, z: f64) -> Vec3 {
        let (a, b) = other_axes(self.axis);
        let mut p = Vec3::zeros();
        p[a] = self.c1 + d1 * rad / r;
        p[b] = self.c2 + d2 * rad / r;
        p[self.axis] = z;
        p
    }

    fn on_axis(&self, z: f64) -> Vec3 {
        let (a, b) = other_axes(self.axis);
        let mut p = Vec3::zeros();
        p[a] = self.c1;
        p[b] = self.c2;
        p[self.axis] = z;
        p
    }
}

/// `Region::point_on_line_segment`: the point of segment a-b nearest to c.
fn point_on_segment(a: &Vec3, b: &Vec3, c: &Vec3) -> Vec3 {
    let ba = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ca = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let t = (ca[0] * ba[0] + ca[1] * ba[1] + ca[2] * ba[2]) / (ba[0] * ba[0] + ba[1] * ba[1] + ba[2] * ba[2]);
    if t <= 0.0 {
        *a
    } else if t >= 1.0 {
        *b
    } else {
        Vec3::new(a[0] + t * ba[0], a[1] + t * ba[1], a[2] + t * ba[2])
    }
}

/// `RegCone::surface_interior`: contacts with the side (not for a point on the axis) and the closed caps.
pub fn surface_interior(c: &Cone, open: &[bool; 6], x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    let ax = c.axis;
    let (a, b) = other_axes(ax);
    let d1 = x[a] - c.c1;
    let d2 = x[b] - c.c2;
    let r = (d1 * d1 + d2 * d2).sqrt();
    if r > c.radius_at(x[ax]) || x[ax] < c.lo || x[ax] > c.hi {
        return 0;
    }
    let mut n = 0;
    if r > 0.0 && !open[2] {
        let surflo = c.point(d1, d2, c.rlo, r, c.lo);
        let surfhi = c.point(d1, d2, c.rhi, r, c.hi);
        let xs = point_on_segment(&surflo, &surfhi, x);
        let del = Vec3::new(x[0] - xs[0], x[1] - xs[1], x[2] - xs[2]);
        let dist = (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt();
        if dist < cutoff {
            buf[n] = Contact { r: dist, del, iwall: 2, radius: -2.0 * c.radius_at(xs[ax]) };
            n += 1;
        }
    }
    // The caps push along the axis, except that LAMMPS writes a y cone's cap contacts into z.
    let cap_axis = if ax == 1 { 2 } else { ax };
    let delta = x[ax] - c.lo;
    if delta < cutoff && !open[0] {
        let mut del = Vec3::zeros();
        del[cap_axis] = delta;
        buf[n] = Contact { r: delta, del, iwall: 0, radius: 0.0 };
        n += 1;
    }
    let delta = c.hi - x[ax];
    if delta < cutoff && !open[1] {
        let mut del = Vec3::zeros();
        del[cap_axis] = -delta;
        buf[n] = Contact { r: delta, del, iwall: 1, radius: 0.0 };
        n += 1;
    }
    n
}

/// `RegCone::surface_exterior`: at most one contact, with the nearest point of the closed faces.
pub fn surface_exterior(c: &Cone, open: &[bool; 6], x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    let ax = c.axis;
    let (a, b) = other_axes(ax);
    let d1 = x[a] - c.c1;
    let d2 = x[b] - c.c2;
    let r = (d1 * d1 + d2 * d2).sqrt();
    if r >= c.maxradius() + cutoff || x[ax] <= c.lo - cutoff || x[ax] >= c.hi + cutoff {
        return 0;
    }
    if r < c.radius_at(x[ax]) && x[ax] > c.lo && x[ax] < c.hi {
        return 0;
    }
    let corner1 = c.point(d1, d2, c.rlo, r, c.lo);
    let corner2 = c.point(d1, d2, c.rhi, r, c.hi);
    let corner3 = c.on_axis(c.lo);
    let corner4 = c.on_axis(c.hi);
    let mut distsq = BIG;
    let mut nearest = Vec3::zeros();
    let mut crad = 0.0;
    let closest = |p: Vec3, nearest: &mut Vec3, dsq: f64| -> f64 {
        let d = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
        let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if rsq >= dsq {
            return dsq;
        }
        *nearest = p;
        rsq
    };
    if !open[2] {
        distsq = closest(point_on_segment(&corner1, &corner2, x), &mut nearest, distsq);
        crad = -2.0 * c.radius_at(nearest[ax]);
    }
    if !open[0] {
        let prev = distsq;
        distsq = closest(point_on_segment(&corner1, &corner3, x), &mut nearest, distsq);
        if distsq < prev {
            crad = 0.0;
        }
    }
    if !open[1] {
        let prev = distsq;
        distsq = closest(point_on_segment(&corner2, &corner4, x), &mut nearest, distsq);
        if distsq < prev {
            crad = 0.0;
        }
    }
    // Every face open: LAMMPS would use an unset point; there is no surface to touch.
    if distsq == BIG {
        return 0;
    }
    buf[0] = super::contact_from_point(x, &nearest, 0);
    buf[0].radius = crad;
    if buf[0].r < cutoff {
        1
    } else {
        0
    }
}
