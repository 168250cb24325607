//! Running error bounds for polynomial expressions in the coefficients alpha and beta.
//!
//! A polynomial expression written once, generically over [`Ring`], is evaluated twice: in the
//! working precision for its value, and in [`Abs`], where subtraction adds and constants lose
//! their sign, for `C(|x|)` and `C(|x| + dx) - C(|x|)` (`dx` the inputs' error bounds). For a
//! polynomial `c` with the absolute-value polynomial `C`:
//!
//! - `|c(x + d) - c(x)| <= C(|x| + |d|) - C(|x|)` monomial by monomial (data error), and
//! - rounding during the evaluation is below `gamma_m C(|x| + |d|)` for an expression of depth
//!   `m` (Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., §3.1).
//!
//! The evaluation in `Abs` of a nested expression such as `(a - b)(c - d)` yields
//! `(|a| + |b|)(|c| + |d|)`, which bounds the monomials and the intermediate roundings alike.

use crate::real::{Real, gamma};
use core::ops::{Add, Mul, Sub};

/// The operations a polynomial expression needs.
pub trait Ring: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// A constant.
    fn c(x: f64) -> Self;
}

impl<T: Real> Ring for T {
    #[inline(always)]
    fn c(x: f64) -> Self {
        T::from_f64(x)
    }
}

/// A magnitude and its growth: `v = C(|x|)` and `d = C(|x| + dx) - C(|x|)` of an expression's
/// absolute-value polynomial `C`, the difference propagated exactly (no cancellation), so that it
/// stays meaningful when `dx` is far below the `f64` resolution of `v` (the double-double path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Abs {
    /// The absolute-value polynomial at the magnitudes of the inputs.
    pub v: f64,
    /// Its growth when every input grows by its error bound.
    pub d: f64,
}

impl Abs {
    /// An input of value `x` known within `dx`.
    pub fn input(x: f64, dx: f64) -> Self {
        Abs { v: x.abs(), d: dx }
    }

    /// The absolute error bound of a value of working precision `T` whose magnitude is `self`,
    /// computed by an expression of depth `depth` (the number of rounded operations on a path).
    #[inline]
    pub fn error<T: Real>(self, depth: u32) -> f64 {
        self.d * (1.0 + 1e-12) + gamma::<T>(depth) * (self.v + self.d)
    }
}

impl Add for Abs {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Abs { v: self.v + o.v, d: self.d + o.d }
    }
}
impl Sub for Abs {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Abs { v: self.v + o.v, d: self.d + o.d }
    }
}
impl Mul for Abs {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Abs { v: self.v * o.v, d: self.v * o.d + self.d * o.v + self.d * o.d }
    }
}
impl Ring for Abs {
    #[inline(always)]
    fn c(x: f64) -> Self {
        Abs { v: x.abs(), d: 0.0 }
    }
}
