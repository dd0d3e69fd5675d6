//! The run summary after each `run` against lmp's (`Finish::end`): every line from `Loop time` to `Dangerous
//! builds` with the clock's numbers masked (loop time, CPU %, section times and shares, the performance line's
//! speeds) and everything else byte for byte: the task count, the section rows in LAMMPS's order, Nlocal, Nghost,
//! Neighs with their histograms, the list statistics. Nghost is LAMMPS's ghost-atom count on one process
//! (`CommBrick::borders`), which sablier does not make but counts: the decks cover one swap pair per periodic
//! axis, boxes shorter than the ghost cutoff (two and three pairs), a non-periodic and a shrink-wrapped axis, no
//! pair style (LAMMPS's neighbor cutoff is then 0, with its warning that no ghosts will be made), an empty box
//! (no average line) and a six-digit atom count (the {fmt} quirk of `run_summary::count_field`).

mod common;

use common::*;

/// A granular lattice with `comm_modify cutoff` (`cm`), box length `lx` along x and boundary `bz` along z.
const GRANULAR: &str = "units lj\natom_style sphere\nboundary p p ${bz}\ncomm_modify vel yes cutoff ${cm}\nlattice sc 1.0\n\
                        region b block 0 ${lx} 0 3 0 3\ncreate_box 1 b\ncreate_atoms 1 box\nset type 1 diameter 0.9 density 1.0\n\
                        velocity all create 0.01 4928 loop geom\nvelocity all set NULL NULL 0.0\npair_style granular\n\
                        pair_coeff * * hooke 1000 0.5 tangential linear_history 200 0.5 0.5\nfix 1 all nve/sphere\nrun 50\nrun 0\n";

/// No pair style: the neighbor cutoff is 0 whatever the skin, so only atoms exactly on a low face are sent.
const NO_PAIR: &str = "units lj\natom_style sphere\nboundary p p p\nregion b block 0 5 0 5 0 5\ncreate_box 1 b\nlattice sc 1.0\n\
                       create_atoms 1 box\nneighbor 1.6 bin\nfix 1 all nve/sphere\nrun 20\n";

/// A box without atoms.
const EMPTY: &str = "units lj\natom_style sphere\nboundary p p p\nregion b block 0 3 0 3 0 3\ncreate_box 1 b\nfix 1 all nve/sphere\nrun 5\n";

/// 100,000 atoms, no pair style.
const LATTICE_100K: &str = "units lj\natom_style sphere\nboundary p p f\nlattice sc 1.0\nregion b block 0 100 0 100 0 10\ncreate_box 1 b\n\
                            create_atoms 1 box\nrun 0\n";

/// `timer` settings (`${t}`): what the summary prints.
const TIMED: &str = "units lj\natom_style sphere\nboundary p p f\nlattice sc 1.0\nregion b block 0 3 0 3 0 3\ncreate_box 1 b\n\
                     create_atoms 1 box\nfix 1 all nve/sphere\ntimer ${t}\nrun 10\n";

/// The summary lines of every run, the clock's numbers replaced by `#`, and the warnings without lmp's source
/// location.
fn summaries(deck: &str, vars: &[&str], prog: std::process::Command) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), deck).unwrap();
    let o = run_in(prog, dir.path(), "deck.in", vars);
    assert!(o.status.success(), "{}", text(&o));
    let mut out = Vec::new();
    let mut on = false;
    for l in String::from_utf8_lossy(&o.stdout).lines() {
        if l.starts_with("New timer settings") {
            out.push(l.to_string());
            continue;
        }
        if let Some(w) = l.strip_prefix("WARNING: ") {
            out.push(format!("WARNING: {}", w.split(" (src/").next().unwrap()));
            continue;
        }
        // Under `timer off` the summary starts at the statistics.
        if l.starts_with("Loop time of ") || l.starts_with("Nlocal:") {
            on = true;
        }
        if l.starts_with("Loop time of ") {
            on = true;
            let w: Vec<&str> = l.split(' ').collect();
            out.push(format!("Loop time of # {}", w[4..].join(" ")));
            continue;
        }
        if !on {
            continue;
        }
        let masked = if l.starts_with("Performance: ") {
            "Performance: #".to_string()
        } else if let Some((_, rest)) = l.split_once("% CPU use") {
            format!("#% CPU use{rest}")
        } else if l.contains('|') && !l.starts_with("Section") {
            // A section row: its label and column layout, not its times.
            let cells: Vec<&str> = l.split('|').collect();
            format!("{}|{}", cells[0], cells[1..].iter().map(|c| if c.trim().is_empty() { c.to_string() } else { "#".to_string() }).collect::<Vec<_>>().join("|"))
        } else {
            l.to_string()
        };
        out.push(masked);
        if l.starts_with("Dangerous builds") {
            on = false;
        }
    }
    out
}

fn same_as_lmp(deck: &str, vars: &[&str]) -> Vec<String> {
    let sab = summaries(deck, vars, sablier());
    let lmp = summaries(deck, vars, lmp());
    assert_eq!(sab, lmp, "run summaries for {vars:?}");
    sab
}

/// The ghost count of each scene, as lmp's (and checked by hand for the first: 27 atoms on sites 0, 1, 2 of a
/// 3x3x3 periodic box with a 1.2 ghost cutoff: along x the 18 atoms with x <= 1.2 and the 9 with x >= 1.8, then
/// twice as many along y (atoms and x ghosts), four times along z: 27 + 54 + 108 = 189).
#[test]
fn summaries_match_lmp() {
    if !lmp_available() {
        return;
    }
    let nghost = |lines: &[String]| -> Vec<String> { lines.iter().filter(|l| l.starts_with("Nghost:")).cloned().collect() };
    // One swap pair per axis (cutoff 1.2 < 3), with LAMMPS's "Communication cutoff adjusted" warning.
    let one = same_as_lmp(GRANULAR, &["-var", "lx", "3", "-var", "cm", "1.0", "-var", "bz", "p"]);
    assert_eq!(nghost(&one)[0], "Nghost:        189.000 ave         189 max         189 min");
    assert!(one.iter().any(|l| l == "Section |  min time  |  avg time  |  max time  |%varavg| %total"));
    assert!(one.iter().any(|l| l == "Performance: #"), "lj units have a performance line: {one:?}");
    // A ghost cutoff longer than the box: two swap pairs per axis (973 ghosts), and the `run 0` summary.
    let two = same_as_lmp(GRANULAR, &["-var", "lx", "3", "-var", "cm", "3.5", "-var", "bz", "p"]);
    assert_eq!(nghost(&two)[0], "Nghost:        973.000 ave         973 max         973 min");
    // A box one lattice site long along x (shorter than the 1.2 neighbor cutoff).
    same_as_lmp(GRANULAR, &["-var", "lx", "1", "-var", "cm", "0", "-var", "bz", "p"]);
    // Fixed and shrink-wrapped z: no swaps along it; three swap pairs along a 2-long x with a 4.5 cutoff.
    same_as_lmp(GRANULAR, &["-var", "lx", "2", "-var", "cm", "4.5", "-var", "bz", "f"]);
    same_as_lmp(GRANULAR, &["-var", "lx", "1", "-var", "cm", "2.2", "-var", "bz", "m"]);
    let none = same_as_lmp(NO_PAIR, &[]);
    assert!(none.iter().any(|l| l == "WARNING: Communication cutoff is 0.0. No ghost atoms will be generated. Atoms may get lost."), "{none:?}");
    assert_eq!(nghost(&none)[0], "Nghost:        91.0000 ave          91 max          91 min");
    let empty = same_as_lmp(EMPTY, &[]);
    assert!(!empty.iter().any(|l| l.starts_with("Ave neighs/atom")), "{empty:?}");
    // `timer off`: no loop time, no table; `loop`: no table; `normal sync`: the Sync row; `loop nosync`.
    for t in ["off", "loop", "normal sync", "loop nosync"] {
        let lines = same_as_lmp(TIMED, &["-var", "t", t]);
        assert_eq!(lines.iter().any(|l| l.starts_with("Loop time")), t != "off", "{t}: {lines:?}");
        assert_eq!(lines.iter().any(|l| l.starts_with("Sync    |")), t == "normal sync", "{t}: {lines:?}");
    }
    // `timer timeout`: LAMMPS's time specs and their echo (0 skips every run, a day wraps in {:%H:%M:%S}, text
    // it cannot read is off).
    for t in ["timeout 0", "timeout 1:30 every 5", "timeout 2:00:05", "timeout abc", "timeout 90000"] {
        same_as_lmp(TIMED, &["-var", "t", t]);
    }
    let big = same_as_lmp(LATTICE_100K, &[]);
    assert!(big.iter().any(|l| l == "Nlocal:        100000.0 ave      100000 max      100000 min"), "{big:?}");
}

/// A run stopped by `timer timeout` (1 s, the clock read every 50 steps) ends early with LAMMPS's warning and a
/// summary of the steps done; the next run is skipped and the deck goes on (lmp on the same deck, by hand: the
/// same lines, another step count).
#[test]
fn timeout_stops_the_run_and_skips_the_next() {
    let deck = "units lj\natom_style sphere\nboundary p p f\nlattice sc 1.0\nregion b block 0 30 0 30 0 30\ncreate_box 1 b\n\
                create_atoms 1 box\nfix 1 all nve/sphere\nthermo 100\ntimer timeout 1 every 50\nrun 100000000\nprint after\nrun 10\nprint done\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), deck).unwrap();
    let t0 = std::time::Instant::now();
    let o = run_in(sablier(), dir.path(), "deck.in", &[]);
    let out = text(&o);
    assert!(o.status.success(), "{out}");
    assert!(t0.elapsed().as_secs_f64() < 60.0, "the run was not stopped");
    assert!(out.contains("WARNING: Wall time limit reached"), "{out}");
    let loops: Vec<&str> = out.lines().filter(|l| l.starts_with("Loop time of")).collect();
    assert_eq!(loops.len(), 1, "the second run is skipped: {loops:?}");
    let steps: i64 = loops[0].split_whitespace().nth(8).unwrap().parse().unwrap();
    assert!(steps > 0 && steps < 100_000_000 && steps % 50 == 0, "stopped at a clock look: {steps}");
    assert!(out.contains("\nafter\n") && out.contains("\ndone\n"), "{out}");
}
