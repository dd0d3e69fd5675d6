//! The restart reader on arbitrary bytes: the framing (magic, version, length, CRC-32) and, past it,
//! the payload decoder, fed directly so the fuzzer is not stopped by the checksum. Invariant: a typed
//! error or a state whose neighbor list indexes existing atoms, never a panic or a huge allocation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sablier::formats::restart;

fuzz_target!(|data: &[u8]| {
    let _ = restart::unframe("fuzz.restart", data);
    if let Ok(state) = sablier::interpreter::restart::decode_payload("fuzz.restart", data) {
        let n = state.atoms.len();
        let l = &state.neighbor.list;
        assert!(l.start.is_empty() || l.start.len() == n + 1);
        assert!(l.j.iter().all(|&j| (j as usize) < n));
    }
});
