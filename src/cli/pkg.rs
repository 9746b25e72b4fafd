//! What the Debian package ships beside the binary, generated from the same clap
//! definitions as the parser (docs/cli.md "Packaging"): the shell completions
//! (clap_complete) and the man pages (clap_mangen). The copies under `pkg/` are what
//! `cargo deb` packages; `tests/all/packaging.rs` fails when they are out of date.

use anyhow::{Context, Result, anyhow};
use clap::CommandFactory;
use std::path::Path;

/// The shells `fullcircle completions` writes a script for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Shell {
    Bash,
    Zsh,
    Fish,
}

/// The command as the man pages and completions describe it: the package's version without
/// the commit, so that the generated files change only when the interface does.
fn command() -> clap::Command {
    let mut cmd = crate::Cli::command().version(env!("CARGO_PKG_VERSION"));
    cmd.build();
    cmd
}

/// The completion script for `shell`.
pub fn completions(shell: Shell) -> String {
    let shell = match shell {
        Shell::Bash => clap_complete::Shell::Bash,
        Shell::Zsh => clap_complete::Shell::Zsh,
        Shell::Fish => clap_complete::Shell::Fish,
    };
    let mut cmd = command();
    let mut out = Vec::new();
    clap_complete::generate(shell, &mut cmd, "fullcircle", &mut out);
    String::from_utf8_lossy(&out).into_owned()
}

/// The man pages as (file name, roff): `fullcircle.1` first, then `fullcircle-SUB.1` for
/// each subcommand, in the order `--help` lists them.
pub fn man_pages() -> Result<Vec<(String, String)>> {
    let cmd = command();
    let render = |page: clap::Command| -> Result<String> {
        let mut out = Vec::new();
        clap_mangen::Man::new(page).render(&mut out)?;
        Ok(String::from_utf8_lossy(&out).into_owned())
    };
    let mut pages = vec![("fullcircle.1".to_string(), render(cmd.clone())?)];
    for sub in cmd.get_subcommands() {
        if sub.get_name() == "help" {
            continue;
        }
        let name = format!("fullcircle-{}", sub.get_name());
        let page = sub
            .clone()
            .name(name.clone())
            .version(env!("CARGO_PKG_VERSION"));
        pages.push((format!("{name}.1"), render(page)?));
    }
    Ok(pages)
}

/// `fullcircle man [--out DIR]`: the pages into DIR (each written atomically), else the main
/// page on stdout. Returns what to print.
pub fn man(out: Option<&Path>) -> Result<String> {
    let mut pages = man_pages()?;
    let Some(dir) = out else {
        return Ok(pages.swap_remove(0).1);
    };
    if !dir.is_dir() {
        return Err(anyhow!(
            "--out {}: not a folder (give an existing folder for the pages)",
            dir.display()
        ));
    }
    for (name, text) in &pages {
        let path = dir.join(name);
        fullcircle::files::write_atomic(&path, text.as_bytes())
            .with_context(|| format!("--out: writing {}", path.display()))?;
    }
    Ok(format!(
        "wrote {} man pages to {}\n",
        pages.len(),
        dir.display()
    ))
}
