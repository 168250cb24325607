//! The benchmark comparison: g3motion against scipy's `RotationSpline` and `Slerp` and against the
//! `splines` crate, on identical keyframes, measured in one run; accuracy against the exact motion;
//! the machine's limits beside the figures.
//!
//! `cargo run --release -p g3motion-studies --bin compare -- docs/` writes `docs/benchmarks.md` and
//! `docs/benchmarks-{build,eval,error}.png`. Options: `--quick` (two small sizes, 10^5
//! evaluations, for a smoke test), `--venv DIR` (the Python environment, default
//! `$CARGO_TARGET_DIR/bench-venv` or `target/bench-venv`), `--no-valgrind`, `--keep` (keep the
//! temporary data directory).
//!
//! The data: [`smooth_motion_project`] (the smooth analytic motion of `examples.rs`) at spacing
//! `h = 0.5`, exact `Q, U, U^[2]` and centre data, `U^[3]` by Algorithm 1 (bisector rule, gamma
//! 50), keyframe `i` at time `0.5 i`. They are written to `.npy` files in a temporary directory
//! (columns `t, x, y, z, w, dx, dy, dz, dw, wx, wy, wz`: time, unit quaternion scalar last, its
//! time derivative, angular velocity) with the evaluation times; the Python script
//! `tests/bench-compare/scipy_bench.py` reads them in a virtual environment made here. g3motion
//! is also built from the same keyframes in other [`Variant`]s, among them from the poses and
//! times alone with the default settings (the spline estimator), timed beside RotationSpline's
//! build in every round.

use anyhow::{Context, Result, anyhow, bail};
use g3motion_solver::examples::{smooth_motion_project, smooth_motion_raw};
use g3motion_solver::motion::MotionSegment;
use g3motion_solver::pose_kernel::PoseKernel;
use g3motion_solver::prepare::{Prepared, U3Mode};
use g3motion_solver::quat::{angular_velocity, from_dquat};
use g3motion_solver::spline::{SphericalSegment, SphericalSpline, locate};
use g3motion_solver::{Keyframe, Motion, Pose, Precision, Project, SegmentData, solve_segment};
use g3motion_studies::compare::alternatives::{Keys, Mode, SplinesQuat, scalar_first};
use g3motion_studies::compare::counts::{self, Counts};
use g3motion_studies::compare::machine::{self, Identity, Limits, names};
use g3motion_studies::compare::timing::{Routine, Timing, Uniform, interleaved, routine, routine_batched, time};
use g3motion_studies::compare::{npy, python};
use g3motion_studies::plot::{Series, loglog};
use g3motion_studies::rotation_angle;
use glam::{DVec3, DVec4};
use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Keyframe spacing (seconds) of the timed data.
const H: f64 = 0.5;
/// Algorithm 1's gamma.
const GAMMA: f64 = 50.0;
/// Keyframe counts timed.
const SIZES: [usize; 4] = [10, 1_000, 10_000, 100_000];
/// Evaluations per timed batch.
const EVALS: usize = 1_000_000;
/// Accuracy samples per segment at the timed sizes.
const ACC_PER_SEGMENT: usize = 16;
/// The fixed interval `[0, FIXED_T]` of the error-against-N study.
const FIXED_T: f64 = 20.0;
/// Segment counts of that study.
const FIXED_N: [usize; 7] = [5, 10, 20, 40, 80, 160, 320];
/// Accuracy samples per segment there.
const FIXED_PER_SEGMENT: usize = 32;
/// Seed of the random evaluation parameters.
const SEED: u64 = 0x6733_6d6f_7469_6f6e;
/// The targets at 10,000 keyframes: solve against `RotationSpline`'s build, and evaluation.
const TARGET_SIZE: usize = 10_000;
const TARGET_SOLVE: f64 = 30.0;
/// `Motion::new` from poses alone (the default pipeline) no slower than `RotationSpline`'s build.
const TARGET_POSES: f64 = 1.0;
const TARGET_EVAL: f64 = 70.0;
/// Each size is measured in [`ROUNDS`] rounds, scipy then Rust, so that a drift of the machine's
/// speed affects both sides of a ratio alike. Samples per round: Rust builds ([`REP`]; [`REP_BIG`]
/// at 100,000 keyframes) and `poses` batches ([`REP_POSES`]), Rust evaluations by time and of
/// `splines` ([`REP_SLOW`]; [`REP_SLOW_BIG`]), Python builds ([`PY_BUILD`]; [`PY_BUILD_BIG`]) and
/// evaluations ([`PY_EVAL`]; [`PY_EVAL_BIG`]). Once per size: the breakdown ([`REP_PARTS`]; [`REP_BIG`]) and the other g3motion
/// modes, interleaved ([`REP_PARTS`]; [`REP_BIG`]).
const ROUNDS: usize = 3;
const REP: usize = 5;
const REP_BIG: usize = 3;
const REP_POSES: usize = 7;
const REP_SLOW: usize = 3;
const REP_SLOW_BIG: usize = 2;
const REP_PARTS: usize = 7;
const PY_BUILD: usize = 5;
const PY_BUILD_BIG: usize = 3;
const PY_EVAL: usize = 3;
const PY_EVAL_BIG: usize = 2;
/// Segments and poses of the counting runs under valgrind.
const COUNT_SEGMENTS: usize = 2_000;
const COUNT_POSES: usize = 50_000;

/// Floating-point operations of one pose on a solved segment as `Motion::poses` evaluates it on
/// a CPU with AVX2 and FMA (`Motion::poses_fma`, `pose_kernel.rs`), counted from the code:
/// `locate_half` (`2 s`, `s - i`, `t - side`: 3), `x^2`, `x^4` (2), the quartic `q` by Estrin's
/// scheme (4 FMAs on 4 lanes: 32), the degree-7 `w` likewise (7 FMAs on 3 useful lanes: 42),
/// `|q|^2` (7), `sqrt(r) / r` (1), `q sqrt(r) / r` (4), `w / r` (3).
const EVAL_ADD_MUL: f64 = 94.0;
/// Packed 4-wide instructions among them, as compiled (LLVM computes `x^2`, `x^4` in scalar
/// registers and broadcasts them): 11 FMAs, the multiplies of `|q|^2`, of `q` and of `w`.
const EVAL_PACKED: f64 = 14.0;
/// Scalar adds and multiplies among them (`locate_half`, `x^2`, `x^4`, the horizontal sum of
/// `|q|^2`: 1 packed 2-wide add and 1 scalar, counted as 2 here, `sqrt(r) / r`).
const EVAL_SCALAR: f64 = 8.0;
const EVAL_DIV: f64 = 1.0;
const EVAL_SQRT: f64 = 1.0;
/// Coefficient bytes one pose reads: half of each two-sided power form (5 + 8 lanes of 4 `f64`).
const EVAL_COEFF_BYTES: f64 = ((5 + 8) * 32) as f64;
/// The symbol whose instructions are counted: the batch evaluation with the kernel inlined.
const EVAL_SYMBOL: &str = "g3motion_solver::motion::Motion::poses_fma";

struct Config {
    out: PathBuf,
    quick: bool,
    venv: PathBuf,
    valgrind: bool,
    keep: bool,
}

fn parse_args() -> Result<Config> {
    let mut out = None;
    let mut quick = false;
    let mut venv = None;
    let mut valgrind = true;
    let mut keep = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => quick = true,
            "--no-valgrind" => valgrind = false,
            "--keep" => keep = true,
            "--venv" => venv = Some(PathBuf::from(args.next().ok_or_else(|| anyhow!("--venv needs a directory"))?)),
            "-h" | "--help" => {
                println!("usage: compare [OUT_DIR] [--quick] [--venv DIR] [--no-valgrind] [--keep]");
                std::process::exit(0);
            }
            s if s.starts_with('-') => bail!("unknown option {s}"),
            s => out = Some(PathBuf::from(s)),
        }
    }
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| workspace.join("target"));
    Ok(Config {
        out: out.unwrap_or_else(|| workspace.join("docs")),
        quick,
        venv: venv.unwrap_or_else(|| target.join("bench-venv")),
        valgrind,
        keep,
    })
}

// ---------------------------------------------------------------------------------------------
// Data.

/// The keyframes of one size in the forms each tool takes.
struct Data {
    project: Project,
    times: Vec<f64>,
    q: Vec<[f64; 4]>,
    dq: Vec<[f64; 4]>,
}

impl Data {
    fn new(project: Project) -> Self {
        let times = project.keyframes.iter().map(|k| k.time.unwrap_or(0.0)).collect();
        let q = project.keyframes.iter().map(|k| k.q).collect();
        let dq = project.keyframes.iter().map(|k| k.u.unwrap_or([0.0; 4])).collect();
        Data { project, times, q, dq }
    }

    fn span(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// The `.npy` array of the module documentation.
    fn write(&self, path: &Path) -> Result<()> {
        let mut v = Vec::with_capacity(12 * self.times.len());
        for ((t, q), d) in self.times.iter().zip(&self.q).zip(&self.dq) {
            let w = angular_velocity(DVec4::from_array(*q), DVec4::from_array(*d));
            v.extend_from_slice(&[*t, q[1], q[2], q[3], q[0], d[1], d[2], d[3], d[0], w.x, w.y, w.z]);
        }
        npy::write_f64(path, &[self.times.len(), 12], &v)
    }

    fn keys(&self) -> Keys {
        Keys::new(&self.times, &self.q, &self.dq)
    }
}

/// Where g3motion's derivative data come from. In the first three variants `Q, U, U^[2]` and the
/// centre data are exact and only `U^[3]` differs; the fourth has the poses and times alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
enum Variant {
    /// The benchmark's data: Algorithm 1 at every knot, bisector rule, gamma [`GAMMA`]
    /// (`smooth_motion_project`).
    Alg1,
    /// `U3Mode::Repair` (the default `U^[3]` mode): `U^[3]` estimated (by the paper's local
    /// polynomials through the given `U`, which the default estimator uses where `U` is given),
    /// Algorithm 1 (nearest rule)
    /// only at the knots of segments that are not admissible.
    Repair,
    /// `U^[3]` exact too, Algorithm 1 off.
    Exact,
    /// The same keyframes with only `q`, `c` and the time (no derivative data) and every setting
    /// at `Project::default()`: the solver's default pipeline from poses alone, the spline
    /// estimator (`spline_estimator.rs`). What scipy gets, plus the centres.
    Poses,
}

const VARIANTS: [Variant; 4] = [Variant::Alg1, Variant::Repair, Variant::Exact, Variant::Poses];

impl Variant {
    fn project(self, n: usize, h: f64) -> Project {
        let mut p = smooth_motion_project(n, h, GAMMA);
        match self {
            Variant::Alg1 => {}
            Variant::Repair => p.u3_rule = U3Mode::Repair,
            Variant::Exact => {
                p.algorithm1 = false;
                for k in &mut p.keyframes {
                    let s = k.time.unwrap_or(0.0);
                    k.u3 = Some(smooth_motion_raw(s).0[3].to_array());
                }
            }
            Variant::Poses => {
                let keyframes =
                    p.keyframes.iter().map(|k| Keyframe { time: k.time, ..Keyframe::pose(k.q, k.c) }).collect();
                return Project { keyframes, ..Project::default() };
            }
        }
        p
    }
}

fn truth(t: f64) -> (DVec4, DVec3) {
    let (q, c) = smooth_motion_raw(t);
    (q[0], c[0])
}

/// `m` equally spaced numbers in `[0, 1]` and `m` random ones in `[0, 1)`.
fn unit_samples(m: usize) -> (Vec<f64>, Vec<f64>) {
    let uniform = (0..m).map(|k| k as f64 / (m - 1) as f64).collect();
    let mut rng = Uniform::new(SEED);
    let random = (0..m).map(|_| rng.next_f64()).collect();
    (uniform, random)
}

fn dense_times(t0: f64, t1: f64, segments: usize, per_segment: usize) -> Vec<f64> {
    let m = segments * per_segment;
    (0..=m).map(|j| t0 + (t1 - t0) * j as f64 / m as f64).collect()
}

// ---------------------------------------------------------------------------------------------
// scipy's results.

#[derive(Debug, Deserialize, Serialize)]
struct ScipyOut {
    python: String,
    numpy: String,
    scipy: String,
    env: serde_json::Value,
    cases: Vec<ScipyCase>,
}

#[derive(Debug, Deserialize, Serialize)]
struct ScipyCase {
    name: String,
    keyframes: usize,
    from_quat: Option<Timing>,
    rotation_spline: Option<ScipyInterp>,
    slerp: Option<ScipyInterp>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
struct ScipyInterp {
    build: Timing,
    eval_uniform: Timing,
    eval_random: Timing,
}

/// One entry of the Python manifest.
#[derive(Clone, Serialize)]
struct Case {
    name: String,
    keyframes: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    eval: Option<serde_json::Value>,
    build_repeats: usize,
    eval_repeats: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    accuracy_times: Option<String>,
    accuracy_out: serde_json::Value,
}

impl Case {
    fn new(dir: &Path, name: &str, data: &Data, acc_times: &[f64]) -> Result<Self> {
        data.write(&dir.join(format!("{name}.npy")))?;
        npy::write_f64(&dir.join(format!("{name}-acc.npy")), &[acc_times.len()], acc_times)?;
        Ok(Case {
            name: name.into(),
            keyframes: format!("{name}.npy"),
            eval: None,
            build_repeats: 0,
            eval_repeats: 0,
            accuracy_times: Some(format!("{name}-acc.npy")),
            accuracy_out: serde_json::json!({
                "rotation_spline": format!("{name}-acc-rs.npy"),
                "slerp": format!("{name}-acc-slerp.npy"),
            }),
        })
    }

    /// scipy's quaternions (scalar first) at the accuracy times: `(RotationSpline, Slerp)`.
    fn results(&self, dir: &Path) -> Result<(Vec<DVec4>, Vec<DVec4>)> {
        let read = |key: &str| -> Result<Vec<DVec4>> {
            let f = self.accuracy_out[key].as_str().ok_or_else(|| anyhow!("manifest"))?;
            let (shape, v) = npy::read_f64(&dir.join(f))?;
            if shape.len() != 2 || shape[1] != 4 {
                bail!("{f}: shape {shape:?}");
            }
            Ok(v.chunks_exact(4).map(|c| DVec4::new(c[0], c[1], c[2], c[3])).collect())
        };
        Ok((read("rotation_spline")?, read("slerp")?))
    }
}

fn run_python(py: &Path, dir: &Path, name: &str, cases: &[Case]) -> Result<ScipyOut> {
    let manifest = dir.join(format!("{name}-manifest.json"));
    std::fs::write(&manifest, serde_json::to_vec_pretty(&serde_json::json!({ "cases": cases }))?)?;
    let v = python::run(py, &manifest)?;
    serde_json::from_value(v).context("scipy_bench.py output")
}

// ---------------------------------------------------------------------------------------------
// Measurements.

#[derive(Clone, Debug, Default, Serialize)]
struct Breakdown {
    /// `Motion::new`, measured alongside its parts.
    total: Timing,
    validate: Timing,
    prepare: Timing,
    algorithm1: Timing,
    spherical: Timing,
    spherical_f64: Timing,
    spherical_dd: Timing,
    assemble: Timing,
}

#[derive(Clone, Debug, Default, Serialize)]
struct Alt {
    build: Timing,
    eval_uniform: Timing,
    eval_random: Timing,
}

/// g3motion's accuracy in one mode: the largest rotation angle and centre distance at equal time,
/// over all samples and over the samples in admissible segments only, with the counts.
#[derive(Clone, Copy, Debug, Default, Serialize)]
struct G3Acc {
    rot: f64,
    rot_adm: f64,
    centre: f64,
    centre_adm: f64,
    admissible: usize,
    dd: usize,
}

/// One round's measurements of one size.
#[derive(Debug, Serialize)]
struct Round {
    scipy: ScipyCase,
    solve: Timing,
    /// `Motion::new` of [`Variant::Poses`] (poses alone, the default pipeline).
    solve_poses: Timing,
    poses_uniform: Timing,
    poses_random: Timing,
    by_time_uniform: Timing,
    by_time_random: Timing,
    splines: Vec<Alt>,
}

#[derive(Debug, Serialize)]
struct SizeResult {
    keyframes: usize,
    segments: usize,
    rounds: Vec<Round>,
    /// The rounds combined (medians of the rounds' medians).
    solve: Timing,
    solve_poses: Timing,
    poses_uniform: Timing,
    poses_random: Timing,
    by_time_uniform: Timing,
    by_time_random: Timing,
    splines: Vec<Alt>,
    scipy: ScipyCase,
    breakdown: Breakdown,
    /// `Motion::new` in the other modes (`Repair`, `Exact`, `Poses`), timed with the breakdown.
    mode_solves: Vec<Timing>,
    acc_samples: usize,
    /// By [`VARIANTS`].
    g3: Vec<G3Acc>,
    err_rs: f64,
    err_slerp: f64,
    err_splines: Vec<f64>,
}

/// The cross-tool ratios of one size, each the median over the rounds of the round's ratio of
/// medians (other tool / g3motion).
struct Ratios {
    rs_build: f64,
    /// RotationSpline's build over `Motion::new` from poses alone.
    rs_build_poses: f64,
    slerp_build: f64,
    /// Indexed by `random as usize`.
    rs_poses: [f64; 2],
    rs_by_time: [f64; 2],
    slerp_poses: [f64; 2],
}

impl SizeResult {
    /// The median over the rounds of `num / den`, each round's medians.
    fn ratio(&self, num: impl Fn(&Round) -> f64, den: impl Fn(&Round) -> f64) -> f64 {
        let v: Vec<f64> = self.rounds.iter().map(|r| num(r) / den(r)).collect();
        median(v)
    }

    /// The rounds' ratios, as text.
    fn round_ratios(&self, num: impl Fn(&Round) -> f64, den: impl Fn(&Round) -> f64) -> String {
        self.rounds.iter().map(|r| fmt_ratio(num(r) / den(r))).collect::<Vec<_>>().join(", ")
    }

    fn ratios(&self) -> Ratios {
        let rs = |r: &Round| r.scipy.rotation_spline.clone();
        let sl = |r: &Round| r.scipy.slerp.clone();
        let ev = |i: Option<ScipyInterp>, random: bool| eval_of(i.as_ref(), random);
        let pick = |t: [&Timing; 2], random: bool| t[usize::from(random)].median;
        let both = |f: &dyn Fn(bool) -> f64| [f(false), f(true)];
        Ratios {
            rs_build: self.ratio(|r| rs(r).map_or(f64::NAN, |x| x.build.median), |r| r.solve.median),
            rs_build_poses: self.ratio(|r| rs(r).map_or(f64::NAN, |x| x.build.median), |r| r.solve_poses.median),
            slerp_build: self.ratio(|r| sl(r).map_or(f64::NAN, |x| x.build.median), |r| r.solve.median),
            rs_poses: both(&|b| self.ratio(|r| ev(rs(r), b), |r| pick([&r.poses_uniform, &r.poses_random], b))),
            rs_by_time: both(&|b| self.ratio(|r| ev(rs(r), b), |r| pick([&r.by_time_uniform, &r.by_time_random], b))),
            slerp_poses: both(&|b| self.ratio(|r| ev(sl(r), b), |r| pick([&r.poses_uniform, &r.poses_random], b))),
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// Timings of several rounds as one: the median of their medians, the extremes of their samples.
fn combine(v: &[Timing]) -> Timing {
    Timing {
        median: median(v.iter().map(|t| t.median).collect()),
        min: v.iter().map(|t| t.min).fold(f64::INFINITY, f64::min),
        max: v.iter().map(|t| t.max).fold(0.0, f64::max),
        repeats: v.iter().map(|t| t.repeats).sum(),
        inner: v.first().map_or(0, |t| t.inner),
    }
}

fn combine_interp(v: &[&ScipyInterp]) -> ScipyInterp {
    let c = |f: fn(&ScipyInterp) -> Timing| combine(&v.iter().map(|x| f(x)).collect::<Vec<_>>());
    ScipyInterp { build: c(|x| x.build), eval_uniform: c(|x| x.eval_uniform), eval_random: c(|x| x.eval_random) }
}

fn combine_rounds(rounds: &[Round]) -> (ScipyCase, Vec<Alt>) {
    let first = &rounds[0].scipy;
    let interp = |f: fn(&ScipyCase) -> Option<&ScipyInterp>| {
        let v: Vec<&ScipyInterp> = rounds.iter().filter_map(|r| f(&r.scipy)).collect();
        (!v.is_empty()).then(|| combine_interp(&v))
    };
    let from_quat: Vec<Timing> = rounds.iter().filter_map(|r| r.scipy.from_quat).collect();
    let scipy = ScipyCase {
        name: first.name.clone(),
        keyframes: first.keyframes,
        from_quat: (!from_quat.is_empty()).then(|| combine(&from_quat)),
        rotation_spline: interp(|c| c.rotation_spline.as_ref()),
        slerp: interp(|c| c.slerp.as_ref()),
    };
    let alts = (0..rounds[0].splines.len())
        .map(|i| {
            let c = |f: fn(&Alt) -> Timing| combine(&rounds.iter().map(|r| f(&r.splines[i])).collect::<Vec<_>>());
            Alt { build: c(|a| a.build), eval_uniform: c(|a| a.eval_uniform), eval_random: c(|a| a.eval_random) }
        })
        .collect();
    (scipy, alts)
}

#[derive(Debug, Serialize)]
struct FixedRow {
    segments: usize,
    h: f64,
    g3: Vec<G3Acc>,
    rs: f64,
    slerp: f64,
    splines: Vec<f64>,
    /// Over `[t_1, t_{N-1}]` (the end segments left out): RotationSpline, Catmull-Rom.
    rs_interior: f64,
    cr_interior: f64,
}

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

fn dd_count(m: &Motion) -> usize {
    m.spherical
        .segments
        .iter()
        .filter(|s| s.analysis.as_ref().is_ok_and(|a| a.precision == Precision::DoubleDouble))
        .count()
}

fn admissible(m: &Motion) -> usize {
    m.segments().iter().filter(|s| s.failure.is_none()).count()
}

fn measure_size(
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
    let n_rounds = if quick { 1 } else { ROUNDS };
    let mut rounds = Vec::new();
    for round in 1..=n_rounds {
        eprintln!("[{k} keyframes] round {round} of {n_rounds}: scipy");
        let sc = run_python(py, dir, &name, std::slice::from_ref(&case))?;
        // scipy's results at the accuracy times are written once.
        case.accuracy_times = None;
        let scipy = sc.cases.into_iter().next().ok_or_else(|| anyhow!("no scipy result"))?;
        eprintln!("[{k} keyframes] round {round} of {n_rounds}: g3motion, splines");
        rounds.push(Round {
            scipy,
            solve: time(r, || Motion::new(black_box(p))),
            solve_poses: time(r, || Motion::new(black_box(&pp))),
            poses_uniform: time(er, || m.poses(black_box(&s_uni), &mut out)),
            poses_random: time(er, || m.poses(black_box(&s_rnd), &mut out)),
            by_time_uniform: time(tr, || by_time(black_box(&t_uni), &mut out)),
            by_time_random: time(tr, || by_time(black_box(&t_rnd), &mut out)),
            splines: built
                .iter()
                .map(|(mode, s)| Alt {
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
fn measure_fixed(dir: &Path, py: &Path, ns: &[usize]) -> Result<(Vec<FixedRow>, [String; 3])> {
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
    let out = run_python(py, dir, "fixed", &cases)?;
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

// ---------------------------------------------------------------------------------------------
// Counting under valgrind: `compare count WHAT N`.

fn count_mode(what: &str, n: usize) -> Result<()> {
    match what {
        "solve-base" | "solve" => {
            let p = smooth_motion_project(n, H, GAMMA);
            if what == "solve" {
                black_box(Motion::new(black_box(&p))?);
            }
            black_box(&p);
        }
        "eval-base" | "eval" | "eval-time" => {
            let p = smooth_motion_project(1_000, H, GAMMA);
            let m = Motion::new(&p)?;
            let mut rng = Uniform::new(SEED);
            let params: Vec<f64> = (0..n).map(|_| 1_000.0 * rng.next_f64()).collect();
            let mut out = vec![Pose::default(); n];
            match what {
                "eval" => m.poses(black_box(&params), &mut out),
                "eval-time" => {
                    for (s, o) in params.iter().zip(out.iter_mut()) {
                        *o = m.pose_at_time(*s * H);
                    }
                }
                _ => {}
            }
            black_box(&out);
        }
        _ => bail!("unknown count mode {what}"),
    }
    Ok(())
}

#[derive(Clone, Copy, Debug, Default, Serialize)]
struct OpCounts {
    per_segment: Counts,
    per_pose: Counts,
    per_pose_by_time: Counts,
}

fn valgrind_counts() -> Result<OpCounts> {
    let exe = std::env::current_exe()?;
    let run = |what: &str, n: usize| counts::lackey(&exe, &["count", what, &n.to_string()]);
    eprintln!("[valgrind] counting the solve ({COUNT_SEGMENTS} segments) and {COUNT_POSES} poses");
    let sb = run("solve-base", COUNT_SEGMENTS)?;
    let s = run("solve", COUNT_SEGMENTS)?;
    let eb = run("eval-base", COUNT_POSES)?;
    let e = run("eval", COUNT_POSES)?;
    let et = run("eval-time", COUNT_POSES)?;
    Ok(OpCounts {
        per_segment: s.per_item(&sb, COUNT_SEGMENTS as f64),
        per_pose: e.per_item(&eb, COUNT_POSES as f64),
        per_pose_by_time: et.per_item(&eb, COUNT_POSES as f64),
    })
}

// ---------------------------------------------------------------------------------------------
// The report.

fn today() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    // Days to a civil date (Howard Hinnant's algorithm).
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

fn command_output(cmd: &str, args: &[&str]) -> String {
    std::process::Command::new(cmd)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

/// A duration in s, ms, µs or ns with three significant digits.
fn dur(s: f64) -> String {
    let (v, u) = if s >= 1.0 {
        (s, "s")
    } else if s >= 1e-3 {
        (s * 1e3, "ms")
    } else if s >= 1e-6 {
        (s * 1e6, "µs")
    } else {
        (s * 1e9, "ns")
    };
    format!("{} {u}", sig3(v))
}

fn sig3(v: f64) -> String {
    if v >= 100.0 {
        format!("{v:.0}")
    } else if v >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

fn ratio(a: f64, b: f64) -> String {
    if b > 0.0 && a > 0.0 { fmt_ratio(a / b) } else { "–".into() }
}

fn fmt_ratio(r: f64) -> String {
    if r.is_finite() && r > 0.0 { format!("{}×", sig3(r)) } else { "–".into() }
}

/// A non-negative count, rounded, with thousands separators.
fn int(x: f64) -> String {
    kf(x.max(0.0).round() as usize)
}

/// How fast g3motion is against another tool, from the ratio other / g3motion.
fn speed(r: f64, other: &str) -> String {
    if r >= 1.05 {
        format!("{} faster than {other}", fmt_ratio(r))
    } else if r <= 1.0 / 1.05 {
        format!("{} slower than {other}", fmt_ratio(1.0 / r))
    } else {
        format!("about as fast as {other} (ratio {})", fmt_ratio(r))
    }
}

/// A size in KiB or MiB.
fn kib(b: usize) -> String {
    if b >= 1 << 20 && b.is_multiple_of(1 << 20) { format!("{} MiB", b >> 20) } else { format!("{} KiB", b >> 10) }
}

fn sci(v: f64) -> String {
    format!("{v:.2e}")
}

fn orders(v: &[f64]) -> Vec<String> {
    let mut out = vec![String::new()];
    for w in v.windows(2) {
        out.push(if w[0] > 0.0 && w[1] > 0.0 { format!("{:.1}", (w[0] / w[1]).log2()) } else { "–".into() });
    }
    out
}

fn kf(k: usize) -> String {
    let s = k.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

struct Run<'a> {
    id: &'a Identity,
    lim: &'a Limits,
    sizes: &'a [SizeResult],
    fixed: &'a [FixedRow],
    counts: Option<OpCounts>,
    /// The floating-point instructions of the compiled batch evaluation ([`EVAL_SYMBOL`]).
    mix: Option<Vec<(String, usize)>>,
    versions: (&'a str, &'a str, &'a str),
    evals: usize,
    rounds: usize,
    wall: f64,
    quick: bool,
}

fn segment_bytes() -> (usize, usize, usize, usize) {
    use std::mem::size_of;
    // Per keyframe of `Prepared`: times, param, q, u, u2, u3, c, f, f2, f3, flipped, input_norm,
    // sources (twice), u2_input, u3_input, u3_given.
    let prepared = 2 * 8 + 4 * 32 + 4 * 24 + 1 + 8 + 2 * 6 + 2 * 32 + 1;
    (size_of::<Keyframe>(), prepared, size_of::<SphericalSegment>(), size_of::<MotionSegment>())
}

fn line(md: &mut String, s: &str) {
    md.push_str(s);
    md.push('\n');
}

fn rs_of(s: &SizeResult) -> Option<&ScipyInterp> {
    s.scipy.rotation_spline.as_ref()
}

fn slerp_of(s: &SizeResult) -> Option<&ScipyInterp> {
    s.scipy.slerp.as_ref()
}

fn rs_build(s: &SizeResult) -> f64 {
    rs_of(s).map_or(0.0, |x| x.build.median)
}

fn eval_of(i: Option<&ScipyInterp>, random: bool) -> f64 {
    i.map_or(0.0, |x| if random { x.eval_random.median } else { x.eval_uniform.median })
}

fn verdict(r: f64, target: f64) -> &'static str {
    if r >= target { "**met**" } else { "**missed**" }
}

fn verdict_plain(r: f64, target: f64) -> &'static str {
    if r >= target { "met" } else { "missed" }
}

fn report(run: &Run) -> String {
    let mut md = String::new();
    let Run { id, lim, .. } = *run;
    line(&mut md, "# Benchmarks: g3motion against scipy and the `splines` crate\n");
    let _ = writeln!(
        md,
        "Generated by `cargo run --release -p g3motion-studies --bin compare -- docs/` on {} (the whole run \
         took {:.0} s{}). Every figure below comes from that run; nothing is edited by hand.\n",
        today(),
        run.wall,
        if run.quick { ", **quick mode: reduced sizes and repeats**" } else { "" }
    );
    let _ = writeln!(
        md,
        "**Code**: commit `{}`. **Machine**: {}, {} logical cores{}, {} reported, {}; SIMD: {}; caches {}. \
         rustc: {}. \
         Python {}, numpy {}, \
         scipy {} in a virtual environment the harness makes (`tests/bench-compare/requirements.txt`). \
         Everything runs on one thread (`OPENBLAS_NUM_THREADS=1` for Python). The machine is shared with \
         other builds: every figure is the **median** of repeated samples, and comparisons are **ratios** of \
         medians taken in the same run, minutes apart at most.\n",
        command_output("git", &["-C", env!("CARGO_MANIFEST_DIR"), "describe", "--always", "--dirty"]),
        id.cpu_model,
        id.cores,
        if id.hypervisor { " (a virtual machine)" } else { "" },
        id.mhz.map_or("no clock".to_string(), |m| format!("{m:.0} MHz")),
        lim.clock_ghz.map_or("clock not measured".to_string(), |g| format!("{g:.2} GHz measured")),
        id.simd.join(", "),
        id.caches.iter().map(|(n, b)| format!("{n} {}", kib(*b))).collect::<Vec<_>>().join(", "),
        command_output("rustc", &["--version"]),
        run.versions.0,
        run.versions.1,
        run.versions.2,
    );
    summary(&mut md, run);
    method(&mut md, run);
    build(&mut md, run);
    evaluation(&mut md, run);
    accuracy(&mut md, run);
    physical(&mut md, run);
    targets(&mut md, run);
    line(&mut md, "## Reproducing\n");
    line(
        &mut md,
        "`cargo run --release -p g3motion-studies --bin compare -- docs/` (needs `python3` with `venv`, the \
         package registry for the first run, and optionally `valgrind` and `objdump`). It makes the Python \
         environment in `$CARGO_TARGET_DIR/bench-venv` (or `target/bench-venv`; `--venv DIR` to choose), \
         writes the data to a temporary directory (`--keep` keeps it, with the raw results as \
         `results.json`), and rewrites this file and `docs/benchmarks-{build,eval,error}.png`. \
         `--quick` runs two small sizes for a smoke test; `--no-valgrind` skips the counts.",
    );
    md
}

fn summary(md: &mut String, run: &Run) {
    let Some(s) = run.sizes.iter().find(|s| s.keyframes == TARGET_SIZE) else { return };
    let rsb = rs_build(s);
    let rse = eval_of(rs_of(s), false);
    let q = s.ratios();
    let e = |i: usize| s.g3[i];
    line(md, &format!("## Summary at {} keyframes\n", kf(TARGET_SIZE)));
    line(md, "| | g3motion | scipy RotationSpline | RotationSpline / g3motion | target |");
    line(md, "|---|---:|---:|---:|---|");
    let _ = writeln!(
        md,
        "| build (g3motion: full solve) | {} | {} | {} | ≥ {TARGET_SOLVE:.0}×: {} |",
        dur(s.solve.median),
        dur(rsb),
        fmt_ratio(q.rs_build),
        verdict(q.rs_build, TARGET_SOLVE)
    );
    let _ = writeln!(
        md,
        "| build from poses alone (g3motion: `Motion::new`, default pipeline, the spline estimator) | {} | {} | {} | ≥ {TARGET_POSES:.0}× (no slower): {} |",
        dur(s.solve_poses.median),
        dur(rsb),
        fmt_ratio(q.rs_build_poses),
        verdict(q.rs_build_poses, TARGET_POSES)
    );
    let _ = writeln!(
        md,
        "| {} evaluations, equally spaced (g3motion: `poses` at spline parameters) | {} | {} | {} | ≥ {TARGET_EVAL:.0}×: {} |",
        kf(run.evals),
        dur(s.poses_uniform.median),
        dur(rse),
        fmt_ratio(q.rs_poses[0]),
        verdict(q.rs_poses[0], TARGET_EVAL)
    );
    let _ = writeln!(
        md,
        "| {} evaluations at the same times (g3motion: `poses_at_times`) | {} | {} | {} | ≥ {TARGET_EVAL:.0}×: {} |",
        kf(run.evals),
        dur(s.by_time_uniform.median),
        dur(rse),
        fmt_ratio(q.rs_by_time[0]),
        verdict(q.rs_by_time[0], TARGET_EVAL)
    );
    let _ = writeln!(
        md,
        "| largest rotation error, h = {H} | {} (poses alone, default pipeline); {} (timed data); {} (repair mode); {} (exact U^[3], admissible segments; {} over all) | {} | | |",
        sci(e(3).rot),
        sci(e(0).rot),
        sci(e(1).rot),
        sci(e(2).rot_adm),
        sci(e(2).rot),
        sci(s.err_rs),
    );
    let _ = writeln!(
        md,
        "\nA ratio is the median of the {} rounds' ratios (see *Timing* below), so it need not equal the quotient \
         of the two medians shown.",
        run.rounds
    );
    let met = [q.rs_build >= TARGET_SOLVE, q.rs_poses[0] >= TARGET_EVAL];
    let targets = match met {
        [true, true] => "both issue targets are met",
        [false, false] => "neither issue target is met",
        [true, false] => "the solve target is met, the evaluation target is not",
        [false, true] => "the evaluation target is met, the solve target is not",
    };
    let exact_orders: Vec<String> =
        orders(&run.fixed.iter().map(|r| r.g3[2].rot_adm).collect::<Vec<_>>()).into_iter().skip(1).collect();
    let _ = writeln!(
        md,
        "\nIn short: g3motion's batch evaluation is {} (equally spaced) and {} (random) faster than \
         RotationSpline's; evaluated by time it is {}; its full solve is {}: {targets} (the [targets](#the-targets) section gives the breakdown and the reasons). Its accuracy \
         depends on where `U^[3]` comes from: with exact third-order data its error on admissible segments is \
         {} against RotationSpline's {} (observed orders on the fixed interval below: {}); with `U^[3]` from \
         Algorithm 1's bisector rule — the data timed here — it is {}, against Slerp's {}.\n",
        fmt_ratio(q.rs_poses[0]),
        fmt_ratio(q.rs_poses[1]),
        speed(q.rs_by_time[0], "RotationSpline"),
        speed(q.rs_build, "RotationSpline's build"),
        sci(e(2).rot_adm),
        sci(s.err_rs),
        exact_orders.join(", "),
        sci(e(0).rot),
        sci(s.err_slerp),
    );
    let poses_orders: Vec<String> =
        orders(&run.fixed.iter().map(|r| r.g3[3].rot).collect::<Vec<_>>()).into_iter().skip(1).collect();
    let _ = writeln!(
        md,
        "From the poses and times alone — the same data RotationSpline gets — the default pipeline (the \
         spline estimator) is {} from the motion against RotationSpline's {} at h = {H}, with {} of {} \
         segments admissible (observed orders on the fixed interval below: {}); its `Motion::new` is {}: \
         the issue's cost target (no slower) is {}.\n",
        sci(e(3).rot),
        sci(s.err_rs),
        kf(e(3).admissible),
        kf(s.segments),
        poses_orders.join(", "),
        speed(q.rs_build_poses, "RotationSpline's build"),
        verdict_plain(q.rs_build_poses, TARGET_POSES),
    );
    let bound = eval_bounds(run.lim).iter().map(|b| b.2).fold(0.0, f64::max);
    if let Some(small) = run.sizes.iter().find(|s| s.keyframes == 1_000) {
        let tp = small.poses_uniform.median / run.evals as f64 * 1e9;
        let _ = write!(
            md,
            "Against this machine's limits: the batch evaluation reaches {:.0}% of the limit of its instruction \
             set ({bound:.1} ns per pose, the largest lower bound in [the physical limit](#the-physical-limit), \
             against {tp:.1} ns measured at 1,000 keyframes)",
            100.0 * bound / tp
        );
        match (run.counts, run.lim.clock_ghz) {
            (Some(c), Some(gh)) => {
                let ts = s.solve.median / s.segments as f64 * 1e9;
                let _ = writeln!(
                    md,
                    "; the solve executes {} instructions per segment, at {:.2} per cycle.\n",
                    int(c.per_segment.instructions),
                    c.per_segment.instructions / (ts * gh)
                );
            }
            _ => md.push_str(".\n\n"),
        }
    }
}

fn method(md: &mut String, run: &Run) {
    line(md, "## What is measured\n");
    let _ = writeln!(
        md,
        "- **Data**: the smooth analytic motion `g3motion_solver::examples::smooth_motion_raw` (quaternion \
         `(2 + cos 0.3s, sin 0.5s, 0.8 cos 0.7s, 0.5 sin 0.2s)` normalised, centre on a helix), keyframe `i` \
         at time `s_i = {H} i` (spacing h = {H}), for {} keyframes: `smooth_motion_project(N, {H}, {GAMMA})`, \
         i.e. exact `Q, U, U^[2]` and centre data, `U^[3]` from Algorithm 1 (bisector rule, gamma {GAMMA}, \
         the value of the solver's own benches). The keyframes (times, unit quaternions scalar-last \
         `x y z w`, their time derivatives, angular velocities) go to `.npy` files that the Python script \
         reads. scipy and Catmull-Rom use times and orientations only; the `splines` Hermite spline also the \
         velocities; g3motion everything up to third order, except in its poses-alone variant (below), which \
         gets what scipy gets and the centres.",
        run.sizes.iter().map(|s| kf(s.keyframes)).collect::<Vec<_>>().join(", ")
    );
    let _ = writeln!(
        md,
        "- **g3motion**: *solve* = `Motion::new(&project)` — validation, normalisation, Algorithm 1, every \
         segment's spherical solve (`f64` with error bounds, again in double-double where they cannot \
         certify it), the translational part `w` (degree 7), the time maps. *Evaluation* = \
         `motion.poses(&params, &mut out)`, {ev} poses (rotation *and* translation) at spline parameters \
         `s` in `[0, N]`, equally spaced or uniformly random; and `motion.poses_at_times(&times, &mut out)` at \
         the same {ev} *times* the other tools get (it inverts the segment's time map, a degree-7 polynomial, \
         by safeguarded Newton). Three more variants are solved for comparison. Two change only `U^[3]`: \
         *repair mode* (`U3Mode::Repair`, the default `U^[3]` mode: `U^[3]` estimated — by the paper's local \
         polynomials through the given `U`, which the default estimator uses where `U` is given — and \
         Algorithm 1 only where a \
         segment is not admissible) and exact `U^[3]` (Algorithm 1 off). The third, **poses alone (default \
         estimator)**, keeps only `q`, `c` and the time of each keyframe, with every setting at \
         `Project::default()`: the solver's default pipeline for such keyframes, where all derivative data \
         are the jets of one C^3 quartic spline through the keyframes (`spline_estimator.rs`), so that every \
         segment is admissible. Its `Motion::new` is timed in every round beside the timed data's, against \
         RotationSpline's build.",
        ev = kf(run.evals)
    );
    let _ = writeln!(
        md,
        "- **scipy** (`tests/bench-compare/scipy_bench.py`): *build* = `RotationSpline(times, rotations)` \
         and `Slerp(times, rotations)` from a `Rotation` made beforehand (`Rotation.from_quat` is timed \
         apart); *evaluation* = `spline(times)` on the array of {} times, which returns a `Rotation` \
         (rotations only).",
        kf(run.evals)
    );
    line(
        md,
        "- **`splines` 5** with glam 0.30 (the newest glam it supports; `bevy_math`'s cubic curves were \
         not taken: their `f64` support comes with glam 0.33, a third glam): component-wise cubic \
         interpolation of the sign-aligned unit quaternions, renormalised after every evaluation. \
         *Catmull-Rom*: orientations only, one phantom key at each end (`splines` leaves the end segments \
         undefined otherwise), extrapolated quadratically (`q_{-1} = 3 q_0 - 3 q_1 + q_2`). *Hermite*: \
         `Interpolation::StrokeBezier` with inner \
         control points `q_i ± q'_i h / 3` from the given velocities. Build = making the keys and \
         `Spline::from_vec`; evaluation = `clamped_sample` and `normalize`, in a loop over the same times.",
    );
    let _ = writeln!(
        md,
        "- **Timing**: Rust `std::time::Instant`, Python `time.perf_counter`, the same scheme on both sides: \
         one untimed warm-up call, then samples of at least 20 ms (fast routines are called repeatedly \
         within a sample), results freed after the clock stops. Each size is measured in {rounds} round{}, \
         each running scipy and then the Rust side, so that a drift of the machine's speed reaches both \
         sides of a ratio alike. Samples per round: Rust builds (`Motion::new` of the timed data and of the \
         poses alone, the `splines` builds) {REP} ({REP_BIG} at 100,000 keyframes), \
         `poses` {REP_POSES}, `poses_at_times` and `splines` evaluations {REP_SLOW} ({REP_SLOW_BIG}); Python \
         builds {PY_BUILD} ({PY_BUILD_BIG}), evaluations {PY_EVAL} ({PY_EVAL_BIG}). A time quoted is the median of the rounds' \
         medians; **a ratio is the median of the rounds' ratios, the other tool's time over g3motion's** \
         (above 1, g3motion is faster). The solve's breakdown and the other g3motion variants are measured once \
         per size after the rounds, all parts in turn sample by sample together with `Motion::new` itself \
         ({REP_PARTS} samples each; {REP_BIG} at 100,000 keyframes).\n",
        if run.rounds == 1 { "" } else { "s" },
        rounds = run.rounds,
    );
}

fn build(md: &mut String, run: &Run) {
    let sizes = run.sizes;
    line(md, "## Build: g3motion's full solve against the others' construction\n");
    line(
        md,
        "| keyframes | g3motion `Motion::new` (timed data) | g3motion `Motion::new`, poses alone (default) | RotationSpline build | ratio to timed data | ratio to poses alone | Slerp build | ratio | splines Catmull-Rom | splines Hermite | double-double segments | admissible segments |",
    );
    line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in sizes {
        let rs = rs_build(s);
        let sl = slerp_of(s).map_or(0.0, |x| x.build.median);
        let q = s.ratios();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} of {} | {} of {} |",
            kf(s.keyframes),
            dur(s.solve.median),
            dur(s.solve_poses.median),
            dur(rs),
            fmt_ratio(q.rs_build),
            fmt_ratio(q.rs_build_poses),
            dur(sl),
            fmt_ratio(q.slerp_build),
            dur(s.splines[0].build.median),
            dur(s.splines[1].build.median),
            kf(s.g3[0].dd),
            kf(s.segments),
            kf(s.g3[0].admissible),
            kf(s.segments),
        );
    }
    if let Some(s) = sizes.last() {
        let rs = rs_of(s);
        let _ = writeln!(
            md,
            "\nAt {} keyframes: g3motion {} per segment ({} from poses alone), RotationSpline {} per keyframe, \
             Slerp {} per keyframe; `Rotation.from_quat` of the keyframes (not in the builds) {}. Spread of the \
             samples (min–max): g3motion {}–{} ({}–{} from poses alone), RotationSpline {}–{}.\n",
            kf(s.keyframes),
            dur(s.solve.median / s.segments as f64),
            dur(s.solve_poses.median / s.segments as f64),
            dur(rs_build(s) / s.keyframes as f64),
            dur(slerp_of(s).map_or(0.0, |x| x.build.median) / s.keyframes as f64),
            dur(s.scipy.from_quat.map_or(0.0, |x| x.median)),
            dur(s.solve.min),
            dur(s.solve.max),
            dur(s.solve_poses.min),
            dur(s.solve_poses.max),
            dur(rs.map_or(0.0, |x| x.build.min)),
            dur(rs.map_or(0.0, |x| x.build.max)),
        );
    }
    line(md, "![build time against keyframes](benchmarks-build.png)\n");
    line(md, "### Where g3motion's solve goes\n");
    line(
        md,
        "Each part timed on its own through the solver's public API: `Project::validate`; `Prepared::new` \
         (normalisation, sign alignment and, in this mode, Algorithm 1; it validates too); \
         `Prepared::apply_algorithm1` on a copy; `SphericalSpline::solve`, and `solve_segment` over the \
         `f64`-certified and over the double-double segments separately; `Motion::from_parts` (translation and \
         time maps) on copies made outside the clock. The parts overlap as stated, so they need not add up \
         exactly to `Motion::new`, which is timed again here, alongside its parts.\n",
    );
    line(
        md,
        "| keyframes | `Motion::new` | validate | `Prepared::new` | of which Algorithm 1 | spherical solve | `f64` segments | double-double segments (count) | translation + time maps | per segment |",
    );
    line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in sizes {
        let b = &s.breakdown;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} ({}) | {} | {} |",
            kf(s.keyframes),
            dur(b.total.median),
            dur(b.validate.median),
            dur(b.prepare.median),
            dur(b.algorithm1.median),
            dur(b.spherical.median),
            dur(b.spherical_f64.median),
            if s.g3[0].dd > 0 { dur(b.spherical_dd.median) } else { "–".into() },
            kf(s.g3[0].dd),
            dur(b.assemble.median),
            dur(b.total.median / s.segments as f64),
        );
    }
    line(
        md,
        "\nThe same keyframes with `U^[3]` from elsewhere (`Motion::new`, timed with the parts above; the modes \
         are described above):\n",
    );
    line(
        md,
        "| keyframes | Algorithm 1 (the timed data) | double-double | repair mode | double-double | admissible | exact U^[3] | double-double | admissible | poses alone (default estimator) | double-double | admissible |",
    );
    line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in sizes {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} of {} | {} | {} | {} of {} | {} | {} | {} of {} |",
            kf(s.keyframes),
            dur(s.breakdown.total.median),
            kf(s.g3[0].dd),
            dur(s.mode_solves[0].median),
            kf(s.g3[1].dd),
            kf(s.g3[1].admissible),
            kf(s.segments),
            dur(s.mode_solves[1].median),
            kf(s.g3[2].dd),
            kf(s.g3[2].admissible),
            kf(s.segments),
            dur(s.mode_solves[2].median),
            kf(s.g3[3].dd),
            kf(s.g3[3].admissible),
            kf(s.segments),
        );
    }
    line(md, "");
}

fn evaluation(md: &mut String, run: &Run) {
    line(md, &format!("## Evaluation: {} poses\n", kf(run.evals)));
    for (label, random) in [("Equally spaced", false), ("Uniformly random", true)] {
        let _ = writeln!(md, "**{label} parameters / times**\n");
        line(
            md,
            "| keyframes | g3motion `poses` (s) | g3motion `poses_at_times` | RotationSpline | ratio to `poses` | ratio to `poses_at_times` | Slerp | ratio to `poses` | splines Catmull-Rom | splines Hermite |",
        );
        line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for s in run.sizes {
            let (g, gt) = if random {
                (s.poses_random.median, s.by_time_random.median)
            } else {
                (s.poses_uniform.median, s.by_time_uniform.median)
            };
            let (rs, sl) = (eval_of(rs_of(s), random), eval_of(slerp_of(s), random));
            let (q, i) = (s.ratios(), usize::from(random));
            let alt = |a: &Alt| if random { a.eval_random.median } else { a.eval_uniform.median };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                kf(s.keyframes),
                dur(g),
                dur(gt),
                dur(rs),
                fmt_ratio(q.rs_poses[i]),
                fmt_ratio(q.rs_by_time[i]),
                dur(sl),
                fmt_ratio(q.slerp_poses[i]),
                dur(alt(&s.splines[0])),
                dur(alt(&s.splines[1])),
            );
        }
        line(md, "");
    }
    line(md, "![evaluation time against keyframes](benchmarks-eval.png)\n");
}

fn accuracy(md: &mut String, run: &Run) {
    line(md, "## Accuracy\n");
    let _ = writeln!(
        md,
        "The largest rotation angle (radians) between each interpolant and the exact motion over \
         {ACC_PER_SEGMENT} equally spaced *times* per segment (knots included), at equal keyframe counts, \
         h = {H}. g3motion is evaluated at those times through its time map (`param_at_time`, then `pose`, \
         which is `poses_at_times`). *all*: every sample; *adm.*: the samples on segments with an admissible \
         G^3 solution only (the others are drawn by the solver's cubic fallback).\n"
    );
    line(
        md,
        "| keyframes | samples | g3motion, poses alone (default estimator) | adm. segments | g3motion, Algorithm 1 (timed) | g3motion, repair mode | g3motion, exact U^[3], all | exact U^[3], adm. | RotationSpline | Slerp | splines Catmull-Rom | splines Hermite |",
    );
    line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for s in run.sizes {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} of {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            kf(s.keyframes),
            kf(s.acc_samples),
            sci(s.g3[3].rot),
            kf(s.g3[3].admissible),
            kf(s.segments),
            sci(s.g3[0].rot),
            sci(s.g3[1].rot),
            sci(s.g3[2].rot),
            sci(s.g3[2].rot_adm),
            sci(s.err_rs),
            sci(s.err_slerp),
            sci(s.err_splines[0]),
            sci(s.err_splines[1]),
        );
    }
    line(
        md,
        "\nAt fixed h the maxima may grow with the keyframe count: they are taken over a longer stretch of a \
         motion that never repeats.\n",
    );
    line(md, "g3motion also interpolates the centre; its largest centre error (distance; the helix has radius 3):\n");
    line(
        md,
        "| keyframes | poses alone (default estimator) | Algorithm 1 (timed) | repair mode | exact U^[3], all | exact U^[3], adm. |",
    );
    line(md, "|---:|---:|---:|---:|---:|---:|");
    for s in run.sizes {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            kf(s.keyframes),
            sci(s.g3[3].centre),
            sci(s.g3[0].centre),
            sci(s.g3[1].centre),
            sci(s.g3[2].centre),
            sci(s.g3[2].centre_adm)
        );
    }
    let _ = writeln!(
        md,
        "\nWith Algorithm 1's `U^[3]` the G^3 conditions hold but the third-order data are not the motion's: \
         the bisector rule places `U^[3]` inside the admissible region, not near the true value, and the \
         quartic then bends away from the sampled motion between the keyframes (and its norm dips, which \
         the centre `w / |q|^2` amplifies).\n"
    );
    let _ = writeln!(
        md,
        "### Error against the number of keyframes on a fixed interval\n\n\
         The same motion on `[0, {FIXED_T}]` with N segments (h = {FIXED_T} / N), {FIXED_PER_SEGMENT} samples \
         per segment, and the observed order `log2(e(N) / e(2N))`. The paper conjectures order 8 for the G^3 \
         interpolant of exact data.\n"
    );
    let fixed = run.fixed;
    let g =
        |i: usize, adm: bool| fixed.iter().map(|r| if adm { r.g3[i].rot_adm } else { r.g3[i].rot }).collect::<Vec<_>>();
    let gcols = [g(0, false), g(1, false), g(2, false), g(2, true), g(3, false)];
    let gords: Vec<Vec<String>> = gcols.iter().map(|c| orders(c)).collect();
    line(
        md,
        "| N | h | poses alone (default estimator) | order | adm. segments | Algorithm 1 | order | adm. segments | repair mode | order | adm. segments | exact U^[3], all | order | exact U^[3], adm. | order | adm. segments |",
    );
    line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (i, r) in fixed.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.segments,
            r.h,
            sci(gcols[4][i]),
            gords[4][i],
            r.g3[3].admissible,
            sci(gcols[0][i]),
            gords[0][i],
            r.g3[0].admissible,
            sci(gcols[1][i]),
            gords[1][i],
            r.g3[1].admissible,
            sci(gcols[2][i]),
            gords[2][i],
            sci(gcols[3][i]),
            gords[3][i],
            r.g3[2].admissible,
        );
    }
    line(
        md,
        "\nThe others on the same keyframes; *interior*: the first and the last segment left out (where \
         RotationSpline's end conditions and Catmull-Rom's extrapolated end keys act):\n",
    );
    let ocols = [
        fixed.iter().map(|r| r.rs).collect::<Vec<_>>(),
        fixed.iter().map(|r| r.rs_interior).collect(),
        fixed.iter().map(|r| r.slerp).collect(),
        fixed.iter().map(|r| r.splines[0]).collect(),
        fixed.iter().map(|r| r.cr_interior).collect(),
        fixed.iter().map(|r| r.splines[1]).collect(),
    ];
    let oords: Vec<Vec<String>> = ocols.iter().map(|c| orders(c)).collect();
    line(
        md,
        "| N | h | RotationSpline | order | interior | order | Slerp | order | splines Catmull-Rom | order | interior | order | splines Hermite | order |",
    );
    line(md, "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (i, r) in fixed.iter().enumerate() {
        let _ = write!(md, "| {} | {} |", r.segments, r.h);
        for (c, o) in ocols.iter().zip(&oords) {
            let _ = write!(md, " {} | {} |", sci(c[i]), o[i]);
        }
        md.push('\n');
    }
    line(md, "\n![error against spacing](benchmarks-error.png)\n");
}

fn physical(md: &mut String, run: &Run) {
    let lim = run.lim;
    let g = |n: &str| lim.get(n).map(|a| (a.gflops, a.ns_per_instruction));
    let widest = g(names::AVX512_FMA).or(g(names::AVX2_FMA));
    line(md, "## The physical limit\n");
    line(md, "### The machine, measured\n");
    let _ = writeln!(
        md,
        "Microbenchmarks in the harness (`crates/studies/src/compare/machine.rs`: `std::arch` intrinsics, 12 \
         independent chains unless *dependent*, the fastest of {} runs — a peak is what the hardware can do, \
         and other work on the machine only slows a run down; a multiply-add or an FMA counts 2 flops, a \
         division or a square root 1). The clock is measured with a dependent chain of integer \
         multiplications (3 cycles each).\n",
        machine::REPEATS
    );
    line(md, "| kernel | GFLOP/s | ns per instruction |\n|---|---:|---:|");
    for a in &lim.arith {
        let _ = writeln!(md, "| {} | {:.2} | {:.3} |", a.name, a.gflops, a.ns_per_instruction);
    }
    let _ = writeln!(
        md,
        "\n| memory | figure |\n|---|---:|\n| streaming read ({} MiB, a sum) | {:.1} GB/s |\n| streaming write \
         (`fill`) | {:.1} GB/s |\n| copy (`copy_from_slice`, bytes read + written) | {:.1} GB/s |\n| dependent \
         random load ({} MiB array) | {:.0} ns |\n",
        lim.stream_bytes >> 20,
        lim.read_gbs,
        lim.write_gbs,
        lim.copy_gbs,
        lim.random_bytes >> 20,
        lim.random_load_ns
    );
    line(
        md,
        "The release build targets the x86-64 baseline (no `-C target-cpu`): SSE2, no FMA, no AVX. The pose \
         evaluation and the time-map inversion detect AVX2 and FMA at run time and then run code compiled for \
         them (`pose_kernel.rs`, `timing.rs`): their ceiling is the 4-wide FMA row. The solve runs baseline \
         code (FMA only in the residuals of its frame refinement): its ceiling is the 2-wide SSE2 row; the \
         machine's is the widest FMA row.\n",
    );

    line(md, "### Evaluation, per pose\n");
    let flops = EVAL_ADD_MUL + EVAL_DIV + EVAL_SQRT;
    let pose_bytes = (8 + std::mem::size_of::<Pose>()) as f64;
    let seg_bytes = std::mem::size_of::<MotionSegment>() + std::mem::size_of::<Option<PoseKernel>>();
    let _ = writeln!(
        md,
        "`Motion::poses` on a solved segment, on a CPU with AVX2 and FMA (`Motion::poses_fma`: `motion.rs`, \
         `pose_kernel.rs`): `locate_half` (one conversion of `2 s` gives the segment and the half, `x = |t - \
         side|` in `[0, 1/2]`), the quartic `q` by Estrin's scheme with its four components in one 256-bit \
         register (`x^2`, `x^4`, 4 FMAs), the degree-7 `w` likewise (7 FMAs, 3 useful lanes), `r = |q|^2` (a \
         packed multiply and a horizontal sum), `1 / r` and `sqrt(r)` side by side, then `q sqrt(r) / r` and \
         `w / r`. In all **{EVAL_ADD_MUL:.0} adds and multiplies ({EVAL_PACKED:.0} packed 4-wide instructions \
         and {EVAL_SCALAR:.0} scalar), {EVAL_DIV:.0} division and {EVAL_SQRT:.0} square root: {flops:.0} flops \
         per pose**. Bytes: the parameter read and the `Pose` written, {pose_bytes:.0} B streamed; and \
         {EVAL_COEFF_BYTES:.0} B of coefficients (half of each two-sided form) from the segment, from cache when \
         consecutive parameters fall in one segment, from memory when they are random over a large motion (a \
         segment is {seg_bytes} B: the `MotionSegment` and its `PoseKernel`). Without AVX2 and FMA, \
         `MotionSegment::pose` evaluates the same power forms by Horner's rule in `glam`'s scalar types.\n"
    );
    if let Some(mix) = &run.mix {
        let _ = writeln!(
            md,
            "The compiled `{EVAL_SYMBOL}` of this binary (`objdump`, a static count of the arithmetic \
             instructions of the loop with the kernel inlined; the fallback segments' `MotionSegment::pose` is a \
             call): {} — {} of them packed (`pd`, 2- or 4-wide), {} scalar (`sd`).\n",
            mix.iter().map(|(m, c)| format!("{c} `{m}`")).collect::<Vec<_>>().join(", "),
            mix.iter().filter(|e| e.0.ends_with("pd")).map(|e| e.1).sum::<usize>(),
            mix.iter().filter(|e| e.0.ends_with("sd")).map(|e| e.1).sum::<usize>(),
        );
    }
    if let Some(c) = run.counts {
        let (p, t) = (c.per_pose, c.per_pose_by_time);
        let _ = writeln!(
            md,
            "valgrind (`lackey`, {} random poses on 1,000 segments, the difference of two runs): **{} \
             instructions per pose**, {} SSE IR operations (VEX models scalar SSE arithmetic as 128-bit \
             operations, and counts moves and shuffles among them), {} loads and {} stores; by time \
             (`poses_at_times`: the Newton iteration on the time map first) **{} instructions per pose**.\n",
            kf(COUNT_POSES),
            int(p.instructions),
            int(p.f64_ops + p.v128_ops + p.v256_ops),
            int(p.loads),
            int(p.stores),
            int(t.instructions)
        );
    }
    let at = |k: usize| run.sizes.iter().find(|s| s.keyframes == k);
    let Some(s) = at(1_000).or(run.sizes.first()) else { return };
    let tp = s.poses_uniform.median / run.evals as f64 * 1e9;
    let tr = s.poses_random.median / run.evals as f64 * 1e9;
    let mut rows = eval_bounds(lim);
    let bound = rows.iter().map(|r| r.2).fold(0.0, f64::max);
    if let Some((gf, _)) = widest {
        rows.push((
            "reference",
            format!("for reference: all {flops:.0} flops at the widest FMA peak ({gf:.1} GFLOP/s)"),
            flops / gf,
        ));
    }
    line(md, "| lower bound per pose (the units work in parallel: the largest counts) | ns |\n|---|---:|");
    for (_, name, ns) in &rows {
        let _ = writeln!(md, "| {name} | {ns:.2} |");
    }
    let ach = flops / tp;
    let fastest = s.poses_uniform.min / run.evals as f64 * 1e9;
    let big = run.sizes.last().filter(|b| b.keyframes > s.keyframes);
    let _ = writeln!(
        md,
        "\nMeasured at {} keyframes: **{tp:.1} ns per pose** with equally spaced parameters (the fastest sample \
         {fastest:.1} ns), {tr:.1} ns random{}. That is **{ach:.2} GFLOP/s**, {:.0}% of the 4-wide FMA peak \
         and {:.1}% of the widest FMA peak; against the largest of the bounds above, {bound:.1} ns, g3motion's \
         evaluation reaches **{:.0}% of the limit** ({:.0}% in the fastest sample). The rest is latency: a \
         pose is a dependent chain (the segment's index from `s`, the coefficients' loads, three levels of \
         FMAs, `|q|^2`, the division and the square root) that out-of-order execution overlaps only in part \
         across poses.\n",
        kf(s.keyframes),
        big.map_or(String::new(), |b| format!(
            "; at {} keyframes random {:.1} ns, the segments ({} MB in all) no longer in cache",
            kf(b.keyframes),
            b.poses_random.median / run.evals as f64 * 1e9,
            (b.segments * seg_bytes) >> 20,
        )),
        100.0 * ach / g(names::AVX2_FMA).map_or(f64::NAN, |x| x.0),
        100.0 * ach / widest.map_or(f64::NAN, |x| x.0),
        100.0 * bound / tp,
        100.0 * bound / fastest,
    );

    line(md, "### Solve, per segment\n");
    let (kb, pb, sb, mb) = segment_bytes();
    let bytes = (kb + pb + sb + mb) as f64;
    let _ = writeln!(
        md,
        "Bytes per segment: the input keyframe ({kb} B, read), the prepared data of a keyframe ({pb} B, \
         written and read), the spherical segment with its analysis and candidates (`SphericalSegment`, {sb} \
         B) and the motion segment (`MotionSegment`, {mb} B), written: about **{bytes:.0} B**.\n"
    );
    let Some(s) = at(TARGET_SIZE).or(run.sizes.last()) else { return };
    let ts = s.solve.median / s.segments as f64 * 1e9;
    let mem_ns = bytes / lim.write_gbs;
    let _ = write!(
        md,
        "Measured at {} keyframes: **{} per segment**. Its memory traffic at the streaming write rate would \
         take {mem_ns:.0} ns ({:.1}% of it). ",
        kf(s.keyframes),
        dur(ts * 1e-9),
        100.0 * mem_ns / ts,
    );
    if let Some(c) = run.counts {
        let p = c.per_segment;
        let fp = (p.f64_ops + p.v128_ops + p.v256_ops).max(0.0);
        let _ = write!(
            md,
            "valgrind (`lackey`, {} segments, the difference of two runs) counts **{} instructions per \
             segment** and {} SSE/AVX IR operations — an upper bound on its flops, since moves, shuffles \
             and integer SIMD count too. At the 2-wide SSE2 peak those would take {:.0} ns ({:.1}% of the \
             measured time){}. ",
            kf(COUNT_SEGMENTS),
            int(p.instructions),
            int(fp),
            g(names::SSE2_MUL_ADD).map_or(f64::NAN, |x| fp / x.0),
            g(names::SSE2_MUL_ADD).map_or(f64::NAN, |x| 100.0 * fp / x.0 / ts),
            lim.clock_ghz.map_or(String::new(), |gh| format!(
                "; the instructions retire at **{:.2} per cycle** at the measured clock ({:.0} ns per segment \
                 at 4 per cycle, what a current core sustains on straight-line code)",
                p.instructions / (ts * gh),
                p.instructions / (4.0 * gh)
            )),
        );
    }
    let _ = writeln!(
        md,
        "So neither the arithmetic peak nor memory bounds the solve; the amount of work does — each segment is \
         a long, branchy sequence of small dependent computations (a 4×4 frame solve with error bounds, the quartic's real roots and their \
         certification, every candidate's control points from both ends and its residual checks, an adaptive \
         Gauss–Kronrod arc length per candidate for the root choice, then `w` and the time map), and {} of {} \
         segments are solved a second time in double-double.\n",
        kf(s.g3[0].dd),
        kf(s.segments),
    );
}

/// The lower bounds per pose (ns) of the baseline instruction set, by resource.
fn eval_bounds(lim: &Limits) -> Vec<(&'static str, String, f64)> {
    let g = |n: &str| lim.get(n).map(|a| (a.gflops, a.ns_per_instruction));
    let pose_bytes = (8 + std::mem::size_of::<Pose>()) as f64;
    let mut rows: Vec<(&'static str, String, f64)> = Vec::new();
    if let (Some((_, p)), Some((_, c))) = (g(names::AVX2_FMA), g(names::SCALAR_FMA)) {
        rows.push((
            "the adds and multiplies",
            format!(
                "{EVAL_PACKED:.0} packed 4-wide instructions at the AVX2 FMA rate ({p:.3} ns each) and \
                 {EVAL_SCALAR:.0} scalar at the scalar FMA rate ({c:.3} ns)"
            ),
            EVAL_PACKED * p + EVAL_SCALAR * c,
        ));
    }
    if let (Some((_, d)), Some((_, q))) = (g(names::SCALAR_DIV), g(names::SCALAR_SQRT)) {
        rows.push((
            "the division and the square root",
            format!("{EVAL_DIV:.0} scalar division ({d:.2} ns) and {EVAL_SQRT:.0} square root ({q:.2} ns)"),
            EVAL_DIV * d + EVAL_SQRT * q,
        ));
    }
    rows.push((
        "the output stream",
        format!(
            "{pose_bytes:.0} B streamed (8 B read at {:.1} GB/s, the rest written at {:.1} GB/s)",
            lim.read_gbs, lim.write_gbs
        ),
        8.0 / lim.read_gbs + (pose_bytes - 8.0) / lim.write_gbs,
    ));
    rows
}

fn targets(md: &mut String, run: &Run) {
    line(md, "## The targets\n");
    let Some(s) = run.sizes.iter().find(|s| s.keyframes == TARGET_SIZE) else {
        let _ = writeln!(md, "Not evaluated: the run did not include {} keyframes.\n", kf(TARGET_SIZE));
        return;
    };
    let rsb = rs_build(s);
    let q = s.ratios();
    let solve_ratio = q.rs_build;
    let b = &s.breakdown;
    let pct = |x: f64| 100.0 * x / b.total.median;
    let _ = writeln!(
        md,
        "**The full solve ≥ {TARGET_SOLVE:.0}× faster than `RotationSpline`'s build at {} keyframes: {}.** \
         Measured: {}, the median of the rounds' ratios {} (medians over the rounds: g3motion {}, \
         RotationSpline {}).\n",
        kf(TARGET_SIZE),
        verdict_plain(solve_ratio, TARGET_SOLVE),
        fmt_ratio(solve_ratio),
        s.round_ratios(|r| r.scipy.rotation_spline.as_ref().map_or(f64::NAN, |x| x.build.median), |r| r.solve.median),
        dur(s.solve.median),
        dur(rsb),
    );
    if solve_ratio < TARGET_SOLVE {
        let _ = writeln!(
            md,
            "Why. The target allows {} per segment; g3motion spends {}. Of `Motion::new` ({} when timed \
             alongside its parts): `Prepared::new` \
             {} ({:.0}%; Algorithm 1 alone {}, validation {}), the spherical solve {} ({:.0}%: the {} \
             `f64`-certified segments {}, the {} double-double segments {}), translation and time maps {} \
             ({:.0}%). The spherical solve alone is {} the whole budget. The two tools do different work: \
             RotationSpline fits a C^2 cubic in rotation vectors, solving a tridiagonal system for the angular \
             rates in a few vectorised numpy passes ({} per keyframe here); g3motion solves a quartic per \
             segment in closed form, certifies the `f64` result with error bounds (or redoes it in \
             double-double), checks each candidate against the interpolation conditions, chooses the root of \
             minimal arc length by adaptive quadrature, and adds the translational part and a C^3 time map — \
             G^3 point trajectories, third-order data, the centre interpolated, none of which RotationSpline \
             gives. {}× would need about {} per segment: another algorithm, not a tuning of this one.\n",
            dur(rsb / TARGET_SOLVE / s.segments as f64),
            dur(s.solve.median / s.segments as f64),
            dur(b.total.median),
            dur(b.prepare.median),
            pct(b.prepare.median),
            dur(b.algorithm1.median),
            dur(b.validate.median),
            dur(b.spherical.median),
            pct(b.spherical.median),
            kf(s.segments - s.g3[0].dd),
            dur(b.spherical_f64.median),
            kf(s.g3[0].dd),
            if s.g3[0].dd > 0 { dur(b.spherical_dd.median) } else { "–".into() },
            dur(b.assemble.median),
            pct(b.assemble.median),
            ratio(b.spherical.median, rsb / TARGET_SOLVE),
            dur(rsb / s.keyframes as f64),
            TARGET_SOLVE,
            dur(rsb / TARGET_SOLVE / s.segments as f64),
        );
    }
    let _ = writeln!(
        md,
        "**`Motion::new` from poses alone (the default pipeline) no slower than `RotationSpline`'s build at {} \
         keyframes: {}.** The same keyframes with only `q`, `c` and the time, every setting at its default; \
         timed in the same rounds as RotationSpline's build. Measured: {}, the median of the rounds' ratios {} \
         (medians over the rounds: g3motion {}, {} per segment; RotationSpline {}). {} of {} segments are \
         admissible, {} of them solved again in double-double.\n",
        kf(TARGET_SIZE),
        verdict_plain(q.rs_build_poses, TARGET_POSES),
        fmt_ratio(q.rs_build_poses),
        s.round_ratios(
            |r| r.scipy.rotation_spline.as_ref().map_or(f64::NAN, |x| x.build.median),
            |r| r.solve_poses.median
        ),
        dur(s.solve_poses.median),
        dur(s.solve_poses.median / s.segments as f64),
        dur(rsb),
        kf(s.g3[3].admissible),
        kf(s.segments),
        kf(s.g3[3].dd),
    );
    let rs = rs_of(s);
    let rse = |random: bool| move |r: &Round| eval_of(r.scipy.rotation_spline.as_ref(), random);
    let rows = [
        (
            "`poses`, equally spaced parameters",
            eval_of(rs, false),
            s.poses_uniform.median,
            q.rs_poses[0],
            s.round_ratios(rse(false), |r| r.poses_uniform.median),
        ),
        (
            "`poses`, random parameters",
            eval_of(rs, true),
            s.poses_random.median,
            q.rs_poses[1],
            s.round_ratios(rse(true), |r| r.poses_random.median),
        ),
        (
            "`poses_at_times`, equally spaced times",
            eval_of(rs, false),
            s.by_time_uniform.median,
            q.rs_by_time[0],
            s.round_ratios(rse(false), |r| r.by_time_uniform.median),
        ),
        (
            "`poses_at_times`, random times",
            eval_of(rs, true),
            s.by_time_random.median,
            q.rs_by_time[1],
            s.round_ratios(rse(true), |r| r.by_time_random.median),
        ),
    ];
    let met = rows.iter().filter(|r| r.3 >= TARGET_EVAL).count();
    let _ = writeln!(
        md,
        "**Evaluation ≥ {TARGET_EVAL:.0}× faster than scipy's RotationSpline at {} keyframes: {}.**\n",
        kf(TARGET_SIZE),
        match met {
            4 => "met".to_string(),
            0 => "missed".to_string(),
            k => format!("met in {k} of the 4 ways measured, missed in the others"),
        }
    );
    line(
        md,
        "| g3motion | RotationSpline | g3motion | ratio | the rounds' ratios | target |\n|---|---:|---:|---:|---:|---|",
    );
    for (name, r, g, x, rounds) in &rows {
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {} | {rounds} | {} |",
            dur(*r),
            dur(*g),
            fmt_ratio(*x),
            verdict(*x, TARGET_EVAL)
        );
    }
    if met < 4 {
        let (r0, g0, x0) = (rows[0].1, rows[0].2, rows[0].3);
        let _ = writeln!(
            md,
            "\nThe quotient of the medians for equally spaced parameters is {}; the verdict uses the median of the \
             rounds' ratios, {}, as everywhere in this document (on this shared machine the two differ by the \
             noise between rounds).",
            fmt_ratio(r0 / g0),
            fmt_ratio(x0)
        );
        let per = eval_of(rs, false) / run.evals as f64;
        let bound =
            eval_bounds(run.lim).into_iter().fold(("", String::new(), 0.0), |a, b| if b.2 > a.2 { b } else { a });
        let _ = writeln!(
            md,
            "\nWhy. {TARGET_EVAL:.0}× RotationSpline's {} per evaluation is {} per pose; g3motion's batch \
             evaluation takes {} per pose, and the largest lower bound of the physical-limit section for this \
             code is {} per pose ({}). {} The pose includes the translation, which scipy does not compute. By \
             time, `poses_at_times` first inverts the segment's time map (a degree-7 polynomial: a table of 8 \
             panels gives a bracket and a Hermite first guess, then one to three safeguarded Newton steps): {} \
             per pose — the spline-parameter path is the fast one; a player that asks by time pays the \
             inversion.\n",
            dur(per),
            dur(per / TARGET_EVAL),
            dur(s.poses_uniform.median / run.evals as f64),
            dur(bound.2 * 1e-9),
            bound.0,
            if per / TARGET_EVAL < bound.2 * 1e-9 {
                "The target lies below that floor: no implementation of these operations reaches it on this \
                 machine; a smaller `Pose` (`f32` output, or rotation without translation as scipy computes) \
                 would be needed."
            } else {
                "The target lies above that floor: what remains is latency (a pose is a dependent chain from `s` \
                 to the segment's coefficients, the FMAs, the division and the square root), which only \
                 evaluating several poses in the lanes of one register (a structure-of-arrays kernel) would \
                 hide further."
            },
            dur(s.by_time_uniform.median / run.evals as f64),
        );
        let seg_bytes = s.segments * (std::mem::size_of::<MotionSegment>() + std::mem::size_of::<Option<PoseKernel>>());
        if let Some(l2) = run.id.l2_bytes().filter(|&l2| seg_bytes > l2) {
            let _ = writeln!(
                md,
                "With random parameters the {} segments ({} MiB of `MotionSegment`s and kernels) no longer fit the L2 cache \
                 ({}): each pose then waits for its segment's coefficients from farther away, {} per pose.\n",
                kf(s.segments),
                seg_bytes >> 20,
                kib(l2),
                dur(s.poses_random.median / run.evals as f64),
            );
        }
    }
}

fn plots(dir: &Path, sizes: &[SizeResult], fixed: &[FixedRow], evals: usize, lim: &Limits) -> Result<()> {
    let floor = eval_bounds(lim).iter().map(|b| b.2).fold(0.0, f64::max) * 1e-9 * evals as f64;
    let red = RGBColor(200, 30, 60);
    let orange = RGBColor(240, 140, 40);
    let brown = RGBColor(150, 90, 40);
    let blue = RGBColor(30, 110, 200);
    let green = RGBColor(40, 150, 60);
    let purple = RGBColor(120, 60, 170);
    let grey = RGBColor(110, 110, 110);
    let pts = |f: &dyn Fn(&SizeResult) -> f64| sizes.iter().map(|s| (s.keyframes as f64, f(s))).collect::<Vec<_>>();
    let series = |name: &str, colour, points| Series { name: name.into(), colour, points };
    loglog(
        &dir.join("benchmarks-build.png"),
        "Build time (median)",
        "keyframes",
        "seconds",
        &[
            series("g3motion Motion::new (full solve)", red, pts(&|s| s.solve.median)),
            series("g3motion Motion::new, poses alone (default)", brown, pts(&|s| s.solve_poses.median)),
            series("scipy RotationSpline", blue, pts(&rs_build)),
            series("scipy Slerp", green, pts(&|s| slerp_of(s).map_or(0.0, |x| x.build.median))),
            series("splines Catmull-Rom", purple, pts(&|s| s.splines[0].build.median)),
            series("splines Hermite", grey, pts(&|s| s.splines[1].build.median)),
        ],
        (900, 600),
    )?;
    loglog(
        &dir.join("benchmarks-eval.png"),
        &format!("{} evaluations, equally spaced (median)", kf(evals)),
        "keyframes",
        "seconds",
        &[
            series("g3motion poses (spline parameter)", red, pts(&|s| s.poses_uniform.median)),
            series("g3motion pose_at_time", orange, pts(&|s| s.by_time_uniform.median)),
            series("scipy RotationSpline", blue, pts(&|s| eval_of(rs_of(s), false))),
            series("scipy Slerp", green, pts(&|s| eval_of(slerp_of(s), false))),
            series("splines Catmull-Rom", purple, pts(&|s| s.splines[0].eval_uniform.median)),
            series("splines Hermite", grey, pts(&|s| s.splines[1].eval_uniform.median)),
            series("physical limit of g3motion's poses (largest bound)", RGBColor(0, 0, 0), pts(&|_| floor)),
        ],
        (900, 600),
    )?;
    let fp = |f: &dyn Fn(&FixedRow) -> f64| fixed.iter().map(|r| (r.h, f(r))).collect::<Vec<_>>();
    loglog(
        &dir.join("benchmarks-error.png"),
        &format!("Largest rotation error on [0, {FIXED_T}] against the spacing"),
        "spacing h",
        "max angle (rad)",
        &[
            series("g3motion, poses alone (default estimator)", RGBColor(0, 0, 0), fp(&|r| r.g3[3].rot)),
            series("g3motion, U^[3] by Algorithm 1", red, fp(&|r| r.g3[0].rot)),
            series("g3motion, repair mode", brown, fp(&|r| r.g3[1].rot)),
            series("g3motion, exact U^[3] (all)", orange, fp(&|r| r.g3[2].rot)),
            series("g3motion, exact U^[3] (admissible segments)", RGBColor(250, 200, 0), fp(&|r| r.g3[2].rot_adm)),
            series("scipy RotationSpline", blue, fp(&|r| r.rs)),
            series("scipy Slerp", green, fp(&|r| r.slerp)),
            series("splines Catmull-Rom", purple, fp(&|r| r.splines[0])),
            series("splines Hermite", grey, fp(&|r| r.splines[1])),
        ],
        (900, 650),
    )?;
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("count") {
        let what = args.get(2).ok_or_else(|| anyhow!("count WHAT N"))?;
        let n: usize = args.get(3).ok_or_else(|| anyhow!("count WHAT N"))?.parse()?;
        return count_mode(what, n);
    }
    let cfg = parse_args()?;
    let started = Instant::now();
    std::fs::create_dir_all(&cfg.out).with_context(|| format!("{}", cfg.out.display()))?;
    let dir = std::env::temp_dir().join(format!("g3motion-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    eprintln!("data in {}", dir.display());
    let py = python::ensure_venv(&cfg.venv)?;

    eprintln!("[machine] microbenchmarks");
    let id = machine::identity();
    let lim = machine::measure();

    let (sizes, evals, fixed_n): (Vec<usize>, usize, Vec<usize>) = if cfg.quick {
        (vec![10, 1_000], 100_000, vec![5, 10, 20, 40])
    } else {
        (SIZES.to_vec(), EVALS, FIXED_N.to_vec())
    };
    let units = unit_samples(evals);
    let mut results = Vec::new();
    for &k in &sizes {
        results.push(measure_size(k, cfg.quick, &dir, &py, evals, &units)?);
    }
    let (fixed, versions) = measure_fixed(&dir, &py, &fixed_n)?;
    let op_counts = if cfg.valgrind && counts::available() {
        Some(valgrind_counts()?)
    } else {
        eprintln!("[valgrind] skipped");
        None
    };
    let mix = counts::disassembly_mix(&std::env::current_exe()?, EVAL_SYMBOL);
    plots(&cfg.out, &results, &fixed, evals, &lim)?;
    let run = Run {
        id: &id,
        lim: &lim,
        sizes: &results,
        fixed: &fixed,
        counts: op_counts,
        mix,
        versions: (&versions[0], &versions[1], &versions[2]),
        evals,
        rounds: if cfg.quick { 1 } else { ROUNDS },
        wall: started.elapsed().as_secs_f64(),
        quick: cfg.quick,
    };
    let md = report(&run);
    let doc = cfg.out.join("benchmarks.md");
    std::fs::write(&doc, &md).with_context(|| format!("{}", doc.display()))?;
    let raw = serde_json::json!({
        "machine": id, "limits": lim, "sizes": results, "fixed": fixed, "counts": op_counts,
    });
    let raw_path = dir.join("results.json");
    std::fs::write(&raw_path, serde_json::to_vec_pretty(&raw)?)?;
    print!("{md}");
    if cfg.keep {
        eprintln!("kept {} (raw results in results.json)", dir.display());
    } else {
        std::fs::remove_dir_all(&dir)?;
    }
    eprintln!("wrote {} and its plots in {} s", doc.display(), started.elapsed().as_secs());
    Ok(())
}
