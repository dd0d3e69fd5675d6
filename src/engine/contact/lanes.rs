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
//! `L4` wraps one AVX register and each operation is one AVX instruction (core::arch intrinsics). A plain
//! `[f64; 4]` with element-wise loops, left to LLVM's vectoriser inside an AVX2 function, came out mostly two-wide
//! and scalar (19 of 617 arithmetic instructions were 256-bit). SIMD crates (`wide`) pick their instruction set
//! when they are compiled, not at run time, so they would need the whole program built for AVX2; this way the
//! binary still runs, on the scalar kernel, on a processor without it.

use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

use super::granular::{ContactOut, Packed};

// SAFETY (the whole module): every operation below is an AVX instruction. The module is compiled on x86_64 only
// and its one entry point, `contacts4`, is called only from `PairGranular::contacts_avx2`, which is itself
// called only after `is_x86_feature_detected!("avx2")` said yes; everything here is `inline(always)` into it.

/// Four doubles, one per pair, in one AVX register.
#[derive(Clone, Copy, Debug)]
pub(super) struct L4(__m256d);

/// Four lane conditions: all ones or all zeros per lane, as AVX comparisons produce them.
#[derive(Clone, Copy, Debug)]
pub(super) struct M4(__m256d);

impl L4 {
    #[inline(always)]
    pub fn splat(v: f64) -> L4 {
        L4(unsafe { _mm256_set1_pd(v) })
    }
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> f64) -> L4 {
        let (a, b, c, d) = (f(0), f(1), f(2), f(3));
        L4(unsafe { _mm256_setr_pd(a, b, c, d) })
    }
    #[inline(always)]
    pub fn to_array(self) -> [f64; 4] {
        let mut out = [0.0; 4];
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
        out
    }
    /// Correctly rounded, as `f64::sqrt`.
    #[inline(always)]
    fn sqrt(self) -> L4 {
        L4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    /// Clears the sign bit, as `f64::abs`.
    #[inline(always)]
    fn abs(self) -> L4 {
        L4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    /// `>` of f64: false when either is NaN (ordered, quiet).
    #[inline(always)]
    fn gt(self, o: L4) -> M4 {
        M4(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) })
    }
    /// `<` of f64: false when either is NaN.
    #[inline(always)]
    fn lt(self, o: L4) -> M4 {
        M4(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0) })
    }
    /// `!=` of f64: true when either is NaN (unordered).
    #[inline(always)]
    fn ne(self, o: L4) -> M4 {
        M4(unsafe { _mm256_cmp_pd::<_CMP_NEQ_UQ>(self.0, o.0) })
    }
}

impl M4 {
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> bool) -> M4 {
        let m = |b: bool| if b { f64::from_bits(u64::MAX) } else { 0.0 };
        let (a, b, c, d) = (m(f(0)), m(f(1)), m(f(2)), m(f(3)));
        M4(unsafe { _mm256_setr_pd(a, b, c, d) })
    }
    #[inline(always)]
    fn any(self) -> bool {
        unsafe { _mm256_movemask_pd(self.0) != 0 }
    }
    #[inline(always)]
    fn and(self, o: M4) -> M4 {
        M4(unsafe { _mm256_and_pd(self.0, o.0) })
    }
    /// This and not `o`.
    #[inline(always)]
    fn and_not(self, o: M4) -> M4 {
        M4(unsafe { _mm256_andnot_pd(o.0, self.0) })
    }
    /// `a` where the condition holds, else `b`.
    #[inline(always)]
    fn select(self, a: L4, b: L4) -> L4 {
        L4(unsafe { _mm256_blendv_pd(b.0, a.0, self.0) })
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $intr:ident) => {
        impl $tr for L4 {
            type Output = L4;
            /// One correctly rounded IEEE operation per lane, as the scalar operator.
            #[inline(always)]
            fn $f(self, o: L4) -> L4 {
                L4(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}
lanewise!(Add, add, _mm256_add_pd);
lanewise!(Sub, sub, _mm256_sub_pd);
lanewise!(Mul, mul, _mm256_mul_pd);
lanewise!(Div, div, _mm256_div_pd);

impl Neg for L4 {
    type Output = L4;
    /// Flips the sign bit, as the scalar `-`.
    #[inline(always)]
    fn neg(self) -> L4 {
        L4(unsafe { _mm256_xor_pd(_mm256_set1_pd(-0.0), self.0) })
    }
}

/// The transpose of four rows: lane l of output d is element d of row l.
#[inline(always)]
unsafe fn transpose(r0: __m256d, r1: __m256d, r2: __m256d, r3: __m256d) -> [__m256d; 4] {
    let t0 = _mm256_unpacklo_pd(r0, r1); // r0.0 r1.0 r0.2 r1.2
    let t1 = _mm256_unpackhi_pd(r0, r1); // r0.1 r1.1 r0.3 r1.3
    let t2 = _mm256_unpacklo_pd(r2, r3);
    let t3 = _mm256_unpackhi_pd(r2, r3);
    [
        _mm256_permute2f128_pd::<0x20>(t0, t2),
        _mm256_permute2f128_pd::<0x20>(t1, t3),
        _mm256_permute2f128_pd::<0x31>(t0, t2),
        _mm256_permute2f128_pd::<0x31>(t1, t3),
    ]
}

/// The image shift table as packed rows (sx, sy, sz, -0): added to a packed row it shifts the position and
/// leaves the radius as it is (r + -0 is r for every r). 32 rows, so a 5-bit index needs no bounds check.
pub(super) fn shift_rows(shifts: &[crate::engine::Vec3; 27]) -> [Packed; 32] {
    let mut rows = [Packed([0.0, 0.0, 0.0, -0.0]); 32];
    for (r, v) in rows.iter_mut().zip(shifts.iter()) {
        *r = Packed([v[0], v[1], v[2], -0.0]);
    }
    rows
}

/// Positions and radii of four atoms from their packed rows (`packed[idx[l]]` plus `shift[l]`, a row of
/// `shift_rows`): x, y, z lanes and the radius lane.
///
/// # Safety
/// AVX; every `idx[l]` must index `packed`.
#[inline(always)]
pub(super) unsafe fn packed4(packed: &[Packed], idx: &[usize; 4], shift: Option<[&Packed; 4]>) -> ([L4; 3], L4) {
    let t = rows4(packed, idx, shift);
    ([L4(t[0]), L4(t[1]), L4(t[2])], L4(t[3]))
}

/// `packed4` as raw registers (x, y, z, radius lanes), for the separation sweep.
///
/// # Safety
/// AVX; every `idx[l]` must index `packed`.
#[inline(always)]
pub(super) unsafe fn rows4(packed: &[Packed], idx: &[usize; 4], shift: Option<[&Packed; 4]>) -> [__m256d; 4] {
    let row = |l: usize| {
        debug_assert!(idx[l] < packed.len());
        let r = _mm256_load_pd(packed.as_ptr().add(idx[l]) as *const f64);
        match shift {
            Some(s) => _mm256_add_pd(r, _mm256_load_pd(s[l].0.as_ptr())),
            None => r,
        }
    };
    transpose(row(0), row(1), row(2), row(3))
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
    let (v1, v2, v3) = (delx * fx, dely * fy, delz * fz);
    // One by one, not with `array::map`: its closure is compiled without AVX and would call the store.
    let (fx, fy, fz) = (fx.to_array(), fy.to_array(), fz.to_array());
    let (v1, v2, v3) = (v1.to_array(), v2.to_array(), v3.to_array());
    let (ti1, ti2, ti3) = (ti1.to_array(), ti2.to_array(), ti3.to_array());
    let (tj1, tj2, tj3) = (tj1.to_array(), tj2.to_array(), tj3.to_array());
    let (h0, h1, h2) = (h0.to_array(), h1.to_array(), h2.to_array());
    let lane = |l: usize| ContactOut {
        f: [fx[l], fy[l], fz[l]],
        ti: [ti1[l], ti2[l], ti3[l]],
        tj: [tj1[l], tj2[l], tj3[l]],
        virial: [v1[l], v2[l], v3[l]],
    };
    let hist = |l: usize| [h0[l], h1[l], h2[l]];
    ([lane(0), lane(1), lane(2), lane(3)], [hist(0), hist(1), hist(2), hist(3)])
}
