//! The computes against lmp, bit for bit: the temperatures (temp with extra/dof and dynamic/dof, temp/sphere with
//! `dof rotate` and a temp/region bias, temp/region), `thermo_modify temp` (temp, ke and press from a user
//! temperature), the per-atom computes (ke/atom, erotate/sphere/atom, pe/atom, every property/atom attribute,
//! contact/atom, coord/atom with type ranges) in dump columns next to atom-style variables (which read per-atom computes too), and reduce /
//! reduce/region over any mix of them (several inputs, `[*]` and the ranges `[i*j]`, `replace`). Two types of spheres, 108, falling
//! onto a granular floor in a box periodic across, 1000 steps: thermo rows at %.17g and dumps at %.17g must be the
//! same bytes. Then the shipped granregion.box example's first run (temp, c_1, c_2, press with poured atoms and
//! dynamic dof), and gran/hooke's F·r pressure under `newton on` through periodic images.

mod common;

use common::differential::{assert_same_thermo, run_both, Tolerance};

const PACKING: &str = "units lj\natom_style sphere\nboundary p p fm\nnewton off\ncomm_modify vel yes\n\
region box block 0 6 0 6 0 12 units box\ncreate_box 2 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\n\
create_atoms 1 region fill\nset type 1 diameter 0.9\nset group all type/fraction 2 0.3 4242\nset type 2 diameter 0.7\n\
pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
fix 1 all nve/sphere\nfix g all gravity 10.0 vector 0 0 -1\nfix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 zplane 0 NULL\n\
timestep 1e-3\nvelocity all create 0.5 777\n";

const COMPUTES: &str = "region mid block 0 6 0 6 0 2 units box\n\
compute t all temp\ncompute ts all temp/sphere\ncompute tr all temp/sphere dof rotate\ncompute treg all temp/region mid\n\
compute tsb all temp/sphere bias treg\ncompute_modify t dynamic/dof yes extra/dof 1\n\
variable vz2 atom vz*vz\ncompute ka all ke/atom\ncompute ea all erotate/sphere/atom\ncompute pa all pe/atom\n\
compute pr all property/atom id type mass radius diameter x y z xu yu zu ix iy iz vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz xs\n\
compute r1 all property/atom radius\ncompute ca all contact/atom\ncompute co all coord/atom cutoff 0.9 1 2 *\n\
compute co1 all coord/atom cutoff 0.85\ncompute s1 all reduce sum c_ka c_ea c_ca c_co[1] c_co[2] c_co[3] v_vz2\n\
compute s2 all reduce max c_ka z vz replace 2 1 replace 3 1\ncompute s3 all reduce/region mid ave c_pr[6] c_pr[7] c_pr[8]\n\
compute s4 all reduce min c_co1\ncompute s5 all reduce sumsq c_pr[*]\ncompute s6 all reduce avesq vx\n\
compute s7 all reduce max c_pr[6*8] c_co[*2] c_pr[27*]\n\
variable tv equal c_t+c_ts[2]\nvariable zr atom z+c_r1*c_pr[4]+c_ka\n";

#[test]
fn temperatures_per_atom_computes_and_reductions_agree_with_lmp() {
    let deck = format!(
        "{PACKING}{COMPUTES}thermo 100\n\
         thermo_style custom step atoms temp c_t c_ts c_tr c_treg c_tsb c_ts[1] c_ts[4] c_t[3] c_s1[1] c_s1[2] c_s1[3] c_s1[4] c_s1[5] c_s1[6] c_s1[7] \
         c_s2[1] c_s2[2] c_s2[3] c_s3[1] c_s3[3] c_s4 c_s5[6] c_s5[20] c_s6 c_s7[1] c_s7[3] c_s7[5] c_s7[6] c_s7[2*4] c_t[*] v_tv press ke\n\
         thermo_modify format float %.17g temp ts\n\
         dump d all custom 200 d.txt id c_ka c_ea c_pa c_pr[*] c_r1 c_ca c_co[*] c_co1 v_vz2 v_zr c_pr[6*8] c_co[2*] c_co[*1]\ndump_modify d format float %.17g sort id\nrun 1000\n"
    );
    let runs = run_both(&[], &deck, &[]);
    assert_same_thermo(&runs, 12);
    let snaps = runs.agree("d.txt", Tolerance::Bytes);
    // The spheres fall into contact: the counts are not all zero (the comparison would say little otherwise).
    let total = |name: &str| snaps.iter().map(|s| s.column(name).unwrap().iter().sum::<f64>()).sum::<f64>();
    assert!(total("c_ca") > 20.0, "too few contacts to test contact/atom");
    assert!(total("c_co[3]") > 100.0, "too few neighbours to test coord/atom");
    // The ranges of `utils::expand_args` (compute reduce, dump custom and thermo_style custom expand them):
    // out of bounds or empty, in LAMMPS's words.
    common::assert_refused_like_lmp(
        &format!("{PACKING}{COMPUTES}"),
        &[
            ("compute r all reduce sum c_co[*4]\n", "Numeric index 4 is out of bounds (1-3)"),
            ("compute r all reduce sum c_co[3*2]\n", "Numeric index 3 is out of bounds (1-2)"),
            ("dump d all custom 10 d.txt id c_pr[0*]\n", "Invalid range string: 0*"),
            ("dump d all custom 10 d.txt id c_co[2*9]\n", "Numeric index 9 is out of bounds (1-3)"),
            ("thermo_style custom step c_t[*7]\n", "Numeric index 7 is out of bounds (1-6)"),
        ],
    );
}

/// LAMMPS's own example, cut to its first run (1500 of its 5000 steps): fix pour adds atoms, so temp (thermo_temp
/// with dynamic/dof), c_1 (temp, dynamic/dof) and c_2 (temp/sphere, dynamic/dof) change their dof as atoms
/// arrive; press is gran/hooke's F·r virial (pair_style hybrid with one sub-style, newton on).
#[test]
fn granregion_box_first_run_agrees_with_lmp() {
    let path = std::path::Path::new("/usr/share/lammps/examples/granregion/in.granregion.box");
    let Ok(text) = std::fs::read_to_string(path) else {
        assert!(std::env::var_os("SABLIER_REQUIRE_LMP").is_none(), "{} is missing (apt-get install lammps-examples)", path.display());
        return;
    };
    let first = text.find("\nrun").expect("the example has a run");
    let deck = format!("{}\nthermo_modify format float %.17g\nrun 1500\n", &text[..first]);
    let runs = run_both(&[], &deck, &[]);
    assert_same_thermo(&runs, 16);
}

/// gran/hooke with `newton on` in a periodic box: LAMMPS's global virial is Σ f·x over owned and ghost atoms
/// (`virial_fdotr_compute`), not the pairwise tally sablier uses for the history styles; the pairwise sum was 1 ulp
/// off at step 50 of this deck.
#[test]
fn gran_hooke_pressure_is_lammps_f_dot_r_virial() {
    let deck = PACKING.replace("newton off", "newton on").replace(
        "pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity",
        "pair_style gran/hooke 2e5 NULL 5.7 NULL 0.5 1\npair_coeff * *",
    ) + "thermo 10\nthermo_style custom step atoms temp press ke\nthermo_modify format float %.17g\nrun 300\n";
    let runs = run_both(&[], &deck, &[]);
    assert_same_thermo(&runs, 31);
}

/// Computes in formulas between runs give the value of their last invocation, at the last step (a `velocity`
/// after the run does not change it); `c_ID[i]` of a global vector,
/// reduce of an atom-style variable. The `P` lines printed by both programs must be the same.
#[test]
fn computes_in_formulas_between_runs_agree_with_lmp() {
    let deck = format!(
        "{PACKING}compute t all temp\ncompute ts all temp/sphere\ncompute ka all ke/atom\ncompute s all reduce max c_ka vz\n\
         variable a atom c_ka*2\ncompute s2 all reduce sum v_a\nthermo_style custom step c_t c_ts[3] c_s[2] c_s2\n\
         thermo_modify format float %.17g\nrun 20\n\
         print \"P $(c_t:%.17g) $(c_ts[3]:%.17g) $(c_s[2]:%.17g) $(c_s2:%.17g)\"\n\
         velocity all set 0 0 0\nprint \"P $(c_t:%.17g)\"\n"
    );
    let runs = run_both(&[], &deck, &[]);
    let prints = |o: &std::process::Output| String::from_utf8_lossy(&o.stdout).lines().filter(|l| l.starts_with("P ")).map(str::to_string).collect::<Vec<_>>();
    let ours = prints(&runs.sablier_output);
    assert_eq!(ours.len(), 2, "{ours:?}");
    if let Some((_, lmp)) = &runs.lmp {
        assert_eq!(ours, prints(lmp));
    }
}
