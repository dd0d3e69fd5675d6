//! `read_data`'s parser on arbitrary bytes (read as LAMMPS does, bytes with lossy text). Invariant: a
//! located error or a data set, never a panic; what it accepts has finite numbers and a proper box.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = sablier_fuzz::read_data(data);
});
