//! What a run writes: screen and log text, dump files, thermo lines, fix print files.

pub mod console;
pub mod dump;
pub mod thermo;
