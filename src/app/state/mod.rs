//! The app's state and its logic, independent of any UI: the configuration driven by motor
//! angles (FK) or by pose (IK) with the last valid pose kept, the nine tolerances and the
//! derived maps and readouts, the design and everything downstream of it.

mod app_state;
mod apply;
mod calibration;
mod compare;
mod config;
mod controls;
mod derive;
mod derived;
mod document;
mod editor;
mod files;
mod glyphs;
mod key;
mod notes;
mod runs;
mod tasks;
mod undo;

pub use crate::app::derived::Analysis;
pub use crate::scene::ring::RING_GRID;
pub use app_state::AppState;
pub use config::{ConfigState, ConfigStatus, DriveMode};
pub use controls::Controls;
pub use derived::Derived;
pub use editor::DesignEditor;
pub use glyphs::GlyphSettings;
pub use key::content_key;
pub use tasks::Tasks;
