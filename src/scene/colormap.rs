//! The perceptually uniform colour map (viridis, `assets/viridis.csv`) for magnitudes, and
//! a diverging map (ColorBrewer's RdBu, blue below the middle, red above) for ratios
//! centred on 1; the colours that mark nodes one compared design alone reaches.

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

/// ColorBrewer RdBu (11 classes), from blue (0) through near-white (0.5) to red (1), sRGB.
const DIVERGING: [[u8; 3]; 11] = [
    [0x05, 0x30, 0x61],
    [0x21, 0x66, 0xac],
    [0x43, 0x93, 0xc3],
    [0x92, 0xc5, 0xde],
    [0xd1, 0xe5, 0xf0],
    [0xf7, 0xf7, 0xf7],
    [0xfd, 0xdb, 0xc7],
    [0xf4, 0xa5, 0x82],
    [0xd6, 0x60, 0x4d],
    [0xb2, 0x18, 0x2b],
    [0x67, 0x00, 0x1f],
];

/// sRGB colour of `t ∈ [0, 1]` (clamped) on the diverging map: blue for a ratio below 1
/// (design B better), near-white at 0.5 (equal), red above (B worse).
pub fn diverging(t: f32) -> [f32; 3] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let x = t * (DIVERGING.len() - 1) as f32;
    let i = (x.floor() as usize).min(DIVERGING.len() - 2);
    let f = x - i as f32;
    let (a, b) = (DIVERGING[i], DIVERGING[i + 1]);
    [0, 1, 2].map(|c| (a[c] as f32 + (b[c] as f32 - a[c] as f32) * f) / 255.0)
}

/// sRGB colour of a node that only design A reaches (B cannot): near-black.
pub const ONLY_A: [f32; 3] = [0.10, 0.10, 0.12];
/// sRGB colour of a node that only design B reaches: gold.
pub const ONLY_B: [f32; 3] = [0.96, 0.78, 0.10];
