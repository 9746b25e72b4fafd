//! The wgpu renderer: draws a [`Scene`] (instanced solids, the colour-mapped ring, the
//! ground grid, an axis triad) and the egui overlay (legend) into an `Rgba8Unorm` texture.
//! The headless snapshot reads that texture back to PNG; the app shows the same texture.
//!
//! The renderer knows nothing about the app: it is given a device and queue (its own for
//! headless, eframe's in the window).

pub mod camera;
pub mod mesh;
pub mod overlay;

use crate::scene::{Scene, srgb_to_linear};
use bytemuck::{Pod, Zeroable};
use camera::OrbitCamera;
use egui_wgpu::wgpu;
use glam::Vec3;
use mesh::{Instance, LineVertex, Mesh, RingVertex, Solid, Vertex};
use overlay::Overlay;
use wgpu::util::DeviceExt;

/// Unit meshes: coarse and fine cylinders and spheres, and the cube.
const UNITS: usize = 5;

/// Which unit mesh draws a shape: the coarse cylinder (10 segments) or sphere (12 × 6)
/// when it is small on screen, where the fine one's extra triangles would be a fraction of
/// a pixel each (a software rasteriser pays per triangle); the silhouette of either stays
/// within about 0.3 px of the true circle. `pixels_per_mm` is the scale at unit distance.
fn unit_for(solid: Solid, shape: &crate::scene::Shape, eye: Vec3, pixels_per_mm: f32) -> usize {
    use crate::scene::Shape;
    let on_screen = |radius: f32, nearest: f32| radius * pixels_per_mm / nearest.max(1e-3);
    match (solid, shape) {
        (Solid::Cylinder, Shape::Cylinder { a, b, radius }) => {
            let nearest = a
                .distance(eye)
                .min(b.distance(eye))
                .min((0.5 * (*a + *b)).distance(eye));
            if on_screen(*radius, nearest) < 6.0 {
                0
            } else {
                1
            }
        }
        (Solid::Sphere, Shape::Sphere { center, radius }) => {
            if on_screen(*radius, center.distance(eye)) < 8.0 {
                2
            } else {
                3
            }
        }
        _ => 4,
    }
}

/// The colour format of every target.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Background (sRGB).
pub const BACKGROUND: [f32; 3] = [0.945, 0.950, 0.960];

/// Why rendering is not possible.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no GPU adapter found (need Vulkan, e.g. Mesa lavapipe, or OpenGL/EGL, e.g. llvmpipe): {0}"
    )]
    NoAdapter(String),
    #[error("could not open the GPU device: {0}")]
    Device(String),
    #[error("--size '{0}': expected WIDTHxHEIGHT, each 16 to 8192 pixels")]
    Size(String),
    #[error(
        "--size {0}: {1} pixels is more than the {MAX_PIXELS} (4096x4096) a snapshot accepts (memory: multisampled targets take about 50 bytes a pixel)"
    )]
    TooManyPixels(String, u64),
    #[error("reading back the image failed: {0}")]
    Readback(String),
    #[error("the GPU reported an error: {0}")]
    Gpu(String),
}

/// A device of our own, for headless rendering.
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    /// Largest MSAA sample count the adapter supports for our formats (≤ 4).
    pub samples: u32,
}

/// Picks the sample count for the colour format (4 where supported, else 1).
pub fn sample_count(adapter: &wgpu::Adapter) -> u32 {
    let f = adapter.get_texture_format_features(COLOR_FORMAT).flags;
    let d = adapter.get_texture_format_features(DEPTH_FORMAT).flags;
    if f.sample_count_supported(4) && d.sample_count_supported(4) {
        4
    } else {
        1
    }
}

/// Whether an adapter is a software rasteriser.
pub fn is_software(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
        || ["llvmpipe", "lavapipe", "softpipe", "swiftshader"]
            .iter()
            .any(|n| info.name.to_lowercase().contains(n))
}

impl Gpu {
    /// Opens whichever adapter exists (`WGPU_BACKEND=gl|vulkan` picks one), software
    /// rasterisers included.
    pub fn headless() -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let samples = sample_count(&adapter);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("fullcircle headless"),
            required_limits:
                wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Self {
            device,
            queue,
            info,
            samples,
        })
    }

    /// "name (backend, type)".
    pub fn describe(&self) -> String {
        describe_adapter(&self.info)
    }
}

/// "name (backend, type)", noting a software rasteriser.
pub fn describe_adapter(info: &wgpu::AdapterInfo) -> String {
    format!(
        "{} ({:?}, {:?}{})",
        info.name,
        info.backend,
        info.device_type,
        if is_software(info) {
            ", software rasteriser"
        } else {
            ""
        }
    )
}

/// Parses `WIDTHxHEIGHT`.
pub fn parse_size(text: &str) -> Result<(u32, u32), RenderError> {
    let bad = || RenderError::Size(text.to_string());
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err(bad());
    }
    let pixels = u64::from(w) * u64::from(h);
    if pixels > MAX_PIXELS {
        return Err(RenderError::TooManyPixels(text.to_string(), pixels));
    }
    Ok((w, h))
}

/// Most pixels an off-screen render accepts: at 4096×4096 the multisampled colour and depth
/// targets, the resolve target, the read-back buffer and the image peak at about 850 MB.
pub const MAX_PIXELS: u64 = 4096 * 4096;

/// What to draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    pub mechanism: bool,
    pub ring: bool,
    pub grid: bool,
    pub overlay: bool,
    /// Unlit, one flat identification colour per part ([`mesh::id_color`]): for tests.
    pub flat_ids: bool,
    /// Fill the viewport with the background first (when drawing into a pass that was
    /// not cleared to it, as in the app).
    pub background: bool,
    /// A part (by index) drawn highlighted (hover).
    pub highlight: Option<usize>,
    /// Parts drawn in the warning colour (bit `i` for part `i`: colliding pairs).
    pub warn_mask: u64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            mechanism: true,
            ring: true,
            grid: true,
            overlay: true,
            flat_ids: false,
            background: false,
            highlight: None,
            warn_mask: 0,
        }
    }
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    params: [f32; 4],
    /// Background colour as the target stores it (sRGB-encoded unless the target encodes).
    background: [f32; 4],
}

/// A vertex/index buffer that grows (doubling) only when its contents outgrow it.
struct GrowBuffer {
    buffer: wgpu::Buffer,
    capacity: u64,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl GrowBuffer {
    fn new(
        device: &wgpu::Device,
        label: &'static str,
        usage: wgpu::BufferUsages,
        capacity: u64,
    ) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Self {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: capacity,
                usage,
                mapped_at_creation: false,
            }),
            capacity,
            usage,
            label,
        }
    }
    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[u8]) {
        let need = (data.len() as u64).max(4).next_multiple_of(4);
        if need > self.capacity {
            self.capacity = need.next_power_of_two();
            self.buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: self.capacity,
                usage: self.usage,
                mapped_at_creation: false,
            });
        }
        if !data.is_empty() {
            let len = data.len() & !3;
            queue.write_buffer(&self.buffer, 0, &data[..len]);
            if len < data.len() {
                let mut tail = [0u8; 4];
                tail[..data.len() - len].copy_from_slice(&data[len..]);
                queue.write_buffer(&self.buffer, len as u64, &tail);
            }
        }
    }
}

struct UnitMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

fn upload_unit(device: &wgpu::Device, mesh: &Mesh<Vertex>, label: &str) -> UnitMesh {
    UnitMesh {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&mesh.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        count: mesh.indices.len() as u32,
    }
}

/// The textures one frame is drawn into.
pub struct Target {
    /// Unique per created target (to know when a registered texture is stale).
    pub id: u64,
    pub width: u32,
    pub height: u32,
    /// The resolved colour texture (what is shown / read back).
    pub color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

impl Target {
    fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Self {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("fullcircle colour"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let msaa_view = (samples > 1).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("fullcircle msaa"),
                    size,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format: COLOR_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        });
        let depth_view = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("fullcircle depth"),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&Default::default());
        let color_view = color.create_view(&Default::default());
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        Self {
            id: NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            width,
            height,
            color,
            color_view,
            msaa_view,
            depth_view,
        }
    }
}

/// The scene renderer.
pub struct Renderer {
    samples: u32,
    solid_pipeline: wgpu::RenderPipeline,
    /// Solids in flat identification colours (tests).
    solid_flat: wgpu::RenderPipeline,
    grid_pipeline: wgpu::RenderPipeline,
    /// The ring's walls (back faces culled) and the section plane (two-sided).
    ring_walls_pipeline: wgpu::RenderPipeline,
    ring_section_pipeline: wgpu::RenderPipeline,
    background: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// The unit meshes, indexed as [`unit_for`] picks them.
    units: [UnitMesh; UNITS],
    instances: [GrowBuffer; UNITS],
    instance_counts: [u32; UNITS],
    grid_vertices: GrowBuffer,
    grid_indices: GrowBuffer,
    grid_count: u32,
    grid_key: Option<[u32; 2]>,
    ring_vertices: GrowBuffer,
    ring_indices: GrowBuffer,
    /// Index counts: the walls, then walls and section.
    ring_walls: u32,
    ring_count: u32,
    /// What the ring's geometry was built for (task section and θ0, as bits).
    ring_key: Option<[u32; 5]>,
    /// The field texture (its bind group and size) and what it was filled from.
    field_layout: wgpu::BindGroupLayout,
    field_sampler: wgpu::Sampler,
    field: Option<(wgpu::Texture, wgpu::BindGroup)>,
    field_key: Option<u64>,
    egui_renderer: egui_wgpu::Renderer,
    egui_ctx: egui::Context,
    /// The options of the last [`Self::prepare`].
    prepared: RenderOptions,
    /// The target is an sRGB format: shaders output linear colour and the GPU encodes.
    srgb_target: bool,
    /// The last two render targets (most recent first): the app switches between a full
    /// and a reduced resolution without reallocating.
    targets: Vec<Target>,
    readback: Option<(wgpu::Buffer, u64)>,
}

fn vertex_layout<'a>(
    stride: usize,
    step: wgpu::VertexStepMode,
    attrs: &'a [wgpu::VertexAttribute],
) -> wgpu::VertexBufferLayout<'a> {
    wgpu::VertexBufferLayout {
        array_stride: stride as u64,
        step_mode: step,
        attributes: attrs,
    }
}

impl Renderer {
    /// Builds pipelines and the unit meshes for a device, for the off-screen target
    /// ([`COLOR_FORMAT`]); `samples` is the MSAA count.
    pub fn new(device: &wgpu::Device, samples: u32) -> Self {
        Self::with_format(device, COLOR_FORMAT, samples)
    }

    /// The same renderer for another colour format (the app's swapchain, drawn inside
    /// egui's render pass, which has a `Depth32Float` depth buffer).
    pub fn with_format(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> Self {
        let shader = |label: &str, source: &'static str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            })
        };
        macro_rules! wgsl {
            ($file:literal) => {
                concat!(
                    include_str!("../../shaders/globals.wgsl"),
                    include_str!(concat!("../../shaders/", $file))
                )
            };
        }
        let solid_shader = shader("solid.wgsl", wgsl!("solid.wgsl"));
        let mesh_shader = shader("mesh.wgsl", wgsl!("mesh.wgsl"));
        let ring_shader = shader("ring.wgsl", wgsl!("ring.wgsl"));
        let bg_shader = shader("background.wgsl", wgsl!("background.wgsl"));
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let field_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("field"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let field_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("field"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("fullcircle"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let ring_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("fullcircle ring"),
            bind_group_layouts: &[Some(&bgl), Some(&field_layout)],
            immediate_size: 0,
        });
        let vertex_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let instance_attrs = wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
            6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4
        ];
        let line_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
        let ring_attrs =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32];
        let srgb_target = format.is_srgb();
        let constants = [("SRGB_TARGET", if srgb_target { 1.0 } else { 0.0 })];
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        /// What differs between the pipelines.
        struct Spec<'a> {
            label: &'a str,
            layout: &'a wgpu::PipelineLayout,
            module: &'a wgpu::ShaderModule,
            fragment: &'a str,
            buffers: &'a [wgpu::VertexBufferLayout<'a>],
            depth_write: bool,
            blend: Option<wgpu::BlendState>,
            cull: Option<wgpu::Face>,
        }
        let make = |spec: Spec| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(spec.label),
                layout: Some(spec.layout),
                vertex: wgpu::VertexState {
                    module: spec.module,
                    entry_point: Some("vs_main"),
                    compilation_options: options.clone(),
                    buffers: &spec.buffers.iter().cloned().map(Some).collect::<Vec<_>>(),
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: spec.cull,
                    front_face: wgpu::FrontFace::Ccw,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(spec.depth_write),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: spec.module,
                    entry_point: Some(spec.fragment),
                    compilation_options: options.clone(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: spec.blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let blend = Some(wgpu::BlendState::ALPHA_BLENDING);
        let background = make(Spec {
            label: "background",
            layout: &layout,
            module: &bg_shader,
            fragment: "fs_main",
            buffers: &[],
            depth_write: false,
            blend: None,
            cull: None,
        });
        let solid_buffers = [
            vertex_layout(
                std::mem::size_of::<Vertex>(),
                wgpu::VertexStepMode::Vertex,
                &vertex_attrs,
            ),
            vertex_layout(
                std::mem::size_of::<Instance>(),
                wgpu::VertexStepMode::Instance,
                &instance_attrs,
            ),
        ];
        // The unit solids are closed and wound counter-clockwise from outside, and
        // instance transforms keep orientation, so back faces can be culled.
        let solid = |label, fragment| Spec {
            label,
            layout: &layout,
            module: &solid_shader,
            fragment,
            buffers: &solid_buffers,
            depth_write: true,
            blend: None,
            cull: Some(wgpu::Face::Back),
        };
        let solid_pipeline = make(solid("solids", "fs_main"));
        let solid_flat = make(solid("solids (flat ids)", "fs_flat"));
        let grid_pipeline = make(Spec {
            label: "grid",
            layout: &layout,
            module: &mesh_shader,
            fragment: "fs_main",
            buffers: &[vertex_layout(
                std::mem::size_of::<LineVertex>(),
                wgpu::VertexStepMode::Vertex,
                &line_attrs,
            )],
            depth_write: true,
            blend: None,
            cull: None,
        });
        let ring_buffers = [vertex_layout(
            std::mem::size_of::<RingVertex>(),
            wgpu::VertexStepMode::Vertex,
            &ring_attrs,
        )];
        let ring = |label, cull| Spec {
            label,
            layout: &ring_layout,
            module: &ring_shader,
            fragment: "fs_main",
            buffers: &ring_buffers,
            depth_write: false,
            blend,
            cull,
        };
        let ring_walls_pipeline = make(ring("ring walls", Some(wgpu::Face::Back)));
        let ring_section_pipeline = make(ring("section plane", None));
        let units = [
            upload_unit(device, &mesh::unit_cylinder(10), "cylinder (coarse)"),
            upload_unit(device, &mesh::unit_cylinder(32), "cylinder (fine)"),
            upload_unit(device, &mesh::unit_sphere(12, 6), "sphere (coarse)"),
            upload_unit(device, &mesh::unit_sphere(32, 16), "sphere (fine)"),
            upload_unit(device, &mesh::unit_cube(), "cube"),
        ];
        let buffer = |label, usage, size| GrowBuffer::new(device, label, usage, size);
        let inst = |label| {
            buffer(
                label,
                wgpu::BufferUsages::VERTEX,
                64 * std::mem::size_of::<Instance>() as u64,
            )
        };
        Self {
            samples,
            solid_pipeline,
            solid_flat,
            grid_pipeline,
            ring_walls_pipeline,
            ring_section_pipeline,
            background,
            globals,
            bind_group,
            units,
            instances: [
                inst("cylinders (coarse)"),
                inst("cylinders (fine)"),
                inst("spheres (coarse)"),
                inst("spheres (fine)"),
                inst("cubes"),
            ],
            instance_counts: [0; UNITS],
            grid_vertices: buffer("grid vertices", wgpu::BufferUsages::VERTEX, 1 << 16),
            grid_indices: buffer("grid indices", wgpu::BufferUsages::INDEX, 1 << 14),
            grid_count: 0,
            grid_key: None,
            ring_vertices: buffer("ring vertices", wgpu::BufferUsages::VERTEX, 1 << 16),
            ring_indices: buffer("ring indices", wgpu::BufferUsages::INDEX, 1 << 14),
            ring_walls: 0,
            ring_count: 0,
            ring_key: None,
            field_layout,
            field_sampler,
            field: None,
            field_key: None,
            egui_renderer: egui_wgpu::Renderer::new(
                device,
                COLOR_FORMAT,
                egui_wgpu::RendererOptions::default(),
            ),
            egui_ctx: egui::Context::default(),
            targets: Vec::new(),
            readback: None,
            prepared: RenderOptions::default(),
            srgb_target,
        }
    }

    /// The current target (after a render).
    pub fn target(&self) -> Option<&Target> {
        self.targets.first()
    }

    /// The MSAA sample count.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Height of the ground plane for a scene (just under the base).
    pub fn ground_z(scene: &Scene) -> f32 {
        scene
            .parts
            .first()
            .map(|p| match p.shape {
                crate::scene::Shape::Cylinder { a, b, .. } => a.z.min(b.z),
                _ => 0.0,
            })
            .unwrap_or(0.0)
    }

    /// The overlay for a scene: legend of its field, axis labels at the triad's tips.
    pub fn overlay_for(
        scene: &Scene,
        camera: &OrbitCamera,
        width: u32,
        height: u32,
        caption: Vec<String>,
    ) -> Overlay {
        let legend = scene.ring.as_ref().map(|f| overlay::Legend {
            label: f.kind.label(),
            unit: f.kind.unit(),
            min: f.min,
            max: f.max,
        });
        let (origin, len) = Self::triad(scene);
        let mut labels = Vec::new();
        for (axis, name, color) in [
            (Vec3::X, "X", egui::Color32::from_rgb(200, 40, 40)),
            (Vec3::Y, "Y", egui::Color32::from_rgb(30, 150, 40)),
            (Vec3::Z, "Z", egui::Color32::from_rgb(40, 70, 210)),
        ] {
            if let Some((x, y)) = camera.project(origin + axis * len * 1.25, width, height) {
                labels.push((egui::pos2(x, y), name.to_string(), color));
            }
        }
        Overlay {
            legend,
            caption,
            labels,
        }
    }

    /// Where the axis triad stands and how long its arms are.
    fn triad(scene: &Scene) -> (Vec3, f32) {
        let r = scene.task[1];
        (
            Vec3::new(-0.9 * r, -0.9 * r, Self::ground_z(scene)),
            0.12 * r,
        )
    }

    fn ensure_target(&mut self, device: &wgpu::Device, width: u32, height: u32) {
        match self
            .targets
            .iter()
            .position(|t| t.width == width && t.height == height)
        {
            Some(0) => {}
            Some(i) => {
                let t = self.targets.remove(i);
                self.targets.insert(0, t);
            }
            None => {
                self.targets
                    .insert(0, Target::new(device, width, height, self.samples));
                self.targets.truncate(2);
            }
        }
    }

    /// Uploads what a frame of `scene` needs (globals, instances, changed meshes) for a
    /// view of `width × height` pixels; [`Self::draw`] then records the draws into any
    /// render pass of this renderer's format (its own target, or the app's egui pass).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &OrbitCamera,
        (width, height): (u32, u32),
        options: &RenderOptions,
    ) {
        let aspect = width as f32 / height as f32;
        let eye = camera.eye();
        let light = (eye - camera.target).normalize() + Vec3::new(0.3, -0.2, 1.2);
        let g = Globals {
            view_proj: camera.view_proj(aspect).to_cols_array_2d(),
            eye: eye.extend(1.0).into(),
            light_dir: light.normalize().extend(0.0).into(),
            params: [0.0, 0.32, 0.0, 0.0],
            background: if self.srgb_target {
                [
                    srgb_to_linear(BACKGROUND[0]),
                    srgb_to_linear(BACKGROUND[1]),
                    srgb_to_linear(BACKGROUND[2]),
                    1.0,
                ]
            } else {
                [BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1.0]
            },
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&g));

        // Instances, each drawn with the coarse or the fine unit mesh by its size on screen.
        let pixels_per_mm_at_unit_distance = 0.5 * height as f32 / (0.5 * camera.fov_y).tan();
        let mut groups: [Vec<Instance>; UNITS] = Default::default();
        let mut push = |shape: &crate::scene::Shape, color: [f32; 4]| {
            let (solid, instance) = mesh::instance(shape, color);
            let unit = unit_for(solid, shape, eye, pixels_per_mm_at_unit_distance);
            groups[unit].push(instance);
        };
        if options.mechanism {
            for (i, p) in scene.parts.iter().enumerate() {
                let color = if options.flat_ids {
                    mesh::id_color(i)
                } else if i < 64 && options.warn_mask & (1 << i) != 0 {
                    [
                        srgb_to_linear(0.92),
                        srgb_to_linear(0.08),
                        srgb_to_linear(0.08),
                        1.0,
                    ]
                } else if options.highlight == Some(i) {
                    let c = p.color;
                    [c[0] * 0.5 + 0.5, c[1] * 0.5 + 0.5, c[2] * 0.5 + 0.45, 1.0]
                } else {
                    p.color
                };
                push(&p.shape, color);
            }
        }
        if options.grid && !options.flat_ids {
            let (o, len) = Self::triad(scene);
            for (axis, c) in [
                (Vec3::X, [0.8, 0.1, 0.1]),
                (Vec3::Y, [0.1, 0.6, 0.15]),
                (Vec3::Z, [0.15, 0.25, 0.85]),
            ] {
                let shape = crate::scene::Shape::Cylinder {
                    a: o,
                    b: o + axis * len,
                    radius: 0.04 * len,
                };
                let color = [
                    srgb_to_linear(c[0]),
                    srgb_to_linear(c[1]),
                    srgb_to_linear(c[2]),
                    1.0,
                ];
                push(&shape, color);
            }
        }
        for (k, group) in groups.iter().enumerate() {
            self.instances[k].write(device, queue, bytemuck::cast_slice(group));
            self.instance_counts[k] = group.len() as u32;
        }

        // The grid and the ring's geometry are rebuilt only when their inputs change; the
        // field (what a tolerance slider changes) is only a texture upload.
        let ground = Self::ground_z(scene);
        let grid_key = [scene.task[1].to_bits(), ground.to_bits()];
        if self.grid_key != Some(grid_key) {
            let extent = (scene.task[1] * 1.15 / 100.0).ceil() * 100.0;
            // Lines every 100 mm, every fifth (500 mm) darker: each line spans the view, and
            // a software rasteriser pays for every one.
            let grid = mesh::ground_grid(extent, 100.0, ground);
            self.grid_vertices
                .write(device, queue, bytemuck::cast_slice(&grid.vertices));
            self.grid_indices
                .write(device, queue, bytemuck::cast_slice(&grid.indices));
            self.grid_count = grid.indices.len() as u32;
            self.grid_key = Some(grid_key);
        }
        let ring_key = [
            scene.task[0].to_bits(),
            scene.task[1].to_bits(),
            scene.task[2].to_bits(),
            scene.task[3].to_bits(),
            scene.theta0.to_bits(),
        ];
        if self.ring_key != Some(ring_key) {
            let (ring, walls) = mesh::ring_mesh(scene);
            self.ring_vertices
                .write(device, queue, bytemuck::cast_slice(&ring.vertices));
            self.ring_indices
                .write(device, queue, bytemuck::cast_slice(&ring.indices));
            self.ring_walls = walls as u32;
            self.ring_count = ring.indices.len() as u32;
            self.ring_key = Some(ring_key);
        }
        match scene.ring.as_ref().filter(|_| options.ring) {
            Some(field) => self.upload_field(device, queue, field),
            None => {
                self.field = None;
                self.field_key = None;
            }
        }

        self.prepared = *options;
    }

    /// Fills the field texture from a field, unless it already holds it.
    fn upload_field(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        field: &crate::scene::RingField,
    ) {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (field.size.nr, field.size.nz).hash(&mut h);
        for v in &field.values {
            v.map(f32::to_bits).hash(&mut h);
        }
        field.min.to_bits().hash(&mut h);
        field.max.to_bits().hash(&mut h);
        let key = h.finish();
        if self.field.is_some() && self.field_key == Some(key) {
            return;
        }
        let (width, height, bytes) = mesh::field_texture(field);
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        if self
            .field
            .as_ref()
            .is_none_or(|(t, _)| t.width() != width || t.height() != height)
        {
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("field"),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let view = texture.create_view(&Default::default());
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("field"),
                layout: &self.field_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&self.field_sampler),
                    },
                ],
            });
            self.field = Some((texture, bind_group));
        }
        let (texture, _) = self.field.as_ref().expect("created above");
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * width),
                rows_per_image: Some(height),
            },
            size,
        );
        self.field_key = Some(key);
    }

    /// Records the prepared frame's draws: ground grid, ring and section (translucent),
    /// then the mechanism and the triad.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        let options = &self.prepared;
        pass.set_bind_group(0, &self.bind_group, &[]);
        if options.background {
            pass.set_pipeline(&self.background);
            pass.draw(0..3, 0..1);
        }
        // 1. Ground grid (opaque).
        if options.grid && !options.flat_ids && self.grid_count > 0 {
            pass.set_pipeline(&self.grid_pipeline);
            pass.set_vertex_buffer(0, self.grid_vertices.buffer.slice(..));
            pass.set_index_buffer(
                self.grid_indices.buffer.slice(..),
                wgpu::IndexFormat::Uint32,
            );
            pass.draw_indexed(0..self.grid_count, 0, 0..1);
        }
        // 2. The ring and section plane: translucent, not writing depth, drawn before the
        //    mechanism so the mechanism is never veiled by the map (its pixels do not
        //    depend on the field shown).
        if let Some((_, field)) = self.field.as_ref().filter(|_| !options.flat_ids) {
            pass.set_bind_group(1, field, &[]);
            pass.set_vertex_buffer(0, self.ring_vertices.buffer.slice(..));
            pass.set_index_buffer(
                self.ring_indices.buffer.slice(..),
                wgpu::IndexFormat::Uint32,
            );
            pass.set_pipeline(&self.ring_walls_pipeline);
            pass.draw_indexed(0..self.ring_walls, 0, 0..1);
            pass.set_pipeline(&self.ring_section_pipeline);
            pass.draw_indexed(self.ring_walls..self.ring_count, 0, 0..1);
        }
        // 3. The mechanism and the triad.
        pass.set_pipeline(if options.flat_ids {
            &self.solid_flat
        } else {
            &self.solid_pipeline
        });
        for k in 0..UNITS {
            if self.instance_counts[k] == 0 {
                continue;
            }
            let unit = &self.units[k];
            pass.set_vertex_buffer(0, unit.vertices.slice(..));
            pass.set_vertex_buffer(1, self.instances[k].buffer.slice(..));
            pass.set_index_buffer(unit.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..unit.count, 0, 0..self.instance_counts[k]);
        }
    }

    /// Renders the scene into the renderer's own target of `width × height` and returns
    /// it. Buffers are reused across frames; only meshes whose inputs changed are rebuilt.
    #[allow(clippy::too_many_arguments)] // device, queue, scene, camera, size, options, overlay
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &OrbitCamera,
        (width, height): (u32, u32),
        options: &RenderOptions,
        overlay: Option<&Overlay>,
    ) -> &Target {
        self.ensure_target(device, width, height);
        self.prepare(device, queue, scene, camera, (width, height), options);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("fullcircle frame"),
        });
        let target = self.targets.first().expect("target ensured above");
        {
            let clear = wgpu::Color {
                r: BACKGROUND[0] as f64,
                g: BACKGROUND[1] as f64,
                b: BACKGROUND[2] as f64,
                a: 1.0,
            };
            let (view, resolve) = match &target.msaa_view {
                Some(msaa) => (msaa, Some(&target.color_view)),
                None => (&target.color_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.draw(&mut pass);
        }
        // 4. The overlay (legend), painted by egui into the resolved texture.
        let mut extra = Vec::new();
        let mut textures_to_free = Vec::new();
        let mut jobs = Vec::new();
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [width, height],
            pixels_per_point: 1.0,
        };
        if let Some(ov) = overlay.filter(|_| options.overlay && !options.flat_ids) {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(width as f32, height as f32),
                )),
                ..Default::default()
            };
            let mut out = self.egui_ctx.run_pass(input, |ctx| {
                let painter = ctx.layer_painter(egui::LayerId::background());
                overlay::paint(&painter, ctx.content_rect(), ov);
            });
            for (id, deltas) in out.textures_delta.set.drain() {
                for delta in &deltas {
                    self.egui_renderer.update_texture(device, queue, id, delta);
                }
            }
            textures_to_free = out.textures_delta.free.drain().collect();
            jobs = self.egui_ctx.tessellate(out.shapes, 1.0);
            extra = self
                .egui_renderer
                .update_buffers(device, queue, &mut encoder, &jobs, &screen);
        }
        if !jobs.is_empty() {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("overlay"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let mut pass = pass.forget_lifetime();
            self.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        extra.push(encoder.finish());
        queue.submit(extra);
        for id in textures_to_free {
            self.egui_renderer.free_texture(&id);
        }
        self.targets.first().expect("target ensured above")
    }

    /// Copies the current target to CPU memory as tightly packed RGBA8 rows.
    pub fn read_back(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<image::RgbaImage, RenderError> {
        let target = self
            .targets
            .first()
            .ok_or_else(|| RenderError::Readback("nothing rendered".into()))?;
        let (w, h) = (target.width, target.height);
        let unpadded = 4 * w;
        let padded = unpadded.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let size = padded as u64 * h as u64;
        if self.readback.as_ref().is_none_or(|(_, s)| *s != size) {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            self.readback = Some((buffer, size));
        }
        let (buffer, _) = self.readback.as_ref().expect("created above");
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &target.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let slice = buffer.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((unpadded * h) as usize);
        for row in data.chunks(padded as usize) {
            pixels.extend_from_slice(&row[..unpadded as usize]);
        }
        drop(data);
        buffer.unmap();
        image::RgbaImage::from_raw(w, h, pixels)
            .ok_or_else(|| RenderError::Readback("short buffer".into()))
    }
}

/// Renders one scene headless and returns the image.
pub fn snapshot(
    gpu: &Gpu,
    renderer: &mut Renderer,
    scene: &Scene,
    camera: &OrbitCamera,
    size: (u32, u32),
    options: &RenderOptions,
    caption: Vec<String>,
) -> Result<image::RgbaImage, RenderError> {
    let overlay = Renderer::overlay_for(scene, camera, size.0, size.1, caption);
    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    renderer.render(
        &gpu.device,
        &gpu.queue,
        scene,
        camera,
        size,
        options,
        Some(&overlay),
    );
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(RenderError::Gpu(e.to_string()));
    }
    renderer.read_back(&gpu.device, &gpu.queue)
}
