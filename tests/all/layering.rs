//! The app's files import each other without a cycle. Every path a file names is an edge
//! to the module it names: `super::…`, `crate::app::…`, `self::…` and a child module's
//! name (`chrome::Chrome`, `pub use tab::Tab`); a path ending in an item a module defines
//! or re-exports (`super::FullCircleApp`, `crate::app::Tab`) is an edge to that module. A
//! module's declaring its own child modules (`mod chrome;`) is not an import.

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

/// The path a line names from byte `i` on (identifiers and `::`).
fn path_at(line: &str, i: usize) -> &str {
    let tail = &line[i..];
    let end = tail
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':'))
        .unwrap_or(tail.len());
    tail[..end].trim_end_matches(':')
}

/// The import graph of the modules below `root` (`crate_path`: how the crate names the
/// root, `crate::app`): module → the modules its code names.
fn graph_of(root: &Path, crate_path: &str) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut files = Vec::new();
    rust_files(root, &mut files);
    let mods: BTreeSet<Vec<String>> = files.iter().map(|f| module(root, f)).collect();
    let crate_prefix = format!("{crate_path}::");
    let mut edges = BTreeMap::new();
    for f in &files {
        let me = module(root, f);
        let text = std::fs::read_to_string(f).unwrap();
        let mut deps = BTreeSet::new();
        for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
            // Every path on the line: where it starts (the start of an identifier followed
            // by `::`, or `crate::app::`).
            let bytes = line.as_bytes();
            let mut i = 0;
            while i < line.len() {
                let at_start = (i == 0
                    || !(bytes[i - 1].is_ascii_alphanumeric()
                        || bytes[i - 1] == b'_'
                        || bytes[i - 1] == b':'))
                    && (bytes[i].is_ascii_alphabetic() || bytes[i] == b'_');
                if !at_start {
                    i += 1;
                    continue;
                }
                let path = path_at(line, i);
                i += path.len().max(1);
                if !path.contains("::") {
                    continue;
                }
                let (base, tail): (Vec<String>, &str) =
                    if let Some(t) = path.strip_prefix(crate_prefix.as_str()) {
                        (Vec::new(), t)
                    } else if path.starts_with("super::") {
                        // A file module's `super` is its parent.
                        let mut base = me.clone();
                        let mut tail = path;
                        while let Some(t) = tail.strip_prefix("super::") {
                            base.pop();
                            tail = t;
                        }
                        (base, tail)
                    } else if let Some(t) = path.strip_prefix("self::") {
                        (me.clone(), t)
                    } else {
                        // A child module named by its name.
                        let first = path.split("::").next().unwrap();
                        let mut child = me.clone();
                        child.push(first.to_string());
                        if !mods.contains(&child) {
                            continue;
                        }
                        (me.clone(), path)
                    };
                // The longest module path named; with none, the module the item is in.
                let segs: Vec<&str> = tail.split("::").filter(|s| !s.is_empty()).collect();
                let mut target = base.clone();
                for s in &segs {
                    let mut cand = target.clone();
                    cand.push(s.to_string());
                    if mods.contains(&cand) {
                        target = cand;
                    } else {
                        break;
                    }
                }
                // An edge to another module (a module's own items are no import).
                if target != me {
                    deps.insert(target);
                }
            }
        }
        edges.insert(me, deps);
    }
    edges
}

/// The app's import graph.
fn graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/app");
    graph_of(&root, "crate::app")
}

/// The first import cycle of a graph, if it has one ("a -> b -> a").
fn cycle(g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Option<String> {
    // Depth-first search for a back edge.
    fn visit(
        v: &Vec<String>,
        g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        path: &mut Vec<Vec<String>>,
    ) -> Option<String> {
        state.insert(v.clone(), 1);
        path.push(v.clone());
        let name = |p: &Vec<String>| {
            if p.is_empty() {
                "app".to_string()
            } else {
                p.join("::")
            }
        };
        for w in g.get(v).into_iter().flatten() {
            match state.get(w).copied().unwrap_or(0) {
                0 => {
                    if let Some(c) = visit(w, g, state, path) {
                        return Some(c);
                    }
                }
                1 => {
                    let start = path.iter().position(|p| p == w).unwrap();
                    let cycle: Vec<String> = path[start..].iter().map(name).collect();
                    return Some(format!("{} -> {}", cycle.join(" -> "), name(w)));
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(v.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in g.keys() {
        if !state.contains_key(v)
            && let Some(c) = visit(v, g, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

#[test]
fn the_app_files_import_each_other_without_a_cycle() {
    let g = graph();
    assert!(g.len() > 20, "{} modules", g.len());
    if let Some(c) = cycle(&g) {
        panic!("import cycle: {c}");
    }
    // The scanner sees edges (it would pass vacuously otherwise).
    let edges: usize = g.values().map(BTreeSet::len).sum();
    assert!(edges > 30, "{edges} edges");
}

#[test]
fn the_scanner_sees_a_cycle_through_an_item_of_a_parent() {
    // A planted tree: the parent defines `Tab` and names its child `chrome`; the child
    // uses `super::Tab`. Neither names the other as a module path, yet they form a cycle.
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    std::fs::create_dir_all(root.join("panels")).unwrap();
    let write = |p: &str, text: &str| std::fs::write(root.join(p), text).unwrap();
    write(
        "mod.rs",
        "pub mod chrome;\npub mod panels;\npub enum Tab { A }\npub fn f() { chrome::g() }\n",
    );
    write("chrome.rs", "use super::Tab;\npub fn g() {}\n");
    write("panels/mod.rs", "pub mod one;\n");
    write("panels/one.rs", "pub fn h(_: crate::app::chrome::X) {}\n");
    let g = graph_of(root, "crate::app");
    let c = cycle(&g).expect("the planted cycle is seen");
    assert!(c.contains("chrome"), "{c}");
    // A parent's re-exports are edges too: a child that takes an item through them closes
    // a cycle with the parent re-exporting the child's; naming the defining module breaks it.
    write(
        "mod.rs",
        "pub mod chrome;\npub mod panels;\npub mod tab;\npub use chrome::g;\npub use tab::Tab;\n",
    );
    write("tab.rs", "pub enum Tab { A }\n");
    write("chrome.rs", "use super::Tab;\npub fn g() {}\n");
    assert!(cycle(&graph_of(root, "crate::app")).is_some());
    write("chrome.rs", "use super::tab::Tab;\npub fn g() {}\n");
    assert_eq!(cycle(&graph_of(root, "crate::app")), None);
    // The edges are where they should be.
    let g = graph_of(root, "crate::app");
    let m = |s: &str| -> Vec<String> {
        s.split("::")
            .filter(|p| !p.is_empty())
            .map(String::from)
            .collect()
    };
    assert!(g[&m("chrome")].contains(&m("tab")));
    assert!(g[&m("")].contains(&m("tab")));
    assert!(g[&m("panels::one")].contains(&m("chrome")));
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
    // The UI thread asks the file job (app/io/) for every read and write: no other file
    // of the app touches the file system, but for the two named here, each off a frame:
    // the report's task reads its inputs and writes the report on its own thread, and the
    // start-up task (load.rs) reads the last session's review on disk.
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
        ("load.rs", "Review::read("),
    ];
    let mut seen_io = false;
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&f).unwrap();
        // The file job's own files (app/io/).
        if f.parent().is_some_and(|p| p.ends_with("io")) {
            seen_io |= text.contains("files::read_text(") && text.contains("write_atomic");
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

#[test]
fn no_app_or_state_type_has_more_than_twelve_fields() {
    // A type past a dozen fields holds more than one thing: split it (the state's are
    // its document, controls, derived values and tasks, each a type of its own).
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/app");
    let mut files = Vec::new();
    rust_files(&dir, &mut files);
    let mut seen = 0;
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let mut lines = text.lines();
        while let Some(line) = lines.next() {
            let Some(rest) = line.strip_prefix("pub struct ") else {
                continue;
            };
            if !line.trim_end().ends_with('{') {
                continue;
            }
            let name: String = rest.chars().take_while(|c| c.is_alphanumeric()).collect();
            // Fields: lines at one indent naming `name: Type` (docs and attributes aside).
            let mut fields = 0;
            for l in lines.by_ref() {
                if l == "}" {
                    break;
                }
                let t = l.strip_prefix("    ").unwrap_or("");
                let t = t.strip_prefix("pub(crate) ").unwrap_or(t);
                let t = t.strip_prefix("pub(super) ").unwrap_or(t);
                let t = t.strip_prefix("pub ").unwrap_or(t);
                if !t.starts_with(' ')
                    && let Some((field, _)) = t.split_once(": ")
                    && !field.is_empty()
                    && field.chars().all(|c| c.is_alphanumeric() || c == '_')
                {
                    fields += 1;
                }
            }
            seen += 1;
            assert!(fields <= 12, "{}: {name} has {fields} fields", f.display());
        }
    }
    assert!(seen > 20, "{seen} structs seen");
}
