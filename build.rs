//! Names the commit the binary is built from, for `fullcircle --version` (docs/cli.md
//! "Packaging"): `FULLCIRCLE_COMMIT` is git's short hash with `+dirty` when the tree had
//! changes, or `unknown` outside a git checkout (a source tarball).

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let commit = match git(&["rev-parse", "--short=12", "HEAD"]) {
        Some(hash) if !hash.is_empty() => {
            // Tracked files changed (untracked ones, such as build outputs, do not count).
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            format!("{hash}{}", if dirty { "+dirty" } else { "" })
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=FULLCIRCLE_COMMIT={commit}");
    // Re-run when the commit or the tree changes: HEAD, the branch it names, the index, and
    // the sources.
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        let dir = Path::new(&dir);
        println!("cargo:rerun-if-changed={}", dir.join("HEAD").display());
        println!("cargo:rerun-if-changed={}", dir.join("index").display());
        if let Some(head) = git(&["symbolic-ref", "-q", "HEAD"]) {
            println!("cargo:rerun-if-changed={}", dir.join(head).display());
        }
    }
    for path in [
        "src",
        "crates/core/src",
        "Cargo.toml",
        "Cargo.lock",
        "assets",
        "shaders",
        "vendor",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
}
