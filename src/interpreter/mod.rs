//! The interpreter: reads a deck line by line as `Input::file` does (labels, jumps, includes,
//! `$` substitution), turns each command into typed settings on the engine and outputs, and runs.
//! The only module that wires script text to physics.

pub mod args;
pub mod atom_vars;
pub mod ave_histo;
pub mod ave_keywords;
pub mod check;
pub mod chunks;
pub mod commands;
pub mod contacts;
pub mod compute_eval;
pub mod env;
pub mod error;
pub mod lammps_names;
pub mod measures;
pub mod output_fixes;
pub mod override_names;
pub mod peratom_fixes;
pub mod plan;
pub mod restart;
pub mod run;
pub mod signals;
pub mod universe;
pub mod variables;
pub mod warning_cap;
pub mod wildcards;

pub use warning_cap::WarningCap;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use crate::engine::domain::Side;
use crate::engine::region::Region;
use crate::engine::system::{System, Units};
use crate::outputs::console::Console;
use crate::outputs::dump::DumpCustom;
use crate::outputs::thermo::Thermo;
use crate::script::error::ScriptError;
use crate::script::line::{self, SubstRef, Word};
use crate::script::reader::{self, LogicalLine};

use env::{Env, RunClock};
use error::{DeckError, ErrorKind, Location};
use variables::Variables;

/// Command-line choices that shape a run.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// `-var name v1 v2 ...`: index variables defined before the deck runs.
    pub vars: Vec<(String, Vec<String>)>,
    /// `--override NAME=VALUE`: replaces the definition of a variable of any style.
    pub overrides: Vec<(String, String)>,
    /// Parse and validate only (`sablier check`): collect every problem, run no dynamics.
    pub check_only: bool,
    /// Show a progress bar on a terminal.
    pub progress: bool,
    /// The partitions running this deck (`-partition`) and this one's place among them.
    pub universe: universe::Universe,
}

/// One open input file with its logical lines and read position (for `jump SELF`).
struct InputFile {
    path: PathBuf,
    lines: Vec<LogicalLine>,
    physical: Vec<String>,
    pos: usize,
}

/// `fix print`: text printed every N steps, substituted at print time.
pub struct FixPrint {
    pub id: String,
    pub every: i64,
    pub text: String,
    pub file: Option<PathBuf>,
    pub screen: bool,
    /// Definition position among all fixes (end_of_step order).
    pub order: usize,
}

/// The current command, for locating errors raised while executing it.
#[derive(Clone, Debug, Default)]
pub struct Current {
    pub file: PathBuf,
    pub line: Option<LogicalLine>,
    pub physical: Vec<String>,
    pub words: Vec<Word>,
    pub raw: String,
}

pub struct Interpreter {
    pub console: Console,
    pub opts: Options,
    pub vars: Variables,
    overrides: HashMap<String, String>,
    used_overrides: HashSet<String>,
    files: Vec<InputFile>,
    label_search: Option<String>,
    jump_skip: bool,
    pub units: Units,
    pub boundary: [[Side; 2]; 3],
    /// `dimension` (2 or 3), given to the box when it is made.
    pub dimension: usize,
    pub atom_style: Option<String>,
    pub comm_vel: bool,
    /// `atom_modify map` was given: LAMMPS keeps an ID-to-index map only then (atomic styles), and atomfile
    /// variables need it.
    pub atom_map: bool,
    /// The `timer` command's settings (what the run summary prints).
    pub timer: crate::engine::timer::TimerSettings,
    /// `atom_modify sort` given before the box exists.
    pub sort: crate::engine::sort::SpatialSort,
    pub sys: Option<System>,
    pub regions: Vec<Region>,
    /// `compute` definitions (global scalars), in definition order.
    pub computes: Vec<crate::engine::compute::Compute>,
    /// The current `lattice` (LAMMPS starts with `lattice none 1.0`).
    pub lattice: crate::engine::lattice::Lattice,
    /// The generator of `random()`/`normal()` in atom-style formulas: LAMMPS keeps it apart from the
    /// equal-style one and seeds it at its first use.
    pub atom_rng: Option<crate::script::random::RanMars>,
    /// Atoms were created or changed since the last run: check them for overlaps at the next run.
    pub atoms_changed: bool,
    pub pair_style: Option<String>,
    /// Under `pair_style hybrid`: its one sub-style, which each `pair_coeff` names after the types.
    pub pair_substyle: Option<String>,
    /// A classic style (`gran/hooke` ...): its law and coefficients, set by `pair_style`.
    pub pair_classic: Option<(crate::engine::contact::law::Classic, crate::engine::contact::law::ClassicCoeffs)>,
    pub dumps: Vec<DumpCustom>,
    /// The ghosts' velocities at this step's forward communication, for a `dump local` of pair/local due now.
    pub ghost_velocities: Option<crate::engine::compute::GhostVelocities>,
    /// The local computes' own occasional neighbor lists (`compute_eval::local_rows`).
    pub local_lists: compute_eval::LocalLists,
    pub prints: Vec<FixPrint>,
    /// `fix ave/chunk` definitions, run among the end-of-step outputs in fix definition order.
    pub ave_chunks: Vec<chunks::AveChunk>,
    /// fix ave/time and fix halt, in definition order (`output_fixes.rs`).
    pub output_fixes: Vec<output_fixes::OutputFix>,
    /// The six variable names of each `fix move variable`, by fix ID.
    pub move_vars: HashMap<String, [Option<String>; 6]>,
    /// Equal-style variables of fix deform (slot 2k: dimension k's length change, 2k + 1: its rate) and of fix
    /// setforce / aveforce (slot k: component k), by fix ID.
    pub fix_vars: HashMap<String, Vec<(usize, String)>>,
    /// Fix IDs in definition order (engine fixes and prints together).
    pub fix_order: Vec<String>,
    /// Running counter of fix definitions, for hook order between engine fixes and prints.
    pub fix_counter: usize,
    pub thermo: Thermo,
    /// When computes were last invoked, for formulas between runs (`env::Invoked`).
    pub invoked: env::Invoked,
    /// Where each dump's file name was written, so a failure to open it at `run` points there.
    pub dump_sites: HashMap<String, Location>,
    /// Fingerprints of the state at each `jump` taken, to stop a loop that can never end.
    jump_states: HashSet<u64>,
    /// Restart files read, written and pending (`restart.rs`).
    pub restarts: restart::Restarts,
    pub clock: RunClock,
    pub rng: crate::script::random::EqualRandom,
    pub cur: Current,
    /// In check mode: every problem found, in deck order.
    pub problems: Vec<check::Found>,
    /// In check mode: what failed commands would have defined (`check::on_failure`).
    pub standins: check::StandIns,
    pub warnings: Vec<String>,
    /// LAMMPS's limit on printed warnings (`thermo_modify warn`).
    pub warn_cap: WarningCap,
    /// In check mode: jumps already taken once (file, line), so loops are walked once.
    jumps_taken: HashSet<(PathBuf, usize)>,
    pub plan: plan::PlanNotes,
    pub start_time: std::time::Instant,
}

impl Interpreter {
    pub fn new(console: Console, opts: Options) -> Interpreter {
        let mut vars = Variables::default();
        for (name, values) in &opts.vars {
            vars.insert(name, variables::VarStyle::Index { values: values.clone(), which: 0 });
        }
        let overrides = opts.overrides.iter().cloned().collect();
        Interpreter {
            console,
            opts,
            vars,
            overrides,
            used_overrides: HashSet::new(),
            files: Vec::new(),
            label_search: None,
            jump_skip: false,
            units: Units::LJ,
            boundary: [[Side::Periodic; 2]; 3],
            dimension: 3,
            atom_style: None,
            comm_vel: false,
            atom_map: false,
            timer: Default::default(),
            sort: Default::default(),
            sys: None,
            regions: Vec::new(),
            computes: Vec::new(),
            lattice: Default::default(),
            atom_rng: None,
            atoms_changed: false,
            pair_style: None,
            pair_substyle: None,
            pair_classic: None,
            dumps: Vec::new(),
            ghost_velocities: None,
            local_lists: Default::default(),
            prints: Vec::new(),
            ave_chunks: Vec::new(),
            output_fixes: Vec::new(),
            move_vars: HashMap::new(),
            fix_vars: HashMap::new(),
            fix_order: Vec::new(),
            fix_counter: 0,
            thermo: Thermo::default(),
            invoked: Default::default(),
            dump_sites: HashMap::new(),
            jump_states: HashSet::new(),
            restarts: restart::Restarts::default(),
            clock: RunClock::default(),
            rng: crate::script::random::EqualRandom::default(),
            cur: Current::default(),
            problems: Vec::new(),
            standins: Default::default(),
            warnings: Vec::new(),
            warn_cap: WarningCap::default(),
            jumps_taken: HashSet::new(),
            plan: plan::PlanNotes::default(),
            start_time: std::time::Instant::now(),
        }
    }

    pub fn check_only(&self) -> bool {
        self.opts.check_only
    }

    /// Whether `thermo_modify norm` is on (its default: yes in lj units), for the thermo line and formulas alike.
    pub fn thermo_norm(&self) -> bool {
        self.thermo.normflag(self.sys.as_ref().is_some_and(|s| s.units.name == "lj"))
    }

    /// A LAMMPS warning (`Error::warning`): counted against LAMMPS's limit and, within it, printed to screen and
    /// log; remembered for `check` either way.
    pub fn warn(&mut self, text: impl Into<String>) {
        let t = text.into();
        if self.warn_cap.count() {
            self.console.warning(&t);
        }
        self.warnings.push(t);
    }

    /// sablier's own advice, printed as a warning (where a deck likely does not mean what LAMMPS does, or what
    /// sablier did instead): LAMMPS prints nothing there, so it neither counts against LAMMPS's limit nor is
    /// ever held back by it.
    pub fn advise(&mut self, text: impl Into<String>) {
        let t = text.into();
        self.console.warning(&t);
        self.warnings.push(t);
    }

    /// `advise` located at a word of the current command.
    pub fn advise_at(&mut self, word: usize, text: impl Into<String>) {
        let t = self.located(word, text.into());
        self.advise(t);
    }

    /// `Thermo::lost_check`'s part on warnings, at every thermo line (`WarningCap::thermo_check`).
    pub fn thermo_warning_check(&mut self) {
        if let Some(m) = self.warn_cap.thermo_check(&mut self.thermo.warned_cap) {
            self.console.warning(&m);
        }
    }

    /// A warning located at a word of the current command.
    pub fn warn_at(&mut self, word: usize, text: impl Into<String>) {
        let t = self.located(word, text.into());
        self.warn(t);
    }

    /// `text` followed by the file, line and column of a word of the current command.
    fn located(&self, word: usize, text: String) -> String {
        let where_ = self.word_location(word).map(|l| format!(" ({}:{}:{})", l.file.display(), l.line, l.col)).unwrap_or_default();
        format!("{}{}", text, where_)
    }

    /// Runs a deck file to its end (or the first error).
    pub fn run_file(&mut self, path: &Path) -> Result<(), DeckError> {
        self.open_file(path)?;
        self.main_loop()
    }

    fn open_file(&mut self, path: &Path) -> Result<(), DeckError> {
        let bytes = std::fs::read(path).map_err(|e| DeckError::new(ErrorKind::CannotOpenScript(path.display().to_string(), error::io_reason(&e))))?;
        let text = reader::decode_deck(&bytes);
        let physical: Vec<String> = text.split('\n').map(|s| s.to_string()).collect();
        let lines = reader::split_logical_lines(&text);
        self.files.push(InputFile { path: path.to_path_buf(), lines, physical, pos: 0 });
        Ok(())
    }

    fn main_loop(&mut self) -> Result<(), DeckError> {
        loop {
            let Some(f) = self.files.last_mut() else { return Ok(()) };
            if f.pos >= f.lines.len() {
                if let Some(label) = self.label_search.take() {
                    // Nothing ran during the search, so the current command is still the `jump`: point at its label.
                    let e = DeckError::illegal("Label wasn't found in input script").with_help(format!("no `label {}` after the `jump` in this file", label)).at_word(2);
                    return Err(self.locate_current(e));
                }
                self.files.pop();
                continue;
            }
            let line = f.lines[f.pos].clone();
            f.pos += 1;
            let path = f.path.clone();
            let physical = f.physical.clone();
            if let Some(label) = &self.label_search {
                // During a label search lines are neither echoed nor substituted.
                let body = &line.text[..line::comment_start(&line.text)];
                let mut w = body.split_whitespace();
                if w.next() == Some("label") && w.next() == Some(label.as_str()) {
                    // The label line ends the search without being echoed (LAMMPS echoes only while no label
                    // is sought, and its `label` command only clears the search).
                    self.label_search = None;
                }
                continue;
            }
            self.console.echo_line(&line.text);
            let r = self.execute_line(&path, &line, &physical).and_then(|()| signals::stop_if_signalled(self, None));
            if let Err(e) = r {
                if self.check_only() && !matches!(e.kind, ErrorKind::Quit(_)) {
                    check::on_failure(self, e);
                    continue;
                }
                return Err(e);
            }
        }
    }

    /// Parses and executes one logical line: comment strip, `$` substitution, words, command.
    pub fn execute_line(&mut self, path: &Path, line: &LogicalLine, physical: &[String]) -> Result<(), DeckError> {
        let body_len = line::comment_start(&line.text);
        let body = line.text[..body_len].to_string();
        self.cur = Current { file: path.to_path_buf(), line: Some(line.clone()), physical: physical.to_vec(), words: Vec::new(), raw: line.text.trim_end().to_string() };
        let subst = self.substitute(&body)?;
        for e in &subst.echoes {
            self.console.echo_line(e);
        }
        let words = line::split_words(&subst).map_err(|e| self.script_error(e))?;
        if words.is_empty() {
            return Ok(());
        }
        self.cur.words = words.clone();
        let r = commands::dispatch(self, &words);
        r.map_err(|e| check::explain_missing_file(self, self.locate_current(e)))
    }

    /// `$` substitution of a line at parse time, resolving against our variables.
    pub fn substitute(&mut self, text: &str) -> Result<line::Substituted, DeckError> {
        self.substitute_with(text, line::substitute).map_err(|(e, off)| self.locate_offset(e, off, 1))
    }

    /// Substitution at execution time (`print`, `fix print`, `if`): quotes are not protected.
    pub fn substitute_all(&mut self, text: &str) -> Result<String, DeckError> {
        self.substitute_all_at(text).map_err(|(e, _)| e)
    }

    /// Execution-time substitution of word `i` of the current command (`print`, `if`, `variable string`).
    /// A failure is located at its `$` inside the word when the word's bytes are the user's own (quoted
    /// text is not substituted at parse time), otherwise at the word.
    pub fn substitute_word(&mut self, i: usize) -> Result<String, DeckError> {
        let text = self.cur.words.get(i).map(|w| w.text.clone()).unwrap_or_default();
        self.substitute_all_at(&text).map_err(|(e, off)| {
            let inside = self.verbatim_word_start(i).and_then(|start| self.location_at(start + off, 1));
            let e = match inside {
                Some(loc) => e.at(loc),
                None => e,
            };
            self.err_at(i, e)
        })
    }

    /// Byte offset in the current line where the text of word `i` begins, if the word was written as is
    /// (optionally in quotes) rather than produced by substitution.
    fn verbatim_word_start(&self, i: usize) -> Option<usize> {
        let w = self.cur.words.get(i)?;
        let raw = self.cur.line.as_ref()?.text.get(w.start..w.end)?;
        if !w.quoted {
            return (raw == w.text).then_some(w.start);
        }
        ["\"\"\"", "\"", "'"].iter().find_map(|q| {
            let inner = raw.strip_prefix(q)?.strip_suffix(q)?;
            (inner == w.text).then_some(w.start + q.len())
        })
    }

    fn substitute_all_at(&mut self, text: &str) -> Result<String, (DeckError, usize)> {
        self.substitute_with(text, line::substitute_all).map(|s| s.text)
    }

    /// Runs one of the script layer's substitution passes with our variables as the resolver. On failure,
    /// the error is the resolver's own (an undefined variable, a bad formula) when it was one, else the
    /// script layer's, with its byte offset in `text`.
    fn substitute_with(
        &mut self,
        text: &str,
        pass: fn(&str, &mut dyn FnMut(SubstRef<'_>, usize) -> Result<String, ScriptError>) -> Result<line::Substituted, ScriptError>,
    ) -> Result<line::Substituted, (DeckError, usize)> {
        let mut failure: Option<DeckError> = None;
        let r = {
            let mut resolve = |r: SubstRef<'_>, offset: usize| -> Result<String, ScriptError> {
                self.resolve(r).map_err(|e| {
                    let message = e.kind.to_string();
                    failure = Some(e);
                    ScriptError::Other { message, offset }
                })
            };
            pass(text, &mut resolve)
        };
        r.map_err(|se| (failure.unwrap_or_else(|| DeckError::new(ErrorKind::Script(se.to_string()))), se.offset()))
    }

    fn resolve(&mut self, r: SubstRef<'_>) -> Result<String, DeckError> {
        match r {
            SubstRef::Name(name) => {
                let v = self.vars.get(name).cloned().ok_or_else(|| {
                    let help = error::did_you_mean(name, self.vars.names()).unwrap_or_else(|| "define it with `variable` before this line, or pass `-var`".into());
                    DeckError::new(ErrorKind::IllegalVariable(name.to_string())).with_help(help)
                })?;
                match v {
                    variables::VarStyle::Equal { .. } => {
                        let x = self.eval_variable(name)?;
                        Ok(crate::formats::cfmt::g(x, 15))
                    }
                    variables::VarStyle::Atom { .. } | variables::VarStyle::AtomFile { .. } => Err(DeckError::illegal(format!("Variable {}: atom-style variable in substitution", name))),
                    variables::VarStyle::Format { .. } => {
                        let text = self.env().format_value(name).map_err(|e| DeckError::new(ErrorKind::Script(e.message)))?;
                        text.ok_or_else(|| DeckError::new(ErrorKind::IllegalVariable(name.to_string())))
                    }
                    other => Ok(env::string_value(&other)),
                }
            }
            SubstRef::Immediate { expr, format } => {
                let e = crate::script::formula::parse(expr).map_err(|e| DeckError::new(ErrorKind::Script(e.to_string())))?;
                let x = self.eval_expr(&e)?;
                line::format_immediate(x, format, 0).map_err(|e| DeckError::new(ErrorKind::Script(e.to_string())))
            }
        }
    }

    /// The formulas' view of the interpreter: variables, computes, the system, the generators, thermo's norm.
    pub fn env(&mut self) -> Env<'_> {
        let norm = self.thermo_norm();
        Env {
            vars: &self.vars,
            computes: &self.computes,
            sys: self.sys.as_ref(),
            regions: &self.regions,
            clock: self.clock,
            rng: &mut self.rng,
            norm,
            depth: 0,
            invoked: &self.invoked,
            atom_rng: &mut self.atom_rng,
            thermo_temp: self.thermo.temp.as_deref(),
            thermo_press: self.thermo.press.as_deref(),
            fixes: &self.output_fixes,
            part: self.opts.universe.world,
        }
    }

    /// Evaluates a parsed formula against the current state.
    pub fn eval_expr(&mut self, e: &crate::script::formula::Expr) -> Result<f64, DeckError> {
        let mut env = self.env();
        crate::script::formula::eval(e, &mut env).map_err(|e| DeckError::new(ErrorKind::Script(e.to_string())))
    }

    /// `Region::prematch` before a command tests atoms against a region: a moving region's variables evaluated now
    /// set where it is.
    pub fn pose_region(&mut self, id: &str) -> Result<(), DeckError> {
        let Some(k) = self.regions.iter().position(|r| r.id == id) else { return Ok(()) };
        if !self.regions[k].dynamic() {
            return Ok(());
        }
        let mut names = Vec::new();
        self.regions[k].motion_variables(&mut names);
        let values = self.eval_variables(&names)?;
        self.regions[k].set_pose(&values);
        Ok(())
    }

    /// The values of equal-style variables, evaluated now in the order given (a region's motion variables).
    pub fn eval_variables(&mut self, names: &[String]) -> Result<Vec<f64>, DeckError> {
        names.iter().map(|n| self.eval_variable(n)).collect()
    }

    /// Value of an equal-style (or numeric) variable, full precision (no %.15g round trip).
    pub fn eval_variable(&mut self, name: &str) -> Result<f64, DeckError> {
        match self.vars.get(name) {
            Some(variables::VarStyle::Equal { expr, .. }) => {
                let prefixed = |m: String| DeckError::new(ErrorKind::Script(env::name_variable_error(name, m)));
                let expr = expr.clone().map_err(prefixed)?;
                let mut env = self.env();
                crate::script::formula::eval(&expr, &mut env).map_err(|e| prefixed(e.to_string()))
            }
            Some(variables::VarStyle::Format { .. }) => self.env().numeric_value(name).map_err(|e| DeckError::new(ErrorKind::Script(e.message))),
            Some(other) => Ok(env::atof(&env::string_value(other))),
            None => Err(DeckError::new(ErrorKind::IllegalVariable(name.to_string()))),
        }
    }

    pub fn take_override(&mut self, name: &str) -> Option<String> {
        let v = self.overrides.get(name).cloned();
        if v.is_some() {
            self.used_overrides.insert(name.to_string());
        }
        v
    }

    /// Overrides never matched by a `variable` command (probably a typo on the command line).
    pub fn unused_overrides(&self) -> Vec<String> {
        self.overrides.keys().filter(|k| !self.used_overrides.contains(*k)).cloned().collect()
    }

    // ----- flow control used by commands -----

    pub fn jump(&mut self, file: &str, label: Option<&str>) -> Result<(), DeckError> {
        if self.jump_skip {
            self.jump_skip = false;
            return Ok(());
        }
        if self.check_only() {
            let key = (self.cur.file.clone(), self.cur.line.as_ref().map(|l| l.first_line).unwrap_or(0));
            if !self.jumps_taken.insert(key) {
                return Ok(());
            }
        } else if !self.jump_states.insert(self.jump_fingerprint(file, label)) {
            return Err(DeckError::illegal(format!("Infinite loop: jump {} {} comes back with every variable and the step as they were the last time", file, label.unwrap_or("")).trim_end().to_string())
                .at_word(0)
                .with_help("nothing in this loop changes: advance its loop variable with `next` before the `jump` (LAMMPS would repeat it forever)"));
        }
        if file == "SELF" {
            if let Some(f) = self.files.last_mut() {
                f.pos = 0;
            }
        } else {
            self.files.pop();
            self.open_file(Path::new(file))?;
        }
        self.label_search = label.map(|s| s.to_string());
        Ok(())
    }

    /// The interpreter is deterministic, so coming back to the same `jump` with the same variables, step and
    /// random state means the deck repeats forever.
    fn jump_fingerprint(&self, file: &str, label: Option<&str>) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (file, label, &self.cur.file, self.cur.line.as_ref().map(|l| l.first_line), self.files.len()).hash(&mut h);
        self.sys.as_ref().map(|s| (s.step, s.atoms.len(), s.fixes.len())).hash(&mut h);
        for name in self.vars.names() {
            name.hash(&mut h);
            format!("{:?}", self.vars.get(name)).hash(&mut h);
        }
        format!("{:?}", self.rng).hash(&mut h);
        h.finish()
    }

    pub fn include(&mut self, file: &str) -> Result<(), DeckError> {
        // LAMMPS's `maxfile` (16 input files open at once): an include of itself would otherwise recurse
        // until memory runs out.
        if self.files.len() >= 16 {
            return Err(DeckError::illegal("Too many nested levels of input scripts").at_word(1).with_help("an include chain 16 files deep: does a file include itself?"));
        }
        self.open_file(Path::new(file))
    }

    pub fn set_jump_skip(&mut self) {
        self.jump_skip = true;
    }

    // ----- locating errors -----

    pub fn script_error(&self, e: ScriptError) -> DeckError {
        let off = e.offset();
        self.locate_offset(DeckError::new(ErrorKind::Script(e.to_string())), off, 1)
    }

    /// Location of byte `offset` of the current logical line.
    pub fn location_at(&self, offset: usize, len: usize) -> Option<Location> {
        let line = self.cur.line.as_ref()?;
        let (ln, col) = line.loc(offset);
        let source_line = self.cur.physical.get(ln.wrapping_sub(1)).cloned().unwrap_or_default();
        Some(Location { file: self.cur.file.clone(), line: ln, col, len, source_line })
    }

    pub fn word_location(&self, word: usize) -> Option<Location> {
        let w = self.cur.words.get(word)?;
        let len = self.cur.line.as_ref().map(|l| l.text.get(w.start..w.end).map(|s| s.chars().count()).unwrap_or(1)).unwrap_or(1);
        self.location_at(w.start, len.max(1))
    }

    fn locate_offset(&self, mut e: DeckError, offset: usize, len: usize) -> DeckError {
        if e.location.is_none() {
            e.location = self.location_at(offset, len);
        }
        if e.last_command.is_none() {
            e.last_command = Some(self.cur.raw.clone());
        }
        e
    }

    /// Fills in location (first word unless the command already chose one) and `Last command`.
    pub fn locate_current(&self, mut e: DeckError) -> DeckError {
        if e.location.is_none() {
            e.location = self.word_location(e.word.unwrap_or(0)).or_else(|| self.word_location(0));
        }
        if e.last_command.is_none() && !self.cur.raw.is_empty() {
            e.last_command = Some(self.cur.raw.clone());
        }
        e
    }

    /// An error located at word `i` of the current command.
    pub fn err_at(&self, i: usize, e: DeckError) -> DeckError {
        let mut e = e;
        if e.location.is_none() {
            e.location = self.word_location(i).or_else(|| self.word_location(0));
        }
        e
    }

    /// Flush everything written so far (before exiting on an error).
    pub fn flush_outputs(&mut self) {
        for d in &mut self.dumps {
            d.flush();
        }
        self.console.flush();
    }
}
