//! CAD meshes (issue: release, 2 cores): the interference sweep over the 36 × 21 task
//! section with meshes of 50,000 triangles in all (≤ 2 s), and reading 50,000 triangles
//! from a binary STL (≤ 0.2 s); what the renderer draws of them (no target: figures in
//! the note). The meshes are made here (`mesh::synthetic`): every link,
//! strut and the platform's parts as tessellated capsules, 4,096 triangles each, 12 parts
//! (49,152 triangles).
use criterion::{Criterion, criterion_group, criterion_main};
use fullcircle_core::analysis::workspace::GridSize;
use fullcircle_core::clearance;
use fullcircle_core::design::Design;
use fullcircle_core::mesh::synthetic;

fn meshes(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let plain = Design::default();
    let table = synthetic::mechanism(&plain, dir.path(), 64, 16).unwrap();
    let path = dir.path().join("design.toml");
    std::fs::write(&path, format!("{}\n{table}", plain.to_toml_string())).unwrap();
    let d = Design::from_file(&path).unwrap();
    assert_eq!(d.meshes.loaded.as_ref().unwrap().triangles, 49_152);
    let grid = GridSize::parse("36x21").unwrap();
    let mut g = c.benchmark_group("meshes");
    g.sample_size(10);
    g.bench_function("sweep_36x21_49152_triangles", |b| {
        b.iter(|| clearance::survey_summary(&d, grid, 0.0))
    });
    g.bench_function("sweep_36x21_primitives", |b| {
        b.iter(|| clearance::survey_summary(&plain, grid, 0.0))
    });
    // One file of 49,152 triangles (a capsule of 256 facets around, 48 rings a cap).
    let big = synthetic::capsule(400.0, 10.0, 256, 48);
    std::fs::write(dir.path().join("big.stl"), synthetic::stl_binary(&big)).unwrap();
    let one = dir.path().join("one.toml");
    std::fs::write(&one, "[meshes]\nplatform = \"big.stl\"\n").unwrap();
    g.bench_function("load_stl_49152_triangles", |b| {
        b.iter(|| Design::from_file(&one).unwrap())
    });
    // What the renderer draws of it (flat normals: a vertex per corner and plane), and
    // the sample design's parts read and made drawable (the app's first frame with them).
    let loaded = Design::from_file(&one).unwrap();
    let m = &loaded.meshes.loaded.as_ref().unwrap().parts[&clearance::Solid::Platform];
    g.bench_function("drawable_49152_triangles", |b| {
        b.iter(|| fullcircle_core::mesh::draw::Drawable::of(m))
    });
    let sample = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/sample-cad/design.toml");
    g.bench_function("sample_cad_read_and_drawable", |b| {
        b.iter(|| {
            let d = Design::from_file(&sample).unwrap();
            let l = d.meshes.loaded.unwrap();
            l.parts
                .values()
                .map(|m| m.drawable().triangles())
                .sum::<usize>()
        })
    });
    g.finish();
}

criterion_group!(benches, meshes);
criterion_main!(benches);
