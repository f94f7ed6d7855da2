//! The strict base notation (issue 30): tests/documents/strict.md read through the base alone
//! gets the verdict each statement has (worked out by hand: ∇_x T = ∂_x T, Γ^μ_{μτ} = 1/τ in
//! Milne coordinates, Σ_μ of a constant is 4 times it), or a refusal naming its token and
//! column; the overlay only adds; a named file is read through the base. That every token
//! is read (a single changed index changes the tree) is `every_token`'s.

use derivcheck::check::findings::{Report, Verdict};
use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::verify::{fresh_samples, verify_program};
use derivcheck::read::{Notation, document};
use std::path::Path;
use std::process::Command;
use std::sync::OnceLock;

const STRICT: &str = "tests/documents/strict.md";

fn report() -> &'static Report {
    static R: OnceLock<Report> = OnceLock::new();
    R.get_or_init(|| {
        let nt = Notation::base();
        let p = Program::new(document::load(Path::new(STRICT), &nt).unwrap(), nt);
        verify_program(&p, &Samples::random(11, 16, 4), &fresh_samples(11, 16))
    })
}

fn verdict(id: &str) -> Verdict {
    report().equation(id).unwrap_or_else(|| panic!("no equation {id}")).verdict
}

/// The reason an equation is refused, with the line and column it names.
fn refusal(id: &str) -> String {
    let e = report().equation(id).unwrap();
    assert_eq!(e.verdict, Verdict::NotCheckable, "{id}");
    e.reason.clone().unwrap_or_default()
}

/// A document's text read through `nt` and verified on a few scenes: its program and report.
fn verify_text(text: &str, file: &str, nt: Notation) -> (Program, Report) {
    let p = Program::new(document::read(text, file, file.ends_with(".tex"), &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 4, 2), &fresh_samples(3, 4));
    (p, r)
}

/// Why an equation of `r` is refused or fails ("" where it holds).
fn reason_in(r: &Report, id: &str) -> String {
    r.equation(id).unwrap_or_else(|| panic!("no equation {id}")).reason.clone().unwrap_or_default()
}

#[test]
fn nabla_with_a_subscript_is_a_component_of_the_gradient() {
    for id in ["n1", "n2", "n4", "n6"] {
        assert_eq!(verdict(id), Verdict::Holds, "{id}");
    }
    // The x/y slips of the table: both were read `\nabla(T)` and held.
    for id in ["n3", "n5"] {
        assert_eq!(verdict(id), Verdict::Fails, "{id}");
        assert_eq!(report().equation(id).unwrap().enters, Some(1), "{id}");
    }
    let r = refusal("n7");
    assert!(r.contains("line 27, column 10") && r.contains("write \\partial_{\\tau} X"), "{r}");
    let r = refusal("n8");
    assert!(r.contains("line 29, column 10") && r.contains("spacetime index"), "{r}");
    let r = refusal("n9");
    assert!(r.contains("line 31, column 3") && r.contains("takes no upper index"), "{r}");
}

#[test]
fn a_field_takes_no_index() {
    for (id, at, what) in [
        ("t1", "line 35, column 5", "`T` is a scalar field (T) and takes no index: `\\mu`"),
        ("t2", "line 37, column 27", "`\\tilde{v}` is a scalar field (vtilde) and takes no index: `x`"),
        ("t4", "line 41, column 17", "`T` is a scalar field (T) and takes no index: `\\mu`"),
    ] {
        let r = refusal(id);
        assert!(r.contains(at) && r.contains(what), "{id}: {r}");
    }
    // With two indices T is the energy-momentum tensor the base defines for flows: T^μ_μ is
    // its trace, and on the SPH scenes (no flow) it is refused naming the flow's field.
    let r = refusal("t3");
    assert!(r.contains("is a field of flows"), "t3: {r}");
    // A particle's subscript still names its particle.
    assert_eq!(verdict("t5"), Verdict::Holds);
}

#[test]
fn a_sum_over_an_index_is_a_sum_over_coordinates() {
    for id in ["s1", "s2", "s4", "s5", "s6", "s7", "s8", "s9"] {
        assert_eq!(verdict(id), Verdict::Holds, "{id}");
    }
    // 1/τ against 4/τ: both were read as N/τ (a sum over particles) and held.
    assert_eq!(verdict("s3"), Verdict::Fails);
    assert_eq!(verdict("s10"), Verdict::Fails);
    let r = refusal("s11");
    assert!(r.contains("line 75, column 25") && r.contains("`j` is an index of index notation"), "{r}");
    let r = refusal("s12");
    assert!(r.contains("line 77, column 8") && r.contains("runs from 0 to 3"), "{r}");
}

#[test]
fn index_notation_that_breaks_its_rules_is_refused_naming_the_rule() {
    for (id, at, what) in [
        ("d1", "line 81, column 16", "free indices {\\nu↑} on its right side and {\\mu↑} on its left"),
        ("d2", "line 83, column 15", "free indices {\\mu↓} on its right side and none on its left"),
        ("d3", "line 85, column 3", "a free index under a power"),
        ("d4", "line 87, column 3", "`\\cdot` between indexed objects"),
        ("d5", "line 89, column 20", "the number 1 set equal to a tensor with free indices {\\mu↓}"),
    ] {
        let r = refusal(id);
        assert!(r.contains(at) && r.contains("ill-formed index notation") && r.contains(what), "{id}: {r}");
    }
    // A definition whose free indices match is a definition, and its use reads.
    assert_eq!(verdict("d6"), Verdict::Definition);
    assert_eq!(verdict("d7"), Verdict::Holds);
}

/// A 2-vector dotted into a scalar stays a wrong formula (Eq. 323's |v| · ∇W): `fails`, not
/// refused, because the index notation is not what is broken there.
#[test]
fn a_scalar_dotted_into_a_vector_still_fails_by_its_shape() {
    let text = "<!-- derivcheck: premise = bulk -->\n\n$$\\nabla T = \\tilde{v} \\cdot \\nabla T \\tag{q}$$\n";
    let nt = Notation::base();
    let p = Program::new(document::read(text, "q.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 4, 2), &fresh_samples(3, 4));
    assert_eq!(r.equation("q").unwrap().verdict, Verdict::Fails);
}

/// The overlay only adds: a declaration the base makes cannot be changed, and a switch the base
/// leaves off can be turned on; the overlay's readings are the excerpt's and nobody else's.
#[test]
fn an_overlay_only_adds_to_the_base() {
    let changed = "extends = \"base\"\n[coordinates]\n\"x\" = \"y\"\n";
    let e = Notation::parse(changed, "o.toml").unwrap_err().to_string();
    assert!(e.contains("coordinates.x: the base notation declares \"x\"") && e.contains("o.toml"), "{e}");
    let off = "extends = \"base\"\n[indices]\nfield_subscript_is_point = false\n";
    assert!(Notation::parse(off, "o.toml").is_ok());
    let on = Notation::parse("extends = \"base\"\n[indices]\nfield_subscript_is_point = true\n", "o.toml").unwrap();
    assert!(on.indices.field_subscript_is_point && !Notation::base().indices.field_subscript_is_point);
    let e = Notation::parse("extends = \"other\"\n", "o.toml").unwrap_err().to_string();
    assert!(e.contains("only \"base\""), "{e}");
    // Lists are extended, prose replaced.
    let more =
        Notation::parse("extends = \"base\"\n[indices]\nsummed = ['e']\n[rules]\ngradient = \"mine\"\n", "o.toml")
            .unwrap();
    assert_eq!(more.indices.summed, ["c", "d", "e"]);
    assert_eq!(more.rules["gradient"], "mine");
    // The excerpt's notation is an overlay, and its lenient readings are its own.
    let excerpt = crate::common::notation();
    assert_eq!(excerpt.layers.first().map(String::as_str), Some("base"));
    let base = Notation::base();
    assert!(excerpt.indices.free_index_in_sum && !base.indices.free_index_in_sum);
    assert!(excerpt.indices.point.contains(&"\\alpha".to_string()) && base.indices.point.is_empty());
    assert!(excerpt.gradient.alternative.is_some() && base.gradient.alternative.is_none());
    assert!(base.sections.is_empty() && base.equations.is_empty());
}

/// A file named on the command line, even inside this checkout, is read through the base: the
/// report carries none of the excerpt's prose; with --notation it is read through that file,
/// and a document the manifest lists through the manifest's notation.
#[test]
fn a_named_file_is_read_through_the_base() {
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(args).output().unwrap();
        String::from_utf8(out.stdout).unwrap()
    };
    let base = run(&["verify", STRICT]);
    assert!(base.contains("s3            fails"), "{base}");
    assert!(!base.contains("Section VIII") && !base.contains("Eq. 31"), "{base}");
    let overlay = run(&["verify", "--notation", "derivations/notation.toml", STRICT]);
    assert!(overlay.contains("Section VIII"), "{overlay}");
    let excerpt = run(&["verify", "derivations/excerpt.md"]);
    assert!(excerpt.contains("Section VIII") && excerpt.contains("307"), "{excerpt}");
}

/// In `--json`, a line that does not read carries its equation's verdict, not `fails`.
#[test]
fn a_line_that_does_not_read_is_not_checkable_in_json() {
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(["verify", "--json", STRICT]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let eqs = v["equations"].as_array().unwrap();
    let line = |id: &str| eqs.iter().find(|e| e["id"] == id).unwrap()["lines"][0]["verdict"].clone();
    assert_eq!(line("t1"), "not-checkable");
    assert_eq!(line("d5"), "not-checkable");
    assert_eq!(line("n3"), "fails");
    assert_eq!(line("n1"), "holds");
}

/// Constructs physicists commonly write, each read (a right form holds, a planted error fails)
/// or refused saying what to write.
#[test]
fn constructs_physicists_write_are_read_or_refused_saying_what_to_write() {
    // □T = D_μ∂^μT = ∂_μ∂^μT + (1/τ)∂_τT in Milne coordinates; dropping the Γ term fails.
    for id in ["b1", "b2", "k1", "k2", "k4", "k6", "k7", "w1", "w4", "w8"] {
        assert_eq!(verdict(id), Verdict::Holds, "{id}");
    }
    for id in ["b3", "k3", "k5", "k8", "w2"] {
        assert_eq!(verdict(id), Verdict::Fails, "{id}");
    }
    // Two clauses joined by \text{and}: the second (an x/y slip) fails, at its own line.
    assert_eq!(verdict("w3"), Verdict::Fails);
    assert_eq!(report().equation("w3").unwrap().enters, Some(2));
    for (id, at, what) in [
        ("b4", "line 105, column 12", "write \\partial_\\mu \\partial^\\mu X (or \\Box X)"),
        ("k9", "line 127, column 5", "comma notation"),
        ("k10", "line 129, column 6", "write D_\\mu X"),
        ("k11", "line 131, column 13", "symmetrization"),
        ("k12", "line 133, column 13", "antisymmetrization"),
        ("k13", "line 135, column 16", "a matrix is not read"),
        ("w5", "line 147, column 53", "`b` is not a particle index this equation is about"),
        ("w6", "line 149, column 35", "words in a display are read only as"),
        (
            "w7",
            "line 153, column 37",
            "beside r_b: in an equation about every particle b (bound by no sum) the field point is a particle's position",
        ),
        ("w9", "line 157, column 20", "the sides' free indices differ"),
    ] {
        let r = refusal(id);
        assert!(r.contains(at) && r.contains(what), "{id}: {r}");
    }
}

/// A sized bracket must size one: `\big` before anything else is refused at its column.
#[test]
fn a_size_command_with_no_bracket_is_refused() {
    let e = derivcheck::read::lex::lex("\\big s", 0).unwrap_err();
    assert!(e.message.contains("sizes a bracket"), "{}", e.message);
    assert_eq!((e.span.start, e.span.end), (0, 4));
    // And each of the sixteen sizes is only a size: the tokens are the bracket's.
    for size in ["big", "Big", "bigg", "Bigg", "bigl", "Bigr", "biggm", "Biggl"] {
        let toks = derivcheck::read::lex::lex(&format!("\\{size}( s \\{size})"), 0).unwrap();
        let plain = derivcheck::read::lex::lex("( s )", 0).unwrap();
        assert_eq!(toks.iter().map(|t| &t.tok).collect::<Vec<_>>(), plain.iter().map(|t| &t.tok).collect::<Vec<_>>());
    }
    // The brackets written as commands are sized too: \{ \} and the norm's \| (mutant of
    // the lexer's `||` chain, pass 15).
    for (sized, plain) in [("\\bigl\\{ s \\bigr\\}", "\\{ s \\}"), ("\\bigl\\| s \\bigr\\|", "\\| s \\|")] {
        let toks = derivcheck::read::lex::lex(sized, 0).unwrap();
        let plain = derivcheck::read::lex::lex(plain, 0).unwrap();
        assert_eq!(toks.iter().map(|t| &t.tok).collect::<Vec<_>>(), plain.iter().map(|t| &t.tok).collect::<Vec<_>>());
    }
}

/// A user's report: a document with no premise line says what decides it; a long label keeps
/// the summary's columns; a failure's `printed:` block is the mathematics alone (no `\label`,
/// no blank line before it).
#[test]
fn a_users_report_says_what_decides_it_and_keeps_its_columns() {
    let dir = std::env::temp_dir().join(format!("derivcheck-users-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tex = dir.join("paper.tex");
    std::fs::write(
        &tex,
        "\\documentclass{article}\n\\begin{document}\n\\begin{equation}\n\\nabla_x T = \\partial_y T \\label{eq:a-rather-long-label-of-a-gradient}\n\\end{equation}\n\\begin{equation}\n\\nabla_y T = \\partial_y T \\label{b}\n\\end{equation}\n\\end{document}\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(["verify", tex.to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("premise:     no premise line: every equation is decided on every scene"), "{text}");
    let rows: Vec<&str> = text.lines().skip_while(|l| !l.starts_with("equation")).take(3).collect();
    let col = |l: &str| l.find("verdict").or_else(|| l.find("fails")).or_else(|| l.find("holds")).unwrap();
    assert!(rows.len() == 3 && rows.iter().all(|r| col(r) == col(rows[0])), "{rows:?}");
    let printed = text.lines().find(|l| l.starts_with("  printed:")).unwrap();
    assert_eq!(printed, "  printed:   \\nabla_x T = \\partial_y T", "{text}");
    // With a premise line for every equation, no such header.
    let md = dir.join("p.md");
    std::fs::write(&md, "<!-- derivcheck: premise = bulk -->\n\n$$\\nabla_x T = \\partial_x T \\tag{a}$$\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(["verify", md.to_str().unwrap()]).output().unwrap();
    assert!(!String::from_utf8(out.stdout).unwrap().contains("premise:     no premise"));
}

/// A location in an `\input` file is that file's own line and column everywhere: the definition
/// a use reads through names the file it is defined in, and an error in it names its line.
#[test]
fn a_location_in_an_input_file_is_that_files_own() {
    let dir = std::env::temp_dir().join(format!("derivcheck-input-locations-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    std::fs::write(
        dir.join("main.tex"),
        "\\documentclass{article}\n\\begin{document}\n% first lines\n% of the main file\n\\input{parts/defs}\n\\begin{equation}\n\\phi = \\gamma \\tilde{v}\n\\end{equation}\n\\end{document}\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("parts/defs.tex"),
        "\\begin{equation}\n\\phi \\equiv \\gamma \\tilde{v}\n\\end{equation}\n\\begin{equation}\n\\psi \\equiv \\Xi\n\\end{equation}\n",
    )
    .unwrap();
    let main = dir.join("main.tex");
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(["read", main.to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let defs = dir.join("parts/defs.tex");
    let defs = defs.to_str().unwrap();
    assert!(text.contains(&format!("defined by Eq. 1 ({defs}: line 2, column 1)")), "{text}");
    assert!(text.contains(&format!("{defs}: line 5, column 13")), "{text}");
}

/// A bare 0 is the zero of the other side's shape, and only 0: ∇τ = 0 holds (τ does not vary
/// in space), ∇τ = 1 does not (a number is no vector), nor ∂_μ τ = 1 (no covector).
#[test]
fn only_zero_is_the_zero_of_any_shape() {
    let text = "$$\\nabla \\tau = 0 \\tag{z1}$$\n\n$$\\nabla \\tau = 1 \\tag{z2}$$\n\n$$\\partial_\\mu \\tau = 0 \\tag{z3}$$\n\n$$\\partial_\\mu x = 1 \\tag{z4}$$\n";
    let nt = Notation::base();
    let p = Program::new(document::read(text, "z.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 4, 2), &fresh_samples(3, 4));
    let v = |id: &str| r.equation(id).unwrap().verdict;
    assert_eq!(v("z1"), Verdict::Holds);
    assert_eq!(v("z2"), Verdict::Fails);
    assert_eq!(v("z3"), Verdict::Fails);
    assert_eq!(v("z4"), Verdict::NotCheckable);
}

/// A defined tensor used with the wrong number of indices is refused saying how many it has,
/// in LaTeX one can paste: `A^{\mu\nu}`, `C^{\mu}_{\nu}`.
#[test]
fn a_defined_tensor_with_too_few_indices_says_how_it_is_defined() {
    let text = "$$A^{\\mu\\nu} \\equiv \\partial^\\mu T \\partial^\\nu T \\tag{a}$$\n\n$$A^\\mu = 0 \\tag{b}$$\n\n$$C^{\\mu}_{\\nu} \\equiv \\partial^\\mu T \\partial_\\nu T \\tag{c}$$\n\n$$C^\\mu = 0 \\tag{d}$$\n";
    let nt = Notation::base();
    let p = Program::new(document::read(text, "t.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 4, 2), &fresh_samples(3, 4));
    let reason = |id: &str| r.equation(id).unwrap().reason.clone().unwrap_or_default();
    assert!(
        reason("b").contains("`A^\\mu` has 1 index; it is defined with 2 indices: `A^{\\mu\\nu}`"),
        "{}",
        reason("b")
    );
    assert!(reason("d").contains("it is defined with 2 indices: `C^{\\mu}_{\\nu}`"), "{}", reason("d"));
}

/// A number where an index stands: `\partial_2 T` is no index, `\partial^2 T` a power of an
/// operator; each refused saying which.
#[test]
fn a_number_as_an_index_is_refused_saying_which() {
    let text = "$$\\partial_2 T = 0 \\tag{a}$$\n\n$$\\partial^2 T = 0 \\tag{b}$$\n";
    let nt = Notation::base();
    let p = Program::new(document::read(text, "n.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 4, 2), &fresh_samples(3, 4));
    let reason = |id: &str| r.equation(id).unwrap().reason.clone().unwrap_or_default();
    assert!(reason("a").contains("line 1, column 12: a number is no index here"), "{}", reason("a"));
    assert!(reason("b").contains("a power of an operator"), "{}", reason("b"));
}

/// What the fresh-eyes reading found unclear, said plainly: a superscript index on a symbol
/// nothing declares (not "unbound `\mu`"), a sum that leaves a particle out, and the kernel of
/// a vector (read by its length, and `read` says so, with the same value as with bars).
#[test]
fn an_undeclared_tensor_an_exclusion_and_a_vector_kernel_are_said_plainly() {
    let text = concat!(
        "$$A^\\mu = \\partial^\\mu T \\tag{a}$$\n\n",
        "$$A^2 = T \\tag{a2}$$\n\n",
        "$$B^\\mu \\equiv \\partial^\\mu T$$\n\n",
        "$$B^\\mu = \\partial^\\mu T \\tag{b}$$\n\n",
        "$$\\sum_{b \\neq a} \\nu_b = \\sigma^* \\tag{c}$$\n\n",
        "$$\\sum_{b\\ne a} \\nu_b = \\sigma^* \\tag{c2}$$\n\n",
        "$$\\sigma^* = \\sum_b \\nu_b W(\\mathbf{r}-\\mathbf{r}_b) \\tag{w}$$\n\n",
        "$$\\sum_b \\nu_b W(\\mathbf{r}-\\mathbf{r}_b) = \\sum_b \\nu_b W(|\\mathbf{r}-\\mathbf{r}_b|) \\tag{w2}$$\n\n",
        "$$\\sigma^* = 2 \\sum_b \\nu_b W(\\mathbf{r}-\\mathbf{r}_b) \\tag{w3}$$\n",
    );
    let nt = Notation::base();
    let p = Program::new(document::read(text, "u.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 4, 2), &fresh_samples(3, 4));
    let reason = |id: &str| {
        let e = r.equation(id).unwrap();
        assert_eq!(e.verdict, Verdict::NotCheckable, "{id}");
        e.reason.clone().unwrap_or_default()
    };
    let a = reason("a");
    assert!(a.contains("line 1, column 3: `A` is not declared, and its superscript is an index"), "{a}");
    assert!(a.contains("`A^{\\mu} \\equiv …`") && !a.contains("unbound"), "{a}");
    // A declared symbol that is no tensor (a coordinate, an EOS constant) takes no index.
    // So does a flow field (Π, declared by the base's flow section only) and a scalar the
    // document defines (φ, known from the document's own definitions only): each declaration
    // is asked on its own (mutants of `declares`' `||` chain, pass 15).
    for (sym, id, before) in [
        ("x", "ax", ""),
        ("\\kappa", "ak", ""),
        ("\\Pi", "ap", ""),
        ("\\nu", "an", ""),
        ("\\phi", "af", "$$\\phi \\equiv T^2 \\tag{def}$$\n\n"),
    ] {
        let nt = Notation::base();
        let text = format!("{before}$${sym}^\\mu = 0 \\tag{{{id}}}$$\n");
        let doc = document::read(&text, "x.md", false, &nt).unwrap();
        let q = Program::new(doc, nt);
        let eq = q.equations.iter().find(|e| e.id == id).unwrap();
        let e = eq.chains[0].lhs.as_ref().unwrap_err().message.clone();
        assert!(e.starts_with(&format!("`{sym}` takes no index, and its superscript is an index")), "{e}");
    }
    // A power of an undeclared symbol is still an unbound symbol, not a tensor.
    let a2 = reason("a2");
    assert!(a2.contains("unbound symbol `A^2`: the notation does not declare `A`"), "{a2}");
    assert_eq!(r.equation("b").unwrap().verdict, Verdict::Holds);
    let c = reason("c");
    assert!(c.contains("line 9, column 3: `\\sum_{b \\neq a}`: a sum that leaves a particle out"), "{c}");
    assert!(c.contains("subtract its b = a term"), "{c}");
    assert!(reason("c2").contains("`\\sum_{b\\ne a}`: a sum that leaves a particle out"), "{}", reason("c2"));
    for id in ["w", "w2"] {
        assert_eq!(r.equation(id).unwrap().verdict, Verdict::Holds, "{id}");
    }
    assert_eq!(r.equation("w3").unwrap().verdict, Verdict::Fails);
    let w = p.equations.iter().find(|e| e.id == "w").unwrap();
    assert!(
        w.bindings.iter().any(|b| b.meaning.contains("W(d) is W(|d|) (the kernel is isotropic)")),
        "{:?}",
        w.bindings
    );
    let w2 = p.equations.iter().find(|e| e.id == "w2").unwrap();
    assert!(w2.bindings.iter().any(|b| b.meaning == "the SPH kernel W"), "{:?}", w2.bindings);
}

/// tests/documents/paper: index notation in LaTeX, through macros with arguments, a macro whose
/// body carries indices, and an `\input`, read through the base: the verdicts index.md's
/// counterparts have, the planted errors failing at their line.
#[test]
fn a_latex_paper_in_index_notation_gets_its_verdicts_through_its_macros() {
    let nt = Notation::base();
    let doc = document::load(Path::new("tests/documents/paper/main.tex"), &nt).unwrap();
    let p = Program::new(doc, nt);
    let r = verify_program(&p, &Samples::random(5, 8, 3), &fresh_samples(5, 8));
    let v = |label: &str| r.equations.iter().find(|e| e.label.as_deref() == Some(label)).unwrap().verdict;
    for label in ["eq:g1", "eq:g2", "eq:g9", "eq:n2", "eq:box", "eq:f4"] {
        assert_eq!(v(label), Verdict::Holds, "{label}");
    }
    for label in ["eq:g3", "eq:box2"] {
        assert_eq!(v(label), Verdict::Fails, "{label}");
    }
}

/// `\det` of the metric with its lower indices is the determinant; with upper ones it would be
/// its inverse (1/g) and is refused. ∇_i under a sum over the spatial i is a coordinate sum of
/// its components.
#[test]
fn the_determinant_takes_lower_indices_and_nabla_no_summed_index() {
    let text = concat!(
        "$$\\det g_{\\mu\\nu} = -\\tau^2 \\tag{d1}$$\n\n",
        "$$\\det(g_{\\mu\\nu}) = -\\tau^2 \\tag{d2}$$\n\n",
        "$$\\det g^{\\mu\\nu} = -\\tau^2 \\tag{d3}$$\n\n",
        "$$\\det g_{\\mu} = -\\tau^2 \\tag{d4}$$\n\n",
        "$$\\sum_i \\nabla_i T = \\partial_x T + \\partial_y T \\tag{s1}$$\n\n",
        "$$\\sum_i \\nabla_i T = \\partial_x T \\tag{s3}$$\n\n",
        "$$\\nabla_i T = \\partial_i T \\tag{s2}$$\n",
    );
    let nt = Notation::base();
    let p = Program::new(document::read(text, "d.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 4, 2), &fresh_samples(3, 4));
    let e = |id: &str| r.equation(id).unwrap();
    for id in ["d1", "d2", "s1", "s2"] {
        assert_eq!(e(id).verdict, Verdict::Holds, "{id}: {:?}", e(id).reason);
    }
    for id in ["d3", "d4"] {
        let why = e(id).reason.clone().unwrap_or_default();
        assert!(why.contains("`\\det` of the metric: \\det g or \\det g_{\\mu\\nu}"), "{id}: {why}");
    }
    assert_eq!(e("s3").verdict, Verdict::Fails);
}

/// What a second fresh-eyes reading found (stop 35): a correction is proposed only if its
/// printed text reads (the edit of one of the two operators `\Box` stands for has no printed
/// form); `read` prints `\Box` as `\Box` and `\Gamma^\mu_{\mu x}` with its space, each of which
/// reads back to the same tree; `read` names sides whose free indices differ (verify refuses
/// them when it evaluates) and calls a display that only defines a definition; an empty side
/// is placed at its relation; the terms' free indices are named in order.
#[test]
fn what_is_printed_reads_back_and_read_names_what_verify_refuses() {
    let text = concat!(
        "$$\\partial_\\mu \\partial^\\mu T = \\Box T \\tag{m19}$$\n\n",
        "$$\\sum_\\mu \\Gamma^\\mu_{\\mu x} = 0 \\tag{gx}$$\n\n",
        "$$\\partial_\\mu T = \\partial^\\mu T \\tag{e2}$$\n\n",
        "$$N_\\mu \\equiv \\partial_\\mu T$$\n\n",
        "$$N_\\mu = \\partial_\\nu T \\tag{e3}$$\n\n",
        "$$T = \\tag{p12}$$\n\n",
        "$$\\partial_\\mu T + \\partial_\\nu T = 0 \\tag{t1}$$\n\n",
        "$$\\sum_{i=1}^{N} \\nu_i W(|\\mathbf{r}-\\mathbf{r}_i|) = \\sigma^* \\tag{ps}$$\n\n",
        "$$D_\\lambda g_{\\mu\\nu} = 0 \\tag{z}$$\n\n",
        "$$\\Gamma^x_{xx} = 0 \\tag{gxx}$$\n\n",
        "$$D_\\mu D^\\mu T = \\Box T \\tag{bb}$$\n\n",
        "$$M \\equiv T^2 = T T \\tag{ds}$$\n",
    );
    let nt = Notation::base();
    let p = Program::new(document::read(text, "f.md", false, &nt).unwrap(), nt.clone());
    let r = verify_program(&p, &Samples::random(3, 8, 2), &fresh_samples(3, 8));
    let m19 = r.equation("m19").unwrap();
    assert_eq!(m19.verdict, Verdict::Fails);
    assert!(m19.corrections.iter().all(|c| !c.latex.contains("\\Box")), "{:?}", m19.corrections);
    // Each printed tree reads back to itself.
    for id in ["m19", "gx"] {
        let c = p.equations.iter().find(|e| e.id == id).unwrap();
        let printed = c.chains[0].steps[0].2.as_ref().unwrap().expr.canonical();
        let toks = derivcheck::read::lex::lex(&printed, 0).unwrap();
        let again = derivcheck::read::parse::parse_side(&toks, &printed, &nt, None, &[]).unwrap().0.canonical();
        assert_eq!(again, printed, "{id}");
    }
    // A particle sum prints with its limits (bare, \\sum_i is over the coordinate i), and its
    // upper limit N is the base's own reading, not a lenient one.
    let ps = p.equations.iter().find(|e| e.id == "ps").unwrap();
    let printed = ps.chains[0].lhs.as_ref().unwrap().expr.canonical();
    assert!(printed.starts_with("\\sum_{i=1}^{N}"), "{printed}");
    let toks = derivcheck::read::lex::lex(&printed, 0).unwrap();
    let again = derivcheck::read::parse::parse_side(&toks, &printed, &nt, None, &[]).unwrap().0.canonical();
    assert_eq!(again, printed);
    assert!(ps.lenient.is_empty(), "{:?}", ps.lenient);
    assert_eq!(r.equation("ps").unwrap().verdict, Verdict::Holds);
    let gx = p.equations.iter().find(|e| e.id == "gx").unwrap().chains[0].lhs.as_ref().unwrap().expr.canonical();
    assert!(gx.contains("_{\\mu x}"), "{gx}");
    // Letters after letters are written close, as printed (mutant `write_indices` `&&` → `||`).
    let gxx = p.equations.iter().find(|e| e.id == "gxx").unwrap().chains[0].lhs.as_ref().unwrap().expr.canonical();
    assert_eq!(gxx.trim_end(), "\\Gamma^{x}_{xx}");
    assert_eq!(r.equation("gxx").unwrap().verdict, Verdict::Holds);
    // D_μ D^μ T is printed as written, \Box T as \Box (the guard of the \Box arm, pass 15).
    let bb = &p.equations.iter().find(|e| e.id == "bb").unwrap().chains[0];
    let (lhs, rhs) = (bb.lhs.as_ref().unwrap().expr.canonical(), bb.steps[0].2.as_ref().unwrap().expr.canonical());
    assert!(lhs.starts_with("D_{\\mu}") && lhs.contains("D^{\\mu}") && !lhs.contains("\\Box"), "{lhs}");
    assert!(rhs.starts_with("\\Box"), "{rhs}");
    assert_eq!(r.equation("bb").unwrap().verdict, Verdict::Holds);
    // Γ^μ_{μx} = ∂_x ln √−g = 0 in Milne coordinates.
    assert_eq!(r.equation("gx").unwrap().verdict, Verdict::Holds);
    let why = |id: &str| r.equation(id).unwrap().reason.clone().unwrap_or_default();
    assert!(why("p12").contains("line 11, column 5: an empty side of `=`"), "{}", why("p12"));
    assert!(why("t1").contains("{\\mu↓} in the first, {\\nu↓} in the second"), "{}", why("t1"));
    assert!(why("e2").contains("{\\mu↓} on the left, {\\mu↑} on the right"), "{}", why("e2"));

    let dir = std::env::temp_dir().join(format!("derivcheck-read-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let md = dir.join("f.md");
    std::fs::write(&md, text).unwrap();
    let out =
        Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(["read", "--json", md.to_str().unwrap()]).output().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let eq = |id: &str| j["equations"].as_array().unwrap().iter().find(|e| e["id"] == id).unwrap().clone();
    assert_eq!(
        eq("e2")["claims"][0]["steps"][0]["ill_formed"],
        "ill-formed index notation: the sides' free indices differ: {\\mu↓} on the left, {\\mu↑} on the right"
    );
    assert!(eq("e3")["claims"][0]["steps"][0]["ill_formed"].as_str().unwrap().contains("{\\nu↓} on the right"));
    assert!(eq("m19")["claims"][0]["steps"][0]["ill_formed"].is_null());
    // A bare 0 is the zero tensor of the other side's indices, in read as in verify.
    assert!(eq("z")["claims"][0]["steps"][0]["ill_formed"].is_null());
    assert_eq!(r.equation("z").unwrap().verdict, Verdict::Holds);
    assert_eq!(eq("display-4")["kind"], "definition");
    assert_eq!(eq("e2")["kind"], "chain");
    // A definition with steps after it is a chain (mutant cli/read.rs `&&` → `||`, pass 15).
    assert_eq!(eq("ds")["kind"], "chain");
    assert_eq!(r.equation("ds").unwrap().verdict, Verdict::Holds);
}

/// Mutation pass 11's next misses, each a behaviour no test pinned: the semicolon's span is its
/// one character; a report whose equations are partly under a premise names those that are not;
/// ∇_x with nothing to act on; a defined symbol at a summed particle (Y_b) is Y at particle b.
#[test]
fn pass_eleven_misses_each_pinned() {
    let e = derivcheck::read::lex::lex("X_{;\\mu}", 0).unwrap_err();
    assert_eq!((e.span.start, e.span.end), (3, 4));
    // A word's token spans the command and its braced word (the splice of a correction keeps
    // the text around it by these spans).
    let t = derivcheck::read::lex::lex("\\text{and} x", 0).unwrap();
    assert_eq!((t[0].span.start, t[0].span.end), (0, 10));

    let text = concat!(
        "$$\\nabla_x = T \\tag{a}$$\n\n",
        "$$\\nabla_x \\cdot T = T \\tag{b}$$\n\n",
        "<!-- derivcheck: premise = ideal -->\n\n",
        "$$Y \\equiv \\sigma^* \\tilde{v}$$\n\n",
        "$$\\sum_b Y_b = \\sum_b \\sigma^*_b \\tilde{v}_b \\tag{c}$$\n\n",
        "$$\\sum_b Y_b = \\sum_b \\sigma^* \\tilde{v} \\tag{d}$$\n",
    );
    let nt = Notation::base();
    let p = Program::new(document::read(text, "m.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 8, 3), &fresh_samples(3, 8));
    for id in ["a", "b"] {
        let why = r.equation(id).unwrap().reason.clone().unwrap_or_default();
        assert!(why.contains("`\\nabla` with nothing to act on"), "{id}: {why}");
    }
    assert_eq!(r.equation("c").unwrap().verdict, Verdict::Holds);
    assert_eq!(r.equation("d").unwrap().verdict, Verdict::Fails);
    let line = derivcheck::report::text::no_premise(&r).unwrap();
    assert!(line.contains("no premise for a, b: each is decided on every scene"), "{line}");
}

/// Pass 11's misses after the first twelve: a label with a nested brace is taken out whole;
/// Markdown's displays are `$$` only; `\mathrm{d}` is a derivative's d, not a word; a size
/// error's span is where the size command is, at any offset.
#[test]
fn pass_eleven_later_misses_each_pinned() {
    assert_eq!(derivcheck::report::view::as_shown("x = y \\label{eq:{a}b} "), "x = y");
    let nt = Notation::base();
    let doc = document::read("Prose \\[T = 2 T\\] and\n\n$$T = T \\tag{a}$$\n", "m.md", false, &nt).unwrap();
    assert_eq!(doc.equations.iter().map(|e| e.id.as_str()).collect::<Vec<_>>(), ["a"]);
    let toks = derivcheck::read::lex::lex("\\frac{\\mathrm{d} T}{\\mathrm{d}\\tau}", 0).unwrap();
    assert!(!toks.iter().any(|t| matches!(t.tok, derivcheck::read::lex::Tok::Text(_))), "{toks:?}");
    let e = derivcheck::read::lex::lex("\\big s", 10).unwrap_err();
    assert_eq!((e.span.start, e.span.end), (10, 14));
}

/// An equation about particle a, checked at r = r_a, may print the field point r beside a
/// summed particle's r_b (only an r beside r_a itself is ambiguous, and refused).
#[test]
fn the_field_point_beside_a_summed_particle_is_read() {
    let text = "$$\\sigma^*_a = \\sum_b \\nu_b W(|\\mathbf{r} - \\mathbf{r}_b|) \\tag{a}$$\n\n$$\\sigma^*_a = 2 \\sum_b \\nu_b W(|\\mathbf{r} - \\mathbf{r}_b|) \\tag{b}$$\n";
    let nt = Notation::base();
    let p = Program::new(document::read(text, "f.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 6, 2), &fresh_samples(3, 6));
    assert_eq!(r.equation("a").unwrap().verdict, Verdict::Holds, "{:?}", r.equation("a").unwrap().reason);
    assert_eq!(r.equation("b").unwrap().verdict, Verdict::Fails);
}

/// Of two refusals of one equation the first found is said: a quantifier over a particle the
/// equation is not about, even where the field point also sits beside a free particle's
/// position (mutant `program.rs` `c.error.is_none() &&` → `||`, pass 15).
#[test]
fn an_earlier_refusal_is_not_replaced_by_the_field_point_beside_a_particle() {
    let claim = "\\frac{\\partial}{\\partial \\tau} W(|\\mathbf{r} - \\mathbf{r}_b|) = \\vec{v}_b \\cdot \\nabla W(|\\mathbf{r} - \\mathbf{r}_b|)";
    let text = format!("$${claim} \\tag{{p}}$$\n\n$${claim} \\quad \\text{{for every particle }} a \\tag{{q}}$$\n");
    let nt = Notation::base();
    let p = Program::new(document::read(&text, "f.md", false, &nt).unwrap(), nt);
    let r = verify_program(&p, &Samples::random(3, 4, 2), &fresh_samples(3, 4));
    let why = |id: &str| {
        let e = r.equation(id).unwrap();
        assert_eq!(e.verdict, Verdict::NotCheckable, "{id}");
        e.reason.clone().unwrap_or_default()
    };
    assert!(why("p").contains("beside r_b: in an equation about every particle b"), "{}", why("p"));
    let q = why("q");
    assert!(q.contains("`a` is not a particle index this equation is about (its particle indices: b)"), "{q}");
    assert!(!q.contains("beside r_b"), "{q}");
}

/// Mutation pass 16's misses in the parser, each a reading no test pinned: a braced group that
/// is no tensor's takes a power (`{\gamma}^2`); a group inside a root is not a tensor's spacing
/// (`\sqrt{Γ^τ_{ηη} τ}^2`); `T^{\mu}` names its index; and where a field's letter is also a
/// defined tensor (T, T^{μν}) a script that is no index of it falls back to the field at a
/// particle (T_i in Σ_i), while a defined tensor's own error stands (V_i, i spatial and summed).
#[test]
fn pass_sixteen_misses_each_pinned() {
    let text = concat!(
        "$${\\gamma}^2 = \\gamma^2 \\tag{a}$$\n\n",
        "$$\\sqrt{\\Gamma^\\tau_{\\eta\\eta} \\tau}^2 = \\tau^2 \\tag{b}$$\n\n",
        "$$\\sqrt{\\Gamma^\\tau_{\\eta\\eta} \\tau}^2 = \\tau \\tag{c}$$\n\n",
        "$$2 \\gamma + T^{\\mu} = 0 \\tag{d}$$\n",
    );
    let (_, r) = verify_text(text, "m.md", Notation::base());
    for id in ["a", "b"] {
        assert_eq!(r.equation(id).unwrap().verdict, Verdict::Holds, "{id}: {}", reason_in(&r, id));
    }
    assert_eq!(r.equation("c").unwrap().verdict, Verdict::Fails, "{}", reason_in(&r, "c"));
    let d = reason_in(&r, "d");
    assert!(
        d.contains("column 15") && d.contains("`T` is a scalar field (T) and takes no index: `\\mu` is an index"),
        "{d}"
    );

    // Through the excerpt's overlay, where i is a particle index and a spatial one.
    let text = concat!(
        "$$\\sum_i \\nu_i T_i = \\sum_i \\nu_i T_i \\tag{e}$$\n\n",
        "$$\\sum_i \\nu_i T_i = 2 \\sum_i \\nu_i T_i \\tag{f}$$\n\n",
        "$$V^\\mu \\equiv \\partial^\\mu T$$\n\n",
        "$$\\sum_i V_i = 0 \\tag{g}$$\n",
    );
    let (_, r) = verify_text(text, "m.md", crate::common::notation());
    assert_eq!(r.equation("e").unwrap().verdict, Verdict::Holds, "{}", reason_in(&r, "e"));
    assert_eq!(r.equation("f").unwrap().verdict, Verdict::Fails, "{}", reason_in(&r, "f"));
    let g = reason_in(&r, "g");
    assert!(g.contains("column 12: `i` is both a spatial index and the index of a sum around it"), "{g}");
}

/// Mutation pass 17's misses in a sum's reading, through the excerpt's overlay (where i is a
/// spatial index and a particle one, and a bare sum over it is the particles'): limits 1 to 2
/// make it a sum over (x, y); a bare Σ_i is the lenient reading, recorded at its index; an
/// upper limit N_SPH makes it the particles' and says so; a particle letter's sum says nothing
/// of a spatial index.
#[test]
fn a_sum_over_a_letter_both_spatial_and_a_particles_is_read_by_its_limits() {
    let text = concat!(
        "$$\\sum_{i=1}^{2} \\gamma = 2 \\gamma \\tag{a}$$\n\n",
        "$$\\sum_{i=1}^{2} \\gamma = \\gamma \\tag{a2}$$\n\n",
        "$$\\sum_i \\nu_i = \\sum_i \\nu_i \\tag{b}$$\n\n",
        "$$\\sum_{b=1}^{N_{SPH}} \\nu_b = \\sum_{b=1}^{N_{SPH}} \\nu_b \\tag{c}$$\n\n",
        "$$\\sum_{i=1}^{N_{SPH}} \\nu_i = \\sum_{i=1}^{N_{SPH}} \\nu_i \\tag{d}$$\n",
    );
    let (p, r) = verify_text(text, "m.md", crate::common::notation());
    let why = |id: &str| reason_in(&r, id);
    assert_eq!(r.equation("a").unwrap().verdict, Verdict::Holds, "{}", why("a"));
    assert_eq!(r.equation("a2").unwrap().verdict, Verdict::Fails, "{}", why("a2"));
    let eq = |id: &str| p.equations.iter().find(|c| c.id == id).unwrap();
    let says = |id: &str, what: &str| eq(id).bindings.iter().any(|b| b.meaning.contains(what));
    assert!(says("b", "lenient reading bare-sum-particles: `i` is also a spatial index"), "{:?}", eq("b").bindings);
    let at: Vec<&str> = eq("b")
        .lenient
        .iter()
        .map(|(k, s)| {
            assert_eq!(*k, "indices.bare_sum_particles");
            &text[s.start..s.end]
        })
        .collect();
    assert_eq!(at, ["i", "i"]);
    assert!(!says("c", "is also a spatial index"), "{:?}", eq("c").bindings);
    assert!(
        says("d", "its upper limit makes it the particles'") && eq("d").lenient.is_empty(),
        "{:?}",
        eq("d").bindings
    );
}

/// Pass 17's misses in the operators: `\Box` takes no script and needs something to act on;
/// the operator ∂/∂x^μ with no numerator acts on the next factor, or is refused with nothing
/// after it.
#[test]
fn the_box_and_the_coordinate_derivative_operator_are_read_or_refused() {
    let text = concat!(
        "$$\\Box = T \\tag{a}$$\n\n",
        "$$\\Box_\\mu T = T \\tag{b}$$\n\n",
        "$$\\Box^2 T = T \\tag{c}$$\n\n",
        "$$\\frac{\\partial}{\\partial x^\\mu} T = \\partial_\\mu T \\tag{d}$$\n\n",
        "$$\\frac{\\partial}{\\partial x^\\mu} T = \\partial_\\mu \\gamma \\tag{e}$$\n\n",
        "$$T + \\frac{\\partial}{\\partial x^\\mu} = T \\tag{f}$$\n",
    );
    let (_, r) = verify_text(text, "m.md", Notation::base());
    let why = |id: &str| reason_in(&r, id);
    for (id, at) in [("a", "line 1, column 3"), ("b", "line 3, column 3"), ("c", "line 5, column 3")] {
        assert!(
            why(id).contains(at) && why(id).contains("`\\Box` takes no scripts and acts on the next factor"),
            "{id}: {}",
            why(id)
        );
    }
    assert_eq!(r.equation("d").unwrap().verdict, Verdict::Holds, "{}", why("d"));
    assert_eq!(r.equation("e").unwrap().verdict, Verdict::Fails, "{}", why("e"));
    assert!(why("f").contains("line 11, column 7: a derivative operator with nothing to act on"), "{}", why("f"));
}

/// A notation tensor's definitions are told apart by rank as well as by symbol: Δ^{μν} and
/// the rank-4 projector Δ^{μν}_{αβ} in one equation are each their own (traces 3 and 5). On
/// the fields only the ranks whose indices field index notation declares are defined (Δ^{μν},
/// not the projector over α, β): a rank-4 Δ times a field is refused by its rank, not read
/// through the rank-2 definition (mutants of `defined_tensor_key`, pass 17, did that, and
/// panicked at its missing indices).
#[test]
fn a_notation_tensor_of_two_ranks_is_two_tensors() {
    let text = concat!(
        "<!-- derivcheck: premise = ideal-hydro -->\n\n",
        "$$\\Delta^{\\mu\\nu}_{\\alpha\\beta} \\Delta^{\\alpha\\beta} = 0 \\tag{a}$$\n\n",
        "$$\\Delta^{\\mu\\nu}_{\\mu\\nu} + \\Delta^{\\mu}_{\\mu} = 8 \\tag{b}$$\n\n",
        "$$\\Delta^{\\mu\\nu}_{\\mu\\nu} + \\Delta^{\\mu}_{\\mu} = 9 \\tag{c}$$\n\n",
        "$$\\Delta^{\\mu}_{\\mu} T = 3 T \\tag{d}$$\n\n",
        "$$\\Delta^{\\mu}_{\\mu} T = 4 T \\tag{e}$$\n\n",
        "$$\\Delta^{\\mu\\nu}_{\\mu\\nu} T = 5 T \\tag{f}$$\n",
    );
    let (_, r) = verify_text(text, "m.md", Notation::base());
    let why = |id: &str| reason_in(&r, id);
    for (id, v) in [
        ("a", Verdict::Holds),
        ("b", Verdict::Holds),
        ("c", Verdict::Fails),
        ("d", Verdict::Holds),
        ("e", Verdict::Fails),
    ] {
        assert_eq!(r.equation(id).unwrap().verdict, v, "{id}: {}", why(id));
    }
    let f = why("f");
    assert!(f.contains("`\\Delta` with 4 indices: the notation defines it on the fields with no such rank"), "{f}");
}

/// A definition's right side is checked for the left side's free indices where it is defined,
/// through a defined tensor (Y^μ ≡ 2V^μ) and through a sum over an index (Z^ν ≡ Σ_μ g^{νμ}∂_μT);
/// a sum whose terms disagree is named by that rule at its use (mutants of `free_indices`,
/// pass 17).
#[test]
fn a_definitions_free_indices_are_read_through_tensors_and_index_sums() {
    let text = concat!(
        "$$V^\\mu \\equiv \\partial^\\mu T$$\n\n",
        "$$Y^\\mu \\equiv 2 V^\\mu$$\n\n",
        "$$Y^\\mu = 2 \\partial^\\mu T \\tag{a}$$\n\n",
        "$$Y^\\mu = 3 \\partial^\\mu T \\tag{a2}$$\n\n",
        "$$Z^\\nu \\equiv \\sum_{\\mu} g^{\\nu\\mu} \\partial_\\mu T$$\n\n",
        "$$Z^\\nu = \\partial^\\nu T \\tag{b}$$\n\n",
        "$$Q^\\mu \\equiv T + \\partial^\\mu T$$\n\n",
        "$$Q^\\mu = \\partial^\\mu T \\tag{c}$$\n",
    );
    let (_, r) = verify_text(text, "m.md", Notation::base());
    let why = |id: &str| reason_in(&r, id);
    for (id, v) in [("a", Verdict::Holds), ("a2", Verdict::Fails), ("b", Verdict::Holds)] {
        assert_eq!(r.equation(id).unwrap().verdict, v, "{id}: {}", why(id));
    }
    assert!(
        why("c").contains("the terms' free indices differ: {} in the first, {\\mu↑} in the second (line 15, column 3)"),
        "{}",
        why("c")
    );
}

/// A trailing quantifier is a quantifier's words before a particle letter, in its plural and
/// its variants; other words before a letter are refused where they stand (mutants of
/// `quantifier` and of the clause's quantifier test, pass 17).
#[test]
fn only_a_quantifiers_words_before_a_particle_letter_quantify() {
    let body = "T_a = \\left(\\frac{s_a}{\\kappa}\\right)^{1/3}";
    let text = format!(
        "$${body} \\quad \\text{{near particle }} a \\tag{{a}}$$\n\n$${body} \\quad \\text{{for all particles }} a \\tag{{b}}$$\n\n$${body}, \\quad \\text{{for each }} a \\tag{{c}}$$\n\n$$2 {body} \\quad \\text{{for any particle }} a \\tag{{d}}$$\n"
    );
    let (_, r) = verify_text(&text, "m.md", Notation::base());
    let why = |id: &str| reason_in(&r, id);
    assert!(
        why("a").contains("line 1, column 53: `\\text{near particle }`: words in a display are read only as"),
        "{}",
        why("a")
    );
    for (id, v) in [("b", Verdict::Holds), ("c", Verdict::Holds), ("d", Verdict::Fails)] {
        assert_eq!(r.equation(id).unwrap().verdict, v, "{id}: {}", why(id));
    }
}

/// Markdown's displays are `$$` only, `\begin{equation}` in its prose included; in LaTeX an
/// `equation` environment is a display, read by the LaTeX reader (pass 17: the Markdown
/// reader's own LaTeX branches, which no caller reached, are removed).
#[test]
fn an_equation_environment_is_a_display_in_latex_only() {
    let nt = Notation::base();
    let md = "Prose \\begin{equation} T = 2 T \\end{equation} and\n\n$$T = T \\tag{a}$$\n";
    let doc = document::read(md, "m.md", false, &nt).unwrap();
    assert_eq!(doc.equations.iter().map(|e| e.id.as_str()).collect::<Vec<_>>(), ["a"]);
    let tex = "Prose\n\\begin{equation} T = 2 T \\end{equation}\nand\n\\begin{align*} T = T \\end{align*}\n";
    let doc = document::read(tex, "m.tex", true, &nt).unwrap();
    let printed: Vec<&str> = doc.equations.iter().map(|e| e.latex.trim()).collect();
    assert_eq!(printed, ["T = 2 T", "T = T"]);
}

/// An `align` row that holds no mathematics (`\\ \\`) takes LaTeX's number and is no equation;
/// the rows around it keep theirs (mutants of the rows' token spans, pass 17).
#[test]
fn an_empty_align_row_is_numbered_and_no_equation() {
    let tex = "\\begin{align}\nT &= T \\\\\n\\\\\n\\gamma &= 2 \\gamma \\\\\ns &= s\n\\end{align}\n";
    let (p, r) = verify_text(tex, "m.tex", Notation::base());
    let got: Vec<(&str, Verdict)> = r.equations.iter().map(|e| (e.id.as_str(), e.verdict)).collect();
    assert_eq!(got, [("1", Verdict::Holds), ("3", Verdict::Fails), ("4", Verdict::Holds)]);
    let canon: Vec<String> = p
        .equations
        .iter()
        .map(|c| c.chains.iter().map(|ch| ch.lhs.as_ref().unwrap().expr.canonical()).collect())
        .collect();
    assert_eq!(canon, ["T", "\\gamma", "s"]);
}
