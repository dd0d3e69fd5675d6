//! Stiff and extreme contacts, each against the damped-oscillator solution (or Coulomb's law) and against `lmp`
//! running the same deck, with what `sablier check` predicts for it. The figures measured here are collected in
//! `reference/stability.md`; every test prints its own (`--nocapture`).
//!
//! Two spheres (d = 1, density 1.91, m = 1.0001) unless stated, `pair_style granular hooke ... damping
//! mass_velocity`, no gravity, dumped every step at %.17g. Type 2, when present, is a sphere that no fix
//! integrates (a base sphere as in the thesis, which `fix move` drives): it does not move.

mod common;

use sablier::formats::dump_text::{DumpReader, Snapshot};
use serde_json::Value;

const PI: f64 = std::f64::consts::PI;

fn mass(d: f64) -> f64 {
    1.91 * (((4.0 * PI / 3.0) * (0.5 * d)) * (0.5 * d)) * (0.5 * d)
}

/// One atom of a scene: type, diameter, position, velocity, spin.
#[derive(Clone, Copy)]
struct Atom {
    t: usize,
    d: f64,
    x: [f64; 3],
    v: [f64; 3],
    w: [f64; 3],
}

fn atom(t: usize, d: f64, x: [f64; 3], v: [f64; 3]) -> Atom {
    Atom { t, d, x, v, w: [0.0; 3] }
}

struct Scene {
    atoms: Vec<Atom>,
    /// pair_coeff lines after `pair_coeff`.
    coeffs: Vec<String>,
    dt: f64,
    steps: usize,
    gravity: bool,
    dump_every: usize,
}

struct Outcome {
    ok: bool,
    text: String,
    snaps: Vec<Snapshot>,
}

impl Scene {
    fn two(coeff: &str, dt: f64, steps: usize, a: Atom, b: Atom) -> Scene {
        Scene { atoms: vec![a, b], coeffs: vec![format!("* * {}", coeff)], dt, steps, gravity: false, dump_every: 1 }
    }

    fn write(&self, dir: &std::path::Path) {
        let ntypes = self.atoms.iter().map(|a| a.t).max().unwrap_or(1);
        let mut s = format!(
            "stiff test\n\n{} atoms\n{} atom types\n\n-20 20 xlo xhi\n-20 20 ylo yhi\n-20 20 zlo zhi\n\nAtoms # sphere\n\n",
            self.atoms.len(),
            ntypes
        );
        for (k, a) in self.atoms.iter().enumerate() {
            s += &format!("{} {} {:?} 1.91 {:?} {:?} {:?}\n", k + 1, a.t, a.d, a.x[0], a.x[1], a.x[2]);
        }
        s += "\nVelocities\n\n";
        for (k, a) in self.atoms.iter().enumerate() {
            s += &format!("{} {:?} {:?} {:?} {:?} {:?} {:?}\n", k + 1, a.v[0], a.v[1], a.v[2], a.w[0], a.w[1], a.w[2]);
        }
        std::fs::write(dir.join("data.in"), s).unwrap();
        let coeffs: String = self.coeffs.iter().map(|c| format!("pair_coeff {}\n", c)).collect();
        let grav = if self.gravity { "fix 2 free gravity 1.0 vector 0 0 -1\n" } else { "" };
        let deck = format!(
            "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.in\n\
             group free type 1\npair_style granular\n{coeffs}neighbor 0.1 bin\nneigh_modify delay 0\ntimestep {:?}\n\
             fix 1 free nve/sphere\n{grav}thermo 0\n\
             dump d all custom {} dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\ndump_modify d format float %.17g sort id\nrun {}\n",
            self.dt, self.dump_every, self.steps
        );
        std::fs::write(dir.join("in.deck"), deck).unwrap();
    }

    fn run(&self, cmd: std::process::Command) -> Outcome {
        let dir = tempfile::tempdir().unwrap();
        self.write(dir.path());
        let out = common::run_in(cmd, dir.path(), "in.deck", &[]);
        let snaps = match DumpReader::open(dir.path().join("dump.out")) {
            Ok(r) => r.map_while(|s| s.ok()).collect(),
            Err(_) => Vec::new(),
        };
        Outcome { ok: out.status.success(), text: common::text(&out), snaps }
    }

    fn check(&self) -> Value {
        let dir = tempfile::tempdir().unwrap();
        self.write(dir.path());
        let out = common::sablier().current_dir(dir.path()).args(["check", "in.deck", "--json"]).output().unwrap();
        assert!(out.status.success(), "check: {}", common::text(&out));
        serde_json::from_slice(&out.stdout).unwrap()
    }
}

fn col(s: &Snapshot, c: &str, k: usize) -> f64 {
    s.column(c).unwrap()[k]
}

/// Head-on measurements along x for atoms 0 and 1: (steps with overlap, restitution, deepest overlap / R).
fn head_on(snaps: &[Snapshot]) -> Option<(usize, f64, f64)> {
    let overlap: Vec<f64> = snaps.iter().map(|s| 1.0 - (col(s, "x", 1) - col(s, "x", 0))).collect();
    let first = overlap.iter().position(|&d| d > 0.0)?;
    let last = overlap.iter().rposition(|&d| d > 0.0)?;
    if last + 1 >= snaps.len() {
        return None;
    }
    let vrel = |s: &Snapshot| col(s, "vx", 0) - col(s, "vx", 1);
    let e = -vrel(snaps.last()?) / vrel(&snaps[0]);
    let deepest = overlap.iter().cloned().fold(0.0, f64::max) / 0.5;
    Some((last - first + 1, e, deepest))
}

/// Both spheres approaching at `u` each along x, touching after ~`pre` steps.
fn head_on_scene(coeff: &str, dt: f64, u: f64, pre: f64, t_col: f64) -> Scene {
    let gap = 2.0 * u * pre * dt;
    let steps = (pre + 3.0 * t_col / dt + 10.0) as usize;
    Scene::two(coeff, dt, steps, atom(1, 1.0, [-0.5 - gap / 2.0, 0.0, 0.0], [u, 0.0, 0.0]), atom(1, 1.0, [0.5 + gap / 2.0, 0.0, 0.0], [-u, 0.0, 0.0]))
}

fn closed_form(kn: f64, eta: f64, meff: f64) -> (f64, f64) {
    let beta = 0.5 * eta;
    let wd = (kn / meff - beta * beta).sqrt();
    (PI / wd, (-beta * PI / wd).exp())
}

/// Runs a scene in sablier and (when present) lmp; returns both outcomes.
fn both(s: &Scene) -> (Outcome, Option<Outcome>) {
    let ours = s.run(common::sablier());
    let theirs = common::lmp_available().then(|| s.run(common::lmp()));
    (ours, theirs)
}

/// The dynamics is computed with the same operations in the same order as lmp (the contact law, and the force
/// sums in lmp's neighbor order), so the dumps agree bit for bit (tests/probes_lmp.rs); a difference means a
/// broken kernel, not rounding.
fn assert_same(ours: &Outcome, theirs: &Option<Outcome>, what: &str) {
    if let Some(t) = theirs {
        assert_eq!(ours.snaps.len(), t.snaps.len(), "{}: snapshot count", what);
        for (a, b) in ours.snaps.iter().zip(&t.snaps) {
            // Every dumped column: a scene may move along one axis only (a grain resting on the base, a vertical
            // bounce), where x, vx, vy and omega stay exactly zero in both codes.
            for c in ["x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "fx", "fy", "fz"] {
                assert!(a.column(c).is_some(), "{}: no column {} at step {}", what, c, a.step);
                assert_eq!(a.column(c), b.column(c), "{}: {} at step {}", what, c, a.step);
            }
        }
    }
}

/// kn from 1e3 to 1e9, dt at t_col/50, /10 and /2, with the thesis' damping ratio (beta/omega_0 = 0.0045,
/// e_n = 0.986). The problem is scale-free once dt follows t_col, so each column gives the same figures for
/// every kn; measured (both codes, bit-identical): /50: 50 steps, e 0.98591 (rel 1e-5); /10: 10 steps, e 0.9865
/// (rel 6e-4); /2: 2 steps, e 1.046 (energy created: an under-resolved contact is not dissipative any more).
/// Tolerances: the contact lasts t_col/dt steps within +-1; e to 2 beta dt + (omega dt)^2/4 relative (see
/// tests/check_physics.rs), which at /2 is 0.62 and is not asserted: there check's warning is.
#[test]
fn collisions_kn_1e3_to_1e9_dt_fraction_of_t_col() {
    let m = mass(1.0);
    let meff = 0.5 * m;
    for p in [3, 5, 7, 9] {
        let kn = 10f64.powi(p);
        let eta = 2.0 * 0.0045 * (kn / meff).sqrt();
        let coeff = format!("hooke {kn:?} {eta:?} tangential linear_nohistory 0 0 damping mass_velocity");
        let (t_col, e_n) = closed_form(kn, eta, meff);
        for frac in [50.0, 10.0, 2.0] {
            let dt = t_col / frac;
            let s = head_on_scene(&coeff, dt, 0.1, 3.5, t_col);
            let (ours, theirs) = both(&s);
            assert!(ours.ok, "{}", ours.text);
            assert_same(&ours, &theirs, &format!("kn {kn:e} dt t_col/{frac}"));
            let (steps, e, _) = head_on(&ours.snaps).expect("one collision");
            let c = s.check();
            let pair = &c["pairs"][0];
            let e_check = pair["e_n"].as_f64().unwrap();
            let w_dt = PI / t_col * dt;
            let tol = 2.0 * 0.5 * eta * dt + w_dt * w_dt / 4.0;
            eprintln!("kn {kn:e} dt t_col/{frac}: {steps} steps, e {e:.6} vs {e_n:.6} (rel {:.2e}, tol {:.2e}); check warnings {}", e / e_n - 1.0, tol, pair["warnings"]);
            assert!((e_check / e_n - 1.0).abs() < 1e-12);
            assert!((steps as f64 - frac).abs() <= 1.0, "{} steps", steps);
            let warned = pair["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("under-resolved"));
            assert_eq!(warned, frac < 10.0, "check's under-resolved warning");
            if frac >= 10.0 {
                assert!((e / e_n - 1.0).abs() <= tol, "e {} vs {}", e, e_n);
            }
        }
    }
}

/// Restitution from 0.05 to 0.999 at dt = t_col/50: eta_n from the inverted formula (with L = -ln e,
/// beta = omega_0 L / sqrt(pi^2 + L^2)), measured e against the formula and check's e_n. Tolerance on ln e:
/// beta dt (2 + |ln e|) + (omega dt)^2/4. The 2 beta dt and (omega dt)^2/4 are the contact's ends (as above);
/// beta dt |ln e| is the lagged dashpot itself, which multiplies the velocity by 1 - 2 beta dt per step instead
/// of exp(-2 beta dt), dissipating (beta dt) more per unit of ln e. At e = 0.05, beta dt = 0.06 and the
/// measured ln e is off by 0.197 against a tolerance of 0.30.
#[test]
fn restitution_0_05_to_0_999_against_the_formula() {
    let (kn, meff) = (2e5, 0.5 * mass(1.0));
    let w0 = (kn / meff).sqrt();
    for e_target in [0.05, 0.3, 0.6, 0.9, 0.99, 0.999] {
        let l = -f64::ln(e_target);
        let beta = w0 * l / (PI * PI + l * l).sqrt();
        let eta = 2.0 * beta;
        let (t_col, e_n) = closed_form(kn, eta, meff);
        assert!((e_n / e_target - 1.0).abs() < 1e-12);
        let dt = t_col / 50.0;
        let coeff = format!("hooke {kn:?} {eta:?} tangential linear_nohistory 0 0 damping mass_velocity");
        let s = head_on_scene(&coeff, dt, 0.1, 3.5, t_col);
        let (ours, theirs) = both(&s);
        assert!(ours.ok, "{}", ours.text);
        assert_same(&ours, &theirs, &format!("e {e_target}"));
        let (steps, e, _) = head_on(&ours.snaps).expect("one collision");
        let w_dt = PI / t_col * dt;
        let tol = beta * dt * (2.0 + l) + w_dt * w_dt / 4.0;
        let e_check = s.check()["pairs"][0]["e_n"].as_f64().unwrap();
        eprintln!("e_n {e_target}: {steps} steps, beta dt {:.3}, measured {e:.6} (ln ratio {:.2e}, tol {:.2e}), check {e_check:.6}", beta * dt, (e / e_n).ln(), tol);
        assert!((e_check / e_n - 1.0).abs() < 1e-12);
        assert!((e / e_n).ln().abs() <= tol);
    }
}

/// Head-on at approach speeds 1..100 sqrt(g d) (g = 1, d = 1: 2u = 1, 10, 100) with the Annex 1 grain-grain
/// coefficients at dt = 1e-4: a linear law's e does not depend on speed, the deepest overlap grows as
/// v sqrt(m_eff/k) (0.32 R at 100). At 400 the overlap passes 1.2 R: the model has left its domain; lmp
/// computes a number and so does sablier (the same bits), whose guard warns once (overlap above the radius)
/// and says why.
#[test]
fn head_on_impacts_up_to_100_sqrt_gd_and_beyond() {
    let annex = "hooke 2e5 5.717 tangential linear_history 68264 279.07 0.33 damping mass_velocity";
    let meff = 0.5 * mass(1.0);
    let (t_col, e_n) = closed_form(2e5, 5.717, meff);
    for v in [1.0, 10.0, 100.0] {
        let s = head_on_scene(annex, 1e-4, 0.5 * v, 3.5, t_col);
        let (ours, theirs) = both(&s);
        assert!(ours.ok, "{}", ours.text);
        assert_same(&ours, &theirs, &format!("v {v}"));
        let (steps, e, deep) = head_on(&ours.snaps).expect("collision");
        let predicted = v * (meff / 2e5).sqrt() / 0.5;
        eprintln!("v_n {v}: {steps} steps, e {e:.6} vs {e_n:.6}, deepest overlap {deep:.4} R (undamped estimate {predicted:.4} R)");
        assert!((e / e_n - 1.0).abs() <= 2.0 * 2.86 * 1e-4 + (PI / t_col * 1e-4f64).powi(2) / 4.0);
        // The dashpot lowers the peak below the undamped v/omega_0 by at most beta t_col/2 (0.7 %).
        assert!(deep <= predicted && deep >= predicted * (1.0 - 2.86 * t_col));
    }
    let s = head_on_scene(annex, 1e-4, 200.0, 3.5, t_col);
    let (ours, theirs) = both(&s);
    eprintln!("v_n 400: sablier: {}", ours.text.lines().filter(|l| l.contains("unstable") || l.contains("contact")).collect::<Vec<_>>().join(" | "));
    assert!(ours.ok, "a deep contact is a warning, not an error: {}", ours.text);
    assert_eq!(ours.text.matches("overlap by").count(), 1, "the guard must warn once of a contact deeper than R: {}", ours.text);
    assert_same(&ours, &theirs, "v 400");
}

/// Oblique impacts, v_n = 0.2, v_t = 1 (79 degrees from the normal: grazing), mu from 0 to 1e4, Annex 1
/// coefficients otherwise. For every mu the total angular momentum (orbital + 0.4 m R^2 omega) is conserved to
/// rounding (the torque arms R - delta/2 of both spheres add up to their distance: exact up to 1e-12). mu = 0
/// leaves the spins exactly zero. A contact sliding throughout obeys Coulomb: each sphere's spin ends at
/// mu J_n R / I with the normal impulse J_n = (1 + e) m_eff v_n, to 2 % (the arm is R - delta/2, 0.6 % short at
/// the deepest overlap, and friction acts on |F_n|, including the dashpot's short attractive tail). That holds
/// for mu = 0.05. At the thesis' mu = 0.33 it does not: LAMMPS's history reset at the cap with the stiff
/// tangential dashpot makes the sliding force level off at kt v_slip / c_t = 12.2 v_slip (check's
/// `sliding_force_per_slip`), below mu F_n from the 13th contact step on, so the spin ends at ~0.65 of Coulomb's;
/// check predicts full Coulomb sliding only above v_t/v_n = 8.6. mu = 1e4 sticks: check calls it sticking, and
/// the tangential spring reverses the contact point's slip.
#[test]
fn oblique_and_grazing_impacts_mu_0_to_1e4() {
    let m = mass(1.0);
    let meff = 0.5 * m;
    let (t_col, e_n) = closed_form(2e5, 5.717, meff);
    let (vn, vt) = (0.2, 1.0);
    let inertia = 0.4 * m * 0.25;
    let ang = |s: &Snapshot| -> f64 {
        (0..2).map(|k| m * (col(s, "x", k) * col(s, "vy", k) - col(s, "y", k) * col(s, "vx", k)) + inertia * col(s, "omegaz", k)).sum()
    };
    for mu in [0.0, 0.05, 0.33, 100.0, 1e4] {
        let coeff = format!("hooke 2e5 5.717 tangential linear_history 68264 279.07 {mu:?} damping mass_velocity");
        let gap = vn * 3.5 * 1e-4;
        let steps = (3.5 + 3.0 * t_col / 1e-4) as usize;
        let s = Scene::two(&coeff, 1e-4, steps, atom(1, 1.0, [-0.5 - gap / 2.0, 0.0, 0.0], [vn / 2.0, vt / 2.0, 0.0]), atom(1, 1.0, [0.5 + gap / 2.0, 0.0, 0.0], [-vn / 2.0, -vt / 2.0, 0.0]));
        let (ours, theirs) = both(&s);
        assert!(ours.ok, "{}", ours.text);
        assert_same(&ours, &theirs, &format!("mu {mu}"));
        let (start, end) = (&ours.snaps[0], ours.snaps.last().unwrap());
        let dl = (ang(end) - ang(start)) / ang(start);
        // The line of centres turns during the contact: measure slip in the final frame.
        let (dx, dy) = (col(end, "x", 1) - col(end, "x", 0), col(end, "y", 1) - col(end, "y", 0));
        let r = (dx * dx + dy * dy).sqrt();
        let (nx, ny) = (dx / r, dy / r);
        let (rvx, rvy) = (col(end, "vx", 0) - col(end, "vx", 1), col(end, "vy", 0) - col(end, "vy", 1));
        let vt_end = -ny * rvx + nx * rvy;
        let wz = col(end, "omegaz", 0) + col(end, "omegaz", 1);
        // Contact-point slip in the final frame: v_t + R (w_0 + w_1), R = 0.5 (sign fixed by the frame above).
        let slip_end = vt_end + 0.5 * wz;
        let regime = s.check()["pairs"][0]["coulomb"]["regime"].as_str().unwrap().to_string();
        assert!(mu == 0.0 || regime.contains("levels off"), "{}", regime);
        eprintln!("mu {mu}: dL/L {dl:.1e}; tangential v {vt} -> {vt_end:.5}, contact-point slip -> {slip_end:.5}; spin {:.5}; check: {regime}", col(end, "omegaz", 0));
        assert!(dl.abs() < 1e-12, "angular momentum changed by {:e}", dl);
        if mu == 0.0 {
            assert_eq!(wz, 0.0);
            assert!(regime.starts_with("frictionless"));
        }
        let check = s.check();
        let threshold = check["pairs"][0]["coulomb"]["sliding_above_vt_over_vn"].as_f64().unwrap();
        if mu == 0.05 || mu == 0.33 {
            let predicted = mu * (1.0 + e_n) * meff * vn * 0.5 / inertia;
            let w0 = col(end, "omegaz", 0).abs();
            eprintln!("    check: Coulomb throughout above v_t/v_n = {threshold:.3} (here {}); spin {w0:.5} vs Coulomb {predicted:.5} (ratio {:.3})", vt / vn, w0 / predicted);
            if vt / vn > threshold {
                assert!((w0 / predicted - 1.0).abs() < 0.02);
            } else {
                assert!(w0 / predicted < 0.9, "check says rate-limited, the impact must fall short of Coulomb");
            }
        }
        if mu == 1e4 {
            assert!(regime.starts_with("sticking"), "{}", regime);
            assert!(slip_end < 0.0, "a sticking contact's spring reverses the slip");
        }
    }
}

const GG: &str = "hooke 2e5 5.717 tangential linear_history 68264 279.07 0.33 damping mass_velocity";
/// The thesis' grain-wall values, which it meant for the grain-base pair 1-2 (written out explicitly).
const GP: &str = "hooke 2e5 44.809 tangential linear_history 63205 210.81 0.596 damping mass_velocity";

fn gravity_scene(atoms: Vec<Atom>, coeffs: &[&str], dt: f64, steps: usize, dump_every: usize) -> Scene {
    Scene { atoms, coeffs: coeffs.iter().map(|s| s.to_string()).collect(), dt, steps, gravity: true, dump_every }
}

/// A grain (d = 1) on a base sphere (d = 0.5, never integrated, as the thesis' fix-move base) for 10^6 steps
/// at dt = 1e-4, and a grain in a pocket of three base spheres kicked sideways at 0.01 so that the tangential
/// springs are loaded when it settles. Single contact: the grain must rest at the spring's static deflection
/// delta = m g / kn = 5.0004e-6 (to 1e-15 absolute: force balance in floating point, z ~ 1); neither grain may
/// creep once settled: position change between steps 5e5 and 1e6 below 1e-15, and speed at the rounding floor,
/// ulp(z)/dt = 1.1e-12 (the residual force of order ulp(m g) kicks v every step while z cannot move by less
/// than an ulp; measured 3.8e-13);
/// lmp agrees bit for bit in both (every dumped column). Decay time 1/beta = 0.4 s = 4,000 steps, so step 5e5 is 125 decay times in.
#[test]
fn resting_on_the_base_for_a_million_steps() {
    let m = mass(1.0);
    let base = |x: f64, y: f64| atom(2, 0.5, [x, y, 0.0], [0.0; 3]);
    let coeffs = [GG, GP, GP];
    let lines = ["1 1 ".to_string() + coeffs[0], "2 2 ".to_string() + coeffs[1], "1 2 ".to_string() + coeffs[2]];
    let lines: Vec<&str> = lines.iter().map(|s| s.as_str()).collect();
    let delta = m * 1.0 / 2e5;
    let single = gravity_scene(vec![atom(1, 1.0, [0.0, 0.0, 0.75 - delta + 1e-5], [0.0; 3]), base(0.0, 0.0)], &lines, 1e-4, 1_000_000, 500_000);
    let a = 0.4;
    let h = (0.75f64 * 0.75 - a * a).sqrt();
    let pocket = gravity_scene(
        vec![
            atom(1, 1.0, [0.0, 0.0, h + 1e-5], [0.01, 0.0, 0.0]),
            base(a, 0.0),
            base(-0.5 * a, 0.5 * 3f64.sqrt() * a),
            base(-0.5 * a, -0.5 * 3f64.sqrt() * a),
        ],
        &lines,
        1e-4,
        1_000_000,
        500_000,
    );
    for (name, s) in [("single contact", &single), ("pocket", &pocket)] {
        let t0 = std::time::Instant::now();
        let (ours, theirs) = both(s);
        assert!(ours.ok, "{}", ours.text);
        // Both bit-identical: the pocket's three contacts are summed in lmp's neighbor order too.
        assert_same(&ours, &theirs, name);
        let (mid, end) = (&ours.snaps[1], &ours.snaps[2]);
        let drift = ["x", "y", "z"].iter().map(|c| (col(end, c, 0) - col(mid, c, 0)).abs()).fold(0.0, f64::max);
        let speed = ["vx", "vy", "vz"].iter().map(|c| col(end, c, 0).abs()).fold(0.0, f64::max);
        eprintln!("{name}: z {:.15}, drift 5e5..1e6 {drift:e}, speed {speed:e} ({:.1} s both codes)", col(end, "z", 0), t0.elapsed().as_secs_f64());
        assert!(drift <= 1e-15 && speed <= 2.0 * f64::EPSILON / 1e-4, "{}: creep", name);
        if name == "single contact" {
            let deflection = 0.75 - col(end, "z", 0);
            eprintln!("    static deflection {deflection:e} vs m g / kn = {delta:e}");
            assert!((deflection - delta).abs() <= 1e-15);
        }
    }
}

/// Where both codes go unstable. A grain dropped from 1e-4 onto a base sphere, at dt = 0.1 .. 2 x the normal
/// mode's stable limit that check reports (4.447e-3 for the 1-2 pair: the base does not move, so the grain's
/// whole mass rides on the spring). At 0.1 (16 steps per collision) the grain settles. At 0.5 and 0.9 the
/// contact lasts 3 and 2 steps: each impact gains energy (the spring switches on between steps with a
/// large overlap), so the grain bounces above its drop height, identically in both codes, but the contact is
/// linearly stable and nothing diverges: check warns "under-resolved". Above 1 the contact amplifies every step
/// it stays closed, in both codes alike (bit for bit), and check says "unstable"; a lone grain then flies off
/// (7 d high at 1.1) rather than diverging, so the guard stops it only once it moves a radius per step.
/// A packing, where neighbours keep contacts closed, diverges instead: tests/guard_lmp.rs.
#[test]
fn normal_mode_instability_at_the_predicted_timestep() {
    let lines = ["1 1 ".to_string() + GG, "2 2 ".to_string() + GP, "1 2 ".to_string() + GP];
    let lines: Vec<&str> = lines.iter().map(|s| s.as_str()).collect();
    let scene = |dt: f64| gravity_scene(vec![atom(1, 1.0, [0.0, 0.0, 0.7501], [0.0; 3]), atom(2, 0.5, [0.0; 3], [0.0; 3])], &lines, dt, 3000, 1);
    let c = scene(1e-4).check();
    let p = c["pairs"].as_array().unwrap().iter().find(|p| p["types"] == "1-2").unwrap();
    let dt_max = p["dt_max_normal"].as_f64().unwrap();
    eprintln!("check: 1-2 {} dt_max_normal {dt_max:e}", p["kind"]);
    // The closed form: velocity Verlet on a damped spring is stable below h = (-c + sqrt(c^2 + 4 w^2)) / w^2, with
    // the grain's whole mass on the spring (w^2 = kn/m, the base is not integrated) and the mass_velocity dashpot
    // eta_n m_eff (m_eff of the grain and the d = 0.5 base sphere), c = eta_n m_eff / m: 4.447e-3.
    let (m, mb) = (mass(1.0), mass(0.5));
    let (w2, c) = (2e5 / m, 44.809 * (m * mb / (m + mb)) / m);
    let want = (-c + (c * c + 4.0 * w2).sqrt()) / w2;
    assert!((dt_max / want - 1.0).abs() < 1e-12 && (dt_max - 4.447e-3).abs() < 1e-6, "dt_max_normal {dt_max} (want {want})");
    for f in [0.1, 0.5, 0.9, 1.1, 2.0, 4.0] {
        let s = scene(f * dt_max);
        let (ours, theirs) = both(&s);
        let zs: Vec<f64> = ours.snaps.iter().map(|s| col(s, "z", 0)).collect();
        let top = zs.iter().skip(1).cloned().fold(f64::MIN, f64::max);
        let warns = s.check()["pairs"].as_array().unwrap().iter().find(|p| p["types"] == "1-2").unwrap()["warnings"].to_string();
        let lmp_summary = theirs.as_ref().map(|t| {
            let lz: Vec<f64> = t.snaps.iter().map(|s| col(s, "z", 0)).collect();
            format!("lmp exit ok {}, {} steps dumped, highest z {:.4e}, last z {:.4e}", t.ok, lz.len(), lz.iter().cloned().fold(f64::MIN, f64::max), lz.last().unwrap_or(&f64::NAN))
        });
        let headline = ours.text.lines().find(|l| l.starts_with("ERROR")).unwrap_or("").to_string();
        eprintln!("dt = {f} x limit: sablier ok {} after {} steps, highest z {top:.4e}; {headline}\n    {}\n    check: {warns}", ours.ok, zs.len(), lmp_summary.unwrap_or_default());
        if f < 1.0 {
            assert!(ours.ok, "{}", ours.text);
            assert_same(&ours, &theirs, &format!("dt {f}"));
            assert!(!warns.contains("normal contact mode unstable"));
            if f <= 0.1 {
                assert!(top <= 0.7501, "a resolved contact dissipates: no bounce above the drop height");
            } else {
                assert!(top > 0.7501 && warns.contains("under-resolved"), "under-resolved impacts gain energy and check says so");
            }
        } else {
            assert!(warns.contains("normal contact mode unstable"));
            if let Some(t) = &theirs {
                // lmp goes the same way, bit for bit while both run.
                let n = ours.snaps.len().min(t.snaps.len());
                for k in 0..n {
                    assert_eq!(ours.snaps[k].column("z"), t.snaps[k].column("z"), "step {}", k);
                }
            }
            // A lone grain leaves the contact as soon as the overlap oscillation outgrows the static deflection,
            // so the growth restarts at every impact instead of compounding: it bounces ever higher (or stops
            // with the guard once it moves a radius per step), it does not produce NaN.
            assert!(!ours.ok || top > 1.0, "unstable contacts must show: a guard stop or a grain flying off");
        }
    }
}

/// The thesis' tangential dashpot with light base spheres. With the base driven (as in the thesis), check gives
/// the grain-base pair a comfortable tangential margin (12 at dt = 1e-4, see tests/check_physics.rs). Were the
/// light d = 0.5 spheres free, the mass_velocity dashpot x_gamma_t eta_n m_eff against their 2/7 m rotational
/// mass makes c_t dt = 3.5 x 210.81 x 44.809 x m_g/(m_g + m_l) x dt = 2.94 > 2: a light sphere (type 1) resting
/// on a fixed grain (type 2), sliding sideways at 1e-3, in both codes (bit-identical) at dt = 1e-4 sees its
/// tangential force flip sign every step at the Coulomb cap, so friction averages out and the sphere keeps
/// sliding (slip still ~1e-3 after 500 steps); at dt = 2.5e-5 (c_t dt = 0.73) friction brakes it (measured
/// 4.9e-5 after 0.05 s; what is left is the normal contact's undamped-looking bounce unloading friction). The cap bounds the flip (|F_t| <= mu F_n), so this instability chatters instead of diverging:
/// the guard does not fire, and check's warning is the signal.
#[test]
fn thesis_tangential_dashpot_with_light_free_spheres() {
    let lines = ["* * ".to_string() + GP];
    let lines: Vec<&str> = lines.iter().map(|s| s.as_str()).collect();
    for dt in [1e-4, 2.5e-5] {
        let steps = (0.05 / dt) as usize;
        let s = gravity_scene(vec![atom(1, 0.5, [0.0, 0.0, 0.75 - 1e-7], [1e-3, 0.0, 0.0]), atom(2, 1.0, [0.0; 3], [0.0; 3])], &lines, dt, steps, 1);
        let c = s.check();
        let p = &c["pairs"][0];
        let margin = p["margin_tangential"].as_f64().unwrap();
        let (ours, theirs) = both(&s);
        assert!(ours.ok, "{}", ours.text);
        assert_same(&ours, &theirs, &format!("dt {dt}"));
        // Contact-point slip of the light sphere on the fixed grain (contact below the centre): v_x - R omega_y, R = 0.25.
        let fx: Vec<f64> = ours.snaps.iter().skip(1).map(|s| col(s, "fx", 0)).collect();
        let flips = fx.windows(2).filter(|w| w[0] * w[1] < 0.0).count() as f64 / (fx.len() - 1) as f64;
        let end = ours.snaps.last().unwrap();
        let slip = col(end, "vx", 0) - 0.25 * col(end, "omegay", 0);
        eprintln!("dt {dt:e}: check tangential margin {margin:.3} ({}); tangential force flips sign on {:.0} % of steps, slip after 0.05 s {slip:.2e} (from 1e-3)", p["warnings"], 100.0 * flips);
        if dt == 1e-4 {
            assert!(margin < 1.0 && p["warnings"].to_string().contains("tangential contact mode unstable"));
            assert!(flips > 0.9 && slip > 5e-4, "chatter expected");
            assert!(!ours.text.contains("unstable"), "the guard does not see a bounded chatter");
        } else {
            assert!(margin > 1.0);
            assert!(flips < 0.1 && slip.abs() < 1e-4, "a stable tangential mode must brake the slip (to below a tenth)");
        }
    }
}
