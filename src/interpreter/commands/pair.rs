//! `pair_style granular` and its `pair_coeff` (`src/GRANULAR/pair_granular.cpp::coeff`), with
//! LAMMPS's loop bounds: `pair_coeff I J` sets i in I, j in J with j >= i only.

use crate::engine::contact::model::{mix_stiffness_e, mix_stiffness_g, ContactModel, Damping, Normal, Rolling, Tangential, Twisting};
use crate::engine::contact::law::{Classic, ClassicCoeffs};
use crate::engine::contact::PairGranular;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

/// Pair styles sablier implements: `pair_style` accepts these and no others (`sablier list` prints them).
pub const PAIR_STYLES: &[&str] = &["granular", "gran/hooke", "gran/hooke/history", "gran/hertz/history", "hybrid", "hybrid/overlay"];

/// The sub-models `pair_coeff` parses for `pair_style granular`, one row each (`sablier list` prints them).
pub const NORMAL_MODELS: &[&str] = &["hooke", "hertz", "hertz/material", "dmt", "jkr"];
pub const DAMPING_MODELS: &[&str] = &["mass_velocity", "tsuji", "velocity", "viscoelastic"];
pub const TANGENTIAL_MODELS: &[&str] = &["linear_history", "linear_nohistory", "mindlin", "mindlin_rescale", "mindlin/force", "mindlin_rescale/force"];
pub const ROLLING_MODELS: &[&str] = &["none", "sds"];
pub const TWISTING_MODELS: &[&str] = &["none", "marshall", "sds"];

pub fn pair_style(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if !PAIR_STYLES.contains(&a.word(1)) {
        let mut e = DeckError::unsupported(format!("pair_style {}", a.word(1))).at_word(1);
        e = match crate::interpreter::error::did_you_mean(a.word(1), PAIR_STYLES.iter().copied()) {
            Some(h) => e.with_help(h),
            None => e.with_help(format!("sablier implements pair_style {}", PAIR_STYLES.join(", "))),
        };
        return Err(e);
    }
    let (style, first) = match a.word(1) {
        "hybrid" | "hybrid/overlay" => {
            // A hybrid of one granular sub-style is that style (LAMMPS gives it the whole neighbor list when its
            // pair_coeff lines cover every type pair); several sub-styles are not supported.
            if !a.has(2) {
                return Err(DeckError::illegal("Illegal pair_style command").at_word(0));
            }
            let sub = a.word(2);
            if !matches!(sub, "granular" | "gran/hooke" | "gran/hooke/history" | "gran/hertz/history") {
                return Err(DeckError::unsupported(format!("pair_style {} sub-style {}", a.word(1), sub)).at_word(2).with_help("sablier's hybrid takes one granular sub-style"));
            }
            let args_end = (3..a.len()).find(|&k| matches!(a.word(k), "granular" | "gran/hooke" | "gran/hooke/history" | "gran/hertz/history")).unwrap_or(a.len());
            if args_end < a.len() {
                return Err(DeckError::unsupported(format!("pair_style {} with more than one sub-style", a.word(1))).at_word(args_end));
            }
            (sub.to_string(), 3)
        }
        w => (w.to_string(), 2),
    };
    let classic = match style.as_str() {
        "granular" => {
            if a.len() > first + 1 {
                return Err(a.illegal(first + 1));
            }
            None
        }
        w => {
            let kind = Classic::from_name(w.trim_start_matches("gran/")).ok_or_else(|| a.illegal(1))?;
            let mut c = classic_coeffs(a, first, "Illegal pair_style command")?;
            match (a.has(first + 6), a.word(first + 6)) {
                (false, _) => {}
                (true, "limit_damping") if !a.has(first + 7) => c.limit_damping = true,
                _ => return Err(DeckError::illegal("Illegal pair_style command").at_word(first + 6)),
            }
            Some((kind, c))
        }
    };
    let same_style = it.pair_style.as_deref() == Some(a.word(1));
    it.pair_style = Some(a.word(1).to_string());
    it.pair_substyle = (first == 3).then(|| style.clone());
    if let Some(s) = &mut it.sys {
        let mut p = PairGranular::new(s.ntypes).map_err(|e| DeckError::runtime(e.to_string()).at_word(0))?;
        p.classic = classic;
        // `pair_style granular CUT`: every type pair's neighbor cutoff that pair_coeff does not give
        // (`PairGranular::settings`).
        if classic.is_none() && a.has(first) {
            p.cutoff_global = a.num(first)?;
        }
        s.pair = Some(p);
        // LAMMPS keeps the pair (and its contact history) when the same style is given again, and makes a new
        // one, with no history, for another style (`Force::create_pair`).
        if !same_style {
            s.neighbor.forget_history();
        }
    }
    it.pair_classic = classic;
    Ok(())
}

/// The positional coefficients of the classic styles and walls, from word `at`: kn kt gamman gammat xmu dampflag
/// [limit_damping], kt NULL = 2/7 kn, gammat NULL = gamman / 2, dampflag 0 zeroes gammat
/// (`PairGranHookeHistory::settings`, `FixWallGran::FixWallGran`); `illegal` is the style's message.
pub fn classic_coeffs(a: &Args, at: usize, illegal: &str) -> Result<ClassicCoeffs, DeckError> {
    if !a.has(at + 5) {
        // At the last coefficient given, or at the command when there is none (the style word is not the fault).
        return Err(DeckError::illegal(illegal.to_string()).at_word(if a.len() > at { a.len() - 1 } else { 0 }));
    }
    let kn = a.num(at)?;
    let kt = if a.word(at + 1) == "NULL" { kn * 2.0 / 7.0 } else { a.num(at + 1)? };
    let gamman = a.num(at + 2)?;
    let mut gammat = if a.word(at + 3) == "NULL" { 0.5 * gamman } else { a.num(at + 3)? };
    let xmu = a.num(at + 4)?;
    let dampflag = a.int(at + 5)?;
    if dampflag == 0 {
        gammat = 0.0;
    }
    if kn < 0.0 || kt < 0.0 || gamman < 0.0 || gammat < 0.0 || !(0.0..=10000.0).contains(&xmu) || !(0..=1).contains(&dampflag) {
        return Err(DeckError::illegal(illegal.to_string()).at_word(at));
    }
    Ok(ClassicCoeffs { kn, kt, gamman, gammat, xmu, dampflag: dampflag == 1, limit_damping: false })
}

pub fn pair_coeff(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal("Pair_coeff command before simulation box is defined").at_word(0));
    }
    if it.pair_style.is_none() {
        return Err(DeckError::illegal("Pair_coeff command before pair_style is defined").at_word(0));
    }
    let ntypes = it.sys.as_ref().map(|s| s.ntypes).unwrap_or(1);
    // Under hybrid the sub-style's name comes after the types; the rest is the sub-style's.
    let mut words = 3;
    if let Some(sub) = &it.pair_substyle {
        a.require(4)?;
        if a.word(3) != sub {
            return Err(DeckError::illegal("Pair coeff for hybrid has invalid style").at_word(3).with_help(format!("the hybrid's sub-style is {}", sub)));
        }
        words = 4;
    }
    let classic = it.pair_classic.is_some();
    if classic {
        // The classic styles take no coefficients: `pair_coeff * *` (`PairGranHookeHistory::coeff`).
        a.require(words)?;
        if a.len() > words {
            return Err(DeckError::illegal("Incorrect args for pair coefficients").at_word(words));
        }
    } else {
        a.require(words + 1)?;
    }
    let (ilo, ihi) = a.bounds(1, ntypes)?;
    let (jlo, jhi) = a.bounds(2, ntypes)?;
    let (c, cutoff) = if classic { (ContactModel::ZERO, -1.0) } else { parse_model(a, words)? };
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
            pair.set_cutoff(i, j, cutoff);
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
/// Also returns the line's `cutoff` (negative without the keyword).
fn parse_model(a: &Args, first: usize) -> Result<(ContactModel, f64), DeckError> {
    parse_submodels(a, first, false).map(|(m, _, cut)| (m, cut))
}

/// The words LAMMPS's `fix wall/gran granular` stops its model at.
const WALL_STYLES: &[&str] = &["xplane", "yplane", "zplane", "zcylinder", "region"];

/// A wall's granular model (`FixWallGran::FixWallGran`, `FixWallGran::init`) from word `first` up to the wall
/// style: returns the model and the index of the wall style word. The wall derives its stiffnesses from E and
/// Poisson's ratio in its own way (`E/(2(1-nu))*4/3`, `E/4*(2-nu)*(1+nu)`) and converts a tsuji restitution at
/// each run's setup, not here.
pub fn parse_wall_model(a: &Args, first: usize) -> Result<(ContactModel, usize), DeckError> {
    parse_submodels(a, first, true).map(|(m, i, _)| (m, i))
}

/// The messages of the sub-model reader, in the wording of the command being read: `PairGranular::coeff` says
/// "Illegal pair_coeff command" throughout, while `FixWallGran::FixWallGran` (also behind `wall/gran/region`)
/// mixes "Illegal fix wall/gran command", "Illegal wall/gran command" and, for its tangential and limit_damping
/// words copied from the pair, "Illegal pair_coeff command". A user greps for the words LAMMPS prints, so we keep
/// each one as it is, typo ("JRK") included.
struct Words {
    unknown: &'static str,
    hooke: &'static str,
    hertz: &'static str,
    hertz_material: &'static str,
    dmt: &'static str,
    jkr: &'static str,
    damping_short: &'static str,
    damping_unknown: &'static str,
    roll_twist_short: &'static str,
    rolling_short: &'static str,
    rolling_unknown: &'static str,
    twist_short: &'static str,
    twist_unknown: &'static str,
    limit_jkr: &'static str,
    missing: &'static str,
    negative: &'static str,
}

const PAIR_WORDS: Words = Words {
    unknown: "Illegal pair_coeff command",
    hooke: "Illegal pair_coeff command, not enough parameters provided for Hooke option",
    hertz: "Illegal pair_coeff command, not enough parameters provided for Hertz option",
    hertz_material: "Illegal pair_coeff command, not enough parameters provided for Hertz/material option",
    dmt: "Illegal pair_coeff command, not enough parameters provided for Hertz option",
    jkr: "Illegal pair_coeff command, not enough parameters provided for JKR option",
    damping_short: "Illegal pair_coeff command, not enough parameters provided for damping model",
    damping_unknown: "Illegal pair_coeff command, unrecognized damping model",
    roll_twist_short: "Illegal pair_coeff command, not enough parameters",
    rolling_short: "Illegal pair_coeff command, not enough parameters provided for rolling model",
    rolling_unknown: "Illegal pair_coeff command, rolling friction model not recognized",
    twist_short: "Illegal pair_coeff command, not enough parameters provided for twist model",
    twist_unknown: "Illegal pair_coeff command, twisting friction model not recognized",
    limit_jkr: "Illegal pair_coeff command, Cannot limit damping with JKR model",
    missing: "Illegal pair_coeff command, must specify normal or tangential contact model",
    negative: "Illegal pair_coeff command: coefficients must be non-negative",
};

const WALL_WORDS: Words = Words {
    unknown: "Illegal fix wall/gran command",
    hooke: "Illegal fix wall/gran command, not enough parameters provided for Hooke option",
    hertz: "Illegal fix wall/gran command, not enough parameters provided for Hertz option",
    hertz_material: "Illegal fix wall/gran command, not enough parameters provided for Hertz option",
    dmt: "Illegal fix wall/gran command, not enough parameters provided for Hertz option",
    jkr: "Illegal wall/gran command, not enough parameters provided for JKR option",
    damping_short: "Illegal wall/gran command, not enough parameters provided for damping model",
    damping_unknown: "Illegal wall/gran command, unrecognized damping model",
    roll_twist_short: "Illegal wall/gran command, not enough parameters",
    rolling_short: "Illegal wall/gran command, not enough parameters provided for rolling model",
    rolling_unknown: "Illegal wall/gran command, rolling friction model not recognized",
    twist_short: "Illegal wall/gran command, not enough parameters provided for twist model",
    twist_unknown: "Illegal wall/gran command, twisting friction model not recognized",
    limit_jkr: "Illegal pair_coeff command, cannot limit damping with JRK model",
    // LAMMPS's wall checks neither (it runs with an unset model or a negative stiffness); we refuse both, in
    // the wall's own words.
    missing: "Illegal fix wall/gran command, must specify normal or tangential contact model",
    negative: "Illegal fix wall/gran command: coefficients must be non-negative",
};

fn parse_submodels(a: &Args, first: usize, wall: bool) -> Result<(ContactModel, usize, f64), DeckError> {
    let words = if wall { &WALL_WORDS } else { &PAIR_WORDS };
    let mut i = first;
    let mut cutoff = -1.0;
    let mut m = ContactModel::ZERO;
    m.damping = Damping::Viscoelastic;
    let (mut normal, mut tangential): (Option<Normal>, Option<Tangential>) = (None, None);
    // A NULL Mindlin stiffness: derived from the normal model's material constants once all words are read.
    let mut kt_null = None;
    // `n` more words after word `at`, else the error under word `loc`.
    let need_at = |a: &Args, at: usize, n: usize, loc: usize, msg: &str| if a.has(at + n) { Ok(()) } else { Err(DeckError::illegal(msg.to_string()).at_word(loc.min(a.len() - 1))) };
    let need = |a: &Args, at: usize, n: usize, msg: &str| need_at(a, at, n, at, msg);
    while i < a.len() {
        let w = a.word(i);
        if wall && WALL_STYLES.contains(&w) {
            break;
        }
        if let Some(nm) = Normal::from_name(w) {
            let msg = match nm {
                Normal::Hooke => words.hooke,
                Normal::Hertz => words.hertz,
                Normal::Dmt => words.dmt,
                Normal::HertzMaterial => words.hertz_material,
                Normal::Jkr => words.jkr,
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
                need(a, i, 1, words.damping_short)?;
                m.damping = Damping::from_name(a.word(i + 1)).ok_or_else(|| DeckError::illegal(words.damping_unknown).at_word(i + 1))?;
                i += 2;
            }
            "tangential" => {
                need(a, i, 1, "Illegal pair_coeff command, must specify tangential model after tangential keyword")?;
                let t = Tangential::from_name(a.word(i + 1)).ok_or_else(|| DeckError::illegal("Illegal pair_coeff command, tangential model not recognized").at_word(i + 1))?;
                if t == Tangential::NoHistory {
                    need_at(a, i, 3, i + 1, "Illegal pair_coeff command, not enough parameters provided for tangential model")?;
                    m.kt = 0.0;
                    m.x_gamma_t = a.num(i + 2)?;
                    m.mu = a.num(i + 3)?;
                    i += 4;
                } else {
                    need_at(a, i, 4, i + 1, "Illegal pair_coeff command, not enough parameters provided for tangential model")?;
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
                need(a, i, 1, words.roll_twist_short)?;
                match a.word(i + 1) {
                    "none" => {
                        m.rolling = Rolling::None;
                        i += 2;
                    }
                    "sds" => {
                        need_at(a, i, 4, i + 1, words.rolling_short)?;
                        m.rolling = Rolling::Sds;
                        m.roll = [a.num(i + 2)?, a.num(i + 3)?, a.num(i + 4)?];
                        i += 5;
                    }
                    _ => return Err(DeckError::illegal(words.rolling_unknown).at_word(i + 1)),
                }
            }
            "twisting" => {
                need(a, i, 1, words.roll_twist_short)?;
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
                        need_at(a, i, 4, i + 1, words.twist_short)?;
                        m.twisting = Twisting::Sds;
                        m.twist = [a.num(i + 2)?, a.num(i + 3)?, a.num(i + 4)?];
                        i += 5;
                    }
                    _ => return Err(DeckError::illegal(words.twist_unknown).at_word(i + 1)),
                }
            }
            "limit_damping" => {
                m.limit_damping = true;
                i += 1;
            }
            // A wall has no neighbor list: FixWallGran stops at this word ("Illegal fix wall/gran command").
            "cutoff" if wall => return Err(DeckError::illegal("Illegal fix wall/gran command").at_word(i)),
            "cutoff" => {
                need(a, i, 1, "Illegal pair_coeff command, not enough parameters")?;
                cutoff = a.num(i + 1)?;
                i += 2;
            }
            _ => return Err(DeckError::illegal(words.unknown).at_word(i)),
        }
    }
    if normal.is_none() || tangential.is_none() {
        return Err(DeckError::illegal(words.missing).at_word(first));
    }
    let neg = [m.kn, m.eta_n, m.emod, m.coh, m.kt, m.x_gamma_t, m.mu, m.roll[0], m.roll[1], m.roll[2], m.twist[0], m.twist[1], m.twist[2]].iter().any(|&x| x < 0.0);
    if neg {
        return Err(DeckError::illegal(words.negative).at_word(first));
    }
    if m.limit_damping && m.normal == Normal::Jkr {
        return Err(DeckError::illegal(words.limit_jkr).at_word(0));
    }
    if m.limit_damping && m.normal == Normal::Dmt {
        return Err(DeckError::illegal("Illegal pair_coeff command, Cannot limit damping with DMT model").at_word(0));
    }
    if wall {
        // FixWallGran's own derivations, with its own FOURTHIRDS: the literal 1.333333333333333 (fix_wall_gran.cpp),
        // not pair_granular.cpp's 4.0/3.0.
        if m.normal.material() {
            m.kn = m.emod / (2.0 * (1.0 - m.poisson)) * 1.333333333333333;
        }
        if kt_null.is_some() {
            m.kt = m.emod / 4.0 * (2.0 - m.poisson) * (1.0 + m.poisson);
        }
        return Ok((m, i, cutoff));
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
    Ok((m, i, cutoff))
}
