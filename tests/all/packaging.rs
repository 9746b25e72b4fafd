//! The Debian package's pieces (docs/cli.md "Packaging"): the man pages and completions
//! kept under pkg/ are what the binary generates, the completions complete in bash,
//! `--version` names the commit, `fullcircle FILE` opens the app on a review or a design,
//! and the desktop entry, the icons and cargo-deb's assets are in place.
//!
//! `UPDATE_SNAPSHOTS=1` rewrites the generated files under pkg/.

use crate::cli::{bin, fails, run};
use crate::docs::root;
use std::collections::BTreeMap;
use std::path::Path;

fn stdout(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// The files of a folder, by name.
fn files_in(dir: &Path) -> BTreeMap<String, String> {
    std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(e.path()).unwrap())
        })
        .collect()
}

/// Compares what the binary generates with the copy under pkg/ (or rewrites the copy).
fn check_generated(dir: &Path, generated: &BTreeMap<String, String>) {
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(dir).unwrap();
        for name in files_in(dir).keys() {
            if !generated.contains_key(name) {
                std::fs::remove_file(dir.join(name)).unwrap();
            }
        }
        for (name, text) in generated {
            std::fs::write(dir.join(name), text).unwrap();
        }
        return;
    }
    let kept = files_in(dir);
    let (g, k): (Vec<_>, Vec<_>) = (generated.keys().collect(), kept.keys().collect());
    assert_eq!(
        g,
        k,
        "{}: the files differ from what the binary generates; run the tests with UPDATE_SNAPSHOTS=1",
        dir.display()
    );
    for (name, text) in generated {
        assert!(
            kept[name] == *text,
            "{}/{name} is out of date; run the tests with UPDATE_SNAPSHOTS=1",
            dir.display()
        );
    }
}

#[test]
fn the_man_pages_and_completions_under_pkg_are_up_to_date() {
    let tmp = tempfile::tempdir().unwrap();
    let out = stdout(&["man", "--out", tmp.path().to_str().unwrap()]);
    assert!(out.starts_with("wrote 18 man pages"), "{out}");
    let pages = files_in(tmp.path());
    check_generated(&root().join("pkg/man"), &pages);
    // fullcircle(1) and one page per subcommand that --help lists.
    let help = stdout(&["--help"]);
    let subcommands: Vec<&str> = help
        .split("Commands:")
        .nth(1)
        .unwrap()
        .split("Arguments:")
        .next()
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .filter(|s| *s != "help")
        .collect();
    assert!(subcommands.len() >= 15, "{subcommands:?}");
    for sub in &subcommands {
        let page = &pages[&format!("fullcircle-{sub}.1")];
        assert!(
            page.contains(&format!(".TH fullcircle-{sub} 1")),
            "{sub}: {page}"
        );
        // roff writes a hyphen as \-.
        let synopsis = format!("\\fBfullcircle {}\\fR", sub.replace('-', "\\-"));
        assert!(page.contains(&synopsis), "{sub}: no {synopsis}");
    }
    assert_eq!(pages.len(), subcommands.len() + 1);
    // The pages name the version, not the commit: they change with the interface only.
    assert!(pages["fullcircle.1"].contains(&format!(
        ".TH fullcircle 1  \"fullcircle {}\"",
        env!("CARGO_PKG_VERSION")
    )));
    let completions: BTreeMap<String, String> = [
        ("fullcircle.bash", "bash"),
        ("_fullcircle", "zsh"),
        ("fullcircle.fish", "fish"),
    ]
    .into_iter()
    .map(|(file, shell)| (file.to_string(), stdout(&["completions", shell])))
    .collect();
    assert!(completions["fullcircle.bash"].contains("complete -F _fullcircle"));
    assert!(completions["_fullcircle"].starts_with("#compdef fullcircle"));
    assert!(completions["fullcircle.fish"].contains("complete -c fullcircle"));
    check_generated(&root().join("pkg/completions"), &completions);
}

#[test]
fn man_prints_the_main_page_and_refuses_a_missing_folder() {
    let page = stdout(&["man"]);
    assert!(page.contains(".TH fullcircle 1"), "{page}");
    assert!(page.contains(".SH SYNOPSIS"));
    assert!(
        page.contains("errmap"),
        "the main page lists the subcommands"
    );
    fails(
        &["man", "--out", "/no/such/folder"],
        "--out /no/such/folder",
    );
    fails(&["completions", "tcsh"], "tcsh");
}

/// Runs bash's completion function of pkg/ on a command line, the cursor at its end.
fn bash_complete(words: &[&str]) -> Vec<String> {
    let script = root().join("pkg/completions/fullcircle.bash");
    let words_q: Vec<String> = words.iter().map(|w| format!("'{w}'")).collect();
    let line = words.join(" ");
    let program = format!(
        "source '{}'\nCOMP_WORDS=({})\nCOMP_CWORD={}\nCOMP_LINE='{line}'\nCOMP_POINT={}\n\
         _fullcircle fullcircle '{}' '{}'\nprintf '%s\\n' \"${{COMPREPLY[@]}}\"\n",
        script.display(),
        words_q.join(" "),
        words.len() - 1,
        line.len(),
        words[words.len() - 1],
        words[words.len() - 2],
    );
    let out = std::process::Command::new("bash")
        .args(["--norc", "--noprofile", "-c", &program])
        .output()
        .expect("bash runs");
    assert!(
        out.status.success(),
        "bash: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn the_bash_completions_complete_a_subcommand_and_its_flags() {
    assert_eq!(bash_complete(&["fullcircle", "err"]), ["errmap"]);
    let c = bash_complete(&["fullcircle", "co"]);
    assert!(
        c.contains(&"contributions".to_string()) && c.contains(&"completions".to_string()),
        "{c:?}"
    );
    assert_eq!(
        bash_complete(&["fullcircle", "assemble", "--str"]),
        ["--struts"]
    );
    assert_eq!(
        bash_complete(&["fullcircle", "completions", "z"]),
        ["zsh"],
        "the shells"
    );
}

#[test]
fn version_names_the_commit() {
    let v = stdout(&["--version"]);
    let v = v.trim();
    let rest = v
        .strip_prefix(&format!("fullcircle {} (", env!("CARGO_PKG_VERSION")))
        .and_then(|r| r.strip_suffix(')'))
        .unwrap_or_else(|| panic!("{v}"));
    let hash = rest.strip_suffix("+dirty").unwrap_or(rest);
    let head = std::process::Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(root())
        .output();
    match head {
        Ok(out) if out.status.success() => {
            let head = String::from_utf8_lossy(&out.stdout).trim().to_string();
            assert_eq!(hash, head, "{v}");
        }
        // Not a git checkout: the build could not name a commit either.
        _ => assert_eq!(hash, "unknown", "{v}"),
    }
}

#[test]
fn a_file_opens_the_app_as_its_review_or_its_design() {
    let tmp = tempfile::tempdir().unwrap();
    let design = root().join("assets/default-design.toml");
    let design = design.to_str().unwrap();
    let review = tmp.path().join("r.toml");
    std::fs::write(
        &review,
        format!("[review]\ndesign = \"{design}\"\nmap = \"phi\"\n"),
    )
    .unwrap();
    let review = review.to_str().unwrap();
    // FILE is --design FILE or --review FILE by what it holds: the same scene.
    let glb = |args: &[&str], name: &str| -> Vec<u8> {
        let out = tmp.path().join(name);
        let mut all = args.to_vec();
        all.extend(["--gltf", out.to_str().unwrap()]);
        let o = run(&all);
        assert!(
            o.status.success(),
            "{all:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read(out).unwrap()
    };
    assert_eq!(glb(&[design], "a.glb"), glb(&["--design", design], "b.glb"));
    assert_eq!(glb(&[review], "c.glb"), glb(&["--review", review], "d.glb"));
    // Without a display the app says so: FILE got as far as the window.
    let out = bin()
        .arg(design)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("no display"), "{err}");
    // Bad input: one line each.
    let tolerances = tmp.path().join("t.toml");
    std::fs::write(&tolerances, "[tolerance]\ndld12 = 4.0\n").unwrap();
    fails(&[tolerances.to_str().unwrap()], "a tolerance set");
    fails(&["no-such-file.toml"], "no such file, and not a subcommand");
    fails(&["errmpa", "--pose", "1,2,3"], "'errmpa': no such file");
    fails(&[design, "ik", "--pose", "0,0,0"], "takes no subcommand");
    fails(&[design, "man"], "takes no subcommand");
    fails(&[review, "--review", review], "--review is given too");
    let broken = tmp.path().join("broken.toml");
    std::fs::write(&broken, "[review\n").unwrap();
    fails(&[broken.to_str().unwrap()], "broken.toml");
}

#[test]
fn the_desktop_entry_icons_and_package_assets_are_in_place() {
    let entry = std::fs::read_to_string(root().join("pkg/fullcircle.desktop")).unwrap();
    let keys: BTreeMap<&str, &str> = entry
        .lines()
        .skip_while(|l| *l != "[Desktop Entry]")
        .filter_map(|l| l.split_once('='))
        .collect();
    assert_eq!(keys["Type"], "Application");
    assert_eq!(keys["Exec"], "fullcircle %f");
    assert_eq!(keys["Icon"], "fullcircle");
    assert_eq!(
        keys["MimeType"], "application/toml;",
        "it opens review and design files"
    );
    assert_eq!(keys["Name"], "fullcircle");
    assert!(!keys["GenericName"].is_empty() && !keys["Comment"].is_empty());
    let categories: Vec<&str> = keys["Categories"].split(';').collect();
    assert!(categories.contains(&"Science") && categories.contains(&"Engineering"));
    // desktop-file-validate, where it is installed (CI installs it).
    if let Ok(out) = std::process::Command::new("desktop-file-validate")
        .arg(root().join("pkg/fullcircle.desktop"))
        .output()
    {
        assert!(
            out.status.success() && out.stdout.is_empty(),
            "desktop-file-validate: {}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
    for size in [48, 128, 256] {
        let path = root().join(format!("pkg/icons/{size}x{size}/fullcircle.png"));
        let img = image::open(&path).unwrap().to_rgba8();
        assert_eq!(img.dimensions(), (size, size), "{}", path.display());
        // Drawn: transparent corners, an opaque, coloured middle.
        assert_eq!(img.get_pixel(0, 0)[3], 0);
        let colours: std::collections::BTreeSet<[u8; 4]> = img.pixels().map(|p| p.0).collect();
        assert!(colours.len() > 20, "{size}: {} colours", colours.len());
    }
    let svg = std::fs::read_to_string(root().join("pkg/icons/scalable/fullcircle.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("viewBox=\"0 0 256 256\""));
    // Every asset cargo-deb packages exists (the binary is built by cargo deb itself).
    let manifest: toml::Table =
        toml::from_str(&std::fs::read_to_string(root().join("Cargo.toml")).unwrap()).unwrap();
    let deb = &manifest["package"]["metadata"]["deb"];
    let assets = deb["assets"].as_array().unwrap();
    let mut dests = Vec::new();
    for asset in assets {
        let [src, dest, _mode] = asset.as_array().unwrap().as_slice() else {
            panic!("{asset:?}");
        };
        let (src, dest) = (src.as_str().unwrap(), dest.as_str().unwrap());
        dests.push(dest.to_string());
        if src.starts_with("target/") {
            continue;
        }
        match src.strip_suffix("*.1") {
            Some(dir) => assert!(files_in(&root().join(dir)).len() >= 16, "{src}"),
            None => assert!(root().join(src).is_file(), "{src}"),
        }
    }
    for want in [
        "usr/bin/",
        "usr/share/applications/",
        "usr/share/icons/hicolor/scalable/apps/",
        "usr/share/icons/hicolor/48x48/apps/",
        "usr/share/icons/hicolor/128x128/apps/",
        "usr/share/icons/hicolor/256x256/apps/",
        "usr/share/man/man1/",
        "usr/share/bash-completion/completions/fullcircle",
        "usr/share/zsh/vendor-completions/",
        "usr/share/fish/vendor_completions.d/",
    ] {
        assert!(dests.iter().any(|d| d == want), "{want}");
    }
    for key in ["license-file", "changelog"] {
        let file = deb[key].as_str().or_else(|| deb[key][0].as_str()).unwrap();
        assert!(root().join(file).is_file(), "{key}: {file}");
    }
}
