//! Knots of the motion inside keyframe intervals: where the spline estimator's fit has a knot
//! at an interval's midpoint ([`crate::spline_estimator::data_with_inner_knots`]), the motion
//! gets one there too, so that each half is the spline's own quartic (solved by the linear
//! construction with `lambda = 0`, [`crate::special::solve_linear`]) and the two halves meet
//! C^3 in the spline's parameter, hence G^3.
//!
//! An inner knot is a knot of the construction like any other ([`Prepared`] holds it among the
//! keyframes' data, with [`Prepared::inner`] set), with two differences: its orientation datum
//! `Q` is the spline's value `p(m)`, not a unit quaternion (the segments on both sides then
//! reproduce `p` exactly; a unit `Q` would need `p / |p(m)|`, which is not the neighbouring
//! segments' quartic), and nothing in it is the user's: its data count as given to Algorithm 1
//! and to the repair, which leave them as they are. [`Prepared::keyframe_knot`] maps the
//! project's keyframes to their knots.

use crate::prepare::{Prepared, Source, Sources};
use crate::spline_estimator::InnerKnot;

impl Prepared {
    /// Inserts `inner` (increasing, from the estimator) where both ends of the interval keep the
    /// spline's data ([`Prepared::spline`]), no reparameterisation is fixed there, and the
    /// interval's data are general ([`crate::special::is_general`]). Elsewhere the inner knot is
    /// dropped: the interval's keyframes were given other data after the fit, or the segment is
    /// planar or constant, whose constructions take any data of their kind (a turn about one
    /// axis stays one segment).
    pub(crate) fn insert_inner_knots(&mut self, inner: &[InnerKnot]) {
        let keep: Vec<&InnerKnot> = inner
            .iter()
            .filter(|k| {
                let l = k.interval;
                k.forced
                    || self.spline[l - 1]
                        && self.spline[l]
                        && self.phi[l - 1].is_none()
                        && crate::special::is_general(&self.segment_data(l))
            })
            .collect();
        if keep.is_empty() {
            return;
        }
        let n1 = self.len();
        let total = n1 + keep.len();
        let mut out = Prepared {
            times: Vec::with_capacity(total),
            param: Vec::with_capacity(total),
            q: Vec::with_capacity(total),
            u: Vec::with_capacity(total),
            u2: Vec::with_capacity(total),
            u3: Vec::with_capacity(total),
            c: Vec::with_capacity(total),
            f: Vec::with_capacity(total),
            f2: Vec::with_capacity(total),
            f3: Vec::with_capacity(total),
            flipped: Vec::with_capacity(total),
            input_norm: Vec::with_capacity(total),
            sources: Vec::with_capacity(total),
            algorithm1: self.algorithm1.take(),
            u2_input: Vec::with_capacity(total),
            u3_input: Vec::with_capacity(total),
            sources_input: Vec::with_capacity(total),
            u3_given: Vec::with_capacity(total),
            spline: Vec::with_capacity(total),
            phi: Vec::with_capacity(total - 1),
            options: self.options,
            keyframe_knot: Vec::with_capacity(n1),
            inner: Vec::with_capacity(total),
        };
        let estimated = Sources {
            u: Source::Estimated,
            u2: Source::Estimated,
            u3: Source::Estimated,
            f: Source::Estimated,
            f2: Source::Estimated,
            f3: Source::Estimated,
        };
        let mut next = keep.iter().peekable();
        for i in 0..n1 {
            let mut split = false;
            while let Some(k) = next.next_if(|k| k.interval == i) {
                split = true;
                let (p0, p1) = (self.param[i - 1], self.param[i]);
                let s = (k.param - p0) / (p1 - p0);
                out.times.push(self.times[i - 1] + (self.times[i] - self.times[i - 1]) * s);
                out.param.push(k.param);
                out.q.push(k.q[0]);
                out.u.push(k.q[1]);
                out.u2.push(k.q[2]);
                out.u3.push(k.q[3]);
                out.c.push(k.c[0]);
                out.f.push(k.c[1]);
                out.f2.push(k.c[2]);
                out.f3.push(k.c[3]);
                out.flipped.push(false);
                out.input_norm.push(k.q[0].length());
                out.sources.push(estimated);
                out.u2_input.push(k.q[2]);
                out.u3_input.push(k.q[3]);
                out.sources_input.push(estimated);
                out.u3_given.push(true);
                out.spline.push(true);
                out.inner.push(true);
                out.phi.push(None);
            }
            if split {
                out.phi.push(None);
            } else if i > 0 {
                out.phi.push(self.phi[i - 1]);
            }
            out.keyframe_knot.push(out.q.len());
            out.times.push(self.times[i]);
            out.param.push(self.param[i]);
            out.q.push(self.q[i]);
            out.u.push(self.u[i]);
            out.u2.push(self.u2[i]);
            out.u3.push(self.u3[i]);
            out.c.push(self.c[i]);
            out.f.push(self.f[i]);
            out.f2.push(self.f2[i]);
            out.f3.push(self.f3[i]);
            out.flipped.push(self.flipped[i]);
            out.input_norm.push(self.input_norm[i]);
            out.sources.push(self.sources[i]);
            out.u2_input.push(self.u2_input[i]);
            out.u3_input.push(self.u3_input[i]);
            out.sources_input.push(self.sources_input[i]);
            out.u3_given.push(self.u3_given[i]);
            out.spline.push(self.spline[i]);
            out.inner.push(false);
        }
        *self = out;
    }

    /// The playback times of the project's keyframes (at their knots).
    pub fn keyframe_times(&self) -> Vec<f64> {
        self.keyframe_knot.iter().map(|&k| self.times[k]).collect()
    }

    /// The number of the project's keyframes (the knots without the inner ones).
    pub fn keyframe_count(&self) -> usize {
        self.keyframe_knot.len()
    }

    /// The keyframe interval (1-based: between keyframes `l - 1` and `l`) that segment `s` of
    /// the motion lies in.
    pub fn interval_of(&self, s: usize) -> usize {
        self.keyframe_knot.partition_point(|&k| k < s)
    }

    /// The motion's segments in keyframe interval `l` (1-based), first to last (two where the
    /// interval has an inner knot).
    pub fn segments_of(&self, l: usize) -> core::ops::RangeInclusive<usize> {
        self.keyframe_knot[l - 1] + 1..=self.keyframe_knot[l]
    }
}
