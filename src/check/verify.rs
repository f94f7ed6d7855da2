//! The dispatcher: every equation of a program sent to the checker for its kind of claim —
//! a chain of equal expressions (`chain`), a tensor identity (`tensor`), a normal's
//! properties or its normalization (`normal`), not checkable by declaration — on the
//! samples its premise allows, into the `findings` every rendering reads.

use super::findings::{
    ConventionSummary, DecidedOn, EquationReport, FlowReading, GradientChange, Report, Verdict, sci,
};
use super::program::{ClaimKind, Compiled, Program};
use super::samples::{Samples, SphSample};
use super::{chain, normal, tensor};
use crate::read::notation::{Premise, Scenes};
use rayon::prelude::*;

fn refs(v: &[SphSample]) -> Vec<&SphSample> {
    v.iter().collect()
}

/// The samples of `all` that keep the equation's premise (every sample without one, or
/// when the premise restricts no scene), and those that break it.
fn split_by_premise<'a>(all: &'a Samples, premise: Option<&Premise>) -> (Vec<&'a SphSample>, Vec<&'a SphSample>) {
    all.ideal
        .iter()
        .chain(&all.bulk)
        .partition(|s| premise.is_none_or(|p| p.scenes == Scenes::All || p.broken_by(&s.scene).is_none()))
}

/// The first particle quantity, SPH sum or kernel the equation's sides read to.
fn sph_construct(c: &Compiled) -> Option<crate::read::Span> {
    use crate::read::Kind;
    let mut found = None;
    let sides = c.chains.iter().flat_map(|ch| std::iter::once(&ch.lhs).chain(ch.steps.iter().map(|s| &s.2)));
    for side in sides.filter_map(|x| x.as_ref().ok()) {
        side.expr.walk(&mut |n| {
            if found.is_none()
                && matches!(n.kind, Kind::Particle(..) | Kind::At { .. } | Kind::SphSum { .. } | Kind::Kernel(_))
            {
                found = Some(n.span);
            }
        });
    }
    found
}

fn reading_prose(c: &Compiled, p: &Program) -> String {
    let mut parts: Vec<String> = c.rules.iter().filter_map(|r| p.notation.rules.get(*r).cloned()).collect();
    if let Some(name) = &c.premise {
        parts.insert(0, format!("Premise `{name}`."));
    }
    // Every renaming the reader did, where.
    if !c.renamed.is_empty() {
        let each: Vec<String> =
            c.renamed.iter().map(|(span, what)| format!("{what} ({})", p.doc.map.where_is(span.start))).collect();
        parts.push(format!("Renamed: {}.", each.join("; ")));
    }
    if !c.definitions_used.is_empty() {
        let each: Vec<String> = c.definitions_used.iter().map(|(s, at)| format!("`{s}` by {at}")).collect();
        parts.push(format!("Defined symbols used: {}.", each.join("; ")));
    }
    parts.join(" ")
}

/// One equation of the document, each line placed where its document prints it.
pub fn check_compiled(c: &Compiled, p: &Program, samples: &Samples, fresh: &Samples) -> EquationReport {
    let mut r = decide(c, p, samples, fresh);
    for l in r.lines.iter_mut() {
        let span = c.chains.iter().flat_map(|ch| &ch.steps).find(|s| s.0 == l.index).map(|s| s.1);
        l.at = span.map(|s| author_line_col(p, s.start).1);
    }
    r
}

/// The author's file and (line, column) of a byte of the document's text (for a LaTeX
/// document read through macros or several files, where the author wrote it).
fn author_line_col(p: &Program, offset: usize) -> (String, (usize, usize)) {
    let (file, line, col) = p.doc.map.line_col(offset);
    let name = p.doc.map.files.get(file).map_or_else(|| p.doc.file.clone(), |f| f.name.clone());
    (name, (line, col))
}

fn decide(c: &Compiled, p: &Program, samples: &Samples, fresh: &Samples) -> EquationReport {
    let premise = c.premise.as_ref().and_then(|n| p.notation.premises.get(n));
    let restricted = premise.is_some_and(|x| x.scenes == Scenes::Ideal);
    let decided_on = if c.tensor_identity {
        DecidedOn::FourVelocities
    } else {
        DecidedOn::Scenes(premise.map_or(Scenes::All, |x| x.scenes))
    };
    let mut r = EquationReport::new(&c.id, c.numbered, &c.latex, decided_on);
    r.premise = c.premise.clone();
    r.section = c.section.clone();
    // Where the equation's own text starts (an align row's span opens with the line break
    // before it).
    let text = p.doc.text.get(c.span.start..c.span.end).unwrap_or("");
    let (file, at) = author_line_col(p, c.span.start + (text.len() - text.trim_start().len()));
    r.file = file;
    r.at = at;
    r.claim = c.claim.clone().unwrap_or_default();
    r.reading = reading_prose(c, p);
    if let Some(e) = p.doc.equation(&c.id) {
        r.label = e.label.clone();
        r.line_numbers = e.line_numbers.clone();
    }
    if let Some(why) = &c.not_read {
        r.reason = Some(why.clone());
        return r;
    }
    if let Some(e) = &c.error {
        r.reason = Some(p.located(e));
        return r;
    }
    if !c.defines.is_empty() {
        for ch in &c.chains {
            if let Some(Err(e)) = &ch.definition {
                let symbol = c
                    .defines
                    .iter()
                    .find(|d| Some(&d.1) == ch.defines_key.as_ref())
                    .map_or_else(|| p.source(ch.lhs_span).trim(), |d| d.0.as_str());
                r.reason = Some(format!("the definition of `{symbol}` does not read: {}", p.located(e)));
                return r;
            }
        }
        for (symbol, _) in &c.defines {
            r.notes.push(format!("defines `{symbol}` for the equations after it (a definition is not a claim)"));
        }
        if !c.chains.iter().any(|ch| !ch.steps.is_empty()) {
            r.verdict = Verdict::Definition;
            return r;
        }
    }
    // A flow premise: its equations are decided on flows that obey its equations of motion.
    let on_flows = premise.filter(|x| x.scenes == Scenes::Flow).map(|_| {
        let name = c.premise.as_deref().unwrap_or("");
        (samples.flows(name, &p.notation), fresh.flows(name, &p.notation))
    });
    if let Some((Err(why), _) | (_, Err(why))) = on_flows.as_ref().map(|(a, b)| (a.as_ref(), b.as_ref())) {
        r.reason = Some(format!("the flows of premise `{}` cannot be made: {why}", c.premise.as_deref().unwrap_or("")));
        return r;
    }
    // A flow has no particles: say where the equation asks for one (no sample is about a particle).
    if let Some(span) = on_flows.as_ref().and(sph_construct(c)) {
        r.reason = Some(format!(
            "`{}` ({}): a flow has no particles, so an SPH sum, a particle's quantity or the kernel is not read on the flows of premise `{}` (a document mixing a flow's fields with SPH sums is not checkable)",
            p.source(span).trim(),
            p.doc.map.where_is(span.start),
            c.premise.as_deref().unwrap_or("")
        ));
        return r;
    }
    let (keep, broken) = match on_flows.as_ref().map(|(a, _)| a.as_ref()) {
        Some(Ok(f)) => (refs(f), Vec::new()),
        _ => split_by_premise(samples, premise),
    };
    let (fresh_keep, _) = match on_flows.as_ref().map(|(_, b)| b.as_ref()) {
        Some(Ok(f)) => (refs(f), Vec::new()),
        _ => split_by_premise(fresh, premise),
    };
    // An equation about every particle: at each particle of those scenes instead. Where the
    // premise breaks, the equation as read without what the premise sets.
    let unset = c.without_premise();
    let per = |set: &[&SphSample], letters: &[char]| super::samples::per_particle(set, letters);
    let about_particles = |letters: &[char]| !letters.is_empty() && !c.tensor_identity;
    let kept_samples =
        about_particles(&c.particles).then(|| [per(&keep, &c.particles), per(&fresh_keep, &c.particles)]);
    let broken_samples = about_particles(&unset.particles).then(|| per(&broken, &unset.particles));
    let (keep, fresh_keep) = match &kept_samples {
        Some([k, f]) => (refs(k), refs(f)),
        None => (keep, fresh_keep),
    };
    let broken = match &broken_samples {
        Some(b) => refs(b),
        None => broken,
    };
    match &c.kind {
        ClaimKind::NotCheckable(why) => r.reason = Some(why.clone()),
        ClaimKind::Chain if c.tensor_identity => tensor::check(&mut r, c, p, &samples.projector, &fresh.projector),
        ClaimKind::Chain => {
            // Decided on the scenes that keep the premise, and only there (a premise is used by
            // an equation in ways no reading rule can see).
            if keep.is_empty() && !broken.is_empty() {
                let (name, premise) = (c.premise.as_deref().unwrap_or(""), premise.expect("restricted"));
                let why = premise.broken_by(&broken[0].scene).unwrap_or_default();
                r.reason = Some(format!("the premise `{name}` does not hold on these scenes: {why}"));
                let mut there = r.clone();
                chain::check(&mut there, &unset, p, &broken, &[], true);
                r.notes.push(match (there.verdict, there.enters) {
                    (Verdict::Holds, _) => format!(
                        "evaluated on these scenes anyway, it holds there (worst residual {})",
                        there.max_rel_residual.map_or("-".into(), sci)
                    ),
                    (Verdict::Fails, Some(k)) => format!(
                        "evaluated on these scenes anyway, it fails there at line {k} (worst residual {})",
                        there.max_rel_residual.map_or("-".into(), sci)
                    ),
                    _ => "evaluated on these scenes anyway, it is not checkable there either".into(),
                });
                r.samples = 0;
                return r;
            }
            chain::check(&mut r, c, p, &keep, &fresh_keep, !restricted);
            if restricted && r.verdict == Verdict::Holds && !broken.is_empty() {
                r.premise_use = Some(chain::premise_use(&unset, p, &broken));
            }
        }
        ClaimKind::Normal { components } => normal::check_normal(&mut r, c, p, components, &keep, &fresh_keep),
        ClaimKind::Normalization { of } => match p.equations.iter().find(|e| &e.id == of) {
            Some(n) => match &n.kind {
                ClaimKind::Normal { components } => normal::check_normalization(&mut r, p, n, components, &keep),
                _ => r.reason = Some(format!("Eq. {of} is not declared a normal")),
            },
            None => r.reason = Some(format!("it normalizes Eq. {of}, which is not in the document")),
        },
    }
    super::source::annotate(&mut r, c, p);
    r
}

/// The report on several documents read as one (a manifest's, say).
pub fn verify_programs(ps: &[Program], samples: &Samples, fresh: &Samples) -> Report {
    let all: Vec<(&Program, &Compiled)> = ps.iter().flat_map(|p| p.equations.iter().map(move |c| (p, c))).collect();
    solve_flows(&all, samples, fresh);
    let equations: Vec<EquationReport> = all.par_iter().map(|(p, c)| check_compiled(c, p, samples, fresh)).collect();
    assemble(ps, samples, equations)
}

/// The flows of every flow premise these equations are decided under, solved before the
/// equations are (each premise's flows in parallel): solved inside an equation's check, they
/// would hold the cache's lock while the other checks wait on it.
fn solve_flows(equations: &[(&Program, &Compiled)], samples: &Samples, fresh: &Samples) {
    let mut wanted: Vec<(&Program, &str)> = Vec::new();
    for (p, c) in equations {
        let Some(name) = c.premise.as_deref() else { continue };
        let on_flows = p.notation.premises.get(name).is_some_and(|x| x.scenes == Scenes::Flow);
        if on_flows && !wanted.iter().any(|(q, n)| *n == name && q.notation.tensor_defs_id == p.notation.tensor_defs_id)
        {
            wanted.push((p, name));
        }
    }
    wanted.par_iter().for_each(|(p, name)| {
        rayon::join(|| samples.flows(name, &p.notation), || fresh.flows(name, &p.notation));
    });
}

/// The report of the documents from their equations' reports, in document order.
fn assemble(ps: &[Program], samples: &Samples, equations: Vec<EquationReport>) -> Report {
    // The equations whose verdict the reading of ∇ inside sums decides.
    let changes = equations
        .iter()
        .filter_map(|e| {
            let pp = e.particle_gradient?;
            (pp != e.verdict && e.decided_on != DecidedOn::FourVelocities).then(|| GradientChange {
                id: e.id.clone(),
                field_point: e.verdict,
                particle_position: pp,
            })
        })
        .collect();
    let flow_readings = ps
        .iter()
        .flat_map(|p| p.equations.iter())
        .zip(&equations)
        .filter(|(c, _)| c.rules.contains("along-the-flow"))
        .map(|(c, e)| FlowReading {
            id: e.id.clone(),
            premise: c.premise.clone().unwrap_or_default(),
            along: e.verdict,
            comoving: e.alternatives.iter().find(|a| a.name == super::chain::COMOVING_READING).map(|a| a.verdict),
        })
        .collect();
    let mut premises: Vec<(String, String)> = Vec::new();
    for p in ps {
        for c in &p.equations {
            if let Some((name, premise)) = c.premise.as_ref().and_then(|n| p.notation.premises.get(n).map(|x| (n, x))) {
                if !premises.iter().any(|(n, _)| n == name) {
                    premises.push((name.clone(), premise.prose.clone()));
                }
            }
        }
    }
    Report {
        document: ps.iter().map(|p| p.doc.file.clone()).collect::<Vec<_>>().join(" + "),
        premises,
        samples: samples.description.clone(),
        equations,
        conventions: ConventionSummary { changes, flow_readings },
    }
}

pub fn verify_program(p: &Program, samples: &Samples, fresh: &Samples) -> Report {
    verify_programs(std::slice::from_ref(p), samples, fresh)
}

/// Equations already decided, by what decides them (`derivcheck watch`): an equation whose
/// printed text, place, premise, section and claim are unchanged, in a document whose
/// definitions read as before and on the same samples, keeps its report; any other is decided
/// afresh. The place is the author's line and column, so that an edit that moves the lines
/// below it re-decides them (their reports name lines). The notation is known by its layers'
/// names: when a notation file's content changes, the caller clears the memo.
#[derive(Default)]
pub struct Memo {
    entries: std::collections::HashMap<String, EquationReport>,
    /// Of the last run: equations whose report was kept, and those decided.
    pub kept: usize,
    pub decided: usize,
}

impl Memo {
    /// Forget every report (the notation changed, say).
    pub fn clear(&mut self) {
        self.entries.clear();
    }
}

/// What an equation's report depends on beyond its own text: the document's definitions as
/// read (every body's canonical form, and where each is defined), the notation's layers and
/// the samples.
fn definitions_fingerprint(p: &Program, samples: &Samples) -> String {
    let mut f = format!("{}|{:?}|", samples.description, p.notation.layers);
    for (key, d) in &p.defs {
        f += key;
        for (kind, body) in &d.bodies {
            f += &format!("[{kind:?}:{}]", body.canonical());
        }
    }
    for e in &p.symbols.entries {
        f += &format!("{}@{:?};", e.key, e.at);
    }
    f
}

fn memo_key(c: &Compiled, p: &Program, fingerprint: &str) -> String {
    let (file, at) = author_line_col(p, c.span.start);
    format!(
        "{}|{}|{file}:{at:?}|{:?}|{:?}|{:?}|{:?}|{}|{fingerprint}",
        c.id, c.numbered, c.premise, c.section, c.claim, c.kind, c.latex
    )
}

/// `verify_programs`, keeping the reports `memo` holds for equations that have not changed.
pub fn verify_programs_memo(ps: &[Program], samples: &Samples, fresh: &Samples, memo: &mut Memo) -> Report {
    let mut keys = Vec::new();
    for p in ps {
        let fingerprint = definitions_fingerprint(p, samples);
        keys.extend(p.equations.iter().map(|c| memo_key(c, p, &fingerprint)));
    }
    let todo: Vec<(usize, &Program, &Compiled)> = ps
        .iter()
        .flat_map(|p| p.equations.iter().map(move |c| (p, c)))
        .enumerate()
        .filter(|(k, _)| !memo.entries.contains_key(&keys[*k]))
        .map(|(k, (p, c))| (k, p, c))
        .collect();
    let pairs: Vec<(&Program, &Compiled)> = todo.iter().map(|(_, p, c)| (*p, *c)).collect();
    solve_flows(&pairs, samples, fresh);
    let decided: Vec<(usize, EquationReport)> =
        todo.par_iter().map(|(k, p, c)| (*k, check_compiled(c, p, samples, fresh))).collect();
    memo.decided = decided.len();
    memo.kept = keys.len() - decided.len();
    let mut fresh_reports: std::collections::HashMap<usize, EquationReport> = decided.into_iter().collect();
    let equations: Vec<EquationReport> =
        (0..keys.len()).map(|k| fresh_reports.remove(&k).unwrap_or_else(|| memo.entries[&keys[k]].clone())).collect();
    // Only the current document's equations are kept: the memo does not grow with each edit.
    memo.entries = keys.into_iter().zip(&equations).map(|(k, e)| (k, e.clone())).collect();
    assemble(ps, samples, equations)
}

/// Defaults of `derivcheck verify`.
pub const DEFAULT_SCENES: usize = 48;
pub const DEFAULT_SEED: u64 = 1;
pub const POINTS_PER_SCENE: usize = 4;

/// Fresh samples for re-checking corrections: another seed, as many scenes.
pub fn fresh_samples(seed: u64, scenes: usize) -> Samples {
    Samples::random(seed ^ 0xF2E5_11E5, scenes.max(8), POINTS_PER_SCENE)
}
