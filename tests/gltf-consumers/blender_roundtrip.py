#!/usr/bin/env python3
"""From Blender and back: a keyframed object made with Blender (bpy), exported by Blender's own
glTF exporter, imported with `g3motion import`, and the keyframes checked against Blender's
evaluated poses.

    $G3_BLENDER_PYTHON blender_roundtrip.py G3MOTION_BINARY OUT_DIR

What it does:

1. A factory-empty scene at 24 fps, frames 0..72 (3 s). A box of 1 x 0.5 x 0.25 ("Mover") gets
   seven location and rotation keys (quaternion rotation mode, Blender's default Bezier
   F-curves): a climbing curve while it turns by about 1.9 rad about a wandering axis.
2. Blender's glTF exporter writes OUT_DIR/blender.glb (its defaults: y-up, the animation sampled
   at every frame, LINEAR) and OUT_DIR/blender-cubic.glb (sampling off: the Bezier F-curves as
   CUBICSPLINE). Blender's evaluated world pose of the object at every frame (matrix_world:
   location and rotation, scalar-first) goes to OUT_DIR/blender-poses.json and, as the CSV of
   `g3motion import`, to OUT_DIR/blender-poses.csv.
3. `g3motion import` reads each file (every sample a keyframe, and thinned to 1e-4 rad), and
   every keyframe of the written projects is compared with Blender's evaluated pose at its time.

Frames. Blender's world is z-up like g3motion's, and its exporter converts to glTF's y-up; the
importer converts back, so positions compare directly. The exporter also converts the object's
local frame (its mesh is written y-up), so the imported rotation is R_blender * X with X the
+90 degree turn about +x (crates/gltf/src/import/mod.rs); that relation is what is checked.
The CSV holds Blender's own rotations (no X).

Tolerances (all measured and printed):
* keyframes (KEYFRAME_TOLERANCE below): the sampled export (LINEAR) and the CSV hold Blender's
  poses as f32 or with 17 digits, 1e-6 rad and 1e-6 (scene size about 3); CUBICSPLINE keyframes
  between Blender's keys come from the exported tangents, 1e-3 rad (see below);
* thinned imports: `g3motion import` measures its motion against every sample (stderr, checked
  against 1e-4), and the motion itself, exported by g3motion at 24 fps and read back, is
  compared with Blender at every frame (MOTION_TOLERANCE).
Exit status 1 on any failure, naming the file, the time and the error.
"""
import json
import math
import os
import re
import subprocess
import sys

import bpy
from mathutils import Matrix, Quaternion, Vector

FPS = 24
X = Quaternion((1.0, 0.0, 0.0), math.pi / 2)  # +90 degrees about +x
# Keyframes against Blender's poses, (radians, scene units; the scene size is 2.9). Sampled glTF
# and CSV keyframes are Blender's poses in f32 or 17 digits. CUBICSPLINE keyframes between
# Blender's keys come from the exported tangents: positions match Blender's Bezier F-curves
# (measured 2.4e-7), rotations do not quite (6.7e-4 rad measured at t = 0.25 s: Blender
# interpolates the four quaternion channels in frames and normalises, the exporter's tangents
# describe another curve), so that file is held to 1e-3 rad.
KEYFRAME_TOLERANCE = {"glTF (LINEAR, sampled)": (1e-6, 1e-6), "glTF (CUBICSPLINE)": (1e-3, 1e-6), "CSV": (1e-6, 1e-6)}
# The thinned motion at every frame: where there is a sample at every frame (sampled glTF, CSV),
# the thinning's 1e-4 (rad, and of the scene size 2.9) plus the keyframes' own distance from
# Blender, with 10 % for f32. The CUBICSPLINE file has samples 0.125 s apart (keys and
# CUBIC_SUBDIVISIONS); between them nothing holds the G^3 motion to Blender's curves: measured
# 8.6e-4 rad and 1.2e-3 (t = 2.96 s), held to 2e-3.
MOTION_TOLERANCE = {k: (1.1 * (1e-4 + r), 1.1 * (1e-4 * 2.9 + p)) for k, (r, p) in KEYFRAME_TOLERANCE.items()}
MOTION_TOLERANCE["glTF (CUBICSPLINE)"] = (2e-3, 2e-3)


def make_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = FPS
    scene.frame_start, scene.frame_end = 0, 72
    mesh = bpy.data.meshes.new("Mover")
    h = (0.5, 0.25, 0.125)
    verts = [(sx * h[0], sy * h[1], sz * h[2]) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    mesh.from_pydata(verts, [], faces)
    obj = bpy.data.objects.new("Mover", mesh)
    scene.collection.objects.link(obj)
    obj.rotation_mode = "QUATERNION"
    for k in range(7):
        frame = 12 * k
        s = k / 6.0
        obj.location = (1.5 * math.cos(2.2 * s), 1.5 * math.sin(2.2 * s), 0.8 * s + 0.3 * math.sin(5 * s))
        axis = Vector((0.3 * math.sin(3 * s), 0.4, 1.0)).normalized()
        obj.rotation_quaternion = Quaternion(axis, 1.9 * s + 0.2 * math.sin(4 * s))
        obj.keyframe_insert("location", frame=frame)
        obj.keyframe_insert("rotation_quaternion", frame=frame)
    return scene, obj


def evaluated(scene, obj):
    poses = []
    for frame in range(scene.frame_start, scene.frame_end + 1):
        scene.frame_set(frame)
        m = obj.matrix_world
        loc, rot, _ = m.decompose()
        poses.append({"time": frame / FPS, "c": list(loc), "q": list(rot)})
    return poses


def angle(a, b):
    """Rotation angle between unit quaternions, accurate near zero."""
    a, b = Quaternion(a).normalized(), Quaternion(b).normalized()
    if a.dot(b) < 0:
        b = -b
    return 4 * math.atan2((b - a).magnitude, (b + a).magnitude)


def run_import(binary, src, out, tolerance=None):
    cmd = [binary, "import", src, "-o", out] + (["--tolerance", str(tolerance)] if tolerance else [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    print(r.stderr.strip())
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {r.returncode}")
    return r.stderr


def check_keyframes(label, project_file, poses, right, tol_rot, tol_pos):
    """Each keyframe against Blender's evaluated pose at its time (frames are every 1/24 s)."""
    with open(project_file) as f:
        project = json.load(f)
    by_frame = {round(p["time"] * FPS): p for p in poses}
    worst_r, worst_p, at_r, at_p = 0.0, 0.0, None, None
    for k in project["keyframes"]:
        frame = round(k["time"] * FPS)
        if abs(k["time"] * FPS - frame) > 1e-3 or frame not in by_frame:
            sys.exit(f"FAIL {label}: keyframe time {k['time']} s is not on Blender's frames")
        b = by_frame[frame]
        expected = Quaternion(b["q"]) @ right
        er = angle(k["q"], expected)
        ep = (Vector(k["c"]) - Vector(b["c"])).length
        if er > worst_r:
            worst_r, at_r = er, k["time"]
        if ep > worst_p:
            worst_p, at_p = ep, k["time"]
    print(f"{label}: {len(project['keyframes'])} keyframes vs Blender's evaluated poses: "
          f"max rotation error {worst_r:.2e} rad (t = {at_r} s), max position error {worst_p:.2e} (t = {at_p} s)")
    if worst_r > tol_rot or worst_p > tol_pos:
        sys.exit(f"FAIL {label}: rotation {worst_r:.2e} rad at t = {at_r} s (tolerance {tol_rot}), "
                 f"position {worst_p:.2e} at t = {at_p} s (tolerance {tol_pos})")
    return worst_r, worst_p


def check_report(label, stderr, tolerance):
    m = re.search(r"max rotation error (\S+) rad .*max position error \S+ \(t = \S+ s; (\S+) of the scene\)", stderr)
    if not m:
        sys.exit(f"FAIL {label}: no error report in g3motion's output")
    rot, pos = float(m.group(1)), float(m.group(2))
    if rot > tolerance or pos > tolerance:
        sys.exit(f"FAIL {label}: the thinned motion is {rot:.2e} rad / {pos:.2e} of the scene from the samples")


def main():
    binary, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    scene, obj = make_scene()
    poses = evaluated(scene, obj)
    with open(os.path.join(out, "blender-poses.json"), "w") as f:
        json.dump({"fps": FPS, "poses": poses}, f, indent=1)
    with open(os.path.join(out, "blender-poses.csv"), "w") as f:
        f.write("time,x,y,z,qw,qx,qy,qz\n")
        for p in poses:
            f.write(",".join(repr(v) for v in [p["time"], *p["c"], *p["q"]]) + "\n")
    glb = os.path.join(out, "blender.glb")
    cubic = os.path.join(out, "blender-cubic.glb")
    bpy.ops.export_scene.gltf(filepath=glb, export_format="GLB", export_animations=True, export_yup=True)
    bpy.ops.export_scene.gltf(filepath=cubic, export_format="GLB", export_animations=True, export_yup=True,
                              export_force_sampling=False)
    identity = Quaternion()
    for label, src, right in [("glTF (LINEAR, sampled)", glb, X), ("glTF (CUBICSPLINE)", cubic, X),
                              ("CSV", os.path.join(out, "blender-poses.csv"), identity)]:
        stem = os.path.join(out, re.sub(r"\W+", "-", label).strip("-").lower())
        run_import(binary, src, stem + ".json")
        kr, kp = KEYFRAME_TOLERANCE[label]
        check_keyframes(label + ", every sample", stem + ".json", poses, right, kr, kp)
        err = run_import(binary, src, stem + ".thinned.json", tolerance=1e-4)
        check_keyframes(label + ", thinned to 1e-4 rad", stem + ".thinned.json", poses, right, kr, kp)
        check_report(label + ", thinned", err, 1e-4)
        # The thinned G^3 motion itself at every frame: exported by g3motion at 24 fps (a key
        # per frame, the exact motion in f32) and read back, in the imported body frame.
        motion_glb = stem + ".motion.glb"
        r = subprocess.run([binary, "export", stem + ".thinned.json", "--fps", str(FPS), "-o", motion_glb],
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"FAIL {label}: g3motion export: {r.stderr.strip()}")
        run_import(binary, motion_glb, stem + ".motion.json")
        mr, mp = MOTION_TOLERANCE[label]
        check_keyframes(label + ", thinned motion at every frame", stem + ".motion.json", poses, right, mr, mp)
    print("Blender round trip: all checks passed")


if __name__ == "__main__":
    main()
