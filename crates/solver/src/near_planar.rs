//! Near-planar runs: keyframes close to one plane through the origin of R^4 (a turntable
//! tilted slightly out of its plane), whose motion must tend to the planar construction's as
//! they tend to the plane.
//!
//! # Why
//! Exactly planar data get the planar construction ([`crate::special`]): the log map's data,
//! exact on constant-speed turns, and a reparameterisation chosen in the plane. Slightly
//! non-planar data cannot take it (their segments are general), and the general closed form
//! meets an ill-conditioned frame (6) there. The spline estimator's data would solve them, but
//! its C^3 quartic follows a constant-speed turn only to 1.6e-4 rad at 90° per segment: the
//! motion would jump by that much between the planar and the near-planar side.
//!
//! # The construction
//! For a run whose keyframes leave their best-fitting plane `P` (the dominant 2-space of
//! `sum Q_i Q_i^T`) by at most [`NEAR_PLANAR`] of their spread within it ([`plane_of`]):
//!
//! 1. Split every keyframe and every log-map datum into its part in `P` and its part in the
//!    normal plane `P^⊥`: `Q_i = P_i + N_i`, `D_i = D_i^P + D_i^N`.
//! 2. Solve each segment's in-plane part by the planar construction: it fixes the segment's
//!    `phi` and `lambda`.
//! 3. (3) is linear in the data and the control points for fixed `phi` and `lambda`. So the
//!    normal parts `n · U_i, n · U_i^[2], n · U_i^[3]` (for each of the two normals `n`) are
//!    chosen as close as possible to the log map's (least squares, each order scaled by the
//!    spacing `h^k`) subject to: on every segment the inner control points from the left end,
//!    (9)–(11), equal those from the right end, (12)–(14), in the normal components. That is an
//!    equality-constrained least-squares problem, banded along the run
//!    ([`crate::banded`]), the same matrix for both normals.
//! 4. The data `D^P + D^N` are then solved, segment by segment, by the linear construction with
//!    that segment's `phi` ([`crate::special::solve_linear_with`]): twelve equations, consistent
//!    by construction.
//!
//! As the keyframes tend to the plane, `N_i` and the log map's normal parts tend to zero
//! linearly, hence so do the chosen `D^N`, and the motion tends to the planar construction's on
//! the projected keyframes. [`construct`] returns `None` (and the run keeps the spline
//! estimator's data) where a segment fails the linear construction's checks of (3) or `|q|^2`
//! dips below `NORM_CAUTION`; [`crate::prepare`] also keeps the spline's data where they are
//! closer to the reference. The sizes are measured in `docs/special-motions.md`.

use crate::banded::Banded;
use crate::segment::SegmentData;
use crate::special::{SegmentKind, solve_special};
use glam::DVec4;

/// The largest distance of a run's keyframes from their best plane, relative to their spread in
/// it ([`plane_of`]), for which the run is offered the near-planar construction
/// ([`crate::prepare`] then takes it where it is closer to the spline estimator's reference than
/// the spline's own data). Small motions about changing axes also lie close to a plane of R^4,
/// but not within their own spread, so they stay general; the tilted turntable leaves its plane
/// by `0.32 eps`, and from `eps = 1e-4` down the construction is taken and converges
/// (`docs/special-motions.md`).
pub const NEAR_PLANAR: f64 = 1e-2;

/// The eigenvalues (decreasing) and unit eigenvectors of a symmetric 4x4 matrix, by cyclic
/// Jacobi rotations (Golub and Van Loan, *Matrix Computations*, §8.5) to full `f64` accuracy.
fn symmetric_eigen(mut a: [[f64; 4]; 4]) -> ([f64; 4], [DVec4; 4]) {
    let mut v = [[0.0; 4]; 4];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..50 {
        let off: f64 = (0..4)
            .flat_map(|i| (0..4).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let diag: f64 = (0..4).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-32 * diag || off == 0.0 {
            break;
        }
        for p in 0..3 {
            for q in p + 1..4 {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..4 {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..4 {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut() {
                    let (vkp, vkq) = (row[p], row[q]);
                    row[p] = c * vkp - s * vkq;
                    row[q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let mut order = [0, 1, 2, 3];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let values = order.map(|i| a[i][i]);
    let vectors = order.map(|i| DVec4::new(v[0][i], v[1][i], v[2][i], v[3][i]));
    (values, vectors)
}

/// The plane through the origin closest to the unit quaternions `q` (least squares): an
/// orthonormal basis of it, one of its orthogonal complement, and how far the `q` leave it
/// relative to how far they spread within it: `sqrt((l_3 + l_4) / l_2)` for the eigenvalues
/// `l_1 >= .. >= l_4` of `sum q q^T` (`l_1` is the mean orientation's share, `l_2` the turn's
/// within the plane). Relative to `l_2`, not to the size of the `q`: keyframes of a small
/// rotation about changing axes lie close to a plane (within their own small spread), but
/// are not a turn about one axis. `None` for fewer than two points.
pub fn plane_of(q: &[DVec4]) -> Option<([DVec4; 2], [DVec4; 2], f64)> {
    if q.len() < 2 {
        return None;
    }
    let mut m = [[0.0; 4]; 4];
    for x in q {
        let x = x.to_array();
        for i in 0..4 {
            for j in 0..4 {
                m[i][j] += x[i] * x[j];
            }
        }
    }
    let (l, e) = symmetric_eigen(m);
    let inside = l[0] + l[1];
    if !(inside > 0.0) {
        return None;
    }
    let spread = l[1];
    if !(spread > 0.0) {
        return Some(([e[0], e[1]], [e[2], e[3]], 0.0));
    }
    let distance = ((l[2].max(0.0) + l[3].max(0.0)) / spread).sqrt();
    Some(([e[0], e[1]], [e[2], e[3]], distance))
}

/// What the construction gives a run: the rotation data `[U, U^[2], U^[3]]` of its keyframes
/// and the `phi` of each of its segments (`[[phi_{0,1..3}], [phi_{1,1..3}]]`).
pub struct NearPlanar {
    /// The data of keyframes `a..=b`.
    pub data: Vec<[DVec4; 3]>,
    /// The reparameterisation of segments `a + 1..=b`.
    pub phi: Vec<[[f64; 3]; 2]>,
}

/// The near-planar construction (module documentation) of the run of keyframes `q` at the data
/// parameters `t`, from the log map's data `log` of those keyframes, or `None` when the run is
/// not near-planar (or a segment's in-plane part has no planar solution).
pub fn construct(t: &[f64], q: &[DVec4], log: &[[DVec4; 3]]) -> Option<NearPlanar> {
    let n1 = q.len();
    let (inside, normal, distance) = plane_of(q)?;
    if !(distance <= NEAR_PLANAR) {
        return None;
    }
    let proj = |x: DVec4| inside[0] * inside[0].dot(x) + inside[1] * inside[1].dot(x);
    let p: Vec<DVec4> = q.iter().map(|&x| proj(x)).collect();
    let dp: Vec<[DVec4; 3]> = log.iter().map(|d| d.map(proj)).collect();
    // Step 2: the in-plane parts, segment by segment.
    let mut lam = Vec::with_capacity(n1 - 1);
    let mut phi = Vec::with_capacity(n1 - 1);
    for l in 1..n1 {
        let d = SegmentData::from_rotation_data([p[l - 1], p[l]], [dp[l - 1], dp[l]]);
        let c = solve_special(&d, SegmentKind::Planar, t[l] - t[l - 1]).ok()?;
        // A near pole in the plane stays one in R^4 (the check below would refuse it): stop here,
        // before solving the remaining segments.
        if !(crate::motion::smallest_norm_squared(&c.control_points) >= crate::motion::NORM_CAUTION) {
            return None;
        }
        lam.push(c.lambda);
        phi.push(c.phi);
    }
    // Step 3: the normal parts. Unknowns x_i = (n.U_i, n.U2_i, n.U3_i), three per keyframe, and
    // three multipliers per segment, interleaved: x_0, y_1, x_1, y_2, .., x_N.
    let idx_x = |i: usize, k: usize| 6 * i + k;
    let idx_y = |l: usize, k: usize| 6 * (l - 1) + 3 + k;
    let size = 6 * (n1 - 1) + 3;
    let mut kkt = Banded::zeros(size, 8, 8);
    let mut rhs = vec![[0.0; 2]; size];
    let spacing = |i: usize| {
        let left = if i > 0 { t[i] - t[i - 1] } else { f64::INFINITY };
        let right = if i + 1 < n1 { t[i + 1] - t[i] } else { f64::INFINITY };
        left.min(right)
    };
    // The unknowns are scaled, z_{i,k} = h_i^(k+1) x_{i,k} (each order's datum times h^(k+1) is
    // dimensionless), so that the objective is the plain sum of squares and the KKT system is
    // well scaled (unscaled, the weights h^2 .. h^6 left (3) met only to 5e-10 on some runs).
    let unit = |i: usize, k: usize| spacing(i).powi(k as i32 + 1);
    for i in 0..n1 {
        for k in 0..3 {
            kkt.add(idx_x(i, k), idx_x(i, k), 1.0);
            for (m, n) in normal.iter().enumerate() {
                rhs[idx_x(i, k)][m] = unit(i, k) * n.dot(log[i][k]);
            }
        }
    }
    for l in 1..n1 {
        // The mismatch of the inner control points (left end minus right end), as an affine
        // function of the six unknowns of the segment's two keyframes, one normal component at
        // a time (the first component of a scalar-valued "quaternion": (3) and (9)–(14) act on
        // each component alike).
        let lam_rows = lam[l - 1].map(|r| [1.0, r[0], r[1], r[2]]);
        let phi_rows = phi[l - 1].map(|r| [0.0, r[0], r[1], r[2]]);
        let mismatch = |vals: [[f64; 4]; 2]| -> [f64; 3] {
            let d = vals.map(|e| e.map(|v| [v, 0.0, 0.0, 0.0]));
            let (left, right) = crate::segment::control_points(&lam_rows, &phi_rows, &d);
            [1, 2, 3].map(|i| left[i][0] - right[i][0])
        };
        for (m, n) in normal.iter().enumerate() {
            let known = [[n.dot(q[l - 1]), 0.0, 0.0, 0.0], [n.dot(q[l]), 0.0, 0.0, 0.0]];
            let c0 = mismatch(known);
            for r in 0..3 {
                rhs[idx_y(l, r)][m] = -c0[r];
            }
        }
        let zero = [[0.0; 4]; 2];
        let c0 = mismatch(zero);
        for j in 0..2 {
            for k in 0..3 {
                let mut e = zero;
                e[j][k + 1] = 1.0;
                let col = mismatch(e);
                for r in 0..3 {
                    let v = (col[r] - c0[r]) / unit(l - 1 + j, k);
                    if v != 0.0 {
                        kkt.add(idx_y(l, r), idx_x(l - 1 + j, k), v);
                        kkt.add(idx_x(l - 1 + j, k), idx_y(l, r), v);
                    }
                }
            }
        }
    }
    kkt.factor().ok()?;
    kkt.solve(&mut rhs);
    if rhs.iter().any(|r| !r[0].is_finite() || !r[1].is_finite()) {
        return None;
    }
    // Step 4's data: in-plane parts plus the chosen normal parts.
    let data: Vec<[DVec4; 3]> = (0..n1)
        .map(|i| {
            core::array::from_fn(|k| {
                let z = rhs[idx_x(i, k)];
                dp[i][k] + (normal[0] * z[0] + normal[1] * z[1]) * (1.0 / unit(i, k))
            })
        })
        .collect();
    // Step 4 itself, as the solve will run it: the run takes the construction only if every
    // segment passes the linear construction's checks of (3) and keeps `|q|^2` above
    // `NORM_CAUTION`. Where an in-plane part needs large `lambda` (a speed that the linear
    // reparameterisation fits badly: `|lambda|` in the thousands), `q` nears a pole and the
    // twelve equations in R^4 lose digits that the planar six keep: the run is then left to the
    // spline estimator, which is admissible by construction.
    for l in 1..n1 {
        let d = SegmentData::from_rotation_data([q[l - 1], q[l]], [data[l - 1], data[l]]);
        let c = crate::special::solve_linear_with(&d, phi[l - 1]).ok()?;
        let low = crate::motion::smallest_norm_squared(&c.control_points);
        if !(low >= crate::motion::NORM_CAUTION) {
            return None;
        }
    }
    Some(NearPlanar { data, phi })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_finds_the_plane_of_a_tilted_circle() {
        let (a, b) = (DVec4::new(1.0, 2.0, 0.0, -1.0).normalize(), DVec4::new(0.0, 1.0, 3.0, 2.0));
        let b = (b - a * a.dot(b)).normalize();
        let q: Vec<DVec4> = (0..7).map(|i| a * (0.3 * i as f64).cos() + b * (0.3 * i as f64).sin()).collect();
        let (inside, normal, distance) = plane_of(&q).unwrap();
        assert!(distance < 1e-12, "{distance}");
        for x in &q {
            let p = inside[0] * inside[0].dot(*x) + inside[1] * inside[1].dot(*x);
            assert!((p - *x).length() < 1e-12);
            assert!(normal[0].dot(*x).abs() < 1e-12 && normal[1].dot(*x).abs() < 1e-12);
        }
        for (i, e) in inside.iter().chain(normal.iter()).enumerate() {
            assert!((e.length() - 1.0).abs() < 1e-12, "vector {i}");
        }
    }
}
