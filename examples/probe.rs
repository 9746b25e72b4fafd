use fullcircle::analysis::allocation::Problem;
use fullcircle::analysis::sensitivity::KindGrid;
use fullcircle::analysis::workspace::DEFAULT_GRID;
use fullcircle::design::Design;
fn main() {
    let d = Design::default();
    let p = Problem::new(&d, &KindGrid::compute(&d, DEFAULT_GRID));
    println!("alpha {} phi {}", p.alpha_rows.len(), p.phi_rows.len());
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..20000 {
        let s = [1.0 + i as f64 * 1e-6; 9];
        acc += p.max_sigmas(&s).0;
    }
    println!("20000 max_sigmas: {:?} {acc}", t.elapsed());
}
