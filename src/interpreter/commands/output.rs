//! Output commands: dump, dump_modify, undump, write_dump, thermo, thermo_style, thermo_modify
//! (`src/output.cpp`, `dump_custom.cpp`, `thermo.cpp`).

use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;
use crate::outputs::dump::{DumpCustom, Field};
use crate::outputs::thermo::{self, column};

/// Dump styles sablier writes: `dump` accepts these and no others (`sablier list` prints them).
pub const DUMP_STYLES: &[&str] = &["atom", "custom", "local", "xyz"];

pub fn dump(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(6)?;
    if it.sys.is_none() {
        return Err(DeckError::illegal("Dump command before simulation box is defined").at_word(0));
    }
    let id = a.word(1).to_string();
    if it.dumps.iter().any(|d| d.id == id) {
        return Err(DeckError::illegal(format!("Reuse of dump ID '{}'", id)).at_word(1));
    }
    let d = new_dump(it, a, id.clone(), Layout { group: 2, every: Some(4), file: 5, end: a.len() })?;
    if let Some(loc) = it.word_location(5) {
        it.dump_sites.insert(id, loc);
    }
    it.dumps.push(d);
    Ok(())
}

/// Where a dump's words are: `dump ID group style N file args` or `write_dump group style file args [modify ...]`
/// (which has no N and writes once).
struct Layout {
    group: usize,
    every: Option<usize>,
    file: usize,
    end: usize,
}

/// A dump from its command's words (`Dump::Dump` and the style's constructor).
fn new_dump(it: &Interpreter, a: &Args, id: String, at: Layout) -> Result<DumpCustom, DeckError> {
    let group = a.word(at.group).to_string();
    if it.sys.as_ref().and_then(|s| s.group_bit(&group)).is_none() {
        return Err(DeckError::illegal("Could not find dump group ID").at_word(at.group));
    }
    let style = at.group + 1;
    if !DUMP_STYLES.contains(&a.word(style)) {
        return Err(DeckError::unsupported(format!("dump style {}", a.word(style))).at_word(style).with_help(format!("sablier writes dump {}", DUMP_STYLES.join(", "))));
    }
    let every = match at.every {
        Some(i) => {
            let n = a.int(i)?;
            if n <= 0 {
                return Err(DeckError::illegal("Illegal dump command").at_word(i));
            }
            n
        }
        None => 1,
    };
    let given = a.word(at.file);
    // LAMMPS's Debian build pipes `.gz` dumps through gzip (`-DLAMMPS_GZIP`); zstd and binary it has not.
    if given.ends_with(".zst") || given.ends_with(".bin") {
        return Err(DeckError::unsupported(format!("dump file name {} (zstd or binary)", given)).at_word(at.file));
    }
    // A `%` names one file per processor (per cluster with `fileper`/`nfile`) after its rank: serially the one
    // file of processor 0 (`Dump::Dump`'s `multiname`).
    let multiproc = given.contains('%');
    let file = given.replacen('%', "0", 1);
    let fields_at = at.file + 1;
    let mut d = match a.word(style) {
        "local" => dump_local(it, a, id, group, every, file, fields_at, at.end),
        "atom" | "xyz" => {
            if at.end != fields_at {
                let w = if a.word(style) == "atom" { "Illegal dump atom command" } else { "Illegal dump xyz command" };
                return Err(DeckError::illegal(w).at_word(fields_at));
            }
            Ok(if a.word(style) == "atom" { DumpCustom::new_atom(id, group, every, file) } else { DumpCustom::new_xyz(id, group, every, file) })
        }
        _ => dump_custom(it, a, id, group, every, file, fields_at, at.end),
    }?;
    d.multiproc = multiproc;
    Ok(d)
}

/// `dump custom` attributes of other atom styles: with `atom_style sphere` (the only one sablier has) LAMMPS refuses
/// them as unallocated.
const NOT_IN_SPHERE: &[&str] = &["mol", "q", "mux", "muy", "muz", "mu", "angmomx", "angmomy", "angmomz"];

/// `dump ID group custom N file field ...` (`DumpCustom::parse_fields`): the per-atom attributes, `c_ID`,
/// `c_ID[N]` (wildcards expanded) and `v_name` of atom-style variables.
#[allow(clippy::too_many_arguments)]
fn dump_custom(it: &Interpreter, a: &Args, id: String, group: String, every: i64, file: String, from: usize, end: usize) -> Result<DumpCustom, DeckError> {
    if end <= from {
        return Err(DeckError::illegal("Illegal dump custom command").at_word(from - 1).with_help("list the per-atom fields after the file name"));
    }
    let mut fields = Vec::new();
    let mut extra = Vec::new();
    let mut words = Vec::new();
    // `DumpCustom`'s constructor expands `c_ID[*]`, `f_ID[*]` and the ranges `[i*j]` (`utils::expand_args`, mode 1).
    for (w, i) in crate::interpreter::wildcards::expand_words(it, a, from, end, crate::interpreter::wildcards::Mode::Vector)? {
        if let Some(f) = Field::parse(&w) {
            fields.push(f);
        } else if NOT_IN_SPHERE.contains(&w.as_str()) {
            return Err(DeckError::illegal("Dumping an atom property that isn't allocated").at_word(i).with_help(format!("atom_style sphere stores no {}", w)));
        } else if let Some(src) = crate::interpreter::compute_eval::AtomSource::parse(&w) {
            dump_source_check(it, &src).map_err(|m| DeckError::illegal(m).at_word(i))?;
            fields.push(Field::Extra(extra.len()));
            extra.push(w.clone());
        } else {
            let mut e = DeckError::illegal(format!("Invalid attribute {} in dump custom command", a.word(i))).at_word(i);
            if let Some(h) = crate::interpreter::error::did_you_mean(a.word(i), Field::NAMES.iter().copied()) {
                e = e.with_help(h);
            }
            return Err(e);
        }
        words.push(w);
    }
    let mut d = DumpCustom::new(id, group, every, file, fields, words.join(" "));
    d.extra = extra;
    Ok(d)
}

/// `dump ID group local N file value ...` (`DumpLocal::parse_fields`): `index` and the columns of local computes,
/// `c_ID` of a local vector or `c_ID[N]` of an array's column (wildcards `[*]`, `[i*]`, `[*j]`, `[i*j]` expanded).
#[allow(clippy::too_many_arguments)]
fn dump_local(it: &Interpreter, a: &Args, id: String, group: String, every: i64, file: String, from: usize, end: usize) -> Result<DumpCustom, DeckError> {
    if end <= from {
        return Err(DeckError::illegal("No dump local arguments specified").at_word(from - 1));
    }
    let (mut fields, mut extra, mut words) = (Vec::new(), Vec::new(), Vec::new());
    // DumpLocal's constructor expands wildcards as the per-atom commands do (`utils::expand_args`, mode 1).
    let expanded = crate::interpreter::wildcards::expand_words(it, a, from, end, crate::interpreter::wildcards::Mode::Vector)?;
    for (w, i) in expanded {
        if w == "index" {
            fields.push(Field::Index);
        } else if w.starts_with("f_") {
            return Err(DeckError::unsupported(format!("dump local column {} (no sablier fix has local values)", w)).at_word(i));
        } else if let Some(crate::interpreter::compute_eval::AtomSource::Compute { id: cid, col }) = crate::interpreter::compute_eval::AtomSource::parse(&w) {
            let Some(c) = it.computes.iter().find(|c| c.id == cid) else {
                return Err(DeckError::illegal("Could not find dump local compute ID").at_word(i));
            };
            let msg = match (c.shape().local, col) {
                (None, _) => Some("Dump local compute does not compute local info"),
                (Some(n), None) if n > 0 => Some("Dump local compute does not calculate local vector"),
                (Some(0), Some(_)) => Some("Dump local compute does not calculate local array"),
                (Some(n), Some(k)) if k == 0 || k > n => Some("Dump local compute vector is accessed out-of-range"),
                _ => None,
            };
            if let Some(m) = msg {
                return Err(DeckError::illegal(m).at_word(i));
            }
            fields.push(Field::Extra(extra.len()));
            extra.push(w.clone());
        } else {
            return Err(DeckError::illegal("Invalid attribute in dump local command").at_word(i));
        }
        words.push(w);
    }
    if extra.is_empty() {
        return Err(DeckError::illegal("Dump local attributes contain no compute or fix").at_word(from));
    }
    let mut d = DumpCustom::new(id, group, every, file, fields, words.join(" "));
    d.extra = extra;
    d.local = true;
    d.style = crate::outputs::dump::Style::Local;
    Ok(d)
}

/// `DumpCustom::parse_fields`'s checks of a `c_ID`, `c_ID[N]` or `v_name` column.
fn dump_source_check(it: &Interpreter, src: &crate::interpreter::compute_eval::AtomSource) -> Result<(), String> {
    use crate::interpreter::compute_eval::{peratom_problem, AtomSource, PeratomProblem};
    match src {
        AtomSource::Compute { id, col } => match peratom_problem(&it.computes, id, *col) {
            None => Ok(()),
            Some(PeratomProblem::Missing) => Err(format!("Could not find dump custom compute ID: {}", id)),
            Some(PeratomProblem::NotPeratom) => Err(format!("Dump custom compute {} does not compute per-atom info", id)),
            Some(PeratomProblem::NotVector) => Err(format!("Dump custom compute {} does not calculate per-atom vector", id)),
            Some(PeratomProblem::NotArray) => Err(format!("Dump custom compute {} does not calculate per-atom array", id)),
            Some(PeratomProblem::OutOfRange) => Err(format!("Dump custom compute {} vector is accessed out-of-range", id)),
        },
        AtomSource::Fix { id, col } => {
            let (_, o) = crate::interpreter::output_fixes::find(&it.output_fixes, id).ok_or_else(|| format!("Could not find dump custom fix ID: {}", id))?;
            match (o.peratom, col) {
                (None, _) => Err(format!("Dump custom fix {} does not compute per-atom info", id)),
                (Some(n), None) if n > 0 => Err(format!("Dump custom fix {} does not compute per-atom vector", id)),
                (Some(0), Some(_)) => Err(format!("Dump custom fix {} does not compute per-atom array", id)),
                (Some(n), Some(k)) if *k == 0 || *k > n => Err(format!("Dump custom fix {} vector is accessed out-of-range", id)),
                _ => Ok(()),
            }
        }
        AtomSource::Variable(name) => match it.vars.get(name) {
            None => Err(format!("Could not find dump custom variable name {}", name)),
            Some(_) if !it.is_atom_variable(name) => Err(format!("Dump custom variable {} is not atom-style variable", name)),
            _ => Ok(()),
        },
    }
}

/// dump_modify keywords handled below.
pub const DUMP_MODIFY_OURS: &[&str] = &["append", "buffer", "delay", "element", "every", "fileper", "first", "flush", "format", "header", "image", "label", "maxfiles", "nfile", "pad", "pbc", "refresh", "region", "scale", "sort", "thresh", "time", "units"];
/// dump_modify keywords of LAMMPS 29Sep2021's other dump styles (xtc, dcd, netcdf, molfile, h5md, image),
/// which sablier does not have: for the styles it has these are "Illegal dump_modify command", as in LAMMPS,
/// with a help line naming the style that takes them.
const DUMP_MODIFY_OTHER_STYLES: &[(&str, &str)] = &[("precision", "xtc"), ("sfactor", "xtc"), ("tfactor", "xtc"), ("unwrap", "xtc, dcd, molfile or h5md"), ("thermo", "netcdf")];

pub fn dump_modify(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    let id = a.word(1);
    let Some(k) = it.dumps.iter().position(|d| d.id == id) else {
        return Err(DeckError::illegal("Could not find dump_modify ID").at_word(1));
    };
    let mut d = std::mem::replace(&mut it.dumps[k], DumpCustom::new(String::new(), String::new(), 1, String::new(), Vec::new(), String::new()));
    let r = modify_dump(it, &mut d, a, 2, a.len());
    it.dumps[k] = d;
    r
}

/// The `dump_modify` keywords from word `from` to `end` (`Dump::modify_params`, then the style's
/// `modify_param`: a keyword the style does not take is "Illegal dump_modify command", as there).
fn modify_dump(it: &Interpreter, d: &mut DumpCustom, a: &Args, from: usize, end: usize) -> Result<(), DeckError> {
    use crate::engine::comparison::Comparison;
    use crate::outputs::dump::{Reference, Sort, Style, Thresh};
    let illegal = |i: usize| DeckError::illegal("Illegal dump_modify command").at_word(i.min(a.len().saturating_sub(1)));
    let yes_no = |i: usize| -> Result<bool, DeckError> {
        match (i < end).then(|| a.word(i)) {
            Some("yes") => Ok(true),
            Some("no") => Ok(false),
            _ => Err(illegal(i)),
        }
    };
    let mut i = from;
    while i < end {
        match a.word(i) {
            "format" => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                let templated = matches!(d.style, Style::Atom | Style::Xyz);
                match a.word(i + 1) {
                    "none" => {
                        d.format_line = None;
                        d.format_float = None;
                        d.format_int = None;
                        d.format_column.iter_mut().for_each(|c| *c = None);
                        i += 2;
                        continue;
                    }
                    _ if i + 2 >= end => return Err(illegal(i + 1)),
                    "line" => d.format_line = Some(a.word(i + 2).to_string()),
                    _ if templated => return Err(illegal(i + 1)),
                    "float" => d.format_float = Some(a.word(i + 2).to_string()),
                    "int" => {
                        if !a.word(i + 2).contains('d') {
                            return Err(DeckError::illegal("Dump_modify int format does not contain d character").at_word(i + 2));
                        }
                        d.format_int = Some(a.word(i + 2).to_string());
                    }
                    w => {
                        let n: usize = w.parse().map_err(|_| illegal(i + 1))?;
                        if n == 0 || n > d.format_column.len() {
                            return Err(illegal(i + 1));
                        }
                        d.format_column[n - 1] = Some(a.word(i + 2).to_string());
                    }
                }
                // Validate the formats now so a bad one fails at the command, not mid-run.
                for f in d.format_float.iter().chain(d.format_int.iter()) {
                    if !f.contains('%') {
                        return Err(DeckError::illegal(format!("Invalid dump_modify format '{}'", f)).at_word(i + 2));
                    }
                }
                i += 3;
            }
            "sort" => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                d.sort = match a.word(i + 1) {
                    "id" if d.local => return Err(DeckError::illegal("Dump local cannot sort by atom ID").at_word(i + 1)),
                    "id" => Sort::Id,
                    "off" => Sort::Off,
                    _ if d.local => return Err(DeckError::unsupported(format!("dump_modify sort {} of a dump local", a.word(i + 1))).at_word(i + 1)),
                    _ => {
                        let n = a.int(i + 1)?;
                        if n == 0 {
                            return Err(illegal(i + 1));
                        }
                        let col = n.unsigned_abs() as usize;
                        // `Dump::init`'s check, made here where the column count is already known.
                        if col > d.size_one() {
                            return Err(DeckError::illegal("Dump sort column is invalid").at_word(i + 1));
                        }
                        Sort::Column { col: col - 1, descending: n < 0 }
                    }
                };
                i += 2;
            }
            "first" => {
                d.first = yes_no(i + 1)?;
                i += 2;
            }
            "header" => {
                d.header = yes_no(i + 1)?;
                i += 2;
            }
            "units" => {
                d.units = yes_no(i + 1)?;
                i += 2;
            }
            "time" => {
                d.time = yes_no(i + 1)?;
                i += 2;
            }
            "append" => {
                d.append = yes_no(i + 1)?;
                i += 2;
            }
            "flush" => {
                yes_no(i + 1)?;
                i += 2;
            }
            "scale" | "image" if d.style == Style::Atom => {
                let on = yes_no(i + 1)?;
                if a.word(i) == "scale" {
                    d.scale = on;
                } else {
                    d.image = on;
                }
                d.atom_columns();
                i += 2;
            }
            "delay" => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                let n = a.int(i + 1)?;
                d.delay = (n >= 0).then_some(n);
                i += 2;
            }
            "pad" => {
                let p = a.int(i + 1)?;
                if p < 0 {
                    return Err(illegal(i + 1));
                }
                d.pad = p as usize;
                i += 2;
            }
            "every" => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                if let Some(name) = a.word(i + 1).strip_prefix("v_") {
                    d.every_var = Some(name.to_string());
                    d.next_var = None;
                    d.every = 0;
                } else {
                    let n = a.int(i + 1)?;
                    if n <= 0 {
                        return Err(illegal(i + 1));
                    }
                    d.every = n;
                    d.every_var = None;
                }
                i += 2;
            }
            "element" if matches!(d.style, Style::Custom | Style::Xyz) => {
                let ntypes = it.sys.as_ref().map_or(0, |s| s.ntypes);
                if end - i < ntypes + 1 {
                    let m = if d.style == Style::Xyz { "Dump modify element names do not match atom types" } else { "Number of dump_modify element names does not match number of atom types" };
                    return Err(DeckError::illegal(m).at_word(i));
                }
                d.typenames = Some((1..=ntypes).map(|t| a.word(i + t).to_string()).collect());
                i += ntypes + 1;
            }
            "region" if d.style == Style::Custom => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                d.region = match a.word(i + 1) {
                    "none" => None,
                    r if it.regions.iter().any(|g| g.id == r) => Some(r.to_string()),
                    _ => return Err(DeckError::illegal(format!("Dump_modify region ID {} does not exist", a.word(i + 1))).at_word(i + 1)),
                };
                i += 2;
            }
            "thresh" if d.style == Style::Custom => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                if a.word(i + 1) == "none" {
                    d.thresh.clear();
                    i += 2;
                    continue;
                }
                if i + 3 >= end {
                    return Err(illegal(i));
                }
                let w = a.word(i + 1);
                let field = match Field::parse(w) {
                    Some(f) => f,
                    None => match crate::interpreter::compute_eval::AtomSource::parse(w) {
                        Some(src) if !w.starts_with("f_") => {
                            dump_source_check(it, &src).map_err(|m| DeckError::illegal(m.replace("Dump custom", "Dump modify")).at_word(i + 1))?;
                            d.extra.push(w.to_string());
                            Field::Extra(d.extra.len() - 1)
                        }
                        _ if w.starts_with("f_") => return Err(DeckError::unsupported(format!("dump_modify thresh {} (fix values)", w)).at_word(i + 1)),
                        _ => return Err(DeckError::illegal("Invalid attribute in dump modify command").at_word(i + 1)),
                    },
                };
                let op = Comparison::parse(a.word(i + 2)).ok_or_else(|| DeckError::illegal("Invalid dump_modify thresh operator").at_word(i + 2))?;
                let reference = if a.word(i + 3) == "LAST" {
                    // LAMMPS 29Sep2021 files a LAST threshold's store under the index of the count of LAST
                    // thresholds (`thresh_last[nthreshlast]`), not under its own: after a threshold on a number,
                    // that earlier threshold is turned into a LAST one and this one reads uninitialized memory.
                    if d.thresh.iter().any(|t| matches!(t.reference, Reference::Value(_))) {
                        return Err(DeckError::unsupported("dump_modify thresh ... LAST after a threshold on a number")
                            .at_word(i + 3)
                            .with_help("LAMMPS 29Sep2021 mixes up the two thresholds' stores (its result is undefined): give the LAST thresholds first"));
                    }
                    Reference::Last { values: Default::default(), first: true }
                } else {
                    Reference::Value(a.num(i + 3)?)
                };
                d.thresh.push(Thresh { field, word: w.to_string(), op, reference });
                i += 4;
            }
            "buffer" => {
                // Serially there is nothing to gather: LAMMPS's buffering changes how processors send their lines
                // to the writer, not the bytes (every style here allows it, `buffer_allow`).
                yes_no(i + 1)?;
                i += 2;
            }
            kw @ ("fileper" | "nfile") => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                if !d.multiproc {
                    return Err(DeckError::illegal(format!("Cannot use dump_modify {} without % in dump file name", kw)).at_word(i));
                }
                // One processor makes one cluster, whatever N: the file keeps the name `%` -> 0.
                if a.int(i + 1)? <= 0 {
                    return Err(illegal(i + 1));
                }
                i += 2;
            }
            "maxfiles" => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                if !d.file.contains('*') {
                    return Err(DeckError::illegal("Cannot use dump_modify maxfiles without * in dump file name").at_word(i));
                }
                let n = a.int(i + 1)?;
                if n == 0 {
                    return Err(illegal(i + 1));
                }
                // A negative count keeps every file; a new count forgets the files counted so far.
                d.set_maxfiles((n > 0).then_some(n as usize));
                i += 2;
            }
            "pbc" => {
                d.pbc = yes_no(i + 1)?;
                i += 2;
            }
            "label" if d.style == Style::Local => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                d.label = a.word(i + 1).to_string();
                i += 2;
            }
            "refresh" if d.style == Style::Custom => {
                if i + 1 >= end {
                    return Err(illegal(i));
                }
                // `c_ID` without brackets; LAMMPS finds the compute at each init and calls its `refresh` after
                // each snapshot. Only compute displace/atom does anything there, and sablier has not that compute,
                // so for the computes it has this is LAMMPS's no-op, the ID checked as LAMMPS checks it.
                let id = a.word(i + 1).strip_prefix("c_").filter(|id| !id.is_empty() && !id.contains('[')).ok_or_else(|| illegal(i + 1))?;
                if d.refresh.is_some() {
                    return Err(DeckError::illegal("Dump_modify can only have one refresh").at_word(i));
                }
                d.refresh = Some(id.to_string());
                i += 2;
            }
            other => {
                let mut e = illegal(i);
                if let Some((_, style)) = DUMP_MODIFY_OTHER_STYLES.iter().find(|(k, _)| *k == other) {
                    e = e.with_help(format!("dump_modify {} is for dump {}, which sablier does not have", other, style)).lammps_too();
                } else if !DUMP_MODIFY_OURS.contains(&other) {
                    if let Some(h) = crate::interpreter::error::did_you_mean(other, DUMP_MODIFY_OURS.iter().copied()) {
                        e = e.with_help(h);
                    }
                } else {
                    e = e.with_help(format!("dump {} takes no dump_modify {}", d.style.name(), other)).lammps_too();
                }
                return Err(e);
            }
        }
    }
    Ok(())
}

/// `write_dump group style file args [modify keyword value ...]` (`WriteDump::command`): one snapshot now, from a
/// dump made for it and then deleted.
pub fn write_dump(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() < 4 {
        return Err(DeckError::illegal("Illegal write_dump command").at_word(0));
    }
    if it.sys.is_none() {
        return Err(DeckError::illegal("Write_dump command before simulation box is defined").at_word(0));
    }
    let modify = (1..a.len()).find(|&k| a.word(k) == "modify").unwrap_or(a.len());
    let mut d = new_dump(it, a, "WRITE_DUMP".into(), Layout { group: 1, every: None, file: 3, end: modify })?;
    if modify < a.len() {
        if modify + 1 == a.len() {
            return Err(DeckError::illegal("Illegal dump_modify command").at_word(modify));
        }
        modify_dump(it, &mut d, a, modify + 1, a.len())?;
    }
    if it.clock.started.is_none() {
        it.warn("Calling write_dump before a full system init.");
    }
    if it.check_only() {
        return Ok(());
    }
    d.init().map_err(|e| DeckError::runtime(e.to_string()).at_word(3))?;
    let r = crate::interpreter::run::write_dump_now(it, &mut d);
    d.close();
    r.map_err(|e| it.err_at(3, e))
}

pub fn undump(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    let before = it.dumps.len();
    let id = a.word(1);
    if let Some(d) = it.dumps.iter_mut().find(|d| d.id == id) {
        d.close();
    }
    it.dumps.retain(|d| d.id != id);
    if it.dumps.len() == before {
        return Err(DeckError::illegal("Could not find undump ID").at_word(1));
    }
    Ok(())
}

pub fn thermo(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    if a.word(1).starts_with("v_") {
        return Err(DeckError::unsupported("thermo with a variable interval").at_word(1));
    }
    let n = a.int(1)?;
    if n < 0 {
        return Err(a.illegal(1));
    }
    it.thermo.every = n;
    Ok(())
}

pub fn thermo_style(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    match a.word(1) {
        "one" => {
            if a.len() != 2 {
                return Err(a.illegal(2));
            }
            it.thermo.style_one = true;
            it.thermo.columns = thermo::one_columns(false);
        }
        "custom" => {
            a.require(3)?;
            let mut cols = Vec::new();
            // `Thermo`'s constructor expands `c_ID[*]`, `f_ID[*]` and the ranges `[i*j]` (`utils::expand_args`,
            // mode 0: a global vector's elements before an array's columns).
            for (w, i) in crate::interpreter::wildcards::expand_words(it, a, 2, a.len(), crate::interpreter::wildcards::Mode::Scalar)? {
                let w = w.as_str();
                match column(w) {
                    Some(c) => cols.push(c),
                    None => {
                        if let Some(rest) = w.strip_prefix("c_") {
                            cols.push(thermo_compute_column(it, w, rest).map_err(|m| DeckError::illegal(m).at_word(i))?);
                            continue;
                        }
                        if let Some(rest) = w.strip_prefix("f_") {
                            cols.push(thermo_fix_column(it, w, rest).map_err(|m| DeckError::illegal(m).at_word(i))?);
                            continue;
                        }
                        let msg = if w.starts_with("c_") || w.starts_with("f_") {
                            return Err(DeckError::unsupported(format!("thermo keyword {} (computes and fix outputs)", w)).at_word(i));
                        } else {
                            format!("Unknown keyword '{}' in thermo_style custom command", w)
                        };
                        return Err(DeckError::illegal(msg).at_word(i));
                    }
                }
            }
            it.thermo.style_one = false;
            it.thermo.columns = cols;
        }
        "multi" | "yaml" => return Err(DeckError::unsupported(format!("thermo_style {}", a.word(1))).at_word(1)),
        _ => return Err(a.illegal(1)),
    }
    // A new thermo_style is a new Thermo in LAMMPS (`Output::create_thermo`): every thermo_modify setting (norm
    // and the formats) goes back to its default, with a warning when there were any.
    if it.thermo.modified {
        it.warn("New thermo_style command, previous thermo_modify settings will be lost");
    }
    it.invoked.new_style();
    it.thermo.temp = None;
    it.thermo.press = None;
    it.thermo.norm = None;
    it.thermo.format_float = None;
    it.thermo.format_int = None;
    it.thermo.format_line = None;
    it.thermo.format_column.clear();
    it.thermo.modified = false;
    it.thermo.warned_cap = false;
    Ok(())
}

/// A `c_ID` or `c_ID[I]` thermo column (`Thermo::parse_fields`'s checks): a global scalar, or an element of a
/// global vector; extensive ones are divided by the atom count under `norm yes`.
fn thermo_compute_column(it: &Interpreter, word: &str, rest: &str) -> Result<thermo::Column, String> {
    let unknown = || format!("Unknown keyword '{}' in thermo_style custom command", word);
    let (id, index, index2) = match rest.split_once('[') {
        Some((id, tail)) => {
            let tail = tail.strip_suffix(']').ok_or_else(unknown)?;
            match tail.split_once("][") {
                Some((i, j)) => (id, Some(i.parse::<usize>().map_err(|_| unknown())?), Some(j.parse::<usize>().map_err(|_| unknown())?)),
                None => (id, Some(tail.parse::<usize>().map_err(|_| unknown())?), None),
            }
        }
        None => (rest, None, None),
    };
    let Some(c) = it.computes.iter().find(|c| c.id == id) else {
        // thermo_temp and thermo_press: a scalar and a 6-vector, intensive; thermo_pe: an extensive scalar.
        if !crate::interpreter::env::THERMO_COMPUTES.contains(&id) {
            return Err("Could not find thermo custom compute ID".into());
        }
        // In a thermo line LAMMPS shares one compute slot between `c_thermo_temp` and `temp`, `c_thermo_press` and
        // `press`, `c_thermo_press[i]` and pxx ... pyz, `c_thermo_pe` and `pe` (`Thermo::add_compute` finds the
        // same ID and kind), so these columns are those keywords, `thermo_modify temp|press` included; only
        // `c_thermo_temp[i]` reads thermo_temp's own kinetic energy tensor.
        let keyword = match (id, index, index2) {
            (_, Some(_), Some(_)) => return Err("Thermo compute does not compute array".into()),
            ("thermo_pe", Some(_), None) => return Err("Thermo compute does not compute vector".into()),
            (_, Some(n), None) if n == 0 || n > 6 => return Err("Thermo compute vector is accessed out-of-range".into()),
            // ComputeTemp's tensor is extensive (`extvector = 1`): divided by the atoms under `norm yes`.
            ("thermo_temp", Some(_), None) => return Ok(thermo::Column { keyword: word.to_string(), header: word.to_string(), kind: thermo::Kind::Float, extensive: true }),
            ("thermo_temp", None, _) => "temp",
            ("thermo_pe", None, _) => "pe",
            (_, None, _) => "press",
            (_, Some(n), None) => crate::interpreter::env::PRESS_TENSOR[n - 1],
        };
        let shared = thermo::column(keyword).ok_or("Could not find thermo custom compute ID")?;
        return Ok(thermo::Column { keyword: keyword.to_string(), header: word.to_string(), ..shared });
    };
    let shape = c.shape();
    if let (Some(i), Some(j)) = (index, index2) {
        // Rows may be any number (the array's rows vary with the step); columns are checked.
        if shape.array == 0 {
            return Err("Thermo compute does not compute array".into());
        }
        if i == 0 || j == 0 || j > shape.array {
            return Err("Thermo compute array is accessed out-of-range".into());
        }
        return Ok(thermo::Column { keyword: word.to_string(), header: word.to_string(), kind: thermo::Kind::Float, extensive: false });
    }
    let extensive = match index {
        None if !shape.scalar => return Err("Thermo compute does not compute scalar".into()),
        None => c.extensive(),
        Some(_) if shape.vector == 0 => return Err("Thermo compute does not compute vector".into()),
        Some(n) if n == 0 || n > shape.vector => return Err("Thermo compute vector is accessed out-of-range".into()),
        Some(_) => c.extensive_vector(),
    };
    Ok(thermo::Column { keyword: word.to_string(), header: word.to_string(), kind: thermo::Kind::Float, extensive })
}

/// An `f_ID`, `f_ID[I]` or `f_ID[I][J]` thermo column (`Thermo::parse_fields`' checks); extensive values are
/// divided by the atom count under `norm yes` (`Thermo::compute_fix`).
fn thermo_fix_column(it: &Interpreter, word: &str, rest: &str) -> Result<thermo::Column, String> {
    use crate::engine::fixes::values::Element;
    let (id, el) = Element::parse(rest).ok_or_else(|| format!("Unknown keyword '{}' in thermo_style custom command", word))?;
    let (_, o) = crate::interpreter::output_fixes::find(&it.output_fixes, id).ok_or("Could not find thermo custom fix ID")?;
    el.check_thermo(&o)?;
    Ok(thermo::Column { keyword: word.to_string(), header: word.to_string(), kind: thermo::Kind::Float, extensive: el.extensive(&o) })
}

pub fn thermo_modify(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    it.thermo.modified = true;
    let mut i = 1;
    while i < a.len() {
        match a.word(i) {
            "norm" => {
                it.thermo.norm = Some(a.yes_no(i + 1)?);
                i += 2;
            }
            "format" => {
                match a.word(i + 1) {
                    "float" => it.thermo.format_float = Some(a.word(i + 2).to_string()),
                    "int" => it.thermo.format_int = Some(a.word(i + 2).to_string()),
                    "line" => it.thermo.format_line = Some(a.word(i + 2).split_whitespace().map(|s| s.to_string()).collect()),
                    "none" => {
                        it.thermo.format_float = None;
                        it.thermo.format_int = None;
                        it.thermo.format_line = None;
                        it.thermo.format_column.clear();
                        i += 2;
                        continue;
                    }
                    w => {
                        let n: usize = w.parse().map_err(|_| DeckError::illegal("Illegal thermo_modify command").at_word(i + 1))?;
                        it.thermo.format_column.push((n, a.word(i + 2).to_string()));
                    }
                }
                if !a.has(i + 2) {
                    return Err(a.illegal(i + 1));
                }
                i += 3;
            }
            "flush" => {
                a.yes_no(i + 1)?;
                i += 2;
            }
            "lost" => {
                use crate::outputs::thermo::LostPolicy;
                it.thermo.lost = match a.word(i + 1) {
                    "error" => LostPolicy::Error,
                    "warn" => LostPolicy::Warn,
                    "ignore" => LostPolicy::Ignore,
                    _ => return Err(DeckError::illegal("Illegal thermo_modify command").at_word(i + 1).with_help("thermo_modify lost takes error, warn or ignore")),
                };
                i += 2;
            }
            "warn" => {
                if !a.has(i + 1) {
                    return Err(DeckError::illegal("Illegal thermo_modify command").at_word(i));
                }
                let cap = &mut it.warn_cap;
                match a.word(i + 1) {
                    "ignore" => cap.maxwarn = -1,
                    "always" => {
                        cap.maxwarn = 0;
                        it.advise_at(
                            i + 1,
                            "thermo_modify warn always: LAMMPS 29Sep2021 then prints no warning at all (every warning counts as past a limit of 0), not every warning as its documentation says; sablier does the same. `thermo_modify warn 1000000000` prints them all",
                        );
                    }
                    "reset" => {
                        cap.reset();
                        it.thermo.warned_cap = false;
                    }
                    "default" => {
                        cap.restore_default();
                        it.thermo.warned_cap = false;
                    }
                    _ => cap.maxwarn = a.int(i + 1)?,
                }
                i += 2;
            }
            "temp" => {
                let id = thermo_compute_id(it, a, i, crate::interpreter::env::ThermoCompute::Temp)?;
                let Some(c) = it.computes.iter().find(|c| c.id == id) else {
                    return Err(DeckError::illegal("Could not find thermo_modify temperature ID").at_word(i + 1));
                };
                if c.temperature().is_none() {
                    return Err(DeckError::illegal("Thermo_modify temperature ID does not compute temperature").at_word(i + 1));
                }
                let not_all = c.group != "all";
                if not_all {
                    it.warn("Temperature for thermo pressure is not for group all");
                }
                it.thermo.temp = Some(id.to_string());
                // LAMMPS resets the temperature of the pressure thermo uses: thermo_press (which follows
                // `thermo.temp`) or a `thermo_modify press` compute, changed for good.
                if let Some(p) = it.thermo.press.clone() {
                    if let Some(crate::engine::compute::ComputeKind::Pressure(pc)) = it.computes.iter_mut().find(|c| c.id == p).map(|c| &mut c.kind) {
                        pc.temp = Some(id.to_string());
                    }
                }
                i += 2;
            }
            "press" => {
                let id = thermo_compute_id(it, a, i, crate::interpreter::env::ThermoCompute::Press)?;
                let Some(c) = it.computes.iter().find(|c| c.id == id) else {
                    return Err(DeckError::illegal("Could not find thermo_modify pressure ID").at_word(i + 1));
                };
                if !matches!(c.kind, crate::engine::compute::ComputeKind::Pressure(_)) {
                    return Err(DeckError::illegal("Thermo_modify pressure ID does not compute pressure").at_word(i + 1));
                }
                it.thermo.press = Some(id.to_string());
                i += 2;
            }
            // Spheres have no bonds, so there is no bond atom to lose: the setting is taken and changes nothing.
            "lost/bond" => {
                if !matches!(a.word(i + 1), "ignore" | "warn" | "error") {
                    return Err(a.illegal(i + 1));
                }
                i += 2;
            }
            "line" => return Err(DeckError::unsupported(format!("thermo_modify {}", a.word(i))).at_word(i)),
            _ => return Err(a.illegal(i)),
        }
    }
    Ok(())
}

/// The compute ID of `thermo_modify temp|press ID` at word `i`, once the style is known to use thermo's compute
/// `c` (`Thermo::modify_params`' first checks).
fn thermo_compute_id<'a>(it: &Interpreter, a: &'a Args, i: usize, c: crate::interpreter::env::ThermoCompute) -> Result<&'a str, DeckError> {
    if !a.has(i + 1) {
        return Err(DeckError::illegal("Illegal thermo_modify command").at_word(i));
    }
    if !it.thermo.columns.iter().any(|k| crate::interpreter::env::ThermoCompute::used_by(&k.keyword).contains(&c)) {
        return Err(DeckError::illegal(format!("Thermo style does not use {}", c.name())).at_word(i));
    }
    Ok(a.word(i + 1))
}

/// `write_data file [nocoeff] [nofix] [pair ii|ij]`: after LAMMPS's init (pbc, shrink-wrap) the sphere-style
/// data file (`WriteData::command`). sablier's pair granular writes no coefficients, as LAMMPS's does not.
pub fn write_data(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if it.sys.is_none() {
        return Err(DeckError::illegal("Write_data command before simulation box is defined").at_word(0));
    }
    // LAMMPS's write_data runs lmp->init() first (unless `noinit`), Thermo::init with it.
    let init = !(2..a.len()).any(|k| a.word(k) == "noinit");
    if init {
        crate::interpreter::run::thermo_init(it);
    }
    let mut i = 2;
    while i < a.len() {
        match a.word(i) {
            "nocoeff" | "nofix" | "noinit" => i += 1,
            "pair" if matches!(a.word(i + 1), "ii" | "ij") => i += 2,
            _ => return Err(a.illegal(i)),
        }
    }
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let file = a.word(1).replacen('*', &step.to_string(), 1);
    if init {
        it.console.message("System init for write_data ...\n");
        crate::interpreter::run::warn_if_integrated_twice(it);
        crate::interpreter::run::warn_if_no_ghosts(it);
    }
    if it.check_only() {
        return Ok(());
    }
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    // Atoms lost outside a run (displace_atoms through a fixed side only warns) leave LAMMPS's atom count
    // stale, and write_data refuses rather than write a header that disagrees with its body.
    // (sablier drops such atoms at the next re-neighboring; LAMMPS already has: they count as lost here.)
    // Without `noinit`, LAMMPS's init wraps the atoms and shrink-wraps the box first; with it, they are written as
    // they are (`WriteData::command`).
    if init {
        sys.init_outside_run();
        sys.domain.wrap_between_runs(&mut sys.atoms);
    }
    let d = &sys.domain;
    let outside = |x: &crate::engine::Vec3| if d.triclinic { crate::engine::domain::Domain::outside_lamda(&d.x2lamda(x)) } else { d.outside(x) };
    if sys.atoms.len() != sys.natoms_read || init && sys.atoms.x.iter().any(outside) {
        return Err(DeckError::runtime("Atom count is inconsistent, cannot write data file").at_word(0));
    }
    crate::outputs::write_data::write(std::path::Path::new(&file), sys)
        .map_err(|e| DeckError::illegal(format!("Cannot open data file {}: {}", file, crate::interpreter::error::io_reason(&e))).at_word(1))?;
    Ok(())
}

/// `timer [off|loop|normal] [sync|nosync] [timeout T] [every N]` (`Timer::modify_params`): what the run summary
/// reports, and a wall-time limit after which runs stop (`T` as LAMMPS's `timespec2seconds` reads it: SS, MM:SS or
/// HH:MM:SS, `off`/`unlimited`, anything else off), printed back as LAMMPS does. `full` (CPU time per section) is
/// not implemented.
pub fn timer(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    use crate::engine::timer::TimerLevel;
    let mut t = it.timer;
    let mut i = 1;
    while i < a.len() {
        match a.word(i) {
            "off" => t.level = TimerLevel::Off,
            "loop" => t.level = TimerLevel::Loop,
            "normal" => t.level = TimerLevel::Normal,
            "nosync" => t.sync = false,
            "sync" => t.sync = true,
            "timeout" if i + 1 < a.len() => {
                i += 1;
                t.timeout = timespec_seconds(a.word(i));
            }
            "every" if i + 1 < a.len() => {
                i += 1;
                let n = a.int(i)?;
                if n <= 0 {
                    return Err(DeckError::illegal("Illegal timer command").at_word(i));
                }
                t.every = n;
            }
            "full" => return Err(DeckError::unsupported("timer keyword full").at_word(i).with_help("sablier's timer has the levels off, loop and normal")),
            _ => return Err(DeckError::illegal("Illegal timer command").at_word(i)),
        }
        i += 1;
    }
    t.since = Some(std::time::Instant::now());
    it.timer = t;
    let (style, mode) = t.words();
    it.console.message(&format!("New timer settings: style={style}  mode={mode}  timeout={}\n", t.timeout_words()));
    Ok(())
}

/// `utils::timespec2seconds`: "off"/"unlimited" and unreadable text -1, else up to three integers split by ':'
/// (SS, MM:SS, HH:MM:SS).
fn timespec_seconds(spec: &str) -> f64 {
    if spec == "off" || spec == "unlimited" {
        return -1.0;
    }
    let mut vals = [0.0f64; 3];
    let mut n = 0;
    for part in spec.split(':').take(3) {
        match part.trim().parse::<i64>().ok() {
            Some(v) => vals[n] = v as f64,
            None => return -1.0,
        }
        n += 1;
    }
    match n {
        3 => (vals[0] * 60.0 + vals[1]) * 60.0 + vals[2],
        2 => vals[0] * 60.0 + vals[1],
        _ => vals[0],
    }
}
