//! The memory of a design's meshes at the limit (issue 41): two binary STL files of
//! 1,000,000 triangles each (tessellated capsules, 50 MB each, under the 64 MiB file limit)
//! named by two parts, 2,000,000 triangles in all; prints the time to read them and the
//! process's peak resident memory before and after (`VmHWM`).
//!
//! `cargo run --release -p fullcircle-core --example mesh_memory`
use fullcircle_core::design::Design;
use fullcircle_core::mesh::synthetic;

fn peak_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    (s.lines())
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn main() {
    let dir = tempfile::tempdir().unwrap();
    for (name, len) in [("a.stl", 425.0), ("b.stl", 325.0)] {
        let tris = synthetic::capsule(len, 4.0, 1000, 250);
        assert_eq!(tris.len(), 1_000_000);
        std::fs::write(dir.path().join(name), synthetic::stl_binary(&tris)).unwrap();
    }
    let path = dir.path().join("d.toml");
    std::fs::write(
        &path,
        "[meshes]\n\"chain1.strut_1\" = \"a.stl\"\n\"chain3.strut_1\" = \"b.stl\"\n",
    )
    .unwrap();
    let before = peak_mib();
    let t = std::time::Instant::now();
    let d = Design::from_file(&path).unwrap();
    let secs = t.elapsed().as_secs_f64();
    let l = d.meshes.loaded.as_ref().unwrap();
    let held: usize = l.parts.values().map(|m| m.bytes()).sum();
    println!(
        "{} triangles read in {secs:.2} s; held {:.0} MiB ({:.0} bytes a triangle); peak resident {:.0} MiB (before reading: {before:.0} MiB)",
        l.triangles,
        held as f64 / (1 << 20) as f64,
        held as f64 / l.triangles as f64,
        peak_mib()
    );
    let t = std::time::Instant::now();
    let s = fullcircle_core::clearance::survey_summary(
        &d,
        fullcircle_core::analysis::workspace::GridSize::new(36, 21).unwrap(),
        0.0,
    );
    println!(
        "sweep 36x21: {:.2} s, closest {:?}",
        t.elapsed().as_secs_f64(),
        s.closest.map(|c| (c.distance_mm, c.names))
    );
}
