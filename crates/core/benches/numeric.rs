//! The numeric engine (generic/, docs/mechanisms.md) against the closed forms, per node of a
//! 36 × 21 section of the default design at θ0 = 2 rad (756 nodes, one thread; divide the
//! times by 756 for µs per node):
//! - `numeric/closed_form_36x21`: the closed-form IK and the hand-derived 63 columns;
//! - `numeric/ik_36x21`: the numeric IK, each node warm-started from its neighbour;
//! - `numeric/ik_maps_36x21`: the numeric IK and the maps by implicit differentiation;
//! - `numeric/fk_from_neighbour_36x21`: the numeric FK of each node's motor angles,
//!   continued from its neighbour's configuration;
//! - `numeric/exact_one` and `numeric/closed_exact_one`: one exact perturbed solve.
use criterion::{Criterion, criterion_group, criterion_main};
use fullcircle_core::design::Design;
use fullcircle_core::error_model::{ErrorMaps, PrimitiveErrors, exact};
use fullcircle_core::generic::{Mechanism, Solution};
use fullcircle_core::kinematics::{self, Pose};
use std::hint::black_box;

fn nodes(d: &Design) -> Vec<(f64, f64)> {
    let t = &d.task;
    let mut out = Vec::new();
    for a in 0..36 {
        for b in 0..21 {
            let b = if a % 2 == 0 { b } else { 20 - b };
            out.push((
                t.rho_min + (t.rho_max - t.rho_min) * a as f64 / 35.0,
                t.z_min + (t.z_max - t.z_min) * b as f64 / 20.0,
            ));
        }
    }
    out
}

fn numeric(c: &mut Criterion) {
    let d = Design::default();
    let text = fullcircle_core::generic::export(&d).unwrap().to_toml();
    let m = Mechanism::from_toml(&text).unwrap();
    let nodes = nodes(&d);
    let theta0 = 2.0;
    let xyz = |(rho, z): (f64, f64)| Pose { theta0, rho, z }.xyz();
    c.bench_function("numeric/closed_form_36x21", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &(rho, z) in &nodes {
                let g = kinematics::local_at(&d, rho, z).unwrap();
                s += ErrorMaps::of_local(&d, &g).unwrap().position[(0, 0)];
            }
            black_box(s)
        })
    });
    c.bench_function("numeric/ik_36x21", |b| {
        b.iter(|| {
            let mut warm: Option<Solution> = None;
            for &n in &nodes {
                warm = Some(m.ik(xyz(n), warm.as_ref()).unwrap());
            }
            black_box(warm)
        })
    });
    c.bench_function("numeric/ik_maps_36x21", |b| {
        b.iter(|| {
            let mut warm: Option<Solution> = None;
            let mut s = 0.0;
            for &n in &nodes {
                let sol = m.ik(xyz(n), warm.as_ref()).unwrap();
                s += m.maps(&sol).unwrap().sources[(0, 0)];
                warm = Some(sol);
            }
            black_box(s)
        })
    });
    let solutions: Vec<Solution> = {
        let mut warm: Option<Solution> = None;
        nodes
            .iter()
            .map(|&n| {
                let s = m.ik(xyz(n), warm.as_ref()).unwrap();
                warm = Some(s);
                s
            })
            .collect()
    };
    c.bench_function("numeric/fk_from_neighbour_36x21", |b| {
        b.iter(|| {
            let mut prev = solutions[0];
            for s in &solutions {
                prev = m.fk_from(&prev, s.motors).unwrap();
            }
            black_box(prev)
        })
    });
    let mut errors = PrimitiveErrors::default();
    errors.chain1.dl2_1 = 20.0;
    errors.chain2.ub_r = 50.0;
    errors.chain3.da_t = -15.0;
    let config = kinematics::inverse(
        &d,
        Pose {
            theta0,
            rho: 480.0,
            z: 90.0,
        },
    )
    .unwrap();
    let sol = m.ik(config.pose.xyz(), None).unwrap();
    let mut values = vec![0.0; m.primitive_names().len()];
    for (i, chain) in errors.chains().iter().enumerate() {
        for (name, v) in chain.values() {
            values[m
                .primitive_index(&format!("chain{}.{name}", i + 1))
                .unwrap()] = v;
        }
    }
    c.bench_function("numeric/exact_one", |b| {
        b.iter(|| black_box(m.exact(&sol, &values).unwrap()))
    });
    c.bench_function("numeric/closed_exact_one", |b| {
        b.iter(|| black_box(exact::solve(&d, &config, &errors).unwrap()))
    });
}

criterion_group!(benches, numeric);
criterion_main!(benches);
