// Lit cuboid faces, one instance per cuboid (common.wgsl is prepended).
//
// Vertex buffer 0 (per vertex): the 36 vertices of the unit cube [-1, 1]^3 with flat face normals.
// Vertex buffer 1 (per instance): pose, half extents and sRGB face colour of one cuboid.

struct VsIn {
    @location(0) corner: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) rotation: vec4<f32>,
    @location(3) translation: vec3<f32>,
    @location(4) half_extents: vec3<f32>,
    @location(5) color: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(in: VsIn) -> VsOut {
    let world = in.translation + quat_rotate(in.rotation, in.corner * in.half_extents);
    var out: VsOut;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    // Scaling along the body axes does not change face normals, so rotating them is enough.
    out.normal = quat_rotate(in.rotation, in.normal);
    out.color = in.color;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let base = srgb_to_linear(in.color.rgb);
    // Key light (fixed relative to the camera, see Renderer) + a sky/ground hemisphere ambient
    // that keeps top faces (z-up) lighter than bottom faces.
    let key = max(dot(n, globals.light_dir.xyz), 0.0);
    let ambient = mix(0.20, 0.46, 0.5 + 0.5 * n.z);
    let lit = base * (ambient + 0.70 * key);
    return vec4<f32>(linear_to_srgb(lit), in.color.a);
}
