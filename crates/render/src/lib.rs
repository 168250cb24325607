//! Offscreen wgpu renderer for the g3motion editor.
//!
//! Draws the scene of the paper's figures — a cuboid moving along a motion, bold keyframe
//! cuboids, trajectories of the centre and of body points, a ground grid and world axes — into
//! an offscreen colour + depth target with 4× MSAA, resolved into an `Rgba8Unorm` texture. The
//! same [`Renderer`] serves the editor (show [`Renderer::target_view`] as an egui image) and
//! headless export/tests ([`Renderer::read_image`], [`render_to_image`]).
//!
//! The renderer knows nothing about motions: it takes plain data ([`Scene`]).
//!
//! # Conventions
//! * **World space is right-handed and z-up**; the grid lies in the plane z = 0.
//! * Poses map body to world coordinates: `x_world = rotation * x_body + translation` (f32).
//! * **Colours are sRGB-encoded** `[r, g, b, a]` in `0..=1` with straight alpha, see
//!   [`palette`]. The target is `Rgba8Unorm` (not an `*Srgb` format) and the fragment shaders
//!   encode sRGB themselves (lighting is done in linear space), which is what egui-wgpu expects of
//!   a native texture. Unlit colours (background, lines, markers) appear unchanged in the output.
//! * Depth is reversed Z with an infinite far plane ([`OrbitCamera::proj`]).
//! * Widths and sizes ending in `_px` are physical pixels of the target.
//! * Non-finite input never reaches the GPU: such items are skipped and counted
//!   ([`RenderStats::skipped`]).
//!
//! Shaders are in the workspace's top-level `shaders/` directory (`common.wgsl` is prepended to
//! each of `cuboid.wgsl`, `line.wgsl`, `marker.wgsl`).

mod batch;
mod camera;
mod renderer;
mod scene;

pub use batch::{FrameBatch, RenderStats};
pub use camera::{DISTANCE_RANGE, ORBIT_RADIANS_PER_PX, OrbitCamera, PITCH_LIMIT};
pub use renderer::{COLOR_FORMAT, DEPTH_FORMAT, Renderer, SAMPLE_COUNT};
pub use scene::{Cuboid, CuboidStyle, Grid, Marker, Polyline, Pose, Scene, palette};

/// Errors of device creation and read-back.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter matched. Headless rendering needs a Vulkan or GL driver.
    #[error(
        "no wgpu adapter found for backends {backends} ({source}); headless rendering needs a \
         Vulkan or GL driver: on Debian/Ubuntu `apt-get install mesa-vulkan-drivers libvulkan1` \
         (Mesa lavapipe) and set WGPU_BACKEND=vulkan"
    )]
    NoAdapter {
        /// The backends that were searched (from `WGPU_BACKEND`, or all).
        backends: String,
        /// wgpu's reason.
        #[source]
        source: wgpu::RequestAdapterError,
    },
    /// The adapter refused to create a device.
    #[error("creating the wgpu device failed: {0}")]
    RequestDevice(#[from] wgpu::RequestDeviceError),
    /// Waiting for the GPU failed.
    #[error("waiting for the GPU failed: {0}")]
    Poll(#[from] wgpu::PollError),
    /// Mapping the read-back buffer failed.
    #[error("mapping the read-back buffer failed: {0}")]
    Map(#[from] wgpu::BufferAsyncError),
    /// Accessing the mapped read-back buffer failed.
    #[error("accessing the mapped read-back buffer failed: {0}")]
    MapRange(String),
    /// The map callback was dropped without being called.
    #[error("the read-back buffer mapping was never completed")]
    ReadbackLost,
    /// The read-back data did not match the image size (a bug).
    #[error("read-back data does not match a {width}x{height} image")]
    ImageSize {
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
}

/// Creates a device and queue without a window or surface, honouring `WGPU_BACKEND`
/// (e.g. `vulkan` for Mesa lavapipe on a machine without a GPU).
///
/// Returns [`RenderError::NoAdapter`] with installation advice if no adapter is available.
pub fn headless_device() -> Result<(wgpu::Device, wgpu::Queue), RenderError> {
    let desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    let backends = format!("{:?}", desc.backends);
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
        .map_err(|source| RenderError::NoAdapter { backends, source })?;
    let limits = wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits());
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("g3motion-render headless"),
        required_limits: limits,
        ..Default::default()
    }))?;
    Ok((device, queue))
}

/// Renders one frame headlessly (new device, renderer and targets) and reads it back.
///
/// Convenient for CLI export and tests; for many frames, keep a [`Renderer`] instead.
pub fn render_to_image(
    scene: &Scene,
    camera: &OrbitCamera,
    width: u32,
    height: u32,
) -> Result<image::RgbaImage, RenderError> {
    let (device, queue) = headless_device()?;
    let mut renderer = Renderer::new(&device, width, height);
    renderer.render(&device, &queue, scene, camera);
    renderer.read_image(&device, &queue)
}
