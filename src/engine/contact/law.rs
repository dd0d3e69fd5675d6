//! The granular contact law, written once over the number type (`real.rs`): the pair kernel runs it on `f64`
//! and on four AVX lanes, and a wall runs it with its own geometry. It performs LAMMPS 29Sep2021's operations in
//! LAMMPS's order (`PairGranular::compute`, `FixWallGran::granular`), so a contact agrees with `lmp` bit for bit.
//!
//! The geometry (`Geometry`: separation, radii, relative velocities, effective mass) is the caller's: a pair and
//! a wall differ only there and in the lever arm of the torque. The sub-model kinds (`Kinds`) are the same for
//! every lane of one call, so each `match` on them is taken once per call; the coefficients may differ per lane.

use super::model::{ContactModel, Damping, HistoryLayout, Kinds, KindsAt, Normal, Rolling, Tangential, Twisting};
use super::real::{Mask, Real};

const PI: f64 = std::f64::consts::PI;
/// LAMMPS's `#define`s of pair_granular.cpp, as written there (not recomputed: their last digits are LAMMPS's).
pub(super) const PI27SQ: f64 = 266.47931882941264802866;
pub(super) const THREEROOT3: f64 = 5.19615242270663202362;
pub(super) const SIXROOT6: f64 = 14.69693845669906728801;
pub(super) const INVROOT6: f64 = 0.40824829046386307274;
/// 2 pi in JKR's normal force: pair_granular.cpp's MY_2PI; fix_wall_gran.cpp writes its own `TWOPI` with fewer
/// digits (`WALL_TWO_PI`), which its walls use.
pub const TWO_PI: f64 = 6.28318530717958647692;
pub const WALL_TWO_PI: f64 = 6.28318530717959;
pub(super) const TWOTHIRDS: f64 = 2.0 / 3.0;
/// The frame-rotation threshold of the history (`EPSILON`).
const EPSILON: f64 = 1e-10;

/// What the law reads of one contact.
#[derive(Clone, Copy)]
pub struct Geometry<R> {
    /// Separation vector, centre of i minus centre of j (a wall: minus the contact point).
    pub del: [R; 3],
    pub rsq: R,
    /// The distance at which the contact starts: radi + radj (a wall: the radius).
    pub radsum: R,
    /// Effective radius: radi radj / radsum (a wall: the radius, or its product with the wall's curvature radius).
    pub reff: R,
    /// Relative velocity of the centres, v_i - v_j (a wall: v - v_wall).
    pub vr: [R; 3],
    /// radi omega_i + radj omega_j (a wall: radius omega).
    pub wr: [R; 3],
    /// omega_i - omega_j (a wall: omega); read only with rolling or twisting.
    pub relrot: [R; 3],
    pub meff: R,
}

/// The coefficients of one contact's model (per lane).
#[derive(Clone, Copy)]
pub struct Coeffs<R: Real> {
    pub kn: R,
    pub eta_n: R,
    pub coh: R,
    pub kt: R,
    pub x_gamma_t: R,
    pub mu: R,
    pub roll: [R; 3],
    pub twist: [R; 3],
    pub limit_damping: R::Mask,
}

/// One contact's history: the tangential part and the extra slots the layout gives (`HistoryLayout`); a slot the
/// model does not use is left as it is.
#[derive(Clone, Copy)]
pub struct Hist<R> {
    pub t: [R; 3],
    /// The contact radius at the last update (mindlin_rescale).
    pub a_last: R,
    pub roll: [R; 3],
    pub twist: R,
}

/// What the law gives back: the force on i, the tangential torque term (`tor`, multiplied by each atom's lever
/// arm and subtracted), the overlap, and the twisting and rolling torques (added to i, subtracted from j).
#[derive(Clone, Copy)]
pub struct LawOut<R> {
    pub f: [R; 3],
    pub tor: [R; 3],
    pub delta: R,
    pub twist: [R; 3],
    pub roll: [R; 3],
}

/// The law's setting for a whole call: the kinds, the history layout, whether the history is updated
/// (LAMMPS's `historyupdate`: not at a run's setup) and the timestep, and what differs between
/// `PairGranular::compute` and `FixWallGran::granular` (`Setting::pair`, `Setting::wall`).
#[derive(Clone, Copy)]
pub struct Setting {
    pub kinds: Kinds,
    pub layout: HistoryLayout,
    pub history_update: bool,
    pub dt: f64,
    /// The 2 pi of JKR's force (`TWO_PI` for pairs, `WALL_TWO_PI` for walls).
    pub two_pi: f64,
    /// DMT's critical force reads LAMMPS's unset cohesion, 0 (pairs), instead of the model's (walls).
    pub dmt_unset_cohesion: bool,
}

impl Setting {
    /// A pair's: pair_granular.cpp's 2 pi and its unset DMT cohesion.
    pub fn pair(kinds: Kinds, layout: HistoryLayout, history_update: bool, dt: f64) -> Setting {
        Setting { kinds, layout, history_update, dt, two_pi: TWO_PI, dmt_unset_cohesion: true }
    }

    /// A wall's: fix_wall_gran.cpp's shortened 2 pi, and the model's DMT cohesion (LAMMPS's read there is of
    /// whatever the stack held).
    pub fn wall(kinds: Kinds, layout: HistoryLayout, history_update: bool, dt: f64) -> Setting {
        Setting { kinds, layout, history_update, dt, two_pi: WALL_TWO_PI, dmt_unset_cohesion: false }
    }
}

impl Coeffs<f64> {
    /// One model's coefficients as the law reads them.
    #[inline(always)]
    pub fn of(c: &ContactModel) -> Coeffs<f64> {
        Coeffs { kn: c.kn, eta_n: c.eta_n, coh: c.coh, kt: c.kt, x_gamma_t: c.x_gamma_t, mu: c.mu, roll: c.roll, twist: c.twist, limit_damping: c.limit_damping }
    }
}

#[inline(always)]
fn norm3<R: Real>(h: &[R; 3]) -> R {
    (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt()
}

/// LAMMPS's history frame rotation (eq. 17 of Luding 2008): when the history has a component along the normal
/// larger than `test` says, it is projected onto the tangent plane and rescaled to its former magnitude.
#[inline(always)]
fn rotate_frame<R: Real>(h: &mut [R; 3], n: &[R; 3], frame: R::Mask, proj: R) {
    if frame.any() {
        let mag = norm3(h);
        let p = [h[0] - proj * n[0], h[1] - proj * n[1], h[2] - proj * n[2]];
        let prjmag = norm3(&p);
        let scalefac = R::select(prjmag.gt(R::splat(0.0)), mag / prjmag, R::splat(0.0));
        for d in 0..3 {
            h[d] = R::select(frame, p[d] * scalefac, h[d]);
        }
    }
}

/// The normal damping sub-model's factor (`damp_normal` of `PairGranular::compute`) from the effective mass, the
/// contact radius and the normal stiffness factor; the pair's `single()` reads it too.
#[inline(always)]
pub(super) fn damp_normal<R: Real>(damping: Damping, meff: R, a: R, knfac: R) -> R {
    match damping {
        Damping::Velocity => R::splat(1.0),
        Damping::MassVelocity => meff,
        Damping::Viscoelastic => a * meff,
        Damping::Tsuji => (meff * knfac).sqrt(),
    }
}

/// LAMMPS's rescaling of a spring-dashpot force `f` (history `h`, dashpot `damp` on velocity `vel`, stiffness `k`)
/// that exceeds its Coulomb limit `crit`: the force is cut to the limit and the history set to what gives it (a
/// displacement, or with `force_history` the elastic force itself); with no history to rescale the force is 0.
/// The tangential and the rolling resistance of `PairGranular::compute` share it, operation for operation.
#[inline(always)]
fn coulomb_cap<R: Real>(h: &mut [R; 3], f: &mut [R; 3], crit: R, damp: R, vel: &[R; 3], k: R, force_history: bool) {
    let fm = norm3(f);
    let sliding = fm.gt(crit);
    if sliding.any() {
        let zero = R::splat(0.0);
        let has = norm3(h).ne(zero);
        let reset = sliding.and(has);
        let cut = sliding.and_not(has);
        let inv_k = R::splat(-1.0) / k;
        let ratio = crit / fm;
        for d in 0..3 {
            let back = if force_history { crit * f[d] / fm + damp * vel[d] } else { inv_k * (crit * f[d] / fm + damp * vel[d]) };
            h[d] = R::select(reset, back, h[d]);
            f[d] = R::select(cut, zero, R::select(reset, f[d] * ratio, f[d]));
        }
    }
}

/// The contact law of `pair_style granular` for one touching contact (or four).
#[inline(always)]
pub fn granular<R: Real, K: KindsAt>(s: &Setting, c: &Coeffs<R>, g: &Geometry<R>, h: &mut Hist<R>) -> LawOut<R> {
    let k = match K::KINDS {
        Some(k) => k,
        None => s.kinds,
    };
    let zero = R::splat(0.0);
    let [delx, dely, delz] = g.del;
    let r = g.rsq.sqrt();
    let rinv = R::splat(1.0) / r;
    let nx = delx * rinv;
    let ny = dely * rinv;
    let nz = delz * rinv;
    let n = [nx, ny, nz];
    let [vr1, vr2, vr3] = g.vr;
    let vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
    let vn1 = nx * vnnr;
    let vn2 = ny * vnnr;
    let vn3 = nz * vnnr;
    let meff = g.meff;
    let delta = g.radsum - r;
    let reff = g.reff;
    // The contact radius a = sqrt(delta R_eff): only where a sub-model reads it (the same value where it does).
    let needs_a = k.normal != Normal::Hooke || k.damping == Damping::Viscoelastic || k.tangential.mindlin() || k.twisting == Twisting::Marshall;
    let (a, knfac, fne);
    match k.normal {
        Normal::Jkr => {
            let dr = delta * reff;
            let e = c.kn * R::splat(0.75);
            let r2 = reff * reff;
            let coh = c.coh;
            let dr2 = dr * dr;
            let t0 = coh * coh * r2 * r2 * e;
            let t1 = R::splat(PI27SQ) * t0;
            let t2 = R::splat(8.0) * dr * dr2 * e * e * e;
            let t3 = R::splat(4.0) * dr2 * e;
            let sqrt1 = (t0 * (t1 + R::splat(2.0) * t2)).max0();
            let t4 = (t1 + t2 + R::splat(THREEROOT3 * PI) * sqrt1.sqrt()).cbrt();
            let t5 = t3 / t4 + t4 / e;
            let sqrt2 = (R::splat(2.0) * dr + t5).max0();
            let t6 = sqrt2.sqrt();
            let sqrt3 = (R::splat(4.0) * dr - t5 + R::splat(SIXROOT6) * coh * R::splat(PI) * r2 / (e * t6)).max0();
            let aa = R::splat(INVROOT6) * (t6 + sqrt3.sqrt());
            let a2 = aa * aa;
            knfac = c.kn * aa;
            fne = knfac * a2 / reff - R::splat(s.two_pi) * a2 * (R::splat(4.0) * coh * e / (R::splat(PI) * aa)).sqrt();
            a = aa;
        }
        _ => {
            let aa = if needs_a { (delta * reff).sqrt() } else { zero };
            let mut kf = c.kn;
            let mut f = kf * delta;
            if k.normal != Normal::Hooke {
                f = f * aa;
                kf = kf * aa;
            }
            if k.normal == Normal::Dmt {
                f = f - R::splat(4.0 * PI) * c.coh * reff;
            }
            knfac = kf;
            fne = f;
            a = aa;
        }
    }
    let damp_normal_prefactor = c.eta_n * damp_normal(k.damping, meff, a, knfac);
    let fdamp = -damp_normal_prefactor * vnnr;
    let mut fntot = fne + fdamp;
    fntot = R::select(c.limit_damping.and(fntot.lt(zero)), zero, fntot);
    let vt1 = vr1 - vn1;
    let vt2 = vr2 - vn2;
    let vt3 = vr3 - vn3;
    let [wr1, wr2, wr3] = g.wr;
    let vtr1 = vt1 - (nz * wr2 - ny * wr3);
    let vtr2 = vt2 - (nx * wr3 - nz * wr1);
    let vtr3 = vt3 - (ny * wr1 - nx * wr2);
    let vtr = [vtr1, vtr2, vtr3];
    let fncrit = match k.normal {
        Normal::Jkr => (fne + R::splat(2.0) * (R::splat(3.0 * PI) * c.coh * reff)).abs(),
        // LAMMPS 29Sep2021 quirk, reproduced: DMT's pull-off force here reads the local `coh`, which only the JKR
        // branch assigns, so in a scene without JKR pairs it is 0 as Debian's build runs it (measured:
        // tests/contact_models_lmp.rs, `dmt_mindlin`), and the critical force is |Fne|. (With JKR pairs in the same
        // scene LAMMPS would read the last JKR pair's cohesion; sablier does not follow that.) `FixWallGran::granular`
        // has the same unset read, but there the value is whatever the stack held (measured: neither 0 nor the
        // cohesion), so walls use the documented cohesion and the interpreter says that lmp will differ.
        Normal::Dmt => (fne + R::splat(2.0) * (R::splat(4.0 * PI) * (if s.dmt_unset_cohesion { zero } else { c.coh }) * reff)).abs(),
        _ => fntot.abs(),
    };
    let fscrit = c.mu * fncrit;
    let mut k_t = c.kt;
    let damp_t = c.x_gamma_t * damp_normal_prefactor;
    let mut fs = [zero; 3];
    if s.layout.tangential {
        let tk = k.tangential;
        let hh = &mut h.t;
        if tk.mindlin() {
            k_t = k_t * a;
        }
        if tk.rescale() {
            // On unloading, the shear history shrinks with the contact radius.
            let unload = a.lt(h.a_last);
            if unload.any() {
                let factor = a / h.a_last;
                for d in 0..3 {
                    hh[d] = R::select(unload, hh[d] * factor, hh[d]);
                }
            }
        }
        if s.history_update {
            let rsht = hh[0] * nx + hh[1] * ny + hh[2] * nz;
            // LAMMPS tests the force histories without the stiffness, every other kind with it (a
            // linear_nohistory pair in a history scene included: its kt is 0, so its frame never turns).
            let frame = if matches!(tk, Tangential::MindlinForce | Tangential::MindlinRescaleForce) { rsht.abs().gt(R::splat(EPSILON) * fscrit) } else { (rsht.abs() * k_t).gt(R::splat(EPSILON) * fscrit) };
            rotate_frame(hh, &n, frame, rsht);
            let dt = R::splat(s.dt);
            if tk.force_history() {
                for d in 0..3 {
                    hh[d] = hh[d] - k_t * vtr[d] * dt;
                }
            } else {
                for d in 0..3 {
                    hh[d] = hh[d] + vtr[d] * dt;
                }
            }
            if tk.rescale() {
                h.a_last = a;
            }
        }
        let nk_t = -k_t;
        for d in 0..3 {
            fs[d] = if tk.force_history() { hh[d] - damp_t * vtr[d] } else { nk_t * hh[d] - damp_t * vtr[d] };
        }
        coulomb_cap(hh, &mut fs, fscrit, damp_t, &vtr, k_t, tk.force_history());
    } else {
        // Classic gran/hooke: a dashpot capped by Coulomb's limit, no history.
        let vrel = norm3(&vtr);
        let fsd = damp_t * vrel;
        let moving = vrel.ne(zero);
        // MIN(Fscrit, fs) of LAMMPS: `fscrit < fsd ? fscrit : fsd`.
        let capped = R::select(fscrit.lt(fsd), fscrit, fsd);
        let ft = R::select(moving, capped / vrel, zero);
        for d in 0..3 {
            fs[d] = -ft * vtr[d];
        }
    }
    let [relrot1, relrot2, relrot3] = g.relrot;
    let mut fr = [zero; 3];
    if k.rolling == Rolling::Sds {
        let vrl = [reff * (relrot2 * nz - relrot3 * ny), reff * (relrot3 * nx - relrot1 * nz), reff * (relrot1 * ny - relrot2 * nx)];
        let [k_roll, damp_roll, mu_roll] = c.roll;
        let frcrit = mu_roll * fncrit;
        let hr = &mut h.roll;
        if s.history_update {
            let rolldotn = hr[0] * nx + hr[1] * ny + hr[2] * nz;
            let frame = (rolldotn.abs() * k_roll).gt(R::splat(EPSILON) * frcrit);
            rotate_frame(hr, &n, frame, rolldotn);
            let dt = R::splat(s.dt);
            for d in 0..3 {
                hr[d] = hr[d] + vrl[d] * dt;
            }
        }
        let nk = -k_roll;
        for d in 0..3 {
            fr[d] = nk * hr[d] - damp_roll * vrl[d];
        }
        coulomb_cap(hr, &mut fr, frcrit, damp_roll, &vrl, k_roll, false);
    }
    let mut twist = [zero; 3];
    if k.twisting != Twisting::None {
        let magtwist = relrot1 * nx + relrot2 * ny + relrot3 * nz;
        let (k_twist, damp_twist, mu_twist) = match k.twisting {
            Twisting::Marshall => (R::splat(0.5) * k_t * a * a, R::splat(0.5) * damp_t * a * a, R::splat(TWOTHIRDS) * a * c.mu),
            _ => (c.twist[0], c.twist[1], c.twist[2]),
        };
        if s.history_update {
            h.twist = h.twist + magtwist * R::splat(s.dt);
        }
        let mut magtortwist = -k_twist * h.twist - damp_twist * magtwist;
        // (magtwist > 0) - (magtwist < 0) of LAMMPS, as a double.
        let one = R::splat(1.0);
        let signtwist = R::select(magtwist.gt(zero), one, zero) - R::select(magtwist.lt(zero), one, zero);
        let mtcrit = mu_twist * fncrit;
        let over = magtortwist.abs().gt(mtcrit);
        if over.any() {
            h.twist = R::select(over, one / k_twist * (mtcrit * signtwist - damp_twist * magtwist), h.twist);
            magtortwist = R::select(over, -mtcrit * signtwist, magtortwist);
        }
        twist = [magtortwist * nx, magtortwist * ny, magtortwist * nz];
    }
    let [fs1, fs2, fs3] = fs;
    let f = [nx * fntot + fs1, ny * fntot + fs2, nz * fntot + fs3];
    let tor = [ny * fs3 - nz * fs2, nz * fs1 - nx * fs3, nx * fs2 - ny * fs1];
    let roll = if k.rolling == Rolling::Sds { [reff * (ny * fr[2] - nz * fr[1]), reff * (nz * fr[0] - nx * fr[2]), reff * (nx * fr[1] - ny * fr[0])] } else { [zero; 3] };
    LawOut { f, tor, delta, twist, roll }
}

/// The classic pair styles `gran/hooke`, `gran/hooke/history`, `gran/hertz/history` and the `fix wall/gran`
/// laws of the same names: another operation order than `granular`'s (the normal force per unit distance
/// `ccel`, the separation vector unnormalised), written once for pairs and walls (`PairGranHookeHistory::compute`,
/// `FixWallGran::hooke_history` ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Classic {
    Hooke,
    HookeHistory,
    HertzHistory,
}

impl Classic {
    pub fn name(self) -> &'static str {
        match self {
            Classic::Hooke => "hooke",
            Classic::HookeHistory => "hooke/history",
            Classic::HertzHistory => "hertz/history",
        }
    }

    pub fn from_name(s: &str) -> Option<Classic> {
        [Classic::Hooke, Classic::HookeHistory, Classic::HertzHistory].into_iter().find(|c| c.name() == s)
    }

    pub fn keeps_history(self) -> bool {
        self != Classic::Hooke
    }
}

/// The coefficients of a classic law, as its settings store them: `kt` NULL is 2/7 kn, `gammat` NULL is half
/// gamman, and `dampflag 0` zeroes gammat.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ClassicCoeffs {
    pub kn: f64,
    pub kt: f64,
    pub gamman: f64,
    pub gammat: f64,
    pub xmu: f64,
    pub dampflag: bool,
    pub limit_damping: bool,
}

/// How the Hertzian factor sqrt(overlap R_eff) is formed: a pair's `(radsum - r) radi radj / radsum`, a flat
/// wall's `(radius - r) radius`, a curved one's `(radius - r) radius rwall / (rwall + radius)`.
#[derive(Clone, Copy)]
pub enum HertzArm {
    Pair { radi: f64, radj: f64 },
    Wall { radius: f64, rwall: f64 },
}

/// What a classic law reads: the separation, the contact distance (radsum, or a wall's radius), the relative
/// velocity, radi omega_i + radj omega_j (a wall: radius omega), the effective mass.
#[derive(Clone, Copy)]
pub struct ClassicGeometry {
    pub del: [f64; 3],
    pub rsq: f64,
    pub radsum: f64,
    pub vr: [f64; 3],
    pub wr: [f64; 3],
    pub meff: f64,
    pub arm: HertzArm,
}

/// The force on i and the torque term before the lever arm (`tor`, multiplied by radi / radj or the wall's
/// radius and subtracted).
pub struct ClassicOut {
    pub f: [f64; 3],
    pub tor: [f64; 3],
}

/// One touching contact of a classic law; `shear` is its history (unused by `Hooke`).
pub fn classic(kind: Classic, c: &ClassicCoeffs, g: &ClassicGeometry, shear: &mut [f64; 3], dt: f64, history_update: bool) -> ClassicOut {
    let [delx, dely, delz] = g.del;
    let rsq = g.rsq;
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / rsq;
    let [vr1, vr2, vr3] = g.vr;
    let vnnr = vr1 * delx + vr2 * dely + vr3 * delz;
    // `FixWallGran::hertz_history` divides by rsq where every other classic law multiplies by 1/rsq (reproduced).
    let (vn1, vn2, vn3) = match (kind, g.arm) {
        (Classic::HertzHistory, HertzArm::Wall { .. }) => (delx * vnnr / rsq, dely * vnnr / rsq, delz * vnnr / rsq),
        _ => (delx * vnnr * rsqinv, dely * vnnr * rsqinv, delz * vnnr * rsqinv),
    };
    let vt1 = vr1 - vn1;
    let vt2 = vr2 - vn2;
    let vt3 = vr3 - vn3;
    let wr1 = g.wr[0] * rinv;
    let wr2 = g.wr[1] * rinv;
    let wr3 = g.wr[2] * rinv;
    let meff = g.meff;
    let damp = meff * c.gamman * vnnr * rsqinv;
    let mut ccel = c.kn * (g.radsum - r) * rinv - damp;
    let mut polyhertz = 1.0;
    if kind == Classic::HertzHistory {
        polyhertz = match g.arm {
            HertzArm::Pair { radi, radj } => ((g.radsum - r) * radi * radj / g.radsum).sqrt(),
            HertzArm::Wall { radius, rwall } if rwall == 0.0 => ((radius - r) * radius).sqrt(),
            HertzArm::Wall { radius, rwall } => ((radius - r) * radius * rwall / (rwall + radius)).sqrt(),
        };
        ccel *= polyhertz;
    }
    if c.limit_damping && ccel < 0.0 {
        ccel = 0.0;
    }
    let vtr1 = vt1 - (delz * wr2 - dely * wr3);
    let vtr2 = vt2 - (delx * wr3 - delz * wr1);
    let vtr3 = vt3 - (dely * wr1 - delx * wr2);
    let (kt, gammat) = (c.kt, c.gammat);
    let (fs1, fs2, fs3);
    if kind == Classic::Hooke {
        let vrel = (vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3).sqrt();
        let fnn = c.xmu * (ccel * r).abs();
        let fs = meff * gammat * vrel;
        // MIN(fn, fs) of LAMMPS: `fn < fs ? fn : fs`.
        let ft = if vrel != 0.0 { (if fnn < fs { fnn } else { fs }) / vrel } else { 0.0 };
        fs1 = -ft * vtr1;
        fs2 = -ft * vtr2;
        fs3 = -ft * vtr3;
    } else {
        let h = shear;
        if history_update {
            h[0] += vtr1 * dt;
            h[1] += vtr2 * dt;
            h[2] += vtr3 * dt;
        }
        let shrmag = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        let mut rsht = h[0] * delx + h[1] * dely + h[2] * delz;
        rsht *= rsqinv;
        if history_update {
            h[0] -= rsht * delx;
            h[1] -= rsht * dely;
            h[2] -= rsht * delz;
        }
        let (mut a1, mut a2, mut a3) = if kind == Classic::HertzHistory {
            (-polyhertz * (kt * h[0] + meff * gammat * vtr1), -polyhertz * (kt * h[1] + meff * gammat * vtr2), -polyhertz * (kt * h[2] + meff * gammat * vtr3))
        } else {
            (-(kt * h[0] + meff * gammat * vtr1), -(kt * h[1] + meff * gammat * vtr2), -(kt * h[2] + meff * gammat * vtr3))
        };
        let fs = (a1 * a1 + a2 * a2 + a3 * a3).sqrt();
        let fnn = c.xmu * (ccel * r).abs();
        if fs > fnn {
            if shrmag != 0.0 {
                h[0] = (fnn / fs) * (h[0] + meff * gammat * vtr1 / kt) - meff * gammat * vtr1 / kt;
                h[1] = (fnn / fs) * (h[1] + meff * gammat * vtr2 / kt) - meff * gammat * vtr2 / kt;
                h[2] = (fnn / fs) * (h[2] + meff * gammat * vtr3 / kt) - meff * gammat * vtr3 / kt;
                a1 *= fnn / fs;
                a2 *= fnn / fs;
                a3 *= fnn / fs;
            } else {
                a1 = 0.0;
                a2 = 0.0;
                a3 = 0.0;
            }
        }
        fs1 = a1;
        fs2 = a2;
        fs3 = a3;
    }
    ClassicOut {
        f: [delx * ccel + fs1, dely * ccel + fs2, delz * ccel + fs3],
        tor: [rinv * (dely * fs3 - delz * fs2), rinv * (delz * fs1 - delx * fs3), rinv * (delx * fs2 - dely * fs1)],
    }
}
