//! Shared by the integration tests: finding the LAMMPS oracle, running sablier and lmp in a folder.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Whether `lmp` can be run. When it cannot and `SABLIER_REQUIRE_LMP` is set (as `.ci/run` does), the test
/// fails instead of skipping: a CI run without the oracle must not look green.
pub fn lmp_available() -> bool {
    let ok = Command::new("lmp").arg("-h").output().map(|o| o.status.success()).unwrap_or(false);
    if !ok {
        if std::env::var_os("SABLIER_REQUIRE_LMP").is_some() {
            panic!("SABLIER_REQUIRE_LMP is set but `lmp` cannot be run (apt-get install -y lammps)");
        }
        eprintln!("note: `lmp` is not on PATH; skipping the comparison with LAMMPS");
    }
    ok
}

/// The repository root (tests run from it, but be explicit).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn sablier() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sablier"))
}

/// Runs `prog -in deck -log none -echo none` plus extra args in `dir`.
pub fn run_in(mut cmd: Command, dir: &Path, deck: &str, extra: &[&str]) -> Output {
    cmd.current_dir(dir).args(["-in", deck, "-log", "none", "-echo", "none"]).args(extra);
    cmd.output().expect("cannot start the program")
}

pub fn lmp() -> Command {
    Command::new("lmp")
}

pub fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// Every file below `dir`, recursively, in sorted path order.
pub fn files_below(dir: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let p = e.expect("directory entry").path();
        if p.is_dir() {
            v.extend(files_below(&p));
        } else {
            v.push(p);
        }
    }
    v.sort();
    v
}
