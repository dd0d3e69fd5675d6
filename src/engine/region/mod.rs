//! Geometric regions (`src/region.cpp`, `region_{block,cylinder,cone,sphere,plane,prism,union,intersect}.cpp`): the
//! shapes, inside tests for groups and counts, the `move` / `rotate` motion LAMMPS re-evaluates at every step, and
//! `Region::surface`, which hands out to the shape modules the surface contacts `fix wall/gran/region` uses.

use super::Vec3;

mod block;
pub mod cone;
mod cylinder;
mod plane;
pub mod prism;
mod sphere;

pub use cone::Cone;
pub use prism::Prism;

static SERIAL: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// A number no region defined before has: a definition's identity (`Region::serial`).
pub fn next_serial() -> u64 {
    SERIAL.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// Size of a simple shape's contact buffer: a block can be near all six planes (`cmax` in LAMMPS).
pub const CMAX: usize = 6;

/// LAMMPS's starting value for the union's bounding box (`BIG` in `region_union.cpp`).
const BIG: f64 = 1.0e20;

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis 0/1/2 = x/y/z; (c1, c2) are the other two coordinates of the axis, in x,y,z order.
    Cylinder { axis: usize, c1: f64, c2: f64, radius: f64, lo: f64, hi: f64 },
    Block { lo: Vec3, hi: Vec3 },
    Cone(Cone),
    Sphere { centre: Vec3, radius: f64 },
    /// A half space: the side the unit `normal` points into, the plane itself included.
    Plane { point: Vec3, normal: Vec3 },
    Prism(Prism),
    /// Copies of the sub-regions. LAMMPS keeps their IDs and finds them again at every run's init, so a
    /// sub-region deleted and defined again between runs is the new one: `Region::refresh` does the same.
    Union(Vec<Region>),
    Intersect(Vec<Region>),
}

/// `rotate v_theta Px Py Pz Rx Ry Rz`: the angle variable, the point and the axis as given (the wall velocity uses
/// the axis as given, the rotation its unit vector, as LAMMPS does).
#[derive(Clone, Debug, PartialEq)]
pub struct Rotation {
    pub var: String,
    pub point: Vec3,
    pub axis: Vec3,
    pub runit: Vec3,
}

/// The `move` and `rotate` keywords of a region.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// `move v_x v_y v_z`: the displacement variables (None for NULL); `moves` whether the keyword was given.
    pub displacement: [Option<String>; 3],
    pub moves: bool,
    pub rotation: Option<Rotation>,
}

/// Where a moving region is at the current step (`dx dy dz theta` of `Region::pretransform`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub d: Vec3,
    pub theta: f64,
    /// (sin, cos) of `theta` and of `-theta`, taken once per pose: LAMMPS's `Region::rotate` takes them for every
    /// point it turns, with the same library calls, so the values (and every bit after) are the same.
    turn: (f64, f64),
    unturn: (f64, f64),
}

impl Default for Pose {
    fn default() -> Pose {
        Pose { d: Vec3::zeros(), theta: 0.0, turn: (0.0, 1.0), unturn: (0.0, 1.0) }
    }
}

impl Pose {
    fn set_theta(&mut self, theta: f64) {
        self.theta = theta;
        self.turn = (theta.sin(), theta.cos());
        self.unturn = ((-theta).sin(), (-theta).cos());
    }
}

/// `Region::set_velocity`'s state: the previous step's pose and the velocities differenced from it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Kinematics {
    prev: [f64; 4],
    v: Vec3,
    omega: Vec3,
    rpoint: Vec3,
    step: Option<i64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub id: String,
    pub shape: Shape,
    /// `side in` (default) or `out`.
    pub interior: bool,
    /// `open` faces; numbering as in the region doc (cylinder and cone: 1 lo cap, 2 hi cap, 3 side;
    /// block and prism: 1..6 = xlo xhi ylo yhi zlo zhi), stored 0-based.
    pub open: [bool; 6],
    pub motion: Option<Motion>,
    pub pose: Pose,
    kin: Kinematics,
    /// Which definition this is: a region deleted and defined again under the same ID is another one, with its
    /// motion history reset (a new LAMMPS `Region` object).
    pub serial: u64,
}

/// One wall contact: distance `r` from the surface, vector from the surface point to the
/// centre, which face (`iwall`), and the surface's curvature radius at the contact (`radius`: 0 flat, negative
/// concave), as `Region::contact` in LAMMPS.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    pub r: f64,
    pub del: Vec3,
    pub iwall: usize,
    pub radius: f64,
}

/// The contact buffers of a region and of its sub-regions (`Region::contact` of each LAMMPS region object), which
/// persist between queries as LAMMPS's do.
#[derive(Clone, Debug)]
pub struct Scratch {
    pub c: Vec<Contact>,
    subs: Vec<Scratch>,
}

impl Scratch {
    /// A placeholder while the buffers are lent out.
    pub fn empty() -> Scratch {
        Scratch { c: Vec::new(), subs: Vec::new() }
    }
}

impl Region {
    pub fn new(id: String, shape: Shape, serial: u64) -> Region {
        Region { id, shape, interior: true, open: [false; 6], motion: None, pose: Pose::default(), kin: Kinematics::default(), serial }
    }

    /// LAMMPS's style name.
    pub fn style(&self) -> &'static str {
        match &self.shape {
            Shape::Block { .. } => "block",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Cone(_) => "cone",
            Shape::Sphere { .. } => "sphere",
            Shape::Plane { .. } => "plane",
            Shape::Prism(_) => "prism",
            Shape::Union(_) => "union",
            Shape::Intersect(_) => "intersect",
        }
    }

    /// `nregion`: the number of parts (1 for a simple shape).
    pub fn parts(&self) -> usize {
        match &self.shape {
            Shape::Union(s) | Shape::Intersect(s) => s.len(),
            _ => 1,
        }
    }

    pub fn open_any(&self) -> bool {
        self.open.iter().any(|&o| o)
    }

    /// Whether a surface query leaves slots another atom's query reads (open faces here or in a sub-region): such
    /// regions are queried in storage order through one buffer.
    pub fn carries_slots(&self) -> bool {
        self.open_any() || self.subs().iter().any(|r| r.carries_slots())
    }

    fn subs(&self) -> &[Region] {
        match &self.shape {
            Shape::Union(s) | Shape::Intersect(s) => s,
            _ => &[],
        }
    }

    /// `Region::dynamic_check`: it moves or rotates, or a sub-region does.
    pub fn dynamic(&self) -> bool {
        self.motion.is_some() || self.subs().iter().any(|r| r.dynamic())
    }

    /// A region that only turns, about an axis that maps its shape onto itself (a cylinder or cone about its own
    /// axis, a sphere about its centre, a plane about its normal): which points it contains, and their distances to
    /// its faces, do not change as it turns (the drum of LAMMPS's granular/in.pour.drum).
    pub fn turns_in_place(&self) -> bool {
        let Some(m) = &self.motion else { return false };
        let Some(r) = &m.rotation else { return false };
        if m.moves {
            return false;
        }
        let (p, u) = (&r.point, &r.runit);
        match &self.shape {
            Shape::Cylinder { axis, c1, c2, .. } | Shape::Cone(cone::Cone { axis, c1, c2, .. }) => {
                let (a, b) = other_axes(*axis);
                u[a] == 0.0 && u[b] == 0.0 && p[a] == *c1 && p[b] == *c2
            }
            Shape::Sphere { centre, .. } => p == centre,
            Shape::Plane { normal, .. } => normal.cross(u) == Vec3::zeros(),
            _ => false,
        }
    }

    /// A union or intersection whose parts move: LAMMPS moves the parts but gives the combined surface no velocity
    /// (`velocity_contact` of the combination, which has no motion of its own).
    pub fn moves_without_velocity(&self) -> bool {
        self.motion.is_none() && self.dynamic()
    }

    /// A buffer set for `surface`.
    pub fn scratch(&self) -> Scratch {
        let n = match &self.shape {
            Shape::Union(_) | Shape::Intersect(_) => self.cmax(),
            _ => CMAX,
        };
        Scratch { c: vec![Contact::default(); n], subs: self.subs().iter().map(|r| r.scratch()).collect() }
    }

    /// Closed inside test of the shape, in the region's own frame.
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
            Shape::Cone(c) => c.inside(x),
            Shape::Prism(p) => p.inside(x),
            Shape::Sphere { centre, radius } => {
                // The square root as LAMMPS takes it, so a point exactly on the sphere is decided alike.
                let d = x - centre;
                (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() <= *radius
            }
            Shape::Plane { point, normal } => (x[0] - point[0]) * normal[0] + (x[1] - point[1]) * normal[1] + (x[2] - point[2]) * normal[2] >= 0.0,
            // The sub-regions' own `match`, so their `side out` and motion count.
            Shape::Union(subs) => subs.iter().any(|r| r.matches(x)),
            Shape::Intersect(subs) => subs.iter().all(|r| r.matches(x)),
        }
    }

    /// Whether `fix wall/gran/region` can use this region. LAMMPS 29Sep2021's union seen from outside writes a flag
    /// over each contact's distance (`RegUnion::surface_exterior`), so that wall is refused.
    pub fn has_surface(&self) -> bool {
        match &self.shape {
            Shape::Union(subs) => self.interior && subs.iter().all(|r| r.has_surface()),
            Shape::Intersect(subs) => subs.iter().all(|r| r.has_surface()),
            _ => true,
        }
    }

    /// `Region::match`: inside XOR side out; with open faces everything matches. A moving region is tested in its
    /// own frame (the point moved back, then rotated back).
    pub fn matches(&self, x: &Vec3) -> bool {
        self.matches_as(self.interior, x)
    }

    fn matches_as(&self, interior: bool, x: &Vec3) -> bool {
        self.matches_in_frame(interior, &self.to_region_frame(x))
    }

    /// `matches_as` of a point already in the region's own frame (`xr`).
    fn matches_in_frame(&self, interior: bool, xr: &Vec3) -> bool {
        if self.open_any() {
            return true;
        }
        self.inside(xr) != !interior
    }

    /// `Region::surface`: the surfaces within `cutoff` of `x`, written into `s.c` from index 0;
    /// returns how many. Interior regions see their inner faces, `side out` regions the outer
    /// surface. With open faces LAMMPS calls `surface_exterior` and then `surface_interior`, both
    /// writing from slot 0, and returns the sum: a particle inside sees the inner faces, one that
    /// left through an open face sees the outside of the closed faces and the rims of the open
    /// ones. The buffers persist between calls as `Region::contact` does, so the count and slots agree
    /// with LAMMPS even in the on-the-surface case where both report a contact. A moving region is queried in its
    /// own frame and its contacts rotated back, as LAMMPS does.
    pub fn surface(&self, x: &Vec3, cutoff: f64, s: &mut Scratch) -> usize {
        self.surface_as(self.interior, x, cutoff, s)
    }

    fn surface_as(&self, interior: bool, x: &Vec3, cutoff: f64, s: &mut Scratch) -> usize {
        self.surface_from(interior, x, &self.to_region_frame(x), cutoff, s)
    }

    /// `match` and then `surface` of one point, as `fix wall/gran/region` asks them, with the point taken into the
    /// region's frame once for both: `None` when the point does not match.
    pub fn match_surface(&self, x: &Vec3, cutoff: f64, s: &mut Scratch) -> Option<usize> {
        let xn = self.to_region_frame(x);
        self.matches_in_frame(self.interior, &xn).then(|| self.surface_from(self.interior, x, &xn, cutoff, s))
    }

    /// Whether no query of this region or of any of its parts, from either side, finds a face within `cutoff` of
    /// `x`. Such a point's `surface` writes no slot of any contact buffer (each face's query writes only the
    /// contacts it finds), so leaving it out of a pass changes nothing another point's query reads, even where the
    /// buffers carry slots from one query to the next (`carries_slots`).
    pub fn far_from_every_face(&self, x: &Vec3, cutoff: f64, s: &mut Scratch) -> bool {
        let xn = self.to_region_frame(x);
        match &self.shape {
            Shape::Union(subs) | Shape::Intersect(subs) => subs.iter().zip(s.subs.iter_mut()).all(|(r, rs)| r.far_from_every_face(&xn, cutoff, rs)),
            _ => self.surface_exterior(&xn, cutoff, s) == 0 && self.surface_interior(&xn, cutoff, s) == 0,
        }
    }

    /// `surface_as` of `x`, whose image in the region's frame is `xn`.
    fn surface_from(&self, interior: bool, x: &Vec3, xn: &Vec3, cutoff: f64, s: &mut Scratch) -> usize {
        let xn = *xn;
        let n = if !self.open_any() {
            if interior {
                self.surface_interior(&xn, cutoff, s)
            } else {
                self.surface_exterior(&xn, cutoff, s)
            }
        } else {
            let n = self.surface_exterior(&xn, cutoff, s);
            n + self.surface_interior(&xn, cutoff, s)
        };
        if let Some(rot) = self.motion.as_ref().and_then(|m| m.rotation.as_ref()) {
            for c in s.c.iter_mut().take(n) {
                let xs = Vec3::new(xn[0] - c.del[0], xn[1] - c.del[1], xn[2] - c.del[2]);
                let p = self.forward(rot, xs);
                c.del = Vec3::new(x[0] - p[0], x[1] - p[1], x[2] - p[2]);
            }
        }
        n
    }

    fn simple(s: &mut Scratch) -> &mut [Contact; CMAX] {
        (&mut s.c[..CMAX]).try_into().expect("simple shapes have CMAX slots")
    }

    fn surface_interior(&self, x: &Vec3, cutoff: f64, s: &mut Scratch) -> usize {
        match &self.shape {
            Shape::Block { lo, hi } => block::surface_interior(lo, hi, &self.open, x, cutoff, Self::simple(s)),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                cylinder::surface_interior(&cylinder::Cyl { axis: *axis, c1: *c1, c2: *c2, radius: *radius, lo: *lo, hi: *hi }, &self.open, x, cutoff, Self::simple(s))
            }
            Shape::Cone(c) => cone::surface_interior(c, &self.open, x, cutoff, Self::simple(s)),
            Shape::Sphere { centre, radius } => sphere::surface_interior(centre, *radius, x, cutoff, Self::simple(s)),
            Shape::Plane { point, normal } => plane::surface_interior(point, normal, x, cutoff, Self::simple(s)),
            Shape::Prism(p) => prism::surface_interior(p, &self.open, x, cutoff, Self::simple(s)),
            // `RegUnion::surface_interior`: a part's contact counts where no other closed part contains its point.
            Shape::Union(subs) => combine(subs, x, cutoff, s, true, |r, p| !(r.matches(p) && !r.open_any())),
            // `RegIntersect::surface_interior`: a part's contact counts where every other part contains its point.
            Shape::Intersect(subs) => combine(subs, x, cutoff, s, true, |r, p| r.matches(p)),
        }
    }

    fn surface_exterior(&self, x: &Vec3, cutoff: f64, s: &mut Scratch) -> usize {
        match &self.shape {
            Shape::Block { lo, hi } => block::surface_exterior(lo, hi, &self.open, x, cutoff, Self::simple(s)),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => {
                cylinder::surface_exterior(&cylinder::Cyl { axis: *axis, c1: *c1, c2: *c2, radius: *radius, lo: *lo, hi: *hi }, &self.open, x, cutoff, Self::simple(s))
            }
            Shape::Cone(c) => cone::surface_exterior(c, &self.open, x, cutoff, Self::simple(s)),
            Shape::Sphere { centre, radius } => sphere::surface_exterior(centre, *radius, x, cutoff, Self::simple(s)),
            Shape::Plane { point, normal } => plane::surface_exterior(point, normal, x, cutoff, Self::simple(s)),
            Shape::Prism(p) => prism::surface_exterior(p, &self.open, x, cutoff, Self::simple(s)),
            // The outside of a combination: the parts' sides flipped, then the interior rule of the other
            // combination (`RegUnion/RegIntersect::surface_exterior`). Refused for unions by `has_surface`.
            Shape::Union(subs) => combine(subs, x, cutoff, s, false, |r, p| r.matches_as(!r.interior, p)),
            Shape::Intersect(subs) => combine(subs, x, cutoff, s, false, |r, p| !r.matches_as(!r.interior, p)),
        }
    }

    /// Most contacts one particle can have (`tmax` in LAMMPS).
    pub fn tmax(&self) -> usize {
        match (&self.shape, self.interior) {
            (Shape::Cylinder { .. } | Shape::Cone(_), true) => 2,
            (Shape::Block { .. } | Shape::Prism(_), true) => 3,
            (Shape::Union(subs) | Shape::Intersect(subs), true) => subs.iter().map(|r| r.tmax()).sum(),
            (Shape::Union(subs) | Shape::Intersect(subs), false) => subs.len(),
            _ => 1,
        }
    }

    /// Size of the contact buffer (`cmax` in LAMMPS): the face numbers of a combination's parts are offset by it.
    pub fn cmax(&self) -> usize {
        match &self.shape {
            Shape::Block { .. } | Shape::Prism(_) => 6,
            Shape::Cylinder { .. } | Shape::Cone(_) => 3,
            Shape::Sphere { .. } | Shape::Plane { .. } => 1,
            Shape::Union(subs) | Shape::Intersect(subs) => subs.iter().map(|r| r.cmax()).sum(),
        }
    }

    /// The bounding box LAMMPS gives a region (`extent_xlo` ...), which only `side in` regions have.
    pub fn extent(&self) -> Option<(Vec3, Vec3)> {
        if !self.interior {
            return None;
        }
        Some(match &self.shape {
            Shape::Block { lo, hi } => (*lo, *hi),
            Shape::Prism(p) => p.extent(),
            Shape::Cylinder { axis, c1, c2, radius, lo, hi } => axial_box(*axis, *c1, *c2, *radius, *lo, *hi),
            Shape::Cone(c) => axial_box(c.axis, c.c1, c.c2, c.maxradius(), c.lo, c.hi),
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
            Shape::Prism(p) => Some(p.volume()),
            _ => None,
        }
    }

    // ---- motion ----

    /// The equal-style variables the region's motion reads, its parts' included, in the order `set_pose` wants
    /// their values.
    pub fn motion_variables(&self, out: &mut Vec<String>) {
        if let Some(m) = &self.motion {
            out.extend(m.displacement.iter().flatten().cloned());
            if let Some(r) = &m.rotation {
                out.push(r.var.clone());
            }
        }
        for s in self.subs() {
            s.motion_variables(out);
        }
    }

    /// `Region::prematch` / `pretransform`: the pose at this step from the variables' values, in the order of
    /// `motion_variables`. Returns how many values it used.
    pub fn set_pose(&mut self, values: &[f64]) -> usize {
        let mut k = 0;
        if let Some(m) = &self.motion {
            for (d, name) in m.displacement.iter().enumerate() {
                if name.is_some() {
                    self.pose.d[d] = values[k];
                    k += 1;
                }
            }
            if m.rotation.is_some() {
                self.pose.set_theta(values[k]);
                k += 1;
            }
        }
        if let Shape::Union(subs) | Shape::Intersect(subs) = &mut self.shape {
            for s in subs {
                k += s.set_pose(&values[k..]);
            }
        }
        k
    }

    /// `Region::set_velocity`: the region's velocity and angular velocity at `step`, differenced from the previous
    /// step's pose (zero at step 0), once per step. A combination sets its parts'.
    pub fn set_velocity(&mut self, step: i64, dt: f64) {
        if let Shape::Union(subs) | Shape::Intersect(subs) = &mut self.shape {
            for s in subs {
                s.set_velocity(step, dt);
            }
        }
        let Some(m) = &self.motion else { return };
        if self.kin.step == Some(step) {
            return;
        }
        self.kin.step = Some(step);
        let k = &mut self.kin;
        let d = self.pose.d;
        if m.moves {
            if step > 0 {
                k.v = Vec3::new((d[0] - k.prev[0]) / dt, (d[1] - k.prev[1]) / dt, (d[2] - k.prev[2]) / dt);
            } else {
                k.v = Vec3::zeros();
            }
            k.prev[0] = d[0];
            k.prev[1] = d[1];
            k.prev[2] = d[2];
        }
        if let Some(r) = &m.rotation {
            k.rpoint = Vec3::new(r.point[0] + d[0], r.point[1] + d[1], r.point[2] + d[2]);
            if step > 0 {
                let angvel = (self.pose.theta - k.prev[3]) / dt;
                k.omega = Vec3::new(angvel * r.axis[0], angvel * r.axis[1], angvel * r.axis[2]);
            } else {
                k.omega = Vec3::zeros();
            }
            k.prev[3] = self.pose.theta;
        }
    }

    /// `Region::velocity_contact`: the surface's velocity at contact `c` of the particle at `x` (zero for a
    /// combination, whose own motion is none).
    pub fn velocity_contact(&self, x: &Vec3, c: &Contact) -> [f64; 3] {
        let mut vw = [0.0; 3];
        let Some(m) = &self.motion else { return vw };
        let k = &self.kin;
        if m.moves {
            vw = [k.v[0], k.v[1], k.v[2]];
        }
        if m.rotation.is_some() {
            let xc = [x[0] - c.del[0], x[1] - c.del[1], x[2] - c.del[2]];
            let (o, p) = (&k.omega, &k.rpoint);
            vw[0] += o[1] * (xc[2] - p[2]) - o[2] * (xc[1] - p[1]);
            vw[1] += o[2] * (xc[0] - p[0]) - o[0] * (xc[2] - p[2]);
            vw[2] += o[0] * (xc[1] - p[1]) - o[1] * (xc[0] - p[0]);
        }
        vw
    }

    /// Forgets the motion history (`Region::reset_vel`), as LAMMPS does when a wall's region changed between runs.
    pub fn reset_velocity(&mut self) {
        self.kin = Kinematics::default();
        if let Shape::Union(subs) | Shape::Intersect(subs) = &mut self.shape {
            subs.iter_mut().for_each(|s| s.reset_velocity());
        }
    }

    /// The region's definition as it is now in `table` (LAMMPS finds regions by ID at every run's init): a region
    /// defined again since this copy was taken is replaced by the new one, whose motion starts afresh; a
    /// combination's parts are found again by their IDs. Returns the ID that no longer exists, if one.
    pub fn refresh(&mut self, table: &[Region]) -> Result<(), String> {
        let Some(now) = table.iter().find(|r| r.id == self.id) else { return Err(self.id.clone()) };
        if now.serial != self.serial {
            *self = now.clone();
        }
        if let Shape::Union(subs) | Shape::Intersect(subs) = &mut self.shape {
            for s in subs {
                s.refresh(table)?;
            }
        }
        Ok(())
    }

    /// A point of the moved space in the region's own frame (`inverse_transform`: move back, then rotate back).
    fn to_region_frame(&self, x: &Vec3) -> Vec3 {
        let Some(m) = &self.motion else { return *x };
        let mut p = *x;
        if m.moves {
            p = Vec3::new(p[0] - self.pose.d[0], p[1] - self.pose.d[1], p[2] - self.pose.d[2]);
        }
        if let Some(r) = &m.rotation {
            p = rotate(r, p, self.pose.unturn);
        }
        p
    }

    /// `forward_transform` of a rotating region: rotate, then move.
    fn forward(&self, r: &Rotation, x: Vec3) -> Vec3 {
        let mut p = rotate(r, x, self.pose.turn);
        if self.motion.as_ref().is_some_and(|m| m.moves) {
            p = Vec3::new(p[0] + self.pose.d[0], p[1] + self.pose.d[1], p[2] + self.pose.d[2]);
        }
        p
    }
}

/// `Region::rotate`: x turned by the angle whose (sin, cos) is `trig` (right-hand rule) about the line through
/// `point` along `runit`.
fn rotate(r: &Rotation, x: Vec3, trig: (f64, f64)) -> Vec3 {
    let (sine, cosine) = trig;
    let (p, u) = (&r.point, &r.runit);
    let d = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
    let x0dotr = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
    let c = [x0dotr * u[0], x0dotr * u[1], x0dotr * u[2]];
    let a = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
    let b = [u[1] * a[2] - u[2] * a[1], u[2] * a[0] - u[0] * a[2], u[0] * a[1] - u[1] * a[0]];
    let disp = [a[0] * cosine + b[0] * sine, a[1] * cosine + b[1] * sine, a[2] * cosine + b[2] * sine];
    Vec3::new(p[0] + c[0] + disp[0], p[1] + c[1] + disp[1], p[2] + c[2] + disp[2])
}

/// The contacts of a union or an intersection: each part's own (with `interior` as given or flipped), kept when
/// `keep(other part, contact point)` holds for every other part. Inside, face numbers are offset by the earlier
/// parts' `cmax`; outside, a contact's face is its part's index (LAMMPS's numbering).
fn combine(subs: &[Region], x: &Vec3, cutoff: f64, s: &mut Scratch, interior_side: bool, keep: impl Fn(&Region, &Vec3) -> bool) -> usize {
    let mut n = 0;
    let mut walloffset = 0;
    for (i, sub) in subs.iter().enumerate() {
        let side = if interior_side { sub.interior } else { !sub.interior };
        let m = sub.surface_as(side, x, cutoff, &mut s.subs[i]);
        for k in 0..m {
            let c = s.subs[i].c[k];
            let p = Vec3::new(x[0] - c.del[0], x[1] - c.del[1], x[2] - c.del[2]);
            if subs.iter().enumerate().all(|(j, other)| j == i || keep(other, &p)) {
                s.c[n] = Contact { iwall: if interior_side { c.iwall + walloffset } else { i }, ..c };
                n += 1;
            }
        }
        walloffset += sub.cmax();
    }
    n
}

fn axial_box(axis: usize, c1: f64, c2: f64, radius: f64, lo: f64, hi: f64) -> (Vec3, Vec3) {
    let (a, b) = other_axes(axis);
    let mut l = Vec3::zeros();
    let mut h = Vec3::zeros();
    l[a] = c1 - radius;
    h[a] = c1 + radius;
    l[b] = c2 - radius;
    h[b] = c2 + radius;
    l[axis] = lo;
    h[axis] = hi;
    (l, h)
}

/// `Region::add_contact`: the contact with surface point `p`, del = x - p, flat.
fn contact_from_point(x: &Vec3, p: &Vec3, iwall: usize) -> Contact {
    let del = Vec3::new(x[0] - p[0], x[1] - p[1], x[2] - p[2]);
    Contact { r: (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt(), del, iwall, radius: 0.0 }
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

    fn surf(r: &Region, x: &Vec3) -> (usize, Vec<Contact>) {
        let mut s = r.scratch();
        let n = r.surface(x, 0.2, &mut s);
        (n, s.c)
    }

    fn block(open: &[usize], interior: bool) -> Region {
        let mut o = [false; 6];
        for &f in open {
            o[f] = true;
        }
        Region { interior, open: o, ..Region::new("b".into(), Shape::Block { lo: Vec3::repeat(-1.0), hi: Vec3::repeat(1.0) }, 0) }
    }

    fn cylinder(open: &[usize]) -> Region {
        let mut o = [false; 6];
        for &f in open {
            o[f] = true;
        }
        Region { open: o, ..Region::new("c".into(), Shape::Cylinder { axis: 2, c1: 0.0, c2: 0.0, radius: 1.0, lo: -1.0, hi: 1.0 }, 0) }
    }

    #[test]
    fn block_corner_touches_three_faces() {
        let (n, buf) = surf(&block(&[], true), &Vec3::new(0.9, 0.95, -0.9));
        assert_eq!(n, 3);
        assert_eq!([buf[0].iwall, buf[1].iwall, buf[2].iwall], [1, 3, 4]);
        assert!((buf[1].del[1] + 0.05).abs() < 1e-15);
    }

    #[test]
    fn open_block_top_lets_a_particle_out_and_its_rim_is_an_edge() {
        let b = block(&[5], true);
        // Above the open top, beyond the xhi face: the nearest closed surface is the edge x = 1, z = 1.
        let (n, buf) = surf(&b, &Vec3::new(1.06, 0.0, 1.08));
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(0.06, 0.0, 0.08)).norm() < 1e-15);
        assert!((buf[0].r - 0.1).abs() < 1e-15);
        // Right above the open face, nothing is near.
        assert_eq!(surf(&b, &Vec3::new(0.0, 0.0, 1.1)).0, 0);
        // Inside, the top face is not a wall.
        assert_eq!(surf(&b, &Vec3::new(0.0, 0.0, 0.95)).0, 0);
        // With open faces every point matches the region.
        assert!(b.matches(&Vec3::new(5.0, 5.0, 5.0)));
    }

    #[test]
    fn open_bottom_cylinder_rim_from_below() {
        let c = cylinder(&[0]);
        // Below the open bottom, just inside the radius: the rim point (1, 0, -1).
        let (n, buf) = surf(&c, &Vec3::new(0.9, 0.0, -1.05));
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(-0.1, 0.0, -0.05)).norm() < 1e-15);
        // Outside the side wall: the closest point is on the side.
        let (n, buf) = surf(&c, &Vec3::new(1.1, 0.0, 0.0));
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(0.1, 0.0, 0.0)).norm() < 1e-15);
        // Inside near the bottom: only the side is near enough, the open cap is not a wall.
        let (n, buf) = surf(&c, &Vec3::new(0.85, 0.0, -0.95));
        assert_eq!((n, buf[0].iwall), (1, 2));
    }

    #[test]
    fn side_out_block_sees_one_contact_at_the_nearest_point() {
        let b = block(&[], false);
        let (n, buf) = surf(&b, &Vec3::new(1.1, 1.1, 0.0));
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(0.1, 0.1, 0.0)).norm() < 1e-15);
        assert_eq!(surf(&b, &Vec3::new(0.0, 0.0, 0.0)).0, 0);
    }

    fn rotating(shape: Shape, interior: bool, theta: f64) -> Region {
        let rot = Rotation { var: "t".into(), point: Vec3::zeros(), axis: Vec3::new(0.0, 0.0, 2.0), runit: Vec3::new(0.0, 0.0, 1.0) };
        let mut r = Region { interior, ..Region::new("r".into(), shape, 0) };
        r.motion = Some(Motion { displacement: [None, None, None], moves: false, rotation: Some(rot) });
        r.set_pose(&[theta]);
        r
    }

    #[test]
    fn only_shapes_that_turn_onto_themselves_turn_in_place() {
        // `rotating` turns about the z axis through the origin.
        let cyl = |c1: f64| Shape::Cylinder { axis: 2, c1, c2: 0.0, radius: 1.0, lo: -1.0, hi: 1.0 };
        assert!(rotating(cyl(0.0), true, 0.3).turns_in_place());
        assert!(!rotating(cyl(0.5), true, 0.3).turns_in_place(), "an axis off the cylinder's own sweeps it round");
        let xcyl = Shape::Cylinder { axis: 0, c1: 0.0, c2: 0.0, radius: 1.0, lo: -1.0, hi: 1.0 };
        assert!(!rotating(xcyl, true, 0.3).turns_in_place());
        assert!(rotating(Shape::Sphere { centre: Vec3::zeros(), radius: 1.0 }, true, 0.3).turns_in_place());
        assert!(!rotating(Shape::Sphere { centre: Vec3::new(0.0, 0.0, 1.0), radius: 1.0 }, true, 0.3).turns_in_place());
        // A plane turning about its normal stays itself wherever the axis crosses it.
        assert!(rotating(Shape::Plane { point: Vec3::new(3.0, 1.0, 0.0), normal: Vec3::new(0.0, 0.0, 1.0) }, true, 0.3).turns_in_place());
        assert!(!rotating(Shape::Plane { point: Vec3::zeros(), normal: Vec3::new(1.0, 0.0, 0.0) }, true, 0.3).turns_in_place());
        assert!(!rotating(Shape::Block { lo: Vec3::new(-1.0, -1.0, -1.0), hi: Vec3::new(1.0, 1.0, 1.0) }, true, 0.3).turns_in_place());
        let mut moving = rotating(cyl(0.0), true, 0.3);
        moving.motion.as_mut().unwrap().moves = true;
        assert!(!moving.turns_in_place(), "a displacement moves the surface");
        assert!(!Region::new("still".into(), cyl(0.0), 0).turns_in_place());
    }

    #[test]
    fn a_rotated_block_is_tested_and_touched_in_its_own_frame() {
        let b = Shape::Block { lo: Vec3::new(-2.0, -0.5, -1.0), hi: Vec3::new(2.0, 0.5, 1.0) };
        let r = rotating(b, true, std::f64::consts::FRAC_PI_2);
        // Turned by 90 degrees about z: the long side now lies along y.
        assert!(r.matches(&Vec3::new(0.0, 1.9, 0.0)));
        assert!(!r.matches(&Vec3::new(1.9, 0.0, 0.0)));
        // Near the (rotated) far end: the contact points back along -y, its length unchanged.
        let (n, buf) = surf(&r, &Vec3::new(0.0, 1.9, 0.0));
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(0.0, -0.1, 0.0)).norm() < 1e-12, "{:?}", buf[0].del);
    }

    #[test]
    fn the_wall_velocity_of_a_rotating_region_is_omega_times_the_arm_with_the_axis_as_given() {
        let b = Shape::Block { lo: Vec3::new(-2.0, -0.5, -1.0), hi: Vec3::new(2.0, 0.5, 1.0) };
        let mut r = rotating(b, false, 0.0);
        r.set_velocity(1, 0.1);
        r.set_pose(&[0.01]);
        r.set_velocity(2, 0.1);
        // angvel 0.1 rad/time times the axis (0, 0, 2) as given: omega_z = 0.2; at the point (2, 0, 0) v = (0, 0.4, 0).
        let c = Contact { r: 0.1, del: Vec3::new(0.1, 0.0, 0.0), iwall: 0, radius: 0.0 };
        let v = r.velocity_contact(&Vec3::new(2.1, 0.0, 0.0), &c);
        assert!((v[0]).abs() < 1e-15 && (v[1] - 0.4).abs() < 1e-12 && v[2] == 0.0, "{:?}", v);
        // A second call at the same step does not difference again.
        r.set_velocity(2, 0.1);
        assert_eq!(r.velocity_contact(&Vec3::new(2.1, 0.0, 0.0), &c), v);
    }

    #[test]
    fn cone_inner_side_has_the_concave_curvature_of_the_local_radius() {
        let c = Cone { axis: 2, c1: 0.0, c2: 0.0, rlo: 1.0, rhi: 3.0, lo: 0.0, hi: 2.0 };
        let r = Region::new("k".into(), Shape::Cone(c), 0);
        // At z = 1 the radius is 2; a point at (1.9, 0, 1) is 0.1 / sqrt(2) from the side.
        let (n, buf) = surf(&r, &Vec3::new(1.9, 0.0, 1.0));
        assert_eq!(n, 1);
        assert!((buf[0].r - 0.1 / 2f64.sqrt()).abs() < 1e-12);
        assert!(buf[0].radius < -3.9 && buf[0].radius > -4.1);
        assert_eq!(buf[0].iwall, 2);
    }

    #[test]
    fn a_y_cone_pushes_its_caps_along_z_as_lammps_does() {
        let c = Cone { axis: 1, c1: 0.0, c2: 0.0, rlo: 1.0, rhi: 1.0, lo: 0.0, hi: 2.0 };
        let r = Region::new("k".into(), Shape::Cone(c), 0);
        let (n, buf) = surf(&r, &Vec3::new(0.0, 0.1, 0.0));
        assert_eq!(n, 1);
        assert_eq!(buf[0].del, Vec3::new(0.0, 0.0, 0.1));
    }

    #[test]
    fn union_interior_drops_the_faces_inside_the_other_part() {
        let a = Region::new("a".into(), Shape::Block { lo: Vec3::new(0.0, 0.0, 0.0), hi: Vec3::new(1.0, 1.0, 1.0) }, 1);
        let b = Region::new("b".into(), Shape::Block { lo: Vec3::new(1.0, 0.0, 0.0), hi: Vec3::new(2.0, 1.0, 1.0) }, 2);
        let u = Region::new("u".into(), Shape::Union(vec![a, b]), 3);
        // Near the shared face x = 1 and the floor: only the floor is a wall, once, from the first part.
        let (n, buf) = surf(&u, &Vec3::new(0.95, 0.5, 0.1));
        assert_eq!(n, 1);
        assert_eq!(buf[0].iwall, 4);
        // In the second part near its floor: face 4 of the second part, offset by the first part's cmax 6.
        let (n, buf) = surf(&u, &Vec3::new(1.5, 0.5, 0.1));
        assert_eq!((n, buf[0].iwall), (1, 10));
        assert_eq!(u.tmax(), 6);
    }

    #[test]
    fn intersect_of_a_cylinder_and_an_outside_block_sees_the_block_from_outside() {
        let cyl = Region::new("c".into(), Shape::Cylinder { axis: 2, c1: 0.0, c2: 0.0, radius: 5.0, lo: 0.0, hi: 5.0 }, 1);
        let blade = Region { interior: false, ..Region::new("b".into(), Shape::Block { lo: Vec3::new(-4.0, -0.5, 0.0), hi: Vec3::new(4.0, 0.5, 2.0) }, 2) };
        let mix = Region::new("m".into(), Shape::Intersect(vec![cyl, blade]), 3);
        // Just above the blade, far from the wall: one contact, the blade's top, numbered after the cylinder's 3.
        let (n, buf) = surf(&mix, &Vec3::new(0.0, 0.0, 2.1));
        assert_eq!(n, 1);
        assert!((buf[0].del - Vec3::new(0.0, 0.0, 0.1)).norm() < 1e-12);
        assert_eq!(buf[0].iwall, 3);
        assert_eq!(mix.tmax(), 3);
    }

    /// The cull of `fix wall/gran/region` leaves out a point that is `far_from_every_face` at `cutoff + reach`: no
    /// point within `reach` of it may then find a face within `cutoff`, nor match differently. Checked on a funnel
    /// (an open cone over an open cylinder, as granregion.funnel's), an open block and a closed sphere, from both
    /// sides, at random points and displacements.
    #[test]
    fn a_point_far_from_every_face_stays_so_within_its_reach() {
        use crate::engine::random_park::RanPark;
        let open_block = Region { open: [true, false, false, false, false, true], ..Region::new("b".into(), Shape::Block { lo: Vec3::repeat(-2.5), hi: Vec3::repeat(2.5) }, 0) };
        let cy = Region { open: [false, false, true, false, false, false], ..Region::new("cy".into(), Shape::Cylinder { axis: 2, c1: 0.0, c2: 0.0, radius: 1.0, lo: -4.0, hi: -2.0 }, 0) };
        let co = Region { open: [true, true, false, false, false, false], ..Region::new("co".into(), Shape::Cone(Cone { axis: 2, c1: 0.0, c2: 0.0, rlo: 1.0, rhi: 3.5, lo: -2.0, hi: 3.5 }), 0) };
        let funnel = Region::new("h".into(), Shape::Union(vec![co, cy]), 0);
        let ball = Region::new("s".into(), Shape::Sphere { centre: Vec3::zeros(), radius: 2.0 }, 0);
        let mut rng = RanPark::new(90210);
        for base in [funnel, open_block, ball] {
            for interior in [true, false] {
                let r = Region { interior, ..base.clone() };
                let mut s = r.scratch();
                let (mut far, mut near) = (0, 0);
                for _ in 0..20000 {
                    let x = Vec3::new(8.0 * rng.uniform() - 4.0, 8.0 * rng.uniform() - 4.0, 9.0 * rng.uniform() - 5.0);
                    let (cutoff, reach) = (0.5 * rng.uniform(), 0.3 * rng.uniform());
                    if !r.far_from_every_face(&x, cutoff + reach, &mut s) {
                        near += 1;
                        continue;
                    }
                    far += 1;
                    let d = Vec3::new(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
                    let y = x + d * (reach * rng.uniform() / d.norm());
                    assert!(r.far_from_every_face(&y, cutoff, &mut s), "{} {x:?} -> {y:?}", r.id);
                    assert_eq!(r.surface(&y, cutoff, &mut s), 0, "{} {y:?}", r.id);
                    assert_eq!(r.matches(&x), r.matches(&y), "{} {x:?} -> {y:?}", r.id);
                }
                assert!(far > 2000 && near > 1000, "{}: {far} far, {near} near", r.id);
            }
        }
    }
}
