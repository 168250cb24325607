//! Orientation as the user edits it: the stored quaternion (scalar first, as in the paper),
//! axis–angle and Euler angles.
//!
//! **Euler convention:** intrinsic Z–Y'–X'' (yaw about z, then pitch about the new y, then roll
//! about the newest x), i.e. `R = Rz(yaw) · Ry(pitch) · Rx(roll)`, glam's `EulerRot::ZYX`;
//! angles in degrees. The world is z-up, right-handed.

use glam::{DQuat, DVec3, EulerRot};

/// glam's `DQuat` of a scalar-first quaternion, normalised.
pub fn to_dquat(q: [f64; 4]) -> Option<DQuat> {
    let v = DQuat::from_xyzw(q[1], q[2], q[3], q[0]);
    let n = v.length();
    (n > 0.0 && n.is_finite()).then(|| v / n)
}

/// The scalar-first quaternion of a `DQuat`, on the same side (sign) as `like`.
pub fn from_dquat(q: DQuat, like: [f64; 4]) -> [f64; 4] {
    let v = [q.w, q.x, q.y, q.z];
    let dot: f64 = v.iter().zip(&like).map(|(a, b)| a * b).sum();
    if dot < 0.0 { v.map(|x| -x) } else { v }
}

/// Axis (unit) and angle in degrees, `0 <= angle <= 180` after sign alignment is not forced:
/// the angle is that of the stored quaternion, in `[0, 360)`.
pub fn axis_angle(q: [f64; 4]) -> ([f64; 3], f64) {
    let Some(d) = to_dquat(q) else { return ([0.0, 0.0, 1.0], 0.0) };
    let (axis, angle) = d.to_axis_angle();
    let axis = if axis.is_finite() && axis.length() > 0.5 { axis } else { DVec3::Z };
    (axis.to_array(), angle.to_degrees())
}

/// The quaternion of an axis and an angle in degrees, on the side of `like`.
///
/// # Errors
/// When the axis is zero.
pub fn from_axis_angle(axis: [f64; 3], degrees: f64, like: [f64; 4]) -> Result<[f64; 4], String> {
    let a = DVec3::from_array(axis);
    let n = a.length();
    if !(n > 0.0 && n.is_finite()) {
        return Err("the rotation axis must be a non-zero vector".into());
    }
    Ok(from_dquat(DQuat::from_axis_angle(a / n, degrees.to_radians()), like))
}

/// Yaw, pitch, roll in degrees (intrinsic Z–Y'–X'').
pub fn euler(q: [f64; 4]) -> [f64; 3] {
    let Some(d) = to_dquat(q) else { return [0.0; 3] };
    let (z, y, x) = d.to_euler(EulerRot::ZYX);
    [z.to_degrees(), y.to_degrees(), x.to_degrees()]
}

/// The quaternion of yaw, pitch, roll in degrees, on the side of `like`.
pub fn from_euler(e: [f64; 3], like: [f64; 4]) -> [f64; 4] {
    let d = DQuat::from_euler(EulerRot::ZYX, e[0].to_radians(), e[1].to_radians(), e[2].to_radians());
    from_dquat(d, like)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 4], b: [f64; 4]) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9)
    }

    #[test]
    fn round_trips() {
        let q = [0.4364357804719848, 0.0, 0.8728715609439696, 0.2182178902359924];
        let (axis, angle) = axis_angle(q);
        assert!(close(from_axis_angle(axis, angle, q).unwrap(), q));
        assert!(close(from_euler(euler(q), q), q));
        assert!(from_axis_angle([0.0; 3], 10.0, q).is_err());
    }

    #[test]
    fn euler_is_z_then_y_then_x() {
        // Yaw 90 deg: x goes to y.
        let q = from_euler([90.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]);
        let r = to_dquat(q).unwrap() * DVec3::X;
        assert!((r - DVec3::Y).length() < 1e-12);
    }
}
