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
//! A fourth: hand-typed keyframes as users of the editor key them (a few poses, Euler angles
//! stepped about one axis, pauses, centres on a grid; 300 drawn projects in three families),
//! without a truth: the largest angular speed of the default against RotationSpline's, Slerp's
//! and the keyframes' chord rate, with the smallest `|q|^2` and the failing segments.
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

/// Hand-typed keyframes: `HAND_CASES` projects per family, drawn from one xorshift64* stream
/// ([`Rng`]) per family, seeded with `HAND_SEED` plus the family's index (0, 1, 2) ...
const HAND_SEED: u64 = 1234;
const HAND_CASES: usize = 100;
/// ... each orientation the one before with this probability (a pause) ...
const HAND_PAUSE: f64 = 0.15;
/// ... every motion evaluated at this many equal times over its time range.
const HAND_SAMPLES: usize = 4001;
/// The worst cases listed under the table of hand-typed keyframes.
const HAND_WORST: usize = 5;

/// How the Euler angles of a hand-typed project change from one keyframe to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Family {
    /// (a) Turns about z only, by steps from [`Family::TURNS`].
    AboutZ,
    /// (b) Turns about x, y or z (drawn per keyframe), by the same steps.
    AboutAxis,
    /// (c) Small zig-zag steps from [`Family::ZIGZAG`] about x, y or z.
    ZigZag,
}

impl Family {
    /// The three families, in the order of the table.
    const ALL: [Family; 3] = [Family::AboutZ, Family::AboutAxis, Family::ZigZag];
    /// The steps (degrees) of families (a) and (b).
    const TURNS: [f64; 6] = [30.0, 45.0, 90.0, -90.0, -45.0, 135.0];
    /// The steps (degrees) of family (c).
    const ZIGZAG: [f64; 4] = [20.0, -20.0, 40.0, -40.0];

    /// The family's name in the tables.
    fn label(self) -> &'static str {
        match self {
            Family::AboutZ => "(a) about z",
            Family::AboutAxis => "(b) about x, y or z",
            Family::ZigZag => "(c) zig-zag",
        }
    }

    /// The steps the family draws from.
    fn steps(self) -> &'static [f64] {
        match self {
            Family::AboutZ | Family::AboutAxis => &Family::TURNS,
            Family::ZigZag => &Family::ZIGZAG,
        }
    }

    /// The Euler angle a step changes (0, 1, 2: x, y, z), drawn where the family has a choice.
    fn axis(self, rng: &mut Rng) -> usize {
        match self {
            Family::AboutZ => 2,
            Family::AboutAxis | Family::ZigZag => pick(rng, 3),
        }
    }
}

/// A uniform index below `n`: `floor(n u)`, clamped.
fn pick(rng: &mut Rng, n: usize) -> usize {
    ((rng.uniform() * n as f64) as usize).min(n - 1)
}

/// One hand-typed project: poses and times as a user of the editor would key them.
struct Hand {
    family: Family,
    /// The case's number in its family, from 0.
    index: usize,
    t: Vec<f64>,
    q: Vec<DVec4>,
    c: Vec<DVec3>,
}

impl Hand {
    /// The next case of `family` from `rng`: the number of keyframes `3 + floor(7 u)`; Euler
    /// angles (x, y, z) from zero, the centre's x and y `round(2 u - 1)` (z = 0); per keyframe
    /// after the first, in this order: its time step `0.5 + 1.5 u` s, the pause draw `u` (a pause
    /// when below [`HAND_PAUSE`]), unless a pause the axis (`floor(3 u)`, families (b) and (c))
    /// and the step (`floor(k u)` of the family's `k` steps); then, for every keyframe, the
    /// centre's x and y. The orientation is `DQuat::from_euler(EulerRot::XYZ, x, y, z)`, scalar
    /// first. A case whose orientation never changes is drawn again: returns the case and the
    /// number of such draws.
    fn new(family: Family, index: usize, rng: &mut Rng) -> (Self, usize) {
        let mut redrawn = 0;
        loop {
            let n = 3 + pick(rng, 7);
            let (mut t, mut q, mut c) = (Vec::new(), Vec::new(), Vec::new());
            let (mut e, mut time) = ([0.0f64; 3], 0.0);
            for i in 0..n {
                if i > 0 {
                    time += 0.5 + 1.5 * rng.uniform();
                    if rng.uniform() >= HAND_PAUSE {
                        let axis = family.axis(rng);
                        e[axis] += family.steps()[pick(rng, family.steps().len())];
                    }
                }
                let r = e.map(f64::to_radians);
                let quat = glam::DQuat::from_euler(glam::EulerRot::XYZ, r[0], r[1], r[2]);
                let x = (2.0 * rng.uniform() - 1.0).round();
                let y = (2.0 * rng.uniform() - 1.0).round();
                t.push(time);
                q.push(DVec4::new(quat.w, quat.x, quat.y, quat.z));
                c.push(DVec3::new(x, y, 0.0));
            }
            if q.windows(2).any(|w| w[0] != w[1]) {
                return (Hand { family, index, t, q, c }, redrawn);
            }
            redrawn += 1;
        }
    }

    /// Poses and times only, every setting at `Project::default()`.
    fn project(&self) -> Project {
        let keyframes = (0..self.t.len())
            .map(|i| Keyframe { time: Some(self.t[i]), ..Keyframe::pose(self.q[i].to_array(), self.c[i].to_array()) })
            .collect();
        Project { keyframes, ..Project::default() }
    }

    /// The [`HAND_SAMPLES`] equal times over `[t_0, t_N]`, both ends included (and none past
    /// `t_N` by rounding: scipy refuses those).
    fn times(&self) -> Vec<f64> {
        let (t0, t1) = (self.t[0], self.t[self.t.len() - 1]);
        let m = HAND_SAMPLES - 1;
        (0..=m).map(|k| if k == m { t1 } else { (t0 + (t1 - t0) * k as f64 / m as f64).min(t1) }).collect()
    }

    /// The keyframes' largest chord rate: `angle(q_{i+1}, q_i) / (t_{i+1} - t_i)`.
    fn chord_rate(&self) -> f64 {
        (1..self.t.len())
            .map(|i| rotation_angle(self.q[i], self.q[i - 1]) / (self.t[i] - self.t[i - 1]))
            .fold(0.0, f64::max)
    }

    /// The keyframe interval `[t_i, t_{i+1}]` of `time` (0-based `i`).
    fn interval(&self, time: f64) -> usize {
        self.t.partition_point(|&x| x <= time).clamp(1, self.t.len() - 1) - 1
    }
}

/// The hand-typed cases, family by family, and the number of cases drawn again (no turn).
fn hand_cases() -> (Vec<Hand>, usize) {
    let mut redrawn = 0;
    let mut cases = Vec::new();
    for (k, &family) in Family::ALL.iter().enumerate() {
        let mut rng = Rng::new(HAND_SEED + k as u64);
        for index in 0..HAND_CASES {
            let (case, r) = Hand::new(family, index, &mut rng);
            redrawn += r;
            cases.push(case);
        }
    }
    (cases, redrawn)
}

/// The largest angular speed of orientations `q` at equally spaced `times` ([`max_speed`]), the
/// middle of the sample interval where it is, and whether that interval is the first or the
/// last (the speed at `t_0` or `t_N`).
fn peak_speed(q: &[DVec4], times: &[f64]) -> (f64, f64, bool) {
    let dt = times[1] - times[0];
    let (j, speed) = q
        .windows(2)
        .map(|w| rotation_angle(w[1], w[0]) / dt)
        .enumerate()
        .fold((0, 0.0), |(j, v), (k, x)| if x > v { (k, x) } else { (j, v) });
    (speed, 0.5 * (times[j] + times[j + 1]), j == 0 || j + 2 == times.len())
}

/// The largest excess turn of orientations `q` at `times` over the keyframe intervals of `case`:
/// the angles between consecutive samples summed over each interval (a sample pair counts in
/// the interval of its middle), less the angle between the interval's keyframes; radians.
fn excess_turn(case: &Hand, q: &[DVec4], times: &[f64]) -> f64 {
    let mut turned = vec![0.0; case.t.len() - 1];
    for (j, w) in q.windows(2).enumerate() {
        turned[case.interval(0.5 * (times[j] + times[j + 1]))] += rotation_angle(w[1], w[0]);
    }
    turned.iter().enumerate().map(|(i, a)| a - rotation_angle(case.q[i + 1], case.q[i])).fold(0.0, f64::max)
}

/// One hand-typed case measured.
struct HandRow {
    family: Family,
    index: usize,
    keyframes: usize,
    segments: usize,
    failing: usize,
    norm: f64,
    chord: f64,
    /// g3motion's largest angular speed by finite differences of `Motion::pose_at_time` over the
    /// sample times, and the time of it.
    speed: f64,
    speed_at: f64,
    /// Whether that speed is at `t_0` or `t_N` (the first or last sample interval).
    speed_at_end: bool,
    /// g3motion's largest excess turn in a keyframe interval ([`excess_turn`]).
    excess: f64,
    /// The largest `|Motion::pose_velocity_at_time(t).angular|` over the same times.
    analytic: f64,
    rs_speed: Option<f64>,
    rs_at: Option<f64>,
    rs_at_end: Option<bool>,
    rs_excess: Option<f64>,
    slerp_speed: Option<f64>,
}

impl HandRow {
    /// g3motion's largest angular speed over RotationSpline's.
    fn ratio(&self) -> Option<f64> {
        self.rs_speed.map(|rs| self.speed / rs)
    }
}

/// One hand-typed case: its motion from poses and times alone, sampled at [`Hand::times`], beside
/// scipy's evaluations at the same times (when run).
fn measure_hand(case: &Hand, scipy: Option<&ScipyAt>) -> Result<HandRow> {
    let m = Motion::new(&case.project())?;
    let times = case.times();
    let range = m.time_range();
    if range != (case.t[0], case.t[case.t.len() - 1]) {
        anyhow::bail!("{} case {}: time range {range:?}, keyframes {:?}", case.family.label(), case.index, case.t);
    }
    let q: Vec<DVec4> = times.iter().map(|&s| from_dquat(m.pose_at_time(s).rotation)).collect();
    let (speed, speed_at, speed_at_end) = peak_speed(&q, &times);
    let analytic = times.iter().map(|&s| m.pose_velocity_at_time(s).angular.length()).fold(0.0, f64::max);
    let rs = scipy.map(|x| peak_speed(&x.rotation_spline, &times));
    Ok(HandRow {
        family: case.family,
        index: case.index,
        keyframes: case.t.len(),
        segments: m.segment_count(),
        failing: m.segment_count() - admissible(&m),
        norm: smallest_norm(&m),
        chord: case.chord_rate(),
        speed,
        speed_at,
        speed_at_end,
        excess: excess_turn(case, &q, &times),
        analytic,
        rs_speed: rs.map(|r| r.0),
        rs_at: rs.map(|r| r.1),
        rs_at_end: rs.map(|r| r.2),
        rs_excess: scipy.map(|x| excess_turn(case, &x.rotation_spline, &times)),
        slerp_speed: scipy.map(|x| max_speed(&x.slerp, times[1] - times[0])),
    })
}

/// The median of `v` (the mean of the middle two for an even count); NaN when empty.
fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

/// Where in its motion a time is: the keyframe interval, first, last or inner.
fn place(case: &Hand, time: f64) -> String {
    let i = case.interval(time);
    let n = case.t.len() - 1;
    let which = if i == 0 {
        "first"
    } else if i + 1 == n {
        "last"
    } else {
        "inner"
    };
    format!("{} of {n} ({which})", i + 1)
}

/// Whether `time` is in the first or the last keyframe interval of `case`.
fn at_an_end(case: &Hand, time: f64) -> bool {
    let i = case.interval(time);
    i == 0 || i + 2 == case.t.len()
}

/// The section of the hand-typed keyframes: what the cases are, the table per family, the worst
/// cases and the measured facts.
fn write_hand(md: &mut String, cases: &[Hand], redrawn: usize, rows: &[HandRow]) {
    let deg = |v: &[f64]| v.iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(", ");
    let _ = writeln!(md, "\n## Hand-typed keyframes\n");
    let _ = writeln!(
        md,
        "What users of the editor mostly do: key a few poses by hand. There is no truth to compare with, so the \
         measure is the largest angular speed, where a spike is what a user sees. {} projects of {} families, \
         {HAND_CASES} each, of 3 to 9 keyframes: keyframe 0 at t = 0 s and the identity, each next one \
         0.5 + 1.5 u s later (u uniform in [0, 1)); its Euler angles (`DQuat::from_euler(EulerRot::XYZ, x, y, z)`, \
         glam's intrinsic XYZ, scalar-first quaternions) those of the one before, unchanged with probability \
         {HAND_PAUSE} (a pause of the orientation; the centre goes on) and otherwise with one angle changed by one \
         step: *{}*: z only, steps from {{{}}} degrees; *{}*: x, y or z drawn per keyframe, the same steps; *{}*: \
         x, y or z, steps from {{{}}} degrees. Centres on a unit grid: x and y each `round(2 u - 1)`, z = 0. The \
         deviates: xorshift64* seeded with {HAND_SEED}, {}, {} for the three families, per case the number of \
         keyframes `3 + floor(7 u)`, then per keyframe after the first its time step, the pause draw, unless a \
         pause the axis (`floor(3 u)`, families (b) and (c)) and the step (`floor(k u)` of the k steps), and for \
         every keyframe the centre's x and y; a case whose orientation never changes is drawn again ({redrawn} \
         draw{} replaced). Each is a project of poses and times only, every setting at `Project::default()`, \
         `Motion::new`. Every motion is sampled at {HAND_SAMPLES} equal times over `Motion::time_range()` (its \
         keyframe times `[t_0, t_N]`), and every interpolant's largest angular speed is taken by the finite \
         differences of the noisy section, `angle(q(t_{{j+1}}), q(t_j)) / dt` over the samples: of \
         `Motion::pose_at_time` for g3motion, of scipy's evaluations for *RotationSpline* and *Slerp* (the same \
         times and orientations, one scipy run). *G^3 / RS*: g3motion's largest angular speed over \
         RotationSpline's on the same keyframes; */ chord*: over the keyframes' largest chord rate, \
         `angle(q_{{i+1}}, q_i) / (t_{{i+1}} - t_i)` (Slerp turns at exactly that rate on each interval); \
         *smallest \\|q\\|^2*: the least `MotionSegment::norm_minimum` over all segments of the family; \
         *failing*: segments without an admissible solution, of all the family's segments.\n",
        cases.len(),
        Family::ALL.len(),
        Family::AboutZ.label(),
        deg(&Family::TURNS),
        Family::AboutAxis.label(),
        Family::ZigZag.label(),
        deg(&Family::ZIGZAG),
        HAND_SEED + 1,
        HAND_SEED + 2,
        if redrawn == 1 { "" } else { "s" },
    );
    let _ = writeln!(
        md,
        "| family | cases | keyframes | median G^3 / RS | largest G^3 / RS | above 1.5x | above 2x | above 3x | median G^3 / chord | median RS / chord | median Slerp / chord | largest angular speed, G^3 (rad/s) | largest angular speed, RS (rad/s) | smallest \\|q\\|^2 | failing |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let groups: Vec<(&str, Vec<&HandRow>)> = Family::ALL
        .iter()
        .map(|&f| (f.label(), rows.iter().filter(|r| r.family == f).collect()))
        .chain(std::iter::once(("all", rows.iter().collect())))
        .collect();
    for (label, g) in &groups {
        let ratios: Option<Vec<f64>> = g.iter().map(|r| r.ratio()).collect();
        let cell = |f: &dyn Fn(&[f64]) -> String| ratios.as_deref().map_or("–".into(), f);
        let above = |x: f64| cell(&|v| v.iter().filter(|&&r| r > x).count().to_string());
        let of_chord = |f: fn(&HandRow) -> Option<f64>| -> String {
            let v: Option<Vec<f64>> = g.iter().map(|r| f(r).map(|s| s / r.chord)).collect();
            v.map_or("–".into(), |v| format!("{:.3}", median(v)))
        };
        let kf: Vec<usize> = g.iter().map(|r| r.keyframes).collect();
        let fastest = |f: fn(&HandRow) -> Option<f64>| -> String {
            let v: Option<Vec<f64>> = g.iter().map(|r| f(r)).collect();
            v.map_or("–".into(), |v| format!("{:.2}", v.into_iter().fold(0.0, f64::max)))
        };
        let _ = writeln!(
            md,
            "| {label} | {} | {}–{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.4} | {} of {} |",
            g.len(),
            kf.iter().min().copied().unwrap_or(0),
            kf.iter().max().copied().unwrap_or(0),
            cell(&|v| format!("{:.3}", median(v.to_vec()))),
            cell(&|v| format!("{:.3}", v.iter().copied().fold(0.0, f64::max))),
            above(1.5),
            above(2.0),
            above(3.0),
            of_chord(|r| Some(r.speed)),
            of_chord(|r| r.rs_speed),
            of_chord(|r| r.slerp_speed),
            fastest(|r| Some(r.speed)),
            fastest(|r| r.rs_speed),
            g.iter().map(|r| r.norm).fold(f64::INFINITY, f64::min),
            g.iter().map(|r| r.failing).sum::<usize>(),
            g.iter().map(|r| r.segments).sum::<usize>(),
        );
    }
    let mut worst: Vec<(&HandRow, &Hand)> = rows.iter().zip(cases).filter(|(r, _)| r.ratio().is_some()).collect();
    worst.sort_by(|a, b| b.0.ratio().unwrap_or(0.0).total_cmp(&a.0.ratio().unwrap_or(0.0)));
    if !worst.is_empty() {
        let _ = writeln!(
            md,
            "\nThe {} largest G^3 / RS. *case*: its number in the family, from 0; *peak*: the middle of the sample \
             interval of g3motion's largest angular speed; *interval*: the keyframe interval it is in (of the \
             motion's); RotationSpline's likewise; *excess turn*: g3motion's largest in a keyframe interval (the \
             angles between consecutive samples summed over the interval, less the angle between its keyframes).\n",
            HAND_WORST.min(worst.len())
        );
        let _ = writeln!(
            md,
            "| family | case | keyframes | G^3 / RS | G^3 (rad/s) | RS (rad/s) | chord rate (rad/s) | peak, G^3 (s) | of [t_0, t_N] (s) | interval, G^3 | peak, RS (s) | interval, RS | excess turn, G^3 (degrees) |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for (r, c) in worst.iter().take(HAND_WORST) {
            let rs_at = r.rs_at.unwrap_or(f64::NAN);
            let _ = writeln!(
                md,
                "| {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | [{:.3}, {:.3}] | {} | {:.3} | {} | {:.1} |",
                r.family.label(),
                r.index,
                r.keyframes,
                r.ratio().unwrap_or(f64::NAN),
                r.speed,
                r.rs_speed.unwrap_or(f64::NAN),
                r.chord,
                r.speed_at,
                c.t[0],
                c.t[c.t.len() - 1],
                place(c, r.speed_at),
                rs_at,
                place(c, rs_at),
                r.excess.to_degrees(),
            );
        }
    }
    let _ = writeln!(md, "\n{}", hand_facts(cases, rows));
}

/// The measured facts under the table of hand-typed keyframes, as sentences.
fn hand_facts(cases: &[Hand], rows: &[HandRow]) -> String {
    let n = rows.len();
    let count = |f: &dyn Fn(&HandRow, &Hand) -> bool| rows.iter().zip(cases).filter(|(r, c)| f(r, c)).count();
    let ends = count(&|r, c| at_an_end(c, r.speed_at));
    let longer = count(&|_, c| c.t.len() > 3);
    let at_ends = count(&|r, _| r.speed_at_end);
    let mut s = format!(
        "Measured: g3motion's largest angular speed is in the first or last keyframe interval in {ends} of {n} \
         cases (a motion of 3 keyframes has no other; {longer} have more), at `t_0` or `t_N` itself (the first or \
         last sample interval) in {at_ends}"
    );
    let rs_ends: Option<Vec<(bool, bool)>> =
        rows.iter().zip(cases).map(|(r, c)| Some((at_an_end(c, r.rs_at?), r.rs_at_end?))).collect();
    if let Some(v) = rs_ends {
        let _ = write!(
            s,
            "; RotationSpline's in {} and {} of {n}",
            v.iter().filter(|x| x.0).count(),
            v.iter().filter(|x| x.1).count()
        );
    }
    s.push('.');
    if let Some(ratios) = rows.iter().map(HandRow::ratio).collect::<Option<Vec<f64>>>() {
        let below = ratios.iter().filter(|&&r| r < 1.0).count();
        let _ = write!(s, " g3motion turns slower at its peak than RotationSpline in {below} of {n} cases.");
    }
    let quarter = core::f64::consts::FRAC_PI_2;
    let largest = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0, f64::max).to_degrees();
    let _ = write!(
        s,
        " Turning the long way: the largest excess turn in a keyframe interval is above 90 degrees in {} of {n} \
         cases for g3motion (the largest {:.1} degrees)",
        count(&|r, _| r.excess > quarter),
        largest(&mut rows.iter().map(|r| r.excess)),
    );
    if let Some(v) = rows.iter().map(|r| r.rs_excess).collect::<Option<Vec<f64>>>() {
        let _ = write!(
            s,
            ", in {} for RotationSpline (the largest {:.1} degrees)",
            v.iter().filter(|&&x| x > quarter).count(),
            largest(&mut v.iter().copied())
        );
    }
    s.push('.');
    let rel = rows.iter().map(|r| (r.analytic - r.speed).abs() / r.speed).fold(0.0, f64::max);
    let _ = write!(
        s,
        " The largest `|Motion::pose_velocity_at_time(t).angular|` at the same times differs from g3motion's \
         finite differences by at most {:.2}% of them.",
        100.0 * rel
    );
    s
}

/// scipy on every keyframe set of the tables, in one run: curve (38)'s rows, then the body's, then
/// the noisy cases' (evaluated at the truth's samples `at`), then the hand-typed ones (at their
/// own sample times).
fn run_scipy(
    venv: &Path,
    hs: &[f64],
    body: &Body,
    noisy: &[Noisy],
    at: &[f64],
    hand: &[Hand],
) -> Result<(Vec<ScipyAt>, Versions)> {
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
    for (k, c) in hand.iter().enumerate() {
        cases.push(Keyed { name: format!("hand-{k}"), times: c.t.clone(), q: c.q.clone(), at: c.times() });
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
    let (hand, redrawn) = hand_cases();
    let (scipy, versions) = match &venv {
        Some(v) => {
            let (s, ver) = run_scipy(v, &hs, &body, &noisy, &sample_times(&truth), &hand)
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
    let first_hand = first_noisy + noisy.len();
    let hand_rows: Vec<HandRow> =
        hand.iter().enumerate().map(|(i, c)| measure_hand(c, sc(first_hand + i))).collect::<Result<_>>()?;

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
    write_hand(&mut md, &hand, redrawn, &hand_rows);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand-typed cases are as documented: 3 to 9 keyframes at increasing times with steps in
    /// [0.5, 2), one step about one axis (z only in family (a)) or a pause between keyframes, at
    /// least one turn, centres on the grid, and the same cases on every run.
    #[test]
    fn hand_typed_cases_are_as_documented() {
        let (cases, _) = hand_cases();
        assert_eq!(cases.len(), 3 * HAND_CASES);
        for c in &cases {
            let n = c.t.len();
            assert!((3..=9).contains(&n), "{n} keyframes");
            assert_eq!(c.t[0], 0.0);
            assert_eq!(c.q[0], DVec4::new(1.0, 0.0, 0.0, 0.0));
            assert!(c.t.windows(2).all(|w| (0.5..2.0).contains(&(w[1] - w[0]))));
            assert!(c.c.iter().all(|p| p.z == 0.0 && [p.x, p.y].iter().all(|v| [-1.0, 0.0, 1.0].contains(v))));
            assert!(c.q.windows(2).any(|w| w[0] != w[1]), "no turn");
            for w in c.q.windows(2) {
                let a = rotation_angle(w[1], w[0]).to_degrees();
                let ok = a < 1e-9 || c.family.steps().iter().any(|s| (s.abs() - a).abs() < 1e-9);
                assert!(ok, "{:?}: a step of {a} degrees", c.family);
                if c.family == Family::AboutZ {
                    let r = mul(g3motion_solver::quat::conj(w[0]), w[1]);
                    assert!(r.y.abs() < 1e-12 && r.z.abs() < 1e-12, "{:?}: not about z", c.family);
                }
            }
        }
        let (again, _) = hand_cases();
        assert!(cases.iter().zip(&again).all(|(a, b)| a.t == b.t && a.q == b.q && a.c == b.c));
    }

    #[test]
    fn peaks_and_excess_turns_of_a_known_motion() {
        // Keyframes 0, 90 degrees about z at t = 0, 1, 2; the samples turn 270 degrees in the first
        // interval (-270 degrees, the long way to +90, at a constant rate) and then rest.
        let rz = |deg: f64| {
            let h = deg.to_radians() / 2.0;
            DVec4::new(h.cos(), 0.0, 0.0, h.sin())
        };
        let case = Hand {
            family: Family::AboutZ,
            index: 0,
            t: vec![0.0, 1.0, 2.0],
            q: vec![rz(0.0), rz(90.0), rz(90.0)],
            c: vec![DVec3::ZERO; 3],
        };
        let times: Vec<f64> = (0..=200).map(|k| k as f64 / 100.0).collect();
        let q: Vec<DVec4> = times.iter().map(|&t| rz(-270.0 * t.min(1.0))).collect();
        let (speed, at, end) = peak_speed(&q, &times);
        assert!((speed - 270f64.to_radians()).abs() < 1e-9 && at < 1.0 && !end);
        assert!((excess_turn(&case, &q, &times).to_degrees() - 180.0).abs() < 1e-9);
        assert_eq!(place(&case, 1.5), "2 of 2 (last)");
        assert!(at_an_end(&case, 0.5));
        assert_eq!(median(vec![3.0, 1.0, 2.0, 10.0]), 2.5);
    }
}
