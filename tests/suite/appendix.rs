//! Index notation (Appendix A): parsing indices, contraction against hand-written loops on
//! random tensors, free-index checks, and property tests over random timelike u (γ up to
//! 100) in the Minkowski and Milne metrics, with tolerances from the rounding scale of the
//! terms (which grows like γ⁴).

use derivcheck::check::findings::{Report, Verdict};
use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::tolerance::tolerance;
use derivcheck::check::verify::{fresh_samples, verify_program};
use derivcheck::eval::EvalError;
use derivcheck::eval::tensor::{Tensor, TensorCtx, TensorEnv, relative_residual};
use derivcheck::read::lex::lex;
use derivcheck::read::parse::parse_side;
use derivcheck::read::{Expr, Kind, Notation, document};
use proptest::prelude::*;
use std::sync::OnceLock;

fn nt() -> &'static Notation {
    static N: OnceLock<Notation> = OnceLock::new();
    N.get_or_init(crate::common::notation)
}

fn read(src: &str) -> Expr {
    let toks = lex(src, 0).unwrap();
    parse_side(&toks, src, nt(), None, &[]).unwrap_or_else(|e| panic!("{src}: {}", e.message)).0
}

fn eval(src: &str, c: &TensorCtx) -> Result<derivcheck::eval::tensor::Tensor, EvalError> {
    TensorEnv { ctx: c, nt: nt() }.eval(&read(src))
}

fn velocity() -> impl Strategy<Value = (f64, [f64; 3], f64)> {
    (0.0..2.0f64, -1.0..1.0f64, 0.0..std::f64::consts::TAU, 0.2..10.0f64).prop_map(|(lg, z, phi, tau)| {
        let rho = (1.0 - z * z).sqrt();
        (10f64.powf(lg), [rho * phi.cos(), rho * phi.sin(), z], tau)
    })
}

#[test]
fn indices_keep_their_names_and_positions_in_printed_order() {
    let Kind::Tensor { symbol, indices, .. } = read("\\Delta^{\\mu\\nu}_{\\alpha\\beta}").kind else { panic!() };
    assert_eq!(symbol, "\\Delta");
    let names: Vec<(&str, bool)> = indices.iter().map(|(n, u)| (n.as_str(), *u)).collect();
    assert_eq!(names, [("\\mu", true), ("\\nu", true), ("\\alpha", false), ("\\beta", false)]);
    let Kind::Tensor { indices, .. } = read("g_\\alpha^\\nu").kind else { panic!() };
    assert_eq!(indices, [("\\alpha".to_string(), false), ("\\nu".to_string(), true)]);
    // The canonical form reads back to the same tree.
    for src in [
        "\\Delta^{\\mu\\nu}_{\\alpha\\beta} u_\\mu",
        "g_{\\alpha\\beta} g^{\\beta\\nu} - u_\\alpha u^\\nu",
        "5 - 2u^\\alpha u_\\alpha",
    ] {
        let e = read(src);
        assert!(read(&e.canonical()).same_tree(&e), "{src}");
    }
}

#[test]
fn a_symbol_with_the_wrong_number_of_indices_is_an_error_naming_it() {
    let src = "\\Delta^{\\mu\\nu\\rho}";
    let toks = lex(src, 0).unwrap();
    let e = parse_side(&toks, src, nt(), None, &[]).unwrap_err();
    assert!(e.message.contains("has 3 indices") && e.message.contains("[2, 4]"), "{}", e.message);
    // A star or a prime is a letter to the lexer (s*, T'), never an index.
    for src in ["u^{*}", "u_'"] {
        let toks = lex(src, 0).unwrap();
        let e = parse_side(&toks, src, nt(), None, &[]).unwrap_err();
        assert!(e.message.contains("is not an index"), "{src}: {}", e.message);
        assert_eq!(e.span.start, src.len() - 1 - usize::from(src.ends_with('}')), "{src}");
    }
    let src = "u^{\\mu=}";
    let toks = lex(src, 0).unwrap();
    assert!(parse_side(&toks, src, nt(), None, &[]).unwrap_err().message.contains("not an index"));
}

/// Contractions against hand-written loops over the sampled metric and u.
#[test]
fn contraction_matches_hand_written_loops() {
    let c = TensorCtx::milne(7.3, [0.48, 0.6, 0.64], 2.7);
    let (g, gi, u, ul) = (c.g, c.ginv, c.u, c.ul);
    let delta_up = |m: usize, n: usize| gi[(m, n)] - u[m] * u[n];
    let delta_low = |a: usize, b: usize| g[(a, b)] - ul[a] * ul[b];
    // Δ_{αβ} Δ^{αβ}
    let mut want = 0.0;
    for a in 0..4 {
        for b in 0..4 {
            want += delta_low(a, b) * delta_up(a, b);
        }
    }
    let got = eval("\\Delta_{\\alpha\\beta} \\Delta^{\\alpha\\beta}", &c).unwrap();
    assert!((got.c[0].v - want).abs() <= 64.0 * f64::EPSILON * got.c[0].s, "{} {want}", got.c[0].v);
    // Δ_α^ν = g_{αβ} Δ^{βν}: a mixed rank-2 tensor, row α, column ν.
    let got = eval("\\Delta_\\alpha^\\nu", &c).unwrap();
    for a in 0..4 {
        for n in 0..4 {
            let mut want = 0.0;
            for b in 0..4 {
                want += g[(a, b)] * delta_up(b, n);
            }
            let k = a * 4 + n;
            assert!((got.c[k].v - want).abs() <= 64.0 * f64::EPSILON * got.c[k].s, "{a}{n}");
        }
    }
    // Δ^{μν} u_ν = 0 component by component.
    let got = eval("\\Delta^{\\mu\\nu} u_\\nu", &c).unwrap();
    assert_eq!(got.idx, [("\\mu".to_string(), true)]);
    for m in 0..4 {
        assert!(got.c[m].v.abs() <= 64.0 * f64::EPSILON * got.c[m].s);
    }
}

/// Defined tensors are remembered per sample, keyed by the whole of u and the metric: two
/// samples with the same γ and τ and the flow turned (only u^x, u^y differ) each get their
/// own Δ, so Δ^{μν} u_ν = 0 in both, in either order.
#[test]
fn a_remembered_projector_is_the_one_of_its_own_flow() {
    let a = TensorCtx::milne(2.0, [0.6, 0.8, 0.0], 1.7);
    let b = TensorCtx::milne(2.0, [0.8, -0.6, 0.0], 1.7);
    assert_eq!((a.u[0], a.u[3], a.g), (b.u[0], b.u[3], b.g));
    for c in [&a, &b, &a] {
        let got = eval("\\Delta^{\\mu\\nu} u_\\nu", c).unwrap();
        for m in 0..4 {
            assert!(got.c[m].v.abs() <= 64.0 * f64::EPSILON * got.c[m].s, "{m}: {:?}", got.c);
        }
    }
}

/// A quotient scales its numerator's values and scales by 1/d, its scale adding |x| s_d/|d|
/// (d's own; a printed 4 has scale |4|): exactly (s + |x|)/4, no more and no less; over a
/// denominator that cancels, |x| is weighted by that denominator's relative scale.
#[test]
fn a_quotient_scales_values_and_rounding_by_its_denominator() {
    let c = TensorCtx::milne(3.0, [0.48, 0.6, 0.64], 2.7);
    let whole = eval("\\Delta^{\\mu\\nu}", &c).unwrap();
    let quarter = eval("\\frac{\\Delta^{\\mu\\nu}}{4}", &c).unwrap();
    assert_eq!(quarter.idx, whole.idx);
    assert!(whole.c.iter().any(|x| x.s > 0.0));
    for k in 0..16 {
        assert_eq!(
            (quarter.c[k].v, quarter.c[k].s),
            (whole.c[k].v / 4.0, (whole.c[k].s + whole.c[k].v.abs()) / 4.0),
            "{k}"
        );
    }
    // A denominator that cancels, 8 − 4 (scale 12): its relative rounding is 3, not 1, so the
    // |x| term is weighted by it: (s + 3|x|)/4.
    let cancelled = eval("\\frac{\\Delta^{\\mu\\nu}}{8 - 4}", &c).unwrap();
    for k in 0..16 {
        assert_eq!(cancelled.c[k].s, (whole.c[k].s + whole.c[k].v.abs() * 3.0) / 4.0, "{k}");
    }
}

/// Latin letters are indices as Greek ones are: u^a u_a = 1; any other command is not.
#[test]
fn latin_letters_are_indices_too() {
    let c = TensorCtx::milne(2.5, [0.6, 0.8, 0.0], 1.9);
    let got = eval("u^a u_a", &c).unwrap();
    assert!(got.idx.is_empty() && (got.c[0].v - 1.0).abs() <= 64.0 * f64::EPSILON * got.c[0].s, "{:?}", got.c);
    let toks = lex("u^\\infty u_\\infty", 0).unwrap();
    let e = parse_side(&toks, "u^\\infty u_\\infty", nt(), None, &[]).expect_err("\\infty is no index");
    assert!(e.message.contains("is not an index"), "{}", e.message);
}

#[test]
fn free_index_mismatches_and_repeated_positions_are_named() {
    let c = TensorCtx::minkowski(2.0, [1.0, 0.0, 0.0]);
    match eval("u^\\mu + u_\\mu", &c) {
        Err(EvalError::Unsupported { message, .. }) => {
            assert!(
                message.contains("\\mu↓") && message.contains("\\mu↑") && message.contains("ill-formed"),
                "{message}"
            )
        }
        other => panic!("{other:?}"),
    }
    match eval("u^\\mu u^\\mu", &c) {
        Err(EvalError::Unsupported { message, .. }) => {
            assert!(message.contains("\\mu appears twice as an upper index"), "{message}")
        }
        other => panic!("{other:?}"),
    }
    // An index three times in a product is no contraction, whichever factor repeats it (pairwise
    // contraction alone read `u_μ u^μ u_μ` as (u·u) u_μ).
    for text in ["u^\\mu \\Delta_{\\mu\\mu}", "\\Delta_{\\mu\\mu} u^\\mu", "u_\\mu u^\\mu u_\\mu"] {
        match eval(text, &c) {
            Err(EvalError::Unsupported { message, span }) => {
                assert!(message.contains("\\mu appears"), "{text}: {message}");
                // Named where it comes the third time (a factor that repeats it is named itself).
                if text.starts_with("u_") {
                    assert_eq!(span.start, text.rfind("u_").unwrap(), "{text}");
                }
            }
            other => panic!("{text}: {other:?}"),
        }
    }
    // Nor is a tensor a base or an exponent.
    for text in ["(u^\\mu)^2", "2^{u^\\mu}"] {
        match eval(text, &c) {
            Err(EvalError::Shape { message, .. }) => assert!(message.contains("a power of a tensor"), "{message}"),
            other => panic!("{text}: {other:?}"),
        }
    }
    // A tensor divides nothing: only a scalar is a denominator.
    for text in ["\\frac{1}{u^\\mu}", "\\frac{u_\\mu}{u^\\nu}"] {
        match eval(text, &c) {
            Err(EvalError::Shape { message, .. }) => assert!(message.contains("denominator"), "{message}"),
            other => panic!("{text}: {other:?}"),
        }
    }
    let a = eval("\\Delta^{\\mu\\nu}", &c).unwrap();
    let b = eval("\\Delta^{\\mu}_{\\nu}", &c).unwrap();
    assert!(relative_residual(&a, &b, Default::default()).is_err());
}

/// A power of a scalar is a scalar (a full contraction squared); a power of a tensor with
/// free indices is a shape error (write the contraction).
#[test]
fn powers_are_of_scalars_only() {
    let c = TensorCtx::milne(3.0, [0.6, 0.0, 0.8], 2.5);
    let sq = eval("(u_\\mu u^\\mu)^2", &c).unwrap();
    assert!(sq.idx.is_empty() && (sq.c[0].v - 1.0).abs() <= 64.0 * f64::EPSILON * sq.c[0].s, "{:?}", sq.c);
    match eval("(u^\\mu)^2", &c) {
        Err(EvalError::Shape { message, .. }) => assert!(message.contains("a power of a tensor"), "{message}"),
        other => panic!("{other:?}"),
    }
}

/// A component past f64's range is an evaluation error naming the metric, never an ∞.
#[test]
fn a_component_that_overflows_is_an_error() {
    let c = TensorCtx::milne(3.0, [0.6, 0.0, 0.8], 2.5);
    match eval("(10^{200})^{2} u_\\mu u^\\mu", &c) {
        Err(EvalError::Undefined { message }) => assert!(message.contains("overflows in the"), "{message}"),
        other => panic!("{other:?}"),
    }
    assert!(eval("(10^{100})^{2} u_\\mu u^\\mu", &c).is_ok());
    // `\cdot` is read (the scalar reader's dot product) but not evaluated among tensors.
    match eval("2 \\cdot u_\\mu u^\\mu", &c) {
        Err(EvalError::Unsupported { message, .. }) => assert!(message.contains("side by side"), "{message}"),
        other => panic!("{other:?}"),
    }
}

/// Exact sides that differ (no rounding scale at all) have the largest finite residual, not
/// ∞: a verdict's number is printed, and nothing printed is inf. The evaluator's own tensors
/// always carry a scale at least their magnitude, so these are built by hand, as a library
/// user may.
#[test]
fn exact_sides_that_differ_have_the_largest_finite_residual() {
    let exact = |x: f64| Tensor::number(x, 0.0);
    assert_eq!(relative_residual(&exact(3.0), &exact(4.0), Default::default()), Ok(f64::MAX));
    assert_eq!(relative_residual(&exact(3.0), &exact(3.0), Default::default()), Ok(0.0));
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: crate::common::persistence(), ..ProptestConfig::default() })]
    #[test]
    fn the_projector_identities_hold_to_the_scale_of_their_terms((gamma, dir, tau) in velocity()) {
        for c in [TensorCtx::minkowski(gamma, dir), TensorCtx::milne(gamma, dir, tau)] {
            let uu = c.u.dot(&c.ul);
            prop_assert!((uu - 1.0).abs() <= 8.0 * f64::EPSILON * c.u.abs().dot(&c.ul.abs()), "u·u = {uu}");
            for (l, r) in [
                ("\\Delta_{\\alpha\\beta} \\Delta^{\\alpha\\beta}", "3"),
                ("\\Delta_{\\alpha\\beta} \\Delta^{\\beta\\nu}", "\\Delta_\\alpha^\\nu"),
                ("\\Delta^{\\mu\\nu}_{\\mu\\nu}", "5"),
                ("\\Delta^{\\mu\\nu}_{\\alpha\\beta} \\Delta^{\\alpha\\beta}_{\\rho\\sigma}", "\\Delta^{\\mu\\nu}_{\\rho\\sigma}"),
            ] {
                let (a, b) = (eval(l, &c).unwrap(), eval(r, &c).unwrap());
                let rel = relative_residual(&a, &b, Default::default()).unwrap();
                prop_assert!(rel <= tolerance(), "{l} = {r} in {} at γ = {gamma}: {rel:e}", c.metric);
            }
            // A wrong trace fails by far more than rounding.
            let (a, b) = (eval("\\Delta^\\mu_\\mu", &c).unwrap(), eval("4", &c).unwrap());
            prop_assert!(relative_residual(&a, &b, Default::default()).unwrap() > 1e3 * tolerance());
        }
    }
}

fn doc_report(text: &str) -> Report {
    let d = document::read(text, "tensor.md", false, nt()).unwrap();
    let s = Samples::random(5, 8, 4);
    verify_program(&Program::new(d, nt().clone()), &s, &fresh_samples(5, 8))
}

/// Tensor identities the excerpt does not contain: right ones, a wrong trace, a flipped sign
/// in one step of a chain, a free-index mismatch.
#[test]
fn a_document_of_tensor_identities_gets_the_right_verdicts() {
    let r = doc_report(
        "<!-- derivcheck: premise = tensor -->\n\
         $$g^{\\mu\\nu} g_{\\mu\\nu} = 4 \\tag{T1}$$\n\
         $$\\Delta^\\mu_\\mu = 4 \\tag{T2}$$\n\
         $$\\begin{aligned} \\Delta^{\\mu\\nu} u_\\mu &= g^{\\mu\\nu} u_\\mu - u^\\mu u_\\mu u^\\nu \\\\ &= u^\\nu + u^\\nu \\\\ &= 0 \\end{aligned} \\tag{T3}$$\n\
         $$\\Delta^{\\mu\\nu} u_\\nu = u_\\mu - u_\\mu \\tag{T4}$$\n\
         $$\\underbrace{u^\\alpha u_\\alpha}_{=1} + \\Delta^\\alpha_\\alpha = 4 \\tag{T5}$$\n\
         $$\\underbrace{u^\\alpha u_\\alpha}_{=2} + \\Delta^\\alpha_\\alpha = 4 \\tag{T6}$$\n",
    );
    let v = |id: &str| {
        let e = r.equation(id).unwrap();
        (e.verdict, e.enters)
    };
    assert_eq!(v("T1"), (Verdict::Holds, None));
    assert_eq!(v("T2"), (Verdict::Fails, Some(1)));
    // The sign slips in at line 2.
    assert_eq!(v("T3"), (Verdict::Fails, Some(2)));
    let t3 = r.equation("T3").unwrap();
    assert!(t3.corrections.iter().any(|c| c.line == 2 && c.latex.contains("u^\\nu - u^\\nu")), "{:?}", t3.corrections);
    // μ↓ on the right, μ↑ on the left: ill-formed index notation, refused naming the index.
    let t4 = r.equation("T4").unwrap();
    assert_eq!(t4.verdict, Verdict::NotCheckable);
    assert!(
        t4.lines[0].note.as_deref().is_some_and(|n| n.contains("\\mu") && n.contains("ill-formed index notation")),
        "{:?}",
        t4.lines
    );
    assert_eq!(v("T5"), (Verdict::Holds, None));
    // A wrong underbraced value is its own side claim, on its line.
    let t6 = r.equation("T6").unwrap();
    assert_eq!(t6.verdict, Verdict::Fails);
    assert!(t6.lines.iter().any(|l| l.side_claim && !l.holds), "{:?}", t6.lines);
}

#[test]
fn changing_a1_to_four_makes_a1_fail_at_that_line_and_nothing_else() {
    let excerpt = include_str!("../../derivations/excerpt.md");
    let edited = excerpt.replacen("&= 3 \\end{aligned} \\quad (A1)", "&= 4 \\end{aligned} \\quad (A1)", 1);
    assert_ne!(edited, excerpt);
    let s = Samples::random(5, 8, 4);
    let f = fresh_samples(5, 8);
    let d = document::read(&edited, "edited.md", false, nt()).unwrap();
    let r = verify_program(&Program::new(d, nt().clone()), &s, &f);
    let a1 = r.equation("A1").unwrap();
    assert_eq!((a1.verdict, a1.enters), (Verdict::Fails, Some(4)));
    assert_eq!(r.equation("A2").unwrap().verdict, Verdict::Holds);
}

/// The γ profile's bins are [lo, hi): a 4-velocity at an edge is counted once, in the bin the
/// edge opens (the samples given by hand at γ = 1, 3, 10, 30 and just below 100).
#[test]
fn the_gamma_profile_counts_a_sample_at_a_bin_edge_once() {
    let d = document::read(
        "<!-- derivcheck: premise = tensor -->\n$$\\Delta^\\mu_\\mu = 3 \\tag{T}$$\n",
        "t.md",
        false,
        nt(),
    )
    .unwrap();
    let dir = [0.6, 0.0, 0.8];
    let mut s = Samples::random(5, 1, 1);
    s.projector = [1.0, 3.0, 10.0, 30.0, 99.0].iter().map(|&g| TensorCtx::minkowski(g, dir)).collect();
    let r = verify_program(&Program::new(d, nt().clone()), &s, &fresh_samples(5, 1));
    let bins: Vec<(f64, f64, usize)> =
        r.equation("T").unwrap().gamma_profile.iter().map(|b| (b.lo, b.hi, b.samples)).collect();
    assert_eq!(bins, [(1.0, 3.0, 1), (3.0, 10.0, 1), (10.0, 30.0, 1), (30.0, 100.0, 2)]);
}

/// Defined tensors are remembered per symbol: a notation defining a second rank-2 tensor in
/// terms of Δ gets each one's own components, whichever is evaluated first.
#[test]
fn two_defined_tensors_of_one_rank_are_told_apart() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/notation.toml")).unwrap();
    let text = format!(
        "{text}\n[tensors.'h']\nkind = \"defined\"\ndefinitions = ['h^{{\\mu\\nu}} = 2 \\Delta^{{\\mu\\nu}}']\n"
    );
    let nt = Notation::parse(&text, "h.toml").unwrap();
    let read = |src: &str| parse_side(&lex(src, 0).unwrap(), src, &nt, None, &[]).unwrap().0;
    for c in [TensorCtx::milne(3.0, [0.6, 0.0, 0.8], 2.5), TensorCtx::minkowski(7.0, [0.0, 1.0, 0.0])] {
        let env = TensorEnv { ctx: &c, nt: &nt };
        let h = env.eval(&read("h^{\\mu\\nu}")).unwrap();
        let delta = env.eval(&read("\\Delta^{\\mu\\nu}")).unwrap();
        for k in 0..16 {
            assert_eq!(h.c[k].v, 2.0 * delta.c[k].v, "{}: component {k}", c.metric);
        }
        assert!(h.c.iter().any(|x| x.v != 0.0));
    }
}

/// Defined tensors may use each other nine definitions deep (the last here is Δ's own): a
/// chain A = 2B, B = 2C, …, ending in 2Δ, evaluates to 2ⁿ Δ with eight links before Δ; a ninth
/// is refused by name, as is a definition that uses itself. Each chain is its own notation
/// with the same names: the cache of defined tensors keeps them apart (it served the first
/// notation's A to the second before it was keyed by the notation).
#[test]
fn defined_tensors_nest_nine_deep_and_a_circle_is_named() {
    let base = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/notation.toml")).unwrap();
    // (`D` is the covariant derivative in this notation.)
    let names = ["A", "B", "C", "K", "E", "F", "G", "H", "J"];
    let chain = |links: usize, last: &str| -> Notation {
        let mut text = base.clone();
        for k in 0..links {
            let next = if k + 1 < links { names[k + 1] } else { last };
            text += &format!(
                "\n[tensors.'{}']\nkind = \"defined\"\ndefinitions = ['{}^{{\\mu\\nu}} = 2 {next}^{{\\mu\\nu}}']\n",
                names[k], names[k]
            );
        }
        Notation::parse(&text, "chain.toml").unwrap()
    };
    let c = TensorCtx::milne(3.0, [0.6, 0.0, 0.8], 2.5);
    let eval = |nt: &Notation, src: &str| {
        let e = parse_side(&lex(src, 0).unwrap(), src, nt, None, &[]).unwrap().0;
        TensorEnv { ctx: &c, nt }.eval(&e)
    };
    let nt = chain(8, "\\Delta");
    let (a, delta) = (eval(&nt, "A^{\\mu\\nu}").unwrap(), eval(&nt, "\\Delta^{\\mu\\nu}").unwrap());
    assert!((0..16).all(|k| a.c[k].v == 256.0 * delta.c[k].v) && delta.c.iter().any(|x| x.v != 0.0));
    let message = |e: EvalError| match e {
        EvalError::Unsupported { message, .. } => message,
        other => panic!("{other:?}"),
    };
    let why = message(eval(&chain(9, "\\Delta"), "A^{\\mu\\nu}").unwrap_err());
    assert!(why.contains("`\\Delta` is defined in a circle (or more than 9 definitions deep)"), "{why}");
    let why = message(eval(&chain(2, "A"), "A^{\\mu\\nu}").unwrap_err());
    assert!(why.contains("is defined in a circle"), "{why}");
}
