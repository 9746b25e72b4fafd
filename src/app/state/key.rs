//! The content key of what a result depends on.

use crate::design::Design;

/// The content key of a design and the correlation of its sources: a hash of their exact
/// values (Debug prints every float so that it reads back the same).
pub fn content_key(
    design: &Design,
    correlation: Option<&crate::analysis::correlation::Correlation>,
) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    format!("{design:?}").hash(&mut h);
    if let Some(c) = correlation {
        format!("{c:?}").hash(&mut h);
    }
    h.finish()
}

/// A hash of `value`'s exact content (its Debug form prints every float so that it reads
/// back the same): the key of a derived value's inputs.
pub fn hash_of<T: std::fmt::Debug>(value: &T) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    format!("{value:?}").hash(&mut h);
    h.finish()
}
