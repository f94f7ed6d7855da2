//! The parser: one test per construct of the declared subset, one per error (with its
//! column), the canonical form reading back to the same tree, and a property test that
//! random expressions over the bound symbols, printed canonically and read again, evaluate
//! to the same value.

use derivcheck::check::program::Program;
use derivcheck::eval::{Env, Sample, Val};
use derivcheck::read::expr::{Kind, ParticleQ};
use derivcheck::read::lex::lex;
use derivcheck::read::notation::Notation;
use derivcheck::read::parse::{parse_side, point_indices};
use derivcheck::read::{Expr, ReadError, line_col};
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

fn nt() -> &'static Notation {
    static N: OnceLock<Notation> = OnceLock::new();
    N.get_or_init(crate::common::notation)
}

fn read_with(src: &str, premise: Option<&str>) -> Result<Expr, ReadError> {
    let toks = lex(src, 0)?;
    let point = point_indices(&toks, src, nt());
    let premise = premise.map(|p| &nt().premises[p]);
    parse_side(&toks, src, nt(), premise, &point).map(|(e, _)| e)
}

fn read(src: &str) -> Expr {
    read_with(src, None).unwrap_or_else(|e| panic!("{src}: {}", e.located(src)))
}

/// The error and its 1-based column.
fn error(src: &str) -> (String, usize) {
    let e = read_with(src, None).expect_err(src);
    (e.message.clone(), line_col(src, e.span.start).1)
}

fn canon(src: &str) -> String {
    read(src).canonical()
}

#[test]
fn numbers_symbols_and_stars() {
    assert_eq!(read("2").kind, Kind::Num(2.0));
    assert_eq!(read("T_\\alpha").kind, Kind::Field(0));
    assert_eq!(read("s_\\alpha^*").kind, Kind::Field(2));
    assert_eq!(read("s^{*}").kind, Kind::Field(2));
    assert_eq!(read("\\sigma_\\alpha^*").kind, Kind::Field(3));
    assert_eq!(read("\\tilde{v}_j").kind, Kind::Field(4));
    assert_eq!(read("\\tau").kind, Kind::Coord(0));
}

#[test]
fn fractions_roots_and_powers() {
    assert_eq!(
        canon("\\frac{1}{\\tau \\gamma_\\alpha}"),
        "\\frac{1}{\\left(\\left(\\tau\\right) \\left(\\gamma\\right)\\right)}"
    );
    assert_eq!(canon("\\sqrt{1 - \\tilde{v}^2}"), "\\sqrt{\\left(1 - \\left(\\tilde{v}\\right)^{2}\\right)}");
    assert_eq!(
        canon("(1 - \\tilde{v}^2)^{3/2}"),
        "\\left(\\left(1 - \\left(\\tilde{v}\\right)^{2}\\right)\\right)^{\\frac{3}{2}}"
    );
    assert_eq!(canon("\\gamma_\\alpha^2"), "\\left(\\gamma\\right)^{2}");
}

#[test]
fn brackets_only_group() {
    let a = read("\\left(s + \\gamma\\right) \\tau");
    let b = read("[s + \\gamma] \\tau");
    let c = read("\\left\\{ s + \\gamma \\right\\} \\tau");
    assert!(a.same_tree(&b) && b.same_tree(&c));
}

#[test]
fn bars_are_absolute_value_or_norm() {
    let e = read("\\sum_i |\\vec{v}_i| W(|\\mathbf{r} - \\mathbf{r}_i|)");
    let Kind::SphSum { body, kernel_weighted, .. } = &e.kind else { panic!() };
    assert!(kernel_weighted);
    let Kind::Prod(fs) = &body.kind else { panic!() };
    assert!(matches!(&fs[0].kind, Kind::Abs(v) if matches!(v.kind, Kind::Particle(ParticleQ::Velocity, 0))));
    assert!(matches!(&read("|s - \\gamma|").kind, Kind::Abs(_)));
}

/// `\\quad` and `\\qquad` are space: between any two tokens they change nothing.
#[test]
fn quads_inside_an_expression_are_space() {
    assert_eq!(canon("s \\quad + \\qquad 2 \\quad \\gamma"), canon("s + 2 \\gamma"));
    assert_eq!(canon("\\frac{\\quad s}{\\tau \\qquad}"), canon("\\frac{s}{\\tau}"));
}

#[test]
fn cdot_binds_its_neighbours_tighter_than_juxtaposition() {
    let e = read("\\sum_i \\nu_i \\vec{v}_i \\cdot \\nabla W(|\\mathbf{r} - \\mathbf{r}_i|)");
    let Kind::SphSum { body, .. } = &e.kind else { panic!() };
    let Kind::Prod(fs) = &body.kind else { panic!() };
    assert_eq!(fs.len(), 2);
    assert!(matches!(fs[1].kind, Kind::Dot(..)));
}

#[test]
fn juxtaposition_unary_minus_and_tuples() {
    assert!(matches!(read("s \\gamma \\tau").kind, Kind::Prod(ref f) if f.len() == 3));
    assert!(matches!(read("-s").kind, Kind::Sum(ref t) if t.len() == 1 && t[0].0));
    assert!(
        matches!(read("\\left(\\frac{\\partial T}{\\partial x}, \\frac{\\partial T}{\\partial y} \\right)").kind, Kind::Tuple(ref t) if t.len() == 2)
    );
}

#[test]
fn a_sum_reaches_to_the_end_of_its_term() {
    // Σ_i ν_i W − s: the minus ends the sum.
    let e = read("\\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|) - s");
    let Kind::Sum(ts) = &e.kind else { panic!("{}", e.canonical()) };
    assert!(matches!(ts[0].1.kind, Kind::SphSum { .. }) && ts[1].0);
    // A factor after it is inside it.
    let e = read("\\tau \\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|) \\gamma");
    let Kind::Prod(fs) = &e.kind else { panic!() };
    assert_eq!(fs.len(), 2, "{}", e.canonical());
}

#[test]
fn sums_with_limits_and_the_index_rules() {
    let e = read("\\sum_{\\alpha=1}^{N_{SPH}} \\nu_\\alpha W(|\\mathbf{r} - \\mathbf{r}_\\alpha|)");
    assert!(matches!(e.kind, Kind::SphSum { kernel_weighted: true, .. }));
    // The j of W(|r − r_j|) under Σ_i is read as i.
    assert_eq!(
        canon("\\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_j|)"),
        canon("\\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|)")
    );
    // A nested sum re-using i is a separate index.
    let e = read(
        "\\sum_i \\nu_i \\left(\\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_j|)\\right) W(|\\mathbf{r} - \\mathbf{r}_j|)",
    );
    assert!(
        e.canonical().contains("\\mathbf{r}_{j}") && e.canonical().contains("\\mathbf{r}_{i}"),
        "{}",
        e.canonical()
    );
    // ṽ_j on the same side names j the field point: r_j is r.
    let e = read("\\tilde{v}_j \\sum_i \\nu_i W(|\\mathbf{r}_i - \\mathbf{r}_j|)");
    assert!(e.canonical().contains("\\mathbf{r}_{i} - \\mathbf{r}"), "{}", e.canonical());
}

#[test]
fn functions_gradients_and_derivatives() {
    assert!(matches!(
        read("\\sum_i W(|\\mathbf{r} - \\mathbf{r}_j|)").kind,
        Kind::SphSum { kernel_weighted: true, .. }
    ));
    assert!(matches!(read("\\nabla \\gamma").kind, Kind::Grad { in_sum: false, .. }));
    assert!(matches!(read("\\nabla_\\alpha s_\\alpha").kind, Kind::Grad { .. }));
    assert!(matches!(
        read("\\frac{\\partial \\gamma}{\\partial \\tau}").kind,
        Kind::Deriv { wrt: 0, total: false, .. }
    ));
    assert!(matches!(read("\\frac{\\partial T_\\alpha}{\\partial x}").kind, Kind::Deriv { wrt: 1, .. }));
    let e = read("\\frac{\\partial}{\\partial \\tau} \\left[\\frac{s^*}{\\tau \\gamma}\\right]");
    assert!(matches!(e.kind, Kind::Deriv { wrt: 0, .. }));
    let e = read(
        "\\sum_\\alpha \\nu_\\alpha \\frac{d\\vec{r}_\\alpha}{d\\tau} \\cdot \\nabla W(|\\mathbf{r} - \\mathbf{r}_\\alpha|)",
    );
    assert!(e.canonical().contains("\\frac{d}{d \\tau}"));
    assert_eq!(read("\\frac{\\partial T_\\alpha}{\\partial s_\\alpha}").kind, Kind::EosDeriv);
    assert_eq!(read("\\frac{\\partial T}{\\partial s}").kind, Kind::EosDeriv);
}

#[test]
fn composite_symbols_with_time_argument_and_premise() {
    let e = read("\\sum_i \\nu_i \\left(\\frac{s}{\\sigma} \\right)_i(t) W(|\\mathbf{r} - \\mathbf{r}_j|)");
    assert!(e.canonical().contains("\\left(\\frac{s}{\\sigma}\\right)_{i}"), "{}", e.canonical());
    // The ideal premise fixes (s/σ)_i ≡ 1, even outside a sum.
    let e = read_with("\\frac{\\sigma^*}{\\gamma} \\left(\\frac{s}{\\sigma} \\right)_i", Some("ideal")).unwrap();
    assert!(e.canonical().contains("\\left(1\\right)"), "{}", e.canonical());
    // The time argument is `(t)` or `(τ)` alone; with more inside, the bracket is a factor
    // (rule juxtaposition), and `t` there is unbound.
    for arg in ["(t)", "(\\tau)"] {
        let e = read(&format!("\\sum_i \\left(\\frac{{s}}{{\\sigma}} \\right)_i{arg}"));
        assert!(
            matches!(&e.kind, Kind::SphSum { body, .. } if matches!(body.kind, Kind::Particle(ParticleQ::SOverSigma, 0))),
            "{arg}: {e:?}"
        );
    }
    let (m, c) = error("\\sum_i \\left(\\frac{s}{\\sigma} \\right)_i(t + 1)");
    assert!(m.contains("unbound symbol `t`"), "{m}");
    assert_eq!(c, 41);
    let e = read("\\sum_i \\left(\\frac{s}{\\sigma} \\right)_i(s)");
    assert!(e.canonical().contains("\\left(s\\right)"), "{}", e.canonical());
    // Every particle quantity takes the time argument: r_i(τ) is particle i's position at τ.
    let e = read("\\sum_i \\nu_i(t) \\vec{r}_i(\\tau)");
    assert!(!e.canonical().contains("\\tau"), "{}", e.canonical());
}

#[test]
fn underbrace_is_a_value_with_a_side_claim() {
    assert!(matches!(read("\\underbrace{s \\gamma}_{=4}").kind, Kind::Underbrace(..)));
}

/// An unbraced exponent is the one token after `^`, as in LaTeX: a letter or a command.
#[test]
fn an_unbraced_exponent_is_one_letter_or_command() {
    assert_eq!(canon("\\tau^\\gamma s"), canon("\\tau^{\\gamma} s"));
    assert_eq!(canon("\\gamma^s T"), canon("\\gamma^{s} T"));
    assert_ne!(canon("\\gamma^s T"), canon("\\gamma^{s T}"));
}

#[test]
fn errors_name_the_symbol_and_its_column() {
    let (m, c) = error("s + \\Xi");
    assert!(m.contains("unbound symbol `\\Xi`"), "{m}");
    assert_eq!(c, 5);
    let (m, c) = error("s \\foo");
    assert!(m.contains("\\foo"), "{m}");
    assert_eq!(c, 3);
    // A bracket after a symbol that is not a function is a product (rule juxtaposition).
    assert_eq!(canon("s(\\gamma + \\tau)"), canon("s \\left(\\gamma + \\tau\\right)"));
    // After a function that the notation does not declare: the symbol is unbound.
    let (m, c) = error("f(\\gamma + \\tau)");
    assert!(m.contains("unbound symbol `f`"), "{m}");
    assert_eq!(c, 1);
    // An index the notation declares in none of its lists is named, with the lists.
    let (m, c) = error("\\partial_\\alpha s");
    assert!(m.contains("`\\alpha`") && m.contains("\\mu"), "{m}");
    assert_eq!(c, 10);
    let (m, _) = error("\\left( s + \\gamma");
    assert!(m.contains("\\right"), "{m}");
    let (m, c) = error("\\sum \\nu_i");
    assert!(m.contains("index"), "{m}");
    assert_eq!(c, 1);
    let (m, _) = error("\\frac{d s}{d \\tau}");
    assert!(m.contains("d/dτ of a quantity at the field point"), "{m}");
    let (m, _) = error("\\gamma^23");
    assert!(m.contains("first digit"), "{m}");
    let (m, c) = error("s \\gamma / \\tau");
    assert!(m.contains("ambiguous"), "{m}");
    assert_eq!(c, 10);
    let (m, _) = error("\\nu_i");
    assert!(m.contains("bound by no sum"), "{m}");
    // Unsubscripted σ is a flow's conserved density (the notation's `[flow]`); on the SPH
    // scenes it is refused when evaluated (tests/suite/flows.rs).
    assert!(matches!(read("\\sigma").kind, Kind::FlowField { .. }));
    let (m, _) = error("\\nu");
    assert!(m.contains("outside any sum"), "{m}");
    // An unsubscripted v is the summed particle's only inside a sum (Eq. 319's |v|).
    let (m, c) = error("\\vec{v}");
    assert!(m.contains("outside any sum names no particle"), "{m}");
    assert_eq!(c, 1);
    // ∇ at the end of a side, or a subscripted ∇ before a dot (`\\nabla \\cdot` is the
    // divergence, read below).
    assert!(matches!(read("s + \\nabla \\cdot s").kind, Kind::Sum(_)));
    for src in ["s + \\nabla", "s + \\nabla_\\alpha \\cdot s"] {
        let (m, c) = error(src);
        assert!(m.contains("`\\nabla` with nothing to act on"), "{src}: {m}");
        assert_eq!(c, 5, "{src}");
    }
    // A comoving D (no index) at the end of a side or before a dot (mutant `||` → `&&` in
    // `comoving`, pass 15), and the comma derivative inside an operator's braced indices (its arm
    // of `field_indices`).
    for (src, col) in [("s + D", 5), ("D \\cdot s", 1)] {
        let (m, c) = error(src);
        assert!(m.contains("`D` with nothing to act on"), "{src}: {m}");
        assert_eq!(c, col, "{src}");
    }
    let (m, c) = error("\\partial_{\\mu,\\nu} T");
    assert!(m.contains("the comma notation for a derivative, X_{,\\mu}, is not read"), "{m}");
    assert_eq!(c, 14);
    let (m, _) = error("\\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|) \\sigma_{\\alpha}");
    assert!(m.contains("field point"), "{m}");
    let (m, _) = error("\\sqrt[3]{s}");
    assert!(m.contains("sqrt[n]"), "{m}");
    let (m, _) = error("s + \\ldots");
    assert!(m.contains("ellipsis"), "{m}");
    let (m, _) = error("\\frac{\\partial s}{\\partial \\gamma}");
    assert!(m.contains("derivative with respect to"), "{m}");
    // A derivative along the equation of state is between functions of the thermodynamic
    // state (T, s): T by another field, or another field by s, is not one.
    let (m, c) = error("\\frac{\\partial T}{\\partial \\gamma}");
    assert!(m.contains("derivative with respect to `\\gamma`"), "{m}");
    assert_eq!(c, 28);
    let (m, c) = error("\\frac{\\partial \\gamma}{\\partial s}");
    assert!(m.contains("not a function of the thermodynamic state alone (T, s, at the same point)"), "{m}");
    assert_eq!(c, 16);
    let (m, _) = error("s ;");
    assert!(m.contains("outside the LaTeX subset"), "{m}");
    // A star or a prime where a term belongs (found by the document fuzzer: it panicked).
    let (m, c) = error("s + * \\gamma");
    assert!(m.contains("expected a term, found `*`"), "{m}");
    assert_eq!(c, 5);
    let (m, _) = error("' s");
    assert!(m.contains("found `'`"), "{m}");
    // A side handed over with its `=` (the document splits at it): the `=` ends the side.
    let (m, c) = error("s = \\gamma");
    assert!(m.contains("unexpected `=` after a complete expression"), "{m}");
    assert_eq!(c, 3);
    let (m, _) = error("\\left( s = \\gamma \\right)");
    assert!(m.contains("expected `\\right` to close `\\left`"), "{m}");
}

/// Every token's span is where it stands in the file: the mathematics' offset (`base`) plus
/// its place, commands and letters alike, so an error's column and a correction's splice
/// land on the printed text.
#[test]
fn tokens_span_their_own_text_at_any_offset() {
    let src = "s + \\gamma \\cdot T \\\\ \\{ \\} \\|";
    for base in [0, 7, 100] {
        let file = format!("{}{src}", " ".repeat(base));
        let toks = lex(src, base).unwrap();
        let texts: Vec<&str> = toks.iter().map(|t| &file[t.span.start..t.span.end]).collect();
        assert_eq!(texts, ["s", "+", "\\gamma", "\\cdot", "T", "\\\\", "\\{", "\\}", "\\|"], "base {base}");
    }
    // A `\cdot` with nothing before it is named as such, not as an unbound symbol.
    let (m, c) = error("\\cdot s");
    assert!(m.contains("`\\cdot` with nothing before it"), "{m}");
    assert_eq!(c, 1);
}

#[test]
fn a_nested_sum_reusing_its_index_is_an_error_when_the_notation_says_so() {
    let mut strict = crate::common::notation();
    strict.indices.nested_sum_shadows = false;
    let src = "\\sum_i \\nu_i \\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|)";
    let toks = lex(src, 0).unwrap();
    let e = parse_side(&toks, src, &strict, None, &[]).unwrap_err();
    assert!(e.message.contains("re-uses the index `i`"), "{}", e.message);
    assert_eq!(line_col(src, e.span.start).1, 19);
}

/// Inside a sum an unsubscripted particle symbol is the summed particle's only where the
/// notation says so (`unsubscripted_in_sum`); elsewhere it names no particle.
#[test]
fn an_unsubscripted_particle_symbol_in_a_sum_is_the_summed_one_only_when_declared() {
    let src = "\\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|) |\\vec{v}|";
    let toks = lex(src, 0).unwrap();
    let (e, _) = parse_side(&toks, src, nt(), None, &[]).unwrap();
    let mut summed_velocity = false;
    e.walk(&mut |x| summed_velocity |= matches!(x.kind, Kind::Particle(ParticleQ::Velocity, _)));
    assert!(summed_velocity, "{}", e.canonical());
    let mut strict = crate::common::notation();
    strict.particles.get_mut("\\vec{v}").unwrap().unsubscripted_in_sum = false;
    let err = parse_side(&toks, src, &strict, None, &[]).unwrap_err();
    assert!(err.message.contains("outside any sum names no particle"), "{}", err.message);
    assert_eq!(line_col(src, err.span.start).1, 46);
}

/// Every printed step of the excerpt: its canonical form reads back to the same tree.
#[test]
fn canonical_forms_of_the_excerpt_read_back_to_the_same_tree() {
    let p = crate::common::excerpt();
    let mut n = 0;
    for c in &p.equations {
        let premise = c.premise.as_ref().and_then(|x| p.notation.premises.get(x));
        for ch in &c.chains {
            let sides = std::iter::once(ch.lhs.as_ref().ok()).chain(ch.steps.iter().map(|s| s.2.as_ref().ok()));
            for side in sides.flatten() {
                let text = side.expr.canonical();
                let toks = lex(&text, 0).unwrap();
                let (again, _) = parse_side(&toks, &text, &p.notation, premise, &c.point)
                    .unwrap_or_else(|e| panic!("{}: {text}: {}", c.id, e.message));
                assert!(again.same_tree(&side.expr), "{}: {text}\n{}", c.id, again.canonical());
                assert_eq!(again.canonical(), text);
                n += 1;
            }
        }
    }
    assert!(n >= 40, "{n}");
}

fn sample() -> &'static Sample {
    static S: OnceLock<Sample> = OnceLock::new();
    S.get_or_init(|| {
        use derivcheck::model::random::{SceneOptions, random_scene, rng};
        let mut r = rng(9);
        let scene = Arc::new(random_scene(&mut r, SceneOptions { max_particles: 6, bulk: true, max_speed: 0.8 }));
        let p = scene.particles[0].position;
        Sample::new(scene.clone(), [scene.tau0 * 1.07, p[0] + 0.1, p[1] - 0.05]).unwrap()
    })
}

/// Random expressions over the bound symbols, as a physicist would print them.
fn scalar(depth: u32) -> BoxedStrategy<String> {
    let leaf = prop_oneof![
        Just("s".to_string()),
        Just("T_\\alpha".to_string()),
        Just("s_\\alpha^*".to_string()),
        Just("\\sigma^*".to_string()),
        Just("\\tilde{v}".to_string()),
        Just("\\gamma_\\alpha".to_string()),
        Just("\\tau".to_string()),
        (1u32..9).prop_map(|k| k.to_string()),
        Just("\\frac{\\partial \\gamma}{\\partial \\tau}".to_string()),
        Just("\\frac{\\partial T_\\alpha}{\\partial s}".to_string()),
        Just("\\sum_i \\nu_i \\frac{|\\vec{v}|}{\\sigma_i} W(|\\mathbf{r} - \\mathbf{r}_j|)".to_string()),
        Just("\\sum_i \\nu_i \\vec{v}_i \\cdot \\nabla W(|\\mathbf{r} - \\mathbf{r}_i|)".to_string()),
    ]
    .boxed();
    if depth == 0 {
        return leaf;
    }
    let sub = scalar(depth - 1);
    prop_oneof![
        leaf,
        (sub.clone(), sub.clone()).prop_map(|(a, b)| format!("{a} + {b}")),
        (sub.clone(), sub.clone()).prop_map(|(a, b)| format!("{a} - \\left({b}\\right)")),
        (sub.clone(), sub.clone()).prop_map(|(a, b)| format!("\\left({a}\\right) \\left[{b}\\right]")),
        (sub.clone(), sub.clone()).prop_map(|(a, b)| format!("\\frac{{{a}}}{{{b} + 10}}")),
        sub.clone().prop_map(|a| format!("\\left({a}\\right)^2")),
        sub.clone().prop_map(|a| format!("\\frac{{\\partial}}{{\\partial x}} \\left({a}\\right)")),
    ]
    .boxed()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: crate::common::persistence(), ..ProptestConfig::default() })]
    #[test]
    fn printed_and_read_again_evaluates_the_same(src in scalar(3)) {
        let e = match read_with(&src, None) {
            Ok(e) => e,
            // A second derivative of a derivative is outside the evaluator, not the parser.
            Err(err) => return Err(TestCaseError::fail(format!("{src}: {}", err.located(&src)))),
        };
        let text = e.canonical();
        let again = read_with(&text, None).map_err(|err| TestCaseError::fail(format!("{text}: {}", err.message)))?;
        prop_assert!(again.same_tree(&e));
        let defs = BTreeMap::new();
        let a = Env::new(sample(), &defs, false).eval(&e);
        let b = Env::new(sample(), &defs, false).eval(&again);
        match (a, b) {
            (Ok(Val::S(x)), Ok(Val::S(y))) => prop_assert_eq!(x.v.to_bits(), y.v.to_bits(), "{} vs {}", x.v, y.v),
            (Err(x), Err(y)) => prop_assert_eq!(x.message(), y.message()),
            (x, y) => prop_assert!(false, "{x:?} vs {y:?}"),
        }
    }
}

/// Every node's span covers whole groups: its text has balanced braces. Corrections are
/// spliced into the printed text by these spans, so a span that stops inside `^{-12}` would
/// splice broken LaTeX.
#[test]
fn every_span_covers_whole_groups() {
    let mut programs = crate::common::defaults();
    let extra =
        "$$s = \\left(1 + 10^{-12}\\right) \\frac{s^*}{\\tau \\gamma} + s^{2} \\tau_{\\alpha}^{1/2} \\tag{x}$$\n";
    let doc = derivcheck::read::document::read(extra, "x.md", false, nt()).unwrap();
    programs.push(Program::new(doc, nt().clone()));
    let mut n = 0;
    for p in &programs {
        for c in &p.equations {
            for ch in &c.chains {
                let sides = std::iter::once(ch.lhs.as_ref().ok()).chain(ch.steps.iter().map(|s| s.2.as_ref().ok()));
                for side in sides.flatten() {
                    side.expr.walk(&mut |e| {
                        let text = p.source(e.span);
                        let depth = text.chars().try_fold(0i32, |d, ch| {
                            let d = d + i32::from(ch == '{') - i32::from(ch == '}');
                            (d >= 0).then_some(d)
                        });
                        assert_eq!(depth, Some(0), "{}: `{text}`", c.id);
                        n += 1;
                    });
                }
            }
        }
    }
    assert!(n > 500, "{n}");
}

/// An evaluation error says what is wrong, in words a reader can act on.
#[test]
fn evaluation_errors_say_what_is_wrong() {
    let defs = BTreeMap::new();
    for (src, says) in [
        // A third derivative (values carry two): the check refuses it before, by its column.
        (
            "\\frac{\\partial}{\\partial \\tau} \\frac{\\partial}{\\partial x} \\frac{\\partial s}{\\partial x}",
            "a third derivative",
        ),
        ("\\nabla s \\cdot s", "a dot product needs two vectors"),
        ("\\frac{s}{\\nabla s}", "a vector in a denominator"),
        // Undefined at a point: the message names the point.
        ("\\frac{s}{\\tau - \\tau}", "a denominator is 0 ((tau, x, y) = ("),
    ] {
        let e = read(src);
        let err = Env::new(sample(), &defs, false).eval(&e).expect_err(src);
        assert!(err.message().contains(says), "{src}: {}", err.message());
    }
}

/// A sum without a kernel runs over every particle of the scene (not only those in the
/// kernel's support at the point): Σ_i ν_i is the total weight.
#[test]
fn a_sum_without_a_kernel_runs_over_every_particle() {
    let s = sample();
    assert!(s.scene.particles.len() > 1);
    let total: f64 = s.scene.particles.iter().map(|p| p.nu).sum();
    let Ok(Val::S(x)) = Env::new(s, &BTreeMap::new(), false).eval(&read("\\sum_i \\nu_i")) else { panic!() };
    // Two orders of summing n positive terms differ by at most (n − 1) ε of the total.
    let n = s.scene.particles.len() as f64;
    assert!((x.v - total).abs() <= (n - 1.0) * f64::EPSILON * total, "{} against {total}", x.v);
}

/// A particle's quantities at τ are computed from its values at τ0 and dt = τ − τ0; their
/// scales are the magnitudes they are formed from, with dt's own rounding ε(|τ| + |τ0|)
/// carried by the rates: (s/σ)_i(τ) from |s/σ| + |rate dt| + |rate|(|τ| + |τ0|), v_i(τ) from
/// |v| + |a dt| + |a|(|τ| + |τ0|), r_i(τ) likewise. Summed over every particle, the scales add.
#[test]
fn particle_quantities_carry_the_scales_they_are_formed_from() {
    let s = sample();
    let (tau, tau0) = (s.point[0], s.scene.tau0);
    let dt = tau - tau0;
    let dt_scale = tau.abs() + tau0.abs();
    let eval = |src: &str| Env::new(s, &BTreeMap::new(), false).eval(&read(src)).unwrap();
    // Each term is a few roundings deep, and the sum n − 1 more: 4nε relative covers both.
    let bound = 4.0 * s.scene.particles.len() as f64 * f64::EPSILON;
    let Val::S(sos) = eval("\\sum_i \\left(\\frac{s}{\\sigma}\\right)_i(t)") else { panic!() };
    let want: f64 = s
        .scene
        .particles
        .iter()
        .map(|p| p.s_over_sigma.abs() + (p.s_over_sigma_rate * dt).abs() + p.s_over_sigma_rate.abs() * dt_scale)
        .sum();
    assert!((sos.sv - want).abs() <= bound * want, "{} against {want}", sos.sv);
    let Val::V(v) = eval("\\sum_i \\vec{v}_i") else { panic!() };
    for k in 0..2 {
        let want: f64 = s
            .scene
            .particles
            .iter()
            .map(|p| {
                let a = p.acceleration[k];
                p.velocity[k].abs() + (a * dt).abs() + a.abs() * dt_scale
            })
            .sum();
        assert!((v[k].sv - want).abs() <= bound * want, "v {k}: {} against {want}", v[k].sv);
    }
    // r_i(τ) from |r| + |v dt| + |a dt²/2| + (|v| + |a dt|)(|τ| + |τ0|).
    let Val::V(r) = eval("\\sum_i \\mathbf{r}_i") else { panic!() };
    for k in 0..2 {
        let want: f64 = s
            .scene
            .particles
            .iter()
            .map(|p| {
                let (v0, a) = (p.velocity[k], p.acceleration[k]);
                p.position[k].abs()
                    + (v0 * dt).abs()
                    + (0.5 * a * dt * dt).abs()
                    + (v0.abs() + (a * dt).abs()) * dt_scale
            })
            .sum();
        assert!((r[k].sv - want).abs() <= bound * want, "r {k}: {} against {want}", r[k].sv);
    }
    // σ_i(τ)'s rate from the dual path, its scale |σ'_i| plus the analytic path's rate scale.
    let Val::S(sigma) = eval("\\sum_i \\sigma_i") else { panic!() };
    let dual = derivcheck::model::OwnDensities::dual(&s.scene, tau);
    let analytic = derivcheck::diff::analytic::own_densities(&s.scene, tau);
    let (rate, rate_scale) = (dual.rate.unwrap(), analytic.rate_scale.unwrap());
    let want: f64 = rate.iter().zip(&rate_scale).map(|(r, sc)| r.abs() + sc).sum();
    assert!(rate_scale.iter().all(|sc| *sc > 0.0));
    assert!((sigma.sd[0] - want).abs() <= bound * want, "sigma_i's rate: {} against {want}", sigma.sd[0]);
}

/// A composite symbol in plain brackets, (s/σ)_i, is the one `\left( \right)` prints.
#[test]
fn a_composite_symbol_in_plain_brackets_reads_like_the_sized_one() {
    let plain =
        read_with("\\sum_i (\\frac{s}{\\sigma})_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|)", Some("bulk")).unwrap();
    let sized =
        read_with("\\sum_i \\left(\\frac{s}{\\sigma}\\right)_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|)", Some("bulk"))
            .unwrap();
    assert!(plain.same_tree(&sized), "{} against {}", plain.canonical(), sized.canonical());
}

/// A bracket's contents are never dropped: a comma inside |…| is an error, not the last
/// item; a tuple needs parentheses. And a backslash that starts no command is an error whose
/// span covers it and the character after it (a multi-byte one whole), for an underline.
#[test]
fn commas_in_bars_and_stray_backslashes_are_errors() {
    assert_eq!(error("|s, T|"), ("expected `|` to close |…|, found `,`".to_string(), 3));
    assert_eq!(error("2 \\left|s, T\\right|"), ("a comma inside |…|".to_string(), 3));
    assert_eq!(error("[s, T]").0, "a tuple must be written in parentheses");
    for (src, len) in [("s \\# T", 2), ("s \\é T", 3), ("s \\", 1)] {
        let e = lex(src, 0).expect_err(src);
        assert_eq!(e.message, "a backslash that starts no command this notation reads", "{src}");
        assert_eq!((e.span.start, e.span.end), (2, 2 + len), "{src}");
    }
}

/// An accent takes one letter, Latin or Greek: a notation that declares `\\hat{\\sigma}`
/// reads it; an accent over a command that is no letter is an error at that command.
#[test]
fn an_accent_takes_a_latin_or_greek_letter() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/base.toml")).unwrap();
    let text = text.replacen("[fields]\n", "[fields]\n'\\hat{\\sigma}' = { field = \"sigma_star\" }\n", 1);
    let nt = Notation::parse(&text, "hat.toml").unwrap();
    let src = "\\hat{\\sigma} + \\tilde{v}";
    let toks = lex(src, 0).unwrap();
    let (e, _) = parse_side(&toks, src, &nt, None, &[]).unwrap_or_else(|e| panic!("{}", e.located(src)));
    assert_eq!(
        e.canonical(),
        parse_side(&lex("\\sigma^* + \\tilde{v}", 0).unwrap(), "\\sigma^* + \\tilde{v}", &nt, None, &[])
            .unwrap()
            .0
            .canonical()
    );
    let src = "\\hat{\\partial}";
    let e = parse_side(&lex(src, 0).unwrap(), src, &nt, None, &[]).unwrap_err();
    assert!(e.message.contains("takes one letter here"), "{}", e.message);
    assert_eq!(e.span.start, 5);
}

/// A composite symbol is found by its text whatever its brackets, sized bars too: a notation
/// that declares |s/σ|_i reads `\left|\frac{s}{\sigma}\right|_i` as that particle quantity.
#[test]
fn a_composite_symbol_in_sized_bars_is_found() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/notation.toml")).unwrap();
    let text =
        text.replacen("[particles]\n", "[particles]\n'|\\frac{s}{\\sigma}|' = { quantity = \"s_over_sigma\" }\n", 1);
    let nt = Notation::parse(&text, "bars.toml").unwrap();
    let src = "\\sum_i \\nu_i \\left|\\frac{s}{\\sigma}\\right|_i W(|\\mathbf{r} - \\mathbf{r}_i|)";
    let toks = lex(src, 0).unwrap();
    let point = point_indices(&toks, src, &nt);
    let (e, _) = parse_side(&toks, src, &nt, None, &point).unwrap_or_else(|e| panic!("{}", e.located(src)));
    let Kind::SphSum { body, .. } = &e.kind else { panic!("{}", e.canonical()) };
    let Kind::Prod(fs) = &body.kind else { panic!("{}", e.canonical()) };
    assert!(fs.iter().any(|f| matches!(f.kind, Kind::Particle(ParticleQ::SOverSigma, 0))), "{}", e.canonical());
}

/// A number's span is its digits, offset by where the display starts in its document (a
/// sentence's full stop after it is not part of it); a malformed one is named over all of it.
#[test]
fn number_spans_are_their_digits_in_the_document() {
    let base = 40;
    let toks = lex("s + 12.5 + 3.", base).unwrap();
    let nums: Vec<(f64, usize, usize)> = toks
        .iter()
        .filter_map(|t| match t.tok {
            derivcheck::read::lex::Tok::Num(v) => Some((v, t.span.start, t.span.end)),
            _ => None,
        })
        .collect();
    assert_eq!(nums, vec![(12.5, base + 4, base + 8), (3.0, base + 11, base + 12)]);
    let e = lex("s + 1.2.3 T", base).expect_err("1.2.3");
    assert_eq!(e.message, "`1.2.3` is not a number");
    assert_eq!((e.span.start, e.span.end), (base + 4, base + 9));
}

/// A sum may skip the particles outside the field point's support only when its summand
/// carries W(|r − r_i|) (or its gradient) of its own particle as a factor.
#[test]
fn a_sum_is_kernel_weighted_only_by_a_kernel_centred_on_the_field_point() {
    let weighted = |src: &str| match read(src).kind {
        Kind::SphSum { kernel_weighted, .. } => kernel_weighted,
        other => panic!("{src}: {other:?}"),
    };
    assert!(weighted("\\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|)"));
    assert!(weighted("\\sum_i \\nu_i W(|\\mathbf{r}_i - \\mathbf{r}|)"));
    assert!(weighted("\\sum_i \\nu_i \\mathbf{v}_i \\cdot \\nabla W(|\\mathbf{r} - \\mathbf{r}_i|)"));
    // A kernel factor weights the summand through a fraction's numerator, every term of a
    // bracketed sum, and an inner sum's summand (only the cost depends on it: the skipped
    // particles add exactly zero).
    assert!(weighted("\\sum_i \\frac{\\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|)}{\\sigma_i}"));
    assert!(weighted(
        "\\sum_i \\nu_i \\left(W(|\\mathbf{r} - \\mathbf{r}_i|) + \\sigma_i W(|\\mathbf{r} - \\mathbf{r}_i|)\\right)"
    ));
    assert!(!weighted("\\sum_i \\nu_i \\left(W(|\\mathbf{r} - \\mathbf{r}_i|) + \\sigma_i\\right)"));
    assert!(weighted(
        "\\sum_i \\nu_i \\sum_j \\nu_j W(|\\mathbf{r} - \\mathbf{r}_i|) W(|\\mathbf{r} - \\mathbf{r}_j|)"
    ));
    assert!(!weighted("\\sum_i \\nu_i"));
    assert!(!weighted("\\sum_i \\nu_i W(|\\mathbf{r} + \\mathbf{r}_i|)"));
    assert!(!weighted("\\sum_i \\nu_i W(|\\mathbf{r}_i - \\mathbf{r}_i|)"));
    // The inner sum's kernel is between two particles: not weighted; the outer one is.
    let e = read("\\sum_j \\nu_j W(|\\mathbf{r} - \\mathbf{r}_j|) \\sum_i \\nu_i W(|\\mathbf{r}_j - \\mathbf{r}_i|)");
    let Kind::SphSum { kernel_weighted: outer, body, .. } = &e.kind else { panic!("{}", e.canonical()) };
    let Kind::Prod(fs) = &body.kind else { panic!("{}", e.canonical()) };
    let inner = fs.iter().find_map(|f| match &f.kind {
        Kind::SphSum { kernel_weighted, .. } => Some(*kernel_weighted),
        _ => None,
    });
    assert_eq!((*outer, inner), (true, Some(false)), "{}", e.canonical());
}

/// `\label{…}` and `\tag{…}` are skipped whole, the text after them read on; a character
/// outside the subset is named over its own bytes, where the display starts in its document.
#[test]
fn labels_are_skipped_and_foreign_characters_spanned() {
    let base = 30;
    let kinds =
        |src: &str| lex(src, base).unwrap().into_iter().map(|t| (t.tok, t.span.start - base)).collect::<Vec<_>>();
    use derivcheck::read::lex::Tok;
    assert_eq!(kinds("s \\label{eq:sx} + T"), vec![(Tok::Letter('s'), 0), (Tok::Plus, 16), (Tok::Letter('T'), 18)]);
    assert_eq!(kinds("s \\tag{3} = T"), vec![(Tok::Letter('s'), 0), (Tok::Eq, 10), (Tok::Letter('T'), 12)]);
    let e = lex("s + é", base).expect_err("é");
    assert!(e.message.contains("the character `é`"), "{}", e.message);
    assert_eq!((e.span.start, e.span.end), (base + 4, base + 6));
}

/// Numbers are written back exactly as a reader of LaTeX wants them: integers without a
/// decimal point, fractions in their shortest round-trip form, large values without an
/// exponent, and −0 as 0.
#[test]
fn numbers_are_written_back_exactly() {
    use derivcheck::read::expr::format_num;
    for (x, want) in
        [(3.0, "3"), (-3.0, "-3"), (0.5, "0.5"), (0.1, "0.1"), (1e20, "100000000000000000000"), (-0.0, "0"), (0.0, "0")]
    {
        assert_eq!(format_num(x), want, "{x:?}");
    }
}

/// A particle index prints as itself, in the tree and in what `read` says it binds: σ*_a is
/// particle a's, and a sum's ν_b the summed particle's (printed i).
#[test]
fn a_particle_index_prints_as_its_letter() {
    let nt = Notation::base();
    let doc =
        derivcheck::read::document::read("$$\\sigma^*_a = \\sum_b \\nu_b W_{ab} \\tag{a}$$\n", "p.md", false, &nt)
            .unwrap();
    let p = Program::new(doc, nt);
    let c = &p.equations[0];
    let lhs = c.chains[0].lhs.as_ref().unwrap().expr.canonical();
    let rhs = c.chains[0].steps[0].2.as_ref().unwrap().expr.canonical();
    assert_eq!(lhs, "\\sigma^*_{a}");
    assert!(rhs.contains("W_{a i}") && rhs.contains("\\nu_{i}"), "{rhs}");
    assert!(
        c.bindings.iter().any(|b| b.meaning == "field sigma_star at the position of particle a"),
        "{:?}",
        c.bindings
    );
    assert_eq!(derivcheck::read::expr::particle_letter(derivcheck::read::expr::particle_var('b')), Some('b'));
    assert_eq!(derivcheck::read::expr::particle_letter(0), None);
}
