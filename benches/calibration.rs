//! Calibration hot paths (issue targets): `calibrate` on 60 poses ≤ 0.5 s whole process (the
//! fit is the bulk of it); one compensated IK ≤ 50 µs; `--plan 60` on the default 36×21
//! grid (× 12 azimuths) ≤ 2 s; the before/after comparison of `--simulate` (71×41 × 8).

use criterion::{Criterion, criterion_group, criterion_main};
use fullcircle::analysis::workspace::GridSize;
use fullcircle::calibration::{self, plan};
use fullcircle::design::Design;
use std::hint::black_box;
use std::time::Duration;

fn calibration(c: &mut Criterion) {
    let d = Design::default();
    let truth = calibration::random_body(0, 20.0);
    let poses = calibration::default_poses(&d, 10, 6);
    let m = calibration::measure(&d, &poses, &truth, 0.0, 0).unwrap();
    let noisy = calibration::measure(&d, &poses, &truth, 1.0, 0).unwrap();
    let cal = calibration::calibrate(&d, &m).unwrap();
    c.bench_function("compensated_ik", |b| {
        b.iter(|| calibration::compensated_ik(&d, black_box(&cal.body), [420.0, 180.0, 95.0]))
    });
    c.bench_function("regressor_one_pose", |b| {
        b.iter(|| calibration::regressor(&d, black_box(&poses[7])))
    });
    let mut g = c.benchmark_group("slow");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    g.bench_function("calibrate_60_poses", |b| {
        b.iter(|| calibration::calibrate(&d, black_box(&m)))
    });
    g.bench_function("calibrate_60_poses_noise_1um", |b| {
        b.iter(|| calibration::calibrate(&d, black_box(&noisy)))
    });
    g.bench_function("plan_60_on_36x21", |b| {
        b.iter(|| plan::plan(&d, black_box(GridSize::new(36, 21).unwrap()), 60, 0))
    });
    g.bench_function("before_after_71x41x8", |b| {
        b.iter(|| {
            calibration::before_after(
                &d,
                &truth,
                black_box(&cal.body),
                GridSize::new(71, 41).unwrap(),
                8,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, calibration);
criterion_main!(benches);
