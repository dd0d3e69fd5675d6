//! Binned half neighbor lists of the granular "size" kind (`src/npair_half_size_bin_newtoff.cpp`)
//! and the rebuild decision (`Neighbor::decide`, `check_distance`).
//!
//! Periodic images are not ghost atoms: each pair stores which of the 27 image shifts of `j`
//! it interacts with, so a pair across a periodic face is computed once, with equal and
//! opposite forces. LAMMPS computes such a pair twice (once per owner), which differs only
//! in rounding. Contact history lives in arrays parallel to the pair list and is carried over
//! rebuilds by atom tags, as `fix NEIGH_HISTORY` does.

use rustc_hash::FxHashMap as HashMap;

use super::atoms::Atoms;
use super::domain::Domain;
use super::Vec3;

mod multi;

/// Why LAMMPS would not bin the atoms for the list (`Neighbor::check_bins`), with its words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum BinError {
    #[error("Domain too large for neighbor bins")]
    DomainTooLarge,
    #[error("Cannot use neighbor bins - box size << cutoff")]
    BinTooSmall,
    #[error("Too many neighbor bins")]
    TooMany,
}

/// Index of the "no shift" image in the 27-entry shift table.
pub const NO_SHIFT: u8 = 13;

/// `neighbor` and `neigh_modify` settings.
#[derive(Clone, Debug)]
pub struct NeighborSettings {
    pub skin: f64,
    pub every: u64,
    pub delay: u64,
    pub check: bool,
    /// Type pairs (1-based, stored both ways) that never enter the pair list.
    pub exclude: Vec<(usize, usize)>,
    /// `neigh_modify binsize` (0: half the neighbor cutoff): the bins decide the order of each row's partners,
    /// so the order of every force sum.
    pub binsize: f64,
    /// `comm_modify cutoff` (0: none): the ghost cutoff is the larger of it and the neighbor cutoff; on one
    /// process it changes only how many bins LAMMPS lays out beyond the box (`Neighbor::check_bins`).
    pub ghost_cutoff: f64,
    /// `neighbor ... multi`: LAMMPS's binning by collections (`None`: `bin`, the thesis scenes' path).
    pub multi: Option<Collections>,
    /// `comm_modify mode multi` (with `neighbor ... multi` only): on one process it changes only which ghost atoms
    /// LAMMPS makes, so the run summary's Nghost (`engine::comm::ghost_count`).
    pub comm_multi: Option<CommMulti>,
}

/// `comm_modify mode multi`'s settings (`Comm::modify_params`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CommMulti {
    /// `reduce/multi`: each collection's ghost cutoff counts only collections of its cutoff or smaller.
    pub reduce: bool,
    /// `cutoff/multi`: a ghost cutoff per collection (-1: none given), or empty.
    pub user: Vec<f64>,
}

/// How `neighbor ... multi` groups atoms (`Neighbor::init`, `Neighbor::build_collection`): each collection has its
/// own bins, sized by its own cutoff, and a row lists its partners collection by collection.
#[derive(Clone, Debug, PartialEq)]
pub enum Collections {
    /// One collection per type (LAMMPS's default), or `neigh_modify collection/type`'s: the collection of each
    /// type, indexed by type (entry 0 unused).
    ByType(Option<Vec<usize>>),
    /// `neigh_modify collection/interval`: each collection's largest atom cutoff, increasing; an atom goes to the
    /// first that holds its cutoff, which the granular styles take as its diameter (`PairGranular::atom2cut`).
    Interval(Vec<f64>),
}

/// What one run's setup derives from `Collections` (`Neighbor::init`): the cutoff between collections and, with
/// `collection/type`, the collection of each type.
#[derive(Clone, Debug)]
pub struct MultiPlan {
    pub collections: Collections,
    /// `cutcollectionsq`: the squared neighbor cutoff between two collections.
    pub cutsq: Vec<Vec<f64>>,
    /// By type (entry 0 unused), for collections by type.
    pub of_type: Vec<usize>,
}

impl MultiPlan {
    pub fn collection(&self, kind: usize, radius: f64) -> usize {
        match &self.collections {
            Collections::ByType(_) => self.of_type.get(kind).copied().unwrap_or(0),
            // Checked at the run's setup (`System::setup`), so every atom has a collection; the last one otherwise.
            Collections::Interval(bounds) => bounds.iter().position(|&b| b >= 2.0 * radius).unwrap_or(bounds.len() - 1),
        }
    }
}

impl Default for NeighborSettings {
    fn default() -> Self {
        // LAMMPS 29Sep2021 defaults: every 1 delay 10 check yes; the si skin is 0.001.
        NeighborSettings { skin: 0.001, every: 1, delay: 10, check: true, exclude: Vec::new(), binsize: 0.0, ghost_cutoff: 0.0, multi: None, comm_multi: None }
    }
}

impl NeighborSettings {
    pub fn excluded(&self, a: usize, b: usize) -> bool {
        self.exclude.iter().any(|&(p, q)| (p == a && q == b) || (p == b && q == a))
    }
}

/// One stored tangential history: the shear displacement vector (whether the pair touched is `PairList::touch`;
/// a pair not touching holds zero).
pub type History = [f64; 3];

pub use crate::engine::contact::model::{Extra, EXTRA_MAX};

/// The half list in compressed rows: pairs of owner `i` are `start[i]..start[i+1]`.
///
/// A pair inside the box (shift `NO_SHIFT`) is listed once and acts on both atoms. With `newton off` a pair
/// through a periodic image is listed in both atoms' rows and each entry acts on its row's atom only, with its
/// own tangential history: that is how LAMMPS computes it (i with j's ghost, j with i's ghost, each ghost at
/// x + L rounded), so sablier adds the same numbers in the same way. With `newton on` (LAMMPS's default) it is
/// listed once, in the row LAMMPS's half/size/bin/newton list puts it, and the partner's side goes to that ghost
/// atom (`ghosts`), whose force is added to its owner after the pair pass, as LAMMPS's reverse communication.
#[derive(Clone, Debug, Default)]
pub struct PairList {
    pub start: Vec<usize>,
    pub j: Vec<u32>,
    pub shift: Vec<u8>,
    pub history: Vec<History>,
    /// History beyond the tangential three (rescale radius, rolling, twisting: `HistoryLayout`), one entry per
    /// pair, in scenes whose model needs it; empty otherwise.
    pub extra: Vec<Extra>,
    /// The sign each `extra` slot takes when read from the partner's side, set at each run's setup from the
    /// pair style's layout (`None`: the scene keeps no extra history).
    pub extra_signs: Option<Extra>,
    pub touch: Vec<bool>,
    /// Image shift vectors for the current box (only periodic axes are non-zero).
    pub shifts: [Vec3; 27],
    /// A tilted box's images, or any box's under `fix deform ... remap v`: the ghosts' positions and velocities as
    /// LAMMPS's communication makes them (`None`: `shifts` alone, the orthogonal scenes' path).
    pub images: Option<Box<Images>>,
    /// The atom count the list indexes, every partner below it: checked once here, after each build or
    /// restart read, so the force loop may read partners without bounds checks (it compares counts).
    pub natoms: usize,
    /// The row (owner atom) of each pair, written by `seal`: lets the separation sweep run over pairs
    /// regardless of rows, four at a time.
    pub owner: Vec<u32>,
    /// A number given at each build or restart read (`seal`), so what is derived from the list knows when to
    /// redo it.
    pub generation: u64,
    /// Built for `newton on`: image pairs once, their partner side on a ghost atom.
    pub newton: bool,
    /// With `newton`: the ghost atoms of the image pairs, derived by `seal`.
    pub ghosts: Ghosts,
}

/// Where a ghost atom's force goes in LAMMPS's reverse communication: to the atom it was copied from, an owned
/// atom or an earlier ghost (a ghost across a corner is a copy of a ghost across a face).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GhostParent {
    Atom(u32),
    Ghost(u32),
}

/// The ghost atoms that image pairs reach under `newton on`, and the ghosts they were copied from.
///
/// LAMMPS makes ghosts in six swaps on one process (`CommBrick::borders`): along x, atoms near the low face
/// appear shifted by +L, then atoms near the high face by -L; then y, whose candidates include the x ghosts; then
/// z. So the ghost of atom a with shift s comes from the ghost of a with s's highest non-zero component removed,
/// in the swap of that component, and `reverse_comm` adds each ghost's force to its parent swap by swap from the
/// last: `order` lists the ghosts so (within a swap each parent receives from one ghost, so order there is free).
#[derive(Clone, Debug, Default)]
pub struct Ghosts {
    /// Per pair: its ghost's index for an image pair, else `u32::MAX`.
    pub of_pair: Vec<u32>,
    pub parent: Vec<GhostParent>,
    pub order: Vec<u32>,
}

impl Ghosts {
    fn derive(j: &[u32], shift: &[u8]) -> Ghosts {
        let mut g = Ghosts { of_pair: vec![u32::MAX; j.len()], ..Ghosts::default() };
        let mut index: HashMap<(u32, u8), u32> = HashMap::default();
        let mut swap: Vec<usize> = Vec::new();
        // The ghost (a, s), made with its ancestors when first met.
        fn ghost(a: u32, s: u8, index: &mut HashMap<(u32, u8), u32>, parent: &mut Vec<GhostParent>, swap: &mut Vec<usize>) -> u32 {
            if let Some(&k) = index.get(&(a, s)) {
                return k;
            }
            let mut v = shift_of(s);
            let d = (0..3).rev().find(|&d| v[d] != 0).expect("a ghost has a shift");
            // Even swaps send the low face's atoms (+L), odd ones the high face's (-L).
            let w = 2 * d + usize::from(v[d] < 0);
            v[d] = 0;
            let up = shift_index(v);
            let p = if up == NO_SHIFT { GhostParent::Atom(a) } else { GhostParent::Ghost(ghost(a, up, index, parent, swap)) };
            let k = parent.len() as u32;
            parent.push(p);
            swap.push(w);
            index.insert((a, s), k);
            k
        }
        for p in 0..j.len() {
            if shift[p] != NO_SHIFT {
                g.of_pair[p] = ghost(j[p], shift[p], &mut index, &mut g.parent, &mut swap);
            }
        }
        let mut order: Vec<u32> = (0..g.parent.len() as u32).collect();
        order.sort_by_key(|&k| std::cmp::Reverse(swap[k as usize]));
        g.order = order;
        g
    }
}

impl PairList {
    /// Records that the list indexes `n` atoms, after checking every row and partner against it.
    /// Takes the pair style's history layout (at each run's setup): whether pairs keep `extra` slots, and how
    /// they read from the partner's side.
    pub fn set_layout(&mut self, layout: crate::engine::contact::model::HistoryLayout) {
        self.extra_signs = (layout.extra_len() > 0).then(|| std::array::from_fn(|k| layout.extra_sign(k)));
        if self.extra_signs.is_none() {
            self.extra.clear();
        }
    }

    pub(crate) fn seal(&mut self, n: usize) {
        assert!(self.start.len() == n + 1 && self.j.iter().all(|&j| (j as usize) < n), "pair list does not index {n} atoms");
        self.owner.clear();
        for i in 0..n {
            self.owner.extend(std::iter::repeat_n(i as u32, self.start[i + 1] - self.start[i]));
        }
        assert!(self.owner.len() == self.j.len(), "pair list rows do not cover its pairs");
        self.ghosts = if self.newton { Ghosts::derive(&self.j, &self.shift) } else { Ghosts::default() };
        self.natoms = n;
        // Unique over the process, so a list read back from a restart never shares a number with another.
        static GENERATIONS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        self.generation = GENERATIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }

    pub fn len(&self) -> usize {
        self.j.len()
    }
    pub fn is_empty(&self) -> bool {
        self.j.is_empty()
    }
}

/// LAMMPS's neighbor bins (`NBinStandard::setup_bins` and `coord2bin`, orthogonal box): bins of half the
/// neighbor cutoff fitted to the current box, extended beyond it for ghost atoms. Only their order is used.
struct LammpsBins {
    lo: Vec3,
    hi: Vec3,
    nbin: [i64; 3],
    bininv: [f64; 3],
}

impl LammpsBins {
    /// The bin size LAMMPS aims at: the user's, else half the neighbor cutoff, else (no cutoff) the box's x length.
    fn optimal(domain: &Domain, cutneighmax: f64, user: f64) -> f64 {
        let half = if user > 0.0 { user } else { 0.5 * cutneighmax };
        if half == 0.0 {
            let (lo, hi) = domain.bounds();
            hi[0] - lo[0]
        } else {
            half
        }
    }

    fn new(domain: &Domain, cutneighmax: f64, user: f64) -> LammpsBins {
        // A tilted box's bins cover its bounding box (`Neighbor::setup_bins`: `boxlo_bound`, `boxhi_bound`).
        let (lo, hi) = domain.bounds();
        let bbox = hi - lo;
        let inv = 1.0 / Self::optimal(domain, cutneighmax, user);
        let mut nbin = [1i64; 3];
        let mut bininv = [0.0; 3];
        for k in 0..3 {
            // static_cast<int> truncates; a zero count becomes one bin; a 2-D box has one z layer.
            nbin[k] = if k < domain.dimension { ((bbox[k] * inv) as i64).max(1) } else { 1 };
            let binsize = bbox[k] / nbin[k] as f64;
            bininv[k] = 1.0 / binsize;
        }
        LammpsBins { lo, hi, nbin, bininv }
    }

    fn coord(&self, x: &Vec3) -> [i64; 3] {
        let mut c = [0i64; 3];
        for k in 0..3 {
            c[k] = if x[k] >= self.hi[k] {
                ((x[k] - self.hi[k]) * self.bininv[k]) as i64 + self.nbin[k]
            } else if x[k] >= self.lo[k] {
                (((x[k] - self.lo[k]) * self.bininv[k]) as i64).min(self.nbin[k] - 1)
            } else {
                ((x[k] - self.lo[k]) * self.bininv[k]) as i64 - 1
            };
        }
        c
    }
}

pub(crate) fn shift_index(s: [i32; 3]) -> u8 {
    ((s[2] + 1) * 9 + (s[1] + 1) * 3 + (s[0] + 1)) as u8
}

/// The displacement of image `idx` of an atom (only along imaged axes). A tilted box's images are along its edge
/// vectors, summed as LAMMPS's forward communication sums a ghost's shift (`AtomVec::pack_comm`: x gets
/// xprd, xy and xz terms in that order, y gets yprd and yz).
pub(crate) fn image_shift(domain: &Domain, idx: u8) -> Vec3 {
    let s = shift_of(idx);
    let prd = domain.prd();
    let on = |k: usize| if domain.imaged(k) { s[k] as f64 } else { 0.0 };
    let mut v = Vec3::zeros();
    if domain.triclinic {
        let (a, b, c) = (on(0), on(1), on(2));
        v[0] = a * prd[0] + b * domain.xy + c * domain.xz;
        v[1] = b * prd[1] + c * domain.yz;
        v[2] = c * prd[2];
        return v;
    }
    for k in 0..3 {
        if domain.imaged(k) {
            v[k] = s[k] as f64 * prd[k];
        }
    }
    v
}

/// Ghost atoms as LAMMPS's brick communication places them, for a tilted box or under `remap v`.
///
/// A ghost made along several axes is a copy of a copy: swap by swap (x, then y, then z) its position takes that
/// swap's shift, `AtomVec::pack_comm`'s dx = pbc[0] xprd + pbc[5] xy + pbc[4] xz, dy = pbc[1] yprd + pbc[3] yz,
/// dz = pbc[2] zprd (a y swap sets pbc[5], a z swap pbc[4] and pbc[3]), and under `remap v` its velocity the same
/// sums of `h_rate` (`pack_comm_vel`). At a re-neighboring step a tilted box's ghosts come from `borders` in
/// fractional coordinates instead: lamda + the image, then `lamda2x` (Verlet converts after `borders`).
#[derive(Clone, Debug, Default)]
pub struct Images {
    /// Per axis, the shift of the swap sending +1 (index 0) or -1 (index 1) images.
    pos: [[Vec3; 2]; 3],
    vel: [[Vec3; 2]; 3],
    imaged: [bool; 3],
    /// The deforming group's bit under `remap v` (0: velocities are the atoms' own).
    pub vremap: u32,
    tilted: bool,
    h: [f64; 6],
    lo: Vec3,
    /// Fractional coordinates at the last build, and whether the next force evaluation is that build's (its
    /// ghosts are `borders`' ones).
    pub lamda: Vec<Vec3>,
    pub fresh: bool,
}

impl Images {
    fn follow(&mut self, domain: &Domain) {
        let prd = domain.prd();
        let (r, (xy, xz, yz)) = (domain.h_rate, (domain.xy, domain.xz, domain.yz));
        for k in 0..3 {
            for (m, sign) in [1.0f64, -1.0].into_iter().enumerate() {
                let mut pbc = [0.0f64; 6];
                pbc[k] = sign;
                if k == 1 {
                    pbc[5] = sign;
                }
                if k == 2 {
                    pbc[4] = sign;
                    pbc[3] = sign;
                }
                self.pos[k][m] = if domain.triclinic {
                    Vec3::new(pbc[0] * prd[0] + pbc[5] * xy + pbc[4] * xz, pbc[1] * prd[1] + pbc[3] * yz, pbc[2] * prd[2])
                } else {
                    Vec3::new(pbc[0] * prd[0], pbc[1] * prd[1], pbc[2] * prd[2])
                };
                self.vel[k][m] = Vec3::new(pbc[0] * r[0] + pbc[5] * r[5] + pbc[4] * r[4], pbc[1] * r[1] + pbc[3] * r[3], pbc[2] * r[2]);
            }
            self.imaged[k] = domain.imaged(k);
        }
        self.vremap = domain.vremap.unwrap_or(0);
        self.tilted = domain.triclinic;
        self.h = domain.h();
        self.lo = domain.lo;
    }

    /// The position of atom `j`'s image `s` (`x`: the atoms' positions).
    #[inline]
    pub fn position(&self, x: &[Vec3], j: usize, s: u8) -> Vec3 {
        let e = shift_of(s);
        if s == NO_SHIFT {
            return x[j];
        }
        if self.fresh && self.tilted {
            let mut l = self.lamda[j];
            for k in 0..3 {
                if e[k] != 0 && self.imaged[k] {
                    l[k] += e[k] as f64;
                }
            }
            return super::domain::lamda2x(&self.h, &self.lo, &l);
        }
        self.chain(&self.pos, x[j], e)
    }

    /// The velocity of atom `j`'s image `s` under `remap v` (`mask`: the atoms' group bits).
    #[inline]
    pub fn velocity(&self, v: &[Vec3], mask: &[u32], j: usize, s: u8) -> Vec3 {
        if s == NO_SHIFT || mask[j] & self.vremap == 0 {
            return v[j];
        }
        self.chain(&self.vel, v[j], shift_of(s))
    }

    fn chain(&self, add: &[[Vec3; 2]; 3], mut g: Vec3, e: [i32; 3]) -> Vec3 {
        for k in 0..3 {
            if e[k] != 0 && self.imaged[k] {
                let d = add[k][usize::from(e[k] < 0)];
                g = Vec3::new(g[0] + d[0], g[1] + d[1], g[2] + d[2]);
            }
        }
        g
    }
}

pub(crate) fn shift_of(idx: u8) -> [i32; 3] {
    let i = idx as i32;
    [i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1]
}


/// The neighbor machinery: settings, the list, and what the rebuild check remembers.
#[derive(Clone, Debug, Default)]
pub struct Neighbor {
    pub settings: NeighborSettings,
    pub list: PairList,
    /// Largest radius sum per type pair plus skin, for binning.
    pub cutneighmax: f64,
    xhold: Vec<Vec3>,
    boxlo_hold: Vec3,
    boxhi_hold: Vec3,
    /// A tilted box's corners at the last build (`Neighbor::corners_hold`).
    corners_hold: [Vec3; 8],
    /// A tilted box's inverse edge matrix at the last build: LAMMPS's `CommBrick::setup` of that build scales
    /// the ghost cutoff to fractional units with it.
    h_inv_hold: [f64; 6],
    pub ago: u64,
    /// Rebuilds during the current run (the setup build is not counted, as in LAMMPS).
    pub nbuilds: u64,
    pub ndanger: u64,
    /// Pair types that can interact at all (no pair style means no list).
    pub pair_active: bool,
    /// `newton` (pair) for the next build: LAMMPS's half/size/bin/newton list instead of newtoff.
    pub newton: bool,
    /// With `neighbor ... multi`: the collections of the current run (set at its setup).
    pub multi: Option<MultiPlan>,
    /// History taken by tags before the atoms were reordered (sort, lost atoms), for the next build.
    stash: Option<HashMap<(i64, i64), Kept>>,
    /// The stash holds each pair from both sides, keyed by (owner's tag now, partner's tag when stashed), and
    /// is read from the row owner's side only (after `retag_stash`).
    stash_directed: bool,
    buffers: BuildBuffers,
}

/// A candidate pair of `find_pairs`: partner `j` (image `s`) for the row of `i`.
#[derive(Clone, Copy, Debug)]
struct Cand {
    i: u32,
    j: u32,
    s: u8,
}

/// A pair on its way into the list: its row `i`, partner `j` (image `s`) and the partner's LAMMPS bin `key`.
#[derive(Clone, Copy, Debug, Default)]
struct Keyed {
    key: [i64; 3],
    j: u32,
    s: u8,
    i: u32,
}

/// What a build works in, kept between builds so that a run that re-neighbors often does not allocate each time.
#[derive(Clone, Debug, Default)]
struct BuildBuffers {
    cands: Vec<Cand>,
    home: Vec<[i64; 3]>,
    keyed: Vec<Keyed>,
    ordered: Vec<Keyed>,
    row_len: Vec<usize>,
    row_at: Vec<usize>,
}

/// One pair's history taken by tags for the next build.
#[derive(Clone, Copy, Debug)]
struct Kept {
    h: History,
    x: Extra,
    touch: bool,
}

impl Kept {
    /// The history as read from the partner's side: vectors flip, the extra slots by `signs` (all flip by default).
    fn flipped(self, signs: Option<Extra>) -> Kept {
        let sg = signs.unwrap_or([-1.0; EXTRA_MAX]);
        Kept { h: [-self.h[0], -self.h[1], -self.h[2]], x: std::array::from_fn(|m| sg[m] * self.x[m]), touch: self.touch }
    }
}

impl Neighbor {
    /// `Neighbor::decide` (called after initial_integrate each step).
    pub fn decide(&mut self, atoms: &Atoms, domain: &Domain) -> bool {
        self.ago += 1;
        let s = &self.settings;
        if self.ago >= s.delay && self.ago % s.every == 0 {
            if !s.check {
                return true;
            }
            self.check_distance(atoms, domain)
        } else {
            false
        }
    }

    fn check_distance(&mut self, atoms: &Atoms, domain: &Domain) -> bool {
        let skin = self.settings.skin;
        let deltasq = if domain.box_changes() && domain.any_periodic() && domain.triclinic {
            // `Neighbor::check_distance` of a tilted box: the two largest corner moves, with LAMMPS's
            // `else if` (a move larger than the largest so far does not pass the old largest on).
            let (mut d1, mut d2) = (0.0f64, 0.0f64);
            for (c, h) in domain.corners().iter().zip(&self.corners_hold) {
                let d = (c - h).norm_squared().sqrt();
                if d > d1 {
                    d1 = d;
                } else if d > d2 {
                    d2 = d;
                }
            }
            let delta = (0.5 * (skin - (d1 + d2))).max(0.0);
            delta * delta
        } else if domain.box_changes() && domain.any_periodic() {
            let d1 = (domain.lo - self.boxlo_hold).norm_squared().sqrt();
            let d2 = (domain.hi - self.boxhi_hold).norm_squared().sqrt();
            let delta = (0.5 * (skin - (d1 + d2))).max(0.0);
            delta * delta
        } else {
            0.25 * skin * skin
        };
        let moved = |(x, h): (&Vec3, &Vec3)| {
            let dx = x[0] - h[0];
            let dy = x[1] - h[1];
            let dz = x[2] - h[2];
            dx * dx + dy * dy + dz * dz > deltasq
        };
        // Every step on every atom: shared between threads on large systems (a yes/no answer, so any
        // split gives the same one).
        let (x, hold) = (&atoms.x, &self.xhold);
        let flag = super::parallel::any_index(x.len().min(hold.len()), |i| moved((&x[i], &hold[i])));
        if flag && self.ago == self.settings.every.max(self.settings.delay) {
            self.ndanger += 1;
        }
        flag
    }

    /// LAMMPS's refusals when it lays out its bins (`NBinStandard::setup_bins`, at a run's setup and at each
    /// re-neighboring of a box that changes): a box too long for int bin counts (typically atoms flung to 1e16
    /// by an unstable step into a shrink-wrapped side), a bin far shorter than the cutoff, or more than INT_MAX
    /// bins with the ghost layers. Only when there is a list to bin for (a pair style).
    pub fn check_bins(&self, domain: &Domain) -> Result<(), BinError> {
        if !self.pair_active {
            return Ok(());
        }
        const MAXSMALLINT: f64 = i32::MAX as f64;
        const SMALL: f64 = 1.0e-6;
        let optimal = LammpsBins::optimal(domain, self.cutneighmax, self.settings.binsize);
        let (blo, bhi) = domain.bounds();
        let bbox = bhi - blo;
        // As LAMMPS: times the inverse (a division could round the other way at the limit).
        let inv = 1.0 / optimal;
        if (0..3).any(|k| bbox[k] * inv > MAXSMALLINT) {
            return Err(BinError::DomainTooLarge);
        }
        let bins = LammpsBins::new(domain, self.cutneighmax, self.settings.binsize);
        let cutghost = self.cutneighmax.max(self.settings.ghost_cutoff);
        let mut mbins: i64 = 1;
        for k in 0..3 {
            let bininv = bins.bininv[k];
            if optimal * bininv > 100.0 {
                return Err(BinError::BinTooSmall);
            }
            // 2-D: one z bin, no ghost layers (`mbinzlo = mbinzhi = 0`).
            if k >= domain.dimension {
                continue;
            }
            // The lowest and highest bins a ghost atom can be in, one more each side for the stencil.
            let low = blo[k] - cutghost - SMALL * bbox[k];
            let mut mlo = ((low - blo[k]) * bininv) as i64;
            if low < blo[k] {
                mlo -= 1;
            }
            let high = bhi[k] + cutghost + SMALL * bbox[k];
            let mhi = ((high - blo[k]) * bininv) as i64;
            mbins = mbins.saturating_mul(mhi - mlo + 3);
        }
        if mbins.saturating_add(1) > i32::MAX as i64 {
            return Err(BinError::TooMany);
        }
        Ok(())
    }

    /// Builds the list from scratch, carrying contact history over by atom tags.
    pub fn build(&mut self, atoms: &Atoms, domain: &Domain) {
        let directed = std::mem::take(&mut self.stash_directed);
        let old = match self.stash.take() {
            Some(m) => m,
            None => self.collect_history(&atoms.tag),
        };
        self.ago = 0;
        self.xhold.clear();
        self.xhold.extend_from_slice(&atoms.x);
        self.boxlo_hold = domain.lo;
        self.boxhi_hold = domain.hi;
        if domain.triclinic {
            self.corners_hold = domain.corners();
            self.h_inv_hold = domain.h_inv();
        }
        self.set_shifts(domain);
        if let Some(im) = self.list.images.as_mut() {
            im.fresh = domain.triclinic;
        }
        let n = atoms.len();
        let mut buf = std::mem::take(&mut self.buffers);
        // LAMMPS's order within a row: its binned list visits the stencil's bins in increasing bin index (z-major)
        // and each bin's atoms in increasing index, so partners come by bin, then by index. That is index order
        // right after a spatial sort (same bins), not after atoms have crossed bins or a shrink-wrapped box has
        // moved the bin edges; the order decides how each force sum rounds.
        if let Some(plan) = &self.multi {
            self.multi_rows(atoms, domain, plan, &mut buf.row_len, &mut buf.ordered);
        } else {
            buf.cands.clear();
            if self.pair_active && n > 0 {
                self.find_pairs(atoms, domain, &mut buf.cands);
            }
            let bins = LammpsBins::new(domain, self.cutneighmax, self.settings.binsize);
            buf.home.clear();
            buf.home.extend(atoms.x.iter().map(|x| bins.coord(x)));
            self.order_rows(atoms, &bins, &atoms.x, domain.triclinic, &mut buf);
        }
        let list = &mut self.list;
        list.newton = self.newton;
        list.start.clear();
        list.j.clear();
        list.shift.clear();
        list.history.clear();
        list.extra.clear();
        list.touch.clear();
        list.start.push(0);
        let signs = list.extra_signs;
        let mut at = 0;
        for (i, &len) in buf.row_len.iter().enumerate() {
            for e in &buf.ordered[at..at + len] {
                let j = e.j;
                list.j.push(j);
                list.shift.push(e.s);
                // Keyed by the partner's tag only, as LAMMPS's fix neigh/history does: a pair keeps its
                // history when one atom is wrapped across a periodic boundary and the image changes.
                let (h, x, t) = if old.is_empty() {
                    ([0.0; 3], [0.0; EXTRA_MAX], false)
                } else {
                    let ti = atoms.tag[i];
                    let tj = atoms.tag[j as usize];
                    if let Some(k) = old.get(&(ti, tj)) {
                        (k.h, k.x, k.touch)
                    } else if let (false, Some(k)) = (directed, old.get(&(tj, ti))) {
                        let k = k.flipped(signs);
                        (k.h, k.x, k.touch)
                    } else {
                        ([0.0; 3], [0.0; EXTRA_MAX], false)
                    }
                };
                list.history.push(h);
                if signs.is_some() {
                    list.extra.push(x);
                }
                list.touch.push(t);
            }
            at += len;
            list.start.push(list.j.len());
        }
        self.buffers = buf;
        list.seal(atoms.len());
    }

    /// An occasional half list built between re-neighborings (`Neighbor::build_one` of a list that is not a copy
    /// of the pair style's, as a compute's list is beside a pair style with history): the pairs within radsum +
    /// skin at the current positions, ordered and split between rows by the bins of the last build (LAMMPS bins the
    /// atoms only when it re-neighbors). Rows as (owner, partner, shift). `None` where the last build's positions
    /// do not cover the atoms, or with `neighbor multi`.
    pub fn occasional_pairs(&self, atoms: &Atoms, domain: &Domain) -> Option<Vec<(u32, u32, u8)>> {
        if self.xhold.len() != atoms.len() || self.multi.is_some() {
            return None;
        }
        let mut buf = BuildBuffers::default();
        if self.pair_active && !atoms.is_empty() {
            self.find_pairs(atoms, domain, &mut buf.cands);
        }
        let bins = LammpsBins::new(domain, self.cutneighmax, self.settings.binsize);
        buf.home.extend(self.xhold.iter().map(|x| bins.coord(x)));
        self.order_rows(atoms, &bins, &self.xhold, domain.triclinic, &mut buf);
        Some(buf.ordered.iter().map(|e| (e.i, e.j, e.s)).collect())
    }

    /// The image shifts for the box as it is now. Called at each build and whenever a fix changes the box between
    /// builds (`fix deform`): LAMMPS's forward communication places each ghost at x + the current period.
    pub fn set_shifts(&mut self, domain: &Domain) {
        for idx in 0..27u8 {
            self.list.shifts[idx as usize] = image_shift(domain, idx);
        }
        if domain.triclinic || domain.vremap.is_some() {
            let im = self.list.images.get_or_insert_with(Box::default);
            im.follow(domain);
        } else {
            self.list.images = None;
        }
    }

    /// Each candidate to its row, in LAMMPS's order (`bin` style). With `newton`, LAMMPS's half/size/bin/newton
    /// selection from `find_pairs`'s candidates (each in-box pair once as (lower, higher index), each image pair
    /// from both sides): an atom lists the partners in its own bin after it (owned atoms of higher index; ghosts
    /// "above and to the right", by z, then y, then x) and every partner in the bins of the upper half stencil,
    /// i.e. in a later bin by (z, y, x). So an in-box pair goes to the row of the atom in the earlier bin, and
    /// exactly one side of an image pair is kept. Without it, in-box pairs stay in the lower index's row. Then each
    /// row is sorted by (partner's bin by z, y, x; partner index; image), a key unique within a row.
    /// `binned`: the positions the atoms were binned at (`buf.home` holds their bins): the build's own, or the
    /// last build's for an occasional list; the tie-break between a ghost and its owner in one bin reads the
    /// current ones.
    ///
    /// A tilted box (`tilted`) selects as LAMMPS's half/size/bin/newton/tri does (`npair_half_size_bin_newton_tri.cpp`):
    /// every partner of the upper half stencil whose position is above the atom's by (z, y, x), ties to the higher
    /// index (a ghost's is above every owned one). So an in-box pair goes to the row of the atom below, an image pair
    /// to the side whose ghost is above.
    fn order_rows(&self, atoms: &Atoms, bins: &LammpsBins, binned: &[Vec3], tilted: bool, buf: &mut BuildBuffers) {
        let later = |b: &[i64; 3], a: &[i64; 3]| (b[2], b[1], b[0]) > (a[2], a[1], a[0]);
        let above = |a: &Vec3, b: &Vec3| (a[2], a[1], a[0]) >= (b[2], b[1], b[0]);
        let home = &buf.home;
        let shifts = &self.list.shifts;
        buf.keyed.clear();
        for c in &buf.cands {
            let (i, j) = (c.i as usize, c.j as usize);
            if c.s == NO_SHIFT {
                // i < j: stays unless j's bin comes first, then it is j's (i is in a later bin of j's stencil); in a
                // tilted box, unless j is below i.
                let theirs = if tilted { !above(&atoms.x[j], &atoms.x[i]) } else { later(&home[i], &home[j]) };
                if self.newton && theirs {
                    buf.keyed.push(Keyed { key: home[i], j: c.i, s: NO_SHIFT, i: c.j });
                } else {
                    buf.keyed.push(Keyed { key: home[j], j: c.j, s: NO_SHIFT, i: c.i });
                }
            } else {
                let xj = atoms.x[j] + shifts[c.s as usize];
                let bj = bins.coord(&(binned[j] + shifts[c.s as usize]));
                if self.newton {
                    let (xi, bi) = (atoms.x[i], home[i]);
                    let keep = if tilted {
                        above(&xj, &xi)
                    } else if bj != bi {
                        later(&bj, &bi)
                    } else {
                        !(xj[2] < xi[2] || (xj[2] == xi[2] && (xj[1] < xi[1] || (xj[1] == xi[1] && xj[0] < xi[0]))))
                    };
                    if !keep {
                        continue;
                    }
                }
                buf.keyed.push(Keyed { key: bj, j: c.j, s: c.s, i: c.i });
            }
        }
        // Grouped by row (a counting sort), then each row by its key.
        let n = atoms.len();
        buf.row_len.clear();
        buf.row_len.resize(n, 0);
        for e in &buf.keyed {
            buf.row_len[e.i as usize] += 1;
        }
        buf.row_at.clear();
        let mut at = 0;
        buf.row_at.extend(buf.row_len.iter().map(|&l| {
            let a = at;
            at += l;
            a
        }));
        buf.ordered.clear();
        buf.ordered.resize(buf.keyed.len(), Keyed::default());
        for e in &buf.keyed {
            let r = &mut buf.row_at[e.i as usize];
            buf.ordered[*r] = *e;
            *r += 1;
        }
        let mut at = 0;
        for &len in &buf.row_len {
            buf.ordered[at..at + len].sort_unstable_by_key(|e| (e.key[2], e.key[1], e.key[0], e.j, e.s));
            at += len;
        }
    }

    /// Takes the contact history by atom tags while the list still indexes the current storage order;
    /// call before the atoms are reordered (the next `build` uses it).
    /// A new pair style starts with no contact history: LAMMPS deletes the old style's `FixNeighHistory` with it
    /// and the next build finds no partner stored.
    pub fn forget_history(&mut self) {
        self.stash = Some(HashMap::default());
        self.stash_directed = false;
        let l = &mut self.list;
        l.history.iter_mut().for_each(|h| *h = [0.0; 3]);
        l.extra.iter_mut().for_each(|x| *x = [0.0; EXTRA_MAX]);
        l.touch.iter_mut().for_each(|t| *t = false);
    }

    pub fn stash_history(&mut self, atoms: &Atoms) {
        self.stash_history_of(&atoms.tag);
    }

    /// `stash_history` for the atoms whose tags are `tag`, the ones the list indexes (the first atoms of a
    /// storage that has since been appended to).
    pub fn stash_history_of(&mut self, tag: &[i64]) {
        if self.stash.is_none() {
            self.stash = Some(self.collect_history(tag));
        }
    }

    /// After the atoms were given new IDs (`delete_atoms ... compress yes`), what LAMMPS's `FixNeighHistory` then
    /// holds: each atom keeps its partners' IDs as they were (`partner[i]`), and the next build looks the row
    /// owner's list up by the partner's new ID (`post_neighbor`). So a pair whose partner was renumbered loses its
    /// history, and a stale ID that now names another atom hands that pair the old history: LAMMPS's behaviour,
    /// reproduced. `new_tag` maps each surviving atom's old ID to its new one.
    pub fn retag_stash(&mut self, new_tag: &HashMap<i64, i64>) {
        let Some(old) = self.stash.take() else { return };
        let signs = self.list.extra_signs;
        let mut directed: HashMap<(i64, i64), Kept> = HashMap::default();
        for ((a, b), k) in old {
            if let Some(&na) = new_tag.get(&a) {
                directed.entry((na, b)).or_insert(k);
            }
            if let Some(&nb) = new_tag.get(&b) {
                directed.entry((nb, a)).or_insert(k.flipped(signs));
            }
        }
        self.stash = Some(directed);
        self.stash_directed = true;
    }

    /// The touching pairs' history by (tag i, tag j). When a pair touches through two images at once
    /// (a box shorter than two diameters) the first one in list order wins, like LAMMPS's first partner match.
    fn collect_history(&self, tag: &[i64]) -> HashMap<(i64, i64), Kept> {
        let mut map = HashMap::default();
        let l = &self.list;
        if l.start.len() != tag.len() + 1 {
            return map;
        }
        for i in 0..tag.len() {
            for p in l.start[i]..l.start[i + 1] {
                if l.touch[p] {
                    let j = l.j[p] as usize;
                    let x = l.extra.get(p).copied().unwrap_or([0.0; EXTRA_MAX]);
                    map.entry((tag[i], tag[j])).or_insert(Kept { h: l.history[p], x, touch: true });
                }
            }
        }
        map
    }

    /// The candidate pairs within the neighbor cutoff: each in-box pair once as (lower, higher index), each pair
    /// through a periodic image from both sides (as LAMMPS's newton-off half list holds them with ghost atoms),
    /// each side tested with its own arithmetic. Bins of at least the cutoff, visited by half a 27-bin stencil,
    /// so each pair of neighboring bins (and image) is met once.
    fn find_pairs(&self, atoms: &Atoms, domain: &Domain, out: &mut Vec<Cand>) {
        let skin = self.settings.skin;
        // LAMMPS's cutoff is 0 with no pair cutoff (no atoms yet); our own bins then keep the skin's size, as
        // they did when the cutoff was always pair cutoff + skin.
        let binsize = if self.cutneighmax > 0.0 { self.cutneighmax } else { skin.max(1e-300) };
        let prd = domain.prd();
        // A tilted box is binned in fractional coordinates, each bin at least a cutoff thick across (the box's
        // width between opposite faces: 1 / |row k of h_inv|), so the 27 neighbouring bins still hold every pair.
        let tilted = domain.triclinic;
        let h_inv = domain.h_inv();
        let across = if tilted {
            let hi = h_inv;
            let w = |a: f64, b: f64, c: f64| 1.0 / (a * a + b * b + c * c).sqrt();
            Vec3::new(w(hi[0], hi[5], hi[4]), w(0.0, hi[1], hi[3]), w(0.0, 0.0, hi[2]))
        } else {
            prd
        };
        let mut nb = [1usize; 3];
        for k in 0..3 {
            nb[k] = ((across[k] / binsize).floor() as usize).max(1);
        }
        let shifts = &self.list.shifts;
        let excluding = !self.settings.exclude.is_empty();
        // The test of one side of a pair: i's position and radius, j's (shifted to its image).
        let near = |pi: &[f64; 4], pj: &[f64; 4], sh: &Vec3| {
            let (xj, yj, zj) = (pj[0] + sh[0], pj[1] + sh[1], pj[2] + sh[2]);
            let dx = pi[0] - xj;
            let dy = pi[1] - yj;
            let dz = pi[2] - zj;
            let rsq = dx * dx + dy * dy + dz * dz;
            let cut = pi[3] + pj[3] + skin;
            rsq <= cut * cut
        };
        let allowed = |i: usize, j: usize| !excluding || !self.settings.excluded(atoms.kind[i], atoms.kind[j]);
        let pack = |i: usize| {
            let x = atoms.x[i];
            [x[0], x[1], x[2], atoms.radius[i]]
        };
        let n = atoms.len();
        // With fewer than 3 bins along a periodic axis the stencil would visit the same bin twice; such tiny
        // boxes fall back to testing every image of every pair.
        if (0..3).any(|k| domain.imaged(k) && nb[k] < 3) {
            for i in 0..n {
                for j in 0..n {
                    for s in 0..27u8 {
                        let sh = shift_of(s);
                        if (0..3).any(|k| sh[k] != 0 && !domain.imaged(k)) || (s == NO_SHIFT && j <= i) {
                            continue;
                        }
                        if allowed(i, j) && near(&pack(i), &pack(j), &shifts[s as usize]) {
                            out.push(Cand { i: i as u32, j: j as u32, s });
                        }
                    }
                }
            }
            return;
        }
        let bin_of = |x: &Vec3| -> usize {
            let mut b = [0usize; 3];
            let l = if tilted { super::domain::x2lamda(&h_inv, &domain.lo, x) } else { Vec3::zeros() };
            for k in 0..3 {
                let c = if tilted { (l[k] * nb[k] as f64).floor() } else { ((x[k] - domain.lo[k]) / prd[k] * nb[k] as f64).floor() };
                b[k] = (c.max(0.0) as usize).min(nb[k] - 1);
            }
            (b[2] * nb[1] + b[1]) * nb[0] + b[0]
        };
        // The atoms by bin, each bin's in increasing index (a counting sort), with their positions and radii
        // packed in that order.
        let nbins = nb[0] * nb[1] * nb[2];
        let bin: Vec<usize> = atoms.x.iter().map(bin_of).collect();
        let mut first = vec![0usize; nbins + 1];
        for &b in &bin {
            first[b + 1] += 1;
        }
        for b in 0..nbins {
            first[b + 1] += first[b];
        }
        let mut fill = first.clone();
        let mut by_bin = vec![0u32; n];
        for (i, &b) in bin.iter().enumerate() {
            by_bin[fill[b]] = i as u32;
            fill[b] += 1;
        }
        let packed: Vec<[f64; 4]> = by_bin.iter().map(|&i| pack(i as usize)).collect();
        // The upper half of the stencil: offsets after (0, 0, 0) by (z, y, x); for a bin away from every face,
        // each is a fixed step in the bin index.
        let half: Vec<[i32; 3]> = (0..27).map(shift_of).filter(|d| (d[2], d[1], d[0]) > (0, 0, 0)).collect();
        let step: Vec<isize> = half.iter().map(|d| (d[2] as isize * nb[1] as isize + d[1] as isize) * nb[0] as isize + d[0] as isize).collect();
        let zero = Vec3::zeros();
        // Only the bins that hold atoms (a poured column fills few of a tall box's bins).
        let mut p0 = 0;
        while p0 < n {
            let a = bin[by_bin[p0] as usize];
            let (a0, a1) = (first[a], first[a + 1]);
            p0 = a1;
            let b = [a % nb[0], (a / nb[0]) % nb[1], a / (nb[0] * nb[1])];
            for p in a0..a1 {
                for q in p + 1..a1 {
                    let (i, j) = (by_bin[p], by_bin[q]);
                    if allowed(i as usize, j as usize) && near(&packed[p], &packed[q], &zero) {
                        out.push(Cand { i, j, s: NO_SHIFT });
                    }
                }
            }
            let inner = (0..3).all(|k| b[k] >= 1 && b[k] + 1 < nb[k]);
            for (d, &st) in half.iter().zip(&step) {
                let (o, s) = if inner {
                    ((a as isize + st) as usize, NO_SHIFT)
                } else {
                    let mut nbr = [0usize; 3];
                    let mut sh = [0i32; 3];
                    let mut inside = true;
                    for k in 0..3 {
                        let c = b[k] as i32 + d[k];
                        if c < 0 || c >= nb[k] as i32 {
                            if !domain.imaged(k) {
                                inside = false;
                                break;
                            }
                            // Wrapping to the far side means the partner's image across the face.
                            let (c, s) = if c < 0 { (c + nb[k] as i32, -1) } else { (c - nb[k] as i32, 1) };
                            nbr[k] = c as usize;
                            sh[k] = s;
                        } else {
                            nbr[k] = c as usize;
                        }
                    }
                    if !inside {
                        continue;
                    }
                    ((nbr[2] * nb[1] + nbr[1]) * nb[0] + nbr[0], shift_index(sh))
                };
                let (o0, o1) = (first[o], first[o + 1]);
                if o0 == o1 {
                    continue;
                }
                for p in a0..a1 {
                    for q in o0..o1 {
                        let (i, j) = (by_bin[p], by_bin[q]);
                        if !allowed(i as usize, j as usize) {
                            continue;
                        }
                        if s == NO_SHIFT {
                            // The distance is symmetric in i and j, so one test decides the pair.
                            if near(&packed[p], &packed[q], &zero) {
                                out.push(if i < j { Cand { i, j, s } } else { Cand { i: j, j: i, s } });
                            }
                        } else {
                            if near(&packed[p], &packed[q], &shifts[s as usize]) {
                                out.push(Cand { i, j, s });
                            }
                            let back = 26 - s;
                            if near(&packed[q], &packed[p], &shifts[back as usize]) {
                                out.push(Cand { i: j, j: i, s: back });
                            }
                        }
                    }
                }
            }
        }
    }

    /// What the rebuild check remembers (positions and box at the last build), for restart files.
    pub fn hold_state(&self) -> (&[Vec3], Vec3, Vec3) {
        (&self.xhold, self.boxlo_hold, self.boxhi_hold)
    }

    /// A tilted box's last build in fractional coordinates, as `CommBrick::borders` saw it: each atom's (after
    /// pbc, exchange and sort) and the box's inverse edge matrix. `None` for an orthogonal box, or when the list
    /// was read from a restart (no build has run yet).
    pub fn tilted_hold(&self) -> Option<(&[Vec3], [f64; 6])> {
        let im = self.list.images.as_ref().filter(|im| im.tilted)?;
        (im.lamda.len() == self.xhold.len()).then_some((im.lamda.as_slice(), self.h_inv_hold))
    }

    /// Restores what `hold_state` returned, so a resumed run decides its next rebuild as the
    /// uninterrupted one would.
    pub fn restore_hold(&mut self, xhold: Vec<Vec3>, lo: Vec3, hi: Vec3) {
        self.xhold = xhold;
        self.boxlo_hold = lo;
        self.boxhi_hold = hi;
    }
}
