//! The report: every equation of a document dispatched to the checker for its kind of
//! claim — a chain of equal expressions (`chain`), a normal's properties or its
//! normalization (`normal`), not checkable by declaration — plus, for the excerpt, the
//! transcribed Appendix A (`appendix`). The `EquationReport`s are the one intermediate
//! form the text, JSON and Markdown renderings are built from.

use super::program::{ClaimKind, Compiled, Program};
use super::samples::{Samples, SphSample};
use super::{appendix, chain, normal};
use crate::catalogue::{Domain, Group};
use rayon::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Holds,
    Fails,
    NotCheckable,
}

impl Verdict {
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::NotCheckable => "not-checkable",
        }
    }
}

#[derive(Clone, Debug)]
pub struct LineReport {
    /// 1-based, over all the equation's claims.
    pub index: usize,
    pub latex: String,
    /// Checked against its own left side only (the first step of a later chain, or a side
    /// claim), not against the line before.
    pub side_claim: bool,
    pub holds: bool,
    /// False: read or evaluated as not checkable (`note` says why).
    pub checkable: bool,
    /// NaN where no residual was formed (a shape mismatch, not checkable).
    pub max_rel_residual: f64,
    pub consistent_with_previous: Option<bool>,
    pub note: Option<String>,
}

#[derive(Clone, Debug)]
pub struct Correction {
    pub line: usize,
    pub edits: Vec<String>,
    /// The line as printed, and as corrected (the smallest splice of the printed text).
    pub printed: String,
    pub latex: String,
    /// Re-checked on fresh samples (another seed): holds there too.
    pub holds_on_fresh_samples: bool,
    /// The corrected text was read again through the notation, and that reading checked.
    pub reread: bool,
}

#[derive(Clone, Debug)]
pub struct Worst {
    pub origin: String,
    pub point: [f64; 3],
    pub rel_residual: f64,
    pub particles: usize,
    pub shrunk_toml: String,
    pub shrunk_particles: usize,
}

#[derive(Clone, Debug)]
pub struct Alternative {
    pub name: String,
    pub verdict: Verdict,
    pub max_rel_residual: f64,
}

/// Appendix A: the largest residual among samples with γ in [lo, hi).
#[derive(Clone, Debug)]
pub struct GammaBin {
    pub lo: f64,
    pub hi: f64,
    pub samples: usize,
    pub max_abs_residual: f64,
    pub max_rel_residual: f64,
}

#[derive(Clone, Debug)]
pub struct EquationReport {
    pub id: String,
    pub numbered: bool,
    pub group: Group,
    pub latex: String,
    pub claim: String,
    /// The reading rules used, in prose.
    pub reading: String,
    pub domain: Domain,
    pub verdict: Verdict,
    pub max_rel_residual: Option<f64>,
    pub samples: usize,
    pub lines: Vec<LineReport>,
    pub enters: Option<usize>,
    pub reason: Option<String>,
    pub corrections: Vec<Correction>,
    pub worst: Option<Worst>,
    /// The verdict with ∇ inside sums read as the gradient with respect to the particle.
    pub particle_gradient: Option<Verdict>,
    pub alternatives: Vec<Alternative>,
    pub notes: Vec<String>,
    pub gamma_profile: Vec<GammaBin>,
}

impl EquationReport {
    pub fn new(id: &str, numbered: bool, group: Group, latex: &str, domain: Domain) -> Self {
        EquationReport {
            id: id.to_string(),
            numbered,
            group,
            latex: latex.to_string(),
            claim: String::new(),
            reading: String::new(),
            domain,
            verdict: Verdict::NotCheckable,
            max_rel_residual: None,
            samples: 0,
            lines: Vec::new(),
            enters: None,
            reason: None,
            corrections: Vec::new(),
            worst: None,
            particle_gradient: None,
            alternatives: Vec::new(),
            notes: Vec::new(),
            gamma_profile: Vec::new(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct ConventionSummary {
    pub field_point_fails: Vec<String>,
    pub particle_position_fails: Vec<String>,
    pub consistent: Option<&'static str>,
}

#[derive(Clone, Debug)]
pub struct Report {
    pub document: String,
    pub samples: String,
    pub equations: Vec<EquationReport>,
    pub conventions: ConventionSummary,
}

impl Report {
    pub fn equation(&self, id: &str) -> Option<&EquationReport> {
        self.equations.iter().find(|e| e.id == id)
    }
}

/// The samples an equation is checked on: ideal scenes only where it depends on the ideal
/// premise, every scene otherwise.
fn chosen<'a>(samples: &'a Samples, ideal_only: bool) -> Vec<&'a SphSample> {
    let mut v: Vec<&SphSample> = samples.ideal.iter().collect();
    if !ideal_only {
        v.extend(samples.bulk.iter());
    }
    v
}

fn reading_prose(c: &Compiled, p: &Program) -> String {
    let mut parts: Vec<String> = c.rules.iter().filter_map(|r| p.notation.rules.get(*r).cloned()).collect();
    if let Some(premise) = c.premise.as_ref().and_then(|n| p.notation.premises.get(n)) {
        parts.insert(0, format!("Premise `{}`: {}", c.premise.as_deref().unwrap_or(""), premise.prose));
    }
    if let Some(why) = &c.ideal_only {
        parts.push(format!("Checked on ideal scenes only: {why}."));
    }
    parts.join(" ")
}

/// One equation of the document.
pub fn check_compiled(c: &Compiled, p: &Program, samples: &Samples, fresh: &Samples) -> EquationReport {
    let domain = if c.ideal_only.is_some() { Domain::Ideal } else { Domain::Bulk };
    let mut r = EquationReport::new(&c.id, c.numbered, Group::of_premise(c.premise.as_deref()), &c.latex, domain);
    r.claim = c.claim.clone().unwrap_or_default();
    r.reading = reading_prose(c, p);
    if let Some(why) = &c.not_read {
        r.reason = Some(why.clone());
        return r;
    }
    if let Some(e) = &c.error {
        r.reason = Some(p.located(e));
        return r;
    }
    let ideal_only = c.ideal_only.is_some();
    match &c.kind {
        ClaimKind::NotCheckable(why) => r.reason = Some(why.clone()),
        ClaimKind::Chain => {
            chain::check(&mut r, c, p, &chosen(samples, ideal_only), &chosen(fresh, ideal_only), !ideal_only)
        }
        ClaimKind::Normal { components } => {
            normal::check_normal(&mut r, c, p, components, &chosen(samples, false), &chosen(fresh, false))
        }
        ClaimKind::Normalization { of } => match p.equations.iter().find(|e| &e.id == of) {
            Some(n) => match &n.kind {
                ClaimKind::Normal { components } => {
                    normal::check_normalization(&mut r, p, n, components, &chosen(samples, false))
                }
                _ => r.reason = Some(format!("Eq. {of} is not declared a normal")),
            },
            None => r.reason = Some(format!("it normalizes Eq. {of}, which is not in the document")),
        },
    }
    r
}

/// The whole report on a program; the transcribed Appendix A stands in for its displays.
pub fn verify_program(p: &Program, samples: &Samples, fresh: &Samples) -> Report {
    let mut equations: Vec<EquationReport> =
        p.equations.par_iter().map(|c| check_compiled(c, p, samples, fresh)).collect();
    // Displays the notation does not read whose equation the appendix catalogue holds.
    let legacy = crate::catalogue::appendix();
    let replaced: Vec<usize> = (0..equations.len())
        .filter(|&k| p.equations[k].not_read.is_some() && p.equations[k].premise.as_deref() == Some("tensor"))
        .collect();
    if !replaced.is_empty() {
        let used: Vec<EquationReport> = legacy.par_iter().map(|e| appendix::check_entry(e, samples, fresh)).collect();
        for k in replaced.into_iter().rev() {
            let id = equations[k].id.clone();
            if used.iter().any(|u| u.id == id) || id.starts_with("display-") {
                equations.remove(k);
            }
        }
        equations.extend(used);
    }
    let sph_fails = |pick: &dyn Fn(&EquationReport) -> Option<Verdict>| -> Vec<String> {
        equations
            .iter()
            .filter(|e| e.domain != Domain::Projector && pick(e) == Some(Verdict::Fails))
            .map(|e| e.id.clone())
            .collect()
    };
    let field_point_fails = sph_fails(&|e| Some(e.verdict));
    let particle_position_fails = sph_fails(&|e| e.particle_gradient.or(Some(e.verdict)));
    let consistent = if field_point_fails.is_empty() {
        Some("field point")
    } else if particle_position_fails.is_empty() {
        Some("particle position")
    } else {
        None
    };
    Report {
        document: p.doc.file.clone(),
        samples: samples.description.clone(),
        equations,
        conventions: ConventionSummary { field_point_fails, particle_position_fails, consistent },
    }
}

/// The report on the excerpt.
pub fn verify(samples: &Samples, fresh: &Samples) -> Report {
    verify_program(&Program::excerpt(), samples, fresh)
}

/// Defaults of `derivcheck verify`.
pub const DEFAULT_SCENES: usize = 48;
pub const DEFAULT_SEED: u64 = 1;
pub const POINTS_PER_SCENE: usize = 4;

/// Fresh samples for re-checking corrections: another seed, as many scenes.
pub fn fresh_samples(seed: u64, scenes: usize) -> Samples {
    Samples::random(seed ^ 0xF2E5_11E5, scenes.max(8), POINTS_PER_SCENE)
}
