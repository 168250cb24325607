//! How the report writes numbers: durations, ratios, counts, sizes, errors, observed orders and
//! the targets' verdicts.

/// A duration in s, ms, µs or ns with three significant digits.
pub fn duration(s: f64) -> String {
    let (v, u) = if s >= 1.0 {
        (s, "s")
    } else if s >= 1e-3 {
        (s * 1e3, "ms")
    } else if s >= 1e-6 {
        (s * 1e6, "µs")
    } else {
        (s * 1e9, "ns")
    };
    format!("{} {u}", three_digits(v))
}

/// A positive number below 1,000 with three significant digits (no more than two decimals).
pub fn three_digits(v: f64) -> String {
    if v >= 100.0 {
        format!("{v:.0}")
    } else if v >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// The ratio `a / b` as [`ratio`] writes it, or a dash unless both are positive.
pub fn quotient(a: f64, b: f64) -> String {
    if b > 0.0 && a > 0.0 { ratio(a / b) } else { "–".into() }
}

/// A ratio as `2.50×`, or a dash unless it is finite and positive.
pub fn ratio(r: f64) -> String {
    if r.is_finite() && r > 0.0 { format!("{}×", three_digits(r)) } else { "–".into() }
}

/// A non-negative count, rounded, with thousands separators.
pub fn count(x: f64) -> String {
    thousands(x.max(0.0).round() as usize)
}

/// How fast g3motion is against another tool, from the ratio other / g3motion.
pub fn speed_against(r: f64, other: &str) -> String {
    if r >= 1.05 {
        format!("{} faster than {other}", ratio(r))
    } else if r <= 1.0 / 1.05 {
        format!("{} slower than {other}", ratio(1.0 / r))
    } else {
        format!("about as fast as {other} (ratio {})", ratio(r))
    }
}

/// A size in KiB or MiB.
pub fn binary_size(b: usize) -> String {
    if b >= 1 << 20 && b.is_multiple_of(1 << 20) { format!("{} MiB", b >> 20) } else { format!("{} KiB", b >> 10) }
}

/// A number in scientific notation with three significant digits.
pub fn scientific(v: f64) -> String {
    format!("{v:.2e}")
}

/// The observed orders `log2(e_i / e_{i+1})` of errors at halved spacings, with `decimals`
/// decimals: one entry per error, the first empty, a dash where an error is not positive.
pub fn observed_orders(v: &[f64], decimals: usize) -> Vec<String> {
    let mut out = vec![String::new()];
    for w in v.windows(2) {
        out.push(if w[0] > 0.0 && w[1] > 0.0 { format!("{:.decimals$}", (w[0] / w[1]).log2()) } else { "–".into() });
    }
    out
}

/// A whole number with thousands separators: `12,345`.
pub fn thousands(k: usize) -> String {
    let s = k.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Whether a ratio meets its target, in bold.
pub fn verdict_bold(r: f64, target: f64) -> &'static str {
    if r >= target { "**met**" } else { "**missed**" }
}

/// Whether a ratio meets its target.
pub fn verdict(r: f64, target: f64) -> &'static str {
    if r >= target { "met" } else { "missed" }
}

/// Appends `s` and a newline.
pub fn push_line(md: &mut String, s: &str) {
    md.push_str(s);
    md.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_numbers() {
        assert_eq!(thousands(1_234_567), "1,234,567");
        assert_eq!(thousands(999), "999");
        assert_eq!(duration(2.5e-3), "2.50 ms");
        assert_eq!(duration(123.4e-9), "123 ns");
        assert_eq!(ratio(31.25), "31.2×");
        assert_eq!(quotient(1.0, 0.0), "–");
        assert_eq!(binary_size(2 << 20), "2 MiB");
        assert_eq!(binary_size(48 << 10), "48 KiB");
        assert_eq!(observed_orders(&[1.0, 0.25, 0.0], 1), ["", "2.0", "–"]);
        assert_eq!(speed_against(1.0, "x"), "about as fast as x (ratio 1.00×)");
    }
}
