//! The root package's unit-level tests, through the public API (the library builds no
//! test binary of its own: one link of the GPU and UI stack for all the root's tests).

mod colormap {
    use fullcircle::scene::colormap::*;

    #[test]
    fn table_is_complete_and_ordered_in_lightness() {
        let t = viridis_table();
        assert_eq!(t.len(), 256);
        let lum = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        assert!(t.windows(2).all(|w| lum(w[1]) >= lum(w[0]) - 1e-3));
        assert_eq!(viridis(0.0), t[0]);
        assert_eq!(viridis(1.0), t[255]);
        assert_eq!(viridis(f32::NAN), t[0]);
    }

    #[test]
    fn the_diverging_map_is_light_in_the_middle_and_dark_at_both_ends() {
        let lum = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mid = diverging(0.5);
        assert!(mid.iter().all(|c| *c > 0.96));
        // Lightness falls monotonically away from the middle on both sides.
        for i in 0..50 {
            let (t0, t1) = (0.5 - i as f32 / 100.0, 0.5 - (i + 1) as f32 / 100.0);
            assert!(lum(diverging(t1)) <= lum(diverging(t0)) + 1e-6);
            assert!(lum(diverging(1.0 - t1)) <= lum(diverging(1.0 - t0)) + 1e-6);
        }
        // Blue below, red above.
        let (lo, hi) = (diverging(0.1), diverging(0.9));
        assert!(lo[2] > lo[0] && hi[0] > hi[2]);
    }
}

mod mesh {
    use fullcircle::analysis::workspace::GridSize;
    use fullcircle::render::mesh::*;
    use fullcircle::scene::FieldKind;
    use fullcircle::scene::RingField;
    use fullcircle::scene::colormap;

    /// The texture is the field sampled at the texel positions (bilinear in value, then
    /// colour-mapped), grey where a corner node is unreachable.
    #[test]
    fn field_texture_matches_the_field() {
        let (nr, nz) = (7, 5);
        let values: Vec<Option<f64>> = (0..nr * nz)
            .map(|n| {
                let (i, j) = (n / nz, n % nz);
                (n != 3 * nz + 2).then(|| ((i * i) as f64 * 0.7 + j as f64).sin() * 4.0 + 5.0)
            })
            .collect();
        let field = RingField::from_values(FieldKind::Source(0), GridSize { nr, nz }, values);
        let (w, h, bytes) = field_texture(&field);
        assert_eq!(
            (w as usize, h as usize),
            (
                (nr - 1) * FIELD_TEXELS_PER_CELL + 1,
                (nz - 1) * FIELD_TEXELS_PER_CELL + 1
            )
        );
        assert_eq!(bytes.len(), (w * h * 4) as usize);
        let mut grey = 0;
        for j in 0..h {
            for i in 0..w {
                let (u, v) = (i as f32 / (w - 1) as f32, j as f32 / (h - 1) as f32);
                let px = &bytes[((j * w + i) * 4) as usize..][..4];
                match field.normalised(u, v) {
                    Some(t) => {
                        let c = colormap::viridis(t).map(|x| x * 255.0);
                        for ch in 0..3 {
                            assert!(
                                (px[ch] as f32 - c[ch]).abs() <= 0.75,
                                "texel ({i}, {j}) channel {ch}: {} vs {}",
                                px[ch],
                                c[ch]
                            );
                        }
                        assert_eq!(px[3], 255);
                    }
                    None => {
                        assert_eq!(px[3], 153, "texel ({i}, {j}) is unreachable");
                        grey += 1;
                    }
                }
            }
        }
        // The unreachable node (3, 2) greys the four cells around it (a texel on a cell's
        // lower edge belongs to that cell).
        assert_eq!(grey, (2 * FIELD_TEXELS_PER_CELL).pow(2));
    }
}

mod jobs {
    use fullcircle::app::jobs::*;
    use std::sync::Arc;
    use std::sync::atomic::AtomicUsize;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    /// Polls until `what` holds for the updates gathered so far (at most 60 s).
    fn gather<S: PartialEq + Clone + Send + 'static, P: Send + 'static, R: Send + 'static>(
        job: &mut Job<S, P, R>,
        current: &S,
        what: impl Fn(&[Update<P, R>]) -> bool,
    ) -> Vec<Update<P, R>> {
        let t0 = Instant::now();
        let mut all = Vec::new();
        while !what(&all) {
            assert!(t0.elapsed() < Duration::from_secs(60), "timed out");
            all.extend(job.poll(current));
            std::thread::sleep(Duration::from_millis(1));
        }
        all
    }

    /// A task that reports 1, 2, 3 … until it is cancelled, then says how far it got.
    fn counting(ctx: &Ctx<u64, usize, usize>) -> Outcome<usize> {
        let mut n = 0;
        while !ctx.cancelled() {
            n += 1;
            ctx.progress(n);
            std::thread::sleep(Duration::from_millis(1));
            if n == 100_000 {
                return Outcome::Done(n);
            }
        }
        Outcome::Cancelled
    }

    #[test]
    fn progress_then_cancel_and_the_repaint_notice() {
        let notices = Arc::new(AtomicUsize::new(0));
        let mut job: Job<u64, usize, usize> = Job::new("test");
        let n = notices.clone();
        job.set_notify(Some(Arc::new(move || {
            n.fetch_add(1, Ordering::Relaxed);
        })));
        job.start(1, counting).unwrap();
        assert!(job.running());
        let seen = gather(&mut job, &1, |u| u.len() >= 3);
        assert!(matches!(
            seen[..3],
            [
                Update::Progress(1),
                Update::Progress(2),
                Update::Progress(3)
            ]
        ));
        assert!(job.cancel());
        assert!(!job.running());
        // The run stops and says so; no progress is reported after the cancel.
        let after = gather(&mut job, &1, |u| u.contains(&Update::Cancelled));
        assert!(
            after.iter().all(|u| !matches!(u, Update::Progress(_))),
            "{after:?}"
        );
        assert!(notices.load(Ordering::Relaxed) >= 4);
    }

    #[test]
    fn a_result_for_another_stamp_is_dropped_and_a_new_run_replaces_the_old() {
        let mut job: Job<u64, (), u64> = Job::new("test");
        // A run for revision 1 finishing after the design moved to revision 2.
        job.start(1, |_| Outcome::Done(10)).unwrap();
        let got = gather(&mut job, &2, |u| !u.is_empty());
        assert_eq!(got, vec![Update::Dropped]);
        assert_eq!(job.dropped, 1);
        // The same result for the current revision is applied.
        job.start(2, |_| Outcome::Done(20)).unwrap();
        assert_eq!(
            gather(&mut job, &2, |u| !u.is_empty()),
            vec![Update::Done(20)]
        );
        // A run replaced by a newer one: only the newer one's messages come through.
        let gate = Arc::new(AtomicBool::new(false));
        let g = gate.clone();
        job.start(2, move |ctx| {
            while !g.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(1));
            }
            ctx.progress(());
            Outcome::Done(30)
        })
        .unwrap();
        job.start(2, |_| Outcome::Done(40)).unwrap();
        gate.store(true, Ordering::Relaxed);
        let got = gather(&mut job, &2, |u| u.contains(&Update::Done(40)));
        assert_eq!(got, vec![Update::Done(40)]);
        std::thread::sleep(Duration::from_millis(50));
        assert!(
            job.poll(&2).is_empty(),
            "the replaced run's result came through"
        );
    }

    #[test]
    fn latest_request_wins_one_computation_at_a_time() {
        let running = Arc::new(AtomicUsize::new(0));
        let most = Arc::new(AtomicUsize::new(0));
        let done = Arc::new(AtomicUsize::new(0));
        let mut job: Job<u64, (), u64> = Job::new("test");
        for rev in 1..=5u64 {
            let (r, m, d) = (running.clone(), most.clone(), done.clone());
            job.request(rev, move |_| {
                let now = r.fetch_add(1, Ordering::SeqCst) + 1;
                m.fetch_max(now, Ordering::SeqCst);
                std::thread::sleep(Duration::from_millis(30));
                r.fetch_sub(1, Ordering::SeqCst);
                d.fetch_add(1, Ordering::SeqCst);
                Outcome::Done(rev * 100)
            });
        }
        let got = gather(&mut job, &5, |u| u.contains(&Update::Done(500)));
        // Revision 1 ran (and was dropped as stale); 2–4 were replaced before they started.
        assert!(got.contains(&Update::Dropped), "{got:?}");
        assert_eq!(done.load(Ordering::SeqCst), 2);
        assert_eq!(most.load(Ordering::SeqCst), 1, "two computations at once");
    }
}

mod history {
    use fullcircle::analysis::sensitivity::N_KINDS;
    use fullcircle::app::document::Document;
    use fullcircle::app::history::*;
    use fullcircle::design::Design;
    use fullcircle::scene::FieldKind;

    fn doc(s: f64) -> Document {
        let mut sigma = [1.0; N_KINDS];
        sigma[0] = s;
        Document {
            review: fullcircle::review::Review {
                name: "r".into(),
                design: fullcircle::review::DesignSource::Inline(Design::default()),
                sigma: Some(sigma),
                map: Some(FieldKind::Pose(
                    fullcircle::analysis::sensitivity::PoseField::Alpha,
                )),
                ..Default::default()
            },
            shown: fullcircle::kinematics::forward(
                &Design::default(),
                fullcircle::kinematics::MotorAngles([95f64, 325.0, 65.0].map(f64::to_radians)),
            )
            .unwrap(),
        }
    }

    #[test]
    fn a_gesture_is_one_step_and_undo_redo_walk_the_steps() {
        let mut h = History::new(doc(1.0));
        // A drag: many frames mid-gesture, then released.
        for s in [1.1, 1.2, 1.3, 1.4] {
            assert!(!h.observe(&doc(s), false));
        }
        assert!(h.observe(&doc(1.4), true));
        assert_eq!(h.undo_len(), 1);
        assert_eq!(h.undo_label(), Some("tolerance change"));
        assert!(h.unsaved(&doc(1.4)));
        let back = h.undo(&doc(1.4)).unwrap();
        assert_eq!(back, doc(1.0));
        assert!(!h.unsaved(&back));
        assert_eq!(h.redo(&back).unwrap(), doc(1.4));
        // A new step after an undo clears the redo stack.
        let back = h.undo(&doc(1.4)).unwrap();
        assert!(h.observe(&doc(2.0), true));
        assert!(h.redo(&doc(2.0)).is_none());
        assert_eq!(back, doc(1.0));
        // Undo with an edit not yet recorded (mid-gesture) undoes that edit first.
        let mut h = History::new(doc(1.0));
        h.observe(&doc(2.0), true);
        assert!(!h.observe(&doc(3.0), false));
        assert_eq!(h.undo(&doc(3.0)).unwrap(), doc(2.0));
        assert_eq!(h.undo(&doc(2.0)).unwrap(), doc(1.0));
        // Saving mid-gesture records the edit, so it can still be undone.
        let mut h = History::new(doc(1.0));
        h.mark_saved(&doc(5.0));
        assert!(!h.unsaved(&doc(5.0)));
        assert_eq!(h.undo(&doc(5.0)).unwrap(), doc(1.0));
        // At least LIMIT steps are kept.
        let mut h = History::new(doc(0.0));
        for i in 1..=LIMIT + 10 {
            h.observe(&doc(i as f64), true);
        }
        assert_eq!(h.undo_len(), LIMIT);
    }
}

mod panels {
    use fullcircle::app::panels::percent;

    #[test]
    fn percentages_keep_two_significant_digits_below_ten() {
        assert_eq!(percent(1234.0), "1234 %");
        assert_eq!(percent(10.0), "10 %");
        assert_eq!(percent(9.6), "9.6 %");
        assert_eq!(percent(1.0), "1.0 %");
        assert_eq!(percent(0.1), "0.10 %");
        assert_eq!(percent(0.012), "0.012 %");
    }
}

mod task {
    use fullcircle::app::jobs::Outcome;
    use fullcircle::app::task::{AnyTask, Status, Task};
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::time::{Duration, Instant};

    fn follow_until(
        t: &mut Task<u64, (), u64>,
        key: u64,
        what: impl Fn(&Task<u64, (), u64>) -> bool,
    ) {
        let t0 = Instant::now();
        while !what(t) {
            assert!(
                t0.elapsed() < Duration::from_secs(60),
                "timed out: {:?}",
                t.status
            );
            t.follow(&key);
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    #[test]
    fn a_request_back_to_the_key_in_flight_runs_nothing_more() {
        // Key 1 computing, key 2 asked (waiting), then key 1 again (an undo while it
        // computes): key 1's run is the one wanted, and key 2's never starts.
        let runs = Arc::new(AtomicUsize::new(0));
        let gate = Arc::new(AtomicBool::new(false));
        let mut t: Task<u64, (), u64> = Task::new("probe", "the probe").keeping(4);
        let work = |n: u64| {
            let (runs, gate) = (runs.clone(), gate.clone());
            move |_: &fullcircle::app::jobs::Ctx<u64, (), u64>| {
                runs.fetch_add(1, Ordering::SeqCst);
                while !gate.load(Ordering::SeqCst) {
                    std::thread::sleep(Duration::from_millis(1));
                }
                Outcome::Done(n * 10)
            }
        };
        t.request(1, (), work(1));
        t.request(2, (), work(2));
        t.request(1, (), work(1));
        gate.store(true, Ordering::SeqCst);
        follow_until(&mut t, 1, |t| t.result_for(&1).is_some());
        assert_eq!(t.result_for(&1), Some(&10));
        std::thread::sleep(Duration::from_millis(100));
        t.follow(&1);
        assert!(!t.running());
        assert_eq!(runs.load(Ordering::SeqCst), 1, "one computation");
        assert_eq!(t.result_for(&2), None);
    }

    #[test]
    fn a_failure_stays_reported_while_the_next_request_runs() {
        // A run that panics with a request waiting: the next starts at once, and the
        // failure is still what the status bar reads until a run succeeds.
        let gate = Arc::new(AtomicBool::new(false));
        let mut t: Task<u64, (), u64> = Task::new("probe", "the probe");
        let g = gate.clone();
        t.request(1, (), move |_| {
            while !g.load(Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(1));
            }
            panic!("bad input")
        });
        let g = gate.clone();
        t.request(2, (), move |_| {
            while !g.load(Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(1));
            }
            std::thread::sleep(Duration::from_millis(200));
            Outcome::Done(20)
        });
        gate.store(true, Ordering::SeqCst);
        follow_until(&mut t, 2, |t| t.failure().is_some());
        assert_eq!(
            t.failure().as_deref(),
            Some("the probe: panicked: bad input")
        );
        assert!(t.running(), "the waiting request started: {:?}", t.status);
        follow_until(&mut t, 2, |t| t.status == Status::Done);
        assert_eq!(t.result_for(&2), Some(&20));
        assert_eq!(t.failure(), None);
    }
}

mod recompute {
    use fullcircle::app::derived::Analysis;
    use fullcircle::app::recompute::*;
    use fullcircle::design::Design;
    use std::sync::Arc;
    use std::time::{Duration, Instant};

    fn design(l1: f64) -> Design {
        let mut d = Design::default();
        d.chain12.active_length = l1;
        d
    }

    #[test]
    fn the_latest_request_wins_and_stale_results_are_dropped() {
        let mut r = analysis_task();
        for (rev, l1) in [(1, 321.0), (2, 322.0), (3, 323.0), (4, 324.0)] {
            r.request(rev, (), analysis(design(l1), Default::default()));
        }
        // A result for revision 2 arriving late is not the current one.
        r.inject(2, Arc::new(Analysis::new(&design(322.0))));
        let t0 = Instant::now();
        while !r.follow(&4) {
            assert!(t0.elapsed() < Duration::from_secs(120));
            std::thread::sleep(Duration::from_millis(2));
        }
        assert!(r.dropped >= 1, "the stale result was dropped");
        // The result is revision 4's design, computed here independently.
        let got = r.result_for(&4).unwrap().clone();
        let truth = Analysis::new(&design(324.0));
        assert_eq!(got.indices, truth.indices);
        assert_eq!(got.problem, truth.problem);
        // Nothing more for revision 4 is pending: the worker took the latest request, not
        // all four (requests 1–3 were replaced before or while it computed).
        std::thread::sleep(Duration::from_millis(200));
        assert!(!r.follow(&4));
        assert!(!r.running());
    }
}

mod worker {
    use fullcircle::analysis::allocation::Evaluation;
    use fullcircle::analysis::allocation::Problem;
    use fullcircle::analysis::allocation::ga::{self, GaResult, GaSettings};
    use fullcircle::analysis::sensitivity::KindGrid;
    use fullcircle::analysis::sensitivity::N_KINDS;
    use fullcircle::analysis::workspace::GridSize;
    use fullcircle::app::ga::{self as app_ga, GaTask};
    use fullcircle::app::task::Status;
    use fullcircle::design::Design;
    use std::sync::atomic::AtomicBool;
    use std::time::{Duration, Instant};

    fn problem() -> Problem {
        let d = Design::default();
        Problem::new(&d, &KindGrid::compute(&d, GridSize { nr: 15, nz: 9 }))
    }

    /// A result no GA run produces (σ = 0.123 everywhere).
    fn fake() -> GaResult {
        GaResult {
            best: Evaluation {
                sigma: [0.123; N_KINDS],
                cost: 1.0,
                max_sigma_alpha: 0.0,
                max_sigma_phi: 0.0,
                feasible: true,
            },
            convergence: vec![Some(1.0)],
        }
    }

    fn wait_done(w: &mut GaTask, rev: u64) {
        let t0 = Instant::now();
        while w.running() {
            assert!(t0.elapsed() < Duration::from_secs(120), "{:?}", w.status);
            std::thread::sleep(Duration::from_millis(2));
            w.follow(&rev);
        }
    }

    fn start(w: &mut GaTask, seed: u64, rev: u64) {
        let settings = app_ga::settings(seed);
        w.start(
            rev,
            app_ga::first(&settings),
            app_ga::work(problem(), settings),
        );
    }

    #[test]
    fn a_new_run_replaces_the_old() {
        let p = problem();
        let mut w = app_ga::task();
        // A first run, replaced at once: nothing of it may reach the second's state.
        start(&mut w, 1, 0);
        start(&mut w, 2, 0);
        wait_done(&mut w, 0);
        assert_eq!(w.status, Status::Done);
        // The result is run 2's: seed 2's GA, computed here independently.
        let settings = GaSettings {
            seed: 2,
            ..GaSettings::default()
        };
        let direct = ga::run(&p, &settings, &mut |_| {}, &AtomicBool::new(false)).unwrap();
        assert_eq!(
            w.result_for(&0).map(|r| r.best.sigma),
            Some(direct.best.sigma)
        );
        // One convergence point per generation of run 2 with a feasible best, in order.
        let expected: Vec<[f64; 2]> = (direct.convergence.iter().enumerate())
            .filter_map(|(g, c)| c.map(|c| [(g + 1) as f64, c]))
            .collect();
        assert_eq!(app_ga::convergence(&w), expected);
    }

    #[test]
    fn a_result_for_a_changed_design_is_kept_for_it_and_not_shown() {
        let mut w = app_ga::task();
        start(&mut w, 3, 4);
        // The run finished for design key 4, but the design is now at key 5: following
        // with 5 cancels the run and keeps its result under 4.
        w.inject(4, fake());
        w.follow(&5);
        assert_eq!(w.dropped, 1);
        assert_eq!(w.status, Status::Stale);
        assert!(w.result_for(&5).is_none());
        // Back at key 4 (an undo) it is the result: the check above is the key at work,
        // not a dropped message.
        assert_eq!(
            w.result_for(&4).map(|r| r.best.sigma),
            Some([0.123; N_KINDS])
        );
        let mut w = app_ga::task();
        start(&mut w, 3, 4);
        w.inject(4, fake());
        assert!(w.follow(&4));
        assert_eq!(w.dropped, 0);
        assert_eq!(
            w.result_for(&4).map(|r| r.best.sigma),
            Some([0.123; N_KINDS])
        );
    }
}

mod bench {
    use fullcircle::app::bench::figures;

    #[test]
    fn the_figures_are_the_median_of_one_second_windows_and_the_95th_percentile() {
        // 3 s: 50, 60 and 70 frames in the windows, evenly spread; one slow frame.
        let mut frames = Vec::new();
        for (w, n) in [(0, 50), (1, 60), (2, 70)] {
            for i in 0..n {
                let ms = if w == 1 && i == 0 {
                    100.0
                } else {
                    1000.0 / n as f64
                };
                frames.push((w as f64 + i as f64 / n as f64, ms));
            }
        }
        let f = figures(&frames, 3.0);
        assert_eq!(f.frames, 180);
        assert_eq!(f.fps_median, 60.0);
        // The nearest-rank 95th percentile of 180 frame times: the 171st smallest.
        let mut ms: Vec<f64> = frames.iter().map(|f| f.1).collect();
        ms.sort_by(f64::total_cmp);
        assert_eq!(f.frame_ms_p95, ms[170]);
        assert!((f.frame_ms_p95 - 20.0).abs() < 1e-12, "{}", f.frame_ms_p95);
        let line: serde_json::Value = serde_json::from_str(&f.json("an adapter")).unwrap();
        for key in ["frames", "seconds", "fps_median", "frame_ms_p95", "adapter"] {
            assert!(line.get(key).is_some(), "{key}");
        }
    }
}
