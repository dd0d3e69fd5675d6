//! The equal-style formula grammar and evaluator on arbitrary text (`Variable::evaluate`): parse, list
//! references, evaluate at a fuzzer-chosen step. Invariant: no panic, no stack overflow.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = sablier_fuzz::formula(data);
});
