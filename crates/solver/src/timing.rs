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
//!
//! # The inverse `t(s)`
//!
//! Evaluation by time needs `t = sigma^-1(s)` for every pose. The maps of Algorithm 1 data are far
//! from linear (on the benchmark motion `sigma'` varies by a factor 4 within a median segment, by
//! more than 40 in one segment of a hundred, by 1450 in the worst), so no piecewise polynomial of
//! moderate size reaches `1e-13` directly: degree-7 Hermite panels, their error bounded by Cauchy's
//! majorants, need about 120 per segment there. Instead the inverse is a Newton iteration whose
//! every step is checked a posteriori, from data built once in [`TimeMap::new`]:
//!
//! - **Two halves, centred.** `P_0(x) = sigma(x) - sigma(0)` and `P_1(x) = sigma(1) - sigma(1 - x)`,
//!   both increasing on `x` in `[0, 1/2]` (the half with `s < sigma(1/2)` is the first), each in
//!   powers of `v = x - 1/4`. With `|v| <= 1/4` the terms' magnitudes `sum |c_j| |v|^j` are about
//!   half the segment's length `s1 - s0`, against 50–190 times it for the power form in `t` on
//!   `[0, 1]` (the cancellation of a strongly curved map): the rounding of a residual is 100 times
//!   smaller, which is what brings `1e-13` within reach. The coefficients come from the Bernstein
//!   coefficients by forward differences (the first exact, by TwoSum; half 1 from the coefficients
//!   reversed) and a Taylor shift by 1/4 (exact scalings), in pairs of `f64` with Dekker's additions
//!   (error at most `3u^2` of the operands' magnitude), rounded once: each is the coefficient of
//!   the stored map to `u` relative (`u = 2^-53`), the pairs' error (about 90 operations) bounded
//!   by `1e-24` of the largest magnitude.
//! - **A first guess per quarter** (`x` below or above 1/4, i.e. `y` below or above `P(1/4)`): the
//!   polynomial of degree 7 in the quarter's normalised target `w` through the points
//!   `(w(P(v_i)), v_i)` at the Chebyshev–Lobatto nodes `v_i` of the quarter — no inversion needed;
//!   where the nodes' `w` crowd (a gap under a quarter of the Lobatto gap) and the polynomial swings
//!   out of the quarter (its Bernstein coefficients more than an eighth of the quarter's width
//!   outside it: `P` very far from linear there), the nodes are taken in `w` instead and found by
//!   bisection; failing that too, a line. Only a starting point.
//! - **Error constants per half**: `ER` bounds the error of a computed residual `P(v) - y`: the
//!   target's subtraction `y = s - s0` or `s1 - s` (`u y`), `a0 = c_0 - y` (`u |a0|`), the
//!   coefficients (`u` each) and Estrin's scheme, which rounds each term at most 10 times
//!   (`gamma_10 (|a0| + sum |c_j| |v|^j)`, Higham §5.1), over `|v| <= 1/4 + 1/256`; `ED` bounds
//!   that of `P'(v)` likewise; `M2 >= max |P''|` there (`sum j (j-1) |c_j| |v|^(j-2)`). Each is
//!   inflated by `64u` for its own rounding.
//!
//! A target is solved from the guess `v_0` by Newton steps `v_{k+1} = v_k - r/d`, `r = P(v_k) - y`,
//! `d = P'(v_k)`. The first step is taken unchecked; every later one is **certified a posteriori**
//! when `v_k` lies in the range where `P` is proved increasing (`[v_lo, 1/4 + 1/256]`, `v_lo` the
//! lower end `-1/4 - 1/256` where `P' > 0` is proved below `x = 0`, else `-1/4`), `d > 0`, and,
//! with `a = 2.001 (|r| + tau d)` (that is `eta d` for `eta = 2.001 (|r|/d + tau)`),
//!
//! `ER d^2 + a ED d + 4 M2 a^2 <= (tau - 4u)(1 - 16u) d^3`,   `tau = 1e-13`
//!
//! (the check `ER + eta ED + 4 M2 eta^2 <= (tau - 4u)(1 - 16u) d` multiplied by `d^2`, so that it
//! needs no quotient and runs beside the step's division): then `|x_{k+1} - x*| <= tau` for the
//! exact root `x*` of the stored map at the given `s`. Why: the check gives `ER <= tau d`, and
//! `ER >= 2 tau ED` by construction, so `d >= 2 ED` and the exact derivative `p = P'(v_k) >= d/2`;
//! the exact step `|r_exact / p| <= 2 (|r| + ER) / d` is then at most `eta`. With
//! `4 M2 eta^2 <= tau d` and `eta >= 2 tau`, `M2 eta / p <= 1/4`: within `p / (2 M2)` of `v_k` the
//! slope stays above `p / 2`, so `P` moves by more than the residual there and, `P` being monotone
//! on the range, the root lies within `2 eta` of `v_k`; Taylor's remainder puts the exact Newton
//! point within `M2 (2 eta)^2 / (2p) <= 4 M2 eta^2 / d` of the root. The computed step differs
//! from the exact one by at most `(ER + eta ED) / d` and three roundings (the quotient, the
//! difference, the final `x = v + 1/4`: `4u` with room); `1 - 16u` covers the rounding of the
//! check itself (at most five roundings a term). The check does not depend on how good the guess
//! was: it fails, and the iteration goes on, until a step is short enough. On the benchmark motion
//! the second step certifies 99.2% of the poses (the guesses are within about `1e-4`). A target not
//! certified within four steps continues with Newton's method safeguarded by bisection, which
//! stops certified or at the residual's rounding level (`|r| <= ER`, reported as not certified:
//! only where `sigma'` is so small that `ER / sigma'` exceeds `tau`; the residual is then as small
//! as `f64` can make it).
//!
//! **Affine maps** (every segment of the spline estimator, and the linear fallback) are inverted by
//! one multiplication: a map is affine when each Bernstein coefficient is within
//! `64 u (max(|s0|, |s1|) + (s1 - s0))` of the line through its ends — the rounding of the
//! coefficients' own construction at the magnitude of `s`: the map is that line, and
//! `x = y / (s1 - s0)` is its inverse to `2u`.
//!
//! The pose kernel ([`crate::pose_kernel`]) takes the half and `x` directly (`t = x` or `1 - x`),
//! so evaluation by time never rounds `1 - x` (only [`Inversion::t`] does, one rounding more).
//! [`TimeMap::locate4_fma`] runs the same operations on four targets in the lanes of AVX2
//! registers, bit for bit: a lane certified at step `k` keeps that step's result (the same source
//! is also compiled for AVX-512, [`TimeMap::locate4_avx512`]: its 32 registers and embedded
//! broadcasts, the same 256-bit arithmetic).

use crate::ddouble::DoubleDouble;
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
///
/// An affine map (every segment of the spline estimator) stores its Bernstein coefficients and
/// three numbers; a curved one also its two halves' inversion data (640 bytes), on the heap.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimeMap {
    /// Bernstein coefficients (degree 7; lower degrees elevated).
    pub bezier: [f64; 8],
    /// Which rule produced it.
    pub kind: TimeMapKind,
    /// What the inversion needs, derived from `bezier` (module documentation).
    #[serde(skip)]
    inverse: Inverse,
}

/// The bound the inversion certifies: `|t - sigma^-1(s)| <= 1e-13` (`t` in `[0, 1]`, so relative
/// to the segment), for the stored map and the given `s`.
pub const INVERSE_BOUND: f64 = 1e-13;

/// The bytes of a curved map's inversion data, held on the heap ([`TimeMap::heap_bytes`]).
pub const CURVED_INVERSE_BYTES: usize = core::mem::size_of::<[Half; 2]>();

/// The unit roundoff `u = 2^-53`.
const U: f64 = f64::EPSILON / 2.0;
/// Where the halves are centred (`v = x - CENTRE`).
const CENTRE: f64 = 0.25;
/// The range of `v` the bounds hold on: `x` in `[-1/256, 1/2 + 1/256]` (the root of a half lies
/// in `[0, 1/2]`, a rounding beyond at most; the margin lets iterates near an end be certified).
/// Below `x = 0` a half uses it only where `P' > 0` is proved there ([`Half::v_lo`]).
const V_LO: f64 = -0.25 - 1.0 / 256.0;
/// See [`V_LO`].
const V_HI: f64 = 0.25 + 1.0 / 256.0;
/// Largest `x` returned.
const X_MAX: f64 = CENTRE + V_HI;
/// Newton steps before a lane leaves the fast path (scalar and AVX2 alike).
const FAST_STEPS: usize = 4;
/// Steps of the safeguarded continuation at most.
const MAX_STEPS: usize = 64;
/// `eta d = ETA_FACTOR (|r| + tau d)` (module documentation).
const ETA_FACTOR: f64 = 2.001;
/// `ETA_FACTOR tau`.
const ETA_TAU: f64 = ETA_FACTOR * INVERSE_BOUND;
/// The right-hand side factor of the certificate: `(tau - 4u)(1 - 16u)`.
const CERT_RHS: f64 = (INVERSE_BOUND - 4.0 * U) * (1.0 - 16.0 * U);
/// `gamma_10 = 10u / (1 - 10u)`: Estrin's scheme of degree 7 rounds each term at most 10 times
/// without fused multiply-adds (7 with them; one constant serves both builds).
const GAMMA_10: f64 = 10.0 * U / (1.0 - 10.0 * U);

/// One half of the map as seen from its end (module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
struct Half {
    /// `P(x) = sum c_j v^j`, `v = x - 1/4`.
    c: [f64; 8],
    /// `P'(x) = sum d_j v^j`, `d_j = (j + 1) c_{j+1}` (`d_7 = 0`).
    d: [f64; 8],
    /// The first guesses, one per quarter (`y < c_0 = P(1/4)`, `y >= c_0`): `v = sum g_j w^j`,
    /// `w = y * scale + offset` in `[0, 1]` on the quarter.
    guess: [[f64; 8]; 2],
    /// `(scale, offset)` of each quarter's `w`.
    local: [[f64; 2]; 2],
    /// `ER`: bound on the error of a computed residual.
    er: f64,
    /// `ED`: bound on the error of a computed `P'`.
    ed: f64,
    /// `4 M2`, `M2 >= max |P''|` on `[V_LO, V_HI]`.
    m2: f64,
    /// The lower end of the range where `P` is proved increasing: `V_LO` when
    /// `P'(-1/4) - ED - M2 / 256 > 0` (then `P' > 0` on `[V_LO, -1/4]`; on `[-1/4, V_HI]`, inside
    /// `t` in `[0, 1]`, the Bernstein coefficients increase), `-1/4` otherwise.
    v_lo: f64,
}

/// The inversion data of a map (module documentation).
#[derive(Clone, Debug, PartialEq, Default)]
struct Inverse {
    /// `P_0` and `P_1`; `None` for an affine map (then `x = y * inv_len`), which needs neither.
    half: Option<Box<[Half; 2]>>,
    /// `y = s - sigma(0) >= split` selects half 1 (`split = P_0(1/2)`).
    split: f64,
    /// `1 / (s1 - s0)` for an affine map (`0` for a degenerate one).
    inv_len: f64,
}

/// Where a data parameter falls in a segment: the result of [`TimeMap::locate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inversion {
    /// The half: `0` for `t = x`, `1` for `t = 1 - x`.
    pub side: usize,
    /// `x` in `[0, 1/2 + 1/256]`.
    pub x: f64,
    /// Newton steps taken (0 for an affine map or a clamped parameter).
    pub steps: usize,
    /// Whether `|t - sigma^-1(s)| <= INVERSE_BOUND` is certified (always, except where the map is
    /// so slow that the residual's rounding alone exceeds it; see the module documentation).
    pub certified: bool,
}

impl Inversion {
    /// The local parameter `t` in `[0, 1]`.
    pub fn t(&self) -> f64 {
        if self.side == 0 { self.x } else { 1.0 - self.x }
    }
}

/// `x * y + z`, fused where `FMA` (which only code compiled with the `fma` target feature may ask
/// for: elsewhere `mul_add` is a slow library call).
#[inline(always)]
fn mad<const FMA: bool>(x: f64, y: f64, z: f64) -> f64 {
    if FMA { x.mul_add(y, z) } else { x * y + z }
}

/// `sum a_j x^j` (degree 7) by Estrin's scheme: three levels of multiply-adds.
#[inline(always)]
fn estrin7<const FMA: bool>(a: &[f64; 8], x: f64) -> f64 {
    let m = mad::<FMA>;
    let x2 = x * x;
    let x4 = x2 * x2;
    m(m(m(a[7], x, a[6]), x2, m(a[5], x, a[4])), x4, m(m(a[3], x, a[2]), x2, m(a[1], x, a[0])))
}

/// `(P(v) - y, P'(v))` of a half with `a0 = c_0 - y`, by Estrin's scheme (the rounding of either is
/// at most `gamma_10` times its terms' magnitudes).
#[inline(always)]
fn residual<const FMA: bool>(h: &Half, a0: f64, v: f64) -> (f64, f64) {
    let m = mad::<FMA>;
    let (c, d) = (&h.c, &h.d);
    let v2 = v * v;
    let v4 = v2 * v2;
    let r = m(m(m(c[7], v, c[6]), v2, m(c[5], v, c[4])), v4, m(m(c[3], v, c[2]), v2, m(c[1], v, a0)));
    let dr = m(m(d[6], v2, m(d[5], v, d[4])), v4, m(m(d[3], v, d[2]), v2, m(d[1], v, d[0])));
    (r, dr)
}

/// The certificate of the Newton step from the computed residual `r` and derivative `d` (module
/// documentation).
#[inline(always)]
fn certify<const FMA: bool>(h: &Half, r: f64, d: f64) -> bool {
    let m = mad::<FMA>;
    let a = m(ETA_FACTOR, r.abs(), ETA_TAU * d);
    let lhs = m(m(h.er, d, a * h.ed), d, h.m2 * a * a);
    d > 0.0 && lhs <= CERT_RHS * d * (d * d)
}

/// `v` clamped to `[V_LO, V_HI]` (NaN to `V_LO`: `max` returns the other operand).
#[inline(always)]
fn clamp_v(v: f64) -> f64 {
    #[allow(clippy::manual_clamp)]
    v.max(V_LO).min(V_HI)
}

/// Two unevaluated sums `hi + lo`, one per half (lane 0: the map from `t = 0`; lane 1: from
/// `t = 1`), for the conversion of the Bernstein coefficients: each operation acts on both lanes
/// (which the compiler pairs into SSE2 instructions). The additions are Dekker's (TwoSum of the
/// leading parts, the trailing parts added, FastTwoSum), whose error is at most
/// `3u^2 (|a| + |b|)` — absolute, in the operands' magnitude, which is all the bound of
/// [`Half::new`] needs (it counts `1e-24` of the largest magnitude), at half the cost of the
/// relative-accurate addition of [`crate::ddouble`].
#[derive(Clone, Copy, Debug, Default)]
struct Pair {
    hi: [f64; 2],
    lo: [f64; 2],
}

/// Knuth's TwoSum: `a + b = s + e` exactly.
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

impl Pair {
    /// The exact `a - b`, lane by lane.
    #[inline(always)]
    fn diff(a: [f64; 2], b: [f64; 2]) -> Self {
        let mut r = Pair::default();
        for k in 0..2 {
            (r.hi[k], r.lo[k]) = two_sum(a[k], -b[k]);
        }
        r
    }
    #[inline(always)]
    fn add(self, b: Pair) -> Pair {
        let mut r = Pair::default();
        for k in 0..2 {
            let (s, e) = two_sum(self.hi[k], b.hi[k]);
            let e = e + (self.lo[k] + b.lo[k]);
            r.hi[k] = s + e;
            r.lo[k] = e - (r.hi[k] - s);
        }
        r
    }
    #[inline(always)]
    fn neg(self) -> Pair {
        Pair { hi: self.hi.map(|x| -x), lo: self.lo.map(|x| -x) }
    }
    /// Times a power of two (exact).
    #[inline(always)]
    fn scale2(self, h: f64) -> Pair {
        Pair { hi: self.hi.map(|x| x * h), lo: self.lo.map(|x| x * h) }
    }
    /// Times a small integer `k` (the leading product exact by Dekker's TwoProduct).
    #[inline(always)]
    fn times(self, k: f64) -> Pair {
        let mut p = Pair::default();
        for l in 0..2 {
            let t = DoubleDouble::product(self.hi[l], k);
            (p.hi[l], p.lo[l]) = (t.hi, t.lo + self.lo[l] * k);
        }
        // Renormalise (FastTwoSum), as the additions expect.
        let mut r = Pair::default();
        for l in 0..2 {
            r.hi[l] = p.hi[l] + p.lo[l];
            r.lo[l] = p.lo[l] - (r.hi[l] - p.hi[l]);
        }
        r
    }
    /// Lane `k` rounded to `f64`.
    fn value(self, k: usize) -> f64 {
        self.hi[k] + self.lo[k]
    }
}

/// Taylor shift `p(v) -> p(v + h)` in place (Horner's scheme, `h` a power of two: exact scaling).
#[inline(always)]
fn shift(a: &mut [Pair; 8], h: f64) {
    for k in 0..7 {
        for i in (k..7).rev() {
            a[i] = a[i].add(a[i + 1].scale2(h));
        }
    }
}

/// `C(7, j)`.
const BINOMIAL_7: [f64; 8] = [1.0, 7.0, 21.0, 35.0, 35.0, 21.0, 7.0, 1.0];

/// The nodes of the first guess (degree 7: with degree 5, one target in 16 needs a third step on
/// the benchmark motion, against one in 200).
const GUESS_NODES: usize = 8;
/// The Chebyshev–Lobatto nodes of degree 7 on `[0, 1]`: `(1 - cos(i pi / 7)) / 2`.
const LOBATTO: [f64; GUESS_NODES] = [
    0.0,
    0.049_515_566_048_790_43,
    0.188_255_099_070_633_2,
    0.388_739_533_021_842_6,
    0.611_260_466_978_157_4,
    0.811_744_900_929_366_8,
    0.950_484_433_951_209_6,
    1.0,
];

impl Half {
    /// A half from its centred coefficients (rounded once from the exact ones), its range
    /// `y_max = P(1/2)` and the magnitude `mag` of the conversion's work (for its error term); the
    /// guesses are filled in by [`guesses`].
    #[inline(always)]
    fn new(c: &[f64; 8], y_max: f64, mag: f64) -> Self {
        let c = *c;
        let d: [f64; 8] = core::array::from_fn(|j| if j < 7 { (j + 1) as f64 * c[j + 1] } else { 0.0 });
        let mut powers = [1.0; 8];
        for j in 1..8 {
            powers[j] = powers[j - 1] * V_HI;
        }
        // `V_HI^j` rounded up to cover its rounding (`j` products).
        let pow = |j: usize| powers[j] * (1.0 + 8.0 * U);
        let terms: f64 = (1..8).map(|j| c[j].abs() * pow(j)).sum();
        let dterms: f64 = (0..7).map(|j| d[j].abs() * pow(j)).sum();
        let m2: f64 = (2..8).map(|j| (j * (j - 1)) as f64 * c[j].abs() * pow(j - 2)).sum::<f64>() * (1.0 + 4.0 * U);
        // The pairs' work: about 90 additions, each within 3u^2 of its operands' magnitude (at most
        // about 50 mag after the shift), amplified at most 50 times by what follows: 1e-24 mag is
        // far above it.
        let dd = 1e-24 * mag;
        // The targets of the half: up to `y_max` and the rounding of the side's choice.
        let y_hi = y_max + 8.0 * U * mag;
        let w = c[0].abs().max((y_hi - c[0]).abs());
        // The target's subtraction (u y), `a0 = c0 - y` (u |a0|), the coefficients (u each, and
        // `c0`), Estrin's scheme; every bound inflated by 64u for its own rounding.
        let grow = 1.0 + 64.0 * U;
        let er = (GAMMA_10 * (w + terms) + U * (y_hi + w + c[0].abs() + terms) + dd) * grow;
        // `d_j = (j + 1) c_{j+1}` rounds twice (the coefficient, the product).
        let ed = ((GAMMA_10 + 2.0 * U) * dterms + dd) * grow;
        // `ER >= 2 tau ED` makes `d >= 2 ED` follow from the certificate.
        let er = er.max(2.0 * INVERSE_BOUND * ed * grow);
        let start = estrin7::<false>(&d, -CENTRE) - ed - m2 * (1.0 / 256.0) * grow;
        let v_lo = if start > 0.0 { V_LO } else { -CENTRE };
        Half { c, d, guess: [[0.0; 8]; 2], local: [[0.0; 2]; 2], er, ed, m2: 4.0 * m2 * grow, v_lo }
    }

    /// The first guess of [`guesses`] where the interpolation at nodes in `v` swings out of the
    /// quarter `v` in `[vs[0], vs[1]]` (`y` from `ys[0]` to `ys[1]`): the nodes at the Lobatto
    /// points in `w` instead, each inner `v_i` found by bisection on `P` (32 steps, to `2^-34` of
    /// the quarter: one quarter in 200 needs this, and it is only a guess), kept under the same
    /// test; failing it again, the line.
    #[cold]
    fn guess_by_bisection(c: &[f64; 8], vs: [f64; 2], ys: [f64; 2]) -> [f64; 8] {
        let linear = [vs[0], vs[1] - vs[0], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let scale = 1.0 / (ys[1] - ys[0]);
        if !(scale > 0.0 && scale.is_finite()) {
            return linear;
        }
        let w_of = |v: f64| (estrin7::<false>(c, v) - ys[0]) * scale;
        let v: [f64; 8] = core::array::from_fn(|i| {
            let (mut lo, mut hi) = (vs[0], vs[1]);
            if i == 0 || i == 7 {
                return vs[i / 7];
            }
            for _ in 0..32 {
                let mid = 0.5 * (lo + hi);
                if w_of(mid) < LOBATTO[i] { lo = mid } else { hi = mid }
            }
            0.5 * (lo + hi)
        });
        interpolate(&LOBATTO, &v).filter(|g| within(g, vs)).unwrap_or(linear)
    }
}

/// Whether the guess `g` (powers of `w` on `[0, 1]`) stays within an eighth of the quarter's width
/// of the quarter `[vs[0], vs[1]]`, as its Bernstein coefficients (which bound it) show.
#[inline(always)]
fn within(g: &[f64; 8], vs: [f64; 2]) -> bool {
    let margin = 0.125 * (vs[1] - vs[0]);
    to_bernstein(g).iter().all(|x| *x >= vs[0] - margin && *x <= vs[1] + margin)
}

/// The first guesses of the four quarters (half 0's `x < 1/4`, `x >= 1/4`, then half 1's), each
/// `v(y)` in powers of the quarter's `w = (y - ys[0]) / (ys[1] - ys[0])` (`ys` = `[0, c_0]` or
/// `[c_0, y_max]`, `c_0 = P(1/4)`): the polynomial of degree 7 through the points `(w(P(v_i)), v_i)`
/// at the Chebyshev–Lobatto nodes `v_i` of the quarter (no inversion needed). Where `P` is far
/// from linear on the quarter (its `w` at those nodes crowd at one end) that polynomial can swing
/// far out of the quarter between the nodes: it is kept when the nodes' `w` keep every gap at least
/// a quarter of the Lobatto gap, or else when [`within`] it; otherwise
/// [`Half::guess_by_bisection`] takes over. The four are computed side by side, each step a loop
/// over the quarters (which the compiler turns into SIMD: one AVX2 register in
/// [`Inverse::build_avx2`], SSE2 pairs on the baseline x86_64).
#[inline(always)]
fn guesses(half: &mut [Half; 2], y_max: [f64; 2]) {
    const Q: usize = 4;
    let h = |q: usize| q / 2;
    let (c00, c10) = (half[0].c[0], half[1].c[0]);
    let ys0 = [0.0, c00, 0.0, c10];
    let ys1 = [c00, y_max[0], c10, y_max[1]];
    let scale: [f64; Q] = core::array::from_fn(|q| 1.0 / (ys1[q] - ys0[q]));
    // Coefficients by lane: `c[j][q]` of the quarter's half.
    let c: [[f64; Q]; 8] = core::array::from_fn(|j| [half[0].c[j], half[0].c[j], half[1].c[j], half[1].c[j]]);
    let v = NODES.v;
    let mut w = [[0.0; Q]; 8];
    w[7] = [1.0; Q];
    // `w` at the inner nodes (written out: as a loop, it is neither unrolled nor its lanes paired).
    let w_at = |i: usize| -> [f64; Q] {
        let (x, x2, x4) = (v[i], NODES.v2[i], NODES.v4[i]);
        let hi = mad4(mad4(mad4(c[7], x, c[6]), x2, mad4(c[5], x, c[4])), x4, [0.0; Q]);
        let lo = mad4(mad4(c[3], x, c[2]), x2, mad4(c[1], x, c[0]));
        core::array::from_fn(|q| ((hi[q] + lo[q]) - ys0[q]) * scale[q])
    };
    (w[1], w[2], w[3], w[4], w[5], w[6]) = (w_at(1), w_at(2), w_at(3), w_at(4), w_at(5), w_at(6));
    // Newton's divided differences of `v` over `w`, then the Newton form expanded, lane by lane.
    let mut dd = v;
    for j in 1..8 {
        for i in (j..8).rev() {
            for q in 0..Q {
                dd[i][q] = (dd[i][q] - dd[i - 1][q]) / (w[i][q] - w[i - j][q]);
            }
        }
    }
    let mut g = [[0.0; Q]; 8];
    g[0] = dd[7];
    for k in (0..7).rev() {
        for i in (1..8).rev() {
            for q in 0..Q {
                g[i][q] = g[i - 1][q] - w[k][q] * g[i][q];
            }
        }
        for q in 0..Q {
            g[0][q] = dd[k][q] - w[k][q] * g[0][q];
        }
    }
    // Nodes spaced within a factor 4 of the Lobatto spacing (each gap at least a quarter of its
    // Lobatto gap, hence none much wider either: they sum to 1 alike) interpolate tamely; only
    // crowded nodes need the test of `within`.
    let mut spaced = [true; Q];
    let mut increasing = [true; Q];
    for i in 0..7 {
        for q in 0..Q {
            spaced[q] &= (w[i + 1][q] - w[i][q]) * 4.0 >= LOBATTO[i + 1] - LOBATTO[i];
            increasing[q] &= w[i + 1][q] > w[i][q];
        }
    }
    let mut finite = [true; Q];
    for gj in &g {
        for q in 0..Q {
            finite[q] &= gj[q].is_finite();
        }
    }
    for q in 0..Q {
        let gq: [f64; 8] = core::array::from_fn(|j| g[j][q]);
        let ok = scale[q] > 0.0 && scale[q].is_finite();
        let hq = &mut half[h(q)];
        hq.local[q % 2] = if ok { [scale[q], -ys0[q] * scale[q]] } else { [0.0, 0.0] };
        hq.guess[q % 2] = if ok && increasing[q] && finite[q] && (spaced[q] || within(&gq, VS[q])) {
            gq
        } else {
            Half::guess_by_bisection(&hq.c, VS[q], [ys0[q], ys1[q]])
        };
    }
}

/// `a b + c`, lane by lane (not fused).
#[inline(always)]
fn mad4(a: [f64; 4], b: [f64; 4], c: [f64; 4]) -> [f64; 4] {
    [a[0] * b[0] + c[0], a[1] * b[1] + c[1], a[2] * b[2] + c[2], a[3] * b[3] + c[3]]
}

/// The quarters of [`guesses`] in `v`: half 0's `x < 1/4`, `x >= 1/4`, then half 1's.
const VS: [[f64; 2]; 4] = [[-CENTRE, 0.0], [0.0, CENTRE], [-CENTRE, 0.0], [0.0, CENTRE]];

/// The Lobatto nodes of the quarters of [`guesses`] (`v[i][q]`) and their squares and fourth
/// powers, computed at compile time as they were at run time (the same roundings).
struct Nodes {
    v: [[f64; 4]; 8],
    v2: [[f64; 4]; 8],
    v4: [[f64; 4]; 8],
}

const NODES: Nodes = {
    let mut n = Nodes { v: [[0.0; 4]; 8], v2: [[0.0; 4]; 8], v4: [[0.0; 4]; 8] };
    let mut i = 0;
    while i < 8 {
        let mut q = 0;
        while q < 4 {
            let x = VS[q][0] + (VS[q][1] - VS[q][0]) * LOBATTO[i];
            n.v[i][q] = x;
            n.v2[i][q] = x * x;
            n.v4[i][q] = n.v2[i][q] * n.v2[i][q];
            q += 1;
        }
        i += 1;
    }
    n
};

/// The Bernstein coefficients (degree 7, on `[0, 1]`) of `sum a_k w^k`:
/// `b_i = sum_{k <= i} C(i, k) / C(7, k) a_k`.
#[inline(always)]
fn to_bernstein(a: &[f64; 8]) -> [f64; 8] {
    // b_i from b_{i-1}: the ratios C(i, k) / C(7, k) by Pascal's rule on the scaled coefficients
    // a_k / C(7, k) (de Casteljau's view: b_i = sum_k C(i, k) e_k with e_k = a_k / C(7, k)).
    const INV: [f64; 8] = [1.0, 1.0 / 7.0, 1.0 / 21.0, 1.0 / 35.0, 1.0 / 35.0, 1.0 / 21.0, 1.0 / 7.0, 1.0];
    let e: [f64; 8] = core::array::from_fn(|k| a[k] * INV[k]);
    // Row i of Pascal's triangle applied to `e`, built incrementally.
    let mut row = [0.0; 8];
    core::array::from_fn(|i| {
        // row_k <- row_k + row_{k-1} (C(i, k) = C(i-1, k) + C(i-1, k-1)), starting from C(0,0)=1.
        for k in (1..=i).rev() {
            row[k] += row[k - 1];
        }
        row[0] = 1.0;
        (0..=i).map(|k| row[k] * e[k]).sum()
    })
}

/// The power coefficients of the polynomial of degree `N - 1` through `(w_i, v_i)` (Newton's
/// divided differences, expanded; zeros above degree `N - 1`), if the `w_i` increase and the result
/// is finite.
#[inline]
fn interpolate<const N: usize>(w: &[f64; N], v: &[f64; N]) -> Option<[f64; 8]> {
    if !w.windows(2).all(|p| p[1] > p[0]) {
        return None;
    }
    let mut dd = *v;
    for j in 1..N {
        for i in (j..N).rev() {
            dd[i] = (dd[i] - dd[i - 1]) / (w[i] - w[i - j]);
        }
    }
    let mut g = [0.0; 8];
    g[0] = dd[N - 1];
    for k in (0..N - 1).rev() {
        // g <- g (w - w_k) + dd_k
        for i in (1..N).rev() {
            g[i] = g[i - 1] - w[k] * g[i];
        }
        g[0] = dd[k] - w[k] * g[0];
    }
    g.iter().all(|x| x.is_finite()).then_some(g)
}

impl Inverse {
    /// The inversion data of the map with Bernstein coefficients `b` (module documentation). On
    /// x86_64 CPUs with AVX2 this runs a copy of [`Inverse::build`] compiled for them (the same
    /// operations, bit for bit: Rust never fuses or reorders floating-point operations, so target
    /// features change only the instructions, here VEX's three operands and the four quarters of
    /// [`guesses`] in one register).
    fn new(b: &[f64; 8]) -> Self {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked on the line above).
            return unsafe { Self::build_avx2(b) };
        }
        Self::build(b)
    }

    /// [`Inverse::build`] compiled for AVX2.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn build_avx2(b: &[f64; 8]) -> Self {
        Self::build(b)
    }

    /// [`Inverse::new`] for any CPU.
    #[inline(always)]
    fn build(b: &[f64; 8]) -> Self {
        let (s0, s1) = (b[0], b[7]);
        let len = s1 - s0;
        let tol = 64.0 * U * (s0.abs().max(s1.abs()) + len.abs());
        let affine = (1..7).all(|i| ((b[i] - s0) - len * (i as f64 / 7.0)).abs() <= tol);
        // Every map `TimeMap::new` makes increases; were one not to, the argument of the
        // certificate would not hold: it is then inverted as the line through its ends.
        if affine || !increasing(b) || !(len > 0.0) || !len.is_finite() {
            let inv_len = if len > 0.0 && len.is_finite() { 1.0 / len } else { 0.0 };
            return Inverse { half: None, inv_len, split: 0.5 * len };
        }
        // Power coefficients of `sigma(x) - s0` (lane 0) and of `sigma(1 - x) - s1` (lane 1: the
        // Bernstein coefficients reversed) at x = 0, by forward differences (the first exact:
        // TwoSum): `a_j = C(7, j) Delta^j b_0`. Half 1 is `P_1 = -(sigma(1 - x) - s1)`.
        let mut diff = [Pair::default(); 8];
        for i in 0..7 {
            diff[i] = Pair::diff([b[i + 1], b[6 - i]], [b[i], b[7 - i]]);
        }
        let mut a = [Pair::default(); 8];
        a[1] = diff[0].times(7.0);
        for j in 2..8 {
            for i in 0..8 - j {
                diff[i] = diff[i + 1].add(diff[i].neg());
            }
            a[j] = diff[0].times(BINOMIAL_7[j]);
        }
        for x in &mut a {
            (x.hi[1], x.lo[1]) = (-x.hi[1], -x.lo[1]);
        }
        let mag: f64 = a.iter().map(|x| x.hi[0].abs() + x.hi[1].abs()).sum::<f64>() + len;
        // Centred at x = 1/4 (exact scalings).
        shift(&mut a, 0.25);
        let c0: [f64; 8] = a.map(|x| x.value(0));
        let c1: [f64; 8] = a.map(|x| x.value(1));
        // y_max of half 0: P_0(1/2) = sum c_j 4^-j; of half 1: s1 - s0 - that.
        let mut mid = a[7];
        for j in (0..7).rev() {
            mid = mid.scale2(0.25).add(a[j]);
        }
        let full = Pair::diff([s1, s1], [s0, s0]);
        let (y0, y1) = (mid.value(0), full.add(mid.neg()).value(0));
        let mut half = Box::new([Half::new(&c0, y0, mag), Half::new(&c1, y1, mag)]);
        guesses(&mut half, [y0, y1]);
        Inverse { half: Some(half), split: y0, inv_len: 0.0 }
    }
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

    /// The inversion of `s` (module documentation): the half, `x`, the steps taken and whether the
    /// bound [`INVERSE_BOUND`] is certified. `s` below `sigma(0)` (or NaN) gives `t = 0`, above
    /// `sigma(1)` gives `t = 1`. On x86_64 CPUs with FMA this runs the fused build, the one the batch
    /// evaluation ([`TimeMap::locate4_fma`]) matches bit for bit.
    pub fn locate(&self, s: f64) -> Inversion {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has FMA (checked on the line above).
            return unsafe { self.locate_fma(s) };
        }
        self.locate_with::<false>(s)
    }

    /// [`TimeMap::locate`] compiled with fused multiply-adds.
    ///
    /// # Safety
    /// The CPU must support FMA (`std::arch::is_x86_feature_detected!("fma")`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    #[inline]
    pub fn locate_fma(&self, s: f64) -> Inversion {
        self.locate_with::<true>(s)
    }

    /// [`TimeMap::locate`] without fused multiply-adds (any CPU).
    pub fn locate_portable(&self, s: f64) -> Inversion {
        self.locate_with::<false>(s)
    }

    /// The `t` in `[0, 1]` with `sigma(t) = s` (clamped), certified to [`INVERSE_BOUND`] as
    /// [`TimeMap::locate`] reports it; without fused multiply-adds (any CPU).
    pub fn invert(&self, s: f64) -> f64 {
        self.locate_with::<false>(s).t()
    }

    /// [`TimeMap::invert`] compiled with fused multiply-adds (x86_64 CPUs with FMA).
    ///
    /// # Safety
    /// The CPU must support FMA (`std::arch::is_x86_feature_detected!("fma")`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    #[inline]
    pub fn invert_fma(&self, s: f64) -> f64 {
        self.locate_with::<true>(s).t()
    }

    /// [`TimeMap::invert`] and the number of Newton steps it took.
    pub fn invert_counting(&self, s: f64) -> (f64, usize) {
        let r = self.locate_with::<false>(s);
        (r.t(), r.steps)
    }

    /// The bytes this map holds on the heap: [`CURVED_INVERSE_BYTES`] for a curved map (its
    /// halves' inversion data), none for an affine one.
    pub fn heap_bytes(&self) -> usize {
        if self.inverse.half.is_some() { CURVED_INVERSE_BYTES } else { 0 }
    }

    /// Whether the map is affine, inverted by one multiplication (module documentation).
    pub fn is_affine(&self) -> bool {
        self.inverse.half.is_none()
    }

    #[inline(always)]
    pub(crate) fn locate_with<const FMA: bool>(&self, s: f64) -> Inversion {
        let (s0, s1) = (self.bezier[0], self.bezier[7]);
        let clamped = |side| Inversion { side, x: 0.0, steps: 0, certified: true };
        if !(s >= s0) {
            return clamped(0);
        }
        if !(s <= s1) {
            return clamped(1);
        }
        let inv = &self.inverse;
        let y0 = s - s0;
        let side = usize::from(y0 >= inv.split);
        let y = if side == 0 { y0 } else { s1 - s };
        let Some(halves) = &inv.half else {
            return Inversion { side, x: (y * inv.inv_len).min(X_MAX), steps: 0, certified: true };
        };
        if y == 0.0 {
            // `s` is the end itself: `P(0) = 0` exactly, so `x = 0` is the root, exactly.
            return Inversion { side, x: 0.0, steps: 0, certified: true };
        }
        let h = &halves[side];
        let a0 = h.c[0] - y;
        let q = usize::from(y >= h.c[0]);
        let w = mad::<FMA>(y, h.local[q][0], h.local[q][1]);
        let v0 = estrin7::<FMA>(&h.guess[q], w);
        // The first step is not certified (it seldom would be, and the batch path does not test it:
        // a test whose outcome varies is a mispredicted branch).
        let (r, d) = residual::<FMA>(h, a0, v0);
        let mut v = v0 - r / d;
        for step in 2..=FAST_STEPS {
            let (r, d) = residual::<FMA>(h, a0, v);
            let next = v - r / d;
            // The certificate's argument needs `v` in the clamp range (not clamped on the way: a
            // clamp would lengthen every pose's chain of dependent operations).
            if certify::<FMA>(h, r, d) && (h.v_lo..=V_HI).contains(&v) {
                return Inversion { side, x: next + CENTRE, steps: step, certified: true };
            }
            v = next;
        }
        Self::safeguarded::<FMA>(h, side, a0, clamp_v(v))
    }

    /// Newton's method safeguarded by bisection on the bracket `[v_lo, V_HI]` (`P` increases), from
    /// `v` after the fast steps: until a step is certified, or the residual reaches its rounding
    /// level `ER` (not certified), or `MAX_STEPS`.
    #[cold]
    #[inline(never)]
    fn safeguarded<const FMA: bool>(h: &Half, side: usize, a0: f64, mut v: f64) -> Inversion {
        let (mut lo, mut hi) = (h.v_lo, V_HI);
        v = v.max(lo);
        for step in FAST_STEPS + 1..=MAX_STEPS {
            let (r, d) = residual::<FMA>(h, a0, v);
            let q = r / d;
            let newton = v - q;
            let inside = newton >= lo && newton <= hi;
            if inside && certify::<FMA>(h, r, d) {
                return Inversion { side, x: newton + CENTRE, steps: step, certified: true };
            }
            if !(r.abs() > h.er) {
                return Inversion { side, x: v + CENTRE, steps: step, certified: false };
            }
            if r < 0.0 {
                lo = v;
            } else {
                hi = v;
            }
            let next = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            if next == v {
                return Inversion { side, x: v + CENTRE, steps: step, certified: false };
            }
            v = next;
        }
        Inversion { side, x: v + CENTRE, steps: MAX_STEPS, certified: false }
    }

    /// [`TimeMap::locate`] of four data parameters at once in the lanes of AVX2 registers, all in
    /// `[sigma(0), sigma(1)]`: the halves (a bit per lane), the `x` and the lanes certified within
    /// the fast steps (a bit per lane). A lane certified reproduces [`TimeMap::locate_fma`] bit
    /// for bit; one that is not must be located again by it (it then continues safeguarded).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`crate::pose_kernel::has_avx2_fma`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub fn locate4_fma(&self, s: [f64; 4]) -> (u32, [f64; 4], u32) {
        use std::arch::x86_64::*;
        // SAFETY: `s` is four readable `f64`.
        let (sides, x, certified) = lanes_avx2::locate4(self, unsafe { _mm256_loadu_pd(s.as_ptr()) });
        let mut out = [0.0; 4];
        // SAFETY: `out` is four writable `f64`.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), x) };
        (sides, out, certified)
    }

    /// [`TimeMap::locate4_fma`] compiled with AVX-512 (F and VL) as well: the same 256-bit
    /// operations with AVX-512's 32 registers and embedded broadcasts, the same results bit for bit.
    ///
    /// # Safety
    /// The CPU must support AVX2, FMA, AVX-512F and AVX-512VL.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl")]
    pub fn locate4_avx512(&self, s: [f64; 4]) -> (u32, [f64; 4], u32) {
        use std::arch::x86_64::*;
        // SAFETY: `s` is four readable `f64`.
        let (sides, x, certified) = lanes_avx512::locate4(self, unsafe { _mm256_loadu_pd(s.as_ptr()) });
        let mut out = [0.0; 4];
        // SAFETY: `out` is four writable `f64`.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), x) };
        (sides, out, certified)
    }
}

/// The four-lane inversion ([`TimeMap::locate4_fma`]), one module per set of target features
/// (the same source, compiled for AVX2 and FMA, and for AVX-512 as well).
#[cfg(target_arch = "x86_64")]
macro_rules! four_lanes {
    ($module:ident, $features:literal) => {
        #[doc = concat!("The four-lane inversion compiled for `", $features, "`.")]
        pub(crate) mod $module {
            use super::*;
            use std::arch::x86_64::*;

            /// [`TimeMap::locate4_fma`] on a register, `x` returned in one.
            #[target_feature(enable = $features)]
            #[inline]
            pub(crate) fn locate4(map: &TimeMap, sv: __m256d) -> (u32, __m256d, u32) {
                let inv = &map.inverse;
                let y0 = _mm256_sub_pd(sv, _mm256_set1_pd(map.bezier[0]));
                let upper = _mm256_cmp_pd::<_CMP_GE_OQ>(y0, _mm256_set1_pd(inv.split));
                let y = _mm256_blendv_pd(y0, _mm256_sub_pd(_mm256_set1_pd(map.bezier[7]), sv), upper);
                let sides = _mm256_movemask_pd(upper) as u32;
                let Some(halves) = &inv.half else {
                    let x = _mm256_min_pd(_mm256_mul_pd(y, _mm256_set1_pd(inv.inv_len)), _mm256_set1_pd(X_MAX));
                    return (sides, x, 0b1111);
                };
                let [h0, h1] = &**halves;
                let quarter = _mm256_blendv_pd(_mm256_set1_pd(h0.c[0]), _mm256_set1_pd(h1.c[0]), upper);
                let second = _mm256_cmp_pd::<_CMP_GE_OQ>(y, quarter);
                let quarters = _mm256_movemask_pd(second) as u32;
                let (x, done) = match (sides, quarters) {
                    // Every lane in one half and one quarter (almost every group of times in order): the
                    // coefficients are broadcast from memory where they are used.
                    (0 | 0b1111, 0 | 0b1111) => {
                        let h = &halves[(sides & 1) as usize];
                        let q = (quarters & 1) as usize;
                        // Each constant read where it is used (`j` is a constant at every use).
                        let k = |j: usize| match j {
                            0 => h.local[q][0],
                            1 => h.local[q][1],
                            2 => h.er,
                            3 => h.ed,
                            4 => h.m2,
                            _ => h.v_lo,
                        };
                        newton4(
                            |j| _mm256_set1_pd(h.c[j]),
                            |j| _mm256_set1_pd(h.d[j]),
                            |j| _mm256_set1_pd(h.guess[q][j]),
                            |j| _mm256_set1_pd(k(j)),
                            y,
                        )
                    }
                    // Lanes in different halves or quarters: out of line, so that the common case keeps
                    // the registers.
                    _ => mixed(h0, h1, upper, second, y),
                };
                // A target at the end itself is `x = 0` exactly (as in the scalar path).
                let end = _mm256_cmp_pd::<_CMP_EQ_OQ>(y, _mm256_setzero_pd());
                let x = _mm256_blendv_pd(_mm256_add_pd(x, _mm256_set1_pd(CENTRE)), _mm256_setzero_pd(), end);
                (sides, x, _mm256_movemask_pd(_mm256_or_pd(done, end)) as u32)
            }

            /// The lanes of [`locate4`] that straddle halves or quarters: each coefficient
            /// blended from the halves' (`upper`) and quarters' (`second`).
            #[target_feature(enable = $features)]
            #[inline(never)]
            fn mixed(h0: &Half, h1: &Half, upper: __m256d, second: __m256d, y: __m256d) -> (__m256d, __m256d) {
                let pick = |a: f64, b: f64| _mm256_blendv_pd(_mm256_set1_pd(a), _mm256_set1_pd(b), upper);
                let pick4 = |a: [f64; 4]| {
                    let q0 = _mm256_blendv_pd(_mm256_set1_pd(a[0]), _mm256_set1_pd(a[1]), second);
                    let q1 = _mm256_blendv_pd(_mm256_set1_pd(a[2]), _mm256_set1_pd(a[3]), second);
                    _mm256_blendv_pd(q0, q1, upper)
                };
                let quad = |f: fn(&Half, usize) -> f64| pick4([f(h0, 0), f(h0, 1), f(h1, 0), f(h1, 1)]);
                let c: [__m256d; 8] = core::array::from_fn(|j| pick(h0.c[j], h1.c[j]));
                let d: [__m256d; 8] = core::array::from_fn(|j| pick(h0.d[j], h1.d[j]));
                let g: [__m256d; 8] =
                    core::array::from_fn(|j| pick4([h0.guess[0][j], h0.guess[1][j], h1.guess[0][j], h1.guess[1][j]]));
                let k = [
                    quad(|h, q| h.local[q][0]),
                    quad(|h, q| h.local[q][1]),
                    pick(h0.er, h1.er),
                    pick(h0.ed, h1.ed),
                    pick(h0.m2, h1.m2),
                    pick(h0.v_lo, h1.v_lo),
                ];
                newton4(|j| c[j], |j| d[j], |j| g[j], |j| k[j], y)
            }

            /// The guess and the steps of [`TimeMap::locate4_fma`] on four lanes (those of
            /// [`TimeMap::locate`], operation for operation), the coefficients of each lane's half given by
            /// `c(j)` (`c_j`), `d(j)` (`d_j`), `g(j)` (the guess's) and `k(j)`
            /// (`w`'s scale and offset, `ER`, `ED`, `4 M2`, `v_lo`): each lane's certified `v` (before adding `1/4`)
            /// and the certified lanes.
            #[target_feature(enable = $features)]
            #[inline]
            fn newton4(
                c: impl Fn(usize) -> __m256d,
                d: impl Fn(usize) -> __m256d,
                g: impl Fn(usize) -> __m256d,
                k: impl Fn(usize) -> __m256d,
                y: __m256d,
            ) -> (__m256d, __m256d) {
                let fma = |a, b, c| _mm256_fmadd_pd(a, b, c);
                let w = fma(y, k(0), k(1));
                let w2 = _mm256_mul_pd(w, w);
                let w4 = _mm256_mul_pd(w2, w2);
                let v0 = fma(
                    fma(fma(g(7), w, g(6)), w2, fma(g(5), w, g(4))),
                    w4,
                    fma(fma(g(3), w, g(2)), w2, fma(g(1), w, g(0))),
                );
                let a0 = _mm256_sub_pd(c(0), y);
                // `(P(v) - y, P'(v))`.
                let residual = |v: __m256d| {
                    let v2 = _mm256_mul_pd(v, v);
                    let v4 = _mm256_mul_pd(v2, v2);
                    let r = fma(
                        fma(fma(c(7), v, c(6)), v2, fma(c(5), v, c(4))),
                        v4,
                        fma(fma(c(3), v, c(2)), v2, fma(c(1), v, a0)),
                    );
                    let dr =
                        fma(fma(d(6), v2, fma(d(5), v, d(4))), v4, fma(fma(d(3), v, d(2)), v2, fma(d(1), v, d(0))));
                    (r, dr)
                };
                // The first step, not certified.
                let v1 = {
                    let (r, dr) = residual(v0);
                    _mm256_sub_pd(v0, _mm256_div_pd(r, dr))
                };
                // A Newton step and its certificate, on `(v, x, done)`: a lane certified earlier keeps its
                // result `x`.
                let step = |(v, x, done): (__m256d, __m256d, __m256d)| {
                    let (r, dr) = residual(v);
                    let next = _mm256_sub_pd(v, _mm256_div_pd(r, dr));
                    // The certificate, from `r` and `d` (no wait for the quotient).
                    let abs = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
                    let a = fma(
                        _mm256_set1_pd(ETA_FACTOR),
                        _mm256_and_pd(r, abs),
                        _mm256_mul_pd(_mm256_set1_pd(ETA_TAU), dr),
                    );
                    let lhs = fma(fma(k(2), dr, _mm256_mul_pd(a, k(3))), dr, _mm256_mul_pd(_mm256_mul_pd(k(4), a), a));
                    let rhs = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(CERT_RHS), dr), _mm256_mul_pd(dr, dr));
                    let inside = _mm256_and_pd(
                        _mm256_and_pd(
                            _mm256_cmp_pd::<_CMP_GE_OQ>(v, k(5)),
                            _mm256_cmp_pd::<_CMP_LE_OQ>(v, _mm256_set1_pd(V_HI)),
                        ),
                        _mm256_cmp_pd::<_CMP_GT_OQ>(dr, _mm256_setzero_pd()),
                    );
                    let ok = _mm256_and_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(lhs, rhs), inside);
                    (next, _mm256_blendv_pd(x, next, _mm256_andnot_pd(done, ok)), _mm256_or_pd(done, ok))
                };
                // The first Newton step without a branch (it certifies almost every lane), then more only if
                // needed.
                let mut state = step((v1, _mm256_setzero_pd(), _mm256_setzero_pd()));
                for _ in 3..=FAST_STEPS {
                    if _mm256_movemask_pd(state.2) == 0b1111 {
                        break;
                    }
                    state = step(state);
                }
                (state.1, state.2)
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
four_lanes!(lanes_avx2, "avx2,fma");
#[cfg(target_arch = "x86_64")]
four_lanes!(lanes_avx512, "avx2,fma,avx512f,avx512vl");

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
