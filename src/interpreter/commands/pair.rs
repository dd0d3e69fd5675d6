//! `pair_style granular` and its `pair_coeff` (`src/GRANULAR/pair_granular.cpp::coeff`), with
//! LAMMPS's loop bounds: `pair_coeff I J` sets i in I, j in J with j >= i only.

use crate::engine::contact::{Damping, PairCoeff, PairGranular, Tangential};
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

pub fn pair_style(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    match a.word(1) {
        "granular" => {
            if a.len() > 3 {
                return Err(a.illegal(3));
            }
            if a.has(2) {
                a.num(2)?;
                return Err(DeckError::unsupported("pair_style granular with a global cutoff").at_word(2));
            }
        }
        "gran/hooke" | "gran/hooke/history" | "gran/hertz/history" => {
            return Err(DeckError::unsupported(format!("pair_style {}", a.word(1))).at_word(1).with_help("write it as pair_style granular with `hooke ... tangential linear_history ...`"))
        }
        other => return Err(DeckError::unsupported(format!("pair_style {}", other)).at_word(1).with_help("sablier implements pair_style granular")),
    }
    it.pair_style = Some("granular".into());
    if let Some(s) = &mut it.sys {
        s.pair = Some(PairGranular::new(s.ntypes).map_err(|e| DeckError::runtime(e.to_string()).at_word(0))?);
    }
    Ok(())
}

pub fn pair_coeff(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal("Pair_coeff command before simulation box is defined").at_word(0));
    }
    if it.pair_style.is_none() {
        return Err(DeckError::illegal("Pair_coeff command before pair_style is defined").at_word(0));
    }
    a.require(4)?;
    let ntypes = it.sys.as_ref().map(|s| s.ntypes).unwrap_or(1);
    let (ilo, ihi) = a.bounds(1, ntypes)?;
    let (jlo, jhi) = a.bounds(2, ntypes)?;
    let c = parse_model(a)?;
    let loc = it.word_location(0).map(|l| format!("{}:{}", l.file.display(), l.line)).unwrap_or_default();
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    if sys.pair.is_none() {
        sys.pair = Some(PairGranular::new(ntypes).map_err(|e| DeckError::runtime(e.to_string()).at_word(0))?);
    }
    let pair = sys.pair.as_mut().ok_or_else(|| a.illegal(0))?;
    let mut count = 0;
    for i in ilo..=ihi {
        for j in jlo.max(i)..=jhi {
            pair.set(i, j, c);
            it.plan.pair_lines.push((i, j, loc.clone()));
            count += 1;
        }
    }
    if count == 0 {
        return Err(DeckError::illegal("Incorrect args for pair coefficients")
            .at_word(1)
            .with_help(format!("LAMMPS only sets j >= i: write `pair_coeff {} {}` instead", a.word(2), a.word(1))));
    }
    if ilo != ihi || jlo != jhi {
        let pairs: Vec<String> = (ilo..=ihi).flat_map(|i| (jlo.max(i)..=jhi).map(move |j| format!("{}-{}", i, j))).collect();
        it.plan.notes.push(format!("{}: pair_coeff {} {} sets {}", loc, a.word(1), a.word(2), pairs.join(", ")));
    }
    Ok(())
}

fn parse_model(a: &Args) -> Result<PairCoeff, DeckError> {
    let mut i = 3;
    let mut normal: Option<(f64, f64)> = None;
    let mut tangential: Option<(Tangential, f64, f64, f64)> = None;
    let mut damping = Damping::Viscoelastic;
    let mut limit_damping = false;
    while i < a.len() {
        match a.word(i) {
            "hooke" => {
                if !a.has(i + 2) {
                    return Err(DeckError::illegal("Illegal pair_coeff command, not enough parameters provided for Hooke option").at_word(i));
                }
                normal = Some((a.num(i + 1)?, a.num(i + 2)?));
                i += 3;
            }
            "hertz" | "hertz/material" | "dmt" | "jkr" => {
                return Err(DeckError::unsupported(format!("pair granular normal model {}", a.word(i))).at_word(i).with_help("sablier implements the hooke normal model"))
            }
            "damping" => {
                damping = match a.word(i + 1) {
                    "velocity" => Damping::Velocity,
                    "mass_velocity" => Damping::MassVelocity,
                    "viscoelastic" => Damping::Viscoelastic,
                    "tsuji" => Damping::Tsuji,
                    _ => return Err(DeckError::illegal("Illegal pair_coeff command, unrecognized damping model").at_word(i + 1)),
                };
                i += 2;
            }
            "tangential" => match a.word(i + 1) {
                "linear_history" => {
                    if !a.has(i + 4) {
                        return Err(DeckError::illegal("Illegal pair_coeff command, not enough parameters provided for tangential model").at_word(i + 1));
                    }
                    tangential = Some((Tangential::History, a.num(i + 2)?, a.num(i + 3)?, a.num(i + 4)?));
                    i += 5;
                }
                "linear_nohistory" => {
                    if !a.has(i + 3) {
                        return Err(DeckError::illegal("Illegal pair_coeff command, not enough parameters provided for tangential model").at_word(i + 1));
                    }
                    tangential = Some((Tangential::NoHistory, 0.0, a.num(i + 2)?, a.num(i + 3)?));
                    i += 4;
                }
                "mindlin" | "mindlin_rescale" | "mindlin/force" | "mindlin_rescale/force" => {
                    return Err(DeckError::unsupported(format!("tangential model {}", a.word(i + 1))).at_word(i + 1))
                }
                _ => return Err(DeckError::illegal("Illegal pair_coeff command, tangential model not recognized").at_word(i + 1)),
            },
            "rolling" | "twisting" => {
                if a.word(i + 1) == "none" {
                    i += 2;
                } else {
                    return Err(DeckError::unsupported(format!("{} model {}", a.word(i), a.word(i + 1))).at_word(i + 1));
                }
            }
            "limit_damping" => {
                limit_damping = true;
                i += 1;
            }
            "cutoff" => return Err(DeckError::unsupported("pair_coeff cutoff").at_word(i)),
            _ => return Err(DeckError::illegal("Illegal pair_coeff command").at_word(i)),
        }
    }
    let (Some((kn, eta_n)), Some((tang, kt, x_gamma_t, mu))) = (normal, tangential) else {
        return Err(DeckError::illegal("Illegal pair_coeff command, must specify normal or tangential contact model").at_word(3));
    };
    if kn < 0.0 || eta_n < 0.0 || kt < 0.0 || x_gamma_t < 0.0 || mu < 0.0 {
        return Err(DeckError::illegal("Illegal pair_coeff command: coefficients must be non-negative").at_word(3));
    }
    // With tsuji the coefficient given is a restitution coefficient; LAMMPS stores alpha(cor) instead.
    let eta_n = if damping == Damping::Tsuji { Damping::tsuji_alpha(eta_n) } else { eta_n };
    Ok(PairCoeff { kn, eta_n, damping, tangential: tang, kt, x_gamma_t, mu, limit_damping })
}
