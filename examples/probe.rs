use derivcheck::check::agreement::*;
use derivcheck::model::*;
fn main() {
    let ps = vec![
        Particle { acceleration: [0.1, -0.2], s_over_sigma: 1.2, s_over_sigma_rate: 0.3, ..Particle::new([0.1, -0.2], [0.3, 0.1], 1.0) },
        Particle::new([0.5, 0.3], [-0.6, 0.5], 0.7),
        Particle::new([-0.4, 0.2], [0.0, 0.0], 1.3),
    ];
    let scene = Scene::new(1.3, 0.9, Eos::Conformal(Conformal { kappa: 2.5 }), ps).unwrap();
    for p in [[1.3, 0.0, 0.0], [1.7, 0.1, -0.2], [2.5, 0.4, 0.3]] {
        let w = three_ways(&scene, p).unwrap();
        for f in 0..6 {
            println!("{} a={:?} d={:?} fd={:?} fderr={:?} sc={:?}", FIELD_NAMES[f], w.analytic.result.grads[f], w.dual.grads[f], w.fd.result.grads[f], w.fd.error[f], w.analytic.error[f]);
        }
        for d in disagreements(&scene, p, &w) { println!("DIS {} {} {} {:e} {:e} {:e} bound {:e}", d.field, d.component, d.method, d.analytic, d.dual, d.fd, d.bound); }
    }
}
