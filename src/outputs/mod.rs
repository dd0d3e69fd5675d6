//! What a run writes: screen and log text, dump files, thermo lines, fix print files.

pub mod ave_chunk;
pub mod console;
pub mod dump;
pub mod run_summary;
pub mod thermo;
pub mod write_data;

/// Opens a text output the way LAMMPS's `file` / `append` keywords (and `log ... append`) do: created if
/// missing, then either started afresh or written at its end.
pub fn open_text(path: &std::path::Path, append: bool) -> std::io::Result<std::fs::File> {
    std::fs::OpenOptions::new().create(true).write(true).append(append).truncate(!append).open(path)
}
