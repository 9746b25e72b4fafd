//! Meshes made here rather than read (the benchmarks, the memory probe and the tests of the
//! app use them): a closed capsule, a closed box, and a binary STL of triangles.

/// A triangle by its corners.
pub type Tri = [[f64; 3]; 3];

/// A closed capsule along z from 0 to `len`, radius `r`: `n` facets around, `m` rings per
/// cap, every vertex on the true surface (the mesh lies inside the capsule): `4 n m`
/// triangles.
pub fn capsule(len: f64, r: f64, n: usize, m: usize) -> Vec<Tri> {
    use std::f64::consts::{FRAC_PI_2, TAU};
    let ring = |phi: f64| {
        if phi.abs() == FRAC_PI_2 {
            0.0
        } else {
            r * phi.cos()
        }
    };
    let mut rings = vec![];
    for k in 0..=m {
        let phi = -FRAC_PI_2 + FRAC_PI_2 * k as f64 / m as f64;
        rings.push((r * phi.sin(), ring(phi)));
    }
    for k in 0..=m {
        let phi = FRAC_PI_2 * k as f64 / m as f64;
        rings.push((len + r * phi.sin(), ring(phi)));
    }
    let at = |(z, rr): (f64, f64), j: usize| {
        let a = TAU * (j % n) as f64 / n as f64;
        [rr * a.cos(), rr * a.sin(), z]
    };
    let mut tris = vec![];
    for w in rings.windows(2) {
        for j in 0..n {
            let (a, b) = (at(w[0], j), at(w[0], j + 1));
            let (c, d) = (at(w[1], j), at(w[1], j + 1));
            if w[0].1 > 0.0 {
                tris.push([a, b, d]);
            }
            if w[1].1 > 0.0 {
                tris.push([a, d, c]);
            }
        }
    }
    tris
}

/// A box's faces as quads of its corners (corner `i` takes the high end along axis `k`
/// where bit `k` of `i` is set), each wound outwards.
pub const CUBOID_QUADS: [[usize; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

/// A closed box `[lo, hi]`.
pub fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> Vec<Tri> {
    let c = |i: usize| {
        [
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]
    };
    (CUBOID_QUADS.iter())
        .flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]])
        .collect()
}

/// A binary STL of `tris` (f32 coordinates, zero normals).
pub fn stl_binary(tris: &[Tri]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend((tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend([0f32; 3].iter().flat_map(|x| x.to_le_bytes()));
        for v in t {
            b.extend(v.iter().flat_map(|x| (*x as f32).to_le_bytes()));
        }
        b.extend([0u8; 2]);
    }
    b
}

/// A design's parts as tessellated capsules of its `[clearance]` radii (links, struts),
/// with a platform bar, a bracket and a spindle: the files written into `dir`, and the
/// `[meshes]` table naming them (`n` facets around, `m` rings a cap: `4 n m` triangles a
/// part, 12 parts).
pub fn mechanism(
    design: &crate::design::Design,
    dir: &std::path::Path,
    n: usize,
    m: usize,
) -> std::io::Result<String> {
    let r = crate::clearance::Radii::of(design);
    let mut table = String::from("[meshes]\n");
    let write = |name: &str, tris: Vec<Tri>| -> std::io::Result<()> {
        std::fs::write(dir.join(format!("{name}.stl")), stl_binary(&tris))
    };
    write("link12", capsule(design.l1(), r.link_radius_mm, n, m))?;
    write("link3", capsule(design.l13(), r.link_radius_mm, n, m))?;
    write("strut12", capsule(design.l2(), r.strut_radius_mm, n, m))?;
    write("strut3", capsule(design.l23(), r.strut_radius_mm, n, m))?;
    let l0 = design.l0();
    write("platform", capsule(2.0 * l0, r.platform_radius_mm, n, m))?;
    write(
        "bracket",
        capsule(design.s(), 0.5 * r.platform_radius_mm, n, m),
    )?;
    write(
        "spindle",
        capsule(1.5 * l0, 0.5 * r.platform_radius_mm, n, m),
    )?;
    for i in 1..=3 {
        let (link, strut) = if i < 3 {
            ("link12", "strut12")
        } else {
            ("link3", "strut3")
        };
        table.push_str(&format!(
            "\"chain{i}.active_link\" = {{ file = \"{link}.stl\", rotate_deg = [0, 90, 0] }}\n"
        ));
        for j in 1..=2 {
            table.push_str(&format!("\"chain{i}.strut_{j}\" = \"{strut}.stl\"\n"));
        }
    }
    // The platform bar along t̂ through P, the bracket inwards along −r̂, the spindle down.
    table.push_str(&format!(
        "platform = {{ file = \"platform.stl\", rotate_deg = [90, 0, 0], translate_mm = [0, {l0}, 0] }}\n"
    ));
    table.push_str("\"platform.bracket\" = { file = \"bracket.stl\", rotate_deg = [0, -90, 0] }\n");
    table.push_str("spindle = { file = \"spindle.stl\", rotate_deg = [180, 0, 0] }\n");
    Ok(table)
}
