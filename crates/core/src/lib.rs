//! fullcircle-core: the mathematics and the documents of fullcircle, with no GPU and no UI.
//!
//! Data flows one way: design → kinematics → error model → analysis → calibration →
//! clearance (with the parts' meshes, `mesh`) → review. Nothing lower imports anything higher; the renderer, the scene, the
//! report, the app and the command line live in the `fullcircle` package above this crate.

pub mod analysis;
pub mod assembly;
pub mod calibration;
pub mod clearance;
pub mod delimited;
pub mod design;
pub mod error_model;
pub mod field;
pub mod files;
pub mod generic;
pub mod json;
pub mod kinematics;
pub mod mesh;
pub mod notes;
pub mod paths;
pub mod review;
pub mod view;
