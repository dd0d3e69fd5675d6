//! The fixes that watch the run and give values or stop it, run by the interpreter because they evaluate
//! computes and variables and write text: `fix ave/time` (`src/fix_ave_time.cpp`) and `fix halt`
//! (`src/fix_halt.cpp`), with the per-atom `fix ave/atom` and `fix store/state` (`peratom_fixes.rs`). Their end_of_step runs in the fixes' definition order with fix print and the engine's.

use std::io::{Seek, Write};

use crate::engine::fixes::ave_time::{Ave, AveTime};
use crate::engine::comparison::Comparison;
use crate::engine::fixes::halt::{Attribute, Halt, OnHalt};
use crate::engine::fixes::values::{Element, FixValues, Outputs};
use crate::formats::cfmt;

use super::ave_keywords::{AveFix, AveKeywords};

use super::args::Args;
use super::error::DeckError;
use super::Interpreter;

pub struct OutputFix {
    pub id: String,
    pub kind: OutputKind,
}

pub enum OutputKind {
    AveTime(AveTimeFix),
    Halt(Halt),
    AveAtom(super::peratom_fixes::AveAtomFix),
    StoreState(super::peratom_fixes::StoreStateFix),
    AveHisto(super::ave_histo::AveHistoFix),
}

impl OutputFix {
    pub fn style(&self) -> &'static str {
        match &self.kind {
            OutputKind::AveTime(_) => "ave/time",
            OutputKind::Halt(_) => "halt",
            OutputKind::AveAtom(_) => "ave/atom",
            OutputKind::StoreState(_) => "store/state",
            OutputKind::AveHisto(h) if h.weighted => "ave/histo/weight",
            OutputKind::AveHisto(_) => "ave/histo",
        }
    }

    /// One line of `check`'s plan: what the fix computes and how often.
    pub fn describe(&self) -> String {
        let id = &self.id;
        match &self.kind {
            OutputKind::AveTime(a) => {
                let words: Vec<&str> = a.inputs.iter().map(|i| i.word.as_str()).collect();
                let file = a.file.as_ref().map(|f| format!(" -> {}", f.path)).unwrap_or_default();
                format!("fix {id} ave/time: {} averaged over {} samples {} steps apart, every {} steps ({:?}){file}", words.join(" "), a.avg.clock.nrepeat, a.avg.clock.nevery, a.avg.clock.nfreq, a.avg.ave)
            }
            OutputKind::Halt(h) => format!("fix {id} halt every {} steps: stops when {:?} {:?} {} (error {:?})", h.nevery, h.attribute, h.op, h.value, h.on_halt),
            OutputKind::AveAtom(a) => format!("fix {id} {} ave/atom: {} per-atom values, {} samples {} steps apart, every {} steps", a.group, a.inputs.len(), a.avg.clock.nrepeat, a.avg.clock.nevery, a.avg.clock.nfreq),
            OutputKind::StoreState(s) if s.store.nevery == 0 => format!("fix {id} {} store/state: {} per-atom values stored once", s.group, s.inputs.len()),
            OutputKind::StoreState(s) => format!("fix {id} {} store/state: {} per-atom values stored every {} steps", s.group, s.inputs.len(), s.store.nevery),
            OutputKind::AveHisto(h) if h.weighted => format!("fix {id} {} ave/histo/weight: a {} value and its weight into {} bins, {} samples {} steps apart, every {} steps", h.group, h.kind.word(), h.histo.nbins(), h.histo.clock.nrepeat, h.histo.clock.nevery, h.histo.clock.nfreq),
            OutputKind::AveHisto(h) => format!("fix {id} {} ave/histo: {} {} inputs into {} bins, {} samples {} steps apart, every {} steps", h.group, h.inputs.len(), h.kind.word(), h.histo.nbins(), h.histo.clock.nrepeat, h.histo.clock.nevery, h.histo.clock.nfreq),
        }
    }

    /// The values others may read, for the fixes that produce some.
    pub fn values(&self) -> Option<&dyn FixValues> {
        match &self.kind {
            OutputKind::AveTime(a) => Some(&a.avg),
            OutputKind::Halt(_) => None,
            OutputKind::AveAtom(a) => Some(&a.avg),
            OutputKind::StoreState(s) => Some(&s.store),
            OutputKind::AveHisto(h) => Some(&h.histo),
        }
    }
}

/// The fix among `fixes` with this ID that produces values, with its outputs.
pub fn find<'a>(fixes: &'a [OutputFix], id: &str) -> Option<(&'a dyn FixValues, Outputs)> {
    fixes.iter().find(|f| f.id == id).and_then(|f| f.values()).map(|v| (v, v.outputs()))
}

/// One input of fix ave/time: `c_ID`, `f_ID`, `v_name`, with `[I]` for an element (`mode scalar`) or a column.
#[derive(Clone, Debug)]
pub struct Input {
    pub word: String,
    pub kind: char,
    pub id: String,
    pub index: Option<usize>,
}

pub struct AveTimeFix {
    pub avg: AveTime,
    pub inputs: Vec<Input>,
    pub file: Option<AveFile>,
}

pub struct AveFile {
    pub fh: std::fs::File,
    pub path: String,
    /// `overwrite`: each output replaces the last, after the header (`filepos`).
    pub overwrite: Option<u64>,
    pub format: String,
}

fn illegal(a: &Args, i: usize) -> DeckError {
    DeckError::illegal("Illegal fix ave/time command").at_word(i.min(a.len().saturating_sub(1)))
}

/// `fix ID group ave/time Nevery Nrepeat Nfreq value ... keyword args ...` (`FixAveTime::FixAveTime`'s order of
/// parsing and checks). Words count from `fix` = 0.
pub fn parse_ave_time(it: &mut Interpreter, a: &Args, id: &str) -> Result<OutputFix, DeckError> {
    if a.len() < 8 {
        return Err(illegal(a, a.len()));
    }
    let (nevery, nrepeat, nfreq) = (a.int(4)?, a.int(5)?, a.int(6)?);
    let mut i = 7;
    while i < a.len() && ["c_", "f_", "v_"].iter().any(|p| a.word(i).starts_with(p)) {
        i += 1;
    }
    let values_end = i;
    if values_end == 7 {
        return Err(DeckError::illegal("No values in fix ave/time command").at_word(7));
    }
    let mut kw = AveKeywords::default();
    let mut offlist = Vec::new();
    while i < a.len() {
        if let Some(n) = kw.parse(AveFix::Time, a, i)? {
            i += n;
            continue;
        }
        match a.word(i) {
            "off" => {
                if !a.has(i + 1) {
                    return Err(illegal(a, i));
                }
                offlist.push((a.int(i + 1)?, i + 1));
                i += 2;
            }
            _ => return Err(illegal(a, i)),
        }
    }
    let AveKeywords { ave, start, vector_mode, file, overwrite, format, titles } = kw;
    let inputs = expand_inputs(it, a, 7, values_end, vector_mode)?;
    let nvalues = inputs.len();
    let mut off = vec![false; nvalues];
    for &(k, w) in &offlist {
        if k < 1 || k as usize > nvalues {
            return Err(DeckError::illegal("Invalid fix ave/time off column").at_word(w));
        }
        off[k as usize - 1] = true;
    }
    if nevery <= 0 || nrepeat <= 0 || nfreq <= 0 || nfreq % nevery != 0 || nrepeat * nevery > nfreq {
        return Err(illegal(a, 4));
    }
    if ave != Ave::Running && overwrite {
        return Err(illegal(a, 7));
    }
    let mut ext = Vec::with_capacity(nvalues);
    let mut nrows = 1;
    for (k, inp) in inputs.iter().enumerate() {
        let (e, len) = check_input(it, inp, vector_mode, nevery).map_err(|m| DeckError::illegal(m).at_word(7 + k.min(values_end - 8)))?;
        if vector_mode {
            if k > 0 && len != nrows {
                return Err(DeckError::illegal("Fix ave/time columns are inconsistent lengths").at_word(7 + k.min(values_end - 8)));
            }
            nrows = len;
        }
        ext.push(e);
    }
    if vector_mode && nvalues > 1 && ext.iter().any(|&e| e != ext[0]) {
        return Err(DeckError::illegal("Fix ave/time cannot set output array intensive/extensive from these inputs").at_word(7));
    }
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let avg = AveTime::new(nevery, nrepeat, nfreq, ave, start, vector_mode, off, ext, nrows, step);
    let file = match file {
        Some((path, w)) if !it.check_only() => Some(open_file(id, &path, w, &inputs, vector_mode, titles, format.clone(), overwrite)?),
        _ => None,
    };
    Ok(OutputFix { id: id.to_string(), kind: OutputKind::AveTime(AveTimeFix { avg, inputs, file }) })
}

/// The inputs, with their wildcards expanded (`wildcards::expand`).
fn expand_inputs(it: &Interpreter, a: &Args, from: usize, to: usize, vector_mode: bool) -> Result<Vec<Input>, DeckError> {
    let mode = if vector_mode { super::wildcards::Mode::Vector } else { super::wildcards::Mode::Scalar };
    let mut out = Vec::new();
    for (w, i) in super::wildcards::expand_words(it, a, from, to, mode)? {
        let kind = w.as_bytes()[0] as char;
        let invalid = || DeckError::illegal("Invalid fix ave/time command").at_word(i);
        let (id, el) = Element::parse(&w[2..]).ok_or_else(invalid)?;
        let index = match el {
            Element::Scalar => None,
            Element::Vector(k) => Some(k),
            Element::Array(..) => return Err(invalid()),
        };
        out.push(Input { word: w.to_string(), kind, id: id.to_string(), index });
    }
    Ok(out)
}

/// The constructor's checks of one input, in LAMMPS's words: whether it is extensive, and (`mode vector`) its
/// length.
fn check_input(it: &Interpreter, inp: &Input, vector_mode: bool, nevery: i64) -> Result<(bool, usize), String> {
    let builtin = inp.kind == 'c' && crate::interpreter::env::is_thermo_compute(&it.computes, &inp.id);
    if builtin {
        // thermo_temp and thermo_press: a scalar and a 6-vector (temp's tensor extensive, `extvector = 1`);
        // thermo_pe: an extensive scalar.
        let pe = inp.id == "thermo_pe";
        return match (vector_mode, inp.index) {
            (false, None) => Ok((pe, 1)),
            (false, Some(_)) if pe => Err("Fix ave/time compute does not calculate a vector".into()),
            (false, Some(k)) if k > 6 => Err("Fix ave/time compute vector is accessed out-of-range".into()),
            (false, Some(_)) => Ok((inp.id == "thermo_temp", 1)),
            (true, None) if pe => Err("Fix ave/time compute does not calculate a vector".into()),
            (true, None) => Ok((inp.id == "thermo_temp", 6)),
            (true, Some(_)) => Err("Fix ave/time compute does not calculate an array".into()),
        };
    }
    match (inp.kind, vector_mode) {
        ('c', false) => {
            let c = it.computes.iter().find(|c| c.id == inp.id).ok_or("Compute ID for fix ave/time does not exist")?;
            let s = c.shape();
            match inp.index {
                None if !s.scalar => Err("Fix ave/time compute does not calculate a scalar".into()),
                Some(_) if s.vector == 0 => Err("Fix ave/time compute does not calculate a vector".into()),
                Some(k) if k > s.vector => Err("Fix ave/time compute vector is accessed out-of-range".into()),
                None => Ok((c.extensive(), 1)),
                Some(_) => Ok((c.extensive_vector(), 1)),
            }
        }
        ('c', true) => {
            let c = it.computes.iter().find(|c| c.id == inp.id).ok_or("Compute ID for fix ave/time does not exist")?;
            let s = c.shape();
            match inp.index {
                None if s.vector == 0 => Err("Fix ave/time compute does not calculate a vector".into()),
                None => Ok((c.extensive_vector(), s.vector)),
                Some(_) => Err("Fix ave/time compute does not calculate an array".into()),
            }
        }
        ('f', mode) => {
            let (_, o) = find(&it.output_fixes, &inp.id).ok_or("Fix ID for fix ave/time does not exist")?;
            let r = match (mode, inp.index) {
                (false, None) if !o.scalar => return Err("Fix ave/time fix does not calculate a scalar".into()),
                (false, Some(_)) if o.vector == 0 => return Err("Fix ave/time fix does not calculate a vector".into()),
                (false, Some(k)) if k > o.vector => return Err("Fix ave/time fix vector is accessed out-of-range".into()),
                (false, None) => (o.extscalar, 1),
                (false, Some(k)) => (o.extvector.of(k - 1), 1),
                (true, None) if o.vector == 0 => return Err("Fix ave/time fix does not calculate a vector".into()),
                (true, None) => (o.extvector.of(0), o.vector),
                (true, Some(_)) if o.array.0 == 0 => return Err("Fix ave/time fix does not calculate an array".into()),
                (true, Some(k)) if k > o.array.1 => return Err("Fix ave/time fix array is accessed out-of-range".into()),
                (true, Some(_)) => (o.extarray, o.array.0),
            };
            if nevery % o.global_freq != 0 {
                return Err("Fix for fix ave/time not computed at compatible time".into());
            }
            Ok(r)
        }
        (_, false) => match it.vars.get(&inp.id) {
            None => Err("Variable name for fix ave/time does not exist".into()),
            Some(super::variables::VarStyle::Equal { .. }) if inp.index.is_none() => Ok((false, 1)),
            Some(_) if inp.index.is_none() => Err("Fix ave/time variable is not equal-style variable".into()),
            Some(_) => Err("Fix ave/time variable is not vector-style variable".into()),
        },
        (_, true) => match it.vars.get(&inp.id) {
            None => Err("Variable name for fix ave/time does not exist".into()),
            Some(_) => Err("Fix ave/time variable is not vector-style variable".into()),
        },
    }
}

/// Opens the file at definition and writes LAMMPS's comment lines.
#[allow(clippy::too_many_arguments)]
fn open_file(id: &str, path: &str, word: usize, inputs: &[Input], vector_mode: bool, titles: [Option<String>; 3], format: String, overwrite: bool) -> Result<AveFile, DeckError> {
    let mut fh = std::fs::File::create(path).map_err(|e| DeckError::illegal(format!("Cannot open fix ave/time file {}: {}", path, super::error::io_reason(&e))).at_word(word))?;
    let words: String = inputs.iter().map(|v| format!(" {}", v.word)).collect();
    let [t1, t2, t3] = titles;
    let mut head = t1.unwrap_or_else(|| format!("# Time-averaged data for fix {}", id)) + "\n";
    head += &match (t2, vector_mode) {
        (Some(t), _) => t,
        (None, false) => format!("# TimeStep{}", words),
        (None, true) => "# TimeStep Number-of-rows".into(),
    };
    head.push('\n');
    if vector_mode {
        head += &t3.unwrap_or_else(|| format!("# Row{}", words));
        head.push('\n');
    }
    let write_err = |e: std::io::Error| DeckError::runtime(format!("Error writing file header: {}", super::error::io_reason(&e)));
    fh.write_all(head.as_bytes()).map_err(write_err)?;
    let overwrite = overwrite.then_some(head.len() as u64);
    Ok(AveFile { fh, path: path.to_string(), overwrite, format })
}

/// `fix ID group halt N attribute operator value [error hard|soft|continue] [message yes|no] [path P]`.
pub fn parse_halt(it: &Interpreter, a: &Args, id: &str) -> Result<OutputFix, DeckError> {
    let illegal = |i: usize| DeckError::illegal("Illegal fix halt command").at_word(i.min(a.len().saturating_sub(1)));
    if a.len() < 8 {
        return Err(illegal(a.len()));
    }
    let nevery = a.int(4)?;
    if nevery <= 0 {
        return Err(illegal(4));
    }
    let attribute = match a.word(5) {
        "tlimit" => Attribute::Tlimit,
        "diskfree" => Attribute::Diskfree,
        "bondmax" => return Err(DeckError::unsupported("fix halt bondmax (spheres have no bonds)").at_word(5)),
        w => {
            let name = w.strip_prefix("v_").filter(|n| !n.is_empty() && !n.contains('[')).ok_or_else(|| DeckError::illegal("Invalid fix halt attribute").at_word(5))?;
            match it.vars.get(name) {
                None => return Err(DeckError::illegal("Could not find fix halt variable name").at_word(5)),
                Some(super::variables::VarStyle::Equal { .. }) => {}
                Some(_) => return Err(DeckError::illegal("Fix halt variable is not equal-style variable").at_word(5)),
            }
            Attribute::Variable(name.to_string())
        }
    };
    let op = Comparison::parse(a.word(6)).ok_or_else(|| DeckError::illegal("Invalid fix halt operator").at_word(6))?;
    let value = a.num(7)?;
    let mut h = Halt::new(nevery, attribute, op, value);
    let mut i = 8;
    while i < a.len() {
        if !a.has(i + 1) {
            return Err(illegal(i));
        }
        match (a.word(i), a.word(i + 1)) {
            ("error", "hard") => h.on_halt = OnHalt::Hard,
            ("error", "soft") => h.on_halt = OnHalt::Soft,
            ("error", "continue") => h.on_halt = OnHalt::Continue,
            ("message", "yes") => h.message = true,
            ("message", "no") => h.message = false,
            ("path", p) => {
                // LAMMPS strips one pair of matching quotes.
                let q = p.len() >= 2 && (p.starts_with('"') || p.starts_with('\'')) && p.as_bytes()[0] == p.as_bytes()[p.len() - 1];
                h.path = if q { p[1..p.len() - 1].to_string() } else { p.to_string() };
            }
            _ => return Err(illegal(i + 1)),
        }
        i += 2;
    }
    Ok(OutputFix { id: id.to_string(), kind: OutputKind::Halt(h) })
}

/// Megabytes free on the file system of `path` (`FixHalt::diskfree`: `f_bavail * f_bsize`), -1 when it cannot be
/// read.
fn diskfree(path: &str) -> f64 {
    let Ok(c) = std::ffi::CString::new(path) else { return -1.0 };
    // SAFETY: `c` is a valid NUL-terminated path and `fs` a properly sized out-parameter that statvfs fills.
    let mut fs: libc::statvfs = unsafe { std::mem::zeroed() };
    if unsafe { libc::statvfs(c.as_ptr(), &mut fs) } != 0 {
        return -1.0;
    }
    fs.f_bavail as f64 * fs.f_bsize as f64 / 1048576.0
}

/// What `lmp->init()` and `Modify::setup` do for these fixes at a run's setup: the checks of `FixHalt::init` and
/// `Thermo::init`, the clocks reset.
pub fn init(it: &mut Interpreter) -> Result<(), DeckError> {
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    for f in &mut it.output_fixes {
        match &mut f.kind {
            OutputKind::AveTime(a) => a.avg.clock.init(step),
            OutputKind::AveAtom(a) => a.avg.clock.init(step),
            OutputKind::StoreState(_) => {}
            OutputKind::AveHisto(h) => h.histo.clock.init(step),
            OutputKind::Halt(h) => {
                if let Attribute::Variable(name) = &h.attribute {
                    match it.vars.get(name) {
                        None => return Err(DeckError::illegal("Could not find fix halt variable name")),
                        Some(super::variables::VarStyle::Equal { .. }) => {}
                        Some(_) => return Err(DeckError::illegal("Fix halt variable is not equal-style variable")),
                    }
                }
                if h.attribute == Attribute::Diskfree && diskfree(&h.path) < 0.0 {
                    return Err(DeckError::illegal("Disk limit not supported by OS or illegal path"));
                }
                h.init(step);
            }
        }
    }
    // `DumpCustom::init_style`: a fix column must be current at every dump step.
    for d in &it.dumps {
        for w in &d.extra {
            let Some(id) = w.strip_prefix("f_").map(|r| r.split('[').next().unwrap_or(r)) else { continue };
            let (_, o) = find(&it.output_fixes, id).ok_or_else(|| DeckError::illegal("Could not find dump custom fix ID"))?;
            if o.peratom_freq > 0 && d.every % o.peratom_freq != 0 {
                return Err(DeckError::illegal("Dump custom and fix not computed at compatible times"));
            }
        }
    }
    // `Thermo::init`: a fix column must be current at every thermo step.
    let every = it.thermo.every;
    for c in &it.thermo.columns {
        let Some((id, _)) = c.keyword.strip_prefix("f_").and_then(Element::parse) else { continue };
        let (_, o) = find(&it.output_fixes, id).ok_or_else(|| DeckError::illegal("Could not find thermo fix ID"))?;
        if o.global_freq > 0 && every % o.global_freq != 0 {
            return Err(DeckError::illegal("Thermo and fix not computed at compatible times"));
        }
    }
    Ok(())
}

/// Whether a fix ave/time samples or a fix halt evaluates at `step`, so that computes they may invoke (a
/// pressure) find their tallies (LAMMPS's `Modify::addstep_compute` of their next step).
pub fn may_invoke_at(it: &Interpreter, step: i64) -> bool {
    it.output_fixes.iter().any(|f| match &f.kind {
        OutputKind::AveTime(a) => a.avg.clock.nvalid == step,
        OutputKind::Halt(h) => halt_due(h, step),
        OutputKind::AveHisto(h) => h.histo.clock.nvalid == step,
        k => super::peratom_fixes::may_invoke_at(k, step),
    })
}

/// Whether `k` is due at `step` (`Modify::end_of_step` calls a fix at multiples of its `nevery`; fix ave/time
/// sets its own clock).
fn halt_due(h: &Halt, step: i64) -> bool {
    step % h.nevery == 0
}

/// Fix `k`'s end_of_step (`setup`: its `setup()`; fix halt has none).
pub fn end_of_step(it: &mut Interpreter, k: usize, setup: bool) -> Result<(), DeckError> {
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    match &it.output_fixes[k].kind {
        OutputKind::AveTime(a) => {
            match a.avg.clock.due(step) {
                Err(_) => return Err(DeckError::runtime("Invalid timestep reset for fix ave/time")),
                Ok(false) => return Ok(()),
                Ok(true) => {}
            }
            let values = sample_inputs(it, k)?;
            let OutputKind::AveTime(a) = &mut it.output_fixes[k].kind else { return Ok(()) };
            if a.avg.sample(step, &values) {
                write_row(a, step)?;
            }
        }
        OutputKind::Halt(h) if !setup && halt_due(h, step) => halt_check(it, k, step)?,
        OutputKind::Halt(_) => {}
        OutputKind::AveAtom(_) | OutputKind::StoreState(_) => super::peratom_fixes::end_of_step(it, k, setup)?,
        OutputKind::AveHisto(_) => super::ave_histo::end_of_step(it, k, setup)?,
    }
    Ok(())
}

/// This step's values of fix `k`'s inputs, row major (`invoke_scalar` / `invoke_vector`'s loops).
fn sample_inputs(it: &mut Interpreter, k: usize) -> Result<Vec<f64>, DeckError> {
    let OutputKind::AveTime(a) = &it.output_fixes[k].kind else { return Ok(Vec::new()) };
    let (inputs, vector_mode, nrows) = (a.inputs.clone(), a.avg.vector_mode, a.avg.nrows);
    let nv = inputs.len();
    let mut out = vec![0.0; nv * nrows];
    let runtime = |e: crate::script::eval::EvalError| DeckError::runtime(e.to_string());
    for (j, inp) in inputs.iter().enumerate() {
        let column: Vec<f64> = match inp.kind {
            'c' => {
                if crate::interpreter::env::compute_shape(&it.computes, &inp.id).is_none() {
                    return Err(DeckError::runtime("Compute ID for fix ave/time does not exist"));
                }
                let mut env = it.env();
                if vector_mode {
                    env.compute_vector_by_id(&inp.id).map_err(runtime)?
                } else {
                    vec![env.compute_by_id(&inp.id, inp.index).map_err(runtime)?]
                }
            }
            'f' => {
                let (fix, _) = find(&it.output_fixes, &inp.id).ok_or_else(|| DeckError::runtime("Fix ID for fix ave/time does not exist"))?;
                match (vector_mode, inp.index) {
                    (false, None) => vec![fix.scalar()],
                    (false, Some(i)) => vec![fix.vector(i - 1)],
                    (true, None) => (0..nrows).map(|i| fix.vector(i)).collect(),
                    (true, Some(c)) => (0..nrows).map(|i| fix.array(i, c - 1)).collect(),
                }
            }
            _ => vec![it.eval_variable(&inp.id)?],
        };
        for i in 0..nrows {
            out[i * nv + j] = column.get(i).copied().unwrap_or(0.0);
        }
    }
    Ok(out)
}

/// One output of fix ave/time: `step value...` (`mode scalar`) or `step nrows` then `row value...` per row.
fn write_row(a: &mut AveTimeFix, step: i64) -> Result<(), DeckError> {
    let Some(f) = a.file.as_mut() else { return Ok(()) };
    let nv = a.inputs.len();
    let fmt_err = |e: cfmt::FormatError| DeckError::runtime(format!("fix ave/time format: {}", e));
    let mut s = String::new();
    if a.avg.vector_mode {
        s += &format!("{} {}\n", step, a.avg.nrows);
        for i in 0..a.avg.nrows {
            s += &(i + 1).to_string();
            for j in 0..nv {
                s += &cfmt::format_line(&f.format, &[cfmt::Value::Float(a.avg.published(i, j))]).map_err(fmt_err)?;
            }
            s.push('\n');
        }
    } else {
        s += &step.to_string();
        for j in 0..nv {
            s += &cfmt::format_line(&f.format, &[cfmt::Value::Float(a.avg.published(0, j))]).map_err(fmt_err)?;
        }
        s.push('\n');
    }
    let io = |e: std::io::Error| DeckError::runtime(format!("Error writing out time averaged data to {}: {}", f.path, super::error::io_reason(&e)));
    if let Some(pos) = f.overwrite {
        f.fh.seek(std::io::SeekFrom::Start(pos)).map_err(io)?;
    }
    f.fh.write_all(s.as_bytes()).map_err(io)?;
    if f.overwrite.is_some() {
        let end = f.fh.stream_position().map_err(io)?;
        f.fh.set_len(end).map_err(io)?;
    }
    Ok(())
}

/// `FixHalt::end_of_step`: the attribute now, and when the condition holds the stop LAMMPS makes.
fn halt_check(it: &mut Interpreter, k: usize, step: i64) -> Result<(), DeckError> {
    let OutputKind::Halt(h) = &it.output_fixes[k].kind else { return Ok(()) };
    let x = match h.attribute.clone() {
        Attribute::Tlimit => {
            if step != h.nextstep {
                return Ok(());
            }
            let cpu = it.clock.started.map(|t| t.elapsed().as_secs_f64()).unwrap_or(0.0);
            let first = it.clock.firststep;
            if let OutputKind::Halt(h) = &mut it.output_fixes[k].kind {
                h.project(cpu, step, first);
            }
            cpu
        }
        Attribute::Diskfree => diskfree(&h.path),
        Attribute::Variable(name) => it.eval_variable(&name)?,
    };
    let OutputKind::Halt(h) = &it.output_fixes[k].kind else { return Ok(()) };
    if !h.op.holds(x, h.value) {
        return Ok(());
    }
    let message = h.message(&it.output_fixes[k].id, step, x);
    match h.on_halt {
        OnHalt::Hard => Err(DeckError::runtime(message)),
        OnHalt::Soft | OnHalt::Continue => {
            if h.message {
                it.console.message(&format!("{}\n", message));
            }
            // `Timer::force_timeout`: the run stops before its next step, and later runs are skipped.
            it.timer.timeout = 0.0;
            Ok(())
        }
    }
}

/// `FixHalt::post_run`: with `error continue`, the timeout the run started with comes back, so later runs run.
pub fn post_run(it: &mut Interpreter, timeout_at_start: f64) {
    if it.output_fixes.iter().any(|f| matches!(&f.kind, OutputKind::Halt(h) if h.on_halt == OnHalt::Continue)) {
        it.timer.timeout = timeout_at_start;
    }
}
