//! Single-contact probes of every `granular` sub-model against the real `lmp` (LAMMPS 29 Sep 2021 update 2): a
//! table of normal x tangential models (damping, rolling and twisting models cycled through the rows so each one
//! meets several normal and tangential models), each run as one small deck holding twelve isolated probes:
//!
//! - a pair contact (`pair_style granular`), a `fix wall/gran ... zplane` floor and a `fix wall/gran/region`
//!   sphere seen from inside, each acting on its own group far from the others;
//! - four motions per contact kind: a head-on approach, an oblique slide, rolling (opposite spins about an axis
//!   in the tangent plane) and twisting (spins about the contact normal).
//!
//! 200 steps, dumps every 10 at `%.17g`, which must be **byte-identical** to lmp's: sablier performs LAMMPS's
//! operations in `PairGranular::compute`'s and `FixWallGran::granular`'s order, so there is no rounding to
//! tolerate. Independent of lmp, each probe must have touched (a non-zero force at some dumped step), and a
//! twisting probe's spin about its normal must stay constant (to 1e-12 relative, see below) when the row has no
//! twisting model (no other sub-model makes a torque about the normal) and change when it has one.
//!
//! DMT rows have no wall probes and the JKR + linear_nohistory row no pair probes (LAMMPS's behaviour there is
//! undefined or an error, see `Row`). Combinations LAMMPS refuses or cannot run are checked to be refused by sablier
//! too, at their line. The 30 decks take about 20 s on two cores. Skipped with a note without `lmp`, unless
//! SABLIER_REQUIRE_LMP is set.

mod common;

use common::differential::{run_both, Tolerance};

/// A normal model: its words and whether it gives Young's modulus (so a Mindlin stiffness may be NULL).
const NORMALS: &[(&str, bool)] = &[
    ("hooke 4000 0.5", false),
    ("hertz 40000 0.5", false),
    ("hertz/material 1e5 0.5 0.3", true),
    ("dmt 1e5 0.5 0.3 5", true),
    ("jkr 1e5 0.5 0.3 5", true),
];

const TANGENTIALS: &[&str] = &["linear_nohistory", "linear_history", "mindlin", "mindlin_rescale", "mindlin/force", "mindlin_rescale/force"];
const DAMPINGS: &[&str] = &["viscoelastic", "velocity", "mass_velocity", "tsuji"];
/// Rolling and twisting words, cycled together (so marshall and sds each meet rolling and no rolling).
const ROLL_TWIST: &[(&str, &str, bool)] = &[
    ("", "", false),
    ("rolling sds 1000 0.5 0.1", "twisting marshall", true),
    ("", "twisting sds 500 0.5 0.1", true),
    ("rolling sds 1000 0.5 0.1", "", false),
    ("rolling sds 1000 0.5 0.1", "twisting sds 500 0.5 0.1", true),
];

/// One row of the table: the sub-model words after `pair_coeff * *` (and after a wall's `granular`).
struct Row {
    model: String,
    twisting: bool,
    /// LAMMPS 29Sep2021 keeps no pair history for jkr with linear_nohistory and stops at setup with "Neighbor
    /// history overflow" (checked below), so that row has no pair probes.
    pair: bool,
    /// A DMT wall's friction limit reads an uninitialised cohesion in LAMMPS 29Sep2021 (undefined behaviour,
    /// see tests/wall_gran_lmp.rs), so DMT rows have no wall probes.
    walls: bool,
}

fn rows() -> Vec<Row> {
    let mut out = Vec::new();
    for (n, (normal, material)) in NORMALS.iter().enumerate() {
        for (t, tang) in TANGENTIALS.iter().enumerate() {
            let k = n * TANGENTIALS.len() + t;
            let tangential = match *tang {
                "linear_nohistory" => "linear_nohistory 0.5 0.4".to_string(),
                "linear_history" => "linear_history 2000 0.5 0.4".to_string(),
                m if *material && k % 2 == 0 => format!("{m} NULL 0.5 0.4"),
                m => format!("{m} 2000 0.5 0.4"),
            };
            let damping = DAMPINGS[k % DAMPINGS.len()];
            let (roll, twist, twisting) = ROLL_TWIST[k % ROLL_TWIST.len()];
            let model = format!("{normal} tangential {tangential} damping {damping} {roll} {twist}").split_whitespace().collect::<Vec<_>>().join(" ");
            out.push(Row { model, twisting, pair: !(normal.starts_with("jkr") && *tang == "linear_nohistory"), walls: !normal.starts_with("dmt") });
        }
    }
    out
}

/// The four motions: velocities and spins of the probe (for a pair, of the first grain; the second gets the
/// opposite), with the contact normal along x for pairs and along z for the floor.
#[derive(Clone, Copy)]
enum Motion {
    Approach,
    Slide,
    Roll,
    Twist,
}
const MOTIONS: [Motion; 4] = [Motion::Approach, Motion::Slide, Motion::Roll, Motion::Twist];

impl Motion {
    fn name(self) -> &'static str {
        match self {
            Motion::Approach => "approach",
            Motion::Slide => "oblique slide",
            Motion::Roll => "rolling",
            Motion::Twist => "twisting",
        }
    }
    /// (velocity, spin) in a frame whose first axis is the contact normal, pointing into the contact.
    fn state(self) -> ([f64; 3], [f64; 3]) {
        match self {
            Motion::Approach => ([0.5, 0.0, 0.0], [0.0, 0.0, 0.0]),
            Motion::Slide => ([0.3, 0.8, 0.2], [0.0, 0.0, 1.0]),
            Motion::Roll => ([0.1, 0.0, 0.0], [0.0, 0.0, 3.0]),
            Motion::Twist => ([0.1, 0.0, 0.0], [5.0, 0.0, 0.0]),
        }
    }
}

/// The region sphere's centre and radius: its probes sit on its lower part, at these angles from the bottom.
const SPHERE: ([f64; 3], f64) = ([40.0, 0.0, 0.0], 6.0);
const SPHERE_ANGLES: [f64; 4] = [0.0, 0.5, -0.5, 1.0];
const FLOOR: f64 = -8.0;
/// Initial overlap of each probe: every contact acts from the first step.
const OVERLAP: f64 = 0.01;

/// Which probe an atom id belongs to, for failure messages: (contact kind, motion).
fn probe_of(id: usize, row: &Row) -> (&'static str, Motion) {
    let mut k = id - 1;
    if row.pair {
        if k < 8 {
            return ("pair", MOTIONS[k / 2]);
        }
        k -= 8;
    }
    (if k < 4 { "zplane" } else { "region sphere" }, MOTIONS[k % 4])
}

fn deck(row: &Row) -> String {
    let mut atoms = String::new();
    let mut sets = String::new();
    let mut id = 0;
    let mut add = |atoms: &mut String, sets: &mut String, p: [f64; 3], v: [f64; 3], w: [f64; 3]| {
        id += 1;
        atoms.push_str(&format!("create_atoms 1 single {} {} {} units box\n", p[0], p[1], p[2]));
        sets.push_str(&format!("set atom {id} vx {} vy {} vz {}\nset atom {id} omega {} {} {}\n", v[0], v[1], v[2], w[0], w[1], w[2]));
    };
    let gap = 1.0 - OVERLAP;
    let mut groups = String::new();
    if row.pair {
        // Pairs along x: the normal frame is the lab frame; the second grain mirrors the first.
        for (m, motion) in MOTIONS.iter().enumerate() {
            let (v, w) = motion.state();
            let x0 = 6.0 * m as f64;
            add(&mut atoms, &mut sets, [x0, 0.0, 0.0], v, w);
            add(&mut atoms, &mut sets, [x0 + gap, 0.0, 0.0], [-v[0], -v[1], -v[2]], [-w[0], -w[1], -w[2]]);
        }
    }
    // Ids follow creation: the pairs' 8 grains (if any), then the floor's 4, then the sphere's 4.
    let floor_first = if row.pair { 9 } else { 1 };
    if row.walls {
        let first = floor_first;
        // The floor's normal, into the wall, is -z: normal frame (n, t1, t2) = (-z, x, y).
        for (m, motion) in MOTIONS.iter().enumerate() {
            let (v, w) = motion.state();
            let lab = |a: [f64; 3]| [a[1], a[2], -a[0]];
            add(&mut atoms, &mut sets, [6.0 * m as f64, 0.0, FLOOR + 0.5 - OVERLAP], lab(v), lab(w));
        }
        groups.push_str(&format!("group floor id {}:{}\n", first, first + 3));
        let first = floor_first + 4;
        // On the sphere at angle a from its bottom in the x-z plane: normal n = (sin a, 0, -cos a).
        let (c, r) = SPHERE;
        for (m, motion) in MOTIONS.iter().enumerate() {
            let (v, w) = motion.state();
            let a: f64 = SPHERE_ANGLES[m];
            let n = [a.sin(), 0.0, -a.cos()];
            let t1 = [a.cos(), 0.0, a.sin()];
            let t2 = [0.0, 1.0, 0.0];
            let lab = |q: [f64; 3]| [0, 1, 2].map(|d| q[0] * n[d] + q[1] * t1[d] + q[2] * t2[d]);
            let d = r - 0.5 + OVERLAP;
            add(&mut atoms, &mut sets, [c[0] + d * n[0], c[1] + d * n[1], c[2] + d * n[2]], lab(v), lab(w));
        }
        groups.push_str(&format!("group ball id {}:{}\n", first, first + 3));
    }
    let mut walls = String::new();
    if row.walls {
        let (c, r) = SPHERE;
        walls.push_str(&format!(
            "fix wf floor wall/gran granular {m} zplane {FLOOR} NULL\n\
             region s sphere {} {} {} {r} side in units box\nfix ws ball wall/gran/region granular {m} region s\n",
            c[0], c[1], c[2], m = row.model
        ));
    }
    // A row without pair probes still has a pair style, as the granular decks have, with a law no probe feels
    // (every wall probe is far from every other grain).
    let pair = if row.pair { format!("pair_style granular\npair_coeff * * {}\n", row.model) } else { "pair_style granular\npair_coeff * * hooke 4000 0.5 tangential linear_history 2000 0.5 0.4\n".to_string() };
    format!(
        "units lj\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n\
         region box block -5 50 -10 10 -10 10 units box\ncreate_box 1 box\n{atoms}\
         set group all diameter 1.0\nset group all density 1.0\n{sets}{groups}\
         {pair}neighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes\n{walls}\
         fix 1 all nve/sphere\ntimestep 0.001\n\
         dump d all custom 10 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\n\
         dump_modify d format float %.17g sort id\nthermo 100\nrun 200\n"
    )
}

/// The spin about the contact normal of a twisting probe (id, normal).
fn twist_axes(row: &Row) -> Vec<(usize, [f64; 3])> {
    let mut out = Vec::new();
    let mut id = 0;
    if row.pair {
        out.push((7, [1.0, 0.0, 0.0]));
        out.push((8, [1.0, 0.0, 0.0]));
        id = 8;
    }
    if row.walls {
        out.push((id + 4, [0.0, 0.0, -1.0]));
        let a: f64 = SPHERE_ANGLES[3];
        out.push((id + 8, [a.sin(), 0.0, -a.cos()]));
    }
    out
}

#[test]
fn every_sub_model_on_pairs_planes_and_region_spheres() {
    let rows = rows();
    assert_eq!(rows.len(), 30);
    // Two rows at a time: the machine has two cores and each deck is one short process per program.
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = rows.chunks(rows.len().div_ceil(2)).map(|chunk| s.spawn(move || chunk.iter().filter_map(|row| check_row(row).err()).collect::<Vec<_>>())).collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(failures.is_empty(), "{} of 30 rows failed:\n{}", failures.len(), failures.join("\n"));
}

fn check_row(row: &Row) -> Result<(), String> {
    let runs = run_both(&[], &deck(row), &[]);
    let ours = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| runs.agree("dump.out", Tolerance::Bytes))).map_err(|e| {
        let msg = e.downcast_ref::<String>().cloned().unwrap_or_default();
        format!("{}: {msg}", row.model)
    })?;
    let last = ours.last().ok_or("no snapshot")?;
    let id = last.column("id").unwrap();
    // Every probe touched: some dumped step shows a force on it (there is no other force in the deck).
    for i in 0..last.natoms() {
        let touched = ours.iter().any(|s| {
            let row_of = s.column("id").unwrap().iter().position(|&x| x == id[i]).unwrap();
            ["fx", "fy", "fz"].iter().any(|c| s.column(c).unwrap()[row_of] != 0.0)
        });
        let (kind, motion) = probe_of(id[i] as usize, row);
        if !touched {
            return Err(format!("{}: the {kind} {} probe (atom {}) never touched", row.model, motion.name(), id[i]));
        }
    }
    // The twisting probes: spin about the normal kept exactly without a twisting model, changed with one.
    for (tid, n) in twist_axes(row) {
        let spin = |s: &sablier::formats::dump_text::Snapshot| {
            let k = s.column("id").unwrap().iter().position(|&x| x as usize == tid).unwrap();
            let w = ["omegax", "omegay", "omegaz"].map(|c| s.column(c).unwrap()[k]);
            w[0] * n[0] + w[1] * n[1] + w[2] * n[2]
        };
        let (w0, w1) = (spin(&ours[0]), spin(last));
        let (kind, _) = probe_of(tid, row);
        if row.twisting && w0 == w1 {
            return Err(format!("{}: the {kind} twisting probe's spin about its normal did not change", row.model));
        }
        // 1e-12 relative: on the tilted sphere the normal is known to rounding only, so a sliver of the tangential
        // torque projects on it; on the pair and the floor the normal is an axis and the spin is kept exactly.
        if !row.twisting && (w0 - w1).abs() > 1e-12 * w0.abs() {
            return Err(format!("{}: the {kind} twisting probe's spin about its normal changed from {w0} to {w1} without a twisting model", row.model));
        }
    }
    Ok(())
}

/// The combinations LAMMPS refuses (or cannot run), left out of the table above: sablier refuses each in LAMMPS's
/// words, located at the command LAMMPS stops at (the `pair_coeff` or `fix` line; the `run` for the JKR pair
/// without history, where lmp stops with its neighbor history overflow).
#[test]
fn combinations_lammps_refuses_are_refused_at_their_line() {
    let head = "units lj\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n\
                region box block -5 5 -5 5 -5 5 units box\ncreate_box 1 box\n\
                create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 0.99 0 0 units box\n\
                set group all diameter 1.0\nset group all density 1.0\nfix 1 all nve/sphere\n";
    let floor = "pair_style granular\npair_coeff * * hooke 4000 0.5 tangential linear_history 2000 0.5 0.4\n";
    let null = "NULL setting for Mindlin tangential stiffness requires a normal contact model that specifies material properties";
    let cases: &[(&str, &str, &str)] = &[
        ("pair_style granular\npair_coeff * * jkr 1e5 0.5 0.3 5 tangential linear_nohistory 0.5 0.4\nrun 10\n", "Neighbor history overflow", "run"),
        ("pair_style granular\npair_coeff * * jkr 1e5 0.5 0.3 5 tangential linear_history 2000 0.5 0.4 limit_damping\n", "Illegal pair_coeff command, Cannot limit damping with JKR model", "pair_coeff"),
        (&format!("{floor}fix w all wall/gran granular jkr 1e5 0.5 0.3 5 tangential linear_history 2000 0.5 0.4 limit_damping zplane -3 NULL\n"), "Illegal pair_coeff command, cannot limit damping with JRK model", "fix w"),
        ("pair_style granular\npair_coeff * * hooke 4000 0.5 tangential mindlin NULL 0.5 0.4\n", null, "pair_coeff"),
        (&format!("{floor}region s sphere 0 0 0 4 side in units box\nfix w all wall/gran/region granular hertz 4000 0.5 tangential mindlin NULL 0.5 0.4 region s\n"), null, "fix w"),
    ];
    let dir = tempfile::tempdir().unwrap();
    let with_lmp = common::lmp_available();
    for (body, msg, at) in cases {
        let deck = format!("{head}{body}");
        std::fs::write(dir.path().join("bad.in"), &deck).unwrap();
        let o = common::run_in(common::sablier(), dir.path(), "bad.in", &[]);
        let t = common::text(&o);
        assert_eq!(o.status.code(), Some(1), "{body}: {t}");
        assert!(t.contains(msg) && !t.contains("panicked"), "{body}: expected `{msg}`:\n{t}");
        let line = deck.lines().position(|l| l.starts_with(at)).unwrap() + 1;
        assert!(t.contains(&format!("bad.in:{line}:")), "{body}: not located at line {line} ({at}):\n{t}");
        if with_lmp {
            let l = common::run_in(common::lmp(), dir.path(), "bad.in", &[]);
            assert!(!l.status.success() && common::text(&l).contains(msg), "lmp on {body}:\n{}", common::text(&l));
        }
    }
}
