//! Appendix A, transcribed: A1, A2 and the identities the appendix names, evaluated from
//! (g, u). Sections VII–VIII are no longer here: they are read from derivations/excerpt.md
//! through derivations/notation.toml (`crate::read`). The appendix follows once tensor
//! index notation is read.

pub mod appendix_a;
pub mod terms;

use terms::{AppFn, Term, Value};

/// What a line must equal: computed from (g, u) directly.
#[derive(Clone, Debug)]
pub enum Truth {
    App(AppFn),
}

impl Truth {
    pub fn eval(&self, ctx: &appendix_a::AppCtx) -> (Value, f64) {
        match self {
            Truth::App(f) => f(ctx),
        }
    }
}

/// One printed line of a derivation: its right-hand side, term by term.
#[derive(Clone, Debug)]
pub struct Line {
    pub latex: String,
    pub terms: Vec<Term>,
    pub truth: Truth,
    /// An underbraced side claim: checked against its own truth, not chained.
    pub side_claim: bool,
}

pub fn line(latex: &str, truth: Truth, terms: Vec<Term>) -> Line {
    Line { latex: latex.to_string(), terms, truth, side_claim: false }
}

pub fn side_claim(latex: &str, truth: Truth, terms: Vec<Term>) -> Line {
    Line { latex: latex.to_string(), terms, truth, side_claim: true }
}

#[derive(Clone, Debug)]
pub enum Check {
    Lines(Vec<Line>),
}

/// Which samples an entry is checked on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Ideal scenes only: the equation depends on (s/σ)_i = 1.
    Ideal,
    /// Every scene.
    Bulk,
    /// Random timelike u in Minkowski and Milne metrics.
    Projector,
}

/// One transcribed equation of Appendix A.
#[derive(Clone, Debug)]
pub struct Entry {
    pub id: &'static str,
    pub numbered: bool,
    pub latex: &'static str,
    pub claim: &'static str,
    pub reading: &'static str,
    pub check: Check,
}

/// The derivations/ file an entry is recorded in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    NormalVector,
    IdealCase,
    BulkViscosity,
    AppendixA,
}

impl Group {
    pub const ALL: [Group; 4] = [Group::NormalVector, Group::IdealCase, Group::BulkViscosity, Group::AppendixA];
    pub fn file(self) -> &'static str {
        match self {
            Group::NormalVector => "normal-vector.md",
            Group::IdealCase => "ideal-case.md",
            Group::BulkViscosity => "bulk-viscosity.md",
            Group::AppendixA => "appendix-a.md",
        }
    }
    pub fn title(self) -> &'static str {
        match self {
            Group::NormalVector => "VII. Normal vector (Eqs. 307–308)",
            Group::IdealCase => "VII A. Ideal case (Eqs. 309–319)",
            Group::BulkViscosity => "VIII. Bulk viscosity (Eqs. 320–325)",
            Group::AppendixA => "Appendix A. Projector identities (A1, A2)",
        }
    }
    /// The record a premise's equations go to.
    pub fn of_premise(premise: Option<&str>) -> Group {
        match premise {
            Some("ideal") => Group::IdealCase,
            Some("bulk") => Group::BulkViscosity,
            Some("tensor") => Group::AppendixA,
            _ => Group::NormalVector,
        }
    }
}

/// The appendix's transcribed entries.
pub fn appendix() -> Vec<Entry> {
    appendix_a::entries()
}
