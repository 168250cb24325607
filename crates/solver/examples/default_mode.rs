//! The default mode from poses alone (every setting at `Project::default()`), timed and dumped.
//!
//! - `default_mode time [keyframes] [runs]`: `Motion::new` of the poses-alone benchmark project
//!   (`smooth_motion_project(keyframes, 0.5, 50)` stripped to times, `q` and `c`, as the harness's
//!   `Variant::Poses`), `runs` times; prints the median and the fastest, in ms.
//! - `default_mode dump FILE`: the prepared data, control points and poses of a set of projects
//!   (the example projects, poses alone at several sizes and spacings, the rigid body, motions with
//!   pauses and single-axis turns, the benchmark's other variants) as raw little-endian `f64`.
//! - `default_mode compare A B`: the largest difference of two dumps, relative to
//!   `max(1, |a|)`; exit status 1 above `1e-12`.
// `!(x <= y)` is deliberate, as in the library: true for NaN, so a NaN difference counts.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use g3motion_solver::examples::{TorqueFreeBody, smooth_motion_project, smooth_motion_raw};
use g3motion_solver::prepare::U3Mode;
use g3motion_solver::{Keyframe, Motion, Project};
use glam::DVec4;
use std::time::Instant;

fn poses_alone(n: usize, h: f64) -> Project {
    let p = smooth_motion_project(n, h, 50.0);
    let keyframes = p.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect();
    Project { keyframes, ..Project::default() }
}

/// A small deterministic generator (xorshift), uniform in `[-1, 1)`.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn axis_angle(axis: [f64; 3], angle: f64) -> [f64; 4] {
    let (s, c) = (0.5 * angle).sin_cos();
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    [c, s * axis[0] / n, s * axis[1] / n, s * axis[2] / n]
}

fn mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let (a, b) = (DVec4::from_array(a), DVec4::from_array(b));
    [
        a.x * b.x - a.y * b.y - a.z * b.z - a.w * b.w,
        a.x * b.y + a.y * b.x + a.z * b.w - a.w * b.z,
        a.x * b.z - a.y * b.w + a.z * b.x + a.w * b.y,
        a.x * b.w + a.y * b.z - a.z * b.y + a.w * b.x,
    ]
}

fn projects() -> Vec<(String, Project)> {
    let mut out = Vec::new();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples");
    let mut files: Vec<_> = std::fs::read_dir(dir).into_iter().flatten().flatten().map(|e| e.path()).collect();
    files.sort();
    for f in files {
        let Ok(text) = std::fs::read_to_string(&f) else { continue };
        match Project::from_json(&text) {
            Ok(p) => {
                let alone = Project {
                    keyframes: p
                        .keyframes
                        .iter()
                        .map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) })
                        .collect(),
                    ..Project::default()
                };
                out.push((format!("{}", f.display()), p));
                out.push((format!("{} (poses alone)", f.display()), alone));
            }
            Err(e) => eprintln!("{}: {e}", f.display()),
        }
    }
    for (n, h) in [(2, 0.5), (9, 0.5), (100, 0.5), (1_000, 0.5), (10_000, 0.5), (1_000, 0.05), (300, 2.0)] {
        out.push((format!("poses alone {n} h {h}"), poses_alone(n, h)));
    }
    let mut alg1 = smooth_motion_project(300, 0.5, 50.0);
    out.push(("algorithm 1, 300".into(), alg1.clone()));
    alg1.u3_rule = U3Mode::Repair;
    out.push(("repair, 300".into(), alg1));
    let body = TorqueFreeBody::new(256, 1.0 / 64.0);
    for stride in [32, 16, 8, 4, 2, 1] {
        out.push((format!("rigid body stride {stride}"), body.project(stride)));
    }
    // Noisy samples of the smooth motion, and random smooth motions at random spacings.
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for (n, noise) in [(200, 1e-3), (50, 1e-2)] {
        let keyframes = (0..=n)
            .map(|i| {
                let s = i as f64 * 0.5;
                let (q, c) = smooth_motion_raw(s);
                let q = q[0] + DVec4::new(rng.next(), rng.next(), rng.next(), rng.next()) * noise;
                Keyframe { time: Some(s), ..Keyframe::pose(q.to_array(), c[0].to_array()) }
            })
            .collect();
        out.push((format!("noisy {n} {noise}"), Project { keyframes, ..Project::default() }));
    }
    for m in 0..20 {
        let n = 3 + (rng.next().abs() * 47.0) as usize;
        let w: Vec<f64> = (0..12).map(|_| rng.next() * 2.0).collect();
        let mut t = 0.0;
        let keyframes = (0..n)
            .map(|_| {
                t += 0.1 + rng.next().abs();
                let a = [w[0] * t + w[1] * (w[2] * t).sin(), w[3] * t, w[4] * (w[5] * t).cos(), w[6] * t];
                let q = [1.5 + a[0].cos(), a[1].sin(), a[2].cos(), a[3].sin()];
                let c = [w[7] * t, w[8] * (w[9] * t).sin(), w[10] * t * t + w[11]];
                Keyframe { time: Some(t), ..Keyframe::pose(q, c) }
            })
            .collect();
        out.push((format!("random {m}"), Project { keyframes, ..Project::default() }));
    }
    // Pauses and turns about one or changing axes, by hand.
    let z = [0.0, 0.0, 1.0];
    let x = [1.0, 0.0, 0.0];
    let turns: Vec<Vec<([f64; 4], [f64; 3])>> = vec![
        (0..8).map(|i| (axis_angle(z, 0.4 * i as f64), [0.0; 3])).collect(),
        (0..8).map(|i| (axis_angle(z, 0.1 * (i * i) as f64), [i as f64, 0.0, 0.0])).collect(),
        vec![
            (axis_angle(z, 0.0), [0.0; 3]),
            (axis_angle(z, 0.0), [0.0; 3]),
            (axis_angle(z, 0.5), [0.0; 3]),
            (mul(axis_angle(x, 0.6), axis_angle(z, 0.5)), [0.0; 3]),
            (mul(axis_angle(x, 1.2), axis_angle(z, 0.5)), [0.0; 3]),
            (mul(axis_angle(x, 1.2), axis_angle(z, 0.5)), [0.0; 3]),
            (mul(axis_angle(x, 1.5), axis_angle(z, 0.5)), [1.0, 0.0, 0.0]),
        ],
        vec![
            (axis_angle(z, 0.0), [0.0; 3]),
            (axis_angle(z, 0.3), [0.0; 3]),
            (axis_angle(z, 0.6), [1.0; 3]),
            (axis_angle(z, 0.6), [2.0; 3]),
            (axis_angle(z, 0.9), [2.0; 3]),
            (mul(axis_angle(x, 0.4), axis_angle(z, 0.9)), [2.0; 3]),
            (mul(axis_angle(x, 0.8), axis_angle(z, 0.9)), [2.0; 3]),
        ],
    ];
    for (m, poses) in turns.into_iter().enumerate() {
        let keyframes = poses
            .into_iter()
            .enumerate()
            .map(|(i, (q, c))| Keyframe { time: Some(i as f64 * 0.7), ..Keyframe::pose(q, c) })
            .collect();
        out.push((format!("hand-typed {m}"), Project { keyframes, ..Project::default() }));
    }
    out
}

fn dump(path: &str) -> std::io::Result<()> {
    let mut v: Vec<f64> = Vec::new();
    // Where each project's sections start: `offset name: section` lines in `path.idx`.
    let mut index = String::new();
    for (name, p) in projects() {
        index.push_str(&format!("{} {name}: data\n", v.len()));
        let Ok(m) = Motion::new(&p) else {
            eprintln!("{name}: input error");
            v.push(f64::NAN);
            continue;
        };
        let d = m.data();
        for i in 0..d.len() {
            for x in [d.q[i], d.u[i], d.u2[i], d.u3[i]] {
                v.extend(x.to_array());
            }
            for x in [d.c[i], d.f[i], d.f2[i], d.f3[i]] {
                v.extend(x.to_array());
            }
            v.push(if d.spline[i] { 1.0 } else { 0.0 });
        }
        index.push_str(&format!("{} {name}: segments\n", v.len()));
        for s in m.segments() {
            v.push(if s.failure.is_some() { 1.0 } else { 0.0 });
            for b in s.q_bezier {
                v.extend(b.to_array());
            }
            for b in s.w_bezier.unwrap_or([glam::DVec3::ZERO; 8]) {
                v.extend(b.to_array());
            }
        }
        index.push_str(&format!("{} {name}: poses\n", v.len()));
        let n = m.segment_count() as f64;
        let (t0, t1) = m.time_range();
        for k in 0..=400 {
            let pose = m.pose(n * k as f64 / 400.0);
            v.extend(pose.rotation.to_array());
            v.extend(pose.translation.to_array());
            let pose = m.pose_at_time(t0 + (t1 - t0) * k as f64 / 400.0);
            v.extend(pose.rotation.to_array());
            v.extend(pose.translation.to_array());
        }
        eprintln!(
            "{name}: {} segments, {} failing",
            m.segment_count(),
            m.segments().iter().filter(|s| s.failure.is_some()).count()
        );
    }
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    std::fs::write(format!("{path}.idx"), index)?;
    std::fs::write(path, bytes)
}

fn read(path: &str) -> std::io::Result<Vec<f64>> {
    let b = std::fs::read(path)?;
    Ok(b.chunks_exact(8).map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])).collect())
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize| args.get(i).map(String::as_str);
    match arg(1) {
        Some("dump") => {
            if let Err(e) = dump(arg(2).unwrap_or("dump.bin")) {
                eprintln!("{e}");
                return std::process::ExitCode::FAILURE;
            }
        }
        Some("kinds") => {
            // The segments of the projects whose name contains the argument.
            let want = arg(2).unwrap_or("");
            for (name, p) in projects().into_iter().filter(|(n, _)| n.contains(want)) {
                let Ok(m) = Motion::new(&p) else { continue };
                println!("{name}");
                for s in &m.spherical().segments {
                    let failure = m.segments()[s.segment - 1].failure.as_ref().map(|f| format!("{f:?}"));
                    println!(
                        "  {}: {:?}, out of plane {:.3e}, linear {}, {failure:?}",
                        s.segment, s.kind, s.out_of_plane, s.linear
                    );
                }
            }
        }
        Some("prepare") => {
            // Prepared::new alone, `runs` times (for a profiler).
            let n: usize = arg(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
            let runs: usize = arg(3).and_then(|s| s.parse().ok()).unwrap_or(11);
            let p = poses_alone(n, 0.5);
            for _ in 0..runs {
                std::hint::black_box(g3motion_solver::prepare::Prepared::new(&p).is_ok());
            }
        }
        Some("fit") => {
            // QuarticSpline::fit_clamped alone (zero reference), `runs` times (for a profiler).
            let n: usize = arg(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
            let runs: usize = arg(3).and_then(|s| s.parse().ok()).unwrap_or(11);
            let t: Vec<f64> = (0..=n).map(|i| i as f64 * 0.5).collect();
            let pts: Vec<[f64; 7]> = t.iter().map(|&s| [s.sin(), s.cos(), 0.0, 0.0, s, 0.0, 1.0]).collect();
            for _ in 0..runs {
                std::hint::black_box(
                    g3motion_solver::quartic_spline::QuarticSpline::fit_clamped(&t, &pts, |_| [[0.0; 7]; 5], [0, 0])
                        .is_ok(),
                );
            }
        }
        Some("phases") => {
            // The parts of Motion::new from poses alone, each the fastest of `runs`.
            use g3motion_solver::prepare::Prepared;
            use g3motion_solver::quartic_spline::QuarticSpline;
            use g3motion_solver::spline::SphericalSpline;
            let n: usize = arg(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
            let runs: usize = arg(3).and_then(|s| s.parse().ok()).unwrap_or(11);
            let p = poses_alone(n, 0.5);
            let Ok(prepared) = Prepared::new(&p) else { return std::process::ExitCode::FAILURE };
            let (t, q, c) = (&prepared.param, &prepared.q, &prepared.c);
            let rest = vec![false; q.len()];
            let best = |f: &mut dyn FnMut()| {
                (0..runs.max(1))
                    .map(|_| {
                        let t0 = Instant::now();
                        f();
                        t0.elapsed().as_secs_f64() * 1e3
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            let pts: Vec<[f64; 7]> = q.iter().zip(c).map(|(a, b)| [a.x, a.y, a.z, a.w, b.x, b.y, b.z]).collect();
            let fit = best(&mut || {
                std::hint::black_box(QuarticSpline::fit_clamped(t, &pts, |_| [[0.0; 7]; 5], [0, 0]).is_ok());
            });
            let data = best(&mut || {
                std::hint::black_box(g3motion_solver::spline_estimator::data(t, q, c, &rest));
            });
            let mut prep = f64::INFINITY;
            for _ in 0..runs.max(1) {
                let t0 = Instant::now();
                let d = Prepared::new(&p);
                prep = prep.min(t0.elapsed().as_secs_f64() * 1e3);
                drop(d);
            }
            let choices: Vec<_> = (1..prepared.len()).map(|l| prepared.root_choice(l)).collect();
            let solve = best(&mut || {
                std::hint::black_box(SphericalSpline::solve(&prepared, |l| choices[l - 1]));
            });
            let spherical = SphericalSpline::solve(&prepared, |l| choices[l - 1]);
            let mut parts = f64::INFINITY;
            for _ in 0..runs.max(1) {
                let (d, s) = (prepared.clone(), spherical.clone());
                let t0 = Instant::now();
                let m = Motion::from_parts(d, s);
                parts = parts.min(t0.elapsed().as_secs_f64() * 1e3);
                drop(m);
            }
            // Freed after the clock stops, as in the harness.
            let mut whole = f64::INFINITY;
            for _ in 0..runs.max(1) {
                let t0 = Instant::now();
                let m = Motion::new(&p);
                whole = whole.min(t0.elapsed().as_secs_f64() * 1e3);
                drop(m);
            }
            println!(
                "{} keyframes (fastest of {runs}): fit alone {fit:.2} ms, spline_estimator::data {data:.2}, Prepared::new {prep:.2}, \
                 SphericalSpline::solve {solve:.2}, Motion::from_parts {parts:.2}, Motion::new {whole:.2}",
                n + 1
            );
        }
        Some("compare") => {
            let (Ok(a), Ok(b)) = (read(arg(2).unwrap_or("a.bin")), read(arg(3).unwrap_or("b.bin"))) else {
                eprintln!("cannot read the dumps");
                return std::process::ExitCode::FAILURE;
            };
            if a.len() != b.len() {
                eprintln!("lengths differ: {} and {}", a.len(), b.len());
                return std::process::ExitCode::FAILURE;
            }
            // The sections of the first dump's index: `offset name: section`.
            let index: Vec<(usize, String)> = std::fs::read_to_string(format!("{}.idx", arg(2).unwrap_or("a.bin")))
                .unwrap_or_default()
                .lines()
                .filter_map(|l| l.split_once(' ').and_then(|(o, n)| Some((o.parse::<usize>().ok()?, n.to_string()))))
                .collect();
            let kinds = ["data", "segments", "poses"];
            // Per kind of section: the largest difference and where.
            let mut worst_of = [(0.0f64, 0usize); 3];
            let mut exact = 0usize;
            let mut section = 0usize;
            for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                while section + 1 < index.len() && index[section + 1].0 <= i {
                    section += 1;
                }
                if x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()) {
                    exact += 1;
                    continue;
                }
                let d = (x - y).abs() / x.abs().max(1.0);
                let kind = index.get(section).and_then(|(_, n)| kinds.iter().position(|k| n.ends_with(k))).unwrap_or(0);
                if !(d <= worst_of[kind].0) {
                    worst_of[kind] = (d, i);
                }
            }
            println!("{} values, {exact} bit-identical", a.len());
            let name_of = |i: usize| {
                index
                    .iter()
                    .take_while(|(o, _)| *o <= i)
                    .last()
                    .map(|(o, n)| format!("{n}, value {}", i - o))
                    .unwrap_or_default()
            };
            for (k, (d, i)) in kinds.iter().zip(worst_of) {
                println!("  {k}: largest relative difference {d:.3e} ({}: {} against {})", name_of(i), a[i], b[i]);
            }
            // The motions (control points and poses) are what must agree; the data (derivatives
            // of the spline, of orders up to 3) may amplify rounding by the spacing's powers.
            let worst = worst_of[1].0.max(worst_of[2].0);
            if !(worst <= 1e-12) {
                return std::process::ExitCode::FAILURE;
            }
        }
        _ => {
            let n: usize = arg(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
            let runs: usize = arg(3).and_then(|s| s.parse().ok()).unwrap_or(11);
            // `PAPER=1`: the benchmark's timed data instead (Algorithm 1's U^[3], paper mode).
            let p = if std::env::var_os("PAPER").is_some() {
                smooth_motion_project(n, 0.5, 50.0)
            } else {
                poses_alone(n, 0.5)
            };
            let mut times = Vec::with_capacity(runs);
            let mut ok = true;
            for _ in 0..runs.max(1) {
                let t = Instant::now();
                let m = Motion::new(&p);
                // Freed after the clock stops, as in the harness.
                times.push(t.elapsed().as_secs_f64() * 1e3);
                match m {
                    Ok(m) => ok &= m.all_admissible(),
                    Err(e) => {
                        eprintln!("{e}");
                        return std::process::ExitCode::FAILURE;
                    }
                }
            }
            times.sort_by(f64::total_cmp);
            println!(
                "{} keyframes: Motion::new median {:.2} ms, fastest {:.2} ms ({} runs), all admissible: {ok}",
                n + 1,
                times[times.len() / 2],
                times[0],
                times.len()
            );
        }
    }
    std::process::ExitCode::SUCCESS
}
