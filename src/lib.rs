//! fullcircle: accuracy design of a 3-DOF parallel manipulator with full-circle rotation.
//!
//! Data flows one way: the core crate `fullcircle-core` (design → kinematics → error model
//! → analysis → calibration → clearance → review, no GPU and no UI) → scene → render →
//! report → app and the command line. The core's modules are re-exported here under their
//! own names, so `fullcircle::design` is `fullcircle_core::design`.

pub use fullcircle_core::{
    analysis, assembly, calibration, clearance, delimited, design, error_model, field, generic,
    json, kinematics, mesh, notes, paths, review, view,
};

pub mod app;
pub mod files;
pub mod gltf;
pub mod render;
pub mod report;
pub mod scene;
