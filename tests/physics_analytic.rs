//! The DEM engine against closed-form contact mechanics; no `lmp` needed. Each case is a tiny deck run by the
//! sablier binary in a temporary folder, dumping every step with `%.17g`, read back with our dump reader.
//!
//! Normal contact, `pair_style granular` hooke + `damping mass_velocity` (docs/lammps-semantics.md, "The granular
//! contact law"): with overlap
//! δ = R_i + R_j − r and normal relative velocity δ' = −v_n, the force along the line of centres is
//! F = k_n δ − η_n m_eff v_n, so the overlap obeys the damped oscillator
//!
//!     m_eff δ'' = −k_n δ − γ δ',   γ = η_n m_eff        (mass_velocity: the dashpot is η_n times m_eff)
//!
//! Write β = γ / (2 m_eff) = η_n / 2 and ω_0² = k_n / m_eff. For β < ω_0 and δ(0) = 0, δ'(0) = v_0 the solution is
//! δ(t) = (v_0/ω_d) e^{−βt} sin(ω_d t) with ω_d = sqrt(ω_0² − β²). The overlap returns to zero (the contact test
//! r < R_i + R_j ends) at
//!
//!     t_col = π / ω_d = π / sqrt(k_n/m_eff − (η_n/2)²),
//!
//! where δ'(t_col) = −v_0 e^{−β t_col}: the normal restitution coefficient is
//!
//!     e_n = exp(−β t_col) = exp(−π (η_n/2) / sqrt(k_n/m_eff − (η_n/2)²)).
//!
//! (The dashpot pulls near the end, F < 0 for a while, since limit_damping is off; the formulas include that.)
//! fix wall/gran/region hooke has the same law with m_eff = m and γ = m γ_n (docs/lammps-semantics.md, "Granular
//! walls"), so there β = γ_n / 2.
//!
//! Discretisation, with β dt and ω dt as the small numbers (dt = t_col/50 gives ω dt = π/50 = 0.063):
//! * velocity Verlet's phase error lengthens nothing but shifts the frequency by (ω dt)²/24 = 1.6e-4 relative;
//! * the force at step n+1 sees the half-kicked velocity v_{n+1/2}, i.e. the dashpot lags by dt/2. To first order
//!   that adds γ (dt/2) ω² δ to the spring: k_eff = k (1 + β dt), so t_col shrinks by β dt / 2 relative;
//! * the contact starts and ends between steps, yet the dashpot acts on the whole first and last step with the
//!   full approach speed: up to β dt extra dissipation at each end, so ln e_n is off by at most ~2 β dt;
//! * counting whole steps in contact quantises t_col by ±dt (2 %).
//!
//! Hence: the step count to ±1, the duration measured between the free-flight lines on both sides of the contact
//! (exact outside it) to (ω dt)²/12 + β dt, and e_n to 2 β dt relative. Measured figures are given per test.

mod common;

use sablier::formats::dump_text::{DumpReader, Snapshot};

/// Mass of a d = 1, density 1.91 sphere, in LAMMPS's operation order (`AtomVecSphere::data_atom_post`).
fn sphere_mass(d: f64, density: f64) -> f64 {
    let r = 0.5 * d;
    density * (((4.0 * std::f64::consts::PI / 3.0) * r) * r) * r
}

const DUMP: &str = "dump d all custom 1 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\n\
                    dump_modify d format float %.17g sort id\n";

/// Runs `deck` (with `data` as data.in) with sablier and returns every snapshot.
fn run(deck: &str, data: &str) -> Vec<Snapshot> {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("in.deck"), deck).expect("write deck");
    std::fs::write(dir.path().join("data.in"), data).expect("write data");
    let out = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
    assert!(out.status.success(), "sablier failed on\n{}\n{}", deck, common::text(&out));
    DumpReader::open(dir.path().join("dump.out")).expect("open dump").map(|s| s.expect("dump snapshot")).collect()
}

fn col(s: &Snapshot, name: &str, atom: usize) -> f64 {
    s.column(name).unwrap_or_else(|| panic!("no column {}", name))[atom]
}

/// Atoms `(x, v, omega)`, d = 1, density 1.91, one type.
fn data_file(lo: [f64; 3], hi: [f64; 3], atoms: &[([f64; 3], [f64; 3], [f64; 3])]) -> String {
    let mut s = format!(
        "analytic test\n\n{} atoms\n1 atom types\n\n{:?} {:?} xlo xhi\n{:?} {:?} ylo yhi\n{:?} {:?} zlo zhi\n\nAtoms # sphere\n\n",
        atoms.len(),
        lo[0],
        hi[0],
        lo[1],
        hi[1],
        lo[2],
        hi[2]
    );
    for (i, (x, _, _)) in atoms.iter().enumerate() {
        s += &format!("{} 1 1.0 1.91 {:?} {:?} {:?}\n", i + 1, x[0], x[1], x[2]);
    }
    s += "\nVelocities\n\n";
    for (i, (_, v, w)) in atoms.iter().enumerate() {
        s += &format!("{} {:?} {:?} {:?} {:?} {:?} {:?}\n", i + 1, v[0], v[1], v[2], w[0], w[1], w[2]);
    }
    s
}

/// Analytic (t_col, e_n) of the damped linear spring: β = η/2 (mass_velocity), ω_0² = k/m_eff.
fn analytic(kn: f64, eta: f64, meff: f64) -> (f64, f64) {
    let beta = 0.5 * eta;
    let wd = (kn / meff - beta * beta).sqrt();
    let tcol = std::f64::consts::PI / wd;
    (tcol, (-beta * tcol).exp())
}

/// What one collision measured.
#[derive(Debug)]
struct Collision {
    /// Steps with δ > 0, times dt.
    counted: f64,
    steps_in_contact: usize,
    /// From the free-flight lines before and after the contact.
    duration: f64,
    restitution: f64,
    /// Kinetic energy (translational + rotational) after / before − 1.
    energy_change: f64,
}

/// Measures a collision from a dump; `overlap(s)` is δ at a snapshot, `vn(s)` the normal approach speed
/// (positive when approaching), `energy(s)` the kinetic energy.
fn measure(snaps: &[Snapshot], dt: f64, overlap: impl Fn(&Snapshot) -> f64, vn: impl Fn(&Snapshot) -> f64, energy: impl Fn(&Snapshot) -> f64) -> Collision {
    let d: Vec<f64> = snaps.iter().map(&overlap).collect();
    let first = d.iter().position(|&x| x > 0.0).expect("the spheres never touch");
    let last = first + d[first..].iter().position(|&x| x <= 0.0).expect("the contact never ends");
    assert!(first >= 2 && last + 1 < d.len(), "start the run earlier or make it longer");
    assert!(d[last..].iter().all(|&x| x <= 0.0), "a second contact");
    let steps_in_contact = last - first;
    // Outside the contact the motion is free, so each pair of steps lies on the exact straight line.
    let t = |k: usize| snaps[k].step as f64 * dt;
    let t_start = t(first - 1) - d[first - 1] / ((d[first - 1] - d[first - 2]) / dt);
    let t_end = t(last) - d[last] / ((d[last + 1] - d[last]) / dt);
    let end = snaps.last().expect("snapshots");
    Collision {
        counted: steps_in_contact as f64 * dt,
        steps_in_contact,
        duration: t_end - t_start,
        restitution: -vn(end) / vn(&snaps[0]),
        energy_change: energy(end) / energy(&snaps[0]) - 1.0,
    }
}

/// Two spheres head-on along x, approaching at 2u, contact after ~5.5 steps; no gravity, no friction (mu = 0).
/// dt defaults to t_col/50. The skin (0.1) holds the pair in the list from the setup build: with the si default
/// (0.001, delay 10) the soft springs' long steps would start the contact before the first rebuild, which
/// LAMMPS misses the same way (a "dangerous build").
fn head_on(kn: f64, eta: f64, u: f64, dt: Option<f64>) -> (Collision, f64, f64, f64) {
    let m = sphere_mass(1.0, 1.91);
    let meff = m * m / (m + m);
    let (tcol, e) = analytic(kn, eta, meff);
    let dt = dt.unwrap_or(tcol / 50.0);
    let gap = 2.0 * u * 5.5 * dt;
    let steps = (tcol / dt * 1.5).ceil() as i64 + 10;
    let data = data_file(
        [-5.0; 3],
        [5.0; 3],
        &[([-0.5 - gap / 2.0, 0.0, 0.0], [u, 0.0, 0.0], [0.0; 3]), ([0.5 + gap / 2.0, 0.0, 0.0], [-u, 0.0, 0.0], [0.0; 3])],
    );
    let deck = format!(
        "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.in\n\
         pair_style granular\npair_coeff * * hooke {kn:?} {eta:?} tangential linear_nohistory 0 0 damping mass_velocity\n\
         neighbor 0.1 bin\nneigh_modify delay 0\ntimestep {dt:?}\nfix 1 all nve/sphere\n{DUMP}run {steps}\n"
    );
    let snaps = run(&deck, &data);
    let c = measure(
        &snaps,
        dt,
        |s| 1.0 - (col(s, "x", 1) - col(s, "x", 0)),
        |s| col(s, "vx", 0) - col(s, "vx", 1),
        |s| 0.5 * m * (col(s, "vx", 0).powi(2) + col(s, "vx", 1).powi(2)),
    );
    (c, tcol, e, dt)
}

/// Tolerances from the time discretisation, shared by the damped cases (see the module comment): the duration to
/// (ω dt)²/12 + β dt, e_n to 2 β dt relative, with β = η/2; the step count to one step.
fn check_collision(what: &str, c: &Collision, tcol: f64, e: f64, dt: f64, beta: f64) {
    let w = std::f64::consts::PI / tcol;
    let dur = c.duration / tcol - 1.0;
    let de = c.restitution / e - 1.0;
    eprintln!(
        "{}: {} steps in contact (t_col/dt = {:.2}), t_col {:.6e} s vs {:.6e} s (rel {:.2e}); e_n {:.6} vs {:.6} (rel {:.2e})",
        what, c.steps_in_contact, tcol / dt, c.duration, tcol, dur, c.restitution, e, de
    );
    assert!((c.steps_in_contact as f64 - tcol / dt).abs() <= 1.0, "{}: {} steps in contact", what, c.steps_in_contact);
    assert!((c.counted - tcol).abs() <= dt);
    assert!(dur.abs() <= (w * dt).powi(2) / 12.0 + beta * dt, "{}: duration off by {:e}", what, dur);
    assert!(de.abs() <= (2.0 * beta * dt).max(1e-12), "{}: restitution off by {:e}", what, de);
}

/// k_n from 1e3 to 1e9 with dt = t_col/50. η_n is chosen per k_n for a damping ratio β/ω_0 = 0.05 (e_n = 0.8545),
/// so every stiffness is really damped. Measured, the same for every k_n (the problem is scale-free once dt follows
/// t_col): 50 steps in contact, duration −1.74e-3 relative (predicted −(ω dt)²/24 − β dt/2 = −1.73e-3), e_n
/// 0.853796 vs 0.854468 (−7.9e-4); tolerances 3.5e-3 and 6.3e-3 (β dt = 0.05 ω dt = 3.1e-3).
#[test]
fn head_on_collision_time_and_restitution_kn_1e3_to_1e9() {
    let meff = 0.5 * sphere_mass(1.0, 1.91);
    for p in 3..=9 {
        let kn = 10f64.powi(p);
        let eta = 2.0 * 0.05 * (kn / meff).sqrt();
        let (c, tcol, e, dt) = head_on(kn, eta, 0.1, None);
        check_collision(&format!("kn {:e}", kn), &c, tcol, e, dt, 0.5 * eta);
    }
}

/// Without damping the energy after the collision equals the energy before to 1e-6 (measured 2.67e-7 for every
/// k_n: velocity Verlet is symplectic, its error is the (ω dt)² of the contact's phase plus the force jump at the
/// contact onset between steps), and the duration is off by the integrator's phase error alone, (ω dt)²/24 =
/// 1.64e-4 (measured −1.64e-4).
#[test]
fn undamped_collision_conserves_energy() {
    for p in 3..=9 {
        let kn = 10f64.powi(p);
        let (c, tcol, _, dt) = head_on(kn, 0.0, 0.1, None);
        let w = std::f64::consts::PI / tcol;
        let dur = c.duration / tcol - 1.0;
        eprintln!("kn {:e} undamped: energy change {:.2e}, duration rel {:.2e}, e_n {:.12}", kn, c.energy_change, dur, c.restitution);
        assert!(c.energy_change.abs() <= 1e-6, "kn {:e}: energy changed by {:e}", kn, c.energy_change);
        assert!(dur.abs() <= (w * dt).powi(2) / 12.0, "kn {:e}: duration off by {:e}", kn, dur);
    }
}

/// The thesis' grain-grain pair as its deck writes it (Annex 1: kn 2e5, η_n 5.717, d = 1, density 1.91,
/// mass_velocity, timestep 1e-4), at a typical 0.5 m/s: t_col = 4.967e-3 s (49.7 steps) and e_n = 0.9859, not the
/// 0.972 of the thesis' Table 1, which would take the same η_n as an absolute dashpot (docs/lammps-semantics.md,
/// "The granular contact law"). Measured: 50 steps in contact, t_col 4.9660e-3 s (−3.1e-4 relative), e_n 0.98548 (−4.3e-4);
/// the e_n tolerance, 2 β dt = 5.7e-4 relative, separates 0.986 from 0.972 by twenty widths.
#[test]
fn thesis_grain_grain_contact() {
    let (kn, eta) = (2e5, 5.717);
    let (c, tcol, e, dt) = head_on(kn, eta, 0.5, Some(1e-4));
    check_collision("thesis grain-grain", &c, tcol, e, dt, 0.5 * eta);
    assert!((tcol - 4.967e-3).abs() < 1e-6 && (e - 0.9859).abs() < 1e-4, "analytic values: {} s, {}", tcol, e);
    // What an absolute dashpot (damping velocity: γ = η_n) would give: e = exp(−π (η/2m_eff) / ω_d).
    let meff = 0.5 * sphere_mass(1.0, 1.91);
    let (_, e_velocity) = analytic(kn, eta / meff, meff);
    assert!((e_velocity - 0.9720).abs() < 1e-3 && (c.restitution - e_velocity).abs() > 0.01);
}

/// A sphere dropped (no gravity) on the bottom cap of a cylinder with the thesis' grain-wall dashpot:
/// fix wall/gran/region hooke/history 2e5 NULL 44.809 NULL 0.596 1, so m_eff = m and β = γ_n/2 = 22.4 s⁻¹:
/// t_col = π/sqrt(k_n/m − β²) = 7.03e-3 s (70.3 steps at 1e-4) and e_n = 0.8542. Measured: 70 steps,
/// t_col −1.2e-3 relative, e_n 0.85498 (+9.1e-4); tolerances 2.4e-3 and 4.5e-3.
#[test]
fn wall_normal_restitution() {
    let (kn, gamma_n, dt) = (2e5, 44.809, 1e-4);
    let m = sphere_mass(1.0, 1.91);
    let (tcol, e) = analytic(kn, gamma_n, m);
    let u = 0.5;
    let z0 = 0.5 + u * 5.5 * dt;
    let data = data_file([-4.0, -4.0, -1.0], [4.0, 4.0, 11.0], &[([0.0, 0.0, z0], [0.0, 0.0, -u], [0.0; 3])]);
    let deck = format!(
        "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.in\n\
         region R cylinder z 0 0 3 0 10 units box\ntimestep {dt:?}\nfix 1 all nve/sphere\n\
         fix 3 all wall/gran/region hooke/history {kn:?} NULL {gamma_n:?} NULL 0.596 1 region R\n{DUMP}run 120\n"
    );
    let snaps = run(&deck, &data);
    let c = measure(&snaps, dt, |s| 0.5 - col(s, "z", 0), |s| -col(s, "vz", 0), |s| 0.5 * m * col(s, "vz", 0).powi(2));
    check_collision("wall", &c, tcol, e, dt, 0.5 * gamma_n);
}

/// Coulomb's law on a flat wall: a sphere resting on the bottom cap under gravity (at its equilibrium overlap
/// m g / k_n) is launched at v_0 = 1 m/s without spin. While it slips, |F_t| = μ F_n (to rounding) and it decelerates
/// at μ g while its spin grows at (μ m g R)/(0.4 m R²); at no step may |F_t| exceed μ F_n. Whatever the friction law
/// does in between, the wall force acts at the contact point (lever arm R in LAMMPS's `hooke_history`), so the angular
/// momentum about that point, m v R + 0.4 m R² ω, is conserved and the sphere ends rolling at v = 5/7 v_0, R ω = v.
/// Slip ends near t = v_0/(3.5 μ g) = 0.058 s (583 steps); the run lasts 3000. Measured: 579 Coulomb-limited
/// steps (the last at 579), max |F_t|/(μ F_n) − 1 = 2.2e-16; at mid-slip v within 2.5e-4 and ω within 1.7e-3
/// relative of the rigid-body values (the tangential dashpot, not Coulomb, takes over in the last steps of slip);
/// final v = 0.714285 against 5/7 = 0.714286, R ω = v to 3e-6; the angular momentum about the contact point is
/// conserved to 4.1e-14 relative over the 3000 steps.
#[test]
fn sliding_on_a_wall_obeys_coulomb_and_ends_rolling() {
    let (kn, mu, g, dt, v0) = (2e5, 0.5, 9.81, 1e-4, 1.0);
    let m = sphere_mass(1.0, 1.91);
    let z0 = 0.5 - m * g / kn;
    let data = data_file([-4.0, -4.0, -1.0], [4.0, 4.0, 11.0], &[([-2.0, 0.0, z0], [v0, 0.0, 0.0], [0.0; 3])]);
    let deck = format!(
        "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.in\n\
         region R cylinder z 0 0 3.5 0 10 units box\ntimestep {dt:?}\nfix 1 all nve/sphere\n\
         fix 2 all gravity {g:?} vector 0 0 -1\n\
         fix 3 all wall/gran/region hooke/history {kn:?} NULL 44.8 NULL {mu:?} 1 region R\n{DUMP}run 3000\n"
    );
    let snaps = run(&deck, &data);
    // The angular momentum about the contact point, m v_x R + 0.4 m R^2 omega_y: both half-kicks add the same
    // wall force to v and its moment (lever arm R exactly) to omega, gravity and the normal force have no arm, so
    // it is conserved at every step up to the rounding of those additions.
    let r = 0.5;
    let l = |s: &Snapshot| m * col(s, "vx", 0) * r + 0.4 * m * r * r * col(s, "omegay", 0);
    let l0 = l(&snaps[0]);
    let drift = snaps.iter().map(|s| (l(s) - l0).abs() / l0).fold(0.0, f64::max);
    eprintln!("wall slip: angular momentum about the contact point conserved to {:.2e} relative", drift);
    // Bound: the rounding of 2 x 2 additions per step to values of order one over 3000 steps, 12,000 x 1.1e-16
    // (measured 4.1e-14). A lever arm of R - delta/2 instead of R would break it by ~1e-5.
    assert!(drift <= 1e-12, "angular momentum about the contact point drifts by {drift:e} relative");
    let (mut slipping, mut worst) = (0usize, 0.0f64);
    let mut last_slip = 0;
    for s in &snaps[1..] {
        // Dumped forces are the totals after post_force: wall + gravity.
        let fn_ = col(s, "fz", 0) + m * g;
        let ft = col(s, "fx", 0).hypot(col(s, "fy", 0));
        let ratio = ft / (mu * fn_);
        worst = worst.max(ratio);
        if (ratio - 1.0).abs() <= 1e-12 {
            slipping += 1;
            last_slip = s.step;
        }
    }
    eprintln!("wall slip: {} Coulomb-limited steps, the last at step {}, max |F_t|/(mu F_n) - 1 = {:.2e}", slipping, last_slip, worst - 1.0);
    assert!(worst <= 1.0 + 1e-12, "|F_t| exceeded mu F_n by {:e}", worst - 1.0);
    // Slip from the first step without a pause, ending within 10 steps before t_roll (583 steps; measured 579:
    // the tangential dashpot, not Coulomb, carries the last few steps of slip).
    let t_roll = v0 / (3.5 * mu * g);
    assert!(slipping == last_slip as usize && (last_slip as f64) < t_roll / dt && t_roll / dt - last_slip as f64 <= 10.0, "slip phase: {} steps, last {}", slipping, last_slip);
    // Mid-slip kinematics: v = v_0 − μ g t, ω = 2.5 μ g t / R (the normal force is m g to ~1e-3 here).
    let mid = &snaps[(0.5 * t_roll / dt) as usize];
    let t = mid.step as f64 * dt;
    let (v, w) = (col(mid, "vx", 0), col(mid, "omegay", 0));
    eprintln!("mid-slip t = {:.4} s: v {:.6} vs {:.6}, omega {:.6} vs {:.6}", t, v, v0 - mu * g * t, w, 2.5 * mu * g * t / 0.5);
    assert!((v - (v0 - mu * g * t)).abs() < 2e-3 * v0);
    assert!((w - 2.5 * mu * g * t / 0.5).abs() < 2e-3 * v0 / 0.5);
    let end = snaps.last().expect("snapshots");
    let (v, w) = (col(end, "vx", 0), col(end, "omegay", 0));
    eprintln!("final: v {:.6} (5/7 v0 = {:.6}), R omega {:.6}", v, 5.0 / 7.0 * v0, 0.5 * w);
    // Rolling at 5/7 v_0 (the conserved angular momentum with R omega = v); what is left is the tangential spring's
    // damped oscillation, 1.4e-6 in v and 2.8e-6 in R omega - v at the end (measured), held to 1e-5.
    assert!((v / (5.0 / 7.0 * v0) - 1.0).abs() < 1e-5, "final speed {}", v);
    assert!((0.5 * w - v).abs() < 1e-5 * v, "not rolling: v {} R omega {}", v, 0.5 * w);
}
