//! The error model: source names and order, the first-order maps of docs/model.md §5 and the
//! exact perturbed closure of §4.

pub mod exact;
pub mod first_order;
pub mod sources;

pub use exact::{ExactError, ExactSolution, PrimitiveErrors};
pub use first_order::{ErrorMaps, FirstOrderError};
