//! The script layer on arbitrary text: logical lines (`&`, triple quotes), comments, `$` substitution
//! (with a resolver that returns fuzzer-chosen text or an error), words, and execution-time substitution.
//! Invariants: no panic; substituted text keeps one origin per byte; word spans lie inside the line.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = sablier_fuzz::script(data);
});
