//! Screen and log streams with LAMMPS's `-echo`, `-screen` and `-log` semantics
//! (`src/lammps.cpp`, `Input::file`): `utils::logmesg` writes to both, echo goes where asked.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Echo {
    None,
    Screen,
    Log,
    Both,
}

pub struct Console {
    screen: Option<Box<dyn Write>>,
    log: Option<BufWriter<File>>,
    /// The log file's name, and the first failure to write it (a full disk): LAMMPS ignores it and exits 0
    /// with a log cut short; the binary reports it at the end (`log_failure`).
    log_name: Option<String>,
    log_failed: Option<String>,
    pub echo: Echo,
}

impl Console {
    pub fn new(screen: Option<Box<dyn Write>>, log: Option<&Path>, append: bool) -> std::io::Result<Console> {
        let log_name = log.map(|p| p.display().to_string());
        let log = match log {
            Some(p) => {
                let f = super::open_text(p, append)?;
                Some(BufWriter::new(f))
            }
            None => None,
        };
        Ok(Console { screen, log, log_name, log_failed: None, echo: Echo::Log })
    }

    /// A console that writes nothing (for `check`).
    pub fn silent() -> Console {
        Console { screen: None, log: None, log_name: None, log_failed: None, echo: Echo::None }
    }

    /// Screen and log (`utils::logmesg`).
    pub fn message(&mut self, text: &str) {
        self.screen_only(text);
        self.log_only(text);
    }

    pub fn screen_only(&mut self, text: &str) {
        if let Some(s) = &mut self.screen {
            let _ = s.write_all(text.as_bytes());
        }
    }

    pub fn log_only(&mut self, text: &str) {
        if let Some(l) = &mut self.log {
            if let Err(e) = l.write_all(text.as_bytes()) {
                self.note_log_failure(&e);
            }
        }
    }

    fn note_log_failure(&mut self, e: &std::io::Error) {
        if self.log_failed.is_none() {
            let name = self.log_name.clone().unwrap_or_else(|| "log".into());
            self.log_failed = Some(format!("cannot write the log file {name}: {}; it is cut short", crate::interpreter::error::io_reason(e)));
        }
    }

    /// The first failure to write the log, if any (after `flush`, which writes what was buffered).
    pub fn log_failure(&self) -> Option<&str> {
        self.log_failed.as_deref()
    }

    /// An input line, echoed where `-echo` says.
    pub fn echo_line(&mut self, line: &str) {
        let mut t = line.trim_end_matches('\n').to_string();
        t.push('\n');
        match self.echo {
            Echo::None => {}
            Echo::Screen => self.screen_only(&t),
            Echo::Log => self.log_only(&t),
            Echo::Both => self.message(&t),
        }
    }

    pub fn warning(&mut self, text: &str) {
        self.message(&format!("WARNING: {}\n", text));
    }

    /// Switch the log file (`log` command).
    pub fn set_log(&mut self, path: Option<&Path>, append: bool) -> std::io::Result<()> {
        self.flush();
        self.log_name = path.map(|p| p.display().to_string());
        self.log = match path {
            Some(p) => Some(BufWriter::new(super::open_text(p, append)?)),
            None => None,
        };
        Ok(())
    }

    pub fn flush(&mut self) {
        if let Some(s) = &mut self.screen {
            let _ = s.flush();
        }
        if let Some(l) = &mut self.log {
            if let Err(e) = l.flush() {
                self.note_log_failure(&e);
            }
        }
    }
}
