//! Text formats shared by outputs and analysis (C printf-style number formatting, data and dump files).

pub mod cfmt;
pub mod data_file;
pub mod dump_text;
pub mod restart;

use std::path::{Path, PathBuf};

/// A temporary name beside `path` that no other writer uses: `NAME.partial.PID.N`. One shared `NAME.partial`
/// made two runs writing the same dump (or two dumps of one run with the same file name) truncate and rename
/// each other's file, and the loser died with "Error writing dump file".
pub fn temporary_beside(path: &Path) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".partial.{}.{n}", std::process::id()));
    PathBuf::from(tmp)
}

/// Why `write_replacing` failed: the temporary file could not be created (a missing folder, no permission),
/// or writing, syncing or renaming it did (a full disk). Either way no temporary file is left behind.
#[derive(Debug)]
pub enum ReplaceError {
    Create(std::io::Error),
    Write(std::io::Error),
}

/// Writes `bytes` to `path` so that the file never exists half-written under its real name: to a temporary
/// file beside it (`temporary_beside`), synced when `sync`, then renamed over `path`.
pub fn write_replacing(path: &Path, bytes: &[u8], sync: bool) -> Result<(), ReplaceError> {
    use std::io::Write;
    let tmp = temporary_beside(path);
    let mut f = std::fs::File::create(&tmp).map_err(ReplaceError::Create)?;
    let r = f.write_all(bytes).and_then(|()| if sync { f.sync_all() } else { Ok(()) }).and_then(|()| {
        drop(f);
        std::fs::rename(&tmp, path)
    });
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r.map_err(ReplaceError::Write)
}

/// `write_replacing`, synced: for restart files, which a crash must never leave half-written.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_replacing(path, bytes, true).map_err(|e| match e {
        ReplaceError::Create(e) | ReplaceError::Write(e) => e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_writer_gets_its_own_temporary_and_a_failed_one_leaves_none() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("dump.100.txt");
        assert_ne!(temporary_beside(&p), temporary_beside(&p));
        // A rename over a folder fails after the temporary was written: it must be gone afterwards.
        std::fs::create_dir(&p).unwrap();
        assert!(matches!(write_replacing(&p, b"x", false), Err(ReplaceError::Write(_))));
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().map(|e| e.file_name()).collect();
        assert_eq!(left, vec![std::ffi::OsString::from("dump.100.txt")], "a temporary file was left behind");
        let q = dir.path().join("ok.txt");
        write_atomically(&q, b"abc").unwrap();
        assert_eq!(std::fs::read(&q).unwrap(), b"abc");
    }
}
