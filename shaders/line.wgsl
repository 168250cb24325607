// Thick anti-aliased line segments as screen-space quads (common.wgsl is prepended).
//
// One instance per segment, 6 vertices (two triangles) per instance, no vertex buffer other than
// the instance buffer. The quad is widened by the half width plus a 1 px anti-aliasing margin and
// extended by the same amount past both ends; the fragment shader computes the distance to the
// segment in pixels, which gives round caps (and therefore round joins between consecutive
// segments of a polyline) and a smooth edge on top of MSAA.

struct LineIn {
    @builtin(vertex_index) vid: u32,
    @location(0) p0: vec3<f32>,
    @location(1) p1: vec3<f32>,
    @location(2) color: vec4<f32>,
    // x: width in px, y: dash phase at p0 in px, z: dash length in px (0 = solid), w: gap in px.
    @location(3) style: vec4<f32>,
    // Fraction of the view distance by which the segment is pulled towards the eye.
    @location(4) depth_bias: f32,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    // x: px along the segment from p0, y: px across (signed).
    @location(0) @interpolate(linear) uv: vec2<f32>,
    // x: segment length in px, y: line width in px.
    @location(1) @interpolate(flat) len_width: vec2<f32>,
    @location(2) @interpolate(flat) color: vec4<f32>,
    // x: dash phase at p0, y: dash length, z: gap length (px).
    @location(3) @interpolate(flat) dash: vec3<f32>,
};

@vertex
fn vs_main(in: LineIn) -> LineOut {
    var out: LineOut;
    let keep = clamp(1.0 - in.depth_bias, 0.5, 1.0);
    // After the bias the points must still be beyond the near plane.
    let near = globals.params.x * 1.0001 / keep;

    var v0 = (globals.view * vec4<f32>(in.p0, 1.0)).xyz;
    var v1 = (globals.view * vec4<f32>(in.p1, 1.0)).xyz;
    let d0 = -v0.z - near;
    let d1 = -v1.z - near;
    if (d0 < 0.0 && d1 < 0.0) {
        // Entirely behind the near plane: emit a degenerate, clipped-away vertex.
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
        out.uv = vec2<f32>(0.0);
        out.len_width = vec2<f32>(0.0);
        out.color = vec4<f32>(0.0);
        out.dash = vec3<f32>(0.0);
        return out;
    }
    if (d0 < 0.0) {
        v0 = mix(v0, v1, d0 / (d0 - d1));
    }
    if (d1 < 0.0) {
        v1 = mix(v1, v0, d1 / (d1 - d0));
    }
    let c0 = globals.proj * vec4<f32>(v0 * keep, 1.0);
    let c1 = globals.proj * vec4<f32>(v1 * keep, 1.0);

    let half_vp = 0.5 * globals.viewport.xy;
    let s0 = c0.xy / c0.w * half_vp;
    let s1 = c1.xy / c1.w * half_vp;
    let delta = s1 - s0;
    let len = length(delta);
    var t = vec2<f32>(1.0, 0.0);
    if (len > 1e-4) {
        t = delta / len;
    }
    let n = vec2<f32>(-t.y, t.x);

    let width = in.style.x;
    let half_w = 0.5 * max(width, 1.0) + 1.0;

    // Two triangles: (p0,-) (p0,+) (p1,-) and (p1,-) (p0,+) (p1,+).
    let i = in.vid % 6u;
    let at_end = i == 2u || i == 3u || i == 5u;
    let side = select(-1.0, 1.0, i == 1u || i == 4u || i == 5u);

    let c = select(c0, c1, at_end);
    let along = select(-half_w, half_w, at_end);
    let offset_px = t * along + n * (side * half_w);
    let offset_ndc = offset_px * globals.viewport.zw * 2.0;
    out.clip = vec4<f32>(c.xy + offset_ndc * c.w, c.z, c.w);
    out.uv = vec2<f32>(select(-half_w, len + half_w, at_end), side * half_w);
    out.len_width = vec2<f32>(len, width);
    out.color = in.color;
    out.dash = in.style.yzw;
    return out;
}

// Coverage of the line at this fragment, in 0..=1, before the colour's alpha.
fn coverage(in: LineOut) -> f32 {
    let len = in.len_width.x;
    let width = in.len_width.y;
    let u = in.uv.x;
    let du = u - clamp(u, 0.0, len);
    let d = length(vec2<f32>(du, in.uv.y));
    let half_w = 0.5 * max(width, 1.0);
    // Lines thinner than a pixel are drawn 1 px wide with proportionally less opacity.
    var a = clamp(half_w + 0.5 - d, 0.0, 1.0) * clamp(width, 0.0, 1.0);

    let dash_len = in.dash.y;
    if (dash_len > 0.0) {
        let period = dash_len + in.dash.z;
        let s = in.dash.x + clamp(u, 0.0, len);
        let phase = s - floor(s / period) * period;
        var sd = -min(phase - dash_len, period - phase);
        if (phase < dash_len) {
            sd = min(phase, dash_len - phase);
        }
        a = a * clamp(sd + 0.5, 0.0, 1.0);
    }
    return a;
}

@fragment
fn fs_main(in: LineOut) -> @location(0) vec4<f32> {
    let a = coverage(in) * in.color.a;
    if (a < 0.002) {
        discard;
    }
    return vec4<f32>(in.color.rgb, a);
}

// Depth pre-pass (colour writes disabled): only the fully covered core of opaque lines writes
// depth, so that lines occlude each other (and ghost faces) correctly whatever their draw order,
// while their anti-aliased fringes still blend over whatever lies behind.
@fragment
fn fs_depth(in: LineOut) -> @location(0) vec4<f32> {
    if (in.color.a < 0.99 || coverage(in) < 0.999) {
        discard;
    }
    return vec4<f32>(0.0);
}
