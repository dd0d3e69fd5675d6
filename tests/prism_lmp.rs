//! `region prism` and the tilted boxes it makes, against the real `lmp`: a box created from a prism and sheared by
//! `fix deform ... erate ... remap v`, a grain bed poured into a tilted prism wall (`fix wall/gran/region`) around
//! a `side out` prism post, `fix deform` tilt `variable`, and a tilted box written by write_data (read back by lmp
//! and by sablier) and by write_restart (read back by sablier, against lmp's run in one deck).
//!
//! Decks are under tests/decks/prism. Every comparison is byte for byte (dumps at %.17g sorted by id, thermo at
//! %.17g): the prism's inverse edge matrix, face normals (one reciprocal square root each), corners summed edge by
//! edge and the nearest point found triangle by triangle are LAMMPS's IEEE operations in LAMMPS's order, as are the
//! fractional-coordinate round trips of a tilted box, so no tolerance is needed. When `lmp` is not on PATH the
//! tests pass with a note, unless SABLIER_REQUIRE_LMP is set.

mod common;

use common::differential::{assert_snapshots_agree, read_dump, run_both, same_dumps_and_thermo as same};
use common::{lmp, lmp_available, run_in, sablier, text, thermo_rows};

fn deck(name: &str) -> String {
    std::fs::read_to_string(common::root().join("tests/decks/prism").join(name)).expect("deck")
}

/// The thermo row of `step` in a screen text, words joined by one space.
fn row(screen: &str, step: i64) -> Vec<f64> {
    let r = thermo_rows(screen).into_iter().find(|r| r.split(' ').next() == Some(&step.to_string())).unwrap_or_else(|| panic!("no thermo row {step}: {screen}"));
    r.split(' ').map(|w| w.parse().unwrap()).collect()
}

/// 125 grains in the box of `region prism 0 5 0 5 0 5 0.5 0 0` (create_box of a prism, create_atoms on a lattice in
/// the tilted box), sheared at xy erate 0.5 with remap v for 300 steps: every atom at every 50th step and every
/// thermo row (xy included) agree with lmp's.
#[test]
fn prism_box_sheared_with_remap_v() {
    let runs = run_both(&[], &deck("shear.in"), &[]);
    let ours = same(&runs, &["dump.out"], 7);
    assert!(ours.contains("Created triclinic box = (0.0000000 0.0000000 0.0000000) to (5.0000000 5.0000000 5.0000000) with tilt (0.50000000 0.0000000 0.0000000)"), "{ours}");
    assert!(ours.contains("Created 125 atoms"), "{ours}");
    // xy = 0.5 + erate * ly * t = 0.5 + 0.5 * 5 * 0.3; the erate tilt is start + delta * (stop - start), exact here.
    assert_eq!(row(&ours, 300)[7], 1.25);
}

/// 80 grains dropped under gravity into a prism wall tilted along xy, xz and yz (side in: the grains meet its
/// inner faces) around a prism post (side out: the nearest point of its closed faces, on an edge or a corner as
/// often as on a face), 6000 steps until they rest: every atom at every 500th step agrees with lmp's. Then the
/// same with the wall's top open (`open 6`, LAMMPS's face 1 of its zlo zhi ylo yhi xlo xhi numbering), which some
/// grains reach: the dumps still agree, and differ from the closed wall's.
#[test]
fn grains_in_a_prism_wall_around_a_prism_post() {
    let d = deck("wall.in");
    let closed = run_both(&[], &d, &[]);
    let ours = same(&closed, &["dump.out"], 13);
    assert!(ours.contains("80 atoms"), "{ours}");
    let open = d.replacen("units box\nregion post", "units box open 6\nregion post", 1);
    assert_ne!(open, d);
    let runs = run_both(&[], &open, &[]);
    same(&runs, &["dump.out"], 13);
    let read = |r: &common::differential::Runs| std::fs::read(r.sablier.path().join("dump.out")).unwrap();
    assert_ne!(read(&closed), read(&runs), "the open top changed nothing: the test does not see the face numbering");
    // At rest on the wall's floor: the kinetic energy fell from 0.44 to below 0.02.
    assert!(row(&ours, 6000)[2] < 0.02, "{ours}");
}

/// `fix deform ... xy variable v_tilt v_rate xz variable v_ztilt v_zrate remap v` on a prism box with no initial
/// tilt: xy oscillates (0.3 sin(2 pi t / 0.3)) and xz grows linearly, the rates going into the ghosts' and crossing
/// atoms' velocities; every atom at every 50th step and every thermo row agree with lmp's.
#[test]
fn deform_tilt_variable() {
    let runs = run_both(&[], &deck("var.in"), &[]);
    let ours = same(&runs, &["dump.out"], 7);
    // The tilt is its start plus the variable (0 + v_tilt); within 1e-15 of the formula in Rust, whose sin and
    // product may round differently in the last place from the deck's formula evaluator.
    let xy = row(&ours, 50)[3];
    let want = 0.3 * (2.0 * std::f64::consts::PI * 50.0 * 0.001 / 0.3).sin();
    assert!((xy - want).abs() < 1e-15, "xy at step 50: {xy}, want {want}");
}

/// A box tilted in xy, xz and yz, sheared 150 steps with remap v, then written by write_data: sablier's data file
/// is lmp's, byte for byte (the `xy xz yz` line, the atoms wrapped through fractional coordinates, the velocities
/// of atoms wrapped across a face left without the box's rate, since write_data's init computes the rates of a
/// run of no length). Then that file is read back by both programs and sheared 150 steps more: the dumps agree.
#[test]
fn write_data_of_a_tilted_box_read_back_by_lmp_and_sablier() {
    let runs = run_both(&[], &deck("write.in"), &[]);
    let data = runs.same_text("tilted.data");
    assert!(data.contains("\n1.0750000000000002 -0.5499999999999998 0.5250000000000004 xy xz yz\n"), "{data}");
    let reread = run_both(&[("tilted.data", &data)], &deck("read.in"), &[]);
    let ours = same(&reread, &["dump.out"], 4);
    assert!(ours.contains("triclinic box = (0.0000000 0.0000000 0.0000000) to (5.0000000 5.0000000 5.0000000) with tilt (1.0750000 -0.55000000 0.52500000)"), "{ours}");
}

/// Runs each `(name, deck)` in turn in one fresh folder with `program`, each having to succeed; returns the folder.
fn decks_in_turn(program: fn() -> std::process::Command, decks: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (name, deck) in decks {
        std::fs::write(dir.path().join(name), deck).unwrap();
        let o = run_in(program(), dir.path(), name, &[]);
        assert!(o.status.success(), "{name}: {}", text(&o));
    }
    dir
}

/// The tilted box sheared 150 steps (gran/hooke), written by write_restart, read back by sablier's read_restart
/// (the format records the tilt since version 6) and sheared 150 steps more: every atom agrees with lmp's run of
/// both halves in one deck, write_restart included (LAMMPS's own read_restart of this file is no oracle: its
/// continuation already differs from its one-deck run in the forces of step 150). write_restart wraps the atoms
/// without the box's rate, as write_data does (`write_data_of_a_tilted_box_read_back_by_lmp_and_sablier` shows an
/// atom whose velocity would otherwise differ by the xy rate).
#[test]
fn write_restart_of_a_tilted_box_read_back() {
    let (first, second) = (deck("restart_write.in"), deck("restart_read.in"));
    let ours = decks_in_turn(sablier, &[("first.in", &first), ("second.in", &second)]);
    let snaps = read_dump(&ours.path().join("dump.out"));
    assert_eq!(snaps.iter().map(|s| s.step).collect::<Vec<_>>(), [150, 200, 250, 300]);
    if lmp_available() {
        let whole = format!("{first}{}", second.replacen("read_restart tilted.restart\n", "", 1));
        assert_ne!(whole.len(), first.len() + second.len());
        let theirs = decks_in_turn(lmp, &[("whole.in", &whole)]);
        let (a, b) = (ours.path().join("dump.out"), theirs.path().join("dump.out"));
        if std::fs::read(&a).unwrap() != std::fs::read(&b).unwrap() {
            assert_snapshots_agree("dump.out", &snaps, &read_dump(&b), 0.0, "byte-identical dumps expected");
            panic!("dump.out: the numbers agree but the text differs");
        }
    }
}

/// LAMMPS's refusals, located and in its words, checked against lmp's: a `side out` prism has no box to create,
/// a prism's bounds must be ordered, a tilt needs both axes it couples bounded, and a yz tilt variable cannot be
/// flipped along with xy (`FixDeform::init`).
#[test]
fn prism_refusals_as_lmp() {
    common::assert_refused_like_lmp(
        "units lj\natom_style sphere\n",
        &[
            ("region box prism 0 5 0 5 0 5 0.5 0 0 side out\ncreate_box 1 box\n", "Create_box region does not support a bounding box"),
            ("region p prism 5 0 0 5 0 5 0 0 0\n", "Illegal region prism command"),
            ("region b block 0 5 0 5 0 5\ncreate_box 1 b\nregion p prism INF INF 0 5 0 5 0.5 0 0\n", "Illegal region prism command"),
            (
                "region b prism 0 5 0 5 0 5 0 0 0\ncreate_box 1 b\nvariable t equal 0.1\nvariable r equal 0\nfix 1 all deform 1 xy erate 0.1 yz variable v_t v_r\nrun 0\n",
                "Fix deform cannot use yz variable with xy",
            ),
        ],
    );
}
