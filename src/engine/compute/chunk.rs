//! `compute chunk/atom` (`compute_chunk_atom.cpp`): gives each atom of the group a chunk number from 1 to
//! Nchunk, or 0 when it belongs to none: spatial bins (layers, pencils, bricks, spherical shells, cylindrical
//! shells times layers), the atom type, or the integer part of a per-atom compute or atom-style variable.
//! Fix ave/chunk and the `*/chunk` computes sum per chunk with these numbers. The compute keeps LAMMPS's
//! state between invocations: when Nchunk and the bins are set (`nchunk once|every`), a lock held by an
//! averaging fix, the ids kept from one step to the next (`ids once|nfreq`), and the `compress` renumbering.

use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};

use super::Ctx;

/// Where a bin layout starts along one axis (`lower`, `center`, `upper` or a coordinate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Origin {
    Lower,
    Center,
    Upper,
    Coord(f64),
}

/// One binned axis of bin/1d, 2d, 3d and the axis of bin/cylinder: the dimension, origin and bin width
/// (scaled by the lattice for `units lattice` when the compute is defined).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    pub dim: usize,
    pub origin: Origin,
    pub delta: f64,
}

/// What numbers the chunks.
#[derive(Clone, Debug, PartialEq)]
pub enum ChunkBy {
    /// bin/1d, bin/2d, bin/3d: one to three axes.
    Bins(Vec<Axis>),
    /// bin/sphere: origin, rmin, rmax, number of shells.
    Sphere { origin: [f64; 3], rmin: f64, rmax: f64, n: usize },
    /// bin/cylinder: the axis, the centre in the two other dimensions, rmin, rmax, number of shells.
    Cylinder { axis: Axis, centre: [f64; 3], rmin: f64, rmax: f64, n: usize },
    Type,
    /// `c_ID`, `c_ID[N]`, `v_name`: the interpreter evaluates the per-atom values and hands them in.
    Values(String),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum When {
    Once,
    Nfreq,
    Every,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Discard {
    No,
    Mixed,
    Yes,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Box,
    Lattice,
    Reduced,
}

/// A `bound` keyword's limit: the box's side or a coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    Box,
    Coord(f64),
}

/// The settings of a compute chunk/atom, as its constructor leaves them.
#[derive(Clone, Debug, PartialEq)]
pub struct ChunkSpec {
    pub by: ChunkBy,
    /// The compute's group, and the number of atom types (the chunks of `type`).
    pub groupbit: u32,
    pub ntypes: usize,
    pub region: Option<String>,
    /// `nchunk` given by the user (else chosen at each run's init).
    pub nchunk_set: Option<When>,
    pub nchunk: When,
    /// `limit N max|exact` (0: none).
    pub limit: usize,
    pub limit_exact: bool,
    /// `limit` came before `compress yes` (LAMMPS's `limitfirst`).
    pub limit_first: bool,
    pub ids: When,
    pub compress: bool,
    pub discard: Discard,
    pub bound_lo: [Bound; 3],
    pub bound_hi: [Bound; 3],
    pub scale: Scale,
    pub pbc: bool,
}

/// The volume of each chunk, for fix ave/chunk's densities: one value for all, or one per chunk.
#[derive(Clone, Debug, PartialEq)]
pub enum Volumes {
    Same(f64),
    Each(Vec<f64>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct ChunkState {
    /// `nchunk` as resolved by the last run's init.
    pub nchunk_flag: When,
    pub nchunk: usize,
    invoked_setup: Option<i64>,
    invoked_ichunk: Option<i64>,
    offset: [f64; 3],
    nlayers: [usize; 3],
    /// Per chunk: its coordinates (bin centres; radius then axis for a cylinder), `ncoord` values.
    pub coord: Vec<Vec<f64>>,
    pub volumes: Volumes,
    /// Per stored atom at the last assignment: its chunk (0: none).
    pub ichunk: Vec<i32>,
    exclude: Vec<bool>,
    /// compress: the original ID of each compressed chunk, and the map from original to compressed (1-based).
    pub chunk_id: Vec<i32>,
    hash: BTreeMap<i32, i32>,
    /// A fix's lock: its first step and last (None: for ever), and the fix holding it.
    lock: Option<(i64, Option<i64>, String)>,
    /// The ids kept by tag for `ids once` and `ids nfreq` (LAMMPS's fix STORE).
    store: HashMap<i64, i32>,
    sphere: (f64, f64, [f64; 3], f64),
    /// bin/cylinder: rmin, rmax, centre, 1/(shell width) and the number of layers along the axis.
    cyl: (f64, f64, [f64; 3], f64, usize),
    /// How many times `units reduced` binning has run since the interpreter last took the count: LAMMPS bins in
    /// place (`domain->x2lamda(nlocal)`, then `lamda2x`), so each binning leaves every atom at
    /// lamda2x(x2lamda(x)), which may differ from x in the last bit and changes the trajectory. The interpreter
    /// applies the same round trips to the atoms (`interpreter::chunks::settle`).
    pub roundtrips: u32,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ChunkAtom {
    pub spec: ChunkSpec,
    pub state: RefCell<ChunkState>,
}

/// A chunk/atom's failure when it is invoked, in LAMMPS's words.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ChunkError(pub String);

fn err(s: &str) -> ChunkError {
    ChunkError(s.to_string())
}

impl ChunkAtom {
    pub fn new(spec: ChunkSpec) -> ChunkAtom {
        let state = ChunkState {
            nchunk_flag: spec.nchunk,
            nchunk: 0,
            invoked_setup: None,
            invoked_ichunk: None,
            offset: [0.0; 3],
            nlayers: [0; 3],
            coord: Vec::new(),
            volumes: Volumes::Same(1.0),
            ichunk: Vec::new(),
            exclude: Vec::new(),
            chunk_id: Vec::new(),
            hash: BTreeMap::new(),
            lock: None,
            store: HashMap::new(),
            sphere: (0.0, 0.0, [0.0; 3], 0.0),
            cyl: (0.0, 0.0, [0.0; 3], 0.0, 0),
            roundtrips: 0,
        };
        ChunkAtom { spec, state: RefCell::new(state) }
    }

    pub fn binned(&self) -> bool {
        matches!(self.spec.by, ChunkBy::Bins(_) | ChunkBy::Sphere { .. } | ChunkBy::Cylinder { .. })
    }

    /// The number of coordinates each chunk has (`ncoord`): 1 to 3 for bins, 1 for spheres, 2 for cylinders.
    pub fn ncoord(&self) -> usize {
        match &self.spec.by {
            ChunkBy::Bins(axes) => axes.len(),
            ChunkBy::Sphere { .. } => 1,
            ChunkBy::Cylinder { .. } => 2,
            _ => 0,
        }
    }

    /// The `c_`/`v_` word the ids come from, if they do (`computeflag`).
    pub fn source(&self) -> Option<&str> {
        match &self.spec.by {
            ChunkBy::Values(w) => Some(w),
            _ => None,
        }
    }

    /// `ComputeChunkAtom::init` at a run's setup: spatial bins with `nchunk` unset are set once when the box
    /// cannot change size, at every invocation when it can.
    pub fn init(&self, box_change_size: bool) -> Result<(), ChunkError> {
        let s = &self.spec;
        let mut st = self.state.borrow_mut();
        if self.binned() && s.nchunk_set.is_none() && !s.compress && s.scale != Scale::Reduced {
            if !box_change_size {
                if st.nchunk_flag == When::Every && st.invoked_setup.is_some() {
                    st.invoked_setup = None;
                }
                st.nchunk_flag = When::Once;
            } else {
                st.nchunk_flag = When::Every;
            }
        }
        if s.ids == When::Once && st.nchunk_flag != When::Once {
            return Err(err("Compute chunk/atom ids once but nchunk is not once"));
        }
        Ok(())
    }

    /// `ComputeChunkAtom::setup` (Modify::setup, before the fixes' setup): what is done once is done now.
    pub fn setup(&self, cx: &Ctx, values: Option<&[f64]>) {
        let flag = self.state.borrow().nchunk_flag;
        if flag == When::Once {
            self.setup_chunks(cx, values);
        }
        if self.spec.ids == When::Once {
            self.compute_ichunk(cx, values);
        } else {
            self.state.borrow_mut().invoked_ichunk = None;
        }
    }

    /// `compute_peratom`: the chunk of each stored atom, as floats.
    pub fn peratom(&self, cx: &Ctx, values: Option<&[f64]>) -> Vec<f64> {
        self.setup_chunks(cx, values);
        self.compute_ichunk(cx, values);
        self.state.borrow().ichunk.iter().map(|&c| c as f64).collect()
    }

    /// `lock`: a fix keeps Nchunk fixed from `start` to `stop` (None: for ever).
    pub fn lock(&self, fix: &str, start: i64, stop: Option<i64>) -> Result<(), ChunkError> {
        let mut st = self.state.borrow_mut();
        if let Some((a, b, _)) = &st.lock {
            if *a != start || *b != stop {
                return Err(err("Two fix commands using same compute chunk/atom command in incompatible ways"));
            }
        }
        st.lock = Some((start, stop, fix.to_string()));
        Ok(())
    }

    pub fn unlock(&self, fix: &str) {
        let mut st = self.state.borrow_mut();
        if st.lock.as_ref().is_some_and(|l| l.2 == fix) {
            st.lock = None;
        }
    }

    /// `setup_chunks`: Nchunk, and the bins' layout and volumes, unless locked or already set once.
    pub fn setup_chunks(&self, cx: &Ctx, values: Option<&[f64]>) -> usize {
        let step = cx.step;
        let mut st = self.state.borrow_mut();
        if st.invoked_setup == Some(step) {
            return st.nchunk;
        }
        if st.lock.is_some() || (st.nchunk_flag == When::Once && st.invoked_setup.is_some()) {
            if self.binned() && self.spec.scale == Scale::Reduced && cx.domain.box_changes() {
                self.bin_volumes(&mut st, cx);
            }
            return st.nchunk;
        }
        st.invoked_setup = Some(step);
        match &self.spec.by {
            ChunkBy::Bins(axes) => {
                st.nchunk = self.setup_xyz_bins(&mut st, cx, axes);
                self.bin_volumes(&mut st, cx);
            }
            ChunkBy::Sphere { origin, rmin, rmax, n } => {
                st.nchunk = self.setup_sphere_bins(&mut st, cx, *origin, *rmin, *rmax, *n);
                self.bin_volumes(&mut st, cx);
            }
            ChunkBy::Cylinder { axis, centre, rmin, rmax, n } => {
                st.nchunk = self.setup_cylinder_bins(&mut st, cx, axis, *centre, *rmin, *rmax, *n);
                self.bin_volumes(&mut st, cx);
            }
            _ => {
                let p = cx.domain.prd();
                let mut v = p[0] * p[1];
                if cx.dimension == 3 {
                    v *= p[2];
                }
                st.volumes = Volumes::Same(v);
            }
        }
        self.assign_chunk_ids(&mut st, cx, values);
        if self.spec.by == ChunkBy::Type {
            st.nchunk = self.spec.ntypes;
        } else if !self.binned() {
            let hi = (0..st.ichunk.len()).filter(|&i| !st.exclude[i]).map(|i| st.ichunk[i]).max().unwrap_or(-1);
            st.nchunk = if hi <= 0 { 1 } else { hi as usize };
        }
        let s = &self.spec;
        let limited = |n: usize| if s.limit_exact { s.limit } else { n.min(s.limit) };
        if s.limit > 0 && !self.binned() {
            if !s.compress {
                st.nchunk = limited(st.nchunk);
            } else if s.limit_first {
                st.nchunk = st.nchunk.min(s.limit);
            }
        }
        if s.compress {
            compress_chunk_ids(&mut st);
        }
        if s.limit > 0 && !self.binned() && s.compress {
            st.nchunk = limited(st.nchunk);
        }
        st.nchunk
    }

    /// `compute_ichunk`: each atom's chunk at this step, 0 for none.
    pub fn compute_ichunk(&self, cx: &Ctx, values: Option<&[f64]>) {
        let step = cx.step;
        let mut st = self.state.borrow_mut();
        let a = cx.atoms;
        let n = a.len();
        // Atoms created between runs at the same step make the stored chunks stale. LAMMPS 29Sep2021 then keeps
        // its array, indexed in the atom order before the run's setup sorted the atoms, for that one step; here
        // the chunks are taken again (from the kept ids under `ids once`, where a new atom has none).
        if st.invoked_ichunk == Some(step) && st.ichunk.len() == n {
            return;
        }
        let restore = (self.spec.ids == When::Once && st.invoked_ichunk.is_some()) || (self.spec.ids == When::Nfreq && st.lock.as_ref().is_some_and(|l| step > l.0));
        if restore {
            st.invoked_ichunk = Some(step);
            // LAMMPS's store follows its atoms; an atom created since starts with chunk 0 (`set_arrays`).
            st.ichunk = (0..n).map(|i| st.store.get(&a.tag[i]).copied().unwrap_or(0)).collect();
            return;
        }
        if st.invoked_setup.is_none_or(|s| step > s) || st.invoked_ichunk.is_none() || st.exclude.len() != n {
            self.assign_chunk_ids(&mut st, cx, values);
        }
        st.invoked_ichunk = Some(step);
        let nchunk = st.nchunk as i32;
        let st = &mut *st;
        for i in 0..n {
            if st.exclude[i] {
                continue;
            }
            if self.spec.compress {
                match st.hash.get(&st.ichunk[i]) {
                    Some(&k) => st.ichunk[i] = k,
                    None if !self.binned() && self.spec.discard == Discard::No => st.ichunk[i] = nchunk,
                    None => st.exclude[i] = true,
                }
            } else if st.ichunk[i] < 1 || st.ichunk[i] > nchunk {
                match self.spec.discard {
                    Discard::No => st.ichunk[i] = nchunk,
                    _ => st.exclude[i] = true,
                }
            }
        }
        for i in 0..n {
            if st.exclude[i] {
                st.ichunk[i] = 0;
            }
        }
        if self.spec.ids == When::Once || (self.spec.ids == When::Nfreq && st.lock.is_some()) {
            st.store = (0..n).map(|i| (a.tag[i], st.ichunk[i])).collect();
        }
    }

    /// `assign_chunk_ids`: who is excluded (group, region), and the raw chunk of the others.
    fn assign_chunk_ids(&self, st: &mut ChunkState, cx: &Ctx, values: Option<&[f64]>) {
        let a = cx.atoms;
        let n = a.len();
        let region = self.spec.region.as_ref().and_then(|id| cx.regions.iter().find(|r| &r.id == id));
        st.ichunk.resize(n, 0);
        st.exclude = (0..n).map(|i| a.mask[i] & self.spec.groupbit == 0 || region.is_some_and(|r| !r.matches(&a.x[i]))).collect();
        match &self.spec.by {
            ChunkBy::Bins(axes) => self.atom2bins(st, cx, axes),
            ChunkBy::Sphere { .. } => self.atom2sphere(st, cx),
            ChunkBy::Cylinder { axis, .. } => self.atom2cylinder(st, cx, axis),
            ChunkBy::Type => {
                for i in (0..n).filter(|&i| !st.exclude[i]) {
                    st.ichunk[i] = a.kind[i] as i32;
                }
            }
            ChunkBy::Values(_) => {
                for i in (0..n).filter(|&i| !st.exclude[i]) {
                    // C's static_cast<int>: toward zero.
                    st.ichunk[i] = values.map(|v| v[i] as i32).unwrap_or(0);
                }
            }
        }
    }

    /// The box's bounds and lengths in the compute's units (reduced: 0, 1, 1).
    fn box_bounds(&self, cx: &Ctx) -> ([f64; 3], [f64; 3], [f64; 3]) {
        if self.spec.scale == Scale::Reduced {
            ([0.0; 3], [1.0; 3], [1.0; 3])
        } else {
            let (lo, hi, p) = (cx.domain.lo, cx.domain.hi, cx.domain.prd());
            ([lo[0], lo[1], lo[2]], [hi[0], hi[1], hi[2]], [p[0], p[1], p[2]])
        }
    }

    fn setup_xyz_bins(&self, st: &mut ChunkState, cx: &Ctx, axes: &[Axis]) -> usize {
        let (mut binlo, mut binhi, _) = self.box_bounds(cx);
        for d in 0..3 {
            if let Bound::Coord(v) = self.spec.bound_lo[d] {
                binlo[d] = v;
            }
            if let Bound::Coord(v) = self.spec.bound_hi[d] {
                binhi[d] = v;
            }
        }
        let mut nbins = 1;
        for (m, ax) in axes.iter().enumerate() {
            let d = ax.dim;
            let inv = 1.0 / ax.delta;
            let origin = match ax.origin {
                Origin::Lower => binlo[d],
                Origin::Upper => binhi[d],
                Origin::Center => 0.5 * (binlo[d] + binhi[d]),
                Origin::Coord(c) => c,
            };
            // A whole number of bins from the origin covering [binlo, binhi] (C's truncating casts).
            let lo = if origin < binlo[d] {
                origin + ((binlo[d] - origin) * inv) as i32 as f64 * ax.delta
            } else {
                let lo = origin - ((origin - binlo[d]) * inv) as i32 as f64 * ax.delta;
                if lo > binlo[d] { lo - ax.delta } else { lo }
            };
            let hi = if origin < binhi[d] {
                let hi = origin + ((binhi[d] - origin) * inv) as i32 as f64 * ax.delta;
                if hi < binhi[d] { hi + ax.delta } else { hi }
            } else {
                origin - ((origin - binhi[d]) * inv) as i32 as f64 * ax.delta
            };
            st.offset[m] = lo;
            st.nlayers[m] = ((hi - lo) * inv + 0.5) as i32 as usize;
            nbins *= st.nlayers[m];
        }
        let (offset, nl) = (st.offset, st.nlayers);
        let centre = |m: usize, i: usize| offset[m] + (i as f64 + 0.5) * axes[m].delta;
        st.coord.clear();
        match axes.len() {
            1 => st.coord.extend((0..nl[0]).map(|i| vec![centre(0, i)])),
            2 => {
                for i in 0..nl[0] {
                    for j in 0..nl[1] {
                        st.coord.push(vec![centre(0, i), centre(1, j)]);
                    }
                }
            }
            _ => {
                for i in 0..nl[0] {
                    for j in 0..nl[1] {
                        for k in 0..nl[2] {
                            st.coord.push(vec![centre(0, i), centre(1, j), centre(2, k)]);
                        }
                    }
                }
            }
        }
        nbins
    }

    /// The inner and outer radius of shell `i` of `n` between rmin and rmax (the last ends at rmax exactly).
    fn shell(rmin: f64, rmax: f64, n: usize, i: usize) -> (f64, f64) {
        let rlo = rmin + i as f64 * (rmax - rmin) / n as f64;
        let rhi = if i == n - 1 { rmax } else { rmin + (i + 1) as f64 * (rmax - rmin) / n as f64 };
        (rlo, rhi)
    }

    fn setup_sphere_bins(&self, st: &mut ChunkState, cx: &Ctx, origin: [f64; 3], rmin: f64, rmax: f64, n: usize) -> usize {
        let (o, rmin, rmax) = if self.spec.scale == Scale::Reduced {
            let o = cx.domain.lamda2x(&crate::engine::Vec3::new(origin[0], origin[1], origin[2]));
            let w = cx.domain.hi[0] - cx.domain.lo[0];
            ([o[0], o[1], o[2]], rmin * w, rmax * w)
        } else {
            (origin, rmin, rmax)
        };
        st.sphere = (rmin, rmax, o, n as f64 / (rmax - rmin));
        st.coord = (0..n).map(|i| Self::shell(rmin, rmax, n, i)).map(|(a, b)| vec![0.5 * (a + b)]).collect();
        n
    }

    #[allow(clippy::too_many_arguments)]
    fn setup_cylinder_bins(&self, st: &mut ChunkState, cx: &Ctx, axis: &Axis, centre: [f64; 3], rmin: f64, rmax: f64, n: usize) -> usize {
        let nplane = self.setup_xyz_bins(st, cx, std::slice::from_ref(axis));
        let (c1, _) = cyl_dims(axis.dim);
        let (c, rmin, rmax) = if self.spec.scale == Scale::Reduced {
            let o = cx.domain.lamda2x(&crate::engine::Vec3::new(centre[0], centre[1], centre[2]));
            let w = cx.domain.hi[c1] - cx.domain.lo[c1];
            ([o[0], o[1], o[2]], rmin * w, rmax * w)
        } else {
            (centre, rmin, rmax)
        };
        st.cyl = (rmin, rmax, c, n as f64 / (rmax - rmin), nplane);
        let along: Vec<f64> = st.coord.iter().map(|c| c[0]).collect();
        st.coord.clear();
        for i in 0..n {
            let (a, b) = Self::shell(rmin, rmax, n, i);
            for &z in &along {
                st.coord.push(vec![0.5 * (a + b), z]);
            }
        }
        n * nplane
    }

    fn bin_volumes(&self, st: &mut ChunkState, cx: &Ctx) {
        let p = cx.domain.prd();
        let (_, _, prd) = self.box_bounds(cx);
        match &self.spec.by {
            ChunkBy::Bins(axes) => {
                let mut v = if cx.dimension == 3 { p[0] * p[1] * p[2] } else { p[0] * p[1] };
                for ax in axes {
                    v *= ax.delta / prd[ax.dim];
                }
                st.volumes = Volumes::Same(v);
            }
            ChunkBy::Sphere { n, .. } => {
                let (rmin, rmax, _, _) = st.sphere;
                let vol = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
                st.volumes = Volumes::Each((0..st.nchunk).map(|i| Self::shell(rmin, rmax, *n, i)).map(|(a, b)| vol(b) - vol(a)).collect());
            }
            ChunkBy::Cylinder { axis, n, .. } => {
                let (rmin, rmax, _, _, nplane) = st.cyl;
                let thick = p[axis.dim] * axis.delta / prd[axis.dim];
                let area = |r: f64| std::f64::consts::PI * r * r;
                st.volumes = Volumes::Each((0..st.nchunk).map(|i| Self::shell(rmin, rmax, *n, i / nplane)).map(|(a, b)| (area(b) - area(a)) * thick).collect());
            }
            _ => {}
        }
    }

    /// An atom's coordinate along `d` in the compute's units, folded once into a periodic box.
    fn folded(&self, cx: &Ctx, x: &crate::engine::Vec3, d: usize) -> f64 {
        let (lo, hi, prd) = self.box_bounds(cx);
        let mut v = if self.spec.scale == Scale::Reduced { cx.domain.x2lamda(x)[d] } else { x[d] };
        if cx.domain.periodic(d) {
            if v < lo[d] {
                v += prd[d];
            }
            if v >= hi[d] {
                v -= prd[d];
            }
        }
        v
    }

    /// One axis's bin of each atom, or its exclusion (`atom2bin1d` .. `atom2bin3d`).
    fn layer(&self, st: &ChunkState, m: usize, ax: &Axis, v: f64) -> Option<i32> {
        let mut ibin = ((v - st.offset[m]) * (1.0 / ax.delta)) as i32;
        if v < st.offset[m] {
            ibin -= 1;
        }
        let top = st.nlayers[m] as i32 - 1;
        let d = ax.dim;
        match self.spec.discard {
            Discard::Mixed => {
                // Mixed: below a `lower` bound the atom goes in the first bin, below a coordinate bound it is
                // discarded. Above the last bin it is always discarded: LAMMPS tests `!maxflag`, and its `upper`
                // is 2, not 0 (enum LOWER, CENTER, UPPER, COORD), so the box's top is treated as a coordinate
                // bound. It matters when a lock keeps the bins while the box grows.
                match self.spec.bound_lo[d] {
                    Bound::Box => ibin = ibin.max(0),
                    Bound::Coord(_) if ibin < 0 => return None,
                    _ => {}
                }
                if ibin > top {
                    return None;
                }
            }
            Discard::No => ibin = ibin.max(0).min(top),
            Discard::Yes if ibin < 0 || ibin > top => return None,
            Discard::Yes => {}
        }
        Some(ibin)
    }

    fn atom2bins(&self, st: &mut ChunkState, cx: &Ctx, axes: &[Axis]) {
        let a = cx.atoms;
        if self.spec.scale == Scale::Reduced {
            st.roundtrips += 1;
        }
        for i in 0..a.len() {
            if st.exclude[i] {
                continue;
            }
            let mut ibin = 0i32;
            let mut out = false;
            for (m, ax) in axes.iter().enumerate() {
                match self.layer(st, m, ax, self.folded(cx, &a.x[i], ax.dim)) {
                    Some(b) => ibin = ibin * st.nlayers[m] as i32 + b,
                    None => {
                        out = true;
                        break;
                    }
                }
            }
            if out {
                st.exclude[i] = true;
            } else {
                st.ichunk[i] = ibin + 1;
            }
        }
    }

    fn atom2sphere(&self, st: &mut ChunkState, cx: &Ctx) {
        let a = cx.atoms;
        let (rmin, _, o, inv) = st.sphere;
        let (lo, hi, p) = (cx.domain.lo, cx.domain.hi, cx.domain.prd());
        let half = p * 0.5;
        for i in 0..a.len() {
            if st.exclude[i] {
                continue;
            }
            let mut d = [0.0; 3];
            for k in 0..3 {
                let mut v = a.x[i][k];
                if cx.domain.periodic(k) {
                    while v < lo[k] {
                        v += p[k];
                    }
                    while v >= hi[k] {
                        v -= p[k];
                    }
                }
                d[k] = v - o[k];
                if self.spec.pbc && cx.domain.periodic(k) {
                    while d[k].abs() > half[k] {
                        if d[k] < 0.0 {
                            d[k] += p[k];
                        } else {
                            d[k] -= p[k];
                        }
                    }
                }
            }
            let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            match shell_bin(r, rmin, inv, st.nchunk, self.spec.discard) {
                Some(b) => st.ichunk[i] = b + 1,
                None => st.exclude[i] = true,
            }
        }
    }

    fn atom2cylinder(&self, st: &mut ChunkState, cx: &Ctx, axis: &Axis) {
        self.atom2bins(st, cx, std::slice::from_ref(axis));
        let a = cx.atoms;
        let (rmin, _, c, inv, nplane) = st.cyl;
        let ncbin = match &self.spec.by {
            ChunkBy::Cylinder { n, .. } => *n,
            _ => 1,
        };
        let (c1, c2) = cyl_dims(axis.dim);
        let (lo, hi, p) = (cx.domain.lo, cx.domain.hi, cx.domain.prd());
        for i in 0..a.len() {
            if st.exclude[i] {
                continue;
            }
            let kbin = st.ichunk[i] - 1;
            let mut d = [0.0; 2];
            for (j, &k) in [c1, c2].iter().enumerate() {
                let mut v = a.x[i][k];
                if cx.domain.periodic(k) {
                    if v < lo[k] {
                        v += p[k];
                    }
                    if v >= hi[k] {
                        v -= p[k];
                    }
                }
                d[j] = v - c[k];
                // Once, not until within half a box (LAMMPS's `if` here against the `while` of bin/sphere).
                if self.spec.pbc && cx.domain.periodic(k) && d[j].abs() > 0.5 * p[k] {
                    if d[j] < 0.0 {
                        d[j] += p[k];
                    } else {
                        d[j] -= p[k];
                    }
                }
            }
            let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
            match shell_bin(r, rmin, inv, ncbin, self.spec.discard) {
                Some(b) => st.ichunk[i] = b * nplane as i32 + kbin + 1,
                None => st.exclude[i] = true,
            }
        }
    }
}

/// The two dimensions across a cylinder's axis, in LAMMPS's order.
pub fn cyl_dims(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// The shell of radius `r` (0-based), or None when discarded; mixed keeps the out-of-range in the end shells.
fn shell_bin(r: f64, rmin: f64, inv: f64, n: usize, discard: Discard) -> Option<i32> {
    let mut b = ((r - rmin) * inv) as i32;
    if r < rmin {
        b -= 1;
    }
    match discard {
        Discard::Mixed | Discard::No => Some(b.max(0).min(n as i32 - 1)),
        Discard::Yes if b < 0 || b >= n as i32 => None,
        Discard::Yes => Some(b),
    }
}

/// `compress_chunk_ids`: the populated IDs in increasing order, renumbered from 1.
fn compress_chunk_ids(st: &mut ChunkState) {
    st.hash.clear();
    for i in 0..st.ichunk.len() {
        if !st.exclude[i] {
            st.hash.insert(st.ichunk[i], 0);
        }
    }
    st.nchunk = st.hash.len();
    st.chunk_id = st.hash.keys().copied().collect();
    for (k, v) in st.hash.values_mut().enumerate() {
        *v = k as i32 + 1;
    }
}
