//! The machines a set of measured struts builds (docs/model.md §16): the pairs of each type
//! chosen ([`super::pairing`]), dealt to machines in sorted order, each pair oriented to
//! minimise the machine's worst-node tilt error, and each machine's accuracy with its
//! `Δld` fixed and every other source random at the tolerance set.

use super::pairing::{self, Objective};
use super::struts::{self, Strut, StrutType};
use crate::analysis::montecarlo::{self, MonteCarloError, MonteCarloSettings};
use crate::analysis::sensitivity::N_KINDS;
use crate::analysis::workspace::{GridSize, TaskGrid};
use crate::design::Design;
use rayon::prelude::*;
use std::sync::atomic::AtomicBool;

/// The default grid of the machines' worst node (docs/cli.md).
pub const DEFAULT_GRID: GridSize = GridSize { nr: 36, nz: 21 };

/// The `Δld` column of each chain in `J_θ`'s 15 orientation sources.
pub const DLD_COLUMNS: [usize; 3] = [0, 5, 10];

/// Why an assembly cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssemblyError {
    /// The struts' deviations (the message names the line and the strut).
    #[error("{0}")]
    Input(String),
    /// A setting (`machines`, `batch`, `spares`, `u_um`, `batches`, `tolerances`, or
    /// `struts` for what the struts allow); the message starts with the value given.
    #[error("{key} {message}")]
    Setting { key: &'static str, message: String },
    #[error("no node of the task grid is reachable")]
    NoReachableNode,
    #[error("machine {machine}'s Monte Carlo: {source}")]
    MonteCarlo {
        machine: usize,
        source: MonteCarloError,
    },
    #[error("the assembly was cancelled")]
    Cancelled,
}

/// How the struts are assembled.
#[derive(Debug, Clone, PartialEq)]
pub struct AssembleSettings {
    pub objective: Objective,
    /// Machines to build (`None`: the most the struts allow).
    pub machines: Option<usize>,
    /// The grid of the worst node (default 36×21), also the Monte Carlo's.
    pub grid: GridSize,
    /// Monte Carlo samples a machine (0: none), its seed, and the tolerance set's
    /// distributions, mean shifts and measured parts (its grid is `grid`; the sources are
    /// independent: a correlation is not modelled). The shifts and the parts' σ enter the
    /// first-order figures too.
    pub monte_carlo: MonteCarloSettings,
}

impl Default for AssembleSettings {
    fn default() -> Self {
        Self {
            objective: Objective::Rss,
            machines: None,
            grid: DEFAULT_GRID,
            monte_carlo: MonteCarloSettings::default(),
        }
    }
}

/// One parallelogram of a machine.
#[derive(Debug, Clone, PartialEq)]
pub struct MachinePair {
    /// The chain it is built into: 1, 2 or 3.
    pub chain: usize,
    /// Indices into the struts given: `struts[0]` at position 1 (`C_i1`).
    pub struts: [usize; 2],
    /// `d_a − d_b`, µm.
    pub dld_um: f64,
    /// `(d_a + d_b)/2`, µm.
    pub dla_um: f64,
}

/// A machine's Monte Carlo: its yield as `montecarlo` counts it, and the empirical
/// worst-node root-mean-square errors.
#[derive(Debug, Clone, PartialEq)]
pub struct MachineMonteCarlo {
    pub yield_worst: f64,
    pub yield_mean: f64,
    pub rms_alpha_worst_urad: f64,
    pub rms_phi_worst_urad: f64,
}

/// One machine: its three pairs (chains 1, 2, 3) and its accuracy.
#[derive(Debug, Clone, PartialEq)]
pub struct Machine {
    pub pairs: [MachinePair; 3],
    /// `max_p √(|m_α|² + Σ_{i∉ld} σ² |J_α[·,i]|²)`, µrad (docs/model.md §16; `m_α` with
    /// the other sources' mean shifts, if any).
    pub rms_alpha_worst_urad: f64,
    /// The same for the spin `θ_z`.
    pub rms_phi_worst_urad: f64,
    pub monte_carlo: Option<MachineMonteCarlo>,
}

/// The machines of one way of pairing, with the struts left over and each type's objective.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly {
    pub machines: Vec<Machine>,
    /// Indices of the struts no machine takes, in file order.
    pub unused: Vec<usize>,
    /// The objective of the chosen pairs of each type (chain 12, chain 3): the largest
    /// `|Δld|` (µm) for `max`, `Σ Δld²` (µm²) for `rss`.
    pub objective_value: [f64; 2],
}

/// The optimal assembly and the one of pairing in file order, side by side.
#[derive(Debug, Clone, PartialEq)]
pub struct AssemblyResult {
    pub objective: Objective,
    pub matched: Assembly,
    pub file_order: Assembly,
    /// The tolerance set's σ the machines were judged with.
    pub sigma: [f64; N_KINDS],
}

/// The first-order terms of one node that a machine's accuracy needs: the `Δld` columns
/// of the tilt and the spin, and the variance of every other allocated source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeTerms {
    pub rho: f64,
    pub z: f64,
    /// `J_θ[r|t, dld_i]` for chains 1..3.
    pub ld_alpha: [[f64; 2]; 3],
    /// `J_θ[z, dld_i]`.
    pub ld_phi: [f64; 3],
    /// `Σ_{i∉ld} σ_k(i)² |J_α[·,i]|²` and the same for the spin.
    pub rest_alpha: f64,
    pub rest_phi: f64,
    /// The mean error of the other sources' mean shifts, `Σ_{i∉ld} J_θ[·,i] shift_k(i)`
    /// (tilt r, t and spin; zero without shifts).
    pub rest_mean: [f64; 3],
}

/// The terms of every reachable node of a grid for the tolerance set `sigma`.
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyGrid {
    pub nodes: Vec<NodeTerms>,
}

impl AccuracyGrid {
    /// The terms for kind standard deviations `sigma` and mean shifts `shift`.
    pub fn new(
        design: &Design,
        size: GridSize,
        sigma: &[f64; N_KINDS],
        shift: &[f64; N_KINDS],
    ) -> Result<Self, AssemblyError> {
        let grid = TaskGrid::new(design, size);
        let kind_of = crate::analysis::contributions::kind_of_source();
        let nodes: Vec<NodeTerms> = (0..size.nodes())
            .into_par_iter()
            .filter_map(|k| {
                let (rho, z) = grid.point(k);
                let (_, maps) = TaskGrid::evaluate(design, rho, z).ok()?;
                let j = &maps.orientation;
                let mut t = NodeTerms {
                    rho,
                    z,
                    ld_alpha: [[0.0; 2]; 3],
                    ld_phi: [0.0; 3],
                    rest_alpha: 0.0,
                    rest_phi: 0.0,
                    rest_mean: [0.0; 3],
                };
                for (i, &c) in DLD_COLUMNS.iter().enumerate() {
                    t.ld_alpha[i] = [j[(0, c)], j[(1, c)]];
                    t.ld_phi[i] = j[(2, c)];
                }
                for (src, kind) in kind_of.iter().enumerate() {
                    let Some(kind) = *kind else { continue };
                    if DLD_COLUMNS.contains(&src) {
                        continue;
                    }
                    let s2 = sigma[kind] * sigma[kind];
                    t.rest_alpha += s2 * (j[(0, src)].powi(2) + j[(1, src)].powi(2));
                    t.rest_phi += s2 * j[(2, src)].powi(2);
                    for row in 0..3 {
                        t.rest_mean[row] += j[(row, src)] * shift[kind];
                    }
                }
                Some(t)
            })
            .collect();
        if nodes.is_empty() {
            return Err(AssemblyError::NoReachableNode);
        }
        Ok(Self { nodes })
    }

    /// The root-mean-square tilt and spin error at one node with the chains' `Δld` fixed:
    /// the mean (of the `Δld` and the other sources' shifts) squared plus the variance.
    pub fn rms_at(t: &NodeTerms, dld: [f64; 3]) -> (f64, f64) {
        let mut m = [t.rest_mean[0], t.rest_mean[1]];
        let mut mz = t.rest_mean[2];
        for ((a, z), d) in t.ld_alpha.iter().zip(&t.ld_phi).zip(dld) {
            m[0] += a[0] * d;
            m[1] += a[1] * d;
            mz += z * d;
        }
        (
            (m[0] * m[0] + m[1] * m[1] + t.rest_alpha).sqrt(),
            (mz * mz + t.rest_phi).sqrt(),
        )
    }

    /// The worst node's root-mean-square tilt and spin errors (each its own worst node).
    pub fn worst(&self, dld: [f64; 3]) -> (f64, f64) {
        self.nodes.iter().fold((0.0, 0.0), |(a, p), t| {
            let (ta, tp) = Self::rms_at(t, dld);
            (a.max(ta), p.max(tp))
        })
    }
}

/// How many machines to build: the one asked for, checked, else the most the struts allow.
pub fn machines_to_build(struts: &[Strut], asked: Option<usize>) -> Result<usize, AssemblyError> {
    let count = |k: StrutType| struts.iter().filter(|s| s.kind == k).count();
    let (n12, n3) = (count(StrutType::Chain12), count(StrutType::Chain3));
    let most = struts::most_machines(struts);
    let setting = |key, message| AssemblyError::Setting { key, message };
    if most == 0 {
        return Err(setting(
            "struts",
            format!(
                "{n12} chain-12 and {n3} chain-3 struts: one machine needs 4 chain-12 and 2 chain-3 struts"
            ),
        ));
    }
    match asked {
        None => Ok(most),
        Some(0) => Err(setting("machines", "0: build at least one machine".into())),
        Some(m) if m > most => Err(setting(
            "machines",
            format!(
                "{m}: the file's {n12} chain-12 and {n3} chain-3 struts build at most {most} (4 chain-12 and 2 chain-3 struts each)"
            ),
        )),
        Some(m) => Ok(m),
    }
}

/// Assembles `struts` (deviations from `design`'s nominals) into machines, optimally and in
/// file order, judging each machine at the tolerance set `sigma`. `progress` gets the
/// machines whose Monte Carlo is done (of both assemblies); `cancel` stops it.
pub fn assemble(
    design: &Design,
    struts: &[Strut],
    sigma: &[f64; N_KINDS],
    settings: &AssembleSettings,
    progress: &(dyn Fn(usize) + Sync),
    cancel: &AtomicBool,
) -> Result<AssemblyResult, AssemblyError> {
    let deviations = struts::deviations(struts, design).map_err(AssemblyError::Input)?;
    let machines = machines_to_build(struts, settings.machines)?;
    // A kind drawn from measured parts has the sample's σ (as `montecarlo` takes it) and
    // the sample's mean (its values are drawn as they are, not shifted).
    let mut sigma = *sigma;
    let mut mean = settings.monte_carlo.shift;
    for (k, p) in settings.monte_carlo.parts.iter().enumerate() {
        if let Some(p) = p {
            sigma[k] = p.sigma();
            mean[k] = p.mean();
        }
    }
    let sigma = &sigma;
    let grid = AccuracyGrid::new(design, settings.grid, sigma, &mean)?;
    let of_type = |k: StrutType| -> Vec<usize> {
        (0..struts.len()).filter(|&i| struts[i].kind == k).collect()
    };
    let members = [of_type(StrutType::Chain12), of_type(StrutType::Chain3)];
    let build = |pairs: [Vec<[usize; 2]>; 2], orient: bool| -> Vec<Machine> {
        (0..machines)
            .into_par_iter()
            .map(|m| {
                let chosen = [pairs[0][2 * m], pairs[0][2 * m + 1], pairs[1][m]];
                machine(&grid, &deviations, chosen, orient)
            })
            .collect()
    };
    // Optimal: each type's pairs by the objective, in sorted order.
    let mut matched_pairs: [Vec<[usize; 2]>; 2] = Default::default();
    let mut matched_value = [0.0; 2];
    // File order: neighbours in the file, the first at position 1.
    let mut file_pairs: [Vec<[usize; 2]>; 2] = Default::default();
    let mut file_value = [0.0; 2];
    for t in StrutType::ALL {
        let idx = &members[t.index()];
        let p = machines * t.pairs_per_machine();
        let values: Vec<f64> = idx.iter().map(|&i| deviations[i]).collect();
        let pairing = pairing::pair(&values, p, settings.objective)
            .expect("machines_to_build leaves enough struts of each type");
        matched_pairs[t.index()] = pairing
            .pairs
            .iter()
            .map(|[a, b]| [idx[*a], idx[*b]])
            .collect();
        matched_value[t.index()] = pairing.value;
        file_pairs[t.index()] = (0..p).map(|k| [idx[2 * k], idx[2 * k + 1]]).collect();
        file_value[t.index()] = settings.objective.value(
            file_pairs[t.index()]
                .iter()
                .map(|[a, b]| deviations[*a] - deviations[*b]),
        );
    }
    let unused = |pairs: &[Vec<[usize; 2]>; 2]| -> Vec<usize> {
        let mut used = vec![false; struts.len()];
        for [a, b] in pairs.iter().flatten() {
            used[*a] = true;
            used[*b] = true;
        }
        (0..struts.len()).filter(|&i| !used[i]).collect()
    };
    let mut matched = Assembly {
        unused: unused(&matched_pairs),
        machines: build(matched_pairs, true),
        objective_value: matched_value,
    };
    let mut file_order = Assembly {
        unused: unused(&file_pairs),
        machines: build(file_pairs, false),
        objective_value: file_value,
    };
    if settings.monte_carlo.samples > 0 {
        let mc = MonteCarloSettings {
            grid: settings.grid,
            correlation: Default::default(),
            ..settings.monte_carlo.clone()
        };
        let mut done = 0;
        for assembly in [&mut matched, &mut file_order] {
            for (m, machine) in assembly.machines.iter_mut().enumerate() {
                let fixed: [[f64; 2]; 3] = std::array::from_fn(|c| {
                    let [a, b] = machine.pairs[c].struts;
                    [deviations[a], deviations[b]]
                });
                let r = montecarlo::run_with_struts(design, sigma, &mc, &fixed, &|_| {}, cancel)
                    .map_err(|e| match e {
                        MonteCarloError::Cancelled => AssemblyError::Cancelled,
                        source => AssemblyError::MonteCarlo {
                            machine: m + 1,
                            source,
                        },
                    })?;
                machine.monte_carlo = Some(MachineMonteCarlo {
                    yield_worst: r.yield_worst,
                    yield_mean: r.yield_mean,
                    rms_alpha_worst_urad: r.empirical_max_sigma_alpha,
                    rms_phi_worst_urad: r.empirical_max_sigma_phi,
                });
                done += 1;
                progress(done);
            }
        }
    }
    Ok(AssemblyResult {
        objective: settings.objective,
        matched,
        file_order,
        sigma: *sigma,
    })
}

/// The machine of three pairs (chains 1, 2, 3), each `[lower, higher]` or as the file has
/// them; with `orient`, the orientation of the 2³ that minimises the worst-node tilt RMS
/// (ties: the first in the order `(chain 1, chain 2, chain 3)` unflipped first).
fn machine(grid: &AccuracyGrid, d: &[f64], chosen: [[usize; 2]; 3], orient: bool) -> Machine {
    let oriented = |flips: usize| -> [[usize; 2]; 3] {
        std::array::from_fn(|c| {
            let [a, b] = chosen[c];
            if flips >> c & 1 == 1 { [b, a] } else { [a, b] }
        })
    };
    let dld =
        |s: &[[usize; 2]; 3]| -> [f64; 3] { std::array::from_fn(|c| d[s[c][0]] - d[s[c][1]]) };
    let mut best = oriented(0);
    let mut best_worst = grid.worst(dld(&best));
    if orient {
        for flips in 1..8 {
            let s = oriented(flips);
            let w = grid.worst(dld(&s));
            if w.0 < best_worst.0 {
                best = s;
                best_worst = w;
            }
        }
    }
    let pairs = std::array::from_fn(|c| {
        let [a, b] = best[c];
        MachinePair {
            chain: c + 1,
            struts: [a, b],
            dld_um: d[a] - d[b],
            dla_um: 0.5 * (d[a] + d[b]),
        }
    });
    Machine {
        pairs,
        rms_alpha_worst_urad: best_worst.0,
        rms_phi_worst_urad: best_worst.1,
        monte_carlo: None,
    }
}

/// The assignment as CSV (`machine,chain,strut_a,strut_b,dld_um,dla_um`; ids quoted where
/// they must be), numbers as the shortest text that reads back the same.
pub fn pairs_csv(a: &Assembly, struts: &[Strut]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = ["machine", "chain", "strut_a", "strut_b", "dld_um", "dla_um"];
    // Writing into memory cannot fail.
    let _ = w.write_record(header);
    for (m, machine) in a.machines.iter().enumerate() {
        for p in &machine.pairs {
            let _ = w.write_record([
                (m + 1).to_string(),
                p.chain.to_string(),
                struts[p.struts[0]].id.clone(),
                struts[p.struts[1]].id.clone(),
                p.dld_um.to_string(),
                p.dla_um.to_string(),
            ]);
        }
    }
    w.into_inner().unwrap_or_default()
}
