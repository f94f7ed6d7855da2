//! SPH against an exact solution: particles sampled from Gubser flow (`model::gubser`), and
//! T, ∂_μT (analytic, dual, fd) and the covariant unit normal at every particle within
//! r ≤ 1.2 against the closed form. Two directions of convergence: the spacing Δ → 0 at
//! fixed h/Δ, and h/Δ growing at fixed Δ.

use crate::diff::{analytic, dual, fd};
use crate::model::OwnDensities;
use crate::model::Scene;
use crate::model::gubser::Gubser;
use crate::model::normal::covariant_unit_normal;
use rayon::prelude::*;
use std::time::Instant;

/// The lattice covers |x|, |y| ≤ 2.6; errors are taken where r ≤ 1.2 (far from its edge:
/// 2.6 − 1.2 exceeds every kernel support used).
pub const HALF_WIDTH: f64 = 2.6;
pub const CHECK_RADIUS: f64 = 1.2;

/// The largest and the median of a set of errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stat {
    pub max_rel: f64,
    pub median_rel: f64,
}

fn stat(mut v: Vec<f64>) -> Stat {
    if v.is_empty() {
        return Stat { max_rel: 0.0, median_rel: 0.0 };
    }
    v.sort_by(f64::total_cmp);
    Stat { max_rel: v[v.len() - 1], median_rel: v[v.len() / 2] }
}

#[derive(Clone, Debug)]
pub struct Run {
    pub spacing: f64,
    pub h_ratio: f64,
    pub h: f64,
    pub particles: usize,
    pub checked: usize,
    pub t: Stat,
    /// analytic, dual, fd (Richardson).
    pub grad: [Stat; 3],
    pub normal: Stat,
    /// Wall time of the dual gradient, per checked particle (ns; both cores).
    pub dual_ns_per_particle: f64,
    /// Points where a method's gradient was undefined (none expected).
    pub undefined: usize,
}

/// max_c |g_c − e_c| / Σ_c |e_c|.
pub fn gradient_error(g: [f64; 3], exact: [f64; 3]) -> f64 {
    let l1: f64 = exact.iter().map(|x| x.abs()).sum();
    (0..3).map(|c| (g[c] - exact[c]).abs()).fold(0.0, f64::max) / l1
}

/// The largest component error over the largest exact component.
pub fn normal_error(n: [f64; 3], exact: [f64; 3]) -> f64 {
    let m = exact.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    (0..3).map(|c| (n[c] - exact[c]).abs()).fold(0.0, f64::max) / m
}

/// The checked particle positions of a scene.
pub fn checked_points(scene: &Scene) -> Vec<[f64; 3]> {
    scene
        .particles
        .iter()
        .filter(|p| p.position[0].hypot(p.position[1]) <= CHECK_RADIUS)
        .map(|p| [scene.tau0, p.position[0], p.position[1]])
        .collect()
}

pub fn run(g: &Gubser, spacing: f64, h_ratio: f64) -> Result<Run, crate::error::SceneError> {
    let scene = g.scene(spacing, h_ratio, HALF_WIDTH)?;
    let points = checked_points(&scene);
    // Each path with its own σ_i at τ0, built once (as `derivcheck normals` does).
    let tau = scene.tau0;
    let start = Instant::now();
    let cache = OwnDensities::dual(&scene, tau);
    let dual: Vec<_> = points.par_iter().map(|&p| dual::gradients_with(&scene, p, Some(&cache))).collect();
    let dual_ns = start.elapsed().as_secs_f64() * 1e9 / points.len().max(1) as f64;
    let cache = analytic::own_densities(&scene, tau);
    let an: Vec<_> = points
        .par_iter()
        .map(|&p| analytic::gradients_with(&scene, p, analytic::Fault::None, Some(&cache)).map(|e| e.result))
        .collect();
    let cache = OwnDensities::values(&scene, tau);
    let fdr: Vec<_> = points
        .par_iter()
        .map(|&p| fd::estimate(&scene, p, fd::Stencil::Richardson, Some(&cache)).map(|e| e.result))
        .collect();
    let others = [an, fdr];
    let (mut t, mut grads, mut normals) = (Vec::new(), [Vec::new(), Vec::new(), Vec::new()], Vec::new());
    let mut undefined = 0;
    for (k, &p) in points.iter().enumerate() {
        let (t_exact, g_exact) = g.temperature_gradient(p);
        let rows = [&others[0][k], &dual[k], &others[1][k]];
        for (m, r) in rows.iter().enumerate() {
            match r {
                Ok(f) => grads[m].push(gradient_error(f.grads[0], g_exact)),
                Err(_) => undefined += 1,
            }
        }
        if let Ok(d) = &dual[k] {
            t.push((d.values[0] - t_exact).abs() / t_exact);
            if let (Ok(n), Ok(e)) =
                (covariant_unit_normal(d.grads[0], [0.0; 3]), covariant_unit_normal(g_exact, [0.0; 3]))
            {
                normals.push(normal_error(n.n, e.n));
            }
        }
    }
    let [ga, gd, gf] = grads;
    Ok(Run {
        spacing,
        h_ratio,
        h: scene.h,
        particles: scene.particles.len(),
        checked: points.len(),
        t: stat(t),
        grad: [stat(ga), stat(gd), stat(gf)],
        normal: stat(normals),
        dual_ns_per_particle: dual_ns,
        undefined,
    })
}

/// The observed order between two runs: log(e1/e2) / log(Δ1/Δ2).
pub fn order(e1: f64, e2: f64, d1: f64, d2: f64) -> f64 {
    (e1 / e2).ln() / (d1 / d2).ln()
}
