//! Segments whose data span a three-dimensional subspace of R^4: the frame (6) is singular, so
//! the closed form of Section 4 does not apply, but (3) can still have solutions — a family of
//! them, since in the subspace (3) is nine equations for the twelve unknowns
//! `phi_{j,1..3}, lambda_{j,1..3}`.
//!
//! Where this happens: next to a rest the rotating neighbour is planar, so the keyframe `K`
//! after it carries data in the plane `P = span(Q_R, Q_K)` (its orientation curve is a
//! geodesic to third order there: [`crate::special`]). The next segment `K–L` then has
//! `B_0 .. B_3` in `P` from the left end whatever `phi`, `lambda` are, so `B_1 .. B_3` from the
//! right end must lie in `P` too, and the data at `L` must lie in `P + span(Q_L)` —
//! [`crate::prepare`] projects them there. The paper's construction then fails by (6) or (28);
//! this module solves (3) in that subspace instead.
//!
//! The same solve serves a turn out of a rest of the whole body where the spline estimator does
//! not come to rest ([`solve_from_rest`]): there `U = U^[2] = 0` at the rest and the jerk is
//! free (the constant segment beyond takes `phi_{j,1} = 0`), so its three coordinates join the
//! unknowns, and the moving keyframe's data need only lie in the 3-space of `Q_R`, `Q_K` and its
//! velocity.
//!
//! # The solve
//! Unknowns `x = (phi_{0,1..3}, phi_{1,1..3}, lambda_{0,1..3}, lambda_{1,1..3})`, scaled by
//! `(h, h^2, h^3)` for the `phi` (`h` the segment's data-parameter length). The residual is the
//! disagreement of `B_1, B_2, B_3` computed from the left end, (9)–(11), and from the right end,
//! (12)–(14), in the coordinates of an orthonormal basis of the subspace: nine polynomial
//! equations. Gauss–Newton with minimum-norm steps (`dx = -J^T (J J^T)^{-1} r`) from a starting
//! reparameterisation converges to a solution near it (the family is a manifold; the minimum-
//! norm step does not move along it). Starts: the linear reparameterisation `phi_{j,1} = h`,
//! then `phi_{j,1}` stretched on the grid `h 4^(k/12)`, `k = 0, ±4, ±8, ±12`, in order of the
//! total stretch, until `|q|^2 >=` [`crate::special::REST_NORM`] on 33 points (the planar
//! construction's rule, `special::stretched`). The result is accepted only as a candidate of
//! `special::finish_linear`: its control points from the two ends agree to
//! [`crate::segment::MAX_RESIDUAL`] and (3) holds from them to
//! [`crate::segment::MAX_CONDITIONS_RESIDUAL`] — the same a-posteriori check as every other
//! candidate. A moving end needs `phi_{j,1}` within a factor [`STRETCH_LIMIT`] of `h`; at an end
//! whose rotation data vanish `phi` multiplies nothing and is set as the planar construction
//! sets it.
//!
//! # Tolerances
//! - [`SUBSPACE_TOLERANCE`]: the data span a 3-space when their component off the best 3-space
//!   is at most `1e-9` of their size (the planar construction's tolerance, for the same reason:
//!   the neighbour interpolates the unprojected data).
//! - Gauss–Newton stops when the residual is below `1e-15` of the control points' size or after
//!   40 iterations; the final check above decides.

use crate::segment::{Candidate, SegmentData, SegmentFailure};
use crate::special::{REST_NORM, finish_linear, linear_data, low, solve_dense};
use glam::DVec4;

/// Data whose part off a 3-space is at most this, relative, span that 3-space.
pub const SUBSPACE_TOLERANCE: f64 = 1e-9;

/// An orthonormal basis of a 3-space holding the segment's data, when they span at most three
/// dimensions of R^4 to [`SUBSPACE_TOLERANCE`] (and at least two: `Q_0 != ±Q_1`).
///
/// The basis starts with `Q_0, Q_1` (Gram–Schmidt); the third vector is the largest remaining
/// component among the derivative data, each scaled to its order (`x / (|x| + w^k)` as in
/// [`crate::special::out_of_plane`]); the data then have to lie in the span to the tolerance.
pub fn basis_of(d: &SegmentData) -> Option<[DVec4; 3]> {
    let [e1, e2] = crate::special::plane_basis(d.q[0], d.q[1])?;
    let w = d.u[0].length().max(d.u[1].length());
    let data: Vec<(DVec4, f64)> = [(1, d.u), (2, d.u2), (3, d.u3)]
        .into_iter()
        .flat_map(|(k, xs)| xs.map(|x| (x, x.length() + w.powi(k))))
        .filter(|(x, s)| *s > 0.0 && x.length() > 0.0)
        .collect();
    let off_plane = |x: DVec4| x - e1 * e1.dot(x) - e2 * e2.dot(x);
    let (x, s) = data
        .iter()
        .copied()
        .max_by(|a, b| (off_plane(a.0).length() / a.1).total_cmp(&(off_plane(b.0).length() / b.1)))?;
    let r = off_plane(x);
    if !(r.length() > SUBSPACE_TOLERANCE * s) {
        // In the plane: the planar construction's case, not this one.
        return None;
    }
    let mut e3 = r / r.length();
    e3 = (e3 - e1 * e1.dot(e3) - e2 * e2.dot(e3)).normalize();
    let off = |x: DVec4| (x - e1 * e1.dot(x) - e2 * e2.dot(x) - e3 * e3.dot(x)).length();
    data.iter().all(|(x, s)| off(*x) <= SUBSPACE_TOLERANCE * s).then_some([e1, e2, e3])
}

/// Solves (3) for a segment whose data lie in the 3-space of `basis` ([`basis_of`]), of
/// data-parameter length `h > 0` (module documentation).
///
/// # Errors
/// [`SegmentFailure::Unreliable`] when no start converges to a solution with `phi_{j,1} > 0` at
/// the moving ends that passes the check of (3) from the control points.
pub fn solve_subspace(d: &SegmentData, h: f64, basis: &[DVec4; 3]) -> Result<Candidate, SegmentFailure> {
    solve_in(d, h, basis, None).map(|(c, _)| c)
}

/// A segment out of (or into) a rest of the whole body at end `rest`, where `U = U^[2] = 0`
/// and the jerk `U^[3]` is free: the constant segment on the rest's other side meets (3) with
/// `phi_{j,1} = 0` there whatever `U^[3]` is ([`crate::special`]). With the jerk free, `B_3`
/// (or `B_1`) is no longer tied to the plane of the two orientations, so the moving end's data
/// need only lie in the 3-space `span(Q_R, Q_K, U_K)`, not in the plane: the moving keyframe
/// keeps its estimated velocity, in any direction. Solved as [`solve_subspace`] with the jerk's
/// three coordinates in `basis` as further unknowns (scaled by `h^-3`, starting from the
/// given `U^[3]`); returns the candidate and the jerk it needs, which is the rest keyframe's
/// `U^[3]` from then on.
///
/// # Errors
/// As [`solve_subspace`].
pub fn solve_from_rest(
    d: &SegmentData,
    h: f64,
    basis: &[DVec4; 3],
    rest: usize,
) -> Result<(Candidate, DVec4), SegmentFailure> {
    solve_in(d, h, basis, Some(rest)).map(|(c, data)| (c, data.u3[rest]))
}

/// The largest factor by which `phi_{j,1}` at a moving end may differ from `h`.
pub const STRETCH_LIMIT: f64 = 16.0;

/// Unknowns: `phi` (6, scaled by `h^k`), `lambda` (6), the free jerk's coordinates (3).
const UNKNOWNS: usize = 15;

fn solve_in(
    d: &SegmentData,
    h: f64,
    basis: &[DVec4; 3],
    free_jerk: Option<usize>,
) -> Result<(Candidate, SegmentData), SegmentFailure> {
    let at_rest = |j: usize| {
        [d.u[j], d.u2[j]].iter().all(|x| *x == DVec4::ZERO) && (d.u3[j] == DVec4::ZERO || free_jerk == Some(j))
    };
    let rest = [at_rest(0), at_rest(1)];
    if rest[0] && rest[1] {
        return Err(SegmentFailure::Unreliable { u: h * h, residual: f64::INFINITY });
    }
    let scale = [h, h * h, h * h * h];
    let jerk0 = free_jerk.map(|r| basis.map(|e| e.dot(d.u3[r]) * h.powi(3))).unwrap_or([0.0; 3]);
    // The data, phi and lambda of the scaled unknowns y.
    let unscale = |y: &[f64; UNKNOWNS]| -> (SegmentData, [[f64; 3]; 2], [f64; 6]) {
        let phi = [0, 1].map(|j| core::array::from_fn(|k| y[3 * j + k] * scale[k]));
        let mut data = *d;
        if let Some(r) = free_jerk {
            data.u3[r] = basis.iter().zip(&y[12..15]).fold(DVec4::ZERO, |acc, (e, c)| acc + *e * (*c / scale[2]));
        }
        (data, phi, core::array::from_fn(|i| y[6 + i]))
    };
    let residual = |y: &[f64; UNKNOWNS]| -> [f64; 9] {
        let (data, phi, lam) = unscale(y);
        mismatch(&linear_data(&data, basis), phi, lam, basis)
    };
    let size = d.q[0].length().max(d.q[1].length());
    let finish = |y: [f64; UNKNOWNS]| -> Option<(Candidate, SegmentData)> {
        let (mut data, mut phi, lam) = unscale(&y);
        for j in 0..2 {
            // A moving end traversed forwards, at a pace within 16 of the data's: the family
            // of solutions reaches phi_{j,1} -> 0 (the curve stops at a moving end, which (3)
            // allows only in the limit).
            let paced = (h / STRETCH_LIMIT..=h * STRETCH_LIMIT).contains(&phi[j][0]);
            if !rest[j] && !paced {
                return None;
            }
        }
        if let Some(r) = (0..2).find(|&j| rest[j]) {
            // phi at a rest end multiplies vanishing data (or, with a free jerk, only
            // phi_{r,1}^3 U^[3], which is what the solve fixed): set as the planar construction
            // sets it, the jerk rescaled to keep the product.
            let old = phi[r][0];
            phi[r] = [(2.0 * h - phi[1 - r][0]).clamp(h / 4.0, 4.0 * h), 0.0, 0.0];
            if free_jerk == Some(r) {
                data.u3[r] *= (old / phi[r][0]).powi(3);
            }
        }
        finish_linear(&linear_data(&data, basis), phi, lam).ok().map(|c| (c, data))
    };
    let steps = [0, 4, -4, 8, -8, 12, -12];
    let mut starts: Vec<[i32; 2]> = Vec::new();
    for &a in if rest[0] { &steps[..1] } else { &steps[..] } {
        for &b in if rest[1] { &steps[..1] } else { &steps[..] } {
            starts.push([a, b]);
        }
    }
    starts.sort_by_key(|k| k[0].abs() + k[1].abs());
    let mut best: Option<(f64, (Candidate, SegmentData))> = None;
    for k in starts {
        let mut y = [0.0; UNKNOWNS];
        y[0] = 4f64.powf(f64::from(k[0]) / 12.0);
        y[3] = 4f64.powf(f64::from(k[1]) / 12.0);
        y[12..15].copy_from_slice(&jerk0);
        let Some(y) = gauss_newton(&residual, y, size) else { continue };
        let Some(c) = finish(y) else { continue };
        let m = low(&c.0);
        if m >= REST_NORM {
            return Ok(c);
        }
        if best.as_ref().is_none_or(|(b, _)| m > *b) {
            best = Some((m, c));
        }
    }
    best.map(|(_, c)| c).ok_or(SegmentFailure::Unreliable { u: h * h, residual: f64::INFINITY })
}

/// `B_1, B_2, B_3` from the left end minus from the right end, in the coordinates of `basis`.
fn mismatch(data: &[[[f64; 4]; 4]; 2], phi: [[f64; 3]; 2], lam: [f64; 6], basis: &[DVec4; 3]) -> [f64; 9] {
    let phi_rows = phi.map(|p| [0.0, p[0], p[1], p[2]]);
    let lam = [[1.0, lam[0], lam[1], lam[2]], [1.0, lam[3], lam[4], lam[5]]];
    let (left, right) = crate::segment::control_points(&lam, &phi_rows, data);
    let mut out = [0.0; 9];
    for i in 0..3 {
        let diff = DVec4::from_array(left[i + 1]) - DVec4::from_array(right[i + 1]);
        for (k, e) in basis.iter().enumerate() {
            out[3 * i + k] = e.dot(diff);
        }
    }
    out
}

/// Gauss–Newton with minimum-norm steps for the underdetermined `r(y) = 0` (9 equations, 12 or
/// 15 unknowns: unknowns `r` does not depend on have zero columns and do not move), Jacobian by central differences (`r` is a polynomial of degree 4: the step `1e-6`
/// leaves an error of about `1e-12` in `J`, which only slows the last iteration). Each step is
/// halved until `|r|` decreases. `size` is the size of the control points: the iteration stops
/// below `1e-15 size`; where it stalls (no step decreases `|r|`, or 40 iterations) it returns
/// the point if `|r| <= 1e-9 size`, and the check of (3) on the candidate decides. `None` when
/// it stalls above that or leaves the finite numbers.
fn gauss_newton(
    r: &impl Fn(&[f64; UNKNOWNS]) -> [f64; 9],
    mut y: [f64; UNKNOWNS],
    size: f64,
) -> Option<[f64; UNKNOWNS]> {
    let (tol, stalled) = (1e-15 * size, 1e-9 * size);
    let norm = |v: &[f64; 9]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut ry = r(&y);
    for _ in 0..40 {
        let n0 = norm(&ry);
        if !n0.is_finite() {
            return None;
        }
        if n0 <= tol {
            return Some(y);
        }
        let mut jac = [[0.0; UNKNOWNS]; 9];
        for c in 0..UNKNOWNS {
            let step = 1e-6 * y[c].abs().max(1.0);
            let (mut a, mut b) = (y, y);
            a[c] += step;
            b[c] -= step;
            let (ra, rb) = (r(&a), r(&b));
            for row in 0..9 {
                jac[row][c] = (ra[row] - rb[row]) / (2.0 * step);
            }
        }
        // (J J^T + mu I) z = -r, dx = J^T z; mu keeps a rank-deficient J solvable.
        let mut jjt = [[0.0; 9]; 9];
        let mut trace = 0.0;
        for i in 0..9 {
            for k in 0..9 {
                jjt[i][k] = (0..UNKNOWNS).map(|c| jac[i][c] * jac[k][c]).sum();
            }
            trace += jjt[i][i];
        }
        for (i, row) in jjt.iter_mut().enumerate() {
            row[i] += 1e-14 * trace;
        }
        let z = solve_dense(jjt, ry.map(|v| -v))?;
        let dx: [f64; UNKNOWNS] = core::array::from_fn(|c| (0..9).map(|i| jac[i][c] * z[i]).sum());
        let mut t = 1.0;
        loop {
            let cand: [f64; UNKNOWNS] = core::array::from_fn(|c| y[c] + t * dx[c]);
            let rc = r(&cand);
            if norm(&rc) < n0 {
                (y, ry) = (cand, rc);
                break;
            }
            t *= 0.5;
            if t < 1e-6 {
                // Stalled at rounding level (or not): the check of (3) decides.
                return (n0 <= stalled).then_some(y);
            }
        }
    }
    (norm(&ry) <= stalled).then_some(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift), values in `[-1, 1)`.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// The data of the quartic with control points `b` at both ends, by (3) with the given
    /// `phi` and `lambda` (the inverse of `segment::end_derivatives`).
    fn data_of(b: &[DVec4; 5], phi: [[f64; 3]; 2], lam: [[f64; 3]; 2]) -> SegmentData {
        let d = [
            [(b[1] - b[0]) * 4.0, (b[2] - b[1] * 2.0 + b[0]) * 12.0, (b[3] - b[2] * 3.0 + b[1] * 3.0 - b[0]) * 24.0],
            [(b[4] - b[3]) * 4.0, (b[4] - b[3] * 2.0 + b[2]) * 12.0, (b[4] - b[3] * 3.0 + b[2] * 3.0 - b[1]) * 24.0],
        ];
        let q = [b[0], b[4]];
        let mut out = SegmentData { q, u: [DVec4::ZERO; 2], u2: [DVec4::ZERO; 2], u3: [DVec4::ZERO; 2] };
        for j in 0..2 {
            let ([f1, f2, f3], [l1, l2, l3]) = (phi[j], lam[j]);
            let u = (d[j][0] - q[j] * l1) / f1;
            let u2 = (d[j][1] - q[j] * l2 - u * (2.0 * l1 * f1 + f2)) / (f1 * f1);
            let u3 = (d[j][2]
                - q[j] * l3
                - u * (3.0 * l2 * f1 + 3.0 * l1 * f2 + f3)
                - u2 * (3.0 * (l1 * f1 * f1 + f1 * f2)))
                / (f1 * f1 * f1);
            (out.u[j], out.u2[j], out.u3[j]) = (u, u2, u3);
        }
        out
    }

    /// Quartics in random 3-spaces of R^4, their data taken by (3) with random
    /// reparameterisations near the linear one: the data span the 3-space, the frame (6) is
    /// singular, and the subspace solve finds a candidate that passes the check of (3) from its
    /// control points (it need not be the quartic the data came from: the solutions form a
    /// family). Measured: all 200 solved.
    #[test]
    fn quartics_in_a_3_space_are_solved() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut solved = 0;
        for _ in 0..200 {
            // An orthonormal basis of a random 3-space.
            let mut e: Vec<DVec4> = Vec::new();
            while e.len() < 3 {
                let mut v = DVec4::new(rng.next(), rng.next(), rng.next(), rng.next());
                for x in &e {
                    v -= *x * x.dot(v);
                }
                if v.length() > 0.1 {
                    e.push(v.normalize());
                }
            }
            let at = |a: f64, b: f64, c: f64| e[0] * a + e[1] * b + e[2] * c;
            // An arc of up to about 90 degrees, the inner points near it.
            let turn = 0.3 + 0.5 * (rng.next() + 1.0);
            let arc = |s: f64| at((turn * s).cos(), (turn * s).sin(), 0.2 * (3.0 * s).sin() * (0.5 + 0.5 * s));
            let mut b: [DVec4; 5] = core::array::from_fn(|i| arc(i as f64 / 4.0));
            b[0] = b[0].normalize();
            b[4] = b[4].normalize();
            for p in b.iter_mut().take(4).skip(1) {
                *p += at(rng.next(), rng.next(), rng.next()) * 0.05;
            }
            let h = 0.5 + rng.next().abs();
            let phi =
                [0, 1].map(|_| [h * (1.0 + 0.3 * rng.next()), 0.2 * h * h * rng.next(), 0.2 * h.powi(3) * rng.next()]);
            let lam = [0, 1].map(|_| [0.3 * rng.next(), 0.3 * rng.next(), 0.3 * rng.next()]);
            let d = data_of(&b, phi, lam);
            let basis = basis_of(&d).expect("data of a quartic in a 3-space span it");
            if let Ok(c) = solve_subspace(&d, h, &basis) {
                assert!(c.conditions_residual <= crate::segment::MAX_CONDITIONS_RESIDUAL, "{c:?}");
                assert!(
                    (c.control_points[0] - d.q[0]).length() < 1e-14 && (c.control_points[4] - d.q[1]).length() < 1e-14
                );
                solved += 1;
            }
        }
        assert_eq!(solved, 200, "{solved} of 200 solved");
    }

    /// Out of a rest with the jerk free: the data of a quartic with `q'(0) = q''(0) = 0` (in
    /// the standard form: `B_0 = B_1 = B_2`) and its jerk replaced by a wrong one; the solve finds
    /// a jerk and a candidate that meet (3), and keeps `U = U^[2] = 0` at the rest.
    #[test]
    fn from_rest_the_jerk_is_found() {
        let q0 = DVec4::new(1.0, 0.0, 0.0, 0.0);
        let q1 = DVec4::new(0.8, 0.3, 0.5, 0.1).normalize();
        let b3 = (q0 * 0.5 + q1 * 0.6 + DVec4::new(0.0, -0.2, 0.1, 0.3)).normalize();
        let b = [q0, q0, q0, b3, q1];
        let h = 0.8;
        let phi = [[h, 0.0, 0.0], [h, 0.1, -0.05]];
        let mut d = data_of(&b, phi, [[0.0; 3], [0.1, -0.2, 0.05]]);
        assert!(d.u[0].length() < 1e-15 && d.u2[0].length() < 1e-15);
        (d.u[0], d.u2[0]) = (DVec4::ZERO, DVec4::ZERO);
        let wrong = DVec4::new(0.0, 1.0, 0.0, 0.0);
        d.u3[0] = wrong;
        // The 3-space of the segment (the wrong jerk leaves it): spanned by Q_0, Q_1 and B_3.
        let basis = basis_of(&SegmentData { u3: [b3 - q0, d.u3[1]], ..d }).unwrap();
        let (c, jerk) = solve_from_rest(&d, h, &basis, 0).unwrap();
        assert!(c.conditions_residual <= crate::segment::MAX_CONDITIONS_RESIDUAL);
        assert!((jerk - wrong).length() > 1e-3, "the jerk was not solved for: {jerk}");
        let fixed = SegmentData { u3: [jerk, d.u3[1]], ..d };
        let again = finish_linear(
            &linear_data(&fixed, &basis),
            c.phi,
            [c.lambda[0][0], c.lambda[0][1], c.lambda[0][2], c.lambda[1][0], c.lambda[1][1], c.lambda[1][2]],
        );
        assert!(again.is_ok(), "the jerk returned does not meet (3) with the candidate: {again:?}");
    }
}
