//! Analysis hot paths (targets from the issues): indices on 71×41 ≤ 10 ms and on 351×201
//! (all 48 sources) ≤ 30 ms; 351×201 maps ≤ 50 ms; map update for new tolerances ≤ 2 ms at
//! 351×201; GA (50×400) ≤ 200 ms, ≤ 1 s on 351×201; certified optimum (rows and solve)
//! on 351×201 ≤ 0.1 s and on 1001×601 ≤ 1 s; Monte Carlo 2000 samples on 15×9 ≤ 2 s on
//! 2 cores; contributions on 71×41 ≤ 10 ms; Monte Carlo 20 000 samples on 15×9 ≤ 3 s for
//! every distribution. Comparing two designs: the ratio map for a tolerance change on the
//! 36×21 ring (live with the sliders) and design B's analyses (the compare worker).

use criterion::{Criterion, criterion_group, criterion_main};
use fullcircle::analysis::allocation::{Problem, ga, optimum};
use fullcircle::analysis::montecarlo::{self, MonteCarloSettings};
use fullcircle::analysis::sensitivity::{GlobalIndices, KindGrid, PoseField};
use fullcircle::analysis::workspace::{DEFAULT_GRID, GridSize};
use fullcircle::design::Design;
use std::hint::black_box;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

fn analysis(c: &mut Criterion) {
    let d = Design::default();
    let big = GridSize::new(351, 201).unwrap();
    c.bench_function("global_indices_71x41", |b| {
        b.iter(|| GlobalIndices::compute(&d, black_box(DEFAULT_GRID)))
    });
    let mut g = c.benchmark_group("slow");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    g.bench_function("kind_maps_351x201", |b| {
        b.iter(|| KindGrid::compute(&d, black_box(big)))
    });
    let kinds = KindGrid::compute(&d, big);
    let mut out = Vec::new();
    let mut sigma = [1.0, 2.0, 3.0, 4.0, 0.5, 1.5, 2.5, 3.5, 4.5];
    g.bench_function("map_update_351x201", |b| {
        b.iter(|| {
            sigma[0] += 1e-3;
            kinds.field_into(PoseField::Alpha, black_box(&sigma), &mut out);
        })
    });
    g.bench_function("global_indices_351x201", |b| {
        b.iter(|| GlobalIndices::compute(&d, black_box(big)))
    });
    let problem = Problem::new(&d, &KindGrid::compute(&d, DEFAULT_GRID));
    g.bench_function("certified_optimum", |b| {
        b.iter(|| optimum::solve(black_box(&problem)).unwrap())
    });
    for (nr, nz) in [(71, 41), (351, 201), (1001, 601)] {
        let size = GridSize::new(nr, nz).unwrap();
        // What `allocate --method optimum` does: the rows of every node, then the solve.
        g.bench_function(format!("optimum_with_rows_{nr}x{nz}"), |b| {
            b.iter(|| optimum::solve(&Problem::compute(&d, black_box(size))).unwrap())
        });
    }
    let big_problem = Problem::compute(&d, big);
    g.bench_function("certified_optimum_solve_351x201", |b| {
        b.iter(|| optimum::solve(black_box(&big_problem)).unwrap())
    });
    g.bench_function("ga_50x400_351x201", |b| {
        b.iter(|| {
            ga::run(
                black_box(&big_problem),
                &ga::GaSettings::default(),
                &mut |_| {},
                &AtomicBool::new(false),
            )
            .unwrap()
        })
    });
    g.bench_function("ga_50x400", |b| {
        b.iter(|| {
            ga::run(
                black_box(&problem),
                &ga::GaSettings::default(),
                &mut |_| {},
                &AtomicBool::new(false),
            )
            .unwrap()
        })
    });
    let opt = optimum::solve(&problem).unwrap().evaluation.sigma;
    g.bench_function("contributions_71x41", |b| {
        b.iter(|| {
            fullcircle::analysis::contributions::Contributions::compute(
                &d,
                black_box(DEFAULT_GRID),
                &opt,
                1.0,
            )
        })
    });
    for dist in fullcircle::analysis::distributions::Distribution::ALL {
        let settings = MonteCarloSettings {
            samples: 20_000,
            distribution: [dist; 9],
            ..MonteCarloSettings::default()
        };
        g.bench_function(format!("montecarlo_20000_15x9_{}", dist.name()), |b| {
            b.iter(|| {
                montecarlo::run(
                    &d,
                    black_box(&opt),
                    &settings,
                    &|_| {},
                    &AtomicBool::new(false),
                )
                .unwrap()
            })
        });
    }
    g.bench_function("montecarlo_2000_15x9", |b| {
        b.iter(|| {
            montecarlo::run(
                &d,
                black_box(&opt),
                &MonteCarloSettings::default(),
                &|_| {},
                &AtomicBool::new(false),
            )
            .unwrap()
        })
    });
    // Live in the app with a tolerance slider: the contributions on 71×41 from the
    // per-design sums (target ≤ 2 ms) and the error ellipsoid at one configuration
    // (target ≤ 0.1 ms).
    let contrib = fullcircle::analysis::contributions::ContributionGrid::compute(&d, DEFAULT_GRID);
    g.bench_function("contributions_live_71x41", |b| {
        b.iter(|| contrib.evaluate(black_box(&opt), 1.0))
    });
    let config =
        fullcircle::kinematics::inverse(&d, fullcircle::kinematics::Pose::default_for(&d)).unwrap();
    g.bench_function("error_ellipsoid_update", |b| {
        b.iter(|| {
            fullcircle::analysis::contributions::ErrorAt::of(&d, black_box(&config), &opt, 10.0)
                .unwrap()
        })
    });
    // One evaluation of the design search (36×21: IK, β, interference, kind rows, the
    // certified optimum; target ≤ 5 ms).
    g.bench_function("design_evaluation_36x21", |b| {
        b.iter(|| {
            fullcircle::analysis::design_opt::evaluate(
                black_box(&d),
                GridSize::new(36, 21).unwrap(),
                0.0,
            )
        })
    });
    let b_design = {
        let mut b = d.clone();
        b.chain12.strut_length = 445.0;
        b.platform.joint_spacing = 92.0;
        b
    };
    let ring = fullcircle::scene::ring::RING_GRID;
    let ka = KindGrid::compute(&d, ring);
    let kb = KindGrid::compute_on(&b_design, ka.grid);
    g.bench_function("compare_ratio_map_36x21", |b| {
        b.iter(|| fullcircle::scene::RingField::ratio(&ka, &kb, PoseField::Alpha, black_box(&opt)))
    });
    g.bench_function("compare_design_b_analyses", |b| {
        b.iter(|| fullcircle::analysis::compare::Comparison::new(black_box(&b_design), ka.grid))
    });
    g.finish();
}

criterion_group!(benches, analysis);
criterion_main!(benches);
