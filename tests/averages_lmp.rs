//! The fixes that average or watch, against lmp: fix ave/time (scalars, vectors, `mode vector`, `ave one |
//! running | window`, `start`, `off`, titles, fix inputs), fix halt (`error soft | continue | hard`, `message`),
//! thermo's `f_ID` / `f_ID[I]` columns, `f_` references in formulas, `cpuremain` and `part`. The deck: 75 spheres
//! of two sizes dropped into a box closed by granular walls on five sides, settling under gravity for 1000 steps.
//! Every average is a sum of values LAMMPS prints from the same arithmetic, added in the same order and divided
//! by the same count, so files written with %.17g and thermo rows must be the same bytes.

mod common;

use common::differential::{assert_same_thermo, run_both, thermo_rows, Tolerance};

const BOX: &str = "units lj\natom_style sphere\nboundary f f fm\nnewton off\ncomm_modify vel yes\n\
region box block 0 6 0 6 0 12 units box\ncreate_box 2 box\nlattice sc 1.0\nregion fill block 0.5 5.5 0.5 5.5 1 3.5\n\
create_atoms 1 region fill\nset type 1 diameter 0.9\nset group all type/fraction 2 0.3 4242\nset type 2 diameter 0.7\n\
pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
fix 1 all nve/sphere\nfix g all gravity 10.0 vector 0 0 -1\n\
fix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 zplane 0 NULL\n\
fix wx all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 xplane 0 6\n\
fix wy all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 yplane 0 6\n\
timestep 1e-3\nvelocity all create 0.5 777\n\
compute t all temp\ncompute ts all temp/sphere\ncompute ka all ke/atom\ncompute s all reduce sum c_ka\n\
variable k equal ke\nvariable zm equal xcm(all,z)\n";

const AVERAGES: &str = "fix a1 all ave/time 10 5 100 c_t c_ts[1] v_k file a1.txt format \" %.17g\"\n\
fix a2 all ave/time 10 5 100 c_t v_zm ave running file a2.txt format \" %.17g\" title1 \"# my title\" title2 \"# columns\"\n\
fix a3 all ave/time 20 3 100 c_ts v_zm c_s ave window 3 start 200 off 2 file a3.txt format \" %.17g\"\n\
fix a4 all ave/time 100 1 100 c_ts mode vector file a4.txt format \" %.17g\" title3 \"# row temp\"\n\
fix a5 all ave/time 100 2 200 f_a1[1] f_a2[2] f_a3[3] file a5.txt format \" %.17g\"\n\
fix a6 all ave/time 100 1 100 f_a4 ave window 2 mode vector file a6.txt format \" %.17g\"\n\
fix a7 all ave/time 50 1 100 v_k\n\
fix a8 all ave/time 100 1 100 c_ts mode vector ave running overwrite file a8.txt\n\
variable fa equal f_a1[2]+f_a3[1]+f_a7\n";

#[test]
fn ave_time_files_and_thermo_columns_agree_with_lmp() {
    let deck = format!(
        "{BOX}{AVERAGES}thermo 100\n\
         thermo_style custom step ke f_a1[1] f_a1[2] f_a1[3] f_a2[1] f_a2[2] f_a3[2] f_a4[3] f_a6[6] f_a7 v_fa part\n\
         thermo_modify format float %.17g\nrun 1000\nrun 500\n"
    );
    let runs = run_both(&[], &deck, &[]);
    for f in ["a1.txt", "a2.txt", "a3.txt", "a4.txt", "a5.txt", "a6.txt"] {
        let text = runs.same_text(f);
        // Each file has rows beyond its header (an empty average would agree trivially).
        assert!(text.lines().filter(|l| !l.starts_with('#')).count() >= 7, "{f}:\n{text}");
    }
    // `overwrite`: the header and the last output only.
    assert_eq!(runs.same_text("a8.txt").lines().count(), 3 + 7);
    assert_same_thermo(&runs, 18);
    // The averages are not zero once each has published (a3 starts at step 200).
    let rows = thermo_rows(&runs.sablier_output);
    let row: Vec<f64> = rows[4].split_whitespace().map(|w| w.parse().unwrap()).collect();
    assert!(row[2..12].iter().all(|&x| x != 0.0), "{}", rows[4]);
}

/// `thermo_modify norm yes` divides the extensive inputs' averages (ke through a variable is intensive, c_s a
/// reduce sum is extensive) by the atom count, as `Thermo::compute_fix` does.
#[test]
fn extensive_fix_columns_are_normalised_like_lmp() {
    let deck = format!(
        "{BOX}fix a all ave/time 10 5 100 c_s v_k c_t\nthermo 100\nthermo_style custom step ke f_a[1] f_a[2] f_a[3]\n\
         thermo_modify format float %.17g norm yes\nrun 500\n"
    );
    assert_same_thermo(&run_both(&[], &deck, &[]), 7);
}

/// cpuremain is 0 on a run's first and last rows (no time left at the last step) and a non-negative estimate
/// between; its value depends on the clock, so only those rows are compared with lmp.
#[test]
fn cpuremain_is_zero_at_the_ends_of_a_run() {
    let deck = format!("{BOX}thermo 100\nthermo_style custom step cpuremain part atoms ke temp\nthermo_modify format float %.17g\nrun 300\n");
    let runs = run_both(&[], &deck, &[]);
    let rows = thermo_rows(&runs.sablier_output);
    assert_eq!(rows[0], "Step CPULeft Part Atoms KinEng Temp ");
    let cols = |r: &str| r.split_whitespace().map(|w| w.parse::<f64>().unwrap()).collect::<Vec<_>>();
    assert_eq!(cols(&rows[1])[..3], [0.0, 0.0, 0.0]);
    assert_eq!(cols(&rows[4])[..3], [300.0, 0.0, 0.0]);
    assert!(rows[2..4].iter().all(|r| cols(r)[1] >= 0.0), "{rows:?}");
    if let Some((_, lmp)) = &runs.lmp {
        let theirs = thermo_rows(lmp);
        assert_eq!((&theirs[0], &theirs[1], &theirs[4]), (&rows[0], &rows[1], &rows[4]));
    }
}

/// The screen lines both programs print about a halt: the thermo rows, the halt message, the prints.
fn halt_lines(o: &std::process::Output) -> Vec<String> {
    let keep = |l: &str| l.starts_with("Step") || common::is_thermo_row(l) || l.starts_with("Fix halt") || l.starts_with("after") || l.contains("ERROR");
    // LAMMPS appends its source location to the message.
    let text = common::text(o);
    text.lines().filter(|l| keep(l)).map(|l| l.split(" (src/").next().unwrap().trim_start_matches("ERROR: ").to_string()).collect()
}

/// fix halt: `error continue` stops one run and lets the next run, `message no` prints nothing, `error soft`
/// stops the run and skips every later one (LAMMPS forces its timer's timeout). The halt comes between thermo
/// rows, so the stopped run prints no last row.
#[test]
fn fix_halt_stops_runs_like_lmp() {
    let deck = format!(
        "{BOX}fix a1 all ave/time 10 5 100 v_k\nthermo 100\nthermo_style custom step ke v_zm f_a1\nthermo_modify format float %.17g\n\
         fix h1 all halt 50 v_zm < 1.95 error continue message no\nrun 1000\nprint \"after $(step)\"\n\
         fix h1 all halt 50 v_zm < 1.7 error continue\nrun 1000\nprint \"after $(step)\"\n\
         fix h1 all halt 50 v_zm < 1.5 error soft\nrun 1000\nprint \"after $(step)\"\nrun 100\nprint \"after $(step)\"\n"
    );
    let runs = run_both(&[], &deck, &[]);
    let ours = halt_lines(&runs.sablier_output);
    assert!(ours.iter().filter(|l| l.starts_with("Fix halt condition for fix-id h1 met on step")).count() == 2, "{ours:#?}");
    assert!(ours.iter().filter(|l| l.starts_with("after")).count() == 4, "{ours:#?}");
    if let Some((_, lmp)) = &runs.lmp {
        assert_eq!(ours, halt_lines(lmp));
    }
}

/// `error hard` stops the program with the halt message as its error.
#[test]
fn fix_halt_error_hard_stops_like_lmp() {
    let dir = tempfile::tempdir().unwrap();
    let deck = format!("{BOX}thermo 100\nfix h1 all halt 20 v_k > 0.9 error hard\nrun 1000\nprint \"after $(step)\"\n");
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let o = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
    assert_eq!(o.status.code(), Some(1), "{}", common::text(&o));
    let ours: Vec<String> = halt_lines(&o).into_iter().filter(|l| l.contains("Fix halt")).collect();
    assert!(!ours.is_empty() && !common::text(&o).contains("after"), "{}", common::text(&o));
    if common::lmp_available() {
        let l = common::run_in(common::lmp(), dir.path(), "in.deck", &[]);
        let theirs: Vec<String> = halt_lines(&l).into_iter().filter(|l| l.contains("Fix halt")).collect();
        assert_eq!(ours[0], theirs[0]);
    }
}

/// Decks LAMMPS refuses, refused with its words.
#[test]
fn bad_averages_are_refused_like_lmp() {
    common::assert_refused_like_lmp(
        BOX,
        &[
            ("fix a all ave/time 10 5 100\nrun 1\n", "Illegal fix ave/time command"),
            ("fix a all ave/time 10 5 101 v_k\nrun 1\n", "Illegal fix ave/time command"),
            ("fix a all ave/time 10 20 100 v_k\nrun 1\n", "Illegal fix ave/time command"),
            ("fix a all ave/time 10 5 100 c_nope\nrun 1\n", "Compute ID for fix ave/time does not exist"),
            ("fix a all ave/time 10 5 100 c_ts[7]\nrun 1\n", "Fix ave/time compute vector is accessed out-of-range"),
            ("fix a all ave/time 10 5 100 c_ka\nrun 1\n", "Fix ave/time compute does not calculate a scalar"),
            ("fix a all ave/time 10 5 100 v_k v_zm off 3\nrun 1\n", "Invalid fix ave/time off column"),
            ("fix a all ave/time 10 5 100 v_k\nfix b all ave/time 10 2 100 f_a\nrun 1\n", "Fix for fix ave/time not computed at compatible time"),
            ("fix a all ave/time 10 5 100 v_k\nthermo 50\nthermo_style custom step f_a\nrun 1\n", "Thermo and fix not computed at compatible times"),
            ("fix a all ave/time 10 5 100 v_k\nthermo_style custom step f_a[2]\nrun 1\n", "Thermo fix does not compute vector"),
            ("fix a all ave/time 10 5 100 v_k v_zm\nthermo_style custom step f_a[3]\nrun 1\n", "Thermo fix vector is accessed out-of-range"),
            ("fix a all ave/time 10 5 100 v_k\nvariable b equal f_a\nthermo 10\nthermo_style custom step v_b\nrun 20\n", "Fix in variable not computed at a compatible time"),
            ("fix h all halt 10 v_nope < 1\nrun 1\n", "Could not find fix halt variable name"),
            ("fix h all halt 10 v_k <> 1\nrun 1\n", "Invalid fix halt operator"),
        ],
    );
}

/// fix ave/atom (attributes, a per-atom compute and its `[*]` columns, an atom-style variable, another fix's
/// column; a group) and fix store/state (stored once at definition and setup, or every N steps; attributes,
/// computes, fixes), read back by each other and by a dump across two runs. Sums of the same values in the same
/// order divided by the same count: the dump at %.17g must be lmp's bytes.
#[test]
fn ave_atom_and_store_state_dumps_agree_with_lmp() {
    let deck = format!(
        "{BOX}compute pr all property/atom xu vz omegax\ngroup small type 2\nvariable zz atom z*z+vx\n\
         fix s0 all store/state 0 x y z c_ka v_zz id type xs zu ix radius\n\
         fix aa all ave/atom 10 5 100 x vz c_ka c_pr[*] v_zz f_s0[3]\nfix ab small ave/atom 20 1 100 fz\n\
         fix s1 small store/state 100 xu vx f_aa[2] c_pr[3] c_ka\nfix s2 all store/state 200 f_ab\n\
         dump d all custom 100 d.txt id f_s0[*] f_aa[*] f_ab f_s1[1] f_s1[2] f_s1[3] f_s1[4] f_s1[5] f_s2\n\
         dump_modify d format float %.17g sort id\nthermo 100\nrun 500\nrun 300\n"
    );
    let runs = run_both(&[], &deck, &[]);
    let snaps = runs.agree("d.txt", Tolerance::Bytes);
    // Steps 0 to 800 every 100; the second run's setup at step 500 writes no second snapshot.
    assert_eq!(snaps.len(), 9);
    // The averages move: the last snapshot's mean height differs from the stored initial one.
    let last = snaps.last().unwrap();
    let (z0, z) = (last.column("f_s0[3]").unwrap(), last.column("f_aa[1]").unwrap());
    assert!(z0.iter().zip(z).any(|(a, b)| a != b), "f_aa[1] never moved");
}

#[test]
fn bad_per_atom_fixes_are_refused_like_lmp() {
    common::assert_refused_like_lmp(
        BOX,
        &[
            ("fix a all ave/atom 10 5 100\nrun 1\n", "Illegal fix ave/atom command"),
            ("fix a all ave/atom 10 5 100 omegax\nrun 1\n", "Illegal fix ave/atom command"),
            ("fix a all ave/atom 10 5 100 c_t\nrun 1\n", "Fix ave/atom compute does not calculate per-atom values"),
            ("fix a all ave/atom 10 5 100 v_k\nrun 1\n", "Fix ave/atom variable is not atom-style variable"),
            ("fix a all ave/atom 10 5 100 x\nfix b all ave/atom 10 1 10 f_a\nrun 1\n", "Fix for fix ave/atom not computed at compatible time"),
            ("fix a all store/state -1 x\nrun 1\n", "Illegal fix store/state command"),
            ("fix a all store/state 0 q\nrun 1\n", "Fix store/state for atom property that isn't allocated"),
            ("fix a all store/state 0 x y\ndump d all custom 10 d.txt id f_a\nrun 1\n", "Dump custom fix a does not compute per-atom vector"),
            ("fix a all ave/atom 10 5 100 x\ndump d all custom 10 d.txt id f_a\nrun 1\n", "Dump custom and fix not computed at compatible times"),
        ],
    );
}

/// fix ave/histo: per-atom inputs (an attribute, a per-atom compute and its column, an atom-style variable; a
/// group), global scalars and a global vector, `ave one | running | window`, `beyond ignore | end | extra`,
/// `start`, `overwrite`, titles; the files at %g and the fix's vector and array in thermo at %.17g. Counts are
/// sums of ones, the minimum and maximum are values as computed: both programs must write the same bytes.
#[test]
fn ave_histo_files_and_columns_agree_with_lmp() {
    let deck = format!(
        "{BOX}compute pr all property/atom vz radius\nvariable h atom z*2\ngroup small type 2\n\
         fix h1 all ave/histo 10 5 100 0 6 12 z mode vector file h1.txt\n\
         fix h2 small ave/histo 20 2 100 -3 3 10 vz c_ka c_pr[1] v_h mode vector ave running beyond end file h2.txt\n\
         fix h3 all ave/histo 10 10 100 0 3 6 c_t c_ts[1] v_k v_zm ave window 2 beyond extra file h3.txt title1 \"# t\" start 200\n\
         fix h4 all ave/histo 100 1 100 0 40 4 c_ts mode vector file h4.txt overwrite ave running\n\
         fix h5 all ave/histo 10 5 100 0 1 5 c_ka kind peratom mode vector file h5.txt\n\
         thermo 100\nthermo_style custom step ke f_h1[1] f_h1[2] f_h1[3] f_h1[4] f_h2[3] f_h3[1][2] f_h3[2][3] f_h3[8][1] f_h2[10][2] f_h5[3][3]\n\
         thermo_modify format float %.17g\nrun 500\nrun 200\n"
    );
    let runs = run_both(&[], &deck, &[]);
    for f in ["h1.txt", "h2.txt", "h3.txt", "h4.txt", "h5.txt"] {
        let text = runs.same_text(f);
        assert!(text.lines().filter(|l| !l.starts_with('#')).count() >= 5, "{f}:\n{text}");
    }
    assert_same_thermo(&runs, 9);
}

/// c_thermo_temp, c_thermo_press and c_thermo_pe (the computes LAMMPS defines with the box) as fix ave/histo
/// inputs: scalars, vector elements, `[*]` expanded to the six elements, and whole vectors in `mode vector`.
/// The same values counted in the same bins: lmp's bytes.
#[test]
fn thermo_computes_in_histograms_agree_with_lmp() {
    let deck = format!(
        "{BOX}fix h1 all ave/histo 10 5 100 0 1 5 c_thermo_temp c_thermo_press[2] c_thermo_pe file h1.txt\n\
         fix h2 all ave/histo 10 5 100 -1 1 5 c_thermo_press c_thermo_temp mode vector file h2.txt\n\
         fix h3 all ave/histo 10 5 100 -1 1 5 c_thermo_press[*] ave running file h3.txt\n\
         run 300\n"
    );
    let runs = run_both(&[], &deck, &[]);
    for (f, counts) in [("h1.txt", "100 5 13 2 "), ("h2.txt", "100 5 33 27 "), ("h3.txt", "100 5 27 3 ")] {
        let text = runs.same_text(f);
        // 3, 12 and 6 values in each of 5 samples: the totals prove every input was read.
        assert!(text.lines().any(|l| l.starts_with(counts)), "{f}:\n{text}");
    }
}

/// fix ave/histo/weight: per-atom values weighted by a per-atom compute, by a velocity (which LAMMPS also counts
/// on its own with weight one), an atom-style variable by another (LAMMPS's shared scratch vector makes the
/// value its own weight), global scalars weighted by a compute or an equal-style variable, a column of a
/// property/atom by another, a global vector by itself; `ave running | window`, `beyond end | extra`, a group.
/// Weighted sums added in the same order: the files at %g and the fix's columns at %.17g must be lmp's bytes.
#[test]
fn weighted_histograms_agree_with_lmp() {
    let deck = format!(
        "{BOX}compute pr all property/atom vz radius\ncompute k all ke\nvariable h atom z*2\nvariable q atom vx\ngroup small type 2\n\
         fix w1 all ave/histo/weight 10 5 100 0 6 12 z c_ka mode vector file w1.txt\n\
         fix w2 small ave/histo/weight 20 2 100 -3 3 10 vz vx mode vector ave running beyond end file w2.txt\n\
         fix w3 all ave/histo/weight 10 5 100 0 6 6 v_h v_q mode vector beyond extra file w3.txt\n\
         fix w4 all ave/histo/weight 10 10 100 0 150 6 c_k v_k file w4.txt\n\
         fix w5 all ave/histo/weight 10 5 100 0 3 6 v_zm v_k ave window 2 file w5.txt\n\
         fix w6 all ave/histo/weight 10 5 100 0 3 6 c_pr[1] c_pr[2] mode vector file w6.txt\n\
         fix w7 all ave/histo/weight 10 5 100 -1 1 6 c_t c_t mode vector file w7.txt\n\
         fix w8 all ave/histo/weight 10 5 100 0 6 6 z v_q mode vector file w8.txt\n\
         thermo 100\nthermo_style custom step ke f_w1[1] f_w1[2] f_w2[3][2] f_w4[2] f_w5[1]\nthermo_modify format float %.17g\nrun 300\n"
    );
    let runs = run_both(&[], &deck, &[]);
    for f in ["w1.txt", "w2.txt", "w3.txt", "w4.txt", "w5.txt", "w6.txt", "w7.txt", "w8.txt"] {
        let text = runs.same_text(f);
        // Weighted totals are sums of weights, not counts: some output's total is neither 0 nor a whole number.
        let totals: Vec<f64> = text.lines().filter(|l| !l.starts_with('#') && l.split_whitespace().count() == 6).map(|l| l.split_whitespace().nth(2).unwrap().parse().unwrap()).collect();
        assert!(totals.len() == 3 && totals.iter().any(|t| *t != 0.0 && t.fract() != 0.0), "{f}:\n{text}");
    }
    assert_same_thermo(&runs, 5);
}

/// Local inputs (`kind local`, or a local compute's own kind): compute pair/local columns (the distance alone,
/// and the force from the pair style's `single()`), property/local's atom IDs expanded by `[*]`, a weighted
/// histogram of distances by forces; then the same in a box periodic in x and y, where the pairs across the
/// boundary read the ghosts' velocities of the step's communication as a dump local does. Counts of the same
/// values: lmp's bytes.
#[test]
fn local_histograms_agree_with_lmp() {
    let fixes = "compute pl all pair/local dist force p4\ncompute pd all pair/local dist\ncompute pp all property/local patom1 patom2\n\
         fix l1 all ave/histo 10 5 100 0.5 1.0 10 c_pd mode vector file l1.txt\n\
         fix l2 all ave/histo 10 5 100 0 50 10 c_pl[2] c_pl[1] kind local mode vector ave running file l2.txt\n\
         fix l3 all ave/histo 10 5 100 0 80 8 c_pp[*] mode vector beyond extra file l3.txt\n\
         fix l4 all ave/histo/weight 10 5 100 0.5 1.0 5 c_pl[1] c_pl[2] mode vector file l4.txt\n\
         fix l5 all ave/histo 10 5 100 0 1 5 c_pl[*] mode vector file l5.txt\n\
         thermo 100\nthermo_style custom step ke f_l1[1] f_l2[2][2] f_l4[1]\nthermo_modify format float %.17g\nrun 300\n";
    let periodic: String = BOX.replace("boundary f f fm", "boundary p p fm").lines().filter(|l| !l.contains("xplane") && !l.contains("yplane")).map(|l| format!("{l}\n")).collect();
    for head in [BOX.to_string(), periodic] {
        let runs = run_both(&[], &format!("{head}{fixes}"), &[]);
        for f in ["l1.txt", "l2.txt", "l3.txt", "l4.txt", "l5.txt"] {
            let text = runs.same_text(f);
            // Pairs in contact at every output: no output's total is 0.
            let totals: Vec<f64> = text.lines().filter(|l| !l.starts_with('#') && l.split_whitespace().count() == 6).map(|l| l.split_whitespace().nth(2).unwrap().parse().unwrap()).collect();
            assert!(totals.len() == 3 && totals.iter().all(|t| *t > 0.0), "{f}:\n{text}");
        }
        assert_same_thermo(&runs, 5);
    }
}

/// A fix's global vector or array column in fix ave/histo `mode vector`: LAMMPS reads `size_vector` values even
/// for an array column (fix ave/histo's 4, not its bins), and its loop over them reuses the inputs' counter, so
/// the inputs after it are skipped. Both quirks reproduced: the files are lmp's bytes, and the first totals
/// count only the fix's values (4 and 6 here, where reading every input would give 14 and 18).
#[test]
fn fix_vectors_in_histograms_follow_lmp() {
    let deck = format!(
        "{BOX}fix h1 all ave/histo 10 1 10 0 1 8 c_ka mode vector\nfix ha all ave/time 10 1 10 c_t mode vector\n\
         fix h2 all ave/histo 10 1 100 -1 10 5 f_h1[2] c_t mode vector file q2.txt\n\
         fix h3 all ave/histo 10 1 100 -1 10 5 f_ha c_t c_t mode vector file q3.txt\nrun 100\n"
    );
    let runs = run_both(&[], &deck, &[]);
    for (f, head) in [("q2.txt", "0 5 4 0 "), ("q3.txt", "0 5 2 4 ")] {
        let text = runs.same_text(f);
        assert!(text.lines().nth(3).is_some_and(|l| l.starts_with(head)), "{f}:\n{text}");
    }
}

#[test]
fn bad_histograms_are_refused_like_lmp() {
    common::assert_refused_like_lmp(
        BOX,
        &[
            ("fix h all ave/histo 10 5 100 0 1 5\nrun 1\n", "Illegal fix ave/histo command"),
            ("fix h all ave/histo 10 5 100 0 1 5 mode vector\nrun 1\n", "No values in fix ave/histo command"),
            ("fix h all ave/histo 10 5 100 0 1 5 z\nrun 1\n", "Fix ave/histo cannot input per-atom values in scalar mode"),
            ("fix h all ave/histo 10 5 100 0 1 5 z v_k mode vector\nrun 1\n", "Fix ave/histo input kind is invalid"),
            ("fix h all ave/histo 10 5 100 0 1 5 c_nope\nrun 1\n", "Fix ave/histo input is invalid compute"),
            ("fix h all ave/histo 10 5 100 0 1 5 c_ts[9]\nrun 1\n", "Fix ave/histo compute vector is accessed out-of-range"),
            ("fix hw all ave/histo/weight 10 5 100 0 1 5 c_t v_k\nrun 1\n", "Fix ave/histo/weight value and weight vector lengths do not match"),
            ("fix hw all ave/histo/weight 10 5 100 0 1 5 c_t[*] v_k\nrun 1\n", "Illegal fix ave/histo/weight command"),
            ("fix a all ave/time 10 1 10 c_t mode vector\nfix hw all ave/histo/weight 10 1 10 0 1 5 f_a f_a mode vector\nrun 1\n", "Fix ave/histo/weight option not yet supported"),
            ("compute pd all pair/local dist\nfix h all ave/histo 10 5 100 0 1 5 c_pd\nrun 1\n", "Fix ave/histo cannot input local values in scalar mode"),
            ("compute pl all pair/local dist force\nfix h all ave/histo 10 5 100 0 1 5 c_pl mode vector\nrun 1\n", "Fix ave/histo compute does not calculate a local vector"),
            ("compute pd all pair/local dist\nfix h all ave/histo 10 5 100 0 1 5 c_pd[1] mode vector\nrun 1\n", "Fix ave/histo compute does not calculate a local array"),
            ("compute pl all pair/local dist force\nfix h all ave/histo 10 5 100 0 1 5 c_pl[3] mode vector\nrun 1\n", "Fix ave/histo compute array is accessed out-of-range"),
            ("fix h all ave/histo 10 5 100 0 1 5 z kind local mode vector\nrun 1\n", "Fix ave/histo input kind is invalid"),
            ("fix h all ave/histo 10 5 100 0 1 5 c_thermo_pe[1]\nrun 1\n", "Fix ave/histo compute does not calculate a global vector"),
            ("fix h all ave/histo 10 5 100 0 1 5 c_thermo_press[7]\nrun 1\n", "Fix ave/histo compute vector is accessed out-of-range"),
            ("fix h all ave/histo 10 5 100 0 1 5 c_thermo_temp kind peratom\nrun 1\n", "Fix ave/histo input kind is invalid"),
            ("fix h all ave/histo 10 5 100 0 1 5 c_thermo_press[*7]\nrun 1\n", "Numeric index 7 is out of bounds (1-6)"),
            ("compute cc all chunk/atom bin/1d z lower 0.5\nfix c all ave/chunk 10 5 100 cc c_thermo_temp\nrun 1\n", "Fix ave/chunk compute does not calculate per-atom values"),
        ],
    );
}

/// Per-atom fixes in atom-style variables (`f_ID`, `f_ID[I]`), reduced to a thermo column at %.17g.
#[test]
fn per_atom_fixes_in_atom_variables_agree_with_lmp() {
    let deck = format!(
        "{BOX}fix s0 all store/state 0 z vz\nfix a all ave/atom 10 1 10 vz\nvariable q atom f_s0[1]*2+f_a-f_s0[2]\n\
         compute r all reduce sum v_q\nthermo 10\nthermo_style custom step c_r atoms ke temp\nthermo_modify format float %.17g\nrun 100\n"
    );
    assert_same_thermo(&run_both(&[], &deck, &[]), 12);
    common::assert_refused_like_lmp(
        BOX,
        &[
            ("fix s0 all store/state 0 z\nvariable b equal f_s0\nthermo_style custom step v_b\nrun 0\n", "Per-atom fix in equal-style variable formula"),
            ("fix a all ave/atom 10 5 100 vz\nvariable q atom f_a\ncompute r all reduce sum v_q\nthermo 10\nthermo_style custom step c_r\nrun 20\n", "Fix in variable not computed at compatible time"),
        ],
    );
}

/// A fix's per-atom values read by a reduction and by a chunk average: `compute reduce` of `f_ID`, `f_ID[N]` and
/// `f_ID[*]` (fix ave/atom, fix store/state; sum, max, ave) in thermo at %.17g, and `f_ID` of fix ave/atom as a
/// fix ave/chunk value over height bins. The reductions add the stored averages in atom order as LAMMPS does, so
/// the rows and the file must be lmp's bytes; then LAMMPS's refusals of fixes that give no per-atom values.
#[test]
fn fix_per_atom_values_in_reduce_and_ave_chunk_agree_with_lmp() {
    let deck = format!(
        "{BOX}fix aa all ave/atom 10 5 100 vz c_ka z\nfix s0 all store/state 0 z\nfix v1 all ave/atom 100 1 100 vx\n\
         compute r1 all reduce sum f_aa[2] f_s0\ncompute r2 all reduce max f_aa[*]\ncompute r3 all reduce ave f_v1\n\
         variable dz equal c_r2[3]-c_r1[2]/count(all)\n\
         compute ch all chunk/atom bin/1d z lower 1.0 units box\n\
         fix pc all ave/chunk 100 1 100 ch f_v1 f_aa[1] file pc.txt format \" %.17g\"\n\
         thermo_style custom step c_r1[1] c_r1[2] c_r2[1] c_r2[2] c_r2[3] c_r3 v_dz\nthermo_modify format float %.17g\n\
         thermo 100\nrun 600\n"
    );
    let runs = run_both(&[], &deck, &[]);
    assert_same_thermo(&runs, 8);
    let pc = runs.same_text("pc.txt");
    // The inputs move: the reduced kinetic energy average is not zero after the first epoch, and the chunk file
    // holds blocks with atoms in them.
    let rows = thermo_rows(&runs.sablier_output);
    assert!(rows.iter().skip(2).any(|r| r.split_whitespace().nth(1).is_some_and(|v| v.parse::<f64>().unwrap() != 0.0)), "{rows:?}");
    assert!(pc.lines().filter(|l| !l.starts_with('#')).count() > 6, "{pc}");
    common::assert_refused_like_lmp(
        BOX,
        &[
            ("compute r all reduce sum f_nope\n", "Fix ID for compute reduce does not exist"),
            ("fix a all ave/time 10 1 10 c_t\ncompute r all reduce sum f_a\n", "Compute reduce fix calculates global values"),
            ("fix a all ave/atom 10 1 10 x y\ncompute r all reduce sum f_a\n", "Compute reduce fix does not calculate a per-atom vector"),
            ("fix a all ave/atom 10 1 10 x\ncompute r all reduce sum f_a[1]\n", "Compute reduce fix does not calculate a per-atom array"),
            ("fix a all ave/atom 10 1 10 x y\ncompute r all reduce sum f_a[3]\n", "Compute reduce fix array is accessed out-of-range"),
            ("fix a all ave/atom 10 1 100 x\ncompute r all reduce sum f_a\nthermo_style custom step c_r\nthermo 10\nrun 10\n", "Fix used in compute reduce not computed at compatible time"),
            ("compute ch all chunk/atom bin/1d z lower 1.0\nfix c all ave/chunk 10 1 10 ch f_nope\n", "Fix ID for fix ave/chunk does not exist"),
            ("compute ch all chunk/atom bin/1d z lower 1.0\nfix a all ave/time 10 1 10 c_t\nfix c all ave/chunk 10 1 10 ch f_a\n", "Fix ave/chunk fix does not calculate per-atom values"),
            ("compute ch all chunk/atom bin/1d z lower 1.0\nfix a all ave/atom 10 1 10 x y\nfix c all ave/chunk 10 1 10 ch f_a\n", "Fix ave/chunk fix does not calculate a per-atom vector"),
            ("compute ch all chunk/atom bin/1d z lower 1.0\nfix a all ave/atom 10 1 10 x\nfix c all ave/chunk 10 1 10 ch f_a[1]\n", "Fix ave/chunk fix does not calculate a per-atom array"),
            ("compute ch all chunk/atom bin/1d z lower 1.0\nfix a all ave/atom 100 1 100 x\nfix c all ave/chunk 10 1 10 ch f_a\nrun 1\n", "Fix for fix ave/chunk not computed at compatible time"),
        ],
    );
}

/// `f_ID[*]` and `f_ID[i*]` as fix ave/chunk values, expanded to the fix's per-atom columns as
/// `utils::expand_args` does (the header names each column), then LAMMPS's refusals of a range beyond the columns
/// and of a fix whose `[*]` spans global-array columns. The chunk sums of the same values in the same order:
/// lmp's bytes.
#[test]
fn fix_wildcards_in_ave_chunk_agree_with_lmp() {
    let deck = format!(
        "{BOX}fix aa all ave/atom 10 5 100 vz c_ka z\nfix s2 all store/state 0 x y z\n\
         compute ch all chunk/atom bin/1d z lower 1.0 units box\n\
         fix pc all ave/chunk 100 1 100 ch f_aa[*] f_s2[2*] file pc.txt format \" %.17g\"\nrun 300\n"
    );
    let runs = run_both(&[], &deck, &[]);
    let pc = runs.same_text("pc.txt");
    assert!(pc.contains("f_aa[1] f_aa[2] f_aa[3] f_s2[2] f_s2[3]"), "{pc}");
    // After the first epoch the averaged kinetic energies (second column) are not all zero.
    assert!(pc.lines().filter(|l| l.split_whitespace().count() == 8).any(|l| l.split_whitespace().nth(4).is_some_and(|v| v.parse::<f64>().unwrap() != 0.0)), "{pc}");
    common::assert_refused_like_lmp(
        BOX,
        &[
            ("compute ch all chunk/atom bin/1d z lower 1.0\nfix s2 all store/state 0 x y z\nfix c all ave/chunk 100 1 100 ch f_s2[2*4]\n", "Numeric index 4 is out of bounds (1-3)"),
            ("compute ch all chunk/atom bin/1d z lower 1.0\nfix h all ave/histo 10 5 100 0 1 5 c_ka mode vector\nfix c all ave/chunk 100 1 100 ch f_h[*]\n", "Fix ave/chunk fix does not calculate per-atom values"),
        ],
    );
}

/// `fix store/state ... com yes`: the unwrapped coordinates relative to the group's centre of mass, stored at
/// the definition and every 100 steps, for all atoms and for a group (whose other atoms store 0), beside the
/// same without `com`. Group::xcm's sums in atom order, then one subtraction: the dump must be lmp's bytes.
#[test]
fn store_state_com_yes_agrees_with_lmp() {
    let deck = format!(
        "{BOX}group small type 2\nfix c0 all store/state 0 xu yu zu x com yes\nfix c1 small store/state 100 xu zu vz com yes\n\
         fix c2 small store/state 100 xu zu com no\n\
         dump d all custom 100 d.txt id f_c0[*] f_c1[*] f_c2[*]\ndump_modify d format float %.17g sort id\nrun 400\n"
    );
    let runs = run_both(&[], &deck, &[]);
    let snaps = runs.agree("d.txt", Tolerance::Bytes);
    assert_eq!(snaps.len(), 5);
    // The centre of mass is taken away: the relative heights of the group differ from the absolute ones, and
    // the all-atom relative x (f_c0[1]) differs from x (f_c0[4]).
    let last = snaps.last().unwrap();
    let (rel, abs) = (last.column("f_c1[2]").unwrap(), last.column("f_c2[2]").unwrap());
    assert!(rel.iter().zip(abs).any(|(r, a)| *a != 0.0 && r != a), "com yes changed nothing");
    let (xu, x) = (last.column("f_c0[1]").unwrap(), last.column("f_c0[4]").unwrap());
    assert!(xu.iter().zip(x).all(|(u, x)| u != x));
}
