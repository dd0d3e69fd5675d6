//! `sablier check --json` contact physics against measured collisions. The check's t_col and e_n come from the
//! closed-form damped oscillator (no dynamics run); here the same coefficients drive a two-sphere head-on
//! collision in sablier and in `lmp`, dumped every step, and the contact's duration (first to last step with
//! overlap) and restitution (relative normal velocity after / before) are measured from the dumps.
//!
//! Tolerances, from the discretisation (see tests/physics_analytic.rs for the derivation): the number of steps
//! with overlap is t_col/dt to within one step (contact start and end fall between steps), so the counted
//! duration matches t_col to ±dt (2 % at the Annex 1 dt = 1e-4 against t_col = 4.97e-3). The restitution to
//! 2 β dt + (ω dt)²/4 relative (β = η_n/2 for mass_velocity, ω = π/t_col: 5.7e-4 + 1.0e-3): the dashpot's
//! half-step lag at both ends gives the first term; the second is the spring switching on and off between
//! steps (the first and last overlaps are below v dt, so the stored energy jumps by up to k (v dt)²/2 against
//! m_eff v²/2 each time). A replica of velocity Verlet over 200 contact phases (start between steps) gives at
//! most 8.3e-4 = 0.21 (ω dt)² for this pair, and the deck below sits at that worst phase (measured 8.27e-4).

mod common;

use sablier::formats::dump_text::{DumpReader, Snapshot};
use serde_json::Value;

/// The Annex 1 grain-grain line, with its variables written out.
const ANNEX1_GG: &str = "hooke 2e5 5.717 tangential linear_history 68264 279.07 0.33 damping mass_velocity";

fn check_json(dir: &std::path::Path, deck: &str) -> Value {
    let out = common::sablier().current_dir(dir).args(["check", deck, "--json"]).output().expect("run check");
    assert!(out.status.success(), "check failed: {}", common::text(&out));
    serde_json::from_slice(&out.stdout).expect("check --json output is JSON")
}

fn pair<'a>(report: &'a Value, types: &str) -> &'a Value {
    report["pairs"].as_array().expect("pairs").iter().find(|p| p["types"] == types).unwrap_or_else(|| panic!("no pair {} in {}", types, report["pairs"]))
}

#[test]
fn annex1_grain_grain_pair_from_the_unchanged_deck() {
    // The thesis deck with its shipped data file: the mass comes from read_data (d = 1, density 1.91).
    let report = check_json(&common::root().join("inputs"), "annex1.in");
    let gg = pair(&report, "1-1");
    let (t, e) = (gg["t_col"].as_f64().unwrap(), gg["e_n"].as_f64().unwrap());
    eprintln!("annex1 1-1: t_col {:e}, e_n {}, steps {}, margins {} {}", t, e, gg["steps_per_collision"], gg["margin_normal"], gg["margin_tangential"]);
    assert_eq!(gg["kind"], "grain-grain");
    // The closed forms, from the deck's coefficients: m = 1.91 pi/6 (d = 1), m_eff = m/2; mass_velocity damping
    // gives beta = eta_n/2, omega = sqrt(kn/m_eff - beta^2), t_col = pi/omega, e_n = exp(-beta t_col) (the figures
    // the issue states: 4.97e-3 and 0.986).
    let (kn, eta_n, kt, x_gamma_t, dt) = (2e5, 5.717, 68264.0, 279.07, 1e-4);
    let m_eff = 0.5 * 1.91 * std::f64::consts::PI / 6.0;
    let beta = 0.5 * eta_n;
    let omega = (kn / m_eff - beta * beta).sqrt();
    let (t_want, e_want) = (std::f64::consts::PI / omega, (-beta * std::f64::consts::PI / omega).exp());
    assert!((t / t_want - 1.0).abs() < 1e-12 && (e / e_want - 1.0).abs() < 1e-12, "t_col {t} (want {t_want}), e_n {e} (want {e_want})");
    assert!((t - 4.97e-3).abs() < 0.005e-3 && (e - 0.986).abs() < 0.0005, "the issue's figures: t_col {t}, e_n {e}");
    assert!((gg["m_eff"].as_f64().unwrap() / m_eff - 1.0).abs() < 1e-12);
    // The thesis' tangential dashpot: c = 3.5 x_gamma_t eta_n = 5584 /s against the spring w^2 = kt/(2/7 m_eff):
    // the largest stable step h_max = (-c + sqrt(c^2 + 4 w^2)) / w^2 = 3.53e-4, margin h_max/dt = 3.53.
    let c = 3.5 * x_gamma_t * eta_n;
    let w2 = kt / (2.0 / 7.0 * m_eff);
    let margin = (-c + (c * c + 4.0 * w2).sqrt()) / w2 / dt;
    let mt = gg["margin_tangential"].as_f64().unwrap();
    assert!((mt / margin - 1.0).abs() < 1e-9, "tangential margin {mt} (want {margin})");
    // The grain-base pair is reported with the engine's mixing (geometric means), the base driven by fix move.
    let gb = pair(&report, "1-2");
    assert_eq!(gb["kind"], "grain-base");
    assert!(gb["m_dyn"].as_f64().unwrap() > gb["m_eff"].as_f64().unwrap());
}

fn two_sphere_files(dir: &std::path::Path, dt: f64, u: f64, steps: usize) {
    let gap = 0.002;
    let data = format!(
        "two spheres\n\n2 atoms\n1 atom types\n\n-5 5 xlo xhi\n-5 5 ylo yhi\n-5 5 zlo zhi\n\nAtoms # sphere\n\n\
         1 1 1.0 1.91 {:?} 0 0\n2 1 1.0 1.91 {:?} 0 0\n\nVelocities\n\n1 {u:?} 0 0 0 0 0\n2 {:?} 0 0 0 0 0\n",
        -0.5 - gap / 2.0,
        0.5 + gap / 2.0,
        -u
    );
    std::fs::write(dir.join("data.in"), data).unwrap();
    let deck = format!(
        "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.in\n\
         pair_style granular\npair_coeff * * {ANNEX1_GG}\nneighbor 0.1 bin\nneigh_modify delay 0\ntimestep {dt:?}\n\
         fix 1 all nve/sphere\ndump d all custom 1 dump.out id x vx\ndump_modify d format float %.17g sort id\nrun {steps}\n"
    );
    std::fs::write(dir.join("in.deck"), deck).unwrap();
}

/// (steps with overlap, restitution) of the head-on collision in `dir/dump.out`.
fn measure(dir: &std::path::Path) -> (usize, f64) {
    let snaps: Vec<Snapshot> = DumpReader::open(dir.join("dump.out")).expect("dump").map(|s| s.expect("snapshot")).collect();
    let x = |s: &Snapshot, k| s.column("x").unwrap()[k];
    let vx = |s: &Snapshot, k| s.column("vx").unwrap()[k];
    let overlap: Vec<f64> = snaps.iter().map(|s| 1.0 - (x(s, 1) - x(s, 0))).collect();
    let first = overlap.iter().position(|&d| d > 0.0).expect("the spheres never touch");
    let last = overlap.iter().rposition(|&d| d > 0.0).expect("contact");
    assert!(last + 1 < snaps.len() && overlap[first..=last].iter().all(|&d| d > 0.0), "one contact, ended before the run's end");
    let e = -(vx(snaps.last().unwrap(), 0) - vx(snaps.last().unwrap(), 1)) / (vx(&snaps[0], 0) - vx(&snaps[0], 1));
    (last - first + 1, e)
}

#[test]
fn check_prediction_matches_measured_collision_in_sablier_and_lmp() {
    let dir = tempfile::tempdir().unwrap();
    let dt = 1e-4;
    two_sphere_files(dir.path(), dt, 0.1, 150);
    let report = check_json(dir.path(), "in.deck");
    let p = pair(&report, "1-1");
    let (t_col, e_n) = (p["t_col"].as_f64().unwrap(), p["e_n"].as_f64().unwrap());
    // Same coefficients and mass as the Annex 1 deck: the same prediction.
    assert!((t_col - 4.9675e-3).abs() < 1e-7 && (e_n - 0.98590).abs() < 1e-5, "{} {}", t_col, e_n);
    let beta = 5.717 / 2.0;
    let w_dt = std::f64::consts::PI / t_col * dt;
    let mut programs = vec![("sablier", common::sablier())];
    if common::lmp_available() {
        programs.push(("lmp", common::lmp()));
    }
    for (name, cmd) in programs {
        let _ = std::fs::remove_file(dir.path().join("dump.out"));
        let out = common::run_in(cmd, dir.path(), "in.deck", &[]);
        assert!(out.status.success(), "{} failed: {}", name, common::text(&out));
        let (steps, e) = measure(dir.path());
        eprintln!("{}: {} steps with overlap ({:.4e} s) vs check t_col {:.4e} s = {:.2} steps; e {:.6} vs check {:.6} (rel {:.2e})", name, steps, steps as f64 * dt, t_col, t_col / dt, e, e_n, e / e_n - 1.0);
        assert!((steps as f64 * dt - t_col).abs() <= dt, "{}: contact lasted {} steps", name, steps);
        assert!((e / e_n - 1.0).abs() <= 2.0 * beta * dt + w_dt * w_dt / 4.0, "{}: e {} vs {}", name, e, e_n);
    }
}

/// The smooth-cylinder differential deck's `fix wall/gran/region hooke/history`: a wall has infinite mass, so
/// m_eff = m (1.91 pi/6) and the damping is m gamma_n (LAMMPS's `meff * gamman`): beta = gamma_n / 2 = 22.40,
/// omega_0^2 = kn / m, against the closed form computed here from the deck's values (kn 2e5, gamma_n 44.809).
#[test]
fn region_wall_contact_uses_the_wall_law() {
    let dir = common::root();
    let out = common::sablier().current_dir(&dir).args(["check", "tests/decks/smooth_cyl.in", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", common::text(&out));
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = report["pairs"].as_array().unwrap().iter().find(|p| p["kind"] == "grain-region-wall").expect("a wall contact");
    let m = 1.91 * std::f64::consts::PI / 6.0;
    let beta = 44.809 / 2.0;
    let wd = (2e5 / m - beta * beta).sqrt();
    let (t, e) = (std::f64::consts::PI / wd, (-beta * std::f64::consts::PI / wd).exp());
    eprintln!("wall: t_col {} vs {t}, e_n {} vs {e}", w["t_col"], w["e_n"]);
    assert!((w["m_eff"].as_f64().unwrap() / m - 1.0).abs() < 1e-12);
    assert!((w["t_col"].as_f64().unwrap() / t - 1.0).abs() < 1e-12);
    assert!((w["e_n"].as_f64().unwrap() / e - 1.0).abs() < 1e-12);
}
