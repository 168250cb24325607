#!/usr/bin/env bash
# Every check of g3motion, as CI runs it (after tests/setup.sh):
#   1. formatting and lints (cargo fmt --check, cargo clippy --all-targets -D warnings);
#   2. all Rust tests and doc tests of the workspace (solver, renderer on lavapipe, glTF export,
#      the command line, the editor through egui_kittest);
#   3. the example projects and the 50-digit mpmath reference are regenerated and must equal the
#      committed files;
#   4. every example (the paper's four, the turntable, the door and slide) exported to .glb and
#      .gltf (sample spacing for Blender at the default --fps-hint 24): the Khronos glTF-Validator
#      (0 errors, 0 warnings), three.js's GLTFLoader + AnimationMixer in headless Chromium, and
#      Blender's own glTF importer (bpy 5.0.0, cuboid vertices over time) against the exact
#      motion; then exported again with --fps-hint 60 and imported by Blender at 60 fps.
#      Example 4's near poles cannot be held on Blender's timeline: its export warns, and the
#      checks hold the times in those spans to the error the exporter states, printing WARNING
#      lines (a pass with warnings); everything else is held to the tolerances;
#   5. from Blender and back: an animation made with bpy, exported by Blender's glTF exporter,
#      imported with `g3motion import` (every sample, thinned) and checked against Blender's poses;
#   6. the editor in a real window under Xvfb: a screenshot is written and checked.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
source tests/env.sh
target="${CARGO_TARGET_DIR:-$root/target}"
out="$target/ci-artifacts"
mkdir -p "$out"
step() { printf '\n== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings
step "cargo test (workspace, with doc tests)"
cargo test --workspace
step "doc warnings"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps -q

step "regenerated examples equal the committed ones"
cargo run -q -p g3motion-solver --example write_paper_examples >/dev/null
git diff --exit-code -- assets/examples

bin="$target/debug/g3motion"
step "the 50-digit mpmath reference of Examples 1-3 regenerates to the committed file"
for n in 1 2 3; do "$bin" solve "assets/examples/example$n.json" > "$out/example$n.solution.json" || [ $? = 2 ]; done
python3 tests/reference/examples_mpmath.py "$out/example1.solution.json" "$out/example2.solution.json" "$out/example3.solution.json" >/dev/null
git diff --exit-code -- tests/reference/examples_reference.json

step "glTF exports of every example: validator, three.js and Blender"
for n in example1 example2 example3 example4 turntable door-and-slide; do
  p="assets/examples/$n.json"
  "$bin" export "$p" -o "$out/$n.glb" --keyframes --trajectories --expected "$out/$n.expected.json"
  "$bin" export "$p" -o "$out/$n.gltf"
  G3_CONSUMERS_NO_INSTALL=1 tests/gltf-consumers/run.sh "$out/$n.glb" "$out/$n.expected.json" "$out/$n.gltf"
  echo "== Blender import at 60 fps"
  "$bin" export "$p" -o "$out/$n.60fps.glb" --fps-hint 60 --expected "$out/$n.60fps.expected.json"
  "${BLENDER_VENV:-tests/gltf-consumers/.venv-blender}/bin/python" tests/gltf-consumers/blender-check.py \
    "$out/$n.60fps.glb" "$out/$n.60fps.expected.json" 2>&1 | grep -v '| INFO: '
done

step "from Blender and back: a bpy animation through Blender's glTF exporter and g3motion import"
tests/gltf-consumers/blender-roundtrip.sh "$bin" "$out/blender-roundtrip"

step "headless render"
"$bin" render assets/examples/example2.json -o "$out/example2.png" --size 960x600

step "the editor under Xvfb"
tests/editor-screenshot.sh "$out/editor.png"

step "all checks passed"
