//! One animation channel read and checked (`Track::read`, crate-private) and evaluated at any
//! time (`Track::vec3`, `Track::rotation`) by glTF's interpolation rules (glTF 2.0, Appendix C),
//! and the quaternion angles ([`arc`], [`rotation_angle`]) that measure them:
//!
//! * `STEP`: the value of the last key at or before `t`;
//! * `LINEAR`: `lerp` for translations and scales; for rotations `slerp` along the shorter arc
//!   (the neighbour's sign is flipped when the dot product is negative), as viewers do;
//! * `CUBICSPLINE`: the cubic Hermite spline of the keys' in-tangent/value/out-tangent triples,
//!   `p(s) = (2s³−3s²+1) v_k + Δ(s³−2s²+s) b_k + (−2s³+3s²) v_{k+1} + Δ(s³−s²) a_{k+1}` with
//!   `Δ = t_{k+1} − t_k`, `s = (t − t_k)/Δ`, `b_k` the out-tangent of key `k` and `a_{k+1}` the
//!   in-tangent of key `k+1`; rotations are normalised after interpolation.
//!
//! Before the first key and after the last the first or last value holds.

use glam::{DQuat, DVec3};
use gltf_json as json;
use json::animation::{Interpolation, Property};
use json::validation::Checked;

use super::container::Asset;
use super::{ChannelRef, ImportError};
use std::path::Path;

/// What a channel animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Target {
    Translation,
    Rotation,
    Scale,
}

impl Target {
    fn components(self) -> usize {
        if self == Target::Rotation { 4 } else { 3 }
    }
}

/// A channel's keys, checked: at least one key, strictly increasing finite times, finite values,
/// non-zero rotations (unit for STEP and LINEAR).
#[derive(Clone, Debug)]
pub(crate) struct Track {
    pub target: Target,
    pub node: usize,
    interpolation: Interpolation,
    pub times: Vec<f64>,
    /// Key values, `components` numbers each (rotations `xyzw` as in the file).
    values: Vec<[f64; 4]>,
    /// CUBICSPLINE only: in- and out-tangents per key.
    tangents: Vec<([f64; 4], [f64; 4])>,
}

/// A rotation value as a glam quaternion (`xyzw`, as glTF stores it).
fn quat(v: [f64; 4]) -> DQuat {
    DQuat::from_xyzw(v[0], v[1], v[2], v[3])
}

/// The angle between unit quaternions `a` and `b` as vectors of R^4 (half the rotation angle
/// between them), `2 atan2(|b − a|, |b + a|)`: accurate also for nearly equal quaternions, where
/// `acos` of the dot product loses half the digits.
pub fn arc(a: DQuat, b: DQuat) -> f64 {
    2.0 * (b - a).length().atan2((b + a).length())
}

/// Slerp from `a` to `b` (unit) along the shorter arc:
/// `(sin((1−s)φ) a + sin(sφ) b) / sin φ` with `φ` = [`arc`]`(a, ±b)`.
pub(crate) fn slerp(a: DQuat, b: DQuat, s: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    let phi = arc(a, b);
    if phi < 1e-9 {
        return (a * (1.0 - s) + b * s).normalize();
    }
    let w = phi.sin();
    (a * (((1.0 - s) * phi).sin() / w) + b * ((s * phi).sin() / w)).normalize()
}

/// The rotation angle between unit quaternions, radians, in `[0, π]`: twice the [`arc`] between
/// `a` and the nearer of `±b`.
pub fn rotation_angle(a: DQuat, b: DQuat) -> f64 {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    2.0 * arc(a, b)
}

fn interpolation_name(i: Interpolation) -> &'static str {
    match i {
        Interpolation::Linear => "LINEAR",
        Interpolation::Step => "STEP",
        Interpolation::CubicSpline => "CUBICSPLINE",
    }
}

impl Track {
    /// Reads channel `channel` of animation `animation`; `None` for channels that do not move a
    /// node rigidly (morph weights) or target no valid node.
    pub(crate) fn read(
        path: &Path,
        asset: &Asset,
        animation: usize,
        channel: usize,
    ) -> Result<Option<Track>, ImportError> {
        let root = &asset.root;
        let Some(anim) = root.animations.get(animation) else { return Ok(None) };
        let Some(ch) = anim.channels.get(channel) else { return Ok(None) };
        let target = match ch.target.path {
            Checked::Valid(Property::Translation) => Target::Translation,
            Checked::Valid(Property::Rotation) => Target::Rotation,
            Checked::Valid(Property::Scale) => Target::Scale,
            _ => return Ok(None),
        };
        let node = ch.target.node.value();
        let cref = Box::new(ChannelRef {
            animation: super::animation_name(root, animation),
            channel,
            property: match target {
                Target::Translation => "translation",
                Target::Rotation => "rotation",
                Target::Scale => "scale",
            },
            node: super::node_name(root, node),
        });
        let p = || path.to_path_buf();
        let accessor_err = |which, accessor, reason| ImportError::Accessor {
            path: p(),
            channel: cref.clone(),
            which,
            accessor,
            reason,
        };
        let sampler = anim.samplers.get(ch.sampler.value()).ok_or_else(|| {
            accessor_err("sampler", ch.sampler.value(), "the channel's sampler does not exist".into())
        })?;
        let Checked::Valid(interpolation) = sampler.interpolation else {
            return Err(accessor_err("sampler", ch.sampler.value(), "unknown interpolation".into()));
        };
        let (ia, oa) = (sampler.input.value(), sampler.output.value());
        let times = super::accessor::read(asset, ia, 1, false).map_err(|r| accessor_err("input", ia, r))?;
        let n = target.components();
        let flat = super::accessor::read(asset, oa, n, target == Target::Rotation)
            .map_err(|r| accessor_err("output", oa, r))?;
        let outputs = flat.len() / n;
        let per_key = if interpolation == Interpolation::CubicSpline { 3 } else { 1 };
        if outputs != per_key * times.len() || times.is_empty() {
            return Err(ImportError::MismatchedLengths {
                path: p(),
                channel: cref,
                interpolation: interpolation_name(interpolation),
                inputs: times.len(),
                outputs,
                expected: per_key * times.len(),
            });
        }
        for (i, &t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(ImportError::NonFinite {
                    path: p(),
                    channel: cref,
                    what: "time",
                    index: i,
                    value: t.to_string(),
                });
            }
            if i > 0 && !(t > times[i - 1]) {
                return Err(ImportError::TimesNotIncreasing {
                    path: p(),
                    channel: cref,
                    index: i,
                    previous: times[i - 1],
                    time: t,
                });
            }
        }
        let element = |j: usize| {
            let mut v = [0.0; 4];
            v[..n].copy_from_slice(&flat[j * n..(j + 1) * n]);
            v
        };
        let mut values = Vec::with_capacity(times.len());
        let mut tangents = Vec::new();
        for k in 0..times.len() {
            let parts: [(&'static str, usize); 3] = if per_key == 3 {
                [("in-tangent", 3 * k), ("value", 3 * k + 1), ("out-tangent", 3 * k + 2)]
            } else {
                [("value", k), ("value", k), ("value", k)]
            };
            for (what, j) in parts {
                let v = element(j);
                if v.iter().any(|x| !x.is_finite()) {
                    return Err(ImportError::NonFinite {
                        path: p(),
                        channel: cref,
                        what,
                        index: k,
                        value: format!("{:?}", &v[..n]),
                    });
                }
            }
            let mut v = element(parts[1].1);
            if target == Target::Rotation {
                let len = quat(v).length();
                if !(len > 1e-6) {
                    return Err(ImportError::ZeroQuaternion { path: p(), channel: cref, index: k });
                }
                if per_key == 1 {
                    v = v.map(|c| c / len);
                }
            }
            values.push(v);
            if per_key == 3 {
                tangents.push((element(parts[0].1), element(parts[2].1)));
            }
        }
        Ok(Some(Track { target, node, interpolation, times, values, tangents }))
    }

    /// The key interval of `t`: `Ok((k, s))` with `t_k ≤ t < t_{k+1}`, `s` in `[0, 1)`;
    /// `Err(k)` outside the keys, where key `k` (the first or the last) holds.
    fn locate(&self, t: f64) -> Result<(usize, f64), usize> {
        let n = self.times.len();
        if n == 1 || !(t > self.times[0]) {
            return Err(0);
        }
        if !(t < self.times[n - 1]) {
            return Err(n - 1);
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        Ok((k, (t - self.times[k]) / (self.times[k + 1] - self.times[k])))
    }

    /// The cubic Hermite value of component vectors at `s` in interval `k`.
    fn hermite(&self, k: usize, s: f64) -> [f64; 4] {
        let dt = self.times[k + 1] - self.times[k];
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) = (2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2);
        let (v0, b0) = (self.values[k], self.tangents[k].1);
        let (v1, a1) = (self.values[k + 1], self.tangents[k + 1].0);
        std::array::from_fn(|c| h00 * v0[c] + dt * h10 * b0[c] + h01 * v1[c] + dt * h11 * a1[c])
    }

    /// Whether the sampler is `CUBICSPLINE`.
    pub(crate) fn is_cubic(&self) -> bool {
        self.interpolation == Interpolation::CubicSpline
    }

    /// `"LINEAR"`, `"STEP"` or `"CUBICSPLINE"`.
    pub(crate) fn interpolation_name(&self) -> &'static str {
        interpolation_name(self.interpolation)
    }

    /// A translation or scale at time `t`.
    pub(crate) fn vec3(&self, t: f64) -> DVec3 {
        let v = match self.locate(t) {
            Err(k) => self.values[k],
            Ok((k, s)) => match self.interpolation {
                Interpolation::Step => self.values[k],
                Interpolation::Linear => {
                    let (a, b) = (self.values[k], self.values[k + 1]);
                    std::array::from_fn(|c| a[c] + (b[c] - a[c]) * s)
                }
                Interpolation::CubicSpline => self.hermite(k, s),
            },
        };
        DVec3::new(v[0], v[1], v[2])
    }

    /// A rotation at time `t` (unit).
    pub(crate) fn rotation(&self, t: f64) -> DQuat {
        match self.locate(t) {
            Err(k) => quat(self.values[k]).normalize(),
            Ok((k, s)) => match self.interpolation {
                Interpolation::Step => quat(self.values[k]),
                Interpolation::Linear => slerp(quat(self.values[k]), quat(self.values[k + 1]), s),
                Interpolation::CubicSpline => {
                    let q = quat(self.hermite(k, s));
                    // A Hermite curve through unit values can pass near zero only with wild
                    // tangents; fall back to the nearer key's value there.
                    if q.length() > 1e-9 {
                        q.normalize()
                    } else {
                        quat(self.values[if s < 0.5 { k } else { k + 1 }]).normalize()
                    }
                }
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slerp_halves_the_angle_and_takes_the_shorter_arc() {
        let a = DQuat::IDENTITY;
        let b = DQuat::from_rotation_z(1.0);
        let m = slerp(a, b, 0.5);
        assert!(rotation_angle(m, DQuat::from_rotation_z(0.5)) < 1e-15);
        let m = slerp(a, -b, 0.25);
        assert!(rotation_angle(m, DQuat::from_rotation_z(0.25)) < 1e-15);
        let tiny = DQuat::from_rotation_x(1e-12);
        assert!(rotation_angle(slerp(a, tiny, 0.5), DQuat::from_rotation_x(5e-13)) < 1e-20);
        assert!((rotation_angle(a, DQuat::from_rotation_y(1e-7)) - 1e-7).abs() < 1e-20);
    }
}
