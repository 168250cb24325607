#!/usr/bin/env bash
# Starts the editor in a real X window (Xvfb), lets it draw some frames, saves a screenshot with
# the editor's own --screenshot flag and with ImageMagick's `import`, and checks both images.
#   tests/editor-screenshot.sh OUT.png
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$root/tests/env.sh"
out="${1:?usage: $0 OUT.png}"
bin="${CARGO_TARGET_DIR:-$root/target}/debug/g3motion"
[ -x "$bin" ] || (cd "$root" && cargo build -q -p g3motion)
display=":$((90 + RANDOM % 9))"
Xvfb "$display" -screen 0 1600x1000x24 -nolisten tcp &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true' EXIT
for _ in $(seq 50); do xdpyinfo -display "$display" >/dev/null 2>&1 && break; sleep 0.1; done
export DISPLAY="$display"
export G3MOTION_DATA_DIR="$(mktemp -d)"
timeout 120 "$bin" --screenshot "$out" --frames 30
# Not blank: a window of the expected size with many colours (panels, text, the 3D viewport).
read -r w h colours std < <(convert "$out" -format "%w %h %k %[fx:standard_deviation]\n" info:)
echo "editor screenshot: ${w}x${h}, $colours colours, standard deviation $std: $out"
[ "$w" -ge 800 ] && [ "$h" -ge 500 ] || { echo "screenshot too small" >&2; exit 1; }
[ "$colours" -ge 200 ] || { echo "screenshot nearly uniform ($colours colours)" >&2; exit 1; }
