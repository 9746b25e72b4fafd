//! The app in a real window: `--benchmark-ui` on an X server of the test's own (Xvfb), with
//! the window's real presentation path (the present thread egui-wgpu uses on a software
//! adapter, vendor/egui-wgpu/PATCH.md), for the Tolerances panel and the Compare view.
//! No figure is asserted (timings are the benchmark's to report, not a test's); what is
//! checked is that frames are drawn and presented, the JSON line is whole, and the app
//! exits by itself.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// An Xvfb server on a display it picks itself (`-displayfd`), killed on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Xvfb {
        let mut child = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1400x900x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| {
                panic!(
                    "this test needs Xvfb (Debian: apt-get install xvfb; .ci/run installs it): {e}"
                )
            });
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let n: u32 = line
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("Xvfb gave no display number: {line:?}"));
        Xvfb {
            child,
            display: format!(":{n}"),
        }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        self.child.kill().ok();
        self.child.wait().ok();
    }
}

/// Runs the benchmark for one counted second and returns its JSON line; fails if the app
/// does not exit by itself within two minutes (a debug build on a software rasteriser).
fn benchmark(extra: &[&str]) -> serde_json::Value {
    let x = Xvfb::start();
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_fullcircle"))
        .args(["--benchmark-ui", "--seconds", "1"])
        .args(extra)
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        // Where eframe would keep a session: the benchmark neither reads nor writes one.
        .env("HOME", dir.path())
        .env("XDG_DATA_HOME", dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().ok();
            panic!("the benchmark did not exit within two minutes");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{extra:?}: {stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 1, "one JSON line: {stdout}");
    serde_json::from_str(lines[0]).unwrap()
}

fn check(v: &serde_json::Value) {
    assert_eq!(v["seconds"], 1.0, "{v}");
    let frames = v["frames"].as_u64().unwrap();
    assert!(frames >= 3, "frames were drawn and presented: {v}");
    let fps = v["fps_median"].as_f64().unwrap();
    assert!(fps > 0.0 && fps.is_finite(), "{v}");
    let p95 = v["frame_ms_p95"].as_f64().unwrap();
    // A frame's time is positive and no longer than the counted second.
    assert!(p95 > 0.0 && p95 <= 1000.0, "{v}");
    assert!(!v["adapter"].as_str().unwrap().is_empty(), "{v}");
}

#[test]
fn the_ui_benchmark_draws_and_presents_frames_in_a_real_window() {
    check(&benchmark(&[]));
    // The Compare view: design B's ghost and the ratio map.
    check(&benchmark(&["--compare", "assets/default-design.toml"]));
}
