//! `fix wall/gran/region` on the region shapes and motions of LAMMPS's granular examples, against the real `lmp`
//! (LAMMPS 29 Sep 2021 update 2): 125 polydisperse grains on a jittered lattice, thrown about at random velocities
//! under gravity inside a container, for 400 steps, dumps every 20 steps at `%.17g`, which must be
//! **byte-identical** to lmp's. The rows follow the examples: a block turning about z (granregion.box's second
//! run) and about the non-unit axis (1, 1, 1) (its fourth), a block moved by variables, a Hertzian sphere (curvature
//! -R), a rotating drum of a cylinder and a plane with granular sub-model walls (granular/in.pour.drum), a funnel of
//! an open cone and an open cylinder (granregion.funnel's union), a mixer of two turning side-out blades in a
//! cylinder (granregion.mixer's intersect, whose surface LAMMPS gives no velocity), the outside of a cylinder
//! (curvature 2R), and `region delete` with a region defined again between runs (granregion.box's sequence).
//! Then one row per region shape (plane, sphere inside and out, cone, cylinder) with `granular` sub-model walls,
//! which together cover every normal model but DMT, every damping model, every tangential model, both rolling
//! and twisting models, and limit_damping.
//!
//! Each row also runs sablier without the wall and checks that the dumps then differ, so no row is vacuous.
//! Skipped with a note without `lmp`, unless SABLIER_REQUIRE_LMP is set.

mod common;

use common::differential::{run_both, Tolerance};

const SEED_FULL: &str = "-1.9 1.9 -1.9 1.9 -1.9 1.9";

fn deck(seed: &str, walls: &str, runs: &str) -> String {
    format!(
        "units lj\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n\
         region box block -6 6 -6 6 -6 6 units box\ncreate_box 1 box\n\
         lattice sc 1.2\nregion seed block {seed} units box\ncreate_atoms 1 region seed\n\
         displace_atoms all random 0.1 0.1 0.1 4321 units box\n\
         variable d atom 0.9+0.2*random(0,1,777)\nset group all diameter v_d\nset group all density 1.0\n\
         velocity all create 2.0 87287 loop geom\n\
         pair_style gran/hooke/history 4000 NULL 50 NULL 0.5 1\npair_coeff * *\n\
         neighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes\n\
         fix 1 all nve/sphere\nfix 2 all gravity 2.0 vector 0 0 -1\n\
         {walls}\n\
         timestep 0.001\n\
         dump d all custom 20 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\n\
         dump_modify d format float %.17g sort id\n\
         thermo 100\nthermo_modify lost ignore\n{runs}\n"
    )
}

/// The deck with and without its region walls: lmp's bytes with them, and something else without.
fn check(seed: &str, walls: &str, runs: &str) -> common::differential::Runs {
    let with = deck(seed, walls, runs);
    let r = run_both(&[], &with, &[]);
    let ours = r.agree("dump.out", Tolerance::Bytes);
    let bare: String = walls.lines().filter(|l| !l.contains("wall/gran/region")).collect::<Vec<_>>().join("\n");
    let free = run_both(&[], &deck(seed, &bare, runs), &[]).ours("dump.out");
    assert!(free.len() != ours.len() || free.iter().zip(&ours).any(|(a, b)| a.column("z") != b.column("z")), "the walls changed nothing in:\n{walls}");
    r
}

const RUN: &str = "run 400";

#[test]
fn block_turning_about_z() {
    check(SEED_FULL, "variable theta equal step*0.004\nregion c block -2.6 2.6 -2.6 2.6 -2.6 2.6 units box rotate v_theta 0 0 0 0 0 1\nfix w all wall/gran/region hooke/history 4000 NULL 50 NULL 0.5 1 region c", RUN);
}

#[test]
fn block_turning_about_a_non_unit_axis_and_the_warning() {
    let r = check(SEED_FULL, "variable theta equal step*0.004\nregion c block -2.6 2.6 -2.6 2.6 -2.6 2.6 units box rotate v_theta 0 0 0 1 1 1\nfix w all wall/gran/region hooke/history 4000 NULL 50 NULL 0.5 1 region c", RUN);
    let t = common::text(&r.sablier_output);
    assert!(t.contains("rotates about an axis of length 1.73205"), "{t}");
}

#[test]
fn block_moved_by_variables() {
    check(SEED_FULL, "variable dx equal 0.3*sin(step*0.01)\nvariable dz equal -0.0005*step\nregion c block -2.6 2.6 -2.6 2.6 -2.6 2.6 units box move v_dx NULL v_dz\nfix w all wall/gran/region hooke/history 4000 NULL 50 NULL 0.5 1 region c", RUN);
}

#[test]
fn hertzian_sphere() {
    check("-1.3 1.3 -1.3 1.3 -1.3 1.3", "region c sphere 0 0 0 3.2 units box\nfix w all wall/gran/region hertz/history 200000 NULL 50 NULL 0.5 1 region c", RUN);
}

#[test]
fn rotating_drum_with_granular_walls() {
    check(
        SEED_FULL,
        "variable theta equal step*0.004\n\
         region c cylinder z 0 0 3.0 -2.6 6 side in units box rotate v_theta 0 0 0 0 0 1\n\
         region b plane 0 0 -2.6 0 0 1 side in units box rotate v_theta 0 0 0 0 0 1\n\
         fix w all wall/gran/region granular hertz/material 1e5 0.1 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji region c\n\
         fix w2 all wall/gran/region granular hertz/material 1e5 0.1 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji region b",
        RUN,
    );
}

#[test]
fn funnel_of_an_open_cone_and_an_open_cylinder() {
    check(
        "-1.0 1.0 -1.0 1.0 0.2 2.9",
        "region cy cylinder z 0 0 1.0 -4 -2 side in units box open 2\n\
         region co cone z 0 0 1.0 3.5 -2 3.5 side in units box open 1 open 2\n\
         region h union 2 co cy\n\
         fix w all wall/gran/region hertz/history 200000 NULL 50 NULL 0.5 1 region h",
        RUN,
    );
}

/// The funnel again with a thin skin and `delay 10`: the list's check does not bound how far a grain moves between
/// builds, so the wall's own check of that bound (`Reach::Tracked`) culls its atoms again within a build interval.
#[test]
fn funnel_with_a_thin_skin_and_a_delay() {
    check(
        "-1.0 1.0 -1.0 1.0 0.2 2.9",
        "neighbor 0.02 bin\nneigh_modify delay 10 every 1 check yes\n\
         region cy cylinder z 0 0 1.0 -4 -2 side in units box open 2\n\
         region co cone z 0 0 1.0 3.5 -2 3.5 side in units box open 1 open 2\n\
         region h union 2 co cy\n\
         fix w all wall/gran/region hertz/history 200000 NULL 50 NULL 0.5 1 region h",
        RUN,
    );
}

#[test]
fn mixer_of_turning_blades_in_a_cylinder() {
    let r = check(
        "-1.9 1.9 -1.9 1.9 -1.2 2.4",
        "variable theta equal step*0.004\n\
         region cy cylinder z 0 0 3.2 -2.6 6 side in units box\n\
         region b1 block -2.8 2.8 -0.3 0.3 -2.7 -1.5 side out rotate v_theta 0 0 0 0 0 1 units box\n\
         region b2 block -0.3 0.3 -2.8 2.8 -2.7 -1.6 side out rotate v_theta 0 0 0 0 0 1 units box\n\
         region mix intersect 3 cy b1 b2 side in\n\
         fix w all wall/gran/region hertz/history 200000 NULL 50 NULL 0.5 1 region mix",
        RUN,
    );
    let t = common::text(&r.sablier_output);
    assert!(t.contains("gives its surface no velocity"), "{t}");
}

#[test]
fn outside_of_a_cylinder_in_a_block() {
    check(
        SEED_FULL,
        "region c cylinder x 0 -2.8 1.0 -3 3 side out units box\n\
         fix w all wall/gran/region hertz/history 200000 NULL 50 NULL 0.5 1 region c\n\
         region cont block -3 3 -3 3 -5 3 units box\n\
         fix w2 all wall/gran/region hooke/history 4000 NULL 50 NULL 0.5 1 region cont",
        "run 300",
    );
}

#[test]
fn region_deleted_and_defined_again_between_runs() {
    let runs = "run 200\nregion c delete\nvariable theta equal (step-200)*0.002\n\
                region c block -2.6 2.6 -2.6 2.6 -2.6 2.6 units box rotate v_theta 0 0 0 1 1 1\nrun 200\n\
                region c delete\nregion c cylinder z 0 0 3.7 -2.6 2.6 units box\nrun 200";
    let r = check(SEED_FULL, "region c block -2.6 2.6 -2.6 2.6 -2.6 2.6 units box\nfix w all wall/gran/region hooke/history 4000 NULL 50 NULL 0.5 1 region c", runs);
    // LAMMPS warns once, when the style changed (block to cylinder), not when a block was defined again.
    let t = common::text(&r.sablier_output);
    assert_eq!(t.matches("Region properties for region c changed between runs, resetting its motion").count(), 1, "{t}");
    if let Some((_, o)) = &r.lmp {
        assert_eq!(common::text(o).matches("Region properties for region c changed between runs").count(), 1);
    }
}

#[test]
fn a_wall_whose_region_was_deleted_is_lammps_error() {
    let d = deck(SEED_FULL, "region c block -2.6 2.6 -2.6 2.6 -2.6 2.6 units box\nfix w all wall/gran/region hooke/history 4000 NULL 50 NULL 0.5 1 region c", "run 10\nregion c delete\nrun 10");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.deck"), &d).unwrap();
    let o = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
    let t = common::text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("Region ID c for fix wall/gran/region does not exist"), "{t}");
    if common::lmp_available() {
        let l = common::run_in(common::lmp(), dir.path(), "in.deck", &[]);
        assert!(common::text(&l).contains("Region ID for fix wall/gran/region does not exist"));
    }
}

// Region walls with `granular` sub-models (`FixWallGranRegion` hands each region contact to
// `FixWallGran::granular`): one row per region shape, each with a different combination of normal, damping,
// tangential, rolling and twisting models, so that every sub-model meets a curved or flat region surface. DMT is
// left out: LAMMPS 29Sep2021's wall friction limit reads an uninitialised cohesion there (see wall_gran_lmp.rs).

#[test]
fn granular_plane_hertz_material_mindlin_rolling_twisting_marshall() {
    check(
        SEED_FULL,
        "region b plane 0 0 -2.6 0 0.1 1 side in units box\n\
         fix w all wall/gran/region granular hertz/material 1e5 0.5 0.3 tangential mindlin NULL 1.0 0.5 rolling sds 1000 0.5 0.1 twisting marshall region b",
        RUN,
    );
}

#[test]
fn granular_sphere_jkr_mindlin_rescale_tsuji_twisting_sds() {
    check(
        "-1.3 1.3 -1.3 1.3 -1.3 1.3",
        "region c sphere 0 0 0 3.2 side in units box\n\
         fix w all wall/gran/region granular jkr 1e5 0.5 0.3 5 tangential mindlin_rescale NULL 1.0 0.5 damping tsuji rolling sds 1000 0.5 0.1 twisting sds 500 0.5 0.1 region c",
        RUN,
    );
}

#[test]
fn granular_cone_hooke_velocity_linear_history_rolling() {
    check(
        "-1.0 1.0 -1.0 1.0 0.2 2.9",
        "region co cone z 0 0 1.0 3.5 -2 3.5 side in units box\n\
         fix w all wall/gran/region granular hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 damping velocity rolling sds 1000 0.5 0.1 twisting marshall region co",
        RUN,
    );
}

#[test]
fn granular_cylinder_hertz_mass_velocity_mindlin_force() {
    check(
        SEED_FULL,
        "region c cylinder z 0 0 3.0 -2.6 6 side in units box\n\
         fix w all wall/gran/region granular hertz 200000 0.5 tangential mindlin/force 2000 0.5 0.4 damping mass_velocity region c",
        RUN,
    );
}

#[test]
fn granular_cylinder_hertz_material_mindlin_rescale_force_limit_damping() {
    check(
        SEED_FULL,
        "region c cylinder z 0 0 3.0 -2.6 6 side in units box\n\
         fix w all wall/gran/region granular hertz/material 1e5 0.5 0.3 tangential mindlin_rescale/force NULL 1.0 0.5 limit_damping region c",
        RUN,
    );
}

#[test]
fn granular_outside_of_a_sphere_linear_nohistory() {
    check(
        SEED_FULL,
        "region s sphere 0 0 -2.2 1.2 side out units box\n\
         fix w all wall/gran/region granular hooke 4000 0.5 tangential linear_nohistory 0.5 0.4 region s\n\
         region cont block -3 3 -3 3 -5 3 units box\n\
         fix w2 all wall/gran/region granular hertz/material 1e5 0.5 0.3 tangential mindlin NULL 1.0 0.5 region cont",
        RUN,
    );
}
