//! The repository explains itself: every `docs/model.md §n` cited in the code exists as a
//! numbered section of `docs/model.md`, and nothing points outside the repository.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The Rust and WGSL files below `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    crate::common::source_files(dir, &["rs", "wgsl"], out);
}

/// The repository's root (the root package's folder).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Section numbers of `## N. Title` headings.
fn model_sections() -> BTreeSet<u32> {
    let text = std::fs::read_to_string(root().join("docs/model.md")).unwrap();
    text.lines()
        .filter_map(|l| l.strip_prefix("## "))
        .filter_map(|l| l.split_once(". "))
        .filter_map(|(n, _)| n.parse().ok())
        .collect()
}

/// Every `§n` (and `§n, §m`, `§n–§m` lists) after a `docs/model.md` citation on a line.
fn cited(line: &str) -> Vec<u32> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("docs/model.md") {
        rest = &rest[i + "docs/model.md".len()..];
        // The citation runs over "§1", "§1, §2", "§2 and §3" …
        let mut tail = rest;
        loop {
            let t = tail.trim_start_matches([' ', ',', '(']);
            let t = t.strip_prefix("and ").unwrap_or(t);
            let Some(t) = t.strip_prefix('§') else { break };
            let digits: String = t.chars().take_while(char::is_ascii_digit).collect();
            if digits.is_empty() {
                break;
            }
            out.push(digits.parse().unwrap());
            tail = &t[digits.len()..];
            // A sub-section such as §7.2 cites section 7.
            tail = tail.trim_start_matches(|c: char| c == '.' || c.is_ascii_digit());
        }
    }
    out
}

#[test]
fn every_cited_section_of_the_model_exists() {
    let sections = model_sections();
    for n in 1..=9 {
        assert!(
            sections.contains(&n),
            "docs/model.md has no '## {n}.' section"
        );
    }
    let mut files = Vec::new();
    for dir in ["src", "tests", "benches", "shaders", "crates"] {
        rust_files(&root().join(dir), &mut files);
    }
    let mut citations = 0;
    // This file names the patterns it looks for.
    files.retain(|f| !f.ends_with("tests/all/docs.rs"));
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (no, line) in text.lines().enumerate() {
            for n in cited(line) {
                citations += 1;
                assert!(
                    sections.contains(&n),
                    "{}:{}: cites docs/model.md §{n}, which does not exist",
                    f.display(),
                    no + 1
                );
            }
            // A bare "MODEL.md §n" would cite a file that is not in the repository.
            let bare = line.replace("docs/model.md", "");
            assert!(
                !bare.contains("MODEL.md") && !bare.contains("INTERFACE.md"),
                "{}:{}: cites a file outside the repository: {line}",
                f.display(),
                no + 1
            );
        }
    }
    assert!(citations > 30, "only {citations} citations found");
}

#[test]
fn the_citation_scanner_reads_lists() {
    assert_eq!(cited("see docs/model.md §1, §2 and §10."), vec![1, 2, 10]);
    assert_eq!(cited("(docs/model.md §7.2)"), vec![7]);
    assert_eq!(cited("no citation §3"), Vec::<u32>::new());
}

#[test]
fn nothing_points_outside_the_repository() {
    let mut files = Vec::new();
    for dir in [
        "src", "tests", "benches", "shaders", "assets", "docs", ".ci",
    ] {
        let d = root().join(dir);
        if d.is_dir() {
            rust_files(&d, &mut files);
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.extension()
                    .is_some_and(|x| x == "md" || x == "toml" || x == "csv")
                    || p.file_name().is_some_and(|n| n == "run")
                {
                    files.push(p);
                }
            }
        }
    }
    files.retain(|f| !f.ends_with("tests/all/docs.rs"));
    files.push(root().join("README.md"));
    files.push(root().join("Cargo.toml"));
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        // Spelled in pieces so that this file does not contain what it looks for.
        let shared = ["..", "shared"].join("/");
        let needles = [
            shared,
            format!("{}/{}", "shared", "MODEL"),
            format!("{}/{}", "shared", "INTERFACE"),
        ];
        for needle in &needles {
            assert!(
                !text.contains(needle.as_str()),
                "{} refers to '{needle}' outside the repository",
                f.display()
            );
        }
    }
}

/// vendor/egui-wgpu/PATCH.md ends with the diff from egui-wgpu 0.37.0 as published to the
/// vendored copy: every hunk's new side (context and added lines) is in the vendored file
/// at the line the hunk names, the hunks' line counts add up, and every file the vendored
/// copy differs in is named (the diff applied to the published package gives this copy).
#[test]
fn the_egui_wgpu_patch_is_the_diff_of_the_vendored_copy() {
    let vendor = root().join("vendor/egui-wgpu");
    let doc = std::fs::read_to_string(vendor.join("PATCH.md")).unwrap();
    let start = doc.find("```diff\n").expect("PATCH.md has a ```diff block") + 8;
    let end = start + doc[start..].find("```\n").unwrap();
    let diff = &doc[start..end];
    let mut files = Vec::new();
    let mut lines = diff.lines().peekable();
    let mut hunks = 0;
    while let Some(line) = lines.next() {
        if let Some(path) = line.strip_prefix("+++ b/") {
            files.push(path.to_string());
            continue;
        }
        let Some(header) = line.strip_prefix("@@ -") else {
            continue;
        };
        hunks += 1;
        let file = files.last().expect("a hunk after its file");
        let text = std::fs::read_to_string(vendor.join(file)).unwrap();
        let vendored: Vec<&str> = text.lines().collect();
        // "@@ -a,b +c,d @@"
        let (old, new) = header.split_once(" +").unwrap();
        let count = |s: &str| -> (usize, usize) {
            let s = s.split(' ').next().unwrap();
            let (at, n) = s.split_once(',').unwrap_or((s, "1"));
            (at.parse().unwrap(), n.parse().unwrap())
        };
        let (_, old_n) = count(old);
        let (new_at, new_n) = count(new);
        let (mut o, mut n) = (0, 0);
        while o < old_n || n < new_n {
            let l = lines.next().expect("the hunk's lines");
            match l.chars().next() {
                Some('-') => o += 1,
                Some('+') | Some(' ') | None => {
                    if !l.starts_with('+') {
                        o += 1;
                    }
                    let want = l.get(1..).unwrap_or("");
                    assert_eq!(
                        vendored[new_at - 1 + n],
                        want,
                        "{file}: line {} differs from the diff",
                        new_at + n
                    );
                    n += 1;
                }
                Some('\\') => {}
                Some(c) => panic!("{file}: unexpected diff line start {c:?}"),
            }
        }
    }
    assert!(hunks >= 3, "{hunks} hunks");
    files.sort();
    assert_eq!(
        files,
        [
            "Cargo.toml",
            "src/egui.wgsl",
            "src/renderer.rs",
            "src/winit.rs"
        ],
        "the files the patch changes"
    );
}
