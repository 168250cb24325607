//! The wgpu renderer: pipelines, reusable GPU buffers and the offscreen MSAA targets.

use std::borrow::Cow;
use std::sync::mpsc;

use wgpu::util::DeviceExt;

use crate::RenderError;
use crate::batch::{CuboidInstance, FrameBatch, Globals, LineInstance, MarkerInstance, RenderStats};
use crate::camera::OrbitCamera;
use crate::scene::Scene;

/// Format of the resolved colour target: **`Rgba8Unorm` holding sRGB-encoded values** (the
/// shaders encode), which is what egui-wgpu expects of a native texture.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Format of the depth buffer (reversed Z: cleared to 0, test `GreaterEqual`).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// MSAA sample count of the colour and depth attachments (resolved into the target texture).
pub const SAMPLE_COUNT: u32 = 4;

const COMMON_WGSL: &str = include_str!("../../../shaders/common.wgsl");
const CUBOID_WGSL: &str = include_str!("../../../shaders/cuboid.wgsl");
const LINE_WGSL: &str = include_str!("../../../shaders/line.wgsl");
const MARKER_WGSL: &str = include_str!("../../../shaders/marker.wgsl");

/// Unit cube `[-1, 1]^3`: 6 faces × 2 counter-clockwise (seen from outside) triangles, each vertex
/// `[corner xyz, face normal xyz]`.
fn cube_vertices() -> Vec<[f32; 6]> {
    let mut out = Vec::with_capacity(36);
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = [0.0f32; 3];
            n[axis] = sign;
            // Two in-face axes u, v with u × v = n.
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let corner = |a: f32, b: f32| {
                let mut p = [0.0f32; 3];
                p[axis] = sign;
                p[u] = a;
                p[v] = b * sign;
                [p[0], p[1], p[2], n[0], n[1], n[2]]
            };
            let quad = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)];
            for i in [0, 1, 2, 0, 2, 3] {
                out.push(quad[i]);
            }
        }
    }
    out
}

/// A GPU buffer that is reused across frames and grows geometrically.
#[derive(Debug)]
struct DynBuffer {
    buffer: wgpu::Buffer,
    capacity: u64,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl DynBuffer {
    fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages, capacity: u64) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: capacity,
            usage,
            mapped_at_creation: false,
        });
        Self { buffer, capacity, usage, label }
    }

    /// Uploads `data` with one `write_buffer`, growing the buffer (to at least twice its size)
    /// first if needed.
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[u8]) {
        let needed = data.len() as u64;
        if needed == 0 {
            return;
        }
        if needed > self.capacity {
            let capacity = needed.next_power_of_two().max(self.capacity * 2);
            *self = Self::new(device, self.label, self.usage, capacity);
        }
        queue.write_buffer(&self.buffer, 0, data);
    }
}

/// Multisampled attachments and the resolved target of one size.
#[derive(Debug)]
struct Targets {
    msaa_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
}

impl Targets {
    fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label, format, sample_count, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let msaa =
            texture("g3motion-render msaa colour", COLOR_FORMAT, SAMPLE_COUNT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let depth =
            texture("g3motion-render depth", DEPTH_FORMAT, SAMPLE_COUNT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let resolve = texture(
            "g3motion-render target",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let view = |t: &wgpu::Texture| t.create_view(&wgpu::TextureViewDescriptor::default());
        Self { msaa_view: view(&msaa), depth_view: view(&depth), resolve_view: view(&resolve), resolve }
    }
}

/// Draws a [`Scene`] into an offscreen `Rgba8Unorm` texture with 4× MSAA and a depth buffer.
///
/// Use [`Renderer::target_view`] to show the result (e.g. with
/// `egui_wgpu::Renderer::register_native_texture`; re-register when
/// [`Renderer::generation`] changes after a resize) or [`Renderer::read_image`] to read it back.
///
/// Draw order within a frame: solid cuboid faces (depth write) → depth pre-pass of all non-grid
/// lines (only the fully covered core of opaque lines writes depth) → grid → ghost cuboid faces
/// (blended, no depth write) → world axes, polylines in scene order, cuboid edges and body axes
/// (blended, depth-tested) → markers (no depth test, on top). So lines occlude each other
/// correctly whatever their order, and their anti-aliased fringes blend over what lies behind. Line widths and marker sizes are in physical pixels of the target:
/// multiply by egui's `pixels_per_point` if the target is rendered at physical resolution.
#[derive(Debug)]
pub struct Renderer {
    size: (u32, u32),
    generation: u64,
    targets: Targets,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    cube: wgpu::Buffer,
    cube_vertex_count: u32,
    cuboid_pipeline: wgpu::RenderPipeline,
    ghost_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    line_depth_pipeline: wgpu::RenderPipeline,
    marker_pipeline: wgpu::RenderPipeline,
    cuboid_buf: DynBuffer,
    line_buf: DynBuffer,
    marker_buf: DynBuffer,
    batch: FrameBatch,
}

fn shader(device: &wgpu::Device, label: &str, body: &str) -> wgpu::ShaderModule {
    let mut src = String::with_capacity(COMMON_WGSL.len() + body.len() + 1);
    src.push_str(COMMON_WGSL);
    src.push('\n');
    src.push_str(body);
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(Cow::Owned(src)),
    })
}

const ALPHA_BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::SrcAlpha,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
};

struct PipelineDesc<'a> {
    label: &'a str,
    module: &'a wgpu::ShaderModule,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    fragment_entry: &'a str,
    blend: Option<wgpu::BlendState>,
    color_writes: wgpu::ColorWrites,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
    cull: Option<wgpu::Face>,
}

fn pipeline(device: &wgpu::Device, layout: &wgpu::PipelineLayout, d: PipelineDesc<'_>) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(d.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: d.module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: d.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: d.cull,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(d.depth_write),
            depth_compare: Some(d.depth_compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState { count: SAMPLE_COUNT, mask: !0, alpha_to_coverage_enabled: false },
        fragment: Some(wgpu::FragmentState {
            module: d.module,
            entry_point: Some(d.fragment_entry),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: d.blend,
                write_mask: d.color_writes,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl Renderer {
    /// Creates pipelines, buffers and `width × height` targets (each clamped to `1..=8192`).
    ///
    /// The device needs no optional features; 4× MSAA of `Rgba8Unorm`/`Depth32Float` is
    /// guaranteed by WebGPU.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let size = clamp_size(width, height);
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("g3motion-render globals"),
            size: size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("g3motion-render globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<Globals>() as u64),
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("g3motion-render globals"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("g3motion-render"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });

        let cube_data = cube_vertices();
        let cube = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("g3motion-render unit cube"),
            contents: bytemuck::cast_slice(&cube_data),
            usage: wgpu::BufferUsages::VERTEX,
        });

        let cuboid_module = shader(device, "g3motion-render cuboid.wgsl", CUBOID_WGSL);
        let line_module = shader(device, "g3motion-render line.wgsl", LINE_WGSL);
        let marker_module = shader(device, "g3motion-render marker.wgsl", MARKER_WGSL);

        let cube_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let cuboid_attrs = wgpu::vertex_attr_array![2 => Float32x4, 3 => Float32x3, 4 => Float32x3, 5 => Unorm8x4];
        let cuboid_buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<[f32; 6]>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &cube_attrs,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<CuboidInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &cuboid_attrs,
            }),
        ];
        let line_attrs =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Unorm8x4, 3 => Float32x4, 4 => Float32];
        let line_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<LineInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &line_attrs,
        })];
        let marker_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4, 2 => Float32];
        let marker_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<MarkerInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &marker_attrs,
        })];

        let cuboid_pipeline = pipeline(
            device,
            &layout,
            PipelineDesc {
                label: "g3motion-render cuboids",
                module: &cuboid_module,
                buffers: &cuboid_buffers,
                fragment_entry: "fs_main",
                color_writes: wgpu::ColorWrites::ALL,
                blend: None,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::GreaterEqual,
                cull: Some(wgpu::Face::Back),
            },
        );
        let ghost_pipeline = pipeline(
            device,
            &layout,
            PipelineDesc {
                label: "g3motion-render ghost cuboids",
                module: &cuboid_module,
                buffers: &cuboid_buffers,
                fragment_entry: "fs_main",
                color_writes: wgpu::ColorWrites::ALL,
                blend: Some(ALPHA_BLEND),
                depth_write: false,
                depth_compare: wgpu::CompareFunction::GreaterEqual,
                cull: Some(wgpu::Face::Back),
            },
        );
        let line_pipeline = pipeline(
            device,
            &layout,
            PipelineDesc {
                label: "g3motion-render lines",
                module: &line_module,
                buffers: &line_buffers,
                fragment_entry: "fs_main",
                color_writes: wgpu::ColorWrites::ALL,
                blend: Some(ALPHA_BLEND),
                depth_write: false,
                depth_compare: wgpu::CompareFunction::GreaterEqual,
                cull: None,
            },
        );
        let line_depth_pipeline = pipeline(
            device,
            &layout,
            PipelineDesc {
                label: "g3motion-render line depth pre-pass",
                module: &line_module,
                buffers: &line_buffers,
                fragment_entry: "fs_depth",
                color_writes: wgpu::ColorWrites::empty(),
                blend: None,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::GreaterEqual,
                cull: None,
            },
        );
        let marker_pipeline = pipeline(
            device,
            &layout,
            PipelineDesc {
                label: "g3motion-render markers",
                module: &marker_module,
                buffers: &marker_buffers,
                fragment_entry: "fs_main",
                color_writes: wgpu::ColorWrites::ALL,
                blend: Some(ALPHA_BLEND),
                depth_write: false,
                depth_compare: wgpu::CompareFunction::Always,
                cull: None,
            },
        );

        let vertex = wgpu::BufferUsages::VERTEX;
        Self {
            size,
            generation: 0,
            targets: Targets::new(device, size.0, size.1),
            globals,
            bind_group,
            cube,
            cube_vertex_count: cube_data.len() as u32,
            cuboid_pipeline,
            ghost_pipeline,
            line_pipeline,
            line_depth_pipeline,
            marker_pipeline,
            cuboid_buf: DynBuffer::new(device, "g3motion-render cuboid instances", vertex, 16 << 10),
            line_buf: DynBuffer::new(device, "g3motion-render line instances", vertex, 64 << 10),
            marker_buf: DynBuffer::new(device, "g3motion-render marker instances", vertex, 4 << 10),
            batch: FrameBatch::new(),
        }
    }

    /// Resizes the targets (each dimension clamped to `1..=8192`); a no-op if the size is
    /// unchanged. A resize creates a new target texture and increments [`Self::generation`].
    pub fn resize(&mut self, device: &wgpu::Device, width: u32, height: u32) {
        let size = clamp_size(width, height);
        if size != self.size {
            self.size = size;
            self.targets = Targets::new(device, size.0, size.1);
            self.generation += 1;
        }
    }

    /// Current target size in pixels `(width, height)`.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Incremented whenever the target texture is recreated (by [`Self::resize`]); a displayed
    /// texture handle must then be re-registered.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// View of the resolved `Rgba8Unorm` target (usage `TEXTURE_BINDING | COPY_SRC |
    /// RENDER_ATTACHMENT`, sRGB-encoded content).
    pub fn target_view(&self) -> &wgpu::TextureView {
        &self.targets.resolve_view
    }

    /// The resolved target texture.
    pub fn target_texture(&self) -> &wgpu::Texture {
        &self.targets.resolve
    }

    /// Builds the frame's instance data and uploads it (one `write_buffer` per buffer). Called by
    /// [`Self::render`] and [`Self::encode`]; public so the CPU cost can be measured separately.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &OrbitCamera,
    ) -> RenderStats {
        let mut stats = self.batch.build(scene, camera, self.size.0, self.size.1);
        let max_bytes = device.limits().max_buffer_size.min(1 << 30) as usize;
        self.batch.truncate(
            max_bytes / size_of::<CuboidInstance>(),
            max_bytes / size_of::<LineInstance>(),
            max_bytes / size_of::<MarkerInstance>(),
            &mut stats,
        );
        if let Some(globals) = &self.batch.globals {
            queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(globals));
        }
        self.cuboid_buf.upload(device, queue, bytemuck::cast_slice(&self.batch.cuboids));
        self.line_buf.upload(device, queue, bytemuck::cast_slice(&self.batch.lines));
        self.marker_buf.upload(device, queue, bytemuck::cast_slice(&self.batch.markers));
        stats
    }

    /// Prepares the frame and records its render pass into `encoder` (for callers that batch
    /// their own command buffers). The target is valid once `encoder` is submitted.
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        scene: &Scene,
        camera: &OrbitCamera,
    ) -> RenderStats {
        let stats = self.prepare(device, queue, scene, camera);
        self.record(encoder);
        stats
    }

    /// Draws `scene` seen by `camera` into the target and submits the work.
    ///
    /// Never panics on bad input: non-finite items are skipped and counted in the returned
    /// [`RenderStats`]; with an invalid camera only the background is drawn.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &OrbitCamera,
    ) -> RenderStats {
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("g3motion-render frame") });
        let stats = self.encode(device, queue, &mut encoder, scene, camera);
        queue.submit(std::iter::once(encoder.finish()));
        stats
    }

    fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        let b = self.batch.background;
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("g3motion-render scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.targets.msaa_view,
                depth_slice: None,
                resolve_target: Some(&self.targets.resolve_view),
                ops: wgpu::Operations {
                    // The target holds sRGB-encoded values, so the background is cleared as given.
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: b[0] as f64,
                        g: b[1] as f64,
                        b: b[2] as f64,
                        a: b[3] as f64,
                    }),
                    store: wgpu::StoreOp::Discard,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.targets.depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if self.batch.globals.is_none() {
            return;
        }
        pass.set_bind_group(0, &self.bind_group, &[]);

        let batch = &self.batch;
        let total_cuboids = batch.cuboids.len() as u32;
        let solid = total_cuboids - batch.ghost_count;
        let total_lines = batch.lines.len() as u32;
        let grid = batch.grid_count;

        if solid > 0 {
            pass.set_pipeline(&self.cuboid_pipeline);
            pass.set_vertex_buffer(0, self.cube.slice(..));
            pass.set_vertex_buffer(1, self.cuboid_buf.buffer.slice(..));
            pass.draw(0..self.cube_vertex_count, 0..solid);
        }
        if total_lines > 0 {
            pass.set_vertex_buffer(0, self.line_buf.buffer.slice(..));
        }
        if total_lines > grid {
            pass.set_pipeline(&self.line_depth_pipeline);
            pass.draw(0..6, grid..total_lines);
        }
        if grid > 0 {
            pass.set_pipeline(&self.line_pipeline);
            pass.draw(0..6, 0..grid);
        }
        if batch.ghost_count > 0 {
            pass.set_pipeline(&self.ghost_pipeline);
            pass.set_vertex_buffer(0, self.cube.slice(..));
            pass.set_vertex_buffer(1, self.cuboid_buf.buffer.slice(..));
            pass.draw(0..self.cube_vertex_count, solid..total_cuboids);
        }
        if total_lines > grid {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_vertex_buffer(0, self.line_buf.buffer.slice(..));
            pass.draw(0..6, grid..total_lines);
        }
        if !batch.markers.is_empty() {
            pass.set_pipeline(&self.marker_pipeline);
            pass.set_vertex_buffer(0, self.marker_buf.buffer.slice(..));
            pass.draw(0..6, 0..batch.markers.len() as u32);
        }
    }

    /// Copies the resolved target back to the CPU (blocking until the GPU is done).
    ///
    /// The pixels are sRGB-encoded RGBA8, rows top to bottom.
    pub fn read_image(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<image::RgbaImage, RenderError> {
        let (width, height) = self.size;
        let unpadded = width * 4;
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded = unpadded.div_ceil(align) * align;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("g3motion-render readback"),
            size: padded as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("g3motion-render readback") });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.targets.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        let submission = queue.submit(std::iter::once(encoder.finish()));

        let slice = buffer.slice(..);
        let (tx, rx) = mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            // The receiver only disappears if read_image already returned; nothing to report then.
            let _ = tx.send(result);
        });
        device.poll(wgpu::PollType::Wait { submission_index: Some(submission), timeout: None })?;
        rx.recv().map_err(|_| RenderError::ReadbackLost)??;

        let mut pixels = Vec::with_capacity(unpadded as usize * height as usize);
        {
            let data = slice.get_mapped_range().map_err(|e| RenderError::MapRange(e.to_string()))?;
            for row in data.chunks_exact(padded as usize).take(height as usize) {
                pixels.extend_from_slice(&row[..unpadded as usize]);
            }
        }
        buffer.unmap();
        image::RgbaImage::from_raw(width, height, pixels).ok_or(RenderError::ImageSize { width, height })
    }
}

fn clamp_size(width: u32, height: u32) -> (u32, u32) {
    (width.clamp(1, 8192), height.clamp(1, 8192))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_is_closed_and_outward() {
        let v = cube_vertices();
        assert_eq!(v.len(), 36);
        for tri in v.chunks_exact(3) {
            let p = |i: usize| glam::Vec3::new(tri[i][0], tri[i][1], tri[i][2]);
            let n = glam::Vec3::new(tri[0][3], tri[0][4], tri[0][5]);
            let face_n = (p(1) - p(0)).cross(p(2) - p(0)).normalize();
            assert!((face_n - n).length() < 1e-6, "triangle not counter-clockwise from outside");
            assert!(p(0).dot(n) > 0.99);
        }
    }
}
