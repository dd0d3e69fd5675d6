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
    pub echo: Echo,
}

impl Console {
    pub fn new(screen: Option<Box<dyn Write>>, log: Option<&Path>, append: bool) -> std::io::Result<Console> {
        let log = match log {
            Some(p) => {
                let f = super::open_text(p, append)?;
                Some(BufWriter::new(f))
            }
            None => None,
        };
        Ok(Console { screen, log, echo: Echo::Log })
    }

    /// A console that writes nothing (for `check`).
    pub fn silent() -> Console {
        Console { screen: None, log: None, echo: Echo::None }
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
            let _ = l.write_all(text.as_bytes());
        }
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
            let _ = l.flush();
        }
    }
}
