//! The repaired Annex 1 deck, unchanged, on a shipped configuration: it runs one cycle with `--override nCyc=1`,
//! writes the files `lmp` writes (the thesis' dumps and its kinetic-energy print file) and warns about the 1-2
//! pair that `pair_coeff 2 *` leaves unset. The physics of that unset pair is not compared with `lmp` here:
//! LAMMPS 29Sep2021 reads uninitialised memory for it (lammps-subset.md, Finding 2); the differential decks of
//! `tests/decks/` write it out and are compared in `annex_lmp.rs`.

mod common;

#[test]
fn annex1_runs_unchanged_for_one_cycle_and_warns_about_the_mixed_pair() {
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(root.join("inputs/annex1.in"), dir.path().join("annex1.in")).unwrap();
    // The 394-atom test box stands in for the full-size configuration.box (same scene, same types).
    std::fs::copy(root.join("reference/configs/box_mono.data"), dir.path().join("configuration.box")).unwrap();
    let o = common::sablier()
        .current_dir(dir.path())
        .args(["-in", "annex1.in", "--override", "nCyc=1", "--no-progress"])
        .output()
        .unwrap();
    let out = common::text(&o);
    assert!(o.status.success(), "{out}");
    let warning = out.lines().find(|l| l.starts_with("WARNING: pair 1-2")).unwrap_or_else(|| panic!("no 1-2 warning:\n{out}"));
    assert!(warning.contains("annex1.in:67") && warning.contains("annex1.in:69"), "warning names the lines: {warning}");
    assert!(warning.contains("eta_n=16.0054069926385"), "geometric mean of 5.717 and 44.809: {warning}");
    assert_eq!(out.matches("WARNING: pair 1-2").count(), 1, "warned once, not once per run");
    // tCyc = 10 T / dt = 81000 steps: dumps at 0 and 81000, as lmp writes them.
    let dumps = dir.path().join("kick_periodic_mono_T0.81");
    for step in [0, 81000] {
        let text = std::fs::read_to_string(dumps.join(format!("rpack{step}.dmp"))).unwrap();
        assert!(text.starts_with(&format!("ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n394\n")), "rpack{step}.dmp header");
        assert_eq!(text.lines().count(), 9 + 394);
    }
    // fix print every 1000 steps over 81,001 steps, appended: steps 0..81000, 82 lines... one per multiple of
    // 1000 reached in each run (the print at a run's setup step is not repeated by the next run).
    let kine = std::fs::read_to_string(dir.path().join("kine_periodic_mono.txt")).unwrap();
    let times: Vec<f64> = kine.lines().filter(|l| !l.starts_with('#')).map(|l| l.split_whitespace().next().unwrap().parse().unwrap()).collect();
    assert_eq!(times.first(), Some(&0.0));
    assert!((times.last().unwrap() - 8.1).abs() < 1e-12, "last print at t = 8.1: {:?}", times.last());
    assert!(times.windows(2).all(|w| (w[1] - w[0] - 0.1).abs() < 1e-9), "one print per 1000 steps");
    assert!(std::fs::read_to_string(dir.path().join("log.lammps")).unwrap().contains("WARNING: pair 1-2"));
}
