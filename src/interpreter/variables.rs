//! Named variables of the styles the thesis decks use (`src/variable.cpp`): index, loop, equal,
//! string, atom (stored), internal. Equal formulas are parsed once and evaluated lazily.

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

    /// `next` for index/loop variables: returns true when any was exhausted (and removed).
    pub fn next(&mut self, names: &[String]) -> Result<bool, String> {
        let mut style0: Option<&'static str> = None;
        for n in names {
            let v = self.map.get(n).ok_or_else(|| format!("Invalid variable '{}' in next command", n))?;
            let s = v.style_name();
            match style0 {
                None => style0 = Some(s),
                Some(s0) if s0 != s => return Err("All variables in next command must have same style".into()),
                _ => {}
            }
        }
        if !matches!(style0, Some("index") | Some("loop")) {
            return Err("Invalid variable style with next command".into());
        }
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

/// Parses a formula, mapping grammar errors to the message LAMMPS prints.
pub fn parse_formula(text: &str) -> Result<Expr, String> {
    formula::parse(text).map_err(|e| e.to_string())
}
