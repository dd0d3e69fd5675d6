//! Wildcards in the values of the averaging fixes (`utils::expand_args` in LAMMPS's `utils.cpp`): `c_ID[*]`,
//! `f_ID[*]` and the ranges `[i*]`, `[*j]`, `[i*j]` become one word per column. Which columns depends on the
//! fix's mode, as LAMMPS decides it: a global vector's elements in scalar mode, a global array's columns in
//! vector mode, else per-atom or local columns; a word nothing expands stays as written for the caller to refuse.

use super::env::compute_shape;
use super::error::DeckError;
use super::output_fixes::find;
use super::Interpreter;

/// `mode` of `utils::expand_args`: fix ave/time and ave/histo pass their own, every per-atom command `Vector`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Scalar,
    Vector,
}

/// The words with each wildcard expanded, each with the index in `words` of the word it came from.
pub fn expand(it: &Interpreter, words: &[&str], mode: Mode) -> Result<Vec<(String, usize)>, String> {
    let mut out = Vec::new();
    for (k, &w) in words.iter().enumerate() {
        let Some((prefix, id, range, tail)) = split(w) else {
            out.push((w.to_string(), k));
            continue;
        };
        let Some(nmax) = columns(it, prefix, id, mode) else {
            out.push((w.to_string(), k));
            continue;
        };
        let (lo, hi) = bounds(range, nmax)?;
        out.extend((lo..=hi).map(|n| (format!("{prefix}_{id}[{n}]{tail}"), k)));
    }
    Ok(out)
}

/// `c_ID[range]tail` or `f_ID[range]tail` whose range holds a `*` (LAMMPS's `^[cf]_\w+\[\d*\*\d*\]`).
fn split(w: &str) -> Option<(char, &str, &str, &str)> {
    let prefix = w.chars().next().filter(|c| *c == 'c' || *c == 'f')?;
    let rest = w.get(1..)?.strip_prefix('_')?;
    let (id, after) = rest.split_once('[')?;
    let (range, tail) = after.split_once(']')?;
    let word_char = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let star = range.find('*')?;
    let digits = |s: &str| s.chars().all(|c| c.is_ascii_digit());
    (!id.is_empty() && id.chars().all(word_char) && digits(&range[..star]) && digits(&range[star + 1..])).then_some((prefix, id, range, tail))
}

/// How many columns `[*]` spans for this compute or fix in this mode, if it expands at all.
fn columns(it: &Interpreter, prefix: char, id: &str, mode: Mode) -> Option<usize> {
    let (vector, array, peratom, local) = if prefix == 'c' {
        let s = compute_shape(&it.computes, id)?;
        (s.vector, s.array, s.peratom, s.local)
    } else {
        let (_, o) = find(&it.output_fixes, id)?;
        (o.vector, o.array.1, o.peratom, None)
    };
    match mode {
        Mode::Scalar if vector > 0 => Some(vector),
        Mode::Vector if array > 0 => Some(array),
        _ => peratom.filter(|&n| n > 0).or(local.filter(|&n| n > 0)),
    }
}

/// `utils::bounds`: the range `*`, `i*`, `*j` or `i*j` within 1..=nmax, with its errors.
fn bounds(range: &str, nmax: usize) -> Result<(usize, usize), String> {
    let star = range.find('*').unwrap_or(range.len());
    let num = |s: &str| s.parse::<i64>().unwrap_or(0);
    let (lo, hi) = match (&range[..star], range.get(star + 1..).unwrap_or("")) {
        ("", "") => (1, nmax as i64),
        ("", j) => (1, num(j)),
        (i, "") => (num(i), nmax as i64),
        (i, j) => (num(i), num(j)),
    };
    if lo <= 0 || hi <= 0 {
        return Err(format!("Invalid range string: {range}"));
    }
    if hi > nmax as i64 {
        return Err(format!("Numeric index {hi} is out of bounds (1-{nmax})"));
    }
    if lo > hi {
        return Err(format!("Numeric index {lo} is out of bounds (1-{hi})"));
    }
    Ok((lo as usize, hi as usize))
}

/// `expand` over words `from..to` of a command, the errors located at the word that holds the range.
pub fn expand_words(it: &Interpreter, a: &super::args::Args, from: usize, to: usize, mode: Mode) -> Result<Vec<(String, usize)>, DeckError> {
    let words: Vec<&str> = (from..to).map(|i| a.word(i)).collect();
    let out = expand(it, &words, mode).map_err(|m| {
        let at = words.iter().position(|w| split(w).is_some()).unwrap_or(0);
        DeckError::illegal(m).at_word(from + at)
    })?;
    Ok(out.into_iter().map(|(w, k)| (w, from + k)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_follow_utils_bounds() {
        assert_eq!(bounds("*", 4), Ok((1, 4)));
        assert_eq!(bounds("2*", 4), Ok((2, 4)));
        assert_eq!(bounds("*3", 4), Ok((1, 3)));
        assert_eq!(bounds("2*3", 4), Ok((2, 3)));
        assert_eq!(bounds("*5", 4), Err("Numeric index 5 is out of bounds (1-4)".into()));
        assert_eq!(bounds("3*2", 4), Err("Numeric index 3 is out of bounds (1-2)".into()));
        assert_eq!(bounds("0*", 4), Err("Invalid range string: 0*".into()));
    }

    #[test]
    fn only_compute_and_fix_ranges_are_wildcards() {
        assert_eq!(split("c_a[*]"), Some(('c', "a", "*", "")));
        assert_eq!(split("f_b[2*][1]"), Some(('f', "b", "2*", "[1]")));
        assert_eq!(split("v_a[*]"), None);
        assert_eq!(split("c_a[1]"), None);
        assert_eq!(split("c_a[x*]"), None);
    }
}
