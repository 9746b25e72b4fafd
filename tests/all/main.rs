//! The `fullcircle` package's integration tests, one test binary with a module per
//! capability (one link of the GPU and UI stack instead of one per file). The core's own
//! tests live in `crates/core/tests` and build without the GPU stack.

// Each module uses a part of what `common` offers.
#[allow(dead_code)]
mod common;

mod app_document;
mod app_editor;
mod app_meshes;
mod app_results;
mod app_state;
mod app_ui;
mod assembly_app;
mod assembly_cli;
mod calibration_app;
mod calibration_cli;
mod cli;
mod compare;
mod correlation_cli;
mod design_opt;
mod docs;
mod gltf;
mod headless;
mod layering;
mod measure_cut;
mod mechanism_cli;
mod meshes_drawn;
mod notes_app;
mod notes_cli;
mod packaging;
mod report;
mod report_assembly;
mod report_browser;
mod review;
mod tables_cli;
mod tolerance_app;
mod units;
mod window;
