//! Every token read (issue 30 §3): in every test document, read through the base notation,
//! each single change of an index or subscript token to another name (x→y, μ→ν, i→k, a→c …)
//! reads its equation to a different tree, or is refused. The excerpt and its identities, read
//! through their overlay, are exempt only where a token was read by one of the overlay's named
//! lenient readings (the notation key that enables it, e.g. `indices.point` for α naming the
//! field point), and the test lists how many changes each reading absorbs.

use derivcheck::check::program::Program;
use derivcheck::read::{Notation, document};
use std::collections::BTreeMap;

/// Names a script token is changed to: Greek indices among Greek ones, letters among letters.
const GREEK: [&str; 9] = ["mu", "nu", "lambda", "rho", "tau", "eta", "alpha", "beta", "sigma"];
const LATIN: [&str; 10] = ["a", "b", "c", "d", "i", "j", "k", "x", "y", "q"];

type Lenient = Vec<(&'static str, derivcheck::read::Span)>;

/// The canonical trees of every equation of a document, in display order (or their refusal),
/// with the tokens each read by a lenient reading.
pub fn trees(text: &str, file: &str, nt: &Notation) -> Option<Vec<(String, Lenient)>> {
    let doc = document::read(text, file, file.ends_with(".tex"), nt).ok()?;
    let p = Program::new(doc, nt.clone());
    Some(p.equations.iter().map(|c| (tree(c), c.lenient.clone())).collect())
}

/// An equation's trees: its chains, and where a premise sets a quantity, the chains read
/// without it too (the premise's 1 replaces (s/σ)_a, and the subscript is in the other tree).
fn tree(c: &derivcheck::check::program::Compiled) -> String {
    let mut t = match &c.error {
        Some(e) => format!("refused: {}", e.message),
        None => String::new(),
    };
    let unset = c.unset_chains.iter().flat_map(|(chains, _)| chains.iter());
    for ch in c.chains.iter().chain(unset) {
        for part in std::iter::once(&ch.lhs).chain(ch.steps.iter().map(|s| &s.2)).chain(ch.definition.iter()) {
            match part {
                Ok(x) => t.push_str(&x.expr.canonical()),
                Err(e) => t.push_str(&format!("refused: {}", e.message)),
            }
            t.push_str(" | ");
        }
    }
    t
}

/// Each index or subscript token inside `range` of `text` (after `_` or `^`, alone or in a
/// braced list): its byte range.
pub fn script_tokens(text: &str, range: (usize, usize)) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let name_at = |k: usize| -> Option<usize> {
        if k < range.1 && b[k].is_ascii_alphabetic() {
            return Some(k + 1);
        }
        if k < range.1 && b[k] == b'\\' {
            let mut e = k + 1;
            while e < range.1 && b[e].is_ascii_alphabetic() {
                e += 1;
            }
            return GREEK.contains(&&text[k + 1..e]).then_some(e);
        }
        None
    };
    for k in range.0..range.1 {
        if b[k] == b'_' || b[k] == b'^' {
            let mut j = k + 1;
            if j < range.1 && b[j] == b'{' {
                j += 1;
                while let Some(e) = name_at(j) {
                    out.push((j, e));
                    j = e;
                }
            } else if let Some(e) = name_at(j) {
                out.push((j, e));
            }
        }
    }
    out
}

/// What changing every script token of a document found.
#[derive(Default)]
pub struct Probe {
    pub probed: usize,
    /// Changes that left the tree unchanged with no lenient reading of the token to say why.
    pub unexplained: Vec<String>,
    /// Changes that left the tree unchanged where the token was read by a lenient reading:
    /// how many, by the notation key that enables the reading.
    pub lenient: BTreeMap<&'static str, usize>,
    /// Changes made in a macro's body (LaTeX only).
    pub in_bodies: usize,
}

/// Change each script token of each display of `path` in turn to `per_token` other names
/// (spread over the names by the token's position, so every name is used) and read again.
pub fn probe(path: &str, nt: &Notation, per_token: usize) -> Probe {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = document::read(&text, path, path.ends_with(".tex"), nt).unwrap();
    // Spans index the source only where the document is its own source (Markdown).
    assert_eq!(doc.text, text, "{path}: the probe changes the source at the equations' spans");
    let p = Program::new(doc, nt.clone());
    let before: Vec<String> = p.equations.iter().map(tree).collect();
    let within = |l: &Lenient, s: usize, e: usize| l.iter().find(|(_, sp)| sp.start <= s && e <= sp.end).map(|x| x.0);
    let mut out = Probe::default();
    for (k, c) in p.equations.iter().enumerate() {
        for (n, (s, e)) in script_tokens(&text, (c.span.start, c.span.end)).into_iter().enumerate() {
            let old = &text[s..e];
            let names: Vec<String> = if old.len() == 1 {
                LATIN.iter().filter(|l| **l != old).map(|l| l.to_string()).collect()
            } else {
                GREEK.iter().map(|g| format!("\\{g}")).filter(|g| g != old).collect()
            };
            for new in names.iter().cycle().skip(n % names.len()).take(per_token.min(names.len())) {
                let changed = format!("{}{}{}", &text[..s], new, &text[e..]);
                out.probed += 1;
                let after = trees(&changed, path, nt);
                let Some((now, lenient_now)) = after.as_ref().and_then(|t| t.get(k)) else { continue };
                if *now != before[k] || now.contains("refused") {
                    continue;
                }
                // Read leniently before the change (α naming the point) or after it (r_k in a
                // sum over i read as r_i).
                match within(&c.lenient, s, e).or_else(|| within(lenient_now, s, s + new.len())) {
                    Some(key) => *out.lenient.entry(key).or_default() += 1,
                    None => out.unexplained.push(format!("{path} ({}): `{old}` → `{new}` at byte {s}", c.id)),
                }
            }
        }
    }
    out
}

/// The same probe on a LaTeX paper, where spans index the text its macros and `\input`s
/// make: each script token the author wrote (not one a macro's body supplies) is changed in
/// the file it was written in, in a copy of the paper's folder, and the paper read again.
pub fn probe_tex(path: &str, nt: &Notation, per_token: usize) -> Probe {
    let doc = document::load(std::path::Path::new(path), nt).unwrap();
    let p = Program::new(doc.clone(), nt.clone());
    let before: Vec<String> = p.equations.iter().map(tree).collect();
    let root = std::path::Path::new(path).parent().unwrap();
    let copy = std::env::temp_dir().join(format!("derivcheck-probe-{}-{}", std::process::id(), before.len()));
    let files: Vec<(std::path::PathBuf, String)> = doc
        .map
        .files
        .iter()
        .map(|f| {
            let rel = f.path.as_ref().unwrap().strip_prefix(root).unwrap().to_path_buf();
            let at = copy.join(&rel);
            std::fs::create_dir_all(at.parent().unwrap()).unwrap();
            std::fs::write(&at, &f.text).unwrap();
            (at, f.text.clone())
        })
        .collect();
    let top = copy.join(std::path::Path::new(path).file_name().unwrap());
    let mut out = Probe::default();
    for (k, c) in p.equations.iter().enumerate() {
        for (n, (s, e)) in script_tokens(&doc.text, (c.span.start, c.span.end)).into_iter().enumerate() {
            let old = &doc.text[s..e];
            // Where the token was written: the author's text (a macro's argument included),
            // or the body of the macro that supplies it (a change there changes every call).
            let in_body = doc.map.place(s, false).unwrap().in_body.is_some();
            let (at_file, at) = match doc.map.place(s, false).unwrap() {
                pl if !in_body => (pl.file, pl.offset),
                _ => doc.map.copied_from(s).map(|(f, o, _)| (f, o)).unwrap(),
            };
            let (file, text) = &files[at_file];
            assert_eq!(text.get(at..at + old.len()), Some(old), "{path}: where `{old}` was written");
            let place = Place { offset: at };
            let names: Vec<String> = if old.len() == 1 {
                LATIN.iter().filter(|l| **l != old).map(|l| l.to_string()).collect()
            } else {
                GREEK.iter().map(|g| format!("\\{g}")).filter(|g| g != old).collect()
            };
            for new in names.iter().cycle().skip(n % names.len()).take(per_token.min(names.len())) {
                let changed = format!("{}{}{}", &text[..place.offset], new, &text[place.offset + old.len()..]);
                std::fs::write(file, &changed).unwrap();
                out.probed += 1;
                out.in_bodies += usize::from(in_body);
                let now = document::load(&top, nt).ok().map(|d| {
                    let q = Program::new(d, nt.clone());
                    q.equations.iter().map(|c| (tree(c), c.lenient.clone())).collect::<Vec<_>>()
                });
                std::fs::write(file, text).unwrap();
                let Some((now, lenient_now)) = now.as_ref().and_then(|t| t.get(k)) else { continue };
                if *now != before[k] || now.contains("refused") {
                    continue;
                }
                if !c.lenient.is_empty() || !lenient_now.is_empty() {
                    *out.lenient.entry("(a lenient reading)").or_default() += 1;
                } else {
                    out.unexplained.push(format!("{path} ({}): `{old}` → `{new}` at byte {}", c.id, place.offset));
                }
            }
        }
    }
    std::fs::remove_dir_all(&copy).unwrap();
    out
}

struct Place {
    offset: usize,
}

/// The LaTeX test papers, one in index notation with macros and an `\input`: as for Markdown.
#[test]
fn every_changed_token_of_every_test_paper_changes_its_tree_or_is_refused() {
    let base = Notation::base();
    let (mut total, mut in_bodies) = (0, 0);
    for path in [
        "tests/documents/paper/main.tex",
        "tests/documents/steps.tex",
        "tests/documents/numbering.tex",
        "tests/documents/multi/main.tex",
    ] {
        let p = probe_tex(path, &base, 9);
        assert!(p.lenient.is_empty(), "{path}: the base has no lenient reading, yet {:?}", p.lenient);
        assert!(
            p.unexplained.is_empty(),
            "{} of {} single-token changes of {path} left the tree unchanged:\n{}",
            p.unexplained.len(),
            p.probed,
            p.unexplained.join("\n")
        );
        total += p.probed;
        in_bodies += p.in_bodies;
    }
    // Every script token of the papers, 9 names each (284 changes when this was written, 16
    // of them in a macro's body).
    assert!(total > 250 && in_bodies > 10, "{total} changes probed, {in_bodies} in macro bodies");
}

/// The LaTeX probe sees an unread token: through the excerpt's overlay, W(|r − r_j|) under a
/// sum over i reads its j as i, so a changed j leaves the tree as it was.
#[test]
fn the_latex_probe_sees_a_token_its_reading_absorbs() {
    let dir = std::env::temp_dir().join(format!("derivcheck-probe-sees-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tex = dir.join("p.tex");
    std::fs::write(
        &tex,
        "\\documentclass{article}\n\\begin{document}\n\\begin{equation}\n\\sigma^* = \\sum_i \\nu_i W(|\\mathbf{r} - \\mathbf{r}_j|)\n\\end{equation}\n\\end{document}\n",
    )
    .unwrap();
    let p = probe_tex(tex.to_str().unwrap(), &crate::common::notation(), 9);
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(p.unexplained.is_empty(), "{:?}", p.unexplained);
    assert!(p.lenient.values().sum::<usize>() > 0, "no change left the tree unchanged");
}

/// The test documents (not the excerpt's): read through the base, no change goes unread, and
/// the base has no lenient reading to explain one.
#[test]
fn every_changed_token_of_every_test_document_changes_its_tree_or_is_refused() {
    let base = Notation::base();
    let mut total = 0;
    for path in [
        "tests/documents/strict.md",
        "tests/documents/index.md",
        "tests/documents/steps.md",
        "tests/documents/vocabulary.md",
        "tests/documents/flows.md",
        "tests/documents/hydro/ideal.md",
        "tests/documents/hydro/subtle.md",
        "tests/documents/hydro/bulk.md",
        "tests/documents/hydro/bulk2.md",
        "tests/documents/hydro/extra.md",
    ] {
        let per_token = if path.ends_with("strict.md") { 9 } else { 3 };
        let p = probe(path, &base, per_token);
        assert!(p.lenient.is_empty(), "{path}: the base has no lenient reading, yet {:?}", p.lenient);
        assert!(
            p.unexplained.is_empty(),
            "{} of {} single-token changes of {path} left the tree unchanged:\n{}",
            p.unexplained.len(),
            p.probed,
            p.unexplained.join("\n")
        );
        total += p.probed;
    }
    // Every script token of the documents, 9 names each in strict.md and 3 elsewhere (2,627
    // changes in the first four when this was written; the flow documents add theirs).
    assert!(total > 2500, "{total} changes probed");
}

/// The excerpt and its identities, through their overlay: a change leaves its tree unchanged
/// only where the token was read by a named lenient reading, and each reading absorbs the count
/// listed here (a new lenient reading, or an old one reaching further, changes this table).
#[test]
fn the_excerpt_is_exempt_only_for_its_named_lenient_readings() {
    let nt = crate::common::notation();
    let mut absorbed: BTreeMap<&'static str, usize> = BTreeMap::new();
    let mut probed = 0;
    for path in [
        "derivations/excerpt.md",
        "derivations/normal-vector.md",
        "derivations/ideal-case.md",
        "derivations/bulk-viscosity.md",
        "derivations/appendix-a.md",
        "derivations/identities.md",
    ] {
        let p = probe(path, &nt, 3);
        assert!(
            p.unexplained.is_empty(),
            "{} of {} single-token changes of {path} left the tree unchanged, read by no lenient reading:\n{}",
            p.unexplained.len(),
            p.probed,
            p.unexplained.join("\n")
        );
        for (k, n) in p.lenient {
            *absorbed.entry(k).or_default() += n;
        }
        probed += p.probed;
    }
    // Only W(|r − r_j|) under a sum over i reads its j as i; α naming the field point and a
    // field's subscript naming it absorb nothing: a changed one is an index of index notation
    // (β, k), refused where a field carries it.
    let expected: BTreeMap<&str, usize> = [("indices.free_index_in_sum", 114)].into_iter().collect();
    assert_eq!(absorbed, expected, "of {probed} changes");
}

/// The lenient readings of the field point are recorded at their tokens, by the key that
/// enables each: α by `indices.point`, any other subscript naming the point (ṽ_j in Eq. 310)
/// by `indices.field_subscript_is_point` (mutants of `lenient_point`, pass 16: neither record
/// changes a tree, so only this sees them).
#[test]
fn the_field_point_readings_are_recorded_at_their_tokens() {
    let nt = crate::common::notation();
    let mut seen: BTreeMap<&'static str, Vec<String>> = BTreeMap::new();
    for path in ["derivations/excerpt.md", "derivations/ideal-case.md"] {
        let text = std::fs::read_to_string(path).unwrap();
        for (_, lenient) in trees(&text, path, &nt).unwrap() {
            for (key, span) in lenient {
                seen.entry(key).or_default().push(text[span.start..span.end].to_string());
            }
        }
    }
    let point = &seen["indices.point"];
    assert!(!point.is_empty() && point.iter().all(|t| t == "\\alpha"), "{point:?}");
    let sub = &seen["indices.field_subscript_is_point"];
    assert!(
        !sub.is_empty() && sub.iter().all(|t| t != "\\alpha" && t.chars().all(|c| c.is_ascii_alphabetic())),
        "{sub:?}"
    );
}
