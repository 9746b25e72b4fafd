//! What waits for the unsaved-changes prompt.

/// What waits for the answer to "save the unsaved changes?".
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    New,
    /// A review read from its file, to put on screen.
    Open(Box<crate::review::Review>, std::path::PathBuf),
    Close,
}

impl Pending {
    /// Its name, for "saving … (the close waits)".
    pub fn name(&self) -> &'static str {
        match self {
            Pending::New => "new review",
            Pending::Open(..) => "opening",
            Pending::Close => "close",
        }
    }
}
