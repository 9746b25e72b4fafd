//! The calibration's files (docs/cli.md "calibrate"): the measurements CSV (and its
//! empty template from `--plan`), and the calibrated machine's TOML.

use super::identify::{Calibration, Register};
use super::{Measurement, N_PARAMS, param_names};
use crate::kinematics::Configuration;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The measurements CSV's header.
pub const HEADER: &str = "phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm";
/// The most rows a measurements file may have (memory: the regressor is 1.4 KiB a row).
pub const MAX_ROWS: usize = 10_000;

/// The largest measurements file read (bytes): 10,000 rows of full-precision numbers.
pub const MAX_BYTES: u64 = 16 << 20;

/// Reads a measurements file, refusing one larger than [`MAX_BYTES`] before reading it.
pub fn read_file(path: &std::path::Path) -> Result<String, String> {
    let size = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    if size > MAX_BYTES {
        return Err(format!(
            "{size} bytes is more than the {MAX_BYTES} a measurements file may have"
        ));
    }
    std::fs::read_to_string(path).map_err(|e| e.to_string())
}

/// Parses a measurements CSV: the header, then one row per pose (blank lines skipped).
/// Errors name the line and the column.
pub fn parse_csv(text: &str) -> Result<Vec<Measurement>, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(format!("empty file: expected the header {HEADER}"));
    };
    let header = header.trim_start_matches('\u{feff}');
    let names: Vec<&str> = HEADER.split(',').collect();
    let got: Vec<&str> = header.split(',').map(str::trim).collect();
    if got != names {
        return Err(format!("header '{header}': expected {HEADER}"));
    }
    let mut out = Vec::new();
    for (line, text) in lines {
        let row = out.len() + 1;
        if row > MAX_ROWS {
            return Err(format!("more than {MAX_ROWS} rows (line {line})"));
        }
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(format!(
                "line {line} (row {row}): {} fields, expected {}",
                fields.len(),
                names.len()
            ));
        }
        let mut v = [0.0; 6];
        for (k, f) in fields.iter().enumerate() {
            let x: f64 = f.parse().map_err(|_| {
                if f.is_empty() {
                    format!("line {line} (row {row}): {} is empty", names[k])
                } else {
                    format!(
                        "line {line} (row {row}): {} '{f}' is not a number",
                        names[k]
                    )
                }
            })?;
            if !x.is_finite() {
                return Err(format!(
                    "line {line} (row {row}): {} '{f}' is not a finite number",
                    names[k]
                ));
            }
            v[k] = x;
        }
        out.push(Measurement {
            motors: [v[0], v[1], v[2]].map(f64::to_radians),
            p_mm: [v[3], v[4], v[5]],
        });
    }
    if out.len() < 2 {
        return Err(format!("{} data rows: at least 2 are needed", out.len()));
    }
    Ok(out)
}

/// Measurements as CSV (the motor angles in degrees), full precision.
pub fn write_csv(m: &[Measurement]) -> String {
    let mut s = format!("{HEADER}\n");
    for r in m {
        let d = r.motors.map(f64::to_degrees);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            d[0], d[1], d[2], r.p_mm[0], r.p_mm[1], r.p_mm[2]
        );
    }
    s
}

/// The template of a pose plan: the commanded angles, x, y, z left empty.
pub fn write_template(poses: &[Configuration]) -> String {
    let mut s = format!("{HEADER}\n");
    for c in poses {
        let d = c.motors().0.map(f64::to_degrees);
        let _ = writeln!(s, "{:.6},{:.6},{:.6},,,", d[0], d[1], d[2]);
    }
    s
}

/// The calibrated machine's file as serde reads and writes it: `[chain1]`…`[chain3]` with
/// the 60 body-fixed primitives (µm, µrad; keys as in [`param_names`] without the chain) and
/// a `[calibration]` summary (written for people; not read back).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineFile {
    #[serde(default)]
    pub chain1: BTreeMap<String, toml::Value>,
    #[serde(default)]
    pub chain2: BTreeMap<String, toml::Value>,
    #[serde(default)]
    pub chain3: BTreeMap<String, toml::Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<MachineSummary>,
}

/// The `[calibration]` table of a calibrated machine's file.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MachineSummary {
    pub poses: usize,
    pub rank: usize,
    pub residual_rms_um: f64,
    pub residual_max_um: f64,
    pub condition: f64,
    pub unidentifiable: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub register_translation_mm: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub register_rotation_deg: Option<[f64; 3]>,
}

/// The calibrated machine as TOML: `[chain1]`…`[chain3]` with the 60 body-fixed primitives
/// (µm, µrad) and a `[calibration]` table ([`MachineFile`]).
pub fn write_toml(cal: &Calibration) -> String {
    let names = param_names();
    let mut file = MachineFile::default();
    for (k, (name, v)) in names.iter().zip(&cal.body).enumerate() {
        let key = name
            .split_once('.')
            .map(|x| x.1)
            .unwrap_or(name)
            .to_string();
        let chain = match k / (N_PARAMS / 3) {
            0 => &mut file.chain1,
            1 => &mut file.chain2,
            _ => &mut file.chain3,
        };
        chain.insert(key, toml::Value::Float(*v));
    }
    file.calibration = Some(MachineSummary {
        poses: cal.poses,
        rank: cal.rank,
        residual_rms_um: cal.residual_rms,
        residual_max_um: cal.residual_max,
        condition: cal.condition,
        unidentifiable: (cal.unidentifiable.iter())
            .map(|(k, _)| names[*k].to_string())
            .collect(),
        register_translation_mm: cal.register.as_ref().map(|r| register_parts(r).0),
        register_rotation_deg: cal.register.as_ref().map(|r| register_parts(r).1),
    });
    // Plain tables of numbers, strings and arrays: serialising cannot fail.
    let body = toml::to_string(&file).unwrap_or_default();
    format!(
        "# A calibrated machine (fullcircle calibrate): the 60 body-fixed primitives, µm and\n\
         # µrad (docs/model.md §10); the unidentifiable ones are 0.\n\n{body}"
    )
}

/// Reads a calibrated machine's TOML: the 60 primitives (a missing key is 0); an unknown
/// table or key, or a value that is not a finite number, is an error naming it.
pub fn read_toml(text: &str) -> Result<[f64; N_PARAMS], String> {
    // The summary is for people: only the chains are read (an unknown table is refused).
    let mut value: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        e.message().lines().next().unwrap_or("not TOML").to_string()
    })?;
    value.remove("calibration");
    let file: MachineFile =
        toml::Value::Table(value)
            .try_into()
            .map_err(|e: toml::de::Error| {
                let m = e
                    .message()
                    .lines()
                    .next()
                    .unwrap_or("not a calibrated machine")
                    .to_string();
                format!("{m} (expected [chain1], [chain2], [chain3], [calibration])")
            })?;
    let names = param_names();
    let mut body = [0.0; N_PARAMS];
    for (table, t) in [
        ("chain1", &file.chain1),
        ("chain2", &file.chain2),
        ("chain3", &file.chain3),
    ] {
        for (key, x) in t {
            let full = format!("{table}.{key}");
            let Some(k) = names.iter().position(|n| *n == full) else {
                return Err(format!("unknown key {full}"));
            };
            let x = x
                .as_float()
                .or_else(|| x.as_integer().map(|v| v as f64))
                .ok_or_else(|| format!("{full}: expected a number"))?;
            if !x.is_finite() {
                return Err(format!("{full}: not a finite number"));
            }
            body[k] = x;
        }
    }
    Ok(body)
}

/// The registered frame as JSON-friendly parts: translation (mm) and rotation vector (°).
pub fn register_parts(r: &Register) -> ([f64; 3], [f64; 3]) {
    let t = r.translation_mm;
    let w = r.rotation_deg();
    ([t.x, t.y, t.z], [w.x, w.y, w.z])
}

/// The `[calibration]` table: the measurements of the built machine (docs/cli.md
/// "Calibration"), a CSV relative to the review file, and whether the measuring frame is
/// registered.
#[derive(Debug, Clone, PartialEq)]
pub struct ReviewCalibration {
    /// The CSV, resolved against the review file's folder.
    pub measurements: std::path::PathBuf,
    /// `register = true`: identify the measuring frame too.
    pub register: bool,
    /// The rows, read when the review was read; shared (copies of the document, such as
    /// the app's undo steps, hold one list).
    pub rows: std::sync::Arc<Vec<Measurement>>,
}

impl ReviewCalibration {
    /// Reads and checks a measurements file.
    pub fn read(path: &std::path::Path, register: bool) -> Result<Self, String> {
        let text = read_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let rows = parse_csv(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Self {
            measurements: path.to_path_buf(),
            register,
            rows: std::sync::Arc::new(rows),
        })
    }
}
