//! Geometric regions (`src/region.cpp`, `region_cylinder.cpp`, `region_block.cpp`): inside tests
//! for groups and counts, and the surface contacts `fix wall/gran/region` uses.

use super::Vec3;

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
#[derive(Clone, Copy, Debug, PartialEq)]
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

    /// Surfaces within `cutoff` of `x`, for `side in` regions without open-face exterior
    /// checks (`surface_interior`). Returns None for configurations we do not implement.
    pub fn surface_interior(&self, x: &Vec3, cutoff: f64, out: &mut Vec<Contact>) {
        out.clear();
        match &self.shape {
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                let ax = *axis;
                let (a, b) = other_axes(ax);
                let del1 = x[a] - c1;
                let del2 = x[b] - c2;
                let r = (del1 * del1 + del2 * del2).sqrt();
                if r > *radius || x[ax] < *lo || x[ax] > *hi {
                    return;
                }
                let delta = radius - r;
                if delta < cutoff && r > 0.0 && !self.open[2] {
                    let mut d = Vec3::zeros();
                    d[a] = del1 * (1.0 - radius / r);
                    d[b] = del2 * (1.0 - radius / r);
                    out.push(Contact { r: delta, del: d, iwall: 2 });
                }
                let delta = x[ax] - lo;
                if delta < cutoff && !self.open[0] {
                    let mut d = Vec3::zeros();
                    d[ax] = delta;
                    out.push(Contact { r: delta, del: d, iwall: 0 });
                }
                let delta = hi - x[ax];
                if delta < cutoff && !self.open[1] {
                    let mut d = Vec3::zeros();
                    d[ax] = -delta;
                    out.push(Contact { r: delta, del: d, iwall: 1 });
                }
            }
            Shape::Block { lo, hi } => {
                if (0..3).any(|k| x[k] < lo[k] || x[k] > hi[k]) {
                    return;
                }
                for k in 0..3 {
                    let delta = x[k] - lo[k];
                    if delta < cutoff && !self.open[2 * k] {
                        let mut d = Vec3::zeros();
                        d[k] = delta;
                        out.push(Contact { r: delta, del: d, iwall: 2 * k });
                    }
                    let delta = hi[k] - x[k];
                    if delta < cutoff && !self.open[2 * k + 1] {
                        let mut d = Vec3::zeros();
                        d[k] = -delta;
                        out.push(Contact { r: delta, del: d, iwall: 2 * k + 1 });
                    }
                }
            }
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

fn other_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}
