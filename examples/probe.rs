use fullcircle::design::Design;
use fullcircle::error_model::{ErrorMaps, PrimitiveErrors, exact};
use fullcircle::kinematics::{self, Pose};
fn main() {
    let d = Design::default();
    let c = kinematics::inverse(
        &d,
        Pose {
            theta0: 0.3,
            rho: 300.0,
            z: 0.0,
        },
    )
    .unwrap();
    let m = ErrorMaps::new(&d, &c).unwrap();
    println!("J_theta col c1_r: {:?}", m.orientation.column(2).as_slice());
    for h in [5.0, 0.5, 0.05, 0.005] {
        let mut p = PrimitiveErrors::default();
        p.chain1.uc_r = h;
        let mut q = PrimitiveErrors::default();
        q.chain1.uc_r = -h;
        let a = exact::solve(&d, &c, &p).unwrap();
        let b = exact::solve(&d, &c, &q).unwrap();
        let col = (a.theta_urad - b.theta_urad) / (2.0 * h);
        println!(
            "h {h}: {:?} iters {} {}",
            col.as_slice(),
            a.iterations,
            b.iterations
        );
    }
    for h in [5.0, 0.5, 0.05] {
        let mut p = PrimitiveErrors::default();
        p.chain1.dl2_1 = h / 2.0;
        p.chain1.dl2_2 = -h / 2.0;
        let mut q = PrimitiveErrors::default();
        q.chain1.dl2_1 = -h / 2.0;
        q.chain1.dl2_2 = h / 2.0;
        let a = exact::solve(&d, &c, &p).unwrap();
        let b = exact::solve(&d, &c, &q).unwrap();
        println!(
            "dld h {h}: {:?} vs {:?}",
            ((a.theta_urad - b.theta_urad) / (2.0 * h)).as_slice(),
            m.orientation.column(0).as_slice()
        );
    }
}
