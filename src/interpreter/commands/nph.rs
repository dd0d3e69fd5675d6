//! The arguments of `fix nph/sphere` (`FixNH::FixNH`, `FixNHSphere::FixNHSphere`, `FixNPHSphere::FixNPHSphere`),
//! keyword by keyword in LAMMPS's order and words. Words count from `fix` = 0, so LAMMPS's `arg[k]` is word k + 1.
//! Also its `fix_modify temp|press` (`FixNH::modify_param`) and the look-up of those computes at each run.

use crate::engine::compute::{Compute, ComputeKind, Pressure, Temp, TempStyle};
use crate::engine::fixes::nph_sphere::{Barostat, Couple, Measures, NphSphere};
use crate::engine::fixes::FixKind;
use crate::engine::Vec3;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

/// `fix ID group nph/sphere keyword values ...`.
pub fn parse_nph_sphere(it: &Interpreter, a: &Args) -> Result<FixKind, DeckError> {
    let illegal = |i: usize| DeckError::illegal("Illegal fix nvt/npt/nph command").at_word(i.min(a.len().saturating_sub(1)));
    if a.len() < 5 {
        return Err(illegal(a.len()));
    }
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    let domain = &sys.domain;
    let two_d = domain.dimension == 2;
    let mut b = Barostat::defaults(domain);
    // Needs `n` values after keyword `i`.
    let need = |i: usize, n: usize| if i + n < a.len() { Ok(()) } else { Err(illegal(a.len())) };
    let mut i = 4;
    while i < a.len() {
        match a.word(i) {
            "temp" => {
                need(i, 3)?;
                return Err(DeckError::illegal("Temperature control can not be used with fix nph/sphere").at_word(i).with_help("fix nph/sphere is the barostat alone; LAMMPS's npt/sphere adds the thermostat"));
            }
            w @ ("iso" | "aniso" | "tri") => {
                need(i, 3)?;
                let (start, stop, period) = (a.num(i + 1)?, a.num(i + 2)?, a.num(i + 3)?);
                b.pcouple = if w == "iso" { Couple::Xyz } else { Couple::None };
                for k in 0..3 {
                    (b.p_start[k], b.p_stop[k], b.p_period[k], b.p_flag[k]) = (start, stop, period, true);
                }
                if w == "tri" {
                    b.scale = [false; 3];
                    for k in 3..6 {
                        (b.p_start[k], b.p_stop[k], b.p_period[k], b.p_flag[k]) = (0.0, 0.0, period, true);
                    }
                }
                if two_d {
                    // 2-D: z, and for tri the yz and xz tilts, are not barostatted.
                    let off: &[usize] = if w == "tri" { &[2, 3, 4] } else { &[2] };
                    for &k in off {
                        (b.p_start[k], b.p_stop[k], b.p_period[k], b.p_flag[k]) = (0.0, 0.0, 0.0, false);
                    }
                }
                i += 4;
            }
            w @ ("x" | "y" | "z" | "yz" | "xz" | "xy") => {
                need(i, 3)?;
                let k = ["x", "y", "z", "yz", "xz", "xy"].iter().position(|&n| n == w).unwrap_or(0);
                (b.p_start[k], b.p_stop[k], b.p_period[k], b.p_flag[k]) = (a.num(i + 1)?, a.num(i + 2)?, a.num(i + 3)?, true);
                b.deviatoric = true;
                if k >= 3 {
                    b.scale[k - 3] = false;
                }
                if two_d && matches!(w, "z" | "yz" | "xz") {
                    return Err(DeckError::illegal("Invalid fix nvt/npt/nph command for a 2d simulation").at_word(i));
                }
                i += 4;
            }
            "couple" => {
                need(i, 1)?;
                b.pcouple = match a.word(i + 1) {
                    "xyz" => Couple::Xyz,
                    "xy" => Couple::Xy,
                    "yz" => Couple::Yz,
                    "xz" => Couple::Xz,
                    "none" => Couple::None,
                    _ => return Err(illegal(i + 1)),
                };
                i += 2;
            }
            "drag" => {
                need(i, 1)?;
                b.drag = a.num(i + 1)?;
                if b.drag < 0.0 {
                    return Err(illegal(i + 1));
                }
                i += 2;
            }
            "ptemp" => {
                need(i, 1)?;
                let t = a.num(i + 1)?;
                if t <= 0.0 {
                    return Err(illegal(i + 1));
                }
                b.p_temp = Some(t);
                i += 2;
            }
            "dilate" => {
                need(i, 1)?;
                let g = a.word(i + 1);
                b.dilate = if g == "all" {
                    None
                } else {
                    Some(sys.group_bit(g).ok_or_else(|| DeckError::illegal("Fix nvt/npt/nph dilate group ID does not exist").at_word(i + 1))?)
                };
                i += 2;
            }
            // The thermostat's settings: accepted and unused, as LAMMPS does without `temp`.
            w @ ("tchain" | "tloop") => {
                need(i, 1)?;
                let n = a.int(i + 1)?;
                if n < i64::from(w == "tchain") {
                    return Err(illegal(i + 1));
                }
                i += 2;
            }
            w @ ("pchain" | "ploop" | "nreset") => {
                need(i, 1)?;
                let n = a.int(i + 1)?;
                if n < 0 {
                    return Err(illegal(i + 1));
                }
                match w {
                    "pchain" => b.mpchain = n as usize,
                    "ploop" => b.nc_pchain = n,
                    _ => b.nreset_h0 = n,
                }
                i += 2;
            }
            w @ ("mtk" | "flip" | "scalexy" | "scalexz" | "scaleyz") => {
                need(i, 1)?;
                let v = match a.word(i + 1) {
                    "yes" => true,
                    "no" => false,
                    _ => return Err(illegal(i + 1)),
                };
                match w {
                    "mtk" => b.mtk = v,
                    "flip" => b.flip = v,
                    "scaleyz" => b.scale[0] = v,
                    "scalexz" => b.scale[1] = v,
                    _ => b.scale[2] = v,
                }
                i += 2;
            }
            "update" => {
                need(i, 1)?;
                return match a.word(i + 1) {
                    "dipole" | "dipole/dlm" => Err(DeckError::unsupported(format!("fix nph/sphere update {} (point dipoles)", a.word(i + 1))).at_word(i + 1)),
                    _ => Err(illegal(i + 1)),
                };
            }
            "fixedpoint" => {
                need(i, 3)?;
                b.fixedpoint = Vec3::new(a.num(i + 1)?, a.num(i + 2)?, a.num(i + 3)?);
                i += 4;
            }
            "disc" => {
                if !two_d {
                    return Err(DeckError::illegal("Fix nvt/nph/npt sphere disc option requires 2d simulation").at_word(i));
                }
                b.inertia = 0.5;
                i += 1;
            }
            // fix nh/uef's keywords, which FixNH steps over (and so ignores) for every other style.
            "erate" | "strain" => i += 3,
            "ext" => i += 2,
            _ => return Err(illegal(i).with_help("the keywords of fix nph/sphere are iso, aniso, tri, x, y, z, xy, xz, yz, couple, drag, ptemp, dilate, pchain, mtk, ploop, nreset, scalexy, scalexz, scaleyz, flip, fixedpoint, disc")),
        }
    }
    NphSphere::new(b, domain, a.word(1)).map(|n| FixKind::NphSphere(Box::new(n))).map_err(|e| DeckError::illegal(e.to_string()).at_word(3))
}

/// `fix_modify ID temp T` of a barostat (`FixNH::modify_param`): T must be a temperature compute, `thermo_temp`
/// included; one not on group all draws LAMMPS's warning. The fix's pressure then takes T for its kinetic part
/// (`reset_extra_compute_fix`), a pressure compute named by `fix_modify press` too. `at`: the word of T.
pub fn modify_temp(it: &mut Interpreter, fix_id: &str, a: &Args, at: usize) -> Result<(), DeckError> {
    let id = a.word(at);
    let temp = temperature_compute(it, id).map_err(|e| e.at_word(at))?;
    if temp.group != "all" {
        it.warn("Temperature for fix modify is not for group all");
    }
    let press_id = barostat(it, fix_id).and_then(|n| n.measures.press_id.clone());
    match press_id.as_deref() {
        // thermo's own pressure would take T for thermo's press too: sablier keeps thermo_press on thermo_temp.
        Some("thermo_press") if id != "thermo_temp" => {
            return Err(DeckError::unsupported("fix_modify temp after fix_modify press thermo_press (LAMMPS then gives thermo_press, and thermo's press, this temperature)").at_word(at));
        }
        Some(p) => {
            if let Some(c) = it.computes.iter_mut().find(|c| c.id == p) {
                if let ComputeKind::Pressure(press) = &mut c.kind {
                    press.temp = Some(id.to_string());
                }
            }
        }
        None => {}
    }
    if let Some(n) = barostat(it, fix_id) {
        n.measures.temp_id = Some(id.to_string());
    }
    Ok(())
}

/// `fix_modify ID press P` of a barostat: P must be a pressure compute, `thermo_press` included.
pub fn modify_press(it: &mut Interpreter, fix_id: &str, a: &Args, at: usize) -> Result<(), DeckError> {
    let id = a.word(at);
    pressure_compute(it, id).map_err(|e| e.at_word(at))?;
    if let Some(n) = barostat(it, fix_id) {
        n.measures.press_id = Some(id.to_string());
    }
    Ok(())
}

/// `FixNH::init`'s look-up of the computes by ID at each run's setup (after `compute_modify`, so their current
/// dof settings count): the barostats read the temperature and the pressure they name from then on.
pub fn resolve_measures(it: &mut Interpreter) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let mut resolved = Vec::new();
    for (k, f) in sys.fixes.iter().enumerate() {
        let FixKind::NphSphere(n) = &f.kind else { continue };
        let m = &n.measures;
        if m.temp_id.is_none() && m.press_id.is_none() {
            continue;
        }
        let mut measures = Measures::own(&f.id, sys.domain.dimension);
        if let Some(t) = &m.temp_id {
            // A pressure compute's own init (the fix's, or a user's) looks its temperature up first.
            let missing = if m.press_id.as_deref() == Some("thermo_press") { "Temperature ID for fix nvt/npt does not exist" } else { "Could not find compute pressure temperature ID" };
            measures.temperature = temperature_compute(it, t).map_err(|_| DeckError::illegal(missing))?;
        }
        if let Some(p) = &m.press_id {
            let (press, temp) = pressure_compute(it, p).map_err(|_| DeckError::illegal("Pressure ID for fix npt/nph does not exist"))?;
            // The pressure invokes its own temperature only when it was not yet invoked at this step: LAMMPS's
            // result then hangs on which other compute or output invoked it when, which sablier does not track.
            let own = measures.temperature.id.clone();
            if press.ke && temp.as_deref() != Some(own.as_str()) {
                return Err(DeckError::unsupported(format!(
                    "fix nph/sphere {} with a pressure compute whose temperature ({}) is not the barostat's ({}): give both with fix_modify {} temp {} press {}",
                    f.id,
                    temp.as_deref().unwrap_or("NULL"),
                    own,
                    f.id,
                    temp.as_deref().unwrap_or("ID"),
                    p
                )));
            }
            measures.pressure = press;
        }
        measures.temp_id = m.temp_id.clone();
        measures.press_id = m.press_id.clone();
        resolved.push((k, measures));
    }
    let sys = it.sys.as_mut().ok_or_else(|| DeckError::runtime("no box"))?;
    for (k, measures) in resolved {
        if let FixKind::NphSphere(n) = &mut sys.fixes[k].kind {
            n.measures = measures;
        }
    }
    Ok(())
}

fn barostat<'a>(it: &'a mut Interpreter, fix_id: &str) -> Option<&'a mut NphSphere> {
    it.sys.as_mut()?.fixes.iter_mut().find(|f| f.id == fix_id).and_then(|f| match &mut f.kind {
        FixKind::NphSphere(n) => Some(&mut **n),
        _ => None,
    })
}

/// The temperature compute `id` as the barostat will read it: a user's temp or temp/sphere, or thermo's own
/// `thermo_temp` (compute temp on all with its compute_modify settings). A velocity bias is sablier's refusal:
/// FixNH would take it off and put it back around its half-kicks (`remove_bias`), which sablier's do not.
fn temperature_compute(it: &Interpreter, id: &str) -> Result<Compute, DeckError> {
    let sys = it.sys.as_ref().ok_or_else(|| DeckError::illegal("Could not find fix_modify temperature ID"))?;
    if id == "thermo_temp" {
        let d = &sys.temp_dof;
        let temp = Temp { style: TempStyle::Plain, extra_dof: d.extra, dynamic: d.dynamic, counted: None };
        return Ok(Compute { id: id.to_string(), group: "all".into(), groupbit: 1, kind: ComputeKind::Temp(temp) });
    }
    let thermo = matches!(id, "thermo_press" | "thermo_pe");
    let c = it.computes.iter().find(|c| c.id == id);
    let Some(c) = c else {
        return Err(if thermo { DeckError::illegal("Fix_modify temperature ID does not compute temperature") } else { DeckError::illegal("Could not find fix_modify temperature ID") });
    };
    let Some(t) = c.temperature() else { return Err(DeckError::illegal("Fix_modify temperature ID does not compute temperature")) };
    if matches!(t.style, TempStyle::Region(_) | TempStyle::Sphere { bias: Some(_), .. }) {
        return Err(DeckError::unsupported(format!("fix_modify temp {id} of fix nph/sphere: a temperature with a velocity bias (temp/region, temp/sphere bias)")));
    }
    Ok(c.clone())
}

/// The pressure compute `id` (a user's, or `thermo_press` on `thermo_temp`) and the ID of its temperature.
fn pressure_compute(it: &Interpreter, id: &str) -> Result<(Pressure, Option<String>), DeckError> {
    if id == "thermo_press" {
        return Ok((Pressure::THERMO, Some("thermo_temp".into())));
    }
    match it.computes.iter().find(|c| c.id == id) {
        Some(c) => match &c.kind {
            ComputeKind::Pressure(p) => Ok((p.clone(), p.temp.clone())),
            _ => Err(DeckError::illegal("Fix_modify pressure ID does not compute pressure")),
        },
        None if matches!(id, "thermo_temp" | "thermo_pe") => Err(DeckError::illegal("Fix_modify pressure ID does not compute pressure")),
        None => Err(DeckError::illegal("Could not find fix_modify pressure ID")),
    }
}
