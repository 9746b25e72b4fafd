//! The task-section grid (docs/model.md §6): a uniform ρ × z grid over the design's task
//! section, both ends included. Every local-frame quantity is independent of θ0, so the
//! grid is evaluated at θ0 = 0 and stands for the whole ring.

use crate::design::Design;
use crate::error_model::first_order::OrientationMaps;
use crate::error_model::{ErrorMaps, FirstOrderError};
use crate::kinematics::{self, Configuration, KinematicsError, Pose};
use rayon::prelude::*;

/// Default grid size for indices (docs/model.md §6).
pub const DEFAULT_GRID: GridSize = GridSize { nr: 71, nz: 41 };
/// Most nodes a grid may have (a node's maps take about 1 KiB across the analyses, so this
/// is a few GiB at most).
pub const MAX_NODES: u64 = 4_000_000;

/// Why a grid is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// Not of the form `NRxNZ` with whole numbers.
    #[error("'{text}': expected NRxNZ with whole numbers, e.g. 71x41")]
    Malformed { text: String },
    /// A side below 2.
    #[error("{nr}x{nz}: NR and NZ must both be at least 2")]
    TooSmall { nr: u64, nz: u64 },
    /// Too many nodes for memory.
    #[error("{nr}x{nz}: {nodes} nodes is more than the {max} this tool accepts (memory)")]
    TooLarge {
        nr: u64,
        nz: u64,
        nodes: u128,
        max: u64,
    },
}

/// Number of nodes along ρ and z.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridSize {
    pub nr: usize,
    pub nz: usize,
}

impl GridSize {
    /// Checks and builds a grid size.
    pub fn new(nr: u64, nz: u64) -> Result<Self, GridError> {
        if nr < 2 || nz < 2 {
            return Err(GridError::TooSmall { nr, nz });
        }
        let nodes = nr as u128 * nz as u128;
        if nodes > MAX_NODES as u128 {
            return Err(GridError::TooLarge {
                nr,
                nz,
                nodes,
                max: MAX_NODES,
            });
        }
        Ok(Self {
            nr: nr as usize,
            nz: nz as usize,
        })
    }

    /// Parses `NRxNZ` (e.g. `71x41`).
    pub fn parse(text: &str) -> Result<Self, GridError> {
        let malformed = || GridError::Malformed {
            text: text.to_string(),
        };
        let (a, b) = text.trim().split_once(['x', 'X']).ok_or_else(malformed)?;
        let nr: u64 = a.trim().parse().map_err(|_| malformed())?;
        let nz: u64 = b.trim().parse().map_err(|_| malformed())?;
        Self::new(nr, nz)
    }

    /// Total nodes.
    pub fn nodes(&self) -> usize {
        self.nr * self.nz
    }
}

impl std::fmt::Display for GridSize {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.nr, self.nz)
    }
}

/// Why a node has no maps.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NodeError {
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    #[error(transparent)]
    Singular(#[from] FirstOrderError),
}

/// One grid node: its `(ρ, z)` and, when reachable, its configuration and maps.
#[derive(Debug, Clone)]
pub struct Node {
    pub rho: f64,
    pub z: f64,
    pub result: Result<(Configuration, ErrorMaps), NodeError>,
}

/// The uniform grid over a design's task section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskGrid {
    pub size: GridSize,
    pub rho_min: f64,
    pub rho_max: f64,
    pub z_min: f64,
    pub z_max: f64,
}

impl TaskGrid {
    /// The grid of `size` over `design`'s task section.
    pub fn new(design: &Design, size: GridSize) -> Self {
        let t = &design.task;
        Self {
            size,
            rho_min: t.rho_min,
            rho_max: t.rho_max,
            z_min: t.z_min,
            z_max: t.z_max,
        }
    }

    /// ρ of column `i` (both ends included exactly).
    pub fn rho(&self, i: usize) -> f64 {
        lerp(self.rho_min, self.rho_max, i, self.size.nr)
    }

    /// z of row `j`.
    pub fn z(&self, j: usize) -> f64 {
        lerp(self.z_min, self.z_max, j, self.size.nz)
    }

    /// `(ρ, z)` of node `k` (ρ-major: `k = i·NZ + j`).
    pub fn point(&self, k: usize) -> (f64, f64) {
        (self.rho(k / self.size.nz), self.z(k % self.size.nz))
    }

    /// The configuration at one `(ρ, z)` (θ0 = 0: every local-frame quantity is the same at
    /// any θ0).
    pub fn configuration(
        design: &Design,
        rho: f64,
        z: f64,
    ) -> Result<Configuration, KinematicsError> {
        kinematics::inverse(
            design,
            Pose {
                theta0: 0.0,
                rho,
                z,
            },
        )
    }

    /// The orientation maps at one `(ρ, z)` (θ0 = 0), `None` where unreachable or
    /// singular: what the allocation rows and the contributions are made of.
    pub fn orientation_maps(design: &Design, rho: f64, z: f64) -> Option<OrientationMaps> {
        let g = kinematics::local_at(design, rho, z).ok()?;
        OrientationMaps::of_local(design, &g).ok()
    }

    /// The configuration and maps at one `(ρ, z)` (θ0 = 0).
    pub fn evaluate(
        design: &Design,
        rho: f64,
        z: f64,
    ) -> Result<(Configuration, ErrorMaps), NodeError> {
        let config = Self::configuration(design, rho, z)?;
        let maps = ErrorMaps::new(design, &config)?;
        Ok((config, maps))
    }

    /// Evaluates every node in parallel, in ρ-major order.
    pub fn nodes(&self, design: &Design) -> Vec<Node> {
        (0..self.size.nodes())
            .into_par_iter()
            .map(|k| {
                let (rho, z) = self.point(k);
                Node {
                    rho,
                    z,
                    result: Self::evaluate(design, rho, z),
                }
            })
            .collect()
    }
}

fn lerp(a: f64, b: f64, i: usize, n: usize) -> f64 {
    if i + 1 == n {
        b
    } else {
        a + (b - a) * (i as f64) / ((n - 1) as f64)
    }
}

/// Reachability summary of a task section (`check-design`).
#[derive(Debug, Clone, PartialEq)]
pub struct Reachability {
    pub nodes: usize,
    pub reachable: usize,
    /// Nodes reachable but with a β beyond its limit.
    pub beta_warnings: usize,
    /// Range of β1 (= β2) and β3 over reachable nodes, degrees.
    pub beta12_range_deg: (f64, f64),
    pub beta3_range_deg: (f64, f64),
}

impl Reachability {
    /// Counts reachable nodes and β ranges over the grid, node by node in parallel, keeping
    /// nothing per node (memory does not grow with the grid).
    pub fn of(design: &Design, grid: &TaskGrid) -> Self {
        let empty = || Self {
            nodes: 0,
            reachable: 0,
            beta_warnings: 0,
            beta12_range_deg: (f64::INFINITY, f64::NEG_INFINITY),
            beta3_range_deg: (f64::INFINITY, f64::NEG_INFINITY),
        };
        let widen = |r: &mut (f64, f64), lo: f64, hi: f64| {
            r.0 = r.0.min(lo);
            r.1 = r.1.max(hi);
        };
        let merge = |mut a: Self, b: Self| {
            a.nodes += b.nodes;
            a.reachable += b.reachable;
            a.beta_warnings += b.beta_warnings;
            widen(
                &mut a.beta12_range_deg,
                b.beta12_range_deg.0,
                b.beta12_range_deg.1,
            );
            widen(
                &mut a.beta3_range_deg,
                b.beta3_range_deg.0,
                b.beta3_range_deg.1,
            );
            a
        };
        (0..grid.size.nodes())
            .into_par_iter()
            .with_min_len(1024)
            .fold(empty, |mut out, k| {
                out.nodes += 1;
                let (rho, z) = grid.point(k);
                if let Ok((config, _)) = TaskGrid::evaluate(design, rho, z) {
                    out.reachable += 1;
                    let b = config.betas().map(f64::to_degrees);
                    widen(&mut out.beta12_range_deg, b[0], b[0]);
                    widen(&mut out.beta3_range_deg, b[2], b[2]);
                    if config.beta_ok(design).contains(&false) {
                        out.beta_warnings += 1;
                    }
                }
                out
            })
            .reduce(empty, merge)
    }

    /// Share of reachable nodes, 0–1.
    pub fn share(&self) -> f64 {
        self.reachable as f64 / self.nodes as f64
    }
}

/// The point of the play path at `t ∈ [0, 1]`: θ0 (degrees), ρ, z (mm). A full turn in θ0
/// while (ρ, z) trace a Lissajous loop across the task section (inset 5 %): what the app
/// plays and the animation renders.
pub fn play_path(design: &Design, t: f64) -> [f64; 3] {
    let task = &design.task;
    let (rm, rs) = (
        0.5 * (task.rho_min + task.rho_max),
        0.45 * (task.rho_max - task.rho_min),
    );
    let (zm, zs) = (
        0.5 * (task.z_min + task.z_max),
        0.45 * (task.z_max - task.z_min),
    );
    let a = std::f64::consts::TAU * t;
    [
        360.0 * t,
        rm + rs * (2.0 * a).cos(),
        zm + zs * (3.0 * a).sin(),
    ]
}
