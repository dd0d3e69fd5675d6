//! `replicate` against lmp: the periodic box of `reference/configs/box_mono.data` (394 atoms, image flags set by
//! the fill) copied 2 x 2 x 1 by `tests/decks/box.in -var rep 2`. The first snapshot (ids, types, positions after
//! unmapping and re-wrapping, velocities, spins) must be byte-identical to lmp's, and so must every dump of the
//! 200 tap steps that follow (the force sums follow lmp's neighbor order, periodic images included). Then the
//! commands LAMMPS refuses.

mod common;

fn rows(text: &str) -> Vec<Vec<f64>> {
    let body = text.split("ITEM: ATOMS").nth(1).expect("ATOMS section");
    body.lines().skip(1).map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect()).collect()
}

#[test]
fn replicated_box_matches_lmp() {
    if !common::lmp_available() {
        return;
    }
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let data = root.join("reference/configs/box_mono.data");
    let deck = root.join("tests/decks/box.in");
    for (name, prog) in [("sab", common::sablier()), ("lmp", common::lmp())] {
        let out = dir.path().join(name);
        let args = ["-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "rep", "2", "-var", "tapSteps", "200", "-var", "relaxSteps", "0"];
        let o = common::run_in(prog, dir.path(), deck.to_str().unwrap(), &args);
        assert!(o.status.success(), "{name}: {}", common::text(&o));
        assert!(common::text(&o).contains("  1576 atoms\n"), "{name} did not report 4 x 394 atoms");
    }
    let read = |who: &str, step: i64| std::fs::read_to_string(dir.path().join(who).join(format!("dump.{step}.txt"))).unwrap();
    assert_eq!(read("sab", 0), read("lmp", 0), "replicated state at step 0");
    let (a, b) = (rows(&read("sab", 200)), rows(&read("lmp", 200)));
    assert_eq!((a.len(), b.len()), (1576, 1576));
    // Every dump both programs wrote, byte for byte (the deck dumps every 100 steps: 0, 100, 200).
    let mut dumps: Vec<String> = std::fs::read_dir(dir.path().join("lmp")).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).filter(|n| n.starts_with("dump.")).collect();
    dumps.sort();
    assert_eq!(dumps.len(), 3, "{dumps:?}");
    for name in &dumps {
        let (p, q) = (dir.path().join("sab").join(name), dir.path().join("lmp").join(name));
        assert!(std::fs::read(&p).unwrap() == std::fs::read(&q).unwrap(), "{name}: sablier's dump differs from lmp's");
    }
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
