//! What the comparison measures and how often: the data's spacing, the sizes, the evaluation
//! counts, the repeats of every timing, and the targets (bars) the report checks.

/// Keyframe spacing (seconds) of the timed data.
pub const H: f64 = 0.5;
/// Algorithm 1's gamma.
pub const GAMMA: f64 = 50.0;
/// Keyframe counts timed.
pub const SIZES: [usize; 4] = [10, 1_000, 10_000, 100_000];
/// Evaluations per timed batch.
pub const EVALS: usize = 1_000_000;
/// Accuracy samples per segment at the timed sizes.
pub const ACC_PER_SEGMENT: usize = 16;
/// The fixed interval `[0, FIXED_T]` of the error-against-N study.
pub const FIXED_T: f64 = 20.0;
/// Segment counts of that study.
pub const FIXED_N: [usize; 7] = [5, 10, 20, 40, 80, 160, 320];
/// Accuracy samples per segment there.
pub const FIXED_PER_SEGMENT: usize = 32;
/// Seed of the random evaluation parameters.
pub const SEED: u64 = 0x6733_6d6f_7469_6f6e;
/// The targets (its bars: one thread, at [`TARGET_SIZE`] keyframes) are checked at this
/// many keyframes.
pub const TARGET_SIZE: usize = 10_000;
/// The full solve in paper mode (the timed data, `U^[3]` by Algorithm 1) at least this many times
/// faster than `RotationSpline`'s build.
pub const TARGET_SOLVE: f64 = 10.0;
/// `Motion::new` from poses alone (the default mode) at least this many times faster than
/// `RotationSpline`'s build.
pub const TARGET_POSES: f64 = 3.0;
/// The batch evaluation by time (`poses_at_times`, equally spaced times) at least this many times
/// faster than `RotationSpline`'s evaluation at the same times.
pub const TARGET_BY_TIME: f64 = 40.0;
/// The batch evaluation by parameter (`poses`, equally spaced parameters) at most this many
/// nanoseconds per pose.
pub const TARGET_POSE_NS: f64 = 10.0;
/// Each size is measured in [`ROUNDS`] rounds, scipy then Rust, so that a drift of the machine's
/// speed affects both sides of a ratio alike. Samples per round: Rust builds ([`REP`]; [`REP_BIG`]
/// at 100,000 keyframes) and `poses` batches ([`REP_POSES`]), Rust evaluations by time and of
/// `splines` ([`REP_SLOW`]; [`REP_SLOW_BIG`]), Python builds ([`PY_BUILD`]; [`PY_BUILD_BIG`]) and
/// evaluations ([`PY_EVAL`]; [`PY_EVAL_BIG`]). Once per size: the breakdown ([`REP_PARTS`];
/// [`REP_BIG`]) and the other g3motion modes, interleaved ([`REP_PARTS`]; [`REP_BIG`]).
pub const ROUNDS: usize = 3;
/// Samples per round of the Rust builds.
pub const REP: usize = 5;
/// [`REP`] and [`REP_PARTS`] at 100,000 keyframes.
pub const REP_BIG: usize = 3;
/// Samples per round of the `poses` batches.
pub const REP_POSES: usize = 7;
/// Samples per round of the evaluations by time and of `splines`.
pub const REP_SLOW: usize = 3;
/// [`REP_SLOW`] at 100,000 keyframes.
pub const REP_SLOW_BIG: usize = 2;
/// Samples of the breakdown and of the other modes.
pub const REP_PARTS: usize = 7;
/// Samples per round of the Python builds.
pub const PY_BUILD: usize = 5;
/// [`PY_BUILD`] at 100,000 keyframes.
pub const PY_BUILD_BIG: usize = 3;
/// Samples per round of the Python evaluations.
pub const PY_EVAL: usize = 3;
/// [`PY_EVAL`] at 100,000 keyframes.
pub const PY_EVAL_BIG: usize = 2;
/// Segments of the counting run of the solve under valgrind.
pub const COUNT_SEGMENTS: usize = 2_000;
/// Poses of the counting runs of the evaluation under valgrind.
pub const COUNT_POSES: usize = 50_000;
/// The symbol whose instructions are counted: the batch evaluation with the kernel inlined.
pub const EVAL_SYMBOL: &str = "g3motion_solver::motion::Motion::poses_fma";

/// The sizes, evaluation count and error-against-N segment counts of a run (`quick`: two small
/// sizes, 10^5 evaluations, four segment counts).
pub fn plan(quick: bool) -> (Vec<usize>, usize, Vec<usize>) {
    if quick { (vec![10, 1_000], 100_000, vec![5, 10, 20, 40]) } else { (SIZES.to_vec(), EVALS, FIXED_N.to_vec()) }
}

/// The rounds per size.
pub fn rounds(quick: bool) -> usize {
    if quick { 1 } else { ROUNDS }
}
