//! The measurements: every size timed in rounds against scipy and the `splines` crate, the solve's
//! breakdown and the other g3motion modes ([`measure_size`]), and the error against the number of
//! keyframes on a fixed interval ([`measure_fixed`]).

use super::alternatives::{Keys, Mode, SplinesQuat, scalar_first};
use super::data::{Data, VARIANTS, Variant, dense_times, truth};
use super::npy;
use super::results::{Breakdown, FixedRow, G3Acc, InterpTimings, Round, SizeResult, combine, combine_rounds};
use super::scipy::{self, Case};
use super::settings::*;
use super::timing::{Routine, Timing, interleaved, routine, routine_batched, time};
use crate::rotation_angle;
use anyhow::{Context, Result, anyhow};
use g3motion_solver::prepare::Prepared;
use g3motion_solver::quat::from_dquat;
use g3motion_solver::spline::{SphericalSpline, locate};
use g3motion_solver::{Motion, Pose, Precision, SegmentData, solve_segment};
use glam::DVec4;
use std::hint::black_box;
use std::path::Path;

/// The largest rotation angle between `a` and the exact motion at `times`.
fn max_angle(a: &[DVec4], times: &[f64]) -> f64 {
    a.iter().zip(times).map(|(q, &t)| rotation_angle(*q, truth(t).0)).fold(0.0, f64::max)
}

/// g3motion at times (through its time map) against the exact motion.
fn g3_errors(m: &Motion, times: &[f64]) -> G3Acc {
    let mut e = G3Acc { admissible: admissible(m), dd: dd_count(m), ..G3Acc::default() };
    let n = m.segment_count();
    for &t in times {
        let s = m.param_at_time(t);
        let p = m.pose(s);
        let (q, c) = truth(t);
        let rot = rotation_angle(from_dquat(p.rotation), q);
        let centre = (p.translation - c).length();
        e.rot = e.rot.max(rot);
        e.centre = e.centre.max(centre);
        if m.segments()[locate(s, n).0 - 1].failure.is_none() {
            e.rot_adm = e.rot_adm.max(rot);
            e.centre_adm = e.centre_adm.max(centre);
        }
    }
    e
}

/// The `splines` crate's Catmull-Rom's and Hermite's largest rotation errors at `times`.
fn splines_errors(keys: &Keys, times: &[f64]) -> Vec<f64> {
    [Mode::CatmullRom, Mode::Hermite]
        .iter()
        .map(|&mode| {
            let s = SplinesQuat::build(keys, mode);
            let v: Vec<DVec4> = times.iter().map(|&t| scalar_first(s.eval(t))).collect();
            max_angle(&v, times)
        })
        .collect()
}

/// Segments solved in double-double.
fn dd_count(m: &Motion) -> usize {
    m.spherical()
        .segments
        .iter()
        .filter(|s| s.analysis.as_ref().is_ok_and(|a| a.precision == Precision::DoubleDouble))
        .count()
}

/// Admissible segments.
fn admissible(m: &Motion) -> usize {
    m.segments().iter().filter(|s| s.failure.is_none()).count()
}

/// Measures `k` keyframes: the rounds, the breakdown, the accuracy (`units`: the equally spaced
/// and random numbers the evaluation parameters and times are made of).
///
/// # Errors
/// When a motion cannot be solved or the Python side fails.
pub fn measure_size(
    k: usize,
    quick: bool,
    dir: &Path,
    py: &Path,
    evals: usize,
    units: &(Vec<f64>, Vec<f64>),
) -> Result<SizeResult> {
    let n = k - 1;
    let big = k >= 100_000;
    let data = Data::new(Variant::Alg1.project(n, H));
    let (t0, t1) = data.span();
    let name = format!("k{k}");
    let acc_times = dense_times(t0, t1, n, ACC_PER_SEGMENT);
    // Evaluation sets: spline parameters s in [0, N] for `poses`, times in [t0, tN] for the rest,
    // from the same numbers in [0, 1].
    let to_s = |u: &Vec<f64>| u.iter().map(|x| x * n as f64).collect::<Vec<f64>>();
    let to_t = |u: &Vec<f64>| u.iter().map(|x| t0 + x * (t1 - t0)).collect::<Vec<f64>>();
    let (s_uni, s_rnd, t_uni, t_rnd) = (to_s(&units.0), to_s(&units.1), to_t(&units.0), to_t(&units.1));
    let mut case = Case::new(dir, &name, &data, &acc_times)?;
    npy::write_f64(&dir.join(format!("{name}-uniform.npy")), &[evals], &t_uni)?;
    npy::write_f64(&dir.join(format!("{name}-random.npy")), &[evals], &t_rnd)?;
    case.eval = Some(serde_json::json!({
        "uniform": format!("{name}-uniform.npy"),
        "random": format!("{name}-random.npy"),
    }));
    let q3 = |r: usize| if quick { 3 } else { r };
    let r = q3(if big { REP_BIG } else { REP });
    case.build_repeats = q3(if big { PY_BUILD_BIG } else { PY_BUILD });
    case.eval_repeats = q3(if big { PY_EVAL_BIG } else { PY_EVAL });
    let acc_case = case.clone();
    let p = &data.project;
    let m = Motion::new(p)?;
    let pp = Variant::Poses.project(n, H);
    let keys = data.keys();
    let built = [Mode::CatmullRom, Mode::Hermite].map(|mode| (mode, SplinesQuat::build(&keys, mode)));
    let mut out = vec![Pose::default(); evals];
    let mut qout = vec![glam030::DQuat::IDENTITY; evals];
    // Evaluation by time through the batch API (`poses_at_times`: the segment is searched from
    // the previous one; each time map is inverted by safeguarded Newton).
    let by_time = |times: &[f64], out: &mut [Pose]| m.poses_at_times(times, out);
    let (er, tr) = (q3(REP_POSES), q3(if big { REP_SLOW_BIG } else { REP_SLOW }));
    let n_rounds = rounds(quick);
    // The all-core figures: the same two solves in a pool of all the machine's cores (every other
    // g3motion figure is on rayon's global pool, limited to one thread by the program).
    let threads = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .with_context(|| format!("a rayon pool of {threads} threads"))?;
    let mut rounds = Vec::new();
    for round in 1..=n_rounds {
        eprintln!("[{k} keyframes] round {round} of {n_rounds}: scipy");
        let sc = scipy::run(py, dir, &name, std::slice::from_ref(&case))?;
        // scipy's results at the accuracy times are written once.
        case.accuracy_times = None;
        let scipy = sc.cases.into_iter().next().ok_or_else(|| anyhow!("no scipy result"))?;
        eprintln!("[{k} keyframes] round {round} of {n_rounds}: g3motion, splines");
        rounds.push(Round {
            scipy,
            solve: time(r, || Motion::new(black_box(p))),
            solve_poses: time(r, || Motion::new(black_box(&pp))),
            solve_all: pool.install(|| time(r, || Motion::new(black_box(p)))),
            solve_poses_all: pool.install(|| time(r, || Motion::new(black_box(&pp)))),
            poses_uniform: time(er, || m.poses(black_box(&s_uni), &mut out)),
            poses_random: time(er, || m.poses(black_box(&s_rnd), &mut out)),
            by_time_uniform: time(tr, || by_time(black_box(&t_uni), &mut out)),
            by_time_random: time(tr, || by_time(black_box(&t_rnd), &mut out)),
            splines: built
                .iter()
                .map(|(mode, s)| InterpTimings {
                    build: time(r, || SplinesQuat::build(black_box(&keys), *mode)),
                    eval_uniform: time(tr, || s.eval_many(black_box(&t_uni), &mut qout)),
                    eval_random: time(tr, || s.eval_many(black_box(&t_rnd), &mut qout)),
                })
                .collect(),
        });
    }

    eprintln!("[{k} keyframes] g3motion breakdown and modes");
    let rp = q3(if big { REP_BIG } else { REP_PARTS });
    let prepared = Prepared::new(p)?;
    let choice = |l| p.root_choice(l);
    let spherical = SphericalSpline::solve(&prepared, choice);
    let seg_data: Vec<(SegmentData, bool)> = spherical
        .segments
        .iter()
        .map(|s| {
            let dd = s.analysis.as_ref().is_ok_and(|a| a.precision == Precision::DoubleDouble);
            (prepared.segment_data(s.segment), dd)
        })
        .collect();
    let f64_data: Vec<SegmentData> = seg_data.iter().filter(|x| !x.1).map(|x| x.0).collect();
    let dd_data: Vec<SegmentData> = seg_data.iter().filter(|x| x.1).map(|x| x.0).collect();
    let mut modes = vec![m.clone()];
    let mut mode_projects = Vec::new();
    for v in &VARIANTS[1..] {
        let pv = v.project(n, H);
        modes.push(Motion::new(&pv)?);
        mode_projects.push(pv);
    }
    // All parts in turn, sample by sample, with `Motion::new` itself and the other modes.
    let mut routines: Vec<Routine> = vec![
        routine(|| Motion::new(black_box(p))),
        routine(|| p.validate()),
        routine(|| Prepared::new(black_box(p))),
        routine_batched(
            || prepared.clone(),
            |mut d| {
                d.apply_algorithm1(None);
                d
            },
        ),
        routine(|| SphericalSpline::solve(black_box(&prepared), choice)),
        routine(|| f64_data.iter().map(solve_segment).collect::<Vec<_>>()),
        routine(|| dd_data.iter().map(solve_segment).collect::<Vec<_>>()),
        routine_batched(|| (prepared.clone(), spherical.clone()), |(d, s)| Motion::from_parts(d, s)),
    ];
    for pv in &mode_projects {
        routines.push(routine(move || Motion::new(black_box(pv))));
    }
    let t = interleaved(rp, &mut routines);
    drop(routines);
    let breakdown = Breakdown {
        total: t[0],
        validate: t[1],
        prepare: t[2],
        algorithm1: t[3],
        spherical: t[4],
        spherical_f64: t[5],
        spherical_dd: if dd_data.is_empty() { Timing::default() } else { t[6] },
        assemble: t[7],
    };
    let mode_solves = t[8..].to_vec();

    eprintln!("[{k} keyframes] accuracy");
    let (rs_q, slerp_q) = acc_case.results(dir)?;
    let c = |f: fn(&Round) -> Timing| combine(&rounds.iter().map(f).collect::<Vec<_>>());
    let (scipy, splines) = combine_rounds(&rounds);
    Ok(SizeResult {
        keyframes: k,
        segments: n,
        solve: c(|r| r.solve),
        solve_poses: c(|r| r.solve_poses),
        threads,
        solve_all: c(|r| r.solve_all),
        solve_poses_all: c(|r| r.solve_poses_all),
        poses_uniform: c(|r| r.poses_uniform),
        poses_random: c(|r| r.poses_random),
        by_time_uniform: c(|r| r.by_time_uniform),
        by_time_random: c(|r| r.by_time_random),
        splines,
        scipy,
        rounds,
        breakdown,
        mode_solves,
        acc_samples: acc_times.len(),
        g3: modes.iter().map(|m| g3_errors(m, &acc_times)).collect(),
        err_rs: max_angle(&rs_q, &acc_times),
        err_slerp: max_angle(&slerp_q, &acc_times),
        err_splines: splines_errors(&keys, &acc_times),
    })
}

/// The error-against-N rows and the versions Python reported.
///
/// # Errors
/// When a motion cannot be solved or the Python side fails.
pub fn measure_fixed(dir: &Path, py: &Path, ns: &[usize]) -> Result<(Vec<FixedRow>, [String; 3])> {
    let mut cases = Vec::new();
    let mut parts = Vec::new();
    for &n in ns {
        let h = FIXED_T / n as f64;
        let data = Data::new(Variant::Alg1.project(n, h));
        let times = dense_times(0.0, FIXED_T, n, FIXED_PER_SEGMENT);
        cases.push(Case::new(dir, &format!("fixed{n}"), &data, &times)?);
        parts.push((n, h, data, times));
    }
    eprintln!("[error against N] scipy");
    let out = scipy::run(py, dir, "fixed", &cases)?;
    let versions = [out.python, out.numpy, out.scipy];
    eprintln!("[error against N] g3motion, splines");
    let mut rows = Vec::new();
    for ((n, h, data, times), case) in parts.into_iter().zip(&cases) {
        let g3 = VARIANTS
            .iter()
            .map(|v| Ok(g3_errors(&Motion::new(&v.project(n, h))?, &times)))
            .collect::<Result<Vec<G3Acc>>>()?;
        let (rs, sl) = case.results(dir)?;
        let inner = |t: f64| t >= h && t <= FIXED_T - h;
        let keys = data.keys();
        let cr = SplinesQuat::build(&keys, Mode::CatmullRom);
        let (ti, rsi): (Vec<f64>, Vec<DVec4>) =
            times.iter().zip(&rs).filter(|x| inner(*x.0)).map(|(t, q)| (*t, *q)).unzip();
        let cri: Vec<DVec4> = ti.iter().map(|&t| scalar_first(cr.eval(t))).collect();
        rows.push(FixedRow {
            segments: n,
            h,
            g3,
            rs: max_angle(&rs, &times),
            slerp: max_angle(&sl, &times),
            splines: splines_errors(&keys, &times),
            rs_interior: max_angle(&rsi, &ti),
            cr_interior: max_angle(&cri, &ti),
        });
    }
    Ok((rows, versions))
}
