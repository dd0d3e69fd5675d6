//! Surface contacts of `region block` (`src/region_block.cpp`): the inner faces seen from inside,
//! and the closest point of the outer surface seen from outside (with open faces, the closest
//! point over the closed faces only, edges included). Operation order follows LAMMPS.

use super::{Contact, CMAX};
use crate::engine::Vec3;

const BIG: f64 = 1.0e20;

/// `RegBlock::surface_interior`: one contact per closed face nearer than `cutoff`, for a point
/// inside the block or on its surface. `iwall` is the face number 0..5 (xlo xhi ylo yhi zlo zhi).
pub fn surface_interior(lo: &Vec3, hi: &Vec3, open: &[bool; 6], x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    if (0..3).any(|k| x[k] < lo[k] || x[k] > hi[k]) {
        return 0;
    }
    let mut n = 0;
    for k in 0..3 {
        let delta = x[k] - lo[k];
        if delta < cutoff && !open[2 * k] {
            let mut del = Vec3::zeros();
            del[k] = delta;
            buf[n] = Contact { r: delta, del, iwall: 2 * k, radius: 0.0 };
            n += 1;
        }
        let delta = hi[k] - x[k];
        if delta < cutoff && !open[2 * k + 1] {
            let mut del = Vec3::zeros();
            del[k] = -delta;
            buf[n] = Contact { r: delta, del, iwall: 2 * k + 1, radius: 0.0 };
            n += 1;
        }
    }
    n
}

/// `RegBlock::surface_exterior`: at most one contact, with the nearest point of the surface, for a
/// point outside the block or on its surface. Its `iwall` is always 0, as in LAMMPS.
pub fn surface_exterior(lo: &Vec3, hi: &Vec3, open: &[bool; 6], x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    if (0..3).any(|k| x[k] <= lo[k] - cutoff || x[k] >= hi[k] + cutoff) {
        return 0;
    }
    if (0..3).all(|k| x[k] > lo[k] && x[k] < hi[k]) {
        return 0;
    }
    let mut p = Vec3::zeros();
    if !open.iter().any(|&o| o) {
        for k in 0..3 {
            p[k] = if x[k] < lo[k] {
                lo[k]
            } else if x[k] > hi[k] {
                hi[k]
            } else {
                x[k]
            };
        }
    } else {
        let mut mindist = BIG;
        let mut found = false;
        for face in (0..6).filter(|&f| !open[f]) {
            let (dist, c) = closest_point(lo, hi, face, x);
            if dist < mindist {
                p = c;
                mindist = dist;
                found = true;
            }
        }
        // Every face open: LAMMPS would use an unset point; there is no surface to touch.
        if !found {
            return 0;
        }
    }
    buf[0] = super::contact_from_point(x, &p, 0);
    if buf[0].r < cutoff {
        1
    } else {
        0
    }
}

/// Outward normal of face `i` (`face[i]` in `RegBlock`).
fn normal(i: usize) -> Vec3 {
    let mut n = Vec3::zeros();
    n[i / 2] = if i.is_multiple_of(2) { -1.0 } else { 1.0 };
    n
}

/// The four corners of face `i` in LAMMPS's order (`corners[i][0..4]`).
fn corners(lo: &Vec3, hi: &Vec3, i: usize) -> [Vec3; 4] {
    let c = |x: f64, y: f64, z: f64| Vec3::new(x, y, z);
    let (xl, yl, zl, xh, yh, zh) = (lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    match i {
        0 => [c(xl, yl, zl), c(xl, yl, zh), c(xl, yh, zh), c(xl, yh, zl)],
        1 => [c(xh, yl, zl), c(xh, yl, zh), c(xh, yh, zh), c(xh, yh, zl)],
        2 => [c(xl, yl, zl), c(xh, yl, zl), c(xh, yl, zh), c(xl, yl, zh)],
        3 => [c(xl, yh, zl), c(xl, yh, zh), c(xh, yh, zh), c(xh, yh, zl)],
        4 => [c(xl, yl, zl), c(xl, yh, zl), c(xh, yh, zl), c(xh, yl, zl)],
        _ => [c(xl, yl, zh), c(xh, yl, zh), c(xh, yh, zh), c(xl, yh, zh)],
    }
}

/// `RegBlock::find_closest_point`: squared distance from `x` to face `i` and the point reached,
/// either the projection onto the face (strictly inside it) or the nearest point of its edges.
fn closest_point(lo: &Vec3, hi: &Vec3, i: usize, x: &Vec3) -> (f64, Vec3) {
    let f = normal(i);
    let cs = corners(lo, hi, i);
    let c0 = cs[0];
    let xr = Vec3::new(x[0] - c0[0], x[1] - c0[1], x[2] - c0[2]);
    let dot = f[0] * xr[0] + f[1] * xr[1] + f[2] * xr[2];
    let xproj = Vec3::new(xr[0] - dot * f[0], xr[1] - dot * f[1], xr[2] - dot * f[2]);
    if inside_face(lo, hi, &xproj, i) {
        return (dot * dot, Vec3::new(xproj[0] + c0[0], xproj[1] + c0[1], xproj[2] + c0[2]));
    }
    let mut d2min = BIG;
    let mut best = Vec3::zeros();
    for e in 0..4 {
        let p = point_on_segment(&cs[e], &cs[(e + 1) % 4], x);
        let d2 = (p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) + (p[2] - x[2]) * (p[2] - x[2]);
        if d2 < d2min {
            d2min = d2;
            best = p;
        }
    }
    (d2min, best)
}

/// `RegBlock::inside_face`: the projection, relative to corner 0, lies strictly within the face.
fn inside_face(lo: &Vec3, hi: &Vec3, xproj: &Vec3, i: usize) -> bool {
    let within = |k: usize| xproj[k] > 0.0 && xproj[k] < hi[k] - lo[k];
    match i / 2 {
        0 => within(1) && within(2),
        1 => within(0) && within(2),
        _ => within(0) && within(1),
    }
}

/// `Region::point_on_line_segment`: the point of segment ab nearest to c.
pub(super) fn point_on_segment(a: &Vec3, b: &Vec3, c: &Vec3) -> Vec3 {
    let ba = Vec3::new(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    let ca = Vec3::new(c[0] - a[0], c[1] - a[1], c[2] - a[2]);
    let t = (ca[0] * ba[0] + ca[1] * ba[1] + ca[2] * ba[2]) / (ba[0] * ba[0] + ba[1] * ba[1] + ba[2] * ba[2]);
    if t <= 0.0 {
        *a
    } else if t >= 1.0 {
        *b
    } else {
        Vec3::new(a[0] + t * ba[0], a[1] + t * ba[1], a[2] + t * ba[2])
    }
}
