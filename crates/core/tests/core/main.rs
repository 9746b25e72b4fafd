//! The core's integration tests, one test binary with a module per capability; they build
//! and run without the GPU and UI stack (`cargo test -p fullcircle-core`).

mod analysis;
mod assembly;
mod calibration;
mod clearance;
mod correlation;
mod error_model;
mod kinematics;
mod layering;
mod mechanisms;
mod meshes;
mod notes;
mod reading;
mod review;
mod review_roundtrip;
mod tolerance_analysis;
