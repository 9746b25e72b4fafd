//! The side panels, one file each, behind one small trait ([`Panel`], the egui_demo_lib
//! way): a panel has its tab, owns its UI-only state (its text boxes, a name being typed, a
//! seed), and its `ui` reads the document and the derived results (`&AppState`) and pushes
//! a [`Command`](super::commands::Command) for every change — an edit, a setting, a job, a
//! file read or written, a dialog — which the app applies once the panel is drawn
//! ([`crate::app::FullCircleApp::apply`], where undo records it).
//! Immediate mode, so it can be tested with egui_kittest without a window. [`all`] (tabs.rs)
//! registers them, in tab order: adding a panel is its file and one line there (and its
//! [`Tab`]).

mod allocation;
mod assembly;
mod calibration;
mod calibration_input;
pub mod compare;
mod configuration;
mod design;
mod export;
mod interference;
mod notes;
pub mod panel;
mod sensitivity;
pub mod tabs;
mod tolerance_analysis;
mod tolerances;

pub use allocation::allocation;
pub use calibration::calibration;
pub use compare::compare;
pub use configuration::configuration;
pub use design::design;
pub use export::export;
pub use interference::interference;
pub use panel::{AMBER, GREEN, Panel, PanelContext, RED, field_choices, percent};
pub use sensitivity::sensitivity;
pub use tabs::all;
pub use tolerance_analysis::shares_line;
pub use tolerances::tolerances;
