//! The human-readable report: one line per equation, then the details of each failure.

use super::sci;
use crate::check::verify::{EquationReport, Report, Verdict};
use std::fmt::Write;

const CONVENTIONS: &str = "∇ = ∂/∂r at fixed τ (field point); signature (+,−,−,−); Milne coordinates (τ, x, y, η)";

pub fn summary_table(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{:<13} {:<14} {:>10}  {}", "equation", "verdict", "residual", "where");
    for e in &report.equations {
        // A line that fails by its shapes (a scalar dotted into a vector) has no residual.
        let by_shape =
            e.enters.and_then(|k| e.lines.iter().find(|l| l.index == k)).is_some_and(|l| l.max_rel_residual.is_nan());
        let residual = if by_shape { "shape".into() } else { e.max_rel_residual.map_or("-".into(), sci) };
        let place = match (e.verdict, e.enters) {
            (Verdict::Fails, Some(k)) => format!("line {k}"),
            (Verdict::NotCheckable, _) => "see reason".into(),
            _ => String::new(),
        };
        let id = if e.numbered { e.id.to_string() } else { format!("  {}", e.id) };
        let _ = writeln!(s, "{:<13} {:<14} {:>10}  {}", id, e.verdict.word(), residual, place);
    }
    s
}

fn details(s: &mut String, e: &EquationReport) {
    let _ = writeln!(s, "\nEq. {} {}: {}", e.id, e.verdict.word(), e.claim);
    let _ = writeln!(s, "  printed:   {}", e.latex);
    match e.verdict {
        Verdict::NotCheckable => {
            let _ = writeln!(s, "  reason:    {}", e.reason.as_deref().unwrap_or(""));
            return;
        }
        Verdict::Holds => {}
        Verdict::Fails => {
            let _ = writeln!(s, "  reading:   {}", e.reading);
        }
    }
    for l in &e.lines {
        let chain = match l.consistent_with_previous {
            Some(true) => ", follows from the line before",
            Some(false) => ", does not follow from the line before",
            None => "",
        };
        let status = if !l.checkable {
            "not checkable"
        } else if l.holds {
            "holds"
        } else {
            "FAILS"
        };
        let residual = if l.max_rel_residual.is_nan() { "-".to_string() } else { sci(l.max_rel_residual) };
        let _ = writeln!(s, "  line {}: {status} (worst residual {residual}{chain}): {}", l.index, l.latex);
        if let Some(n) = &l.note {
            let _ = writeln!(s, "      {n}");
        }
    }
    if let Some(k) = e.enters {
        let _ = writeln!(s, "  the error enters at line {k}");
    }
    for c in &e.corrections {
        let _ = writeln!(
            s,
            "  proposed correction of line {} ({}): {}\n      - {}\n      + {}",
            c.line,
            if c.holds_on_fresh_samples { "holds on fresh scenes" } else { "does NOT hold on fresh scenes" },
            c.edits.join("; "),
            c.printed,
            c.latex
        );
    }
    if e.corrections.is_empty() && e.verdict == Verdict::Fails {
        let _ = writeln!(s, "  no single edit or pair of edits of the printed form makes it hold");
    }
    if let Some(pg) = e.particle_gradient {
        let _ = writeln!(s, "  with ∇W read as ∂/∂r_i (particle position): {}", pg.word());
    }
    for a in &e.alternatives {
        let _ = writeln!(
            s,
            "  other reading, {}: {} (worst residual {})",
            a.name,
            a.verdict.word(),
            sci(a.max_rel_residual)
        );
    }
    for n in &e.notes {
        let _ = writeln!(s, "  note: {n}");
    }
    if let Some(w) = &e.worst {
        let _ = writeln!(
            s,
            "  worst sample: {}, point (tau, x, y) = ({}, {}, {}), residual {}; shrunk from {} to {} particle(s):",
            w.origin,
            w.point[0],
            w.point[1],
            w.point[2],
            sci(w.rel_residual),
            w.particles,
            w.shrunk_particles
        );
        for l in w.shrunk_toml.lines() {
            let _ = writeln!(s, "      {l}");
        }
    }
}

pub fn render(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "derivcheck: {}, checked numerically", report.document);
    let _ = writeln!(s, "samples:     {}", report.samples);
    let _ = writeln!(s, "conventions: {CONVENTIONS}");
    let _ = writeln!(
        s,
        "residual:    worst |printed − truth| relative to the rounding scale of the terms; holds means ≤ {}\n",
        sci(crate::check::lines::tolerance())
    );
    s += &summary_table(report);
    let c = &report.conventions;
    let _ = writeln!(s, "\nconventions: with ∇W at the field point, fails: {}", c.field_point_fails.join(", "));
    let _ =
        writeln!(s, "             with ∇W at the particle position, fails: {}", c.particle_position_fails.join(", "));
    let _ = writeln!(
        s,
        "             {}",
        match c.consistent {
            Some(name) => format!("the whole document is consistent with ∇ at the {name}"),
            None => "no single gradient convention makes the whole document consistent".into(),
        }
    );
    for e in report.equations.iter().filter(|e| e.verdict != Verdict::Holds) {
        details(&mut s, e);
    }
    let appendix: Vec<_> = report.equations.iter().filter(|e| !e.gamma_profile.is_empty()).collect();
    if !appendix.is_empty() {
        let _ = writeln!(
            s,
            "\nAppendix A, accuracy as γ grows (largest |residual|, absolute; relative to the terms in brackets):"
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
