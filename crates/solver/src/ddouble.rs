//! Double-double arithmetic: an unevaluated sum `hi + lo` of two `f64`, about 106 bits.
//!
//! Built from the error-free transformations of Knuth (TwoSum) and Dekker (TwoProduct by
//! splitting, so that no fused multiply-add is needed and the code is the same on every CPU).
//! The addition is `AccurateDWPlusDW` and the multiplication `DWTimesDW1` of Joldes, Muller and
//! Popescu, *Tight and rigorous error bounds for basic building blocks of double-word
//! arithmetic*, ACM TOMS 44 (2017): relative errors below `3u^2` and `7u^2` with `u = 2^-53`.
//! Division is two steps of long division (error below `16 u^2`), the square root one Newton step.
//! [`Real::UNIT_ROUNDOFF`] is set to `2^-100`, a bound that covers every operation here with room.
//!
//! The solver uses this type only where `f64` cannot certify a segment (see [`crate::segment`]),
//! so clarity wins over the last cycle.

use crate::real::Real;
use core::cmp::Ordering;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A double-double number `hi + lo` with `|lo| <= ulp(hi) / 2`.
#[derive(Clone, Copy, Debug, Default)]
pub struct DoubleDouble {
    /// The leading part, the nearest `f64` to the value.
    pub hi: f64,
    /// The trailing part.
    pub lo: f64,
}

/// `a + b = s + e` exactly (Knuth's TwoSum).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// `a + b = s + e` exactly, given `|a| >= |b|` (Dekker's FastTwoSum).
#[inline(always)]
fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let e = b - (s - a);
    (s, e)
}

/// Veltkamp's splitting of `a` into two halves of 26 significant bits.
#[inline(always)]
pub(crate) fn split(a: f64) -> (f64, f64) {
    const FACTOR: f64 = 134_217_729.0; // 2^27 + 1
    let c = FACTOR * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a * b = p + e` exactly (Dekker's TwoProduct), barring overflow and underflow.
#[inline(always)]
pub(crate) fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    (p, e)
}

impl DoubleDouble {
    /// Zero.
    pub const ZERO: Self = Self { hi: 0.0, lo: 0.0 };

    /// The exact sum `a + b` of two `f64`.
    pub fn sum(a: f64, b: f64) -> Self {
        let (hi, lo) = two_sum(a, b);
        Self { hi, lo }
    }

    /// The exact product `a * b` of two `f64`.
    pub fn product(a: f64, b: f64) -> Self {
        let (hi, lo) = two_prod(a, b);
        Self { hi, lo }
    }

    #[inline(always)]
    fn mul_f64(self, b: f64) -> Self {
        let (ch, cl1) = two_prod(self.hi, b);
        let cl3 = cl1 + self.lo * b;
        let (hi, lo) = fast_two_sum(ch, cl3);
        Self { hi, lo }
    }
}

impl PartialEq for DoubleDouble {
    fn eq(&self, other: &Self) -> bool {
        self.hi == other.hi && self.lo == other.lo
    }
}

impl PartialOrd for DoubleDouble {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        match self.hi.partial_cmp(&other.hi) {
            Some(Ordering::Equal) => self.lo.partial_cmp(&other.lo),
            o => o,
        }
    }
}

impl Neg for DoubleDouble {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self { hi: -self.hi, lo: -self.lo }
    }
}

impl Add for DoubleDouble {
    type Output = Self;
    #[inline(always)]
    fn add(self, y: Self) -> Self {
        let (sh, sl) = two_sum(self.hi, y.hi);
        let (th, tl) = two_sum(self.lo, y.lo);
        let c = sl + th;
        let (vh, vl) = fast_two_sum(sh, c);
        let w = tl + vl;
        let (hi, lo) = fast_two_sum(vh, w);
        Self { hi, lo }
    }
}

impl Sub for DoubleDouble {
    type Output = Self;
    #[inline(always)]
    fn sub(self, y: Self) -> Self {
        self + (-y)
    }
}

impl Mul for DoubleDouble {
    type Output = Self;
    #[inline(always)]
    fn mul(self, y: Self) -> Self {
        let (ch, cl1) = two_prod(self.hi, y.hi);
        let tl = self.hi * y.lo + self.lo * y.hi;
        let cl3 = cl1 + tl;
        let (hi, lo) = fast_two_sum(ch, cl3);
        Self { hi, lo }
    }
}

impl Div for DoubleDouble {
    type Output = Self;
    fn div(self, y: Self) -> Self {
        let q1 = self.hi / y.hi;
        let r = self - y.mul_f64(q1);
        let q2 = r.hi / y.hi;
        let r = r - y.mul_f64(q2);
        let q3 = r.hi / y.hi;
        let (hi, lo) = fast_two_sum(q1, q2);
        Self { hi, lo } + Self { hi: q3, lo: 0.0 }
    }
}

impl AddAssign for DoubleDouble {
    fn add_assign(&mut self, y: Self) {
        *self = *self + y;
    }
}
impl SubAssign for DoubleDouble {
    fn sub_assign(&mut self, y: Self) {
        *self = *self - y;
    }
}
impl MulAssign for DoubleDouble {
    fn mul_assign(&mut self, y: Self) {
        *self = *self * y;
    }
}

impl Real for DoubleDouble {
    const UNIT_ROUNDOFF: f64 = 7.888_609_052_210_118e-31; // 2^-100
    const PRECISION: crate::real::Precision = crate::real::Precision::DoubleDouble;

    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
    fn sqrt(self) -> Self {
        if self.hi <= 0.0 {
            return Self::ZERO;
        }
        let s = self.hi.sqrt();
        // One Newton step on s^2 = x, the residual computed in double-double.
        let r = self - Self::product(s, s);
        Self::sum(s, r.hi / (2.0 * s))
    }
    fn abs(self) -> Self {
        if self.hi < 0.0 { -self } else { self }
    }
    fn scale(self, f: f64) -> Self {
        self.mul_f64(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dd(x: f64) -> DoubleDouble {
        DoubleDouble::from_f64(x)
    }

    #[test]
    fn one_third_times_three_is_one_to_106_bits() {
        let third = dd(1.0) / dd(3.0);
        let one = third * dd(3.0);
        let err = (one - dd(1.0)).to_f64().abs();
        assert!(err < 1e-31, "err {err:e}");
    }

    #[test]
    fn recovers_what_f64_loses_in_cancellation() {
        // (1 + 2^-60) - 1 is 0 in f64 but exact in double-double.
        let tiny = 2f64.powi(-60);
        let x = DoubleDouble::sum(1.0, tiny) - dd(1.0);
        assert_eq!(x.to_f64(), tiny);
    }

    #[test]
    fn sqrt_of_two_squared() {
        let s = dd(2.0).sqrt();
        let err = (s * s - dd(2.0)).to_f64().abs();
        assert!(err < 1e-31, "err {err:e}");
    }

    #[test]
    fn exact_products() {
        let a = 1.0 + 2f64.powi(-30);
        let p = DoubleDouble::product(a, a);
        // a^2 = 1 + 2^-29 + 2^-60 exactly.
        assert_eq!(p.hi, 1.0 + 2f64.powi(-29));
        assert_eq!(p.lo, 2f64.powi(-60));
    }
}
