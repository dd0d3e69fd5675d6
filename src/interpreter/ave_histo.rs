//! `fix ave/histo` and `fix ave/histo/weight` (`src/fix_ave_histo.cpp`, `src/fix_ave_histo_weight.cpp`) in the
//! interpreter: parsing with LAMMPS's checks and words, the inputs evaluated at each sample (global scalars,
//! global vectors in `mode vector`, per-atom values of the group, the rows of a local compute), the weighted
//! pairing of a value with its weight, and the file.

use std::io::{Seek, Write};

use crate::engine::compute::per_atom::Property;
use crate::engine::fixes::ave_histo::{AveHisto, Beyond};
use crate::engine::fixes::ave_time::Ave;
use crate::formats::cfmt;

use super::args::Args;
use super::ave_keywords::{AveFix, AveKeywords};
use super::error::DeckError;
use super::output_fixes::{find, OutputFix, OutputKind};
use super::env::compute_shape;
use super::wildcards::{self, Mode};
use super::Interpreter;

/// One input: an atom attribute, or `c_` / `f_` / `v_` with an optional index (from 1).
#[derive(Clone, Debug)]
pub struct Input {
    pub attr: Option<Property>,
    pub kind: char,
    pub id: String,
    pub index: Option<usize>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Global,
    PerAtom,
    Local,
}

impl Kind {
    /// The word of `kind` for this kind, as `check`'s plan says it.
    pub fn word(self) -> &'static str {
        match self {
            Kind::Global => "global",
            Kind::PerAtom => "peratom",
            Kind::Local => "local",
        }
    }
}

pub struct AveHistoFix {
    pub group: String,
    pub inputs: Vec<Input>,
    pub kind: Kind,
    pub vector_mode: bool,
    /// `fix ave/histo/weight`: the first input's values counted with the second's as weights.
    pub weighted: bool,
    pub histo: AveHisto,
    pub file: Option<File>,
}

pub struct File {
    fh: std::fs::File,
    path: String,
    /// `overwrite`: each output replaces the last, after the header.
    overwrite: Option<u64>,
}

const ATTRS: &[&str] = &["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"];

/// `fix ID group ave/histo Nevery Nrepeat Nfreq lo hi Nbins value ... keyword args ...`, and
/// `ave/histo/weight` (`weighted`) with exactly a value and its weight.
pub fn parse(it: &Interpreter, a: &Args, id: &str, weighted: bool) -> Result<OutputFix, DeckError> {
    let illegal = |i: usize| DeckError::illegal("Illegal fix ave/histo command").at_word(i.min(a.len().saturating_sub(1)));
    if a.len() < 11 {
        return Err(illegal(a.len()));
    }
    let (nevery, nrepeat, nfreq) = (a.int(4)?, a.int(5)?, a.int(6)?);
    let (lo, hi, nbins) = (a.num(7)?, a.num(8)?, a.int(9)?);
    let mut i = 10;
    while i < a.len() && (ATTRS.contains(&a.word(i)) || ["c_", "f_", "v_"].iter().any(|p| a.word(i).starts_with(p))) {
        i += 1;
    }
    let values_end = i;
    if values_end == 10 {
        return Err(DeckError::illegal("No values in fix ave/histo command").at_word(10));
    }
    let (mut kw, mut kind, mut beyond) = (AveKeywords::default(), None, Beyond::Ignore);
    while i < a.len() {
        if let Some(n) = kw.parse(AveFix::Histo, a, i)? {
            i += n;
            continue;
        }
        let need = |n: usize| if a.has(i + n) { Ok(()) } else { Err(illegal(i)) };
        match a.word(i) {
            "kind" => {
                need(1)?;
                kind = Some(match a.word(i + 1) {
                    "global" => Kind::Global,
                    "peratom" => Kind::PerAtom,
                    "local" => Kind::Local,
                    _ => return Err(illegal(i + 1)),
                });
                i += 2;
            }
            "beyond" => {
                need(1)?;
                beyond = match a.word(i + 1) {
                    "ignore" => Beyond::Ignore,
                    "end" => Beyond::End,
                    "extra" => Beyond::Extra,
                    _ => return Err(illegal(i + 1)),
                };
                i += 2;
            }
            _ => return Err(illegal(i)),
        }
    }
    let AveKeywords { ave, start, vector_mode, file, overwrite, titles, .. } = kw;
    let inputs = expand(it, a, 10, values_end, vector_mode)?;
    if nevery <= 0 || nrepeat <= 0 || nfreq <= 0 || nfreq % nevery != 0 || nrepeat * nevery > nfreq {
        return Err(illegal(4));
    }
    if ave != Ave::Running && overwrite {
        return Err(illegal(4));
    }
    // The kind of each input (`kindglobal`, `kindperatom`); without `kind`, the first input decides.
    for &(ref inp, w) in &inputs {
        let (global, peratom, local) = match (inp.attr, inp.kind) {
            (Some(_), _) => (false, true, false),
            (None, 'c') => {
                let s = compute_shape(&it.computes, &inp.id).ok_or_else(|| DeckError::illegal("Fix ave/histo input is invalid compute").at_word(w))?;
                (s.scalar || s.vector > 0, s.peratom.is_some(), s.local.is_some())
            }
            (None, 'f') => {
                let (_, o) = find(&it.output_fixes, &inp.id).ok_or_else(|| DeckError::illegal("Fix ave/histo input is invalid fix").at_word(w))?;
                (o.scalar || o.vector > 0 || o.array.0 > 0, o.peratom.is_some(), false)
            }
            _ => match it.vars.get(&inp.id) {
                None => return Err(DeckError::illegal("Fix ave/histo input is invalid variable").at_word(w)),
                Some(super::variables::VarStyle::Equal { .. }) => (true, false, false),
                Some(_) if it.is_atom_variable(&inp.id) => (false, true, false),
                Some(_) => return Err(DeckError::illegal("Fix ave/histo input is invalid kind of variable").at_word(w)),
            },
        };
        match kind {
            None => {
                if global as u8 + peratom as u8 + local as u8 > 1 {
                    return Err(DeckError::illegal("Fix ave/histo input kind is ambiguous").at_word(w));
                }
                kind = Some(if local {
                    Kind::Local
                } else if peratom {
                    Kind::PerAtom
                } else {
                    Kind::Global
                });
            }
            Some(Kind::Global) if !global => return Err(DeckError::illegal("Fix ave/histo input kind is invalid").at_word(w)),
            Some(Kind::PerAtom) if !peratom => return Err(DeckError::illegal("Fix ave/histo input kind is invalid").at_word(w)),
            Some(Kind::Local) if !local => return Err(DeckError::illegal("Fix ave/histo input kind is invalid").at_word(w)),
            _ => {}
        }
    }
    let kind = kind.unwrap_or(Kind::Global);
    if kind == Kind::PerAtom && !vector_mode {
        return Err(DeckError::illegal("Fix ave/histo cannot input per-atom values in scalar mode").at_word(10));
    }
    if kind == Kind::Local && !vector_mode {
        return Err(DeckError::illegal("Fix ave/histo cannot input local values in scalar mode").at_word(10));
    }
    for &(ref inp, w) in &inputs {
        check(it, inp, kind, vector_mode, nevery).map_err(|m| DeckError::illegal(m).at_word(w))?;
    }
    if nbins <= 0 {
        return Err(illegal(9));
    }
    if weighted {
        check_weight(it, &inputs, kind, vector_mode)?;
    }
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let histo = AveHisto::new(nevery, nrepeat, nfreq, lo, hi, nbins as usize, ave, start, beyond, step);
    let file = match file {
        Some((path, w)) if !it.check_only() => Some(open(id, &path, w, titles, overwrite)?),
        _ => None,
    };
    let inputs = inputs.into_iter().map(|(inp, _)| inp).collect();
    Ok(OutputFix { id: id.to_string(), kind: OutputKind::AveHisto(AveHistoFix { group: a.word(2).to_string(), inputs, kind, vector_mode, weighted, histo, file }) })
}

/// The inputs with their wildcards expanded (`wildcards::expand`), each with its word's index.
fn expand(it: &Interpreter, a: &Args, from: usize, to: usize, vector_mode: bool) -> Result<Vec<(Input, usize)>, DeckError> {
    let mode = if vector_mode { Mode::Vector } else { Mode::Scalar };
    let mut out = Vec::new();
    for (w, i) in wildcards::expand_words(it, a, from, to, mode)? {
        if ATTRS.contains(&w.as_str()) {
            out.push((Input { attr: Property::from_name(&w), kind: 'a', id: String::new(), index: None }, i));
            continue;
        }
        let kind = w.as_bytes()[0] as char;
        let rest = &w[2..];
        let (id, index) = match rest.split_once('[') {
            Some((id, tail)) => {
                let k = tail.strip_suffix(']').and_then(|k| k.parse::<usize>().ok()).filter(|&k| k > 0);
                (id, Some(k.ok_or_else(|| DeckError::illegal("Invalid fix ave/histo command").at_word(i))?))
            }
            None => (rest, None),
        };
        out.push((Input { attr: None, kind, id: id.to_string(), index }, i));
    }
    Ok(out)
}

/// The constructor's checks of one input for its kind and mode, in LAMMPS's words.
fn check(it: &Interpreter, inp: &Input, kind: Kind, vector_mode: bool, nevery: i64) -> Result<(), String> {
    if inp.attr.is_some() {
        return Ok(());
    }
    match (inp.kind, kind, vector_mode) {
        ('c', Kind::Global, false) => {
            let s = compute_shape(&it.computes, &inp.id).ok_or("Compute ID for fix ave/histo does not exist")?;
            match inp.index {
                None if !s.scalar => Err("Fix ave/histo compute does not calculate a global scalar".into()),
                Some(_) if s.vector == 0 => Err("Fix ave/histo compute does not calculate a global vector".into()),
                Some(k) if k > s.vector => Err("Fix ave/histo compute vector is accessed out-of-range".into()),
                _ => Ok(()),
            }
        }
        ('c', Kind::Global, true) => {
            let s = compute_shape(&it.computes, &inp.id).ok_or("Compute ID for fix ave/histo does not exist")?;
            match inp.index {
                None if s.vector == 0 => Err("Fix ave/histo compute does not calculate a global vector".into()),
                Some(_) => Err("Fix ave/histo compute does not calculate a global array".into()),
                _ => Ok(()),
            }
        }
        ('c', Kind::PerAtom, _) => {
            let s = compute_shape(&it.computes, &inp.id).ok_or("Compute ID for fix ave/histo does not exist")?;
            match (s.peratom, inp.index) {
                (None, _) => Err("Fix ave/histo compute does not calculate per-atom values".into()),
                (Some(n), None) if n != 0 => Err("Fix ave/histo compute does not calculate a per-atom vector".into()),
                (Some(0), Some(_)) => Err("Fix ave/histo compute does not calculate a per-atom array".into()),
                (Some(n), Some(k)) if k > n => Err("Fix ave/histo compute array is accessed out-of-range".into()),
                _ => Ok(()),
            }
        }
        ('c', Kind::Local, _) => {
            let s = compute_shape(&it.computes, &inp.id).ok_or("Compute ID for fix ave/histo does not exist")?;
            match (s.local, inp.index) {
                (None, _) => Err("Fix ave/histo compute does not calculate local values".into()),
                (Some(n), None) if n != 0 => Err("Fix ave/histo compute does not calculate a local vector".into()),
                (Some(0), Some(_)) => Err("Fix ave/histo compute does not calculate a local array".into()),
                (Some(n), Some(k)) if k > n => Err("Fix ave/histo compute array is accessed out-of-range".into()),
                _ => Ok(()),
            }
        }
        // No fix of sablier's has local values (LAMMPS's kind check refuses them before this one would).
        ('f', Kind::Local, _) => Err("Fix ave/histo fix does not calculate local values".into()),
        ('f', _, _) => {
            let (_, o) = find(&it.output_fixes, &inp.id).ok_or("Fix ID for fix ave/histo does not exist")?;
            let (r, freq) = match (kind, vector_mode, inp.index) {
                (Kind::Global, false, None) if !o.scalar => (Err("Fix ave/histo fix does not calculate a global scalar"), o.global_freq),
                (Kind::Global, false, Some(_)) if o.vector == 0 => (Err("Fix ave/histo fix does not calculate a global vector"), o.global_freq),
                (Kind::Global, false, Some(k)) if k > o.vector => (Err("Fix ave/histo fix vector is accessed out-of-range"), o.global_freq),
                (Kind::Global, true, None) if o.vector == 0 => (Err("Fix ave/histo fix does not calculate a global vector"), o.global_freq),
                (Kind::Global, true, Some(_)) if o.array.0 == 0 => (Err("Fix ave/histo fix does not calculate a global array"), o.global_freq),
                (Kind::Global, true, Some(k)) if k > o.array.1 => (Err("Fix ave/histo fix array is accessed out-of-range"), o.global_freq),
                (Kind::PerAtom, _, _) => match (o.peratom, inp.index) {
                    (None, _) => (Err("Fix ave/histo fix does not calculate per-atom values"), 1),
                    (Some(n), None) if n != 0 => (Err("Fix ave/histo fix does not calculate a per-atom vector"), 1),
                    (Some(0), Some(_)) => (Err("Fix ave/histo fix does not calculate a per-atom array"), 1),
                    (Some(n), Some(k)) if k > n => (Err("Fix ave/histo fix array is accessed out-of-range"), 1),
                    // LAMMPS checks a per-atom input against the fix's global_freq (1 for the per-atom fixes).
                    _ => (Ok(()), o.global_freq),
                },
                _ => (Ok(()), o.global_freq),
            };
            r?;
            if freq > 0 && nevery % freq != 0 {
                return Err("Fix for fix ave/histo not computed at compatible time".into());
            }
            Ok(())
        }
        (_, Kind::Global, false) => match it.vars.get(&inp.id) {
            None => Err("Variable name for fix ave/histo does not exist".into()),
            Some(super::variables::VarStyle::Equal { .. }) if inp.index.is_none() => Ok(()),
            Some(_) if inp.index.is_none() => Err("Fix ave/histo variable is not equal-style variable".into()),
            Some(_) => Err("Fix ave/histo variable is not vector-style variable".into()),
        },
        (_, Kind::Global, true) => match it.vars.get(&inp.id) {
            None => Err("Variable name for fix ave/histo does not exist".into()),
            Some(_) => Err("Fix ave/histo variable is not vector-style variable".into()),
        },
        (_, Kind::Local, _) => Ok(()),
        (_, Kind::PerAtom, _) => match it.vars.get(&inp.id) {
            None => Err("Variable name for fix ave/histo does not exist".into()),
            Some(_) if inp.index.is_some() => Err("Fix ave/histo variable cannot be indexed".into()),
            Some(_) if !it.is_atom_variable(&inp.id) => Err("Fix ave/histo variable is not atom-style variable".into()),
            Some(_) => Ok(()),
        },
    }
}

fn open(id: &str, path: &str, word: usize, titles: [Option<String>; 3], overwrite: bool) -> Result<File, DeckError> {
    let mut fh = std::fs::File::create(path).map_err(|e| DeckError::illegal(format!("Cannot open fix ave/histo file {}: {}", path, super::error::io_reason(&e))).at_word(word))?;
    let [t1, t2, t3] = titles;
    let head = format!(
        "{}\n{}\n{}\n",
        t1.unwrap_or_else(|| format!("# Histogrammed data for fix {}", id)),
        t2.unwrap_or_else(|| "# TimeStep Number-of-bins Total-counts Missing-counts Min-value Max-value".into()),
        t3.unwrap_or_else(|| "# Bin Coord Count Count/Total".into())
    );
    fh.write_all(head.as_bytes()).map_err(|e| DeckError::runtime(format!("Error writing file header: {}", super::error::io_reason(&e))))?;
    Ok(File { fh, path: path.to_string(), overwrite: overwrite.then_some(head.len() as u64) })
}

/// One input's values at a sample, laid out as LAMMPS pairs them with weights.
enum Sample {
    /// A global scalar.
    One(f64),
    /// A global vector or a local column: element i pairs with weight i.
    Many(Vec<f64>),
    /// A per-atom column over every atom in storage order; only the group's atoms are counted, atom i with
    /// weight i (`bin_atoms_weights` walks all owned atoms).
    Atoms(Vec<f64>),
}

/// One input's values at this sample (`FixAveHisto::end_of_step`'s cases). A fix's global array column in
/// `mode vector` spans the fix's vector length, not its rows: both fixes loop over `size_vector` there
/// (reproduced on purpose).
fn sample(it: &mut Interpreter, inp: &Input, f: &Spec, setup: bool) -> Result<Sample, DeckError> {
    let runtime = |e: crate::script::eval::EvalError| DeckError::runtime(e.to_string());
    let bit = it.sys.as_ref().and_then(|s| s.group_bit(&f.group)).unwrap_or(0);
    match f.kind {
        Kind::PerAtom => {
            let src = match (inp.attr, inp.kind) {
                (Some(p), _) => super::peratom_fixes::Input::Attr(p),
                (None, 'c') => super::peratom_fixes::Input::Compute { id: inp.id.clone(), col: inp.index },
                (None, 'f') => super::peratom_fixes::Input::Fix { id: inp.id.clone(), col: inp.index },
                _ => super::peratom_fixes::Input::Variable(inp.id.clone()),
            };
            return Ok(Sample::Atoms(super::peratom_fixes::column(it, &src, bit)?));
        }
        Kind::Local => return local_column(it, inp, setup).map(Sample::Many),
        Kind::Global => {}
    }
    Ok(match inp.kind {
        'c' => {
            if compute_shape(&it.computes, &inp.id).is_none() {
                return Err(DeckError::runtime("Compute ID for fix ave/histo does not exist"));
            }
            let mut env = it.env();
            if f.vector_mode {
                Sample::Many(env.compute_vector_by_id(&inp.id).map_err(runtime)?)
            } else {
                Sample::One(env.compute_by_id(&inp.id, inp.index).map_err(runtime)?)
            }
        }
        'f' => {
            let (fix, o) = find(&it.output_fixes, &inp.id).ok_or_else(|| DeckError::runtime("Fix ID for fix ave/histo does not exist"))?;
            match (f.vector_mode, inp.index) {
                (false, None) => Sample::One(fix.scalar()),
                (false, Some(k)) => Sample::One(fix.vector(k - 1)),
                (true, None) => Sample::Many((0..o.vector).map(|i| fix.vector(i)).collect()),
                (true, Some(k)) => Sample::Many((0..o.vector).map(|i| fix.array(i, k - 1)).collect()),
            }
        }
        _ => Sample::One(it.eval_variable(&inp.id)?),
    })
}

/// A local compute's column for this sample: its rows now, computed once per step for all readers
/// (`Compute::INVOKED_LOCAL`), with the ghosts' velocities of this step's communication as a dump local sees
/// them (`GhostVelocities`), current at a run's setup.
fn local_column(it: &mut Interpreter, inp: &Input, setup: bool) -> Result<Vec<f64>, DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(Vec::new()) };
    let c = it.computes.iter().find(|c| c.id == inp.id).ok_or_else(|| DeckError::runtime("Compute ID for fix ave/histo does not exist"))?;
    let ghost = it.ghost_velocities.as_ref().filter(|g| g.step == sys.step && it.clock.running && !setup);
    let rows = super::compute_eval::local_rows(sys, c, ghost, &mut it.local_lists).unwrap_or_default();
    let k = inp.index.map_or(0, |n| n - 1);
    Ok(rows.iter().map(|r| r.get(k).copied().unwrap_or(0.0)).collect())
}

/// Whether a histogram of local values samples at `step` (`None`: at any step), so the run keeps the ghosts'
/// velocities of this step's communication for its pair/local columns, as for a dump local.
pub fn samples_local(it: &Interpreter, step: Option<i64>) -> bool {
    it.output_fixes.iter().any(|o| matches!(&o.kind, OutputKind::AveHisto(h) if h.kind == Kind::Local && step.is_none_or(|s| h.histo.clock.due(s) == Ok(true))))
}

/// What a sample reads, apart from the counts it adds to.
#[derive(Clone)]
struct Spec {
    group: String,
    inputs: Vec<Input>,
    kind: Kind,
    vector_mode: bool,
    weighted: bool,
}

/// Fix `k`'s setup and end_of_step (the same: `FixAveHisto::setup` calls `end_of_step`).
pub fn end_of_step(it: &mut Interpreter, k: usize, setup: bool) -> Result<(), DeckError> {
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let OutputKind::AveHisto(f) = &it.output_fixes[k].kind else { return Ok(()) };
    match f.histo.clock.due(step) {
        Err(_) => return Err(DeckError::runtime("Invalid timestep reset for fix ave/histo")),
        Ok(false) => return Ok(()),
        Ok(true) => {}
    }
    let spec = Spec { group: f.group.clone(), inputs: f.inputs.clone(), kind: f.kind, vector_mode: f.vector_mode, weighted: f.weighted };
    let counted = counts(it, &spec, setup)?;
    let OutputKind::AveHisto(f) = &mut it.output_fixes[k].kind else { return Ok(()) };
    f.histo.begin_sample();
    counted.iter().for_each(|&(v, w)| f.histo.add_weighted(v, w));
    if f.histo.end_sample(step) {
        write(f, step)?;
    }
    Ok(())
}

/// This sample's (value, weight) pairs in LAMMPS's order: without weights each input's values in turn (a
/// vector's elements, the group's atoms in storage order) with weight one; with `ave/histo/weight` the value's
/// paired with the weight's.
fn counts(it: &mut Interpreter, f: &Spec, setup: bool) -> Result<Vec<(f64, f64)>, DeckError> {
    let mask = |it: &Interpreter| {
        let bit = it.sys.as_ref().and_then(|s| s.group_bit(&f.group)).unwrap_or(0);
        it.sys.as_ref().map(|s| s.atoms.mask.iter().map(|m| m & bit != 0).collect::<Vec<bool>>()).unwrap_or_default()
    };
    let mut out = Vec::new();
    if !f.weighted {
        let mut i = 0;
        while i < f.inputs.len() {
            let inp = &f.inputs[i];
            match sample(it, inp, f, setup)? {
                Sample::One(v) => out.push((v, 1.0)),
                Sample::Many(vs) => out.extend(vs.iter().map(|&v| (v, 1.0))),
                Sample::Atoms(vs) => out.extend(vs.iter().zip(mask(it)).filter(|(_, m)| *m).map(|(&v, _)| (v, 1.0))),
            }
            // LAMMPS's loop over a fix's vector in `mode vector` reuses the inputs' loop counter: after it the
            // inputs resume at the vector's length plus one (reproduced on purpose). A vector shorter than this
            // input's index would send LAMMPS back to it forever; sablier goes on instead.
            if inp.attr.is_none() && inp.kind == 'f' && f.kind == Kind::Global && f.vector_mode {
                i = find(&it.output_fixes, &inp.id).map_or(i, |(_, o)| o.vector.max(i));
            }
            i += 1;
        }
        return Ok(out);
    }
    let (value, weight) = (&f.inputs[0], &f.inputs[1]);
    if weight.kind == 'f' && weight.attr.is_none() && f.kind == Kind::Global && f.vector_mode {
        return Err(DeckError::runtime("Fix ave/histo/weight option not yet supported"));
    }
    // The weights first, then the values (LAMMPS's order of invocation).
    let mut weights = sample(it, weight, f, setup)?;
    // A velocity as the weight is also counted on its own, with weight one (`FixAveHistoWeight::end_of_step`
    // calls `bin_atoms` on it before binning the values): a LAMMPS quirk reproduced on purpose.
    if let (Some(Property::V(_)), Sample::Atoms(ws)) = (weight.attr, &weights) {
        out.extend(ws.iter().zip(mask(it)).filter(|(_, m)| *m).map(|(&w, _)| (w, 1.0)));
    }
    let values = sample(it, value, f, setup)?;
    // Two atom-style variables share LAMMPS's one scratch vector: the values overwrite the weights, so each
    // value is counted with itself as its weight (reproduced on purpose).
    let atom_variable = |i: &Input| i.attr.is_none() && i.kind == 'v';
    if f.kind == Kind::PerAtom && atom_variable(value) && atom_variable(weight) {
        if let Sample::Atoms(vs) = &values {
            weights = Sample::Atoms(vs.clone());
        }
    }
    let w_at = |i: usize| match &weights {
        Sample::One(w) => *w,
        Sample::Many(ws) | Sample::Atoms(ws) => ws.get(i).copied().unwrap_or(0.0),
    };
    match values {
        Sample::One(v) => out.push((v, w_at(0))),
        Sample::Many(vs) => out.extend(vs.iter().enumerate().map(|(i, &v)| (v, w_at(i)))),
        Sample::Atoms(vs) => {
            let m = mask(it);
            out.extend(vs.iter().enumerate().filter(|(i, _)| m.get(*i).copied().unwrap_or(false)).map(|(i, &v)| (v, w_at(i))));
        }
    }
    Ok(out)
}

/// `FixAveHistoWeight`'s constructor: two inputs, and "lengths" that match as LAMMPS measures them at the
/// definition (a global compute or fix by its vector length even when read as a scalar, a global array by its
/// rows, per-atom inputs by the atom count, local ones by their rows before any invocation: none).
fn check_weight(it: &Interpreter, inputs: &[(Input, usize)], kind: Kind, vector_mode: bool) -> Result<(), DeckError> {
    if inputs.len() != 2 {
        return Err(DeckError::illegal("Illegal fix ave/histo/weight command").at_word(10));
    }
    let size = |inp: &Input| -> usize {
        match (inp.attr, inp.kind, kind) {
            (_, _, Kind::PerAtom) => usize::MAX,
            (Some(_), _, _) | (_, _, Kind::Local) | (_, 'v', _) => 0,
            (None, 'c', _) if vector_mode => 0,
            (None, 'c', _) => compute_shape(&it.computes, &inp.id).map_or(0, |s| s.vector),
            (None, _, _) => find(&it.output_fixes, &inp.id).map_or(0, |(_, o)| if vector_mode { o.array.0 } else { o.vector }),
        }
    };
    if size(&inputs[0].0) != size(&inputs[1].0) {
        return Err(DeckError::illegal("Fix ave/histo/weight value and weight vector lengths do not match").at_word(inputs[1].1));
    }
    Ok(())
}

/// One output: `step nbins total missing min max`, then `bin coord count fraction` per bin (`%g`).
fn write(f: &mut AveHistoFix, step: i64) -> Result<(), DeckError> {
    let Some(file) = f.file.as_mut() else { return Ok(()) };
    let h = &f.histo;
    let g = |x: f64| cfmt::format_line("%g", &[cfmt::Value::Float(x)]).unwrap_or_default();
    let s = &h.stats_total;
    let mut text = format!("{} {} {} {} {} {}\n", step, h.nbins(), g(s[0]), g(s[1]), g(s[2]), g(s[3]));
    for i in 0..h.nbins() {
        let (count, frac) = if s[0] != 0.0 { (h.bin_total[i], h.bin_total[i] / s[0]) } else { (0.0, 0.0) };
        text += &format!("{} {} {} {}\n", i + 1, g(h.coord[i]), g(count), g(frac));
    }
    let io = |e: std::io::Error| DeckError::runtime(format!("Error writing out histogram data to {}: {}", file.path, super::error::io_reason(&e)));
    if let Some(pos) = file.overwrite {
        file.fh.seek(std::io::SeekFrom::Start(pos)).map_err(io)?;
    }
    file.fh.write_all(text.as_bytes()).map_err(io)?;
    if file.overwrite.is_some() {
        let end = file.fh.stream_position().map_err(io)?;
        file.fh.set_len(end).map_err(io)?;
    }
    Ok(())
}
