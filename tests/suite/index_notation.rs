//! Index notation on the fields (issue 25): a document of right and planted-wrong steps
//! (tests/documents/index.md) with its expected verdicts, lines, components and corrections;
//! each construct against an independent value — the Milne Christoffel symbols by hand, the
//! second derivatives of the model's generic field definitions on num-dual's hyper-dual
//! numbers and, a third way, by Ridders' extrapolation of the dual gradients; the Laplacian of
//! the kernel on both sides of its knots against the cubic spline's closed form; and the
//! rounding scales of the second-order parts, tested both ways.

use derivcheck::check::findings::{Report, Verdict};
use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::tolerance::tolerance;
use derivcheck::check::verify::{fresh_samples, verify_program};
use derivcheck::eval::{Env, Num, Sample, Val};
use derivcheck::model::random::{SceneOptions, random_points, random_scene, rng};
use derivcheck::model::{FIELD_NAMES, Particle, Scene, fields};
use derivcheck::read::document;
use derivcheck::read::lex::lex;
use derivcheck::read::parse::parse_side;
use num_dual::{Dual64, HyperDual64};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::{Arc, OnceLock};

fn report() -> &'static Report {
    static R: OnceLock<Report> = OnceLock::new();
    R.get_or_init(|| {
        let nt = crate::common::notation();
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/documents/index.md");
        let p = Program::new(document::load(&path, &nt).unwrap(), nt);
        verify_program(&p, &Samples::random(7, 16, 4), &fresh_samples(7, 16))
    })
}

fn verdict(id: &str) -> (Verdict, Option<usize>) {
    let e = report().equation(id).unwrap_or_else(|| panic!("no equation {id}"));
    (e.verdict, e.enters)
}

fn corrections(id: &str) -> Vec<(String, String)> {
    let e = report().equation(id).unwrap();
    assert!(e.corrections.iter().all(|c| c.holds_on_fresh_samples && c.reread), "{id}: {:#?}", e.corrections);
    e.corrections.iter().map(|c| (c.edits.join("; "), c.latex.clone())).collect()
}

const HOLDS: (Verdict, Option<usize>) = (Verdict::Holds, None);
const FAILS_1: (Verdict, Option<usize>) = (Verdict::Fails, Some(1));

#[test]
fn the_metric_and_its_christoffel_symbols() {
    for id in ["g1", "g2", "g4", "g6", "g7", "g8", "g9"] {
        assert_eq!(verdict(id), HOLDS, "{id}");
    }
    assert_eq!(verdict("g3"), FAILS_1);
    // A sign slip in the Christoffel formula: the component is named, the sign repaired.
    assert_eq!(verdict("g5"), FAILS_1);
    let g5 = report().equation("g5").unwrap();
    assert_eq!(g5.lines[0].component.as_deref(), Some("\\lambda = \\tau, \\mu = \\eta, \\nu = \\eta"));
    assert!(corrections("g5").iter().any(|(what, _)| what == "flip the sign of `\\partial_\\sigma g_{\\mu\\nu}`"));
    // The metric is a field: its ∂_τ is not zero (g_ηη = −τ²), its covariant derivative is.
    assert_eq!(verdict("g10"), FAILS_1);
    assert_eq!(
        report().equation("g10").unwrap().lines[0].component.as_deref(),
        Some("\\lambda = \\tau, \\mu = \\eta, \\nu = \\eta")
    );
}

#[test]
fn derivatives_of_the_fields_and_the_unit_normal() {
    for id in ["f1", "f2", "f4", "f5", "n2", "n4", "n7"] {
        assert_eq!(verdict(id), HOLDS, "{id}");
    }
    for id in ["n1", "n3"] {
        assert_eq!(verdict(id), (Verdict::Definition, None), "{id}");
    }
    // ∂^x = −∂_x in the metric (+,−,−,−): a sign, repaired.
    assert_eq!(verdict("f3"), FAILS_1);
    assert!(corrections("f3").iter().any(|(_, latex)| latex == "-\\frac{\\partial T}{\\partial x}"));
    // The error relative to the truth, for small quantities too (∂^x = −∂_x: off by 200%).
    for id in ["f3", "f7"] {
        assert_eq!(verdict(id), FAILS_1, "{id}");
        let rel = report().equation(id).unwrap().lines[0].rel_error;
        assert!(rel.is_some_and(|x| (x - 2.0).abs() < 1e-9), "{id}: {rel:?}");
    }
    // Free indices that differ break index notation: refused, naming them.
    assert_eq!(verdict("f6").0, Verdict::NotCheckable);
    let note = report().equation("f6").unwrap().lines[0].note.clone().unwrap_or_default();
    assert!(note.contains("\\mu") && note.contains("\\nu") && note.contains("ill-formed"), "{note}");
    // An index twice in the same position is not a contraction: named, not guessed.
    assert_eq!(verdict("n5").0, Verdict::NotCheckable);
    let why = report().equation("n5").unwrap().reason.clone().unwrap_or_default();
    assert!(why.contains("\\mu appears twice as a lower index"), "{why}");
    // Eq. 307's n_y as the excerpt prints it fails, and the correction is the sign.
    assert_eq!(verdict("n6"), FAILS_1);
    assert!(corrections("n6").iter().any(|(what, _)| what.starts_with("flip the sign")));
}

#[test]
fn divergence_laplacian_and_covariant_derivatives() {
    for id in ["l1", "l2", "l4", "l5", "l7", "c2", "c3", "c6", "p1"] {
        assert_eq!(verdict(id), HOLDS, "{id}");
    }
    // ∂_i ∂^i = −∇² (a spatial index moved through the metric).
    assert_eq!(verdict("l3"), FAILS_1);
    assert_eq!(verdict("l6"), FAILS_1);
    // A missing Christoffel term. Against D_μV^μ itself no correction is offered (turning the
    // line into its left side would restate the claim); against the divergence written out,
    // the correction is the covariant derivative.
    assert_eq!(verdict("c4"), FAILS_1);
    assert!(corrections("c4").is_empty(), "{:?}", corrections("c4"));
    // Nor once products are taken as products (τ·(1/τ) cancels) or D_μ of a scalar as ∂_μ:
    // both edits below would restate the left side (a new user's report).
    let r = crate::common::verify_text(
        "<!-- derivcheck: premise = bulk -->\n$$V^\\mu \\equiv \\partial^\\mu T \\tag{V}$$\n\n$$D_\\mu V^\\mu = \\frac{1}{\\tau} \\partial_\\mu V^\\mu \\tag{a}$$\n\n$$D_\\mu D^\\mu T = \\partial_\\mu \\partial^\\mu T \\tag{b}$$\n",
        7,
        8,
    );
    for id in ["a", "b"] {
        let e = r.equation(id).unwrap();
        assert_eq!(e.verdict, Verdict::Fails, "{id}");
        assert!(e.corrections.is_empty(), "{id}: {:?}", e.corrections);
    }
    // The other way: a D_μ where ∂_μ belongs (the Γ term written out beside it as well).
    assert_eq!(verdict("c4c"), FAILS_1);
    assert!(
        corrections("c4c").iter().any(|(what, latex)| what.contains("by the partial derivative")
            && latex == "\\partial_{\\mu} V^\\mu + \\frac{1}{\\tau} V^\\tau"),
        "{:?}",
        corrections("c4c")
    );
    assert_eq!(verdict("c4b"), FAILS_1);
    assert!(corrections("c4b").iter().any(|(_, latex)| latex == "D_{\\mu} V^\\mu"), "{:?}", corrections("c4b"));
    // The chain's line 1 holds; the sign of the Γ term enters at line 2.
    assert_eq!(verdict("c5"), (Verdict::Fails, Some(2)));
    assert!(report().equation("c5").unwrap().lines[0].holds);
    // A lowered index where the metric wants it raised: both repairs are offered.
    assert_eq!(verdict("p2"), FAILS_1);
    let p2 = corrections("p2");
    assert!(p2.iter().any(|(what, _)| what == "move the indices of `\\partial_x T` to the other position"), "{p2:?}");
    assert!(p2.iter().any(|(what, _)| what.starts_with("flip the sign")), "{p2:?}");
    // A factor 1/τ of √−g missing.
    assert_eq!(verdict("p3"), FAILS_1);
    assert!(corrections("p3").iter().any(|(what, _)| what.ends_with("by \\tau")));
    // A third derivative: not checkable, the operator and its column named.
    assert_eq!(verdict("c7").0, Verdict::NotCheckable);
    let why = report().equation("c7").unwrap().reason.clone().unwrap_or_default();
    assert!(
        why.contains("column 3") && why.contains("`\\partial_\\tau \\nabla^2 T` takes a third derivative"),
        "{why}"
    );
    // Nested deeper, the operator named is the one that takes the third derivative.
    let why = report().equation("c8").unwrap().reason.clone().unwrap_or_default();
    assert!(why.contains("`\\partial_\\tau \\nabla^2 T` takes a third derivative"), "{why}");
    // A not-checkable equation has no residual in the table, even where some lines of it were
    // checked (c7 has none; the chain below has two that hold before an unreadable third).
    let r = crate::common::verify_text(
        "$$\\begin{aligned} \\partial_\\mu T &= \\frac{\\partial T}{\\partial s} \\partial_\\mu s \\\\ &= \\partial^\\mu T \\partial^\\mu T \\end{aligned} \\tag{nc}$$\n",
        1,
        2,
    );
    assert_eq!(r.equation("nc").unwrap().verdict, Verdict::NotCheckable);
    assert!(r.equation("nc").unwrap().lines[0].holds);
    let row = derivcheck::report::text::summary_table(&r);
    assert!(
        row.lines().any(|l| l.split_whitespace().collect::<Vec<_>>() == ["nc", "not-checkable", "-", "see", "reason"]),
        "{row}"
    );
}

/// Eqs. 309, 313 and 315 in index notation, right and with the excerpt's errors planted; and
/// divergences, Laplacians and covariant Laplacians of expressions with known derivatives.
#[test]
fn the_excerpts_chains_in_index_notation_and_closed_forms() {
    for id in ["x309", "x313", "x315", "k1", "k2", "k3", "k4"] {
        assert_eq!(verdict(id), HOLDS, "{id}");
    }
    // 317's missing τ in 309's last line: every component but η is off; one is named.
    assert_eq!(verdict("x309b"), (Verdict::Fails, Some(2)));
    assert!(report().equation("x309b").unwrap().lines[0].holds);
    let named = report().equation("x309b").unwrap().lines[1].component.clone().unwrap_or_default();
    assert!(["\\mu = \\tau", "\\mu = x", "\\mu = y"].contains(&named.as_str()), "{named}");
    // 313 as printed: the ∇γ term lacks 1/γ; the correction divides it by γ.
    assert_eq!(verdict("x313b"), FAILS_1);
    assert!(corrections("x313b").iter().any(|(what, _)| what == "divide `s \\partial_i \\gamma` by \\gamma"));
    // 315 as printed: the sign of the ∂γ term, entering at line 2.
    assert_eq!(verdict("x315b"), (Verdict::Fails, Some(2)));
    assert!(
        corrections("x315b")
            .iter()
            .any(|(what, _)| what == "flip the sign of `\\frac{1}{\\gamma} \\partial_\\tau \\gamma`")
    );
    // D_μ∂^μ τ² = ∂τ²τ² + (1/τ)∂ττ² = 2 + 2, not 2.
    assert_eq!(verdict("k5"), FAILS_1);
}

/// A covariant derivative of a component (D_η V_η, D_μ B^{μτ}) is that component of the
/// covariant derivative of the whole tensor: its Γ terms come from the named components too.
/// (A new user found them dropped: q1, q2, q4–q7 failed and q3 held.)
#[test]
fn a_covariant_derivative_of_a_component_keeps_its_christoffel_terms() {
    for id in ["q1", "q2", "q4", "q5", "q6", "q7"] {
        assert_eq!(verdict(id), HOLDS, "{id}");
    }
    assert_eq!(verdict("q3"), FAILS_1);
    for id in ["q10", "q11", "q12", "q15", "q16", "q18"] {
        assert_eq!(verdict(id), HOLDS, "{id}: {:?}", report().equation(id).unwrap().reason);
    }
    // A coordinate-named index inside a root under D_μ (of a defined tensor, a derivative,
    // a declared tensor): named, not read as a scalar.
    for id in ["q17", "q19", "q20"] {
        assert_eq!(verdict(id).0, Verdict::NotCheckable, "{id}");
        let why = report().equation(id).unwrap().reason.clone().unwrap_or_default();
        assert!(why.contains("inside a root, function, power or denominator"), "{id}: {why}");
    }
    // D_μ of a defined vector is not ∂_μ of it, even where their values agree.
    assert_eq!(verdict("q14"), FAILS_1);
    assert!(corrections("q14").iter().any(|(_, latex)| latex == "\\partial_\\mu U^\\mu"), "{:?}", corrections("q14"));
    // The chain's first line is right (Γ^τ_ηη B^ηη = −s/τ); the planted τ enters at line 2.
    assert_eq!(verdict("q9"), (Verdict::Fails, Some(2)));
    let q9 = report().equation("q9").unwrap();
    assert!(q9.lines[0].holds && !q9.lines[1].holds && q9.lines[2].holds);
}

/// `\frac{\partial^2 X}{\partial x \partial y}` and `\frac{\partial^2 X}{\partial \tau^2}` are two
/// partial derivatives; other orders, and a denominator that does not match, are named.
#[test]
fn second_derivatives_as_fractions() {
    for id in ["s1", "s2", "s3"] {
        assert_eq!(verdict(id), HOLDS, "{id}");
    }
    assert_eq!(verdict("s4"), FAILS_1);
    for (id, says, column) in
        [("s5", "only second partial derivatives", 17), ("s6", "the denominator is ∂v² or ∂v ∂w", 32)]
    {
        assert_eq!(verdict(id).0, Verdict::NotCheckable, "{id}");
        let why = report().equation(id).unwrap().reason.clone().unwrap_or_default();
        assert!(why.contains(says) && why.contains(&format!("column {column}")), "{id}: {why}");
    }
}

/// What counts as restating the left side: the same tree up to the order of terms and
/// factors, factors of 1, a factor over itself, a sum of one positive term, and D_μ of an
/// expression without indices; nothing else.
#[test]
fn a_restatement_is_the_left_side_up_to_order_and_units() {
    use derivcheck::check::chain::restates;
    let nt = crate::common::notation();
    let read = |t: &str| parse_side(&lex(t, 0).unwrap(), t, &nt, None, &[]).unwrap().0;
    for (e, lhs) in [
        ("\\gamma + 1", "1 + \\gamma"),
        ("\\tau \\gamma", "\\gamma \\tau"),
        ("\\tau \\frac{1}{\\tau} s", "s"),
        ("\\tau \\frac{1}{\\tau}", "1"),
        ("\\frac{s}{1}", "s"),
        ("1 s", "s"),
        ("D_\\mu T", "\\partial_\\mu T"),
    ] {
        assert!(restates(&read(e), &read(lhs)), "{e} restates {lhs}");
    }
    for (e, lhs) in [
        ("2 \\tau", "\\tau"),
        ("\\gamma - 1", "1 + \\gamma"),
        ("\\partial_\\mu \\partial_\\nu T", "D_\\mu \\partial_\\nu T"),
        ("\\partial_\\mu g_{\\nu\\lambda}", "D_\\mu g_{\\nu\\lambda}"),
        ("\\frac{s}{\\tau}", "s \\tau"),
    ] {
        assert!(!restates(&read(e), &read(lhs)), "{e} does not restate {lhs}");
    }
}

/// Parse one side through the project's notation and evaluate it at `s`.
fn eval(s: &Sample, src: &str) -> Val {
    let nt = crate::common::notation();
    let e = parse_side(&lex(src, 0).unwrap(), src, &nt, None, &[]).unwrap().0;
    let defs = BTreeMap::new();
    Env::new(s, &defs, false).eval(&e).unwrap_or_else(|err| panic!("{src}: {}", err.message()))
}

fn scalar(v: Val) -> Num {
    match v {
        Val::S(n) => n,
        other => panic!("not a scalar: {}", other.described()),
    }
}

/// Random relativistic scenes (|v| up to 0.95) at τ ≠ 1, and points beside their particles.
fn relativistic(scenes: u64, bulk: bool) -> Vec<(Arc<Scene>, Vec<[f64; 3]>)> {
    (0..scenes)
        .map(|k| {
            let mut r = rng(700 + k);
            let scene = random_scene(&mut r, SceneOptions { max_particles: 6, bulk, max_speed: 0.95 });
            let points = random_points(&scene, &mut r, 6);
            (Arc::new(scene), points)
        })
        .collect()
}

/// Γ^λ_{μν} of the Milne metric, every component: Γ^τ_ηη = τ, Γ^η_τη = Γ^η_ητ = 1/τ, the
/// rest zero (the textbook values, not the evaluator's formula).
#[test]
fn christoffel_symbols_are_the_milne_values() {
    let scene = Arc::new(
        Scene::new(2.5, 0.8, crate::common::conformal(1.0), vec![Particle::new([0.0; 2], [0.3, 0.1], 1.0)]).unwrap(),
    );
    for tau in [0.3, 1.0, 2.5, 7.0] {
        let s = Sample::new(scene.clone(), [tau, 0.1, -0.2]).unwrap();
        let Val::T(t) = eval(&s, "\\Gamma^\\lambda_{\\mu\\nu}") else { panic!("a tensor") };
        for l in 0..4 {
            for m in 0..4 {
                for n in 0..4 {
                    let want = match (l, m, n) {
                        (0, 3, 3) => tau,
                        (3, 0, 3) | (3, 3, 0) => 1.0 / tau,
                        _ => 0.0,
                    };
                    let got = t.get(&[l, m, n]);
                    assert!((got.v - want).abs() <= tolerance() * got.sv, "Γ[{l}{m}{n}] at τ = {tau}: {}", got.v);
                }
            }
        }
        // √−g = τ and ∂_τ √−g = 1 (the determinant is a field too).
        let root = scalar(eval(&s, "\\sqrt{-g}"));
        assert_eq!((root.v, root.d[0]), (tau, 1.0));
    }
}

/// The second derivatives of field k of the model, along (a, b), on hyper-dual numbers: the
/// generic field definitions with ε₁ along a and ε₂ along b.
fn hyper(scene: &Scene, p: [f64; 3], k: usize, a: usize, b: usize) -> f64 {
    let coord = |c: usize| {
        let mut x = HyperDual64::from_re(p[c]);
        if c == a {
            x.eps1 = 1.0;
        }
        if c == b {
            x.eps2 = 1.0;
        }
        x
    };
    fields(scene, coord(0), coord(1), coord(2)).unwrap().to_array()[k].eps1eps2
}

/// The gradient of field k by the dual path at p.
fn dual_gradient(scene: &Scene, p: [f64; 3], k: usize) -> Option<[f64; 3]> {
    let at = |c: usize| {
        let x = Dual64::from_re(p[c]);
        move |dir: usize| if dir == c { x.derivative() } else { x }
    };
    let mut g = [0.0; 3];
    for dir in 0..3 {
        let f = fields(scene, at(0)(dir), at(1)(dir), at(2)(dir)).ok()?;
        g[dir] = f.to_array()[k].eps;
    }
    Some(g)
}

/// Every field's Hessian in (τ, x, y) as the evaluator carries it, against the hyper-dual
/// numbers of the model's definitions (within the rounding scale the evaluator states), and
/// against Ridders' extrapolation of the dual gradients (within its own error estimate).
#[test]
fn second_order_fields_are_the_models_second_derivatives() {
    let (mut compared, mut by_fd) = (0, 0);
    for bulk in [false, true] {
        for (scene, points) in relativistic(6, bulk) {
            for p in points {
                let Ok(s) = Sample::new(scene.clone(), p) else { continue };
                for k in 0..FIELD_NAMES.len() {
                    let Ok(n) = s.field_at(k, 2) else { continue };
                    assert_eq!(n.order, 2);
                    for a in 0..3 {
                        for b in 0..3 {
                            let want = hyper(&scene, p, k, a, b);
                            let diff = (n.h[a][b] - want).abs();
                            // The scale bounds the rounding of the parts (f64 rounding of
                            // each term): `tolerance()` relative to it, as a residual is.
                            assert!(
                                diff <= tolerance() * (n.sh[a][b] + want.abs()),
                                "{}: ∂{a}∂{b} at {p:?}: {} vs {want} (scale {})",
                                FIELD_NAMES[k],
                                n.h[a][b],
                                n.sh[a][b]
                            );
                            // Symmetric, to the rounding of the order the terms are summed in.
                            assert!((n.h[a][b] - n.h[b][a]).abs() <= tolerance() * n.sh[a][b]);
                            compared += 1;
                        }
                    }
                    // A third way: central differences of the dual gradient along a,
                    // extrapolated, with the tableau's error estimate.
                    for a in 0..3 {
                        let h0 = 1e-2 * (1.0 + p[a].abs());
                        let central = |h: f64| -> Result<([f64; 3], [f64; 3]), ()> {
                            let (mut up, mut down) = (p, p);
                            up[a] += h;
                            down[a] -= h;
                            let (gu, gd) =
                                (dual_gradient(&scene, up, k).ok_or(())?, dual_gradient(&scene, down, k).ok_or(())?);
                            let rounding =
                                std::array::from_fn(|b| 4.0 * f64::EPSILON * (gu[b].abs() + gd[b].abs()) / (2.0 * h));
                            Ok((std::array::from_fn(|b| (gu[b] - gd[b]) / (2.0 * (up[a] - p[a]))), rounding))
                        };
                        let Ok(first) = central(h0) else { continue };
                        let mut h = h0;
                        let Ok((fd, err)) = derivcheck::diff::fd::ridders_extrapolate(first, || {
                            h /= 2.0;
                            central(h)
                        }) else {
                            continue;
                        };
                        for b in 0..3 {
                            // A stencil across a knot (W''' jumps) leaves a wide estimate; the
                            // comparison is taken where the tableau converged.
                            if err[b] > 1e-6 * (1.0 + fd[b].abs()) {
                                continue;
                            }
                            assert!(
                                (n.h[a][b] - fd[b]).abs() <= err[b] + tolerance() * n.sh[a][b],
                                "{}: ∂{a}∂{b} at {p:?}: {} vs fd {} ± {}",
                                FIELD_NAMES[k],
                                n.h[a][b],
                                fd[b],
                                err[b]
                            );
                            by_fd += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(compared > 1000 && by_fd > compared / 6, "{compared} by hyper-duals, {by_fd} by fd");
}

/// ∇²σ* of one particle is ν (W_qq + W_q/q)/h² — the cubic spline's closed form — on both
/// sides of each knot, where W''' jumps but W'' is continuous: the second parts are exact on
/// either side.
#[test]
fn the_laplacian_of_the_kernel_is_exact_on_both_sides_of_its_knots() {
    let h = 0.7;
    let nu = 1.3;
    let norm = 10.0 / (7.0 * std::f64::consts::PI * h * h);
    let w_q = |q: f64| if q < 1.0 { norm * (-3.0 * q + 2.25 * q * q) } else { -norm * 0.75 * (2.0 - q).powi(2) };
    let w_qq = |q: f64| if q < 1.0 { norm * (-3.0 + 4.5 * q) } else { norm * 1.5 * (2.0 - q) };
    let scene = Arc::new(
        Scene::new(
            1.7,
            h,
            crate::common::conformal(1.0),
            vec![Particle { nu, ..Particle::new([0.0; 2], [0.0; 2], 1.0) }],
        )
        .unwrap(),
    );
    for q in [0.5, 1.0 - 1e-9, 1.0 + 1e-9, 1.5, 2.0 - 1e-9] {
        let s = Sample::new(scene.clone(), [1.7, 0.6 * q * h, 0.8 * q * h]).unwrap();
        let lap = scalar(eval(&s, "\\nabla^2 \\sigma^*"));
        let want = nu * (w_qq(q) + w_q(q) / q) / (h * h);
        assert!((lap.v - want).abs() <= tolerance() * (lap.sv + want.abs()), "q = {q}: {} vs {want}", lap.v);
        // ∇·∇ and ∂_i ∂_i read the same.
        assert_eq!(scalar(eval(&s, "\\partial_i \\partial_i \\sigma^*")).v, lap.v);
    }
}

/// A particle's trajectory is quadratic in τ: the second τ-derivative of σ* at a point the
/// particle passes is exact (against the hyper-dual numbers of the model), far from τ0.
#[test]
fn second_time_derivatives_follow_the_quadratic_trajectories() {
    let mut p = Particle::new([0.1, -0.2], [0.8, 0.3], 1.1);
    p.acceleration = [0.2, -0.25];
    let scene = Arc::new(
        Scene::new(0.9, 0.6, crate::common::conformal(2.0), vec![p, Particle::new([0.4, 0.3], [-0.6, 0.5], 0.9)])
            .unwrap(),
    );
    for tau in [0.5, 0.9, 1.2] {
        let point = [tau, 0.3, 0.0];
        let s = Sample::new(scene.clone(), point).unwrap();
        let k = FIELD_NAMES.iter().position(|n| *n == "sigma_star").unwrap();
        let got = scalar(eval(&s, "\\frac{\\partial}{\\partial \\tau} \\frac{\\partial \\sigma^*}{\\partial \\tau}"));
        let want = hyper(&scene, point, k, 0, 0);
        assert!((got.v - want).abs() <= tolerance() * (got.sv + want.abs()), "τ = {tau}: {} vs {want}", got.v);
        assert!(want.abs() > 1e-3, "the point sees the trajectory's curvature: {want}");
    }
}

fn planted(lhs: &str, rhs: &str, delta: f64) -> Report {
    let text = format!("{delta:.30}").trim_end_matches('0').to_string();
    let rhs = rhs.replace('D', &format!("\\left(1 + {text}\\right)"));
    crate::common::verify_text(&format!("<!-- derivcheck: premise = bulk -->\n$${lhs} = {rhs} \\tag{{e}}$$\n"), 3, 8)
}

/// The second parts' rounding scales by the rules of eval::num, derived by hand:
/// ∂τ∂τ τ³: the second part of f(τ) = τ³ has scale |f'''|·|τ| + 2|f''| = 18|τ| (τ's own parts
/// exact), 6τD has 12|τ|(1 + δ) + 6|τ|(1 + δ); residual 6δ/(36 + 18δ). ∂τ∂τ(τ τ): the product
/// of exact parts is exact (scale 0), 2D has 4(1 + δ): residual 2δ/(4 + 4δ). A contraction,
/// ∂_μτ ∂^μτ = 1: the raised part g^{ττ}·1 has scale 1, the product 1; D has 1 + δ.
const SECOND_ORDER: [(&str, &str, fn(f64) -> f64); 3] = [
    ("\\frac{\\partial}{\\partial \\tau} \\frac{\\partial}{\\partial \\tau} \\tau^3", "6 \\tau D", |d| {
        6.0 * d / (36.0 + 18.0 * d)
    }),
    ("\\frac{\\partial}{\\partial \\tau} \\frac{\\partial}{\\partial \\tau} \\left(\\tau \\tau\\right)", "2 D", |d| {
        2.0 * d / (4.0 + 4.0 * d)
    }),
    ("\\partial_\\mu \\tau \\partial^\\mu \\tau", "D", |d| d / (2.0 + d)),
];

/// Each rule's residual is what the rules say (a scale inflated or deflated moves it off),
/// and a planted error at twice the tolerance fails, at half of it holds.
#[test]
fn second_order_scales_follow_the_rules_and_decide_at_the_tolerance() {
    for (lhs, rhs, rule) in SECOND_ORDER {
        let delta = 1e-9;
        let r = planted(lhs, rhs, delta);
        let got = r.equation("e").unwrap().lines[0].max_rel_residual;
        assert!((got - rule(delta)).abs() <= tolerance(), "{lhs} = {rhs}: {got:e} vs the rules' {:e}", rule(delta));
        let k = delta / rule(delta);
        for (factor, want) in [(2.0, Verdict::Fails), (0.5, Verdict::Holds)] {
            let r = planted(lhs, rhs, factor * k * tolerance());
            let e = r.equation("e").unwrap();
            assert_eq!(e.verdict, want, "{lhs} = {rhs} at {factor} tolerances: {:e}", e.lines[0].max_rel_residual);
        }
    }
}

/// An equation with one derivative is evaluated at first order (the fast path): its values
/// carry no second parts; one with two carries them.
#[test]
fn the_order_is_chosen_from_the_tree() {
    let (scene, points) = relativistic(1, true).remove(0);
    let s = Sample::new(scene, points[0]).unwrap();
    assert_eq!(scalar(eval(&s, "\\frac{\\partial T}{\\partial x}")).order, 0);
    assert_eq!(scalar(eval(&s, "T")).order, 1);
    let second = scalar(eval(&s, "\\frac{\\partial}{\\partial x} \\frac{\\partial T}{\\partial x}"));
    assert_eq!(second.order, 0);
    let once = scalar(eval(&s, "\\partial_\\mu T \\partial^\\mu T + \\nabla^2 T"));
    assert_eq!(once.order, 0);
}

/// Random scalar expressions over the bound fields and the coordinates, as printed.
fn expression(depth: u32) -> proptest::strategy::BoxedStrategy<String> {
    use proptest::prelude::*;
    let leaf = prop_oneof![
        Just("s".to_string()),
        Just("T".to_string()),
        Just("s^*".to_string()),
        Just("\\sigma^*".to_string()),
        Just("\\tilde{v}".to_string()),
        Just("\\gamma".to_string()),
        Just("\\tau".to_string()),
        Just("x".to_string()),
        Just("y".to_string()),
        (1u32..9).prop_map(|k| k.to_string()),
    ]
    .boxed();
    if depth == 0 {
        return leaf;
    }
    let sub = expression(depth - 1);
    prop_oneof![
        leaf,
        (sub.clone(), sub.clone()).prop_map(|(a, b)| format!("{a} + {b}")),
        (sub.clone(), sub.clone()).prop_map(|(a, b)| format!("{a} - \\left({b}\\right)")),
        (sub.clone(), sub.clone()).prop_map(|(a, b)| format!("\\left({a}\\right) \\left({b}\\right)")),
        (sub.clone(), sub.clone()).prop_map(|(a, b)| format!("\\frac{{{a}}}{{\\left({b}\\right)^2 + 1}}")),
        sub.clone().prop_map(|a| format!("\\left({a}\\right)^2")),
        sub.clone().prop_map(|a| format!("\\ln\\left(\\left({a}\\right)^2 + 1\\right)")),
        sub.clone().prop_map(|a| format!("\\exp\\left(\\frac{{{a}}}{{\\left({a}\\right)^2 + 4}}\\right)")),
    ]
    .boxed()
}

fn tensor(v: Val) -> derivcheck::eval::num::FieldTensor {
    match v {
        Val::T(t) => t,
        other => panic!("not a tensor: {}", other.described()),
    }
}

/// Ridders' extrapolation of central differences of `f` (a value and its rounding scale)
/// along coordinate `a` at `p`, with the tableau's error estimate (the values' rounding is
/// `tolerance()` of their scales, as a residual's is); None where a stencil leaves the
/// fields' domain.
fn ridders(p: [f64; 3], a: usize, f: &dyn Fn([f64; 3]) -> Option<(f64, f64)>) -> Option<(f64, f64)> {
    let central = |h: f64| -> Result<([f64; 1], [f64; 1]), ()> {
        let (mut up, mut down) = (p, p);
        up[a] += h;
        down[a] -= h;
        let ((fu, su), (fd, sd)) = (f(up).ok_or(())?, f(down).ok_or(())?);
        let step = up[a] - down[a];
        Ok(([(fu - fd) / step], [tolerance() * (su + sd) / step]))
    };
    let mut h = 1e-2 * (1.0 + p[a].abs());
    let first = central(h).ok()?;
    let (g, e) = derivcheck::diff::fd::ridders_extrapolate(first, || {
        h /= 2.0;
        central(h)
    })
    .ok()?;
    Some((g[0], e[0]))
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 128,
        failure_persistence: crate::common::persistence(),
        ..proptest::prelude::ProptestConfig::default()
    })]

    /// ∂_μ X is the jet's parts of X (∂_η X = 0, ∂^μ through the metric), each within
    /// Ridders' estimate of the finite differences of X's values at shifted points; ∂_ν ∂_μ X
    /// likewise of ∂_μ X's; and the printed tree reads back to itself.
    #[test]
    fn partial_derivatives_are_the_jets_parts(src in expression(3), pick in 0usize..64) {
        use proptest::prelude::*;
        static SCENES: OnceLock<Vec<(Arc<Scene>, Vec<[f64; 3]>)>> = OnceLock::new();
        let scenes = SCENES.get_or_init(|| relativistic(4, true));
        let (scene, points) = &scenes[pick % scenes.len()];
        let p = points[pick % points.len()];
        let Ok(s) = Sample::new(scene.clone(), p) else { return Ok(()) };
        let nt = crate::common::notation();
        for text in [format!("\\partial_\\mu \\left({src}\\right)"), format!("\\partial_\\nu \\partial^\\mu \\left({src}\\right)")] {
            let e = parse_side(&lex(&text, 0).unwrap(), &text, &nt, None, &[]).unwrap().0;
            let canon = e.canonical();
            let again = parse_side(&lex(&canon, 0).unwrap(), &canon, &nt, None, &[]).unwrap().0;
            prop_assert!(again.same_tree(&e), "{text} → {canon}");
        }
        let x = |q: [f64; 3]| -> Option<Num> {
            let smp = Sample::new(scene.clone(), q).ok()?;
            let defs = BTreeMap::new();
            let e = parse_side(&lex(&src, 0).unwrap(), &src, &nt, None, &[]).unwrap().0;
            match Env::new(&smp, &defs, false).at_order(2).eval(&e).ok()? {
                Val::S(n) => Some(n),
                _ => None,
            }
        };
        let Some(at) = x(p) else { return Ok(()) };
        let defs = BTreeMap::new();
        let read = |t: &str| parse_side(&lex(t, 0).unwrap(), t, &nt, None, &[]).unwrap().0;
        let Ok(low) = Env::new(&s, &defs, false).eval(&read(&format!("\\partial_\\mu \\left({src}\\right)"))) else { return Ok(()) };
        let low = tensor(low);
        let high = tensor(Env::new(&s, &defs, false).eval(&read(&format!("\\partial^\\mu \\left({src}\\right)"))).unwrap());
        let second = tensor(Env::new(&s, &defs, false).eval(&read(&format!("\\partial_\\nu \\partial_\\mu \\left({src}\\right)"))).unwrap());
        let sign = [1.0, -1.0, -1.0];
        // Ridders' estimate assumes the fields smooth within its stencils; a kernel knot
        // (W''' jumps at q = 1, 2) inside one is where that fails (the exact comparisons
        // above hold there; the knots' own test is the Laplacian's closed form).
        // The first (widest) step is 10⁻²(1 + |p_k|); along τ a particle moves less than it.
        let reach = 1e-2 * (1.0 + p[0].abs().max(p[1].abs()).max(p[2].abs()));
        let near_knot = scene.particles.iter().any(|q| {
            let r = q.position_at(p[0] - scene.tau0);
            let d = ((p[1] - r[0]).powi(2) + (p[2] - r[1]).powi(2)).sqrt() / scene.h;
            [0.0, 1.0, 2.0].iter().any(|k| (d - k).abs() * scene.h < 2.0 * reach)
        });
        for k in 0..3 {
            // The first-order path (one derivative) and the second-order one compute the same
            // parts by different routes: equal to their rounding.
            let (l1, h1) = (low.get(&[k]), high.get(&[k]));
            prop_assert!((l1.v - at.d[k]).abs() <= tolerance() * (l1.sv + at.sd[k]), "{src}: ∂_{k}: {} vs {}", l1.v, at.d[k]);
            prop_assert!((h1.v - sign[k] * at.d[k]).abs() <= tolerance() * (h1.sv + at.sd[k]), "{src}: ∂^{k}");
            for l in 0..3 {
                let h = second.get(&[l, k]);
                prop_assert!((h.v - at.h[l][k]).abs() <= tolerance() * (h.sv + at.sh[l][k]), "{src}: ∂{l}∂{k}: {} vs {}", h.v, at.h[l][k]);
            }
            if near_knot {
                continue;
            }
            // The independent value: finite differences of the values.
            if let Some((fd, err)) = ridders(p, k, &|q| x(q).map(|n| (n.v, n.sv))) {
                prop_assert!((at.d[k] - fd).abs() <= err + tolerance() * at.sd[k], "{src}: ∂{k}: {} vs fd {fd} ± {err}", at.d[k]);
            }
            for l in 0..3 {
                if let Some((fd, err)) = ridders(p, l, &|q| x(q).map(|n| (n.d[k], n.sd[k]))) {
                    prop_assert!((at.h[l][k] - fd).abs() <= err + tolerance() * at.sh[l][k], "{src}: ∂{l}∂{k}: {} vs fd {fd} ± {err}", at.h[l][k]);
                }
            }
        }
        prop_assert_eq!(low.get(&[3]).v, 0.0);
        prop_assert_eq!(second.get(&[3, 3]).v, 0.0);
    }
}

/// The same document under the ideal premise (decided on ideal scenes only): every verdict
/// and every line where an error enters is the same — nothing here uses (s/σ) = 1.
#[test]
fn the_document_under_the_ideal_premise_gets_the_same_verdicts() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/documents/index.md")).unwrap();
    assert!(text.contains("premise = bulk"));
    let nt = crate::common::notation();
    let doc = document::read(&text.replace("premise = bulk", "premise = ideal"), "index.md", false, &nt).unwrap();
    let ideal = verify_program(&Program::new(doc, nt), &Samples::random(7, 16, 4), &fresh_samples(7, 16));
    assert_eq!(ideal.equations.len(), report().equations.len());
    for (a, b) in report().equations.iter().zip(&ideal.equations) {
        assert_eq!((a.id.as_str(), a.verdict, a.enters), (b.id.as_str(), b.verdict, b.enters));
    }
}
