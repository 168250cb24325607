// Round screen-space markers with a dark outline (common.wgsl is prepended).
// One instance per marker, 6 vertices per instance. Markers are drawn last and are not depth
// tested, so knot points stay visible inside keyframe cuboids.

struct MarkerIn {
    @builtin(vertex_index) vid: u32,
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
    @location(2) size_px: f32,
};

struct MarkerOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(linear) local: vec2<f32>,
    @location(1) @interpolate(flat) color: vec4<f32>,
    @location(2) @interpolate(flat) radius: f32,
};

@vertex
fn vs_main(in: MarkerIn) -> MarkerOut {
    var out: MarkerOut;
    let c = globals.view_proj * vec4<f32>(in.position, 1.0);
    if (c.w <= globals.params.x) {
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
        out.local = vec2<f32>(0.0);
        out.color = vec4<f32>(0.0);
        out.radius = 0.0;
        return out;
    }
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(-1.0, 1.0),
        vec2<f32>(-1.0, 1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
    );
    let radius = 0.5 * max(in.size_px, 1.0);
    let r = radius + 1.0;
    let local = corners[in.vid % 6u] * r;
    out.clip = vec4<f32>(c.xy + local * globals.viewport.zw * 2.0 * c.w, c.z, c.w);
    out.local = local;
    out.color = in.color;
    out.radius = radius;
    return out;
}

@fragment
fn fs_main(in: MarkerOut) -> @location(0) vec4<f32> {
    let d = length(in.local);
    let coverage = clamp(in.radius + 0.5 - d, 0.0, 1.0);
    let outline = clamp(in.radius * 0.3, 1.0, 2.0);
    let inner = clamp(in.radius - outline + 0.5 - d, 0.0, 1.0);
    let rgb = mix(vec3<f32>(0.08, 0.08, 0.10), in.color.rgb, inner);
    let a = coverage * in.color.a;
    if (a < 0.002) {
        discard;
    }
    return vec4<f32>(rgb, a);
}
