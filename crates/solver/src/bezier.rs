//! Bézier curves in Bernstein form on `[0, 1]`, for quaternions (`DVec4`) and points (`DVec3`).
//!
//! `b(t) = sum_i P_i binom(n, i) t^i (1 - t)^(n - i)`. Evaluation is by de Casteljau's
//! algorithm (stable for `t` in `[0, 1]`); derivatives by the hodograph
//! `b'(t) = n sum_i (P_{i+1} - P_i) binom(n-1, i) ...`; products of polynomials (needed for the
//! weight `r = ||q||^2` of degree 8) by the Bernstein product rule
//! `(f g)_k = sum_{i+j=k} binom(m,i) binom(n,j) / binom(m+n,k) f_i g_j`.

use core::ops::{Add, Mul, Sub};

/// What a Bézier control point must support.
pub trait Point: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {}
impl<T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>> Point for T {}

/// Pascal's triangle up to degree 10 (the degrees used here: 4, 7, 8, 9).
pub(crate) const PASCAL: [[f64; 11]; 11] = {
    let mut t = [[0.0; 11]; 11];
    let mut n = 0;
    while n < 11 {
        t[n][0] = 1.0;
        let mut k = 1;
        while k <= n {
            t[n][k] = t[n - 1][k - 1] + if k < n { t[n - 1][k] } else { 0.0 };
            k += 1;
        }
        n += 1;
    }
    t
};

/// `binom(n, k)` as `f64`, exact for the small degrees used here.
#[inline]
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    if n < 11 {
        return PASCAL[n][k];
    }
    let k = k.min(n - k);
    let mut r = 1.0;
    for i in 0..k {
        r = r * (n - i) as f64 / (i + 1) as f64;
    }
    r.round()
}

/// The point at `t` by de Casteljau's algorithm.
pub fn eval<P: Point, const N: usize>(p: &[P; N], t: f64) -> P {
    let mut w = *p;
    let s = 1.0 - t;
    for level in 1..N {
        for i in 0..N - level {
            w[i] = w[i] * s + w[i + 1] * t;
        }
    }
    w[0]
}

/// The control points of the derivative (degree one less), as a vector.
pub fn hodograph<P: Point>(p: &[P]) -> Vec<P> {
    let n = p.len() - 1;
    (0..n).map(|i| (p[i + 1] - p[i]) * n as f64).collect()
}

/// Power-basis coefficients `a_k` with `b(t) = sum_k a_k t^k`.
pub fn to_power<P: Point, const N: usize>(p: &[P; N]) -> [P; N] {
    let n = N - 1;
    let mut a = *p;
    for k in 0..N {
        // a_k = binom(n, k) sum_i (-1)^(k-i) binom(k, i) P_i
        let mut acc = p[0] * 0.0;
        for i in 0..=k {
            let sgn = if (k - i) % 2 == 0 { 1.0 } else { -1.0 };
            acc = acc + p[i] * (sgn * binomial(k, i));
        }
        a[k] = acc * binomial(n, k);
    }
    a
}

/// `sum_k a_k x^k` by Horner's rule (the evaluation of [`TwoSidedPower::eval`] on one side).
#[inline(always)]
pub fn horner<P: Point, const N: usize>(a: &[P; N], x: f64) -> P {
    let mut acc = a[N - 1];
    for k in (0..N - 1).rev() {
        acc = acc * x + a[k];
    }
    acc
}

/// `sum_k a_k x^k` and its derivative in `x` by Horner's rule (the evaluation of
/// [`TwoSidedPower::eval_d1`] on one side, before the sign of the side).
#[inline(always)]
pub fn horner_d1<P: Point, const N: usize>(a: &[P; N], x: f64) -> (P, P) {
    let mut p = a[N - 1];
    let mut d = a[N - 1] * 0.0;
    for k in (0..N - 1).rev() {
        d = d * x + p;
        p = p * x + a[k];
    }
    (p, d)
}

/// The `k`-th derivative at `t` of a polynomial given by power-basis coefficients.
pub fn power_derivative<P: Point>(a: &[P], k: usize, t: f64) -> P {
    let n = a.len();
    let mut acc = a[0] * 0.0;
    for i in (k..n).rev() {
        // d^k/dt^k t^i = i!/(i-k)! t^(i-k)
        let mut f = 1.0;
        for m in 0..k {
            f *= (i - m) as f64;
        }
        acc = acc * t + a[i] * f;
    }
    acc
}

/// Raises the degree of a Bézier curve by one: `Q_i = i/(n+1) P_{i-1} + (1 - i/(n+1)) P_i`.
pub fn elevate<P: Point>(p: &[P]) -> Vec<P> {
    let n = p.len() - 1;
    let m = (n + 1) as f64;
    (0..=n + 1)
        .map(|i| {
            let a = i as f64 / m;
            if i == 0 {
                p[0]
            } else if i == n + 1 {
                p[n]
            } else {
                p[i - 1] * a + p[i] * (1.0 - a)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn power_form_agrees_with_de_casteljau() {
        let p = [
            DVec3::new(0.0, 1.0, 2.0),
            DVec3::new(1.0, -1.0, 0.5),
            DVec3::new(2.0, 3.0, 1.0),
            DVec3::new(-1.0, 0.0, 4.0),
        ];
        let a = to_power(&p);
        for &t in &[0.0, 0.3, 0.7, 1.0] {
            let e = eval(&p, t);
            let q = power_derivative(&a, 0, t);
            assert!((e - q).length() < 1e-14);
        }
        // Hodograph at the ends: 3 (P1 - P0) and 3 (P3 - P2).
        assert!((power_derivative(&a, 1, 0.0) - (p[1] - p[0]) * 3.0).length() < 1e-14);
        assert!((power_derivative(&a, 1, 1.0) - (p[3] - p[2]) * 3.0).length() < 1e-14);
    }

    #[test]
    fn elevation_keeps_the_curve() {
        let p = [DVec3::new(0.0, 1.0, 2.0), DVec3::new(1.0, -1.0, 0.5), DVec3::new(2.0, 3.0, 1.0)];
        let q = elevate(&p);
        let q: [DVec3; 4] = q.try_into().unwrap();
        for &t in &[0.0, 0.25, 0.5, 0.9] {
            assert!((eval(&p, t) - eval(&q, t)).length() < 1e-14);
        }
    }
}

/// A polynomial given by two power forms, about `t = 0` and about `t = 1`, each used on its half
/// of `[0, 1]`.
///
/// The power form about 0 is accurate near 0 (its low coefficients are the end derivatives) but
/// loses digits near 1 when the control points are large against the end values, as they are for
/// extreme reparameterisations; about 1 the reverse. Evaluating each half from its own end keeps
/// the error of order `u sum_k |a_k| |t - t_end|^k`, and the values at the knots exact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoSidedPower<P, const N: usize> {
    /// Coefficients in powers of `t`.
    pub at0: [P; N],
    /// Coefficients in powers of `s = 1 - t`.
    pub at1: [P; N],
}

impl<P: Point, const N: usize> TwoSidedPower<P, N> {
    /// From Bézier control points.
    pub fn from_bezier(b: &[P; N]) -> Self {
        let mut rev = *b;
        rev.reverse();
        TwoSidedPower { at0: to_power(b), at1: to_power(&rev) }
    }

    /// The value at `t`.
    #[inline(always)]
    pub fn eval(&self, t: f64) -> P {
        let (a, x) = if t < 0.5 { (&self.at0, t) } else { (&self.at1, 1.0 - t) };
        horner(a, x)
    }

    /// The value and first derivative at `t`.
    #[inline(always)]
    pub fn eval_d1(&self, t: f64) -> (P, P) {
        let (a, x, sign) = if t < 0.5 { (&self.at0, t, 1.0) } else { (&self.at1, 1.0 - t, -1.0) };
        let (p, d) = horner_d1(a, x);
        (p, d * sign)
    }

    /// The `k`-th derivative at `t`.
    pub fn derivative(&self, k: usize, t: f64) -> P {
        if t < 0.5 {
            power_derivative(&self.at0, k, t)
        } else {
            power_derivative(&self.at1, k, 1.0 - t) * if k.is_multiple_of(2) { 1.0 } else { -1.0 }
        }
    }
}

#[cfg(test)]
mod pascal_tests {
    #[test]
    fn pascal_table_is_the_binomials() {
        assert_eq!(super::binomial(8, 4), 70.0);
        assert_eq!(super::binomial(7, 3), 35.0);
        assert_eq!(super::binomial(10, 0), 1.0);
        assert_eq!(super::binomial(4, 5), 0.0);
        assert_eq!(super::binomial(12, 6), 924.0);
    }
}
