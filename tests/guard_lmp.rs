//! The runtime stability guard against LAMMPS on a deck that blows up: the periodic-box differential deck
//! (`tests/decks/box.in`, 394 atoms, the thesis coefficients) with dt = 1e-2 instead of 1e-4. `sablier check`
//! predicts it: t_col = 4.97e-3 is half a step and the grain-grain normal mode's stable limit is dt = 3.1e-3
//! (margin 0.31). Both codes compute the same first steps (bit for bit);
//! LAMMPS then carries on writing garbage until its next thermo step, where it stops with "Lost atoms"
//! (atoms that moved more than a box length in one step), while sablier stops at step 3, when an atom moves 26 radii
//! in one step, with the diagnosis.

mod common;

use sablier::formats::dump_text::DumpReader;

fn deck_args(out: &std::path::Path) -> Vec<String> {
    let data = common::root().join("reference/configs/box_mono.data");
    [
        "-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "tapSteps", "300", "-var", "relaxSteps", "0",
        "-var", "dumpEvery", "1",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

#[test]
fn dt_1e_2_stops_within_a_few_steps_with_a_located_diagnosis() {
    let dir = tempfile::tempdir().unwrap();
    let deck = common::root().join("tests/decks/box.in");
    let ours = dir.path().join("ours");
    let mut args = deck_args(&ours);
    args.extend(["--override".to_string(), "delT=1e-2".to_string()]);
    let argv: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    let out = common::run_in(common::sablier(), dir.path(), deck.to_str().unwrap(), &argv);
    let text = common::text(&out);
    eprintln!("{}", text);
    assert_eq!(out.status.code(), Some(1), "the unstable run must fail");
    assert!(!text.contains("panicked"));
    // The diagnosis: where in the deck (the first `run`, the tap), when, who, and the last healthy step.
    let run_line = std::fs::read_to_string(&deck).unwrap().lines().position(|l| l.trim_start().starts_with("run") && l.contains("${tWig}")).unwrap() + 1;
    assert!(text.contains("ERROR: Simulation unstable: runaway kinetic energy at step 3"), "{}", text);
    assert!(text.contains(&format!("box.in:{run_line}:5")), "located at the tap run (line {run_line}): {}", text);
    assert!(text.contains("last healthy step: 2"), "{}", text);
    assert!(text.contains("deepest contact: atoms"), "{}", text);
    // Outputs written so far are complete: steps 0 to 2 dumped with every atom, nothing of the unstable step.
    for step in [0, 1, 2] {
        let snaps: Vec<_> = DumpReader::open(ours.join(format!("dump.{}.txt", step))).unwrap().map(|s| s.unwrap()).collect();
        assert_eq!(snaps.len(), 1);
        assert_eq!(snaps[0].column("x").unwrap().len(), 394);
        assert!(snaps[0].column("vx").unwrap().iter().all(|v| v.is_finite()));
    }
    assert!(!ours.join("dump.3.txt").exists(), "the unstable step must not be dumped");

    if !common::lmp_available() {
        return;
    }
    // The same deck in lmp (which cannot --override an equal-style variable: the one line is edited).
    let text_deck = std::fs::read_to_string(&deck).unwrap().replace("variable     delT equal 1e-4", "variable     delT equal 1e-2");
    assert!(text_deck.contains("delT equal 1e-2"));
    std::fs::write(dir.path().join("box_dt.in"), text_deck).unwrap();
    let theirs = dir.path().join("theirs");
    let args = deck_args(&theirs);
    let argv: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    let out = common::run_in(common::lmp(), dir.path(), "box_dt.in", &argv);
    let ltext = common::text(&out);
    assert_eq!(out.status.code(), Some(1), "lmp: {}", ltext);
    assert!(ltext.contains("ERROR: Lost atoms"), "{}", ltext);
    // Before the blow-up the two codes agree bit for bit: every step sablier dumped (0 to 2), rebuilds included
    // (atoms move more than half the skin per step; the rebuilt rows follow lmp's bin order, so the force sums
    // keep its order).
    for step in [0, 1, 2] {
        let read = |d: &std::path::Path| std::fs::read(d.join(format!("dump.{}.txt", step))).unwrap();
        assert!(read(&ours) == read(&theirs), "step {step}: sablier's dump differs from lmp's");
    }
    // LAMMPS notices only at its next thermo output (the run's last step, 300): it wrote every step until then.
    let written = (0..=300).filter(|s| theirs.join(format!("dump.{}.txt", s)).exists()).count();
    eprintln!("lmp wrote {} dumps before stopping", written);
    assert!(written > 250, "lmp stopped early ({} dumps): the comparison in the header is out of date", written);
}
