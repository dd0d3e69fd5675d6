//! The arguments of `fix deform` (`FixDeform::FixDeform`, `FixDeform::options`), `fix setforce` / `fix aveforce`
//! and `fix nve/limit`, and the `change_box` command (`src/change_box.cpp`), with LAMMPS's checks and words.
//! Words count from `fix` (or `change_box`) = 0, so LAMMPS's `arg[k]` of a fix is word k + 1.

use crate::engine::domain::Side;
use crate::engine::fixes::deform::{Deform, DimStyle, Remap, TiltStyle};
use crate::engine::fixes::setforce::Component;
use crate::engine::fixes::{FixKind, NveLimit, SetForce};
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

/// `fix ID group deform N x|y|z style args ... [remap x|v|none] [flip yes|no] [units box|lattice]`.
pub fn parse_deform(it: &Interpreter, a: &Args) -> Result<FixKind, DeckError> {
    let illegal = |i: usize| DeckError::illegal("Illegal fix deform command").at_word(i.min(a.len().saturating_sub(1)));
    if a.len() < 5 {
        return Err(illegal(a.len()));
    }
    let nevery = a.int(4)?;
    if nevery <= 0 {
        return Err(illegal(4));
    }
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    let mut styles = [DimStyle::None; 3];
    let mut tilts = [TiltStyle::None; 3];
    let mut i = 5;
    while i < a.len() {
        let k = match a.word(i) {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            w @ ("xy" | "xz" | "yz") => {
                if !sys.domain.triclinic {
                    return Err(DeckError::illegal("Fix deform tilt factors require triclinic box").at_word(i));
                }
                // LAMMPS's set index 3..5 is yz, xz, xy.
                let t = match w {
                    "yz" => 0,
                    "xz" => 1,
                    _ => 2,
                };
                if !a.has(i + 1) {
                    return Err(illegal(i));
                }
                let need = |n: usize| if a.has(i + n - 1) { Ok(()) } else { Err(illegal(a.len())) };
                need(3)?;
                let (style, used) = match a.word(i + 1) {
                    "final" => (TiltStyle::Final(a.num(i + 2)?), 3),
                    "delta" => (TiltStyle::Delta(a.num(i + 2)?), 3),
                    "vel" => (TiltStyle::Vel(a.num(i + 2)?), 3),
                    "erate" => (TiltStyle::Erate(a.num(i + 2)?), 3),
                    "trate" => (TiltStyle::Trate(a.num(i + 2)?), 3),
                    "wiggle" => {
                        need(4)?;
                        let (amplitude, period) = (a.num(i + 2)?, a.num(i + 3)?);
                        if period <= 0.0 {
                            return Err(illegal(i + 3).with_help("the period must be positive"));
                        }
                        (TiltStyle::Wiggle { amplitude, period }, 4)
                    }
                    "variable" => {
                        need(4)?;
                        for w in [i + 2, i + 3] {
                            if !a.word(w).starts_with("v_") {
                                return Err(illegal(w).with_help("fix deform variable takes v_tilt v_rate"));
                            }
                        }
                        (TiltStyle::Variable, 4)
                    }
                    _ => return Err(illegal(i + 1)),
                };
                tilts[t] = style;
                i += used;
                continue;
            }
            _ => break,
        };
        if !a.has(i + 1) {
            return Err(illegal(i));
        }
        let need = |n: usize| if a.has(i + n - 1) { Ok(()) } else { Err(illegal(a.len())) };
        let (style, used) = match a.word(i + 1) {
            "final" => {
                need(4)?;
                (DimStyle::Final { lo: a.num(i + 2)?, hi: a.num(i + 3)? }, 4)
            }
            "delta" => {
                need(4)?;
                (DimStyle::Delta { dlo: a.num(i + 2)?, dhi: a.num(i + 3)? }, 4)
            }
            "scale" => {
                need(3)?;
                (DimStyle::Scale(a.num(i + 2)?), 3)
            }
            "vel" => {
                need(3)?;
                (DimStyle::Vel(a.num(i + 2)?), 3)
            }
            "erate" => {
                need(3)?;
                (DimStyle::Erate(a.num(i + 2)?), 3)
            }
            "trate" => {
                need(3)?;
                (DimStyle::Trate(a.num(i + 2)?), 3)
            }
            "volume" => (DimStyle::Volume, 2),
            "wiggle" => {
                need(4)?;
                let (amplitude, period) = (a.num(i + 2)?, a.num(i + 3)?);
                if period <= 0.0 {
                    return Err(illegal(i + 3).with_help("the period must be positive"));
                }
                (DimStyle::Wiggle { amplitude, period }, 4)
            }
            "variable" => {
                need(4)?;
                for w in [i + 2, i + 3] {
                    if !a.word(w).starts_with("v_") {
                        return Err(illegal(w).with_help("fix deform variable takes v_length v_rate"));
                    }
                }
                (DimStyle::Variable, 4)
            }
            _ => return Err(illegal(i + 1)),
        };
        styles[k] = style;
        i += used;
    }
    let (mut remap, mut lattice, mut flip) = (Remap::X, true, true);
    // `FixDeform::init` (checked here, as it depends only on the words): a yz variable cannot be told to flip.
    while i < a.len() {
        if !a.has(i + 1) {
            return Err(illegal(i));
        }
        match (a.word(i), a.word(i + 1)) {
            ("remap", "x") => remap = Remap::X,
            ("remap", "none") => remap = Remap::None,
            ("remap", "v") => remap = Remap::V,
            ("units", "box") => lattice = false,
            ("units", "lattice") => lattice = true,
            ("flip", "yes") => flip = true,
            ("flip", "no") => flip = false,
            _ => return Err(illegal(i + 1)),
        }
        i += 2;
    }
    if flip && tilts[0] == TiltStyle::Variable && tilts[2] != TiltStyle::None {
        return Err(DeckError::illegal("Fix deform cannot use yz variable with xy").at_word(0));
    }
    // No tensile deformation on shrink-wrapped dimensions: shrink-wrapping would change the length.
    for (k, s) in styles.iter().enumerate() {
        let shrink = sys.domain.boundary[k].iter().any(|s| matches!(s, Side::Shrink | Side::ShrinkMin));
        if *s != DimStyle::None && shrink {
            return Err(DeckError::illegal("Cannot use fix deform on a shrink-wrapped boundary").at_word(0));
        }
    }
    // LAMMPS scales the styles with distance units (final, delta, vel, wiggle) by the lattice spacings.
    let scaled = styles.iter().any(|s| matches!(s, DimStyle::Final { .. } | DimStyle::Delta { .. } | DimStyle::Vel(_) | DimStyle::Wiggle { .. }));
    if scaled && lattice {
        let sp = it.lattice.spacing;
        for (k, s) in styles.iter_mut().enumerate() {
            *s = match *s {
                DimStyle::Final { lo, hi } => DimStyle::Final { lo: lo * sp[k], hi: hi * sp[k] },
                DimStyle::Delta { dlo, dhi } => DimStyle::Delta { dlo: dlo * sp[k], dhi: dhi * sp[k] },
                DimStyle::Vel(v) => DimStyle::Vel(v * sp[k]),
                DimStyle::Wiggle { amplitude, period } => DimStyle::Wiggle { amplitude: amplitude * sp[k], period },
                other => other,
            };
        }
    }
    // Tilts with distance units take the lattice spacing of their edge's direction: x for xy and xz, y for yz.
    let tilt_scaled = tilts.iter().any(|t| matches!(t, TiltStyle::Final(_) | TiltStyle::Delta(_) | TiltStyle::Vel(_) | TiltStyle::Wiggle { .. }));
    if (scaled || tilt_scaled) && lattice {
        let sp = it.lattice.spacing;
        for (k, t) in tilts.iter_mut().enumerate() {
            let f = if k == 0 { sp[1] } else { sp[0] };
            *t = match *t {
                TiltStyle::Final(v) => TiltStyle::Final(v * f),
                TiltStyle::Delta(v) => TiltStyle::Delta(v * f),
                TiltStyle::Vel(v) => TiltStyle::Vel(v * f),
                TiltStyle::Wiggle { amplitude, period } => TiltStyle::Wiggle { amplitude: amplitude * f, period },
                other => other,
            };
        }
    }
    let d = Deform::with_tilts(nevery, styles, tilts, remap, flip, &sys.domain).map_err(|e| DeckError::illegal(e.to_string()).at_word(0))?;
    Ok(FixKind::Deform(d))
}

/// The variables of a fix deform as (slot, name): slot 2k is dimension k's length change, 2k + 1 its rate; slots
/// 6 + 2t and 7 + 2t the same for tilt t (yz, xz, xy), so evaluating in slot order is LAMMPS's order.
pub fn deform_variables(a: &Args) -> Vec<(usize, String)> {
    let mut out: [Option<(String, String)>; 6] = Default::default();
    let mut i = 5;
    while i + 1 < a.len() {
        let k = match a.word(i) {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            "yz" => 3,
            "xz" => 4,
            "xy" => 5,
            _ => break,
        };
        let used = match a.word(i + 1) {
            "wiggle" | "variable" => 4,
            "final" | "delta" if k < 3 => 4,
            "volume" => 2,
            _ => 3,
        };
        if a.word(i + 1) == "variable" {
            let name = |w: usize| a.word(w).trim_start_matches("v_").to_string();
            out[k] = Some((name(i + 2), name(i + 3)));
        } else {
            out[k] = None;
        }
        i += used;
    }
    out.into_iter().enumerate().flat_map(|(k, o)| o.map(|(l, r)| [(2 * k, l), (2 * k + 1, r)]).into_iter().flatten()).collect()
}

/// The variables of a fix setforce or aveforce as (component, name).
pub fn force_variables(a: &Args) -> Vec<(usize, String)> {
    (0..3).filter_map(|k| a.word(4 + k).strip_prefix("v_").map(|n| (k, n.to_string()))).collect()
}

/// `fix ID group setforce|aveforce fx fy fz [region R]`: each component a number, NULL or v_name (an equal-style
/// variable; setforce's atom-style variables are not supported yet).
pub fn parse_setforce(it: &Interpreter, a: &Args, average: bool) -> Result<FixKind, DeckError> {
    let style = a.word(3);
    let illegal = |i: usize| DeckError::illegal(format!("Illegal fix {} command", style)).at_word(i.min(a.len().saturating_sub(1)));
    if a.len() < 7 {
        return Err(illegal(a.len()));
    }
    let mut components = [Component::Null, Component::Null, Component::Null];
    for (k, c) in components.iter_mut().enumerate() {
        let w = a.word(4 + k);
        *c = if let Some(name) = w.strip_prefix("v_") {
            if it.is_atom_variable(name) {
                return Err(DeckError::unsupported(format!("fix {} with an atom-style variable", style)).at_word(4 + k).with_help("equal-style variables and constants are supported"));
            }
            Component::Variable
        } else if w == "NULL" {
            Component::Null
        } else {
            Component::Value(a.num(4 + k)?)
        };
    }
    let mut region = None;
    let mut i = 7;
    while i < a.len() {
        match a.word(i) {
            "region" if a.has(i + 1) => {
                let Some(r) = it.regions.iter().find(|r| r.id == a.word(i + 1)) else {
                    return Err(DeckError::illegal(format!("Region ID for fix {} does not exist", style)).at_word(i + 1));
                };
                region = Some(r.clone());
                i += 2;
            }
            _ => return Err(illegal(i)),
        }
    }
    Ok(FixKind::SetForce(SetForce::new(components, region, average)))
}

/// `fix ID group nve/limit xmax`.
pub fn parse_nve_limit(a: &Args) -> Result<FixKind, DeckError> {
    if a.len() != 5 {
        return Err(DeckError::illegal("Illegal fix nve/limit command").at_word(a.len().min(5) - 1));
    }
    Ok(FixKind::NveLimit(NveLimit::new(a.num(4)?)))
}
