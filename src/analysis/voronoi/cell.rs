//! One convex Voronoi cell as a polyhedron that is cut down by half-spaces, the cell-by-cell approach of voro++
//! (its `voronoicell::plane`), written from scratch with a face-list representation: vertices, and each face as a
//! cycle of vertex indices, counter-clockwise seen from outside, labelled with the plane that made it.
//!
//! A cut keeps the vertices on the inner side (or within `eps` of the plane), puts one new vertex on each crossed
//! edge (shared by the two faces of that edge, so the topology stays exact), and closes the hole with a cap
//! face chained from the (entry -> exit) points of the cut faces. Coordinates are relative to the particle, so
//! volumes do not lose digits to the box offset.

/// A convex polyhedron being cut down.
#[derive(Debug, Clone, Default)]
pub struct Cell {
    pub verts: Vec<[f64; 3]>,
    /// Flattened vertex cycles of the faces; face `f` is `faces[start[f]..start[f + 1]]`.
    pub faces: Vec<u32>,
    pub start: Vec<u32>,
    /// The plane (neighbour, image or wall) each face lies on.
    pub label: Vec<u32>,
    /// Distances below this count as "on the plane".
    eps: f64,
    // Scratch buffers, kept to avoid allocation in the hot loop.
    dist: Vec<f64>,
    map: Vec<u32>,
    nverts: Vec<[f64; 3]>,
    nfaces: Vec<u32>,
    nstart: Vec<u32>,
    nlabel: Vec<u32>,
    cuts: Vec<(u32, u32, u32)>,
    links: Vec<(u32, u32)>,
}

/// The outcome of one cut.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cut {
    Unchanged,
    Cut,
    /// Every vertex was outside: the cell is empty (possible in a radical tessellation).
    Emptied,
}

impl Cell {
    /// Resets the cell to the box `[lo, hi]` (relative coordinates); `labels` are for -x, +x, -y, +y, -z, +z.
    pub fn init_box(&mut self, lo: [f64; 3], hi: [f64; 3], labels: [u32; 6]) {
        self.verts.clear();
        for k in 0..8 {
            self.verts.push([
                if k & 1 == 0 { lo[0] } else { hi[0] },
                if k & 2 == 0 { lo[1] } else { hi[1] },
                if k & 4 == 0 { lo[2] } else { hi[2] },
            ]);
        }
        // Counter-clockwise seen from outside (right-hand rule gives the outward normal).
        const F: [[u32; 4]; 6] = [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]];
        self.faces.clear();
        self.start.clear();
        self.label.clear();
        self.start.push(0);
        for (f, l) in F.iter().zip(labels) {
            self.faces.extend_from_slice(f);
            self.start.push(self.faces.len() as u32);
            self.label.push(l);
        }
        let size = (0..3).map(|a| (hi[a] - lo[a]).abs()).fold(0.0, f64::max);
        self.eps = 1e-13 * size.max(f64::MIN_POSITIVE);
    }

    pub fn is_empty(&self) -> bool {
        self.label.is_empty()
    }

    /// Largest squared distance of a vertex from the particle.
    pub fn max_radius_sq(&self) -> f64 {
        self.verts.iter().map(|v| v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).fold(0.0, f64::max)
    }

    /// Keeps the half-space `n·x <= c` (`n` a unit vector).
    pub fn cut(&mut self, n: [f64; 3], c: f64, label: u32) -> Cut {
        let eps = self.eps;
        self.dist.clear();
        let mut any_out = false;
        let mut all_out = true;
        for v in &self.verts {
            let d = n[0] * v[0] + n[1] * v[1] + n[2] * v[2] - c;
            any_out |= d > eps;
            all_out &= d > eps;
            self.dist.push(d);
        }
        if !any_out {
            return Cut::Unchanged;
        }
        if all_out {
            self.verts.clear();
            self.faces.clear();
            self.start.clear();
            self.start.push(0);
            self.label.clear();
            return Cut::Emptied;
        }
        // Kept vertices first, in their old order.
        self.map.clear();
        self.nverts.clear();
        for (v, &d) in self.verts.iter().zip(&self.dist) {
            if d <= eps {
                self.map.push(self.nverts.len() as u32);
                self.nverts.push(*v);
            } else {
                self.map.push(u32::MAX);
            }
        }
        self.cuts.clear();
        self.links.clear();
        self.nfaces.clear();
        self.nstart.clear();
        self.nlabel.clear();
        self.nstart.push(0);
        let nf = self.label.len();
        for f in 0..nf {
            let (s, e) = (self.start[f] as usize, self.start[f + 1] as usize);
            let m = e - s;
            let face_begin = self.nfaces.len();
            let (mut exit, mut entry) = (u32::MAX, u32::MAX);
            let mut had_out = false;
            for k in 0..m {
                let u = self.faces[s + k];
                let w = self.faces[s + (k + 1) % m];
                let (uin, win) = (self.map[u as usize] != u32::MAX, self.map[w as usize] != u32::MAX);
                if uin {
                    self.nfaces.push(self.map[u as usize]);
                } else {
                    had_out = true;
                }
                if uin && !win {
                    let a = self.crossing(u, w);
                    if a != self.map[u as usize] {
                        self.nfaces.push(a);
                    }
                    exit = a;
                } else if !uin && win {
                    let b = self.crossing(w, u);
                    if b != self.map[w as usize] {
                        self.nfaces.push(b);
                    }
                    entry = b;
                }
            }
            if had_out && exit != u32::MAX && entry != u32::MAX && exit != entry {
                // This face now has the edge exit -> entry; the cap runs along it the other way.
                self.links.push((entry, exit));
            }
            if self.nfaces.len() - face_begin >= 3 {
                self.nstart.push(self.nfaces.len() as u32);
                self.nlabel.push(self.label[f]);
            } else {
                self.nfaces.truncate(face_begin);
            }
        }
        self.close_cap(label);
        std::mem::swap(&mut self.verts, &mut self.nverts);
        std::mem::swap(&mut self.faces, &mut self.nfaces);
        std::mem::swap(&mut self.start, &mut self.nstart);
        std::mem::swap(&mut self.label, &mut self.nlabel);
        Cut::Cut
    }

    /// The new vertex where the edge from kept `u` to cut-off `w` crosses the plane (shared between the two faces
    /// of the edge). A kept vertex on the plane is its own crossing.
    fn crossing(&mut self, u: u32, w: u32) -> u32 {
        let du = self.dist[u as usize];
        if du >= -self.eps {
            return self.map[u as usize];
        }
        if let Some(&(_, _, id)) = self.cuts.iter().find(|&&(a, b, _)| a == u && b == w) {
            return id;
        }
        let dw = self.dist[w as usize];
        let t = du / (du - dw);
        let (pu, pw) = (self.verts[u as usize], self.verts[w as usize]);
        let p = [pu[0] + t * (pw[0] - pu[0]), pu[1] + t * (pw[1] - pu[1]), pu[2] + t * (pw[2] - pu[2])];
        let id = self.nverts.len() as u32;
        self.nverts.push(p);
        self.cuts.push((u, w, id));
        id
    }

    /// Chains the links into the cap polygon (falls back to sorting the points by angle if rounding broke the
    /// chain, which only happens for nearly degenerate vertices).
    fn close_cap(&mut self, label: u32) {
        if self.links.len() < 3 {
            return;
        }
        let begin = self.nfaces.len();
        let first = self.links[0].0;
        let mut cur = first;
        let mut ok = true;
        for _ in 0..self.links.len() {
            self.nfaces.push(cur);
            match self.links.iter().find(|l| l.0 == cur) {
                Some(&(_, next)) => cur = next,
                None => {
                    ok = false;
                    break;
                }
            }
            if cur == first {
                break;
            }
        }
        ok &= cur == first && self.nfaces.len() - begin == self.links.len();
        if !ok {
            self.nfaces.truncate(begin);
            self.cap_by_angle(begin);
        }
        if self.nfaces.len() - begin >= 3 {
            self.nstart.push(self.nfaces.len() as u32);
            self.nlabel.push(label);
        } else {
            self.nfaces.truncate(begin);
        }
    }

    fn cap_by_angle(&mut self, begin: usize) {
        let mut ids: Vec<u32> = self.links.iter().flat_map(|l| [l.0, l.1]).collect();
        ids.sort_unstable();
        ids.dedup();
        let pts: Vec<[f64; 3]> = ids.iter().map(|&i| self.nverts[i as usize]).collect();
        let k = pts.len() as f64;
        let c = pts.iter().fold([0.0; 3], |a, p| [a[0] + p[0] / k, a[1] + p[1] / k, a[2] + p[2] / k]);
        // Normal of the cap from the link orientation is not needed: order by angle in the plane, then fix the
        // orientation so the polygon's normal points away from the kept vertices.
        let e1 = sub(pts[0], c);
        let mut nrm = [0.0; 3];
        for p in &pts {
            let t = cross(e1, sub(*p, c));
            if norm2(t) > norm2(nrm) {
                nrm = t;
            }
        }
        let e2 = cross(nrm, e1);
        let mut order: Vec<(f64, u32)> =
            ids.iter().zip(&pts).map(|(&i, p)| (dot(sub(*p, c), e2).atan2(dot(sub(*p, c), e1)), i)).collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Kept vertices lie on the inner side; the cap's outward normal must point away from them.
        let inner = self.nverts.iter().map(|v| dot(sub(*v, c), nrm)).fold(0.0, |a: f64, d| if d.abs() > a.abs() { d } else { a });
        if inner > 0.0 {
            order.reverse();
        }
        self.nfaces.extend(order.into_iter().map(|o| o.1));
        let _ = begin;
    }

    /// Volume by the divergence theorem (tetrahedra from the particle position to each face's fan).
    pub fn volume(&self) -> f64 {
        let mut v = 0.0;
        for f in 0..self.label.len() {
            let fs = &self.faces[self.start[f] as usize..self.start[f + 1] as usize];
            let p0 = self.verts[fs[0] as usize];
            for k in 1..fs.len() - 1 {
                v += dot(p0, cross(self.verts[fs[k] as usize], self.verts[fs[k + 1] as usize]));
            }
        }
        v / 6.0
    }

    /// Number of faces, counting a curved wall approximated by several planes (one label) once.
    pub fn face_count(&self) -> usize {
        let mut l = self.label.clone();
        l.sort_unstable();
        l.dedup();
        l.len()
    }

    /// Outward normal of each face, not normalised: the sum of its fan triangles' cross products (Newell's
    /// method), twice the face's vector area.
    pub fn face_normals(&self) -> Vec<[f64; 3]> {
        (0..self.label.len())
            .map(|f| {
                let fs = &self.faces[self.start[f] as usize..self.start[f + 1] as usize];
                let p0 = self.verts[fs[0] as usize];
                let mut a = [0.0; 3];
                for k in 1..fs.len() - 1 {
                    let t = cross(sub(self.verts[fs[k] as usize], p0), sub(self.verts[fs[k + 1] as usize], p0));
                    a = [a[0] + t[0], a[1] + t[1], a[2] + t[2]];
                }
                a
            })
            .collect()
    }

    /// Area of each face.
    pub fn face_areas(&self) -> Vec<f64> {
        self.face_normals().into_iter().map(|a| 0.5 * norm2(a).sqrt()).collect()
    }
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn norm2(a: [f64; 3]) -> f64 {
    dot(a, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_cube() -> Cell {
        let mut c = Cell::default();
        c.init_box([-0.5; 3], [0.5; 3], [0, 1, 2, 3, 4, 5]);
        c
    }

    #[test]
    fn cube_volume_and_faces() {
        let c = unit_cube();
        assert!((c.volume() - 1.0).abs() < 1e-15);
        assert_eq!(c.face_count(), 6);
    }

    #[test]
    fn cutting_a_corner_removes_a_tetrahedron() {
        // Plane x + y + z = 1 (through (0.5, 0.5, 0)) cuts off the corner (0.5,0.5,0.5): a tetrahedron with legs
        // 0.5, volume 0.5³/6.
        let mut c = unit_cube();
        let s = 3f64.sqrt();
        assert_eq!(c.cut([1.0 / s, 1.0 / s, 1.0 / s], 1.0 / s, 9), Cut::Cut);
        assert!((c.volume() - (1.0 - 0.125 / 6.0)).abs() < 1e-15, "{}", c.volume());
        assert_eq!(c.face_count(), 7);
        assert_eq!(c.verts.len(), 10);
    }

    #[test]
    fn cut_through_vertices_and_halving() {
        // A plane through four vertices (diagonal of the cube): exactly half remains, 5 faces (a prism).
        let mut c = unit_cube();
        let s = 2f64.sqrt();
        c.cut([1.0 / s, 1.0 / s, 0.0], 0.0, 9);
        assert!((c.volume() - 0.5).abs() < 1e-15, "{}", c.volume());
        assert_eq!(c.face_count(), 5);
        // The same plane again changes nothing; a parallel plane beyond the cell changes nothing.
        assert_eq!(c.cut([1.0 / s, 1.0 / s, 0.0], 0.0, 10), Cut::Unchanged);
        assert_eq!(c.cut([1.0, 0.0, 0.0], 0.6, 11), Cut::Unchanged);
        assert_eq!(c.cut([1.0, 0.0, 0.0], -0.6, 11), Cut::Emptied);
        assert!(c.is_empty() && c.volume() == 0.0);
    }

    #[test]
    fn many_random_cuts_keep_a_closed_convex_cell() {
        // Cut by the tangent planes of a sphere of radius 0.3 in many directions: the volume decreases towards
        // the sphere's and stays above it; the surface stays closed (every edge used once in each direction).
        let mut c = unit_cube();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut last = c.volume();
        for i in 0..400 {
            let (u, v) = (2.0 * rnd() - 1.0, 2.0 * std::f64::consts::PI * rnd());
            let w = (1.0 - u * u).sqrt();
            c.cut([w * v.cos(), w * v.sin(), u], 0.3, 100 + i);
            let vol = c.volume();
            assert!(vol <= last + 1e-15);
            last = vol;
            let mut edges = std::collections::HashMap::new();
            for f in 0..c.label.len() {
                let fs = &c.faces[c.start[f] as usize..c.start[f + 1] as usize];
                for k in 0..fs.len() {
                    *edges.entry((fs[k], fs[(k + 1) % fs.len()])).or_insert(0) += 1;
                }
            }
            for (&(a, b), &n) in &edges {
                assert_eq!(n, 1);
                assert_eq!(edges.get(&(b, a)), Some(&1), "open edge {a}-{b} after cut {i}");
            }
        }
        let sphere = 4.0 / 3.0 * std::f64::consts::PI * 0.027;
        assert!(last > sphere && last < 1.1 * sphere, "{last} vs {sphere}");
    }
}
