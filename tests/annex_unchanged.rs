//! The repaired Annex 1 deck, unchanged, on a shipped configuration: it runs one cycle with `--override nCyc=1`,
//! writes the files `lmp` writes (the thesis' dumps and its kinetic-energy print file) and warns about the 1-2
//! pair that `pair_coeff 2 *` leaves unset. The physics of that unset pair is not compared with `lmp` here:
//! LAMMPS 29Sep2021 reads uninitialised memory for it (docs/lammps-semantics.md, "Mixing of unset pairs"); the
//! differential decks of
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
/// and so are the thesis' unsorted `rpack*` dumps (default `%g` formats), row order included: sablier keeps its
/// atoms in LAMMPS's storage order, which LAMMPS changes by its spatial sort (`atom_modify sort`, at setup and then
/// every 1000 steps), so the snapshot at step 1999 checks two sorts as well as the numbers.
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
        // Thermo rows, and the neighbor-list statistics LAMMPS prints after each run (list size, builds).
        let stats = ["Total # of neighbors", "Ave neighs/atom", "Neighbor list builds", "Dangerous builds", "Nlocal:", "Nghost:", "Neighs:", "Histogram:"];
        let rows: Vec<String> = String::from_utf8_lossy(&o.stdout)
            .lines()
            .filter(|l| common::is_thermo_row(l) || stats.iter().any(|s| l.starts_with(s)))
            .map(str::to_string)
            .collect();
        screens.push(rows);
    }
    assert_eq!(screens[0].len(), 30, "thermo rows at 0, 250, ..., 1000 and 1000, ..., 2000 and 2 x 10 lines of atom and list statistics: {:?}", screens[0]);
    assert_eq!(screens[0], screens[1], "thermo rows and neighbor-list statistics");
    let rpack = |who: &str, step: i64| {
        std::fs::read_to_string(dir.path().join(who).join(format!("kick_periodic_cylinder_A0.1_T0.81/rpack{step}."))).unwrap()
    };
    assert_eq!(rpack("sab", 0), rpack("lmp", 0), "rpack0. byte for byte");
    assert_eq!(rpack("sab", 1999), rpack("lmp", 1999), "rpack1999. byte for byte, row order included");
}

/// `atom_modify sort N binsize` (period, bin size) decides the storage order and so the row order of unsorted
/// dumps: LAMMPS's default (every 1000 steps, bins of half the neighbor cutoff), no sorting at all, and an odd
/// period with a user bin size must each give the same rpack rows, in the same order, as lmp. Without sorting
/// the rows stay in data-file order; with bins of 0.45 they follow other bins than the data file's (lmp wrote it
/// after its own default sort), so the last two must differ or the test would be vacuous.
#[test]
fn atom_modify_sort_orders_rows_as_lmp() {
    if !common::lmp_available() {
        return;
    }
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let data = root.join("reference/configs/rough_cyl.data");
    let deck = root.join("tests/decks/rough_cyl.in");
    let mut last = Vec::new();
    for (k, (every, bin)) in [("1000", "0.0"), ("0", "0.0"), ("137", "0.45")].into_iter().enumerate() {
        let mut texts = Vec::new();
        for (name, prog) in [("sab", common::sablier()), ("lmp", common::lmp())] {
            let out = dir.path().join(format!("{name}{k}"));
            let o = common::run_in(
                prog,
                dir.path(),
                deck.to_str().unwrap(),
                &[
                    "-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "tapSteps", "600", "-var",
                    "relaxSteps", "600", "-var", "dumpEvery", "100000", "-var", "sortEvery", every, "-var", "sortBin", bin,
                ],
            );
            assert!(o.status.success(), "{name} sort {every} {bin}: {}", common::text(&o));
            let rpack = out.join("kick_periodic_cylinder_A0.1_T0.81/rpack1199.");
            texts.push(std::fs::read_to_string(&rpack).unwrap());
        }
        assert_eq!(texts[0], texts[1], "rpack1199. with atom_modify sort {every} {bin}: sablier vs lmp");
        last.push(texts.pop().unwrap());
    }
    assert!(last[1] != last[2], "the sort settings did not change the row order: the test is vacuous");
}
