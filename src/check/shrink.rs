//! Shrinking a failing scene to a minimal one that still fails at the same point, in the
//! spirit of proptest's shrinking: drop particles one at a time, then zero accelerations
//! and (for the bulk case) rates, keeping each step that keeps the failure.

use crate::model::{Particle, Scene};

pub fn shrink(scene: &Scene, _point: [f64; 3], bulk: bool, fails: impl Fn(&Scene) -> bool) -> Scene {
    let mut current = scene.clone();
    let mut i = current.particles.len();
    while i > 0 {
        i -= 1;
        if current.particles.len() == 1 {
            break;
        }
        let keep: Vec<usize> = (0..current.particles.len()).filter(|&j| j != i).collect();
        let candidate = current.subset(&keep);
        if fails(&candidate) {
            current = candidate;
        }
    }
    let simplifications: [fn(&mut Particle); 2] = [|p| p.acceleration = [0.0; 2], |p| p.s_over_sigma_rate = 0.0];
    for (k, simplify) in simplifications.iter().enumerate() {
        if k == 1 && !bulk {
            continue;
        }
        for i in 0..current.particles.len() {
            let mut ps = current.particles.clone();
            simplify(&mut ps[i]);
            if ps[i] == current.particles[i] {
                continue;
            }
            let candidate = current.with_particles(ps);
            if fails(&candidate) {
                current = candidate;
            }
        }
    }
    current
}
