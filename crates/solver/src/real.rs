//! The scalar the segment solver is written over.
//!
//! The closed-form construction of Section 4 of the paper is evaluated first in `f64`; when its
//! error bounds cannot certify the result (see [`crate::segment`]) it is evaluated again, by the
//! very same generic code, in [`DoubleDouble`](crate::ddouble::DoubleDouble) arithmetic. This trait
//! is the small set of operations that code needs.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// Which arithmetic produced a result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Precision {
    /// `f64`, certified by its error bounds.
    F64,
    /// Double-double, after `f64` could not be certified.
    DoubleDouble,
}

/// A real number type: `f64`, or a double-double.
///
/// Every operation is assumed to be correctly rounded up to a relative error of
/// [`Real::UNIT_ROUNDOFF`]; the error bounds of the solver are built on that figure.
pub trait Real:
    Copy
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// A bound on the relative error of one arithmetic operation (`u` in Higham's notation).
    const UNIT_ROUNDOFF: f64;
    /// Which arithmetic this is, as results report it.
    const PRECISION: Precision;

    /// The exact value of an `f64` (every `f64` is representable).
    fn from_f64(x: f64) -> Self;
    /// The nearest `f64`.
    fn to_f64(self) -> f64;
    /// The square root (of a non-negative number).
    fn sqrt(self) -> Self;
    /// The absolute value.
    fn abs(self) -> Self {
        if self < Self::from_f64(0.0) { -self } else { self }
    }
    /// Whether the value is finite (no NaN, no infinity).
    fn is_finite(self) -> bool {
        self.to_f64().is_finite()
    }
    /// `self * f` for a small integer or other exactly known `f64` factor.
    fn scale(self, f: f64) -> Self {
        self * Self::from_f64(f)
    }
}

impl Real for f64 {
    const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;
    const PRECISION: Precision = Precision::F64;

    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn scale(self, f: f64) -> Self {
        self * f
    }
}

/// Higham's `gamma_n = n u / (1 - n u)`: the bound on the relative error accumulated by `n`
/// rounded operations (Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., Lemma 3.1).
#[inline]
pub fn gamma<T: Real>(n: u32) -> f64 {
    let nu = f64::from(n) * T::UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}
