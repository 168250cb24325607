//! An independent solve of the twelve scalar equations of a segment by Levenberg–Marquardt from
//! many random starting points, compared with the solver's admissible candidates.
//!
//! The equations are derived here directly from (3) with `lambda_{0,0} = lambda_{1,0} = 1` (5):
//! the inner control points `B_1, B_2, B_3` computed from the left end ((9)–(11)) must equal
//! those computed from the right end ((12)–(14), with the correction of `ERRATA.md` item 1:
//! `phi_{1,1}^3 U_1^[3]`). Written in the frame `(Q_0, Q_1, U_0, U_1)` of (6), with the
//! coordinates (7), (8) of `U^[2]`, `U^[3]` from an own 4x4 solve (`verify_common::frame_coords`),
//! the three quaternion equations are twelve scalar polynomial equations in the twelve unknowns
//! `lambda_{j,1..3}`, `phi_{j,1..3}` — the system (15) up to linear combination.
//!
//! Every converged solution with `phi_{0,1} > 0` and `phi_{1,1} > 0` is an admissible solution;
//! after deduplication their set must be the solver's candidate set.

mod verify_common;

use core::ops::{Add, Mul, Sub};
use g3motion_solver::{SegmentData, solve_segment};
use verify_common::{Rng, frame_coords, random_segment, rel_diff};

const N: usize = 12;
/// Starting points per segment.
const STARTS: usize = 200;

/// A forward-mode dual number with the gradient in the twelve unknowns.
#[derive(Clone, Copy, Debug)]
struct D {
    v: f64,
    g: [f64; N],
}

impl D {
    fn c(v: f64) -> Self {
        D { v, g: [0.0; N] }
    }
    fn var(v: f64, i: usize) -> Self {
        let mut g = [0.0; N];
        g[i] = 1.0;
        D { v, g }
    }
}

impl Add for D {
    type Output = D;
    fn add(self, o: D) -> D {
        let mut g = self.g;
        for (a, b) in g.iter_mut().zip(o.g) {
            *a += b;
        }
        D { v: self.v + o.v, g }
    }
}

impl Sub for D {
    type Output = D;
    fn sub(self, o: D) -> D {
        let mut g = self.g;
        for (a, b) in g.iter_mut().zip(o.g) {
            *a -= b;
        }
        D { v: self.v - o.v, g }
    }
}

impl Mul for D {
    type Output = D;
    fn mul(self, o: D) -> D {
        let mut g = [0.0; N];
        for i in 0..N {
            g[i] = self.g[i] * o.v + self.v * o.g[i];
        }
        D { v: self.v * o.v, g }
    }
}

impl Mul<f64> for D {
    type Output = D;
    fn mul(self, s: f64) -> D {
        D { v: self.v * s, g: self.g.map(|x| x * s) }
    }
}

type V4 = [D; 4];

fn lin(terms: &[(D, [f64; 4])]) -> V4 {
    let mut out = [D::c(0.0); 4];
    for (s, v) in terms {
        for i in 0..4 {
            out[i] = out[i] + *s * v[i];
        }
    }
    out
}

fn comb(terms: &[(f64, V4)]) -> V4 {
    let mut out = [D::c(0.0); 4];
    for (s, v) in terms {
        for i in 0..4 {
            out[i] = out[i] + v[i] * *s;
        }
    }
    out
}

const E: [[f64; 4]; 4] = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];

/// The unknowns: `z = [lambda_{0,1..3}, phi_{0,1..3}, lambda_{1,1..3}, phi_{1,1..3}]`.
/// Returns the twelve residuals `B_i(left) - B_i(right)`, `i = 1, 2, 3`, in frame coordinates.
fn residual(z: &[D; N], a: &[[f64; 4]; 2], b: &[[f64; 4]; 2]) -> [D; N] {
    let c = D::c;
    // Derivatives of q at the ends from (3); coordinates: Q0 = e0, Q1 = e1, U0 = e2, U1 = e3.
    let ders = |j: usize| -> [V4; 3] {
        let (q, u) = (E[j], E[2 + j]);
        let l = [z[6 * j], z[6 * j + 1], z[6 * j + 2]];
        let f = [z[6 * j + 3], z[6 * j + 4], z[6 * j + 5]];
        let d1 = lin(&[(l[0], q), (f[0], u)]);
        let d2 = lin(&[(l[1], q), (c(2.0) * l[0] * f[0] + f[1], u), (f[0] * f[0], a[j])]);
        let d3 = lin(&[
            (l[2], q),
            (c(3.0) * l[1] * f[0] + c(3.0) * l[0] * f[1] + f[2], u),
            (c(3.0) * (l[0] * f[0] * f[0] + f[0] * f[1]), a[j]),
            (f[0] * f[0] * f[0], b[j]),
        ]);
        [d1, d2, d3]
    };
    let [l1, l2, l3] = ders(0);
    let [r1, r2, r3] = ders(1);
    let e0 = lin(&[(c(1.0), E[0])]);
    let e1 = lin(&[(c(1.0), E[1])]);
    // Left: B1 = B0 + q'(0)/4, B2 = 2 B1 - B0 + q''(0)/12, B3 = 3 B2 - 3 B1 + B0 + q'''(0)/24.
    let b1l = comb(&[(1.0, e0), (0.25, l1)]);
    let b2l = comb(&[(2.0, b1l), (-1.0, e0), (1.0 / 12.0, l2)]);
    let b3l = comb(&[(3.0, b2l), (-3.0, b1l), (1.0, e0), (1.0 / 24.0, l3)]);
    // Right: B3 = B4 - q'(1)/4, B2 = 2 B3 - B4 + q''(1)/12, B1 = 3 B2 - 3 B3 + B4 - q'''(1)/24.
    let b3r = comb(&[(1.0, e1), (-0.25, r1)]);
    let b2r = comb(&[(2.0, b3r), (-1.0, e1), (1.0 / 12.0, r2)]);
    let b1r = comb(&[(3.0, b2r), (-3.0, b3r), (1.0, e1), (-1.0 / 24.0, r3)]);
    let mut out = [c(0.0); N];
    for i in 0..4 {
        out[i] = b1l[i] - b1r[i];
        out[4 + i] = b2l[i] - b2r[i];
        out[8 + i] = b3l[i] - b3r[i];
    }
    out
}

fn eval(x: &[f64; N], a: &[[f64; 4]; 2], b: &[[f64; 4]; 2]) -> ([f64; N], [[f64; N]; N]) {
    let z: [D; N] = core::array::from_fn(|i| D::var(x[i], i));
    let r = residual(&z, a, b);
    (r.map(|d| d.v), r.map(|d| d.g))
}

fn norm(v: &[f64; N]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solves `m y = rhs` (12x12) by Gaussian elimination with partial pivoting.
fn solve(mut m: [[f64; N]; N], mut rhs: [f64; N]) -> Option<[f64; N]> {
    for k in 0..N {
        let p = (k..N).max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))?;
        if !(m[p][k].abs() > 0.0) {
            return None;
        }
        m.swap(k, p);
        rhs.swap(k, p);
        for i in k + 1..N {
            let f = m[i][k] / m[k][k];
            for c in k..N {
                m[i][c] -= f * m[k][c];
            }
            rhs[i] -= f * rhs[k];
        }
    }
    let mut y = [0.0; N];
    for k in (0..N).rev() {
        let mut s = rhs[k];
        for c in k + 1..N {
            s -= m[k][c] * y[c];
        }
        y[k] = s / m[k][k];
    }
    y.iter().all(|v| v.is_finite()).then_some(y)
}

/// Levenberg–Marquardt (Marquardt's diagonal scaling) from `x`, then Newton polishing.
/// Returns the solution if `|F| <= 1e-13` was reached.
fn levenberg_marquardt(mut x: [f64; N], a: &[[f64; 4]; 2], b: &[[f64; 4]; 2]) -> Option<[f64; N]> {
    let (mut f, mut j) = eval(&x, a, b);
    let mut mu = 1e-3;
    for _ in 0..200 {
        let fn0 = norm(&f);
        if fn0 <= 1e-11 {
            break;
        }
        // J^T J + mu diag(J^T J), J^T F.
        let mut jtj = [[0.0; N]; N];
        let mut jtf = [0.0; N];
        for r in 0..N {
            for p in 0..N {
                jtf[p] += j[r][p] * f[r];
                for q in 0..N {
                    jtj[p][q] += j[r][p] * j[r][q];
                }
            }
        }
        let mut accepted = false;
        for _ in 0..12 {
            let mut m = jtj;
            for p in 0..N {
                m[p][p] += mu * jtj[p][p].max(1e-12);
            }
            let Some(step) = solve(m, jtf.map(|v| -v)) else { break };
            let xn: [f64; N] = core::array::from_fn(|i| x[i] + step[i]);
            let (fnew, jnew) = eval(&xn, a, b);
            if norm(&fnew) < fn0 {
                (x, f, j) = (xn, fnew, jnew);
                mu = (mu / 3.0).max(1e-12);
                accepted = true;
                break;
            }
            mu *= 4.0;
        }
        if !accepted || x.iter().any(|v| v.abs() > 1e8) {
            return None;
        }
    }
    // Newton polishing.
    for _ in 0..4 {
        let step = solve(j, f.map(|v| -v))?;
        let xn: [f64; N] = core::array::from_fn(|i| x[i] + step[i]);
        let (fnew, jnew) = eval(&xn, a, b);
        if norm(&fnew) <= norm(&f) {
            (x, f, j) = (xn, fnew, jnew);
        } else {
            break;
        }
    }
    (norm(&f) <= 1e-13).then_some(x)
}

/// A random start: `phi_{j,1}` log-uniform in `[0.02, 20]`, the higher-order unknowns of the
/// size `phi_{j,1}^k` times a random factor, `lambda` likewise.
fn random_start(rng: &mut Rng) -> [f64; N] {
    let mut x = [0.0; N];
    for j in 0..2 {
        let p = rng.log_range(0.02, 20.0);
        x[6 * j + 3] = p;
        for k in 0..3 {
            let s = p.powi(k as i32 + 1);
            x[6 * j + k] = rng.range(-10.0, 10.0) * s;
            if k > 0 {
                x[6 * j + 3 + k] = rng.range(-10.0, 10.0) * s;
            }
        }
    }
    x
}

/// The distinct admissible solutions `(phi_{0,1}, phi_{1,1})` found from [`STARTS`] starts,
/// and how many starts converged at all.
fn brute_force(d: &SegmentData, rng: &mut Rng) -> (Vec<(f64, f64)>, usize) {
    let (a, b) = frame_coords(d).unwrap();
    let mut found: Vec<(f64, f64)> = Vec::new();
    let mut converged = 0;
    for _ in 0..STARTS {
        let Some(x) = levenberg_marquardt(random_start(rng), &a, &b) else { continue };
        converged += 1;
        let (p0, p1) = (x[3], x[9]);
        if p0 > 0.0 && p1 > 0.0 && !found.iter().any(|&(q0, q1)| rel_diff(p0, q0) < 1e-6 && rel_diff(p1, q1) < 1e-6) {
            found.push((p0, p1));
        }
    }
    found.sort_by(|x, y| (x.0 * x.1).total_cmp(&(y.0 * y.1)));
    (found, converged)
}

#[test]
fn twelve_equations_by_levenberg_marquardt_match_the_candidates() {
    let mut rng = Rng::new(0x5eed_b10c_0ddf_00d5);
    let mut start_rng = Rng::new(0x0123_4567_89ab_cdef);
    let (mut with, mut without) = (0, 0);
    let mut failures = Vec::new();
    let mut max_err = 0.0f64;
    let mut histogram = [0usize; 5];
    println!("{:>4} {:>5} {:>9} {:>10} {:>10}  phi_01, phi_11 (solver)", "seg", "cands", "converged", "found", "max rel");
    let mut tried = 0;
    while (with < 30 || without < 10) && tried < 2000 {
        tried += 1;
        let d = random_segment(&mut rng);
        let Ok(analysis) = solve_segment(&d) else { continue };
        let n = analysis.candidates.len();
        // Keep moderately scaled segments, where random starts of the size of [`random_start`]
        // can be expected to reach every solution.
        let in_range = analysis.candidates.iter().all(|c| c.phi.iter().all(|p| (0.05..=10.0).contains(&p[0])));
        if analysis.frame_condition > 1e3 || !analysis.unreliable.is_empty() || !in_range {
            continue;
        }
        if n > 0 && with >= 30 || n == 0 && without >= 10 {
            continue;
        }
        if n > 0 {
            with += 1;
        } else {
            without += 1;
        }
        histogram[n] += 1;
        let (found, converged) = brute_force(&d, &mut start_rng);
        let solver: Vec<(f64, f64)> = analysis.candidates.iter().map(|c| (c.phi[0][0], c.phi[1][0])).collect();
        let mut err = 0.0f64;
        let mut ok = found.len() == solver.len();
        if ok {
            for (f, s) in found.iter().zip(&solver) {
                err = err.max(rel_diff(f.0, s.0)).max(rel_diff(f.1, s.1));
            }
            ok = err <= 1e-8;
            max_err = max_err.max(err);
        }
        println!("{:>4} {:>5} {:>9} {:>10} {:>10.2e}  {:?}", tried, n, converged, found.len(), err, solver);
        if !ok {
            failures.push(format!(
                "segment {tried}: solver (phi_01, phi_11) = {solver:?}, Levenberg-Marquardt found {found:?}\n  data: {d:?}"
            ));
        }
    }
    println!(
        "segments compared: {} with candidates, {} without; candidate-count histogram {:?}; max rel. phi difference {:.2e}",
        with, without, histogram, max_err
    );
    for f in &failures {
        println!("MISMATCH {f}");
    }
    assert!(with >= 30 && without >= 10, "not enough suitable random segments");
    assert!(failures.is_empty(), "{} segments: brute force differs from the solver", failures.len());
}
