//! An independent solve of the twelve scalar equations of a segment by Newton's method from many
//! random starting points, compared with the solver's admissible candidates.
//!
//! The equations are derived here directly from (3) with `lambda_{0,0} = lambda_{1,0} = 1` (5):
//! the inner control points `B_1, B_2, B_3` computed from the left end ((9)–(11)) must equal
//! those computed from the right end ((12)–(14), with the correction of `docs/errata.md` item 1:
//! `phi_{1,1}^3 U_1^[3]`). Written in the frame `(Q_0, Q_1, U_0, U_1)` of (6), with the
//! coordinates (7), (8) of `U^[2]`, `U^[3]` from an own 4x4 solve (`verify_common::frame_coords`),
//! the three quaternion equations are twelve scalar polynomial equations in the twelve unknowns
//! `lambda_{j,1..3}`, `phi_{j,1..3}` — the system (15) up to linear combination.
//!
//! The search runs in the variables `ln phi_{0,1}`, `ln phi_{1,1}` (and the other ten as they
//! are), so every solution it can converge to has `phi_{0,1} > 0`, `phi_{1,1} > 0`, i.e. is
//! admissible; this also keeps it away from the degenerate limit `phi_{j,1} -> 0` (non-regular
//! reparameterisations), which attracts most starts otherwise. Each of the
//! [`STARTS`] starts draws `phi_{j,1}` log-uniformly and the other unknowns at the matching scale,
//! fits the other ten unknowns by a few Levenberg–Marquardt steps with `phi_{j,1}` held, then runs
//! Newton's method with backtracking on all twelve. The distinct converged solutions (`1e-6`
//! relative) must be the solver's candidates: the same number, `(phi_{0,1}, phi_{1,1})` to `1e-8`.

mod verify_common;

use g3motion_solver::{Candidate, solve_segment};
use verify_common::{Rng, frame_coords, random_segment, rel_diff};

const N: usize = 12;
/// Starting points per segment.
const STARTS: usize = 200;

/// The system, set up for one segment.
///
/// Unknowns `z = [lambda_{0,1..3}, phi_{0,1..3}, lambda_{1,1..3}, phi_{1,1..3}]`. In frame
/// coordinates `Q_0 = e_0`, `Q_1 = e_1`, `U_0 = e_2`, `U_1 = e_3`, `U_j^[2] = a_j`, `U_j^[3] = b_j`,
/// conditions (3) with (5) give the end derivatives (end-`j` data and unknowns)
///
/// ```text
/// q'(j)   = lambda_1 Q + phi_1 U
/// q''(j)  = lambda_2 Q + (2 lambda_1 phi_1 + phi_2) U + phi_1^2 U^[2]
/// q'''(j) = lambda_3 Q + (3 lambda_2 phi_1 + 3 lambda_1 phi_2 + phi_3) U
///           + 3 (lambda_1 phi_1^2 + phi_1 phi_2) U^[2] + phi_1^3 U^[3]
/// ```
///
/// i.e. `q^(k)(j)` is a combination of constant vectors with nine scalar polynomials `p_{j,m}(z)`
/// per end. The Bézier relations `q'(0) = 4 (B1 - B0)`, `q''(0) = 12 (B2 - 2 B1 + B0)`,
/// `q'''(0) = 24 (B3 - 3 B2 + 3 B1 - B0)` (and their mirror images at `t = 1`) give the inner
/// control points from each end:
///
/// ```text
/// left:  B1 = Q0 + q'(0)/4,  B2 = Q0 + q'(0)/2 + q''(0)/12,  B3 = Q0 + 3 q'(0)/4 + q''(0)/4 + q'''(0)/24
/// right: B3 = Q1 - q'(1)/4,  B2 = Q1 - q'(1)/2 + q''(1)/12,  B1 = Q1 - 3 q'(1)/4 + q''(1)/4 - q'''(1)/24
/// ```
///
/// and the twelve equations are `B_i(left) - B_i(right) = 0`, `i = 1, 2, 3`, in coordinates:
/// `F(z) = c + sum_{j,m} p_{j,m}(z) w_{j,m}` with constant `c`, `w_{j,m}` in R^12.
struct System {
    c: [f64; N],
    /// `w[j][m]`, `m` in the order of [`System::polys`], as its non-zero entries `(row, value)`.
    w: [[Vec<(usize, f64)>; 9]; 2],
    /// `|w[j][m]|`.
    w_norm: [[f64; 9]; 2],
}

impl System {
    fn new(a: &[[f64; 4]; 2], b: &[[f64; 4]; 2]) -> Self {
        let e = |i: usize| {
            let mut v = [0.0; 4];
            v[i] = 1.0;
            v
        };
        // weights[j][order][block]: the weight of q^(order+1)(j) in block B_{block+1}(left) - B_{block+1}(right).
        let weights: [[[f64; 3]; 3]; 2] = [
            // End 0: B1 gets q'/4; B2 gets q'/2 + q''/12; B3 gets 3q'/4 + q''/4 + q'''/24.
            [[0.25, 0.5, 0.75], [0.0, 1.0 / 12.0, 0.25], [0.0, 0.0, 1.0 / 24.0]],
            // End 1, subtracted: B1 = Q1 - 3q'/4 + q''/4 - q'''/24, B2 = Q1 - q'/2 + q''/12, B3 = Q1 - q'/4.
            [[0.75, 0.5, 0.25], [-0.25, -1.0 / 12.0, 0.0], [1.0 / 24.0, 0.0, 0.0]],
        ];
        let mut w = [[[0.0; N]; 9]; 2];
        for j in 0..2 {
            // (derivative order, vector) multiplied by each polynomial of `polys`.
            let vecs: [(usize, [f64; 4]); 9] = [
                (0, e(j)),
                (0, e(2 + j)),
                (1, e(j)),
                (1, e(2 + j)),
                (1, a[j]),
                (2, e(j)),
                (2, e(2 + j)),
                (2, a[j]),
                (2, b[j]),
            ];
            for (m, (order, v)) in vecs.iter().enumerate() {
                for blk in 0..3 {
                    for i in 0..4 {
                        w[j][m][4 * blk + i] = weights[j][*order][blk] * v[i];
                    }
                }
            }
        }
        // c = Q0 - Q1 in each block.
        let mut c = [0.0; N];
        for blk in 0..3 {
            c[4 * blk] = 1.0;
            c[4 * blk + 1] = -1.0;
        }
        let sparse = |v: &[f64; N]| v.iter().enumerate().filter(|e| *e.1 != 0.0).map(|(r, &x)| (r, x)).collect();
        System {
            c,
            w: [0, 1].map(|j| core::array::from_fn(|m| sparse(&w[j][m]))),
            w_norm: [0, 1].map(|j| core::array::from_fn(|m| norm(&w[j][m]))),
        }
    }

    /// The nine polynomials of one end and their gradients with respect to
    /// `(lambda_1, lambda_2, lambda_3, phi_1, phi_2, phi_3)` of that end.
    fn polys(z: &[f64; 6]) -> ([f64; 9], [[f64; 6]; 9]) {
        let [l1, l2, l3, f1, f2, f3] = *z;
        let p = [
            l1,
            f1,
            l2,
            2.0 * l1 * f1 + f2,
            f1 * f1,
            l3,
            3.0 * l2 * f1 + 3.0 * l1 * f2 + f3,
            3.0 * (l1 * f1 * f1 + f1 * f2),
            f1 * f1 * f1,
        ];
        let g = [
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [2.0 * f1, 0.0, 0.0, 2.0 * l1, 1.0, 0.0],
            [0.0, 0.0, 0.0, 2.0 * f1, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            [3.0 * f2, 3.0 * f1, 0.0, 3.0 * l2, 3.0 * l1, 1.0],
            [3.0 * f1 * f1, 0.0, 0.0, 6.0 * l1 * f1 + 3.0 * f2, 3.0 * f1, 0.0],
            [0.0, 0.0, 0.0, 3.0 * f1 * f1, 0.0, 0.0],
        ];
        (p, g)
    }

    /// `F(z)` and its Jacobian (rows: equations).
    fn eval(&self, x: &[f64; N]) -> ([f64; N], [[f64; N]; N]) {
        let (f, j, _) = self.eval_scaled(x);
        (f, j)
    }

    /// `F(z)`, its Jacobian and the size of its terms, `|c| + sum |p_{j,m}(z)| |w_{j,m}|`, the
    /// scale that rounding errors of `F` are relative to.
    fn eval_scaled(&self, x: &[f64; N]) -> ([f64; N], [[f64; N]; N], f64) {
        let mut scale = norm(&self.c);
        let mut f = self.c;
        let mut jac = [[0.0; N]; N];
        for j in 0..2 {
            let zj = [x[6 * j], x[6 * j + 1], x[6 * j + 2], x[6 * j + 3], x[6 * j + 4], x[6 * j + 5]];
            let (p, g) = Self::polys(&zj);
            for m in 0..9 {
                scale += p[m].abs() * self.w_norm[j][m];
                for &(r, w) in &self.w[j][m] {
                    f[r] += p[m] * w;
                    let row = &mut jac[r][6 * j..6 * j + 6];
                    for (jv, gv) in row.iter_mut().zip(&g[m]) {
                        *jv += gv * w;
                    }
                }
            }
        }
        (f, jac, scale)
    }
}

fn norm(v: &[f64; N]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solves `m y = rhs` (12x12) by Gaussian elimination with partial pivoting.
fn solve(mut m: [[f64; N]; N], mut rhs: [f64; N]) -> Option<[f64; N]> {
    for k in 0..N {
        let mut p = k;
        for i in k + 1..N {
            if m[i][k].abs() > m[p][k].abs() {
                p = i;
            }
        }
        if m[p][k] == 0.0 || m[p][k].is_nan() {
            return None;
        }
        m.swap(k, p);
        rhs.swap(k, p);
        let (pivot, pivot_rhs) = (m[k], rhs[k]);
        for (row, r) in m.iter_mut().zip(rhs.iter_mut()).skip(k + 1) {
            let f = row[k] / pivot[k];
            for (x, p) in row.iter_mut().zip(&pivot).skip(k) {
                *x -= f * p;
            }
            *r -= f * pivot_rhs;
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

/// `F` and its Jacobian in the variables `y`, where `y = z` except `y_3 = ln phi_{0,1}`,
/// `y_9 = ln phi_{1,1}`: the search then stays among `phi_{j,1} > 0`, and cannot approach the
/// degenerate limit `phi_{j,1} -> 0` without `y` diverging.
fn eval_log(sys: &System, y: &[f64; N]) -> ([f64; N], [[f64; N]; N], f64) {
    let mut x = *y;
    x[3] = y[3].exp();
    x[9] = y[9].exp();
    let (f, mut j, scale) = sys.eval_scaled(&x);
    for row in j.iter_mut() {
        row[3] *= x[3];
        row[9] *= x[9];
    }
    (f, j, scale)
}

/// Levenberg–Marquardt (Marquardt's diagonal scaling) in the variables of [`eval_log`] from `y`,
/// the variables with `frozen[i]` held fixed; at most `iterations` steps, stopping at
/// `|F| <= tol` times the size of its terms. `None` when it stalls or `phi_{j,1}` leaves `[1e-6, 1e6]`.
fn levenberg_marquardt(
    mut y: [f64; N],
    sys: &System,
    frozen: &[bool; N],
    iterations: usize,
    tol: f64,
) -> Option<[f64; N]> {
    let (mut f, mut j, mut scale) = eval_log(sys, &y);
    let mut mu = 1e-3;
    let bound = 1e6f64.ln();
    for _ in 0..iterations {
        let fn0 = norm(&f);
        if fn0 <= tol * scale {
            break;
        }
        // J^T J + mu diag(J^T J), J^T F.
        let mut jtj = [[0.0; N]; N];
        let mut jtf = [0.0; N];
        for r in 0..N {
            for p in 0..N {
                if frozen[p] {
                    continue;
                }
                jtf[p] += j[r][p] * f[r];
                for q in 0..N {
                    if !frozen[q] {
                        jtj[p][q] += j[r][p] * j[r][q];
                    }
                }
            }
        }
        for p in 0..N {
            if frozen[p] {
                jtj[p][p] = 1.0;
            }
        }
        let mut accepted = false;
        for _ in 0..10 {
            let mut m = jtj;
            for p in 0..N {
                m[p][p] += mu * jtj[p][p].max(1e-12);
            }
            let Some(step) = solve(m, jtf.map(|v| -v)) else { break };
            let yn: [f64; N] = core::array::from_fn(|i| y[i] + step[i]);
            let (fnew, jnew, snew) = eval_log(sys, &yn);
            if norm(&fnew) < fn0 {
                (y, f, j, scale) = (yn, fnew, jnew, snew);
                mu = (mu / 3.0).max(1e-12);
                accepted = true;
                break;
            }
            mu *= 4.0;
        }
        if !accepted || y[3].abs() > bound || y[9].abs() > bound || y.iter().any(|v| !v.is_finite() || v.abs() >= 1e8) {
            return None;
        }
    }
    Some(y)
}

/// One start: Levenberg–Marquardt for the ten other unknowns with `phi_{0,1}`, `phi_{1,1}` fixed
/// at their starting values (a cheap way to bring the start near the solution manifold), then
/// Newton's method with backtracking for all twelve. Returns `z` and the number of Newton steps
/// if `|F| <= 1e-13` times the size of its terms.
fn solve_from(start: [f64; N], sys: &System) -> Option<([f64; N], usize)> {
    let mut y = start;
    y[3] = start[3].ln();
    y[9] = start[9].ln();
    let mut frozen = [false; N];
    frozen[3] = true;
    frozen[9] = true;
    if let Some(y1) = levenberg_marquardt(y, sys, &frozen, 15, 1e-10) {
        y = y1;
    }
    // Newton's method with backtracking on |F|.
    let (mut f, mut j, mut scale) = eval_log(sys, &y);
    let bound = 1e6f64.ln();
    let mut steps = 0;
    for it in 0..60 {
        let fn0 = norm(&f);
        if fn0 <= 1e-14 * scale {
            break;
        }
        steps = it + 1;
        let step = solve(j, f.map(|v| -v))?;
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..20 {
            let yn: [f64; N] = core::array::from_fn(|i| y[i] + t * step[i]);
            let (fnew, jnew, snew) = eval_log(sys, &yn);
            if norm(&fnew) < fn0 {
                (y, f, j, scale) = (yn, fnew, jnew, snew);
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        // Give up on starts that stall far from a solution.
        let stalled = it >= 30 && fn0 > 1e-4 * scale;
        if !accepted || stalled || y[3].abs() > bound || y[9].abs() > bound {
            break;
        }
    }
    let mut z = y;
    z[3] = y[3].exp();
    z[9] = y[9].exp();
    (norm(&f) <= 1e-13 * scale).then_some((z, steps))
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

/// What the random starts found on one segment.
struct Found {
    /// Distinct admissible `(phi_{0,1}, phi_{1,1})`, increasing in `u = phi_{0,1} phi_{1,1}`.
    admissible: Vec<(f64, f64)>,
    /// How many starts reached each of them.
    hits: Vec<usize>,
    /// Starts that converged.
    converged: usize,
    /// Newton steps of each converged start.
    steps: Vec<usize>,
}

fn brute_force(sys: &System, rng: &mut Rng) -> Found {
    let mut out = Found { admissible: Vec::new(), hits: Vec::new(), converged: 0, steps: Vec::new() };
    for _ in 0..STARTS {
        let Some((x, steps)) = solve_from(random_start(rng), sys) else { continue };
        out.converged += 1;
        out.steps.push(steps);
        let (p0, p1) = (x[3], x[9]);
        assert!(p0 > 0.0 && p1 > 0.0);
        if let Some(k) = out.admissible.iter().position(|&(q0, q1)| rel_diff(p0, q0) < 1e-6 && rel_diff(p1, q1) < 1e-6)
        {
            out.hits[k] += 1;
        } else {
            out.admissible.push((p0, p1));
            out.hits.push(1);
        }
    }
    let mut order: Vec<usize> = (0..out.admissible.len()).collect();
    order.sort_by(|&x, &y| {
        let (a, b) = (out.admissible[x], out.admissible[y]);
        (a.0 * a.1).total_cmp(&(b.0 * b.1))
    });
    out.admissible = order.iter().map(|&k| out.admissible[k]).collect();
    out.hits = order.iter().map(|&k| out.hits[k]).collect();
    out
}

/// `|F|` of the system at a candidate's reported `lambda`, `phi`.
fn residual_at(sys: &System, c: &Candidate) -> f64 {
    let x = [
        c.lambda[0][0],
        c.lambda[0][1],
        c.lambda[0][2],
        c.phi[0][0],
        c.phi[0][1],
        c.phi[0][2],
        c.lambda[1][0],
        c.lambda[1][1],
        c.lambda[1][2],
        c.phi[1][0],
        c.phi[1][1],
        c.phi[1][2],
    ];
    norm(&sys.eval(&x).0)
}

#[test]
fn twelve_equations_by_newton_match_the_candidates() {
    let mut rng = Rng::new(0x5eed_b10c_0ddf_00d5);
    let mut start_rng = Rng::new(0x0123_4567_89ab_cdef);
    let (mut with, mut without) = (0, 0);
    let mut failures = Vec::new();
    let mut max_err = 0.0f64;
    let mut histogram = [0usize; 5];
    let (mut starts, mut min_hits) = (0, usize::MAX);
    let mut all_steps: Vec<usize> = Vec::new();
    println!(
        "{:>4} {:>5} {:>9} {:>6} {:>12} {:>9}  solver (phi_01, phi_11) and |F| at them",
        "seg", "cands", "converged", "found", "hits", "max rel"
    );
    let mut tried = 0;
    while (with < 30 || without < 10) && tried < 2000 {
        tried += 1;
        let d = random_segment(&mut rng);
        let Ok(analysis) = solve_segment(&d) else { continue };
        let n = analysis.candidates.len();
        // Keep moderately scaled, well-conditioned segments, where random starts of the size of
        // `random_start` can be expected to reach every solution.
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
        let (a, b) = frame_coords(&d).unwrap();
        let sys = System::new(&a, &b);
        let found = brute_force(&sys, &mut start_rng);
        starts += STARTS;
        all_steps.extend(&found.steps);
        min_hits = found.hits.iter().fold(min_hits, |m, &h| m.min(h));
        let solver: Vec<(f64, f64)> = analysis.candidates.iter().map(|c| (c.phi[0][0], c.phi[1][0])).collect();
        let at_solver: Vec<String> =
            analysis.candidates.iter().map(|c| format!("{:.1e}", residual_at(&sys, c))).collect();
        let mut err = 0.0f64;
        let mut ok = found.admissible.len() == solver.len();
        if ok {
            for (f, s) in found.admissible.iter().zip(&solver) {
                err = err.max(rel_diff(f.0, s.0)).max(rel_diff(f.1, s.1));
            }
            ok = err <= 1e-8;
            max_err = max_err.max(err);
        }
        println!(
            "{:>4} {:>5} {:>9} {:>6} {:>12} {:>9.1e}  {:?} {:?}",
            tried,
            n,
            found.converged,
            found.admissible.len(),
            format!("{:?}", found.hits),
            err,
            solver.iter().map(|p| format!("({:.6}, {:.6})", p.0, p.1)).collect::<Vec<_>>(),
            at_solver
        );
        if !ok {
            failures.push(format!(
                "segment {tried}: solver (phi_01, phi_11) = {solver:?}, Newton found {:?}\n  data: {d:?}",
                found.admissible
            ));
        }
    }
    println!(
        "compared {with} segments with candidates and {without} without ({starts} starts); candidate-count histogram \
         {histogram:?}; max rel. \
         (phi_01, phi_11) difference {max_err:.2e}; fewest starts reaching a solution: {min_hits}"
    );
    all_steps.sort_unstable();
    if let Some(&max) = all_steps.last() {
        println!(
            "converged starts: {}; Newton steps median {}, 90th percentile {}, max {max}",
            all_steps.len(),
            all_steps[all_steps.len() / 2],
            all_steps[all_steps.len() * 9 / 10]
        );
    }
    for f in &failures {
        println!("MISMATCH {f}");
    }
    assert!(with >= 30 && without >= 10, "not enough suitable random segments");
    assert!(failures.is_empty(), "{} segments: brute force differs from the solver", failures.len());
}
