//! `sablier check`: every problem of a deck in one pass, each marked as a feature sablier lacks, an error LAMMPS
//! would also give, or a consequence of an earlier problem; as text for people and JSON for scripts, with warnings
//! and the scene plan of each distinct run. LAMMPS stops at its first error (`Error::all`); check goes on as LAMMPS
//! would have had the command succeeded (`recover`), so each later command is judged on its own.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::contacts::{self, ContactReport};
use super::error::{DeckError, ErrorKind};
use super::lammps_names;
use super::plan::RunPlan;
use super::Interpreter;
use crate::script::line::Word;

/// What a problem is to the user.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// LAMMPS runs this; sablier does not have it yet.
    Unsupported,
    /// LAMMPS would stop here too, with this text.
    Error,
    /// Only a consequence of an earlier problem (`Found::origin`): it goes away with that one.
    Follows,
}

/// A problem as found: the error, its kind, and the command's physical lines.
#[derive(Clone, Debug)]
pub struct Found {
    pub error: DeckError,
    pub kind: Kind,
    /// Index in `Interpreter::problems` of the problem this one follows from (always a root, not a follower).
    pub origin: Option<usize>,
    /// First and last physical line of the command (a `&` continuation spans several).
    pub lines: Option<(usize, usize)>,
}

/// What a failed command would have defined: later commands that need it fail because of that failure, and
/// are reported as following from it.
#[derive(Clone, Debug, PartialEq)]
enum Thing {
    Compute(String),
    Fix(String),
    Dump(String),
    Region(String),
    Group(String),
    Variable(String),
    /// A box made from what the deck says (`stand_in_box`); `types` says whether its type count is the deck's.
    Box { types: bool },
    /// `change_box`: the boundary and extent LAMMPS would have set.
    BoxChange,
    Dimension,
    Lattice,
    PairStyle,
    AtomStyle,
}

/// The things failed commands would have defined, with the problem each follows from.
#[derive(Clone, Debug, Default)]
pub struct StandIns {
    entries: Vec<(Thing, usize)>,
}

/// The commands whose words are scanned past a first unsupported one (`rescan`): those that define or set
/// something. Commands that run, read or jump are judged once.
const RESCANNED: &[&str] = &[
    "atom_modify", "atom_style", "boundary", "comm_modify", "compute", "compute_modify", "create_atoms", "create_box",
    "delete_atoms", "dump", "dump_modify", "fix", "fix_modify", "group", "lattice", "neigh_modify", "neighbor",
    "pair_coeff", "pair_style", "processors", "read_data", "region", "set", "thermo_modify", "thermo_style", "timer",
    "velocity",
];

/// Records the failure of the current command in check mode: its kind, every other unsupported word of the line,
/// and what it would have defined (`recover`).
pub fn on_failure(it: &mut Interpreter, e: DeckError) {
    let words = it.cur.words.clone();
    let texts = command_texts(it, &words);
    // check walks each loop body twice (a jump is taken once): report a problem once, but stand in for the
    // command each time (a region that could not be deleted must be gone on every pass).
    let seen = it.problems.iter().position(|p| p.error.kind == e.kind && p.error.location == e.location);
    let (root, done) = match seen {
        Some(k) => (it.problems[k].origin.unwrap_or(k), false),
        None => {
            let origin = follows_from(it, &e, &texts);
            let idx = push(it, e.clone(), origin);
            let done = matches!(e.kind, ErrorKind::Unsupported(_)) && rescan(it, &words, &e);
            it.cur.words = words;
            (origin.unwrap_or(idx), done)
        }
    };
    register(it, &texts, root);
    if !done {
        recover(it, &texts);
    }
}

/// Records a problem found outside a command (the deck itself cannot be opened).
pub fn record(it: &mut Interpreter, e: DeckError) {
    // `quit` ends the deck where it stands: not a problem.
    if matches!(e.kind, ErrorKind::Quit(_)) {
        return;
    }
    push(it, e, None);
}

fn push(it: &mut Interpreter, e: DeckError, origin: Option<usize>) -> usize {
    let kind = match (&e.kind, origin) {
        (ErrorKind::Unsupported(_), _) => Kind::Unsupported,
        // A data file's content sablier cannot take (a triclinic box) comes back from the reader as its error.
        (ErrorKind::Illegal(m), _) if m.contains("not supported by sablier") => Kind::Unsupported,
        (_, Some(_)) => Kind::Follows,
        _ => Kind::Error,
    };
    let origin = if kind == Kind::Follows { origin } else { None };
    let lines = it.cur.line.as_ref().map(|l| (l.first_line, l.last_line));
    it.problems.push(Found { error: e, kind, origin, lines });
    it.problems.len() - 1
}

/// The command's words; when it failed before its words were split (a `$` substitution), its raw words.
fn command_texts(it: &Interpreter, words: &[Word]) -> Vec<String> {
    if words.is_empty() {
        let raw = &it.cur.raw;
        raw[..crate::script::line::comment_start(raw)].split_whitespace().map(|s| s.to_string()).collect()
    } else {
        words.iter().map(|w| w.text.clone()).collect()
    }
}

/// Within a line, every unsupported word, not only the first: the command is tried again without the unsupported
/// word and as few of the words after it as parse (its arguments), and a new unsupported word further on is
/// reported too. An attempt that succeeds leaves the command's effect in place, the nearest LAMMPS's own; an
/// attempt failing otherwise says nothing (it is not the user's line). Returns whether an attempt succeeded.
fn rescan(it: &mut Interpreter, words: &[Word], first: &DeckError) -> bool {
    if !words.first().is_some_and(|w| RESCANNED.contains(&w.text.as_str())) {
        return false;
    }
    let Some(mut at) = first.word.filter(|&i| i > style_slot(&words[0].text) && i < words.len()) else { return false };
    loop {
        let mut next = None;
        for k in at + 1..=words.len() {
            let trial: Vec<Word> = words[..at].iter().chain(&words[k..]).cloned().collect();
            it.cur.words = trial.clone();
            let said = (it.warnings.len(), it.plan.notes.len());
            match super::commands::dispatch(it, &trial) {
                Ok(()) => return true,
                Err(e) => {
                    // A failed attempt is check's, not the deck's: what it said goes with it.
                    it.warnings.truncate(said.0);
                    it.plan.notes.truncate(said.1);
                    let e = it.locate_current(e);
                    match (&e.kind, e.word) {
                        // At the place of the dropped word, a word is another unsupported keyword if LAMMPS has
                        // it as one, or once the dropped one's arguments are gone too and it is not a number.
                        (ErrorKind::Unsupported(_), Some(j)) if j > at || (j == at && j < trial.len() && (lammps_names::is_keyword(&trial[0].text, &trial[j].text) || k > at + 1 && trial[j].text.parse::<f64>().is_err())) => {
                            next = Some((e, j + (k - at)));
                            break;
                        }
                        _ => continue,
                    }
                }
            }
        }
        let Some((e, orig)) = next else { return false };
        if !it.problems.iter().any(|p| p.error.kind == e.kind && p.error.location == e.location) {
            push(it, e, None);
        }
        at = orig;
    }
}

/// The last word that chooses a style (`fix ID group STYLE`): what comes after it depends on it, so an
/// unsupported style ends the scan.
fn style_slot(command: &str) -> usize {
    match command {
        "fix" | "compute" => 3,
        "dump" => 4,
        "region" | "group" => 2,
        "pair_style" | "atom_style" | "units" | "lattice" => 1,
        _ => 0,
    }
}

/// The failed command's IDs, as stand-ins for later commands.
fn register(it: &mut Interpreter, w: &[String], root: usize) {
    let word = |i: usize| w.get(i).cloned().unwrap_or_default();
    let thing = match word(0).as_str() {
        "compute" => Thing::Compute(word(1)),
        "fix" => Thing::Fix(word(1)),
        "dump" => Thing::Dump(word(1)),
        "region" if word(2) != "delete" => Thing::Region(word(1)),
        "group" => Thing::Group(word(1)),
        "variable" => Thing::Variable(word(1)),
        "read_data" | "read_restart" | "create_box" => Thing::Box { types: word(0) == "create_box" },
        "change_box" => Thing::BoxChange,
        "dimension" => Thing::Dimension,
        "lattice" => Thing::Lattice,
        "pair_style" => Thing::PairStyle,
        "atom_style" => Thing::AtomStyle,
        _ => return,
    };
    if !it.standins.entries.iter().any(|(t, _)| *t == thing) {
        it.standins.entries.push((thing, root));
    }
}

/// Goes on as LAMMPS would have had the command succeeded, where later commands depend on it: a box (from the
/// data file's header when the file can be read, here or beside the deck), an empty group, a region that is
/// everywhere, a variable, a deleted region gone.
fn recover(it: &mut Interpreter, w: &[String]) {
    let word = |i: usize| w.get(i).map(|s| s.as_str()).unwrap_or("");
    match word(0) {
        "read_data" | "read_restart" | "create_box" if it.sys.is_none() => {
            let types = if word(0) == "create_box" { word(1).parse().ok() } else { None };
            stand_in_box(it, word(0), word(1), types);
            if let Some(note) = it.sys.as_ref().map(|s| format!("a stand-in box for the failed {} ({} atom types, no atoms) judges the commands after it", word(0), s.ntypes)) {
                it.plan.notes.push(note);
            }
        }
        "group" if it.sys.as_ref().is_some_and(|s| s.group_bit(word(1)).is_none()) => synthetic(it, &["group", word(1), "empty"]),
        "region" if word(2) == "delete" => it.regions.retain(|r| r.id != word(1)),
        "region" if !it.regions.iter().any(|r| r.id == word(1)) => synthetic(it, &["region", word(1), "block", "INF", "INF", "INF", "INF", "INF", "INF"]),
        "variable" if it.vars.get(word(1)).is_none() && !word(1).is_empty() => {
            it.vars.insert(word(1), super::variables::VarStyle::Str("1".into()));
        }
        _ => {}
    }
}

/// Runs a command of check's own (a stand-in) at the place of the current one; its failure is not the user's.
fn synthetic(it: &mut Interpreter, texts: &[&str]) {
    let (start, end) = it.cur.words.first().map(|w| (w.start, w.end)).unwrap_or((0, 0));
    let words: Vec<Word> = texts.iter().map(|t| Word { text: t.to_string(), start, end, quoted: false }).collect();
    let saved = std::mem::replace(&mut it.cur.words, words.clone());
    let _ = super::commands::dispatch(it, &words);
    it.cur.words = saved;
}

/// The box a failed `read_data` / `read_restart` / `create_box` stands for: the data file's header (box and type
/// count) when the file is here or beside the deck, else a unit box; `types` from `create_box N`.
fn stand_in_box(it: &mut Interpreter, command: &str, file: &str, types: Option<usize>) {
    use crate::engine::atoms::Atoms;
    use crate::engine::domain::Domain;
    use crate::engine::system::System;
    use crate::engine::Vec3;
    let header = if command == "read_data" { beside_or_here(it, file).and_then(|p| data_header(&p)) } else { None };
    let (lo, hi, ntypes, known) = match header {
        Some((lo, hi, n)) => (lo, hi, n, true),
        None => ([-0.5; 3], [0.5; 3], types.unwrap_or(STAND_IN_TYPES), types.is_some()),
    };
    let domain = Domain::new(it.boundary, Vec3::new(lo[0], lo[1], lo[2]), Vec3::new(hi[0], hi[1], hi[2]));
    let mut sys = System::new(it.units, Atoms::default(), domain, ntypes.clamp(1, 1000));
    sys.sort = it.sort.clone();
    it.sys = Some(sys);
    super::commands::apply_pending(it);
    if let Some((Thing::Box { types }, _)) = it.standins.entries.iter_mut().find(|(t, _)| matches!(t, Thing::Box { .. })) {
        *types = known;
    }
}

/// Atom types of a stand-in box when nothing says how many: enough for the decks we know; a type beyond them is
/// reported as following from the failed box command.
const STAND_IN_TYPES: usize = 16;

/// A file a deck names, where LAMMPS opens it (the working directory), else beside the deck.
fn beside_or_here(it: &Interpreter, file: &str) -> Option<PathBuf> {
    let here = PathBuf::from(file);
    if here.is_file() {
        return Some(here);
    }
    beside_the_deck(it, file)
}

/// `file` beside the current deck file, when it is not found from the working directory but is there.
pub fn beside_the_deck(it: &Interpreter, file: &str) -> Option<PathBuf> {
    let p = Path::new(file);
    if file.is_empty() || p.is_absolute() || p.exists() {
        return None;
    }
    let dir = it.cur.file.parent().filter(|d| !d.as_os_str().is_empty())?;
    let there = dir.join(p);
    there.is_file().then_some(there)
}

/// LAMMPS opens the files a deck names from the working directory (`fopen` of the name as written); when the
/// file is missing there but is beside the deck, the user likely ran from elsewhere: say so.
pub fn explain_missing_file(it: &Interpreter, e: DeckError) -> DeckError {
    let text = e.kind.to_string();
    if !text.starts_with("Cannot open") {
        return e;
    }
    let found = it.cur.words.iter().skip(1).find_map(|w| text.contains(&w.text).then(|| beside_the_deck(it, &w.text)).flatten().map(|p| (w.text.clone(), p)));
    match found {
        Some((name, there)) => {
            let dir = there.parent().map(|d| d.display().to_string()).unwrap_or_default();
            let help = format!("`{name}` is not in the working directory but is beside the deck, as {}: LAMMPS opens the files a deck names from the directory it runs in; run from {dir}", there.display());
            DeckError { help: Some(help), ..e }
        }
        None => e,
    }
}

/// Box bounds and type count from a data file's header (the lines before the first section), tilt ignored.
fn data_header(path: &Path) -> Option<([f64; 3], [f64; 3], usize)> {
    let text = std::fs::read(path).ok()?;
    let text = String::from_utf8_lossy(&text);
    let (mut lo, mut hi, mut types) = ([-0.5; 3], [0.5; 3], 1usize);
    for line in text.lines().skip(1) {
        let body = line.split('#').next().unwrap_or("").trim();
        let w: Vec<&str> = body.split_whitespace().collect();
        match w.as_slice() {
            [] => continue,
            [n, "atom", "types"] => types = n.parse().ok()?,
            [a, b, l, h] if l.len() == 3 && l.ends_with("lo") && h.ends_with("hi") => {
                let k = usize::from(l.as_bytes()[0].checked_sub(b'x')?);
                if k > 2 {
                    return None;
                }
                lo[k] = a.parse().ok()?;
                hi[k] = b.parse().ok()?;
            }
            [first, ..] if first.parse::<f64>().is_err() => break,
            _ => continue,
        }
    }
    Some((lo, hi, types))
}

/// The earlier problem a new one follows from: the command uses what a failed command would have defined.
fn follows_from(it: &Interpreter, e: &DeckError, w: &[String]) -> Option<usize> {
    let message = e.kind.to_string();
    let raw = &it.cur.raw;
    // What the message names (the box, the dimension) is the cause before an ID the line merely uses; among
    // equals, the latest failure.
    let by_message = it.standins.entries.iter().rev().find(|(t, _)| names(t, &message, w));
    by_message.or_else(|| it.standins.entries.iter().rev().find(|(t, _)| uses(t, &message, raw, w))).map(|(_, root)| *root)
}

/// Whether the message is about a thing with no ID that a failed command would have set.
fn names(thing: &Thing, message: &str, w: &[String]) -> bool {
    match thing {
        Thing::Box { types } => message.contains("before simulation box is defined") || (!types && (message.contains("atom type") || message.contains("pair coeffs"))),
        Thing::BoxChange => message.contains("periodic") || message.contains("boundary"),
        Thing::Dimension => message.contains("dimension") || message.contains("2d"),
        Thing::Lattice => message.contains("lattice"),
        Thing::PairStyle => w.first().is_some_and(|c| c == "pair_coeff") || message.contains("pair style") || message.contains("Pair style"),
        Thing::AtomStyle => message.contains("atom style") || message.contains("atom attribute"),
        _ => false,
    }
}

/// Whether the command uses an ID a failed command would have defined.
fn uses(thing: &Thing, message: &str, raw: &str, w: &[String]) -> bool {
    let cmd = w.first().map(|s| s.as_str()).unwrap_or("");
    let at = |i: usize, name: &str| w.get(i).is_some_and(|s| s == name);
    let after = |key: &str, name: &str| w.windows(2).any(|p| p[0] == key && p[1] == name);
    let reference = |prefix: &str, name: &str| w.iter().skip(1).any(|s| mentions(s, prefix, name));
    match thing {
        Thing::Compute(id) => reference("c_", id) || (matches!(cmd, "compute" | "compute_modify" | "uncompute") && at(1, id)) || after("temp", id) || after("press", id),
        Thing::Fix(id) => reference("f_", id) || (matches!(cmd, "fix" | "unfix" | "fix_modify") && at(1, id)),
        Thing::Dump(id) => matches!(cmd, "dump" | "dump_modify" | "undump") && at(1, id),
        Thing::Region(id) => {
            after("region", id)
                || (cmd == "region" && (at(1, id) || (matches!(w.get(2).map(|s| s.as_str()), Some("union" | "intersect")) && w.iter().skip(4).any(|s| s == id))))
                || (cmd == "create_box" && at(2, id))
        }
        Thing::Group(id) => {
            after("group", id)
                || (matches!(cmd, "fix" | "compute" | "dump") && at(2, id))
                || (matches!(cmd, "velocity" | "displace_atoms") && at(1, id))
                || (cmd == "group" && (at(1, id) || w.iter().skip(3).any(|s| s == id)))
        }
        Thing::Variable(name) => {
            reference("v_", name) || (matches!(cmd, "next" | "variable") && w.iter().skip(1).any(|s| s == name)) || raw.contains(&format!("${{{name}}}")) || (name.len() == 1 && raw.contains(&format!("${name}"))) || message.contains(&format!("variable {name}"))
        }
        _ => false,
    }
}

/// Whether `text` has `prefix` + `name` as a whole reference (`c_name`, `c_name[2]`, inside a formula too).
fn mentions(text: &str, prefix: &str, name: &str) -> bool {
    let needle = format!("{prefix}{name}");
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    text.match_indices(&needle).any(|(k, _)| {
        let before = text[..k].chars().next_back();
        let after = text[k + needle.len()..].chars().next();
        !before.is_some_and(ident) && !after.is_some_and(ident)
    })
}

/// Where a problem's origin is: the file and line of the command it follows from.
#[derive(Serialize, Debug, Clone, PartialEq)]
pub struct Origin {
    pub file: Option<String>,
    pub line: Option<usize>,
}

#[derive(Serialize, Debug)]
pub struct Problem {
    pub kind: Kind,
    pub message: String,
    pub file: Option<String>,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub word_length: Option<usize>,
    /// First and last physical line of the command (to comment it out, `&` continuations included).
    pub lines: Option<[usize; 2]>,
    pub help: Option<String>,
    /// For kind `follows`: the problem it follows from.
    pub follows_from: Option<Origin>,
}

/// The verdict in numbers: what to add to sablier, what to mend in the deck, and what goes away with them.
#[derive(Serialize, Debug, Default, PartialEq)]
pub struct Summary {
    pub features_missing: usize,
    pub deck_errors: usize,
    pub follow_on: usize,
}

impl Summary {
    pub fn line(&self) -> String {
        let plural = |n: usize, one: &str, many: &str| format!("{} {}", n, if n == 1 { one } else { many });
        let mut s = format!("{}, {}", plural(self.features_missing, "feature missing", "features missing"), plural(self.deck_errors, "deck error", "deck errors"));
        if self.follow_on > 0 {
            s += &format!(" ({} from them)", plural(self.follow_on, "more problem follows", "more problems follow"));
        }
        s
    }
}

#[derive(Serialize, Debug)]
pub struct Report {
    pub deck: String,
    pub ok: bool,
    pub summary: Summary,
    pub problems: Vec<Problem>,
    pub warnings: Vec<String>,
    pub overrides: Vec<String>,
    pub notes: Vec<String>,
    pub runs: Vec<RunPlan>,
    /// The contacts of every scene (each distinct one once), for scripts that want the physics only.
    pub pairs: Vec<ContactReport>,
}

impl Report {
    pub fn from_interpreter(it: &Interpreter, deck: &std::path::Path) -> Report {
        let origin = |k: Option<usize>| {
            k.and_then(|k| it.problems.get(k)).map(|o| Origin { file: o.error.location.as_ref().map(|l| l.file.display().to_string()), line: o.error.location.as_ref().map(|l| l.line) })
        };
        let problems = it
            .problems
            .iter()
            .map(|p| {
                let e = &p.error;
                Problem {
                    kind: p.kind,
                    message: e.kind.to_string(),
                    file: e.location.as_ref().map(|l| l.file.display().to_string()),
                    line: e.location.as_ref().map(|l| l.line),
                    column: e.location.as_ref().map(|l| l.col),
                    word_length: e.location.as_ref().map(|l| l.len),
                    lines: p.lines.map(|(a, b)| [a, b]),
                    help: e.help.clone(),
                    follows_from: origin(p.origin),
                }
            })
            .collect::<Vec<_>>();
        let count = |k: Kind| problems.iter().filter(|p| p.kind == k).count();
        let summary = Summary { features_missing: count(Kind::Unsupported), deck_errors: count(Kind::Error), follow_on: count(Kind::Follows) };
        Report {
            deck: deck.display().to_string(),
            ok: problems.is_empty(),
            summary,
            problems,
            warnings: it.warnings.clone(),
            overrides: it.plan.overrides_applied.clone(),
            notes: it.plan.notes.clone(),
            runs: it.plan.runs.clone(),
            pairs: distinct_contacts(&it.plan.runs),
        }
    }

    /// The problems as lines, each root followed by what follows from it (indented).
    fn problem_lines(&self) -> String {
        let at = |p: &Problem| format!("{}:{}:{}", p.file.clone().unwrap_or_default(), p.line.unwrap_or(0), p.column.unwrap_or(0));
        let label = |k: Kind| match k {
            Kind::Unsupported => "unsupported by sablier",
            Kind::Error => "error (LAMMPS too)",
            Kind::Follows => "follows",
        };
        let mut s = String::new();
        for p in self.problems.iter().filter(|p| p.kind != Kind::Follows) {
            s += &format!("  {}: {}: {}\n", at(p), label(p.kind), p.message);
            let here = Origin { file: p.file.clone(), line: p.line };
            for f in self.problems.iter().filter(|f| f.kind == Kind::Follows && f.follows_from.as_ref() == Some(&here)) {
                s += &format!("      {}: follows from line {}: {}\n", at(f), p.line.unwrap_or(0), f.message);
            }
        }
        s
    }

    pub fn text(&self) -> String {
        let mut s = format!("deck: {}\n", self.deck);
        if self.problems.is_empty() {
            s += "verdict: no unsupported commands or errors found\n";
        } else {
            s += &format!("verdict: {}\n", self.summary.line());
            s += &self.problem_lines();
        }
        for w in &self.warnings {
            s += &format!("warning: {}\n", w);
        }
        for o in &self.overrides {
            s += &format!("override: {}\n", o);
        }
        for n in &self.notes {
            s += &format!("note: {}\n", n);
        }
        for (k, r) in self.runs.iter().enumerate() {
            s += &format!(
                "scene {} ({} run command(s), {} steps): {} atoms, {} types, boundary {}, dt {}, skin {}\n",
                k + 1,
                r.count,
                r.steps,
                r.atoms,
                r.types,
                r.boundary,
                r.timestep,
                r.skin
            );
            for p in &r.pairs {
                s += &format!("  pair {}: {} [{}]\n", p.types, p.terms, p.source);
            }
            for f in &r.fixes {
                s += &format!("  {}\n", f);
            }
            for o in &r.outputs {
                s += &format!("  output: {}\n", o);
            }
            for c in &r.contacts {
                s += &contacts::describe(c);
            }
            if !r.left_out.is_empty() {
                s += &format!("  left out: {}\n", r.left_out.join(", "));
            }
        }
        s
    }
}

fn distinct_contacts(runs: &[RunPlan]) -> Vec<ContactReport> {
    let mut out: Vec<ContactReport> = Vec::new();
    for c in runs.iter().flat_map(|r| &r.contacts) {
        if !out.contains(c) {
            out.push(c.clone());
        }
    }
    out
}
