//! The committed fuzz corpora (`fuzz/corpus/<target>/`, built by `scripts/fuzz`) replayed on stable Rust in
//! every `cargo test`, with the fuzz targets' invariants: what libFuzzer once reached keeps working without
//! nightly. A crash found later gets its input added here (as a file in the corpus) before it is fixed.

use std::path::Path;

// The targets' bodies and invariants, shared with `fuzz/fuzz_targets/` (the fuzz crate is not a dependency:
// it builds only under cargo fuzz).
#[path = "../fuzz/src/lib.rs"]
mod targets;

/// The inputs of one target's corpus (at least `min`, so an emptied corpus is noticed).
fn corpus(target: &str, min: usize) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let inputs: Vec<Vec<u8>> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| std::fs::read(e.path()).unwrap()).collect();
    assert!(inputs.len() >= min, "{}: {} inputs", dir.display(), inputs.len());
    inputs
}

#[test]
fn script_corpus() {
    for data in corpus("script", 100) {
        targets::script(&data);
    }
}

#[test]
fn formula_corpus() {
    let evaluated = corpus("formula", 100).iter().filter(|d| targets::formula(d)).count();
    // The corpus must still reach the evaluator, or it guards only the syntax errors.
    assert!(evaluated > 100, "{evaluated} formulas evaluated");
}

#[test]
fn read_data_corpus() {
    let accepted = corpus("read_data", 50).iter().filter(|d| targets::read_data(d)).count();
    assert!(accepted > 0);
}

#[test]
fn dump_reader_corpus() {
    for data in corpus("dump_reader", 50) {
        targets::dump_reader(&data);
    }
}

#[test]
fn restart_corpus() {
    let decoded = corpus("restart", 20).iter().filter(|d| targets::restart(d)).count();
    // At least the seed (a real 3-atom payload) decodes.
    assert!(decoded > 0);
}

#[test]
fn analysis_corpus() {
    let reached = corpus("analysis", 50).iter().filter(|d| targets::analysis(d)).count();
    // Some inputs must get through to the profiles and cells, or the corpus guards only the reader's errors.
    assert!(reached > 20, "{reached} dumps analysed");
}
