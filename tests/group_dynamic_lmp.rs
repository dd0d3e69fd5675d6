//! `group ID dynamic` and `group ID static` against the real `lmp` (LAMMPS 29 Sep 2021 update 2). The deck
//! (`tests/decks/group_dynamic.in`): 150 grains falling on a floor; a dynamic group of the grains below a plane that
//! sinks (`region ... move`) and falling faster than 0.3 (an atom-style variable), updated every 5 steps, is slowed
//! by `fix viscous`; its size is a thermo column; after the run it is deleted (`delete_atoms group`) and made
//! static. Dumps (every 50 steps, `%.17g`) and thermo rows (`%.17g`) must be **byte-identical**: the membership at
//! each update step, as FixGroup sets it (parent group, region placed at that step, variable non-zero), decides
//! which grains feel the drag, so one atom on the wrong side of a rule at one step would show.

mod common;

use common::differential::{run_both, Tolerance};

#[test]
fn a_dynamic_group_follows_its_region_and_variable_like_lammps() {
    let deck = std::fs::read_to_string(common::root().join("tests/decks/group_dynamic.in")).unwrap();
    let r = run_both(&[], &deck, &[]);
    r.agree("dump.out", Tolerance::Bytes);
    let ours = common::text(&r.sablier_output);
    let rows = |t: &str| t.lines().filter(|l| common::is_thermo_row(l)).map(str::to_string).collect::<Vec<_>>();
    // The group held grains (the thermo column v_n) and the deletion took them: not a vacuous rule.
    assert!(ours.contains("dynamic group g defined") && ours.contains("Deleted 38 atoms, new total = 112") && ours.contains("0 atoms in group g"), "{ours}");
    if let Some((_, o)) = &r.lmp {
        assert_eq!(rows(&ours), rows(&common::text(o)));
    }
}

#[test]
fn dynamic_group_misuse_is_lammps_error() {
    let head = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\ngroup a empty\n";
    let cases = [
        ("group b dynamic all\n", "Illegal group command"),
        ("group b dynamic b every 5\n", "Group dynamic cannot reference itself"),
        ("group b dynamic nope every 5\n", "Group dynamic parent group does not exist"),
        ("group b dynamic all region nope\n", "Region ID for group dynamic does not exist"),
        ("group b dynamic all var nope\n", "Variable name for group dynamic does not exist"),
        ("group b dynamic all every 0\n", "Illegal group command"),
        ("group b dynamic all every 5\ngroup c subtract all b\n", "Cannot subtract groups using a dynamic group"),
        ("variable v equal 1\ngroup b dynamic all var v\nrun 0\n", "Variable for group dynamic is invalid style"),
        ("group b dynamic all every 5\ngroup c dynamic b every 5\nrun 0\n", "Group dynamic parent group cannot be dynamic"),
    ];
    common::assert_refused_like_lmp(head, &cases);
}
