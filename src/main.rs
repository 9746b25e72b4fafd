//! The `fullcircle` binary: command-line parsing (clap derive) and dispatch. No maths and
//! no GPU code live here; see the library.

// Tables index several parallel arrays by kind / source number; a range loop reads best.
#![allow(clippy::needless_range_loop)]

mod cli;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// `fullcircle --version`: the version and the commit the binary was built from (build.rs).
const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (",
    env!("FULLCIRCLE_COMMIT"),
    ")"
);

/// Accuracy design of a 3-DOF parallel manipulator with full-circle rotation.
///
/// With no subcommand, opens the desktop app on the design (default: the embedded one), or
/// on the review or design FILE.
#[derive(Debug, Parser)]
#[command(name = "fullcircle", version = VERSION, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// A review or a design file to open the app on (what the desktop entry's
    /// `Exec=fullcircle %f` runs).
    #[arg(value_name = "FILE")]
    pub file: Option<PathBuf>,
    /// A TOML design file (default: the review's design, else the embedded default).
    #[arg(long, global = true, value_name = "FILE")]
    pub design: Option<PathBuf>,
    /// A review file: its design, tolerance set, configuration, map and view are the
    /// defaults of every command; flags given explicitly win.
    #[arg(long, global = true, value_name = "FILE")]
    pub review: Option<PathBuf>,
    /// Print one JSON object on stdout instead of tables.
    #[arg(long, global = true)]
    pub json: bool,
    /// Render off-screen instead of opening a window (with --snapshot).
    #[arg(long)]
    pub headless: bool,
    /// Render the play path across the task section as an animated GIF (headless).
    #[arg(long, value_name = "FILE")]
    pub animate: Option<PathBuf>,
    /// Frames of the animation [default: 60].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=600))]
    pub frames: Option<u64>,
    /// PNG file the headless mode writes.
    #[arg(long, value_name = "FILE")]
    pub snapshot: Option<PathBuf>,
    /// Binary glTF 2.0 file (.glb) of the scene the headless mode writes (docs/cli.md "glTF").
    #[arg(long, value_name = "FILE")]
    pub gltf: Option<PathBuf>,
    /// Image size WIDTHxHEIGHT for --snapshot [default: 1280x800].
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Motor angles φ1,φ2,φ3 in degrees.
    #[arg(
        long,
        value_name = "φ1,φ2,φ3",
        allow_hyphen_values = true,
        conflicts_with = "pose"
    )]
    pub angles: Option<String>,
    /// Platform position x,y,z in mm.
    #[arg(long, value_name = "x,y,z", allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// Field on the workspace ring: alpha, phi, position or source:NAME [default: the
    /// review's, else alpha].
    #[arg(long, value_name = "FIELD")]
    pub map: Option<String>,
    /// Camera preset: iso, top, front or side [default: the review's, else iso].
    #[arg(long, value_name = "VIEW")]
    pub view: Option<String>,
    /// A second design B to compare with (a design file, or a review whose design is B):
    /// the snapshot draws B as a ghost at the same pose and the ring as σ_B/σ_A.
    #[arg(long, value_name = "FILE")]
    pub compare: Option<PathBuf>,
    /// A section cut PSI_DEG[,OFFSET_MM]: the plane through the Z axis at azimuth ψ, shifted
    /// by the offset; the far side removed, the cut solids capped (the snapshot).
    #[arg(long, value_name = "PSI_DEG[,OFFSET_MM]", allow_hyphen_values = true)]
    pub section: Option<String>,
    /// Draw every part as its primitive, even where the design gives it a CAD mesh (the
    /// snapshot and the glTF export).
    #[arg(long)]
    pub primitives: bool,
    /// The review's notes pinned in the snapshot and the glTF export: on or off [default:
    /// on].
    #[arg(long, value_name = "on|off")]
    pub notes: Option<String>,
    /// Draw the 3σ position-error ellipsoid at P and the 3σ(δα) tilt cone about the spindle
    /// (the snapshot), magnified --magnification times.
    #[arg(long)]
    pub ellipsoid: bool,
    /// Magnification of the ellipsoid and the cone (µm drawn as µm × this).
    #[arg(
        long,
        value_name = "X",
        default_value_t = 1000.0,
        allow_hyphen_values = true
    )]
    pub magnification: f64,
    /// σ of the 33 position-only sources for the ellipsoid, µm or µrad.
    #[arg(
        long,
        value_name = "UM",
        default_value_t = 10.0,
        allow_hyphen_values = true
    )]
    pub position_sigma: f64,
    /// Tolerances file for the map (default: the review's set, else the certified optimum).
    #[arg(long, value_name = "FILE")]
    pub tolerances: Option<PathBuf>,
    /// Open the window, sweep the dld12 slider for --seconds and print one JSON line of
    /// frame rates (docs/cli.md "The UI benchmark").
    #[arg(long)]
    pub benchmark_ui: bool,
    /// Seconds the UI benchmark counts [default: 10].
    #[arg(
        long,
        value_name = "S",
        requires = "benchmark_ui",
        allow_hyphen_values = true
    )]
    pub seconds: Option<f64>,
    /// Print more (the GPU adapter, timings) on stderr.
    #[arg(long, global = true)]
    pub verbose: bool,
    /// A TOML file with a [correlation] table of the orientation sources (docs/cli.md
    /// "Correlated errors"); it wins over the --tolerances file's and the review's.
    #[arg(long, global = true, value_name = "FILE")]
    pub correlation: Option<PathBuf>,
    /// Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read
    /// or printed [default: the tolerance file's cp, else 1].
    #[arg(long, global = true, value_name = "CP", allow_hyphen_values = true)]
    pub cp: Option<f64>,
}

/// `fullcircle mechanism …`.
#[derive(Debug, Subcommand)]
pub enum MechanismCommand {
    /// Writes the mechanism file of the design (--design, else the review's, else the
    /// embedded default): docs/model.md's geometry, its 60 primitives and 48 sources.
    Export {
        /// The file to write (atomically) [default: stdout].
        #[arg(long, value_name = "FILE.toml")]
        out: Option<PathBuf>,
    },
}

/// The subcommands of docs/cli.md. (Parsed once per run: a large variant costs nothing.)
#[derive(Debug, Subcommand)]
#[allow(clippy::large_enum_variant)]
pub enum Command {
    /// Inverse kinematics of a pose.
    Ik {
        /// x,y,z of the platform point P, mm.
        #[arg(long, value_name = "x,y,z", allow_hyphen_values = true)]
        pose: String,
        /// A calibrated machine (calibrate --out): print the compensated motor angles.
        #[arg(long, value_name = "FILE", conflicts_with = "mechanism")]
        calibration: Option<PathBuf>,
        /// A mechanism file (docs/mechanisms.md): the same report from the numeric engine
        /// (not with --design).
        #[arg(long, value_name = "FILE")]
        mechanism: Option<PathBuf>,
    },
    /// Every checked couple of parts at one configuration (--angles or --pose, else the
    /// review's, else the start pose) with its distance and two closest points, closest
    /// first; or the couple --parts names.
    Clearance {
        /// Two stable part ids A,B (docs/cli.md "CAD meshes"): that couple only.
        #[arg(long, value_name = "A,B")]
        parts: Option<String>,
        /// Motor angles φ1,φ2,φ3 in degrees.
        #[arg(
            long,
            value_name = "φ1,φ2,φ3",
            allow_hyphen_values = true,
            conflicts_with = "pose"
        )]
        angles: Option<String>,
        /// Platform position x,y,z in mm.
        #[arg(long, value_name = "x,y,z", allow_hyphen_values = true)]
        pose: Option<String>,
    },
    /// Forward kinematics of motor angles.
    Fk {
        /// φ1,φ2,φ3, degrees.
        #[arg(long, value_name = "φ1,φ2,φ3", allow_hyphen_values = true)]
        angles: String,
        /// A mechanism file (docs/mechanisms.md): the same report from the numeric engine
        /// (not with --design).
        #[arg(long, value_name = "FILE")]
        mechanism: Option<PathBuf>,
    },
    /// First-order error maps J_θ and J_r at one configuration.
    Errmap {
        /// x,y,z of the platform point P, mm.
        #[arg(long, value_name = "x,y,z", allow_hyphen_values = true)]
        pose: String,
        /// A tolerance set: adds the position error's covariance and its 3σ ellipsoid.
        #[arg(long, value_name = "FILE")]
        tolerances: Option<PathBuf>,
        /// σ of the 33 position-only sources for the covariance, µm or µrad.
        #[arg(
            long,
            value_name = "UM",
            default_value_t = 10.0,
            allow_hyphen_values = true
        )]
        position_sigma: f64,
        /// A mechanism file (docs/mechanisms.md): the same report from the numeric engine
        /// (not with --design).
        #[arg(long, value_name = "FILE")]
        mechanism: Option<PathBuf>,
    },
    /// The kinds' shares of the variance at the worst node and over the ring; the
    /// worst-case stack beside 3σ RSS.
    Contributions {
        /// Tolerances (default: the review's set, else the certified optimum).
        #[arg(long, value_name = "FILE")]
        tolerances: Option<PathBuf>,
        /// Grid NRxNZ over the task section.
        #[arg(long, default_value = "71x41")]
        grid: String,
        /// Print the shares as CSV instead of a table.
        #[arg(long)]
        csv: bool,
    },
    /// Exact perturbed pose for given primitive errors.
    Exact {
        /// x,y,z of the platform point P, mm.
        #[arg(long, value_name = "x,y,z", allow_hyphen_values = true)]
        pose: String,
        /// Primitive errors, TOML or JSON (µm, µrad, local frame).
        #[arg(long, value_name = "FILE", required_unless_present = "calibration")]
        errors: Option<PathBuf>,
        /// A calibrated machine (calibrate --out) instead of --errors: its body-fixed
        /// primitives at this pose.
        #[arg(long, value_name = "FILE", conflicts_with = "errors")]
        calibration: Option<PathBuf>,
    },
    /// Global sensitivity indices over the task section.
    Sensitivity {
        /// Grid NRxNZ over the task section.
        #[arg(long, default_value = "71x41")]
        grid: String,
        /// Print the indices as CSV instead of a table.
        #[arg(long)]
        csv: bool,
    },
    /// Tolerance allocation: the GA, the certified optimum, or both.
    Allocate {
        #[arg(long, value_enum, default_value = "both")]
        method: cli::analysis::Method,
        /// GA seed.
        #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
        seed: u64,
        /// Grid NRxNZ over the task section.
        #[arg(long, default_value = "71x41")]
        grid: String,
        /// Evaluate this tolerance set instead of allocating (TOML, [tolerance] or [sigma]).
        #[arg(long, value_name = "FILE")]
        tolerances: Option<PathBuf>,
        /// GA population size.
        #[arg(long, default_value_t = 50, allow_hyphen_values = true, value_parser = clap::value_parser!(u64).range(2..=100_000))]
        population: u64,
        /// GA generations.
        #[arg(long, default_value_t = 400, allow_hyphen_values = true, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        generations: u64,
        /// Print the tolerances as CSV instead of a table.
        #[arg(long)]
        csv: bool,
    },
    /// Monte Carlo check of an allocation through the exact solver.
    Montecarlo {
        /// Number of samples.
        #[arg(long, default_value_t = 2000, allow_hyphen_values = true, value_parser = clap::value_parser!(u64).range(2..=10_000_000))]
        samples: u64,
        /// Seed of the random streams.
        #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
        seed: u64,
        /// Grid NRxNZ of nodes.
        #[arg(long, default_value = "15x9")]
        grid: String,
        /// Tolerances to check (default: the review's set, else the certified optimum).
        #[arg(long, value_name = "FILE")]
        tolerances: Option<PathBuf>,
        /// Distribution of every kind: normal, uniform, triangular or truncnormal (a
        /// tolerance file's [distribution] table wins).
        #[arg(long, value_name = "NAME", default_value = "normal")]
        distribution: String,
        /// Print the figures as CSV instead of a table.
        #[arg(long)]
        csv: bool,
    },
    /// Selective assembly of the parallelogram struts: measured struts paired into machines
    /// (--struts), or how loose matching lets the struts be (--plan); docs/model.md §16.
    Assemble {
        /// The measured struts (CSV: id, chain = 12 or 3, length_mm or deviation_um)
        /// [default: the review's [assembly] struts].
        #[arg(long, value_name = "FILE.csv", conflicts_with = "plan")]
        struts: Option<PathBuf>,
        /// Plan instead: the largest strut σ matched pairs allow, against random pairing.
        #[arg(long)]
        plan: bool,
        /// Machines to build [default: the review's, else the most the file allows].
        #[arg(long, value_name = "M", allow_hyphen_values = true)]
        machines: Option<i64>,
        /// What the pairing minimises: max (the largest |Δld|) or rss (Σ Δld²) [default:
        /// the review's, else rss].
        #[arg(long, value_name = "max|rss")]
        objective: Option<String>,
        /// Tolerances the machines are judged with and the plan allocates from (default:
        /// the review's set, else the certified optimum).
        #[arg(long, value_name = "FILE")]
        tolerances: Option<PathBuf>,
        /// Monte Carlo samples a machine (0: none) [default: 2000].
        #[arg(long, value_parser = clap::value_parser!(u64).range(0..=10_000_000))]
        samples: Option<u64>,
        /// Seed of the random streams (the machines' Monte Carlo, the plan's batches).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Grid NRxNZ of the worst node.
        #[arg(long, default_value = "36x21")]
        grid: String,
        /// Write the assignment as CSV (machine,chain,strut_a,strut_b,dld_um,dla_um).
        #[arg(long, value_name = "pairs.csv")]
        out: Option<PathBuf>,
        /// Plan: struts measured in a batch [default: the review's, else 24].
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        batch: Option<i64>,
        /// Plan: the share of a batch that may be spare, a number or a fraction such as 1/6
        /// [default: the review's, else 1/6].
        #[arg(long, value_name = "F", allow_hyphen_values = true)]
        spares: Option<String>,
        /// Plan: the measurement's standard uncertainty, µm [default: the review's, else 0].
        #[arg(long, value_name = "U", allow_hyphen_values = true)]
        u_um: Option<f64>,
        /// Plan: batches simulated [default: 2000].
        #[arg(long, value_name = "K", allow_hyphen_values = true)]
        batches: Option<i64>,
    },
    /// Validates a design file and reports the reachable share of its task section.
    CheckDesign {
        /// The design file.
        file: PathBuf,
        /// Grid NRxNZ for the reachability check.
        #[arg(long, default_value = "71x41")]
        grid: String,
    },
    /// Searches the nominal dimensions for the smallest certified optimal tolerance cost.
    OptimizeDesign {
        /// Comma-separated dimensions to vary [default: all nine].
        #[arg(long, value_name = "NAMES")]
        vary: Option<String>,
        /// ± this percentage of the start value.
        #[arg(
            long,
            value_name = "PCT",
            default_value_t = 15.0,
            allow_hyphen_values = true
        )]
        range: f64,
        /// Grid NRxNZ of the search (the best design is checked on 71x41).
        #[arg(long, default_value = "36x21")]
        grid: String,
        /// Parts closer than this (mm) interfere.
        #[arg(
            long,
            value_name = "MM",
            default_value_t = 0.0,
            allow_hyphen_values = true
        )]
        clearance: f64,
        #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
        seed: u64,
        /// Evaluations of the search.
        #[arg(long, default_value_t = 1200, value_parser = clap::value_parser!(u64).range(10..=1_000_000))]
        evaluations: u64,
        /// Write the best design as a design file.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Kinematic calibration: identify the body-fixed errors from measurements, simulate a
    /// calibration of a known machine, or plan the poses to measure.
    Calibrate {
        /// Measurements CSV: phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm [default: the
        /// review's [calibration] measurements].
        #[arg(long, value_name = "FILE")]
        measurements: Option<PathBuf>,
        /// Identify the measuring frame's rigid transform too.
        #[arg(long)]
        register: bool,
        /// Measure a random known machine (±20 µm / µrad) and calibrate it.
        #[arg(long)]
        simulate: bool,
        /// Seed of the simulated machine, its noise and the plan's random comparison.
        #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
        seed: u64,
        /// Poses of the simulation [default: 60, a 10x6 grid].
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        poses: Option<u64>,
        /// Gaussian noise of the simulated measurements, µm per coordinate [default: 0].
        #[arg(long, value_name = "UM", allow_hyphen_values = true)]
        noise: Option<f64>,
        /// Plan N poses (D-optimal) and write them as a measurement template.
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        plan: Option<u64>,
        /// Candidate grid NRxNZ of the plan [default: 36x21].
        #[arg(long)]
        grid: Option<String>,
        /// Write the calibrated machine (TOML), or the plan's template (CSV).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// With --simulate: also write the simulated measurements as a measurements CSV.
        #[arg(long, value_name = "FILE")]
        save_measurements: Option<PathBuf>,
        /// A foreign header's names: phi1=NAME,phi2=NAME,phi3=NAME,x=NAME,y=NAME,z=NAME
        /// [,u=NAME | ,ux=NAME,uy=NAME,uz=NAME][,id=NAME].
        #[arg(long, value_name = "MAP")]
        columns: Option<String>,
        /// Unit of x, y, z in the measurements: mm, m or in [default: mm].
        #[arg(long, value_name = "UNIT")]
        length_unit: Option<String>,
        /// Unit of the motor angles in the measurements: deg or rad [default: deg].
        #[arg(long, value_name = "UNIT")]
        angle_unit: Option<String>,
        /// Unit of an uncertainty column mapped by --columns (u=NAME, ux=NAME …): um, mm, m
        /// or in [default: um]. The contract's own columns carry theirs in the name (u_um,
        /// u_mm).
        #[arg(long, value_name = "UNIT")]
        u_unit: Option<String>,
        /// The outlier rule: on (set gross errors aside and fit again) or off [default: on,
        /// or the review's].
        #[arg(long, value_name = "on|off")]
        robust: Option<String>,
        /// With --simulate: this many poses get a gross error of 1 mm in a random direction.
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        outliers: Option<u64>,
        /// Held-out measurements (read as --measurements is), not used in the fit: the
        /// nominal and the calibrated machine against them.
        #[arg(long, value_name = "FILE")]
        validate: Option<PathBuf>,
        /// With --simulate: this many extra random poses measured and held out.
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        validate_poses: Option<u64>,
        /// A prior on the 60 primitives: UM,URAD (σ of the lengths and the angles), auto
        /// (chosen by 5-fold cross-validation) or none [default: none, or the review's].
        #[arg(long, value_name = "UM,URAD|auto|none", allow_hyphen_values = true)]
        prior: Option<String>,
    },
    /// Mechanism files (docs/mechanisms.md): the numeric engine's description of a
    /// mechanism.
    Mechanism {
        #[command(subcommand)]
        command: MechanismCommand,
    },
    /// Prints the shell completion script for bash, zsh or fish (the package installs
    /// them; docs/cli.md "Packaging").
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: cli::pkg::Shell,
    },
    /// Writes the man pages, fullcircle(1) and one per subcommand, as roff (without --out:
    /// the main page on stdout).
    Man {
        /// The folder to write fullcircle.1 and fullcircle-SUB.1 into (it must exist).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Writes the review report: one self-contained HTML file.
    Report {
        /// The HTML file to write (its folder must exist).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// The workbook of the report's tables to write (.xlsx; its folder must exist).
        #[arg(long, value_name = "FILE")]
        xlsx: Option<PathBuf>,
        /// Grid NRxNZ of the analyses.
        #[arg(long, default_value = "71x41")]
        grid: String,
        /// Monte Carlo samples.
        #[arg(long, default_value_t = 2000, allow_hyphen_values = true, value_parser = clap::value_parser!(u64).range(2..=10_000_000))]
        samples: u64,
        /// Seed of the GA and the Monte Carlo run.
        #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
        seed: u64,
        /// Frames of the play path's animation.
        #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u64).range(1..=600))]
        frames: u64,
    },
}

/// Mesa's Vulkan loader prints an error when `XDG_RUNTIME_DIR` is unset (headless CI);
/// give it a private folder so a snapshot's stderr stays clean.
fn ensure_runtime_dir() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("fullcircle-runtime-{}", std::process::id()));
    if std::fs::create_dir_all(&dir).is_ok() {
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        // SAFETY: called first thing in main, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}

/// The usage rules clap cannot state: `--mechanism` (on `ik`, `fk`, `errmap`) replaces the
/// design, so the global `--design` with it is a usage error (exit 2, docs/cli.md).
fn check_usage(cli: Cli) -> Result<Cli, clap::Error> {
    use clap::CommandFactory;
    let mechanism = match &cli.command {
        Some(
            Command::Ik { mechanism, .. }
            | Command::Fk { mechanism, .. }
            | Command::Errmap { mechanism, .. },
        ) => mechanism.is_some(),
        _ => false,
    };
    if mechanism && cli.design.is_some() {
        return Err(Cli::command().error(
            clap::error::ErrorKind::ArgumentConflict,
            "the argument '--design <FILE>' cannot be used with '--mechanism <FILE>' (the mechanism file describes the machine)",
        ));
    }
    Ok(cli)
}

fn main() -> ExitCode {
    ensure_runtime_dir();
    let cli = match Cli::try_parse().and_then(check_usage) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            // One line: clap's first line, without its usage block.
            let text = e.render().to_string();
            let line: Vec<&str> = text
                .lines()
                .skip_while(|l| l.trim().is_empty())
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            eprintln!("{}", line.join(" "));
            return ExitCode::from(2);
        }
    };
    match cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.is::<cli::Interrupted>() => {
            eprintln!("interrupted: nothing was printed or written");
            ExitCode::from(cli::INTERRUPTED_STATUS)
        }
        Err(e) => {
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}
