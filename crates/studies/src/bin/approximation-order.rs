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
//! Beside it, on the same keyframes: the C^1 cubic Hermite quaternion spline with the same
//! velocities, renormalised, and Shoemake's SQUAD. Also the G^3 spline built from orientations
//! and velocities alone (`U^[2]`, `U^[3]` estimated, Algorithm 1 where needed).
//!
//! `cargo run --release -p g3motion-studies --bin approximation-order -- docs/` writes
//! `docs/approximation-order.md` and `docs/approximation-order.png`.

use anyhow::{Context, Result};
use g3motion_solver::examples::curve38;
use g3motion_solver::prepare::U3Mode;
use g3motion_solver::quat::from_dquat;
use g3motion_solver::{Keyframe, Motion, Project};
use g3motion_studies::interpolants::{Squad, hermite};
use g3motion_studies::plot::{Series, loglog};
use g3motion_studies::rotation_angle;
use glam::DVec4;
use plotters::style::RGBColor;
use std::fmt::Write as _;
use std::path::PathBuf;

const S_END: f64 = 5.0;
const SAMPLES_PER_SEGMENT: usize = 16;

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

struct Row {
    h: f64,
    segments: usize,
    admissible: usize,
    geometric: f64,
    timed: f64,
    estimated_admissible: usize,
    estimated_geometric: f64,
    hermite: f64,
    squad: f64,
}

fn measure(h: f64) -> Result<Row> {
    let p = project(h, true);
    let m = Motion::new(&p)?;
    let n = m.segment_count();
    let admissible = m.segments().iter().filter(|s| s.failure.is_none()).count();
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
    let estimated_admissible = me.segments().iter().filter(|s| s.failure.is_none()).count();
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
    let d = &m.data;
    let squad = Squad::new(&d.param, &d.q);
    let mut herm: f64 = 0.0;
    let mut sq: f64 = 0.0;
    for k in 0..=n * SAMPLES_PER_SEGMENT {
        let s = S_END * k as f64 / (n * SAMPLES_PER_SEGMENT) as f64;
        let truth = curve38(s)[0];
        herm = herm.max(rotation_angle(hermite(&d.param, &d.q, &d.u, s), truth));
        sq = sq.max(rotation_angle(squad.eval(s), truth));
    }
    Ok(Row {
        h,
        segments: n,
        admissible,
        geometric,
        timed,
        estimated_admissible,
        estimated_geometric,
        hermite: herm,
        squad: sq,
    })
}

fn orders(v: &[f64]) -> Vec<String> {
    let mut out = vec!["".to_string()];
    for w in v.windows(2) {
        out.push(if w[0] > 0.0 && w[1] > 0.0 { format!("{:.2}", (w[0] / w[1]).log2()) } else { "–".into() });
    }
    out
}

fn main() -> Result<()> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "docs".into()));
    std::fs::create_dir_all(&dir)?;
    let hs = [1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125];
    let rows: Vec<Row> = hs.iter().map(|&h| measure(h)).collect::<Result<_>>()?;
    let col = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let (g, t, e, hm, sq) =
        (col(|r| r.geometric), col(|r| r.timed), col(|r| r.estimated_geometric), col(|r| r.hermite), col(|r| r.squad));
    let (og, ot, oe, oh, os) = (orders(&g), orders(&t), orders(&e), orders(&hm), orders(&sq));
    let mut md = String::new();
    let _ = writeln!(md, "# Approximation order, measured\n");
    let _ =
        writeln!(md, "Generated by `cargo run --release -p g3motion-studies --bin approximation-order -- docs/`.\n");
    let _ = writeln!(
        md,
        "Curve (38) of the paper's Example 1 sampled at `s_i = i h` on [0, 5] with its exact derivatives; \
         the largest rotation angle (radians) between each interpolant and the original, with the \
         observed order `log2(e(h) / e(h/2))`. *G^3 geometric*: the distance from points of the G^3 spline \
         (exact data `Q, U, U^[2], U^[3]`) to the original curve; *G^3 at equal time*: the spline through \
         its time map against the original at the same parameter; *G^3 from Q, U*: `U^[2]`, `U^[3]` \
         estimated by local polynomials, Algorithm 1 where needed (repair mode); *Hermite C^1*: the cubic \
         Hermite quaternion spline with the same velocities, renormalised; *SQUAD*: Shoemake's. Errors of \
         the G^3 spline are measured on its admissible segments only (the count is given).\n"
    );
    let _ = writeln!(
        md,
        "| h | segments | admissible (exact data) | G^3 geometric | order | G^3 at equal time | order | admissible (Q, U) | G^3 from Q, U | order | Hermite C^1 | order | SQUAD | order |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (i, r) in rows.iter().enumerate() {
        let _ = writeln!(
            md,
            "| 1/{} | {} | {} | {:.3e} | {} | {:.3e} | {} | {} | {:.3e} | {} | {:.3e} | {} | {:.3e} | {} |",
            (1.0 / r.h).round(),
            r.segments,
            r.admissible,
            r.geometric,
            og[i],
            r.timed,
            ot[i],
            r.estimated_admissible,
            r.estimated_geometric,
            oe[i],
            r.hermite,
            oh[i],
            r.squad,
            os[i]
        );
    }
    print!("{md}");
    let png = dir.join("approximation-order.png");
    let pts = |v: &[f64]| hs.iter().zip(v).map(|(&h, &e)| (h, e)).collect::<Vec<_>>();
    loglog(
        &png,
        "Largest rotation error against curve (38)",
        "spacing h",
        "max angle (rad)",
        &[
            Series { name: "G^3, exact data (geometric)".into(), colour: RGBColor(200, 30, 60), points: pts(&g) },
            Series { name: "G^3, exact data (equal time)".into(), colour: RGBColor(240, 140, 40), points: pts(&t) },
            Series { name: "G^3 from Q, U".into(), colour: RGBColor(120, 60, 170), points: pts(&e) },
            Series { name: "Hermite C^1 (renormalised)".into(), colour: RGBColor(30, 110, 200), points: pts(&hm) },
            Series { name: "SQUAD".into(), colour: RGBColor(40, 150, 60), points: pts(&sq) },
        ],
        (900, 600),
    )?;
    let _ = writeln!(md, "\n![errors against spacing](approximation-order.png)");
    let out = dir.join("approximation-order.md");
    std::fs::write(&out, md).with_context(|| format!("{}", out.display()))?;
    eprintln!("wrote {} and {}", out.display(), png.display());
    Ok(())
}
