//! The app's files import each other without a cycle (every `super::…` and `crate::app::…`
//! path of a file is an edge to the module it names; a module's declaring its own child
//! modules is not an import).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The Rust files below `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    crate::common::source_files(dir, &["rs"], out);
}

/// The module path of a file below `root` (`state::calibration`; `mod.rs` is its folder).
fn module(root: &Path, f: &Path) -> Vec<String> {
    let rel = f.strip_prefix(root).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

/// The app's import graph: module → the modules its code names.
fn graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/app");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    let mods: BTreeSet<Vec<String>> = files.iter().map(|f| module(&root, f)).collect();
    let mut edges = BTreeMap::new();
    for f in &files {
        let me = module(&root, f);
        let text = std::fs::read_to_string(f).unwrap();
        let mut deps = BTreeSet::new();
        for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
            let mut rest = line;
            while let Some(i) = rest.find("super::").or_else(|| rest.find("crate::app::")) {
                let (base, tail) = if rest[i..].starts_with("crate::app::") {
                    (Vec::new(), &rest[i + "crate::app::".len()..])
                } else {
                    // A file module's `super` is its parent.
                    let mut base = me.clone();
                    let mut tail = &rest[i..];
                    while let Some(t) = tail.strip_prefix("super::") {
                        base.pop();
                        tail = t;
                    }
                    (base, tail)
                };
                // The longest module path named (at most two segments).
                let segs: Vec<&str> = tail
                    .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':'))
                    .next()
                    .unwrap_or("")
                    .split("::")
                    .take(2)
                    .collect();
                for k in (1..=segs.len()).rev() {
                    let mut cand = base.clone();
                    cand.extend(segs[..k].iter().map(|s| s.to_string()));
                    if mods.contains(&cand) && cand != me && !cand.starts_with(&me) {
                        deps.insert(cand);
                        break;
                    }
                }
                rest = &rest[i + 1..];
            }
        }
        edges.insert(me, deps);
    }
    edges
}

#[test]
fn the_app_files_import_each_other_without_a_cycle() {
    let g = graph();
    assert!(g.len() > 20, "{} modules", g.len());
    // Depth-first search for a back edge.
    fn visit(
        v: &Vec<String>,
        g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        path: &mut Vec<Vec<String>>,
    ) {
        state.insert(v.clone(), 1);
        path.push(v.clone());
        for w in &g[v] {
            match state.get(w).copied().unwrap_or(0) {
                0 => visit(w, g, state, path),
                1 => {
                    let start = path.iter().position(|p| p == w).unwrap();
                    let cycle: Vec<String> = path[start..].iter().map(|p| p.join("::")).collect();
                    panic!("import cycle: {} -> {}", cycle.join(" -> "), w.join("::"));
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(v.clone(), 2);
    }
    let mut state = BTreeMap::new();
    for v in g.keys() {
        if !state.contains_key(v) {
            visit(v, &g, &mut state, &mut Vec::new());
        }
    }
    // The scanner sees edges (it would pass vacuously otherwise).
    let edges: usize = g.values().map(BTreeSet::len).sum();
    assert!(edges > 30, "{edges} edges");
}

#[test]
fn no_panel_touches_a_file() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/app/panels");
    let mut files = Vec::new();
    rust_files(&dir, &mut files);
    assert!(files.len() >= 9);
    // File access, and the state's methods that read or write files (a panel pushes a
    // command instead).
    let banned = [
        "std::fs",
        "write_atomic",
        "from_file(",
        "read_to_string(",
        "save_tolerances(",
        "load_tolerances(",
        "save_design_file(",
        "load_design_file(",
        "save_draft_file(",
        "export_indices_csv(",
        "export_tolerances_csv(",
        "export_text(",
        "save_calibration(",
        "load_calibration(",
        "load_measurements(",
    ];
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for (no, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("//") {
                continue;
            }
            for b in banned {
                assert!(!line.contains(b), "{}:{}: {line}", f.display(), no + 1);
            }
        }
    }
}

#[test]
fn the_app_reads_and_writes_files_only_on_its_jobs() {
    // The UI thread asks the file job (app/io.rs) for every read and write: no other file
    // of the app touches the file system, but for the two named here, each off a frame:
    // the report's job reads its inputs and writes the report on its own thread, and the
    // session store reads the review on disk once, when the window opens.
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/app");
    let mut files = Vec::new();
    rust_files(&dir, &mut files);
    assert!(files.len() >= 30, "{} files", files.len());
    let banned = [
        "std::fs",
        "write_atomic",
        "write_png",
        "File::open",
        "from_file(",
        "read_to_string(",
        "read_tolerances(",
        "Review::read(",
        "ReviewCalibration::read(",
        "read_text(",
        "read_bytes(",
    ];
    let allowed = [
        ("report.rs", "std::fs"),
        ("report.rs", "write_atomic"),
        ("report.rs", "read_bytes("),
        ("chrome.rs", "Review::read("),
    ];
    let mut seen_io = false;
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&f).unwrap();
        if name == "io.rs" {
            seen_io = text.contains("files::read_text(") && text.contains("write_atomic");
            continue;
        }
        for (no, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("//") {
                continue;
            }
            for b in banned {
                let ok = allowed.contains(&(name.as_str(), b));
                assert!(
                    ok || !line.contains(b),
                    "{}:{}: {line}",
                    f.display(),
                    no + 1
                );
            }
        }
    }
    // The job itself does the reading and writing (the check would pass vacuously else).
    assert!(seen_io);
}

#[test]
fn the_root_sources_hold_no_unit_tests() {
    // The library and the binary build no test binary (Cargo.toml: test = false), so a
    // #[cfg(test)] module there would never run: the root's tests live in tests/all.
    let mut files = Vec::new();
    rust_files(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut files,
    );
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        assert!(!text.contains("#[cfg(test)]"), "{}", f.display());
    }
}
