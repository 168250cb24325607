//! Time: the map from playback time (seconds) to the spline parameter.
//!
//! Derivative data refer to the *data parameter* `s` (the keyframe times, or the centripetal
//! parameter, see [`crate::prepare`]). The interpolant of segment `l` traverses the data with the
//! reparameterisation `s = sigma(t)` of (3): `sigma(j) = s_{l-1+j}` and
//! `sigma^(k)(j) = phi_{j,k}` for `k = 1, 2, 3`. We take for `sigma` the polynomial of degree 7
//! with exactly these eight values (Bernstein form, as for `w` in [`crate::translation`]). When it
//! is increasing, the motion as a function of `s` has the derivatives of the data at every
//! keyframe: it is C^3 in time across the knots, as far as the data are consistent, not merely
//! G^3 — jerk is continuous. When that polynomial is not monotone (inconsistent data: the `phi`
//! disagree with the spacing of the keyframes) we fall back to the cubic with the end
//! derivatives `phi_{j,1}` limited by the rule of Fritsch and Carlson (C^1), and if even that is
//! not monotone, to the linear map. Playback time is an affine function of `s` (the identity when
//! the project gives times). Every segment records which map it uses.

use serde::Serialize;

/// Which map a segment uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimeMapKind {
    /// Degree 7, matching `phi_{j,1..3}`: C^3 across knots.
    C3,
    /// Cubic with limited end slopes: C^1 where the slopes were not limited.
    C1,
    /// Linear.
    Linear,
}

/// `sigma : [0, 1] -> [s0, s1]` of one segment, increasing.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimeMap {
    /// Bernstein coefficients (degree 7; lower degrees elevated).
    pub bezier: [f64; 8],
    /// Which rule produced it.
    pub kind: TimeMapKind,
    /// What [`TimeMap::invert`] needs, derived from `bezier`.
    #[serde(skip)]
    inverse: Inverse,
}

/// The panels of the inversion table.
const INVERSE_PANELS: usize = 8;

/// The data of the inversion: power coefficients of `sigma(t) - sigma(0)` and of `sigma'`, and
/// per panel `[t_i, t_{i+1}]`, `t_i = i / 8`: `sigma(t_i) - sigma(0)`, `1 / (sigma(t_{i+1}) -
/// sigma(t_i))` and the power coefficients `c1, c2, c3` of the cubic Hermite interpolant of the
/// inverse on the panel in normalised variables (`y` in `[0, 1]` to `(t - t_i) / h`), with
/// the slopes `1 / sigma'` at its ends — linear where a slope is not usable.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
struct Inverse {
    value: [f64; 8],
    slope: [f64; 7],
    panels: [[f64; 5]; INVERSE_PANELS],
    /// `12 u sum |value_k|`: a bound of the rounding error of `sigma(t) - sigma(0)` evaluated from
    /// `value` on `[0, 1]` by Estrin's scheme (a term meets the rounding of `t^2`, `t^4` and of
    /// three multiply-adds, twice each without FMA: at most about 10 roundings; Higham §5.1),
    /// and the residual at which the iteration stops.
    tolerance: f64,
    /// `1 / sigma'` when `sigma` is affine (every power coefficient of degree 2 to 7 at most
    /// `64 u (sigma'(0) + max(|s0|, |s1|))`, the rounding of the Bernstein coefficients: the map
    /// of a segment solved with the linear reparameterisation, as every segment of the spline
    /// estimator is), `0` otherwise. The inverse is then `(s - sigma(0)) / sigma'` with no
    /// iteration; the neglected terms move `sigma` by at most `6 * 64 u` of that scale on
    /// `[0, 1]`, the order of the rounding of `s` itself.
    affine_inverse: f64,
}

impl Inverse {
    fn new(bezier: &[f64; 8]) -> Self {
        let rel: [f64; 8] = core::array::from_fn(|i| bezier[i] - bezier[0]);
        let value = crate::bezier::to_power(&rel);
        let slope = core::array::from_fn(|k| (k + 1) as f64 * value[k + 1]);
        let h = 1.0 / INVERSE_PANELS as f64;
        let at = |i: usize| estrin_d1::<false>(&value, &slope, i as f64 * h);
        let panels = core::array::from_fn(|i| {
            let ((s0, v0), (s1, v1)) = (at(i), at(i + 1));
            let ds = s1 - s0;
            // A panel of zero width in floating point (the map increases, so only by rounding)
            // gets the guess `t_i`: `inv_ds = 0` keeps `y` finite.
            let inv_ds = if ds > 0.0 { 1.0 / ds } else { 0.0 };
            let (d0, d1) = (ds / (h * v0), ds / (h * v1));
            let c = if d0 > 0.0 && d1 > 0.0 && d0.max(d1) < 8.0 {
                [d0, 3.0 - 2.0 * d0 - d1, d0 + d1 - 2.0]
            } else {
                [1.0, 0.0, 0.0]
            };
            [s0, inv_ds, c[0], c[1], c[2]]
        });
        let tolerance = 12.0 * f64::EPSILON * value.iter().map(|v| v.abs()).sum::<f64>();
        // The coefficients of degree 2 to 7 of an affine map are rounding: of `bezier`, whose
        // entries are rounded to their own magnitude (up to `max(|s0|, |s1|)`), not to the
        // segment's length.
        let scale = value[1] + bezier[0].abs().max(bezier[7].abs());
        let affine = value[1] > 0.0 && value[2..].iter().all(|v| v.abs() <= 64.0 * f64::EPSILON * scale);
        let affine_inverse = if affine { 1.0 / value[1] } else { 0.0 };
        Inverse { value, slope, panels, tolerance, affine_inverse }
    }
}

/// `(p(t), p'(t))` from the power coefficients of `p` and of `p'`, by Estrin's scheme (a
/// critical path of three multiply-adds for each; fused where `FMA`, which only code compiled
/// with the `fma` target feature may ask for: elsewhere `mul_add` is a slow library call).
#[inline(always)]
fn estrin_d1<const FMA: bool>(a: &[f64; 8], d: &[f64; 7], t: f64) -> (f64, f64) {
    let m = |x: f64, y: f64, z: f64| if FMA { x.mul_add(y, z) } else { x * y + z };
    let t2 = t * t;
    let t4 = t2 * t2;
    let v = m(m(m(a[7], t, a[6]), t2, m(a[5], t, a[4])), t4, m(m(a[3], t, a[2]), t2, m(a[1], t, a[0])));
    let dv = m(m(d[6], t2, m(d[5], t, d[4])), t4, m(m(d[3], t, d[2]), t2, m(d[1], t, d[0])));
    (v, dv)
}

impl TimeMap {
    fn from_bezier(bezier: [f64; 8], kind: TimeMapKind) -> Self {
        TimeMap { bezier, kind, inverse: Inverse::new(&bezier) }
    }
}

fn increasing(b: &[f64; 8]) -> bool {
    b.windows(2).all(|w| w[1] > w[0])
}

fn elevate_cubic(c: [f64; 4]) -> [f64; 8] {
    // Degree 3 to 7 by repeated elevation.
    let mut v = c.to_vec();
    while v.len() < 8 {
        let n = v.len() - 1;
        let m = (n + 1) as f64;
        let mut w = Vec::with_capacity(n + 2);
        w.push(v[0]);
        for i in 1..=n {
            let a = i as f64 / m;
            w.push(v[i - 1] * a + v[i] * (1.0 - a));
        }
        w.push(v[n]);
        v = w;
    }
    let mut out = [0.0; 8];
    out.copy_from_slice(&v);
    out
}

impl TimeMap {
    /// The map of a segment from `s0 = sigma(0)`, `s1 = sigma(1)` and `phi[j] = [phi_{j,1},
    /// phi_{j,2}, phi_{j,3}]` (the module documentation gives the rule).
    pub fn new(s0: f64, s1: f64, phi: &[[f64; 3]; 2]) -> Self {
        let [a1, a2, a3] = phi[0];
        let [b1, b2, b3] = phi[1];
        let mut w = [0.0; 8];
        w[0] = s0;
        w[1] = w[0] + a1 / 7.0;
        w[2] = 2.0 * w[1] - w[0] + a2 / 42.0;
        w[3] = 3.0 * (w[2] - w[1]) + w[0] + a3 / 210.0;
        w[7] = s1;
        w[6] = w[7] - b1 / 7.0;
        w[5] = 2.0 * w[6] - w[7] + b2 / 42.0;
        w[4] = 3.0 * (w[5] - w[6]) + w[7] - b3 / 210.0;
        if w.iter().all(|x| x.is_finite()) && increasing(&w) {
            return TimeMap::from_bezier(w, TimeMapKind::C3);
        }
        let d = s1 - s0;
        let (mut m0, mut m1) = (a1 / d, b1 / d);
        if !(m0 > 0.0 && m1 > 0.0 && m0.is_finite() && m1.is_finite()) {
            return Self::linear(s0, s1);
        }
        let r = m0.hypot(m1);
        if r > 3.0 {
            m0 *= 3.0 / r;
            m1 *= 3.0 / r;
        }
        let c = [s0, s0 + m0 * d / 3.0, s1 - m1 * d / 3.0, s1];
        let e = elevate_cubic(c);
        if increasing(&e) { TimeMap::from_bezier(e, TimeMapKind::C1) } else { Self::linear(s0, s1) }
    }

    /// The linear map.
    pub fn linear(s0: f64, s1: f64) -> Self {
        TimeMap::from_bezier(
            elevate_cubic([s0, s0 + (s1 - s0) / 3.0, s0 + 2.0 * (s1 - s0) / 3.0, s1]),
            TimeMapKind::Linear,
        )
    }

    /// `(sigma(t), sigma'(t))` by de Casteljau.
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let mut b = self.bezier;
        let s = 1.0 - t;
        for level in 1..7 {
            for i in 0..8 - level {
                b[i] = b[i] * s + b[i + 1] * t;
            }
        }
        (b[0] * s + b[1] * t, 7.0 * (b[1] - b[0]))
    }

    /// The `t` in `[0, 1]` with `sigma(t) = s` (clamped): Newton's method safeguarded by
    /// bisection on the increasing map, on `sigma - sigma(0)` so that the residual is resolved
    /// relative to the segment's own length, not to the magnitude of the time; it stops when a step
    /// or the residual reaches the rounding level (of the evaluation: `12 u sum |a_k|` for the
    /// power coefficients `a_k`). A table of `sigma` and `sigma'` at `t = i / 8`
    /// gives the bracket (the panel holding `s`) and the first guess (the cubic Hermite
    /// interpolant of the inverse on that panel), close enough that one to three steps reach
    /// the rounding level (the test `time_map_inversion_steps` counts them).
    pub fn invert(&self, s: f64) -> f64 {
        self.invert_with::<false>(s).0
    }

    /// [`TimeMap::invert`] compiled with fused multiply-adds (x86_64 CPUs with FMA).
    ///
    /// # Safety
    /// The CPU must support FMA (`std::arch::is_x86_feature_detected!("fma")`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    #[inline]
    pub fn invert_fma(&self, s: f64) -> f64 {
        self.invert_with::<true>(s).0
    }

    /// [`TimeMap::invert`] with fused multiply-adds, inlined into its caller, which must be
    /// compiled with the `fma` target feature (a `#[target_feature]` function cannot be
    /// `#[inline(always)]`, and [`TimeMap::invert_fma`] called per pose costs a call).
    #[inline(always)]
    pub(crate) fn invert_fused_inline(&self, s: f64) -> f64 {
        self.invert_with::<true>(s).0
    }

    /// [`TimeMap::invert`] and the number of Newton steps it took.
    pub fn invert_counting(&self, s: f64) -> (f64, usize) {
        self.invert_with::<false>(s)
    }

    #[inline(always)]
    fn invert_with<const FMA: bool>(&self, s: f64) -> (f64, usize) {
        let (lo_s, hi_s) = (self.bezier[0], self.bezier[7]);
        if !(s > lo_s) {
            return (0.0, 0);
        }
        if !(s < hi_s) {
            return (1.0, 0);
        }
        let target = s - lo_s;
        let inv = &self.inverse;
        if inv.affine_inverse > 0.0 {
            return ((target * inv.affine_inverse).min(1.0), 0);
        }
        // The panel [t_i, t_{i+1}] holding the target brackets the root (the map increases);
        // the Hermite interpolant of the inverse on it is the first guess.
        let i = (1..INVERSE_PANELS).filter(|&k| target >= inv.panels[k][0]).count();
        let [s0, inv_ds, c1, c2, c3] = inv.panels[i];
        let h = 1.0 / INVERSE_PANELS as f64;
        let (mut lo, mut hi) = (i as f64 * h, (i + 1) as f64 * h);
        // `max` before `min`: NaN becomes 0 (`clamp` would keep it).
        #[allow(clippy::manual_clamp)]
        let y = ((target - s0) * inv_ds).max(0.0).min(1.0);
        let mut t = (lo + h * (y * (c1 + y * (c2 + y * c3)))).clamp(lo, hi);
        for step in 0..60 {
            let (v, d) = estrin_d1::<FMA>(&inv.value, &inv.slope, t);
            let r = v - target;
            if r.abs() <= inv.tolerance {
                return (t, step);
            }
            if r < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let mut next = t - r / d;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - t).abs() <= 4.0 * f64::EPSILON {
                return (next, step + 1);
            }
            t = next;
        }
        (t, 60)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn consistent_data_give_the_c3_map_with_those_derivatives() {
        // sigma(t) = 2 + 3 t + 0.1 t^2: phi_1 = 3 (+0.2 at 1), phi_2 = 0.2, phi_3 = 0.
        let m = TimeMap::new(2.0, 5.1, &[[3.0, 0.2, 0.0], [3.2, 0.2, 0.0]]);
        assert_eq!(m.kind, TimeMapKind::C3);
        for &t in &[0.0, 0.3, 0.8, 1.0] {
            let (v, d) = m.eval(t);
            assert!((v - (2.0 + 3.0 * t + 0.1 * t * t)).abs() < 1e-13);
            assert!((d - (3.0 + 0.2 * t)).abs() < 1e-12);
            assert!((m.invert(v) - t).abs() < 1e-12);
        }
    }

    #[test]
    fn inconsistent_slopes_fall_back() {
        let m = TimeMap::new(0.0, 1.0, &[[40.0, 0.0, 0.0], [0.01, 0.0, 0.0]]);
        assert_ne!(m.kind, TimeMapKind::C3);
        assert!(increasing(&m.bezier));
        let m = TimeMap::new(0.0, 1.0, &[[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
        assert_eq!(m.kind, TimeMapKind::Linear);
    }
}
