//! Operation counts under valgrind's `lackey` tool (`--detailed-counts=yes`): the guest
//! instructions executed and the VEX IR operations by type, of which `F64` (scalar double) and
//! `V128`/`V256` (128/256-bit vector: packed doubles, but also integer SIMD and lane moves) are the
//! floating-point candidates. The harness runs itself in a counting mode twice, with and without
//! the work counted, and divides the difference by the number of items: per segment of the solve,
//! per pose of the evaluation ([`valgrind_counts`], [`count_mode`]). Besides, the static count of
//! the arithmetic instructions of the compiled batch evaluation, from `objdump`
//! ([`disassembly`]): the operations per pose the report quotes are read from the code.

use super::settings::{COUNT_POSES, COUNT_SEGMENTS, GAMMA, H, SEED};
use super::timing::Uniform;
use anyhow::{Context, Result, anyhow, bail};
use g3motion_solver::examples::smooth_motion_project;
use g3motion_solver::{Motion, Pose};
use serde::Serialize;
use std::hint::black_box;
use std::path::Path;
use std::process::Command;

/// Counts of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Counts {
    /// Guest (x86) instructions executed.
    pub instructions: f64,
    /// IR ALU operations on `F64` values.
    pub f64_ops: f64,
    /// IR ALU operations on `V128` values.
    pub v128_ops: f64,
    /// IR ALU operations on `V256` values.
    pub v256_ops: f64,
    /// IR loads, all types.
    pub loads: f64,
    /// IR stores, all types.
    pub stores: f64,
}

impl Counts {
    /// `(self - base) / items`.
    pub fn per_item(&self, base: &Counts, items: f64) -> Counts {
        let d = |a: f64, b: f64| (a - b) / items;
        Counts {
            instructions: d(self.instructions, base.instructions),
            f64_ops: d(self.f64_ops, base.f64_ops),
            v128_ops: d(self.v128_ops, base.v128_ops),
            v256_ops: d(self.v256_ops, base.v256_ops),
            loads: d(self.loads, base.loads),
            stores: d(self.stores, base.stores),
        }
    }
}

/// Whether `valgrind` can be run.
pub fn available() -> bool {
    Command::new("valgrind").arg("--version").output().is_ok_and(|o| o.status.success())
}

/// Runs `exe args` under lackey and parses its summary.
///
/// # Errors
/// When valgrind cannot be run, the program fails or the summary cannot be parsed.
pub fn lackey(exe: &Path, args: &[&str]) -> Result<Counts> {
    let out = Command::new("valgrind")
        .args(["--tool=lackey", "--detailed-counts=yes"])
        .arg(exe)
        .args(args)
        .output()
        .context("running valgrind")?;
    let text = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        return Err(anyhow!(
            "valgrind {args:?} failed: {}",
            text.lines().rev().take(5).collect::<Vec<_>>().join(" | ")
        ));
    }
    parse(&text)
}

fn number(s: &str) -> Option<f64> {
    s.replace(',', "").parse().ok()
}

/// Parses lackey's summary (the lines after the `==pid==` prefix).
///
/// # Errors
/// When the instruction count is missing.
pub fn parse(text: &str) -> Result<Counts> {
    let mut c = Counts::default();
    let mut found = false;
    for line in text.lines() {
        let body = line.split_once("==").and_then(|(_, r)| r.split_once("==")).map_or(line, |(_, r)| r).trim();
        if let Some(v) = body.strip_prefix("guest instrs:") {
            c.instructions = number(v.trim()).unwrap_or(0.0);
            found = true;
            continue;
        }
        let cols: Vec<&str> = body.split_whitespace().collect();
        if cols.len() == 4
            && let (Some(l), Some(s), Some(a)) = (number(cols[1]), number(cols[2]), number(cols[3]))
        {
            c.loads += l;
            c.stores += s;
            match cols[0] {
                "F64" => c.f64_ops = a,
                "V128" => c.v128_ops = a,
                "V256" => c.v256_ops = a,
                _ => {}
            }
        }
    }
    if found { Ok(c) } else { Err(anyhow!("no 'guest instrs' in valgrind's output")) }
}

/// The floating-point arithmetic of one compiled function, counted statically from its
/// disassembly: what the report quotes as the operations of one pose of the batch evaluation
/// (the loop body with the kernel inlined runs once per pose).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Disassembly {
    /// The arithmetic instructions by mnemonic, the most frequent first.
    pub mix: Vec<(String, usize)>,
    /// Adds, subtracts, multiplies and FMAs on 256-bit registers (4 lanes of `f64`).
    pub packed4: usize,
    /// Adds, subtracts, multiplies and FMAs on one or two lanes (`sd`, or `pd` on 128-bit
    /// registers), which issue at the scalar rate.
    pub narrow: usize,
    /// Divisions.
    pub divisions: usize,
    /// Square roots.
    pub square_roots: usize,
    /// The adds and multiplies of all those instructions: every lane computed, an FMA counting 2.
    pub add_mul_flops: usize,
}

impl Disassembly {
    /// The flops per pass: the adds and multiplies, the divisions and the square roots.
    pub fn flops(&self) -> usize {
        self.add_mul_flops + self.divisions + self.square_roots
    }

    /// Counts one instruction (`mnemonic`, its operands as objdump prints them) if it is
    /// floating-point arithmetic on `f64`.
    fn count(&mut self, mnemonic: &str, operands: &str) {
        let arith = [
            "add", "sub", "mul", "div", "sqrt", "vfmadd", "vfnmadd", "vfmsub", "vfnmsub", "vadd", "vsub", "vmul",
            "vdiv", "vsqrt",
        ]
        .iter()
        .any(|p| mnemonic.starts_with(p));
        let scalar = mnemonic.ends_with("sd");
        if !arith || !(scalar || mnemonic.ends_with("pd")) {
            return;
        }
        match self.mix.iter_mut().find(|e| e.0 == mnemonic) {
            Some(e) => e.1 += 1,
            None => self.mix.push((mnemonic.to_string(), 1)),
        }
        let lanes = if scalar {
            1
        } else if operands.contains("%zmm") {
            8
        } else if operands.contains("%ymm") {
            4
        } else {
            2
        };
        if mnemonic.contains("div") {
            self.divisions += 1;
        } else if mnemonic.contains("sqrt") {
            self.square_roots += 1;
        } else {
            if lanes >= 4 {
                self.packed4 += 1;
            } else {
                self.narrow += 1;
            }
            self.add_mul_flops += lanes * if mnemonic.starts_with("vf") { 2 } else { 1 };
        }
    }

    /// Counts the instructions of `text`, the lines of one function as `objdump -d
    /// --no-show-raw-insn` prints them (address, tab, mnemonic and operands).
    pub fn parse(text: &str) -> Self {
        let mut d = Disassembly::default();
        for l in text.lines() {
            let Some(ins) = l.split('\t').nth(1) else { continue };
            let (m, operands) = ins.trim().split_once(char::is_whitespace).unwrap_or((ins.trim(), ""));
            d.count(m, operands);
        }
        d.mix.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        d
    }
}

/// The floating-point arithmetic instructions of the function `symbol` (demangled, as `objdump -C`
/// prints it) in `exe`: a static count of the compiled code, `None` when objdump is missing or the
/// function is not found.
pub fn disassembly(exe: &Path, symbol: &str) -> Option<Disassembly> {
    let out = Command::new("objdump").args(["-d", "-C", "--no-show-raw-insn"]).arg(exe).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let head = format!("<{symbol}>:");
    let mut lines = text.lines().skip_while(|l| !l.ends_with(&head));
    lines.next()?;
    let body: Vec<&str> = lines.take_while(|l| !l.trim().is_empty()).collect();
    Some(Disassembly::parse(&body.join("\n")))
}

/// The per-item counts of the solve and of the evaluation (by parameter and by time).
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct OpCounts {
    /// Per segment of `Motion::new`.
    pub per_segment: Counts,
    /// Per pose of `Motion::poses`.
    pub per_pose: Counts,
    /// Per pose of `Motion::pose_at_time`.
    pub per_pose_by_time: Counts,
}

/// The work the harness counts when it runs itself as `compare count WHAT N` under valgrind:
/// `solve` (N segments) and `eval`, `eval-time` (N poses on 1,000 segments), each with a `-base`
/// run that does all but the work counted.
///
/// # Errors
/// When `what` is unknown or the motion cannot be solved.
pub fn count_mode(what: &str, n: usize) -> Result<()> {
    match what {
        "solve-base" | "solve" => {
            let p = smooth_motion_project(n, H, GAMMA);
            if what == "solve" {
                black_box(Motion::new(black_box(&p))?);
            }
            black_box(&p);
        }
        "eval-base" | "eval" | "eval-time" => {
            let p = smooth_motion_project(1_000, H, GAMMA);
            let m = Motion::new(&p)?;
            let mut rng = Uniform::new(SEED);
            let params: Vec<f64> = (0..n).map(|_| 1_000.0 * rng.next_f64()).collect();
            let mut out = vec![Pose::default(); n];
            match what {
                "eval" => m.poses(black_box(&params), &mut out),
                "eval-time" => {
                    for (s, o) in params.iter().zip(out.iter_mut()) {
                        *o = m.pose_at_time(*s * H);
                    }
                }
                _ => {}
            }
            black_box(&out);
        }
        _ => bail!("unknown count mode {what}"),
    }
    Ok(())
}

/// Runs this program (`exe`) in its counting modes under valgrind: the solve of
/// [`COUNT_SEGMENTS`] segments and [`COUNT_POSES`] poses.
///
/// # Errors
/// When valgrind fails.
pub fn valgrind_counts(exe: &Path) -> Result<OpCounts> {
    let run = |what: &str, n: usize| lackey(exe, &["count", what, &n.to_string()]);
    eprintln!("[valgrind] counting the solve ({COUNT_SEGMENTS} segments) and {COUNT_POSES} poses");
    let sb = run("solve-base", COUNT_SEGMENTS)?;
    let s = run("solve", COUNT_SEGMENTS)?;
    let eb = run("eval-base", COUNT_POSES)?;
    let e = run("eval", COUNT_POSES)?;
    let et = run("eval-time", COUNT_POSES)?;
    Ok(OpCounts {
        per_segment: s.per_item(&sb, COUNT_SEGMENTS as f64),
        per_pose: e.per_item(&eb, COUNT_POSES as f64),
        per_pose_by_time: et.per_item(&eb, COUNT_POSES as f64),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_summary() {
        let text = "==1==   guest instrs:  129,480\n==1==    Type        Loads       Stores       AluOps\n\
                    ==1==    I64        15,528        9,978      133,646\n==1==    F64            10            2        7\n\
                    ==1==    V128          360          504        1,232\n";
        let c = parse(text).unwrap();
        assert_eq!(c.instructions, 129_480.0);
        assert_eq!(c.f64_ops, 7.0);
        assert_eq!(c.v128_ops, 1232.0);
        assert_eq!(c.loads, 15_528.0 + 10.0 + 360.0);
    }

    #[test]
    fn counts_lanes_of_a_disassembly() {
        let text = "  1:\tvfmadd213pd 0x220(%rcx,%rax,1),%ymm0,%ymm7\n  2:\tvmulsd %xmm3,%xmm3,%xmm3\n\
                    3:\tvaddpd %xmm3,%xmm0,%xmm0\n  4:\tvdivsd %xmm0,%xmm11,%xmm3\n  5:\tvsqrtsd %xmm0,%xmm0,%xmm0\n\
                    6:\tmov %rax,%rbx\n  7:\tvmulpd %ymm0,%ymm1,%ymm0\n";
        let d = Disassembly::parse(text);
        assert_eq!((d.packed4, d.narrow, d.divisions, d.square_roots), (2, 2, 1, 1));
        assert_eq!(d.add_mul_flops, 8 + 1 + 2 + 4);
        assert_eq!(d.flops(), 17);
        assert_eq!(d.mix.len(), 6);
    }
}
