//! Determinism: the same deck gives the same bits on every run, and (sablier's promise, README) for
//! every `--threads` count: the threaded force loop computes each pair in its own slot and sums per atom
//! in the serial order, so 1 and 2 threads must agree byte for byte, run after run.
//! Byte-equal %.17g dumps of a chaotic packing are a sharp check: one reordered sum grows to 1e-12 per
//! atom within 2000 steps (docs/lammps-semantics.md, "Chaos sets the comparison horizon"), far above the last
//! printed digit.

mod common;

use common::{root, sablier, text};

fn run(dir: &std::path::Path, out: &str, threads: &str) -> Vec<u8> {
    let deck = root().join("tests/decks/box.in");
    let data = root().join("reference/configs/box_poly.data");
    let o = sablier()
        .current_dir(dir)
        // The parallel passes whatever the machine's load (else the pool may run a loaded machine's steps serially).
        .env("SABLIER_POOL", "parallel")
        .args(["-in", deck.to_str().unwrap(), "-log", "none", "-echo", "none", "--threads", threads])
        .args(["-var", "data", data.to_str().unwrap(), "-var", "out", out, "-var", "tapSteps", "1000", "-var", "relaxSteps", "1000", "-var", "dumpEvery", "2000"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    std::fs::read(dir.join(out).join("dump.2000.txt")).unwrap()
}

#[test]
fn same_bits_on_every_run_and_for_every_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let one_a = run(dir, "t1a", "1");
    let one_b = run(dir, "t1b", "1");
    let two_a = run(dir, "t2a", "2");
    let two_b = run(dir, "t2b", "2");
    assert!(one_a == one_b, "two runs with --threads 1 differ");
    assert!(two_a == two_b, "two runs with --threads 2 differ");
    assert!(one_a == two_a, "--threads 1 and --threads 2 differ");
    // The final snapshot is a moved packing (not the data file's state), so equality means something.
    let d0 = std::fs::read(dir.join("t1a/dump.0.txt")).unwrap();
    assert!(d0 != one_a);
}
