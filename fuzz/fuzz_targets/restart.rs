//! The restart reader on arbitrary bytes: the framing (magic, version, length, CRC-32) and, past it,
//! the payload decoder, fed directly so the fuzzer is not stopped by the checksum. Invariant: a typed
//! error or a state whose neighbor list indexes existing atoms, never a panic or a huge allocation.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = sablier_fuzz::restart(data);
});
