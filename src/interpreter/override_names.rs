//! `--override NAME=VALUE` checked against the deck before anything runs: a name that no `variable` command of
//! the deck defines is a typo (`nsoch` for `nCyc`) that would otherwise start a run of hours with the deck's own
//! value. LAMMPS has no `--override`; its `-var` of an unknown name is silently unused too, which is why this
//! check exists here.

use std::path::Path;

use crate::script::{line, reader};

/// The names the deck's `variable` commands define, read from the text (no `$` substitution, nothing run), and
/// whether that list is complete: a deck that `include`s another file or builds a variable name from `$` may
/// define names this cannot see.
pub fn variables_in(text: &str) -> (Vec<String>, bool) {
    let mut names: Vec<String> = Vec::new();
    let mut complete = true;
    for l in reader::split_logical_lines(text) {
        let body = &l.text[..line::comment_start(&l.text)];
        let mut w = body.split_whitespace();
        match (w.next(), w.next()) {
            (Some("variable"), Some(name)) if name.contains('$') => complete = false,
            (Some("variable"), Some(name)) if !names.iter().any(|n| n == name) => names.push(name.to_string()),
            (Some("include"), _) => complete = false,
            _ => {}
        }
    }
    (names, complete)
}

/// Ok(None) when every override names a variable of the deck; Ok(Some(warning)) when some does not but the deck
/// may define it where this cannot see; Err(message) when it surely does not.
pub fn check(deck: &Path, overrides: &[(String, String)]) -> Result<Option<String>, String> {
    if overrides.is_empty() {
        return Ok(None);
    }
    // An unreadable deck is reported by the run itself, with LAMMPS's words.
    let Ok(bytes) = std::fs::read(deck) else { return Ok(None) };
    let (names, complete) = variables_in(&reader::decode_deck(&bytes));
    let Some((name, value)) = overrides.iter().find(|(n, _)| !names.contains(n)) else { return Ok(None) };
    let hint = super::error::did_you_mean(name, names.iter().map(String::as_str)).map(|h| format!(" ({h})")).unwrap_or_default();
    let listed = if names.is_empty() { "none".to_string() } else { names.join(" ") };
    let msg = format!("--override {name}={value}: {} defines no variable `{name}`{hint}; its variables: {listed}", deck.display());
    if complete {
        Err(msg)
    } else {
        Ok(Some(format!("{msg} (it includes other files or builds names with $, which may define it)")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_come_from_variable_commands_only() {
        let (n, complete) = variables_in("variable a equal 1 # c\n# variable b equal 2\nvariable  nCyc equal &\n 10\nprint \"variable c\"\n");
        assert_eq!(n, ["a", "nCyc"]);
        assert!(complete);
        assert!(!variables_in("include more.in\n").1);
        assert!(!variables_in("variable ${x} equal 1\n").1);
    }
}
