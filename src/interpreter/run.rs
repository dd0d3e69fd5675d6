//! `run N`: setup exactly as `Verlet::setup` (forces recomputed, prints and dumps at setup,
//! thermo header), then the step loop in LAMMPS's hook order, then the run summary.

use std::time::Instant;

use crate::engine::fixes::FixKind;
use crate::engine::guard::{Guard, Instability};
use crate::engine::timer::{self, Section, Timer};
use crate::formats::cfmt;
use crate::outputs::run_summary::RunSummary;
use crate::outputs::thermo;

use super::args::Args;
use super::env::RunClock;
use super::error::DeckError;
use super::restart::{self, InRun};
use super::signals;
use super::variables::VarStyle;
use super::Interpreter;

/// `run N [upto] [start N1] [stop N2]` (`src/run.cpp`): with `upto` N is the last step, not a count;
/// `start`/`stop` set the run's clock for time-dependent formulas (swiggle, ramp), so a run resumed
/// from a restart keeps the phase of the run it continues.
struct RunArgs {
    n: i64,
    start: Option<i64>,
    stop: Option<i64>,
}

fn parse_run(it: &Interpreter, a: &Args) -> Result<RunArgs, DeckError> {
    let n = a.word(1).parse::<i64>().map_err(|_| DeckError::illegal(format!("Expected integer parameter instead of '{}' in input script or data file", a.word(1))).at_word(1))?;
    let (mut upto, mut start, mut stop) = (false, None, None);
    let mut i = 2;
    while i < a.len() {
        match a.word(i) {
            "upto" => {
                upto = true;
                i += 1;
            }
            "start" | "stop" if a.has(i + 1) => {
                let v = a.int(i + 1)?;
                if a.word(i) == "start" {
                    start = Some((v, i + 1));
                } else {
                    stop = Some((v, i + 1));
                }
                i += 2;
            }
            "pre" | "post" | "every" => return Err(DeckError::unsupported(format!("run keyword {}", a.word(i))).at_word(i)),
            _ => return Err(a.illegal(i)),
        }
    }
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let n = if upto { n - step } else { n };
    if n < 0 {
        return Err(DeckError::illegal(if upto { "Invalid run command upto value" } else { "Invalid run command N value" }).at_word(1).with_help(if upto { format!("the current step is already {}", step) } else { "N must be >= 0".into() }));
    }
    if let Some((s, w)) = start {
        if s > step {
            return Err(DeckError::illegal("Run command start value is after start of run").at_word(w));
        }
    }
    if let Some((s, w)) = stop {
        if s < step + n {
            return Err(DeckError::illegal("Run command stop value is before end of run").at_word(w));
        }
    }
    Ok(RunArgs { n, start: start.map(|s| s.0), stop: stop.map(|s| s.0) })
}

pub fn run_command(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if it.sys.is_none() {
        return Err(DeckError::illegal("Run command before simulation box is defined").at_word(0));
    }
    // Run::command: once the `timer timeout` wall time is reached, every run is skipped, its arguments unread.
    if it.timer.timed_out() {
        return Ok(());
    }
    let RunArgs { n, start, stop } = parse_run(it, a)?;
    // Pair::init's order: the coefficients are checked before the style's ghost-velocity requirement.
    if let Some(pair) = it.sys.as_ref().and_then(|s| s.pair.as_ref()) {
        pair.check_all_set().map_err(|e| DeckError::illegal(e.to_string()).at_word(0))?;
    }
    if it.pair_style.is_some() && !it.comm_vel {
        return Err(DeckError::illegal("Pair granular requires ghost atoms store velocity").at_word(0).with_help("add `comm_modify vel yes` before the run"));
    }
    check_move_variables(it)?;
    if it.atoms_changed {
        it.atoms_changed = false;
        warn_overlaps(it);
    }
    if it.check_only() {
        let first = !it.plan.mixed_warned;
        if first {
            setup_pair(it)?;
        }
        super::plan::record(it, n);
        return Ok(());
    }
    run_steps(it, n, start, stop)
}

/// Every `fix move variable` names equal-style variables that exist (`FixMove::init`).
fn check_move_variables(it: &mut Interpreter) -> Result<(), DeckError> {
    for (id, names) in &it.move_vars {
        for n in names.iter().flatten() {
            match it.vars.get(n) {
                Some(VarStyle::Equal { .. }) => {}
                Some(_) => return Err(DeckError::illegal(format!("Variable {} for fix move is invalid style", n)).with_help(format!("fix {} needs an equal-style variable", id))),
                None => return Err(DeckError::illegal(format!("Variable name {} for fix move does not exist", n)).with_help(format!("fix {} refers to v_{}", id, n))),
            }
        }
    }
    Ok(())
}

/// Resolves the pair table and prints the mixed-pair warning once.
fn setup_pair(it: &mut Interpreter) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_mut() else { return Ok(()) };
    let Some(pair) = sys.pair.as_mut() else { return Ok(()) };
    let mixed = match pair.init() {
        Ok(m) => m,
        Err(e @ crate::engine::contact::granular::PairInitError::JkrWithoutHistory) => {
            let lines: Vec<&str> = it.plan.pair_lines.iter().map(|(_, _, l)| l.as_str()).collect();
            return Err(DeckError::illegal(e.to_string()).with_help(format!(
                "LAMMPS 29Sep2021 stops here: a jkr pair keeps a neighbor history with no slot in it when no pair has a tangential history, rolling or twisting model (pair_coeff at {}); give the jkr pairs linear_history or mindlin instead of linear_nohistory",
                lines.join(", ")
            )));
        }
        Err(e) => return Err(DeckError::illegal(e.to_string())),
    };
    warn_mixed(it, &mixed);
    Ok(())
}

fn warn_mixed(it: &mut Interpreter, mixed: &[crate::engine::contact::granular::MixedPair]) {
    if it.plan.mixed_warned || mixed.is_empty() {
        return;
    }
    it.plan.mixed_warned = true;
    for m in mixed {
        let lines: Vec<String> = it.plan.pair_lines.iter().filter(|(a, b, _)| *a == m.j && *b == m.j || *a == m.i && *b == m.i).map(|(a, b, l)| format!("{}-{} at {}", a, b, l)).collect();
        let c = &m.coeff;
        it.advise(format!(
            "pair {}-{} is not set by any pair_coeff line (set: {}); `pair_coeff {} *` only sets j >= i. Resolved as current LAMMPS mixes it: kn={} eta_n={} kt={} x_gamma_t={} mu={} damping {}{} (geometric means of {}-{} and {}-{}). LAMMPS 29Sep2021 reads uninitialised memory for this pair (velocity damping without m_eff in practice), so its results for this deck are not reproducible; write `pair_coeff {} {} ...` explicitly",
            m.i,
            m.j,
            lines.join(", "),
            m.j,
            cfmt::g(c.kn, 15),
            cfmt::g(c.eta_n, 15),
            cfmt::g(c.kt, 15),
            cfmt::g(c.x_gamma_t, 15),
            cfmt::g(c.mu, 15),
            c.damping.name(),
            if c.limit_damping { " limit_damping" } else { "" },
            m.i,
            m.i,
            m.j,
            m.j,
            m.i,
            m.j
        ));
    }
}

fn clock(it: &Interpreter) -> RunClock {
    it.clock
}

/// Values of the six variables of each `fix move variable`, evaluated at the current step.
fn move_values(it: &mut Interpreter, fix_id: &str) -> Result<[f64; 6], DeckError> {
    let names = it.move_vars.get(fix_id).cloned().unwrap_or_default();
    let mut out = [0.0; 6];
    for k in 0..6 {
        if let Some(n) = &names[k] {
            out[k] = it.eval_variable(n)?;
        }
    }
    Ok(out)
}

/// `Region::prematch` of the moving regions of region walls, before a post_force: their variables evaluated now.
fn pose_regions(it: &mut Interpreter, moving: &[(usize, Vec<String>)]) -> Result<(), DeckError> {
    for (k, names) in moving {
        let values = it.eval_variables(names)?;
        if let Some(s) = it.sys.as_mut() {
            s.set_region_pose(*k, &values);
        }
    }
    Ok(())
}

/// `FixWallGranRegion::init`: each region wall finds its region again by ID (and a combination its parts), as the
/// deck now defines them; LAMMPS's error when one was deleted, its warning when one changed style. The motion's
/// variables must exist and be equal-style (`Region::init`).
fn init_region_walls(it: &mut Interpreter) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_mut() else { return Ok(()) };
    let mut warnings = Vec::new();
    for f in &mut sys.fixes {
        if let FixKind::WallGranRegion(w) = &mut f.kind {
            match w.init(&it.regions) {
                Ok(Some(warn)) => warnings.push(warn),
                Ok(None) => {}
                Err(id) => return Err(DeckError::runtime(format!("Region ID {} for fix wall/gran/region does not exist", id)).with_help("the region was deleted after the fix was defined")),
            }
        }
    }
    for w in warnings {
        it.warn(w);
    }
    let moving = it.sys.as_ref().map(|s| s.region_motion_variables()).unwrap_or_default();
    for name in moving.iter().flat_map(|(_, v)| v) {
        if !it.vars.contains(name) {
            return Err(DeckError::runtime("Variable name for region does not exist").with_help(format!("the region's motion reads v_{}", name)));
        }
        if !matches!(it.vars.get(name), Some(crate::interpreter::variables::VarStyle::Equal { .. })) {
            return Err(DeckError::runtime("Variable for region is not equal style").with_help(format!("v_{} must be an equal-style variable", name)));
        }
    }
    Ok(())
}

/// The dynamic groups (`FixGroup`), in fix order, by fix index.
fn dynamic_groups(it: &Interpreter) -> Vec<usize> {
    it.sys.as_ref().map(|s| s.fixes.iter().enumerate().filter(|(_, f)| matches!(f.kind, FixKind::GroupDynamic(_))).map(|(k, _)| k).collect()).unwrap_or_default()
}

/// `FixGroup::init`: the parent must not be dynamic itself, the region must exist and the variable be atom-style.
fn init_dynamic_groups(it: &Interpreter, groups: &[usize]) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    for &k in groups {
        let f = &sys.fixes[k];
        let FixKind::GroupDynamic(g) = &f.kind else { continue };
        if sys.fixes.iter().any(|o| o.id == format!("GROUP_{}", f.group)) {
            return Err(DeckError::runtime("Group dynamic parent group cannot be dynamic").with_help(format!("group {} is dynamic", f.group)));
        }
        if let Some(r) = &g.region {
            if !it.regions.iter().any(|x| &x.id == r) {
                return Err(DeckError::runtime("Region ID for group dynamic does not exist").with_help(format!("region {} was deleted", r)));
            }
        }
        if let Some(v) = &g.var {
            if !it.vars.contains(v) {
                return Err(DeckError::runtime("Variable name for group dynamic does not exist").with_help(format!("variable {}", v)));
            }
            if !it.is_atom_variable(v) {
                return Err(DeckError::runtime("Variable for group dynamic is invalid style").with_help(format!("v_{} must be atom-style", v)));
            }
        }
    }
    Ok(())
}

/// `FixGroup::set_group` of fix `k`: the variable over the parent group, the region placed now, then the rule.
fn set_dynamic_group(it: &mut Interpreter, k: usize) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let FixKind::GroupDynamic(g) = &sys.fixes[k].kind else { return Ok(()) };
    let (parent, g) = (sys.fixes[k].groupbit, g.clone());
    let values = match &g.var {
        Some(v) => Some(it.eval_atom_variable(v, parent)?),
        None => None,
    };
    if let Some(r) = &g.region {
        it.pose_region(r)?;
    }
    let region = g.region.as_ref().and_then(|r| it.regions.iter().find(|x| &x.id == r)).cloned();
    if let Some(sys) = it.sys.as_mut() {
        g.set_group(&mut sys.atoms, parent, region.as_ref(), values.as_deref());
    }
    Ok(())
}

fn run_steps(it: &mut Interpreter, n: i64, start: Option<i64>, stop: Option<i64>) -> Result<(), DeckError> {
    let step0 = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let laststep = step0 + n;
    it.clock = RunClock { running: true, firststep: step0, beginstep: start.unwrap_or(step0), endstep: stop.unwrap_or(laststep), laststep, started: Some(Instant::now()) };
    let in_run = InRun { beginstep: it.clock.beginstep, endstep: it.clock.endstep, laststep };
    for k in 0..it.dumps.len() {
        if let Err(e) = it.dumps[k].init() {
            return Err(dump_error(it, k, e));
        }
    }
    restart::discard_unclaimed(it);
    let resume = restart::take_resume(it);
    // Without a pair style there is no neighbor cutoff to size the sort bins by: LAMMPS turns sorting off for
    // good (`Atom::setup_sort_bins`) and says so once the run's setup starts.
    let no_sort_bins = it.sys.as_mut().is_some_and(|s| {
        let off = s.lammps_cutneighmax() == 0.0 && s.sort.every > 0 && s.sort.user_binsize <= 0.0;
        if off {
            s.sort.every = 0;
        }
        off
    });
    // `newton` (pair; LAMMPS's default on) decides how the setup's list holds the pairs through periodic images.
    let newton = !it.plan.newton_pair_off;
    if let Some(s) = it.sys.as_mut() {
        s.neighbor.newton = newton;
    }
    // Verlet::init, first in lmp->init(). pair_style granular counts: its constructor adds a (dummy) history fix.
    if it.sys.as_ref().is_some_and(|s| s.fixes.is_empty() && s.pair.is_none()) {
        it.warn("No fixes defined, atoms won't move");
    }
    init_fix_variables(it)?;
    let span = deform_span(it);
    if let Some(s) = it.sys.as_mut() {
        s.init_deform(span).map_err(|e| DeckError::runtime(e.to_string()))?;
    }
    super::commands::resolve_barostat_measures(it)?;
    // FixSetForce::setup runs post_force in the setup's force pass: its variables are evaluated first.
    force_values(it)?;
    init_region_walls(it)?;
    let groups = dynamic_groups(it);
    init_dynamic_groups(it, &groups)?;
    // A dynamic group updated less often than the run is long is set only at the setup: granular/in.pour.drum's
    // `every 10000` over `run 2000` is set before anything is poured and its later delete_atoms deletes nothing.
    for &k in &groups {
        let Some(sys) = it.sys.as_ref() else { break };
        let FixKind::GroupDynamic(g) = &sys.fixes[k].kind else { continue };
        let next = (step0 / g.every + 1) * g.every;
        if next > laststep {
            let name = sys.fixes[k].id.trim_start_matches("GROUP_").to_string();
            let (every, count) = (g.every, sys.atoms.mask.len());
            it.advise_at(0, format!("dynamic group {} is updated every {} steps, so this run (steps {} to {}) sets it only at its setup, on the {} atoms there are now", name, every, step0, laststep, count));
        }
    }
    let moving = it.sys.as_ref().map(|s| s.region_motion_variables()).unwrap_or_default();
    pose_regions(it, &moving)?;
    // LAMMPS sets a dynamic group in Modify::setup, after the setup's forces and before the post_force of the fixes
    // defined after it (their `setup` calls it), so those see the new members. sablier's setup applies the
    // post_force fixes itself: the groups are set before it, on the positions before the setup's periodic wrap,
    // and again after it.
    for &k in &groups {
        set_dynamic_group(it, k)?;
    }
    let stress_atom = it.computes.iter().any(|c| matches!(c.kind, crate::engine::compute::ComputeKind::StressAtom(_)));
    if let Some(s) = it.sys.as_mut() {
        s.wants_virial_atom = stress_atom;
    }
    let mixed = it.sys.as_mut().map(|s| if resume { s.setup_resume() } else { s.setup() }).transpose().map_err(|e| DeckError::runtime(e.to_string()))?.unwrap_or_default();
    warn_mixed(it, &mixed);
    warn_if_integrated_twice(it);
    // Modify::setup, after the setup's forces: FixGroup::setup sets each dynamic group (on the wrapped positions).
    for &k in &groups {
        set_dynamic_group(it, k)?;
    }
    super::compute_eval::setup_computes(it)?;
    super::chunks::setup(it)?;
    let (units, dt) = {
        let s = it.sys.as_ref().ok_or_else(|| DeckError::runtime("no box"))?;
        (s.units.name, s.dt)
    };
    it.console.screen_only(&format!("Setting up Verlet run ...\n  Unit style    : {}\n  Current step  : {}\n  Time step     : {}\n", units, step0, cfmt::g(dt, 6)));
    if let Some(left) = it.timer.walltime_left() {
        it.console.screen_only(&left);
    }
    if no_sort_bins {
        it.warn("No pairwise cutoff or binsize set. Atom sorting therefore disabled.");
    }
    // Comm::get_comm_cutoff at the setup: the ghost cutoff is the larger of comm_modify's and the neighbor's.
    let adjusted = it.sys.as_ref().map(|s| (s.neighbor.settings.ghost_cutoff, crate::engine::comm::comm_cutoff(s))).filter(|&(user, cut)| user > 0.0 && cut > user);
    if let Some((_, cut)) = adjusted {
        it.warn(format!("Communication cutoff adjusted to {}", crate::formats::cfmt::shortest(cut)));
    }
    // CommBrick::setup at the run's setup (repeated at each re-neighboring of a shrink-wrapped box, in the loop).
    warn_if_no_ghosts(it);
    // Thermo::init (lmp->init() of the run): the style decides which of its computes formulas may read.
    if it.thermo.style_one {
        let vol = it.sys.as_ref().map(|s| s.domain.box_changes()).unwrap_or(false);
        it.thermo.columns = thermo::one_columns(vol);
    }
    thermo_init(it);
    super::output_fixes::init(it)?;
    // Dump::init: a `dump_modify refresh` compute must exist by the run.
    if it.dumps.iter().any(|d| d.refresh.as_ref().is_some_and(|c| !it.computes.iter().any(|k| &k.id == c))) {
        return Err(DeckError::runtime("Dump could not find refresh compute ID"));
    }
    // Setup: fix prints and fix ave/time (their setup is their end_of_step), then dumps, then thermo header and
    // first line.
    if it.output_fixes.is_empty() {
        end_of_step_prints(it, true)?;
    } else {
        end_of_step_in_order(it, &[], span, true)?;
    }
    write_dumps(it, true)?;
    it.console.message(&format!("Per MPI rank memory allocation (min/avg/max) = {} | {} | {} Mbytes\n", mem_mb(it), mem_mb(it), mem_mb(it)));
    let header = it.thermo.header();
    it.console.message(&header);
    thermo_line(it)?;
    super::chunks::settle(it);
    let mut guard = it.sys.as_ref().map(Guard::start).transpose().map_err(unstable)?;
    let progress = make_progress(it, n);
    let move_fixes: Vec<(usize, String)> = it
        .sys
        .as_ref()
        .map(|s| s.fixes.iter().enumerate().filter(|(_, f)| matches!(f.kind, FixKind::MoveVariable(_))).map(|(k, f)| (k, f.id.clone())).collect())
        .unwrap_or_default();
    let nfix = it.sys.as_ref().map(|s| s.fixes.len()).unwrap_or(0);
    // Engine fixes with an end_of_step (fix deform), by index: when there are some, they and the fix prints run in
    // definition order (Modify::end_of_step), since a print may read the box a deform just changed.
    let end_of_step_fixes: Vec<usize> = it.sys.as_ref().map(|s| (0..s.fixes.len()).filter(|&k| s.fixes[k].kind.setmask().has(crate::engine::fixes::Hooks::END_OF_STEP)).collect()).unwrap_or_default();
    let local_pair_dumps = (it.dumps.iter().any(|d| d.local) || super::ave_histo::samples_local(it, None)) && it.computes.iter().any(|c| matches!(&c.kind, crate::engine::compute::ComputeKind::PairLocal(p) if p.needs_single()));
    it.ghost_velocities = None;
    // A barostat reads the pressure at every step (`FixNH`'s `pressure->addstep(ntimestep+1)`).
    let barostat = it.sys.as_ref().is_some_and(|s| s.fixes.iter().any(|f| matches!(f.kind, FixKind::NphSphere(_))));
    let has_force_vars = it.sys.as_ref().is_some_and(|s| s.fixes.iter().any(|f| matches!(f.kind, FixKind::SetForce(_) | FixKind::Gravity(_)) && it.fix_vars.contains_key(&f.id)));
    // LAMMPS starts its timer after the setup (`Run::command`: setup, then `timer->init()` and the loop), so
    // "Loop time" and the `cpu` thermo keyword leave out the setup's list build, forces and output.
    let t0 = Instant::now();
    it.clock.started = Some(t0);
    let mut timer = Timer::start();
    let cpu0 = timer::process_cpu_seconds();
    // `timer timeout`: the step at which the run next looks at the clock, and the steps done when it stops.
    let mut next_check = it.timer.first_check();
    let timeout_at_start = it.timer.timeout;
    let mut done = n;
    for i in 0..n {
        let (stop, reached) = it.timer.check(i, &mut next_check);
        if reached {
            it.warn("Wall time limit reached");
        }
        if stop {
            done = i;
            break;
        }
        if let Some(s) = it.sys.as_mut() {
            s.step += 1;
        }
        // LAMMPS's stamps (`Verlet::run`): initial integration in Modify, the neighbor decision in Other, exchange
        // and sort in Comm, the build in Neigh, the pair style in Pair, post_force, final integration and
        // end_of_step in Modify, output in Output. sablier's guard goes to Other.
        timer.stamp(None);
        for k in 0..nfix {
            let values = match move_fixes.iter().find(|(m, _)| *m == k) {
                Some((_, id)) => Some(move_values(it, id)?),
                None => None,
            };
            if let Some(s) = it.sys.as_mut() {
                s.initial_integrate_fix(k, values.as_ref()).map_err(|e| DeckError::runtime(e.to_string()))?;
            }
        }
        // post_integrate: the dynamic groups due at this step.
        for &k in &groups {
            let due = it.sys.as_ref().is_some_and(|s| matches!(&s.fixes[k].kind, FixKind::GroupDynamic(g) if g.due(s.step)));
            if due {
                set_dynamic_group(it, k)?;
            }
        }
        let virial = barostat || virial_due(it, in_run, step0) || signals::pending().is_some();
        let vatom = vatom_due(it);
        let sys = it.sys.as_mut().ok_or_else(|| DeckError::runtime("no box"))?;
        timer.stamp(Some(Section::Modify));
        let rebuilt = sys.neighbor_step(&mut timer).map_err(rebuild_error)?;
        // Warnings raised inside the step (fix pour's short insertions), printed when LAMMPS prints them.
        for w in std::mem::take(&mut sys.warnings) {
            it.warn(w);
        }
        let sys = it.sys.as_mut().ok_or_else(|| DeckError::runtime("no box"))?;
        if rebuilt && sys.domain.box_changes() {
            // LAMMPS resets a changing box and its communication (`Comm::setup`) at every re-neighboring, with
            // the warning each time the cutoff is 0.
            warn_if_no_ghosts(it);
        }
        if local_pair_dumps {
            keep_ghost_velocities(it);
        }
        let sys = it.sys.as_mut().ok_or_else(|| DeckError::runtime("no box"))?;
        sys.pair_forces(false, virial, vatom);
        // Without a pair style LAMMPS stamps no Pair (its force clear is in Other; sablier clears in the pair pass).
        timer.stamp(sys.pair.is_some().then_some(Section::Pair));
        if !moving.is_empty() {
            pose_regions(it, &moving)?;
        }
        if has_force_vars {
            force_values(it)?;
        }
        let sys = it.sys.as_mut().ok_or_else(|| DeckError::runtime("no box"))?;
        sys.post_force(false).map_err(|e| DeckError::runtime(e.to_string()))?;
        sys.final_integrate().map_err(|e| DeckError::runtime(e.to_string()))?;
        timer.stamp(Some(Section::Modify));
        let mut deep = None;
        if let Some(g) = guard.as_mut() {
            g.after_step(sys, rebuilt).map_err(unstable)?;
            deep = g.take_warning();
        }
        timer.stamp(None);
        let step = sys.step;
        if let Some(w) = deep {
            it.advise(format!("{} (the run goes on)\n    {}", w.headline, w.detail));
        }
        if end_of_step_fixes.is_empty() && it.output_fixes.is_empty() {
            end_of_step_prints(it, false)?;
        } else {
            end_of_step_in_order(it, &end_of_step_fixes, span, false)?;
        }
        timer.stamp(Some(Section::Modify));
        write_dumps(it, false)?;
        restart::periodic_write(it, in_run, step0)?;
        let every = it.thermo.every;
        if (every > 0 && step % every == 0) || step == laststep {
            thermo_line(it)?;
        }
        // Positions that `units reduced` chunk binning in dumps or thermo left as LAMMPS's in-place binning does.
        super::chunks::settle(it);
        timer.stamp(Some(Section::Output));
        // A stop writes a restart the resumed run's first thermo line reads the pressure from: the stop waits
        // for a step that tallied the virial (the next one, when the signal came during this step's forces).
        if signals::pending().is_some() && virial {
            if let Some(p) = &progress {
                p.finish_and_clear();
            }
            finish_run(it, t0, step - step0, &timer, cpu0)?;
            // A restart written on the last step of the run is a state between runs.
            return signals::stop_if_signalled(it, (step < laststep).then_some(in_run));
        }
        if let Some(p) = &progress {
            p.inc(1);
            if step % 1000 == 0 {
                p.set_message(loop_vars(it));
            }
        }
    }
    if let Some(p) = progress {
        p.finish_and_clear();
    }
    super::output_fixes::post_run(it, timeout_at_start);
    finish_run(it, t0, done, &timer, cpu0)
}

/// LAMMPS's warning from `Modify::init` (in `lmp->init()`: a run's setup, write_data, write_restart): an atom in
/// the groups of two integrating fixes (nve/sphere and a fix move on the same atoms) is moved twice per step,
/// rarely what a deck means.
pub fn warn_if_integrated_twice(it: &mut Interpreter) {
    let twice = it.sys.as_ref().is_some_and(|s| {
        let bits: Vec<u32> = s.fixes.iter().filter(|f| f.kind.integrates()).map(|f| f.groupbit).collect();
        bits.len() > 1 && s.atoms.mask.iter().any(|&m| bits.iter().filter(|&&b| m & b != 0).count() > 1)
    });
    if twice {
        it.warn("One or more atoms are time integrated more than once");
    }
}

/// LAMMPS's warning from `CommBrick::setup` (at a run's setup, write_data, write_restart) when its
/// communication cutoff is 0: no pair style and no `comm_modify cutoff`.
pub fn warn_if_no_ghosts(it: &mut Interpreter) {
    if it.sys.as_ref().is_some_and(|s| crate::engine::comm::comm_cutoff(s) == 0.0) {
        it.warn("Communication cutoff is 0.0. No ghost atoms will be generated. Atoms may get lost.");
    }
}

/// Whether this step's force pass tallies the virial (LAMMPS's `vflag`): at the steps where something may read
/// the pressure, as LAMMPS adds them to its pressure computes' lists: thermo output (every N and the run's
/// last step) and `fix print`; and where a restart is written, since a resumed run starts with a thermo line.
/// Between those, the pass does no virial arithmetic (LAMMPS's `ev_set`).
fn virial_due(it: &Interpreter, in_run: InRun, firststep: i64) -> bool {
    let Some(step) = it.sys.as_ref().map(|s| s.step) else { return false };
    thermo_or_print_due(it, step)
        || super::output_fixes::may_invoke_at(it, step)
        || step == in_run.laststep
        || it.restarts.periodic.as_ref().is_some_and(|p| p.due(step, firststep))
        || pressure_in_dump_due(it, step)
}

/// Whether this step's force pass tallies the per-atom virial (LAMMPS's `vflag_atom`): with a `compute
/// stress/atom`, at the steps an output may invoke it (dumps, thermo, fix print), as `Modify::addstep_compute`
/// adds every output step to the computes that need a tally. Without one, never.
fn vatom_due(it: &Interpreter) -> bool {
    let Some(step) = it.sys.as_ref().filter(|s| s.wants_virial_atom).map(|s| s.step) else { return false };
    thermo_or_print_due(it, step) || super::output_fixes::may_invoke_at(it, step) || it.dumps.iter().any(|d| d.due(step, false))
}

/// Whether a thermo row or a `fix print` line falls due at `step`.
fn thermo_or_print_due(it: &Interpreter, step: i64) -> bool {
    let every = it.thermo.every;
    (every > 0 && step % every == 0) || it.prints.iter().any(|p| step % p.every == 0)
}

/// Whether a `compute pressure` of the deck may be invoked by a dump's columns (through a variable) at this step.
fn pressure_in_dump_due(it: &Interpreter, step: i64) -> bool {
    it.computes.iter().any(|c| matches!(c.kind, crate::engine::compute::ComputeKind::Pressure(_))) && it.dumps.iter().any(|d| d.due(step, false))
}

/// What `lmp->init()` (a run's setup, write_restart, write_data, delete_atoms overlap) does to the computes: none
/// invoked since, and thermo's used by the style ready for formulas (`Invoked::init`).
pub fn thermo_init(it: &Interpreter) {
    let keywords: Vec<String> = it.thermo.columns.iter().map(|c| c.keyword.clone()).collect();
    it.invoked.init(&keywords);
}

/// The run summary (`Finish::end`) and the time bookkeeping of `Update::update_time`. `cpu0`: the process's CPU
/// seconds when the loop started.
fn finish_run(it: &mut Interpreter, t0: Instant, n: i64, timer: &Timer, cpu0: f64) -> Result<(), DeckError> {
    let elapsed = t0.elapsed().as_secs_f64();
    let loop_cpu = timer::process_cpu_seconds() - cpu0;
    let sys = it.sys.as_mut().ok_or_else(|| DeckError::runtime("no box"))?;
    sys.update_time();
    it.clock.running = false;
    let summary = RunSummary {
        loop_wall: elapsed,
        loop_cpu,
        threads: crate::engine::pool::pool().size(),
        steps: n,
        natoms: sys.atoms.len(),
        performance: sys.units.performance,
        dt: sys.dt,
        timer,
        settings: it.timer,
        nghost: crate::engine::comm::ghost_count(sys),
        // LAMMPS's list statistics: pairs through periodic images count once per side, as its ghosts do.
        neighbors: sys.neighbor.list.len(),
        builds: sys.neighbor.nbuilds,
        dangerous: sys.neighbor.settings.check.then_some(sys.neighbor.ndanger),
    };
    let text = summary.text();
    it.console.message(&text);
    let _ = clock(it);
    Ok(())
}

/// A re-neighboring that LAMMPS would refuse, with what usually causes it.
fn rebuild_error(e: crate::engine::system::EngineError) -> DeckError {
    use crate::engine::{neighbor::BinError, system::EngineError};
    let err = DeckError::runtime(e.to_string());
    match e {
        EngineError::Bins(BinError::DomainTooLarge | BinError::TooMany) => err.with_help(
            "a shrink-wrapped side followed atoms flung far away, most likely by the forces of an unstable step (a stiff contact or a deep overlap at the start); `sablier check` gives the contacts' stable timesteps",
        ),
        _ => err,
    }
}

/// A guard's finding as a deck error at the `run` line: the diagnosis goes in the help text.
fn unstable(e: Instability) -> DeckError {
    DeckError::runtime(e.headline).with_help(e.detail)
}

fn mem_mb(it: &Interpreter) -> String {
    let n = it.sys.as_ref().map(|s| s.atoms.len()).unwrap_or(0) as f64;
    cfmt::g(n * 400.0 / 1.0e6 + 4.0, 4)
}

fn loop_vars(it: &Interpreter) -> String {
    let mut parts = Vec::new();
    for name in it.vars.names() {
        if let Some(v) = it.vars.get(name) {
            if matches!(v, VarStyle::Loop { .. } | VarStyle::Index { .. }) {
                parts.push(format!("{}={}", name, super::env::string_value(v)));
            }
        }
    }
    parts.join(" ")
}

fn make_progress(it: &Interpreter, n: i64) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !it.opts.progress || n < 2000 || !std::io::stderr().is_terminal() {
        return None;
    }
    let p = indicatif::ProgressBar::new(n as u64);
    p.set_style(indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} steps  {per_sec}  ETA {eta}  {msg}").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
    p.set_message(loop_vars(it));
    Some(p)
}

/// `FixDeform::init`, `FixSetForce::init`, `FixAveForce::init` on their variables, and `FixDeform::init`'s
/// "More than one fix deform": every variable a fix names exists and is equal-style.
fn init_fix_variables(it: &mut Interpreter) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    if sys.fixes.iter().filter(|f| matches!(f.kind, FixKind::Deform(_))).count() > 1 {
        return Err(DeckError::illegal("More than one fix deform"));
    }
    for f in &sys.fixes {
        let Some(vars) = it.fix_vars.get(&f.id) else { continue };
        let style = f.kind.style();
        for (_, n) in vars {
            match it.vars.get(n) {
                Some(VarStyle::Equal { .. }) => {}
                Some(_) => return Err(DeckError::illegal(format!("Variable for fix {} is invalid style", style)).with_help(format!("fix {} needs an equal-style variable", f.id))),
                None => return Err(DeckError::illegal(format!("Variable name for fix {} does not exist", style)).with_help(format!("fix {} refers to v_{}", f.id, n))),
            }
        }
    }
    Ok(())
}

/// The run's clock as fix deform reads it.
fn deform_span(it: &Interpreter) -> crate::engine::fixes::deform::RunSpan {
    let dt = it.sys.as_ref().map(|s| s.dt).unwrap_or(0.0);
    crate::engine::fixes::deform::RunSpan { firststep: it.clock.firststep, beginstep: it.clock.beginstep, endstep: it.clock.endstep, dt }
}

/// The equal-style variables of fix setforce / aveforce evaluated into their values (`FixSetForce::post_force`
/// evaluates them at each call, before touching a force).
fn force_values(it: &mut Interpreter) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let jobs: Vec<(usize, Vec<(usize, String)>)> = sys.fixes.iter().enumerate().filter(|(_, f)| matches!(f.kind, FixKind::SetForce(_) | FixKind::Gravity(_))).filter_map(|(k, f)| it.fix_vars.get(&f.id).map(|v| (k, v.clone()))).collect();
    for (k, vars) in jobs {
        for (c, name) in vars {
            let v = it.eval_variable(&name)?;
            let Some(sys) = it.sys.as_mut() else { continue };
            let bit = sys.fixes[k].groupbit;
            match &mut sys.fixes[k].kind {
                FixKind::SetForce(s) => s.values[c] = v,
                FixKind::Gravity(g) => g.set_magnitude(v, &sys.atoms, bit),
                _ => {}
            }
        }
    }
    Ok(())
}

/// Modify::end_of_step with fix deform, fix ave/time or fix halt: the engine's end_of_step fixes, the fix prints
/// and the output fixes in definition order (`setup`: Modify::setup, where only prints and ave/time act).
fn end_of_step_in_order(it: &mut Interpreter, fixes: &[usize], span: crate::engine::fixes::deform::RunSpan, setup: bool) -> Result<(), DeckError> {
    let order = it.fix_order.clone();
    for id in &order {
        if let Some(p) = it.prints.iter().position(|p| &p.id == id) {
            print_one(it, p)?;
            continue;
        }
        if let Some(k) = it.ave_chunks.iter().position(|f| &f.id == id) {
            super::chunks::end_of_step(it, k)?;
            continue;
        }
        if let Some(k) = it.output_fixes.iter().position(|f| &f.id == id) {
            super::output_fixes::end_of_step(it, k, setup)?;
            continue;
        }
        let Some(sys) = it.sys.as_ref() else { return Ok(()) };
        let Some(&k) = fixes.iter().find(|&&k| &sys.fixes[k].id == id) else { continue };
        let due = match &sys.fixes[k].kind {
            FixKind::Deform(d) => sys.step % d.nevery == 0,
            _ => false,
        };
        if !due {
            continue;
        }
        // FixDeform::end_of_step evaluates each variable dimension's length change, then its rate, then the tilts'.
        let mut values = crate::engine::fixes::deform::Variables::default();
        for (slot, name) in it.fix_vars.get(id).cloned().unwrap_or_default() {
            values.set(slot, it.eval_variable(&name)?);
        }
        if let Some(sys) = it.sys.as_mut() {
            sys.end_of_step_fix(k, span, &values);
        }
    }
    Ok(())
}

/// `fix print` at setup (`setup()` calls `end_of_step`) or at the end of a step.
fn end_of_step_prints(it: &mut Interpreter, _setup: bool) -> Result<(), DeckError> {
    if !it.ave_chunks.is_empty() {
        // fix ave/chunk and fix print in definition order (`Modify::end_of_step`, and `setup` at a run's start).
        for id in it.fix_order.clone() {
            if let Some(k) = it.prints.iter().position(|p| p.id == id) {
                print_one(it, k)?;
            } else if let Some(k) = it.ave_chunks.iter().position(|f| f.id == id) {
                super::chunks::end_of_step(it, k)?;
            }
        }
        return Ok(());
    }
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    let due: Vec<usize> = (0..it.prints.len()).filter(|&k| step % it.prints[k].every == 0).collect();
    for k in due {
        print_one(it, k)?;
    }
    Ok(())
}

/// Fix print `k` at this step, when due.
fn print_one(it: &mut Interpreter, k: usize) -> Result<(), DeckError> {
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    if step % it.prints[k].every != 0 {
        return Ok(());
    }
    {
        let text = it.prints[k].text.clone();
        let line = it.substitute_all(&text)?;
        let p = &it.prints[k];
        if p.screen {
            let s = format!("{}\n", line);
            it.console.message(&s);
        }
        if let Some(f) = &p.file {
            use std::io::Write;
            let mut fh = std::fs::OpenOptions::new().append(true).create(true).open(f).map_err(|e| DeckError::runtime(format!("Cannot open fix print file {}: {}", f.display(), crate::interpreter::error::io_reason(&e))))?;
            writeln!(fh, "{}", line).map_err(|e| DeckError::runtime(format!("Cannot write fix print file {}: {}", f.display(), crate::interpreter::error::io_reason(&e))))?;
        }
    }
    Ok(())
}

/// The dumps due at this step (`setup`: at a run's setup, `DumpCustom::due`); a dump timed by `every v_name`
/// then takes its next step from the variable (`Output::setup`, `Output::write`).
fn write_dumps(it: &mut Interpreter, setup: bool) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let step = sys.step;
    for k in 0..it.dumps.len() {
        let timed = it.dumps[k].every_var.is_some() && (setup || it.dumps[k].next_var == Some(step));
        if it.dumps[k].due(step, setup) {
            let mut d = std::mem::replace(&mut it.dumps[k], placeholder_dump());
            let r = write_dump_now_with(it, &mut d, setup);
            it.dumps[k] = d;
            r.map_err(|e| dump_error(it, k, e))?;
        }
        if timed {
            next_dump_step(it, k, step)?;
        }
    }
    Ok(())
}

/// An empty dump, held in a dump's place while it is written (so the interpreter can evaluate its columns).
fn placeholder_dump() -> crate::outputs::dump::DumpCustom {
    crate::outputs::dump::DumpCustom::new(String::new(), String::new(), 1, String::new(), Vec::new(), String::new())
}

/// `dump_modify every v_name`: the next step to write, which must lie ahead.
fn next_dump_step(it: &mut Interpreter, k: usize, step: i64) -> Result<(), DeckError> {
    let Some(name) = it.dumps[k].every_var.clone() else { return Ok(()) };
    let located = |it: &Interpreter, e: DeckError| match it.dump_sites.get(&it.dumps[k].id) {
        Some(loc) if e.location.is_none() => e.at(loc.clone()),
        _ => e,
    };
    if it.vars.get(&name).is_none() {
        return Err(located(it, DeckError::illegal("Variable name for dump every does not exist")));
    }
    // `Variable::equalstyle`: equal and internal variables.
    if !matches!(it.vars.get(&name), Some(super::variables::VarStyle::Equal { .. } | super::variables::VarStyle::Internal(_))) {
        return Err(located(it, DeckError::illegal("Variable for dump every is invalid style")));
    }
    let next = it.eval_variable(&name)? as i64;
    if next <= step {
        return Err(located(it, DeckError::runtime("Dump every variable returned a bad timestep")));
    }
    it.dumps[k].next_var = Some(next);
    Ok(())
}

/// Writes one snapshot of `d` now (a due dump, or `write_dump`'s), its `c_`/`v_` columns and thresholds
/// evaluated for it.
pub fn write_dump_now(it: &mut Interpreter, d: &mut crate::outputs::dump::DumpCustom) -> Result<(), DeckError> {
    write_dump_now_with(it, d, false).map_err(|e| DeckError::runtime(e.to_string()))
}

fn write_dump_now_with(it: &mut Interpreter, d: &mut crate::outputs::dump::DumpCustom, setup: bool) -> Result<(), crate::outputs::dump::DumpError> {
    use crate::outputs::dump::DumpError;
    let bit = it.sys.as_ref().and_then(|s| s.group_bit(&d.group)).unwrap_or(1);
    // The computes and atom-style variables of `c_`/`v_` columns, evaluated once for this snapshot.
    let extra = if d.local {
        local_columns(it, &d.extra, setup)
    } else {
        let mut extra = Vec::with_capacity(d.extra.len());
        for w in &d.extra {
            let src = super::compute_eval::AtomSource::parse(w).ok_or_else(|| DumpError::Format(format!("Invalid attribute {} in dump custom command", w)))?;
            let mut env = it.env();
            extra.push(src.values(&mut env, bit).map_err(|e| DumpError::Format(e.to_string()))?);
        }
        extra
    };
    // `dump_modify region`: the region posed for this step (`Region::prematch`), then each atom tested.
    if let Some(id) = &d.region {
        it.pose_region(id).map_err(|e| DumpError::Format(e.to_string()))?;
    }
    let region = d.region.as_ref().and_then(|id| it.regions.iter().find(|r| &r.id == id));
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let inside: Option<Vec<bool>> = region.map(|r| sys.atoms.x.iter().map(|x| r.matches(x)).collect());
    d.write(sys, bit, &extra, inside.as_deref())
}

/// Before the pair pass of a step whose end writes a `dump local` of pair/local or samples a histogram of local
/// values: the velocities the ghost atoms now hold (`GhostVelocities`).
fn keep_ghost_velocities(it: &mut Interpreter) {
    let Some(sys) = it.sys.as_ref() else { return };
    let step = sys.step;
    if !it.dumps.iter().any(|d| d.local && d.due(step, false)) && !super::ave_histo::samples_local(it, Some(step)) {
        return;
    }
    let g = it.ghost_velocities.get_or_insert_with(Default::default);
    g.step = step;
    g.v.clone_from(&sys.atoms.v);
    g.omega.clone_from(&sys.atoms.omega);
}

/// The columns of a `dump local`: each local compute invoked once for the snapshot (`DumpLocal::count`), its rows
/// read by every column that names it.
fn local_columns(it: &mut Interpreter, words: &[String], setup: bool) -> Vec<Vec<f64>> {
    let mut lists = std::mem::take(&mut it.local_lists);
    let out = local_columns_with(it, words, setup, &mut lists);
    it.local_lists = lists;
    out
}

fn local_columns_with(it: &Interpreter, words: &[String], setup: bool, lists: &mut super::compute_eval::LocalLists) -> Vec<Vec<f64>> {
    let Some(sys) = it.sys.as_ref() else { return Vec::new() };
    let mut rows: std::collections::HashMap<&str, Vec<Vec<f64>>> = std::collections::HashMap::new();
    let mut out = Vec::with_capacity(words.len());
    for w in words {
        let Some(super::compute_eval::AtomSource::Compute { id, col }) = super::compute_eval::AtomSource::parse(w) else {
            out.push(Vec::new());
            continue;
        };
        let Some(c) = it.computes.iter().find(|c| c.id == id) else {
            out.push(Vec::new());
            continue;
        };
        // The ghosts are current at a run's setup and stale at the end of a step (`GhostVelocities`).
        let ghost = it.ghost_velocities.as_ref().filter(|g| g.step == sys.step && it.clock.running && !setup);
        let r = rows.entry(c.id.as_str()).or_insert_with(|| super::compute_eval::local_rows(sys, c, ghost, lists).unwrap_or_default());
        let k = col.map_or(0, |n| n - 1);
        out.push(r.iter().map(|row| row.get(k).copied().unwrap_or(0.0)).collect());
    }
    out
}

/// A dump that cannot be opened or written is reported at its file name in the `dump` command.
fn dump_error(it: &Interpreter, k: usize, e: crate::outputs::dump::DumpError) -> DeckError {
    let mut err = DeckError::runtime(e.to_string());
    if matches!(e, crate::outputs::dump::DumpError::Open(..)) {
        err = err.with_help("create the dump's directory first (e.g. `shell mkdir dir`) and check it is writable");
    }
    match it.dump_sites.get(&it.dumps[k].id) {
        Some(loc) => err.at(loc.clone()),
        None => err,
    }
}

fn thermo_line(it: &mut Interpreter) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Ok(());
    }
    it.thermo_warning_check();
    lost_check(it)?;
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let norm = it.thermo_norm();
    let natoms = sys.atoms.len().max(1) as f64;
    let cols = it.thermo.columns.clone();
    let mut vals = Vec::with_capacity(cols.len());
    for c in &cols {
        let v = if let Some(name) = c.keyword.strip_prefix("v_") {
            it.eval_variable(name)?
        } else if let Some(rest) = c.keyword.strip_prefix("c_") {
            let (cid, tail) = rest.split_once('[').unwrap_or((rest, ""));
            let tail = tail.trim_end_matches(']');
            let mut env = it.env();
            let builtin = if super::env::is_thermo_compute(env.computes, cid) { env.thermo_compute(cid, tail.parse::<usize>().ok()) } else { None };
            let x = if let Some(x) = builtin {
                x
            } else {
                let comp = env.computes.iter().find(|k| k.id == cid).ok_or_else(|| DeckError::runtime(format!("Could not find thermo custom compute ID {}", cid)))?;
                match tail.split_once("][") {
                Some((i, j)) => {
                    let (i, j) = (i.parse::<usize>().unwrap_or(0), j.parse::<usize>().unwrap_or(0));
                    env.compute_array_element(comp, i, j)
                }
                    None => env.compute_reference(comp, tail.parse::<usize>().ok()),
                }
            }
            .map_err(|e| DeckError::runtime(e.to_string()))?;
            if norm && c.extensive {
                x / natoms
            } else {
                x
            }
        } else if let Some((id, el)) = c.keyword.strip_prefix("f_").and_then(crate::engine::fixes::values::Element::parse) {
            let (fix, _) = super::output_fixes::find(&it.output_fixes, id).ok_or_else(|| DeckError::runtime("Could not find thermo fix ID"))?;
            let x = el.value(fix);
            if norm && c.extensive {
                x / natoms
            } else {
                x
            }
        } else {
            // The keyword comes per atom already when `norm` is on (as in a formula).
            let mut env = it.env();
            crate::script::formula::FormulaEnv::keyword(&mut env, &c.keyword).map_err(|e| DeckError::runtime(e.to_string()))?
        };
        vals.push(v);
    }
    let line = it.thermo.line(&vals).map_err(|e| DeckError::runtime(e.to_string()))?;
    it.console.message(&line);
    Ok(())
}

/// `Thermo::lost_check` at each thermo line: when the count differs from the system's (`atom->natoms`), `lost
/// error` stops, `lost warn` warns the first time, `lost ignore` says nothing; the count then becomes the current
/// one in every case (LAMMPS 29Sep2021 assigns `lost_check`'s return to `atom->natoms` even when ignoring).
fn lost_check(it: &mut Interpreter) -> Result<(), DeckError> {
    use crate::outputs::thermo::LostPolicy;
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let (original, current) = (sys.natoms_read, sys.atoms.len());
    if original == current {
        return Ok(());
    }
    let text = format!("Lost atoms: original {} current {}", original, current);
    match it.thermo.lost {
        LostPolicy::Error => return Err(DeckError::runtime(text).with_help("atoms crossed a fixed (f) boundary; use m or s boundaries, walls, or `thermo_modify lost warn|ignore`")),
        LostPolicy::Warn if !it.thermo.lost_warned => {
            it.thermo.lost_warned = true;
            it.warn(text);
        }
        LostPolicy::Warn | LostPolicy::Ignore => {}
    }
    if let Some(sys) = it.sys.as_mut() {
        sys.natoms_read = current;
    }
    Ok(())
}

/// After create_atoms / set / displace_atoms: pairs overlapping by more than 1 % of a diameter start with
/// large repulsive forces (LAMMPS runs them without a word). Pairs excluded from the neighbor list are skipped.
fn warn_overlaps(it: &mut Interpreter) {
    let Some(sys) = it.sys.as_ref() else { return };
    let excl = sys.neighbor.settings.exclude.clone();
    let skip = move |a: usize, b: usize| excl.iter().any(|&(p, q)| (p == a && q == b) || (p == b && q == a));
    if let Some(o) = crate::engine::create_atoms::overlaps(&sys.atoms, &sys.domain, 0.01, &skip) {
        it.advise_at(
            0,
            format!(
                "{} pair(s) of atoms overlap by more than 1% of the smaller diameter at the start of this run (worst: atoms {} and {}, {:.1}% of a diameter); the contact forces will push them apart violently. Space the lattice wider, set smaller diameters, or delete the overlapping atoms",
                o.count,
                o.worst.0,
                o.worst.1,
                100.0 * o.worst.2
            ),
        );
    }
}
