//! The checkers for a normal's properties (Eq. 307) and its normalization (Eq. 308). The
//! components are the printed right-hand sides, evaluated like any other expression (c_α
//! through its definition); the properties are decided without an assumed answer: n must
//! be orthogonal to every tangent t of the isotherm (t^μ ∂_μT = 0), as n_μ t^μ = 0
//! (covariant) or g_μν n^μ t^ν = 0 (contravariant), and rotating the whole scene about the
//! origin must rotate (n_x, n_y) with it and leave n_τ unchanged.

use super::findings::{Alternative, Correction, EquationReport, LineReport, Verdict, Worst};
use super::program::{Compiled, Program};
use super::samples::SphSample;
use super::shrink::shrink;
use super::tolerance::tolerance;
use crate::eval::{Env, Sample, Val};
use crate::read::{Expr, Kind, Span};
use std::sync::Arc;

/// The fixed angle the rotation test turns every scene by (radians; no symmetry of the
/// axes hides a wrong sign at this angle).
pub const ROTATION_ANGLE: f64 = 2.0;

/// A normal's printed components: (right side, its span, the line number).
pub struct Components<'a> {
    pub rows: Vec<(&'a Expr, Span, usize)>,
}

/// The components of a `normal` claim, matched to the names the notation declares.
pub fn components<'a>(c: &'a Compiled, p: &Program, names: &[String]) -> Result<Components<'a>, String> {
    let squash = |s: &str| s.chars().filter(|c| !c.is_whitespace()).collect::<String>();
    if c.chains.len() != names.len() {
        return Err(format!("{} components printed, the notation names {}", c.chains.len(), names.len()));
    }
    let mut rows = Vec::new();
    for (ch, name) in c.chains.iter().zip(names) {
        let printed = squash(p.source(ch.lhs_span));
        if printed != squash(name) {
            return Err(format!("component `{printed}` where the notation names `{name}`"));
        }
        let [(line, span, Ok(step))] = ch.steps.as_slice() else {
            return Err(format!("component `{printed}`: one readable right side expected"));
        };
        rows.push((&step.expr, *span, *line));
    }
    Ok(Components { rows })
}

/// A sample prepared for the normal's properties.
pub struct NormalSample<'a> {
    pub sample: &'a SphSample,
    pub rotated: Sample,
    pub grad: [f64; 3],
    pub tol: f64,
}

pub fn prepare<'a>(samples: &[&'a SphSample]) -> Vec<NormalSample<'a>> {
    samples
        .iter()
        .filter_map(|s| {
            let grad = s.sample.fields.grads[0];
            let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            if norm == 0.0 || !norm.is_finite() {
                return None;
            }
            let (sn, cs) = ROTATION_ANGLE.sin_cos();
            let q = s.point;
            let rp = [q[0], cs * q[1] - sn * q[2], sn * q[1] + cs * q[2]];
            let rotated = Sample::new(Arc::new(s.scene.rotated(ROTATION_ANGLE)), rp).ok()?;
            // ∇T's relative rounding enters every n·t; it is ≥ 1 (each scale includes
            // |∂_kT|), so it also covers the rounding of n·t itself.
            let rounding: f64 = s.sample.rounding[0].iter().sum();
            Some(NormalSample { sample: s, rotated, grad, tol: tolerance() * rounding / norm })
        })
        .collect()
}

/// The printed normal at a sample, with component signs `signs` applied.
fn normal_at(s: &Sample, p: &Program, comps: &Components, signs: [f64; 3]) -> Option<[f64; 3]> {
    let mut n = [0.0; 3];
    for (k, (e, _, _)) in comps.rows.iter().enumerate() {
        let Ok(Val::S(x)) = Env::new(s, &p.defs, false).eval(e) else { return None };
        n[k] = signs[k] * x.v;
    }
    Some(n)
}

/// Largest residuals in units of each sample's tolerance (`raw`: as plain numbers):
/// (covariant orthogonality, contravariant orthogonality, rotation).
pub fn residuals(ns: &[NormalSample], p: &Program, comps: &Components, signs: [f64; 3], raw: bool) -> (f64, f64, f64) {
    let (mut cov, mut contra, mut rot) = (0.0f64, 0.0f64, 0.0f64);
    let (sn, cs) = ROTATION_ANGLE.sin_cos();
    for s in ns {
        let unit = if raw { 1.0 } else { s.tol };
        let (Some(n), Some(nr)) =
            (normal_at(&s.sample.sample, p, comps, signs), normal_at(&s.rotated, p, comps, signs))
        else {
            continue;
        };
        for t in tangents(s.grad) {
            cov = cov.max((n[0] * t[0] + n[1] * t[1] + n[2] * t[2]).abs() / unit);
            contra = contra.max((n[0] * t[0] - n[1] * t[1] - n[2] * t[2]).abs() / unit);
        }
        let expected = [n[0], cs * n[1] - sn * n[2], sn * n[1] + cs * n[2]];
        let d = (0..3).map(|k| (nr[k] - expected[k]).abs()).fold(0.0, f64::max);
        rot = rot.max(d / (2.0 * unit));
    }
    (cov, contra, rot)
}

/// An orthonormal basis of the isotherm's tangent space {t : t^μ ∂_μT = 0} (Euclidean
/// Gram–Schmidt from the coordinate axes least aligned with ∂T).
pub fn tangents(grad: [f64; 3]) -> [[f64; 3]; 2] {
    let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
    let n = grad.map(|g| g / norm);
    let mut axes = [0, 1, 2];
    axes.sort_by(|a, b| n[*a].abs().total_cmp(&n[*b].abs()));
    let mut out = [[0.0; 3]; 2];
    let mut basis = vec![n];
    for (slot, &axis) in axes[..2].iter().enumerate() {
        let mut t = [0.0; 3];
        t[axis] = 1.0;
        for b in &basis {
            let d = t[0] * b[0] + t[1] * b[1] + t[2] * b[2];
            for k in 0..3 {
                t[k] -= d * b[k];
            }
        }
        let l = t.iter().map(|x| x * x).sum::<f64>().sqrt();
        let t = t.map(|x| x / l);
        out[slot] = t;
        basis.push(t);
    }
    out
}

fn readings(ns: &[NormalSample], p: &Program, comps: &Components, signs: [f64; 3]) -> (bool, bool) {
    let (c, ct, r) = residuals(ns, p, comps, signs, false);
    (c.max(r) <= 1.0, ct.max(r) <= 1.0)
}

/// The printed row with its sign flipped (the smallest splice): a leading minus dropped, a
/// minus put before a single term, a sum of several terms negated whole.
fn flipped_row(p: &Program, span: Span, e: &Expr) -> String {
    let text = p.source(span).trim();
    match &e.kind {
        Kind::Sum(ts) if ts.len() == 1 && ts[0].0 => text.trim_start_matches('-').trim_start().to_string(),
        // Every other sum has several terms (the parser unwraps a lone unsigned one).
        Kind::Sum(_) => format!("-\\left({text}\\right)"),
        _ => format!("-{text}"),
    }
}

pub fn check_normal(
    r: &mut EquationReport,
    c: &Compiled,
    p: &Program,
    names: &[String],
    samples: &[&SphSample],
    fresh: &[&SphSample],
) {
    let comps = match components(c, p, names) {
        Ok(x) => x,
        Err(why) => {
            r.reason = Some(why);
            return;
        }
    };
    let ns = prepare(samples);
    let fresh_ns = prepare(fresh);
    r.samples = ns.len();
    if ns.is_empty() {
        r.reason = Some("no point with a nonzero ∂T".into());
        return;
    }
    let same = [1.0; 3];
    let (cov, contra) = readings(&ns, p, &comps, same);
    let (raw_cov, raw_contra, raw_rot) = residuals(&ns, p, &comps, same, true);
    let worst = raw_cov.max(raw_rot);
    r.max_rel_residual = Some(worst);
    r.verdict = if cov || contra { Verdict::Holds } else { Verdict::Fails };
    r.alternatives.push(Alternative {
        name: "contravariant reading: g_{μν} n^μ t^ν = 0".into(),
        verdict: if contra { Verdict::Holds } else { Verdict::Fails },
        max_rel_residual: raw_contra.max(raw_rot),
    });
    let names_ = ["n_τ", "n_x", "n_y"];
    let mut repairs_printed = None;
    for k in 0..3 {
        let mut signs = same;
        signs[k] = -1.0;
        let (cv, ct) = readings(&ns, p, &comps, signs);
        if !(cv || ct) {
            continue;
        }
        // At most one flip makes the covariant reading hold (two that did would flip
        // components that vanish, and the printed normal would hold already).
        if cv {
            repairs_printed = Some(k);
        }
        let (fc, fct) = readings(&fresh_ns, p, &comps, signs);
        let (e, span, line) = comps.rows[k];
        r.corrections.push(Correction {
            line,
            edits: vec![format!(
                "flip the sign of {} ({} reading holds)",
                names_[k],
                if cv { "covariant n_μ = c ∂_μT" } else { "contravariant n^μ = c g^{μν}∂_νT" }
            )],
            printed: p.source(span).trim().to_string(),
            latex: flipped_row(p, span, e),
            holds_on_fresh_samples: if cv { fc } else { fct },
            reread: false,
            reading: Some(if cv { "covariant" } else { "contravariant" }.into()),
            preferred: cv,
        });
    }
    for (k, (_, span, line)) in comps.rows.iter().enumerate() {
        let lhs = p.source(c.chains[k].lhs_span).trim();
        r.lines.push(LineReport {
            index: *line,
            latex: format!("{lhs} = {}", p.source(*span).trim()),
            side_claim: true,
            holds: r.verdict == Verdict::Holds || repairs_printed != Some(k),
            checkable: true,
            max_rel_residual: if repairs_printed == Some(k) { worst } else { 0.0 },
            consistent_with_previous: None,
            note: None,
            at: None,
            rel_error: None,
            component: None,
        });
    }
    if r.verdict != Verdict::Fails {
        return;
    }
    r.enters = repairs_printed.map(|k| comps.rows[k].2);
    // The worst sample, shrunk while the printed normal is still orthogonal under neither
    // reading (or does not rotate with the scene).
    let worst_sample = ns
        .iter()
        .map(|s| {
            let (a, _, b) = residuals(std::slice::from_ref(s), p, &comps, same, false);
            (s, a.max(b))
        })
        .filter(|(_, x)| *x > 1.0)
        .max_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((w, rel)) = worst_sample {
        let s = w.sample;
        let small = shrink(&s.scene, s.point, true, |scene| {
            let Ok(sample) = Sample::new(Arc::new(scene.clone()), s.point) else { return false };
            let one = SphSample { origin: String::new(), scene: Arc::new(scene.clone()), point: s.point, sample };
            let refs = [&one];
            let prepared = prepare(&refs);
            let (cv, ct) = readings(&prepared, p, &comps, same);
            !prepared.is_empty() && !(cv || ct)
        });
        r.worst = Some(Worst {
            origin: s.origin.clone(),
            point: s.point,
            rel_residual: rel * w.tol,
            particles: s.scene.particles.len(),
            shrunk_particles: small.particles.len(),
            shrunk_toml: small.to_toml(),
            flow: None,
        });
    }
    r.notes.push(format!(
        "the printed normal is orthogonal to the isotherm under neither reading, and rotating the scene by {ROTATION_ANGLE} rad does not rotate (n_x, n_y) with it"
    ));
}

pub fn check_normalization(
    r: &mut EquationReport,
    p: &Program,
    of: &Compiled,
    names: &[String],
    samples: &[&SphSample],
) {
    let comps = match components(of, p, names) {
        Ok(x) => x,
        Err(why) => {
            r.reason = Some(format!("the normal of Eq. {} is unreadable: {why}", of.id));
            return;
        }
    };
    let ns = prepare(samples);
    r.samples = ns.len();
    let (mut euclid, mut minkowski) = (0.0f64, 0.0f64);
    for s in &ns {
        let Some(n) = normal_at(&s.sample.sample, p, &comps, [1.0; 3]) else { continue };
        let e2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        euclid = euclid.max((e2 - 1.0).abs() / tolerance());
        minkowski = minkowski.max(((n[0] * n[0] - n[1] * n[1] - n[2] * n[2]).abs() - 1.0).abs());
    }
    r.max_rel_residual = Some(euclid * tolerance());
    r.verdict = if euclid <= 1.0 { Verdict::Holds } else { Verdict::Fails };
    r.lines.push(LineReport {
        index: 1,
        latex: r"\sum_\mu n_\mu^2 = 1".into(),
        side_claim: false,
        holds: euclid <= 1.0,
        checkable: true,
        max_rel_residual: euclid * tolerance(),
        consistent_with_previous: None,
        note: None,
        at: None,
        rel_error: None,
        component: None,
    });
    if r.verdict == Verdict::Fails {
        r.enters = Some(1);
    }
    r.notes.push(format!(
        "Euclidean normalization: the Minkowski square |g^{{μν}} n_μ n_ν| of the printed vector differs from 1 by up to {minkowski:.2e} on these samples; a covariant unit normal divides by sqrt(|(∂τT)² − |∇T|²|) instead"
    ));
}

/// The normal as printed in the first of `ps` that declares one (the first equation the
/// notation declares a normal), evaluated at one point of a scene: its id and components.
pub fn printed_normal_of(
    ps: &[Program],
    scene: &crate::model::Scene,
    point: [f64; 3],
) -> Result<(String, [f64; 3]), String> {
    let p = ps
        .iter()
        .find(|p| p.equations.iter().any(|c| matches!(c.kind, super::program::ClaimKind::Normal { .. })))
        .ok_or("no document of the run declares a normal")?;
    let id =
        p.equations.iter().find(|c| matches!(c.kind, super::program::ClaimKind::Normal { .. })).map(|c| c.id.clone());
    printed_normal(p, scene, point).map(|n| (id.unwrap_or_default(), n))
}

/// A program's normal as printed, evaluated at one point of a scene: the first equation
/// declared a normal, its components in order.
pub fn printed_normal(p: &Program, scene: &crate::model::Scene, point: [f64; 3]) -> Result<[f64; 3], String> {
    let (c, names) = p
        .equations
        .iter()
        .find_map(|c| match &c.kind {
            super::program::ClaimKind::Normal { components } => Some((c, components)),
            _ => None,
        })
        .ok_or("the document declares no normal")?;
    let comps = components(c, p, names)?;
    let s = Sample::new(Arc::new(scene.clone()), point).map_err(|e| e.to_string())?;
    let n = normal_at(&s, p, &comps, [1.0; 3]).ok_or("a component is undefined here (|dT| = 0?)")?;
    if n.iter().all(|x| x.is_finite()) { Ok(n) } else { Err("a component is not finite (|dT| = 0)".into()) }
}
