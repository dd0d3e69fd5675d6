//! Script control: variable, next, label, jump, include, if, print, shell, log, echo
//! (`src/input.cpp`, `src/variable.cpp`).

use std::rc::Rc;

use crate::interpreter::args::Args;
use crate::interpreter::error::{DeckError, ErrorKind};
use crate::interpreter::variables::{parse_formula, read_atomfile, FileReader, NextSources, VarStyle};
use crate::interpreter::Interpreter;
use crate::outputs::console::Echo;
use crate::script::reader::LogicalLine;

/// The variable styles `variable` accepts (`python` is refused: no embedded interpreter).
pub const VARIABLE_STYLES: &[&str] = &["index", "loop", "world", "universe", "uloop", "string", "getenv", "file", "atomfile", "format", "equal", "atom", "internal"];

pub fn variable(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    let name = a.word(1).to_string();
    let style = a.word(2);
    if style == "delete" {
        it.vars.remove(&name);
        return Ok(());
    }
    let mut vals: Vec<String> = (3..a.len()).map(|i| a.word(i).to_string()).collect();
    let overridden = it.take_override(&name);
    if let Some(ov) = overridden.clone() {
        it.plan.overrides_applied.push(format!("{} = {} (was `{}`)", name, ov, vals.join(" ")));
        vals = match style {
            "loop" => {
                let pad = vals.last().map(|s| s == "pad").unwrap_or(false);
                let mut v = vec![ov];
                if pad {
                    v.push("pad".into());
                }
                v
            }
            _ => vec![ov],
        };
    }
    // An index or loop variable that exists already, of any style, is kept as it is (LAMMPS's Variable::set
    // returns before looking at the style), so a deck's -var overrides and earlier definitions win.
    if matches!(style, "index" | "loop") && it.vars.contains(&name) {
        if style == "index" && vals.is_empty() {
            return Err(a.illegal(2));
        }
        return Ok(());
    }
    if let Some(existing) = it.vars.get(&name) {
        let ex = existing.style_name();
        if ex != style && !(ex == "index" && style == "loop") && !(ex == "loop" && style == "index") {
            return Err(DeckError::illegal("Cannot redefine variable as a different style").at_word(2));
        }
    }
    match style {
        "index" => {
            if vals.is_empty() {
                return Err(a.illegal(2));
            }
            if it.vars.contains(&name) {
                return Ok(());
            }
            it.vars.insert(&name, VarStyle::Index { values: vals, which: 0 });
        }
        "loop" => {
            if it.vars.contains(&name) {
                return Ok(());
            }
            let mut v = vals.clone();
            let pad = v.last().map(|s| s == "pad").unwrap_or(false);
            if pad {
                v.pop();
            }
            let parse = |s: &str, k: usize| s.parse::<i64>().map_err(|_| DeckError::illegal(format!("Expected integer parameter instead of '{}' in input script or data file", s)).at_word(k));
            let (first, last) = match v.len() {
                1 => (1, parse(&v[0], 3)?),
                2 => (parse(&v[0], 3)?, parse(&v[1], 4)?),
                _ => return Err(a.illegal(3)),
            };
            // LAMMPS: "Illegal variable command" when N1 > N2 or N2 < 0 (and N <= 0 for one bound).
            if last < first || last < 0 || (v.len() == 1 && last <= 0) {
                return Err(DeckError::illegal("Illegal variable command").at_word(3));
            }
            it.vars.insert(&name, VarStyle::Loop { first, last, which: 0, pad: usize::from(pad) });
        }
        "equal" | "atom" => {
            if vals.len() != 1 {
                return Err(DeckError::illegal("Illegal variable command").at_word(4.min(a.len() - 1)).with_help("a formula with spaces must be one quoted word"));
            }
            let text = vals[0].clone();
            let expr = parse_formula(&text).map(Rc::new);
            if let Err(m) = &expr {
                if it.check_only() {
                    it.advise_at(3, format!("variable {}: {} (LAMMPS reports it only when the variable is used)", name, m));
                }
            }
            let v = if style == "equal" { VarStyle::Equal { text, expr } } else { VarStyle::Atom { text, expr } };
            it.vars.insert(&name, v);
        }
        "string" => {
            if vals.len() != 1 {
                return Err(DeckError::illegal("Illegal variable command").at_word(4.min(a.len() - 1)));
            }
            // The deck's own word is located on errors; an --override value has no place in the deck.
            let s = if overridden.is_some() { it.substitute_all(&vals[0])? } else { it.substitute_word(3)? };
            it.vars.insert(&name, VarStyle::Str(s));
        }
        "internal" => {
            if vals.len() != 1 {
                return Err(a.illegal(3));
            }
            let x = a.num(3)?;
            it.vars.insert(&name, VarStyle::Internal(x));
        }
        "world" | "universe" | "uloop" => shared_variable(it, a, &name, style, vals)?,
        "getenv" => {
            if vals.len() != 1 {
                return Err(DeckError::illegal("Illegal variable command").at_word(4.min(a.len() - 1)));
            }
            // Redefining a getenv variable replaces it (LAMMPS removes and re-adds it, so it moves to the end).
            it.vars.remove(&name);
            it.vars.insert(&name, VarStyle::Getenv(vals.remove(0)));
        }
        "format" => {
            if vals.len() != 2 {
                return Err(DeckError::illegal("Illegal variable command").at_word(5.min(a.len() - 1)));
            }
            if it.vars.contains(&name) {
                return Ok(());
            }
            // `Variable::set` accepts `%[0-9 ]*\.[0-9]+[efgEFG]` anywhere in the string.
            if !has_float_conversion(&vals[1]) {
                return Err(DeckError::illegal("Incorrect conversion in format string").at_word(4));
            }
            it.vars.insert(&name, VarStyle::Format { var: vals[0].clone(), fmt: vals[1].clone() });
        }
        "file" | "atomfile" => {
            if vals.len() != 1 {
                return Err(DeckError::illegal("Illegal variable command").at_word(4.min(a.len() - 1)));
            }
            if it.vars.contains(&name) {
                return Ok(());
            }
            let mut reader = FileReader::open(&vals[0]).map_err(|m| DeckError::illegal(m).at_word(3))?;
            let v = if style == "file" {
                reader.value = reader.next_word().map_err(|m| DeckError::illegal(m).at_word(3))?.ok_or_else(|| DeckError::illegal("File variable could not read value").at_word(3))?;
                VarStyle::File(reader)
            } else {
                if it.sys.is_none() || !it.atom_map {
                    return Err(DeckError::illegal("Cannot use atomfile-style variable unless an atom map exists").at_word(2));
                }
                let values = read_atomfile(&mut reader, &Sources(it, None)).map_err(|m| DeckError::illegal(m).at_word(3))?;
                let values = values.ok_or_else(|| DeckError::illegal("Atomfile variable could not read values").at_word(3))?;
                VarStyle::AtomFile { reader, values: Rc::new(values) }
            };
            it.vars.insert(&name, v);
        }
        "python" => {
            return Err(DeckError::unsupported("Variable style python").at_word(2).with_help("sablier embeds no Python interpreter; compute the value in the deck or pass it with -var"));
        }
        "vector" => {
            return Err(DeckError::unsupported("Variable style vector").at_word(2).with_help(
                "sablier has no vector-style formulas yet: give the vector's elements to fix ave/time as c_ID[I] or f_ID[I], or the whole vector of a compute or fix with mode vector",
            ));
        }
        // LAMMPS 29Sep2021 knows no other style (`timer` came later): its own error.
        _ => return Err(DeckError::illegal("Illegal variable command").at_word(2)),
    }
    Ok(())
}

/// world, universe and uloop variables: values shared out among the partitions (`Variable::set`).
fn shared_variable(it: &mut Interpreter, a: &Args, name: &str, style: &str, vals: Vec<String>) -> Result<(), DeckError> {
    let u = it.opts.universe.clone();
    if it.vars.contains(name) {
        return Ok(());
    }
    let v = match style {
        "world" => {
            if vals.is_empty() {
                return Err(a.illegal(2));
            }
            if vals.len() != u.worlds {
                return Err(DeckError::illegal("World variable count doesn't match # of partitions").at_word(3));
            }
            VarStyle::World { values: vals, which: u.world }
        }
        "universe" => {
            if vals.is_empty() {
                return Err(a.illegal(2));
            }
            VarStyle::Universe { values: vals, which: u.world }
        }
        _ => {
            if vals.is_empty() || vals.len() > 2 || (vals.len() == 2 && vals[1] != "pad") {
                return Err(a.illegal(2));
            }
            let n = a.int(3)?;
            let pad = if vals.len() == 2 { n.to_string().len() } else { 0 };
            VarStyle::ULoop { n: n.max(0) as usize, which: u.world, pad }
        }
    };
    let count = |v: &VarStyle| match v {
        VarStyle::Universe { values, .. } => Some(values.len()),
        VarStyle::ULoop { n, .. } => Some(*n),
        _ => None,
    };
    let own = count(&v).unwrap_or(u.worlds);
    if own < u.worlds {
        return Err(DeckError::illegal("Universe/uloop variable count < # of partitions").at_word(3));
    }
    let shared = match &v {
        VarStyle::World { .. } => format!("one value per partition, this one's: {}", crate::interpreter::env::string_value(&v)),
        _ => format!("{own} values handed out among {} partition(s) through {}", u.worlds, crate::interpreter::universe::COUNTER),
    };
    it.plan.notes.push(format!("variable {name} {style}: {shared}"));
    // `check` writes no files.
    if count(&v).is_some() {
        if !it.check_only() {
            u.reset_counter().map_err(|m| DeckError::illegal(m).at_word(2))?;
        }
        if it.vars.names().filter_map(|n| it.vars.get(n).and_then(count)).any(|m| m != own) {
            return Err(DeckError::illegal("All universe/uloop variables must have same # of values").at_word(3));
        }
    }
    it.vars.insert(name, v);
    Ok(())
}

/// Whether a format string holds a conversion `Variable::set` accepts: `%`, digits or blanks, `.`, digits, e/f/g.
fn has_float_conversion(f: &str) -> bool {
    let b = f.as_bytes();
    (0..b.len()).filter(|&i| b[i] == b'%').any(|i| {
        let mut j = i + 1;
        while j < b.len() && (b[j].is_ascii_digit() || b[j] == b' ') {
            j += 1;
        }
        if j >= b.len() || b[j] != b'.' {
            return false;
        }
        j += 1;
        let digits = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        j > digits && j < b.len() && b"efgEFG".contains(&b[j])
    })
}

/// `next`'s view of the interpreter: the universe counter and the atoms an atomfile may name.
struct Sources<'a>(&'a Interpreter, Option<usize>);

impl NextSources for Sources<'_> {
    fn next_universe_index(&mut self) -> Result<usize, String> {
        // `check` walks a loop once and touches no counter file: it takes the first value after the partitions'.
        if self.0.check_only() {
            return Ok(self.0.opts.universe.worlds);
        }
        let i = self.0.opts.universe.take_next()?;
        self.1 = Some(i);
        Ok(i)
    }
    fn atom_exists(&self, tag: i64) -> bool {
        self.0.sys.as_ref().is_some_and(|s| s.atoms.tag.contains(&tag))
    }
    fn max_tag(&self) -> i64 {
        self.0.sys.as_ref().and_then(|s| s.atoms.tag.iter().copied().max()).unwrap_or(0)
    }
}

pub fn next(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    let names: Vec<String> = (1..a.len()).map(|i| a.word(i).to_string()).collect();
    let mut vars = std::mem::take(&mut it.vars);
    let mut sources = Sources(it, None);
    let r = vars.next(&names, &mut sources);
    let drawn = sources.1;
    it.vars = vars;
    if let Some(i) = drawn {
        // `Variable::next` reports each universe value handed out (1-based) on the universe screen and log.
        let line = format!("Increment via next: value {} on partition {}\n", i + 1, it.opts.universe.world);
        if it.opts.universe.announce(&line).is_none() {
            it.console.message(&line);
        }
    }
    match r {
        Ok(true) => {
            it.set_jump_skip();
            Ok(())
        }
        Ok(false) => Ok(()),
        Err(m) => Err(DeckError::illegal(m).at_word(1)),
    }
}

/// `quit [status]` (`Input::quit`): ends the run here with that exit status; LAMMPS's `Error::done` closes the
/// outputs and exits without the wall-time line.
pub fn quit(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    let status = match a.len() {
        1 => 0,
        2 => a.int(1)? as i32,
        _ => return Err(DeckError::illegal("Illegal quit command").at_word(2)),
    };
    let at = it.word_location(0).map(|l| format!(" at line {}", l.line)).unwrap_or_default();
    it.plan.notes.push(format!("quit{at}: the deck ends there with exit status {status}"));
    Err(DeckError::new(ErrorKind::Quit(status)))
}

pub fn label(_it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(a.len().min(2)));
    }
    Ok(())
}

pub fn jump(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() < 2 || a.len() > 3 {
        return Err(a.illegal(1));
    }
    let label = if a.has(2) { Some(a.word(2).to_string()) } else { None };
    let file = a.word(1).to_string();
    it.jump(&file, label.as_deref()).map_err(|e| e.at_word(1))
}

pub fn include(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    it.include(a.word(1)).map_err(|e| e.at_word(1))
}

/// `if "cond" then "cmd" ... [elif "cond" "cmd" ...] [else "cmd" ...]`: conditions are substituted
/// and evaluated in order, lazily; the first true branch runs its commands as lines.
pub fn if_command(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(4)?;
    if a.word(2) != "then" {
        return Err(a.illegal(2));
    }
    let mut branches: Vec<(Option<(String, usize)>, Vec<String>, usize)> = Vec::new();
    let mut cond = Some((a.word(1).to_string(), 1));
    let mut cmds = Vec::new();
    let mut start = 3;
    let mut i = 3;
    while i < a.len() {
        match a.word(i) {
            "elif" => {
                if !a.has(i + 1) {
                    return Err(a.illegal(i));
                }
                branches.push((cond.take(), std::mem::take(&mut cmds), start));
                cond = Some((a.word(i + 1).to_string(), i + 1));
                i += 2;
                start = i;
            }
            "else" => {
                branches.push((cond.take(), std::mem::take(&mut cmds), start));
                i += 1;
                start = i;
            }
            w => {
                cmds.push(w.to_string());
                i += 1;
            }
        }
    }
    branches.push((cond, cmds, start));
    for (c, cmds, at) in branches {
        let test = match c {
            None => true,
            Some((_, k)) => {
                let cond = it.substitute_word(k)?;
                evaluate_boolean(&cond).map_err(|e| e.at_word(k))?
            }
        };
        if test {
            if cmds.is_empty() {
                return Err(a.illegal(at));
            }
            for c in cmds {
                run_one(it, &c)?;
            }
            return Ok(());
        }
    }
    Ok(())
}

/// `Variable::evaluate_boolean`: numbers with comparison and logic operators, or string (in)equality.
/// The condition of `if`/`elif`, already substituted: LAMMPS's Boolean grammar (`script::boolean`), not the
/// formula grammar of equal-style variables.
fn evaluate_boolean(cond: &str) -> Result<bool, DeckError> {
    crate::script::boolean::evaluate(cond).map(|v| v != 0.0).map_err(|e| {
        DeckError::illegal(e.to_string()).with_help("numbers and strings with ! < <= > >= == != && || |^ and parentheses; strings compare with == and != only; no arithmetic: use $(...) for a formula")
    })
}

/// Executes a command string as one line (`Input::one`), keeping the caller's location.
pub fn run_one(it: &mut Interpreter, text: &str) -> Result<(), DeckError> {
    let saved = it.cur.clone();
    let line = LogicalLine::single(text, saved.line.as_ref().map(|l| l.first_line).unwrap_or(1));
    it.console.echo_line(text);
    let path = saved.file.clone();
    let physical = saved.physical.clone();
    let r = it.execute_line(&path, &line, &physical);
    it.cur = saved;
    r
}

pub fn print(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    let text = it.substitute_word(1)?;
    let mut screen = true;
    let mut universe = false;
    let mut file: Option<(String, bool, usize)> = None;
    let mut i = 2;
    while i < a.len() {
        match a.word(i) {
            "file" | "append" if a.has(i + 1) => {
                file = Some((a.word(i + 1).to_string(), a.word(i) == "append", i + 1));
                i += 2;
            }
            "screen" if a.has(i + 1) => {
                screen = a.yes_no(i + 1)?;
                i += 2;
            }
            "universe" if a.has(i + 1) => {
                universe = a.yes_no(i + 1)?;
                i += 2;
            }
            _ => return Err(a.illegal(i)),
        }
    }
    // With one partition LAMMPS's universe screen and log are the screen and log themselves: `universe yes`
    // prints the text there once more (twice with `screen yes`).
    for _ in 0..(screen as usize + universe as usize) {
        it.console.message(&format!("{}\n", text));
    }
    if let Some((f, append, at)) = file {
        if !it.check_only() {
            use std::io::Write;
            let mut fh = crate::outputs::open_text(std::path::Path::new(&f), append)
                .map_err(|e| DeckError::illegal(format!("Cannot open print file {}: {}", f, crate::interpreter::error::io_reason(&e))).at_word(at))?;
            writeln!(fh, "{}", text).map_err(|e| DeckError::runtime(format!("Cannot write print file {}: {}", f, crate::interpreter::error::io_reason(&e))))?;
        }
    }
    Ok(())
}

/// `shell`: the sub-commands LAMMPS runs itself; a failure is only a warning, as in LAMMPS.
pub fn shell(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if it.check_only() {
        return Ok(());
    }
    let sub = a.word(1);
    let rest: Vec<String> = (2..a.len()).map(|i| a.word(i).to_string()).collect();
    let fail = |it: &mut Interpreter, what: &str, e: std::io::Error| {
        let msg = match e.kind() {
            std::io::ErrorKind::AlreadyExists => "File exists".to_string(),
            std::io::ErrorKind::NotFound => "No such file or directory".to_string(),
            _ => os_message(&e),
        };
        it.warn(format!("Shell command '{}' failed with error '{}'", what, msg));
    };
    match sub {
        "mkdir" => {
            for d in &rest {
                let mut b = std::fs::DirBuilder::new();
                #[cfg(unix)]
                {
                    use std::os::unix::fs::DirBuilderExt;
                    b.mode(0o750);
                }
                if let Err(e) = b.create(d) {
                    fail(it, "mkdir", e);
                }
            }
        }
        "rmdir" => {
            for d in &rest {
                if let Err(e) = std::fs::remove_dir(d) {
                    fail(it, "rmdir", e);
                }
            }
        }
        "rm" => {
            for d in &rest {
                if let Err(e) = std::fs::remove_file(d) {
                    fail(it, "rm", e);
                }
            }
        }
        "mv" => {
            if rest.len() != 2 {
                return Err(a.illegal(2));
            }
            if let Err(e) = std::fs::rename(&rest[0], &rest[1]) {
                fail(it, "mv", e);
            }
        }
        "cd" => {
            if rest.len() != 1 {
                return Err(a.illegal(2));
            }
            if let Err(e) = std::env::set_current_dir(&rest[0]) {
                fail(it, "cd", e);
            }
        }
        "putenv" => {
            for kv in &rest {
                let (k, v) = kv.split_once('=').unwrap_or((kv.as_str(), ""));
                std::env::set_var(k, v);
            }
        }
        _ => {
            let cmd: Vec<String> = (1..a.len()).map(|i| a.word(i).to_string()).collect();
            let status = std::process::Command::new("sh").arg("-c").arg(cmd.join(" ")).status();
            match status {
                Ok(s) if s.success() => {}
                Ok(_) => it.warn("Shell command returned with non-zero status"),
                Err(e) => it.warn(format!("Shell command failed with error '{}'", os_message(&e))),
            }
        }
    }
    Ok(())
}

pub fn log(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if it.check_only() {
        return Ok(());
    }
    let append = a.word(2) == "append";
    let f = a.word(1);
    let path = if f == "none" { None } else { Some(std::path::PathBuf::from(f)) };
    it.console.set_log(path.as_deref(), append).map_err(|e| DeckError::illegal(format!("Cannot open logfile {}: {}", f, crate::interpreter::error::io_reason(&e))).at_word(1))
}

pub fn echo(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    it.console.echo = match a.word(1) {
        "none" => Echo::None,
        "screen" => Echo::Screen,
        "log" => Echo::Log,
        "both" => Echo::Both,
        _ => return Err(a.illegal(1)),
    };
    Ok(())
}

/// An I/O error as C's `strerror` words it, as LAMMPS prints it: Rust's text without its " (os error N)".
fn os_message(e: &std::io::Error) -> String {
    let t = e.to_string();
    match t.find(" (os error ") {
        Some(k) => t[..k].to_string(),
        None => t,
    }
}
