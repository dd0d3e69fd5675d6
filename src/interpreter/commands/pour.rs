//! `fix ID group pour N type seed keyword values ...` (`FixPour::FixPour` and `FixPour::options`,
//! `src/GRANULAR/fix_pour.cpp`): the arguments checked in LAMMPS's order and words, the fix built by
//! `engine::fixes::pour`, and LAMMPS's "Particle insertion" line printed.

use crate::engine::fixes::pour::{Diameters, Pour, PourRegion, PourSettings};
use crate::engine::fixes::FixKind;
use crate::engine::region::Shape;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

/// Sum of poly fractions must be 1 within this (`SMALL` in fix_pour.cpp).
const SMALL: f64 = 1.0e-10;

fn illegal(i: usize) -> DeckError {
    DeckError::illegal("Illegal fix pour command").at_word(i)
}

pub fn parse_pour(it: &mut Interpreter, a: &Args) -> Result<FixKind, DeckError> {
    if a.len() < 7 {
        return Err(illegal(a.len().saturating_sub(1)));
    }
    let ninsert = a.int(4)?;
    let ntype = a.int(5)?;
    let seed = a.int(6)?;
    if seed <= 0 || seed > i32::MAX as i64 {
        return Err(illegal(6).with_help("the seed must be a positive integer"));
    }
    let mut region = None;
    let mut diam = Diameters::One(0.5);
    let mut density = (1.0, 1.0);
    let (mut volfrac, mut maxattempt, mut rate) = (0.25, 50, 0.0);
    let mut vel = [0.0; 5];
    let mut idnext = false;
    let mut i = 7;
    while i < a.len() {
        let need = |n: usize| if i + n > a.len() { Err(illegal(a.len() - 1)) } else { Ok(()) };
        match a.word(i) {
            "region" => {
                need(2)?;
                let k = it.regions.iter().position(|r| r.id == a.word(i + 1)).ok_or_else(|| {
                    let help = crate::interpreter::error::did_you_mean(a.word(i + 1), it.regions.iter().map(|r| r.id.as_str())).unwrap_or_else(|| "define it with `region` first".into());
                    DeckError::illegal("Fix pour region ID does not exist").at_word(i + 1).with_help(help)
                })?;
                region = Some((k, i + 1));
                i += 2;
            }
            "mol" => {
                need(2)?;
                // sablier has no `molecule` command, so no template can exist.
                return Err(DeckError::illegal("Molecule template ID for fix pour does not exist").at_word(i + 1).with_help("sablier pours single spheres only (no `molecule` templates)"));
            }
            "molfrac" => return Err(illegal(i).with_help("molfrac needs `mol`")),
            "rigid" | "shake" => {
                need(2)?;
                let which = a.word(i);
                return Err(DeckError::illegal(format!("Cannot use fix pour {} and not molecule", which)).at_word(i));
            }
            "id" => {
                need(2)?;
                idnext = match a.word(i + 1) {
                    "max" => false,
                    "next" => true,
                    _ => return Err(illegal(i + 1)),
                };
                i += 2;
            }
            // Only line and triangle particles are ignored, which atom_style sphere does not have.
            "ignore" => i += 1,
            "diam" => {
                need(2)?;
                match a.word(i + 1) {
                    "one" => {
                        need(3)?;
                        diam = Diameters::One(0.5 * a.num(i + 2)?);
                        i += 3;
                    }
                    "range" => {
                        need(4)?;
                        let (lo, hi) = (0.5 * a.num(i + 2)?, 0.5 * a.num(i + 3)?);
                        if lo > hi {
                            return Err(illegal(i + 3).with_help("the range's lower diameter is above its upper one"));
                        }
                        diam = Diameters::Range(lo, hi);
                        i += 4;
                    }
                    "poly" => {
                        need(3)?;
                        let npoly = a.int(i + 2)?;
                        if npoly <= 0 {
                            return Err(illegal(i + 2));
                        }
                        let npoly = npoly as usize;
                        need(3 + 2 * npoly)?;
                        let mut classes = Vec::with_capacity(npoly);
                        for k in 0..npoly {
                            let (w, wf) = (i + 3 + 2 * k, i + 4 + 2 * k);
                            let (r, frac) = (0.5 * a.num(w)?, a.num(wf)?);
                            if r <= 0.0 || frac < 0.0 {
                                return Err(illegal(if r <= 0.0 { w } else { wf }));
                            }
                            classes.push((r, frac));
                        }
                        let sum: f64 = classes.iter().map(|c| c.1).sum();
                        if (sum - 1.0).abs() > SMALL {
                            return Err(DeckError::illegal("Fix pour polydisperse fractions do not sum to 1.0").at_word(i + 2).with_help(format!("they sum to {}", sum)));
                        }
                        diam = Diameters::Poly(classes);
                        i += 3 + 2 * npoly;
                    }
                    _ => return Err(illegal(i + 1)),
                }
            }
            "dens" => {
                need(3)?;
                density = (a.num(i + 1)?, a.num(i + 2)?);
                if density.0 > density.1 {
                    return Err(illegal(i + 2));
                }
                i += 3;
            }
            "vol" => {
                need(3)?;
                volfrac = a.num(i + 1)?;
                maxattempt = a.int(i + 2)?;
                i += 3;
            }
            "rate" => {
                need(2)?;
                rate = a.num(i + 1)?;
                i += 2;
            }
            "vel" if it.dimension == 2 => {
                // The 2-d form: vxlo vxhi vy (vylo and vyhi stay 0; the fall is along y).
                need(4)?;
                vel = [a.num(i + 1)?, a.num(i + 2)?, 0.0, 0.0, a.num(i + 3)?];
                if vel[0] > vel[1] {
                    return Err(illegal(i).with_help("vxlo must not exceed vxhi"));
                }
                i += 4;
            }
            "vel" => {
                // The 3-d form: vxlo vxhi vylo vyhi vz.
                need(6)?;
                for (k, v) in vel.iter_mut().enumerate() {
                    *v = a.num(i + 1 + k)?;
                }
                if vel[0] > vel[1] || vel[2] > vel[3] {
                    return Err(illegal(i).with_help("vxlo must not exceed vxhi, nor vylo vyhi"));
                }
                i += 6;
            }
            _ => return Err(illegal(i)),
        }
    }
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    if ntype <= 0 || ntype as usize > sys.ntypes {
        return Err(DeckError::illegal("Invalid atom type in fix pour command").at_word(5).with_help(format!("the box has {} atom type(s)", sys.ntypes)));
    }
    let Some((k, at)) = region else {
        return Err(DeckError::illegal("Must specify a region in fix pour").at_word(3).with_help("add `region ID` naming a block or z-axis cylinder"));
    };
    let (lo, hi) = (sys.domain.lo, sys.domain.hi);
    let outside = || DeckError::illegal("Insertion region extends outside simulation box").at_word(at);
    if it.regions[k].dynamic() {
        return Err(DeckError::illegal("Fix pour region cannot be dynamic").at_word(at));
    }
    let region = match it.regions[k].shape {
        Shape::Block { lo: rlo, hi: rhi } => {
            if (0..3).any(|d| rlo[d] < lo[d] || rhi[d] > hi[d]) {
                return Err(outside());
            }
            PourRegion::Block { xlo: rlo[0], xhi: rhi[0], ylo: rlo[1], yhi: rhi[1], zlo: rlo[2], zhi: rhi[2] }
        }
        Shape::Cylinder { axis, c1, c2, radius, lo: zlo, hi: zhi } => {
            if axis != 2 {
                return Err(DeckError::illegal("Must use a z-axis cylinder region with fix pour").at_word(at));
            }
            if c1 - radius < lo[0] || c1 + radius > hi[0] || c2 - radius < lo[1] || c2 + radius > hi[1] || zlo < lo[2] || zhi > hi[2] {
                return Err(outside());
            }
            PourRegion::Cylinder { xc: c1, yc: c2, rc: radius, zlo, zhi }
        }
        _ => return Err(DeckError::illegal("Must use a block or cylinder region with fix pour").at_word(at)),
    };
    if it.dimension == 2 && matches!(region, PourRegion::Cylinder { .. }) {
        return Err(DeckError::illegal("Must use a block region with fix pour for 2d simulations").at_word(at));
    }
    // `find_fix_by_style("^gravity")`: the first gravity fix, whose magnitude sets the fall time.
    let Some(g) = sys.fixes.iter().find_map(|f| if let FixKind::Gravity(g) = &f.kind { Some(g.magnitude) } else { None }) else {
        return Err(DeckError::illegal("No fix gravity defined for fix pour").at_word(3).with_help("define `fix ... gravity` before `fix ... pour`"));
    };
    let settings = PourSettings { ninsert, ntype: ntype as usize, seed: seed as i32, region, diam, density, volfrac, maxattempt, rate, vel, dimension: it.dimension, idnext };
    let pour = Pour::new(settings, g, sys.step, sys.dt, &sys.atoms).map_err(|e| DeckError::illegal(e.to_string()).at_word(7).with_help("raise `vol` or enlarge the region: not one particle fits"))?;
    let line = pour.announcement(sys.step);
    it.console.message(&line);
    Ok(FixKind::Pour(pour))
}
