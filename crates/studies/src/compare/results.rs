//! What a run measured: one size's rounds and their combination ([`SizeResult`]), the cross-tool
//! ratios the report quotes ([`Ratios`]), the error-against-N rows ([`FixedRow`]).

use super::format::ratio;
use super::scipy::ScipyCase;
use super::timing::{Timing, median};
use serde::{Deserialize, Serialize};

/// The solve and its parts, timed together.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Breakdown {
    /// `Motion::new`, measured alongside its parts.
    pub total: Timing,
    /// `Project::validate`.
    pub validate: Timing,
    /// `Prepared::new`.
    pub prepare: Timing,
    /// `Prepared::apply_algorithm1` on a copy.
    pub algorithm1: Timing,
    /// `SphericalSpline::solve`.
    pub spherical: Timing,
    /// `solve_segment` over the `f64`-certified segments.
    pub spherical_f64: Timing,
    /// `solve_segment` over the double-double segments.
    pub spherical_dd: Timing,
    /// `Motion::from_parts` (translation and time maps).
    pub assemble: Timing,
}

/// The timings of one interpolant: scipy's or the `splines` crate's.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
pub struct InterpTimings {
    /// Its construction.
    pub build: Timing,
    /// Evaluation at equally spaced times.
    pub eval_uniform: Timing,
    /// Evaluation at random times.
    pub eval_random: Timing,
}

/// g3motion's accuracy in one mode: the largest rotation angle and centre distance at equal time,
/// over all samples and over the samples in admissible segments only, with the counts.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct G3Acc {
    /// The largest rotation angle, all samples.
    pub rot: f64,
    /// The largest rotation angle on admissible segments.
    pub rot_adm: f64,
    /// The largest centre distance, all samples.
    pub centre: f64,
    /// The largest centre distance on admissible segments.
    pub centre_adm: f64,
    /// Admissible segments.
    pub admissible: usize,
    /// Segments solved in double-double.
    pub dd: usize,
}

/// One round's measurements of one size.
#[derive(Debug, Serialize)]
pub struct Round {
    /// scipy's timings.
    pub scipy: ScipyCase,
    /// `Motion::new` of the timed data.
    pub solve: Timing,
    /// `Motion::new` of `Variant::Poses` (poses alone, the default pipeline).
    pub solve_poses: Timing,
    /// [`Round::solve`] in a rayon pool of all the machine's cores ([`SizeResult::threads`]).
    pub solve_all: Timing,
    /// [`Round::solve_poses`] in that pool.
    pub solve_poses_all: Timing,
    /// `poses` at equally spaced parameters.
    pub poses_uniform: Timing,
    /// `poses` at random parameters.
    pub poses_random: Timing,
    /// `poses_at_times` at equally spaced times.
    pub by_time_uniform: Timing,
    /// `poses_at_times` at random times.
    pub by_time_random: Timing,
    /// The `splines` crate's Catmull-Rom and Hermite.
    pub splines: Vec<InterpTimings>,
}

/// Everything measured at one size.
#[derive(Debug, Serialize)]
pub struct SizeResult {
    /// Keyframes.
    pub keyframes: usize,
    /// Segments.
    pub segments: usize,
    /// The rounds.
    pub rounds: Vec<Round>,
    /// The rounds combined (medians of the rounds' medians).
    pub solve: Timing,
    /// As [`Round::solve_poses`], combined.
    pub solve_poses: Timing,
    /// The threads of the all-core pool (`std::thread::available_parallelism`).
    pub threads: usize,
    /// As [`Round::solve_all`], combined.
    pub solve_all: Timing,
    /// As [`Round::solve_poses_all`], combined.
    pub solve_poses_all: Timing,
    /// As [`Round::poses_uniform`], combined.
    pub poses_uniform: Timing,
    /// As [`Round::poses_random`], combined.
    pub poses_random: Timing,
    /// As [`Round::by_time_uniform`], combined.
    pub by_time_uniform: Timing,
    /// As [`Round::by_time_random`], combined.
    pub by_time_random: Timing,
    /// As [`Round::splines`], combined.
    pub splines: Vec<InterpTimings>,
    /// As [`Round::scipy`], combined.
    pub scipy: ScipyCase,
    /// The solve's parts.
    pub breakdown: Breakdown,
    /// `Motion::new` in the other modes (`Repair`, `Exact`, `Poses`), timed with the breakdown.
    pub mode_solves: Vec<Timing>,
    /// Accuracy samples.
    pub acc_samples: usize,
    /// By [`super::data::VARIANTS`].
    pub g3: Vec<G3Acc>,
    /// RotationSpline's largest rotation error.
    pub err_rs: f64,
    /// Slerp's.
    pub err_slerp: f64,
    /// The `splines` crate's Catmull-Rom's and Hermite's.
    pub err_splines: Vec<f64>,
}

/// The cross-tool ratios of one size (and g3motion's all-core speed-ups over itself), each the median over the rounds of the round's ratio of
/// medians (other tool / g3motion).
pub struct Ratios {
    /// RotationSpline's build over the full solve.
    pub rs_build: f64,
    /// RotationSpline's build over `Motion::new` from poses alone.
    pub rs_build_poses: f64,
    /// RotationSpline's build over the full solve on all cores.
    pub rs_build_all: f64,
    /// RotationSpline's build over `Motion::new` from poses alone on all cores.
    pub rs_build_poses_all: f64,
    /// The full solve on one thread over the same on all cores (g3motion against itself).
    pub all_core_speedup: f64,
    /// Likewise, `Motion::new` from poses alone.
    pub all_core_speedup_poses: f64,
    /// Slerp's build over the full solve.
    pub slerp_build: f64,
    /// RotationSpline's evaluation over `poses`, indexed by `random as usize`.
    pub rs_poses: [f64; 2],
    /// RotationSpline's evaluation over `poses_at_times`, likewise.
    pub rs_by_time: [f64; 2],
    /// Slerp's evaluation over `poses`, likewise.
    pub slerp_poses: [f64; 2],
}

/// The median time of an interpolant's evaluation (0 when it was not measured).
pub fn eval_median(i: Option<&InterpTimings>, random: bool) -> f64 {
    i.map_or(0.0, |x| if random { x.eval_random.median } else { x.eval_uniform.median })
}

impl SizeResult {
    /// The median over the rounds of `num / den`, each round's medians.
    pub fn ratio(&self, num: impl Fn(&Round) -> f64, den: impl Fn(&Round) -> f64) -> f64 {
        let mut v: Vec<f64> = self.rounds.iter().map(|r| num(r) / den(r)).collect();
        median(&mut v)
    }

    /// The rounds' ratios, as text.
    pub fn round_ratios(&self, num: impl Fn(&Round) -> f64, den: impl Fn(&Round) -> f64) -> String {
        self.rounds.iter().map(|r| ratio(num(r) / den(r))).collect::<Vec<_>>().join(", ")
    }

    /// The ratios the report quotes.
    pub fn ratios(&self) -> Ratios {
        let rs = |r: &Round| r.scipy.rotation_spline.clone();
        let sl = |r: &Round| r.scipy.slerp.clone();
        let ev = |i: Option<InterpTimings>, random: bool| eval_median(i.as_ref(), random);
        let pick = |t: [&Timing; 2], random: bool| t[usize::from(random)].median;
        let both = |f: &dyn Fn(bool) -> f64| [f(false), f(true)];
        Ratios {
            rs_build: self.ratio(|r| rs(r).map_or(f64::NAN, |x| x.build.median), |r| r.solve.median),
            rs_build_poses: self.ratio(|r| rs(r).map_or(f64::NAN, |x| x.build.median), |r| r.solve_poses.median),
            rs_build_all: self.ratio(|r| rs(r).map_or(f64::NAN, |x| x.build.median), |r| r.solve_all.median),
            rs_build_poses_all: self
                .ratio(|r| rs(r).map_or(f64::NAN, |x| x.build.median), |r| r.solve_poses_all.median),
            all_core_speedup: self.ratio(|r| r.solve.median, |r| r.solve_all.median),
            all_core_speedup_poses: self.ratio(|r| r.solve_poses.median, |r| r.solve_poses_all.median),
            slerp_build: self.ratio(|r| sl(r).map_or(f64::NAN, |x| x.build.median), |r| r.solve.median),
            rs_poses: both(&|b| self.ratio(|r| ev(rs(r), b), |r| pick([&r.poses_uniform, &r.poses_random], b))),
            rs_by_time: both(&|b| self.ratio(|r| ev(rs(r), b), |r| pick([&r.by_time_uniform, &r.by_time_random], b))),
            slerp_poses: both(&|b| self.ratio(|r| ev(sl(r), b), |r| pick([&r.poses_uniform, &r.poses_random], b))),
        }
    }

    /// scipy's `RotationSpline`, combined over the rounds.
    pub fn rotation_spline(&self) -> Option<&InterpTimings> {
        self.scipy.rotation_spline.as_ref()
    }

    /// scipy's `Slerp`, likewise.
    pub fn slerp(&self) -> Option<&InterpTimings> {
        self.scipy.slerp.as_ref()
    }

    /// The median of `RotationSpline`'s build (0 when it was not measured).
    pub fn rotation_spline_build(&self) -> f64 {
        self.rotation_spline().map_or(0.0, |x| x.build.median)
    }

    /// The median of `Slerp`'s build (0 when it was not measured).
    pub fn slerp_build(&self) -> f64 {
        self.slerp().map_or(0.0, |x| x.build.median)
    }
}

/// Timings of several rounds as one: the median of their medians, the extremes of their samples.
pub fn combine(v: &[Timing]) -> Timing {
    Timing {
        median: median(&mut v.iter().map(|t| t.median).collect::<Vec<_>>()),
        min: v.iter().map(|t| t.min).fold(f64::INFINITY, f64::min),
        max: v.iter().map(|t| t.max).fold(0.0, f64::max),
        repeats: v.iter().map(|t| t.repeats).sum(),
        inner: v.first().map_or(0, |t| t.inner),
    }
}

fn combine_interp<'a>(v: impl Iterator<Item = &'a InterpTimings> + Clone) -> InterpTimings {
    let c = |f: fn(&InterpTimings) -> Timing| combine(&v.clone().map(f).collect::<Vec<_>>());
    InterpTimings { build: c(|x| x.build), eval_uniform: c(|x| x.eval_uniform), eval_random: c(|x| x.eval_random) }
}

/// scipy's and the `splines` crate's timings of the rounds, combined.
pub fn combine_rounds(rounds: &[Round]) -> (ScipyCase, Vec<InterpTimings>) {
    let first = &rounds[0].scipy;
    let interp = |f: fn(&ScipyCase) -> Option<&InterpTimings>| {
        let v = rounds.iter().filter_map(|r| f(&r.scipy));
        v.clone().next().is_some().then(|| combine_interp(v))
    };
    let from_quat: Vec<Timing> = rounds.iter().filter_map(|r| r.scipy.from_quat).collect();
    let scipy = ScipyCase {
        name: first.name.clone(),
        keyframes: first.keyframes,
        from_quat: (!from_quat.is_empty()).then(|| combine(&from_quat)),
        rotation_spline: interp(|c| c.rotation_spline.as_ref()),
        slerp: interp(|c| c.slerp.as_ref()),
    };
    let alts = (0..rounds[0].splines.len()).map(|i| combine_interp(rounds.iter().map(|r| &r.splines[i]))).collect();
    (scipy, alts)
}

/// One row of the error-against-N study.
#[derive(Debug, Serialize)]
pub struct FixedRow {
    /// Segments.
    pub segments: usize,
    /// Spacing.
    pub h: f64,
    /// By [`super::data::VARIANTS`].
    pub g3: Vec<G3Acc>,
    /// RotationSpline's largest rotation error.
    pub rs: f64,
    /// Slerp's.
    pub slerp: f64,
    /// The `splines` crate's Catmull-Rom's and Hermite's.
    pub splines: Vec<f64>,
    /// Over `[t_1, t_{N-1}]` (the end segments left out): RotationSpline.
    pub rs_interior: f64,
    /// Likewise, Catmull-Rom.
    pub cr_interior: f64,
}
