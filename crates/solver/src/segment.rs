//! One segment of the spherical G^3 spline: the closed form of Section 4 of the paper.
//!
//! Given orientations `Q_0, Q_1`, velocity quaternions `U_0, U_1` and curvature quaternions
//! `U_j^[2]`, `U_j^[3]` at the two ends (the paper's notation for segment `l`, the superscript
//! dropped), the quartic quaternion polynomial `q(t) = sum_i B_i b_i^4(t)` in standard form (5)
//! satisfying the interpolation conditions (3) is found as follows:
//!
//! 1. `alpha_{j,i}` (7) and `beta_{j,i}` (8): coordinates of `U_j^[2]`, `U_j^[3]` in the frame
//!    `(Q_0, Q_1, U_0, U_1)` of assumption (6) ([`crate::frame`]);
//! 2. all real roots `u` of the quartic (21) ([`crate::poly`]);
//! 3. `v = V(u)` (20); a root is admissible when `u > 0` and `v > 0`, since then
//!    `phi_{0,1} = (u v)^(1/4) > 0` and `phi_{1,1} = u / phi_{0,1} > 0` solve (19);
//! 4. the other ten unknowns from (16) (with the correction of `phi_{j,3}` listed in
//!    `docs/errata.md`, item 2);
//! 5. the control quaternions from (9)–(11) at the left end and (12)–(14) at the right end.
//!    `B_1` is taken from (9), `B_3` from (12) and `B_2` as the mean of (10) and (13); the
//!    disagreement between the two ends, relative to the control points, is reported as the
//!    candidate's `residual` and is a direct a-posteriori measure of the accuracy of (16).
//!
//! # Precision
//! For keyframes sampled densely from a smooth motion, the frame (6) is ill-conditioned (its
//! condition number grows like `h^-3` for a spacing `h`), the `alpha` and `beta` become large,
//! the coefficients of (21) are sums of large terms that cancel, and its four roots cluster
//! about `u = h^2` within a relative width of about `1e-4`. A root cluster of width `w` moves by
//! about `eps / w^3` under a relative perturbation `eps` of the coefficients: in `f64` the
//! verdict (how many admissible roots) is then wrong on a good fraction of the segments.
//!
//! The solver therefore evaluates steps 1–5 first in `f64` together with first-order error
//! bounds ([`crate::frame`], [`crate::bound`], [`crate::poly`]). The `f64` result is accepted
//! only when it is *certified*: the frame is invertible, `alpha_{0,3}` and `alpha_{1,2}` (28)
//! and the denominator of (20) are distinguishable from zero, the set of real roots cannot
//! change within the error bounds, every root and every `V(u)` is known to a relative
//! [`CERTIFY_REL_TOL`] (`1e-10`, an order of magnitude below the `1e-9` that the tests
//! demand; the bounds are first order but pessimistic by orders of magnitude in practice), the sign of each `u` and `V(u)` is certain, and
//! the control points computed from both ends agree to [`CERTIFY_REL_TOL`]. Otherwise the same
//! generic code runs again in double-double arithmetic ([`crate::ddouble`], about 32 digits),
//! whose result is final. On ordinary data the `f64` path is taken; the tests measure how often.

use crate::algorithm1::AlphaEnd;
use crate::bound::{Abs, Ring};
use crate::ddouble::DoubleDouble;
use crate::frame::Frame;
use crate::poly::{self, real_roots};
use crate::real::Real;
use arrayvec::ArrayVec;
use glam::DVec4;
use serde::Serialize;

/// The relative accuracy a result must be certified to before the `f64` path is accepted.
pub const CERTIFY_REL_TOL: f64 = 1e-10;

/// The largest disagreement between the control points computed from the two ends (relative to
/// the control points) for which a candidate is offered, in `f64` and in double-double alike.
/// The tests verify (3) to `1e-9` from the control points alone, which differentiates them up to
/// three times and so amplifies their errors by up to three orders of magnitude.
pub const MAX_RESIDUAL: f64 = 1e-12;

/// The largest residual of (3) for the rounded control points for which a candidate is offered
/// (with the solver's `lambda`, `phi` and with those recovered by least squares): half
/// below the `1e-9` that the tests demand of every candidate, since another least-squares
/// recovery of the same rounded points can land slightly differently on badly scaled data.
pub const MAX_CONDITIONS_RESIDUAL: f64 = 5e-10;

/// The largest control point (the data are unit quaternions) of a candidate offered. Beyond it the
/// curve makes an excursion thousands of times the size of the sphere it describes rotations
/// on — a numerically extreme reparameterisation whose `f64` control points carry its
/// derivatives, and hence (3), only to a few digits. Such roots are withheld like unreliable ones.
pub const MAX_EXTENT: f64 = 1e4;

/// The largest condition number of the frame (6) accepted. The data themselves are `f64`
/// values, each known only to a relative `1.1e-16`: beyond `1e14` a perturbation of that size
/// could make the frame singular, and the segment is reported as failing (6) whatever the
/// precision of the arithmetic.
pub const MAX_FRAME_CONDITION: f64 = 1e14;

/// Depth (number of rounded operations on the longest path) of the coefficient expressions,
/// for the rounding part of their error bounds.
const COEFF_DEPTH: u32 = 16;

/// The data of one segment `l`: index 0 is keyframe `l - 1`, index 1 keyframe `l`.
///
/// Quaternions are `DVec4` holding `(q0, q1, q2, q3)`, scalar first (see the crate docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentData {
    /// `Q_{l-1}`, `Q_l`.
    pub q: [DVec4; 2],
    /// `U_{l-1}`, `U_l`.
    pub u: [DVec4; 2],
    /// `U_{l-1}^[2]`, `U_l^[2]`.
    pub u2: [DVec4; 2],
    /// `U_{l-1}^[3]`, `U_l^[3]`.
    pub u3: [DVec4; 2],
}

impl SegmentData {
    /// The data of a segment from its two orientations and the `[U, U^[2], U^[3]]` of each end.
    pub fn from_rotation_data(q: [DVec4; 2], d: [[DVec4; 3]; 2]) -> Self {
        SegmentData { q, u: [d[0][0], d[1][0]], u2: [d[0][1], d[1][1]], u3: [d[0][2], d[1][2]] }
    }
}

pub use crate::real::Precision;

/// The first check of the `f64` path (module documentation) that a result failed: why it was
/// not certified.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, thiserror::Error)]
#[serde(rename_all = "kebab-case")]
pub enum Uncertainty {
    /// The leading coefficient of (21) is within its error bound (the degree is uncertain).
    #[error("leading coefficient of (21) within its error bound")]
    LeadingCoefficient,
    /// The set of real roots of (21) could change within the error bounds.
    #[error("real roots of (21) not certain")]
    RealRoots,
    /// A root `u` of (21) is within its error bound of zero.
    #[error("sign of a root u of (21) not certain")]
    RootSign,
    /// `V(u)` of (20) is within its error bound of zero.
    #[error("sign of V(u) not certain")]
    VSign,
    /// `V(u)` is not known to [`CERTIFY_REL_TOL`].
    #[error("V(u) not accurate to the tolerance")]
    VAccuracy,
    /// The control points from (9)–(11) and from (12)–(14) disagree beyond [`CERTIFY_REL_TOL`].
    #[error("control points from the two ends disagree")]
    ControlPoints,
}

/// One admissible solution of (3): a root `u` of (21) with `u > 0`, `V(u) > 0`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Candidate {
    /// The root `u = phi_{0,1} phi_{1,1}` of (21).
    pub u: f64,
    /// `v = V(u) = phi_{0,1}^3 / phi_{1,1}` (20).
    pub v: f64,
    /// `[[phi_{0,1}, phi_{0,2}, phi_{0,3}], [phi_{1,1}, phi_{1,2}, phi_{1,3}]]`: derivatives of the
    /// reparameterisation at `t = 0` and `t = 1`.
    pub phi: [[f64; 3]; 2],
    /// `[[lambda_{0,1}, lambda_{0,2}, lambda_{0,3}], [lambda_{1,1}, ...]]`; `lambda_{j,0} = 1` (5).
    pub lambda: [[f64; 3]; 2],
    /// The control quaternions `B_0 .. B_4` (Bernstein basis of degree 4 on `[0, 1]`).
    pub control_points: [DVec4; 5],
    /// `max_i |B_i(left) - B_i(right)| / max_i |B_i|` over the inner control points computed
    /// from (9)–(11) and from (12)–(14).
    pub residual: f64,
    /// The residual of (3) itself at both ends for the control points as rounded to `f64`,
    /// relative to the size of its terms, with the solver's `lambda`, `phi` and with those
    /// recovered from the control points by least squares (the larger).
    pub conditions_residual: f64,
}

impl Candidate {
    /// The arc length of `q` in R^4 over `[0, 1]`, the paper's criterion for choosing a root
    /// ([`crate::arc_length::quartic_length`], to `1e-9` relative). Computed on each call, about a microsecond: the
    /// solve needs it only where a segment has two or more admissible candidates.
    pub fn length(&self) -> f64 {
        crate::arc_length::quartic_length(&self.control_points)
    }
}

/// How to choose among the admissible candidates of a segment.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RootChoice {
    /// The paper's choice: the candidate of minimal arc length of the quaternion interpolant.
    #[default]
    MinimalLength,
    /// The `k`-th admissible candidate in increasing `u` (0-based).
    Index(usize),
    /// The candidate whose `u` is nearest to the given value.
    NearestU(f64),
}

/// The most candidates a segment can have: the roots of the quartic (21).
pub const MAX_CANDIDATES: usize = 4;

/// The admissible candidates of a segment ([`SegmentAnalysis::candidates`]): a vector that holds
/// one candidate inline and spills to the heap beyond (nearly every segment has exactly one, and
/// a motion stores a [`SegmentAnalysis`] per segment). It dereferences to `[Candidate]`.
pub type Candidates = smallvec::SmallVec<[Candidate; 1]>;

/// What the construction found on a segment, solvable or not.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentAnalysis {
    /// `alpha_{j,i}` of (7): `alpha[j][i]`.
    pub alpha: [[f64; 4]; 2],
    /// `beta_{j,i}` of (8): `beta[j][i]`.
    pub beta: [[f64; 4]; 2],
    /// The coefficients of (21) in increasing powers of `u`: `[144, 144 a12 a03, -4 A, ..., B_0 B_1]`.
    pub quartic: [f64; 5],
    /// Every real root of (21), increasing.
    pub roots: ArrayVec<f64, 4>,
    /// `V(u)` (20) at each root (same order).
    pub root_v: ArrayVec<f64, 4>,
    /// The admissible candidates, increasing in `u` (at most [`MAX_CANDIDATES`]; one is stored
    /// inline, more on the heap: see [`Candidates`]).
    pub candidates: Candidates,
    /// Admissible roots whose control points could not be computed reliably: the two ends
    /// disagree by more than [`MAX_RESIDUAL`] even in double-double (extreme reparameterisations,
    /// `phi` ratios beyond `1e4`), or whose control points rounded to `f64` no longer satisfy (3)
    /// to [`MAX_CONDITIONS_RESIDUAL`]. They are not offered as candidates: `(u, v, residual)`
    /// (at most [`MAX_CANDIDATES`]; rare, so empty without an allocation).
    pub unreliable: Vec<(f64, f64, f64)>,
    /// The arithmetic of the accepted result.
    pub precision: Precision,
    /// Whether the accepted result passed every check listed in the module documentation.
    /// Always true for `f64`; for double-double false only in (near-)degenerate cases such as
    /// an exact double root.
    pub certified: bool,
    /// The first check that failed for the accepted precision (`None` when certified).
    pub uncertain: Option<Uncertainty>,
    /// Skeel's condition number of the frame (6).
    pub frame_condition: f64,
}

/// Why a segment has no admissible interpolant. Every variant names the condition of the paper.
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SegmentFailure {
    /// Assumption (6): the frame is singular to working precision.
    #[error(
        "assumption (6) fails: det(Q_l-1, Q_l, U_l-1, U_l) is zero to working precision \
         (condition number {condition:.3e})"
    )]
    DependentFrame {
        /// Skeel's condition number of the frame, infinite if a pivot vanished exactly.
        condition: f64,
    },
    /// Condition (28): `alpha_{0,3} = 0`.
    #[error(
        "condition (28) fails: alpha_0,3 = {value:.3e} is zero within its error bound {bound:.1e} \
         (U^[2]_l-1 lies in span(Q_l-1, Q_l, U_l-1))"
    )]
    Alpha03Vanishes {
        /// The computed value.
        value: f64,
        /// Its error bound.
        bound: f64,
    },
    /// Condition (28): `alpha_{1,2} = 0`.
    #[error(
        "condition (28) fails: alpha_1,2 = {value:.3e} is zero within its error bound {bound:.1e} \
         (U^[2]_l lies in span(Q_l-1, Q_l, U_l))"
    )]
    Alpha12Vanishes {
        /// The computed value.
        value: f64,
        /// Its error bound.
        bound: f64,
    },
    /// The denominator `2 a12 (3 a02 a03 - b03) + 6 a10 a03` of (20) vanishes.
    #[error("the denominator of V(u) in (20) is zero within its error bound ({value:.3e})")]
    VanishingDenominator {
        /// The computed value.
        value: f64,
    },
    /// (21) has no real root.
    #[error("the quartic (21) has no real root (coefficients, increasing powers: {coefficients:?})")]
    NoRealRoot {
        /// The coefficients of (21), increasing powers.
        coefficients: [f64; 5],
    },
    /// Real roots exist, none with `u > 0` and `V(u) > 0`.
    #[error(
        "the quartic (21) has real roots u = {roots:?} but none is admissible: (19) needs u > 0 and \
         V(u) > 0 (20), and V(u) = {v:?}"
    )]
    NoAdmissibleRoot {
        /// The real roots of (21).
        roots: Vec<f64>,
        /// `V(u)` at each.
        v: Vec<f64>,
    },
    /// The only admissible roots give control points that cannot be computed reliably.
    #[error(
        "the admissible root u = {u:.6e} of (21) gives a numerically extreme solution: its control \
         points meet (3) only to {residual:.1e} (relative), even computed in double-double"
    )]
    Unreliable {
        /// The root.
        u: f64,
        /// The relative disagreement.
        residual: f64,
    },
    /// Equal orientations (a rest) with a velocity `U` that does not vanish: (3) at the two
    /// ends then asks one quaternion curve to stand still and to turn at speed.
    #[error(
        "condition (3) cannot hold: the orientations are equal (a rest) but the velocity does not \
         vanish (largest |U| = {largest:.3e}); unpin it or give different orientations"
    )]
    RestWithRotation {
        /// The largest `|U|` at the segment's ends.
        largest: f64,
    },
    /// The data span a 3-space of R^4 (the frame (6) singular), and (3) solved in that 3-space
    /// ([`crate::subspace`]) has no solution at a pace within a factor `limit` of the spacing.
    #[error(
        "assumption (6) fails: the data span a 3-space of R^4, and (3) has no solution in it at a \
         pace within a factor {limit} of the keyframe spacing. After a rest of the orientation alone \
         (the centre moving on), G^3 holds the turn out of it on one axis to third order at every \
         knot on that axis, and one quartic cannot leave the axis here: let the centre rest with \
         the orientation (a pause of the whole body), or let the body turn during the slide"
    )]
    NoSubspaceSolution {
        /// [`crate::subspace::STRETCH_LIMIT`].
        limit: f64,
    },
    /// A [`RootChoice::Index`] beyond the candidates.
    #[error("root choice {index} is out of range: the segment has {count} admissible candidates")]
    ChoiceOutOfRange {
        /// The requested index.
        index: usize,
        /// The number of candidates.
        count: usize,
    },
}

impl SegmentFailure {
    /// The paper's condition that fails, as a short label for badges: `"(6)"` (the frame),
    /// `"(28)"`, `"(20)"` (the denominator of `V`), `"(21)"` (no real root), `"(19)"` (no root
    /// with `u > 0`, `V(u) > 0`), `"(3)"` (the only roots meet the conditions only approximately),
    /// or `"root choice"`.
    pub fn condition(&self) -> &'static str {
        match self {
            SegmentFailure::DependentFrame { .. } | SegmentFailure::NoSubspaceSolution { .. } => "(6)",
            SegmentFailure::Alpha03Vanishes { .. } | SegmentFailure::Alpha12Vanishes { .. } => "(28)",
            SegmentFailure::VanishingDenominator { .. } => "(20)",
            SegmentFailure::NoRealRoot { .. } => "(21)",
            SegmentFailure::NoAdmissibleRoot { .. } => "(19)",
            SegmentFailure::Unreliable { .. } | SegmentFailure::RestWithRotation { .. } => "(3)",
            SegmentFailure::ChoiceOutOfRange { .. } => "root choice",
        }
    }
}

impl SegmentAnalysis {
    /// The index of the candidate `choice` selects.
    ///
    /// # Errors
    /// [`SegmentFailure::NoRealRoot`] or [`SegmentFailure::NoAdmissibleRoot`] when there is no
    /// candidate, [`SegmentFailure::ChoiceOutOfRange`] for an index beyond the candidates.
    pub fn choose(&self, choice: RootChoice) -> Result<usize, SegmentFailure> {
        if self.candidates.is_empty() {
            if let Some(&(u, _, residual)) = self.unreliable.first() {
                return Err(SegmentFailure::Unreliable { u, residual });
            }
            return Err(if self.roots.is_empty() {
                SegmentFailure::NoRealRoot { coefficients: self.quartic }
            } else {
                SegmentFailure::NoAdmissibleRoot { roots: self.roots.to_vec(), v: self.root_v.to_vec() }
            });
        }
        let n = self.candidates.len();
        match choice {
            RootChoice::MinimalLength if n == 1 => Ok(0),
            RootChoice::MinimalLength => {
                let lengths: ArrayVec<f64, 4> = self.candidates.iter().map(Candidate::length).collect();
                Ok((0..n).min_by(|&a, &b| lengths[a].total_cmp(&lengths[b])).unwrap_or(0))
            }
            RootChoice::Index(k) if k < n => Ok(k),
            RootChoice::Index(k) => Err(SegmentFailure::ChoiceOutOfRange { index: k, count: n }),
            RootChoice::NearestU(u) => Ok((0..n)
                .min_by(|&a, &b| (self.candidates[a].u - u).abs().total_cmp(&(self.candidates[b].u - u).abs()))
                .unwrap_or(0)),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The formulas, written once over `Ring` (values in `T`, magnitudes in `Abs`).

/// `B_0`, `B_1` of (23).
#[inline(always)]
fn b0_b1<R: Ring>(a: &[[R; 4]; 2], b: &[[R; 4]; 2]) -> (R, R) {
    (a[0][3] * b[0][1] - a[0][1] * b[0][3], a[1][2] * b[1][0] - a[1][0] * b[1][2])
}

/// The coefficients of (21) in increasing powers of `u`.
#[inline(always)]
pub(crate) fn quartic_coefficients<R: Ring>(a: &[[R; 4]; 2], b: &[[R; 4]; 2]) -> [R; 5] {
    let k = R::c;
    let (bz, bo) = b0_b1(a, b);
    let [_, a01, a02, a03] = a[0];
    let [a10, _, a12, a13] = a[1];
    let [_, b01, _, b03] = b[0];
    let [b10, _, b12, _] = b[1];
    // A of (21).
    let big_a = b[1][2] * b03 - k(3.0) * (a03 * b10 + a02 * a03 * b12 + a12 * b01 + a12 * a13 * b03)
        + k(9.0) * (a02 * a12 * a13 * a03 + a01 * a02 * a12 + a10 * (a01 + a03 * a13))
        - k(9.0) * (a12 * a12) * (a03 * a03);
    [k(144.0), k(144.0) * a12 * a03, k(-4.0) * big_a, k(6.0) * (a12 * a12 * bz + a03 * a03 * bo), bo * bz]
}

/// `V(u) = (n0 + n1 u + n2 u^2) / den` of (20): returns `([n0, n1, n2], den)`.
#[inline(always)]
pub(crate) fn v_parts<R: Ring>(a: &[[R; 4]; 2], b: &[[R; 4]; 2]) -> ([R; 3], R) {
    let k = R::c;
    let (_, bo) = b0_b1(a, b);
    let [_, _, a02, a03] = a[0];
    let [a10, _, a12, _] = a[1];
    let num = [k(12.0) * a12, k(6.0) * a12 * a12 * a03, a03 * bo];
    let den = k(2.0) * a12 * (k(3.0) * a02 * a03 - b[0][3]) + k(6.0) * a10 * a03;
    (num, den)
}

/// The ten unknowns of (16) from `phi_{0,1}, phi_{1,1}`: returns `(lambda, phi)` with
/// `lambda[j] = [1, lambda_{j,1}, lambda_{j,2}, lambda_{j,3}]`, `phi[j] = [0, phi_{j,1}, ...]`.
///
/// The last term of `phi_{j,3}` is the corrected one (`docs/errata.md`, item 2):
/// `eta_{1-j} / (6 alpha_{j,3-j} phi_{j,1}) (6 phi_{j,1} alpha_{j,2+j} - beta_{1-j,j} phi_{1-j,1}^3 - 12 (-1)^j)`.
fn unknowns<T: Real>(a: &[[T; 4]; 2], b: &[[T; 4]; 2], p: [T; 2]) -> ([[T; 4]; 2], [[T; 4]; 2]) {
    let c = T::from_f64;
    let p3 = [p[0] * p[0] * p[0], p[1] * p[1] * p[1]];
    let p2 = [p[0] * p[0], p[1] * p[1]];
    // eta_l = 6 phi_{l,1} + beta_{1-l,2+l} phi_{1-l,1}^3.
    let eta = [c(6.0) * p[0] + b[1][2] * p3[1], c(6.0) * p[1] + b[0][3] * p3[0]];
    let mut lam = [[c(1.0), c(0.0), c(0.0), c(0.0)]; 2];
    let mut phi = [[c(0.0), p[0], c(0.0), c(0.0)], [c(0.0), p[1], c(0.0), c(0.0)]];
    for j in 0..2 {
        let k = 1 - j;
        let sg = if j == 0 { 1.0 } else { -1.0 }; // (-1)^j
        // r = alpha_{1-j,j} / alpha_{1-j,2+j}; appears throughout.
        let r = a[k][j] / a[k][2 + j];
        let bk = b[k][j] * p3[k]; // beta_{1-j,j} phi_{1-j,1}^3
        lam[j][1] = (c(-24.0 * sg) - bk) / c(6.0) + r * eta[j] / c(6.0);
        lam[j][2] = c(12.0) + a[k][j] * p2[k] + bk.scale(sg) - a[j][j] * p2[j] - (r * eta[j]).scale(sg);
        lam[j][3] = a[j][j] * eta[k] / a[j][3 - j] + c(3.0) * r * eta[j] + c(6.0) * (a[0][j] * p2[0] - a[1][j] * p2[1])
            - b[j][j] * p3[j]
            - c(3.0) * bk
            + c(-24.0 * sg);
        phi[j][2] = -(eta[k] / (c(3.0) * p[j] * a[j][3 - j])) - p[j] * r * eta[j] / c(6.0)
            + p[j] * (bk + c(12.0 * sg)) / c(6.0);
        phi[j][3] = p[j]
            * (c(3.0) * a[j][j] * p2[j] + c(6.0) - b[j][2 + j] * p2[j] + bk * bk / c(12.0) - c(3.0) * p2[k] * a[k][j]
                + bk.scale(sg))
            + p[j] * r * r * eta[j] * eta[j] / c(12.0)
            - (p[j] * r * eta[j] * (c(6.0) + bk.scale(sg))).scale(sg) / c(6.0)
            + a[k][j] * eta[0] * eta[1] / (c(6.0) * a[1][2] * a[0][3] * p[j])
            + eta[k] / (c(6.0) * a[j][3 - j] * p[j]) * (c(6.0) * p[j] * a[j][2 + j] - bk - c(12.0 * sg));
    }
    (lam, phi)
}

type Q<T> = [T; 4];

#[inline(always)]
fn comb<T: Real>(terms: &[(T, &Q<T>)]) -> Q<T> {
    let mut out = [T::from_f64(0.0); 4];
    for (s, v) in terms {
        for i in 0..4 {
            out[i] += *s * v[i];
        }
    }
    out
}

/// Derivatives 1..3 of `q` at an end from (3): `lambda`, `phi` of that end and its data.
fn end_derivatives<T: Real>(l: &[T; 4], f: &[T; 4], q: &Q<T>, u: &Q<T>, u2: &Q<T>, u3: &Q<T>) -> [Q<T>; 3] {
    let c = T::from_f64;
    let d1 = comb(&[(l[1], q), (f[1], u)]);
    let d2 = comb(&[(l[2], q), (c(2.0) * l[1] * f[1] + f[2], u), (f[1] * f[1], u2)]);
    let d3 = comb(&[
        (l[3], q),
        (c(3.0) * l[2] * f[1] + c(3.0) * l[1] * f[2] + f[3], u),
        (c(3.0) * (l[1] * f[1] * f[1] + f[1] * f[2]), u2),
        (f[1] * f[1] * f[1], u3),
    ]);
    [d1, d2, d3]
}

/// The residual of (3) for the rounded control points `b`: the end derivatives of the Bézier
/// curve against the right-hand sides from `lambda`, `phi` and the data, each order relative to
/// the sum of the norms of its terms. Computed in `f64` on the values offered to the caller.
pub(crate) fn conditions_residual<T: Real>(
    b: &[DVec4; 5],
    lam: &[[T; 4]; 2],
    phi: &[[T; 4]; 2],
    d: &[[Q<T>; 4]; 2],
) -> f64 {
    conditions_residual_of(&crate::translation::end_derivatives(b), &derivative_noise(b), lam, phi, d)
}

/// [`conditions_residual`] from the end derivatives `ends` of the control points
/// ([`crate::translation::end_derivatives`]) and their [`derivative_noise`], which
/// [`recovered_residual_of`] reads too.
fn conditions_residual_of<T: Real>(
    ends: &[[DVec4; 4]; 2],
    noise: &[[f64; 3]; 2],
    lam: &[[T; 4]; 2],
    phi: &[[T; 4]; 2],
    d: &[[Q<T>; 4]; 2],
) -> f64 {
    let mut worst: f64 = 0.0;
    for j in 0..2 {
        let l = lam[j].map(|x| x.to_f64());
        let f = phi[j].map(|x| x.to_f64());
        let [q, u, u2, u3] = d[j].map(|v| to_dvec4(&v));
        let terms: [&[(f64, DVec4)]; 3] = [
            &[(l[1], q), (f[1], u)],
            &[(l[2], q), (2.0 * l[1] * f[1] + f[2], u), (f[1] * f[1], u2)],
            &[
                (l[3], q),
                (3.0 * l[2] * f[1] + 3.0 * l[1] * f[2] + f[3], u),
                (3.0 * (l[1] * f[1] * f[1] + f[1] * f[2]), u2),
                (f[1] * f[1] * f[1], u3),
            ],
        ];
        for k in 0..3 {
            let rhs = terms[k].iter().fold(DVec4::ZERO, |acc, (c, v)| acc + *v * *c);
            let size: f64 = terms[k].iter().map(|(c, v)| (*v * *c).length()).sum::<f64>() + ends[j][k + 1].length();
            let r = ((ends[j][k + 1] - rhs).length() - noise[j][k]).max(0.0);
            worst = worst.max(r / size.max(f64::MIN_POSITIVE));
        }
    }
    worst
}

/// The rounding error that `f64` control points carry into the end derivatives of order
/// `k = 1, 2, 3`: `n!/(n-k)! sum_i binom(k, i) |B_i| 8u` (points known to a few units of the last
/// place). Residuals of (3) are measured in excess of it: below it they say nothing about the
/// solution, only about the representation.
fn derivative_noise(b: &[DVec4; 5]) -> [[f64; 3]; 2] {
    let u = f64::EPSILON / 2.0;
    let f = [4.0, 12.0, 24.0];
    let binom = [[1.0, 1.0, 0.0, 0.0], [1.0, 2.0, 1.0, 0.0], [1.0, 3.0, 3.0, 1.0]];
    let len = b.map(|p| p.length());
    let mut out = [[0.0; 3]; 2];
    for k in 0..3 {
        let left: f64 = (0..=k + 1).map(|i| binom[k][i] * len[i]).sum();
        let right: f64 = (0..=k + 1).map(|i| binom[k][i] * len[4 - i]).sum();
        out[0][k] = f[k] * left * 8.0 * u;
        out[1][k] = f[k] * right * 8.0 * u;
    }
    out
}

/// The residual of (3) when `lambda` and `phi` are *recovered* from the rounded control points
/// `b` by least squares, order after order (what a consumer of the control points can check):
/// `q'(j) = l1 Q + f1 U`, then `q''(j) - f1^2 U^[2] = l2 Q + X U`, then
/// `q'''(j) - f1^3 U^[3] - 3 (l1 f1^2 + f1 f2) U^[2] = l3 Q + Y U` with `f2 = X - 2 l1 f1`; each
/// relative to the sum of the norms of its terms. Where the data are badly scaled, `phi_{j,1}`
/// recovered from the rounded points can differ from the solver's, and the higher orders amplify
/// the difference; a candidate is offered only when this residual is small too.
///
/// `ends`, `noise`: [`crate::translation::end_derivatives`] and [`derivative_noise`] of the
/// control points (shared with [`conditions_residual_of`]).
fn recovered_residual_of<T: Real>(
    ends: &[[DVec4; 4]; 2],
    noise: &[[f64; 3]; 2],
    lam: &[[T; 4]; 2],
    phi: &[[T; 4]; 2],
    d: &[[Q<T>; 4]; 2],
) -> f64 {
    let mut worst: f64 = 0.0;
    for j in 0..2 {
        let [q, u, u2, u3] = d[j].map(|v| to_dvec4(&v));
        // Least squares on the columns (Q, U) by modified Gram–Schmidt with one
        // reorthogonalisation: coordinates of a vector in span(Q, U) and the remainder.
        let r11 = q.length();
        let e1 = q / r11;
        let mut w = u;
        let mut r12 = 0.0;
        for _ in 0..2 {
            let c = e1.dot(w);
            r12 += c;
            w -= e1 * c;
        }
        let r22 = w.length();
        if !(r22 > 0.0) {
            return f64::INFINITY;
        }
        let e2 = w / r22;
        let fit = |b: DVec4| -> (f64, f64, f64) {
            let (mut c1, mut c2) = (0.0, 0.0);
            let mut res = b;
            for _ in 0..2 {
                let a1 = e1.dot(res);
                c1 += a1;
                res -= e1 * a1;
                let a2 = e2.dot(res);
                c2 += a2;
                res -= e2 * a2;
            }
            let y = c2 / r22;
            ((c1 - r12 * y) / r11, y, res.length())
        };
        let [_, d1, d2, d3] = ends[j];
        let (l1, f1, r1) = fit(d1);
        let s1 = d1.length() + (q * l1).length() + (u * f1).length();
        let rhs2 = d2 - u2 * (f1 * f1);
        let (l2, x, r2) = fit(rhs2);
        let s2 = d2.length() + (u2 * (f1 * f1)).length() + (q * l2).length() + (u * x).length();
        let f2 = x - 2.0 * l1 * f1;
        let c2 = 3.0 * (l1 * f1 * f1 + f1 * f2);
        let rhs3 = d3 - u3 * (f1 * f1 * f1) - u2 * c2;
        let (l3, y, r3) = fit(rhs3);
        let s3 =
            d3.length() + (u3 * (f1 * f1 * f1)).length() + (u2 * c2).length() + (q * l3).length() + (u * y).length();
        for (k, (r, s)) in [(r1, s1), (r2, s2), (r3, s3)].into_iter().enumerate() {
            worst = worst.max((r - noise[j][k]).max(0.0) / s.max(f64::MIN_POSITIVE));
        }
        // The recovered lambda, phi against the solver's, each relative to the larger of its
        // value and the scale `|q^(k)(j)| / min(|Q|, |U|)` of its condition.
        let f3 = y - 3.0 * l2 * f1 - 3.0 * l1 * f2;
        let l = lam[j].map(|v| v.to_f64());
        let f = phi[j].map(|v| v.to_f64());
        let m = q.length().min(u.length()).max(f64::MIN_POSITIVE);
        for (k, (got, want)) in
            [(1, (l1, l[1])), (1, (f1, f[1])), (2, (l2, l[2])), (2, (f2, f[2])), (3, (l3, l[3])), (3, (f3, f[3]))]
        {
            let scale = want.abs().max((ends[j][k].length() + noise[j][k - 1] / 1e-8) / m).max(f64::MIN_POSITIVE);
            worst = worst.max((got - want).abs() / scale);
        }
    }
    worst
}

/// Control points from the left end, (9)–(11), and from the right end, (12)–(14).
pub(crate) fn control_points<T: Real>(
    lam: &[[T; 4]; 2],
    phi: &[[T; 4]; 2],
    d: &[[Q<T>; 4]; 2],
) -> ([Q<T>; 5], [Q<T>; 5]) {
    let c = T::from_f64;
    let [dl1, dl2, dl3] = end_derivatives(&lam[0], &phi[0], &d[0][0], &d[0][1], &d[0][2], &d[0][3]);
    let [dr1, dr2, dr3] = end_derivatives(&lam[1], &phi[1], &d[1][0], &d[1][1], &d[1][2], &d[1][3]);
    let z = [c(0.0); 4];
    let mut left = [z; 5];
    let mut right = [z; 5];
    left[0] = d[0][0];
    right[4] = d[1][0];
    for i in 0..4 {
        left[1][i] = left[0][i] + dl1[i] / c(4.0);
        left[2][i] = c(2.0) * left[1][i] - left[0][i] + dl2[i] / c(12.0);
        left[3][i] = c(3.0) * (left[2][i] - left[1][i]) + left[0][i] + dl3[i] / c(24.0);
        right[3][i] = right[4][i] - dr1[i] / c(4.0);
        right[2][i] = c(2.0) * right[3][i] - right[4][i] + dr2[i] / c(12.0);
        right[1][i] = c(3.0) * (right[2][i] - right[3][i]) + right[4][i] - dr3[i] / c(24.0);
    }
    left[4] = right[4];
    right[0] = left[0];
    (left, right)
}

// ---------------------------------------------------------------------------------------------

/// A result of one precision, before conversion.
struct Evaluation<T> {
    alpha: [[T; 4]; 2],
    beta: [[T; 4]; 2],
    quartic: [T; 5],
    roots: ArrayVec<f64, 4>,
    root_v: ArrayVec<f64, 4>,
    candidates: Candidates,
    /// The first check that failed, if any.
    uncertain: Option<Uncertainty>,
    frame_condition: f64,
}

fn arr<T: Real>(v: DVec4) -> Q<T> {
    [T::from_f64(v.x), T::from_f64(v.y), T::from_f64(v.z), T::from_f64(v.w)]
}

fn to_dvec4<T: Real>(q: &Q<T>) -> DVec4 {
    DVec4::new(q[0].to_f64(), q[1].to_f64(), q[2].to_f64(), q[3].to_f64())
}

/// Steps 1–5 of the module documentation in precision `T`; `prebuilt` is the frame (6) of the
/// segment's `Q`, `U` when the caller has it (Algorithm 1 builds the same one: it is not built
/// twice), otherwise it is built here.
///
/// `alpha_cache`: `(U^[2], alpha, bounds)` of each end as `Frame::coords` of `prebuilt` gave them
/// ([`crate::algorithm1::Frames::alpha`]); used only when both ends' `U^[2]` are bit for bit
/// those of `data` (then the values are those computed here, to the bit); otherwise all four
/// coordinate vectors are computed here.
fn evaluate<T: Real>(
    data: &SegmentData,
    prebuilt: Option<&Frame<T>>,
    alpha_cache: Option<&[AlphaEnd; 2]>,
) -> Result<Evaluation<T>, SegmentFailure> {
    evaluate_inline(data, prebuilt, alpha_cache)
}

/// [`evaluate`] in `f64`, compiled for AVX2 where the CPU has it (no fused multiply-add outside
/// [`Frame::coords_many`], which has its own: bit for bit the portable results).
fn evaluate_f64(
    data: &SegmentData,
    prebuilt: Option<&Frame<f64>>,
    alpha_cache: Option<&[AlphaEnd; 2]>,
) -> Result<Evaluation<f64>, SegmentFailure> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        fn avx2(
            data: &SegmentData,
            prebuilt: Option<&Frame<f64>>,
            alpha_cache: Option<&[AlphaEnd; 2]>,
        ) -> Result<Evaluation<f64>, SegmentFailure> {
            evaluate_inline(data, prebuilt, alpha_cache)
        }
        // SAFETY: the CPU has AVX2 (checked on the line above).
        return unsafe { avx2(data, prebuilt, alpha_cache) };
    }
    evaluate_inline(data, prebuilt, alpha_cache)
}

/// The body of [`evaluate`] (inlined into [`evaluate_f64`]'s AVX2 build).
#[inline(always)]
fn evaluate_inline<T: Real>(
    data: &SegmentData,
    prebuilt: Option<&Frame<T>>,
    alpha_cache: Option<&[AlphaEnd; 2]>,
) -> Result<Evaluation<T>, SegmentFailure> {
    let d: [[Q<T>; 4]; 2] = [0, 1].map(|j| [arr(data.q[j]), arr(data.u[j]), arr(data.u2[j]), arr(data.u3[j])]);
    let built;
    let frame = match prebuilt {
        Some(f) => f,
        None => {
            built = Frame::<T>::new([d[0][0], d[1][0], d[0][1], d[1][1]])
                .map_err(|s| SegmentFailure::DependentFrame { condition: s.condition })?;
            &built
        }
    };
    if frame.condition > MAX_FRAME_CONDITION {
        return Err(SegmentFailure::DependentFrame { condition: frame.condition });
    }
    let zero = T::from_f64(0.0);
    let mut alpha = [[zero; 4]; 2];
    let mut beta = alpha;
    let mut alpha_err = [[0.0; 4]; 2];
    let mut beta_err = alpha_err;
    let bits = |v: DVec4| v.to_array().map(f64::to_bits);
    let cached = prebuilt.and(alpha_cache).filter(|c| (0..2).all(|j| bits(c[j].0) == bits(data.u2[j])));
    if let Some(c) = cached {
        let betas = frame.coords_many(&[d[0][3], d[1][3]]);
        for j in 0..2 {
            alpha[j] = c[j].1.map(T::from_f64);
            alpha_err[j] = c[j].2;
            (beta[j], beta_err[j]) = betas[j];
        }
    } else {
        let all = frame.coords_many(&[d[0][2], d[0][3], d[1][2], d[1][3]]);
        for j in 0..2 {
            (alpha[j], alpha_err[j]) = all[2 * j];
            (beta[j], beta_err[j]) = all[2 * j + 1];
        }
    }
    // (28)
    let a03 = alpha[0][3].to_f64();
    if a03.abs() <= alpha_err[0][3] {
        return Err(SegmentFailure::Alpha03Vanishes { value: a03, bound: alpha_err[0][3] });
    }
    let a12 = alpha[1][2].to_f64();
    if a12.abs() <= alpha_err[1][2] {
        return Err(SegmentFailure::Alpha12Vanishes { value: a12, bound: alpha_err[1][2] });
    }
    let mut uncertain = None;
    let mut flag = |why: Uncertainty| {
        uncertain.get_or_insert(why);
    };
    let abs_a = [0, 1].map(|j| [0, 1, 2, 3].map(|i| Abs::input(alpha[j][i].to_f64(), alpha_err[j][i])));
    let abs_b = [0, 1].map(|j| [0, 1, 2, 3].map(|i| Abs::input(beta[j][i].to_f64(), beta_err[j][i])));

    let coeffs = quartic_coefficients(&alpha, &beta);
    let coeff_err = quartic_coefficients(&abs_a, &abs_b).map(|m| m.error::<T>(COEFF_DEPTH));
    let found = real_roots(&coeffs, &coeff_err, CERTIFY_REL_TOL);
    if !found.certain {
        flag(if found.dropped_leading { Uncertainty::LeadingCoefficient } else { Uncertainty::RealRoots });
    }

    let (num, den) = v_parts(&alpha, &beta);
    let (num_abs, den_abs) = v_parts(&abs_a, &abs_b);
    let den_err = den_abs.error::<T>(COEFF_DEPTH);
    if den.to_f64().abs() <= den_err {
        return Err(SegmentFailure::VanishingDenominator { value: den.to_f64() });
    }
    let num_err = num_abs.map(|m| m.error::<T>(COEFF_DEPTH));

    let mut roots = ArrayVec::new();
    let mut root_v = ArrayVec::new();
    let mut candidates = Candidates::new();
    for root in &found.roots {
        let u = root.x;
        let uf = u.to_f64();
        let nv = poly::eval(&num, u);
        let dn = num[1] + num[2].scale(2.0) * u;
        let au = uf.abs();
        let n_bound = (num_err[0] + au * (num_err[1] + au * num_err[2]))
            + crate::real::gamma::<T>(6) * (num_abs[0].v + au * (num_abs[1].v + au * num_abs[2].v))
            + dn.to_f64().abs() * root.radius;
        let v = nv / den;
        let vf = v.to_f64();
        roots.push(uf);
        root_v.push(vf);
        // The sign of u must be certain; for u > 0 also the sign of V(u), and v accurate.
        if root.radius >= au {
            flag(Uncertainty::RootSign);
        } else if uf > 0.0 {
            if nv.to_f64().abs() <= n_bound {
                flag(Uncertainty::VSign);
            } else if n_bound / nv.to_f64().abs() + den_err / den.to_f64().abs() > CERTIFY_REL_TOL {
                flag(Uncertainty::VAccuracy);
            }
        }
        if !(uf > 0.0 && vf > 0.0) {
            continue;
        }
        // (19): phi_{0,1} = (u v)^(1/4), phi_{1,1} = u / phi_{0,1}.
        let p0 = (u * v).sqrt().sqrt();
        let p1 = u / p0;
        let (lam, phi) = unknowns(&alpha, &beta, [p0, p1]);
        let (left, right) = control_points(&lam, &phi, &d);
        let mut b = [DVec4::ZERO; 5];
        let mut scale: f64 = 0.0;
        let mut mismatch: f64 = 0.0;
        let half = T::from_f64(0.5);
        for i in 0..5 {
            let bi: Q<T> = match i {
                0 | 1 => left[i],
                3 | 4 => right[i],
                _ => [0, 1, 2, 3].map(|k| (left[2][k] + right[2][k]) * half),
            };
            b[i] = to_dvec4(&bi);
            scale = scale.max(b[i].length());
            for k in 0..4 {
                mismatch = mismatch.max((left[i][k] - right[i][k]).abs().to_f64());
            }
        }
        let residual = mismatch / scale;
        // Both residuals read the control points' end derivatives and their noise: computed once.
        let (ends, noise) = (crate::translation::end_derivatives(&b), derivative_noise(&b));
        let conditions = conditions_residual_of(&ends, &noise, &lam, &phi, &d)
            .max(recovered_residual_of(&ends, &noise, &lam, &phi, &d));
        if !(residual <= MAX_RESIDUAL && conditions <= MAX_CONDITIONS_RESIDUAL) || b.iter().any(|p| !p.is_finite()) {
            flag(Uncertainty::ControlPoints);
        }
        let get = |m: &[[T; 4]; 2]| [0, 1].map(|j| [1, 2, 3].map(|i| m[j][i].to_f64()));
        candidates.push(Candidate {
            u: uf,
            v: vf,
            phi: get(&phi),
            lambda: get(&lam),
            control_points: b,
            residual,
            conditions_residual: conditions,
        });
    }
    Ok(Evaluation {
        alpha,
        beta,
        quartic: coeffs,
        roots,
        root_v,
        candidates,
        uncertain,
        frame_condition: frame.condition,
    })
}

fn convert<T: Real>(e: Evaluation<T>, precision: Precision) -> SegmentAnalysis {
    let f = |m: &[[T; 4]; 2]| m.map(|r| r.map(|x| x.to_f64()));
    let mut candidates = e.candidates;
    let mut unreliable = Vec::new();
    candidates.retain(|c| {
        let extent = c.control_points.iter().map(|b| b.length()).fold(0.0, f64::max);
        let ok = c.residual <= MAX_RESIDUAL && c.conditions_residual <= MAX_CONDITIONS_RESIDUAL && extent <= MAX_EXTENT;
        if !ok {
            unreliable.push((c.u, c.v, c.residual.max(c.conditions_residual)));
        }
        ok
    });
    SegmentAnalysis {
        alpha: f(&e.alpha),
        beta: f(&e.beta),
        quartic: e.quartic.map(|x| x.to_f64()),
        roots: e.roots,
        root_v: e.root_v,
        candidates,
        unreliable,
        precision,
        certified: e.uncertain.is_none(),
        uncertain: e.uncertain,
        frame_condition: e.frame_condition,
    }
}

/// Solves one segment: the admissible quartic interpolants of (3) in standard form (5).
///
/// The result lists every admissible candidate; [`SegmentAnalysis::choose`] picks one.
///
/// # Errors
/// The degeneracies that prevent the construction of Section 4 altogether:
/// [`SegmentFailure::DependentFrame`] (6), [`SegmentFailure::Alpha03Vanishes`] and
/// [`SegmentFailure::Alpha12Vanishes`] (28), [`SegmentFailure::VanishingDenominator`] (20),
/// each decided in double-double precision. A segment whose quartic has no admissible root is
/// not an error here: its analysis has no candidates, and `choose` says why.
pub fn solve_segment(data: &SegmentData) -> Result<SegmentAnalysis, SegmentFailure> {
    solve_segment_framed(data, None, None)
}

/// [`solve_segment`] with the `f64` frame (6) of the segment's `Q_{l-1}, Q_l, U_{l-1}, U_l`
/// when the caller has built it ([`crate::algorithm1`]'s frames): the same result to the bit
/// (the frame is a function of those four quaternions); the double-double pass builds its own.
///
/// # Errors
/// As [`solve_segment`].
///
/// `alpha`: Algorithm 1's alpha (7) of the segment on that frame, with error bounds
/// ([`crate::algorithm1::Frames::alpha_of`]); taken only where both ends' `U^[2]` are those of
/// `data`, so again the same result to the bit.
pub(crate) fn solve_segment_framed(
    data: &SegmentData,
    frame: Option<&Frame<f64>>,
    alpha: Option<&[AlphaEnd; 2]>,
) -> Result<SegmentAnalysis, SegmentFailure> {
    if let Ok(e) = evaluate_f64(data, frame, alpha)
        && e.uncertain.is_none()
    {
        return Ok(convert(e, Precision::F64));
    }
    evaluate::<DoubleDouble>(data, None, None).map(|e| convert(e, Precision::DoubleDouble))
}

/// Solves one segment in the given precision only, without the certification logic: for tests
/// and for measuring what the naive evaluation would report.
#[doc(hidden)]
pub fn solve_segment_in<T: Real>(data: &SegmentData) -> Result<SegmentAnalysis, SegmentFailure> {
    evaluate::<T>(data, None, None).map(|e| convert(e, T::PRECISION))
}
