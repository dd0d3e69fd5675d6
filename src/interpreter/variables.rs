//! Named variables (`src/variable.cpp`): index, loop, world, universe, uloop, equal, string, atom, internal,
//! getenv, format, file and atomfile. Equal formulas are parsed once and evaluated lazily; file-style variables
//! read their file a value at a time, at definition and at each `next`, as `VarReader` does.

use std::collections::HashMap;

use crate::script::formula::{self, Expr};

#[derive(Clone, Debug)]
pub enum VarStyle {
    Index { values: Vec<String>, which: usize },
    /// `loop N1 N2 [pad]`: current value is first + which.
    Loop { first: i64, last: i64, which: usize, pad: usize },
    /// The parse result is kept as LAMMPS reports formula errors only when the variable is used.
    Equal { text: String, expr: Result<std::rc::Rc<Expr>, String> },
    Str(String),
    Atom { text: String, expr: Result<std::rc::Rc<Expr>, String> },
    Internal(f64),
    /// `world v0 v1 ...`: one value per partition, this partition's for good.
    World { values: Vec<String>, which: usize },
    /// `universe v0 v1 ...`: partition k starts at value k; `next` takes the next unused one across partitions.
    Universe { values: Vec<String>, which: usize },
    /// `uloop N [pad]`: as universe over 1..N.
    ULoop { n: usize, which: usize, pad: usize },
    /// `getenv NAME`: the environment variable at each use ("" when unset).
    Getenv(String),
    /// `format NAME FMT`: equal-style variable NAME printed with FMT at each use.
    Format { var: String, fmt: String },
    /// `file PATH`: the current value and where the next one starts.
    File(FileReader),
    /// `atomfile PATH`: per-atom values by atom ID (0 for atoms the file does not list).
    AtomFile { reader: FileReader, values: std::rc::Rc<HashMap<i64, f64>> },
}

/// A file read a line at a time (`VarReader`): its path and the byte offset of the next unread line, so the
/// value can be cloned with the variable table and the file is read lazily, as LAMMPS keeps it open.
#[derive(Clone, Debug)]
pub struct FileReader {
    pub path: std::path::PathBuf,
    pub offset: u64,
    pub value: String,
}

impl FileReader {
    pub fn open(path: &str) -> Result<FileReader, String> {
        std::fs::File::open(path).map_err(|e| format!("Cannot open file variable file {}: {}", path, crate::interpreter::error::io_reason(&e)))?;
        Ok(FileReader { path: path.into(), offset: 0, value: String::new() })
    }

    /// The next line as `VarReader::read_scalar` sees it: `#` comments cut, blank lines skipped, the first word
    /// kept (LAMMPS ends the value at its first blank). `None` at the end of the file.
    pub fn next_word(&mut self) -> Result<Option<String>, String> {
        loop {
            let Some(line) = self.next_line()? else { return Ok(None) };
            let body = &line[..line.find('#').unwrap_or(line.len())];
            if let Some(w) = body.split(|c: char| " \t\n\r\x0c".contains(c)).find(|w| !w.is_empty()) {
                return Ok(Some(w.to_string()));
            }
        }
    }

    /// The next raw line (without its newline), `None` at the end of the file.
    pub fn next_line(&mut self) -> Result<Option<String>, String> {
        use std::io::{BufRead, Seek};
        let f = std::fs::File::open(&self.path).map_err(|e| format!("Cannot open file variable file {}: {}", self.path.display(), crate::interpreter::error::io_reason(&e)))?;
        let mut r = std::io::BufReader::new(f);
        r.seek(std::io::SeekFrom::Start(self.offset)).map_err(|e| e.to_string())?;
        let mut buf = Vec::new();
        let n = r.read_until(b'\n', &mut buf).map_err(|e| e.to_string())?;
        if n == 0 {
            return Ok(None);
        }
        self.offset += n as u64;
        while buf.last().is_some_and(|b| *b == b'\n' || *b == b'\r') {
            buf.pop();
        }
        Ok(Some(String::from_utf8_lossy(&buf).into_owned()))
    }
}

impl VarStyle {
    pub fn style_name(&self) -> &'static str {
        match self {
            VarStyle::Index { .. } => "index",
            VarStyle::Loop { .. } => "loop",
            VarStyle::Equal { .. } => "equal",
            VarStyle::Str(_) => "string",
            VarStyle::Atom { .. } => "atom",
            VarStyle::Internal(_) => "internal",
            VarStyle::World { .. } => "world",
            VarStyle::Universe { .. } => "universe",
            VarStyle::ULoop { .. } => "uloop",
            VarStyle::Getenv(_) => "getenv",
            VarStyle::Format { .. } => "format",
            VarStyle::File(_) => "file",
            VarStyle::AtomFile { .. } => "atomfile",
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Variables {
    map: HashMap<String, VarStyle>,
    /// Definition order, for `check` listings.
    pub order: Vec<String>,
}

impl Variables {
    pub fn get(&self, name: &str) -> Option<&VarStyle> {
        self.map.get(name)
    }
    pub fn get_mut(&mut self, name: &str) -> Option<&mut VarStyle> {
        self.map.get_mut(name)
    }
    pub fn contains(&self, name: &str) -> bool {
        self.map.contains_key(name)
    }
    pub fn insert(&mut self, name: &str, v: VarStyle) {
        if !self.map.contains_key(name) {
            self.order.push(name.to_string());
        }
        self.map.insert(name.to_string(), v);
    }
    pub fn remove(&mut self, name: &str) {
        self.map.remove(name);
        self.order.retain(|n| n != name);
    }
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.order.iter().map(|s| s.as_str())
    }

    /// `Variable::next`: advances every named variable; returns true when any was exhausted (and removed), which
    /// makes the next `jump` a no-op. Universe and uloop variables may be mixed and must all be named; they take
    /// the universe's next value from `universe` (one draw for the whole command, as LAMMPS's world does once).
    pub fn next(&mut self, names: &[String], universe: &mut dyn NextSources) -> Result<bool, String> {
        let mut style0: Option<&'static str> = None;
        for n in names {
            let v = self.map.get(n).ok_or_else(|| format!("Invalid variable '{}' in next command", n))?;
            let s = v.style_name();
            match style0 {
                None => style0 = Some(s),
                Some("universe" | "uloop") if matches!(s, "universe" | "uloop") => {}
                Some(s0) if s0 != s => return Err("All variables in next command must have same style".into()),
                _ => {}
            }
        }
        let style0 = style0.unwrap_or("");
        if !matches!(style0, "index" | "loop" | "file" | "atomfile" | "universe" | "uloop") {
            return Err("Invalid variable style with next command".into());
        }
        let shared = matches!(style0, "universe" | "uloop");
        if shared && self.order.iter().any(|n| matches!(self.map.get(n), Some(VarStyle::Universe { .. } | VarStyle::ULoop { .. })) && !names.contains(n)) {
            return Err("Next command must list all universe and uloop variables".into());
        }
        let drawn = if shared { Some(universe.next_universe_index()?) } else { None };
        let mut exhausted = false;
        for n in names {
            let done = match self.map.get_mut(n) {
                Some(VarStyle::Index { values, which }) => {
                    *which += 1;
                    *which >= values.len()
                }
                Some(VarStyle::Loop { first, last, which, .. }) => {
                    *which += 1;
                    (*which as i64) > (*last - *first)
                }
                Some(VarStyle::Universe { values, which }) => {
                    *which = drawn.unwrap_or(usize::MAX);
                    *which >= values.len()
                }
                Some(VarStyle::ULoop { n, which, .. }) => {
                    *which = drawn.unwrap_or(usize::MAX);
                    *which >= *n
                }
                Some(VarStyle::File(r)) => match r.next_word()? {
                    Some(w) => {
                        r.value = w;
                        false
                    }
                    None => true,
                },
                Some(VarStyle::AtomFile { reader, values }) => match read_atomfile(reader, universe)? {
                    Some(v) => {
                        *values = std::rc::Rc::new(v);
                        false
                    }
                    None => true,
                },
                _ => false,
            };
            if done {
                exhausted = true;
                self.remove(n);
            }
        }
        Ok(exhausted)
    }
}

/// What `next` needs from outside the variable table: the universe's shared counter and the atoms that exist.
pub trait NextSources {
    /// The next unused universe index (`tmp.lammps.variable`, see `universe.rs`).
    fn next_universe_index(&mut self) -> Result<usize, String>;
    /// Whether an atom with this ID exists, and the largest ID (LAMMPS's `map_tag_max`).
    fn atom_exists(&self, tag: i64) -> bool;
    fn max_tag(&self) -> i64;
}

/// One snapshot of an atomfile (`VarReader::read_peratom`): a count line, then that many `ID value` lines; IDs of
/// atoms that do not exist are skipped, IDs beyond the largest are an error. `None` at the end of the file.
pub fn read_atomfile(r: &mut FileReader, atoms: &dyn NextSources) -> Result<Option<HashMap<i64, f64>>, String> {
    let Some(count) = r.next_word()? else { return Ok(None) };
    let n: i64 = count.parse().map_err(|_| format!("Expected integer parameter instead of '{}' in input script or data file", count))?;
    let mut values = HashMap::new();
    for _ in 0..n.max(0) {
        let Some(line) = r.next_line()? else { return Ok(None) };
        let mut w = line.split_whitespace();
        let parsed = (w.next().and_then(|t| t.parse::<i64>().ok()), w.next().and_then(|v| v.parse::<f64>().ok()));
        let (Some(tag), Some(value)) = parsed else {
            return Err(format!("Invalid atomfile line '{}': expected an atom ID and a number", line));
        };
        if tag <= 0 || tag > atoms.max_tag() {
            return Err(format!("Invalid atom ID {} in variable file", tag));
        }
        if atoms.atom_exists(tag) {
            values.insert(tag, value);
        }
    }
    Ok(Some(values))
}

/// Parses a formula, mapping grammar errors to the message LAMMPS prints.
pub fn parse_formula(text: &str) -> Result<Expr, String> {
    formula::parse(text).map_err(|e| e.to_string())
}
