//! Paths of the documents (reviews, designs and the files they name): made absolute when a
//! document is read (the same document wherever it was read from), and relative to the
//! folder it is written to.

use std::path::{Path, PathBuf};

/// `path` taken from `base` (as it is when absolute).
pub fn relative_to(base: &Path, path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base.join(p)
    }
}

/// `path` as a document read from `base` names it, made absolute (the form a read
/// document holds its paths in).
pub fn resolved(base: &Path, path: &str) -> String {
    absolute(&relative_to(base, path)).display().to_string()
}

/// An absolute `path` made relative to `folder`, where a document is written; a relative
/// one (a document built by hand) is already relative to the file and stays as it is.
pub fn relative_for(folder: &Path, path: &str) -> String {
    if Path::new(path).is_absolute() {
        relative_from(folder, Path::new(path))
    } else {
        path.to_string()
    }
}

/// `path` made absolute against the working directory, `.` and `..` resolved lexically
/// (no link is followed): the form every path of a read review takes, so a review is the
/// same document wherever it was read from.
pub fn absolute(path: &Path) -> PathBuf {
    let joined = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|d| d.join(path))
            .unwrap_or_else(|_| path.to_path_buf())
    };
    let mut out = PathBuf::new();
    for c in joined.components() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                if !out.pop() {
                    out.push(c);
                }
            }
            other => out.push(other),
        }
    }
    out
}

/// A folder made absolute with its links followed (lexically where it does not exist).
pub fn real_folder(folder: &Path) -> PathBuf {
    std::fs::canonicalize(folder).unwrap_or_else(|_| absolute(folder))
}

/// `path` as a file in `folder` refers to it: relative (with `..` where it climbs), or as
/// it is where the two share no root.
pub fn relative_from(folder: &Path, path: &Path) -> String {
    // Both with their links followed (a folder reached through a link, `/tmp` on some
    // systems), so the relative path is the short one the file system agrees with.
    let path = absolute(path);
    let path = match (path.parent(), path.file_name()) {
        (Some(p), Some(n)) => real_folder(p).join(n),
        _ => path,
    };
    let folder = real_folder(folder);
    let a: Vec<_> = folder.components().collect();
    let b: Vec<_> = path.components().collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    if common == 0 {
        return path.display().to_string();
    }
    let mut rel = PathBuf::new();
    for _ in common..a.len() {
        rel.push("..");
    }
    for c in &b[common..] {
        rel.push(c);
    }
    rel.display().to_string()
}

/// The folder a review written at `target` refers from.
pub fn folder_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}
