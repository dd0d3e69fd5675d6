//! Four touching pairs at once: the number type (`real::Real`) on which the contact law of `law.rs` runs four
//! pairs side by side, and the gathers that fill it.
//!
//! Why: the scalar kernel is bound by latency, not by arithmetic. Each contact is one long chain through four
//! square roots and three divisions (the separation, the history's frame rotation, the Coulomb test), and the
//! processor overlaps too few consecutive pairs to hide it (callgrind/perf: a quarter of the samples sit on
//! the instructions waiting for those results). Four pairs side by side run four chains in one.
//!
//! The law is one source for both kernels: each lane performs exactly the IEEE operations the `f64` instance
//! performs, in the same order, and each branch is a select between fully computed alternatives (`real.rs`), so
//! every lane's result has the same bits as the scalar kernel's, and so as LAMMPS's.
//!
//! `L4` wraps one AVX register and each operation is one AVX instruction (core::arch intrinsics). A plain
//! `[f64; 4]` with element-wise loops, left to LLVM's vectoriser inside an AVX2 function, came out mostly two-wide
//! and scalar (19 of 617 arithmetic instructions were 256-bit). SIMD crates (`wide`) pick their instruction set
//! when they are compiled, not at run time, so they would need the whole program built for AVX2; this way the
//! binary still runs, on the scalar kernel, on a processor without it.

use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

use super::granular::Packed;
use super::real::{Mask, Real};

// SAFETY (the whole module): every operation below is an AVX instruction. The module is compiled on x86_64 only
// and used only from `PairGranular::contacts_avx2` and the separation sweep, which are called only after
// `is_x86_feature_detected!("avx2")` said yes; everything here is `inline(always)` into them.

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
}

impl M4 {
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> bool) -> M4 {
        let m = |b: bool| if b { f64::from_bits(u64::MAX) } else { 0.0 };
        let (a, b, c, d) = (m(f(0)), m(f(1)), m(f(2)), m(f(3)));
        M4(unsafe { _mm256_setr_pd(a, b, c, d) })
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

impl Mask for M4 {
    #[inline(always)]
    fn any(self) -> bool {
        unsafe { _mm256_movemask_pd(self.0) != 0 }
    }
    #[inline(always)]
    fn and(self, o: M4) -> M4 {
        M4(unsafe { _mm256_and_pd(self.0, o.0) })
    }
    #[inline(always)]
    fn and_not(self, o: M4) -> M4 {
        M4(unsafe { _mm256_andnot_pd(o.0, self.0) })
    }
}

impl Real for L4 {
    type Mask = M4;
    #[inline(always)]
    fn splat(v: f64) -> L4 {
        L4::splat(v)
    }
    /// Correctly rounded, as `f64::sqrt`.
    #[inline(always)]
    fn sqrt(self) -> L4 {
        L4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    /// No AVX instruction: C's cbrt per lane, the bits of the scalar kernel's.
    #[inline(always)]
    fn cbrt(self) -> L4 {
        let a = self.to_array();
        L4::from_fn(|l| crate::engine::libm::cbrt(a[l]))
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
    /// `a` where the condition holds, else `b`.
    #[inline(always)]
    fn select(m: M4, a: L4, b: L4) -> L4 {
        L4(unsafe { _mm256_blendv_pd(b.0, a.0, m.0) })
    }
}
