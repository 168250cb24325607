//! The approximation order of the G^3 spline motion, measured.
//!
//! Samples the smooth motion of the paper's Example 1 (curve (38), with its exact derivatives)
//! at spacings h = 1, 1/2, ..., 1/32 of its parameter over [0, 5], builds the G^3 spline, and
//! measures the largest rotation angle between it and the original:
//!
//! - *geometric* error: for points of the spline, the angle to the nearest orientation of the
//!   original (geometric interpolation reparameterises; this is the distance the conjectured
//!   order 8 is about);
//! - error *at equal time*: the spline evaluated through its time map (see `timing.rs`) against
//!   the original at the same parameter.
//!
//! Beside it, on the same keyframes: the G^3 spline built from orientations and velocities alone
//! (`U^[2]`, `U^[3]` estimated, Algorithm 1 where needed), the G^3 spline from poses and times
//! alone with the default settings (the spline estimator), scipy's `RotationSpline` and `Slerp`,
//! the C^1 cubic Hermite quaternion spline with the same velocities, renormalised, and Shoemake's
//! SQUAD.
//!
//! A second data set: the torque-free rigid body of `examples::TorqueFreeBody` (Euler's
//! equations, ballistic centre), sampled at h = 1/2, ..., 1/32 s over 4 s, with the same
//! interpolants from its poses (Hermite with the exact velocities) and the centre error.
//!
//! A third: the same body sampled like a motion capture, keyframes every stride-th sample of a
//! fine integration (33 to 801 keyframes) with Gaussian noise of 1e-4 to 1e-2 on orientations and
//! centres (a fixed seed), the default, RotationSpline, Slerp and SQUAD against the noise-free
//! truth at every one of its samples, with the default's inner knots, admissibility, smallest
//! `|q|^2` and largest angular speed.
//!
//! `cargo run --release -p g3motion-studies --bin approximation-order -- docs/` writes
//! `docs/approximation-order.md`, `docs/approximation-order.png` and
//! `docs/approximation-order-rigid-body.png`. scipy runs in the Python environment of the
//! benchmark comparison (`--venv DIR`, default `$CARGO_TARGET_DIR/bench-venv` or
//! `target/bench-venv`, made when missing); `--no-scipy` leaves its columns out.

use anyhow::{Context, Result};
use g3motion_solver::examples::{TorqueFreeBody, curve38};
use g3motion_solver::prepare::U3Mode;
use g3motion_solver::quat::{from_dquat, mul};
use g3motion_solver::{Keyframe, Motion, Project};
use g3motion_studies::args::Args;
use g3motion_studies::compare::format::observed_orders;
use g3motion_studies::compare::python::{self, Keyed, ScipyAt, Versions};
use g3motion_studies::interpolants::{Squad, hermite};
use g3motion_studies::plot::{Series, loglog};
use g3motion_studies::rotation_angle;
use glam::{DVec3, DVec4};
use plotters::style::RGBColor;
use std::fmt::Write as _;
use std::path::Path;

const S_END: f64 = 5.0;
const SAMPLES_PER_SEGMENT: usize = 16;
/// The rigid body: keyframes from `TorqueFreeBody::new(BODY_SAMPLES, BODY_DT)` (4 s) at these
/// strides (h = 1/2 .. 1/32 s) ...
const BODY_SAMPLES: usize = 256;
const BODY_DT: f64 = 1.0 / 64.0;
const BODY_STRIDES: [usize; 5] = [32, 16, 8, 4, 2];
/// ... and the truth from a second integration, `BODY_FINE` times finer: 16 samples per segment at
/// the finest spacing.
const BODY_FINE: usize = 8;
/// Capture-like noisy samples of the same body: keyframes every stride-th sample of
/// `TorqueFreeBody::new(NOISY_SAMPLES, NOISY_DT)` (4 s, 8001 samples, the truth; 33, 161, 401 and
/// 801 keyframes) ...
const NOISY_SAMPLES: usize = 8000;
const NOISY_DT: f64 = 0.0005;
const NOISY_STRIDES: [usize; 4] = [250, 50, 20, 10];
/// ... with noise of these standard deviations (radians per axis of the rotation vector, length
/// units per axis of the centre), every case drawn from the generator seeded with `NOISY_SEED`.
const NOISY_SIGMAS: [f64; 3] = [1e-4, 1e-3, 1e-2];
const NOISY_SEED: u64 = 2026;

fn project(h: f64, exact_curvature: bool) -> Project {
    let n = (S_END / h).round() as usize;
    let keyframes = (0..=n)
        .map(|i| {
            let s = i as f64 * h;
            let d = curve38(s);
            Keyframe {
                time: Some(s),
                u: Some(d[1].to_array()),
                u2: exact_curvature.then(|| d[2].to_array()),
                u3: exact_curvature.then(|| d[3].to_array()),
                f: Some([0.0; 3]),
                f2: Some([0.0; 3]),
                f3: Some([0.0; 3]),
                ..Keyframe::pose(d[0].to_array(), [0.0; 3])
            }
        })
        .collect();
    Project { algorithm1: !exact_curvature, u3_rule: U3Mode::Repair, keyframes, ..Project::default() }
}

/// Poses and times alone, every setting at its default: what a user with sampled orientations
/// would make.
fn poses_project(h: f64) -> Project {
    let n = (S_END / h).round() as usize;
    let keyframes = (0..=n)
        .map(|i| {
            let s = i as f64 * h;
            Keyframe { time: Some(s), ..Keyframe::pose(curve38(s)[0].to_array(), [0.0; 3]) }
        })
        .collect();
    Project { keyframes, ..Project::default() }
}

/// The keyframes' times and orientations of curve (38) at spacing `h`.
fn keyframes38(h: f64) -> (Vec<f64>, Vec<DVec4>) {
    let n = (S_END / h).round() as usize;
    (0..=n).map(|i| i as f64 * h).map(|s| (s, curve38(s)[0])).unzip()
}

/// The equal-time samples of curve (38) at spacing `h`: [`SAMPLES_PER_SEGMENT`] per segment,
/// knots included.
fn times38(h: f64) -> Vec<f64> {
    let m = (S_END / h).round() as usize * SAMPLES_PER_SEGMENT;
    (0..=m).map(|k| S_END * k as f64 / m as f64).collect()
}

/// The nearest parameter of the original to orientation `q`, searched in `[a, b]` (golden section).
fn nearest_angle(q: DVec4, a: f64, b: f64) -> f64 {
    let f = |s: f64| rotation_angle(q, curve38(s.clamp(0.0, S_END))[0]);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (a, b);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..80 {
        if f1 < f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    f1.min(f2)
}

/// The largest angle between `got` and `truth`, pairwise.
fn max_angle(got: &[DVec4], truth: &[DVec4]) -> f64 {
    got.iter().zip(truth).map(|(a, b)| rotation_angle(*a, *b)).fold(0.0, f64::max)
}

fn admissible(m: &Motion) -> usize {
    m.segments().iter().filter(|s| s.failure.is_none()).count()
}

struct Row {
    h: f64,
    segments: usize,
    admissible: usize,
    geometric: f64,
    timed: f64,
    estimated_admissible: usize,
    estimated_geometric: f64,
    poses_admissible: usize,
    poses_segments: usize,
    poses: f64,
    rs: Option<f64>,
    slerp: Option<f64>,
    hermite: f64,
    squad: f64,
}

fn measure(h: f64, scipy: Option<&ScipyAt>) -> Result<Row> {
    let p = project(h, true);
    let m = Motion::new(&p)?;
    let n = m.segment_count();
    let mut geometric: f64 = 0.0;
    let mut timed: f64 = 0.0;
    for seg in m.segments().iter().filter(|s| s.failure.is_none()) {
        let l = seg.segment;
        for i in 1..SAMPLES_PER_SEGMENT {
            let t = i as f64 / SAMPLES_PER_SEGMENT as f64;
            let q = from_dquat(seg.pose(t).rotation);
            // The nearest point of the original is close to the time-matched one: search there
            // (the angle is not unimodal over a whole segment at coarse spacings).
            let sp = (l - 1) as f64 + t;
            let time = m.time_at_param(sp);
            geometric = geometric.max(nearest_angle(q, time - 0.05 * h, time + 0.05 * h));
            timed = timed.max(rotation_angle(q, curve38(time)[0]));
        }
    }
    let pe = project(h, false);
    let me = Motion::new(&pe)?;
    let mut estimated_geometric: f64 = 0.0;
    for seg in me.segments().iter().filter(|s| s.failure.is_none()) {
        let l = seg.segment;
        for i in 1..SAMPLES_PER_SEGMENT {
            let t = i as f64 / SAMPLES_PER_SEGMENT as f64;
            let time = me.time_at_param((l - 1) as f64 + t);
            let q = from_dquat(seg.pose(t).rotation);
            estimated_geometric = estimated_geometric.max(nearest_angle(q, time - 0.05 * h, time + 0.05 * h));
        }
    }
    let mp = Motion::new(&poses_project(h))?;
    let d = m.data();
    let squad = Squad::new(&d.param, &d.q);
    let times = times38(h);
    let truth: Vec<DVec4> = times.iter().map(|&s| curve38(s)[0]).collect();
    let at = |f: &dyn Fn(f64) -> DVec4| max_angle(&times.iter().map(|&s| f(s)).collect::<Vec<_>>(), &truth);
    Ok(Row {
        h,
        segments: n,
        admissible: admissible(&m),
        geometric,
        timed,
        estimated_admissible: admissible(&me),
        estimated_geometric,
        poses_admissible: admissible(&mp),
        poses_segments: mp.segment_count(),
        poses: at(&|s| from_dquat(mp.pose_at_time(s).rotation)),
        rs: scipy.map(|x| max_angle(&x.rotation_spline, &truth)),
        slerp: scipy.map(|x| max_angle(&x.slerp, &truth)),
        hermite: at(&|s| hermite(&d.param, &d.q, &d.u, s)),
        squad: at(&|s| squad.eval(s)),
    })
}

/// The rigid body's keyframes, truth and exact velocities.
struct Body {
    coarse: TorqueFreeBody,
    /// `dq/dt` at the coarse samples.
    velocity: Vec<DVec4>,
    fine: TorqueFreeBody,
    /// The largest angle between the two integrations at their common times.
    discrepancy: f64,
    /// `|c(4) - c(0)|`, the extent the centre error is relative to.
    extent: f64,
}

impl Body {
    fn new() -> Result<Self> {
        let coarse = TorqueFreeBody::new(BODY_SAMPLES, BODY_DT);
        let velocity = coarse.velocities();
        let fine = TorqueFreeBody::new(BODY_SAMPLES * BODY_FINE, BODY_DT / BODY_FINE as f64);
        let discrepancy = max_angle(&coarse.q, &fine.q.iter().step_by(BODY_FINE).copied().collect::<Vec<_>>());
        let t_end = BODY_SAMPLES as f64 * BODY_DT;
        let extent = (TorqueFreeBody::centre(t_end) - TorqueFreeBody::centre(0.0)).length();
        Ok(Body { coarse, velocity, fine, discrepancy, extent })
    }

    /// Keyframe times and orientations at `stride`.
    fn keyframes(&self, stride: usize) -> (Vec<f64>, Vec<DVec4>) {
        (0..self.coarse.q.len()).step_by(stride).map(|i| (i as f64 * self.coarse.dt, self.coarse.q[i])).unzip()
    }

    /// The times of the truth's samples.
    fn times(&self) -> Vec<f64> {
        (0..self.fine.q.len()).map(|j| j as f64 * self.fine.dt).collect()
    }
}

struct BodyRow {
    h: f64,
    keyframes: usize,
    admissible: usize,
    segments: usize,
    poses: f64,
    centre: f64,
    rs: Option<f64>,
    slerp: Option<f64>,
    hermite: f64,
    squad: f64,
}

fn measure_body(body: &Body, stride: usize, scipy: Option<&ScipyAt>) -> Result<BodyRow> {
    let m = Motion::new(&body.coarse.project(stride))?;
    let (t, q) = body.keyframes(stride);
    let u: Vec<DVec4> = (0..body.coarse.q.len()).step_by(stride).map(|i| body.velocity[i]).collect();
    let squad = Squad::new(&t, &q);
    let times = body.times();
    let truth = &body.fine.q;
    let at = |f: &dyn Fn(f64) -> DVec4| max_angle(&times.iter().map(|&s| f(s)).collect::<Vec<_>>(), truth);
    let centre =
        times.iter().map(|&s| (m.pose_at_time(s).translation - TorqueFreeBody::centre(s)).length()).fold(0.0, f64::max);
    Ok(BodyRow {
        h: t[1] - t[0],
        keyframes: t.len(),
        admissible: admissible(&m),
        segments: m.segment_count(),
        poses: at(&|s| from_dquat(m.pose_at_time(s).rotation)),
        centre: centre / body.extent,
        rs: scipy.map(|x| max_angle(&x.rotation_spline, truth)),
        slerp: scipy.map(|x| max_angle(&x.slerp, truth)),
        hermite: at(&|s| hermite(&t, &q, &u, s)),
        squad: at(&|s| squad.eval(s)),
    })
}

/// xorshift64* (Vigna): reproducible uniform numbers, and standard normal ones from them.
struct Rng(u64);

impl Rng {
    /// The stream of a non-zero `seed`.
    fn new(seed: u64) -> Self {
        Rng(seed.max(1))
    }

    /// Uniform in `[0, 1)`.
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A standard normal by Box–Muller from two uniform numbers (the cosine branch).
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * a.ln()).sqrt() * (core::f64::consts::TAU * b).cos()
    }

    /// Three standard normals, x first.
    fn normal3(&mut self) -> DVec3 {
        let x = self.normal();
        let y = self.normal();
        DVec3::new(x, y, self.normal())
    }
}

/// One case of the capture-like samples: the keyframes as a capture would give them.
struct Noisy {
    stride: usize,
    sigma: f64,
    t: Vec<f64>,
    q: Vec<DVec4>,
    c: Vec<DVec3>,
    /// The largest angle between a noisy orientation and the truth's at its time (the largest
    /// `|v|`): no interpolant through the keyframes can be closer to the truth.
    noise: f64,
}

impl Noisy {
    /// Every `stride`-th sample of `truth` with noise of standard deviation `sigma` per axis: the
    /// orientation turned by a rotation vector `v ~ N(0, sigma^2 I)`, `q exp(v / 2)` (scalar
    /// first; `logmap::exp` takes the half rotation vector), the centre moved by `N(0, sigma^2 I)`;
    /// per keyframe, in time order, the three normals of `v`, then the centre's three.
    fn new(truth: &TorqueFreeBody, stride: usize, sigma: f64) -> Self {
        let mut rng = Rng::new(NOISY_SEED);
        let (mut t, mut q, mut c, mut noise) = (Vec::new(), Vec::new(), Vec::new(), 0.0f64);
        for i in (0..truth.q.len()).step_by(stride) {
            let time = i as f64 * truth.dt;
            let v = rng.normal3() * sigma;
            let turned = mul(truth.q[i], g3motion_solver::logmap::exp(v * 0.5));
            noise = noise.max(rotation_angle(turned, truth.q[i]));
            q.push(turned);
            c.push(TorqueFreeBody::centre(time) + rng.normal3() * sigma);
            t.push(time);
        }
        Noisy { stride, sigma, t, q, c, noise }
    }

    /// Poses and times only, every setting at `Project::default()`.
    fn project(&self) -> Project {
        let keyframes = (0..self.t.len())
            .map(|i| Keyframe { time: Some(self.t[i]), ..Keyframe::pose(self.q[i].to_array(), self.c[i].to_array()) })
            .collect();
        Project { keyframes, ..Project::default() }
    }
}

/// The noisy cases, by sigma, then by the number of keyframes.
fn noisy_cases(truth: &TorqueFreeBody) -> Vec<Noisy> {
    NOISY_SIGMAS
        .iter()
        .flat_map(|&sigma| NOISY_STRIDES.iter().map(move |&stride| Noisy::new(truth, stride, sigma)))
        .collect()
}

/// The times of the truth's samples.
fn sample_times(truth: &TorqueFreeBody) -> Vec<f64> {
    (0..truth.q.len()).map(|j| j as f64 * truth.dt).collect()
}

/// The largest angular speed of orientations `q` sampled every `dt`: finite differences,
/// `angle(q_{j+1}, q_j) / dt`.
fn max_speed(q: &[DVec4], dt: f64) -> f64 {
    q.windows(2).map(|w| rotation_angle(w[1], w[0]) / dt).fold(0.0, f64::max)
}

/// The smallest `|q|^2` over the solved segments (`MotionSegment::norm_minimum`).
fn smallest_norm(m: &Motion) -> f64 {
    m.segments().iter().filter_map(|s| s.norm_minimum()).map(|(_, v)| v).fold(f64::INFINITY, f64::min)
}

struct NoisyRow {
    sigma: f64,
    keyframes: usize,
    segments: usize,
    inner: usize,
    admissible: usize,
    norm: f64,
    noise: f64,
    poses: f64,
    /// The time of the default's largest rotation error.
    poses_at: f64,
    centre: f64,
    rs: Option<f64>,
    slerp: Option<f64>,
    squad: f64,
    speed: f64,
    rs_speed: Option<f64>,
}

/// One noisy case against the noise-free truth at every one of its samples, at equal time.
fn measure_noisy(truth: &TorqueFreeBody, case: &Noisy, scipy: Option<&ScipyAt>) -> Result<NoisyRow> {
    let m = Motion::new(&case.project())?;
    let times = sample_times(truth);
    let poses: Vec<_> = times.iter().map(|&s| m.pose_at_time(s)).collect();
    let q: Vec<DVec4> = poses.iter().map(|p| from_dquat(p.rotation)).collect();
    let (worst, poses_error) = q
        .iter()
        .zip(&truth.q)
        .map(|(a, b)| rotation_angle(*a, *b))
        .enumerate()
        .fold((0, 0.0), |(j, v), (k, x)| if x > v { (k, x) } else { (j, v) });
    let centre = times
        .iter()
        .zip(&poses)
        .map(|(&s, p)| (p.translation - TorqueFreeBody::centre(s)).length())
        .fold(0.0, f64::max);
    let squad = Squad::new(&case.t, &case.q);
    let sq: Vec<DVec4> = times.iter().map(|&s| squad.eval(s)).collect();
    Ok(NoisyRow {
        sigma: case.sigma,
        keyframes: case.t.len(),
        segments: m.segment_count(),
        inner: m.data().inner.iter().filter(|&&x| x).count(),
        admissible: admissible(&m),
        norm: smallest_norm(&m),
        noise: case.noise,
        poses: poses_error,
        poses_at: times[worst],
        centre,
        rs: scipy.map(|x| max_angle(&x.rotation_spline, &truth.q)),
        slerp: scipy.map(|x| max_angle(&x.slerp, &truth.q)),
        squad: max_angle(&sq, &truth.q),
        speed: max_speed(&q, truth.dt),
        rs_speed: scipy.map(|x| max_speed(&x.rotation_spline, truth.dt)),
    })
}

/// The errors of the estimated data at the keyframes, from poses alone, against the exact
/// derivatives: rotation data on curve (38) (the normalised jets `[Q, U, U^[2], U^[3]]` of the
/// germ the data define, `quat::normalized_derivatives`, against (38)'s, since the data carry a
/// free `lambda` scaling: only the normalised curve is the motion's), centre data on the smooth
/// benchmark motion (`examples::smooth_motion_raw`, `f^(k)` against `c^(k)`). Largest error over
/// the keyframes two or more from either end (the windows there are one-sided), each order `k`
/// relative to the largest exact `|.|` of that order.
fn field_errors(h: f64) -> Result<[f64; 6]> {
    use g3motion_solver::examples::smooth_motion_raw;
    use g3motion_solver::quat::normalized_derivatives;
    let n = (S_END / h).round() as usize;
    let rot = Motion::new(&poses_project(h))?;
    let d = rot.data();
    let mut out = [0.0f64; 6];
    let mut scale = [0.0f64; 6];
    for i in 2..=n.saturating_sub(2) {
        let got = normalized_derivatives([d.q[i], d.u[i], d.u2[i], d.u3[i]]);
        let mut exact = curve38(d.param[i]);
        if exact[0].dot(got[0]) < 0.0 {
            exact = exact.map(|v| -v);
        }
        for k in 1..4 {
            out[k - 1] = out[k - 1].max((got[k] - exact[k]).length());
            scale[k - 1] = scale[k - 1].max(exact[k].length());
        }
    }
    let keyframes = (0..=n)
        .map(|i| {
            let s = i as f64 * h;
            let (q, c) = smooth_motion_raw(s);
            Keyframe { time: Some(s), ..Keyframe::pose(q[0].normalize().to_array(), c[0].to_array()) }
        })
        .collect();
    let cen = Motion::new(&Project { keyframes, ..Project::default() })?;
    let d = cen.data();
    for i in 2..=n.saturating_sub(2) {
        let (_, c) = smooth_motion_raw(d.param[i]);
        for (k, got) in [d.f[i], d.f2[i], d.f3[i]].into_iter().enumerate() {
            out[3 + k] = out[3 + k].max((got - c[k + 1]).length());
            scale[3 + k] = scale[3 + k].max(c[k + 1].length());
        }
    }
    Ok(core::array::from_fn(|k| out[k] / scale[k].max(f64::MIN_POSITIVE)))
}

fn orders(v: &[f64]) -> Vec<String> {
    observed_orders(v, 2)
}

fn opt_orders(v: &[Option<f64>]) -> Vec<String> {
    orders(&v.iter().map(|x| x.unwrap_or(0.0)).collect::<Vec<_>>())
}

fn e(v: f64) -> String {
    format!("{v:.3e}")
}

fn opt(v: Option<f64>) -> String {
    v.map_or("–".into(), e)
}

/// `v` in units of `sigma`.
fn in_sigma(v: f64, sigma: f64) -> String {
    format!("{:.2}", v / sigma)
}

/// `v` and `v / sigma`, two table cells; dashes without `v`.
fn with_sigma(v: Option<f64>, sigma: f64) -> String {
    v.map_or("– | –".into(), |v| format!("{} | {}", e(v), in_sigma(v, sigma)))
}

/// The section of the capture-like noisy samples: what the data are, the table, and the measured
/// facts under it.
fn write_noisy(md: &mut String, truth: &TorqueFreeBody, rows: &[NoisyRow]) {
    let counts: Vec<String> = NOISY_STRIDES.iter().map(|s| ((truth.q.len() - 1) / s + 1).to_string()).collect();
    let strides: Vec<String> = NOISY_STRIDES.iter().map(|s| s.to_string()).collect();
    let sigmas: Vec<String> = NOISY_SIGMAS.iter().map(|s| format!("{s:e}")).collect();
    let truth_speed = max_speed(&truth.q, truth.dt);
    let _ = writeln!(md, "\n## Capture-like noisy samples\n");
    let _ = writeln!(
        md,
        "The same body sampled like a motion capture. The truth: `TorqueFreeBody::new({NOISY_SAMPLES}, {NOISY_DT})`, \
         {} samples over [0, {}] s. Keyframes: every stride-th sample (strides {}: {} keyframes), each \
         orientation turned by a random rotation vector `v ~ N(0, sigma^2 I)`, `q exp(v / 2)` (scalar-first \
         quaternions), each centre moved by `N(0, sigma^2 I)`, for sigma = {} (radians per axis of `v`, length \
         units per axis of the centre). The deviates: xorshift64* seeded with {NOISY_SEED} for every case, standard \
         normals by Box–Muller (the cosine branch of two uniform numbers), per keyframe in time order the three of \
         `v`, then the centre's three; so keyframe k carries the same deviates, scaled by sigma, in every case. \
         Every interpolant gets the noisy keyframes only (times and poses) and is compared at equal time with the \
         noise-free truth at all {} samples, the keyframe times included: the largest rotation angle, in radians \
         and in units of sigma. *largest \\|v\\|*: the keyframes' own largest noise angle, below which no \
         interpolant through them can be. *G^3 (default)*: a project of the poses and times only, every setting \
         at `Project::default()`, `Motion::new`, `Motion::pose_at_time`; scipy's *RotationSpline* and *Slerp* and \
         Shoemake's *SQUAD* through the same noisy orientations; *centre*: the default's largest centre error. \
         The default fits a C^3 quartic spline through the keyframes; where that spline strays from its \
         reference in the alternating mode that interpolation at the knots alone cannot damp, the interval gets \
         a knot at its midpoint (*inner knots*, `spline_estimator::data_with_inner_knots`), each half a segment \
         of its own; *admissible* counts all segments, the inner knots' included, and *smallest \\|q\\|^2* is \
         the least `MotionSegment::norm_minimum` over them. *Largest angular speed*: finite differences \
         `angle(q(t_{{j+1}}), q(t_j)) / dt` over the truth's samples (dt = {NOISY_DT} s); the truth's own, by the \
         same differences, is {:.4} rad/s.\n",
        truth.q.len(),
        (truth.q.len() - 1) as f64 * truth.dt,
        strides.join(", "),
        counts.join(", "),
        sigmas.join(", "),
        truth.q.len(),
        truth_speed,
    );
    let _ = writeln!(
        md,
        "| sigma | keyframes | inner knots | admissible | smallest \\|q\\|^2 | largest \\|v\\| | / sigma | G^3 (default) | / sigma | RotationSpline | / sigma | G^3 / RotationSpline | Slerp | / sigma | SQUAD | / sigma | centre (G^3) | / sigma | largest angular speed, G^3 (rad/s) | largest angular speed, RotationSpline (rad/s) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            md,
            "| {:e} | {} | {} | {} of {} | {:.4} | {} | {} | {} | {} | {} | {} | {} | {:.4} | {} |",
            r.sigma,
            r.keyframes,
            r.inner,
            r.admissible,
            r.segments,
            r.norm,
            with_sigma(Some(r.noise), r.sigma),
            with_sigma(Some(r.poses), r.sigma),
            with_sigma(r.rs, r.sigma),
            r.rs.map_or("–".into(), |rs| format!("{:.3}", r.poses / rs)),
            with_sigma(r.slerp, r.sigma),
            with_sigma(Some(r.squad), r.sigma),
            with_sigma(Some(r.centre), r.sigma),
            r.speed,
            r.rs_speed.map_or("–".into(), |v| format!("{v:.4}")),
        );
    }
    let _ = writeln!(md, "\n{}", noisy_facts(rows, truth_speed));
}

/// `f` of the rows of `sigma` (by the number of keyframes), formatted and joined by `/`; `None`
/// where one is missing.
fn per_count(rows: &[NoisyRow], sigma: f64, f: &dyn Fn(&NoisyRow) -> Option<String>) -> Option<String> {
    let v: Option<Vec<String>> = rows.iter().filter(|r| r.sigma == sigma).map(f).collect();
    v.map(|v| v.join("/"))
}

/// `f` of the rows of each sigma, `"a/b/c/d at sigma = s"` joined by `", "`, or `"a/b/c/d at every
/// sigma"` where the sigmas agree to the digits shown.
fn per_sigma(rows: &[NoisyRow], f: &dyn Fn(&NoisyRow) -> Option<String>) -> Option<String> {
    let v: Vec<String> = NOISY_SIGMAS.iter().map(|&sigma| per_count(rows, sigma, f)).collect::<Option<_>>()?;
    if v.iter().all(|x| *x == v[0]) {
        return Some(format!("{} at every sigma", v[0]));
    }
    let at: Vec<String> = v.iter().zip(&NOISY_SIGMAS).map(|(x, sigma)| format!("{x} at sigma = {sigma:e}")).collect();
    Some(at.join(", "))
}

/// The measured facts under the noisy table, as sentences.
fn noisy_facts(rows: &[NoisyRow], truth_speed: f64) -> String {
    let counts: Vec<String> =
        rows.iter().filter(|r| r.sigma == NOISY_SIGMAS[0]).map(|r| r.keyframes.to_string()).collect();
    let sig = |f: fn(&NoisyRow) -> Option<f64>| move |r: &NoisyRow| f(r).map(|v| in_sigma(v, r.sigma));
    let mut s = format!(
        "Measured, in units of sigma at {} keyframes: the default's largest rotation error is {}",
        counts.join("/"),
        per_sigma(rows, &sig(|r| Some(r.poses))).unwrap_or_default()
    );
    if let Some(rs) = per_sigma(rows, &sig(|r| r.rs)) {
        let _ = write!(s, "; RotationSpline's {rs}");
    }
    let _ = write!(
        s,
        "; the keyframes' largest |v| {}. The default's error over that |v| is {}; the time (s) of its largest \
         error {} (the motion ends at {} s).",
        per_sigma(rows, &sig(|r| Some(r.noise))).unwrap_or_default(),
        per_sigma(rows, &|r| Some(format!("{:.3}", r.poses / r.noise))).unwrap_or_default(),
        per_sigma(rows, &|r| Some(format!("{:.4}", r.poses_at))).unwrap_or_default(),
        NOISY_SAMPLES as f64 * NOISY_DT
    );
    if rows.iter().all(|r| r.rs.is_some()) {
        let worse: Vec<String> = rows
            .iter()
            .filter_map(|r| {
                let rs = r.rs?;
                (r.poses > rs).then(|| {
                    format!("{} keyframes at sigma = {:e} ({} against {} rad)", r.keyframes, r.sigma, e(r.poses), e(rs))
                })
            })
            .collect();
        let _ = write!(
            s,
            " The default's error is larger than RotationSpline's in {} of {} cases{}.",
            worse.len(),
            rows.len(),
            if worse.is_empty() { String::new() } else { format!(": {}", worse.join(", ")) }
        );
    }
    let every = rows.iter().filter(|r| r.inner + 1 == r.keyframes).count();
    let all_ok = rows.iter().filter(|r| r.admissible == r.segments).count();
    let norm = rows.iter().map(|r| r.norm).fold(f64::INFINITY, f64::min);
    let _ = write!(
        s,
        " Every interval has its inner knot in {every} of {n} cases, every segment is admissible in {all_ok} of {n}, \
         and the smallest |q|^2 of all cases is {norm:.4}.",
        n = rows.len()
    );
    let _ = write!(
        s,
        " The largest angular speed over the truth's: the default's {}",
        per_sigma(rows, &|r| Some(format!("{:.2}", r.speed / truth_speed))).unwrap_or_default()
    );
    if let Some(rs) = per_sigma(rows, &|r| r.rs_speed.map(|v| format!("{:.2}", v / truth_speed))) {
        let _ = write!(s, "; RotationSpline's {rs}");
    }
    s.push('.');
    s
}

/// scipy on every keyframe set of the tables, in one run: curve (38)'s rows, then the body's, then
/// the noisy cases' (evaluated at the truth's samples `at`).
fn run_scipy(venv: &Path, hs: &[f64], body: &Body, noisy: &[Noisy], at: &[f64]) -> Result<(Vec<ScipyAt>, Versions)> {
    let py = python::ensure_venv(venv)?;
    let mut cases = Vec::new();
    for &h in hs {
        let (t, q) = keyframes38(h);
        cases.push(Keyed { name: format!("curve38-{}", (1.0 / h).round()), times: t, q, at: times38(h) });
    }
    for &stride in &BODY_STRIDES {
        let (t, q) = body.keyframes(stride);
        cases.push(Keyed { name: format!("body-{stride}"), times: t, q, at: body.times() });
    }
    for c in noisy {
        let name = format!("noisy-{}-{:e}", c.stride, c.sigma);
        cases.push(Keyed { name, times: c.t.clone(), q: c.q.clone(), at: at.to_vec() });
    }
    let dir = std::env::temp_dir().join(format!("g3motion-order-{}", std::process::id()));
    let out = python::interpolate(&py, &dir, &cases);
    let _ = std::fs::remove_dir_all(&dir);
    out
}

fn main() -> Result<()> {
    let args = Args::parse("approximation-order [OUT_DIR] [--venv DIR] [--no-scipy]", &["--no-scipy"])?;
    let dir = args.out.clone().unwrap_or_else(|| "docs".into());
    let venv = (!args.flag("--no-scipy")).then_some(args.venv);
    std::fs::create_dir_all(&dir)?;
    let hs = [1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125];
    let body = Body::new()?;
    let truth = TorqueFreeBody::new(NOISY_SAMPLES, NOISY_DT);
    let noisy = noisy_cases(&truth);
    let (scipy, versions) = match &venv {
        Some(v) => {
            let (s, ver) = run_scipy(v, &hs, &body, &noisy, &sample_times(&truth))
                .context("running scipy (needs python3 with venv; --no-scipy leaves its columns out)")?;
            (Some(s), Some(ver))
        }
        None => (None, None),
    };
    let sc = |i: usize| scipy.as_ref().map(|s| &s[i]);
    let rows: Vec<Row> = hs.iter().enumerate().map(|(i, &h)| measure(h, sc(i))).collect::<Result<_>>()?;
    let body_rows: Vec<BodyRow> = BODY_STRIDES
        .iter()
        .enumerate()
        .map(|(i, &stride)| measure_body(&body, stride, sc(hs.len() + i)))
        .collect::<Result<_>>()?;
    let first_noisy = hs.len() + BODY_STRIDES.len();
    let noisy_rows: Vec<NoisyRow> =
        noisy.iter().enumerate().map(|(i, c)| measure_noisy(&truth, c, sc(first_noisy + i))).collect::<Result<_>>()?;

    let col = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let (g, t, est, pz, hm, sq) = (
        col(|r| r.geometric),
        col(|r| r.timed),
        col(|r| r.estimated_geometric),
        col(|r| r.poses),
        col(|r| r.hermite),
        col(|r| r.squad),
    );
    let (rs, sl): (Vec<Option<f64>>, Vec<Option<f64>>) = rows.iter().map(|r| (r.rs, r.slerp)).unzip();
    let (og, ot, oe, op, oh, os, ors, osl) =
        (orders(&g), orders(&t), orders(&est), orders(&pz), orders(&hm), orders(&sq), opt_orders(&rs), opt_orders(&sl));
    let mut md = String::new();
    let _ = writeln!(md, "# Approximation order, measured\n");
    let _ = writeln!(
        md,
        "Generated by `cargo run --release -p g3motion-studies --bin approximation-order -- docs/`{}.\n",
        versions.as_ref().map_or(" (scipy left out: `--no-scipy`)".to_string(), |v| format!(
            "; scipy {} (numpy {}, Python {}) in the benchmark comparison's virtual environment",
            v.scipy, v.numpy, v.python
        ))
    );
    let _ = writeln!(
        md,
        "Rotation angles are `2 atan2(|vec r|, |r_0|)` for `r = conj(b) a` (`g3motion_studies::rotation_angle`), \
         accurate to rounding at small angles (`2 acos |<a, b>|` cannot resolve angles below about 3e-8). The \
         observed order is `log2(e(h) / e(h/2))`.\n"
    );
    let _ = writeln!(md, "## Curve (38)\n");
    let _ = writeln!(
        md,
        "Curve (38) of the paper's Example 1 sampled at `s_i = i h` on [0, 5] with its exact derivatives; \
         the largest rotation angle (radians) between each interpolant and the original. *G^3 geometric*: \
         the distance from points of the G^3 spline (exact data `Q, U, U^[2], U^[3]`) to the original curve; \
         *G^3 at equal time*: the spline through its time map against the original at the same parameter; \
         *G^3 from Q, U*: `U` given, `U^[2]`, `U^[3]` estimated (by the paper's local polynomials through the \
         given velocities: the spline estimator takes only keyframes without given rotation data), Algorithm 1 \
         where needed (repair mode). \
         These three are measured on the admissible segments only (the counts are given), {} samples per \
         segment.\n",
        SAMPLES_PER_SEGMENT - 1
    );
    let _ = writeln!(
        md,
        "| h | segments | admissible (exact data) | G^3 geometric | order | G^3 at equal time | order | admissible (Q, U) | G^3 from Q, U | order |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (i, r) in rows.iter().enumerate() {
        let _ = writeln!(
            md,
            "| 1/{} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            (1.0 / r.h).round(),
            r.segments,
            r.admissible,
            e(r.geometric),
            og[i],
            e(r.timed),
            ot[i],
            r.estimated_admissible,
            e(r.estimated_geometric),
            oe[i],
        );
    }
    let _ = writeln!(
        md,
        "\nAt equal time on the same keyframes, over all segments ({} samples per segment, knots included): \
         *G^3 from poses (default)*: a project with only the orientations and times (`Keyframe::pose` with \
         `time`, every setting at `Project::default()`: the spline estimator), evaluated by \
         `Motion::pose_at_time`, with its admissible count; scipy's *RotationSpline* and *Slerp* (times and \
         orientations); *Hermite C^1*: the cubic Hermite quaternion spline with the exact velocities, \
         renormalised; *SQUAD*: Shoemake's.\n",
        SAMPLES_PER_SEGMENT + 1
    );
    let _ = writeln!(
        md,
        "| h | admissible (poses) | G^3 from poses (default) | order | RotationSpline | order | Slerp | order | Hermite C^1 | order | SQUAD | order |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (i, r) in rows.iter().enumerate() {
        let _ = writeln!(
            md,
            "| 1/{} | {} of {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            (1.0 / r.h).round(),
            r.poses_admissible,
            r.poses_segments,
            e(r.poses),
            op[i],
            opt(r.rs),
            ors[i],
            opt(r.slerp),
            osl[i],
            e(r.hermite),
            oh[i],
            e(r.squad),
            os[i]
        );
    }
    let _ = writeln!(md, "\n![errors against spacing](approximation-order.png)\n");

    let bcol = |f: fn(&BodyRow) -> f64| body_rows.iter().map(f).collect::<Vec<f64>>();
    let (bp, bh, bs, bc) = (bcol(|r| r.poses), bcol(|r| r.hermite), bcol(|r| r.squad), bcol(|r| r.centre));
    let (brs, bsl): (Vec<Option<f64>>, Vec<Option<f64>>) = body_rows.iter().map(|r| (r.rs, r.slerp)).unzip();
    let (obp, obh, obs, obr, obl, obc) =
        (orders(&bp), orders(&bh), orders(&bs), opt_orders(&brs), opt_orders(&bsl), orders(&bc));
    let t_end = BODY_SAMPLES as f64 * BODY_DT;
    let _ = writeln!(md, "## The estimated data\n");
    let _ = writeln!(
        md,
        "From poses alone (orientations and times, every setting at `Project::default()`), the largest \
         error of the data at the keyframes two or more from either end, relative to the largest exact value of \
         its order. Rotation data on curve (38): the normalised jets of the germ `Q + s U + s^2 U^[2] / 2 + \
         s^3 U^[3] / 6` (`quat::normalized_derivatives`; the data carry a free scaling, `lambda` in (3), and only \
         the normalised curve is the motion) against (38)'s own. Centre data on the smooth benchmark motion \
         (`examples::smooth_motion_raw`): `f, f^[2], f^[3]` against the centre's derivatives.\n"
    );
    let fields: Vec<[f64; 6]> = hs.iter().map(|&h| field_errors(h)).collect::<Result<_>>()?;
    let fo: Vec<Vec<String>> = (0..6).map(|k| orders(&fields.iter().map(|f| f[k]).collect::<Vec<_>>())).collect();
    let _ =
        writeln!(md, "| h | U | order | U^[2] | order | U^[3] | order | f | order | f^[2] | order | f^[3] | order |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (i, (h, f)) in hs.iter().zip(&fields).enumerate() {
        let mut line = format!("| 1/{} |", (1.0 / h).round());
        for k in 0..6 {
            let _ = write!(line, " {} | {} |", e(f[k]), fo[k][i]);
        }
        let _ = writeln!(md, "{line}");
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "## A torque-free rigid body\n");
    let _ = writeln!(
        md,
        "`g3motion_solver::examples::TorqueFreeBody`: principal moments of inertia (1, 2, 3.2), body angular \
         velocity (1.5, 0.3, 1.1) rad/s and the identity at t = 0, Euler's equations `I w' = (I w) x w` with \
         `q' = q (0, w) / 2` integrated by the classical Runge–Kutta method in steps of at most 1e-4 s; the \
         centre on the ballistic parabola `c(t) = (t, t/2, 4t - 9.81 t^2 / 8)`. Keyframes: \
         `TorqueFreeBody::new({BODY_SAMPLES}, 1/{})` over [0, {t_end}] s, every stride-th sample (h = 1/2 .. \
         1/32 s), poses and times only (`TorqueFreeBody::project`, every setting at its default). The truth: \
         a second integration {BODY_FINE} times finer, {} samples at which every interpolant is compared \
         at equal time; the two integrations differ by {} rad at their common times (the truth's own error is \
         far below every figure here). *G^3 from poses (default)*: `Motion::pose_at_time`, over all segments; \
         *Hermite C^1*: with the exact velocities `q (0, w) / 2` (`w` from the same integration, \
         `TorqueFreeBody::velocities`); *centre / extent*: the default's largest centre error \
         relative to `|c({t_end}) - c(0)|` = {:.3}.\n",
        (1.0 / BODY_DT).round(),
        body.fine.q.len(),
        e(body.discrepancy),
        body.extent,
    );
    let _ = writeln!(
        md,
        "| h (s) | keyframes | admissible | G^3 from poses (default) | order | RotationSpline | order | Slerp | order | Hermite C^1 (exact velocities) | order | SQUAD | order | centre / extent | order |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (i, r) in body_rows.iter().enumerate() {
        let _ = writeln!(
            md,
            "| 1/{} | {} | {} of {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            (1.0 / r.h).round(),
            r.keyframes,
            r.admissible,
            r.segments,
            e(r.poses),
            obp[i],
            opt(r.rs),
            obr[i],
            opt(r.slerp),
            obl[i],
            e(r.hermite),
            obh[i],
            e(r.squad),
            obs[i],
            e(r.centre),
            obc[i],
        );
    }
    if body_rows.iter().all(|r| r.rs.is_some()) {
        let ratios: Vec<String> = body_rows
            .iter()
            .map(|r| format!("{} at h = 1/{}", e(r.poses / r.rs.unwrap_or(f64::NAN)), (1.0 / r.h).round()))
            .collect();
        let _ = writeln!(md, "\nThe default's error over RotationSpline's: {}.", ratios.join(", "));
    }
    let _ = writeln!(md, "\n![rigid body: errors against spacing](approximation-order-rigid-body.png)");
    write_noisy(&mut md, &truth, &noisy_rows);
    print!("{md}");

    let pts = |h: &[f64], v: &[f64]| h.iter().zip(v).map(|(&h, &e)| (h, e)).collect::<Vec<_>>();
    let opts = |h: &[f64], v: &[Option<f64>]| h.iter().zip(v).filter_map(|(&h, e)| e.map(|e| (h, e))).collect();
    let (red, orange, purple, black, blue, green, cyan, grey) = (
        RGBColor(200, 30, 60),
        RGBColor(240, 140, 40),
        RGBColor(120, 60, 170),
        RGBColor(0, 0, 0),
        RGBColor(30, 110, 200),
        RGBColor(40, 150, 60),
        RGBColor(0, 170, 190),
        RGBColor(110, 110, 110),
    );
    let png = dir.join("approximation-order.png");
    // RotationSpline last: it runs close to SQUAD and would be hidden under it.
    let mut series = vec![
        Series { name: "G^3, exact data (geometric)".into(), colour: red, points: pts(&hs, &g) },
        Series { name: "G^3, exact data (equal time)".into(), colour: orange, points: pts(&hs, &t) },
        Series { name: "G^3 from Q, U".into(), colour: purple, points: pts(&hs, &est) },
        Series { name: "G^3 from poses (default, equal time)".into(), colour: black, points: pts(&hs, &pz) },
        Series { name: "Hermite C^1 (renormalised)".into(), colour: blue, points: pts(&hs, &hm) },
        Series { name: "SQUAD".into(), colour: green, points: pts(&hs, &sq) },
    ];
    if scipy.is_some() {
        series.push(Series { name: "scipy Slerp".into(), colour: grey, points: opts(&hs, &sl) });
        series.push(Series { name: "scipy RotationSpline".into(), colour: cyan, points: opts(&hs, &rs) });
    }
    loglog(&png, "Largest rotation error against curve (38)", "spacing h", "max angle (rad)", &series, (900, 600))?;
    let png_body = dir.join("approximation-order-rigid-body.png");
    let bh_s: Vec<f64> = body_rows.iter().map(|r| r.h).collect();
    let mut series = vec![
        Series { name: "G^3 from poses (default)".into(), colour: black, points: pts(&bh_s, &bp) },
        Series { name: "Hermite C^1, exact velocities".into(), colour: blue, points: pts(&bh_s, &bh) },
        Series { name: "SQUAD".into(), colour: green, points: pts(&bh_s, &bs) },
    ];
    if scipy.is_some() {
        series.push(Series { name: "scipy Slerp".into(), colour: grey, points: opts(&bh_s, &bsl) });
        series.push(Series { name: "scipy RotationSpline".into(), colour: cyan, points: opts(&bh_s, &brs) });
    }
    loglog(
        &png_body,
        "Largest rotation error at equal time: torque-free rigid body",
        "spacing h (s)",
        "max angle (rad)",
        &series,
        (900, 600),
    )?;
    let out = dir.join("approximation-order.md");
    std::fs::write(&out, md).with_context(|| format!("{}", out.display()))?;
    eprintln!("wrote {}, {} and {}", out.display(), png.display(), png_body.display());
    Ok(())
}
