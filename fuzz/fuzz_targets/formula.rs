//! The equal-style formula grammar and evaluator on arbitrary text (`Variable::evaluate`): parse, list
//! references, evaluate at a fuzzer-chosen step. Invariant: no panic, no stack overflow.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sablier::script::formula;
use sablier::script::random::EqualRandom;
use sablier_fuzz::Env;

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let step = i32::from_le_bytes([data[0], data[1], data[2], data[3]]) as i64;
    let text = String::from_utf8_lossy(&data[4..]);
    if let Ok(e) = formula::parse(&text) {
        let _ = formula::references(&e);
        let mut env = Env { rng: EqualRandom::default(), step };
        let _ = formula::eval(&e, &mut env);
    }
});
