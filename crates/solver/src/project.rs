//! The project file: keyframes with their data, as users write and the editor saves them.
//!
//! JSON, quaternions scalar first as in the paper (see `docs/file-formats.md`):
//!
//! ```json
//! {"format": "g3motion-project", "version": 1, "gamma": 230.0,
//!  "keyframes": [{"time": 0.0, "q": [1, 0, 0, 0], "u": null, "u2": null, "u3": null,
//!                 "c": [0, 0, 0], "f": null, "f2": null, "f3": null}, ...]}
//! ```
//!
//! A missing or `null` derivative field is estimated (or, for `u3` with Algorithm 1 on,
//! computed by Algorithm 1). [`Project::from_json`] reports malformed input with the line, the
//! column and the path of the field; [`Project::validate`] reports input that parses but cannot be
//! interpolated (non-finite numbers, zero quaternions, times that do not increase, ...) naming
//! the keyframe and the field.

use crate::segment::RootChoice;
use serde::{Deserialize, Serialize};

/// The value of the `format` field.
pub const FORMAT: &str = "g3motion-project";
/// The current version.
pub const VERSION: u32 = 1;

fn default_format() -> String {
    FORMAT.to_string()
}
fn default_version() -> u32 {
    VERSION
}
fn default_true() -> bool {
    true
}
fn default_gamma() -> f64 {
    1.0
}
fn default_margin() -> f64 {
    0.01
}
fn default_distance() -> f64 {
    1.0
}
fn default_half_extents() -> [f64; 3] {
    [0.5, 0.25, 0.125]
}
fn is_default<T: Default + PartialEq>(x: &T) -> bool {
    *x == T::default()
}

/// One keyframe: a pose and optional derivative data (`None` = estimated).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Keyframe {
    /// Time in seconds (default: the keyframe's index).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
    /// The orientation `Q_i`, scalar first; normalised on input.
    pub q: [f64; 4],
    /// `U_i`.
    #[serde(default)]
    pub u: Option<[f64; 4]>,
    /// `U_i^[2]`.
    #[serde(default)]
    pub u2: Option<[f64; 4]>,
    /// `U_i^[3]`.
    #[serde(default)]
    pub u3: Option<[f64; 4]>,
    /// The centre `C_i`.
    #[serde(default)]
    pub c: [f64; 3],
    /// `f_i`.
    #[serde(default)]
    pub f: Option<[f64; 3]>,
    /// `f_i^[2]`.
    #[serde(default)]
    pub f2: Option<[f64; 3]>,
    /// `f_i^[3]`.
    #[serde(default)]
    pub f3: Option<[f64; 3]>,
}

impl Keyframe {
    /// A keyframe with only a pose.
    pub fn pose(q: [f64; 4], c: [f64; 3]) -> Self {
        Keyframe { time: None, q, u: None, u2: None, u3: None, c, f: None, f2: None, f3: None }
    }
}

/// A smooth motion a project was sampled from, for comparison (the thin curves of Figs 2–3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reference {
    /// Curve (38) of Example 1 at `s = time`.
    PaperCurve38,
}

/// How missing derivative data are estimated from the poses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Estimator {
    /// The derivatives of one C^3 quartic spline through all keyframes, fitted to a degree-5
    /// log-map reference ([`crate::spline_estimator`]): every segment admissible by
    /// construction. Keyframes next to rests and of planar segments take the log map's data.
    /// The default.
    #[default]
    Spline,
    /// One polynomial per keyframe in the log map, exact on constant-speed turns, aware of rests
    /// and of single-axis turns ([`crate::logmap`]).
    LogMap,
    /// The paper's Example 4: local polynomials on five keyframes in the quaternion components,
    /// normalised ([`crate::estimate`]).
    PaperLocal,
}

/// A project: the keyframes and the settings of the construction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Project {
    /// Always `"g3motion-project"`.
    #[serde(default = "default_format")]
    pub format: String,
    /// The format version, 1.
    #[serde(default = "default_version")]
    pub version: u32,
    /// A name shown in the editor.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    /// `gamma` of Algorithm 1.
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Whether Algorithm 1 computes every `U^[3]` (replacing given ones) and repairs (37).
    /// Off: given `U^[3]` are used and missing ones estimated.
    #[serde(default = "default_true")]
    pub algorithm1: bool,
    /// The distance used at the last knot by Algorithm 1 (1 in the paper).
    #[serde(default = "default_distance")]
    pub last_knot_distance: f64,
    /// How Algorithm 1 places `U^[3]` in the regions of Theorem 2.
    #[serde(default, skip_serializing_if = "is_default")]
    pub u3_rule: crate::prepare::U3Mode,
    /// The margin of the nearest and repair rules, relative to the point moved.
    #[serde(default = "default_margin")]
    pub margin: f64,
    /// How missing derivative data are estimated.
    #[serde(default, skip_serializing_if = "is_default")]
    pub estimator: Estimator,
    /// Per-segment root choices (`segments[l - 1]` for segment `l`); absent = minimal length.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub root_choices: Vec<Option<RootChoice>>,
    /// Half extents of the cuboid shown and exported.
    #[serde(default = "default_half_extents")]
    pub cuboid_half_extents: [f64; 3],
    /// The cuboid's centre in body coordinates (for spherical motions, as in the paper's
    /// figures, the cuboid sits away from the centre of rotation).
    #[serde(default, skip_serializing_if = "is_default")]
    pub cuboid_offset: [f64; 3],
    /// The motion the keyframes were sampled from, if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<Reference>,
    /// Body points whose trajectories are shown and exported (body coordinates).
    #[serde(default, skip_serializing_if = "is_default")]
    pub body_points: Vec<[f64; 3]>,
    /// The keyframes, at least two.
    pub keyframes: Vec<Keyframe>,
}

impl Default for Project {
    fn default() -> Self {
        Project {
            format: FORMAT.into(),
            version: VERSION,
            name: String::new(),
            gamma: default_gamma(),
            algorithm1: true,
            last_knot_distance: 1.0,
            u3_rule: Default::default(),
            margin: default_margin(),
            estimator: Estimator::default(),
            root_choices: Vec::new(),
            cuboid_half_extents: default_half_extents(),
            cuboid_offset: [0.0; 3],
            reference: None,
            body_points: Vec::new(),
            keyframes: Vec::new(),
        }
    }
}

/// A project file that cannot be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProjectError {
    /// Malformed JSON or a field of the wrong type.
    #[error("line {line}, column {column}: {path}: {message}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The path of the field, e.g. `keyframes[2].q`.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A field with a wrong value.
    #[error("{path}: {message}")]
    Invalid {
        /// The path of the field, e.g. `keyframes[2].q`.
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// Input that parses but cannot be interpolated.
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum InputError {
    /// Fewer than two keyframes.
    #[error("a motion needs at least two keyframes, got {count}")]
    TooFewKeyframes {
        /// How many there are.
        count: usize,
    },
    /// A NaN or infinite number.
    #[error("keyframe {keyframe}: field {field} is not finite")]
    NonFinite {
        /// The keyframe.
        keyframe: usize,
        /// The field.
        field: &'static str,
    },
    /// `Q_i = 0`.
    #[error("keyframe {keyframe}: the orientation quaternion q is zero")]
    ZeroQuaternion {
        /// The keyframe.
        keyframe: usize,
    },
    /// Times must increase.
    #[error("keyframe {keyframe}: time {time} does not increase over the previous keyframe's")]
    TimeNotIncreasing {
        /// The keyframe.
        keyframe: usize,
        /// Its time.
        time: f64,
    },
    /// Either every keyframe has a time or none.
    #[error("keyframe {keyframe} has no time while others have one: give all times or none")]
    MissingTime {
        /// The keyframe.
        keyframe: usize,
    },
    /// A setting that must be finite.
    #[error("{field} must be finite")]
    NonFiniteSetting {
        /// The setting.
        field: &'static str,
    },
    /// A setting out of range.
    #[error("{field} = {value} must be positive and finite")]
    BadSetting {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

impl Project {
    /// Parses a project from JSON.
    ///
    /// # Errors
    /// [`ProjectError::Syntax`] with line, column and field path; [`ProjectError::Invalid`] for a
    /// wrong `format` or an unsupported `version`.
    pub fn from_json(text: &str) -> Result<Self, ProjectError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let p: Project = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            ProjectError::Syntax {
                line: inner.line(),
                column: inner.column(),
                path: if path.is_empty() || path == "." { "(top level)".into() } else { path },
                message: strip_position(&inner.to_string()),
            }
        })?;
        if p.format != FORMAT {
            return Err(ProjectError::Invalid {
                path: "format".into(),
                message: format!("expected \"{FORMAT}\", found \"{}\"", p.format),
            });
        }
        if p.version != VERSION {
            return Err(ProjectError::Invalid {
                path: "version".into(),
                message: format!("version {} is not supported (this build reads version {VERSION})", p.version),
            });
        }
        Ok(p)
    }

    /// The project as pretty JSON.
    ///
    /// # Errors
    /// Never for a project with finite numbers; serde_json refuses NaN and infinities.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        crate::json::to_string(self)
    }

    /// Checks that the project can be interpolated: at least two keyframes, finite numbers,
    /// non-zero orientations, increasing times, positive settings. (Equal consecutive
    /// orientations are a rest, solved by [`crate::special`].)
    ///
    /// # Errors
    /// The first problem found, naming the keyframe and the field.
    pub fn validate(&self) -> Result<(), InputError> {
        for (field, value) in
            [("gamma", self.gamma), ("last_knot_distance", self.last_knot_distance), ("margin", self.margin)]
        {
            if !(value > 0.0 && value.is_finite()) {
                return Err(InputError::BadSetting { field, value });
            }
        }
        if self.cuboid_offset.iter().chain(self.body_points.iter().flatten()).any(|x| !x.is_finite()) {
            return Err(InputError::NonFiniteSetting {
                field: if self.cuboid_offset.iter().any(|x| !x.is_finite()) { "cuboid_offset" } else { "body_points" },
            });
        }
        for e in &self.cuboid_half_extents {
            if !(*e > 0.0 && e.is_finite()) {
                return Err(InputError::BadSetting { field: "cuboid_half_extents", value: *e });
            }
        }
        let n = self.keyframes.len();
        if n < 2 {
            return Err(InputError::TooFewKeyframes { count: n });
        }
        let any_time = self.keyframes.iter().any(|k| k.time.is_some());
        for (i, k) in self.keyframes.iter().enumerate() {
            let fin4 = |v: &[f64; 4]| v.iter().all(|x| x.is_finite());
            let fin3 = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
            let checks: [(&'static str, bool); 9] = [
                ("time", k.time.is_none_or(f64::is_finite)),
                ("q", fin4(&k.q)),
                ("u", k.u.as_ref().is_none_or(fin4)),
                ("u2", k.u2.as_ref().is_none_or(fin4)),
                ("u3", k.u3.as_ref().is_none_or(fin4)),
                ("c", fin3(&k.c)),
                ("f", k.f.as_ref().is_none_or(fin3)),
                ("f2", k.f2.as_ref().is_none_or(fin3)),
                ("f3", k.f3.as_ref().is_none_or(fin3)),
            ];
            if let Some((field, _)) = checks.iter().find(|(_, ok)| !ok) {
                return Err(InputError::NonFinite { keyframe: i, field });
            }
            let qn = k.q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if qn == 0.0 || !qn.is_finite() {
                return Err(InputError::ZeroQuaternion { keyframe: i });
            }
            if any_time && k.time.is_none() {
                return Err(InputError::MissingTime { keyframe: i });
            }
            if i > 0 {
                let p = &self.keyframes[i - 1];
                if let (Some(t0), Some(t1)) = (p.time, k.time)
                    && t1 <= t0
                {
                    return Err(InputError::TimeNotIncreasing { keyframe: i, time: t1 });
                }
            }
        }
        Ok(())
    }

    /// The time of keyframe `i`: its own, or `i`.
    pub fn time(&self, i: usize) -> f64 {
        self.keyframes[i].time.unwrap_or(i as f64)
    }

    /// The root choice the project names for segment `l` (1-based), if any.
    pub fn explicit_root_choice(&self, l: usize) -> Option<RootChoice> {
        self.root_choices.get(l - 1).copied().flatten()
    }

    /// The root choice for segment `l` (1-based): the project's, or the paper's minimal
    /// length. ([`crate::motion::Motion::new`] defaults to
    /// [`crate::prepare::Prepared::root_choice`] instead, which knows the estimator's data.)
    pub fn root_choice(&self, l: usize) -> RootChoice {
        self.explicit_root_choice(l).unwrap_or_default()
    }
}

/// serde_json appends " at line L column C" to its messages; the position is reported apart.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimal_project_parses_with_defaults() {
        let p = Project::from_json(r#"{"keyframes": [{"q": [1,0,0,0]}, {"q": [0,1,0,0], "c": [1,2,3]}]}"#).unwrap();
        assert_eq!(p.keyframes.len(), 2);
        assert!(p.algorithm1);
        assert_eq!(p.keyframes[1].c, [1.0, 2.0, 3.0]);
        assert!(p.validate().is_ok());
    }

    #[test]
    fn syntax_error_names_line_column_and_field() {
        let text = "{\"keyframes\": [\n {\"q\": [1,0,0,0]},\n {\"q\": [0,1,\"x\",0]}\n]}";
        match Project::from_json(text) {
            Err(ProjectError::Syntax { line, path, .. }) => {
                assert_eq!(line, 3);
                assert_eq!(path, "keyframes[1].q[2]");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn unknown_field_is_refused() {
        let e = Project::from_json(r#"{"gama": 3, "keyframes": []}"#).unwrap_err();
        assert!(e.to_string().contains("gama"), "{e}");
    }

    #[test]
    fn validation_errors_name_the_keyframe() {
        let mut p = Project::from_json(r#"{"keyframes": [{"q": [1,0,0,0]}, {"q": [0,1,0,0]}]}"#).unwrap();
        p.keyframes[1].q = [-1.0, 0.0, 0.0, 0.0];
        assert_eq!(p.validate(), Ok(()), "equal orientations are a rest");
        p.keyframes[1].q = [0.0; 4];
        assert_eq!(p.validate(), Err(InputError::ZeroQuaternion { keyframe: 1 }));
        p.keyframes[1].q = [0.0, 1.0, 0.0, 0.0];
        p.keyframes[1].u2 = Some([f64::NAN, 0.0, 0.0, 0.0]);
        assert_eq!(p.validate(), Err(InputError::NonFinite { keyframe: 1, field: "u2" }));
        p.keyframes.truncate(1);
        assert_eq!(p.validate(), Err(InputError::TooFewKeyframes { count: 1 }));
    }
}
