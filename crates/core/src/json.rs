//! The JSON shapes of docs/cli.md, built in one place for the command line's `--json` and
//! the Python package (python/), so both print the same keys and the same numbers.

use crate::analysis::allocation::optimum::{Constraint, Optimum};
use crate::analysis::allocation::{Evaluation, Problem, optimum};
use crate::analysis::correlation::Correlation;
use crate::analysis::distributions::{Distribution, PartsSample};
use crate::analysis::montecarlo::MonteCarloResult;
use crate::analysis::sensitivity::{GlobalIndices, N_KINDS};
use crate::analysis::workspace::GridSize;
use crate::calibration::{self, Calibration, N_PARAMS, io};
use crate::design::Design;
use crate::error_model::sources::{self, KINDS, N_SOURCES, kind_unit};
use serde_json::{Value, json};

/// `sensitivity --json`: the grid, the unreachable count and the 48 sources' indices.
pub fn sensitivity(size: GridSize, g: &GlobalIndices) -> Value {
    let list: Vec<Value> = (0..N_SOURCES)
        .map(|k| {
            json!({
                "name": sources::source_name(k),
                "unit": sources::source_unit(k),
                "mu_alpha": g.mu_alpha[k],
                "mu_phi": g.mu_phi[k],
                "mu_r": g.mu_r[k],
                "inert": g.inert[k],
            })
        })
        .collect();
    json!({"grid": [size.nr, size.nz], "unreachable": g.unreachable, "sources": list})
}

/// The nine kinds of an allocation: name, unit, σ, ±T = 3·Cp·σ, inert.
pub fn kinds(problem: &Problem, sigma: &[f64; N_KINDS], cp: f64) -> Vec<Value> {
    (0..N_KINDS)
        .map(|k| {
            json!({
                "name": KINDS[k],
                "unit": kind_unit(k),
                "sigma": sigma[k],
                "tolerance": 3.0 * cp * sigma[k],
                "inert": problem.inert[k],
            })
        })
        .collect()
}

/// `allocate --json` of one method's evaluation.
pub fn evaluation(
    cp: f64,
    method: &str,
    problem: &Problem,
    e: &Evaluation,
    opt_cost: f64,
    seconds: f64,
    convergence: &[Option<f64>],
) -> Value {
    json!({
        "method": method,
        "kinds": kinds(problem, &e.sigma, cp),
        "cp": cp,
        "cost": e.cost,
        "max_sigma_alpha": e.max_sigma_alpha,
        "max_sigma_phi": e.max_sigma_phi,
        "feasible": e.feasible,
        "slack_alpha": 1.0 - e.max_sigma_alpha / problem.sigma_alpha_max,
        "slack_phi": 1.0 - e.max_sigma_phi / problem.sigma_phi_max,
        "optimum_cost": opt_cost,
        "cost_ratio": e.cost / opt_cost,
        "seconds": seconds,
        "convergence": convergence,
    })
}

/// The optimum's active constraints: a node's bound with its `(ρ, z)`, or a kind's upper
/// limit.
pub fn active(problem: &Problem, o: &Optimum) -> Vec<Value> {
    o.active()
        .iter()
        .map(|c| match c {
            Constraint::Alpha(r) | Constraint::Phi(r) => {
                let (rho, z) = problem.row_point(*r);
                json!({
                    "bound": if matches!(c, Constraint::Alpha(_)) { "sigma_alpha" } else { "sigma_phi" },
                    "rho_mm": rho,
                    "z_mm": z,
                })
            }
            Constraint::Upper(k) => json!({"bound": "sigma_upper", "kind": KINDS[*k]}),
        })
        .collect()
}

/// `allocate --method optimum --json`.
pub fn optimum(cp: f64, design: &Design, problem: &Problem, o: &Optimum, seconds: f64) -> Value {
    let mut v = evaluation(
        cp,
        "optimum",
        problem,
        &o.evaluation,
        o.evaluation.cost,
        seconds,
        &[],
    );
    v["duality_gap"] = json!(o.duality_gap);
    v["active_constraints"] = json!(
        o.active()
            .iter()
            .map(optimum::constraint_name)
            .collect::<Vec<_>>()
    );
    v["active"] = json!(active(problem, o));
    v["max_violation"] = json!(o.max_violation);
    // ∂f*/∂dimension by the envelope theorem (docs/model.md §11).
    v["design_gradient"] = json!(
        crate::analysis::design_opt::design_gradient(design, problem, o)
            .iter()
            .zip(crate::analysis::design_opt::DIMENSIONS)
            .map(|(g, name)| json!({"name": name, "d_cost_per_mm": g}))
            .collect::<Vec<_>>()
    );
    v["rounds"] = json!(o.rounds);
    v["working_rows"] = json!(o.working_rows);
    v["rows_kept"] = json!(problem.rows_before_pruning);
    v["rows_before_pruning"] = json!(problem.rows_before_pruning);
    v
}

/// What `montecarlo --json` says beside the run's result.
pub struct MonteCarloInputs<'a> {
    pub seed: u64,
    pub grid: GridSize,
    /// Where σ came from (`"the certified optimum"`, a file name).
    pub source: &'a str,
    pub sigma: &'a [f64; N_KINDS],
    pub distribution: &'a [Distribution; N_KINDS],
    /// The `--distribution` flag's (what every kind not set otherwise draws).
    pub flag: Distribution,
    pub shift: &'a [f64; N_KINDS],
    pub correlation: &'a Correlation,
    pub parts: &'a [Option<PartsSample>; N_KINDS],
    pub seconds: f64,
}

/// `montecarlo --json`.
pub fn montecarlo(r: &MonteCarloResult, i: &MonteCarloInputs) -> Value {
    let distribution_name = if i.distribution.iter().all(|d| *d == i.flag) {
        i.flag.name()
    } else {
        "mixed"
    };
    let size = i.grid;
    let mut json = json!({
        "samples": r.samples,
        "seed": i.seed,
        "grid": [size.nr, size.nz],
        "nodes": r.nodes,
        "tolerances": i.source,
        "sigma": KINDS.iter().zip(i.sigma).map(|(k, s)| (k.to_string(), json!(s))).collect::<serde_json::Map<_, _>>(),
        "predicted": {"max_sigma_alpha": r.predicted_max_sigma_alpha, "max_sigma_phi": r.predicted_max_sigma_phi},
        "empirical": {
            "max_sigma_alpha": r.empirical_max_sigma_alpha,
            "max_sigma_phi": r.empirical_max_sigma_phi,
            "q9973_alpha": r.q9973_alpha,
            "q9973_phi": r.q9973_phi,
        },
        "bounds": {"sigma_alpha": r.bound_alpha, "sigma_phi": r.bound_phi},
        "nonlinearity": r.nonlinearity,
        "ok": r.ok,
        "distribution": distribution_name,
        "distributions": KINDS.iter().zip(i.distribution).map(|(k, d)| (k.to_string(), json!(d.name()))).collect::<serde_json::Map<_, _>>(),
        "shift": KINDS.iter().zip(i.shift).map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
        "yield": {"worst": r.yield_worst, "mean": r.yield_mean, "ppm_out": r.ppm_out, "worst_ci95": r.yield_worst_ci95},
        "memory_bytes": r.memory_bytes,
        "seconds": i.seconds,
    });
    if i.parts.iter().any(Option::is_some) {
        json["parts"] = (0..N_KINDS)
            .filter_map(|k| i.parts[k].as_ref().map(|p| (k, p)))
            .map(|(k, p)| {
                (
                    KINDS[k].to_string(),
                    json!({"file": p.file, "n": p.values.len(), "mean": p.mean(), "sigma": p.sigma()}),
                )
            })
            .collect::<serde_json::Map<_, _>>()
            .into();
        for (k, p) in i.parts.iter().enumerate() {
            if p.is_some() {
                json["distributions"][KINDS[k]] = json!("parts");
            }
        }
    }
    if !i.correlation.is_independent() {
        json["correlation"] = i.correlation.json();
        // Exact for normal kinds; the others through a Gaussian copula.
        json["correlated_draws"] =
            json!(if i.distribution.iter().all(|d| *d == Distribution::Normal)
                && i.parts.iter().all(Option::is_none)
            {
                "exact"
            } else {
                "gaussian_copula"
            });
    }
    json
}

/// The contract's JSON of a calibration.
pub fn calibration(cal: &Calibration) -> Value {
    let names = calibration::param_names();
    let before = calibration::ErrorSummary::of(&cal.residuals_before);
    let mut j = json!({
        "poses": cal.poses,
        "parameters": N_PARAMS,
        "rank": cal.rank,
        // A std without a noise estimate (no spare row) is null.
        "identified": cal.identified.iter().map(|(k, v, s)| json!({"name": names[*k], "value": v, "std": s.is_finite().then_some(*s)})).collect::<Vec<_>>(),
        "unidentifiable": cal.unidentifiable.iter().map(|(k, _)| names[*k].clone()).collect::<Vec<_>>(),
        "confounded": cal.unidentifiable.iter().map(|(k, combo)| json!({
            "name": names[*k],
            "with": combo.iter().map(|(b, c)| json!({"name": names[*b], "coefficient": c})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "observability": {"o1": cal.o[0], "o2": cal.o[1], "o3": cal.o[2], "o4": cal.o[3]},
        "condition": cal.condition,
        "residual_um": {"rms": cal.residual_rms, "max": cal.residual_max},
        "residual_before_um": {"rms": before.rms_um, "max": before.max_um},
        "iterations": cal.iterations,
    });
    if let Some(r) = &cal.register {
        let (t, w) = io::register_parts(r);
        j["register"] = json!({"translation_mm": t, "rotation_deg": w});
    }
    // The pairs of identified values the poses cannot tell well apart.
    j["correlated"] = calibration::correlated(cal, calibration::study::CORRELATED)
        .into_iter()
        .map(|(a, b, rho)| json!({"a": names[a], "b": names[b], "rho": rho}))
        .collect::<Vec<_>>()
        .into();
    // (Without a spare row there is no χ²/dof: the key is left out.)
    if let Some(c) = cal.chi2_per_dof.filter(|c| c.is_finite()) {
        j["chi2_per_dof"] = json!(c);
    }
    j
}

/// The prior's JSON (`"given"` or `"cross_validation"`).
pub fn prior(s: &calibration::Study) -> Value {
    match s.prior {
        Some([um, urad]) => json!({
            "um": um,
            "urad": urad,
            "chosen_by": if s.prior_chosen { "cross_validation" } else { "given" },
        }),
        None => json!("none"),
    }
}

/// The held-out validation's JSON.
pub fn validation(v: &calibration::Validation) -> Value {
    json!({
        "poses": v.poses,
        "nominal": {"rms_um": v.nominal.rms_um, "max_um": v.nominal.max_um},
        "calibrated": {"rms_um": v.calibrated.rms_um, "max_um": v.calibrated.max_um},
        "improvement": v.improvement,
    })
}

/// The poses the outlier rule set aside (`id` the file's label, "" without an id column).
pub fn rejected(rejected: &[calibration::Rejected], ids: &[String]) -> Value {
    let id = |row: usize| ids.get(row - 1).cloned().unwrap_or_default();
    rejected
        .iter()
        .map(|r| json!({"row": r.row, "id": id(r.row), "residual_um": r.residual_um}))
        .collect()
}

/// `calibrate --measurements … --json` of a study: the calibration's figures with the prior,
/// the columns ignored, the outlier rule, the poses set aside and the validation.
pub fn study(s: &calibration::Study, read: &io::Parsed, robust: bool) -> Value {
    let mut j = calibration(&s.fit.cal);
    let extra = json!({
        "prior": prior(s),
        "ignored_columns": read.ignored_columns,
        "robust": robust,
        "measured_poses": read.rows.len(),
        "rejected": rejected(&s.fit.rejected, &read.ids),
    });
    if let (Some(o), Value::Object(e)) = (j.as_object_mut(), extra) {
        o.extend(e);
    }
    if let Some(v) = &s.validation {
        j["validation"] = validation(v);
    }
    j
}

/// An angle in degrees wrapped to [0, 360).
pub fn wrapped_deg(a: f64) -> f64 {
    let d = crate::kinematics::wrap_2pi(a).to_degrees();
    if d >= 360.0 { 0.0 } else { d }
}

/// `ik --json` / `fk --json` of a configuration: the pose, the motor angles φ, the chain
/// angles θ, the joint angles β and whether each is within its limit.
pub fn configuration(design: &Design, config: &crate::kinematics::Configuration) -> Value {
    let p = config.pose.xyz();
    json!({
        "theta0_deg": wrapped_deg(config.pose.theta0),
        "rho_mm": config.pose.rho,
        "z_mm": config.pose.z,
        "x_mm": p.x,
        "y_mm": p.y,
        "phi_deg": config.motors().0.map(wrapped_deg),
        "theta_deg": config.theta.map(wrapped_deg),
        "beta_deg": config.betas().map(f64::to_degrees),
        "beta_ok": config.beta_ok(design),
    })
}

/// `errmap --json` of the maps at a configuration: `J_θ` (3 × 15) and `J_r` (3 × 48) with
/// their row and source names, and the sources inert here.
pub fn error_maps(
    config: &crate::kinematics::Configuration,
    maps: &crate::error_model::ErrorMaps,
) -> Value {
    let zero = maps.zero_columns();
    let rows3 = |m: &dyn Fn(usize, usize) -> f64, ncols: usize| -> Vec<Vec<f64>> {
        (0..3)
            .map(|r| (0..ncols).map(|c| m(r, c)).collect())
            .collect()
    };
    let inert: Vec<&str> = (0..N_SOURCES)
        .filter(|&k| zero[k])
        .map(sources::source_name)
        .collect();
    json!({
        "pose": {"theta0_deg": wrapped_deg(config.pose.theta0), "rho_mm": config.pose.rho, "z_mm": config.pose.z},
        "orientation": {
            "rows": ["theta_r", "theta_t", "theta_z"],
            "sources": sources::ORIENTATION_SOURCES,
            "J": rows3(&|r, c| maps.orientation[(r, c)], sources::N_ORIENTATION),
        },
        "position": {
            "rows": ["dr_r", "dr_t", "dr_z"],
            "sources": sources::all_sources().collect::<Vec<_>>(),
            "J": rows3(&|r, c| maps.position[(r, c)], N_SOURCES),
        },
        "inert_here": inert,
    })
}

/// The keys whose `null` the contract documents (docs/cli.md): the GA's `convergence`
/// before its first feasible member, an identified parameter's `std` without a spare
/// residual row, `interference.closest` where no node is reachable.
pub const NULLABLE: [&str; 7] = [
    "convergence",
    "std",
    "closest",
    // A machine of `assemble --samples 0` has no Monte Carlo.
    "yield",
    "yield_mean",
    "mc_rms_alpha_worst_urad",
    "mc_rms_phi_worst_urad",
];

/// Refuses a JSON document with a non-finite number (serde_json writes it as null) where
/// the contract documents none ([`NULLABLE`]).
pub fn check_finite(v: &Value) -> Result<(), String> {
    match v {
        Value::Null => Err("internal error: a result is not a finite number".into()),
        Value::Array(a) => a.iter().try_for_each(check_finite),
        Value::Object(o) => o
            .iter()
            .filter(|(k, v)| !(NULLABLE.contains(&k.as_str()) && v.is_null()))
            .filter(|(k, _)| k.as_str() != "convergence")
            .try_for_each(|(_, v)| check_finite(v)),
        _ => Ok(()),
    }
}

/// One assembly of `assemble --json` (docs/cli.md "assemble"): its machines, the
/// unused struts and each type's objective; ids are the struts file's.
pub fn assembly(a: &crate::assembly::Assembly, struts: &[crate::assembly::Strut]) -> Value {
    let id = |i: usize| struts[i].id.clone();
    let machines: Vec<Value> = (a.machines.iter().enumerate())
        .map(|(m, machine)| {
            let pairs: Vec<Value> = (machine.pairs.iter())
                .map(|p| {
                    json!({
                        "chain": p.chain,
                        "struts": [id(p.struts[0]), id(p.struts[1])],
                        "dld_um": p.dld_um,
                        "dla_um": p.dla_um,
                    })
                })
                .collect();
            let mc = machine.monte_carlo.as_ref();
            json!({
                "machine": m + 1,
                "pairs": pairs,
                "rms_alpha_worst_urad": machine.rms_alpha_worst_urad,
                "rms_phi_worst_urad": machine.rms_phi_worst_urad,
                "yield": mc.map(|m| m.yield_worst),
                "yield_mean": mc.map(|m| m.yield_mean),
                "mc_rms_alpha_worst_urad": mc.map(|m| m.rms_alpha_worst_urad),
                "mc_rms_phi_worst_urad": mc.map(|m| m.rms_phi_worst_urad),
            })
        })
        .collect();
    json!({
        "machines": machines,
        "unused": a.unused.iter().map(|&i| id(i)).collect::<Vec<_>>(),
        "objective_value": {"chain12": a.objective_value[0], "chain3": a.objective_value[1]},
    })
}

/// `assemble --struts --json`: the optimal assembly, and the same figures for pairing in
/// file order under `file_order`.
pub fn assemble(r: &crate::assembly::AssemblyResult, struts: &[crate::assembly::Strut]) -> Value {
    let mut out = assembly(&r.matched, struts);
    out["objective"] = json!(r.objective.name());
    out["file_order"] = assembly(&r.file_order, struts);
    out["sigma"] = kind_values(&r.sigma);
    out
}

/// σ per kind as `{name: σ}`.
fn kind_values(sigma: &[f64; N_KINDS]) -> Value {
    Value::Object(
        (0..N_KINDS)
            .map(|k| (KINDS[k].to_string(), json!(sigma[k])))
            .collect(),
    )
}

/// `assemble --plan --json`.
pub fn plan(p: &crate::assembly::Plan) -> Value {
    let kind = |k: &crate::assembly::PlanKind| {
        json!({
            "sigma_star_um": k.sigma_star_um,
            "strut_sigma_random_um": k.strut_sigma_random_um,
            "strut_sigma_matched_um": k.strut_sigma_matched_um,
            "loosening": k.loosening,
            "dla_sigma_random_um": k.dla_sigma_random_um,
            "dla_sigma_matched_um": k.dla_sigma_matched_um,
        })
    };
    let s = &p.settings;
    json!({
        "batch": s.batch,
        "spares": s.spares,
        "u_um": s.u_um,
        "batches": s.batches,
        "seed": s.seed,
        "pairs_per_batch": s.pairs(),
        "dld12": kind(&p.dld12),
        "dld3": kind(&p.dld3),
        "position": {
            "rms_r_worst_um_random": p.rms_r_worst_um_random,
            "rms_r_worst_um_matched": p.rms_r_worst_um_matched,
        },
        "table": p.table.iter().map(|c| json!({
            "batch": c.batch,
            "spares": c.spares,
            "loosening12": c.loosening12,
            "loosening3": c.loosening3,
        })).collect::<Vec<_>>(),
    })
}
