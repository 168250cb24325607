//! # g3motion-solver
//!
//! The construction of G^3 rational spline motions of degree eight of K. Ferjančič, M. Krajnc and
//! V. Vitrih, *Construction of G^3 rational motion of degree eight* (cited below as "the paper";
//! equation numbers are the paper's). Every point of the moving body travels along a rational
//! spline curve of degree 8 whose segments join with G^3 continuity: the orientation of each
//! segment is a quartic quaternion polynomial found in closed form from one quartic equation
//! (21), and the centre follows `c = w / ||q||^2` with `w` of degree 7 from (4).
//!
//! ## Conventions (stated once, kept everywhere)
//! - **Quaternions are scalar first**, `[q0, q1, q2, q3]` as in the paper. In memory a quaternion
//!   is a [`glam::DVec4`] whose `x, y, z, w` hold `q0, q1, q2, q3` (so `x` is the scalar part),
//!   and it is treated as a vector of R^4 (dot products, Bézier control points). Conversion to
//!   [`glam::DQuat`] (whose `w` is the scalar) happens only through [`quat::to_dquat`] and
//!   [`quat::from_dquat`]; glTF's `xyzw` order exists only in the exporter.
//! - The rotation of a quaternion is the kinematical mapping `chi` of Section 2
//!   ([`quat::rotation_matrix`]), valid for any non-zero quaternion.
//! - Keyframes are numbered `0..=N`, segments `1..=N`: segment `l` joins keyframes `l - 1` and
//!   `l`, as in the paper. Each segment is parameterised over `[0, 1]`; the spline over `[0, N]`.
//! - Bézier control points are in the Bernstein basis on `[0, 1]`.
//!
//! ## Accuracy
//! Every solved segment can be checked against the defining conditions (3) (see the tests). The
//! closed form is evaluated in `f64` with error bounds and, where they cannot certify the result,
//! again in double-double arithmetic: see [`segment`].

// Numeric kernels index small fixed arrays by the paper's subscripts; loops over indices read
// like the formulas they implement.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is deliberate throughout: it is true for NaN, so invalid values fail the checks.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod algorithm1;
pub mod arc_length;
pub mod banded;
pub mod bezier;
pub mod bound;
pub mod csv_poses;
pub mod ddouble;
pub mod estimate;
pub mod examples;
pub mod frame;
pub mod inner_knots;
pub mod json;
pub mod logmap;
pub mod motion;
pub mod near_planar;
pub mod orientation_rests;
pub mod poly;
pub mod pose_kernel;
pub mod prepare;
pub mod project;
pub mod quartic_spline;
pub mod quat;
pub mod real;
pub mod regions;
pub mod repair;
pub mod samples;
pub mod segment;
pub mod solution;
pub mod special;
pub mod spline;
pub mod spline_estimator;
pub mod subspace;
pub mod thinning;
pub mod timing;
pub mod trajectory;
pub mod translation;

pub use motion::{Motion, Pose, PoseVelocity};
pub use project::{Estimator, InputError, Keyframe, Project, ProjectError};
pub use segment::{Candidate, Precision, RootChoice, SegmentAnalysis, SegmentData, SegmentFailure, solve_segment};
pub use solution::Solution;
