//! `balance` and `fix balance` on one process (`src/balance.cpp`, `src/fix_balance.cpp`), and `comm_style`
//! (`Input::comm_style`). One process owns the whole box: nothing moves, but LAMMPS still checks the arguments,
//! wraps the atoms into the periodic box, prints its statistics, and `fix balance` still forces re-neighborings
//! (`engine::fixes::balance`).

use std::time::Instant;

use crate::engine::fixes::{Balance, FixKind};
use crate::formats::cfmt;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

/// How a balance divides the box: `x`/`y`/`z` (uniform or given cuts), `shift`, or none given.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Style {
    None,
    Xyz,
    Shift,
}

/// The shift string (`Balance::command`, `FixBalance::FixBalance`): x, y, z, each at most once.
fn shift_string_ok(s: &str) -> bool {
    s.len() <= 3 && s.chars().all(|c| matches!(c, 'x' | 'y' | 'z')) && !s.chars().enumerate().any(|(i, c)| s[i + 1..].contains(c))
}

/// `Balance::options`: the keywords after the style. Weights and the output file are not implemented.
fn options(a: &Args, from: usize) -> Result<(), DeckError> {
    match from < a.len() {
        false => Ok(()),
        true => match a.word(from) {
            "weight" | "out" => Err(DeckError::unsupported(format!("balance keyword {}", a.word(from))).at_word(from)),
            _ => Err(DeckError::illegal("Illegal (fix) balance command").at_word(from)),
        },
    }
}

/// `balance thresh style args keyword value ...`.
pub fn balance(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal("Balance command before simulation box is defined").at_word(0));
    }
    it.console.message("Balancing ...\n");
    let start = Instant::now();
    let illegal = |i: usize| DeckError::illegal("Illegal balance command").at_word(i);
    if a.len() < 3 {
        return Err(illegal(a.len().min(2)));
    }
    let thresh = a.num(1)?;
    let mut style = Style::None;
    let mut i = 2;
    while i < a.len() {
        match a.word(i) {
            "x" | "y" | "z" => {
                if style == Style::Shift {
                    return Err(illegal(i));
                }
                style = Style::Xyz;
                // With one process along the axis there are no cuts to give: a word other than `uniform`
                // is read as the next keyword.
                i += if a.has(i + 1) && a.word(i + 1) == "uniform" { 2 } else { 1 };
            }
            "shift" => {
                if style != Style::None || !a.has(i + 3) {
                    return Err(illegal(i));
                }
                check_shift(a, i, &illegal, "Balance shift string is invalid")?;
                style = Style::Shift;
                i += 4;
            }
            "rcb" => {
                if style != Style::None {
                    return Err(illegal(i));
                }
                return Err(DeckError::illegal("Balance rcb cannot be used with comm_style brick").at_word(i).with_help("sablier supports comm_style brick only"));
            }
            _ => break,
        }
    }
    options(a, i)?;
    // `comm->setup()`, before the threshold is looked at.
    crate::interpreter::run::warn_if_no_ghosts(it);
    let Some(sys) = it.sys.as_mut() else { return Ok(()) };
    // `domain->pbc()` and `reset_box()` before balancing, as the next run's setup would do them.
    sys.domain.pbc(&mut sys.atoms);
    sys.domain.reset_box(&sys.atoms);
    // One process: the load is every atom, the imbalance factor 1 (also with no atoms); below the threshold LAMMPS
    // stops here.
    let imbalance = 1.0;
    if imbalance < thresh {
        return Ok(());
    }
    let load = sys.atoms.len() as f64;
    // `Balance::shift` counts one pass when there are atoms (no cut to move), none when there are none.
    let niter = if style == Style::Shift && !sys.atoms.is_empty() { 1 } else { 0 };
    let g8 = |v: f64| cfmt::format_f64("%#.8g", v).unwrap_or_else(|_| v.to_string());
    let cuts = format!("{} {}", g8(0.0), g8(1.0));
    let text = format!(
        " rebalancing time: {:.3} seconds\n  iteration count = {niter}\n  initial/final maximal load/proc = {} {}\n  initial/final imbalance factor  = {} {}\n  x cuts: {cuts}\n  y cuts: {cuts}\n  z cuts: {cuts}\n",
        start.elapsed().as_secs_f64(),
        g8(load),
        g8(load),
        g8(imbalance),
        g8(imbalance),
    );
    it.console.message(&text);
    Ok(())
}

/// `fix ID group balance Nfreq thresh style args keyword value ...`.
pub fn parse_fix_balance(a: &Args) -> Result<FixKind, DeckError> {
    let illegal = |i: usize| DeckError::illegal("Illegal fix balance command").at_word(i);
    if a.len() < 6 {
        return Err(illegal(a.len()));
    }
    let nevery = a.int(4)?;
    if nevery < 0 {
        return Err(illegal(4));
    }
    a.num(5)?;
    let mut i = 6;
    match a.word(6) {
        "shift" => {
            if !a.has(i + 3) {
                return Err(illegal(a.len()));
            }
            check_shift(a, i, &illegal, "Fix balance shift string is invalid")?;
            i += 4;
        }
        "rcb" => return Err(DeckError::illegal("Fix balance rcb cannot be used with comm_style brick").at_word(6).with_help("sablier supports comm_style brick only")),
        _ => return Err(illegal(6)),
    }
    options(a, i)?;
    Ok(FixKind::Balance(Balance::new(nevery)))
}

/// `comm_style brick|tiled`: brick is LAMMPS's default (and a no-op when already in force); tiled makes other
/// ghost atoms and refuses the granular pair styles' history with newton on in LAMMPS 29Sep2021 ("Reverse comm
/// fix variable not yet supported by CommTiled"), so sablier does not take it.
pub fn comm_style(_it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() < 2 {
        return Err(DeckError::illegal("Illegal comm_style command").at_word(a.len()));
    }
    match a.word(1) {
        "brick" => Ok(()),
        "tiled" => Err(DeckError::unsupported("comm_style tiled").at_word(1).with_help("comm_style brick (LAMMPS's default) is supported")),
        _ => Err(DeckError::illegal("Illegal comm_style command").at_word(1)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_strings_as_lammps_checks_them() {
        for ok in ["x", "xy", "zyx", "xz"] {
            assert!(shift_string_ok(ok), "{ok}");
        }
        for bad in ["xx", "xa", "xyzx", "q"] {
            assert!(!shift_string_ok(bad), "{bad}");
        }
        // An empty string (a quoted "") passes LAMMPS's checks too: no dimension is balanced.
        assert!(shift_string_ok(""));
    }

    /// fmt's `{:.8}` of LAMMPS's statistics keeps the trailing zeros: `%#.8g`.
    #[test]
    fn statistics_format() {
        assert_eq!(cfmt::format_f64("%#.8g", 64.0).unwrap(), "64.000000");
        assert_eq!(cfmt::format_f64("%#.8g", 160.0).unwrap(), "160.00000");
        assert_eq!(cfmt::format_f64("%#.8g", 0.0).unwrap(), "0.0000000");
        assert_eq!(cfmt::format_f64("%#.8g", 1.0).unwrap(), "1.0000000");
    }
}

/// The three values after `shift` at word `i` (dimensions, iterations, stop threshold), as `Balance::options` and
/// `FixBalance` check them.
fn check_shift(a: &Args, i: usize, illegal: &dyn Fn(usize) -> DeckError, invalid: &str) -> Result<(), DeckError> {
    if a.word(i + 1).len() > 3 {
        return Err(illegal(i + 1));
    }
    if a.int(i + 2)? <= 0 {
        return Err(illegal(i + 2));
    }
    if a.num(i + 3)? < 1.0 {
        return Err(illegal(i + 3));
    }
    if !shift_string_ok(a.word(i + 1)) {
        return Err(DeckError::illegal(invalid).at_word(i + 1));
    }
    Ok(())
}
