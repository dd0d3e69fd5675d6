//! `fix` and `unfix` (`src/modify.cpp`): the fix style table, group lookup, replacement of a
//! fix with the same ID in place, and each style's arguments.

use crate::engine::fixes::{Fix, FixKind, Gravity, MoveLinear, MoveRotate, MoveVariable, MoveWiggle, NveSphere, Viscous, WallGranRegion, WallModel};
use crate::engine::contact::law::ClassicCoeffs;
use crate::engine::Vec3;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::{FixPrint, Interpreter};

/// Fix styles sablier implements (for "Unrecognized fix style" help).
pub const FIX_STYLES: &[&str] = &["ave/atom", "ave/chunk", "ave/histo", "ave/histo/weight", "ave/time", "aveforce", "balance", "deform", "enforce2d", "freeze", "gravity", "halt", "move", "nph/sphere", "nve/limit", "nve/sphere", "pour", "print", "setforce", "store/state", "viscous", "wall/gran", "wall/gran/region"];

pub fn fix(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(4)?;
    if it.sys.is_none() {
        // `Modify::add_fix` lets these styles come before the box (pour/in.pour.2d.molecule's property/atom).
        const BEFORE_BOX: &[&str] = &["GPU", "OMP", "INTEL", "property/atom", "cmap", "cmap3", "rx", "deprecated", "STORE/KIM"];
        if BEFORE_BOX.contains(&a.word(3)) {
            return Err(DeckError::unsupported(format!("fix style {}", a.word(3))).at_word(3));
        }
        return Err(DeckError::illegal("Fix command before simulation box is defined").at_word(0));
    }
    let id = a.word(1).to_string();
    let group = a.word(2).to_string();
    let style = a.word(3);
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    let Some(groupbit) = sys.group_bit(&group) else {
        let help = crate::interpreter::error::did_you_mean(&group, sys.groups.iter().map(|s| s.as_str())).unwrap_or_else(|| format!("defined groups: {}", sys.groups.join(", ")));
        return Err(DeckError::illegal("Could not find fix group ID").at_word(2).with_help(help));
    };
    if style == "box/relax" {
        return Err(DeckError::unsupported("fix style box/relax (it acts only within minimize, and sablier has no energy minimization)").at_word(3).with_help("fix nph/sphere drives the box towards a target pressure by dynamics instead"));
    }
    if !FIX_STYLES.contains(&style) {
        let mut e = DeckError::illegal(format!("Unrecognized fix style '{}'", style)).at_word(3);
        if let Some(h) = crate::interpreter::error::did_you_mean(style, FIX_STYLES.iter().copied()) {
            e = e.with_help(h);
        } else {
            e = e.with_help(format!("sablier implements fix {}", FIX_STYLES.join(", ")));
        }
        return Err(e);
    }
    // A fix re-using an ID must keep its style; it then replaces the old one in place.
    let existing_engine = sys.fixes.iter().position(|f| f.id == id);
    let existing_print = it.prints.iter().position(|p| p.id == id);
    if let Some(k) = existing_engine {
        if sys.fixes[k].kind.style() != style && !(style == "move" && sys.fixes[k].kind.style() == "move") {
            return Err(DeckError::illegal("Replacing a fix, but new style != old style").at_word(3));
        }
    }
    if existing_print.is_some() && style != "print" {
        return Err(DeckError::illegal("Replacing a fix, but new style != old style").at_word(3));
    }
    let existing_output = it.output_fixes.iter().position(|f| f.id == id);
    if existing_output.is_some_and(|k| it.output_fixes[k].style() != style) {
        return Err(DeckError::illegal("Replacing a fix, but new style != old style").at_word(3));
    }
    let existing_chunk = it.ave_chunks.iter().position(|f| f.id == id);
    if existing_chunk.is_some() != (style == "ave/chunk") && (existing_chunk.is_some() || existing_engine.is_some() || existing_print.is_some() || existing_output.is_some()) {
        return Err(DeckError::illegal("Replacing a fix, but new style != old style").at_word(3));
    }
    if style == "ave/chunk" {
        let f = super::chunk::ave_chunk(it, a, id.clone(), group, groupbit)?;
        match existing_chunk {
            Some(k) => it.ave_chunks[k] = f,
            None => it.ave_chunks.push(f),
        }
        it.fix_counter += 1;
        it.fix_order.retain(|x| x != &id);
        it.fix_order.push(id);
        return Ok(());
    }
    let existing_output = it.output_fixes.iter().position(|f| f.id == id);
    if existing_output.is_some_and(|k| it.output_fixes[k].style() != style) {
        return Err(DeckError::illegal("Replacing a fix, but new style != old style").at_word(3));
    }
    if matches!(style, "ave/time" | "halt" | "ave/atom" | "store/state" | "ave/histo" | "ave/histo/weight") {
        let f = match style {
            "halt" => crate::interpreter::output_fixes::parse_halt(it, a, &id)?,
            "ave/atom" => crate::interpreter::peratom_fixes::parse_ave_atom(it, a, &id)?,
            "ave/histo" => crate::interpreter::ave_histo::parse(it, a, &id, false)?,
            "ave/histo/weight" => crate::interpreter::ave_histo::parse(it, a, &id, true)?,
            "store/state" => crate::interpreter::peratom_fixes::parse_store_state(it, a, &id)?,
            _ => crate::interpreter::output_fixes::parse_ave_time(it, a, &id)?,
        };
        match existing_output {
            Some(k) => it.output_fixes[k] = f,
            None => it.output_fixes.push(f),
        }
        it.fix_order.retain(|x| x != &id);
        it.fix_order.push(id);
        return Ok(());
    }
    if style == "print" {
        let p = parse_print(it, a, id)?;
        match existing_print {
            Some(k) => it.prints[k] = p,
            None => it.prints.push(p),
        }
        return Ok(());
    }
    let kind = match style {
        "nve/sphere" => {
            if a.len() > 4 {
                return Err(DeckError::unsupported(format!("fix nve/sphere keyword {}", a.word(4))).at_word(4));
            }
            FixKind::NveSphere(NveSphere::default())
        }
        "enforce2d" => {
            if a.len() != 4 {
                return Err(DeckError::illegal("Illegal fix enforce2d command").at_word(a.len().min(4)));
            }
            FixKind::Enforce2d
        }
        "gravity" => {
            a.require(5)?;
            // `disable` (after the direction): the fix keeps its magnitude for fix pour but adds no force.
            let disable = a.word(a.len() - 1) == "disable";
            let len = if disable { a.len() - 1 } else { a.len() };
            // A `v_name` magnitude is evaluated before each post_force (`FixGravity::post_force`); its value
            // replaces this placeholder at the run's setup.
            let g = if a.word(4).starts_with("v_") { 0.0 } else { a.num(4)? };
            if (6..len).any(|k| a.word(k).starts_with("v_")) {
                return Err(DeckError::unsupported("fix gravity with variable direction or angles").at_word((6..len).find(|&k| a.word(k).starts_with("v_")).unwrap_or(6)));
            }
            let kind = match a.word(5) {
                "vector" => {
                    if len != 9 {
                        return Err(DeckError::illegal("Illegal fix gravity command").at_word(len.min(9) - 1));
                    }
                    let d = Vec3::new(a.num(6)?, a.num(7)?, a.num(8)?);
                    if d.norm() == 0.0 {
                        return Err(DeckError::illegal("Illegal fix gravity command").at_word(6).with_help("the direction vector is zero"));
                    }
                    if it.dimension == 2 {
                        FixKind::Gravity(Gravity::in_plane(g, d))
                    } else {
                        FixKind::Gravity(Gravity::new(g, d))
                    }
                }
                "chute" => {
                    if len != 7 {
                        return Err(DeckError::illegal("Illegal fix gravity command").at_word(len.min(7) - 1));
                    }
                    FixKind::Gravity(Gravity::chute(g, a.num(6)?, it.dimension))
                }
                "spherical" => {
                    if len != 8 {
                        return Err(DeckError::illegal("Illegal fix gravity command").at_word(len.min(8) - 1));
                    }
                    FixKind::Gravity(Gravity::spherical(g, a.num(6)?, a.num(7)?, it.dimension))
                }
                _ => return Err(DeckError::illegal("Illegal fix gravity command").at_word(5)),
            };
            match kind {
                FixKind::Gravity(mut g) => {
                    g.disabled = disable;
                    FixKind::Gravity(g)
                }
                k => k,
            }
        }
        "move" => parse_move(it, a, &id, groupbit)?,
        "wall/gran/region" => parse_wall(it, a)?,
        "wall/gran" => parse_wall_gran(it, a)?,
        "viscous" => parse_viscous(it, a)?,
        "pour" => super::pour::parse_pour(it, a)?,
        "deform" => super::deform::parse_deform(it, a)?,
        "setforce" | "aveforce" => super::deform::parse_setforce(it, a, style == "aveforce")?,
        "nve/limit" => super::deform::parse_nve_limit(a)?,
        "nph/sphere" => super::nph::parse_nph_sphere(it, a)?,
        "freeze" => {
            if a.len() != 4 {
                return Err(DeckError::illegal("Illegal fix freeze command").at_word(4));
            }
            FixKind::Freeze(crate::engine::fixes::Freeze)
        }
        "balance" => super::balance::parse_fix_balance(a)?,
        _ => return Err(a.illegal(3)),
    };
    // The equal-style variables the fix evaluates at each use (by slot), looked up when a run starts.
    let vars = match style {
        "deform" => super::deform::deform_variables(a),
        "setforce" | "aveforce" => super::deform::force_variables(a),
        "gravity" => a.word(4).strip_prefix("v_").map(|n| vec![(0, n.to_string())]).unwrap_or_default(),
        _ => Vec::new(),
    };
    if vars.is_empty() {
        it.fix_vars.remove(&id);
    } else {
        it.fix_vars.insert(id.clone(), vars);
    }
    let order = it.fix_counter;
    it.fix_counter += 1;
    let mut f = Fix { id: id.clone(), group, groupbit, kind };
    crate::interpreter::restart::restore_fix(it, &mut f);
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    match existing_engine {
        Some(k) => sys.fixes[k] = f,
        None => sys.fixes.push(f),
    }
    it.fix_order.retain(|x| x != &id);
    it.fix_order.push(id);
    let _ = order;
    Ok(())
}

/// The motions `fix move` parses, one row each (`sablier list` prints them).
pub const FIX_MOVE_STYLES: &[&str] = &["linear", "rotate", "trans/rot", "variable", "wiggle"];

/// `fix ID group move linear|wiggle|rotate|trans/rot|variable ...` with LAMMPS's argument counts and checks
/// (`FixMove::FixMove`). Words here count from `fix` = 0, so LAMMPS's `arg[k]` is word k + 1. Distances are in
/// lattice units unless `units box` (LAMMPS's default `scaleflag` = 1): velocities and amplitudes of linear and
/// wiggle and the axis point of rotate are scaled by the lattice spacings, a variable's values never.
fn parse_move(it: &mut Interpreter, a: &Args, id: &str, groupbit: u32) -> Result<FixKind, DeckError> {
    let illegal = |i: usize| DeckError::illegal("Illegal fix move command").at_word(i.min(a.len().saturating_sub(1)));
    a.require(5)?;
    // A number or NULL for each of three components (`utils::numeric` on anything but NULL).
    let triple = |first: usize| -> Result<[Option<f64>; 3], DeckError> {
        let mut out = [None; 3];
        for (k, o) in out.iter_mut().enumerate() {
            if a.word(first + k) != "NULL" {
                *o = Some(a.num(first + k)?);
            }
        }
        Ok(out)
    };
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    let step = sys.step;
    let two_d = sys.domain.dimension == 2;
    let lattice = it.lattice.spacing;
    let kind = match a.word(4) {
        "linear" => {
            if a.len() < 8 {
                return Err(illegal(a.len()).with_help("fix move linear needs Vx Vy Vz (each a number or NULL)"));
            }
            let mut v = triple(5)?;
            if two_d && v[2].is_some_and(|z| z != 0.0) {
                return Err(DeckError::illegal("Fix move cannot set linear z motion for 2d problem").at_word(7));
            }
            if move_units(a, 8)? {
                scale_given(&mut v, lattice);
            }
            FixKind::MoveLinear(MoveLinear::new(v, &sys.atoms, &sys.domain, groupbit, step))
        }
        "wiggle" => {
            if a.len() < 9 {
                return Err(illegal(a.len()).with_help("fix move wiggle needs Ax Ay Az period (amplitudes a number or NULL)"));
            }
            let mut amp = triple(5)?;
            let period = a.num(8)?;
            if period <= 0.0 {
                return Err(illegal(8).with_help("the period must be positive"));
            }
            if two_d && amp[2].is_some_and(|z| z != 0.0) {
                return Err(DeckError::illegal("Fix move cannot set wiggle z motion for 2d problem").at_word(7));
            }
            if move_units(a, 9)? {
                scale_given(&mut amp, lattice);
            }
            FixKind::MoveWiggle(MoveWiggle::new(amp, period, &sys.atoms, &sys.domain, groupbit, step))
        }
        "variable" => {
            if a.len() < 11 {
                return Err(illegal(a.len()));
            }
            let mut names: [Option<String>; 6] = Default::default();
            for (k, name) in names.iter_mut().enumerate() {
                let w = a.word(5 + k);
                if w == "NULL" {
                    continue;
                }
                let Some(n) = w.strip_prefix("v_") else {
                    return Err(illegal(5 + k).with_help("each of the six arguments is NULL or v_name"));
                };
                *name = Some(n.to_string());
            }
            if two_d && (names[2].is_some() || names[5].is_some()) {
                return Err(DeckError::illegal("Fix move cannot define z or vz variable for 2d problem").at_word(if names[2].is_some() { 7 } else { 10 }));
            }
            move_units(a, 11)?;
            let given = [0, 1, 2, 3, 4, 5].map(|k| names[k].is_some());
            let m = MoveVariable::new(given, &sys.atoms, &sys.domain, groupbit, step);
            it.move_vars.insert(id.to_string(), names);
            return Ok(FixKind::MoveVariable(m));
        }
        "rotate" | "trans/rot" => {
            // trans/rot puts the axis point's velocity before rotate's seven numbers.
            let moving = a.word(4) == "trans/rot";
            let first = if moving { 8 } else { 5 };
            if a.len() < first + 7 {
                let help = if moving { "fix move trans/rot needs Vx Vy Vz Px Py Pz Rx Ry Rz period" } else { "fix move rotate needs Px Py Pz Rx Ry Rz period" };
                return Err(illegal(a.len()).with_help(help));
            }
            let three = |i: usize| -> Result<[f64; 3], DeckError> { Ok([a.num(i)?, a.num(i + 1)?, a.num(i + 2)?]) };
            let mut translate = if moving { Some(three(5)?) } else { None };
            let mut point = three(first)?;
            let axis = three(first + 3)?;
            let period = a.num(first + 6)?;
            if period <= 0.0 {
                return Err(illegal(first + 6).with_help("the period must be positive"));
            }
            if two_d && (axis[0] != 0.0 || axis[1] != 0.0) {
                return Err(DeckError::illegal("Fix move cannot rotate around non z-axis for 2d problem").at_word(first + 3));
            }
            if two_d && translate.is_some_and(|v| v[2] != 0.0) {
                return Err(DeckError::illegal("Fix move cannot set linear z motion for 2d problem").at_word(7));
            }
            if move_units(a, first + 7)? {
                for k in 0..3 {
                    point[k] *= lattice[k];
                }
                if let Some(v) = translate.as_mut() {
                    for k in 0..3 {
                        v[k] *= lattice[k];
                    }
                }
            }
            if axis == [0.0; 3] {
                return Err(DeckError::illegal("Zero length rotation vector with fix move").at_word(first + 3));
            }
            if moving {
                it.warn_at(4, "fix move trans/rot is a style of LAMMPS versions after 29Sep2021: that lmp refuses this deck. sablier moves the axis point at V and adds V to the rotation's velocity, as the later LAMMPS documents it");
            }
            let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
            FixKind::MoveRotate(MoveRotate::new(point, axis, period, translate, &sys.atoms, &sys.domain, groupbit, step))
        }
        _ => return Err(illegal(4).with_help("the styles are linear, wiggle, rotate, variable (and trans/rot of later LAMMPS versions)")),
    };
    // A replaced `fix move variable` must not keep evaluating its old variables.
    it.move_vars.remove(id);
    Ok(kind)
}

/// The optional `units box|lattice` of fix move, from word `i` on: true when the distances are in lattice
/// units (the default; with LAMMPS's default lattice `none 1.0` that is a factor 1).
fn move_units(a: &Args, mut i: usize) -> Result<bool, DeckError> {
    let mut lattice = true;
    while i < a.len() {
        if a.word(i) == "units" && a.has(i + 1) {
            lattice = match a.word(i + 1) {
                "box" => false,
                "lattice" => true,
                _ => return Err(DeckError::illegal("Illegal fix move command").at_word(i + 1).with_help("units is box or lattice")),
            };
            i += 2;
        } else {
            return Err(DeckError::illegal("Illegal fix move command")
                .at_word(i)
                .with_help("only `units box|lattice` may follow the motion arguments; a lost `#` often turns a comment into arguments here"));
        }
    }
    Ok(lattice)
}

/// Multiplies each given component by its lattice spacing (`FixMove::FixMove`'s scaling; NULL stays free).
fn scale_given(v: &mut [Option<f64>; 3], lattice: [f64; 3]) {
    for (c, s) in v.iter_mut().zip(lattice) {
        if let Some(x) = c.as_mut() {
            *x *= s;
        }
    }
}

/// The contact models `fix wall/gran` and `fix wall/gran/region` parse, one row each (`sablier list` prints them):
/// the classic laws, and `granular` followed by `pair_coeff`'s sub-models (the same parser, `parse_wall_model`).
pub const WALL_GRAN_MODELS: &[&str] = &["granular", "hooke", "hooke/history", "hertz/history"];
/// The wall styles of `fix wall/gran` (`region` is `fix wall/gran/region`'s).
pub const WALL_GRAN_STYLES: &[&str] = &["xplane", "yplane", "zplane", "zcylinder"];

/// The interaction style and coefficients of `fix wall/gran[/region]` (`FixWallGran::FixWallGran`): returns the
/// law, its coefficients and the index of the first word after them.
fn parse_wall_law(a: &Args) -> Result<(WallModel, ClassicCoeffs, usize), DeckError> {
    a.require(5)?;
    let model = match WallModel::from_name(a.word(4)) {
        Some(m) => m,
        None if a.word(4) == "granular" => return Err(DeckError::unsupported(format!("fix {} granular (sub-model walls)", a.word(3))).at_word(4).with_help("the classic hooke, hooke/history and hertz/history wall laws are supported")),
        None => return Err(DeckError::illegal("Invalid fix wall/gran interaction style").at_word(4)),
    };
    if a.len() < 11 {
        return Err(DeckError::illegal("Illegal fix wall/gran command").at_word(a.len() - 1));
    }
    let mut c = super::pair::classic_coeffs(a, 5, "Illegal fix wall/gran command")?;
    let mut i = 11;
    if a.word(i) == "limit_damping" {
        c.limit_damping = true;
        i += 1;
    }
    Ok((model, c, i))
}

fn parse_wall(it: &mut Interpreter, a: &Args) -> Result<FixKind, DeckError> {
    use crate::engine::fixes::wall_contact::WallLaw;
    let (law, mut i) = if a.word(4) == "granular" {
        let (m, end) = super::pair::parse_wall_model(a, 5)?;
        advise_dmt_wall(it, a, &m);
        (WallLaw::Granular(m), end)
    } else {
        let (model, c, i) = parse_wall_law(a)?;
        if !c.dampflag {
            it.plan.notes.push(format!("fix {}: dampflag 0 sets gamma_t = 0 (the tangential spring remains)", a.word(1)));
        }
        (WallLaw::Classic(model, c), i)
    };
    if a.word(i) != "region" || !a.has(i + 1) {
        return Err(DeckError::unsupported(format!("fix wall/gran/region wall style {}", a.word(i))).at_word(i.min(a.len() - 1)));
    }
    let rid = a.word(i + 1);
    let Some(region) = it.regions.iter().find(|r| r.id == rid).cloned() else {
        return Err(DeckError::illegal("Region ID for fix wall/gran/region does not exist").at_word(i + 1));
    };
    if !region.has_surface() {
        return Err(DeckError::unsupported(format!("fix wall/gran/region on the side-out union {}", rid))
            .at_word(i + 1)
            .with_help("LAMMPS 29Sep2021 overwrites the contact distance of a union seen from outside with a flag (region_union.cpp), so such a wall does not push as written; use an intersect of side-out regions"));
    }
    if region.tmax() > crate::engine::fixes::wall_gran_region::TMAX_MAX {
        return Err(DeckError::unsupported(format!("fix wall/gran/region on region {}, whose {} possible contacts per particle exceed sablier's {}", rid, region.tmax(), crate::engine::fixes::wall_gran_region::TMAX_MAX)).at_word(i + 1));
    }
    if region.moves_without_velocity() {
        it.advise_at(i + 1, format!("region {} is {} of moving regions: LAMMPS moves its parts but gives its surface no velocity, so the wall pushes grains as a still surface would at each position (no drag from the motion); sablier does the same", rid, if region.style() == "union" { "a union" } else { "an intersection" }));
    }
    if let Some(r) = region.motion.as_ref().and_then(|m| m.rotation.as_ref()) {
        let len = r.axis.norm();
        if (len - 1.0).abs() > 1e-12 {
            it.advise_at(i + 1, format!("region {} rotates about an axis of length {}: LAMMPS rotates it by the angle but takes the wall's angular velocity as the angle's rate times the axis as given, so the surface velocity is {} times the rotation's; sablier does the same (give a unit axis to avoid it)", rid, crate::formats::cfmt::g(len, 6), crate::formats::cfmt::g(len, 6)));
        }
    }
    i += 2;
    if i < a.len() {
        return match a.word(i) {
            "contacts" => Err(DeckError::unsupported("fix wall/gran/region contacts (its per-atom contact array)").at_word(i)),
            w => Err(DeckError::illegal("Illegal fix wall/gran command").at_word(i).with_help(format!("`{}` is not a keyword of fix wall/gran/region", w))),
        };
    }
    let n = it.sys.as_ref().map(|s| s.atoms.len()).unwrap_or(0);
    Ok(FixKind::WallGranRegion(WallGranRegion::new(law, region, n)))
}

/// A DMT wall's friction limit is undefined in LAMMPS 29Sep2021: `FixWallGran::granular` computes DMT's pull-off
/// force from a local `coh` that only its JKR branch assigns, so lmp reads whatever its stack held (measured: the
/// friction cap fits neither 0 nor the cohesion). sablier takes the cohesion given, and says so.
fn advise_dmt_wall(it: &mut Interpreter, a: &Args, m: &crate::engine::contact::ContactModel) {
    if m.normal == crate::engine::contact::Normal::Dmt {
        it.advise_at(4, format!("fix {} {} granular dmt: LAMMPS 29Sep2021 computes the wall's critical friction force from an uninitialised cohesion (undefined behaviour, lmp's friction varies); sablier uses the cohesion given, Fncrit = |Fne + 8 pi coh R|", a.word(1), a.word(3)));
    }
}

/// `fix wall/gran` with a plane or z-cylinder wall, its `wiggle` and `shear` keywords and LAMMPS's checks.
fn parse_wall_gran(it: &mut Interpreter, a: &Args) -> Result<FixKind, DeckError> {
    use crate::engine::fixes::wall_gran::{WallMotion, WallShape, BIG};
    use crate::engine::fixes::wall_gran::WallLaw;
    let (law, mut i) = if a.word(4) == "granular" {
        let (m, end) = super::pair::parse_wall_model(a, 5)?;
        advise_dmt_wall(it, a, &m);
        (WallLaw::Granular(m), end)
    } else {
        let (model, c, i) = parse_wall_law(a)?;
        (WallLaw::Classic(model, c), i)
    };
    let illegal = |k: usize| DeckError::illegal("Illegal fix wall/gran command").at_word(k.min(a.len() - 1));
    let bound = |k: usize, null: f64| -> Result<f64, DeckError> { if a.word(k) == "NULL" { Ok(null) } else { a.num(k) } };
    let shape = match a.word(i) {
        w @ ("xplane" | "yplane" | "zplane") => {
            if !a.has(i + 2) {
                return Err(illegal(i));
            }
            let axis = match w {
                "xplane" => 0,
                "yplane" => 1,
                _ => 2,
            };
            let s = WallShape::Plane { axis, lo: bound(i + 1, -BIG)?, hi: bound(i + 2, BIG)? };
            i += 3;
            s
        }
        "zcylinder" => {
            if !a.has(i + 1) {
                return Err(illegal(i));
            }
            let s = WallShape::ZCylinder { radius: a.num(i + 1)? };
            i += 2;
            s
        }
        "region" => return Err(DeckError::illegal("Illegal fix wall/gran command").at_word(i).with_help("a region wall is `fix ... wall/gran/region`")),
        _ => return Err(illegal(i)),
    };
    let wall_at = i.saturating_sub(1);
    let axis_of = |k: usize| match a.word(k) {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(illegal(k)),
    };
    let mut motion = WallMotion::Still;
    let (mut wiggle, mut shear) = (false, false);
    while i < a.len() {
        match a.word(i) {
            "wiggle" => {
                if !a.has(i + 3) {
                    return Err(illegal(i));
                }
                let axis = axis_of(i + 1)?;
                let (amplitude, period) = (a.num(i + 2)?, a.num(i + 3)?);
                motion = WallMotion::Wiggle { axis, amplitude, omega: 2.0 * std::f64::consts::PI / period };
                wiggle = true;
                i += 4;
            }
            "shear" => {
                if !a.has(i + 2) {
                    return Err(illegal(i));
                }
                motion = WallMotion::Shear { axis: axis_of(i + 1)?, vshear: a.num(i + 2)? };
                shear = true;
                i += 3;
            }
            "contacts" => return Err(DeckError::unsupported("fix wall/gran contacts (its per-atom contact array)").at_word(i)),
            _ => return Err(illegal(i)),
        }
    }
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    let periodic = |k: usize| sys.domain.periodic(k);
    let in_periodic = match shape {
        WallShape::Plane { axis, .. } => periodic(axis),
        WallShape::ZCylinder { .. } => periodic(0) || periodic(1),
    };
    if in_periodic {
        return Err(DeckError::illegal("Cannot use wall in periodic dimension").at_word(wall_at));
    }
    if wiggle && shear {
        return Err(DeckError::illegal("Cannot wiggle and shear fix wall/gran").at_word(0));
    }
    if let (WallMotion::Wiggle { axis, .. }, WallShape::ZCylinder { .. }) = (motion, shape) {
        if axis != 2 {
            return Err(DeckError::illegal("Invalid wiggle direction for fix wall/gran").at_word(0));
        }
    }
    if let (WallMotion::Shear { axis, .. }, WallShape::Plane { axis: wa, .. }) = (motion, shape) {
        if axis == wa {
            return Err(DeckError::illegal("Invalid shear direction for fix wall/gran").at_word(0));
        }
    }
    let n = sys.atoms.len();
    Ok(FixKind::WallGran(crate::engine::fixes::WallGran::new(law, shape, motion, sys.step, n)))
}

fn parse_print(it: &mut Interpreter, a: &Args, id: String) -> Result<FixPrint, DeckError> {
    a.require(6)?;
    let every_word = a.word(4);
    if every_word.starts_with("v_") {
        return Err(DeckError::unsupported("fix print with a variable interval").at_word(4));
    }
    let every = a.int(4)?;
    if every <= 0 {
        return Err(DeckError::illegal("Illegal fix print command").at_word(4));
    }
    let text = a.word(5).to_string();
    let mut file = None;
    let mut append = false;
    let mut screen = true;
    let mut title: Option<String> = None;
    let mut i = 6;
    while i < a.len() {
        match a.word(i) {
            "file" | "append" if a.has(i + 1) => {
                append = a.word(i) == "append";
                file = Some(std::path::PathBuf::from(a.word(i + 1)));
                i += 2;
            }
            "screen" if a.has(i + 1) => {
                screen = a.yes_no(i + 1)?;
                i += 2;
            }
            "title" if a.has(i + 1) => {
                title = Some(a.word(i + 1).to_string());
                i += 2;
            }
            _ => return Err(DeckError::illegal("Illegal fix print command").at_word(i)),
        }
    }
    if let Some(f) = &file {
        if !it.check_only() {
            use std::io::Write;
            // The header is written at creation, even in append mode (every time the fix is defined).
            let mut fh = crate::outputs::open_text(f, append)
                .map_err(|e| DeckError::illegal(format!("Cannot open fix print file {}: {}", f.display(), crate::interpreter::error::io_reason(&e))).at_word(7.min(a.len() - 1)))?;
            let head = title.unwrap_or_else(|| format!("# Fix print output for fix {}", id));
            writeln!(fh, "{}", head).map_err(|e| DeckError::runtime(e.to_string()))?;
        }
    }
    let order = it.fix_counter;
    it.fix_counter += 1;
    it.fix_order.retain(|x| x != &id);
    it.fix_order.push(id.clone());
    Ok(FixPrint { id, every, text, file, screen, order })
}

pub fn unfix(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    let id = a.word(1);
    let mut found = false;
    if let Some(s) = &mut it.sys {
        let before = s.fixes.len();
        s.fixes.retain(|f| f.id != id);
        found |= s.fixes.len() != before;
    }
    let before = it.prints.len();
    it.prints.retain(|p| p.id != id);
    found |= it.prints.len() != before;
    if let Some(k) = it.ave_chunks.iter().position(|f| f.id == id) {
        // The chunk compute's lock goes with the fix that held it (`~FixAveChunk`).
        let chunk = it.ave_chunks.remove(k).spec.chunk;
        if let Some(crate::engine::compute::ComputeKind::ChunkAtom(ch)) = it.computes.iter().find(|c| c.id == chunk).map(|c| &c.kind) {
            ch.unlock(id);
        }
        found = true;
    }
    let before = it.output_fixes.len();
    it.output_fixes.retain(|f| f.id != id);
    found |= it.output_fixes.len() != before;
    it.move_vars.remove(id);
    it.fix_vars.remove(id);
    it.fix_order.retain(|x| x != id);
    if !found {
        return Err(DeckError::illegal("Could not find fix ID to delete").at_word(1));
    }
    Ok(())
}

/// `fix ID group viscous gamma [scale type s ...]` (`FixViscous::FixViscous`).
fn parse_viscous(it: &Interpreter, a: &Args) -> Result<FixKind, DeckError> {
    a.require(5)?;
    let gamma = a.num(4)?;
    let ntypes = it.sys.as_ref().map(|s| s.ntypes).unwrap_or(1);
    let mut per_type = vec![gamma; ntypes + 1];
    let mut i = 5;
    while i < a.len() {
        match a.word(i) {
            "scale" => {
                a.require(i + 3)?;
                let t = a.int(i + 1)?;
                if t < 1 || t as usize > ntypes {
                    return Err(DeckError::illegal("Illegal fix viscous command").at_word(i + 1).with_help(format!("atom types are 1..{}", ntypes)));
                }
                per_type[t as usize] = gamma * a.num(i + 2)?;
                i += 3;
            }
            _ => return Err(a.illegal(i)),
        }
    }
    Ok(FixKind::Viscous(Viscous { gamma: per_type }))
}
