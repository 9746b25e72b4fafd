//! Selective assembly of the parallelogram struts (docs/model.md §16): the measured struts
//! ([`struts`]), their optimal pairing ([`pairing`]), the machines they build and each
//! machine's accuracy ([`machines`]), how loose matching lets the struts be ([`plan`]),
//! and a review's `[assembly]` table ([`settings`]).

pub mod machines;
pub mod pairing;
pub mod plan;
pub mod settings;
pub mod struts;

pub use machines::{
    AssembleSettings, Assembly, AssemblyError, AssemblyResult, Machine, MachinePair, assemble,
};
pub use pairing::{Objective, Pairing, pair};
pub use plan::{Plan, PlanKind, PlanSettings, plan};
pub use settings::{AssemblyFile, ReviewAssembly};
pub use struts::{Strut, StrutType, StrutsFile, parse_struts};
