//! Section 5 as data: Theorem 1 and Theorem 2 per segment, and the admissible regions of
//! Theorem 2 in the plane of two `beta` coefficients (Fig. 1 of the paper), ready to plot.
//!
//! With `alpha` (7) of segment `l` and the shorthands of Theorem 2,
//! `a1 = 3/4 alpha_{1,2}^2 |alpha_{0,3}|`, `a2 = sign(alpha_{0,3}) alpha_{1,0} / alpha_{1,2}`,
//! `a3 = sign(alpha_{1,2}) alpha_{0,1} / alpha_{0,3}`,
//! `a4 = 3 alpha_{0,3} / alpha_{1,2} (alpha_{1,0} + alpha_{1,2} alpha_{0,2})`, Theorem 2 asks
//! - (26), right end: `a1 + a2 beta_{1,2} < sign(alpha_{0,3}) beta_{1,0}`;
//! - (27), left end: `sign(alpha_{1,2}) beta_{0,1} < a3 beta_{0,3}` and `beta_{0,3} < a4`.
//!
//! At an interior knot `l` the quaternion `U_l^[3]` enters (26) of segment `l` and (27) of
//! segment `l + 1`; in the coordinates `(b1, b3) = (beta^{l+1}_{0,1}, beta^{l+1}_{0,3})` these are
//! the three half-planes (31), (32). (The other two coordinates `beta^{l+1}_{0,0}`,
//! `beta^{l+1}_{0,2}` do not enter: the first and third columns of `C` (29) are unit vectors.)
//! Every region here is a list of half-planes `n . x < offset` with the equation each comes from.

use crate::frame::Frame;
use arrayvec::ArrayVec;
use glam::DVec4;
use serde::Serialize;

/// The shorthands `hat alpha_1 .. hat alpha_4` of Theorem 2 for one segment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Hats {
    /// `3/4 alpha_{1,2}^2 |alpha_{0,3}|`.
    pub a1: f64,
    /// `sign(alpha_{0,3}) alpha_{1,0} / alpha_{1,2}`.
    pub a2: f64,
    /// `sign(alpha_{1,2}) alpha_{0,1} / alpha_{0,3}`.
    pub a3: f64,
    /// `3 alpha_{0,3} / alpha_{1,2} (alpha_{1,0} + alpha_{1,2} alpha_{0,2})`.
    pub a4: f64,
}

impl Hats {
    /// The shorthands from `alpha[j][i]` of (7).
    pub fn new(alpha: &[[f64; 4]; 2]) -> Self {
        let [_, a01, a02, a03] = alpha[0];
        let [a10, _, a12, _] = alpha[1];
        Hats {
            a1: 0.75 * a12 * a12 * a03.abs(),
            a2: a03.signum() * a10 / a12,
            a3: a12.signum() * a01 / a03,
            a4: 3.0 * a03 / a12 * (a10 + a12 * a02),
        }
    }
}

/// A half-plane `normal . x < offset` of a coefficient plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HalfPlane {
    /// The normal (not normalised), pointing out of the admissible side.
    pub normal: [f64; 2],
    /// The offset.
    pub offset: f64,
    /// The inequality of the paper it encodes, e.g. `"(27)"`, `"(32), second"`.
    pub equation: &'static str,
}

impl HalfPlane {
    /// Whether `x` lies strictly on the admissible side.
    pub fn contains(&self, x: [f64; 2]) -> bool {
        self.value(x) < 0.0
    }
    /// `normal . x - offset` (negative inside).
    pub fn value(&self, x: [f64; 2]) -> f64 {
        self.normal[0] * x[0] + self.normal[1] * x[1] - self.offset
    }
    /// The signed distance of `x` to the boundary (negative inside).
    pub fn distance(&self, x: [f64; 2]) -> f64 {
        self.value(x) / (self.normal[0].hypot(self.normal[1]))
    }
}

/// Which knot a region belongs to, which decides the plane it lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum KnotKind {
    /// Knot 0: `(beta^1_{0,1}, beta^1_{0,3})`, bounded by (27).
    First,
    /// Knot `0 < l < N`: `(beta^{l+1}_{0,1}, beta^{l+1}_{0,3})`, bounded by (31) and (32).
    Interior,
    /// Knot `N`: `(beta^N_{1,0}, beta^N_{1,2})`, bounded by (26).
    Last,
}

impl KnotKind {
    /// The plane of knot `k` of this kind: the segment `l` whose frame `(Q_{l-1}, Q_l, U_{l-1},
    /// U_l)` of (6) gives the coordinates of `U_k^[3]`, and which two of its four coordinates are
    /// the plane's axes — `(beta^1_{0,1}, beta^1_{0,3})` at the first knot, `(beta^{k+1}_{0,1},
    /// beta^{k+1}_{0,3})` at an interior one, `(beta^N_{1,0}, beta^N_{1,2})` at the last.
    pub fn plane(self, k: usize) -> (usize, [usize; 2]) {
        match self {
            KnotKind::First => (1, [1, 3]),
            KnotKind::Interior => (k + 1, [1, 3]),
            KnotKind::Last => (k, [0, 2]),
        }
    }
}

/// The bounding inequalities of a region: at most three ((31) and both of (32)), inline (Algorithm
/// 1 makes one region per knot).
pub type HalfPlanes = ArrayVec<HalfPlane, 3>;

/// The admissible region of Theorem 2 at one knot (Fig. 1).
///
/// Serialised with the names of its axes ([`KnotRegion::axes`]) after `kind`, as the field they
/// were: `{"knot", "kind", "axes", "half_planes", "vertex", "direction", "sigma", "condition_37",
/// "current", "current_admissible"}` (docs/file-formats.md).
#[derive(Clone, Debug, PartialEq)]
pub struct KnotRegion {
    /// The knot (keyframe index).
    pub knot: usize,
    /// Which plane.
    pub kind: KnotKind,
    /// Every bounding inequality.
    pub half_planes: HalfPlanes,
    /// The corner of the region that Algorithm 1 measures from: the intersection of the two
    /// binding lines (first and interior knots), or the foot point on the ordinate line (last).
    pub vertex: Option<[f64; 2]>,
    /// The unit direction from `vertex` along which Algorithm 1 places its point: the angle
    /// bisector of the region (first and interior knots) or the inward normal of (26) (last).
    pub direction: Option<[f64; 2]>,
    /// `(sigma_1, sigma_2)` of (34), (35) at an interior knot.
    pub sigma: Option<(f64, f64)>,
    /// Condition (37) `sigma_1 = sigma_2` at an interior knot.
    pub condition_37: Option<bool>,
    /// The coordinates of the data's current `U^[3]` at this knot in this plane.
    pub current: [f64; 2],
    /// Whether the current point satisfies every inequality.
    pub current_admissible: bool,
}

impl Serialize for KnotRegion {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut s = serializer.serialize_struct("KnotRegion", 10)?;
        s.serialize_field("knot", &self.knot)?;
        s.serialize_field("kind", &self.kind)?;
        s.serialize_field("axes", &self.axes())?;
        s.serialize_field("half_planes", &self.half_planes)?;
        s.serialize_field("vertex", &self.vertex)?;
        s.serialize_field("direction", &self.direction)?;
        s.serialize_field("sigma", &self.sigma)?;
        s.serialize_field("condition_37", &self.condition_37)?;
        s.serialize_field("current", &self.current)?;
        s.serialize_field("current_admissible", &self.current_admissible)?;
        s.end()
    }
}

impl KnotRegion {
    /// Names of the two axes of the region's plane ([`KnotKind::plane`]), e.g. `["beta^2_0,1",
    /// "beta^2_0,3"]` at interior knot 1. Made on demand (for plots and files): Algorithm 1 makes
    /// a region per knot and reads no name.
    pub fn axes(&self) -> [String; 2] {
        let k = self.knot;
        match self.kind {
            KnotKind::First => ["beta^1_0,1".into(), "beta^1_0,3".into()],
            KnotKind::Interior => [format!("beta^{}_0,1", k + 1), format!("beta^{}_0,3", k + 1)],
            KnotKind::Last => [format!("beta^{k}_1,0"), format!("beta^{k}_1,2")],
        }
    }

    /// Whether `x` satisfies every inequality.
    pub fn contains(&self, x: [f64; 2]) -> bool {
        self.half_planes.iter().all(|h| h.contains(x))
    }
    /// The inequalities `x` violates.
    pub fn violated(&self, x: [f64; 2]) -> Vec<&'static str> {
        self.half_planes.iter().filter(|h| !h.contains(x)).map(|h| h.equation).collect()
    }
    /// The point of the region, shrunk by `margin` (every boundary moved inwards by that
    /// distance), nearest to `x`: `x` itself when it is inside, otherwise its projection on one
    /// boundary line or the corner of two. `None` when the shrunk region is empty.
    pub fn nearest_inside(&self, x: [f64; 2], margin: f64) -> Option<[f64; 2]> {
        let shrunk: Vec<HalfPlane> = self
            .half_planes
            .iter()
            .map(|h| HalfPlane { offset: h.offset - margin * h.normal[0].hypot(h.normal[1]), ..*h })
            .collect();
        let inside = |p: [f64; 2]| {
            shrunk
                .iter()
                .all(|h| h.value(p) <= 1e-12 * (1.0 + p[0].abs() + p[1].abs()) * h.normal[0].hypot(h.normal[1]))
        };
        if inside(x) {
            return Some(x);
        }
        let mut best: Option<([f64; 2], f64)> = None;
        let mut consider = |p: [f64; 2]| {
            if p[0].is_finite() && p[1].is_finite() && inside(p) {
                let d = (p[0] - x[0]).hypot(p[1] - x[1]);
                if best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((p, d));
                }
            }
        };
        for h in &shrunk {
            let nn = h.normal[0] * h.normal[0] + h.normal[1] * h.normal[1];
            let t = h.value(x) / nn;
            consider([x[0] - t * h.normal[0], x[1] - t * h.normal[1]]);
        }
        for (i, a) in shrunk.iter().enumerate() {
            for b in &shrunk[i + 1..] {
                let det = a.normal[0] * b.normal[1] - a.normal[1] * b.normal[0];
                if det != 0.0 {
                    consider([
                        (a.offset * b.normal[1] - a.normal[1] * b.offset) / det,
                        (a.normal[0] * b.offset - a.offset * b.normal[0]) / det,
                    ]);
                }
            }
        }
        best.map(|(p, _)| p)
    }

    /// The `U^[3]` at this knot (in the scale of the prepared data `q`, `u`) whose plane
    /// coordinates are `point`, its other two coordinates those of `u3`: the inverse of
    /// [`KnotRegion::current`]. `None` where the frame (6) is singular.
    pub fn u3_for(&self, point: [f64; 2], q: &[DVec4], u: &[DVec4], u3: DVec4) -> Option<DVec4> {
        let (l, idx) = self.kind.plane(self.knot);
        let cols = [q[l - 1], q[l], u[l - 1], u[l]];
        let frame = Frame::<f64>::new(cols.map(|v| v.to_array())).ok()?;
        let mut b = frame.coords(&u3.to_array()).0;
        b[idx[0]] = point[0];
        b[idx[1]] = point[1];
        let v: DVec4 = cols.iter().zip(b).map(|(c, x)| *c * x).sum();
        v.is_finite().then_some(v)
    }

    /// The point of Algorithm 1 at distance `gamma` from the vertex along the direction.
    pub fn point_at(&self, gamma: f64) -> Option<[f64; 2]> {
        let (v, d) = (self.vertex?, self.direction?);
        Some([v[0] + gamma * d[0], v[1] + gamma * d[1]])
    }
}

/// The wedge `{ n1 . x < o1 } and { x_2 < o2 }` bounded by a non-horizontal line and a horizontal
/// line: its vertex and the unit bisector of its interior angle.
fn wedge(n1: [f64; 2], o1: f64, o2: f64) -> Option<([f64; 2], [f64; 2])> {
    if n1[0] == 0.0 || !n1[0].is_finite() || !n1[1].is_finite() || !o1.is_finite() || !o2.is_finite() {
        return None;
    }
    let vertex = [(o1 - n1[1] * o2) / n1[0], o2];
    // Along the first line, the way that goes down (into x_2 < o2).
    let mut d1 = [-n1[1], n1[0]];
    if d1[1] > 0.0 {
        d1 = [-d1[0], -d1[1]];
    }
    let l1 = d1[0].hypot(d1[1]);
    // Along the horizontal line, the way into n1 . x < o1.
    let d2 = if n1[0] > 0.0 { [-1.0, 0.0] } else { [1.0, 0.0] };
    let b = [d1[0] / l1 + d2[0], d1[1] / l1 + d2[1]];
    let lb = b[0].hypot(b[1]);
    if lb == 0.0 || !lb.is_finite() {
        return None;
    }
    Some((vertex, [b[0] / lb, b[1] / lb]))
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The region of (27) at knot 0 from `alpha^1`, with the current `(beta^1_{0,1}, beta^1_{0,3})`.
pub fn first_knot(alpha: &[[f64; 4]; 2], current: [f64; 2]) -> KnotRegion {
    let h = Hats::new(alpha);
    let s12 = sign(alpha[1][2]);
    let a = HalfPlane { normal: [s12, -h.a3], offset: 0.0, equation: "(27), first" };
    let b = HalfPlane { normal: [0.0, 1.0], offset: h.a4, equation: "(27), second" };
    let w = wedge(a.normal, a.offset, b.offset);
    let half_planes = HalfPlanes::from_iter([a, b]);
    let current_admissible = half_planes.iter().all(|p| p.contains(current));
    KnotRegion {
        knot: 0,
        kind: KnotKind::First,
        half_planes,
        vertex: w.map(|w| w.0),
        direction: w.map(|w| w.1),
        sigma: None,
        condition_37: None,
        current,
        current_admissible,
    }
}

/// The matrix `C` of (29) between segments `l` and `l + 1`: the columns 2 and 4 that matter,
/// the coordinates of `Q_{l+1}` and `U_{l+1}` in the frame of segment `l`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct KnotTransfer {
    /// `(c_{1,2}, c_{2,2}, c_{3,2}, c_{4,2})`.
    pub c2: [f64; 4],
    /// `(c_{1,4}, c_{2,4}, c_{3,4}, c_{4,4})`.
    pub c4: [f64; 4],
}

impl KnotTransfer {
    /// From the frame of segment `l` and the data of keyframe `l + 1`.
    pub fn new(frame_l: &Frame<f64>, q_next: DVec4, u_next: DVec4) -> Self {
        // Both in one pass: `coords_many` gives each what `coords` would, to the bit.
        let [(c2, _), (c4, _)] = frame_l.coords_many(&[q_next.to_array(), u_next.to_array()]);
        KnotTransfer { c2, c4 }
    }
    /// `c_{1,4} c_{3,2} - c_{1,2} c_{3,4}`, whose sign enters `sigma_1`; non-zero by (6).
    pub fn det(&self) -> f64 {
        self.c4[0] * self.c2[2] - self.c2[0] * self.c4[2]
    }
    /// `C x` for the coordinates `x` in the frame of segment `l + 1`: the same quaternion in the
    /// frame of segment `l` (29), (30). Columns 1 and 3 of `C` are `e_2` and `e_4`.
    pub fn apply(&self, x: [f64; 4]) -> [f64; 4] {
        [
            x[1] * self.c2[0] + x[3] * self.c4[0],
            x[0] + x[1] * self.c2[1] + x[3] * self.c4[1],
            x[1] * self.c2[2] + x[3] * self.c4[2],
            x[2] + x[1] * self.c2[3] + x[3] * self.c4[3],
        ]
    }
}

/// `sigma_1` of (34) and `sigma_2` of (35) at the knot between segments `l` (`alpha_l`) and
/// `l + 1` (`alpha_next`).
pub fn sigmas(alpha_l: &[[f64; 4]; 2], alpha_next: &[[f64; 4]; 2], c: &KnotTransfer) -> (f64, f64) {
    let s1 = sign(alpha_l[0][3]) * sign(alpha_l[1][2]) * sign(c.det());
    let s2 = sign(alpha_next[0][3]) * sign(alpha_next[1][2]);
    (s1, s2)
}

/// The region of (31), (32) at interior knot `l`, in the plane `(beta^{l+1}_{0,1}, beta^{l+1}_{0,3})`.
pub fn interior_knot(
    knot: usize,
    alpha_l: &[[f64; 4]; 2],
    alpha_next: &[[f64; 4]; 2],
    c: &KnotTransfer,
    current: [f64; 2],
) -> KnotRegion {
    let hl = Hats::new(alpha_l);
    let hn = Hats::new(alpha_next);
    let s03 = sign(alpha_l[0][3]);
    let (c12, c32, c14, c34) = (c.c2[0], c.c2[2], c.c4[0], c.c4[2]);
    // (31): a1 + a2 (c32 b1 + c34 b3) < s03 (c12 b1 + c14 b3)
    let p31 =
        HalfPlane { normal: [hl.a2 * c32 - s03 * c12, hl.a2 * c34 - s03 * c14], offset: -hl.a1, equation: "(31)" };
    let s12 = sign(alpha_next[1][2]);
    let p32a =
        HalfPlane { normal: [s12, -s12 * alpha_next[0][1] / alpha_next[0][3]], offset: 0.0, equation: "(32), first" };
    let p32b = HalfPlane { normal: [0.0, 1.0], offset: hn.a4, equation: "(32), second" };
    let (s1, s2) = sigmas(alpha_l, alpha_next, c);
    // (31) and the first of (32) are parallel; with normals pointing the same way only the
    // tighter one binds, with opposite normals the region between them is empty (36).
    let n31 = p31.normal[0].hypot(p31.normal[1]);
    let n32 = p32a.normal[0].hypot(p32a.normal[1]);
    let same = p31.normal[0] * p32a.normal[0] + p31.normal[1] * p32a.normal[1] > 0.0;
    let binding = if !same {
        None
    } else if p31.offset / n31 <= p32a.offset / n32 {
        Some(p31)
    } else {
        Some(p32a)
    };
    let w = binding.and_then(|b| wedge(b.normal, b.offset, p32b.offset));
    let half_planes = HalfPlanes::from([p31, p32a, p32b]);
    let current_admissible = half_planes.iter().all(|p| p.contains(current));
    KnotRegion {
        knot,
        kind: KnotKind::Interior,
        half_planes,
        vertex: w.map(|w| w.0),
        direction: w.map(|w| w.1),
        sigma: Some((s1, s2)),
        condition_37: Some(s1 == s2),
        current,
        current_admissible,
    }
}

/// The region of (26) at the last knot `N`, in the plane `(beta^N_{1,0}, beta^N_{1,2})`.
///
/// Line 13 of Algorithm 1: the foot point is the intersection of the line of (26) with the
/// ordinate line `beta^N_{1,0} = 0` (with the abscissa `beta^N_{1,2} = 0` when the line is
/// parallel to the ordinate, `alpha_{1,0} = 0`); the direction is the unit normal of the line
/// into the admissible side.
pub fn last_knot(knot: usize, alpha: &[[f64; 4]; 2], current: [f64; 2]) -> KnotRegion {
    let h = Hats::new(alpha);
    let s03 = sign(alpha[0][3]);
    // a1 + a2 b12 < s03 b10  <=>  -s03 b10 + a2 b12 < -a1
    let p = HalfPlane { normal: [-s03, h.a2], offset: -h.a1, equation: "(26)" };
    let foot = if h.a2 != 0.0 && h.a2.is_finite() { Some([0.0, -h.a1 / h.a2]) } else { Some([s03 * h.a1, 0.0]) };
    let nl = p.normal[0].hypot(p.normal[1]);
    let direction = if nl > 0.0 && nl.is_finite() { Some([-p.normal[0] / nl, -p.normal[1] / nl]) } else { None };
    let current_admissible = p.contains(current);
    KnotRegion {
        knot,
        kind: KnotKind::Last,
        half_planes: HalfPlanes::from_iter([p]),
        vertex: foot.filter(|f| f[0].is_finite() && f[1].is_finite()),
        direction,
        sigma: None,
        condition_37: None,
        current,
        current_admissible,
    }
}

/// Theorem 1 and Theorem 2 for one segment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TheoremChecks {
    /// Assumption (6) holds (the frame is invertible in working precision).
    pub assumption_6: bool,
    /// `alpha_{0,3} != 0` and `alpha_{1,2} != 0` (28).
    pub condition_28: bool,
    /// Theorem 1: a root `u > 0` of (21) with `V(u) > 0` exists.
    pub theorem_1: bool,
    /// (26) holds.
    pub inequality_26: bool,
    /// Both inequalities of (27) hold.
    pub inequality_27: bool,
    /// Theorem 2's hypotheses: (6), (28), (26) and (27); they imply Theorem 1.
    pub theorem_2: bool,
}

impl TheoremChecks {
    /// The hypotheses of Theorem 2 that fail, by equation: `"(28)"`, `"(26)"`, `"(27)"`.
    pub fn violated(&self) -> Vec<&'static str> {
        [(self.condition_28, "(28)"), (self.inequality_26, "(26)"), (self.inequality_27, "(27)")]
            .into_iter()
            .filter(|(ok, _)| !ok)
            .map(|(_, e)| e)
            .collect()
    }

    /// The checks from the segment's `alpha`, `beta` and whether it has a candidate.
    pub fn new(alpha: &[[f64; 4]; 2], beta: &[[f64; 4]; 2], has_candidate: bool) -> Self {
        let c28 = alpha[0][3] != 0.0 && alpha[1][2] != 0.0;
        let h = Hats::new(alpha);
        let i26 = h.a1 + h.a2 * beta[1][2] < sign(alpha[0][3]) * beta[1][0];
        let i27 = sign(alpha[1][2]) * beta[0][1] < h.a3 * beta[0][3] && beta[0][3] < h.a4;
        TheoremChecks {
            assumption_6: true,
            condition_28: c28,
            theorem_1: has_candidate,
            inequality_26: c28 && i26,
            inequality_27: c28 && i27,
            theorem_2: c28 && i26 && i27,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wedge_bisector_points_inside() {
        // x < 0 and y < 1: vertex (0, 1), bisector (-1, -1)/sqrt 2.
        let (v, d) = wedge([1.0, 0.0], 0.0, 1.0).unwrap();
        assert_eq!(v, [0.0, 1.0]);
        assert!((d[0] + 0.5f64.sqrt()).abs() < 1e-15 && (d[1] + 0.5f64.sqrt()).abs() < 1e-15);
        // A slanted line x - y < 0 with y < 2.
        let (v, d) = wedge([1.0, -1.0], 0.0, 2.0).unwrap();
        assert_eq!(v, [2.0, 2.0]);
        let p = [v[0] + d[0], v[1] + d[1]];
        assert!(p[0] - p[1] < 0.0 && p[1] < 2.0);
    }
}
