//! Comparing the review's design A with a second design B (docs/cli.md "Comparing two
//! designs"): B's analyses on a worker of their own (latest wins, stale results dropped),
//! B drawn as a ghost at A's pose, the ring's ratio map, swap and close. What the user
//! chose ([`CompareSpec`]) is part of the undoable document and of the saved review.

use crate::design::Design;
use crate::review::{Compare, DesignSource};
use std::path::Path;

/// The comparison the user has: design B, the file it came from, and what is shown.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareSpec {
    pub design: Design,
    /// B's design file (absolute), written to the review as a path.
    pub file: Option<String>,
    /// B drawn as a ghost at A's pose.
    pub ghost: bool,
    /// The ring shows σ_B/σ_A (else A's own map).
    pub ratio: bool,
}

impl CompareSpec {
    /// A comparison with `design` (from `file`, if any), ghost and ratio shown.
    pub fn new(design: Design, file: Option<String>) -> Self {
        Self {
            design,
            file,
            ghost: true,
            ratio: true,
        }
    }

    /// The spec of a review's `[compare]` table (`review_path` is the review's file).
    pub fn of_review(c: &Compare, review_path: &Path) -> Self {
        let file = match &c.design {
            DesignSource::File { path, .. } => {
                let base = review_path.parent().unwrap_or(Path::new("."));
                Some(super::document::absolute(&base.join(path)))
            }
            _ => None,
        };
        Self {
            design: c.design.design(),
            file,
            ghost: c.ghost,
            ratio: c.ratio,
        }
    }

    /// The `[compare]` table of a review written at `target`: B's file (relative to the
    /// review's folder when below it), else B inline.
    pub fn to_review_at(&self, target: &Path) -> Compare {
        let design = match &self.file {
            Some(f) => DesignSource::File {
                path: super::document::relative_to_folder(Path::new(f), target),
                design: self.design.clone(),
            },
            None => DesignSource::Inline(self.design.clone()),
        };
        Compare {
            design,
            ghost: self.ghost,
            ratio: self.ratio,
        }
    }
}
