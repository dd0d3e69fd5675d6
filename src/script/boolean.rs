//! The `if` command's Boolean expressions, with LAMMPS's rules (`Variable::evaluate_boolean`, the `if` doc
//! page): operands are numbers (starting with a digit, `.` or `-`, read as C's `atof` reads them) or strings
//! (starting with a letter, then letters, digits and `_`); operators `!`, `<`, `<=`, `>`, `>=`, `==`, `!=`,
//! `&&`, `||`, `|^` with C's precedence, and parentheses. `==` and `!=` compare two numbers or two strings;
//! the other operators take numbers only. No arithmetic, no functions, no variable references: `$x` and
//! `${x}` are substituted before the expression is read.
//!
//! Where LAMMPS 29Sep2021 reads a string on the left of a numeric operator (`abc && 1`, `v_x > 1`) or a lone
//! string (`abc`) it uses a value it never set (lmp answered `abc` both F and T on the same machine); here those
//! are the same "Invalid Boolean syntax" as a string on the right.

/// What LAMMPS says of every malformed expression.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("Invalid Boolean syntax in if command")]
pub struct InvalidBoolean;

#[derive(Clone, Debug)]
enum Arg {
    Num(f64),
    Str(String),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Op {
    Done,
    Or,
    Xor,
    And,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    Not,
}

fn precedence(op: Op) -> u8 {
    match op {
        Op::Done => 0,
        Op::Or | Op::Xor => 1,
        Op::And => 2,
        Op::Eq | Op::Ne => 3,
        Op::Lt | Op::Le | Op::Gt | Op::Ge => 4,
        Op::Not => 5,
    }
}

/// The expression's value: non-zero is TRUE.
pub fn evaluate(s: &str) -> Result<f64, InvalidBoolean> {
    let b = s.as_bytes();
    let at = |i: usize| b.get(i).copied().unwrap_or(0);
    let (mut args, mut ops) = (Vec::new(), Vec::new());
    let mut expect_arg = true;
    let mut i = 0;
    loop {
        let c = at(i);
        i += 1;
        if c != 0 && c.is_ascii_whitespace() {
            continue;
        }
        if c == b'(' {
            if !expect_arg {
                return Err(InvalidBoolean);
            }
            expect_arg = false;
            let start = i;
            let mut depth = 1;
            while i < b.len() && depth > 0 {
                depth += match b[i] {
                    b'(' => 1,
                    b')' => -1,
                    _ => 0,
                };
                i += 1;
            }
            if depth != 0 {
                return Err(InvalidBoolean);
            }
            args.push(Arg::Num(evaluate(&s[start..i - 1])?));
        } else if c.is_ascii_digit() || c == b'-' || c == b'.' {
            if !expect_arg {
                return Err(InvalidBoolean);
            }
            expect_arg = false;
            let start = i - 1;
            while at(i).is_ascii_digit() || at(i) == b'.' {
                i += 1;
            }
            if matches!(at(i), b'e' | b'E') {
                i += 1;
                if matches!(at(i), b'+' | b'-') {
                    i += 1;
                }
                while at(i).is_ascii_digit() {
                    i += 1;
                }
            }
            // C's atof, sign included (the formula grammar's atof reads unsigned numbers).
            let text = &s[start..i];
            let v = match text.strip_prefix('-') {
                Some(rest) => -super::formula::atof(rest),
                None => super::formula::atof(text),
            };
            args.push(Arg::Num(v));
        } else if c.is_ascii_alphabetic() {
            if !expect_arg {
                return Err(InvalidBoolean);
            }
            expect_arg = false;
            let start = i - 1;
            while at(i).is_ascii_alphanumeric() || at(i) == b'_' {
                i += 1;
            }
            args.push(Arg::Str(s[start..i].to_string()));
        } else if c == 0 || b"<>=!&|".contains(&c) {
            let next = at(i);
            let (op, len) = match c {
                b'<' if next == b'=' => (Op::Le, 1),
                b'<' => (Op::Lt, 0),
                b'>' if next == b'=' => (Op::Ge, 1),
                b'>' => (Op::Gt, 0),
                b'=' if next == b'=' => (Op::Eq, 1),
                b'!' if next == b'=' => (Op::Ne, 1),
                b'!' => (Op::Not, 0),
                b'&' if next == b'&' => (Op::And, 1),
                b'|' if next == b'|' => (Op::Or, 1),
                b'|' if next == b'^' => (Op::Xor, 1),
                0 => (Op::Done, 0),
                _ => return Err(InvalidBoolean),
            };
            i += len;
            if op == Op::Not && expect_arg {
                ops.push(op);
                continue;
            }
            if expect_arg {
                return Err(InvalidBoolean);
            }
            expect_arg = true;
            while let Some(&top) = ops.last() {
                if precedence(top) < precedence(op) {
                    break;
                }
                ops.pop();
                apply(top, &mut args)?;
            }
            if op == Op::Done {
                break;
            }
            ops.push(op);
        } else {
            return Err(InvalidBoolean);
        }
    }
    match (args.as_slice(), ops.is_empty()) {
        ([Arg::Num(v)], true) => Ok(*v),
        _ => Err(InvalidBoolean),
    }
}

fn apply(op: Op, args: &mut Vec<Arg>) -> Result<(), InvalidBoolean> {
    let truth = |t: bool| Arg::Num(if t { 1.0 } else { 0.0 });
    let b = args.pop().ok_or(InvalidBoolean)?;
    if op == Op::Not {
        let Arg::Num(v) = b else { return Err(InvalidBoolean) };
        args.push(truth(v == 0.0));
        return Ok(());
    }
    let a = args.pop().ok_or(InvalidBoolean)?;
    let r = match (op, &a, &b) {
        (Op::Eq, Arg::Num(x), Arg::Num(y)) => x == y,
        (Op::Ne, Arg::Num(x), Arg::Num(y)) => x != y,
        (Op::Eq, Arg::Str(x), Arg::Str(y)) => x == y,
        (Op::Ne, Arg::Str(x), Arg::Str(y)) => x != y,
        (_, Arg::Num(x), Arg::Num(y)) => match op {
            Op::Lt => x < y,
            Op::Le => x <= y,
            Op::Gt => x > y,
            Op::Ge => x >= y,
            Op::And => *x != 0.0 && *y != 0.0,
            Op::Or => *x != 0.0 || *y != 0.0,
            Op::Xor => (*x == 0.0) != (*y == 0.0),
            _ => return Err(InvalidBoolean),
        },
        _ => return Err(InvalidBoolean),
    };
    args.push(truth(r));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The verdicts of lmp 29Sep2021 on these expressions (`if "..." then "print T" else "print F"`, 13 Dec 2026).
    #[test]
    fn lmps_verdicts() {
        for (e, v) in [
            ("abc == abc", Some(true)),
            ("abc != abd", Some(true)),
            ("a_1 == a_1", Some(true)),
            ("(1 < 2) && !(3 >= 4)", Some(true)),
            ("1 |^ 1", Some(false)),
            ("-1.5e2 < 0", Some(true)),
            (".5 == 0.5", Some(true)),
            ("3", Some(true)),
            ("1 == 1 == 1", Some(true)),
            ("abc", None),
            ("abc < abd", None),
            ("abc == 1", None),
            ("2+3 > 4", None),
            ("1 2", None),
            ("", None),
            ("!abc", None),
        ] {
            assert_eq!(evaluate(e).ok().map(|x| x != 0.0), v, "{e:?}");
        }
    }
}
