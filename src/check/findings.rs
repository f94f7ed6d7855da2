//! What a check finds, the one intermediate form every checker fills and every rendering
//! (text, JSON, records, CI formats) reads: an equation's verdict, its lines, where the error
//! enters, the corrections, the evidence; and the report of a run.

use crate::read::notation::Scenes;

/// The samples a verdict is decided on: the scenes its premise allows (README, premises:
/// docs/reading.md), or, for a tensor identity, sampled four-velocities in two metrics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecidedOn {
    Scenes(Scenes),
    FourVelocities,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Holds,
    Fails,
    NotCheckable,
    /// The display defines a symbol (`X \equiv …`) and claims nothing: no verdict.
    Definition,
}

impl Verdict {
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::NotCheckable => "not-checkable",
            Verdict::Definition => "definition",
        }
    }
}

#[derive(Clone, Debug)]
pub struct LineReport {
    /// 1-based, over all the equation's claims.
    pub index: usize,
    pub latex: String,
    /// A side claim (`\underbrace`) or a normal's row: checked on its own, not as a step of a
    /// chain, so the chain search offers it no edit (the report says so where it fails).
    pub side_claim: bool,
    pub holds: bool,
    /// False: read or evaluated as not checkable (`note` says why).
    pub checkable: bool,
    /// NaN where no residual was formed (a shape mismatch, not checkable).
    pub max_rel_residual: f64,
    pub consistent_with_previous: Option<bool>,
    pub note: Option<String>,
    /// Where the line is printed in its document: (line, column), 1-based.
    pub at: Option<(usize, usize)>,
    /// At the worst sample, |printed − truth| over the truth's size (its largest component):
    /// what a residual means for the quantity itself. None where the truth is 0 there.
    pub rel_error: Option<f64>,
    /// For an equation with free indices: the component where the printed side is worst at
    /// the worst sample ("μ = τ, ν = η").
    pub component: Option<String>,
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
    /// For corrections that are alternatives (apply one: Eq. 307's n_y flip under the
    /// covariant reading, or its n_x flip under the contravariant), the reading this one
    /// makes hold; None for an edit on its own.
    pub reading: Option<String>,
    /// Among alternatives, the one the notation's reading prefers (the printed components
    /// carry lower indices: covariant); every other correction is preferred.
    pub preferred: bool,
}

#[derive(Clone, Debug)]
pub struct Worst {
    pub origin: String,
    pub point: [f64; 3],
    pub rel_residual: f64,
    pub particles: usize,
    pub shrunk_toml: String,
    pub shrunk_particles: usize,
    /// On a flow: the flow (its point, values and constants); there is no scene to shrink.
    pub flow: Option<String>,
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
    /// The premise it sits under, and the section heading, as the document gives them.
    pub premise: Option<String>,
    pub section: Option<String>,
    /// The document it is printed in, and where: (line, column) of the display.
    pub file: String,
    pub at: (usize, usize),
    pub latex: String,
    pub claim: String,
    /// The reading rules used, in prose.
    pub reading: String,
    pub decided_on: DecidedOn,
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
    /// For an equation decided under a premise that restricts the scenes: whether it also
    /// holds on the scenes that break the premise.
    pub premise_use: Option<PremiseUse>,
    /// A LaTeX document's `\label` of the equation, and the number LaTeX gives each line's row.
    pub label: Option<String>,
    pub line_numbers: std::collections::BTreeMap<usize, String>,
}

/// Whether a holding equation needs its premise: evaluated on the samples that break it.
#[derive(Clone, Debug, PartialEq)]
pub enum PremiseUse {
    /// It holds there too.
    NotUsed { samples: usize },
    /// It fails there, first at `line`, with this worst residual.
    Used { line: usize, residual: f64, samples: usize },
    /// It cannot be evaluated there.
    Unknown,
}

impl EquationReport {
    pub fn new(id: &str, numbered: bool, latex: &str, decided_on: DecidedOn) -> Self {
        EquationReport {
            id: id.to_string(),
            numbered,
            premise: None,
            section: None,
            file: String::new(),
            at: (0, 0),
            latex: latex.to_string(),
            claim: String::new(),
            reading: String::new(),
            decided_on,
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
            premise_use: None,
            label: None,
            line_numbers: Default::default(),
        }
    }
}

/// The equations whose verdict changes with the reading of ∇ inside sums (the field point,
/// the docs' convention, or the particle position): each with both verdicts.
#[derive(Clone, Debug)]
pub struct ConventionSummary {
    pub changes: Vec<GradientChange>,
    /// The equations decided on flows whose d/dτ (a text's d/dt) is read along the flow: the
    /// reading that decided each, and the verdict of the comoving one where it is checked.
    pub flow_readings: Vec<FlowReading>,
}

#[derive(Clone, Debug)]
pub struct FlowReading {
    pub id: String,
    pub premise: String,
    pub along: Verdict,
    pub comoving: Option<Verdict>,
}

#[derive(Clone, Debug)]
pub struct GradientChange {
    pub id: String,
    pub field_point: Verdict,
    pub particle_position: Verdict,
}

impl ConventionSummary {
    /// The reading under which every equation that changes holds, if one does.
    pub fn all_hold_with(&self) -> Option<&'static str> {
        if self.changes.is_empty() {
            None
        } else if self.changes.iter().all(|c| c.field_point == Verdict::Holds) {
            Some("field point")
        } else if self.changes.iter().all(|c| c.particle_position == Verdict::Holds) {
            Some("particle position")
        } else {
            None
        }
    }
}

#[derive(Clone, Debug)]
pub struct Report {
    pub document: String,
    /// The premises the equations sit under, each with its prose (said once, not per equation).
    pub premises: Vec<(String, String)>,
    pub samples: String,
    pub equations: Vec<EquationReport>,
    pub conventions: ConventionSummary,
}

impl Report {
    pub fn equation(&self, id: &str) -> Option<&EquationReport> {
        self.equations.iter().find(|e| e.id == id)
    }
}

/// Two significant digits: enough to read a residual, and stable across builds.
pub fn sci(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if !x.is_finite() {
        // Never printed as a number: no residual was formed.
        "-".into()
    } else {
        format!("{x:.1e}")
    }
}
