//! A paper in a folder of its own (issue 32 §1): the binary alone, run there with no file
//! beside the paper, verifies, reads and fixes it with the verdicts it has inside the checkout;
//! the base notation is inside the binary, and `--notation` adds an overlay.

use std::path::{Path, PathBuf};
use std::process::Command;

fn run_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(args).current_dir(dir).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// tests/documents/paper copied into a fresh folder outside the checkout.
fn paper_folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("derivcheck-outside-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("sections")).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/documents/paper");
    for f in ["main.tex", "sections/normal.tex"] {
        std::fs::copy(src.join(f), dir.join(f)).unwrap();
    }
    dir
}

/// The summary's verdict column, equation by equation.
fn verdicts(report: &serde_json::Value) -> Vec<(String, String)> {
    report["equations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| (e["id"].as_str().unwrap().to_string(), e["verdict"].as_str().unwrap().to_string()))
        .collect()
}

#[test]
fn a_paper_in_its_own_folder_is_verified_read_and_fixed_as_inside() {
    let dir = paper_folder("paper");
    assert!(!dir.starts_with(env!("CARGO_MANIFEST_DIR")));
    let (code, out, err) = run_in(&dir, &["verify", "--json", "main.tex"]);
    assert_eq!(code, 0, "{err}");
    let outside: serde_json::Value = serde_json::from_str(&out).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (code, out, err) = run_in(root, &["verify", "--json", "tests/documents/paper/main.tex"]);
    assert_eq!(code, 0, "{err}");
    let inside: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(verdicts(&outside), verdicts(&inside));
    assert!(verdicts(&outside).iter().any(|(id, v)| id == "3" && v == "fails"), "{:?}", verdicts(&outside));

    let (code, out, err) = run_in(&dir, &["read", "main.tex"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("main.tex: 9 displays") && out.contains("sections/normal.tex: line"), "{out}");

    // The planted error of eq:box2 has its correction inside the macro \dd, so fix leaves it
    // and says so; the copy is written beside the paper, and the paper is untouched.
    let before = std::fs::read_to_string(dir.join("main.tex")).unwrap();
    let (code, out, err) = run_in(&dir, &["fix", "main.tex"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote main.fixed.tex") && out.contains("inside the body of macro `\\dd`"), "{out}");
    assert_eq!(std::fs::read_to_string(dir.join("main.tex")).unwrap(), before);
    assert!(dir.join("main.fixed.tex").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An overlay beside the paper, given with `--notation`, adds a symbol the base does not know;
/// without it the same display is refused naming the symbol.
#[test]
fn an_overlay_beside_the_paper_adds_to_the_base() {
    let dir = std::env::temp_dir().join(format!("derivcheck-outside-overlay-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("a.md"), "$$\\Theta = \\frac{1}{T} \\tag{a}$$\n").unwrap();
    std::fs::write(
        dir.join("mine.toml"),
        "extends = \"base\"\n\n[[definitions.latex]]\nlatex = '\\Theta \\equiv \\frac{1}{T}'\nprose = \"the inverse temperature\"\n",
    )
    .unwrap();
    let (code, out, err) = run_in(&dir, &["verify", "a.md"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("not-checkable") && out.contains("`\\Theta`"), "{out}");
    let (code, out, err) = run_in(&dir, &["verify", "--notation", "mine.toml", "a.md"]);
    assert_eq!(code, 0, "{err}{out}");
    assert!(out.contains("a             holds"), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `derivcheck init` in a paper's folder (issue 32 §2): the manifest names the documents it
/// finds (not the parts they `\input`), and `verify`, `read` and the gate then take it from the
/// folder; a second `init` keeps every file; the overlay skeleton, uncommented, is a notation.
#[test]
fn init_makes_a_paper_folder_ready_and_never_overwrites() {
    let dir = paper_folder("init");
    std::fs::write(dir.join("notes.md"), "Notes.\n\n$$\\sigma^* = \\sigma^* \\tag{n}$$\n").unwrap();
    std::fs::write(dir.join("README.md"), "No displays here.\n").unwrap();
    // A document in a subfolder is found; one in a build folder is not the paper (mutant
    // init.rs `delete !` before `SKIPPED`, pass 15).
    std::fs::write(dir.join("sections/more.md"), "$$s = s \\tag{m}$$\n").unwrap();
    std::fs::create_dir_all(dir.join("build")).unwrap();
    std::fs::write(dir.join("build/copy.md"), "$$s = 2 s \\tag{c}$$\n").unwrap();
    let (code, out, err) = run_in(&dir, &["init", "--premise", "ideal"]);
    assert_eq!(code, 0, "{err}");
    for f in ["derivcheck.toml", "derivcheck-notation.toml", "derivcheck-errata.toml"] {
        assert!(out.contains(&format!("wrote   ./{f}")), "{out}");
    }
    assert!(out.contains("documents: main.tex, notes.md, sections/more.md\n"), "{out}");

    let (code, out, err) = run_in(&dir, &["verify", "--json"]);
    assert_eq!(code, 0, "{err}");
    let all: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (_, out, _) = run_in(&dir, &["verify", "--json", "main.tex"]);
    let one: serde_json::Value = serde_json::from_str(&out).unwrap();
    let listed = verdicts(&all);
    assert_eq!(listed[..verdicts(&one).len()], verdicts(&one)[..]);
    // The manifest's premise where no line states one (notes.md), the paper's own elsewhere.
    let premise =
        |id: &str| all["equations"].as_array().unwrap().iter().find(|e| e["id"] == id).unwrap()["premise"].clone();
    assert_eq!(premise("n"), "ideal");
    assert_eq!(premise("3"), "bulk");
    let (code, out, _) = run_in(&dir, &["read"]);
    assert_eq!(code, 0);
    assert!(out.contains("notes.md: 1 displays"), "{out}");

    // The gate: the two planted errors are unlisted, then accepted.
    let (code, _, err) = run_in(&dir, &["verify", "--gate"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.ends_with("errata gate derivcheck-errata.toml failed: fails but not listed: 3, 8\n"), "{err}");
    // A bare --gate takes the manifest's errata list even when the file and the notation are
    // named (mutant cli/verify.rs `||` → `&&`, pass 15).
    let (code, _, err) = run_in(&dir, &["verify", "main.tex", "--notation", "derivcheck-notation.toml", "--gate"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.ends_with("errata gate derivcheck-errata.toml failed: fails but not listed: 3, 8\n"), "{err}");
    std::fs::write(dir.join("derivcheck-errata.toml"), "errata = [\"3\", \"8\"]\n").unwrap();
    let (code, _, err) = run_in(&dir, &["verify", "--gate"]);
    assert_eq!(code, 0, "{err}");
    // An erratum named by its label is judged as the gate judges it in the CI formats too; a
    // stale one by label is warned of.
    std::fs::write(dir.join("derivcheck-errata.toml"), "errata = [\"eq:g3\", \"eq:box2\", \"eq:g1\"]\n").unwrap();
    let (code, out, _) = run_in(&dir, &["verify", "--format", "github", "--gate"]);
    assert_eq!(code, 1);
    assert!(!out.contains("::error"), "{out}");
    assert!(out.contains("::warning file=main.tex,line=12,") && out.contains("Eq. 1"), "{out}");
    let (_, out, _) = run_in(&dir, &["verify", "--format", "junit", "--gate"]);
    assert!(out.contains("failures=\"1\""), "{out}");
    std::fs::write(dir.join("derivcheck-errata.toml"), "errata = [\"3\", \"8\"]\n").unwrap();
    // fix's copy is not a document of the paper.
    assert_eq!(run_in(&dir, &["fix", "main.tex"]).0, 0);
    assert!(dir.join("main.fixed.tex").exists());

    let manifest = std::fs::read_to_string(dir.join("derivcheck.toml")).unwrap();
    let (code, out, _) = run_in(&dir, &["init"]);
    assert_eq!(code, 0);
    assert_eq!(out.matches("kept    ").count(), 3, "{out}");
    assert!(out.contains("documents: main.tex, notes.md, sections/more.md\n"), "{out}");
    assert_eq!(std::fs::read_to_string(dir.join("derivcheck.toml")).unwrap(), manifest);
    assert_eq!(std::fs::read_to_string(dir.join("derivcheck-errata.toml")).unwrap(), "errata = [\"3\", \"8\"]\n");

    // Every commented table of the skeleton is one the notation reads.
    let skeleton = std::fs::read_to_string(dir.join("derivcheck-notation.toml")).unwrap();
    let uncommented: String = skeleton
        .lines()
        .filter_map(|l| match l.strip_prefix("# ") {
            Some(t) if t.starts_with('[') || t.contains(" = ") => Some(t.to_string()),
            Some(_) => None,
            None => Some(l.to_string()),
        })
        .map(|l| l + "\n")
        .collect();
    let path = dir.join("uncommented.toml");
    std::fs::write(&path, &uncommented).unwrap();
    let nt = derivcheck::read::Notation::load(&path);
    assert!(nt.is_ok(), "{uncommented}\n{:?}", nt.err());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Bad input to `init`: a folder with no document, a premise the base does not declare, a
/// manifest premise the notation does not declare; each a named error and exit code 2.
#[test]
fn init_refuses_what_it_cannot_do() {
    let dir = std::env::temp_dir().join(format!("derivcheck-outside-empty-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (code, _, err) = run_in(&dir, &["init"]);
    assert_eq!(code, 2);
    assert!(err.contains("no document found"), "{err}");
    std::fs::write(dir.join("a.md"), "$$T = T \\tag{a}$$\n").unwrap();
    let (code, _, err) = run_in(&dir, &["init", "--premise", "viscous"]);
    assert_eq!(code, 2);
    assert!(err.contains("--premise `viscous` is not one the base notation declares"), "{err}");
    assert!(!dir.join("derivcheck.toml").exists());
    std::fs::write(dir.join("derivcheck.toml"), "documents = [\"a.md\"]\npremise = \"viscous\"\n").unwrap();
    let (code, _, err) = run_in(&dir, &["verify"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("derivcheck.toml: malformed manifest: premise `viscous` is not one the notation declares"),
        "{err}"
    );
    let (code, _, err) = run_in(&std::env::temp_dir(), &["verify", "a.md", "--gate"]);
    assert_eq!(code, 2);
    assert!(err.contains("--gate with no file: no manifest here"), "{err}");
    let (code, out, err) = run_in(&dir, &["init", "no-such-folder"]);
    assert_eq!(code, 2, "{out}");
    assert!(err.contains("no-such-folder: not a folder"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The script the Action and the hook run (.ci/paper-gate), in a paper's folder after `init`.
fn gate_script(dir: &Path) -> (i32, String, String) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join(".ci/paper-gate");
    let out = Command::new("bash")
        .arg(script)
        .env("DERIVCHECK", env!("CARGO_BIN_EXE_derivcheck"))
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// A paper's own CI (issue 32 §3): on a clean paper the gate passes and the JUnit report is
/// written; on one with a planted erratum it fails with an annotation at the file and line of
/// each failure; the hook's command does the same; the hook manifest is one pre-commit accepts.
#[test]
fn a_papers_ci_gate_passes_a_clean_paper_and_annotates_a_planted_erratum() {
    let clean = std::env::temp_dir().join(format!("derivcheck-outside-clean-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&clean);
    std::fs::create_dir_all(&clean).unwrap();
    std::fs::write(
        clean.join("paper.tex"),
        "\\documentclass{article}\n\\begin{document}\n\\begin{equation}\n\\Gamma^\\tau_{\\eta\\eta} = \\tau \\label{eq:g}\n\\end{equation}\n\\end{document}\n",
    )
    .unwrap();
    assert_eq!(run_in(&clean, &["init"]).0, 0);
    let (code, out, err) = gate_script(&clean);
    assert_eq!(code, 0, "{out}{err}");
    let junit = std::fs::read_to_string(clean.join("derivcheck-report.xml")).unwrap();
    assert!(junit.contains("<testsuite") && junit.contains("tests=\"1\""), "{junit}");

    let planted = paper_folder("ci");
    assert_eq!(run_in(&planted, &["init"]).0, 0);
    let (code, out, err) = gate_script(&planted);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("::error file=main.tex,line=19,col=26,title=derivcheck%3A Eq. 3::"), "{out}");
    assert!(out.contains("::error file=sections/normal.tex,line=14,"), "{out}");
    assert!(std::fs::read_to_string(planted.join("derivcheck-report.xml")).unwrap().contains("<failure"));
    // Accepted in the errata list, the planted errors pass the gate, and the JUnit report
    // the script writes (with the list) has no failure.
    std::fs::write(planted.join("derivcheck-errata.toml"), "errata = [\"3\", \"eq:box2\"]\n").unwrap();
    let (code, out, err) = gate_script(&planted);
    assert_eq!(code, 0, "{out}{err}");
    assert!(!out.contains("::error"), "{out}");
    assert!(std::fs::read_to_string(planted.join("derivcheck-report.xml")).unwrap().contains("failures=\"0\""));
    std::fs::write(planted.join("derivcheck-errata.toml"), "errata = []\n").unwrap();

    // The hook's own command, as .pre-commit-hooks.yaml gives it.
    let hooks = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(".pre-commit-hooks.yaml")).unwrap();
    let entry = hooks.lines().find_map(|l| l.trim().strip_prefix("entry: ")).unwrap();
    let words: Vec<&str> = entry.split_whitespace().collect();
    assert_eq!(words[0], "derivcheck");
    assert_eq!(run_in(&planted, &words[1..]).0, 1);
    assert_eq!(run_in(&clean, &words[1..]).0, 0);

    // pre-commit's own check of the hook manifest, where pre-commit is installed (.ci/run
    // installs it where it can, and lists it in DERIVCHECK_CI_HAS, so that it must run).
    let validate = Command::new("pre-commit")
        .args(["validate-manifest", ".pre-commit-hooks.yaml"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output();
    match validate {
        Ok(o) => assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout)),
        Err(_)
            if !std::env::var("DERIVCHECK_CI_HAS")
                .unwrap_or_default()
                .split_whitespace()
                .any(|t| t == "pre-commit") =>
        {
            eprintln!("pre-commit is not installed: the hook manifest was not validated by it")
        }
        Err(e) => panic!("DERIVCHECK_CI_HAS lists pre-commit but pre-commit cannot run: {e}"),
    }
    std::fs::remove_dir_all(&clean).unwrap();
    std::fs::remove_dir_all(&planted).unwrap();
}
