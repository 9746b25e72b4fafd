//! The core keeps its promises (docs: README "Layout"): it depends on no GPU or UI crate, no
//! string of it names a command-line flag (the CLI adds the flag), and no count is re-typed
//! as a literal outside the constant that defines it.

use std::path::{Path, PathBuf};

fn core_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The code of every source line of the core's library (comments dropped).
fn code_lines() -> Vec<(String, usize, String)> {
    let mut files = Vec::new();
    rust_files(&core_dir().join("src"), &mut files);
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for (i, line) in text.lines().enumerate() {
            let t = line.trim_start();
            if t.starts_with("//") {
                continue;
            }
            out.push((f.display().to_string(), i + 1, line.to_string()));
        }
    }
    out
}

#[test]
fn the_core_depends_on_no_gpu_or_ui_crate() {
    let manifest: toml::Table =
        toml::from_str(&std::fs::read_to_string(core_dir().join("Cargo.toml")).unwrap()).unwrap();
    let deps = manifest["dependencies"].as_table().unwrap();
    assert!(deps.len() > 5, "{deps:?}");
    for name in deps.keys() {
        for banned in ["wgpu", "egui", "eframe", "winit", "plotters", "image"] {
            assert!(!name.contains(banned), "the core depends on {name}");
        }
    }
}

#[test]
fn no_string_of_the_core_names_a_command_line_flag() {
    for (file, no, line) in code_lines() {
        // The text inside string literals on the line.
        let strings: Vec<&str> = line.split('"').skip(1).step_by(2).collect();
        for s in strings {
            let flag = s.match_indices("--").any(|(i, _)| {
                s[i + 2..]
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_lowercase())
            });
            assert!(!flag, "{file}:{no}: names a flag: {line}");
        }
    }
}

#[test]
fn no_count_is_retyped_as_a_literal() {
    // The counts: kinds (9), dimensions (9), sources (48, 33, 15), primitives (60).
    let patterns = [
        "; 9]", "..9)", "..9 ", "== 9 ", "== 48", "; 48]", "; 33]", "; 15]", "; 60]",
    ];
    for (file, no, line) in code_lines() {
        for p in patterns {
            assert!(
                !line.contains(p),
                "{file}:{no}: a count literal '{p}': {line}"
            );
        }
    }
}
