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
pub const MAX_BYTES: u64 = crate::files::MEASUREMENTS_LIMIT;

/// Reads a measurements file through the bounded reader: one larger than [`MAX_BYTES`]
/// (a file, a pipe, a FIFO or a device) is refused once that much has been read.
pub fn read_file(path: &std::path::Path) -> Result<String, String> {
    crate::files::read_text(path, MAX_BYTES).map_err(|e| e.to_string())
}

/// What a column of a measurements file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Role {
    Phi1,
    Phi2,
    Phi3,
    X,
    Y,
    Z,
    /// One 1σ uncertainty for the three coordinates (µm).
    U,
    Ux,
    Uy,
    Uz,
    /// A label of the pose (messages, rejected poses).
    Id,
}

impl Role {
    /// Every role, in the order of the contract's names.
    pub const ALL: [Role; 11] = [
        Role::Phi1,
        Role::Phi2,
        Role::Phi3,
        Role::X,
        Role::Y,
        Role::Z,
        Role::U,
        Role::Ux,
        Role::Uy,
        Role::Uz,
        Role::Id,
    ];

    /// The column's name in the contract's header.
    pub fn column(self) -> &'static str {
        match self {
            Role::Phi1 => "phi1_deg",
            Role::Phi2 => "phi2_deg",
            Role::Phi3 => "phi3_deg",
            Role::X => "x_mm",
            Role::Y => "y_mm",
            Role::Z => "z_mm",
            Role::U => "u_um",
            Role::Ux => "ux_um",
            Role::Uy => "uy_um",
            Role::Uz => "uz_um",
            Role::Id => "id",
        }
    }

    /// The role's key in `--columns` (`phi1=NAME,…`).
    pub fn key(self) -> &'static str {
        match self {
            Role::Phi1 => "phi1",
            Role::Phi2 => "phi2",
            Role::Phi3 => "phi3",
            Role::X => "x",
            Role::Y => "y",
            Role::Z => "z",
            Role::U => "u",
            Role::Ux => "ux",
            Role::Uy => "uy",
            Role::Uz => "uz",
            Role::Id => "id",
        }
    }
}

/// The unit of x, y, z in a measurements file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LengthUnit {
    #[default]
    Mm,
    M,
    In,
}

impl LengthUnit {
    /// Parses `mm`, `m` or `in`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "mm" => Some(Self::Mm),
            "m" => Some(Self::M),
            "in" => Some(Self::In),
            _ => None,
        }
    }

    /// Millimetres per unit.
    pub fn mm(self) -> f64 {
        match self {
            Self::Mm => 1.0,
            Self::M => 1000.0,
            Self::In => 25.4,
        }
    }
}

/// The unit of the motor angles in a measurements file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AngleUnit {
    #[default]
    Deg,
    Rad,
}

impl AngleUnit {
    /// Parses `deg` or `rad`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "deg" => Some(Self::Deg),
            "rad" => Some(Self::Rad),
            _ => None,
        }
    }
}

/// How a measurements file is read: a foreign header's names (`--columns`) and the units
/// (`--length-unit`, `--angle-unit`). The default reads the contract's own files.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Layout {
    /// The file's column name for a role (roles not named keep the contract's name).
    pub columns: BTreeMap<Role, String>,
    pub length_unit: LengthUnit,
    pub angle_unit: AngleUnit,
    /// The unit of a mapped uncertainty column (`u=NAME`, `ux=NAME` …; `--u-unit`): µm
    /// unless said otherwise. The contract's own columns carry theirs in the name.
    pub u_unit: UncertaintyUnit,
}

/// The unit of a mapped uncertainty column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UncertaintyUnit {
    #[default]
    Um,
    Mm,
    M,
    In,
}

impl UncertaintyUnit {
    /// Parses `um`, `mm`, `m` or `in`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "um" => Some(Self::Um),
            "mm" => Some(Self::Mm),
            "m" => Some(Self::M),
            "in" => Some(Self::In),
            _ => None,
        }
    }

    /// Its name as `--u-unit` and a review's `u_unit` write it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Um => "um",
            Self::Mm => "mm",
            Self::M => "m",
            Self::In => "in",
        }
    }

    /// Micrometres per unit.
    pub fn um(self) -> f64 {
        match self {
            Self::Um => 1.0,
            Self::Mm => 1e3,
            Self::M => 1e6,
            Self::In => 25.4e3,
        }
    }
}

impl Layout {
    /// Parses `--columns`: `phi1=NAME,phi2=NAME,phi3=NAME,x=NAME,y=NAME,z=NAME[,u=NAME]
    /// [,ux=NAME,uy=NAME,uz=NAME][,id=NAME]`; an error names the entry.
    pub fn parse_columns(text: &str) -> Result<BTreeMap<Role, String>, String> {
        let mut out = BTreeMap::new();
        for entry in text.split(',').map(str::trim).filter(|e| !e.is_empty()) {
            let Some((k, v)) = entry.split_once('=') else {
                return Err(format!("'{entry}': give ROLE=NAME"));
            };
            let (k, v) = (k.trim(), v.trim());
            let role = Role::ALL.iter().find(|r| r.key() == k).ok_or_else(|| {
                let keys: Vec<&str> = Role::ALL.iter().map(|r| r.key()).collect();
                format!("'{k}' is not one of {}", keys.join(", "))
            })?;
            if v.is_empty() {
                return Err(format!("'{entry}': the column name is empty"));
            }
            if out.insert(*role, v.to_string()).is_some() {
                return Err(format!("'{k}' is given twice"));
            }
        }
        Ok(out)
    }

    /// The column name the file uses for `role`.
    pub fn name(&self, role: Role) -> &str {
        self.columns
            .get(&role)
            .map_or(role.column(), String::as_str)
    }
}

/// A measurements file as read: the poses, their labels (empty where the file has no `id`
/// column), and the columns that were not used.
#[derive(Debug, Clone, PartialEq)]
pub struct Parsed {
    pub rows: Vec<Measurement>,
    pub ids: Vec<String>,
    pub ignored_columns: Vec<String>,
}

/// Parses a measurements CSV of the contract's own header (the file `--save-measurements`
/// and the measurement template write); errors name the line and the column.
pub fn parse_csv(text: &str) -> Result<Vec<Measurement>, String> {
    parse_measurements(text, &Layout::default()).map(|p| p.rows)
}

/// The contract's name of an uncertainty column in millimetres (`u_mm` beside `u_um`).
fn mm_column(role: Role) -> Option<&'static str> {
    match role {
        Role::U => Some("u_mm"),
        Role::Ux => Some("ux_mm"),
        Role::Uy => Some("uy_mm"),
        Role::Uz => Some("uz_mm"),
        _ => None,
    }
}

/// Parses a measurements file by its header (docs/cli.md "Measurements file", "Reading
/// files"), through the one delimited reader ([`crate::delimited`]): the six columns in
/// any order, optional `id` and uncertainties (`u_um`/`ux_um`… in µm, `u_mm`/`ux_mm`… in
/// mm, a mapped `u=NAME` in the layout's `u_unit`), other columns ignored (and named).
/// A file whose header is the contract's own is read as such whatever the layout maps.
/// Errors name the line and the column; duplicate ids name both lines.
pub fn parse_measurements(text: &str, layout: &Layout) -> Result<Parsed, String> {
    let table = crate::delimited::read(text, MAX_ROWS).map_err(|e| {
        if e.starts_with("empty file") {
            format!("{e}: expected the header {HEADER}")
        } else {
            e
        }
    })?;
    let names = &table.header;
    let header = names.join(&(table.delimiter as char).to_string());
    // A file of the contract's own header that the mapping does not fit is read as the
    // contract's (a held-out file in the standard form beside an instrument's export).
    let standard = Layout::default();
    let layout = if !layout.covers(names) && standard.covers(names) {
        &standard
    } else {
        layout
    };
    let mut at: BTreeMap<Role, usize> = BTreeMap::new();
    // µm per unit of each uncertainty column found.
    let mut u_factor: BTreeMap<Role, f64> = BTreeMap::new();
    for role in Role::ALL {
        let mapped = layout.columns.contains_key(&role);
        let mut found = names
            .iter()
            .position(|n| n == layout.name(role))
            .map(|i| (i, if mapped { layout.u_unit.um() } else { 1.0 }));
        if found.is_none()
            && !mapped
            && let Some(mm) = mm_column(role)
        {
            found = names.iter().position(|n| n == mm).map(|i| (i, 1000.0));
        }
        if let Some((i, factor)) = found {
            // One column, one role: x and y read from the same column would load silently.
            if let Some((other, _)) = at.iter().find(|(_, j)| **j == i) {
                return Err(format!(
                    "header '{header}': the column '{}' is given to both {} and {}",
                    names[i],
                    other.key(),
                    role.key()
                ));
            }
            at.insert(role, i);
            u_factor.insert(role, factor);
        }
    }
    for role in &Role::ALL[..6] {
        if !at.contains_key(role) {
            return Err(format!(
                "header '{header}': no column '{}' ({}); map a foreign header's names to the columns",
                layout.name(*role),
                role.key()
            ));
        }
    }
    let per_axis = [Role::Ux, Role::Uy, Role::Uz];
    let some_axes = per_axis.iter().filter(|r| at.contains_key(r)).count();
    if some_axes != 0 && some_axes != 3 {
        return Err(format!(
            "header '{header}': give all of ux_um, uy_um, uz_um (or ux_mm, uy_mm, uz_mm) or none"
        ));
    }
    if some_axes == 3 && at.contains_key(&Role::U) {
        return Err(format!(
            "header '{header}': give u_um or ux_um, uy_um, uz_um, not both"
        ));
    }
    let used: Vec<usize> = at.values().copied().collect();
    let ignored_columns: Vec<String> = (0..names.len())
        .filter(|i| !used.contains(i) && !names[*i].is_empty())
        .map(|i| names[i].clone())
        .collect();
    // Units follow the column: the contract's own columns are in mm and degrees whatever
    // the flags say; a column mapped by `--columns` takes `--length-unit`, `--angle-unit`.
    let length = |role: Role| {
        if layout.columns.contains_key(&role) {
            layout.length_unit.mm()
        } else {
            1.0
        }
    };
    let in_degrees =
        |role: Role| !layout.columns.contains_key(&role) || layout.angle_unit == AngleUnit::Deg;
    let mut numbers = crate::delimited::Numbers::new(table.delimiter);
    let mut rows = Vec::new();
    let mut ids = Vec::new();
    let mut id_lines: std::collections::HashMap<String, usize> = Default::default();
    for r in &table.rows {
        let line = r.line;
        let mut number = |role: Role| -> Result<f64, String> {
            let i = at[&role];
            numbers.parse(&r.fields[i], r, &names[i])
        };
        let mut angle = |role: Role| -> Result<f64, String> {
            let a = number(role)?;
            Ok(if in_degrees(role) { a.to_radians() } else { a })
        };
        let motors = [angle(Role::Phi1)?, angle(Role::Phi2)?, angle(Role::Phi3)?];
        let p_mm = [
            number(Role::X)? * length(Role::X),
            number(Role::Y)? * length(Role::Y),
            number(Role::Z)? * length(Role::Z),
        ];
        let mut uncertainty = |role: Role| -> Result<f64, String> {
            let u = number(role)? * u_factor[&role];
            if u <= 0.0 {
                let name = &names[at[&role]];
                return Err(format!(
                    "{}: {name} {} must be positive",
                    r.at(),
                    r.fields[at[&role]]
                ));
            }
            Ok(u)
        };
        let u_um = if some_axes == 3 {
            Some([
                uncertainty(Role::Ux)?,
                uncertainty(Role::Uy)?,
                uncertainty(Role::Uz)?,
            ])
        } else if at.contains_key(&Role::U) {
            let u = uncertainty(Role::U)?;
            Some([u; 3])
        } else {
            None
        };
        rows.push(Measurement { motors, p_mm, u_um });
        let id = at
            .get(&Role::Id)
            .map_or_else(String::new, |i| r.fields[*i].clone());
        if !id.is_empty() {
            if let Some(first) = id_lines.get(&id) {
                return Err(format!(
                    "line {line}: the id '{id}' is also on line {first} (each pose needs an id of its own)"
                ));
            }
            id_lines.insert(id.clone(), line);
        }
        ids.push(id);
    }
    if rows.len() < 2 {
        return Err(format!("{} data rows: at least 2 are needed", rows.len()));
    }
    Ok(Parsed {
        rows,
        ids,
        ignored_columns,
    })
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
/// "Calibration"), a CSV relative to the review file, how it is read, how it is calibrated,
/// and the held-out poses to validate against.
#[derive(Debug, Clone, PartialEq)]
pub struct ReviewCalibration {
    /// The CSV, resolved against the review file's folder.
    pub measurements: std::path::PathBuf,
    /// Its column names and units.
    pub layout: Layout,
    /// Register the measuring frame, the outlier rule, the prior.
    pub settings: super::Settings,
    /// Held-out measurements (the same layout), resolved like `measurements`.
    pub validate: Option<std::path::PathBuf>,
    /// The file as read when the review was read; shared (copies of the document, such as
    /// the app's undo steps, hold one).
    pub data: std::sync::Arc<Parsed>,
    /// The held-out file as read.
    pub held: Option<std::sync::Arc<Parsed>>,
}

/// Which file of a `[calibration]` table could not be read, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError {
    /// `"measurements"` or `"validate"`.
    pub key: &'static str,
    pub message: String,
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl ReviewCalibration {
    /// Reads and checks a measurements file (and the held-out one) by `layout`; the message
    /// names the file, the line and the column.
    pub fn read(
        path: &std::path::Path,
        layout: Layout,
        settings: super::Settings,
        validate: Option<&std::path::Path>,
    ) -> Result<Self, ReadError> {
        let parse = |key: &'static str, path: &std::path::Path| {
            read_file(path)
                .and_then(|text| parse_measurements(&text, &layout))
                .map_err(|e| ReadError {
                    key,
                    message: format!("{}: {e}", path.display()),
                })
        };
        let data = parse("measurements", path)?;
        let held = validate.map(|v| parse("validate", v)).transpose()?;
        Ok(Self {
            measurements: path.to_path_buf(),
            settings,
            validate: validate.map(std::path::Path::to_path_buf),
            held: held.map(std::sync::Arc::new),
            layout,
            data: std::sync::Arc::new(data),
        })
    }

    /// The measured rows.
    pub fn rows(&self) -> &[Measurement] {
        &self.data.rows
    }

    /// The held-out rows.
    pub fn held_rows(&self) -> Option<&[Measurement]> {
        self.held.as_ref().map(|h| h.rows.as_slice())
    }

    /// The label of row `row` (from 1): the file's id, else "".
    pub fn id(&self, row: usize) -> &str {
        row.checked_sub(1)
            .and_then(|i| self.data.ids.get(i))
            .map_or("", String::as_str)
    }
}

/// What a file's header looks like to the column mapping (shown before loading a foreign
/// file): the delimiter's columns, and the first few rows as text.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Preview {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// The header and the first `n` data rows of a measurements file, read by the one
/// delimited reader ([`crate::delimited::read_head`]: later rows are not read, so a file
/// with a bad row further down still previews; one it refuses previews as nothing, and
/// loading it says why).
pub fn preview(text: &str, n: usize) -> Preview {
    match crate::delimited::read_head(text, n) {
        Ok(t) => Preview {
            columns: t.header,
            rows: t.rows.into_iter().take(n).map(|r| r.fields).collect(),
        },
        Err(_) => Preview::default(),
    }
}

impl Layout {
    /// A layout for a foreign header: each role the contract names (the six, `id`, `u`)
    /// mapped to the column whose name best suggests it (`J1`/`phi1`/`axis1` …, `X`/`x_m` …,
    /// `point`/`name` …, `u`/`sigma`/`unc` …); roles with no likely column keep the
    /// contract's name. The user checks it before loading.
    pub fn guess(columns: &[String]) -> Self {
        let norm = |s: &str| -> String {
            s.to_lowercase()
                .chars()
                .filter(|c| c.is_ascii_alphanumeric())
                .collect()
        };
        let mut out = Layout::default();
        let mut taken: Vec<usize> = Vec::new();
        let mut take = |role: Role, good: &dyn Fn(&str) -> bool| {
            if let Some(i) =
                (0..columns.len()).find(|i| !taken.contains(i) && good(&norm(&columns[*i])))
            {
                taken.push(i);
                if columns[i] != role.column() {
                    out.columns.insert(role, columns[i].clone());
                }
            }
        };
        // The contract's own names first, so a partly foreign header keeps them.
        for role in Role::ALL {
            let own = norm(role.column());
            take(role, &|n| n == own);
        }
        for (role, k) in [(Role::Phi1, '1'), (Role::Phi2, '2'), (Role::Phi3, '3')] {
            take(role, &|n| {
                let stem = n.trim_end_matches("deg").trim_end_matches("rad");
                stem.ends_with(k)
                    && ["phi", "j", "joint", "axis", "motor", "a", "q", "theta"]
                        .iter()
                        .any(|p| stem.strip_suffix(k) == Some(*p))
            });
        }
        for (role, k) in [(Role::X, "x"), (Role::Y, "y"), (Role::Z, "z")] {
            take(role, &|n| {
                let stem = n
                    .trim_end_matches("mm")
                    .trim_end_matches('m')
                    .trim_end_matches("in");
                stem == k
                    || stem == format!("p{k}")
                    || stem == format!("pos{k}")
                    || stem == format!("meas{k}")
                    || stem == format!("measured{k}")
            });
        }
        take(Role::Id, &|n| {
            ["id", "point", "pointid", "name", "label", "pose"].contains(&n)
        });
        take(Role::U, &|n| {
            [
                "u",
                "uum",
                "sigma",
                "sigmaum",
                "unc",
                "uncertainty",
                "uncertaintyum",
                "std",
                "stdum",
            ]
            .contains(&n)
        });
        // Units from the chosen columns' names.
        let named = |role: Role| out.columns.get(&role).map(|s| s.to_lowercase());
        if let Some(x) = named(Role::X) {
            if x.ends_with("_m") || x.ends_with("[m]") || x.ends_with("(m)") {
                out.length_unit = LengthUnit::M;
            } else if x.ends_with("_in") || x.ends_with("[in]") || x.ends_with("(in)") {
                out.length_unit = LengthUnit::In;
            }
        }
        if let Some(a) = named(Role::Phi1)
            && (a.ends_with("rad") || a.ends_with("[rad]") || a.ends_with("(rad)"))
        {
            out.angle_unit = AngleUnit::Rad;
        }
        out
    }

    /// Whether a header of `columns` has the six columns this layout names.
    pub fn covers(&self, columns: &[String]) -> bool {
        Role::ALL[..6]
            .iter()
            .all(|r| columns.iter().any(|c| c == self.name(*r)))
    }

    /// `--columns`' text for this layout (roles in the contract's order).
    pub fn columns_arg(&self) -> String {
        (self.columns.iter())
            .map(|(r, n)| format!("{}={n}", r.key()))
            .collect::<Vec<_>>()
            .join(",")
    }
}

impl LengthUnit {
    /// The name [`LengthUnit::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mm => "mm",
            Self::M => "m",
            Self::In => "in",
        }
    }
}

impl AngleUnit {
    /// The name [`AngleUnit::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Self::Deg => "deg",
            Self::Rad => "rad",
        }
    }
}
