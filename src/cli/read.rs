//! `derivcheck read`: how each equation of a document is read, so that a physicist can
//! confirm the reading at a glance before trusting a verdict.

use super::Failure;
use crate::check::program::{ClaimKind, Program};
use serde_json::json;
use std::path::Path;

/// The programs a run reads: the files given, or the manifest's documents; the notation
/// given, or the manifest's.
pub fn programs(
    files: &[std::path::PathBuf],
    notation: Option<&Path>,
    manifest: Option<&Path>,
) -> Result<Vec<Program>, Failure> {
    // A manifest is needed only for what was not given.
    let m = if files.is_empty() || notation.is_none() { super::manifest(manifest)? } else { None };
    Ok(Program::load(files, notation, m.as_ref())?)
}

/// The samples an equation's verdict is decided on, in words.
fn decided_on(c: &crate::check::program::Compiled, p: &Program) -> String {
    use crate::read::notation::Scenes;
    let premise = c.premise.as_ref().and_then(|n| p.notation.premises.get(n));
    if c.tensor_identity {
        "random unit timelike u in the Minkowski and Milne metrics (a tensor identity)".into()
    } else if premise.is_some_and(|x| x.scenes == Scenes::Ideal) {
        format!(
            "the scenes that keep the premise `{}` (and evaluated on the others, to say whether it is used)",
            c.premise.as_deref().unwrap_or("")
        )
    } else if premise.is_some_and(|x| x.scenes == Scenes::Flow) {
        let name = c.premise.as_deref().unwrap_or("");
        let eqs = premise.map(|x| x.equations.join("; ")).unwrap_or_default();
        let symmetry =
            premise.and_then(|x| x.symmetry.as_deref()).map(|s| format!(" with {s}'s symmetry")).unwrap_or_default();
        format!("flows of the premise `{name}`{symmetry}, their τ-derivatives solved from {eqs} (no SPH scene)")
    } else {
        "every scene".into()
    }
}

pub fn run(
    file: Option<&Path>,
    notation: Option<&Path>,
    as_json: bool,
    manifest: Option<&Path>,
) -> Result<(), Failure> {
    let files: Vec<std::path::PathBuf> = file.map(Path::to_path_buf).into_iter().collect();
    let ps = programs(&files, notation, manifest)?;
    let mut all = Vec::new();
    for p in &ps {
        all.push(show(p, as_json));
    }
    if as_json {
        let out = if all.len() == 1 { all.remove(0) } else { json!({ "documents": all }) };
        println!("{}", serde_json::to_string_pretty(&out).expect("JSON"));
    }
    Ok(())
}

/// One program's reading: printed, or (`as_json`) returned as JSON.
/// The sides' free indices as printed, where they differ (index notation's rule: both sides
/// carry the same free indices; verify refuses such a line when it evaluates it).
fn free_indices_differ(lhs: &crate::read::Expr, rhs: &crate::read::Expr) -> Option<String> {
    // A bare 0 is the zero tensor of the other side's indices (`D_\lambda g_{\mu\nu} = 0`).
    let zero = |e: &crate::read::Expr| matches!(e.kind, crate::read::Kind::Num(x) if x == 0.0);
    if zero(lhs) || zero(rhs) {
        return None;
    }
    let (a, b) = (crate::read::tree::free_indices(lhs)?, crate::read::tree::free_indices(rhs)?);
    let show = |v: &[(String, bool)]| {
        let names: Vec<String> = v.iter().map(crate::eval::index::pos_name).collect();
        if names.is_empty() { "none".to_string() } else { format!("{{{}}}", names.join(" ")) }
    };
    (a != b).then(|| {
        format!(
            "ill-formed index notation: the sides' free indices differ: {} on the left, {} on the right",
            show(&a),
            show(&b)
        )
    })
}

fn show(p: &Program, as_json: bool) -> serde_json::Value {
    let map = &p.doc.map;
    let several = map.files.len() > 1;
    let mut out = Vec::new();
    // A side as expanded, and as the author wrote it where that differs (a macro's call).
    let side = |span: crate::read::Span| {
        let mut v = json!({"latex": p.source(span).trim()});
        if let Some(w) = p.doc.written(span) {
            v["written"] = json!(w);
        }
        if several {
            v["file"] = json!(map.files[map.line_col(span.start).0].name);
        }
        v
    };
    for c in &p.equations {
        let kind = match &c.kind {
            // A display that only defines (X ≡ …) is a definition, not a chain of claims.
            ClaimKind::Chain if c.chains.iter().all(|ch| ch.defines_key.is_some() && ch.steps.is_empty()) => {
                "definition".to_string()
            }
            ClaimKind::Chain => "chain".to_string(),
            ClaimKind::Normal { .. } => "normal".into(),
            ClaimKind::Normalization { of } => format!("normalization of {of}"),
            ClaimKind::NotCheckable(_) => "not-checkable".into(),
        };
        let claims: Vec<_> = c
            .chains
            .iter()
            .map(|ch| {
                let mut lhs = side(ch.lhs_span);
                match &ch.lhs {
                    Ok(x) => lhs["canonical"] = json!(x.expr.canonical()),
                    Err(_) if matches!(c.kind, ClaimKind::Normal { .. }) => lhs["component"] = json!(true),
                    Err(e) => lhs["error"] = json!(p.located(e)),
                }
                let steps: Vec<_> = ch
                    .steps
                    .iter()
                    .map(|(line, span, s)| {
                        let mut v = side(*span);
                        v["line"] = json!(line);
                        if let Some(n) = p.doc.equation(&c.id).and_then(|e| e.line_numbers.get(line)) {
                            v["number"] = json!(n);
                        }
                        match s {
                            Ok(x) => v["canonical"] = json!(x.expr.canonical()),
                            Err(e) => v["error"] = json!(p.located(e)),
                        }
                        // What verify refuses when it evaluates: sides whose free indices differ.
                        if let (Ok(l), Ok(r)) = (&ch.lhs, s) {
                            if let Some(why) = free_indices_differ(&l.expr, &r.expr) {
                                v["ill_formed"] = json!(why);
                            }
                        }
                        v
                    })
                    .collect();
                json!({"lhs": lhs, "steps": steps})
            })
            .collect();
        let bindings: Vec<_> = c
            .bindings
            .iter()
            .map(|b| {
                let (f, l, col) = map.line_col(b.span.start);
                let mut v = json!({"text": p.source(b.span), "line": l, "column": col, "meaning": b.meaning});
                if several {
                    v["file"] = json!(map.files[f].name);
                }
                v
            })
            .collect();
        let mut entry = json!({
            "id": c.id,
            "premise": c.premise,
            "kind": kind,
            "not_read": c.not_read,
            "error": c.error.as_ref().map(|e| p.located(e)),
            "tensor_identity": c.tensor_identity,
            "decided_on": decided_on(c, p),
            "claims": claims,
            "bindings": bindings,
            "rules": c.rules.iter().collect::<Vec<_>>(),
        });
        // A LaTeX equation's label (a Markdown document's output is as it was).
        if let Some(l) = p.doc.equation(&c.id).and_then(|e| e.label.clone()) {
            entry["label"] = json!(l);
        }
        out.push(entry);
    }
    if as_json {
        return json!({"document": p.doc.file, "equations": out});
    }
    println!("{}: {} displays", p.doc.file, p.equations.len());
    for (c, j) in p.equations.iter().zip(&out) {
        let label = j["label"].as_str().map_or(String::new(), |l| format!(" \\label{{{l}}}"));
        // Where it was written, for a document read through macros or several files.
        let place = match p.doc.equation(&c.id) {
            Some(e) if !map.is_verbatim() => format!(" at {}", map.where_is(e.span.start)),
            _ => String::new(),
        };
        println!(
            "\n({}){label} {} [premise {}]{place}",
            c.id,
            j["kind"].as_str().unwrap_or(""),
            c.premise.as_deref().unwrap_or("none")
        );
        if let Some(why) = &c.not_read {
            println!("  not read: {why}");
            continue;
        }
        if let Some(e) = &c.error {
            println!("  error: {}", p.located(e));
            continue;
        }
        for cl in j["claims"].as_array().into_iter().flatten() {
            let lhs = &cl["lhs"];
            let written = |v: &serde_json::Value| {
                if let Some(w) = v["written"].as_str() {
                    println!("    as written: {w}");
                }
            };
            match (lhs["canonical"].as_str(), lhs["error"].as_str()) {
                (Some(canon), _) => {
                    println!("  {}", lhs["latex"].as_str().unwrap_or(""));
                    written(lhs);
                    println!("    read as {canon}");
                }
                (_, Some(err)) => {
                    println!("  {}", lhs["latex"].as_str().unwrap_or(""));
                    written(lhs);
                    println!("    error: {err}");
                }
                _ => println!("  {} (component)", lhs["latex"].as_str().unwrap_or("")),
            }
            for st in cl["steps"].as_array().into_iter().flatten() {
                let number = st["number"].as_str().map_or(String::new(), |n| format!(" (eq. {n})"));
                println!("  line {}{number}: = {}", st["line"], st["latex"].as_str().unwrap_or(""));
                written(st);
                match (st["canonical"].as_str(), st["error"].as_str()) {
                    (Some(canon), _) => println!("    read as {canon}"),
                    (_, Some(err)) => println!("    error: {err}"),
                    _ => {}
                }
                if let Some(why) = st["ill_formed"].as_str() {
                    println!("    error: {why}");
                }
            }
        }
        for b in j["bindings"].as_array().into_iter().flatten() {
            let file = b["file"].as_str().map_or(String::new(), |f| format!("{f}: "));
            println!(
                "    `{}` ({file}line {}, column {}): {}",
                b["text"].as_str().unwrap_or(""),
                b["line"],
                b["column"],
                b["meaning"].as_str().unwrap_or("")
            );
        }
        println!("  decided on {}", decided_on(c, p));
        for r in &c.rules {
            println!("  rule {r}: {}", p.notation.rules.get(*r).map_or("", |s| s.as_str()));
        }
    }
    serde_json::Value::Null
}
