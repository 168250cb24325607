//! C^3 quartic splines through given points, closest to a reference curve: the interpolant whose
//! own derivatives [`crate::spline_estimator`] gives the construction as data.
//!
//! A quartic spline `p` on the breakpoints `t_0 < .. < t_N` with knots of multiplicity one
//! (so `p` is C^3) is `p(x) = sum_j c_j N_j(x)` in the B-spline basis of degree 4 on the knot
//! vector `(t_0 x5, t_1, .., t_{N-1}, t_N x5)`: `N + 4` coefficients. [`QuarticSpline::fit`]
//! takes the one with `p(t_i) = P_i` exactly (`N + 1` linear constraints) that minimises
//! `sum_l int_0^1 |p(t_{l-1} + h_l s) - r_l(s)|^2 ds` for a reference `r_l` on each segment (the
//! integral by 5-point Gauss–Legendre, exact for the `p` part). Interpolation at the knots alone
//! would leave three coefficients free, and on equally spaced knots the alternating sequence
//! `c_j = (-1)^j` vanishes at every knot (`N_j(t_i)` are `1, 11, 11, 1` over 24): the fit to a
//! reference inside the segments is what determines `p`, and its accuracy is the reference's.
//!
//! The equality-constrained least-squares problem is solved through its KKT system, ordered so
//! that it is banded (half-bandwidths 8), by [`crate::banded`]: linear in `N`.
//!
//! Basis functions and their derivatives follow Piegl and Tiller, *The NURBS Book* (1997),
//! algorithm A2.3.

use crate::banded::{Banded, Singular};

/// The degree.
const P: usize = 4;

/// Gauss–Legendre nodes and weights on `[0, 1]`, 5 points (exact to degree 9): the nodes
/// `(1 ± x_k) / 2` of the standard ones `x_k` on `[-1, 1]`, the weights halved.
const GAUSS: [(f64, f64); 5] = {
    const X: [f64; 2] = [0.906_179_845_938_664, 0.538_469_310_105_683];
    const W: [f64; 3] = [0.236_926_885_056_189_1, 0.478_628_670_499_366_5, 0.568_888_888_888_888_9];
    [
        ((1.0 - X[0]) / 2.0, W[0] / 2.0),
        ((1.0 - X[1]) / 2.0, W[1] / 2.0),
        (0.5, W[2] / 2.0),
        ((1.0 + X[1]) / 2.0, W[1] / 2.0),
        ((1.0 + X[0]) / 2.0, W[0] / 2.0),
    ]
};

/// The local parameters in `[0, 1]` at which [`QuarticSpline::fit_at_nodes`] reads the reference
/// on each segment (the 5-point Gauss–Legendre nodes).
pub const GAUSS_NODES: [f64; 5] = [GAUSS[0].0, GAUSS[1].0, GAUSS[2].0, GAUSS[3].0, GAUSS[4].0];

/// A C^3 quartic spline with values in `R^D`.
#[derive(Clone, Debug, PartialEq)]
pub struct QuarticSpline<const D: usize> {
    /// The breakpoints `t_0 < .. < t_N`.
    breaks: Vec<f64>,
    /// The full knot vector.
    knots: Vec<f64>,
    /// The `N + 4` B-spline coefficients.
    coef: Vec<[f64; D]>,
}

/// A condition of the KKT system besides interpolation: where its multiplier goes (the key
/// of its ordering), its entries `(coefficient, weight)` and its right-hand side.
type ConditionRow<const D: usize> = (f64, Vec<(usize, f64)>, [f64; D]);

/// Why a spline cannot be fitted.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer than two breakpoints, or points and breakpoints of different lengths.
    #[error("a spline needs at least two breakpoints with a point each")]
    TooFew,
    /// Breakpoints not strictly increasing (or not finite) at the given index.
    #[error("breakpoint {0} is not after the one before it")]
    NotIncreasing(usize),
    /// The KKT system is singular (cannot happen for increasing breakpoints; reported, not
    /// assumed).
    #[error(transparent)]
    Singular(#[from] Singular),
}

/// `[N_{s-4}, .., N_s]` at `x` in the span `s` (values only: The NURBS Book, A2.2).
fn basis_values(knots: &[f64], s: usize, x: f64) -> [f64; P + 1] {
    basis_by(knots, s, x, |n, _, _, d| n / d)
}

/// The triangle of The NURBS Book's A2.2, with `temp(N_r, j, r, d)` for its `N_r / d` (`d` the
/// knot difference `right[r + 1] + left[j - r]`): one loop for [`basis_values`] and
/// [`basis_values_on`], which divide differently.
#[inline(always)]
fn basis_by(knots: &[f64], s: usize, x: f64, temp: impl Fn(f64, usize, usize, f64) -> f64) -> [f64; P + 1] {
    let mut n = [0.0; P + 1];
    let mut left = [0.0; P + 1];
    let mut right = [0.0; P + 1];
    n[0] = 1.0;
    for j in 1..=P {
        left[j] = x - knots[s + 1 - j];
        right[j] = knots[s + j] - x;
        let mut saved = 0.0;
        for r in 0..j {
            let t = temp(n[r], j, r, right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * t;
            saved = left[j - r] * t;
        }
        n[j] = saved;
    }
    n
}

/// The reciprocals that [`basis_values`] divides by on span `s`: `inv[j][r] = 1 / (u_(s+r+1) -
/// u_(s+1-j+r))` for `j = 1..=4`, `r < j` (there the sum `right[r + 1] + left[j - r]`, the same
/// knot difference for every `x`), so that the basis at the five Gauss nodes of a segment takes
/// ten divisions instead of fifty (the values agree to rounding).
fn span_reciprocals(knots: &[f64], s: usize) -> [[f64; P]; P + 1] {
    let mut inv = [[0.0; P]; P + 1];
    for j in 1..=P {
        for r in 0..j {
            inv[j][r] = 1.0 / (knots[s + r + 1] - knots[s + 1 - j + r]);
        }
    }
    inv
}

/// [`basis_values`] with the divisions by the knot differences replaced by the products with
/// their reciprocals `inv` ([`span_reciprocals`]).
fn basis_values_on(knots: &[f64], s: usize, inv: &[[f64; P]; P + 1], x: f64) -> [f64; P + 1] {
    basis_by(knots, s, x, |n, j, r, _| n * inv[j][r])
}

/// The knots that the basis on span `s` reads, `u_(s-3) ..= u_(s+4)`, relative to its left end
/// `u_s`: the span's own coordinates, in which its basis at a local parameter depends on the
/// knot differences alone (index `P - 1` is the span's left end, `0`, and `P` its right end).
fn local_knots(knots: &[f64], s: usize) -> [f64; 2 * P] {
    core::array::from_fn(|j| knots[s + 1 - P + j] - knots[s])
}

/// One span's basis at the five Gauss nodes in its own coordinates ([`local_knots`]), the
/// weighted values `w_k b_a` and the span's block of the Gram matrix,
/// `G_ac = sum_k w_k N_a(x_k) N_c(x_k)` (summed over the nodes in their order): the same for every
/// span with the same knot differences.
struct SpanNodes {
    /// The span's [`local_knots`].
    knots: [f64; 2 * P],
    /// `wb[k][a] = w_k N_a(x_k)`.
    wb: [[f64; P + 1]; 5],
    /// `gram[a][c]`.
    gram: [[f64; P + 1]; P + 1],
}

impl SpanNodes {
    fn new(knots: [f64; 2 * P]) -> Self {
        let s = P - 1;
        let h = knots[P];
        let inv = span_reciprocals(&knots, s);
        let b: [[f64; P + 1]; 5] = GAUSS.map(|(g, _)| basis_values_on(&knots, s, &inv, h * g));
        let wb: [[f64; P + 1]; 5] = core::array::from_fn(|k| b[k].map(|v| GAUSS[k].1 * v));
        let gram = core::array::from_fn(|a| {
            core::array::from_fn(|c| {
                let mut e = 0.0;
                for k in 0..5 {
                    e += wb[k][a] * b[k][c];
                }
                e
            })
        });
        SpanNodes { knots, wb, gram }
    }
}

/// `[N_{s-4}, .., N_s]` and their first three derivatives at `x` in the span `s`
/// (`knots[s] <= x <= knots[s + 1]`): `ders[k][j]` is the `k`-th derivative of `N_{s-4+j}`.
fn basis(knots: &[f64], s: usize, x: f64) -> [[f64; P + 1]; 4] {
    // The NURBS Book, A2.3, with p = 4 and n = 3.
    let mut ndu = [[0.0; P + 1]; P + 1];
    let mut left = [0.0; P + 1];
    let mut right = [0.0; P + 1];
    ndu[0][0] = 1.0;
    for j in 1..=P {
        left[j] = x - knots[s + 1 - j];
        right[j] = knots[s + j] - x;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    let mut ders = [[0.0; P + 1]; 4];
    for j in 0..=P {
        ders[0][j] = ndu[j][P];
    }
    for r in 0..=P as isize {
        let mut a = [[0.0; P + 1]; 2];
        let (mut s1, mut s2) = (0usize, 1usize);
        a[0][0] = 1.0;
        for k in 1..=3isize {
            let mut d = 0.0;
            let rk = r - k;
            let pk = P as isize - k;
            if r >= k {
                a[s2][0] = a[s1][0] / ndu[(pk + 1) as usize][rk as usize];
                d = a[s2][0] * ndu[rk as usize][pk as usize];
            }
            let j1 = if rk >= -1 { 1 } else { -rk };
            let j2 = if r - 1 <= pk { k - 1 } else { P as isize - r };
            for j in j1..=j2 {
                let (ju, rkj) = (j as usize, (rk + j) as usize);
                a[s2][ju] = (a[s1][ju] - a[s1][ju - 1]) / ndu[(pk + 1) as usize][rkj];
                d += a[s2][ju] * ndu[rkj][pk as usize];
            }
            if r <= pk {
                a[s2][k as usize] = -a[s1][(k - 1) as usize] / ndu[(pk + 1) as usize][r as usize];
                d += a[s2][k as usize] * ndu[r as usize][pk as usize];
            }
            ders[k as usize][r as usize] = d;
            core::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut f = P as f64;
    for (k, row) in ders.iter_mut().enumerate().skip(1) {
        for v in row.iter_mut() {
            *v *= f;
        }
        f *= (P - k) as f64;
    }
    ders
}

impl<const D: usize> QuarticSpline<D> {
    /// The spline through `points[i]` at `breaks[i]` closest to `reference(l, s)` (segment `l`,
    /// 1-based, at the local parameter `s` in `[0, 1]`) in the sense of the module
    /// documentation.
    ///
    /// # Errors
    /// [`FitError`] for fewer than two points or breakpoints that do not increase.
    pub fn fit(
        breaks: &[f64],
        points: &[[f64; D]],
        reference: impl Fn(usize, f64) -> [f64; D] + Sync,
    ) -> Result<Self, FitError> {
        Self::fit_at_nodes(breaks, points, |l| GAUSS.map(|(g, _)| reference(l, g)))
    }

    /// [`QuarticSpline::fit`] with the reference given at the nodes only: `reference(l)[k]` at
    /// the local parameter [`GAUSS_NODES`]`[k]` of segment `l` (1-based), the only points where
    /// the fit reads it (a caller can then share work between the five, e.g. one set of
    /// interpolation weights).
    ///
    /// # Errors
    /// As [`QuarticSpline::fit`].
    pub fn fit_at_nodes(
        breaks: &[f64],
        points: &[[f64; D]],
        reference: impl Fn(usize) -> [[f64; D]; 5] + Sync,
    ) -> Result<Self, FitError> {
        Self::fit_clamped(breaks, points, reference, [0, 0])
    }

    /// [`QuarticSpline::fit_at_nodes`] that also comes to rest at its ends: `clamp[j]` of the
    /// derivatives vanish at end `j` (0, 1 or 2: none, `p' = 0`, `p' = p'' = 0`; the third
    /// always stays free). On the clamped knot vector `p'(t_0) = 4 (c_1 - c_0) / (t_1 - t_0)` and
    /// `p''(t_0)` is a combination of `c_2 - c_1` and `c_1 - c_0`, so the conditions are `c_0 =
    /// c_1 (= c_2)` (and `c_{m-1} = c_{m-2} (= c_{m-3})` at the end): one row of the KKT system
    /// each, with its multiplier. Interpolation leaves three coefficients free, so the clamps
    /// may ask for at most three conditions in all, and leave the reference something to fit
    /// only when they ask for two or fewer.
    ///
    /// # Errors
    /// As [`QuarticSpline::fit`]; [`FitError::TooFew`] when the clamps ask for more than two
    /// conditions at an end, or more than three in all.
    pub fn fit_clamped(
        breaks: &[f64],
        points: &[[f64; D]],
        reference: impl Fn(usize) -> [[f64; D]; 5] + Sync,
        clamp: [usize; 2],
    ) -> Result<Self, FitError> {
        if points.len() != breaks.len() {
            return Err(FitError::TooFew);
        }
        Self::fit_through(breaks, |i| Some(points[i]), reference, clamp)
    }

    /// [`QuarticSpline::fit_clamped`] through a point at some of the breakpoints only:
    /// `point(i)` is `Some` where `p(t_i)` is given, `None` where the breakpoint is a knot and
    /// nothing more (its value left to the reference). The first and last breakpoints must have
    /// a point.
    ///
    /// # Errors
    /// As [`QuarticSpline::fit_clamped`]; [`FitError::TooFew`] also when an end has no point.
    pub fn fit_through(
        breaks: &[f64],
        point: impl Fn(usize) -> Option<[f64; D]>,
        reference: impl Fn(usize) -> [[f64; D]; 5] + Sync,
        clamp: [usize; 2],
    ) -> Result<Self, FitError> {
        if clamp[0] + clamp[1] > 3 {
            return Err(FitError::TooFew);
        }
        Self::fit_with_jets(breaks, point, reference, clamp, [None, None])
    }

    /// [`QuarticSpline::fit_through`] that may also be **clamped to a jet** at an end:
    /// `jets[j] = Some([D_1, D_2, D_3])` asks for `p^(k) = D_k`, `k = 1, 2, 3`, at end `j`
    /// (rows `sum_a N^(k)_a(t) c_a = D_k` of the KKT system, each with its multiplier; at the
    /// first breakpoint only `c_0 .. c_k` enter). An end takes a jet or a `clamp`, not both, and
    /// all the conditions together may not exceed the coefficients the points leave free (`N + 4`
    /// less the number of points: with a knot inside every interval, `N / 2 + 3`).
    ///
    /// # Errors
    /// As [`QuarticSpline::fit_through`]; [`FitError::TooFew`] also when the conditions are too
    /// many.
    pub fn fit_with_jets(
        breaks: &[f64],
        point: impl Fn(usize) -> Option<[f64; D]>,
        reference: impl Fn(usize) -> [[f64; D]; 5] + Sync,
        clamp: [usize; 2],
        jets: [Option<[[f64; D]; 3]>; 2],
    ) -> Result<Self, FitError> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked on the line above).
            return unsafe { Self::fit_with_jets_avx2(breaks, point, reference, clamp, jets) };
        }
        Self::fit_with_jets_portable(breaks, point, reference, clamp, jets)
    }

    /// [`QuarticSpline::fit_with_jets`] compiled for AVX2: the assembly of the system in four
    /// lanes where the portable build has two (no fused multiply-add: the same results, bit for
    /// bit).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn fit_with_jets_avx2(
        breaks: &[f64],
        point: impl Fn(usize) -> Option<[f64; D]>,
        reference: impl Fn(usize) -> [[f64; D]; 5] + Sync,
        clamp: [usize; 2],
        jets: [Option<[[f64; D]; 3]>; 2],
    ) -> Result<Self, FitError> {
        Self::fit_with_jets_portable(breaks, point, reference, clamp, jets)
    }

    /// [`QuarticSpline::fit_with_jets`] for any CPU (inlined into the AVX2 build).
    #[inline(always)]
    fn fit_with_jets_portable(
        breaks: &[f64],
        point: impl Fn(usize) -> Option<[f64; D]>,
        reference: impl Fn(usize) -> [[f64; D]; 5] + Sync,
        clamp: [usize; 2],
        jets: [Option<[[f64; D]; 3]>; 2],
    ) -> Result<Self, FitError> {
        let n1 = breaks.len();
        if n1 < 2 || clamp[0] > 2 || clamp[1] > 2 || (0..2).any(|j| jets[j].is_some() && clamp[j] > 0) {
            return Err(FitError::TooFew);
        }
        let given: Vec<(usize, [f64; D])> = (0..n1).filter_map(|i| point(i).map(|p| (i, p))).collect();
        if given.first().map(|g| g.0) != Some(0) || given.last().map(|g| g.0) != Some(n1 - 1) {
            return Err(FitError::TooFew);
        }
        let n_given = given.len();
        let conditions = clamp[0] + clamp[1] + 3 * jets.iter().filter(|j| j.is_some()).count();
        if conditions + n_given > n1 + 3 {
            return Err(FitError::TooFew);
        }
        for i in 1..n1 {
            if !(breaks[i] > breaks[i - 1]) || !breaks[i].is_finite() {
                return Err(FitError::NotIncreasing(i));
            }
        }
        let n = n1 - 1;
        let mut knots = Vec::with_capacity(n + 9);
        knots.extend([breaks[0]; P]);
        knots.extend_from_slice(breaks);
        knots.extend([breaks[n]; P]);
        let m = n + 4;
        // Unknowns: the coefficients c_j and the multipliers y_i of p(t_i) = P_i, ordered by
        // where they act (c_j at j, y_i at the middle of the coefficients its knot touches).
        let mut keys: Vec<(f64, usize)> = (0..m).map(|j| (j as f64, j)).collect();
        let touch = |i: usize| -> (usize, [f64; P + 1]) {
            // Segment i + 1's span for i < n, segment n's for the last knot; in the span's own
            // coordinates, as the Gram blocks below.
            let s = if i < n { i + P } else { n + P - 1 };
            let u = local_knots(&knots, s);
            (s - P, basis_values(&u, P - 1, if i < n { 0.0 } else { u[P] }))
        };
        for (k, &(i, _)) in given.iter().enumerate() {
            let (first, _) = touch(i);
            keys.push((
                first as f64
                    + if i == 0 {
                        0.5
                    } else if i == n {
                        3.5
                    } else {
                        1.5
                    },
                m + k,
            ));
        }
        // The clamps: rows `c_{j+1} - c_j = 0` for j = 0 (, 1) at the start and m - 2 (, m - 3)
        // at the end; the jets: rows `sum_a N^(k)_a c_a = D_k` on the end span's coefficients.
        // Each row: its key (where its multiplier goes), its entries and its right-hand side.
        let mut rows: Vec<ConditionRow<D>> = Vec::new();
        for j in (0..clamp[0]).chain((0..clamp[1]).map(|k| m - 2 - k)) {
            rows.push((j as f64 + 0.6, vec![(j, -1.0), (j + 1, 1.0)], [0.0; D]));
        }
        for (end, jet) in jets.iter().enumerate() {
            let Some(jet) = jet else { continue };
            let (s, x) = if end == 0 { (P, breaks[0]) } else { (n + P - 1, breaks[n]) };
            let b = basis(&knots, s, x);
            for k in 1..=3 {
                let entries: Vec<(usize, f64)> =
                    (0..=P).filter(|&a| b[k][a] != 0.0).map(|a| (s - P + a, b[k][a])).collect();
                let key = if end == 0 { (k - 1) as f64 + 0.6 } else { (m - 1 - k) as f64 + 0.6 };
                rows.push((key, entries, jet[k - 1]));
            }
        }
        for (k, row) in rows.iter().enumerate() {
            keys.push((row.0, m + n_given + k));
        }
        let total = m + n_given + rows.len();
        keys.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut pos = vec![0usize; total];
        for (p, &(_, v)) in keys.iter().enumerate() {
            pos[v] = p;
        }
        // The band: G couples the coefficients of one span, A knot i with the ones it touches.
        let (mut kl, mut ku) = (0usize, 0usize);
        let mut widen = |r: usize, c: usize| {
            kl = kl.max(r.saturating_sub(c));
            ku = ku.max(c.saturating_sub(r));
        };
        for s in P..P + n {
            for a in s - P..=s {
                for c in s - P..=s {
                    widen(pos[a], pos[c]);
                }
            }
        }
        let knot_basis: Vec<(usize, [f64; P + 1])> = given.iter().map(|&(i, _)| touch(i)).collect();
        for (i, (first, b)) in knot_basis.iter().enumerate() {
            for (a, &v) in b.iter().enumerate() {
                if v != 0.0 {
                    widen(pos[m + i], pos[first + a]);
                    widen(pos[first + a], pos[m + i]);
                }
            }
        }
        for (k, row) in rows.iter().enumerate() {
            for &(c, _) in &row.1 {
                widen(pos[m + n_given + k], pos[c]);
                widen(pos[c], pos[m + n_given + k]);
            }
        }
        let mut kkt = Banded::zeros(total, kl, ku);
        // Written before it is read (see `Banded::zeros`).
        let mut rhs = Vec::with_capacity(total);
        rhs.resize(total, [0.0; D]);
        // The reference at the Gauss points (the costly part: a polynomial and an exponential
        // per point): on all cores for long runs when there are several, otherwise read segment
        // by segment as the system is assembled (no buffer of the whole run).
        let refs: Vec<[[f64; D]; 5]> = if crate::spline::parallel(n) {
            use rayon::prelude::*;
            (1..=n).into_par_iter().map(&reference).collect()
        } else {
            Vec::new()
        };
        // The span's basis at the nodes and its Gram block, kept while the spans' knot
        // differences repeat (equally spaced keyframes: every span but the four at each end).
        let mut nodes: Option<SpanNodes> = None;
        for l in 1..=n {
            let s = l + P - 1;
            let r_l = if refs.is_empty() { reference(l) } else { refs[l - 1] };
            // The span's five unknowns, their rows' offsets in the band storage.
            let at: [usize; P + 1] = core::array::from_fn(|a| pos[s - P + a]);
            let offsets = at.map(|r| kkt.row_offset(r));
            let values = kkt.values_mut();
            let u = local_knots(&knots, s);
            let span = match nodes {
                Some(ref n) if n.knots == u => n,
                _ => nodes.insert(SpanNodes::new(u)),
            };
            for a in 0..=P {
                let row = offsets[a];
                for c in 0..=P {
                    debug_assert!(at[c] + kl >= at[a] && at[c] <= at[a] + ku);
                    values[row + at[c]] += span.gram[a][c];
                }
                let wb = &span.wb;
                let mut rr = rhs[at[a]];
                for d in 0..D {
                    for k in 0..5 {
                        rr[d] += wb[k][a] * r_l[k][d];
                    }
                }
                rhs[at[a]] = rr;
            }
        }
        for (i, (first, b)) in knot_basis.iter().enumerate() {
            let y = pos[m + i];
            for (a, &v) in b.iter().enumerate() {
                if v != 0.0 {
                    let c = pos[first + a];
                    debug_assert!(c + kl >= y && c <= y + ku && y + kl >= c && y <= c + ku);
                    let (ry, rc) = (kkt.row_offset(y), kkt.row_offset(c));
                    let values = kkt.values_mut();
                    values[ry + c] += v;
                    values[rc + y] += v;
                }
            }
            rhs[y] = given[i].1;
        }
        for (k, (_, entries, d)) in rows.iter().enumerate() {
            let row = pos[m + n_given + k];
            for &(c, v) in entries {
                kkt.add(row, pos[c], v);
                kkt.add(pos[c], row, v);
            }
            rhs[row] = *d;
        }
        kkt.factor()?;
        let mut x = rhs;
        // No refinement step: the interpolation p(t_i) = P_i, which the construction needs to
        // rounding (it takes Q_i from the keyframes and the rest of the data from p), holds to
        // 1e-13 without it on 400 even breakpoints (the test below), and one step changed none
        // of the benchmark errors while it cost a sixth of the fit.
        kkt.solve(&mut x);
        let coef = (0..m).map(|j| x[pos[j]]).collect();
        Ok(QuarticSpline { breaks: breaks.to_vec(), knots, coef })
    }

    /// `(t_{l-1}, t_l)`: segment `l`'s breakpoints (1-based).
    pub fn segment_span(&self, l: usize) -> (f64, f64) {
        (self.breaks[l - 1], self.breaks[l])
    }

    /// The number of segments `N`.
    pub fn segments(&self) -> usize {
        self.breaks.len() - 1
    }

    /// `[p, p', p'', p''']` at `x` on segment `l` (1-based; `x` may lie a little outside it).
    pub fn jet_on(&self, l: usize, x: f64) -> [[f64; D]; 4] {
        let s = l + P - 1;
        let b = basis(&self.knots, s, x);
        core::array::from_fn(|k| {
            let mut v = [0.0; D];
            for (a, &w) in b[k].iter().enumerate() {
                for (d, vd) in v.iter_mut().enumerate() {
                    *vd += w * self.coef[s - P + a][d];
                }
            }
            v
        })
    }

    /// `p(x)` on segment `l` (1-based; `x` may lie a little outside it): [`QuarticSpline::jet_on`]'s
    /// value bit for bit (The NURBS Book's A2.2 performs the same operations as the value part
    /// of A2.3, and the sum runs in the same order), at a quarter of its cost.
    pub fn value_on(&self, l: usize, x: f64) -> [f64; D] {
        let s = l + P - 1;
        let b = basis_values(&self.knots, s, x);
        let mut v = [0.0; D];
        for (a, &w) in b.iter().enumerate() {
            for (d, vd) in v.iter_mut().enumerate() {
                *vd += w * self.coef[s - P + a][d];
            }
        }
        v
    }

    /// The five B-spline coefficients `c_(l-1) ..= c_(l+3)` that segment `l` (1-based) depends
    /// on: the segment is a convex combination of them (the basis functions are non-negative
    /// and sum to one on the span), so it lies in their convex hull.
    pub fn span_coefficients(&self, l: usize) -> &[[f64; D]] {
        &self.coef[l - 1..l + P]
    }

    /// `[p, p', p'', p''']` at breakpoint `i` (the spline is C^3 there).
    pub fn jet_at_break(&self, i: usize) -> [[f64; D]; 4] {
        let l = (i + 1).min(self.segments());
        self.jet_on(l, self.breaks[i])
    }

    /// `[p', p'', p''']` at breakpoint `i`, as [`QuarticSpline::jet_at_break`] gives them (from
    /// segment `i + 1`, the last breakpoint from segment `N`), by the derivatives' own B-spline
    /// coefficients (de Boor; The NURBS Book, eq. (3.8)): on the knot vector `u`,
    /// `c^(k)_j = (5 - k) (c^(k-1)_j - c^(k-1)_(j-1)) / (u_(j+5-k) - u_j)`, and at the left end
    /// `u_s` of span `s` only `N_(s-d..s-1, d)` of degree `d` are non-zero:
    /// `N_(s-1, 1) = 1`; `N_(s-2, 2) = (u_(s+1) - u_s) / (u_(s+1) - u_(s-1))`,
    /// `N_(s-1, 2) = (u_s - u_(s-1)) / (u_(s+1) - u_(s-1))`; and degree 3 from these by the
    /// Cox–de Boor recursion. A tenth of the cost of the general jet; the same polynomial, to
    /// rounding (the test below: within `1e-12` relative of it).
    pub fn derivatives_at_break(&self, i: usize) -> [[f64; D]; 3] {
        let n = self.segments();
        if i >= n {
            let j = self.jet_at_break(i);
            return [j[1], j[2], j[3]];
        }
        let u = &self.knots;
        let s = i + P;
        let c = |j: usize| self.coef[j];
        // c^(1)_j for j = s-3 ..= s-1, c^(2)_j for j = s-2 ..= s-1, c^(3)_(s-1).
        let diff = |a: [f64; D], b: [f64; D], f: f64| -> [f64; D] { core::array::from_fn(|d| (a[d] - b[d]) * f) };
        let c1: [[f64; D]; 3] = core::array::from_fn(|k| {
            let j = s - 3 + k;
            diff(c(j), c(j - 1), 4.0 / (u[j + 4] - u[j]))
        });
        let c2: [[f64; D]; 2] = core::array::from_fn(|k| {
            let j = s - 2 + k;
            diff(c1[k + 1], c1[k], 3.0 / (u[j + 3] - u[j]))
        });
        let c3 = diff(c2[1], c2[0], 2.0 / (u[s + 1] - u[s - 1]));
        let x = u[s];
        let d2 = u[s + 1] - u[s - 1];
        let n2 = [(u[s + 1] - x) / d2, (x - u[s - 1]) / d2];
        let n3 = [
            (u[s + 1] - x) / (u[s + 1] - u[s - 2]) * n2[0],
            (x - u[s - 2]) / (u[s + 1] - u[s - 2]) * n2[0] + (u[s + 2] - x) / (u[s + 2] - u[s - 1]) * n2[1],
            (x - u[s - 1]) / (u[s + 2] - u[s - 1]) * n2[1],
        ];
        let first = core::array::from_fn(|d| c1[0][d] * n3[0] + c1[1][d] * n3[1] + c1[2][d] * n3[2]);
        let second = core::array::from_fn(|d| c2[0][d] * n2[0] + c2[1][d] * n2[1]);
        [first, second, c3]
    }

    /// `p(x)` for `x` in `[t_0, t_N]`.
    pub fn value(&self, x: f64) -> [f64; D] {
        let l = self.breaks.partition_point(|&b| b <= x).clamp(1, self.segments());
        self.jet_on(l, x)[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(c: &[f64], x: f64, k: usize) -> f64 {
        (k..c.len()).map(|i| c[i] * (0..k).map(|m| (i - m) as f64).product::<f64>() * x.powi((i - k) as i32)).sum()
    }

    #[test]
    fn basis_is_a_partition_of_unity_with_matching_derivatives() {
        let breaks = [0.0, 0.5, 1.7, 2.0, 3.1];
        let spline = QuarticSpline::<1>::fit(&breaks, &[[0.0]; 5], |_, _| [0.0]).unwrap();
        for (l, x) in [(1, 0.2), (2, 1.0), (3, 1.95), (4, 3.1)] {
            let s = l + P - 1;
            let b = basis(&spline.knots, s, x);
            assert!((b[0].iter().sum::<f64>() - 1.0).abs() < 1e-15);
            let v = basis_values(&spline.knots, s, x);
            assert!(v.iter().zip(&b[0]).all(|(a, c)| (a - c).abs() < 1e-15));
            let e = 1e-5;
            let (bp, bm) = (basis(&spline.knots, s, x + e), basis(&spline.knots, s, x - e));
            for k in 1..4 {
                for j in 0..=P {
                    let fd = (bp[k - 1][j] - bm[k - 1][j]) / (2.0 * e);
                    assert!((b[k][j] - fd).abs() < 1e-5 * (1.0 + fd.abs()), "l {l} k {k} j {j}: {} vs {fd}", b[k][j]);
                }
            }
        }
    }

    /// A quartic polynomial as the reference and the points is reproduced exactly, with its
    /// derivatives, on uneven breakpoints.
    #[test]
    fn reproduces_a_quartic() {
        let c = [0.3, -1.0, 0.5, 2.0, -0.7];
        let breaks = [0.0, 0.3, 1.1, 1.4, 2.6, 3.0, 3.2];
        let pts: Vec<[f64; 1]> = breaks.iter().map(|&x| [poly(&c, x, 0)]).collect();
        let spline = QuarticSpline::fit(&breaks, &pts, |l, s| {
            let x = breaks[l - 1] + (breaks[l] - breaks[l - 1]) * s;
            [poly(&c, x, 0)]
        })
        .unwrap();
        for (i, &x) in breaks.iter().enumerate() {
            let j = spline.jet_at_break(i);
            for (k, v) in j.iter().enumerate() {
                let want = poly(&c, x, k);
                assert!((v[0] - want).abs() < 1e-10 * (1.0 + want.abs()), "break {i} order {k}: {} vs {want}", v[0]);
            }
        }
    }

    /// The derivatives at the breakpoints by the derivatives' coefficients are the general
    /// jet's, on uneven and on clamped breakpoints.
    /// Uneven breakpoints, and the fits through a smooth function there with each clamping.
    const UNEVEN: [f64; 9] = [0.0, 0.3, 1.1, 1.4, 2.6, 3.0, 3.2, 3.25, 4.0];

    /// The fits of the tests below: `(clamp, spline)` for each clamping, through a smooth
    /// function at [`UNEVEN`], closest to it in between.
    fn uneven_fits() -> Vec<([usize; 2], QuarticSpline<3>)> {
        let breaks = UNEVEN;
        let f = |x: f64| [x.sin() + 0.1 * x * x, (1.7 * x).cos(), x.exp() * 0.01];
        let pts: Vec<[f64; 3]> = breaks.iter().map(|&x| f(x)).collect();
        let on = |l: usize, g: f64| breaks[l - 1] + (breaks[l] - breaks[l - 1]) * g;
        [[0, 0], [2, 0], [1, 1], [0, 2]]
            .map(|clamp| {
                (clamp, QuarticSpline::fit_clamped(&breaks, &pts, |l| GAUSS_NODES.map(|g| f(on(l, g))), clamp).unwrap())
            })
            .into()
    }

    #[test]
    fn derivatives_at_breaks_are_the_jets() {
        let breaks = UNEVEN;
        for (clamp, s) in uneven_fits() {
            for i in 0..breaks.len() {
                let (fast, jet) = (s.derivatives_at_break(i), s.jet_at_break(i));
                for k in 0..3 {
                    for d in 0..3 {
                        let (a, b) = (fast[k][d], jet[k + 1][d]);
                        assert!(
                            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                            "{clamp:?} break {i} order {}: {a} vs {b}",
                            k + 1
                        );
                    }
                }
            }
        }
    }

    /// `value_on` is the value of `jet_on` bit for bit, and each segment lies in the convex hull
    /// of its `span_coefficients` (checked by a separating direction: the smallest component of
    /// the coefficients bounds the segment's from below), on uneven and clamped breakpoints.
    #[test]
    fn values_are_the_jets_and_segments_lie_in_the_hull_of_their_coefficients() {
        let breaks = UNEVEN;
        let on = |l: usize, g: f64| breaks[l - 1] + (breaks[l] - breaks[l - 1]) * g;
        for (clamp, s) in uneven_fits() {
            for l in 1..breaks.len() {
                let c = s.span_coefficients(l);
                assert_eq!(c.len(), 5);
                for i in 0..=32 {
                    let x = on(l, i as f64 / 32.0);
                    let (v, j) = (s.value_on(l, x), s.jet_on(l, x)[0]);
                    assert_eq!(v.map(f64::to_bits), j.map(f64::to_bits), "{clamp:?} segment {l} at {x}");
                    for d in 0..3 {
                        let lo = c.iter().map(|c| c[d]).fold(f64::INFINITY, f64::min);
                        let hi = c.iter().map(|c| c[d]).fold(f64::NEG_INFINITY, f64::max);
                        assert!(
                            v[d] >= lo - 1e-14 && v[d] <= hi + 1e-14,
                            "{clamp:?} segment {l}: {} not in [{lo}, {hi}]",
                            v[d]
                        );
                    }
                }
            }
        }
    }

    /// Interpolation is exact and the fit is C^3 at the breakpoints, on many equally spaced
    /// breakpoints (where interpolation alone is ill-posed).
    #[test]
    fn interpolates_and_is_c3_on_many_even_breakpoints() {
        let n = 400;
        let breaks: Vec<f64> = (0..=n).map(|i| i as f64 * 0.05).collect();
        let f = |x: f64| [x.sin(), (0.3 * x).cos()];
        let pts: Vec<[f64; 2]> = breaks.iter().map(|&x| f(x)).collect();
        let spline = QuarticSpline::fit(&breaks, &pts, |l, s| f(breaks[l - 1] + 0.05 * s)).unwrap();
        for i in 1..n {
            let (a, b) = (spline.jet_on(i, breaks[i]), spline.jet_on(i + 1, breaks[i]));
            assert!((a[0][0] - pts[i][0]).abs() < 1e-13 && (a[0][1] - pts[i][1]).abs() < 1e-13);
            for k in 0..4 {
                for d in 0..2 {
                    assert!((a[k][d] - b[k][d]).abs() < 1e-8 * 20f64.powi(k as i32), "break {i} order {k}");
                }
            }
        }
        // Close to the function between the breakpoints (quartic accuracy, h = 0.05).
        for i in 0..4 * n {
            let x = i as f64 * 0.0125 + 0.003;
            let (v, w) = (spline.value(x), f(x));
            assert!((v[0] - w[0]).abs() < 1e-9 && (v[1] - w[1]).abs() < 1e-9, "x {x}");
        }
    }

    /// Clamped ends: `p' = p'' = 0` there to rounding, the points interpolated, C^3 inside, the
    /// jerk free (not zero); a quartic that starts at rest, `(x - t_0)^3 (a + b x)`, is
    /// reproduced; both ends clamped need three segments.
    #[test]
    fn clamped_ends_come_to_rest_with_a_jerk() {
        let breaks = [0.0, 0.4, 1.1, 1.5, 2.3, 3.0];
        let f = |x: f64| x.powi(3) * (0.8 - 0.3 * x);
        let pts: Vec<[f64; 1]> = breaks.iter().map(|&x| [f(x)]).collect();
        let on = |l: usize, g: f64| breaks[l - 1] + (breaks[l] - breaks[l - 1]) * g;
        let s = QuarticSpline::<1>::fit_clamped(&breaks, &pts, |l| GAUSS_NODES.map(|g| [f(on(l, g))]), [2, 0]).unwrap();
        let j0 = s.jet_at_break(0);
        assert!(j0[1][0].abs() < 1e-13 && j0[2][0].abs() < 1e-12, "{j0:?}");
        assert!((j0[3][0] - 6.0 * 0.8).abs() < 1e-9, "jerk {}", j0[3][0]);
        for (i, &x) in breaks.iter().enumerate() {
            assert!((s.value(x)[0] - f(x)).abs() < 1e-12, "{i}");
        }
        // Both ends at rest (`p' = 0`; with `p'' = 0` too at one of them), a reference that is
        // not: the clamps hold anyway, and the fit is C^3 inside.
        let pts: Vec<[f64; 2]> = breaks.iter().map(|&x| [x.sin(), x.cos()]).collect();
        let r = |l: usize| GAUSS_NODES.map(|g| [on(l, g).sin(), on(l, g).cos()]);
        for clamp in [[1, 1], [2, 1], [1, 2]] {
            let both = QuarticSpline::<2>::fit_clamped(&breaks, &pts, r, clamp).unwrap();
            for (j, i) in [0, breaks.len() - 1].into_iter().enumerate() {
                let jet = both.jet_at_break(i);
                for d in 0..2 {
                    assert!(jet[1][d].abs() < 1e-12, "{clamp:?} break {i}: {jet:?}");
                    if clamp[j] == 2 {
                        assert!(jet[2][d].abs() < 1e-11, "{clamp:?} break {i}: {jet:?}");
                    }
                }
            }
            for l in 1..breaks.len() - 1 {
                let (a, b) = (both.jet_on(l, breaks[l]), both.jet_on(l + 1, breaks[l]));
                for k in 0..4 {
                    assert!((a[k][0] - b[k][0]).abs() < 1e-9 * (1.0 + a[k][0].abs()), "C^3 at {l}, order {k}");
                }
            }
        }
        for clamp in [[2, 2], [3, 0]] {
            assert_eq!(QuarticSpline::<2>::fit_clamped(&breaks, &pts, r, clamp), Err(FitError::TooFew), "{clamp:?}");
        }
    }

    /// Clamped to jets at both ends, with a knot inside every interval (points at the
    /// keyframes only): the jets hold, the points are interpolated, and a reference that
    /// disagrees with the jets does not move them; too many conditions are refused.
    #[test]
    fn clamped_to_jets_at_both_ends() {
        let keys = [0.0, 0.4, 1.1, 1.5];
        let breaks: Vec<f64> =
            (0..=6).map(|f| if f % 2 == 0 { keys[f / 2] } else { 0.5 * (keys[f / 2] + keys[f / 2 + 1]) }).collect();
        let on = |l: usize, g: f64| breaks[l - 1] + (breaks[l] - breaks[l - 1]) * g;
        let point = |f: usize| f.is_multiple_of(2).then(|| [breaks[f].sin(), breaks[f].cos()]);
        let r = |l: usize| GAUSS_NODES.map(|g| [on(l, g).sin(), on(l, g).cos()]);
        let jets = [Some([[1.0, -2.0], [0.5, 3.0], [-4.0, 1.0]]), Some([[0.0, 1.0], [2.0, 0.0], [0.0, -6.0]])];
        let s = QuarticSpline::<2>::fit_with_jets(&breaks, point, r, [0, 0], jets).unwrap();
        for (j, i) in [0, breaks.len() - 1].into_iter().enumerate() {
            let jet = s.jet_at_break(i);
            let want = jets[j].unwrap();
            for k in 0..3 {
                for d in 0..2 {
                    assert!(
                        (jet[k + 1][d] - want[k][d]).abs() < 1e-9 * (1.0 + want[k][d].abs()),
                        "end {j} order {k}: {jet:?}"
                    );
                }
            }
        }
        for f in (0..breaks.len()).step_by(2) {
            let v = s.value(breaks[f]);
            assert!((v[0] - breaks[f].sin()).abs() < 1e-12 && (v[1] - breaks[f].cos()).abs() < 1e-12, "{f}");
        }
        // Three intervals without inner knots leave 3 coefficients: two jets (6) are too many.
        let pts: Vec<[f64; 2]> = keys.iter().map(|&x| [x.sin(), x.cos()]).collect();
        let r3 = |l: usize| {
            GAUSS_NODES.map(|g| {
                let x = keys[l - 1] + (keys[l] - keys[l - 1]) * g;
                [x.sin(), x.cos()]
            })
        };
        assert_eq!(QuarticSpline::<2>::fit_with_jets(&keys, |i| Some(pts[i]), r3, [0, 0], jets), Err(FitError::TooFew));
    }

    /// Through points at some breakpoints only (knots at the others): a quartic as the points
    /// and the reference is reproduced; the given points are interpolated and the fit is C^3 at
    /// every breakpoint, the free ones included; an end without a point is refused.
    #[test]
    fn fits_through_some_breakpoints_only() {
        let c = [0.3, -1.0, 0.5, 2.0, -0.7];
        let breaks = [0.0, 0.15, 0.3, 0.7, 1.1, 1.4, 2.0, 2.6, 3.0];
        let given = |i: usize| [0, 2, 3, 4, 6, 8].contains(&i);
        let on = |l: usize, g: f64| breaks[l - 1] + (breaks[l] - breaks[l - 1]) * g;
        let s = QuarticSpline::<1>::fit_through(
            &breaks,
            |i| given(i).then(|| [poly(&c, breaks[i], 0)]),
            |l| GAUSS_NODES.map(|g| [poly(&c, on(l, g), 0)]),
            [0, 0],
        )
        .unwrap();
        for (i, &x) in breaks.iter().enumerate() {
            for (k, v) in s.jet_at_break(i).iter().enumerate() {
                let want = poly(&c, x, k);
                assert!((v[0] - want).abs() < 1e-10 * (1.0 + want.abs()), "break {i} order {k}: {} vs {want}", v[0]);
            }
        }
        // Points that no quartic takes, a reference that is not a spline: interpolated where
        // given, C^3 everywhere.
        let f = |x: f64| (3.0 * x).sin() + 0.3 * x;
        let pts: Vec<f64> =
            breaks.iter().map(|&x| f(x) + if (x * 10.0) as i32 % 2 == 0 { 1e-2 } else { -1e-2 }).collect();
        let s = QuarticSpline::<1>::fit_through(
            &breaks,
            |i| given(i).then(|| [pts[i]]),
            |l| GAUSS_NODES.map(|g| [f(on(l, g))]),
            [0, 0],
        )
        .unwrap();
        for (i, &x) in breaks.iter().enumerate() {
            if given(i) {
                assert!((s.value(x)[0] - pts[i]).abs() < 1e-13, "break {i}");
            }
            if i > 0 && i + 1 < breaks.len() {
                let (a, b) = (s.jet_on(i, x), s.jet_on(i + 1, x));
                for k in 0..4 {
                    assert!((a[k][0] - b[k][0]).abs() < 1e-8 * (1.0 + a[k][0].abs()), "C^3 at {i}, order {k}");
                }
            }
        }
        let r = |l: usize| GAUSS_NODES.map(|g| [f(on(l, g))]);
        let no_end = QuarticSpline::<1>::fit_through(&breaks, |i| (i > 0).then_some([0.0]), r, [0, 0]);
        assert_eq!(no_end, Err(FitError::TooFew));
    }

    #[test]
    fn rejects_bad_breakpoints() {
        assert_eq!(QuarticSpline::<1>::fit(&[0.0], &[[0.0]], |_, _| [0.0]), Err(FitError::TooFew));
        assert_eq!(
            QuarticSpline::<1>::fit(&[0.0, 1.0, 1.0], &[[0.0]; 3], |_, _| [0.0]),
            Err(FitError::NotIncreasing(2))
        );
    }
}
