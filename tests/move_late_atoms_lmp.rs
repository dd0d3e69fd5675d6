//! `fix move` on atoms that reach its group after the fix was defined, against real `lmp`: atoms poured into the
//! group during a run, atoms made by create_atoms into the fix's group (`all`) a run later, and an atom that
//! joins the group by a `group` command. LAMMPS's `FixMove::set_arrays` takes an atom created after the fix's step
//! back along the motion to where it would have started, so it moves rigidly with the others; an atom created
//! outside the group has the origin 0 0 0 and, once it joins, jumps onto the motion of an atom started there.
//!
//! The dumps at `%.17g` must be **byte-identical** to lmp's, for linear, wiggle and rotate: the motion is
//! LAMMPS's arithmetic in its order and no two atoms touch. Each scene also checks what it is named for: the
//! late atoms keep their distances to the first ones (a late atom moved from its own position would drift off),
//! and the joining atom leaves its creation position.

mod common;

use common::differential::{self, Tolerance};
use sablier::formats::dump_text::Snapshot;

/// Two atoms of type 1 (group `mob`) and the fix move under test on GROUP; a pour of three type-2 grains into
/// `mob` during the first run (inserted at step 1, after the fix's step 0); then create_atoms makes atom 6
/// (type 1) and atom 7 (type 2) at step 12, and atom 6 joins `mob` at step 18.
const DECK: &str = "units si\natom_style sphere\nboundary f f f\nregion box block -1 1 -1 1 -1 1\ncreate_box 2 box\n\
    create_atoms 1 single 0.2 0.1 0.05\ncreate_atoms 1 single 0.3 -0.2 0.1\nset group all diameter 0.04\n\
    group mob type 1\npair_style granular\npair_coeff * * hooke 1e3 0.5 tangential linear_nohistory 1.0 0.1\n\
    comm_modify vel yes\ntimestep 1e-4\nfix g all gravity 9.81 vector 0 0 -1\nfix m GROUP MOTION\n\
    region src block -0.5 0.5 -0.5 0.5 0.4 0.8\nfix p mob pour 3 2 4767 region src diam one 0.05 dens 2500 2500\n\
    dump d all custom 5 dump.out id type x y z vx vy vz omegax omegay omegaz\ndump_modify d format float %.17g sort id\n\
    run 12\ncreate_atoms 1 single 0.5 0.4 0.3\ncreate_atoms 2 single -0.4 0.2 0.1\nset atom 6*7 diameter 0.04\n\
    run 6\ngroup mob id 6\nrun 7\n";

/// The three styles that take late atoms (a NULL component is integrated freely: along y no force acts).
const MOTIONS: [&str; 3] = ["move linear 0.1 NULL 0.2", "move wiggle 0.05 NULL 0.01 0.02", "move rotate 0.1 0.2 0.0 0.3 0.2 1 0.05"];

fn position(s: &Snapshot, id: i64) -> [f64; 3] {
    let ids = s.column("id").unwrap();
    let row = ids.iter().position(|&x| x as i64 == id).unwrap_or_else(|| panic!("atom {id} missing at step {}", s.step));
    ["x", "y", "z"].map(|c| s.column(c).unwrap()[row])
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Asserts that atom `late` keeps its distance to atom 1 over the snapshots from `from` on: the group moves as a
/// rigid body (gravity pulls every free component alike). Without the back-tracked origin a late atom is carried
/// from where it was created by the motion's whole elapsed displacement, which changes the distance.
fn moves_with_atom_1(dump: &[Snapshot], late: i64, from: i64, motion: &str) {
    let shots: Vec<&Snapshot> = dump.iter().filter(|s| s.step >= from).collect();
    let d0 = distance(position(shots[0], late), position(shots[0], 1));
    for s in &shots {
        let d = distance(position(s, late), position(s, 1));
        assert!((d - d0).abs() < 1e-9, "{motion}: atom {late} drifts from atom 1 at step {}: {d} != {d0}", s.step);
    }
}

#[test]
fn atoms_poured_into_the_group_move_with_it_and_a_joining_atom_starts_from_zero() {
    for motion in MOTIONS {
        let deck = DECK.replace("GROUP", "mob").replace("MOTION", motion);
        let dump = differential::run_both(&[], &deck, &[]).agree("dump.out", Tolerance::Bytes);
        assert_eq!(dump.last().unwrap().step, 25);
        for poured in 3..=5 {
            moves_with_atom_1(&dump, poured, 5, motion);
        }
        // Atom 6 was created outside `mob` (origin 0 0 0) and joined it at step 18: it leaves (0.5, 0.4, 0.3).
        let last = dump.last().unwrap();
        let moved = distance(position(last, 6), [0.5, 0.4, 0.3]);
        assert!(moved > 0.2, "{motion}: the joining atom stayed near its creation position ({moved})");
    }
}

#[test]
fn atoms_created_into_the_group_a_run_later_move_with_it() {
    for motion in MOTIONS {
        let deck = DECK.replace("GROUP", "all").replace("MOTION", motion);
        let dump = differential::run_both(&[], &deck, &[]).agree("dump.out", Tolerance::Bytes);
        for late in 3..=7 {
            moves_with_atom_1(&dump, late, if late < 6 { 5 } else { 15 }, motion);
        }
    }
}
