//! A paper's LaTeX source as its author wrote it: macros expanded before the displays are
//! read (each form, arguments and defaults, nesting, spans through the expansion, each
//! refusal named), LaTeX's equation numbering (checked against a list written by hand from
//! amsmath's rules), several files, and `derivcheck fix`.

use derivcheck::check::findings::{Report, Verdict};
use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::verify::{DEFAULT_SCENES, DEFAULT_SEED, POINTS_PER_SCENE, fresh_samples, verify_program};
use derivcheck::read::document::{self, Document};
use derivcheck::read::{Notation, Span};
use std::path::{Path, PathBuf};
use std::process::Command;

fn nt() -> Notation {
    crate::common::notation()
}

fn tex(text: &str) -> Document {
    document::read(text, "t.tex", true, &nt()).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn report_of(doc: Document) -> Report {
    verify_program(&Program::new(doc, nt()), &Samples::random(4, 8, 4), &fresh_samples(4, 8))
}

fn manifest(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("derivcheck-latex-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str], dir: &Path) -> (Option<i32>, String, String) {
    // Run outside a checkout, on documents in the excerpt's notation: the repository's
    // manifest, and its notation named (a file the manifest does not list is read through the
    // base otherwise).
    let m = manifest("derivations/derivcheck.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .arg("--manifest")
        .arg(&m)
        .args(&args[..1])
        .arg("--notation")
        .arg(manifest("derivations/notation.toml"))
        .args(&args[1..])
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The one display of `preamble` + `\begin{equation} body \end{equation}`, as expanded.
fn expanded(preamble: &str, body: &str) -> String {
    let d = tex(&format!("{preamble}\n\\begin{{equation}}{body}\\end{{equation}}\n"));
    assert_eq!(d.equations.len(), 1, "{preamble} / {body}");
    d.equations[0].latex.trim().to_string()
}

#[test]
fn each_form_of_definition_expands_in_the_displays() {
    let pd = r"\newcommand*{\pd}[2]{\frac{\partial #1}{\partial #2}}";
    for (preamble, body, want) in [
        (r"\newcommand{\vt}{\tilde{v}}", r"\vt", r"\tilde{v}"),
        (r"\newcommand\vt{\tilde{v}}", r"\vt^2", r"\tilde{v}^2"),
        (pd, r"\pd{s}{\tau}", r"\frac{\partial s}{\partial \tau}"),
        // Undelimited arguments: one letter or one command each, as TeX takes them.
        (pd, r"\pd s\tau", r"\frac{\partial s}{\partial \tau}"),
        (r"\newcommand{\dt}[2][\tau]{\frac{\partial #2}{\partial #1}}", r"\dt{s}", r"\frac{\partial s}{\partial \tau}"),
        (r"\newcommand{\dt}[2][\tau]{\frac{\partial #2}{\partial #1}}", r"\dt[x]{s}", r"\frac{\partial s}{\partial x}"),
        (r"\renewcommand{\vec}[1]{\mathbf{#1}}", r"\vec{v}", r"\mathbf{v}"),
        (r"\def\abs#1{\left|#1\right|}", r"\abs{s}", r"\left|s\right|"),
        (r"\def\two#1#2{#2 + #1}", r"\two{s}{\tau}", r"\tau + s"),
        (r"\gdef\vt{\tilde{v}}", r"\vt", r"\tilde{v}"),
        (r"\let\g=\gamma", r"\g", r"\gamma"),
        (r"\let\g\gamma", r"\g", r"\gamma"),
        (r"\let\g= \gamma", r"\g", r"\gamma"),
        // \let copies the meaning it has then; redefining the original later leaves the copy.
        (r"\newcommand\vt{\tilde{v}}\let\w\vt\renewcommand\vt{v}", r"\w \vt", r"\tilde{v} v"),
        // \providecommand defines only what is undefined (LaTeX's own commands included).
        (r"\newcommand\vt{\tilde{v}}\providecommand\vt{x}", r"\vt", r"\tilde{v}"),
        (r"\providecommand\gamma{x}", r"\gamma", r"\gamma"),
        (r"\providecommand{\q}{s}", r"\q", r"s"),
        // Nested: a body calling a macro with an argument that is a macro.
        (
            r"\newcommand\vt{\tilde{v}}\newcommand\grad[1]{\nabla #1}\newcommand\gv{\grad{\vt}}",
            r"\gv",
            r"\nabla \tilde{v}",
        ),
        // A body ending in a call takes that call's arguments from after it, as TeX does.
        (&format!(r"{pd}\newcommand\pT{{\pd{{T}}}}"), r"\pT{\tau}", r"\frac{\partial T}{\partial \tau}"),
        // A command in a body stays one command whatever letter the argument puts after it.
        (r"\newcommand\p[1]{\partial#1}", r"\frac{\p{s}}{\partial \tau}", r"\frac{\partial s}{\partial \tau}"),
        (r"\makeatletter\newcommand\v@t{\tilde{v}}\newcommand\vt{\v@t}\makeatother", r"\vt", r"\tilde{v}"),
        // A comment inside a display is no mathematics.
        ("", "s % the entropy\n = s", "s = s"),
    ] {
        assert_eq!(expanded(preamble, body), want, "{preamble} / {body}");
    }
}

#[test]
fn a_derivation_written_with_macros_gets_the_verdicts_of_its_expansion() {
    let text = r"\newcommand{\vt}{\tilde{v}}
\newcommand{\pd}[2]{\frac{\partial #1}{\partial #2}}
\section{Bulk steps}
% derivcheck: premise = bulk
\begin{align}
\pd{\gamma}{\tau} &= \gamma^3 \vt \pd{\vt}{\tau} \nonumber \\
&= \gamma^2 \vt \pd{\vt}{\tau} \label{eq:b2}
\end{align}
";
    let r = report_of(tex(text));
    let e = r.equation("1").unwrap();
    assert_eq!((e.verdict, e.enters, e.label.as_deref()), (Verdict::Fails, Some(2), Some("eq:b2")));
    assert!(e.lines[0].holds && e.lines[0].latex.contains(r"\frac{\partial \tilde{v}}{\partial \tau}"));
    assert_eq!(e.line_numbers.get(&2).map(String::as_str), Some("1"));
    // The report names where the error enters by LaTeX's number, and where the correction
    // lands in the source.
    let shown = derivcheck::report::text::render(&r);
    assert!(shown.contains("line 2 (eq. 1)") && shown.contains("1 (eq:b2)"), "{shown}");
    assert!(shown.contains(r"the correction of line 2 as written: \gamma^3 \vt \pd{\vt}{\tau}"), "{shown}");
}

#[test]
fn an_error_in_a_macro_argument_points_at_the_argument_in_the_source() {
    let text = "\\newcommand{\\w}[1]{\\frac{1}{#1}}\n% derivcheck: premise = bulk\n\\begin{equation}\ns = \\w{\\Xi}\n\\end{equation}\n";
    let d = tex(text);
    let e = d.equations[0].clone();
    let p = Program::new(d, nt());
    let c = &p.equations[0];
    let err = c.chains[0].steps[0].2.as_ref().expect_err("unbound");
    let at = p.located(err);
    assert!(at.starts_with("line 4, column 8: unbound symbol `\\Xi`"), "{at}");
    assert!(!at.contains("inside the body"), "{at}");
    // The expanded text is what the spans index; the source is what they are reported in.
    assert_eq!(&p.doc.text[err.span.start..err.span.end], "\\Xi");
    assert!(e.latex.contains("\\frac{1}{\\Xi}"), "{}", e.latex);
}

#[test]
fn an_error_in_a_macro_body_names_the_call_and_the_macro() {
    let text = "\\newcommand{\\bad}{\\frac{1}{\\Xi}}\n% derivcheck: premise = bulk\n\\begin{equation}\ns = \\bad\n\\end{equation}\n";
    let r = report_of(tex(text));
    let e = &r.equations[0];
    assert_eq!(e.verdict, Verdict::NotCheckable);
    let why = e.reason.as_deref().unwrap();
    assert!(why.contains("line 4, column 5: unbound symbol `\\Xi`"), "{why}");
    assert!(why.contains("inside the body of macro `\\bad`, defined at line 1"), "{why}");
}

#[test]
fn read_shows_a_line_as_written_and_as_expanded() {
    let dir = scratch("read");
    std::fs::write(
        dir.join("m.tex"),
        "\\newcommand{\\vt}{\\tilde{v}}\n% derivcheck: premise = bulk\n\\begin{equation}\n\\gamma = \\frac{1}{\\sqrt{1 - \\vt^2}}\n\\end{equation}\n",
    )
    .unwrap();
    let (code, out, err) = run(&["read", "m.tex"], &dir);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("line 1: = \\frac{1}{\\sqrt{1 - \\tilde{v}^2}}"), "{out}");
    assert!(out.contains("    as written: \\frac{1}{\\sqrt{1 - \\vt^2}}"), "{out}");
    // The symbol's position is the author's: line 4, where `\vt` is written.
    assert!(out.contains("`\\tilde{v}^2` (line 4, column 29): field vtilde"), "{out}");
    let (_, json, _) = run(&["read", "m.tex", "--json"], &dir);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["equations"][0]["claims"][0]["steps"][0]["written"], "\\frac{1}{\\sqrt{1 - \\vt^2}}");
    // A line without macros shows no second form.
    assert!(v["equations"][0]["claims"][0]["lhs"]["written"].is_null(), "{json}");
}

/// What the expander cannot follow is an error naming the macro, and the display is not
/// checkable with that reason; the display's other text is not guessed at.
#[test]
fn each_refusal_is_named() {
    let pd = r"\newcommand{\pd}[2]{\frac{\partial #1}{\partial #2}}";
    for (preamble, body, needle) in [
        (r"\def\a{\a}", r"s = \a", r"macro `\a` nests 64 expansions deep"),
        (r"\def\a{s \a}", r"s = \a", r"macro `\a` nests 64 expansions deep"),
        (r"\def\a#1.{#1}", r"s = \a s.", r"macro `\a` cannot be expanded: \def\a#1. has delimited parameters"),
        (r"\def\a#2{#2}", r"s = \a s", r"\def\a#2 has delimited parameters"),
        ("", "\\catcode`\\@=11 s = s", r"`\catcode` inside a display"),
        ("", r"\makeatletter s = s", r"`\makeatletter` inside a display"),
        ("", r"\def\y{s} s = \y", r"`\def \y` inside a display"),
        (pd, r"s = \pd{s}", r"macro `\pd` takes 2 argument(s), the call gives 1"),
        (pd, r"\pd{s} = s", r"argument 2 of `\pd` would be `=`: write the argument in braces"),
        (pd, r"s = \pd{s}{\tau", r"argument 2 of `\pd`: its { is never closed in the display"),
        (r"\newcommand{\x}[1][a]{#1}", r"s = \x[s", r"the optional argument of `\x` has no closing `]`"),
        (r"\newcommand\x{s}\newcommand\x{t}", r"\x = s", r"\newcommand defines \x, which is already defined:"),
        (r"\newcommand\vec{v}", r"\vec = s", r"\vec, which is already defined by LaTeX"),
        (r"\edef\x{s}", r"\x = s", r"\edef expands its body when it is defined"),
        ("\\catcode`\\@=11\n\\newcommand\\x{s}", r"\x = s", r"defined after the \catcode change at line 1, column 1"),
        (r"\newcommand{\x}[1]{#2}", r"\x{s} = s", "its body uses #2 but it takes 1 argument(s)"),
        (r"\newcommand{\x}[12]{#1}", r"\x{s} = s", "its argument count `[12]` is not 0 to 9"),
        (r"\newcommand{\x}[a][b]{#1}", r"\x = s", "its argument count `[a]` is not 0 to 9"),
        (r"\newcommand{\x}[0][b]{s}", r"\x = s", "a default for an optional argument but no arguments"),
        (r"\newcommand{\x}{\catcode}", r"\x = s", r"its body changes catcodes (\catcode)"),
        (r"\DeclareMathOperator{\Tr}{Tr}", r"\Tr s = s", r"`\Tr` is the math operator `Tr` (\DeclareMathOperator)"),
        (r"\DeclareMathOperator*{\Tr}{Tr}", r"\Tr s = s", r"`\Tr` is the math operator `Tr`"),
    ] {
        let d = tex(&format!("{preamble}\n% derivcheck: premise = bulk\n\\begin{{equation}}{body}\\end{{equation}}\n"));
        let e = &d.equations[0];
        let err = e.error.as_ref().unwrap_or_else(|| panic!("{preamble} / {body}: no error"));
        assert!(err.message.contains(needle), "{preamble} / {body}: {}", err.message);
        // The error points at a command of the display (the call, or the one refused).
        assert!(d.text[err.span.start..err.span.end].starts_with('\\'), "{preamble} / {body}: {:?}", err.span);
    }
    // A macro that doubles at each of 20 levels: stopped, named, without waiting for 2^20 tokens.
    let names: Vec<String> = (0..21).map(|k| format!("\\m{}", (b'a' + k as u8) as char)).collect();
    let bomb: String = (0..20).map(|k| format!("\\def{}{{{} {}}}", names[k], names[k + 1], names[k + 1])).collect();
    let d = tex(&format!("{bomb}\\def{}{{s}}\n\\begin{{equation}}s = \\ma\\end{{equation}}\n", names[20]));
    let err = d.equations[0].error.as_ref().expect("stopped");
    assert!(err.message.contains("expands to more than 200000 tokens: not followed"), "{}", err.message);
    // Through the report: not checkable, with the reason.
    let r = report_of(tex("\\def\\a#1.{#1}\n\\begin{equation}s = \\a s.\\end{equation}\n"));
    assert_eq!(r.equations[0].verdict, Verdict::NotCheckable);
    assert!(r.equations[0].reason.as_deref().unwrap().contains("delimited parameters"), "{:?}", r.equations[0].reason);
}

/// An operator the notation declares is read as written (the notation decides, not the
/// expander).
#[test]
fn a_declared_operator_is_left_to_the_notation() {
    let text = "\\DeclareMathOperator{\\Tr}{Tr}\n\\begin{equation}s = \\Tr\\end{equation}\n";
    assert!(tex(text).equations[0].error.as_ref().is_some_and(|e| e.message.contains("math operator")));
    let mut n = nt();
    n.functions.insert("\\Tr".into(), derivcheck::read::notation::Function::Kernel);
    let d = document::read(text, "t.tex", true, &n).unwrap();
    assert!(d.equations[0].error.is_none(), "{:?}", d.equations[0].error);
    assert_eq!(d.equations[0].latex, "s = \\Tr");
}

/// A definition that cannot even be delimited stops the document: a named error with its
/// line, never a guess at how much text it covers.
#[test]
fn an_undelimited_definition_is_a_document_error() {
    for (text, needle) in [
        ("\\newcommand{\\x}\n", "line 1, column 1: \\newcommand{\\x} without its {body}"),
        ("\\newcommand{x}{y}\n", "\\newcommand without the name of the command it defines"),
        ("\n\\def\\x#1\n", "line 2, column 1: \\def\\x without its {body}"),
        ("\\def\\x{s\n", "\\def\\x: its body's { is never closed"),
        ("\\def{s}\n", "\\def without a name"),
        ("\\let\\x\n", "\\let\\x without its meaning"),
        ("\\let{x}\n", "\\let without a name"),
        ("\\DeclareMathOperator{\\Tr}\n", "\\DeclareMathOperator{\\Tr} without its {text}"),
        ("\\DeclareMathOperator{Tr}{Tr}\n", "\\DeclareMathOperator without the operator's name"),
        ("\\begin{equation} s = s\n", "`\\begin{equation}` is never closed by `\\end{equation}`"),
        ("\\numberwithin{equation}{chapter}\n", "\\numberwithin{equation}{chapter}: only section and subsection"),
        ("\\setcounter{equation}{\\value{x}}\n", "the value is not a number the reader can follow"),
        ("% derivcheck: premise = nowhere\n", "unknown premise `nowhere`"),
        ("% derivcheck: scenes = 3\n", "the only directive is `derivcheck: premise = NAME`"),
    ] {
        let e = document::read(text, "t.tex", true, &nt()).expect_err(text).to_string();
        assert!(e.starts_with("t.tex: ") && e.contains(needle), "{text}: {e}");
    }
}

/// Display delimiters written as macros (`\be … \ee`), and a display or a definition inside
/// a comment, are read as LaTeX reads them.
#[test]
fn displays_opened_by_macros_and_commented_out_are_read_as_latex_reads_them() {
    let text = "\\newcommand\\be{\\begin{equation}}\n\\newcommand\\ee{\\end{equation}}\n\\newcommand\\beq[1]{\\begin{equation}\\label{#1}}\n% \\begin{equation} \\Xi = \\Xi \\end{equation}\n% \\newcommand\\s{\\Xi}\n\\be s = s \\label{eq:a} \\ee\n\\begin{equation} s = s \\end{equation}\n\\newcommand\\s{s}\n\\beq{eq:b} \\s = s \\end{equation}\n";
    let d = tex(text);
    let ids: Vec<(&str, Option<&str>)> = d.equations.iter().map(|e| (e.id.as_str(), e.label.as_deref())).collect();
    assert_eq!(ids, [("1", Some("eq:a")), ("2", None), ("3", Some("eq:b"))]);
    assert!(d.equations.iter().all(|e| e.error.is_none()), "{:?}", d.equations);
    // The label the opening macro puts in the display is the display's (no mathematics).
    assert_eq!(d.equations[2].latex.trim(), "\\label{eq:b} s = s");
    assert!(d.equations[2].claims.len() == 1 && d.equations[2].claims[0].steps.len() == 1);
}

fn ids(d: &Document) -> Vec<String> {
    d.equations
        .iter()
        .map(|e| match &e.label {
            Some(l) => format!("{} {l}", e.id),
            None => e.id.clone(),
        })
        .collect()
}

/// The numbers of tests/documents/numbering.tex are those numbering.expected lists (by hand,
/// from amsmath's rules): equation, align rows with \nonumber and \tag, split, gather,
/// multline, starred environments, \numberwithin, a trailing \\, subequations, \section*,
/// \appendix.
#[test]
fn latex_numbers_the_equations_as_the_pdf_shows_them() {
    let d = document::load(&manifest("tests/documents/numbering.tex"), &nt()).unwrap();
    let want: Vec<String> = std::fs::read_to_string(manifest("tests/documents/numbering.expected"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.trim().to_string())
        .collect();
    assert_eq!(ids(&d), want);
    // Every one reads and holds: only the numbers are under test.
    let r = report_of(d);
    for e in &r.equations {
        assert_eq!(e.verdict, Verdict::Holds, "{}: {:?}", e.id, e.reason);
        assert_eq!(e.numbered, !e.id.starts_with("display-"), "{}", e.id);
    }
    // The unnumbered chain T = T belongs to (g), the number below it; the chain 1.8 keeps
    // its row's number on its second line.
    let d = document::load(&manifest("tests/documents/numbering.tex"), &nt()).unwrap();
    assert_eq!(d.equation("g").unwrap().claims.len(), 2);
    assert_eq!(d.equation("1.8").unwrap().line_numbers.iter().collect::<Vec<_>>(), [(&2, &"1.8".to_string())]);
    assert!(d.equation("1.7").unwrap().line_numbers.is_empty(), "multline: one number, no rows");
}

#[test]
fn counters_sections_and_the_appendix() {
    let eq = "\\begin{equation} s = s \\end{equation}\n";
    let numbers = |body: String| ids(&tex(&body));
    // Without \numberwithin the counter runs on through sections and the appendix.
    assert_eq!(numbers(format!("{eq}\\section{{A}}{eq}\\appendix\\section{{B}}{eq}")), ["1", "2", "3"]);
    assert_eq!(
        numbers(format!("{eq}\\setcounter{{equation}}{{9}}{eq}\\addtocounter{{equation}}{{-5}}{eq}")),
        ["1", "10", "6"]
    );
    assert_eq!(numbers(format!("{eq}\\stepcounter{{equation}}{eq}\\refstepcounter{{equation}}{eq}")), ["1", "3", "5"]);
    // By subsection: reset at each \section and \subsection.
    assert_eq!(
        numbers(format!(
            "\\numberwithin{{equation}}{{subsection}}\\section{{A}}\\subsection{{a}}{eq}{eq}\\subsection{{b}}{eq}\\section{{B}}{eq}"
        )),
        ["1.1.1", "1.1.2", "1.2.1", "2.0.1"]
    );
    // \setcounter on the section, the appendix's last letter, and a section's [short
    // title] and starred form.
    assert_eq!(
        numbers(format!(
            "\\numberwithin{{equation}}{{section}}\\setcounter{{section}}{{4}}\\section[s]{{A}}{eq}\\appendix\\setcounter{{section}}{{25}}\\section{{Z}}{eq}\\section*{{N}}{eq}"
        )),
        ["5.1", "Z.1", "Z.2"]
    );
    // A counter the reader does not number by, and \numberwithin of another counter, are
    // passed over.
    assert_eq!(numbers(format!("\\setcounter{{page}}{{3}}\\numberwithin{{figure}}{{section}}{eq}")), ["1"]);
    // \tag* shows its text without brackets; both override the counter.
    assert_eq!(numbers(format!("\\begin{{equation}} s = s \\tag*{{T}} \\end{{equation}}{eq}")), ["T", "1"]);
    // Markdown displays keep their rules: \tag, \quad (N), \label, else display-K.
    let md = document::read("$$s = s \\label{x}$$\n\n$$s = s$$\n", "t.md", false, &nt()).unwrap();
    assert_eq!(ids(&md), ["x", "display-2"]);
}

/// A chain whose rows are all numbered is one equation, named by its first number; the
/// other numbers and its label name it too (for the gate and --only), and a wrong line is
/// reported by its row's number.
#[test]
fn a_chain_of_numbered_rows_is_one_equation_named_by_any_of_its_numbers() {
    let text = "% derivcheck: premise = bulk\n\\begin{align}\ns &= \\frac{s^*}{\\tau \\gamma} \\label{eq:first} \\\\\n&= \\frac{s^*}{\\tau \\gamma^2} \\label{eq:second}\n\\end{align}\n";
    let d = tex(text);
    assert_eq!(ids(&d), ["1 eq:first"]);
    let e = &d.equations[0];
    assert_eq!(e.aliases, ["2", "eq:second"]);
    for name in ["1", "2", "eq:first", "eq:second"] {
        assert_eq!(d.named(name).map(|e| e.id.as_str()), Some("1"), "{name}");
    }
    assert!(d.named("3").is_none());
    let r = report_of(d);
    let shown = derivcheck::report::text::summary_table(&r);
    assert!(shown.contains("line 2 (eq. 2)"), "{shown}");
    let json = derivcheck::report::json::render(&r);
    assert_eq!(json["equations"][0]["label"], "eq:first");
    assert_eq!(json["equations"][0]["line_numbers"]["2"], "2");
    // The errata gate takes any of them.
    let dir = scratch("gate");
    std::fs::write(dir.join("c.tex"), text).unwrap();
    for (errata, code) in [("eq:second", 0), ("2", 0), ("1", 0), ("eq:none", 2)] {
        std::fs::write(dir.join("e.toml"), format!("errata = [\"{errata}\"]\n")).unwrap();
        let (got, _, err) = run(&["verify", "c.tex", "--scenes", "4", "--gate", "e.toml"], &dir);
        assert_eq!(got, Some(code), "{errata}: {err}");
    }
    std::fs::write(dir.join("e.toml"), "errata = []\n").unwrap();
    let (got, _, err) = run(&["verify", "c.tex", "--scenes", "4", "--gate", "e.toml"], &dir);
    assert_eq!(got, Some(1), "{err}");
    assert!(err.contains("fails but not listed: 1"), "{err}");
}

#[test]
fn a_number_or_a_label_given_twice_is_an_error() {
    let twice = "\\begin{equation} s = s \\tag{a} \\end{equation}\n\\begin{equation} s = s \\tag{a} \\end{equation}\n";
    let e = document::read(twice, "t.tex", true, &nt()).unwrap_err().to_string();
    assert!(e.contains("line 2, column 17: equation (a) is numbered twice"), "{e}");
    let twice =
        "\\begin{equation} s = s \\label{x} \\end{equation}\n\\begin{equation} s = s \\label{x} \\end{equation}\n";
    let e = document::read(twice, "t.tex", true, &nt()).unwrap_err().to_string();
    assert!(e.contains("\\label{x} is given twice (first at line 1, column 17)"), "{e}");
    // In one row LaTeX refuses a second \tag or \label: the display is not checkable.
    let d = tex("\\begin{equation} s = s \\tag{a} \\tag{b} \\end{equation}\n");
    assert!(d.equations[0].error.as_ref().unwrap().message.contains("a second \\tag in one row"));
    let d = tex("\\begin{align} s &= s \\label{a} \\label{b} \\end{align}\n");
    assert!(d.equations[0].error.as_ref().unwrap().message.contains("a second \\label in one row"));
}

/// tests/documents/multi: main.tex inputs parts/first (which inputs third, beside it) and
/// includes parts/second.tex. Numbers run across the files, and every error names its file.
#[test]
fn numbering_runs_across_the_files_and_each_line_names_its_file() {
    let d = document::load(&manifest("tests/documents/multi/main.tex"), &nt()).unwrap();
    assert_eq!(ids(&d), ["1", "2 eq:first", "3", "4", "5"]);
    let names: Vec<&str> = d.map.files.iter().map(|f| f.name.rsplit('/').next().unwrap()).collect();
    assert_eq!(names, ["main.tex", "first.tex", "third.tex", "second.tex"]);
    let r = report_of(d);
    let why = r.equation("3").unwrap().reason.clone().unwrap();
    assert!(why.contains("multi/parts/third.tex: line 2, column 7: unbound symbol `\\Xi`"), "{why}");
    assert_eq!(r.equation("4").unwrap().verdict, Verdict::Fails);
    // The macro defined in main.tex is in force in the file it inputs.
    let p = Program::new(document::load(&manifest("tests/documents/multi/main.tex"), &nt()).unwrap(), nt());
    assert!(p.doc.equation("3").unwrap().latex.contains("\\tilde{v}"));
    let (f, line, col) = p.doc.map.line_col(p.doc.equation("4").unwrap().span.start);
    assert_eq!((p.doc.map.files[f].name.ends_with("parts/second.tex"), line, col), (true, 1, 17));
}

#[test]
fn a_missing_file_a_second_inclusion_and_a_cycle_are_named() {
    let dir = scratch("inputs");
    let write = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
    write("missing.tex", "% a paper\n\\input{nothere}\n");
    write("twice.tex", "\\input{b}\n\\input{b.tex}\n");
    write("b.tex", "\\begin{equation} s = s \\end{equation}\n");
    write("cycle.tex", "\\input{c1}\n");
    write("c1.tex", "\\input{c2}\n");
    write("c2.tex", "\n\\input{c1}\n");
    write("braces.tex", "\\input b\n");
    write("cycleself.tex", "\\input{cycleself}\n");
    for (file, needles) in [
        (
            "missing.tex",
            vec!["missing.tex: line 2, column 1: \\input{nothere}: no file", "nothere.tex or", "nothere ("],
        ),
        ("twice.tex", vec!["\\input{b.tex}:", "b.tex is included a second time"]),
        (
            "cycle.tex",
            vec!["c2.tex: line 2, column 1: \\input{c1} closes a cycle of inputs:", "c1.tex → ", "c2.tex → ", "c1.tex"],
        ),
        ("cycleself.tex", vec!["closes a cycle of inputs: ", "cycleself.tex → "]),
        ("braces.tex", vec!["\\input without {…}: write \\input{file}"]),
    ] {
        let e = document::load(&dir.join(file), &nt()).expect_err(file).to_string();
        for n in needles {
            assert!(e.contains(n), "{file}: {e}");
        }
        let (code, _, err) = run(&["verify", file, "--scenes", "1"], &dir);
        assert_eq!(code, Some(2), "{file}: {err}");
        assert!(err.contains("derivcheck: error:") && !err.contains("panicked"), "{err}");
    }
}

/// The report of the excerpt, as `fix` computes it (its default samples).
fn default_report(path: &Path) -> (Program, Report) {
    let p = Program::new(document::load(path, &nt()).unwrap(), nt());
    let s = Samples::random(DEFAULT_SEED, DEFAULT_SCENES, POINTS_PER_SCENE);
    let r = verify_program(&p, &s, &fresh_samples(DEFAULT_SEED, DEFAULT_SCENES));
    (p, r)
}

/// Whether every failing line has a correction that holds on fresh scenes (a normal: one).
fn correctable(p: &Program, e: &derivcheck::check::findings::EquationReport) -> bool {
    let usable = |c: &derivcheck::check::findings::Correction| {
        c.holds_on_fresh_samples && !derivcheck::check::source::is_reading(c)
    };
    let normal = p
        .equations
        .iter()
        .any(|c| c.id == e.id && matches!(c.kind, derivcheck::check::program::ClaimKind::Normal { .. }));
    if normal {
        return e.corrections.iter().any(usable);
    }
    e.lines
        .iter()
        .filter(|l| l.checkable && !l.holds)
        .all(|l| !l.side_claim && e.corrections.iter().any(|c| c.line == l.index && usable(c)))
}

/// `fix` on a copy of the excerpt: every equation whose corrections hold on fresh scenes
/// holds in the copy, every other equation is as printed, the diff touches only the lines
/// of corrected equations (and the comment with Eq. 307's other reading), and a second
/// `fix` changes nothing.
#[test]
fn fix_corrects_the_excerpt_and_leaves_the_rest_as_printed() {
    let dir = scratch("excerpt");
    let original = std::fs::read_to_string(manifest("derivations/excerpt.md")).unwrap();
    std::fs::write(dir.join("excerpt.md"), &original).unwrap();
    let (p, before) = default_report(&dir.join("excerpt.md"));
    let (code, out, err) = run(&["fix", "excerpt.md"], &dir);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("excerpt.md")).unwrap(), original, "the input is never overwritten");
    let fixed_text = std::fs::read_to_string(dir.join("excerpt.fixed.md")).unwrap();
    let (q, after) = default_report(&dir.join("excerpt.fixed.md"));
    let mut corrected = Vec::new();
    for e in before.equations.iter().filter(|e| e.verdict == Verdict::Fails) {
        let now = after.equation(&e.id).unwrap();
        if correctable(&p, e) {
            assert_eq!(now.verdict, Verdict::Holds, "{} should hold after fix: {out}", e.id);
            assert!(out.contains(&format!("  {}: corrected (line", e.id)), "{out}");
            corrected.push(e.id.clone());
        } else {
            assert_eq!(q.doc.equation(&e.id).unwrap().latex, p.doc.equation(&e.id).unwrap().latex, "{}", e.id);
            assert!(out.contains(&format!("  {}: left as printed (", e.id)), "{out}");
        }
    }
    assert!(corrected.len() >= 10, "{corrected:?}");
    // Equations that held are byte for byte the same.
    for e in before.equations.iter().filter(|e| e.verdict != Verdict::Fails) {
        assert_eq!(q.doc.equation(&e.id).unwrap().latex, p.doc.equation(&e.id).unwrap().latex, "{}", e.id);
    }
    // The diff: changed lines are lines of corrected displays; the one added line is the
    // comment after Eq. 307 with the contravariant n_x flip, the covariant n_y flip applied.
    let display_lines = |id: &str| {
        let e = p.doc.equation(id).unwrap();
        let first = original[..e.span.start].matches('\n').count();
        let last = original[..e.span.end].matches('\n').count();
        first..=last
    };
    let old: Vec<&str> = original.lines().collect();
    let new: Vec<&str> = fixed_text.lines().collect();
    assert_eq!(new.len(), old.len() + 1);
    let e307 = display_lines("307");
    let comment = *e307.end() + 1;
    assert!(
        new[comment]
            .starts_with("<!-- derivcheck fix, alternative correction of line 2 (flip the sign of n_x (contravariant"),
        "{}",
        new[comment]
    );
    assert!(new[comment].ends_with("-->"));
    assert!(new[*e307.start()].contains("(n_y)_\\alpha &= c_\\alpha \\frac{\\partial T_\\alpha}{\\partial y}"));
    for (k, line) in old.iter().enumerate() {
        let newk = if k >= comment { k + 1 } else { k };
        if *line != new[newk] {
            assert!(corrected.iter().any(|id| display_lines(id).contains(&k)), "line {} changed: {line}", k + 1);
        }
    }
    assert!(out.starts_with("--- excerpt.md\n+++ excerpt.fixed.md\n@@ "), "{out}");
    // A second fix changes nothing.
    let (code, out, err) = run(&["fix", "excerpt.fixed.md"], &dir);
    assert_eq!(code, Some(0), "{err}");
    assert!(!out.contains("+++"), "{out}");
    assert_eq!(std::fs::read_to_string(dir.join("excerpt.fixed.fixed.md")).unwrap(), fixed_text);
}

const MACROS_TEX: &str = r"\newcommand{\wrap}[1]{\left( #1 \right)}
\newcommand{\sgs}{\frac{s^*}{\tau \gamma^2}}
\newcommand{\extra}{\frac{s}{\tau}}
\newcommand{\twice}[1]{#1 + #1}
\newcommand{\g}{\gamma}
\section{Bulk steps}
% derivcheck: premise = bulk
\begin{gather}
s = \wrap{\frac{s^*}{\tau \gamma^2}} \\
s = \sgs \\
s = \frac{s^*}{\tau \gamma} + \extra \\
2 s = \twice{\frac{s^*}{\tau \gamma^2}} \\
s = \frac{s^*}{\tau \g\g} \\
s = \frac{s^*}{\tau \gamma}
\end{gather}
";

/// `fix` through macros: an edit inside an argument is made in the call's argument; one
/// that covers whole calls replaces them; one inside a body, or in an argument the body
/// places twice, leaves the equation and names the macro.
#[test]
fn fix_writes_corrections_through_macros_where_the_source_allows() {
    let dir = scratch("macros");
    std::fs::write(dir.join("f.tex"), MACROS_TEX).unwrap();
    let (code, out, err) = run(&["fix", "f.tex", "--scenes", "8", "--out", "g.tex"], &dir);
    assert_eq!(code, Some(0), "{err}");
    let want = MACROS_TEX
        .replace(r"\wrap{\frac{s^*}{\tau \gamma^2}}", r"\wrap{\frac{s^*}{\tau \gamma}}")
        .replace(r"\frac{s^*}{\tau \gamma} + \extra", r"\frac{s^*}{\tau \gamma}")
        .replace(r"\tau \g\g}", r"\tau \g}");
    assert_eq!(std::fs::read_to_string(dir.join("g.tex")).unwrap(), want);
    for needle in [
        "  1: corrected (line 1); holds now",
        "  2: left as printed (the correction of line 1: it lands inside the body of macro `\\sgs` (called at line 10, column 5)); still fails",
        "  3: corrected (line 1); holds now",
        "  4: left as printed (the correction of line 1: it lies in argument 1 of `\\twice`, which the macro's body places 2 times); still fails",
        "  5: corrected (line 1); holds now",
    ] {
        assert!(out.contains(needle), "{needle}\n{out}");
    }
    assert!(!out.contains("  6:"), "an equation that holds is not mentioned: {out}");
    // --only: the others are left as printed and not mentioned.
    let (code, out, _) = run(&["fix", "f.tex", "--scenes", "8", "--out", "h.tex", "--only", "5,3"], &dir);
    assert_eq!(code, Some(0));
    let want = MACROS_TEX
        .replace(r"\frac{s^*}{\tau \gamma} + \extra", r"\frac{s^*}{\tau \gamma}")
        .replace(r"\tau \g\g}", r"\tau \g}");
    assert_eq!(std::fs::read_to_string(dir.join("h.tex")).unwrap(), want);
    assert!(!out.contains("  1:") && out.contains("  3: corrected"), "{out}");
    // In place: the file itself is corrected, and no copy is written.
    let (code, _, err) = run(&["fix", "f.tex", "--scenes", "8", "--in-place", "--only", "1"], &dir);
    assert_eq!(code, Some(0), "{err}");
    assert!(std::fs::read_to_string(dir.join("f.tex")).unwrap().contains(r"\wrap{\frac{s^*}{\tau \gamma}}"));
    assert!(!dir.join("f.fixed.tex").exists());
}

/// A correction in an included file goes into a copy beside it, and the copy of the file
/// that includes it reads that copy; the originals stay as they are.
#[test]
fn fix_in_an_included_file_writes_copies_that_read_each_other() {
    let dir = scratch("multi");
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    for f in ["main.tex", "parts/first.tex", "parts/second.tex", "parts/third.tex"] {
        std::fs::copy(manifest(&format!("tests/documents/multi/{f}")), dir.join(f)).unwrap();
    }
    let (code, out, err) = run(&["fix", "main.tex", "--scenes", "8"], &dir);
    assert_eq!(code, Some(0), "{err}");
    let main = std::fs::read_to_string(dir.join("main.fixed.tex")).unwrap();
    assert!(main.contains("\\include{parts/second.fixed.tex}") && main.contains("\\input{parts/first}"), "{main}");
    let second = std::fs::read_to_string(dir.join("parts/second.fixed.tex")).unwrap();
    assert!(second.contains("s = \\frac{s^*}{\\tau \\gamma}\n"), "{second}");
    assert!(!dir.join("parts/first.fixed.tex").exists() && !dir.join("parts/third.fixed.tex").exists());
    assert!(out.contains("--- parts/second.tex\n+++ parts/second.fixed.tex\n"), "{out}");
    assert!(out.contains("  4: corrected (line 1); holds now"), "{out}");
    assert_eq!(
        std::fs::read_to_string(dir.join("parts/second.tex")).unwrap(),
        std::fs::read_to_string(manifest("tests/documents/multi/parts/second.tex")).unwrap()
    );
}

/// A document fix cannot correct is written byte for byte as it is.
#[test]
fn a_document_fix_cannot_correct_is_copied_byte_for_byte() {
    let dir = scratch("identical");
    let text = std::fs::read_to_string(manifest("tests/documents/numbering.tex")).unwrap();
    std::fs::write(dir.join("n.tex"), &text).unwrap();
    let (code, out, err) = run(&["fix", "n.tex", "--scenes", "2"], &dir);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(std::fs::read(dir.join("n.fixed.tex")).unwrap(), text.as_bytes());
    assert!(out.contains("(0 equation(s) corrected)") && !out.contains("+++"), "{out}");
}

#[test]
fn fix_refuses_bad_input_with_a_named_error() {
    let dir = scratch("bad");
    std::fs::write(dir.join("f.tex"), MACROS_TEX).unwrap();
    for (args, needle) in [
        (vec!["fix", "f.tex", "--in-place", "--out", "x.tex"], "--in-place and --out exclude each other"),
        (vec!["fix", "f.tex", "--only", "9"], "--only: `9` names no equation of f.tex"),
        (vec!["fix", "f.tex", "--out", "f.tex"], "f.tex: the copy would overwrite the input (--in-place does that)"),
        (vec!["fix", "f.tex", "--out", "./f.tex"], "the copy would overwrite the input"),
        (vec!["fix", "nothere.tex"], "nothere.tex: cannot read document"),
        (vec!["fix", "f.tex", "--scenes", "0"], "--scenes must be at least 1"),
        (vec!["fix", "f.tex", "--out", "no/such/dir/g.tex", "--scenes", "1"], "cannot write"),
    ] {
        let (code, _, err) = run(&args, &dir);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(needle) && !err.contains("panicked"), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read_to_string(dir.join("f.tex")).unwrap(), MACROS_TEX);
}

/// The notation's component names decide which of a normal's alternative corrections fix
/// applies: lower indices, the covariant one.
#[test]
fn a_normal_is_corrected_in_the_reading_its_indices_take() {
    use derivcheck::fix::prefers_contravariant;
    assert!(!prefers_contravariant(&["(n_\\tau)_\\alpha".into()]));
    assert!(prefers_contravariant(&["(n^\\tau)_\\alpha".into()]));
    assert!(!prefers_contravariant(&[]));
    assert!(derivcheck::check::source::is_reading(&derivcheck::check::findings::Correction {
        line: 1,
        edits: vec![
            "read \\nabla inside the sums as the gradient with respect to the particle position \\mathbf{r}_i".into()
        ],
        printed: String::new(),
        latex: String::new(),
        holds_on_fresh_samples: true,
        reread: true,
        reading: None,
        preferred: true,
    }));
}

#[test]
fn the_unified_diff_of_two_texts() {
    use derivcheck::fix::diff::unified;
    assert_eq!(unified("a\nb\n", "a\nb\n", "x", "y", 3), "");
    assert_eq!(unified("a\nb\nc\n", "a\nB\nc\n", "x", "y", 3), "--- x\n+++ y\n@@ -1,3 +1,3 @@\n a\n-b\n+B\n c\n");
    // Context of one line; two changes far apart are two hunks, near ones one.
    let old: String = (1..=12).map(|k| format!("l{k}\n")).collect();
    let new = old.replace("l2\n", "two\n").replace("l11\n", "eleven\n");
    assert_eq!(
        unified(&old, &new, "x", "y", 1),
        "--- x\n+++ y\n@@ -1,3 +1,3 @@\n l1\n-l2\n+two\n l3\n@@ -10,3 +10,3 @@\n l10\n-l11\n+eleven\n l12\n"
    );
    let new = old.replace("l2\n", "two\n").replace("l4\n", "four\n");
    assert_eq!(
        unified(&old, &new, "x", "y", 1),
        "--- x\n+++ y\n@@ -1,5 +1,5 @@\n l1\n-l2\n+two\n l3\n-l4\n+four\n l5\n"
    );
    // Lines added and removed, at the ends too, and a last line without a newline.
    assert_eq!(unified("a\n", "a\nb\n", "x", "y", 3), "--- x\n+++ y\n@@ -1,1 +1,2 @@\n a\n+b\n");
    assert_eq!(unified("a\nb\n", "b\n", "x", "y", 3), "--- x\n+++ y\n@@ -1,2 +1,1 @@\n-a\n b\n");
    assert_eq!(unified("", "a\n", "x", "y", 3), "--- x\n+++ y\n@@ -0,0 +1,1 @@\n+a\n");
    assert_eq!(
        unified("a", "b", "x", "y", 3),
        "--- x\n+++ y\n@@ -1,1 +1,1 @@\n-a\n\\ No newline at end of file\n+b\n\\ No newline at end of file\n"
    );
}

/// Where the source is edited for a correction: a letter written after a command gets a
/// space, and so does a command written before a letter.
#[test]
fn a_source_edit_keeps_commands_apart_from_letters() {
    use derivcheck::read::splice::spaced;
    let at = |k: usize| Span { start: k, end: k };
    assert_eq!(spaced("\\vt x", at(3), "y"), " y");
    assert_eq!(spaced("\\vt x", at(3), "^2"), "^2");
    assert_eq!(spaced("a x", at(1), "\\tau"), "\\tau");
    assert_eq!(spaced("ax", at(1), "\\tau"), "\\tau ");
    assert_eq!(spaced("\\alpha\\,b", Span { start: 6, end: 8 }, ""), " ");
    assert_eq!(spaced("\\alpha\\,+", Span { start: 6, end: 8 }, ""), "");
    assert_eq!(spaced("a\\,b", Span { start: 1, end: 3 }, ""), "");
}

/// Byte-mutated LaTeX sources (braces, backslashes, parameters, comments, delimiters
/// inserted, dropped or replaced) read to a document or a named error, never a panic; and
/// every error, every side's source text and every byte's source position is found.
#[test]
fn mutated_latex_sources_read_without_panicking() {
    let numbering = std::fs::read_to_string(manifest("tests/documents/numbering.tex")).unwrap();
    let steps = std::fs::read_to_string(manifest("tests/documents/steps.tex")).unwrap();
    let delimiters = "\\newcommand\\be{\\begin{equation}}\\newcommand\\ee{\\end{equation}}\\def\\w#1{\\left(#1\\right)}\n\\let\\g=\\gamma\n% derivcheck: premise = bulk\n\\be s = \\w{\\frac{s^*}{\\tau \\g}} \\ee\n\\begin{align} s &= s \\\\ &= s \\tag{x} \\end{align}\n";
    let seeds = [MACROS_TEX, numbering.as_str(), steps.as_str(), delimiters];
    let alphabet = b"\\{}[]#%$&^_=+- \nabcs019*@";
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x as usize
    };
    let (mut read, mut refused) = (0, 0);
    for case in 0..240 {
        let mut bytes = seeds[case % seeds.len()].as_bytes().to_vec();
        for _ in 0..1 + next() % 4 {
            let at = next() % (bytes.len() + 1);
            let c = alphabet[next() % alphabet.len()];
            match next() % 3 {
                0 => bytes.insert(at, c),
                1 if at < bytes.len() => {
                    bytes.remove(at);
                }
                _ if at < bytes.len() => bytes[at] = c,
                _ => {}
            }
        }
        let Ok(text) = String::from_utf8(bytes) else { continue };
        let d = match document::read(&text, "t.tex", true, &nt()) {
            Ok(d) => d,
            Err(e) => {
                assert!(e.to_string().starts_with("t.tex: "), "{e}");
                refused += 1;
                continue;
            }
        };
        read += 1;
        for k in 0..d.text.len() {
            let _ = derivcheck::read::splice::to_source(&d.map, k, (k + 3).min(d.text.len()));
            let _ = d.map.where_is(k);
        }
        let p = Program::new(d, nt());
        for c in &p.equations {
            if let Some(e) = &c.error {
                assert!(p.located(e).contains("line "), "{}", p.located(e));
            }
            for ch in &c.chains {
                let _ = p.doc.written(ch.lhs_span);
                for (_, span, side) in &ch.steps {
                    let _ = p.doc.written(*span);
                    if let Err(e) = side {
                        let _ = p.located(e);
                    }
                }
            }
        }
    }
    assert!(read > 50 && refused > 10, "{read} read, {refused} refused");
}

/// The text a LaTeX document is read into keeps what lies outside its displays as written
/// (the prose, a macro's call site after its expansion), so that positions outside displays
/// and the document's own words stay where the author put them.
#[test]
fn the_text_outside_displays_is_kept_as_written() {
    let src =
        "Some prose, \\emph{emphasis} and $x$ inline.\n\\begin{equation}\ns = s\n\\end{equation}\nMore words after.\n";
    let d = tex(src);
    assert!(d.text.starts_with("Some prose, \\emph{emphasis} and $x$ inline."), "{}", d.text);
    assert!(d.text.contains("More words after."), "{}", d.text);
    let body = d.equations[0].span;
    assert!(d.text[..body.start].contains("inline.") && d.text[body.end..].contains("More words"), "{}", d.text);
}

/// The smallest edit of a line keeps its common prefix and suffix, counted from where the
/// line's text starts after its leading blanks: the edit lands on the changed letters only.
#[test]
fn the_smallest_edit_of_an_indented_line_lands_on_the_changed_letters() {
    use derivcheck::read::splice::smallest;
    let text = "x =   a + b \\\\ y";
    let span = Span { start: 3, end: 12 }; // "   a + b " with three blanks before it
    let (at, with) = smallest(text, span, "a + b", "a + c").unwrap();
    assert_eq!((&text[at.start..at.end], with.as_str()), ("b", "c"));
    let (at, with) = smallest(text, span, "a + b", "2a + b").unwrap();
    assert_eq!((at.start, at.end, with.as_str()), (6, 6, "2"));
    // Not the printed line: no edit.
    assert!(smallest(text, span, "a + d", "a + c").is_none());
}

/// A document copied as written (Markdown, a LaTeX file with no macro and no \input) is
/// verbatim: `read` names no place beside each equation; one read through a macro names it.
#[test]
fn a_document_copied_as_written_is_verbatim() {
    let plain = tex(
        "\\documentclass{article}\n\\begin{document}\n\\begin{equation}\n\\gamma = \\gamma\n\\end{equation}\n\\end{document}\n",
    );
    assert!(plain.map.is_verbatim());
    let md = document::read("$$\\gamma = \\gamma$$\n", "a.md", false, &nt()).unwrap();
    assert!(md.map.is_verbatim());
    let with_macro = tex(
        "\\documentclass{article}\n\\newcommand{\\g}{\\gamma}\n\\begin{document}\n\\begin{equation}\n\\g = \\gamma\n\\end{equation}\n\\end{document}\n",
    );
    assert!(!with_macro.map.is_verbatim());
}

/// An equation environment with nothing in it is numbered as LaTeX numbers it (2 here, not
/// `display-2`), and the numbers after it are unchanged; an unnumbered empty one has none.
#[test]
fn an_empty_numbered_display_keeps_its_number() {
    let doc = tex(concat!(
        "\\begin{equation}\nT = T\n\\end{equation}\n",
        "\\begin{equation}\n\\end{equation}\n",
        "\\begin{equation*}\n\\end{equation*}\n",
        "\\begin{equation}\nT = 2 T\n\\end{equation}\n",
    ));
    let ids: Vec<&str> = doc.equations.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(ids, ["1", "2", "display-3", "3"]);
}
