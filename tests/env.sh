# Environment for rendering without a GPU (source it): Mesa lavapipe through Vulkan, and a private
# runtime directory (lavapipe warns without one). WGPU_BACKEND must never be empty: that disables
# every backend.
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}"
if [ -z "${XDG_RUNTIME_DIR:-}" ] || [ ! -d "${XDG_RUNTIME_DIR}" ]; then
  export XDG_RUNTIME_DIR="${TMPDIR:-/tmp}/g3motion-xdg-$(id -u)"
  mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
fi
