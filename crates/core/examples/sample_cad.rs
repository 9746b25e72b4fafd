//! Makes the sample CAD parts of the default design (docs/cli.md "CAD meshes"):
//! `cargo run -p fullcircle-core --example sample_cad -- assets/sample-cad`.

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "assets/sample-cad".into());
    let dir = std::path::Path::new(&dir);
    if let Err(e) = std::fs::create_dir_all(dir).and_then(|_| {
        fullcircle_core::mesh::sample::write(&fullcircle_core::design::Design::embedded(), dir)
    }) {
        eprintln!("error: '{}': {e}", dir.display());
        std::process::exit(1);
    }
    println!(
        "wrote the sample CAD parts and design.toml into {}",
        dir.display()
    );
}
