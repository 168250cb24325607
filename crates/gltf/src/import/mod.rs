//! Import of one node's motion from a glTF 2.0 animation (`.glb` or `.gltf`).
//!
//! [`import()`] reads the node's `translation`, `rotation` (and `scale`) channels — `LINEAR`,
//! `STEP` and `CUBICSPLINE` samplers, see [`track`] — and those of its parents, and returns the
//! node's **world** pose at every key time of any of those channels (the union of their time
//! arrays, plus [`CUBIC_SUBDIVISIONS`] − 1 times between the keys of a `CUBICSPLINE` channel; each
//! channel is evaluated at the others' times by its own interpolation).
//!
//! # Frames
//! * **World:** glTF is y-up, the editor z-up. The world pose from the file is mapped with the
//!   rotation of +90° about +x, `(x, y, z)_glTF ↦ (x, −z, y)_editor`, the inverse of the
//!   exporter's root node ([`crate::Z_UP_TO_Y_UP_XYZW`]). A file written by `g3motion export`
//!   therefore comes back in the editor's frame exactly (up to `f32`), its root node undone.
//! * **Body:** the node's own local frame, the frame its mesh is modelled in. Blender's exporter
//!   writes meshes y-up too, so a Blender object's local frame is this one rotated: Blender's
//!   world rotation is `R · X⁻¹` with `R` the imported rotation and `X` the +90° turn about +x.
//! * Rotations are glam quaternions (`DQuat`) here, converted from glTF's `xyzw` where they are
//!   read; consecutive ones are made sign-continuous (dot product ≥ 0).
//!
//! The world transform of the node must be rigid up to one uniform, constant scale (checked to
//! a relative 1e-5); the scale is returned apart ([`ImportedAnimation::scale`]).

// `!(x > 0.0)` is deliberate: it is true for NaN, so invalid values fail the checks.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod accessor;
mod container;
mod error;
pub mod track;

pub use error::{ChannelRef, ImportError};

use std::path::{Path, PathBuf};

use glam::{DMat3, DMat4, DQuat, DVec3};
use gltf_json as json;
use json::animation::Property;
use json::validation::Checked;

use crate::Pose;
use container::Asset;
use track::{Target, Track};

/// Samples per key interval of a `CUBICSPLINE` channel: its keys and `CUBIC_SUBDIVISIONS − 1`
/// equally spaced times between each two. A cubic spline's shape between its keys is part of the
/// file (unlike LINEAR's slerp, which only joins the samples, with kinks at them), so it is
/// sampled too: the keyframes at every sample then follow the curve, and thinning keeps
/// keyframes between the keys only where the G^3 motion would leave the tolerance. (Blender's
/// exporter writes CUBICSPLINE when its sampling is off; on the round trip of
/// `tests/gltf-consumers/blender_roundtrip.py` the key times alone leave the thinned motion
/// 7.6e-2 rad from Blender's curves.)
pub const CUBIC_SUBDIVISIONS: usize = 4;

/// Which node and animation to read.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ImportOptions {
    /// The node's name; `None`: the one node the animation moves (an error if it moves several).
    pub node: Option<String>,
    /// The animation's name; `None`: the first animation that moves the node (or, without a
    /// node, the first that moves any node).
    pub animation: Option<String>,
}

/// A node's motion read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedAnimation {
    /// The file.
    pub path: PathBuf,
    /// The node's name (`#index` when it has none).
    pub node: String,
    /// The animation's name (`#index` when it has none).
    pub animation: String,
    /// Sample times, seconds, strictly increasing (the file's `f32` times widened).
    pub times: Vec<f64>,
    /// The node's world pose at each time, in the editor's z-up frame (see the module docs).
    pub poses: Vec<Pose>,
    /// The node's uniform world scale (1 for a rigid node).
    pub scale: f64,
    /// The bounding box `(min, max)` of the node's mesh in its local (body) frame, scaled by
    /// [`ImportedAnimation::scale`], from the `POSITION` accessors' `min`/`max`; `None` without a
    /// mesh.
    pub mesh_bounds: Option<([f64; 3], [f64; 3])>,
    /// One line per channel read: `rotation of "Cube": CUBICSPLINE, 48 keys`.
    pub channels: Vec<String>,
}

pub(crate) fn animation_name(root: &json::Root, i: usize) -> String {
    root.animations.get(i).and_then(|a| a.name.clone()).unwrap_or_else(|| format!("#{i}"))
}

pub(crate) fn node_name(root: &json::Root, i: usize) -> String {
    root.nodes.get(i).and_then(|n| n.name.clone()).unwrap_or_else(|| format!("#{i}"))
}

/// The nodes a channel of animation `a` moves rigidly (translation, rotation or scale).
fn moved_nodes(root: &json::Root, a: usize) -> Vec<usize> {
    let mut nodes: Vec<usize> = root.animations[a]
        .channels
        .iter()
        .filter(|c| {
            matches!(c.target.path, Checked::Valid(Property::Translation | Property::Rotation | Property::Scale))
        })
        .map(|c| c.target.node.value())
        .filter(|&n| n < root.nodes.len())
        .collect();
    nodes.sort_unstable();
    nodes.dedup();
    nodes
}

/// The chain of nodes from a scene root down to `node` (inclusive). A cycle in the hierarchy
/// (invalid glTF) stops the walk after as many steps as there are nodes.
fn chain(root: &json::Root, node: usize) -> Vec<usize> {
    let mut parent = vec![None; root.nodes.len()];
    for (i, n) in root.nodes.iter().enumerate() {
        for c in n.children.iter().flatten() {
            if let Some(p) = parent.get_mut(c.value()) {
                *p = Some(i);
            }
        }
    }
    let mut out = vec![node];
    let mut at = node;
    while let Some(Some(p)) = parent.get(at) {
        if out.len() > root.nodes.len() {
            break;
        }
        out.push(*p);
        at = *p;
    }
    out.reverse();
    out
}

/// A node's static transform as (translation, rotation, scale), `f64`.
fn static_trs(node: &json::Node) -> (DVec3, DQuat, DVec3) {
    if let Some(m) = node.matrix {
        let m = DMat4::from_cols_array(&m.map(f64::from));
        let (s, r, t) = m.to_scale_rotation_translation();
        return (t, r, s);
    }
    let t = node.translation.map_or(DVec3::ZERO, |v| DVec3::from_array(v.map(f64::from)));
    let r = node.rotation.map_or(DQuat::IDENTITY, |q| {
        let q = DQuat::from_array(q.0.map(f64::from));
        if q.length() > 1e-6 { q.normalize() } else { DQuat::IDENTITY }
    });
    let s = node.scale.map_or(DVec3::ONE, |v| DVec3::from_array(v.map(f64::from)));
    (t, r, s)
}

/// Splits a world matrix into a rotation, a translation and a uniform scale, or says why not.
fn rigid(m: &DMat4) -> Result<(DQuat, DVec3, f64), String> {
    let a = DMat3::from_mat4(*m);
    let cols = [a.x_axis, a.y_axis, a.z_axis];
    let len = cols.map(DVec3::length);
    let mean = (len[0] + len[1] + len[2]) / 3.0;
    if !(mean > 1e-12) || !mean.is_finite() {
        return Err(format!("the world transform is degenerate (scale {mean})"));
    }
    if len.iter().any(|l| (l - mean).abs() > 1e-5 * mean) {
        return Err(format!("the world scale is not uniform ({:.6}, {:.6}, {:.6})", len[0], len[1], len[2]));
    }
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        if cols[i].dot(cols[j]).abs() > 1e-5 * mean * mean {
            return Err("the world transform shears (its axes are not orthogonal)".into());
        }
    }
    if a.determinant() < 0.0 {
        return Err("the world transform mirrors (negative determinant)".into());
    }
    Ok((DQuat::from_mat3(&(a * (1.0 / mean))).normalize(), m.w_axis.truncate(), mean))
}

/// The bounding box of a mesh's `POSITION` accessors, from their `min`/`max`.
fn mesh_bounds(root: &json::Root, node: usize) -> Option<([f64; 3], [f64; 3])> {
    let mesh = root.meshes.get(root.nodes.get(node)?.mesh?.value())?;
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for p in &mesh.primitives {
        let Some(acc) = p.attributes.get(&Checked::Valid(json::mesh::Semantic::Positions)) else { continue };
        let Some(acc) = root.accessors.get(acc.value()) else { continue };
        let three = |v: &Option<json::Value>| -> Option<DVec3> {
            let a = v.as_ref()?.as_array()?;
            let c: Vec<f64> = a.iter().filter_map(json::Value::as_f64).collect();
            (c.len() == 3).then(|| DVec3::new(c[0], c[1], c[2]))
        };
        if let (Some(mn), Some(mx)) = (three(&acc.min), three(&acc.max)) {
            lo = lo.min(mn);
            hi = hi.max(mx);
        }
    }
    (lo.is_finite() && hi.is_finite()).then(|| (lo.to_array(), hi.to_array()))
}

fn pick_node(path: &Path, root: &json::Root, name: &str) -> Result<usize, ImportError> {
    let hits: Vec<usize> = (0..root.nodes.len()).filter(|&i| root.nodes[i].name.as_deref() == Some(name)).collect();
    match hits.len() {
        1 => Ok(hits[0]),
        0 => Err(ImportError::NodeNotFound {
            path: path.to_path_buf(),
            name: name.to_owned(),
            available: (0..root.nodes.len()).map(|i| node_name(root, i)).collect(),
        }),
        count => Err(ImportError::AmbiguousNode { path: path.to_path_buf(), name: name.to_owned(), count }),
    }
}

/// Reads one node's world motion from the glTF file at `path`.
///
/// # Errors
/// [`ImportError`], naming the file and, where there is one, the node, the channel and the index
/// of the key: an unreadable or malformed file, no animation, a node or animation not found, a
/// sampler whose output length does not match its input, non-finite numbers, times that do not
/// increase, zero rotations, a world transform that is not rigid, fewer than two times.
pub fn import(path: &Path, opts: &ImportOptions) -> Result<ImportedAnimation, ImportError> {
    let asset = container::read(path)?;
    read_motion(path, &asset, opts)
}

fn read_motion(path: &Path, asset: &Asset, opts: &ImportOptions) -> Result<ImportedAnimation, ImportError> {
    let root = &asset.root;
    let p = || path.to_path_buf();
    if root.animations.is_empty() {
        return Err(ImportError::NoAnimation { path: p() });
    }
    let node = opts.node.as_deref().map(|n| pick_node(path, root, n)).transpose()?;
    let moves = |a: usize, node: usize| {
        let moved = moved_nodes(root, a);
        chain(root, node).iter().any(|n| moved.contains(n))
    };
    let animation = match (&opts.animation, node) {
        (Some(name), _) => (0..root.animations.len()).find(|&a| animation_name(root, a) == *name).ok_or_else(|| {
            ImportError::AnimationNotFound {
                path: p(),
                name: name.clone(),
                available: (0..root.animations.len()).map(|a| animation_name(root, a)).collect(),
            }
        })?,
        (None, Some(n)) => (0..root.animations.len())
            .find(|&a| moves(a, n))
            .ok_or_else(|| ImportError::NodeNotAnimated { path: p(), node: node_name(root, n), animation: None })?,
        (None, None) => (0..root.animations.len())
            .find(|&a| !moved_nodes(root, a).is_empty())
            .ok_or_else(|| ImportError::NoAnimation { path: p() })?,
    };
    let node = match node {
        Some(n) => n,
        None => {
            let moved = moved_nodes(root, animation);
            match moved.as_slice() {
                [n] => *n,
                [] => return Err(ImportError::NoAnimation { path: p() }),
                many => {
                    return Err(ImportError::SeveralAnimatedNodes {
                        path: p(),
                        animation: animation_name(root, animation),
                        nodes: many.iter().map(|&n| node_name(root, n)).collect(),
                    });
                }
            }
        }
    };
    let name = node_name(root, node);
    let chain = chain(root, node);
    let mut tracks = Vec::new();
    for (c, ch) in root.animations[animation].channels.iter().enumerate() {
        if chain.contains(&ch.target.node.value())
            && let Some(track) = Track::read(path, asset, animation, c)?
        {
            tracks.push(track);
        }
    }
    if !tracks.iter().any(|t| t.target != Target::Scale) {
        return Err(ImportError::NodeNotAnimated {
            path: p(),
            node: name,
            animation: Some(animation_name(root, animation)),
        });
    }
    let mut times: Vec<f64> = tracks.iter().flat_map(|t| t.times.iter().copied()).collect();
    for t in tracks.iter().filter(|t| t.is_cubic()) {
        for w in t.times.windows(2) {
            times.extend((1..CUBIC_SUBDIVISIONS).map(|j| w[0] + (w[1] - w[0]) * j as f64 / CUBIC_SUBDIVISIONS as f64));
        }
    }
    times.sort_by(f64::total_cmp);
    times.dedup();
    if times.len() < 2 {
        return Err(ImportError::TooFewSamples { path: p(), node: name, count: times.len() });
    }
    let statics: Vec<_> = chain.iter().map(|&n| static_trs(&root.nodes[n])).collect();
    let to_editor = DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2);
    let mut poses: Vec<Pose> = Vec::with_capacity(times.len());
    let mut scale0 = None;
    for &t in &times {
        let mut world = DMat4::IDENTITY;
        for (&n, &(mut tr, mut r, mut s)) in chain.iter().zip(&statics) {
            for track in tracks.iter().filter(|k| k.node == n) {
                match track.target {
                    Target::Translation => tr = track.vec3(t),
                    Target::Rotation => r = track.rotation(t),
                    Target::Scale => s = track.vec3(t),
                }
            }
            world *= DMat4::from_scale_rotation_translation(s, r, tr);
        }
        let (r, tr, s) =
            rigid(&world).map_err(|reason| ImportError::NotRigid { path: p(), node: name.clone(), time: t, reason })?;
        let s0 = *scale0.get_or_insert(s);
        if (s - s0).abs() > 1e-5 * s0 {
            return Err(ImportError::NotRigid {
                path: p(),
                node: name,
                time: t,
                reason: format!("the world scale changes over time ({s0} at the start, {s} here)"),
            });
        }
        let mut rotation = to_editor * r;
        if poses.last().is_some_and(|prev| prev.rotation.dot(rotation) < 0.0) {
            rotation = -rotation;
        }
        poses.push(Pose { rotation, translation: to_editor * tr });
    }
    let scale = scale0.unwrap_or(1.0);
    let channels = tracks
        .iter()
        .map(|t| {
            format!(
                "{} of \"{}\": {}, {} keys",
                match t.target {
                    Target::Translation => "translation",
                    Target::Rotation => "rotation",
                    Target::Scale => "scale",
                },
                node_name(root, t.node),
                t.interpolation_name(),
                t.times.len()
            )
        })
        .collect();
    Ok(ImportedAnimation {
        path: p(),
        node: name,
        animation: animation_name(root, animation),
        times,
        poses,
        scale,
        mesh_bounds: mesh_bounds(root, node).map(|(lo, hi)| (lo.map(|c| c * scale), hi.map(|c| c * scale))),
        channels,
    })
}

#[cfg(test)]
mod tests;
