#!/usr/bin/env bash
# From Blender and back: a keyframed object made with bpy, exported by Blender's glTF exporter,
# imported with `g3motion import`, checked against Blender's evaluated poses
# (blender_roundtrip.py says what and how).
#   tests/gltf-consumers/blender-roundtrip.sh G3MOTION_BINARY OUT_DIR
# The Python with bpy 5.0.0: $G3_BLENDER_PYTHON, default tests/gltf-consumers/.venv-blender/bin/python
# (installed by tests/setup.sh).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${1:?usage: $0 G3MOTION_BINARY OUT_DIR}"
out="${2:?usage: $0 G3MOTION_BINARY OUT_DIR}"
py="${G3_BLENDER_PYTHON:-$here/.venv-blender/bin/python}"
if [ ! -x "$py" ]; then
  echo "no Python with bpy at $py: run tests/setup.sh, or set G3_BLENDER_PYTHON" >&2
  exit 1
fi
"$py" "$here/blender_roundtrip.py" "$bin" "$out"
