//! Long-lived GPU resources: the unit meshes every solid is an instance of, buffers that
//! grow only when their contents outgrow them, and the ring's field texture.

use super::mesh::{self, Mesh, Solid, Vertex};
use crate::scene::{RingField, Shape};
use egui_wgpu::wgpu;
use glam::Vec3;
use wgpu::util::DeviceExt;

/// The unit meshes: coarse and fine cylinders and spheres, and the cube.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// 10 segments.
    CylinderCoarse,
    /// 32 segments.
    CylinderFine,
    /// 12 × 6.
    SphereCoarse,
    /// 32 × 16.
    SphereFine,
    Cube,
    /// 32 segments (the tilt cone).
    Cone,
}

impl Unit {
    /// Every unit, in draw order.
    pub const ALL: [Unit; 6] = [
        Unit::CylinderCoarse,
        Unit::CylinderFine,
        Unit::SphereCoarse,
        Unit::SphereFine,
        Unit::Cube,
        Unit::Cone,
    ];

    fn label(self) -> &'static str {
        match self {
            Unit::CylinderCoarse => "cylinder (coarse)",
            Unit::CylinderFine => "cylinder (fine)",
            Unit::SphereCoarse => "sphere (coarse)",
            Unit::SphereFine => "sphere (fine)",
            Unit::Cube => "cube",
            Unit::Cone => "cone",
        }
    }

    fn mesh(self) -> Mesh<Vertex> {
        match self {
            Unit::CylinderCoarse => mesh::unit_cylinder(10),
            Unit::CylinderFine => mesh::unit_cylinder(32),
            Unit::SphereCoarse => mesh::unit_sphere(12, 6),
            Unit::SphereFine => mesh::unit_sphere(32, 16),
            Unit::Cube => mesh::unit_cube(),
            Unit::Cone => mesh::unit_cone(32),
        }
    }

    /// Which unit draws a shape: the coarse cylinder or sphere when it is small on screen,
    /// where the fine one's extra triangles would be a fraction of a pixel each (a software
    /// rasteriser pays per triangle); the silhouette of either stays within about 0.3 px of
    /// the true circle. `pixels_per_mm` is the scale at unit distance.
    pub fn for_shape(solid: Solid, shape: &Shape, eye: Vec3, pixels_per_mm: f32) -> Unit {
        let on_screen = |radius: f32, nearest: f32| radius * pixels_per_mm / nearest.max(1e-3);
        match (solid, shape) {
            (Solid::Cylinder, Shape::Cylinder { a, b, radius }) => {
                let nearest = a
                    .distance(eye)
                    .min(b.distance(eye))
                    .min((0.5 * (*a + *b)).distance(eye));
                if on_screen(*radius, nearest) < 6.0 {
                    Unit::CylinderCoarse
                } else {
                    Unit::CylinderFine
                }
            }
            (Solid::Sphere, Shape::Sphere { center, radius }) => {
                if on_screen(*radius, center.distance(eye)) < 8.0 {
                    Unit::SphereCoarse
                } else {
                    Unit::SphereFine
                }
            }
            _ => Unit::Cube,
        }
    }
}

/// One value per unit mesh.
pub struct PerUnit<T>(pub [T; 6]);

impl<T> PerUnit<T> {
    /// Builds each unit's value.
    pub fn new(f: impl FnMut(Unit) -> T) -> Self {
        Self(Unit::ALL.map(f))
    }
}

impl<T> std::ops::Index<Unit> for PerUnit<T> {
    type Output = T;
    fn index(&self, u: Unit) -> &T {
        &self.0[u as usize]
    }
}

impl<T> std::ops::IndexMut<Unit> for PerUnit<T> {
    fn index_mut(&mut self, u: Unit) -> &mut T {
        &mut self.0[u as usize]
    }
}

/// A unit mesh on the GPU.
pub struct UnitMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub count: u32,
}

impl UnitMesh {
    /// Uploads a unit's mesh.
    pub fn upload(device: &wgpu::Device, unit: Unit) -> Self {
        let mesh = unit.mesh();
        let label = unit.label();
        Self {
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
}

/// A vertex/index buffer that grows (doubling) only when its contents outgrow it.
pub struct GrowBuffer {
    pub buffer: wgpu::Buffer,
    capacity: u64,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl GrowBuffer {
    pub fn new(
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

    /// Replaces the contents (writes are whole 4-byte words; a ragged tail is padded).
    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[u8]) {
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

/// The ring's field as an RGBA8 texture (four texels a grid cell, [`mesh::field_texture`])
/// with its bind group; filled again only when the field changes.
pub struct FieldTexture {
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    texture: Option<(wgpu::Texture, wgpu::BindGroup)>,
    key: Option<u64>,
}

impl FieldTexture {
    /// The bind group layout (texture, filtering sampler) the ring pipelines take.
    pub fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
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
        })
    }

    /// An empty field texture for bind groups of `layout`.
    pub fn new(device: &wgpu::Device, layout: wgpu::BindGroupLayout) -> Self {
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("field"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            layout,
            sampler,
            texture: None,
            key: None,
        }
    }

    /// The bind group, when a field is loaded.
    pub fn bind_group(&self) -> Option<&wgpu::BindGroup> {
        self.texture.as_ref().map(|(_, b)| b)
    }

    /// Drops the field (nothing to draw).
    pub fn clear(&mut self) {
        self.texture = None;
        self.key = None;
    }

    /// Fills the texture from a field, unless it already holds it.
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, field: &RingField) {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (field.size.nr, field.size.nz).hash(&mut h);
        for v in &field.values {
            v.map(f32::to_bits).hash(&mut h);
        }
        field.min.to_bits().hash(&mut h);
        field.max.to_bits().hash(&mut h);
        let key = h.finish();
        if self.texture.is_some() && self.key == Some(key) {
            return;
        }
        let (width, height, bytes) = mesh::field_texture(field);
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        if self
            .texture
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
            self.texture = Some((texture, bind_group));
        }
        let (texture, _) = self.texture.as_ref().expect("created above");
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
        self.key = Some(key);
    }
}

/// Instances of the unit meshes, one buffer per unit, filled anew each frame: the
/// opaque solids and, apart, the translucent ones (a compared design's ghost, the glyphs).
pub struct Instances {
    buffers: PerUnit<GrowBuffer>,
    counts: PerUnit<u32>,
}

impl Instances {
    pub fn new(device: &wgpu::Device, label: &'static str) -> Self {
        let bytes = 64 * std::mem::size_of::<mesh::Instance>() as u64;
        Self {
            buffers: PerUnit::new(|_| {
                GrowBuffer::new(device, label, wgpu::BufferUsages::VERTEX, bytes)
            }),
            counts: PerUnit::new(|_| 0),
        }
    }

    /// Replaces the instances with `groups` (one list per unit).
    pub fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        groups: &PerUnit<Vec<mesh::Instance>>,
    ) {
        for unit in Unit::ALL {
            let group = &groups[unit];
            self.buffers[unit].write(device, queue, bytemuck::cast_slice(group));
            self.counts[unit] = group.len() as u32;
        }
    }

    /// Whether there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        Unit::ALL.iter().all(|u| self.counts[*u] == 0)
    }

    /// Draws every unit's instances with the pipeline already set.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, units: &PerUnit<UnitMesh>) {
        for unit in Unit::ALL {
            let count = self.counts[unit];
            if count == 0 {
                continue;
            }
            let mesh = &units[unit];
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, self.buffers[unit].buffer.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.count, 0, 0..count);
        }
    }
}

/// The parts' CAD meshes on the GPU, one vertex and index buffer per mesh (parts placed
/// alike share one), uploaded when first drawn and dropped once a frame no longer draws
/// them; and each frame's instances of them.
pub struct Meshes {
    uploaded: std::collections::HashMap<usize, GpuMesh>,
    /// The frame's instances, drawn per mesh (opaque and translucent apart).
    opaque: MeshInstances,
    translucent: MeshInstances,
}

struct GpuMesh {
    /// Held so the address keying it is not reused while it is uploaded.
    _mesh: std::sync::Arc<crate::mesh::PartMesh>,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
    closed: bool,
}

/// One frame's instances of the meshes: the buffer and, per mesh, its range.
struct MeshInstances {
    buffer: GrowBuffer,
    draws: Vec<(usize, std::ops::Range<u32>)>,
}

/// Instances of meshes gathered for a frame: (mesh, instance) pairs.
pub type MeshBatch = Vec<(std::sync::Arc<crate::mesh::PartMesh>, mesh::Instance)>;

impl Meshes {
    pub fn new(device: &wgpu::Device) -> Self {
        let bytes = 64 * std::mem::size_of::<mesh::Instance>() as u64;
        let list = |label| MeshInstances {
            buffer: GrowBuffer::new(device, label, wgpu::BufferUsages::VERTEX, bytes),
            draws: Vec::new(),
        };
        Self {
            uploaded: Default::default(),
            opaque: list("mesh instances"),
            translucent: list("translucent mesh instances"),
        }
    }

    /// Replaces the frame's instances (uploading the meshes not yet on the GPU, dropping
    /// those no longer drawn).
    pub fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        opaque: MeshBatch,
        translucent: MeshBatch,
    ) {
        let key = |m: &std::sync::Arc<crate::mesh::PartMesh>| std::sync::Arc::as_ptr(m) as usize;
        let used: std::collections::HashSet<usize> = opaque
            .iter()
            .chain(&translucent)
            .map(|(m, _)| key(m))
            .collect();
        self.uploaded.retain(|k, _| used.contains(k));
        for (m, _) in opaque.iter().chain(&translucent) {
            self.uploaded.entry(key(m)).or_insert_with(|| {
                let d = m.drawable();
                let vertices: Vec<mesh::Vertex> = (d.positions.iter().zip(&d.normals))
                    .map(|(p, n)| mesh::Vertex {
                        position: *p,
                        normal: *n,
                    })
                    .collect();
                // A mesh with nothing to draw still gets (empty-drawn) buffers.
                let bytes = |b: &[u8]| {
                    if b.is_empty() {
                        vec![0u8; 4]
                    } else {
                        b.to_vec()
                    }
                };
                GpuMesh {
                    _mesh: m.clone(),
                    vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("part mesh"),
                        contents: &bytes(bytemuck::cast_slice(&vertices)),
                        usage: wgpu::BufferUsages::VERTEX,
                    }),
                    indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("part mesh"),
                        contents: &bytes(bytemuck::cast_slice(&d.indices)),
                        usage: wgpu::BufferUsages::INDEX,
                    }),
                    count: d.indices.len() as u32,
                    closed: m.closed,
                }
            });
        }
        for (list, mut batch) in [
            (&mut self.opaque, opaque),
            (&mut self.translucent, translucent),
        ] {
            // Instances of one mesh side by side: one draw each.
            batch.sort_by_key(|(m, _)| key(m));
            list.draws.clear();
            let mut start = 0u32;
            for (i, (m, _)) in batch.iter().enumerate() {
                let k = key(m);
                let last = batch.get(i + 1).is_none_or(|(n, _)| key(n) != k);
                if last {
                    list.draws.push((k, start..i as u32 + 1));
                    start = i as u32 + 1;
                }
            }
            let instances: Vec<mesh::Instance> = batch.into_iter().map(|(_, i)| i).collect();
            list.buffer
                .write(device, queue, bytemuck::cast_slice(&instances));
        }
    }

    /// Whether a frame draws translucent meshes.
    pub fn has_translucent(&self) -> bool {
        !self.translucent.draws.is_empty()
    }

    /// Draws the frame's opaque (`false`) or translucent instances: the closed meshes with
    /// `culled` (back faces culled), the open ones with `two_sided`.
    pub fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        translucent: bool,
        culled: &wgpu::RenderPipeline,
        two_sided: &wgpu::RenderPipeline,
    ) {
        let list = if translucent {
            &self.translucent
        } else {
            &self.opaque
        };
        for closed in [true, false] {
            let mut set = false;
            for (k, range) in &list.draws {
                let Some(m) = self.uploaded.get(k).filter(|m| m.closed == closed) else {
                    continue;
                };
                if m.count == 0 {
                    continue;
                }
                if !set {
                    pass.set_pipeline(if closed { culled } else { two_sided });
                    set = true;
                }
                pass.set_vertex_buffer(0, m.vertices.slice(..));
                pass.set_vertex_buffer(1, list.buffer.buffer.slice(..));
                pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..m.count, 0, range.clone());
            }
        }
    }
}
