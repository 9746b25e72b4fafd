//! Error-source names and their order (docs/cli.md "Source names", docs/model.md §5, §7).

/// Number of orientation sources (5 per chain).
pub const N_ORIENTATION: usize = 15;
/// Number of position-only sources (11 per chain).
pub const N_POSITION: usize = 33;
/// All sources of the position map: the 33 position sources, then the 15 orientation ones.
pub const N_SOURCES: usize = N_POSITION + N_ORIENTATION;
/// Number of allocation kinds ([`KINDS`]).
pub const N_KINDS: usize = 9;

/// Orientation sources in the order of `J_θ`'s columns: per chain `[Δld, Δg, c_r, c_t, c_z]`.
pub const ORIENTATION_SOURCES: [&str; N_ORIENTATION] = [
    "dld1", "dg1", "c1_r", "c1_t", "c1_z", //
    "dld2", "dg2", "c2_r", "c2_t", "c2_z", //
    "dld3", "dg3", "c3_r", "c3_t", "c3_z",
];

/// Position sources in the order of `J_rr`'s columns: per chain
/// `[Δla, Δb_r, Δb_t, Δb_z, Δa_r, Δa_t, Δa_z, Δl1, u_B,r, u_B,t, u_B,z]`.
pub const POSITION_SOURCES: [&str; N_POSITION] = [
    "dla1", "db1_r", "db1_t", "db1_z", "da1_r", "da1_t", "da1_z", "dl1_1", "uB1_r", "uB1_t",
    "uB1_z", //
    "dla2", "db2_r", "db2_t", "db2_z", "da2_r", "da2_t", "da2_z", "dl1_2", "uB2_r", "uB2_t",
    "uB2_z", //
    "dla3", "db3_r", "db3_t", "db3_z", "da3_r", "da3_t", "da3_z", "dl1_3", "uB3_r", "uB3_t",
    "uB3_z",
];

/// The name of source `k` of the 48-column position map.
pub fn source_name(k: usize) -> &'static str {
    if k < N_POSITION {
        POSITION_SOURCES[k]
    } else {
        ORIENTATION_SOURCES[k - N_POSITION]
    }
}

/// All 48 names in the position map's order.
pub fn all_sources() -> impl Iterator<Item = &'static str> {
    POSITION_SOURCES
        .iter()
        .chain(ORIENTATION_SOURCES.iter())
        .copied()
}

/// Index in the 48-column order of a source name, if it exists.
pub fn source_index(name: &str) -> Option<usize> {
    all_sources().position(|n| n == name)
}

/// Whether a source (48-column index) is an angle (µrad) rather than a length (µm).
pub fn is_angle_source(k: usize) -> bool {
    let name = source_name(k);
    name.starts_with('c') || name.starts_with("uB")
}

/// The unit of source `k`.
pub fn source_unit(k: usize) -> &'static str {
    if is_angle_source(k) { "µrad" } else { "µm" }
}

/// The nine allocation kinds (docs/model.md §7), in docs/cli.md's order.
pub const KINDS: [&str; N_KINDS] = [
    "dld12", "dg12", "c12_r", "c12_t", "dld3", "dg3", "c3_r", "c3_t", "c3_z",
];

/// The orientation sources (indices into `J_θ`'s 15 columns) of each kind.
pub const KIND_MEMBERS: [&[usize]; N_KINDS] = [
    &[0, 5], // dld12 = dld1, dld2
    &[1, 6], // dg12
    &[2, 7], // c12_r
    &[3, 8], // c12_t
    &[10],   // dld3
    &[11],   // dg3
    &[12],   // c3_r
    &[13],   // c3_t
    &[14],   // c3_z
];

/// Whether kind `k` is an angle kind (cost `angle_cost`, unit µrad).
pub fn kind_is_angle(k: usize) -> bool {
    KINDS[k].starts_with('c')
}

/// Unit of kind `k`.
pub fn kind_unit(k: usize) -> &'static str {
    if kind_is_angle(k) { "µrad" } else { "µm" }
}

/// A name as listed for people: `name`, or `name (inert)` for a kind or source with no
/// first-order effect anywhere (docs/model.md §5.6).
pub fn listed(name: &str, inert: bool) -> String {
    if inert {
        format!("{name} (inert)")
    } else {
        name.to_string()
    }
}

/// Index of a kind name.
pub fn kind_index(name: &str) -> Option<usize> {
    KINDS.iter().position(|n| *n == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_complete() {
        let names: Vec<_> = all_sources().collect();
        assert_eq!(names.len(), 48);
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), 48);
        assert_eq!(source_index("dld1"), Some(33));
        assert_eq!(source_index("uB3_z"), Some(32));
        assert!(is_angle_source(source_index("c3_z").unwrap()));
        assert!(!is_angle_source(source_index("dl1_2").unwrap()));
        assert!(is_angle_source(source_index("uB2_t").unwrap()));
    }

    #[test]
    fn kinds_cover_all_but_c12_z() {
        let mut covered: Vec<usize> = KIND_MEMBERS
            .iter()
            .flat_map(|m| m.iter().copied())
            .collect();
        covered.sort();
        let missing: Vec<_> = (0..N_ORIENTATION)
            .filter(|k| !covered.contains(k))
            .map(|k| ORIENTATION_SOURCES[k])
            .collect();
        assert_eq!(missing, ["c1_z", "c2_z"]);
        for (k, members) in KIND_MEMBERS.iter().enumerate() {
            for &m in *members {
                let src = ORIENTATION_SOURCES[m];
                let kind = KINDS[k];
                let stem = |s: &str| {
                    s.chars()
                        .filter(|c| !c.is_ascii_digit())
                        .collect::<String>()
                };
                assert_eq!(stem(src), stem(kind), "{src} in {kind}");
            }
        }
    }
}
