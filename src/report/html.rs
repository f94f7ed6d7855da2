//! The report as one self-contained HTML file (`verify --format html`): no network, no script.
//! Each equation is rendered as MathML (`mathml`, from the reader's tokens of what the author
//! printed), with its verdict, the chain's lines (the one where the error enters marked), each
//! correction beside the printed line with the edit marked, the readings and the premise folded
//! under it, and the shrunk scene behind a link. Laid out from `view`, as the text report is.

use super::mathml::{edit_marks, escape, render};
use super::view::{self, as_shown};
use crate::check::findings::{Report, Verdict};

const STYLE: &str = "
body { font-family: system-ui, sans-serif; max-width: 70rem; margin: 2rem auto; padding: 0 1rem; color: #222; }
h1 { font-size: 1.4rem; } h2 { font-size: 1.15rem; margin-top: 2.5rem; }
table { border-collapse: collapse; } td, th { padding: 0.2rem 0.7rem; text-align: left; vertical-align: middle; }
table.summary td, table.summary th { border-bottom: 1px solid #ddd; }
.verdict { font-weight: 600; padding: 0.1rem 0.5rem; border-radius: 0.3rem; }
.v-holds { background: #dff3e0; } .v-fails { background: #fbd5d5; }
.v-not-checkable { background: #eee; } .v-definition { background: #e3ecfa; }
section.equation { border-left: 4px solid #ccc; padding-left: 1rem; } section.e-fails { border-left-color: #d33; }
section.e-holds { border-left-color: #3a3; }
tr.enters { background: #fde8e8; } tr.enters td.status::after { content: ' ← the error enters here'; color: #a00; }
mrow.edit { background: #ffe08a; }
.side { display: flex; gap: 2rem; flex-wrap: wrap; } .side > div { flex: 1; min-width: 18rem; }
.header { font-family: ui-monospace, monospace; font-size: 0.85rem; white-space: pre-wrap; color: #444; }
details { margin: 0.5rem 0; } summary { cursor: pointer; color: #335; }
pre { background: #f6f6f6; padding: 0.5rem; overflow-x: auto; font-size: 0.8rem; }
math[display=block] { margin: 0.4rem 0; font-size: 1.15rem; }
";

/// The id of an equation's section (ids may hold `:` and `.`, which HTML ids allow).
fn anchor(id: &str) -> String {
    format!("eq-{}", id.replace(|c: char| c.is_whitespace(), "-"))
}

/// One page for the reports of a run (one per document named, or the manifest's one).
pub fn page(reports: &[Report]) -> String {
    let title: Vec<&str> = reports.iter().map(|r| r.document.as_str()).collect();
    let mut s = String::new();
    s += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    s +=
        &format!("<title>derivcheck: {}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n", escape(&title.join(", ")));
    for r in reports {
        body(r, &mut s);
    }
    s += "</body>\n</html>\n";
    s
}

fn body(report: &Report, s: &mut String) {
    *s += &format!("<h1>derivcheck: {}</h1>\n", escape(&report.document));
    let mut header = format!("samples:     {}\n", report.samples);
    if let Some(p) = super::text::no_premise(report) {
        header += &p;
        header.push('\n');
    }
    *s += &format!("<p class=\"header\">{}</p>\n", escape(&header));
    // The summary, each row a link to its equation.
    *s += "<table class=\"summary\">\n<tr><th>equation</th><th>verdict</th><th>residual</th><th>where</th></tr>\n";
    for e in &report.equations {
        let name = match &e.label {
            Some(l) => format!("{} ({l})", e.id),
            None => e.id.clone(),
        };
        let residual = e.max_rel_residual.map_or("-".to_string(), view::residual);
        let at = e.enters.map_or(String::new(), |k| view::line_name(e, k));
        *s += &format!(
            "<tr><td><a href=\"#{}\">{}</a></td><td><span class=\"verdict v-{}\">{}</span></td><td>{}</td><td>{}</td></tr>\n",
            escape(&anchor(&e.id)),
            escape(&name),
            e.verdict.word(),
            e.verdict.word(),
            escape(&residual),
            escape(&at)
        );
    }
    *s += "</table>\n";
    for (p, prose) in &report.premises {
        *s += &format!("<p><b>premise <code>{}</code></b>: {}</p>\n", escape(p), escape(prose));
    }
    for e in &report.equations {
        let v = view::equation(e);
        *s += &format!("<section id=\"{}\" class=\"equation e-{}\">\n", escape(&anchor(&e.id)), e.verdict.word());
        *s += &format!(
            "<h2>{} <span class=\"verdict v-{}\">{}</span></h2>\n",
            escape(&v.title),
            e.verdict.word(),
            e.verdict.word()
        );
        *s += &render(&as_shown(&e.latex), &[]);
        s.push('\n');
        if let Some(r) = &v.reason {
            *s += &format!("<p class=\"reason\">{}</p>\n", escape(r));
        }
        if let Some(summary) = v.summary.as_ref().filter(|_| matches!(e.verdict, Verdict::Holds | Verdict::Fails)) {
            *s += &format!("<p>{}</p>\n", escape(summary));
        }
        if e.verdict != Verdict::Definition && !v.lines.is_empty() {
            *s += "<table class=\"lines\">\n";
            for l in &v.lines {
                let enters = e.enters == Some(l.index) && l.status == "fails";
                *s += &format!(
                    "<tr{}><td>{}</td><td>=</td><td>{}</td><td class=\"status\">{} ({})</td><td>{}</td></tr>\n",
                    if enters { " class=\"enters\"" } else { "" },
                    escape(&view::line_name(e, l.index)),
                    render(&as_shown(&l.latex), &[]),
                    l.status,
                    escape(&l.residual),
                    escape(&[l.error.clone(), l.note.clone()].into_iter().flatten().collect::<Vec<_>>().join("; ")),
                );
            }
            *s += "</table>\n";
        }
        for c in &v.corrections {
            let (removed, added) = edit_marks(&c.printed, &c.latex);
            *s += &format!(
                "<p>proposed correction of {} ({}): {}</p>\n<div class=\"side\"><div><b>printed</b>{}</div><div><b>proposed</b>{}</div></div>\n",
                escape(&view::line_name(e, c.line)),
                c.fresh,
                escape(&c.edits),
                render(&c.printed, &removed),
                render(&c.latex, &added)
            );
        }
        if !v.facts.is_empty() {
            *s += "<ul>\n";
            for f in &v.facts {
                *s += &format!("<li>{}</li>\n", escape(f));
            }
            *s += "</ul>\n";
        }
        *s += &format!(
            "<details><summary>reading and premise</summary><p>{}</p><p>premise: {}</p></details>\n",
            escape(&v.reading),
            escape(e.premise.as_deref().unwrap_or("none (decided on every scene)"))
        );
        if let Some(w) = &v.worst {
            let scene = format!("scene-{}", anchor(&e.id));
            *s += &format!(
                "<p>{} (<a href=\"#{}\">the shrunk scene</a>)</p>\n<details id=\"{}\"><summary>the shrunk scene (TOML, for <code>derivcheck check --scene</code>)</summary><pre>{}</pre></details>\n",
                escape(&w.sentence),
                escape(&scene),
                escape(&scene),
                escape(&w.scene_toml)
            );
        }
        *s += "</section>\n";
    }
}
