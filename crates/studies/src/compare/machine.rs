//! The machine's limits, measured by microbenchmarks: the clock, floating-point throughput
//! (scalar and SIMD, dependent and independent chains, multiply-add and FMA), division and square
//! root throughput, memory bandwidth (read, write, copy) and the latency of random loads.
//!
//! Each figure is the fastest of [`REPEATS`] runs: a peak is what the hardware can do, and the
//! other work on a shared machine only ever slows a run down. The kernels are written with `std::arch`
//! intrinsics so that the compiler does exactly the operations counted (no auto-vectorisation
//! of the "scalar" kernels, no folding); on other architectures only the memory figures are
//! measured.

use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

/// Runs per figure.
pub const REPEATS: usize = 7;

/// The machine as reported by the system.
#[derive(Clone, Debug, Serialize)]
pub struct Identity {
    /// `model name` of `/proc/cpuinfo`.
    pub cpu_model: String,
    /// Logical processors available.
    pub cores: usize,
    /// `cpu MHz` of `/proc/cpuinfo` (the nominal figure in a virtual machine).
    pub mhz: Option<f64>,
    /// The SIMD extensions detected at run time (of those the kernels use).
    pub simd: Vec<&'static str>,
    /// Whether a hypervisor is reported.
    pub hypervisor: bool,
    /// The caches of processor 0 as the system reports them: `(name, bytes)`, e.g. `("L2", 2 MiB)`.
    pub caches: Vec<(String, usize)>,
}

impl Identity {
    /// The size of the unified level-2 cache, if reported.
    pub fn l2_bytes(&self) -> Option<usize> {
        self.caches.iter().find(|c| c.0 == "L2").map(|c| c.1)
    }
}

/// `/sys/devices/system/cpu/cpu0/cache/index*`: level, type and size.
fn caches() -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for i in 0..8 {
        let dir = format!("/sys/devices/system/cpu/cpu0/cache/index{i}");
        let read = |f: &str| std::fs::read_to_string(format!("{dir}/{f}")).map(|s| s.trim().to_string());
        let (Ok(level), Ok(kind), Ok(size)) = (read("level"), read("type"), read("size")) else { break };
        let bytes = match size.strip_suffix('K') {
            Some(k) => k.parse::<usize>().map(|v| v << 10),
            None => match size.strip_suffix('M') {
                Some(m) => m.parse::<usize>().map(|v| v << 20),
                None => size.parse::<usize>(),
            },
        };
        let Ok(bytes) = bytes else { continue };
        let suffix = match kind.as_str() {
            "Data" => "d",
            "Instruction" => "i",
            _ => "",
        };
        out.push((format!("L{level}{suffix}"), bytes));
    }
    out
}

/// Reads `/proc/cpuinfo` and detects features.
pub fn identity() -> Identity {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let field = |name: &str| {
        info.lines()
            .find(|l| l.split(':').next().is_some_and(|k| k.trim() == name))
            .and_then(|l| l.split_once(':'))
            .map(|(_, v)| v.trim().to_string())
    };
    let flags = field("flags").unwrap_or_default();
    Identity {
        cpu_model: field("model name").unwrap_or_else(|| "unknown".into()),
        cores: std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        mhz: field("cpu MHz").and_then(|v| v.parse().ok()),
        simd: detected_simd(),
        hypervisor: flags.split_whitespace().any(|f| f == "hypervisor"),
        caches: caches(),
    }
}

#[cfg(target_arch = "x86_64")]
fn detected_simd() -> Vec<&'static str> {
    let mut v = vec!["sse2"];
    if is_x86_feature_detected!("avx") {
        v.push("avx");
    }
    if is_x86_feature_detected!("avx2") {
        v.push("avx2");
    }
    if is_x86_feature_detected!("fma") {
        v.push("fma");
    }
    if is_x86_feature_detected!("avx512f") {
        v.push("avx512f");
    }
    v
}

#[cfg(not(target_arch = "x86_64"))]
fn detected_simd() -> Vec<&'static str> {
    Vec::new()
}

/// One arithmetic figure.
#[derive(Clone, Debug, Serialize)]
pub struct Arith {
    /// What the kernel does.
    pub name: String,
    /// Floating-point operations per second, in units of 1e9 (a multiply-add counts 2, an FMA 2,
    /// a division or square root 1).
    pub gflops: f64,
    /// Nanoseconds per instruction (per vector instruction for SIMD), per chain: the latency for
    /// a dependent chain, the reciprocal throughput for independent ones.
    pub ns_per_instruction: f64,
}

/// Everything measured.
#[derive(Clone, Debug, Serialize)]
pub struct Limits {
    /// The clock in GHz, from a dependent chain of integer multiplications (three cycles each).
    pub clock_ghz: Option<f64>,
    /// Arithmetic kernels.
    pub arith: Vec<Arith>,
    /// Streaming read (a sum), GB/s.
    pub read_gbs: f64,
    /// Streaming write (`fill`), GB/s.
    pub write_gbs: f64,
    /// Copy (`copy_from_slice`), GB/s counting the bytes read plus the bytes written.
    pub copy_gbs: f64,
    /// The size of the arrays streamed, bytes.
    pub stream_bytes: usize,
    /// Nanoseconds per dependent load at a random place of a large array.
    pub random_load_ns: f64,
    /// The size of that array, bytes.
    pub random_bytes: usize,
}

impl Limits {
    /// The figure named `name`, if measured.
    pub fn get(&self, name: &str) -> Option<&Arith> {
        self.arith.iter().find(|a| a.name == name)
    }
}

/// The fastest of `REPEATS` runs of `f` (after one warm-up run), seconds.
fn fastest_secs<R>(mut f: impl FnMut() -> R) -> f64 {
    black_box(f());
    let mut v: Vec<f64> = (0..REPEATS)
        .map(|_| {
            let t0 = Instant::now();
            black_box(f());
            t0.elapsed().as_secs_f64()
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[0]
}

/// Names of the arithmetic kernels (the report refers to them).
pub mod names {
    /// Scalar `mulsd`+`addsd`, one dependent chain.
    pub const SCALAR_MUL_ADD_LATENCY: &str = "scalar mul+add, dependent (SSE2)";
    /// Scalar `mulsd`+`addsd`, independent chains.
    pub const SCALAR_MUL_ADD: &str = "scalar mul+add, independent (SSE2)";
    /// Packed 2-wide `mulpd`+`addpd`.
    pub const SSE2_MUL_ADD: &str = "2-wide mul+add, independent (SSE2)";
    /// Scalar FMA.
    pub const SCALAR_FMA: &str = "scalar FMA, independent (FMA3)";
    /// 4-wide FMA.
    pub const AVX2_FMA: &str = "4-wide FMA, independent (AVX2+FMA)";
    /// 8-wide FMA.
    pub const AVX512_FMA: &str = "8-wide FMA, independent (AVX-512)";
    /// Scalar division, independent.
    pub const SCALAR_DIV: &str = "scalar division, independent (SSE2)";
    /// Scalar division, dependent.
    pub const SCALAR_DIV_LATENCY: &str = "scalar division, dependent (SSE2)";
    /// Packed 2-wide division.
    pub const SSE2_DIV: &str = "2-wide division, independent (SSE2)";
    /// Packed 4-wide division.
    pub const AVX_DIV: &str = "4-wide division, independent (AVX)";
    /// Scalar square root.
    pub const SCALAR_SQRT: &str = "scalar square root, independent (SSE2)";
}

/// Measures everything (a few seconds).
pub fn measure() -> Limits {
    let mut arith = Vec::new();
    let clock_ghz = arch::measure(&mut arith);
    let (read_gbs, write_gbs, copy_gbs, stream_bytes) = bandwidth();
    let (random_load_ns, random_bytes) = random_latency();
    Limits { clock_ghz, arith, read_gbs, write_gbs, copy_gbs, stream_bytes, random_load_ns, random_bytes }
}

/// Streaming bandwidth over arrays of 256 MiB.
fn bandwidth() -> (f64, f64, f64, usize) {
    let n = 1usize << 25;
    let src: Vec<f64> = (0..n).map(|i| (i % 1000) as f64).collect();
    let mut dst = vec![0.0f64; n];
    let bytes = (8 * n) as f64;
    let read = fastest_secs(|| {
        let mut acc = [0.0f64; 8];
        for c in src.chunks_exact(8) {
            for k in 0..8 {
                acc[k] += c[k];
            }
        }
        acc.iter().sum::<f64>()
    });
    let mut x = 0.0;
    let write = fastest_secs(|| {
        x += 1.0;
        dst.fill(black_box(x));
        dst[n / 2]
    });
    let copy = fastest_secs(|| {
        dst.copy_from_slice(black_box(&src));
        dst[n / 3]
    });
    (bytes / read / 1e9, bytes / write / 1e9, 2.0 * bytes / copy / 1e9, 8 * n)
}

/// Dependent loads along one random cycle through an array of 128 MiB (Sattolo's shuffle).
fn random_latency() -> (f64, usize) {
    let n = 1usize << 25;
    let mut next: Vec<u32> = (0..n as u32).collect();
    let mut rng = super::timing::Uniform::new(12345);
    for i in (1..n).rev() {
        let j = (rng.next_u64() % i as u64) as usize;
        next.swap(i, j);
    }
    let steps = 1usize << 22;
    let secs = fastest_secs(|| {
        let mut p = black_box(0u32);
        for _ in 0..steps {
            p = next[p as usize];
        }
        p
    });
    (secs / steps as f64 * 1e9, 4 * n)
}

#[cfg(target_arch = "x86_64")]
mod arch {
    use super::{Arith, fastest_secs, names};
    use std::arch::x86_64::*;
    use std::hint::black_box;

    /// Chains per independent kernel: more than latency times ports of any current core.
    const CHAINS: usize = 12;
    /// `x <- a x + b` converges to 1 and never leaves the normal range.
    const A: f64 = 0.999_999_999;
    const B: f64 = 1e-9;

    fn push(out: &mut Vec<Arith>, name: &str, flops_per_instr: f64, instrs: f64, secs: f64) {
        out.push(Arith {
            name: name.to_string(),
            gflops: flops_per_instr * instrs / secs / 1e9,
            ns_per_instruction: secs / instrs * 1e9,
        });
    }

    pub fn measure(out: &mut Vec<Arith>) -> Option<f64> {
        let n: u64 = 20_000_000;
        let nf = n as f64;
        let c = CHAINS as f64;
        // Clock: dependent integer multiplications, 3 cycles each on every x86 core of the last
        // fifteen years (additions are no measure: recent cores execute `add reg, imm` chains at
        // rename, several per cycle).
        let clock = {
            let iters = 3_000_000u64;
            let s = fastest_secs(|| imul_chain(iters));
            Some(3.0 * 100.0 * iters as f64 / s / 1e9)
        };
        // A multiply and an add per step (2 flops, 2 instructions). SAFETY (every `unsafe` of the
        // SSE2 kernels): SSE2 is part of the x86_64 baseline.
        push(
            out,
            names::SCALAR_MUL_ADD_LATENCY,
            1.0,
            2.0 * nf / 4.0,
            fastest_secs(|| unsafe { mul_add_sd_chain(n / 4) }),
        );
        push(out, names::SCALAR_MUL_ADD, 1.0, 2.0 * nf * c, fastest_secs(|| unsafe { mul_add_sd(n) }));
        push(out, names::SSE2_MUL_ADD, 2.0, 2.0 * nf * c, fastest_secs(|| unsafe { mul_add_pd(n) }));
        let nd = n / 10;
        let ndf = nd as f64;
        push(out, names::SCALAR_DIV, 1.0, ndf * c, fastest_secs(|| unsafe { div_sd(nd) }));
        push(out, names::SCALAR_DIV_LATENCY, 1.0, ndf, fastest_secs(|| unsafe { div_sd_chain(nd) }));
        push(out, names::SSE2_DIV, 2.0, ndf * c, fastest_secs(|| unsafe { div_pd(nd) }));
        push(out, names::SCALAR_SQRT, 1.0, ndf * c, fastest_secs(|| unsafe { sqrt_sd(nd) }));
        if is_x86_feature_detected!("fma") {
            // SAFETY: the CPU supports FMA (checked above).
            push(out, names::SCALAR_FMA, 2.0, nf * c, fastest_secs(|| unsafe { fma_sd(n) }));
        }
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            // SAFETY: the CPU supports AVX2 and FMA (checked above).
            push(out, names::AVX2_FMA, 8.0, nf * c, fastest_secs(|| unsafe { fma_256(n) }));
        }
        if is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX (checked above).
            push(out, names::AVX_DIV, 4.0, ndf * c, fastest_secs(|| unsafe { div_256(nd) }));
        }
        if is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked above).
            push(out, names::AVX512_FMA, 16.0, nf * c, fastest_secs(|| unsafe { fma_512(n) }));
        }
        clock
    }

    fn imul_chain(iters: u64) -> u64 {
        let mut x: u64 = black_box(3);
        let y: u64 = black_box(1);
        for _ in 0..iters {
            // SAFETY: register arithmetic only.
            unsafe {
                std::arch::asm!(".rept 100", "imul {x}, {y}", ".endr", x = inout(reg) x, y = in(reg) y, options(nomem, nostack));
            }
        }
        x
    }

    #[target_feature(enable = "sse2")]
    fn mul_add_sd_chain(n: u64) -> f64 {
        let (a, b) = (_mm_set_sd(black_box(A)), _mm_set_sd(black_box(B)));
        let mut x = _mm_set_sd(black_box(1.0));
        for _ in 0..n {
            x = _mm_add_sd(_mm_mul_sd(x, a), b);
        }
        _mm_cvtsd_f64(x)
    }

    #[target_feature(enable = "sse2")]
    fn mul_add_sd(n: u64) -> f64 {
        let (a, b) = (_mm_set_sd(black_box(A)), _mm_set_sd(black_box(B)));
        let mut x = [_mm_set_sd(black_box(1.0)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm_add_sd(_mm_mul_sd(*v, a), b);
            }
        }
        x.iter().map(|v| _mm_cvtsd_f64(*v)).sum()
    }

    #[target_feature(enable = "sse2")]
    fn mul_add_pd(n: u64) -> f64 {
        let (a, b) = (_mm_set1_pd(black_box(A)), _mm_set1_pd(black_box(B)));
        let mut x = [_mm_set1_pd(black_box(1.0)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm_add_pd(_mm_mul_pd(*v, a), b);
            }
        }
        x.iter().map(|v| _mm_cvtsd_f64(*v)).sum()
    }

    #[target_feature(enable = "sse2")]
    fn div_sd(n: u64) -> f64 {
        // x <- c / x alternates between x and c / x.
        let c = _mm_set_sd(black_box(2.3));
        let mut x = [_mm_set_sd(black_box(1.7)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm_div_sd(c, *v);
            }
        }
        x.iter().map(|v| _mm_cvtsd_f64(*v)).sum()
    }

    #[target_feature(enable = "sse2")]
    fn div_sd_chain(n: u64) -> f64 {
        let c = _mm_set_sd(black_box(2.3));
        let mut x = _mm_set_sd(black_box(1.7));
        for _ in 0..n {
            x = _mm_div_sd(c, x);
        }
        _mm_cvtsd_f64(x)
    }

    #[target_feature(enable = "sse2")]
    fn div_pd(n: u64) -> f64 {
        let c = _mm_set1_pd(black_box(2.3));
        let mut x = [_mm_set1_pd(black_box(1.7)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm_div_pd(c, *v);
            }
        }
        x.iter().map(|v| _mm_cvtsd_f64(*v)).sum()
    }

    #[target_feature(enable = "sse2")]
    fn sqrt_sd(n: u64) -> f64 {
        // x <- sqrt(x) tends to 1, a normal number throughout.
        let one = _mm_set_sd(black_box(1.0));
        let mut x = [_mm_set_sd(black_box(2.7)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm_sqrt_sd(one, *v);
            }
        }
        x.iter().map(|v| _mm_cvtsd_f64(*v)).sum()
    }

    #[target_feature(enable = "fma")]
    fn fma_sd(n: u64) -> f64 {
        let (a, b) = (_mm_set_sd(black_box(A)), _mm_set_sd(black_box(B)));
        let mut x = [_mm_set_sd(black_box(1.0)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm_fmadd_sd(*v, a, b);
            }
        }
        x.iter().map(|v| _mm_cvtsd_f64(*v)).sum()
    }

    #[target_feature(enable = "avx2,fma")]
    fn fma_256(n: u64) -> f64 {
        let (a, b) = (_mm256_set1_pd(black_box(A)), _mm256_set1_pd(black_box(B)));
        let mut x = [_mm256_set1_pd(black_box(1.0)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm256_fmadd_pd(*v, a, b);
            }
        }
        x.iter().map(|v| _mm256_cvtsd_f64(*v)).sum()
    }

    #[target_feature(enable = "avx")]
    fn div_256(n: u64) -> f64 {
        let c = _mm256_set1_pd(black_box(2.3));
        let mut x = [_mm256_set1_pd(black_box(1.7)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm256_div_pd(c, *v);
            }
        }
        x.iter().map(|v| _mm256_cvtsd_f64(*v)).sum()
    }

    #[target_feature(enable = "avx512f")]
    fn fma_512(n: u64) -> f64 {
        let (a, b) = (_mm512_set1_pd(black_box(A)), _mm512_set1_pd(black_box(B)));
        let mut x = [_mm512_set1_pd(black_box(1.0)); CHAINS];
        for _ in 0..n {
            for v in &mut x {
                *v = _mm512_fmadd_pd(*v, a, b);
            }
        }
        x.iter().map(|v| _mm512_reduce_add_pd(*v)).sum()
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod arch {
    use super::Arith;

    pub fn measure(_out: &mut Vec<Arith>) -> Option<f64> {
        None
    }
}
