//! Derivative data from poses alone, in the log map, aware of rests and single-axis turns.
//!
//! The default estimator ([`crate::project::Estimator::LogMap`]). For keyframe `i` the
//! orientations of a window around it are written as `Q_j = Q_i exp(v_j)` with `v_j` the pure
//! quaternion of half the rotation vector of `conj(Q_i) Q_j` (principal logarithm, `|v_j| < π`),
//! and one polynomial `v(t)` of degree at most 4 is interpolated through `(t_j, v_j)`; then
//! `Q(t) = Q_i exp(v(t))` with `v(t_i) = 0` gives, from `exp(v) = 1 + v + v^2/2 + v^3/6 + ..`,
//!
//! - `U_i = Q_i v'`,
//! - `U_i^[2] = Q_i (v'' + v'^2)`,
//! - `U_i^[3] = Q_i (v''' + 3/2 (v'' v' + v' v'') + v'^3)` (quaternion products).
//!
//! Centres are estimated the same way with `C_j` in place of `v_j` (no map needed). Properties
//! that the paper's local estimator ([`crate::estimate`]) lacks:
//!
//! - **Exact on constant-speed turns** (and on any turn about a fixed axis whose angle is a
//!   polynomial of degree ≤ 4 in time): the `v_j` are then multiples of one axis, linear in `t`.
//!   For such motions every datum lies in the plane of the orientations, so the segments are
//!   [planar](crate::special); an interpolant of the quaternion components would leave that plane
//!   only through the normalisation, but would not be exact.
//! - **Rests.** Where two consecutive orientations are equal
//!   ([`crate::special::equal_orientations`]) the body is at rest: both keyframes get zero
//!   rotation data, and no window crosses them; a window that ends at a rest keyframe also
//!   interpolates `v' = 0` there, so the motion slows down into the rest. The same holds for
//!   centres that do not move between two keyframes.
//! - **Three keyframes are not covered.** Whatever the reference keyframe, `Q_m exp(v(t))` with
//!   `v(t)` in the span of the logarithms of two rotations stays in the 3-space spanned by the three
//!   orientations, so the frame (6) is singular: a construction for data in a 3-space (the
//!   analogue of the planar one) is still to be derived.
//!
//! Windows: five keyframes centred on `i`, as in the paper's Example 4 (fewer at the ends of the
//! motion or of a run between
//! rests, and fewer where a keyframe would be more than `0.9 π` of half-angle from `Q_i`, where the
//! logarithm is no longer smooth). The parameters `t_j` are the data parameter
//! ([`crate::prepare`]). (Seven keyframes, degree 6, measured a smaller median error on the
//! random motions of `tests/motion.rs`, 2.96e-2 against 3.16e-2 rad, but left one of their
//! segments without a reliable root; the paper's local estimator gives 3.81e-2 there.) A pinned
//! `U_i` is interpolated as the derivative `v'(t_i) =
//! conj(Q_i) U_i` at the centre of its own window.

use crate::estimate::taylor_at_zero;
use crate::quat::{conj, mul};
use glam::{DVec3, DVec4};

/// The largest window.
pub const WINDOW: usize = 5;

/// Half-angles of `conj(Q_i) Q_j` beyond this end a window.
const MAX_HALF_ANGLE: f64 = 0.9 * core::f64::consts::PI;

/// The principal logarithm of a unit quaternion: the pure quaternion `v` with `exp(v) = q`,
/// `|v|` in `[0, π]`, as a 3-vector.
pub fn log(q: DVec4) -> DVec3 {
    let v = DVec3::new(q.y, q.z, q.w);
    let s = v.length();
    if s == 0.0 {
        return DVec3::ZERO;
    }
    v * (s.atan2(q.x) / s)
}

/// The exponential of the pure quaternion `v` (a 3-vector): `(cos |v|, sin |v| / |v| v)`, the
/// inverse of [`log`] for `|v| < π`.
pub fn exp(v: DVec3) -> DVec4 {
    let a = v.length();
    if a == 0.0 {
        return DVec4::new(1.0, 0.0, 0.0, 0.0);
    }
    let s = a.sin() / a;
    DVec4::new(a.cos(), v.x * s, v.y * s, v.z * s)
}

fn pure(v: DVec3) -> DVec4 {
    DVec4::new(0.0, v.x, v.y, v.z)
}

/// `[U, U^[2], U^[3]]` at `Q_i` from `v', v'', v'''` (module documentation).
pub fn rotation_jet(qi: DVec4, d: [DVec3; 3]) -> [DVec4; 3] {
    let [a, b, c] = d.map(pure);
    let aa = mul(a, a);
    let e1 = a;
    let e2 = b + aa;
    let e3 = c + (mul(b, a) + mul(a, b)) * 1.5 + mul(aa, a);
    [e1, e2, e3].map(|e| mul(qi, e))
}

/// Which keyframes are at rest: `rest[i]` when keyframe `i` equals a neighbour (`same(j)`
/// says whether keyframes `j - 1` and `j` are equal).
pub fn rests(n: usize, same: impl Fn(usize) -> bool) -> Vec<bool> {
    let pair: Vec<bool> = (0..n).map(|j| j > 0 && same(j)).collect();
    (0..n).map(|i| pair[i] || (i + 1 < n && pair[i + 1])).collect()
}

/// The window of keyframe `i` (not at rest): at most [`WINDOW`] keyframes centred on `i`, not
/// past a rest keyframe (which it may include as its end), and only keyframes `j` with
/// `ok(j)`.
fn window(i: usize, n: usize, rest: &[bool], ok: impl Fn(usize) -> bool) -> (usize, usize) {
    let (mut a, mut b) = (i, i);
    let half = WINDOW / 2;
    // Grow symmetrically, then on the side that still can.
    loop {
        let can_left = a > 0 && !rest[a] && ok(a - 1);
        let can_right = b + 1 < n && !rest[b] && ok(b + 1);
        let len = b - a + 1;
        if len >= WINDOW || !(can_left || can_right) {
            break;
        }
        let want_left = can_left && (i - a < half || !can_right);
        let want_right = can_right && (b - i < half || !can_left);
        if want_left {
            a -= 1;
        }
        if want_right && b - a + 1 < WINDOW {
            b += 1;
        }
        if !want_left && !want_right {
            break;
        }
    }
    (a, b)
}

/// Taylor coefficients `[x, x', x''/2, x'''/6]` at `t[i]` of the polynomial through `(t_j, x_j)`
/// for `j` in `a..=b`, with `x' = 0` at the window's ends that are rest keyframes and `x'(t_i) = di` when given.
fn jet<P: crate::bezier::Point>(
    t: &[f64],
    x: impl Fn(usize) -> P,
    (a, b): (usize, usize),
    i: usize,
    rest: &[bool],
    di: Option<P>,
    zero: P,
) -> [P; 4] {
    if a == b {
        return [x(i), zero, zero, zero];
    }
    let h = t[b] - t[a];
    let mut z = Vec::with_capacity(2 * (b - a + 1));
    let mut d = Vec::with_capacity(2 * (b - a + 1));
    for j in a..=b {
        let s = (t[j] - t[i]) / h;
        z.push(s);
        d.push(x(j));
        let derivative =
            if j == i { di.map(|v| v * h) } else { None }.or((rest[j] && j.abs_diff(i) == 1).then_some(zero));
        if let Some(v) = derivative {
            z.push(s);
            d.push(v);
        }
    }
    let c: [P; 4] = taylor_at_zero(&z, &d);
    [c[0], c[1] * (1.0 / h), c[2] * (1.0 / (h * h)), c[3] * (1.0 / (h * h * h))]
}

/// Truncated Taylor series `[c0, c1, c2, c3]` of a scalar function of `t` about a point.
type Jet = [f64; 4];

fn jet_mul(a: Jet, b: Jet) -> Jet {
    [
        a[0] * b[0],
        a[0] * b[1] + a[1] * b[0],
        a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
        a[0] * b[3] + a[1] * b[2] + a[2] * b[1] + a[3] * b[0],
    ]
}

/// `g(s(t))` from `g, g', g'', g'''` at `s_0 = s[0]`: with `d = s - s_0`,
/// `g(s) = g + g' d + g'' d^2 / 2 + g''' d^3 / 6`, `d^2 = s1^2 t^2 + 2 s1 s2 t^3`, `d^3 = s1^3 t^3`.
fn jet_compose(g: [f64; 4], s: Jet) -> Jet {
    let [_, s1, s2, s3] = s;
    [g[0], g[1] * s1, g[1] * s2 + 0.5 * g[2] * s1 * s1, g[1] * s3 + g[2] * s1 * s2 + g[3] * s1 * s1 * s1 / 6.0]
}

/// `[f, f', f'', f''']` at `s >= 0` of `f(s) = cos(sqrt s)` (`sine` false) or
/// `sin(sqrt s) / sqrt s` (`sine` true), from their power series `sum (-1)^k s^k / (2k)!` and
/// `sum (-1)^k s^k / (2k+1)!`, 30 terms: the half-angles here are below `0.9 π` (`s < 8`), where
/// the last terms are below `1e-24` and the largest about 3, so the sums are accurate to a few
/// units of `1e-16`; the series need no special case at `s = 0`.
fn cos_sinc_sqrt(s: f64, sine: bool) -> [f64; 4] {
    let table = if sine { &SINC_SQRT_SERIES } else { &COS_SQRT_SERIES };
    core::array::from_fn(|m| {
        let mut acc = 0.0;
        for k in (m..SERIES_TERMS).rev() {
            acc = acc * s + table[m][k];
        }
        acc
    })
}

/// The number of terms of the series of [`cos_sinc_sqrt`].
const SERIES_TERMS: usize = 30;

/// The coefficients of [`cos_sinc_sqrt`]'s Horner sums, formed at compile time as they were
/// formed at every call before (the same floating-point operations, so the same values): the
/// series' `c_k = (-1)^k / (2k + sine)!`, and for the derivative of order `m` the products
/// `c_k k (k - 1) .. (k - m + 1)` (`f^(m)(s) = sum_{k >= m} c_k k (k - 1) .. (k - m + 1)
/// s^(k - m)`).
const fn series_table(sine: bool) -> [[f64; SERIES_TERMS]; 4] {
    let mut c = [0.0; SERIES_TERMS];
    let mut fact = 1.0;
    let first = if sine { 1.0 } else { 0.0 };
    let mut k = 0;
    while k < SERIES_TERMS {
        if k > 0 {
            let a = (2 * k) as f64 + first;
            fact *= (a - 1.0) * a;
        }
        c[k] = (if k % 2 == 0 { 1.0 } else { -1.0 }) / fact;
        k += 1;
    }
    let mut out = [[0.0; SERIES_TERMS]; 4];
    let mut m = 0;
    while m < 4 {
        let mut k = m;
        while k < SERIES_TERMS {
            let mut falling = 1.0;
            let mut r = 0;
            while r < m {
                falling *= (k - r) as f64;
                r += 1;
            }
            out[m][k] = c[k] * falling;
            k += 1;
        }
        m += 1;
    }
    out
}
const COS_SQRT_SERIES: [[f64; SERIES_TERMS]; 4] = series_table(false);
const SINC_SQRT_SERIES: [[f64; SERIES_TERMS]; 4] = series_table(true);

/// The Taylor coefficients of `exp(v(t))` (a unit quaternion) from those of the pure quaternion
/// `v` (as 3-vectors): `exp(v) = (cos |v|, sin |v| / |v| v)`.
fn exp_jet(v: [DVec3; 4]) -> [DVec4; 4] {
    let comp = |k: usize| -> Jet { [v[0][k], v[1][k], v[2][k], v[3][k]] };
    let (x, y, z) = (comp(0), comp(1), comp(2));
    let sq = [jet_mul(x, x), jet_mul(y, y), jet_mul(z, z)];
    let s: Jet = core::array::from_fn(|i| sq[0][i] + sq[1][i] + sq[2][i]);
    let c = jet_compose(cos_sinc_sqrt(s[0], false), s);
    let sc = jet_compose(cos_sinc_sqrt(s[0], true), s);
    let (ex, ey, ez) = (jet_mul(sc, x), jet_mul(sc, y), jet_mul(sc, z));
    core::array::from_fn(|i| DVec4::new(c[i], ex[i], ey[i], ez[i]))
}

/// `U_i, U_i^[2], U_i^[3]` of every keyframe from unit, sign-aligned orientations `q` at
/// parameters `t`; `given_u[i]` is a pinned `U_i` (normalised and sign-aligned like `q`).
/// Keyframes at rest get zeros.
pub fn rotation_data(t: &[f64], q: &[DVec4], given_u: &[Option<DVec4>]) -> Vec<[DVec4; 3]> {
    rotation_data_where(t, q, given_u, |_| true)
}

/// [`rotation_data`] at the keyframes `want` selects, zeros elsewhere.
pub fn rotation_data_where(
    t: &[f64],
    q: &[DVec4],
    given_u: &[Option<DVec4>],
    want: impl Fn(usize) -> bool,
) -> Vec<[DVec4; 3]> {
    let n = q.len();
    let rest = rests(n, |j| crate::special::equal_orientations(q[j - 1], q[j]));
    (0..n)
        .map(|i| {
            if rest[i] || !want(i) {
                return [DVec4::ZERO; 3];
            }
            let qi_inv = conj(q[i]);
            let win = window(i, n, &rest, |j| log(mul(qi_inv, q[j])).length() < MAX_HALF_ANGLE);
            // The logarithms are taken relative to the window's middle keyframe m. At the ends of
            // the motion that is not i itself, and the data there leave the span of the
            // orientations: relative to each keyframe itself, the data of three keyframes lie in
            // the span of their orientations and (6) fails.
            let m = (win.0 + win.1) / 2;
            let qm_inv = conj(q[m]);
            let di = given_u[i].filter(|_| m == i).map(|u| {
                let p = mul(qi_inv, u);
                DVec3::new(p.y, p.z, p.w)
            });
            let v = jet(t, |j| log(mul(qm_inv, q[j])), win, i, &rest, di, DVec3::ZERO);
            let e = exp_jet(v);
            // Q(t) = Q_m exp(v(t)); the derivatives are k! times the Taylor coefficients.
            [mul(q[m], e[1]), mul(q[m], e[2]) * 2.0, mul(q[m], e[3]) * 6.0]
        })
        .collect()
}

/// `f_i, f_i^[2], f_i^[3]` of every keyframe from the centres `c` at parameters `t`; keyframes
/// where the centre rests get zeros.
pub fn centre_data(t: &[f64], c: &[DVec3], given_f: &[Option<DVec3>]) -> Vec<[DVec3; 3]> {
    let n = c.len();
    let scale = c.iter().fold(0.0f64, |m, p| m.max(p.abs().max_element())).max(1.0);
    let rest = rests(n, |j| (c[j] - c[j - 1]).abs().max_element() <= 1e-12 * scale);
    (0..n)
        .map(|i| {
            if rest[i] {
                return [DVec3::ZERO; 3];
            }
            let win = window(i, n, &rest, |_| true);
            let d = jet(t, |j| c[j], win, i, &rest, given_f[i], DVec3::ZERO);
            [d[1], d[2] * 2.0, d[3] * 6.0]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_jet_matches_the_jet_at_zero_and_differences_elsewhere() {
        let a = [DVec3::new(0.1, -0.2, 0.3), DVec3::new(0.4, 0.1, -0.2), DVec3::new(-0.3, 0.2, 0.1)];
        let z = exp_jet([DVec3::ZERO, a[0], a[1] * 0.5, a[2] * (1.0 / 6.0)]);
        let r = rotation_jet(DVec4::new(1.0, 0.0, 0.0, 0.0), a);
        for k in 0..3 {
            let f = [1.0, 2.0, 6.0][k];
            assert!((z[k + 1] * f - r[k]).length() < 1e-15, "{k}");
        }
        let v0 = DVec3::new(1.1, -0.7, 0.9);
        let v = |t: f64| v0 + a[0] * t + a[1] * (t * t) + a[2] * (t * t * t);
        let j = exp_jet([v0, a[0], a[1], a[2]]);
        let h = 1e-3;
        let e = |t: f64| exp(v(t));
        let d1 = (e(h) - e(-h)) / (2.0 * h);
        let d2 = (e(h) - e(0.0) * 2.0 + e(-h)) / (h * h);
        let d3 = (e(2.0 * h) - e(h) * 2.0 + e(-h) * 2.0 - e(-2.0 * h)) / (2.0 * h * h * h);
        assert!((j[0] - e(0.0)).length() < 1e-15);
        assert!((j[1] - d1).length() < 1e-5, "{}", j[1] - d1);
        assert!((j[2] * 2.0 - d2).length() < 1e-5, "{}", j[2] * 2.0 - d2);
        assert!((j[3] * 6.0 - d3).length() < 1e-4, "{}", j[3] * 6.0 - d3);
    }

    #[test]
    fn log_inverts_exp() {
        for v in [DVec3::new(0.3, -0.2, 0.1), DVec3::new(0.0, 0.0, 2.9), DVec3::ZERO] {
            assert!((log(exp(v)) - v).length() < 1e-14, "{v}");
        }
    }

    #[test]
    fn windows_stop_at_rests_and_ends() {
        let rest = [false, false, true, true, false, false, false, false, false, false];
        assert_eq!(window(0, 10, &rest, |_| true), (0, 2));
        assert_eq!(window(1, 10, &rest, |_| true), (0, 2));
        assert_eq!(window(4, 10, &rest, |_| true), (3, 7));
        assert_eq!(window(6, 10, &rest, |_| true), (4, 8));
        assert_eq!(window(9, 10, &rest, |_| true), (5, 9));
        let none = [false; 10];
        assert_eq!(window(5, 10, &none, |_| true), (3, 7));
        assert_eq!(window(5, 10, &none, |j| j >= 4), (4, 8));
    }

    #[test]
    fn constant_speed_turn_is_exact() {
        // 90 degrees a second about a tilted axis, keyframes a second apart.
        let n = DVec3::new(1.0, 2.0, 2.0) / 3.0;
        let w = core::f64::consts::FRAC_PI_4; // half-angle rate
        let qs = DVec4::new(0.5, 0.5, 0.5, 0.5);
        let at = |s: f64| mul(exp(n * (w * s)), qs);
        let t: Vec<f64> = (0..9).map(f64::from).collect();
        let q: Vec<DVec4> = t.iter().map(|&s| at(s)).collect();
        let d = rotation_data(&t, &q, &[None; 9]);
        for (i, &s) in t.iter().enumerate() {
            // Exact: U = (w n) Q, U2 = (w n)^2 Q, U3 = (w n)^3 Q.
            let a = pure(n * w);
            let want = [mul(a, at(s)), mul(mul(a, a), at(s)), mul(mul(mul(a, a), a), at(s))];
            for k in 0..3 {
                assert!((d[i][k] - want[k]).length() < 1e-12, "keyframe {i} order {}: {}", k + 1, d[i][k] - want[k]);
            }
        }
    }

    #[test]
    fn rests_get_zero_data_and_neighbours_slow_down() {
        let n = DVec3::Z;
        let q: Vec<DVec4> = [0.0, 0.4, 0.8, 0.8, 1.2, 1.6].iter().map(|&a| exp(n * a)).collect();
        let t: Vec<f64> = (0..6).map(f64::from).collect();
        let d = rotation_data(&t, &q, &[None; 6]);
        assert_eq!(d[2], [DVec4::ZERO; 3]);
        assert_eq!(d[3], [DVec4::ZERO; 3]);
        for i in [0, 1, 4, 5] {
            // In the plane of the orientations (about z): components 1 and 2 vanish.
            for x in d[i] {
                assert!(x.y.abs() < 1e-15 && x.z.abs() < 1e-15, "{i}: {x}");
            }
        }
    }
}
