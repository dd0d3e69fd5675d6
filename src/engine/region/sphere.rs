//! Surface contacts of `region sphere` (`src/region_sphere.cpp`): one contact with the inner or the outer surface.

use super::{Contact, CMAX};
use crate::engine::Vec3;

/// `RegSphere::surface_interior`: a point inside (not at the centre) nearer than `cutoff` to the surface. LAMMPS
/// gives the inner surface the curvature radius `-R` (a cylinder's inner side has `-2R`): reproduced.
pub fn surface_interior(centre: &Vec3, radius: f64, x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    let d = Vec3::new(x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]);
    let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if r > radius || r == 0.0 {
        return 0;
    }
    let delta = radius - r;
    if delta < cutoff {
        let s = 1.0 - radius / r;
        buf[0] = Contact { r: delta, del: Vec3::new(d[0] * s, d[1] * s, d[2] * s), iwall: 0, radius: -radius };
        return 1;
    }
    0
}

/// `RegSphere::surface_exterior`: a point outside nearer than `cutoff` to the surface, curvature radius `R`.
pub fn surface_exterior(centre: &Vec3, radius: f64, x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    let d = Vec3::new(x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]);
    let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if r < radius {
        return 0;
    }
    let delta = r - radius;
    if delta < cutoff {
        let s = 1.0 - radius / r;
        buf[0] = Contact { r: delta, del: Vec3::new(d[0] * s, d[1] * s, d[2] * s), iwall: 0, radius };
        return 1;
    }
    0
}
