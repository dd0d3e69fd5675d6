//! fix nph/sphere against the real `lmp`: the barostat's styles (iso, aniso, couple, single components with their
//! deviatoric stress, tri) on a 3-D periodic box of grains, on a 2-D triclinic one with enforce2d (and with fix
//! deform's shear, the combination of LAMMPS's multi/in.granular), on a tilted 3-D box, and a flip the barostat
//! makes at a re-neighboring; LAMMPS's refusals of its arguments.
//!
//! Decks are under tests/decks/nph. Every comparison is byte for byte (dumps at %.17g sorted by id, thermo at %.17g
//! with the box and the pressure tensor): FixNH is deterministic and sablier performs its IEEE operations in its
//! order (the chain, the cell's half-steps, the remaps through fractional coordinates), so no tolerance is needed.
//! When `lmp` is not on PATH the tests pass with a note, unless SABLIER_REQUIRE_LMP is set.

mod common;

use common::differential::{run_both, same_dumps_and_thermo};

fn deck(name: &str) -> String {
    std::fs::read_to_string(common::root().join("tests/decks/nph").join(name)).expect("deck")
}

/// `deck` with the barostat's arguments in place of BAROSTAT and `lines` after the fix.
fn with(deck: &str, barostat: &str, lines: &str) -> String {
    deck.replace("nph/sphere BAROSTAT", &format!("nph/sphere {barostat}\n{lines}"))
}

/// The dump and every thermo row (box, pressure tensor) agree with lmp's byte for byte over 400 steps; returns
/// sablier's screen text.
fn same(d: &str) -> String {
    same_rows(d, 9)
}

/// `same` for a deck that prints `rows` thermo rows.
fn same_rows(d: &str, rows: usize) -> String {
    let runs = run_both(&[], d, &[]);
    same_dumps_and_thermo(&runs, &["dump.out"], rows)
}

/// The 3-D box's last thermo row, as numbers.
fn last_row(screen: &str) -> Vec<f64> {
    let rows: Vec<&str> = screen.lines().filter(|l| common::is_thermo_row(l)).collect();
    rows.last().map(|r| r.split_whitespace().map(|w| w.parse().unwrap()).collect()).unwrap_or_default()
}

/// The styles of the barostat on 64 grains in a periodic box: iso (one cell variable, its three-thermostat chain,
/// drag), aniso, aniso with x and y coupled and no chain nor MTK terms, x y z apart (a deviatoric target, its
/// reference cell reset every 100 steps, two chain loops), iso about a fixed point with one thermostat, and ptemp.
/// The box must change (the targets differ from the initial pressure), so a barostat that did nothing would fail.
#[test]
fn barostat_styles_on_a_periodic_box() {
    let d = deck("periodic3d.in");
    for spec in [
        "iso 0.0 1.0 10.0 drag 1.0",
        "aniso 0.0 1.0 10.0 drag 1.0",
        "aniso 0.5 0.5 5.0 couple xy pchain 0 mtk no",
        "x 0.2 0.2 5.0 y 0.5 0.5 5.0 z 0.1 1.0 5.0 nreset 100 ploop 2",
        "iso 0.3 0.3 5.0 dilate all fixedpoint 0 0 0 pchain 1",
        "iso 0.3 0.3 5.0 ptemp 0.2",
    ] {
        let ours = same(&with(&d, spec, ""));
        let row = last_row(&ours);
        // step atoms ke vol ...: the volume moved off 64.
        assert!(row.len() > 3 && (row[3] - 64.0).abs() > 1e-3, "{spec}: {ours}");
    }
}

/// 2-D (enforce2d, a triclinic box with a large grain among small ones, as multi/in.granular): iso couples x and
/// y only; iso under fix deform's xy erate (the example's combination, with neighbor bin); tri with `disc`
/// (inertia 0.5 in the spin half-kicks, temp/sphere keeping 0.4), which moves the xy tilt; aniso with the xy
/// component on its own (deviatoric) and no tilt scaling.
#[test]
fn two_d_barostat_with_and_without_shear() {
    let d = deck("plane2d.in");
    for (spec, deform) in [
        ("iso 0.0 1.0 10.0 drag 1.0", ""),
        ("iso 0.0 1.0 10.0 drag 1.0", "fix 3 all deform 1 xy erate 1e-3"),
        ("tri 0.2 0.2 1.0 disc", ""),
        ("aniso 0.2 0.2 1.0 xy 0.0 0.0 1.0 scalexy no", ""),
    ] {
        let ours = same(&d.replace("DEFORM", deform).replace("nph/sphere BAROSTAT", &format!("nph/sphere {spec}")));
        let row = last_row(&ours);
        assert!(row.len() > 3 && (row[3] - 288.0).abs() > 1.0, "{spec}: {ours}");
    }
}

/// A tilted 3-D box: tri moves all three tilts with the lengths (time-symmetric updates reading the lengths from
/// before the half-step); and aniso beside a fix deform driving xy past 0.6 box lengths with `flip no`, so the
/// barostat's own pre_exchange flips the box at a re-neighboring (images, wrap, the round trip through fractional
/// coordinates), seen as xy going from 2.2 to -1.56.
#[test]
fn tilted_box_and_the_barostat_flip() {
    let d = deck("periodic3d.in").replace("create_atoms 1 box\n", "create_atoms 1 box\nchange_box all triclinic xy final 0.1 xz final -0.2 yz final 0.15\n");
    same(&with(&d, "tri 0.3 0.3 5.0", ""));
    let ours = same(&with(&d, "aniso 0.3 0.3 5.0", "fix 2 all deform 1 xy erate 1.5 flip no"));
    let row = last_row(&ours);
    // step atoms ke vol lx ly lz xy: flipped back by one x length.
    assert!(row.len() > 7 && row[7] < -1.0, "{ours}");
}

/// LAMMPS's refusals: a thermostat on nph/sphere, z in 2-D, tilt components on an orthogonal box, a zero period,
/// fix deform on a barostatted component (at the run, Domain::init's check coming before FixNH's), and a box at
/// rest without ptemp.
#[test]
fn refused_like_lmp() {
    let head = "units lj\natom_style sphere\nlattice sc 1.0\nregion box block 0 3 0 3 0 3\ncreate_box 1 box\ncreate_atoms 1 box\n\
                comm_modify vel yes\npair_style granular\npair_coeff * * hooke 1000.0 50.0 tangential linear_history 800.0 1.0 0.5\n";
    common::assert_refused_like_lmp(
        head,
        &[
            ("fix 1 all nph/sphere temp 1.0 1.0 1.0 iso 0 0 1\n", "Temperature control can not be used with fix nph/sphere"),
            ("fix 1 all nph/sphere xy 0 0 1\n", "Can not specify Pxy/Pxz/Pyz in fix nvt/npt/nph with non-triclinic box"),
            ("fix 1 all nph/sphere iso 0 0 0.0\n", "Fix nvt/npt/nph damping parameters must be > 0.0"),
            ("fix 1 all nph/sphere drag 1.0\n", "Pressure control must be used with fix nph/sphere"),
            ("fix 1 all nph/sphere aniso 0 0 1 couple xyz x 0 1 1\n", "Invalid fix nvt/npt/nph pressure settings"),
            ("fix 1 all nph/sphere iso 0 0 1\nrun 1\n", "Current temperature too close to zero, consider using ptemp setting"),
            ("velocity all create 1.0 4928\nfix 1 all nph/sphere x 0 0 1\nfix 2 all deform 1 x scale 0.9\nrun 1\n", "Must not have multiple fixes change box parameter x"),
            // FixNH::modify_param's and init's checks of the computes fix_modify names.
            ("fix 1 all nph/sphere iso 0 0 1\nfix_modify 1 temp nosuch\n", "Could not find fix_modify temperature ID"),
            ("fix 1 all nph/sphere iso 0 0 1\nfix_modify 1 temp thermo_press\n", "Fix_modify temperature ID does not compute temperature"),
            ("fix 1 all nph/sphere iso 0 0 1\ncompute p all pressure thermo_temp\nfix_modify 1 temp p\n", "Fix_modify temperature ID does not compute temperature"),
            ("fix 1 all nph/sphere iso 0 0 1\nfix_modify 1 press nosuch\n", "Could not find fix_modify pressure ID"),
            ("fix 1 all nph/sphere iso 0 0 1\nfix_modify 1 press thermo_temp\n", "Fix_modify pressure ID does not compute pressure"),
            ("fix 1 all nph/sphere iso 0 0 1\nfix_modify 1 temp\n", "Illegal fix_modify command"),
            ("velocity all create 1.0 4928\nfix 1 all nph/sphere iso 0 0 1\ncompute t all temp\nfix_modify 1 temp t\nuncompute t\nrun 1\n", "Could not find compute pressure temperature ID"),
        ],
    );
    let two_d = "units lj\natom_style sphere\ndimension 2\nlattice sq 1.0\nregion box block 0 3 0 3 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 box\n";
    common::assert_refused_like_lmp(two_d, &[("fix 1 all nph/sphere z 0 0 1\n", "Invalid fix nvt/npt/nph command for a 2d simulation")]);
}

/// What sablier does not have, each a located error naming the word: `update dipole` (point dipoles, which its
/// atoms do not carry), fix_modify temp with a velocity-biased temperature (FixNH would take the bias off around
/// its half-kicks), a fix_modify press whose temperature is not the barostat's (LAMMPS's pressure then reuses
/// whatever that temperature last computed at the step, which hangs on the outputs' order), fix box/relax and
/// minimize (no energy minimization).
#[test]
fn unsupported_settings_are_located_errors() {
    let head = "units lj\natom_style sphere\nlattice sc 1.0\nregion box block 0 3 0 3 0 3\ncreate_box 1 box\ncreate_atoms 1 box\n";
    for (line, at, words) in [
        ("fix 1 all nph/sphere iso 0 0 1 update dipole\n", "in.deck:7:39", "update dipole"),
        ("fix 1 all nph/sphere iso 0 0 1\nregion r block 0 2 0 2 0 2\ncompute t all temp/region r\nfix_modify 1 temp t\n", "in.deck:10:19", "a temperature with a velocity bias"),
        ("velocity all create 1.0 4928\nfix 1 all nph/sphere iso 0 0 1\ncompute p all pressure thermo_temp\nfix_modify 1 press p\nrun 1\n", "in.deck:11:1", "is not the barostat's (1_temp)"),
        ("fix 1 all box/relax iso 0.0\n", "in.deck:7:11", "no energy minimization"),
        ("minimize 0 0 10 10\n", "in.deck:7:1", "no energy minimization"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.deck"), format!("{head}{line}")).unwrap();
        let o = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
        let t = common::text(&o);
        assert_eq!(o.status.code(), Some(1), "{t}");
        assert!(t.contains(words) && t.contains(at) && !t.contains("panicked"), "{line}: {t}");
    }
}

/// `fix_modify 1 temp|press` (FixNH::modify_param): the barostat reads the named computes, on the 3-D box (iso and
/// aniso) and on the sheared 2-D one. A temp/sphere on group all is the fix's own temperature (the same bytes as
/// without fix_modify); compute temp (no spin), a temperature on half the grains (LAMMPS's group warning, which
/// sablier prints too), extra/dof 0, dynamic/dof, a pressure of the virial alone, and thermo's own computes each
/// move the box otherwise, so a barostat that ignored fix_modify would fail.
#[test]
fn fix_modify_temp_and_press() {
    let d3 = deck("periodic3d.in").replace("run 400", "run 200");
    let vol = |screen: &str| last_row(screen)[3];
    for spec in ["iso 0.0 1.0 10.0 drag 1.0", "aniso 0.0 1.0 10.0 drag 1.0"] {
        let own = vol(&same_rows(&with(&d3, spec, ""), 5));
        let same_as_own = vol(&same_rows(&with(&d3, spec, "compute t all temp/sphere\nfix_modify 1 temp t"), 5));
        assert_eq!(same_as_own, own, "{spec}: temp/sphere on all is the barostat's own temperature");
        for lines in [
            "compute t all temp\nfix_modify 1 temp t",
            "group low id <= 32\ncompute t low temp/sphere\nfix_modify 1 temp t",
            "compute t all temp\ncompute_modify t extra/dof 0\ncompute p all pressure t\nfix_modify 1 temp t press p",
            "compute t all temp\ncompute p all pressure t virial\nfix_modify 1 press p temp t",
            "fix_modify 1 temp thermo_temp press thermo_press",
        ] {
            let ours = same_rows(&with(&d3, spec, lines), 5);
            assert_ne!(vol(&ours), own, "{spec} with {lines}: the volume did not change");
            assert_eq!(ours.contains("Temperature for fix modify is not for group all"), lines.contains("low"), "{lines}: {ours}");
        }
    }
    let d2 = deck("plane2d.in").replace("run 400", "run 200");
    for (spec, deform, lines) in [
        ("iso 0.0 1.0 10.0 drag 1.0", "fix 3 all deform 1 xy erate 1e-3", "compute t all temp\ncompute p all pressure t\nfix_modify 1 temp t press p"),
        ("tri 0.2 0.2 1.0 disc", "", "compute t all temp\nfix_modify 1 temp t"),
        ("aniso 0.2 0.2 1.0", "", "compute t all temp/sphere\ncompute_modify t dynamic/dof yes\nfix_modify 1 temp t"),
    ] {
        same_rows(&d2.replace("DEFORM", deform).replace("nph/sphere BAROSTAT", &format!("nph/sphere {spec}\n{lines}")), 5);
    }
}

/// The deck with its `run 400` split in two runs of 200: FixNH::setup at the second run recomputes the masses
/// and the chain's accelerations from the state it kept; lmp and sablier agree byte for byte across the boundary
/// (dumps at 200 from both runs' setups, thermo at every 50th step).
#[test]
fn two_runs_in_a_row() {
    let d = deck("periodic3d.in").replace("run 400", "run 200\nrun 200");
    for spec in ["iso 0.0 1.0 10.0 drag 1.0", "x 0.2 0.2 5.0 y 0.5 0.5 5.0 z 0.1 1.0 5.0 nreset 100"] {
        // Five rows from each run (its setup's and every 50th step's).
        same_rows(&with(&d, spec, ""), 10);
    }
}

/// write_restart after 200 steps, then a deck that reads it and defines the barostat again with the same ID, must
/// end with the bytes of the two runs in one deck (sablier's promise for its restart files): the file carries
/// FixNH's global state (`pack_restart_data`: cell variables, reference volume and temperature, the chain, the
/// deviatoric target's reference cell). With another fix ID the state is not claimed and the run differs, so the
/// comparison does see a state left behind.
#[test]
fn restart_carries_the_barostat() {
    // The fixed point is given: its default is the box's centre when the fix is defined, which the second deck's
    // box (grown for 200 steps) has elsewhere in its last bits, as in LAMMPS.
    let spec = "x 0.2 0.2 5.0 y 0.5 0.5 5.0 z 0.1 1.0 5.0 fixedpoint 2.0 2.0 2.0";
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let per_step = |d: &str| d.replace("dump.out", "dump.*.txt");
    let d = per_step(&with(&deck("periodic3d.in"), spec, ""));
    std::fs::create_dir(p.join("whole")).unwrap();
    std::fs::write(p.join("whole/in.deck"), d.replace("run 400", "run 200\nrun 200")).unwrap();
    let o = common::run_in(common::sablier(), &p.join("whole"), "in.deck", &[]);
    assert!(o.status.success(), "{}", common::text(&o));
    std::fs::create_dir(p.join("split")).unwrap();
    std::fs::write(p.join("split/in.first"), d.replace("run 400", "run 200\nwrite_restart r.bin")).unwrap();
    let o = common::run_in(common::sablier(), &p.join("split"), "in.first", &[]);
    assert!(o.status.success(), "{}", common::text(&o));
    // What LAMMPS does not keep in a restart file (communication, neighbor settings, fixes, outputs) is given again.
    let tail = |id: &str| {
        format!(
            "read_restart r.bin\ncomm_modify vel yes\nneighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes\nfix {id} all nph/sphere {spec}\n\
             thermo_style custom step atoms ke vol lx ly lz press pxx pyy pzz\nthermo_modify format float %.17g\nthermo 50\n\
             dump d all custom 50 dump.*.txt id x y z vx vy vz omegax omegay omegaz fx fy fz\ndump_modify d format float %.17g sort id\nrun 200\n"
        )
    };
    let step_400 = |sub: &str| std::fs::read_to_string(p.join(sub).join("dump.400.txt")).unwrap();
    std::fs::write(p.join("split/in.second"), tail("1")).unwrap();
    let o = common::run_in(common::sablier(), &p.join("split"), "in.second", &[]);
    let t = common::text(&o);
    assert!(o.status.success() && t.contains("Resetting global fix info from restart file:\n  fix style: nph/sphere, fix ID: 1"), "{t}");
    for step in [250, 400] {
        let name = format!("dump.{step}.txt");
        let (a, b) = (std::fs::read(p.join("whole").join(&name)).unwrap(), std::fs::read(p.join("split").join(&name)).unwrap());
        assert!(a == b, "{name} differs after the restart");
    }
    std::fs::write(p.join("split/in.other"), tail("2")).unwrap();
    let o = common::run_in(common::sablier(), &p.join("split"), "in.other", &[]);
    let t = common::text(&o);
    assert!(o.status.success() && t.contains("Unused restart file global fix info:\n  fix style: nph/sphere, fix ID: 1"), "{t}");
    assert_ne!(step_400("whole"), step_400("split"), "a barostat started afresh gave the same step 400");
}

/// LAMMPS's multi/in.granular (3290 grains in a triclinic 2-D box: the barostat beside enforce2d and fix deform's
/// xy erate, the combination of Debian's example), run as shipped but for three changes: 200 steps instead of
/// 2000 with thermo every 20 at %.17g and a dump, and bin lists for its `neighbor 1 multi` lines (lmp's multi lists
/// order the pairs otherwise, so its virial sums round differently in the last bit). Byte for byte.
#[test]
fn multi_granular_example_with_bin_lists() {
    let path = std::path::Path::new("/usr/share/lammps/examples/multi/in.granular");
    let Ok(text) = std::fs::read_to_string(path) else {
        assert!(std::env::var_os("SABLIER_REQUIRE_LMP").is_none(), "{} is missing: install lammps-examples", path.display());
        eprintln!("note: {} is not installed, skipped", path.display());
        return;
    };
    let mut d = String::new();
    for line in text.lines() {
        let first = line.split_whitespace().next().unwrap_or("");
        d += match first {
            "neighbor" => "neighbor 1 bin",
            "neigh_modify" => "neigh_modify delay 0",
            "comm_modify" => "comm_modify vel yes",
            "thermo" => "thermo 20\nthermo_modify format float %.17g",
            "run" => "dump d all custom 100 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\ndump_modify d format float %.17g sort id\nrun 200",
            _ => line,
        };
        d += "\n";
    }
    assert!(d.contains("nph/sphere iso 0.0 1.0 10.0 drag 1.0") && d.contains("run 200"), "{d}");
    let runs = run_both(&[], &d, &[]);
    let ours = same_dumps_and_thermo(&runs, &["dump.out"], 11);
    let row = last_row(&ours);
    // step temp epair etotal press vol: the area grew from 7200.
    assert!(row.len() > 5 && row[5] > 7201.0, "{ours}");
}
