//! Boxes that change and atoms held or driven, against the real `lmp`: fix deform's styles on a periodic box, on a
//! p p f box with a floor and fix prints, over runs joined by `run start/stop`; change_box between runs; fix
//! setforce, aveforce and nve/limit on a bed of grains; the LAMMPS example in.pour.flatwall (change_box boundary).
//!
//! Decks are under tests/decks/deform. Every comparison is byte for byte (dumps at %.17g sorted by id, thermo at
//! %.17g): the box targets, the remap through fractional coordinates and the force fixes are LAMMPS's IEEE
//! operations in LAMMPS's order, so no tolerance is needed. When `lmp` is not on PATH the tests pass with a note,
//! unless SABLIER_REQUIRE_LMP is set.

mod common;

use common::differential::{run_both, Runs};

fn deck(name: &str) -> String {
    std::fs::read_to_string(common::root().join("tests/decks/deform").join(name)).expect("deck")
}

/// The dump and the thermo rows agree with lmp's byte for byte; returns sablier's screen text.
fn same(runs: &Runs, rows: usize) -> String {
    common::differential::same_dumps_and_thermo(runs, &["dump.out"], rows)
}

/// Each of fix deform's orthogonal styles, two or three at once, every step or every third, with remap x in a
/// periodic box: the box (vol, lx, ly, lz, xlo, zhi), the pressure and every atom agree with lmp at every output.
/// The image shifts must follow the box at each change, not at the next rebuild: with them stale, pairs across
/// the faces are off from step 2 (rsq, then forces).
#[test]
fn deform_styles_on_a_periodic_box() {
    for spec in [
        "1 z final 0.0 4.5 remap x",
        "3 x erate -0.2 y trate 0.3",
        "3 x vel -0.5 z volume",
        "3 z wiggle 0.8 0.1 x scale 0.9 units box",
        "3 x delta -0.3 0.2 y volume z volume",
        "3 z variable v_dl v_rate",
    ] {
        let d = deck("compress_periodic.in").replace("DEFORM", spec);
        let runs = run_both(&[], &d, &[]);
        let ours = same(&runs, 9);
        assert!(ours.contains("Volume"), "{spec}: {ours}");
    }
}

/// fix deform every 5 steps with remap none on a p p f box with a floor, between two fix prints of lz (the first
/// sees the box before the change, the second after: Modify::end_of_step in definition order); two runs of 200
/// joined by `run 200 start 0 stop 400` (the second starts from the box at the fix's definition, so the targets
/// continue); then change_box between runs (z final, x delta, y scale, remap, units box) and a third run whose
/// deform starts from the changed box. Atoms that remap none leaves above the shrinking top are lost (warned).
#[test]
fn deform_with_prints_and_runs_joined_by_start_stop() {
    let runs = run_both(&[], &deck("floor_runs.in"), &[]);
    let ours = same(&runs, 13);
    let prints = |t: &str| t.lines().filter(|l| l.starts_with("lz")).map(String::from).collect::<Vec<_>>();
    if let Some((_, o)) = &runs.lmp {
        assert_eq!(prints(&ours), prints(&common::text(o)));
    }
    assert!(ours.contains("lz 5.76393937160121\nlz after 5.75183025527432"), "{ours}");
    assert!(ours.contains("WARNING: Lost atoms: original 64 current 61"), "{ours}");
}

/// change_box between runs: x scale with y volume and z delta, then remap; a group remapped after `set`; boundary
/// changes to m, s and f sides with the image flags of the dimensions that stop being periodic reset (LAMMPS's
/// warning, once per command), and the shrink-wrapped sides padded as `Domain::set_initial_box` pads them at each
/// operation. The box lines and warnings read as lmp's log.
#[test]
fn change_box_between_runs() {
    let runs = run_both(&[], &deck("change_box.in"), &[]);
    let ours = same(&runs, 16);
    if let Some((_, o)) = &runs.lmp {
        let theirs = common::text(o);
        let log = |t: &str| t.lines().filter(|l| l.starts_with("  orthogonal box") || l.starts_with("Changing") || l.starts_with("WARNING: Resetting")).map(|l| l.split(" (src/").next().unwrap_or(l).to_string()).collect::<Vec<_>>();
        assert_eq!(log(&ours), log(&theirs));
    }
    assert_eq!(ours.matches("WARNING: Resetting image flags for non-periodic dimensions").count(), 2, "{ours}");
}

/// fix setforce (constants with NULL; an equal-style variable in a region), fix aveforce (a variable on z, then
/// redefined with constants in a region) and fix nve/limit on a bed: forces, velocities and positions agree with
/// lmp's at every output, including the setup's (setforce's setup runs post_force).
#[test]
fn setforce_aveforce_nve_limit_on_a_bed() {
    let runs = run_both(&[], &deck("held_bed.in"), &[]);
    same(&runs, 12);
}

/// LAMMPS's example in.pour.flatwall as shipped up to its run: `change_box all boundary p p f` right after
/// create_box, then two fix pour of JKR and Hertz grains on a granular wall; 700 steps agree byte for byte.
#[test]
fn pour_flatwall_example_change_box_boundary() {
    let Ok(text) = std::fs::read_to_string("/usr/share/lammps/examples/granular/in.pour.flatwall") else {
        eprintln!("note: lammps-examples is not installed; skipping");
        return;
    };
    let d = text.replace("run             5000", "thermo_modify format float %.17g\ndump 1 all custom 100 dump.out id type radius x y z vx vy vz\ndump_modify 1 format float %.17g sort id\nrun 700");
    assert!(d.contains("change_box      all boundary p p f") && d.contains("run 700"), "the example changed");
    let runs = run_both(&[], &d, &[]);
    same(&runs, 8);
}

/// fix freeze under pair_style granular and gran/hooke/history: the frozen floor's forces and torques are zeroed
/// (setup included), each contact with it takes the falling grain's mass as effective mass, and the neighbor
/// cutoff leaves out frozen-frozen pairs (larger frozen grains: 0.94 + skin instead of 1.0 + skin, other bins,
/// so other force sums). With the pair style blind to the fix, atom 26's force differs at step 100.
/// The floor slides under `velocity ramp` (units box), the bed is ramped with `sum yes`.
#[test]
fn freeze_floor_under_granular_and_classic_pairs() {
    for (pair, coeff) in [("granular", "hooke 1000.0 50.0 tangential linear_history 800.0 1.0 0.5 damping mass_velocity"), ("gran/hooke/history 1000.0 NULL 50.0 NULL 0.5 1", "")] {
        let d = deck("frozen_floor.in").replace("${pair}", pair).replace("${coeff}", coeff);
        let runs = run_both(&[], &d, &[]);
        same(&runs, 7);
    }
}
