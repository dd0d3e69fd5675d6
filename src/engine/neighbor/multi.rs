//! `neighbor ... multi`: LAMMPS's lists by collections (`nbin_multi.cpp`, `nstencil_half_multi_*.cpp`,
//! `npair_half_size_multi_newton.cpp`, `..._newton_tri.cpp`, `..._newtoff.cpp`), chosen once per run.
//!
//! Two steps. The pairs are found with a cell grid per collection, each sized by that collection's own largest
//! particle, so a few huge grains do not make the whole box one cell (an atom looks into its own collection's cells
//! and those of the collections of larger grains). Then each pair goes to the row LAMMPS stores it in and each row
//! is put in LAMMPS's order: collection by collection, in each the stencil's bins of that collection's own grid
//! (`NBinMulti::setup_bins`, half its own cutoff) by increasing bin index, in each bin its owned atoms by index and
//! then its ghost atoms in the order `CommBrick::borders` made them. That order decides how each force sum rounds.

use super::{shift_of, Cand, Domain, Keyed, LammpsBins, MultiPlan, Neighbor, Vec3, NO_SHIFT};
use crate::engine::atoms::Atoms;

/// Where a pair sorts in the list: its row, then the partner's collection, its bin in that collection's grid by
/// (z, y, x) and its place among a bin's ghosts (`ghost_rank`).
type RowKey = (u32, usize, i64, i64, i64, (u8, u8, u8));

/// A collection's cells for finding pairs: counts per axis, each atom by cell (counting sort, index order).
struct Cells {
    nb: [usize; 3],
    first: Vec<usize>,
    atoms: Vec<u32>,
}

impl Neighbor {
    /// The multi list, rows and order as LAMMPS's, into `row_len` and `ordered` (`Neighbor::build`'s buffers).
    pub(super) fn multi_rows(&self, atoms: &Atoms, domain: &Domain, plan: &MultiPlan, row_len: &mut Vec<usize>, ordered: &mut Vec<Keyed>) {
        let n = atoms.len();
        let coll: Vec<usize> = (0..n).map(|i| plan.collection(atoms.kind[i], atoms.radius[i])).collect();
        let mut cands = Vec::new();
        if self.pair_active && n > 0 {
            self.multi_pairs(atoms, domain, &coll, plan.cutsq.len(), &mut cands);
        }
        // The ghost positions as LAMMPS's borders makes them (a tilted box's from fractional coordinates).
        let image = |j: u32, s: u8| -> Vec3 {
            match (&self.list.images, s) {
                (_, NO_SHIFT) => atoms.x[j as usize],
                (Some(im), _) => im.position(&atoms.x, j as usize, s),
                (None, _) => atoms.x[j as usize] + self.list.shifts[s as usize],
            }
        };
        let nc = plan.cutsq.len();
        // The user's bin size goes to the collection of the smallest cutoff only (the first of equals).
        let cmin = (0..nc).fold(0, |m, c| if plan.cutsq[c][c] < plan.cutsq[m][m] { c } else { m });
        let bins: Vec<LammpsBins> =
            (0..nc).map(|c| LammpsBins::new(domain, plan.cutsq[c][c].sqrt(), if c == cmin { self.settings.binsize } else { 0.0 })).collect();
        let later = |b: &[i64; 3], a: &[i64; 3]| (b[2], b[1], b[0]) > (a[2], a[1], a[0]);
        // `npair_half_size_multi_newton_tri`: j is i's when above it by (z, y, x), ties to the higher index (a
        // ghost's is above every owned one).
        let above = |xj: &Vec3, xi: &Vec3, tie: bool| match (xj[2], xj[1], xj[0]).partial_cmp(&(xi[2], xi[1], xi[0])) {
            Some(std::cmp::Ordering::Greater) => true,
            Some(std::cmp::Ordering::Equal) => tie,
            _ => false,
        };
        let tilted = domain.triclinic;
        // Each kept pair as (row, partner, image).
        let mut kept: Vec<(u32, u32, u8)> = Vec::with_capacity(cands.len());
        for c in &cands {
            let (i, j, s) = (c.i, c.j, c.s);
            if !self.newton {
                // `..._newtoff`: an in-box pair in the lower index's row, an image pair in both.
                kept.push((i, j, s));
                continue;
            }
            let (ci, cj) = (coll[i as usize], coll[j as usize]);
            let (qi, qj) = (plan.cutsq[ci][ci], plan.cutsq[cj][cj]);
            let xi = atoms.x[i as usize];
            let xj = image(j, s);
            // The collection of the smaller cutoff looks through a full stencil of the other's bins, the larger
            // one at none of the smaller's; equal cutoffs share a half stencil.
            let mine = if qi != qj {
                qi < qj
            } else if tilted {
                above(&xj, &xi, s != NO_SHIFT || j > i)
            } else {
                // `..._newton`: the upper half stencil decides by bin; in the own bin an owned partner of higher
                // index is i's, a ghost one when above it by (z, y, x), ties included.
                let (bi, bj) = (bins[cj].coord(&xi), bins[cj].coord(&xj));
                if bi != bj {
                    later(&bj, &bi)
                } else {
                    s != NO_SHIFT && above(&xj, &xi, true) || s == NO_SHIFT && j > i
                }
            };
            if mine {
                kept.push((i, j, s));
            } else if s == NO_SHIFT {
                // An in-box pair not i's is j's; an image pair not i's is a candidate from j's side already.
                kept.push((j, i, NO_SHIFT));
            }
        }
        // Within a bin, owned atoms come first, then ghosts in borders' order: swap by swap (x, y, z; in each the
        // +1 images then the -1 ones), each swap scanning the owned atoms then the earlier ghosts by index.
        let ghost_rank = |s: u8| -> (u8, u8, u8) {
            let e = shift_of(s);
            let code = |k: usize| if e[k] == 0 || !domain.imaged(k) { 0 } else if e[k] > 0 { 1 } else { 2 };
            (code(2), code(1), code(0))
        };
        let mut keyed: Vec<(RowKey, u32, u8)> = kept
            .iter()
            .map(|&(i, j, s)| {
                let c = coll[j as usize];
                let b = bins[c].coord(&image(j, s));
                ((i, c, b[2], b[1], b[0], ghost_rank(s)), j, s)
            })
            .collect();
        keyed.sort_unstable_by_key(|&(k, j, s)| (k, j, s));
        row_len.clear();
        row_len.resize(n, 0);
        ordered.clear();
        for &((i, ..), j, s) in &keyed {
            row_len[i as usize] += 1;
            ordered.push(Keyed { key: [0; 3], j, s, i });
        }
    }

    /// Every pair within its two radii plus the skin, as `find_pairs` gives them (an in-box pair once as (lower,
    /// higher index), an image pair from both sides, each side tested with its own arithmetic), found in one cell
    /// grid per collection: cells of at least twice its largest radius plus the skin, so an atom of a collection of
    /// grains no larger finds every partner of this collection in the 27 cells around it.
    fn multi_pairs(&self, atoms: &Atoms, domain: &Domain, coll: &[usize], nc: usize, out: &mut Vec<Cand>) {
        let skin = self.settings.skin;
        let n = atoms.len();
        let mut rmax = vec![0.0f64; nc];
        let mut members = vec![0usize; nc];
        for i in 0..n {
            rmax[coll[i]] = rmax[coll[i]].max(atoms.radius[i]);
            members[coll[i]] += 1;
        }
        let tilted = domain.triclinic;
        let h_inv = domain.h_inv();
        let prd = domain.prd();
        // A tilted box is binned in fractional coordinates, each cell at least its size thick across (the box's
        // width between opposite faces: 1 / |row k of h_inv|).
        let across = if tilted {
            let w = |a: f64, b: f64, c: f64| 1.0 / (a * a + b * b + c * c).sqrt();
            Vec3::new(w(h_inv[0], h_inv[5], h_inv[4]), w(0.0, h_inv[1], h_inv[3]), w(0.0, 0.0, h_inv[2]))
        } else {
            prd
        };
        let frac = |x: &Vec3| if tilted { super::super::domain::x2lamda(&h_inv, &domain.lo, x) } else { Vec3::zeros() };
        let cell_of = |x: &Vec3, nb: &[usize; 3]| -> [usize; 3] {
            let l = frac(x);
            std::array::from_fn(|k| {
                let c = if tilted { (l[k] * nb[k] as f64).floor() } else { ((x[k] - domain.lo[k]) / prd[k] * nb[k] as f64).floor() };
                (c.max(0.0) as usize).min(nb[k] - 1)
            })
        };
        let index = |c: &[usize; 3], nb: &[usize; 3]| (c[2] * nb[1] + c[1]) * nb[0] + c[0];
        let grids: Vec<Cells> = (0..nc)
            .map(|c| {
                let size = (2.0 * rmax[c] + skin).max(1e-300);
                let mut nb: [usize; 3] = std::array::from_fn(|k| if k < domain.dimension { ((across[k] / size).floor() as usize).max(1) } else { 1 });
                // Larger cells find the same pairs: keep the grid no larger than a few cells per member.
                let cap = 4 * members[c] + 64;
                while nb[0] * nb[1] * nb[2] > cap {
                    let k = (0..3).max_by_key(|&k| nb[k]).unwrap_or(0);
                    nb[k] = nb[k].div_ceil(2);
                }
                let cells = nb[0] * nb[1] * nb[2];
                let mut first = vec![0usize; cells + 1];
                let home: Vec<(u32, usize)> =
                    (0..n).filter(|&i| coll[i] == c).map(|i| (i as u32, index(&cell_of(&atoms.x[i], &nb), &nb))).collect();
                for &(_, b) in &home {
                    first[b + 1] += 1;
                }
                for b in 0..cells {
                    first[b + 1] += first[b];
                }
                let mut fill = first.clone();
                let mut by_cell = vec![0u32; home.len()];
                for &(i, b) in &home {
                    by_cell[fill[b]] = i;
                    fill[b] += 1;
                }
                Cells { nb, first, atoms: by_cell }
            })
            .collect();
        let image = |j: usize, s: u8| -> Vec3 {
            match &self.list.images {
                Some(im) if s != NO_SHIFT => im.position(&atoms.x, j, s),
                _ => atoms.x[j] + self.list.shifts[s as usize],
            }
        };
        let excluding = !self.settings.exclude.is_empty();
        let near = |i: usize, j: usize, s: u8| {
            if excluding && self.settings.excluded(atoms.kind[i], atoms.kind[j]) {
                return false;
            }
            let (xi, xj) = (atoms.x[i], if s == NO_SHIFT { atoms.x[j] } else { image(j, s) });
            let dx = xi[0] - xj[0];
            let dy = xi[1] - xj[1];
            let dz = xi[2] - xj[2];
            let rsq = dx * dx + dy * dy + dz * dz;
            let cut = atoms.radius[i] + atoms.radius[j] + skin;
            rsq <= cut * cut
        };
        // An atom looks into its own collection's cells and those of collections of larger grains (ties by
        // collection index), so each pair of collections is searched from one side.
        let larger = |a: usize, b: usize| (rmax[b], b) > (rmax[a], a);
        for (i, &ci) in coll.iter().enumerate() {
            for (cj, g) in grids.iter().enumerate() {
                if cj != ci && !larger(ci, cj) || g.atoms.is_empty() {
                    continue;
                }
                let home = cell_of(&atoms.x[i], &g.nb);
                for d in 0..27u8 {
                    let off = shift_of(d);
                    let mut cell = [0usize; 3];
                    let mut sh = [0i32; 3];
                    let mut inside = true;
                    for k in 0..3 {
                        let c = home[k] as i64 + off[k] as i64;
                        let nbk = g.nb[k] as i64;
                        if (0..nbk).contains(&c) {
                            cell[k] = c as usize;
                        } else if domain.imaged(k) {
                            // Wrapping to the far side means the partner's image across the face.
                            let (c, s) = if c < 0 { (c + nbk, -1) } else { (c - nbk, 1) };
                            cell[k] = c as usize;
                            sh[k] = s;
                        } else {
                            inside = false;
                        }
                    }
                    if !inside {
                        continue;
                    }
                    let s = super::shift_index(sh);
                    let b = index(&cell, &g.nb);
                    for &j in &g.atoms[g.first[b]..g.first[b + 1]] {
                        let j = j as usize;
                        if s == NO_SHIFT {
                            // In-box: once, from the lower index when both search each other.
                            if (cj != ci || i < j) && j != i && near(i, j, s) {
                                out.push(Cand { i: i.min(j) as u32, j: i.max(j) as u32, s });
                            }
                            continue;
                        }
                        if near(i, j, s) {
                            out.push(Cand { i: i as u32, j: j as u32, s });
                        }
                        // The other side, when j does not search i's collection.
                        let back = 26 - s;
                        if cj != ci && near(j, i, back) {
                            out.push(Cand { i: j as u32, j: i as u32, s: back });
                        }
                    }
                }
            }
        }
    }
}
