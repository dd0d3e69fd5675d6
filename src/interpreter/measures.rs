//! What a deck measures, as `sablier check` lists it in a scene's plan: each dump (style, atoms, columns, when it
//! writes), each compute (what it computes and who invokes it how often), how often each fix acts, and the thermo
//! line. LAMMPS has no such report; the timings follow `Output::setup` / `Output::write` (dumps, thermo) and the
//! consumers' own steps.

use crate::engine::compute::{Compute, ComputeKind};
use crate::engine::fixes::{FixKind, Hooks};
use crate::outputs::dump::{DumpCustom, Reference, Sort, Style};

use super::Interpreter;

/// When a dump writes, in words.
fn dump_when(d: &DumpCustom) -> String {
    let mut w = match &d.every_var {
        Some(v) => format!("at the steps v_{} gives", v),
        None => format!("every {} steps", d.every),
    };
    if d.first {
        w.push_str(", and at the first run's setup");
    }
    if let Some(s) = d.delay {
        w.push_str(&format!(", none before step {}", s));
    }
    w
}

/// One dump: `dump ID style of group G, when -> file (columns); sorting, thresholds, file settings`.
pub fn dump_line(d: &DumpCustom) -> String {
    let columns = match d.style {
        Style::Xyz => "element x y z".to_string(),
        _ => d.columns.clone(),
    };
    let mut s = format!("dump {} {} of group {}, {} -> {} ({})", d.id, d.style.name(), d.group, dump_when(d), d.file, columns);
    let mut notes = Vec::new();
    if d.file.contains('*') {
        notes.push("one file per snapshot".to_string());
    }
    if d.file.ends_with(".gz") {
        notes.push("gzipped".to_string());
    }
    match d.sort {
        Sort::Off => {}
        Sort::Id => notes.push("sorted by atom ID".to_string()),
        Sort::Column { col, descending } => notes.push(format!("sorted by value {} {}", col + 1, if descending { "descending" } else { "ascending" })),
    }
    if let Some(r) = &d.region {
        notes.push(format!("only atoms in region {}", r));
    }
    for t in &d.thresh {
        let op = t.op.symbol();
        let r = match &t.reference {
            Reference::Value(v) => v.to_string(),
            Reference::Last { .. } => "its value at the previous snapshot".to_string(),
        };
        notes.push(format!("only atoms with {} {} {}", t.word, op, r));
    }
    for (on, what) in [(!d.header, "no headers"), (d.units, "units in each file"), (d.time, "the time in each header"), (d.append, "appended to the file")] {
        if on {
            notes.push(what.to_string());
        }
    }
    if !notes.is_empty() {
        s.push_str("; ");
        s.push_str(&notes.join(", "));
    }
    s
}

/// What a compute produces, in words.
fn compute_what(c: &Compute) -> String {
    match &c.kind {
        ComputeKind::Ke => "translational kinetic energy, a scalar".into(),
        ComputeKind::ErotateSphere => "rotational kinetic energy of the spheres, a scalar".into(),
        ComputeKind::Temp(_) => "temperature, a scalar, and the kinetic energy tensor, a 6-vector".into(),
        ComputeKind::KeAtom => "kinetic energy per atom".into(),
        ComputeKind::ErotateSphereAtom => "rotational kinetic energy per atom".into(),
        ComputeKind::PeAtom => "potential energy per atom (0: granular pairs tally none)".into(),
        ComputeKind::ContactAtom => "number of contacts per atom".into(),
        ComputeKind::CoordAtom(k) => format!("coordination number per atom within {}, {} type range(s)", k.cutoff, k.ranges.len()),
        ComputeKind::Pressure(_) => "pressure, a scalar, and the pressure tensor, a 6-vector".into(),
        ComputeKind::StressAtom(_) => "stress times volume per atom, 6 columns".into(),
        ComputeKind::Reduce(r) => format!("{:?} over the atoms of {} input(s)", r.mode, r.inputs.len()).to_lowercase(),
        _ => {
            let sh = c.shape();
            let mut parts = Vec::new();
            if sh.scalar {
                parts.push("a global scalar".to_string());
            }
            if sh.vector > 0 {
                parts.push(format!("a global {}-vector", sh.vector));
            }
            match sh.peratom {
                Some(0) => parts.push("a per-atom vector".into()),
                Some(n) => parts.push(format!("{} per-atom columns", n)),
                None => {}
            }
            match sh.local {
                Some(0) => parts.push("a row per listed pair".into()),
                Some(n) => parts.push(format!("{} columns per listed pair", n)),
                None => {}
            }
            parts.join(", ")
        }
    }
}

/// Whether `word` (a column, keyword or input such as `c_ID[2]`) reads compute `id`.
fn reads(word: &str, id: &str) -> bool {
    word.strip_prefix("c_").is_some_and(|r| r == id || r.strip_prefix(id).is_some_and(|t| t.starts_with('[')))
}

/// One compute: what it computes, and who invokes it how often (dumps, thermo, other computes, variables).
pub fn compute_line(it: &Interpreter, c: &Compute) -> String {
    let mut by = Vec::new();
    for d in it.dumps.iter().filter(|d| d.extra.iter().any(|w| reads(w, &c.id))) {
        by.push(format!("dump {} ({})", d.id, dump_when(d)));
    }
    if it.thermo.columns.iter().any(|k| reads(&k.keyword, &c.id)) {
        by.push(format!("thermo ({})", thermo_when(it)));
    }
    for o in &it.computes {
        let uses = match &o.kind {
            ComputeKind::Reduce(r) => r.inputs.iter().any(|i| matches!(i, crate::engine::compute::reduce::ReduceInput::Compute { id, .. } if *id == c.id)),
            ComputeKind::Pressure(p) => p.temp.as_deref() == Some(c.id.as_str()),
            ComputeKind::StressAtom(p) => p.temp.as_deref() == Some(c.id.as_str()),
            _ => false,
        };
        if uses {
            by.push(format!("compute {} (whenever it is invoked)", o.id));
        }
    }
    let needle = format!("c_{}", c.id);
    for name in it.vars.names() {
        let text = match it.vars.get(name) {
            Some(super::variables::VarStyle::Equal { text, .. } | super::variables::VarStyle::Atom { text, .. }) => text,
            _ => continue,
        };
        if text.match_indices(&needle).any(|(k, _)| !text[k + needle.len()..].starts_with(|ch: char| ch.is_alphanumeric() || ch == '_')) {
            by.push(format!("variable {} (whenever it is evaluated)", name));
        }
    }
    let by = if by.is_empty() { "nothing reads it: never invoked".to_string() } else { format!("invoked by {}", by.join(", ")) };
    format!("compute {} of group {}: {}; {}", c.id, c.group, compute_what(c), by)
}

/// When thermo prints (`Output::setup`: every N steps and the last step of each run; 0 only the first and last).
fn thermo_when(it: &Interpreter) -> String {
    match it.thermo.every {
        0 => "at each run's first and last step".to_string(),
        n => format!("every {} steps and at each run's first and last step", n),
    }
}

/// The thermo line: when, and its keywords.
pub fn thermo_line(it: &Interpreter) -> String {
    format!("thermo {}: {}", thermo_when(it), it.thermo.columns.iter().map(|c| c.keyword.clone()).collect::<Vec<_>>().join(" "))
}

/// How often a fix acts, for the fixes whose description does not already say it (pour, balance, deform and the
/// dynamic groups give their own periods): every step, at its hooks (`FixKind::setmask`, LAMMPS's `setmask`).
pub fn fix_when(kind: &FixKind) -> Option<String> {
    if matches!(kind, FixKind::Pour(_) | FixKind::Balance(_) | FixKind::Deform(_) | FixKind::GroupDynamic(_)) {
        return None;
    }
    let mask = kind.setmask();
    let names = [
        (Hooks::INITIAL_INTEGRATE, "initial_integrate"),
        (Hooks::POST_INTEGRATE, "post_integrate"),
        (Hooks::PRE_EXCHANGE, "pre_exchange"),
        (Hooks::PRE_NEIGHBOR, "pre_neighbor"),
        (Hooks::POST_FORCE, "post_force"),
        (Hooks::FINAL_INTEGRATE, "final_integrate"),
        (Hooks::END_OF_STEP, "end_of_step"),
    ];
    let hooks: Vec<&str> = names.iter().filter(|(h, _)| mask.has(*h)).map(|(_, n)| *n).collect();
    Some(format!("every step, at {}", hooks.join(" and ")))
}
