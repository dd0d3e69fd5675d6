//! `replicate` against lmp: the periodic box of `reference/configs/box_mono.data` (394 atoms, image flags set by
//! the fill) copied 2 x 2 x 1 by `tests/decks/box.in -var rep 2`. The first snapshot (ids, types, positions after
//! unmapping and re-wrapping, velocities, spins) must be byte-identical to lmp's, and so must every dump of the
//! 200 tap steps that follow (the force sums follow lmp's neighbor order, periodic images included). Then the
//! commands LAMMPS refuses.

mod common;

use common::differential::{self, Tolerance};

#[test]
fn replicated_box_matches_lmp() {
    let root = common::root();
    let deck = std::fs::read_to_string(root.join("tests/decks/box.in")).unwrap();
    let data = root.join("reference/configs/box_mono.data");
    let args = ["-var", "data", data.to_str().unwrap(), "-var", "out", "out", "-var", "rep", "2", "-var", "tapSteps", "200", "-var", "relaxSteps", "0"];
    let runs = differential::run_both(&[], &deck, &args);
    assert!(common::text(&runs.sablier_output).contains("  1576 atoms\n"), "sablier did not report 4 x 394 atoms");
    if let Some((_, o)) = &runs.lmp {
        assert!(common::text(o).contains("  1576 atoms\n"), "lmp did not report 4 x 394 atoms");
    }
    // Every dump (the deck dumps every 100 steps: 0, 100, 200), byte for byte.
    for step in [0, 100, 200] {
        let snaps = runs.agree(&format!("out/dump.{step}.txt"), Tolerance::Bytes);
        assert_eq!(snaps.len(), 1);
        assert_eq!(snaps[0].natoms(), 1576, "step {step}");
    }
    let written = common::files_below(&runs.sablier.path().join("out")).into_iter().filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("dump."))).count();
    assert_eq!(written, 3, "dumps at 0, 100 and 200 only");
}

#[test]
fn replicate_errors_are_located() {
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let data = root.join("reference/configs/box_mono.data");
    let cases = [
        ("replicate 2 2 1\n", "Replicate command before simulation box is defined", 1),
        ("boundary p p m\nread_data DATA\nreplicate 2 0 1\n", "Illegal replicate command", 3),
        ("boundary p p m\nread_data DATA\nfix m all move linear 0 0 0\nreplicate 2 2 1\n", "Cannot replicate with fixes that store atom quantities", 4),
    ];
    for (k, (body, msg, line)) in cases.iter().enumerate() {
        let deck = dir.path().join(format!("bad{k}.in"));
        let text = format!("units si\natom_style sphere\n{}", body.replace("DATA", data.to_str().unwrap()));
        std::fs::write(&deck, text).unwrap();
        let o = common::run_in(common::sablier(), dir.path(), deck.to_str().unwrap(), &[]);
        let t = common::text(&o);
        assert_eq!(o.status.code(), Some(1), "{body}: {t}");
        assert!(t.contains(msg), "{body}: expected {msg:?} in {t}");
        assert!(t.contains(&format!("bad{k}.in:{}:", line + 2)), "{body}: expected the location line {} in {t}", line + 2);
    }
}
