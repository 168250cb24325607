//! Dense keyframes, the case the paper's closed form is numerically hard on: curve (38) sampled
//! with its exact derivatives at spacing `h = 1/16` and `h = 1/32` over `s` in `[0, 5]`.
//!
//! An independent extended-precision implementation (binary floating point of [`PREC`] bits,
//! `dashu-float`) decides per segment which roots of (21) are admissible, starting from the exact
//! values of the same `f64` data:
//! - `alpha`, `beta` of (7), (8) by Gaussian elimination with partial pivoting on the 4x4 frame;
//! - the coefficients of (21) and `V(u)` of (20), transcribed from the paper;
//! - every real root of (21) by isolation: the real roots of `p'` (recursively) split the line
//!   into intervals where `p` is monotone; each interval with a sign change holds one root,
//!   found by bisection. A leading coefficient below [`LEAD_ZERO`] relative to the largest
//!   coefficient is treated as zero (on the first segment, `s = 0`, the data make
//!   `beta_{0,1} = beta_{0,3} = 0`, so it vanishes in exact arithmetic);
//! - admissible: `u > 0` and `V(u) > 0`.
//!
//! The solver (`solve_segment`) must report the same admissible set, `u` and `v` to `1e-9`
//! relative. The naive `f64` evaluation (`solve_segment_in::<f64>`) is counted too, to show that
//! the comparison is meaningful.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

mod verify_common;

use dashu_base::Abs;
use dashu_float::FBig;
use dashu_float::round::mode::HalfEven;
use g3motion_solver::segment::solve_segment_in;
use g3motion_solver::{Precision, SegmentData, solve_segment};
use glam::DVec4;
use verify_common::{dense_curve38, rel_diff};

/// Bits of the extended precision.
const PREC: usize = 256;
/// A leading coefficient below this, relative to the largest coefficient, is zero.
const LEAD_ZERO: f64 = 1e-40;
/// Relative tolerance of `u`, `v` against the extended-precision values.
const TOL: f64 = 1e-9;

type F = FBig<HalfEven, 2>;

fn x(v: f64) -> F {
    F::try_from(v).unwrap().with_precision(PREC).value()
}

fn k(v: i64) -> F {
    F::from(v).with_precision(PREC).value()
}

fn f64_of(v: &F) -> f64 {
    v.to_f64().value()
}

fn is_neg(v: &F) -> bool {
    v.sign() == dashu_base::Sign::Negative && *v != F::ZERO
}

fn is_pos(v: &F) -> bool {
    v.sign() == dashu_base::Sign::Positive && *v != F::ZERO
}

/// Solves the 4x4 system `cols * y = b` by Gaussian elimination with partial pivoting.
fn solve4(cols: &[[F; 4]; 4], b: &[F; 4]) -> [F; 4] {
    let mut m: Vec<Vec<F>> =
        (0..4).map(|r| (0..5).map(|c| if c < 4 { cols[c][r].clone() } else { b[r].clone() }).collect()).collect();
    for kk in 0..4 {
        let p = (kk..4).max_by(|&i, &j| m[i][kk].clone().abs().partial_cmp(&m[j][kk].clone().abs()).unwrap()).unwrap();
        assert!(m[p][kk] != F::ZERO, "singular frame");
        m.swap(kk, p);
        let pivot = m[kk].clone();
        for row in m.iter_mut().skip(kk + 1) {
            let f = &row[kk] / &pivot[kk];
            for (x, p) in row.iter_mut().zip(&pivot).skip(kk) {
                *x = &*x - &(&f * p);
            }
        }
    }
    let mut y: [F; 4] = [F::ZERO, F::ZERO, F::ZERO, F::ZERO];
    for r in (0..4).rev() {
        let mut s = m[r][4].clone();
        for c in r + 1..4 {
            s = &s - &(&m[r][c] * &y[c]);
        }
        y[r] = &s / &m[r][r];
    }
    y
}

/// `coef * prod(fs)`.
fn term(coef: i64, fs: &[&F]) -> F {
    let mut p = k(coef);
    for f in fs {
        p = &p * *f;
    }
    p
}

fn sum(ts: Vec<F>) -> F {
    ts.into_iter().fold(k(0), |a, b| &a + &b)
}

fn xv(v: DVec4) -> [F; 4] {
    [x(v.x), x(v.y), x(v.z), x(v.w)]
}

/// `p(t)` by Horner's rule, coefficients in increasing powers.
fn eval(c: &[F], t: &F) -> F {
    let mut acc = F::ZERO.with_precision(PREC).value();
    for ck in c.iter().rev() {
        acc = &(&acc * t) + ck;
    }
    acc
}

fn derivative(c: &[F]) -> Vec<F> {
    c.iter().enumerate().skip(1).map(|(i, ci)| ci * &k(i as i64)).collect()
}

/// The root of `p` in `[lo, hi]`, where `p(lo)`, `p(hi)` are non-zero of opposite signs, by
/// bisection down to a relative width of `2^-200` (or an exact zero).
fn bisect(c: &[F], mut lo: F, mut hi: F) -> F {
    let neg_lo = is_neg(&eval(c, &lo));
    let two = k(2);
    let tiny = x(2f64.powi(-200));
    for _ in 0..2000 {
        let mid = &(&lo + &hi) / &two;
        let width = (&hi - &lo).abs();
        let scale = mid.clone().abs();
        if width <= &scale * &tiny || width == F::ZERO {
            return mid;
        }
        let fm = eval(c, &mid);
        if fm == F::ZERO {
            return mid;
        }
        if is_neg(&fm) == neg_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    panic!("bisection did not converge");
}

/// Every real root of `p` (degree `c.len() - 1`, leading coefficient non-zero), increasing.
fn real_roots(c: &[F]) -> Vec<F> {
    let n = c.len() - 1;
    if n == 0 {
        return vec![];
    }
    if n == 1 {
        return vec![-(&c[0] / &c[1])];
    }
    // Cauchy's bound on the roots.
    let lead = c[n].clone().abs();
    let mut m = F::ZERO.with_precision(PREC).value();
    for ci in &c[..n] {
        let r = &ci.clone().abs() / &lead;
        if r > m {
            m = r;
        }
    }
    let bound = &(&m + &k(1)) * &k(2);
    let mut pts = vec![-bound.clone()];
    pts.extend(real_roots(&derivative(c)));
    pts.push(bound);
    let mut roots = Vec::new();
    for w in pts.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let (fa, fb) = (eval(c, a), eval(c, b));
        if fa == F::ZERO {
            // An exact root at a critical point (never the outer bound).
            if roots.last() != Some(a) {
                roots.push(a.clone());
            }
            continue;
        }
        if fb == F::ZERO {
            continue; // taken as `a` of the next interval
        }
        if is_neg(&fa) != is_neg(&fb) {
            roots.push(bisect(c, a.clone(), b.clone()));
        }
    }
    roots
}

/// The extended-precision verdict on one segment.
struct Reference {
    /// Admissible `(u, V(u))`, increasing in `u`.
    admissible: Vec<(f64, f64)>,
    /// Number of real roots of (21).
    real_roots: usize,
    /// Degree after dropping a vanishing leading coefficient.
    degree: usize,
}

fn reference(d: &SegmentData) -> Reference {
    let cols = [xv(d.q[0]), xv(d.q[1]), xv(d.u[0]), xv(d.u[1])];
    let a = [solve4(&cols, &xv(d.u2[0])), solve4(&cols, &xv(d.u2[1]))];
    let b = [solve4(&cols, &xv(d.u3[0])), solve4(&cols, &xv(d.u3[1]))];
    let [_, a01, a02, a03] = &a[0];
    let [a10, _, a12, a13] = &a[1];
    let [_, b01, _, b03] = &b[0];
    let [b10, _, b12, _] = &b[1];
    // B_0, B_1 of (23).
    let big_b0 = sum(vec![term(1, &[a03, b01]), term(-1, &[a01, b03])]);
    let big_b1 = sum(vec![term(1, &[a12, b10]), term(-1, &[a10, b12])]);
    // A of (21).
    let big_a = sum(vec![
        term(-3, &[a03, b10]),
        term(-3, &[a02, a03, b12]),
        term(-3, &[a12, b01]),
        term(-3, &[a12, a13, b03]),
        term(-9, &[a12, a12, a03, a03]),
        term(9, &[a02, a12, a13, a03]),
        term(9, &[a01, a02, a12]),
        term(9, &[a10, a01]),
        term(9, &[a10, a03, a13]),
        term(1, &[b12, b03]),
    ]);
    // (21), increasing powers: 144 + 144 a12 a03 u - 4 A u^2
    //   + 6 (a12^2 B_0 + a03^2 a12 b10 - a10 a03^2 b12) u^3 + B_1 B_0 u^4.
    let c4 = term(1, &[&big_b1, &big_b0]);
    let c3 = sum(vec![term(6, &[a12, a12, &big_b0]), term(6, &[a03, a03, a12, b10]), term(-6, &[a10, a03, a03, b12])]);
    let c2 = term(-4, &[&big_a]);
    let c1 = term(144, &[a12, a03]);
    let c0 = k(144);
    let mut c = vec![c0, c1, c2, c3, c4];
    // Drop vanishing leading coefficients.
    let max = c.iter().map(|v| f64_of(v).abs()).fold(0.0, f64::max);
    while c.len() > 1 && f64_of(c.last().unwrap()).abs() < LEAD_ZERO * max {
        c.pop();
    }
    let degree = c.len() - 1;
    let roots = real_roots(&c);
    // (20): V(u) = (u^2 a03 (a12 b10 - a10 b12) + 6 u a12^2 a03 + 12 a12) / den,
    // den = 2 a12 (3 a02 a03 - b03) + 6 a10 a03.
    let den = sum(vec![term(6, &[a12, a02, a03]), term(-2, &[a12, b03]), term(6, &[a10, a03])]);
    assert!(den != F::ZERO, "denominator of (20) vanishes");
    let mut admissible = Vec::new();
    for u in &roots {
        let num = sum(vec![term(1, &[u, u, a03, &big_b1]), term(6, &[u, a12, a12, a03]), term(12, &[a12])]);
        let v = &num / &den;
        if is_pos(u) && is_pos(&v) {
            admissible.push((f64_of(u), f64_of(&v)));
        }
    }
    Reference { admissible, real_roots: roots.len(), degree }
}

/// The solver's admissible roots `(u, v)`: its candidates and the admissible roots it withheld
/// because their control points, rounded to `f64`, do not satisfy (3) to `1e-9` (the verdict on
/// the roots is the same; the tests count them apart).
fn admissible_of(a: &g3motion_solver::SegmentAnalysis) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> =
        a.candidates.iter().map(|c| (c.u, c.v)).chain(a.unreliable.iter().map(|w| (w.0, w.1))).collect();
    v.sort_by(|x, y| x.0.total_cmp(&y.0));
    v
}

fn naive_admissible(a: &g3motion_solver::SegmentAnalysis) -> usize {
    a.roots.iter().zip(&a.root_v).filter(|(u, v)| **u > 0.0 && **v > 0.0).count()
}

#[test]
fn dense_curve38_against_extended_precision() {
    println!(
        "{:>5} {:>5} | {:^23} | {:>10} | {:>10} | {:>10} | {:>10} | {:>6}",
        "h", "segs", "ext. admissible 0/1/2/3/4", "naive f64", "solver", "max rel u", "max rel v", "dd"
    );
    println!(
        "{:>5} {:>5} | {:^23} | {:>10} | {:>10} | {:>10} | {:>10} | {:>6}",
        "", "", "", "mismatch", "mismatch", "error", "error", "solved"
    );
    let mut failures = Vec::new();
    let mut naive_total = 0;
    for inv_h in [16usize, 32] {
        let h = 1.0 / inv_h as f64;
        let segs = dense_curve38(h, 5.0);
        let mut dist = [0usize; 5];
        let (mut naive_mis, mut solver_mis, mut dd, mut withheld, mut offered) = (0, 0, 0, 0, 0);
        let (mut max_u, mut max_v) = (0.0f64, 0.0f64);
        let mut reduced = 0;
        for (i, d) in segs.iter().enumerate() {
            let l = i + 1;
            let r = reference(d);
            if r.degree < 4 {
                reduced += 1;
            }
            dist[r.admissible.len()] += 1;
            let naive = solve_segment_in::<f64>(d).map(|a| naive_admissible(&a)).unwrap_or(0);
            if naive != r.admissible.len() {
                naive_mis += 1;
            }
            let got = match solve_segment(d) {
                Ok(a) => {
                    if a.precision == Precision::DoubleDouble {
                        dd += 1;
                    }
                    withheld += a.unreliable.len();
                    offered += a.candidates.len();
                    Ok(a)
                }
                Err(e) => Err(e),
            };
            let mismatch = match &got {
                Err(e) => Some(format!("solver error {e}")),
                Ok(a) => {
                    let s = admissible_of(a);
                    if s.len() != r.admissible.len() {
                        Some(format!(
                            "admissible count {} (u = {:?}, certified {}, uncertain {:?}, unreliable {:?}) vs extended \
                             precision {} (u = {:?}; {} real roots)",
                            s.len(),
                            s.iter().map(|p| p.0).collect::<Vec<_>>(),
                            a.certified,
                            a.uncertain,
                            a.unreliable.iter().map(|c| c.0).collect::<Vec<_>>(),
                            r.admissible.len(),
                            r.admissible.iter().map(|p| p.0).collect::<Vec<_>>(),
                            r.real_roots
                        ))
                    } else {
                        let mut bad = None;
                        for (&(su, sv), &(ru, rv)) in s.iter().zip(&r.admissible) {
                            let (eu, ev) = (rel_diff(su, ru), rel_diff(sv, rv));
                            max_u = max_u.max(eu);
                            max_v = max_v.max(ev);
                            if !(eu <= TOL && ev <= TOL) {
                                bad = Some(format!("u, v = {su:e}, {sv:e} vs extended precision {ru:e}, {rv:e}"));
                            }
                        }
                        bad
                    }
                }
            };
            if let Some(m) = mismatch {
                solver_mis += 1;
                failures.push(format!(
                    "h = 1/{inv_h}, segment {l} (s = {} .. {}): {m}\n  data: {d:?}",
                    (l - 1) as f64 * h,
                    l as f64 * h
                ));
            }
        }
        naive_total += naive_mis;
        println!(
            "1/{inv_h:<3} {:>5} | {:>4}/{:>4}/{:>4}/{:>4}/{:>4} | {:>10} | {:>10} | {:>10.2e} | {:>10.2e} | {:>6}",
            segs.len(),
            dist[0],
            dist[1],
            dist[2],
            dist[3],
            dist[4],
            naive_mis,
            solver_mis,
            max_u,
            max_v,
            dd
        );
        println!(
            "      (segments whose quartic (21) is of lower degree in exact arithmetic: {reduced}; candidates offered {offered}, withheld because their f64 control points miss (3) by more than 1e-9: {withheld})"
        );
        assert!(
            withheld * 50 <= offered,
            "more than 2% of the admissible roots withheld: {withheld} of {}",
            offered + withheld
        );
    }
    for f in failures.iter().take(4) {
        println!("MISMATCH {f}");
    }
    if failures.len() > 4 {
        println!("... and {} more mismatching segments:", failures.len() - 4);
        for f in &failures[4..] {
            println!("  {}", f.lines().next().unwrap_or(""));
        }
    }
    assert!(naive_total > 0, "naive f64 agrees everywhere: the comparison would not be meaningful");
    assert!(failures.is_empty(), "{} dense segments differ from the extended-precision reference", failures.len());
}

#[test]
fn extended_precision_reference_on_known_quartics() {
    // The root finder on polynomials with known roots, including a tight cluster and a
    // vanishing-discriminant-like pair, to show the reference itself is sound.
    let from_roots = |r: &[f64]| -> Vec<F> {
        let mut c = vec![k(1)];
        for &ri in r {
            let mut n = vec![F::ZERO.with_precision(PREC).value(); c.len() + 1];
            for (i, ci) in c.iter().enumerate() {
                n[i + 1] = &n[i + 1] + ci;
                n[i] = &n[i] - &(ci * &x(ri));
            }
            c = n;
        }
        c
    };
    for rs in [vec![-2.0, 0.5, 1.0, 3.0], vec![1.0, 1.0 + 1e-12, 1.0 + 2e-12, 1.0 + 3e-12], vec![0.9, 1.1, 1.2]] {
        let got = real_roots(&from_roots(&rs));
        assert_eq!(got.len(), rs.len(), "{rs:?}");
        for (g, r) in got.iter().zip(&rs) {
            assert!(rel_diff(f64_of(g), *r) < 1e-15, "{rs:?}: {}", f64_of(g));
        }
    }
    // (x - 1)^2 + 1e-30 has no real root; (x - 1)^2 - 1e-30 has two.
    let mut c = from_roots(&[1.0, 1.0]);
    c[0] = &c[0] + &x(1e-30);
    assert!(real_roots(&c).is_empty());
    c[0] = &c[0] - &x(2e-30);
    assert_eq!(real_roots(&c).len(), 2);
}
