//! SPH against an exact solution: particles sampled from Gubser flow (`model::gubser`), and
//! T, ∂_μT (analytic, dual, fd) and the covariant unit normal at every particle within
//! r ≤ 1.2 against the closed form. Two directions of convergence: the spacing Δ → 0 at
//! fixed h/Δ, and h/Δ growing at fixed Δ. Each run and each erratum is at one τ0 (the
//! `Gubser`'s): the particles are sampled from the exact solution at that time.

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

/// The scene `derivcheck gubser` measures the errata on (the middle spacing of its default).
pub const ERRATA_SPACING: f64 = 0.05;
pub const ERRATA_H_RATIO: f64 = 1.3;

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
    /// The time the particles are sampled at (the flow's).
    pub tau0: f64,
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
        tau0: g.tau0,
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

/// One failing equation on a Gubser scene: how wrong its printed form is, beside how wrong
/// SPH itself is for the same quantity.
#[derive(Clone, Debug)]
pub struct Erratum {
    /// The time of the scene it is measured on.
    pub tau0: f64,
    pub id: String,
    /// The quantity, as printed on the left.
    pub quantity: String,
    /// The printed line used: the last of the chain the error enters.
    pub line: usize,
    /// max |printed − SPH truth| / max |SPH truth|, over the checked particles.
    pub printed_error: f64,
    /// max |SPH truth − exact| / max |exact|, over the same particles.
    pub sph_error: f64,
}

fn max_norm(v: &crate::eval::Val) -> f64 {
    v.components().iter().fold(0.0f64, |m, n| m.max(n.v.abs()))
}

fn max_diff(a: &crate::eval::Val, b: &crate::eval::Val) -> Option<f64> {
    let (a, b) = (a.components(), b.components());
    (a.len() == b.len()).then(|| a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x.v - y.v).abs())))
}

/// At every `stride`-th checked particle of the scene: the SPH sample, and the same point
/// with the exact solution's fields (none on the axis, where ṽ has no derivative).
fn samples(g: &Gubser, spacing: f64, h_ratio: f64, stride: usize) -> Vec<(crate::eval::Sample, crate::eval::Sample)> {
    use crate::eval::Sample;
    let scene = std::sync::Arc::new(g.scene(spacing, h_ratio, HALF_WIDTH).expect("a valid Gubser scene"));
    let points: Vec<[f64; 3]> = checked_points(&scene).into_iter().step_by(stride.max(1)).collect();
    points
        .par_iter()
        .filter_map(|&pt| {
            let sph = Sample::new(scene.clone(), pt).ok()?;
            let exact = sph.with_fields(g.fields(pt)?);
            Some((sph, exact))
        })
        .collect()
}

/// A scalar equation's two sides at the SPH samples `errata` uses: (the left side from the
/// definitions, the chain's last printed line), for the chain that holds line `line` of
/// equation `id`. None if no such scalar chain exists. What `errata` compares, per point.
pub fn printed_against_truth(
    g: &Gubser,
    spacing: f64,
    h_ratio: f64,
    programs: &[crate::check::program::Program],
    id: &str,
    line: usize,
    stride: usize,
) -> Option<Vec<(f64, f64)>> {
    use crate::eval::{Env, Val};
    let (p, c) = programs.iter().find_map(|p| p.equations.iter().find(|c| c.id == id).map(|c| (p, c)))?;
    let ch = c.chains.iter().find(|ch| ch.steps.iter().any(|s| s.0 == line))?;
    let (Ok(lhs), Some((_, _, Ok(last)))) = (&ch.lhs, ch.steps.last()) else { return None };
    samples(g, spacing, h_ratio, stride)
        .iter()
        .map(|(sph, _)| {
            let eval = |e| Env::new(sph, &p.defs, false).eval(e);
            match (eval(&lhs.expr), eval(&last.expr)) {
                (Ok(Val::S(t)), Ok(Val::S(pr))) => Some((t.v, pr.v)),
                _ => None,
            }
        })
        .collect()
}

/// The errata of a report (its failing numbered equations, each entering at its line)
/// measured on the Gubser scene of `spacing` and `h_ratio`, at every `stride`-th checked
/// particle. A normal's erratum is measured against the normal its preferred correction
/// gives (the report's proposal, re-read from its text).
pub fn errata(
    g: &Gubser,
    spacing: f64,
    h_ratio: f64,
    programs: &[crate::check::program::Program],
    report: &crate::check::findings::Report,
    stride: usize,
) -> Vec<Erratum> {
    use crate::check::findings::Verdict;
    use crate::check::program::ClaimKind;
    use crate::eval::{Env, Sample};
    let samples = samples(g, spacing, h_ratio, stride);
    let mut out = Vec::new();
    for e in report.equations.iter().filter(|e| e.verdict == Verdict::Fails && e.numbered) {
        let (id, Some(enters)) = (&e.id, e.enters) else { continue };
        let enters = &enters;
        let Some((p, c)) = programs.iter().find_map(|p| p.equations.iter().find(|c| &c.id == id).map(|c| (p, c)))
        else {
            continue;
        };
        if let ClaimKind::Normal { components } = &c.kind {
            // The printed normal against the one its preferred correction gives, and the SPH
            // normal against the exact one (both corrected).
            let Ok(rows) = crate::check::normal::components(c, p, components) else { continue };
            let Some(fix) = e.corrections.iter().find(|x| x.preferred && x.holds_on_fresh_samples) else { continue };
            let Some(k_fixed) = rows.rows.iter().position(|r| r.2 == fix.line) else { continue };
            let Some(fixed_row) = crate::check::chain::reread(&fix.latex, p, c) else { continue };
            let (mut e_print, mut e_sph, mut scale) = (0.0f64, 0.0f64, 0.0f64);
            for (sph, exact) in &samples {
                let n = |s: &Sample, corrected: bool| -> Option<[f64; 3]> {
                    let mut v = [0.0; 3];
                    for (k, (row, _, _)) in rows.rows.iter().enumerate() {
                        let row = if corrected && k == k_fixed { &fixed_row } else { *row };
                        let crate::eval::Val::S(x) = Env::new(s, &p.defs, false).eval(row).ok()? else { return None };
                        v[k] = x.v;
                    }
                    Some(v)
                };
                let (Some(a), Some(repaired), Some(exact_repaired)) = (n(sph, false), n(sph, true), n(exact, true))
                else {
                    continue;
                };
                e_print = e_print.max((0..3).map(|k| (a[k] - repaired[k]).abs()).fold(0.0, f64::max));
                e_sph = e_sph.max((0..3).map(|k| (repaired[k] - exact_repaired[k]).abs()).fold(0.0, f64::max));
                scale = scale.max(exact_repaired.iter().fold(0.0f64, |m, x| m.max(x.abs())));
            }
            out.push(Erratum {
                tau0: g.tau0,
                id: id.clone(),
                quantity: format!("n_mu (Eq. {id})"),
                line: *enters,
                printed_error: e_print / scale,
                sph_error: e_sph / scale,
            });
            continue;
        }
        let Some(ch) = c.chains.iter().find(|ch| ch.steps.iter().any(|s| s.0 == *enters)) else { continue };
        let (Ok(lhs), Some((line, _, Ok(last)))) = (&ch.lhs, ch.steps.last()) else { continue };
        let (mut e_print, mut e_sph, mut s_truth, mut s_exact) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut used = 0;
        for (sph, exact) in &samples {
            let truth = Env::new(sph, &p.defs, false).eval(&lhs.expr);
            let printed = Env::new(sph, &p.defs, false).eval(&last.expr);
            let exact_v = Env::new(exact, &p.defs, false).eval(&lhs.expr);
            let (Ok(t), Ok(x)) = (&truth, &exact_v) else { continue };
            if let Ok(pr) = &printed {
                if let Some(d) = max_diff(pr, t) {
                    e_print = e_print.max(d);
                }
            } else {
                continue; // a printed form that cannot be evaluated (Eq. 323's shapes)
            }
            if let Some(d) = max_diff(t, x) {
                e_sph = e_sph.max(d);
            }
            s_truth = s_truth.max(max_norm(t));
            s_exact = s_exact.max(max_norm(x));
            used += 1;
        }
        if used == 0 || s_truth == 0.0 || s_exact == 0.0 {
            continue;
        }
        out.push(Erratum {
            tau0: g.tau0,
            id: id.clone(),
            quantity: p.source(ch.lhs_span).trim().to_string(),
            line: *line,
            printed_error: e_print / s_truth,
            sph_error: e_sph / s_exact,
        });
    }
    out
}
