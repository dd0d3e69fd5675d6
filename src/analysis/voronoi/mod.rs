//! Voronoi and radical (Laguerre) cells of a packing, per particle: volume and number of faces, as LAMMPS's
//! `compute voronoi/atom` (`src/VORONOI/compute_voronoi_atom.cpp`, which calls voro++) reports them, but truly
//! periodic along periodic axes (LAMMPS pads a non-periodic container instead; docs/lammps-semantics.md, "Voronoi
//! cells").
//!
//! Each cell is built on its own (voro++'s approach, our code): start from the container's box around the
//! particle (the box faces on non-periodic axes, the planes halfway to the particle's own periodic images on
//! periodic ones), cut by a vertical cylinder wall if there is one, then by the planes of the neighbours taken
//! from a cell grid in shells of increasing distance, until no unvisited neighbour can reach the cell: a plane at
//! distance s from the particle cuts only if some vertex is farther than s, and for a neighbour at distance D the
//! radical plane is at s = (D² + r_i² - r_j²) / 2D ≥ (D² - (r_max² - r_i²)) / 2D. The same bound, with D the
//! distance to a bin, skips most bins of the wide shells that the tall cells under an empty lid need.
//!
//! The cylinder wall is curved: 16 tangent planes around the axis bound the cells (they contain the cylinder, so
//! they change nothing inside it), and the volume and faces of a cell that reaches the wall are those of its part
//! inside the cylinder, computed exactly by `cylinder` (slices integrated over height).

pub mod cell;
pub mod cylinder;

use cell::{Cell, Cut};
use rayon::prelude::*;

#[derive(Debug, thiserror::Error)]
pub enum VoronoiError {
    #[error("particles {i} and {j} (0-based rows) are at the same position {pos:?}")]
    Coincident { i: usize, j: usize, pos: [f64; 3] },
    #[error("the container is empty or inverted: lo {lo:?}, hi {hi:?}")]
    BadContainer { lo: [f64; 3], hi: [f64; 3] },
    #[error("particle {i} (0-based row) at {pos:?} is outside the cylinder wall of radius {r}")]
    OutsideCylinder { i: usize, pos: [f64; 3], r: f64 },
    #[error("the cell of particle {i} (0-based row) at {pos:?} still reaches {reach:e} after {bins} bins were searched: the box ({lengths:?}) is too elongated for its particles to bound the cells")]
    Unbounded { i: usize, pos: [f64; 3], reach: f64, bins: u64, lengths: [f64; 3] },
}

/// A vertical cylinder wall `(x - cx)² + (y - cy)² <= r²`.
pub use crate::analysis::summary::VerticalCylinder;

/// Where the cells live.
#[derive(Debug, Clone, PartialEq)]
pub struct Container {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub periodic: [bool; 3],
    pub cylinder: Option<VerticalCylinder>,
}

impl Container {
    pub fn new(lo: [f64; 3], hi: [f64; 3], periodic: [bool; 3]) -> Self {
        Container { lo, hi, periodic, cylinder: None }
    }

    /// The volume the cells tile (the box, or its intersection with the cylinder if that lies inside the box).
    pub fn volume(&self) -> f64 {
        let l: Vec<f64> = (0..3).map(|a| self.hi[a] - self.lo[a]).collect();
        match self.cylinder {
            Some(c) => std::f64::consts::PI * c.r * c.r * l[2],
            None => l[0] * l[1] * l[2],
        }
    }
}

/// Per-particle result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellInfo {
    pub volume: f64,
    pub faces: u32,
}

/// Labels of the planes: box walls 0..6, the cylinder 6, neighbours `FIRST_NEIGHBOUR + j`.
const WALL_CYL: u32 = 6;
const FIRST_NEIGHBOUR: u32 = 8;

/// Bins of the particles over the container, periodic where the container is.
struct Grid {
    n: [i64; 3],
    h: [f64; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    fn new(pos: &[[f64; 3]], c: &Container) -> Self {
        let l = [c.hi[0] - c.lo[0], c.hi[1] - c.lo[1], c.hi[2] - c.lo[2]];
        // About 2 particles per bin.
        let target = (l[0] * l[1] * l[2] / (pos.len().max(1) as f64) * 2.0).cbrt();
        let mut n = [1i64; 3];
        let mut h = [0.0; 3];
        for a in 0..3 {
            n[a] = ((l[a] / target).floor() as i64).clamp(1, 1 << 10);
        }
        // The spacing assumes the particles fill the box; 64 of them in a box 4e15 x 4 x 6e15 would get a million
        // bins, and the search's cap (27 visits per bin) would let one cell visit 28 million of them. At most 8
        // bins per particle (coarser along the longest axes) keeps every cap proportional to the input.
        let most = 8 * pos.len().max(1) as i64;
        while n[0] * n[1] * n[2] > most {
            let a = (0..3).max_by_key(|&a| n[a]).unwrap_or(0);
            n[a] = (n[a] / 2).max(1);
        }
        for a in 0..3 {
            h[a] = l[a] / n[a] as f64;
        }
        let nb = (n[0] * n[1] * n[2]) as usize;
        let mut count = vec![0u32; nb + 1];
        let bins: Vec<usize> = pos.iter().map(|p| Self::bin_of(&n, &h, c, p)).collect();
        for &b in &bins {
            count[b + 1] += 1;
        }
        for b in 0..nb {
            count[b + 1] += count[b];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; pos.len()];
        for (i, &b) in bins.iter().enumerate() {
            items[fill[b] as usize] = i as u32;
            fill[b] += 1;
        }
        Grid { n, h, start: count, items }
    }

    fn coords(n: &[i64; 3], h: &[f64; 3], c: &Container, p: &[f64; 3]) -> [i64; 3] {
        let mut b = [0i64; 3];
        for a in 0..3 {
            b[a] = (((p[a] - c.lo[a]) / h[a]).floor() as i64).clamp(0, n[a] - 1);
        }
        b
    }

    fn bin_of(n: &[i64; 3], h: &[f64; 3], c: &Container, p: &[f64; 3]) -> usize {
        let b = Self::coords(n, h, c, p);
        ((b[2] * n[1] + b[1]) * n[0] + b[0]) as usize
    }
}

/// Cells of all particles. `radii` switches to the radical (power) tessellation. Positions on periodic axes
/// are wrapped into the box first; on other axes a particle slightly outside the box is fine (its cell is clipped
/// by the box like the others).
pub fn compute_cells(pos: &[[f64; 3]], radii: Option<&[f64]>, c: &Container) -> Result<Vec<CellInfo>, VoronoiError> {
    if (0..3).any(|a| !(c.hi[a] > c.lo[a])) {
        return Err(VoronoiError::BadContainer { lo: c.lo, hi: c.hi });
    }
    let l = [c.hi[0] - c.lo[0], c.hi[1] - c.lo[1], c.hi[2] - c.lo[2]];
    let pos: Vec<[f64; 3]> = pos
        .iter()
        .map(|p| {
            let mut q = *p;
            for a in 0..3 {
                if c.periodic[a] {
                    q[a] = c.lo[a] + (q[a] - c.lo[a]).rem_euclid(l[a]);
                    if q[a] >= c.hi[a] {
                        q[a] = c.lo[a];
                    }
                }
            }
            q
        })
        .collect();
    if let Some(cy) = c.cylinder {
        for (i, p) in pos.iter().enumerate() {
            if (p[0] - cy.cx).hypot(p[1] - cy.cy) > cy.r {
                return Err(VoronoiError::OutsideCylinder { i, pos: *p, r: cy.r });
            }
        }
    }
    let grid = Grid::new(&pos, c);
    let r2max = radii.map_or(0.0, |r| r.iter().map(|r| r * r).fold(0.0, f64::max));
    (0..pos.len())
        .into_par_iter()
        .map_init(|| (Cell::default(), Vec::new()), |(cell, cand), i| build_cell(i, &pos, radii, r2max, c, &grid, cell, cand))
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn build_cell(
    i: usize,
    pos: &[[f64; 3]],
    radii: Option<&[f64]>,
    r2max: f64,
    c: &Container,
    g: &Grid,
    cell: &mut Cell,
    cand: &mut Vec<(f64, u32, [f64; 3])>,
) -> Result<CellInfo, VoronoiError> {
    let p = pos[i];
    let l = [c.hi[0] - c.lo[0], c.hi[1] - c.lo[1], c.hi[2] - c.lo[2]];
    let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
    for a in 0..3 {
        if c.periodic[a] {
            lo[a] = -0.5 * l[a];
            hi[a] = 0.5 * l[a];
        } else {
            lo[a] = c.lo[a] - p[a];
            hi[a] = c.hi[a] - p[a];
        }
    }
    cell.init_box(lo, hi, [0, 1, 2, 3, 4, 5]);
    let ri2 = radii.map_or(0.0, |r| r[i] * r[i]);
    if let Some(cy) = c.cylinder {
        for k in 0..16 {
            let phi = 2.0 * std::f64::consts::PI * k as f64 / 16.0;
            cut_tangent(cell, cy, p, phi);
        }
    }
    let bi = Grid::coords(&g.n, &g.h, c, &p);
    let hmin = g.h.iter().copied().fold(f64::INFINITY, f64::min);
    let mut emptied = false;
    let mut k: i64 = 0;
    // The shells' count comes from the input: in a periodic box 4 wide and 4e20 long around 64 atoms, cells reach
    // 2e20 and the bound below ends the search only after 1e20 shells of 4-wide bins (a hang). A cell bounded by
    // the box needs each bin at most once per neighbouring image (27 per bin); beyond that the box is refused.
    let cap = 27 * (g.start.len() as u64) + 100_000;
    let mut visited: u64 = 0;
    'shells: loop {
        // Offsets whose largest component is k, within range on non-periodic axes.
        let mut range = [(0i64, 0i64); 3];
        let mut more = false;
        for a in 0..3 {
            range[a] = if c.periodic[a] { (-k, k) } else { ((-k).max(-bi[a]), k.min(g.n[a] - 1 - bi[a])) };
            // Will a later shell still find bins along this axis?
            more |= c.periodic[a] || -(k + 1) >= -bi[a] || k < g.n[a] - 1 - bi[a];
        }
        cand.clear();
        let delta = r2max - ri2;
        // The cell only shrinks, so the reach it has now bounds every later test.
        let reach = cell.max_radius_sq().sqrt();
        for dz in range[2].0..=range[2].1 {
            for dy in range[1].0..=range[1].1 {
                // Only the shell's surface: inside it, just the two ends of each x row (if in range).
                let (x0, x1) = range[0];
                let full_row = dz.abs() == k || dy.abs() == k;
                let ends = [-k, k];
                let row: &mut dyn Iterator<Item = i64> = if full_row {
                    &mut (x0..=x1)
                } else {
                    &mut ends.iter().copied().filter(|dx| (x0..=x1).contains(dx))
                };
                for dx in row {
                    visited += 1;
                    if visited > cap {
                        return Err(VoronoiError::Unbounded { i, pos: p, reach, bins: visited, lengths: l });
                    }
                    let d = [dx, dy, dz];
                    let mut b = [0i64; 3];
                    let mut shift = [0.0; 3];
                    // Nearest distance from the particle to the bin (an edge bin of a walled axis also holds the
                    // particles beyond the wall): in a tall shell most bins are out of the cell's reach.
                    let mut gap2 = 0.0;
                    for a in 0..3 {
                        let t = bi[a] + d[a];
                        b[a] = t.rem_euclid(g.n[a]);
                        shift[a] = t.div_euclid(g.n[a]) as f64 * l[a];
                        let open_lo = !c.periodic[a] && t == 0;
                        let open_hi = !c.periodic[a] && t == g.n[a] - 1;
                        let below = c.lo[a] + t as f64 * g.h[a] - p[a];
                        let above = p[a] - (c.lo[a] + (t + 1) as f64 * g.h[a]);
                        let gap = if below > 0.0 && !open_lo {
                            below
                        } else if above > 0.0 && !open_hi {
                            above
                        } else {
                            0.0
                        };
                        // Margin for the rounding of the binning (a particle on a bin boundary).
                        let gap = (gap - 1e-9 * g.h[a]).max(0.0);
                        gap2 += gap * gap;
                    }
                    if gap2 > 0.0 && (gap2 - delta) / (2.0 * gap2.sqrt()) > reach {
                        continue;
                    }
                    let bin = ((b[2] * g.n[1] + b[1]) * g.n[0] + b[0]) as usize;
                    for &j in &g.items[g.start[bin] as usize..g.start[bin + 1] as usize] {
                        let q = pos[j as usize];
                        let rel = [q[0] + shift[0] - p[0], q[1] + shift[1] - p[1], q[2] + shift[2] - p[2]];
                        let d2 = rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2];
                        if j as usize == i && shift == [0.0; 3] {
                            continue;
                        }
                        if d2 == 0.0 {
                            return Err(VoronoiError::Coincident { i, j: j as usize, pos: p });
                        }
                        if (d2 - delta) / (2.0 * d2.sqrt()) > reach {
                            continue;
                        }
                        cand.push((d2, j, rel));
                    }
                }
            }
        }
        cand.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut rmax = reach;
        for &(d2, j, rel) in cand.iter() {
            let dist = d2.sqrt();
            if (d2 - delta) / (2.0 * dist) > rmax {
                break; // neither this nor any farther candidate can reach the cell
            }
            let rj2 = radii.map_or(0.0, |r| r[j as usize] * r[j as usize]);
            let s = (d2 + ri2 - rj2) / (2.0 * dist);
            if s >= rmax {
                continue;
            }
            let n = [rel[0] / dist, rel[1] / dist, rel[2] / dist];
            match cell.cut(n, s, FIRST_NEIGHBOUR + j) {
                Cut::Emptied => {
                    emptied = true;
                    break 'shells;
                }
                Cut::Cut => rmax = cell.max_radius_sq().sqrt(),
                Cut::Unchanged => {}
            }
        }
        if !more {
            break;
        }
        // Anything not yet seen is at least k·h away.
        let dmin = k as f64 * hmin;
        if dmin > 0.0 && (dmin * dmin - delta) / (2.0 * dmin) > rmax {
            break;
        }
        k += 1;
    }
    if emptied {
        return Ok(CellInfo { volume: 0.0, faces: 0 });
    }
    if let Some(cy) = c.cylinder {
        let wall = cylinder::Wall { ax: cy.cx - p[0], ay: cy.cy - p[1], r: cy.r };
        // A cell poking out by less than 1e-12 R keeps its polyhedral volume (the sliver is ~1e-12 of a cell);
        // faces count only if they reach 1e-9 R into the cylinder (or the cell 1e-9 R out of it).
        if wall.reached_by(cell, 1e-12) {
            let volume = cylinder::volume_inside(cell, &wall);
            return Ok(CellInfo { volume, faces: cylinder::faces_inside(cell, &wall, WALL_CYL, 1e-9) as u32 });
        }
    }
    Ok(CellInfo { volume: cell.volume(), faces: cell.face_count() as u32 })
}

/// Cuts by the plane tangent to the cylinder at angle `phi`.
fn cut_tangent(cell: &mut Cell, cy: VerticalCylinder, p: [f64; 3], phi: f64) -> Cut {
    let n = [phi.cos(), phi.sin(), 0.0];
    let s = cy.r - (n[0] * (p[0] - cy.cx) + n[1] * (p[1] - cy.cy));
    cell.cut(n, s, WALL_CYL)
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn random_points(n: usize, l: [f64; 3], seed: u64) -> Vec<[f64; 3]> {
        let mut s = seed;
        let mut rnd = move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n).map(|_| [rnd() * l[0], rnd() * l[1], rnd() * l[2]]).collect()
    }

    #[test]
    fn cells_tile_walled_and_periodic_boxes() {
        // The sum of the cell volumes is the container volume up to rounding (1e-9 relative is ~1e5 times the
        // double rounding of a few hundred cells of ~50 faces).
        for periodic in [[false; 3], [true; 3], [true, true, false]] {
            let l = [1.0, 1.3, 0.7];
            let pts = random_points(300, l, 7);
            let radii: Vec<f64> = (0..300).map(|k| 0.02 + 0.03 * ((k * 37 % 11) as f64 / 10.0)).collect();
            let c = Container::new([0.0; 3], l, periodic);
            for rad in [None, Some(radii.as_slice())] {
                let cells = compute_cells(&pts, rad, &c).unwrap();
                let sum: f64 = cells.iter().map(|c| c.volume).sum();
                assert!((sum - c.volume()).abs() < 1e-9 * c.volume(), "{periodic:?} {}: {sum}", rad.is_some());
                assert!(cells.iter().all(|c| c.volume > 0.0 && c.faces >= 4));
            }
        }
    }

    #[test]
    fn particles_just_outside_a_wall_still_tile_the_box() {
        // A dump's `m`/`s` axes can hold a grain slightly beyond the box face it was written with; it is binned
        // into the edge bin, which the neighbour search treats as reaching past the wall. The cells still tile the
        // box (same 1e-9 as above) and none is empty. (Taking the edge bin as bounded happens to give the same
        // cells here too: the cells themselves stay inside the box; the open edge is the bound we can prove.)
        let l = [1.0, 1.0, 2.0];
        let mut pts = random_points(400, l, 21);
        pts[0][2] = -0.01;
        pts[1][2] = 2.003;
        pts[2][1] = 1.002;
        let c = Container::new([0.0; 3], l, [true, false, false]);
        let cells = compute_cells(&pts, None, &c).unwrap();
        let sum: f64 = cells.iter().map(|c| c.volume).sum();
        assert!((sum - c.volume()).abs() < 1e-9 * c.volume(), "{sum}");
        assert!(cells.iter().all(|c| c.volume > 0.0 && c.faces >= 4));
    }

    #[test]
    fn simple_cubic_lattice_cells_are_cubes() {
        let mut pts = vec![];
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..4 {
                    pts.push([i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5]);
                }
            }
        }
        let c = Container::new([0.0; 3], [4.0; 3], [true; 3]);
        for cell in compute_cells(&pts, None, &c).unwrap() {
            assert!((cell.volume - 1.0).abs() < 1e-12);
            assert_eq!(cell.faces, 6);
        }
    }

    #[test]
    fn radical_planes_follow_the_radii() {
        // Two particles on a line in a unit periodic box... walled box: plane where |x-a|²-ra² = |x-b|²-rb².
        // a at x=0.25 (r=0.1), b at x=0.75 (r=0.3): plane at x = 0.5 - (0.09-0.01)/(2·0.5) = 0.42.
        let c = Container::new([0.0; 3], [1.0; 3], [false; 3]);
        let cells = compute_cells(&[[0.25, 0.5, 0.5], [0.75, 0.5, 0.5]], Some(&[0.1, 0.3]), &c).unwrap();
        assert!((cells[0].volume - 0.42).abs() < 1e-14 && (cells[1].volume - 0.58).abs() < 1e-14, "{cells:?}");
        assert_eq!(cells[0].faces, 6);
    }

    #[test]
    fn cylinder_cells_tile_the_cylinder() {
        // The wall cells are integrated exactly (to ~1e-14 each), so the cells tile the cylinder to 1e-9 like the
        // boxes; and every cell has at least 4 faces.
        let (r, h) = (2.0, 1.5);
        let pts: Vec<[f64; 3]> = random_points(2000, [2.0 * r, 2.0 * r, h], 3)
            .into_iter()
            .map(|p| [p[0] - r, p[1] - r, p[2]])
            .filter(|p| p[0].hypot(p[1]) < r)
            .collect();
        let mut c = Container::new([-r, -r, 0.0], [r, r, h], [false; 3]);
        c.cylinder = Some(VerticalCylinder { cx: 0.0, cy: 0.0, r });
        let cells = compute_cells(&pts, None, &c).unwrap();
        let sum: f64 = cells.iter().map(|c| c.volume).sum();
        let want = std::f64::consts::PI * r * r * h;
        assert!((sum - want).abs() < 1e-9 * want, "{sum} vs {want}");
        assert!(cells.iter().all(|c| c.volume > 0.0 && c.faces >= 4));
    }

    #[test]
    fn cells_in_a_cylinder_split_by_a_plane() {
        // One particle on the axis: its cell is the whole cylinder (3 faces). Two particles on a diameter, at
        // x = -0.9 and x = 0.5 from the axis: the bisector x = -0.2 splits the disk into two segments, each cell
        // is a segment times the height (R² acos(d/R) - d √(R² - d²), d = 0.2), with 4 faces.
        let (r, h): (f64, f64) = (1.5, 2.0);
        let mut c = Container::new([-r, -r, 0.0], [r, r, h], [false; 3]);
        c.cylinder = Some(VerticalCylinder { cx: 0.0, cy: 0.0, r });
        let one = compute_cells(&[[0.0, 0.0, 1.0]], None, &c).unwrap();
        let full = std::f64::consts::PI * r * r * h;
        assert!((one[0].volume - full).abs() < 1e-13 * full, "{:?}", one[0]);
        assert_eq!(one[0].faces, 3);
        let two = compute_cells(&[[-0.9, 0.0, 0.7], [0.5, 0.0, 0.7]], None, &c).unwrap();
        let d: f64 = 0.2;
        let small = (r * r * (d / r).acos() - d * (r * r - d * d).sqrt()) * h;
        // The bisector is x = -0.2, so the first cell is the smaller segment beyond x = -0.2.
        let want = [small, full - small];
        for k in 0..2 {
            assert!((two[k].volume - want[k]).abs() < 1e-13 * full, "cell {k}: {:?} vs {}", two[k], want[k]);
            assert_eq!(two[k].faces, 4);
        }
    }
}
