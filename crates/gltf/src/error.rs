//! The one error type of the crate.

use std::path::PathBuf;

/// Why an export failed. Each message names what is wrong and, where there is one, the time or
/// the path concerned.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The time range is empty or reversed.
    #[error("empty time range: the motion runs from t = {start} s to t = {end} s; it needs end > start")]
    EmptyTimeRange {
        /// Start, seconds.
        start: f64,
        /// End, seconds.
        end: f64,
    },
    /// The time range has a NaN or infinite bound.
    #[error("non-finite time range: from t = {start} s to t = {end} s")]
    NonFiniteTimeRange {
        /// Start, seconds.
        start: f64,
        /// End, seconds.
        end: f64,
    },
    /// A keyframe time is NaN, infinite or outside the time range.
    #[error("keyframe time t = {time} s is outside the time range [{start}, {end}] s")]
    KeyframeOutsideRange {
        /// The keyframe time, seconds.
        time: f64,
        /// Start of the range, seconds.
        start: f64,
        /// End of the range, seconds.
        end: f64,
    },
    /// An extra sample time ([`crate::ExportOptions::extra_sample_times`]) is NaN, infinite or
    /// outside the time range.
    #[error("extra sample time t = {time} s is outside the time range [{start}, {end}] s")]
    SampleTimeOutsideRange {
        /// The time, seconds.
        time: f64,
        /// Start of the range, seconds.
        start: f64,
        /// End of the range, seconds.
        end: f64,
    },
    /// The source returned a pose with a NaN or infinite component.
    #[error("non-finite pose at t = {time} s: rotation (xyzw) {rotation:?}, translation {translation:?}")]
    NonFinitePose {
        /// Source time, seconds.
        time: f64,
        /// The rotation returned, `xyzw`.
        rotation: [f64; 4],
        /// The translation returned.
        translation: [f64; 3],
    },
    /// The source returned a rotation quaternion that is far from unit length.
    #[error("pose at t = {time} s has a rotation quaternion of length {length}, not a unit quaternion")]
    NonUnitRotation {
        /// Source time, seconds.
        time: f64,
        /// Its length.
        length: f64,
    },
    /// The animation would start at a negative time, which glTF forbids.
    #[error(
        "the animation would start at t = {start} s, but glTF animation times cannot be negative; \
         export with TimeOrigin::Zero to shift it"
    )]
    NegativeStartTime {
        /// Start time, seconds.
        start: f64,
    },
    /// [`crate::PoseSource::scene_size`] is NaN, infinite or negative.
    #[error("invalid scene size {size}: it must be finite and non-negative")]
    InvalidSceneSize {
        /// The value returned.
        size: f64,
    },
    /// An option of [`crate::ExportOptions`] is out of range.
    #[error("invalid export option `{option}`: {reason}")]
    InvalidOption {
        /// The field's name.
        option: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A trajectory cannot be exported.
    #[error("trajectory \"{name}\": {reason}")]
    InvalidTrajectory {
        /// The trajectory's name.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// More samples would be needed than [`crate::ExportOptions::max_samples`] allows.
    #[error(
        "the export needs more than {limit} samples; loosen the tolerance, lower the frame rate \
         or raise max_samples"
    )]
    TooManySamples {
        /// The limit.
        limit: usize,
    },
    /// The progress callback asked to stop.
    #[error("export cancelled")]
    Cancelled,
    /// The asset is larger than glTF's 32-bit byte lengths allow.
    #[error("the {what} is {size} bytes, more than glTF allows (4 GiB)")]
    TooLarge {
        /// Which part.
        what: &'static str,
        /// Its size in bytes.
        size: u64,
    },
    /// Serialising the glTF JSON failed.
    #[error("cannot serialise the glTF JSON: {0}")]
    Json(serde_json::Error),
    /// The path's extension is neither `.glb` nor `.gltf`.
    #[error("cannot tell the format of {}: the file name must end in .glb or .gltf", .path.display())]
    UnsupportedExtension {
        /// The path.
        path: PathBuf,
    },
    /// Writing the file failed.
    #[error("cannot write {}: {error}", .path.display())]
    Io {
        /// The path being written (the destination, or the temporary file next to it).
        path: PathBuf,
        /// The I/O error.
        error: std::io::Error,
    },
}
