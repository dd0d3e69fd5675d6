//! Local computes of pairs: `pair/local` (`compute_pair_local.cpp`) and the pair quantities of `property/local`
//! (`compute_property_local.cpp`). One row per listed pair, in the pair list's order: LAMMPS gives both computes
//! an occasional half list that is a copy of the granular pair style's own ("size" list), so its rows are the
//! pair style's rows, owners in storage order and partners in bin order, which sablier's list reproduces.

use crate::engine::atoms::Atoms;
use crate::engine::contact::single::{self, Partner, Single};
use crate::engine::Vec3;
use crate::engine::contact::PairGranular;
use crate::engine::neighbor::{PairList, NO_SHIFT};

/// A column of `compute pair/local`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairValue {
    Dist,
    Eng,
    Force,
    /// fx, fy, fz: the separation's component times the force per distance.
    F(usize),
    /// `pN`: the pair style's extra quantity N - 1 (`svector`).
    P(usize),
}

impl PairValue {
    pub fn from_name(s: &str) -> Option<PairValue> {
        Some(match s {
            "dist" => PairValue::Dist,
            "eng" => PairValue::Eng,
            "force" => PairValue::Force,
            "fx" => PairValue::F(0),
            "fy" => PairValue::F(1),
            "fz" => PairValue::F(2),
            _ => return None,
        })
    }
}

/// A pair column of `compute property/local`: `patom1 patom2 ptype1 ptype2` (pairs within the force cutoff) or
/// `natom1 natom2 ntype1 ntype2` (every listed pair).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairProp {
    Atom(usize),
    Type(usize),
}

/// Which pairs count: `cutoff type` (the pair style's cutoff of the two types, LAMMPS's `cutsq`) or
/// `cutoff radius` (the radius sum, so pairs in contact).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CutStyle {
    Type,
    Radius,
}

#[derive(Clone, Debug, PartialEq)]
pub struct PairLocal {
    pub values: Vec<PairValue>,
    pub cutoff: CutStyle,
}

#[derive(Clone, Debug, PartialEq)]
pub struct PropertyLocal {
    pub values: Vec<PairProp>,
    /// `patom*`/`ptype*` (pairs within the force cutoff) rather than `natom*`/`ntype*` (every listed pair).
    pub force_cutoff: bool,
    pub cutoff: CutStyle,
}

/// The velocities and angular velocities the ghost atoms hold at the end of a step: LAMMPS copies them to the
/// ghosts in the step's forward communication, after initial_integrate, so a pair through a periodic image reads
/// its partner's half-step values in `single()` when a dump invokes pair/local at the step's end (the partner's own
/// row has its final ones). Taken only at the steps such a dump is due; at a run's setup the ghosts are current.
#[derive(Clone, Debug, Default)]
pub struct GhostVelocities {
    pub step: i64,
    pub v: Vec<Vec3>,
    pub omega: Vec<Vec3>,
}

/// What the pair computes read: the atoms, the list, the pair style and its squared cutoff per type pair
/// (index `i * (ntypes + 1) + j`), and `newton` (without it a pair through a periodic image is listed in both
/// rows and is counted once).
pub struct PairCtx<'a> {
    pub atoms: &'a Atoms,
    pub list: &'a PairList,
    pub pair: Option<&'a PairGranular>,
    pub cutsq: &'a [f64],
    pub ntypes: usize,
    pub groupbit: u32,
    /// The ghosts' stale velocities, when they differ from the atoms' (`GhostVelocities`).
    pub ghost: Option<&'a GhostVelocities>,
    /// The compute's own occasional list (`Neighbor::occasional_pairs`) as (owner, partner, shift), when it is not
    /// a copy of the pair style's: beside a pair style with history LAMMPS builds it apart.
    pub occasional: Option<&'a [(u32, u32, u8)]>,
}

/// Whether a pair compute's occasional list is its own rather than a copy of the pair style's: LAMMPS copies a
/// list only from one of the same kind (`Neighbor::morph_copy`), and a pair style that keeps history asks for a
/// history list, which a compute does not.
pub fn own_list(pair: &PairGranular) -> bool {
    match &pair.classic {
        Some((kind, _)) => kind.keeps_history(),
        None => pair.layout.tangential || pair.layout.extra_len() > 0,
    }
}

/// One listed pair that passed the group, owner and cutoff tests: its atoms and shift, its entry in the pair
/// style's list (where its history is), separation and rsq.
struct Row {
    i: usize,
    j: usize,
    shift: u8,
    p: Option<usize>,
    del: [f64; 3],
    rsq: f64,
}

/// The pairs of `ComputePairLocal::compute_pairs` and `ComputePropertyLocal::count_pairs`, in list order.
fn rows(ctx: &PairCtx, cutoff: Option<CutStyle>) -> Vec<Row> {
    let (a, list) = (ctx.atoms, ctx.list);
    let mut out = Vec::new();
    if list.natoms != a.len() || list.owner.len() != list.len() {
        return out;
    }
    let own: Vec<(u32, u32, u8)>;
    let pairs = match ctx.occasional {
        Some(o) => o,
        None => {
            own = (0..list.len()).map(|p| (list.owner[p], list.j[p], list.shift[p])).collect();
            &own
        }
    };
    for (q, &(i, j, shift)) in pairs.iter().enumerate() {
        let (i, j) = (i as usize, j as usize);
        if a.mask[i] & ctx.groupbit == 0 || a.mask[j] & ctx.groupbit == 0 {
            continue;
        }
        let sh = list.shifts[shift as usize];
        let xj = [a.x[j][0] + sh[0], a.x[j][1] + sh[1], a.x[j][2] + sh[2]];
        let xi = a.x[i];
        // Without newton a pair with a ghost partner appears in both owners' rows; LAMMPS keeps one by the tags'
        // parity (as `Neighbor::neigh_half_nsq` does), and for an atom's own image the upper one.
        if !list.newton && shift != NO_SHIFT {
            let (itag, jtag) = (a.tag[i], a.tag[j]);
            let skip = if itag > jtag {
                (itag + jtag) % 2 == 0
            } else if itag < jtag {
                (itag + jtag) % 2 == 1
            } else {
                xj[2] < xi[2] || (xj[2] == xi[2] && (xj[1] < xi[1] || (xj[1] == xi[1] && xj[0] < xi[0])))
            };
            if skip {
                continue;
            }
        }
        let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
        let inside = match cutoff {
            None => true,
            Some(CutStyle::Type) => rsq < ctx.cutsq.get(a.kind[i] * (ctx.ntypes + 1) + a.kind[j]).copied().unwrap_or(0.0),
            Some(CutStyle::Radius) => {
                let radsum = a.radius[i] + a.radius[j];
                rsq < radsum * radsum
            }
        };
        if inside {
            let p = match ctx.occasional {
                None => Some(q),
                Some(_) => (list.start[i]..list.start[i + 1]).find(|&p| list.j[p] as usize == j && list.shift[p] == shift),
            };
            out.push(Row { i, j, shift, p, del, rsq });
        }
    }
    out
}

impl PairLocal {
    /// Whether a column needs the pair style's `single()` (`singleflag`).
    pub fn needs_single(&self) -> bool {
        self.values.iter().any(|v| *v != PairValue::Dist)
    }

    /// The rows of the local array, one vector per pair with a value per column.
    pub fn compute(&self, ctx: &PairCtx) -> Vec<Vec<f64>> {
        let single_on = self.needs_single();
        rows(ctx, Some(self.cutoff))
            .into_iter()
            .map(|r| {
                let j = r.j;
                let image = r.shift != NO_SHIFT;
                let pj = match ctx.ghost {
                    Some(g) if image && j < g.v.len() && j < g.omega.len() => Partner { v: g.v[j], omega: g.omega[j] },
                    _ => Partner { v: ctx.atoms.v[j], omega: ctx.atoms.omega[j] },
                };
                let s = match (single_on, ctx.pair) {
                    (true, Some(pair)) => single::single(pair, ctx.atoms, ctx.list, r.i, r.j, r.p, r.del, r.rsq, pj),
                    _ => Single::default(),
                };
                self.values
                    .iter()
                    .map(|v| match *v {
                        PairValue::Dist => r.rsq.sqrt(),
                        // Granular pairs have no potential energy.
                        PairValue::Eng => 0.0,
                        PairValue::Force => r.rsq.sqrt() * s.fforce,
                        PairValue::F(k) => r.del[k] * s.fforce,
                        PairValue::P(n) => s.svector.get(n).copied().unwrap_or(0.0),
                    })
                    .collect()
            })
            .collect()
    }
}

impl PropertyLocal {
    pub fn compute(&self, ctx: &PairCtx) -> Vec<Vec<f64>> {
        let a = ctx.atoms;
        rows(ctx, self.force_cutoff.then_some(self.cutoff))
            .into_iter()
            .map(|r| {
                let ends = [r.i, r.j];
                self.values
                    .iter()
                    .map(|v| match *v {
                        PairProp::Atom(k) => a.tag[ends[k]] as f64,
                        PairProp::Type(k) => a.kind[ends[k]] as f64,
                    })
                    .collect()
            })
            .collect()
    }
}
