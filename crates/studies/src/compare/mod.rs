//! The benchmark comparison of `src/bin/compare.rs`: g3motion against scipy's `RotationSpline`
//! and `Slerp` and against the `splines` crate, on the same keyframes, in one run.
//!
//! - [`settings`]: what is measured and how often, and the targets;
//! - [`data`]: the keyframes in the forms each tool takes, g3motion's variants, the exact motion;
//! - [`measure`]: the measurements of every size and of the error against the keyframe count;
//! - [`results`]: what they give, combined over the rounds, and the ratios quoted;
//! - [`report`]: `docs/benchmarks.md`, a section a module, and its plots;
//! - [`mod@format`]: how the report writes numbers;
//! - [`timing`]: repeated timing with `std::time::Instant`, medians;
//! - [`npy`]: the `.npy` files the keyframes, evaluation times and scipy's results travel in;
//! - [`alternatives`]: the `splines` crate's quaternion splines, as measured;
//! - [`python`]: the virtual environment and the run of `tests/bench-compare/scipy_bench.py`;
//! - [`scipy`]: the script's timed cases and what it reports;
//! - [`machine`]: the machine's peak arithmetic and memory throughput (microbenchmarks);
//! - [`counts`]: instruction and operation counts under valgrind, and the arithmetic of the
//!   compiled batch evaluation from objdump.

pub mod alternatives;
pub mod counts;
pub mod data;
pub mod format;
pub mod machine;
pub mod measure;
pub mod npy;
pub mod python;
pub mod report;
pub mod results;
pub mod scipy;
pub mod settings;
pub mod timing;
