//! Bounds tested both ways: each bounds the error it is meant to bound, and is not much
//! larger than that error. A loose bound passes every soundness test and lets small errata
//! through, so each has a test that fails when it is inflated (issue 12, class 1).
//!
//! - The residual of a line is |L − R| / (S_L + S_R), with S the rounding scales the
//!   evaluator propagates (docs/verdicts.md, "The residual"). The scale rules are pinned exactly: lines
//!   with a planted relative error δ have a residual of δ/k with k derived by hand from the
//!   rules, and a planted error just above / below the tolerance fails / holds.
//! - The analytic path's rounding scales are reached by its actual difference from the dual
//!   path, per field and direction; Richardson's error estimate is reached by its actual
//!   error; the null-surface slack of the unit normal is exactly the first-order change of
//!   the Minkowski square under perturbations within the stated uncertainty.

use crate::common;

use common::{c_dt, normal_document};
use derivcheck::check::findings::{EquationReport, Report, Verdict};
use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::tolerance::tolerance;
use derivcheck::check::verify::{fresh_samples, verify_program};
use derivcheck::diff::agreement::{AGREEMENT_ULPS, FD_ESTIMATE_TRUST};
use derivcheck::diff::{analytic, dual, fd};
use derivcheck::error::NormalError;
use derivcheck::model::normal::{SQUARE_ROUNDING_ULPS, covariant_unit_normal};
use derivcheck::model::random::{SceneOptions, random_points, random_scene, rng};
use derivcheck::model::{FIELD_NAMES, Scene};
use derivcheck::read::document;
use std::sync::OnceLock;

const EPS: f64 = f64::EPSILON;

/// δ as the document prints it (a plain decimal), and the value the reader takes from it.
fn decimal(delta: f64) -> (String, f64) {
    let mut text = format!("{delta:.30}").trim_end_matches('0').to_string();
    if text.ends_with('.') {
        text.push('0');
    }
    let value = text.parse().unwrap();
    (text, value)
}

fn samples() -> &'static (Samples, Samples) {
    static S: OnceLock<(Samples, Samples)> = OnceLock::new();
    S.get_or_init(|| (Samples::random(3, 8, 4), fresh_samples(3, 8)))
}

fn report(text: &str) -> Report {
    let nt = crate::common::notation();
    let doc = document::read(text, "t.md", false, &nt).unwrap();
    let (s, f) = samples();
    verify_program(&Program::new(doc, nt), s, f)
}

fn equation<'a>(r: &'a Report, id: &str) -> &'a EquationReport {
    r.equation(id).unwrap_or_else(|| panic!("no equation {id}"))
}

/// (premise, left side, right side with `D` standing for the planted 1 + δ, and the residual
/// as a function of δ derived from the scale rules).
type Calibration = (&'static str, &'static str, &'static str, fn(f64) -> f64);

/// The scale rules (eval::num): a leaf or constant x has scale |x|; a sum adds its terms'
/// scales; a product ab has s_a|b| + |a|s_b; f(a) has |f'(a)| s_a + |f(a)|; a derivative
/// part ∂f of a·b has s(∂a)|b| + |∂a|s_b + s_a|∂b| + |a|s(∂b), of f(a) |f'|s(∂a) +
/// |f''∂a| s_a + |f'∂a|. Tensors (eval::tensor): a component's scale is the sum of the
/// products of the factors' scales contracted into it, a sum adds them.
const CALIBRATIONS: [Calibration; 10] = [
    // s = D s*/(τγ): τγ has 2|τγ|, its reciprocal 2/|τγ| + 1/|τγ|, the quotient 4|s|,
    // D·(...) 4D|s| + D|s|; the left side |s|. Residual δ|s| / (|s| + 5D|s|).
    ("bulk", "s", "D \\frac{s^*}{\\tau \\gamma}", |d| d / (6.0 + 5.0 * d)),
    // ∂τ(τ²): the part of τ² is |2|·|τ| + |2τ| = 4|τ|; 2τD: 4D|τ| + 2D|τ|; δ·2|τ| / (10|τ| + ...).
    ("bulk", "\\frac{\\partial}{\\partial \\tau} \\left(\\tau^2\\right)", "2 \\tau D", |d| 2.0 * d / (10.0 + 6.0 * d)),
    // √(τ²): τ² has 3τ², the root (1/(2|τ|))·3τ² + |τ| = 2.5|τ|; D·(...) 3.5D|τ|.
    ("bulk", "\\tau", "D \\sqrt{\\tau^2}", |d| d / (4.5 + 3.5 * d)),
    // A sum: τ + γ has τ + γ; D(γ + τ) has 2D(τ + γ).
    ("bulk", "\\tau + \\gamma", "D \\left(\\gamma + \\tau\\right)", |d| d / (3.0 + 2.0 * d)),
    // A contraction: g_{μν}g^{μν} sums four products of scale 1: 4; 4D: 4D.
    ("tensor", "g_{\\mu\\nu} g^{\\mu\\nu}", "4 D", |d| 4.0 * d / (8.0 + 4.0 * d)),
    // |τ|: 1·|τ| + |τ|; Dτ: 2D|τ|.
    ("bulk", "|\\tau|", "D \\tau", |d| d / (4.0 + 2.0 * d)),
    // A fractional power: τ^{3/2} has (3/2 + 1)|τ^{3/2}|; τ√τ: |τ|^{3/2}(1 + 3/2), D·(...) 3.5D.
    ("bulk", "\\tau^{3/2}", "D \\tau \\sqrt{\\tau}", |d| d / (6.0 + 3.5 * d)),
    // The product rule on the parts: ∂τ(τ·τ) has 0 + 1·|τ| + |τ|·1 + 0 = 2|τ|; 2τD 6D|τ|.
    ("bulk", "\\frac{\\partial}{\\partial \\tau} \\left(\\tau \\tau\\right)", "2 \\tau D", |d| {
        2.0 * d / (8.0 + 6.0 * d)
    }),
    // The chain rule on a fractional power's part: ∂τ τ^{3/2} has |f''|·1·|τ| + |f'| =
    // (3/4 + 3/2)√τ; 3/2 has 3·½ + 3·(¼·2 + ½) = 4.5, √τ 1.5√τ, their product 6.75√τ,
    // D·(...) 8.25D√τ.
    ("bulk", "\\frac{\\partial}{\\partial \\tau} \\tau^{3/2}", "\\frac{3}{2} \\sqrt{\\tau} D", |d| {
        1.5 * d / (10.5 + 8.25 * d)
    }),
    // An integer power past 2, where f'' = p(p − 1)x^{p−2} is not 2: ∂τ τ³ has |6τ|·|τ| +
    // |3τ²| = 9τ²; 3τ² has 3τ² + 3·3τ² = 12τ², D·(...) 15Dτ². δ·3τ² / (24τ² + ...).
    ("bulk", "\\frac{\\partial}{\\partial \\tau} \\tau^3", "3 \\tau^2 D", |d| 3.0 * d / (24.0 + 15.0 * d)),
];

fn planted(premise: &str, lhs: &str, rhs: &str, delta_text: &str, id: &str) -> String {
    let rhs = rhs.replace('D', &format!("\\left(1 + {delta_text}\\right)"));
    format!("<!-- derivcheck: premise = {premise} -->\n$${lhs} = {rhs} \\tag{{{id}}}$$\n")
}

/// Each rule's residual is what the rules say, to within the rounding the tolerance
/// allows: a scale inflated or deflated by any factor moves it off.
#[test]
fn residuals_of_planted_errors_follow_the_scale_rules() {
    let (text, delta) = decimal(1e-9);
    for (k, (premise, lhs, rhs, expected)) in CALIBRATIONS.iter().enumerate() {
        let r = report(&planted(premise, lhs, rhs, &text, &format!("c{k}")));
        let e = equation(&r, &format!("c{k}"));
        let got = e.lines[0].max_rel_residual;
        let want = expected(delta);
        assert!((got - want).abs() <= tolerance(), "{lhs} = {rhs}: residual {got:e}, the rules give {want:e}");
    }
}

/// The rank-2 projector Δ^μ_μ: Δ^{μν} = g^{μν} − u^μu^ν lowered through the metric has
/// trace scale Σ_μ (1 + |u^μ u_μ|) = 4 + (2γ² − 1) in both metrics; the worst sample is the
/// one with the smallest γ.
#[test]
fn a_defined_tensor_raised_and_lowered_follows_the_scale_rules() {
    let (text, delta) = decimal(1e-9);
    let r = report(&planted("tensor", "\\Delta^\\mu_\\mu", "3 D", &text, "t"));
    let got = equation(&r, "t").lines[0].max_rel_residual;
    let gamma = samples().0.projector.iter().map(|c| c.gamma).fold(f64::INFINITY, f64::min);
    let want = 3.0 * delta / (3.0 + 2.0 * gamma * gamma + 3.0 * (1.0 + delta));
    assert!((got - want).abs() <= tolerance(), "residual {got:e}, the rules give {want:e} (γ_min = {gamma})");
}

/// The tolerance decides: a planted error twice the tolerance fails, half of it holds (in
/// a sum, a product, a quotient and a contraction).
#[test]
fn an_error_just_above_the_tolerance_fails_and_just_below_holds() {
    for (premise, lhs, rhs, expected) in &CALIBRATIONS {
        // δ for a residual of `factor` tolerances, from the rule's k (δ/k to first order).
        let k_rule = 1e-9 / expected(1e-9);
        for (factor, verdict) in [(2.0, Verdict::Fails), (0.5, Verdict::Holds)] {
            let (text, _) = decimal(factor * k_rule * tolerance());
            let r = report(&planted(premise, lhs, rhs, &text, "e"));
            let e = equation(&r, "e");
            assert_eq!(e.verdict, verdict, "{lhs} = {rhs} with δ = {text}: residual {:e}", e.lines[0].max_rel_residual);
        }
    }
}

fn quantile(mut v: Vec<f64>, p: f64) -> f64 {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p) as usize]
}

/// `scenes` random relativistic bulk scenes (speeds to 0.95, τ0 from 0.2 to 10; seed 5)
/// with four points each.
fn relativistic_points(scenes: usize) -> Vec<(Scene, Vec<[f64; 3]>)> {
    let mut r = rng(5);
    (0..scenes)
        .map(|_| {
            let scene = random_scene(&mut r, SceneOptions { max_particles: 24, bulk: true, max_speed: 0.95 });
            let points = random_points(&scene, &mut r, 4);
            (scene, points)
        })
        .collect()
}

/// The analytic rounding scales, field by field and direction by direction: the actual
/// difference from the dual path never exceeds AGREEMENT_ULPS ε times the scale (sound),
/// and reaches at least ε/8 times it somewhere in ~600 components (not inflated: a term
/// of the scale grown tenfold where it dominates would leave every difference below).
/// Measured (seed 5, 150 scenes): the largest differences are 0.28 to 0.63 ε·scale.
#[test]
fn analytic_rounding_scales_are_reached_by_the_actual_differences() {
    let mut ratios = vec![vec![Vec::new(); 3]; 6];
    for (scene, points) in relativistic_points(150) {
        for p in points {
            let (Ok(a), Ok(d)) = (analytic::gradients(&scene, p), dual::gradients(&scene, p)) else { continue };
            for f in 0..6 {
                for k in 0..3 {
                    let diff = (a.result.grads[f][k] - d.grads[f][k]).abs();
                    if diff > 0.0 {
                        ratios[f][k].push(diff / (EPS * a.error[f][k]));
                    }
                }
            }
        }
    }
    for (f, per) in ratios.iter().enumerate() {
        for (k, v) in per.iter().enumerate() {
            let worst = v.iter().cloned().fold(0.0, f64::max);
            assert!(v.len() > 200, "{} {k}: {} differences", FIELD_NAMES[f], v.len());
            assert!(worst <= AGREEMENT_ULPS, "{} {k}: {worst}", FIELD_NAMES[f]);
            assert!(worst >= 1.0 / 8.0, "{} {k}: the largest difference is {worst} ε·scale", FIELD_NAMES[f]);
        }
    }
}

/// The analytic values and rounding scales are homogeneous as the fields are, in the
/// particles' weights ν (σ*, s* linear in ν; ṽ's ν_i/σ_i and so γ of degree 0) and in their
/// (s/σ)_i with its rate (s* linear, σ*, ṽ, γ untouched); s = s*/(τγ) follows s*. With
/// either times 2¹⁰ (exact in binary) each value, derivative and scale comes out exactly
/// 2¹⁰ times or exactly 1 times itself. T = T(s) is not homogeneous. A scale term that
/// divides by ν or s/σ where it should multiply is off by 2²⁰ here, however small its share
/// of the sum when ν and s/σ are near 1.
#[test]
fn analytic_scales_are_homogeneous_in_the_weights_and_entropy_ratios() {
    let k = 1024.0;
    let mut compared = 0;
    for (scene, points) in relativistic_points(30) {
        let scaled = |f: &dyn Fn(&mut derivcheck::model::Particle)| {
            let mut ps = scene.particles.clone();
            ps.iter_mut().for_each(f);
            Scene::new(scene.tau0, scene.h, scene.eos.clone(), ps).unwrap()
        };
        let heavy = scaled(&|p| p.nu *= k);
        let entropic = scaled(&|p| {
            p.s_over_sigma *= k;
            p.s_over_sigma_rate *= k;
        });
        // Degrees of s, s*, σ*, ṽ, γ (FIELD_NAMES 1..6).
        for (other, degrees) in [(&heavy, [k, k, k, 1.0, 1.0]), (&entropic, [k, k, 1.0, 1.0, 1.0])] {
            for &p in &points {
                let (Ok(a), Ok(b)) = (analytic::gradients(&scene, p), analytic::gradients(other, p)) else { continue };
                compared += 1;
                for (f, degree) in (1..6).zip(degrees) {
                    let name = FIELD_NAMES[f];
                    assert_eq!(b.result.values[f], degree * a.result.values[f], "{name} at {p:?}");
                    assert_eq!(b.value_error[f], degree * a.value_error[f], "{name}'s value scale at {p:?}");
                    for c in 0..3 {
                        assert_eq!(b.result.grads[f][c], degree * a.result.grads[f][c], "{name} {c} at {p:?}");
                        assert_eq!(b.error[f][c], degree * a.error[f][c], "{name} {c}'s scale at {p:?}");
                    }
                }
            }
        }
    }
    assert!(compared > 120, "{compared} points");
}

/// Two rules the analytic scales follow by construction, checked on the relativistic scenes:
/// a value's rounding scale is at least its magnitude (a sum of positive terms, σ* and s*,
/// is at least the sum: each kernel value enters with the scale of the numbers it comes
/// from), and s = s*/(τγ) takes its scales from s*'s and γ's by the quotient rule, exactly
/// (rel_γ = γ's value scale over γ):
///   vs(s)  = vs(s*)/(τγ) + s rel_γ + s
///   ds_k(s) = ds_k(s*)/(τγ) + |∂_k s*| rel_γ/(τγ) + [k = τ] vs(s)/τ + vs(s) |∂_k γ|/γ
///             + s ds_k(γ)/γ + s |∂_k γ| rel_γ/γ + |∂_k s|
/// The terms of γ's value scale never dominate ds(s), even at γ ≈ 40 (a term 10³ times too
/// large moves no difference of the tightness test above): only the rule itself sees them.
#[test]
fn analytic_value_scales_bound_the_values_and_s_composes_its_scales() {
    let (s, s_star, gamma) = (1, 2, 5);
    let mut compared = 0;
    for (scene, points) in relativistic_points(30) {
        for p in points {
            let Ok(a) = analytic::gradients(&scene, p) else { continue };
            compared += 1;
            let (v, d) = (a.result.values, a.result.grads);
            for f in 0..6 {
                assert!(a.value_error[f] >= v[f].abs(), "{}: {} < {}", FIELD_NAMES[f], a.value_error[f], v[f]);
            }
            let (tau, g, sv) = (p[0], v[gamma], v[s]);
            let rel_g = a.value_error[gamma] / g;
            let vs = a.value_error[s_star] / (tau * g) + sv * rel_g + sv;
            assert_eq!(a.value_error[s], vs, "at {p:?}");
            for k in 0..3 {
                let ds = a.error[s_star][k] / (tau * g)
                    + d[s_star][k].abs() / (tau * g) * rel_g
                    + if k == 0 { vs / tau } else { 0.0 }
                    + vs * d[gamma][k].abs() / g
                    + sv * a.error[gamma][k] / g
                    + sv * d[gamma][k].abs() * rel_g / g
                    + d[s][k].abs();
                assert_eq!(a.error[s][k], ds, "{k} at {p:?}");
            }
        }
    }
    assert!(compared > 60, "{compared} points");
}

/// One particle's σ* and s* value scales: the kernel value plus its sensitivity to the
/// separation times the size of the numbers the separation is formed from (|x| + |y| and
/// the particle's p_i, v_i Δ, a_i Δ²/2), times ν (and (s/σ)_i) — to the rounding of those
/// few operations, not a 1.5× W more (or less).
#[test]
fn one_particles_value_scales_are_its_kernel_and_the_separations_sensitivity() {
    use derivcheck::model::Particle;
    let particle = Particle {
        acceleration: [0.2, -0.3],
        s_over_sigma: 1.7,
        s_over_sigma_rate: 0.1,
        ..Particle::new([0.25, -0.5], [0.6, 0.3], 1.3)
    };
    let scene = Scene::new(1.5, 0.8, common::conformal(2.5), vec![particle.clone()]).unwrap();
    let p = [2.2, 0.9, -0.1];
    let dt = p[0] - scene.tau0;
    let r = particle.position_at(dt);
    let d = [p[1] - r[0], p[2] - r[1]];
    let kernel = scene.kernel();
    let (w, grad) = (kernel.w(d), kernel.grad(d));
    assert!(w > 0.0);
    let pos = p[1].abs()
        + p[2].abs()
        + (0..2)
            .map(|k| {
                particle.position[k].abs()
                    + (particle.velocity[k] * dt).abs()
                    + (0.5 * particle.acceleration[k] * dt * dt).abs()
            })
            .sum::<f64>();
    let want = particle.nu * (w + grad[0].hypot(grad[1]) * pos);
    let a = analytic::gradients(&scene, p).unwrap();
    let sos = particle.s_over_sigma_at(dt);
    for (f, want) in [(3, want), (2, sos * want)] {
        let got = a.value_error[f];
        assert!((got - want).abs() <= 16.0 * EPS * want, "{}: {got} vs {want}", FIELD_NAMES[f]);
    }
}

/// Richardson's estimate both ways: the actual error exceeds the trust factor the checks
/// allow it (FD_ESTIMATE_TRUST, 10×) nowhere, and at the 99th percentile reaches a quarter of
/// the estimate (measured 0.29). A quarter is what a cleanly converging component gives: for
/// an h² sequence shrinking by 2 the remaining error is a third of the last change, the
/// estimate TAIL = 4/3 of it. An estimate grown threefold fails.
#[test]
fn richardson_estimate_is_reached_by_its_actual_error() {
    let mut ratios = Vec::new();
    for (scene, points) in relativistic_points(60) {
        for p in points {
            let (Ok(x), Ok(d)) = (fd::richardson(&scene, p), dual::gradients(&scene, p)) else { continue };
            for f in 0..6 {
                for k in 0..3 {
                    ratios.push((x.result.grads[f][k] - d.grads[f][k]).abs() / x.error[f][k]);
                }
            }
        }
    }
    assert!(ratios.len() > 2000);
    assert!(quantile(ratios.clone(), 1.0) <= FD_ESTIMATE_TRUST);
    let p99 = quantile(ratios, 0.99);
    assert!(p99 >= 0.25, "99th percentile of actual/estimate: {p99}");
}

/// The null-surface slack is the first-order change of (∂τT)² − (∂xT)² − (∂yT)² when each
/// component moves within its uncertainty, plus the square's rounding: perturbations
/// aligned with the gradient's signs reach it, so a surface just outside it has a normal
/// and one just inside does not.
#[test]
fn null_surface_slack_is_the_reachable_change_of_the_square() {
    let (a, u) = (0.8f64, 1e-6);
    for b in [0.3f64, -0.5] {
        let grad_unc = [u, u, 0.0];
        let slack = 2.0 * (a.abs() + b.abs()) * u + SQUARE_ROUNDING_ULPS * EPS * (a * a + b * b);
        // The perturbation that reaches it: δτ = −u sign(a), δx = +u sign(b).
        let moved = [a - u * a.signum(), b + u * b.signum()];
        let change = (a * a - b * b) - (moved[0] * moved[0] - moved[1] * moved[1]);
        assert!(change <= slack && change >= 0.99 * (slack - SQUARE_ROUNDING_ULPS * EPS * (a * a + b * b)));
        for (factor, ok) in [(1.05, true), (0.95, false)] {
            // The τ component that makes the Minkowski square `factor` × its own slack.
            let slack_at = |t: f64| 2.0 * (t.abs() + b.abs()) * u + SQUARE_ROUNDING_ULPS * EPS * (t * t + b * b);
            let mut t = b.abs();
            for _ in 0..50 {
                t = (b * b + factor * slack_at(t)).sqrt();
            }
            let (grad, s) = ([t, b, 0.0], slack_at(t));
            let m2 = t * t - b * b;
            let r = covariant_unit_normal(grad, grad_unc);
            assert_eq!(r.is_ok(), ok, "square {m2:e} against slack {s:e}: {r:?}");
            if !ok {
                assert!(matches!(r, Err(NormalError::NullSurface { .. })));
            }
        }
    }
}

/// With exact input the slack is the square's own rounding, SQUARE_ROUNDING_ULPS ε |∂T|²:
/// ∂T = (1 + jε, 1, 0) has the Minkowski square 2jε exactly and |∂T|² ≈ 2, so j below the
/// ulps is a null surface and j above has a normal — also at any power-of-two scale of ∂T
/// (the slack scales with |∂T|², not against it).
#[test]
fn the_slack_of_an_exact_gradient_is_the_squares_rounding() {
    let ulps = SQUARE_ROUNDING_ULPS as i32;
    for scale in [1.0, 2f64.powi(40), 2f64.powi(-40)] {
        for j in [ulps - 1, ulps + 1] {
            let grad = [(1.0 + j as f64 * EPS) * scale, scale, 0.0];
            let r = covariant_unit_normal(grad, [0.0; 3]);
            assert_eq!(r.is_ok(), j > ulps, "j = {j} at scale {scale:e}: {r:?}");
        }
    }
}

/// The normal's properties are judged against the verdict tolerance widened by ∇T's own
/// relative rounding (a unit normal c∇T carries it into every n·t): tol = tolerance ×
/// Σ_k scale(∂_kT)/|∇T| (≥ 1, since each scale includes |∂_kT|; measured ≥ 48 here). A planted error δ in n_τ gives n·t = δ n_τ t_τ, so the δ
/// predicted to reach the tolerance at the worst sample decides the verdict: 1.1× fails,
/// 0.9× holds.
#[test]
fn a_planted_error_in_the_normal_is_judged_by_the_widened_tolerance() {
    use derivcheck::check::normal::tangents;
    let text = |delta: &str| {
        let n_tau = format!("\\left(1 + {delta}\\right) {}", c_dt("\\tau"));
        normal_document([("n_\\tau", &n_tau), ("n_x", &c_dt("x")), ("n_y", &c_dt("y"))])
    };
    let (s, _) = samples();
    // The predicted residual per unit δ, in tolerances, at the worst sample.
    let per_delta = s
        .ideal
        .iter()
        .chain(&s.bulk)
        .map(|x| {
            let grad = x.sample.fields.grads[0];
            let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            let tol = tolerance() * x.sample.rounding[0].iter().sum::<f64>() / norm;
            tangents(grad).iter().map(|t| (grad[0] / norm * t[0]).abs() / tol).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    for (factor, verdict) in [(0.0, Verdict::Holds), (1.1, Verdict::Fails), (0.9, Verdict::Holds)] {
        let (delta, _) = decimal(factor / per_delta);
        let r = report(&text(&delta));
        let e = equation(&r, "307");
        assert_eq!(e.verdict, verdict, "δ = {delta} ({factor} tolerances): {:?}", e.max_rel_residual);
    }
}

/// Samples where ∇T is zero or its square overflows have no normal: they are left out of
/// the normal's checks (a zero norm would make their tolerance infinite).
#[test]
fn samples_without_a_normal_are_left_out() {
    use derivcheck::check::normal::prepare;
    let (s, _) = samples();
    let base = &s.ideal[0];
    assert_eq!(prepare(&[base]).len(), 1);
    for grad in [[0.0; 3], [1e200, 0.0, 0.0]] {
        let mut x = base.clone();
        x.sample.fields.grads[0] = grad;
        assert!(prepare(&[&x]).is_empty(), "{grad:?}");
    }
}

/// The fixed stencils' estimates are a priori (derivatives of order |f|/L^k), orders of
/// magnitude rather than bounds (docs/developing.md, "Bounds tested both ways"): their median
/// ratio to the actual error lies within two decades of 1 on either side (measured 1.7e-2
/// central, 3.7e-2 five-point), so an estimate grown or shrunk a hundredfold is seen.
#[test]
fn fixed_stencil_estimates_are_right_in_order_of_magnitude() {
    let (mut central, mut five) = (Vec::new(), Vec::new());
    for (scene, points) in relativistic_points(40) {
        for p in points {
            let Ok(d) = dual::gradients(&scene, p) else { continue };
            for (out, est) in [(&mut central, fd::central(&scene, p)), (&mut five, fd::five_point(&scene, p))] {
                let Ok(x) = est else { continue };
                for f in 0..6 {
                    for k in 0..3 {
                        out.push((x.result.grads[f][k] - d.grads[f][k]).abs() / x.error[f][k]);
                    }
                }
            }
        }
    }
    for (name, v) in [("central", central), ("five-point", five)] {
        let median = quantile(v, 0.5);
        assert!((1e-2..=1e2).contains(&median), "{name}: median actual/estimate {median:e}");
    }
}

/// `a + b` exactly, as a pair (rounded sum, its error): Knuth's TwoSum.
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `x y` exactly, as a pair (rounded product, its error): TwoProd by a fused multiply-add.
fn prod(x: f64, y: f64) -> (f64, f64) {
    let p = x * y;
    (p, x.mul_add(y, -p))
}

/// `x0 + v0 Δ + a Δ²/2` in double-double arithmetic (error ~1e-32 relative), rounded once.
fn exact_motion(x0: f64, v0: f64, a: f64, dt: f64) -> f64 {
    let (h1, l1) = prod(v0, dt);
    let (h2, l2) = prod(0.5 * a, dt);
    let (h2, l2) = {
        let (p, e) = prod(h2, dt);
        (p, e + l2 * dt)
    };
    let (s, e) = two_sum(x0, h1);
    let (s, e2) = two_sum(s, h2);
    s + (e + e2 + l1 + l2)
}

/// A trajectory anchored far back: each particle reached its place near the origin at
/// τ = 30001 from τ0 = 1, starting ~3,000 away and moving further off before its acceleration
/// brought it back (x0 and v0Δ of one sign, aΔ²/2 of the other), so that its position at τ is
/// a cancellation of numbers ~10⁴ times its size. The exact same state anchored at τ0 = τ
/// (positions and velocities from double-double arithmetic) has exactly the same fields; the
/// computed ones differ only by the rounding of the history. The far-anchored scene's analytic
/// scales must cover that difference, and the difference must exceed what the re-anchored
/// scene's scales alone allow: the history's rounding is real (measured: up to ~1,100 ε times
/// the re-anchored scales, 0.02 ε times the far-anchored ones), so a scale that lost a term of
/// the history (or cancelled the acceleration term against the others) is too small.
#[test]
fn rounding_of_a_long_history_is_in_the_analytic_scales() {
    use derivcheck::diff::agreement::rounding_bound;
    use derivcheck::model::Particle;
    let (tau0, tau, h) = (1.0, 30001.0, 0.8);
    let dt: f64 = tau - tau0;
    let (mut far, mut near) = (Vec::new(), Vec::new());
    for k in 0..7 {
        let angle = k as f64 * 0.9;
        let q = [0.55 * angle.cos() * (k as f64 / 7.0), 0.5 * angle.sin() * (k as f64 / 7.0)];
        let u = [0.42 + 0.03 * k as f64, 0.0];
        // aΔ between u and 2u: v0 = u − aΔ < 0 and x0 = q − uΔ + aΔ²/2 < 0.
        let a = [1.5 * u[0] / dt * (1.0 + 0.01 * k as f64), 0.0];
        let v0 = [0, 1].map(|c| u[c] - a[c] * dt);
        let x0 = [0, 1].map(|c| q[c] - v0[c] * dt - 0.5 * a[c] * dt * dt);
        let nu = 1.0 + 0.05 * k as f64;
        far.push(Particle { acceleration: a, ..Particle::new(x0, v0, nu) });
        let at_tau = [0, 1].map(|c| exact_motion(x0[c], v0[c], a[c], dt));
        let v_at_tau = [0, 1].map(|c| {
            let (p, e1) = prod(a[c], dt);
            let (s, e2) = two_sum(v0[c], p);
            s + (e2 + e1)
        });
        near.push(Particle { acceleration: a, ..Particle::new(at_tau, v_at_tau, nu) });
    }
    assert!(far.iter().all(|p| p.position[0] < -0.05 * dt && p.velocity[0] * dt < -0.15 * dt), "the history cancels");
    let far = Scene::new(tau0, h, common::conformal(2.5), far).unwrap();
    let near = Scene::new(tau, h, common::conformal(2.5), near).unwrap();
    let (mut beyond_near, mut checked) = (0, 0);
    for point in [[tau, 0.05, 0.02], [tau, -0.2, 0.1], [tau, 0.15, -0.25]] {
        let (a, b) = (analytic::gradients(&far, point).unwrap(), analytic::gradients(&near, point).unwrap());
        for f in 0..6 {
            for k in 0..3 {
                let diff = (a.result.grads[f][k] - b.result.grads[f][k]).abs();
                let bound = rounding_bound(a.error[f][k] + b.error[f][k]);
                assert!(diff <= bound, "{} {k} at {point:?}: {diff:e} > {bound:e}", FIELD_NAMES[f]);
                beyond_near += usize::from(diff > rounding_bound(2.0 * b.error[f][k]));
                checked += 1;
            }
        }
    }
    assert!(beyond_near > 0, "no difference of {checked} exceeds the re-anchored scales: the history did not round");
}

/// The case `agreement::analytic_dual_fd_agree_bulk` found (tests/suite/agreement.proptest-
/// regressions): a point alone in one particle's support, 2.5·10⁻⁶ inside its edge q = 2 (the
/// knot reached at τ − 2.53·10⁻⁶, where the support ends, so Richardson's first step that fits
/// is 1.5·10⁻⁶ and no stencil reaches the knot). There T ∝ W^{1/3} ∝ 2 − q is a cancellation:
/// T ≈ 2.9·10⁻⁶ rounds by ~5·10⁻¹⁶, 10⁴ times the fd model's 32 ε|T|. Its noise happened to
/// agree between three fine rows, and with the model's rounding the estimate was 3.8·10⁻¹⁰
/// against an actual error of 2.0·10⁻⁷. The tableau now measures the rounding in its finest
/// rows: the estimate of ∂τT bounds its error (measured 1.23·10⁻⁹ against 2.6·10⁻¹⁰), and is
/// within FD_ESTIMATE_TRUST of it the other way too — the factor the checks trust an estimate
/// to, so an estimate grown past it would hide fd errors of the size it claims to cover.
#[test]
fn richardson_beside_the_support_edge_bounds_its_rounding() {
    use derivcheck::model::{Particle, fields};
    let at_rest = Particle { s_over_sigma: 0.5, ..Particle::new([0.0, 0.0], [0.0, 0.0], 0.3) };
    let moving = Particle {
        acceleration: [-0.04317703247033141, -0.05623405000233367],
        s_over_sigma: 0.5,
        ..Particle::new([-0.14160330627234805, -0.07102179912740798], [-0.3382567850559189, 0.3127518379417811], 0.3)
    };
    let scene = Scene::new(0.2, 0.3, common::conformal(0.5), vec![at_rest, moving]).unwrap();
    let p = [0.24646968809410974, -0.7522272687448448, -0.13492171883559814];
    let t = |tau: f64| fields(&scene, tau, p[1], p[2]).map(|f| f.T);
    // The cause: past the knot the point leaves every support, and T's rounding is far above
    // the model (its largest deviation from the tangent over 64 points within ±10⁻⁹).
    assert!(t(p[0] - 2.6e-6).is_err() && t(p[0] - 2.5e-6).is_ok());
    let d = dual::gradients(&scene, p).unwrap();
    let t0 = t(p[0]).unwrap();
    let noise = (0..64)
        .map(|j| {
            let tau = p[0] + (j as f64 - 31.5) * 3.1e-11;
            (t(tau).unwrap() - t0 - d.grads[0][0] * (tau - p[0])).abs()
        })
        .fold(0.0, f64::max);
    assert!(noise > 1e3 * 32.0 * EPS * t0, "noise {noise:e}, T = {t0:e}");
    let x = fd::richardson(&scene, p).unwrap();
    for f in 0..6 {
        for k in 0..3 {
            let err = (x.result.grads[f][k] - d.grads[f][k]).abs();
            assert!(err <= x.error[f][k], "{} {k}: error {err:e} > estimate {:e}", FIELD_NAMES[f], x.error[f][k]);
        }
    }
    let (err, est) = ((x.result.grads[0][0] - d.grads[0][0]).abs(), x.error[0][0]);
    assert!(est <= FD_ESTIMATE_TRUST * err, "∂τT: estimate {est:e} against an error of {err:e}");
}
