//! Selective assembly (issue: release, 2 cores): `assemble` on 10,000 struts with `rss` and
//! no Monte Carlo (≤ 1 s; the pairing alone is O(n·P)), the same with `max`, a machine's
//! Monte Carlo of 2,000 samples on the 36 × 21 grid (no target: its cost stated
//! separately), the plan with the default 2,000 batches without its table (≤ 10 s) and with
//! it (≤ 60 s), exact and with an uncertain measurement.
use criterion::{Criterion, criterion_group, criterion_main};
use fullcircle_core::analysis::montecarlo::MonteCarloSettings;
use fullcircle_core::assembly::{self, AssembleSettings, Objective, PlanSettings};
use fullcircle_core::design::Design;
use std::sync::atomic::AtomicBool;

/// 6,667 chain-12 and 3,333 chain-3 struts, deviations of a few µm (a fixed LCG).
fn struts() -> Vec<assembly::Strut> {
    let mut x: u64 = 12345;
    let mut next = || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
    };
    let mut text = "id,chain,deviation_um\n".to_string();
    for i in 0..6667 {
        text.push_str(&format!("a{i},12,{}\n", next()));
    }
    for i in 0..3333 {
        text.push_str(&format!("b{i},3,{}\n", next()));
    }
    assembly::parse_struts(&text).unwrap()
}

fn assembly(c: &mut Criterion) {
    let design = Design::default();
    let sigma = fullcircle_core::analysis::allocation::optimum::default_sigma(&design).unwrap();
    let list = struts();
    let cancel = AtomicBool::new(false);
    let mut g = c.benchmark_group("assembly");
    g.sample_size(10);
    for (name, objective) in [("rss", Objective::Rss), ("max", Objective::Max)] {
        let settings = AssembleSettings {
            objective,
            monte_carlo: MonteCarloSettings {
                samples: 0,
                ..MonteCarloSettings::default()
            },
            ..AssembleSettings::default()
        };
        g.bench_function(
            format!("assemble_10000_struts_{name}_no_monte_carlo"),
            |b| {
                b.iter(|| {
                    assembly::assemble(&design, &list, &sigma, &settings, &|_| {}, &cancel).unwrap()
                })
            },
        );
    }
    let values: Vec<f64> = list.iter().map(|s| s.deviation_um(&design)).collect();
    g.bench_function("pair_6667_values_3333_pairs_rss", |b| {
        b.iter(|| assembly::pair(&values, 3333, Objective::Rss).unwrap())
    });
    // One machine of six struts, its Monte Carlo of 2,000 samples (twice: matched and in
    // file order).
    let one = &list[..4]
        .iter()
        .chain(&list[6667..6669])
        .cloned()
        .collect::<Vec<_>>();
    let mc = AssembleSettings {
        monte_carlo: MonteCarloSettings::default(),
        ..AssembleSettings::default()
    };
    g.bench_function("one_machine_monte_carlo_2000_both_assemblies", |b| {
        b.iter(|| assembly::assemble(&design, one, &sigma, &mc, &|_| {}, &cancel).unwrap())
    });
    let grid = assembly::machines::DEFAULT_GRID;
    for (name, u) in [("exact", 0.0), ("u_0.2um", 0.2)] {
        let s = PlanSettings {
            u_um: u,
            ..PlanSettings::default()
        };
        g.bench_function(format!("plan_2000_batches_{name}"), |b| {
            b.iter(|| assembly::plan(&design, &sigma, &s, grid, false, &|_| {}, &cancel).unwrap())
        });
        g.bench_function(format!("plan_2000_batches_{name}_with_table"), |b| {
            b.iter(|| assembly::plan(&design, &sigma, &s, grid, true, &|_| {}, &cancel).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, assembly);
criterion_main!(benches);
