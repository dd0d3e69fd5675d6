//! A contact model as LAMMPS's `pair_style granular` composes it (`PairGranular::coeff`, doc `pair_granular.rst`):
//! one normal, damping, tangential, rolling and twisting sub-model per type pair, each a closed set of kinds with
//! its coefficients. The law that evaluates a model is `law.rs`; this file holds what a model *is*: its words in a
//! deck, its coefficients as LAMMPS stores them, its mixing rule, the history it keeps and how it is described.

use serde::Serialize;

/// Normal sub-model (`hooke`, `hertz`, `hertz/material`, `dmt`, `jkr`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Normal {
    Hooke,
    Hertz,
    HertzMaterial,
    Dmt,
    Jkr,
}

impl Normal {
    pub const ALL: [Normal; 5] = [Normal::Hooke, Normal::Hertz, Normal::HertzMaterial, Normal::Dmt, Normal::Jkr];

    pub fn name(self) -> &'static str {
        match self {
            Normal::Hooke => "hooke",
            Normal::Hertz => "hertz",
            Normal::HertzMaterial => "hertz/material",
            Normal::Dmt => "dmt",
            Normal::Jkr => "jkr",
        }
    }

    pub fn from_name(s: &str) -> Option<Normal> {
        Normal::ALL.into_iter().find(|n| n.name() == s)
    }

    /// Coefficients after the keyword: kn damp (hooke, hertz), E damp poisson (hertz/material), E damp poisson
    /// cohesion (dmt, jkr).
    pub fn nargs(self) -> usize {
        match self {
            Normal::Hooke | Normal::Hertz => 2,
            Normal::HertzMaterial => 3,
            Normal::Dmt | Normal::Jkr => 4,
        }
    }

    /// Given as material constants (Young's modulus and Poisson's ratio): the stiffness is derived and mixed
    /// from them, and a Mindlin tangential stiffness may be NULL.
    pub fn material(self) -> bool {
        !matches!(self, Normal::Hooke | Normal::Hertz)
    }

    /// Adhesive: a pull-off force enters the critical friction force (`Fncrit = |Fne + 2 F_pulloff|`).
    pub fn cohesive(self) -> bool {
        matches!(self, Normal::Dmt | Normal::Jkr)
    }
}

/// Normal damping sub-model (`damping velocity|mass_velocity|viscoelastic|tsuji`; viscoelastic by default).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Damping {
    Velocity,
    MassVelocity,
    Viscoelastic,
    Tsuji,
}

impl Damping {
    pub const ALL: [Damping; 4] = [Damping::Velocity, Damping::MassVelocity, Damping::Viscoelastic, Damping::Tsuji];

    pub fn name(self) -> &'static str {
        match self {
            Damping::Velocity => "velocity",
            Damping::MassVelocity => "mass_velocity",
            Damping::Viscoelastic => "viscoelastic",
            Damping::Tsuji => "tsuji",
        }
    }

    pub fn from_name(s: &str) -> Option<Damping> {
        Damping::ALL.into_iter().find(|d| d.name() == s)
    }

    /// The normal dashpot coefficient it makes, for `check` and the plan (under tsuji, eta_n is alpha(e)).
    pub fn formula(self) -> &'static str {
        match self {
            Damping::MassVelocity => "eta_n*m_eff",
            Damping::Velocity => "eta_n",
            Damping::Viscoelastic => "eta_n*m_eff*sqrt(delta*R_eff)",
            Damping::Tsuji => "eta_n*sqrt(m_eff*kn)",
        }
    }

    /// `damping tsuji` reads the second normal coefficient as a restitution coefficient `cor` and
    /// stores Tsuji's damping ratio alpha(cor) in its place (`PairGranular::coeff`); this is that
    /// polynomial, with LAMMPS's operation order (`square`, `cube`, `powint` of math_special.h).
    pub fn tsuji_alpha(cor: f64) -> f64 {
        let powint = |x: f64, n: u32| -> f64 {
            if x == 0.0 {
                return 0.0;
            }
            let (mut yy, mut ww, mut nn) = (1.0, x, n);
            while nn != 0 {
                if nn & 1 != 0 {
                    yy *= ww;
                }
                nn >>= 1;
                ww *= ww;
            }
            yy
        };
        1.2728 - 4.2783 * cor + 11.087 * (cor * cor) - 22.348 * (cor * cor * cor) + 27.467 * powint(cor, 4) - 18.022 * powint(cor, 5)
            + 4.8218 * powint(cor, 6)
    }
}

/// Tangential sub-model. `ForceHistory` is not a keyword: it is LAMMPS 29Sep2021's path for a pair whose own model
/// is `linear_nohistory` while another pair turned tangential history on (`tangential_history` is global): the
/// pair then runs the history branch, integrating a force with a zero stiffness (same physics, other rounding).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Tangential {
    NoHistory,
    History,
    Mindlin,
    MindlinRescale,
    MindlinForce,
    MindlinRescaleForce,
    ForceHistory,
}

impl Tangential {
    pub const KEYWORDS: [Tangential; 6] = [Tangential::NoHistory, Tangential::History, Tangential::Mindlin, Tangential::MindlinRescale, Tangential::MindlinForce, Tangential::MindlinRescaleForce];

    pub fn name(self) -> &'static str {
        match self {
            Tangential::NoHistory => "linear_nohistory",
            Tangential::History => "linear_history",
            Tangential::Mindlin => "mindlin",
            Tangential::MindlinRescale => "mindlin_rescale",
            Tangential::MindlinForce => "mindlin/force",
            Tangential::MindlinRescaleForce => "mindlin_rescale/force",
            Tangential::ForceHistory => "linear_nohistory (force history)",
        }
    }

    pub fn from_name(s: &str) -> Option<Tangential> {
        Tangential::KEYWORDS.into_iter().find(|t| t.name() == s)
    }

    /// Keeps a shear history: sets LAMMPS's global `tangential_history`.
    pub fn keeps_history(self) -> bool {
        !matches!(self, Tangential::NoHistory | Tangential::ForceHistory)
    }

    /// The history is an elastic force (Thornton's incremental form) rather than a displacement.
    pub fn force_history(self) -> bool {
        matches!(self, Tangential::MindlinForce | Tangential::MindlinRescaleForce | Tangential::ForceHistory)
    }

    /// Stiffness scales with the contact radius a.
    pub fn mindlin(self) -> bool {
        matches!(self, Tangential::Mindlin | Tangential::MindlinRescale | Tangential::MindlinForce | Tangential::MindlinRescaleForce)
    }

    /// Rescales the history on unloading: stores the last contact radius (one more history slot).
    pub fn rescale(self) -> bool {
        matches!(self, Tangential::MindlinRescale | Tangential::MindlinRescaleForce)
    }
}

/// Rolling resistance sub-model (`rolling none|sds`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Rolling {
    None,
    Sds,
}

impl Rolling {
    pub fn name(self) -> &'static str {
        match self {
            Rolling::None => "none",
            Rolling::Sds => "sds",
        }
    }
}

/// Twisting resistance sub-model (`twisting none|marshall|sds`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Twisting {
    None,
    Marshall,
    Sds,
}

impl Twisting {
    pub fn name(self) -> &'static str {
        match self {
            Twisting::None => "none",
            Twisting::Marshall => "marshall",
            Twisting::Sds => "sds",
        }
    }
}

/// One type pair's contact model: the sub-model kinds and their coefficients, stored as LAMMPS stores them after
/// `PairGranular::coeff` (`kn` is the stiffness the law reads: for the material models 4/3 E*, mixed from E and
/// the Poisson ratio; `eta_n` is alpha(cor) under tsuji; `kt` is 8 G* for a NULL Mindlin stiffness).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ContactModel {
    pub normal: Normal,
    pub kn: f64,
    pub eta_n: f64,
    /// Young's modulus and Poisson's ratio as given (material models only; LAMMPS's `Emod`, `poiss`), for mixing.
    pub emod: f64,
    pub poisson: f64,
    /// Surface energy of dmt and jkr (LAMMPS's `normal_coeffs[3]`).
    pub coh: f64,
    pub damping: Damping,
    pub tangential: Tangential,
    pub kt: f64,
    pub x_gamma_t: f64,
    pub mu: f64,
    pub rolling: Rolling,
    /// k_roll, gamma_roll, mu_roll.
    pub roll: [f64; 3],
    pub twisting: Twisting,
    /// k_twist, gamma_twist, mu_twist (sds only; marshall derives them from the tangential model).
    pub twist: [f64; 3],
    pub limit_damping: bool,
}

impl ContactModel {
    /// A model with no force: row and column 0 of the 1-based type table.
    pub const ZERO: ContactModel = ContactModel {
        normal: Normal::Hooke,
        kn: 0.0,
        eta_n: 0.0,
        emod: 0.0,
        poisson: 0.0,
        coh: 0.0,
        damping: Damping::Velocity,
        tangential: Tangential::NoHistory,
        kt: 0.0,
        x_gamma_t: 0.0,
        mu: 0.0,
        rolling: Rolling::None,
        roll: [0.0; 3],
        twisting: Twisting::None,
        twist: [0.0; 3],
        limit_damping: false,
    };

    /// The Hooke model of the thesis decks, by its five coefficients.
    pub fn hooke(kn: f64, eta_n: f64, damping: Damping, tangential: Tangential, kt: f64, x_gamma_t: f64, mu: f64, limit_damping: bool) -> ContactModel {
        ContactModel { kn, eta_n, damping, tangential, kt, x_gamma_t, mu, limit_damping, ..ContactModel::ZERO }
    }

    /// The kinds of the five sub-models, which must agree for two models to be mixed or computed in one lane group.
    pub fn kinds(&self) -> Kinds {
        Kinds { normal: self.normal, damping: self.damping, tangential: self.tangential, rolling: self.rolling, twisting: self.twisting }
    }

    /// `PairGranular::init_one` for an unset i-j pair whose i-i and j-j models have the same kinds: geometric
    /// means of the coefficients, except the stiffness of the material models, mixed from E and Poisson's ratio by
    /// `mix_stiffnessE` **without** the 4/3 that `coeff` applies to an explicit pair (LAMMPS 29Sep2021, reproduced).
    pub fn mix(a: &ContactModel, b: &ContactModel) -> ContactModel {
        let gm = |p: f64, q: f64| (p * q).sqrt();
        let kn = if a.normal.material() { mix_stiffness_e(a.emod, b.emod, a.poisson, b.poisson) } else { gm(a.kn, b.kn) };
        let coh = if a.normal.cohesive() { gm(a.coh, b.coh) } else { a.coh };
        let roll = if a.rolling != Rolling::None { [gm(a.roll[0], b.roll[0]), gm(a.roll[1], b.roll[1]), gm(a.roll[2], b.roll[2])] } else { a.roll };
        let twist = if a.twisting == Twisting::Sds { [gm(a.twist[0], b.twist[0]), gm(a.twist[1], b.twist[1]), gm(a.twist[2], b.twist[2])] } else { a.twist };
        ContactModel {
            kn,
            eta_n: gm(a.eta_n, b.eta_n),
            coh,
            kt: gm(a.kt, b.kt),
            x_gamma_t: gm(a.x_gamma_t, b.x_gamma_t),
            mu: gm(a.mu, b.mu),
            roll,
            twist,
            // LAMMPS compares the models only; `limit_damping` is not a model (29Sep2021 leaves the mixed pair's
            // flag unset, current LAMMPS takes it on when either type has it, as here).
            limit_damping: a.limit_damping || b.limit_damping,
            ..*a
        }
    }

    /// One line for `check` and the run's plan: the sub-models with their coefficients, in deck words.
    pub fn describe(&self) -> String {
        let normal = match self.normal {
            Normal::Hooke | Normal::Hertz => format!("{} kn={} damp={}", self.normal.name(), self.kn, self.eta_n),
            Normal::HertzMaterial => format!("hertz/material E={} damp={} poisson={} (kn=4/3 E*={})", self.emod, self.eta_n, self.poisson, self.kn),
            Normal::Dmt | Normal::Jkr => format!("{} E={} damp={} poisson={} cohesion={} (kn={})", self.normal.name(), self.emod, self.eta_n, self.poisson, self.coh, self.kn),
        };
        let damping = self.damping.formula();
        let tang = match self.tangential {
            Tangential::NoHistory => format!("tangential dashpot x_gamma_t={} capped by mu={}", self.x_gamma_t, self.mu),
            Tangential::ForceHistory => format!("tangential force history kt={} x_gamma_t={} mu={}", self.kt, self.x_gamma_t, self.mu),
            t => format!("tangential {} kt={} x_gamma_t={} mu={}", t.name(), self.kt, self.x_gamma_t, self.mu),
        };
        let mut s = format!("{}; damping {}={}; {}", normal, self.damping.name(), damping, tang);
        if self.rolling == Rolling::Sds {
            s.push_str(&format!("; rolling sds k={} gamma={} mu={}", self.roll[0], self.roll[1], self.roll[2]));
        }
        match self.twisting {
            Twisting::None => {}
            Twisting::Marshall => s.push_str("; twisting marshall"),
            Twisting::Sds => s.push_str(&format!("; twisting sds k={} gamma={} mu={}", self.twist[0], self.twist[1], self.twist[2])),
        }
        if self.limit_damping {
            s.push_str("; limit_damping");
        }
        s
    }
}

/// The kinds of a model's five sub-models: what decides which arithmetic the law performs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Kinds {
    pub normal: Normal,
    pub damping: Damping,
    pub tangential: Tangential,
    pub rolling: Rolling,
    pub twisting: Twisting,
}

impl Kinds {
    /// The effective radius enters the law (Hertz-type stiffness, viscoelastic damping, rolling, adhesion, and the
    /// contact radius sqrt(delta R_eff) that a Mindlin stiffness and Marshall's twisting read: without them a Hooke
    /// pair with velocity damping took a = 0 there, so its Mindlin spring was no spring at all).
    pub fn needs_reff(&self) -> bool {
        self.normal != Normal::Hooke || self.damping == Damping::Viscoelastic || self.rolling != Rolling::None || self.tangential.mindlin() || self.twisting == Twisting::Marshall
    }

    /// The relative spin enters the law (rolling and twisting).
    pub fn needs_relrot(&self) -> bool {
        self.rolling != Rolling::None || self.twisting != Twisting::None
    }
}

/// The kinds of a scene known when the kernel is compiled (`Some`), so that every test of them in the law folds
/// away, or read at run time (`Dynamic`). The pair pass picks one per run (`PairGranular::contacts_dispatch`):
/// the thesis scenes' Hooke + linear_history pay for no other sub-model.
pub trait KindsAt {
    const KINDS: Option<Kinds>;
}

/// Kinds read from each contact's model at run time.
pub struct Dynamic;

impl KindsAt for Dynamic {
    const KINDS: Option<Kinds> = None;
}

/// Hooke with `mass_velocity` (`MASS`) or `velocity` damping and `linear_history`: the thesis decks.
pub struct HookeLinearHistory<const MASS: bool>;

impl<const MASS: bool> KindsAt for HookeLinearHistory<MASS> {
    const KINDS: Option<Kinds> = Some(Kinds {
        normal: Normal::Hooke,
        damping: if MASS { Damping::MassVelocity } else { Damping::Velocity },
        tangential: Tangential::History,
        rolling: Rolling::None,
        twisting: Twisting::None,
    });
}

/// LAMMPS's `mix_stiffnessE`: the effective modulus E* of two materials.
pub fn mix_stiffness_e(e_i: f64, e_j: f64, nu_i: f64, nu_j: f64) -> f64 {
    1.0 / ((1.0 - nu_i * nu_i) / e_i + (1.0 - nu_j * nu_j) / e_j)
}

/// LAMMPS's `mix_stiffnessG`: the effective shear modulus G* of two materials.
pub fn mix_stiffness_g(e_i: f64, e_j: f64, nu_i: f64, nu_j: f64) -> f64 {
    1.0 / ((2.0 * (2.0 - nu_i) * (1.0 + nu_i) / e_i) + (2.0 * (2.0 - nu_j) * (1.0 + nu_j) / e_j))
}

/// Where each sub-model's history sits in a pair's slots (LAMMPS's `size_history`, `roll_history_index`,
/// `twist_history_index`, computed once per pair style in `PairGranular::init_style` from which sub-models any
/// pair uses). sablier keeps the tangential part in `PairList::history` and the rest in `PairList::extra`, so a
/// scene with only a tangential spring keeps three numbers per pair, as before.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HistoryLayout {
    /// Some pair keeps a tangential history (LAMMPS's global `tangential_history`).
    pub tangential: bool,
    /// Some pair rescales on unloading: extra slot 0 holds the last contact radius.
    pub rescale: bool,
    pub roll: bool,
    pub twist: bool,
}

impl HistoryLayout {
    /// The history one model keeps (the force-history path of a nohistory pair in a history scene counts).
    pub fn of(c: &ContactModel) -> HistoryLayout {
        HistoryLayout {
            tangential: c.tangential.keeps_history() || c.tangential == Tangential::ForceHistory,
            rescale: c.tangential.rescale(),
            roll: c.rolling != Rolling::None,
            twist: c.twisting != Twisting::None,
        }
    }

    /// The slots of a table of models: each part that any model keeps (LAMMPS's global flags).
    pub fn union(self, o: HistoryLayout) -> HistoryLayout {
        HistoryLayout { tangential: self.tangential | o.tangential, rescale: self.rescale | o.rescale, roll: self.roll | o.roll, twist: self.twist | o.twist }
    }

    /// Slots beyond the tangential three that the scene needs (`PairList::extra` width in use).
    pub fn extra_len(&self) -> usize {
        self.rescale as usize + 3 * self.roll as usize + self.twist as usize
    }

    pub fn roll_at(&self) -> usize {
        self.rescale as usize
    }

    pub fn twist_at(&self) -> usize {
        self.rescale as usize + 3 * self.roll as usize
    }

    /// The sign a slot takes when a pair's history is read from its partner's side (LAMMPS's
    /// `history_transfer_factors`: every value is a vector or angle that flips, except the contact radius).
    pub fn extra_sign(&self, k: usize) -> f64 {
        if self.rescale && k == 0 {
            1.0
        } else {
            -1.0
        }
    }
}

/// The widest `extra` history a pair can need: rescale radius, rolling displacement, twist angle.
pub const EXTRA_MAX: usize = 5;
pub type Extra = [f64; EXTRA_MAX];
