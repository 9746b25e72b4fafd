//! The design editor's working copy.

use crate::design::Design;

/// The design editor: a working copy with per-field validation messages.
#[derive(Debug, Clone)]
pub struct DesignEditor {
    pub draft: Design,
    /// The validation message and the field it names.
    pub error: Option<(String, String)>,
    pub message: Option<String>,
}
