//! Building the glTF JSON document and its binary buffer from the samples.
//!
//! Layout of the buffer: one buffer view per accessor, each starting on a 4-byte boundary, none
//! with a `byteStride` (data is tightly packed; animation accessors must not have one). Views of
//! vertex attributes carry target `ARRAY_BUFFER`, the index view `ELEMENT_ARRAY_BUFFER`, the
//! animation views no target.

use std::collections::BTreeMap;

use glam::DVec3;
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use json::{Index, accessor, animation, buffer, material, mesh};

use crate::sampling::Sampled;
use crate::{ExportError, ExportOptions, Key, Sampling, Z_UP_TO_Y_UP_XYZW};

/// The document, its buffer, and where the animated node is.
pub(crate) struct Built {
    pub root: json::Root,
    pub bin: Vec<u8>,
    pub animated_node: usize,
}

fn invalid(option: &'static str, reason: impl Into<String>) -> ExportError {
    ExportError::InvalidOption { option, reason: reason.into() }
}

fn check_colour(option: &'static str, c: &[f32; 4]) -> Result<(), ExportError> {
    if c.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)) {
        Ok(())
    } else {
        Err(invalid(option, format!("{c:?} has a component outside [0, 1]")))
    }
}

/// Checks the options before any sampling is done.
pub(crate) fn validate_options(opts: &ExportOptions) -> Result<(), ExportError> {
    match opts.sampling {
        Sampling::FixedRate { fps } => {
            if !(fps.is_finite() && fps > 0.0) {
                return Err(invalid("sampling.fps", format!("{fps} is not a positive frame rate")));
            }
        }
        Sampling::Adaptive { rotation_tol_rad, position_tol_rel } => {
            if !(rotation_tol_rad.is_finite() && rotation_tol_rad > 0.0) {
                return Err(invalid("sampling.rotation_tol_rad", format!("{rotation_tol_rad} is not positive")));
            }
            if !(position_tol_rel.is_finite() && position_tol_rel > 0.0) {
                return Err(invalid("sampling.position_tol_rel", format!("{position_tol_rel} is not positive")));
            }
        }
    }
    if !opts.cuboid_half_extents.iter().all(|h| h.is_finite() && *h > 0.0) {
        return Err(invalid(
            "cuboid_half_extents",
            format!("{:?} must be finite and positive", opts.cuboid_half_extents),
        ));
    }
    check_colour("cuboid_colour", &opts.cuboid_colour)?;
    check_colour("keyframe_cuboid_colour", &opts.keyframe_cuboid_colour)?;
    if let Some(fps) = opts.fps_hint
        && !(fps.is_finite() && fps > 0.0)
    {
        return Err(invalid("fps_hint", format!("{fps} is not a positive frame rate")));
    }
    if opts.max_samples < 2 {
        return Err(invalid("max_samples", format!("{} is fewer than the 2 samples of any motion", opts.max_samples)));
    }
    for t in &opts.trajectories {
        let bad = |reason: String| ExportError::InvalidTrajectory { name: t.name.clone(), reason };
        if t.points.len() < 2 {
            return Err(bad(format!("has {} point(s); a line strip needs at least 2", t.points.len())));
        }
        if let Some(i) = t.points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(bad(format!("point {i} is not finite: {:?}", t.points[i])));
        }
        if !t.colour.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)) {
            return Err(bad(format!("colour {:?} has a component outside [0, 1]", t.colour)));
        }
    }
    Ok(())
}

/// Accumulates the binary buffer and the JSON objects that describe it.
struct Doc {
    root: json::Root,
    bin: Vec<u8>,
}

impl Doc {
    fn view(&mut self, bytes: &[u8], target: Option<buffer::Target>, name: &str) -> Index<buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(buffer::View {
            buffer: Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: Some(name.to_owned()),
            target: target.map(Valid),
            extensions: Default::default(),
            extras: Default::default(),
        })
    }

    /// A float accessor of `N`-component elements in its own view, with `min`/`max` computed from
    /// the `f32` values themselves (so they match the data exactly).
    fn floats<const N: usize>(
        &mut self,
        data: &[[f32; N]],
        target: Option<buffer::Target>,
        name: &str,
    ) -> Index<json::Accessor> {
        let mut bytes = Vec::with_capacity(data.len() * N * 4);
        let mut min = [f32::INFINITY; N];
        let mut max = [f32::NEG_INFINITY; N];
        for element in data {
            for (i, &v) in element.iter().enumerate() {
                bytes.extend_from_slice(&v.to_le_bytes());
                min[i] = min[i].min(v);
                max[i] = max[i].max(v);
            }
        }
        let view = self.view(&bytes, target, name);
        let type_ = match N {
            1 => accessor::Type::Scalar,
            2 => accessor::Type::Vec2,
            3 => accessor::Type::Vec3,
            _ => accessor::Type::Vec4,
        };
        let bound = |b: [f32; N]| json::Value::from(b.iter().map(|v| f64::from(*v)).collect::<Vec<f64>>());
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(data.len()),
            component_type: Valid(accessor::GenericComponentType(accessor::ComponentType::F32)),
            type_: Valid(type_),
            min: Some(bound(min)),
            max: Some(bound(max)),
            name: Some(name.to_owned()),
            normalized: false,
            sparse: None,
            extensions: Default::default(),
            extras: Default::default(),
        })
    }

    fn indices_u16(&mut self, data: &[u16], name: &str) -> Index<json::Accessor> {
        let bytes: Vec<u8> = data.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(buffer::Target::ElementArrayBuffer), name);
        let min = data.iter().copied().min().unwrap_or(0);
        let max = data.iter().copied().max().unwrap_or(0);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(data.len()),
            component_type: Valid(accessor::GenericComponentType(accessor::ComponentType::U16)),
            type_: Valid(accessor::Type::Scalar),
            min: Some(json::Value::from(vec![min])),
            max: Some(json::Value::from(vec![max])),
            name: Some(name.to_owned()),
            normalized: false,
            sparse: None,
            extensions: Default::default(),
            extras: Default::default(),
        })
    }

    fn material(&mut self, name: &str, colour: [f32; 4], emissive: bool) -> Index<json::Material> {
        let rgb = [colour[0], colour[1], colour[2]];
        self.root.push(json::Material {
            name: Some(name.to_owned()),
            alpha_mode: Valid(if colour[3] < 1.0 { material::AlphaMode::Blend } else { material::AlphaMode::Opaque }),
            pbr_metallic_roughness: material::PbrMetallicRoughness {
                base_color_factor: material::PbrBaseColorFactor(colour),
                metallic_factor: material::StrengthFactor(0.0),
                roughness_factor: material::StrengthFactor(if emissive { 1.0 } else { 0.55 }),
                ..Default::default()
            },
            emissive_factor: material::EmissiveFactor(if emissive { rgb } else { [0.0; 3] }),
            ..Default::default()
        })
    }

    fn mesh(
        &mut self,
        name: &str,
        attributes: BTreeMap<json::validation::Checked<mesh::Semantic>, Index<json::Accessor>>,
        indices: Option<Index<json::Accessor>>,
        material: Index<json::Material>,
        mode: mesh::Mode,
    ) -> Index<json::Mesh> {
        self.root.push(json::Mesh {
            name: Some(name.to_owned()),
            primitives: vec![mesh::Primitive {
                attributes,
                indices,
                material: Some(material),
                mode: Valid(mode),
                targets: None,
                extensions: Default::default(),
                extras: Default::default(),
            }],
            weights: None,
            extensions: Default::default(),
            extras: Default::default(),
        })
    }
}

/// Vertices (position, flat normal) and counter-clockwise triangles of a cuboid centred on the
/// origin.
pub(crate) fn cuboid(half: [f64; 3]) -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<u16>) {
    let mut positions = Vec::with_capacity(24);
    let mut normals = Vec::with_capacity(24);
    let mut indices = Vec::with_capacity(36);
    let h = DVec3::from_array(half);
    for axis in 0..3 {
        for sign in [1.0, -1.0] {
            let n = DVec3::AXES[axis] * sign;
            // u × v = n, so corners (−u−v, +u−v, +u+v, −u+v) run counter-clockwise seen from outside.
            let (mut u, mut v) = (DVec3::AXES[(axis + 1) % 3], DVec3::AXES[(axis + 2) % 3]);
            if sign < 0.0 {
                std::mem::swap(&mut u, &mut v);
            }
            let base = positions.len() as u16;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let p = (n + u * su + v * sv) * h;
                positions.push(p.as_vec3().to_array());
                normals.push(n.as_vec3().to_array());
            }
            indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    (positions, normals, indices)
}

fn unit_rotation(q: [f32; 4]) -> json::scene::UnitQuaternion {
    json::scene::UnitQuaternion(q)
}

/// Builds the document from the samples.
pub(crate) fn build(opts: &ExportOptions, sampled: &Sampled) -> Result<Built, ExportError> {
    let mut doc = Doc { root: json::Root::default(), bin: Vec::new() };
    doc.root.asset =
        json::Asset { generator: Some(format!("g3motion-gltf {}", env!("CARGO_PKG_VERSION"))), ..Default::default() };
    let name = &opts.name;

    // Root node: the z-up → y-up conversion. Its children are filled in at the end.
    let root_node = doc.root.push(json::Node {
        name: Some(format!("{name} (z-up to y-up)")),
        rotation: Some(unit_rotation(Z_UP_TO_Y_UP_XYZW.map(|c| c as f32))),
        ..Default::default()
    });
    let mut children = Vec::new();

    // The cuboid mesh.
    let (positions, normals, indices) = cuboid(opts.cuboid_half_extents);
    let pos = doc.floats(&positions, Some(buffer::Target::ArrayBuffer), "cuboid POSITION");
    let nor = doc.floats(&normals, Some(buffer::Target::ArrayBuffer), "cuboid NORMAL");
    let idx = doc.indices_u16(&indices, "cuboid indices");
    let attributes = BTreeMap::from([(Valid(mesh::Semantic::Positions), pos), (Valid(mesh::Semantic::Normals), nor)]);
    let cuboid_material = doc.material(&format!("{name} material"), opts.cuboid_colour, false);
    let cuboid_mesh =
        doc.mesh(&format!("{name} mesh"), attributes.clone(), Some(idx), cuboid_material, mesh::Mode::Triangles);

    // The animated node, resting at the first sample's pose.
    // (There are always at least two keys; the identity is only a fallback.)
    let first = sampled.keys.first().copied().unwrap_or(Key {
        time: 0.0,
        rotation_xyzw: [0.0, 0.0, 0.0, 1.0],
        translation: [0.0; 3],
    });
    let animated = doc.root.push(json::Node {
        name: Some(name.clone()),
        mesh: Some(cuboid_mesh),
        rotation: Some(unit_rotation(first.rotation_xyzw)),
        translation: Some(first.translation),
        ..Default::default()
    });
    children.push(animated);

    // The animation: shared input, translation and rotation outputs, LINEAR.
    let times: Vec<[f32; 1]> = sampled.keys.iter().map(|k| [k.time]).collect();
    let translations: Vec<[f32; 3]> = sampled.keys.iter().map(|k| k.translation).collect();
    let rotations: Vec<[f32; 4]> = sampled.keys.iter().map(|k| k.rotation_xyzw).collect();
    let input = doc.floats(&times, None, "animation time");
    let out_t = doc.floats(&translations, None, "animation translation");
    let out_r = doc.floats(&rotations, None, "animation rotation");
    let sampler = |output| animation::Sampler {
        input,
        interpolation: Valid(animation::Interpolation::Linear),
        output,
        extensions: Default::default(),
        extras: Default::default(),
    };
    let channel = |sampler: u32, path| animation::Channel {
        sampler: Index::new(sampler),
        target: animation::Target {
            node: animated,
            path: Valid(path),
            extensions: Default::default(),
            extras: Default::default(),
        },
        extensions: Default::default(),
        extras: Default::default(),
    };
    doc.root.push(json::Animation {
        name: Some(name.clone()),
        samplers: vec![sampler(out_t), sampler(out_r)],
        channels: vec![channel(0, animation::Property::Translation), channel(1, animation::Property::Rotation)],
        extensions: Default::default(),
        extras: Default::default(),
    });

    // Keyframe cuboids.
    if opts.keyframe_cuboids && !sampled.keyframes.is_empty() {
        let material = doc.material(&format!("{name} keyframe material"), opts.keyframe_cuboid_colour, false);
        let mesh = doc.mesh(&format!("{name} keyframe mesh"), attributes, Some(idx), material, mesh::Mode::Triangles);
        for (i, (t, pose)) in sampled.keyframes.iter().enumerate() {
            let key = crate::sampling::quantize(*t, pose);
            children.push(doc.root.push(json::Node {
                name: Some(format!("{name} keyframe {i} (t = {t} s)")),
                mesh: Some(mesh),
                rotation: Some(unit_rotation(key.rotation_xyzw)),
                translation: Some(key.translation),
                ..Default::default()
            }));
        }
    }

    // Trajectories as line strips, in the editor's frame.
    for traj in &opts.trajectories {
        let points: Vec<[f32; 3]> = traj.points.iter().map(|p| p.map(|c| c as f32)).collect();
        let pos = doc.floats(&points, Some(buffer::Target::ArrayBuffer), &format!("{} POSITION", traj.name));
        let material = doc.material(&format!("{} line material", traj.name), traj.colour, true);
        let mesh = doc.mesh(
            &traj.name,
            BTreeMap::from([(Valid(mesh::Semantic::Positions), pos)]),
            None,
            material,
            mesh::Mode::LineStrip,
        );
        children.push(doc.root.push(json::Node {
            name: Some(traj.name.clone()),
            mesh: Some(mesh),
            ..Default::default()
        }));
    }

    doc.root.nodes[root_node.value()].children = Some(children);
    doc.root.push(json::Scene {
        name: Some(name.clone()),
        nodes: vec![root_node],
        extensions: Default::default(),
        extras: Default::default(),
    });
    doc.root.scene = Some(Index::new(0));

    while !doc.bin.len().is_multiple_of(4) {
        doc.bin.push(0);
    }
    if u32::try_from(doc.bin.len()).is_err() {
        return Err(ExportError::TooLarge { what: "binary buffer", size: doc.bin.len() as u64 });
    }
    doc.root.push(json::Buffer {
        byte_length: USize64::from(doc.bin.len()),
        name: Some(format!("{name} data")),
        uri: None,
        extensions: Default::default(),
        extras: Default::default(),
    });
    Ok(Built { root: doc.root, bin: doc.bin, animated_node: animated.value() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuboid_faces_wind_counter_clockwise_with_flat_outward_normals() {
        let (p, n, idx) = cuboid([0.3, 0.2, 0.1]);
        assert_eq!((p.len(), n.len(), idx.len()), (24, 24, 36));
        for tri in idx.chunks(3) {
            let v = |i: u16| DVec3::from_array(p[i as usize].map(f64::from));
            let normal = DVec3::from_array(n[tri[0] as usize].map(f64::from));
            let face = (v(tri[1]) - v(tri[0])).cross(v(tri[2]) - v(tri[0]));
            assert!(face.dot(normal) > 0.0, "triangle {tri:?} winds clockwise");
            // All three vertices share the face normal, which points away from the centre.
            for &i in tri {
                assert_eq!(n[i as usize], n[tri[0] as usize]);
            }
            assert!(v(tri[0]).dot(normal) > 0.0);
        }
        for q in &p {
            assert!(
                (q[0].abs() - 0.3).abs() < 1e-7 && (q[1].abs() - 0.2).abs() < 1e-7 && (q[2].abs() - 0.1).abs() < 1e-7
            );
        }
    }
}
