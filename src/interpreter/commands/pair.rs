//! `pair_style granular` and its `pair_coeff` (`src/GRANULAR/pair_granular.cpp::coeff`), with
//! LAMMPS's loop bounds: `pair_coeff I J` sets i in I, j in J with j >= i only.

use crate::engine::contact::model::{mix_stiffness_e, mix_stiffness_g, ContactModel, Damping, Normal, Rolling, Tangential, Twisting};
use crate::engine::contact::PairGranular;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

/// Pair styles sablier implements: `pair_style` accepts these and no others (`sablier list` prints them).
pub const PAIR_STYLES: &[&str] = &["granular"];

/// The sub-models `pair_coeff` parses for `pair_style granular`, one row each (`sablier list` prints them).
pub const NORMAL_MODELS: &[&str] = &["hooke"];
pub const DAMPING_MODELS: &[&str] = &["mass_velocity", "tsuji", "velocity", "viscoelastic"];
pub const TANGENTIAL_MODELS: &[&str] = &["linear_history", "linear_nohistory"];
pub const ROLLING_TWISTING_MODELS: &[&str] = &["none"];

pub fn pair_style(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if !PAIR_STYLES.contains(&a.word(1)) {
        let help = match a.word(1).starts_with("gran/") {
            true => "write it as pair_style granular with `hooke ... tangential linear_history ...`".to_string(),
            false => format!("sablier implements pair_style {}", PAIR_STYLES.join(", ")),
        };
        return Err(DeckError::unsupported(format!("pair_style {}", a.word(1))).at_word(1).with_help(help));
    }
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
        s.pair = Some(PairGranular::new(s.ntypes));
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
        sys.pair = Some(PairGranular::new(ntypes));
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

/// `PairGranular::coeff`'s reading of the sub-model words after `pair_coeff I J`, with its messages, and the
/// coefficients stored as it stores them (derived stiffnesses for the material models, alpha(e) under tsuji).
fn parse_model(a: &Args) -> Result<ContactModel, DeckError> {
    let mut i = 3;
    let mut m = ContactModel::ZERO;
    m.damping = Damping::Viscoelastic;
    let (mut normal, mut tangential): (Option<Normal>, Option<Tangential>) = (None, None);
    // A NULL Mindlin stiffness: derived from the normal model's material constants once all words are read.
    let mut kt_null = None;
    let need = |a: &Args, at: usize, n: usize, msg: &str| if a.has(at + n) { Ok(()) } else { Err(DeckError::illegal(msg.to_string()).at_word(at)) };
    while i < a.len() {
        let w = a.word(i);
        if let Some(nm) = Normal::from_name(w) {
            let msg = match nm {
                Normal::Hooke => "Illegal pair_coeff command, not enough parameters provided for Hooke option",
                Normal::Hertz | Normal::Dmt => "Illegal pair_coeff command, not enough parameters provided for Hertz option",
                Normal::HertzMaterial => "Illegal pair_coeff command, not enough parameters provided for Hertz/material option",
                Normal::Jkr => "Illegal pair_coeff command, not enough parameters provided for JKR option",
            };
            need(a, i, nm.nargs(), msg)?;
            normal = Some(nm);
            m.normal = nm;
            if nm.material() {
                m.emod = a.num(i + 1)?;
                m.poisson = a.num(i + 3)?;
            } else {
                m.kn = a.num(i + 1)?;
            }
            m.eta_n = a.num(i + 2)?;
            if nm.cohesive() {
                m.coh = a.num(i + 4)?;
            }
            i += 1 + nm.nargs();
            continue;
        }
        match w {
            "damping" => {
                need(a, i, 1, "Illegal pair_coeff command, not enough parameters provided for damping model")?;
                m.damping = Damping::from_name(a.word(i + 1)).ok_or_else(|| DeckError::illegal("Illegal pair_coeff command, unrecognized damping model").at_word(i + 1))?;
                i += 2;
            }
            "tangential" => {
                need(a, i, 1, "Illegal pair_coeff command, must specify tangential model after tangential keyword")?;
                let t = Tangential::from_name(a.word(i + 1)).ok_or_else(|| DeckError::illegal("Illegal pair_coeff command, tangential model not recognized").at_word(i + 1))?;
                if t == Tangential::NoHistory {
                    need(a, i, 3, "Illegal pair_coeff command, not enough parameters provided for tangential model")?;
                    m.kt = 0.0;
                    m.x_gamma_t = a.num(i + 2)?;
                    m.mu = a.num(i + 3)?;
                    i += 4;
                } else {
                    need(a, i, 4, "Illegal pair_coeff command, not enough parameters provided for tangential model")?;
                    if t.mindlin() && a.word(i + 2) == "NULL" {
                        // LAMMPS tests the normal model read so far (none yet passes), not the final one.
                        if matches!(normal, Some(Normal::Hooke) | Some(Normal::Hertz)) {
                            return Err(DeckError::illegal("NULL setting for Mindlin tangential stiffness requires a normal contact model that specifies material properties").at_word(i + 2));
                        }
                        kt_null = Some(());
                    } else {
                        m.kt = a.num(i + 2)?;
                    }
                    m.x_gamma_t = a.num(i + 3)?;
                    m.mu = a.num(i + 4)?;
                    i += 5;
                }
                tangential = Some(t);
                m.tangential = t;
            }
            "rolling" => {
                need(a, i, 1, "Illegal pair_coeff command, not enough parameters")?;
                match a.word(i + 1) {
                    "none" => {
                        m.rolling = Rolling::None;
                        i += 2;
                    }
                    "sds" => {
                        need(a, i, 4, "Illegal pair_coeff command, not enough parameters provided for rolling model")?;
                        m.rolling = Rolling::Sds;
                        m.roll = [a.num(i + 2)?, a.num(i + 3)?, a.num(i + 4)?];
                        i += 5;
                    }
                    _ => return Err(DeckError::illegal("Illegal pair_coeff command, rolling friction model not recognized").at_word(i + 1)),
                }
            }
            "twisting" => {
                need(a, i, 1, "Illegal pair_coeff command, not enough parameters")?;
                match a.word(i + 1) {
                    "none" => {
                        m.twisting = Twisting::None;
                        i += 2;
                    }
                    "marshall" => {
                        m.twisting = Twisting::Marshall;
                        i += 2;
                    }
                    "sds" => {
                        need(a, i, 4, "Illegal pair_coeff command, not enough parameters provided for twist model")?;
                        m.twisting = Twisting::Sds;
                        m.twist = [a.num(i + 2)?, a.num(i + 3)?, a.num(i + 4)?];
                        i += 5;
                    }
                    _ => return Err(DeckError::illegal("Illegal pair_coeff command, twisting friction model not recognized").at_word(i + 1)),
                }
            }
            "limit_damping" => {
                m.limit_damping = true;
                i += 1;
            }
            "cutoff" => {
                need(a, i, 1, "Illegal pair_coeff command, not enough parameters")?;
                a.num(i + 1)?;
                return Err(DeckError::unsupported("pair_coeff cutoff (a per-pair neighbor cutoff)").at_word(i).with_help("sablier derives the cutoff from the radii, as LAMMPS does without this keyword"));
            }
            _ => return Err(DeckError::illegal("Illegal pair_coeff command").at_word(i)),
        }
    }
    if normal.is_none() || tangential.is_none() {
        return Err(DeckError::illegal("Illegal pair_coeff command, must specify normal or tangential contact model").at_word(3));
    }
    let neg = [m.kn, m.eta_n, m.emod, m.coh, m.kt, m.x_gamma_t, m.mu, m.roll[0], m.roll[1], m.roll[2], m.twist[0], m.twist[1], m.twist[2]].iter().any(|&x| x < 0.0);
    if neg {
        return Err(DeckError::illegal("Illegal pair_coeff command: coefficients must be non-negative").at_word(3));
    }
    if m.limit_damping && m.normal == Normal::Jkr {
        return Err(DeckError::illegal("Illegal pair_coeff command, Cannot limit damping with JKR model").at_word(0));
    }
    if m.limit_damping && m.normal == Normal::Dmt {
        return Err(DeckError::illegal("Illegal pair_coeff command, Cannot limit damping with DMT model").at_word(0));
    }
    // With tsuji the coefficient given is a restitution coefficient; LAMMPS stores alpha(cor) instead.
    if m.damping == Damping::Tsuji {
        m.eta_n = Damping::tsuji_alpha(m.eta_n);
    }
    if m.normal.material() {
        m.kn = 4.0 / 3.0 * mix_stiffness_e(m.emod, m.emod, m.poisson, m.poisson);
    }
    if kt_null.is_some() {
        m.kt = 8.0 * mix_stiffness_g(m.emod, m.emod, m.poisson, m.poisson);
    }
    Ok(m)
}
