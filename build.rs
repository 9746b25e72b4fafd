//! Names the commit the binary is built from, for `fullcircle --version` (docs/cli.md
//! "Packaging"): `FULLCIRCLE_COMMIT` is git's short hash, with `+dirty` when tracked files
//! had uncommitted changes, or `unknown` outside a git checkout of this repository (a
//! source tarball, even one unpacked inside another repository).

use std::path::{Path, PathBuf};
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    // No optional locks: `git status` must not rewrite the index (and so rerun this).
    let out = Command::new("git")
        .arg("--no-optional-locks")
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let ours = git(&["rev-parse", "--show-toplevel"])
        .and_then(|top| Path::new(&top).canonicalize().ok())
        .is_some_and(|top| manifest.canonicalize().is_ok_and(|m| m == top));
    let commit = match git(&["rev-parse", "--short=12", "HEAD"]) {
        Some(hash) if ours && !hash.is_empty() => {
            // Tracked files changed (untracked ones, such as build outputs, do not count).
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            format!("{hash}{}", if dirty { "+dirty" } else { "" })
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=FULLCIRCLE_COMMIT={commit}");
    // Re-run when the commit changes (HEAD, HEAD's log, the branch, loose or packed) or the
    // sources do; only paths that exist (a missing one would re-run it on every build).
    let mut watch: Vec<String> = ["HEAD", "logs/HEAD", "packed-refs"]
        .iter()
        .filter_map(|p| git(&["rev-parse", "--git-path", p]))
        .collect();
    if let Some(head) = git(&["symbolic-ref", "-q", "HEAD"]) {
        watch.extend(git(&["rev-parse", "--git-path", &head]));
    }
    if ours {
        for path in watch.iter().filter(|p| Path::new(p).exists()) {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    for path in [
        "src",
        "crates/core/src",
        "Cargo.toml",
        "Cargo.lock",
        "vendor",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
}
