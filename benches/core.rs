//! Hot paths of the core model: IK + both error maps at one configuration (target ≤ 2 µs),
//! one exact solve (target ≤ 50 µs).

use criterion::{Criterion, criterion_group, criterion_main};
use fullcircle::design::Design;
use fullcircle::error_model::{ErrorMaps, PrimitiveErrors, exact};
use fullcircle::kinematics::{self, Pose};
use std::hint::black_box;

fn core(c: &mut Criterion) {
    let d = Design::default();
    let pose = Pose {
        theta0: 0.7,
        rho: 480.0,
        z: 120.0,
    };
    c.bench_function("ik_plus_error_maps", |b| {
        b.iter(|| {
            let config = kinematics::inverse(&d, black_box(pose)).unwrap();
            ErrorMaps::new(&d, &config).unwrap()
        })
    });
    let config = kinematics::inverse(&d, pose).unwrap();
    let mut e = PrimitiveErrors::default();
    for i in 0..3 {
        let ch = e.chain_mut(i);
        ch.db_r = 1.0;
        ch.dl2_1 = 2.0;
        ch.dl2_2 = -1.0;
        ch.uc_r = 10.0;
        ch.ua_t = -7.0;
        ch.de_c = 3.0;
        ch.da_z = 1.5;
    }
    c.bench_function("exact_solve", |b| {
        b.iter(|| exact::solve(&d, &config, black_box(&e)).unwrap())
    });
}

criterion_group!(benches, core);
criterion_main!(benches);
