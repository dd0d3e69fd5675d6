//! Surface contacts of `region plane` (`src/region_plane.cpp`): the plane seen from its normal side (interior) or
//! from the other side (exterior), flat.

use super::{Contact, CMAX};
use crate::engine::Vec3;

fn signed_distance(point: &Vec3, normal: &Vec3, x: &Vec3) -> f64 {
    (x[0] - point[0]) * normal[0] + (x[1] - point[1]) * normal[1] + (x[2] - point[2]) * normal[2]
}

/// `RegPlane::surface_interior`: a point on the normal side, nearer than `cutoff`.
pub fn surface_interior(point: &Vec3, normal: &Vec3, x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    let dot = signed_distance(point, normal, x);
    if dot < cutoff && dot >= 0.0 {
        buf[0] = Contact { r: dot, del: Vec3::new(dot * normal[0], dot * normal[1], dot * normal[2]), iwall: 0, radius: 0.0 };
        return 1;
    }
    0
}

/// `RegPlane::surface_exterior`: a point on the other side, nearer than `cutoff`.
pub fn surface_exterior(point: &Vec3, normal: &Vec3, x: &Vec3, cutoff: f64, buf: &mut [Contact; CMAX]) -> usize {
    let dot = -signed_distance(point, normal, x);
    if dot < cutoff && dot >= 0.0 {
        buf[0] = Contact { r: dot, del: Vec3::new(-dot * normal[0], -dot * normal[1], -dot * normal[2]), iwall: 0, radius: 0.0 };
        return 1;
    }
    0
}
