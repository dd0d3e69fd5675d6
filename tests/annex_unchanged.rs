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

/// LAMMPS's own output formats on a scene where the two programs compute the same bits for 2,000 steps (the
/// rough cylinder has no periodic axis): the thermo rows (`%8d`/`%12.8g`, `thermo_style one`) are byte-identical,
/// and so are the thesis' unsorted `rpack*` dumps (default `%g` formats) as sets of lines. Their row order differs
/// once LAMMPS has spatially sorted its atoms (`atom_modify sort`, every 1000 steps by default), which sablier
/// does not do yet: the first snapshot, written before any sort, is byte-identical as a whole.
#[test]
fn thermo_rows_and_default_dump_format_match_lmp() {
    if !common::lmp_available() {
        return;
    }
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let mut screens = Vec::new();
    for (name, prog) in [("sab", common::sablier()), ("lmp", common::lmp())] {
        let out = dir.path().join(name);
        let data = root.join("reference/configs/rough_cyl.data");
        let deck = root.join("tests/decks/rough_cyl.in");
        let o = common::run_in(
            prog,
            dir.path(),
            deck.to_str().unwrap(),
            &["-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "tapSteps", "1000", "-var", "relaxSteps", "1000", "-var", "thermoEvery", "250", "-var", "dumpEvery", "100000"],
        );
        assert!(o.status.success(), "{name}: {}", common::text(&o));
        let rows: Vec<String> = String::from_utf8_lossy(&o.stdout)
            .lines()
            .filter(|l| l.split_whitespace().next().is_some_and(|w| w.parse::<i64>().is_ok()) && l.split_whitespace().count() == 7)
            .map(str::to_string)
            .collect();
        screens.push(rows);
    }
    assert_eq!(screens[0].len(), 10, "thermo rows at 0, 250, ..., 1000 and 1000, ..., 2000: {:?}", screens[0]);
    assert_eq!(screens[0], screens[1], "thermo rows");
    let rpack = |who: &str, step: i64| {
        std::fs::read_to_string(dir.path().join(who).join(format!("kick_periodic_cylinder_A0.1_T0.81/rpack{step}."))).unwrap()
    };
    assert_eq!(rpack("sab", 0), rpack("lmp", 0), "rpack0. byte for byte");
    let sorted = |t: String| {
        let mut v: Vec<String> = t.lines().map(str::to_string).collect();
        v.sort();
        v
    };
    assert_eq!(sorted(rpack("sab", 1999)), sorted(rpack("lmp", 1999)), "rpack1999. as a set of lines");
}
