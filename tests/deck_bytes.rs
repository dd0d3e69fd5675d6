//! Decks are bytes (issue 24): `lmp` runs a deck with a UTF-8 byte-order mark, a Latin-1 comment (`#Densité`
//! written by an editor set to ISO-8859-1, as the thesis decks may have been) and a non-UTF-8 byte inside a
//! `print` string; sablier refused the first with "Unknown command" and the other two as unreadable.

mod common;

use std::path::Path;
use std::process::Output;

fn run(dir: &Path, deck: &str) -> Output {
    common::sablier().current_dir(dir).args(["-in", deck, "-log", "none", "-echo", "none"]).output().unwrap()
}

fn runs_in_both(dir: &Path, deck: &str, bytes: &[u8], want: &str) {
    std::fs::write(dir.join(deck), bytes).unwrap();
    let o = run(dir, deck);
    assert!(o.status.success(), "{}", common::text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).lines().any(|l| l == want), "no line `{want}`:\n{}", common::text(&o));
    if common::lmp_available() {
        let l = common::lmp().current_dir(dir).args(["-in", deck, "-log", "none", "-echo", "none"]).output().unwrap();
        assert!(l.status.success(), "lmp refused it too:\n{}", common::text(&l));
    }
}

#[test]
fn a_byte_order_mark_at_the_top_is_not_part_of_the_first_command() {
    let t = tempfile::tempdir().unwrap();
    runs_in_both(t.path(), "bom.in", b"\xEF\xBB\xBFvariable a equal 2\nprint \"a = ${a}\"\n", "a = 2");
}

#[test]
fn a_latin1_comment_does_not_make_the_deck_unreadable() {
    let t = tempfile::tempdir().unwrap();
    runs_in_both(t.path(), "latin.in", b"variable rhoLo equal 1.91      #Densit\xE9 minimale\nprint \"rho = ${rhoLo}\"\n", "rho = 1.91");
}

#[test]
fn a_non_utf8_byte_in_a_print_string_is_printed_not_fatal() {
    let t = tempfile::tempdir().unwrap();
    // lmp drops the lead byte (`utils::utf8_subst`); sablier prints the Latin-1 letter: neither stops.
    runs_in_both(t.path(), "print.in", b"print \"caf\xE9\"\nprint \"after\"\n", "after");
    let o = run(t.path(), "print.in");
    assert!(String::from_utf8_lossy(&o.stdout).lines().any(|l| l == "café"), "{}", common::text(&o));
}
