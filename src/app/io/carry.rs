//! One request carried out on the file job's thread: the read and its parsing, or the
//! atomic write.

use super::request::{Done, EXISTS, Loaded, Op, Read, Wrote};
use crate::design::Design;
use crate::review::{self, FileKind, Review, ReviewCalibration};
use std::path::{Path, PathBuf};

/// One request, on the worker.
pub(super) fn carry_out(op: Op) -> Done {
    match op {
        Op::Read(path, what) => {
            let what = match what {
                Read::Dropped { .. } if is_measurements(&path) => Read::Measurements {
                    layout: None,
                    validate: None,
                },
                Read::Dropped {
                    to_compare: true, ..
                } => Read::Compare,
                Read::Dropped { .. } => Read::Open,
                other => other,
            };
            let result = read(&path, what.clone());
            // The meshes' drawables are made here, not in the window's first frame.
            if let Ok(loaded) = &result {
                prepare_drawables(loaded);
            }
            Done::Read { path, what, result }
        }
        Op::Write(path, what, bytes) => {
            if let Wrote::Review { replace: false, .. } = what
                && std::fs::symlink_metadata(&path).is_ok()
            {
                return Done::Wrote {
                    path,
                    what,
                    result: Err(EXISTS.into()),
                };
            }
            // The error as the file system says it; the app words the message.
            let result = bytes()
                .and_then(|b| crate::files::write_atomic(&path, &b).map_err(|e| e.to_string()));
            Done::Wrote { path, what, result }
        }
    }
}

/// Makes the drawables of the meshes of the designs a read gave.
fn prepare_drawables(loaded: &Loaded) {
    let prepare = |d: &Design| {
        if let Some(l) = &d.meshes.loaded {
            l.prepare_drawables();
        }
    };
    match loaded {
        Loaded::Design(d) | Loaded::CompareDesign(d, _) => prepare(d),
        Loaded::Review(r) => {
            prepare(r.design.as_design());
            if let Some(c) = &r.compare {
                prepare(c.design.as_design());
            }
        }
        _ => {}
    }
}

/// Reads and parses a file for `what`; a refusal names the file (and line and field).
fn read(path: &Path, what: Read) -> Result<Loaded, String> {
    let shown = path.display().to_string();
    let text = || {
        crate::files::read_text(path, crate::files::INPUT_LIMIT)
            .map_err(|e| format!("'{shown}': {e}"))
    };
    match what {
        Read::Dropped { .. } => Err(format!("'{shown}': not told what it is")),
        Read::Describe { to_compare } => Ok(Loaded::Label(describe(path, to_compare))),
        Read::Review => match review::classify(&text()?) {
            Ok(FileKind::Review) => Review::read(path)
                .map(|r| Loaded::Review(Box::new(r)))
                .map_err(|e| e.to_string()),
            _ => Err(format!(
                "'{shown}' is not a review file (File ▸ Open takes designs and tolerance sets)"
            )),
        },
        Read::Measurements { layout, validate } => measurements(path, layout, validate),
        Read::Preview(layout) => {
            let text = crate::calibration::io::read_file(path)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(Loaded::Foreign {
                preview: crate::calibration::io::preview(&text, 5),
                guess: layout,
                message: String::new(),
            })
        }
        Read::Machine => crate::files::read_text(path, crate::files::INPUT_LIMIT)
            .map_err(|e| e.to_string())
            .and_then(|t| crate::calibration::io::read_toml(&t))
            .map(|b| Loaded::Machine(Box::new(b)))
            .map_err(|e| format!("{shown}: {e}")),
        Read::EditorDesign => Design::from_file(path)
            .map(|d| Loaded::Design(Box::new(d)))
            .map_err(|e| e.to_string()),
        Read::Struts => {
            crate::assembly::StrutsFile::read(&crate::paths::absolute(path)).map(Loaded::Struts)
        }
        Read::Tolerances => crate::analysis::allocation::read_tolerances(path)
            .map(Loaded::Tolerances)
            .map_err(|e| e.to_string()),
        Read::Open => {
            let text = text()?;
            match review::classify(&text).map_err(|e| format!("'{shown}': {e}"))? {
                FileKind::Review => Review::read(path)
                    .map(|r| Loaded::Review(Box::new(r)))
                    .map_err(|e| e.to_string()),
                FileKind::Design => match Design::from_toml_at(&text, path) {
                    Ok(d) if !review::reaches_task_section(&d) => Err(format!(
                        "design file '{shown}': no node of its task section is reachable"
                    )),
                    Ok(d) => Ok(Loaded::Design(Box::new(d))),
                    Err(e) => Err(format!("design file '{shown}': {e}")),
                },
                FileKind::Tolerances => {
                    crate::analysis::allocation::parse_tolerances(&text, &shown)
                        .map(Loaded::Tolerances)
                        .map_err(|e| e.to_string())
                }
            }
        }
        Read::Compare => {
            let text = text()?;
            let (d, is_file) =
                match review::classify(&text).map_err(|e| format!("'{shown}': {e}"))? {
                    FileKind::Design => Design::from_toml_at(&text, path)
                        .map(|d| (d, true))
                        .map_err(|e| format!("design file '{shown}': {e}"))?,
                    FileKind::Review => Review::read(path)
                        .map(|r| (r.design.design(), false))
                        .map_err(|e| e.to_string())?,
                    FileKind::Tolerances => {
                        return Err(format!(
                            "'{shown}' is a tolerance set; compare with a design or a review"
                        ));
                    }
                };
            if review::reaches_task_section(&d) {
                Ok(Loaded::CompareDesign(Box::new(d), is_file))
            } else {
                Err(format!(
                    "design file '{shown}': no node of its task section is reachable"
                ))
            }
        }
    }
}

/// Whether a file is a measurements CSV (its first line is the calibration header).
fn is_measurements(path: &Path) -> bool {
    use std::io::Read as _;
    let by_name = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ["csv", "tsv", "txt"].contains(&e.to_ascii_lowercase().as_str()));
    let Ok(f) = std::fs::File::open(path) else {
        return false;
    };
    let mut head = Vec::new();
    let _ = f.take(4096).read_to_end(&mut head);
    // The header's lines only (a cut at the last line end, not inside a field).
    let head = String::from_utf8_lossy(&head);
    let head = head.rfind('\n').map_or(&head[..], |i| &head[..i]);
    let preview = crate::calibration::io::preview(head, 0);
    by_name || crate::calibration::io::Layout::default().covers(&preview.columns)
}

/// Reads a measurements file (and its held-out poses) by `layout`, or by its header: a
/// header that does not name the six columns is a [`Loaded::Foreign`] with its preview.
fn measurements(
    path: &Path,
    layout: Option<crate::calibration::io::Layout>,
    validate: Option<PathBuf>,
) -> Result<Loaded, String> {
    use crate::calibration::io::{self, Layout};
    let settings = crate::calibration::Settings::default();
    let read = |layout: Layout| {
        ReviewCalibration::read(path, layout, settings, validate.as_deref()).map_err(|e| e.message)
    };
    match layout {
        Some(l) => read(l).map(Loaded::Measurements),
        None => {
            let text = io::read_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let preview = io::preview(&text, 5);
            if Layout::default().covers(&preview.columns) {
                return read(Layout::default()).map(Loaded::Measurements);
            }
            let message = match io::parse_measurements(&text, &Layout::default()) {
                Err(e) => e,
                Ok(_) => String::new(),
            };
            let guess = Layout::guess(&preview.columns);
            Ok(Loaded::Foreign {
                preview,
                guess,
                message,
            })
        }
    }
}

/// A file's name and what it holds (or why it cannot be told).
fn file_kind(path: &Path) -> (String, Result<FileKind, String>) {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let kind = crate::files::read_text(path, crate::files::INPUT_LIMIT)
        .map_err(|e| e.to_string())
        .and_then(|t| review::classify(&t));
    (name, kind)
}

/// What dropping a file will do (onto the Compare panel: `to_compare`).
fn describe(path: &Path, to_compare: bool) -> String {
    if crate::mesh::load::is_mesh_path(path) {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        return format!("drop to give a part the mesh '{name}'");
    }
    if is_measurements(path) {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        return format!("drop to calibrate with the measurements '{name}'");
    }
    match (file_kind(path), to_compare) {
        ((name, Ok(FileKind::Design)), true) => {
            format!("drop to compare with the design '{name}'")
        }
        ((name, Ok(FileKind::Review)), true) => {
            format!("drop to compare with the design of the review '{name}'")
        }
        ((name, Ok(FileKind::Tolerances)), true) => {
            format!("'{name}' is a tolerance set, not a design")
        }
        ((name, Ok(FileKind::Review)), false) => format!("drop to open the review '{name}'"),
        ((name, Ok(FileKind::Design)), false) => format!("drop to use the design '{name}'"),
        ((name, Ok(FileKind::Tolerances)), false) => {
            format!("drop to use the tolerance set '{name}'")
        }
        ((name, Err(e)), _) => format!("'{name}' cannot be opened: {e}"),
    }
}
