//! The arguments of `fix nph/sphere` (`FixNH::FixNH`, `FixNHSphere::FixNHSphere`, `FixNPHSphere::FixNPHSphere`),
//! keyword by keyword in LAMMPS's order and words. Words count from `fix` = 0, so LAMMPS's `arg[k]` is word k + 1.

use crate::engine::fixes::nph_sphere::{Barostat, Couple, NphSphere};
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
    NphSphere::new(b, domain).map(|n| FixKind::NphSphere(Box::new(n))).map_err(|e| DeckError::illegal(e.to_string()).at_word(3))
}
