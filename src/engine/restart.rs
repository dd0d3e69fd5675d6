//! The engine's part of a restart file (`src/write_restart.cpp`, `read_restart.cpp`): box,
//! atoms, pair coefficients, timestep, step and time, the neighbor list with its contact history,
//! and the state of fixes that keep any (fix move's original positions and time origin,
//! wall/gran/region's per-atom shear history), keyed by fix ID and style as LAMMPS does.
//!
//! LAMMPS does not store neighbor settings or fixes; a resumed deck re-issues them, and a fix
//! re-issued with the same ID and style takes its state back. We also keep what a run in
//! progress needs to go on bit for bit (forces, torques, virial, the rebuild check), which
//! LAMMPS recomputes instead (its doc: granular restarts are not exact).

use super::atoms::Atoms;
use super::contact::granular::{MixedPair, PairGranular};
use super::contact::model::{ContactModel, Damping, Normal, Rolling, Tangential, Twisting, EXTRA_MAX};
use super::domain::{Domain, Side};
use super::fixes::move_origin::MoveOrigin;
use super::fixes::wall_contact::WallHistory;
use super::fixes::nph_sphere::BarostatState;
use super::fixes::FixKind;
use super::neighbor::{NeighborSettings, PairList};
use super::system::{EngineError, System, Units};
use super::Vec3;
use crate::formats::restart::{Decoder, Encoder, RestartError};

/// State a fix leaves in a restart file, for a later fix with the same ID and style.
#[derive(Clone, Debug)]
pub struct FixState {
    pub id: String,
    pub style: String,
    pub data: FixData,
}

#[derive(Clone, Debug)]
pub enum FixData {
    /// `fix move`: original positions by tag and the creation step.
    Move { entries: Vec<(i64, Vec3)>, time_origin: i64 },
    /// `fix wall/gran` (one contact per atom) and, in files of versions 1-3, `fix wall/gran/region`: per atom in
    /// storage order, three slots of a tangential history.
    Wall { ncontact: Vec<usize>, walls: Vec<[usize; 3]>, history: Vec<[[f64; 3]; 3]> },
    /// `fix wall/gran/region` (version 4): per atom its contact count, and `tmax` slots of face id and history.
    WallSlots { tmax: usize, ncontact: Vec<usize>, walls: Vec<usize>, history: Vec<WallHistory> },
    /// `fix nph/sphere` (version 6): FixNH's global state.
    Barostat(BarostatState),
}

impl FixData {
    /// Per-atom state or the fix's global state: LAMMPS's two messages when a fix takes it back.
    pub fn is_global(&self) -> bool {
        matches!(self, FixData::Barostat(_))
    }
}

/// What a run in progress needs beyond the state (`RestartError` if the file lacks it).
#[derive(Clone, Debug)]
pub struct RunState {
    /// The neighbor settings the list was built with; a resumed deck with other settings rebuilds.
    pub settings: NeighborSettings,
}

fn vec3(e: &mut Encoder, v: &Vec3) {
    e.f64s(&[v[0], v[1], v[2]]);
}

fn read_vec3(d: &mut Decoder) -> Result<Vec3, RestartError> {
    let a = d.f64_3()?;
    Ok(Vec3::new(a[0], a[1], a[2]))
}

fn side_code(s: Side) -> u8 {
    match s {
        Side::Periodic => 0,
        Side::Fixed => 1,
        Side::Shrink => 2,
        Side::ShrinkMin => 3,
    }
}

fn side_of(d: &Decoder, b: u8) -> Result<Side, RestartError> {
    Ok(match b {
        0 => Side::Periodic,
        1 => Side::Fixed,
        2 => Side::Shrink,
        3 => Side::ShrinkMin,
        _ => return Err(d.corrupt(format!("boundary code {}", b))),
    })
}

fn encode_settings(e: &mut Encoder, s: &NeighborSettings) {
    e.f64(s.skin);
    e.u64(s.every);
    e.u64(s.delay);
    e.bool(s.check);
    e.len(s.exclude.len());
    for &(a, b) in &s.exclude {
        e.u64(a as u64);
        e.u64(b as u64);
    }
    e.f64(s.binsize);
    e.f64(s.ghost_cutoff);
}

fn decode_settings(d: &mut Decoder) -> Result<NeighborSettings, RestartError> {
    let skin = d.f64()?;
    let every = d.u64()?;
    let delay = d.u64()?;
    let check = d.bool()?;
    let n = d.len(16)?;
    let mut exclude = Vec::with_capacity(n);
    for _ in 0..n {
        exclude.push((d.u64()? as usize, d.u64()? as usize));
    }
    // Version 1 had neither `neigh_modify binsize` nor `comm_modify cutoff` (both ignored then: the defaults).
    let (binsize, ghost_cutoff) = if d.version >= 2 { (d.f64()?, d.f64()?) } else { (0.0, 0.0) };
    // `neighbor ... multi` is not stored (LAMMPS's restart files keep no neighbor style): a resumed deck gives it again.
    Ok(NeighborSettings { skin, every, delay, check, exclude, binsize, ghost_cutoff, multi: None, comm_multi: None })
}

/// Version 1-2 codes of the damping and tangential models (the Hooke models of those versions).
fn damping_of_code(b: u8) -> Option<Damping> {
    [Damping::Velocity, Damping::MassVelocity, Damping::Viscoelastic, Damping::Tsuji].get(b as usize).copied()
}

fn tangential_of_code(b: u8) -> Option<Tangential> {
    [Tangential::NoHistory, Tangential::History, Tangential::ForceHistory].get(b as usize).copied()
}

/// A tangential model's word in a restart file: its keyword, or `force_history` for the path LAMMPS gives a
/// linear_nohistory pair in a history scene.
fn tangential_word(t: Tangential) -> &'static str {
    match t {
        Tangential::ForceHistory => "force_history",
        t => t.name(),
    }
}

/// Writes one pair model by its sub-models' names and its coefficients (version 3).
fn encode_model(e: &mut Encoder, c: &ContactModel) {
    e.str(c.normal.name());
    e.str(c.damping.name());
    e.str(tangential_word(c.tangential));
    e.str(c.rolling.name());
    e.str(c.twisting.name());
    e.f64s(&[c.kn, c.eta_n, c.emod, c.poisson, c.coh, c.kt, c.x_gamma_t, c.mu]);
    e.f64s(&c.roll);
    e.f64s(&c.twist);
    e.bool(c.limit_damping);
}

fn decode_model(d: &mut Decoder) -> Result<ContactModel, RestartError> {
    let normal = d.str()?;
    let normal = Normal::from_name(&normal).ok_or_else(|| d.corrupt(format!("normal model {normal}")))?;
    let damping = d.str()?;
    let damping = Damping::from_name(&damping).ok_or_else(|| d.corrupt(format!("damping model {damping}")))?;
    let tang = d.str()?;
    let tangential = if tang == "force_history" { Some(Tangential::ForceHistory) } else { Tangential::from_name(&tang) };
    let tangential = tangential.ok_or_else(|| d.corrupt(format!("tangential model {tang}")))?;
    let rolling = match d.str()?.as_str() {
        "none" => Rolling::None,
        "sds" => Rolling::Sds,
        w => return Err(d.corrupt(format!("rolling model {w}"))),
    };
    let twisting = match d.str()?.as_str() {
        "none" => Twisting::None,
        "marshall" => Twisting::Marshall,
        "sds" => Twisting::Sds,
        w => return Err(d.corrupt(format!("twisting model {w}"))),
    };
    let mut v = [0.0; 8];
    for x in v.iter_mut() {
        *x = d.f64()?;
    }
    let roll = d.f64_3()?;
    let twist = d.f64_3()?;
    let limit_damping = d.bool()?;
    let [kn, eta_n, emod, poisson, coh, kt, x_gamma_t, mu] = v;
    Ok(ContactModel { normal, kn, eta_n, emod, poisson, coh, damping, tangential, kt, x_gamma_t, mu, rolling, roll, twisting, twist, limit_damping })
}

/// Writes the whole engine state (everything but fixes, which `encode_fixes` writes).
pub fn encode_system(sys: &System, e: &mut Encoder) {
    e.tag(b"UNIT");
    e.str(sys.units.name);
    e.tag(b"TIME");
    e.i64(sys.step);
    e.f64(sys.dt);
    e.f64(sys.atime);
    e.i64(sys.atimestep);
    e.tag(b"BOX ");
    let dom = &sys.domain;
    for k in 0..3 {
        e.u8(side_code(dom.boundary[k][0]));
        e.u8(side_code(dom.boundary[k][1]));
    }
    vec3(e, &dom.lo);
    vec3(e, &dom.hi);
    for v in dom.shrink_state() {
        vec3(e, &v);
    }
    e.bool(dom.triclinic);
    e.f64(dom.xy);
    e.f64(dom.xz);
    e.f64(dom.yz);
    e.u8(dom.dimension as u8);
    e.tag(b"GRPS");
    e.len(sys.groups.len());
    for g in &sys.groups {
        e.str(g);
    }
    e.tag(b"ATOM");
    e.u64(sys.ntypes as u64);
    e.u64(sys.natoms_read as u64);
    let a = &sys.atoms;
    e.len(a.len());
    for i in 0..a.len() {
        e.i64(a.tag[i]);
        e.u64(a.kind[i] as u64);
        e.u32(a.mask[i]);
        for v in [&a.x[i], &a.v[i], &a.f[i], &a.omega[i], &a.torque[i]] {
            vec3(e, v);
        }
        e.f64(a.radius[i]);
        e.f64(a.rmass[i]);
        for k in 0..3 {
            e.u32(a.image[i][k] as u32);
        }
    }
    e.tag(b"PAIR");
    match &sys.pair {
        None => e.bool(false),
        Some(p) => {
            e.bool(true);
            e.u64(p.ntypes as u64);
            let mut set = Vec::new();
            for i in 1..=p.ntypes {
                for j in i..=p.ntypes {
                    if let (true, Some(c)) = (p.is_explicit(i, j), p.get(i, j)) {
                        set.push((i, j, *c));
                    }
                }
            }
            // Version 3: a classic style by name with its coefficients.
            e.bool(p.classic.is_some());
            if let Some((kind, c)) = &p.classic {
                e.str(kind.name());
                e.f64s(&[c.kn, c.kt, c.gamman, c.gammat, c.xmu]);
                e.bool(c.dampflag);
                e.bool(c.limit_damping);
            }
            e.len(set.len());
            for &(i, j, c) in &set {
                e.u64(i as u64);
                e.u64(j as u64);
                encode_model(e, &c);
            }
            // Version 6: the global cutoff and each set pair's (negative: not given).
            e.f64(p.cutoff_global);
            for &(i, j, _) in &set {
                e.f64(p.cutoff_of(i, j));
            }
        }
    }
    e.tag(b"NEIG");
    let n = &sys.neighbor;
    encode_settings(e, &n.settings);
    e.f64(n.cutneighmax);
    e.u64(n.ago);
    e.u64(n.nbuilds);
    e.u64(n.ndanger);
    e.bool(n.pair_active);
    let (xhold, lo, hi) = n.hold_state();
    e.len(xhold.len());
    for x in xhold {
        vec3(e, x);
    }
    vec3(e, &lo);
    vec3(e, &hi);
    let l = &n.list;
    e.len(l.start.len());
    for &s in &l.start {
        e.u64(s as u64);
    }
    e.len(l.j.len());
    for p in 0..l.j.len() {
        e.u32(l.j[p]);
        e.u8(l.shift[p]);
        e.bool(l.touch[p]);
        // A pair that is not touching holds a zero history (the separation sweep clears it); written as zero regardless.
        e.f64s(if l.touch[p] { &l.history[p] } else { &[0.0; 3] });
    }
    for s in &l.shifts {
        vec3(e, s);
    }
    e.bool(l.newton);
    // Version 3: the extra history slots (rescale radius, rolling, twisting) of scenes that keep them.
    e.len(l.extra.len());
    for (p, x) in l.extra.iter().enumerate() {
        e.f64s(if l.touch[p] { x } else { &[0.0; EXTRA_MAX] });
    }
    e.f64s(&sys.virial.0);
    e.bool(sys.virial_step.is_some());
    e.i64(sys.virial_step.unwrap_or(0));
    // `atom_modify sort` is kept by LAMMPS; `nextsort` is what a run in progress needs to sort when the
    // uninterrupted one would.
    e.tag(b"SORT");
    e.i64(sys.sort.every);
    e.f64(sys.sort.user_binsize);
    e.i64(sys.sort.nextsort);
}

/// Reads what `encode_system` wrote. Neighbor settings come back as the units' defaults (LAMMPS
/// does not store them; the deck re-issues them); the stored ones are returned for comparison.
pub fn decode_system(d: &mut Decoder) -> Result<(System, RunState), RestartError> {
    d.tag(b"UNIT")?;
    let units = match d.str()?.as_str() {
        "si" => Units::SI,
        "lj" => Units::LJ,
        other => return Err(d.corrupt(format!("units `{}`", other))),
    };
    d.tag(b"TIME")?;
    let step = d.i64()?;
    let dt = d.f64()?;
    let atime = d.f64()?;
    let atimestep = d.i64()?;
    // A checksum proves the bytes are the ones written, not that a writer (or an editor of the file) wrote sense:
    // LAMMPS's steps are never negative (`Update::reset_timestep`: "Timestep must be >= 0").
    if step < 0 || !(0..=step).contains(&atimestep) {
        return Err(d.corrupt(format!("step {step} (time last set at step {atimestep}): a step is never negative")));
    }
    if !(dt.is_finite() && dt > 0.0 && atime.is_finite()) {
        return Err(d.corrupt(format!("timestep {dt}, time {atime}")));
    }
    d.tag(b"BOX ")?;
    let mut boundary = [[Side::Periodic; 2]; 3];
    for b in &mut boundary {
        let lo = d.u8()?;
        let hi = d.u8()?;
        *b = [side_of(d, lo)?, side_of(d, hi)?];
    }
    let lo = read_vec3(d)?;
    let hi = read_vec3(d)?;
    let shrink = [read_vec3(d)?, read_vec3(d)?, read_vec3(d)?];
    let mut domain = Domain::from_state(boundary, lo, hi, shrink);
    // Version 6 keeps the tilt (`Domain::triclinic`, `xy xz yz`); older files had orthogonal boxes only.
    if d.version >= 6 {
        domain.triclinic = d.bool()?;
        (domain.xy, domain.xz, domain.yz) = (d.f64()?, d.f64()?, d.f64()?);
        if !(domain.xy.is_finite() && domain.xz.is_finite() && domain.yz.is_finite()) || !domain.triclinic && (domain.xy, domain.xz, domain.yz) != (0.0, 0.0, 0.0) {
            return Err(d.corrupt(format!("tilt factors {} {} {}", domain.xy, domain.xz, domain.yz)));
        }
    }
    // Version 7 keeps the dimension (LAMMPS's restart header has it); older files were all 3-d.
    if d.version >= 7 {
        domain.dimension = match d.u8()? {
            3 => 3,
            // LAMMPS keeps a 2-d box periodic in z and untilted out of the plane.
            2 if domain.periodic(2) && domain.xz == 0.0 && domain.yz == 0.0 => 2,
            k => return Err(d.corrupt(format!("dimension {k}"))),
        };
    }
    d.tag(b"GRPS")?;
    let ng = d.len(8)?;
    if ng == 0 || ng > 32 {
        return Err(d.corrupt(format!("{} groups", ng)));
    }
    let mut groups = Vec::with_capacity(ng);
    for _ in 0..ng {
        groups.push(d.str()?);
    }
    d.tag(b"ATOM")?;
    let ntypes = d.u64()? as usize;
    let natoms_read = d.u64()? as usize;
    // 8 + 8 + 4 + 15 * 8 + 2 * 8 + 3 * 4 bytes per atom.
    let n = d.len(168)?;
    if ntypes == 0 || ntypes > 1 << 16 {
        return Err(d.corrupt(format!("{} atom types", ntypes)));
    }
    let mut atoms = Atoms::default();
    let mut seen = std::collections::HashSet::with_capacity(n.min(1 << 20));
    for _ in 0..n {
        let tag = d.i64()?;
        // The data file's rule (`AtomVec::data_atom`): ids 1..2^31-1, each once.
        if tag <= 0 || tag > i32::MAX as i64 {
            return Err(d.corrupt(format!("atom id {tag} is not in 1..{}", i32::MAX)));
        }
        if !seen.insert(tag) {
            return Err(d.corrupt(format!("atom id {tag} appears twice")));
        }
        let kind = d.u64()? as usize;
        if kind == 0 || kind > ntypes {
            return Err(d.corrupt(format!("atom {} has type {} of {}", tag, kind, ntypes)));
        }
        let mask = d.u32()?;
        let x = read_vec3(d)?;
        let v = read_vec3(d)?;
        let f = read_vec3(d)?;
        let omega = read_vec3(d)?;
        let torque = read_vec3(d)?;
        let radius = d.f64()?;
        let rmass = d.f64()?;
        let image = [d.u32()? as i32, d.u32()? as i32, d.u32()? as i32];
        atoms.push(tag, kind, x, radius, rmass, image);
        let i = atoms.len() - 1;
        atoms.mask[i] = mask;
        atoms.v[i] = v;
        atoms.f[i] = f;
        atoms.omega[i] = omega;
        atoms.torque[i] = torque;
    }
    let mut sys = System::new(units, atoms, domain, ntypes);
    sys.step = step;
    sys.dt = dt;
    sys.atime = atime;
    sys.atimestep = atimestep;
    sys.groups = groups;
    sys.natoms_read = natoms_read;
    d.tag(b"PAIR")?;
    if d.bool()? {
        let pn = d.u64()? as usize;
        if pn != ntypes {
            return Err(d.corrupt(format!("pair table for {} types, box has {}", pn, ntypes)));
        }
        let mut p = PairGranular::new(ntypes).map_err(|e| d.corrupt(e.to_string()))?;
        if d.version >= 3 && d.bool()? {
            let name = d.str()?;
            let kind = super::contact::law::Classic::from_name(&name).ok_or_else(|| d.corrupt(format!("pair style gran/{name}")))?;
            let v = [d.f64()?, d.f64()?, d.f64()?, d.f64()?, d.f64()?];
            let (dampflag, limit_damping) = (d.bool()?, d.bool()?);
            p.classic = Some((kind, super::contact::law::ClassicCoeffs { kn: v[0], kt: v[1], gamman: v[2], gammat: v[3], xmu: v[4], dampflag, limit_damping }));
        }
        let count = d.len(16 + 40 + 3)?;
        let mut set = Vec::with_capacity(count);
        for _ in 0..count {
            let i = d.u64()? as usize;
            let j = d.u64()? as usize;
            if i == 0 || j < i || j > ntypes {
                return Err(d.corrupt(format!("pair coefficients for types {} {}", i, j)));
            }
            let c = if d.version >= 3 {
                decode_model(d)?
            } else {
                let v = [d.f64()?, d.f64()?, d.f64()?, d.f64()?, d.f64()?];
                let damping = d.u8()?;
                let damping = damping_of_code(damping).ok_or_else(|| d.corrupt(format!("damping code {}", damping)))?;
                let tangential = d.u8()?;
                let tangential = tangential_of_code(tangential).ok_or_else(|| d.corrupt(format!("tangential code {}", tangential)))?;
                let limit_damping = d.bool()?;
                ContactModel::hooke(v[0], v[1], damping, tangential, v[2], v[3], v[4], limit_damping)
            };
            p.set(i, j, c);
            set.push((i, j));
        }
        if d.version >= 6 {
            p.cutoff_global = d.f64()?;
            for (i, j) in set {
                let cut = d.f64()?;
                p.set_cutoff(i, j, cut);
            }
        }
        sys.pair = Some(p);
    }
    d.tag(b"NEIG")?;
    let settings = decode_settings(d)?;
    let nb = &mut sys.neighbor;
    nb.cutneighmax = d.f64()?;
    nb.ago = d.u64()?;
    nb.nbuilds = d.u64()?;
    nb.ndanger = d.u64()?;
    nb.pair_active = d.bool()?;
    let nh = d.len(24)?;
    let mut xhold = Vec::with_capacity(nh);
    for _ in 0..nh {
        xhold.push(read_vec3(d)?);
    }
    let hlo = read_vec3(d)?;
    let hhi = read_vec3(d)?;
    nb.restore_hold(xhold, hlo, hhi);
    let ns = d.len(8)?;
    let mut list = PairList::default();
    for _ in 0..ns {
        list.start.push(d.u64()? as usize);
    }
    let np = d.len(4 + 1 + 1 + 24)?;
    for _ in 0..np {
        list.j.push(d.u32()?);
        list.shift.push(d.u8()?);
        let touch = d.bool()?;
        let h = d.f64_3()?;
        list.touch.push(touch);
        // A pair not touching holds zero history (the contact law reads the slot without testing the flag);
        // this writer stores zero there, and a file from elsewhere is held to it too.
        list.history.push(if touch { h } else { [0.0; 3] });
    }
    for s in list.shifts.iter_mut() {
        *s = read_vec3(d)?;
    }
    // Version 1 lists were all built as with `newton off`.
    list.newton = d.version >= 2 && d.bool()?;
    if d.version >= 3 {
        let nx = d.len(8 * EXTRA_MAX)?;
        if nx != 0 && nx != list.j.len() {
            return Err(d.corrupt(format!("{} extra history entries for {} pairs", nx, list.j.len())));
        }
        for p in 0..nx {
            let mut x = [0.0; EXTRA_MAX];
            for v in x.iter_mut() {
                *v = d.f64()?;
            }
            list.extra.push(if list.touch[p] { x } else { [0.0; EXTRA_MAX] });
        }
    }
    check_list(d, &list, n)?;
    if !list.start.is_empty() {
        // `check_list` has checked rows and partners; the force loop relies on the recorded count.
        list.seal(n);
    }
    nb.list = list;
    // Version 1 kept the sum, tallied at every step: as the xx component (with yy = zz = 0) it gives the same
    // pressure bits.
    use crate::engine::contact::granular::Virial;
    (sys.virial, sys.virial_step) = if d.version >= 2 {
        // Version 5 keeps the whole tensor; before, the diagonal (a resumed run then shows zero shear terms
        // until its next tally).
        let (xx, yy, zz) = (d.f64()?, d.f64()?, d.f64()?);
        let off = if d.version >= 5 { [d.f64()?, d.f64()?, d.f64()?] } else { [0.0; 3] };
        let v = Virial([xx, yy, zz, off[0], off[1], off[2]]);
        let tallied = d.bool()?;
        let at = d.i64()?;
        (v, tallied.then_some(at))
    } else {
        (Virial([d.f64()?, 0.0, 0.0, 0.0, 0.0, 0.0]), Some(sys.step))
    };
    d.tag(b"SORT")?;
    sys.sort.every = d.i64()?;
    sys.sort.user_binsize = d.f64()?;
    sys.sort.nextsort = d.i64()?;
    Ok((sys, RunState { settings }))
}

/// A stored list must index atoms that exist, or the first force loop would read out of bounds.
fn check_list(d: &Decoder, l: &PairList, natoms: usize) -> Result<(), RestartError> {
    if l.start.is_empty() && l.j.is_empty() {
        return Ok(());
    }
    let ok_rows = l.start.len() == natoms + 1 && l.start[0] == 0 && l.start.windows(2).all(|w| w[0] <= w[1]) && l.start[natoms] == l.j.len();
    let ok_pairs = l.j.iter().all(|&j| (j as usize) < natoms) && l.shift.iter().all(|&s| s < 27);
    // A newton-off list holds an in-box pair in the lower index's row (the parallel pass relies on it).
    let ok_rows = ok_rows && (l.newton || (0..natoms).all(|i| (l.start[i]..l.start[i + 1]).all(|p| l.shift[p] != crate::engine::neighbor::NO_SHIFT || l.j[p] as usize > i)));
    if ok_rows && ok_pairs {
        Ok(())
    } else {
        Err(d.corrupt("the neighbor list does not match the atoms"))
    }
}

/// The state of every fix that keeps one, in definition order.
pub fn fix_states(sys: &System) -> Vec<FixState> {
    let mut out = Vec::new();
    for f in &sys.fixes {
        let origin = |o: &MoveOrigin| FixData::Move { entries: o.entries(), time_origin: o.time_origin };
        let data = match &f.kind {
            FixKind::MoveVariable(m) => origin(&m.origin),
            FixKind::MoveLinear(m) => origin(&m.origin),
            FixKind::MoveWiggle(m) => origin(&m.origin),
            FixKind::MoveRotate(m) => origin(&m.origin),
            FixKind::WallGranRegion(w) if w.law.keeps_history() => {
                let (tmax, nc, walls, h) = w.history_state();
                FixData::WallSlots { tmax, ncontact: nc.to_vec(), walls: walls.to_vec(), history: h.to_vec() }
            }
            // A flat or cylindrical wall: one history per atom (LAMMPS's `history_one`), kept as a one-face contact.
            FixKind::WallGran(w) if w.keeps_history() => {
                let h = w.history();
                FixData::Wall { ncontact: h.iter().map(|x| x.iter().any(|&v| v != 0.0) as usize).collect(), walls: vec![[0; 3]; h.len()], history: h.iter().map(|x| [[x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]]).collect() }
            }
            FixKind::NphSphere(n) => FixData::Barostat(n.restart_state()),
            _ => continue,
        };
        out.push(FixState { id: f.id.clone(), style: f.kind.style().to_string(), data });
    }
    out
}

pub fn encode_fixes(states: &[FixState], e: &mut Encoder) {
    e.tag(b"FIXS");
    e.len(states.len());
    for s in states {
        e.str(&s.id);
        e.str(&s.style);
        match &s.data {
            FixData::Move { entries, time_origin } => {
                e.u8(0);
                e.i64(*time_origin);
                e.len(entries.len());
                for (t, x) in entries {
                    e.i64(*t);
                    vec3(e, x);
                }
            }
            FixData::Wall { ncontact, walls, history } => {
                e.u8(1);
                e.len(ncontact.len());
                for i in 0..ncontact.len() {
                    e.u64(ncontact[i] as u64);
                    for w in walls[i] {
                        e.u64(w as u64);
                    }
                    for h in &history[i] {
                        e.f64s(h);
                    }
                }
            }
            FixData::WallSlots { tmax, ncontact, walls, history } => {
                e.u8(2);
                e.u64(*tmax as u64);
                e.len(ncontact.len());
                for (i, &c) in ncontact.iter().enumerate() {
                    e.u64(c as u64);
                    for s in i * tmax..(i + 1) * tmax {
                        e.u64(walls[s] as u64);
                        e.f64s(&history[s]);
                    }
                }
            }
            FixData::Barostat(b) => {
                e.u8(3);
                e.f64s(&b.omega);
                e.f64s(&b.omega_dot);
                e.f64s(&[b.vol0, b.t0]);
                e.len(b.etap.len());
                e.f64s(&b.etap);
                e.f64s(&b.etap_dot);
                match &b.h0_inv {
                    Some(h) => {
                        e.u8(1);
                        e.f64s(h);
                    }
                    None => e.u8(0),
                }
            }
        }
    }
}

pub fn decode_fixes(d: &mut Decoder, natoms: usize) -> Result<Vec<FixState>, RestartError> {
    d.tag(b"FIXS")?;
    let n = d.len(17)?;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let id = d.str()?;
        let style = d.str()?;
        let data = match d.u8()? {
            0 => {
                let time_origin = d.i64()?;
                let m = d.len(32)?;
                let mut entries = Vec::with_capacity(m);
                for _ in 0..m {
                    entries.push((d.i64()?, read_vec3(d)?));
                }
                FixData::Move { entries, time_origin }
            }
            1 => {
                let m = d.len(32 + 72)?;
                if m != natoms {
                    return Err(d.corrupt(format!("fix {} keeps history for {} atoms, the file has {}", id, m, natoms)));
                }
                let (mut nc, mut walls, mut hist) = (Vec::with_capacity(m), Vec::with_capacity(m), Vec::with_capacity(m));
                for _ in 0..m {
                    let c = d.u64()? as usize;
                    if c > 3 {
                        return Err(d.corrupt(format!("fix {}: {} wall contacts for one atom", id, c)));
                    }
                    nc.push(c);
                    walls.push([d.u64()? as usize, d.u64()? as usize, d.u64()? as usize]);
                    hist.push([d.f64_3()?, d.f64_3()?, d.f64_3()?]);
                }
                FixData::Wall { ncontact: nc, walls, history: hist }
            }
            2 => {
                let tmax = d.u64()? as usize;
                if !(1..=crate::engine::fixes::wall_gran_region::TMAX_MAX).contains(&tmax) {
                    return Err(d.corrupt(format!("fix {}: {} wall slots per atom", id, tmax)));
                }
                let m = d.len(8 + tmax * 80)?;
                if m != natoms {
                    return Err(d.corrupt(format!("fix {} keeps history for {} atoms, the file has {}", id, m, natoms)));
                }
                let (mut nc, mut walls, mut hist) = (Vec::with_capacity(m), Vec::with_capacity(m * tmax), Vec::with_capacity(m * tmax));
                for _ in 0..m {
                    let c = d.u64()? as usize;
                    if c > tmax {
                        return Err(d.corrupt(format!("fix {}: {} wall contacts for one atom", id, c)));
                    }
                    nc.push(c);
                    for _ in 0..tmax {
                        walls.push(d.u64()? as usize);
                        let mut h = [0.0; 9];
                        for v in h.iter_mut() {
                            *v = d.f64()?;
                        }
                        hist.push(h);
                    }
                }
                FixData::WallSlots { tmax, ncontact: nc, walls, history: hist }
            }
            3 => {
                let mut six = || -> Result<[f64; 6], RestartError> {
                    let (a, b) = (d.f64_3()?, d.f64_3()?);
                    Ok([a[0], a[1], a[2], b[0], b[1], b[2]])
                };
                let (omega, omega_dot) = (six()?, six()?);
                let (vol0, t0) = (d.f64()?, d.f64()?);
                let m = d.len(16)?;
                let mut chain = |m: usize| (0..m).map(|_| d.f64()).collect::<Result<Vec<f64>, RestartError>>();
                let (etap, etap_dot) = (chain(m)?, chain(m)?);
                let h0_inv = match d.u8()? {
                    0 => None,
                    1 => {
                        let (a, b) = (d.f64_3()?, d.f64_3()?);
                        Some([a[0], a[1], a[2], b[0], b[1], b[2]])
                    }
                    c => return Err(d.corrupt(format!("fix {}: reference cell flag {}", id, c))),
                };
                FixData::Barostat(BarostatState { omega, omega_dot, vol0, t0, etap, etap_dot, h0_inv })
            }
            b => return Err(d.corrupt(format!("fix state code {}", b))),
        };
        out.push(FixState { id, style, data });
    }
    Ok(out)
}

/// Gives a newly defined fix the state a restart file kept for its ID and style. Returns false
/// when the state does not fit the fix (another model, other atoms), which the caller reports.
pub fn apply_fix_state(kind: &mut FixKind, data: &FixData, natoms: usize) -> bool {
    match (kind, data) {
        (FixKind::MoveVariable(m), FixData::Move { entries, time_origin }) => m.origin = MoveOrigin::from_entries(entries.clone(), *time_origin),
        (FixKind::MoveLinear(m), FixData::Move { entries, time_origin }) => m.origin = MoveOrigin::from_entries(entries.clone(), *time_origin),
        (FixKind::MoveWiggle(m), FixData::Move { entries, time_origin }) => m.origin = MoveOrigin::from_entries(entries.clone(), *time_origin),
        (FixKind::MoveRotate(m), FixData::Move { entries, time_origin }) => m.origin = MoveOrigin::from_entries(entries.clone(), *time_origin),
        (FixKind::WallGranRegion(w), FixData::WallSlots { tmax, ncontact, walls, history }) if ncontact.len() == natoms && w.law.keeps_history() => {
            return w.restore_history(*tmax, ncontact.clone(), walls.clone(), history.clone());
        }
        // A file of versions 1-3: three slots of a tangential history, of which the region uses its `tmax`.
        (FixKind::WallGranRegion(w), FixData::Wall { ncontact, walls, history }) if ncontact.len() == natoms && w.law.keeps_history() => {
            let tmax = w.history_state().0;
            if tmax > 3 {
                return false;
            }
            let slots = walls.iter().flat_map(|ws| ws[..tmax].iter().copied()).collect();
            let hist = history.iter().flat_map(|hs| hs[..tmax].iter().map(|h| [0.0, h[0], h[1], h[2], 0.0, 0.0, 0.0, 0.0, 0.0])).collect();
            return w.restore_history(tmax, ncontact.clone(), slots, hist);
        }
        (FixKind::WallGran(w), FixData::Wall { ncontact, history, .. }) if ncontact.len() == natoms && w.keeps_history() => {
            w.restore_history(history.iter().map(|x| [x[0][0], x[0][1], x[0][2], x[1][0], x[1][1], x[1][2], x[2][0], x[2][1], x[2][2]]).collect())
        }
        (FixKind::NphSphere(n), FixData::Barostat(b)) => n.restore(b),
        _ => return false,
    }
    true
}

impl System {
    /// The setup of the first run after reading a restart written in the middle of a run: the
    /// list, forces, torques and rebuild check are the file's, so the run goes on exactly where the
    /// one that wrote it stopped (a normal `setup` would wrap atoms, rebuild and recompute forces
    /// with full-step velocities, which changes the bits).
    pub fn setup_resume(&mut self) -> Result<Vec<MixedPair>, EngineError> {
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
        if self.fixes.iter().any(|f| matches!(f.kind, FixKind::NveSphere(_))) && self.atoms.radius.iter().any(|&r| r <= 0.0) {
            return Err(EngineError::NotExtended);
        }
        self.check_pour()?;
        self.setup_multi()?;
        // Modify::setup_pre_exchange is part of every run's setup, a resumed one too: a fix pour defined again
        // after read_restart inserts at the run's first step, as in LAMMPS.
        let step = self.step;
        for f in &mut self.fixes {
            match &mut f.kind {
                FixKind::Pour(p) => p.setup_pre_exchange(step),
                FixKind::Balance(b) => b.setup_pre_exchange(step),
                _ => {}
            }
        }
        self.layout_changed();
        self.count_temp_dof();
        // FixNH::setup at every run's setup: on the file's state (cell variables, chain, virial, velocities)
        // it derives the masses and the chain's accelerations the stopped run had, so the run goes on unchanged.
        self.setup_barostats()?;
        Ok(mixed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(tags: &[i64], step: i64) -> System {
        let mut atoms = Atoms::default();
        for (k, &t) in tags.iter().enumerate() {
            atoms.push(t, 1, Vec3::new(0.5 + k as f64, 0.5, 0.5), 0.25, 1.0, [0; 3]);
        }
        let domain = Domain::new([[Side::Periodic; 2]; 3], Vec3::zeros(), Vec3::new(4.0, 4.0, 4.0));
        let mut sys = System::new(Units::SI, atoms, domain, 1);
        sys.step = step;
        sys.atimestep = step.max(0);
        sys.dt = 1e-4;
        sys
    }

    fn decoded(sys: &System) -> Result<(), RestartError> {
        let mut e = Encoder::default();
        encode_system(sys, &mut e);
        decode_system(&mut Decoder::new("r", &e.buf)).map(|_| ())
    }

    /// What a valid checksum does not prove: ids twice, ids beyond LAMMPS's range, a negative step.
    #[test]
    fn a_well_framed_payload_of_nonsense_is_refused() {
        decoded(&system(&[1, 2, 3], 500)).unwrap();
        let msg = |r: Result<(), RestartError>| r.unwrap_err().to_string();
        assert!(msg(decoded(&system(&[1, 2, 2], 500))).contains("atom id 2 appears twice"));
        assert!(msg(decoded(&system(&[1, 1 << 62], 500))).contains("atom id 4611686018427387904 is not in 1..2147483647"));
        assert!(msg(decoded(&system(&[0, 1], 500))).contains("atom id 0 is not in"));
        assert!(msg(decoded(&system(&[1, 2], i64::MIN))).contains("a step is never negative"));
    }
}
