//! `fix gravity v_g ...`: a magnitude given by an equal-style variable, evaluated before each post_force as
//! `FixGravity::post_force` does, against the real `lmp` (LAMMPS 29 Sep 2021 update 2). The deck
//! (`tests/decks/gravity_variable.in`): 150 grains under gravity tilted 10 degrees (`spherical 10 170`) whose
//! magnitude oscillates, `2 + sin(0.02 step)`, onto a floor, 300 steps; dumps every 50 steps at `%.17g` must be
//! byte-identical. A constant magnitude of 2 gives other bytes, so the variable is seen.

mod common;

use common::differential::{run_both, Tolerance};

#[test]
fn a_variable_gravity_magnitude_is_evaluated_at_every_step() {
    let deck = std::fs::read_to_string(common::root().join("tests/decks/gravity_variable.in")).unwrap();
    let r = run_both(&[], &deck, &[]);
    let ours = r.agree("dump.out", Tolerance::Bytes);
    let constant = run_both(&[], &deck.replace("fix 2 all gravity v_g", "fix 2 all gravity 2.0"), &[]).ours("dump.out");
    assert!(constant.iter().zip(&ours).any(|(a, b)| a.column("vz") != b.column("vz")), "the variable changed nothing");
}

#[test]
fn a_missing_or_atom_style_gravity_variable_is_lammps_error() {
    let head = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\ncreate_atoms 1 single 1 1 1\nfix 1 all nve/sphere\n";
    let cases = [("fix 2 all gravity v_nope vector 0 0 -1\nrun 1\n", "Variable name for fix gravity does not exist"), ("variable a atom x\nfix 2 all gravity v_a vector 0 0 -1\nrun 1\n", "Variable for fix gravity is invalid style")];
    common::assert_refused_like_lmp(head, &cases);
}

/// `disable` keeps the fix (and its magnitude, which fix pour reads) but adds no force, and `thermo_modify
/// lost/bond` is taken (spheres have no bonds): the same deck so changed is lmp's bytes, and differs from the
/// deck with gravity.
#[test]
fn disabled_gravity_adds_no_force() {
    let deck = std::fs::read_to_string(common::root().join("tests/decks/gravity_variable.in")).unwrap();
    let off = deck.replace("fix 2 all gravity v_g spherical 10 170", "fix 2 all gravity v_g spherical 10 170 disable").replace("thermo_modify lost ignore", "thermo_modify lost ignore lost/bond warn");
    let r = run_both(&[], &off, &[]);
    let ours = r.agree("dump.out", Tolerance::Bytes);
    let on = run_both(&[], &deck, &[]).ours("dump.out");
    assert!(on.iter().zip(&ours).any(|(a, b)| a.column("vz") != b.column("vz")), "disable changed nothing");
}
