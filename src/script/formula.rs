//! Equal-style formulas: parsed once into a tree, evaluated cheaply many times (see [`eval`]).
//! Mirrors the grammar of `Variable::evaluate`, `math_function`, `group_function` and
//! `int_between_brackets` in LAMMPS's `src/variable.cpp`, quirks included (docs/lammps-semantics.md, "The formula
//! grammar").
//!
//! LAMMPS evaluates with an operator stack; the recursive descent below gives the same trees:
//! unary `-`/`!` bind tightest (so `-2^2` = 4), `^` is left-associative (`2^3^2` = 64), there is no
//! unary `+`, and parenthesised text and function arguments are separate sub-formulas.

use nom::bytes::complete::{take_while, take_while1};
use nom::character::complete::one_of;
use nom::combinator::{opt, recognize};
use nom::{IResult, Parser};

pub use crate::script::eval::{eval, eval_constant, EvalError, FormulaEnv, StepClock};

/// A parse error in a formula, with a byte offset into the formula string.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
#[error("{message}")]
pub struct FormulaError {
    pub message: String,
    pub offset: usize,
}

impl FormulaError {
    fn new(message: impl Into<String>, offset: usize) -> FormulaError {
        FormulaError { message: message.into(), offset }
    }

    fn syntax(offset: usize) -> FormulaError {
        FormulaError::new(SYNTAX, offset)
    }

    pub fn offset(&self) -> usize {
        self.offset
    }
}

impl From<EvalError> for FormulaError {
    fn from(e: EvalError) -> FormulaError {
        FormulaError { offset: e.offset(), message: e.message }
    }
}

pub(crate) const SYNTAX: &str = "Invalid syntax in variable formula";
const BAD_MATH: &str = "Invalid math function in variable formula";

/// Binary operators, by LAMMPS precedence level (1 lowest … 7 `^`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    Or,
    Xor,
    And,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
}

impl BinOp {
    fn level(self) -> u8 {
        match self {
            BinOp::Or | BinOp::Xor => 1,
            BinOp::And => 2,
            BinOp::Eq | BinOp::Ne => 3,
            BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => 4,
            BinOp::Add | BinOp::Sub => 5,
            BinOp::Mul | BinOp::Div | BinOp::Mod => 6,
            BinOp::Pow => 7,
        }
    }
}

/// Math functions of equal-style formulas (`Variable::math_function`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MathFn {
    Sqrt,
    Exp,
    Ln,
    Log,
    Abs,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Random,
    Normal,
    Ceil,
    Floor,
    Round,
    Ramp,
    Stagger,
    Logfreq,
    Vdisplace,
    Swiggle,
    Cwiggle,
}

impl MathFn {
    fn from_name(w: &str) -> Option<MathFn> {
        Some(match w {
            "sqrt" => MathFn::Sqrt,
            "exp" => MathFn::Exp,
            "ln" => MathFn::Ln,
            "log" => MathFn::Log,
            "abs" => MathFn::Abs,
            "sin" => MathFn::Sin,
            "cos" => MathFn::Cos,
            "tan" => MathFn::Tan,
            "asin" => MathFn::Asin,
            "acos" => MathFn::Acos,
            "atan" => MathFn::Atan,
            "atan2" => MathFn::Atan2,
            "random" => MathFn::Random,
            "normal" => MathFn::Normal,
            "ceil" => MathFn::Ceil,
            "floor" => MathFn::Floor,
            "round" => MathFn::Round,
            "ramp" => MathFn::Ramp,
            "stagger" => MathFn::Stagger,
            "logfreq" => MathFn::Logfreq,
            "vdisplace" => MathFn::Vdisplace,
            "swiggle" => MathFn::Swiggle,
            "cwiggle" => MathFn::Cwiggle,
            _ => return None,
        })
    }

    /// The LAMMPS name, used in messages such as "Cannot use swiggle in variable formula between runs".
    pub fn name(self) -> &'static str {
        match self {
            MathFn::Sqrt => "sqrt",
            MathFn::Exp => "exp",
            MathFn::Ln => "ln",
            MathFn::Log => "log",
            MathFn::Abs => "abs",
            MathFn::Sin => "sin",
            MathFn::Cos => "cos",
            MathFn::Tan => "tan",
            MathFn::Asin => "asin",
            MathFn::Acos => "acos",
            MathFn::Atan => "atan",
            MathFn::Atan2 => "atan2",
            MathFn::Random => "random",
            MathFn::Normal => "normal",
            MathFn::Ceil => "ceil",
            MathFn::Floor => "floor",
            MathFn::Round => "round",
            MathFn::Ramp => "ramp",
            MathFn::Stagger => "stagger",
            MathFn::Logfreq => "logfreq",
            MathFn::Vdisplace => "vdisplace",
            MathFn::Swiggle => "swiggle",
            MathFn::Cwiggle => "cwiggle",
        }
    }

    pub fn arity(self) -> usize {
        match self {
            MathFn::Atan2 | MathFn::Ramp | MathFn::Stagger | MathFn::Vdisplace => 2,
            MathFn::Random | MathFn::Normal | MathFn::Logfreq | MathFn::Swiggle | MathFn::Cwiggle => 3,
            _ => 1,
        }
    }

    /// Functions that need the step clock of a running `run` (error between runs).
    pub fn needs_run(self) -> bool {
        matches!(self, MathFn::Ramp | MathFn::Vdisplace | MathFn::Swiggle | MathFn::Cwiggle)
    }
}

/// Group functions (`Variable::group_function`); their arguments are words, not formulas.
pub const GROUP_FUNCTIONS: &[&str] =
    &["count", "mass", "charge", "xcm", "vcm", "fcm", "bound", "gyration", "ke", "angmom", "torque", "inertia", "omega"];

/// LAMMPS special and feature functions that sablier does not implement.
const UNSUPPORTED_FUNCTIONS: &[&str] = &[
    "sum", "min", "max", "ave", "trap", "slope", "gmask", "rmask", "grmask", "next", "is_file", "extract_setting",
    "is_active", "is_available", "is_defined", "logfreq2", "logfreq3", "stride", "stride2",
];

/// Per-atom vectors a bare word may name (`Variable::is_atom_vector`); an error in equal style.
pub const ATOM_VECTORS: &[&str] =
    &["id", "mass", "type", "mol", "radius", "q", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"];

/// `MY_PI` of LAMMPS's `math_const.h`.
pub const PI: f64 = std::f64::consts::PI;
/// `version` in formulas: the release date of the oracle, 29 Sep 2021 (checked with `lmp`).
pub const LAMMPS_VERSION: f64 = 20210929.0;

/// The contents of `[…]` after `c_ID`, `f_ID` or an atom value: a positive integer or `v_name`.
#[derive(Debug, Clone, PartialEq)]
pub enum Index {
    Const(usize),
    /// Evaluated as the truncated value of the variable (`static_cast<tagint>(atof(…))`).
    Var(String),
}

/// A node of a parsed formula; `offset` is the byte offset of its token in the formula string.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub offset: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// Numbers (read as C's `atof`) and the constants PI, version, yes/no/on/off/true/false.
    Number(f64),
    Neg(Box<Expr>),
    Not(Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    Math(MathFn, Vec<Expr>),
    /// `count(g)`, `xcm(g,x)`, …: the trimmed argument words.
    Group { func: String, args: Vec<String> },
    /// `v_name` (and `v_name[i]` of vector-style variables, which sablier does not provide).
    Variable { name: String, index: Option<Index> },
    /// `c_ID`, `c_ID[i]`, `c_ID[i][j]` (kind `'c'`) and the same with `f_` (kind `'f'`).
    ComputeOrFix { kind: char, id: String, index: Option<Index>, index2: Option<Index> },
    /// `x[ID]`: one atom's value, by atom ID.
    AtomValue { name: String, id: Index },
    /// A bare per-atom vector name (`x`, `radius`, …): only meaningful in atom-style formulas.
    AtomVector(String),
    /// Any other bare word: a thermo keyword (`step`, `time`, `ke`, …).
    Keyword(String),
}

/// What a formula refers to, so a deck can be validated without running it.
#[derive(Debug, Clone, PartialEq)]
pub enum ReferenceKind {
    Variable(String),
    Keyword(String),
    Group { func: String, args: Vec<String> },
    Compute(String),
    Fix(String),
    AtomValue(String),
    AtomVector(String),
    /// A function that needs a running `run` (ramp, vdisplace, swiggle, cwiggle).
    NeedsRun(MathFn),
    /// random() or normal(): the shared generator.
    Random,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    pub kind: ReferenceKind,
    /// Byte offset of the reference in the formula.
    pub offset: usize,
}

/// Every reference of a formula, in the order LAMMPS would evaluate them (duplicates kept).
pub fn references(e: &Expr) -> Vec<Reference> {
    let mut out = Vec::new();
    collect(e, &mut out);
    out
}

fn collect(e: &Expr, out: &mut Vec<Reference>) {
    let mut push = |kind| out.push(Reference { kind, offset: e.offset });
    let index_var = |i: &Option<Index>| match i {
        Some(Index::Var(v)) => Some(v.clone()),
        _ => None,
    };
    match &e.kind {
        ExprKind::Number(_) => {}
        ExprKind::Neg(a) | ExprKind::Not(a) => collect(a, out),
        ExprKind::Binary(_, a, b) => {
            collect(a, out);
            collect(b, out);
        }
        ExprKind::Math(f, args) => {
            for a in args {
                collect(a, out);
            }
            if f.needs_run() {
                out.push(Reference { kind: ReferenceKind::NeedsRun(*f), offset: e.offset });
            }
            if matches!(f, MathFn::Random | MathFn::Normal) {
                out.push(Reference { kind: ReferenceKind::Random, offset: e.offset });
            }
            if matches!(f, MathFn::Stagger | MathFn::Logfreq) {
                out.push(Reference { kind: ReferenceKind::Keyword("step".into()), offset: e.offset });
            }
        }
        ExprKind::Group { func, args } => push(ReferenceKind::Group { func: func.clone(), args: args.clone() }),
        ExprKind::Variable { name, index } => {
            push(ReferenceKind::Variable(name.clone()));
            if let Some(v) = index_var(index) {
                out.push(Reference { kind: ReferenceKind::Variable(v), offset: e.offset });
            }
        }
        ExprKind::ComputeOrFix { kind, id, index, index2 } => {
            for v in [index_var(index), index_var(index2)].into_iter().flatten() {
                out.push(Reference { kind: ReferenceKind::Variable(v), offset: e.offset });
            }
            let k = if *kind == 'c' { ReferenceKind::Compute(id.clone()) } else { ReferenceKind::Fix(id.clone()) };
            out.push(Reference { kind: k, offset: e.offset });
        }
        ExprKind::AtomValue { name, id } => {
            if let Some(v) = index_var(&Some(id.clone())) {
                out.push(Reference { kind: ReferenceKind::Variable(v), offset: e.offset });
            }
            out.push(Reference { kind: ReferenceKind::AtomValue(name.clone()), offset: e.offset });
        }
        ExprKind::AtomVector(n) => push(ReferenceKind::AtomVector(n.clone())),
        ExprKind::Keyword(w) => push(ReferenceKind::Keyword(w.clone())),
    }
}

/// Parses an equal-style formula. Errors carry a byte offset into `s`.
pub fn parse(s: &str) -> Result<Expr, FormulaError> {
    parse_range(s, 0, s.len(), 0)
}

/// Nesting deeper than this is refused, so hostile input cannot overflow the stack. 200 levels fit any thread's
/// stack (a test thread has 2 MB); the binary runs decks on a thread with a stack sized for `DEEP` levels and
/// raises the limit there (`lmp` evaluates 1000 levels, and crashes somewhere past 10^4).
static MAX_DEPTH_NOW: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(200);
/// The limit for a thread with a large stack (`allow_deep_nesting`).
pub const DEEP: usize = 5000;

/// Raises the nesting limit to `DEEP`: for a process whose formulas are all parsed on a thread with room for it.
pub fn allow_deep_nesting() {
    MAX_DEPTH_NOW.store(DEEP, std::sync::atomic::Ordering::Relaxed);
}

fn max_depth() -> usize {
    MAX_DEPTH_NOW.load(std::sync::atomic::Ordering::Relaxed)
}

/// C `isspace` (the "C" locale).
fn is_c_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// Parses `s[start..end]` as a whole formula (LAMMPS evaluates parenthesised text and each
/// function argument as a separate string, so each must be complete on its own).
fn parse_range(s: &str, start: usize, end: usize, depth: usize) -> Result<Expr, FormulaError> {
    if depth > max_depth() {
        return Err(FormulaError::new("Formula nested too deeply", start));
    }
    let mut p = Parser_ { s, pos: start, end, depth };
    let e = p.binary(1)?;
    p.skip_ws();
    if p.pos < p.end {
        return Err(FormulaError::syntax(p.pos));
    }
    Ok(e)
}

struct Parser_<'a> {
    s: &'a str,
    pos: usize,
    end: usize,
    depth: usize,
}

fn number_token(s: &str) -> IResult<&str, &str> {
    // LAMMPS: `[0-9.]+`, then `e|E`, an optional sign and digits (possibly none).
    recognize((
        take_while1(|c: char| c.is_ascii_digit() || c == '.'),
        opt((one_of("eE"), opt(one_of("+-")), take_while(|c: char| c.is_ascii_digit()))),
    ))
    .parse(s)
}

fn word_token(s: &str) -> IResult<&str, &str> {
    recognize((take_while1(|c: char| c.is_ascii_alphabetic()), take_while(|c: char| c.is_ascii_alphanumeric() || c == '_')))
        .parse(s)
}

/// C's `atof`: the longest prefix that is a decimal number, 0 if there is none
/// (`1.2.3` is 1.2, `.e5` is 0, `1e` is 1; all verified with `lmp`).
pub fn atof(t: &str) -> f64 {
    let b = t.as_bytes();
    let mut i = 0;
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let int_part = &t[int_start..i];
    let mut frac = "";
    if i < b.len() && b[i] == b'.' {
        let f0 = i + 1;
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        frac = &t[f0..i];
    }
    if int_part.is_empty() && frac.is_empty() {
        return 0.0;
    }
    let mut exp = "0";
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let d0 = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > d0 {
            exp = &t[i + 1..j];
        }
    }
    // Rust's parser is correctly rounded, like glibc's strtod; spell the number in a form it accepts.
    let text = format!("{}.{}e{}", if int_part.is_empty() { "0" } else { int_part }, if frac.is_empty() { "0" } else { frac }, exp);
    text.parse::<f64>().unwrap_or(0.0)
}

impl<'a> Parser_<'a> {
    fn bytes(&self) -> &'a [u8] {
        &self.s.as_bytes()[..self.end]
    }

    fn peek(&self) -> Option<u8> {
        self.bytes().get(self.pos).copied()
    }

    fn peek_at(&self, k: usize) -> Option<u8> {
        self.bytes().get(self.pos + k).copied()
    }

    fn skip_ws(&mut self) {
        while self.peek().is_some_and(is_c_space) {
            self.pos += 1;
        }
    }

    fn rest(&self) -> &'a str {
        &self.s[self.pos..self.end]
    }

    /// The binary operator at the cursor, with its length. Malformed operators (`=`, `&`, `|x`, a
    /// postfix `!`) are not operators: the caller then reports invalid syntax, as LAMMPS does.
    fn peek_op(&self) -> Option<(BinOp, usize)> {
        let c = self.peek()?;
        let n = self.peek_at(1);
        Some(match (c, n) {
            (b'|', Some(b'|')) => (BinOp::Or, 2),
            (b'|', Some(b'^')) => (BinOp::Xor, 2),
            (b'&', Some(b'&')) => (BinOp::And, 2),
            (b'=', Some(b'=')) => (BinOp::Eq, 2),
            (b'!', Some(b'=')) => (BinOp::Ne, 2),
            (b'<', Some(b'=')) => (BinOp::Le, 2),
            (b'>', Some(b'=')) => (BinOp::Ge, 2),
            (b'<', _) => (BinOp::Lt, 1),
            (b'>', _) => (BinOp::Gt, 1),
            (b'+', _) => (BinOp::Add, 1),
            (b'-', _) => (BinOp::Sub, 1),
            (b'*', _) => (BinOp::Mul, 1),
            (b'/', _) => (BinOp::Div, 1),
            (b'%', _) => (BinOp::Mod, 1),
            (b'^', _) => (BinOp::Pow, 1),
            _ => return None,
        })
    }

    /// Left-associative binary operators of `level` and above.
    fn binary(&mut self, level: u8) -> Result<Expr, FormulaError> {
        if level > 7 {
            return self.unary();
        }
        let mut left = self.binary(level + 1)?;
        loop {
            self.skip_ws();
            let Some((op, len)) = self.peek_op() else { break };
            if op.level() != level {
                break;
            }
            let offset = self.pos;
            self.pos += len;
            let right = self.binary(level + 1)?;
            left = Expr { kind: ExprKind::Binary(op, Box::new(left), Box::new(right)), offset };
        }
        Ok(left)
    }

    fn unary(&mut self) -> Result<Expr, FormulaError> {
        self.skip_ws();
        let offset = self.pos;
        let wrap = |k: fn(Box<Expr>) -> ExprKind, e: Expr| Expr { kind: k(Box::new(e)), offset };
        match (self.peek(), self.peek_at(1)) {
            (Some(b'-'), _) => {
                self.pos += 1;
                self.nest()?;
                let e = self.unary()?;
                self.depth -= 1;
                Ok(wrap(ExprKind::Neg, e))
            }
            (Some(b'!'), n) if n != Some(b'=') => {
                self.pos += 1;
                self.nest()?;
                let e = self.unary()?;
                self.depth -= 1;
                Ok(wrap(ExprKind::Not, e))
            }
            _ => self.primary(),
        }
    }

    fn nest(&mut self) -> Result<(), FormulaError> {
        self.depth += 1;
        if self.depth > max_depth() {
            return Err(FormulaError::new("Formula nested too deeply", self.pos));
        }
        Ok(())
    }

    /// `find_matching_paren`: the index of the `)` closing the `(` at `open`.
    fn matching_paren(&self, open: usize) -> Result<usize, FormulaError> {
        let b = self.bytes();
        let mut level = 0usize;
        let mut i = open + 1;
        while i < b.len() {
            match b[i] {
                b'(' => level += 1,
                b')' if level > 0 => level -= 1,
                b')' => return Ok(i),
                _ => {}
            }
            i += 1;
        }
        Err(FormulaError::syntax(open))
    }

    fn primary(&mut self) -> Result<Expr, FormulaError> {
        self.skip_ws();
        let offset = self.pos;
        match self.peek() {
            Some(b'(') => {
                let close = self.matching_paren(offset)?;
                let e = parse_range(self.s, offset + 1, close, self.depth + 1)?;
                self.pos = close + 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                let (_, tok) = number_token(self.rest()).map_err(|_| FormulaError::syntax(offset))?;
                self.pos += tok.len();
                Ok(Expr { kind: ExprKind::Number(atof(tok)), offset })
            }
            Some(c) if c.is_ascii_alphabetic() => {
                let (_, word) = word_token(self.rest()).map_err(|_| FormulaError::syntax(offset))?;
                self.pos += word.len();
                let kind = self.word(word, offset)?;
                Ok(Expr { kind, offset })
            }
            _ => Err(FormulaError::syntax(offset)),
        }
    }

    /// `int_between_brackets`: the cursor is on `[`.
    fn bracket(&mut self) -> Result<Index, FormulaError> {
        let open = self.pos;
        let body = open + 1;
        let b = self.bytes();
        let Some(rel) = b[body..].iter().position(|&c| c == b']') else {
            return Err(FormulaError::new("Mismatched brackets in variable", open));
        };
        let close = body + rel;
        let text = &self.s[body..close];
        let index = if let Some(name) = text.strip_prefix("v_") {
            if let Some(bad) = name.bytes().position(|c| !(c.is_ascii_alphanumeric() || c == b'_')) {
                return Err(FormulaError::new(
                    "Variable name between brackets must be alphanumeric or underscore characters",
                    body + 2 + bad,
                ));
            }
            Index::Var(name.to_string())
        } else {
            if let Some(bad) = text.bytes().position(|c| !c.is_ascii_digit()) {
                return Err(FormulaError::new("Non digit character between brackets in variable", body + bad));
            }
            if text.is_empty() {
                return Err(FormulaError::new("Empty brackets in variable", open));
            }
            match text.parse::<usize>() {
                Ok(0) => return Err(FormulaError::new("Index between variable brackets must be positive", body)),
                Ok(i) => Index::Const(i),
                Err(_) => return Err(FormulaError::new("Index between variable brackets is too large", body)),
            }
        };
        self.pos = close + 1;
        Ok(index)
    }

    fn opt_bracket(&mut self) -> Result<Option<Index>, FormulaError> {
        if self.peek() == Some(b'[') {
            self.bracket().map(Some)
        } else {
            Ok(None)
        }
    }

    fn word(&mut self, word: &'a str, offset: usize) -> Result<ExprKind, FormulaError> {
        let prefix = word.get(..2).unwrap_or("");
        if matches!(prefix, "c_" | "C_" | "f_" | "F_") {
            let kind = if prefix.eq_ignore_ascii_case("c_") { 'c' } else { 'f' };
            let index = self.opt_bracket()?;
            let index2 = if index.is_some() { self.opt_bracket()? } else { None };
            return Ok(ExprKind::ComputeOrFix { kind, id: word[2..].to_string(), index, index2 });
        }
        if prefix == "v_" {
            let index = self.opt_bracket()?;
            return Ok(ExprKind::Variable { name: word[2..].to_string(), index });
        }
        match self.peek() {
            Some(b'(') => return self.function(word, offset),
            Some(b'[') => {
                let id = self.bracket()?;
                return Ok(ExprKind::AtomValue { name: word.to_string(), id });
            }
            _ => {}
        }
        if ATOM_VECTORS.contains(&word) {
            return Ok(ExprKind::AtomVector(word.to_string()));
        }
        let constant = match word {
            "PI" => Some(PI),
            "version" => Some(LAMMPS_VERSION),
            "yes" | "on" | "true" => Some(1.0),
            "no" | "off" | "false" => Some(0.0),
            _ => None,
        };
        Ok(match constant {
            Some(v) => ExprKind::Number(v),
            None => ExprKind::Keyword(word.to_string()),
        })
    }

    /// `word(...)`: the cursor is on `(`. Arguments are split at top-level commas
    /// (`find_next_comma`), at most 6, and trimmed.
    fn function(&mut self, word: &'a str, offset: usize) -> Result<ExprKind, FormulaError> {
        let open = self.pos;
        let close = self.matching_paren(open)?;
        self.pos = close + 1;
        let b = self.s.as_bytes();
        let mut args: Vec<(usize, usize)> = Vec::new();
        let mut start = open + 1;
        let mut level: i64 = 0;
        for i in open + 1..close {
            match b[i] {
                b'(' => level += 1,
                b')' => level -= 1,
                b',' if level == 0 => {
                    args.push((start, i));
                    start = i + 1;
                }
                _ => {}
            }
        }
        args.push((start, close));
        if args.len() > 6 {
            return Err(FormulaError::new("Too many args in variable function", args[6].0));
        }
        if let Some(f) = MathFn::from_name(word) {
            // LAMMPS evaluates the arguments before checking their number, so their errors come first.
            let mut parsed = Vec::with_capacity(args.len());
            for &(a, z) in &args {
                parsed.push(parse_range(self.s, a, z, self.depth + 1)?);
            }
            if parsed.len() != f.arity() {
                return Err(FormulaError::new(BAD_MATH, offset));
            }
            return Ok(ExprKind::Math(f, parsed));
        }
        if GROUP_FUNCTIONS.contains(&word) {
            let args = args.iter().map(|&(a, z)| trim_c(&self.s[a..z]).to_string()).collect();
            return Ok(ExprKind::Group { func: word.to_string(), args });
        }
        if UNSUPPORTED_FUNCTIONS.contains(&word) {
            return Err(FormulaError::new(format!("Function '{word}()' in variable formula is not supported by sablier"), offset));
        }
        // LAMMPS's wording, missing blank included (verified with lmp 29Sep2021).
        Err(FormulaError::new(format!("Invalid math/group/special function '{word}()'in variable formula"), offset))
    }
}

fn trim_c(s: &str) -> &str {
    s.trim_matches(|c: char| c.is_ascii() && is_c_space(c as u8))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(e: &Expr) -> String {
        match &e.kind {
            ExprKind::Number(v) => format!("{v}"),
            ExprKind::Neg(a) => format!("(-{})", shape(a)),
            ExprKind::Not(a) => format!("(!{})", shape(a)),
            ExprKind::Binary(op, a, b) => format!("({} {:?} {})", shape(a), op, shape(b)),
            ExprKind::Math(f, args) => format!("{}({})", f.name(), args.iter().map(shape).collect::<Vec<_>>().join(",")),
            ExprKind::Group { func, args } => format!("{func}[{}]", args.join("|")),
            ExprKind::Variable { name, .. } => format!("v:{name}"),
            ExprKind::ComputeOrFix { kind, id, index, index2 } => format!("{kind}:{id}{index:?}{index2:?}"),
            ExprKind::AtomValue { name, id } => format!("{name}@{id:?}"),
            ExprKind::AtomVector(n) => format!("vec:{n}"),
            ExprKind::Keyword(w) => format!("kw:{w}"),
        }
    }

    fn p(s: &str) -> String {
        match parse(s) {
            Ok(e) => shape(&e),
            Err(e) => format!("ERR {} @{}", e.message, e.offset),
        }
    }

    #[test]
    fn precedence_quirks() {
        assert_eq!(p("-2^2"), "((-2) Pow 2)");
        assert_eq!(p("2^3^2"), "((2 Pow 3) Pow 2)");
        assert_eq!(p("2^-3^2"), "((2 Pow (-3)) Pow 2)");
        assert_eq!(p("1+2*3"), "(1 Add (2 Mul 3))");
        assert_eq!(p("!0+!5"), "((!0) Add (!5))");
        assert_eq!(p("1 < 2 && 3 >= 3 || 0"), "(((1 Lt 2) And (3 Ge 3)) Or 0)");
        assert_eq!(p("a|^b"), "(kw:a Xor kw:b)");
        assert_eq!(p("1!=2==3"), "((1 Ne 2) Eq 3)");
    }

    #[test]
    fn syntax_errors() {
        assert_eq!(p("+3"), "ERR Invalid syntax in variable formula @0");
        assert_eq!(p(""), "ERR Invalid syntax in variable formula @0");
        assert_eq!(p("2 3"), "ERR Invalid syntax in variable formula @2");
        assert_eq!(p("1 = 2"), "ERR Invalid syntax in variable formula @2");
        assert_eq!(p("1 & 2"), "ERR Invalid syntax in variable formula @2");
        assert_eq!(p("3!2"), "ERR Invalid syntax in variable formula @1");
        assert_eq!(p("(1+2"), "ERR Invalid syntax in variable formula @0");
        assert_eq!(p("1+2)"), "ERR Invalid syntax in variable formula @3");
        assert_eq!(p("2(3)"), "ERR Invalid syntax in variable formula @1");
        assert_eq!(p("sqrt (4)"), "ERR Invalid syntax in variable formula @5");
        assert_eq!(p("sqrt()"), "ERR Invalid syntax in variable formula @5");
        assert_eq!(p("sqrt(1,2)"), "ERR Invalid math function in variable formula @0");
        assert_eq!(p("foo(4)"), "ERR Invalid math/group/special function 'foo()'in variable formula @0");
        assert_eq!(p("1+atan2(1,(2)"), "ERR Invalid syntax in variable formula @7");
        assert_eq!(p("sqrt(1,2,3,4,5,6,7)"), "ERR Too many args in variable function @17");
        assert_eq!(p("c_a[]"), "ERR Empty brackets in variable @3");
        assert_eq!(p("c_a[1x]"), "ERR Non digit character between brackets in variable @5");
        assert_eq!(p("c_a[0]"), "ERR Index between variable brackets must be positive @4");
        assert_eq!(p("c_a[1"), "ERR Mismatched brackets in variable @3");
        assert!(p(&"(".repeat(100_000)).starts_with("ERR"));
        assert!(p(&"-".repeat(100_000)).starts_with("ERR"));
    }

    #[test]
    fn numbers_as_atof() {
        // All four verified with lmp: `$(1.2.3) $(.e5+1) $(1e) $(. + 1)` -> 1.2 1 1 1.
        assert_eq!(atof("1.2.3"), 1.2);
        assert_eq!(atof(".e5"), 0.0);
        assert_eq!(atof("1e"), 1.0);
        assert_eq!(atof("."), 0.0);
        assert_eq!(atof(".5"), 0.5);
        assert_eq!(atof("1e3"), 1000.0);
        assert_eq!(atof("1.5E-3"), 1.5e-3);
        assert_eq!(atof("2e+"), 2.0);
        assert_eq!(atof("1e999"), f64::INFINITY);
        assert_eq!(p("1e-3+.5"), "(0.001 Add 0.5)");
    }

    #[test]
    fn words() {
        assert_eq!(p("PI"), format!("{}", std::f64::consts::PI));
        assert_eq!(p("version+yes+off"), "((20210929 Add 1) Add 0)");
        assert_eq!(p("v_a*c_t[2]+f_F[1][3]+C_x"), "(((v:a Mul c:tSome(Const(2))None) Add f:FSome(Const(1))Some(Const(3))) Add c:xNoneNone)");
        assert_eq!(p("c_t[v_i]"), "c:tSome(Var(\"i\"))None");
        assert_eq!(p("x[3]+radius"), "(x@Const(3) Add vec:radius)");
        assert_eq!(p("step*dt"), "(kw:step Mul kw:dt)");
        assert_eq!(p("count( all , reg )+xcm(g,x)"), "(count[all|reg] Add xcm[g|x])");
        assert_eq!(p("swiggle(0.0, 1e-3, 2*(1+1))"), "swiggle(0,0.001,(2 Mul (1 Add 1)))");
    }

    #[test]
    fn references_in_order() {
        let e = parse("v_a + step*swiggle(0,1,v_p) + count(all) + c_c[v_i] + random(0,1,5)").unwrap();
        let r: Vec<_> = references(&e).into_iter().map(|r| (r.kind, r.offset)).collect();
        use ReferenceKind as K;
        assert_eq!(
            r,
            [
                (K::Variable("a".into()), 0),
                (K::Keyword("step".into()), 6),
                (K::Variable("p".into()), 23),
                (K::NeedsRun(MathFn::Swiggle), 11),
                (K::Group { func: "count".into(), args: vec!["all".into()] }, 30),
                (K::Variable("i".into()), 43),
                (K::Compute("c".into()), 43),
                (K::Random, 54),
            ]
        );
    }
}
