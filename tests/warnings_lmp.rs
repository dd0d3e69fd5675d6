//! LAMMPS's limit on warnings against lmp's screen: every warning line (without lmp's source location) and
//! every thermo row, in order. LAMMPS counts each warning (`Error::warning`), prints none past the limit (100,
//! `thermo_modify warn N`) or once a thermo line has seen more, says so once at the next thermo line
//! (`Thermo::lost_check`), and repeats the "Communication cutoff is 0.0" warning at each re-neighboring of a
//! shrink-wrapped box (`Comm::setup`). The deck makes many warnings: no pair style (so a cutoff of 0) in a box
//! shrink-wrapped along z, its atoms moving at speed 1 with a 0.1 skin, so that the list is rebuilt every 10 steps.

mod common;

use common::*;

/// The falling lattice with `pre` before its first run and `body` as the rest of the deck.
fn deck(pre: &str, body: &str) -> String {
    format!(
        "units lj\natom_style sphere\nboundary p p s\nlattice sc 1.0\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n\
         create_atoms 1 box\nvelocity all set 0 0 -1\nneighbor 0.1 bin\nfix 1 all nve/sphere\n{pre}{body}"
    )
}

/// The warning lines (lmp's `(src/file.cpp:N)` suffix taken off) and thermo rows of a run of `deck`.
fn warnings_and_rows(deck: &str, prog: std::process::Command) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), deck).unwrap();
    let o = run_in(prog, dir.path(), "deck.in", &[]);
    assert!(o.status.success(), "{}", text(&o));
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter(|l| l.starts_with("WARNING: ") || is_thermo_row(l))
        .map(|l| l.split(" (src/").next().unwrap().to_string())
        .collect()
}

const CUTOFF_0: &str = "WARNING: Communication cutoff is 0.0. No ghost atoms will be generated. Atoms may get lost.";

/// lmp's lines for `deck`, and the same from sablier.
fn both(deck: &str) -> (Vec<String>, Vec<String>) {
    (warnings_and_rows(deck, lmp()), warnings_and_rows(deck, sablier()))
}

#[test]
fn warnings_are_capped_as_lammps_caps_them() {
    if !lmp_available() {
        return;
    }
    // Each case: the deck, and how many cutoff warnings lmp prints (checked on lmp by hand, so that a change of
    // the deck that no longer makes the warnings cannot pass as agreement).
    let cases: Vec<(&str, String, usize)> = vec![
        // The default limit, not reached: the setup's warning and one per re-neighboring (10 in 100 steps).
        ("default, 100 steps", deck("", "run 100\n"), 11),
        // Past the limit: 100 printed (the sorting warning and 99 of the cutoff), then the notice at step 1000.
        ("default, 2000 steps", deck("thermo 500\n", "run 2000\n"), 99),
        ("warn 5", deck("thermo_modify warn 5\n", "run 100\n"), 4),
        ("warn ignore", deck("thermo_modify warn ignore\n", "run 100\n"), 0),
        // After `reset` the count starts again, but the last thermo line's count still holds warnings back
        // until the next thermo line.
        ("warn reset", deck("thermo_modify warn 5\nthermo 20\n", "run 100\nthermo_modify warn reset\nrun 100\n"), 8),
        ("warn default", deck("thermo_modify warn 5\n", "run 100\nthermo_modify warn default\nrun 100\n"), 14),
        // A new thermo_style is a new Thermo: it gives the notice again.
        ("thermo_style", deck("thermo_modify warn 5\n", "run 100\nthermo_style one\nrun 100\n"), 4),
    ];
    for (name, d, cutoff_warnings) in &cases {
        let (l, s) = both(d);
        assert_eq!(s, l, "{name}: sablier's warnings and thermo rows against lmp's");
        assert_eq!(l.iter().filter(|w| *w == CUTOFF_0).count(), *cutoff_warnings, "{name}: lmp's cutoff warnings");
    }
    let (l, _) = both(&cases[1].1);
    assert!(l.contains(&"WARNING: Too many warnings: 101 vs 100. All future warnings will be suppressed".to_string()), "{l:?}");
}

/// `thermo_modify warn always` (a limit of 0) silences every warning in LAMMPS 29Sep2021, the opposite of its
/// documentation: sablier does the same and says so, in its own advice (which no limit holds back).
#[test]
fn warn_always_silences_lammps_warnings_and_sablier_says_so() {
    if !lmp_available() {
        return;
    }
    let d = deck("thermo_modify warn always\n", "run 100\n");
    let (l, s) = both(&d);
    assert!(l.iter().all(|w| !w.starts_with("WARNING")), "lmp printed warnings: {l:?}");
    let (advice, rest): (Vec<String>, Vec<String>) = s.into_iter().partition(|w| w.starts_with("WARNING: thermo_modify warn always"));
    assert_eq!(advice.len(), 1, "{advice:?}");
    assert!(advice[0].contains("prints no warning at all") && advice[0].ends_with("(deck.in:11:20)"), "{}", advice[0]);
    assert_eq!(rest, l);
}

/// The warnings of `lmp->init()` outside a run and of reading data, against lmp's: image flags reset along each
/// non-periodic axis (one warning per axis), failing shell commands in strerror's words, atoms integrated twice at
/// write_data and write_restart, and `write_data noinit`, which skips the init (no message, no warnings, the box
/// not shrink-wrapped again).
#[test]
fn init_and_read_data_warnings_match_lmp() {
    if !lmp_available() {
        return;
    }
    let data = "LAMMPS data file\n\n2 atoms\n1 atom types\n\n0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\nAtoms # sphere\n\n\
                1 1 1 1 1 1 1 1 0 2\n2 1 1 1 3 3 3 0 1 -1\n";
    let d = "units lj\natom_style sphere\nboundary f s m\nread_data d.data\nshell mkdir full\nshell mkdir full/inside\n\
             shell rmdir full\nshell false\nvelocity all set 0.3 0 -1\nneighbor 0.3 bin\nfix 1 all nve/sphere\nrun 7\n\
             write_data n1.data noinit\nfix 2 all nve/sphere\nwrite_data n2.data\nwrite_restart r.bin\n";
    let run = |prog: std::process::Command| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("d.data"), data).unwrap();
        std::fs::write(dir.path().join("deck.in"), d).unwrap();
        let o = run_in(prog, dir.path(), "deck.in", &[]);
        assert!(o.status.success(), "{}", text(&o));
        let lines: Vec<String> = String::from_utf8_lossy(&o.stdout)
            .lines()
            .filter(|l| l.starts_with("WARNING: ") || l.starts_with("System init"))
            .map(|l| l.split(" (src/").next().unwrap().to_string())
            .collect();
        // The data file without its first line (the writer's name and version).
        let noinit: Vec<String> = std::fs::read_to_string(dir.path().join("n1.data")).unwrap().lines().skip(1).map(String::from).collect();
        (lines, noinit)
    };
    let (l, ln) = run(lmp());
    let (s, sn) = run(sablier());
    assert_eq!(s, l);
    assert_eq!(sn, ln, "write_data noinit");
    // What the deck is there to make lmp print (so that a changed deck cannot pass as agreement).
    for w in [
        "WARNING: Non-zero imageflag(s) in x direction for non-periodic boundary reset to zero",
        "WARNING: Non-zero imageflag(s) in z direction for non-periodic boundary reset to zero",
        "WARNING: Shell command 'rmdir' failed with error 'Directory not empty'",
        "WARNING: Shell command returned with non-zero status",
        "WARNING: One or more atoms are time integrated more than once",
    ] {
        assert!(l.iter().any(|x| x == w), "lmp did not print {w}: {l:?}");
    }
    assert_eq!(l.iter().filter(|x| x.starts_with("System init")).count(), 2, "{l:?}");
}
