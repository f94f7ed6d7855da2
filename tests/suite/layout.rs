//! Cargo.toml builds no unit-test or doctest harness for the library and the binary (every
//! test lives in tests/, and the harnesses would compile the library a second time). A test
//! or a runnable doc example written in src would then never run: this holds src to the rule.

use std::path::Path;

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Lines of src that would need a test harness: a `#[test]`, a `#[cfg(test)]`, or a doc
/// comment's code block whose opening fence is not marked `text` (rustdoc runs those).
fn harness_lines(text: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    let mut in_block = false;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        let doc = t.strip_prefix("///").or_else(|| t.strip_prefix("//!")).map(str::trim_start);
        if let Some(info) = doc.and_then(|d| d.strip_prefix("```")) {
            if !in_block && info.trim() != "text" {
                found.push((i + 1, line.to_string()));
            }
            in_block = !in_block;
        } else if t.starts_with("#[test]") || t.starts_with("#[cfg(test)]") {
            found.push((i + 1, line.to_string()));
        }
    }
    found
}

#[test]
fn src_holds_no_test_that_would_not_run() {
    let mut files = Vec::new();
    rust_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    assert!(files.len() > 20, "{}", files.len());
    let mut found = Vec::new();
    for f in &files {
        for (n, line) in harness_lines(&std::fs::read_to_string(f).unwrap()) {
            found.push(format!("{}:{n}: {}", f.display(), line.trim()));
        }
    }
    assert!(
        found.is_empty(),
        "move these into tests/ (or set test/doctest = true in Cargo.toml):\n{}",
        found.join("\n")
    );
}

#[test]
fn the_rule_sees_what_it_looks_for() {
    assert_eq!(harness_lines("fn a() {}\n#[test]\nfn b() {}").len(), 1);
    assert_eq!(harness_lines("#[cfg(test)]\nmod t {}").len(), 1);
    assert_eq!(harness_lines("/// ```\n/// let x = 1;\n/// ```").len(), 1);
    assert_eq!(harness_lines("//! ```rust\n//! ```").len(), 1);
    assert!(harness_lines("//! ```text\n//! a\n//! ```\n/// ```text\n/// ```").is_empty());
}
