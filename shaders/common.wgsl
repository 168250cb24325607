// Shared declarations for every g3motion-render pipeline.
//
// This file is prepended (as plain text) to cuboid.wgsl, line.wgsl and marker.wgsl when the
// renderer builds its shader modules, so it must only contain declarations.
//
// Conventions:
// * world space is right-handed and z-up;
// * the projection is reversed-Z with an infinite far plane (depth 1 at the near plane,
//   0 at infinity), depth test GreaterEqual;
// * every colour that enters a shader is sRGB-encoded with straight alpha; the render target is
//   `Rgba8Unorm` (not `*Srgb`), so shaders output sRGB-encoded values and lighting converts to
//   linear and back.

struct Globals {
    view: mat4x4<f32>,
    proj: mat4x4<f32>,
    view_proj: mat4x4<f32>,
    // xyz: unit vector from the scene towards the key light, world space. w: unused.
    light_dir: vec4<f32>,
    // x, y: viewport size in physical pixels; z, w: their reciprocals.
    viewport: vec4<f32>,
    // x: near-plane distance (view space). y, z, w: unused.
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    let lo = x * 12.92;
    let hi = 1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - vec3<f32>(0.055);
    return select(hi, lo, x <= vec3<f32>(0.0031308));
}

// Rotates v by the unit quaternion q = (x, y, z, w).
fn quat_rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}
