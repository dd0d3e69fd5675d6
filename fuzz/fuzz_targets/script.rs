//! The script layer on arbitrary text: logical lines (`&`, triple quotes), comments, `$` substitution
//! (with a resolver that returns fuzzer-chosen text or an error), words, and execution-time substitution.
//! Invariants: no panic; substituted text keeps one origin per byte; word spans lie inside the line.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sablier::script::error::ScriptError;
use sablier::script::line::{comment_start, split_words, substitute, substitute_all, SubstRef};
use sablier::script::reader::split_logical_lines;

fuzz_target!(|data: &[u8]| {
    // First byte: length of the value every `$` reference resolves to; the value is the deck's tail.
    let Some((&n, rest)) = data.split_first() else { return };
    let text = String::from_utf8_lossy(rest);
    let cut = text.char_indices().rev().nth((n % 16) as usize).map(|(i, _)| i).unwrap_or(0);
    let (deck, value) = text.split_at(cut);
    for line in split_logical_lines(deck) {
        // Locations at both ends and one inside (every byte would make each run quadratic).
        for b in [0, line.text.len() / 2, line.text.len(), line.text.len() + 1] {
            let _ = line.loc(b);
        }
        let body = &line.text[..comment_start(&line.text)];
        let mut resolve = |s: SubstRef<'_>, at: usize| -> Result<String, ScriptError> {
            match s {
                SubstRef::Name("a") => Err(ScriptError::IllegalVariable { name: "a".into(), offset: at }),
                _ => Ok(value.to_string()),
            }
        };
        if let Ok(s) = substitute(body, &mut resolve) {
            assert_eq!(s.origin.len(), s.text.len());
            if let Ok(words) = split_words(&s) {
                for w in words {
                    assert!(w.start <= w.end && w.end <= body.len(), "{w:?} in {body:?}");
                    let _ = substitute_all(&w.text, &mut resolve);
                }
            }
        }
    }
});
