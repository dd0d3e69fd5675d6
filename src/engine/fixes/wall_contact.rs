//! One grain against a wall surface, for `fix wall/gran` and `fix wall/gran/region` alike (`FixWallGran::hooke`,
//! `hooke_history`, `hertz_history` and `granular` of `src/GRANULAR/fix_wall_gran.cpp`): the wall's law (a classic
//! one or a model of sub-models), applied to a contact the fix's geometry found. The laws themselves are the pair
//! styles' (`engine::contact::law`); this is what a wall gives them.

use crate::engine::contact::law::{self, Classic, ClassicCoeffs, ClassicGeometry, Coeffs, Geometry, HertzArm, Hist, Setting};
use crate::engine::contact::model::{ContactModel, Damping, HistoryLayout, Normal};
use crate::engine::Vec3;

/// The wall's law: a classic one, or a `granular` model of sub-models (the pair style's law, with the wall's
/// geometry).
#[derive(Clone, Debug)]
pub enum WallLaw {
    Classic(Classic, ClassicCoeffs),
    Granular(ContactModel),
}

/// One contact's wall history: [JKR touch flag, tangential 3, last contact radius, rolling 3, twisting], the
/// classic laws using slots 1..4.
pub type WallHistory = [f64; 9];

/// A contact found by the wall's geometry: the vector from the surface point to the grain's centre and its square,
/// the surface's curvature radius (`rwall`: 0 flat, negative concave) and its velocity at the contact.
#[derive(Clone, Copy, Debug)]
pub struct WallPoint {
    pub del: [f64; 3],
    pub rsq: f64,
    pub rwall: f64,
    pub vwall: [f64; 3],
}

/// What the law reads of the grain, and its force and torque, to which it adds.
pub struct Grain<'a> {
    pub v: Vec3,
    pub omega: Vec3,
    pub radius: f64,
    pub meff: f64,
    pub f: &'a mut Vec3,
    pub torque: &'a mut Vec3,
}

impl WallLaw {
    pub fn keeps_history(&self) -> bool {
        match self {
            WallLaw::Classic(k, _) => k.keeps_history(),
            WallLaw::Granular(_) => true,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            WallLaw::Classic(k, _) => k.name(),
            WallLaw::Granular(_) => "granular",
        }
    }

    pub fn jkr(&self) -> bool {
        matches!(self, WallLaw::Granular(m) if m.normal == Normal::Jkr)
    }

    /// How far from a surface a grain of `radius` can feel it: its radius, plus the pull-off distance with JKR.
    pub fn reach(&self, radius: f64) -> f64 {
        match self {
            WallLaw::Granular(m) if m.normal == Normal::Jkr => radius + wall_pulloff(m, radius),
            _ => radius,
        }
    }

    /// `FixWallGran::init` at each run's setup: a tsuji restitution becomes its damping ratio, with C's `pow`,
    /// again at every run (LAMMPS 29Sep2021 converts the already converted value: reproduced).
    pub fn init(&mut self) {
        if let WallLaw::Granular(m) = self {
            if m.damping == Damping::Tsuji {
                let cor = m.eta_n;
                m.eta_n = 1.2728 - 4.2783 * cor + 11.087 * cor.powf(2.0) - 22.348 * cor.powf(3.0) + 27.467 * cor.powf(4.0) - 18.022 * cor.powf(5.0) + 4.8218 * cor.powf(6.0);
            }
        }
    }

    /// The force and torque of one wall contact, added to the grain's, with the history updated (when
    /// `history_update`: not at a run's setup).
    pub fn touch(&self, p: &WallPoint, g: Grain, hs: &mut WallHistory, dt: f64, history_update: bool) {
        let (rad, vi, oi) = (g.radius, g.v, g.omega);
        let vr = [vi[0] - p.vwall[0], vi[1] - p.vwall[1], vi[2] - p.vwall[2]];
        let wr = [rad * oi[0], rad * oi[1], rad * oi[2]];
        match self {
            WallLaw::Granular(m) => {
                let geo = Geometry {
                    del: p.del,
                    rsq: p.rsq,
                    radsum: rad,
                    reff: if p.rwall == 0.0 { rad } else { rad * p.rwall / (rad + p.rwall) },
                    vr,
                    wr,
                    relrot: [oi[0], oi[1], oi[2]],
                    meff: g.meff,
                };
                let setting = Setting::wall(m.kinds(), HistoryLayout::of(m), history_update, dt);
                let c = Coeffs::of(m);
                if m.normal == Normal::Jkr {
                    hs[0] = 1.0;
                }
                let mut h = Hist { t: [hs[1], hs[2], hs[3]], a_last: hs[4], roll: [hs[5], hs[6], hs[7]], twist: hs[8] };
                let out = law::granular::<f64, crate::engine::contact::model::Dynamic>(&setting, &c, &geo, &mut h);
                hs[1..4].copy_from_slice(&h.t);
                hs[4] = h.a_last;
                hs[5..8].copy_from_slice(&h.roll);
                hs[8] = h.twist;
                for d in 0..3 {
                    g.f[d] += out.f[d];
                }
                for d in 0..3 {
                    g.torque[d] -= rad * out.tor[d];
                    g.torque[d] += out.twist[d];
                    g.torque[d] += out.roll[d];
                }
            }
            WallLaw::Classic(model, coeffs) => {
                let geo = ClassicGeometry { del: p.del, rsq: p.rsq, radsum: rad, vr, wr, meff: g.meff, arm: HertzArm::Wall { radius: rad, rwall: p.rwall } };
                let mut h = [hs[1], hs[2], hs[3]];
                let out = law::classic(*model, coeffs, &geo, &mut h, dt, history_update);
                if model.keeps_history() {
                    hs[1..4].copy_from_slice(&h);
                }
                for d in 0..3 {
                    g.f[d] += out.f[d];
                }
                for d in 0..3 {
                    g.torque[d] -= rad * out.tor[d];
                }
            }
        }
    }
}

/// `FixWallGran::pulloff_distance`: how far beyond contact a JKR grain stays stuck to the wall (the grain's radius
/// stands for R_eff and for R_eff squared, as LAMMPS writes it).
fn wall_pulloff(m: &ContactModel, radius: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let coh = m.coh;
    let e = m.kn * 0.75;
    let a = crate::engine::libm::cbrt(9.0 * pi * coh * radius / (4.0 * e));
    a * a / radius - 2.0 * (pi * coh * a / e).sqrt()
}
