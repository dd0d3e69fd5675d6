//! The fixes that keep per-atom values read by dumps and other fixes as `f_ID` / `f_ID[I]`: `fix ave/atom`
//! (`src/fix_ave_atom.cpp`) and `fix store/state` (`src/fix_store_state.cpp`). Parsing with LAMMPS's checks and
//! words, and the evaluation of their inputs; the storage and clock are `engine/fixes/ave_atom.rs`.

use crate::engine::compute::per_atom::Property;
use crate::engine::fixes::ave_atom::{AveAtom, StoreState};

use super::args::Args;
use super::error::DeckError;
use super::output_fixes::{find, OutputFix, OutputKind};
use super::Interpreter;

/// One per-atom input: an atom attribute, `c_ID` / `c_ID[I]` of a per-atom compute, `f_ID` / `f_ID[I]` of a
/// per-atom fix, or `v_name` of an atom-style variable (`col`: the 1-based column, None for a vector).
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    Attr(Property),
    Compute { id: String, col: Option<usize> },
    Fix { id: String, col: Option<usize> },
    Variable(String),
}

impl Input {
    /// Whether the input is a compute, fix or variable (store/state stores those at a run's setup, the
    /// attributes at its definition: LAMMPS's `cfv` values).
    fn cfv(&self) -> bool {
        !matches!(self, Input::Attr(_))
    }
}

pub struct AveAtomFix {
    pub group: String,
    pub inputs: Vec<Input>,
    pub avg: AveAtom,
}

pub struct StoreStateFix {
    pub group: String,
    pub inputs: Vec<Input>,
    /// `com yes`: `xu`, `yu`, `zu` are stored relative to the group's centre of mass at that step.
    pub com: bool,
    pub store: StoreState,
}

/// `c_ID[*]` and `f_ID[*]` expanded to every per-atom column (`utils::expand_args`), each with the index of the
/// word it came from.
fn expand(it: &Interpreter, a: &Args, from: usize, to: usize) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for i in from..to {
        let w = a.word(i);
        let n = if let Some(id) = w.strip_prefix("c_").and_then(|r| r.strip_suffix("[*]")) {
            it.computes.iter().find(|c| c.id == id).and_then(|c| c.shape().peratom)
        } else if let Some(id) = w.strip_prefix("f_").and_then(|r| r.strip_suffix("[*]")) {
            find(&it.output_fixes, id).and_then(|(_, o)| o.peratom)
        } else {
            None
        };
        match n.filter(|&n| n > 0) {
            Some(n) => out.extend((1..=n).map(|k| (format!("{}[{}]", &w[..w.len() - 3], k), i))),
            None => out.push((w.to_string(), i)),
        }
    }
    out
}

/// `c_`, `f_`, `v_` references (`ArgInfo`): the kind, the ID and the column; None for other words or arrays.
fn reference(w: &str) -> Option<Input> {
    let (kind, rest) = (w.get(..2)?, w.get(2..)?);
    let (id, col) = match rest.split_once('[') {
        Some((id, tail)) => (id, Some(tail.strip_suffix(']')?.parse::<usize>().ok().filter(|&k| k > 0)?)),
        None => (rest, None),
    };
    if id.is_empty() {
        return None;
    }
    Some(match kind {
        "c_" => Input::Compute { id: id.into(), col },
        "f_" => Input::Fix { id: id.into(), col },
        "v_" if col.is_none() => Input::Variable(id.into()),
        _ => return None,
    })
}

/// The constructors' checks of a compute, fix or variable input, in LAMMPS's words (`style`: "ave/atom" or
/// "store/state").
fn check(it: &Interpreter, inp: &Input, style: &str, nevery: i64) -> Result<(), String> {
    match inp {
        Input::Attr(_) => Ok(()),
        Input::Compute { id, col } => {
            let c = it.computes.iter().find(|c| &c.id == id).ok_or(format!("Compute ID for fix {style} does not exist"))?;
            match (c.shape().peratom, col) {
                (None, _) => Err(format!("Fix {style} compute does not calculate per-atom values")),
                (Some(n), None) if n != 0 => Err(format!("Fix {style} compute does not calculate a per-atom vector")),
                (Some(0), Some(_)) => Err(format!("Fix {style} compute does not calculate a per-atom array")),
                (Some(n), Some(k)) if *k > n => Err(format!("Fix {style} compute array is accessed out-of-range")),
                _ => Ok(()),
            }
        }
        Input::Fix { id, col } => {
            let (_, o) = find(&it.output_fixes, id).ok_or(format!("Fix ID for fix {style} does not exist"))?;
            match (o.peratom, col) {
                (None, _) => return Err(format!("Fix {style} fix does not calculate per-atom values")),
                (Some(n), None) if n != 0 => return Err(format!("Fix {style} fix does not calculate a per-atom vector")),
                (Some(0), Some(_)) => return Err(format!("Fix {style} fix does not calculate a per-atom array")),
                (Some(n), Some(k)) if *k > n => return Err(format!("Fix {style} fix array is accessed out-of-range")),
                _ => {}
            }
            if o.peratom_freq > 0 && nevery % o.peratom_freq != 0 {
                return Err(format!("Fix for fix {style} not computed at compatible time"));
            }
            Ok(())
        }
        Input::Variable(name) => match it.vars.get(name) {
            None => Err(format!("Variable name for fix {style} does not exist")),
            Some(_) if !it.is_atom_variable(name) => Err(format!("Fix {style} variable is not atom-style variable")),
            Some(_) => Ok(()),
        },
    }
}

/// `fix ID group ave/atom Nevery Nrepeat Nfreq value ...` (`FixAveAtom::FixAveAtom`'s order of checks).
pub fn parse_ave_atom(it: &Interpreter, a: &Args, id: &str) -> Result<OutputFix, DeckError> {
    let illegal = |i: usize| DeckError::illegal("Illegal fix ave/atom command").at_word(i.min(a.len().saturating_sub(1)));
    if a.len() < 8 {
        return Err(illegal(a.len()));
    }
    let (nevery, nrepeat, nfreq) = (a.int(4)?, a.int(5)?, a.int(6)?);
    let mut inputs = Vec::new();
    let mut at = Vec::new();
    for (w, i) in expand(it, a, 7, a.len()) {
        let inp = match w.as_str() {
            "x" | "y" | "z" | "vx" | "vy" | "vz" | "fx" | "fy" | "fz" => Property::from_name(&w).map(Input::Attr),
            _ => reference(&w),
        };
        inputs.push(inp.ok_or_else(|| illegal(i))?);
        at.push(i);
    }
    if nevery <= 0 || nrepeat <= 0 || nfreq <= 0 || nfreq % nevery != 0 || nrepeat * nevery > nfreq {
        return Err(illegal(4));
    }
    for (inp, &i) in inputs.iter().zip(&at) {
        check(it, inp, "ave/atom", nevery).map_err(|m| DeckError::illegal(m).at_word(i))?;
    }
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let avg = AveAtom::new(nevery, nrepeat, nfreq, inputs.len(), step);
    Ok(OutputFix { id: id.to_string(), kind: OutputKind::AveAtom(AveAtomFix { group: a.word(2).to_string(), inputs, avg }) })
}

/// `fix ID group store/state N input ... [com yes|no]` (`FixStoreState::FixStoreState`): the attributes are
/// stored now, the computes, fixes and variables at the next run's setup.
pub fn parse_store_state(it: &mut Interpreter, a: &Args, id: &str) -> Result<OutputFix, DeckError> {
    let illegal = |i: usize| DeckError::illegal("Illegal fix store/state command").at_word(i.min(a.len().saturating_sub(1)));
    if a.len() < 6 {
        return Err(illegal(a.len()));
    }
    let nevery = a.int(4)?;
    if nevery < 0 {
        return Err(illegal(4));
    }
    let mut end = a.len();
    for i in 5..a.len() {
        if a.word(i) == "com" {
            end = i;
            break;
        }
    }
    let mut inputs = Vec::new();
    let mut at = Vec::new();
    for (w, i) in expand(it, a, 5, end) {
        let inp = match w.as_str() {
            "mol" | "q" | "mux" | "muy" | "muz" | "mu" | "angmomx" | "angmomy" | "angmomz" => {
                return Err(DeckError::illegal("Fix store/state for atom property that isn't allocated").at_word(i));
            }
            "xsu" | "ysu" | "zsu" => return Err(DeckError::unsupported(format!("fix store/state {w}")).at_word(i)),
            "proc" => None,
            _ => Property::from_name(&w).map(Input::Attr).or_else(|| reference(&w)),
        };
        inputs.push(inp.ok_or_else(|| illegal(i))?);
        at.push(i);
    }
    let mut i = end;
    let mut com = false;
    while i < a.len() {
        if a.word(i) != "com" || !a.has(i + 1) {
            return Err(illegal(i));
        }
        com = match a.word(i + 1) {
            "no" => false,
            "yes" => true,
            _ => return Err(illegal(i + 1)),
        };
        i += 2;
    }
    for (inp, &i) in inputs.iter().zip(&at) {
        check(it, inp, "store/state", nevery).map_err(|m| DeckError::illegal(m).at_word(i))?;
    }
    let group = a.word(2).to_string();
    let stored = store_columns(it, &inputs, &group, false, com)?;
    let mut f = StoreStateFix { group, store: StoreState::new(nevery, inputs.len()), inputs, com };
    store(&mut f, stored);
    Ok(OutputFix { id: id.to_string(), kind: OutputKind::StoreState(f) })
}

/// The values of `inp` for every atom in storage order (0 outside `groupbit` for a variable).
pub fn column(it: &mut Interpreter, inp: &Input, groupbit: u32) -> Result<Vec<f64>, DeckError> {
    let runtime = |e: crate::script::eval::EvalError| DeckError::runtime(e.to_string());
    let Some(sys) = it.sys.as_ref() else { return Ok(Vec::new()) };
    Ok(match inp {
        Input::Attr(p) => {
            let cx = super::compute_eval::ctx(sys, &it.regions);
            (0..sys.atoms.len()).map(|i| p.value(&cx, i)).collect()
        }
        Input::Compute { id, col } => it.env().peratom_column(id, *col).map_err(runtime)?,
        Input::Fix { id, col } => {
            let (fix, _) = find(&it.output_fixes, id).ok_or_else(|| DeckError::runtime(format!("Could not find fix ID {id}")))?;
            let v = fix.peratom_values().ok_or_else(|| DeckError::runtime(format!("Fix {id} does not calculate per-atom values")))?;
            v.column(&sys.atoms.tag, col.map_or(0, |k| k - 1))
        }
        Input::Variable(name) => it.env().atom_values(name, groupbit).map_err(runtime)?,
    })
}

/// The atoms' tags and which of them are in `group`.
fn atoms_of(it: &Interpreter, group: &str) -> (Vec<i64>, Vec<bool>, u32) {
    let Some(sys) = it.sys.as_ref() else { return (Vec::new(), Vec::new(), 0) };
    let bit = sys.group_bit(group).unwrap_or(0);
    (sys.atoms.tag.clone(), sys.atoms.mask.iter().map(|m| m & bit != 0).collect(), bit)
}

/// `FixStoreState::end_of_step`'s values: the attributes (`cfv` false: only them, at the definition) and, from
/// the first run's setup on, the computes, fixes and variables.
/// With `com`, the unwrapped coordinates are taken relative to the group's centre of mass (`pack_xu`'s
/// `vbuf[n] -= cm[0]`), which `end_of_step` computes first, as `Group::xcm` does.
fn store_columns(it: &mut Interpreter, inputs: &[Input], group: &str, cfv: bool, com: bool) -> Result<Stored, DeckError> {
    let (tags, selected, bit) = atoms_of(it, group);
    let cm = if com { it.sys.as_ref().map(|s| group_xcm(s, bit)) } else { None };
    let mut cols = Vec::with_capacity(inputs.len());
    for inp in inputs {
        let mut c = if inp.cfv() && !cfv { None } else { Some(column(it, inp, bit)?) };
        if let (Some(cm), Some(c), Input::Attr(Property::Xu(k))) = (cm, c.as_mut(), inp) {
            for (v, _) in c.iter_mut().zip(&selected).filter(|(_, &s)| s) {
                *v -= cm[*k];
            }
        }
        cols.push(c);
    }
    Ok(Stored { tags, selected, cols })
}

/// `Group::xcm` after `Group::mass`: the mass-weighted sum of the unwrapped positions over the group, in atom
/// order, divided by the group's mass (left as the sum, 0, for a group without mass, as LAMMPS leaves it).
fn group_xcm(sys: &crate::engine::system::System, bit: u32) -> [f64; 3] {
    let a = &sys.atoms;
    let members = || (0..a.len()).filter(|&i| a.mask[i] & bit != 0);
    let masstotal: f64 = members().map(|i| a.rmass[i]).sum();
    let mut cm = [0.0; 3];
    for i in members() {
        let u = sys.domain.unmap(&a.x[i], &a.image[i]);
        for k in 0..3 {
            cm[k] += u[k] * a.rmass[i];
        }
    }
    if masstotal > 0.0 {
        cm.iter_mut().for_each(|c| *c /= masstotal);
    }
    cm
}

struct Stored {
    tags: Vec<i64>,
    selected: Vec<bool>,
    cols: Vec<Option<Vec<f64>>>,
}

/// Stores the values: atoms outside the group get 0 for an attribute or a variable and keep what they had for a
/// compute or fix.
fn store(f: &mut StoreStateFix, s: Stored) {
    f.store.values.align(&s.tags);
    for (m, (inp, c)) in f.inputs.iter().zip(s.cols).enumerate() {
        let Some(c) = c else { continue };
        let others = match inp {
            Input::Compute { .. } | Input::Fix { .. } => None,
            _ => Some(0.0),
        };
        f.store.values.set(m, &c, &s.selected, others);
    }
}

/// Fix `k`'s setup and end_of_step, for the per-atom fixes (`setup`: `Modify::setup`, where ave/atom samples
/// as at an end of step and store/state stores its computes, fixes and variables the first time).
pub fn end_of_step(it: &mut Interpreter, k: usize, setup: bool) -> Result<(), DeckError> {
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    match &it.output_fixes[k].kind {
        OutputKind::AveAtom(a) => {
            match a.avg.clock.due(step) {
                Err(_) => return Err(DeckError::runtime("Invalid timestep reset for fix ave/atom")),
                Ok(false) => return Ok(()),
                Ok(true) => {}
            }
            let (inputs, group) = (a.inputs.clone(), a.group.clone());
            let (tags, selected, bit) = atoms_of(it, &group);
            let mut cols = Vec::with_capacity(inputs.len());
            for inp in &inputs {
                cols.push(column(it, inp, bit)?);
            }
            let OutputKind::AveAtom(a) = &mut it.output_fixes[k].kind else { return Ok(()) };
            a.avg.begin_sample(&tags);
            for (m, c) in cols.iter().enumerate() {
                a.avg.values.add(m, c, &selected);
            }
            a.avg.end_sample(step);
        }
        OutputKind::StoreState(s) if (setup && s.store.first) || (!setup && s.store.due(step)) => {
            let (inputs, group, com) = (s.inputs.clone(), s.group.clone(), s.com);
            let stored = store_columns(it, &inputs, &group, true, com)?;
            let OutputKind::StoreState(f) = &mut it.output_fixes[k].kind else { return Ok(()) };
            store(f, stored);
            f.store.first = false;
        }
        _ => {}
    }
    Ok(())
}

/// `Modify::addstep_compute`: whether fix `f` evaluates its inputs at `step`.
pub fn may_invoke_at(f: &OutputKind, step: i64) -> bool {
    match f {
        OutputKind::AveAtom(a) => a.avg.clock.nvalid == step,
        OutputKind::StoreState(s) => s.store.due(step) || s.store.first,
        _ => false,
    }
}
