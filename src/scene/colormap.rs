//! The perceptually uniform colour map (viridis, `assets/viridis.csv`).

use std::sync::OnceLock;

const VIRIDIS_CSV: &str = include_str!("../../assets/viridis.csv");

/// The 256 sRGB entries of viridis.
pub fn viridis_table() -> &'static [[f32; 3]] {
    static TABLE: OnceLock<Vec<[f32; 3]>> = OnceLock::new();
    TABLE.get_or_init(|| {
        VIRIDIS_CSV
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .filter_map(|l| {
                let mut it = l.split(',').map(|x| x.trim().parse::<f32>());
                match (it.next(), it.next(), it.next()) {
                    (Some(Ok(r)), Some(Ok(g)), Some(Ok(b))) => Some([r, g, b]),
                    _ => None,
                }
            })
            .collect()
    })
}

/// sRGB colour of `t ∈ [0, 1]` (clamped), interpolated between table entries.
pub fn viridis(t: f32) -> [f32; 3] {
    let table = viridis_table();
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (table.len() - 1) as f32;
    let i = (x.floor() as usize).min(table.len() - 2);
    let f = x - i as f32;
    let (a, b) = (table[i], table[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_complete_and_ordered_in_lightness() {
        let t = viridis_table();
        assert_eq!(t.len(), 256);
        let lum = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        assert!(t.windows(2).all(|w| lum(w[1]) >= lum(w[0]) - 1e-3));
        assert_eq!(viridis(0.0), t[0]);
        assert_eq!(viridis(1.0), t[255]);
        assert_eq!(viridis(f32::NAN), t[0]);
    }
}
