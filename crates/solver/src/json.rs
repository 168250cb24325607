//! Compact, readable JSON: objects one member a line, arrays of numbers on one line.

use serde::Serialize;
use serde_json::Value;
use std::fmt::Write;

/// Serialises `value` as JSON with two-space indentation, keeping arrays of scalars (quaternions,
/// points) on one line.
///
/// # Errors
/// When the value cannot be represented in JSON (serde_json refuses NaN and infinities in
/// maps' keys; non-finite numbers become `null`).
pub fn to_string<T: Serialize>(value: &T) -> Result<String, serde_json::Error> {
    let v = serde_json::to_value(value)?;
    let mut out = String::new();
    write_value(&mut out, &v, 0);
    out.push('\n');
    Ok(out)
}

fn scalar(v: &Value) -> bool {
    !matches!(v, Value::Array(_) | Value::Object(_))
}

fn flat(v: &Value) -> bool {
    match v {
        Value::Array(a) => {
            a.iter().all(scalar)
                || a.iter().all(|x| matches!(x, Value::Array(b) if b.iter().all(scalar))) && a.len() <= 9
        }
        _ => scalar(v),
    }
}

fn write_value(out: &mut String, v: &Value, indent: usize) {
    match v {
        Value::Object(m) if !m.is_empty() => {
            out.push_str("{\n");
            let n = m.len();
            for (i, (k, x)) in m.iter().enumerate() {
                out.push_str(&"  ".repeat(indent + 1));
                let _ = write!(out, "{}: ", Value::String(k.clone()));
                write_value(out, x, indent + 1);
                if i + 1 < n {
                    out.push(',');
                }
                out.push('\n');
            }
            out.push_str(&"  ".repeat(indent));
            out.push('}');
        }
        Value::Array(a) if !a.is_empty() && !flat(v) => {
            out.push_str("[\n");
            for (i, x) in a.iter().enumerate() {
                out.push_str(&"  ".repeat(indent + 1));
                write_value(out, x, indent + 1);
                if i + 1 < a.len() {
                    out.push(',');
                }
                out.push('\n');
            }
            out.push_str(&"  ".repeat(indent));
            out.push(']');
        }
        Value::Array(a) => {
            out.push('[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_value(out, x, indent);
            }
            out.push(']');
        }
        _ => out.push_str(&v.to_string()),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn arrays_of_numbers_stay_on_one_line_and_round_trip() {
        let v = serde_json::json!({"a": [1.5, -0.0, 3e-300], "b": [[1, 2], [3, 4]], "c": {"d": null}, "e": [{"x": 1}]});
        let s = super::to_string(&v).unwrap();
        assert!(s.contains("\"a\": [1.5, -0.0, 3e-300]"), "{s}");
        let back: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(back, v);
    }
}
