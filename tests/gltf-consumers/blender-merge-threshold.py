#!/usr/bin/env python3
"""Measures Blender's F-curve key merge threshold, the number behind
g3motion_gltf::BLENDER_MERGE_THRESHOLD_FRAMES and min_sample_spacing.

    .venv-blender/bin/python blender-merge-threshold.py

Blender's glTF importer (io_scene_gltf2/blender/imp/animation_utils.py, make_fcurve) writes all
keys of a channel with keyframe_points.foreach_set("co", ...) and then calls FCurve.update(),
which merges keys that are too close. This does the same with two keys d frames apart, at
several base frames, and bisects d (60 steps) for the smallest spacing that stays two keys; then
shows how a chain of close keys is merged.
"""

import bpy


def update(base, spacing, n):
    """Keys (frame, value) after FCurve.update() of n keys `spacing` frames apart from `base`."""
    action = bpy.data.actions.new("probe")
    obj = bpy.data.objects.new("probe", None)
    bpy.context.scene.collection.objects.link(obj)
    obj.animation_data_create()
    obj.animation_data.action = action
    slot = action.slots.new(id_type="OBJECT", name="probe")
    obj.animation_data.action_slot = slot
    layer = action.layers.new("layer")
    strip = layer.strips.new(type="KEYFRAME")
    fcurve = strip.channelbag(slot, ensure=True).fcurves.new("location", index=0)
    fcurve.keyframe_points.add(n)
    co = []
    for i in range(n):
        co += [base + i * spacing, float(i)]
    fcurve.keyframe_points.foreach_set("co", co)
    fcurve.update()
    keys = [(k.co[0], k.co[1]) for k in fcurve.keyframe_points]
    bpy.data.objects.remove(obj)
    bpy.data.actions.remove(action)
    return keys


def main():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    print(f"Blender {bpy.app.version_string}")
    for base in [0.0, 1.0, 100.0, 10000.0]:
        merged, kept = 0.0, 0.1
        for _ in range(60):
            mid = 0.5 * (merged + kept)
            if len(update(base, mid, 2)) == 2:
                kept = mid
            else:
                merged = mid
        print(f"base frame {base:8}: merged at spacing {merged!r}, kept at {kept!r} (frames)")
    print("6 keys 0.006 frame apart become:", update(0.0, 0.006, 6))
    print("4 keys 0.0099 frame apart become:", update(0.0, 0.0099, 4))


main()
