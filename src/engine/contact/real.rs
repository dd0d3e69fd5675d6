//! The number type the contact law is written over: `f64` for one contact, a four-lane register
//! (`lanes::L4`) for four. No LAMMPS counterpart: it lets one source (`law.rs`) serve both kernels.
//!
//! Every operation is one correctly rounded IEEE operation per lane (Rust never fuses a multiply and an add;
//! square root and division are correctly rounded in every width), so a lane computes the bits the scalar
//! kernel computes. A branch of the law is written as `if cond.any() { … select … }`: for `f64` that is the
//! plain branch (the select picks the computed value), for lanes every lane computes both alternatives and the
//! select keeps the right one (a discarded lane may hold inf or NaN, e.g. 0/0 in a rejected rotation).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A per-lane condition (`bool` for one contact).
pub trait Mask: Copy {
    /// True when the condition holds in some lane (the scalar value itself).
    fn any(self) -> bool;
    fn and(self, o: Self) -> Self;
    /// This and not `o`.
    fn and_not(self, o: Self) -> Self;
}

/// The arithmetic of the contact law.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    type Mask: Mask;
    fn splat(v: f64) -> Self;
    fn sqrt(self) -> Self;
    /// C's `cbrt` in every lane (LAMMPS's JKR contact radius): `engine::libm::cbrt`, not Rust's.
    fn cbrt(self) -> Self;
    /// Clears the sign bit, as C's `fabs`.
    fn abs(self) -> Self;
    /// `>`: false when either is NaN.
    fn gt(self, o: Self) -> Self::Mask;
    /// `<`: false when either is NaN.
    fn lt(self, o: Self) -> Self::Mask;
    /// `!=`: true when either is NaN.
    fn ne(self, o: Self) -> Self::Mask;
    /// `a` where the condition holds, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;

    /// LAMMPS's `MAX(0, x)` macro, `0 > x ? 0 : x` (so NaN stays NaN).
    #[inline(always)]
    fn max0(self) -> Self {
        let z = Self::splat(0.0);
        Self::select(z.gt(self), z, self)
    }
}

impl Mask for bool {
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
    #[inline(always)]
    fn and(self, o: bool) -> bool {
        self & o
    }
    #[inline(always)]
    fn and_not(self, o: bool) -> bool {
        self & !o
    }
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn cbrt(self) -> f64 {
        crate::engine::libm::cbrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    #[allow(clippy::float_cmp)]
    fn gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    #[allow(clippy::float_cmp)]
    fn ne(self, o: f64) -> bool {
        self != o
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
}
