//! The arguments of `compute chunk/atom` (`ComputeChunkAtom`'s constructor), `compute msd` (`ComputeMSD`'s)
//! and `fix ave/chunk` (`FixAveChunk`'s), with their errors in LAMMPS's words.

use crate::engine::compute::chunk::{Axis, Bound, ChunkAtom, ChunkBy, ChunkSpec, Discard, Origin, Scale, When};
use crate::engine::compute::com_chunk::ComChunk;
use crate::engine::compute::msd::Msd;
use crate::engine::compute::ComputeKind;
use crate::interpreter::ave_keywords::{AveFix, AveKeywords};
use crate::engine::fixes::ave_chunk::{Ave, AveChunkSpec, AveChunkState, ChunkValue, Norm};
use crate::interpreter::args::Args;
use crate::interpreter::chunks::AveChunk;
use crate::interpreter::compute_eval::{peratom_problem, PeratomProblem};
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

fn axis_of(w: &str) -> Option<usize> {
    match w {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    }
}

/// `readdim`: `dim origin delta` at word `k`.
fn read_dim(it: &Interpreter, a: &Args, k: usize) -> Result<Axis, DeckError> {
    let illegal = || DeckError::illegal("Illegal compute chunk/atom command");
    if !a.has(k + 2) {
        return Err(illegal().at_word(a.len() - 1));
    }
    let dim = axis_of(a.word(k)).ok_or_else(|| illegal().at_word(k))?;
    if dim == 2 && it.dimension == 2 {
        return Err(DeckError::illegal("Cannot use compute chunk/atom bin z for 2d model").at_word(k));
    }
    let origin = match a.word(k + 1) {
        "lower" => Origin::Lower,
        "center" => Origin::Center,
        "upper" => Origin::Upper,
        _ => Origin::Coord(a.num(k + 1)?),
    };
    Ok(Axis { dim, origin, delta: a.num(k + 2)? })
}

pub fn chunk_atom(it: &Interpreter, a: &Args, groupbit: u32, ntypes: usize) -> Result<ComputeKind, DeckError> {
    let illegal = |k: usize| DeckError::illegal("Illegal compute chunk/atom command").at_word(k.min(a.len() - 1));
    a.require(5)?;
    let mut k;
    let by = match a.word(4) {
        "bin/1d" => {
            k = 8;
            ChunkBy::Bins(vec![read_dim(it, a, 5)?])
        }
        "bin/2d" => {
            k = 11;
            ChunkBy::Bins(vec![read_dim(it, a, 5)?, read_dim(it, a, 8)?])
        }
        "bin/3d" => {
            k = 14;
            ChunkBy::Bins(vec![read_dim(it, a, 5)?, read_dim(it, a, 8)?, read_dim(it, a, 11)?])
        }
        "bin/sphere" => {
            if !a.has(10) {
                return Err(illegal(a.len()));
            }
            k = 11;
            let origin = [a.num(5)?, a.num(6)?, a.num(7)?];
            ChunkBy::Sphere { origin, rmin: a.num(8)?, rmax: a.num(9)?, n: a.int(10)?.max(0) as usize }
        }
        "bin/cylinder" => {
            let axis = read_dim(it, a, 5)?;
            if !a.has(12) {
                return Err(illegal(a.len()));
            }
            let (c1, c2) = crate::engine::compute::chunk::cyl_dims(axis.dim);
            let mut centre = [0.0; 3];
            centre[c1] = a.num(8)?;
            centre[c2] = a.num(9)?;
            k = 13;
            ChunkBy::Cylinder { axis, centre, rmin: a.num(10)?, rmax: a.num(11)?, n: a.int(12)?.max(0) as usize }
        }
        "type" => {
            k = 5;
            ChunkBy::Type
        }
        // sablier's atoms have no molecule IDs (atom_style sphere), so LAMMPS's own error applies.
        "molecule" => return Err(DeckError::illegal("Compute chunk/atom molecule for non-molecular system").at_word(4)),
        w if w.starts_with("c_") || w.starts_with("v_") => {
            k = 5;
            ChunkBy::Values(w.to_string())
        }
        w if w.starts_with("f_") => return Err(DeckError::unsupported("compute chunk/atom of a fix's per-atom values").at_word(4)),
        _ => return Err(illegal(4)),
    };
    let mut spec = ChunkSpec {
        by,
        groupbit,
        ntypes,
        region: None,
        nchunk_set: None,
        nchunk: When::Every,
        limit: 0,
        limit_exact: false,
        limit_first: false,
        ids: When::Every,
        compress: false,
        discard: Discard::Mixed,
        bound_lo: [Bound::Box; 3],
        bound_hi: [Bound::Box; 3],
        scale: Scale::Lattice,
        pbc: false,
    };
    let mut discard_set = false;
    while k < a.len() {
        let two = |k: usize| if a.has(k + 1) { Ok(a.word(k + 1)) } else { Err(illegal(k)) };
        match a.word(k) {
            "region" => {
                let id = two(k)?;
                if !it.regions.iter().any(|r| r.id == id) {
                    return Err(DeckError::illegal("Region ID for compute chunk/atom does not exist").at_word(k + 1));
                }
                spec.region = Some(id.to_string());
                k += 2;
            }
            "nchunk" => {
                spec.nchunk_set = Some(match two(k)? {
                    "once" => When::Once,
                    "every" => When::Every,
                    _ => return Err(illegal(k + 1)),
                });
                k += 2;
            }
            "limit" => {
                two(k)?;
                let n = a.int(k + 1)?;
                if n < 0 {
                    return Err(illegal(k + 1));
                }
                spec.limit = n as usize;
                if n > 0 && !spec.compress {
                    spec.limit_first = true;
                }
                k += 2;
                if n > 0 {
                    match a.has(k).then(|| a.word(k)) {
                        Some("max") => spec.limit_exact = false,
                        Some("exact") => spec.limit_exact = true,
                        _ => return Err(illegal(k)),
                    }
                    k += 1;
                }
            }
            "ids" => {
                spec.ids = match two(k)? {
                    "once" => When::Once,
                    "nfreq" => When::Nfreq,
                    "every" => When::Every,
                    _ => return Err(illegal(k + 1)),
                };
                k += 2;
            }
            "compress" => {
                two(k)?;
                spec.compress = a.yes_no(k + 1)?;
                k += 2;
            }
            "discard" => {
                spec.discard = match two(k)? {
                    "mixed" => Discard::Mixed,
                    "no" => Discard::No,
                    "yes" => Discard::Yes,
                    _ => return Err(illegal(k + 1)),
                };
                discard_set = true;
                k += 2;
            }
            "bound" => {
                if !a.has(k + 3) {
                    return Err(illegal(k));
                }
                let d = axis_of(a.word(k + 1)).ok_or_else(|| illegal(k + 1))?;
                spec.bound_lo[d] = if a.word(k + 2) == "lower" { Bound::Box } else { Bound::Coord(a.num(k + 2)?) };
                spec.bound_hi[d] = if a.word(k + 3) == "upper" { Bound::Box } else { Bound::Coord(a.num(k + 3)?) };
                k += 4;
            }
            "units" => {
                spec.scale = match two(k)? {
                    "box" => Scale::Box,
                    "lattice" => Scale::Lattice,
                    "reduced" => Scale::Reduced,
                    _ => return Err(illegal(k + 1)),
                };
                k += 2;
            }
            "pbc" => {
                two(k)?;
                spec.pbc = a.yes_no(k + 1)?;
                k += 2;
            }
            _ => return Err(illegal(k)),
        }
    }
    let binned = !matches!(spec.by, ChunkBy::Type | ChunkBy::Values(_));
    spec.nchunk = match spec.nchunk_set {
        Some(w) => w,
        None if spec.compress => When::Every,
        None if binned && spec.scale == Scale::Reduced => When::Once,
        None if binned => When::Every,
        None if spec.by == ChunkBy::Type => When::Once,
        None => When::Every,
    };
    if !discard_set {
        spec.discard = if binned { Discard::Mixed } else { Discard::Yes };
    }
    if !binned && spec.discard == Discard::Mixed {
        return Err(DeckError::illegal("Compute chunk/atom without bins cannot use discard mixed").at_word(4));
    }
    match &spec.by {
        ChunkBy::Bins(axes) => {
            let dims: Vec<usize> = axes.iter().map(|x| x.dim).collect();
            if axes.iter().any(|x| x.delta <= 0.0) || (1..dims.len()).any(|i| dims[..i].contains(&dims[i])) {
                return Err(illegal(4));
            }
        }
        ChunkBy::Sphere { origin, rmin, rmax, n } => {
            if it.dimension == 2 && origin[2] != 0.0 {
                return Err(DeckError::illegal("Compute chunk/atom sphere z origin must be 0.0 for 2d").at_word(7));
            }
            if *rmin < 0.0 || rmin >= rmax || *n < 1 {
                return Err(illegal(4));
            }
        }
        ChunkBy::Cylinder { axis, rmin, rmax, n, .. } => {
            if it.dimension == 2 && axis.dim != 2 {
                return Err(DeckError::illegal("Compute chunk/atom cylinder axis must be z for 2d").at_word(5));
            }
            if *rmin < 0.0 || rmin >= rmax || *n < 1 {
                return Err(illegal(4));
            }
        }
        ChunkBy::Values(w) => check_source(it, w, "compute chunk/atom", 4)?,
        ChunkBy::Type => {}
    }
    let triclinic = it.sys.as_ref().is_some_and(|s| s.domain.triclinic);
    if binned && triclinic && spec.scale != Scale::Reduced {
        return Err(DeckError::illegal("Compute chunk/atom for triclinic boxes requires units reduced").at_word(4));
    }
    // `units lattice` scales lengths by the lattice spacings now, as the constructor does.
    let sc = if spec.scale == Scale::Lattice { it.lattice.spacing } else { [1.0; 3] };
    match &mut spec.by {
        ChunkBy::Bins(axes) => {
            for ax in axes.iter_mut() {
                scale_axis(ax, sc[ax.dim], &mut spec.bound_lo, &mut spec.bound_hi);
            }
        }
        ChunkBy::Cylinder { axis, .. } => {
            // Only the axis: LAMMPS 29Sep2021 tests bin/cylinder with the 1d bins first, in an if-else chain, so
            // its branch scaling the centre and radii never runs; they stay in box units.
            scale_axis(axis, sc[axis.dim], &mut spec.bound_lo, &mut spec.bound_hi);
        }
        ChunkBy::Sphere { origin, rmin, rmax, .. } => {
            for d in 0..3 {
                origin[d] *= sc[d];
            }
            *rmin *= sc[0];
            *rmax *= sc[0];
        }
        _ => {}
    }
    Ok(ComputeKind::ChunkAtom(ChunkAtom::new(spec)))
}

/// Whether a compute chunk/atom is a bin/cylinder in lattice units with a lattice spacing other than 1, whose
/// centre and radii LAMMPS leaves unscaled (a deck probably meant them scaled).
pub fn unscaled_cylinder(it: &Interpreter, kind: &ComputeKind) -> bool {
    match kind {
        ComputeKind::ChunkAtom(ch) => matches!(ch.spec.by, ChunkBy::Cylinder { .. }) && ch.spec.scale == Scale::Lattice && it.lattice.spacing != [1.0; 3],
        _ => false,
    }
}

/// Scales a binned axis and its `bound` coordinates by `s` (the lattice spacing along it).
fn scale_axis(ax: &mut Axis, s: f64, lo: &mut [Bound; 3], hi: &mut [Bound; 3]) {
    ax.delta *= s;
    if let Origin::Coord(c) = &mut ax.origin {
        *c *= s;
    }
    for b in [&mut lo[ax.dim], &mut hi[ax.dim]] {
        if let Bound::Coord(c) = b {
            *c *= s;
        }
    }
}

/// A `c_ID`, `c_ID[N]` or `v_name` input: it must exist and give per-atom values of the right shape.
fn check_source(it: &Interpreter, w: &str, what: &str, k: usize) -> Result<(), DeckError> {
    if let Some(name) = w.strip_prefix("v_") {
        return match it.vars.get(name) {
            None => Err(DeckError::illegal(format!("Variable name for {} does not exist", what)).at_word(k)),
            Some(v) if !matches!(v, crate::interpreter::variables::VarStyle::Atom { .. } | crate::interpreter::variables::VarStyle::AtomFile { .. }) => Err(DeckError::illegal(format!("{} variable is not atom-style variable", capital(what))).at_word(k)),
            _ => Ok(()),
        };
    }
    let Some(crate::interpreter::compute_eval::AtomSource::Compute { id, col }) = crate::interpreter::compute_eval::AtomSource::parse(w) else {
        return Err(DeckError::illegal(format!("Illegal {} command", what)).at_word(k));
    };
    let msg = match peratom_problem(&it.computes, &id, col) {
        None => return Ok(()),
        Some(PeratomProblem::Missing) => format!("Compute ID for {} does not exist", what),
        Some(PeratomProblem::NotPeratom) => format!("{} compute does not calculate per-atom values", capital(what)),
        Some(PeratomProblem::NotVector) => format!("{} compute does not calculate a per-atom vector", capital(what)),
        Some(PeratomProblem::NotArray) => format!("{} compute does not calculate a per-atom array", capital(what)),
        Some(PeratomProblem::OutOfRange) => format!("{} compute vector is accessed out-of-range", capital(what)),
    };
    Err(DeckError::illegal(msg).at_word(k))
}

/// `f_ID` / `f_ID[N]` as a fix ave/chunk value: `FixAveChunk`'s constructor checks, and its `init`'s check of
/// the fix's period against `nevery` (made here, where the fix already exists; LAMMPS makes it at the run).
fn check_fix_source(it: &Interpreter, w: &str, nevery: i64, k: usize) -> Result<(), DeckError> {
    let Some(crate::interpreter::compute_eval::AtomSource::Fix { id, col }) = crate::interpreter::compute_eval::AtomSource::parse(w) else {
        return Err(DeckError::illegal("Illegal fix ave/chunk command").at_word(k));
    };
    let Some((_, o)) = crate::interpreter::output_fixes::find(&it.output_fixes, &id) else {
        return Err(DeckError::illegal("Fix ID for fix ave/chunk does not exist").at_word(k));
    };
    let msg = match (o.peratom, col) {
        (None, _) => Some("Fix ave/chunk fix does not calculate per-atom values"),
        (Some(n), None) if n > 0 => Some("Fix ave/chunk fix does not calculate a per-atom vector"),
        (Some(0), Some(_)) => Some("Fix ave/chunk fix does not calculate a per-atom array"),
        (Some(n), Some(c)) if c == 0 || c > n => Some("Fix ave/chunk fix vector is accessed out-of-range"),
        _ if o.peratom_freq > 0 && nevery > 0 && nevery % o.peratom_freq != 0 => Some("Fix for fix ave/chunk not computed at compatible time"),
        _ => None,
    };
    match msg {
        Some(m) => Err(DeckError::illegal(m).at_word(k)),
        None => Ok(()),
    }
}

fn capital(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_uppercase().collect::<String>() + c.as_str()).unwrap_or_default()
}

/// `compute ID group com/chunk chunkID`: the chunk compute must exist and be a chunk/atom (checked by the
/// constructor's `init`).
pub fn com_chunk(it: &Interpreter, a: &Args) -> Result<ComputeKind, DeckError> {
    if a.len() != 5 {
        return Err(DeckError::illegal("Illegal compute com/chunk command").at_word(a.len().min(5) - 1));
    }
    match it.computes.iter().find(|c| c.id == a.word(4)) {
        None => Err(DeckError::illegal("Chunk/atom compute does not exist for compute com/chunk").at_word(4)),
        Some(c) if !matches!(c.kind, ComputeKind::ChunkAtom(_)) => Err(DeckError::illegal("Compute com/chunk does not use chunk/atom compute").at_word(4)),
        Some(_) => Ok(ComputeKind::ComChunk(ComChunk::new(a.word(4).to_string()))),
    }
}

pub fn msd(it: &Interpreter, a: &Args, groupbit: u32) -> Result<ComputeKind, DeckError> {
    let (mut com, mut average) = (false, false);
    let mut k = 4;
    while k < a.len() {
        if !a.has(k + 1) {
            return Err(DeckError::illegal("Illegal compute msd command").at_word(k));
        }
        match a.word(k) {
            "com" => com = a.yes_no(k + 1)?,
            "average" => average = a.yes_no(k + 1)?,
            _ => return Err(DeckError::illegal("Illegal compute msd command").at_word(k)),
        }
        k += 2;
    }
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    Ok(ComputeKind::Msd(Msd::new(&sys.atoms, &sys.domain, groupbit, com, average)))
}

/// `fix ID group ave/chunk Nevery Nrepeat Nfreq chunkID values ... keywords ...`.
pub fn ave_chunk(it: &mut Interpreter, a: &Args, id: String, group: String, groupbit: u32) -> Result<AveChunk, DeckError> {
    let illegal = |k: usize| DeckError::illegal("Illegal fix ave/chunk command").at_word(k.min(a.len() - 1));
    if a.len() < 8 {
        return Err(illegal(a.len()));
    }
    let (nevery, nrepeat, nfreq) = (a.int(4)?, a.int(5)?, a.int(6)?);
    let chunk = a.word(7).to_string();
    // `utils::expand_args` in mode 1 over all the words after the chunk ID, keywords included, as LAMMPS does;
    // each word after expansion keeps pointing at the word it came from.
    let (expanded, origin): (Vec<String>, Vec<usize>) = crate::interpreter::wildcards::expand_words(it, a, 8, a.len(), crate::interpreter::wildcards::Mode::Vector)?.into_iter().unzip();
    let mut values = Vec::new();
    let mut names = Vec::new();
    let mut i = 0;
    while i < expanded.len() {
        let w = expanded[i].as_str();
        let v = match w {
            "vx" | "vy" | "vz" => ChunkValue::V(axis_of(&w[1..]).unwrap_or(0)),
            "fx" | "fy" | "fz" => ChunkValue::F(axis_of(&w[1..]).unwrap_or(0)),
            "density/number" => ChunkValue::DensityNumber,
            "density/mass" => ChunkValue::DensityMass,
            "mass" => ChunkValue::Mass,
            "temp" => ChunkValue::Temp,
            _ if w.starts_with("c_") || w.starts_with("v_") => {
                check_source(it, w, "fix ave/chunk", origin[i])?;
                ChunkValue::PerAtom(w.to_string())
            }
            _ if w.starts_with("f_") => {
                check_fix_source(it, w, nevery, origin[i])?;
                ChunkValue::PerAtom(w.to_string())
            }
            _ => break,
        };
        values.push(v);
        names.push(w.to_string());
        i += 1;
    }
    if values.is_empty() {
        return Err(DeckError::illegal("No values in fix ave/chunk command").at_word(8.min(a.len() - 1)));
    }
    let mut spec = AveChunkSpec { nevery, nrepeat, nfreq, chunk, values, norm: Norm::All, ave: Ave::One, adof: it.dimension as f64, cdof: 0.0, bias: None };
    let mut kw = AveKeywords::default();
    let mut sphere_bias = None;
    while i < expanded.len() {
        let k = origin[i];
        // The keywords follow the values, which alone are wildcard-expanded: word i is word k of the command.
        if let Some(n) = kw.parse(AveFix::Chunk, a, k)? {
            i += n;
            continue;
        }
        let next = |n: usize| if i + n < expanded.len() { Ok(expanded[i + n].clone()) } else { Err(illegal(k)) };
        match expanded[i].as_str() {
            "norm" => {
                spec.norm = match next(1)?.as_str() {
                    "all" => Norm::All,
                    "sample" => Norm::Sample,
                    "none" => Norm::None,
                    _ => return Err(illegal(k + 1)),
                };
                i += 2;
            }
            "bias" => {
                let id = next(1)?;
                // The constructor's checks: a temperature with a velocity bias (temp/region, or temp/sphere with one).
                let c = it.computes.iter().find(|c| c.id == id).ok_or_else(|| DeckError::illegal("Could not find compute ID for temperature bias").at_word(k + 1))?;
                let t = c.temperature().ok_or_else(|| DeckError::illegal("Bias compute does not calculate temperature").at_word(k + 1))?;
                let biased = t.is_bias() || matches!(&t.style, crate::engine::compute::TempStyle::Sphere { bias: Some(_), .. });
                if !biased {
                    return Err(DeckError::illegal("Bias compute does not calculate a velocity bias").at_word(k + 1));
                }
                if !t.is_bias() {
                    sphere_bias = Some(k + 1);
                }
                spec.bias = Some(id);
                i += 2;
            }
            "adof" => {
                spec.adof = a.num(k + 1)?;
                i += 2;
            }
            "cdof" => {
                spec.cdof = a.num(k + 1)?;
                i += 2;
            }
            _ => return Err(illegal(k)),
        }
    }
    let AveKeywords { ave, file, overwrite, format, titles, .. } = kw;
    spec.ave = ave;
    let file = file.map(|(f, _)| std::path::PathBuf::from(f));
    if nevery <= 0 || nrepeat <= 0 || nfreq <= 0 || nfreq % nevery != 0 || nrepeat * nevery > nfreq {
        return Err(illegal(4));
    }
    if spec.ave != Ave::Running && overwrite {
        return Err(illegal(a.len() - 1));
    }
    let Some(c) = it.computes.iter().find(|c| c.id == spec.chunk) else {
        return Err(DeckError::illegal("Chunk/atom compute does not exist for fix ave/chunk").at_word(7));
    };
    let ComputeKind::ChunkAtom(ch) = &c.kind else {
        return Err(DeckError::illegal("Fix ave/chunk does not use chunk/atom compute").at_word(7));
    };
    let header = crate::outputs::ave_chunk::header(&id, &group, ch.spec.compress, ch.ncoord(), &names, &titles);
    // The file is created and its header written when the fix is defined, as LAMMPS's constructor does.
    if let Some(f) = &file {
        if !it.check_only() {
            std::fs::write(f, &header).map_err(|e| DeckError::illegal(format!("Cannot open fix ave/chunk file {}: {}", f.display(), crate::interpreter::error::io_reason(&e))).at_word(a.len() - 1))?;
        }
    }
    if let (Some(k), true) = (sphere_bias, spec.values.contains(&ChunkValue::Temp)) {
        it.warn_at(k, "Fix ave/chunk bias of a temp/sphere: LAMMPS 29Sep2021's temp/sphere removes no bias for fix ave/chunk, so temp sums the full velocities (give the temp/region itself as the bias)");
    }
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let state = AveChunkState::new(&spec, step);
    Ok(AveChunk { id, groupbit, spec, state, file, overwrite, format, header })
}
