//! The excerpt's equations, each implemented as printed, term by term, one module per
//! section: `normal_vector` (307–308), `ideal` (309–319), `bulk` (320–325), `appendix_a`
//! (A1, A2 and the identities the appendix names). Nothing here is corrected: corrections
//! are proposed by `check::diagnosis` and live beside the printed form in the report.

pub mod appendix_a;
pub mod bulk;
pub mod context;
pub mod ideal;
pub mod normal_vector;
pub mod terms;

use terms::{AppFn, Ctx, G, Term, Value};

/// Which samples an equation is checked on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Section VII A: (s/σ)_i = 1, no rates (s* = σ*).
    Ideal,
    /// Section VIII: (s/σ)_i(τ) ≠ 1 with rates.
    Bulk,
    /// Appendix A: random timelike u in Minkowski (t,x,y,z) and Milne (τ,x,y,η) metrics.
    Projector,
}

/// What a line must equal.
#[derive(Clone, Debug)]
pub enum Truth {
    /// A reference quantity of the SPH fields (dual path).
    Sph(G),
    /// Computed from (g, u) directly.
    App(AppFn),
}

impl Truth {
    pub fn eval(&self, ctx: &Ctx) -> (Value, f64) {
        match (self, ctx) {
            (Truth::Sph(g), Ctx::Sph(c)) => (g.value(c), g.scale(c)),
            (Truth::App(f), Ctx::App(a)) => f(a),
            _ => panic!("catalogue bug: truth evaluated in the wrong context"),
        }
    }
}

/// One printed line of a derivation: its right-hand side, term by term.
#[derive(Clone, Debug)]
pub struct Line {
    /// The line as printed (LaTeX, right-hand side).
    pub latex: String,
    pub terms: Vec<Term>,
    /// What it must equal (the equation's left-hand side, or an underbraced value).
    pub truth: Truth,
    /// An underbraced side claim: checked against its own truth, not chained to the
    /// line before.
    pub side_claim: bool,
}

pub fn line(latex: &str, truth: Truth, terms: Vec<Term>) -> Line {
    Line { latex: latex.to_string(), terms, truth, side_claim: false }
}

/// A line that is one product of reference quantities, printed as `latex`.
pub fn single(latex: &str, truth: Truth, globals: &[terms::G]) -> Line {
    line(latex, truth, vec![terms::term(1.0, globals, None, latex)])
}

pub fn side_claim(latex: &str, truth: Truth, terms: Vec<Term>) -> Line {
    Line { latex: latex.to_string(), terms, truth, side_claim: true }
}

/// How an entry is checked.
#[derive(Clone, Debug)]
pub enum Check {
    /// Line by line against the truth and the line before.
    Lines(Vec<Line>),
    /// Eq. 307: the properties a normal must have (orthogonal to the isotherm, rotates
    /// with the scene).
    NormalProperties,
    /// Eq. 308: the normalization makes the printed vector unit.
    Normalization,
    /// Rests on something outside the excerpt or the scene model.
    NotCheckable(&'static str),
}

/// A reading of an ambiguous printed form, checked beside the chosen one.
#[derive(Clone, Debug)]
pub struct Reading {
    pub name: &'static str,
    pub lines: Vec<Line>,
}

/// One equation of the excerpt.
#[derive(Clone, Debug)]
pub struct Entry {
    /// "307" … "325", "A1", "A2"; the appendix's unnumbered identities have descriptive ids.
    pub id: &'static str,
    /// Listed in the excerpt with this number (the identities are not).
    pub numbered: bool,
    pub group: Group,
    /// The equation as printed.
    pub latex: &'static str,
    /// What it claims, in words.
    pub claim: &'static str,
    /// How ambiguities of the printed form were read.
    pub reading: &'static str,
    pub domain: Domain,
    pub check: Check,
    pub alternatives: Vec<Reading>,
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
}

/// Every equation of the excerpt, in order, then the appendix's unnumbered identities.
pub fn catalogue() -> Vec<Entry> {
    let mut all = normal_vector::entries();
    all.extend(ideal::entries());
    all.extend(bulk::entries());
    all.extend(appendix_a::entries());
    all
}

/// The excerpt's equation ids, in order.
pub const EQUATION_IDS: [&str; 21] = [
    "307", "308", "309", "310", "311", "312", "313", "314", "315", "316", "317", "318", "319", "320", "321", "322",
    "323", "324", "325", "A1", "A2",
];
