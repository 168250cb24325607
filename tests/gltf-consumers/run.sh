#!/usr/bin/env bash
# Checks glTF exports with real consumers:
#   1. the Khronos glTF-Validator on every file (errors or warnings fail; infos are printed), and
#   2. three.js (GLTFLoader + AnimationMixer) in headless Chromium playing FILE.glb, compared
#      with the exact poses in EXPECTED.json, and
#   3. Blender (bpy, its own glTF importer) importing FILE.glb at the export's fps hint: the
#      cuboid's vertices over time against the exact motion (blender-check.py).
#
#   tests/gltf-consumers/run.sh FILE.glb EXPECTED.json [MORE.gltf...]
#
# Make the inputs with:
#   cargo run -p g3motion-gltf --example export_demo -- OUT.glb OUT.gltf EXPECTED.json
#
# Needs Node.js >= 20, Debian's chromium at /usr/bin/chromium (or $CHROMIUM) and Python 3.11
# (bpy 5.0.0's wheel is cp311). When node_modules is missing it runs `npm ci` (versions pinned by
# package-lock.json); when chromium is missing and this runs as root it runs
# `apt-get install -y chromium`; when the virtual environment .venv-blender (or $BLENDER_VENV)
# lacks bpy it runs install-blender.sh (pip, bpy==5.0.0, ~380 MB). G3_CONSUMERS_NO_INSTALL=1
# forbids installing anything (a missing dependency is then an error, exit 2). Exits non-zero if
# any check fails. Passing with warnings (Example 4's near-pole spans) prints WARNING lines.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

if [ "$#" -lt 2 ]; then
  echo "usage: $0 FILE.glb EXPECTED.json [MORE.gltf...]" >&2
  exit 2
fi
glb="$1"
expected="$2"
shift 2

install_ok=1
[ "${G3_CONSUMERS_NO_INSTALL:-}" = 1 ] && install_ok=0

if [ ! -d "$here/node_modules/gltf-validator" ] || [ ! -d "$here/node_modules/three" ] ||
  [ ! -d "$here/node_modules/playwright-core" ]; then
  if [ "$install_ok" = 1 ]; then
    echo "run.sh: installing node dependencies (npm ci)"
    (cd "$here" && npm ci --no-audit --no-fund)
  else
    echo "run.sh: node_modules missing; run: (cd $here && npm ci)" >&2
    exit 2
  fi
fi

chromium="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$chromium" ]; then
  if [ "$install_ok" = 1 ] && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "run.sh: installing Debian's chromium (apt-get)"
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium
  else
    echo "run.sh: $chromium not found; install it: apt-get update && apt-get install -y chromium" >&2
    exit 2
  fi
fi
export CHROMIUM="$chromium"

venv="${BLENDER_VENV:-$here/.venv-blender}"
if ! "$venv/bin/python" -c "import bpy" >/dev/null 2>&1; then
  if [ "$install_ok" = 1 ]; then
    "$here/install-blender.sh"
  else
    echo "run.sh: bpy missing in $venv; run: $here/install-blender.sh" >&2
    exit 2
  fi
fi

status=0
echo "== glTF-Validator"
node "$here/validate.mjs" "$glb" "$@" || status=1
echo "== three.js playback in headless Chromium"
node "$here/three-check.mjs" "$glb" "$expected" || status=1
echo "== Blender import (bpy)"
# Blender's importer logs every step at INFO level; only the check's own lines are kept.
"$venv/bin/python" "$here/blender-check.py" "$glb" "$expected" 2>&1 | grep -v '| INFO: ' || status=1
if [ "$status" = 0 ]; then
  echo "run.sh: all consumer checks passed"
else
  echo "run.sh: consumer checks FAILED" >&2
fi
exit "$status"
