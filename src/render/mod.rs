//! The wgpu renderer: draws a [`Scene`] (instanced solids, the colour-mapped ring, the
//! ground grid, an axis triad) and the egui overlay (legend).
//!
//! The renderer knows nothing about the app: it is given a device and queue (its own for
//! headless, eframe's in the window). It reads as the data flows:
//! - [`gpu`]: the device and adapter (a headless device of our own, MSAA support);
//! - [`pipelines`]: the pipelines and the per-frame uniforms, built once per colour format;
//! - [`resources`]: long-lived GPU data (unit meshes, growing buffers, the field texture);
//! - [`frame`]: a frame's CPU side ([`Renderer::prepare`]) and its draws ([`Renderer::draw`]),
//!   recorded into any render pass of the renderer's format: the app's egui pass, or
//! - [`offscreen`]: [`Offscreen`], the scene renderer in [`COLOR_FORMAT`] with its own
//!   [`target`]s, the overlay pass and the read-back, for the headless snapshot and the
//!   app's "save PNG". A window's [`Renderer`] has no off-screen path at all, so it cannot
//!   be used with the wrong format.

pub mod cached;
pub mod camera;
pub mod frame;
pub mod gpu;
pub mod mesh;
pub mod offscreen;
pub mod overlay;
pub mod pipelines;
pub mod resources;
pub mod target;

pub use gpu::{Gpu, describe_adapter, is_software, sample_count};
pub use offscreen::{Offscreen, snapshot};
pub use target::Target;

use egui_wgpu::wgpu;
use pipelines::Pipelines;
use resources::{FieldTexture, GrowBuffer, Instances, Meshes, PerUnit, UnitMesh};

/// The colour format of every off-screen target.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The depth format of every pass the scene is drawn into (egui's included).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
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

/// A section cut's plane as the renderer takes it: `(n, d)`, removed where `n·p > d`.
pub fn section_plane(s: crate::review::Section) -> [f32; 4] {
    let (n, d) = s.plane();
    [n[0] as f32, n[1] as f32, n[2] as f32, d as f32]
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
    /// Draw every part as its primitive, even where the design gives it a mesh.
    pub primitives: bool,
    /// The section cut `(n, d)`: what lies where `n·p > d` is removed, solids capped.
    pub section: Option<[f32; 4]>,
    /// Test the ring's depth even in a view where nothing can hide it (for tests: the
    /// pixels are the same, the test is skipped there for speed).
    pub ring_depth_test: bool,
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
            primitives: false,
            section: None,
            ring_depth_test: false,
        }
    }
}

/// Geometry rebuilt only when its inputs change (compared by `key`).
struct Geometry<K> {
    vertices: GrowBuffer,
    indices: GrowBuffer,
    /// Index count.
    count: u32,
    key: Option<K>,
}

impl<K: PartialEq> Geometry<K> {
    fn new(device: &wgpu::Device, label: &'static str) -> Self {
        Self {
            vertices: GrowBuffer::new(device, label, wgpu::BufferUsages::VERTEX, 1 << 16),
            indices: GrowBuffer::new(device, label, wgpu::BufferUsages::INDEX, 1 << 14),
            count: 0,
            key: None,
        }
    }
}

/// The scene renderer for one colour format: pipelines, resources, and what the last
/// [`Self::prepare`] uploaded for [`Self::draw`].
pub struct Renderer {
    samples: u32,
    /// The target is an sRGB format: shaders output linear colour and the GPU encodes.
    srgb_target: bool,
    pipelines: Pipelines,
    units: PerUnit<UnitMesh>,
    solids: Instances,
    /// The translucent instances (a compared design's ghost, the glyphs), drawn after.
    translucent: Instances,
    /// The parts' CAD meshes and their instances.
    meshes: Meshes,
    grid: Geometry<[u32; 2]>,
    /// The ring's walls and section plane; `ring_walls` indices are the walls.
    ring: Geometry<[u32; 9]>,
    ring_walls: u32,
    /// Nothing drawn before the ring can hide it in the prepared view: its depth test is
    /// skipped (see [`Self::draw`]).
    ring_unoccluded: bool,
    field: FieldTexture,
    /// The options of the last [`Self::prepare`].
    prepared: RenderOptions,
}

impl Renderer {
    /// Builds pipelines and the unit meshes for a colour `format` and MSAA count (the app's
    /// swapchain, drawn inside egui's render pass with its `Depth32Float` depth buffer; or
    /// [`COLOR_FORMAT`] inside [`Offscreen`]).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> Self {
        let field_layout = FieldTexture::layout(device);
        let pipelines = Pipelines::new(device, format, samples, &field_layout);
        Self {
            samples,
            srgb_target: format.is_srgb(),
            pipelines,
            units: PerUnit::new(|u| UnitMesh::upload(device, u)),
            solids: Instances::new(device, "instances"),
            translucent: Instances::new(device, "translucent instances"),
            meshes: Meshes::new(device),
            grid: Geometry::new(device, "grid"),
            ring: Geometry::new(device, "ring"),
            ring_walls: 0,
            ring_unoccluded: false,
            field: FieldTexture::new(device, field_layout),
            prepared: RenderOptions::default(),
        }
    }

    /// The MSAA sample count.
    pub fn samples(&self) -> u32 {
        self.samples
    }
}
