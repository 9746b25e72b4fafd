//! The desktop app (eframe with its wgpu renderer): the 3D viewport in the centre, the
//! panels on the left, a status bar below.

pub mod assembly;
pub mod bench;
pub mod calibration;
pub mod chrome;
pub mod commands;
pub mod compare;
pub mod derived;
pub mod dialog;
pub mod document;
pub mod full_circle_app;
pub mod ga;
pub mod history;
pub mod io;
pub mod jobs;
pub mod load;
pub mod measure;
pub mod meshes;
pub mod montecarlo;
pub mod opening;
pub mod optimise;
pub mod panels;
pub mod pending;
pub mod pick;
pub mod recompute;
pub mod report;
pub mod state;
pub mod sweep;
pub mod tab;
pub mod task;
pub mod view_tools;
pub mod viewport;

pub use full_circle_app::{FullCircleApp, run, style};
pub use pending::Pending;
pub use tab::Tab;
