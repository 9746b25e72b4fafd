//! The render pipelines and the per-frame uniforms they share, built once per colour
//! format. Every pipeline draws with the `Depth32Float` depth buffer and the MSAA count it
//! is built for; `SRGB_TARGET` (a pipeline constant) tells the shaders whether the target
//! encodes sRGB itself.

use super::DEPTH_FORMAT;
use super::mesh::{Instance, LineVertex, RingVertex, Vertex};
use bytemuck::{Pod, Zeroable};
use egui_wgpu::wgpu;

/// The per-frame uniforms. Keep in sync with `shaders/globals.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct Globals {
    pub view_proj: [[f32; 4]; 4],
    pub eye: [f32; 4],
    pub light_dir: [f32; 4],
    pub params: [f32; 4],
    /// Background colour as the target stores it (sRGB-encoded unless the target encodes).
    pub background: [f32; 4],
    /// The section cut's plane `(n, d)`: removed where `n·p > d` (read by the section
    /// pipelines only).
    pub clip: [f32; 4],
}

/// Every pipeline of the scene, with the globals' buffer and bind group.
pub struct Pipelines {
    pub solid: wgpu::RenderPipeline,
    /// Translucent solids (a compared design's ghost): blended, not writing depth.
    pub solid_ghost: wgpu::RenderPipeline,
    /// Solids in flat identification colours (tests).
    pub solid_flat: wgpu::RenderPipeline,
    /// The same three for open meshes: no face culled, a back face lit from its side.
    pub solid_open: wgpu::RenderPipeline,
    pub solid_ghost_open: wgpu::RenderPipeline,
    pub solid_flat_open: wgpu::RenderPipeline,
    /// With a section cut: the solids (no face culled, back faces drawn as caps), the
    /// translucent ones, the identification colours, and the ring's walls.
    pub solid_section: wgpu::RenderPipeline,
    pub solid_section_open: wgpu::RenderPipeline,
    pub solid_ghost_section: wgpu::RenderPipeline,
    pub solid_flat_section: wgpu::RenderPipeline,
    pub ring_walls_section: wgpu::RenderPipeline,
    pub ring_section_cut: wgpu::RenderPipeline,
    pub grid: wgpu::RenderPipeline,
    /// The ring's walls (back faces culled) and the section plane (two-sided).
    pub ring_walls: wgpu::RenderPipeline,
    pub ring_section: wgpu::RenderPipeline,
    /// The same without the depth test, for a view in which nothing drawn before the ring
    /// can hide it (see `Renderer::draw`): a software rasteriser then reads no depth for
    /// the ring's pixels.
    pub ring_walls_untested: wgpu::RenderPipeline,
    pub ring_section_untested: wgpu::RenderPipeline,
    pub background: wgpu::RenderPipeline,
    pub globals: wgpu::Buffer,
    pub bind_group: wgpu::BindGroup,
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

impl Pipelines {
    /// Builds the pipelines for a colour `format` and MSAA count; the ring pipelines take
    /// the field texture's bind group layout as group 1.
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        samples: u32,
        field_layout: &wgpu::BindGroupLayout,
    ) -> Self {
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
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("fullcircle"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let ring_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("fullcircle ring"),
            bind_group_layouts: &[Some(&bgl), Some(field_layout)],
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
            depth_test: bool,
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
                    depth_compare: Some(if spec.depth_test {
                        wgpu::CompareFunction::LessEqual
                    } else {
                        wgpu::CompareFunction::Always
                    }),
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
            depth_test: true,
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
            depth_test: true,
            blend: None,
            cull: Some(wgpu::Face::Back),
        };
        let solid_pipeline = make(solid("solids", "fs_main"));
        let solid_flat = make(solid("solids (flat ids)", "fs_flat"));
        let solid_ghost = make(Spec {
            depth_write: false,
            depth_test: true,
            blend,
            ..solid("ghost solids", "fs_main")
        });
        let solid_open = make(Spec {
            cull: None,
            ..solid("open meshes", "fs_two_sided")
        });
        let solid_flat_open = make(Spec {
            cull: None,
            ..solid("open meshes (flat ids)", "fs_flat")
        });
        let solid_ghost_open = make(Spec {
            depth_write: false,
            depth_test: true,
            blend,
            cull: None,
            ..solid("open ghost meshes", "fs_two_sided")
        });
        let solid_section = make(Spec {
            cull: None,
            ..solid("solids (section)", "fs_section")
        });
        let solid_section_open = make(Spec {
            cull: None,
            ..solid("open meshes (section)", "fs_section_open")
        });
        let solid_flat_section = make(Spec {
            cull: None,
            ..solid("solids (flat ids, section)", "fs_flat_section")
        });
        let solid_ghost_section = make(Spec {
            depth_write: false,
            depth_test: true,
            blend,
            ..solid("ghost solids (section)", "fs_ghost_section")
        });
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
            depth_test: true,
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
            depth_test: true,
            blend,
            cull,
        };
        let ring_walls_pipeline = make(ring("ring walls", Some(wgpu::Face::Back)));
        let ring_section_pipeline = make(ring("section plane", None));
        let ring_walls_section = make(Spec {
            fragment: "fs_section",
            ..ring("ring walls (section)", Some(wgpu::Face::Back))
        });
        let ring_section_cut = make(Spec {
            fragment: "fs_section_plane",
            ..ring("section plane (section cut)", None)
        });
        let ring_walls_untested = make(Spec {
            depth_test: false,
            ..ring("ring walls (no depth test)", Some(wgpu::Face::Back))
        });
        let ring_section_untested = make(Spec {
            depth_test: false,
            ..ring("section plane (no depth test)", None)
        });
        Self {
            solid: solid_pipeline,
            solid_ghost,
            solid_flat,
            solid_open,
            solid_ghost_open,
            solid_flat_open,
            solid_section,
            solid_section_open,
            solid_ghost_section,
            solid_flat_section,
            ring_walls_section,
            ring_section_cut,
            grid: grid_pipeline,
            ring_walls: ring_walls_pipeline,
            ring_section: ring_section_pipeline,
            ring_walls_untested,
            ring_section_untested,
            background,
            globals,
            bind_group,
        }
    }
}
