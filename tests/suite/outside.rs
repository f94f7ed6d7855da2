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
