//! The arc length of a quartic Bézier curve in R^4: the paper's criterion for choosing among
//! the admissible roots of a segment (the candidate of minimal length).

use crate::bezier;
use arrayvec::ArrayVec;
use glam::DVec4;

/// The arc length in R^4 of a quartic Bézier curve over `[0, 1]`, used to rank candidates (the
/// paper's minimal-length choice).
///
/// The speed is `sqrt(P(t))` with `P = |q'|^2` a polynomial of degree 6. Where `P` has a small
/// minimum `m` at `t0` (the curve nearly stops), the speed behaves like
/// `sqrt(m + c (t - t0)^2)`, analytic only within `d = sqrt(m / c)` of the real axis: a fixed
/// Gauss rule converges slowly there. The interval is therefore split at such minima and each
/// piece next to one is stretched near the minimum at the scale `d` (`sinh_piece`; the idea of
/// the sinh transformation of Johnston and Elliott, *A sinh transformation for evaluating nearly
/// singular boundary element integrals*, IJNME 62, 2005, with a cubic map). Every piece is then integrated by adaptive Gauss–Kronrod
/// (`integrate`) to `1e-9` of the length (lengths only rank candidates, whose gaps are far
/// larger), which the smooth pieces reach in a few panels.
pub fn quartic_length(b: &[DVec4; 5]) -> f64 {
    let d = [(b[1] - b[0]) * 4.0, (b[2] - b[1]) * 4.0, (b[3] - b[2]) * 4.0, (b[4] - b[3]) * 4.0];
    let h = bezier::to_power(&d);
    // P(t) = |q'(t)|^2 in power form, degree 6.
    let mut p = [0.0; 7];
    for i in 0..4 {
        for j in 0..4 {
            p[i + j] += h[i].dot(h[j]);
        }
    }
    let pv = |t: f64| p.iter().rev().fold(0.0, |acc, c| acc * t + c);
    let dp = |t: f64| (1..7).rev().fold(0.0, |acc, k| acc * t + k as f64 * p[k]);
    let ddp = |t: f64| (2..7).rev().fold(0.0, |acc, k| acc * t + (k * (k - 1)) as f64 * p[k]);
    let speed = |t: f64| pv(t).max(0.0).sqrt();
    // Interior minima of P, located on a grid and refined by Newton's method on P'.
    const GRID: usize = 32;
    let vals: [f64; GRID + 1] = core::array::from_fn(|i| pv(i as f64 / GRID as f64));
    let pmax = vals.iter().fold(0.0f64, |a, &v| a.max(v));
    let mut cuts: ArrayVec<(f64, f64), 6> = ArrayVec::new(); // (t0, d)
    for i in 1..GRID {
        if vals[i] <= vals[i - 1] && vals[i] <= vals[i + 1] && vals[i] < 1e-2 * pmax && !cuts.is_full() {
            let mut t = i as f64 / GRID as f64;
            for _ in 0..20 {
                let step = dp(t) / ddp(t);
                if !step.is_finite() {
                    break;
                }
                t = (t - step).clamp((i - 1) as f64 / GRID as f64, (i + 1) as f64 / GRID as f64);
                if step.abs() < 1e-15 {
                    break;
                }
            }
            let (m, c) = (pv(t).max(0.0), 0.5 * ddp(t));
            let width = if c > 0.0 { (m / c).sqrt() } else { 0.0 };
            cuts.push((t, width));
        }
    }
    let total_scale = (pmax.sqrt()).max(f64::MIN_POSITIVE);
    let tol = 1e-9 * total_scale;
    if cuts.is_empty() {
        return integrate(&speed, 0.0, 1.0, tol, 30);
    }
    // Pieces between the minima; each half next to a minimum in the sinh variable.
    let mut sum = 0.0;
    let mut left = 0.0;
    let mut left_cut: Option<(f64, f64)> = None;
    let pieces: ArrayVec<(f64, f64), 7> = cuts.iter().copied().chain(core::iter::once((1.0, -1.0))).collect();
    for &(t0, w) in &pieces {
        let right_cut = if w >= 0.0 { Some((t0, w)) } else { None };
        let mid = 0.5 * (left + t0);
        // [left, mid], mapped from a minimum at `left` if there is one.
        sum += match left_cut {
            Some((c, w)) if w > 0.0 => sinh_piece(&speed, c, w, mid - c, tol),
            _ => integrate(&speed, left, mid, tol, 30),
        };
        // [mid, t0], mapped from a minimum at `t0` if there is one.
        sum += match right_cut {
            Some((c, w)) if w > 0.0 => sinh_piece(&speed, c, w, -(c - mid), tol),
            _ => integrate(&speed, mid, t0, tol, 30),
        };
        left = t0;
        left_cut = right_cut;
    }
    sum
}

/// `int_0^len f(t0 + x) dx` (`len` of either sign: the piece on that side of `t0`, as a positive
/// length) through `x = w s + (|len| - w) s^3`, `s` in `[0, 1]`: near `s = 0` the step is `w`,
/// the width of the near-singularity, and `sqrt(m + c x^2)` becomes `sqrt(m) sqrt(1 + s^2 ...)`,
/// analytic within about 1 of the interval — the effect of the sinh map without transcendental
/// functions (when `w >= |len|` the map is the identity up to scale).
fn sinh_piece(f: &impl Fn(f64) -> f64, t0: f64, w: f64, len: f64, tol: f64) -> f64 {
    let sign = len.signum();
    let l = len.abs();
    let w = w.min(l);
    let g = |s: f64| {
        let x = w * s + (l - w) * s * s * s;
        f(t0 + sign * x) * (w + 3.0 * (l - w) * s * s)
    };
    integrate(&g, 0.0, 1.0, tol, 30)
}

/// Adaptive Gauss–Kronrod (G7, K15) quadrature of `f` over `[a, b]` to an absolute `tol`.
fn integrate(f: &impl Fn(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
    const XK: [f64; 8] = [
        0.991_455_371_120_812_6,
        0.949_107_912_342_758_5,
        0.864_864_423_359_769_1,
        0.741_531_185_599_394_4,
        0.586_087_235_467_691_1,
        0.405_845_151_377_397_2,
        0.207_784_955_007_898_5,
        0.0,
    ];
    const WK: [f64; 8] = [
        0.022_935_322_010_529_22,
        0.063_092_092_629_978_55,
        0.104_790_010_322_250_2,
        0.140_653_259_715_525_9,
        0.169_004_726_639_267_9,
        0.190_350_578_064_785_4,
        0.204_432_940_075_298_9,
        0.209_482_141_084_727_8,
    ];
    const WG: [f64; 4] =
        [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];
    let (c, r) = (0.5 * (a + b), 0.5 * (b - a));
    let fc = f(c);
    let mut k = WK[7] * fc;
    let mut g = WG[3] * fc;
    for i in 0..7 {
        let (f1, f2) = (f(c - r * XK[i]), f(c + r * XK[i]));
        k += WK[i] * (f1 + f2);
        if i % 2 == 1 {
            g += WG[i / 2] * (f1 + f2);
        }
    }
    let (k, g) = (k * r, g * r);
    // |K - G| bounds the error of the Kronrod result generously (it is the Gauss rule's error):
    // a safe criterion also where the speed nearly vanishes and the integrand has a kink.
    if (k - g).abs() <= tol.max(1e-15 * k.abs()) || depth == 0 {
        return k;
    }
    integrate(f, a, c, 0.5 * tol, depth - 1) + integrate(f, c, b, 0.5 * tol, depth - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(b: &[DVec4; 5]) -> f64 {
        let n = 200_000;
        let d = [(b[1] - b[0]) * 4.0, (b[2] - b[1]) * 4.0, (b[3] - b[2]) * 4.0, (b[4] - b[3]) * 4.0];
        let sp = |t: f64| bezier::eval(&d, t).length();
        let h = 1.0 / n as f64;
        (0..n).map(|i| (sp(i as f64 * h) + 4.0 * sp((i as f64 + 0.5) * h) + sp((i + 1) as f64 * h)) * h / 6.0).sum()
    }

    #[test]
    fn length_is_accurate_near_a_cusp_of_the_speed() {
        // q' vanishes at t = 0.37 (up to a tiny offset): |q'| has a kink there.
        let t0: f64 = 0.37;
        let a = DVec4::new(1.0, -0.5, 0.25, 2.0);
        let c = DVec4::new(0.0, 1e-7, 0.0, 0.0);
        // q(t) = c t + a (t - t0)^3 / 3 + const: q' = c + a (t - t0)^2, in Bézier form via power.
        let p0 = a * (-(t0.powi(3)) / 3.0);
        let pw = [p0, c + a * (t0 * t0), a * (-t0), a * (1.0 / 3.0), DVec4::ZERO];
        // Power to Bernstein (degree 4): B_i = sum_{k<=i} binom(i,k)/binom(4,k) a_k.
        let b: [DVec4; 5] = core::array::from_fn(|i| {
            (0..=i).fold(DVec4::ZERO, |acc, k| acc + pw[k] * (bezier::binomial(i, k) / bezier::binomial(4, k)))
        });
        let l = quartic_length(&b);
        let r = brute(&b);
        assert!(((l - r) / r).abs() < 1e-9, "{l} vs {r}");
    }
}
