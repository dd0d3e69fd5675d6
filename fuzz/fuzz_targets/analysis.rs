//! What `sablier analyze`, `voronoi` and `compare` do after reading a dump (Φ(z), Φ(r), the summary, Voronoi
//! cells and their tables, compare's matching by id), on arbitrary bytes; invariants in `sablier_fuzz::analysis`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = sablier_fuzz::analysis(data);
});
