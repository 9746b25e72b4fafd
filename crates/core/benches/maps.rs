//! The per-node cost of the grid analyses (issue: ≤ 2,000 instructions a node for the maps,
//! ≤ 1 ms of one core for one design evaluation of a sweep), on one thread:
//! - `maps/sensitivity_71x41`: the global indices over 2,911 nodes (IK, the maps' factors,
//!   63 column norms a node); divide by the nodes for the per-node time;
//! - `sweep/optimum_36x21`: one design evaluation of `examples/dask_sweep.py` — the
//!   allocation's rows over 756 nodes and the certified optimum.
//!
//! Instruction counts: `valgrind --tool=callgrind` on `examples/grid_cost.rs`.
use criterion::{Criterion, criterion_group, criterion_main};
use fullcircle_core::analysis::allocation::{Problem, optimum};
use fullcircle_core::analysis::correlation::Correlation;
use fullcircle_core::analysis::sensitivity::GlobalIndices;
use fullcircle_core::analysis::workspace::GridSize;
use fullcircle_core::design::Design;

fn maps(c: &mut Criterion) {
    let d = Design::default();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let g = GridSize::parse("71x41").unwrap();
    c.bench_function("maps/sensitivity_71x41", |b| {
        b.iter(|| pool.install(|| GlobalIndices::compute(&d, g)))
    });
    let g = GridSize::parse("36x21").unwrap();
    c.bench_function("sweep/optimum_36x21", |b| {
        b.iter(|| {
            pool.install(|| {
                let p = Problem::compute_with(&d, g, &Correlation::default());
                optimum::solve(&p).unwrap().evaluation.cost
            })
        })
    });
}

criterion_group!(benches, maps);
criterion_main!(benches);
