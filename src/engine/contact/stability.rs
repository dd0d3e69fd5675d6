//! What a contact law does to one collision, without running the dynamics: collision time and
//! restitution from the damped-oscillator solution, and the explicit-integration margins of the
//! normal and tangential dashpots under velocity Verlet. LAMMPS has no counterpart (its doc pages
//! `pair_granular.rst` and `fix_wall_gran.rst` give the force laws this solves).
//!
//! The normal overlap obeys M δ'' = −k δ − γ δ' where M is the reduced mass of the sides that move
//! freely (a wall, or a sphere driven by `fix move`, has infinite mass here) and γ the dashpot
//! coefficient of the law in force (mass_velocity: η_n m_eff with LAMMPS's m_eff of the two rmass,
//! which differs from M when one side is driven). With β = γ/2M and ω₀² = k/M:
//! t_col = π / sqrt(ω₀² − β²) and e_n = exp(−β t_col) (the thesis' eq. 13 and 15 for general M, γ).
//!
//! Velocity Verlet as `fix nve/sphere` runs it evaluates the force from x_{n+1} and the half-kicked
//! velocity v_{n+1/2}, so in (x_n, v_{n-1/2}) it is the map v' = (1 − c h) v − ω² h x, x' = x + h v'
//! with c = γ/M. Its trace is 2 − ω²h² − c h and its determinant 1 − c h; Jury's conditions give
//! stability iff ω²h² + 2 c h ≤ 4, i.e. h ≤ h_max = (−c + sqrt(c² + 4ω²)) / ω² (2/ω without
//! damping, 2/c without a spring). The margin is h_max / dt: below 1 the step grows every mode.
//! Tangentially the same map holds with the tangential spring and dashpot and the mass that a force
//! at the contact point sees: a solid sphere (I = 2/5 m R²) answers with 1/m + R²/I = 7/(2m), the
//! 2/7 rotational factor. The Coulomb cap bounds the tangential force, so past the margin a sliding
//! contact chatters instead of diverging; a sticking one diverges until it slides.

use serde::Serialize;

/// Solid-sphere inertia prefactor, as `fix nve/sphere` uses.
const INERTIA: f64 = 0.4;

/// One side of a contact: its atom's mass and radius, and whether the integrator moves it in
/// response to forces (false for a `fix move`-driven or unintegrated atom and for a wall).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Side {
    pub mass: f64,
    pub radius: f64,
    pub free: bool,
}

/// The normal damping law, enough to evaluate γ at an overlap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NormalDashpot {
    /// γ independent of the overlap (velocity, mass_velocity, tsuji; wall hooke).
    Linear(f64),
    /// viscoelastic: γ = g sqrt(δ R_eff).
    Viscoelastic { g: f64, r_eff: f64 },
}

/// A contact law reduced to what the one-collision analysis needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Law {
    pub kn: f64,
    pub dashpot: NormalDashpot,
    /// Tangential spring stiffness (0 without history).
    pub kt: f64,
    /// Tangential dashpot coefficient per unit γ_n (pair: x_gamma_t) or absolute (wall), see `gamma_t`.
    pub gamma_t: TangentialDashpot,
    pub mu: f64,
    pub limit_damping: bool,
}

/// The tangential dashpot: pair granular multiplies the normal dashpot by x_gamma_t; the wall's is absolute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TangentialDashpot {
    TimesNormal(f64),
    Absolute(f64),
}

/// How friction shapes an oblique impact.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Coulomb {
    pub mu: f64,
    /// Tangential over normal approach speed above which the sliding force available (see
    /// `sliding_force_per_slip`) exceeds μ F_n at the peak normal force: such impacts slide at μ F_n throughout.
    pub sliding_above_vt_over_vn: f64,
    /// Largest sustained tangential force per unit slip velocity: kt / c_t with a tangential spring,
    /// the dashpot coefficient without one.
    pub sliding_force_per_slip: f64,
    pub regime: String,
}

/// The one-collision analysis of a contact law between two sides.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// LAMMPS's m_eff = m_i m_j / (m_i + m_j) of the force law (m_i for a wall).
    pub m_eff: f64,
    /// Reduced mass of the free sides, which sets the dynamics.
    pub m_dyn: f64,
    /// None when the contact is overdamped (the spheres never separate by the spring).
    pub t_col: Option<f64>,
    pub e_n: f64,
    pub steps_per_collision: Option<f64>,
    pub margin_normal: f64,
    pub margin_tangential: f64,
    /// Largest stable timestep of the normal and tangential contact modes.
    pub dt_max_normal: f64,
    pub dt_max_tangential: f64,
    /// c dt of the tangential dashpot: above 1 the sticking velocity flips sign every step.
    pub tangential_damping_per_step: f64,
    pub coulomb: Coulomb,
    /// Impact speed at which a nonlinear law (viscoelastic, limit_damping, Hertz-type, DMT, JKR) was evaluated.
    pub v_ref: Option<f64>,
    /// How t_col and e_n were obtained: the closed form, or which integration.
    pub method: String,
    /// Why an integrated collision has no outcome (it diverged, or the spheres pass through each other).
    pub failure: Option<String>,
}

/// Below this many steps per collision the contact is under-resolved (LAMMPS's granular
/// howto suggests t_col/dt of 50 or more; 10 is where e_n errors reach several per cent).
pub const MIN_STEPS: f64 = 10.0;
/// A margin below this is thin: one collision at twice the impact speed, or a lighter atom, could cross it.
pub const THIN_MARGIN: f64 = 2.0;

/// Largest stable h of the map described in the module header.
pub fn h_max(omega_sq: f64, c: f64) -> f64 {
    if omega_sq <= 0.0 {
        return if c > 0.0 { 2.0 / c } else { f64::INFINITY };
    }
    (-c + (c * c + 4.0 * omega_sq).sqrt()) / omega_sq
}

/// Closed-form collision time and restitution of the linear damped oscillator.
pub fn damped_oscillator(kn: f64, gamma: f64, m: f64) -> (Option<f64>, f64) {
    let beta = gamma / (2.0 * m);
    let wd2 = kn / m - beta * beta;
    if wd2 <= 0.0 {
        return (None, 0.0);
    }
    let t = std::f64::consts::PI / wd2.sqrt();
    (Some(t), (-beta * t).exp())
}

/// A nonlinear collision (viscoelastic dashpot or limit_damping) integrated with RK4 at 20,000 steps
/// per linear collision time, from δ = 0, δ' = v0 until the overlap closes. Returns (t_col, e_n, γ_max).
fn integrate_collision(law: &Law, m: f64, v0: f64) -> (Option<f64>, f64, f64) {
    let gamma = |d: f64| match law.dashpot {
        NormalDashpot::Linear(g) => g,
        NormalDashpot::Viscoelastic { g, r_eff } => g * (d.max(0.0) * r_eff).sqrt(),
    };
    // The repulsive force k δ + γ δ' (δ' > 0 while approaching), clipped at 0 with limit_damping.
    let acc = |d: f64, v: f64| {
        let mut f = law.kn * d + gamma(d) * v;
        if law.limit_damping && f < 0.0 {
            f = 0.0;
        }
        -f / m
    };
    let t_lin = std::f64::consts::PI * (m / law.kn).sqrt();
    let h = t_lin / 20000.0;
    let (mut d, mut v, mut t, mut gmax) = (0.0f64, v0, 0.0f64, 0.0f64);
    // 100 linear collision times: an overdamped overlap creeps back to zero only asymptotically.
    for _ in 0..2_000_000 {
        let (k1x, k1v) = (v, acc(d, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(d + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(d + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, acc(d + h * k3x, v + h * k3v));
        let dn = d + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        gmax = gmax.max(gamma(dn));
        if dn <= 0.0 && t > 0.0 {
            let frac = d / (d - dn);
            let v_end = v + frac * (vn - v);
            return (Some(t + frac * h), (-v_end / v0).max(0.0), gmax);
        }
        d = dn;
        v = vn;
        t += h;
    }
    (None, 0.0, gmax)
}

/// The masses a contact between `a` and `b` (None: a wall) moves: LAMMPS's m_eff, the reduced mass of the free
/// sides, and the mass a tangential force at the contact point sees. None when neither side moves freely.
fn masses(a: Side, b: Option<Side>) -> Option<(f64, f64, f64)> {
    let sides: Vec<Side> = std::iter::once(a).chain(b).collect();
    let m_eff = match b {
        Some(b) => a.mass * b.mass / (a.mass + b.mass),
        None => a.mass,
    };
    let inv_m: f64 = sides.iter().filter(|s| s.free).map(|s| 1.0 / s.mass).sum();
    if inv_m == 0.0 {
        return None;
    }
    let inv_mt: f64 = sides.iter().filter(|s| s.free).map(|s| 1.0 / s.mass + 1.0 / (INERTIA * s.mass)).sum();
    Some((m_eff, 1.0 / inv_m, 1.0 / inv_mt))
}

/// Analyses `law` between `a` and `b` (None: a wall) at timestep `dt`; `v_ref` is the impact speed
/// for nonlinear laws. Returns None when neither side moves freely (the contact has no dynamics).
pub fn analyse(law: &Law, a: Side, b: Option<Side>, dt: f64, v_ref: f64) -> Option<Analysis> {
    let (m_eff, m_dyn, m_t) = masses(a, b)?;
    let nonlinear = law.limit_damping || matches!(law.dashpot, NormalDashpot::Viscoelastic { .. });
    let (t_col, e_n, gamma_max) = if nonlinear {
        integrate_collision(law, m_dyn, v_ref)
    } else {
        let NormalDashpot::Linear(g) = law.dashpot else { unreachable!("checked just above: the law is linear") };
        let (t, e) = damped_oscillator(law.kn, g, m_dyn);
        (t, e, g)
    };
    let gamma_t = match law.gamma_t {
        TangentialDashpot::TimesNormal(x) => x * gamma_max,
        TangentialDashpot::Absolute(g) => g,
    };
    let method = if nonlinear { "integrated (RK4, 20000 steps per linear collision time)" } else { "closed form (damped oscillator)" };
    // Peak normal force per unit approach speed, undamped: sqrt(k M) (the dashpot lowers it slightly).
    let o = Outcome { t_col, e_n, kn: law.kn, gamma_n: gamma_max, kt: law.kt, gamma_t, peak_fn: (law.kn * m_dyn).sqrt(), v_ref: nonlinear.then_some(v_ref), method };
    Some(report(&o, law.mu, m_eff, m_dyn, m_t, dt))
}

/// A law with no closed-form collision (Hertz-type, DMT, JKR): the normal force of a head-on contact at overlap
/// `d` and approach speed `v` (repulsive positive) as the engine's own law evaluates it, where the contact ends,
/// and the tangential spring and dashpot at an overlap (a Mindlin spring and the dashpots grow with it).
pub struct Numeric<'a> {
    pub force: &'a dyn Fn(f64, f64) -> f64,
    /// The overlap above which a contact starts (0; a JKR wall's contact starts where it ends) and the overlap
    /// below which it ends (0, or JKR's pull-off overlap).
    pub start: f64,
    pub end: f64,
    /// The overlap at which the centres meet: a pair's radius sum, a wall's radius.
    pub through: f64,
    pub tangential: &'a dyn Fn(f64) -> (f64, f64),
    pub mu: f64,
}

/// One head-on collision stepped as `fix nve/sphere` steps it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// From touching (the overlap `start`) to the overlap crossing `end`, both interpolated between steps; None when the
    /// contact did not end within the step budget (overdamped, or stuck by adhesion).
    pub t_col: Option<f64>,
    /// Separation speed over impact speed; 0 when the contact did not end.
    pub e_n: f64,
    pub delta_max: f64,
    pub force_max: f64,
    /// Why the collision has no outcome: it diverged (the step is unstable for this law), or the overlap reached
    /// `through` (the spheres pass through each other).
    pub failure: Option<&'static str>,
}

/// The two-sphere collision integrated at timestep `dt` with the reduced mass `m`, from overlap 0 at approach
/// speed `v0`: velocity Verlet as `fix nve/sphere` (half kick, drift, force at the new overlap and the half-step
/// velocity, half kick), so t_col and e_n are what a run at this dt gives, discretisation error included.
/// `through` is the overlap at which the centres meet (a pair's radius sum, a wall's radius).
#[allow(clippy::too_many_arguments)]
pub fn collide(force: &dyn Fn(f64, f64) -> f64, start: f64, end: f64, through: f64, m: f64, v0: f64, dt: f64) -> Collision {
    // Enough for a contact resolved by a thousandth of a step up to a million steps per collision.
    const BUDGET: usize = 10_000_000;
    let half = 0.5 * dt / m;
    let (mut d, mut v, mut f) = (start, v0, 0.0f64);
    let (mut delta_max, mut force_max) = (start, 0.0f64);
    // `v` is the approach speed and `f` repulsive: a kick slows the approach.
    for step in 0..BUDGET {
        v -= half * f;
        let d_new = d + dt * v;
        if !d_new.is_finite() || (d_new - start).abs() > 1e6 * (delta_max - start + v0 * dt) {
            return Collision { t_col: None, e_n: 0.0, delta_max, force_max, failure: Some("diverged: the step is unstable for this law") };
        }
        if d_new >= through {
            return Collision { t_col: None, e_n: 0.0, delta_max, force_max, failure: Some("the spheres pass through each other: the law cannot stop this impact") };
        }
        if step > 0 && d_new < end {
            // Out of contact: no force any more, the half-step velocity is the separation speed.
            let t = (step as f64 + (d - end) / (d - d_new)) * dt;
            return Collision { t_col: Some(t), e_n: (-v / v0).max(0.0), delta_max, force_max, failure: None };
        }
        d = d_new;
        f = force(d, v);
        delta_max = delta_max.max(d);
        force_max = force_max.max(f);
        v -= half * f;
    }
    Collision { t_col: None, e_n: 0.0, delta_max, force_max, failure: None }
}

/// Analyses a nonlinear law between `a` and `b` (None: a wall): its collision at impact speed `v_ref` integrated
/// at the deck's `dt` (`collide`), the margins from the law's tangent stiffness and dashpot at the deepest overlap.
pub fn analyse_numeric(law: &Numeric, a: Side, b: Option<Side>, dt: f64, v_ref: f64) -> Option<Analysis> {
    let (m_eff, m_dyn, m_t) = masses(a, b)?;
    let c = collide(law.force, law.start, law.end, law.through, m_dyn, v_ref, dt);
    let d = c.delta_max.max(f64::MIN_POSITIVE);
    // Central differences of the law about the deepest overlap (where the stiffness, and so the demand on dt, is
    // largest for every normal law here) at rest and at +-1e-6 of the impact speed.
    let (hd, hv) = (1e-6 * d, 1e-6 * v_ref);
    let kn = ((law.force)(d + hd, 0.0) - (law.force)(d - hd, 0.0)) / (2.0 * hd);
    let gamma_n = ((law.force)(d, hv) - (law.force)(d, -hv)) / (2.0 * hv);
    let (kt, gamma_t) = (law.tangential)(d);
    let method = "integrated at the deck's dt (velocity Verlet, as fix nve/sphere)";
    let peak_fn = if v_ref > 0.0 { c.force_max / v_ref } else { 0.0 };
    let o = Outcome { t_col: c.t_col, e_n: c.e_n, kn: kn.max(0.0), gamma_n: gamma_n.max(0.0), kt, gamma_t, peak_fn, v_ref: Some(v_ref), method };
    let mut out = report(&o, law.mu, m_eff, m_dyn, m_t, dt);
    out.failure = c.failure.map(str::to_string);
    Some(out)
}

/// What one collision gave, however it was obtained: its duration and restitution, the normal and tangential
/// stiffness and dashpot that set the margins, the peak normal force per unit impact speed.
struct Outcome {
    t_col: Option<f64>,
    e_n: f64,
    kn: f64,
    gamma_n: f64,
    kt: f64,
    gamma_t: f64,
    peak_fn: f64,
    v_ref: Option<f64>,
    method: &'static str,
}

fn report(o: &Outcome, mu: f64, m_eff: f64, m_dyn: f64, m_t: f64, dt: f64) -> Analysis {
    let dt_max_normal = h_max(o.kn / m_dyn, o.gamma_n / m_dyn);
    let gamma_t = o.gamma_t;
    let c_t = gamma_t / m_t;
    let dt_max_tangential = h_max(o.kt / m_t, c_t);
    let peak_fn = o.peak_fn;
    // With a tangential spring, LAMMPS resets the stored spring at the Coulomb cap net of the dashpot force
    // (`PairGranular::compute`, `FixWallGran::hooke_history`), so while sliding the force can only build up
    // through the spring, and the dashpot's response to the slip's own deceleration (c_t F per unit time)
    // pulls it back: the sliding force levels off at kt v_slip / c_t whatever mu. Without a spring the
    // force is min(mu F_n, gamma_t v_slip).
    let sliding_force_per_slip = if o.kt > 0.0 && c_t > 0.0 { o.kt / c_t } else { gamma_t };
    let sliding = if sliding_force_per_slip > 0.0 { mu * peak_fn / sliding_force_per_slip } else { f64::INFINITY };
    let limit = if o.kt > 0.0 { format!("the sliding force levels off at kt/c_t v_slip = {} v_slip", g3(sliding_force_per_slip)) } else { format!("the dashpot gives at most {} v_slip", g3(gamma_t)) };
    let regime = if mu == 0.0 {
        "frictionless: no tangential force survives the Coulomb cap".to_string()
    } else if gamma_t == 0.0 && o.kt == 0.0 {
        "no tangential force".to_string()
    } else if sliding < 0.1 {
        format!("Coulomb: impacts with v_t/v_n above {} slide at mu F_n for the whole contact ({})", g3(sliding), limit)
    } else if sliding > 100.0 {
        format!("sticking: the Coulomb cap is reached only for v_t/v_n above {} ({})", g3(sliding), limit)
    } else {
        format!("rate-limited: friction reaches mu F_n throughout only for v_t/v_n above {}; below, {}", g3(sliding), limit)
    };
    Analysis {
        m_eff,
        m_dyn,
        t_col: o.t_col,
        e_n: o.e_n,
        steps_per_collision: o.t_col.map(|t| t / dt),
        margin_normal: dt_max_normal / dt,
        margin_tangential: dt_max_tangential / dt,
        dt_max_normal,
        dt_max_tangential,
        tangential_damping_per_step: c_t * dt,
        coulomb: Coulomb { mu, sliding_above_vt_over_vn: sliding, sliding_force_per_slip, regime },
        v_ref: o.v_ref,
        method: o.method.to_string(),
        failure: None,
    }
}

fn g3(x: f64) -> String {
    crate::formats::cfmt::g(x, 3)
}

/// The warnings a user should see for an analysis.
pub fn warnings(a: &Analysis) -> Vec<String> {
    let mut w = Vec::new();
    match a.steps_per_collision {
        None if a.failure.is_some() => w.push(format!("the collision at this dt fails: {}", a.failure.as_deref().unwrap_or_default())),
        None if a.method.starts_with("integrated at") => w.push("the spheres do not separate: the normal dashpot or the adhesion holds them (e_n = 0)".to_string()),
        None => w.push("overdamped: the normal dashpot stops the approach before the spring can separate the spheres (e_n = 0)".to_string()),
        Some(s) if s < MIN_STEPS => w.push(format!("under-resolved: a collision lasts {} steps (fewer than {}), so t_col and e_n are off by several per cent", g3(s), MIN_STEPS)),
        _ => {}
    }
    for (name, m, dtmax) in [("normal", a.margin_normal, a.dt_max_normal), ("tangential", a.margin_tangential, a.dt_max_tangential)] {
        if m < 1.0 {
            w.push(format!("{} contact mode unstable: dt exceeds its explicit-integration limit {} (margin {})", name, g3(dtmax), g3(m)));
        } else if m < THIN_MARGIN {
            w.push(format!("{} contact mode: thin explicit-integration margin {} (limit dt {})", name, g3(m), g3(dtmax)));
        }
    }
    if a.tangential_damping_per_step > 1.0 && a.margin_tangential >= 1.0 {
        w.push(format!(
            "tangential dashpot removes {} x the sticking velocity per step (> 1): the contact-point velocity flips sign every step",
            g3(a.tangential_damping_per_step)
        ));
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn h_max_limits() {
        // Undamped leapfrog: 2/omega; pure dashpot: 2/c.
        assert!((h_max(4.0, 0.0) - 1.0).abs() < 1e-15);
        assert!((h_max(0.0, 4.0) - 0.5).abs() < 1e-15);
        // At h_max the condition omega^2 h^2 + 2 c h = 4 holds.
        let (w2, c) = (3.0e5, 700.0);
        let h = h_max(w2, c);
        assert!((w2 * h * h + 2.0 * c * h - 4.0).abs() < 1e-9);
    }

    #[test]
    fn rk4_matches_closed_form_for_a_linear_law() {
        // The nonlinear path on a linear law must reproduce the closed form (RK4 at 2e4 steps per
        // collision: relative error ~1e-12; the end-of-contact interpolation is linear in h, 1e-9).
        let law = Law { kn: 2e5, dashpot: NormalDashpot::Linear(5.717 * 0.5), kt: 0.0, gamma_t: TangentialDashpot::Absolute(0.0), mu: 0.0, limit_damping: false };
        let (t, e) = damped_oscillator(law.kn, 5.717 * 0.5, 0.5);
        let (tn, en, _) = integrate_collision(&law, 0.5, 1.0);
        assert!((tn.unwrap() - t.unwrap()).abs() / t.unwrap() < 1e-6, "{:?} {:?}", tn, t);
        assert!((en - e).abs() < 1e-6, "{} {}", en, e);
    }

}
