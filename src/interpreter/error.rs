//! Deck errors a user can act on: LAMMPS's own wording (so `grep` on LAMMPS docs works) plus
//! the file, line and column of the offending word, the line itself and a caret under it.

use std::fmt::Write as _;
use std::path::PathBuf;

/// Where in a deck something is: file, 1-based line and column, the physical line's text and
/// the length of the underlined word (in chars).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Location {
    pub file: PathBuf,
    pub line: usize,
    pub col: usize,
    pub len: usize,
    pub source_line: String,
}

/// What went wrong, in LAMMPS's words where LAMMPS has words for it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ErrorKind {
    #[error("Unknown command: {0}")]
    UnknownCommand(String),
    #[error("{0}")]
    Illegal(String),
    #[error("{0} (not supported by sablier)")]
    Unsupported(String),
    #[error("Substitution for illegal variable {0}")]
    IllegalVariable(String),
    #[error("Cannot open input script {0}: {1}")]
    CannotOpenScript(String, String),
    #[error("{0}")]
    Script(String),
    #[error("{0}")]
    Runtime(String),
    /// SIGINT or SIGTERM: not an error in the deck; exit status 130 (`signals.rs`).
    #[error("{0}")]
    Interrupted(String),
    /// The deck's `quit [status]`: not an error; the run ends at once with that exit status (`Error::done`).
    #[error("quit {0}")]
    Quit(i32),
}

#[derive(Clone, Debug, PartialEq)]
pub struct DeckError {
    pub kind: ErrorKind,
    pub location: Option<Location>,
    /// The raw input line as LAMMPS prints it after `Last command:`.
    pub last_command: Option<String>,
    pub help: Option<String>,
    /// Index of the offending word in the current command, located by the interpreter.
    pub word: Option<usize>,
    /// The parser knows LAMMPS refuses this word here too, although LAMMPS knows it elsewhere (a `dump_modify`
    /// keyword of another dump style): the error stays LAMMPS's, not "not supported".
    pub lammps_refuses: bool,
}

impl std::fmt::Display for DeckError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.kind)
    }
}

impl std::error::Error for DeckError {}

impl DeckError {
    pub fn new(kind: ErrorKind) -> DeckError {
        DeckError { kind, location: None, last_command: None, help: None, word: None, lammps_refuses: false }
    }
    pub fn illegal(msg: impl Into<String>) -> DeckError {
        DeckError::new(ErrorKind::Illegal(msg.into()))
    }
    pub fn unsupported(msg: impl Into<String>) -> DeckError {
        DeckError::new(ErrorKind::Unsupported(msg.into()))
    }
    pub fn runtime(msg: impl Into<String>) -> DeckError {
        DeckError::new(ErrorKind::Runtime(msg.into()))
    }
    pub fn with_help(mut self, help: impl Into<String>) -> DeckError {
        self.help = Some(help.into());
        self
    }
    /// Marks the error as LAMMPS's own verdict on the word (see `lammps_refuses`).
    pub fn lammps_too(mut self) -> DeckError {
        self.lammps_refuses = true;
        self
    }
    pub fn at_word(mut self, i: usize) -> DeckError {
        if self.word.is_none() {
            self.word = Some(i);
        }
        self
    }
    pub fn at(mut self, loc: Location) -> DeckError {
        if self.location.is_none() {
            self.location = Some(loc);
        }
        self
    }

    /// The two LAMMPS lines (`ERROR: ...`, `Last command: ...`) for screen and log.
    pub fn lammps_lines(&self) -> String {
        let mut s = format!("ERROR: {}\n", self.kind);
        if let Some(c) = &self.last_command {
            let _ = writeln!(s, "Last command: {}", c);
        }
        s
    }

    /// The located report for stderr: `file:line:col`, the line, a caret under the word, help.
    pub fn located_report(&self) -> String {
        let mut s = format!("error: {}\n", self.kind);
        if let Some(loc) = &self.location {
            let _ = writeln!(s, "  --> {}:{}:{}", loc.file.display(), loc.line, loc.col);
            let num = loc.line.to_string();
            let pad = " ".repeat(num.len());
            let _ = writeln!(s, "{} |", pad);
            let _ = writeln!(s, "{} | {}", num, loc.source_line.trim_end_matches(['\n', '\r']));
            let caret_pad: String = loc
                .source_line
                .chars()
                .take(loc.col.saturating_sub(1))
                .map(|c| if c == '\t' { '\t' } else { ' ' })
                .collect();
            let _ = writeln!(s, "{} | {}{}", pad, caret_pad, "^".repeat(loc.len.max(1)));
        }
        if let Some(h) = &self.help {
            let _ = writeln!(s, "  = help: {}", h);
        }
        s
    }
}

/// The C library's text for an I/O error (`No such file or directory`), as LAMMPS prints it, without
/// Rust's ` (os error 2)` suffix.
pub fn io_reason(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error ") {
        Some(k) if s.ends_with(')') => s[..k].to_string(),
        _ => s,
    }
}

/// The closest candidate by edit distance, for "did you mean" help lines.
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = edit_distance(word, c);
        if d <= 2.max(word.len() / 4) && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| format!("did you mean `{}`?", c))
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let sub = prev[j - 1] + usize::from(a[i - 1] != b[j - 1]);
            cur[j] = sub.min(prev[j] + 1).min(cur[j - 1] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}
