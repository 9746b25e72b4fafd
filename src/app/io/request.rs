//! What the file job is asked and what it gives back.

use crate::analysis::sensitivity::N_KINDS;
use crate::calibration::N_PARAMS;
use crate::design::Design;
use crate::review::{Review, ReviewCalibration};
use std::path::PathBuf;

/// What a file is read for.
#[derive(Debug, Clone, PartialEq)]
pub enum Read {
    /// File ▸ Open and drops: a review replaces the document, a design or a tolerance set
    /// goes into it (by what the file holds).
    Open,
    /// A review only (the Export panel's Open).
    Review,
    /// Design B of a comparison: a design file, or a review's design.
    Compare,
    /// A dropped file: a measurements file (a CSV, or a text file whose header names the
    /// six columns) goes to calibration, else onto the Compare panel (`to_compare`) it is
    /// design B, else it is opened. The result comes back as the read it turned out to be.
    Dropped { to_compare: bool },
    /// What dropping a hovering file would do (a label).
    Describe { to_compare: bool },
    /// A measurements file for the Calibration panel: read by `layout`, or (`None`) by its
    /// header — a foreign header comes back as [`Loaded::Foreign`] for the column mapping
    /// to be checked first; with held-out poses read the same way.
    Measurements {
        layout: Option<crate::calibration::io::Layout>,
        validate: Option<PathBuf>,
    },
    /// A measurements file's header and first rows for the column mapping, starting from
    /// this layout (to change the mapping of loaded measurements): a [`Loaded::Foreign`].
    Preview(crate::calibration::io::Layout),
    /// A calibrated machine (`calibrate --out` TOML) to command through.
    Machine,
    /// A design file into the Design panel's editor.
    EditorDesign,
    /// A tolerance set (the Tolerances panel's load).
    Tolerances,
    /// Measured struts for the Assembly panel.
    Struts,
}

/// What a read gave.
#[derive(Debug, Clone)]
pub enum Loaded {
    Review(Box<Review>),
    Design(Box<Design>),
    /// For [`Read::Compare`]: the design, and whether the file is a design file (a review's
    /// design is taken inline: the review is no design file to refer to).
    CompareDesign(Box<Design>, bool),
    Tolerances([f64; N_KINDS]),
    Measurements(ReviewCalibration),
    /// A measurements file whose header does not name the contract's columns: its header
    /// and first rows, the mapping guessed from the names, and why the plain read failed.
    Foreign {
        preview: crate::calibration::io::Preview,
        guess: crate::calibration::io::Layout,
        message: String,
    },
    Machine(Box<[f64; N_PARAMS]>),
    Struts(crate::assembly::StrutsFile),
    /// For [`Read::Describe`].
    Label(String),
}

/// What a write was, for what follows it.
#[derive(Debug, Clone)]
pub enum Wrote {
    /// The review, with the document it was written from (what the saved mark compares
    /// with once the write succeeded): the app's review and the configuration shown; the
    /// write's number (what waits for it is keyed by it); whether an existing file may be
    /// replaced (a Save As onto one asks first: the write gives [`EXISTS`] back).
    Review {
        saved: Box<(Review, crate::kinematics::Configuration)>,
        id: u64,
        replace: bool,
    },
    /// The Design panel's file.
    EditorDesign,
    /// The Tolerances panel's tolerance set.
    Tolerances,
    /// The Calibration panel's calibrated machine.
    Machine,
    /// An export of the Export panel (CSV, PNG).
    Export,
}

/// A request carried out.
#[derive(Debug, Clone)]
pub enum Done {
    Read {
        path: PathBuf,
        what: Read,
        /// The message names the file (and the line and field where it has them).
        result: Result<Loaded, String>,
    },
    Wrote {
        path: PathBuf,
        what: Wrote,
        result: Result<(), String>,
    },
}

/// What a write that may not replace a file gives back when the file exists.
pub const EXISTS: &str = "the file exists";

/// The bytes of a write, made on the worker (a PNG is encoded there).
pub(super) type Bytes = Box<dyn FnOnce() -> Result<Vec<u8>, String> + Send>;

pub(super) enum Op {
    Read(PathBuf, Read),
    Write(PathBuf, Wrote, Bytes),
}
