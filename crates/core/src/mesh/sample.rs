//! The sample CAD parts of `assets/sample-cad/` (docs/cli.md "CAD meshes"): meshes for a
//! design's links (a bar with a boss at each end), struts (a rod with a ball at each end),
//! platform (a plate with a spindle housing), base (a drum with a flange) and bracket (a box
//! beam), each in its part's frame (docs/model.md §15), written as Wavefront OBJ with
//! normals (smooth where the surface is round, sharp at its edges) and, for the bracket,
//! binary STL; and the design file naming them. `cargo run -p fullcircle-core --example
//! sample_cad -- DIR` makes them; a test checks the committed files are what it makes.
//!
//! Every shell is closed (its edges shared by exactly two of its triangles), so the parts
//! are solids to the interference check.

use super::frames;
use crate::clearance::{Radii, Solid};
use crate::design::Design;
use crate::kinematics::{self, Vec3};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::Path;

/// Facets around a round part.
const AROUND: usize = 32;

/// Triangles with a normal at each corner.
#[derive(Default)]
struct Shells {
    tris: Vec<([Vec3; 3], [Vec3; 3])>,
}

impl Shells {
    /// A flat triangle (its own plane's normal).
    fn flat(&mut self, a: Vec3, b: Vec3, c: Vec3) {
        let n = (b - a).cross(&(c - a)).normalize();
        self.tris.push(([a, b, c], [n, n, n]));
    }

    /// A closed cylinder from `p` to `q` of radius `r` (smooth side, flat caps); `x` is a
    /// direction across the axis where its first facet starts.
    fn cylinder(&mut self, p: Vec3, q: Vec3, r: f64, x: Vec3) {
        let axis = (q - p).normalize();
        let u = (x - x.dot(&axis) * axis).normalize();
        let v = axis.cross(&u);
        let rim = |k: usize| {
            let a = TAU * (k % AROUND) as f64 / AROUND as f64;
            u * a.cos() + v * a.sin()
        };
        for k in 0..AROUND {
            let (d0, d1) = (rim(k), rim(k + 1));
            let (p0, p1, q0, q1) = (p + d0 * r, p + d1 * r, q + d0 * r, q + d1 * r);
            self.tris.push(([p0, p1, q1], [d0, d1, d1]));
            self.tris.push(([p0, q1, q0], [d0, d1, d0]));
            self.flat(p, p1, p0);
            self.flat(q, q0, q1);
        }
    }

    /// A closed sphere (`AROUND` facets around, half as many rings; smooth).
    fn sphere(&mut self, c: Vec3, r: f64) {
        let rings = AROUND / 2;
        let at = |i: usize, k: usize| {
            let phi = std::f64::consts::PI * i as f64 / rings as f64;
            let a = TAU * (k % AROUND) as f64 / AROUND as f64;
            if i == 0 {
                Vec3::z()
            } else if i == rings {
                -Vec3::z()
            } else {
                Vec3::new(phi.sin() * a.cos(), phi.sin() * a.sin(), phi.cos())
            }
        };
        for i in 0..rings {
            for k in 0..AROUND {
                let (a, b) = (at(i, k), at(i, k + 1));
                let (d, e) = (at(i + 1, k), at(i + 1, k + 1));
                if i > 0 {
                    self.tris
                        .push(([c + a * r, c + d * r, c + b * r], [a, d, b]));
                }
                if i + 1 < rings {
                    self.tris
                        .push(([c + b * r, c + d * r, c + e * r], [b, d, e]));
                }
            }
        }
    }

    /// A closed box with centre `c`, half extents `h` along the unit axes `x`, `y`, `x × y`.
    fn cuboid(&mut self, c: Vec3, h: [f64; 3], x: Vec3, y: Vec3) {
        let z = x.cross(&y);
        let axes = [x * h[0], y * h[1], z * h[2]];
        let corner = |i: usize| {
            let s = |b: usize| if i & b == 0 { -1.0 } else { 1.0 };
            c + axes[0] * s(1) + axes[1] * s(2) + axes[2] * s(4)
        };
        for q in super::synthetic::CUBOID_QUADS {
            let [a, b, cc, d] = q.map(corner);
            self.flat(a, b, cc);
            self.flat(a, cc, d);
        }
    }

    /// Wavefront OBJ: every position and normal once, faces `v//vn`.
    fn obj(&self, title: &str) -> String {
        let mut out =
            format!("# {title}\n# made by fullcircle's mesh::sample (mm, the part's frame)\n");
        let mut vs: BTreeMap<[u64; 3], usize> = BTreeMap::new();
        let mut ns: BTreeMap<[u64; 3], usize> = BTreeMap::new();
        let (mut vlines, mut nlines, mut flines) = (String::new(), String::new(), String::new());
        // Rounded to what is written, so equal points are one vertex.
        let key = |p: &Vec3, d: usize| {
            let r = |x: f64| format!("{x:.d$}").parse::<f64>().unwrap_or(x) + 0.0;
            [r(p.x), r(p.y), r(p.z)]
        };
        for (corners, normals) in &self.tris {
            let mut face = String::from("f");
            for (p, n) in corners.iter().zip(normals) {
                let pk = key(p, 6);
                let next = vs.len() + 1;
                let vi = *vs.entry(pk.map(f64::to_bits)).or_insert_with(|| {
                    let _ = writeln!(vlines, "v {} {} {}", pk[0], pk[1], pk[2]);
                    next
                });
                let nk = key(n, 6);
                let next = ns.len() + 1;
                let ni = *ns.entry(nk.map(f64::to_bits)).or_insert_with(|| {
                    let _ = writeln!(nlines, "vn {} {} {}", nk[0], nk[1], nk[2]);
                    next
                });
                let _ = write!(face, " {vi}//{ni}");
            }
            flines.push_str(&face);
            flines.push('\n');
        }
        out.push_str(&vlines);
        out.push_str(&nlines);
        out.push_str(&flines);
        out
    }

    fn triangles(&self) -> Vec<super::synthetic::Tri> {
        (self.tris.iter())
            .map(|(c, _)| c.map(|p| [p.x, p.y, p.z]))
            .collect()
    }
}

/// The files of a sample: (file name, bytes), and the `[meshes]` entries (part, file
/// name).
pub type Files = (Vec<(String, Vec<u8>)>, Vec<(Solid, String)>);

/// The files of the sample for `design` ([`Files`]); an error when its start pose is out
/// of reach.
pub fn files(design: &Design) -> std::io::Result<Files> {
    let radii = Radii::of(design);
    let (rl, rs, rj) = (
        radii.link_radius_mm,
        radii.strut_radius_mm,
        radii.platform_radius_mm,
    );
    // Any configuration: the parts are rigid in their frames.
    let pose = kinematics::Pose::default_for(design);
    let config = kinematics::inverse(design, pose)
        .map_err(|e| std::io::Error::other(format!("the design's start pose: {e}")))?;
    let g = config.world();
    let into = |solid: Solid, p: &Vec3| {
        let f = frames::frame(design, &config, solid);
        let d = p - f.origin;
        Vec3::new(d.dot(&f.x), d.dot(&f.y), d.dot(&f.z))
    };
    let turn = |solid: Solid, v: &Vec3| {
        let f = frames::frame(design, &config, solid);
        Vec3::new(v.dot(&f.x), v.dot(&f.y), v.dot(&f.z))
    };
    let mut files = Vec::new();
    let mut table = Vec::new();

    // Links: a bar from the pivot to the joint pair, a boss about the pivot's axis at B and
    // one along the joint line at C.
    for i in 0..3 {
        let s = Solid::ActiveLink(i);
        let (b, c) = (Vec3::zeros(), into(s, &g.c[i]));
        let n = turn(s, &g.n[i]);
        let mut m = Shells::default();
        m.cylinder(b, c, rl, Vec3::z());
        // Links 1 and 2 turn about the one Z axis at the same pivot: their bosses are
        // stacked (chain 1's above, chain 2's below), chain 3's is centred on its pivot.
        let (lo, hi) = match i {
            0 => (0.02, 1.6),
            1 => (-1.2, -0.02),
            _ => (-1.3, 1.3),
        };
        m.cylinder(Vec3::z() * lo * rl, Vec3::z() * hi * rl, 1.5 * rl, c);
        m.cylinder(c - n * 1.2 * rl, c + n * 1.2 * rl, 1.35 * rl, c);
        let name = format!("link{}.obj", i + 1);
        files.push((
            name.clone(),
            m.obj(&format!("active link {}", i + 1)).into_bytes(),
        ));
        table.push((s, name));
    }
    // Struts: a rod with a ball at each end (one file per length).
    for (name, chains, len) in [
        (
            "strut12.obj",
            [0usize, 1].as_slice(),
            design.strut_length(0),
        ),
        ("strut3.obj", [2usize].as_slice(), design.strut_length(2)),
    ] {
        let mut m = Shells::default();
        let (p, q) = (Vec3::zeros(), Vec3::new(0.0, 0.0, len));
        m.cylinder(p, q, rs, Vec3::x());
        m.sphere(p, 1.15 * rj);
        m.sphere(q, 1.15 * rj);
        files.push((name.to_string(), m.obj("strut").into_bytes()));
        for &i in chains {
            for j in 0..2 {
                table.push((Solid::Strut(i, j), name.to_string()));
            }
        }
    }
    // The platform: a plate along t̂ through P and a housing round the spindle below it.
    {
        let l0 = design.l0();
        let thick = (0.6 * rl).max(4.0);
        let mut m = Shells::default();
        m.cuboid(
            Vec3::zeros(),
            [1.4 * rl, l0 + 0.8 * rj, thick],
            Vec3::x(),
            Vec3::y(),
        );
        let spindle = (1.5 * l0).clamp(20.0, 120.0);
        m.cylinder(
            Vec3::new(0.0, 0.0, -thick - 0.3 * spindle),
            Vec3::new(0.0, 0.0, -0.5 * thick),
            0.95 * rl,
            Vec3::x(),
        );
        files.push(("platform.obj".into(), m.obj("platform plate").into_bytes()));
        table.push((Solid::Platform, "platform.obj".into()));
    }
    // The bracket: a box beam from beside P out to chain 3's attachment A3.
    {
        let s = Solid::Bracket;
        let a3 = into(s, &g.a[2]);
        let start = Vec3::new(-0.2 * rl, 0.0, 0.0);
        let along = (a3 - start).normalize();
        let side = Vec3::z().cross(&along).normalize();
        let mut m = Shells::default();
        let half = 0.5 * (a3 - start).norm();
        m.cuboid(0.5 * (start + a3), [half, 0.7 * rl, 0.7 * rl], along, side);
        files.push((
            "bracket.stl".into(),
            super::synthetic::stl_binary(&m.triangles()),
        ));
        table.push((s, "bracket.stl".into()));
    }
    // The base: a drum under the axis with a narrower flange on top.
    {
        let r = radii.column_radius_mm;
        let mut m = Shells::default();
        m.cylinder(
            Vec3::new(0.0, 0.0, -0.5 * r),
            Vec3::new(0.0, 0.0, -0.16 * r),
            r,
            Vec3::x(),
        );
        m.cylinder(
            Vec3::new(0.0, 0.0, -0.17 * r),
            Vec3::new(0.0, 0.0, -0.1 * r),
            0.8 * r,
            Vec3::x(),
        );
        files.push(("base.obj".into(), m.obj("base drum").into_bytes()));
        table.push((Solid::Base, "base.obj".into()));
    }
    Ok((files, table))
}

/// Writes the sample for `design` into `dir`: the mesh files and `design.toml` (the design
/// with its `[meshes]` naming them).
pub fn write(design: &Design, dir: &Path) -> std::io::Result<()> {
    let (files, table) = files(design)?;
    for (name, bytes) in &files {
        std::fs::write(dir.join(name), bytes)?;
    }
    let mut d = design.clone();
    d.name = format!("{} (sample CAD parts)", design.name);
    d.meshes = Default::default();
    for (solid, file) in table {
        d.meshes.parts.insert(
            solid,
            super::spec::MeshEntry {
                file,
                unit: None,
                rotate_deg: [0.0; 3],
                translate_mm: [0.0; 3],
            },
        );
    }
    let text = format!(
        "# The default design with sample CAD parts (assets/sample-cad, made by\n\
         # `cargo run -p fullcircle-core --example sample_cad -- assets/sample-cad`).\n{}",
        d.to_toml_string()
    );
    std::fs::write(dir.join("design.toml"), text)
}
