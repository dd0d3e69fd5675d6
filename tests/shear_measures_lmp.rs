//! The measurements of a sheared granular bed against the real `lmp`: a bed between a floor and a top wall moving
//! at vx = 1 (`fix wall/gran ... shear x 1.0`), and a periodic triclinic bed sheared by `fix deform xy erate 0.5
//! remap v`. Each records what a rheology deck records: the pressure tensor's shear component (`compute
//! pressure`, `c_p[4]` / `c_p[5]` and thermo `pxy` / `pxz`), its time average (`fix ave/time`), the velocity and
//! density profile across the gap (`fix ave/chunk` over `compute chunk/atom bin/1d`) and, in the walled bed, the
//! per-atom stress (`compute stress/atom`) with its sum (`compute reduce`) and the sum over the volume against
//! the pressure. Every file is compared byte for byte, the numbers at %.17g: both programs perform the same IEEE
//! operations in the same order, so no tolerance is needed and a single rounding of difference fails the test.

mod common;

use common::differential::{run_both, same_dumps_and_thermo};

/// Lines 1-19 of both decks: 125 grains of diameters 0.98-1.04 on a unit lattice, slightly overlapping, and
/// the Hookean pair with history.
fn bed(boundary: &str, zlo: &str, zhi: &str) -> String {
    format!(
        "units lj
atom_style sphere
atom_modify map array
boundary {boundary}
comm_modify vel yes
lattice sc 1.0
region box block 0 5 0 5 {zlo} {zhi}
create_box 1 box
region fill block 0 5 0 5 -0.1 4.1
create_atoms 1 region fill
variable d atom 0.98+0.06*random(0,1,4321)
set group all diameter v_d
set group all density 1.0
velocity all create 0.2 87287 loop geom
pair_style gran/hooke/history 2000.0 NULL 50.0 NULL 0.5 1
pair_coeff * *
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
timestep 0.001
"
    )
}

/// The walled bed: minus the per-atom stress summed over the atoms and divided by the volume (`v_vxz`) is pxz,
/// kinetic and pair parts both (stress/atom NULL has both, the walls add to neither); thermo shows the two.
const WALLED: &str = "fix lo all wall/gran hooke/history 2000.0 NULL 50.0 NULL 0.5 1 zplane -0.48 NULL
fix hi all wall/gran hooke/history 2000.0 NULL 50.0 NULL 0.5 1 zplane NULL 4.48 shear x 1.0
compute sa all stress/atom NULL
compute p all pressure thermo_temp
compute sxz all reduce sum c_sa[5]
variable vxz equal -c_sxz/vol
fix at all ave/time 10 5 50 c_p[4] c_p[5] v_vxz file pxz.txt format \" %.17g\"
compute ch all chunk/atom bin/1d z lower 1.0 units box
fix prof all ave/chunk 10 5 50 ch vx density/number file prof.txt format \" %.17g\"
thermo_style custom step ke pxz c_p[5] c_sxz v_vxz f_at[2] f_at[3]
thermo_modify format float %.17g
thermo 50
dump s all custom 50 s.out id vx c_sa[1] c_sa[3] c_sa[5]
dump_modify s format float %.17g sort id
run 1000
";

/// The periodic triclinic bed under simple shear; the chunks are reduced (fractional) y bins, as LAMMPS requires
/// of a tilted box.
const SHEARED: &str = "change_box all triclinic
fix 2 all deform 1 xy erate 0.5 remap v
compute p all pressure thermo_temp
fix at all ave/time 10 5 50 c_p[4] c_p[1] file pxy.txt format \" %.17g\"
compute ch all chunk/atom bin/1d y lower 0.2 units reduced
fix prof all ave/chunk 10 5 50 ch vx density/number file prof.txt format \" %.17g\"
thermo_style custom step pxy c_p[4] f_at[1] f_at[2] xy
thermo_modify format float %.17g
thermo 50
dump s all custom 50 s.out id x y z vx vy
dump_modify s format float %.17g sort id
run 300
";

/// The last block of a fix ave/chunk file: (chunk, vx) per row.
fn last_profile(text: &str) -> Vec<(usize, f64)> {
    let rows: Vec<Vec<&str>> = text.lines().filter(|l| !l.starts_with('#')).map(|l| l.split_whitespace().collect()).collect();
    let last = rows.iter().rposition(|r| r.len() == 3).expect("a block header");
    rows[last + 1..].iter().map(|r| (r[0].parse().unwrap(), r[3].parse().unwrap())).collect()
}

#[test]
fn a_bed_sheared_by_a_moving_wall_measures_as_lmp() {
    let runs = run_both(&[], &format!("{}{WALLED}", bed("p p f", "-0.5", "4.5")), &[]);
    same_dumps_and_thermo(&runs, &["s.out"], 21);
    let pxz = runs.same_text("pxz.txt");
    let prof = runs.same_text("prof.txt");
    // The numbers are only worth comparing if the wall drives a shear flow: the mean vx grows from the floor's
    // layer to the top wall's, and the shear stress is well away from zero.
    let p = last_profile(&prof);
    assert_eq!(p.len(), 5, "{prof}");
    assert!(p[0].1 < 0.2 && p[4].1 > 0.5 && p[4].1 > p[0].1 + 0.5, "no shear profile: {p:?}");
    // The wall's drag loads the bed (|pxz| near 3 by step 250) until the bed slides along with it.
    let rows: Vec<Vec<f64>> = pxz.lines().filter(|l| !l.starts_with('#')).map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 20, "{pxz}");
    assert!(rows.iter().any(|r| r[2] < -2.0), "the wall transmits no shear stress: {pxz}");
    // The per-atom stress summed over the volume is the pressure's xz component (stress/atom NULL holds the same
    // kinetic and pair parts; the walls add to neither): 1e-12 relative, the two sums' different orders.
    for r in &rows {
        assert!((r[2] - r[3]).abs() <= 1e-12 * r[2].abs(), "step {}: c_p[5] {} and -sum(c_sa[5])/vol {} differ", r[0], r[2], r[3]);
    }
}

#[test]
fn a_triclinic_bed_under_simple_shear_measures_as_lmp() {
    let runs = run_both(&[], &format!("{}{SHEARED}", bed("p p p", "0", "5")), &[]);
    let thermo = same_dumps_and_thermo(&runs, &["s.out"], 7);
    assert!(thermo.contains("Xy"), "{thermo}");
    runs.same_text("pxy.txt");
    let prof = runs.same_text("prof.txt");
    // Remap v makes the streaming velocity a linear profile in y: the top bin moves faster than the bottom one.
    let p = last_profile(&prof);
    assert_eq!(p.len(), 5, "{prof}");
    assert!(p[4].1 - p[0].1 > 0.5, "no shear profile: {p:?}");
}

/// What sablier does not have yet in a tilted box: the per-atom virial. It is a located error, not a silent zero.
#[test]
fn stress_atom_in_a_sheared_triclinic_box_is_refused_at_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let deck = format!("{}change_box all triclinic\nfix 2 all deform 1 xy erate 0.5 remap v\ncompute sa all stress/atom NULL\ndump s all custom 10 s.out id c_sa[4]\nrun 10\n", bed("p p p", "0", "5"));
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let o = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
    let t = common::text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("no per-atom virial yet (compute stress/atom)") && t.contains("in.deck:25:1") && !t.contains("panicked"), "{t}");
}
