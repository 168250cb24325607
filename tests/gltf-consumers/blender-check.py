#!/usr/bin/env python3
"""Imports a glTF export with Blender's own importer and compares the animated cuboid's vertices
with the exact motion.

    .venv-blender/bin/python blender-check.py FILE.glb EXPECTED.json [--fps FPS]

Runs with Blender as a Python module (`bpy`, installed by tests/setup.sh into
tests/gltf-consumers/.venv-blender). EXPECTED.json is written by `g3motion export --expected`
(crates/gltf/src/expected.rs): the animated node's index and name, the check times `t` with the
exact pose in the node's local frame (`rotation_xyzw`, `translation`; that frame is g3motion's
z-up world frame), the tolerances, and the export's `fps_hint` with its near-pole spans.

What it does:

1. A factory-empty Blender scene at FPS frames per second (default: the export's `fps_hint`,
   else 24) imports FILE.glb with `bpy.ops.import_scene.gltf`. The importer puts sample time t on
   frame t * FPS and converts glTF's y-up to Blender's z-up; the export's root node undoes glTF's
   y-up, so Blender's world frame must be g3motion's. That is not assumed: the vertex positions
   below are compared in Blender's world frame with g3motion's exact world positions.
2. The cuboid's body-frame vertices p_i are read from the .glb itself (the POSITION accessor of
   the animated node's mesh). Blender's mesh vertices are matched to them through the importer's
   documented axis conversion (x, y, z) -> (x, -z, y) (the mesh is static; a mismatch > 1e-6 is
   an error: the mesh was not imported as written).
3. For every check time t: `scene.frame_set(floor(t*FPS), subframe=frac(t*FPS))`, the evaluated
   object's `matrix_world` M, and the error  max_i |M p_i' - (R(t) p_i + x(t))|  against the
   exact pose (R, x).

Tolerance: the export's own, as three-check.mjs uses it, carried to the vertices. A pose within
`rotation_tolerance_rad` (theta) and `position_tolerance` (d) moves a point p by at most
|R~p + x~ - (Rp + x)| <= |x~ - x| + |R~ - R| |p| <= d + 2 sin(theta/2) |p| <= d + theta |p|, so the
vertex tolerance is  d + theta * max_i |p_i|.

Near-pole spans: where the export warned that Blender's timeline cannot hold the motion (the
spans in EXPECTED.json's `blender.near_pole_spans`, each with the largest vertex error a Blender
import will show there, `blender.vertex`, measured by the exporter), check times inside a span
are held to  1.05 * stated + tolerance  instead (5 % for the exporter's finite resolution of the
span, see TimelineSpan in crates/gltf/src/lib.rs), and every such time is printed as a WARNING
with the error measured. At the time the exporter names for that largest error
(`blender.vertex_time`) Blender must also show at least 0.9 * stated - tolerance: the warning
must not overstate what Blender does. Such a file passes *with warnings*, never silently: the
summary line says how many times were held to the looser bound.

Also fails when an F-curve has fewer keys than the file has samples (Blender merged keys).
Prints the imported key counts, the worst errors, and one `FAIL:` line per failing time naming
the file, the time and the error. Exits 0 on pass, 1 on failure, 2 on bad usage or a failure to
run.
"""

import argparse
import json
import math
import struct
import sys
import time


def fail_usage(msg):
    print(f"blender-check: {msg}", file=sys.stderr)
    sys.exit(2)


def read_glb(path):
    """The JSON document and BIN chunk of a .glb."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 20 or data[0:4] != b"glTF":
        fail_usage(f"{path}: not a binary glTF (.glb)")
    offset = 12
    doc, binary = None, b""
    while offset + 8 <= len(data):
        length, kind = struct.unpack_from("<II", data, offset)
        chunk = data[offset + 8 : offset + 8 + length]
        if kind == 0x4E4F534A:
            doc = json.loads(chunk.decode("utf-8"))
        elif kind == 0x004E4942:
            binary = chunk
        offset += 8 + length
    if doc is None:
        fail_usage(f"{path}: no JSON chunk")
    return doc, binary


def mesh_positions(doc, binary, node_index):
    """POSITION of every primitive of the node's mesh, float32 VEC3, as (x, y, z) tuples."""
    node = doc["nodes"][node_index]
    if "mesh" not in node:
        fail_usage(f"node {node_index} has no mesh")
    points = []
    for prim in doc["meshes"][node["mesh"]]["primitives"]:
        acc = doc["accessors"][prim["attributes"]["POSITION"]]
        if acc["componentType"] != 5126 or acc["type"] != "VEC3":
            fail_usage("POSITION is not a float VEC3 accessor")
        view = doc["bufferViews"][acc["bufferView"]]
        stride = view.get("byteStride", 12)
        base = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        for i in range(acc["count"]):
            points.append(struct.unpack_from("<3f", binary, base + i * stride))
    return points


# Quaternions as [x, y, z, w] (glTF's order, as in EXPECTED.json).
def qrotate(q, v):
    x, y, z, w = q
    # v + 2 w (q_v x v) + 2 q_v x (q_v x v)
    cx = y * v[2] - z * v[1]
    cy = z * v[0] - x * v[2]
    cz = x * v[1] - y * v[0]
    ccx = y * cz - z * cy
    ccy = z * cx - x * cz
    ccz = x * cy - y * cx
    return (v[0] + 2 * (w * cx + ccx), v[1] + 2 * (w * cy + ccy), v[2] + 2 * (w * cz + ccz))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("glb")
    ap.add_argument("expected")
    ap.add_argument("--fps", type=int, help="scene frame rate (default: the export's fps_hint, else 24)")
    args = ap.parse_args(sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else sys.argv[1:])

    with open(args.expected, encoding="utf-8") as f:
        expected = json.load(f)
    poses = expected.get("poses", [])
    if len(poses) < 20:
        fail_usage(f"{args.expected}: needs at least 20 poses, has {len(poses)}")
    hints = expected.get("blender", {})
    # Blender's scene rate is an integer here: the importer places keys at t * fps * fps_base
    # (io_scene_gltf2/blender/imp/animation_node.py), which is t * fps only for fps_base = 1.
    fps = args.fps or int(round(hints.get("fps_hint") or 24))
    spans = hints.get("near_pole_spans", [])
    name = args.glb.rsplit("/", 1)[-1]

    doc, binary = read_glb(args.glb)
    body = mesh_positions(doc, binary, expected["node_index"])
    radius = max(math.hypot(*p) for p in body)
    rot_tol = expected["rotation_tolerance_rad"]
    pos_tol = expected["position_tolerance"]
    tol = pos_tol + rot_tol * radius

    try:
        import bpy
    except ImportError as e:
        fail_usage(f"cannot import bpy ({e}); run tests/setup.sh")

    started = time.monotonic()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = fps
    scene.render.fps_base = 1.0
    bpy.ops.import_scene.gltf(filepath=args.glb)
    imported = time.monotonic()

    animated = [o for o in scene.objects if o.animation_data and o.animation_data.action]
    if len(animated) != 1:
        print(f"FAIL: {name}: expected 1 animated object, found {len(animated)}")
        sys.exit(1)
    obj = animated[0]
    if obj.type != "MESH":
        print(f"FAIL: {name}: the animated object {obj.name!r} is a {obj.type}, not a mesh")
        sys.exit(1)
    ad = obj.animation_data
    channelbag = ad.action.layers[0].strips[0].channelbag(ad.action_slot)
    key_counts = {}
    for fc in channelbag.fcurves:
        key_counts.setdefault(fc.data_path, set()).add(len(fc.keyframe_points))
    print(
        f"Blender {bpy.app.version_string} at {fps} fps: object {obj.name!r}, "
        f"{expected.get('sample_count', '?')} samples in the file, imported keys "
        + ", ".join(f"{k} {sorted(v)}" for k, v in sorted(key_counts.items()))
    )

    # Blender merges keys 0.01 frame apart or closer (FCurve.update()): every sample of the file
    # must have survived as a key, or the playback is not the file's.
    failures = []
    samples = expected.get("sample_count")
    for path, counts in sorted(key_counts.items()):
        if samples is not None and counts != {samples}:
            failures.append(f"{name}: {path} has {sorted(counts)} keys after import, the file {samples} samples (keys merged)")

    # Match Blender's (static) mesh vertices with the file's through the axis conversion.
    verts = [v.co.copy() for v in obj.data.vertices]
    if len(verts) != len(body):
        print(f"FAIL: {name}: Blender's mesh has {len(verts)} vertices, the file's {len(body)}")
        sys.exit(1)
    pairs = []
    for p in body:
        c = (p[0], -p[2], p[1])
        j = min(range(len(verts)), key=lambda k: (verts[k] - bpy_vec(c)).length)
        if (verts[j] - bpy_vec(c)).length > 1e-6:
            print(f"FAIL: {name}: no Blender vertex at the file's vertex {p} (converted {c})")
            sys.exit(1)
        pairs.append((verts[j], p))

    rows = []
    for e in poses:
        t = e["t"]
        frame = t * fps
        whole = math.floor(frame)
        scene.frame_set(int(whole), subframe=frame - whole)
        m = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).matrix_world
        q, x = e["rotation_xyzw"], e["translation"]
        err = 0.0
        for v, p in pairs:
            w = m @ v
            r = qrotate(q, p)
            err = max(err, math.dist((w.x, w.y, w.z), (r[0] + x[0], r[1] + x[1], r[2] + x[2])))
        span = next((s for s in spans if s["start"] <= t <= s["end"]), None)
        rows.append({"t": t, "kind": e.get("kind", ""), "err": err, "span": span})
    finished = time.monotonic()

    warned = 0
    for r in rows:
        if r["span"] is None:
            if not r["err"] <= tol:
                failures.append(f"{name}: t = {r['t']:.6f} s: vertex error {r['err']:.3e} > tolerance {tol:.3e}")
        else:
            s = r["span"]
            stated = s["blender"]["vertex"]
            bound = 1.05 * stated + tol
            warned += 1
            verdict = "within" if r["err"] <= bound else "EXCEEDS"
            print(
                f"WARNING: {name}: t = {r['t']:.6f} s in the near-pole span {s['start']:.6f}..{s['end']:.6f} s: "
                f"vertex error {r['err']:.3e} ({verdict} the exporter's stated {stated:.3e})  {r['kind']}"
            )
            if not r["err"] <= bound:
                failures.append(
                    f"{name}: t = {r['t']:.6f} s: vertex error {r['err']:.3e} > the near-pole span's "
                    f"stated {stated:.3e} (x 1.05 + {tol:.3e})"
                )
            if r["t"] == s["blender"]["vertex_time"] and not r["err"] >= 0.9 * stated - tol:
                failures.append(
                    f"{name}: t = {r['t']:.6f} s: Blender shows {r['err']:.3e}, the exporter stated "
                    f"{stated:.3e} there (overstated)"
                )
    outside = [r for r in rows if r["span"] is None]
    print(f"worst vertex errors outside near-pole spans (tolerance {tol:.3e} = {pos_tol:.3e} + {rot_tol:.0e} rad x {radius:.4f}):")
    for r in sorted(outside, key=lambda r: -r["err"])[:5]:
        print(f"  t = {r['t']:10.6f} s  {r['err']:.3e}  {'ok' if r['err'] <= tol else 'FAIL'}  {r['kind']}")
    worst_out = max((r["err"] for r in outside), default=0.0)
    worst_all = max(r["err"] for r in rows)
    print(
        f"blender-check: {name}: {len(rows)} times at {fps} fps; max vertex error {worst_out:.3e} outside near-pole "
        f"spans, {worst_all:.3e} overall (scene size {expected.get('scene_size', float('nan')):.3f}); "
        f"{warned} times in {len(spans)} near-pole span(s) held to the exporter's stated error; "
        f"import {imported - started:.2f} s, evaluation {finished - imported:.2f} s"
    )
    if failures:
        for f in failures:
            print(f"FAIL: {f}")
        sys.exit(1)
    print(f"blender-check: pass{' with warnings (near-pole spans)' if warned else ''}")


def bpy_vec(c):
    import mathutils

    return mathutils.Vector(c)


if __name__ == "__main__":
    try:
        main()
    except SystemExit:
        raise
    except Exception as e:  # a failure to run, not a failed check
        import traceback

        traceback.print_exc()
        print(f"blender-check: {e}", file=sys.stderr)
        sys.exit(2)
