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

/// The module path of each file of src (`read/math/parse.rs` → read::math::parse) and the
/// short names `pub use sub::{a, b}` in a mod.rs gives its children's modules.
fn modules(src: &Path) -> (Vec<(Vec<String>, String)>, Vec<(Vec<String>, Vec<String>)>) {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut mods = Vec::new();
    let mut aliases = Vec::new();
    for f in files {
        let rel = f.strip_prefix(src).unwrap().with_extension("");
        let mut path: Vec<String> = rel.iter().map(|c| c.to_string_lossy().to_string()).collect();
        if matches!(path.last().map(String::as_str), Some("mod" | "lib" | "main")) {
            path.pop();
        }
        let text = std::fs::read_to_string(&f).unwrap();
        for line in text.lines().map(str::trim) {
            let Some(rest) = line.strip_prefix("pub use ") else { continue };
            let Some((sub, names)) = rest.split_once("::{") else { continue };
            if sub.contains("::") || sub == "crate" || sub == "super" {
                continue;
            }
            for n in names.trim_end_matches("};").split(',').map(str::trim).filter(|n| !n.is_empty()) {
                let short = [path.clone(), vec![n.to_string()]].concat();
                aliases.push((short, [path.clone(), vec![sub.to_string(), n.to_string()]].concat()));
            }
        }
        mods.push((path, text));
    }
    (mods, aliases)
}

/// Each file's imports of other files (`crate::a::b`, `super::x`, either with `::{…}`),
/// resolved to the longest module path that is a file.
fn imports(src: &Path) -> Vec<(String, Vec<String>)> {
    let (mods, aliases) = modules(src);
    let is_mod = |p: &[String]| mods.iter().any(|(m, _)| m == p);
    let resolve = |mut p: Vec<String>| -> Option<Vec<String>> {
        for (short, long) in &aliases {
            if p.starts_with(short) {
                p = [long.clone(), p[short.len()..].to_vec()].concat();
            }
        }
        (1..=p.len()).rev().map(|n| p[..n].to_vec()).find(|q| is_mod(q))
    };
    let mut out = Vec::new();
    for (m, text) in &mods {
        let code: String = text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
        let parent = m[..m.len().saturating_sub(1)].to_vec();
        let mut deps = std::collections::BTreeSet::new();
        for (prefix, base) in [("crate::", Vec::new()), ("super::", parent)] {
            for (k, _) in code.match_indices(prefix) {
                if prefix == "super::" && code[..k].ends_with(':') {
                    continue;
                }
                let tail = &code[k + prefix.len()..];
                let path: String = tail.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
                let path = path.trim_end_matches(':');
                let head: Vec<String> =
                    base.iter().cloned().chain(path.split("::").filter(|s| !s.is_empty()).map(String::from)).collect();
                let group = tail[path.len()..].strip_prefix("::{").map(|g| g.split('}').next().unwrap_or(""));
                let targets: Vec<Vec<String>> = match group {
                    Some(g) => g
                        .split(',')
                        .map(|x| x.trim().split(' ').next().unwrap_or("").to_string())
                        .filter(|x| !x.is_empty())
                        .map(|x| [head.clone(), x.split("::").map(String::from).collect()].concat())
                        .collect(),
                    None => vec![head],
                };
                for t in targets {
                    if let Some(r) = resolve(t).filter(|r| r != m) {
                        deps.insert(r.join("::"));
                    }
                }
            }
        }
        out.push((m.join("::"), deps.into_iter().collect()));
    }
    out
}

/// No file of src imports, through any chain, a file that imports it; and reading's layers
/// point one way: `read::math` never imports `read::source`.
#[test]
fn src_has_no_import_circle_and_reading_s_layers_point_one_way() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let graph = imports(&src);
    let deps = |m: &str| graph.iter().find(|(k, _)| k == m).map(|(_, d)| d.clone()).unwrap_or_default();
    assert!(deps("read::source::latex").contains(&"read::source::claims".to_string()), "{graph:?}");
    assert!(deps("read::math::parse").contains(&"read::math::notation".to_string()));
    for (m, _) in &graph {
        // Depth-first from m: reaching m again is a circle.
        let mut stack = deps(m);
        let mut seen = std::collections::BTreeSet::new();
        while let Some(x) = stack.pop() {
            assert!(&x != m, "{m} imports itself through a chain of imports");
            if seen.insert(x.clone()) {
                stack.extend(deps(&x));
            }
        }
        if m.starts_with("read::math") {
            assert!(!deps(m).iter().any(|d| d.starts_with("read::source")), "{m} imports the source layer");
        }
    }
}
