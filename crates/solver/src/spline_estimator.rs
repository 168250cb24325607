//! Derivative data from poses alone as the jets of one C^3 quartic spline through all the
//! keyframes: the default estimator ([`crate::project::Estimator::Spline`]).
//!
//! # Why a quartic spline
//! If the data of a segment are the derivatives of one quartic polynomial `p` with
//! `p(0) = Q_{l-1}`, `p(1) = Q_l` (on the local parameter), `p` itself satisfies (3) with
//! `lambda_{j,1..3} = 0` and the linear reparameterisation `phi_{j,1} = h_l`, `phi_{j,2} =
//! phi_{j,3} = 0`: it is the candidate with `u = v = h_l^2` of (19)–(21). Taking the data of a
//! C^3 quartic spline `p` through all keyframes, every segment of the motion therefore has an
//! admissible solution with `|q|^2 = |p|^2`, whatever the spacing, and the construction
//! reproduces `p` on every segment; the time map is linear and follows the keyframe times. No
//! data are repaired and no near pole can appear where `p` stays near the unit sphere. (The data
//! of any smooth motion would do the same in exact arithmetic; estimated data generally do not,
//! because admissibility reacts to `U^[3]` far more than accuracy does.)
//!
//! # The spline
//! [`crate::quartic_spline::QuarticSpline::fit`]: `p(t_i) = Q_i` and, between the keyframes,
//! `p` closest in the least-squares sense to a *reference* rotation `r`, which sets the accuracy:
//! on segment `l`, `r(x) = Q_c exp(v(x))` with `Q_c` the normalised mean of `Q_{l-1}, Q_l`, and
//! `v` the polynomial through `v_j = log(conj(Q_c) Q_j)` over a window of up to [`WINDOW`]
//! keyframes around the segment (degree 5: exact on turns about a fixed axis whose angle is a
//! polynomial of degree 5 in time, and of order 6 on smooth motions; the natural cubic spline
//! through the same keyframes where the two disagree by more than [`UNRESOLVED`] of the
//! segment's turn, `RotationWindow::resolved`: sparse hand-typed keyframes). The window stops at rests
//! and at keyframes more than `3π/8` of half-angle from `Q_c` ([`MAX_HALF_ANGLE`]). A chart that is not a keyframe
//! matters for three keyframes: relative to one of them, `exp(v(x))` stays in the 3-space of
//! the three orientations, where (6) fails.
//!
//! Centres are estimated the same way (a C^3 quartic spline fitted to the polynomial through the
//! window's centres); their data enter (4) only, which any data satisfy.
//!
//! Runs between rests (equal consecutive orientations, or centres) are fitted separately. Where
//! the whole body rests at a run's end (the caller says where), the spline is **clamped**
//! there ([`QuarticSpline::fit_clamped`], `clamps`): `p' = p'' = 0` at a run's one rest, so the
//! body comes to rest with its jerk free and the rest keyframe gets `[0, 0, p''']`; `p' = 0` at
//! each of a run's two rests (`[0, p'', p''']`: four conditions cannot hold). The constant
//! segment beyond meets (3) with `phi_{j,1} = 0` whatever `U^[2], U^[3]` are
//! ([`crate::special`]). The segment into the
//! rest is then the spline's own, like every other. Other rest keyframes are left to the caller
//! ([`crate::prepare`] gives them the log map's data, like the keyframes of planar segments,
//! where the log map is exact on constant-speed turns).

use crate::logmap::{exp, rests};
use crate::quartic_spline::{GAUSS_NODES, QuarticSpline};
use crate::quat::{conj, mul};
use glam::{DVec3, DVec4};

/// The turn of a centre path at a keyframe (between the chords into and out of it) beyond which
/// the keyframe is a corner, where the centres' reference windows end: hand-placed paths (a
/// square, a zigzag) have corners, and a polynomial through a corner overshoots it (by a third
/// of the square's size through five of its corners, against a fifth for the spline fitted to the
/// polygon); a sampled smooth path turns by much less between consecutive chords.
pub const CORNER: f64 = core::f64::consts::FRAC_PI_3;

/// The disagreement (relative to the segment's turn `|Q_l - Q_(l-1)|`) between the reference
/// polynomial and the natural cubic spline through the same keyframes beyond which the data are
/// taken as not resolved by the polynomial (`RotationWindow::resolved`). Measured: at 0.1 no
/// error in `docs/approximation-order.md` changes (the smooth motions, the rigid body, curve
/// (38), the noisy samples), and on noisy samples with `sigma = 1e-2` the largest angular speed
/// drops (19.4 -> 17.4 rad/s at 801 keyframes); at 0.03 the errors at `h = 1` and `1/2` grow up
/// to 4 times (the natural spline's ends, of order 2).
pub const UNRESOLVED: f64 = 0.1;

/// The largest window of the reference, in keyframes.
pub const WINDOW: usize = 6;

/// Half-angles of `conj(Q_c) Q_j` beyond this (`3π/8`: rotations of more than 135° from the
/// segment's chart) end a window. The logarithm is analytic below `π`, but its derivatives grow
/// towards it, and with them the error of a polynomial through far keyframes: on 200 random
/// sparse motions (steps of up to 110°) a limit of `0.9 π` left six motions more than twice as
/// far from the truth as RotationSpline, `π/2` one, `3π/8` none; on densely sampled motions
/// every keyframe of the window is closer than that, so the limit costs nothing there.
pub const MAX_HALF_ANGLE: f64 = 0.375 * core::f64::consts::PI;

/// The keyframes `lo..=hi` of segment `l`'s reference: at most [`WINDOW`], within the run
/// `a..=b`, as centred as the run allows, and only keyframes `j` with `ok(j)`.
#[cfg(test)]
fn window(l: usize, run: (usize, usize), ok: impl Fn(usize) -> bool) -> (usize, usize) {
    window_stopping(l, run, ok, |_| false)
}

/// [`window`], not extending past a keyframe `j` with `stop(j)` (which it may end at).
fn window_stopping(
    l: usize,
    run: (usize, usize),
    ok: impl Fn(usize) -> bool,
    stop: impl Fn(usize) -> bool,
) -> (usize, usize) {
    window_of(WINDOW, l, run, ok, stop)
}

/// [`window_stopping`] of at most `width` keyframes (at most [`WINDOW`]).
#[inline(always)]
fn window_of(
    width: usize,
    l: usize,
    (a, b): (usize, usize),
    ok: impl Fn(usize) -> bool,
    stop: impl Fn(usize) -> bool,
) -> (usize, usize) {
    let (mut lo, mut hi) = (l - 1, l);
    while hi - lo + 1 < width.min(WINDOW) {
        let can_left = lo > a && !stop(lo) && ok(lo - 1);
        let can_right = hi < b && !stop(hi) && ok(hi + 1);
        if can_left && ((l - 1 - lo) <= (hi - l) || !can_right) {
            lo -= 1;
        } else if can_right {
            hi += 1;
        } else {
            break;
        }
    }
    (lo, hi)
}

/// The values at the five `at` of the polynomial through `(t_j, x(j))`, `j` in `lo..=hi` (at
/// most [`WINDOW`] nodes), in Lagrange's form `sum_j x(j) w_j prod_{k != j} (at - t_k)` with the
/// weights `w_j = 1 / prod_{k != j} (t_j - t_k)` computed once for the five points (Higham,
/// *Accuracy and Stability of Numerical Algorithms*, §5.4: as accurate as Neville's scheme, which
/// would take a division per step and per point; the products from both sides avoid dividing by
/// `at - t_j`).
fn lagrange5<P: crate::bezier::Point>(t: &[f64], x: impl Fn(usize) -> P, win: (usize, usize), at: [f64; 5]) -> [P; 5] {
    lagrange_apply(&lagrange_coefficients(t, win, at), win, x)
}

/// The coefficients of [`lagrange5`]: `coef[g][j] = w_j prod_{k != j} (at_g - t_k)` for the
/// window's `j`-th keyframe (formed as there), shared by every quantity interpolated over the
/// same window at the same points.
#[inline(always)]
fn lagrange_coefficients(t: &[f64], (lo, hi): (usize, usize), at: [f64; 5]) -> [[f64; WINDOW]; 5] {
    // One instance per window length, so that every loop is unrolled (the same operations).
    match hi - lo + 1 {
        6 => coefficients_n::<6>(&t[lo..=hi], at),
        5 => coefficients_n::<5>(&t[lo..=hi], at),
        4 => coefficients_n::<4>(&t[lo..=hi], at),
        3 => coefficients_n::<3>(&t[lo..=hi], at),
        2 => coefficients_n::<2>(&t[lo..=hi], at),
        _ => coefficients_n::<1>(&t[lo..=lo], at),
    }
}

/// [`lagrange_coefficients`] for a window of `N` keyframes at the parameters `tj`.
#[inline(always)]
fn coefficients_n<const N: usize>(tj: &[f64], at: [f64; 5]) -> [[f64; WINDOW]; 5] {
    const { assert!(N >= 1 && N <= WINDOW) };
    let tj: [f64; N] = core::array::from_fn(|j| tj[j]);
    let mut w = [0.0; N];
    for (j, wj) in w.iter_mut().enumerate() {
        let mut d = 1.0;
        for k in 0..N {
            if k != j {
                d *= tj[j] - tj[k];
            }
        }
        *wj = 1.0 / d;
    }
    at.map(|y| {
        // before[j] = prod_{k < j} (y - t_k), after[j] = prod_{k > j} (y - t_k).
        let mut before = [1.0; N];
        for j in 1..N {
            before[j] = before[j - 1] * (y - tj[j - 1]);
        }
        let mut coef = [0.0; WINDOW];
        coef[N - 1] = w[N - 1] * before[N - 1];
        let mut after = 1.0;
        for j in (0..N - 1).rev() {
            after *= y - tj[j + 1];
            coef[j] = w[j] * before[j] * after;
        }
        coef
    })
}

/// The values of [`lagrange5`] from its coefficients: `sum_j x(lo + j) coef[g][j]`, summed from
/// the last keyframe of the window to the first.
#[inline(always)]
fn lagrange_apply<P: crate::bezier::Point>(
    coef: &[[f64; WINDOW]; 5],
    (lo, hi): (usize, usize),
    x: impl Fn(usize) -> P,
) -> [P; 5] {
    let n = hi - lo + 1;
    let values: [P; WINDOW] = core::array::from_fn(|j| x(lo + j.min(n - 1)));
    coef.map(|c| {
        let mut sum = values[n - 1] * c[n - 1];
        for j in (0..n - 1).rev() {
            sum = sum + values[j] * c[j];
        }
        sum
    })
}

/// The natural cubic spline through `(t_j, x_j)`, `j` in `lo..=hi` (second derivative zero at
/// both ends): its second derivatives `M_j` from the tridiagonal system
/// `h_(j-1) M_(j-1) + 2 (h_(j-1) + h_j) M_j + h_j M_(j+1) = 6 (slope_j - slope_(j-1))`, solved by
/// Thomas' algorithm (diagonally dominant, no pivoting needed); [`NaturalSpline::at`] evaluates it.
struct NaturalSpline {
    n: usize,
    ts: [f64; WINDOW],
    xs: [DVec3; WINDOW],
    m: [DVec3; WINDOW],
}

impl NaturalSpline {
    #[inline(always)]
    fn new(t: &[f64], (lo, hi): (usize, usize), x: impl Fn(usize) -> DVec3) -> Self {
        let n = hi - lo + 1;
        let xs: [DVec3; WINDOW] = core::array::from_fn(|j| x(lo + j.min(n - 1)));
        let ts: [f64; WINDOW] = core::array::from_fn(|j| t[lo + j.min(n - 1)]);
        let mut m = [DVec3::ZERO; WINDOW];
        if n >= 3 {
            let mut diag = [0.0; WINDOW];
            let mut rhs = [DVec3::ZERO; WINDOW];
            for j in 1..n - 1 {
                let (h0, h1) = (ts[j] - ts[j - 1], ts[j + 1] - ts[j]);
                diag[j] = 2.0 * (h0 + h1);
                rhs[j] = ((xs[j + 1] - xs[j]) / h1 - (xs[j] - xs[j - 1]) / h0) * 6.0;
            }
            for j in 2..n - 1 {
                let w = (ts[j] - ts[j - 1]) / diag[j - 1];
                diag[j] -= w * (ts[j] - ts[j - 1]);
                rhs[j] -= rhs[j - 1] * w;
            }
            for j in (1..n - 1).rev() {
                let upper = if j + 1 < n - 1 { m[j + 1] * (ts[j + 1] - ts[j]) } else { DVec3::ZERO };
                m[j] = (rhs[j] - upper) / diag[j];
            }
        }
        NaturalSpline { n, ts, xs, m }
    }

    /// `S(y) = M_j a^3 / 6h + M_(j+1) b^3 / 6h + (x_j / h - M_j h / 6) a + (x_(j+1) / h - M_(j+1) h / 6) b`
    /// on `[t_j, t_(j+1)]` (`h = t_(j+1) - t_j`, `a = t_(j+1) - y`, `b = y - t_j`), for `y` in
    /// `[t_lo, t_hi]`.
    #[inline(always)]
    fn at(&self, y: f64) -> DVec3 {
        let (ts, xs, m) = (&self.ts, &self.xs, &self.m);
        let j = (1..self.n).find(|&j| y <= ts[j]).unwrap_or(self.n - 1) - 1;
        let h = ts[j + 1] - ts[j];
        let (a, b) = (ts[j + 1] - y, y - ts[j]);
        m[j] * (a * a * a / (6.0 * h))
            + m[j + 1] * (b * b * b / (6.0 * h))
            + (xs[j] / h - m[j] * (h / 6.0)) * a
            + (xs[j + 1] / h - m[j + 1] * (h / 6.0)) * b
    }
}

/// The five local parameters of `GAUSS_NODES` on segment `l` as values of `t`.
fn nodes_on(t: &[f64], l: usize) -> [f64; 5] {
    GAUSS_NODES.map(|s| t[l - 1] + (t[l] - t[l - 1]) * s)
}

/// The maximal runs `a..=b` of consecutive keyframes with no rest between them (`same(j)`:
/// keyframes `j - 1` and `j` are equal), at least one segment each.
fn runs(n: usize, same: impl Fn(usize) -> bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut a = 0;
    for j in 1..=n {
        if j == n || same(j) {
            if j - 1 > a {
                out.push((a, j - 1));
            }
            a = j;
        }
    }
    out
}

fn to4(v: DVec4) -> [f64; 4] {
    v.to_array()
}

/// The reference rotation of the run `a..=b` (module documentation): `r(k)[g]` on the run's
/// segment `k` (1-based) at the local parameter `GAUSS_NODES[g]`.
fn rotation_reference<'a>(
    t: &'a [f64],
    q: &'a [DVec4],
    run: (usize, usize),
) -> impl Fn(usize) -> [[f64; 4]; 5] + Sync + 'a {
    let at = rotation_reference_at(t, q, run);
    move |k| at(k, nodes_on(t, run.0 + k))
}

/// Segment `k`'s window of the reference rotation: its chart `Q_c`, its keyframes and their
/// logarithms `v_j = log(conj(Q_c) Q_j)`.
struct RotationWindow {
    chart: DVec4,
    window: (usize, usize),
    logs: [DVec3; WINDOW],
}

impl RotationWindow {
    /// The window of the run's segment `k` (1-based).
    ///
    /// First the window that every keyframe within reach would give (`guess`) and its
    /// logarithms, independent of each other. When each keyframe the growth added to it passes
    /// the test, the window is that one: the growth takes the same side at every step (a side it
    /// takes passes; a side it does not take is decided by the balance and the other side alone).
    /// Otherwise the growth is run with the test, each logarithm computed once.
    #[cfg(test)]
    fn new(q: &[DVec4], run: (usize, usize), k: usize) -> Self {
        Self::of_width(WINDOW, q, run, k)
    }

    /// [`RotationWindow::new`] with at most `width` keyframes.
    #[inline(always)]
    fn of_width(width: usize, q: &[DVec4], (a, b): (usize, usize), k: usize) -> Self {
        let l = a + k;
        let chart = (q[l - 1] + q[l]).normalize();
        let c = conj(chart);
        let guess = window_of(width, l, (a, b), |_| true, |_| false);
        let mut logs = [DVec3::ZERO; WINDOW];
        for j in guess.0..=guess.1 {
            logs[j - guess.0] = series_log(mul(c, q[j]));
        }
        let passes = (guess.0..=guess.1).all(|j| j + 1 == l || j == l || logs[j - guess.0].length() <= MAX_HALF_ANGLE);
        if passes {
            return RotationWindow { chart, window: guess, logs };
        }
        // The growth reads keyframes l - WINDOW ..= l + WINDOW - 1 at most.
        let cache: [core::cell::Cell<Option<DVec3>>; 2 * WINDOW] = Default::default();
        for j in guess.0..=guess.1 {
            cache[j + WINDOW - l].set(Some(logs[j - guess.0]));
        }
        let log_of = |j: usize| -> DVec3 {
            let Some(slot) = (j + WINDOW).checked_sub(l).and_then(|i| cache.get(i)) else {
                return series_log(mul(c, q[j]));
            };
            if let Some(v) = slot.get() {
                return v;
            }
            let v = series_log(mul(c, q[j]));
            slot.set(Some(v));
            v
        };
        let win = window_of(width, l, (a, b), |j| log_of(j).length() <= MAX_HALF_ANGLE, |_| false);
        for j in win.0..=win.1 {
            logs[j - win.0] = log_of(j);
        }
        RotationWindow { chart, window: win, logs }
    }

    /// The window of the run's segment `k` for the reference at `nodes` (at most `width`
    /// keyframes), its Lagrange coefficients there and the reference's values: the polynomial
    /// through the window's keyframes (in the chart's logarithms), or, where it and the natural
    /// cubic spline through the same keyframes ([`NaturalSpline`]) disagree at the middle node
    /// (`nodes[2]`) by more than [`UNRESOLVED`] of the segment's own turn `|Q_l - Q_(l-1)|` (about the
    /// half-angle between its keyframes), the natural spline. Sparse hand-typed keyframes
    /// (steps of 20° to 90° in changing directions, irregular times) are not samples of a smooth
    /// motion that a polynomial through six of them resolves: it swings between them, most where
    /// it is one-sided, at the ends of a run (a run of 20° steps keyed at 0.27 rad/s ended at
    /// 5.6 rad/s). The natural spline is what scipy's RotationSpline interpolates (in its own
    /// rotation vectors): calm between such keyframes, but only of order 2 at its ends, so it is
    /// taken only where the polynomial does not resolve the data; on smooth data the two agree
    /// to well within the bound away from a run's ends.
    #[inline(always)]
    fn resolved(
        t: &[f64],
        q: &[DVec4],
        run: (usize, usize),
        k: usize,
        nodes: [f64; 5],
        width: usize,
    ) -> (Self, [[f64; WINDOW]; 5], [[f64; 4]; 5]) {
        let wide = Self::of_width(width, q, run, k);
        let (lo, hi) = wide.window;
        let coef = lagrange_coefficients(t, wide.window, nodes);
        let mut v = lagrange_apply(&coef, wide.window, |j| wide.logs[j - lo]);
        if hi > lo + 1 {
            // Compared at the middle node; the spline at all five where it is taken.
            let natural = NaturalSpline::new(t, wide.window, |j| wide.logs[j - lo]);
            let l = run.0 + k;
            let turn = (q[l] - q[l - 1]).length();
            if !((v[2] - natural.at(nodes[2])).length() <= UNRESOLVED * turn) {
                v = nodes.map(|y| natural.at(y));
            }
        }
        let values = series_exp5(v).map(|e| to4(mul(wide.chart, e)));
        (wide, coef, values)
    }
}

/// [`series_exp`] at the five nodes at once: the same operations node by node, the five
/// Horner recurrences interleaved (they are independent, and each alone waits on its last
/// step).
#[inline(always)]
fn series_exp5(v: [DVec3; 5]) -> [DVec4; 5] {
    let a2 = v.map(|v| v.length_squared());
    if !a2.iter().all(|&a| a <= 2.25) {
        return v.map(series_exp);
    }
    let (mut c, mut s) = ([COS_SERIES[12]; 5], [SIN_SERIES[12]; 5]);
    for k in (0..12).rev() {
        for g in 0..5 {
            c[g] = COS_SERIES[k] - a2[g] * c[g];
            s[g] = SIN_SERIES[k] - a2[g] * s[g];
        }
    }
    core::array::from_fn(|g| DVec4::new(c[g], v[g].x * s[g], v[g].y * s[g], v[g].z * s[g]))
}

/// `1 / (2k)!` and `1 / (2k + 1)!`, `k = 0..=12`.
const COS_SERIES: [f64; 13] = [
    1.0,
    1.0 / 2.0,
    1.0 / 24.0,
    1.0 / 720.0,
    1.0 / 40_320.0,
    1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
    1.0 / 6_402_373_705_728_000.0,
    1.0 / 2_432_902_008_176_640_000.0,
    1.0 / 1_124_000_727_777_607_680_000.0,
    1.0 / 620_448_401_733_239_439_360_000.0,
];
const SIN_SERIES: [f64; 13] = [
    1.0,
    1.0 / 6.0,
    1.0 / 120.0,
    1.0 / 5_040.0,
    1.0 / 362_880.0,
    1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
    1.0 / 121_645_100_408_832_000.0,
    1.0 / 51_090_942_171_709_440_000.0,
    1.0 / 25_852_016_738_884_976_640_000.0,
    1.0 / 15_511_210_043_330_985_984_000_000.0,
];

/// [`exp`] of the reference's logarithms, `(cos a, v sin(a) / a)` with `a = |v|`, by the Taylor
/// series of `cos a` and `sin(a) / a` in `a^2` (Horner's rule, terms up to `a^24`) where
/// `a^2 <= 2.25`: no square root, division or `sincos` (a third of the cost). The first term left
/// out is below `1e-22` there, and the evaluation is within a few units of `2^-53` of the unit
/// quaternion (the test below: `4e-16` of [`exp`] on `|v| <= 1.5`); beyond, [`exp`] itself. The
/// reference's logarithms are those of rotations within [`MAX_HALF_ANGLE`] of the chart and
/// their interpolant, far inside.
fn series_exp(v: DVec3) -> DVec4 {
    let a2 = v.length_squared();
    if !(a2 <= 2.25) {
        return exp(v);
    }
    // c_k - a^2 (c_(k+1) - a^2 (..)): the signs alternate, (-1)^k at a^2k.
    let (mut c, mut s) = (COS_SERIES[12], SIN_SERIES[12]);
    for k in (0..12).rev() {
        c = COS_SERIES[k] - a2 * c;
        s = SIN_SERIES[k] - a2 * s;
    }
    DVec4::new(c, v.x * s, v.y * s, v.z * s)
}

/// `(-1)^k / (2k + 1)`, `k = 0..=20`: the Taylor coefficients of `atan(y) / y` in `y^2`.
const ATAN_SERIES: [f64; 21] = {
    let mut c = [0.0; 21];
    let mut k = 0;
    while k < 21 {
        let v = 1.0 / (2 * k + 1) as f64;
        c[k] = if k % 2 == 0 { v } else { -v };
        k += 1;
    }
    c
};

/// `tan(pi / 8) = sqrt(2) - 1`: above it [`series_angle`] reduces its argument.
const TAN_PI_8: f64 = core::f64::consts::SQRT_2 - 1.0;

/// `atan2(s, w)` for `s >= 0`, where `0 <= s <= w` (an angle of at most 45°; beyond, `atan2`
/// itself): `atan(x)` of `x = s / w` by the Taylor series of `atan(y) / y` in `y^2` (Horner's
/// rule, 21 terms), with `y = x` up to `tan(pi/8)`, and above it `y = (x - 1) / (x + 1)` with
/// `atan(x) = pi/4 + atan(y)` (then `|y| <= tan(pi/8)` as well). With `y^2 <= 0.1716` the first
/// term left out is below `2e-18` of the sum, and the result is within a few units of `2^-53` of
/// `atan2` (the test below: at most 2 units of `f64::EPSILON` relative over the whole range,
/// asserted at 4). A third of `atan2`'s instructions: the reference's logarithms are of
/// rotations near the chart, nearly all within 45°.
#[inline(always)]
fn series_angle(s: f64, w: f64) -> f64 {
    if !(w > 0.0 && s >= 0.0 && s <= w) {
        return s.atan2(w);
    }
    let x = s / w;
    let (base, y) = if x > TAN_PI_8 { (core::f64::consts::FRAC_PI_4, (x - 1.0) / (x + 1.0)) } else { (0.0, x) };
    let z = y * y;
    let mut p = ATAN_SERIES[20];
    for k in (0..20).rev() {
        p = p * z + ATAN_SERIES[k];
    }
    base + y * p
}

/// [`log`] of a unit quaternion with [`series_angle`] for its angle.
#[inline(always)]
fn series_log(q: DVec4) -> DVec3 {
    let v = DVec3::new(q.y, q.z, q.w);
    let s = v.length();
    if s == 0.0 {
        return DVec3::ZERO;
    }
    v * (series_angle(s, q.x) / s)
}

/// The reference rotation (module documentation) of the run `a..=b` of the keyframes `q` at
/// the parameters `t`, on each of its segments at the five [`GAUSS_NODES`], as unit quaternions
/// (sign as the chart's).
pub fn reference_rotations(t: &[f64], q: &[DVec4], run: (usize, usize)) -> Vec<[DVec4; 5]> {
    let r = rotation_reference(t, q, run);
    (1..=run.1 - run.0).map(|k| r(k).map(DVec4::from_array)).collect()
}

/// The runs of the orientations (between their rests).
pub(crate) fn rotation_runs(q: &[DVec4]) -> Vec<(usize, usize)> {
    rotation_rests(q).1
}

/// The spline of [`rotation_data`] on one run.
pub(crate) fn rotation_spline(
    t: &[f64],
    q: &[DVec4],
    run: (usize, usize),
    body_rest: &[bool],
) -> Option<QuarticSpline<4>> {
    let pts: Vec<[f64; 4]> = q[run.0..=run.1].iter().copied().map(to4).collect();
    let clamp = clamps(run, q.len(), body_rest);
    QuarticSpline::fit_clamped(&t[run.0..=run.1], &pts, rotation_reference(t, q, run), clamp).ok()
}

/// The reference rotation of the run's segment `k` (1-based) at the parameters `nodes`.
pub(crate) fn rotation_reference_at<'a>(
    t: &'a [f64],
    q: &'a [DVec4],
    run: (usize, usize),
) -> impl Fn(usize, [f64; 5]) -> [[f64; 4]; 5] + Sync + 'a {
    move |k, nodes| RotationWindow::resolved(t, q, run, k, nodes, WINDOW).2
}

/// The splines of [`centre_data`], as `[c, c', c'', c''']` at a parameter `x` inside the
/// interval ending at keyframe `l` (`[c_l, 0, 0, 0]` where the centre rests there).
pub(crate) fn centre_jets(t: &[f64], c: &[DVec3], body_rest: &[bool]) -> impl Fn(usize, f64) -> [DVec3; 4] {
    let (_, runs, corner) = centre_structure(c);
    let fits = centre_splines(t, c, &runs, &corner, body_rest);
    let c = c.to_vec();
    move |l, x| centre_jet_of(&fits, &c, l, x)
}

/// The rests of the orientations and their runs.
fn rotation_rests(q: &[DVec4]) -> (Vec<bool>, Vec<(usize, usize)>) {
    let same = |j: usize| crate::special::equal_orientations(q[j - 1], q[j]);
    (rests(q.len(), same), runs(q.len(), same))
}

/// The rests, runs and corners of the centres.
fn centre_structure(c: &[DVec3]) -> (Vec<bool>, Vec<(usize, usize)>, Vec<bool>) {
    let n = c.len();
    let scale = c.iter().fold(0.0f64, |m, p| m.max(p.abs().max_element())).max(1.0);
    let same = |j: usize| (c[j] - c[j - 1]).abs().max_element() <= 1e-12 * scale;
    // A corner: the path turns by more than CORNER between the chords into and out of it.
    let corner = (0..n)
        .map(|i| {
            i > 0 && i + 1 < n && {
                let (d0, d1) = (c[i] - c[i - 1], c[i + 1] - c[i]);
                d0.dot(d1) < CORNER.cos() * d0.length() * d1.length()
            }
        })
        .collect();
    (rests(n, same), runs(n, same), corner)
}

/// The reference centre of the run `a..=b`: the polynomial through the window's centres, the
/// windows ending at corners; at the nodes like [`rotation_reference`].
fn centre_reference<'a>(
    t: &'a [f64],
    c: &'a [DVec3],
    (a, b): (usize, usize),
    corner: &'a [bool],
) -> impl Fn(usize) -> [[f64; 3]; 5] + Sync + 'a {
    move |k| {
        let l = a + k;
        let win = centre_window(l, (a, b), corner);
        lagrange5(t, |j| c[j], win, nodes_on(t, l)).map(|v| v.to_array())
    }
}

/// The window of the reference centre on segment `l` of the run: ending at corners.
fn centre_window(l: usize, run: (usize, usize), corner: &[bool]) -> (usize, usize) {
    window_stopping(l, run, |_| true, |j| corner[j])
}

/// The first three derivatives at every keyframe of the run `a..=b` not at rest, into `out`;
/// at a rest end the spline was clamped at (`clamp`), `[0, 0, p''']` or `[0, p'', p''']`: the
/// zeros exact (the constant segment beyond tests them).
fn store<const D: usize, V: Default>(
    spline: &QuarticSpline<D>,
    run: (usize, usize),
    rest: &[bool],
    clamp: [usize; 2],
    out: &mut [Option<[V; 3]>],
    make: impl Fn(&[f64; D]) -> V,
) {
    store_with(|i| spline.derivatives_at_break(i), run, rest, clamp, out, make);
}

/// [`store`] with the derivatives of orders 1 to 3 at the run's breakpoint `i` from `jet`.
fn store_with<const D: usize, V: Default>(
    mut jet: impl FnMut(usize) -> [[f64; D]; 3],
    (a, b): (usize, usize),
    rest: &[bool],
    clamp: [usize; 2],
    out: &mut [Option<[V; 3]>],
    make: impl Fn(&[f64; D]) -> V,
) {
    for i in a..=b {
        let vanishing = if i == a {
            clamp[0]
        } else if i == b {
            clamp[1]
        } else {
            0
        };
        if vanishing > 0 {
            let j = jet(i - a);
            let second = if vanishing >= 2 { V::default() } else { make(&j[1]) };
            out[i] = Some([V::default(), second, make(&j[2])]);
        } else if !rest[i] {
            let j = jet(i - a);
            out[i] = Some([make(&j[0]), make(&j[1]), make(&j[2])]);
        }
    }
}

/// How the spline comes to rest at the ends of the run `a..=b` of `n` keyframes
/// ([`QuarticSpline::fit_clamped`]: how many derivatives vanish), at the ends that are rests of
/// the whole body (`body_rest`, from the caller; the first and last keyframes are not rests):
///
/// - one such end: `p' = p'' = 0` there (the body stops with its jerk: C^2 in time);
/// - both, on two segments or more: `p' = 0` at each (the body stops with its deceleration: C^1
///   in time). Interpolation leaves the spline three coefficients, so four conditions cannot
///   hold, and three would leave nothing for the reference to decide (a run then follows
///   interpolation alone, whose alternating mode `c_j = (-1)^j` is not damped);
/// - both, on one segment: none; the caller's jerk rule gives that turn its shape
///   (`prepare::start_from_rest_with_jerk`).
pub(crate) fn clamps((a, b): (usize, usize), n: usize, body_rest: &[bool]) -> [usize; 2] {
    match (a > 0 && body_rest[a], b + 1 < n && body_rest[b]) {
        (true, true) if b - a >= 2 => [1, 1],
        (true, true) => [0, 0],
        (start, end) => [2 * usize::from(start), 2 * usize::from(end)],
    }
}

/// `U_i, U_i^[2], U_i^[3]` of every keyframe from unit, sign-aligned orientations `q` at the
/// strictly increasing parameters `t` (of a run): the derivatives of the spline. `None` at
/// rest keyframes, and everywhere when a run's parameters do not increase.
///
/// `body_rest[i]`: the whole body rests at keyframe `i` (its orientation and centre equal a
/// neighbour's). A run ending at such a rest comes to rest there (`p' = p'' = 0`, or `p' = 0`
/// at each end of a run between two: the module documentation), and that keyframe gets
/// `[0, 0, p''']` (or `[0, p'', p''']`).
pub fn rotation_data(t: &[f64], q: &[DVec4], body_rest: &[bool]) -> Vec<Option<[DVec4; 3]>> {
    let (rest, runs) = rotation_rests(q);
    let mut out = vec![None; q.len()];
    for run in runs {
        if let Some(spline) = rotation_spline(t, q, run, body_rest) {
            let clamp = clamps(run, q.len(), body_rest);
            store(&spline, run, &rest, clamp, &mut out, |v| DVec4::from_array(*v));
        }
    }
    out
}

/// `f_i, f_i^[2], f_i^[3]` of every keyframe from the centres `c` (module documentation);
/// `None` where the centre rests or a run's parameters do not increase.
/// Clamped at rests of the whole body as [`rotation_data`].
pub fn centre_data(t: &[f64], c: &[DVec3], body_rest: &[bool]) -> Vec<Option<[DVec3; 3]>> {
    let (rest, runs, corner) = centre_structure(c);
    centre_data_of(&centre_splines(t, c, &runs, &corner, body_rest), &rest, c.len(), body_rest)
}

/// [`centre_data`] from the runs' splines (`rest` of [`centre_structure`], `n` keyframes).
fn centre_data_of(fits: &CentreFits, rest: &[bool], n: usize, body_rest: &[bool]) -> Vec<Option<[DVec3; 3]>> {
    let mut out = vec![None; n];
    for (run, fit) in fits {
        if let Some(spline) = fit {
            store(spline, *run, rest, clamps(*run, n, body_rest), &mut out, |v| DVec3::from_array(*v));
        }
    }
    out
}

/// `[c, c', c'', c''']` of the runs' splines `fits` at a parameter `x` inside the interval
/// ending at keyframe `l` (`[c_l, 0, 0, 0]` where the centre rests there).
fn centre_jet_of(fits: &CentreFits, c: &[DVec3], l: usize, x: f64) -> [DVec3; 4] {
    for (run, fit) in fits {
        if run.0 < l
            && l <= run.1
            && let Some(s) = fit
        {
            return s.jet_on(l - run.0, x).map(DVec3::from_array);
        }
    }
    [c[l], DVec3::ZERO, DVec3::ZERO, DVec3::ZERO]
}

/// Each run of the centres with its spline (`None` where its parameters do not increase).
type CentreFits = Vec<((usize, usize), Option<QuarticSpline<3>>)>;

/// The spline of [`centre_data`] on each of the centres' `runs`.
fn centre_splines(t: &[f64], c: &[DVec3], runs: &[(usize, usize)], corner: &[bool], body_rest: &[bool]) -> CentreFits {
    runs.iter()
        .map(|&run| {
            let pts: Vec<[f64; 3]> = c[run.0..=run.1].iter().map(|p| p.to_array()).collect();
            let clamp = clamps(run, c.len(), body_rest);
            let fit = QuarticSpline::fit_clamped(&t[run.0..=run.1], &pts, centre_reference(t, c, run, corner), clamp);
            (run, fit.ok())
        })
        .collect()
}

/// [`rotation_data`] and [`centre_data`] at once. Where the orientations and the centres have
/// the same runs (no rest, or rests of both at the same keyframes), one spline with values in
/// R^7 is fitted per run: the KKT system depends only on the parameters, so it is factored once
/// for both (the results equal the separate fits to rounding).
#[allow(clippy::type_complexity)]
pub fn data(
    t: &[f64],
    q: &[DVec4],
    c: &[DVec3],
    body_rest: &[bool],
) -> (Vec<Option<[DVec4; 3]>>, Vec<Option<[DVec3; 3]>>) {
    let (rot, cen, _) = data_with_inner_knots(t, q, c, body_rest, false);
    (rot, cen)
}

/// A knot of the spline inside a keyframe interval ([`data_with_inner_knots`]): the motion gets
/// a knot there too, whose data are the spline's value and derivatives (the value is not a unit
/// quaternion: the segments on both sides are then the spline's own quartics, `lambda = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InnerKnot {
    /// The interval's second keyframe `l`: the knot lies between keyframes `l - 1` and `l`.
    pub interval: usize,
    /// Its parameter, the interval's midpoint.
    pub param: f64,
    /// `[p, p', p'', p''']` of the orientation part.
    pub q: [DVec4; 4],
    /// `[p, p', p'', p''']` of the centre part.
    pub c: [DVec3; 4],
    /// Inserted whatever the interval's data are (a run clamped next to a rest of the
    /// orientation alone, [`crate::orientation_rests`]: the knot is one of its conditions).
    pub forced: bool,
}

/// The distance beyond which a segment of the spline through the keyframes alone gets a knot at
/// its midpoint ([`data_with_inner_knots`]): the largest of `|p / |p| - r|` (the orientation;
/// about half the angle in radians) and `|p_c - r_c|` over the centres' extent, at the five
/// Gauss nodes, between the spline and its reference.
pub const SPLIT_DISTANCE: f64 = 1e-7;

/// The reference's window, in keyframes, where a run gets inner knots: a cubic through four
/// keyframes instead of the quintic through [`WINDOW`] (the run's keyframes are noisy there, and
/// a polynomial through more of them overshoots more between them).
pub const NOISY_WINDOW: usize = 4;

/// The alternation (`alternation`: the midpoint deviations of consecutive segments, correlated) below which a run's deviations from the reference are the
/// undamped mode. Measured (the torque-free body with noise of 1e-5 to 1e-3 at 33 to 801
/// keyframes): -0.94 to -0.998. Clean data: the smooth benchmark motion at h = 1, -0.96 (where
/// the inner knots lower the error from 3.6e-2 to 1.4e-2 rad); at h = 0.5, -0.62 and at
/// h <= 0.25 positive (where they would raise it, from 5.1e-4 to 6.7e-4 rad at h = 0.5: the
/// spline through the keyframes alone is closer to the motion than the reference is). Over `n`
/// segments the alternation is at least `-cos(pi / (n + 1))`, so runs of up to three segments
/// never split, and four only just can: the mode needs many knots to grow (at 5 to 17 noisy
/// keyframes the sampling error dominates, with or without inner knots).
pub const ALTERNATING: f64 = -0.8;

/// [`data`] that, on request (`split`), gives a segment a knot at its midpoint where the spline
/// through the keyframes alone strays from its reference by more than [`SPLIT_DISTANCE`] and the
/// run's deviations alternate ([`ALTERNATING`]), and fits again.
///
/// # Why
/// On equally spaced knots the alternating sequence `c_j = (-1)^j` vanishes at every knot
/// (`N_j(t_i)` are `1, 11, 11, 1` over 24): interpolation at the knots alone is ill-posed, and
/// noise in the keyframes at the knots' alternating frequency is amplified and carried along the
/// whole run (measured on a scalar function with `sigma = 1e-3`: 4.5 sigma at 32 knots, 8.7 at
/// 128, 13 at 512). With a knot at the middle of each such interval the interpolation
/// conditions no longer meet that mode, and the spline follows the reference (2.8, 3.6 and 4.1
/// sigma, the reference's own error). Only where the deviation is that mode: on smooth data the
/// spline through the keyframes alone is often closer to the motion than the reference is (its
/// deviation from it is not its error), and the spline and the motion stay as they were.
///
/// Only the joint fit (orientation and centre runs agree) splits; the inner knots are in
/// increasing order.
#[allow(clippy::type_complexity)]
pub fn data_with_inner_knots(
    t: &[f64],
    q: &[DVec4],
    c: &[DVec3],
    body_rest: &[bool],
    split: bool,
) -> (Vec<Option<[DVec4; 3]>>, Vec<Option<[DVec3; 3]>>, Vec<InnerKnot>) {
    let (rest_q, runs_q) = rotation_rests(q);
    let (rest_c, runs_c, corner) = centre_structure(c);
    // Where the centres rest elsewhere than the orientations (a rest of the centre alone), the
    // runs are the orientations': the fit in R^7 runs with the centre part zero (it then weighs
    // nothing in the deviations), the centres are fitted on their own runs, and an inner knot
    // takes their spline's jet at its parameter (C^3 there: not a knot of theirs).
    let mixed = runs_q != runs_c;
    if mixed && !split {
        return (rotation_data(t, q, body_rest), centre_data(t, c, body_rest), Vec::new());
    }
    let centre_at = |i: usize| if mixed { DVec3::ZERO } else { c[i] };
    let (lo, hi) = c.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let extent = (hi - lo).max_element().max(f64::MIN_POSITIVE);
    let (mut rot, mut cen) = (vec![None; q.len()], vec![None; c.len()]);
    let mut inner = Vec::new();
    for run in runs_q {
        let pts: Vec<[f64; 7]> = (run.0..=run.1)
            .map(|i| {
                let (a, b) = (q[i].to_array(), centre_at(i).to_array());
                [a[0], a[1], a[2], a[3], b[0], b[1], b[2]]
            })
            .collect();
        let clamp = clamps(run, q.len(), body_rest);
        let n = run.1 - run.0;
        // The reference of the run's segment `k` at five parameters of it: rotation_reference
        // and centre_reference, with one set of Lagrange coefficients where their windows agree
        // (the usual case).
        let reference = |k: usize, nodes: [f64; 5], width: usize| -> [[f64; 7]; 5] {
            let l = run.0 + k;
            let (r, coef_r, a) = RotationWindow::resolved(t, q, run, k, nodes, width);
            let win_c = window_of(width, l, run, |_| true, |j| corner[j]);
            let coef_c = if win_c == r.window { coef_r } else { lagrange_coefficients(t, win_c, nodes) };
            let b = lagrange_apply(&coef_c, win_c, centre_at).map(|v| v.to_array());
            core::array::from_fn(|g| {
                let (a, b) = (a[g], b[g]);
                [a[0], a[1], a[2], a[3], b[0], b[1], b[2]]
            })
        };
        let whole = |k: usize| reference(k, nodes_on(t, run.0 + k), WINDOW);
        let breaks = &t[run.0..=run.1];
        let first = if split {
            // The reference is kept to measure the distance from it.
            let refs: Vec<[[f64; 7]; 5]> = if crate::spline::parallel(n) {
                use rayon::prelude::*;
                (1..=n).into_par_iter().map(whole).collect()
            } else {
                crate::spline::map_avx2(n, whole)
            };
            QuarticSpline::fit_clamped(breaks, &pts, |k| refs[k - 1], clamp).map(|s| {
                let stray: Vec<bool> = if alternation(&s, &refs, extent) < ALTERNATING {
                    (1..=n).map(|k| strays(&s, k, &refs[k - 1], extent) && general(&s, k)).collect()
                } else if any_wild(&s, &pts) {
                    (1..=n).map(|k| general(&s, k)).collect()
                } else {
                    vec![false; n]
                };
                (s, stray)
            })
        } else {
            QuarticSpline::fit_clamped(breaks, &pts, whole, clamp).map(|s| (s, Vec::new()))
        };
        let Ok((spline, stray)) = first else { continue };
        let noisy = |k: usize, nodes: [f64; 5]| reference(k, nodes, NOISY_WINDOW);
        let spline = match stray.iter().any(|&x| x).then(|| refit(breaks, &pts, &stray, &noisy, clamp)) {
            Some(Ok((r, index))) => {
                for (j, w) in index.windows(2).enumerate() {
                    if w[1] - w[0] == 2 {
                        let jet = r.jet_at_break(w[0] + 1);
                        inner.push(InnerKnot {
                            interval: run.0 + j + 1,
                            param: 0.5 * (breaks[j] + breaks[j + 1]),
                            q: jet.map(|v| DVec4::new(v[0], v[1], v[2], v[3])),
                            c: jet.map(|v| DVec3::new(v[4], v[5], v[6])),
                            forced: false,
                        });
                    }
                }
                Fitted::Refit(r, index)
            }
            _ => Fitted::Keyframes(spline),
        };
        // One jet per breakpoint for both parts: the second pass reads the first's.
        let mut jets: Vec<(usize, [[f64; 7]; 3])> = Vec::with_capacity(n + 1);
        let rotation = |v: &[f64; 7]| DVec4::new(v[0], v[1], v[2], v[3]);
        store_with(
            |i| {
                let j = spline.derivatives_at_keyframe(i);
                jets.push((i, j));
                j
            },
            run,
            &rest_q,
            clamp,
            &mut rot,
            rotation,
        );
        if mixed {
            continue;
        }
        let mut next = 0;
        let centre = |v: &[f64; 7]| DVec3::new(v[4], v[5], v[6]);
        store_with(
            |i| {
                while next < jets.len() && jets[next].0 < i {
                    next += 1;
                }
                match jets.get(next) {
                    Some(&(k, j)) if k == i => j,
                    _ => spline.derivatives_at_keyframe(i),
                }
            },
            run,
            &rest_c,
            clamp,
            &mut cen,
            centre,
        );
    }
    if mixed {
        // One fit of the centres for both their data and the inner knots' jets.
        let fits = centre_splines(t, c, &runs_c, &corner, body_rest);
        for k in &mut inner {
            k.c = centre_jet_of(&fits, c, k.interval, k.param);
        }
        cen = centre_data_of(&fits, &rest_c, c.len(), body_rest);
    }
    (rot, cen, inner)
}

/// The spline of a run through the keyframes at `breaks` with a knot at the midpoint of each
/// segment `k` with `stray[k - 1]` (and the reference read at the Gauss nodes of each half), and
/// `index[j]`: keyframe `j`'s breakpoint in it.
fn refit(
    breaks: &[f64],
    pts: &[[f64; 7]],
    stray: &[bool],
    reference: &(impl Fn(usize, [f64; 5]) -> [[f64; 7]; 5] + Sync),
    clamp: [usize; 2],
) -> Result<(QuarticSpline<7>, Vec<usize>), crate::quartic_spline::FitError> {
    let mut fine = Vec::with_capacity(breaks.len() + stray.len());
    // The run's segment each fine segment lies in.
    let mut within = Vec::with_capacity(breaks.len() + stray.len());
    let mut index = Vec::with_capacity(breaks.len());
    for (j, &x) in breaks.iter().enumerate() {
        if j > 0 && stray[j - 1] {
            fine.push(0.5 * (breaks[j - 1] + x));
            within.push(j);
        }
        index.push(fine.len());
        fine.push(x);
        if j + 1 < breaks.len() {
            within.push(j + 1);
        }
    }
    let fit = QuarticSpline::fit_through(
        &fine,
        |b| index.binary_search(&b).ok().map(|j| pts[j]),
        |f| {
            let (a, b) = (fine[f - 1], fine[f]);
            reference(within[f - 1], GAUSS_NODES.map(|g| a + (b - a) * g))
        },
        clamp,
    )?;
    Ok((fit, index))
}

/// A run's spline: through the keyframes alone, or refitted with inner knots (`index[j]`: the
/// run's keyframe `j`'s breakpoint).
enum Fitted {
    Keyframes(QuarticSpline<7>),
    Refit(QuarticSpline<7>, Vec<usize>),
}

impl Fitted {
    /// `[p', p'', p''']` at the run's keyframe `j`.
    fn derivatives_at_keyframe(&self, j: usize) -> [[f64; 7]; 3] {
        match self {
            Fitted::Keyframes(s) => s.derivatives_at_break(j),
            Fitted::Refit(s, index) => s.derivatives_at_break(index[j]),
        }
    }
}

/// How much the deviations `d_k = p - r` of the spline from its reference at the segments'
/// midpoints alternate from segment to segment: `sum <d_k, d_(k+1)> / sum |d_k|^2` over the run
/// (the orientation part as it is, the centre part over `extent`). Near -1 the deviation is the
/// undamped mode `c_j = (-1)^j` ([`data_with_inner_knots`]), which inner knots remove.
fn alternation(s: &QuarticSpline<7>, refs: &[[[f64; 7]; 5]], extent: f64) -> f64 {
    let d: Vec<[f64; 7]> = (1..=s.segments())
        .map(|k| {
            let (a, b) = s.segment_span(k);
            let (p, r) = (s.value_on(k, 0.5 * (a + b)), refs[k - 1][2]);
            core::array::from_fn(|i| (p[i] - r[i]) / if i < 4 { 1.0 } else { extent })
        })
        .collect();
    let dot = |x: &[f64; 7], y: &[f64; 7]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    let num: f64 = d.windows(2).map(|w| dot(&w[0], &w[1])).sum();
    let den: f64 = d.iter().map(|x| dot(x, x)).sum();
    if den > 0.0 { num / den } else { 0.0 }
}

/// Whether segment `k`'s rotation data from the spline are general
/// ([`crate::special::is_general`]): a segment of a turn about one axis keeps its one piece (the
/// planar construction takes any data in the plane, and the motion keeps inner knots only on
/// general segments, `Prepared::insert_inner_knots`).
fn general(s: &QuarticSpline<7>, k: usize) -> bool {
    let rotation = |v: [f64; 7]| DVec4::new(v[0], v[1], v[2], v[3]);
    let (a, b) = (s.jet_at_break(k - 1), s.jet_at_break(k));
    let d = crate::segment::SegmentData::from_rotation_data(
        [rotation(a[0]), rotation(b[0])],
        [[1, 2, 3].map(|i| rotation(a[i])), [1, 2, 3].map(|i| rotation(b[i]))],
    );
    crate::special::is_general(&d)
}

/// The smallest `|p|^2` of a run's spline through the keyframes alone below which the run gets
/// inner knots ([`data_with_inner_knots`]) whatever its alternation: a spline that leaves the
/// unit sphere that far between keyframes (a chord of a 106° turn has `|p|^2 = 0.8` at its
/// middle; the construction reproduces `p`, and the body then turns fast where `|p|` is small)
/// follows three free coefficients, not its reference. Measured on the 20 random undersampled
/// motions of `examples/default_mode.rs` (spacing up to 1.1, turns of up to 4 rad per unit): the
/// 9 that it splits (|p|^2 down to 0.36 before, 0.93 after) come 1.0 to 5.2 times closer to
/// the motion (largest error 2.8 rad -> 0.99 at worst), the largest angular speed 0.9 to 3 times
/// lower; at 0.5 only 2 of them split. Smooth dense data stay far above it (`|p|^2 >= 0.999`).
pub const WILD_NORM: f64 = 0.8;

/// Whether segment `k` of the spline through the run's points `pts` (it interpolates them at
/// its breakpoints) comes near the origin: `|p|^2 <` [`WILD_NORM`] at one of 17 points. The
/// segment's derivatives at its left breakpoint by [`QuarticSpline::derivatives_at_break`] (a
/// tenth of a general evaluation), its values the points.
///
/// First a test that needs no evaluation ([`far_from_origin`]): where the segment's B-spline
/// coefficients all lie beyond `sqrt(WILD_NORM)` along one direction, so does the whole segment,
/// and the 17 points cannot fall below the bound (the verdict is the same; on smooth data the
/// test decides nearly every segment).
///
/// The quartic of `norm_on_quartic` differs from the segment by at most `2 r_(k-1) + r_k` (its
/// value at the left breakpoint and its quartic coefficient come from the points), `r_i = |P_i -
/// p(t_i)|` the interpolation residuals (below `1e-13` in practice, but measured: `residuals`,
/// `r_i` from segment `i + 1`, the last from segment `N`; the two sides agree to rounding,
/// which [`HULL_MARGIN`] covers).
fn wild(s: &QuarticSpline<7>, pts: &[[f64; 7]], k: usize, residuals: [f64; 2]) -> bool {
    let (a, b) = s.segment_span(k);
    let slack = 2.0 * residuals[0] + residuals[1];
    if far_from_origin(s.span_coefficients(k), &pts[k - 1], &pts[k], slack) {
        return false;
    }
    let d = s.derivatives_at_break(k - 1);
    let four = |v: &[f64; 7]| [v[0], v[1], v[2], v[3]];
    !(norm_on_quartic(four(&pts[k - 1]), [four(&d[0]), four(&d[1]), four(&d[2])], four(&pts[k]), b - a) >= WILD_NORM)
}

/// Whether any segment of the spline through the run's points `pts` is [`wild`]: each
/// interpolation residual `r_i` computed once, for the two segments that share it.
fn any_wild(s: &QuarticSpline<7>, pts: &[[f64; 7]]) -> bool {
    let n = s.segments();
    let residual = |i: usize| {
        let (l, x) = if i < n { (i + 1, s.segment_span(i + 1).0) } else { (n, s.segment_span(n).1) };
        let v = s.value_on(l, x);
        (0..4).map(|d| (v[d] - pts[i][d]) * (v[d] - pts[i][d])).sum::<f64>().sqrt()
    };
    let mut left = residual(0);
    for k in 1..=n {
        let right = residual(k);
        if wild(s, pts, k, [left, right]) {
            return true;
        }
        left = right;
    }
    false
}

/// The margin by which [`far_from_origin`]'s bound must clear [`WILD_NORM`]: the 17 points of
/// [`norm_on_quartic`] are computed from the segment's derivatives, not from its coefficients, and
/// differ from the segment by their rounding (a few units of `1e-16` at the magnitudes of unit
/// quaternions) and by the interpolation residual at the right breakpoint (below `1e-13`).
const HULL_MARGIN: f64 = 1e-9;

/// Whether the orientation part of a segment, and every curve within `slack` of it, provably
/// stays outside the ball `|p|^2 <` [`WILD_NORM`] (with [`HULL_MARGIN`]): with `n` the unit
/// direction of `p_0 + p_1` (the segment's end points), every coefficient `c` has `n . c >= d`
/// with `(d - slack)^2 >= WILD_NORM + HULL_MARGIN`, `d > slack`. The segment is a convex
/// combination of its coefficients, so `n . p >= d` on it and `|p| >= d`. False (undecided)
/// where the data are not finite.
fn far_from_origin(coef: &[[f64; 7]], p0: &[f64; 7], p1: &[f64; 7], slack: f64) -> bool {
    let m: [f64; 4] = core::array::from_fn(|i| p0[i] + p1[i]);
    let len = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2] + m[3] * m[3]).sqrt();
    if !(len > 0.0) {
        return false;
    }
    let d = coef
        .iter()
        .map(|c| (c[0] * m[0] + c[1] * m[1] + c[2] * m[2] + c[3] * m[3]) / len)
        .fold(f64::INFINITY, |a, x| if x < a || x.is_nan() { x } else { a });
    let d = d - slack;
    d > 0.0 && d * d >= WILD_NORM + HULL_MARGIN
}

/// The smallest `|p|^2` of the orientation part (the first four components) of segment `k` of
/// the spline, at 17 equally spaced points (NaN where the spline is not finite)
/// ([`norm_on_quartic`] from its jet at the left breakpoint and its value at the right one).
pub(crate) fn smallest_norm<const D: usize>(s: &QuarticSpline<D>, k: usize) -> f64 {
    let (a, b) = s.segment_span(k);
    let [p0, p1, p2, p3] = s.jet_on(k, a);
    let end = s.jet_on(k, b)[0];
    let four = |v: &[f64; D]| [v[0], v[1], v[2], v[3]];
    norm_on_quartic(four(&p0), [four(&p1), four(&p2), four(&p3)], four(&end), b - a)
}

/// The smallest `|p|^2` at 17 equally spaced points of the quartic on `[a, a + h]` with
/// `p(a) = p0`, `[p', p'', p''']` there `d`, and `p(a + h) = end`: its coefficients in powers of
/// `x - a` (`p0, p', p''/2, p'''/6` and the fifth from `end`), by Horner's rule. NaN where the
/// data are not finite.
fn norm_on_quartic(p0: [f64; 4], d: [[f64; 4]; 3], end: [f64; 4], h: f64) -> f64 {
    let c: [[f64; 4]; 5] = core::array::from_fn(|i| {
        core::array::from_fn(|k| match i {
            0 => p0[k],
            1 => d[0][k],
            2 => d[1][k] / 2.0,
            3 => d[2][k] / 6.0,
            _ => (end[k] - (p0[k] + h * (d[0][k] + h * (d[1][k] / 2.0 + h * d[2][k] / 6.0)))) / (h * h * h * h),
        })
    });
    (0..=16)
        .map(|i| {
            let x = h * i as f64 / 16.0;
            let p: [f64; 4] =
                core::array::from_fn(|k| c[0][k] + x * (c[1][k] + x * (c[2][k] + x * (c[3][k] + x * c[4][k]))));
            p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]
        })
        .fold(f64::INFINITY, |m, x| if x < m || x.is_nan() { x } else { m })
}

/// Whether segment `k` of the spline strays from its reference `r` (at the Gauss nodes) by more
/// than [`SPLIT_DISTANCE`] (the orientation: `|p / |p| - r|`; the centre: over `extent`).
fn strays(s: &QuarticSpline<7>, k: usize, r: &[[f64; 7]; 5], extent: f64) -> bool {
    let (a, b) = s.segment_span(k);
    GAUSS_NODES.iter().zip(r).any(|(&g, r)| {
        let p = s.value_on(k, a + (b - a) * g);
        let pq = DVec4::new(p[0], p[1], p[2], p[3]);
        let rq = DVec4::new(r[0], r[1], r[2], r[3]);
        let dq = (pq / pq.length() - rq).length();
        let dc = DVec3::new(p[4] - r[4], p[5] - r[5], p[6] - r[6]).length() / extent;
        !(dq.max(dc) <= SPLIT_DISTANCE)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logmap::log;

    /// Against scipy 1.17's `CubicSpline(t, x, bc_type='natural')` on irregular points (the
    /// values printed by it to 17 digits), in each of the three components.
    #[test]
    fn natural_spline_matches_scipy() {
        let t = [0.0, 0.7, 1.9, 2.4, 3.6, 4.1];
        let x = [0.3, -0.2, 0.9, 0.4, 1.3, 0.1];
        let want =
            [0.17766812726811873, 0.05891475497107893, 0.8172504994730805, 0.38981632051285675, 0.40358088276586335];
        let spline = NaturalSpline::new(&t, (0, 5), |j| DVec3::new(x[j], -2.0 * x[j], 0.5 * x[j]));
        let got = [0.1, 1.0, 2.0, 2.45, 4.0].map(|y| spline.at(y));
        for (g, w) in got.iter().zip(want) {
            for (c, f) in [(g.x, 1.0), (g.y, -2.0), (g.z, 0.5)] {
                assert!((c - f * w).abs() <= 1e-14, "{c} against {}", f * w);
            }
        }
        // Three points: the middle second derivative -3 for (0, 0), (1, 1), (2, 0).
        let three = NaturalSpline::new(&[0.0, 1.0, 2.0], (0, 2), |j| DVec3::splat([0.0, 1.0, 0.0][j]));
        let s = [0.5, 1.0, 1.5, 0.0, 2.0].map(|y| three.at(y));
        assert!((s[0].x - 0.6875).abs() < 1e-15 && (s[1].x - 1.0).abs() < 1e-15 && (s[2].x - 0.6875).abs() < 1e-15);
        assert!(s[3].x.abs() < 1e-15 && s[4].x.abs() < 1e-15);
    }

    #[test]
    fn windows_are_centred_on_the_segment_and_stay_in_the_run() {
        assert_eq!(window(4, (0, 9), |_| true), (1, 6));
        assert_eq!(window(1, (0, 9), |_| true), (0, 5));
        assert_eq!(window(9, (0, 9), |_| true), (4, 9));
        assert_eq!(window(4, (2, 5), |_| true), (2, 5));
        assert_eq!(window(4, (0, 9), |j| j >= 3), (3, 8));
    }

    /// The window of the reference rotation is the one its growth gives with the angle test
    /// (the guess taken when it passes, module-internal shortcut), on motions with large steps.
    #[test]
    fn rotation_windows_are_those_of_the_angle_test() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut tested = 0;
        for _ in 0..600 {
            let n = 3 + (rnd() * 20.0) as usize;
            let step = 0.5 + 2.5 * rnd();
            let mut q: Vec<DVec4> = Vec::with_capacity(n);
            let mut v = DVec3::ZERO;
            for _ in 0..n {
                v += DVec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * step;
                let e = exp(v * 0.5);
                q.push(if q.last().is_some_and(|p: &DVec4| p.dot(e) < 0.0) { -e } else { e });
            }
            let run = (0, n - 1);
            for k in 1..n {
                let l = k;
                let r = RotationWindow::new(&q, run, k);
                let c = conj((q[l - 1] + q[l]).normalize());
                let want = window(l, run, |j| series_log(mul(c, q[j])).length() <= MAX_HALF_ANGLE);
                assert_eq!(r.window, want);
                for j in want.0..=want.1 {
                    assert_eq!(r.logs[j - want.0], series_log(mul(c, q[j])));
                }
                tested += usize::from(want != window(l, run, |_| true));
            }
        }
        assert!(tested > 100, "{tested} windows cut by the angle test");
    }

    #[test]
    fn series_angle_is_atan2() {
        // Over the whole first quadrant (the series below 45 degrees, atan2 above), on the unit
        // circle and off it (the logarithms' quaternions are unit to rounding only).
        let mut worst: f64 = 0.0;
        for i in 0..=20_000 {
            let a = core::f64::consts::FRAC_PI_2 * i as f64 / 20_000.0;
            for r in [1.0, 1.0 + 3e-16, 0.75, 1e-3] {
                let (s, w) = (r * a.sin(), r * a.cos());
                let want = s.atan2(w);
                let got = series_angle(s, w);
                if want > 0.0 {
                    worst = worst.max((got - want).abs() / want);
                } else {
                    assert_eq!(got, want);
                }
            }
        }
        assert!(worst <= 4.0 * f64::EPSILON, "largest relative difference {worst:e}");
        for (s, w) in [(0.0, 1.0), (0.0, -1.0), (1.0, 0.0), (1.0, -1.0), (f64::NAN, 1.0), (1.0, f64::NAN)] {
            let (a, b) = (series_angle(s, w), s.atan2(w));
            assert!(a == b || (a.is_nan() && b.is_nan()), "({s}, {w}): {a} against {b}");
        }
        let q = DVec4::new(0.8, 0.36, -0.48, 0.0);
        assert!((series_log(q) - log(q)).length() <= 4e-16);
    }

    #[test]
    fn series_exp_is_exp() {
        let mut worst: f64 = 0.0;
        for i in 0..20_000 {
            let x = i as f64 * 0.618_033_988_749_895;
            let dir = DVec3::new(x.sin(), (1.7 * x).cos(), (2.3 * x).sin() - 0.2).normalize();
            let v = dir * (1.5 * ((x * 0.1).fract()));
            worst = worst.max((series_exp(v) - exp(v)).abs().max_element());
        }
        assert!(worst <= 4e-16, "{worst:e}");
        let far = DVec3::new(1.0, 1.2, 0.7);
        assert_eq!(series_exp(far), exp(far));
        let five = [DVec3::new(0.1, -0.2, 0.3), DVec3::ZERO, DVec3::new(1.0, 0.5, -0.4), far * 0.5, DVec3::X * 1.49];
        assert_eq!(series_exp5(five), five.map(series_exp));
        let with_far = [five[0], five[1], far, five[3], five[4]];
        assert_eq!(series_exp5(with_far), with_far.map(series_exp));
    }

    #[test]
    fn runs_split_at_rests() {
        assert_eq!(runs(6, |j| j == 3), vec![(0, 2), (3, 5)]);
        assert_eq!(runs(4, |j| j == 1), vec![(1, 3)]);
        assert_eq!(runs(3, |_| false), vec![(0, 2)]);
    }

    /// Data of a smooth motion: a body tumbling about a moving axis, 17 keyframes. The
    /// estimated data are those of a spline within `1e-5` of the motion, and each segment's
    /// data are those of one quartic: the spline's own derivatives match from both sides.
    #[test]
    fn data_of_a_tumble_follow_the_motion() {
        let at = |s: f64| {
            let v = DVec3::new(0.7 * s, 0.3 * (1.3 * s).sin(), 0.2 * s * s);
            exp(v)
        };
        let t: Vec<f64> = (0..17).map(|i| i as f64 * 0.25).collect();
        let mut q: Vec<DVec4> = t.iter().map(|&s| at(s)).collect();
        for i in 1..q.len() {
            if q[i].dot(q[i - 1]) < 0.0 {
                q[i] = -q[i];
            }
        }
        let d = rotation_data(&t, &q, &[false; 17]);
        let e = 1e-5;
        for i in 1..16 {
            let [u, ..] = d[i].unwrap();
            // U is the derivative of a curve through the keyframes close to the motion:
            // compare the tangential part with the motion's derivative.
            let du = (at(t[i] + e) - at(t[i] - e)) / (2.0 * e);
            let sign = if at(t[i]).dot(q[i]) < 0.0 { -1.0 } else { 1.0 };
            let tangential = u - q[i] * u.dot(q[i]);
            // Interior keyframes have full windows; the last ones, where the motion turns
            // fastest, one-sided and shorter ones.
            let bound = if (3..=12).contains(&i) { 1e-4 } else { 2e-3 };
            let e = (tangential - du * sign).length();
            assert!(e < bound, "keyframe {i}: {e}");
        }
    }
}
