//! The scene plan: what a deck's runs really use (contact terms, walls, boundaries, fixes,
//! outputs) and what they leave out, as `sablier check` reports it. Collected at every `run`.

use serde::Serialize;

use crate::engine::contact::{Normal, Rolling, Tangential, Twisting};
use crate::engine::fixes::FixKind;
use crate::engine::neighbor::NeighborSettings;

use super::Interpreter;

/// Facts gathered while the deck is interpreted.
#[derive(Clone, Debug, Default)]
pub struct PlanNotes {
    pub overrides_applied: Vec<String>,
    /// `newton` pair and bond settings turned off (LAMMPS's default is on for both).
    pub newton_pair_off: bool,
    pub newton_bond_off: bool,
    pub data_file: Option<String>,
    pub neighbor_skin: Option<f64>,
    pub pending_neigh: Option<NeighborSettings>,
    pub timestep: Option<f64>,
    pub pending_dt: Option<f64>,
    /// (i, j, "file:line") for every entry a pair_coeff line set.
    pub pair_lines: Vec<(usize, usize, String)>,
    pub notes: Vec<String>,
    pub mixed_warned: bool,
    pub runs: Vec<RunPlan>,
}

/// One distinct scene a `run` executes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunPlan {
    pub atoms: usize,
    pub types: usize,
    pub boundary: String,
    pub timestep: f64,
    pub skin: f64,
    pub pairs: Vec<PairPlan>,
    pub excluded: Vec<String>,
    pub fixes: Vec<String>,
    pub outputs: Vec<String>,
    pub left_out: Vec<String>,
    /// How many `run` commands had exactly this scene.
    pub count: usize,
    pub steps: i64,
    /// Every contact kind the scene can make, analysed as one collision at this timestep.
    pub contacts: Vec<super::contacts::ContactReport>,
    /// The file names of the scene's dumps, as their `dump` commands give them (`*` kept), the most
    /// frequent first.
    pub dump_files: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairPlan {
    pub types: String,
    pub source: String,
    pub terms: String,
}

pub fn describe_run(it: &Interpreter, steps: i64) -> Option<RunPlan> {
    let sys = it.sys.as_ref()?;
    let mut pairs = Vec::new();
    let mut left_out = Vec::new();
    let mut any_friction = false;
    let mut any_history = false;
    if let Some(p) = &sys.pair {
        for i in 1..=sys.ntypes {
            for j in i..=sys.ntypes {
                let Some(c) = p.get(i, j) else { continue };
                let excluded = sys.neighbor.settings.excluded(i, j);
                let source = if p.is_explicit(i, j) {
                    it.plan.pair_lines.iter().rev().find(|(a, b, _)| (*a, *b) == (i, j)).map(|(_, _, l)| format!("pair_coeff at {}", l)).unwrap_or_default()
                } else {
                    "mixed (geometric means; see warning)".to_string()
                };
                let damping = c.damping.formula();
                let tang = match c.tangential {
                    Tangential::History => format!("tangential spring kt={} + dashpot x_gamma_t={} + Coulomb mu={}", c.kt, c.x_gamma_t, c.mu),
                    Tangential::ForceHistory => format!("tangential force history kt={} x_gamma_t={} mu={}", c.kt, c.x_gamma_t, c.mu),
                    Tangential::NoHistory => format!("tangential dashpot x_gamma_t={} capped by mu={}", c.x_gamma_t, c.mu),
                    t => format!("tangential {} kt={} x_gamma_t={} mu={}", t.name(), c.kt, c.x_gamma_t, c.mu),
                };
                if c.mu > 0.0 {
                    any_friction = true;
                }
                if c.tangential != Tangential::NoHistory {
                    any_history = true;
                }
                let terms = if excluded {
                    "excluded by neigh_modify exclude: never computed".to_string()
                } else if c.normal == Normal::Hooke && c.rolling == Rolling::None && c.twisting == Twisting::None {
                    format!("hooke kn={} damping {}={}; {}", c.kn, damping, c.eta_n, tang)
                } else {
                    c.describe()
                };
                // A cutoff the deck gives replaces the radii's; below the radius sum it misses contacts.
                let terms = match p.fixed_cutoff(i, j) {
                    Some(cut) => format!("{}; neighbor cutoff {} (given by the deck, not from the radii)", terms, cut),
                    None => terms,
                };
                pairs.push(PairPlan { types: format!("{}-{}", i, j), source, terms });
            }
        }
    } else {
        left_out.push("pair forces (no pair_style)".to_string());
    }
    if !any_friction {
        left_out.push("friction (mu = 0 for every pair)".into());
    }
    if !any_history {
        left_out.push("tangential history".into());
    }
    let mut fixes = Vec::new();
    let mut walls = false;
    for f in &sys.fixes {
        let d = match &f.kind {
            FixKind::NveSphere(_) => format!("fix {} {} nve/sphere: velocity Verlet of x, v, omega", f.id, f.group),
            FixKind::Gravity(g) => format!("fix {} {} gravity: a = ({}, {}, {})", f.id, f.group, g.acc[0], g.acc[1], g.acc[2]),
            FixKind::MoveLinear(m) => {
                let v: Vec<String> = m.velocity.iter().map(|c| c.map(|x| x.to_string()).unwrap_or_else(|| "free".into())).collect();
                format!("fix {} {} move linear: v = ({}) from the fix's creation; free components integrated by the fix, spin left unchanged", f.id, f.group, v.join(", "))
            }
            FixKind::MoveWiggle(m) => {
                let a: Vec<String> = m.amplitude.iter().map(|c| c.map(|x| x.to_string()).unwrap_or_else(|| "free".into())).collect();
                format!("fix {} {} move wiggle: A = ({}), period {} from the fix's creation (not per run); free components integrated by the fix, spin left unchanged", f.id, f.group, a.join(", "), m.period)
            }
            FixKind::MoveRotate(m) => {
                let moving = m.translate.map(|v| format!(", the axis point moving at ({}, {}, {})", v[0], v[1], v[2])).unwrap_or_default();
                format!(
                    "fix {} {} move {}: about the axis through ({}, {}, {}) along ({}, {}, {}), period {} from the fix's creation{}; spheres spin with the rotation, forces and torques on the group ignored",
                    f.id, f.group, if m.translate.is_some() { "trans/rot" } else { "rotate" }, m.point[0], m.point[1], m.point[2], m.axis[0], m.axis[1], m.axis[2], m.period, moving
                )
            }
            FixKind::MoveVariable(m) => {
                let names = it.move_vars.get(&f.id).cloned().unwrap_or_default();
                let labels = ["x", "y", "z", "vx", "vy", "vz"];
                let set: Vec<String> = (0..6).filter(|&k| m.given[k]).map(|k| format!("{}=v_{}", labels[k], names[k].clone().unwrap_or_default())).collect();
                format!("fix {} {} move variable: {}", f.id, f.group, set.join(" "))
            }
            FixKind::Pour(p) => format!(
                "fix {} {} pour: {} atoms of type {}, {} every {} steps from step {}, LAMMPS's random stream (seed {})",
                f.id, f.group, p.settings.ninsert, p.settings.ntype, p.nper, p.nfreq, p.next_reneighbor, p.settings.seed
            ),
            FixKind::GroupDynamic(g) => format!(
                "fix {} {} (group dynamic): parent {}{}{}, updated at the run's setup and every {} steps",
                f.id,
                f.group,
                f.group,
                g.region.as_ref().map(|r| format!(", in region {}", r)).unwrap_or_default(),
                g.var.as_ref().map(|v| format!(", where v_{} != 0", v)).unwrap_or_default(),
                g.every
            ),
            FixKind::NphSphere(n) => format!("fix {} {} nph/sphere: {}", f.id, f.group, n.describe()),
            FixKind::Enforce2d => format!("fix {} {} enforce2d: vz, fz, omega x/y and torque x/y zeroed after the forces", f.id, f.group),
            FixKind::Balance(b) if b.nevery > 0 => format!("fix {} {} balance: one process, nothing to balance; re-neighbors every {} steps, as LAMMPS does", f.id, f.group, b.nevery),
            FixKind::Balance(_) => format!("fix {} {} balance: one process, nothing to balance (Nfreq 0: forces no re-neighboring)", f.id, f.group),
            FixKind::Viscous(v) => format!("fix {} {} viscous: drag f -= gamma v, gamma per type {:?}", f.id, f.group, &v.gamma[1..]),
            FixKind::WallGranRegion(w) => {
                walls = true;
                let law = match &w.law {
                    crate::engine::fixes::wall_gran::WallLaw::Classic(k, c) => format!("{}: kn={} kt={} gamma_n={} gamma_t={} mu={}", k.name(), c.kn, c.kt, c.gamman, c.gammat, c.xmu),
                    crate::engine::fixes::wall_gran::WallLaw::Granular(m) => format!("granular: {}", m.describe()),
                };
                let motion = if w.region.dynamic() { " (moving: re-evaluated at every step)" } else { "" };
                format!("fix {} {} wall/gran/region on region {} {}{} {}", f.id, f.group, w.region.style(), w.region.id, motion, law)
            }
            FixKind::WallGran(w) => {
                walls = true;
                let law = match &w.law {
                    crate::engine::fixes::wall_gran::WallLaw::Classic(k, c) => format!("{}: kn={} kt={} gamma_n={} gamma_t={} mu={}", k.name(), c.kn, c.kt, c.gamman, c.gammat, c.xmu),
                    crate::engine::fixes::wall_gran::WallLaw::Granular(m) => format!("granular: {}", m.describe()),
                };
                format!("fix {} {} wall/gran {:?} {:?} {}", f.id, f.group, w.shape, w.motion, law)
            }
            FixKind::Deform(d) => {
                let dims: Vec<String> = (0..3).filter(|&k| d.controls(k)).map(|k| format!("{} {:?}", ["x", "y", "z"][k], d.style(k))).collect();
                format!("fix {} {} deform every {} steps: {}, remap {:?}", f.id, f.group, d.nevery, dims.join(", "), d.remap)
            }
            FixKind::SetForce(s) => format!("fix {} {} {}: {:?}{}", f.id, f.group, f.kind.style(), s.components, s.region.as_ref().map(|r| format!(" in region {}", r.id)).unwrap_or_default()),
            FixKind::Freeze(_) => format!("fix {} {} freeze: force and torque zeroed; contacts with these atoms take the partner's mass as effective mass", f.id, f.group),
            FixKind::NveLimit(n) => format!("fix {} {} nve/limit: velocity Verlet of x and v, each step's move capped at {}", f.id, f.group, n.xlimit),
        };
        fixes.push(match super::measures::fix_when(&f.kind) {
            Some(w) => format!("{}; {}", d, w),
            None => d,
        });
    }
    for p in &it.prints {
        fixes.push(format!("fix {} print every {}: \"{}\"{}", p.id, p.every, p.text, p.file.as_ref().map(|f| format!(" -> {}", f.display())).unwrap_or_default()));
    }
    fixes.extend(it.output_fixes.iter().map(|f| f.describe()));
    if !walls {
        left_out.push("region walls".into());
    }
    if !sys.domain.any_periodic() {
        left_out.push("periodic images".into());
    }
    let mut outputs: Vec<String> = it.dumps.iter().map(super::measures::dump_line).collect();
    for c in &it.computes {
        outputs.push(super::measures::compute_line(it, c));
    }
    for f in &it.ave_chunks {
        let s = &f.spec;
        let file = f.file.as_ref().map(|p| format!(" -> {}", p.display())).unwrap_or_default();
        outputs.push(format!("fix {} ave/chunk: per chunk of compute {}, {} sample(s) {} steps apart, averaged every {} steps ({:?}, {:?}){}", f.id, s.chunk, s.nrepeat, s.nevery, s.nfreq, s.norm, s.ave, file));
    }
    outputs.push(super::measures::thermo_line(it));
    let excluded = sys.neighbor.settings.exclude.iter().map(|(a, b)| format!("{}-{}", a, b)).collect();
    Some(RunPlan {
        atoms: sys.atoms.len(),
        types: sys.ntypes,
        boundary: sys.domain.boundary_string(),
        timestep: sys.dt,
        skin: sys.neighbor.settings.skin,
        pairs,
        excluded,
        fixes,
        outputs,
        left_out,
        count: 1,
        steps,
        contacts: super::contacts::analyse(sys),
        dump_files: {
            let mut d: Vec<_> = it.dumps.iter().map(|d| (d.every, d.file.clone())).collect();
            d.sort_by_key(|(every, _)| *every);
            d.into_iter().map(|(_, f)| f).collect()
        },
    })
}

/// Adds a run's plan, merging it with an identical earlier one.
pub fn record(it: &mut Interpreter, steps: i64) {
    if let Some(mut p) = describe_run(it, steps) {
        for q in &mut it.plan.runs {
            p.count = q.count;
            p.steps = q.steps;
            if *q == p {
                q.count += 1;
                q.steps += steps;
                return;
            }
        }
        p.count = 1;
        p.steps = steps;
        it.plan.runs.push(p);
    }
}
