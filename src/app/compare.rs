//! Comparing the review's design A with a second design B (docs/cli.md "Comparing two
//! designs"): B's analyses on a worker of their own (latest wins, stale results dropped),
//! B drawn as a ghost at A's pose, the ring's ratio map, swap and close. What the user
//! chose is the review's own `[compare]` ([`Compare`]), part of the undoable document; in
//! the app B's file is kept absolute (the core writes it relative to the review's folder).

use crate::design::Design;
use crate::review::{Compare, DesignSource};
use std::path::Path;

/// A comparison with `design` (from the absolute `file`, if any), ghost and ratio shown.
pub fn with(design: Design, file: Option<String>) -> Compare {
    Compare::of(match file {
        Some(path) => DesignSource::File { path, design },
        None => DesignSource::Inline(design),
    })
}

/// A review's `[compare]` table as the app keeps it (`review_path` is the review's file):
/// B's file made absolute.
pub fn of_review(c: &Compare, review_path: &Path) -> Compare {
    let design = match &c.design {
        DesignSource::File { path, design } => {
            let base = review_path.parent().unwrap_or(Path::new("."));
            DesignSource::File {
                path: super::document::absolute(&base.join(path)),
                design: design.clone(),
            }
        }
        other => DesignSource::Inline(other.design()),
    };
    Compare { design, ..*c }
}

/// The `[compare]` table of a review to save: B's file (written relative to the review's
/// folder by the core, [`crate::review::Review::to_toml_at`]), else B inline.
pub fn to_review(c: &Compare) -> Compare {
    let design = match &c.design {
        DesignSource::File { .. } => c.design.clone(),
        other => DesignSource::Inline(other.design()),
    };
    Compare { design, ..*c }
}
