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
//! The data: [`g3motion_solver::examples::smooth_motion_project`] (the smooth analytic motion of `examples.rs`) at spacing
//! `h = 0.5`, exact `Q, U, U^[2]` and centre data, `U^[3]` by Algorithm 1 (bisector rule, gamma
//! 50), keyframe `i` at time `0.5 i`. They are written to `.npy` files in a temporary directory
//! (columns `t, x, y, z, w, dx, dy, dz, dw, wx, wy, wz`: time, unit quaternion scalar last, its
//! time derivative, angular velocity) with the evaluation times; the Python script
//! `tests/bench-compare/scipy_bench.py` reads them in a virtual environment made here. g3motion
//! is also built from the same keyframes in other variants (`compare::data::Variant`), among them from the poses and
//! times alone with the default settings (the spline estimator), timed beside RotationSpline's
//! build in every round.
//!
//! The work is done in [`g3motion_studies::compare`]; this program parses the command line and
//! runs the measurements, the counts and the report in turn.

use anyhow::{Context, Result, anyhow};
use g3motion_studies::args::{Args, workspace};
use g3motion_studies::compare::counts::{self, count_mode, valgrind_counts};
use g3motion_studies::compare::data::unit_samples;
use g3motion_studies::compare::measure::{measure_fixed, measure_size};
use g3motion_studies::compare::report::{Run, plots::plots, report};
use g3motion_studies::compare::settings::{EVAL_SYMBOL, plan, rounds};
use g3motion_studies::compare::{machine, python};
use std::time::Instant;

const USAGE: &str = "compare [OUT_DIR] [--quick] [--venv DIR] [--no-valgrind] [--keep]";

fn main() -> Result<()> {
    // One thread for every g3motion figure (the solver goes to rayon's pool for long motions when
    // it has more than one thread), the counting runs under valgrind included; the all-core
    // figures use a pool of their own (`measure_size`).
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build_global()
        .context("limiting rayon's global pool to one thread")?;
    let argv: Vec<String> = std::env::args().collect();
    if argv.get(1).map(String::as_str) == Some("count") {
        let what = argv.get(2).ok_or_else(|| anyhow!("count WHAT N"))?;
        let n: usize = argv.get(3).ok_or_else(|| anyhow!("count WHAT N"))?.parse()?;
        return count_mode(what, n);
    }
    let args = Args::parse(USAGE, &["--quick", "--no-valgrind", "--keep"])?;
    let (quick, keep) = (args.flag("--quick"), args.flag("--keep"));
    let out = args.out.clone().unwrap_or_else(|| workspace().join("docs"));
    let started = Instant::now();
    std::fs::create_dir_all(&out).with_context(|| format!("{}", out.display()))?;
    let dir = std::env::temp_dir().join(format!("g3motion-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    eprintln!("data in {}", dir.display());
    let py = python::ensure_venv(&args.venv)?;

    eprintln!("[machine] microbenchmarks");
    let id = machine::identity();
    let lim = machine::measure();

    let (sizes, evals, fixed_n) = plan(quick);
    let units = unit_samples(evals);
    let mut results = Vec::new();
    for &k in &sizes {
        results.push(measure_size(k, quick, &dir, &py, evals, &units)?);
    }
    let (fixed, versions) = measure_fixed(&dir, &py, &fixed_n)?;
    let exe = std::env::current_exe()?;
    let op_counts = if !args.flag("--no-valgrind") && counts::available() {
        Some(valgrind_counts(&exe)?)
    } else {
        eprintln!("[valgrind] skipped");
        None
    };
    let mix = counts::disassembly(&exe, EVAL_SYMBOL);
    plots(&out, &results, &fixed, evals, &lim, mix.as_ref())?;
    let run = Run {
        id: &id,
        lim: &lim,
        sizes: &results,
        fixed: &fixed,
        counts: op_counts,
        mix,
        versions: (&versions[0], &versions[1], &versions[2]),
        evals,
        rounds: rounds(quick),
        wall: started.elapsed().as_secs_f64(),
        quick,
    };
    let md = report(&run);
    let doc = out.join("benchmarks.md");
    std::fs::write(&doc, &md).with_context(|| format!("{}", doc.display()))?;
    let raw = serde_json::json!({
        "machine": id, "limits": lim, "sizes": results, "fixed": fixed, "counts": op_counts,
    });
    let raw_path = dir.join("results.json");
    std::fs::write(&raw_path, serde_json::to_vec_pretty(&raw)?)?;
    print!("{md}");
    if keep {
        eprintln!("kept {} (raw results in results.json)", dir.display());
    } else {
        std::fs::remove_dir_all(&dir)?;
    }
    eprintln!("wrote {} and its plots in {} s", doc.display(), started.elapsed().as_secs());
    Ok(())
}
