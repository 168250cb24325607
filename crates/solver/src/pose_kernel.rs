//! Pose evaluation of the solved segments in a layout made for SIMD and fused multiply-adds.
//!
//! A pose of a solved segment is `R = chi(q(t))` and `c = w(t) / |q(t)|^2` (the centre of (4)):
//! the quartic `q` and the degree-7 `w` evaluated at `t`, one division and one square root.
//! [`crate::motion::MotionSegment::pose`] does this with `glam`'s scalar `f64` types on any CPU
//! (Horner's rule, no fused multiply-adds: the baseline x86_64 target has none).
//! [`PoseKernel`] holds the same power coefficients (from either end, as
//! [`crate::bezier::TwoSidedPower`]) padded to four lanes, so that on an x86_64 CPU with AVX2
//! and FMA (detected at run time) one 256-bit register carries the four components of `q` or
//! the three of `w`:
//!
//! - `q` by Estrin's scheme: `(a0 + a1 x) + x^2 (a2 + a3 x) + x^4 a4` — 4 FMAs with a critical
//!   path of 3, against Horner's 4 dependent steps;
//! - `w` by Estrin's scheme of degree 7: 7 FMAs, critical path 3 (Horner: 7);
//! - `x = t` on `[0, 1/2)`, `x = 1 - t` with the coefficients at `t = 1` on `[1/2, 1]`, so that
//!   `|x| <= 1/2` and both ends are reproduced exactly.
//!
//! Estrin's scheme and Horner's have the same kind of error bound: with `|x| <= 1/2` and the
//! coefficients of a Bézier curve of moderate size, a few units in the last place of
//! `sum |a_k| |x|^k` (Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., §5.1);
//! the tests compare the SIMD path with de Casteljau's algorithm to 16 ulps of those terms.
//!
//! The quaternion coefficients are stored in `glam`'s `xyzw` order (`q1, q2, q3, q0`), so the
//! normalised result is a [`DQuat`] as it is; `|q|^2` does not depend on the order.
//!
//! The kernel is the only copy of a solved segment's power coefficients
//! ([`crate::motion::SegmentCurve::Exact`]): [`PoseKernel::q`] and [`PoseKernel::w`] give them
//! back as [`TwoSidedPower`] (the lanes moved, no arithmetic), and the portable evaluations
//! [`PoseKernel::eval_q`], [`PoseKernel::eval_w`] and their first derivatives are
//! [`TwoSidedPower::eval`] and [`TwoSidedPower::eval_d1`] of those, bit for bit.

use crate::bezier::{TwoSidedPower, horner, horner_d1, to_power};
use crate::motion::Pose;
use glam::{DQuat, DVec3, DVec4};

/// The power coefficients of a solved segment's `q` and `w`, four lanes each.
#[repr(C, align(32))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseKernel {
    /// `q`'s coefficients in powers of `t` (`[0]`) and of `1 - t` (`[1]`), lanes `q1, q2, q3, q0`.
    q: [[[f64; 4]; 5]; 2],
    /// `w`'s coefficients likewise, lanes `x, y, z, 0`.
    w: [[[f64; 4]; 8]; 2],
}

// The alignment `_mm256_load_pd` relies on.
const _: () = assert!(
    core::mem::align_of::<PoseKernel>() == 32 && core::mem::offset_of!(PoseKernel, w) % 32 == 0,
    "PoseKernel rows must be 32-byte aligned"
);

impl PoseKernel {
    /// From the two-sided power forms of `q` (scalar first, as everywhere in the solver) and `w`.
    pub fn new(q: &TwoSidedPower<DVec4, 5>, w: &TwoSidedPower<DVec3, 8>) -> Self {
        PoseKernel { q: [q_lanes(&q.at0), q_lanes(&q.at1)], w: [w_lanes(&w.at0), w_lanes(&w.at1)] }
    }

    /// From the Bézier control points of `q` and `w`: the same as [`PoseKernel::new`] of their
    /// [`TwoSidedPower::from_bezier`], without the intermediate forms.
    #[inline]
    pub fn from_bezier(q: &[DVec4; 5], w: &[DVec3; 8]) -> Self {
        let rev = |mut b: [DVec4; 5]| {
            b.reverse();
            b
        };
        let rev_w = |mut b: [DVec3; 8]| {
            b.reverse();
            b
        };
        PoseKernel {
            q: [q_lanes(&to_power(q)), q_lanes(&to_power(&rev(*q)))],
            w: [w_lanes(&to_power(w)), w_lanes(&to_power(&rev_w(*w)))],
        }
    }

    /// `q`'s power coefficients on `side` (0: powers of `t`, 1: of `1 - t`), scalar first.
    #[inline(always)]
    fn q_side(&self, side: usize) -> [DVec4; 5] {
        self.q[side].map(|r| DVec4::new(r[3], r[0], r[1], r[2]))
    }

    /// `w`'s power coefficients on `side`.
    #[inline(always)]
    fn w_side(&self, side: usize) -> [DVec3; 8] {
        self.w[side].map(|r| DVec3::new(r[0], r[1], r[2]))
    }

    /// `q` as the two-sided power form it was made from (scalar first).
    pub fn q(&self) -> TwoSidedPower<DVec4, 5> {
        TwoSidedPower { at0: self.q_side(0), at1: self.q_side(1) }
    }

    /// `w` as the two-sided power form it was made from.
    pub fn w(&self) -> TwoSidedPower<DVec3, 8> {
        TwoSidedPower { at0: self.w_side(0), at1: self.w_side(1) }
    }

    /// `q(t)` without SIMD (any CPU): [`TwoSidedPower::eval`] of [`PoseKernel::q`], bit for bit.
    #[inline(always)]
    pub fn eval_q(&self, t: f64) -> DVec4 {
        let (side, x) = if t < 0.5 { (0, t) } else { (1, 1.0 - t) };
        horner(&self.q_side(side), x)
    }

    /// `w(t)` without SIMD: [`TwoSidedPower::eval`] of [`PoseKernel::w`], bit for bit.
    #[inline(always)]
    pub fn eval_w(&self, t: f64) -> DVec3 {
        let (side, x) = if t < 0.5 { (0, t) } else { (1, 1.0 - t) };
        horner(&self.w_side(side), x)
    }

    /// `(q(t), q'(t))` without SIMD: [`TwoSidedPower::eval_d1`] of [`PoseKernel::q`], bit for bit.
    #[inline]
    pub fn eval_q_d1(&self, t: f64) -> (DVec4, DVec4) {
        let (side, x, sign) = if t < 0.5 { (0, t, 1.0) } else { (1, 1.0 - t, -1.0) };
        let (p, d) = horner_d1(&self.q_side(side), x);
        (p, d * sign)
    }

    /// `(w(t), w'(t))` without SIMD: [`TwoSidedPower::eval_d1`] of [`PoseKernel::w`], bit for bit.
    #[inline]
    pub fn eval_w_d1(&self, t: f64) -> (DVec3, DVec3) {
        let (side, x, sign) = if t < 0.5 { (0, t, 1.0) } else { (1, 1.0 - t, -1.0) };
        let (p, d) = horner_d1(&self.w_side(side), x);
        (p, d * sign)
    }

    /// The pose at local parameter `t` in `[0, 1]` with AVX2 and FMA.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`has_avx2_fma`]); calling it from code not compiled
    /// with those features is `unsafe` for that reason.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub fn pose_fma(&self, t: f64) -> Pose {
        // Branch-free (random parameters would mispredict a branch half of the time).
        self.pose_fma_half(usize::from(t >= 0.5), t.min(1.0 - t))
    }

    /// The pose at `t = x` (`side = 0`) or `t = 1 - x` (`side = 1`), `x` in `[0, 1/2]`, with
    /// AVX2 and FMA.
    ///
    /// # Safety
    /// As [`PoseKernel::pose_fma`]. `side` must be 0 or 1 (it indexes an array of two: any other
    /// value panics).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub fn pose_fma_half(&self, side: usize, x: f64) -> Pose {
        use std::arch::x86_64::*;
        let (q, w) = (&self.q[side], &self.w[side]);
        // SAFETY: every pointer is that of a `[f64; 4]` of `self`, 32 readable bytes; it is
        // 32-byte aligned because `PoseKernel` is `align(32)` and every row sits at a multiple
        // of 32 bytes from its start (`repr(C)`: `q` at 0, `w` at 320; checked below).
        let ld = |a: &[f64; 4]| unsafe { _mm256_load_pd(a.as_ptr()) };
        let xv = _mm256_set1_pd(x);
        let x2 = _mm256_mul_pd(xv, xv);
        let x4 = _mm256_mul_pd(x2, x2);
        let q01 = _mm256_fmadd_pd(ld(&q[1]), xv, ld(&q[0]));
        let q23 = _mm256_fmadd_pd(ld(&q[3]), xv, ld(&q[2]));
        let qv = _mm256_fmadd_pd(ld(&q[4]), x4, _mm256_fmadd_pd(q23, x2, q01));
        let w01 = _mm256_fmadd_pd(ld(&w[1]), xv, ld(&w[0]));
        let w23 = _mm256_fmadd_pd(ld(&w[3]), xv, ld(&w[2]));
        let w45 = _mm256_fmadd_pd(ld(&w[5]), xv, ld(&w[4]));
        let w67 = _mm256_fmadd_pd(ld(&w[7]), xv, ld(&w[6]));
        let wv = _mm256_fmadd_pd(_mm256_fmadd_pd(w67, x2, w45), x4, _mm256_fmadd_pd(w23, x2, w01));
        // r = |q|^2; inv = 1 / r; the unit quaternion q sqrt(r) inv, the centre w inv. The
        // square root and the division run side by side (`sqrt(1 / r)` would chain them); the
        // product is `1 / |q|` to 1.5 ulp.
        let sq = _mm256_mul_pd(qv, qv);
        let pair = _mm_add_pd(_mm256_castpd256_pd128(sq), _mm256_extractf128_pd(sq, 1));
        let r = _mm_add_sd(pair, _mm_unpackhi_pd(pair, pair));
        let inv = _mm_div_sd(_mm_set_sd(1.0), r);
        let s = _mm_mul_sd(_mm_sqrt_sd(r, r), inv);
        let rot = _mm256_mul_pd(qv, _mm256_broadcastsd_pd(s));
        let tr = _mm256_mul_pd(wv, _mm256_broadcastsd_pd(inv));
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        // SAFETY: `a` and `b` are 32 writable bytes each.
        unsafe {
            _mm256_storeu_pd(a.as_mut_ptr(), rot);
            _mm256_storeu_pd(b.as_mut_ptr(), tr);
        }
        Pose { rotation: DQuat::from_xyzw(a[0], a[1], a[2], a[3]), translation: DVec3::new(b[0], b[1], b[2]) }
    }
}

/// The lanes of `q`'s coefficients: `q1, q2, q3, q0` (glam's `xyzw`).
#[inline(always)]
fn q_lanes(c: &[DVec4; 5]) -> [[f64; 4]; 5] {
    c.map(|v| [v.y, v.z, v.w, v.x])
}

/// The lanes of `w`'s coefficients: `x, y, z, 0`.
#[inline(always)]
fn w_lanes(c: &[DVec3; 8]) -> [[f64; 4]; 8] {
    c.map(|v| [v.x, v.y, v.z, 0.0])
}

/// `(i, side, x)` of a global parameter `s` in `[0, n]` (clamped, NaN taken as 0; `n >= 1`):
/// segment `i + 1`, and its local parameter `t = x` (`side = 0`) or `t = 1 - x` (`side = 1`),
/// `x` in `[0, 1/2]` — one conversion of `2 s` (exact) gives both the segment and the half, so
/// that the coefficients' addresses are known a few cycles after `s` is.
#[inline]
pub fn locate_half(s: f64, n: usize) -> (usize, usize, f64) {
    let top = (2 * n.max(1) - 1) as f64;
    // NaN becomes 0 (`max` returns the other operand for NaN), then `y` lies in `[0, 2n - 1]`.
    #[allow(clippy::manual_clamp)]
    let y = (2.0 * s).max(0.0).min(top);
    // SAFETY: `y` is finite and in `[0, 2n - 1]`, so its integer part fits an `i64`; this saves
    // the saturation fix-ups of `as`.
    let k = unsafe { y.to_int_unchecked::<i64>() } as usize;
    let (i, side) = (k >> 1, k & 1);
    // `max` returns the other operand for NaN, so NaN becomes 0 (`clamp` would keep NaN).
    #[allow(clippy::manual_clamp)]
    let t = (s - i as f64).max(0.0).min(1.0);
    (i, side, (t - side as f64).abs())
}

/// Whether this CPU runs [`PoseKernel::pose_fma`] (x86_64 with AVX2 and FMA; checked once,
/// then a cached load).
#[inline]
pub fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bezier::TwoSidedPower;

    fn kernel(seed: u64) -> (PoseKernel, [DVec4; 5], [DVec3; 8]) {
        let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut r = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let q: [DVec4; 5] = core::array::from_fn(|_| DVec4::new(2.0 + r(), r(), r(), r()));
        let w: [DVec3; 8] = core::array::from_fn(|_| DVec3::new(r(), r(), r()) * 10.0);
        (PoseKernel::new(&TwoSidedPower::from_bezier(&q), &TwoSidedPower::from_bezier(&w)), q, w)
    }

    fn reference(q: &[DVec4; 5], w: &[DVec3; 8], t: f64) -> Pose {
        let qv = crate::bezier::eval(q, t);
        Pose { rotation: crate::quat::to_dquat(qv), translation: crate::bezier::eval(w, t) / qv.length_squared() }
    }

    /// The kernel is the only copy of a segment's power forms: made from the control points it
    /// equals the one made from the forms, gives them back exactly, and its portable evaluations
    /// are the forms' own, bit for bit.
    #[test]
    fn kernel_keeps_the_power_forms_exactly() {
        for seed in 0..50 {
            let (k, q, w) = kernel(seed);
            let (pq, pw) = (TwoSidedPower::from_bezier(&q), TwoSidedPower::from_bezier(&w));
            assert_eq!(PoseKernel::from_bezier(&q, &w), k, "seed {seed}");
            assert_eq!(k.q(), pq, "seed {seed}");
            assert_eq!(k.w(), pw, "seed {seed}");
            for i in 0..=64 {
                let t = i as f64 / 64.0;
                assert_eq!(k.eval_q(t).to_array().map(f64::to_bits), pq.eval(t).to_array().map(f64::to_bits));
                assert_eq!(k.eval_w(t).to_array().map(f64::to_bits), pw.eval(t).to_array().map(f64::to_bits));
                let ((a, da), (b, db)) = (k.eval_q_d1(t), pq.eval_d1(t));
                assert_eq!(
                    [a, da].map(|v| v.to_array().map(f64::to_bits)),
                    [b, db].map(|v| v.to_array().map(f64::to_bits))
                );
                let ((a, da), (b, db)) = (k.eval_w_d1(t), pw.eval_d1(t));
                assert_eq!(
                    [a, da].map(|v| v.to_array().map(f64::to_bits)),
                    [b, db].map(|v| v.to_array().map(f64::to_bits))
                );
            }
        }
    }

    #[test]
    fn locate_half_splits_segments_at_their_middle() {
        let n = 3;
        for (s, want) in [
            (0.0, (0, 0, 0.0)),
            (0.25, (0, 0, 0.25)),
            (0.5, (0, 1, 0.5)),
            (0.75, (0, 1, 0.25)),
            (1.0, (1, 0, 0.0)),
            (2.75, (2, 1, 0.25)),
            (3.0, (2, 1, 0.0)),
            (9.0, (2, 1, 0.0)),
            (f64::INFINITY, (2, 1, 0.0)),
            (-1.0, (0, 0, 0.0)),
            (f64::NAN, (0, 0, 0.0)),
        ] {
            assert_eq!(locate_half(s, n), want, "s = {s}");
        }
    }

    #[test]
    fn fma_path_matches_de_casteljau() {
        if !has_avx2_fma() {
            // The scalar path (`MotionSegment::pose`) is the only one on this CPU; it is
            // tested by the motion tests.
            eprintln!("no AVX2/FMA on this CPU: pose_fma is not used here");
            return;
        }
        for seed in 0..200 {
            let (k, q, w) = kernel(seed);
            for i in 0..=64 {
                let t = i as f64 / 64.0;
                // SAFETY: AVX2 and FMA checked above.
                let p = unsafe { k.pose_fma(t) };
                let r = reference(&q, &w, t);
                // Rounding of either evaluation: a few ulps of the terms' magnitudes (the power
                // form's `sum |a_k| x^k`, de Casteljau's `max |W_i|`), over `|q|^2`.
                let pw = TwoSidedPower::from_bezier(&w);
                let (a, x) = if t < 0.5 { (&pw.at0, t) } else { (&pw.at1, 1.0 - t) };
                let terms: f64 = a.iter().enumerate().map(|(k, c)| c.abs().max_element() * x.powi(k as i32)).sum();
                let wmax = w.iter().fold(0.0f64, |m, v| m.max(v.abs().max_element()));
                let tol_c = 16.0 * f64::EPSILON * (terms + wmax) / crate::bezier::eval(&q, t).length_squared();
                let (dq, dc) = ((p.rotation - r.rotation).length(), (p.translation - r.translation).length());
                assert!(dq <= 1e-15 && dc <= tol_c, "seed {seed}, t {t}: {dq:e} {dc:e} > {tol_c:e}");
            }
        }
    }
}
