//! The vocabulary beyond the excerpt's symbols: definitions in the text, the equation of
//! state the notation defines, and equations for every particle. A document of right and
//! planted-wrong steps (tests/documents/vocabulary.md) with its expected verdicts and lines;
//! each construct evaluated against an independent value (the model's own definitions,
//! closed forms, finite differences), never the evaluator itself; the teeth of holding lines.

use crate::common::verify_text;
use derivcheck::check::chain::{outcome, residual_at};
use derivcheck::check::edits::{Edit, apply, candidates};
use derivcheck::check::findings::{PremiseUse, Report, Verdict};
use derivcheck::check::program::{ClaimKind, Program};
use derivcheck::check::samples::{Samples, SphSample, per_particle};
use derivcheck::check::verify::{fresh_samples, verify_program};
use derivcheck::eval::{Env, Sample, Val};
use derivcheck::read::document;
use derivcheck::read::expr::particle_var;
use std::path::Path;
use std::sync::{Arc, OnceLock};

fn program() -> &'static Program {
    static P: OnceLock<Program> = OnceLock::new();
    P.get_or_init(|| {
        let nt = crate::common::notation();
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/documents/vocabulary.md");
        Program::new(document::load(&path, &nt).unwrap(), nt)
    })
}

fn samples() -> &'static (Samples, Samples) {
    static S: OnceLock<(Samples, Samples)> = OnceLock::new();
    S.get_or_init(|| (Samples::random(5, 16, 4), fresh_samples(5, 16)))
}

fn report() -> &'static Report {
    static R: OnceLock<Report> = OnceLock::new();
    R.get_or_init(|| verify_program(program(), &samples().0, &samples().1))
}

fn verdict(id: &str) -> (Verdict, Option<usize>) {
    let e = report().equation(id).unwrap_or_else(|| panic!("no equation {id}"));
    (e.verdict, e.enters)
}

fn reason(id: &str) -> String {
    report().equation(id).unwrap().reason.clone().unwrap_or_default()
}

const HOLDS: (Verdict, Option<usize>) = (Verdict::Holds, None);

#[test]
fn definitions_are_not_claims_and_later_equations_read_through_them() {
    assert_eq!(verdict("d1"), (Verdict::Definition, None));
    assert_eq!(verdict("d7"), (Verdict::Definition, None));
    assert_eq!(verdict("d2"), HOLDS);
    assert_eq!(verdict("d3"), (Verdict::Fails, Some(1)));
    // The claim after a definition's `≡` is its line 2, checked against the definition.
    assert_eq!(verdict("d4"), HOLDS);
    assert_eq!(report().equation("d4").unwrap().lines.iter().map(|l| l.index).collect::<Vec<_>>(), [2]);
    assert_eq!(verdict("d5"), HOLDS);
    // A failing claim that uses a definition names it in its reading.
    let d3 = report().equation("d3").unwrap();
    assert!(d3.reading.contains("`\\mathcal{F}` by Eq. d1 (line 11, column 3)"), "{}", d3.reading);
    // Used before its definition; defined twice: errors naming the symbol and both places.
    assert_eq!(verdict("d6").0, Verdict::NotCheckable);
    assert!(
        reason("d6").contains("`Y` is used before its definition (Eq. d7 (line 29, column 3))"),
        "{}",
        reason("d6")
    );
    assert!(reason("d6").contains("line 27, column 3"), "{}", reason("d6"));
    assert_eq!(verdict("d8").0, Verdict::NotCheckable);
    assert!(
        reason("d8")
            .contains("line 31, column 3: `X` is defined again: it is already defined by Eq. d4 (line 21, column 3)"),
        "{}",
        reason("d8")
    );
}

#[test]
fn definition_errors_name_the_symbol_and_where() {
    let r = verify_text(
        "<!-- derivcheck: premise = bulk -->\n\
         $$Z \\equiv Z + 1 \\tag{c1}$$\n\n\
         $$Q \\equiv \\Xi \\tag{c2}$$\n\n\
         $$Q = 1 \\tag{c3}$$\n\n\
         $$T \\equiv 2 \\tag{c4}$$\n\n\
         $$U_a \\equiv \\sigma_b \\tag{c5}$$\n\n\
         $$s = Z \\equiv 2 \\tag{c6}$$\n",
        3,
        4,
    );
    let why = |id: &str| r.equation(id).unwrap().reason.clone().unwrap_or_default();
    assert!(why("c1").contains("`Z` is defined in terms of itself"), "{}", why("c1"));
    assert!(
        why("c2").contains("the definition of `Q` does not read") && why("c2").contains("unbound symbol `\\Xi`"),
        "{}",
        why("c2")
    );
    // A later use of a definition that does not read names it and its error.
    assert!(why("c3").contains("`Q`: its definition (Eq. c2 (line 4, column 3)) does not read"), "{}", why("c3"));
    assert!(why("c4").contains("`T` is already a field in the notation"), "{}", why("c4"));
    assert!(why("c5").contains("uses the particle index b, which its left side does not name"), "{}", why("c5"));
    assert!(why("c6").contains("a definition (`\\equiv`, `:=`) after an `=`"), "{}", why("c6"));
    for id in ["c1", "c2", "c3", "c4", "c5", "c6"] {
        assert_eq!(r.equation(id).unwrap().verdict, Verdict::NotCheckable, "{id}");
    }
}

#[test]
fn the_equation_of_state_reads_from_the_notation() {
    for id in ["e1", "e2", "e3", "e5", "e6", "e8", "e9"] {
        assert_eq!(verdict(id), HOLDS, "{id}: {}", reason(id));
    }
    for id in ["e4", "e7", "e10"] {
        assert_eq!(verdict(id), (Verdict::Fails, Some(1)), "{id}");
    }
    // T(s): the field written with its argument is the field (rule field-arguments).
    let e9 = program().equations.iter().find(|c| c.id == "e9").unwrap();
    assert!(e9.rules.contains("field-arguments"), "{:?}", e9.rules);
}

#[test]
fn equations_for_every_particle_are_checked_at_every_particle() {
    assert_eq!(verdict("p20"), (Verdict::Definition, None));
    assert_eq!(verdict("p21"), HOLDS);
    assert_eq!(verdict("p22"), (Verdict::Fails, Some(1)));
    for id in ["p1", "p2", "p4", "p6", "p7", "p8", "p9", "p11"] {
        assert_eq!(verdict(id), HOLDS, "{id}: {}", reason(id));
    }
    for id in ["p3", "p5", "p10"] {
        assert_eq!(verdict(id), (Verdict::Fails, Some(1)), "{id}");
    }
    // ∇_a σ_b: the SPH ∂σ_b/∂r_a or the field-point gradient (0)? Not decided, so not read.
    assert_eq!(verdict("p12").0, Verdict::NotCheckable);
    assert!(
        reason("p12").contains("∂σ_b/∂r_a") && reason("p12").contains("The notation decides neither"),
        "{}",
        reason("p12")
    );
    // ∇_j of a summed particle is not ∇_a: not read (a false pass before).
    assert_eq!(verdict("p13").0, Verdict::NotCheckable);
    assert!(
        reason("p13").contains("∇ with respect to the position of a particle the equation is not checked at"),
        "{}",
        reason("p13")
    );
    // Eq. 319 at particle a (its sign right), and ∂/∂τ of the sum ṽ_a is: other particles'
    // densities depend on τ alone there, their rates as in a sum over i.
    for id in ["p14", "p15", "p16", "p17", "p18"] {
        assert_eq!(verdict(id), HOLDS, "{id}: {}", reason(id));
    }
    // A pair equation's worst sample names both particles.
    assert_eq!(verdict("p19"), (Verdict::Fails, Some(1)));
    let w = report().equation("p19").unwrap().worst.as_ref().unwrap();
    assert!(w.origin.contains("particle a = ") && w.origin.contains(", b = "), "{}", w.origin);
    // A sign slip in a particle equation is found and corrected.
    let p3 = report().equation("p3").unwrap();
    assert!(
        p3.corrections
            .iter()
            .any(|c| c.edits.join(" ").contains("flip the sign of `\\vec{v}_b`") && c.holds_on_fresh_samples)
    );
    // The samples of an equation about particle a sit on a particle each.
    let particles = |id: &str| program().equations.iter().find(|c| c.id == id).unwrap().particles.clone();
    // Σ_b binds b: p1 and p2 are about particle a; p11 and p19 about every pair (a, b).
    assert_eq!(particles("p2"), ['a']);
    assert_eq!(particles("p6"), ['a']);
    assert_eq!(particles("p11"), ['a', 'b']);
    assert_eq!(particles("p19"), ['a', 'b']);
}

#[test]
fn an_index_bound_by_no_sum_is_not_renamed_silently() {
    for id in ["i1", "i2"] {
        assert_eq!(verdict(id).0, Verdict::NotCheckable, "{id}");
    }
    assert!(
        reason("i1").contains("`\\vec{v}_i`: the index `i` is bound by no sum") && reason("i1").contains("column 25"),
        "{}",
        reason("i1")
    );
    assert!(
        reason("i2").contains("`\\mathbf{r}_i`: the index `i` is bound by no sum")
            && reason("i2").contains("column 30"),
        "{}",
        reason("i2")
    );
    // The excerpt's own pattern is read, and the renaming is listed in the reading.
    assert_eq!(verdict("j1"), HOLDS);
    // A field's arguments at a summed particle are that particle's position; a bracket of
    // anything else after a field is a product.
    assert_eq!(verdict("j2"), HOLDS);
    assert_eq!(verdict("j3"), HOLDS);
    // A renamed index that appears elsewhere too is not renamed.
    let r = verify_text(
        "<!-- derivcheck: premise = bulk -->\n$$\\sum_j \\nu_j W(|\\mathbf{r} - \\mathbf{r}_j|) + \\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_j|) = 2 \\sigma^* \\tag{r1}$$\n",
        3,
        4,
    );
    let e = r.equation("r1").unwrap();
    assert_eq!(e.verdict, Verdict::NotCheckable);
    let why = e.reason.as_deref().unwrap();
    assert!(why.contains("the index `j` is read as `i` in a kernel's argument") && why.contains("column 8"), "{why}");
}

/// Under the ideal premise a step is decided on ideal scenes: the correct ∂s*/∂τ holds, and
/// in a chain the error is found where it enters (line 4), not at the correct line 3.
#[test]
fn a_premise_decides_where_a_verdict_is_decided() {
    assert_eq!(verdict("q1"), HOLDS);
    assert_eq!(verdict("q3"), (Verdict::Fails, Some(4)));
    let q3 = report().equation("q3").unwrap();
    assert!(q3.lines.iter().filter(|l| l.index < 4).all(|l| l.holds), "{:?}", q3.lines);
    for id in ["q1", "q2", "q5"] {
        assert_eq!(verdict(id), HOLDS, "{id}");
        assert!(matches!(report().equation(id).unwrap().premise_use, Some(PremiseUse::Used { line: 1, .. })), "{id}");
    }
    // What the premise sets is printed as itself where the premise breaks: q6 and q7 use it.
    for id in ["q6", "q7"] {
        assert_eq!(verdict(id), HOLDS, "{id}");
        assert!(
            matches!(report().equation(id).unwrap().premise_use, Some(PremiseUse::Used { line: 1, .. })),
            "{id}: {:?}",
            report().equation(id).unwrap().premise_use
        );
    }
    // The same statement under the bulk premise fails (p10).
    assert_eq!(verdict("p10"), (Verdict::Fails, Some(1)));
}

/// An equation made only of the notation's tensors and numbers is a tensor identity, with
/// no premise comment.
#[test]
fn a_tensor_identity_needs_no_premise() {
    let r = verify_text("$$\\Delta^{\\mu\\nu} u_\\nu = 0 \\tag{t1}$$\n\n$$\\Delta^\\mu_\\mu = 4 \\tag{t2}$$\n", 3, 4);
    assert_eq!((r.equation("t1").unwrap().verdict, r.equation("t1").unwrap().enters), HOLDS);
    assert_eq!(r.equation("t2").unwrap().verdict, Verdict::Fails);
    assert_eq!(r.equation("t1").unwrap().decided_on, derivcheck::check::findings::DecidedOn::FourVelocities);
}

/// σ_a, σ_b beside it, and a field at particle b's position against the model's own
/// definitions (num-dual on `own_density`, `fields`), not the evaluator's.
#[test]
fn particle_quantities_match_the_model() {
    use derivcheck::read::lex::lex;
    use derivcheck::read::parse::parse_side;
    use num_dual::Dual64;
    let nt = crate::common::notation();
    let read = |src: &str| parse_side(&lex(src, 0).unwrap(), src, &nt, None, &[]).unwrap().0;
    let (base, _) = samples();
    let refs: Vec<&SphSample> = base.bulk.iter().take(24).collect();
    let per = per_particle(&refs, &['a', 'b']);
    assert!(per.len() > 50, "{}", per.len());
    let eval = |s: &Sample, src: &str| match Env::new(s, &program().defs, false).eval(&read(src)).unwrap() {
        Val::S(n) => n,
        _ => panic!("{src}"),
    };
    for s in &per {
        let smp = &s.sample;
        let (a, b) = (smp.assignment[0].1, smp.assignment[1].1);
        let tau = smp.point[0];
        // σ_a and its rate along a's trajectory: the model's own density on a dual in τ.
        let own = derivcheck::model::own_density(&s.scene, a, Dual64::from_re(tau).derivative());
        let sa = eval(smp, "\\sigma_a");
        assert!((sa.v - own.re).abs() <= 1e-13 * own.re, "{} {}", sa.v, own.re);
        let rate = eval(smp, "\\frac{d \\sigma_a}{d \\tau}");
        assert!((rate.v - own.eps).abs() <= 1e-12 * (own.eps.abs() + own.re), "{} {}", rate.v, own.eps);
        // σ_b: its value, and its rate (∂/∂τ and d/dτ alike: it depends on τ alone).
        let own_b = derivcheck::model::own_density(&s.scene, b, Dual64::from_re(tau).derivative());
        assert!((eval(smp, "\\sigma_b").v - own_b.re).abs() <= 1e-13 * own_b.re);
        for src in ["\\frac{d \\sigma_b}{d \\tau}", "\\frac{\\partial \\sigma_b}{\\partial \\tau}", "\\dot{\\sigma}_b"]
        {
            let rate_b = eval(smp, src);
            assert!(
                (rate_b.v - own_b.eps).abs() <= 1e-12 * (own_b.eps.abs() + own_b.re),
                "{src}: {} {}",
                rate_b.v,
                own_b.eps
            );
        }
        // T_b: the field at r_b(τ).
        let rb = s.scene.particles[b].position_at(tau - s.scene.tau0);
        if let Ok(f) = derivcheck::model::fields::<f64>(&s.scene, tau, rb[0], rb[1]) {
            assert!((eval(smp, "T_b").v - f.T).abs() <= 1e-13 * f.T);
        }
    }
}

/// ∂X/∂Y along the EOS against closed forms (conformal: dP/dT = s, dP/dε = 1/3) and against
/// central differences in s of the defined quantities.
#[test]
fn derivatives_along_the_eos_match_closed_forms() {
    let r = verify_text(
        "<!-- derivcheck: premise = bulk -->\n\
         $$\\frac{\\partial w}{\\partial T} = 4 s \\tag{k1}$$\n\n\
         $$\\frac{\\partial P}{\\partial s} = \\frac{T}{3} \\tag{k2}$$\n\n\
         $$\\frac{\\partial (\\epsilon / T)}{\\partial T} = \\frac{2 s}{T} \\tag{k3}$$\n\n\
         $$\\nabla c_s^2 = 0 \\tag{k4}$$\n\n\
         $$\\frac{\\partial \\frac{\\epsilon}{T}}{\\partial T} = \\frac{9 s}{4 T} \\tag{k5}$$\n\n\
         $$\\frac{\\partial \\frac{\\epsilon}{T}}{\\partial T} = \\frac{2 s}{T} \\tag{k8}$$\n\n\
         $$\\frac{\\partial \\sqrt{s}}{\\partial \\tau} = \\frac{1}{2 \\sqrt{s}} \\frac{\\partial s}{\\partial \\tau} \\tag{k6}$$\n\n\
         $$\\frac{\\partial c_s^2}{\\partial T} = 0 \\tag{k7}$$\n",
        3,
        6,
    );
    for id in ["k1", "k2", "k4", "k5", "k6"] {
        let e = r.equation(id).unwrap();
        assert_eq!((e.verdict, e.enters), HOLDS, "{id}: {:?}", e.reason);
    }
    assert_eq!(r.equation("k8").unwrap().verdict, Verdict::Fails);
    // An inline `/` between symbols is refused; a derivative along the EOS of one is not read.
    assert_eq!(r.equation("k3").unwrap().verdict, Verdict::NotCheckable);
    let k7 = r.equation("k7").unwrap();
    assert_eq!(k7.verdict, Verdict::NotCheckable);
    assert!(k7.reason.as_deref().unwrap().contains("a derivative along the EOS of a derivative along the EOS"));
}

/// The jet in s of a defined quantity against central differences of its closed form.
#[test]
fn the_eos_jet_matches_finite_differences() {
    use derivcheck::eval::thermo::jet;
    use derivcheck::read::lex::lex;
    use derivcheck::read::parse::{Context, parse_side_in};
    let p = program();
    let src = "\\frac{\\epsilon}{T} + \\sqrt{P}";
    let toks = lex(src, 0).unwrap();
    let cx = Context { nt: &p.notation, premise: None, point: &[], syms: &p.symbols, at: usize::MAX };
    let e = parse_side_in(&toks, src, &cx).unwrap().0;
    for s in samples().0.bulk.iter().take(30) {
        let j = jet(&e, &s.sample, &p.defs, "conformal", 0).unwrap();
        let kappa = s.scene.eos.parameter("kappa").unwrap();
        // ε/T + √P = 3κT³/4 + √κ T²/2 with T = (s/κ)^{1/3}.
        let f = |sv: f64| {
            let t = (sv / kappa).cbrt();
            0.75 * kappa * t.powi(3) + 0.5 * kappa.sqrt() * t * t
        };
        let sv = s.sample.field(1).v;
        let h = 1e-3 * sv;
        let d1 = (f(sv + h) - f(sv - h)) / (2.0 * h);
        let d2 = (f(sv + h) - 2.0 * f(sv) + f(sv - h)) / (h * h);
        assert!((j.c[0] - f(sv)).abs() <= 1e-13 * f(sv).abs(), "{} {}", j.c[0], f(sv));
        assert!((j.c[1] - d1).abs() <= 1e-6 * d1.abs(), "{} {d1}", j.c[1]);
        assert!((j.c[2] - d2).abs() <= 1e-4 * d2.abs(), "{} {d2}", j.c[2]);
        // Its value's scale counts each term's magnitude at least once.
        assert!(j.s[0] >= j.c[0].abs(), "{:?}", j);
    }
}

/// In every holding line of the document, flipping or dropping any one summand makes it
/// fail: the definitions, EOS symbols and particle indices give the checks no slack.
#[test]
fn flipping_or_dropping_any_summand_of_a_holding_line_makes_it_fail() {
    let p = program();
    let (base, _) = samples();
    let all: Vec<&SphSample> = base.ideal.iter().chain(&base.bulk).collect();
    let ideal: Vec<&SphSample> = base.ideal.iter().collect();
    let mut tried = 0;
    for c in p.equations.iter().filter(|c| c.kind == ClaimKind::Chain && c.error.is_none()) {
        let restricted = c.premise.as_deref() == Some("ideal");
        let chosen = if restricted { &ideal } else { &all };
        let per: Vec<SphSample>;
        let samples: Vec<&SphSample> = if c.particles.is_empty() {
            chosen.clone()
        } else {
            per = per_particle(chosen, &c.particles);
            per.iter().collect()
        };
        for ch in &c.chains {
            let Ok(lhs) = &ch.lhs else { continue };
            for (line, _, step) in &ch.steps {
                let Ok(rhs) = step else { continue };
                if !outcome(&samples, p, &lhs.expr, &rhs.expr, false, false).holds() {
                    continue;
                }
                for edit in candidates(&rhs.expr, &p.doc.text, &p.notation) {
                    if !matches!(edit, Edit::FlipSign(_) | Edit::Drop(_)) {
                        continue;
                    }
                    let (edited, _) = apply(&rhs.expr, std::slice::from_ref(&edit));
                    if outcome(&samples, p, &rhs.expr, &edited, false, true).holds() {
                        continue;
                    }
                    tried += 1;
                    assert!(
                        !outcome(&samples, p, &lhs.expr, &edited, false, true).holds(),
                        "{} line {line}: {edit:?}",
                        c.id
                    );
                }
            }
        }
    }
    assert!(tried >= 25, "only {tried} edits tried");
}

/// A sign slipped inside a sum's body (a bracket of three terms under Σ_i): the report
/// proposes the flip of that one term, re-read and holding on fresh scenes.
#[test]
fn a_correction_inside_a_sums_body_is_found() {
    let r = verify_text(
        "<!-- derivcheck: premise = bulk -->\n$$\\frac{\\partial \\tilde{v}}{\\partial \\tau} = \\sum_i \\nu_i \\left[\\frac{1}{\\sigma_i} \\frac{\\partial |\\vec{v}_i|}{\\partial \\tau} W(|\\mathbf{r} - \\mathbf{r}_i|) + \\frac{|\\vec{v}_i|}{\\sigma_i} \\vec{v}_i \\cdot \\nabla W(|\\mathbf{r} - \\mathbf{r}_i|) - \\frac{|\\vec{v}_i|}{\\sigma_i^2} \\frac{\\partial \\sigma_i}{\\partial \\tau} W(|\\mathbf{r} - \\mathbf{r}_i|)\\right] \\tag{b1}$$\n",
        4,
        8,
    );
    let e = r.equation("b1").unwrap();
    assert_eq!((e.verdict, e.enters), (Verdict::Fails, Some(1)));
    let c = e
        .corrections
        .iter()
        .find(|c| c.edits.join(" ").contains("flip the sign of `\\frac{|\\vec{v}_i|}{\\sigma_i} \\vec{v}_i \\cdot \\nabla W(|\\mathbf{r} - \\mathbf{r}_i|)`"))
        .unwrap_or_else(|| panic!("{:?}", e.corrections));
    assert!(c.latex.contains("- \\frac{|\\vec{v}_i|}{\\sigma_i} \\vec{v}_i \\cdot"), "{}", c.latex);
    assert!(c.holds_on_fresh_samples && c.reread, "{c:?}");
}

/// The residual of a per-particle line at one sample is what the chain checker uses: a line
/// that holds at every particle holds at each (no particle's sample is dropped).
#[test]
fn every_particle_is_a_sample() {
    let p = program();
    let c = p.equations.iter().find(|c| c.id == "p2").unwrap();
    let (base, _) = samples();
    let refs: Vec<&SphSample> = base.bulk.iter().collect();
    let per = per_particle(&refs, &c.particles);
    let scenes: std::collections::BTreeSet<usize> = per.iter().map(|s| Arc::as_ptr(&s.scene) as usize).collect();
    let particles: usize =
        base.bulk.iter().map(|s| Arc::as_ptr(&s.scene) as usize).collect::<std::collections::BTreeSet<_>>().len();
    assert_eq!(scenes.len(), particles);
    let (Ok(l), Some((_, _, Ok(rhs)))) = (&c.chains[0].lhs, c.chains[0].steps.first()) else { panic!() };
    for s in &per {
        assert_eq!(s.sample.assignment[0].0, particle_var('a'));
        let x = residual_at(&s.sample, p, &l.expr, &rhs.expr, false).unwrap();
        assert!(x <= derivcheck::check::tolerance::tolerance(), "{} {x}", s.origin);
    }
}

/// The rounding scale of a derivative along the EOS bounds its error and has teeth: c_s² of
/// the conformal EOS is 1/3 to within the tolerance times its scale, the scale is within
/// the tolerance's own factor of the value, and a planted error of twice the tolerance fails
/// where half of it holds.
#[test]
fn the_scale_of_an_eos_derivative_is_tested_both_ways() {
    use derivcheck::check::tolerance::tolerance;
    use derivcheck::read::lex::lex;
    use derivcheck::read::parse::{Context, parse_side_in};
    let p = program();
    let read = |src: &str| {
        let toks = lex(src, 0).unwrap();
        let cx = Context { nt: &p.notation, premise: None, point: &[], syms: &p.symbols, at: usize::MAX };
        parse_side_in(&toks, src, &cx).unwrap().0
    };
    let cs2 = read("c_s^2");
    let mut worst = 0.0f64;
    for s in samples().0.bulk.iter().take(40) {
        let Val::S(g) = Env::new(&s.sample, &p.defs, false).eval(&cs2).unwrap() else { panic!() };
        assert!((g.v - 1.0 / 3.0).abs() <= tolerance() * g.sv, "{} {}", g.v, g.sv);
        assert!(g.sv >= g.v.abs() && g.sv <= 64.0 * g.v.abs(), "{:?}", g);
        worst = worst.max(g.sv / g.v);
        // Planted errors relative to both sides' scales (1/3 printed has scale 1/3).
        for (factor, holds) in [(2.0, false), (0.5, true)] {
            let delta = factor * tolerance() * (g.sv + 1.0 / 3.0);
            let rhs = read(&format!("\\frac{{1}}{{3}} + {}", 1e-300f64.max(delta)));
            let x = residual_at(&s.sample, p, &cs2, &rhs, false).unwrap();
            assert_eq!(x <= tolerance(), holds, "factor {factor}: residual {x}");
        }
    }
    assert!(worst > 1.0, "{worst}");
}

/// docs/reading.md's notation reference names every symbol, shorthand, definition, EOS
/// constant, index, premise, tensor and rule of the default notation, so it cannot go stale.
#[test]
fn the_notation_reference_lists_everything_the_notation_declares() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/reading.md")).unwrap();
    let reference = &doc[doc.find("## Notation reference").expect("the section")..];
    let nt = crate::common::notation();
    let mut names: Vec<String> = Vec::new();
    names.extend(nt.coordinates.keys().cloned());
    names.extend(nt.fields.keys().cloned());
    names.extend(nt.particles.keys().cloned());
    names.extend(nt.functions.keys().cloned());
    names.extend(nt.definitions.by_equation.keys().cloned());
    let spelled = |latex: &str| latex.split("\\equiv").next().unwrap().trim().to_string();
    names.extend(nt.definitions.latex.iter().map(|d| spelled(&d.latex)));
    for (kind, e) in &nt.eos.kinds {
        names.push(kind.clone());
        names.extend(e.constants.keys().cloned());
        names.extend(e.definitions.iter().map(|d| spelled(&d.latex)));
    }
    names.extend(nt.eos.state.iter().cloned());
    names.extend(nt.indices.point.iter().cloned());
    names.extend(nt.indices.particle.iter().cloned());
    names.extend(nt.indices.sum_upper.iter().cloned());
    names.extend(nt.indices.time_argument.clone());
    names.extend(nt.indices.summed.iter().cloned());
    names.extend(nt.premises.keys().cloned());
    names.extend(nt.tensors.keys().cloned());
    names.extend(nt.rules.keys().cloned());
    names.extend(nt.diagnosis.factors.iter().cloned());
    names.extend(nt.sections.keys().cloned());
    let missing: Vec<&String> = names.iter().filter(|n| !reference.contains(&format!("`{n}`"))).collect();
    assert!(missing.is_empty(), "docs/reading.md, Notation reference, does not list: {missing:?}");
    // And every rule the parser applies has its prose in the notation.
    for rule in derivcheck::read::parse::RULES {
        assert!(nt.rules.contains_key(rule), "{rule}");
    }
}
