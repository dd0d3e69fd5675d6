//! `compute ID group style ...`, `compute_modify` and `uncompute` (`src/compute.cpp`, `modify.cpp`, and each
//! style's constructor for its arguments and errors): the styles of `engine::compute`.

use crate::engine::compute::{AtomAttr, Compute, ComputeKind, Coord, CutStyle, PairLocal, PairProp, PairValue, Pressure, Property, PropertyLocal, Reduce, ReduceInput, ReduceMode, StressAtom, Temp, TempStyle};
use crate::interpreter::args::Args;
use crate::interpreter::compute_eval::{peratom_problem, PeratomProblem};
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

pub const COMPUTE_STYLES: &[&str] = &[
    "chunk/atom",
    "com/chunk",
    "contact/atom",
    "coord/atom",
    "erotate/sphere",
    "erotate/sphere/atom",
    "ke",
    "ke/atom",
    "msd",
    "pair/local",
    "pe/atom",
    "pressure",
    "property/atom",
    "property/local",
    "reduce",
    "reduce/region",
    "stress/atom",
    "temp",
    "temp/region",
    "temp/sphere",
];

/// The values of `compute pair/local` (`pN`: the pair style's N-th extra value of `single()`, 10 for the classic
/// granular styles, 12 for granular).
pub const PAIR_LOCAL_VALUES: &[&str] = &["dist", "eng", "force", "fx", "fy", "fz", "p1", "p2", "p3", "p4", "p5", "p6", "p7", "p8", "p9", "p10", "p11", "p12"];
/// The pair attributes of `compute property/local`.
pub const PROPERTY_LOCAL_ATTRIBUTES: &[&str] = &["patom1", "patom2", "ptype1", "ptype2", "natom1", "natom2", "ntype1", "ntype2"];

/// `compute_modify ID keyword value ...` (`Compute::modify_params`): `extra/dof N` (alias `extra`) and
/// `dynamic/dof yes|no` (alias `dynamic`). They change a temperature's degrees of freedom: thermo's `thermo_temp`
/// or a user temp, temp/sphere, temp/region. The other computes accept them and have no dof to change, as in
/// LAMMPS.
pub fn compute_modify(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    let id = a.word(1);
    let temp = id == "thermo_temp";
    // LAMMPS creates thermo_temp, thermo_press and thermo_pe with the box.
    let user = it.computes.iter().position(|c| c.id == id);
    let known = temp || id == "thermo_press" || id == "thermo_pe" || user.is_some();
    if !known || it.sys.is_none() {
        return Err(DeckError::illegal("Could not find compute_modify ID").at_word(1));
    }
    let mut i = 2;
    while i < a.len() {
        if !a.has(i + 1) {
            return Err(DeckError::illegal("Illegal compute_modify command").at_word(i));
        }
        let user_temp = user.and_then(|k| match &mut it.computes[k].kind {
            ComputeKind::Temp(t) => Some(t),
            _ => None,
        });
        match a.word(i) {
            "extra" | "extra/dof" => {
                let extra = a.num(i + 1)?;
                if let Some(t) = user_temp {
                    t.extra_dof = extra;
                } else if let (true, Some(sys)) = (temp, it.sys.as_mut()) {
                    sys.temp_dof.extra = extra;
                }
            }
            "dynamic" | "dynamic/dof" => {
                let dynamic = match a.word(i + 1) {
                    "yes" => true,
                    "no" => false,
                    _ => return Err(DeckError::illegal("Illegal compute_modify command").at_word(i + 1)),
                };
                if let Some(t) = user_temp {
                    t.dynamic = dynamic;
                } else if let (true, Some(sys)) = (temp, it.sys.as_mut()) {
                    sys.temp_dof.dynamic = dynamic;
                }
            }
            _ => return Err(DeckError::illegal("Illegal compute_modify command").at_word(i)),
        }
        i += 2;
    }
    Ok(())
}

pub fn compute(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(4)?;
    let Some(sys) = it.sys.as_ref() else {
        return Err(DeckError::illegal("Compute command before simulation box is defined").at_word(0));
    };
    let id = a.word(1).to_string();
    if it.computes.iter().any(|c| c.id == id) {
        return Err(DeckError::illegal(format!("Reuse of compute ID '{}'", id)).at_word(1));
    }
    let group = a.word(2).to_string();
    let groupbit = sys.group_bit(&group).ok_or_else(|| DeckError::illegal("Could not find compute group ID").at_word(2))?;
    let ntypes = sys.ntypes;
    let style = a.word(3);
    let illegal = |k: usize| DeckError::illegal(format!("Illegal compute {} command", style)).at_word(k);
    // The styles without arguments.
    let bare = |kind: ComputeKind| if a.len() == 4 { Ok(kind) } else { Err(illegal(4)) };
    // LAMMPS's temperature computes take the dimension when they are defined (`domain->dimension` in dof_compute).
    let dim = it.dimension;
    let kind = match style {
        "ke" => bare(ComputeKind::Ke)?,
        "erotate/sphere" => bare(ComputeKind::ErotateSphere)?,
        "ke/atom" => bare(ComputeKind::KeAtom)?,
        "erotate/sphere/atom" => bare(ComputeKind::ErotateSphereAtom)?,
        "contact/atom" => bare(ComputeKind::ContactAtom)?,
        "temp" => bare(ComputeKind::Temp(Temp::new(TempStyle::Plain, dim)))?,
        "pe/atom" => {
            for k in 4..a.len() {
                if !matches!(a.word(k), "pair" | "bond" | "angle" | "dihedral" | "improper" | "kspace" | "fix") {
                    return Err(illegal(k));
                }
            }
            ComputeKind::PeAtom
        }
        "temp/sphere" => {
            let (mut rotate, mut bias) = (false, None);
            let mut k = 4;
            while k < a.len() {
                if !a.has(k + 1) {
                    return Err(illegal(k));
                }
                match (a.word(k), a.word(k + 1)) {
                    ("bias", b) => bias = Some(b.to_string()),
                    ("dof", "rotate") => rotate = true,
                    ("dof", "all") => rotate = false,
                    _ => return Err(illegal(k)),
                }
                k += 2;
            }
            ComputeKind::Temp(Temp::new(TempStyle::Sphere { rotate, bias }, dim))
        }
        "temp/region" => {
            if a.len() != 5 {
                return Err(illegal(4.min(a.len() - 1)));
            }
            if !it.regions.iter().any(|r| r.id == a.word(4)) {
                return Err(DeckError::illegal("Region ID for compute temp/region does not exist").at_word(4));
            }
            ComputeKind::Temp(Temp::new(TempStyle::Region(a.word(4).to_string()), dim))
        }
        "property/atom" => {
            if a.len() < 5 {
                return Err(illegal(3));
            }
            let mut props = Vec::new();
            for k in 4..a.len() {
                let p = Property::from_name(a.word(k)).ok_or_else(|| {
                    let e = DeckError::unsupported(format!("compute property/atom attribute {}", a.word(k))).at_word(k);
                    e.with_help(format!("atom_style sphere stores {}", Property::NAMES.join(" ")))
                })?;
                props.push(p);
            }
            ComputeKind::PropertyAtom(props)
        }
        "coord/atom" => {
            a.require(5)?;
            if a.word(4) != "cutoff" {
                if a.word(4) == "orientorder" {
                    return Err(DeckError::unsupported("compute coord/atom orientorder").at_word(4));
                }
                return Err(DeckError::illegal("Invalid cstyle in compute coord/atom").at_word(4));
            }
            let cutoff = a.num(5)?;
            let mut k = 6;
            let mut group2bit = sys.group_bit("all").unwrap_or(1);
            if a.len() > 7 && a.word(6) == "group" {
                group2bit = sys.group_bit(a.word(7)).ok_or_else(|| DeckError::illegal("Compute coord/atom group2 ID does not exist").at_word(7))?;
                k = 8;
            }
            let mut ranges = Vec::new();
            for w in k..a.len() {
                let (lo, hi) = type_bounds(a.word(w), ntypes).ok_or_else(|| DeckError::illegal(format!("Numeric index {} is out of bounds (1-{})", a.word(w), ntypes)).at_word(w))?;
                if lo > hi {
                    return Err(illegal(w));
                }
                ranges.push((lo, hi));
            }
            if ranges.is_empty() {
                ranges.push((1, ntypes));
            }
            ComputeKind::CoordAtom(Coord { cutoff, group2bit, ranges })
        }
        "reduce" | "reduce/region" => reduce(it, a)?,
        "pressure" => ComputeKind::Pressure(pressure(it, a, &group)?),
        "stress/atom" => {
            let (temp, parts) = virial_parts(it, a, "stress/atom")?;
            ComputeKind::StressAtom(StressAtom { temp, ke: parts.ke, pair: parts.pair, fix: parts.fix })
        }
        "pair/local" => pair_local(a)?,
        "chunk/atom" => super::chunk::chunk_atom(it, a, groupbit, ntypes)?,
        "msd" => super::chunk::msd(it, a, groupbit)?,
        "com/chunk" => super::chunk::com_chunk(it, a)?,
        // LAMMPS added compute count/type after 29Sep2021, the version sablier follows: its verdict, in its words.
        "count/type" => return Err(DeckError::illegal("Unrecognized compute style 'count/type'").at_word(3).with_help("compute count/type came after LAMMPS 29Sep2021, the version sablier follows")),
        "property/local" => property_local(a)?,
        other => {
            let mut e = DeckError::unsupported(format!("compute style {}", other)).at_word(3);
            e = e.with_help(format!("sablier implements compute {}", COMPUTE_STYLES.join(", ")));
            return Err(e);
        }
    };
    if super::chunk::unscaled_cylinder(it, &kind) {
        it.warn_at(4, "Compute chunk/atom bin/cylinder units lattice: LAMMPS 29Sep2021 scales only the bins along the axis by the lattice; the centre and radii stay in box units");
    }
    it.computes.push(Compute { id, group, groupbit, kind });
    Ok(())
}

/// The parts a pressure or stress/atom sums, from its keywords (all of them when there are none).
struct Parts {
    ke: bool,
    pair: bool,
    fix: bool,
}

/// `compute ID all pressure TEMP-ID|NULL [keywords]` (`ComputePressure`'s constructor, its checks in its order).
fn pressure(it: &Interpreter, a: &Args, group: &str) -> Result<Pressure, DeckError> {
    if !a.has(4) {
        return Err(DeckError::illegal("Illegal compute pressure command").at_word(3));
    }
    if group != "all" {
        return Err(DeckError::illegal("Compute pressure must use group all").at_word(2));
    }
    let (temp, parts) = virial_parts(it, a, "pressure")?;
    if parts.ke && temp.is_none() {
        return Err(DeckError::illegal("Compute pressure requires temperature ID to include kinetic energy").at_word(3));
    }
    Ok(Pressure { temp, ke: parts.ke, pair: parts.pair, fix: parts.fix })
}

/// The temperature ID and the keywords of compute pressure and stress/atom: `ke`, `pair`, `fix`, `virial` (pair and
/// fix), and the bonded and kspace parts, which an atomic granular deck does not have (accepted, adding nothing,
/// as LAMMPS does). `pair/hybrid` needs a hybrid pair style, which sablier has not.
fn virial_parts(it: &Interpreter, a: &Args, style: &str) -> Result<(Option<String>, Parts), DeckError> {
    if !a.has(4) {
        return Err(DeckError::illegal(format!("Illegal compute {} command", style)).at_word(3));
    }
    let word = a.word(4);
    let temp = if word == "NULL" {
        None
    } else {
        let c = it.computes.iter().find(|c| c.id == word);
        let is_temp = word == "thermo_temp" || c.is_some_and(|c| c.temperature().is_some());
        if word != "thermo_temp" && c.is_none() {
            return Err(DeckError::illegal(format!("Could not find compute {} temperature ID", style)).at_word(4));
        }
        if !is_temp {
            return Err(DeckError::illegal(format!("Compute {} temperature ID does not compute temperature", style)).at_word(4));
        }
        Some(word.to_string())
    };
    if a.len() == 5 {
        return Ok((temp, Parts { ke: true, pair: true, fix: true }));
    }
    let mut p = Parts { ke: false, pair: false, fix: false };
    for k in 5..a.len() {
        match a.word(k) {
            "ke" => p.ke = true,
            "pair" => p.pair = true,
            "fix" => p.fix = true,
            "virial" => {
                p.pair = true;
                p.fix = true;
            }
            "bond" | "angle" | "dihedral" | "improper" | "kspace" => {}
            "pair/hybrid" if style == "pressure" => return Err(DeckError::unsupported("compute pressure pair/hybrid (sablier has no pair_style hybrid)").at_word(k)),
            _ => return Err(DeckError::illegal(format!("Illegal compute {} command", style)).at_word(k)),
        }
    }
    Ok((temp, p))
}

/// The optional `cutoff type|radius` after a local compute's values (`ComputePairLocal`'s constructor).
fn local_cutoff(a: &Args, mut k: usize, style: &str) -> Result<CutStyle, DeckError> {
    let illegal = |k: usize| DeckError::illegal(format!("Illegal compute {} command", style)).at_word(k);
    let mut cut = CutStyle::Type;
    while k < a.len() {
        if a.word(k) != "cutoff" || !a.has(k + 1) {
            return Err(illegal(k));
        }
        cut = match a.word(k + 1) {
            "type" => CutStyle::Type,
            "radius" => CutStyle::Radius,
            _ => return Err(illegal(k + 1)),
        };
        k += 2;
    }
    Ok(cut)
}

/// `compute ID group pair/local value ... [cutoff type|radius]`: dist, eng, force, fx, fy, fz, pN. Whether the
/// pair style has N extra values is checked at the run's setup (`ComputePairLocal::init`).
fn pair_local(a: &Args) -> Result<ComputeKind, DeckError> {
    let mut values = Vec::new();
    let mut k = 4;
    while k < a.len() {
        let w = a.word(k);
        if let Some(v) = PairValue::from_name(w) {
            values.push(v);
        } else if let Some(n) = w.strip_prefix('p') {
            // atoi: leading digits, 0 when there are none.
            let digits: String = n.chars().take_while(|c| c.is_ascii_digit()).collect();
            let n: usize = digits.parse().unwrap_or(0);
            if n == 0 {
                return Err(DeckError::illegal("Invalid keyword in compute pair/local command").at_word(k));
            }
            values.push(PairValue::P(n - 1));
        } else {
            break;
        }
        k += 1;
    }
    if values.is_empty() {
        return Err(DeckError::illegal("Illegal compute pair/local command").at_word(k.min(a.len() - 1)));
    }
    Ok(ComputeKind::PairLocal(PairLocal { values, cutoff: local_cutoff(a, k, "pair/local")? }))
}

/// `compute ID group property/local attribute ... [cutoff type|radius]`: the pair attributes (patom1 patom2
/// ptype1 ptype2 within the force cutoff, natom1 natom2 ntype1 ntype2 for every listed pair). The bond, angle,
/// dihedral and improper ones need a molecular atom style, which sablier does not have.
fn property_local(a: &Args) -> Result<ComputeKind, DeckError> {
    let mut values = Vec::new();
    let mut force = None;
    let mut k = 4;
    while k < a.len() {
        let w = a.word(k);
        let (v, f) = match w {
            "patom1" => (PairProp::Atom(0), true),
            "patom2" => (PairProp::Atom(1), true),
            "ptype1" => (PairProp::Type(0), true),
            "ptype2" => (PairProp::Type(1), true),
            "natom1" => (PairProp::Atom(0), false),
            "natom2" => (PairProp::Atom(1), false),
            "ntype1" => (PairProp::Type(0), false),
            "ntype2" => (PairProp::Type(1), false),
            "batom1" | "batom2" | "btype" | "aatom1" | "aatom2" | "aatom3" | "atype" | "datom1" | "datom2" | "datom3" | "datom4" | "dtype" | "iatom1"
            | "iatom2" | "iatom3" | "iatom4" | "itype" => {
                return Err(DeckError::unsupported(format!("compute property/local {} (bonds, angles, dihedrals and impropers need a molecular atom style)", w)).at_word(k))
            }
            _ => break,
        };
        if force.is_some_and(|g| g != f) {
            return Err(DeckError::illegal("Compute property/local cannot use these inputs together").at_word(k));
        }
        force = Some(f);
        values.push(v);
        k += 1;
    }
    if values.is_empty() {
        return Err(DeckError::illegal("Illegal compute property/local command").at_word(k.min(a.len() - 1)));
    }
    Ok(ComputeKind::PropertyLocal(PropertyLocal { values, force_cutoff: force.unwrap_or(true), cutoff: local_cutoff(a, k, "property/local")? }))
}

/// `utils::bounds` for types: `N`, `*`, `N*`, `*M`, `N*M`.
fn type_bounds(s: &str, ntypes: usize) -> Option<(usize, usize)> {
    let num = |t: &str, dflt: usize| if t.is_empty() { Some(dflt) } else { t.parse::<usize>().ok() };
    let (lo, hi) = match s.split_once('*') {
        Some((l, h)) => (num(l, 1)?, num(h, ntypes)?),
        None => {
            let n = s.parse::<usize>().ok()?;
            (n, n)
        }
    };
    (lo >= 1 && hi <= ntypes).then_some((lo, hi))
}

/// `compute ID group reduce mode input1 input2 ... [replace col1 col2]` and `reduce/region region mode ...`.
fn reduce(it: &Interpreter, a: &Args) -> Result<ComputeKind, DeckError> {
    let style = a.word(3);
    let with_region = style == "reduce/region";
    let first = if with_region { 5 } else { 4 };
    a.require(first + 2)?;
    let region = if with_region {
        if !it.regions.iter().any(|r| r.id == a.word(4)) {
            return Err(DeckError::illegal("Region ID for compute reduce/region does not exist").at_word(4));
        }
        Some(a.word(4).to_string())
    } else {
        None
    };
    let mode = ReduceMode::from_name(a.word(first)).ok_or_else(|| DeckError::illegal("Illegal compute reduce command").at_word(first))?;
    // The word of each input, with `c_ID[*]`, `f_ID[*]` and the ranges `[i*j]` expanded (`utils::expand_args`,
    // mode 1); `at[k]`: the word of the deck it came from. The inputs end at `replace`.
    let mut k = first + 1;
    while k < a.len() && a.word(k) != "replace" {
        k += 1;
    }
    let (words, at): (Vec<String>, Vec<usize>) = crate::interpreter::wildcards::expand_words(it, a, first + 1, k, crate::interpreter::wildcards::Mode::Vector)?.into_iter().unzip();
    let mut inputs = Vec::new();
    for (w, &pos) in words.iter().zip(&at) {
        if let Some(attr) = AtomAttr::from_name(w) {
            inputs.push(ReduceInput::Attr(attr));
            continue;
        }
        match crate::interpreter::compute_eval::AtomSource::parse(w) {
            Some(crate::interpreter::compute_eval::AtomSource::Compute { id, col }) => {
                let msg = match peratom_problem(&it.computes, &id, col) {
                    None => None,
                    Some(PeratomProblem::Missing) => Some("Compute ID for compute reduce does not exist"),
                    Some(PeratomProblem::NotPeratom) => Some("Compute reduce compute calculates global values"),
                    Some(PeratomProblem::NotVector) => Some("Compute reduce compute does not calculate a per-atom vector"),
                    Some(PeratomProblem::NotArray) => Some("Compute reduce compute does not calculate a per-atom array"),
                    Some(PeratomProblem::OutOfRange) => Some("Compute reduce compute array is accessed out-of-range"),
                };
                if let Some(m) = msg {
                    return Err(DeckError::illegal(m).at_word(pos));
                }
                inputs.push(ReduceInput::Compute { id, col });
            }
            Some(crate::interpreter::compute_eval::AtomSource::Variable(name)) => {
                if it.vars.get(&name).is_none() {
                    return Err(DeckError::illegal("Variable name for compute reduce does not exist").at_word(pos));
                }
                if !it.is_atom_variable(&name) {
                    return Err(DeckError::illegal("Compute reduce variable is not atom-style variable").at_word(pos));
                }
                inputs.push(ReduceInput::Variable(name));
            }
            Some(crate::interpreter::compute_eval::AtomSource::Fix { id, col }) => {
                // `ComputeReduce`'s constructor checks, in its words (sablier's fixes have no local values).
                let Some((_, o)) = crate::interpreter::output_fixes::find(&it.output_fixes, &id) else {
                    return Err(DeckError::illegal("Fix ID for compute reduce does not exist").at_word(pos));
                };
                let msg = match (o.peratom, col) {
                    (None, _) => Some("Compute reduce fix calculates global values"),
                    (Some(n), None) if n > 0 => Some("Compute reduce fix does not calculate a per-atom vector"),
                    (Some(0), Some(_)) => Some("Compute reduce fix does not calculate a per-atom array"),
                    (Some(n), Some(k)) if k == 0 || k > n => Some("Compute reduce fix array is accessed out-of-range"),
                    _ => None,
                };
                if let Some(m) = msg {
                    return Err(DeckError::illegal(m).at_word(pos));
                }
                inputs.push(ReduceInput::Fix { id, col });
            }
            None => return Err(DeckError::illegal("Illegal compute reduce command").at_word(pos)),
        }
    }
    let mut replace = vec![None; inputs.len()];
    while k < a.len() {
        if a.word(k) != "replace" || !a.has(k + 2) {
            return Err(DeckError::illegal("Illegal compute reduce command").at_word(k));
        }
        if !matches!(mode, ReduceMode::Min | ReduceMode::Max) {
            return Err(DeckError::illegal("Compute reduce replace requires min or max mode").at_word(k));
        }
        let col = |w: usize| -> Result<usize, DeckError> {
            let c = a.int(w)? - 1;
            if c < 0 || c as usize >= inputs.len() {
                return Err(DeckError::illegal("Illegal compute reduce command").at_word(w));
            }
            Ok(c as usize)
        };
        let (c1, c2) = (col(k + 1)?, col(k + 2)?);
        if c1 == c2 {
            return Err(DeckError::illegal("Illegal compute reduce command").at_word(k + 2));
        }
        if replace[c1].is_some() || replace[c2].is_some() {
            return Err(DeckError::illegal("Invalid replace values in compute reduce").at_word(k + 1));
        }
        replace[c1] = Some(c2);
        k += 3;
    }
    Ok(ComputeKind::Reduce(Reduce { mode, inputs, replace, region }))
}

pub fn uncompute(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    let n = it.computes.len();
    it.computes.retain(|c| c.id != a.word(1));
    if it.computes.len() == n {
        return Err(DeckError::illegal("Could not find compute ID to delete").at_word(1));
    }
    Ok(())
}
