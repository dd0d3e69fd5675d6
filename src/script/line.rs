//! One logical line: comment stripping, `$` substitution with a byte map back to the original text,
//! and splitting into words with LAMMPS's quote rules.
//! Mirrors `Input::parse()`, `Input::substitute()` and `Input::nextword()` in LAMMPS's `src/input.cpp`.

use crate::formats::cfmt;
use crate::script::error::ScriptError;

/// Where quotes stand while scanning left to right. LAMMPS toggles this state in both the comment
/// stripper and the substituter: `'…'`, `"…"` and `"""…"""`, the state ending on the matching quote.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Quote {
    None,
    Single,
    Double,
    Triple,
}

/// Advances the quote state at byte `i`; returns how many bytes the quote token occupies (1 or 3).
fn step_quote(state: &mut Quote, b: &[u8], i: usize) -> usize {
    let triple = b[i..].starts_with(b"\"\"\"");
    match *state {
        Quote::None if triple => {
            *state = Quote::Triple;
            3
        }
        Quote::None if b[i] == b'"' => {
            *state = Quote::Double;
            1
        }
        Quote::None if b[i] == b'\'' => {
            *state = Quote::Single;
            1
        }
        Quote::Triple if triple => {
            *state = Quote::None;
            3
        }
        Quote::Double if b[i] == b'"' => {
            *state = Quote::None;
            1
        }
        Quote::Single if b[i] == b'\'' => {
            *state = Quote::None;
            1
        }
        _ => 1,
    }
}

/// Byte offset of the first `#` outside single, double or triple quotes, or `text.len()`.
/// The `#` may sit inside a word: `abc#def` is `abc` (LAMMPS, verified).
pub fn comment_start(text: &str) -> usize {
    let b = text.as_bytes();
    let mut state = Quote::None;
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'#' && state == Quote::None {
            return i;
        }
        i += step_quote(&mut state, b, i);
    }
    b.len()
}

/// What a `$` refers to; handed to the resolver of [`substitute`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SubstRef<'a> {
    /// `$x` (one character) or `${name}`. A `$` at the end of the line gives an empty name,
    /// which LAMMPS reports as `Substitution for illegal variable ` (sic, empty name).
    Name(&'a str),
    /// `$(expr)` or `$(expr:%fmt)`. The expression starts 2 bytes after the `$`. `format` is the
    /// suffix after the last `:` when it begins with `%`, already checked against LAMMPS's regex;
    /// format the value with [`format_immediate`].
    Immediate { expr: &'a str, format: Option<&'a str> },
}

/// A line after `$` substitution, with a map back to the original line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Substituted {
    pub text: String,
    /// For each byte of `text`, the byte offset in the original line it came from;
    /// substituted bytes map to their `$`.
    pub origin: Vec<usize>,
    /// The progressive lines LAMMPS echoes, one per substitution (`Input::substitute` with flag 1).
    pub echoes: Vec<String>,
    /// For each byte of `text`, the end (exclusive) of the original span it came from: for a
    /// substituted byte, the end of the whole `${…}`/`$(…)` reference. Lets word spans cover it.
    origin_end: Vec<usize>,
}

impl Substituted {
    /// A line taken without substitution (LAMMPS skips substitution during a label search).
    pub fn verbatim(line: &str) -> Substituted {
        Substituted {
            text: line.to_string(),
            origin: (0..line.len()).collect(),
            echoes: Vec::new(),
            origin_end: (1..=line.len()).collect(),
        }
    }

    /// The original span `[start, end)` of the text bytes `[a, b)`; `b > a`.
    fn span(&self, a: usize, b: usize) -> (usize, usize) {
        let start = self.origin.get(a).copied().unwrap_or(0);
        let end = self.origin_end.get(b.wrapping_sub(1)).copied().unwrap_or(start);
        (start, end.max(start))
    }

    /// Original offset for an error at text byte `i` (past the end: just after the last byte).
    fn at(&self, i: usize) -> usize {
        match self.origin.get(i) {
            Some(&o) => o,
            None => self.origin_end.last().copied().unwrap_or(0),
        }
    }
}

/// Checks the `:%fmt` of an immediate variable the way LAMMPS does: the regex
/// `%[0-9 ]*\.[0-9]+[efgEFG]` must match somewhere in it (LAMMPS's `utils::strmatch` searches,
/// so `%10.3fxyz` is accepted and prints `     0.333xyz`, verified).
fn format_matches(fmt: &str) -> bool {
    let b = fmt.as_bytes();
    (0..b.len()).any(|s| {
        if b[s] != b'%' {
            return false;
        }
        let mut i = s + 1;
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b' ') {
            i += 1;
        }
        if i >= b.len() || b[i] != b'.' {
            return false;
        }
        i += 1;
        let digits = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i > digits && i < b.len() && b"efgEFG".contains(&b[i])
    })
}

/// Formats the value of `$(expr[:fmt])`: `%.20g` by default, else the user's format, truncated to
/// 255 bytes as LAMMPS's `snprintf(immediate,256,…)` does. A format with more than one conversion
/// (undefined behaviour in LAMMPS) is refused with `Incorrect conversion in format string`.
pub fn format_immediate(value: f64, format: Option<&str>, offset: usize) -> Result<String, ScriptError> {
    let mut s = match format {
        None => cfmt::format_f64("%.20g", value),
        Some(f) => cfmt::format_line(f, &[cfmt::Value::Float(value)]),
    }
    .map_err(|_| ScriptError::IncorrectFormat { offset })?;
    if s.len() > 255 {
        let mut cut = 255;
        while !s.is_char_boundary(cut) {
            cut -= 1;
        }
        s.truncate(cut);
    }
    Ok(s)
}

/// `$` substitution at parse time (`Input::substitute`): left to right, text inside quotes is
/// skipped, substituted text is not re-scanned. `resolve` gets the reference and the byte offset of
/// its `$`; for [`SubstRef::Immediate`] it evaluates the formula and formats it with
/// [`format_immediate`].
pub fn substitute(
    line: &str,
    resolve: &mut dyn FnMut(SubstRef<'_>, usize) -> Result<String, ScriptError>,
) -> Result<Substituted, ScriptError> {
    let b = line.as_bytes();
    let mut out = Substituted {
        text: String::with_capacity(line.len()),
        origin: Vec::with_capacity(line.len()),
        echoes: Vec::new(),
        origin_end: Vec::with_capacity(line.len()),
    };
    let mut state = Quote::None;
    let mut i = 0;
    // Start of the run of literal bytes not yet copied into `out`.
    let mut lit = 0;
    while i < b.len() {
        if b[i] == b'$' && state == Quote::None {
            push_literal(&mut out, line, lit, i);
            let dollar = i;
            let (value, beyond) = match b.get(i + 1) {
                Some(b'{') => {
                    let name_start = i + 2;
                    let Some(close) = line[name_start..].find('}') else {
                        return Err(ScriptError::InvalidVariableName { offset: dollar });
                    };
                    let name = &line[name_start..name_start + close];
                    (resolve(SubstRef::Name(name), dollar)?, name_start + close + 1)
                }
                Some(b'(') => {
                    let expr_start = i + 2;
                    let mut depth = 0usize;
                    let mut j = expr_start;
                    while j < b.len() && (b[j] != b')' || depth != 0) {
                        match b[j] {
                            b'(' => depth += 1,
                            b')' => depth -= 1,
                            _ => {}
                        }
                        j += 1;
                    }
                    if j >= b.len() {
                        return Err(ScriptError::InvalidImmediateVariable { offset: dollar });
                    }
                    let inner = &line[expr_start..j];
                    // The last `:`, and only if a `%` follows it.
                    let (expr, format) = match inner.rfind(':') {
                        Some(c) if inner[c + 1..].starts_with('%') => (&inner[..c], Some(&inner[c + 1..])),
                        _ => (inner, None),
                    };
                    if let Some(f) = format {
                        if !format_matches(f) {
                            let offset = expr_start + expr.len() + 1;
                            return Err(ScriptError::IncorrectFormat { offset });
                        }
                    }
                    (resolve(SubstRef::Immediate { expr, format }, dollar)?, j + 1)
                }
                Some(_) => {
                    // One character, not one byte: a multi-byte char is never split.
                    let len = line[i + 1..].chars().next().map_or(1, char::len_utf8);
                    let name = &line[i + 1..i + 1 + len];
                    (resolve(SubstRef::Name(name), dollar)?, i + 1 + len)
                }
                None => (resolve(SubstRef::Name(""), dollar)?, i + 1),
            };
            out.text.push_str(&value);
            out.origin.extend(std::iter::repeat_n(dollar, value.len()));
            out.origin_end.extend(std::iter::repeat_n(beyond, value.len()));
            out.echoes.push(format!("{}{}", out.text, &line[beyond..]));
            i = beyond;
            lit = beyond;
            continue;
        }
        i += step_quote(&mut state, b, i);
    }
    push_literal(&mut out, line, lit, b.len());
    Ok(out)
}

fn push_literal(out: &mut Substituted, line: &str, from: usize, to: usize) {
    if to > from {
        out.text.push_str(&line[from..to]);
        out.origin.extend(from..to);
        out.origin_end.extend(from + 1..=to);
    }
}

/// Execution-time substitution for `print`, `fix print` and `if`: LAMMPS runs the very same
/// `Input::substitute` on the already unquoted argument, without echo. So `print "${a}"` is
/// substituted (the outer quotes are gone), but quotes *inside* the argument still protect:
/// `print "x '${a}' y"` prints `x '${a}' y` (verified with lmp). `echoes` is left empty.
pub fn substitute_all(
    text: &str,
    resolve: &mut dyn FnMut(SubstRef<'_>, usize) -> Result<String, ScriptError>,
) -> Result<Substituted, ScriptError> {
    let mut s = substitute(text, resolve)?;
    s.echoes.clear();
    Ok(s)
}

/// One word of a command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Word {
    /// The word, quotes removed.
    pub text: String,
    /// Byte span in the ORIGINAL (pre-substitution) line, quotes included; a word made by
    /// substitution spans the whole `${…}` reference.
    pub start: usize,
    pub end: usize,
    /// Whether the word was written in quotes (`'`, `"` or `"""`).
    pub quoted: bool,
}

fn is_c_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// Splits a substituted line into words like `Input::nextword`: white-space separates words; a word
/// *starting* with `"""`, `"` or `'` runs to the matching quote, which must be followed by
/// white-space or the end of the line. A quote inside a word is an ordinary character.
pub fn split_words(s: &Substituted) -> Result<Vec<Word>, ScriptError> {
    let b = s.text.as_bytes();
    let mut words = Vec::new();
    let mut i = 0;
    loop {
        while i < b.len() && is_c_space(b[i]) {
            i += 1;
        }
        if i >= b.len() {
            return Ok(words);
        }
        let start = i;
        let (open, close): (usize, &[u8]) = if b[i..].starts_with(b"\"\"\"") {
            (3, b"\"\"\"")
        } else if b[i] == b'"' {
            (1, b"\"")
        } else if b[i] == b'\'' {
            (1, b"'")
        } else {
            (0, b"")
        };
        if open == 0 {
            while i < b.len() && !is_c_space(b[i]) {
                i += 1;
            }
            let (start_o, end_o) = s.span(start, i);
            words.push(Word { text: s.text[start..i].to_string(), start: start_o, end: end_o, quoted: false });
            continue;
        }
        let body = start + open;
        let Some(rel) = find_bytes(&b[body..], close) else {
            return Err(ScriptError::UnbalancedQuotes { offset: s.at(start) });
        };
        let stop = body + rel;
        let after = stop + close.len();
        if after < b.len() && !is_c_space(b[after]) {
            return Err(ScriptError::QuoteNotFollowedBySpace { offset: s.at(after) });
        }
        let (start_o, end_o) = s.span(start, after);
        words.push(Word { text: s.text[body..stop].to_string(), start: start_o, end: end_o, quoted: true });
        i = after;
    }
}

fn find_bytes(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Resolver with a few fixed variables; immediates are not evaluated, only echoed back.
    fn vars(r: SubstRef<'_>, at: usize) -> Result<String, ScriptError> {
        match r {
            SubstRef::Name("a") => Ok("A".into()),
            SubstRef::Name("b") => Ok("B".into()),
            SubstRef::Name("sp") => Ok("x y".into()),
            SubstRef::Name(n) => Err(ScriptError::IllegalVariable { name: n.into(), offset: at }),
            SubstRef::Immediate { expr: "1+1", format: None } => Ok("2".into()),
            SubstRef::Immediate { expr, format } => Ok(format!("<{expr}|{}>", format.unwrap_or("-"))),
        }
    }

    fn sub(s: &str) -> Result<Substituted, ScriptError> {
        substitute(s, &mut vars)
    }

    #[test]
    fn comments() {
        assert_eq!(comment_start("variable s string abc#def"), 21);
        assert_eq!(comment_start("print \"a\"#x"), 9);
        assert_eq!(comment_start("variable b string \"hello # not a comment\""), 41);
        assert_eq!(comment_start("print 'it''s' # c"), 14);
        assert_eq!(comment_start("print \"\"\"a \" # b\"\"\" # c"), 20);
        assert_eq!(comment_start("print \"open # never closed"), 26);
    }

    #[test]
    fn progressive_echo() {
        // docs/lammps-semantics.md, "Parsing and substitution" (verified with lmp): one echo per substitution.
        let s = sub("print ${a}_${b}_$(1+1)").unwrap();
        assert_eq!(s.text, "print A_B_2");
        assert_eq!(s.echoes, ["print A_${b}_$(1+1)", "print A_B_$(1+1)", "print A_B_2"]);
    }

    #[test]
    fn forms_and_quotes() {
        assert_eq!(sub("print $ab").unwrap().text, "print Ab");
        assert_eq!(sub("print \"${a}\" '$a' \"\"\"$a\"\"\" $a").unwrap().text, "print \"${a}\" '$a' \"\"\"$a\"\"\" A");
        assert_eq!(sub("p $(v_x/3:%.3f) $(a:b) $(f(1,2))").unwrap().text, "p <v_x/3|%.3f> <a:b|-> <f(1,2)|->");
        // The last `:` wins, and only with a `%` after it.
        assert_eq!(sub("p $(1/3:%.3f:%.4f)").unwrap().text, "p <1/3:%.3f|%.4f>");
        assert_eq!(sub("p $(1/3: %.3f)").unwrap().text, "p <1/3: %.3f|->");
    }

    #[test]
    fn substituted_text_is_not_rescanned() {
        let mut r = |_: SubstRef<'_>, _: usize| Ok::<_, ScriptError>("$a #c".to_string());
        assert_eq!(substitute("x ${q} y", &mut r).unwrap().text, "x $a #c y");
    }

    #[test]
    fn substitution_errors_carry_offsets() {
        assert_eq!(sub("print ${abc"), Err(ScriptError::InvalidVariableName { offset: 6 }));
        assert_eq!(sub("print $((1/3)"), Err(ScriptError::InvalidImmediateVariable { offset: 6 }));
        assert_eq!(sub("print $(1/3:%.3d)"), Err(ScriptError::IncorrectFormat { offset: 12 }));
        assert_eq!(sub("print $(1/3:%e)").map(|_| ()), Err(ScriptError::IncorrectFormat { offset: 12 }));
        assert_eq!(sub("print $(1/3:%-10.3f)").map(|_| ()), Err(ScriptError::IncorrectFormat { offset: 12 }));
        assert!(sub("print $(1/3:%10.3fxyz)").is_ok());
        assert_eq!(sub("print x$"), Err(ScriptError::IllegalVariable { name: "".into(), offset: 7 }));
        assert_eq!(sub("print ${zz}"), Err(ScriptError::IllegalVariable { name: "zz".into(), offset: 6 }));
    }

    #[test]
    fn origin_map() {
        let s = sub("ab ${a}c $b").unwrap();
        assert_eq!(s.text, "ab Ac B");
        assert_eq!(s.origin, [0, 1, 2, 3, 7, 8, 9]);
    }

    #[test]
    fn words_with_spans() {
        let s = sub("print  ${sp} \"q ${a}\" '' z").unwrap();
        let w = split_words(&s).unwrap();
        let t: Vec<_> = w.iter().map(|w| (w.text.as_str(), w.start, w.end, w.quoted)).collect();
        assert_eq!(
            t,
            [("print", 0, 5, false), ("x", 7, 12, false), ("y", 7, 12, false), ("q ${a}", 13, 21, true), ("", 22, 24, true), ("z", 25, 26, false)]
        );
        let s = Substituted::verbatim("print \"\"\"a \"b\" c\"\"\" abc\"def");
        let w = split_words(&s).unwrap();
        assert_eq!(w[1].text, "a \"b\" c");
        assert_eq!(w[2].text, "abc\"def");
    }

    #[test]
    fn word_errors() {
        let e = |s: &str| split_words(&Substituted::verbatim(s)).unwrap_err();
        assert_eq!(e("print \"abc\"def"), ScriptError::QuoteNotFollowedBySpace { offset: 11 });
        assert_eq!(e("print \"abc"), ScriptError::UnbalancedQuotes { offset: 6 });
        assert_eq!(e("print \"\"\"abc\"\" x"), ScriptError::UnbalancedQuotes { offset: 6 });
    }

    #[test]
    fn immediate_format() {
        assert_eq!(format_immediate(1.0 / 3.0, None, 0).unwrap(), "0.33333333333333331483");
        assert_eq!(format_immediate(1.0 / 3.0, Some("%10.3fxyz"), 0).unwrap(), "     0.333xyz");
        assert!(format_immediate(1.0, Some("%.3f%d"), 0).is_err());
        assert_eq!(format_immediate(1e300, Some("%.300f"), 0).unwrap().len(), 255);
    }
}
