//! Opening files by what they hold (File ▸ Open…, drops, Compare with…): a review replaces
//! the document, a design or a tolerance set goes into it, and a design (or a review's) can
//! be design B of a comparison; what a hovering file will do, for the drop label.

use super::FullCircleApp;
use super::Tab;
use super::history::History;
use crate::design::Design;
use crate::review::{self, FileKind, Review};
use std::io::Read as _;
use std::path::Path;

impl FullCircleApp {
    /// Opens a file by what it holds: a review replaces the document; a design or a
    /// tolerance set goes into it (an undoable edit). A file that is refused changes
    /// nothing and the message names the file, line and field.
    pub fn open_path(&mut self, path: &Path) {
        let shown = path.display().to_string();
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                self.state.review.message = Some(format!("'{shown}': {e}"));
                return;
            }
        };
        let kind = match review::classify(&text) {
            Ok(k) => k,
            Err(e) => {
                self.state.review.message = Some(format!("'{shown}': {e}"));
                return;
            }
        };
        match kind {
            FileKind::Review => match Review::read(path) {
                Ok(r) => {
                    self.state.apply_review(&r, path);
                    self.chrome.history = History::new(self.state.document());
                    self.chrome.has_file = true;
                    self.remember(&shown);
                }
                Err(e) => self.state.review.message = Some(e.to_string()),
            },
            FileKind::Design => match Design::from_toml_str(&text) {
                Ok(d) if no_reachable_node(&d) => {
                    self.state.review.message = Some(format!(
                        "design file '{shown}': no node of its task section is reachable"
                    ));
                }
                Ok(d) => {
                    self.state
                        .set_design_source(crate::review::DesignSource::File {
                            path: super::document::absolute(path),
                            design: d,
                        });
                    self.state.review.message = Some(format!("opened design {shown}"));
                }
                Err(e) => self.state.review.message = Some(format!("design file '{shown}': {e}")),
            },
            FileKind::Tolerances => {
                match crate::analysis::allocation::parse_tolerances(&text, &shown) {
                    Ok(sigma) => {
                        self.state.set_sigma(sigma);
                        self.state.review.message = Some(format!("opened tolerance set {shown}"));
                    }
                    Err(e) => self.state.review.message = Some(e.to_string()),
                }
            }
        }
    }

    /// Opens `path` as design B of a comparison (an undoable edit): a design file, or a
    /// review's design. A file that is refused changes nothing; the Compare panel says why.
    pub fn compare_with(&mut self, path: &Path) {
        let shown = path.display().to_string();
        let result = std::fs::read_to_string(path)
            .map_err(|e| format!("'{shown}': {e}"))
            .and_then(|text| {
                // A design file is kept as B's file; a review's design goes in inline (the
                // review file is no design file to refer to).
                match review::classify(&text).map_err(|e| format!("'{shown}': {e}"))? {
                    FileKind::Design => Design::from_toml_str(&text)
                        .map(|d| (d, true))
                        .map_err(|e| format!("design file '{shown}': {e}")),
                    FileKind::Review => Review::read(path)
                        .map(|r| (r.design.design(), false))
                        .map_err(|e| e.to_string()),
                    FileKind::Tolerances => Err(format!(
                        "'{shown}' is a tolerance set; compare with a design or a review"
                    )),
                }
            })
            .and_then(|(d, is_file)| {
                if review::reaches_task_section(&d) {
                    Ok((d, is_file))
                } else {
                    Err(format!(
                        "design file '{shown}': no node of its task section is reachable"
                    ))
                }
            });
        match result {
            Ok((d, is_file)) => {
                self.state.review.compare_message = Some(format!("comparing with {shown}"));
                self.state.review.compare_path = shown;
                let file = is_file.then(|| super::document::absolute(path));
                self.state.set_compare(Some(super::compare::with(d, file)));
                self.tab = Tab::Compare;
            }
            Err(e) => self.state.review.compare_message = Some(e),
        }
    }
}

/// Whether a design reaches no node of an 11×7 grid of its task section (such a design is
/// refused, as the Design panel refuses it).
fn no_reachable_node(d: &Design) -> bool {
    !review::reaches_task_section(d)
}

/// Whether opening `path` replaces the document (a review) rather than editing it.
pub(super) fn opens_review(path: &Path) -> bool {
    file_kind(path).1 == Ok(FileKind::Review)
}

/// A file's name and what it holds (or why it cannot be told).
fn file_kind(path: &Path) -> (String, Result<FileKind, String>) {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let kind = std::fs::read_to_string(path)
        .map_err(|e| e.to_string())
        .and_then(|t| review::classify(&t));
    (name, kind)
}

/// What dropping a file will do.
pub fn drop_label(path: &Path) -> String {
    match file_kind(path) {
        (name, Ok(FileKind::Review)) => format!("drop to open the review '{name}'"),
        (name, Ok(FileKind::Design)) => format!("drop to use the design '{name}'"),
        (name, Ok(FileKind::Tolerances)) => format!("drop to use the tolerance set '{name}'"),
        (name, Err(e)) => format!("'{name}' cannot be opened: {e}"),
    }
}

/// What dropping a file on the Compare panel will do.
pub fn compare_drop_label(path: &Path) -> String {
    match file_kind(path) {
        (name, Ok(FileKind::Design)) => format!("drop to compare with the design '{name}'"),
        (name, Ok(FileKind::Review)) => {
            format!("drop to compare with the design of the review '{name}'")
        }
        (name, Ok(FileKind::Tolerances)) => format!("'{name}' is a tolerance set, not a design"),
        (name, Err(e)) => format!("'{name}' cannot be opened: {e}"),
    }
}

/// Whether a file is a measurements CSV (its first line is the calibration header).
pub fn is_measurements(path: &Path) -> bool {
    use std::io::BufRead;
    let Ok(f) = std::fs::File::open(path) else {
        return false;
    };
    let mut first = String::new();
    let _ = std::io::BufReader::new(f).take(4096).read_line(&mut first);
    first.trim().trim_start_matches('\u{feff}') == crate::calibration::io::HEADER
}

/// What dropping a measurements CSV will do.
pub fn measurements_drop_label(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    format!("drop to calibrate with the measurements '{name}'")
}
