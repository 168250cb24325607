//! Algorithm 1 of the paper: second order curvature quaternions `U_i^[3]` that make every segment
//! satisfy Theorem 2, after modifying first order curvature quaternions `U_i^[2]` where (37) fails.
//!
//! # Choices where the text is ambiguous (each tested)
//! - **Order.** The paper lists Line 2 (the point of (27) at knot 0) before the loop of Lines 4–7
//!   that modifies `U_l^[2]`. But (27) at knot 0 depends on `alpha^1_{1,0}`, which Line 6 changes
//!   when (37) fails at knot 1; a point chosen first may then violate (27). We run Lines 4–7 first
//!   (sequentially, left to right: each modification flips `alpha^{l+1}_{0,3}`, which enters (37)
//!   at the next knot), then Lines 1–3, 8–11 and 12–14 on the final `U^[2]`. The test
//!   `paper_order_can_break_the_first_segment` shows a case the paper's order gets wrong.
//! - **Parameters** (Section 5, after Algorithm 1): `beta^{l+1}_{0,0} = beta^{l+1}_{0,2} = 0`,
//!   `beta^N_{1,1} = beta^N_{1,3} = 0`; at knots `0..N-1` the point on the bisector of the
//!   region at distance `gamma` from its vertex.
//! - **Line 13, "the ordinate line".** In the plane `(beta^N_{1,0}, beta^N_{1,2})`, ordered like
//!   Fig. 1 with the `Q` coefficient as abscissa, the ordinate line is `beta^N_{1,0} = 0`. The
//!   point is on the perpendicular to the line of (26) through its intersection with the ordinate
//!   line, at distance [`Algorithm1Options::last_knot_distance`] (1 in the paper) on the
//!   admissible side ("two possible candidates": the other one violates (26)). When the line of
//!   (26) is itself parallel to the ordinate (`alpha^N_{1,0} = 0`), the abscissa is used.
//! - **Line 6.** `(alpha^{l+1}_{0,3})_new = -alpha^{l+1}_{0,3}`, `alpha^l_{1,i}` kept for
//!   `i = 1, 2, 3`, and `alpha^l_{1,0}`, `alpha^{l+1}_{0,0..2}` from (30): with `x = alpha^{l+1}_0`,
//!   rows 3, 2, 4 of `alpha^l_1 = C x` give `x_1 = (alpha^l_{1,2} - c_{3,4} x_3) / c_{3,2}`,
//!   `x_0 = alpha^l_{1,1} - c_{2,2} x_1 - c_{2,4} x_3`, `x_2 = alpha^l_{1,3} - c_{4,2} x_1 - c_{4,4} x_3`.

use crate::frame::Frame;
use crate::regions::{self, KnotRegion, KnotTransfer};
use glam::DVec4;
use serde::Serialize;

/// How Lines 2, 10 and 13 choose a point in a region.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum U3Rule {
    /// The paper's choice: `beta_{0,0} = beta_{0,2} = 0` and the point on the bisector at
    /// distance `gamma` from the vertex (at the last knot, on the normal at distance
    /// `last_knot_distance`).
    #[default]
    Bisector,
    /// The other suggestion of the paper ("minimize the perturbation of the computed and the
    /// user-given second order curvature quaternions"): the estimated or given `U^[3]` itself
    /// when it lies in the region at least the margin from its boundary, otherwise the nearest
    /// point of the region shrunk by the margin; its other two coordinates are kept.
    Nearest,
}

/// Options of Algorithm 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Algorithm1Options {
    /// `gamma`: the distance from the vertex of each region along its bisector (knots `0..N-1`),
    /// or the margin of [`U3Rule::Nearest`].
    pub gamma: f64,
    /// The distance from the line of (26) at the last knot (1 in the paper).
    pub last_knot_distance: f64,
    /// How points are chosen.
    pub rule: U3Rule,
    /// The margin of [`U3Rule::Nearest`], relative to the magnitude of the point moved (or of
    /// the region's vertex, if larger).
    pub margin: f64,
}

impl Algorithm1Options {
    /// The paper's procedure with the given `gamma`.
    pub fn with_gamma(gamma: f64) -> Self {
        Self { gamma, last_knot_distance: 1.0, rule: U3Rule::Bisector, margin: 0.01 }
    }
}

/// A first order curvature quaternion that Line 7 changed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct U2Modification {
    /// The keyframe.
    pub keyframe: usize,
    /// `U^[2]` before.
    pub before: DVec4,
    /// `U^[2]` after.
    pub after: DVec4,
    /// `|after - before| / |before|`.
    pub relative_change: f64,
}

/// What Algorithm 1 produced.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Algorithm1Result {
    /// `U_i^[2]`, modified where (37) failed.
    pub u2: Vec<DVec4>,
    /// `U_i^[3]`.
    pub u3: Vec<DVec4>,
    /// Every modification of Lines 5–7.
    pub modifications: Vec<U2Modification>,
    /// The region at every knot on the final `U^[2]`, with the chosen point as `current`.
    pub regions: Vec<KnotRegion>,
}

/// Why Algorithm 1 cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Algorithm1Error {
    /// Fewer than two keyframes, or slices of different lengths.
    #[error("Algorithm 1 needs at least two keyframes with Q, U and U^[2] each (got {0})")]
    TooFewKeyframes(usize),
    /// (6) fails on a segment.
    #[error(
        "segment {segment}: assumption (6) fails (condition number {condition:.3e}); Algorithm 1 needs every frame"
    )]
    DependentFrame {
        /// The segment.
        segment: usize,
        /// Its condition number.
        condition: f64,
    },
    /// (28) fails on a segment.
    #[error("segment {segment}: condition (28) fails (alpha_0,3 = {alpha03:.3e}, alpha_1,2 = {alpha12:.3e})")]
    Condition28 {
        /// The segment.
        segment: usize,
        /// `alpha_{0,3}`.
        alpha03: f64,
        /// `alpha_{1,2}`.
        alpha12: f64,
    },
    /// Line 6 needs `c_{3,2} != 0`.
    #[error("knot {knot}: (37) fails and Line 6 cannot repair it because c_3,2 = 0 in (30)")]
    CannotModify {
        /// The knot.
        knot: usize,
    },
    /// A region has no vertex or direction (degenerate data) or the chosen point is outside.
    #[error("knot {knot}: the region of Theorem 2 is degenerate ({why})")]
    DegenerateRegion {
        /// The knot.
        knot: usize,
        /// Which part.
        why: &'static str,
    },
    /// The nearest rule or a mask needs the `U^[3]` to start from.
    #[error("the nearest rule and partial application need a U^[3] for every keyframe")]
    MissingHint,
    /// `gamma` must be positive and finite.
    #[error("gamma = {0} must be positive and finite")]
    BadGamma(f64),
}

/// The order of the steps: ours (modifications first) or the paper's listing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepOrder {
    /// Lines 4–7 before Lines 1–3 (the default; see the module documentation).
    ModifyFirst,
    /// Lines 1–3, then 4–7, then 8–14, literally as listed.
    AsListed,
}

/// The frames (6) of every segment, `frames[l - 1]` for segment `l`, in `f64`: built once per
/// segment and shared by Algorithm 1, its regions and the spherical solve of the same `Q`, `U`
/// (Algorithm 1 changes only `U^[2]` and `U^[3]`), which would otherwise build each frame again.
#[derive(Clone, Debug)]
pub(crate) struct Frames {
    pub(crate) frames: Vec<Frame<f64>>,
    /// `alpha[l - 1]`: the alpha (7) of segment `l` with its error bounds, as the spherical solve
    /// computes it (`Frame::coords`), on the `U^[2]` that Algorithm 1 left (empty before it
    /// ran). Each end keeps the `U^[2]` it was computed from: the solve uses it only for that
    /// same vector, so it cannot go stale.
    pub(crate) alpha: Vec<[AlphaEnd; 2]>,
}

/// `(U^[2], alpha, bounds)` at one end of a segment: `Frame::coords` of `U^[2]` in the segment's
/// frame (6).
pub(crate) type AlphaEnd = (DVec4, [f64; 4], [f64; 4]);

impl Frames {
    /// The frames of the segments of `q`, `u`.
    ///
    /// # Errors
    /// [`Algorithm1Error::DependentFrame`] for the first segment where (6) fails.
    ///
    /// On x86_64 CPUs with AVX2 the same code runs compiled for it (no fused multiply-add, so the
    /// same frames bit for bit).
    pub(crate) fn new(q: &[DVec4], u: &[DVec4]) -> Result<Self, Algorithm1Error> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            #[target_feature(enable = "avx2")]
            fn avx2(q: &[DVec4], u: &[DVec4]) -> Result<Frames, Algorithm1Error> {
                Frames::new_portable(q, u)
            }
            // SAFETY: the CPU has AVX2 (checked on the line above).
            return unsafe { avx2(q, u) };
        }
        Self::new_portable(q, u)
    }

    /// [`Frames::new`] for any CPU (inlined into the AVX2 build, with [`Frame::new`]).
    #[inline(always)]
    fn new_portable(q: &[DVec4], u: &[DVec4]) -> Result<Self, Algorithm1Error> {
        let mut frames = Vec::with_capacity(q.len().saturating_sub(1));
        for l in 1..q.len() {
            let f = Frame::<f64>::new_inline([q[l - 1], q[l], u[l - 1], u[l]].map(|v| v.to_array()))
                .map_err(|s| Algorithm1Error::DependentFrame { segment: l, condition: s.condition })?;
            frames.push(f);
        }
        Ok(Frames { frames, alpha: Vec::new() })
    }
    /// Coordinates of `x` in the frame of segment `l` (1-based).
    fn coords(&self, l: usize, x: DVec4) -> [f64; 4] {
        self.frames[l - 1].coords(&x.to_array()).0
    }
    /// Coordinates of `x` in the frame of segment `l` with their error bounds.
    fn alpha_end(&self, l: usize, x: DVec4) -> AlphaEnd {
        let (a, e) = self.frames[l - 1].coords(&x.to_array());
        (x, a, e)
    }
    fn alpha(&self, l: usize, u2: &[DVec4]) -> [AlphaEnd; 2] {
        let [(a0, e0), (a1, e1)] = self.frames[l - 1].coords_many(&[u2[l - 1].to_array(), u2[l].to_array()]);
        [(u2[l - 1], a0, e0), (u2[l], a1, e1)]
    }
    /// The alpha (7) of segment `l` that Algorithm 1 left, if it ran on these frames.
    pub(crate) fn alpha_of(&self, l: usize) -> Option<&[AlphaEnd; 2]> {
        self.alpha.get(l - 1)
    }
}

fn check28(l: usize, a: &[[f64; 4]; 2]) -> Result<(), Algorithm1Error> {
    if a[0][3] == 0.0 || a[1][2] == 0.0 || !a[0][3].is_finite() || !a[1][2].is_finite() {
        return Err(Algorithm1Error::Condition28 { segment: l, alpha03: a[0][3], alpha12: a[1][2] });
    }
    Ok(())
}

fn point(region: &KnotRegion, dist: f64) -> Result<[f64; 2], Algorithm1Error> {
    let p = region.point_at(dist).ok_or(Algorithm1Error::DegenerateRegion { knot: region.knot, why: "no vertex" })?;
    if !region.contains(p) {
        return Err(Algorithm1Error::DegenerateRegion { knot: region.knot, why: "the point misses the region" });
    }
    Ok(p)
}

/// Runs Algorithm 1 on orientations `q`, velocities `u` and curvature quaternions `u2`
/// (normalised and sign-aligned data, `N + 1` of each).
///
/// # Errors
/// [`Algorithm1Error`] naming the segment or knot where (6) or (28) fails, where Line 6 cannot
/// repair (37), or where a region is degenerate.
pub fn algorithm1(
    q: &[DVec4],
    u: &[DVec4],
    u2: &[DVec4],
    opts: &Algorithm1Options,
) -> Result<Algorithm1Result, Algorithm1Error> {
    algorithm1_ordered(q, u, u2, None, None, opts, StepOrder::ModifyFirst)
}

/// [`algorithm1`] with every option: `u3_hint` is the `U^[3]` of every keyframe (estimated or
/// given) that [`U3Rule::Nearest`] perturbs as little as possible and that inactive knots keep;
/// `mask[i]` says whether Algorithm 1 acts at knot `i` (modification of `U_i^[2]` by Lines 5–7,
/// choice of `U_i^[3]`) — `None` for every knot; `order` is the order of the steps (for the test
/// of the paper's listing).
///
/// # Errors
/// As [`algorithm1`]; also [`Algorithm1Error::MissingHint`] when the nearest rule or a mask is
/// used without hints.
pub fn algorithm1_ordered(
    q: &[DVec4],
    u: &[DVec4],
    u2_in: &[DVec4],
    u3_hint: Option<&[DVec4]>,
    mask: Option<&[bool]>,
    opts: &Algorithm1Options,
    order: StepOrder,
) -> Result<Algorithm1Result, Algorithm1Error> {
    algorithm1_masked(q, u, u2_in, u3_hint, mask, mask, opts, order)
}

/// [`algorithm1_ordered`] with a separate mask for Lines 5–7: `modify[i]` says whether
/// `U_i^[2]` may be modified where (37) fails at knot `i` (`None`: wherever `mask` acts). A knot
/// where (37) fails and no modification is allowed keeps its `U^[2]`; its `U^[3]` is still placed
/// (the nearest rule then lands in the region of one of its two segments at most).
///
/// # Errors
/// As [`algorithm1_ordered`].
#[allow(clippy::too_many_arguments)]
pub fn algorithm1_masked(
    q: &[DVec4],
    u: &[DVec4],
    u2_in: &[DVec4],
    u3_hint: Option<&[DVec4]>,
    mask: Option<&[bool]>,
    modify: Option<&[bool]>,
    opts: &Algorithm1Options,
    order: StepOrder,
) -> Result<Algorithm1Result, Algorithm1Error> {
    algorithm1_cached(&mut None, q, u, u2_in, u3_hint, mask, modify, opts, order)
}

/// [`algorithm1_masked`] with the segments' frames in `frames`: taken from there when present
/// (they must be those of `q`, `u`), otherwise built and left there for the caller (the
/// spherical solve, the repair mode's next round). The same result to the bit: a frame is a
/// function of its four columns.
///
/// # Errors
/// As [`algorithm1_masked`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn algorithm1_cached(
    cache: &mut Option<Frames>,
    q: &[DVec4],
    u: &[DVec4],
    u2_in: &[DVec4],
    u3_hint: Option<&[DVec4]>,
    mask: Option<&[bool]>,
    modify: Option<&[bool]>,
    opts: &Algorithm1Options,
    order: StepOrder,
) -> Result<Algorithm1Result, Algorithm1Error> {
    let n1 = q.len();
    if n1 < 2 || u.len() != n1 || u2_in.len() != n1 {
        return Err(Algorithm1Error::TooFewKeyframes(n1.min(u.len()).min(u2_in.len())));
    }
    if !(opts.gamma > 0.0 && opts.gamma.is_finite()) {
        return Err(Algorithm1Error::BadGamma(opts.gamma));
    }
    let hints = match u3_hint {
        Some(h) if h.len() == n1 => Some(h),
        _ if opts.rule == U3Rule::Nearest || mask.is_some() => return Err(Algorithm1Error::MissingHint),
        _ => None,
    };
    let active = |i: usize| mask.is_none_or(|m| m.get(i).copied().unwrap_or(true));
    let may_modify = |i: usize| active(i) && modify.is_none_or(|m| m.get(i).copied().unwrap_or(true));
    let n = n1 - 1;
    let frames: &Frames = match cache {
        Some(f) => f,
        None => cache.insert(Frames::new(q, u)?),
    };
    // alpha[l - 1]: the alpha (7) of segment l on the current U^[2], updated where Line 7
    // changes it (each coordinate vector computed once, not again by every step that reads it);
    // with_err[l - 1] the same with error bounds and U^[2], left in `cache` for the solve.
    let mut with_err: Vec<[AlphaEnd; 2]> = (1..=n).map(|l| frames.alpha(l, u2_in)).collect();
    let mut alpha: Vec<[[f64; 4]; 2]> = with_err.iter().map(|e| [e[0].1, e[1].1]).collect();
    for l in 1..=n {
        check28(l, &alpha[l - 1])?;
    }
    // The matrices C (29) of the interior knots, transfers[l - 1] for knot l (read by Lines 4–7
    // and 8–11 alike).
    let transfers: Vec<KnotTransfer> =
        (1..n).map(|l| KnotTransfer::new(&frames.frames[l - 1], q[l + 1], u[l + 1])).collect();
    let mut u2 = u2_in.to_vec();
    let mut u3 = hints.map_or_else(|| vec![DVec4::ZERO; n1], <[DVec4]>::to_vec);
    let mut modifications = Vec::new();

    // Places U^[3] of the region's knot i, expressed in the frame of segment l whose coordinates
    // `plane` are those of the region's plane (`KnotKind::plane`); `dist` is the bisector rule's
    // distance.
    let place = |region: KnotRegion, dist: f64, u3: &mut [DVec4]| {
        let i = region.knot;
        let (l, plane) = region.kind.plane(i);
        let basis = [q[l - 1], q[l], u[l - 1], u[l]];
        let mut coords = [0.0; 4];
        let p = if !active(i) {
            coords = frames.coords(l, u3[i]);
            [coords[plane[0]], coords[plane[1]]]
        } else {
            let p = match (opts.rule, hints) {
                (U3Rule::Nearest, Some(h)) => {
                    coords = frames.coords(l, h[i]);
                    let x = [coords[plane[0]], coords[plane[1]]];
                    let v = region.vertex.unwrap_or([0.0, 0.0]);
                    let scale = x[0].hypot(x[1]).max(v[0].hypot(v[1])).max(f64::MIN_POSITIVE);
                    region.nearest_inside(x, opts.margin * scale).ok_or(Algorithm1Error::DegenerateRegion {
                        knot: i,
                        why: "the region is narrower than the margin",
                    })?
                }
                _ => point(&region, dist)?,
            };
            coords[plane[0]] = p[0];
            coords[plane[1]] = p[1];
            u3[i] = basis[0] * coords[0] + basis[1] * coords[1] + basis[2] * coords[2] + basis[3] * coords[3];
            p
        };
        let current_admissible = region.contains(p);
        Ok::<KnotRegion, Algorithm1Error>(KnotRegion { current: p, current_admissible, ..region })
    };
    let first = |alpha: &[[[f64; 4]; 2]], u3: &mut [DVec4]| {
        // Lines 1–3 (the bisector rule: beta^1_{0,0} = beta^1_{0,2} = 0).
        place(regions::first_knot(&alpha[0], [0.0, 0.0]), opts.gamma, u3)
    };
    let mut first_region = None;
    if order == StepOrder::AsListed {
        first_region = Some(first(&alpha, &mut u3)?);
    }
    // Lines 4–7.
    for l in 1..n {
        if !may_modify(l) {
            continue;
        }
        let (al, an) = (alpha[l - 1], alpha[l]);
        let c = transfers[l - 1];
        let (s1, s2) = regions::sigmas(&al, &an, &c);
        if s1 != s2 {
            let x3 = -an[0][3];
            if c.c2[2] == 0.0 || !c.c2[2].is_finite() {
                return Err(Algorithm1Error::CannotModify { knot: l });
            }
            let x1 = (al[1][2] - c.c4[2] * x3) / c.c2[2];
            let x0 = al[1][1] - c.c2[1] * x1 - c.c4[1] * x3;
            let x2 = al[1][3] - c.c2[3] * x1 - c.c4[3] * x3;
            let before = u2[l];
            let after = q[l] * x0 + q[l + 1] * x1 + u[l] * x2 + u[l + 1] * x3;
            u2[l] = after;
            // U_l^[2] enters alpha of segments l (its right end) and l + 1 (its left end).
            with_err[l - 1][1] = frames.alpha_end(l, after);
            with_err[l][0] = frames.alpha_end(l + 1, after);
            alpha[l - 1][1] = with_err[l - 1][1].1;
            alpha[l][0] = with_err[l][0].1;
            modifications.push(U2Modification {
                keyframe: l,
                before,
                after,
                relative_change: (after - before).length() / before.length(),
            });
        }
    }
    if order == StepOrder::ModifyFirst {
        first_region = Some(first(&alpha, &mut u3)?);
    }
    let mut result_regions = Vec::with_capacity(n1);
    result_regions.extend(first_region);
    // Lines 8–11 (the bisector rule: beta^{l+1}_{0,0} = beta^{l+1}_{0,2} = 0).
    for l in 1..n {
        let (al, an) = (&alpha[l - 1], &alpha[l]);
        check28(l + 1, an)?;
        let region = regions::interior_knot(l, al, an, &transfers[l - 1], [0.0, 0.0]);
        result_regions.push(place(region, opts.gamma, &mut u3)?);
    }
    // Lines 12–14 (the bisector rule: beta^N_{1,1} = beta^N_{1,3} = 0).
    let region = regions::last_knot(n, &alpha[n - 1], [0.0, 0.0]);
    result_regions.push(place(region, opts.last_knot_distance, &mut u3)?);
    if let Some(f) = cache.as_mut() {
        f.alpha = with_err;
    }
    Ok(Algorithm1Result { u2, u3, modifications, regions: result_regions })
}
