//! The human-readable report: one line per equation, then the details of each failure.

use super::sci;
use crate::check::findings::{EquationReport, Report, Verdict};
use std::fmt::Write;

const CONVENTIONS: &str = "∇ = ∂/∂r at fixed τ (field point); signature (+,−,−,−); Milne coordinates (τ, x, y, η)";

/// An equation's name in the summary: its id (indented where it has no number of its own),
/// and its LaTeX label.
fn summary_name(e: &EquationReport) -> String {
    let mut id = if e.numbered { e.id.to_string() } else { format!("  {}", e.id) };
    if let Some(l) = &e.label {
        id += &format!(" ({l})");
    }
    id
}

pub fn summary_table(report: &Report) -> String {
    let mut s = String::new();
    // The name column is as wide as its longest entry, so long labels keep the columns aligned.
    let w = report.equations.iter().map(|e| summary_name(e).chars().count()).max().unwrap_or(0).max(13);
    let _ = writeln!(s, "{:<w$} {:<14} {:>10}  {}", "equation", "verdict", "residual", "where");
    for e in &report.equations {
        // A line that fails by its shapes (a scalar dotted into a vector) has no residual.
        let by_shape =
            e.enters.and_then(|k| e.lines.iter().find(|l| l.index == k)).is_some_and(|l| l.max_rel_residual.is_nan());
        // A not-checkable equation has no residual of its own (the lines that were checked
        // show theirs below).
        let residual = if by_shape {
            "shape".into()
        } else if e.verdict == Verdict::NotCheckable {
            "-".into()
        } else {
            e.max_rel_residual.map_or("-".into(), sci)
        };
        let place = match (e.verdict, e.enters) {
            (Verdict::Fails, Some(k)) => super::view::line_name(e, k),
            (Verdict::NotCheckable, _) => "see reason".into(),
            _ => String::new(),
        };
        let _ = writeln!(s, "{:<w$} {:<14} {:>10}  {}", summary_name(e), e.verdict.word(), residual, place);
    }
    s
}

/// What the text report shows beyond the verdicts.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// Each failure's shrunk scene, as TOML (the records always hold it).
    pub scenes: bool,
}

fn details(s: &mut String, e: &EquationReport, opts: Options) {
    let v = super::view::equation(e);
    match v.claim.as_str() {
        "" => writeln!(s, "\n{} {}", v.title, v.verdict),
        claim => writeln!(s, "\n{} {}: {claim}", v.title, v.verdict),
    }
    .ok();
    let _ = writeln!(s, "  printed:   {}", v.printed);
    if let Some(r) = &v.reason {
        let _ = writeln!(s, "  reason:    {r}");
        for f in &v.facts {
            let _ = writeln!(s, "  {f}");
        }
        return;
    }
    if e.verdict == Verdict::Fails {
        let _ = writeln!(s, "  reading:   {}", v.reading);
    }
    for l in &v.lines {
        let chain = l.chain.map_or(String::new(), |c| format!(", {c} from the line before"));
        let status = if l.status == "fails" { "FAILS" } else { l.status };
        let line = super::view::line_name(e, l.index);
        let _ = writeln!(s, "  {line}: {status} (worst residual {}{chain}): {}", l.residual, l.latex);
        if let Some(x) = &l.error {
            let _ = writeln!(s, "      {x}");
        }
        if let Some(n) = &l.note {
            let _ = writeln!(s, "      {n}");
        }
    }
    for f in v.facts.iter().filter(|f| f.starts_with("the error enters")) {
        let _ = writeln!(s, "  {f}");
    }
    // Corrections that are alternatives (each makes another reading hold) say so: apply one.
    let alternatives = v.corrections.iter().filter(|c| c.reading.is_some()).count() > 1;
    if alternatives {
        let _ = writeln!(s, "  alternative corrections (apply one; the notation's reading prefers the first):");
    }
    let mut ordered: Vec<&super::view::CorrectionView> = v.corrections.iter().collect();
    ordered.sort_by_key(|c| !c.preferred);
    for c in ordered {
        let label = match (&c.reading, alternatives) {
            (Some(r), true) => format!("  - {r} reading, {}", super::view::line_name(e, c.line)),
            _ => format!("  proposed correction of {}", super::view::line_name(e, c.line)),
        };
        let _ = writeln!(
            s,
            "{label} ({}): {}\n      printed:  {}\n      proposed: {}",
            c.fresh, c.edits, c.printed, c.latex
        );
    }
    for f in v.facts.iter().filter(|f| !f.starts_with("the error enters")) {
        let _ = writeln!(s, "  {f}");
    }
    if let Some(w) = &v.worst {
        if w.scene_toml.is_empty() {
            // A flow: the sentence holds it.
            let _ = writeln!(s, "  {}", w.sentence);
        } else if opts.scenes {
            let _ = writeln!(s, "  {}:", w.sentence);
            for l in w.scene_toml.lines() {
                let _ = writeln!(s, "      {l}");
            }
        } else {
            let _ = writeln!(s, "  {} (the scene: --show-scenes, or the record)", w.sentence);
        }
    }
    // The tensor identities' γ profile is one table at the end of the report.
}

/// The equations no premise line or section heading puts under a premise: what decides them.
pub fn no_premise(report: &Report) -> Option<String> {
    let none: Vec<&str> = report.equations.iter().filter(|e| e.premise.is_none()).map(|e| e.id.as_str()).collect();
    let which = match none.len() {
        0 => return None,
        n if n == report.equations.len() => "no premise line: every equation".to_string(),
        _ => format!("no premise for {}: each", none.join(", ")),
    };
    Some(format!(
        "premise:     {which} is decided on every scene, ideal and bulk, with no assumption on (s/σ) (state one with `<!-- derivcheck: premise = ideal -->`, or `% derivcheck: premise = ideal` in LaTeX)"
    ))
}

pub fn render(report: &Report) -> String {
    render_with(report, Options::default())
}

pub fn render_with(report: &Report, opts: Options) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "derivcheck: {}, checked numerically", report.document);
    let _ = writeln!(s, "samples:     {}", report.samples);
    let _ = writeln!(s, "conventions: {CONVENTIONS}");
    let _ = writeln!(
        s,
        "residual:    worst |printed − truth| relative to the rounding scale of the terms; holds means ≤ {}\n",
        sci(crate::check::tolerance::tolerance())
    );
    if let Some(line) = no_premise(report) {
        let _ = writeln!(s, "{line}");
    }
    s += &summary_table(report);
    let c = &report.conventions;
    if !c.changes.is_empty() {
        let each: Vec<String> = c
            .changes
            .iter()
            .map(|x| {
                format!(
                    "{} ({} with ∇ at the field point, {} at the particle position)",
                    x.id,
                    x.field_point.word(),
                    x.particle_position.word()
                )
            })
            .collect();
        let _ = writeln!(s, "\nconventions: the reading of ∇ inside sums decides {}", each.join(", "));
        if let Some(reading) = c.all_hold_with() {
            let _ = writeln!(s, "             all of these hold with ∇ at the {reading}");
        }
    }
    if !c.flow_readings.is_empty() {
        let each: Vec<String> = c
            .flow_readings
            .iter()
            .map(|x| {
                let comoving = x.comoving.map(|v| format!("; with d/dτ the comoving D = u^μ ∂_μ: {}", v.word()));
                format!("{} (premise `{}`): {}{}", x.id, x.premise, x.along.word(), comoving.unwrap_or_default())
            })
            .collect();
        let _ = writeln!(
            s,
            "\nconventions: on flows, d/dτ (and a text's d/dt) is the derivative along the flow, ∂_τ + v^i ∂_i; it decides {}",
            each.join(", ")
        );
    }
    // Equations decided under a premise that restricts the scenes: which need it.
    let by = |used: bool| -> Vec<String> {
        report
            .equations
            .iter()
            .filter(|e| match &e.premise_use {
                Some(crate::check::findings::PremiseUse::NotUsed { .. }) => !used,
                Some(crate::check::findings::PremiseUse::Used { .. }) => used,
                _ => false,
            })
            .map(|e| e.id.clone())
            .collect()
    };
    let (not_used, used) = (by(false), by(true));
    if !not_used.is_empty() || !used.is_empty() {
        let list = |v: &[String]| if v.is_empty() { "none".to_string() } else { v.join(", ") };
        let _ = writeln!(
            s,
            "premises:    holding equations decided under a premise, evaluated where it breaks: also hold without it: {}; use it: {}",
            list(&not_used),
            list(&used)
        );
    }
    if report.premises.iter().any(|(name, _)| {
        report.equations.iter().any(|e| e.premise.as_deref() == Some(name) && e.verdict != Verdict::Holds)
    }) {
        let _ = writeln!(s, "\npremises of the equations below:");
        for (name, prose) in &report.premises {
            if report.equations.iter().any(|e| e.premise.as_deref() == Some(name) && e.verdict != Verdict::Holds) {
                let _ = writeln!(s, "  `{name}`: {prose}");
            }
        }
    }
    for e in report.equations.iter().filter(|e| e.verdict != Verdict::Holds) {
        details(&mut s, e, opts);
    }
    let appendix: Vec<_> = report.equations.iter().filter(|e| !e.gamma_profile.is_empty()).collect();
    if !appendix.is_empty() {
        let _ = writeln!(
            s,
            "\nTensor identities, accuracy as γ grows (largest |residual|, absolute; relative to the terms in brackets):"
        );
        let _ = write!(s, "{:<13}", "γ in");
        for b in &appendix[0].gamma_profile {
            let _ = write!(s, " {:>20}", format!("[{}, {})", b.lo, b.hi));
        }
        s.push('\n');
        for e in appendix {
            let _ = write!(s, "{:<13}", e.id);
            for b in &e.gamma_profile {
                let _ = write!(s, " {:>20}", format!("{} ({})", sci(b.max_abs_residual), sci(b.max_rel_residual)));
            }
            s.push('\n');
        }
    }
    s
}
