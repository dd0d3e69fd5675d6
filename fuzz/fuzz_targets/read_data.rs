//! `read_data`'s parser on arbitrary bytes (read as LAMMPS does, bytes with lossy text). Invariant: a
//! located error or a data set, never a panic; what it accepts has finite numbers and a proper box.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sablier::formats::data_file;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(d) = data_file::parse(&text, "fuzz.data") {
        for k in 0..3 {
            assert!(d.lo[k].is_finite() && d.hi[k].is_finite() && d.lo[k] < d.hi[k], "{:?} {:?}", d.lo, d.hi);
        }
        for a in &d.atoms {
            assert!(a.x.iter().all(|v| v.is_finite()) && a.diameter >= 0.0 && a.density > 0.0);
        }
    }
});
