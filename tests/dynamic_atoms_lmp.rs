//! Atoms that come and go, against the real `lmp`: `delete_atoms` between runs keeping the contact history, atoms
//! lost through fixed sides under each `thermo_modify lost` policy, and `fix pour`'s insertions (same ids,
//! diameters, positions and velocities at the same steps).
//!
//! Every deck here is run by both programs in its own temporary folder; dumps are written with `%.17g` and sorted
//! by id, so "agree" means byte-identical dump files: the insertion stream (Park-Miller draws, LAMMPS's schedule and
//! overlap test) and the forces on the new atoms are reproduced operation for operation.
//! When `lmp` is not on PATH the tests print a note and pass, unless SABLIER_REQUIRE_LMP is set.

mod common;

use std::path::Path;

/// Runs `deck` (a file under tests/decks/dynamic) with both programs; returns each folder and its screen text.
fn run_both(deck: &str, edit: impl Fn(&str) -> String) -> (tempfile::TempDir, String, tempfile::TempDir, String) {
    let text = edit(&std::fs::read_to_string(common::root().join("tests/decks/dynamic").join(deck)).expect("deck"));
    let l = tempfile::tempdir().expect("tempdir");
    let s = tempfile::tempdir().expect("tempdir");
    std::fs::write(l.path().join("in.deck"), &text).unwrap();
    std::fs::write(s.path().join("in.deck"), &text).unwrap();
    let lo = common::text(&common::run_in(common::lmp(), l.path(), "in.deck", &[]));
    let so = common::text(&common::run_in(common::sablier(), s.path(), "in.deck", &[]));
    (l, lo, s, so)
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

/// The first line where two files differ, for a readable failure.
fn first_difference(a: &str, b: &str) -> Option<(usize, String, String)> {
    let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    (0..la.len().max(lb.len())).find(|&k| la.get(k) != lb.get(k)).map(|k| (k + 1, la.get(k).unwrap_or(&"<end>").to_string(), lb.get(k).unwrap_or(&"<end>").to_string()))
}

fn assert_same_dump(l: &Path, s: &Path, name: &str) {
    let (a, b) = (read(l, name), read(s, name));
    if let Some((line, x, y)) = first_difference(&a, &b) {
        panic!("{name} differs from lmp's at line {line}:\n  lmp:     {x}\n  sablier: {y}");
    }
}

/// Thermo rows of a screen text: lines of numbers only, at least three (these decks print three to five
/// columns), the first an integer step.
fn thermo_rows(text: &str) -> Vec<String> {
    let row = |l: &str| {
        let w: Vec<&str> = l.split_whitespace().collect();
        w.len() >= 3 && w[0].parse::<i64>().is_ok() && w.iter().all(|x| x.parse::<f64>().is_ok())
    };
    text.lines().filter(|l| row(l)).map(|l| l.split_whitespace().collect::<Vec<_>>().join(" ")).collect()
}

/// Three atoms in a row, the outer two in contact with the middle one and sliding past it for 10 steps; the far
/// one is deleted and 10 more steps run. LAMMPS's `fix NEIGH_HISTORY` keeps each atom's tangential history with
/// the atom through the hole-filling move of `delete_atoms`, so the remaining contact goes on with its spring
/// stretched (fy on atom 1 at step 11: -7.70 in lmp; -218.8 or +0.08 when the history is dropped). Guards the one
/// reorder path (`System::reorder`) that moves the contact history with the atoms.
#[test]
fn delete_atoms_between_runs_keeps_contact_history() {
    if !common::lmp_available() {
        return;
    }
    let (l, lo, s, so) = run_both("delete_history.in", |t| t.to_string());
    assert!(lo.contains("Deleted 1 atoms, new total = 2"), "lmp: {lo}");
    assert!(so.contains("Deleted 1 atoms, new total = 2"), "sablier: {so}");
    assert_same_dump(l.path(), s.path(), "dump.del");
    assert_eq!(thermo_rows(&lo).len(), 22, "lmp: {lo}");
    assert_eq!(thermo_rows(&lo), thermo_rows(&so));
}

/// Five atoms falling through the fixed floor of a `p p f` box one after another (and the box empty from step
/// 800), under each `thermo_modify lost` policy, with `compute_modify thermo_temp dynamic/dof` both ways and
/// `extra/dof 2`, `thermo_modify norm yes`. `lmp` counts the atoms at each thermo line (`Thermo::lost_check`),
/// then normalises by that count; the temperature's dof is counted at the setup unless dynamic, so ke is Σ½mv²
/// while the count falls, and temp grows. Rows, the warning (once) and the error agree with lmp's to the printed
/// digit (%20.15g), and the dumps byte for byte.
#[test]
fn lost_atoms_follow_thermo_modify_lost() {
    if !common::lmp_available() {
        return;
    }
    for (lost, dynamic) in [("ignore", "no"), ("ignore", "yes"), ("warn", "no"), ("error", "no")] {
        let (l, lo, s, so) = run_both("lost.in", |t| t.replace("LOST", lost).replace("DYN", dynamic));
        let lr = thermo_rows(&lo);
        assert!(lr.len() >= 2, "lmp printed no rows: {lo}");
        assert_eq!(lr, thermo_rows(&so), "lost {lost} dynamic/dof {dynamic}\nlmp: {lo}\nsablier: {so}");
        assert_same_dump(l.path(), s.path(), "dump.lost");
        let warnings = |t: &str| t.lines().filter(|l| l.contains("Lost atoms:")).map(|l| l.split(" (").next().unwrap_or("").trim().to_string()).collect::<Vec<_>>();
        let expected = match lost {
            "ignore" => vec![],
            "warn" => vec!["WARNING: Lost atoms: original 5 current 4".to_string()],
            _ => vec!["ERROR: Lost atoms: original 5 current 4".to_string()],
        };
        assert_eq!(warnings(&lo), expected, "lmp: {lo}");
        assert_eq!(warnings(&so).first(), expected.first(), "sablier: {so}");
        if lost == "ignore" {
            assert_eq!(lr.last().map(|r| r.split(' ').nth(1)), Some(Some("0")), "the deck no longer loses every atom");
        }
    }
}

/// `fix gravity` chute, spherical and vector forms (`FixGravity::set_acceleration`): the free fall of one atom per
/// form, byte-identical dumps.
#[test]
fn gravity_chute_spherical_vector() {
    if !common::lmp_available() {
        return;
    }
    let (l, _, s, so) = run_both("gravity_forms.in", |t| t.to_string());
    assert!(s.path().join("dump.grav").exists(), "sablier: {so}");
    assert_same_dump(l.path(), s.path(), "dump.grav");
}

/// A `fix pour` deck against lmp: the "Particle insertion" line, every thermo row (atom count included), the
/// warnings about short insertions, and the dumps byte for byte (ids, types, radii, masses, positions,
/// velocities, forces, spins of every atom, sorted by id).
fn pour_agrees(deck: &str, min_atoms: usize) {
    if !common::lmp_available() {
        return;
    }
    let (l, lo, s, so) = run_both(deck, |t| t.to_string());
    let announce = |t: &str| t.lines().filter(|l| l.starts_with("Particle insertion:")).map(str::to_string).collect::<Vec<_>>();
    assert!(!announce(&lo).is_empty(), "lmp: {lo}");
    assert_eq!(announce(&lo), announce(&so), "sablier: {so}");
    let lr = thermo_rows(&lo);
    assert_eq!(lr, thermo_rows(&so), "sablier: {so}");
    let last = lr.last().and_then(|r| r.split(' ').nth(1)).and_then(|n| n.parse::<usize>().ok()).unwrap_or(0);
    assert!(last >= min_atoms, "the deck now pours only {last} atoms");
    let short = |t: &str| t.lines().filter(|l| l.contains("Less insertions than requested")).count();
    assert_eq!(short(&lo), short(&so), "sablier: {so}");
    assert_same_dump(l.path(), s.path(), "dump.pour");
}

/// Block region, diam range, dens range, atoms already in the region, two runs (186 atoms poured by step 5500).
#[test]
fn pour_into_block_matches_lmp() {
    pour_agrees("pour_block.in", 190);
}

/// z-cylinder region, diam poly, moving region, vel, id next, own group, short last insertion.
#[test]
fn pour_into_cylinder_matches_lmp() {
    pour_agrees("pour_cylinder.in", 170);
}

/// examples/pour/in.pour shortened (three insertions of 402, then unfix and chute gravity), granular pair form;
/// and on two threads, which must give the same bits (the pair list and the fixes' per-atom arrays grow while the
/// force loop is split).
#[test]
fn pour_example_matches_lmp() {
    pour_agrees("pour_example.in", 1206);
    if !common::lmp_available() {
        return;
    }
    let (l, _, _, _) = run_both("pour_example.in", |t| t.to_string());
    let two = tempfile::tempdir().expect("tempdir");
    std::fs::copy(l.path().join("in.deck"), two.path().join("in.deck")).unwrap();
    let out = common::run_in(common::sablier(), two.path(), "in.deck", &["--threads", "2"]);
    assert!(out.status.success(), "{}", common::text(&out));
    assert_same_dump(l.path(), two.path(), "dump.pour");
}

/// examples/pour/in.pour itself (gran/hooke/history, fix wall/gran zplane), shortened: byte-identical dumps of
/// all 1206 atoms, as `pour_example_matches_lmp` for its granular form.
#[test]
fn pour_example_classic_styles_matches_lmp() {
    if !common::lmp_available() {
        return;
    }
    pour_agrees("pour_example_classic.in", 1206);
}

/// `delete_atoms ... compress yes` between runs: the survivors are renumbered, and LAMMPS's per-atom partner lists
/// keep the old IDs (`FixNeighHistory::post_neighbor` looks the row owner's list up by the partner's new ID), so
/// some contacts keep their history and some lose it. Both orders of the row, dumps byte-identical.
#[test]
fn delete_atoms_compress_keeps_lammps_partner_ids() {
    if !common::lmp_available() {
        return;
    }
    let reversed = |t: &str| {
        t.replace("single 0 0 0 ", "single A ").replace("single 0.95 0 0 ", "single B ").replace("single 1.9 0 0 ", "single 0.95 0 0 ").replace("single 2.85 0 0 ", "single 0 0 0 ").replace("single A ", "single 2.85 0 0 ").replace("single B ", "single 1.9 0 0 ")
    };
    for edit in [&(|t: &str| t.to_string()) as &dyn Fn(&str) -> String, &reversed] {
        let (l, lo, s, so) = run_both("delete_compress.in", edit);
        assert!(lo.contains("Deleted 1 atoms, new total = 3"), "lmp: {lo}");
        assert!(so.contains("Deleted 1 atoms, new total = 3"), "sablier: {so}");
        assert_same_dump(l.path(), s.path(), "dump.pour");
    }
}

/// Atoms lost one after another through a fixed floor, dumped in storage order (no `sort`): the order lmp's
/// exchange leaves (a lost atom's slot taken by the last atom) and its spatial sorts, byte for byte; the rows and
/// the one `lost warn` warning as lmp's.
#[test]
fn lost_atoms_leave_lammps_storage_order() {
    if !common::lmp_available() {
        return;
    }
    let (l, lo, s, so) = run_both("lost_order.in", |t| t.to_string());
    assert_eq!(thermo_rows(&lo), thermo_rows(&so), "sablier: {so}");
    assert_eq!(lo.matches("WARNING: Lost atoms").count(), 1, "lmp: {lo}");
    assert_eq!(so.matches("WARNING: Lost atoms").count(), 1, "sablier: {so}");
    assert_same_dump(l.path(), s.path(), "dump.pour");
}
