//! The app in a real window: `--benchmark-ui` on an X server of the test's own (Xvfb), with
//! the window's real presentation path (on a software adapter egui-wgpu presents on a
//! thread of its own through softbuffer, vendor/egui-wgpu/PATCH.md), for the Tolerances
//! panel and the Compare view. No figure is asserted (timings are the benchmark's to
//! report, not a test's); what is checked is that frames are drawn and presented, the JSON
//! line is whole, and the app exits by itself. And the pixels the server holds for the
//! window are the same whichever way the frames reached it (softbuffer or the swapchain),
//! also after the window is grown, and a frame softbuffer cannot send (no MIT-SHM, a very
//! large window) reaches the window through the swapchain.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// An Xvfb server on a display it picks itself (`-displayfd`), killed on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    /// With a 1400×900 screen.
    fn start() -> Xvfb {
        Xvfb::start_with("1400x900x24", &[])
    }

    /// With a screen of `screen` (`WxHxD`) and `extra` arguments.
    fn start_with(screen: &str, extra: &[&str]) -> Xvfb {
        let mut child = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                screen,
                "-nolisten",
                "tcp",
            ])
            .args(extra)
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

/// The app on the server `x`, with `home` as its home and data folder (where eframe would
/// keep a session) and `env` set.
fn app(x: &Xvfb, home: &std::path::Path, env: &[(&str, &str)]) -> Command {
    let mut app = Command::new(env!("CARGO_BIN_EXE_fullcircle"));
    app.env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env("HOME", home)
        .env("XDG_DATA_HOME", home)
        .envs(env.iter().copied());
    app
}

/// Runs the benchmark for one counted second and returns its JSON line; fails if the app
/// does not exit by itself within two minutes (a debug build on a software rasteriser).
fn benchmark(extra: &[&str]) -> serde_json::Value {
    benchmark_with(extra, &[])
}

/// [`benchmark`] with `env` set.
fn benchmark_with(extra: &[&str], env: &[(&str, &str)]) -> serde_json::Value {
    let x = Xvfb::start();
    let dir = tempfile::tempdir().unwrap();
    // The benchmark neither reads nor writes a session.
    let mut child = app(&x, dir.path(), env)
        .args(["--benchmark-ui", "--seconds", "1"])
        .args(extra)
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
    let adapter = v["adapter"].as_str().unwrap();
    assert!(!adapter.is_empty(), "{v}");
    // A software adapter's frames go through softbuffer on X11; others through the swapchain.
    let soft = adapter.contains("Cpu");
    assert_eq!(
        v["present"],
        if soft { "softbuffer" } else { "swapchain" },
        "{v}"
    );
}

#[test]
fn the_ui_benchmark_draws_and_presents_frames_in_a_real_window() {
    check(&benchmark(&[]));
    // The Compare view: design B's ghost and the ratio map.
    check(&benchmark(&["--compare", "assets/default-design.toml"]));
}

/// The size the window is grown to once it has first held still (the frame after a resize is
/// the last one before the app rests: it must reach the window too).
const GROWN: (u16, u16) = (1333, 777);

/// The corner of the window that growing it leaves where it was (the window opens at
/// 1280×800; a margin for its border).
const KEPT: (usize, usize) = (1290, 810);

/// Whether the part of the window that growing it uncovered, above the status bar, is drawn:
/// under 1 % of it black (what the X server leaves there until the app draws; the app's own
/// black is a little text at most).
fn uncovered_drawn(width: u16, height: u16, data: &[u8]) -> bool {
    let stride = data.len() / usize::from(height);
    let (mut area, mut black) = (0, 0);
    for y in 0..usize::from(height).saturating_sub(40) {
        for x in 0..usize::from(width) {
            if x < KEPT.0 && y < KEPT.1 {
                continue;
            }
            area += 1;
            let i = y * stride + 4 * x;
            if data[i..i + 3] == [0, 0, 0] {
                black += 1;
            }
        }
    }
    black * 100 < area
}

/// The number of distinct colours among BGRX `pixels`.
fn colours(pixels: &[u8]) -> usize {
    let colours: std::collections::HashSet<&[u8]> =
        pixels.chunks_exact(4).map(|p| &p[..3]).collect();
    colours.len()
}

/// The app at rest on the default design (no session) on an X server of its own, with
/// `env`, its window grown to [`GROWN`] once it has held still: the window's pixels as the
/// server holds them (BGRX rows), read back until two reads half a second apart agree (and,
/// once grown, until the uncovered part is drawn: a slow machine may take a while to redraw;
/// a frame that never reaches the window fails at the deadline).
fn window_pixels(env: &[(&str, &str)]) -> (u16, u16, Vec<u8>) {
    window_pixels_on(&Xvfb::start(), env, GROWN)
}

/// [`window_pixels`] on the server `x`, the window grown to `grown`.
fn window_pixels_on(x: &Xvfb, env: &[(&str, &str)], grown_to: (u16, u16)) -> (u16, u16, Vec<u8>) {
    use x11rb::connection::Connection as _;
    use x11rb::protocol::xproto::{ConfigureWindowAux, ConnectionExt as _, ImageFormat, MapState};
    let dir = tempfile::tempdir().unwrap();
    let child = app(x, dir.path(), env)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    struct Kill(Child);
    impl Drop for Kill {
        fn drop(&mut self) {
            self.0.kill().ok();
            self.0.wait().ok();
        }
    }
    let mut child = Kill(child);
    let (conn, screen) = x11rb::connect(Some(&x.display)).unwrap();
    let root = conn.setup().roots[screen].root;
    let deadline = Instant::now() + Duration::from_secs(120);
    let mut last: Option<(u16, u16, Vec<u8>)> = None;
    let mut grown = false;
    loop {
        assert!(
            child.0.try_wait().unwrap().is_none(),
            "the app exited before its window held still ({env:?})"
        );
        assert!(
            Instant::now() < deadline,
            "the window did not hold still{} within two minutes ({env:?})",
            if grown {
                ", grown and drawn where the growth uncovered it,"
            } else {
                ""
            }
        );
        std::thread::sleep(Duration::from_millis(500));
        // The app's window: the largest mapped child of the root (no window manager).
        let mut window = None;
        for w in conn.query_tree(root).unwrap().reply().unwrap().children {
            let viewable = conn
                .get_window_attributes(w)
                .unwrap()
                .reply()
                .is_ok_and(|a| a.map_state == MapState::VIEWABLE);
            let Ok(g) = conn.get_geometry(w).unwrap().reply() else {
                continue;
            };
            let area = u32::from(g.width) * u32::from(g.height);
            if viewable && window.is_none_or(|(_, _, _, a)| area > a) {
                window = Some((w, g.width, g.height, area));
            }
        }
        let Some((w, width, height, _)) = window else {
            continue;
        };
        let image = conn
            .get_image(ImageFormat::Z_PIXMAP, w, 0, 0, width, height, !0)
            .unwrap()
            .reply()
            .unwrap();
        let now = (width, height, image.data);
        // Drawn (not one colour) and holding still.
        let drawn = now.2.chunks_exact(4).any(|p| p[..3] != now.2[..3]);
        if drawn && last.as_ref() == Some(&now) {
            if grown {
                if (now.0, now.1) == grown_to && uncovered_drawn(now.0, now.1, &now.2) {
                    return now;
                }
                last = Some(now);
                continue;
            }
            let size = ConfigureWindowAux::new()
                .width(u32::from(grown_to.0))
                .height(u32::from(grown_to.1));
            conn.configure_window(w, &size).unwrap();
            conn.flush().unwrap();
            grown = true;
            last = None;
            continue;
        }
        last = Some(now);
    }
}

#[test]
fn the_window_shows_the_same_pixels_through_softbuffer_as_through_the_swapchain() {
    // The two ways are the ones compared (on a software adapter; others have only one).
    let v = benchmark_with(&[], &[]);
    if v["adapter"].as_str().unwrap().contains("Cpu") {
        assert_eq!(v["present"], "softbuffer", "{v}");
    }
    let v = benchmark_with(&[], &[("EGUI_WGPU_SOFTWARE_PRESENT", "0")]);
    assert_eq!(v["present"], "swapchain", "{v}");
    let (w, h, soft) = window_pixels(&[]);
    let (w2, h2, chain) = window_pixels(&[("EGUI_WGPU_SOFTWARE_PRESENT", "0")]);
    assert_eq!((w, h), (w2, h2), "the same window size");
    assert_eq!((w, h), GROWN, "the app's window, grown");
    // The status bar's last 40 rows show the frame's CPU time, which differs between runs.
    let rows = usize::from(h) - 40;
    let stride = soft.len() / usize::from(h);
    let differ = (0..rows * stride)
        .step_by(4)
        .filter(|&i| soft[i..i + 3] != chain[i..i + 3])
        .count();
    assert_eq!(
        differ, 0,
        "pixels that differ between the two ways ({w}×{h})"
    );
    // And the image is the app's: the side panel, the 3D view and the ring's colours.
    let n = colours(&soft[..rows * stride]);
    assert!(n > 500, "{n} colours");
    // The part of the window the growth uncovered was drawn (the X server leaves it black).
    assert!(
        uncovered_drawn(w, h, &soft),
        "black pixels right of the first frame's width"
    );
}

/// Without MIT-SHM softbuffer sends the image in one request, which a window this large
/// (17 MB) exceeds (the server takes 16 MiB at most): the window's frames go back to the
/// swapchain, and the grown window is drawn all over.
#[test]
fn a_frame_softbuffer_cannot_send_reaches_the_window_through_the_swapchain() {
    let x = Xvfb::start_with("2200x2100x24", &["-extension", "MIT-SHM"]);
    let (w, h, pixels) = window_pixels_on(&x, &[], (2100, 2050));
    assert_eq!((w, h), (2100, 2050));
    assert!(uncovered_drawn(w, h, &pixels));
    let n = colours(&pixels);
    assert!(n > 500, "{n} colours");
}
