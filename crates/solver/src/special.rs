//! Segments the construction of Section 4 does not cover: a constant orientation (a rest, or a
//! pure translation) and a rotation about one fixed axis (planar quaternion data).
//!
//! Section 4 needs assumption (6): `Q_{l-1}, Q_l, U_{l-1}, U_l` independent in R^4. Two common
//! kinds of data violate it, and both are handled here by a construction derived from the
//! defining conditions (3) themselves (verified against them like the general case):
//!
//! - **Constant** (`Q_{l-1} = ±Q_l` and every rotation datum of the segment zero): `q(t) = Q` (a
//!   quartic with `B_0 = .. = B_4`). (3) holds with every `lambda_{j,i} = 0` for any
//!   reparameterisation; the translation takes its own from (4).
//! - **Planar** (every quaternion datum of the segment in the plane `P = span(Q_{l-1}, Q_l)`
//!   through the origin, e.g. `Q(s) = (cos θ/2, sin θ/2 n) Q_s` for a fixed axis `n`): the
//!   rotation has one degree of freedom, the angle. Then the reparameterisation can be *chosen*:
//!   with `phi_{j,1}, phi_{j,2}, phi_{j,3}` fixed, (3) is linear in the control points and the
//!   six `lambda_{j,i}`, `i = 1, 2, 3`. We take the reparameterisation of the data parameter
//!   itself, `phi_{j,1} = h` (the segment's length in the data parameter), `phi_{j,2} =
//!   phi_{j,3} = 0`: the curve is traced at the data's own pace, and the time map of the segment
//!   is linear. `B_0 = Q_{l-1}` and `B_4 = Q_l` are fixed by (5); (9)–(11) give `B_1, B_2, B_3`
//!   from the left end as affine functions of `lambda_{0,1..3}`, (12)–(14) from the right end as
//!   affine functions of `lambda_{1,1..3}`. Equating them in the plane's two coordinates gives
//!   six linear equations for the six unknowns, solved by Gaussian elimination with partial
//!   pivoting ([`solve_dense`]). A constant-speed turn of 90° per segment is reproduced to
//!   about `1e-9` rad, 180° per segment to `5e-7` (the tests measure it).
//!
//! G^3 of the point trajectories only needs (3) and (4) with one `phi` per end, as in the
//! general case: so a planar or constant segment joins any neighbour whose data at the shared
//! knot are the same. A rest (constant segment) has zero rotation data at its knots, so the
//! rotating neighbour comes to rest with `q', q''` along `Q` there, and `q'''` too where the
//! centre moves on (then (4) needs `phi_{j,1} > 0` on the constant side): by (3) that forces
//! `B_1, B_2, B_3` of the neighbour onto the line of `Q_l`, so the neighbour is planar — its
//! data at the other knot must lie in its plane ([`crate::prepare`] projects them there). Where
//! the whole body rests, the jerk is free (the constant segment takes `phi_{j,1} = 0`), and the
//! neighbour need only lie in a 3-space: [`crate::subspace`].
//!
//! # Tolerances
//! - [`REST_TOLERANCE`]: `|Q_{l-1} - Q_l|` (after sign alignment) below `1e-12` counts as equal
//!   orientations (a rotation of less than `2e-12` rad, far below anything visible or exported).
//! - [`PLANAR_TOLERANCE`]: a segment is planar when every derivative datum lies in `P` to a
//!   relative `1e-9` (see [`out_of_plane`]). The data then differ from their projection onto `P`
//!   by at most that much, so the knot data the planar solve interpolates differ from those its
//!   neighbour interpolates by at most `1e-9` relative — below the `1e-8` to which the tests
//!   demand G^3 of the point trajectories. Near-planar data above it go to the general solve
//!   (`docs/numerics.md` reports what it gives against the out-of-plane size).

use crate::segment::{Candidate, SegmentData, SegmentFailure, conditions_residual, control_points};
use glam::DVec4;
use serde::Serialize;

/// Which construction a segment uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SegmentKind {
    /// Section 4: the quartic (21) from a frame (6).
    #[default]
    General,
    /// Rotation about one fixed axis: all data in one plane through the origin of R^4.
    Planar,
    /// Constant orientation.
    Constant,
    /// Data spanning a 3-space of R^4 (frame (6) singular), after a rest of the orientation:
    /// (3) solved in that 3-space ([`crate::subspace`]).
    Subspace,
    /// A turn into or out of a rest of the whole body: `U = 0` at the rest end (the frame (6)
    /// singular), the spline estimator's own segment (clamped there) or (3) solved with the
    /// jerk free ([`crate::subspace::solve_from_rest`]).
    RestEnd,
}

impl SegmentKind {
    /// A short label for lists and reports.
    pub fn label(self) -> &'static str {
        match self {
            SegmentKind::General => "general",
            SegmentKind::Planar => "planar",
            SegmentKind::Constant => "constant",
            SegmentKind::Subspace => "subspace",
            SegmentKind::RestEnd => "rest-end",
        }
    }
}

/// Equal orientations: `|Q_{l-1} - Q_l|` at most this (unit, sign-aligned quaternions).
pub const REST_TOLERANCE: f64 = 1e-12;

/// A segment is planar when [`out_of_plane`] is at most this.
pub const PLANAR_TOLERANCE: f64 = 1e-9;

/// Whether two unit, sign-aligned orientations are equal to [`REST_TOLERANCE`].
pub fn equal_orientations(a: DVec4, b: DVec4) -> bool {
    (a - b).length() <= REST_TOLERANCE || (a + b).length() <= REST_TOLERANCE
}

/// An orthonormal basis `(e_1, e_2)` of `span(Q_0, Q_1)` with `e_1 = Q_0 / |Q_0|`, or `None` if
/// the two are parallel.
pub fn plane_basis(q0: DVec4, q1: DVec4) -> Option<[DVec4; 2]> {
    let e1 = q0 / q0.length();
    let mut w = q1;
    for _ in 0..2 {
        w -= e1 * e1.dot(w);
    }
    let n = w.length();
    (n > REST_TOLERANCE * q1.length()).then(|| [e1, w / n])
}

/// The orthogonal projection of `x` onto the plane of the orthonormal `basis`.
pub fn project(basis: &[DVec4; 2], x: DVec4) -> DVec4 {
    basis[0] * basis[0].dot(x) + basis[1] * basis[1].dot(x)
}

/// How far a segment's derivative data leave the plane `P = span(Q_0, Q_1)`: the largest
/// `|x - proj_P x| / (|x| + w^k)` over `x = U_j, U_j^[2], U_j^[3]` of order `k = 1, 2, 3`, with
/// `w = max_j |U_j|` (so that a datum far smaller than the motion's own scale cannot make a
/// segment general by its direction alone). `0` when the data vanish; `+inf` without a plane.
pub fn out_of_plane(d: &SegmentData) -> f64 {
    let Some(basis) = plane_basis(d.q[0], d.q[1]) else { return f64::INFINITY };
    let w = d.u[0].length().max(d.u[1].length());
    let mut worst: f64 = 0.0;
    for (k, xs) in [(1, d.u), (2, d.u2), (3, d.u3)] {
        let scale = w.powi(k);
        for x in xs {
            let off = (x - project(&basis, x)).length();
            if off > 0.0 {
                worst = worst.max(off / (x.length() + scale));
            }
        }
    }
    worst
}

/// Whether [`classify`] makes the segment [`SegmentKind::General`], without the rest of
/// [`out_of_plane`] once one datum is off the plane by more than [`PLANAR_TOLERANCE`] (the
/// same quantities as there, so the same verdict): on general data the first velocity usually
/// is, and one projection replaces six.
pub fn is_general(d: &SegmentData) -> bool {
    if equal_orientations(d.q[0], d.q[1]) {
        return false;
    }
    let Some(basis) = plane_basis(d.q[0], d.q[1]) else { return true };
    let w = d.u[0].length().max(d.u[1].length());
    for (k, xs) in [(1, d.u), (2, d.u2), (3, d.u3)] {
        let scale = w.powi(k);
        for x in xs {
            let off = (x - project(&basis, x)).length();
            if off > 0.0 && off / (x.length() + scale) > PLANAR_TOLERANCE {
                return true;
            }
        }
    }
    false
}

/// The kind of a segment's data and their [`out_of_plane`] measure (0 for a constant segment).
pub fn classify(d: &SegmentData) -> (SegmentKind, f64) {
    if equal_orientations(d.q[0], d.q[1]) {
        return (SegmentKind::Constant, 0.0);
    }
    let e = out_of_plane(d);
    (if e <= PLANAR_TOLERANCE { SegmentKind::Planar } else { SegmentKind::General }, e)
}

/// Solves a constant or planar segment of data-parameter length `h > 0`.
///
/// # Errors
/// [`SegmentFailure::RestWithRotation`] when the orientations are equal but a velocity `U` is
/// not zero; [`SegmentFailure::Unreliable`] when the planar system is singular or its solution
/// does not satisfy (3) to [`crate::segment::MAX_CONDITIONS_RESIDUAL`].
pub fn solve_special(d: &SegmentData, kind: SegmentKind, h: f64) -> Result<Candidate, SegmentFailure> {
    match kind {
        SegmentKind::Constant => solve_constant(d, h),
        SegmentKind::Planar => solve_planar(d, h),
        SegmentKind::Subspace => {
            let basis =
                crate::subspace::basis_of(d).ok_or(SegmentFailure::DependentFrame { condition: f64::INFINITY })?;
            crate::subspace::solve_subspace(d, h, &basis)
        }
        SegmentKind::General | SegmentKind::RestEnd => Err(SegmentFailure::DependentFrame { condition: f64::INFINITY }),
    }
}

fn linear_phi(h: f64) -> [[f64; 3]; 2] {
    [[h, 0.0, 0.0], [h, 0.0, 0.0]]
}

fn solve_constant(d: &SegmentData, h: f64) -> Result<Candidate, SegmentFailure> {
    let rotation = d.u.iter().map(|x| x.length()).fold(0.0, f64::max);
    if rotation > 0.0 {
        return Err(SegmentFailure::RestWithRotation { largest: rotation });
    }
    // A `U^[3]` (or `U^[2]`) at an end, where the neighbouring turn starts from rest with a jerk
    // (or a deceleration: `crate::prepare`, `crate::spline_estimator`), enters (3) only as
    // `phi_{j,1}^3 U^[3]` (and `phi_{j,1}^2 U^[2]`): the segment does not move, so its
    // reparameterisation is free, and `phi_{j,1} = 0` there satisfies (3) with every `lambda`
    // zero. The time map is then the linear one (the pose is constant). A velocity `U` cannot be
    // met so: the body would turn into the rest at full speed.
    let phi_end = |j: usize| if d.u2[j] == DVec4::ZERO && d.u3[j] == DVec4::ZERO { h } else { 0.0 };
    let (q0, q1) = (d.q[0], if d.q[0].dot(d.q[1]) < 0.0 { -d.q[1] } else { d.q[1] });
    // Q_0 and Q_1 agree to REST_TOLERANCE: a straight line between them (a rotation of at most
    // 2e-12 rad), so that (5) holds exactly at both ends.
    let b: [DVec4; 5] = core::array::from_fn(|i| q0 + (q1 - q0) * (i as f64 / 4.0));
    // q' = Q_1 - Q_0 = lambda_{j,1} Q_j (to rounding: the difference is below 1e-12).
    Ok(Candidate {
        u: h * h,
        v: h * h,
        phi: [[phi_end(0), 0.0, 0.0], [phi_end(1), 0.0, 0.0]],
        lambda: [[(q1 - q0).dot(q0), 0.0, 0.0], [(q1 - q0).dot(q1), 0.0, 0.0]],
        control_points: b,
        residual: 0.0,
        conditions_residual: 0.0,
    })
}

/// The planar construction of the module documentation.
fn solve_planar(d: &SegmentData, h: f64) -> Result<Candidate, SegmentFailure> {
    let basis = plane_basis(d.q[0], d.q[1]).ok_or(SegmentFailure::Unreliable { u: h * h, residual: f64::INFINITY })?;
    let at_rest = |j: usize| [d.u[j], d.u2[j], d.u3[j]].iter().all(|x| *x == DVec4::ZERO);
    let ends: &[usize] = match (at_rest(0), at_rest(1)) {
        (true, true) => &[],
        (true, false) => &[1],
        (false, true) => &[0],
        (false, false) => &[0, 1],
    };
    let mut c = stretched(d, h, &basis, ends)?;
    if let [m] = ends {
        // At the rest end phi_{r,1} multiplies vanishing data in (3): it shapes only the time
        // map (and w of (4) between the knots, not its data). Taken so that the two end slopes
        // of the time map average h, which keeps its degree-7 form increasing.
        let r = 1 - m;
        c.phi[r][0] = (2.0 * h - c.phi[*m][0]).clamp(h / 4.0, 4.0 * h);
        (c.u, c.v) = (c.phi[0][0] * c.phi[1][0], c.phi[0][0].powi(3) / c.phi[1][0]);
    }
    Ok(c)
}

/// The planar construction with the reparameterisation closest to the linear one that keeps
/// `|q|^2 >=` [`REST_NORM`] (on 33 points). With the linear map a planar quartic can dip towards
/// the origin where the data's speeds disagree with the spacing: next to a rest, where (3) reads
/// `q^(k)(j) = lambda_{j,k} Q_j` whatever `phi_{j,k}` (the quartic is `Q_rest a(t) + Q_moving
/// b(t)`, down to `|q|^2 = 0.06` for a quarter turn out of a rest), or where the estimated speed
/// changes within a segment. Each segment has its own reparameterisation and G^3 at a knot holds
/// for any, so `phi_{j,1}` at the `ends` given (the ends whose data do not vanish) is taken on a
/// grid of `h 4^(k/12)`, `k = -12..12`, in order of the total `|ln(phi_{j,1} / h)|`, the first
/// that reaches the bound, or the one with the largest smallest `|q|^2` when none does;
/// `phi_{j,2} = phi_{j,3} = 0`.
fn stretched(d: &SegmentData, h: f64, basis: &[DVec4], ends: &[usize]) -> Result<Candidate, SegmentFailure> {
    let solve = |s: [f64; 2]| {
        let mut phi = linear_phi(h);
        for &j in ends {
            phi[j][0] = h * s[j];
        }
        solve_linear_in(d, basis, phi)
    };
    let linear = solve([1.0, 1.0]);
    if ends.is_empty() || linear.as_ref().is_ok_and(|c| low(c) >= REST_NORM) {
        return linear;
    }
    let steps: Vec<i32> = (-12..=12).collect();
    let mut grid: Vec<[i32; 2]> = Vec::new();
    for &a in if ends.contains(&0) { &steps[..] } else { &[0][..] } {
        for &b in if ends.contains(&1) { &steps[..] } else { &[0][..] } {
            grid.push([a, b]);
        }
    }
    grid.sort_by_key(|k| k[0].abs() + k[1].abs());
    let mut best: Option<(f64, Candidate)> = None;
    for k in grid {
        let Ok(c) = solve(k.map(|x| 4f64.powf(f64::from(x) / 12.0))) else { continue };
        let m = low(&c);
        if m >= REST_NORM {
            return Ok(c);
        }
        if best.as_ref().is_none_or(|(b, _)| m > *b) {
            best = Some((m, c));
        }
    }
    best.map(|(_, c)| c)
        .ok_or_else(|| linear.err().unwrap_or(SegmentFailure::Unreliable { u: h * h, residual: f64::INFINITY }))
}

/// The smallest `|q|^2` of a candidate on 33 equally spaced points: the measure by which the
/// planar construction ([`REST_NORM`]) and the subspace solve ([`crate::subspace`]) choose their
/// reparameterisation.
pub(crate) fn low(c: &Candidate) -> f64 {
    (0..=32)
        .map(|i| crate::bezier::eval(&c.control_points, i as f64 / 32.0).length_squared())
        .fold(f64::INFINITY, f64::min)
}

/// The smallest `|q|^2` that the planar construction keeps by stretching `phi` (`stretched`),
/// where it can.
pub const REST_NORM: f64 = 0.5;

/// The candidate with the linear reparameterisation `phi = [[h, 0, 0], [h, 0, 0]]` on a general
/// segment, when the data admit one: (3) is then linear in `lambda_{j,1..3}`, and the twelve
/// equations (the inner control points from both ends agree) in six unknowns are solved by least
/// squares ([`least_squares`]). They are consistent exactly when the data are the derivatives of one quartic up to
/// the `lambda` terms, as the spline estimator's are ([`crate::spline_estimator`]); the result is
/// then the root `u = v = h^2` of (21), found here without the quartic, whose roots cluster on
/// densely sampled data (a near-double root can turn complex under rounding).
///
/// # Errors
/// [`SegmentFailure::Unreliable`] when the system is singular or the solution does not satisfy
/// (3) to [`crate::segment::MAX_CONDITIONS_RESIDUAL`] (data that no linear reparameterisation
/// fits).
pub fn solve_linear(d: &SegmentData, h: f64) -> Result<Candidate, SegmentFailure> {
    // The spline estimator's data are the quartic's own derivatives, so `lambda = 0` solves (3)
    // as they stand: that candidate is checked a posteriori (the control points from both ends
    // agree, and (3) holds from the control points, to the same bounds as any other) before the
    // twelve equations are set up and solved (a fifth of the default pipeline's cost).
    let phi = linear_phi(h);
    let data = linear_data(d, &FULL);
    finish_linear(&data, phi, [0.0; 6]).or_else(|_| solve_linear_with(d, phi))
}

/// The standard basis of R^4.
const FULL: [DVec4; 4] = [DVec4::X, DVec4::Y, DVec4::Z, DVec4::W];

/// The data `[[Q, U, U^[2], U^[3]]; 2]` of a segment as arrays, the derivative data projected
/// onto the span of the orthonormal `basis`.
pub(crate) fn linear_data(d: &SegmentData, basis: &[DVec4]) -> [[[f64; 4]; 4]; 2] {
    let p = |x: DVec4| basis.iter().fold(DVec4::ZERO, |acc, e| acc + *e * e.dot(x)).to_array();
    [0, 1].map(|j| [d.q[j].to_array(), p(d.u[j]), p(d.u2[j]), p(d.u3[j])])
}

/// The candidate of (3) with the reparameterisation `phi` and `lambda_{j,1..3} = x` (the first
/// three for the left end), if its control points from the two ends agree to
/// [`crate::segment::MAX_RESIDUAL`] and (3) holds from them to
/// [`crate::segment::MAX_CONDITIONS_RESIDUAL`].
pub(crate) fn finish_linear(
    data: &[[[f64; 4]; 4]; 2],
    phi: [[f64; 3]; 2],
    x: [f64; 6],
) -> Result<Candidate, SegmentFailure> {
    let (u, v) = (phi[0][0] * phi[1][0], phi[0][0].powi(3) / phi[1][0]);
    let phi_rows = phi.map(|p| [0.0, p[0], p[1], p[2]]);
    let lam = [[1.0, x[0], x[1], x[2]], [1.0, x[3], x[4], x[5]]];
    let (left, right) = control_points(&lam, &phi_rows, data);
    let b: [DVec4; 5] = core::array::from_fn(|i| match i {
        0 | 1 => DVec4::from_array(left[i]),
        3 | 4 => DVec4::from_array(right[i]),
        _ => (DVec4::from_array(left[2]) + DVec4::from_array(right[2])) * 0.5,
    });
    let scale = b.iter().map(|v| v.length()).fold(0.0, f64::max);
    let mismatch =
        (1..4).map(|i| (DVec4::from_array(left[i]) - DVec4::from_array(right[i])).length()).fold(0.0, f64::max);
    let residual = mismatch / scale;
    if !(residual <= crate::segment::MAX_RESIDUAL) || b.iter().any(|v| !v.is_finite()) {
        return Err(SegmentFailure::Unreliable { u, residual });
    }
    let conditions = conditions_residual(&b, &lam, &phi_rows, data);
    if !(conditions <= crate::segment::MAX_CONDITIONS_RESIDUAL) {
        return Err(SegmentFailure::Unreliable { u, residual: residual.max(conditions) });
    }
    Ok(Candidate {
        u,
        v,
        phi,
        lambda: [[x[0], x[1], x[2]], [x[3], x[4], x[5]]],
        control_points: b,
        residual,
        conditions_residual: conditions,
    })
}

/// [`solve_linear`] with a given reparameterisation `phi = [[phi_{0,1..3}], [phi_{1,1..3}]]`
/// (the near-planar construction's, [`crate::near_planar`]): (3) is linear in
/// `lambda_{j,1..3}` for any fixed `phi`.
///
/// # Errors
/// As [`solve_linear`].
pub fn solve_linear_with(d: &SegmentData, phi: [[f64; 3]; 2]) -> Result<Candidate, SegmentFailure> {
    solve_linear_in(d, &FULL, phi)
}

/// (3) with the linear reparameterisation, in the coordinates of an orthonormal `basis` of a
/// subspace holding every datum (the data are projected onto it): `2 x 3` control-point
/// equations per basis vector in the six `lambda`, solved directly when square (the plane),
/// by the normal equations otherwise.
fn solve_linear_in(d: &SegmentData, basis: &[DVec4], phi: [[f64; 3]; 2]) -> Result<Candidate, SegmentFailure> {
    let u = phi[0][0] * phi[1][0];
    let data = linear_data(d, basis);
    let phi_rows = phi.map(|p| [0.0, p[0], p[1], p[2]]);
    // B_1..B_3 from the left minus from the right, in the basis' coordinates: affine in x.
    // The first 3 * basis.len() entries are used (at most 12).
    let m = 3 * basis.len();
    let mismatch = |x: &[f64; 6]| -> [f64; 12] {
        let lam = [[1.0, x[0], x[1], x[2]], [1.0, x[3], x[4], x[5]]];
        let (left, right) = control_points(&lam, &phi_rows, &data);
        let mut out = [0.0; 12];
        for i in 0..3 {
            let diff = DVec4::from_array(left[i + 1]) - DVec4::from_array(right[i + 1]);
            for (k, e) in basis.iter().enumerate() {
                out[i * basis.len() + k] = e.dot(diff);
            }
        }
        out
    };
    let m0 = mismatch(&[0.0; 6]);
    let columns: [[f64; 12]; 6] = core::array::from_fn(|k| {
        let mut e = [0.0; 6];
        e[k] = 1.0;
        let mk = mismatch(&e);
        core::array::from_fn(|r| mk[r] - m0[r])
    });
    let x = match m {
        6 => {
            let a: [[f64; 6]; 6] = core::array::from_fn(|r| core::array::from_fn(|k| columns[k][r]));
            solve_dense(a, core::array::from_fn(|r| -m0[r]))
        }
        12 => least_squares(&columns, &m0.map(|v| -v)),
        _ => None,
    }
    .ok_or(SegmentFailure::Unreliable { u, residual: f64::INFINITY })?;
    finish_linear(&data, phi, x)
}

/// The least-squares solution of `A x = b` for a tall `A` given by its `N` columns, by
/// Householder QR (the normal equations would square the condition number, which grows as the
/// keyframes get closer: at 257 keyframes of the smooth benchmark motion they met (3) only to
/// 1e-7); `None` when `A` is rank deficient. (A step of iterative refinement changed nothing
/// measurable on the benchmark motions and doubled the cost.)
pub fn least_squares<const M: usize, const N: usize>(columns: &[[f64; M]; N], b: &[f64; M]) -> Option<[f64; N]> {
    if M < N {
        return None;
    }
    let solve = |rhs: &[f64; M]| -> Option<[f64; N]> {
        let mut a = *columns;
        let mut y = *rhs;
        let mut diag = [0.0; N];
        for k in 0..N {
            let norm = a[k][k..].iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(norm > 0.0) {
                return None;
            }
            let alpha = if a[k][k] > 0.0 { -norm } else { norm };
            // v = x - alpha e_k, stored in a[k][k..].
            a[k][k] -= alpha;
            diag[k] = alpha;
            let v = a[k];
            let vnorm2 = v[k..].iter().map(|x| x * x).sum::<f64>();
            if vnorm2 == 0.0 {
                continue;
            }
            let apply = |col: &mut [f64; M]| {
                let f = 2.0 * (k..M).map(|r| v[r] * col[r]).sum::<f64>() / vnorm2;
                for r in k..M {
                    col[r] -= f * v[r];
                }
            };
            for col in a.iter_mut().skip(k + 1) {
                apply(col);
            }
            apply(&mut y);
        }
        let mut x = [0.0; N];
        for r in (0..N).rev() {
            let s: f64 = (r + 1..N).map(|c| a[c][r] * x[c]).sum();
            x[r] = (y[r] - s) / diag[r];
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    };
    solve(b)
}

/// Solves `A x = b` for a small dense `A` by Gaussian elimination with partial pivoting and one
/// step of iterative refinement; `None` when a pivot vanishes.
pub fn solve_dense<const N: usize>(a: [[f64; N]; N], b: [f64; N]) -> Option<[f64; N]> {
    let elim = |rhs: [f64; N]| -> Option<[f64; N]> {
        let mut m = a;
        let mut r = rhs;
        for col in 0..N {
            let piv = (col..N).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
            if !(m[piv][col].abs() > 0.0) {
                return None;
            }
            m.swap(col, piv);
            r.swap(col, piv);
            for row in col + 1..N {
                let f = m[row][col] / m[col][col];
                for k in col..N {
                    m[row][k] -= f * m[col][k];
                }
                r[row] -= f * r[col];
            }
        }
        let mut x = [0.0; N];
        for row in (0..N).rev() {
            let s: f64 = (row + 1..N).map(|k| m[row][k] * x[k]).sum();
            x[row] = (r[row] - s) / m[row][row];
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    };
    let x = elim(b)?;
    let mut res = b;
    for i in 0..N {
        for k in 0..N {
            res[i] = a[i][k].mul_add(-x[k], res[i]);
        }
    }
    let dx = elim(res)?;
    Some(core::array::from_fn(|i| x[i] + dx[i]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quat::mul;

    /// The data of `Q(s) = exp(θ(s)/2 n) Q_s` at `s` for an angle function with derivatives
    /// `th = [θ, θ', θ'', θ''']`.
    fn axis_jet(n: glam::DVec3, qs: DVec4, th: [f64; 4]) -> [DVec4; 4] {
        let [a, a1, a2, a3] = th.map(|x| x * 0.5);
        let (s, c) = a.sin_cos();
        let e = |x: f64, y: f64| DVec4::new(x, y * n.x, y * n.y, y * n.z);
        // d^k/ds^k (cos a, sin a n).
        let d = [
            e(c, s),
            e(-s * a1, c * a1),
            e(-c * a1 * a1 - s * a2, -s * a1 * a1 + c * a2),
            e(s * a1.powi(3) - 3.0 * c * a1 * a2 - s * a3, -c * a1.powi(3) - 3.0 * s * a1 * a2 + c * a3),
        ];
        d.map(|x| mul(x, qs))
    }

    fn turn(deg_per_segment: f64, h: f64) -> SegmentData {
        let n = glam::DVec3::new(0.3, -0.5, 0.8).normalize();
        let qs = DVec4::new(0.5, 0.5, -0.5, 0.5);
        let w = deg_per_segment.to_radians() / h;
        let j0 = axis_jet(n, qs, [0.0, w, 0.0, 0.0]);
        let j1 = axis_jet(n, qs, [w * h, w, 0.0, 0.0]);
        SegmentData { q: [j0[0], j1[0]], u: [j0[1], j1[1]], u2: [j0[2], j1[2]], u3: [j0[3], j1[3]] }
    }

    /// An overdetermined consistent system with nearly dependent columns is solved to rounding,
    /// where the normal equations lose half the digits.
    #[test]
    fn least_squares_solves_an_ill_conditioned_tall_system() {
        let e = 1e-6;
        let col = |k: usize| -> [f64; 12] { core::array::from_fn(|r| ((r * (k + 2)) as f64 * 0.37 + k as f64).sin()) };
        // The third column is the first plus e times an independent one: condition about 1/e.
        let (c0, c2) = (col(0), col(2));
        let cols = [c0, col(1), core::array::from_fn(|r| c0[r] + e * c2[r])];
        let x = [1.0, -2.0, 0.5];
        let b: [f64; 12] = core::array::from_fn(|r| (0..3).map(|c| cols[c][r] * x[c]).sum());
        let got: [f64; 3] = least_squares(&cols, &b).unwrap();
        for k in 0..3 {
            assert!((got[k] - x[k]).abs() < 1e-8, "{got:?}");
        }
        assert_eq!(least_squares(&[[1.0, 2.0], [2.0, 4.0]], &[1.0, 2.0]), None);
    }

    #[test]
    fn turns_about_a_fixed_axis_are_planar() {
        for deg in [1.0, 45.0, 90.0, 180.0, 300.0] {
            let (kind, e) = classify(&turn(deg, 0.7));
            assert_eq!(kind, SegmentKind::Planar, "{deg}: {e:e}");
            assert!(e < 1e-14, "{deg}: {e:e}");
        }
    }

    #[test]
    fn planar_solve_meets_three_and_reproduces_a_constant_speed_turn() {
        for (deg, tol) in [(10.0, 1e-12), (90.0, 1e-8), (180.0, 2e-6)] {
            let h = 0.7;
            let d = turn(deg, h);
            let c = solve_planar(&d, h).unwrap();
            assert!(c.conditions_residual < 1e-12, "{deg}: {:e}", c.conditions_residual);
            // The angle of q(t) against the exact angle deg * t (both about the same axis).
            let q = crate::bezier::TwoSidedPower::from_bezier(&c.control_points);
            let mut worst: f64 = 0.0;
            for i in 0..=200 {
                let t = i as f64 / 200.0;
                let qt = q.eval(t).normalize();
                let exact = turn(deg * t, 1.0).q[1];
                let ang = 4.0 * ((qt - exact).length().min((qt + exact).length()) / 2.0).asin();
                worst = worst.max(ang);
            }
            assert!(worst < tol, "{deg}: {worst:e}");
        }
    }

    #[test]
    fn rest_with_rotation_data_is_refused() {
        let q = DVec4::new(1.0, 0.0, 0.0, 0.0);
        let mut d = SegmentData { q: [q, q], u: [DVec4::ZERO; 2], u2: [DVec4::ZERO; 2], u3: [DVec4::ZERO; 2] };
        assert_eq!(classify(&d).0, SegmentKind::Constant);
        let c = solve_special(&d, SegmentKind::Constant, 1.0).unwrap();
        assert!(c.control_points.iter().all(|b| *b == q));
        d.u[1] = DVec4::new(0.0, 0.1, 0.0, 0.0);
        assert!(matches!(solve_special(&d, SegmentKind::Constant, 1.0), Err(SegmentFailure::RestWithRotation { .. })));
    }

    #[test]
    fn dense_solve_with_pivoting() {
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let x = solve_dense(a, [5.0, 3.0, 6.0]).unwrap();
        for i in 0..3 {
            let s: f64 = (0..3).map(|k| a[i][k] * x[k]).sum();
            assert!((s - [5.0, 3.0, 6.0][i]).abs() < 1e-14);
        }
        assert!(solve_dense([[1.0, 2.0], [2.0, 4.0]], [1.0, 2.0]).is_none());
    }
}
