//! Per-atom computes: `ke/atom`, `erotate/sphere/atom`, `pe/atom`, `property/atom` (`compute_ke_atom.cpp`,
//! `compute_erotate_sphere_atom.cpp`, `compute_pe_atom.cpp`, `compute_property_atom.cpp`), `contact/atom`
//! (`GRANULAR/compute_contact_atom.cpp`) and `coord/atom cutoff` (`compute_coord_atom.cpp`). Columns of one
//! value per stored atom, 0 for atoms outside the group, as LAMMPS's arrays.

use super::{Compute, ComputeKind, Ctx};
use crate::engine::atoms::Atoms;
use crate::engine::neighbor::NO_SHIFT;
use crate::engine::Vec3;

/// An attribute of `compute property/atom`: the ones atom_style sphere stores.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Property {
    Id,
    Proc,
    Type,
    Mass,
    X(usize),
    /// Scaled coordinate (x - lo) / L.
    Xs(usize),
    /// Unwrapped coordinate x + image L.
    Xu(usize),
    Image(usize),
    V(usize),
    F(usize),
    Radius,
    Diameter,
    Omega(usize),
    Torque(usize),
}

impl Property {
    pub const NAMES: &'static [&'static str] = &[
        "id", "proc", "type", "mass", "x", "y", "z", "xs", "ys", "zs", "xu", "yu", "zu", "ix", "iy", "iz", "vx", "vy", "vz", "fx", "fy", "fz", "radius",
        "diameter", "omegax", "omegay", "omegaz", "tqx", "tqy", "tqz",
    ];

    pub fn from_name(s: &str) -> Option<Property> {
        let axis = |c: &str| match c {
            "x" => Some(0),
            "y" => Some(1),
            "z" => Some(2),
            _ => None,
        };
        Some(match s {
            "id" => Property::Id,
            "proc" => Property::Proc,
            "type" => Property::Type,
            "mass" => Property::Mass,
            "radius" => Property::Radius,
            "diameter" => Property::Diameter,
            "x" | "y" | "z" => Property::X(axis(s)?),
            "xs" | "ys" | "zs" => Property::Xs(axis(&s[..1])?),
            "xu" | "yu" | "zu" => Property::Xu(axis(&s[..1])?),
            "ix" | "iy" | "iz" => Property::Image(axis(&s[1..])?),
            "vx" | "vy" | "vz" => Property::V(axis(&s[1..])?),
            "fx" | "fy" | "fz" => Property::F(axis(&s[1..])?),
            "omegax" | "omegay" | "omegaz" => Property::Omega(axis(&s[5..])?),
            "tqx" | "tqy" | "tqz" => Property::Torque(axis(&s[2..])?),
            _ => return None,
        })
    }

    pub fn value(self, ctx: &Ctx, i: usize) -> f64 {
        let a = ctx.atoms;
        let d = ctx.domain;
        match self {
            Property::Id => a.tag[i] as f64,
            Property::Proc => 0.0,
            Property::Type => a.kind[i] as f64,
            Property::Mass => a.rmass[i],
            Property::X(k) => a.x[i][k],
            // pack_xs: (x - boxlo) * (1 / prd), the inverse taken first.
            Property::Xs(k) => (a.x[i][k] - d.lo[k]) * (1.0 / (d.hi[k] - d.lo[k])),
            Property::Xu(k) => a.x[i][k] + a.image[i][k] as f64 * (d.hi[k] - d.lo[k]),
            Property::Image(k) => a.image[i][k] as f64,
            Property::V(k) => a.v[i][k],
            Property::F(k) => a.f[i][k],
            Property::Radius => a.radius[i],
            Property::Diameter => 2.0 * a.radius[i],
            Property::Omega(k) => a.omega[i][k],
            Property::Torque(k) => a.torque[i][k],
        }
    }
}

/// `coord/atom cutoff Rc [group g2] [typeN ...]`: per column, the neighbours of group 2 closer than Rc whose
/// type is within the column's range (1-based, inclusive).
#[derive(Clone, Debug, PartialEq)]
pub struct Coord {
    pub cutoff: f64,
    pub group2bit: u32,
    pub ranges: Vec<(usize, usize)>,
}

pub(super) fn columns(c: &Compute, ctx: &Ctx) -> Option<Vec<Vec<f64>>> {
    let a = ctx.atoms;
    let n = a.len();
    let sel = |i: usize| a.mask[i] & c.groupbit != 0;
    let each = |f: &dyn Fn(usize) -> f64| (0..n).map(|i| if sel(i) { f(i) } else { 0.0 }).collect::<Vec<f64>>();
    Some(match &c.kind {
        ComputeKind::KeAtom => vec![each(&|i| {
            let v = &a.v[i];
            0.5 * ctx.mvv2e * a.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        })],
        ComputeKind::ErotateSphereAtom => {
            let pfactor = 0.5 * ctx.mvv2e * 0.4;
            vec![each(&|i| {
                let w = &a.omega[i];
                (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * a.radius[i] * a.radius[i] * a.rmass[i] * pfactor
            })]
        }
        ComputeKind::PeAtom => vec![vec![0.0; n]],
        ComputeKind::PropertyAtom(props) => props.iter().map(|&p| each(&|i| p.value(ctx, i))).collect(),
        ComputeKind::ContactAtom => vec![contacts(c.groupbit, ctx)],
        ComputeKind::CoordAtom(coord) => coordination(c.groupbit, coord, ctx),
        _ => return None,
    })
}

/// contact/atom: pairs at most a radius sum apart, counted for both atoms when the list's owner of the pair is
/// in the group (LAMMPS tallies `contact[i]` and `contact[j]` for each owner i of the group). The pair list
/// holds every pair within the radius sum plus the skin, as LAMMPS's occasional size list does; a pair through a
/// periodic image listed in both rows (`newton off`) counts once in each.
fn contacts(groupbit: u32, ctx: &Ctx) -> Vec<f64> {
    let (a, list) = (ctx.atoms, ctx.list);
    let mut count = vec![0.0; a.len()];
    if list.natoms != a.len() {
        return count;
    }
    for i in 0..a.len() {
        if a.mask[i] & groupbit == 0 {
            continue;
        }
        for p in list.start[i]..list.start[i + 1] {
            let (j, s) = (list.j[p] as usize, list.shift[p]);
            let xj = if s == NO_SHIFT { a.x[j] } else { a.x[j] + list.shifts[s as usize] };
            let d = a.x[i] - xj;
            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let radsum = a.radius[i] + a.radius[j];
            if rsq <= radsum * radsum {
                count[i] += 1.0;
                if s == NO_SHIFT || list.newton {
                    count[j] += 1.0;
                }
            }
        }
    }
    count
}

/// coord/atom: for each atom of the group, its neighbours of group 2 at a distance below the cutoff, periodic
/// images as LAMMPS's ghosts (owner + period), per type range. LAMMPS walks a full list built for the
/// occasion; a count does not depend on the order, so a binned search of the current positions gives the same.
fn coordination(groupbit: u32, coord: &Coord, ctx: &Ctx) -> Vec<Vec<f64>> {
    let a = ctx.atoms;
    let n = a.len();
    let cutsq = coord.cutoff * coord.cutoff;
    let mut out = vec![vec![0.0; n]; coord.ranges.len()];
    let near = Near::new(a, ctx.domain, coord.cutoff);
    for i in (0..n).filter(|&i| a.mask[i] & groupbit != 0) {
        let mut counts = vec![0u32; coord.ranges.len()];
        near.visit(&a.x[i], |j, xj| {
            if j == i && xj == a.x[i] || a.mask[j] & coord.group2bit == 0 {
                return;
            }
            let d = a.x[i] - xj;
            let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if rsq < cutsq {
                for (m, &(lo, hi)) in coord.ranges.iter().enumerate() {
                    if (lo..=hi).contains(&a.kind[j]) {
                        counts[m] += 1;
                    }
                }
            }
        });
        for (m, c) in counts.into_iter().enumerate() {
            out[m][i] = c as f64;
        }
    }
    out
}

/// The owned atoms and their periodic copies near a periodic face (made axis by axis, so a corner copy is a copy
/// of a copy, as LAMMPS's borders), in cubic bins of at least `cut`.
struct Near {
    pts: Vec<(usize, Vec3)>,
    lo: Vec3,
    size: f64,
    nbin: [usize; 3],
    /// Points of each bin: `bins[b]` holds indices into `pts`.
    bins: Vec<Vec<u32>>,
}

impl Near {
    fn new(a: &Atoms, d: &crate::engine::domain::Domain, cut: f64) -> Near {
        let mut pts: Vec<(usize, Vec3)> = (0..a.len()).map(|i| (i, a.x[i])).collect();
        let prd = d.hi - d.lo;
        for k in 0..3 {
            if !d.periodic(k) {
                continue;
            }
            // Atoms stray outside a periodic box between re-neighborings: their partners' images must reach them.
            let slack = pts.iter().map(|(_, x)| (d.lo[k] - x[k]).max(x[k] - d.hi[k])).fold(0.0, f64::max);
            let reach = cut + slack;
            let m = pts.len();
            for p in 0..m {
                let (i, x) = pts[p];
                if x[k] < d.lo[k] + reach {
                    let mut y = x;
                    y[k] = x[k] + prd[k];
                    pts.push((i, y));
                }
                if x[k] >= d.hi[k] - reach {
                    let mut y = x;
                    y[k] = x[k] - prd[k];
                    pts.push((i, y));
                }
            }
        }
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for (_, x) in &pts {
            for k in 0..3 {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        let size = if cut > 0.0 { cut } else { 1.0 };
        let mut nbin = [1usize; 3];
        if !pts.is_empty() {
            for k in 0..3 {
                // At most a few hundred bins a side: atoms flung far away would otherwise ask for billions.
                nbin[k] = (((hi[k] - lo[k]) / size).floor() as usize + 1).min(512);
            }
        }
        let mut near = Near { pts, lo, size, nbin, bins: vec![Vec::new(); nbin[0] * nbin[1] * nbin[2]] };
        for p in 0..near.pts.len() {
            let b = near.bin(&near.pts[p].1);
            let at = near.index(b);
            near.bins[at].push(p as u32);
        }
        near
    }

    fn bin(&self, x: &Vec3) -> [usize; 3] {
        std::array::from_fn(|k| (((x[k] - self.lo[k]) / self.size).floor().max(0.0) as usize).min(self.nbin[k] - 1))
    }

    fn index(&self, b: [usize; 3]) -> usize {
        (b[2] * self.nbin[1] + b[1]) * self.nbin[0] + b[0]
    }

    /// Calls `f(owner, position)` for every point in the bins around `x` (a superset of those within the cutoff).
    fn visit(&self, x: &Vec3, mut f: impl FnMut(usize, Vec3)) {
        let b = self.bin(x);
        let range = |k: usize| b[k].saturating_sub(1)..=(b[k] + 1).min(self.nbin[k] - 1);
        for z in range(2) {
            for y in range(1) {
                for xb in range(0) {
                    for &p in &self.bins[self.index([xb, y, z])] {
                        let (j, xj) = self.pts[p as usize];
                        f(j, xj);
                    }
                }
            }
        }
    }
}
