//! 2-d simulations against the real `lmp`: LAMMPS's own examples/pour/in.pour.2d (fix pour's 2-d insertion, fix
//! wall/gran xplane and yplane, 2-d gravity, fix enforce2d, thermo's area as `vol`), and a lattice of disks of our
//! own in a periodic 2-d box (lattice hex, sq2 and sq, velocity create, granular contacts through the x and y
//! images but never the z one, enforce2d, thermo temp/ke/press in 2-d with dof = 2N - 2).
//!
//! The dumps are written with `%.17g` and sorted by id, and must be byte-identical: every operation of a 2-d step
//! is LAMMPS's (the neighbor bins' single z layer keeps the order of each force sum). The thermo rows must be
//! identical text too. Without `lmp` on PATH the comparisons are skipped (unless SABLIER_REQUIRE_LMP is set).

mod common;

use common::differential::{run_both, Runs, Tolerance};
use common::{sablier, text};

/// The thermo rows (and the `Step` header) of a program's screen text.
fn thermo(o: &std::process::Output) -> Vec<String> {
    let t = String::from_utf8_lossy(&o.stdout);
    let mut rows = false;
    let mut out = Vec::new();
    for l in t.lines() {
        if l.trim_start().starts_with("Step") {
            rows = true;
        } else if l.starts_with("Loop time") {
            rows = false;
            continue;
        }
        if rows && !l.starts_with("WARNING") {
            out.push(l.split_whitespace().collect::<Vec<_>>().join(" "));
        }
    }
    out
}

/// Asserts that both programs printed the same thermo rows.
fn same_thermo(r: &Runs) -> Vec<String> {
    let ours = thermo(&r.sablier_output);
    if let Some((_, o)) = &r.lmp {
        assert_eq!(ours, thermo(o), "thermo rows differ (left sablier, right lmp)");
    }
    ours
}

/// examples/pour/in.pour.2d as LAMMPS ships it, with one change: its `run 25000` becomes a dump of every atom each
/// 1000 steps and `run 10000`. By then four insertions (224 + 224 + 221 + 217 disks: the last two short, "Less
/// insertions than requested") have fallen onto the floor and piled up, with 800 contacts (lmp's Neighs: 804),
/// deep ones (the stiffness is 4000: 0.64 of the smaller radius at the impacts) included. The whole 25000 steps
/// also agree byte for byte (3.9 s); the test keeps the first 10000 (~1.8 s in lmp).
#[test]
fn pour_2d_example_matches_lmp() {
    let example = std::path::Path::new("/usr/share/lammps/examples/pour/in.pour.2d");
    let Ok(original) = std::fs::read_to_string(example) else {
        assert!(std::env::var_os("SABLIER_REQUIRE_LMP").is_none(), "{} is missing (the lammps-examples package)", example.display());
        eprintln!("note: {} not found, test skipped", example.display());
        return;
    };
    let run = "run\t\t25000";
    assert!(original.contains(run), "the example's run line changed");
    let deck = original.replacen(
        run,
        "dump d all custom 1000 dump.2d id type x y z vx vy vz fx fy fz omegax omegay omegaz radius mass\n\
         dump_modify d sort id format float %.17g\nrun 10000",
        1,
    );
    let r = run_both(&[], &deck, &[]);
    let snaps = r.agree("dump.2d", Tolerance::Bytes);
    let rows = same_thermo(&r);
    // The 2-d insertion and thermo, independently of lmp: disks in the plane, vol is the box's area (100 x 50).
    let last = snaps.last().expect("snapshots");
    assert_eq!((last.step, last.natoms()), (10000, 886));
    assert!(last.column("z").unwrap().iter().all(|&z| z == 0.0) && last.column("vz").unwrap().iter().all(|&v| v == 0.0));
    assert!(rows.iter().skip(1).all(|r| r.ends_with(" 5000")), "{rows:?}");
    // The count per insertion is the slab's area over the largest disk's: 0.4 * 98 * 4.5 / (pi 0.5^2) = 224.
    assert!(String::from_utf8_lossy(&r.sablier_output.stdout).contains("Particle insertion: 224 every 3000 steps, 1000 by step 12001"));
}

/// 120 disks (two types: diameters 1 and 0.9, the second with a disk's mass from `set density/disc`) on the sites
/// of a 2-d lattice filling a periodic box, random velocities at T = 2, Hertz-Mindlin contacts with friction.
fn disks(lattice: &str, newton: &str, create: &str) -> String {
    format!(
        "dimension 2\natom_style sphere\nboundary p p p\nnewton {newton}\ncomm_modify vel yes\nlattice {lattice}\n\
         region box block 0 10 0 6 -0.5 0.5\ncreate_box 2 box\n{create}\nset type 2 diameter 0.9\nset type 2 density/disc 1.5\n\
         velocity all create 2.0 4928459 loop geom\n\
         pair_style granular\npair_coeff * * hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji\n\
         timestep 0.001\nfix 1 all nve/sphere\nfix 2 all enforce2d\ncompute rot all erotate/sphere\n\
         thermo_style custom step atoms temp ke c_rot vol press\nthermo_modify format float %.15g\nthermo 100\n\
         dump d all custom 100 dump.disks id type x y z vx vy vz fx fy fz omegax omegay omegaz radius mass\n\
         dump_modify d sort id format float %.17g\nrun 1000\n"
    )
}

/// A hexagonal lattice at reduced density 0.8 (lj: a = (2 / (sqrt(3) 0.8))^(1/2) = 1.2014, the box 12.01 x 12.49),
/// newton on and off: the dumps and the thermo rows (temp, ke, erotate/sphere, vol, press) byte-identical over
/// 1000 steps. The first row is checkable by hand: velocity create scales to T = 2 exactly with dof = 2N - 2 =
/// 238, ke (normalised by N in lj) = 0.5 x 238 x 2 / 120 = 1.98333, vol = the area 150 = 120 / 0.8.
#[test]
fn hex_lattice_disks_match_lmp() {
    for newton in ["on", "off"] {
        let r = run_both(&[], &disks("hex 0.8", newton, "create_atoms 1 box basis 2 2"), &[]);
        let snaps = r.agree("dump.disks", Tolerance::Bytes);
        let rows = same_thermo(&r);
        assert_eq!(rows[1], "0 120 2 1.98333333333333 0 150 1.58666666666667", "newton {newton}");
        // Contacts happened (the temperature fell through friction and damping) and stayed in the plane.
        let last = rows.last().unwrap();
        let t: f64 = last.split(' ').nth(2).unwrap().parse().unwrap();
        assert!(t < 0.5, "{last}");
        let s = snaps.last().unwrap();
        for c in ["z", "vz", "fz", "omegax", "omegay"] {
            assert!(s.column(c).unwrap().iter().all(|&v| v == 0.0), "{c} left the plane");
        }
        if newton == "on" {
            analyze_says_2d(&r);
        }
    }
}

/// `sablier analyze` of the disks' dump knows it for a 2-d one and gives area fractions: the lattice's, 60 disks
/// of diameter 1 and 60 of 0.9 over the area 150, is 60 pi (0.25 + 0.2025) / 150 = 0.5686; the bulk window of
/// the first snapshot (3 mean diameters in from the bottom and top rows) holds a few rows of it, so within 10 %.
fn analyze_says_2d(r: &Runs) {
    let dir = r.sablier.path();
    let o = sablier().current_dir(dir).args(["analyze", "dump.disks", "--types", "1,2", "--out", "an"]).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("2-d dump (every atom at one z, z periodic): heights are along y"), "{}", text(&o));
    let csv = std::fs::read_to_string(dir.join("an/summary.csv")).unwrap();
    let phi: f64 = csv.lines().nth(1).unwrap().split(',').nth(3).unwrap().parse().unwrap();
    let lattice = 60.0 * std::f64::consts::PI * (0.25 + 0.2025) / 150.0;
    assert!((phi / lattice - 1.0).abs() < 0.1, "phi {phi} vs the lattice's {lattice}");
}

/// The other 2-d lattices and a random fill: sq2 (two sites per cell) with `velocity ... loop all`, sq with
/// origin and spacing keywords, and `create_atoms random` (whose z is the box's middle, 0, after a z draw that is
/// thrown away): dumps byte-identical.
#[test]
fn sq2_sq_and_random_disks_match_lmp() {
    let cases = [
        disks("sq2 0.7", "on", "create_atoms 1 box basis 2 2").replace("loop geom", "loop all"),
        disks("sq 1.1 origin 0.5 0.5 0.0 spacing 1.0 1.0 1.0", "on", "create_atoms 1 box"),
        disks("sq 0.8", "off", "create_atoms 1 random 100 77 NULL\ncreate_atoms 2 random 20 78 NULL"),
    ];
    for deck in &cases {
        let r = run_both(&[], deck, &[]);
        r.agree("dump.disks", Tolerance::Bytes);
        same_thermo(&r);
    }
}

/// `sablier check` of LAMMPS's examples/multi/in.granular (a 2-d box of small and big disks) gets past its 2-d
/// set-up: `dimension 2`, `lattice sq 0.5`, the box and `create_atoms` raise no problem (before 2-d support the
/// first two did); what it reports today (change_box, neighbor multi, nph/sphere, deform) is from line 11 on.
#[test]
fn check_of_multi_granular_passes_its_2d_setup() {
    let deck = std::path::Path::new("/usr/share/lammps/examples/multi/in.granular");
    if !deck.exists() {
        assert!(std::env::var_os("SABLIER_REQUIRE_LMP").is_none(), "{} is missing (the lammps-examples package)", deck.display());
        return;
    }
    let o = common::sablier().arg("check").arg(deck).arg("--json").output().unwrap();
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", common::text(&o)));
    let problems = report["problems"].as_array().expect("a problem list");
    let early: Vec<&serde_json::Value> = problems.iter().filter(|p| p["line"].as_u64().unwrap_or(0) < 11).collect();
    assert!(early.is_empty(), "problems in the 2-d set-up: {early:?}");
}
