//! The force loop's promise: the same bits for any thread count (README, "Command line"). Each scene is run with
//! `--threads 1` (the one-pass serial loop) and `--threads 2` (the two-pass parallel loop) and every file the deck
//! writes (%.17g dumps of x, v, omega every 100 steps, the thesis' rpack dumps, the kinetic-energy print) must be
//! byte-identical. A periodic box and a walled cylinder cover image pairs, walls and the spatial sort (2,500 steps
//! cross two sorts); the full-size box covers the parallel per-atom loops. No lmp needed: the two sablier runs are each other's oracle.

mod common;

use std::path::{Path, PathBuf};

fn same_bits(deck: &str, data: &str, steps: &str, min_files: usize) {
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let mut outs = Vec::new();
    for t in ["1", "2"] {
        let out = dir.path().join(format!("t{t}"));
        let mut cmd = common::sablier();
        cmd.args(["--threads", t]);
        let data = root.join(data);
        let o = common::run_in(
            cmd,
            dir.path(),
            root.join("tests/decks").join(deck).to_str().unwrap(),
            &["-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "tapSteps", steps, "-var", "relaxSteps", steps, "-var", "dumpEvery", "100"],
        );
        assert!(o.status.success(), "--threads {t}: {}", common::text(&o));
        outs.push(out);
    }
    let (a, b) = (common::files_below(&outs[0]), common::files_below(&outs[1]));
    let rel = |v: &[PathBuf], base: &Path| v.iter().map(|p| p.strip_prefix(base).unwrap().to_path_buf()).collect::<Vec<_>>();
    assert_eq!(rel(&a, &outs[0]), rel(&b, &outs[1]), "the two runs wrote different files");
    assert!(a.len() >= min_files, "expected {min_files} files and more, got {}", a.len());
    for (x, y) in a.iter().zip(&b) {
        assert!(std::fs::read(x).unwrap() == std::fs::read(y).unwrap(), "{} differs between 1 and 2 threads", x.display());
    }
}

#[test]
fn periodic_box_is_bit_identical_on_one_and_two_threads() {
    same_bits("box.in", "reference/configs/box_poly.data", "1250", 26);
}

#[test]
fn rough_cylinder_is_bit_identical_on_one_and_two_threads() {
    same_bits("rough_cyl.in", "reference/configs/rough_cyl.data", "1250", 26);
}

/// Full size: above the thresholds of the parallel per-atom loops (nve/sphere, the rebuild check), which the
/// small scenes run serially.
#[test]
fn full_size_box_is_bit_identical_on_one_and_two_threads() {
    same_bits("box.in", "inputs/configuration.box", "200", 5);
}
