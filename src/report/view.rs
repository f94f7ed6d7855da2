//! The one intermediate form the text report and the Markdown records are rendered from:
//! each equation's verdict as rows (its lines, its corrections) and sentences (where the
//! error enters, the other readings, the evidence). A renderer only lays them out.

use super::sci;
use crate::check::findings::{EquationReport, Verdict};

pub struct LineView {
    pub index: usize,
    /// `holds`, `fails` or `not checkable`.
    pub status: &'static str,
    /// `-` where no residual was formed.
    pub residual: String,
    /// Against the line before: `follows`, `does not follow`, or None (first of a chain).
    pub chain: Option<&'static str>,
    pub latex: String,
    pub note: Option<String>,
    /// The printed side's error at the worst sample, in words ("off by 3.2% of the truth").
    pub error: Option<String>,
}

pub struct CorrectionView {
    pub line: usize,
    pub edits: String,
    /// `holds on fresh scenes` or `does NOT hold on fresh scenes`.
    pub fresh: &'static str,
    pub printed: String,
    pub latex: String,
    /// For alternatives (apply one): the reading this one makes hold, and whether the
    /// notation prefers it.
    pub reading: Option<String>,
    pub preferred: bool,
}

pub struct WorstView {
    /// One sentence: where, how bad, how far it shrank.
    pub sentence: String,
    pub scene_toml: String,
}

pub struct EquationView {
    pub title: String,
    pub verdict: &'static str,
    pub claim: String,
    pub printed: String,
    pub reading: String,
    /// Why it is not checkable.
    pub reason: Option<String>,
    /// `fails on N samples (worst relative residual R)`.
    pub summary: Option<String>,
    pub lines: Vec<LineView>,
    pub corrections: Vec<CorrectionView>,
    /// Sentences: where the error enters, the other readings, the notes.
    pub facts: Vec<String>,
    pub worst: Option<WorstView>,
    /// (γ range, samples, largest absolute residual, relative) rows for Appendix A.
    pub gamma_profile: Vec<(String, usize, String, String)>,
}

/// "line K", with the number LaTeX prints on its row where it has one: "line 2 (eq. 5)".
pub fn line_name(e: &EquationReport, k: usize) -> String {
    match e.line_numbers.get(&k) {
        Some(n) => format!("line {k} (eq. {n})"),
        None => format!("line {k}"),
    }
}

pub fn residual(x: f64) -> String {
    if x.is_nan() { "-".into() } else { sci(x) }
}

pub fn equation(e: &EquationReport) -> EquationView {
    let mut title = if e.numbered { format!("Eq. {}", e.id) } else { format!("Identity `{}`", e.id) };
    if let Some(l) = &e.label {
        title += &format!(" (\\label{{{l}}})");
    }
    let lines = e
        .lines
        .iter()
        .map(|l| LineView {
            index: l.index,
            status: if !l.checkable {
                "not checkable"
            } else if l.holds {
                "holds"
            } else {
                "fails"
            },
            residual: residual(l.max_rel_residual),
            chain: l.consistent_with_previous.map(|c| if c { "follows" } else { "does not follow" }),
            latex: l.latex.clone(),
            note: l.note.clone(),
            error: l.rel_error.map(|x| {
                let at = l.component.as_ref().map(|c| format!(", worst at the component {c}")).unwrap_or_default();
                format!("the printed side is off by {} at the worst sample{at}", super::ci::percent(x))
            }),
        })
        .collect();
    let corrections = e
        .corrections
        .iter()
        .map(|c| CorrectionView {
            line: c.line,
            edits: c.edits.join("; "),
            fresh: if c.holds_on_fresh_samples { "holds on fresh scenes" } else { "does NOT hold on fresh scenes" },
            printed: c.printed.clone(),
            latex: c.latex.clone(),
            reading: c.reading.clone(),
            preferred: c.preferred,
        })
        .collect();
    let mut facts = Vec::new();
    if let Some(k) = e.enters {
        facts.push(format!("the error enters at {}", line_name(e, k)));
    }
    if e.corrections.is_empty() && e.verdict == Verdict::Fails {
        // Only printed steps are searched (check::chain): say so where a side claim fails.
        let failing_step = e.lines.iter().any(|l| l.checkable && !l.holds && !l.side_claim);
        facts.push(if failing_step {
            "no single edit or pair of edits of the printed form makes it hold".into()
        } else {
            "a failing side claim (\\underbrace) is reported, not corrected: its edits would rewrite the step it sits in".into()
        });
    }
    if let Some(pg) = e.particle_gradient {
        facts.push(format!("with ∇ inside the sums read as ∂/∂r_i (particle position): {}", pg.word()));
    }
    for a in &e.alternatives {
        facts.push(format!(
            "other reading, {}: {} (worst residual {})",
            a.name,
            a.verdict.word(),
            residual(a.max_rel_residual)
        ));
    }
    if let Some(u) = &e.premise_use {
        facts.push(premise_use(u));
    }
    facts.extend(e.notes.iter().map(|n| format!("note: {n}")));
    let worst = e.worst.as_ref().map(|w| WorstView {
        sentence: if let Some(flow) = &w.flow {
            format!("worst sample: {}, {flow}, residual {}", w.origin, sci(w.rel_residual))
        } else {
            format!(
            "worst sample: {}, point (tau, x, y) = ({}, {}, {}), residual {}; shrunk from {} to {} particle(s), it still fails",
            w.origin,
            w.point[0],
            w.point[1],
            w.point[2],
            sci(w.rel_residual),
            w.particles,
            w.shrunk_particles
        )
        },
        scene_toml: w.shrunk_toml.clone(),
    });
    let summary = (e.verdict != Verdict::NotCheckable).then(|| {
        format!(
            "{} on {} samples (worst relative residual {})",
            e.verdict.word(),
            e.samples,
            e.max_rel_residual.map_or("-".into(), residual)
        )
    });
    EquationView {
        title,
        verdict: e.verdict.word(),
        claim: e.claim.clone(),
        printed: as_shown(&e.latex),
        reading: e.reading.clone(),
        reason: e.reason.clone().filter(|_| e.verdict == Verdict::NotCheckable),
        summary,
        lines,
        corrections,
        facts,
        worst,
        gamma_profile: e
            .gamma_profile
            .iter()
            .map(|b| (format!("[{}, {})", b.lo, b.hi), b.samples, sci(b.max_abs_residual), sci(b.max_rel_residual)))
            .collect(),
    }
}

/// A display as the report shows it: the printed mathematics, without the `\label{…}` that
/// only names it (the summary gives the label) and without the blank lines around it.
pub fn as_shown(latex: &str) -> String {
    let mut out = String::with_capacity(latex.len());
    let mut rest = latex;
    while let Some(k) = rest.find("\\label{") {
        out.push_str(&rest[..k]);
        let after = &rest[k + 7..];
        let mut depth = 1;
        let close = after.char_indices().find_map(|(i, c)| {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                _ => {}
            }
            (depth == 0).then_some(i)
        });
        match close {
            Some(i) => rest = &after[i + 1..],
            // An unclosed label is shown as printed (the reader has refused it already).
            None => {
                out.push_str(&rest[k..]);
                rest = "";
            }
        }
    }
    out.push_str(rest);
    out.trim().to_string()
}

/// Whether an equation decided under its premise needs it, in words.
pub fn premise_use(u: &crate::check::findings::PremiseUse) -> String {
    use crate::check::findings::PremiseUse;
    match u {
        PremiseUse::NotUsed { samples } => {
            format!("also holds without its premise (on the {samples} samples that break it)")
        }
        PremiseUse::Used { line, residual, samples } => format!(
            "uses its premise: on the {samples} samples that break it, line {line} fails (worst residual {})",
            residual_or_shape(*residual)
        ),
        PremiseUse::Unknown => {
            "whether it uses its premise is unknown: it cannot be evaluated where the premise breaks".into()
        }
    }
}

fn residual_or_shape(x: f64) -> String {
    if x.is_nan() { "shape".into() } else { sci(x) }
}
