//! Renders for the report and the animation: scenes through the headless renderer to PNG
//! bytes, the play path to an animated GIF, and `data:` URIs.

use super::ReportError;
use crate::analysis::sensitivity::{KindGrid, N_KINDS};
use crate::analysis::workspace::play_path;
use crate::design::Design;
use crate::kinematics::{self, Configuration, Pose};
use crate::render::camera::OrbitCamera;
use crate::render::{Gpu, Offscreen, RenderError, RenderOptions};
use crate::review::View;
use crate::scene::{FieldKind, RingField, Scene};
use base64::Engine;
use std::sync::atomic::{AtomicBool, Ordering};

/// The headless renderer (a GPU and its off-screen target).
pub struct Renderer {
    pub gpu: Gpu,
    pub offscreen: Offscreen,
}

impl Renderer {
    /// The first adapter found (software rasterisers included).
    pub fn headless() -> Result<Self, RenderError> {
        let gpu = Gpu::headless()?;
        let offscreen = Offscreen::new(&gpu.device, gpu.samples);
        Ok(Self { gpu, offscreen })
    }

    /// Renders a scene with its overlay (legend, `caption`) to an image.
    pub fn render(
        &mut self,
        scene: &Scene,
        camera: &OrbitCamera,
        size: (u32, u32),
        caption: Vec<String>,
    ) -> Result<image::RgbaImage, RenderError> {
        crate::render::snapshot(
            &self.gpu,
            &mut self.offscreen,
            scene,
            camera,
            size,
            &RenderOptions::default(),
            caption,
        )
    }
}

/// PNG bytes of an image.
pub fn png(img: &image::RgbaImage) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    // Encoding an in-memory RGBA image to PNG cannot fail.
    let _ = img.write_to(&mut out, image::ImageFormat::Png);
    out.into_inner()
}

/// A `data:` URI of `bytes` with a MIME type.
pub fn data_uri(mime: &str, bytes: &[u8]) -> String {
    format!(
        "data:{mime};base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    )
}

/// The configuration of the play path at `t`, or `None` where the design cannot reach it.
pub fn path_configuration(design: &Design, t: f64) -> Option<Configuration> {
    let [theta0, rho, z] = play_path(design, t);
    kinematics::inverse(
        design,
        Pose {
            theta0: kinematics::wrap_2pi(theta0.to_radians()),
            rho,
            z,
        },
    )
    .ok()
}

/// What an animation shows.
pub struct Animation<'a> {
    pub design: &'a Design,
    pub field: FieldKind,
    pub sigma: [f64; N_KINDS],
    pub view: View,
    pub frames: usize,
    pub size: (u32, u32),
}

/// Renders the play path across the task section, `frames` frames (a point the design
/// cannot reach repeats the last reachable one), and encodes them as a looping GIF
/// (100 ms a frame). `progress` gets the frames done; `cancel` stops it.
pub fn animate(
    renderer: &mut Renderer,
    a: &Animation,
    progress: &dyn Fn(usize),
    cancel: &AtomicBool,
) -> Result<Vec<u8>, ReportError> {
    let render = |e: String| ReportError::Render(e);
    let kinds = KindGrid::compute(a.design, crate::scene::ring::RING_GRID);
    let ring = RingField::compute(a.design, &kinds, a.field, &a.sigma);
    let mut last = path_configuration(a.design, 0.0)
        .or_else(|| kinematics::inverse(a.design, Pose::default_for(a.design)).ok())
        .ok_or_else(|| render("the play path's start is unreachable".into()))?;
    let first = Scene::new(a.design, &last, Some(ring.clone()));
    let camera = OrbitCamera::of_view(
        &a.view,
        first.center,
        first.radius,
        a.size.0 as f32 / a.size.1 as f32,
    );
    let mut bytes = Vec::new();
    {
        let mut encoder = image::codecs::gif::GifEncoder::new_with_speed(&mut bytes, 30);
        encoder
            .set_repeat(image::codecs::gif::Repeat::Infinite)
            .map_err(|e| render(e.to_string()))?;
        for i in 0..a.frames {
            if cancel.load(Ordering::Relaxed) {
                return Err(ReportError::Cancelled);
            }
            let t = i as f64 / a.frames as f64;
            if let Some(c) = path_configuration(a.design, t) {
                last = c;
            }
            let scene = Scene::new(a.design, &last, Some(ring.clone()));
            let caption = crate::render::overlay::caption_lines(a.design, &last);
            let img = renderer
                .render(&scene, &camera, a.size, caption)
                .map_err(|e| render(e.to_string()))?;
            let frame =
                image::Frame::from_parts(img, 0, 0, image::Delay::from_numer_denom_ms(100, 1));
            encoder
                .encode_frame(frame)
                .map_err(|e| render(e.to_string()))?;
            progress(i + 1);
        }
    }
    Ok(bytes)
}
