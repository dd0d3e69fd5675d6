//! The contacts a scene can make, each analysed as one collision (`engine::contact::stability`):
//! grain-grain and grain-base type pairs with the pair table the engine resolved (mixing included),
//! and grain-region-wall for each `fix wall/gran/region`, at the radii and masses in the data file.
//! No LAMMPS counterpart; it reads the same coefficients `PairGranular::init_one` and `FixWallGran` use.

use serde::Serialize;

use crate::engine::contact::stability::{self, Analysis, Law, NormalDashpot, Side, TangentialDashpot};
use crate::engine::contact::{ContactModel, Damping, Normal, Tangential};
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

/// The pair law of `c` between `a` and `b` as `PairGranular::compute` evaluates it.
fn pair_law(c: &ContactModel, a: Side, b: Side) -> Law {
    let meff = a.mass * b.mass / (a.mass + b.mass);
    let dashpot = match c.damping {
        Damping::Velocity => NormalDashpot::Linear(c.eta_n),
        Damping::MassVelocity => NormalDashpot::Linear(c.eta_n * meff),
        Damping::Tsuji => NormalDashpot::Linear(c.eta_n * (meff * c.kn).sqrt()),
        Damping::Viscoelastic => NormalDashpot::Viscoelastic { g: c.eta_n * meff, r_eff: a.radius * b.radius / (a.radius + b.radius) },
    };
    let kt = if c.tangential == Tangential::NoHistory { 0.0 } else { c.kt };
    Law { kn: c.kn, dashpot, kt, gamma_t: TangentialDashpot::TimesNormal(c.x_gamma_t), mu: c.mu, limit_damping: c.limit_damping }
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
                // The damped-oscillator analysis is Hooke's; the other normal laws have no closed form (their
                // collision is to be integrated numerically, not done yet): not analysed rather than misreported.
                if c.normal != Normal::Hooke {
                    continue;
                }
                let (a, b) = (ri.side, rj.side);
                let law = pair_law(c, a, b);
                let v_ref = reference_speed(sys, 2.0 * a.radius.min(b.radius));
                let Some(analysis) = stability::analyse(&law, a, Some(b), sys.dt, v_ref) else { continue };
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
        let FixKind::WallGranRegion(w) = &f.kind else { continue };
        // The collision analysis is of the linear (Hooke) laws; the others are left unanalysed, not misreported.
        let crate::engine::fixes::wall_contact::WallLaw::Classic(model, c) = &w.law else { continue };
        if *model == crate::engine::fixes::WallModel::HertzHistory {
            continue;
        }
        let reps = representatives(sys, f.groupbit);
        for (t, rep) in reps.iter().enumerate() {
            let Some(rep) = rep else { continue };
            let a = rep.side;
            let law = Law {
                kn: c.kn,
                dashpot: NormalDashpot::Linear(a.mass * c.gamman),
                kt: if model.keeps_history() { c.kt } else { 0.0 },
                gamma_t: TangentialDashpot::Absolute(a.mass * c.gammat),
                mu: c.xmu,
                limit_damping: c.limit_damping,
            };
            let v_ref = reference_speed(sys, 2.0 * a.radius);
            let Some(analysis) = stability::analyse(&law, a, None, sys.dt, v_ref) else { continue };
            let warnings = stability::warnings(&analysis);
            out.push(ContactReport { types: format!("{}-wall:{}", t, f.id), kind: "grain-region-wall".into(), radius: vec![a.radius], mass: vec![a.mass], analysis, warnings });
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
        a.t_col.map(g).unwrap_or_else(|| "none (overdamped)".into()),
        g(a.e_n),
        a.steps_per_collision.map(|x| crate::formats::cfmt::g(x, 3)).unwrap_or_else(|| "-".into()),
        crate::formats::cfmt::g(a.margin_normal, 3),
        crate::formats::cfmt::g(a.margin_tangential, 3),
        g(a.dt_max_normal),
        g(a.dt_max_tangential),
        a.coulomb.regime
    );
    if let Some(v) = a.v_ref {
        s += &format!("    (nonlinear law evaluated at impact speed {})\n", g(v));
    }
    for w in &c.warnings {
        s += &format!("    warning: {}\n", w);
    }
    s
}
