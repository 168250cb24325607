//! Repeated timing inside the process, in the manner of criterion: one untimed warm-up call, then
//! `repeats` samples, each calling the routine often enough to last at least [`MIN_SAMPLE`]
//! seconds; the figure quoted is the median per call ([`median`], the one the whole harness uses).

use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

/// The shortest sample, in seconds: fast routines are called repeatedly within one sample.
pub const MIN_SAMPLE: f64 = 0.02;

/// Seconds per call.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Timing {
    /// The median over the samples.
    pub median: f64,
    /// The fastest sample.
    pub min: f64,
    /// The slowest sample.
    pub max: f64,
    /// The number of samples.
    pub repeats: usize,
    /// Calls per sample.
    pub inner: usize,
}

impl Timing {
    /// From per-call sample times.
    pub fn from_samples(mut samples: Vec<f64>, inner: usize) -> Self {
        let n = samples.len();
        if n == 0 {
            return Timing::default();
        }
        let median = median(&mut samples);
        Timing { median, min: samples[0], max: samples[n - 1], repeats: n, inner }
    }
}

/// The median of `v`, which it leaves sorted: the middle value, or the mean of the two middle
/// values for an even count; NaN for none.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// Times `f`; its results are kept until the sample's clock has stopped (freeing is not timed).
pub fn time<R>(repeats: usize, mut f: impl FnMut() -> R) -> Timing {
    time_batched(repeats, || (), |()| f())
}

/// Times `f` on inputs made by `setup`, which is not timed.
pub fn time_batched<S, R>(repeats: usize, mut setup: impl FnMut() -> S, mut f: impl FnMut(S) -> R) -> Timing {
    let input = setup();
    let t0 = Instant::now();
    let r = black_box(f(black_box(input)));
    let first = t0.elapsed().as_secs_f64();
    drop(r);
    let inner = if first < MIN_SAMPLE { (MIN_SAMPLE / first.max(1e-9)) as usize + 1 } else { 1 };
    let mut samples = Vec::with_capacity(repeats);
    for _ in 0..repeats {
        let inputs: Vec<S> = (0..inner).map(|_| setup()).collect();
        let mut kept = Vec::with_capacity(inner);
        let t0 = Instant::now();
        for input in inputs {
            kept.push(black_box(f(black_box(input))));
        }
        let dt = t0.elapsed().as_secs_f64();
        drop(kept);
        samples.push(dt / inner as f64);
    }
    Timing::from_samples(samples, inner)
}

/// A routine for [`interleaved`]: called with a count `n`, it runs its work `n` times and returns
/// the seconds that took (results kept until the clock has stopped).
pub type Routine<'a> = Box<dyn FnMut(usize) -> f64 + 'a>;

/// Makes a [`Routine`] of `f`.
pub fn routine<'a, R: 'a>(mut f: impl FnMut() -> R + 'a) -> Routine<'a> {
    Box::new(move |n| {
        let mut kept = Vec::with_capacity(n);
        let t0 = Instant::now();
        for _ in 0..n {
            kept.push(black_box(f()));
        }
        let dt = t0.elapsed().as_secs_f64();
        drop(kept);
        dt
    })
}

/// Makes a [`Routine`] of `f` on inputs made by `setup` before the clock starts.
pub fn routine_batched<'a, S: 'a, R: 'a>(
    mut setup: impl FnMut() -> S + 'a,
    mut f: impl FnMut(S) -> R + 'a,
) -> Routine<'a> {
    Box::new(move |n| {
        let inputs: Vec<S> = (0..n).map(|_| setup()).collect();
        let mut kept = Vec::with_capacity(n);
        let t0 = Instant::now();
        for input in inputs {
            kept.push(black_box(f(black_box(input))));
        }
        let dt = t0.elapsed().as_secs_f64();
        drop(kept);
        dt
    })
}

/// Times several routines in turn, one sample of each per repetition, so that all of them see the
/// machine in the same state: after one warm-up call each, `repeats` rounds of one sample per
/// routine (each sample lasting at least [`MIN_SAMPLE`]).
pub fn interleaved(repeats: usize, routines: &mut [Routine]) -> Vec<Timing> {
    let inner: Vec<usize> = routines
        .iter_mut()
        .map(|r| {
            let first = r(1);
            if first < MIN_SAMPLE { (MIN_SAMPLE / first.max(1e-9)) as usize + 1 } else { 1 }
        })
        .collect();
    let mut samples = vec![Vec::with_capacity(repeats); routines.len()];
    for _ in 0..repeats {
        for (i, r) in routines.iter_mut().enumerate() {
            samples[i].push(r(inner[i]) / inner[i] as f64);
        }
    }
    samples.into_iter().zip(inner).map(|(s, n)| Timing::from_samples(s, n)).collect()
}

/// A reproducible stream of uniform numbers in `[0, 1)` (splitmix64).
pub struct Uniform(u64);

impl Uniform {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Uniform(seed)
    }

    /// The next number.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(Timing::from_samples(vec![3.0, 1.0, 2.0], 1).median, 2.0);
        assert_eq!(Timing::from_samples(vec![4.0, 1.0, 2.0, 3.0], 1).median, 2.5);
        assert!(median(&mut []).is_nan());
    }

    #[test]
    fn interleaved_times_every_routine() {
        let mut calls = [0usize; 2];
        {
            let (a, b) = calls.split_at_mut(1);
            let mut rs: Vec<Routine> = vec![routine(|| a[0] += 1), routine(|| b[0] += 1)];
            let t = interleaved(3, &mut rs);
            assert_eq!(t.len(), 2);
            assert!(t.iter().all(|x| x.repeats == 3 && x.median >= 0.0));
        }
        assert!(calls.iter().all(|&c| c >= 4));
    }

    #[test]
    fn uniform_numbers_are_in_range() {
        let mut u = Uniform::new(7);
        assert!((0..1000).map(|_| u.next_f64()).all(|x| (0.0..1.0).contains(&x)));
    }
}
