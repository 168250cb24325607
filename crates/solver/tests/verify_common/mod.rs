//! Shared helpers of the independent verification tests (`conditions.rs`, `brute_force.rs`,
//! `extended_precision.rs`, `paper_examples.rs`).
//!
//! Nothing here reuses the solver's formulas: a solved segment is checked against the defining
//! conditions (3) of the paper from its control points alone ([`verify_candidate`]), and the
//! frame coordinates (7), (8) are computed by an own 4x4 elimination ([`frame_coords`]).
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code
#![allow(dead_code)]

use g3motion_solver::examples::curve38;
use g3motion_solver::trajectory::{CurveGeometry, RationalBezier8};
use g3motion_solver::{Candidate, Motion, Project, SegmentData};
use glam::{DVec3, DVec4};

/// Relative tolerance of the residual of (3) at each end, for each derivative order.
pub const RESIDUAL_TOL: f64 = 1e-9;
/// Relative tolerance of the agreement of recovered and reported `lambda`, `phi`.
pub const PARAM_TOL: f64 = 1e-8;
/// Tolerance of the standard form (5), `q(j) = Q_j`, relative to `|Q_j|`.
pub const END_TOL: f64 = 1e-14;

// ---------------------------------------------------------------------------------------------
// Deterministic random numbers.

/// xorshift64* (Vigna), enough for reproducible test data.
pub struct Rng(u64);

impl Rng {
    /// A generator from a non-zero seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed.max(1))
    }
    /// Uniform in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in `[a, b)`.
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next_f64()
    }
    /// Log-uniform in `[a, b)`, `0 < a < b`.
    pub fn log_range(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.next_f64()).exp()
    }
    /// A vector with independent components uniform in `[-s, s)`.
    pub fn vec4(&mut self, s: f64) -> DVec4 {
        DVec4::new(self.range(-s, s), self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }
    /// A unit vector of R^4 (rejection sampling in the ball).
    pub fn unit4(&mut self) -> DVec4 {
        loop {
            let v = self.vec4(1.0);
            let n = v.length();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

/// A random segment: unit `Q_0, Q_1` with `<Q_0, Q_1> > 0`, `U_j` mostly orthogonal to `Q_j`
/// (plus a small component along it), `U^[2]`, `U^[3]` arbitrary.
pub fn random_segment(rng: &mut Rng) -> SegmentData {
    let q0 = rng.unit4();
    let mut q1 = rng.unit4();
    if q0.dot(q1) < 0.0 {
        q1 = -q1;
    }
    let q = [q0, q1];
    let u = q.map(|qj| {
        let w = rng.vec4(1.5);
        let t = w - qj * w.dot(qj);
        t + qj * rng.range(-0.2, 0.2)
    });
    let u2 = [rng.vec4(3.0), rng.vec4(3.0)];
    let u3 = [rng.vec4(8.0), rng.vec4(8.0)];
    SegmentData { q, u, u2, u3 }
}

/// The segments of curve (38) sampled with its exact derivatives (`examples::curve38`) at
/// spacing `h` over `s` in `[0, s_end]`: keyframe `i` at `s = i h`. The derivative data refer
/// to the parameter `s`; for segment `[s_i, s_i + h]` they are those of (39).
pub fn dense_curve38(h: f64, s_end: f64) -> Vec<SegmentData> {
    let n = (s_end / h).round() as usize;
    let d: Vec<[DVec4; 4]> = (0..=n).map(|i| curve38(i as f64 * h)).collect();
    (1..=n)
        .map(|l| SegmentData {
            q: [d[l - 1][0], d[l][0]],
            u: [d[l - 1][1], d[l][1]],
            u2: [d[l - 1][2], d[l][2]],
            u3: [d[l - 1][3], d[l][3]],
        })
        .collect()
}

/// The path of an example project.
pub fn example_path(name: &str) -> String {
    format!("{}/../../assets/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The motion of `assets/examples/example{k}.json`.
pub fn example_motion(k: usize) -> Motion {
    let text = std::fs::read_to_string(example_path(&format!("example{k}.json"))).unwrap();
    let project = Project::from_json(&text).unwrap();
    Motion::new(&project).unwrap()
}

// ---------------------------------------------------------------------------------------------
// Small dense linear algebra.

/// Solves `A x = b` for a 4x4 `A` given by columns, by Gaussian elimination with partial
/// pivoting. `None` if a pivot vanishes.
pub fn solve4(cols: [DVec4; 4], b: DVec4) -> Option<[f64; 4]> {
    let mut m = [[0.0f64; 5]; 4];
    for r in 0..4 {
        for (c, col) in cols.iter().enumerate() {
            m[r][c] = col[r];
        }
        m[r][4] = b[r];
    }
    for k in 0..4 {
        let p = (k..4).max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))?;
        if m[p][k] == 0.0 {
            return None;
        }
        m.swap(k, p);
        let pivot = m[k];
        for row in m.iter_mut().skip(k + 1) {
            let f = row[k] / pivot[k];
            for (x, p) in row.iter_mut().zip(&pivot).skip(k) {
                *x -= f * p;
            }
        }
    }
    let mut x = [0.0; 4];
    for k in (0..4).rev() {
        let mut s = m[k][4];
        for c in k + 1..4 {
            s -= m[k][c] * x[c];
        }
        x[k] = s / m[k][k];
    }
    Some(x)
}

/// Coordinates of the two ends' `U^[2]` (or `U^[3]`) in the frame (6): `[j][i]`.
pub type Coords = [[f64; 4]; 2];

/// Coordinates `alpha[j]`, `beta[j]` of `U_j^[2]`, `U_j^[3]` in the frame `(Q_0, Q_1, U_0, U_1)`,
/// (7) and (8), by [`solve4`], with one step of iterative refinement.
pub fn frame_coords(d: &SegmentData) -> Option<(Coords, Coords)> {
    let cols = [d.q[0], d.q[1], d.u[0], d.u[1]];
    let solve = |b: DVec4| -> Option<[f64; 4]> {
        let x = solve4(cols, b)?;
        let r = b - (cols[0] * x[0] + cols[1] * x[1] + cols[2] * x[2] + cols[3] * x[3]);
        let dx = solve4(cols, r)?;
        Some([x[0] + dx[0], x[1] + dx[1], x[2] + dx[2], x[3] + dx[3]])
    };
    let a = [solve(d.u2[0])?, solve(d.u2[1])?];
    let b = [solve(d.u3[0])?, solve(d.u3[1])?];
    Some((a, b))
}

/// Linear least squares `min |sum_k x_k cols[k] - b|` for `N <= 4` columns in R^4, by modified
/// Gram–Schmidt with reorthogonalisation. Returns `(x, residual vector)`.
pub fn lstsq<const N: usize>(cols: [DVec4; N], b: DVec4) -> ([f64; N], DVec4) {
    // Q R = A with Q orthonormal columns, R upper triangular.
    let mut q = cols;
    let mut r = [[0.0f64; N]; N];
    for k in 0..N {
        for _pass in 0..2 {
            for i in 0..k {
                let c = q[i].dot(q[k]);
                r[i][k] += c;
                q[k] -= q[i] * c;
            }
        }
        r[k][k] = q[k].length();
        q[k] /= r[k][k];
    }
    // x = R^-1 Q^T b, with b's residual reorthogonalised.
    let mut rhs = [0.0f64; N];
    let mut res = b;
    for _pass in 0..2 {
        for k in 0..N {
            let c = q[k].dot(res);
            rhs[k] += c;
            res -= q[k] * c;
        }
    }
    let mut x = [0.0f64; N];
    for k in (0..N).rev() {
        let mut s = rhs[k];
        for c in k + 1..N {
            s -= r[k][c] * x[c];
        }
        x[k] = s / r[k][k];
    }
    (x, res)
}

// ---------------------------------------------------------------------------------------------
// Quartic Bézier curves.

/// `q^(k)(t)`, `k = 0..=3`, at `t = 0` and `t = 1` from the control points of a quartic in the
/// Bernstein basis: `q'(0) = 4 (B1 - B0)`, `q''(0) = 12 (B2 - 2 B1 + B0)`,
/// `q'''(0) = 24 (B3 - 3 B2 + 3 B1 - B0)`, and symmetrically at `t = 1`.
pub fn end_derivatives(b: &[DVec4; 5]) -> [[DVec4; 4]; 2] {
    let left =
        [b[0], (b[1] - b[0]) * 4.0, (b[2] - b[1] * 2.0 + b[0]) * 12.0, (b[3] - (b[2] - b[1]) * 3.0 - b[0]) * 24.0];
    let right =
        [b[4], (b[4] - b[3]) * 4.0, (b[4] - b[3] * 2.0 + b[2]) * 12.0, (b[4] - (b[3] - b[2]) * 3.0 - b[1]) * 24.0];
    [left, right]
}

/// `q(t)` and `q'(t)` by de Casteljau's algorithm.
pub fn eval_quartic(b: &[DVec4; 5], t: f64) -> (DVec4, DVec4) {
    let s = 1.0 - t;
    let mut w = *b;
    for level in 1..4 {
        for i in 0..5 - level {
            w[i] = w[i] * s + w[i + 1] * t;
        }
    }
    let d = (w[1] - w[0]) * 4.0;
    (w[0] * s + w[1] * t, d)
}

/// Arc length of the quartic in R^4 by composite 5-point Gauss–Legendre quadrature on
/// `panels` panels (independent of the solver's 8-point rule).
pub fn quartic_length(b: &[DVec4; 5], panels: usize) -> f64 {
    const X: [f64; 5] =
        [0.0, 0.538_469_310_105_683_1, -0.538_469_310_105_683_1, 0.906_179_845_938_664, -0.906_179_845_938_664];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    let h = 1.0 / panels as f64;
    let mut s = 0.0;
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * h;
        for k in 0..5 {
            s += W[k] * 0.5 * h * eval_quartic(b, mid + 0.5 * h * X[k]).1.length();
        }
    }
    s
}

// ---------------------------------------------------------------------------------------------
// The check of a solved segment against (3).

/// `x <= tol`, false for NaN.
pub fn within(x: f64, tol: f64) -> bool {
    x <= tol
}

/// What [`verify_candidate`] measured on one candidate.
#[derive(Clone, Debug)]
pub struct Verification {
    /// `|q(j) - Q_j| / |Q_j|`, the standard form (5).
    pub end_error: [f64; 2],
    /// Relative residual of (3) at end `j` for derivative order `k = 1, 2, 3`: the norm of the
    /// least-squares residual, less the rounding error the control points carry into that
    /// derivative ([`derivative_noise`]), over the sum of the norms of the terms of (3) (the
    /// left-hand side `q^(k)(j)` and every term of the right-hand side).
    pub residual: [[f64; 3]; 2],
    /// `lambda_{j,1..3}` recovered by least squares.
    pub lambda: [[f64; 3]; 2],
    /// `phi_{j,1..3}` recovered by least squares.
    pub phi: [[f64; 3]; 2],
    /// Largest disagreement of the recovered `lambda`, `phi` with the candidate's, each relative to
    /// `max(|reported|, |q^(k)(j)| / min(|Q_j|, |U_j|))` (the scale of the coefficient of `Q_j`
    /// or `U_j` in the order-`k` condition; it covers coefficients that are cancelling sums).
    pub param_error: f64,
}

impl Verification {
    /// The largest relative residual of (3).
    pub fn max_residual(&self) -> f64 {
        self.residual.iter().flatten().fold(0.0, |a: f64, &b| a.max(b))
    }
    /// Whether every check passes; otherwise what failed.
    pub fn check(&self, cand: &Candidate) -> Result<(), String> {
        let mut why = Vec::new();
        if !(within(self.end_error[0], END_TOL) && within(self.end_error[1], END_TOL)) {
            why.push(format!("standard form (5): |q(j) - Q_j| = {:?}", self.end_error));
        }
        if !within(self.max_residual(), RESIDUAL_TOL) {
            why.push(format!("residual of (3) {:?} > {RESIDUAL_TOL:e}", self.residual));
        }
        if !(self.phi[0][0] > 0.0 && self.phi[1][0] > 0.0) {
            why.push(format!("phi_01, phi_11 = {}, {} not positive", self.phi[0][0], self.phi[1][0]));
        }
        if !within(self.param_error, PARAM_TOL) {
            why.push(format!(
                "recovered phi {:?} lambda {:?} vs reported phi {:?} lambda {:?}: rel. diff {:e}",
                self.phi, self.lambda, cand.phi, cand.lambda, self.param_error
            ));
        }
        if why.is_empty() { Ok(()) } else { Err(why.join("; ")) }
    }
}

/// Checks a solved segment from its control points alone.
///
/// At each end `j` the derivatives `q^(k)(j)`, `k = 1..3`, are taken from `B_0..B_4`
/// ([`end_derivatives`]); then (3) with `lambda_{j,0} = 1` (5) is solved for the unknowns by
/// three successive least-squares problems in R^4:
///
/// 1. `q'(j) = lambda_{j,1} Q_j + phi_{j,1} U_j` (4x2);
/// 2. `q''(j) - phi_{j,1}^2 U_j^[2] = lambda_{j,2} Q_j + X U_j` (4x2), `X = 2 lambda_{j,1} phi_{j,1} + phi_{j,2}`;
/// 3. `q'''(j) - phi_{j,1}^3 U_j^[3] - 3 (lambda_{j,1} phi_{j,1}^2 + phi_{j,1} phi_{j,2}) U_j^[2]
///    = lambda_{j,3} Q_j + Y U_j` (4x2), `Y = 3 lambda_{j,2} phi_{j,1} + 3 lambda_{j,1} phi_{j,2} + phi_{j,3}`.
///
/// The coefficients of `U^[2]` and `U^[3]` are imposed, not fitted, so a small residual of
/// step 2 and 3 tests them too (`U^[2]`, `U^[3]` are generically outside `span(Q, U)`).
pub fn verify_candidate(data: &SegmentData, cand: &Candidate) -> Verification {
    let d = end_derivatives(&cand.control_points);
    let noise = derivative_noise(&cand.control_points);
    let mut v = Verification {
        end_error: [0.0; 2],
        residual: [[0.0; 3]; 2],
        lambda: [[0.0; 3]; 2],
        phi: [[0.0; 3]; 2],
        param_error: 0.0,
    };
    for (j, dj) in d.iter().enumerate() {
        let (q, u, u2, u3) = (data.q[j], data.u[j], data.u2[j], data.u3[j]);
        v.end_error[j] = (dj[0] - q).length() / q.length();
        // 1.
        let excess = |r: DVec4, k: usize, size: f64| (r.length() - noise[j][k]).max(0.0) / size;
        let ([l1, f1], r1) = lstsq([q, u], dj[1]);
        v.residual[j][0] = excess(r1, 0, dj[1].length() + (q * l1).length() + (u * f1).length());
        // 2.
        let t2 = u2 * (f1 * f1);
        let ([l2, x], r2) = lstsq([q, u], dj[2] - t2);
        let f2 = x - 2.0 * l1 * f1;
        v.residual[j][1] = excess(r2, 1, dj[2].length() + t2.length() + (q * l2).length() + (u * x).length());
        // 3.
        let t3a = u3 * (f1 * f1 * f1);
        let t3b = u2 * (3.0 * (l1 * f1 * f1 + f1 * f2));
        let ([l3, y], r3) = lstsq([q, u], dj[3] - t3a - t3b);
        let f3 = y - 3.0 * l2 * f1 - 3.0 * l1 * f2;
        v.residual[j][2] =
            excess(r3, 2, dj[3].length() + t3a.length() + t3b.length() + (q * l3).length() + (u * y).length());
        v.lambda[j] = [l1, l2, l3];
        v.phi[j] = [f1, f2, f3];
        let base = q.length().min(u.length());
        for k in 0..3 {
            let scale_k = (dj[k + 1].length() + noise[j][k] / 1e-8) / base;
            for (rec, rep) in [(v.lambda[j][k], cand.lambda[j][k]), (v.phi[j][k], cand.phi[j][k])] {
                let e = (rec - rep).abs() / rep.abs().max(scale_k);
                v.param_error = v.param_error.max(if e.is_nan() { f64::INFINITY } else { e });
            }
        }
    }
    v
}

/// The rounding error carried by the end derivatives taken from `f64` control points: the
/// order-`k` difference `n!/(n-k)! sum_i (-1)^i binom(k, i) B_i` of points each known to a few
/// units of the last place is uncertain by `n!/(n-k)! sum_i binom(k, i) |B_i| 8u`. A residual of
/// (3) below that says nothing about the formulas; the checks measure the excess over it.
pub fn derivative_noise(b: &[DVec4; 5]) -> [[f64; 3]; 2] {
    let u = f64::EPSILON / 2.0;
    let f = [4.0, 12.0, 24.0];
    let binom = |k: usize, i: usize| [[1.0, 1.0, 0.0, 0.0], [1.0, 2.0, 1.0, 0.0], [1.0, 3.0, 3.0, 1.0]][k - 1][i];
    let mut out = [[0.0; 3]; 2];
    for k in 1..=3 {
        let left: f64 = (0..=k).map(|i| binom(k, i) * b[i].length()).sum();
        let right: f64 = (0..=k).map(|i| binom(k, i) * b[4 - i].length()).sum();
        out[0][k - 1] = f[k - 1] * left * 8.0 * u;
        out[1][k - 1] = f[k - 1] * right * 8.0 * u;
    }
    out
}

/// `|a - b| / max(|a|, |b|)` (0 when both vanish).
pub fn rel_diff(a: f64, b: f64) -> f64 {
    let m = a.abs().max(b.abs());
    if m == 0.0 { 0.0 } else { (a - b).abs() / m }
}

// ---------------------------------------------------------------------------------------------
// G^3 of body-point trajectories.

/// A trajectory's jet `[p, p', p'', p''']` at an end (`t = 0` or `1`) with a first-order bound
/// of the rounding error of each derivative. The derivatives are those of
/// `RationalBezier8::derivatives`: the homogeneous Bernstein coefficients `(w_k P_k, w_k)`
/// differenced (`8!/(8-k)! Delta^k`), then `p = N / r`, `p' = (N' - p r') / r`, ... . Each
/// coefficient is taken to carry [`COEFFICIENT_ULPS`] units of rounding relative to its size (it
/// is a sum of products of control points), the differences the sum of their errors, and every
/// step of the quotient rule its terms' errors plus four roundings of their magnitudes.
pub fn jet_with_errors(c: &RationalBezier8, end: usize) -> ([DVec3; 4], [f64; 4]) {
    let u = f64::EPSILON / 2.0;
    let h = c.homogeneous();
    let coef = |i: usize| if end == 0 { h[i] } else { h[8 - i] };
    let sign: f64 = if end == 0 { 1.0 } else { -1.0 };
    let binom = |k: usize, i: usize| {
        [[1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [1.0, 2.0, 1.0, 0.0], [1.0, 3.0, 3.0, 1.0]][k][i]
    };
    let falling = [1.0, 8.0, 56.0, 336.0];
    let mut n = [DVec3::ZERO; 4];
    let mut r = [0.0; 4];
    let (mut dn, mut dr) = ([0.0; 4], [0.0; 4]);
    for k in 0..4 {
        let mut d = DVec4::ZERO;
        let (mut mn, mut mr) = (0.0, 0.0);
        for i in 0..=k {
            let s = if (k - i) % 2 == 0 { 1.0 } else { -1.0 };
            let ci = coef(i);
            d += ci * (s * binom(k, i));
            mn += binom(k, i) * ci.truncate().length();
            mr += binom(k, i) * ci.w.abs();
        }
        let f = falling[k] * sign.powi(k as i32);
        n[k] = d.truncate() * f;
        r[k] = d.w * f;
        dn[k] = falling[k] * mn * COEFFICIENT_ULPS * u;
        dr[k] = falling[k] * mr * COEFFICIENT_ULPS * u;
    }
    let mut p = [DVec3::ZERO; 4];
    let mut e = [0.0; 4];
    for k in 0..4 {
        let mut acc = n[k];
        let (mut err, mut size) = (dn[k], n[k].length());
        for j in 0..k {
            let b = binom(k, j);
            acc -= p[j] * (b * r[k - j]);
            err += b * (e[j] * r[k - j].abs() + p[j].length() * dr[k - j]);
            size += b * p[j].length() * r[k - j].abs();
        }
        p[k] = acc / r[0];
        e[k] = (err + 4.0 * u * size) / r[0].abs() + p[k].length() * dr[0] / r[0].abs();
    }
    (p, e)
}

/// Units of rounding assumed in each homogeneous coefficient of a trajectory (a sum of up to 25
/// products of three quaternions and the degree-elevated translation): 64.
pub const COEFFICIENT_ULPS: f64 = 64.0;

/// First-order bound of the error of the curvature `kappa = |p' x p''| / v^3` (`v = |p'|`)
/// from a jet with absolute errors `e` ([`jet_with_errors`]): `|db| <= e_1 |p''| + |p'| e_2`,
/// `dkappa <= |db| / v^3 + 3 kappa e_1 / v`.
pub fn curvature_rounding(d: &[DVec3; 4], e: &[f64; 4]) -> f64 {
    let v = d[1].length();
    let kappa = d[1].cross(d[2]).length() / (v * v * v);
    let db = e[1] * d[2].length() + v * e[2];
    let err = db / (v * v * v) + 3.0 * kappa * e[1] / v;
    if err.is_nan() { f64::INFINITY } else { err }
}

/// First-order bound of the error of the torsion `tau = (p' x p'') . p''' / |b|^2`
/// (`b = p' x p''`) from a jet with absolute errors `e` ([`jet_with_errors`]):
/// `|db| <= e_1 |p''| + |p'| e_2`, `dtau <= (|db| |p'''| + |b| e_3) / |b|^2 + 2 |tau| |db| / |b|`.
pub fn torsion_rounding(d: &[DVec3; 4], e: &[f64; 4]) -> f64 {
    let b = d[1].cross(d[2]);
    let bl = b.length();
    let tau = b.dot(d[3]) / (bl * bl);
    let db = e[1] * d[2].length() + d[1].length() * e[2];
    let err = (db * d[3].length() + bl * e[3]) / (bl * bl) + 2.0 * tau.abs() * db / bl;
    if err.is_nan() { f64::INFINITY } else { err }
}

/// First-order bound of the error of `kappa' = b^ . b' / v^4 - 3 |b| (p' . p'') / v^6`
/// (`b = p' x p''`, `b' = p' x p'''`, `v = |p'|`; [`CurveGeometry`]) from a jet with absolute
/// errors `e`: with `|db| <= e_1 |p''| + |p'| e_2`, `|db'| <= e_1 |p'''| + |p'| e_3`,
/// `|d(p' . p'')| <= e_1 |p''| + |p'| e_2`, `dv <= e_1`:
/// `(|b'| |db| / |b| + |db'| + 4 |b^ . b'| dv / v) / v^4 + 3 (|db| |p' . p''| + |b| |d(p' . p'')|
/// + 6 |b| |p' . p''| dv / v) / v^6`.
pub fn dkappa_rounding(d: &[DVec3; 4], e: &[f64; 4]) -> f64 {
    let v = d[1].length();
    let b = d[1].cross(d[2]);
    let bl = b.length();
    let b1 = d[1].cross(d[3]);
    let dot = d[1].dot(d[2]).abs();
    let db = e[1] * d[2].length() + v * e[2];
    let db1 = e[1] * d[3].length() + v * e[3];
    let ddot = e[1] * d[2].length() + v * e[2];
    let err = (b1.length() * db / bl + db1 + 4.0 * (b.dot(b1) / bl).abs() * e[1] / v) / v.powi(4)
        + 3.0 * (db * dot + bl * ddot + 6.0 * bl * dot * e[1] / v) / v.powi(6);
    if err.is_nan() { f64::INFINITY } else { err }
}

/// G^3 by its definition: how far the right-hand jet `[p, p', p'', p''']` at a knot is from a
/// regular reparameterisation of the left-hand one, `p'_R = a p'_L`,
/// `p''_R = a^2 p''_L + b p'_L`, `p'''_R = a^3 p'''_L + 3 a b p''_L + c p'_L` (the chain rule;
/// `a`, `b`, `c` fitted by least squares in that order). The residuals of the second and
/// third orders, each relative to the sum of the norms of its terms: free of the divisions by
/// the speed and by the curvature that the Frenet quantities carry. The sums are floored at
/// `v^2 / L` and `v^3 / L^2` (`v = |p'_R|`, `L` the trajectory's size): derivatives of a
/// straight path's jet at the rounding level of those scales are no jump, as the `1 / L^2` floor
/// of the Frenet comparison says.
pub fn reparameterisation_residual(left: &[DVec3; 4], right: &[DVec3; 4], size: f64) -> [f64; 2] {
    let v = right[1].length();
    let t = left[1];
    let along = |v: DVec3| v.dot(t) / t.length_squared();
    let a = along(right[1]);
    let r2 = right[2] - left[2] * (a * a);
    let b = along(r2);
    let e2 =
        (r2 - t * b).length() / (right[2].length() + (left[2] * (a * a)).length() + (t * b).length()).max(v * v / size);
    let r3 = right[3] - left[3] * (a * a * a) - left[2] * (3.0 * a * b);
    let c = along(r3);
    let e3 = (r3 - t * c).length()
        / (right[3].length()
            + (left[3] * (a * a * a)).length()
            + (left[2] * (3.0 * a * b)).length()
            + (t * c).length())
        .max(v * v * v / (size * size));
    [e2, e3].map(|e| if e.is_nan() { 0.0 } else { e })
}

/// The jumps of tangent, curvature, torsion and d(curvature)/ds at the interior knots of the
/// trajectories of `points`, each relative to a scale that stays meaningful on straight and
/// planar trajectories: with `L` the size (bounding-box diagonal) of the whole trajectory,
/// curvature jumps relative to `max(kappa, 1/L)`, torsion jumps relative to
/// `max(|tau|, kappa, 1/L)`, d(kappa)/ds jumps relative to `max(|dkappa/ds|, kappa^2, 1/L^2)`.
/// Where `kappa L < 1e-6` (a nearly straight point: no osculating plane, so `N`, `tau` and
/// `kappa'` are ill-conditioned, and at a slow point the curvature divides rounding by `v^3`)
/// torsion is skipped and curvature and `kappa'` are measured by the definition of G^2 and G^3,
/// [`reparameterisation_residual`]; so is torsion where `p'` and `p''` are parallel to 1e-6.
/// Knots
/// where the point is at rest (speed below `1e-9 L` per unit parameter) are skipped and counted:
/// there is no tangent to compare. Returns `(worst jumps, knots compared, knots at rest)`.
pub fn g3_jumps(m: &Motion, points: &[DVec3], name: &str) -> ([f64; 4], usize, usize) {
    let mut worst = [0.0f64; 4];
    let (mut compared, mut resting) = (0, 0);
    for &ph in points {
        let curves: Vec<_> = m.segments().iter().map(|s| s.trajectory(ph).expect("solved")).collect();
        let size = trajectory_size(&curves);
        for l in 1..curves.len() {
            let ((dl, el), (dr, er)) = (jet_with_errors(&curves[l - 1], 1), jet_with_errors(&curves[l], 0));
            if dl[1].length().min(dr[1].length()) < 1e-9 * size {
                resting += 1;
                continue;
            }
            let e = knot_jumps(&dl, &dr, &el, &er, size);
            if e.iter().any(|x| x.is_nan() || *x > 1e-8) {
                let (a, b) = (CurveGeometry::new(&dl), CurveGeometry::new(&dr));
                println!(
                    "  {name}, p^ {ph}, knot {l}: jumps {e:?}: T {:?}|{:?} kappa {:e}|{:e} tau {:e}|{:e} dkappa/ds {:e}|{:e}",
                    a.tangent, b.tangent, a.curvature, b.curvature, a.torsion, b.torsion, a.dkappa_ds, b.dkappa_ds
                );
            }
            for i in 0..4 {
                worst[i] = worst[i].max(if e[i].is_nan() { f64::INFINITY } else { e[i] });
            }
            compared += 1;
        }
    }
    (worst, compared, resting)
}

/// The size `L` of a trajectory given by its segments' curves: the diagonal of the bounding box
/// of 51 points of each (at least `1e-300`).
pub fn trajectory_size(curves: &[RationalBezier8]) -> f64 {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for c in curves {
        for i in 0..=50 {
            let p = c.eval(i as f64 / 50.0);
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    (hi - lo).length().max(1e-300)
}

/// The jumps of [`g3_jumps`] at one knot, from the left and right jets `[p, p', p'', p''']` of a
/// trajectory of size `size` (with the jets' error bounds `el`, `er`, [`jet_with_errors`]):
/// `[tangent, curvature, torsion, d(kappa)/ds]`, each relative as
/// [`g3_jumps`] says.
///
/// Where the Frenet quantities are ill-conditioned, G^3 is measured by its definition
/// ([`reparameterisation_residual`]): at a nearly straight point (`kappa L < 1e-6`) for all of
/// curvature, torsion and `kappa'`; and where a curvature, torsion or `kappa'` jump is within the
/// rounding error of the two values ([`curvature_rounding`], [`torsion_rounding`],
/// [`dkappa_rounding`]: large where `p'` and `p''`
/// are nearly parallel, e.g. beside a stretched reparameterisation or on a planar path, where
/// `tau` is rounding alone, and at slow points, where `kappa'` divides by `v^4` and `v^6`), for
/// that quantity: the Frenet values cannot tell there, the jets can.
pub fn knot_jumps(dl: &[DVec3; 4], dr: &[DVec3; 4], el: &[f64; 4], er: &[f64; 4], size: f64) -> [f64; 4] {
    let (a, b) = (CurveGeometry::new(dl), CurveGeometry::new(dr));
    let kappa = a.curvature.max(b.curvature);
    let straight = kappa * size < 1e-6;
    let [by_definition_2, by_definition_3] = reparameterisation_residual(dl, dr, size);
    let torsion_jump = (a.torsion - b.torsion).abs();
    let torsion_noise = torsion_rounding(dl, el) + torsion_rounding(dr, er);
    let dkappa_jump = (a.dkappa_ds - b.dkappa_ds).abs();
    let dkappa_noise = dkappa_rounding(dl, el) + dkappa_rounding(dr, er);
    [
        (a.tangent - b.tangent).length(),
        if straight || (a.curvature - b.curvature).abs() <= curvature_rounding(dl, el) + curvature_rounding(dr, er) {
            by_definition_2
        } else {
            (a.curvature - b.curvature).abs() / kappa.max(1.0 / size)
        },
        if straight || torsion_jump <= torsion_noise {
            by_definition_3
        } else {
            torsion_jump / a.torsion.abs().max(b.torsion.abs()).max(kappa).max(1.0 / size)
        },
        if straight || dkappa_jump <= dkappa_noise {
            by_definition_3
        } else {
            dkappa_jump / a.dkappa_ds.abs().max(b.dkappa_ds.abs()).max(kappa * kappa).max(1.0 / (size * size))
        },
    ]
}
