//! The configuration on screen (code moved from state/mod.rs): driven by motor angles (FK)
//! or by pose (IK), the last valid configuration kept when an input has none.

use crate::analysis::workspace::GridSize;
use crate::design::Design;
use crate::kinematics::{self, Configuration, MotorAngles, Pose};

/// How the configuration is driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveMode {
    /// φ1, φ2, φ3 sliders, forward kinematics.
    Motors,
    /// θ0, ρ, z sliders, inverse kinematics.
    Pose,
}

/// The state of the current configuration.
#[derive(Debug, Clone, PartialEq)]
pub enum ConfigStatus {
    Ok,
    /// Reachable, with a β beyond its limit (per chain).
    BetaWarning([bool; 3]),
    /// The inputs have no configuration; the last valid one stays drawn.
    Unreachable(String),
}

/// The configuration panel's state.
#[derive(Debug, Clone)]
pub struct ConfigState {
    pub mode: DriveMode,
    /// Motor angles, degrees.
    pub motors_deg: [f64; 3],
    /// θ0 (deg), ρ (mm), z (mm).
    pub pose: [f64; 3],
    /// The last valid configuration (what is drawn).
    pub config: Configuration,
    pub status: ConfigStatus,
    /// Path parameter in [0, 1] and whether it plays.
    pub path_t: f64,
    pub playing: bool,
}

impl ConfigState {
    /// At the design's default pose ([`Pose::default_for`]).
    pub fn new(design: &Design) -> Self {
        let p = Pose::default_for(design);
        let pose = [p.theta0.to_degrees(), p.rho, p.z];
        let mut s = Self {
            mode: DriveMode::Motors,
            motors_deg: [0.0; 3],
            pose,
            config: kinematics::inverse(
                design,
                Pose {
                    theta0: pose[0].to_radians(),
                    rho: pose[1],
                    z: pose[2],
                },
            )
            .unwrap_or_else(|_| fallback_config(design)),
            status: ConfigStatus::Ok,
            path_t: 0.0,
            playing: false,
        };
        s.sync_inputs_from_config();
        s.update_status(design);
        s
    }

    fn sync_inputs_from_config(&mut self) {
        self.motors_deg = self.config.motors().0.map(f64::to_degrees);
        self.pose = [
            self.config.pose.theta0.to_degrees(),
            self.config.pose.rho,
            self.config.pose.z,
        ];
    }

    fn update_status(&mut self, design: &Design) {
        let ok = self.config.beta_ok(design);
        self.status = if ok.contains(&false) {
            ConfigStatus::BetaWarning(ok)
        } else {
            ConfigStatus::Ok
        };
    }

    fn accept(
        &mut self,
        design: &Design,
        result: Result<Configuration, kinematics::KinematicsError>,
    ) -> bool {
        match result {
            Ok(c) => {
                self.config = c;
                self.update_status(design);
                true
            }
            Err(e) => {
                self.status = ConfigStatus::Unreachable(e.to_string());
                false
            }
        }
    }

    /// Sets the motor angles (degrees) and solves FK; on failure the last valid
    /// configuration stays and the status says why. The pose inputs follow a success.
    pub fn set_motors(&mut self, design: &Design, deg: [f64; 3]) -> bool {
        self.motors_deg = deg;
        let ok = self.accept(
            design,
            kinematics::forward(design, MotorAngles(deg.map(f64::to_radians))),
        );
        if ok {
            self.pose = [
                self.config.pose.theta0.to_degrees(),
                self.config.pose.rho,
                self.config.pose.z,
            ];
        }
        ok
    }

    /// Shows `config` exactly as it is (undo, redo): the inputs follow it.
    pub fn show(&mut self, design: &Design, config: Configuration) {
        self.config = config;
        self.sync_inputs_from_config();
        self.update_status(design);
    }

    /// Sets θ0 (deg), ρ, z and solves IK; the motor inputs follow a success.
    pub fn set_pose(&mut self, design: &Design, pose: [f64; 3]) -> bool {
        self.pose = pose;
        let p = Pose {
            theta0: kinematics::wrap_2pi(pose[0].to_radians()),
            rho: pose[1],
            z: pose[2],
        };
        let ok = self.accept(design, kinematics::inverse(design, p));
        if ok {
            self.motors_deg = self.config.motors().0.map(f64::to_degrees);
        }
        ok
    }

    /// The point of the play path at `t ∈ [0, 1]` ([`crate::analysis::workspace::play_path`]).
    pub fn path_point(design: &Design, t: f64) -> [f64; 3] {
        crate::analysis::workspace::play_path(design, t)
    }

    /// Moves to path parameter `t`.
    pub fn set_path(&mut self, design: &Design, t: f64) {
        self.path_t = t.rem_euclid(1.0);
        self.set_pose(design, Self::path_point(design, self.path_t));
    }

    /// Re-solves the current inputs for a new design (keeps the pose where possible).
    pub fn redesign(&mut self, design: &Design) {
        if !self.set_pose(design, self.pose) {
            self.config = fallback_config(design);
            self.sync_inputs_from_config();
        }
    }
}

/// A configuration for a design whose default pose fails: the first reachable grid node.
fn fallback_config(design: &Design) -> Configuration {
    let g = crate::analysis::workspace::TaskGrid::new(design, GridSize { nr: 11, nz: 7 });
    (0..g.size.nodes())
        .find_map(|k| {
            let (rho, z) = g.point(k);
            kinematics::inverse(
                design,
                Pose {
                    theta0: 0.0,
                    rho,
                    z,
                },
            )
            .ok()
        })
        // A validated design with no reachable node is refused when loaded (check-design
        // rule); the default design is always reachable.
        .unwrap_or_else(|| {
            let d = Design::default();
            kinematics::inverse(
                &d,
                Pose {
                    theta0: 0.0,
                    rho: 475.0,
                    z: 100.0,
                },
            )
            .expect("default design reaches mid task section")
        })
}
