//! Files read and written off the UI thread: File ▸ Open, drops, Compare with…, Save and
//! Save As, the panels' loads and saves (design file, tolerance set, measurements, the
//! calibrated machine) and the exports (CSV, PNG). The UI side asks ([`FileJobs::read`],
//! [`FileJobs::write`]); one task carries the requests out one at a time, in the order
//! they were made (a Save then an Open of the same file reads what was saved), reading
//! *and parsing* on its thread; the app applies what comes back ([`Done`]) in a frame.
//!
//! Its files (`request.rs` what is asked and given back, `queue.rs` the queue over its task,
//! `carry.rs` a request carried out) are the only ones of the app that touch the file
//! system for the document (the layering test checks it); the report's and the start-up
//! task's reads are their own, and the file dialog's folder listing the window's.

mod carry;
mod queue;
mod request;

pub use queue::FileJobs;
pub use request::{Done, EXISTS, Loaded, Read, Wrote};
