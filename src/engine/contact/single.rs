//! One listed pair's force and extra quantities as `compute pair/local` reads them: LAMMPS 29Sep2021's `single()`
//! of `gran/hooke`, `gran/hooke/history`, `gran/hertz/history` (`pair_gran_*.cpp`) and `granular`
//! (`pair_granular.cpp`). `single()` is not the force pass: it reads the stored history without advancing it and
//! has quirks of its own (reproduced, see below), so it is written here apart from the law the pair pass runs.
//! Cold path: called only when a `dump local` asks for a `pair/local` column.

use super::granular::PairGranular;
use super::law::{Classic, ClassicCoeffs, INVROOT6, PI27SQ, SIXROOT6, THREEROOT3, TWOTHIRDS, TWO_PI};
use super::model::{ContactModel, Normal, Rolling, Tangential, Twisting};
use crate::engine::atoms::Atoms;
use crate::engine::neighbor::PairList;
use crate::engine::Vec3;

const PI: f64 = std::f64::consts::PI;

/// What `single()` returns through `fforce` and `svector` (`single_extra`: 10 for the classic styles, 12 for
/// granular). A pair that does not touch gives zeros.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Single {
    /// The force divided by the distance (`fforce`): `fx = delx * fforce`, `force = r * fforce`.
    pub fforce: f64,
    pub svector: [f64; 12],
}

/// How many `p1..pN` the pair style offers (`single_extra`).
pub fn extra_count(pair: &PairGranular) -> usize {
    if pair.classic.is_some() {
        10
    } else {
        12
    }
}

/// LAMMPS's `MAX(0, x)`: `0 > x ? 0 : x` (a NaN passes through).
fn max0(x: f64) -> f64 {
    if 0.0 > x {
        0.0
    } else {
        x
    }
}

/// What `single()` reads of the partner: its velocity and angular velocity as its ghost atom holds them when the
/// partner is one (see `compute::local::GhostVelocities`), else the atom's own.
#[derive(Clone, Copy, Debug)]
pub struct Partner {
    pub v: Vec3,
    pub omega: Vec3,
}

/// The pair of atoms i and j (j at an image shift), with its separation `del` = x_i - x_j(ghost) and `rsq` as
/// pair/local computed them; `p`: the pair's entry in the pair style's `list`, where its history is (LAMMPS's
/// search of row i for j), `None` when the pair style's list does not hold it (then it does not touch).
#[allow(clippy::too_many_arguments)]
pub fn single(pair: &PairGranular, atoms: &Atoms, list: &PairList, i: usize, j: usize, p: Option<usize>, del: [f64; 3], rsq: f64, pj: Partner) -> Single {
    let p = p.unwrap_or(usize::MAX);
    let meff = |mi: f64, mj: f64| {
        let mut m = mi * mj / (mi + mj);
        if atoms.mask[i] & pair.freeze != 0 {
            m = mj;
        }
        if atoms.mask[j] & pair.freeze != 0 {
            m = mi;
        }
        m
    };
    let m = meff(atoms.rmass[i], atoms.rmass[j]);
    match &pair.classic {
        Some((kind, c)) => classic(*kind, c, atoms, i, j, pj, del, rsq, m, list.history.get(p).copied().unwrap_or_default()),
        None => {
            let Some(c) = pair.get(atoms.kind[i], atoms.kind[j]) else { return Single::default() };
            let hist = Hist {
                t: list.history.get(p).copied().unwrap_or_default(),
                extra: list.extra.get(p).copied().unwrap_or_default(),
                roll_at: pair.layout.roll_at(),
                twist_at: pair.layout.twist_at(),
            };
            granular(c, pair.use_history, atoms, i, j, pj, del, rsq, m, &hist)
        }
    }
}

/// `PairGranHooke::single`, `PairGranHookeHistory::single` and `PairGranHertzHistory::single`.
#[allow(clippy::too_many_arguments)]
fn classic(kind: Classic, c: &ClassicCoeffs, atoms: &Atoms, i: usize, j: usize, pj: Partner, del: [f64; 3], rsq: f64, meff: f64, shear: [f64; 3]) -> Single {
    let (radi, radj) = (atoms.radius[i], atoms.radius[j]);
    let radsum = radi + radj;
    if rsq >= radsum * radsum {
        return Single::default();
    }
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / rsq;
    let (vi, vj) = (atoms.v[i], pj.v);
    let vr = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
    // single() takes the separation from the positions again (the same numbers as pair/local's).
    let [delx, dely, delz] = del;
    let vnnr = vr[0] * delx + vr[1] * dely + vr[2] * delz;
    let vn = [delx * vnnr * rsqinv, dely * vnnr * rsqinv, delz * vnnr * rsqinv];
    let vt = [vr[0] - vn[0], vr[1] - vn[1], vr[2] - vn[2]];
    let (wi, wj) = (atoms.omega[i], pj.omega);
    let wr: [f64; 3] = std::array::from_fn(|d| (radi * wi[d] + radj * wj[d]) * rinv);
    let damp = meff * c.gamman * vnnr * rsqinv;
    let mut ccel = c.kn * (radsum - r) * rinv - damp;
    let polyhertz = if kind == Classic::HertzHistory { ((radsum - r) * radi * radj / radsum).sqrt() } else { 1.0 };
    if kind == Classic::HertzHistory {
        ccel *= polyhertz;
    }
    if c.limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    let vtr = [vt[0] - (delz * wr[1] - dely * wr[2]), vt[1] - (delx * wr[2] - delz * wr[0]), vt[2] - (dely * wr[0] - delx * wr[1])];
    let vrel = (vtr[0] * vtr[0] + vtr[1] * vtr[1] + vtr[2] * vtr[2]).sqrt();
    let mut s = [0.0; 12];
    if kind == Classic::Hooke {
        let fnn = c.xmu * (ccel * r).abs();
        let fs = meff * c.gammat * vrel;
        let ft = if vrel != 0.0 { (if fnn < fs { fnn } else { fs }) / vrel } else { 0.0 };
        s[0] = -ft * vtr[0];
        s[1] = -ft * vtr[1];
        s[2] = -ft * vtr[2];
        s[3] = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    } else {
        // The stored history as the last force pass left it: single() neither adds this step's displacement nor
        // projects it (LAMMPS computes and discards `rsht` here).
        let h = shear;
        let shrmag = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        let (kt, gt) = (c.kt, c.gammat);
        let fs3: [f64; 3] = if kind == Classic::HertzHistory {
            std::array::from_fn(|d| -polyhertz * (kt * h[d] + meff * gt * vtr[d]))
        } else {
            std::array::from_fn(|d| -(kt * h[d] + meff * gt * vtr[d]))
        };
        let (fs3, fs) = capped(fs3, c.xmu * (ccel * r).abs(), shrmag);
        s[..3].copy_from_slice(&fs3);
        s[3] = fs;
    }
    s[4..7].copy_from_slice(&vn);
    s[7..10].copy_from_slice(&vt);
    Single { fforce: ccel, svector: s }
}

/// single()'s Coulomb limit: a force `f` beyond `crit` is scaled to it, or zeroed when there is no stored history
/// to scale (its magnitude `mag` is 0); returns the force and its magnitude (scaled as LAMMPS scales it, last).
fn capped(mut f: [f64; 3], crit: f64, mag: f64) -> ([f64; 3], f64) {
    let mut fs = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    if fs > crit {
        if mag != 0.0 {
            for v in &mut f {
                *v *= crit / fs;
            }
            fs *= crit / fs;
        } else {
            f = [0.0; 3];
            fs = 0.0;
        }
    }
    (f, fs)
}

/// A granular pair's stored history: the tangential three and the extra slots (rolling at `roll_at`, twisting at
/// `twist_at`, as `PairList::extra` keeps them).
struct Hist {
    t: [f64; 3],
    extra: crate::engine::neighbor::Extra,
    roll_at: usize,
    twist_at: usize,
}

/// `PairGranular::single`.
#[allow(clippy::too_many_arguments)]
fn granular(c: &ContactModel, tangential_history: bool, atoms: &Atoms, i: usize, j: usize, pj: Partner, del: [f64; 3], rsq: f64, meff: f64, h: &Hist) -> Single {
    let (radi, radj) = (atoms.radius[i], atoms.radius[j]);
    let radsum = radi + radj;
    let reff = if radsum > 0.0 { radi * radj / radsum } else { 0.0 };
    let jkr = c.normal == Normal::Jkr;
    let mut e = c.kn;
    let (mut r2, coh) = (0.0, c.coh);
    let touch = if jkr {
        e *= 0.75;
        r2 = reff * reff;
        let a = (9.0 * PI * coh * r2 / (4.0 * e)).cbrt();
        let delta_pulloff = a * a / reff - 2.0 * (PI * coh * a / e).sqrt();
        let dist_pulloff = radsum + delta_pulloff;
        rsq <= dist_pulloff * dist_pulloff
    } else {
        rsq <= radsum * radsum
    };
    if !touch {
        return Single::default();
    }
    let [delx, dely, delz] = del;
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let n = [delx * rinv, dely * rinv, delz * rinv];
    let (vi, vj) = (atoms.v[i], pj.v);
    let vr = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
    let vnnr = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
    let vn = [n[0] * vnnr, n[1] * vnnr, n[2] * vnnr];
    let vt = [vr[0] - vn[0], vr[1] - vn[1], vr[2] - vn[2]];
    let (wi, wj) = (atoms.omega[i], pj.omega);
    let wr: [f64; 3] = std::array::from_fn(|d| radi * wi[d] + radj * wj[d]);
    let delta = radsum - r;
    let dr = delta * reff;
    let (a, knfac, fne);
    if jkr {
        let dr2 = dr * dr;
        let t0 = coh * coh * r2 * r2 * e;
        let t1 = PI27SQ * t0;
        let t2 = 8.0 * dr * dr2 * e * e * e;
        let t3 = 4.0 * dr2 * e;
        let sqrt1 = max0(t0 * (t1 + 2.0 * t2));
        let t4 = (t1 + t2 + THREEROOT3 * PI * sqrt1.sqrt()).cbrt();
        let t5 = t3 / t4 + t4 / e;
        let sqrt2 = max0(2.0 * dr + t5);
        let t6 = sqrt2.sqrt();
        let sqrt3 = max0(4.0 * dr - t5 + SIXROOT6 * coh * PI * r2 / (e * t6));
        a = INVROOT6 * (t6 + sqrt3.sqrt());
        let a2 = a * a;
        knfac = c.kn * a;
        fne = knfac * a2 / reff - TWO_PI * a2 * (4.0 * coh * e / (PI * a)).sqrt();
    } else {
        let mut k = e;
        let mut f = k * delta;
        a = dr.sqrt();
        if c.normal != Normal::Hooke {
            f *= a;
            k *= a;
        }
        if c.normal == Normal::Dmt {
            f -= 4.0 * PI * coh * reff;
        }
        knfac = k;
        fne = f;
    }
    let damp_normal_prefactor = c.eta_n * super::law::damp_normal(c.damping, meff, a, knfac);
    let fdamp = -damp_normal_prefactor * vnnr;
    let mut fntot = fne + fdamp;
    if c.limit_damping && fntot < 0.0 {
        fntot = 0.0;
    }
    let vtr = [vt[0] - (n[2] * wr[1] - n[1] * wr[2]), vt[1] - (n[0] * wr[2] - n[2] * wr[0]), vt[2] - (n[1] * wr[0] - n[0] * wr[1])];
    let vrel = (vtr[0] * vtr[0] + vtr[1] * vtr[1] + vtr[2] * vtr[2]).sqrt();
    let fncrit = match c.normal {
        Normal::Jkr => (fne + 2.0 * (3.0 * PI * coh * reff)).abs(),
        Normal::Dmt => (fne + 2.0 * (4.0 * PI * coh * reff)).abs(),
        _ => fntot.abs(),
    };
    let fscrit = c.mu * fncrit;
    let mut k_tangential = c.kt;
    let damp_tangential = c.x_gamma_t * damp_normal_prefactor;
    let mut s = [0.0; 12];
    if tangential_history {
        if c.tangential != Tangential::History {
            k_tangential *= a;
        }
        let t = &h.t;
        let shrmag = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        let fs3: [f64; 3] = if matches!(c.tangential, Tangential::History | Tangential::Mindlin | Tangential::MindlinRescale) {
            std::array::from_fn(|d| -k_tangential * t[d] - damp_tangential * vtr[d])
        } else {
            std::array::from_fn(|d| t[d] - damp_tangential * vtr[d])
        };
        let (fs3, fs) = capped(fs3, fscrit, shrmag);
        s[..3].copy_from_slice(&fs3);
        s[3] = fs;
    } else {
        let fs = damp_tangential * vrel;
        let ft = if vrel != 0.0 { (if fscrit < fs { fscrit } else { fs }) / vrel } else { 0.0 };
        s[0] = -ft * vtr[0];
        s[1] = -ft * vtr[1];
        s[2] = -ft * vtr[2];
        s[3] = ft * vrel;
    }
    let relrot = [wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]];
    if c.rolling != Rolling::None || c.twisting != Twisting::None {
        let vrl = [reff * (relrot[1] * n[2] - relrot[2] * n[1]), reff * (relrot[2] * n[0] - relrot[0] * n[2]), reff * (relrot[0] * n[1] - relrot[1] * n[0])];
        let ra = h.roll_at;
        let rh = [h.extra[ra], h.extra[ra + 1], h.extra[ra + 2]];
        let rollmag = (rh[0] * rh[0] + rh[1] * rh[1] + rh[2] * rh[2]).sqrt();
        let (k_roll, damp_roll) = (c.roll[0], c.roll[1]);
        let fr3: [f64; 3] = std::array::from_fn(|d| -k_roll * rh[d] - damp_roll * vrl[d]);
        let (fr3, fr) = capped(fr3, c.roll[2] * fncrit, rollmag);
        s[4..7].copy_from_slice(&fr3);
        s[7] = fr;
    }
    if c.twisting != Twisting::None {
        let magtwist = relrot[0] * n[0] + relrot[1] * n[1] + relrot[2] * n[2];
        let (k_twist, damp_twist, mu_twist) = if c.twisting == Twisting::Marshall {
            (0.5 * k_tangential * a * a, 0.5 * damp_tangential * a * a, TWOTHIRDS * a * c.mu)
        } else {
            (c.twist[0], c.twist[1], c.twist[2])
        };
        let mut magtortwist = -k_twist * h.extra[h.twist_at] - damp_twist * magtwist;
        let signtwist = f64::from(u8::from(magtwist > 0.0)) - f64::from(u8::from(magtwist < 0.0));
        let mtcrit = mu_twist * fncrit;
        // LAMMPS 29Sep2021's single() keeps the torque only when it exceeds the limit, capped, and reports 0 below
        // it: the opposite of the force pass (reproduced, so p9 is lmp's).
        magtortwist = if magtortwist.abs() > mtcrit { -mtcrit * signtwist } else { 0.0 };
        s[8] = magtortwist;
    }
    s[9] = delx;
    s[10] = dely;
    s[11] = delz;
    Single { fforce: fntot * rinv, svector: s }
}
