//! What one grid analysis costs, for a profiler: `cargo run --release -p fullcircle-core
//! --example grid_cost -- sensitivity 141x81` (or `optimum 36x21`), one thread, e.g. under
//! `valgrind --tool=callgrind`; the per-node cost is the difference of two grids' counts
//! over the difference of their node counts (docs/python.md "Speed").
use fullcircle_core::analysis::allocation::{Problem, optimum};
use fullcircle_core::analysis::correlation::Correlation;
use fullcircle_core::analysis::sensitivity::GlobalIndices;
use fullcircle_core::analysis::workspace::GridSize;
use fullcircle_core::design::Design;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(String::as_str).unwrap_or("sensitivity");
    let grid = GridSize::parse(args.get(2).map(String::as_str).unwrap_or("71x41")).unwrap();
    let repeat: usize = args.get(3).and_then(|r| r.parse().ok()).unwrap_or(1);
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build_global()
        .unwrap();
    let design = Design::default();
    let t0 = std::time::Instant::now();
    for _ in 0..repeat {
        match what {
            "sensitivity" => {
                let g = GlobalIndices::compute(&design, grid);
                std::hint::black_box(g);
            }
            "optimum" => {
                let p = Problem::compute_with(&design, grid, &Correlation::default());
                let o = optimum::solve(&p).unwrap();
                std::hint::black_box(o);
            }
            other => panic!("what: sensitivity or optimum, not {other}"),
        }
    }
    let dt = t0.elapsed().as_secs_f64() / repeat as f64;
    eprintln!(
        "{what} on {grid}: {:.3} ms each ({repeat} runs, one thread)",
        dt * 1e3
    );
}
