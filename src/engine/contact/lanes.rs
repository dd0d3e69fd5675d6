//! Four touching pairs at once: the contact law of `granular.rs` for the thesis' models (Hooke, `velocity` or
//! `mass_velocity` damping, `linear_history` on every pair) on four-wide lanes.
//!
//! Why: the scalar kernel is bound by latency, not by arithmetic. Each contact is one long chain through four
//! square roots and three divisions (the separation, the history's frame rotation, the Coulomb test), and the
//! processor overlaps too few consecutive pairs to hide it (callgrind/perf: a quarter of the samples sit on
//! the instructions waiting for those results). Four pairs side by side run four chains in one.
//!
//! Each lane performs exactly the IEEE operations of `PairGranular::touching_contact` in the same order (Rust
//! never fuses a multiply and an add, and square root and division are correctly rounded in every width), and
//! each branch becomes a select between fully computed alternatives, so every lane's result has the same bits
//! as the scalar kernel's, and so as LAMMPS's. A lane whose alternative is not taken may compute inf or NaN
//! (0/0 in a rejected rotation); the select discards it.
//!
//! `L4` is a plain `[f64; 4]` with element-wise operations; compiled inside a function with AVX2 enabled
//! (`granular.rs` picks it at run time) LLVM turns each into one 256-bit instruction, elsewhere into two SSE2
//! ones. No SIMD crate is needed for that, and the code is the same on every machine.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::granular::{ContactOut, Damping, PairCoeff};

/// Four doubles, one per pair.
#[derive(Clone, Copy, Debug)]
#[repr(align(32))]
pub(super) struct L4(pub [f64; 4]);

/// Four lane conditions.
#[derive(Clone, Copy, Debug)]
pub(super) struct M4([bool; 4]);

impl L4 {
    #[inline(always)]
    pub fn splat(v: f64) -> L4 {
        L4([v; 4])
    }
    // Every lane operation is written out element by element (no `array::map` or `from_fn`, whose closures
    // LLVM does not always inline, and then cannot vectorise).
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> f64) -> L4 {
        L4([f(0), f(1), f(2), f(3)])
    }
    #[inline(always)]
    fn sqrt(self) -> L4 {
        let a = self.0;
        L4([a[0].sqrt(), a[1].sqrt(), a[2].sqrt(), a[3].sqrt()])
    }
    #[inline(always)]
    fn abs(self) -> L4 {
        let a = self.0;
        L4([a[0].abs(), a[1].abs(), a[2].abs(), a[3].abs()])
    }
    #[inline(always)]
    fn gt(self, o: L4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([a[0] > b[0], a[1] > b[1], a[2] > b[2], a[3] > b[3]])
    }
    #[inline(always)]
    fn lt(self, o: L4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([a[0] < b[0], a[1] < b[1], a[2] < b[2], a[3] < b[3]])
    }
    #[inline(always)]
    fn ne(self, o: L4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([a[0] != b[0], a[1] != b[1], a[2] != b[2], a[3] != b[3]])
    }
}

impl M4 {
    #[inline(always)]
    fn any(self) -> bool {
        let m = self.0;
        m[0] | m[1] | m[2] | m[3]
    }
    #[inline(always)]
    fn and(self, o: M4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([a[0] & b[0], a[1] & b[1], a[2] & b[2], a[3] & b[3]])
    }
    #[inline(always)]
    fn and_not(self, o: M4) -> M4 {
        let (a, b) = (self.0, o.0);
        M4([a[0] & !b[0], a[1] & !b[1], a[2] & !b[2], a[3] & !b[3]])
    }
    /// `a` where the condition holds, else `b`.
    #[inline(always)]
    fn select(self, a: L4, b: L4) -> L4 {
        let (m, a, b) = (self.0, a.0, b.0);
        L4([
            if m[0] { a[0] } else { b[0] },
            if m[1] { a[1] } else { b[1] },
            if m[2] { a[2] } else { b[2] },
            if m[3] { a[3] } else { b[3] },
        ])
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for L4 {
            type Output = L4;
            #[inline(always)]
            fn $f(self, o: L4) -> L4 {
                let (a, b) = (self.0, o.0);
                L4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for L4 {
    type Output = L4;
    #[inline(always)]
    fn neg(self) -> L4 {
        let a = self.0;
        L4([-a[0], -a[1], -a[2], -a[3]])
    }
}

/// Whether the lanes kernel computes a pair with these coefficients (else the scalar kernel does).
pub(super) fn supports(c: &PairCoeff) -> bool {
    matches!(c.damping, Damping::Velocity | Damping::MassVelocity) && c.tangential == super::Tangential::History
}

/// What the four pairs read: per-atom values gathered for i and j, the history, the coefficients.
pub(super) struct Inputs {
    pub xi: [L4; 3],
    pub xj: [L4; 3],
    pub vi: [L4; 3],
    pub vj: [L4; 3],
    pub oi: [L4; 3],
    pub oj: [L4; 3],
    pub radi: L4,
    pub radj: L4,
    pub mi: L4,
    pub mj: L4,
    pub h: [L4; 3],
    pub kn: L4,
    pub eta_n: L4,
    pub kt: L4,
    pub x_gamma_t: L4,
    pub mu: L4,
    /// Lanes whose pair has `damping mass_velocity` (the others have `velocity`).
    pub mass_velocity: M4,
    pub limit_damping: M4,
}

impl M4 {
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> bool) -> M4 {
        M4([f(0), f(1), f(2), f(3)])
    }
}

/// The four contacts: their results and their new history (the caller stores both, in pair order).
#[inline(always)]
pub(super) fn contacts4(a: &Inputs, dt: f64, history_update: bool) -> ([ContactOut; 4], [[f64; 3]; 4]) {
    let delx = a.xi[0] - a.xj[0];
    let dely = a.xi[1] - a.xj[1];
    let delz = a.xi[2] - a.xj[2];
    let rsq = delx * delx + dely * dely + delz * delz;
    let radsum = a.radi + a.radj;
    let r = rsq.sqrt();
    let rinv = L4::splat(1.0) / r;
    let nx = delx * rinv;
    let ny = dely * rinv;
    let nz = delz * rinv;
    let vr1 = a.vi[0] - a.vj[0];
    let vr2 = a.vi[1] - a.vj[1];
    let vr3 = a.vi[2] - a.vj[2];
    let vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
    let vn1 = nx * vnnr;
    let vn2 = ny * vnnr;
    let vn3 = nz * vnnr;
    let meff = a.mi * a.mj / (a.mi + a.mj);
    let delta = radsum - r;
    let fne = a.kn * delta;
    let damp_normal = a.mass_velocity.select(meff, L4::splat(1.0));
    let damp_normal_prefactor = a.eta_n * damp_normal;
    let fdamp = -damp_normal_prefactor * vnnr;
    let mut fntot = fne + fdamp;
    fntot = a.limit_damping.and(fntot.lt(L4::splat(0.0))).select(L4::splat(0.0), fntot);
    let vt1 = vr1 - vn1;
    let vt2 = vr2 - vn2;
    let vt3 = vr3 - vn3;
    let wr1 = a.radi * a.oi[0] + a.radj * a.oj[0];
    let wr2 = a.radi * a.oi[1] + a.radj * a.oj[1];
    let wr3 = a.radi * a.oi[2] + a.radj * a.oj[2];
    let vtr1 = vt1 - (nz * wr2 - ny * wr3);
    let vtr2 = vt2 - (nx * wr3 - nz * wr1);
    let vtr3 = vt3 - (ny * wr1 - nx * wr2);
    let fncrit = fntot.abs();
    let fscrit = a.mu * fncrit;
    let k_t = a.kt;
    let damp_t = a.x_gamma_t * damp_normal_prefactor;
    let [mut h0, mut h1, mut h2] = a.h;
    if history_update {
        let rsht = h0 * nx + h1 * ny + h2 * nz;
        let frame = (rsht.abs() * k_t).gt(L4::splat(1e-10) * fscrit);
        if frame.any() {
            let shrmag = (h0 * h0 + h1 * h1 + h2 * h2).sqrt();
            let p0 = h0 - rsht * nx;
            let p1 = h1 - rsht * ny;
            let p2 = h2 - rsht * nz;
            let prjmag = (p0 * p0 + p1 * p1 + p2 * p2).sqrt();
            let scalefac = prjmag.gt(L4::splat(0.0)).select(shrmag / prjmag, L4::splat(0.0));
            h0 = frame.select(p0 * scalefac, h0);
            h1 = frame.select(p1 * scalefac, h1);
            h2 = frame.select(p2 * scalefac, h2);
        }
        let dtv = L4::splat(dt);
        h0 = h0 + vtr1 * dtv;
        h1 = h1 + vtr2 * dtv;
        h2 = h2 + vtr3 * dtv;
    }
    let nk_t = -k_t;
    let mut a1 = nk_t * h0 - damp_t * vtr1;
    let mut a2 = nk_t * h1 - damp_t * vtr2;
    let mut a3 = nk_t * h2 - damp_t * vtr3;
    let fs = (a1 * a1 + a2 * a2 + a3 * a3).sqrt();
    let sliding = fs.gt(fscrit);
    if sliding.any() {
        let shrmag = (h0 * h0 + h1 * h1 + h2 * h2).sqrt();
        let has = shrmag.ne(L4::splat(0.0));
        let inv_kt = L4::splat(-1.0) / k_t;
        let n0 = inv_kt * (fscrit * a1 / fs + damp_t * vtr1);
        let n1 = inv_kt * (fscrit * a2 / fs + damp_t * vtr2);
        let n2 = inv_kt * (fscrit * a3 / fs + damp_t * vtr3);
        let ratio = fscrit / fs;
        let reset = sliding.and(has);
        let zero = sliding.and_not(has);
        h0 = reset.select(n0, h0);
        h1 = reset.select(n1, h1);
        h2 = reset.select(n2, h2);
        a1 = zero.select(L4::splat(0.0), reset.select(a1 * ratio, a1));
        a2 = zero.select(L4::splat(0.0), reset.select(a2 * ratio, a2));
        a3 = zero.select(L4::splat(0.0), reset.select(a3 * ratio, a3));
    }
    let fx = nx * fntot + a1;
    let fy = ny * fntot + a2;
    let fz = nz * fntot + a3;
    let tor1 = ny * a3 - nz * a2;
    let tor2 = nz * a1 - nx * a3;
    let tor3 = nx * a2 - ny * a1;
    let half = L4::splat(0.5);
    let di = a.radi - half * delta;
    let dj = a.radj - half * delta;
    let (ti1, ti2, ti3) = (di * tor1, di * tor2, di * tor3);
    let (tj1, tj2, tj3) = (dj * tor1, dj * tor2, dj * tor3);
    let vir = delx * fx + dely * fy + delz * fz;
    let lane = |l: usize| ContactOut {
        f: [fx.0[l], fy.0[l], fz.0[l]],
        ti: [ti1.0[l], ti2.0[l], ti3.0[l]],
        tj: [tj1.0[l], tj2.0[l], tj3.0[l]],
        virial: vir.0[l],
    };
    let hist = |l: usize| [h0.0[l], h1.0[l], h2.0[l]];
    ([lane(0), lane(1), lane(2), lane(3)], [hist(0), hist(1), hist(2), hist(3)])
}
