#!/usr/bin/env bash
# Installs everything g3motion's editor and tests need on a fresh Debian machine (run as root or
# with sudo available): Mesa lavapipe (Vulkan without a GPU), Xvfb and screenshot tools, Debian's
# Chromium (the three.js consumer check), Python's mpmath (the extended-precision reference),
# the pinned node packages of tests/gltf-consumers, and Blender as a Python module (bpy==5.0.0
# from PyPI, ~380 MB, in the virtual environment tests/gltf-consumers/.venv-blender; needs
# Python 3.11, which python3 is here). Idempotent.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
sudo=""
[ "$(id -u)" = 0 ] || sudo="sudo"

packages=(mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri
  xvfb xauth x11-utils imagemagick x11-apps xdotool chromium nodejs npm python3-pip python3-venv)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm may come from elsewhere than Debian's packages.
command -v node >/dev/null && missing=("${missing[@]/nodejs}")
command -v npm >/dev/null && missing=("${missing[@]/npm}")
command -v pip3 >/dev/null && missing=("${missing[@]/python3-pip}")
read -r -a missing <<<"${missing[*]}"
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
python3 -c "import mpmath" 2>/dev/null || pip3 install -q mpmath 2>/dev/null || pip3 install -q --break-system-packages mpmath
(cd "$here/gltf-consumers" && npm ci --no-audit --no-fund --loglevel=error)
"$here/gltf-consumers/install-blender.sh"
echo "setup: done"
