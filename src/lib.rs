//! fullcircle: accuracy design of a 3-DOF parallel manipulator with full-circle rotation.
//!
//! Data flows one way: design → kinematics → error model → analysis → scene → render → app.

pub mod analysis;
pub mod app;
pub mod calibration;
pub mod design;
pub mod error_model;
pub mod files;
pub mod kinematics;
pub mod render;
pub mod report;
pub mod review;
pub mod scene;
