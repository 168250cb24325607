//! The interpolants users would otherwise pick, on the same keyframes.

use g3motion_solver::quat::{conj, mul};
use glam::DVec4;

/// The C^1 cubic Hermite quaternion spline through `q` with velocities `u` (derivatives with
/// respect to the keyframe parameter `t`), renormalised: on `[t_i, t_{i+1}]` the cubic with the
/// end values and end derivatives, divided by its norm.
pub fn hermite(t: &[f64], q: &[DVec4], u: &[DVec4], s: f64) -> DVec4 {
    let i = segment(t, s);
    let h = t[i + 1] - t[i];
    let x = (s - t[i]) / h;
    let (x2, x3) = (x * x, x * x * x);
    let h00 = 2.0 * x3 - 3.0 * x2 + 1.0;
    let h10 = x3 - 2.0 * x2 + x;
    let h01 = -2.0 * x3 + 3.0 * x2;
    let h11 = x3 - x2;
    (q[i] * h00 + u[i] * (h * h10) + q[i + 1] * h01 + u[i + 1] * (h * h11)).normalize()
}

fn segment(t: &[f64], s: f64) -> usize {
    let n = t.len() - 1;
    t.partition_point(|&x| x <= s).clamp(1, n) - 1
}

/// `exp` of a pure quaternion `(0, v)`.
fn exp(v: DVec4) -> DVec4 {
    let a = glam::DVec3::new(v.y, v.z, v.w);
    let th = a.length();
    if th < 1e-300 {
        return DVec4::new(1.0, 0.0, 0.0, 0.0);
    }
    let k = th.sin() / th;
    DVec4::new(th.cos(), a.x * k, a.y * k, a.z * k)
}

/// `log` of a unit quaternion: a pure quaternion.
fn log(q: DVec4) -> DVec4 {
    let v = glam::DVec3::new(q.y, q.z, q.w);
    let s = v.length();
    if s < 1e-300 {
        return DVec4::ZERO;
    }
    let th = s.atan2(q.x);
    let k = th / s;
    DVec4::new(0.0, v.x * k, v.y * k, v.z * k)
}

fn slerp(a: DVec4, b: DVec4, x: f64) -> DVec4 {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    mul(a, exp(log(mul(conj(a), b)) * x))
}

/// Shoemake's SQUAD through unit quaternions `q` (signs aligned), with the intermediate
/// quaternions `s_i = q_i exp(-(log(q_i^-1 q_{i+1}) + log(q_i^-1 q_{i-1})) / 4)` (end ones
/// `s_0 = q_0`, `s_N = q_N`): `squad(q_i, q_{i+1}, s_i, s_{i+1}; x) =
/// slerp(slerp(q_i, q_{i+1}, x), slerp(s_i, s_{i+1}, x), 2 x (1 - x))`.
pub struct Squad {
    t: Vec<f64>,
    q: Vec<DVec4>,
    s: Vec<DVec4>,
}

impl Squad {
    /// The spline through `q` at parameters `t`.
    pub fn new(t: &[f64], q: &[DVec4]) -> Self {
        let n = q.len();
        let s = (0..n)
            .map(|i| {
                if i == 0 || i + 1 == n {
                    q[i]
                } else {
                    let inv = conj(q[i]);
                    let a = log(mul(inv, q[i + 1]));
                    let b = log(mul(inv, q[i - 1]));
                    mul(q[i], exp((a + b) * -0.25))
                }
            })
            .collect();
        Squad { t: t.to_vec(), q: q.to_vec(), s }
    }

    /// The orientation at parameter `s`.
    pub fn eval(&self, s: f64) -> DVec4 {
        let i = segment(&self.t, s);
        let x = (s - self.t[i]) / (self.t[i + 1] - self.t[i]);
        slerp(slerp(self.q[i], self.q[i + 1], x), slerp(self.s[i], self.s[i + 1], x), 2.0 * x * (1.0 - x))
    }
}
