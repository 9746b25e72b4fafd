//! Review notes (docs/cli.md "Review mark-up"): a remark pinned to the model — to a part
//! (a point in the part's frame, docs/model.md §15: the pin moves with the part), a world
//! point or a task node —, with its author, status, time, and optionally the configuration
//! (a bookmark's name) and view it is about. `[[note]]` tables of the review file, read and
//! written by serde ([`NoteFile`]) and checked into [`Note`]s.

use crate::clearance::Solid;
use crate::design::Design;
use crate::kinematics::{Configuration, Vec3};
use crate::view::{CameraSpec, View, ViewPreset};
use serde::{Deserialize, Serialize};

/// Whether a note still asks for something.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NoteStatus {
    #[default]
    Open,
    Resolved,
}

impl NoteStatus {
    pub fn name(self) -> &'static str {
        match self {
            NoteStatus::Open => "open",
            NoteStatus::Resolved => "resolved",
        }
    }

    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "open" => Some(NoteStatus::Open),
            "resolved" => Some(NoteStatus::Resolved),
            _ => None,
        }
    }
}

/// Where a note is pinned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Anchor {
    /// A part and a point in its frame (mm): the pin moves with the part.
    Part { solid: Solid, at_mm: [f64; 3] },
    /// A point of the world (mm).
    Point { point_mm: [f64; 3] },
    /// A node of the task section, `(ρ, z)` in mm, at the configuration's θ0.
    Node { rho_mm: f64, z_mm: f64 },
}

/// A review note, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Note {
    /// Unique in the review; kept as written.
    pub id: String,
    pub text: String,
    pub author: String,
    pub status: NoteStatus,
    /// RFC 3339 (`2026-12-23T15:04:05Z`), as written.
    pub created: String,
    pub anchor: Anchor,
    /// The bookmark (a `[[configuration]]` name) the note is about.
    pub configuration: Option<String>,
    pub view: Option<View>,
}

impl Note {
    /// The pin's world point at `config` (mm): a part's point placed by the part's frame,
    /// a world point as it is, a node at `config`'s θ0.
    pub fn world_point(&self, design: &Design, config: &Configuration) -> Vec3 {
        match self.anchor {
            Anchor::Part { solid, at_mm } => {
                crate::mesh::frames::frame(design, config, solid).to_world(&Vec3::from(at_mm))
            }
            Anchor::Point { point_mm } => Vec3::from(point_mm),
            Anchor::Node { rho_mm, z_mm } => {
                let theta0 = config.pose.theta0;
                Vec3::new(rho_mm * theta0.cos(), rho_mm * theta0.sin(), z_mm)
            }
        }
    }

    /// The file's table of it.
    pub fn to_file(&self) -> NoteFile {
        let (part, at_mm, point_mm, node) = match self.anchor {
            Anchor::Part { solid, at_mm } => (Some(solid.id()), Some(at_mm), None, None),
            Anchor::Point { point_mm } => (None, None, Some(point_mm), None),
            Anchor::Node { rho_mm, z_mm } => (None, None, None, Some([rho_mm, z_mm])),
        };
        NoteFile {
            id: self.id.clone(),
            text: self.text.clone(),
            author: self.author.clone(),
            status: self.status.name().to_string(),
            created: self.created.clone(),
            part,
            at_mm,
            point_mm,
            node,
            configuration: self.configuration.clone(),
            view: self.view.map(|v| match v {
                View::Preset(p) => toml::Value::String(p.name().to_string()),
                View::Camera(c) => toml::Value::try_from(c).expect("a camera is a table"),
            }),
        }
    }
}

/// A `[[note]]` table as TOML has it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoteFile {
    pub id: String,
    #[serde(default)]
    pub text: String,
    #[serde(default)]
    pub author: String,
    #[serde(default = "open")]
    pub status: String,
    #[serde(default)]
    pub created: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub part: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_mm: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_mm: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub configuration: Option<String>,
    /// A preset's name, or a camera table (`[note.view]`: yaw_deg, pitch_deg, distance_mm,
    /// target_mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<toml::Value>,
}

fn open() -> String {
    "open".into()
}

/// Why a note is refused: the key (`note 'n1'.part`) and the message.
pub type NoteError = (String, String);

impl NoteFile {
    /// The note, each field checked; `bookmarks` are the review's configuration names.
    pub fn check(&self, bookmarks: &[&str]) -> Result<Note, NoteError> {
        let key = |field: &str| format!("note '{}'.{field}", self.id);
        let err = |field: &str, m: String| Err((key(field), m));
        if self.id.trim().is_empty() {
            return Err(("note.id".into(), "a note needs an id".into()));
        }
        if !is_note_id(&self.id) {
            return Err((
                "note.id".into(),
                format!(
                    "{:?}: an id is letters, digits, '.', '_' and '-' (it names the note in the report and the glTF)",
                    self.id
                ),
            ));
        }
        let status = NoteStatus::parse(&self.status).ok_or_else(|| {
            (
                key("status"),
                format!("'{}': expected open or resolved", self.status),
            )
        })?;
        if !self.created.is_empty() && !is_rfc3339(&self.created) {
            return err(
                "created",
                format!(
                    "'{}': expected an RFC 3339 time such as 2026-12-23T15:04:05Z",
                    self.created
                ),
            );
        }
        let finite = |field: &str, v: &[f64]| -> Result<(), NoteError> {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err((key(field), format!("{v:?}: every number must be finite")))
            }
        };
        let given = [
            self.part.is_some(),
            self.point_mm.is_some(),
            self.node.is_some(),
        ]
        .iter()
        .filter(|g| **g)
        .count();
        if given == 0 {
            return err(
                "part",
                "no anchor: give part (with at_mm), point_mm or node".into(),
            );
        }
        if given > 1 {
            return err(
                "part",
                "two anchors: give one of part (with at_mm), point_mm and node".into(),
            );
        }
        if self.at_mm.is_some() && self.part.is_none() {
            return err("at_mm", "a point in a part's frame needs its part".into());
        }
        let anchor = if let Some(p) = &self.part {
            let solid = Solid::from_id(p).ok_or_else(|| {
                (
                    key("part"),
                    format!(
                        "'{p}' is no part; the ids are {}",
                        Solid::ALL
                            .iter()
                            .map(Solid::id)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?;
            let at_mm = self.at_mm.unwrap_or_default();
            finite("at_mm", &at_mm)?;
            Anchor::Part { solid, at_mm }
        } else if let Some(p) = self.point_mm {
            finite("point_mm", &p)?;
            Anchor::Point { point_mm: p }
        } else {
            let [rho_mm, z_mm] = self.node.expect("one anchor");
            finite("node", &[rho_mm, z_mm])?;
            Anchor::Node { rho_mm, z_mm }
        };
        if let Some(c) = &self.configuration
            && !bookmarks.contains(&c.as_str())
        {
            return err("configuration", format!("'{c}' names no [[configuration]]"));
        }
        let view = match &self.view {
            None => None,
            Some(toml::Value::String(s)) => {
                Some(View::Preset(ViewPreset::parse(s).ok_or_else(|| {
                    (
                        key("view"),
                        format!("'{s}': expected iso, top, front or side"),
                    )
                })?))
            }
            Some(v @ toml::Value::Table(_)) => {
                let c: CameraSpec = v
                    .clone()
                    .try_into()
                    .map_err(|e: toml::de::Error| (key("view"), e.message().to_string()))?;
                c.check().map_err(|m| (key("view"), m))?;
                Some(View::Camera(c))
            }
            Some(other) => {
                return err(
                    "view",
                    format!(
                        "expected a preset's name or a camera table, found {}",
                        other.type_str()
                    ),
                );
            }
        };
        Ok(Note {
            id: self.id.clone(),
            text: self.text.clone(),
            author: self.author.clone(),
            status,
            created: self.created.clone(),
            anchor,
            configuration: self.configuration.clone(),
            view,
        })
    }
}

/// Whether `id` can be a note's: ASCII letters, digits, `.`, `_` and `-`, at most 64 (it
/// names the note's element in the report and its node in the glTF).
pub fn is_note_id(id: &str) -> bool {
    !id.is_empty()
        && id.len() <= 64
        && id
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b'-'))
}

/// Checks a review's notes: each note, and no id twice.
pub fn check_notes(files: &[NoteFile], bookmarks: &[&str]) -> Result<Vec<Note>, NoteError> {
    let mut out: Vec<Note> = Vec::with_capacity(files.len());
    for f in files {
        if out.iter().any(|n| n.id == f.id) {
            return Err((
                format!("note '{}'.id", f.id),
                "the id is given twice (a note's id is unique in the review)".into(),
            ));
        }
        out.push(f.check(bookmarks)?);
    }
    Ok(out)
}

/// Whether `t` is an RFC 3339 date-time: `YYYY-MM-DDTHH:MM:SS[.frac](Z|±HH:MM)`, each
/// field in its range (a leap second allowed).
pub fn is_rfc3339(t: &str) -> bool {
    let b = t.as_bytes();
    let digits = |r: std::ops::Range<usize>| -> Option<u32> {
        let s = t.get(r)?;
        if s.bytes().all(|c| c.is_ascii_digit()) {
            s.parse().ok()
        } else {
            None
        }
    };
    if b.len() < 20 || b[4] != b'-' || b[7] != b'-' || !matches!(b[10], b'T' | b't' | b' ') {
        return false;
    }
    if b[13] != b':' || b[16] != b':' {
        return false;
    }
    let (Some(y), Some(mo), Some(d), Some(h), Some(mi), Some(s)) = (
        digits(0..4),
        digits(5..7),
        digits(8..10),
        digits(11..13),
        digits(14..16),
        digits(17..19),
    ) else {
        return false;
    };
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let days = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    if !(1..=12).contains(&mo) || d < 1 || d > days[mo as usize - 1] || h > 23 || mi > 59 || s > 60
    {
        return false;
    }
    let mut i = 19;
    if b.get(i) == Some(&b'.') {
        i += 1;
        let start = i;
        while b.get(i).is_some_and(u8::is_ascii_digit) {
            i += 1;
        }
        if i == start {
            return false;
        }
    }
    match &t[i..] {
        "Z" | "z" => true,
        off if off.len() == 6 => {
            let o = off.as_bytes();
            matches!(o[0], b'+' | b'-')
                && o[3] == b':'
                && digits(i + 1..i + 3).is_some_and(|h| h <= 23)
                && digits(i + 4..i + 6).is_some_and(|m| m <= 59)
        }
        _ => false,
    }
}

/// The time now as RFC 3339 in UTC, to the second (`2026-12-23T15:04:05Z`).
pub fn now_rfc3339() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil from days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// The configuration a note is seen at: its bookmark's, else `shown`.
pub fn note_configuration(
    note: &Note,
    design: &Design,
    bookmarks: &[crate::review::NamedConfiguration],
    shown: &Configuration,
) -> Configuration {
    note.configuration
        .as_deref()
        .and_then(|name| bookmarks.iter().find(|b| b.name == name))
        .and_then(|b| b.solve(design).ok())
        .unwrap_or(*shown)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc3339_times_are_told_from_others() {
        for ok in [
            "2026-12-23T15:04:05Z",
            "2024-02-29T00:00:00.123+01:00",
            "1999-12-31t23:59:60z",
        ] {
            assert!(is_rfc3339(ok), "{ok}");
        }
        for bad in [
            "2026-12-23",
            "2026-13-01T00:00:00Z",
            "2025-02-29T00:00:00Z",
            "2026-12-23T24:00:00Z",
            "2026-12-23T15:04:05",
            "2026-12-23T15:04:05.Z",
            "2026-12-23T15:04:05+1:00",
        ] {
            assert!(!is_rfc3339(bad), "{bad}");
        }
        assert!(is_rfc3339(&now_rfc3339()), "{}", now_rfc3339());
    }
}
