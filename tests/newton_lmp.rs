//! `newton on`, LAMMPS's default, against lmp byte for byte. With it LAMMPS lists each pair once in the row its
//! half/size/bin/newton list gives (an in-box pair in the row of the atom in the earlier bin, so not always the
//! lower index; one side of a pair through a periodic image) and adds the ghost atoms' forces to their owners
//! after the pair pass (reverse communication, swap by swap). Both decide the order of every force sum, so the
//! bits: sablier used to compute every deck as with `newton off` (a warning said so for periodic boxes; the
//! smooth cylinder below, with no periodic side, parted from lmp silently by step 1,000).

mod common;

use std::path::Path;

use common::*;

/// Every file `prog` wrote below `dir`, by path relative to it, with its bytes.
fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    files_below(dir).into_iter().map(|p| (p.strip_prefix(dir).unwrap().display().to_string(), std::fs::read(&p).unwrap())).collect()
}

/// The thermo rows and the list statistics of a run's screen output.
fn screen_rows(o: &std::process::Output) -> Vec<String> {
    let mut rows = Vec::new();
    let mut on = false;
    for l in String::from_utf8_lossy(&o.stdout).lines() {
        if l.trim_start().starts_with("Step") {
            on = true;
        } else if l.starts_with("Loop time") {
            on = false;
        } else if on || l.starts_with("Total # of neighbors") || l.starts_with("Neighbor list builds") {
            rows.push(l.to_string());
        }
    }
    rows
}

/// Runs `deck` (a file in `dir`, or a path) by `prog` in `dir/name` with `args`; returns its screen rows and files.
fn run(prog: std::process::Command, dir: &Path, name: &str, deck: &str, args: &[&str]) -> (Vec<String>, Vec<(String, Vec<u8>)>) {
    let here = dir.join(name);
    std::fs::create_dir_all(&here).unwrap();
    let out = here.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let mut all = vec!["-var", "out", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let o = run_in(prog, &here, deck, &all);
    assert!(o.status.success(), "{name}: {}", text(&o));
    (screen_rows(&o), outputs(&out))
}

/// `deck` with its `newton` line taken out (LAMMPS's default, newton on, then applies), written into `dir`.
fn without_newton(deck: &Path, dir: &Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(deck).unwrap();
    let on: String = text.lines().filter(|l| !l.trim_start().starts_with("newton")).map(|l| format!("{l}\n")).collect();
    assert!(on.len() < text.len(), "{} had a newton line to take out", deck.display());
    let out = dir.join(deck.file_name().unwrap());
    std::fs::write(&out, on).unwrap();
    out
}

fn assert_same(what: &str, lmp: &(Vec<String>, Vec<(String, Vec<u8>)>), sab: &(Vec<String>, Vec<(String, Vec<u8>)>)) {
    assert_eq!(sab.0, lmp.0, "{what}: thermo rows or list statistics");
    let names = |v: &Vec<(String, Vec<u8>)>| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&sab.1), names(&lmp.1), "{what}: files written");
    for ((name, a), (_, b)) in sab.1.iter().zip(&lmp.1) {
        assert!(a == b, "{what}: {name} differs from lmp's");
    }
}

/// 125 spheres of two sizes and two pair models in a box periodic on all sides, thrown about (velocity create 60)
/// so that pairs cross faces, edges and corners (ghosts of ghosts): 3,000 steps, 30 re-neighborings, a sort every
/// 100 steps; every 10th step's positions, velocities, spins and forces at %.17g, and ke and press, are lmp's.
/// Without a `newton` command (the default) and with `newton on`; lmp's own `newton off` run differs, so the
/// comparison sees the setting.
#[test]
fn periodic_packing_with_newton_on_is_lmps_bytes() {
    if !lmp_available() {
        return;
    }
    let deck = |newton: &str| {
        format!(
            "units lj\natom_style sphere\natom_modify map array\nboundary p p p\n{newton}comm_modify vel yes\n\
             region box block 0 5 0 5 0 5 units box\ncreate_box 2 box\nlattice sc 1.0\ncreate_atoms 1 box\n\
             set type 1 type/fraction 2 0.4 1234\nset type 1 diameter 0.95\nset type 2 diameter 0.8\npair_style granular\n\
             pair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
             pair_coeff 1 2 hooke 1e5 3 tangential linear_history 3e4 0.5 0.6\nfix 1 all nve/sphere\ntimestep 1e-4\n\
             velocity all create 60 777\nneighbor 0.3 bin\nneigh_modify delay 0\natom_modify sort 100 0.0\n\
             dump d all custom 10 ${{out}}/dump.out id type x y z vx vy vz omegax omegay omegaz fx fy fz\n\
             dump_modify d format float %.17g sort id\nthermo_style custom step ke press\nthermo_modify format float %.17g\n\
             thermo 100\nrun 3000\n"
        )
    };
    let dir = tempfile::tempdir().unwrap();
    let mut lmp_on = None;
    for (k, newton) in ["", "newton on\n"].iter().enumerate() {
        std::fs::write(dir.path().join(format!("deck{k}.in")), deck(newton)).unwrap();
        let name = format!("../deck{k}.in");
        let l = run(lmp(), dir.path(), &format!("lmp{k}"), &name, &[]);
        let s = run(sablier(), dir.path(), &format!("sab{k}"), &name, &[]);
        assert!(l.0.iter().any(|r| r.starts_with("Neighbor list builds = 30")), "{:?}", l.0);
        assert_same(if newton.is_empty() { "default newton" } else { "newton on" }, &l, &s);
        lmp_on = Some(l);
    }
    std::fs::write(dir.path().join("off.in"), deck("newton off\n")).unwrap();
    let off = run(lmp(), dir.path(), "lmp_off", "../off.in", &[]);
    assert!(off.1 != lmp_on.unwrap().1, "newton off and on gave lmp the same dumps: the test would not see the setting");
}

/// The thesis' periodic box (Annex 1, `inputs/configuration.box`, 10,625 atoms) with its `newton off` line taken out:
/// 1,500 tap steps and 1,500 of relaxation, every file (dumps at %.17g every 500 steps, the deck's rpack dumps and
/// kinetic-energy file) and the thermo rows are lmp's, on one thread and on two.
#[test]
fn thesis_box_without_newton_off_is_lmps_bytes() {
    if !lmp_available() {
        return;
    }
    let root = root();
    let dir = tempfile::tempdir().unwrap();
    let deck = without_newton(&root.join("tests/decks/box.in"), dir.path());
    let data = root.join("inputs/configuration.box");
    let args = ["-var", "data", data.to_str().unwrap(), "-var", "tapSteps", "1500", "-var", "relaxSteps", "1500", "-var", "dumpEvery", "500", "-var", "thermoEvery", "250"];
    let deck = deck.to_str().unwrap();
    let l = run(lmp(), dir.path(), "lmp", deck, &args);
    assert!(l.1.len() >= 9, "{:?}", l.1.iter().map(|f| &f.0).collect::<Vec<_>>());
    let s = run(sablier(), dir.path(), "sab", deck, &args);
    assert_same("box, one thread", &l, &s);
    let mut two = vec!["--threads", "2"];
    two.extend_from_slice(&args);
    let s2 = run(sablier(), dir.path(), "sab2", deck, &two);
    assert_same("box, two threads", &l, &s2);
}

/// The full-size smooth cylinder (Annex 2, R = 10, 7,912 atoms; `f f m`, no periodic side) with its `newton off`
/// line taken out: 1,500 tap steps and 1,000 of relaxation. Without periodic images only the rows differ from
/// `newton off` (a pair in the earlier bin's row), and that only once atoms have left the bins of the last sort:
/// sablier's newton-off rows parted from lmp by step 1,000. On one thread and on three (a row's partner may then
/// belong to a lower thread's share: its terms are added after that share's own, as in the serial order).
#[test]
fn smooth_cylinder_without_newton_off_is_lmps_bytes() {
    if !lmp_available() {
        return;
    }
    let root = root();
    let dir = tempfile::tempdir().unwrap();
    let deck = without_newton(&root.join("tests/decks/smooth_cyl.in"), dir.path());
    let data = root.join("inputs/configuration.smooth");
    let args = [
        "-var", "data", data.to_str().unwrap(), "-var", "radsim", "10", "-var", "tapSteps", "1500", "-var", "relaxSteps", "1000", "-var", "dumpEvery", "500",
        "-var", "thermoEvery", "250",
    ];
    let deck = deck.to_str().unwrap();
    let l = run(lmp(), dir.path(), "lmp", deck, &args);
    let s = run(sablier(), dir.path(), "sab", deck, &args);
    assert_same("smooth cylinder", &l, &s);
    // Three threads with their cuts moved at random every few passes: rows listing a partner in a lower share.
    let mut three = vec!["--threads", "3"];
    three.extend_from_slice(&args);
    let mut cmd = sablier();
    cmd.env("SABLIER_REBALANCE", "shuffle");
    let s3 = run(cmd, dir.path(), "sab3", deck, &three);
    assert_same("smooth cylinder, three threads, shuffled cuts", &l, &s3);
}
