//! `fix wall/gran/region hooke/history` with friction, on many grains at once, against real `lmp`: the small
//! smooth cylinder made rough (`common::rough_wall_deck`: friction 0.5 on the side wall, grains sent out and
//! around the axis). The thesis' smooth cylinder never exercises the wall's shear history (its wall is
//! frictionless, so the history is reset at every step); the wall probes of move_walls_lmp.rs do, on one or two
//! grains. Here ~160 grains slide on the wall for 1,200 steps (a tap and a relaxation of 600 steps, dumps every
//! 100 steps at %.17g sorted by id): every dump must be lmp's, byte for byte (measured: identical), and the scene
//! must depend on the friction (the same run with the wall frictionless gives other dumps), so the comparison
//! cannot pass on a wall whose history is never read.

mod common;

fn run(prog: std::process::Command, dir: &std::path::Path, deck: &std::path::Path) -> std::path::PathBuf {
    let data = common::root().join("reference/configs/smooth_cyl.data");
    let out = dir.join("o");
    let o = common::run_in(
        prog,
        dir,
        deck.to_str().unwrap(),
        &["-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "tapSteps", "600", "-var", "relaxSteps", "600", "-var", "dumpEvery", "100"],
    );
    assert!(o.status.success(), "{}", common::text(&o));
    out
}

fn dumps(out: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = common::files_below(out)
        .into_iter()
        .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("dump.")))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect();
    v.sort();
    v
}

#[test]
fn grains_sliding_on_a_rough_cylinder_wall_match_lmp_bit_for_bit() {
    let sab = tempfile::tempdir().unwrap();
    let deck = common::rough_wall_deck(sab.path(), "0.5");
    let ours = dumps(&run(common::sablier(), sab.path(), &deck));
    assert_eq!(ours.len(), 13, "dumps at 0, 100, ..., 1200");
    // The friction must matter: without it the same scene ends elsewhere.
    let smooth = tempfile::tempdir().unwrap();
    let deck0 = common::rough_wall_deck(smooth.path(), "0");
    let frictionless = dumps(&run(common::sablier(), smooth.path(), &deck0));
    assert!(ours.last() != frictionless.last(), "the wall friction changed nothing: the scene does not test the wall history");
    if common::lmp_available() {
        let lmp = tempfile::tempdir().unwrap();
        let deck = common::rough_wall_deck(lmp.path(), "0.5");
        let theirs = dumps(&run(common::lmp(), lmp.path(), &deck));
        assert_eq!(ours.len(), theirs.len());
        for ((name, a), (_, b)) in ours.iter().zip(&theirs) {
            assert!(a == b, "{name} differs from lmp's");
        }
    }
}
