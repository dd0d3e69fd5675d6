//! Locations survive `&` continuation and `$` substitution: errors and words found in the joined,
//! substituted text map back to the physical line and column the user wrote.

use sablier::script::error::ScriptError;
use sablier::script::formula;
use sablier::script::line::{comment_start, split_words, substitute, SubstRef};
use sablier::script::reader::split_logical_lines;

fn resolve(r: SubstRef<'_>, at: usize) -> Result<String, ScriptError> {
    match r {
        SubstRef::Name("a") => Ok("A".into()),
        SubstRef::Name("q") => Ok("\"two words\"".into()),
        SubstRef::Name(n) => Err(ScriptError::IllegalVariable { name: n.into(), offset: at }),
        SubstRef::Immediate { expr, .. } => {
            let e = formula::parse(expr).map_err(|e| ScriptError::from_immediate(e, at))?;
            let v = formula::eval_constant(&e).map_err(|e| ScriptError::from_immediate(e.into(), at))?;
            Ok(v.to_string())
        }
    }
}

const DECK: &str = concat!(
    "variable a string A\n",
    "print \"x\" &\n",
    "   ${a} \"bad\"quote\n",
    "print $(1+ &\n",
    "2*)\n",
    "fix 1 all ${q} &\n",
    "  ${zz} # comment &\n",
    "ignored\n",
);

#[test]
fn quote_error_after_substitution_on_a_continuation_line() {
    let lines = split_logical_lines(DECK);
    let l = &lines[1];
    assert_eq!(l.text, "print \"x\"    ${a} \"bad\"quote");
    let s = substitute(&l.text[..comment_start(&l.text)], &mut resolve).unwrap();
    let e = split_words(&s).unwrap_err();
    assert_eq!(e.to_string(), "Input line quote not followed by white-space");
    // `q` of `quote` on physical line 3, column 14 (`   ${a} "bad"` is 13 chars).
    assert_eq!(l.loc(e.offset()), (3, 14));
}

#[test]
fn formula_error_inside_immediate_across_lines() {
    let lines = split_logical_lines(DECK);
    let l = &lines[2];
    assert_eq!(l.text, "print $(1+ 2*)");
    let e = substitute(&l.text, &mut resolve).unwrap_err();
    assert_eq!(e.to_string(), "Invalid syntax in variable formula");
    // The formula `1+ 2*` ends at the `)`, which the user wrote on line 5, column 3.
    assert_eq!(l.loc(e.offset()), (5, 3));
}

#[test]
fn substituted_words_span_their_reference() {
    let lines = split_logical_lines(DECK);
    let l = &lines[3];
    // The comment ends in `&`, so it swallows `ignored`; the comment is stripped before substitution.
    assert_eq!(l.text, "fix 1 all ${q}   ${zz} # comment ignored");
    let copy = &l.text[..comment_start(&l.text)];
    let e = substitute(copy, &mut resolve).unwrap_err();
    assert_eq!(e, ScriptError::IllegalVariable { name: "zz".into(), offset: 17 });
    assert_eq!(l.loc(e.offset()), (7, 3));
    // With `zz` known, the quoted value of `q` becomes one word whose span is `${q}` on line 6.
    let s = substitute(copy, &mut |r, at| match r {
        SubstRef::Name("zz") => Ok("Z".into()),
        r => resolve(r, at),
    })
    .unwrap();
    let words = split_words(&s).unwrap();
    let w = &words[3];
    assert_eq!((w.text.as_str(), w.quoted), ("two words", true));
    assert_eq!((l.loc(w.start), l.loc(w.end - 1)), ((6, 11), (6, 14)));
    assert_eq!((l.loc(words[4].start), words[4].text.as_str()), ((7, 3), "Z"));
}
