//! The report as JSON: {"conventions":{..},"equations":[{"id","verdict",..}],..}.

use crate::check::findings::{EquationReport, Report};
use serde_json::{Value, json};

fn equation(e: &EquationReport) -> Value {
    let enters = e.enters.and_then(|k| e.lines.get(k - 1));
    let mut v = json!({
        "id": e.id,
        "numbered": e.numbered,
        "file": e.file,
        "at": {"line": e.at.0, "column": e.at.1},
        "premise": e.premise,
        "verdict": e.verdict.word(),
        "max_rel_residual": e.max_rel_residual,
        "samples": e.samples,
        "line": e.enters,
        "line_latex": enters.map(|l| l.latex.clone()),
        "correction": e.corrections.iter().find(|c| Some(c.line) == e.enters).map(|c| c.latex.clone()),
        "reason": e.reason,
        "claim": e.claim,
        "latex": e.latex,
        "reading": e.reading,
        "lines": e.lines.iter().map(|l| json!({
            "index": l.index, "latex": l.latex, "verdict": if l.holds { "holds" } else if l.checkable { "fails" } else { "not-checkable" },
            "max_rel_residual": l.max_rel_residual, "consistent_with_previous": l.consistent_with_previous,
            "at": l.at.map(|(line, column)| json!({"line": line, "column": column})), "rel_error": l.rel_error, "component": l.component,
        })).collect::<Vec<_>>(),
        "corrections": e.corrections.iter().map(|c| json!({
            "line": c.line, "edits": c.edits, "latex": c.latex, "holds_on_fresh_samples": c.holds_on_fresh_samples,
            "reading": c.reading, "preferred": c.preferred,
        })).collect::<Vec<_>>(),
        "particle_position_gradient": e.particle_gradient.map(|v| v.word()),
        "alternatives": e.alternatives.iter().map(|a| json!({"reading": a.name, "verdict": a.verdict.word(), "max_rel_residual": a.max_rel_residual})).collect::<Vec<_>>(),
        "worst": e.worst.as_ref().map(|w| json!({
            "origin": w.origin, "point": w.point, "rel_residual": w.rel_residual, "particles": w.particles,
            "shrunk_particles": w.shrunk_particles, "shrunk_scene": w.shrunk_toml,
        })),
        "notes": e.notes,
        "premise_use": e.premise_use.as_ref().map(|u| match u {
            crate::check::findings::PremiseUse::NotUsed { samples } => json!({"uses_premise": false, "samples": samples}),
            crate::check::findings::PremiseUse::Used { line, residual, samples } => json!({
                "uses_premise": true, "line": line, "samples": samples,
                "max_rel_residual": if residual.is_nan() { None } else { Some(*residual) },
            }),
            crate::check::findings::PremiseUse::Unknown => json!({"uses_premise": null}),
        }),
        "gamma_profile": e.gamma_profile.iter().map(|b| json!({
            "gamma_from": b.lo, "gamma_to": b.hi, "samples": b.samples, "max_abs_residual": b.max_abs_residual, "max_rel_residual": b.max_rel_residual,
        })).collect::<Vec<_>>(),
    });
    // A LaTeX document's label and row numbers (a Markdown report is as it was).
    if let Some(l) = &e.label {
        v["label"] = json!(l);
    }
    if !e.line_numbers.is_empty() {
        v["line_numbers"] =
            json!(e.line_numbers.iter().map(|(k, n)| (k.to_string(), json!(n))).collect::<serde_json::Map<_, _>>());
    }
    v
}

pub fn render(report: &Report) -> Value {
    let c = &report.conventions;
    json!({
        "conventions": {
            "gradient": "field point: nabla = d/dr at fixed tau",
            "signature": "(+,-,-,-)",
            "coordinates": "Milne (tau, x, y, eta), boost invariant",
            "tolerance": crate::check::tolerance::tolerance(),
            "gradient_reading_changes": c.changes.iter().map(|x| json!({
                "id": x.id, "field_point": x.field_point.word(), "particle_position": x.particle_position.word(),
            })).collect::<Vec<_>>(),
            "all_hold_with": c.all_hold_with(),
            "flow_time_derivative": "d/dtau along the flow: d_tau + v^i d_i",
            "flow_readings": c.flow_readings.iter().map(|x| json!({
                "id": x.id, "premise": x.premise, "along_the_flow": x.along.word(),
                "comoving": x.comoving.map(|v| v.word()),
            })).collect::<Vec<_>>(),
        },
        "samples": report.samples,
        "premises": report.premises.iter().map(|(n, p)| json!({"name": n, "prose": p})).collect::<Vec<_>>(),
        "equations": report.equations.iter().map(equation).collect::<Vec<_>>(),
    })
}
