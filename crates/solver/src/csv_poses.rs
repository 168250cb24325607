//! Pose samples from a CSV file: `time, x, y, z, qw, qx, qy, qz` with a header.
//!
//! * The header names the columns, in any order; names are matched without case, surrounding
//!   quotes or a unit in brackets (`time (s)`, `x [m]`). Accepted: time `t`, `time`,
//!   `timestamp`, `seconds`; position `x`/`px`/`tx`/`pos_x`/`position_x` (and `y`, `z` alike);
//!   rotation, scalar first, `qw`/`q0`/`w`/`rot_w`/`quat_w`/`rotation_w`, then `qx`/`q1`/...,
//!   `qy`/`q2`/..., `qz`/`q3`/.... Other columns are ignored.
//! * The separator is the header's: `,`, else `;`, else a tab. Blank lines and lines starting
//!   with `#` are skipped.
//! * Poses are in g3motion's frame (z up), `x_world = R x_body + t`; quaternions need not be
//!   unit (they are normalised) and may flip sign between rows.
//!
//! Errors name the file, the line (1-based) and the column.

use crate::motion::Pose;
use crate::samples::{PoseSamples, SampleError};
use glam::{DQuat, DVec3};
use std::path::{Path, PathBuf};

/// The columns, in the order [`read`] fills them.
const COLUMNS: [(&str, &[&str]); 8] = [
    ("time", &["t", "time", "timestamp", "seconds"]),
    ("x", &["x", "px", "tx", "pos_x", "position_x"]),
    ("y", &["y", "py", "ty", "pos_y", "position_y"]),
    ("z", &["z", "pz", "tz", "pos_z", "position_z"]),
    ("qw", &["qw", "q0", "w", "rot_w", "quat_w", "rotation_w"]),
    ("qx", &["qx", "q1", "rot_x", "quat_x", "rotation_x"]),
    ("qy", &["qy", "q2", "rot_y", "quat_y", "rotation_y"]),
    ("qz", &["qz", "q3", "rot_z", "quat_z", "rotation_z"]),
];

/// A CSV file that cannot be read as pose samples.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// The file cannot be read.
    #[error("{}: cannot read: {message}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error's message.
        message: String,
    },
    /// No header line.
    #[error("{}: empty file: a header `time, x, y, z, qw, qx, qy, qz` is needed", .path.display())]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// The header lacks a column.
    #[error("{}: line {line}: the header has no column for {column} (accepted names: {}); it has: {header}",
        .path.display(), .accepted.join(", "))]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The header's line.
        line: usize,
        /// The column missing.
        column: &'static str,
        /// The names that would do.
        accepted: Vec<&'static str>,
        /// The header as found.
        header: String,
    },
    /// Two header columns name the same quantity.
    #[error("{}: line {line}: columns {first} and {second} both give {column}", .path.display())]
    DuplicateColumn {
        /// The file.
        path: PathBuf,
        /// The header's line.
        line: usize,
        /// The quantity.
        column: &'static str,
        /// 1-based column numbers.
        first: usize,
        /// See `first`.
        second: usize,
    },
    /// A row with too few fields.
    #[error("{}: line {line}: {found} fields, the header needs {needed}", .path.display())]
    ShortRow {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// Fields found.
        found: usize,
        /// Fields needed (the last needed column's number).
        needed: usize,
    },
    /// A field that is not a number.
    #[error("{}: line {line}, column {column}: \"{text}\" is not a number", .path.display())]
    NotANumber {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The column's quantity.
        column: &'static str,
        /// The field.
        text: String,
    },
    /// A NaN or infinite number.
    #[error("{}: line {line}, column {column}: {value} is not finite", .path.display())]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The column's quantity.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// The samples do not make a motion (times not increasing, zero quaternion, too few rows).
    #[error("{}: line {line}: {error}", .path.display())]
    Samples {
        /// The file.
        path: PathBuf,
        /// The line of the offending row (the header's when there are too few rows).
        line: usize,
        /// What is wrong.
        error: SampleError,
    },
}

/// A header field's name, normalised: lower case, no quotes, no unit in brackets, `-`/space as `_`.
fn normalise(name: &str) -> String {
    let mut n = name.trim().trim_matches('"').trim().to_ascii_lowercase();
    for open in ['(', '['] {
        if let Some(i) = n.find(open) {
            n.truncate(i);
        }
    }
    n.trim().replace([' ', '-'], "_")
}

/// Reads pose samples from the CSV file at `path`.
///
/// # Errors
/// [`CsvError`] naming the file, the line and the column.
pub fn read(path: &Path) -> Result<PoseSamples, CsvError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| CsvError::Io { path: path.to_path_buf(), message: e.to_string() })?;
    parse(path, &text)
}

/// Parses CSV text; `path` only names the source in errors.
///
/// # Errors
/// As [`read`].
pub fn parse(path: &Path, text: &str) -> Result<PoseSamples, CsvError> {
    let p = || path.to_path_buf();
    let mut lines =
        text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().ok_or_else(|| CsvError::Empty { path: p() })?;
    let sep = [',', ';', '\t'].into_iter().find(|&c| header.contains(c)).unwrap_or(',');
    let names: Vec<String> = header.split(sep).map(normalise).collect();
    let mut index = [0usize; 8];
    for (k, (column, accepted)) in COLUMNS.iter().enumerate() {
        let hits: Vec<usize> = (0..names.len()).filter(|&i| accepted.contains(&names[i].as_str())).collect();
        match hits.as_slice() {
            [] => {
                return Err(CsvError::MissingColumn {
                    path: p(),
                    line: header_line,
                    column,
                    accepted: accepted.to_vec(),
                    header: header.to_owned(),
                });
            }
            [i] => index[k] = *i,
            [a, b, ..] => {
                return Err(CsvError::DuplicateColumn {
                    path: p(),
                    line: header_line,
                    column,
                    first: a + 1,
                    second: b + 1,
                });
            }
        }
    }
    let needed = index.iter().max().map_or(0, |m| m + 1);
    let (mut times, mut poses, mut rows) = (Vec::new(), Vec::new(), Vec::new());
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(sep).map(str::trim).collect();
        if fields.len() < needed {
            return Err(CsvError::ShortRow { path: p(), line, found: fields.len(), needed });
        }
        let mut v = [0.0; 8];
        for (k, &i) in index.iter().enumerate() {
            let text = fields[i].trim_matches('"');
            let x: f64 = text.parse().map_err(|_| CsvError::NotANumber {
                path: p(),
                line,
                column: COLUMNS[k].0,
                text: text.to_owned(),
            })?;
            if !x.is_finite() {
                return Err(CsvError::NonFinite { path: p(), line, column: COLUMNS[k].0, value: x });
            }
            v[k] = x;
        }
        times.push(v[0]);
        poses.push(Pose {
            rotation: DQuat::from_xyzw(v[5], v[6], v[7], v[4]),
            translation: DVec3::new(v[1], v[2], v[3]),
        });
        rows.push(line);
    }
    PoseSamples::new(times, poses).map_err(|error| {
        let line = match &error {
            SampleError::NonFinite { index, .. }
            | SampleError::TimeNotIncreasing { index, .. }
            | SampleError::ZeroRotation { index } => rows[*index],
            _ => header_line,
        };
        CsvError::Samples { path: p(), line, error }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(text: &str) -> Result<PoseSamples, CsvError> {
        parse(Path::new("poses.csv"), text)
    }

    #[test]
    fn columns_are_found_by_name_in_any_order() {
        let s = parse_str(
            "# exported by a robot\nqx; qy; qz; q0; \"Time (s)\"; x [m]; y; z; extra\n\
             0;0;0;1; 0.0; 1;2;3; 9\n\n0;0;1;0; 0.5; 4;5;6; 9\n",
        )
        .unwrap();
        assert_eq!(s.times(), &[0.0, 0.5]);
        assert_eq!(s.poses()[1].translation, DVec3::new(4.0, 5.0, 6.0));
        // qz = 1, scalar 0: a half turn about z.
        assert!(s.poses()[1].rotation.abs_diff_eq(DQuat::from_rotation_z(std::f64::consts::PI), 1e-15));
    }

    #[test]
    fn errors_name_the_file_line_and_column() {
        let e = parse_str("time,x,y,z,qw,qx,qy\n").unwrap_err();
        assert!(matches!(e, CsvError::MissingColumn { column: "qz", line: 1, .. }), "{e:?}");
        assert!(e.to_string().starts_with("poses.csv: line 1"), "{e}");
        let h = "t,x,y,z,qw,qx,qy,qz\n";
        let e = parse_str(&format!("{h}0,0,0,0,1,0,0,0\n1,0,zero,0,1,0,0,0\n")).unwrap_err();
        assert_eq!(e.to_string(), "poses.csv: line 3, column y: \"zero\" is not a number");
        let e = parse_str(&format!("{h}0,0,0,0,1,0,0,0\n1,0,0,inf,1,0,0,0\n")).unwrap_err();
        assert!(matches!(e, CsvError::NonFinite { line: 3, column: "z", .. }), "{e:?}");
        let e = parse_str(&format!("{h}0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n")).unwrap_err();
        assert!(
            matches!(e, CsvError::Samples { line: 4, error: SampleError::TimeNotIncreasing { index: 2, .. }, .. }),
            "{e:?}"
        );
        let e = parse_str(&format!("{h}0,0,0,0,1,0,0,0\n1,0,0,0,0,0,0,0\n")).unwrap_err();
        assert!(matches!(e, CsvError::Samples { line: 3, error: SampleError::ZeroRotation { .. }, .. }), "{e:?}");
        let e = parse_str(&format!("{h}0,0,0,0,1,0,0\n")).unwrap_err();
        assert!(matches!(e, CsvError::ShortRow { line: 2, found: 7, needed: 8, .. }), "{e:?}");
        let e = parse_str(&format!("{h}0,0,0,0,1,0,0,0\n")).unwrap_err();
        assert!(matches!(e, CsvError::Samples { error: SampleError::TooFew { count: 1 }, .. }), "{e:?}");
        assert!(matches!(parse_str("t,time,x,y,z,qw,qx,qy,qz\n"), Err(CsvError::DuplicateColumn { .. })));
        assert!(matches!(parse_str("\n# nothing\n"), Err(CsvError::Empty { .. })));
    }
}
