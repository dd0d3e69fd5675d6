//! The pressure tensor against lmp, bit for bit: thermo `press` and `pxx` ... `pyz`, `compute pressure` with each
//! keyword (ke, pair, fix, virial, a NULL temperature, thermo_temp, temp/sphere), `thermo_modify press`, and
//! `compute stress/atom` (NULL and a temperature, ke, pair, fix, virial) in dump columns and in `compute reduce`.
//! A 3-D packing of overlapping spheres (contacts through the periodic images from the first step) on a
//! sheared wall/gran floor, `newton off` and `newton on` (one and three threads), gran/hooke's F·r virial, and a
//! 2-D bed. LAMMPS's own operation order is followed everywhere (ev_tally_xyz's halves, F·r over owned atoms
//! then ghosts, ComputePressure's sums), so the rows are the same bytes at %.17g.

mod common;

use common::differential::{assert_same_thermo, run_both_with, thermo_rows, Tolerance};
use common::*;

const DECK_3D: &str = "units lj\natom_style sphere\nboundary p p fm\nnewton NEWTON\ncomm_modify vel yes\n\
region box block 0 6 0 6 0 12 units box\ncreate_box 2 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\n\
create_atoms 1 region fill\nset type 1 diameter 1.02\nset group all type/fraction 2 0.3 4242\nset type 2 diameter 0.7\n\
PAIR\nfix 1 all nve/sphere\nfix g all gravity 10.0 vector 0 0 -1\n\
fix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 zplane 0 NULL shear x 0.3\nfix_modify w virial no\n\
timestep 1e-3\nvelocity all create 0.5 777\n\
compute t all temp\ncompute ts all temp/sphere\ncompute p1 all pressure t\ncompute p2 all pressure NULL pair\n\
compute p3 all pressure ts ke\ncompute p4 all pressure thermo_temp virial\ncompute p5 all pressure t ke fix\n\
compute p6 all pressure NULL fix\ncompute s all stress/atom NULL\ncompute s2 all stress/atom t ke\n\
compute s3 all stress/atom NULL pair fix\ncompute s4 all stress/atom NULL virial\n\
compute rs all reduce sum c_s[1] c_s[2] c_s[3] c_s[4] c_s[5] c_s[6]\nthermo 100\n\
thermo_style custom step press pxx pyy pzz pxy pxz pyz c_p1 c_p1[1] c_p1[4] c_p2 c_p2[2] c_p2[6] c_p3 c_p3[5] c_p4[4] c_p5 c_p6 c_p6[3] \
c_rs[1] c_rs[4] c_rs[6]\nthermo_modify format float %.17g\n\
dump d all custom 200 d.txt id c_s[*] c_s2[*] c_s3[1] c_s3[5] c_s4[6]\ndump_modify d format float %.17g sort id\n\
run 1000\nthermo_modify press p3\nrun 200\n";

const GRANULAR: &str = "pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity";

/// Runs the 3-D deck with `pair` and `newton` in both programs and compares thermo and the stress dump; with
/// `threads`, sablier also runs it on that many threads (the parallel pass forced), which must give the same bytes.
fn check_3d(pair: &str, newton: &str, threads: Option<&str>) {
    let deck = DECK_3D.replace("NEWTON", newton).replace("PAIR", pair);
    let runs = run_both_with(&[], &deck, &[], &[("SABLIER_POOL", "parallel")]);
    assert_same_thermo(&runs, 15);
    let snaps = runs.agree("d.txt", Tolerance::Bytes);
    if let Some(n) = threads {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.deck"), &deck).unwrap();
        let mut cmd = sablier();
        cmd.env("SABLIER_POOL", "parallel");
        let o = run_in(cmd, dir.path(), "in.deck", &["--threads", n]);
        assert!(o.status.success(), "{}", text(&o));
        assert_eq!(thermo_rows(&o), thermo_rows(&runs.sablier_output), "thermo rows differ on {n} threads");
        let one = std::fs::read(runs.sablier.path().join("d.txt")).unwrap();
        assert!(std::fs::read(dir.path().join("d.txt")).unwrap() == one, "the stress dump differs on {n} threads");
    }
    // The shear terms are there: a test of zeros would say little.
    let shear: f64 = snaps.iter().map(|s| s.column("c_s[4]").unwrap().iter().map(|x| x.abs()).sum::<f64>()).sum();
    assert!(shear > 1.0, "the packing has no shear stress to compare");
}

#[test]
fn pressure_tensor_and_stress_atom_newton_off_agree_with_lmp() {
    check_3d(GRANULAR, "off", None);
}

#[test]
fn pressure_tensor_and_stress_atom_newton_on_three_threads_agree_with_lmp() {
    // The ghosts' per-atom virial goes back to their atoms in the forces' order; the global sum is the threads'.
    check_3d(GRANULAR, "on", Some("3"));
}

#[test]
fn gran_hooke_fdotr_tensor_newton_on_agrees_with_lmp() {
    // gran/hooke's global virial is Σ F·x over atoms and ghosts (virial_fdotr_compute), its per-atom one the pairs'.
    check_3d("pair_style gran/hooke 2e5 NULL 5.7 NULL 0.5 0\npair_coeff * *", "on", None);
}

#[test]
fn pressure_tensor_2d_agrees_with_lmp() {
    // In 2-D ComputePressure sums xx and yy over the area and gives xy, with zz, xz, yz zero.
    let deck = "units lj\natom_style sphere\ndimension 2\nboundary p fm p\nnewton off\ncomm_modify vel yes\n\
        region box block 0 10 0 12 -0.5 0.5 units box\ncreate_box 1 box\nlattice sq 1.0\n\
        region fill block 0 10 1 5 -0.5 0.5 units box\ncreate_atoms 1 region fill\nset type 1 diameter 1.02\n\
        pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
        fix 1 all nve/sphere\nfix g all gravity 10.0 vector 0 -1 0\n\
        fix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 yplane 0 NULL shear x 0.3\nfix 2 all enforce2d\n\
        timestep 1e-3\nvelocity all create 0.5 777\ncompute t all temp\ncompute p1 all pressure t\n\
        compute s all stress/atom t\ncompute rs all reduce sum c_s[1] c_s[2] c_s[3] c_s[4]\nthermo 100\n\
        thermo_style custom step press pxx pyy pzz pxy pxz pyz c_p1[1] c_p1[4] c_rs[1] c_rs[2] c_rs[3] c_rs[4]\n\
        thermo_modify format float %.17g\ndump d all custom 200 d.txt id c_s[*]\ndump_modify d format float %.17g sort id\nrun 600\n";
    let runs = run_both_with(&[], deck, &[], &[]);
    assert_same_thermo(&runs, 8);
    runs.agree("d.txt", Tolerance::Bytes);
}

#[test]
fn pressure_and_fix_modify_errors_are_lammps_errors() {
    let head = "units lj\natom_style sphere\nboundary p p f\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\ncreate_atoms 1 single 1 1 1\n\
        pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_nohistory 1 0.5\ngroup one id 1\ncompute t all temp\n\
        fix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 zplane 0 NULL\n";
    assert_refused_like_lmp(
        head,
        &[
            ("compute p one pressure t\n", "Compute pressure must use group all"),
            ("compute p all pressure NULL\n", "Compute pressure requires temperature ID to include kinetic energy"),
            ("compute p all pressure NULL ke\n", "Compute pressure requires temperature ID to include kinetic energy"),
            ("compute p all pressure nope\n", "Could not find compute pressure temperature ID"),
            ("compute k all ke\ncompute p all pressure k\n", "Compute pressure temperature ID does not compute temperature"),
            ("compute p all pressure t wrong\n", "Illegal compute pressure command"),
            ("compute s all stress/atom nope\n", "Could not find compute stress/atom temperature ID"),
            ("compute s all stress/atom t wrong\n", "Illegal compute stress/atom command"),
            ("fix_modify w virial yes\n", "Illegal fix_modify command"),
            ("fix_modify w energy yes\n", "Illegal fix_modify command"),
            ("fix_modify w respa 1\n", "Illegal fix_modify command"),
            ("fix_modify nope virial no\n", "Could not find fix_modify ID"),
            ("thermo_style custom step temp\nthermo_modify press thermo_press\n", "Thermo style does not use press"),
            ("compute p all pressure t\nthermo_style custom step pxx\nthermo_modify press t\n", "Thermo_modify pressure ID does not compute pressure"),
            ("thermo_modify press nope\n", "Could not find thermo_modify pressure ID"),
        ],
    );
}

#[test]
fn thermo_modify_press_then_temp_and_formulas_between_runs_agree_with_lmp() {
    // `thermo_modify press p3` makes thermo's press and pxx ... that compute; a later `thermo_modify temp t` changes
    // p3's own temperature (Thermo::modify_params resets the pressure's id_temp). Between runs, pxx and press are
    // the last thermo line's (the values of its invocation), a new thermo_style's pressure is another compute.
    let head = DECK_3D.replace("NEWTON", "off").replace("PAIR", GRANULAR);
    let head = &head[..head.find("thermo_style").unwrap()];
    let deck = format!(
        "{head}thermo_style custom step temp press pxx pyy pxy c_p3 c_p3[2]\nthermo_modify format float %.17g press p3\n\
         thermo_modify temp t\nrun 300\nvariable a equal pxx\nvariable b equal pyz+press\nprint \"A $a B $b\"\n\
         thermo_style custom step press pxy\nthermo_modify format float %.17g\nrun 0\nprint \"C $(pxz:%.17g)\"\n"
    );
    let runs = run_both_with(&[], &deck, &[], &[]);
    assert_same_thermo(&runs, 6);
    let printed = |o: &std::process::Output| String::from_utf8_lossy(&o.stdout).lines().filter(|l| l.starts_with("A ") || l.starts_with("C ")).map(str::to_string).collect::<Vec<_>>();
    let ours = printed(&runs.sablier_output);
    assert_eq!(ours.len(), 2, "{ours:?}");
    if let Some((_, lmp)) = &runs.lmp {
        assert_eq!(ours, printed(lmp));
    }
}
