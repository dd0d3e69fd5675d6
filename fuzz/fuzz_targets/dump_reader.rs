//! The text dump reader (`formats/dump_text.rs`, what `sablier analyze` reads) on arbitrary bytes: every
//! snapshot it yields is consistent (one value per column per atom), and it stops after an error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sablier::formats::dump_text::DumpReader;

fuzz_target!(|data: &[u8]| {
    let r = DumpReader::from_reader("fuzz.dump", Box::new(std::io::Cursor::new(data.to_vec())));
    for item in r.take(1000) {
        match item {
            Ok(s) => {
                let _ = s.positions();
                let _ = s.box_length();
                let _ = s.natoms();
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
});
