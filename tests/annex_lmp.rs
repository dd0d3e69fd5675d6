//! The repaired thesis decks (as the differential-test variants of `tests/decks/`) on the four small scenes of
//! `reference/configs/`, run by sablier and by real `lmp`, compared snapshot by snapshot.
//!
//! One tap (fix move of the base for tWig = 8100 steps at Per = 0.81), `unfix`, then 2000 relaxation steps:
//! 10,100 steps, dumps every 100 steps with %.17g. Chaos makes any two correct codes drift apart from rounding
//! level, so the tolerance is measured, in the test, from LAMMPS against itself under a harmless change (neighbor
//! skin 0.3 instead of the thesis' 0.2: other rebuild steps, other pair order, other summation order):
//!
//! * short horizon (steps <= 500): sablier within 1e-12 d of lmp per atom. LAMMPS's own envelope there is
//!   below 5e-15 d (reference/envelope.md); 1e-12 still catches any wrong force, which moves an atom by
//!   F dt^2 / m >= 1e-8 d for a force error of 1e-0 over one step.
//! * whole run: at every snapshot, sablier's largest per-atom deviation from lmp (skin 0.2) in position, velocity
//!   and spin is at most 10 x the running maximum of the LAMMPS envelope of the same quantity, plus a floor of
//!   1e-13 (at the first snapshots the two lmp runs may agree to the last bit). The factor 10 allows for the
//!   envelope being one sample of a chaotic growth; a real difference (a lost contact history, a missed pair)
//!   shows up as a jump of 1e-6 or more within a few steps, orders of magnitude above it (a history lost at a
//!   periodic wrap gave 1e-4 d within 1000 steps).
//! * and every scene must agree with lmp to the last bit over all 10,100 steps: every force sum is in LAMMPS's
//!   order once the storage order follows its spatial sort (atom_modify sort, every 1000 steps) and each
//!   neighbor row lists its partners in LAMMPS's bin order (`Neighbor::build`), ghost images included, so any
//!   nonzero deviation is a change of arithmetic, not chaos. (Before the bin order, rows were in index order,
//!   which equals it only until atoms cross bins or a shrink-wrapped box moves the bin edges: the periodic boxes
//!   then differed at 1e-15 from the first rebuilds and were held to the envelope only.)
//! * statistics at the end: the grains' barycentre height differs from lmp's by at most 10 x the envelope
//!   difference + 1e-12.
//!
//! `two_cycles_*`: two full tap cycles (162,002 steps) of the thesis schedule, by which time the trajectories of
//! any two runs have fully decorrelated (measured: lmp skin 0.3 vs 0.2 differ by 1e-5 to 5e-3 d in z_g, at random),
//! so one LAMMPS run against another is a single sample and the envelope must be an ensemble: six `lmp` runs
//! with skins 0.15 and 0.25 to 0.45 (not the deck's 0.2: that one is sablier's twin, and every file the two
//! write must be the same bytes after the two cycles; with the twin in the ensemble the statistical check below
//! could not fail). The grains' barycentre z_g and bulk volume fraction ⟨Φ⟩ (from `sablier analyze` of
//! the thesis' own `rpack*` dumps, the same analysis for both programs) after each cycle must lie within the
//! ensemble mean ± 1.5 x its range (+1e-9). If sablier were a seventh sample of the same distribution (normal,
//! σ), the range of six is about 2.5σ, so the bound is about 3.8σ. Four samples were not enough: on the smooth
//! cylinder four lmp runs spanned 2.6e-3 d in z_g after two cycles while sablier under 1e-13 relative changes of
//! dt spans 1.2e-2 d.

mod common;

use std::collections::HashMap;
use std::path::Path;

struct Snapshot {
    periodic: [bool; 3],
    length: [f64; 3],
    /// id -> (type, [x, v, omega])
    atoms: HashMap<i64, (i64, [[f64; 3]; 3])>,
}

fn read_dump(path: &Path) -> Snapshot {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {}", path.display(), e));
    let lines: Vec<&str> = text.lines().collect();
    let mut s = Snapshot { periodic: [false; 3], length: [0.0; 3], atoms: HashMap::new() };
    let mut i = 0;
    while i < lines.len() {
        if lines[i].starts_with("ITEM: BOX BOUNDS") {
            let flags: Vec<&str> = lines[i].split_whitespace().skip(3).collect();
            for k in 0..3 {
                let b: Vec<f64> = lines[i + 1 + k].split_whitespace().map(|w| w.parse().unwrap()).collect();
                s.length[k] = b[1] - b[0];
                s.periodic[k] = flags[k] == "pp";
            }
            i += 4;
        } else if lines[i].starts_with("ITEM: ATOMS") {
            let cols: Vec<&str> = lines[i].split_whitespace().skip(2).collect();
            let at = |n: &str| cols.iter().position(|c| *c == n).unwrap_or_else(|| panic!("no column {n}"));
            let (ci, ct) = (at("id"), at("type"));
            let c = [["x", "y", "z"], ["vx", "vy", "vz"], ["omegax", "omegay", "omegaz"]].map(|g| g.map(|n| at(n)));
            for l in &lines[i + 1..] {
                let w: Vec<&str> = l.split_whitespace().collect();
                let f = |c: usize| w[c].parse::<f64>().unwrap();
                s.atoms.insert(w[ci].parse().unwrap(), (w[ct].parse().unwrap(), c.map(|g| g.map(f))));
            }
            break;
        } else {
            i += 1;
        }
    }
    s
}

/// Largest per-atom Euclidean difference of position (minimum image on periodic axes), velocity and spin,
/// and the difference of the type-1 grains' mean height.
fn compare(a: &Snapshot, b: &Snapshot) -> ([f64; 3], f64) {
    assert_eq!(a.atoms.len(), b.atoms.len(), "atom counts differ");
    let mut worst = [0.0f64; 3];
    let (mut za, mut zb, mut n) = (0.0, 0.0, 0.0);
    for (id, (ta, qa)) in &a.atoms {
        let (tb, qb) = b.atoms.get(id).unwrap_or_else(|| panic!("atom {id} missing"));
        assert_eq!(ta, tb, "atom {id} type");
        for q in 0..3 {
            let mut d2 = 0.0;
            for k in 0..3 {
                let mut d = qa[q][k] - qb[q][k];
                if q == 0 && a.periodic[k] {
                    d -= a.length[k] * (d / a.length[k]).round();
                }
                d2 += d * d;
            }
            worst[q] = worst[q].max(d2.sqrt());
        }
        if *ta == 1 {
            za += qa[0][2];
            zb += qb[0][2];
            n += 1.0;
        }
    }
    (worst, ((za - zb) / n).abs())
}

fn run(prog: std::process::Command, deck: &str, data: &str, out: &Path, skin: &str, extra: &[&str]) {
    let root = common::root();
    let deck = root.join("tests/decks").join(deck);
    let data = root.join("reference/configs").join(data);
    let mut args = vec!["-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "skin", skin, "-var", "thermoEvery", "100000"];
    args.extend_from_slice(extra);
    let o = common::run_in(prog, out.parent().unwrap(), deck.to_str().unwrap(), &args);
    assert!(o.status.success(), "{} failed on {}:\n{}", out.display(), deck.display(), common::text(&o));
}

fn scene(deck: &str, data: &str, bit_identical: bool) {
    if !common::lmp_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let sab = dir.path().join("sab");
    let lmp = dir.path().join("lmp");
    let env = dir.path().join("lmp_skin03");
    let relax = ["-var", "relaxSteps", "2000"];
    // Two threads: the agreement with lmp is checked on the parallel pass (tests/threads.rs shows it equals the serial one).
    let mut two = common::sablier();
    two.args(["--threads", "2"]);
    run(two, deck, data, &sab, "0.2", &relax);
    run(common::lmp(), deck, data, &lmp, "0.2", &relax);
    run(common::lmp(), deck, data, &env, "0.3", &relax);
    let mut envelope_max = [0.0f64; 3];
    let mut report = String::from("step   |dx| sablier-lmp  lmp-lmp   |dv| sablier-lmp  lmp-lmp   |dw| sablier-lmp  lmp-lmp\n");
    let mut failures = Vec::new();
    let mut last = (0.0, 0.0);
    for step in (100..=10100).step_by(100) {
        let name = format!("dump.{step}.txt");
        let (a, b, c) = (read_dump(&sab.join(&name)), read_dump(&lmp.join(&name)), read_dump(&env.join(&name)));
        let (d_sab, z_sab) = compare(&a, &b);
        let (d_env, z_env) = compare(&c, &b);
        report += &format!("{step:6}");
        for q in 0..3 {
            envelope_max[q] = envelope_max[q].max(d_env[q]);
            let bound = 10.0 * envelope_max[q] + 1e-13;
            report += &format!(" {:16.3e} {:9.3e}", d_sab[q], d_env[q]);
            if d_sab[q] > bound {
                failures.push(format!("step {step}, {}: {:.3e} > 10 x envelope {:.3e} + 1e-13", ["x", "v", "omega"][q], d_sab[q], envelope_max[q]));
            }
        }
        report += "\n";
        if bit_identical && d_sab.iter().any(|&d| d != 0.0) {
            failures.push(format!("step {step}: not bit-identical to lmp (|dx| {:.3e}, |dv| {:.3e}, |dw| {:.3e})", d_sab[0], d_sab[1], d_sab[2]));
        }
        if step <= 500 && d_sab[0] > 1e-12 {
            failures.push(format!("step {step}: |dx| {:.3e} > 1e-12 (short horizon)", d_sab[0]));
        }
        last = (z_sab, z_env);
    }
    let (z_sab, z_env) = last;
    report += &format!("final barycentre |dz|: sablier-lmp {z_sab:.3e}, lmp-lmp {z_env:.3e}\n");
    if z_sab > 10.0 * z_env + 1e-12 {
        failures.push(format!("barycentre: {z_sab:.3e} > 10 x {z_env:.3e} + 1e-12"));
    }
    println!("{deck} on {data}\n{report}");
    assert!(failures.is_empty(), "{deck} on {data}:\n{}\n{report}", failures.join("\n"));
}

#[test]
fn periodic_box_monodisperse() {
    scene("box.in", "box_mono.data", true);
}

#[test]
fn periodic_box_polydisperse() {
    scene("box.in", "box_poly.data", true);
}

#[test]
fn smooth_cylinder() {
    scene("smooth_cyl.in", "smooth_cyl.data", true);
}

#[test]
fn rough_cylinder() {
    scene("rough_cyl.in", "rough_cyl.data", true);
}

/// The full-size periodic box (`inputs/configuration.box`, 10,625 atoms: every parallel per-atom loop, not only the
/// force loop, runs in chunks there, and the small scenes are below their thresholds) against lmp over a short
/// horizon, 300 tap + 300 relaxation steps: the same bits as lmp at steps 300 and 600, where LAMMPS against itself
/// (skin 0.3 vs 0.2) is 5.3e-15 / 4.9e-13 apart (printed; sablier was there too before the bin order of rows).
#[test]
#[ignore = "long (a tap cycle or more): `cargo test --release -- --include-ignored`, as .ci/run"]
fn full_size_box_short_horizon() {
    if !common::lmp_available() {
        return;
    }
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let data = root.join("inputs/configuration.box");
    let deck = root.join("tests/decks/box.in");
    let mut two = common::sablier();
    two.args(["--threads", "2"]);
    for (name, prog, skin) in [("sab", two, "0.2"), ("lmp", common::lmp(), "0.2"), ("env", common::lmp(), "0.3")] {
        let out = dir.path().join(name);
        let args = [
            "-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "tapSteps", "300", "-var", "relaxSteps",
            "300", "-var", "dumpEvery", "300", "-var", "thermoEvery", "100000", "-var", "skin", skin,
        ];
        let o = common::run_in(prog, dir.path(), deck.to_str().unwrap(), &args);
        assert!(o.status.success(), "{name}: {}", common::text(&o));
    }
    for step in [300, 600] {
        let name = format!("dump.{step}.txt");
        let snap = |who: &str| read_dump(&dir.path().join(who).join(&name));
        let (a, b, c) = (snap("sab"), snap("lmp"), snap("env"));
        assert_eq!(a.atoms.len(), 10625);
        let ((d, _), (e, _)) = (compare(&a, &b), compare(&c, &b));
        println!("full box step {step}: |dx| sablier-lmp {:.3e}, lmp-lmp {:.3e}", d[0], e[0]);
        assert!(d.iter().all(|&x| x == 0.0), "step {step}: not bit-identical to lmp (|dx| {:.3e}, |dv| {:.3e}, |dw| {:.3e}; lmp-lmp |dx| {:.3e})", d[0], d[1], d[2], e[0]);
    }
}

/// The full-size smooth cylinder (`inputs/configuration.smooth`, R = 10, 7,912 atoms) against lmp over 1,500 tap
/// steps: the same bits at steps 500, 1000 and 1500. Its first re-neighboring (step 916) comes after the bed has
/// risen, so the shrink-wrapped box's z bins have moved since the setup sort: rows in index order instead of
/// LAMMPS's bin order differed there in the last bits of four atoms' forces (2e-15 d by step 1000, 0.7 d by
/// step 20,000). Measured with the bin order: identical to lmp over 20,100 steps.
#[test]
#[ignore = "long (a tap cycle or more): `cargo test --release -- --include-ignored`, as .ci/run"]
fn full_size_smooth_cylinder_short_horizon() {
    if !common::lmp_available() {
        return;
    }
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let data = root.join("inputs/configuration.smooth");
    let deck = root.join("tests/decks/smooth_cyl.in");
    for (name, prog) in [("sab", common::sablier()), ("lmp", common::lmp())] {
        let out = dir.path().join(name);
        let args = [
            "-var", "data", data.to_str().unwrap(), "-var", "radsim", "10", "-var", "out", out.to_str().unwrap(), "-var", "tapSteps", "1500",
            "-var", "relaxSteps", "0", "-var", "dumpEvery", "500", "-var", "thermoEvery", "100000",
        ];
        let o = common::run_in(prog, dir.path(), deck.to_str().unwrap(), &args);
        assert!(o.status.success(), "{name}: {}", common::text(&o));
    }
    for step in [500, 1000, 1500] {
        let name = format!("dump.{step}.txt");
        let (a, b) = (read_dump(&dir.path().join("sab").join(&name)), read_dump(&dir.path().join("lmp").join(&name)));
        assert_eq!(a.atoms.len(), 7912);
        let (d, _) = compare(&a, &b);
        println!("full smooth cylinder step {step}: |dx| {:.3e} |dv| {:.3e} |dw| {:.3e}", d[0], d[1], d[2]);
        assert!(d.iter().all(|&x| x == 0.0), "step {step}: not bit-identical to lmp (|dx| {:.3e}, |dv| {:.3e}, |dw| {:.3e})", d[0], d[1], d[2]);
    }
}

/// z_g and ⟨Φ⟩ per snapshot, from `sablier analyze` of the thesis' rpack dumps in `dir`.
fn summary(dir: &Path, cylinder: Option<&str>) -> Vec<(i64, f64, f64)> {
    let dumps: Vec<_> = common::files_below(dir).into_iter().filter(|p| p.file_name().map_or(false, |n| n.to_string_lossy().starts_with("rpack"))).collect();
    assert!(dumps.len() >= 3, "expected the rpack dumps of steps 0, 81000, 162000 in {}", dir.display());
    let out = dir.join("analysis");
    let mut cmd = common::sablier();
    cmd.arg("analyze").args(&dumps).arg("--out").arg(&out);
    // The small scenes are 6-7 d high: a bulk window 1 d from the base and from the surface.
    cmd.args(["--above-base", "1", "--below-surface", "1"]);
    if let Some(r) = cylinder {
        cmd.args(["--cylinder", r]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "analyze failed: {}", common::text(&o));
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (cs, cz, cp) = (col("step"), col("zg"), col("phi_mean"));
    lines
        .map(|l| {
            let w: Vec<&str> = l.split(',').collect();
            (w[cs].parse().unwrap(), w[cz].parse().unwrap(), w[cp].parse().unwrap())
        })
        .collect()
}

/// The ensemble's skins; sablier itself runs with the deck's 0.2, and so does its twin `lmp` run (not in the ensemble).
const SKINS: [&str; 6] = ["0.15", "0.25", "0.3", "0.35", "0.4", "0.45"];

/// Every file of `a` (recursively) has a byte-identical namesake in `b`; returns how many were compared.
fn same_files(a: &Path, b: &Path) -> usize {
    let mut n = 0;
    for e in std::fs::read_dir(a).unwrap() {
        let e = e.unwrap();
        let (pa, pb) = (e.path(), b.join(e.file_name()));
        if pa.is_dir() {
            n += same_files(&pa, &pb);
        } else {
            let (x, y) = (std::fs::read(&pa).unwrap(), std::fs::read(&pb).unwrap_or_else(|_| panic!("{} has no namesake in lmp's output", pa.display())));
            assert!(x == y, "{} differs from lmp's {}", pa.display(), pb.display());
            n += 1;
        }
    }
    n
}

fn two_cycles(deck: &str, data: &str, cylinder: Option<&str>) {
    if !common::lmp_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let args = ["-var", "nCyc", "2", "-var", "dumpEvery", "100000000"];
    let sab = dir.path().join("sab");
    run(common::sablier(), deck, data, &sab, "0.2", &args);
    // sablier and lmp with the same skin: the same bytes after two whole cycles (every rpack dump and the
    // kinetic-energy file the deck writes).
    let twin = dir.path().join("lmp_skin0.2");
    run(common::lmp(), deck, data, &twin, "0.2", &args);
    let compared = same_files(&sab, &twin);
    assert!(compared >= 3, "{deck}: only {compared} output files compared");
    let a = summary(&sab, cylinder);
    let ensemble: Vec<Vec<(i64, f64, f64)>> = SKINS
        .iter()
        .map(|skin| {
            let out = dir.path().join(format!("lmp_skin{skin}"));
            run(common::lmp(), deck, data, &out, skin, &args);
            summary(&out, cylinder)
        })
        .collect();
    let mut report = String::from("step   z_g: sablier  lmp mean  lmp range   <phi>: sablier  lmp mean  lmp range\n");
    let mut failures = Vec::new();
    for (k, (step, za, pa)) in a.iter().enumerate() {
        let mut stats = [(0.0, 0.0); 2];
        for (q, v) in [*za, *pa].into_iter().enumerate() {
            let xs: Vec<f64> = ensemble.iter().map(|e| if q == 0 { e[k].1 } else { e[k].2 }).collect();
            assert!(ensemble.iter().all(|e| e[k].0 == *step), "snapshot steps differ");
            assert!(xs.iter().all(|x| x.is_finite()) && v.is_finite(), "non-finite observable at step {step}");
            let mean = xs.iter().sum::<f64>() / xs.len() as f64;
            let range = xs.iter().cloned().fold(f64::MIN, f64::max) - xs.iter().cloned().fold(f64::MAX, f64::min);
            stats[q] = (mean, range);
            if (v - mean).abs() > 1.5 * range + 1e-9 {
                failures.push(format!("step {step}, {}: sablier {v:.6} outside lmp {mean:.6} +- 1.5 x {range:.3e}", ["z_g", "<phi>"][q]));
            }
        }
        report += &format!("{step:7} {za:12.6} {:9.6} {:10.3e} {pa:14.6} {:9.6} {:10.3e}\n", stats[0].0, stats[0].1, stats[1].0, stats[1].1);
    }
    println!("{deck} on {data}, two tap cycles\n{report}");
    assert!(failures.is_empty(), "{deck} on {data}:\n{}\n{report}", failures.join("\n"));
}

#[test]
#[ignore = "long (a tap cycle or more): `cargo test --release -- --include-ignored`, as .ci/run"]
fn two_cycles_periodic_box_monodisperse() {
    two_cycles("box.in", "box_mono.data", None);
}

#[test]
#[ignore = "long (a tap cycle or more): `cargo test --release -- --include-ignored`, as .ci/run"]
fn two_cycles_periodic_box_polydisperse() {
    two_cycles("box.in", "box_poly.data", None);
}

#[test]
#[ignore = "long (a tap cycle or more): `cargo test --release -- --include-ignored`, as .ci/run"]
fn two_cycles_smooth_cylinder() {
    two_cycles("smooth_cyl.in", "smooth_cyl.data", Some("3"));
}

#[test]
#[ignore = "long (a tap cycle or more): `cargo test --release -- --include-ignored`, as .ci/run"]
fn two_cycles_rough_cylinder() {
    two_cycles("rough_cyl.in", "rough_cyl.data", Some("3"));
}
