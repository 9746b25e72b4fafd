//! The app's 3D view, drawn only when what it shows changes. A frame whose view (scene,
//! camera, size, options) differs from the last frame's draws the scene straight into
//! egui's pass, as before (a slider being dragged changes the ring's colours every frame,
//! and a copy would only add to that). Once the view holds still, it is drawn once more
//! into a texture of its own, and every further frame copies that texture into egui's pass
//! instead of drawing the scene: hovering the panels, scrolling them or typing costs one
//! copy, not the ring, the grid and the mechanism.

use super::camera::OrbitCamera;
use super::{BACKGROUND, DEPTH_FORMAT, RenderOptions, Renderer};
use crate::scene::Scene;
use egui_wgpu::wgpu;

/// What a drawn image shows.
type Key = (Scene, OrbitCamera, [u32; 2], RenderOptions);

struct Target {
    size: [u32; 2],
    view: wgpu::TextureView,
    depth: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
}

/// The scene renderer, the view's texture and the copy into egui's pass.
pub struct CachedView {
    renderer: Renderer,
    format: wgpu::TextureFormat,
    target: Option<Target>,
    /// The view of the last frame, and whether the texture holds it.
    key: Option<Key>,
    cached: bool,
    /// This frame copies the texture (else it draws the scene).
    copying: bool,
    copy: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// Images drawn so far (a frame that reuses the last one draws none).
    pub renders: u64,
}

const COPY_SHADER: &str = r"
@group(0) @binding(0) var view_tex: texture_2d<f32>;
@group(0) @binding(1) var view_sampler: sampler;

struct Out {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

// One triangle over the viewport (set to the image's own size: texel for pixel).
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> Out {
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: Out;
    out.clip = vec4<f32>(xy * 2.0 - 1.0, 0.0, 1.0);
    out.uv = vec2<f32>(xy.x, 1.0 - xy.y);
    return out;
}

@fragment
fn fs_main(in: Out) -> @location(0) vec4<f32> {
    return textureSample(view_tex, view_sampler, in.uv);
}
";

impl CachedView {
    /// For egui's target `format` (the view's texture has the same format).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("3D view copy"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                    count: None,
                },
            ],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("3D view copy"),
            source: wgpu::ShaderSource::Wgsl(COPY_SHADER.into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("3D view copy"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let copy = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("3D view copy"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: wgpu::PrimitiveState::default(),
            // egui's pass has the depth buffer the scene draws with while it moves; the copy
            // neither tests nor writes it.
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("3D view copy"),
            mag_filter: wgpu::FilterMode::Nearest,
            min_filter: wgpu::FilterMode::Nearest,
            ..Default::default()
        });
        Self {
            renderer: Renderer::new(device, format, 1),
            format,
            target: None,
            key: None,
            cached: false,
            copying: false,
            copy,
            layout,
            sampler,
            renders: 0,
        }
    }

    /// Prepares a frame of the view: a view that changed since the last frame is uploaded
    /// for [`Self::paint`] to draw into egui's pass; one that held still is drawn into the
    /// texture (once, recorded into `encoder`, before egui's pass) for [`Self::paint`] to
    /// copy. Whether the scene is drawn this frame (in either place).
    #[allow(clippy::too_many_arguments)]
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        scene: &Scene,
        camera: &OrbitCamera,
        size: [u32; 2],
        options: &RenderOptions,
    ) -> bool {
        let same = self
            .key
            .as_ref()
            .is_some_and(|(s, c, z, o)| z == &size && c == camera && o == options && s == scene);
        if !same {
            // Moving: drawn straight into egui's pass.
            self.renderer
                .prepare(device, queue, scene, camera, (size[0], size[1]), options);
            self.key = Some((scene.clone(), *camera, size, *options));
            self.cached = false;
            self.copying = false;
            self.renders += 1;
            return true;
        }
        self.copying = true;
        if self.cached && self.target.as_ref().is_some_and(|t| t.size == size) {
            return false;
        }
        if self.target.as_ref().is_none_or(|t| t.size != size) {
            self.target = Some(self.new_target(device, size));
        }
        let Some(target) = &self.target else {
            return false;
        };
        self.renderer
            .prepare(device, queue, scene, camera, (size[0], size[1]), options);
        let [r, g, b] = if self.format.is_srgb() {
            let c = crate::scene::linear_rgba(BACKGROUND);
            [c[0], c[1], c[2]]
        } else {
            BACKGROUND
        };
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("3D view"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: r as f64,
                            g: g as f64,
                            b: b as f64,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth,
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
            self.renderer.draw(&mut pass);
        }
        self.cached = true;
        self.renders += 1;
        true
    }

    fn new_target(&self, device: &wgpu::Device, size: [u32; 2]) -> Target {
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let texture = |label, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            "3D view",
            self.format,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = texture(
            "3D view depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let view = color.create_view(&Default::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("3D view copy"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        Target {
            size,
            view,
            depth: depth.create_view(&Default::default()),
            bind_group,
        }
    }

    /// Draws the frame into egui's pass (its viewport set to the view by egui): the scene,
    /// or the copy of the texture with its top-left corner at pixel (`left`, `top`).
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>, left: f32, top: f32) {
        if !self.copying {
            self.renderer.draw(pass);
        } else if let Some(t) = &self.target {
            pass.set_viewport(left, top, t.size[0] as f32, t.size[1] as f32, 0.0, 1.0);
            pass.set_pipeline(&self.copy);
            pass.set_bind_group(0, &t.bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}
