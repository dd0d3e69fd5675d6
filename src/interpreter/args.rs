//! Typed access to a command's words with LAMMPS's messages (`utils::numeric`, `utils::inumeric`,
//! `utils::bounds`); every error remembers which word it is about.

use super::error::DeckError;
use crate::script::line::Word;

pub struct Args<'a> {
    pub words: &'a [Word],
}

impl<'a> Args<'a> {
    pub fn new(words: &'a [Word]) -> Args<'a> {
        Args { words }
    }
    pub fn len(&self) -> usize {
        self.words.len()
    }
    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }
    pub fn word(&self, i: usize) -> &'a str {
        self.words.get(i).map(|w| w.text.as_str()).unwrap_or("")
    }
    pub fn has(&self, i: usize) -> bool {
        i < self.words.len()
    }
    pub fn command(&self) -> &'a str {
        self.word(0)
    }

    /// `Illegal <cmd> command`, pointed at word `i`.
    pub fn illegal(&self, i: usize) -> DeckError {
        DeckError::illegal(format!("Illegal {} command", self.command())).at_word(i.min(self.len().saturating_sub(1)))
    }

    pub fn require(&self, n: usize) -> Result<(), DeckError> {
        if self.len() < n {
            Err(self.illegal(self.len()).with_help(format!("`{}` needs at least {} arguments here", self.command(), n - 1)))
        } else {
            Ok(())
        }
    }

    pub fn num(&self, i: usize) -> Result<f64, DeckError> {
        let w = self.word(i);
        if !self.has(i) {
            return Err(self.illegal(i));
        }
        parse_numeric(w).ok_or_else(|| DeckError::illegal(format!("Expected floating point parameter instead of '{}' in input script or data file", w)).at_word(i))
    }

    pub fn int(&self, i: usize) -> Result<i64, DeckError> {
        let w = self.word(i);
        if !self.has(i) {
            return Err(self.illegal(i));
        }
        w.parse::<i64>().map_err(|_| DeckError::illegal(format!("Expected integer parameter instead of '{}' in input script or data file", w)).at_word(i))
    }

    pub fn yes_no(&self, i: usize) -> Result<bool, DeckError> {
        match self.word(i) {
            "yes" => Ok(true),
            "no" => Ok(false),
            _ => Err(self.illegal(i)),
        }
    }

    /// `utils::bounds`: `N`, `*`, `N*`, `*N`, `N*M` within 1..=nmax.
    pub fn bounds(&self, i: usize, nmax: usize) -> Result<(usize, usize), DeckError> {
        let w = self.word(i);
        let bad = || DeckError::illegal(format!("Numeric index {} is out of bounds (1-{})", w, nmax)).at_word(i);
        let parse = |s: &str| s.parse::<usize>().map_err(|_| DeckError::illegal(format!("Invalid range string: {}", w)).at_word(i));
        let (lo, hi) = if w == "*" {
            (1, nmax)
        } else if let Some(rest) = w.strip_prefix('*') {
            (1, parse(rest)?)
        } else if let Some(rest) = w.strip_suffix('*') {
            (parse(rest)?, nmax)
        } else if let Some((a, b)) = w.split_once('*') {
            (parse(a)?, parse(b)?)
        } else {
            let n = parse(w)?;
            (n, n)
        };
        if lo < 1 || hi > nmax || lo > hi {
            return Err(bad());
        }
        Ok((lo, hi))
    }
}

/// LAMMPS's `utils::numeric`: a plain decimal or exponent number, nothing trailing.
pub fn parse_numeric(w: &str) -> Option<f64> {
    let b = w.as_bytes();
    if b.is_empty() {
        return None;
    }
    let ok = b.iter().all(|c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.' | b'e' | b'E'));
    if !ok {
        return None;
    }
    w.parse::<f64>().ok()
}
