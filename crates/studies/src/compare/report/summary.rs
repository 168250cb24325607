//! The report's summary at the target size ("Summary at 10,000 keyframes") and its account of
//! what is measured ("What is measured").

use super::Run;
use super::physical::eval_bounds;
use super::targets::{bars, met_clause};
use crate::compare::format::*;
use crate::compare::results::eval_median;
use crate::compare::settings::*;
use std::fmt::Write as _;

pub(super) fn summary(md: &mut String, run: &Run) {
    let Some(s) = run.sizes.iter().find(|s| s.keyframes == TARGET_SIZE) else { return };
    let rsb = s.rotation_spline_build();
    let rse = eval_median(s.rotation_spline(), false);
    let q = s.ratios();
    let e = |i: usize| s.g3[i];
    let bars = bars(s, run.evals);
    let bar = |i: usize| {
        let b = &bars[i];
        format!("{}: {}", b.target, if b.met { "**met**" } else { "**missed**" })
    };
    push_line(md, &format!("## Summary at {} keyframes\n", thousands(TARGET_SIZE)));
    push_line(md, "| | g3motion | scipy RotationSpline | RotationSpline / g3motion | target |");
    push_line(md, "|---|---:|---:|---:|---|");
    let _ = writeln!(
        md,
        "| build (g3motion: full solve, paper mode: the timed data, `U^[3]` by Algorithm 1) | {} | {} | {} | {} |",
        duration(s.solve.median),
        duration(rsb),
        ratio(q.rs_build),
        bar(0)
    );
    let _ = writeln!(
        md,
        "| build from poses alone (g3motion: `Motion::new`, default mode, the spline estimator) | {} | {} | {} | {} |",
        duration(s.solve_poses.median),
        duration(rsb),
        ratio(q.rs_build_poses),
        bar(1)
    );
    let _ = writeln!(
        md,
        "| {} evaluations, equally spaced (g3motion: `poses` at spline parameters; {}) | {} | {} | {} | {} |",
        thousands(run.evals),
        bars[3].measured,
        duration(s.poses_uniform.median),
        duration(rse),
        ratio(q.rs_poses[0]),
        bar(3)
    );
    let _ = writeln!(
        md,
        "| {} evaluations at the same times (g3motion: `poses_at_times`) | {} | {} | {} | {} |",
        thousands(run.evals),
        duration(s.by_time_uniform.median),
        duration(rse),
        ratio(q.rs_by_time[0]),
        bar(2)
    );
    let _ = writeln!(
        md,
        "| largest rotation error, h = {H} | {} (poses alone, default pipeline); {} (timed data); {} (repair mode); {} (exact U^[3], admissible segments; {} over all) | {} | | |",
        scientific(e(3).rot),
        scientific(e(0).rot),
        scientific(e(1).rot),
        scientific(e(2).rot_adm),
        scientific(e(2).rot),
        scientific(s.err_rs),
    );
    let _ = writeln!(
        md,
        "\nA ratio is the median of the {} rounds' ratios (see *Timing* below), so it need not equal the quotient \
         of the two medians shown.",
        run.rounds
    );
    let targets = met_clause(&bars);
    let all_cores = if s.threads < 2 {
        "This machine offers one thread: the all-core figures ([below](#the-same-solves-on-all-cores)) repeat \
         the one-thread ones."
            .to_string()
    } else {
        format!(
            "On all {} threads of this machine (reported [apart](#the-same-solves-on-all-cores): the bars are \
             single-thread) the paper-mode solve takes {} and the one from poses alone {}, speed-ups of {} and {} \
             over one thread and ratios of {} and {} to RotationSpline's build.",
            s.threads,
            duration(s.solve_all.median),
            duration(s.solve_poses_all.median),
            ratio(q.all_core_speedup),
            ratio(q.all_core_speedup_poses),
            ratio(q.rs_build_all),
            ratio(q.rs_build_poses_all),
        )
    };
    let exact_orders: Vec<String> = observed_orders(&run.fixed.iter().map(|r| r.g3[2].rot_adm).collect::<Vec<_>>(), 1)
        .into_iter()
        .skip(1)
        .collect();
    let _ = writeln!(
        md,
        "\nIn short: g3motion's batch evaluation by parameter takes {} (equally spaced) and is {} (equally \
         spaced) and {} (random) faster than RotationSpline's evaluation; evaluated by time it is {}; its full \
         solve is {} in paper mode and {} from poses alone (default mode). On one thread, as the bars ask, {targets} (the \
         [targets](#the-targets) section gives the breakdown and the reasons). {} Its accuracy \
         depends on where `U^[3]` comes from: with exact third-order data its error on admissible segments is \
         {} against RotationSpline's {} (observed orders on the fixed interval below: {}); with `U^[3]` from \
         Algorithm 1's bisector rule — the data timed here — it is {}, against Slerp's {}.\n",
        bars[3].measured,
        ratio(q.rs_poses[0]),
        ratio(q.rs_poses[1]),
        speed_against(q.rs_by_time[0], "RotationSpline"),
        speed_against(q.rs_build, "RotationSpline's build"),
        speed_against(q.rs_build_poses, "it"),
        all_cores,
        scientific(e(2).rot_adm),
        scientific(s.err_rs),
        exact_orders.join(", "),
        scientific(e(0).rot),
        scientific(s.err_slerp),
    );
    let poses_orders: Vec<String> =
        observed_orders(&run.fixed.iter().map(|r| r.g3[3].rot).collect::<Vec<_>>(), 1).into_iter().skip(1).collect();
    let _ = writeln!(
        md,
        "From the poses and times alone — the same data RotationSpline gets — the default pipeline (the \
         spline estimator) is {} from the motion against RotationSpline's {} at h = {H}, with {} of {} \
         segments admissible (observed orders on the fixed interval below: {}); its `Motion::new` is {}: \
         the issue's bar ({}) is {}.\n",
        scientific(e(3).rot),
        scientific(s.err_rs),
        thousands(e(3).admissible),
        thousands(s.segments),
        poses_orders.join(", "),
        speed_against(q.rs_build_poses, "RotationSpline's build"),
        bars[1].target,
        verdict(q.rs_build_poses, TARGET_POSES),
    );
    let bound = eval_bounds(run.lim, run.mix.as_ref()).iter().map(|b| b.2).fold(0.0, f64::max);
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
                    count(c.per_segment.instructions),
                    c.per_segment.instructions / (ts * gh)
                );
            }
            _ => md.push_str(".\n\n"),
        }
    }
}

pub(super) fn method(md: &mut String, run: &Run) {
    push_line(md, "## What is measured\n");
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
        run.sizes.iter().map(|s| thousands(s.keyframes)).collect::<Vec<_>>().join(", ")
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
        ev = thousands(run.evals)
    );
    let _ = writeln!(
        md,
        "- **Threads**: every g3motion figure in this document is on one rayon thread (the program limits \
         rayon's global pool to one thread before anything else, the counting runs under valgrind included), \
         except the table *The same solves on all cores*: there `Motion::new` of the timed data and of the \
         poses alone runs in every round inside a rayon pool of all the machine's {} threads \
         (`std::thread::available_parallelism()`). scipy runs with `OPENBLAS_NUM_THREADS=1` and \
         `OMP_NUM_THREADS=1`; the `splines` crate on the calling thread. The issue's bars are single-thread.",
        run.sizes.first().map_or(1, |s| s.threads),
    );
    let _ = writeln!(
        md,
        "- **scipy** (`tests/bench-compare/scipy_bench.py`): *build* = `RotationSpline(times, rotations)` \
         and `Slerp(times, rotations)` from a `Rotation` made beforehand (`Rotation.from_quat` is timed \
         apart); *evaluation* = `spline(times)` on the array of {} times, which returns a `Rotation` \
         (rotations only).",
        thousands(run.evals)
    );
    push_line(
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
         poses alone, each on one thread and on all cores; the `splines` builds) {REP} ({REP_BIG} at 100,000 \
         keyframes), \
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
