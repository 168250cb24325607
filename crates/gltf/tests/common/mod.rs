//! Helpers shared by the integration tests: test motions and an independent dense check.

#![allow(dead_code)]

use g3motion_gltf::{DQuat, DVec3, Key, Pose, PoseSource};

/// Rotation taking `a` to `b`, its angle in radians, insensitive to sign.
pub fn angle_between(a: DQuat, b: DQuat) -> f64 {
    // Half-chord form (acos is inaccurate near 1): the 4-D angle φ between ±a and b is
    // 2·atan2(|a − b|, |a + b|), and the rotation angle is 2φ.
    let s = if a.dot(b) < 0.0 { -1.0 } else { 1.0 };
    4.0 * (a - b * s).length().atan2((a + b * s).length())
}

pub fn key_rotation(k: &Key) -> DQuat {
    let [x, y, z, w] = k.rotation_xyzw.map(f64::from);
    DQuat::from_xyzw(x, y, z, w)
}

pub fn key_translation(k: &Key) -> DVec3 {
    DVec3::from_array(k.translation.map(f64::from))
}

/// glTF LINEAR for rotations, written independently of the crate: `a · (a⁻¹ b)^u` along the
/// shorter arc.
pub fn slerp_ref(a: DQuat, b: DQuat, u: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    let rel = a.conjugate() * b;
    let (axis, angle) = rel.to_axis_angle();
    if angle.abs() < 1e-15 {
        return a;
    }
    (a * DQuat::from_axis_angle(axis, angle * u)).normalize()
}

/// What a viewer shows at file time `t`: slerp/lerp between the keys around `t`, clamped at the
/// ends.
pub fn played_pose(keys: &[Key], t: f64) -> (DQuat, DVec3) {
    let i = keys.partition_point(|k| f64::from(k.time) <= t);
    if i == 0 {
        return (key_rotation(&keys[0]), key_translation(&keys[0]));
    }
    if i == keys.len() {
        let k = &keys[keys.len() - 1];
        return (key_rotation(k), key_translation(k));
    }
    let (a, b) = (&keys[i - 1], &keys[i]);
    let (ta, tb) = (f64::from(a.time), f64::from(b.time));
    let u = (t - ta) / (tb - ta);
    (slerp_ref(key_rotation(a), key_rotation(b), u), key_translation(a).lerp(key_translation(b), u))
}

/// Largest rotation (rad) and position (m) error of playing `keys` against `source`, over `n`
/// evenly spaced times of the source's range; `offset` is added to file times to get source times.
pub fn dense_error(source: &dyn PoseSource, keys: &[Key], n: usize, offset: f64) -> (f64, f64) {
    let (t0, t1) = source.time_range();
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..n {
        let t = t0 + (t1 - t0) * i as f64 / (n - 1) as f64;
        let exact = source.pose(t);
        let (q, p) = played_pose(keys, t - offset);
        worst.0 = worst.0.max(angle_between(q, exact.rotation));
        worst.1 = worst.1.max(p.distance(exact.translation));
    }
    worst
}

/// Wraps a source and returns its quaternions canonicalised to w ≥ 0, so that consecutive
/// samples may differ in sign: the exporter must make them continuous.
pub struct Canonical<S>(pub S);

impl<S: PoseSource> PoseSource for Canonical<S> {
    fn time_range(&self) -> (f64, f64) {
        self.0.time_range()
    }
    fn keyframe_times(&self) -> Vec<f64> {
        self.0.keyframe_times()
    }
    fn pose(&self, t: f64) -> Pose {
        let p = self.0.pose(t);
        Pose { rotation: if p.rotation.w < 0.0 { -p.rotation } else { p.rotation }, ..p }
    }
    fn scene_size(&self) -> f64 {
        self.0.scene_size()
    }
}

/// A motion given by closures, for error cases.
pub struct FnSource<F: Fn(f64) -> Pose> {
    pub range: (f64, f64),
    pub keyframes: Vec<f64>,
    pub size: f64,
    pub pose: F,
}

impl<F: Fn(f64) -> Pose> PoseSource for FnSource<F> {
    fn time_range(&self) -> (f64, f64) {
        self.range
    }
    fn keyframe_times(&self) -> Vec<f64> {
        self.keyframes.clone()
    }
    fn pose(&self, t: f64) -> Pose {
        (self.pose)(t)
    }
    fn scene_size(&self) -> f64 {
        self.size
    }
}
