//! Operation counts under valgrind's `lackey` tool (`--detailed-counts=yes`): the guest
//! instructions executed and the VEX IR operations by type, of which `F64` (scalar double) and
//! `V128`/`V256` (128/256-bit vector: packed doubles, but also integer SIMD and lane moves) are the
//! floating-point candidates. The harness runs itself in a counting mode twice, with and without
//! the work counted, and divides the difference by the number of items: per segment of the solve,
//! per pose of the evaluation.

use anyhow::{Context, Result, anyhow};
use serde::Serialize;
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

/// The floating-point arithmetic instructions of the function `symbol` (demangled, as `objdump -C`
/// prints it) in `exe`, by mnemonic: a static count of the compiled code, `None` when objdump is
/// missing or the function is not found.
pub fn disassembly_mix(exe: &Path, symbol: &str) -> Option<Vec<(String, usize)>> {
    let out = Command::new("objdump").args(["-d", "-C", "--no-show-raw-insn"]).arg(exe).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let head = format!("<{symbol}>:");
    let mut lines = text.lines().skip_while(|l| !l.ends_with(&head));
    lines.next()?;
    let mut mix: Vec<(String, usize)> = Vec::new();
    for l in lines.take_while(|l| !l.trim().is_empty()) {
        let Some(m) = l.split('\t').nth(1).and_then(|x| x.split_whitespace().next()) else { continue };
        let arith = [
            "add", "sub", "mul", "div", "sqrt", "vfmadd", "vfnmadd", "vfmsub", "vadd", "vsub", "vmul", "vdiv", "vsqrt",
        ]
        .iter()
        .any(|p| m.starts_with(p));
        if arith && (m.ends_with("sd") || m.ends_with("pd")) {
            match mix.iter_mut().find(|e| e.0 == m) {
                Some(e) => e.1 += 1,
                None => mix.push((m.to_string(), 1)),
            }
        }
    }
    mix.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    Some(mix)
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
}
