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
