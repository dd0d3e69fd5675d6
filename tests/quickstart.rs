//! The README's quick start, as a user types it (issue 24: `reference/figures/quickstart_summary.csv` had gone
//! stale while the engine changed under it): Annex 1 for one tap cycle (`--override nCyc=1`, 81,000 steps of
//! the 10,625-atom box, ~40 s), then `analyze` of its two dumps. The summary must be the reference's to the
//! digits written, so the figure the README shows is the one the quick start gives.

mod common;

#[test]
#[ignore = "long (a tap cycle or more): `cargo test --release -- --include-ignored`, as .ci/run"]
fn the_quick_start_gives_the_reference_summary() {
    let root = common::root();
    let t = tempfile::tempdir().unwrap();
    for f in ["annex1.in", "configuration.box"] {
        std::fs::copy(root.join("inputs").join(f), t.path().join(f)).unwrap();
    }
    let o = common::sablier().current_dir(t.path()).args(["-in", "annex1.in", "--override", "nCyc=1", "--no-progress", "-log", "none"]).output().unwrap();
    assert!(o.status.success(), "{}", common::text(&o));
    let dumps: Vec<String> = ["rpack0.dmp", "rpack81000.dmp"].iter().map(|d| format!("kick_periodic_mono_T0.81/{d}")).collect();
    let o = common::sablier().current_dir(t.path()).args(["analyze", &dumps[0], &dumps[1], "--out", "analysis"]).output().unwrap();
    assert!(o.status.success(), "{}", common::text(&o));
    let got = std::fs::read_to_string(t.path().join("analysis/summary.csv")).unwrap();
    let want = std::fs::read_to_string(root.join("reference/figures/quickstart_summary.csv")).unwrap();
    assert_eq!(got, want, "the quick start no longer gives reference/figures/quickstart_summary.csv: regenerate it (and quickstart_phi_z.png) with the README's commands");
}
