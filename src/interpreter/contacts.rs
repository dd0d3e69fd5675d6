//! The contacts a scene can make, each analysed as one collision (`engine::contact::stability`):
//! grain-grain and grain-base type pairs with the pair table the engine resolved (mixing included),
//! and grain-region-wall for each `fix wall/gran/region`, at the radii and masses in the data file.
//! No LAMMPS counterpart; it reads the same coefficients `PairGranular::init_one` and `FixWallGran` use.

use serde::Serialize;

use crate::engine::contact::law::{self, Classic, ClassicCoeffs, ClassicGeometry, Coeffs, Geometry, HertzArm, Hist, Setting};
use crate::engine::contact::model::{Dynamic, HistoryLayout};
use crate::engine::contact::stability::{self, Analysis, Law, NormalDashpot, Numeric, Side, TangentialDashpot};
use crate::engine::contact::{ContactModel, Damping, Normal, Tangential};
use crate::engine::fixes::wall_contact::WallLaw;
use crate::engine::fixes::FixKind;
use crate::engine::system::System;

/// One contact kind of a scene, as `sablier check` reports it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ContactReport {
    /// "1-1", "1-2", or "1-wall:ID" for a region wall.
    pub types: String,
    /// grain-grain (both sides integrated), grain-base (one side driven or frozen), grain-region-wall.
    pub kind: String,
    /// Radii and masses of the atoms analysed (the lightest free atom of each type: the most
    /// demanding for the margins).
    pub radius: Vec<f64>,
    pub mass: Vec<f64>,
    #[serde(flatten)]
    pub analysis: Analysis,
    pub warnings: Vec<String>,
}

/// The atom a type is analysed with.
#[derive(Clone, Copy)]
struct TypeRep {
    side: Side,
}

/// Per type (among atoms in `groupbit_filter`): the lightest atom moved by `fix nve/sphere` (free) or,
/// when none is, the lightest atom.
fn representatives(sys: &System, groupbit_filter: u32) -> Vec<Option<TypeRep>> {
    let integrated: u32 = sys.fixes.iter().filter(|f| matches!(f.kind, FixKind::NveSphere(_))).fold(0, |m, f| m | f.groupbit);
    let a = &sys.atoms;
    let mut reps: Vec<Option<TypeRep>> = vec![None; sys.ntypes + 1];
    for i in 0..a.len() {
        if a.mask[i] & groupbit_filter == 0 {
            continue;
        }
        let t = a.kind[i];
        if t >= reps.len() {
            continue;
        }
        // Forces move an atom only through an integrator; `fix move` and unintegrated atoms ignore them.
        let free = a.mask[i] & integrated != 0;
        let cand = Side { mass: a.rmass[i], radius: a.radius[i], free };
        let better = match &reps[t] {
            None => true,
            Some(r) => (free && !r.side.free) || (free == r.side.free && cand.mass < r.side.mass),
        };
        if better {
            reps[t] = Some(TypeRep { side: cand });
        }
    }
    reps
}

/// Impact speed for the laws whose restitution depends on it: sqrt(g d) with the deck's gravity, else 1.
fn reference_speed(sys: &System, d: f64) -> f64 {
    let g = sys.fixes.iter().find_map(|f| match &f.kind {
        FixKind::Gravity(g) => Some(g.acc.norm()),
        _ => None,
    });
    match g {
        Some(g) if g > 0.0 => (g * d).sqrt(),
        _ => 1.0,
    }
}

/// A `granular` model with Hooke's normal law as `PairGranular::compute` and `FixWallGran::granular` evaluate
/// it, with effective mass `meff` and radius `reff` (a wall: the grain's).
fn hooke_law(c: &ContactModel, meff: f64, reff: f64) -> Law {
    let dashpot = match c.damping {
        Damping::Velocity => NormalDashpot::Linear(c.eta_n),
        Damping::MassVelocity => NormalDashpot::Linear(c.eta_n * meff),
        Damping::Tsuji => NormalDashpot::Linear(c.eta_n * (meff * c.kn).sqrt()),
        Damping::Viscoelastic => NormalDashpot::Viscoelastic { g: c.eta_n * meff, r_eff: reff },
    };
    let kt = if c.tangential == Tangential::NoHistory { 0.0 } else { c.kt };
    Law { kn: c.kn, dashpot, kt, gamma_t: TangentialDashpot::TimesNormal(c.x_gamma_t), mu: c.mu, limit_damping: c.limit_damping }
}

/// A Hooke law of the classic styles (pair or wall) with effective mass `meff`: both dashpots are m_eff times
/// the style's gamma, and `gran/hooke` keeps no spring.
fn classic_law(kind: Classic, c: &ClassicCoeffs, meff: f64) -> Law {
    Law {
        kn: c.kn,
        dashpot: NormalDashpot::Linear(meff * c.gamman),
        kt: if kind.keeps_history() { c.kt } else { 0.0 },
        gamma_t: TangentialDashpot::Absolute(meff * c.gammat),
        mu: c.xmu,
        limit_damping: c.limit_damping,
    }
}

/// The head-on normal force of a `granular` model at overlap d and approach speed v, from the engine's law: a
/// pair (`radsum` = radi + radj) or a wall (`radsum` = the radius, `wall`).
fn granular_force(c: &ContactModel, radsum: f64, reff: f64, meff: f64, wall: bool) -> impl Fn(f64, f64) -> f64 + '_ {
    // A head-on contact has no tangential velocity: the tangential, rolling and twisting parts give nothing.
    let layout = HistoryLayout { tangential: false, rescale: false, roll: false, twist: false };
    let setting = if wall { Setting::wall(c.kinds(), layout, false, 0.0) } else { Setting::pair(c.kinds(), layout, false, 0.0) };
    let coeffs = Coeffs::of(c);
    move |d: f64, v: f64| {
        let r = radsum - d;
        let g = Geometry { del: [r, 0.0, 0.0], rsq: r * r, radsum, reff, vr: [-v, 0.0, 0.0], wr: [0.0; 3], relrot: [0.0; 3], meff };
        let mut h = Hist { t: [0.0; 3], a_last: 0.0, roll: [0.0; 3], twist: 0.0 };
        law::granular::<f64, Dynamic>(&setting, &coeffs, &g, &mut h).f[0]
    }
}

/// The tangential spring and dashpot of a `granular` model at overlap d: Mindlin's spring grows with the contact
/// radius, the dashpot is x_gamma_t times the normal one (`normal_dashpot`, the law's derivative in v).
fn granular_tangential<'a>(c: &'a ContactModel, reff: f64, normal_dashpot: impl Fn(f64) -> f64 + 'a) -> impl Fn(f64) -> (f64, f64) + 'a {
    move |d: f64| {
        let kt = match c.tangential {
            Tangential::NoHistory => 0.0,
            t if t.mindlin() => c.kt * (d.max(0.0) * reff).sqrt(),
            _ => c.kt,
        };
        (kt, c.x_gamma_t * normal_dashpot(d))
    }
}

/// The head-on normal force of `gran/hertz/history` (pair or wall, `arm`) at overlap d and approach speed v.
fn classic_force(kind: Classic, c: &ClassicCoeffs, radsum: f64, meff: f64, arm: HertzArm) -> impl Fn(f64, f64) -> f64 + '_ {
    move |d: f64, v: f64| {
        let r = radsum - d;
        let g = ClassicGeometry { del: [r, 0.0, 0.0], rsq: r * r, radsum, vr: [-v, 0.0, 0.0], wr: [0.0; 3], meff, arm };
        law::classic(kind, c, &g, &mut [0.0; 3], 0.0, false).f[0]
    }
}

/// The derivative in v of a head-on force at overlap d: the normal dashpot there.
fn dashpot_of(force: &dyn Fn(f64, f64) -> f64, d: f64) -> f64 {
    let hv = 1e-6;
    (force(d, hv) - force(d, -hv)) / (2.0 * hv)
}

/// Analyses one contact between `a` and `b` (None: a wall of the grain's radius convention `radsum` = its
/// radius): Hooke laws by the closed form, the others integrated at the deck's dt.
fn analyse_contact(sys: &System, which: Which, a: Side, b: Option<Side>, v_ref: f64) -> Option<Analysis> {
    let wall = b.is_none();
    let (radsum, reff, meff) = match b {
        Some(b) => (a.radius + b.radius, a.radius * b.radius / (a.radius + b.radius), a.mass * b.mass / (a.mass + b.mass)),
        None => (a.radius, a.radius, a.mass),
    };
    match which {
        Which::Classic(kind, c) if kind != Classic::HertzHistory => stability::analyse(&classic_law(kind, c, meff), a, b, sys.dt, v_ref),
        Which::Classic(kind, c) => {
            let arm = match b {
                Some(b) => HertzArm::Pair { radi: a.radius, radj: b.radius },
                None => HertzArm::Wall { radius: a.radius, rwall: 0.0 },
            };
            let force = classic_force(kind, c, radsum, meff, arm);
            // The classic Hertz law scales the spring and both dashpots by sqrt(overlap R_eff).
            let tangential = |d: f64| {
                let poly = (d.max(0.0) * reff).sqrt();
                (c.kt * poly, meff * c.gammat * poly)
            };
            let n = Numeric { force: &force, start: 0.0, end: 0.0, through: radsum, tangential: &tangential, mu: c.xmu };
            stability::analyse_numeric(&n, a, b, sys.dt, v_ref)
        }
        Which::Granular(c, _) if c.normal == Normal::Hooke => stability::analyse(&hooke_law(c, meff, reff), a, b, sys.dt, v_ref),
        Which::Granular(c, pulloff) => {
            let force = granular_force(c, radsum, reff, meff, wall);
            let tangential = granular_tangential(c, reff, |d| dashpot_of(&force, d));
            // A JKR pair touches at overlap 0 and lets go at its pull-off overlap (negative); a JKR wall's contact
            // is geometric, present only beyond its reach in both directions (`FixWallGran::post_force`).
            let (start, end) = match (c.normal == Normal::Jkr, wall) {
                (false, _) => (0.0, 0.0),
                (true, false) => (0.0, pulloff),
                (true, true) => (-pulloff, -pulloff),
            };
            let n = Numeric { force: &force, start, end, through: radsum, tangential: &tangential, mu: c.mu };
            stability::analyse_numeric(&n, a, b, sys.dt, v_ref)
        }
    }
}

/// The law of one contact kind: a classic style's, or a `granular` model with its JKR pull-off overlap (a pair's
/// `PairGranular::pulloff_distance`; a wall's reach beyond the radius).
#[derive(Clone, Copy)]
enum Which<'a> {
    Classic(Classic, &'a ClassicCoeffs),
    Granular(&'a ContactModel, f64),
}

/// Every contact kind of the scene `sys` at its current timestep.
pub fn analyse(sys: &System) -> Vec<ContactReport> {
    let mut out = Vec::new();
    let reps = representatives(sys, u32::MAX);
    if let Some(pair) = &sys.pair {
        for i in 1..=sys.ntypes {
            for j in i..=sys.ntypes {
                let (Some(ri), Some(rj)) = (reps[i], reps[j]) else { continue };
                let Some(c) = pair.get(i, j) else { continue };
                if sys.neighbor.settings.excluded(i, j) {
                    continue;
                }
                let (a, b) = (ri.side, rj.side);
                // The classic styles keep their one law in the pair's settings, not in the type table.
                let which = match &pair.classic {
                    Some((kind, cc)) => Which::Classic(*kind, cc),
                    None => Which::Granular(c, pair.pulloff_distance(i, j, a.radius, b.radius)),
                };
                let v_ref = reference_speed(sys, 2.0 * a.radius.min(b.radius));
                let Some(analysis) = analyse_contact(sys, which, a, Some(b), v_ref) else { continue };
                let kind = if a.free && b.free { "grain-grain" } else { "grain-base" };
                let warnings = stability::warnings(&analysis);
                out.push(ContactReport {
                    types: format!("{}-{}", i, j),
                    kind: kind.into(),
                    radius: vec![a.radius, b.radius],
                    mass: vec![a.mass, b.mass],
                    analysis,
                    warnings,
                });
            }
        }
    }
    for f in &sys.fixes {
        let (law, kind) = match &f.kind {
            FixKind::WallGranRegion(w) => (&w.law, "grain-region-wall"),
            FixKind::WallGran(w) => (&w.law, "grain-wall"),
            _ => continue,
        };
        let reps = representatives(sys, f.groupbit);
        for (t, rep) in reps.iter().enumerate() {
            let Some(rep) = rep else { continue };
            let a = rep.side;
            let which = match law {
                WallLaw::Classic(k, c) => Which::Classic(*k, c),
                WallLaw::Granular(m) => Which::Granular(m, law.reach(a.radius) - a.radius),
            };
            let v_ref = reference_speed(sys, 2.0 * a.radius);
            let Some(analysis) = analyse_contact(sys, which, a, None, v_ref) else { continue };
            let warnings = stability::warnings(&analysis);
            out.push(ContactReport { types: format!("{}-wall:{}", t, f.id), kind: kind.into(), radius: vec![a.radius], mass: vec![a.mass], analysis, warnings });
        }
    }
    out
}

/// The human-readable lines of one contact for `sablier check`.
pub fn describe(c: &ContactReport) -> String {
    let g = |x: f64| crate::formats::cfmt::g(x, 4);
    let a = &c.analysis;
    let mut s = format!(
        "  contact {} ({}): m_eff {}{}, t_col {}, e_n {}, {} steps/collision; dt margins normal {} tangential {} (limits {} / {}); {}\n",
        c.types,
        c.kind,
        g(a.m_eff),
        if a.m_dyn != a.m_eff { format!(" (moving mass {})", g(a.m_dyn)) } else { String::new() },
        a.t_col.map(g).unwrap_or_else(|| if a.failure.is_some() || a.method.starts_with("integrated at") { "none".into() } else { "none (overdamped)".into() }),
        g(a.e_n),
        a.steps_per_collision.map(|x| crate::formats::cfmt::g(x, 3)).unwrap_or_else(|| "-".into()),
        crate::formats::cfmt::g(a.margin_normal, 3),
        crate::formats::cfmt::g(a.margin_tangential, 3),
        g(a.dt_max_normal),
        g(a.dt_max_tangential),
        a.coulomb.regime
    );
    if let Some(v) = a.v_ref {
        s += &format!("    (nonlinear law evaluated at impact speed {}: {})\n", g(v), a.method);
    }
    for w in &c.warnings {
        s += &format!("    warning: {}\n", w);
    }
    s
}
