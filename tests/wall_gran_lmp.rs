//! `fix wall/gran` against the real `lmp` (LAMMPS 29 Sep 2021 update 2), one row per wall: 64 grains on a
//! jittered lattice thrown down by gravity at random velocities onto a plane or into a z cylinder, still, wiggled
//! or sheared, with each classic wall law (`hooke`, `hooke/history`, `hertz/history`), for 400 steps. The `%.17g`
//! dumps (every 20 steps) must be **byte-identical** to lmp's: the wall law is the classic one the gran/* pair
//! styles use (`law::classic`), performed in `FixWallGran::post_force`'s order, in LAMMPS's storage order.
//!
//! Each row checks that grains touched the wall (some atom's z, or its distance from the axis, came within its
//! radius), so a change of the deck cannot make a row vacuous. Skipped with a note without `lmp`, unless
//! SABLIER_REQUIRE_LMP is set.

mod common;

fn deck(boundary: &str, wall: &str) -> String {
    format!(
        "units lj\natom_style sphere\natom_modify map array\nboundary {boundary}\ncomm_modify vel yes\n\
         region box block -4 4 -4 4 -1 40 units box\ncreate_box 1 box\n\
         lattice sc 1.2\nregion seed block -2.3 2.3 -2.3 2.3 0.6 5.4 units box\ncreate_atoms 1 region seed\n\
         displace_atoms all random 0.1 0.1 0.1 4321 units box\n\
         variable d atom 0.9+0.2*random(0,1,777)\nset group all diameter v_d\nset group all density 1.0\n\
         velocity all create 2.0 87287 loop geom\n\
         pair_style gran/hooke/history 4000 NULL 50 NULL 0.5 1\npair_coeff * *\n\
         neighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes\n\
         fix 1 all nve/sphere\nfix 2 all gravity 2.0 vector 0 0 -1\n\
         fix w all wall/gran {wall}\n\
         timestep 0.001\n\
         dump d all custom 20 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\n\
         dump_modify d format float %.17g sort id\n\
         thermo 100\nrun 400\n"
    )
}

fn check(boundary: &str, wall: &str) {
    let runs = common::differential::run_both(&[], &deck(boundary, wall), &[]);
    let ours = runs.agree("dump.out", common::differential::Tolerance::Bytes);
    let touched = ours.iter().any(|snap| {
        let (Some(x), Some(y), Some(z)) = (snap.column("x"), snap.column("y"), snap.column("z")) else { return false };
        (0..snap.natoms()).any(|i| z[i] < 0.55 || (x[i] * x[i] + y[i] * y[i]).sqrt() > 2.95)
    });
    assert!(touched, "no grain reached the wall in `{wall}`");
}

#[test]
fn hooke_history_on_a_floor() {
    check("p p f", "hooke/history 4000 NULL 50 NULL 0.5 1 zplane 0 NULL");
}

#[test]
fn hooke_on_a_floor_and_a_ceiling_with_limit_damping() {
    check("p p f", "hooke 4000 NULL 200 NULL 0.5 1 limit_damping zplane 0.0 6.0");
}

#[test]
fn hertz_history_on_a_floor() {
    check("p p f", "hertz/history 200000 NULL 50 NULL 0.5 1 zplane 0 NULL");
}

#[test]
fn hooke_history_on_a_wiggled_floor() {
    check("p p f", "hooke/history 4000 NULL 50 NULL 0.5 1 zplane 0 NULL wiggle z 0.2 0.1");
}

#[test]
fn hooke_history_on_a_sheared_floor() {
    check("p p f", "hooke/history 4000 NULL 50 NULL 0.5 1 zplane 0 NULL shear x 1.5");
}

#[test]
fn hertz_history_in_a_z_cylinder() {
    check("f f f", "hertz/history 200000 NULL 50 NULL 0.5 1 zcylinder 3.0\nfix floor all wall/gran hooke/history 4000 NULL 50 NULL 0.5 1 zplane 0 NULL");
}

#[test]
fn hooke_history_in_a_rotating_z_cylinder() {
    check("f f f", "hooke/history 4000 NULL 50 NULL 0.5 0 zcylinder 3.0 shear z 1.0\nfix floor all wall/gran hooke 4000 NULL 50 NULL 0.5 1 zplane 0 NULL");
}

#[test]
fn granular_hertz_material_mindlin_on_a_floor() {
    check("p p f", "granular hertz/material 1e5 0.5 0.3 tangential mindlin NULL 1.0 0.5 zplane 0 NULL");
}

#[test]
fn granular_tsuji_rolling_twisting_on_a_sheared_floor() {
    check("p p f", "granular hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 damping tsuji rolling sds 1000 0.5 0.1 twisting marshall zplane 0 NULL shear y 1.0");
}

#[test]
fn granular_mindlin_rescale_in_a_z_cylinder() {
    check("f f f", "granular hertz/material 1e5 0.5 0.3 tangential mindlin_rescale NULL 1.0 0.5 zcylinder 3.0\nfix floor all wall/gran granular hertz/material 1e5 0.5 0.3 tangential linear_nohistory 0.5 0.4 zplane 0 NULL");
}

/// A JKR floor: its contact radius and pull-off distance take C's cbrt, as `FixWallGran::granular` does.
#[test]
fn granular_jkr_on_a_floor() {
    check("p p f", "granular jkr 1e5 0.5 0.3 5 tangential mindlin NULL 1.0 0.5 zplane 0 NULL");
}

/// A DMT wall: LAMMPS 29Sep2021's friction limit reads an uninitialised cohesion there (undefined), so sablier
/// runs it with the cohesion given and warns at the fix's `granular` word.
#[test]
fn granular_dmt_wall_warns_of_lammps_undefined_cohesion() {
    let dir = tempfile::tempdir().unwrap();
    let d = deck("p p f", "granular dmt 1e5 0.5 0.3 5 tangential mindlin NULL 1.0 0.5 zplane 0 NULL").replace("run 400", "run 20");
    std::fs::write(dir.path().join("in.deck"), &d).unwrap();
    let out = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
    let text = common::text(&out);
    assert!(out.status.success(), "{text}");
    let line = d.lines().position(|l| l.starts_with("fix w all wall/gran")).unwrap() + 1;
    assert!(text.contains("WARNING: fix w wall/gran granular dmt: LAMMPS 29Sep2021 computes the wall's critical friction force from an uninitialised cohesion"), "{text}");
    assert!(text.contains(&format!("in.deck:{line}:")), "located at the fix line {line}: {text}");
}
