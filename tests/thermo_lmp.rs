//! Output details against lmp: `thermo_modify norm` applies to the extensive thermo keywords (ke, etotal, pe,
//! ...) in equal-style variables and `$()` as in the columns, and a new `thermo_style` drops the earlier
//! thermo_modify settings with LAMMPS's warning (compared: thermo rows, printed lines and WARNING lines without
//! lmp's source location, byte for byte); `dump_modify first yes` writes a snapshot at the next run's setup.

mod common;

use common::*;

const HEAD: &str = "units lj\natom_style sphere\nboundary p p fm\nnewton off\ncomm_modify vel yes\nregion box block 0 6 0 6 0 12 units box\n\
                    create_box 1 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\ncreate_atoms 1 region fill\nset type 1 diameter 0.9\n\
                    pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
                    fix 1 all nve/sphere\ntimestep 1e-4\nvelocity all create 0.5 777\n";

/// The lines both programs must agree on: thermo rows (after a `Step` header), `P ...` prints and warnings.
fn compared(deck: &str, prog: std::process::Command) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), deck).unwrap();
    compared_in(dir.path(), prog)
}

/// `compared` for a deck already written as deck.in in `dir` (with the files it reads).
fn compared_in(dir: &std::path::Path, prog: std::process::Command) -> Vec<String> {
    let o = run_in(prog, dir, "deck.in", &[]);
    assert!(o.status.success(), "{}", text(&o));
    let mut out = Vec::new();
    let mut rows = false;
    for l in String::from_utf8_lossy(&o.stdout).lines() {
        if l.starts_with("Step") {
            rows = true;
            out.push(l.to_string());
        } else if l.starts_with("Loop time") {
            rows = false;
        } else if rows || l.starts_with("P ") {
            out.push(l.to_string());
        } else if let Some(w) = l.strip_prefix("WARNING: ") {
            out.push(format!("WARNING: {}", w.split(" (src/").next().unwrap()));
        }
    }
    out
}

#[test]
fn norm_reaches_keywords_in_formulas_and_a_new_style_resets_it() {
    if !lmp_available() {
        return;
    }
    let deck = format!(
        "{HEAD}variable k equal ke\nvariable e equal etotal\nthermo_style custom step ke v_k etotal v_e pe\nrun 20\n\
         print \"P $(ke) $(etotal:%.12g) ${{k}} $(pe)\"\nthermo_modify norm no\nrun 0\nprint \"P $(ke) $(etotal:%.12g) ${{k}}\"\n\
         thermo_modify format float %.10f\nthermo_style custom step ke v_k\nrun 0\nprint \"P $(ke) ${{k}}\"\n"
    );
    let (l, s) = (compared(&deck, lmp()), compared(&deck, sablier()));
    assert!(l.iter().filter(|x| x.starts_with("P ")).count() == 3 && l.iter().any(|x| x.starts_with("WARNING: New thermo_style")), "{l:#?}");
    assert_eq!(s, l);
}

/// `dump_modify first yes` on a dump defined at step 35 with N = 20: a snapshot at 35 (the next run's setup, not
/// a multiple of N), then 40, 60; a dump without it starts at its first multiple. Files compared with lmp's.
#[test]
fn dump_modify_first_writes_at_the_next_setup() {
    if !lmp_available() {
        return;
    }
    let deck = format!(
        "{HEAD}run 35\ndump b all custom 20 b.txt id z\ndump_modify b first yes sort id\nrun 10\nrun 10\n\
         dump c all custom 20 c.txt id z\ndump_modify c sort id\nrun 10\n"
    );
    let mut files = Vec::new();
    for prog in [lmp(), sablier()] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("deck.in"), &deck).unwrap();
        let o = run_in(prog, dir.path(), "deck.in", &[]);
        assert!(o.status.success(), "{}", text(&o));
        files.push(["b.txt", "c.txt"].map(|f| std::fs::read_to_string(dir.path().join(f)).unwrap()));
    }
    let first = files[0][0].lines().skip_while(|l| *l != "ITEM: TIMESTEP").nth(1);
    assert_eq!(first, Some("35"), "lmp's first snapshot");
    assert!(files[0] == files[1], "dumps differ from lmp's");
}

/// The run summary's list statistics and what follows them, with `check yes` and `check no` (then LAMMPS says
/// "Dangerous builds not checked"); no blank line after them.
#[test]
fn run_summary_lines_match_lmp() {
    if !lmp_available() {
        return;
    }
    for check in ["yes", "no"] {
        let deck = format!("{HEAD}neigh_modify check {check}\nrun 10\nprint \"P after\"\n");
        let lines = |prog| -> Vec<String> {
            let dir = tempfile::tempdir().unwrap();
            std::fs::write(dir.path().join("deck.in"), &deck).unwrap();
            let o = run_in(prog, dir.path(), "deck.in", &[]);
            assert!(o.status.success(), "{}", text(&o));
            let out = String::from_utf8_lossy(&o.stdout).into_owned();
            let from = out.find("Total # of neighbors").expect("list statistics");
            out[from..].lines().take(5).map(str::to_string).collect()
        };
        let (l, s) = (lines(lmp()), lines(sablier()));
        assert_eq!(l.last().map(|x| x.as_str()), Some("P after"), "{l:?}");
        assert_eq!(s, l, "check {check}");
    }
}

/// nve/sphere and a fix move on the same atoms: LAMMPS warns at every run while both are defined; so does sablier.
#[test]
fn atoms_integrated_twice_are_warned_about_at_each_run() {
    if !lmp_available() {
        return;
    }
    let deck = format!("{HEAD}variable z equal 0.0\nfix 3 all move variable NULL NULL v_z NULL NULL NULL\nrun 5\nrun 5\nunfix 3\nrun 5\n");
    let warnings = |prog| -> Vec<String> { compared(&deck, prog).into_iter().filter(|l| l.starts_with("WARNING")).collect() };
    let l = warnings(lmp());
    assert_eq!(l.len(), 2, "{l:?}");
    assert_eq!(warnings(sablier()), l);
}

/// Press while grains collide, at %.17g: the pair virial is tallied as LAMMPS's ev_tally_xyz with newton off (per
/// component, half per owned atom); a d·F sum per pair left Press 1-3 ulp off lmp's. A head-on oblique collision of
/// two spheres and a small periodic packing (pairs through images tally once per side).
#[test]
fn press_while_grains_collide_is_lmps() {
    if !lmp_available() {
        return;
    }
    let two = "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.two\n\
               pair_style granular\npair_coeff * * hooke 1e5 0.5 tangential linear_history 2e3 0.2 0.5\nfix 1 all nve/sphere\n\
               thermo_modify format float %.17g\nthermo 10\ntimestep 2e-5\nrun 800\n";
    let data = "two\n\n2 atoms\n2 atom types\n\n-0.5 0.5 xlo xhi\n-0.5 0.5 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n\
                1 1 0.2 1000 -0.13 0.01 0.003\n2 1 0.2 1000 0.07 0 0\n\nVelocities\n\n1 1 0 0 0 0 0\n2 -1 0 0 0 0 0\n";
    let packing = format!("{HEAD}fix 2 all gravity 1.0 vector 0.3 0.2 -1\nthermo_style custom step ke press\nthermo_modify format float %.17g\nthermo 100\nrun 2000\n");
    for deck in [two.to_string(), packing] {
        let rows = |prog| -> Vec<String> {
            let dir = tempfile::tempdir().unwrap();
            std::fs::write(dir.path().join("deck.in"), &deck).unwrap();
            std::fs::write(dir.path().join("data.two"), data).unwrap();
            compared_in(dir.path(), prog)
        };
        let l = rows(lmp());
        assert!(l.len() > 20, "{l:?}");
        assert_eq!(rows(sablier()), l);
    }
}

/// The virial is tallied only at the steps that read the pressure (LAMMPS's vflag): thermo steps, `fix print`
/// steps (here every 7, off the thermo steps) and the run's last step give lmp's Press to %.17g; a formula that
/// reads press at another step (a `fix move variable` evaluates its variables at every step) is LAMMPS's error.
#[test]
fn press_is_read_only_where_the_virial_was_tallied() {
    if !lmp_available() {
        return;
    }
    let deck = format!(
        "{HEAD}fix 2 all gravity 1.0 vector 0.3 0.2 -1\nvariable p equal press\n\
         fix 3 all print 7 \"P $(step) $(press:%.17g) ${{p}}\"\nthermo_style custom step press\nthermo_modify format float %.17g\n\
         thermo 50\nrun 123\n"
    );
    let l = compared(&deck, lmp());
    assert_eq!(l.iter().filter(|x| x.starts_with("P ")).count(), 18, "{l:#?}");
    assert_eq!(compared(&deck, sablier()), l);

    let moved = format!("{HEAD}variable p equal press\nvariable z equal 1e-9*v_p\nfix 2 all move variable NULL NULL v_z NULL NULL NULL\nrun 10\n");
    let error = |prog| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("deck.in"), &moved).unwrap();
        let o = run_in(prog, dir.path(), "deck.in", &[]);
        assert!(!o.status.success(), "{}", text(&o));
        text(&o)
    };
    assert!(error(lmp()).contains("ERROR: Virial was not tallied on needed timestep"));
    assert!(error(sablier()).contains("Virial was not tallied on needed timestep"));
}

/// Thermo keywords and `c_ID` in formulas between runs (`Thermo::evaluate_keyword`, `Variable::evaluate`): the
/// value of the compute's last invocation, so after a run the last thermo line's even once `velocity` has changed
/// the velocities (ke, temp, press, etotal, c_ID); LAMMPS's errors where thermo's compute was never set up for the
/// style (a new thermo_style, or before any run), was set up but not invoked at this step (write_data and
/// write_restart set it up anew), and for cpu. Each printed line and the ERROR text are lmp's.
#[test]
fn computes_between_runs_give_their_last_invocation() {
    if !lmp_available() {
        return;
    }
    let stale = format!(
        "{HEAD}compute k all ke\nthermo_style custom step temp press pe c_k\nthermo_modify format float %.17g\nrun 20\n\
         print \"P $(ke:%.17g) $(temp:%.17g) $(press:%.17g) $(etotal:%.17g) $(c_k:%.17g)\"\nvelocity all scale 2.0\n\
         print \"P $(ke:%.17g) $(temp:%.17g) $(press:%.17g) $(c_k:%.17g)\"\nrun 0\nprint \"P $(ke:%.17g) $(c_k:%.17g)\"\n"
    );
    let l = compared(&stale, lmp());
    assert_eq!(l.iter().filter(|x| x.starts_with("P ")).count(), 3, "{l:#?}");
    assert_eq!(compared(&stale, sablier()), l);
    let error = |deck: &str, prog| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("deck.in"), deck).unwrap();
        let o = run_in(prog, dir.path(), "deck.in", &[]);
        assert!(!o.status.success(), "{}", text(&o));
        let t = String::from_utf8_lossy(&o.stdout).into_owned();
        t.lines().find(|l| l.starts_with("ERROR")).map(|l| l.split(" (src/").next().unwrap().to_string()).unwrap_or_else(|| panic!("no ERROR line:\n{}", text(&o)))
    };
    for (deck, message) in [
        (format!("{HEAD}run 5\nthermo_style custom step\nprint \"$(ke)\"\n"), "Thermo keyword in variable requires thermo to use/init temp"),
        (format!("{HEAD}print \"$(temp)\"\n"), "Thermo keyword in variable requires thermo to use/init temp"),
        (format!("{HEAD}run 5\nthermo_style custom step press\nwrite_data after.data\nprint \"$(press)\"\n"), "Compute used in variable thermo keyword between runs is not current"),
        (format!("{HEAD}compute k all ke\nrun 5\nprint \"$(c_k)\"\n"), "Compute used in variable between runs is not current"),
        // write_restart runs lmp->init(), after which no compute counts as invoked.
        (format!("{HEAD}run 5\nwrite_restart r.bin\nprint \"$(temp)\"\n"), "Compute used in variable thermo keyword between runs is not current"),
        (format!("{HEAD}run 5\nprint \"$(cpu)\"\n"), "This variable thermo keyword cannot be used between runs"),
    ] {
        let l = error(&deck, lmp());
        assert!(l.contains(message), "lmp: {l}");
        assert!(error(&deck, sablier()).contains(message), "sablier, expected {message}");
    }
}

/// `comm_modify cutoff` shorter than the neighbor cutoff: LAMMPS takes the longer one and warns at every run's
/// setup ("Communication cutoff adjusted to 1.2", the radius sum plus the skin); a longer one passes silently.
#[test]
fn a_short_comm_cutoff_is_adjusted_with_lmps_warning() {
    if !lmp_available() {
        return;
    }
    for (cutoff, warned) in [("0.3", 2), ("5.0", 0)] {
        let deck = format!("{}run 5\nrun 0\n", HEAD.replace("comm_modify vel yes", &format!("comm_modify vel yes cutoff {cutoff}")));
        let l = compared(&deck, lmp());
        assert_eq!(l.iter().filter(|x| x.starts_with("WARNING: Communication cutoff adjusted to 1.2")).count(), warned, "{l:#?}");
        assert_eq!(compared(&deck, sablier()), l);
    }
}

/// The computes LAMMPS defines with every box, `c_thermo_temp`, `c_thermo_press` (and their vector elements) and
/// `c_thermo_pe`, in thermo columns and in formulas, before and after `thermo_modify temp`: in a thermo line they
/// share the `temp` / `press` / `pxx` ... / `pe` keywords' computes (so they follow `thermo_modify temp`), in a
/// formula `c_thermo_temp` stays the temperature of all atoms while `c_thermo_press` takes the new temperature.
/// Compared with lmp's rows at %.17g, and checked to tell the two temperatures apart.
#[test]
fn thermo_computes_by_id_are_lmps() {
    let deck = format!(
        "{HEAD}compute_modify thermo_temp dynamic/dof yes\ncompute tt all temp/sphere\n\
         variable t2 equal 2*c_thermo_temp\nvariable p1 equal c_thermo_press[1]+c_thermo_temp[4]\n\
         thermo_style custom step temp c_thermo_temp press c_thermo_press c_thermo_press[1] pxx c_thermo_press[4] c_thermo_temp[1] c_thermo_temp[6] c_thermo_pe v_t2 v_p1\n\
         thermo_modify format float %.17g\nthermo 100\nrun 300\nthermo_modify temp tt\nrun 200\n"
    );
    let ours = compared(&deck, sablier());
    let last: Vec<f64> = ours.last().unwrap().split_whitespace().map(|w| w.parse().unwrap()).collect();
    // After thermo_modify temp: the column c_thermo_temp is tt's temperature, the formula's is thermo_temp's.
    assert_eq!(last[1], last[2]);
    assert!((last[11] - 2.0 * last[1]).abs() > 1e-3 * last[11], "v_t2 = {} follows tt ({})", last[11], last[1]);
    assert!(ours.iter().filter(|l| l.starts_with("Step")).count() == 2 && ours.len() >= 8, "{ours:?}");
    if lmp_available() {
        assert_eq!(ours, compared(&deck, lmp()));
    }
    let bad = |line: &str| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("deck.in"), format!("{HEAD}{line}\nrun 0\n")).unwrap();
        text(&run_in(sablier(), dir.path(), "deck.in", &[]))
    };
    assert!(bad("thermo_style custom step c_thermo_pe[1]").contains("Thermo compute does not compute vector"));
    assert!(bad("thermo_style custom step c_thermo_press[7]").contains("Thermo compute vector is accessed out-of-range"));
}

/// The same computes as `fix ave/time` inputs, scalars and elements and (`mode vector`) whole, with their
/// files byte for byte lmp's.
#[test]
fn thermo_computes_feed_ave_time_as_in_lmp() {
    let deck = format!(
        "{HEAD}fix a all ave/time 10 5 100 c_thermo_temp c_thermo_press c_thermo_press[2] c_thermo_temp[3] c_thermo_pe file at.txt\n\
         fix v all ave/time 100 1 100 c_thermo_press mode vector file av.txt\nfix k all ave/time 100 1 100 c_thermo_temp mode vector file ak.txt\n\
         thermo_style custom step temp f_a[1] f_a[2]\nthermo_modify format float %.17g\nthermo 100\nrun 300\n"
    );
    let runs = common::differential::run_both(&[], &deck, &[]);
    let scalars = runs.same_text("at.txt");
    assert!(scalars.lines().filter(|l| !l.starts_with('#')).count() == 3, "{scalars}");
    let vectors = runs.same_text("av.txt");
    assert!(vectors.lines().filter(|l| !l.starts_with('#')).count() >= 3 * 7, "{vectors}");
    runs.same_text("ak.txt");
    // Mixing the intensive pressure tensor with the extensive kinetic one is LAMMPS's error too.
    let bad = format!("{HEAD}fix v all ave/time 100 1 100 c_thermo_press c_thermo_temp mode vector\nrun 0\n");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), bad).unwrap();
    assert!(text(&run_in(sablier(), dir.path(), "deck.in", &[])).contains("Fix ave/time cannot set output array intensive/extensive from these inputs"));
    common::differential::assert_same_thermo(&runs, 5);
}
