use fullcircle::analysis::sensitivity::{KindGrid, PoseField};
use fullcircle::analysis::workspace::GridSize;
use fullcircle::design::Design;
use fullcircle::kinematics::{self, Pose};
use fullcircle::render::camera::{OrbitCamera, ViewPreset};
use fullcircle::render::{Gpu, RenderOptions, Renderer};
use fullcircle::scene::{FieldKind, RingField, Scene};
fn main() {
    let d = Design::default();
    let c = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.5,
            rho: 475.0,
            z: 100.0,
        },
    )
    .unwrap();
    let kinds = KindGrid::compute(&d, GridSize::new(36, 21).unwrap());
    let ring = RingField::compute(&d, &kinds, FieldKind::Pose(PoseField::Alpha), &[1.0; 9]);
    let scene = Scene::new(&d, &c, Some(ring));
    let gpu = Gpu::headless().unwrap();
    for samples in [1, 4] {
        let mut r = Renderer::new(&gpu.device, samples);
        let size = (840u32, 750u32);
        let cam = OrbitCamera::preset(ViewPreset::Iso, scene.center, scene.radius, 840.0 / 750.0);
        for (name, opt) in [
            (
                "all",
                RenderOptions {
                    overlay: false,
                    ..Default::default()
                },
            ),
            (
                "no ring",
                RenderOptions {
                    ring: false,
                    overlay: false,
                    ..Default::default()
                },
            ),
            (
                "no mech",
                RenderOptions {
                    mechanism: false,
                    overlay: false,
                    ..Default::default()
                },
            ),
            (
                "no grid",
                RenderOptions {
                    grid: false,
                    overlay: false,
                    ..Default::default()
                },
            ),
            (
                "nothing",
                RenderOptions {
                    grid: false,
                    ring: false,
                    mechanism: false,
                    overlay: false,
                    ..Default::default()
                },
            ),
        ] {
            r.render(&gpu.device, &gpu.queue, &scene, &cam, size, &opt, None);
            gpu.device.poll(fullcircle::render::wgpu_wait()).ok();
            let t = std::time::Instant::now();
            for _ in 0..10 {
                r.render(&gpu.device, &gpu.queue, &scene, &cam, size, &opt, None);
                gpu.device.poll(fullcircle::render::wgpu_wait()).ok();
            }
            println!(
                "msaa {samples} {name}: {:.1} ms",
                t.elapsed().as_secs_f64() * 100.0
            );
        }
    }
}
