//! The checker for a chain of equal expressions: each printed step against the chain's
//! left-hand side (the truth, evaluated on the same dual point) and against the step
//! before; where the error enters; the edits that repair a failing step, printed as the
//! printed LaTeX with the smallest splice and re-checked, as re-read from that text, on
//! fresh samples; the worst sample shrunk to a minimal scene.

use super::edits::{self, Edit};
use super::findings::{Correction, EquationReport, PremiseUse, Verdict, Worst};
use super::program::{Compiled, Program, has_gradient_in_sum};
use super::samples::SphSample;
use super::shrink::shrink_keeping;
use super::steps::{self, Outcome, Step};
use super::tolerance::{tolerance, within_tolerance};
use crate::eval::num::relative_residual;
use crate::eval::{Env, EvalError, Num, Sample, Val, derivative_depth};
use crate::read::{Expr, Kind};
use rayon::prelude::*;

/// Both sides at one sample, carried to the same derivative order (the deeper side's), a
/// bare 0 read as the zero of the other side's shape (∇σ* = 0 is the zero vector,
/// D_μ g^{μν} = 0 the zero vector of index ν).
fn sides(s: &Sample, p: &Program, lhs: &Expr, rhs: &Expr, pg: bool) -> Result<(Val, Val), EvalError> {
    let depth = derivative_depth(lhs, &p.defs).max(derivative_depth(rhs, &p.defs));
    let order = depth.min(crate::eval::num::MAX_ORDER as usize) as u8;
    let truth = Env::new(s, &p.defs, pg).at_order(order).eval(lhs)?;
    let value = Env::new(s, &p.defs, pg).at_order(order).eval(rhs)?;
    let zero_like = |e: &Expr, other: &Val| match (&e.kind, other) {
        (Kind::Num(x), Val::V(_)) if *x == 0.0 => Some(Val::V([Num::constant(0.0); 2])),
        // Only 0 reaches here against a tensor: any other number is refused just below.
        (Kind::Num(_), Val::T(t)) => Some(Val::T(t.map(|_| Num::constant(0.0)))),
        _ => None,
    };
    // A number other than 0 is no tensor with free indices: the equation is ill-formed.
    for (e, other) in [(lhs, &value), (rhs, &truth)] {
        if let (Kind::Num(x), Val::T(t)) = (&e.kind, other) {
            if *x != 0.0 {
                return Err(EvalError::Unsupported {
                    span: e.span,
                    message: format!(
                        "ill-formed index notation: the number {} set equal to a tensor with free indices {{{}}} (only 0 is the zero tensor of any indices)",
                        crate::read::expr::format_num(*x),
                        crate::eval::index::index_set(&t.idx).join(" ")
                    ),
                });
            }
        }
    }
    let truth = zero_like(lhs, &value).unwrap_or(truth);
    let value = zero_like(rhs, &truth).unwrap_or(value);
    Ok((truth, value))
}

/// |rhs − lhs| relative to both scales at one sample.
pub fn residual_at(s: &Sample, p: &Program, lhs: &Expr, rhs: &Expr, pg: bool) -> Result<f64, EvalError> {
    let (truth, value) = sides(s, p, lhs, rhs, pg)?;
    // The two sides of index notation carry the same free indices; a scalar set equal to a
    // 2-vector is a wrong formula (its shape), but free indices that differ break the notation.
    let free = |v: &Val| match v {
        Val::T(t) => Some(crate::eval::index::index_set(&t.idx)),
        Val::S(_) => Some(Vec::new()),
        Val::V(_) => None,
    };
    if let (Some(a), Some(b)) = (free(&truth), free(&value)) {
        if a != b {
            return Err(EvalError::Unsupported {
                span: rhs.span,
                message: format!(
                    "ill-formed index notation: the sides' free indices differ: {{{}}} on the left, {{{}}} on the right",
                    a.join(" "),
                    b.join(" ")
                ),
            });
        }
    }
    relative_residual(&truth, &value).map_err(|m| EvalError::Shape { span: rhs.span, message: m })
}

/// Over every sample (`stop_early`: at the first failing one).
pub fn outcome(samples: &[&SphSample], p: &Program, lhs: &Expr, rhs: &Expr, pg: bool, stop_early: bool) -> Outcome {
    steps::fold(
        samples.iter().map(|s| residual_at(&s.sample, p, lhs, rhs, pg).map_err(|e| located(e, p, lhs, rhs))),
        stop_early,
    )
}

/// An evaluation error about a construct of the printed line, with its line and column in
/// the document (an edited tree's spans are not the document's: left as it is).
fn located(e: EvalError, p: &Program, lhs: &Expr, rhs: &Expr) -> EvalError {
    let printed = |at: crate::read::Span| {
        at != crate::read::Span::default()
            && [lhs.span, rhs.span]
                .iter()
                .any(|side| side.start <= at.start && at.end <= side.end && side.end <= p.doc.text.len())
    };
    let place = |at: crate::read::Span| format!(" ({})", p.doc.map.where_is(at.start));
    match e {
        EvalError::Shape { span, message } if printed(span) => {
            EvalError::Shape { span, message: message + &place(span) }
        }
        EvalError::Unsupported { span, message } if printed(span) => {
            EvalError::Unsupported { span, message: message + &place(span) }
        }
        other => other,
    }
}

fn holds_on(samples: &[&SphSample], p: &Program, lhs: &Expr, rhs: &Expr, pg: bool) -> bool {
    outcome(samples, p, lhs, rhs, pg, true).holds()
}

type Line<'a> = Step<'a>;

pub const COMOVING_READING: &str = "d/dτ read as the comoving D = u^μ ∂_μ = γ d/dτ (the fluid's proper time)";

/// d/dτ on a flow read as the comoving D = u^μ ∂_μ (γ d/dτ, the derivative in the fluid's
/// proper time), where the notation names that reading beside the first (a text's d/dt, Eq.
/// 324): every line evaluated so, on the same flows.
fn comoving_alternative(lines: &[Line], p: &Program, samples: &[&SphSample]) -> Option<super::findings::Alternative> {
    if p.notation.flow.alternative.as_deref() != Some("comoving") || !samples.iter().all(|s| s.sample.flow.is_some()) {
        return None;
    }
    let read: Vec<(Expr, Expr)> = lines.iter().map(|l| (comoving(l.lhs), comoving(l.rhs))).collect();
    if read.iter().zip(lines).all(|((a, b), l)| a == l.lhs && b == l.rhs) {
        return None;
    }
    let outcomes: Vec<Outcome> = read.iter().map(|(a, b)| outcome(samples, p, a, b, false, false)).collect();
    let worst = outcomes.iter().filter_map(Outcome::residual).fold(0.0f64, f64::max);
    Some(super::findings::Alternative {
        name: COMOVING_READING.into(),
        verdict: if outcomes.iter().all(Outcome::holds) { Verdict::Holds } else { Verdict::Fails },
        max_rel_residual: worst,
    })
}

/// The tree with each d/dτ (a total derivative in τ) replaced by D = u^μ ∂_μ.
fn comoving(e: &Expr) -> Expr {
    let mut e = e.clone();
    if let Kind::Deriv { wrt: 0, of, total: true } = &e.kind {
        e.kind = Kind::Comoving { of: of.clone(), op: "D".into() };
    }
    for c in e.children_mut() {
        *c = comoving(c);
    }
    e
}

pub fn check(
    r: &mut EquationReport,
    c: &Compiled,
    p: &Program,
    samples: &[&SphSample],
    fresh: &[&SphSample],
    bulk_scenes: bool,
) {
    r.samples = samples.len();
    if samples.is_empty() {
        r.reason = Some(match &c.premise {
            Some(name) => format!("no point where the fields are defined keeps the premise `{name}`"),
            None => "no point where the fields are defined".into(),
        });
        return;
    }
    let (lines, unreadable) = steps::collect(c, p);
    let mut worst_all = 0.0f64;
    let mut outcomes = Vec::new();
    for l in &lines {
        let o = outcome(samples, p, l.lhs, l.rhs, false, false);
        let consistent = l.previous.map(|prev| {
            samples.iter().all(|s| residual_at(&s.sample, p, prev, l.rhs, false).is_ok_and(within_tolerance))
        });
        if let Some(x) = o.residual() {
            worst_all = worst_all.max(x);
        }
        let mut line = steps::line_report(l, &o, consistent);
        if let Outcome::Residual(_, at) = &o {
            if !o.holds() {
                line.rel_error = relative_error(&samples[*at].sample, p, l.lhs, l.rhs);
                line.component = worst_component_at(&samples[*at].sample, p, l.lhs, l.rhs);
            }
        }
        r.lines.push(line);
        outcomes.push(o);
    }
    r.max_rel_residual = outcomes.iter().any(|o| matches!(o, Outcome::Residual(..))).then_some(worst_all);
    steps::finish(r, unreadable);
    if lines.iter().any(|l| has_gradient_in_sum(l.rhs) || has_gradient_in_sum(l.lhs)) {
        let all_hold = lines.iter().all(|l| holds_on(samples, p, l.lhs, l.rhs, true));
        r.particle_gradient = Some(if all_hold { Verdict::Holds } else { Verdict::Fails });
    }
    if let Some(alt) = comoving_alternative(&lines, p, samples) {
        r.alternatives.push(alt);
    }
    if r.verdict != Verdict::Fails {
        return;
    }
    for (l, o) in lines.iter().zip(&outcomes) {
        if !needs_correction(l, o) {
            continue;
        }
        let readable = search(l, p, samples).into_iter().filter_map(|edits| correction(l, p, c, &edits, fresh));
        r.corrections.extend(readable.take(4));
    }
    // A side claim shares its step's line number: the failing one of them.
    let entering = lines.iter().zip(&outcomes).find(|(l, o)| Some(l.index) == r.enters && !o.holds());
    if let Some((l, Outcome::Residual(rel, at))) = entering {
        let s = samples[*at];
        if let Some(f) = &s.sample.flow {
            r.worst = Some(Worst {
                origin: s.origin.clone(),
                point: s.point,
                rel_residual: *rel,
                particles: 0,
                shrunk_particles: 0,
                shrunk_toml: String::new(),
                flow: Some(f.flow.describe()),
            });
            return;
        }
        let point = s.point;
        // An equation about every particle keeps its particles (and its point at the first).
        let assignment = &s.sample.assignment;
        let keep: Vec<usize> = assignment.iter().map(|(_, i)| *i).collect();
        let small = shrink_keeping(&s.scene, &keep, bulk_scenes, |scene, kept| {
            let scene = std::sync::Arc::new(scene.clone());
            let sample = if kept.is_empty() {
                Sample::new(scene, point)
            } else {
                let moved = assignment.iter().zip(kept).map(|((var, _), &i)| (*var, i)).collect();
                Sample::at_particle_of(scene, point[0], moved)
            };
            sample.is_ok_and(|smp| residual_at(&smp, p, l.lhs, l.rhs, false).is_ok_and(|x| x > tolerance()))
        })
        .0;
        r.worst = Some(Worst {
            origin: s.origin.clone(),
            point,
            rel_residual: *rel,
            particles: s.scene.particles.len(),
            shrunk_particles: small.particles.len(),
            shrunk_toml: small.to_toml(),
            flow: None,
        });
    }
}

/// A printed step that fails is searched for corrections; a side claim is reported, not
/// corrected (its edits would rewrite the printed step it sits in). Searching a line that
/// holds or cannot be evaluated finds nothing new: skipping it only saves time.
fn needs_correction(l: &Line, o: &Outcome) -> bool {
    !l.side_claim && !o.holds() && !matches!(o, Outcome::Unsupported(_))
}

/// Edit sets under which the line holds: single edits first, pairs only where none works.
fn search(l: &Line, p: &Program, samples: &[&SphSample]) -> Vec<Vec<Edit>> {
    let singles = edits::candidates(l.rhs, &p.doc.text, &p.notation);
    // An edit that turns the line into its left side restates the claim: it holds, and says
    // nothing about where the step went wrong.
    let works = |set: &[Edit]| {
        let (e, pg) = edits::apply(l.rhs, set);
        !restates(&e, l.lhs) && holds_on(samples, p, l.lhs, &e, pg)
    };
    let found: Vec<Vec<Edit>> =
        singles.par_iter().filter(|e| works(std::slice::from_ref(e))).map(|e| vec![e.clone()]).collect();
    if !found.is_empty() {
        return found;
    }
    let pairs: Vec<(usize, usize)> =
        (0..singles.len()).flat_map(|a| (a + 1..singles.len()).map(move |b| (a, b))).collect();
    pairs
        .par_iter()
        .filter(|(a, b)| !edits::conflicting(&singles[*a], &singles[*b]))
        .map(|(a, b)| vec![singles[*a].clone(), singles[*b].clone()])
        .filter(|set| works(set))
        .collect()
}

/// Whether `e` is `lhs` written again: the same tree once sums and products are taken as such
/// (in any order, factors of 1 left out, a factor over itself cancelled) and D_μ of an
/// expression without indices read as ∂_μ (the same operator there).
pub fn restates(e: &Expr, lhs: &Expr) -> bool {
    normal_form(e).same_tree(&normal_form(lhs))
}

fn normal_form(e: &Expr) -> Expr {
    let mut out = e.clone();
    for c in out.children_mut() {
        *c = normal_form(c);
    }
    match out.kind {
        Kind::Prod(_) | Kind::Frac(..) => {
            let (mut num, mut den) = (Vec::new(), Vec::new());
            factors_of(&out, false, &mut num, &mut den);
            let mut kept = Vec::new();
            for n in num {
                match den.iter().position(|d: &Expr| d.same_tree(&n)) {
                    Some(k) => {
                        den.remove(k);
                    }
                    None => kept.push(n),
                }
            }
            let product = |mut fs: Vec<Expr>, span| {
                fs.sort_by_key(|f| f.canonical());
                match fs.len() {
                    0 => Expr::new(Kind::Num(1.0), span),
                    1 => fs.remove(0),
                    _ => Expr::new(Kind::Prod(fs), span),
                }
            };
            let span = out.span;
            let top = product(kept, span);
            if den.is_empty() { top } else { Expr::new(Kind::Frac(Box::new(top), Box::new(product(den, span))), span) }
        }
        // A sum of one positive term is that term (a sign flipped back: −(−X) is X).
        Kind::Sum(ref mut ts) if ts.len() == 1 && !ts[0].0 => ts.remove(0).1,
        Kind::Sum(ref mut ts) => {
            ts.sort_by_key(|(neg, t)| (*neg, t.canonical()));
            out
        }
        Kind::Covariant { ref of, ref index, .. } if !has_indices(of) => {
            Expr::new(Kind::Partial { of: of.clone(), index: index.clone() }, out.span)
        }
        _ => out,
    }
}

/// The factors of a product or quotient, numerator and denominator, without factors of 1.
fn factors_of(e: &Expr, below: bool, num: &mut Vec<Expr>, den: &mut Vec<Expr>) {
    match &e.kind {
        Kind::Prod(fs) => fs.iter().for_each(|f| factors_of(f, below, num, den)),
        Kind::Frac(a, b) => {
            factors_of(a, below, num, den);
            factors_of(b, !below, num, den);
        }
        Kind::Num(x) if *x == 1.0 => {}
        _ => (if below { den } else { num }).push(e.clone()),
    }
}

/// Whether an expression carries an index anywhere (so D_μ of it may differ from ∂_μ).
fn has_indices(e: &Expr) -> bool {
    let mut found = false;
    e.walk(&mut |n| {
        found |= match &n.kind {
            Kind::Partial { .. } | Kind::Covariant { .. } | Kind::Tensor { .. } | Kind::IndexSum { .. } => true,
            Kind::Def { indices, .. } => !indices.is_empty(),
            _ => false,
        }
    });
    found
}

/// The correction as printed text, re-read through the notation and re-checked on fresh
/// samples (so what is proposed is what was checked).
fn correction(l: &Line, p: &Program, c: &Compiled, set: &[Edit], fresh: &[&SphSample]) -> Option<Correction> {
    let text = &p.doc.text;
    let latex = edits::splice(l.rhs, l.span, text, set);
    let pg = set.contains(&Edit::ParticleGradient);
    // What is proposed must read: an edit of a tree that has no printed form (one operator of
    // the two `\Box` stands for) is not a correction anyone could write down.
    let checked = reread(&latex, p, c)?;
    let holds_fresh = holds_on(fresh, p, l.lhs, &checked, pg);
    Some(Correction {
        line: l.index,
        edits: set.iter().map(|e| edits::describe(l.rhs, text, e)).collect(),
        printed: text[l.span.start..l.span.end].trim().to_string(),
        latex: latex.trim().to_string()
            + if pg { r" \quad (\nabla \equiv \partial/\partial \mathbf{r}_i)" } else { "" },
        holds_on_fresh_samples: holds_fresh,
        reread: true,
        reading: None,
        preferred: true,
    })
}

/// The corrected text read again with the notation, in the line's equation context.
pub fn reread(latex: &str, p: &Program, c: &Compiled) -> Option<Expr> {
    let toks = crate::read::lex::lex(latex, 0).ok()?;
    let premise = c.premise.as_ref().and_then(|n| p.notation.premises.get(n));
    // With the document's symbols as the line sees them (a symbol the text defined above).
    let cx =
        crate::read::parse::Context { nt: &p.notation, premise, point: &c.point, syms: &p.symbols, at: c.position };
    crate::read::parse::parse_side_in(&toks, latex, &cx).ok().map(|(e, _)| e)
}

/// Whether the equation's lines also hold on `broken`, samples that break its premise: the
/// first line that fails there (in line order) and its worst residual.
pub fn premise_use(c: &Compiled, p: &Program, broken: &[&SphSample]) -> PremiseUse {
    let (lines, unreadable) = steps::collect(c, p);
    // A line that does not read without what the premise sets (a free index it fixed) has no
    // verdict there.
    if !unreadable.is_empty() {
        return PremiseUse::Unknown;
    }
    let mut order: Vec<&Line> = lines.iter().collect();
    order.sort_by_key(|l| l.index);
    for l in order {
        match outcome(broken, p, l.lhs, l.rhs, false, false) {
            o if o.holds() => {}
            Outcome::Residual(x, _) => return PremiseUse::Used { line: l.index, residual: x, samples: broken.len() },
            Outcome::Shape(_) => return PremiseUse::Used { line: l.index, residual: f64::NAN, samples: broken.len() },
            Outcome::Unsupported(_) => return PremiseUse::Unknown,
        }
    }
    PremiseUse::NotUsed { samples: broken.len() }
}

/// |printed − truth| over the truth's size (its largest component) at one sample: what a
/// residual means for the quantity. None where the truth is 0 there, or not evaluable.
pub fn relative_error(s: &Sample, p: &Program, lhs: &Expr, rhs: &Expr) -> Option<f64> {
    let (truth, value) = sides(s, p, lhs, rhs, false).ok()?;
    let (t, v) = (truth.components(), value.components());
    if t.len() != v.len() {
        return None;
    }
    let size = t.iter().fold(0.0f64, |m, x| m.max(x.v.abs()));
    let diff = t.iter().zip(&v).fold(0.0f64, |m, (a, b)| m.max((a.v - b.v).abs()));
    // A truth that is zero to its rounding has no size to measure an error against.
    let rounding = t.iter().fold(0.0f64, |m, x| m.max(x.sv));
    (size > tolerance() * rounding).then_some(diff / size)
}

/// The component of an equation with free indices where the printed side is worst at one
/// sample, named by its coordinates ("μ = τ, ν = η").
pub fn worst_component_at(s: &Sample, p: &Program, lhs: &Expr, rhs: &Expr) -> Option<String> {
    let (truth, value) = sides(s, p, lhs, rhs, false).ok()?;
    crate::eval::num::worst_component(&truth, &value)
}
