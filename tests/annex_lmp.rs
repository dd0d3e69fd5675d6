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
//! * whole run: at every snapshot, sablier's largest per-atom deviation from lmp (skin 0.2) is at most
//!   10 x the running maximum of the LAMMPS envelope, plus a floor of 1e-13 d (at the first snapshots the two
//!   lmp runs may agree to the last bit). The factor 10 allows for the envelope being one sample of a chaotic
//!   growth; a real difference (a lost contact history, a missed pair) shows up as a jump of 1e-6 d or more
//!   within a few steps, orders of magnitude above it.
//! * statistics at the end: the grains' barycentre height differs from lmp's by at most 10 x the envelope
//!   difference + 1e-12.

mod common;

use std::collections::HashMap;
use std::path::Path;

struct Snapshot {
    periodic: [bool; 3],
    length: [f64; 3],
    /// id -> (type, x, y, z)
    atoms: HashMap<i64, (i64, [f64; 3])>,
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
            let (ci, ct, cx, cy, cz) = (at("id"), at("type"), at("x"), at("y"), at("z"));
            for l in &lines[i + 1..] {
                let w: Vec<&str> = l.split_whitespace().collect();
                let f = |c: usize| w[c].parse::<f64>().unwrap();
                s.atoms.insert(w[ci].parse().unwrap(), (w[ct].parse().unwrap(), [f(cx), f(cy), f(cz)]));
            }
            break;
        } else {
            i += 1;
        }
    }
    s
}

/// Largest per-atom Euclidean position difference (minimum image on periodic axes), and the
/// difference of the type-1 grains' mean height.
fn compare(a: &Snapshot, b: &Snapshot) -> (f64, f64) {
    assert_eq!(a.atoms.len(), b.atoms.len(), "atom counts differ");
    let mut worst: f64 = 0.0;
    let (mut za, mut zb, mut n) = (0.0, 0.0, 0.0);
    for (id, (ta, xa)) in &a.atoms {
        let (tb, xb) = b.atoms.get(id).unwrap_or_else(|| panic!("atom {id} missing"));
        assert_eq!(ta, tb, "atom {id} type");
        let mut d2 = 0.0;
        for k in 0..3 {
            let mut d = xa[k] - xb[k];
            if a.periodic[k] {
                d -= a.length[k] * (d / a.length[k]).round();
            }
            d2 += d * d;
        }
        worst = worst.max(d2.sqrt());
        if *ta == 1 {
            za += xa[2];
            zb += xb[2];
            n += 1.0;
        }
    }
    (worst, ((za - zb) / n).abs())
}

fn run(prog: std::process::Command, deck: &str, data: &str, out: &Path, skin: &str) {
    let root = common::root();
    let deck = root.join("tests/decks").join(deck);
    let data = root.join("reference/configs").join(data);
    let o = common::run_in(
        prog,
        out.parent().unwrap(),
        deck.to_str().unwrap(),
        &["-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "skin", skin, "-var", "relaxSteps", "2000", "-var", "thermoEvery", "100000"],
    );
    assert!(o.status.success(), "{} failed on {}:\n{}", out.display(), deck.display(), common::text(&o));
}

fn scene(deck: &str, data: &str) {
    if !common::lmp_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let sab = dir.path().join("sab");
    let lmp = dir.path().join("lmp");
    let env = dir.path().join("lmp_skin03");
    run(common::sablier(), deck, data, &sab, "0.2");
    run(common::lmp(), deck, data, &lmp, "0.2");
    run(common::lmp(), deck, data, &env, "0.3");
    let mut envelope_max: f64 = 0.0;
    let mut report = String::from("step   sablier-lmp   lmp-lmp(skin)   ratio\n");
    let mut failures = Vec::new();
    let mut last = (0.0, 0.0, 0.0, 0.0);
    for step in (100..=10100).step_by(100) {
        let name = format!("dump.{step}.txt");
        let (a, b, c) = (read_dump(&sab.join(&name)), read_dump(&lmp.join(&name)), read_dump(&env.join(&name)));
        let (d_sab, z_sab) = compare(&a, &b);
        let (d_env, z_env) = compare(&c, &b);
        envelope_max = envelope_max.max(d_env);
        let bound = 10.0 * envelope_max + 1e-13;
        report += &format!("{step:6} {d_sab:12.3e} {d_env:14.3e} {:9.2}\n", d_sab / envelope_max.max(1e-16));
        if step <= 500 && d_sab > 1e-12 {
            failures.push(format!("step {step}: {d_sab:.3e} > 1e-12 (short horizon)"));
        }
        if d_sab > bound {
            failures.push(format!("step {step}: {d_sab:.3e} > 10 x envelope {envelope_max:.3e} + 1e-13"));
        }
        last = (d_sab, d_env, z_sab, z_env);
    }
    let (_, _, z_sab, z_env) = last;
    report += &format!("final barycentre |dz|: sablier-lmp {z_sab:.3e}, lmp-lmp {z_env:.3e}\n");
    if z_sab > 10.0 * z_env + 1e-12 {
        failures.push(format!("barycentre: {z_sab:.3e} > 10 x {z_env:.3e} + 1e-12"));
    }
    println!("{deck} on {data}\n{report}");
    assert!(failures.is_empty(), "{deck} on {data}:\n{}\n{report}", failures.join("\n"));
}

#[test]
fn periodic_box_monodisperse() {
    scene("box.in", "box_mono.data");
}

#[test]
fn periodic_box_polydisperse() {
    scene("box.in", "box_poly.data");
}

#[test]
fn smooth_cylinder() {
    scene("smooth_cyl.in", "smooth_cyl.data");
}

#[test]
fn rough_cylinder() {
    scene("rough_cyl.in", "rough_cyl.data");
}
