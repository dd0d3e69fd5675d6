//! `pair_style granular`: Hooke normal spring, damping models, linear tangential spring with
//! history and Coulomb limit. The kernel follows LAMMPS 29Sep2021's floating-point operation
//! order so single contacts agree bit for bit (`PairGranular::compute`).

#[cfg(target_arch = "x86_64")]
use super::lanes::{self, L4, M4};

#[path = "sheared.rs"]
mod sheared;
use crate::engine::atoms::Atoms;
use crate::engine::neighbor::{History, PairList, NO_SHIFT};
use crate::engine::Vec3;
use crate::engine::libm;

use super::law::{self, Classic, ClassicCoeffs, ClassicGeometry, Coeffs, Geometry, HertzArm, Hist, Setting};
use super::model::{ContactModel, Dynamic, Extra, HistoryLayout, HookeLinearHistory, Kinds, KindsAt, Normal, Tangential, EXTRA_MAX};

/// Below this many atoms the parallel pass costs more in scheduling than it saves (the two-sphere
/// probes); every test scene is above it, so the tests against lmp run the parallel pass.
const PARALLEL_MIN_ATOMS: usize = 64;

/// The per-atom arrays a contact reads, all of the same length n.
pub(super) struct State<'a> {
    /// Position and radius per atom in one row (`PairScratch::packed`, filled for this evaluation).
    packed: &'a [Packed],
    x: &'a [Vec3],
    v: &'a [Vec3],
    omega: &'a [Vec3],
    radius: &'a [f64],
    rmass: &'a [f64],
    kind: &'a [usize],
    /// Group masks, read only under fix freeze (`PairGranular::freeze`).
    mask: &'a [u32],
}

impl State<'_> {
    /// Element `k` of a per-atom array without a bounds check: one check per array and pair was 15 % of
    /// the kernel's instructions (callgrind). Callers pass an owner `i < n` or a partner `j` from a list
    /// that `compute` has checked against n.
    #[inline(always)]
    fn get<T: Copy>(a: &[T], k: usize) -> T {
        debug_assert!(k < a.len());
        // SAFETY: k < a.len() by the callers' contract above (owners from 0..n, partners checked in `compute`).
        unsafe { *a.get_unchecked(k) }
    }
}

/// What one touching pair adds: force on i (minus on j), the torque terms subtracted from i and j,
/// and the virial terms in `Pair::ev_tally_xyz`'s order (dx Fx, dy Fy, dz Fz, dx Fy, dx Fz, dy Fz).
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactOut {
    pub(super) f: [f64; 3],
    pub(super) ti: [f64; 3],
    pub(super) tj: [f64; 3],
    pub(super) virial: [f64; 6],
    /// Twisting and rolling torques (added to i, subtracted from j after `ti`/`tj`): only in `full` scenes.
    pub(super) twist: [f64; 3],
    pub(super) roll: [f64; 3],
}

/// The pair virial tensor (xx yy zz xy xz yz, LAMMPS's `Pair::virial`), tallied as LAMMPS's `Pair::ev_tally_xyz` does with `newton off`: each owned atom
/// of a pair adds half of the pair's terms, so a pair of two owned atoms adds the half twice and a pair through
/// a periodic image (its other side is its own list entry) once. Two halves are not one whole in floating point:
/// summing d·F per pair instead left the pressure 1-3 ulp off lmp's in every colliding deck.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Virial(pub [f64; 6]);

impl Virial {
    #[inline(always)]
    fn tally(&mut self, v: &[f64; 6], direct: bool) {
        for (s, &x) in self.0.iter_mut().zip(v) {
            let h = 0.5 * x;
            *s += h;
            if direct {
                *s += h;
            }
        }
    }

    /// `ev_tally_xyz`'s per-atom tally (`vatom`): half of the pair's terms to one of its atoms.
    #[inline(always)]
    fn tally_atom(a: &mut [f64; 6], v: &[f64; 6]) {
        for (s, &x) in a.iter_mut().zip(v) {
            *s += 0.5 * x;
        }
    }

    /// `ev_tally_xyz` with `newton on`: every pair adds its whole terms once.
    #[inline(always)]
    fn tally_whole(&mut self, v: &[f64; 6]) {
        for (s, &x) in self.0.iter_mut().zip(v) {
            *s += x;
        }
    }
}

/// One contact's virial terms kept by a thread other than the first, summed in list order by the finish.
#[derive(Clone, Copy, Debug, Default)]
struct VirialTerm {
    v: [f64; 6],
    direct: bool,
}

/// Working arrays of the force pass, kept between steps to avoid reallocating.
#[derive(Debug, Default)]
pub struct PairScratch {
    /// The parallel pass's split of the atoms and its per-thread buffers.
    split: Split,
    shares: Vec<std::sync::Mutex<Share>>,
    /// The touching pairs found by `separations` (pair indices, by increasing index within each share).
    touching: Vec<u32>,
    /// Each atom's position and radius in one aligned row, filled at each force evaluation for the
    /// separation sweep (two loads per pair instead of eight).
    packed: Vec<Packed>,
    /// With `newton on`: the force and torque of each ghost atom (`PairList::ghosts`) during the pass.
    ghost_f: Vec<Vec3>,
    ghost_t: Vec<Vec3>,
    /// With `newton on` and the per-atom virial asked for: each ghost's per-atom virial during the pass.
    ghost_v: Vec<[f64; 6]>,
}

impl Clone for PairScratch {
    /// Scratch space holds nothing between force evaluations but the split, which is rebuilt when missing.
    fn clone(&self) -> PairScratch {
        PairScratch::default()
    }
}

/// How the parallel pass shares the atoms: thread t computes the rows `bounds[t]..bounds[t + 1]` and adds their
/// terms to its own atoms at once, except to the atoms marked `deferred`: those also receive terms from lower
/// rows, owned by another thread, which in the serial order come first.
///
/// The shares start with equal pair counts and are then re-balanced by the time each took (`rebalance`): equal
/// pair counts are not equal work (a touching pair costs the contact law, an apart one only the separation test,
/// and the packing is denser at the bottom); measured on the relaxation of the shipped box, equal counts left the
/// second thread 19 % longer than the first. Where the cut falls changes no result: every atom receives its
/// terms in the serial order for any split (tests/threads.rs runs its two-thread scalar variant and a three-thread
/// one with `SABLIER_REBALANCE=shuffle`, which moves the cuts at random every few passes).
#[derive(Clone, Debug, Default)]
struct Split {
    /// The list generation and thread count this split was made for.
    made_for: Option<(u64, usize)>,
    bounds: Vec<usize>,
    deferred: Vec<bool>,
    /// Per share, the longest run of rows whose pairs add only to the share's own atoms and none of them
    /// deferred (`interior`): their contacts go to the plain sink, without the per-contact tests.
    interior: Vec<(usize, usize)>,
    /// Where each share after the first starts, as a fraction of the list's pairs (one per cut), kept across
    /// rebuilds: the work's density along the list changes slowly.
    cuts: Vec<f64>,
    /// When each share finished (ns from the sweep section's start), summed over the `timed` passes since the split was made.
    nanos: Vec<u64>,
    timed: u32,
    policy: Rebalance,
}

/// `SABLIER_REBALANCE`, read when the split is first made: `auto` (the default) moves the cuts by measured
/// time, `off` keeps equal pair counts, `shuffle` (for the tests) moves them pseudo-randomly.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Rebalance {
    #[default]
    Auto,
    Off,
    Shuffle(u64),
}

/// Passes timed before the cuts may move: enough to average out the VM's jitter (a pass is ~0.3 ms), few
/// enough to follow a packing that goes from compact to flying within a tap.
const REBALANCE_PASSES: u32 = 64;
/// The imbalance (slowest share over the mean, minus one) below which the cuts stay where they are.
const REBALANCE_MIN: f64 = 0.02;

/// One term of a pair added later: to atom `atom`, `f` to its force and `t` to its torque.
#[derive(Clone, Copy, Debug)]
struct Term {
    atom: u32,
    f: [f64; 3],
    t: [f64; 3],
}

/// What one thread of the parallel pass leaves for the finish, in its list order: the terms for other
/// threads' atoms (`cross`) and for its own deferred atoms (`deferred`), and its virial terms (thread 0 sums
/// its own in `virial_sum`, the others' follow in order).
#[derive(Debug, Default)]
struct Share {
    cross: Vec<Term>,
    deferred: Vec<Term>,
    /// With `newton on`: terms for atoms of lower shares (a row may list a partner of lower index), which come
    /// after all of those shares' own terms in the serial order.
    down: Vec<Term>,
    /// With `newton on`: the image pairs' partner-side terms, for their ghosts (`atom` is the ghost's index).
    ghost: Vec<Term>,
    virial: Vec<VirialTerm>,
    virial_sum: Virial,
    /// When this share's sweeps ended in the last pass, in ns from the section's start, for `Split::rebalance`.
    nanos: u64,
}

/// One atom's position and radius (x, y, z, r), aligned so one AVX load reads it.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(32))]
pub struct Packed(pub [f64; 4]);

/// The pair style: a coefficient table over type pairs (1-based, square, symmetric).
#[derive(Clone, Debug)]
pub struct PairGranular {
    pub ntypes: usize,
    coeff: Vec<Option<ContactModel>>,
    /// Which entries were set explicitly by pair_coeff (the rest are mixed at init).
    explicit: Vec<bool>,
    /// True when any pair keeps tangential history (LAMMPS's global `tangential_history`).
    pub use_history: bool,
    /// Where each sub-model's history sits (`PairGranular::init_style`), set by `init`.
    pub layout: HistoryLayout,
    /// Some pair has a rolling or twisting model, adhesion beyond contact (JKR) or history beyond the tangential
    /// three: such scenes take the serial pass with the general sink and separation test (`compute_full`).
    full: bool,
    /// The resolved table for the kernel (index `i*(n+1)+j`), rebuilt by `init` at each run's setup so
    /// the per-step force loop reads it without allocating.
    dense: Vec<ContactModel>,
    /// The kinds every type pair shares, when they all do: the lanes need one kind per call.
    uniform: Option<Kinds>,
    /// A classic style (`gran/hooke`, `gran/hooke/history`, `gran/hertz/history`): one law and one set of
    /// coefficients for every type pair, from `pair_style`'s arguments; the table above is then unused.
    pub classic: Option<(Classic, ClassicCoeffs)>,
    /// The four-lane AVX2 kernel computes every pair: the processor has AVX2, every type pair has the same kinds
    /// of sub-models (`uniform`), the scene is not `full`, and `SABLIER_KERNEL` does not say otherwise. Set by `init`.
    lanes: bool,
    /// The separation sweep runs on four lanes (`separation_lanes.rs`): the processor has AVX2 and
    /// `SABLIER_KERNEL` does not say otherwise (any contact model). Set by `init`.
    sweep_lanes: bool,
    /// The group bit of the deck's first fix freeze (0: none), set before each run's `init`: a contact with a
    /// frozen atom takes the other atom's mass as its effective mass (`PairGranular::compute`'s freeze_group_bit).
    /// Granular scenes with a freeze take the `full` pass, classic ones a copy of their loop, so scenes without
    /// one keep their loops as they were.
    pub freeze: u32,
    /// `pair_coeff ... cutoff c` per type pair (index as `coeff`, negative: not given) and `pair_style granular c`
    /// (negative: not given): a neighbor cutoff that replaces the one from the radii (`PairGranular::init_one`).
    cutoff_type: Vec<f64>,
    pub cutoff_global: f64,
}

/// Which kernel computes the contacts. `SABLIER_KERNEL=scalar` (read at each run's setup) forces the scalar one
/// on an AVX2 machine, so the tests can show that both give the same bits; `SABLIER_KERNEL=lanes` requires the
/// AVX2 lanes for every pair and makes the run's setup fail where they cannot run, so that a test machine
/// cannot silently compare the scalar kernel with itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kernel {
    Auto,
    Scalar,
    Lanes,
}

impl Kernel {
    fn from_env() -> Kernel {
        match std::env::var("SABLIER_KERNEL").as_deref() {
            Ok("scalar") => Kernel::Scalar,
            Ok("lanes") => Kernel::Lanes,
            _ => Kernel::Auto,
        }
    }
}

fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    return false;
}

/// A pair that exerts no force: row and column 0 of the 1-based type table, and the placeholder for
/// i-i entries that `init` has already checked are set.
const ZERO_COEFF: ContactModel = ContactModel::ZERO;

/// How an unset i-j entry was resolved, for the warning the interpreter prints.
#[derive(Clone, Debug)]
pub struct MixedPair {
    pub i: usize,
    pub j: usize,
    pub coeff: ContactModel,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum PairInitError {
    #[error("All pair coeffs are not set")]
    NotAllSet,
    #[error("Granular pair style functional forms are different, cannot mix coefficients for types {0} and {1}. This combination must be set explicitly via a pair_coeff command")]
    CannotMix(usize, usize),
    /// `PairGranular::init_style` asks for a neighbor history whenever some pair is JKR (its `touch` flag), but with
    /// no sub-model keeping values its history has zero slots per partner, and LAMMPS 29Sep2021's
    /// `FixNeighHistory::pre_exchange` then stops at the first neighbor list with a JKR contact. sablier refuses
    /// the scene at the same `run`, in LAMMPS's words, rather than give results lmp cannot.
    #[error("Neighbor history overflow, boost neigh_modify one")]
    JkrWithoutHistory,
    #[error("SABLIER_KERNEL=lanes, but the AVX2 contact kernel cannot run here (a processor without AVX2, or a pair model it does not compute)")]
    LanesUnavailable,
}

impl PairGranular {
    /// The table for `ntypes` types; a type count from the input whose (n+1)^2 table cannot be had is LAMMPS's
    /// "Failed to allocate" (it fails on `pair:setflag`, the first of its per-pair arrays).
    pub fn new(ntypes: usize) -> Result<PairGranular, crate::engine::alloc::AllocError> {
        use crate::engine::alloc::filled;
        let n = (ntypes as u128 + 1) * (ntypes as u128 + 1);
        Ok(PairGranular {
            ntypes,
            coeff: filled(n, None, "pair:coeff")?,
            explicit: filled(n, false, "pair:setflag")?,
            use_history: false,
            layout: HistoryLayout::default(),
            full: false,
            freeze: 0,
            dense: filled(n, ZERO_COEFF, "pair:coeff")?,
            uniform: None,
            classic: None,
            lanes: false,
            sweep_lanes: false,
            cutoff_type: filled(n, -1.0, "pair:cutoff_type")?,
            cutoff_global: -1.0,
        })
    }

    fn at(&self, i: usize, j: usize) -> usize {
        i * (self.ntypes + 1) + j
    }

    /// Sets i-j and j-i, as one pair_coeff loop iteration does.
    pub fn set(&mut self, i: usize, j: usize, c: ContactModel) {
        let (a, b) = (self.at(i, j), self.at(j, i));
        self.coeff[a] = Some(c);
        self.coeff[b] = Some(c);
        self.explicit[a] = true;
        self.explicit[b] = true;
    }

    /// `pair_coeff ... cutoff c` for i-j and j-i; negative when the line has no cutoff keyword (it resets an
    /// earlier line's, as LAMMPS's `coeff` stores its default -1).
    pub fn set_cutoff(&mut self, i: usize, j: usize, cut: f64) {
        let (a, b) = (self.at(i, j), self.at(j, i));
        self.cutoff_type[a] = cut;
        self.cutoff_type[b] = cut;
    }

    /// The cutoff `pair_coeff` gave i-j (negative: none).
    pub fn cutoff_of(&self, i: usize, j: usize) -> f64 {
        self.cutoff_type[self.at(i, j)]
    }

    /// The neighbor cutoff of types i and j when the deck fixes it (`PairGranular::init_one`): the pair's own
    /// cutoff if positive, else the global one if positive, else 0 (a cutoff of 0 given to the pair with no
    /// global one); None when neither is given and the cutoff follows from the radii. An unset pair takes the
    /// larger of its types' own cutoffs (current LAMMPS's mixing; 29Sep2021 reads uninitialised memory there).
    pub fn fixed_cutoff(&self, i: usize, j: usize) -> Option<f64> {
        if self.classic.is_some() {
            return None;
        }
        let own = if self.is_explicit(i, j) { self.cutoff_of(i, j) } else { self.cutoff_of(i, i).max(self.cutoff_of(j, j)) };
        if own < 0.0 && self.cutoff_global < 0.0 {
            None
        } else if own > 0.0 {
            Some(own)
        } else if self.cutoff_global > 0.0 {
            Some(self.cutoff_global)
        } else {
            Some(0.0)
        }
    }

    /// Whether any type pair's neighbor cutoff is fixed by the deck rather than by the radii.
    pub fn has_fixed_cutoff(&self) -> bool {
        self.classic.is_none() && (self.cutoff_global >= 0.0 || self.cutoff_type.iter().any(|&c| c >= 0.0))
    }

    pub fn get(&self, i: usize, j: usize) -> Option<&ContactModel> {
        self.coeff[self.at(i, j)].as_ref()
    }

    /// Whether the global virial is LAMMPS's F·r sum under `newton on` (`virial_fdotr`): gran/hooke only.
    fn fdotr(&self) -> bool {
        matches!(self.classic, Some((Classic::Hooke, _)))
    }

    pub fn is_explicit(&self, i: usize, j: usize) -> bool {
        self.explicit[self.at(i, j)]
    }

    /// LAMMPS's `PairGranular::pulloff_distance` for types i and j at radii ri and rj: how far beyond contact a JKR
    /// pair holds (0 for every other model).
    pub fn pulloff_distance(&self, i: usize, j: usize, ri: f64, rj: f64) -> f64 {
        let Some(c) = self.get(i, j).or_else(|| self.get(i, i)) else { return 0.0 };
        if c.normal != Normal::Jkr || self.classic.is_some() {
            return 0.0;
        }
        let reff = ri * rj / (ri + rj);
        if reff <= 0.0 {
            return 0.0;
        }
        let pi = std::f64::consts::PI;
        let e = c.kn * 0.75;
        let a = libm::cbrt(9.0 * pi * c.coh * reff * reff / (4.0 * e));
        a * a / reff - 2.0 * (pi * c.coh * a / e).sqrt()
    }

    /// `Pair::init`'s first test, before the style's own (`init_style`): every type's pair with itself set.
    pub fn check_all_set(&self) -> Result<(), PairInitError> {
        match (1..=self.ntypes).all(|i| self.is_explicit(i, i)) {
            true => Ok(()),
            false => Err(PairInitError::NotAllSet),
        }
    }

    /// `init_one` for every pair: checks i-i are set, mixes unset i-j as current LAMMPS does
    /// (geometric means, models copied from i-i when i-i and j-j agree) and returns the mixed
    /// pairs so the caller can warn. LAMMPS 29Sep2021 instead leaves the mixed models
    /// uninitialised (docs/lammps-semantics.md, "Mixing of unset pairs"); we deliberately do not reproduce that.
    pub fn init(&mut self) -> Result<Vec<MixedPair>, PairInitError> {
        self.check_all_set()?;
        let n = self.ntypes;
        let mut mixed = Vec::new();
        for i in 1..=n {
            for j in (i + 1)..=n {
                if self.is_explicit(i, j) {
                    continue;
                }
                let (a, b) = (self.coeff[self.at(i, i)].unwrap_or(ZERO_COEFF), self.coeff[self.at(j, j)].unwrap_or(ZERO_COEFF));
                if a.kinds() != b.kinds() {
                    return Err(PairInitError::CannotMix(i, j));
                }
                let c = ContactModel::mix(&a, &b);
                let (p, q) = (self.at(i, j), self.at(j, i));
                self.coeff[p] = Some(c);
                self.coeff[q] = Some(c);
                mixed.push(MixedPair { i, j, coeff: c });
            }
        }
        self.layout = self.coeff.iter().flatten().map(HistoryLayout::of).fold(HistoryLayout::default(), HistoryLayout::union);
        self.use_history = self.layout.tangential;
        // LAMMPS quirk: with history on globally, a linear_nohistory pair takes the force-history path.
        if self.use_history {
            for c in self.coeff.iter_mut().flatten() {
                if c.tangential == Tangential::NoHistory {
                    c.tangential = Tangential::ForceHistory;
                }
            }
        }
        if let Some((kind, _)) = self.classic {
            self.use_history = kind.keeps_history();
            self.layout = HistoryLayout { tangential: self.use_history, ..HistoryLayout::default() };
        }
        if self.classic.is_none() && self.layout == HistoryLayout::default() && self.coeff.iter().flatten().any(|c| c.normal == Normal::Jkr) {
            return Err(PairInitError::JkrWithoutHistory);
        }
        self.full = self.classic.is_none() && (self.layout.extra_len() > 0 || self.coeff.iter().flatten().any(|c| c.normal == Normal::Jkr) || self.freeze != 0);
        self.dense = self.coeff.iter().map(|c| c.unwrap_or(ZERO_COEFF)).collect();
        let first = self.coeff[self.at(1.min(n), 1.min(n))].map(|c| c.kinds());
        self.uniform = first.filter(|k| (1..=n).all(|i| (1..=n).all(|j| self.coeff[self.at(i, j)].is_some_and(|c| c.kinds() == *k))));
        // The lanes need AVX2; without it (or when told) every pair takes the scalar kernel.
        let kernel = Kernel::from_env();
        self.sweep_lanes = kernel != Kernel::Scalar && avx2_available();
        self.lanes = self.sweep_lanes && !self.full && self.uniform.is_some() && self.classic.is_none();
        if kernel == Kernel::Lanes && !self.lanes {
            return Err(PairInitError::LanesUnavailable);
        }
        Ok(mixed)
    }

    /// Whether the model needs more than the tangential history or tests contact as JKR does (the `full` pass), which
    /// the tilted boxes' pass (`sheared.rs`) does not do.
    pub fn keeps_extra_history(&self) -> bool {
        self.classic.is_none() && (self.layout.extra_len() > 0 || self.coeff.iter().flatten().any(|c| c.normal == Normal::Jkr))
    }

    /// Pair forces and torques for every listed pair: `atoms.f` and `atoms.torque` are cleared (LAMMPS's
    /// `force_clear`, done here in the pass that packs positions) and receive each pair's terms. With `virial`
    /// (LAMMPS's `vflag`, on at the steps where something reads the pressure) it also returns the virial's
    /// tensor; without, the kernel is compiled with no virial arithmetic at all. With `vatom` (LAMMPS's
    /// `vflag_atom`, at the steps a `compute stress/atom` is invoked) the pass is the serial one and also tallies
    /// each atom's half of its pairs' terms into `vatom` (cleared first, one row per atom; under `newton on` the
    /// ghosts' rows are added to their atoms' as the forces are). `history_update` is false at run setup
    /// (LAMMPS's `update->setupflag`).
    ///
    /// Two sweeps: `separations` finds the listed pairs that touch,
    /// four listed pairs at a time on lanes (`separation_lanes.rs`), then `contacts` runs the contact law on
    /// those, four at a time on lanes when every pair's model allows it (`lanes.rs`). With one thread the
    /// second sweep adds each result to its atoms at once, in list order. With more, each thread runs both
    /// sweeps on its share of rows (`compute_parallel`). Either way every atom receives the same terms in the
    /// same order as in LAMMPS's single loop, so the results are the same bits for any thread count.
    #[allow(clippy::too_many_arguments)]
    pub fn compute(&self, atoms: &mut Atoms, list: &mut PairList, scratch: &mut PairScratch, dt: f64, history_update: bool, virial: bool, vatom: Option<&mut Vec<[f64; 6]>>) -> Option<Virial> {
        let n = atoms.len();
        // The kernel reads partners without bounds checks: the list must index these atoms (it does when
        // built from them, `PairList::seal` checked every partner; a stale list is a bug, stopped
        // here rather than read out of bounds).
        assert!(
            list.natoms == n && list.start.len() == n + 1 && [atoms.x.len(), atoms.v.len(), atoms.omega.len(), atoms.radius.len(), atoms.rmass.len(), atoms.kind.len(), atoms.mask.len()].iter().all(|&l| l == n),
            "pair list out of step with the atoms"
        );
        debug_assert!(list.j.iter().all(|&j| (j as usize) < n));
        assert!(list.owner.len() == list.len(), "pair list not sealed");
        // The touching index is written before it is read: only grown, never cleared.
        if scratch.touching.len() < list.len() {
            scratch.touching.resize(list.len(), 0);
        }
        scratch.packed.resize(n, Packed::default());
        let serial = crate::engine::pool::pool().threads() <= 1 || atoms.len() < PARALLEL_MIN_ATOMS;
        // A tilted box's or `remap v`'s ghosts (chosen once per evaluation, not per pair). The full scenes'
        // extra history and the per-atom virial are not kept there: refused at the run's setup.
        if list.images.is_some() {
            let sum = if virial { self.compute_imaged::<true>(atoms, list, scratch, dt, history_update) } else { self.compute_imaged::<false>(atoms, list, scratch, dt, history_update) };
            return virial.then_some(sum);
        }
        if let Some(va) = vatom {
            // The per-atom virial is the cold path of the steps that output it: one thread, the same bits.
            va.clear();
            va.resize(n, [0.0; 6]);
            let sum = if self.full { self.compute_full(atoms, list, scratch, dt, history_update, va) } else { self.compute_serial::<true, true>(atoms, list, scratch, dt, history_update, va) };
            return virial.then_some(sum);
        }
        if self.full {
            let sum = self.compute_full(atoms, list, scratch, dt, history_update, &mut []);
            return virial.then_some(sum);
        }
        // Without `virial` the sum returned is the empty one.
        let sum = match (serial, virial) {
            (true, true) => self.compute_serial::<true, false>(atoms, list, scratch, dt, history_update, &mut []),
            (true, false) => self.compute_serial::<false, false>(atoms, list, scratch, dt, history_update, &mut []),
            (false, true) if list.newton => self.compute_parallel::<true, true>(atoms, list, scratch, dt, history_update),
            (false, false) if list.newton => self.compute_parallel::<false, true>(atoms, list, scratch, dt, history_update),
            (false, true) => self.compute_parallel::<true, false>(atoms, list, scratch, dt, history_update),
            (false, false) => self.compute_parallel::<false, false>(atoms, list, scratch, dt, history_update),
        };
        virial.then_some(sum)
    }

    /// The serial pass of the `full` scenes (rolling, twisting, JKR, mindlin_rescale): the general separation
    /// test (JKR's pull-off distance for a pair already in contact), the extra history slots, and the twisting and
    /// rolling torques added after the tangential one, as `PairGranular::compute` adds them. One thread: these
    /// scenes are the examples' small ones; the parallel sinks keep one torque term per contact. `vatom`: the
    /// per-atom virial's rows when asked for (else empty).
    fn compute_full(&self, atoms: &mut Atoms, list: &mut PairList, scratch: &mut PairScratch, dt: f64, history_update: bool, vatom: &mut [[f64; 6]]) -> Virial {
        prepare_atoms(&atoms.x, &atoms.radius, &mut atoms.f, &mut atoms.torque, &mut scratch.packed);
        let np = list.j.len();
        if list.extra.len() != np {
            list.extra.resize(np, [0.0; EXTRA_MAX]);
        }
        let stride = self.ntypes + 1;
        let mut k = 0;
        for p in 0..np {
            let i = list.owner[p] as usize;
            let j = list.j[p] as usize;
            let sh = list.shifts[list.shift[p] as usize];
            let c = &self.dense[atoms.kind[i] * stride + atoms.kind[j]];
            let t = if c.normal == Normal::Jkr { jkr_touching(&scratch.packed[i], &scratch.packed[j], &sh, c, list.touch[p]) } else { apart_or_touching(&scratch.packed[i], &scratch.packed[j], &sh) };
            let was = std::mem::replace(&mut list.touch[p], t);
            if was & !t {
                list.history[p] = [0.0; 3];
                list.extra[p] = [0.0; EXTRA_MAX];
            }
            if t {
                scratch.touching[k] = p as u32;
                k += 1;
            }
        }
        let Atoms { x, v, f, omega, torque, radius, rmass, kind, mask, .. } = atoms;
        let state = State { packed: &scratch.packed, x, v, omega, radius, rmass, kind, mask };
        let ng = if list.newton { list.ghosts.parent.len() } else { 0 };
        let (gf, gt) = (zeroed(&mut scratch.ghost_f, ng), zeroed(&mut scratch.ghost_t, ng));
        let per_atom = !vatom.is_empty();
        scratch.ghost_v.clear();
        scratch.ghost_v.resize(if per_atom { ng } else { 0 }, [0.0; 6]);
        let gv = &mut scratch.ghost_v;
        let mut virial = Virial::default();
        for &p in &scratch.touching[..k] {
            let p = p as usize;
            let i = list.owner[p] as usize;
            let j = list.j[p] as usize;
            let shift = list.shift[p];
            let sh = list.shifts[shift as usize];
            let o = self.touching_contact_full(&state, i, j, &sh, &mut list.history[p], &mut list.extra[p], dt, history_update);
            let direct = shift == NO_SHIFT;
            for d in 0..3 {
                f[i][d] += o.f[d];
                torque[i][d] -= o.ti[d];
                torque[i][d] += o.twist[d];
                torque[i][d] += o.roll[d];
            }
            let side = if direct {
                Some((&mut f[j], &mut torque[j]))
            } else if list.newton {
                let g = list.ghosts.of_pair[p] as usize;
                Some((&mut gf[g], &mut gt[g]))
            } else {
                None
            };
            if let Some((fj, tj)) = side {
                for d in 0..3 {
                    fj[d] -= o.f[d];
                    tj[d] -= o.tj[d];
                    tj[d] -= o.twist[d];
                    tj[d] -= o.roll[d];
                }
            }
            if list.newton {
                virial.tally_whole(&o.virial);
            } else {
                virial.tally(&o.virial, direct);
            }
            if per_atom {
                Virial::tally_atom(&mut vatom[i], &o.virial);
                if direct {
                    Virial::tally_atom(&mut vatom[j], &o.virial);
                } else if list.newton {
                    Virial::tally_atom(&mut gv[list.ghosts.of_pair[p] as usize], &o.virial);
                }
            }
        }
        if list.newton {
            reverse_comm(&list.ghosts, f, torque, gf, gt);
            if per_atom {
                reverse_comm_virial(&list.ghosts, vatom, gv);
            }
        }
        virial
    }

    /// One thread in list order; `ATOM`: also the per-atom virial into `vatom` (one row per atom, cleared).
    #[allow(clippy::too_many_arguments)]
    fn compute_serial<const VIR: bool, const ATOM: bool>(&self, atoms: &mut Atoms, list: &mut PairList, scratch: &mut PairScratch, dt: f64, history_update: bool, vatom: &mut [[f64; 6]]) -> Virial {
        prepare_atoms(&atoms.x, &atoms.radius, &mut atoms.f, &mut atoms.torque, &mut scratch.packed);
        let rows = Rows { start: &list.start, j: &list.j, shift: &list.shift, shifts: &list.shifts };
        let k = self.separations(&scratch.packed, &list.owner, &rows, 0..list.j.len(), &mut list.touch, &mut list.history, &mut scratch.touching);
        let Atoms { x, v, f, omega, torque, radius, rmass, kind, mask, .. } = atoms;
        let state = State { packed: &scratch.packed, x, v, omega, radius, rmass, kind, mask };
        let pairs = Touching { p: &scratch.touching[..k], owner: &list.owner, base: 0 };
        if list.newton {
            let ng = list.ghosts.parent.len();
            let (gf, gt) = (zeroed(&mut scratch.ghost_f, ng), zeroed(&mut scratch.ghost_t, ng));
            scratch.ghost_v.clear();
            scratch.ghost_v.resize(if ATOM { ng } else { 0 }, [0.0; 6]);
            let mut sink = ToGhosts::<VIR, ATOM> { f, torque, gf, gt, of_pair: &list.ghosts.of_pair, virial: Virial::default(), vatom, gv: &mut scratch.ghost_v };
            self.contacts_dispatch(&state, &rows, &pairs, &mut list.history, &list.touch, dt, history_update, &mut sink);
            let ToGhosts { f, torque, gf, gt, virial, vatom, gv, .. } = sink;
            let virial = if VIR && self.fdotr() { virial_fdotr(x, f, list, gf) } else { virial };
            reverse_comm(&list.ghosts, f, torque, gf, gt);
            if ATOM {
                reverse_comm_virial(&list.ghosts, vatom, gv);
            }
            return virial;
        }
        let mut sink = AddTo::<VIR, ATOM> { f, torque, virial: Virial::default(), vatom };
        self.contacts_dispatch(&state, &rows, &pairs, &mut list.history, &list.touch, dt, history_update, &mut sink);
        sink.virial
    }

    /// The parallel pass: each thread takes a share of rows (`Split`) and runs both sweeps on it, adding each
    /// result at once to its own atoms that no lower row reaches, and keeping the other terms in list order. Then
    /// each thread adds the kept terms to its own atoms: first those from lower shares' rows (first in the serial
    /// order), share after share, then its own share's deferred terms; thread 0 meanwhile continues the virial
    /// sum with the other shares' terms. Every atom so receives its terms in the serial pass's order.
    ///
    /// Most rows of a share (~90 % on the box) reach only its own atoms, none deferred: their contacts go to a
    /// sink without the per-contact tests (`Plain`), the rows before and after them to the one with the tests
    /// (`ShareSink`). Measured (2 threads, box, 7 alternating runs): relaxation -9.5 % per step, tap -7.3 %;
    /// the tests had made the law ~18 % slower per contact than in the serial pass.
    fn compute_parallel<const VIR: bool, const NEWTON: bool>(&self, atoms: &mut Atoms, list: &mut PairList, scratch: &mut PairScratch, dt: f64, history_update: bool) -> Virial {
        let pool = crate::engine::pool::pool();
        // One share per thread of the pool: what `run_pinned` runs (this pass is chosen when `threads()` said so).
        let nt = pool.size();
        scratch.split.make(list, nt);
        if scratch.shares.len() != nt {
            scratch.shares = (0..nt).map(|_| std::sync::Mutex::new(Share::default())).collect();
        }
        {
            // Each thread packs and clears its own share's atoms (the ones it adds to next, so they stay in its
            // cache); the sweeps start when all are packed, as a share's pairs reach the next share's atoms.
            let bounds = &scratch.split.bounds;
            let (x, radius) = (&atoms.x[..], &atoms.radius[..]);
            let pk = crate::engine::pool::SharedMut::new(&mut scratch.packed);
            let (pf, pt) = (crate::engine::pool::SharedMut::new(&mut atoms.f), crate::engine::pool::SharedMut::new(&mut atoms.torque));
            pool.run_pinned(&|t| {
                let (a0, a1) = (bounds[t], bounds[t + 1]);
                // SAFETY: thread t alone takes atoms a0..a1 of the packed rows, f and torque (all of length n).
                unsafe { prepare_atoms(&x[a0..a1], &radius[a0..a1], pf.chunk(a0, a1), pt.chunk(a0, a1), pk.chunk(a0, a1)) };
            });
        }
        let Atoms { x, v, f, omega, torque, radius, rmass, kind, mask, .. } = atoms;
        let state = State { packed: &scratch.packed, x, v, omega, radius, rmass, kind, mask };
        let rows = Rows { start: &list.start, j: &list.j, shift: &list.shift, shifts: &list.shifts };
        let (split, shares) = (&scratch.split, &scratch.shares);
        let (packed, owner) = (&scratch.packed[..], &list.owner[..]);
        let bounds = &split.bounds;
        {
            // Each share's pair slots (history, touch flag, touching index), handed to its thread.
            let mut jobs = Vec::with_capacity(nt);
            let (mut hist, mut touch) = (&mut list.history[..], &mut list.touch[..]);
            let mut tp = &mut scratch.touching[..rows.j.len()];
            for w in bounds.windows(2) {
                let len = rows.start[w[1]] - rows.start[w[0]];
                let (h0, h1) = std::mem::take(&mut hist).split_at_mut(len);
                let (t0, t1) = std::mem::take(&mut touch).split_at_mut(len);
                let (p0, p1) = std::mem::take(&mut tp).split_at_mut(len);
                jobs.push(std::sync::Mutex::new(Some((h0, t0, p0))));
                (hist, touch, tp) = (h1, t1, p1);
            }
            let (pf, pt) = (crate::engine::pool::SharedMut::new(f), crate::engine::pool::SharedMut::new(torque));
            // Each share's time counts from the section's start, not from when its thread picked it up: the
            // threads should finish together, and a worker that starts late (it was yielding) needs less work.
            let began = std::time::Instant::now();
            pool.run_pinned(&|t| {
                let Some((hist, touch, tp)) = jobs[t].lock().unwrap_or_else(|e| e.into_inner()).take() else {
                    return;
                };
                let (a0, a1) = (bounds[t], bounds[t + 1]);
                let pairs = rows.start[a0]..rows.start[a1];
                let k = self.separations(packed, owner, &rows, pairs.clone(), touch, hist, tp);
                let mut share = shares[t].lock().unwrap_or_else(|e| e.into_inner());
                let share = &mut *share;
                share.cross.clear();
                share.deferred.clear();
                share.down.clear();
                share.ghost.clear();
                // One virial term per touching pair (thread 0 sums its own instead).
                share.virial.resize(if t == 0 || !VIR { 0 } else { k }, VirialTerm::default());
                // SAFETY: thread t alone writes atoms a0..a1 of f and torque (both of length n); shares are disjoint.
                let (fr, tr) = unsafe { (pf.chunk(a0, a1), pt.chunk(a0, a1)) };
                let Share { cross, deferred, down, ghost, virial, virial_sum, nanos } = share;
                // The touching pairs of the interior rows (`Split::interior`) go to the plain sink, the ones before
                // and after to the checking one, in list order; the virial sum or term index runs on through.
                let (r0, r1) = split.interior[t];
                let tp = &tp[..k];
                let k0 = tp.partition_point(|&p| (p as usize) < rows.start[r0]);
                let k1 = tp.partition_point(|&p| (p as usize) < rows.start[r1]);
                let part = |a: usize, b: usize| Touching { p: &tp[a..b], owner, base: pairs.start };
                let newton = Newton::<NEWTON> { of_pair: &list.ghosts.of_pair };
                let mut sink = ShareSink::<VIR, NEWTON> { f: fr, torque: tr, first: a0, end: a1, deferred: &split.deferred, sum_virial: t == 0, virial_sum: Virial::default(), virial_terms: virial, nv: 0, cross, kept: deferred, down, ghost, newton };
                self.contacts_dispatch(&state, &rows, &part(0, k0), hist, touch, dt, history_update, &mut sink);
                if k1 > k0 {
                    let ShareSink { f, torque, virial_sum, virial_terms, nv, ghost, .. } = &mut sink;
                    if t == 0 {
                        let mut plain = Plain::<true, VIR, NEWTON> { f, torque, first: a0, virial_sum: *virial_sum, virial_terms, nv: *nv, ghost, newton };
                        self.contacts_dispatch(&state, &rows, &part(k0, k1), hist, touch, dt, history_update, &mut plain);
                        (*virial_sum, *nv) = (plain.virial_sum, plain.nv);
                    } else {
                        let mut plain = Plain::<false, VIR, NEWTON> { f, torque, first: a0, virial_sum: *virial_sum, virial_terms, nv: *nv, ghost, newton };
                        self.contacts_dispatch(&state, &rows, &part(k0, k1), hist, touch, dt, history_update, &mut plain);
                        (*virial_sum, *nv) = (plain.virial_sum, plain.nv);
                    }
                }
                self.contacts_dispatch(&state, &rows, &part(k1, k), hist, touch, dt, history_update, &mut sink);
                let (nv, sum) = (sink.nv, sink.virial_sum);
                virial.truncate(nv);
                *virial_sum = sum;
                *nanos = began.elapsed().as_nanos() as u64;
            });
        }
        // The finish, one pinned share per thread: an atom of share u receives the kept terms in the serial
        // pass's order, first those of lower shares' rows (their `cross` lists, share after share), then its own
        // share's `deferred` ones; thread u adds them to its own atoms, which are in its cache. Thread 0, whose
        // atoms no lower share reaches, meanwhile continues the virial sum with the other shares' terms (one
        // dependent addition per contact). Serial, the finish took 21 us per step on the box (two threads), half
        // of it cross-core misses on the other share's atoms.
        let guards: Vec<_> = shares.iter().map(|m| m.lock().unwrap_or_else(|e| e.into_inner())).collect();
        let views: Vec<&Share> = guards.iter().map(|g| &**g).collect();
        let virial = std::sync::Mutex::new(Virial::default());
        {
            let (pf, pt) = (crate::engine::pool::SharedMut::new(f), crate::engine::pool::SharedMut::new(torque));
            pool.run_pinned(&|u| {
                let (a0, a1) = (bounds[u], bounds[u + 1]);
                // SAFETY: thread u alone writes atoms a0..a1 of f and torque (both of length n); shares are disjoint.
                let (f, torque) = unsafe { (pf.chunk(a0, a1), pt.chunk(a0, a1)) };
                let mut add = |e: &Term| {
                    let a = e.atom as usize - a0;
                    f[a][0] += e.f[0];
                    f[a][1] += e.f[1];
                    f[a][2] += e.f[2];
                    torque[a][0] += e.t[0];
                    torque[a][1] += e.t[1];
                    torque[a][2] += e.t[2];
                };
                for g in &views[..u] {
                    g.cross.iter().filter(|e| (a0..a1).contains(&(e.atom as usize))).for_each(&mut add);
                }
                views[u].deferred.iter().for_each(&mut add);
                // `newton on`: terms from higher shares' rows come after all of this share's own.
                for g in &views[u + 1..] {
                    g.down.iter().filter(|e| (a0..a1).contains(&(e.atom as usize))).for_each(&mut add);
                }
                if u == 0 {
                    let mut sum = views[0].virial_sum;
                    let newton = Newton::<NEWTON> { of_pair: &list.ghosts.of_pair };
                    for g in &views[1..] {
                        for w in &g.virial {
                            newton.tally(&mut sum, &w.v, w.direct);
                        }
                    }
                    *virial.lock().unwrap_or_else(|e| e.into_inner()) = sum;
                }
            });
        }
        let mut virial = virial.into_inner().unwrap_or_else(|e| e.into_inner());
        if NEWTON {
            // The ghosts' sums in list order (share after share), then their reverse communication: after every
            // pair term of the owned atoms, as in LAMMPS.
            let ng = list.ghosts.parent.len();
            let (gf, gt) = (zeroed(&mut scratch.ghost_f, ng), zeroed(&mut scratch.ghost_t, ng));
            for g in &views {
                for e in &g.ghost {
                    let (a, b) = (&mut gf[e.atom as usize], &mut gt[e.atom as usize]);
                    for d in 0..3 {
                        a[d] += e.f[d];
                        b[d] += e.t[d];
                    }
                }
            }
            if VIR && self.fdotr() {
                virial = virial_fdotr(x, f, list, gf);
            }
            reverse_comm(&list.ghosts, f, torque, gf, gt);
        }
        let nanos: Vec<u64> = guards.iter().map(|g| g.nanos).collect();
        drop(views);
        drop(guards);
        scratch.split.rebalance(list, &nanos);
        virial
    }

    /// The first sweep over the pairs `pairs` (whole rows): writes the touching pairs to the front of `tp` and
    /// returns how many; sets each pair's touch flag and clears the history of the pairs that stopped touching
    /// (so a pair not touching always holds a zero history). On lanes when
    /// `init` allowed it (same pairs found), else pair by pair.
    #[allow(clippy::too_many_arguments)]
    fn separations(&self, packed: &[Packed], owner: &[u32], rows: &Rows, pairs: std::ops::Range<usize>, touch: &mut [bool], hist: &mut [History], tp: &mut [u32]) -> usize {
        assert!(packed.len() == rows.start.len() - 1, "packed rows out of step with the list");
        #[cfg(target_arch = "x86_64")]
        if self.sweep_lanes {
            let tail = |from: usize, k: usize, touch: &mut [bool], hist: &mut [History], tp: &mut [u32]| separations_scalar(packed, owner, rows, pairs.clone(), from, k, touch, hist, tp);
            // SAFETY: the processor has AVX2 (`init` checked); partners and owners index the atoms (`compute`
            // checked the list against them, `seal` every partner and owner) and `packed` holds one row per atom.
            return unsafe { super::separation_lanes::separations4(packed, owner, rows, pairs.clone(), touch, hist, tp, tail) };
        }
        separations_scalar(packed, owner, rows, pairs.clone(), pairs.start, 0, touch, hist, tp)
    }

    /// `contacts`, compiled for AVX2 when the processor has it (each lane operation is then one instruction).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn contacts_dispatch<S: Sink>(&self, state: &State, rows: &Rows, pairs: &Touching, hist: &mut [History], touch: &[bool], dt: f64, history_update: bool, sink: &mut S) {
        #[cfg(target_arch = "x86_64")]
        if self.lanes {
            // SAFETY: the processor has AVX2 (`init` checked).
            unsafe {
                return if self.uniform == HookeLinearHistory::<true>::KINDS {
                    self.contacts_avx2::<S, HookeLinearHistory<true>>(state, rows, pairs, hist, touch, dt, history_update, sink)
                } else if self.uniform == HookeLinearHistory::<false>::KINDS {
                    self.contacts_avx2::<S, HookeLinearHistory<false>>(state, rows, pairs, hist, touch, dt, history_update, sink)
                } else {
                    self.contacts_avx2::<S, Dynamic>(state, rows, pairs, hist, touch, dt, history_update, sink)
                };
            }
        }
        if let Some((kind, c)) = &self.classic {
            return if self.freeze != 0 {
                contacts_classic::<S, true>(*kind, c, state, rows, pairs, hist, dt, history_update, sink, self.freeze)
            } else {
                contacts_classic::<S, false>(*kind, c, state, rows, pairs, hist, dt, history_update, sink, 0)
            };
        }
        if self.uniform == HookeLinearHistory::<true>::KINDS {
            self.contacts_scalar::<S, HookeLinearHistory<true>>(state, rows, pairs, hist, touch, dt, history_update, sink, 0)
        } else {
            self.contacts_scalar::<S, Dynamic>(state, rows, pairs, hist, touch, dt, history_update, sink, 0)
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[allow(clippy::too_many_arguments)]
    /// The second sweep on lanes: the contact law on the touching pairs, four at a time in list order, each
    /// result handed to the sink; the last few pairs go to the scalar kernel. `hist` and `touch` are the
    /// slots of pairs `pairs.base..`.
    unsafe fn contacts_avx2<S: Sink, K: KindsAt>(&self, state: &State, rows: &Rows, pairs: &Touching, hist: &mut [History], touch: &[bool], dt: f64, history_update: bool, sink: &mut S) {
        let (tp, owner, base) = (pairs.p, pairs.owner, pairs.base);
        let mut k = 0;
        {
            let stride = self.ntypes + 1;
            let shift_rows = lanes::shift_rows(rows.shifts);
            // `init` allows the lanes only when every type pair has the same kinds.
            let Some(kinds) = self.uniform else {
                return self.contacts_scalar::<S, Dynamic>(state, rows, pairs, hist, touch, dt, history_update, sink, 0);
            };
            let setting = Setting::pair(kinds, self.layout, history_update, dt);
            assert!(state.packed.len() == state.x.len());
            while k + 4 <= tp.len() {
                let four = |f: &dyn Fn(usize) -> usize| [f(0), f(1), f(2), f(3)];
                let p = four(&|l| State::get(tp, k + l) as usize);
                let i = four(&|l| State::get(owner, p[l]) as usize);
                let j = four(&|l| State::get(rows.j, p[l]) as usize);
                let s4 = four(&|l| State::get(rows.shift, p[l]) as usize & 31);
                // Positions and radii from the packed rows, j's with its image shift (the scalar kernel's
                // `xj + sh`; the radius passes unchanged).
                let (xi, radi) = lanes::packed4(state.packed, &i, None);
                let (xj, radj) = lanes::packed4(state.packed, &j, Some([&shift_rows[s4[0]], &shift_rows[s4[1]], &shift_rows[s4[2]], &shift_rows[s4[3]]]));
                let ci = |l: usize| &self.dense[State::get(state.kind, i[l]) * stride + State::get(state.kind, j[l])];
                let c = [ci(0), ci(1), ci(2), ci(3)];
                let at = |a: &[Vec3], idx: &[usize; 4], d: usize| L4::from_fn(|l| State::get(a, idx[l])[d]);
                let at3 = |a: &[Vec3], idx: &[usize; 4]| [at(a, idx, 0), at(a, idx, 1), at(a, idx, 2)];
                // A pair that was apart holds a zero history (`separations` cleared it).
                let hp = |l: usize| State::get(hist, p[l] - base);
                let hv = [hp(0), hp(1), hp(2), hp(3)];
                let h = |d: usize| L4::from_fn(|l| hv[l][d]);
                let (vi, vj) = (at3(state.v, &i), at3(state.v, &j));
                let (oi, oj) = (at3(state.omega, &i), at3(state.omega, &j));
                let (mi, mj) = (L4::from_fn(|l| State::get(state.rmass, i[l])), L4::from_fn(|l| State::get(state.rmass, j[l])));
                let del = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
                let radsum = radi + radj;
                let kk = K::KINDS.unwrap_or(kinds);
                let zero = L4::splat(0.0);
                let g = Geometry {
                    del,
                    rsq: del[0] * del[0] + del[1] * del[1] + del[2] * del[2],
                    radsum,
                    reff: if kk.needs_reff() { radi * radj / radsum } else { zero },
                    vr: [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]],
                    wr: [radi * oi[0] + radj * oj[0], radi * oi[1] + radj * oj[1], radi * oi[2] + radj * oj[2]],
                    relrot: if kk.needs_relrot() { [oi[0] - oj[0], oi[1] - oj[1], oi[2] - oj[2]] } else { [zero; 3] },
                    meff: mi * mj / (mi + mj),
                };
                let co = |f: &dyn Fn(&ContactModel) -> f64| L4::from_fn(|l| f(c[l]));
                let coeffs = Coeffs {
                    kn: co(&|m| m.kn),
                    eta_n: co(&|m| m.eta_n),
                    coh: if kk.normal.cohesive() { co(&|m| m.coh) } else { zero },
                    kt: co(&|m| m.kt),
                    x_gamma_t: co(&|m| m.x_gamma_t),
                    mu: co(&|m| m.mu),
                    roll: [L4::splat(0.0); 3],
                    twist: [L4::splat(0.0); 3],
                    limit_damping: M4::from_fn(|l| c[l].limit_damping),
                };
                let mut hl = Hist { t: [h(0), h(1), h(2)], a_last: zero, roll: [zero; 3], twist: zero };
                let out = law::granular::<L4, K>(&setting, &coeffs, &g, &mut hl);
                let half = L4::splat(0.5);
                let di = radi - half * out.delta;
                let dj = radj - half * out.delta;
                let [tor1, tor2, tor3] = out.tor;
                let (ti1, ti2, ti3) = (di * tor1, di * tor2, di * tor3);
                let (tj1, tj2, tj3) = (dj * tor1, dj * tor2, dj * tor3);
                let [fx, fy, fz] = out.f;
                let (v1, v2, v3) = (del[0] * fx, del[1] * fy, del[2] * fz);
                let (v4, v5, v6) = (del[0] * fy, del[0] * fz, del[1] * fz);
                // One by one, not with `array::map`: its closure is compiled without AVX and would call the store.
                let (fx, fy, fz) = (fx.to_array(), fy.to_array(), fz.to_array());
                let (v1, v2, v3) = (v1.to_array(), v2.to_array(), v3.to_array());
                let (v4, v5, v6) = (v4.to_array(), v5.to_array(), v6.to_array());
                let (ti1, ti2, ti3) = (ti1.to_array(), ti2.to_array(), ti3.to_array());
                let (tj1, tj2, tj3) = (tj1.to_array(), tj2.to_array(), tj3.to_array());
                let [h0, h1, h2] = hl.t;
                let (h0, h1, h2) = (h0.to_array(), h1.to_array(), h2.to_array());
                for l in 0..4 {
                    hist[p[l] - base] = [h0[l], h1[l], h2[l]];
                    let o = ContactOut { f: [fx[l], fy[l], fz[l]], ti: [ti1[l], ti2[l], ti3[l]], tj: [tj1[l], tj2[l], tj3[l]], virial: [v1[l], v2[l], v3[l], v4[l], v5[l], v6[l]], twist: [0.0; 3], roll: [0.0; 3] };
                    sink.take(i[l], p[l], State::get(rows.j, p[l]) as usize, State::get(rows.shift, p[l]), &o);
                }
                k += 4;
            }
        }
        self.contacts_scalar::<S, K>(state, rows, pairs, hist, touch, dt, history_update, sink, k)
    }

    /// The second sweep one pair at a time, from the `from`-th touching pair on.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn contacts_scalar<S: Sink, K: KindsAt>(&self, state: &State, rows: &Rows, pairs: &Touching, hist: &mut [History], touch: &[bool], dt: f64, history_update: bool, sink: &mut S, from: usize) {
        let (tp, owner, base) = (pairs.p, pairs.owner, pairs.base);
        for &p in &tp[from..] {
            let p = p as usize;
            let i = owner[p] as usize;
            let j = rows.j[p] as usize;
            let sh = rows.shifts[rows.shift[p] as usize];
            let c = self.touching_contact::<K>(state, i, j, &sh, &mut hist[p - base], touch[p - base], dt, history_update);
            sink.take(i, p, j, rows.shift[p], &c);
        }
    }

    /// The contact law for a pair `apart_or_touching` found touching (the separation is recomputed: the
    /// same operations give the same bits, and it is cheaper than storing it).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn touching_contact<K: KindsAt>(&self, s: &State, i: usize, j: usize, sh: &Vec3, h: &mut History, touched: bool, dt: f64, history_update: bool) -> ContactOut {
        // `touched`: the flag the separation sweep set (a pair not touching before holds zero history).
        debug_assert!(touched, "the separation sweep sets the flag of a touching pair");
        let c = &self.dense[State::get(s.kind, i) * (self.ntypes + 1) + State::get(s.kind, j)];
        let setting = Setting::pair(c.kinds(), self.layout, history_update, dt);
        let (g, radi, radj) = pair_geometry(s, i, j, sh, &K::KINDS.unwrap_or(setting.kinds));
        let mut hist = Hist { t: *h, a_last: 0.0, roll: [0.0; 3], twist: 0.0 };
        let out = law::granular::<f64, K>(&setting, &Coeffs::of(c), &g, &mut hist);
        *h = hist.t;
        contact_out(&out, &g.del, radi, radj)
    }

    /// `touching_contact` with the extra history slots (`extra`) and the rolling and twisting torques.
    #[allow(clippy::too_many_arguments)]
    fn touching_contact_full(&self, s: &State, i: usize, j: usize, sh: &Vec3, h: &mut History, x: &mut Extra, dt: f64, history_update: bool) -> ContactOut {
        let c = &self.dense[State::get(s.kind, i) * (self.ntypes + 1) + State::get(s.kind, j)];
        let setting = Setting::pair(c.kinds(), self.layout, history_update, dt);
        let (mut g, radi, radj) = pair_geometry(s, i, j, sh, &setting.kinds);
        if self.freeze != 0 {
            g.meff = frozen_meff(s, i, j, g.meff, self.freeze);
        }
        let l = self.layout;
        let (ra, ta) = (l.roll_at(), l.twist_at());
        let mut hist = Hist { t: *h, a_last: x[0], roll: [x[ra], x[ra + 1], x[ra + 2]], twist: x[ta] };
        let out = law::granular::<f64, Dynamic>(&setting, &Coeffs::of(c), &g, &mut hist);
        *h = hist.t;
        if l.rescale {
            x[0] = hist.a_last;
        }
        if l.roll {
            x[ra..ra + 3].copy_from_slice(&hist.roll);
        }
        if l.twist {
            x[ta] = hist.twist;
        }
        let mut o = contact_out(&out, &g.del, radi, radj);
        o.twist = out.twist;
        o.roll = out.roll;
        o
    }
}

/// The second sweep under a classic pair style, pair by pair (`PairGranHookeHistory::compute` and its siblings):
/// LAMMPS's lever arm is the radius itself (`torque[i] -= radi*tor1`), not `radi - delta/2`.
#[allow(clippy::too_many_arguments)]
fn contacts_classic<S: Sink, const FREEZE: bool>(kind: Classic, c: &ClassicCoeffs, s: &State, rows: &Rows, pairs: &Touching, hist: &mut [History], dt: f64, history_update: bool, sink: &mut S, freeze: u32) {
    let (tp, owner, base) = (pairs.p, pairs.owner, pairs.base);
    for &p in tp {
        let p = p as usize;
        let i = owner[p] as usize;
        let j = rows.j[p] as usize;
        let sh = rows.shifts[rows.shift[p] as usize];
        // The classic laws read neither the effective radius nor the relative spin: a Hooke model's kinds say so.
        let (mut g, radi, radj) = pair_geometry(s, i, j, &sh, &ContactModel::ZERO.kinds());
        if FREEZE {
            g.meff = frozen_meff(s, i, j, g.meff, freeze);
        }
        let geo = ClassicGeometry { del: g.del, rsq: g.rsq, radsum: g.radsum, vr: g.vr, wr: g.wr, meff: g.meff, arm: HertzArm::Pair { radi, radj } };
        let out = law::classic(kind, c, &geo, &mut hist[p - base], dt, history_update);
        sink.take(i, p, j, rows.shift[p], &with_arms(out.f, out.tor, &g.del, radi, radj));
    }
}

/// The effective mass of a contact under fix freeze: a frozen atom's partner's mass (i tested first, then j).
#[inline(always)]
fn frozen_meff(s: &State, i: usize, j: usize, meff: f64, freeze: u32) -> f64 {
    let mut m = meff;
    if State::get(s.mask, i) & freeze != 0 {
        m = State::get(s.rmass, j);
    }
    if State::get(s.mask, j) & freeze != 0 {
        m = State::get(s.rmass, i);
    }
    m
}

/// A pair's geometry as `PairGranular::compute` derives it (j's position with its image shift, as LAMMPS's ghost
/// atom holds it), and the two radii.
#[inline(always)]
fn pair_geometry(s: &State, i: usize, j: usize, sh: &Vec3, k: &Kinds) -> (Geometry<f64>, f64, f64) {
    let g3 = |a: &[Vec3], k: usize| -> [f64; 3] {
        let v = State::get(a, k);
        [v[0], v[1], v[2]]
    };
    let (xi, xj) = (g3(s.x, i), g3(s.x, j));
    let xj0 = xj[0] + sh[0];
    let xj1 = xj[1] + sh[1];
    let xj2 = xj[2] + sh[2];
    let delx = xi[0] - xj0;
    let dely = xi[1] - xj1;
    let delz = xi[2] - xj2;
    let rsq = delx * delx + dely * dely + delz * delz;
    let radi = State::get(s.radius, i);
    let radj = State::get(s.radius, j);
    let radsum = radi + radj;
    let (vi, vj) = (g3(s.v, i), g3(s.v, j));
    let (oi, oj) = (g3(s.omega, i), g3(s.omega, j));
    let mi = State::get(s.rmass, i);
    let mj = State::get(s.rmass, j);
    let g = Geometry {
        del: [delx, dely, delz],
        rsq,
        radsum,
        reff: if k.needs_reff() { radi * radj / radsum } else { 0.0 },
        vr: [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]],
        wr: [radi * oi[0] + radj * oj[0], radi * oi[1] + radj * oj[1], radi * oi[2] + radj * oj[2]],
        relrot: if k.needs_relrot() { [oi[0] - oj[0], oi[1] - oj[1], oi[2] - oj[2]] } else { [0.0; 3] },
        meff: mi * mj / (mi + mj),
    };
    (g, radi, radj)
}

/// The law's result as the sinks add it: the lever arms radi - delta/2 and radj - delta/2 of LAMMPS's
/// `dist_to_contact`, and the virial terms.
#[inline(always)]
fn contact_out(out: &law::LawOut<f64>, del: &[f64; 3], radi: f64, radj: f64) -> ContactOut {
    with_arms(out.f, out.tor, del, radi - 0.5 * out.delta, radj - 0.5 * out.delta)
}

/// A contact's force, its torque term times each atom's lever arm (`di`, `dj`), and the virial terms.
#[inline(always)]
fn with_arms(f: [f64; 3], tor: [f64; 3], del: &[f64; 3], di: f64, dj: f64) -> ContactOut {
    let [fx, fy, fz] = f;
    let [tor1, tor2, tor3] = tor;
    ContactOut {
        f: [fx, fy, fz],
        ti: [di * tor1, di * tor2, di * tor3],
        tj: [dj * tor1, dj * tor2, dj * tor3],
        virial: [del[0] * fx, del[1] * fy, del[2] * fz, del[0] * fy, del[0] * fz, del[1] * fz],
        twist: [0.0; 3],
        roll: [0.0; 3],
    }
}

/// The pass over the atoms before the sweeps: packs position and radius for the separation sweep and clears
/// force and torque (LAMMPS's `force_clear`). All slices are the same atoms.
fn prepare_atoms(x: &[Vec3], radius: &[f64], f: &mut [Vec3], torque: &mut [Vec3], packed: &mut [Packed]) {
    for ((pk, (x, &r)), (f, t)) in packed.iter_mut().zip(x.iter().zip(radius)).zip(f.iter_mut().zip(torque.iter_mut())) {
        *pk = Packed([x[0], x[1], x[2], r]);
        *f = Vec3::zeros();
        *t = Vec3::zeros();
    }
}

/// The list's structure, shared by both sweeps.
pub(super) struct Rows<'a> {
    pub start: &'a [usize],
    pub j: &'a [u32],
    pub shift: &'a [u8],
    pub shifts: &'a [Vec3; 27],
}

/// Touching pairs found by `separations`: pair indices in list order, the list's owner of every pair
/// (`PairList::owner`, indexed by pair), and `base`, the index of the first pair of the rows they come from.
struct Touching<'a> {
    p: &'a [u32],
    owner: &'a [u32],
    base: usize,
}

/// The first sweep over the pairs `pairs` (whole rows), from pair `from` on with `k` touching pairs already
/// found: writes the touching pairs to `tp[k..]` and returns the final count;
/// sets the touch flag (`touch`, slots from the range's first pair) of every pair to whether it touches, and
/// clears the history (`hist`, same slots) of the pairs that touched and no longer do.
#[allow(clippy::too_many_arguments)]
fn separations_scalar(packed: &[Packed], owner: &[u32], rows: &Rows, pairs: std::ops::Range<usize>, from: usize, mut k: usize, touch: &mut [bool], hist: &mut [History], tp: &mut [u32]) -> usize {
    let base = pairs.start;
    let (jl, shl, shifts) = (rows.j, rows.shift, rows.shifts);
    assert!(touch.len() >= pairs.end - base && hist.len() >= pairs.end - base && tp.len() >= pairs.end - base && owner.len() >= pairs.end && jl.len() >= pairs.end && shl.len() >= pairs.end);
    for p in from..pairs.end {
        let i = State::get(owner, p) as usize;
        let j = State::get(jl, p) as usize;
        let sh = shifts[State::get(shl, p) as usize];
        let t = apart_or_touching(&State::get(packed, i), &State::get(packed, j), &sh);
        // SAFETY: k <= p - base < pairs' length <= touch.len(), hist.len(), tp.len() (asserted above).
        unsafe {
            *tp.get_unchecked_mut(k) = p as u32;
            // A pair that stops touching loses its history now, so that a pair not touching always holds a zero
            // history and the contact law reads it without testing the flag. The branch is on "touched and no
            // longer does", a few pairs per step, not on whether a pair touches (a coin toss the predictor loses
            // half the time: perf, that branch with a clearing store made this sweep a third of the step).
            let was = std::mem::replace(touch.get_unchecked_mut(p - base), t);
            if was & !t {
                *hist.get_unchecked_mut(p - base) = [0.0; 3];
            }
        }
        k += t as usize;
    }
    k
}

/// Where the second sweep puts each contact's result.
trait Sink {
    fn take(&mut self, i: usize, p: usize, j: usize, shift: u8, c: &ContactOut);
}

/// The serial pass's sink: adds each result to its atoms at once, in the order given, and sums the virial in
/// the same order; with `ATOM`, each owned atom's half of the terms to its row of `vatom`.
struct AddTo<'a, const VIR: bool, const ATOM: bool> {
    f: &'a mut [Vec3],
    torque: &'a mut [Vec3],
    virial: Virial,
    vatom: &'a mut [[f64; 6]],
}

impl<const VIR: bool, const ATOM: bool> Sink for AddTo<'_, VIR, ATOM> {
    #[inline(always)]
    fn take(&mut self, i: usize, _p: usize, j: usize, shift: u8, c: &ContactOut) {
        let direct = shift == NO_SHIFT;
        add_terms(self.f, self.torque, i, j, 0, direct, c);
        if VIR {
            self.virial.tally(&c.virial, direct);
        }
        if ATOM {
            Virial::tally_atom(&mut self.vatom[i], &c.virial);
            if direct {
                Virial::tally_atom(&mut self.vatom[j], &c.virial);
            }
        }
    }
}

/// The serial pass's sink under `newton on`: as `AddTo`, except that an image pair's partner side goes to its
/// ghost atom, and the virial takes each pair's whole terms (`ev_tally_xyz` with newton on); with `ATOM`, each
/// side's half of the terms to its atom's or ghost's row (`gv`).
struct ToGhosts<'a, const VIR: bool, const ATOM: bool> {
    f: &'a mut [Vec3],
    torque: &'a mut [Vec3],
    gf: &'a mut [Vec3],
    gt: &'a mut [Vec3],
    of_pair: &'a [u32],
    virial: Virial,
    vatom: &'a mut [[f64; 6]],
    gv: &'a mut [[f64; 6]],
}

impl<const VIR: bool, const ATOM: bool> Sink for ToGhosts<'_, VIR, ATOM> {
    #[inline(always)]
    fn take(&mut self, i: usize, p: usize, j: usize, shift: u8, c: &ContactOut) {
        let direct = shift == NO_SHIFT;
        add_terms(self.f, self.torque, i, j, 0, direct, c);
        if !direct {
            let g = self.of_pair[p] as usize;
            let (f, t) = (&mut self.gf[g], &mut self.gt[g]);
            f[0] -= c.f[0];
            f[1] -= c.f[1];
            f[2] -= c.f[2];
            t[0] -= c.tj[0];
            t[1] -= c.tj[1];
            t[2] -= c.tj[2];
        }
        if VIR {
            self.virial.tally_whole(&c.virial);
        }
        if ATOM {
            Virial::tally_atom(&mut self.vatom[i], &c.virial);
            let side = if direct { &mut self.vatom[j] } else { &mut self.gv[self.of_pair[p] as usize] };
            Virial::tally_atom(side, &c.virial);
        }
    }
}

/// `v` as `n` zero vectors (LAMMPS clears the ghosts' forces with the owned atoms' under newton on).
fn zeroed(v: &mut Vec<Vec3>, n: usize) -> &mut [Vec3] {
    v.clear();
    v.resize(n, Vec3::zeros());
    v
}

/// `Pair::virial_fdotr_compute`, which LAMMPS uses for the global virial instead of the pairwise tally when
/// `newton on` and the style allows it (`gran/hooke` does, unlike gran/hooke/history and granular, whose
/// constructors set `no_virial_fdotr_compute`): Σ f·x per axis over the owned atoms in storage order, then over
/// the ghost atoms in LAMMPS's order, before their forces go back to their owners. Ghosts without force add
/// nothing, so only the list's ghosts are summed, ordered as `CommBrick::borders` makes them: swap by swap, and
/// within a swap in the order of the atoms (then earlier ghosts) they were copied from.
fn virial_fdotr(x: &[Vec3], f: &[Vec3], list: &PairList, gf: &[Vec3]) -> Virial {
    use crate::engine::neighbor::{shift_index, shift_of, GhostParent};
    let g = &list.ghosts;
    let ng = g.parent.len();
    let mut v = Virial::default();
    for (xi, fi) in x.iter().zip(f) {
        fdotr_add(&mut v, fi, xi);
    }
    if ng == 0 {
        return v;
    }
    // Each ghost's atom and shift: from the pairs that reach it, then up the parents (a parent's shift lacks the
    // child's highest non-zero component, its swap's dimension).
    let mut atom = vec![u32::MAX; ng];
    let mut shift = vec![[0i32; 3]; ng];
    for p in 0..list.j.len() {
        let k = g.of_pair[p];
        if k != u32::MAX && atom[k as usize] == u32::MAX {
            let (mut k, mut s) = (k as usize, shift_of(list.shift[p]));
            loop {
                atom[k] = list.j[p];
                shift[k] = s;
                let d = (0..3).rev().find(|&d| s[d] != 0).unwrap_or(0);
                s[d] = 0;
                match g.parent[k] {
                    GhostParent::Ghost(q) if atom[q as usize] == u32::MAX => k = q as usize,
                    _ => break,
                }
            }
        }
    }
    let swap = |k: usize| {
        let s = shift[k];
        let d = (0..3).rev().find(|&d| s[d] != 0).unwrap_or(0);
        2 * d + usize::from(s[d] < 0)
    };
    // LAMMPS's index of each ghost: by swap, then by the index of what it was copied from.
    let n = x.len();
    let mut rank = vec![usize::MAX; ng];
    let mut next = n;
    for w in 0..6 {
        let mut these: Vec<(usize, usize)> = (0..ng)
            .filter(|&k| swap(k) == w)
            .map(|k| {
                let from = match g.parent[k] {
                    GhostParent::Atom(a) => a as usize,
                    GhostParent::Ghost(q) => rank[q as usize],
                };
                (from, k)
            })
            .collect();
        these.sort_unstable();
        for (_, k) in these {
            rank[k] = next;
            next += 1;
        }
    }
    let mut order: Vec<usize> = (0..ng).collect();
    order.sort_unstable_by_key(|&k| rank[k]);
    for k in order {
        let xa = x[atom[k] as usize];
        let s = shift[k];
        // The ghost's coordinates as `AtomVec::pack_border` makes them: the owner's plus the period, per axis.
        let xg = xa + list.shifts[shift_index(s) as usize];
        fdotr_add(&mut v, &gf[k], &xg);
    }
    v
}

/// One atom's terms of `Pair::virial_fdotr_compute`, in its order.
#[inline(always)]
fn fdotr_add(v: &mut Virial, f: &Vec3, x: &Vec3) {
    v.0[0] += f[0] * x[0];
    v.0[1] += f[1] * x[1];
    v.0[2] += f[2] * x[2];
    v.0[3] += f[1] * x[0];
    v.0[4] += f[2] * x[0];
    v.0[5] += f[2] * x[1];
}

/// LAMMPS's reverse communication of force and torque after the pair pass (`CommBrick::reverse_comm`, one
/// process): each ghost's sums are added to the atom or ghost it was copied from, swap by swap from the last.
fn reverse_comm(g: &crate::engine::neighbor::Ghosts, f: &mut [Vec3], torque: &mut [Vec3], gf: &mut [Vec3], gt: &mut [Vec3]) {
    use crate::engine::neighbor::GhostParent;
    for &k in &g.order {
        let (df, dt) = (gf[k as usize], gt[k as usize]);
        let (tf, tt) = match g.parent[k as usize] {
            GhostParent::Atom(a) => (&mut f[a as usize], &mut torque[a as usize]),
            GhostParent::Ghost(q) => (&mut gf[q as usize], &mut gt[q as usize]),
        };
        for d in 0..3 {
            tf[d] += df[d];
            tt[d] += dt[d];
        }
    }
}

/// The per-atom virial's reverse communication (`ComputeStressAtom`'s `reverse_comm_compute`): in the order of
/// the forces' (`reverse_comm`).
fn reverse_comm_virial(g: &crate::engine::neighbor::Ghosts, vatom: &mut [[f64; 6]], gv: &mut [[f64; 6]]) {
    use crate::engine::neighbor::GhostParent;
    for &k in &g.order {
        let d = gv[k as usize];
        let t = match g.parent[k as usize] {
            GhostParent::Atom(a) => &mut vatom[a as usize],
            GhostParent::Ghost(q) => &mut gv[q as usize],
        };
        for (s, x) in t.iter_mut().zip(d) {
            *s += x;
        }
    }
}

/// Adds one contact's terms to its owner `i` and, for a pair not through a periodic image (`direct`), to its
/// partner `j`: force on i, minus on j, the torque terms subtracted from both; the slices start at atom `first`.
/// (An image pair's j side is its own list entry.)
#[inline(always)]
fn add_terms(f: &mut [Vec3], torque: &mut [Vec3], i: usize, j: usize, first: usize, direct: bool, c: &ContactOut) {
    let i = i - first;
    f[i][0] += c.f[0];
    f[i][1] += c.f[1];
    f[i][2] += c.f[2];
    torque[i][0] -= c.ti[0];
    torque[i][1] -= c.ti[1];
    torque[i][2] -= c.ti[2];
    if direct {
        let j = j - first;
        f[j][0] -= c.f[0];
        f[j][1] -= c.f[1];
        f[j][2] -= c.f[2];
        torque[j][0] -= c.tj[0];
        torque[j][1] -= c.tj[1];
        torque[j][2] -= c.tj[2];
    }
}

/// What the parallel sinks need under `newton on` (`ON` false: `newton off`, and the sinks are compiled without
/// any of it: a run-time flag there cost the two-thread relaxation of the box 15 %).
#[derive(Clone, Copy)]
struct Newton<'a, const ON: bool> {
    /// Per pair, its ghost (`Ghosts::of_pair`).
    of_pair: &'a [u32],
}

impl<const ON: bool> Newton<'_, ON> {
    /// The pair's virial terms: whole under `newton on`, else half per owned atom.
    #[inline(always)]
    fn tally(&self, sum: &mut Virial, v: &[f64; 6], direct: bool) {
        if ON {
            sum.tally_whole(v);
        } else {
            sum.tally(v, direct);
        }
    }

    /// Keeps an image pair's partner-side terms for its ghost, under `newton on`.
    #[inline(always)]
    fn keep_ghost(&self, ghost: &mut Vec<Term>, p: usize, c: &ContactOut) {
        if ON {
            ghost.push(Term { atom: self.of_pair[p], f: [-c.f[0], -c.f[1], -c.f[2]], t: [-c.tj[0], -c.tj[1], -c.tj[2]] });
        }
    }
}

/// A thread's sink in the parallel pass for its interior rows (`Split::interior`): both atoms of every pair are
/// its own and none is deferred, so each result is added at once, as `AddTo` does, to the share's slices
/// (`first` is the share's first atom). The virial is summed (`SUM`, thread 0) or stored term by term.
struct Plain<'a, const SUM: bool, const VIR: bool, const NEWTON: bool> {
    f: &'a mut [Vec3],
    torque: &'a mut [Vec3],
    first: usize,
    virial_sum: Virial,
    virial_terms: &'a mut [VirialTerm],
    nv: usize,
    ghost: &'a mut Vec<Term>,
    newton: Newton<'a, NEWTON>,
}

impl<const SUM: bool, const VIR: bool, const NEWTON: bool> Sink for Plain<'_, SUM, VIR, NEWTON> {
    #[inline(always)]
    fn take(&mut self, i: usize, p: usize, j: usize, shift: u8, c: &ContactOut) {
        let direct = shift == NO_SHIFT;
        add_terms(self.f, self.torque, i, j, self.first, direct, c);
        if NEWTON && !direct {
            self.newton.keep_ghost(self.ghost, p, c);
        }
        if VIR && SUM {
            self.newton.tally(&mut self.virial_sum, &c.virial, direct);
        } else if VIR {
            self.virial_terms[self.nv] = VirialTerm { v: c.virial, direct };
            self.nv += 1;
        }
    }
}

/// A thread's sink in the parallel pass: `f` and `torque` are its atoms `first..end`. Terms for its deferred
/// atoms and for atoms beyond `end` (a pair's j is above its owner) are kept in the share as additions
/// (`a - b` is `a + (-b)` in IEEE arithmetic, so a kept `-b` added later gives the same bits).
struct ShareSink<'a, const VIR: bool, const NEWTON: bool> {
    f: &'a mut [Vec3],
    torque: &'a mut [Vec3],
    first: usize,
    end: usize,
    deferred: &'a [bool],
    sum_virial: bool,
    /// Thread 0's running virial sum, here rather than in `share` so that it stays in a register: as a field
    /// behind the share's lock every contact's addition went through memory, one store-to-load forwarding
    /// after the other (perf: 7 % of the two-thread step on that one store).
    virial_sum: Virial,
    /// The other threads' virial terms, one per touching pair in order (`nv` written so far): a slice filled by
    /// index, because a `Vec::push` per contact kept its length in memory, another chain through memory.
    virial_terms: &'a mut [VirialTerm],
    nv: usize,
    cross: &'a mut Vec<Term>,
    kept: &'a mut Vec<Term>,
    down: &'a mut Vec<Term>,
    ghost: &'a mut Vec<Term>,
    newton: Newton<'a, NEWTON>,
}

impl<const VIR: bool, const NEWTON: bool> Sink for ShareSink<'_, VIR, NEWTON> {
    #[inline(always)]
    fn take(&mut self, i: usize, p: usize, j: usize, shift: u8, c: &ContactOut) {
        if self.deferred[i] {
            self.kept.push(Term { atom: i as u32, f: c.f, t: [-c.ti[0], -c.ti[1], -c.ti[2]] });
        } else {
            let (f, torque) = (&mut self.f[i - self.first], &mut self.torque[i - self.first]);
            f[0] += c.f[0];
            f[1] += c.f[1];
            f[2] += c.f[2];
            torque[0] -= c.ti[0];
            torque[1] -= c.ti[1];
            torque[2] -= c.ti[2];
        }
        let direct = shift == NO_SHIFT;
        if direct {
            let term = Term { atom: j as u32, f: [-c.f[0], -c.f[1], -c.f[2]], t: [-c.tj[0], -c.tj[1], -c.tj[2]] };
            if j >= self.end {
                self.cross.push(term);
            } else if NEWTON && j < self.first {
                self.down.push(term);
            } else if self.deferred[j] {
                self.kept.push(term);
            } else {
                let (f, torque) = (&mut self.f[j - self.first], &mut self.torque[j - self.first]);
                f[0] -= c.f[0];
                f[1] -= c.f[1];
                f[2] -= c.f[2];
                torque[0] -= c.tj[0];
                torque[1] -= c.tj[1];
                torque[2] -= c.tj[2];
            }
        }
        if NEWTON && !direct {
            self.newton.keep_ghost(self.ghost, p, c);
        }
        if VIR && self.sum_virial {
            self.newton.tally(&mut self.virial_sum, &c.virial, direct);
        } else if VIR {
            self.virial_terms[self.nv] = VirialTerm { v: c.virial, direct };
            self.nv += 1;
        }
    }
}

impl Split {
    /// Splits the rows into `nt` shares at the pair fractions `cuts` (equal pair counts at first) and marks the
    /// atoms that pairs of lower shares reach, unless already made for this list and thread count.
    fn make(&mut self, list: &PairList, nt: usize) {
        if self.made_for == Some((list.generation, nt)) {
            return;
        }
        if self.cuts.len() + 1 != nt {
            self.policy = match std::env::var("SABLIER_REBALANCE").as_deref() {
                Ok("off") => Rebalance::Off,
                Ok("shuffle") => Rebalance::Shuffle(0x9e37_79b9_7f4a_7c15),
                _ => Rebalance::Auto,
            };
            self.cuts = (1..nt).map(|t| t as f64 / nt as f64).collect();
        }
        let n = list.start.len() - 1;
        let npairs = list.j.len();
        self.bounds.clear();
        self.bounds.push(0);
        for &c in &self.cuts {
            let at = ((npairs as f64 * c) as usize).min(npairs);
            let row = list.start.partition_point(|&s| s < at).min(n);
            self.bounds.push(row.max(*self.bounds.last().unwrap_or(&0)));
        }
        self.bounds.push(n);
        self.deferred.clear();
        self.deferred.resize(n, false);
        for w in self.bounds.windows(2) {
            for p in list.start[w[0]]..list.start[w[1]] {
                let j = list.j[p] as usize;
                if list.shift[p] == NO_SHIFT && j >= w[1] {
                    self.deferred[j] = true;
                }
            }
        }
        self.interior.clear();
        for w in self.bounds.windows(2) {
            let (a0, a1) = (w[0], w[1]);
            let plain = |i: usize| !self.deferred[i] && (list.start[i]..list.start[i + 1]).all(|p| list.shift[p] != NO_SHIFT || (a0..a1).contains(&(list.j[p] as usize)) && !self.deferred[list.j[p] as usize]);
            let (mut best, mut run) = ((a0, a0), a0);
            for i in a0..a1 {
                if !plain(i) {
                    run = i + 1;
                } else if i + 1 - run > best.1 - best.0 {
                    best = (run, i + 1);
                }
            }
            self.interior.push(best);
        }
        self.nanos.clear();
        self.nanos.resize(nt, 0);
        self.timed = 0;
        self.made_for = Some((list.generation, nt));
    }

    /// Records what each share took in this pass (`nanos[t]`); every `REBALANCE_PASSES` passes moves the cuts so
    /// that each share gets an equal part of the measured work, taking the work per pair as uniform within each
    /// current share, and has the split remade at the next pass.
    fn rebalance(&mut self, list: &PairList, nanos: &[u64]) {
        if self.policy == Rebalance::Off || nanos.len() != self.nanos.len() || nanos.len() < 2 {
            return;
        }
        for (a, &b) in self.nanos.iter_mut().zip(nanos) {
            *a += b;
        }
        self.timed += 1;
        if let Rebalance::Shuffle(state) = &mut self.policy {
            if self.timed >= 7 {
                // xorshift64: cuts at pseudo-random places in 5..95 % of the pairs, in increasing order.
                let mut next = || {
                    *state ^= *state << 13;
                    *state ^= *state >> 7;
                    *state ^= *state << 17;
                    0.05 + 0.9 * (*state >> 11) as f64 / (1u64 << 53) as f64
                };
                let mut cuts: Vec<f64> = self.cuts.iter().map(|_| next()).collect();
                cuts.sort_by(f64::total_cmp);
                self.cuts = cuts;
                self.made_for = None;
            }
            return;
        }
        if self.timed < REBALANCE_PASSES {
            return;
        }
        let total: u64 = self.nanos.iter().sum();
        let nt = self.nanos.len();
        let mean = total as f64 / nt as f64;
        let slowest = *self.nanos.iter().max().unwrap_or(&0) as f64;
        let npairs = list.j.len();
        if total == 0 || npairs == 0 || slowest / mean - 1.0 < REBALANCE_MIN {
            self.nanos.iter_mut().for_each(|a| *a = 0);
            self.timed = 0;
            return;
        }
        // Share t spans pairs first[t]..first[t + 1] and took nanos[t]: the cut k goes where the cumulative
        // work reaches k / nt of the total, interpolated within the share it falls in.
        let first: Vec<usize> = self.bounds.iter().map(|&b| list.start[b]).collect();
        let mut cuts = Vec::with_capacity(nt - 1);
        let (mut t, mut before) = (0usize, 0.0f64);
        for k in 1..nt {
            let target = total as f64 * k as f64 / nt as f64;
            while t + 1 < nt && before + self.nanos[t] as f64 <= target {
                before += self.nanos[t] as f64;
                t += 1;
            }
            let (p0, p1) = (first[t], first[t + 1]);
            let w = self.nanos[t].max(1) as f64;
            let at = p0 as f64 + (p1 - p0) as f64 * ((target - before) / w).clamp(0.0, 1.0);
            cuts.push((at / npairs as f64).clamp(0.0, 1.0));
        }
        self.cuts = cuts;
        self.made_for = None;
    }
}

/// LAMMPS's contact test, "not `rsq >= radsum*radsum`" (so a NaN separation counts as touching and
/// reaches the guard, as in LAMMPS), with its operation order (the image shift is added to j's position
/// first, as LAMMPS's ghost atom holds it).
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn apart_or_touching(i: &Packed, j: &Packed, sh: &Vec3) -> bool {
    let (xi, xj) = (&i.0, &j.0);
    let delx = xi[0] - (xj[0] + sh[0]);
    let dely = xi[1] - (xj[1] + sh[1]);
    let delz = xi[2] - (xj[2] + sh[2]);
    let rsq = delx * delx + dely * dely + delz * delz;
    let radsum = xi[3] + xj[3];
    !(rsq >= radsum * radsum)
}

/// `PairGranular::compute`'s contact test for a JKR pair: a pair in contact stays so until it is pulled apart
/// beyond the pull-off distance (LAMMPS's `dist_pulloff`), a pair apart touches at `radsum`.
#[inline(always)]
fn jkr_touching(i: &Packed, j: &Packed, sh: &Vec3, c: &ContactModel, touched: bool) -> bool {
    let (xi, xj) = (&i.0, &j.0);
    let delx = xi[0] - (xj[0] + sh[0]);
    let dely = xi[1] - (xj[1] + sh[1]);
    let delz = xi[2] - (xj[2] + sh[2]);
    let rsq = delx * delx + dely * dely + delz * delz;
    let (radi, radj) = (xi[3], xj[3]);
    let radsum = radi + radj;
    if !touched {
        return rsq < radsum * radsum;
    }
    let reff = radi * radj / radsum;
    let e = c.kn * 0.75;
    let r2 = reff * reff;
    let pi = std::f64::consts::PI;
    let a = libm::cbrt(9.0 * pi * c.coh * r2 / (4.0 * e));
    let delta_pulloff = a * a / reff - 2.0 * (pi * c.coh * a / e).sqrt();
    let dist_pulloff = radsum - delta_pulloff;
    rsq < dist_pulloff * dist_pulloff
}
