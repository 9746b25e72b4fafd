//! What the app's egui_kittest tests share: stepping the app until its workers are done,
//! and a file dropped on the window. (Each test module uses a part of it.)

use egui_kittest::Harness;
use fullcircle::app::FullCircleApp;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Steps the app (ticking its state, so workers' results are applied) until `what` holds;
/// fails after `limit_s` seconds with `status` (what the awaited worker says) in the message.
pub fn step_until(
    h: &mut Harness<'_, FullCircleApp>,
    limit_s: u64,
    what: impl Fn(&FullCircleApp) -> bool,
    status: impl Fn(&FullCircleApp) -> String,
) {
    let t0 = Instant::now();
    while !what(h.state()) {
        assert!(
            t0.elapsed() < Duration::from_secs(limit_s),
            "timed out: {}",
            status(h.state())
        );
        std::thread::sleep(Duration::from_millis(5));
        h.state_mut().state.tick(0.0);
        h.step();
    }
}

/// Lets the file job carry out what was asked (reads, writes) and draws the frames that
/// follow, as the app does once the job's repaint notice arrives.
pub fn files_done(h: &mut Harness<'_, FullCircleApp>) {
    h.state_mut().wait_files();
    h.run();
}

/// Every file below `dir` (recursively) whose extension is one of `extensions`.
pub fn source_files(dir: &Path, extensions: &[&str], out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            source_files(&p, extensions, out);
        } else if p
            .extension()
            .is_some_and(|e| extensions.iter().any(|x| e == *x))
        {
            out.push(p);
        }
    }
}

/// A file dropped on the window.
#[derive(Debug)]
pub struct Dropped(pub PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// Saves what the app has as a review at `path` (as File ▸ Save does), reopens it, and checks
/// that the reopened document equals the saved one (the measurements' path read against the
/// review's folder, as every relative path is). Returns the reopened review.
pub fn reopens_equal(app: &FullCircleApp, path: &Path) -> fullcircle::review::Review {
    let saved = app.state.to_review_at(path, true);
    if let Err(e) = saved.validate() {
        panic!("the app would save a review it cannot reopen: {e}");
    }
    saved.write(path).unwrap();
    let text = std::fs::read_to_string(path).unwrap();
    let back = fullcircle::review::Review::read(path).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let mut expect = saved;
    if let Some(c) = &mut expect.calibration {
        c.measurements = path.parent().unwrap().join(&c.measurements);
    }
    assert_eq!(back, expect, "{text}");
    back
}

/// Bytes allocated and not yet freed by the current thread (a counting allocator over the
/// system's, for memory bounds measured in a test).
pub mod heap {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    struct Counting;

    thread_local! {
        static NET: Cell<isize> = const { Cell::new(0) };
    }

    // SAFETY: every call is forwarded to the system allocator unchanged; the thread-local
    // counter needs no allocation of its own (a const-initialised Cell).
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            let _ = NET.try_with(|n| n.set(n.get() + layout.size() as isize));
            // SAFETY: the caller's layout, forwarded.
            unsafe { System.alloc(layout) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            let _ = NET.try_with(|n| n.set(n.get() - layout.size() as isize));
            // SAFETY: `ptr` came from `alloc` with this layout.
            unsafe { System.dealloc(ptr, layout) }
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new: usize) -> *mut u8 {
            let _ = NET.try_with(|n| n.set(n.get() + new as isize - layout.size() as isize));
            // SAFETY: as `alloc` and `dealloc`.
            unsafe { System.realloc(ptr, layout, new) }
        }
    }

    #[global_allocator]
    static COUNTING: Counting = Counting;

    /// The current thread's net allocated bytes so far.
    pub fn net_bytes() -> isize {
        NET.with(Cell::get)
    }
}

/// A real browser for the report's tests: Debian's chromium-headless-shell (or chromium).
pub fn browser() -> String {
    ["chromium-headless-shell", "chromium"]
        .iter()
        .find_map(|b| {
            std::process::Command::new("which")
                .arg(b)
                .output()
                .ok()
                .filter(|o| o.status.success())
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        })
        .unwrap_or_else(|| {
            panic!(
                "no browser: install Debian's chromium-headless-shell (.ci/run does) to check the report"
            )
        })
}

/// The app on the default design with its review in `dir` (where save dialogs open).
pub fn app_in(dir: &Path) -> Harness<'static, FullCircleApp> {
    let mut app = FullCircleApp::new(fullcircle::design::Design::default(), None);
    app.state.review.path = dir.join("review.toml").display().to_string();
    let mut h = Harness::builder()
        .with_size(egui::vec2(1100.0, 800.0))
        .allow_missing_glyphs()
        .with_accessibility_check(false)
        .build_ui_state(|ui, app: &mut FullCircleApp| app.frame_ui(ui), app);
    h.run();
    h
}

/// File ▸ Export ▸ `item`, then Save in the dialog (its offered name, in the review's
/// folder), and one frame.
pub fn export_from_menu(h: &mut Harness<'_, FullCircleApp>, item: &str) {
    use egui_kittest::kittest::Queryable;
    h.get_by_label("File").click();
    h.run();
    // The File menu's Export submenu (the side panel has an Export tab too).
    h.get_all_by_label("Export").next().unwrap().hover();
    h.run();
    h.get_by_label(item).click();
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::Button, "Save")
        .click();
    h.step();
}
