//! Subcommand implementations: each computes a [`Report`] (JSON and a human table) before
//! anything is printed, so a failure prints nothing on stdout.

pub mod analysis;
mod assemble;
pub mod calibration;
mod clearance;
mod csv;
mod errmap;
pub mod headless;
mod mechanism;
pub mod pkg;
mod poses;
mod sets;
mod table;

use crate::{Cli, Command};
use anyhow::{Context, Result, anyhow, bail};
use fullcircle::analysis::allocation;
use fullcircle::analysis::workspace::{GridSize, Reachability, TaskGrid};
use fullcircle::design::Design;
use fullcircle::error_model::{ErrorMaps, PrimitiveErrors, exact};
use fullcircle::kinematics::{self, Configuration, MotorAngles, Pose};
use fullcircle::render::camera::ViewPreset;
use fullcircle::review::{DesignSource, Overrides, Resolved, Review, View};
use fullcircle::scene::FieldKind;
use serde_json::{Value, json};
use sets::{correlation_for, default_set_with, tolerance_set};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use table::Table;

/// Set by the first Ctrl+C (SIGINT): long runs (the GA, Monte Carlo) stop at their next
/// check, and nothing is printed or written after it; a second Ctrl+C exits at once.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The exit status of a run stopped by Ctrl+C (128 + SIGINT, as shells report it).
pub const INTERRUPTED_STATUS: u8 = 130;

/// Installs the Ctrl+C handler (once, for the subcommands and the headless mode).
pub fn handle_interrupts() {
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            std::process::exit(INTERRUPTED_STATUS.into());
        }
    });
}

/// Why a run ended early on the user's request (not an error in the input).
#[derive(Debug, thiserror::Error)]
#[error("interrupted")]
pub struct Interrupted;

/// Fails with [`Interrupted`] once Ctrl+C was pressed.
pub fn check_interrupted() -> Result<()> {
    if INTERRUPTED.load(Ordering::SeqCst) {
        return Err(Interrupted.into());
    }
    Ok(())
}

/// What a subcommand prints: JSON with `--json`, text without.
pub struct Report {
    pub json: Value,
    pub text: String,
}

/// Runs the parsed command line.
pub fn run(mut cli: Cli) -> Result<()> {
    if let Some(file) = cli.file.take() {
        open_file(&mut cli, file)?;
    }
    // What the package ships: no design, no review.
    match &cli.command {
        Some(Command::Completions { shell }) => return emit(&pkg::completions(*shell)),
        Some(Command::Man { out }) => return emit(&pkg::man(out.as_deref())?),
        _ => {}
    }
    let review = match cli.review.as_deref() {
        Some(p) => Some(Review::read(p).map_err(|e| anyhow!("--review: {e}"))?),
        None => None,
    };
    // An explicit --design wins over the review's.
    let design = match (cli.design.as_deref(), &review) {
        (Some(p), _) => load_design(Some(p))?,
        (None, Some(r)) => r.design.design(),
        (None, None) => Design::embedded(),
    };
    if cli.section.is_some() && cli.snapshot.is_none() {
        bail!(
            "--section cuts the --snapshot: give --snapshot FILE.png (the app's View ▸ Section, a review's section)"
        );
    }
    if cli.notes.is_some() && cli.snapshot.is_none() && cli.gltf.is_none() {
        bail!("--notes pins the review's notes in the --snapshot or the --gltf: give one of them");
    }
    if let Some(out) = cli.animate.as_deref() {
        handle_interrupts();
        if cli.command.is_some() || cli.snapshot.is_some() || cli.gltf.is_some() {
            bail!("--animate renders an animation and takes no subcommand, --snapshot or --gltf");
        }
        let view = review_for_flags(&cli, review.unwrap_or_default(), design)?;
        return headless::animate(
            &view,
            out,
            cli.size.as_deref().unwrap_or("640x400"),
            cli.frames.unwrap_or(60) as usize,
            cli.verbose,
        );
    }
    if cli.frames.is_some() {
        bail!("--frames goes with --animate (the report takes its own: report --frames N)");
    }
    if cli.headless || cli.snapshot.is_some() || cli.gltf.is_some() {
        handle_interrupts();
        if cli.command.is_some() {
            bail!("--headless renders a snapshot and takes no subcommand");
        }
        if cli.snapshot.is_none() && cli.gltf.is_none() {
            bail!("--headless needs --snapshot FILE.png, --gltf FILE.glb or --animate FILE.gif");
        }
        let view = review_for_flags(&cli, review.unwrap_or_default(), design)?;
        let ellipsoid = if cli.ellipsoid {
            if !(cli.magnification.is_finite() && cli.magnification > 0.0) {
                bail!(
                    "--magnification {}: must be a positive number",
                    cli.magnification
                );
            }
            if !(cli.position_sigma.is_finite() && cli.position_sigma >= 0.0) {
                bail!(
                    "--position-sigma {}: must be a number ≥ 0",
                    cli.position_sigma
                );
            }
            Some((cli.position_sigma, cli.magnification))
        } else {
            None
        };
        let notes = match cli.notes.as_deref() {
            None | Some("on") => true,
            Some("off") => false,
            Some(other) => bail!("--notes '{other}': expected on or off"),
        };
        // Every input is checked before either file is written: the .glb's folder here,
        // the snapshot's size and GPU by the snapshot, which comes first.
        if let Some(out) = cli.gltf.as_deref() {
            headless::check_folder("--gltf", out)?;
        }
        if let Some(out) = cli.snapshot.as_deref() {
            headless::snapshot(
                &view,
                headless::SnapshotArgs {
                    out,
                    size: cli.size.as_deref().unwrap_or("1280x800"),
                    verbose: cli.verbose,
                    ellipsoid,
                    primitives: cli.primitives,
                    notes,
                },
            )?;
        }
        if let Some(out) = cli.gltf.as_deref() {
            headless::gltf(&view, out, ellipsoid, cli.primitives, notes, cli.json)?;
        }
        return Ok(());
    }
    let Some(command) = cli.command else {
        let review = match (review, cli.review.as_deref()) {
            (Some(mut r), Some(p)) => {
                // An explicit --design wins over the review's.
                if let Some(d) = cli.design.as_deref() {
                    r.design = DesignSource::File {
                        path: std::path::absolute(d)
                            .unwrap_or_else(|_| d.to_path_buf())
                            .display()
                            .to_string(),
                        design: design.clone(),
                    };
                }
                Some((r, p.to_path_buf()))
            }
            _ => None,
        };
        // The UI benchmark: a duration in (0, 3600] s.
        let benchmark = match (cli.benchmark_ui, cli.seconds) {
            (false, _) => None,
            (true, None) => Some(10.0),
            (true, Some(s)) if s.is_finite() && s > 0.0 && s <= 3600.0 => Some(s),
            (true, Some(s)) => bail!("--seconds {s}: give a duration in (0, 3600] seconds"),
        };
        // The last session's review is reopened unless a review or a design is given (or
        // this is a benchmark, which starts from what it is given).
        let restore = cli.design.is_none() && benchmark.is_none();
        // A --compare file that cannot be design B is refused before the window opens.
        if let Some(p) = cli.compare.as_deref() {
            compare_design(p)?;
        }
        return fullcircle::app::run(
            design,
            review,
            restore,
            cli.verbose,
            cli.compare.clone(),
            benchmark,
        );
    };
    handle_interrupts();
    let report = match command {
        // Printed before the design was read.
        Command::Completions { .. } | Command::Man { .. } => return Ok(()),
        Command::Ik {
            pose,
            calibration,
            mechanism,
        } => match (calibration.as_deref(), mechanism.as_deref()) {
            (Some(file), _) => calibration::ik(&design, &pose, file)?,
            (None, Some(file)) => mechanism::ik(&mechanism::load(file)?, &pose)?,
            (None, None) => poses::ik(&design, &pose)?,
        },
        Command::Fk { angles, mechanism } => match mechanism.as_deref() {
            Some(file) => mechanism::fk(&mechanism::load(file)?, &angles)?,
            None => poses::fk(&design, &angles)?,
        },
        Command::Mechanism {
            command: crate::MechanismCommand::Export { out },
        } => mechanism::export(&design, out.as_deref())?,
        Command::Clearance {
            parts,
            angles,
            pose,
        } => {
            // The configuration: the flags', else the review's, else the start pose.
            let given = [&angles, &pose, &cli.angles, &cli.pose]
                .iter()
                .filter(|f| f.is_some())
                .count();
            if given > 1 {
                bail!("clearance: give the configuration once, --angles or --pose");
            }
            let angles = angles.as_deref().or(cli.angles.as_deref());
            let pose = pose.as_deref().or(cli.pose.as_deref());
            let config = match (angles, pose) {
                (Some(a), _) => angles_config(&design, a)?,
                (None, Some(p)) => pose_config(&design, p)?,
                (None, None) => match &review {
                    Some(r) => {
                        let o = Overrides {
                            design: Some(DesignSource::Inline(design.clone())),
                            ..Default::default()
                        };
                        r.resolve(&o).map_err(|e| anyhow!("--review: {e}"))?.config
                    }
                    None => kinematics::inverse(&design, Pose::default_for(&design))
                        .map_err(|e| anyhow!("the start pose: {e}"))?,
                },
            };
            clearance::clearance(&design, &config, parts.as_deref())?
        }
        Command::Errmap {
            pose,
            tolerances,
            position_sigma,
            mechanism,
        } => {
            let set = match tolerances.as_deref() {
                Some(p) => tolerance_set(Some(p), None, cli.cp)?.0,
                None => None,
            };
            let corr = correlation_for(
                cli.correlation.as_deref(),
                tolerances.as_deref(),
                review.as_ref(),
            )?;
            match mechanism.as_deref() {
                Some(file) => mechanism::errmap(
                    &mechanism::load(file)?,
                    &pose,
                    set.as_ref(),
                    position_sigma,
                    &corr,
                )?,
                None => errmap::errmap(&design, &pose, set.as_ref(), position_sigma, &corr)?,
            }
        }
        Command::Contributions {
            tolerances,
            grid,
            csv,
        } => {
            let corr = correlation_for(
                cli.correlation.as_deref(),
                tolerances.as_deref(),
                review.as_ref(),
            )?;
            let (set, source) = tolerance_set(tolerances.as_deref(), review.as_ref(), cli.cp)?;
            let set = match set {
                Some(s) => s,
                None => default_set_with(&design, cli.cp, &corr)?,
            };
            let mut r = analysis::contributions(&design, &grid, &set, &source, &corr)?;
            if csv {
                r.text = csv::contributions_csv(&r.json);
                if !cli.json {
                    return emit(&r.text);
                }
            }
            r
        }
        Command::Exact {
            pose,
            errors,
            calibration,
        } => exact_cmd(&design, &pose, errors.as_deref(), calibration.as_deref())?,
        command @ Command::Calibrate { .. } => {
            calibration::command(&design, review.as_ref(), command)?
        }
        Command::Assemble {
            struts,
            plan,
            machines,
            objective,
            tolerances,
            samples,
            seed,
            grid,
            out,
            batch,
            spares,
            u_um,
            batches,
        } => {
            // The assembly treats the sources as independent (docs/model.md §16): a
            // correlation is refused. The set judged by is the review's set as it resolves
            // (the certified optimum under the review's correlation, as the report and the
            // app take it).
            if cli.correlation.is_some() {
                bail!(
                    "--correlation: assemble treats the error sources as independent (docs/model.md §16)"
                );
            }
            let (set, source) = tolerance_set(tolerances.as_deref(), review.as_ref(), cli.cp)?;
            let set = match set {
                Some(s) => s,
                None => default_set_with(
                    &design,
                    cli.cp,
                    &review
                        .as_ref()
                        .map(|r| r.correlation.clone())
                        .unwrap_or_default(),
                )?,
            };
            let parts = match tolerances.as_deref() {
                Some(p) => {
                    allocation::read_tolerance_parts(p).map_err(|e| anyhow!("--tolerances: {e}"))?
                }
                None => review.as_ref().map(|r| r.parts.clone()).unwrap_or_default(),
            };
            assemble::assemble(
                &design,
                review.as_ref().and_then(|r| r.assembly.as_ref()),
                assemble::AssembleArgs {
                    struts,
                    plan,
                    machines,
                    objective,
                    samples,
                    seed,
                    grid,
                    out,
                    batch,
                    spares,
                    u_um,
                    batches,
                    set,
                    source,
                    parts,
                    quiet: cli.json,
                },
            )?
        }
        Command::CheckDesign { file, grid } => check_design(&file, &grid)?,
        Command::OptimizeDesign {
            vary,
            range,
            grid,
            clearance,
            seed,
            evaluations,
            out,
        } => analysis::optimize_design(
            &design,
            analysis::OptimizeArgs {
                correlation: correlation_for(cli.correlation.as_deref(), None, review.as_ref())?,
                vary: vary.as_deref(),
                range,
                grid: &grid,
                clearance,
                seed,
                evaluations: evaluations as usize,
                out: out.as_deref(),
                quiet: cli.json,
            },
        )?,
        Command::Report {
            out,
            xlsx,
            grid,
            samples,
            seed,
            frames,
        } => headless::report(
            review,
            headless::ReportArgs {
                out: out.as_deref(),
                xlsx: xlsx.as_deref(),
                grid: &grid,
                samples: samples as usize,
                seed,
                frames: frames as usize,
                design: cli.design.as_deref(),
                review: cli.review.as_deref(),
                cp: cli.cp,
                quiet: cli.json,
                correlation: match cli.correlation.as_deref() {
                    Some(f) => Some(correlation_for(Some(f), None, None)?),
                    None => None,
                },
                correlation_file: cli.correlation.as_deref(),
            },
        )?,
        Command::Sensitivity { grid, csv } => {
            let r = analysis::sensitivity(&design, &grid, csv)?;
            if csv && !cli.json {
                return emit(&r.text);
            }
            r
        }
        Command::Allocate {
            method,
            seed,
            grid,
            tolerances,
            population,
            generations,
            csv,
        } => {
            let mut r = analysis::allocate(
                &design,
                analysis::AllocateArgs {
                    correlation: correlation_for(
                        cli.correlation.as_deref(),
                        tolerances.as_deref(),
                        review.as_ref(),
                    )?,
                    // --cp, else the review's (the report prints the allocation at it too).
                    cp: match cli.cp {
                        Some(c) => Some(allocation::check_cp(c).map_err(|m| anyhow!("--cp: {m}"))?),
                        None => review.as_ref().and_then(|r| r.cp),
                    },
                    method,
                    seed,
                    grid: &grid,
                    tolerances: tolerances.as_deref(),
                    population: population as usize,
                    generations: generations as usize,
                    quiet: cli.json || csv,
                },
            )?;
            if csv {
                r.text = csv::allocate_csv(&r.json);
                if !cli.json {
                    return emit(&r.text);
                }
            }
            r
        }
        Command::Montecarlo {
            samples,
            seed,
            grid,
            tolerances,
            distribution,
            csv,
        } => {
            let corr = correlation_for(
                cli.correlation.as_deref(),
                tolerances.as_deref(),
                review.as_ref(),
            )?;
            let (set, source) = tolerance_set(tolerances.as_deref(), review.as_ref(), cli.cp)?;
            let set = match set {
                Some(s) => s,
                None => default_set_with(&design, cli.cp, &corr)?,
            };
            let parts = match tolerances.as_deref() {
                Some(p) => {
                    allocation::read_tolerance_parts(p).map_err(|e| anyhow!("--tolerances: {e}"))?
                }
                None => review.as_ref().map(|r| r.parts.clone()).unwrap_or_default(),
            };
            let mut r = analysis::montecarlo(
                &design,
                analysis::MonteCarloArgs {
                    correlation: corr,
                    parts,
                    samples: samples as usize,
                    seed,
                    grid: &grid,
                    set,
                    source,
                    distribution: &distribution,
                    quiet: cli.json || csv,
                },
            )?;
            if csv {
                r.text = csv::montecarlo_csv(&r.json);
                if !cli.json {
                    return emit(&r.text);
                }
            }
            r
        }
    };
    check_interrupted()?;
    if cli.json {
        check_finite(&report.json)?;
        emit(&(serde_json::to_string_pretty(&report.json)? + "\n"))
    } else {
        emit(&report.text)
    }
}

/// Writes a finished report to stdout. A reader that went away (`| head`, a closed pipe)
/// is not an error: the output is simply not wanted any more, so this returns quietly.
pub fn emit(text: &str) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(anyhow!("writing to stdout: {e}")),
    }
}

/// The review a snapshot renders: the review file's (or the defaults), with every flag
/// given explicitly in its place — `--design`, `--angles`/`--pose`, `--map`, `--view`,
/// `--tolerances` — then resolved once into what the scene needs.
fn review_for_flags(cli: &Cli, review: Review, design: Design) -> Result<Resolved> {
    let mut o = Overrides::default();
    if let Some(p) = cli.design.as_deref() {
        o.design = Some(DesignSource::File {
            path: p.display().to_string(),
            design: design.clone(),
        });
    }
    if let Some(m) = &cli.map {
        o.map = Some(FieldKind::parse(m).map_err(|e| anyhow!("--map {e}"))?);
    }
    if let Some(s) = &cli.section {
        let section =
            fullcircle::review::Section::parse(s).map_err(|e| anyhow!("--section {e}"))?;
        section
            .check(design.task.rho_max)
            .map_err(|e| anyhow!("--section '{s}': {e}"))?;
        o.section = Some(section);
    }
    if let Some(v) = &cli.view {
        let preset = ViewPreset::parse(v)
            .ok_or_else(|| anyhow!("--view '{v}': expected iso, top, front or side"))?;
        o.view = Some(View::Preset(preset));
    }
    if let Some(p) = cli.compare.as_deref() {
        o.compare = Some(fullcircle::review::Compare::of(DesignSource::File {
            path: p.display().to_string(),
            design: compare_design(p)?,
        }));
    }
    if let Some(p) = cli.tolerances.as_deref() {
        o.sigma = Some(
            allocation::read_tolerance_set(p, cli.cp)
                .map_err(|e| anyhow!("--tolerances: {e}"))?
                .sigma,
        );
    }
    if cli.correlation.is_some() || cli.tolerances.is_some() {
        o.correlation = Some(correlation_for(
            cli.correlation.as_deref(),
            cli.tolerances.as_deref(),
            Some(&review),
        )?);
    }
    // Explicit motor angles or pose replace the review's current configuration.
    o.config = match (cli.angles.as_deref(), cli.pose.as_deref()) {
        (Some(a), _) => Some(angles_config(&design, a)?),
        (None, Some(p)) => Some(pose_config(&design, p)?),
        (None, None) => None,
    };
    review.resolve(&o).map_err(|e| anyhow!("{e}"))
}

/// `fullcircle FILE` (the desktop entry's `%f`): FILE is the review or the design the app
/// opens on, as `--review FILE` or `--design FILE` would be, by what the file holds.
fn open_file(cli: &mut Cli, file: PathBuf) -> Result<()> {
    if cli.command.is_some() {
        bail!(
            "'{}': a file opens the app and takes no subcommand (give subcommands --review or --design)",
            file.display()
        );
    }
    if !file.exists() {
        bail!(
            "'{}': no such file, and not a subcommand (fullcircle --help lists them)",
            file.display()
        );
    }
    let (slot, flag) = match file_kind(&file, "")? {
        fullcircle::review::FileKind::Review => (&mut cli.review, "--review"),
        fullcircle::review::FileKind::Design => (&mut cli.design, "--design"),
        fullcircle::review::FileKind::Tolerances => bail!(
            "'{}': a tolerance set, not a review or a design (open it with --tolerances)",
            file.display()
        ),
    };
    if slot.is_some() {
        bail!(
            "'{}' is a {} file, and {flag} is given too: give it once",
            file.display(),
            if flag == "--review" {
                "review"
            } else {
                "design"
            }
        );
    }
    *slot = Some(file);
    Ok(())
}

/// What a review, design or tolerance file holds (read within the input limit); errors
/// begin with `flag` (`"--compare "`, or nothing) and the file's name.
fn file_kind(path: &Path, flag: &str) -> Result<fullcircle::review::FileKind> {
    let text = fullcircle::files::read_text(path, fullcircle::files::INPUT_LIMIT)
        .map_err(|e| anyhow!("{flag}'{}': {e}", path.display()))?;
    fullcircle::review::classify(&text).map_err(|e| anyhow!("{flag}'{}': {e}", path.display()))
}

/// Design B of `--compare`: a design file, or a review file's design; it must reach its
/// task section.
fn compare_design(path: &Path) -> Result<Design> {
    let design = match file_kind(path, "--compare ")? {
        fullcircle::review::FileKind::Review => Review::read(path)
            .map_err(|e| anyhow!("--compare: {e}"))?
            .design
            .design(),
        fullcircle::review::FileKind::Design => {
            Design::from_file(path).map_err(|e| anyhow!("--compare: {e}"))?
        }
        fullcircle::review::FileKind::Tolerances => bail!(
            "--compare '{}': a tolerance set, not a design",
            path.display()
        ),
    };
    if !fullcircle::review::reaches_task_section(&design) {
        bail!(
            "--compare '{}': no node of design B's task section is reachable",
            path.display()
        );
    }
    Ok(design)
}

/// The design of `--design`, or the embedded default.
pub fn load_design(path: Option<&Path>) -> Result<Design> {
    match path {
        Some(p) => Ok(Design::from_file(p).map_err(|e| anyhow!("--design: {e}"))?),
        None => Ok(Design::embedded()),
    }
}

/// Refuses to print a JSON document with a non-finite number (serde_json writes null).
fn check_finite(v: &Value) -> Result<()> {
    fullcircle::json::check_finite(v).map_err(|e| anyhow!("{e}"))
}

/// Parses `a,b,c` into three finite numbers; `flag` names the option in errors.
pub fn parse_triple(flag: &str, text: &str) -> Result<[f64; 3]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        bail!(
            "{flag} '{text}': expected 3 comma-separated numbers, got {}",
            parts.len()
        );
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(&parts) {
        let v: f64 = p
            .parse()
            .map_err(|_| anyhow!("{flag} '{text}': '{p}' is not a number"))?;
        if !v.is_finite() {
            bail!("{flag} '{text}': '{p}' is not a finite number");
        }
        *o = v;
    }
    Ok(out)
}

/// Parses `--pose x,y,z` and solves its inverse kinematics.
pub fn pose_config(design: &Design, text: &str) -> Result<Configuration> {
    let [x, y, z] = parse_triple("--pose", text)?;
    let pose = Pose::from_xyz(x, y, z).map_err(|e| anyhow!("--pose {text}: {e}"))?;
    kinematics::inverse(design, pose).map_err(|e| anyhow!("--pose {text}: {e}"))
}

/// Parses `--angles φ1,φ2,φ3` (degrees) and solves the forward kinematics.
pub fn angles_config(design: &Design, text: &str) -> Result<Configuration> {
    let deg = parse_triple("--angles", text)?;
    if deg.iter().any(|d| d.abs() > 1e9) {
        bail!("--angles '{text}': angles beyond ±1e9 degrees are not meaningful");
    }
    let motors = MotorAngles(deg.map(f64::to_radians));
    kinematics::forward(design, motors).map_err(|e| anyhow!("--angles {text}: {e}"))
}

fn maps_at(design: &Design, config: &Configuration, what: &str) -> Result<ErrorMaps> {
    ErrorMaps::new(design, config).map_err(|e| anyhow!("{what}: {e}"))
}

fn read_errors(path: &Path) -> Result<PrimitiveErrors> {
    let text = fullcircle::files::read_text(path, fullcircle::files::INPUT_LIMIT)
        .with_context(|| format!("--errors '{}'", path.display()))?;
    let is_json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        || text.trim_start().starts_with('{');
    PrimitiveErrors::parse(&text, is_json)
        .map_err(|e| anyhow!("--errors '{}': {e}", path.display()))
}

fn exact_cmd(
    design: &Design,
    pose: &str,
    errors: Option<&Path>,
    calibrated: Option<&Path>,
) -> Result<Report> {
    let config = pose_config(design, pose)?;
    let errors = match (errors, calibrated) {
        (Some(e), _) => read_errors(e)?,
        (None, Some(c)) => calibration::local_errors(&config, c)?,
        (None, None) => bail!("exact needs --errors FILE or --calibration FILE"),
    };
    let sol = exact::solve(design, &config, &errors).map_err(|e| anyhow!("exact: {e}"))?;
    let maps = maps_at(design, &config, &format!("--pose {pose}"))?;
    let (dr1, th1) = maps.apply(&errors.sources());
    let v = |x: &fullcircle::kinematics::Vec3| [x.x, x.y, x.z];
    let json = json!({
        "dr_um": v(&sol.dr_um),
        "theta_urad": v(&sol.theta_urad),
        "first_order": {"dr_um": v(&dr1), "theta_urad": v(&th1)},
        "iterations": sol.iterations,
    });
    let mut t = Table::new(&["component", "exact", "first order", "difference"]);
    let names = [
        "Δr_r (µm)",
        "Δr_t (µm)",
        "Δr_z (µm)",
        "θ_r (µrad)",
        "θ_t (µrad)",
        "θ_z (µrad)",
    ];
    let ex = [sol.dr_um, sol.theta_urad];
    let fo = [dr1, th1];
    for (n, name) in names.iter().enumerate() {
        let (a, b) = (ex[n / 3][n % 3], fo[n / 3][n % 3]);
        t.row(vec![
            name.to_string(),
            format!("{a:.6}"),
            format!("{b:.6}"),
            format!("{:.3e}", a - b),
        ]);
    }
    let text = format!(
        "exact perturbed pose error (local frame), Newton converged in {} iterations\n\n{}",
        sol.iterations,
        t.render()
    );
    Ok(Report { json, text })
}

fn check_design(file: &Path, grid: &str) -> Result<Report> {
    let design = Design::from_file(file).map_err(|e| anyhow!("{e}"))?;
    let size = GridSize::parse(grid).map_err(|e| anyhow!("--grid {e}"))?;
    let r = Reachability::of(&design, &TaskGrid::new(&design, size));
    if r.reachable == 0 {
        bail!(
            "design '{}': no node of the task section (rho {}–{} mm, z {}–{} mm) is reachable",
            file.display(),
            design.task.rho_min,
            design.task.rho_max,
            design.task.z_min,
            design.task.z_max
        );
    }
    let mut warnings = Vec::new();
    if r.reachable < r.nodes {
        warnings.push(format!(
            "{} of {} nodes ({:.1} %) of the task section are unreachable",
            r.nodes - r.reachable,
            r.nodes,
            100.0 * (1.0 - r.share())
        ));
    }
    if r.beta_warnings > 0 {
        warnings.push(format!(
            "{} reachable nodes have a joint angle beyond its limit",
            r.beta_warnings
        ));
    }
    // Interference with the parts' solids (docs/model.md §13), over the same grid.
    let radii = fullcircle::clearance::Radii::of(&design);
    let solids = fullcircle::clearance::solids_of(&design);
    // Folded as the nodes come (bounded memory on any grid).
    let fullcircle::clearance::SurveySummary {
        colliding,
        first,
        closest,
    } = fullcircle::clearance::survey_summary(&design, size, 0.0);
    if let Some(first) = &first {
        warnings.push(format!(
            "{colliding} reachable nodes have interfering parts (first at ρ = {} mm, z = {} mm: {})",
            first.rho,
            first.z,
            first
                .pairs
                .iter()
                .map(|(a, b)| format!("{a} <-> {b}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let json = json!({
        "name": design.name,
        "valid": true,
        "grid": [size.nr, size.nz],
        "nodes": r.nodes,
        "reachable": r.reachable,
        "reachable_share": r.share(),
        "beta12_range_deg": [r.beta12_range_deg.0, r.beta12_range_deg.1],
        "beta3_range_deg": [r.beta3_range_deg.0, r.beta3_range_deg.1],
        "beta_limit_violations": r.beta_warnings,
        "clearance": radii,
        "interference": {
            "colliding_nodes": colliding,
            "closest": closest.as_ref().map(|c| json!({
                "distance_mm": c.distance_mm,
                "rho_mm": c.rho,
                "z_mm": c.z,
                "parts": [c.names.0, c.names.1],
                "points_mm": c.points_mm,
                "theta0_deg": c.theta0_deg,
            })),
        },
        "solids": { "mesh": solids.0, "primitive": solids.1 },
        "warnings": warnings,
    });
    let mut text = format!(
        "design '{}' ({}) is valid\ntask section ρ {}–{} mm, z {}–{} mm, grid {}: {} of {} nodes reachable ({:.1} %)\nβ1, β2 ∈ [{:.2}°, {:.2}°] (limit ≤ {}°), β3 ∈ [{:.2}°, {:.2}°] (limit ≥ {}°)\n",
        design.name,
        file.display(),
        design.task.rho_min,
        design.task.rho_max,
        design.task.z_min,
        design.task.z_max,
        size,
        r.reachable,
        r.nodes,
        100.0 * r.share(),
        r.beta12_range_deg.0,
        r.beta12_range_deg.1,
        design.limits.beta12_max_deg,
        r.beta3_range_deg.0,
        r.beta3_range_deg.1,
        design.limits.beta3_min_deg,
    );
    text.push_str(&format!(
        "radii: link {} mm, strut {} mm, platform {} mm, column {} mm\n",
        radii.link_radius_mm,
        radii.strut_radius_mm,
        radii.platform_radius_mm,
        radii.column_radius_mm
    ));
    if !solids.0.is_empty() {
        let loaded = design.meshes.loaded.as_deref();
        text.push_str(&format!(
            "meshes: {} ({} triangles); primitives: {}\n",
            solids.0.join(", "),
            loaded.map_or(0, |l| l.triangles),
            if solids.1.is_empty() {
                "none".to_string()
            } else {
                solids.1.join(", ")
            }
        ));
    }
    if let Some(c) = &closest {
        text.push_str(&format!(
            "closest approach: {:.3} mm between {} and {} at ρ = {:.1} mm, z = {:.1} mm\n",
            c.distance_mm, c.names.0, c.names.1, c.rho, c.z
        ));
    }
    for w in &warnings {
        text.push_str(&format!("warning: {w}\n"));
    }
    Ok(Report { json, text })
}
