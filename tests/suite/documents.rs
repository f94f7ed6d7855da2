//! Derivations the excerpt does not contain, written in its notation: right steps and steps
//! with planted errors, single equations and chains, both premises, an unbound symbol, in
//! Markdown and in LaTeX. Their verdicts and the line where an error enters.

use crate::common;

use common::{c_dt, normal_document, verify_text};
use derivcheck::check::findings::{Report, Verdict};
use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::verify::{fresh_samples, verify_program};
use derivcheck::read::document;
use std::path::Path;

fn report(file: &str) -> Report {
    let nt = crate::common::notation();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/documents").join(file);
    let doc = document::load(&path, &nt).unwrap();
    let p = Program::new(doc, nt);
    verify_program(&p, &Samples::random(4, 16, 4), &fresh_samples(4, 16))
}

fn verdict(r: &Report, id: &str) -> (Verdict, Option<usize>) {
    let e = r.equation(id).unwrap_or_else(|| panic!("no equation {id}"));
    (e.verdict, e.enters)
}

#[test]
fn a_markdown_derivation_gets_the_right_verdicts_and_lines() {
    let r = report("steps.md");
    assert_eq!(verdict(&r, "1"), (Verdict::Holds, None));
    // The planted sign of s/τ enters at line 2 of the chain; line 1 holds.
    assert_eq!(verdict(&r, "2"), (Verdict::Fails, Some(2)));
    let e2 = r.equation("2").unwrap();
    assert!(e2.lines[0].holds && !e2.lines[1].holds);
    assert!(
        e2.corrections.iter().any(|c| c.line == 2 && c.edits.join(" ").contains(r"flip the sign of `\frac{s}{\tau}`"))
    );
    assert!(e2.corrections.iter().all(|c| c.holds_on_fresh_samples && c.reread));
    assert_eq!(verdict(&r, "3"), (Verdict::Holds, None));
    // ∇s* without (s/σ)_i is wrong in the bulk case …
    assert_eq!(verdict(&r, "4"), (Verdict::Fails, Some(1)));
    // … and right under the ideal premise, where it is decided on ideal scenes only; it uses
    // the premise (on bulk scenes it fails).
    assert_eq!(verdict(&r, "5"), (Verdict::Holds, None));
    let e5 = r.equation("5").unwrap();
    assert_eq!(
        e5.decided_on,
        derivcheck::check::findings::DecidedOn::Scenes(derivcheck::read::notation::Scenes::Ideal)
    );
    assert!(
        matches!(e5.premise_use, Some(derivcheck::check::findings::PremiseUse::Used { line: 1, .. })),
        "{:?}",
        e5.premise_use
    );
    assert_eq!(verdict(&r, "6"), (Verdict::Holds, None));
    // An unbound symbol: not checkable, with the symbol and its position named.
    let e7 = r.equation("7").unwrap();
    assert_eq!(e7.verdict, Verdict::NotCheckable);
    let why = e7.reason.as_deref().unwrap();
    assert!(why.contains(r"unbound symbol `\Xi`") && why.contains("column"), "{why}");
}

#[test]
fn a_latex_derivation_is_read_the_same_way() {
    let r = report("steps.tex");
    // Numbered as LaTeX numbers it, (1), its \label kept beside the number.
    assert_eq!(verdict(&r, "1"), (Verdict::Holds, None));
    assert_eq!(r.equation("1").unwrap().label.as_deref(), Some("eq:grad-s"));
    // An align chain: γ³ right, then γ² wrong at line 2.
    assert_eq!(verdict(&r, "b2"), (Verdict::Fails, Some(2)));
    let e = r.equation("b2").unwrap();
    assert!(e.corrections.iter().any(|c| c.latex.contains(r"\gamma^3")), "{:?}", e.corrections);
}

/// `check --scene` on a scene that breaks the ideal premise: every equation under it is
/// not checkable, naming the premise and the particle value that breaks it, and says whether
/// it holds there anyway; the equations under no restricting premise are checked.
#[test]
fn a_bulk_scene_decides_no_equation_whose_premise_it_breaks() {
    let dir = std::env::temp_dir().join(format!("derivcheck-documents-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("bulk.toml");
    std::fs::write(
        &scene,
        "tau0 = 1.7\nh = 0.9\n[eos]\nkind = \"conformal\"\nkappa = 2.5\n[[particles]]\nx = 0.0\ny = 0.0\nvx = 0.4\nvy = 0.1\nnu = 1.0\ns_over_sigma = 1.3\ns_over_sigma_rate = 0.2\n[[particles]]\nx = 0.6\ny = 0.2\nvx = -0.2\nvy = 0.5\nnu = 1.2\ns_over_sigma = 0.8\ns_over_sigma_rate = -0.1\n",
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .args(["check", "--scene", scene.to_str().unwrap(), "--at", "1.8,0.2,0.1", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let eq = |id: &str| v["equations"].as_array().unwrap().iter().find(|e| e["id"] == id).unwrap().clone();
    for id in ["309", "310", "311", "313", "314", "315", "316", "317", "318", "319"] {
        let e = eq(id);
        assert_eq!(e["verdict"], "not-checkable", "{id}");
        let why = e["reason"].as_str().unwrap();
        assert!(why.contains("premise `ideal`") && why.contains("particle 0 has s_over_sigma = 1.3"), "{id}: {why}");
    }
    let note = |id: &str| {
        eq(id)["notes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap().to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    // 309–311 and 318 hold without the premise; 316 and 317 rest on it (s* = σ*, s/σ = 1).
    for id in ["309", "310", "311", "318"] {
        assert!(note(id).contains("it holds there"), "{id}: {}", note(id));
    }
    for id in ["316", "317"] {
        assert!(note(id).contains("it fails there"), "{id}: {}", note(id));
    }
    // The bulk section and the normal are decided on this scene.
    for id in ["307", "308", "320", "321"] {
        assert_ne!(eq(id)["verdict"], "not-checkable", "{id}");
    }
}

/// `derivcheck read` shows how each equation was read: canonical trees, bindings with their
/// positions, the rules used, and errors with line and column.
#[test]
fn read_shows_the_reading() {
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stdout).into_owned())
    };
    let (code, out) = run(&["read", "--json"]);
    assert_eq!(code, Some(0));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // The manifest's two documents; the excerpt first.
    assert_eq!(v["documents"].as_array().unwrap().len(), 2);
    let eqs = v["documents"][0]["equations"].as_array().unwrap();
    let e313 = eqs.iter().find(|e| e["id"] == "313").unwrap();
    assert_eq!(e313["premise"], "ideal");
    assert!(e313["rules"].as_array().unwrap().iter().any(|r| r == "free-index-in-sum"), "{}", e313["rules"]);
    let step = &e313["claims"][0]["steps"][0];
    assert!(step["canonical"].as_str().unwrap().contains("\\sum_{i=1}^{N}"), "{step}");
    assert!(
        e313["bindings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|b| b["meaning"].as_str().unwrap().contains("field gamma") && b["column"].is_u64())
    );
    // Eq. 324 is read on bulk flows: its d/dt along the flow, named where it stands, and the
    // flows it is decided on.
    let e324 = eqs.iter().find(|e| e["id"] == "324").unwrap();
    assert_eq!(e324["premise"], "bulk-hydro");
    assert!(e324["claims"][0]["lhs"]["error"].is_null(), "{e324}");
    assert!(
        e324["bindings"].as_array().unwrap().iter().any(|b| b["text"] == "\\frac{d}{dt}"
            && b["meaning"].as_str().unwrap().contains("along the flow")
            && b["column"] == 3),
        "{e324}"
    );
    assert!(e324["decided_on"].as_str().unwrap().starts_with("flows of the premise `bulk-hydro`"), "{e324}");
    assert!(e324["rules"].as_array().unwrap().iter().any(|r| r == "time-derivative"), "{e324}");
    // Text: a document with an unbound symbol names it with its line and column.
    let (code, out) = run(&["read", "--notation", "derivations/notation.toml", "tests/documents/steps.md"]);
    assert_eq!(code, Some(0));
    assert!(out.contains("unbound symbol `\\Xi`") && out.contains("line 31, column 98:"), "{out}");
    assert!(out.contains("rule unsubscripted-in-sum") || out.contains("rule point-unsubscripted"), "{out}");
}

/// The diagnosis multiplies inside a sum by a particle factor (σ_i), and spells a starred
/// factor as printed.
#[test]
fn particle_factors_and_starred_spellings_in_corrections() {
    // The sum alone (m1), and as a factor of a product (m2): the particle factor joins its body.
    for (id, text) in [
        ("m1", "$$\\tilde{v} = \\sum_i \\nu_i |\\vec{v}_i| W(|\\mathbf{r} - \\mathbf{r}_i|) \\tag{m1}$$"),
        (
            "m2",
            "$$\\gamma \\tilde{v} = \\gamma \\sum_i \\nu_i |\\vec{v}_i| W(|\\mathbf{r} - \\mathbf{r}_i|) \\tag{m2}$$",
        ),
    ] {
        let text = format!("<!-- derivcheck: premise = bulk -->\n{text}\n");
        let nt = crate::common::notation();
        let doc = document::read(&text, "m.md", false, &nt).unwrap();
        let r = verify_program(&Program::new(doc, nt), &Samples::random(6, 12, 4), &fresh_samples(6, 12));
        let e = r.equation(id).unwrap();
        assert_eq!((e.verdict, e.enters), (Verdict::Fails, Some(1)), "{id}");
        let c = e
            .corrections
            .iter()
            .find(|c| c.edits.join(" ").contains("divide"))
            .unwrap_or_else(|| panic!("{id}: {:?}", e.corrections));
        assert!(c.edits.join(" ").contains("\\sigma_i") && c.holds_on_fresh_samples && c.reread, "{id}: {c:?}");
        assert!(c.latex.contains("\\frac{1}{\\sigma_i}"), "{id}: {}", c.latex);
    }
    // A notation that lets the diagnosis use s* spells it as the line prints it.
    let mut nt = crate::common::notation();
    nt.diagnosis.factors.push("s_star".into());
    let src = "\\frac{\\gamma}{\\tau} s_\\alpha^*";
    let toks = derivcheck::read::lex::lex(src, 0).unwrap();
    let (line, _) = derivcheck::read::parse::parse_side(&toks, src, &nt, None, &["\\alpha".into()]).unwrap();
    let described: Vec<String> = derivcheck::check::edits::candidates(&line, src, &nt)
        .iter()
        .map(|e| derivcheck::check::edits::describe(&line, src, e))
        .collect();
    assert!(described.iter().any(|d| d.ends_with("by s_\\alpha^*")), "{described:?}");
    // So is σ_i, a particle factor, braced as printed (the plain spelling is for a line that
    // does not print it).
    let nt = crate::common::notation();
    let src = "\\sum_i \\nu_i \\frac{W(|\\mathbf{r} - \\mathbf{r}_i|)}{\\sigma_{i}}";
    let toks = derivcheck::read::lex::lex(src, 0).unwrap();
    let (line, _) = derivcheck::read::parse::parse_side(&toks, src, &nt, None, &[]).unwrap();
    let described: Vec<String> = derivcheck::check::edits::candidates(&line, src, &nt)
        .iter()
        .map(|e| derivcheck::check::edits::describe(&line, src, e))
        .collect();
    assert!(described.iter().any(|d| d.ends_with("by \\sigma_{i}")), "{described:?}");
    assert!(!described.iter().any(|d| d.ends_with("by \\sigma_i")), "{described:?}");
}

/// The diagnosis may multiply or divide by a listed factor a line does not print (Eq. 317
/// lacks a 1/τ it never prints), but not in a tensor identity: there only what is printed.
#[test]
fn unprinted_factors_are_offered_only_outside_tensor_identities() {
    let nt = crate::common::notation();
    let described = |src: &str| -> Vec<String> {
        let toks = derivcheck::read::lex::lex(src, 0).unwrap();
        let (line, _) = derivcheck::read::parse::parse_side(&toks, src, &nt, None, &[]).unwrap();
        derivcheck::check::edits::candidates(&line, src, &nt)
            .iter()
            .map(|e| derivcheck::check::edits::describe(&line, src, e))
            .collect()
    };
    let scalar = described("s + \\gamma");
    assert!(["\\tau", "\\gamma"].iter().all(|f| scalar.iter().any(|d| d.ends_with(&format!("by {f}")))), "{scalar:?}");
    // Only listed factors: s is printed but not in the notation's diagnosis list.
    assert!(!scalar.iter().any(|d| d.ends_with("by s")), "{scalar:?}");
    // A field the line does not print is offered in the notation's spelling of that field.
    let scalar = described("s + \\tau");
    assert!(scalar.iter().any(|d| d.ends_with("by \\gamma")), "{scalar:?}");
    assert!(!scalar.iter().any(|d| d.ends_with("by T")), "{scalar:?}");
    let tensor = described("\\Delta^{\\mu}_{\\mu} + u^\\mu u_\\mu");
    assert!(!tensor.is_empty() && tensor.iter().all(|d| !d.contains(" by ")), "{tensor:?}");
    // A listed factor a tensor identity does print (τ here) is offered there, and only it.
    let tensor = described("\\tau u^\\mu u_\\mu + \\Delta^{\\mu}_{\\mu}");
    let by: Vec<&String> = tensor.iter().filter(|d| d.contains(" by ")).collect();
    assert!(!by.is_empty() && by.iter().all(|d| d.ends_with("by \\tau")), "{tensor:?}");
    // A field beside u^μ (Eq. 324's right side) is no tensor identity: τ, never printed, is offered.
    let mixed = described("\\frac{1}{T} \\partial_\\mu u^\\mu");
    assert!(mixed.iter().any(|d| d.ends_with("by \\tau")), "{mixed:?}");
}

/// Each candidate edit of `src` (a side that is the whole text) that `keep` keeps, spliced
/// into the text; sorted.
fn spliced(src: &str, keep: impl Fn(&derivcheck::check::edits::Edit) -> bool) -> Vec<String> {
    use derivcheck::check::edits::{candidates, splice};
    let nt = crate::common::notation();
    let toks = derivcheck::read::lex::lex(src, 0).unwrap();
    let (line, _) = derivcheck::read::parse::parse_side(&toks, src, &nt, None, &[]).unwrap();
    let side = derivcheck::read::Span { start: 0, end: src.len() };
    let mut out: Vec<String> =
        candidates(&line, src, &nt).into_iter().filter(|e| keep(e)).map(|e| splice(&line, side, src, &[e])).collect();
    out.sort();
    out
}

/// A flip of a summand's sign splices the text even where the side begins the text (no byte
/// before it to look at for a sign): a sign is inserted before the first summand, and a
/// later one's `+` becomes `-`.
#[test]
fn a_sign_flip_splices_a_side_at_the_start_of_its_text() {
    use derivcheck::check::edits::Edit;
    let flipped = |src: &str| spliced(src, |e| matches!(e, Edit::FlipSign(_)));
    assert_eq!(flipped("s + \\tau"), ["-s + \\tau", "s - \\tau"]);
    // Through a `\cdot` to the sum it multiplies (on either side of it), besides the whole side.
    for (src, want) in [
        (
            r"\gamma \cdot \left(s + \tau\right)",
            [
                r"-\gamma \cdot \left(s + \tau\right)",
                r"\gamma \cdot \left(-s + \tau\right)",
                r"\gamma \cdot \left(s - \tau\right)",
            ],
        ),
        (
            r"\left(s + \tau\right) \cdot \gamma",
            [
                r"-\left(s + \tau\right) \cdot \gamma",
                r"\left(-s + \tau\right) \cdot \gamma",
                r"\left(s - \tau\right) \cdot \gamma",
            ],
        ),
    ] {
        assert_eq!(flipped(src), want, "{src}");
    }
}

/// Multiplying by a factor the summand raises to an integer power raises the power
/// (`\gamma^2` → `\gamma^3`); one raised to a fractional power is not an integer power to
/// raise: the factor is written beside it.
#[test]
fn only_an_integer_power_is_raised_by_a_correction() {
    use derivcheck::check::edits::Edit;
    let multiplied = |src: &str| spliced(src, |e| matches!(e, Edit::Multiply(_, f) if f.latex == "\\gamma"));
    assert_eq!(multiplied("s \\gamma^2"), ["s \\gamma^3"]);
    assert_eq!(multiplied("s \\gamma^{0.5}"), ["\\gamma s \\gamma^{0.5}"]);
}

/// Stripping bars is offered where they turn a particle's velocity into its speed (|v⃗_i| for
/// v⃗_i, the slip the excerpt's ṽ invites), and nowhere else: the bars of W's distance or of
/// a scalar are no such slip.
#[test]
fn bars_are_stripped_only_from_a_velocity() {
    use derivcheck::check::edits::{Edit, candidates};
    let nt = crate::common::notation();
    let src = "\\sum_i \\nu_i \\frac{|\\mathbf{v}_i|}{\\sigma_i} W(|\\mathbf{r} - \\mathbf{r}_i|) + \\left| s - \\gamma \\right|";
    let toks = derivcheck::read::lex::lex(src, 0).unwrap();
    let (line, _) = derivcheck::read::parse::parse_side(&toks, src, &nt, None, &[]).unwrap();
    let strips = candidates(&line, src, &nt).into_iter().filter(|e| matches!(e, Edit::StripAbs(_))).count();
    assert_eq!(strips, 1);
}

/// A normal's components are matched to the names the notation declares, in order: printed
/// in another order they are not checkable, and the reason names the component.
#[test]
fn a_normal_with_its_components_out_of_order_is_named() {
    for (a, b, verdict) in [("n_x", "n_y", Verdict::Holds), ("n_y", "n_x", Verdict::NotCheckable)] {
        let text = normal_document([("n_\\tau", &c_dt("\\tau")), (a, &c_dt("x")), (b, &c_dt("y"))]);
        let r = verify_text(&text, 4, 8);
        let e = r.equation("307").unwrap();
        assert_eq!(e.verdict, verdict, "{a}, {b}: {:?}", e.reason);
        if verdict == Verdict::NotCheckable {
            let why = e.reason.as_deref().unwrap_or_default();
            assert!(why.contains("`(n_y)_\\alpha` where the notation names `(n_x)_\\alpha`"), "{why}");
        }
    }
}

/// A failing side claim (an `\underbrace`) in a step that holds: the equation fails at that
/// line, the worst sample is the side claim's (not the holding step's, which shares its line
/// number), and no correction is searched for it (multiplying by τ would make it hold).
#[test]
fn a_failing_side_claim_is_reported_with_its_own_worst_sample_and_not_corrected() {
    let text =
        "<!-- derivcheck: premise = bulk -->\n$$s = \\underbrace{\\frac{s^*}{\\tau \\gamma}}_{= \\tau s} \\tag{u}$$\n";
    let r = verify_text(text, 4, 8);
    let e = r.equation("u").unwrap();
    assert_eq!((e.verdict, e.enters), (Verdict::Fails, Some(1)));
    assert!(e.lines.iter().any(|l| l.side_claim && !l.holds) && e.lines.iter().any(|l| !l.side_claim && l.holds));
    assert!(e.corrections.is_empty(), "{:?}", e.corrections);
    let w = e.worst.as_ref().expect("a worst sample");
    assert!(w.rel_residual > 0.1, "{}", w.rel_residual);
    let shown = derivcheck::report::text::render(&r);
    assert!(shown.contains("reported, not corrected"), "{shown}");
}

/// The first step of a later chain (after `\quad`) is a step, not a side claim: it is
/// searched for a correction, and where none is found the report says that, not that a side
/// claim is never corrected.
#[test]
fn a_failing_later_chain_is_searched_and_reported_as_a_step() {
    let text = "$$s = \\frac{s^*}{\\tau \\gamma}, \\quad T = \\sigma^* \\gamma^3 \\tag{q}$$\n";
    let r = verify_text(text, 4, 8);
    let e = r.equation("q").unwrap();
    assert_eq!((e.verdict, e.enters), (Verdict::Fails, Some(2)));
    assert!(e.corrections.is_empty(), "{:?}", e.corrections);
    assert!(e.lines.iter().all(|l| !l.side_claim), "{:?}", e.lines);
    let shown = derivcheck::report::text::render(&r);
    assert!(shown.contains("no single edit or pair of edits"), "{shown}");
    assert!(!shown.contains("reported, not corrected"), "{shown}");
}

/// A normal's component printed as a sum of terms with the wrong sign: the correction negates
/// the whole row, not its first term.
#[test]
fn a_component_printed_as_a_sum_is_flipped_whole() {
    let half = "\\frac{c_\\alpha}{2} \\frac{\\partial T_\\alpha}{\\partial y}";
    let n_y = format!("-{half} - {half}");
    let r = verify_text(&normal_document([("n_\\tau", &c_dt("\\tau")), ("n_x", &c_dt("x")), ("n_y", &n_y)]), 4, 8);
    let e = r.equation("307").unwrap();
    assert_eq!((e.verdict, e.enters), (Verdict::Fails, Some(3)));
    let c = e.corrections.iter().find(|c| c.line == 3 && c.edits[0].contains("covariant")).expect("a flip of n_y");
    assert_eq!(c.latex, format!("-\\left(-{half} - {half}\\right)"));
    assert!(c.holds_on_fresh_samples);
}

/// Dropping the first summand of a sum splices the printed text up to the next summand's
/// sign: the correction reads as the physicist would write it.
#[test]
fn dropping_a_first_summand_keeps_the_next_sign() {
    // (Spaced as typed: the splice must find the sign, not assume one space before it.)
    let text = "<!-- derivcheck: premise = bulk -->\n$$s = \\tau   - \\frac{s^*}{\\tau \\gamma} + 2 s \\tag{d}$$\n";
    let r = verify_text(text, 4, 8);
    let e = r.equation("d").unwrap();
    let c = e.corrections.iter().find(|c| c.edits.iter().any(|x| x.starts_with("drop"))).expect("a drop");
    assert_eq!(c.latex.trim(), "- \\frac{s^*}{\\tau \\gamma} + 2 s");
    assert!(c.holds_on_fresh_samples && c.reread, "{c:?}");
}

/// Only a kernel centred on the field point, W(|r − r_i|), lets a sum over i skip the
/// particles outside the point's support: a kernel between two particles, W(|r_j − r_i|), is
/// not zero there. A particle's own density σ_j = Σ_i ν_i W(|r_j − r_i|) written out inside a
/// sum over j must equal σ_j, on a scene that reaches well beyond one support (a Gubser
/// lattice, 2,809 particles; the particles j near the point see particles i beyond it).
#[test]
fn a_kernel_between_two_particles_does_not_restrict_a_sum_to_the_field_point() {
    use derivcheck::check::{program::Program, samples::Samples};
    let text = "$$\\sum_j \\nu_j W(|\\mathbf{r} - \\mathbf{r}_j|) \\sum_i \\nu_i W(|\\mathbf{r}_j - \\mathbf{r}_i|) = \\sum_j \\nu_j W(|\\mathbf{r} - \\mathbf{r}_j|) \\sigma_j \\tag{own}$$\n";
    let nt = crate::common::notation();
    let doc = derivcheck::read::document::read(text, "own.md", false, &nt).unwrap();
    let scene = derivcheck::model::gubser::Gubser::default().scene(0.1, 1.3, 2.6).unwrap();
    let points = [[1.0, 0.03, -0.02], [1.0, 0.41, 0.27]];
    let (samples, skipped) = Samples::from_scene(scene, &points, "gubser", 1, 4);
    assert!(skipped.is_empty(), "{skipped:?}");
    let r = verify_program(&Program::new(doc, nt), &samples, &fresh_samples(1, 2));
    let e = r.equation("own").unwrap();
    assert_eq!(e.verdict, Verdict::Holds, "{}", derivcheck::report::text::render(&r));
}

/// A display's number is a trailing `\quad (N)` only: a parenthesized number that ends the
/// mathematics without `\quad` is mathematics, and a `\quad (word)` with no digit is not a
/// number either. And `\left…\right` is a bracket for splitting a display at `=`, whatever
/// its delimiters (`|` closes nothing else).
#[test]
fn only_a_quad_and_a_number_number_a_display() {
    let text = "$$s = s + (0)$$\n\n$$s = s \\quad (2a)$$\n\n$$\\left(s\\right) = s$$\n\n$$\\left|s\\right| = s$$\n";
    let r = verify_text(text, 4, 2);
    let ids: Vec<&str> = r.equations.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(ids, ["display-1", "2a", "display-3", "display-4"]);
    for e in &r.equations {
        assert_eq!(e.verdict, Verdict::Holds, "{}: {}", e.id, derivcheck::report::text::render(&r));
    }
    let nt = crate::common::notation();
    let d = derivcheck::read::document::read("$$s = s \\quad (ab)$$\n", "t.md", false, &nt).unwrap();
    assert_eq!(d.equations[0].id, "display-1");
}

/// A normal that is right (n_μ = c ∂_μT) on a scene of one particle and wrong on two: its n_x
/// carries the factor Σ_i ν_i, which is 1 for one particle of weight 1 and 2 for two. On two
/// particles it fails under both readings; dropping either particle gives a scene where the
/// covariant reading holds, so the failure does not shrink: the reported scene keeps both.
#[test]
fn a_failing_normal_shrinks_only_to_scenes_where_both_readings_still_fail() {
    use derivcheck::model::{Conformal, Eos, Particle, Scene};
    let point = [1.3, 0.1, -0.2];
    let a = Particle::new([0.1, 0.3], [0.0, 0.3], 1.0);
    let b = Particle::new([0.5, -0.5], [0.2, -0.1], 1.0);
    let scene = |ps: Vec<Particle>| Scene::new(1.3, 0.9, Eos::Conformal(Conformal { kappa: 2.5 }), ps).unwrap();
    let n_x = format!("{} \\sum_i \\nu_i", c_dt("x"));
    let text = normal_document([("n_\\tau", &c_dt("\\tau")), ("n_x", &n_x), ("n_y", &c_dt("y"))]);
    let nt = crate::common::notation();
    let p = Program::new(document::read(&text, "t.md", false, &nt).unwrap(), nt);
    let on = |s: Scene| {
        let (samples, skipped) = Samples::from_scene(s, &[point], "s.toml", 4, 8);
        assert!(skipped.is_empty(), "{skipped:?}");
        verify_program(&p, &samples, &fresh_samples(4, 8))
    };
    let r = on(scene(vec![a.clone(), b.clone()]));
    let e = r.equation("307").unwrap();
    assert_eq!(e.verdict, Verdict::Fails);
    let w = e.worst.as_ref().expect("a worst sample");
    assert_eq!((w.particles, w.shrunk_particles), (2, 2), "{}", w.shrunk_toml);
    // Either particle alone: the printed normal is c ∂_μT there, no failure to shrink to.
    for one in [a, b] {
        let r = on(scene(vec![one]));
        let e = r.equation("307").unwrap();
        assert!(e.worst.is_none(), "{:?}", e.worst);
    }
}

/// A correction that raises a power past 9 or lowers it below 0 writes the exponent braced, as LaTeX
/// needs (`\\gamma^10` would be γ¹ followed by 0).
#[test]
fn a_raised_power_is_written_braced_when_it_needs_braces() {
    for (printed, want) in
        [("\\gamma^{10} = \\gamma^{9}", "\\gamma^{10}"), ("\\frac{1}{\\gamma} = \\gamma^{0}", "\\gamma^{-1}")]
    {
        let r = verify_text(&format!("$${printed} \\tag{{p}}$$\n"), 4, 8);
        let e = r.equation("p").unwrap();
        assert_eq!((e.verdict, e.enters), (Verdict::Fails, Some(1)), "{printed}");
        let c = e.corrections.iter().find(|c| c.line == 1).unwrap_or_else(|| panic!("{printed}: {:?}", e.corrections));
        assert_eq!(c.latex, want, "{printed}");
        assert!(c.holds_on_fresh_samples, "{printed}");
    }
}

/// Multiplying a fraction by a factor its numerator does not hold takes it out of the
/// denominator: the denominator's power goes down by one.
#[test]
fn multiplying_a_fraction_lowers_the_power_in_its_denominator() {
    for (printed, want) in [
        ("\\frac{\\tau}{\\gamma} = \\frac{\\tau}{\\gamma^2}", "\\frac{\\tau}{\\gamma}"),
        ("\\frac{\\tau}{s \\gamma^2} = \\frac{\\tau}{s \\gamma^3}", "\\frac{\\tau}{s \\gamma^2}"),
    ] {
        let r = verify_text(&format!("$${printed} \\tag{{p}}$$\n"), 4, 8);
        let e = r.equation("p").unwrap();
        assert_eq!((e.verdict, e.enters), (Verdict::Fails, Some(1)), "{printed}");
        let c =
            e.corrections.iter().find(|c| c.latex == want).unwrap_or_else(|| panic!("{printed}: {:?}", e.corrections));
        assert!(c.line == 1 && c.holds_on_fresh_samples, "{printed}: {c:?}");
    }
}

/// Flipping the sign of a leading minus drops the minus wherever the sum stands: at the start
/// of a side, in a numerator, in brackets (it wrote `\left(+1 - \gamma\right)` there); a
/// later summand's minus becomes a plus, at the top of a side and in a numerator alike.
#[test]
fn a_flipped_leading_minus_goes_away() {
    // Each left side is the truth written otherwise: an edit that turns the right side into
    // the left side again (up to the order of terms and factors) restates the claim and is
    // never proposed.
    for (printed, want) in [
        ("2 + \\gamma - 1 = 1 - \\gamma", "1 + \\gamma"),
        ("\\frac{2 + \\gamma - 1}{\\tau} = \\frac{1 - \\gamma}{\\tau}", "\\frac{1 + \\gamma}{\\tau}"),
        ("-\\gamma + 2 - 1 = -1 - \\gamma", "1 - \\gamma"),
        ("\\frac{2 - \\gamma - 1}{\\tau} = \\frac{-1 - \\gamma}{\\tau}", "\\frac{1 - \\gamma}{\\tau}"),
        ("\\tau - \\tau \\gamma = \\tau \\left(-1 - \\gamma\\right)", "\\tau \\left(1 - \\gamma\\right)"),
        ("\\tau - \\tau \\gamma = \\tau \\left( - 1 - \\gamma\\right)", "\\tau \\left( 1 - \\gamma\\right)"),
    ] {
        let r = verify_text(&format!("$${printed} \\tag{{p}}$$\n"), 4, 8);
        let e = r.equation("p").unwrap();
        assert_eq!((e.verdict, e.enters), (Verdict::Fails, Some(1)), "{printed}");
        let c = e.corrections.iter().find(|c| c.line == 1).unwrap_or_else(|| panic!("{printed}: {:?}", e.corrections));
        assert_eq!(c.latex, want, "{printed}");
    }
}

/// A row of two claims side by side (`A = B, \\quad C = D`) is two claims, the comma before
/// the `\\quad` dropped; a `\\quad` with no `=` on one side of it is only space.
#[test]
fn a_quad_between_two_equalities_separates_two_claims() {
    let nt = crate::common::notation();
    let sides = |text: &str| -> Vec<Vec<String>> {
        let d = document::read(text, "t.md", false, &nt).unwrap();
        let e = &d.equations[0];
        assert!(e.error.is_none(), "{:?}", e.error);
        e.claims
            .iter()
            .map(|c| {
                std::iter::once(&c.lhs)
                    .chain(c.steps.iter().map(|s| &s.side))
                    .map(|s| text[s.span.start..s.span.end].trim().to_string())
                    .collect()
            })
            .collect()
    };
    assert_eq!(
        sides("$$s = \\frac{s^*}{\\tau \\gamma}, \\quad T = s \\tag{c}$$\n"),
        [vec!["s", "\\frac{s^*}{\\tau \\gamma}"], vec!["T", "s"]]
    );
    // Without the comma the clause ends where it ends: its last token stays.
    assert_eq!(
        sides("$$s = \\frac{s^*}{\\tau \\gamma} \\quad T = s \\tag{c}$$\n"),
        [vec!["s", "\\frac{s^*}{\\tau \\gamma}"], vec!["T", "s"]]
    );
    assert_eq!(
        sides("$$s = \\frac{s^*}{\\tau} \\quad \\gamma \\tag{c}$$\n"),
        [vec!["s", "\\frac{s^*}{\\tau} \\quad \\gamma"]]
    );
    assert_eq!(sides("$$s \\quad = \\quad s^* \\tag{c}$$\n"), [vec!["s", "s^*"]]);
}

/// An enumeration label is dropped only before a claim: a row that is only `1.` is a row
/// with no `=`, an error, not nothing.
#[test]
fn a_lone_enumeration_label_is_not_a_claim() {
    let nt = crate::common::notation();
    let text = "$$\\begin{aligned} s &= \\frac{s^*}{\\tau \\gamma} \\\\ 1. \\end{aligned} \\tag{e}$$\n";
    let d = document::read(text, "t.md", false, &nt).unwrap();
    let e = d.equations[0].error.as_ref().expect("an error");
    assert!(e.message.contains("a row with no `=`"), "{}", e.message);
    assert_eq!(&text[e.span.start..e.span.end], "1");
    let text = "$$\\begin{aligned} 1. \\quad s &= \\frac{s^*}{\\tau \\gamma} \\end{aligned} \\tag{e}$$\n";
    let d = document::read(text, "t.md", false, &nt).unwrap();
    assert!(d.equations[0].error.is_none() && d.equations[0].claims.len() == 1, "{:?}", d.equations[0]);
}

/// A sum after `\cdot` (read as a factor, not at the start of a term) takes the rest of the
/// term as its summand, as at the start: γ · Σ_i ν_i W = γ σ*.
#[test]
fn a_sum_after_a_dot_is_read_as_a_sum() {
    let sum = "\\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|)";
    for (rhs, verdict) in [("\\gamma \\sigma^*", Verdict::Holds), ("2 \\gamma \\sigma^*", Verdict::Fails)] {
        let r = verify_text(&format!("$$\\gamma \\cdot {sum} = {rhs} \\tag{{d}}$$\n"), 4, 8);
        let e = r.equation("d").unwrap();
        assert_eq!(e.verdict, verdict, "{rhs}: {:?}", e.reason);
    }
}

/// An environment's name without its closing brace is an error at its opening brace, not a
/// name read to the end of the display.
#[test]
fn an_environment_name_without_its_closing_brace_is_named() {
    let nt = crate::common::notation();
    for text in
        ["$$\\begin{aligned s &= \\gamma \\tag{e}$$\n", "$$\\begin{aligned} s &= \\gamma \\end{aligned \\tag{e}$$\n"]
    {
        let d = document::read(text, "t.md", false, &nt).unwrap();
        let e = d.equations[0].error.as_ref().unwrap_or_else(|| panic!("{text}: no error"));
        assert!(e.message.contains("without its closing }"), "{}", e.message);
        assert_eq!(&text[e.span.start..e.span.end], "{", "{text}");
        assert!(text[e.span.end..].starts_with("aligned"), "{text}");
    }
}

/// Dropping the first summand and flipping the sign of the next (a pair of edits) writes the
/// next summand alone, without the `+` its flipped sign became.
#[test]
fn a_correction_does_not_start_with_a_plus() {
    let r = verify_text("$$s = \\gamma - \\frac{s^*}{\\tau \\gamma} \\tag{d}$$\n", 4, 8);
    let e = r.equation("d").unwrap();
    let c = e.corrections.iter().find(|c| c.line == 1).unwrap_or_else(|| panic!("{:?}", e.corrections));
    assert_eq!(c.latex, "\\frac{s^*}{\\tau \\gamma}");
    assert!(c.holds_on_fresh_samples && c.reread, "{c:?}");
}

/// A document's equations are found by their number; an unknown number finds none.
#[test]
fn a_documents_equation_is_found_by_its_number() {
    let nt = crate::common::notation();
    let d = document::read("$$s = \\gamma \\tag{a}$$\n\n$$s = \\tau \\tag{b}$$\n", "t.md", false, &nt).unwrap();
    assert_eq!(d.equation("b").map(|e| e.latex.as_str()), Some("s = \\tau \\tag{b}"));
    assert!(d.equation("c").is_none());
}

/// Dropping the first summand of a sum inside brackets (signed or not) takes the `+` after
/// it too: the bracket keeps the rest as the physicist would write it.
#[test]
fn dropping_the_first_summand_in_brackets_takes_its_plus() {
    for first in ["\\gamma", "- \\gamma"] {
        let r = verify_text(
            &format!("$$s = \\frac{{s^*}}{{\\tau}} \\left({first} + \\frac{{1}}{{\\gamma}}\\right) \\tag{{b}}$$\n"),
            4,
            8,
        );
        let e = r.equation("b").unwrap();
        let c = e
            .corrections
            .iter()
            .find(|c| c.edits.join(" ").contains("drop"))
            .unwrap_or_else(|| panic!("{first}: {:?}", e.corrections));
        assert_eq!(c.latex, "\\frac{s^*}{\\tau} \\left(\\frac{1}{\\gamma}\\right)", "{first}");
        assert!(c.holds_on_fresh_samples && c.reread, "{c:?}");
    }
}

/// A sum in a numerator is an edit site: a stray summand there is dropped in the fraction.
#[test]
fn a_summand_in_a_numerator_is_dropped_in_place() {
    let r = verify_text("$$s = \\frac{s^* + \\tau}{\\tau \\gamma} \\tag{n}$$\n", 4, 8);
    let e = r.equation("n").unwrap();
    let c = e
        .corrections
        .iter()
        .find(|c| c.edits.join(" ").contains("drop"))
        .unwrap_or_else(|| panic!("{:?}", e.corrections));
    assert_eq!(c.latex, "\\frac{s^*}{\\tau \\gamma}");
    assert!(c.holds_on_fresh_samples && c.reread, "{c:?}");
}

/// Under the ideal premise an equation is decided on the scenes that keep it, whatever its
/// symbols: on a bulk scene each is not checkable, and the report says whether it holds
/// there anyway (no reading rule guesses what the premise is used for).
#[test]
fn on_a_scene_that_breaks_the_premise_an_equation_says_whether_it_holds_there() {
    use derivcheck::model::Scene;
    let text = "<!-- derivcheck: premise = ideal -->\n\
        $$s \\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_i|) = s \\sigma^* \\tag{w1}$$\n\n\
        $$s^* = \\sigma^* \\tag{w2}$$\n";
    let nt = crate::common::notation();
    let p = Program::new(document::read(text, "t.md", false, &nt).unwrap(), nt);
    let bulk = Scene::from_toml_str(
        "tau0 = 1.7\nh = 0.9\n[eos]\nkind = \"conformal\"\nkappa = 2.5\n[[particles]]\nx = 0.0\ny = 0.0\nvx = 0.4\nvy = 0.1\nnu = 1.0\ns_over_sigma = 1.0\ns_over_sigma_rate = 0.2\n[[particles]]\nx = 0.6\ny = 0.2\nvx = -0.2\nvy = 0.5\nnu = 1.2\ns_over_sigma = 0.8\ns_over_sigma_rate = -0.1\n",
        "bulk.toml",
    )
    .unwrap();
    let (samples, _) = Samples::from_scene(bulk, &[[1.8, 0.2, 0.1]], "bulk.toml", 4, 8);
    assert!(samples.ideal.is_empty() && samples.bulk.len() == 1);
    let r = verify_program(&p, &samples, &fresh_samples(4, 8));
    for (id, there) in [("w1", "it holds there"), ("w2", "it fails there at line 1")] {
        let e = r.equation(id).unwrap();
        assert_eq!(e.verdict, Verdict::NotCheckable, "{id}");
        // The value that breaks it: particle 0's rate (its s/σ is 1).
        let why = e.reason.as_deref().unwrap();
        assert!(why.contains("particle 0 has s_over_sigma_rate = 0.2"), "{id}: {why}");
        assert!(e.notes.iter().any(|n| n.contains(there)), "{id}: {:?}", e.notes);
    }
    // On random samples both are decided on the ideal ones: w1 holds without the premise, w2 uses it.
    let r = verify_program(&p, &Samples::random(4, 8, 4), &fresh_samples(4, 8));
    use derivcheck::check::findings::PremiseUse;
    assert!(matches!(r.equation("w1").unwrap().premise_use, Some(PremiseUse::NotUsed { .. })));
    assert!(matches!(r.equation("w2").unwrap().premise_use, Some(PremiseUse::Used { line: 1, .. })));
    assert_eq!(verdict(&r, "w2"), (Verdict::Holds, None));
}

/// A premise the notation marks as not read leaves its equations unread: no chain is
/// compiled for them, whatever they print (the report and `read` give the reason only).
#[test]
fn an_equation_under_a_premise_not_read_is_not_compiled() {
    let mut nt = crate::common::notation();
    nt.premises.get_mut("bulk").unwrap().not_read = Some("not read here".into());
    let text = "<!-- derivcheck: premise = bulk -->\n$$s = \\frac{s^*}{\\tau \\gamma} \\tag{q}$$\n";
    let p = Program::new(document::read(text, "t.md", false, &nt).unwrap(), nt);
    let c = &p.equations[0];
    assert_eq!(c.not_read.as_deref(), Some("not read here"));
    assert!(c.chains.is_empty(), "{:?}", c.chains.len());
}

/// The README's own examples (Checking your own derivation; In index notation; Under the
/// equations of motion), each pasted
/// into a file and run through the binary, print every line the README shows of their output.
#[test]
fn the_readme_example_prints_what_the_readme_says() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    for heading in ["## Checking your own derivation", "## In index notation", "## Under the equations of motion"] {
        let section = &readme[readme.find(heading).unwrap()..];
        let block = |fence: &str| {
            let start = section.find(fence).unwrap() + fence.len();
            &section[start..start + section[start..].find("\n```").unwrap()]
        };
        let dir = std::env::temp_dir().join(format!("derivcheck-readme-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("mine.md");
        std::fs::write(&file, block("```markdown\n")).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
            .args(["verify", file.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0));
        let text = String::from_utf8_lossy(&out.stdout);
        for line in block("```text\n").lines() {
            assert!(text.lines().any(|l| l == line), "{heading}: the README shows `{line}`, the run prints:\n{text}");
        }
    }
}
