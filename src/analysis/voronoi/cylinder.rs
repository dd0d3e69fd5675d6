//! The part of a convex cell inside a vertical cylinder wall, exactly: volume and faces of (cell ∩ cylinder).
//! voro++ (and so LAMMPS, which has no cylinder wall in `compute voronoi/atom`) would cut by planes; a polyhedral
//! wall over-estimates each wall cell, so instead the cell is cut only by a few tangent planes (which contain
//! the cylinder, so they change nothing inside it) and the volume inside the cylinder is integrated over height.
//!
//! Each horizontal slice of the cell is a convex polygon; its area outside the disk is exact (Green's theorem over
//! the polygon's edges: the signed area of each triangle (axis, a, b) inside the disk is a triangle plus circular
//! sectors). The cell's volume inside is its polyhedral volume minus that area integrated over height, which is
//! smooth except at the heights of the vertices outside the cylinder, where an edge crosses it, and where a
//! face's slice line is tangent to the circle (a square-root behaviour). The integral is split at all of these,
//! and each piece is integrated by Gauss–Legendre after z = end + h·u², which removes the square root at either
//! end; 16 points per half piece give ~1e-14 relative (tested against the circular-segment closed form, a brute
//! force integration and the tiling sum).

use super::cell::{dot, Cell};

/// Vertical cylinder relative to the particle: axis at `(ax, ay)`, radius `r`.
#[derive(Debug, Clone, Copy)]
pub struct Wall {
    pub ax: f64,
    pub ay: f64,
    pub r: f64,
}

impl Wall {
    fn rho2(&self, v: &[f64; 3]) -> f64 {
        let (x, y) = (v[0] - self.ax, v[1] - self.ay);
        x * x + y * y
    }

    /// True when some vertex lies outside the cylinder by more than `tol`·R: the cell reaches the wall.
    pub fn reached_by(&self, cell: &Cell, tol: f64) -> bool {
        let lim = self.r * (1.0 + tol);
        cell.verts.iter().any(|v| self.rho2(v) > lim * lim)
    }
}

/// Gauss–Legendre nodes and weights on [0, 1] (the [-1, 1] rule of `profile`, mapped).
fn gl16() -> &'static [(f64, f64); 16] {
    use std::sync::OnceLock;
    static T: OnceLock<[(f64, f64); 16]> = OnceLock::new();
    T.get_or_init(|| {
        let mut out = [(0.0, 0.0); 16];
        for (o, (x, w)) in out.iter_mut().zip(crate::analysis::profile::gauss_legendre(16)) {
            *o = (0.5 * (x + 1.0), 0.5 * w);
        }
        out
    })
}

/// Signed area of the triangle (origin, a, b) inside the disk of radius r around the origin.
fn triangle_in_disk(a: [f64; 2], b: [f64; 2], r: f64) -> f64 {
    let cr = |u: [f64; 2], v: [f64; 2]| u[0] * v[1] - u[1] * v[0];
    let sector = |u: [f64; 2], v: [f64; 2]| 0.5 * r * r * cr(u, v).atan2(u[0] * v[0] + u[1] * v[1]);
    let d = [b[0] - a[0], b[1] - a[1]];
    let aa = d[0] * d[0] + d[1] * d[1];
    if aa == 0.0 {
        return 0.0;
    }
    let bb = a[0] * d[0] + a[1] * d[1];
    let cc = a[0] * a[0] + a[1] * a[1] - r * r;
    let disc = bb * bb - aa * cc;
    if disc <= 0.0 {
        return sector(a, b);
    }
    let s = disc.sqrt();
    let (t1, t2) = ((-bb - s) / aa, (-bb + s) / aa);
    if t2 <= 0.0 || t1 >= 1.0 {
        return sector(a, b);
    }
    let (t1, t2) = (t1.max(0.0), t2.min(1.0));
    let p1 = [a[0] + t1 * d[0], a[1] + t1 * d[1]];
    let p2 = [a[0] + t2 * d[0], a[1] + t2 * d[1]];
    sector(a, p1) + 0.5 * cr(p1, p2) + sector(p2, b)
}

/// Area of the slice of the cell at height z outside the disk: Σ over the slice's edges (a, b) of the triangle
/// (axis, a, b) minus its part inside the disk; an edge with both ends inside the disk adds nothing.
fn slice_outside(cell: &Cell, normals: &[[f64; 3]], w: &Wall, z: f64) -> f64 {
    let mut area = 0.0;
    let r2 = w.r * w.r;
    for (f, n) in normals.iter().enumerate() {
        let fs = &cell.faces[cell.start[f] as usize..cell.start[f + 1] as usize];
        let mut pts = [[0.0; 2]; 2];
        let mut k = 0;
        for e in 0..fs.len() {
            let (a, b) = (cell.verts[fs[e] as usize], cell.verts[fs[(e + 1) % fs.len()] as usize]);
            if (a[2] < z) != (b[2] < z) && k < 2 {
                let t = (z - a[2]) / (b[2] - a[2]);
                pts[k] = [a[0] + t * (b[0] - a[0]) - w.ax, a[1] + t * (b[1] - a[1]) - w.ay];
                k += 1;
            }
        }
        if k < 2 {
            continue;
        }
        let inside = |p: [f64; 2]| p[0] * p[0] + p[1] * p[1] <= r2;
        if inside(pts[0]) && inside(pts[1]) {
            continue;
        }
        // The slice's boundary runs counter-clockwise seen from +z: along ẑ × n.
        let dir = [-n[1], n[0]];
        let (p, q) = if (pts[1][0] - pts[0][0]) * dir[0] + (pts[1][1] - pts[0][1]) * dir[1] >= 0.0 {
            (pts[0], pts[1])
        } else {
            (pts[1], pts[0])
        };
        area += 0.5 * (p[0] * q[1] - p[1] * q[0]) - triangle_in_disk(p, q, w.r);
    }
    area
}

/// Volume of the cell inside the cylinder: the polyhedron's volume minus the integral of the slice area outside
/// the disk. That outside area is analytic between the heights where a vertex outside the cylinder sits, an edge
/// crosses the cylinder, or a face's slice line is tangent to the circle (a vertex inside changes the slice only
/// inside the disk); those heights split the integral.
pub fn volume_inside(cell: &Cell, w: &Wall) -> f64 {
    let r2 = w.r * w.r;
    let mut cuts: Vec<f64> = Vec::new();
    if !cell.verts.iter().any(|v| w.rho2(v) > r2) {
        return cell.volume();
    }
    // Heights where an edge crosses the cylinder (each edge once: it runs u -> v with u < v in one of its faces).
    for f in 0..cell.label.len() {
        let fs = &cell.faces[cell.start[f] as usize..cell.start[f + 1] as usize];
        for e in 0..fs.len() {
            let (iu, iv) = (fs[e], fs[(e + 1) % fs.len()]);
            if iu > iv {
                continue;
            }
            let (u, v) = (cell.verts[iu as usize], cell.verts[iv as usize]);
            let (ux, uy) = (u[0] - w.ax, u[1] - w.ay);
            let (dx, dy) = (v[0] - u[0], v[1] - u[1]);
            let a = dx * dx + dy * dy;
            if a == 0.0 {
                continue;
            }
            let b = ux * dx + uy * dy;
            let c = ux * ux + uy * uy - r2;
            let disc = b * b - a * c;
            if disc > 0.0 {
                for t in [(-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a] {
                    if t > 0.0 && t < 1.0 {
                        cuts.push(u[2] + t * (v[2] - u[2]));
                    }
                }
            }
        }
    }
    // The part outside can also begin or end where a face's slice line touches the circle, with no vertex or
    // edge outside there: integrate over the whole height of the cell. The heights of the vertices inside are
    // not singular for the outside area, but splitting there too keeps the pieces short enough for 16 points
    // (without them a 7,560-cell cylinder tiled to 1e-11 instead of 1e-15, for 25 % less time).
    let (zlo, zhi) = cell.verts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v[2]), b.max(v[2])));
    cuts.extend(cell.verts.iter().map(|v| v[2]));
    let normals = cell.face_normals();
    // Heights where a face's slice line is tangent to the circle: its distance from the axis is linear in z.
    for (f, n) in normals.iter().enumerate() {
        let nh = n[0].hypot(n[1]);
        if nh == 0.0 || n[2] == 0.0 {
            continue;
        }
        let p0 = cell.verts[cell.faces[cell.start[f] as usize] as usize];
        // Plane n·x = c; at height z the line n_h·x_h = c - n_z z is (c - n_z z - n_h·a)/|n_h| from the axis.
        let c = dot(*n, p0) - n[0] * w.ax - n[1] * w.ay;
        for s in [-1.0, 1.0] {
            cuts.push((c - s * w.r * nh) / n[2]);
        }
    }
    cuts.retain(|z| *z >= zlo && *z <= zhi);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() <= 1e-14 * (zhi - zlo));
    let gl = gl16();
    let mut outside = 0.0;
    for pair in cuts.windows(2) {
        let (z0, z1) = (pair[0], pair[1]);
        if z1 <= z0 {
            continue;
        }
        let m = 0.5 * (z0 + z1);
        // z = end + (m - end) u²: smooth in u even where the slice area goes like sqrt(z - end).
        for (end, h) in [(z0, m - z0), (z1, m - z1)] {
            for &(u, wt) in gl {
                let z = end + h * u * u;
                outside += wt * 2.0 * h.abs() * u * slice_outside(cell, &normals, w, z);
            }
        }
    }
    cell.volume() - outside
}

/// Faces of (cell ∩ cylinder): the faces with a part strictly inside the cylinder (in projection, the face's
/// polygon comes closer to the axis than R), each plane once, plus the wall if the cell reaches it. Faces labelled
/// `wall_label` are the tangent planes, which lie outside and count as the one wall face.
pub fn faces_inside(cell: &Cell, w: &Wall, wall_label: u32, tol: f64) -> usize {
    let inner = w.r * (1.0 - tol);
    let mut labels = Vec::new();
    for f in 0..cell.label.len() {
        if cell.label[f] == wall_label {
            continue;
        }
        let fs = &cell.faces[cell.start[f] as usize..cell.start[f + 1] as usize];
        let pts: Vec<[f64; 2]> = fs.iter().map(|&i| [cell.verts[i as usize][0] - w.ax, cell.verts[i as usize][1] - w.ay]).collect();
        if distance_to_polygon(&pts) < inner {
            labels.push(cell.label[f]);
        }
    }
    labels.sort_unstable();
    labels.dedup();
    labels.len() + usize::from(w.reached_by(cell, tol))
}

/// Distance from the origin to a (projected, possibly degenerate) convex polygon: 0 if it contains the origin.
fn distance_to_polygon(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    let cr = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let signs: Vec<f64> = (0..n).map(|k| cr(p[k], p[(k + 1) % n])).collect();
    if signs.iter().all(|s| *s > 0.0) || signs.iter().all(|s| *s < 0.0) {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for k in 0..n {
        let (a, b) = (p[k], p[(k + 1) % n]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 > 0.0 { (-(a[0] * d[0] + a[1] * d[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
        best = best.min((a[0] + t * d[0]).hypot(a[1] + t * d[1]));
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn triangle_pieces_sum_to_polygon_and_disk() {
        // A square of half-side 2 around a unit disk holds the whole disk; a square of half-side 0.5 lies inside it.
        for (h, want) in [(2.0, PI), (0.5, 1.0)] {
            let sq = [[-h, -h], [h, -h], [h, h], [-h, h]];
            let a: f64 = (0..4).map(|k| triangle_in_disk(sq[k], sq[(k + 1) % 4], 1.0)).sum();
            assert!((a - want).abs() < 1e-15, "{a} vs {want}");
        }
    }

    #[test]
    fn box_cut_by_a_chord_gives_the_segment_volume() {
        // Box [-2, 2]² x [0, 3] around a cylinder of radius 1.5 whose axis is offset by (0.3, -0.2) from the
        // particle, cut by x <= 0.5: inside the cylinder this is a disk segment times the height,
        // A = R² acos(x0/R) ... complemented: area of {x - 0.3 <= 0.2} in the disk = πR² - (R² acos(d/R) - d √(R² - d²)).
        let mut c = Cell::default();
        c.init_box([-2.0, -2.0, 0.0], [2.0, 2.0, 3.0], [0, 1, 2, 3, 4, 5]);
        c.cut([1.0, 0.0, 0.0], 0.5, 9);
        let w = Wall { ax: 0.3, ay: -0.2, r: 1.5 };
        let d: f64 = 0.2;
        let seg = w.r * w.r * (d / w.r).acos() - d * (w.r * w.r - d * d).sqrt();
        let want = (PI * w.r * w.r - seg) * 3.0;
        let v = volume_inside(&c, &w);
        assert!((v - want).abs() < 1e-13 * want, "{v} vs {want}");
        // Faces: bottom, top, the cut plane, the wall (the box sides lie outside the cylinder).
        assert_eq!(faces_inside(&c, &w, 6, 1e-9), 4);
    }

    #[test]
    fn slanted_cut_through_the_wall_matches_brute_force() {
        // A tilted plane crossing the cylinder: its slice line sweeps across the circle, including tangency
        // heights, the case the u² substitution is for. Brute force: the slice area on 40,000 heights (midpoint
        // rule, error ~1e-9 of the volume), against the exact slices integrated piecewise.
        let mut c = Cell::default();
        c.init_box([-2.0, -2.0, -1.0], [2.0, 2.0, 1.0], [0, 1, 2, 3, 4, 5]);
        let n = [0.8, 0.1, 0.6];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) as f64;
        let n = [n[0] / l.sqrt(), n[1] / l.sqrt(), n[2] / l.sqrt()];
        c.cut(n, 0.3, 9);
        let w = Wall { ax: 0.1, ay: 0.05, r: 1.2 };
        let normals = c.face_normals();
        let m = 40_000;
        let brute: f64 = c.volume()
            - (0..m).map(|k| slice_outside(&c, &normals, &w, -1.0 + (k as f64 + 0.5) * 2.0 / m as f64) * 2.0 / m as f64).sum::<f64>();
        let v = volume_inside(&c, &w);
        assert!((v - brute).abs() < 1e-8 * v, "{v} vs {brute}");
        assert!(v < c.volume() && v < PI * w.r * w.r * 2.0);
    }
}
