//! `fullcircle --benchmark-ui` (docs/cli.md "The UI benchmark"): the window at 1280×800
//! without vsync on the Tolerances panel (or the Compare view), the `dld12` slider swept back
//! and forth through its range by the same code path as a drag (one step a frame, the
//! gesture held, so no undo step is recorded), then one JSON line and exit.
//!
//! A frame's time is the wall time between the starts of consecutive frames: eframe
//! presents once a frame, after the frame's UI, so in the steady state this is the time
//! between presents. The first second (shader compilation, the first uploads) is not
//! counted.

use super::state::AppState;
use std::time::{Duration, Instant};

/// Steps of the sweep from one end of the slider's range to the other.
pub const STEPS: usize = 120;
/// The time at the start that is not counted.
pub const WARM_UP: Duration = Duration::from_secs(1);

/// A benchmark run.
#[derive(Debug)]
pub struct Bench {
    seconds: f64,
    start: Option<Instant>,
    last: Option<Instant>,
    /// Each counted frame's start (s since counting began) and its time (ms).
    frames: Vec<(f64, f64)>,
    step: usize,
    /// The figures were given (the window is closing).
    pub finished: bool,
}

/// What the benchmark prints.
#[derive(Debug, Clone, PartialEq)]
pub struct Figures {
    pub frames: usize,
    pub seconds: f64,
    pub fps_median: f64,
    pub frame_ms_p95: f64,
}

impl Bench {
    /// A run of `seconds` counted seconds.
    pub fn new(seconds: f64) -> Self {
        Self {
            seconds,
            start: None,
            last: None,
            frames: Vec::new(),
            step: 0,
            finished: false,
        }
    }

    /// At the start of a frame: records its time and moves the slider one step. Gives the
    /// figures once the time is up.
    pub fn frame(&mut self, state: &mut AppState) -> Option<Figures> {
        if self.finished {
            return None;
        }
        // The clock starts once what opening asked for is in (B's analyses, a review's
        // design, the files): the sweep is measured, not the start.
        let busy = state.tasks.files.busy() || state.comparing() || state.recomputing();
        if busy && self.start.is_none() {
            return None;
        }
        let now = Instant::now();
        let start = *self.start.get_or_insert(now);
        if let Some(last) = self.last.replace(now)
            && now.duration_since(start) > WARM_UP
        {
            let t = (now.duration_since(start) - WARM_UP).as_secs_f64();
            self.frames
                .push((t, now.duration_since(last).as_secs_f64() * 1e3));
        }
        self.sweep(state);
        let counted = now.duration_since(start).saturating_sub(WARM_UP);
        self.finished = counted.as_secs_f64() >= self.seconds;
        self.finished.then(|| figures(&self.frames, self.seconds))
    }

    /// One step of the `dld12` slider (log-spaced over its range, there and back), through
    /// the slider's own path: a new σ for the kind, [`AppState::set_sigma`].
    fn sweep(&mut self, state: &mut AppState) {
        let k = crate::error_model::sources::KINDS
            .iter()
            .position(|k| *k == "dld12")
            .unwrap_or(0);
        let (lo, hi) = (0.01f64, state.design().allocation.sigma_upper);
        let i = self.step % (2 * STEPS);
        let f = if i < STEPS { i } else { 2 * STEPS - i } as f64 / STEPS as f64;
        let mut sigma = state.sigma();
        sigma[k] = lo * (hi / lo).powf(f);
        state.set_sigma(sigma);
        self.step += 1;
    }
}

/// The figures of the counted frames: fps over one-second windows (the median), the 95th
/// percentile of the frame time.
pub fn figures(frames: &[(f64, f64)], seconds: f64) -> Figures {
    let windows = seconds.floor().max(1.0) as usize;
    let mut per_window = vec![0usize; windows];
    for (t, _) in frames {
        let w = *t as usize;
        if w < windows {
            per_window[w] += 1;
        }
    }
    let mut fps: Vec<f64> = per_window.iter().map(|&n| n as f64).collect();
    fps.sort_by(f64::total_cmp);
    let mut ms: Vec<f64> = frames.iter().map(|f| f.1).collect();
    ms.sort_by(f64::total_cmp);
    Figures {
        frames: frames.len(),
        seconds,
        fps_median: median(&fps),
        frame_ms_p95: percentile(&ms, 0.95),
    }
}

fn median(sorted: &[f64]) -> f64 {
    match sorted.len() {
        0 => 0.0,
        n if n % 2 == 1 => sorted[n / 2],
        n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

/// The nearest-rank percentile of sorted values.
fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = (p * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

impl Figures {
    /// The JSON line (docs/cli.md "The UI benchmark").
    pub fn json(&self, adapter: &str) -> String {
        serde_json::json!({
            "frames": self.frames,
            "seconds": self.seconds,
            "fps_median": self.fps_median,
            "frame_ms_p95": self.frame_ms_p95,
            "adapter": adapter,
            // How the frames reached the window: "softbuffer" (a software adapter on X11,
            // vendor/egui-wgpu/PATCH.md) or "swapchain".
            "present": if egui_wgpu::winit::software_present() { "softbuffer" } else { "swapchain" },
        })
        .to_string()
    }
}
