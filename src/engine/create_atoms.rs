//! Where `create_atoms` puts atoms (`src/create_atoms.cpp`): the sites of a lattice inside the box (and
//! a region), a single point, or N random points, each kept only if it lies in the box as LAMMPS's
//! one-process sub-domain test sees it. The caller adds the atoms; this module only places them.

use super::domain::Domain;
use super::lattice::Lattice;
use super::random_park::RanPark;
use super::region::Region;
use super::Vec3;

/// LAMMPS shifts periodic sub-domain bounds by this fraction of the period so that a site exactly on
/// the upper periodic boundary is not created twice (it is the same as the site on the lower one).
const EPSILON: f64 = 1.0e-6;

/// The half-open box `[lo, hi)` a created atom must fall in (`sublo`/`subhi` on one process): in box coordinates,
/// or for a tilted box in fractional ones, [0, 1) (`sublo_lamda`), where LAMMPS's shift is `EPSILON` itself.
pub fn sub_box(domain: &Domain, shift_periodic: bool) -> (Vec3, Vec3) {
    let (mut lo, mut hi) = if domain.triclinic { (Vec3::zeros(), Vec3::repeat(1.0)) } else { (domain.lo, domain.hi) };
    if shift_periodic {
        for k in 0..3 {
            if domain.periodic(k) {
                let eps = if domain.triclinic { EPSILON } else { (domain.hi[k] - domain.lo[k]) * EPSILON };
                lo[k] -= eps;
                hi[k] -= 2.0 * eps;
            }
        }
    }
    (lo, hi)
}

/// Whether `x` (box coordinates) lies in `sub_box`'s `[lo, hi)`, taken to fractional coordinates in a tilted box.
fn in_box(domain: &Domain, x: &Vec3, lo: &Vec3, hi: &Vec3) -> bool {
    let c = if domain.triclinic { domain.x2lamda(x) } else { *x };
    (0..3).all(|k| c[k] >= lo[k] && c[k] < hi[k])
}

/// Bytes one created atom needs: its site while the sites are gathered, then its per-atom arrays.
fn bytes_per_site<Site>() -> u128 {
    (std::mem::size_of::<Site>() + super::atoms::Atoms::BYTES_PER_ATOM) as u128
}

/// Lattice sites in the box (and region), in LAMMPS's creation order: z slowest, then y, x, basis.
/// Returns the position and basis index of each, or the allocation error when even the atom arrays of every
/// site scanned would not fit in the memory available (`alloc::budget`).
pub fn lattice_sites(lattice: &Lattice, region: Option<&Region>, domain: &Domain) -> Result<Vec<(Vec3, usize)>, crate::engine::alloc::AllocError> {
    let (sublo, subhi) = sub_box(domain, true);
    // Bounding box to scan: the (unshifted) box, or a tilted box's bounding box (`Domain::bbox` of the fractional
    // box), cut down to the region's extent when it has one.
    let (mut blo, mut bhi) = if domain.triclinic { domain.bbox(&Vec3::zeros(), &Vec3::repeat(1.0)) } else { (domain.lo, domain.hi) };
    if let Some((rlo, rhi)) = region.and_then(|r| r.extent()) {
        for k in 0..3 {
            if rlo[k] > blo[k] {
                blo[k] = if rlo[k] > bhi[k] { bhi[k] } else { rlo[k] };
            }
            if rhi[k] < bhi[k] {
                bhi[k] = if rhi[k] < blo[k] { blo[k] } else { rhi[k] };
            }
        }
    }
    let mut lmin = [1.0e30f64; 3];
    let mut lmax = [-1.0e30f64; 3];
    for corner in 0..8 {
        let c = [
            if corner & 1 == 0 { blo[0] } else { bhi[0] },
            if corner & 2 == 0 { blo[1] } else { bhi[1] },
            if corner & 4 == 0 { blo[2] } else { bhi[2] },
        ];
        let l = lattice.box_to_lattice(c);
        for k in 0..3 {
            lmin[k] = lmin[k].min(l[k]);
            lmax[k] = lmax[k].max(l[k]);
        }
    }
    // Integer cell bounds with one cell of margin, as LAMMPS truncates towards zero.
    let bound = |v: f64, lo: bool| -> i64 {
        let t = v.clamp(-2.0e9, 2.0e9) as i64;
        if lo {
            t - 1 - i64::from(v < 0.0)
        } else {
            t + 1
        }
    };
    let (ilo, jlo, klo) = (bound(lmin[0], true), bound(lmin[1], true), bound(lmin[2], true));
    let (ihi, jhi, khi) = (bound(lmax[0], false), bound(lmax[1], false), bound(lmax[2], false));
    // The sites scanned bound those created (a region only removes some).
    let scanned = [(ilo, ihi), (jlo, jhi), (klo, khi)].iter().map(|&(a, b)| (b - a + 1).max(0) as u128).product::<u128>() * lattice.basis.len() as u128;
    crate::engine::alloc::budget(scanned * bytes_per_site::<(Vec3, usize)>(), "create_atoms:atoms")?;
    let mut out = Vec::new();
    for k in klo..=khi {
        for j in jlo..=jhi {
            for i in ilo..=ihi {
                for (m, b) in lattice.basis.iter().enumerate() {
                    let p = lattice.lattice_to_box([i as f64 + b[0], j as f64 + b[1], k as f64 + b[2]]);
                    let x = Vec3::new(p[0], p[1], p[2]);
                    if let Some(r) = region {
                        if !r.matches(&x) {
                            continue;
                        }
                    }
                    if in_box(domain, &x, &sublo, &subhi) {
                        out.push((x, m));
                    }
                }
            }
        }
    }
    Ok(out)
}

/// Number of lattice cells `lattice_sites` would scan, to refuse absurd requests before allocating.
pub fn lattice_cells(lattice: &Lattice, domain: &Domain) -> f64 {
    let a = lattice.box_to_lattice([domain.lo[0], domain.lo[1], domain.lo[2]]);
    let b = lattice.box_to_lattice([domain.hi[0], domain.hi[1], domain.hi[2]]);
    (0..3).map(|k| (b[k] - a[k]).abs() + 3.0).product()
}

/// `create_atoms single`: the point if it lies in the box. In a tilted box, a point `remapped` into it passes along
/// every periodic axis whatever its rounding (`CreateAtoms::add_single` sets such a fraction to 0 for the test).
pub fn single_site(x: Vec3, domain: &Domain, remapped: bool) -> Option<Vec3> {
    let (lo, hi) = sub_box(domain, false);
    if domain.triclinic && remapped {
        let mut l = domain.x2lamda(&x);
        for k in (0..3).filter(|&k| domain.periodic(k)) {
            if l[k] < 0.0 || l[k] >= 1.0 {
                l[k] = 0.0;
            }
        }
        return (0..3).all(|k| l[k] >= lo[k] && l[k] < hi[k]).then_some(x);
    }
    in_box(domain, &x, &lo, &hi).then_some(x)
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RandomSitesError {
    #[error("No overlap of box and region for create_atoms")]
    NoOverlap,
    #[error("create_atoms random found no point inside region {0} after {1} tries")]
    RegionMissed(String, u64),
    #[error(transparent)]
    Alloc(#[from] crate::engine::alloc::AllocError),
}

/// `create_atoms random N seed region`: uniform points in the box ∩ region extent, retried until inside
/// the region. The stream is `RanPark(seed)` with 30 numbers discarded, three per try, as LAMMPS.
/// LAMMPS loops forever on a region that holds no point; we give up after `max_tries` per atom.
/// `overlap`: (minimum centre distance to every existing and newly placed atom, attempts per atom): an
/// atom whose `maxtry` attempts all land too close is skipped (current LAMMPS's `overlap`/`maxtry`
/// keywords; the 29Sep2021 oracle has neither). Returns the sites and how many atoms were skipped.
pub fn random_sites(
    n: usize,
    seed: i32,
    region: Option<&Region>,
    domain: &Domain,
    max_tries: u64,
    overlap: Option<(f64, u64, &[Vec3])>,
) -> Result<(Vec<Vec3>, usize), RandomSitesError> {
    let mut rng = RanPark::new(seed);
    for _ in 0..30 {
        rng.uniform();
    }
    // A tilted box draws in its bounding box (`boxlo_bound`) and keeps only the points inside the box itself.
    let (mut lo, mut hi) = domain.bounds();
    let zmid = lo[2] + 0.5 * (hi[2] - lo[2]);
    if let Some((rlo, rhi)) = region.and_then(|r| r.extent()) {
        for k in 0..3 {
            lo[k] = lo[k].max(rlo[k]);
            hi[k] = hi[k].min(rhi[k]);
        }
    }
    if (0..3).any(|k| lo[k] > hi[k]) {
        return Err(RandomSitesError::NoOverlap);
    }
    let (sublo, subhi) = sub_box(domain, false);
    crate::engine::alloc::budget(n as u128 * bytes_per_site::<Vec3>(), "create_atoms:atoms")?;
    let mut out = crate::engine::alloc::reserved(n as u128, "create_atoms:sites")?;
    let mut grid = overlap.map(|(d, _, existing)| {
        let mut g = SpacingGrid::new(domain, d);
        for x in existing {
            g.insert(*x);
        }
        g
    });
    let attempts = overlap.map_or(1, |(_, m, _)| m.max(1));
    let mut skipped = 0;
    for _ in 0..n {
        let mut placed = None;
        for _ in 0..attempts {
            let mut tries = 0u64;
            let x = loop {
                let mut x = Vec3::new(lo[0] + rng.uniform() * (hi[0] - lo[0]), lo[1] + rng.uniform() * (hi[1] - lo[1]), lo[2] + rng.uniform() * (hi[2] - lo[2]));
                // 2-D: the z draw is made and dropped, the atom put mid-box (the box's, not the region's).
                if domain.dimension == 2 {
                    x[2] = zmid;
                }
                let inside = !domain.triclinic || {
                    let l = domain.x2lamda(&x);
                    (0..3).all(|k| l[k] >= 0.0 && l[k] < 1.0)
                };
                if region.is_none_or(|r| r.matches(&x)) && inside {
                    break x;
                }
                tries += 1;
                if tries >= max_tries {
                    return Err(RandomSitesError::RegionMissed(region.map(|r| r.id.clone()).unwrap_or_default(), tries));
                }
            };
            if grid.as_ref().is_none_or(|g| g.clear_of(&x)) {
                placed = Some(x);
                break;
            }
        }
        match placed {
            Some(x) => {
                if let Some(g) = grid.as_mut() {
                    g.insert(x);
                }
                if in_box(domain, &x, &sublo, &subhi) {
                    out.push(x);
                }
            }
            None => skipped += 1,
        }
    }
    Ok((out, skipped))
}

/// Points binned in cells at least `d` wide, to ask whether a new point is at least `d` from all of them
/// (minimum image along periodic axes).
struct SpacingGrid {
    d: f64,
    lo: Vec3,
    prd: Vec3,
    periodic: [bool; 3],
    n: [i64; 3],
    cells: std::collections::HashMap<[i64; 3], Vec<Vec3>>,
}

impl SpacingGrid {
    fn new(domain: &Domain, d: f64) -> SpacingGrid {
        let prd = domain.prd();
        let n = [0, 1, 2].map(|k| ((prd[k] / d.max(1e-300)).floor() as i64).clamp(1, 1 << 20));
        SpacingGrid { d, lo: domain.lo, prd, periodic: [0, 1, 2].map(|k| domain.imaged(k)), n, cells: Default::default() }
    }
    fn cell(&self, x: &Vec3) -> [i64; 3] {
        [0, 1, 2].map(|k| (((x[k] - self.lo[k]) / self.prd[k] * self.n[k] as f64).floor() as i64).clamp(0, self.n[k] - 1))
    }
    fn insert(&mut self, x: Vec3) {
        let c = self.cell(&x);
        self.cells.entry(c).or_default().push(x);
    }
    fn clear_of(&self, x: &Vec3) -> bool {
        let c = self.cell(x);
        let d2 = self.d * self.d;
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let mut q = [c[0] + dx, c[1] + dy, c[2] + dz];
                    for k in 0..3 {
                        if self.periodic[k] {
                            q[k] = q[k].rem_euclid(self.n[k]);
                        }
                    }
                    let Some(pts) = self.cells.get(&q) else { continue };
                    for p in pts {
                        let mut r2 = 0.0;
                        for k in 0..3 {
                            let mut dk = x[k] - p[k];
                            if self.periodic[k] {
                                dk -= self.prd[k] * (dk / self.prd[k]).round();
                            }
                            r2 += dk * dk;
                        }
                        if r2 < d2 {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }
}

/// The worst overlap among atom pairs, for the warning after atoms were created or changed.
#[derive(Clone, Debug, PartialEq)]
pub struct Overlaps {
    /// Pairs overlapping by more than the tolerance.
    pub count: usize,
    /// Tags of the worst pair and its overlap as a fraction of the smaller diameter.
    pub worst: (i64, i64, f64),
}

/// Pairs of atoms whose spheres overlap by more than `frac` of the smaller diameter (minimum image across
/// periodic sides), found with a cell list of the largest diameter. Pairs whose types are both in
/// `skip_types` (e.g. a base excluded from the pair list) are ignored.
pub fn overlaps(atoms: &super::atoms::Atoms, domain: &Domain, frac: f64, skip: &dyn Fn(usize, usize) -> bool) -> Option<Overlaps> {
    let n = atoms.len();
    let dmax = atoms.radius.iter().cloned().fold(0.0, f64::max) * 2.0;
    if n < 2 || dmax <= 0.0 {
        return None;
    }
    let lo = domain.lo;
    let ext: Vec<f64> = (0..3).map(|k| atoms.x.iter().map(|x| x[k]).fold(f64::MIN, f64::max) - lo[k].min(atoms.x.iter().map(|x| x[k]).fold(f64::MAX, f64::min))).collect();
    let base: Vec<f64> = (0..3).map(|k| lo[k].min(atoms.x.iter().map(|x| x[k]).fold(f64::MAX, f64::min))).collect();
    let nc: Vec<usize> = (0..3).map(|k| ((ext[k] / dmax).floor() as usize + 1).clamp(1, 200)).collect();
    let cell_of = |x: &Vec3| -> [usize; 3] {
        let mut c = [0; 3];
        for k in 0..3 {
            c[k] = (((x[k] - base[k]) / dmax).floor().max(0.0) as usize).min(nc[k] - 1);
        }
        c
    };
    let mut cells: std::collections::HashMap<[usize; 3], Vec<usize>> = std::collections::HashMap::new();
    for i in 0..n {
        cells.entry(cell_of(&atoms.x[i])).or_default().push(i);
    }
    let prd = domain.prd();
    let mut count = 0;
    let mut worst = (0, 0, 0.0);
    for i in 0..n {
        let c = cell_of(&atoms.x[i]);
        for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let mut key = [0usize; 3];
                    let mut ok = true;
                    for (k, dk) in [dx, dy, dz].into_iter().enumerate() {
                        let v = c[k] as i64 + dk;
                        let m = nc[k] as i64;
                        key[k] = if v < 0 || v >= m {
                            if domain.imaged(k) && m > 2 {
                                v.rem_euclid(m) as usize
                            } else {
                                ok = false;
                                0
                            }
                        } else {
                            v as usize
                        };
                    }
                    if !ok {
                        continue;
                    }
                    let Some(list) = cells.get(&key) else { continue };
                    for &j in list {
                        if j <= i || skip(atoms.kind[i], atoms.kind[j]) {
                            continue;
                        }
                        let mut d = atoms.x[j] - atoms.x[i];
                        for k in 0..3 {
                            if domain.imaged(k) {
                                d[k] -= prd[k] * (d[k] / prd[k]).round();
                            }
                        }
                        let dist = d.norm();
                        let ov = atoms.radius[i] + atoms.radius[j] - dist;
                        let dmin = 2.0 * atoms.radius[i].min(atoms.radius[j]);
                        if dmin > 0.0 && ov > frac * dmin {
                            count += 1;
                            if ov / dmin > worst.2 {
                                worst = (atoms.tag[i], atoms.tag[j], ov / dmin);
                            }
                        }
                    }
                }
            }
        }
    }
    (count > 0).then_some(Overlaps { count, worst })
}
