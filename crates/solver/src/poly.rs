//! Real roots of a polynomial of degree at most four whose coefficients carry error bounds.
//!
//! The quartic (21) of the paper has to be solved on data where its leading coefficient
//! vanishes (exactly, on the first segment of Example 1) or is tiny against the others, and where
//! its roots form tight clusters (dense keyframes). Closed forms such as Ferrari's lose the
//! clustered roots; this module isolates the real roots instead, in the manner of C. Yuksel,
//! *High-Performance Polynomial Root Finding for Graphics*, Proc. ACM CGIT 5 (2022): the real
//! roots of `p'` split the line into intervals on which `p` is monotone, each holds at most one
//! root, found by Newton's method safeguarded by bisection. `p'` is solved the same way,
//! recursively, down to a quadratic.
//!
//! # Certificates
//! Each coefficient `c_k` comes with a bound `e_k` on its absolute error. With
//! `E(x) = sum_k e_k |x|^k + gamma_{2n} sum_k |c_k| |x|^k` (data error plus the rounding of
//! Horner's rule, Higham §5.1), the result is *certain* when
//! - the leading coefficient is distinguishable from zero (`|c_n| > e_n`), or exactly zero;
//! - at every critical point `x_c` (a real root of `p'`), `|p(x_c)| > E(x_c)`: no pair of real
//!   roots can appear or vanish under the admissible perturbations;
//! - every root `r` has a radius `E(r) / |p'(r)|` below `rel_tol |r|` and far from any critical
//!   point, so that the linearisation behind that radius holds.
//!
//! Where a result is not certain, the caller evaluates the coefficients in higher precision and
//! asks again.

use crate::real::{Real, gamma};
use arrayvec::ArrayVec;

/// One real root.
#[derive(Clone, Copy, Debug)]
pub struct Root<T> {
    /// The root.
    pub x: T,
    /// A first-order bound on the distance to the exact root of the exact polynomial.
    pub radius: f64,
    /// Whether the root lies within its radius of a critical point (a double root, or a pair
    /// of roots too close to separate in the working precision).
    pub double: bool,
}

/// The real roots of a polynomial, in increasing order.
#[derive(Clone, Debug)]
pub struct Roots<T> {
    /// The roots, increasing.
    pub roots: ArrayVec<Root<T>, 4>,
    /// The degree the roots were computed for, after dropping leading coefficients that vanish
    /// within their error bound.
    pub degree: usize,
    /// Whether the leading coefficient(s) were dropped although not exactly zero: a root may
    /// have been sent beyond the reach of the working precision.
    pub dropped_leading: bool,
    /// Whether every condition listed in the module documentation holds.
    pub certain: bool,
}

/// `p(x)` by Horner's rule, coefficients in increasing powers.
#[inline]
pub fn eval<T: Real>(c: &[T], x: T) -> T {
    horner(c, x)
}

/// `(p(x), p'(x))` by Horner's rule.
#[inline]
pub fn eval_with_derivative<T: Real>(c: &[T], x: T) -> (T, T) {
    horner_with_derivative(c, x)
}

/// Horner's rule, inlined where it is called: on coefficients of a length known at compile time
/// (the quartic (21) and its derivative) the loop unrolls. [`eval`] is the same, its inlining
/// left to the compiler.
#[inline(always)]
fn horner<T: Real>(c: &[T], x: T) -> T {
    let mut acc = T::from_f64(0.0);
    for &ck in c.iter().rev() {
        acc = acc * x + ck;
    }
    acc
}

/// `(p(x), p'(x))` by Horner's rule, inlined where it is called, as [`horner`]
/// ([`eval_with_derivative`] is the same, its inlining left to the compiler).
#[inline(always)]
fn horner_with_derivative<T: Real>(c: &[T], x: T) -> (T, T) {
    let zero = T::from_f64(0.0);
    let mut p = zero;
    let mut dp = zero;
    for &ck in c.iter().rev() {
        dp = dp * x + p;
        p = p * x + ck;
    }
    (p, dp)
}

fn derivative<T: Real>(c: &[T]) -> ArrayVec<T, 5> {
    c.iter().enumerate().skip(1).map(|(k, &ck)| ck.scale(k as f64)).collect()
}

fn same_sign<T: Real>(a: T, b: T) -> bool {
    let z = T::from_f64(0.0);
    (a > z && b > z) || (a < z && b < z)
}

/// A bound on the magnitude of every root (Cauchy): `1 + max_k |c_k / c_n|`.
fn cauchy_bound<T: Real>(c: &[T]) -> f64 {
    let n = c.len() - 1;
    let lead = c[n].to_f64().abs();
    let m = c[..n].iter().map(|v| v.to_f64().abs() / lead).fold(0.0, f64::max);
    (1.0 + m) * (1.0 + 1e-12)
}

/// The root of `p` in `[a, b]` where `p(a)`, `p(b)` differ in sign: Newton's method from
/// `start`, safeguarded by bisection whenever a step would leave the bracket or does not halve
/// the previous step (the rule of `rtsafe`, Press et al., *Numerical Recipes*, §9.4).
///
/// `c` is a slice, or an array whose length the loops then know (see [`real_roots`]).
fn bracketed<T: Real, C: AsRef<[T]> + ?Sized>(c: &C, (a, fa): (T, T), (b, fb): (T, T), start: T) -> T {
    let c = c.as_ref();
    if fa.to_f64() == 0.0 {
        return a;
    }
    if fb.to_f64() == 0.0 {
        return b;
    }
    // Orient so that p(lo) < 0 < p(hi).
    let z = T::from_f64(0.0);
    let (mut lo, mut hi) = if fa < z { (a, b) } else { (b, a) };
    let half = T::from_f64(0.5);
    let u = T::UNIT_ROUNDOFF;
    let mut x = start;
    let mut dx_old = (b - a).abs().to_f64();
    for _ in 0..300 {
        let (f, df) = horner_with_derivative(c, x);
        if f.to_f64() == 0.0 {
            return x;
        }
        // The bracket always holds the current iterate's information.
        if f < z {
            lo = x;
        } else {
            hi = x;
        }
        let width = (hi - lo).abs().to_f64();
        if width <= 4.0 * u * lo.abs().to_f64().max(hi.abs().to_f64()) {
            return x;
        }
        let newton_leaves = ((x - hi) * df - f).to_f64() * ((x - lo) * df - f).to_f64() > 0.0;
        let too_slow = (2.0 * f.to_f64()).abs() > (dx_old * df.to_f64()).abs();
        let (next, dx) = if newton_leaves || too_slow || df.to_f64() == 0.0 {
            ((lo + hi) * half, 0.5 * width)
        } else {
            let step = f / df;
            (x - step, step.abs().to_f64())
        };
        dx_old = dx;
        if dx <= 2.0 * u * next.abs().to_f64() {
            return next;
        }
        x = next;
    }
    x
}

/// The real roots of `p` (degree exactly `c.len() - 1 >= 1`), without certificates.
fn simple_roots<T: Real, C: AsRef<[T]> + ?Sized>(c: &C) -> ArrayVec<T, 4> {
    let c = c.as_ref();
    let n = c.len() - 1;
    let mut out = ArrayVec::new();
    match n {
        0 => {}
        1 => out.push(-c[0] / c[1]),
        2 => {
            let disc = c[1] * c[1] - c[2] * c[0].scale(4.0);
            let z = T::from_f64(0.0);
            if disc < z {
                return out;
            }
            let s = disc.sqrt();
            let q = if c[1] < z { (s - c[1]).scale(0.5) } else { -(c[1] + s).scale(0.5) };
            if q.to_f64() == 0.0 {
                out.push(z);
                return out;
            }
            let (x1, x2) = (q / c[2], c[0] / q);
            if x1 < x2 {
                out.push(x1);
                out.push(x2);
            } else {
                out.push(x2);
                out.push(x1);
            }
        }
        _ => {
            let crit = simple_roots(&derivative(c)[..]);
            let fcrit: ArrayVec<T, 4> = crit.iter().map(|&x| horner(c, x)).collect();
            isolate(c, &crit, &fcrit, &mut out);
        }
    }
    out
}

/// The roots of `p` in the monotone intervals delimited by the critical points `crit`.
///
/// Starting points: in an outer interval, beyond the last critical point `x_c`, the root of the
/// quadratic Taylor model `p(x_c) + p''(x_c) (x - x_c)^2 / 2` (or, without critical points, the
/// inflection point); between two critical points, the midpoint.
fn isolate<T: Real, C: AsRef<[T]> + ?Sized>(c: &C, crit: &[T], fcrit: &[T], out: &mut ArrayVec<T, 4>) {
    let c = c.as_ref();
    let half = T::from_f64(0.5);
    let z = T::from_f64(0.0);
    let n = c.len() - 1;
    let r = T::from_f64(cauchy_bound(c));
    let second = |x: T| -> T {
        // p''(x) / 2
        let mut acc = z;
        for k in (2..=n).rev() {
            acc = acc * x + c[k].scale((k * (k - 1) / 2) as f64);
        }
        acc
    };
    let quadratic_start = |xc: T, fc: T, toward: T| -> T {
        let h = second(xc);
        let ratio = -(fc / h);
        let guess = if ratio > z { ratio.sqrt() } else { (toward - xc).abs() * half };
        let g = if toward > xc { xc + guess } else { xc - guess };
        // Keep the start strictly inside the bracket.
        if (g - xc).to_f64() * (g - toward).to_f64() < 0.0 { g } else { (xc + toward) * half }
    };
    if crit.is_empty() {
        let (fa, fb) = (horner(c, -r), horner(c, r));
        if !same_sign(fa, fb) {
            // Inflection point of a monotone cubic (or any odd degree): -c_{n-1} / (n c_n).
            let xi = -(c[n - 1] / c[n].scale(n as f64));
            let start = if (xi + r).to_f64() > 0.0 && (r - xi).to_f64() > 0.0 { xi } else { z };
            out.push(bracketed(c, (-r, fa), (r, fb), start));
        }
        return;
    }
    let m = crit.len();
    // Left outer interval.
    let fl = horner(c, -r);
    if !same_sign(fl, fcrit[0]) && fcrit[0].to_f64() != 0.0 {
        let start = quadratic_start(crit[0], fcrit[0], -r);
        out.push(bracketed(c, (-r, fl), (crit[0], fcrit[0]), start));
    }
    for w in 0..m {
        if fcrit[w].to_f64() == 0.0 {
            out.push(crit[w]);
            continue;
        }
        if w + 1 < m {
            if !same_sign(fcrit[w], fcrit[w + 1]) && fcrit[w + 1].to_f64() != 0.0 {
                let start = (crit[w] + crit[w + 1]) * half;
                out.push(bracketed(c, (crit[w], fcrit[w]), (crit[w + 1], fcrit[w + 1]), start));
            }
        } else {
            let fr = horner(c, r);
            if !same_sign(fcrit[w], fr) {
                let start = quadratic_start(crit[w], fcrit[w], r);
                out.push(bracketed(c, (crit[w], fcrit[w]), (r, fr), start));
            }
        }
    }
}

/// The critical points of `p` (coefficients `cs`, degree at least 1) from its derivative `d`,
/// `p` at each, and the real roots of `p`.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn critical_and_roots<T: Real, C: AsRef<[T]> + ?Sized, D: AsRef<[T]> + ?Sized>(
    cs: &C,
    d: &D,
) -> (ArrayVec<T, 4>, ArrayVec<T, 4>, ArrayVec<T, 4>) {
    let crit = simple_roots(d);
    let fcrit: ArrayVec<T, 4> = crit.iter().map(|&x| horner(cs.as_ref(), x)).collect();
    let mut xs = ArrayVec::<T, 4>::new();
    if cs.as_ref().len() <= 3 {
        xs = simple_roots(cs);
    } else {
        isolate(cs, &crit, &fcrit, &mut xs);
    }
    (crit, fcrit, xs)
}

/// The real roots of `sum_k c[k] x^k`, each coefficient known within `err[k]`.
///
/// `rel_tol` is the relative radius below which a root counts as certain (see the module
/// documentation).
pub fn real_roots<T: Real>(c: &[T; 5], err: &[f64; 5], rel_tol: f64) -> Roots<T> {
    let mut n = 4;
    let mut dropped_leading = false;
    let mut certain = true;
    while n > 0 && c[n].to_f64().abs() <= err[n] {
        if c[n].to_f64() != 0.0 || err[n] != 0.0 {
            dropped_leading = true;
            certain = false;
        }
        n -= 1;
    }
    let mut res = Roots { roots: ArrayVec::new(), degree: n, dropped_leading, certain };
    if n == 0 {
        return res;
    }
    let cs = &c[..=n];
    // E(x): the data errors of all coefficients (the dropped ones count as error in full),
    // plus the rounding of Horner's rule.
    let g = gamma::<T>(2 * n as u32 + 2);
    let bound = |x: f64| -> f64 {
        let ax = x.abs();
        let mut e = 0.0;
        let mut s = 0.0;
        for k in (0..5).rev() {
            let ck = c[k].to_f64().abs();
            let dropped = if k > n { ck } else { 0.0 };
            e = e * ax + err[k] + dropped;
            s = s * ax + if k <= n { ck } else { 0.0 };
        }
        e + g * s
    };
    // The quartic itself (nearly always) as arrays, so that the loops of Horner's rule unroll;
    // other degrees as slices. The same operations either way (`derivative`'s in particular).
    let (crit, fcrit, xs) = if n == 4 {
        let d = [c[1].scale(1.0), c[2].scale(2.0), c[3].scale(3.0), c[4].scale(4.0)];
        critical_and_roots(c, &d)
    } else {
        critical_and_roots(cs, &derivative(cs)[..])
    };
    // Critical points where |p| is within its error: a pair of roots may be born or lost there.
    // The result is then not certain; the computed values decide (no sign change, no root), which
    // in the final precision is the best available verdict.
    for (&xc, fc) in crit.iter().zip(&fcrit) {
        if fc.to_f64().abs() <= bound(xc.to_f64()) {
            res.certain = false;
        }
    }
    for &x in &xs {
        let (_, dp) = eval_with_derivative(cs, x);
        let xf = x.to_f64();
        let radius = bound(xf) / dp.to_f64().abs();
        let near_crit = crit.iter().any(|&xc| (xc.to_f64() - xf).abs() <= 2.0 * radius);
        if !(radius <= rel_tol * xf.abs()) || near_crit {
            res.certain = false;
        }
        res.roots.push(Root { x, radius, double: near_crit });
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ddouble::DoubleDouble;

    fn from_roots(r: &[f64], lead: f64) -> [f64; 5] {
        let mut c = [0.0; 5];
        c[0] = lead;
        for (deg, &x) in r.iter().enumerate() {
            for k in (0..=deg).rev() {
                c[k + 1] += c[k];
                c[k] *= -x;
            }
        }
        c
    }

    #[test]
    fn four_simple_roots() {
        let c = from_roots(&[-2.0, 0.5, 1.0, 3.0], 2.0);
        let r = real_roots::<f64>(&c, &[0.0; 5], 1e-12);
        let xs: Vec<f64> = r.roots.iter().map(|r| r.x).collect();
        assert_eq!(xs.len(), 4);
        for (a, b) in xs.iter().zip([-2.0, 0.5, 1.0, 3.0]) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
        assert!(r.certain);
    }

    #[test]
    fn vanishing_leading_coefficient_is_a_cubic() {
        let mut c = from_roots(&[0.9, 1.1, 1.2], 1.0);
        c[4] = 0.0;
        let r = real_roots::<f64>(&c, &[0.0; 5], 1e-12);
        assert_eq!(r.degree, 3);
        assert_eq!(r.roots.len(), 3);
        assert!(r.certain);
    }

    #[test]
    fn tiny_leading_coefficient_within_error_is_dropped_and_flagged() {
        let mut c = from_roots(&[0.9, 1.1, 1.2], 1.0);
        c[4] = 1e-15;
        let err = [1e-14; 5];
        let r = real_roots::<f64>(&c, &err, 1e-9);
        assert_eq!(r.degree, 3);
        assert!(r.dropped_leading && !r.certain);
    }

    #[test]
    fn tiny_leading_coefficient_outside_error_keeps_its_huge_root() {
        let mut c = from_roots(&[0.9, 1.1, 1.2], 1.0);
        c[4] = 1e-13;
        let r = real_roots::<f64>(&c, &[0.0; 5], 1e-9);
        assert_eq!(r.degree, 4);
        assert_eq!(r.roots.len(), 4);
        let big = r.roots.iter().map(|r| r.x.abs()).fold(0.0, f64::max);
        assert!(big > 1e12);
    }

    #[test]
    fn exact_double_root_is_reported_once_and_uncertain() {
        let c = from_roots(&[1.0, 1.0, 2.0, 3.0], 1.0);
        let r = real_roots::<f64>(&c, &[0.0; 5], 1e-9);
        assert!(!r.certain);
        let near1 = r.roots.iter().filter(|r| (r.x - 1.0).abs() < 1e-6).count();
        assert!(near1 >= 1);
    }

    #[test]
    fn cluster_resolved_in_double_double() {
        // Four roots within 1e-5 relative of each other: hopeless from rounded f64 coefficients,
        // exact in double-double.
        let rs = [1.0, 1.0 + 1e-5, 1.0 + 2e-5, 1.0 + 3e-5];
        let dd = |x: f64| DoubleDouble::from_f64(x);
        let mut c = [dd(1.0), dd(0.0), dd(0.0), dd(0.0), dd(0.0)];
        for (deg, &x) in rs.iter().enumerate() {
            for k in (0..=deg).rev() {
                c[k + 1] += c[k];
                c[k] = -(c[k] * dd(x));
            }
        }
        let r = real_roots(&c, &[0.0; 5], 1e-12);
        assert!(r.certain, "{r:?}");
        assert_eq!(r.roots.len(), 4);
        for (root, x) in r.roots.iter().zip(rs) {
            assert!((root.x.to_f64() - x).abs() < 1e-14);
        }
    }
}
