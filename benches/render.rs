//! The renderer's frame on whatever adapter exists (Mesa's lavapipe or llvmpipe here):
//! one tolerance-slider step as the app draws it (new field texture, the scene at the
//! viewport's 1280×800-window size, 1× MSAA, waited for), and a full headless snapshot
//! (1280×800, the adapter's MSAA, overlay, read back to CPU memory).

use criterion::{Criterion, criterion_group, criterion_main};
use egui_wgpu::wgpu;
use fullcircle::app::state::AppState;
use fullcircle::design::Design;
use fullcircle::render::camera::{OrbitCamera, ViewPreset};
use fullcircle::render::{self, Gpu, Offscreen, RenderOptions};

fn render(c: &mut Criterion) {
    let gpu = match Gpu::headless() {
        Ok(g) => g,
        Err(e) => {
            eprintln!("render benches skipped: {e}");
            return;
        }
    };
    eprintln!("adapter: {}", gpu.describe());
    let mut state = AppState::new(Design::default());
    let scene = state.scene();
    // The viewport of the 1280×800 window beside the 440-point side panel.
    let (w, h) = (840, 740);
    let camera = OrbitCamera::preset(
        ViewPreset::Iso,
        scene.center,
        scene.radius,
        w as f32 / h as f32,
    );
    let mut g = c.benchmark_group("render");
    g.sample_size(20);
    let mut viewport = Offscreen::new(&gpu.device, 1);
    let mut step = 0u32;
    g.bench_function("slider_step_840x740", |b| {
        b.iter(|| {
            step += 1;
            let mut sigma = state.sigma();
            sigma[0] = 0.05 + 0.01 * (step % 100) as f64;
            state.set_sigma(sigma);
            let scene = state.scene();
            viewport.render(
                &gpu.device,
                &gpu.queue,
                &scene,
                &camera,
                (w, h),
                &RenderOptions::default(),
                None,
            );
            gpu.device
                .poll(wgpu::PollType::wait_indefinitely())
                .expect("the frame completes");
        })
    });
    // The frame's CPU side of a slider step, as the app does it each frame of a drag: σ
    // set (the ring's colours and the contributions), the scene built, and the renderer's
    // uploads (uniforms, instances, the field texture); no drawing, no wait.
    let mut renderer =
        fullcircle::render::Renderer::new(&gpu.device, fullcircle::render::COLOR_FORMAT, 1);
    g.bench_function("frame_cpu_side", |b| {
        b.iter(|| {
            step += 1;
            let mut sigma = state.sigma();
            sigma[0] = 0.05 + 0.01 * (step % 100) as f64;
            state.set_sigma(sigma);
            let scene = state.scene();
            renderer.prepare(
                &gpu.device,
                &gpu.queue,
                &scene,
                &camera,
                (w, h),
                &RenderOptions::default(),
            );
        })
    });
    let mut headless = Offscreen::new(&gpu.device, gpu.samples);
    let full = OrbitCamera::preset(ViewPreset::Iso, scene.center, scene.radius, 1.6);
    g.bench_function("snapshot_1280x800", |b| {
        b.iter(|| {
            render::snapshot(
                &gpu,
                &mut headless,
                &scene,
                &full,
                (1280, 800),
                &RenderOptions::default(),
                vec!["fullcircle".into()],
            )
            .expect("snapshot renders")
        })
    });
    g.finish();
}

criterion_group!(benches, render);
criterion_main!(benches);
