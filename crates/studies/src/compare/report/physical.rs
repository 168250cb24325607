//! The report's physical limit: the machine's measured peaks, the evaluation's operations per
//! pose (read from the compiled code) and its lower bounds, and the solve's work per segment.

use super::Run;
use crate::compare::counts::Disassembly;
use crate::compare::data::Variant;
use crate::compare::format::*;
use crate::compare::machine::{self, Limits, names};
use crate::compare::settings::*;
use g3motion_solver::motion::MotionSegment;
use g3motion_solver::pose_kernel::PoseKernel;
use g3motion_solver::prepare::Prepared;
use g3motion_solver::spline::SphericalSegment;
use g3motion_solver::{Keyframe, Pose};
use std::fmt::Write as _;

pub(super) fn physical(md: &mut String, run: &Run) {
    let lim = run.lim;
    let g = |n: &str| lim.get(n).map(|a| (a.gflops, a.ns_per_instruction));
    let widest = g(names::AVX512_FMA).or(g(names::AVX2_FMA));
    push_line(md, "## The physical limit\n");
    push_line(md, "### The machine, measured\n");
    let _ = writeln!(
        md,
        "Microbenchmarks in the harness (`crates/studies/src/compare/machine.rs`: `std::arch` intrinsics, 12 \
         independent chains unless *dependent*, the fastest of {} runs — a peak is what the hardware can do, \
         and other work on the machine only slows a run down; a multiply-add or an FMA counts 2 flops, a \
         division or a square root 1). The clock is measured with a dependent chain of integer \
         multiplications (3 cycles each).\n",
        machine::REPEATS
    );
    push_line(md, "| kernel | GFLOP/s | ns per instruction |\n|---|---:|---:|");
    for a in &lim.arith {
        let _ = writeln!(md, "| {} | {:.2} | {:.3} |", a.name, a.gflops, a.ns_per_instruction);
    }
    let _ = writeln!(
        md,
        "\n| memory | figure |\n|---|---:|\n| streaming read ({} MiB, a sum) | {:.1} GB/s |\n| streaming write \
         (`fill`) | {:.1} GB/s |\n| copy (`copy_from_slice`, bytes read + written) | {:.1} GB/s |\n| dependent \
         random load ({} MiB array) | {:.0} ns |\n",
        lim.stream_bytes >> 20,
        lim.read_gbs,
        lim.write_gbs,
        lim.copy_gbs,
        lim.random_bytes >> 20,
        lim.random_load_ns
    );
    push_line(
        md,
        "The release build targets the x86-64 baseline (no `-C target-cpu`): SSE2, no FMA, no AVX. The pose \
         evaluation and the time-map inversion detect AVX2 and FMA at run time and then run code compiled for \
         them (`pose_kernel.rs`, `timing.rs`): their ceiling is the 4-wide FMA row. The solve runs baseline \
         code (FMA only in the residuals of its frame refinement): its ceiling is the 2-wide SSE2 row; the \
         machine's is the widest FMA row.\n",
    );

    push_line(md, "### Evaluation, per pose\n");
    // The operations of one pose, read from the compiled batch evaluation (NaN without objdump).
    let flops = run.mix.as_ref().map_or(f64::NAN, |d| d.flops() as f64);
    let pose_bytes = (8 + std::mem::size_of::<Pose>()) as f64;
    let seg_bytes = std::mem::size_of::<MotionSegment>();
    // Half of each two-sided power form: one side's rows.
    let coeff_bytes = std::mem::size_of::<PoseKernel>() / 2;
    md.push_str(
        "`Motion::poses` on a solved segment, on a CPU with AVX2 and FMA (`Motion::poses_fma`: `motion.rs`, \
         `pose_kernel.rs`): `locate_half` (one conversion of `2 s` gives the segment and the half, `x = |t - \
         side|` in `[0, 1/2]`), the quartic `q` by Estrin's scheme with its four components in one 256-bit \
         register (`x^2`, `x^4`, 4 FMAs), the degree-7 `w` likewise (7 FMAs, 3 useful lanes), `r = |q|^2` (a \
         packed multiply and a horizontal sum), `1 / r` and `sqrt(r)` side by side, then `q sqrt(r) / r` and \
         `w / r`.",
    );
    if let Some(d) = &run.mix {
        let _ = write!(
            md,
            " In all **{} adds and multiplies ({} packed 4-wide instructions and {} scalar), {} division and {} \
             square root: {flops:.0} flops per pose**.",
            d.add_mul_flops, d.packed4, d.narrow, d.divisions, d.square_roots
        );
    }
    let _ = writeln!(
        md,
        " Bytes: the parameter read and the `Pose` written, {pose_bytes:.0} B streamed; and \
         {coeff_bytes} B of coefficients (half of each two-sided form) from the segment, from cache when \
         consecutive parameters fall in one segment, from memory when they are random over a large motion (a \
         segment is {seg_bytes} B: the `MotionSegment`, its `PoseKernel` the one copy of the coefficients). \
         Without AVX2 and FMA, `MotionSegment::pose` evaluates the same power forms by Horner's rule in \
         `glam`'s scalar types.\n"
    );
    if let Some(mix) = &run.mix {
        let _ = writeln!(
            md,
            "The compiled `{EVAL_SYMBOL}` of this binary (`objdump`, a static count of the arithmetic \
             instructions of the loop with the kernel inlined; the fallback segments' `MotionSegment::pose` is a \
             call): {} — {} of them packed (`pd`, 2- or 4-wide), {} scalar (`sd`).\n",
            mix.mix.iter().map(|(m, c)| format!("{c} `{m}`")).collect::<Vec<_>>().join(", "),
            mix.mix.iter().filter(|e| e.0.ends_with("pd")).map(|e| e.1).sum::<usize>(),
            mix.mix.iter().filter(|e| e.0.ends_with("sd")).map(|e| e.1).sum::<usize>(),
        );
    }
    if let Some(c) = run.counts {
        let (p, t) = (c.per_pose, c.per_pose_by_time);
        let _ = writeln!(
            md,
            "valgrind (`lackey`, {} random poses on 1,000 segments, the difference of two runs): **{} \
             instructions per pose**, {} SSE IR operations (VEX models scalar SSE arithmetic as 128-bit \
             operations, and counts moves and shuffles among them), {} loads and {} stores; by time \
             (`poses_at_times`: the Newton iteration on the time map first) **{} instructions per pose**.\n",
            thousands(COUNT_POSES),
            count(p.instructions),
            count(p.f64_ops + p.v128_ops + p.v256_ops),
            count(p.loads),
            count(p.stores),
            count(t.instructions)
        );
    }
    let at = |k: usize| run.sizes.iter().find(|s| s.keyframes == k);
    let Some(s) = at(1_000).or(run.sizes.first()) else { return };
    let tp = s.poses_uniform.median / run.evals as f64 * 1e9;
    let tr = s.poses_random.median / run.evals as f64 * 1e9;
    let mut rows = eval_bounds(lim, run.mix.as_ref());
    let bound = rows.iter().map(|r| r.2).fold(0.0, f64::max);
    if let (Some((gf, _)), Some(_)) = (widest, &run.mix) {
        rows.push((
            "reference",
            format!("for reference: all {flops:.0} flops at the widest FMA peak ({gf:.1} GFLOP/s)"),
            flops / gf,
        ));
    }
    push_line(md, "| lower bound per pose (the units work in parallel: the largest counts) | ns |\n|---|---:|");
    for (_, name, ns) in &rows {
        let _ = writeln!(md, "| {name} | {ns:.2} |");
    }
    let ach = flops / tp;
    let fastest = s.poses_uniform.min / run.evals as f64 * 1e9;
    let big = run.sizes.last().filter(|b| b.keyframes > s.keyframes);
    let _ = writeln!(
        md,
        "\nMeasured at {} keyframes: **{tp:.1} ns per pose** with equally spaced parameters (the fastest sample \
         {fastest:.1} ns), {tr:.1} ns random{}. That is **{ach:.2} GFLOP/s**, {:.0}% of the 4-wide FMA peak \
         and {:.1}% of the widest FMA peak; against the largest of the bounds above, {bound:.1} ns, g3motion's \
         evaluation reaches **{:.0}% of the limit** ({:.0}% in the fastest sample). The rest is latency: a \
         pose is a dependent chain (the segment's index from `s`, the coefficients' loads, three levels of \
         FMAs, `|q|^2`, the division and the square root) that out-of-order execution overlaps only in part \
         across poses.\n",
        thousands(s.keyframes),
        big.map_or(String::new(), |b| format!(
            "; at {} keyframes random {:.1} ns, the segments ({} MB in all) no longer in cache",
            thousands(b.keyframes),
            b.poses_random.median / run.evals as f64 * 1e9,
            (b.segments * seg_bytes) >> 20,
        )),
        100.0 * ach / g(names::AVX2_FMA).map_or(f64::NAN, |x| x.0),
        100.0 * ach / widest.map_or(f64::NAN, |x| x.0),
        100.0 * bound / tp,
        100.0 * bound / fastest,
    );

    push_line(md, "### Solve, per segment\n");
    let (kb, pb, sb, mb) = segment_bytes();
    let tb = g3motion_solver::timing::CURVED_INVERSE_BYTES;
    let bytes = (kb + pb + sb + mb + tb) as f64;
    let _ = writeln!(
        md,
        "Bytes per segment: the input keyframe ({kb} B, read), the prepared data of a keyframe ({pb} B, \
         written and read), the spherical segment with its analysis and candidates (`SphericalSegment`, {sb} \
         B), the motion segment (`MotionSegment`, {mb} B) and its curved time map's inversion data (on the \
         heap, {tb} B; none for an affine map), written: about **{bytes:.0} B**.\n"
    );
    let Some(s) = at(TARGET_SIZE).or(run.sizes.last()) else { return };
    let ts = s.solve.median / s.segments as f64 * 1e9;
    let mem_ns = bytes / lim.write_gbs;
    let _ = write!(
        md,
        "Measured at {} keyframes: **{} per segment**. Its memory traffic at the streaming write rate would \
         take {mem_ns:.0} ns ({:.1}% of it). ",
        thousands(s.keyframes),
        duration(ts * 1e-9),
        100.0 * mem_ns / ts,
    );
    if let Some(c) = run.counts {
        let p = c.per_segment;
        let fp = (p.f64_ops + p.v128_ops + p.v256_ops).max(0.0);
        let _ = write!(
            md,
            "valgrind (`lackey`, {} segments, the difference of two runs) counts **{} instructions per \
             segment** and {} SSE/AVX IR operations — an upper bound on its flops, since moves, shuffles \
             and integer SIMD count too. At the 2-wide SSE2 peak those would take {:.0} ns ({:.1}% of the \
             measured time){}. ",
            thousands(COUNT_SEGMENTS),
            count(p.instructions),
            count(fp),
            g(names::SSE2_MUL_ADD).map_or(f64::NAN, |x| fp / x.0),
            g(names::SSE2_MUL_ADD).map_or(f64::NAN, |x| 100.0 * fp / x.0 / ts),
            lim.clock_ghz.map_or(String::new(), |gh| format!(
                "; the instructions retire at **{:.2} per cycle** at the measured clock ({:.0} ns per segment \
                 at 4 per cycle, what a current core sustains on straight-line code)",
                p.instructions / (ts * gh),
                p.instructions / (4.0 * gh)
            )),
        );
    }
    let _ = writeln!(
        md,
        "So neither the arithmetic peak nor memory bounds the solve; the amount of work does — each segment is \
         a long, branchy sequence of small dependent computations (a 4×4 frame solve with error bounds, the quartic's real roots and their \
         certification, every candidate's control points from both ends and its residual checks, an adaptive \
         Gauss–Kronrod arc length per candidate for the root choice, then `w` and the time map), and {} of {} \
         segments are solved a second time in double-double.\n",
        thousands(s.g3[0].dd),
        thousands(s.segments),
    );
}

/// The lower bounds per pose (ns) of the batch evaluation, by resource: the arithmetic of the
/// compiled code (`ops`, without objdump none) and the output stream.
pub(super) fn eval_bounds(lim: &Limits, ops: Option<&Disassembly>) -> Vec<(&'static str, String, f64)> {
    let g = |n: &str| lim.get(n).map(|a| (a.gflops, a.ns_per_instruction));
    let pose_bytes = (8 + std::mem::size_of::<Pose>()) as f64;
    let mut rows: Vec<(&'static str, String, f64)> = Vec::new();
    if let (Some(o), Some((_, p)), Some((_, c))) = (ops, g(names::AVX2_FMA), g(names::SCALAR_FMA)) {
        rows.push((
            "the adds and multiplies",
            format!(
                "{} packed 4-wide instructions at the AVX2 FMA rate ({p:.3} ns each) and {} scalar at the \
                 scalar FMA rate ({c:.3} ns)",
                o.packed4, o.narrow
            ),
            o.packed4 as f64 * p + o.narrow as f64 * c,
        ));
    }
    if let (Some(o), Some((_, d)), Some((_, q))) = (ops, g(names::SCALAR_DIV), g(names::SCALAR_SQRT)) {
        rows.push((
            "the division and the square root",
            format!("{} scalar division ({d:.2} ns) and {} square root ({q:.2} ns)", o.divisions, o.square_roots),
            o.divisions as f64 * d + o.square_roots as f64 * q,
        ));
    }
    rows.push((
        "the output stream",
        format!(
            "{pose_bytes:.0} B streamed (8 B read at {:.1} GB/s, the rest written at {:.1} GB/s)",
            lim.read_gbs, lim.write_gbs
        ),
        8.0 / lim.read_gbs + (pose_bytes - 8.0) / lim.write_gbs,
    ));
    rows
}

/// The bytes of one segment's data: the input keyframe, the prepared data of a keyframe, the
/// spherical segment and the motion segment.
fn segment_bytes() -> (usize, usize, usize, usize) {
    use std::mem::size_of;
    (size_of::<Keyframe>(), prepared_bytes_per_keyframe(), size_of::<SphericalSegment>(), size_of::<MotionSegment>())
}

/// The bytes `Prepared` holds per keyframe: the element sizes of its per-keyframe vectors. The
/// pattern names every field, so a field added to `Prepared` stops this from compiling until it
/// is counted here (or left out, below, with the fields that are not per keyframe).
fn prepared_bytes_per_keyframe() -> usize {
    fn elem<T>(_: &[T]) -> usize {
        std::mem::size_of::<T>()
    }
    let Ok(p) = Prepared::new(&Variant::Alg1.project(2, H)) else { return 0 };
    let Prepared {
        times,
        param,
        q,
        u,
        u2,
        u3,
        c,
        f,
        f2,
        f3,
        flipped,
        input_norm,
        sources,
        algorithm1: _,
        u2_input,
        u3_input,
        sources_input,
        u3_given,
        spline,
        phi,
        options: _,
        keyframe_knot,
        inner,
    } = &p;
    let per_keyframe = [
        elem(times),
        elem(param),
        elem(q),
        elem(u),
        elem(u2),
        elem(u3),
        elem(c),
        elem(f),
        elem(f2),
        elem(f3),
        elem(flipped),
        elem(input_norm),
        elem(sources),
        elem(u2_input),
        elem(u3_input),
        elem(sources_input),
        elem(u3_given),
        elem(phi),
        elem(spline),
        elem(keyframe_knot),
        elem(inner),
    ];
    per_keyframe.iter().sum()
}

#[cfg(test)]
mod tests {
    #[test]
    fn prepared_bytes_count_every_per_keyframe_field() {
        // times, param, input_norm; six quaternion and four vector fields; five flags and sources.
        assert!(super::prepared_bytes_per_keyframe() >= 3 * 8 + 6 * 32 + 4 * 24 + 3);
    }
}
