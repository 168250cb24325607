//! The benchmark comparison of `src/bin/compare.rs`: g3motion against scipy's `RotationSpline`
//! and `Slerp` and against the `splines` crate, on the same keyframes, in one run.
//!
//! - [`timing`]: repeated timing with `std::time::Instant`, medians;
//! - [`npy`]: the `.npy` files the keyframes, evaluation times and scipy's results travel in;
//! - [`alternatives`]: the `splines` crate's quaternion splines, as measured;
//! - [`python`]: the virtual environment and the run of `tests/bench-compare/scipy_bench.py`;
//! - [`machine`]: the machine's peak arithmetic and memory throughput (microbenchmarks);
//! - [`counts`]: instruction and operation counts under valgrind.

pub mod alternatives;
pub mod counts;
pub mod machine;
pub mod npy;
pub mod python;
pub mod timing;
