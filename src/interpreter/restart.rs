//! `write_restart`, `read_restart` and `restart N` (`src/write_restart.cpp`, `read_restart.cpp`,
//! `output.cpp`): what the interpreter adds to the engine's state in a restart file (the
//! `comm_modify vel` flag, whether a run was in progress), file names with `*`, and handing stored
//! fix state to fixes the resumed deck re-defines with the same ID and style.

use std::path::{Path, PathBuf};

use crate::engine::fixes::Fix;
use crate::engine::restart::{self as engine_restart, FixState, RunState};
use crate::formats::restart::{self as container, Decoder, Encoder, RestartError};

use super::args::Args;
use super::error::DeckError;
use super::Interpreter;

/// Restart bookkeeping of one interpreter.
#[derive(Debug, Default)]
pub struct Restarts {
    /// Fix state read from a restart file, waiting for a fix with the same ID and style.
    pub stored_fixes: Vec<FixState>,
    /// Set by `read_restart` of a file written during a run: the next run continues it exactly.
    pub resume: Option<Resume>,
    /// `restart N file` / `restart N file1 file2`.
    pub periodic: Option<Periodic>,
}

#[derive(Clone, Debug)]
pub struct Resume {
    pub run: RunState,
}

#[derive(Clone, Debug)]
pub struct Periodic {
    pub every: i64,
    pub files: Vec<String>,
    /// Which of two toggled files is written next.
    pub next: usize,
}

impl Periodic {
    /// Due at multiples of N, never on the first step of a run (`Output::setup`).
    pub fn due(&self, step: i64, firststep: i64) -> bool {
        self.every > 0 && step % self.every == 0 && step != firststep
    }
}

/// Where a run stands when a restart is written during it.
#[derive(Clone, Copy, Debug)]
pub struct InRun {
    /// The run's clock origin and end (`start`/`stop` of `run`, else its first and last step).
    pub beginstep: i64,
    pub endstep: i64,
    /// The run's last step.
    pub laststep: i64,
}

/// The file name for a restart written at `step`: `*` becomes the step; a single `restart` file
/// name without `*` gets `.step` appended (`restart.rst`), `write_restart` names are taken as given.
pub fn file_for_step(name: &str, step: i64, append_step: bool) -> String {
    if name.contains('*') {
        name.replacen('*', &step.to_string(), 1)
    } else if append_step {
        format!("{}.{}", name, step)
    } else {
        name.to_string()
    }
}

/// Encodes the interpreter's and the engine's state.
fn payload(it: &Interpreter, in_run: Option<InRun>) -> Option<Vec<u8>> {
    let sys = it.sys.as_ref()?;
    let mut e = Encoder::default();
    e.tag(b"SABL");
    e.bool(in_run.is_some());
    let r = in_run.unwrap_or(InRun { beginstep: sys.step, endstep: sys.step, laststep: sys.step });
    e.i64(r.beginstep);
    e.i64(r.endstep);
    e.i64(r.laststep);
    e.bool(it.comm_vel);
    // LAMMPS's restart files keep both newton settings (read_restart reports a difference).
    e.bool(!it.plan.newton_pair_off);
    e.bool(!it.plan.newton_bond_off);
    engine_restart::encode_system(sys, &mut e);
    engine_restart::encode_fixes(&engine_restart::fix_states(sys), &mut e);
    Some(e.buf)
}

/// Writes a restart file of the current state.
pub fn write(it: &Interpreter, path: &Path, in_run: Option<InRun>) -> Result<(), RestartError> {
    let p = payload(it, in_run).ok_or_else(|| RestartError::Write(path.display().to_string(), "no simulation box".into()))?;
    container::write_file(path, &p)
}

/// `write_restart file`: the state between runs.
pub fn write_restart(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if a.len() > 2 {
        return Err(DeckError::unsupported(format!("write_restart keyword {}", a.word(2))).at_word(2).with_help("fileper and nfile split a restart across MPI ranks; sablier runs on one"));
    }
    if it.sys.is_none() {
        return Err(DeckError::illegal("Write_restart command before simulation box is defined").at_word(0));
    }
    // LAMMPS's write_restart runs lmp->init() first, Thermo::init with it.
    super::run::thermo_init(it);
    if a.word(1).contains('%') {
        return Err(DeckError::unsupported("restart file names with % (one file per MPI rank)").at_word(1));
    }
    it.console.message("System init for write_restart ...\n");
    super::run::warn_if_integrated_twice(it);
    super::run::warn_if_no_ghosts(it);
    if it.check_only() {
        return Ok(());
    }
    let Some(sys) = it.sys.as_mut() else { return Ok(()) };
    // `WriteRestart::command`'s init and pbc: the atoms wrapped without the box's rate (a tilted box's through
    // fractional coordinates); the next run's setup, which wraps with that run's rate, then finds them inside.
    sys.init_outside_run();
    sys.domain.wrap_between_runs(&mut sys.atoms);
    let name = file_for_step(a.word(1), sys.step, false);
    write(it, Path::new(&name), None).map_err(|e| DeckError::illegal(e.to_string()).at_word(1))
}

/// `restart 0`, `restart N root`, `restart N file1 file2`.
pub fn restart(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if a.word(1).starts_with("v_") {
        return Err(DeckError::unsupported("restart with a variable interval").at_word(1));
    }
    let every = a.int(1)?;
    if every < 0 {
        return Err(a.illegal(1));
    }
    if every == 0 {
        if a.len() > 2 {
            return Err(a.illegal(2));
        }
        it.restarts.periodic = None;
        return Ok(());
    }
    let files: Vec<String> = match a.len() {
        3 => vec![a.word(2).to_string()],
        4 if !matches!(a.word(2), "fileper" | "nfile") => vec![a.word(2).to_string(), a.word(3).to_string()],
        2 => return Err(a.illegal(1)),
        _ => return Err(DeckError::unsupported(format!("restart keyword {}", a.word(a.len() - 2))).at_word(a.len() - 2)),
    };
    for (k, f) in files.iter().enumerate() {
        if f.contains('%') {
            return Err(DeckError::unsupported("restart file names with % (one file per MPI rank)").at_word(2 + k));
        }
    }
    it.restarts.periodic = Some(Periodic { every, files, next: 0 });
    Ok(())
}

/// The `restart N` file due at the end of this step, if any, written.
pub fn periodic_write(it: &mut Interpreter, in_run: InRun, firststep: i64) -> Result<(), DeckError> {
    let Some(step) = it.sys.as_ref().map(|s| s.step) else { return Ok(()) };
    let Some(p) = it.restarts.periodic.as_ref() else { return Ok(()) };
    if !p.due(step, firststep) {
        return Ok(());
    }
    let Some(p) = it.restarts.periodic.as_mut() else { return Ok(()) };
    let name = if p.files.len() == 2 {
        let n = p.files[p.next].clone();
        p.next = 1 - p.next;
        n
    } else {
        file_for_step(&p.files[0], step, true)
    };
    // Written on the last step of a run, the file is a state between runs: the next run's setup
    // recomputes forces there too.
    let mid = (step < in_run.laststep).then_some(in_run);
    write(it, Path::new(&name), mid).map_err(|e| DeckError::runtime(e.to_string()))
}

/// `read_restart file` with LAMMPS's `*` (the file with the largest step).
pub fn read_restart(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if it.sys.is_some() {
        return Err(DeckError::illegal("Cannot read_restart after simulation box is defined").at_word(0));
    }
    match a.word(2) {
        "" => {}
        "remap" if a.len() == 3 => {}
        _ => return Err(a.illegal(2)),
    }
    let pattern = a.word(1);
    let path = if pattern.contains('*') { latest(pattern).map_err(|e| e.at_word(1))? } else { PathBuf::from(pattern) };
    let name = path.display().to_string();
    let (version, bytes) = container::read_file(&path).map_err(|e| {
        let mut err = DeckError::illegal(e.to_string()).at_word(1);
        if matches!(e, RestartError::Open(..)) {
            err = err.with_help("the restart path is relative to the directory sablier runs in");
        }
        err
    })?;
    let (sys, in_run, comm_vel, fixes, file) = decode(&name, &bytes, version).map_err(|e| DeckError::illegal(e.to_string()).at_word(1))?;
    let units = sys.units;
    let mut msg = format!("Reading restart file ...\n  restart file = {}, sablier restart format {}\n", name, version);
    msg += &super::commands::change_box::print_box("  ", &sys.domain);
    msg += &format!("  1 by 1 by 1 MPI processor grid\n  {} atoms\n", sys.atoms.len());
    if let Some((r, _)) = &in_run {
        msg += &format!("  written during a run at step {}: continue it with `run {} upto start {} stop {}`\n", sys.step, r.laststep, r.beginstep, r.endstep);
    }
    it.console.message(&msg);
    // LAMMPS's read_restart keeps the input script's `newton` pair setting, not the file's; it warns only when the
    // script set a non-default one. A file written with `newton off` read by a script that left the default (on)
    // runs on with other sums than the run that wrote it: rarely what a deck means, so that is said too.
    if file.newton_pair == it.plan.newton_pair_off {
        if it.plan.newton_pair_off {
            it.warn("Restart file used different newton pair setting, using input script value");
        } else {
            // LAMMPS says nothing here (it warns only when the script's setting is not the default).
            it.advise("The restart file was written with newton pair off; this run uses newton on, LAMMPS's default (read_restart keeps the input script's setting): put `newton off` before read_restart to go on as the run that wrote it");
        }
    }
    // Bond: the file's value is taken, with a warning where the script had set another than the default.
    if it.plan.newton_bond_off && file.newton_bond {
        it.warn("Restart file used different newton bond setting, using restart file value");
    }
    it.plan.newton_bond_off = !file.newton_bond;
    it.units = units;
    it.boundary = sys.domain.boundary;
    // The file's dimension replaces the deck's, as LAMMPS's read_restart sets it from the header.
    it.dimension = sys.domain.dimension;
    it.atom_style = Some("sphere".into());
    it.comm_vel = comm_vel;
    // LAMMPS's restart keeps the pair style and its coefficients; a hybrid of one sub-style is read back as it.
    if let Some(p) = &sys.pair {
        it.pair_classic = p.classic;
        it.pair_substyle = None;
        it.pair_style = Some(match p.classic {
            Some((kind, _)) => format!("gran/{}", kind.name()),
            None => "granular".into(),
        });
    }
    it.plan.data_file = Some(name);
    it.sys = Some(sys);
    // The timestep is the file's (LAMMPS stores it); neighbor settings given before apply.
    it.plan.pending_dt = None;
    super::commands::apply_pending(it);
    // LAMMPS's restart files keep `comm_modify cutoff` (Comm::cutghostuser), which reading one restores.
    if let Some(s) = it.sys.as_mut() {
        s.neighbor.settings.ghost_cutoff = file.ghost_cutoff;
    }
    it.restarts.stored_fixes = fixes;
    it.restarts.resume = in_run.map(|(_, run)| Resume { run });
    Ok(())
}

/// The system, the run in progress, `comm_modify vel`, the fixes' states, the file's settings LAMMPS reports or restores.
type Decoded = (crate::engine::system::System, Option<(InRun, RunState)>, bool, Vec<FixState>, FileSettings);

/// What a restart file says of settings that `read_restart` compares with the script's or takes.
struct FileSettings {
    newton_pair: bool,
    newton_bond: bool,
    /// `comm_modify cutoff` (LAMMPS's `Comm::cutghostuser`).
    ghost_cutoff: f64,
}

/// The engine state of a restart payload (what follows the framing) of format `version`, for the fuzz target.
pub fn decode_payload(name: &str, bytes: &[u8], version: u32) -> Result<crate::engine::system::System, RestartError> {
    decode(name, bytes, version).map(|d| d.0)
}

fn decode(name: &str, bytes: &[u8], version: u32) -> Result<Decoded, RestartError> {
    let mut d = Decoder::new(name, bytes);
    d.version = version;
    d.tag(b"SABL")?;
    let mid = d.bool()?;
    let beginstep = d.i64()?;
    let endstep = d.i64()?;
    let laststep = d.i64()?;
    let comm_vel = d.bool()?;
    // Version 1 did not keep them: the thesis decks' `newton off`.
    let newton = if version >= 2 { (d.bool()?, d.bool()?) } else { (false, false) };
    let (sys, run) = engine_restart::decode_system(&mut d)?;
    let file = FileSettings { newton_pair: newton.0, newton_bond: newton.1, ghost_cutoff: run.settings.ghost_cutoff };
    let fixes = engine_restart::decode_fixes(&mut d, sys.atoms.len())?;
    d.finish()?;
    let in_run = mid.then_some((InRun { beginstep, endstep, laststep }, run));
    Ok((sys, in_run, comm_vel, fixes, file))
}

/// The existing file matching `pattern` (one `*`) with the largest step in place of the `*`.
fn latest(pattern: &str) -> Result<PathBuf, DeckError> {
    let path = Path::new(pattern);
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let file = path.file_name().and_then(|f| f.to_str()).unwrap_or("");
    let Some((pre, post)) = file.split_once('*') else {
        return Err(DeckError::illegal("Wildcard in restart file name must be in the file name, not a folder"));
    };
    let mut best: Option<(i64, PathBuf)> = None;
    if let Ok(rd) = std::fs::read_dir(dir) {
        for entry in rd.flatten() {
            let n = entry.file_name();
            let Some(n) = n.to_str() else { continue };
            if n.len() < pre.len() + post.len() {
                continue;
            }
            let Some(mid) = n.strip_prefix(pre).and_then(|r| r.strip_suffix(post)) else { continue };
            let Ok(step) = mid.parse::<i64>() else { continue };
            if best.as_ref().is_none_or(|(b, _)| step > *b) {
                best = Some((step, dir.join(n)));
            }
        }
    }
    best.map(|(_, p)| p).ok_or_else(|| DeckError::illegal(format!("Found no restart file matching pattern {}", pattern)).with_help("no file in that folder has a step number in place of the `*`"))
}

/// A fix just defined by the deck takes the state a restart file kept for its ID and style.
pub fn restore_fix(it: &mut Interpreter, fix: &mut Fix) {
    let style = fix.kind.style();
    let Some(k) = it.restarts.stored_fixes.iter().position(|s| s.id == fix.id && s.style == style) else { return };
    let state = it.restarts.stored_fixes.remove(k);
    let natoms = it.sys.as_ref().map(|s| s.atoms.len()).unwrap_or(0);
    if engine_restart::apply_fix_state(&mut fix.kind, &state.data, natoms) {
        let kind = if state.data.is_global() { "global" } else { "peratom" };
        it.console.message(&format!("Resetting {} fix info from restart file:\n  fix style: {}, fix ID: {}\n", kind, style, fix.id));
    } else {
        it.advise(format!("fix {} ({}) does not match the state the restart file kept for it; it starts afresh", fix.id, style));
    }
}

/// At the first run after `read_restart`: state no fix claimed is dropped, with LAMMPS's message.
pub fn discard_unclaimed(it: &mut Interpreter) {
    if it.restarts.stored_fixes.is_empty() {
        return;
    }
    let unused = std::mem::take(&mut it.restarts.stored_fixes);
    // LAMMPS lists the global states first, then the per-atom ones.
    for (global, kind) in [(true, "global"), (false, "peratom")] {
        let mut msg = format!("Unused restart file {} fix info:\n", kind);
        let mut any = false;
        for s in unused.iter().filter(|s| s.data.is_global() == global) {
            msg += &format!("  fix style: {}, fix ID: {}\n", s.style, s.id);
            any = true;
        }
        if any {
            it.console.message(&msg);
        }
    }
}

/// Whether the first run after reading a mid-run restart can go on from the stored list and
/// forces: same neighbor settings and a list that covers the atoms. Otherwise it warns and sets up
/// afresh (still correct physics, no longer bit-identical to the run that wrote the file).
pub fn take_resume(it: &mut Interpreter) -> bool {
    let Some(r) = it.restarts.resume.take() else { return false };
    let Some(sys) = it.sys.as_ref() else { return false };
    let s = &sys.neighbor.settings;
    // The bins order the rows, and newton decides how they hold the pairs: the stored list must have been made so.
    let same = s.skin.to_bits() == r.run.settings.skin.to_bits()
        && s.every == r.run.settings.every
        && s.delay == r.run.settings.delay
        && s.check == r.run.settings.check
        && s.exclude == r.run.settings.exclude
        && s.binsize.to_bits() == r.run.settings.binsize.to_bits()
        && sys.neighbor.list.newton != it.plan.newton_pair_off;
    let list_ok = sys.neighbor.list.start.len() == sys.atoms.len() + 1;
    if same && list_ok {
        // LAMMPS keeps no fix pour state in a restart: the fix defined again starts its stream from the seed and
        // inserts at the first step, so the resumed run is not the one that was stopped (lmp's is not either).
        if sys.fixes.iter().any(|f| matches!(f.kind, crate::engine::fixes::FixKind::Pour(_))) {
            it.advise("the restart file was written during a run, but fix pour keeps no state in a restart (as in LAMMPS): its random stream starts again from the seed and it inserts at this run's first step, so this run is not bit-identical to the one that wrote the file");
        }
        return true;
    }
    let why = if same { "its neighbor list does not cover the atoms" } else { "the neighbor settings differ from the ones it was written with" };
    it.advise(format!("the restart file was written during a run, but {}: this run rebuilds the list and recomputes forces, so it is not bit-identical to the run that wrote it", why));
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `*` picks the largest step by number, not the last name in listing order ("r.99" sorts after "r.100"),
    /// and ignores names whose `*` part is not a step or whose ends differ.
    #[test]
    fn wildcard_takes_the_largest_step() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["r.5.restart", "r.99.restart", "r.100.restart", "r.x.restart", "r.1000.restart.bak", "s.2000.restart", "r.-3.restart"] {
            std::fs::write(dir.path().join(name), b"").unwrap();
        }
        let pattern = dir.path().join("r.*.restart");
        assert_eq!(latest(pattern.to_str().unwrap()).unwrap(), dir.path().join("r.100.restart"));
        let none = dir.path().join("q.*.restart");
        let e = latest(none.to_str().unwrap()).unwrap_err();
        assert!(e.to_string().contains("Found no restart file matching pattern"), "{e}");
    }
}
