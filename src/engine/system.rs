//! The whole simulated state and the phases of one timestep, in LAMMPS's order
//! (`Verlet::setup`, `Verlet::run`). The interpreter calls these phases and does the text
//! work (variables, prints, dumps, thermo) between them.

use super::atoms::Atoms;
use super::contact::granular::{MixedPair, PairInitError, PairScratch};
use super::contact::PairGranular;
use super::domain::Domain;
use super::fixes::wall_gran_region::Reach;
use super::fixes::{Fix, FixKind, Hooks};
use super::neighbor::{Collections, MultiPlan, Neighbor};
use super::sort::{self, SpatialSort};
use super::timer::{Section, Timer};
use super::Vec3;

#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    #[error(transparent)]
    Pair(#[from] PairInitError),
    #[error("{0}")]
    Wall(#[from] super::fixes::wall_gran_region::WallError),
    #[error("Non-numeric atom coords - simulation unstable")]
    NonNumeric,
    #[error("Fix nve/sphere requires extended particles")]
    NotExtended,
    #[error("Too many atom sorting bins")]
    TooManySortBins,
    #[error("sablier's tilted boxes and remap v take no rolling, twisting, JKR or rescaled-radius history yet")]
    ImagedFullModel,
    #[error("sablier's tilted boxes and remap v have no per-atom virial yet (compute stress/atom)")]
    ImagedVirialAtom,
    #[error(transparent)]
    Bins(#[from] super::neighbor::BinError),
    #[error("{0}")]
    Deform(String),
    #[error("Cannot use fix enforce2d with 3d simulation")]
    Enforce2dIn3d,
    /// `FixPour::init`'s refusals, in LAMMPS's words.
    #[error("{0}")]
    PourInit(&'static str),
    #[error(transparent)]
    LateAtom(#[from] super::fixes::move_origin::LateAtom),
    #[error("More than one fix freeze")]
    MoreThanOneFreeze,
    /// `neighbor ... multi` collections that cannot be set up, in LAMMPS's words where it has them.
    #[error("{0}")]
    Multi(&'static str),
    /// A neighbor cutoff given by the deck below the one the radii give: LAMMPS's size-based lists then find a
    /// contact only where its bins and ghost layer happen to reach, which sablier's pair search does not follow.
    #[error("the neighbor cutoff {0} given by pair_style granular or pair_coeff cutoff is below the {1} that the atoms' radii need (sablier supports a cutoff at least that large)")]
    CutoffBelowContact(f64, f64),
    #[error(transparent)]
    Alloc(#[from] super::alloc::AllocError),
    #[error(transparent)]
    Barostat(#[from] super::fixes::nph_sphere::NhError),
}

/// Unit-system constants that enter thermo output (`src/update.cpp`).
#[derive(Clone, Copy, Debug)]
pub struct Units {
    pub name: &'static str,
    pub boltz: f64,
    pub default_dt: f64,
    pub default_skin: f64,
    /// The run summary's speed line (`Finish::end` prints one for some unit systems only).
    pub performance: Option<Performance>,
}

/// The unit of the run summary's "Performance:" line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Performance {
    /// lj: `tau/day` and `timesteps/s`, with one femtosecond = 1 time unit (`Update::set_units`).
    TauPerDay,
}

impl Units {
    pub const SI: Units = Units { name: "si", boltz: 1.3806504e-23, default_dt: 1.0e-8, default_skin: 0.001, performance: None };
    pub const LJ: Units = Units { name: "lj", boltz: 1.0, default_dt: 0.005, default_skin: 0.3, performance: Some(Performance::TauPerDay) };
}

#[derive(Clone, Debug)]
pub struct System {
    pub units: Units,
    pub atoms: Atoms,
    pub domain: Domain,
    pub ntypes: usize,
    pub step: i64,
    pub dt: f64,
    /// Elapsed simulated time up to `atimestep` (`Update::update_time`).
    pub atime: f64,
    pub atimestep: i64,
    pub pair: Option<PairGranular>,
    pub neighbor: Neighbor,
    pub fixes: Vec<Fix>,
    /// The pair virial tensor, as last tallied (LAMMPS's `Pair::virial`), for pressure.
    pub virial: crate::engine::contact::granular::Virial,
    /// The pair style's per-atom virial as last tallied (`Pair::vatom` after the ghosts' reverse communication),
    /// for `compute stress/atom`, and the step that tallied it (`update->vflag_atom`).
    pub virial_atom: Vec<[f64; 6]>,
    pub virial_atom_step: Option<i64>,
    /// A `compute stress/atom` exists: the run's setup tallies the per-atom virial (set by the interpreter).
    pub wants_virial_atom: bool,
    /// The step whose force evaluation tallied `virial` (LAMMPS's `update->vflag_global`): the force pass tallies
    /// it only when asked, at the steps where something reads the pressure, as LAMMPS does.
    pub virial_step: Option<i64>,
    /// Atom count when the box was read; fewer now means atoms were lost through `f` sides.
    pub natoms_read: usize,
    /// Group names by bit index (bit 0 = all).
    pub groups: Vec<String>,
    /// `atom_modify sort`: LAMMPS's periodic spatial sort of the storage order.
    pub sort: SpatialSort,
    pub pair_scratch: PairScratch,
    /// `compute thermo_temp`'s degrees of freedom (`ComputeTemp::dof_compute`), which temp, ke and press read.
    pub temp_dof: TempDof,
    /// Warnings the engine raised inside a step (fix pour's short insertions), for the interpreter to print.
    pub warnings: Vec<String>,
}

/// How `compute temp` on group all counts its degrees of freedom: 3 N - extra, with N counted at each run's setup
/// (`ComputeTemp::setup`) unless `compute_modify dynamic/dof yes` recounts at every invocation. Atoms poured or
/// lost during a run so change the temperature's normalisation only with `dynamic/dof yes`, as in LAMMPS.
#[derive(Clone, Debug)]
pub struct TempDof {
    /// `compute_modify dynamic/dof` (LAMMPS's `dynamic_user`).
    pub dynamic: bool,
    /// `compute_modify extra/dof` (default: the dimension, `Compute::reset_extra_dof`).
    pub extra: f64,
    /// The count at the last run's setup; none before the first run (the current count is used then).
    pub counted: Option<usize>,
}

impl Default for TempDof {
    fn default() -> Self {
        TempDof { dynamic: false, extra: 3.0, counted: None }
    }
}

impl System {
    pub fn new(units: Units, atoms: Atoms, domain: Domain, ntypes: usize) -> System {
        let n = atoms.len();
        let temp_dof = TempDof { extra: domain.dimension as f64, ..TempDof::default() };
        let mut neighbor = Neighbor::default();
        neighbor.settings.skin = units.default_skin;
        System {
            units,
            atoms,
            domain,
            ntypes,
            step: 0,
            dt: units.default_dt,
            atime: 0.0,
            atimestep: 0,
            pair: None,
            neighbor,
            fixes: Vec::new(),
            virial: Default::default(),
            virial_step: None,
            virial_atom: Vec::new(),
            virial_atom_step: None,
            wants_virial_atom: false,
            natoms_read: n,
            groups: vec!["all".to_string()],
            sort: SpatialSort::default(),
            pair_scratch: PairScratch::default(),
            temp_dof,
            warnings: Vec::new(),
        }
    }

    pub fn group_bit(&self, name: &str) -> Option<u32> {
        self.groups.iter().position(|g| g == name).map(|b| 1u32 << b)
    }

    /// `time` thermo keyword: exact across timestep changes.
    pub fn time(&self) -> f64 {
        self.atime + (self.step - self.atimestep) as f64 * self.dt
    }

    /// End-of-run bookkeeping (`Update::update_time`).
    pub fn update_time(&mut self) {
        self.atime += (self.step - self.atimestep) as f64 * self.dt;
        self.atimestep = self.step;
    }

    /// Largest radius per type among present atoms and those the first `fix pour` will insert (0 for other absent
    /// types): `PairGranular::init_style` counts a pour's `extract("radius")` as present, so its cutoff (and with
    /// it the bins, the sort and the order of every force sum) is the one the poured atoms need.
    fn maxrad_per_type(&self) -> Vec<f64> {
        let mut m = vec![0.0f64; self.ntypes + 1];
        if let Some(p) = self.fixes.iter().find_map(|f| if let FixKind::Pour(p) = &f.kind { Some(p) } else { None }) {
            for (t, r) in m.iter_mut().enumerate().skip(1) {
                *r = p.radius_for_type(t);
            }
        }
        for (&t, &r) in self.atoms.kind.iter().zip(&self.atoms.radius) {
            if t < m.len() {
                m[t] = m[t].max(r);
            }
        }
        m
    }

    /// What `lmp->init()` derives from fix freeze, fix deform and fix nve/limit at each run's setup (a resumed one
    /// too): the pair style's freeze bit (`PairGranular::init_style`), whether the box changes (`Domain::init`),
    /// the nve/limit count (`FixNVELimit::init`).
    pub(crate) fn init_box_and_force_fixes(&mut self) -> Result<(), EngineError> {
        if self.fixes.iter().filter(|f| matches!(f.kind, FixKind::Freeze(_))).count() > 1 {
            return Err(EngineError::MoreThanOneFreeze);
        }
        let freeze = self.freeze_bit();
        if let Some(p) = &mut self.pair {
            p.freeze = freeze;
        }
        self.domain.deformed_by_fix = self.fixes.iter().any(|f| matches!(f.kind, FixKind::Deform(_) | FixKind::NphSphere(_)));
        self.domain.vremap = self.deform_vremap();
        for f in &mut self.fixes {
            if let FixKind::NveLimit(n) = &mut f.kind {
                n.init();
            }
        }
        Ok(())
    }

    /// `Domain::init`: a fix deform with `remap v` makes crossing atoms and their images take the box's rate.
    fn deform_vremap(&self) -> Option<u32> {
        self.fixes.iter().find_map(|f| match &f.kind {
            FixKind::Deform(d) if d.remap == super::fixes::deform::Remap::V => Some(f.groupbit),
            _ => None,
        })
    }

    /// What the `lmp->init()` of write_data and write_restart leaves for their wrap of the atoms: `Domain::init`'s
    /// remap-v group, and no box rate, as `FixDeform::init` computes its rates over a run of no length (LAMMPS
    /// clears `beginstep` and `endstep` after each run), so atoms crossing a face then keep their velocities.
    pub fn init_outside_run(&mut self) {
        self.domain.vremap = self.deform_vremap();
        if self.fixes.iter().any(|f| matches!(f.kind, FixKind::Deform(_))) {
            self.domain.h_rate = [0.0; 6];
        }
    }

    /// The group bit of the first fix freeze (`modify->find_fix_by_style("^freeze")`), 0 without one.
    fn freeze_bit(&self) -> u32 {
        self.fixes.iter().find(|f| matches!(f.kind, FixKind::Freeze(_))).map(|f| f.groupbit).unwrap_or(0)
    }

    /// The pair cutoffs under fix freeze (`init_style` and `init_one` of the granular styles), each type pair `(i, j)`
    /// given to `f` both ways: per type the largest radius of dynamic atoms (fix pour's included) and of frozen ones;
    /// a type pair's cutoff is the largest sum but frozen + frozen. pair_style granular gives a pair without a
    /// dynamic side (or a type with no atom) 2 x the largest radius of any kind; the classic styles take the sums as
    /// they are.
    // The condition is written as PairGranular::init_one writes it.
    #[allow(clippy::nonminimal_bool)]
    fn each_pair_cutoff_frozen(&self, freeze: u32, use_fixed: bool, mut f: impl FnMut(usize, usize, f64)) {
        let n = self.ntypes;
        let mut dynamic = vec![0.0f64; n + 1];
        let mut frozen = vec![0.0f64; n + 1];
        if let Some(p) = self.fixes.iter().find_map(|f| if let FixKind::Pour(p) = &f.kind { Some(p) } else { None }) {
            for (t, r) in dynamic.iter_mut().enumerate().skip(1) {
                *r = p.radius_for_type(t);
            }
        }
        for ((&t, &r), &m) in self.atoms.kind.iter().zip(&self.atoms.radius).zip(&self.atoms.mask) {
            if t <= n {
                let slot = if m & freeze != 0 { &mut frozen[t] } else { &mut dynamic[t] };
                *slot = slot.max(r);
            }
        }
        let classic = self.pair.as_ref().is_some_and(|p| p.classic.is_some());
        let pulloff = |i: usize, j: usize, ri: f64, rj: f64| self.pair.as_ref().map(|p| p.pulloff_distance(i, j, ri, rj)).unwrap_or(0.0);
        let largest = (1..=n).fold(0.0f64, |m, k| m.max(2.0 * dynamic[k]).max(2.0 * frozen[k]));
        for i in 1..=n {
            for j in i..=n {
                let (di, dj, fi, fj) = (dynamic[i], dynamic[j], frozen[i], frozen[j]);
                let fixed = self.pair.as_ref().filter(|_| use_fixed).and_then(|p| p.fixed_cutoff(i, j));
                let cut = if let Some(c) = fixed {
                    c
                } else if classic {
                    (di + dj).max(fi + dj).max(di + fj)
                } else if (di > 0.0 && dj > 0.0) || (di > 0.0 && fj > 0.0) || (fi > 0.0 && dj > 0.0) {
                    let mut c = di + dj + pulloff(i, j, di, dj);
                    c = c.max(fi + dj + pulloff(i, j, fi, dj));
                    c.max(di + fj + pulloff(i, j, di, fj))
                } else {
                    largest
                };
                f(i, j, cut);
                f(j, i, cut);
            }
        }
    }

    /// Each type pair's cutoff (`init_one`) given to `f` as `(i, j, cut)`, for every ordered pair of types.
    fn each_pair_cutoff(&self, f: impl FnMut(usize, usize, f64)) {
        self.each_pair_cutoff_as(true, f)
    }

    /// `each_pair_cutoff` with the deck's fixed cutoffs (`use_fixed`) or as the radii alone give them.
    fn each_pair_cutoff_as(&self, use_fixed: bool, mut f: impl FnMut(usize, usize, f64)) {
        let freeze = self.freeze_bit();
        if freeze != 0 {
            return self.each_pair_cutoff_frozen(freeze, use_fixed, f);
        }
        let maxrad = self.maxrad_per_type();
        let global_max = maxrad.iter().cloned().fold(0.0, f64::max);
        for i in 1..=self.ntypes {
            for j in 1..=self.ntypes {
                f(i, j, self.type_pair_cutoff(&maxrad, global_max, i, j, use_fixed));
            }
        }
    }

    /// The largest pair cutoff the radii give, whatever cutoff the deck fixes.
    fn radii_pair_cutoff(&self) -> f64 {
        let mut cutmax = 0.0f64;
        self.each_pair_cutoff_as(false, |_, _, c| cutmax = cutmax.max(c));
        cutmax
    }

    /// The largest pair cutoff: the largest radius sum of present atoms over type pairs (2 x the largest radius for
    /// an empty type, as `PairGranular::init_one`).
    pub(crate) fn pair_cutoff(&self) -> f64 {
        let mut cutmax = 0.0f64;
        self.each_pair_cutoff(|_, _, c| cutmax = cutmax.max(c));
        cutmax
    }

    /// The pair cutoff of each type pair (`init_one`), index `i * (ntypes + 1) + j`, 0 in row and column 0.
    pub fn pair_cutoffs(&self) -> Vec<f64> {
        let n = self.ntypes;
        let mut table = vec![0.0; (n + 1) * (n + 1)];
        self.each_pair_cutoff(|i, j, c| table[i * (n + 1) + j] = c);
        table
    }

    /// The pair cutoff of types `i` and `j` (`PairGranular::init_one`), from `maxrad_per_type` and its largest value.
    fn type_pair_cutoff(&self, maxrad: &[f64], global_max: f64, i: usize, j: usize, use_fixed: bool) -> f64 {
        // `pair_coeff ... cutoff` or `pair_style granular CUT` replaces the radii's cutoff.
        if let Some(c) = self.pair.as_ref().filter(|_| use_fixed).and_then(|p| p.fixed_cutoff(i, j)) {
            return c;
        }
        let ri = if maxrad[i] > 0.0 { maxrad[i] } else { global_max };
        let rj = if maxrad[j] > 0.0 { maxrad[j] } else { global_max };
        // JKR pairs stay in contact beyond radsum: PairGranular::init_one adds the pull-off distance.
        let pulloff = match &self.pair {
            Some(p) if maxrad[i] > 0.0 && maxrad[j] > 0.0 => p.pulloff_distance(i, j, ri, rj),
            _ => 0.0,
        };
        ri + rj + pulloff
    }

    /// `neighbor ... multi` and `comm_modify mode multi` at a run's setup (`Neighbor::init`, `Comm::init`): the
    /// collections' cutoffs for the builds of this run.
    pub(crate) fn setup_multi(&mut self) -> Result<(), EngineError> {
        // `Comm::init`'s checks of the communication's multi mode.
        if let Some(m) = &self.neighbor.settings.comm_multi {
            if self.neighbor.settings.multi.is_none() {
                return Err(EngineError::Multi("Cannot use comm mode multi without multi-style neighbor lists"));
            }
            if m.reduce && !self.neighbor.newton {
                return Err(EngineError::Multi("Cannot use multi/reduce communication with Newton off"));
            }
        }
        self.neighbor.multi = match &self.neighbor.settings.multi {
            Some(c) => {
                let plan = self.multi_plan(c)?;
                // LAMMPS gives the user's bin size to the first collection of the smallest cutoff only, so two such
                // collections would have different bins, which `multi_rows` does not model.
                let d: Vec<f64> = (0..plan.cutsq.len()).map(|k| plan.cutsq[k][k]).collect();
                let least = d.iter().cloned().fold(f64::INFINITY, f64::min);
                if self.neighbor.settings.binsize > 0.0 && d.iter().filter(|&&v| v == least).count() > 1 {
                    return Err(EngineError::Multi("neigh_modify binsize with two multi collections of the smallest cutoff is not supported"));
                }
                Some(plan)
            }
            None => None,
        };
        Ok(())
    }

    /// `Neighbor::init` for `neighbor ... multi`: the cutoff between collections (LAMMPS's `cutcollectionsq`). By
    /// type: the largest `cutneighsq` of their types. By interval (the granular styles' cutoff depends on the
    /// atoms' sizes, `finitecutflag`): the two bounds' half sum plus the skin, squared.
    fn multi_plan(&self, c: &Collections) -> Result<MultiPlan, EngineError> {
        let skin = self.neighbor.settings.skin;
        let squared = |cut: f64| {
            let cut = if cut > 0.0 { cut + skin } else { 0.0 };
            cut * cut
        };
        match c {
            Collections::ByType(map) => {
                let of_type: Vec<usize> = match map {
                    Some(m) => m.clone(),
                    None => (0..=self.ntypes).map(|t| t.saturating_sub(1)).collect(),
                };
                let n = of_type.iter().skip(1).max().map_or(1, |&m| m + 1);
                let maxrad = self.maxrad_per_type();
                let global_max = maxrad.iter().cloned().fold(0.0, f64::max);
                let mut cutsq = vec![vec![0.0; n]; n];
                for i in 1..=self.ntypes {
                    for j in 1..=self.ntypes {
                        let cut = if self.pair.is_some() { self.type_pair_cutoff(&maxrad, global_max, i, j, true) } else { 0.0 };
                        let (a, b) = (of_type[i], of_type[j]);
                        let v = squared(cut);
                        if v > cutsq[a][b] {
                            cutsq[a][b] = v;
                            cutsq[b][a] = v;
                        }
                    }
                }
                Ok(MultiPlan { collections: c.clone(), cutsq, of_type })
            }
            Collections::Interval(bounds) => {
                // `PairGranular::radii2cut` adds the largest JKR pull-off distance, which sablier does not derive here.
                if let Some(p) = &self.pair {
                    if (1..=self.ntypes).any(|i| (1..=self.ntypes).any(|j| p.pulloff_distance(i, j, 1.0, 1.0) != 0.0)) {
                        return Err(EngineError::Multi("neigh_modify collection/interval with a JKR pair (its pull-off distance) is not supported"));
                    }
                    // The interval bounds stand for cutoffs from the radii, which a fixed cutoff replaces.
                    if p.has_fixed_cutoff() {
                        return Err(EngineError::Multi("neigh_modify collection/interval with a cutoff given to pair_style granular or pair_coeff is not supported"));
                    }
                }
                let largest = self.maxrad_per_type().iter().cloned().fold(0.0, f64::max);
                if self.atoms.radius.iter().any(|&r| 2.0 * r > bounds[bounds.len() - 1]) || 2.0 * largest > bounds[bounds.len() - 1] {
                    return Err(EngineError::Multi("Atom cutoff exceeds interval cutoffs for multi"));
                }
                let cutsq = bounds.iter().map(|&a| bounds.iter().map(|&b| {
                    let cut = 0.5 * a + 0.5 * b + skin;
                    cut * cut
                }).collect()).collect();
                Ok(MultiPlan { collections: c.clone(), cutsq, of_type: Vec::new() })
            }
        }
    }

    /// LAMMPS's neighbor cutoff (`Neighbor::init`) for the current atoms, which decides its communication cutoff
    /// and sorting: the largest pair cutoff plus the skin, the skin added only to a positive cutoff, and 0 without
    /// a pair style (what `neighbor.cutneighmax` holds once a run is set up with a pair style).
    pub fn lammps_cutneighmax(&self) -> f64 {
        match self.pair {
            Some(_) => {
                let cut = self.pair_cutoff();
                if cut > 0.0 {
                    cut + self.neighbor.settings.skin
                } else {
                    0.0
                }
            }
            None => 0.0,
        }
    }

    /// `run` init + `Verlet::setup`: resolve the pair table, wrap, shrink-wrap, drop lost atoms,
    /// build the list and compute forces without history updates. Returns mixed pairs.
    pub fn setup(&mut self) -> Result<Vec<MixedPair>, EngineError> {
        self.init_box_and_force_fixes()?;
        let mixed = match &mut self.pair {
            Some(p) => p.init()?,
            None => Vec::new(),
        };
        self.neighbor.list.set_layout(self.pair.as_ref().map(|p| p.layout).unwrap_or_default());
        for f in &mut self.fixes {
            if let FixKind::WallGran(w) = &mut f.kind {
                w.init();
            }
        }
        if self.fixes.iter().any(|f| matches!(f.kind, FixKind::NveSphere(_))) {
            for i in 0..self.atoms.len() {
                if self.atoms.radius[i] <= 0.0 {
                    return Err(EngineError::NotExtended);
                }
            }
        }
        self.check_pour()?;
        for f in &self.fixes {
            if let FixKind::NphSphere(n) = &f.kind {
                n.check_extended(&self.atoms, f.groupbit)?;
            }
        }
        if (self.domain.triclinic || self.domain.vremap.is_some()) && self.pair.as_ref().is_some_and(|p| p.keeps_extra_history()) {
            return Err(EngineError::ImagedFullModel);
        }
        if (self.domain.triclinic || self.domain.vremap.is_some()) && self.wants_virial_atom {
            return Err(EngineError::ImagedVirialAtom);
        }
        if self.domain.dimension == 3 && self.fixes.iter().any(|f| matches!(f.kind, FixKind::Enforce2d)) {
            return Err(EngineError::Enforce2dIn3d);
        }
        // `Neighbor::init` adds the skin only to a positive pair cutoff: with no atoms (or only point particles)
        // the cutoff stays 0 and the bins fall back to the box length; skin alone, 0.001 in `units si`, asked
        // for 10^4 bins per metre and refused a 10 m empty box with "Too many neighbor bins".
        // `Neighbor::init` allocates its (ntypes+1)² table of cutoffs here, and with a data file's 5e8 atom types
        // fails with these words; the per-type arrays and the loops over type pairs below would fill memory and
        // time first.
        let n = self.ntypes as u128 + 1;
        super::alloc::budget(n * n * std::mem::size_of::<f64>() as u128, "neigh:cutneighsq")?;
        let cut = self.pair_cutoff();
        if self.pair.as_ref().is_some_and(|p| p.has_fixed_cutoff()) {
            // At least the radii's cutoff, LAMMPS's stencil and ghosts hold every pair within the radius sum plus
            // the skin, as sablier's search does; below it they hold only some.
            let reach = self.radii_pair_cutoff();
            if cut < reach {
                return Err(EngineError::CutoffBelowContact(cut, reach));
            }
        }
        self.neighbor.cutneighmax = if cut > 0.0 { cut + self.neighbor.settings.skin } else { 0.0 };
        self.neighbor.pair_active = self.pair.is_some();
        self.setup_multi()?;
        // Modify::setup_pre_exchange, before the setup's exchange.
        let step = self.step;
        for f in &mut self.fixes {
            match &mut f.kind {
                FixKind::Pour(p) => p.setup_pre_exchange(step),
                FixKind::Balance(b) => b.setup_pre_exchange(step),
                _ => {}
            }
        }
        let sort = self.sort.every > 0;
        // The setup is not timed (LAMMPS starts its timer after it).
        self.rebuild(sort, true, None)?;
        self.neighbor.nbuilds = 0;
        self.neighbor.ndanger = 0;
        self.layout_changed();
        // The setup step is a thermo step: the virial is always tallied there.
        let vatom = self.wants_virial_atom;
        self.compute_forces(true, true, vatom)?;
        self.count_temp_dof();
        self.setup_barostats()?;
        Ok(mixed)
    }

    /// The re-neighbor sequence: pbc, reset box, exchange (lose atoms outside `f` sides), spatial sort
    /// when `sort` (Verlet: always at setup, then at the first re-neighboring at or after `nextsort`), build.
    /// `setup`: the run's setup, where LAMMPS checks the sort bins (`Atom::setup`) before the neighbor bins.
    /// `timer` (none at the untimed setup) takes LAMMPS's stamps: the pre_exchange fixes (fix pour) in Modify, pbc
    /// and the box in none (Other), exchange and sort in Comm, the build in Neigh (with the contact history's hand-over and the walls' culling, which LAMMPS does
    /// in fixes, so in Modify).
    fn rebuild(&mut self, sort: bool, setup: bool, mut timer: Option<&mut Timer>) -> Result<(), EngineError> {
        let mut stamp = |s: Option<Section>| {
            if let Some(t) = timer.as_deref_mut() {
                t.stamp(s);
            }
        };
        // Verlet::run times the pre_exchange fixes in Modify (only when there are some: `n_pre_exchange`).
        if !setup && self.fixes.iter().any(|f| f.kind.setmask().has(Hooks::PRE_EXCHANGE)) {
            self.pre_exchange()?;
            stamp(Some(Section::Modify));
        }
        if self.atoms.x.iter().any(|x| !(x[0].is_finite() && x[1].is_finite() && x[2].is_finite())) {
            return Err(EngineError::NonNumeric);
        }
        // A tilted box wraps, exchanges and sorts in fractional coordinates and converts back after (Verlet's
        // `triclinic` branches): the round trip changes the owned atoms' last bits, as in LAMMPS.
        let tilted = self.domain.triclinic;
        if tilted {
            self.domain.to_lamda(&mut self.atoms);
            self.domain.pbc_lamda(&mut self.atoms);
        } else {
            self.domain.pbc(&mut self.atoms);
            self.domain.reset_box(&self.atoms);
        }
        // LAMMPS lays out its bins here (`Neighbor::setup_bins`, before exchange and sort).
        if !setup {
            self.neighbor.check_bins(&self.domain)?;
        }
        stamp(None);
        if let Some(keep) = sort::exchange_order(&self.atoms, &self.domain) {
            self.reorder(&keep);
        }
        if sort {
            let cut = self.neighbor.cutneighmax;
            if let Some(order) = self.sort.order(self.step, &self.atoms, &self.domain, cut).map_err(|_| EngineError::TooManySortBins)? {
                self.reorder(&order);
            }
        }
        if tilted {
            // The ghosts of this build are made from these fractional coordinates (`CommBrick::borders`).
            self.neighbor.set_shifts(&self.domain);
            if let Some(im) = self.neighbor.list.images.as_mut() {
                im.lamda.clone_from(&self.atoms.x);
            }
            self.domain.from_lamda(&mut self.atoms);
        }
        if setup {
            self.neighbor.check_bins(&self.domain)?;
        }
        stamp(Some(Section::Comm));
        self.neighbor.build(&self.atoms, &self.domain);
        // Walls test only the atoms that can reach them before the next build: an atom moves at most half the
        // skin between builds when the list is checked at every step (LAMMPS's rebuild rule); otherwise the wall
        // checks that bound itself.
        let s = &self.neighbor.settings;
        let reach = if s.check && s.every == 1 && s.delay == 0 { Reach::Bounded(0.5 * s.skin) } else { Reach::Tracked(0.5 * s.skin) };
        for f in &mut self.fixes {
            if let FixKind::WallGranRegion(w) = &mut f.kind {
                w.cull(&self.atoms, f.groupbit, reach);
            }
        }
        stamp(Some(Section::Neigh));
        Ok(())
    }

    /// `FixPour::init` at each run: the deck's first fix gravity must still exist, point down z (down y in 2-D) and have the
    /// magnitude the pour's schedule was computed with.
    pub(crate) fn check_pour(&self) -> Result<(), EngineError> {
        const EPSILON: f64 = 0.001;
        let gravity = self.fixes.iter().find_map(|f| if let FixKind::Gravity(g) = &f.kind { Some(g) } else { None });
        for f in &self.fixes {
            let FixKind::Pour(p) = &f.kind else { continue };
            let Some(g) = gravity else { return Err(EngineError::PourInit("No fix gravity defined for fix pour")) };
            if self.domain.dimension == 2 {
                if g.unit[0].abs() > EPSILON || (g.unit[1] + 1.0).abs() > EPSILON || g.unit[2].abs() > EPSILON {
                    return Err(EngineError::PourInit("Gravity must point in -y to use with fix pour in 2d"));
                }
            } else if g.unit[0].abs() > EPSILON || g.unit[1].abs() > EPSILON || (g.unit[2] + 1.0).abs() > EPSILON {
                return Err(EngineError::PourInit("Gravity must point in -z to use with fix pour in 3d"));
            }
            if -g.magnitude != p.grav {
                return Err(EngineError::PourInit("Gravity changed since fix pour was created"));
            }
        }
        Ok(())
    }

    /// The pre_exchange fixes in definition order (`Modify::pre_exchange`, at a re-neighboring step before the
    /// atoms are wrapped): fix pour appends its atoms, which then go through the exchange and sort as any other.
    fn pre_exchange(&mut self) -> Result<(), EngineError> {
        let (step, dt) = (self.step, self.dt);
        for k in 0..self.fixes.len() {
            if !self.fixes[k].kind.setmask().has(Hooks::PRE_EXCHANGE) {
                continue;
            }
            let mask = 1 | self.fixes[k].groupbit;
            let before = self.atoms.len();
            // fix balance's own pbc and box reset are the ones the rebuild does next (they change nothing twice).
            if let FixKind::Balance(b) = &mut self.fixes[k].kind {
                b.pre_exchange(step);
                continue;
            }
            if let FixKind::Deform(d) = &mut self.fixes[k].kind {
                d.pre_exchange(&mut self.atoms, &mut self.domain);
                continue;
            }
            if let FixKind::NphSphere(n) = &mut self.fixes[k].kind {
                n.pre_exchange(&mut self.atoms, &mut self.domain);
                continue;
            }
            let FixKind::Pour(p) = &mut self.fixes[k].kind else { continue };
            let Some(ins) = p.pre_exchange(step, dt, &mut self.atoms, &self.domain, mask) else { continue };
            // LAMMPS adds every placed particle to the count, created here or not (one outside the box is lost).
            self.natoms_read += ins.placed;
            if ins.short {
                self.warnings.push("Less insertions than requested".to_string());
            }
            self.atoms_appended(before)?;
        }
        Ok(())
    }

    /// Moves atom `order[k]` to slot k (dropping the others) with everything kept per atom slot: the one path for
    /// sorting, atoms lost through a fixed side and `delete_atoms`. The pair list's contact history is taken by
    /// tags first, while the list still indexes the old slots, for the next build to hand back (LAMMPS keeps it
    /// per atom in `FixNeighHistory`, moved by `AtomVec::copy` with the atom); every fix's per-atom state follows.
    pub fn reorder(&mut self, order: &[usize]) {
        self.neighbor.stash_history(&self.atoms);
        self.atoms.permute(order);
        for f in &mut self.fixes {
            f.kind.permute(order);
        }
        self.layout_changed();
    }

    /// After atoms were appended to the storage (`create_atoms`, `fix pour`): the fixes' per-atom state grows
    /// for them, and the contact history is taken by tags for the next build (the list does not index the new
    /// atoms, whose history is empty).
    pub fn atoms_appended(&mut self, before: usize) -> Result<(), EngineError> {
        let n = self.atoms.len();
        if n != before {
            // The list still indexes the first `before` atoms: take the history before it goes stale.
            self.neighbor.stash_history_of(&self.atoms.tag[..before.min(n)]);
        }
        for f in &mut self.fixes {
            f.kind.grow(&self.atoms, &self.domain, f.groupbit, before, self.step, self.dt)?;
        }
        self.layout_changed();
        Ok(())
    }

    /// Tells the fixes that keep per-slot copies of per-atom data (half-kick factors, fix move origins) that
    /// the atoms' order, number, masses, radii or the timestep may have changed: at each run's setup (commands
    /// between runs change them) and after every reorder. Nothing changes them inside a step.
    pub fn layout_changed(&mut self) {
        let dt = self.dt;
        for f in &mut self.fixes {
            match &mut f.kind {
                FixKind::NveSphere(n) => n.refresh(&self.atoms, f.groupbit, dt),
                FixKind::MoveVariable(m) => m.origin.index(&self.atoms, f.groupbit),
                FixKind::MoveLinear(m) => m.origin.index(&self.atoms, f.groupbit),
                FixKind::MoveWiggle(m) => m.origin.index(&self.atoms, f.groupbit),
                FixKind::MoveRotate(m) => m.origin.index(&self.atoms, f.groupbit),
                FixKind::Gravity(g) => g.refresh(&self.atoms, f.groupbit),
                FixKind::WallGranRegion(_) | FixKind::WallGran(_) | FixKind::Viscous(_) | FixKind::Pour(_) | FixKind::GroupDynamic(_) | FixKind::Enforce2d | FixKind::Deform(_) | FixKind::SetForce(_) | FixKind::NveLimit(_) | FixKind::Freeze(_) | FixKind::Balance(_) | FixKind::NphSphere(_) => {}
            }
        }
    }

    /// initial_integrate of fix `k` (definition order is the caller's loop). `values` are the
    /// six evaluated variables of a `fix move variable`.
    pub fn initial_integrate_fix(&mut self, k: usize, values: Option<&[f64; 6]>) -> Result<(), EngineError> {
        let dt = self.dt;
        let f = &mut self.fixes[k];
        if !f.kind.setmask().has(Hooks::INITIAL_INTEGRATE) {
            return Ok(());
        }
        let bit = f.groupbit;
        match &mut f.kind {
            FixKind::NveSphere(n) => n.initial_integrate(&mut self.atoms, bit, dt),
            FixKind::MoveVariable(m) => {
                let zero = [0.0; 6];
                m.initial_integrate(&mut self.atoms, &self.domain, bit, dt, values.unwrap_or(&zero))
            }
            FixKind::MoveLinear(m) => m.initial_integrate(&mut self.atoms, &self.domain, bit, dt, self.step),
            FixKind::MoveWiggle(m) => m.initial_integrate(&mut self.atoms, &self.domain, bit, dt, self.step),
            FixKind::MoveRotate(m) => m.initial_integrate(&mut self.atoms, &self.domain, bit, dt, self.step),
            FixKind::NveLimit(n) => n.initial_integrate(&mut self.atoms, bit, dt),
            FixKind::NphSphere(n) => {
                let virial = self.pair.as_ref().map(|_| &self.virial.0);
                n.initial_integrate(&mut self.atoms, &mut self.domain, virial, self.units.boltz, self.step, bit)?;
                // The ghosts follow the new box as they follow fix deform's (LAMMPS's forward communication).
                self.neighbor.set_shifts(&self.domain);
            }
            _ => {}
        }
        Ok(())
    }

    /// Neighbor decision after initial_integrate; rebuilds when needed. Returns whether it did. The decision's
    /// distance check is in no section (LAMMPS's Other); without a rebuild, Comm gets LAMMPS's forward
    /// communication, which one process without ghost atoms does not need.
    pub fn neighbor_step(&mut self, timer: &mut Timer) -> Result<bool, EngineError> {
        // `Neighbor::decide`: a fix's forced re-neighboring (fix pour's insertion step, fix balance's every N steps)
        // comes first and does not count the step in `ago`.
        let step = self.step;
        let forced = self.fixes.iter().any(|f| match &f.kind {
            FixKind::Pour(p) => p.forces_rebuild(step),
            FixKind::Balance(b) => b.forces_rebuild(step),
            FixKind::Deform(d) => d.forces_rebuild(step),
            _ => false,
        });
        let rebuild = forced || self.neighbor.decide(&self.atoms, &self.domain);
        timer.stamp(None);
        if rebuild {
            let sort = self.sort.due(self.step);
            self.rebuild(sort, false, Some(&mut *timer))?;
            self.neighbor.nbuilds += 1;
        } else {
            timer.stamp(Some(Section::Comm));
        }
        Ok(rebuild)
    }

    /// force_clear, pair, then post_force fixes in definition order; the virial is tallied when `virial`, the
    /// per-atom virial when `vatom`.
    pub fn compute_forces(&mut self, setup: bool, virial: bool, vatom: bool) -> Result<(), EngineError> {
        self.pair_forces(setup, virial, vatom);
        self.post_force(setup)
    }

    /// force_clear and the pair style (LAMMPS's Pair section, with the clear, which LAMMPS leaves in Other: here
    /// the pair pass clears in the pass over the atoms it makes anyway).
    pub fn pair_forces(&mut self, setup: bool, virial: bool, vatom: bool) {
        let dt = self.dt;
        let rows = vatom.then_some(&mut self.virial_atom);
        // force_clear: the pair style clears f and torque in the pass over the atoms it makes anyway.
        let tallied = match &self.pair {
            Some(p) => p.compute(&mut self.atoms, &mut self.neighbor.list, &mut self.pair_scratch, dt, !setup, virial, rows),
            None => {
                self.atoms.f.iter_mut().for_each(|f| *f = Vec3::zeros());
                self.atoms.torque.iter_mut().for_each(|t| *t = Vec3::zeros());
                if let Some(r) = rows {
                    r.clear();
                    r.resize(self.atoms.len(), [0.0; 6]);
                }
                virial.then(Default::default)
            }
        };
        if vatom {
            self.virial_atom_step = Some(self.step);
        }
        if let Some(v) = tallied {
            self.virial = v;
            self.virial_step = Some(self.step);
        }
    }

    /// The region walls whose region moves, with the variables its motion reads (`Region::prematch`), for the
    /// caller to evaluate before each post_force (`set_region_pose`).
    pub fn region_motion_variables(&self) -> Vec<(usize, Vec<String>)> {
        self.fixes
            .iter()
            .enumerate()
            .filter_map(|(k, f)| match &f.kind {
                FixKind::WallGranRegion(w) if w.region.dynamic() => Some((k, w.motion_variables())),
                _ => None,
            })
            .collect()
    }

    /// The pose of fix `k`'s moving region at this step, from its variables' values.
    pub fn set_region_pose(&mut self, k: usize, values: &[f64]) {
        if let FixKind::WallGranRegion(w) = &mut self.fixes[k].kind {
            w.region.set_pose(values);
        }
    }

    /// The post_force fixes in definition order (gravity, wall/gran/region, viscous).
    pub fn post_force(&mut self, setup: bool) -> Result<(), EngineError> {
        let dt = self.dt;
        for f in self.fixes.iter_mut().filter(|f| f.kind.setmask().has(Hooks::POST_FORCE)) {
            let bit = f.groupbit;
            match &mut f.kind {
                FixKind::Gravity(g) => g.post_force(&mut self.atoms, bit),
                FixKind::WallGranRegion(w) => w.post_force(&mut self.atoms, bit, dt, self.step, !setup)?,
                FixKind::WallGran(w) => w.post_force(&mut self.atoms, bit, dt, self.step, !setup),
                FixKind::Viscous(v) => v.post_force(&mut self.atoms, bit),
                FixKind::Enforce2d => super::fixes::enforce2d::post_force(&mut self.atoms, bit),
                FixKind::SetForce(s) => s.post_force(&mut self.atoms, bit),
                FixKind::Freeze(z) => z.post_force(&mut self.atoms, bit),
                _ => {}
            }
        }
        Ok(())
    }

    pub fn final_integrate(&mut self) -> Result<(), EngineError> {
        let dt = self.dt;
        for f in self.fixes.iter_mut().filter(|f| f.kind.setmask().has(Hooks::FINAL_INTEGRATE)) {
            let bit = f.groupbit;
            match &mut f.kind {
                FixKind::NphSphere(n) => {
                    let virial = self.pair.as_ref().map(|_| &self.virial.0);
                    n.final_integrate(&mut self.atoms, &self.domain, virial, self.units.boltz, bit)?;
                }
                FixKind::NveSphere(n) => n.final_integrate(&mut self.atoms, bit, dt),
                FixKind::MoveVariable(m) => m.final_integrate(&mut self.atoms, bit, dt),
                FixKind::MoveLinear(m) => m.final_integrate(&mut self.atoms, bit, dt),
                FixKind::MoveWiggle(m) => m.final_integrate(&mut self.atoms, bit, dt),
                FixKind::NveLimit(n) => n.final_integrate(&mut self.atoms, bit, dt),
                _ => {}
            }
        }
        Ok(())
    }

    /// end_of_step of fix `k` (the caller loops in definition order, with the interpreter's fix print between):
    /// fix deform changes the box at the steps it is due. `variables`: the values of its `variable` styles,
    /// evaluated by the caller at this step.
    pub fn end_of_step_fix(&mut self, k: usize, span: super::fixes::deform::RunSpan, variables: &super::fixes::deform::Variables) {
        let step = self.step;
        let f = &mut self.fixes[k];
        let bit = f.groupbit;
        if let FixKind::Deform(d) = &mut f.kind {
            if step % d.nevery != 0 {
                return;
            }
            d.end_of_step(step, span, variables, &mut self.atoms, &mut self.domain, bit);
            self.neighbor.set_shifts(&self.domain);
        }
    }

    /// `FixDeform::init` at each run's setup, with the run's clock.
    pub fn init_deform(&mut self, span: super::fixes::deform::RunSpan) -> Result<(), EngineError> {
        // `Domain::init` first: one fix per box component (its `box_change` flags), which also stops fix deform
        // beside a barostat on the same component before FixNH::init's own check could.
        let mut changers = [0; 6];
        for f in &self.fixes {
            let flags = match &f.kind {
                FixKind::Deform(d) => d.dimflag(),
                FixKind::NphSphere(n) => n.p_flag(),
                _ => continue,
            };
            for k in 0..6 {
                changers[k] += usize::from(flags[k]);
            }
        }
        if let Some(k) = (0..6).find(|&k| changers[k] > 1) {
            return Err(EngineError::Deform(format!("Must not have multiple fixes change box parameter {}", ["x", "y", "z", "yz", "xz", "xy"][k])));
        }
        let mut deformed = [false; 6];
        for f in &mut self.fixes {
            if let FixKind::Deform(d) = &mut f.kind {
                d.init(&self.domain, span).map_err(|e| EngineError::Deform(e.to_string()))?;
                self.domain.h_rate = d.h_rate();
                deformed = std::array::from_fn(|k| deformed[k] || d.dimflag()[k]);
            }
        }
        // `FixNH::init`, with its check against fix deform on the same component.
        for f in &mut self.fixes {
            if let FixKind::NphSphere(n) = &mut f.kind {
                n.init(&self.domain, span, deformed)?;
            }
        }
        Ok(())
    }

    /// `FixNH::setup` of each barostat, after the setup's forces.
    pub(crate) fn setup_barostats(&mut self) -> Result<(), EngineError> {
        let (step, boltz) = (self.step, self.units.boltz);
        let virial = self.pair.as_ref().map(|_| &self.virial.0);
        for f in &mut self.fixes {
            if let FixKind::NphSphere(n) = &mut f.kind {
                n.setup(&self.atoms, &self.domain, virial, boltz, step)?;
            }
        }
        Ok(())
    }

    /// Σ m v² over all atoms, the sum behind temp, ke and press.
    pub fn sum_mv2(&self) -> f64 {
        let mut s = 0.0;
        for (v, m) in self.atoms.v.iter().zip(&self.atoms.rmass) {
            s += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * m;
        }
        s
    }

    /// Degrees of freedom of `compute temp` on group all (`ComputeTemp::dof_compute`): dimension x N - extra/dof,
    /// N as counted at the run's setup or, with `dynamic/dof yes`, now.
    pub fn dof(&self) -> f64 {
        let n = match self.temp_dof.counted {
            Some(n) if !self.temp_dof.dynamic => n,
            _ => self.atoms.len(),
        };
        (self.domain.dimension * n) as f64 - self.temp_dof.extra
    }

    /// `ComputeTemp::setup` at a run's setup (`Modify::setup`): the group's atoms counted for the dof.
    pub fn count_temp_dof(&mut self) {
        self.temp_dof.counted = Some(self.atoms.len());
    }

    /// `temp` thermo keyword.
    pub fn temperature(&self) -> f64 {
        let dof = self.dof();
        if dof <= 0.0 {
            return 0.0;
        }
        let tfactor = 1.0 / (dof * self.units.boltz);
        self.sum_mv2() * tfactor
    }

    /// `ke` thermo keyword: via the temperature, as LAMMPS computes it (0 when dof <= 0).
    pub fn ke(&self) -> f64 {
        let t = self.temperature();
        t * (0.5 * self.dof() * self.units.boltz)
    }

    /// `press` thermo keyword (granular virial only, fixes contribute none), from the virial as last tallied;
    /// `virial_step` says at which step (LAMMPS refuses a pressure at a step that did not tally it).
    pub fn pressure(&self) -> f64 {
        self.pressure_with(self.dof(), self.temperature())
    }

    /// `press` from a given temperature and its dof (thermo_temp's, or `thermo_modify temp`'s compute).
    pub fn pressure_with(&self, dof: f64, t: f64) -> f64 {
        crate::engine::compute::Pressure::THERMO.scalar(self.pair_virial(), Some((t, dof)), self.units.boltz, &self.domain)
    }

    /// The pair style's virial for a pressure (None without a pair style, which then adds nothing).
    pub fn pair_virial(&self) -> Option<&[f64; 6]> {
        self.pair.as_ref().map(|_| &self.virial.0)
    }
}
