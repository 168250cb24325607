//! The Rust alternative measured: the `splines` crate (version 5) on glam's `DQuat` (glam 0.30,
//! the newest glam `splines` supports).
//!
//! `splines` interpolates a `DQuat` *component-wise*, as a vector of R^4 (its `Interpolate`
//! implementation for glam types is the same code for vectors and quaternions): the values it
//! returns are not unit quaternions, so every evaluation here is followed by `normalize()`. Two
//! of its modes are measured, both on the sign-aligned unit quaternions of the keyframes:
//!
//! - **Catmull-Rom** (`Interpolation::CatmullRom`): orientations only, tangents from the
//!   neighbouring keys. `splines` leaves the first and last segment undefined (it needs a key
//!   before and after), so one phantom key is added at each end, extrapolated quadratically
//!   (`t_{-1} = 2 t_0 - t_1`, `q_{-1} = 3 q_0 - 3 q_1 + q_2`, likewise after the last key; linearly
//!   when there are only two keys), which makes the end tangent a second-order difference.
//! - **cubic Hermite with the given velocities** (`Interpolation::StrokeBezier`): the cubic Bézier
//!   with inner control points `q_i + q'_i h_i / 3` and `q_{i+1} - q'_{i+1} h_i / 3`, `q'` the time
//!   derivative of the unit quaternion from the data (the same data g3motion gets as `U_i`).
//!
//! *Build* is making the keys (`Vec<Key>`) from the keyframe arrays and `Spline::from_vec` (which
//! sorts them); *evaluation* is `clamped_sample` (a binary search and the cubic) and the
//! normalisation.

use glam030::DQuat;
use splines::{Interpolation, Key, Spline};

/// Which `splines` mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Catmull-Rom through the orientations.
    CatmullRom,
    /// Cubic Hermite with the given velocities.
    Hermite,
}

impl Mode {
    /// A short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Mode::CatmullRom => "splines Catmull-Rom",
            Mode::Hermite => "splines Hermite (given velocities)",
        }
    }
}

/// The keyframe data in the types `splines` takes: times, unit quaternions and their time
/// derivatives as glam 0.30 `DQuat` (components `x, y, z, w`, `w` scalar).
pub struct Keys {
    /// Times.
    pub t: Vec<f64>,
    /// Orientations.
    pub q: Vec<DQuat>,
    /// Time derivatives of the orientations.
    pub dq: Vec<DQuat>,
}

impl Keys {
    /// From scalar-first quaternions `[q0, q1, q2, q3]` and their derivatives.
    pub fn new(t: &[f64], q: &[[f64; 4]], dq: &[[f64; 4]]) -> Self {
        let conv = |a: &[f64; 4]| DQuat::from_xyzw(a[1], a[2], a[3], a[0]);
        Keys { t: t.to_vec(), q: q.iter().map(conv).collect(), dq: dq.iter().map(conv).collect() }
    }
}

/// A quaternion spline of `splines`, renormalised on evaluation.
pub struct SplinesQuat {
    spline: Spline<f64, DQuat>,
    last: DQuat,
}

impl SplinesQuat {
    /// Builds the spline of `mode` through `keys` (at least two keys).
    pub fn build(keys: &Keys, mode: Mode) -> Self {
        let (t, q) = (&keys.t, &keys.q);
        let n = t.len();
        let mut v = Vec::with_capacity(n + 2);
        match mode {
            Mode::CatmullRom => {
                let extrapolate = |a: DQuat, b: DQuat, c: Option<DQuat>| match c {
                    Some(c) => a * 3.0 - b * 3.0 + c,
                    None => a * 2.0 - b,
                };
                let (first, last) = if n >= 3 {
                    (extrapolate(q[0], q[1], Some(q[2])), extrapolate(q[n - 1], q[n - 2], Some(q[n - 3])))
                } else {
                    (extrapolate(q[0], q[1], None), extrapolate(q[n - 1], q[n - 2], None))
                };
                v.push(Key::new(2.0 * t[0] - t[1], first, Interpolation::CatmullRom));
                v.extend((0..n).map(|i| Key::new(t[i], q[i], Interpolation::CatmullRom)));
                v.push(Key::new(2.0 * t[n - 1] - t[n - 2], last, Interpolation::CatmullRom));
            }
            Mode::Hermite => {
                v.extend((0..n).map(|i| {
                    let h_in = if i > 0 { t[i] - t[i - 1] } else { t[1] - t[0] };
                    let h_out = if i + 1 < n { t[i + 1] - t[i] } else { h_in };
                    let (a, d) = (q[i], keys.dq[i]);
                    Key::new(t[i], a, Interpolation::StrokeBezier(a - d * (h_in / 3.0), a + d * (h_out / 3.0)))
                }));
            }
        }
        SplinesQuat { spline: Spline::from_vec(v), last: q[n - 1] }
    }

    /// The unit quaternion at time `t` (clamped to the keys' range).
    #[inline]
    pub fn eval(&self, t: f64) -> DQuat {
        // `None` only at the very last key for Catmull-Rom (the phantom key follows it).
        self.spline.clamped_sample(t).unwrap_or(self.last).normalize()
    }

    /// Evaluates at every time of `times` into `out`.
    pub fn eval_many(&self, times: &[f64], out: &mut [DQuat]) {
        for (t, o) in times.iter().zip(out.iter_mut()) {
            *o = self.eval(*t);
        }
    }
}

/// The scalar-first quaternion of a glam 0.30 `DQuat`.
pub fn scalar_first(q: DQuat) -> glam::DVec4 {
    glam::DVec4::new(q.w, q.x, q.y, q.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_modes_interpolate_the_keys() {
        let t = [0.0, 0.5, 1.0, 1.5];
        let q: Vec<[f64; 4]> = t
            .iter()
            .map(|&s: &f64| {
                let (sn, cs) = (0.3 * s).sin_cos();
                [cs, sn, 0.0, 0.0]
            })
            .collect();
        let dq: Vec<[f64; 4]> = t
            .iter()
            .map(|&s: &f64| {
                let (sn, cs) = (0.3 * s).sin_cos();
                [-0.3 * sn, 0.3 * cs, 0.0, 0.0]
            })
            .collect();
        let keys = Keys::new(&t, &q, &dq);
        for mode in [Mode::CatmullRom, Mode::Hermite] {
            let s = SplinesQuat::build(&keys, mode);
            for (i, &ti) in t.iter().enumerate() {
                let v = scalar_first(s.eval(ti));
                assert!((v - glam::DVec4::from_array(q[i])).length() < 1e-12, "{mode:?} at {ti}");
            }
            // Between keys, a rotation about x by 0.3 t, to the accuracy of the scheme.
            let v = scalar_first(s.eval(0.75));
            assert!((v.x - (0.225f64).cos()).abs() < 1e-3, "{mode:?}: {v:?}");
        }
    }
}
