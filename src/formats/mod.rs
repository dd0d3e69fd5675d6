//! Text formats shared by outputs and analysis (C printf-style number formatting, data and dump files).

pub mod cfmt;
pub mod data_file;
pub mod dump_text;
pub mod restart;

/// Writes `bytes` to `path` so that the file never exists half-written under its real name: to `path.partial`,
/// synced, then renamed over `path` (a crash leaves at most a stray `.partial`).
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".partial");
    let tmp = std::path::PathBuf::from(tmp);
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    drop(f);
    std::fs::rename(&tmp, path)
}
