//! `sablier check --json` contact physics against measured collisions. For Hooke's laws the check's t_col and e_n
//! come from the closed-form damped oscillator (no dynamics run); for the others (Hertz-type, DMT, JKR) from the
//! one-contact equation integrated at the deck's dt (`stability::collide`, tested here against closed forms).
//! The same coefficients drive a head-on collision in sablier and in `lmp`, dumped every step, and the contact's
//! duration and restitution (relative normal velocity after / before) are measured from the dumps.
//!
//! The Hooke tolerances below:
//! Tolerances, from the discretisation (see tests/physics_analytic.rs for the derivation): the number of steps
//! with overlap is t_col/dt to within one step (contact start and end fall between steps), so the counted
//! duration matches t_col to ±dt (2 % at the Annex 1 dt = 1e-4 against t_col = 4.97e-3). The restitution to
//! 2 β dt + (ω dt)²/4 relative (β = η_n/2 for mass_velocity, ω = π/t_col: 5.7e-4 + 1.0e-3): the dashpot's
//! half-step lag at both ends gives the first term; the second is the spring switching on and off between
//! steps (the first and last overlaps are below v dt, so the stored energy jumps by up to k (v dt)²/2 against
//! m_eff v²/2 each time). A replica of velocity Verlet over 200 contact phases (start between steps) gives at
//! most 8.3e-4 = 0.21 (ω dt)² for this pair, and the deck below sits at that worst phase (measured 8.27e-4).

mod common;

use sablier::engine::contact::stability;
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

#[test]
fn collide_matches_the_damped_oscillator_at_a_fine_step() {
    // A linear law stepped at 2000 steps per collision: velocity Verlet's phase error is (omega dt)^2 / 24
    // = 1e-7 relative, and a spring that switches on at a step (overlap 0 exactly) adds nothing; the end is
    // interpolated linearly where the overlap changes at v dt per step and curves by (omega dt)^2 / 2 of that,
    // 1.2e-6 of one step, 6e-10 of t_col. 1e-5 on t_col leaves a factor 100.
    // The restitution is also off by the dashpot's half-step lag, up to 2 beta dt (the tolerance of the Hooke test
    // above, with its (omega dt)^2 / 4 for the spring switching between steps): 1.4e-5 here, which the integration
    // must show, being fix nve/sphere's discretisation and not the continuous solution.
    let (kn, gamma, m, v0) = (2e5, 5.717 * 0.5, 0.5, 0.7);
    let (t, e) = stability::damped_oscillator(kn, gamma, m);
    let t = t.unwrap();
    let dt = t / 2000.0;
    let force = |d: f64, v: f64| kn * d + gamma * v;
    let c = stability::collide(&force, 0.0, 0.0, 1.0, m, v0, dt);
    assert_eq!(c.failure, None);
    let (tn, en) = (c.t_col.unwrap(), c.e_n);
    let (beta, w_dt) = (gamma / (2.0 * m), std::f64::consts::PI / t * dt);
    assert!((tn / t - 1.0).abs() < 1e-5, "t_col {tn} against {t}");
    assert!((en / e - 1.0).abs() <= 2.0 * beta * dt + w_dt * w_dt / 4.0, "e_n {en} against {e}");
    assert!((en / e - 1.0).abs() > 0.1 * beta * dt, "e_n {en} shows no half-step lag of the dashpot against {e}");
}

#[test]
fn collide_matches_hertz_without_damping() {
    // F = K d^(3/2): energy gives d_max = (5 m v0^2 / (4 K))^(2/5) and t_col = 2 d_max / v0 times
    // int_0^1 (1 - x^(5/2))^(-1/2) dx = Gamma(2/5) Gamma(1/2) / (5/2 Gamma(9/10)) (a Beta function), e_n = 1.
    // At 1000 steps per collision velocity Verlet's phase error is (pi/1000)^2 / 24 = 4e-7 and its energy
    // error vanishes once the force does (separated spheres); 1e-5 leaves a factor 25.
    let (gamma_2_5, gamma_9_10) = (2.218_159_543_757_688, 1.068_628_702_119_319_4);
    let integral = gamma_2_5 * std::f64::consts::PI.sqrt() / (2.5 * gamma_9_10);
    let (k, m, v0): (f64, f64, f64) = (1e5, 0.5, 1.0);
    let d_max = (5.0 * m * v0 * v0 / (4.0 * k)).powf(0.4);
    let t = 2.0 * d_max / v0 * integral;
    let force = |d: f64, _v: f64| k * d * d.sqrt();
    let c = stability::collide(&force, 0.0, 0.0, 1.0, m, v0, t / 1000.0);
    assert_eq!(c.failure, None);
    assert!((c.t_col.unwrap() / t - 1.0).abs() < 1e-5, "t_col {:?} against {t}", c.t_col);
    assert!((c.e_n - 1.0).abs() < 1e-5, "e_n {}", c.e_n);
    assert!((c.delta_max / d_max - 1.0).abs() < 1e-5, "delta_max {} against {d_max}", c.delta_max);
}

#[test]
fn collide_reports_a_law_too_soft_to_stop_the_impact() {
    // Energy 1/2 m v0^2 = 0.25 against at most 1/2 k through^2 = 0.005 stored at the centres' meeting.
    let force = |d: f64, _v: f64| 10.0 * d;
    let c = stability::collide(&force, 0.0, 0.0, 0.1, 0.5, 1.0, 1e-4);
    assert!(c.t_col.is_none() && c.failure.is_some_and(|f| f.contains("pass through")), "{c:?}");
}

/// Two grains (d = 1, density 1.91: m = pi/6 x 1.91 = 1.0) meeting head-on at a relative speed of 1, `check`'s
/// impact speed without gravity; `pair` holds the pair_style and pair_coeff lines.
fn rebound_pair_files(dir: &std::path::Path, pair: &str) {
    // The gap closes after exactly 20 steps (0.002 = 20 v dt), so the first overlap is v dt, as in check's
    // integration that starts at overlap 0 on a step.
    let data = "two spheres\n\n2 atoms\n1 atom types\n\n-5 5 xlo xhi\n-5 5 ylo yhi\n-5 5 zlo zhi\n\nAtoms # sphere\n\n\
                1 1 1.0 1.91 -0.501 0 0\n2 1 1.0 1.91 0.501 0 0\n\nVelocities\n\n1 0.5 0 0 0 0 0\n2 -0.5 0 0 0 0 0\n";
    std::fs::write(dir.join("data.in"), data).unwrap();
    let deck = format!(
        "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.in\n{pair}\n\
         neighbor 0.1 bin\nneigh_modify delay 0\ntimestep 1e-4\nfix 1 all nve/sphere\n\
         dump d all custom 1 dump.out id x vx fx\ndump_modify d format float %.17g sort id\nrun 600\n"
    );
    std::fs::write(dir.join("in.deck"), deck).unwrap();
}

/// One grain falling at 1 onto `fix wall/gran ... zplane 0 NULL` with the law `wall`, its centre `z0` at step 0.
fn rebound_wall_files(dir: &std::path::Path, wall: &str, z0: f64) {
    let data = format!("one sphere\n\n1 atoms\n1 atom types\n\n-5 5 xlo xhi\n-5 5 ylo yhi\n-1 5 zlo zhi\n\nAtoms # sphere\n\n1 1 1.0 1.91 0 0 {z0:?}\n\nVelocities\n\n1 0 0 -1 0 0 0\n");
    std::fs::write(dir.join("data.in"), data).unwrap();
    let deck = format!(
        "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.in\ntimestep 1e-4\n\
         fix 1 all nve/sphere\nfix w all wall/gran {wall} zplane 0 NULL\n\
         dump d all custom 1 dump.out id z vz fz\ndump_modify d format float %.17g sort id\nrun 600\n"
    );
    std::fs::write(dir.join("in.deck"), deck).unwrap();
}

/// (steps on which atom 1 feels a force, restitution of the velocity `v` column between the first and last
/// snapshot, the relative one for two atoms).
fn rebound(dir: &std::path::Path, v: &str, f: &str) -> (usize, f64) {
    let snaps: Vec<Snapshot> = DumpReader::open(dir.join("dump.out")).expect("dump").map(|s| s.expect("snapshot")).collect();
    let rel = |s: &Snapshot| {
        let c = s.column(v).unwrap();
        if c.len() == 2 { c[0] - c[1] } else { c[0] }
    };
    let forced: Vec<usize> = snaps.iter().enumerate().filter(|(_, s)| s.column(f).unwrap()[0] != 0.0).map(|(k, _)| k).collect();
    let (first, last) = (forced[0], *forced.last().expect("a contact"));
    assert!(last + 1 < snaps.len() && forced.len() == last - first + 1, "one contact, ended before the run's end");
    (forced.len(), -rel(snaps.last().unwrap()) / rel(&snaps[0]))
}

/// FixWallGran::pulloff_distance for a JKR wall of the material (E, nu, cohesion) on a grain of radius r, with the
/// wall's stiffness 4/3 E / (2 (1 - nu)) (fix_wall_gran.cpp's FOURTHIRDS literal) and E = 3/4 of it. LAMMPS's
/// contact radius there has r where the pair's has R_eff^2 (its quirk, which sets where the wall's contact starts).
fn wall_pulloff(e_mod: f64, nu: f64, coh: f64, r: f64) -> f64 {
    let e = e_mod / (2.0 * (1.0 - nu)) * 1.333333333333333 * 0.75;
    let a = (9.0 * std::f64::consts::PI * coh * r / (4.0 * e)).cbrt();
    a * a / r - 2.0 * (std::f64::consts::PI * coh * a / e).sqrt()
}

/// `check`'s integrated collision for the laws without a closed form (Hertz, hertz/material, DMT, JKR, the
/// classic hertz/history), against the rebound `lmp` and sablier run of the same deck, a row per law: two grains,
/// and a grain on a plane wall. check steps the one-contact equation as fix nve/sphere does, from overlap 0 (a JKR
/// wall: minus its pull-off distance) on a step at the deck's dt; each deck starts its contact on a step too, so
/// the runs see the same overlaps but for the rounding of positions near 0.5 (1.1e-16 against overlaps of 1e-4 to
/// 1e-2: 1e-12 relative per step, ~1e-10 over 300 steps), and the restitution agrees to 1e-9 (measured: 1e-13).
/// The JKR wall's grain starts 1e-4 of a step short of the pull-off distance; over a whole step's phase lmp's
/// restitution moves by 4e-4 (measured, 0.99323 to 0.99365), so that offset is worth 4e-8: 1e-6. The steps with a
/// force are t_col/dt to within one (the contact ends between steps).
#[test]
fn integrated_collisions_match_the_rebound_in_lmp() {
    let dir = tempfile::tempdir().unwrap();
    let dt = 1e-4;
    let (e_jkr, nu_jkr, coh_jkr) = (1e6, 0.3, 1.0);
    let jkr_z0 = 0.5 + wall_pulloff(e_jkr, nu_jkr, coh_jkr, 0.5) + 20.0 * dt + 1e-4 * dt;
    // (row, deck, tolerance on e_n)
    let rows: &[(&str, &dyn Fn(&std::path::Path), f64)] = &[
        ("hertz viscoelastic", &|d| rebound_pair_files(d, "pair_style granular\npair_coeff * * hertz 2e5 20 damping viscoelastic tangential linear_history 68264 1 0.33"), 1e-9),
        ("hertz/material tsuji", &|d| rebound_pair_files(d, "pair_style granular\npair_coeff * * hertz/material 1e6 0.5 0.3 damping tsuji tangential mindlin NULL 1 0.3"), 1e-9),
        ("dmt", &|d| rebound_pair_files(d, "pair_style granular\npair_coeff * * dmt 1e6 0.5 0.3 1 tangential mindlin NULL 1 0.3"), 1e-9),
        ("jkr viscoelastic", &|d| rebound_pair_files(d, "pair_style granular\npair_coeff * * jkr 1e6 20 0.3 1 damping viscoelastic tangential mindlin NULL 1 0.3"), 1e-9),
        ("gran/hertz/history", &|d| rebound_pair_files(d, "pair_style gran/hertz/history 2e5 NULL 50 NULL 0.5 1\npair_coeff * *"), 1e-9),
        ("wall hertz/material", &|d| rebound_wall_files(d, "granular hertz/material 1e6 20 0.3 damping viscoelastic tangential mindlin NULL 1 0.3", 0.502), 1e-9),
        ("wall dmt", &|d| rebound_wall_files(d, "granular dmt 1e6 0.5 0.3 1 tangential mindlin NULL 1 0.3", 0.502), 1e-9),
        ("wall hertz/history", &|d| rebound_wall_files(d, "hertz/history 2e5 NULL 50 NULL 0.5 1", 0.502), 1e-9),
        ("wall jkr", &|d| rebound_wall_files(d, &format!("granular jkr {e_jkr:?} 20 {nu_jkr:?} {coh_jkr:?} damping viscoelastic tangential mindlin NULL 1 0.3"), jkr_z0), 1e-6),
    ];
    for (row, write, tol) in rows {
        write(dir.path());
        let report = check_json(dir.path(), "in.deck");
        let c = &report["runs"][0]["contacts"][0];
        assert!(c["failure"].is_null(), "{row}: {c}");
        let (t_col, e_n) = (c["t_col"].as_f64().unwrap_or_else(|| panic!("{row}: no t_col in {c}")), c["e_n"].as_f64().unwrap());
        let wall = row.starts_with("wall");
        assert_eq!(c["kind"], if wall { "grain-wall" } else { "grain-grain" }, "{row}");
        let mut programs = vec![("sablier", common::sablier())];
        if common::lmp_available() {
            programs.push(("lmp", common::lmp()));
        }
        for (name, cmd) in programs {
            let _ = std::fs::remove_file(dir.path().join("dump.out"));
            let out = common::run_in(cmd, dir.path(), "in.deck", &[]);
            assert!(out.status.success(), "{row}: {name} failed: {}", common::text(&out));
            let (steps, e) = if wall { rebound(dir.path(), "vz", "fz") } else { rebound(dir.path(), "vx", "fx") };
            eprintln!("{row}: {name} {steps} steps with a force, e {e:.15} | check t_col/dt {:.3}, e_n {e_n:.15} (rel {:.1e})", t_col / dt, e / e_n - 1.0);
            assert!((steps as f64 - t_col / dt).abs() <= 1.0, "{row}: {name}: {steps} steps against t_col/dt {}", t_col / dt);
            assert!((e / e_n - 1.0).abs() <= *tol, "{row}: {name}: e {e} against check's {e_n}");
        }
    }
}

/// A classic pair style keeps its one law in `pair_style`'s arguments, not in the type table: check reads kn,
/// gamman and xmu from there. gran/hooke/history with xmu = 0 is frictionless (LAMMPS caps the shear force at
/// xmu |F_n| = 0); with xmu = 0.4 it is not, and t_col, e_n are the damped oscillator's with the dashpot
/// m_eff gamman (`PairGranHookeHistory::compute`): beta = gamman / 2 for two free grains of equal mass.
#[test]
fn classic_styles_are_analysed_with_their_own_coefficients() {
    let dir = tempfile::tempdir().unwrap();
    let (kn, gamman) = (2e5, 50.0);
    for xmu in [0.0, 0.4] {
        rebound_pair_files(dir.path(), &format!("pair_style gran/hooke/history {kn:?} NULL {gamman:?} NULL {xmu:?} 1\npair_coeff * *"));
        let report = check_json(dir.path(), "in.deck");
        let c = &report["runs"][0]["contacts"][0];
        let m_eff = 0.5 * 1.91 * std::f64::consts::PI / 6.0;
        let beta = gamman / 2.0;
        let wd = (kn / m_eff - beta * beta).sqrt();
        let (t, e) = (std::f64::consts::PI / wd, (-beta * std::f64::consts::PI / wd).exp());
        assert!((c["t_col"].as_f64().unwrap() / t - 1.0).abs() < 1e-12, "xmu {xmu}: t_col {} against {t}", c["t_col"]);
        assert!((c["e_n"].as_f64().unwrap() / e - 1.0).abs() < 1e-12, "xmu {xmu}: e_n {} against {e}", c["e_n"]);
        assert_eq!(c["coulomb"]["mu"].as_f64(), Some(xmu), "{c}");
        let regime = c["coulomb"]["regime"].as_str().unwrap();
        assert_eq!(regime.starts_with("frictionless"), xmu == 0.0, "xmu {xmu}: {regime}");
    }
}
