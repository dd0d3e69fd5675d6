//! Triclinic boxes against the real `lmp`: simple shear of a granular bed by `fix deform ... xy erate ... remap v`
//! with `comm_modify vel yes` (3-D with gran/hooke/history, 2-D with enforce2d and the granular style), `remap x`,
//! a box that flips when its tilt passes half its length, and change_box triclinic, tilt and ortho between runs.
//!
//! Decks are under tests/decks/triclinic. Every comparison is byte for byte (dumps at %.17g sorted by id, thermo at
//! %.17g): the fractional-coordinate round trips of each re-neighboring, the ghosts placed swap by swap (from
//! `borders`' fractional coordinates at a re-neighboring step), LAMMPS's triclinic newton list and the ghosts'
//! velocities under remap v are LAMMPS's IEEE operations in LAMMPS's order, so no tolerance is needed. When `lmp`
//! is not on PATH the tests pass with a note, unless SABLIER_REQUIRE_LMP is set.

mod common;

use common::differential::run_both;
use common::thermo_rows;

fn deck(name: &str) -> String {
    std::fs::read_to_string(common::root().join("tests/decks/triclinic").join(name)).expect("deck")
}

use common::differential::same_dumps_and_thermo as same;

/// 125 grains sheared at xy erate 0.5 for 300 steps, remap v then remap x: every atom at every 50th step. Pairs
/// across the tilted y face see the partner's image at x + xy and, with remap v, moving at + xy rate; without the
/// rate in the ghosts' velocities the forces differ from step 1 on, without LAMMPS's triclinic half list (pairs by
/// (z, y, x) position) the force sums round differently by step 32.
#[test]
fn shear_3d_remap_v_and_x() {
    for remap in ["remap v", "remap x"] {
        let d = deck("shear3d.in").replace("remap v", remap);
        let runs = run_both(&[], &d, &[]);
        let ours = same(&runs, &["dump.out"], 7);
        assert!(ours.contains("Xy"), "{remap}: {ours}");
    }
}

/// A 2-D bed (enforce2d, pair granular) sheared at erate 0.5, then at 2.0 with flip yes: the tilt passes 4 = half
/// the box at step 250 and the box flips to -4 at the next re-neighboring (FixDeform::pre_exchange: image flags
/// flipped, atoms remapped), as the thermo's xy and cellgamma show.
#[test]
fn shear_2d_and_flip() {
    let d = deck("shear2d.in").replace("RATE", "0.5").replace("FLIP", "");
    same(&run_both(&[], &d, &[]), &["dump.out"], 9);
    let d = deck("shear2d.in").replace("RATE", "2.0").replace("FLIP", "flip yes");
    let ours = same(&run_both(&[], &d, &[]), &["dump.out"], 9);
    let row300 = thermo_rows(&ours).into_iter().find(|r| r.starts_with("300 ")).unwrap_or_default();
    assert!(row300.contains(" -3.1999999999999993 "), "the box flipped: {row300}");
}

/// change_box all triclinic (atoms keep their bits: LAMMPS moves none for ortho/triclinic), a run, then xy final,
/// xz delta and yz final with remap, a run, the tilts back to zero and change_box ortho (after undump, as LAMMPS
/// requires), a third run: every box line and every atom agree.
#[test]
fn change_box_triclinic_tilt_then_ortho() {
    let runs = run_both(&[], &deck("change_box.in"), &[]);
    let ours = same(&runs, &["dump.out", "dump2.out"], 9);
    assert!(ours.contains("with tilt (0.80000000 -0.50000000 0.30000000)"), "{ours}");
    assert!(ours.contains("  orthogonal box = (0.0000000 0.0000000 0.0000000) to (4.0000000 4.0000000 6.0000000)"), "{ours}");
}

/// LAMMPS's refusals, located: tilt factors of an orthogonal box, ortho with a tilt, ortho/triclinic with a dump.
#[test]
fn tilt_refusals() {
    let base = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\n";
    for (tail, words) in [
        ("fix 1 all deform 1 xy erate 0.1\n", "Fix deform tilt factors require triclinic box"),
        ("change_box all xy final 0.5\n", "Cannot change box tilt factors for orthogonal box"),
        ("change_box all triclinic xy final 0.5\nchange_box all ortho\n", "Cannot change box to orthogonal when tilt is non-zero"),
        ("dump d all custom 1 d.out id x\nchange_box all triclinic\n", "Cannot change box ortho/triclinic with dumps defined"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.deck"), format!("{base}{tail}")).unwrap();
        let o = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
        let t = common::text(&o);
        assert!(!o.status.success() && t.contains(words), "{tail}: {t}");
    }
}

/// `velocity ... rot yes` and `velocity ... zero angular` (`Velocity::zero_rotation`: the group's angular velocity
/// from its unwrapped centre of mass, angular momentum and inertia tensor, taken off as v -= w x r), on the
/// tilted 3-D bed: the velocities at steps 0 and 50 agree with lmp's byte for byte.
#[test]
fn velocity_rot_and_zero_angular() {
    let d = deck("shear3d.in")
        .replace("loop geom", "loop geom rot yes")
        .replace("fix 1 all nve/sphere", "velocity all zero angular\nfix 1 all nve/sphere")
        .replace("run 300", "run 50");
    same(&run_both(&[], &d, &[]), &["dump.out"], 2);
}
