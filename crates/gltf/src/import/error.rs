//! The error of [`crate::import()`]: every variant names the file and, where there is one, the
//! node, the animation channel and the index of the offending sample.

use std::fmt;
use std::path::PathBuf;

/// One animation channel, as errors name it: `animation "walk", channel 1 (rotation of node
/// "Cube")`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChannelRef {
    /// The animation's name (or `#index` when it has none).
    pub animation: String,
    /// The channel's index in the animation.
    pub channel: usize,
    /// `"translation"`, `"rotation"` or `"scale"`.
    pub property: &'static str,
    /// The targeted node's name (or `#index`).
    pub node: String,
}

impl fmt::Display for ChannelRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "animation \"{}\", channel {} ({} of node \"{}\")",
            self.animation, self.channel, self.property, self.node
        )
    }
}

/// Why an animation could not be imported. Nothing is written when an import fails.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The file cannot be read.
    #[error("{}: cannot read: {error}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        error: std::io::Error,
    },
    /// The file is not a glTF 2.0 asset: a broken GLB container or malformed JSON.
    #[error("{}: not a glTF 2.0 file: {reason}", .path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A buffer's data cannot be had (missing external file, bad data URI, too short).
    #[error("{}: buffer {buffer}: {reason}", .path.display())]
    Buffer {
        /// The file.
        path: PathBuf,
        /// The buffer's index.
        buffer: usize,
        /// What is wrong.
        reason: String,
    },
    /// The file has no animation at all.
    #[error("{}: the file has no animation", .path.display())]
    NoAnimation {
        /// The file.
        path: PathBuf,
    },
    /// No animation has the name asked for.
    #[error("{}: no animation is named \"{name}\" (the file has: {})", .path.display(), list(.available))]
    AnimationNotFound {
        /// The file.
        path: PathBuf,
        /// The name asked for.
        name: String,
        /// The animations' names.
        available: Vec<String>,
    },
    /// No node has the name asked for.
    #[error("{}: no node is named \"{name}\" (the file has: {})", .path.display(), list(.available))]
    NodeNotFound {
        /// The file.
        path: PathBuf,
        /// The name asked for.
        name: String,
        /// The nodes' names.
        available: Vec<String>,
    },
    /// Several nodes have the name asked for.
    #[error("{}: {count} nodes are named \"{name}\"; the name must pick one node", .path.display())]
    AmbiguousNode {
        /// The file.
        path: PathBuf,
        /// The name.
        name: String,
        /// How many nodes have it.
        count: usize,
    },
    /// No node was named and the animation moves several.
    #[error(
        "{}: animation \"{animation}\" moves several nodes ({}); choose one with --node",
        .path.display(), list(.nodes)
    )]
    SeveralAnimatedNodes {
        /// The file.
        path: PathBuf,
        /// The animation.
        animation: String,
        /// The nodes it moves.
        nodes: Vec<String>,
    },
    /// Neither the node nor any of its parents has a translation or rotation channel.
    #[error(
        "{}: node \"{node}\" is not moved by {}: neither it nor a parent has a translation or rotation channel",
        .path.display(), .animation.as_ref().map_or("any animation".to_string(), |a| format!("animation \"{a}\""))
    )]
    NodeNotAnimated {
        /// The file.
        path: PathBuf,
        /// The node.
        node: String,
        /// The animation looked at, `None` when every animation was.
        animation: Option<String>,
    },
    /// An accessor of a channel cannot be read as that channel needs.
    #[error("{}: {channel}: {which} accessor {accessor}: {reason}", .path.display())]
    Accessor {
        /// The file.
        path: PathBuf,
        /// The channel.
        channel: Box<ChannelRef>,
        /// `"input"` (times) or `"output"` (values).
        which: &'static str,
        /// The accessor's index.
        accessor: usize,
        /// What is wrong.
        reason: String,
    },
    /// The sampler's output does not have as many elements as its input needs.
    #[error(
        "{}: {channel}: {interpolation} sampler has {inputs} times but {outputs} values (expected {expected})",
        .path.display()
    )]
    MismatchedLengths {
        /// The file.
        path: PathBuf,
        /// The channel.
        channel: Box<ChannelRef>,
        /// `"LINEAR"`, `"STEP"` or `"CUBICSPLINE"`.
        interpolation: &'static str,
        /// Elements of the input (times).
        inputs: usize,
        /// Elements of the output.
        outputs: usize,
        /// Elements the output needs: the input's count, three times it for CUBICSPLINE.
        expected: usize,
    },
    /// A time or value is NaN or infinite.
    #[error("{}: {channel}: {what} {index} is not finite ({value})", .path.display())]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// The channel.
        channel: Box<ChannelRef>,
        /// `"time"`, `"value"`, `"in-tangent"` or `"out-tangent"`.
        what: &'static str,
        /// The index of the key (not of the accessor element).
        index: usize,
        /// The offending value, as read.
        value: String,
    },
    /// A channel's times do not increase strictly.
    #[error(
        "{}: {channel}: time {index} ({time} s) does not increase over time {} ({previous} s)",
        .path.display(), .index - 1
    )]
    TimesNotIncreasing {
        /// The file.
        path: PathBuf,
        /// The channel.
        channel: Box<ChannelRef>,
        /// The index of the time that does not increase (≥ 1).
        index: usize,
        /// Its predecessor, seconds.
        previous: f64,
        /// The time, seconds.
        time: f64,
    },
    /// A rotation value of zero length.
    #[error("{}: {channel}: rotation value {index} is the zero quaternion", .path.display())]
    ZeroQuaternion {
        /// The file.
        path: PathBuf,
        /// The channel.
        channel: Box<ChannelRef>,
        /// The index of the key.
        index: usize,
    },
    /// A node's transform is not a rotation, a translation and one uniform, constant scale.
    #[error("{}: node \"{node}\" at t = {time} s: {reason}", .path.display())]
    NotRigid {
        /// The file.
        path: PathBuf,
        /// The node (the imported one: its world transform is what must be rigid).
        node: String,
        /// The time, seconds.
        time: f64,
        /// What is wrong.
        reason: String,
    },
    /// Fewer than two distinct sample times.
    #[error("{}: node \"{node}\" has {count} distinct sample time(s); a motion needs at least two", .path.display())]
    TooFewSamples {
        /// The file.
        path: PathBuf,
        /// The node.
        node: String,
        /// The number of distinct times.
        count: usize,
    },
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        return "none".into();
    }
    names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")
}
