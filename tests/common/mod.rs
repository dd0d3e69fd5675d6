//! Shared by the integration tests: finding the LAMMPS oracle, running sablier and lmp in a folder.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub mod differential;

/// Whether `lmp` can be run. When it cannot and `SABLIER_REQUIRE_LMP` is set (as `.ci/run` does), the test
/// fails instead of skipping: a CI run without the oracle must not look green.
pub fn lmp_available() -> bool {
    let ok = lmp().arg("-h").output().map(|o| o.status.success()).unwrap_or(false);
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

/// `lmp`, with a directory of its own for Open MPI's run-time files. Debian's lmp initialises MPI even when run
/// alone, and singletons started at once share /tmp/ompi.HOST.UID: one exiting can remove it while another creates it
/// ("A call to mkdir was unable to create the desired directory ... File exists", then orte_init fails).
pub fn lmp() -> Command {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let base = std::env::temp_dir().join("sablier-tests-ompi").join(format!("{}-{k}", std::process::id()));
    let mut c = Command::new("lmp");
    if std::fs::create_dir_all(&base).is_ok() {
        c.env("OMPI_MCA_orte_tmpdir_base", &base);
    }
    c
}

/// Thermo rows of a screen text: lines of numbers only, the first an integer step, words joined by one space.
#[allow(dead_code)]
pub fn thermo_rows(text: &str) -> Vec<String> {
    let row = |l: &str| {
        let w: Vec<&str> = l.split_whitespace().collect();
        w.len() >= 3 && w[0].parse::<i64>().is_ok() && w.iter().all(|x| x.parse::<f64>().is_ok())
    };
    text.lines().filter(|l| row(l)).map(|l| l.split_whitespace().collect::<Vec<_>>().join(" ")).collect()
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

/// The small smooth-cylinder deck (tests/decks/smooth_cyl.in) made rough, written to `dir/rough_wall.in`: the
/// thesis' side wall is frictionless (`xmu_gp` 0 with dampflag 0 gives a zero tangential force and resets the
/// wall's shear history at every step, in LAMMPS as here), so the grain-wall friction becomes `xmu` and the grains
/// are set moving out and around the axis (v = 0.5 (x - y, y + x, 0)): they hit and slide along the side wall and
/// `fix wall/gran/region` carries its shear history from step to step.
pub fn rough_wall_deck(dir: &Path, xmu: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tests/decks/smooth_cyl.in")).unwrap();
    let (groups, smooth) = ("group      parois type 2", "variable xmu_gp equal 0 ");
    assert!(text.contains(groups) && text.contains(smooth), "smooth_cyl.in no longer reads as the rough-wall variant expects");
    let swirl = "\nvariable swirlx atom 0.5*x-0.5*y\nvariable swirly atom 0.5*y+0.5*x\nvelocity libre set v_swirlx v_swirly 0.0\n";
    let text = text.replacen(groups, &format!("{groups}{swirl}"), 1).replacen(smooth, &format!("variable xmu_gp equal {xmu} "), 1);
    let deck = dir.join("rough_wall.in");
    std::fs::write(&deck, text).unwrap();
    deck
}

/// Whether a screen line is a thermo row: numbers only (five or more), the first an integer step.
pub fn is_thermo_row(line: &str) -> bool {
    let w: Vec<&str> = line.split_whitespace().collect();
    w.len() >= 5 && w[0].parse::<i64>().is_ok() && w.iter().all(|x| x.parse::<f64>().is_ok())
}

/// Each `head` + body deck, written as `bad.in` in a fresh folder, must stop sablier with exit 1 and `message`
/// (no panic), and, when `lmp` is available, make lmp print the same message: LAMMPS's own verdict on the deck.
pub fn assert_refused_like_lmp(head: &str, cases: &[(&str, &str)]) {
    let dir = tempfile::tempdir().unwrap();
    for (body, msg) in cases {
        std::fs::write(dir.path().join("bad.in"), format!("{head}{body}")).unwrap();
        let o = run_in(sablier(), dir.path(), "bad.in", &[]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(1), "{body}: {t}");
        assert!(t.contains(msg) && !t.contains("panicked"), "{body}: expected `{msg}`:\n{t}");
        if lmp_available() {
            let l = run_in(lmp(), dir.path(), "bad.in", &[]);
            assert!(text(&l).contains(msg), "lmp on {body}:\n{}", text(&l));
        }
    }
}
