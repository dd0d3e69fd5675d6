//! The text dump reader (`formats/dump_text.rs`, what `sablier analyze` reads) on arbitrary bytes: every
//! snapshot it yields is consistent (one value per column per atom), and it stops after an error.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = sablier_fuzz::dump_reader(data);
});
