//! Opening files by what they hold (File ▸ Open…, drops, Compare with…) and saving the
//! review: the app asks the file job ([`super::io`]) and takes what comes back. A review
//! replaces the document (after the unsaved-changes prompt), a design or a tolerance set
//! goes into it, and a design (or a review's) can be design B of a comparison.

use std::path::PathBuf;

/// Where a hovering file is and what dropping it will do, once told.
#[derive(Debug, Default)]
pub struct Drops {
    /// Where the side panel was last drawn (drops onto it).
    pub side_rect: Option<egui::Rect>,
    /// The file hovering, whether it is over the Compare panel, and its label.
    pub hovered: Option<(PathBuf, bool, Option<String>)>,
}
