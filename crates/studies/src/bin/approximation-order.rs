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
//! `cargo run --release -p g3motion-studies --bin approximation-order -- docs/` writes
//! `docs/approximation-order.md`, `docs/approximation-order.png` and
//! `docs/approximation-order-rigid-body.png`. scipy runs in the Python environment of the
//! benchmark comparison (`--venv DIR`, default `$CARGO_TARGET_DIR/bench-venv` or
//! `target/bench-venv`, made when missing); `--no-scipy` leaves its columns out.

use anyhow::{Context, Result};
use g3motion_solver::examples::{TorqueFreeBody, curve38};
use g3motion_solver::prepare::U3Mode;
use g3motion_solver::quat::from_dquat;
use g3motion_solver::{Keyframe, Motion, Project};
use g3motion_studies::args::Args;
use g3motion_studies::compare::format::observed_orders;
use g3motion_studies::compare::python::{self, Keyed, ScipyAt, Versions};
use g3motion_studies::interpolants::{Squad, hermite};
use g3motion_studies::plot::{Series, loglog};
use g3motion_studies::rotation_angle;
use glam::DVec4;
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
        poses: at(&|s| from_dquat(m.pose_at_time(s).rotation)),
        centre: centre / body.extent,
        rs: scipy.map(|x| max_angle(&x.rotation_spline, truth)),
        slerp: scipy.map(|x| max_angle(&x.slerp, truth)),
        hermite: at(&|s| hermite(&t, &q, &u, s)),
        squad: at(&|s| squad.eval(s)),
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

/// scipy on every keyframe set of both tables, in one run: curve (38)'s rows, then the body's.
fn run_scipy(venv: &Path, hs: &[f64], body: &Body) -> Result<(Vec<ScipyAt>, Versions)> {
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
    let (scipy, versions) = match &venv {
        Some(v) => {
            let (s, ver) = run_scipy(v, &hs, &body)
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
            r.segments,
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
            r.keyframes - 1,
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
