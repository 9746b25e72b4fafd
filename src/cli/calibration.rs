//! `calibrate` (measurements, `--simulate`, `--plan`) and the compensated `ik` / `exact`
//! (`--calibration FILE`): docs/cli.md "calibrate".

use super::poses::config_report;
use super::table::Table;
use super::{Report, pose_config};
use anyhow::{Result, anyhow, bail};
use fullcircle::analysis::workspace::GridSize;
use fullcircle::calibration::{self, Calibration, N_PARAMS, Prior, Settings, io, plan};
use fullcircle::design::Design;
use fullcircle::json::{
    calibration as calibration_json, prior as prior_json, rejected as rejected_json,
    validation as validation_json,
};
use fullcircle::kinematics::{self, Configuration};
use serde_json::{Value, json};
use std::path::Path;

/// What `calibrate` was asked.
pub struct CalibrateArgs<'a> {
    pub measurements: Option<&'a Path>,
    pub register: bool,
    pub simulate: bool,
    pub seed: u64,
    pub poses: Option<u64>,
    pub noise: Option<f64>,
    pub plan: Option<u64>,
    pub grid: Option<&'a str>,
    pub out: Option<&'a Path>,
    pub save_measurements: Option<&'a Path>,
    /// How the measurements file is read (`--columns`, `--length-unit`, `--angle-unit`).
    pub layout: io::Layout,
    /// The outlier rule (`--robust`).
    pub robust: bool,
    /// `--outliers N` (with `--simulate`).
    pub outliers: Option<u64>,
    /// `--validate FILE` (with `--measurements`), `--validate-poses N` (with `--simulate`).
    pub validate: Option<&'a Path>,
    pub validate_poses: Option<u64>,
    /// `--prior`.
    pub prior: Prior,
}

/// Parses `--prior UM,URAD | auto | none`.
fn parse_prior(text: &str) -> Result<Prior> {
    Prior::parse(text).map_err(|e| anyhow!("--prior {e}"))
}

/// Grid of the before/after comparison and its azimuths (docs/cli.md "calibrate").
const BEFORE_AFTER_GRID: GridSize = GridSize { nr: 71, nz: 41 };
const BEFORE_AFTER_AZIMUTHS: usize = 8;
/// Default grid of the plan's candidates.
pub const PLAN_GRID: &str = "36x21";

/// Reads a measurements file by its header and `layout`, errors naming the file, the line
/// and the column.
pub fn read_measurements_as(path: &Path, layout: &io::Layout) -> Result<io::Parsed> {
    let text =
        io::read_file(path).map_err(|e| anyhow!("--measurements {}: {e}", path.display()))?;
    io::parse_measurements(&text, layout)
        .map_err(|e| anyhow!("--measurements {}: {e}", path.display()))
}

/// `--columns`, `--length-unit` and `--angle-unit` as a layout (each error names its flag).
pub fn layout(
    columns: Option<&str>,
    length_unit: Option<&str>,
    angle_unit: Option<&str>,
    u_unit: Option<&str>,
) -> Result<io::Layout> {
    Ok(io::Layout {
        columns: match columns {
            Some(c) => io::Layout::parse_columns(c).map_err(|e| anyhow!("--columns: {e}"))?,
            None => Default::default(),
        },
        length_unit: match length_unit {
            Some(u) => io::LengthUnit::parse(u)
                .ok_or_else(|| anyhow!("--length-unit {u}: give mm, m or in"))?,
            None => io::LengthUnit::Mm,
        },
        angle_unit: match angle_unit {
            Some(u) => io::AngleUnit::parse(u)
                .ok_or_else(|| anyhow!("--angle-unit {u}: give deg or rad"))?,
            None => io::AngleUnit::Deg,
        },
        u_unit: match u_unit {
            Some(u) => io::UncertaintyUnit::parse(u)
                .ok_or_else(|| anyhow!("--u-unit {u}: give um, mm, m or in"))?,
            None => io::UncertaintyUnit::Um,
        },
    })
}

/// Reads a calibrated machine (the TOML of `calibrate --out`).
pub fn read_calibration(path: &Path) -> Result<[f64; N_PARAMS]> {
    let text = fullcircle::files::read_text(path, fullcircle::files::INPUT_LIMIT)
        .map_err(|e| anyhow!("--calibration {}: {e}", path.display()))?;
    io::read_toml(&text).map_err(|e| anyhow!("--calibration {}: {e}", path.display()))
}

/// `calibrate` as parsed: the review's measurements stand in for `--measurements` when no
/// mode is given, with its `register = true`.
pub fn command(
    design: &Design,
    review: Option<&fullcircle::review::Review>,
    command: crate::Command,
) -> Result<Report> {
    let crate::Command::Calibrate {
        measurements,
        register,
        simulate,
        seed,
        poses,
        noise,
        plan,
        grid,
        out,
        save_measurements,
        columns,
        length_unit,
        angle_unit,
        u_unit,
        robust,
        outliers,
        validate,
        validate_poses,
        prior,
    } = command
    else {
        bail!("not a calibrate command");
    };
    // The review's measurements stand in for --measurements, with its choices as the
    // defaults of the flags.
    let review_cal = review
        .and_then(|r| r.calibration.as_ref())
        .filter(|_| measurements.is_none() && !simulate && plan.is_none());
    let register = register || review_cal.is_some_and(|c| c.settings.register);
    let measurements = measurements.or_else(|| review_cal.map(|c| c.measurements.clone()));
    let validate = validate.or_else(|| review_cal.and_then(|c| c.validate.clone()));
    let flags_layout = layout(
        columns.as_deref(),
        length_unit.as_deref(),
        angle_unit.as_deref(),
        u_unit.as_deref(),
    )?;
    let given_layout =
        columns.is_some() || length_unit.is_some() || angle_unit.is_some() || u_unit.is_some();
    let layout = match review_cal {
        Some(c) if !given_layout => c.layout.clone(),
        _ => flags_layout,
    };
    let robust = match robust.as_deref() {
        Some("on") => true,
        Some("off") => false,
        Some(other) => bail!("--robust {other}: give on or off"),
        None => review_cal.is_none_or(|c| c.settings.robust),
    };
    let prior = match prior.as_deref() {
        Some(p) => parse_prior(p)?,
        None => review_cal.map_or(Prior::None, |c| c.settings.prior),
    };
    calibrate(
        design,
        CalibrateArgs {
            measurements: measurements.as_deref(),
            register,
            simulate,
            seed,
            poses,
            noise,
            plan,
            grid: grid.as_deref(),
            out: out.as_deref(),
            save_measurements: save_measurements.as_deref(),
            layout,
            robust,
            outliers,
            validate: validate.as_deref(),
            validate_poses,
            prior,
        },
    )
}

/// `calibrate`.
pub fn calibrate(design: &Design, args: CalibrateArgs<'_>) -> Result<Report> {
    let modes = [
        args.measurements.is_some(),
        args.simulate,
        args.plan.is_some(),
    ];
    if modes.iter().filter(|m| **m).count() != 1 {
        bail!("calibrate takes exactly one of --measurements FILE, --simulate, --plan N");
    }
    if !args.simulate && (args.poses.is_some() || args.noise.is_some()) {
        bail!("--poses and --noise go with --simulate");
    }
    if args.plan.is_none() && args.grid.is_some() {
        bail!("--grid goes with --plan");
    }
    if args.validate.is_some() && args.measurements.is_none() {
        bail!("--validate goes with --measurements (with --simulate: --validate-poses N)");
    }
    if args.validate_poses.is_some() && !args.simulate {
        bail!("--validate-poses goes with --simulate");
    }
    if args.outliers.is_some() && !args.simulate {
        bail!("--outliers goes with --simulate");
    }
    if args.save_measurements.is_some() && !args.simulate {
        bail!("--save-measurements goes with --simulate");
    }
    if args.layout != io::Layout::default() && args.measurements.is_none() {
        bail!("--columns, --length-unit and --angle-unit go with --measurements");
    }
    if args.register && args.measurements.is_none() {
        bail!("--register goes with --measurements (the measuring frame of real data)");
    }
    if let Some(n) = args.plan {
        return plan_cmd(
            design,
            n,
            args.grid.unwrap_or(PLAN_GRID),
            args.seed,
            args.out,
        );
    }
    if args.simulate {
        return simulate(design, &args);
    }
    let path = args.measurements.expect("one mode");
    let read = read_measurements_as(path, &args.layout)?;
    let on_file =
        |e: calibration::CalibrationError| anyhow!("--measurements {}: {e}", path.display());
    let held = match args.validate {
        Some(v) => Some(read_measurements_as(v, &args.layout).map_err(|e| {
            anyhow!(
                "{}",
                e.to_string().replacen("--measurements", "--validate", 1)
            )
        })?),
        None => None,
    };
    let settings = Settings {
        register: args.register,
        robust: args.robust,
        prior: args.prior,
    };
    let study = calibration::study(
        design,
        &read.rows,
        settings,
        held.as_ref().map(|h| h.rows.as_slice()),
        &|_, _| !super::INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst),
    )
    .map_err(|e| match (e, args.validate) {
        (calibration::CalibrationError::Cancelled, _) => anyhow::Error::from(super::Interrupted),
        // A held-out row the model cannot reach names the held-out file.
        (e @ calibration::CalibrationError::HeldOut { .. }, Some(v)) => {
            anyhow!("--validate {}: {e}", v.display())
        }
        (e, _) => on_file(e),
    })?;
    let fit = &study.fit;
    let cal = &fit.cal;
    let validation = study.validation.clone();
    write_out(args.out, cal)?;
    let mut extra = json!({
        "prior": prior_json(&study),
        "ignored_columns": read.ignored_columns,
        "robust": args.robust,
        "measured_poses": read.rows.len(),
        "rejected": rejected_json(&fit.rejected, &read.ids),
    });
    if let Some(v) = &validation {
        extra["validation"] = validation_json(v);
    }
    let mut r = calibration_report(cal, extra);
    rejected_text(&mut r.text, &fit.rejected, &read.ids);
    if let Some(v) = &validation {
        validation_text(&mut r.text, v);
    }
    if !read.ignored_columns.is_empty() {
        r.text.push_str(&format!(
            "
ignored columns: {}
",
            read.ignored_columns.join(", ")
        ));
    }
    Ok(r)
}

/// The validation under the table.
fn validation_text(text: &mut String, v: &calibration::Validation) {
    text.push_str(&format!(
        "\nheld-out validation ({} poses):\n  nominal    rms {:.3} µm   max {:.3} µm\n           calibrated rms {:.3} µm   max {:.3} µm   improvement {:.1} %\n",
        v.poses,
        v.nominal.rms_um,
        v.nominal.max_um,
        v.calibrated.rms_um,
        v.calibrated.max_um,
        100.0 * v.improvement
    ));
}

/// The rejected poses under the table.
fn rejected_text(text: &mut String, rejected: &[calibration::Rejected], ids: &[String]) {
    if rejected.is_empty() {
        return;
    }
    text.push_str(&format!(
        "\nset aside as outliers ({} poses; the fit is of the rest):\n",
        rejected.len()
    ));
    for r in rejected {
        let id = ids.get(r.row - 1).filter(|s| !s.is_empty());
        text.push_str(&format!(
            "  row {}{}: residual {:.3} µm\n",
            r.row,
            id.map(|s| format!(" ({s})")).unwrap_or_default(),
            r.residual_um
        ));
    }
}

fn write_out(out: Option<&Path>, cal: &Calibration) -> Result<()> {
    // Nothing is written after Ctrl+C.
    super::check_interrupted()?;
    if let Some(out) = out {
        fullcircle::files::write_atomic(out, io::write_toml(cal).as_bytes())
            .map_err(|e| anyhow!("--out {}: {e}", out.display()))?;
    }
    Ok(())
}

fn simulate(design: &Design, args: &CalibrateArgs<'_>) -> Result<Report> {
    let n = args.poses.unwrap_or(60);
    if !(2..=io::MAX_ROWS as u64).contains(&n) {
        bail!("--poses {n}: between 2 and {}", io::MAX_ROWS);
    }
    let noise = args.noise.unwrap_or(0.0);
    if !(noise.is_finite() && (0.0..=1e4).contains(&noise)) {
        bail!("--noise {noise}: must be a number in [0, 10000] µm");
    }
    let truth = calibration::random_body(args.seed, 20.0);
    let poses = calibration::simulated_poses(design, n as usize);
    if poses.len() < 2 {
        bail!("--poses {n}: fewer than 2 poses of the task section are reachable");
    }
    let mut m = calibration::measure(design, &poses, &truth, noise, args.seed)
        .map_err(|e| anyhow!("--simulate: the exact model: {e}"))?;
    let outliers = args.outliers.unwrap_or(0);
    if outliers as usize > poses.len() {
        bail!("--outliers {outliers}: at most the {} poses", poses.len());
    }
    let outlier_rows = calibration::add_gross_errors(&mut m, outliers as usize, 1.0, args.seed);
    // Held-out poses: random candidates of the plan's grid, measured with the same noise.
    let held = match args.validate_poses {
        Some(0) | None => None,
        Some(k) if k as usize > io::MAX_ROWS => {
            bail!("--validate-poses {k}: at most {}", io::MAX_ROWS)
        }
        Some(k) => {
            let held =
                plan::random_poses(design, plan::CANDIDATE_GRID, k as usize, args.seed ^ 0x5eed);
            Some(
                calibration::measure(design, &held, &truth, noise, args.seed ^ 0x5eed)
                    .map_err(|e| anyhow!("--validate-poses: the exact model: {e}"))?,
            )
        }
    };
    let settings = Settings {
        register: false,
        robust: args.robust,
        prior: args.prior,
    };
    let study = calibration::study(design, &m, settings, held.as_deref(), &|_, _| {
        !super::INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst)
    })
    .map_err(|e| match e {
        calibration::CalibrationError::Cancelled => anyhow::Error::from(super::Interrupted),
        e => anyhow!("--simulate: {e}"),
    })?;
    let fit = &study.fit;
    // The true values against the poses the fit used.
    let used: Vec<calibration::Measurement> = fit.kept.iter().map(|&i| m[i]).collect();
    let cal = fit.cal.clone();
    let validation = study.validation.clone();
    let projected = calibration::identify::true_identified_exact(design, &cal, &used, &truth)
        .map_err(|e| anyhow!("--simulate: {e}"))?;
    let linear = calibration::true_identified(&cal, &truth);
    let ba = calibration::before_after(
        design,
        &truth,
        &cal.body,
        BEFORE_AFTER_GRID,
        BEFORE_AFTER_AZIMUTHS,
    );
    write_out(args.out, &cal)?;
    if let Some(p) = args.save_measurements {
        fullcircle::files::write_atomic(p, io::write_csv(&m).as_bytes())
            .map_err(|e| anyhow!("--save-measurements {}: {e}", p.display()))?;
    }
    let names = calibration::param_names();
    let extra = json!({
        "seed": args.seed,
        "noise_um": noise,
        "true": truth.to_vec(),
        "true_named": names.iter().zip(truth).map(|(n, v)| json!({"name": n, "value": v})).collect::<Vec<_>>(),
        "true_identified": cal.identified.iter().zip(&projected).map(|((k, _, _), v)| json!({"name": names[*k], "value": v})).collect::<Vec<_>>(),
        "true_identified_linear": cal.identified.iter().zip(&linear).map(|((k, _, _), v)| json!({"name": names[*k], "value": v})).collect::<Vec<_>>(),
        "before": {"rms_um": ba.before.rms_um, "max_um": ba.before.max_um},
        "after": {"rms_um": ba.after.rms_um, "max_um": ba.after.max_um},
        "before_after_poses": ba.poses,
        "before_after_failed_nodes": ba.failed_nodes,
        "robust": args.robust,
        "prior": prior_json(&study),
        "outlier_rows": outlier_rows.iter().map(|i| i + 1).collect::<Vec<_>>(),
        "rejected": rejected_json(&fit.rejected, &[]),
    });
    let mut extra = extra;
    if let Some(v) = &validation {
        extra["validation"] = validation_json(v);
    }
    let mut r = calibration_report(&cal, extra);
    rejected_text(&mut r.text, &fit.rejected, &[]);
    if let Some(v) = &validation {
        validation_text(&mut r.text, v);
    }
    r.text.push_str(&format!(
        "\nsimulated machine (seed {}, noise {noise} µm), over 71x41 × 8 azimuths ({} poses):\n  \
         nominal IK     rms {:.3} µm   max {:.3} µm\n  compensated IK rms {:.3} µm   max {:.3} µm\n",
        args.seed, ba.poses, ba.before.rms_um, ba.before.max_um, ba.after.rms_um, ba.after.max_um
    ));
    Ok(r)
}

/// The calibrate JSON of docs/cli.md "calibrate" and its table; `extra`'s keys are added.
pub fn calibration_report(cal: &Calibration, extra: Value) -> Report {
    let names = calibration::param_names();
    let mut json = calibration_json(cal);
    if let (Some(o), Value::Object(e)) = (json.as_object_mut(), extra) {
        o.extend(e);
    }
    let mut text = format!(
        "{} poses, {} parameters: rank {} (condition {:.3e}), {} Levenberg–Marquardt iterations\n\
         o1 {:.4e}   o2 {:.4e}   o3 {:.4e}   o4 {:.4e}\n\
         residual rms {:.4} µm   max {:.4} µm (before: rms {:.4} µm)\n\n",
        cal.poses,
        N_PARAMS,
        cal.rank,
        cal.condition,
        cal.iterations,
        cal.o[0],
        cal.o[1],
        cal.o[2],
        cal.o[3],
        cal.residual_rms,
        cal.residual_max,
        calibration::ErrorSummary::of(&cal.residuals_before).rms_um,
    );
    let mut t = Table::new(&["identified", "value", "std"]);
    for (k, v, s) in &cal.identified {
        t.row(vec![
            names[*k].clone(),
            format!("{v:.4}"),
            format!("{s:.3e}"),
        ]);
    }
    text.push_str(&t.render());
    text.push_str("\nunidentifiable (confounded with):\n");
    for (k, combo) in &cal.unidentifiable {
        text.push_str(&format!(
            "  {:16} {}\n",
            names[*k],
            calibration::combination(combo)
        ));
    }
    if let Some(c) = cal.chi2_per_dof {
        text.push_str(&format!(
            "\nweighted by the stated uncertainties: χ²/dof {c:.3}\n"
        ));
    }
    if let Some(r) = &cal.register {
        let (t, w) = io::register_parts(r);
        text.push_str(&format!(
            "\nmeasuring frame: translation [{:.6}, {:.6}, {:.6}] mm, rotation [{:.6}, {:.6}, {:.6}]°\n",
            t[0], t[1], t[2], w[0], w[1], w[2]
        ));
    }
    Report { json, text }
}

fn plan_cmd(design: &Design, n: u64, grid: &str, seed: u64, out: Option<&Path>) -> Result<Report> {
    let size = GridSize::parse(grid).map_err(|e| anyhow!("--grid {e}"))?;
    if !(2..=io::MAX_ROWS as u64).contains(&n) {
        bail!("--plan {n}: between 2 and {} poses", io::MAX_ROWS);
    }
    if n > plan::MAX_POSES as u64 {
        bail!("--plan {n}: between 2 and {} poses", plan::MAX_POSES);
    }
    let p = plan::plan_observed(design, size, n as usize, seed, &|| {
        !super::INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst)
    })
    .map_err(|e| match e {
        plan::PlanError::Cancelled => anyhow::Error::from(super::Interrupted),
        plan::PlanError::Poses(_) => anyhow!("--plan {e}"),
        plan::PlanError::Candidates { .. } => anyhow!("--grid {e}"),
        e => anyhow!("--plan: {e}"),
    })?;
    super::check_interrupted()?;
    if let Some(out) = out {
        fullcircle::files::write_atomic(out, io::write_template(&p.poses).as_bytes())
            .map_err(|e| anyhow!("--out {}: {e}", out.display()))?;
    }
    let json = json!({
        "poses": p.poses.len(),
        "o1": p.o1,
        "o1_random": p.o1_random,
        "candidates": p.candidates,
        "grid": grid,
        "azimuths": plan::AZIMUTHS,
        "angles_deg": p.poses.iter().map(|c| c.motors().0.map(f64::to_degrees)).collect::<Vec<_>>(),
    });
    let text = format!(
        "{} poses chosen from {} candidates ({grid} × {} azimuths), greedy D-optimal:\n  \
         o1 {:.4e}   ({} random poses: {:.4e}, ×{:.3})\n{}",
        p.poses.len(),
        p.candidates,
        plan::AZIMUTHS,
        p.o1,
        p.poses.len(),
        p.o1_random,
        p.o1 / p.o1_random,
        match out {
            Some(o) => format!("template written to {}\n", o.display()),
            None => String::new(),
        }
    );
    Ok(Report { json, text })
}

/// `ik --pose … --calibration FILE`: the compensated motor angles.
pub fn ik(design: &Design, pose: &str, file: &Path) -> Result<Report> {
    let body = read_calibration(file)?;
    let nominal = pose_config(design, pose)?;
    let p = nominal.frame.to_world(&nominal.local.p);
    let (phi, miss) = calibration::compensate::compensated_ik_miss(design, &body, [p.x, p.y, p.z])
        .map_err(|e| anyhow!("--pose {pose}: compensation: {e}"))?;
    let config = kinematics::forward(design, phi).map_err(|e| anyhow!("--pose {pose}: {e}"))?;
    let mut r = config_report(design, &config);
    let nominal_deg = nominal.motors().0.map(f64::to_degrees);
    let comp_deg = phi.0.map(f64::to_degrees);
    let delta: Vec<f64> = (0..3)
        .map(|k| (comp_deg[k] - nominal_deg[k]) * 3600.0)
        .collect();
    // The calibrated machine's P at the compensated and at the nominal angles.
    let at = |c: &Configuration| calibration::exact_p(design, c, &body).map(|v| [v.x, v.y, v.z]);
    let p_comp = at(&config).map_err(|e| anyhow!("--calibration: the exact model: {e}"))?;
    let p_nom = at(&nominal).map_err(|e| anyhow!("--calibration: the exact model: {e}"))?;
    // The pose keys describe the target; the motor angles are the compensated ones.
    r.json["x_mm"] = json!(p.x);
    r.json["y_mm"] = json!(p.y);
    r.json["z_mm"] = json!(p.z);
    r.json["calibration"] = json!(file.display().to_string());
    r.json["phi_deg"] = json!(comp_deg);
    r.json["nominal_phi_deg"] = json!(nominal_deg);
    r.json["correction_arcsec"] = json!(delta);
    r.json["calibrated_p_mm"] = json!(p_comp);
    r.json["miss_um"] = json!(miss);
    r.json["nominal_command_p_mm"] = json!(p_nom);
    r.text = format!(
        "target P = [{:.4}, {:.4}, {:.4}] mm, compensated through {}: the motor angles below \
         put the calibrated machine's P there (the pose line is the nominal kinematics' at \
         these angles)\n{}\ncorrection Δφ = [{:.3}, {:.3}, {:.3}] arcsec; the nominal angles \
         would put P at [{:.4}, {:.4}, {:.4}] mm\n",
        p.x,
        p.y,
        p.z,
        file.display(),
        r.text,
        delta[0],
        delta[1],
        delta[2],
        p_nom[0],
        p_nom[1],
        p_nom[2]
    );
    Ok(r)
}

/// `exact --pose … --calibration FILE`: the calibrated machine's errors at the pose (the
/// body-fixed primitives turned into the pose's local frame).
pub fn local_errors(
    config: &Configuration,
    file: &Path,
) -> Result<fullcircle::error_model::PrimitiveErrors> {
    Ok(calibration::local_primitives(
        &read_calibration(file)?,
        config,
    ))
}
