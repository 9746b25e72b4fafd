//! Selective assembly (docs/model.md §16): the pairing against a brute force over every
//! pairing and an independent implementation, the plan against an independent simulation,
//! a machine's accuracy against the sum of docs/model.md §16 computed from the error maps and against its
//! Monte Carlo, and the struts file's bad input.

use fullcircle_core::analysis::montecarlo::MonteCarloSettings;
use fullcircle_core::analysis::workspace::{GridSize, TaskGrid};
use fullcircle_core::assembly::machines::{AccuracyGrid, DLD_COLUMNS};
use fullcircle_core::assembly::{
    self, AssembleSettings, Objective, PlanSettings, Strut, parse_struts,
};
use fullcircle_core::design::Design;
use fullcircle_core::error_model::sources::{KIND_MEMBERS, KINDS, N_ORIENTATION};
use std::sync::atomic::AtomicBool;

/// A small deterministic generator (xorshift64*), independent of the crate's streams.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Box–Muller.
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Every way of choosing `p` disjoint pairs of `values`: the best objective.
fn brute_force(values: &[f64], p: usize, objective: Objective) -> f64 {
    fn go(v: &[f64], free: &mut Vec<bool>, p: usize, chosen: &mut Vec<f64>, o: Objective) -> f64 {
        if chosen.len() == p {
            return o.value(chosen.iter().copied());
        }
        let Some(i) = free.iter().position(|f| *f) else {
            return f64::INFINITY;
        };
        free[i] = false;
        // i unused …
        let mut best = go(v, free, p, chosen, o);
        // … or paired with any later free value.
        for j in i + 1..v.len() {
            if free[j] {
                free[j] = false;
                chosen.push(v[i] - v[j]);
                best = best.min(go(v, free, p, chosen, o));
                chosen.pop();
                free[j] = true;
            }
        }
        free[i] = true;
        best
    }
    go(
        values,
        &mut vec![true; values.len()],
        p,
        &mut Vec::new(),
        objective,
    )
}

#[test]
fn both_objectives_equal_a_brute_force_over_every_pairing_and_ignore_the_order() {
    let mut rng = Rng(0x5eed);
    for case in 0..300 {
        let n = 2 + case % 9;
        let mut values: Vec<f64> = (0..n).map(|_| 3.0 * rng.normal()).collect();
        if case % 7 == 0 {
            // Ties.
            values[0] = values[n - 1];
        }
        for p in 1..=n / 2 {
            for objective in [Objective::Max, Objective::Rss] {
                let got = assembly::pair(&values, p, objective).unwrap();
                let want = brute_force(&values, p, objective);
                assert!(
                    (got.value - want).abs() <= 1e-12 * want.max(1.0),
                    "{objective:?} n {n} p {p}: {} against {want} ({values:?})",
                    got.value
                );
                // The pairs are p disjoint pairs whose objective is the value.
                let mut used: Vec<usize> = got.pairs.iter().flatten().copied().collect();
                assert_eq!(used.len(), 2 * p);
                used.sort();
                used.dedup();
                assert_eq!(used.len(), 2 * p);
                let value = objective.value(got.pairs.iter().map(|[a, b]| values[*a] - values[*b]));
                assert!((value - got.value).abs() <= 1e-12 * value.max(1.0));
                // Reversed and rotated files give the same objective.
                let mut other = values.clone();
                other.reverse();
                other.rotate_left(case % n);
                let again = assembly::pair(&other, p, objective).unwrap();
                assert!((again.value - got.value).abs() <= 1e-12 * want.max(1.0));
            }
        }
        assert!(assembly::pair(&values, n / 2 + 1, Objective::Rss).is_none());
    }
}

/// An independent `rss`: top-down over sorted positions with memo, any neighbour couple.
fn independent_rss(values: &[f64], p: usize) -> f64 {
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let mut memo = vec![vec![None; p + 1]; n + 1];
    fn f(k: usize, m: usize, s: &[f64], memo: &mut Vec<Vec<Option<f64>>>) -> f64 {
        // Best of the first k values making m pairs.
        if m == 0 {
            return 0.0;
        }
        if k < 2 * m {
            return f64::INFINITY;
        }
        if let Some(v) = memo[k][m] {
            return v;
        }
        let skip = f(k - 1, m, s, memo);
        let take = f(k - 2, m - 1, s, memo) + (s[k - 1] - s[k - 2]).powi(2);
        let v = skip.min(take);
        memo[k][m] = Some(v);
        v
    }
    f(n, p, &s, &mut memo)
}

/// An independent `max`: the candidate thresholds in increasing order, each checked by the
/// most disjoint neighbour couples within it (a dynamic programme, not a scan).
fn independent_max(values: &[f64], p: usize) -> f64 {
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    let mut gaps: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
    gaps.sort_by(f64::total_cmp);
    for t in gaps {
        let mut best = vec![0usize; s.len() + 1];
        for k in 2..=s.len() {
            best[k] = best[k - 1];
            if s[k - 1] - s[k - 2] <= t {
                best[k] = best[k].max(best[k - 2] + 1);
            }
        }
        if best[s.len()] >= p {
            return t;
        }
    }
    f64::INFINITY
}

#[test]
fn on_a_hidden_batch_the_objectives_equal_an_independent_implementation() {
    let mut rng = Rng(0xba7c4);
    // A batch of 700 struts with a spread that is not normal, and some equal lengths.
    let values: Vec<f64> = (0..700)
        .map(|i| {
            let x = 2.0 * rng.normal() + if i % 3 == 0 { 4.0 } else { 0.0 };
            (x * 1000.0).round() / 1000.0
        })
        .collect();
    for p in [1, 17, 200, 333, 350] {
        let rss = assembly::pair(&values, p, Objective::Rss).unwrap().value;
        let want = independent_rss(&values, p);
        assert!(
            (rss - want).abs() <= 1e-9 * want.max(1e-12),
            "rss p {p}: {rss} against {want}"
        );
        let max = assembly::pair(&values, p, Objective::Max).unwrap().value;
        let want = independent_max(&values, p);
        assert!(
            (max - want).abs() <= 1e-9,
            "max p {p}: {max} against {want}"
        );
    }
}

/// An independent simulation of the plan for u = 0: the quantile of the true |Δld| over
/// every chosen pair of `k` batches of `n` struts of σ 1, `p` pairs chosen by `rss`.
fn independent_quantile(n: usize, p: usize, k: usize, u: f64, sigma: f64, seed: u64) -> f64 {
    let mut rng = Rng(seed);
    let mut pooled = Vec::new();
    for _ in 0..k {
        let truth: Vec<f64> = (0..n).map(|_| sigma * rng.normal()).collect();
        let measured: Vec<f64> = truth.iter().map(|t| t + u * rng.normal()).collect();
        // Pairs by rss on the measured values: the memo recursion, read back.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|a, b| measured[*a].total_cmp(&measured[*b]));
        let s: Vec<f64> = order.iter().map(|&i| measured[i]).collect();
        let mut f = vec![vec![f64::INFINITY; p + 1]; n + 1];
        for row in f.iter_mut() {
            row[0] = 0.0;
        }
        for kk in 2..=n {
            for m in 1..=p {
                f[kk][m] = f[kk - 1][m].min(f[kk - 2][m - 1] + (s[kk - 1] - s[kk - 2]).powi(2));
            }
        }
        let (mut kk, mut m) = (n, p);
        while m > 0 {
            if f[kk][m] == f[kk - 1][m] {
                kk -= 1;
            } else {
                pooled.push((truth[order[kk - 1]] - truth[order[kk - 2]]).abs());
                kk -= 2;
                m -= 1;
            }
        }
    }
    pooled.sort_by(f64::total_cmp);
    let rank = (0.9973 * pooled.len() as f64).ceil() as usize;
    pooled[rank - 1]
}

#[test]
fn the_plans_loosening_agrees_with_an_independent_simulation() {
    let cancel = AtomicBool::new(false);
    let sigma_star = 0.21;
    let settings = PlanSettings {
        batch: 24,
        spares: 1.0 / 6.0,
        u_um: 0.0,
        batches: 2000,
        seed: 3,
    };
    assert_eq!(settings.pairs(), 10);
    let got = assembly::plan::plan_kind(sigma_star, &settings, &cancel).unwrap();
    let q = independent_quantile(24, 10, 4000, 0.0, 1.0, 77);
    let want = (3.0 * sigma_star / q) / (sigma_star / std::f64::consts::SQRT_2);
    assert!(
        (got.loosening / want - 1.0).abs() <= 0.10,
        "loosening {} against {want}",
        got.loosening
    );
    // The reference simulation of docs/model.md §16: about 11.8 (and 2.6 with no spares).
    assert!((10.5..13.5).contains(&got.loosening), "{}", got.loosening);
    let none = assembly::plan::plan_kind(
        sigma_star,
        &PlanSettings {
            spares: 0.0,
            ..settings
        },
        &cancel,
    )
    .unwrap();
    assert!((2.3..3.0).contains(&none.loosening), "{}", none.loosening);
    // Random pairing's strut σ is σ*/√2.
    assert!((got.strut_sigma_random_um - sigma_star / 2f64.sqrt()).abs() < 1e-15);
    // A matched pair's struts are alike: Δla's spread is close to the strut σ.
    let ratio = got.dla_sigma_matched_um / got.strut_sigma_matched_um;
    assert!((0.8..1.05).contains(&ratio), "{ratio}");
}

#[test]
fn matching_on_noise_buys_little() {
    let cancel = AtomicBool::new(false);
    let sigma_star = 0.2;
    let at = |u: f64| {
        assembly::plan::plan_kind(
            sigma_star,
            &PlanSettings {
                u_um: u,
                ..PlanSettings::default()
            },
            &cancel,
        )
        .unwrap()
    };
    // u = σ_s: the matched σ is about σ* (a pair's true difference has variance
    // 2σ²u²/(σ²+u²) = σ² when the measured values agree), so the loosening is about √2.
    let equal = at(sigma_star);
    assert!(
        (equal.loosening / 2f64.sqrt() - 1.0).abs() < 0.12,
        "u = σ*: {}",
        equal.loosening
    );
    assert!((equal.strut_sigma_matched_um / sigma_star - 1.0).abs() < 0.12);
    // The loosening falls towards 1 as u grows.
    let (a, b, c) = (at(0.05), at(1.0), at(20.0));
    assert!(a.loosening > equal.loosening && equal.loosening > b.loosening);
    assert!(b.loosening > c.loosening, "{} {}", b.loosening, c.loosening);
    assert!((c.loosening - 1.0).abs() < 0.05, "u ≫ σ: {}", c.loosening);
}

/// Struts of known deviations: `n12` chain-12 and `n3` chain-3.
fn struts(n12: usize, n3: usize, spread: f64, seed: u64) -> Vec<Strut> {
    let mut rng = Rng(seed);
    let mut text = "id,chain,deviation_um\n".to_string();
    for i in 0..n12 {
        text.push_str(&format!("a{i},12,{}\n", spread * rng.normal()));
    }
    for i in 0..n3 {
        text.push_str(&format!("b{i},3,{}\n", spread * rng.normal()));
    }
    parse_struts(&text).unwrap()
}

#[test]
fn a_machines_rms_error_is_the_models_sum_from_the_maps_and_its_monte_carlo_agrees() {
    let design = Design::default();
    let sigma = fullcircle_core::analysis::allocation::optimum::default_sigma(&design).unwrap();
    let list = struts(12, 6, 1.0, 11);
    let grid = GridSize { nr: 12, nz: 7 };
    // A mean shift of dg12 (a bias of the other sources): it enters the mean with the Δld.
    let mut shift = [0.0; KINDS.len()];
    let dg12 = KINDS.iter().position(|k| *k == "dg12").unwrap();
    shift[dg12] = 0.4;
    let settings = AssembleSettings {
        objective: Objective::Rss,
        machines: None,
        grid,
        monte_carlo: MonteCarloSettings {
            samples: 2000,
            seed: 5,
            shift,
            ..MonteCarloSettings::default()
        },
    };
    let cancel = AtomicBool::new(false);
    let r = assembly::assemble(&design, &list, &sigma, &settings, &|_| {}, &cancel).unwrap();
    assert_eq!(r.matched.machines.len(), 3);
    let d = assembly::struts::deviations(&list, &design).unwrap();
    let mut kind_of = [None; N_ORIENTATION];
    for (k, members) in KIND_MEMBERS.iter().enumerate() {
        for &m in *members {
            kind_of[m] = Some(k);
        }
    }
    let g = TaskGrid::new(&design, grid);
    for machine in r.matched.machines.iter().chain(&r.file_order.machines) {
        let dld: Vec<f64> = machine
            .pairs
            .iter()
            .map(|p| d[p.struts[0]] - d[p.struts[1]])
            .collect();
        for p in &machine.pairs {
            assert_eq!(p.dld_um, d[p.struts[0]] - d[p.struts[1]]);
            assert_eq!(p.dla_um, 0.5 * (d[p.struts[0]] + d[p.struts[1]]));
        }
        // §16 from errmap's maps at every node: m_α = Σ J_α[·,ld] Δld (and the shift's
        // mean), the rest's variance.
        let (mut worst_a, mut worst_p) = (0.0f64, 0.0f64);
        for k in 0..grid.nodes() {
            let (rho, z) = g.point(k);
            let Ok((_, maps)) = TaskGrid::evaluate(&design, rho, z) else {
                continue;
            };
            let j = maps.orientation;
            let mut m = [0.0; 3];
            for (c, &col) in DLD_COLUMNS.iter().enumerate() {
                for row in 0..3 {
                    m[row] += j[(row, col)] * dld[c];
                }
            }
            let (mut va, mut vp) = (0.0, 0.0);
            for src in 0..N_ORIENTATION {
                if let Some(kind) = kind_of[src]
                    && KINDS[kind] != "dld12"
                    && KINDS[kind] != "dld3"
                {
                    va += sigma[kind].powi(2) * (j[(0, src)].powi(2) + j[(1, src)].powi(2));
                    vp += sigma[kind].powi(2) * j[(2, src)].powi(2);
                    for row in 0..3 {
                        m[row] += j[(row, src)] * shift[kind];
                    }
                }
            }
            worst_a = worst_a.max((m[0] * m[0] + m[1] * m[1] + va).sqrt());
            worst_p = worst_p.max((m[2] * m[2] + vp).sqrt());
        }
        assert!((machine.rms_alpha_worst_urad - worst_a).abs() <= 1e-9 * worst_a);
        assert!((machine.rms_phi_worst_urad - worst_p).abs() <= 1e-9 * worst_p);
        // The Monte Carlo's worst-node root-mean-square, within its sampling error
        // (3/√(2N) of a σ estimate, and the max over nodes of noisy estimates).
        let mc = machine.monte_carlo.as_ref().unwrap();
        let tol = 3.0 / (2.0 * 2000f64).sqrt();
        assert!(
            (mc.rms_alpha_worst_urad / worst_a - 1.0).abs() < tol,
            "{} against {worst_a}",
            mc.rms_alpha_worst_urad
        );
        assert!(
            (mc.rms_phi_worst_urad / worst_p - 1.0).abs() < tol,
            "{} against {worst_p}",
            mc.rms_phi_worst_urad
        );
        assert!((0.0..=1.0).contains(&mc.yield_worst));
    }
    // Matching beats the file's order (struts of σ 1 µm against σ* ≈ 0.2 µm).
    assert!(r.matched.objective_value[0] < r.file_order.objective_value[0]);
    let worst = |a: &assembly::Assembly| {
        a.machines
            .iter()
            .map(|m| m.rms_alpha_worst_urad)
            .fold(0.0, f64::max)
    };
    assert!(worst(&r.matched) < worst(&r.file_order));
}

#[test]
fn each_machine_takes_the_orientation_of_least_worst_tilt_and_the_sorted_pairs() {
    let design = Design::default();
    let sigma = fullcircle_core::analysis::allocation::optimum::default_sigma(&design).unwrap();
    let list = struts(17, 9, 2.0, 21);
    let settings = AssembleSettings {
        grid: GridSize { nr: 10, nz: 6 },
        monte_carlo: MonteCarloSettings {
            samples: 0,
            ..MonteCarloSettings::default()
        },
        ..AssembleSettings::default()
    };
    let cancel = AtomicBool::new(false);
    let r = assembly::assemble(&design, &list, &sigma, &settings, &|_| {}, &cancel).unwrap();
    // 17 and 9 struts build 4 machines; one chain-12 and one chain-3 strut are left over.
    assert_eq!(r.matched.machines.len(), 4);
    assert_eq!(r.matched.unused.len(), 2);
    let d = assembly::struts::deviations(&list, &design).unwrap();
    let grid = AccuracyGrid::new(&design, settings.grid, &sigma, &Default::default()).unwrap();
    let mut last = [f64::NEG_INFINITY; 2];
    for m in &r.matched.machines {
        let dld: [f64; 3] = std::array::from_fn(|c| m.pairs[c].dld_um);
        let best = (0..8)
            .map(|f: usize| {
                grid.worst(std::array::from_fn(|c| {
                    if f >> c & 1 == 1 { -dld[c] } else { dld[c] }
                }))
                .0
            })
            .fold(f64::INFINITY, f64::min);
        assert_eq!(m.rms_alpha_worst_urad, grid.worst(dld).0);
        assert!(m.rms_alpha_worst_urad <= best);
        // Dealt in sorted order: each machine's pairs lie above the last machine's.
        let low = |c: usize| d[m.pairs[c].struts[0]].min(d[m.pairs[c].struts[1]]);
        assert!(low(0) <= low(1));
        assert!(low(0) >= last[0] && low(2) >= last[1]);
        last = [low(1), low(2)];
    }
    assert!(
        r.file_order
            .machines
            .iter()
            .all(|m| m.monte_carlo.is_none())
    );
    // A machine count beyond the struts' is refused, naming the count.
    let e = assembly::assemble(
        &design,
        &list,
        &sigma,
        &AssembleSettings {
            machines: Some(5),
            ..settings.clone()
        },
        &|_| {},
        &cancel,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("machines 5: ") && e.contains("at most 4"),
        "{e}"
    );
}

#[test]
fn a_struts_file_with_bad_input_is_refused_naming_the_line_and_field() {
    let cases = [
        (
            "id,chain,deviation_um\na,12,1\nb,1,2\n",
            "line 3 (row 2): strut 'b': chain '1' is unknown",
        ),
        (
            "id,chain,deviation_um\na,12,1\na,3,2\n",
            "line 3 (row 2): id 'a' twice (first on line 2)",
        ),
        (
            "id,chain,length_mm\na,12,NaN\n",
            "line 2 (row 1): length_mm 'NaN' is not a finite number",
        ),
        ("id,chain,length_mm\na,12,inf\n", "is not a finite number"),
        (
            "id,chain,deviation_um\na,12,-1200\n",
            "deviation_um -1200 is beyond ±1 mm (deviation_um is in µm: a wrong unit?)",
        ),
        (
            "id,chain,deviation_um,length_mm\na,12,1,425\n",
            "both length_mm and deviation_um",
        ),
        (
            "id,chain\na,12\n",
            "no column 'length_mm' or 'deviation_um'",
        ),
        ("chain,deviation_um\n12,1\n", "no column 'id'"),
        (
            "id,chain,deviation_um\n,12,1\n",
            "line 2 (row 1): id is empty",
        ),
        ("id,chain,deviation_um\n\"a,12,1\n", "never closed"),
    ];
    for (text, want) in cases {
        let e = parse_struts(text).unwrap_err();
        assert!(e.contains(want), "{text:?}: {e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }
    // A length far from the design's nominal is a wrong unit or design, said so.
    let list = parse_struts("id,chain,length_mm\na,3,425.001\n").unwrap();
    let e = assembly::struts::deviations(&list, &Design::default()).unwrap_err();
    assert!(
        e.contains("strut 'a'") && e.contains("nominal 325 mm"),
        "{e}"
    );
    // Quoted ids, a decimal comma under ';', comments and a BOM read as they should.
    let list = parse_struts(
        "\u{feff}# batch 7\nid;chain;length_mm;note\n\"S 1; left\";12;425,0012;ok\nS2;3;325,0000;\n",
    )
    .unwrap();
    assert_eq!(list[0].id, "S 1; left");
    let d = assembly::struts::deviations(&list, &Design::default()).unwrap();
    assert!((d[0] - 1.2).abs() < 1e-9 && d[1].abs() < 1e-9, "{d:?}");
    // Too few struts for one machine.
    let few = struts(3, 2, 1.0, 1);
    let e = assembly::machines::machines_to_build(&few, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("3 chain-12 and 2 chain-3 struts: one machine needs"),
        "{e}"
    );
}

#[test]
fn plan_settings_outside_their_ranges_are_refused_by_name() {
    let d = PlanSettings::default();
    for (s, key) in [
        (PlanSettings { spares: 0.95, ..d }, "spares"),
        (PlanSettings { spares: -0.1, ..d }, "spares"),
        (PlanSettings { batch: 1, ..d }, "batch"),
        (PlanSettings { batch: 10_001, ..d }, "batch"),
        (
            PlanSettings {
                u_um: f64::NAN,
                ..d
            },
            "u_um",
        ),
        (PlanSettings { batches: 0, ..d }, "batches"),
        (
            PlanSettings {
                batch: 2,
                spares: 0.5,
                ..d
            },
            "spares",
        ),
    ] {
        assert_eq!(s.check().unwrap_err().0, key, "{s:?}");
    }
    assert!(d.check().is_ok());
}
