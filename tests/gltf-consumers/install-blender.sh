#!/usr/bin/env bash
# Installs Blender as a Python module (bpy, pinned) into tests/gltf-consumers/.venv-blender (or
# $BLENDER_VENV) for blender-check.py. Idempotent: does nothing when that bpy already imports.
# Needs Python 3.11 as python3 (or $PYTHON): bpy 5.0.0's only Linux wheel is cp311 (~380 MB).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="${BLENDER_VENV:-$here/.venv-blender}"
python="${PYTHON:-python3}"
version="5.0.0"
if "$venv/bin/python" -c "import bpy, sys; sys.exit(bpy.app.version_string != '$version')" >/dev/null 2>&1; then
  exit 0
fi
"$python" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' || {
  echo "install-blender: bpy $version needs Python 3.11; $python is $("$python" --version 2>&1)" >&2
  exit 2
}
echo "install-blender: installing bpy==$version into $venv"
[ -x "$venv/bin/python" ] || "$python" -m venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check "bpy==$version"
"$venv/bin/python" -c "import bpy; print('install-blender: bpy', bpy.app.version_string)"
