//! What the chain checkers share: the lines of an equation's claims (each printed step, and
//! each `\underbrace{X}_{=k}` in a step or on the left as a side claim of that line), and
//! the verdict drawn from their reports.

use super::findings::{EquationReport, LineReport, Verdict};
use super::program::{Compiled, Program};
use crate::read::{Expr, Kind, Span};

/// One checked line.
pub struct Step<'a> {
    pub index: usize,
    pub span: Span,
    pub latex: String,
    /// What it must equal: the chain's left side, or a side claim's value.
    pub lhs: &'a Expr,
    pub rhs: &'a Expr,
    /// The step before, in the same chain.
    pub previous: Option<&'a Expr>,
    pub side_claim: bool,
    /// The equation's first line (the start of a later chain is reported as a side claim).
    pub first_of_equation: bool,
}

fn side_claims<'a>(e: &'a Expr, index: usize, p: &Program, out: &mut Vec<Step<'a>>) {
    e.walk(&mut |n| {
        if let Kind::Underbrace(x, k) = &n.kind {
            out.push(Step {
                index,
                span: n.span,
                latex: p.source(n.span).trim().into(),
                lhs: k,
                rhs: x,
                previous: None,
                side_claim: true,
                first_of_equation: false,
            });
        }
    });
}

/// A line's outcome over a set of samples.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// Largest relative residual, and the sample where it occurs.
    Residual(f64, usize),
    /// The printed shapes or indices do not fit: the line cannot hold as printed.
    Shape(String),
    /// Not evaluable (outside the evaluator, or defined at no sample).
    Unsupported(String),
}

impl Outcome {
    pub fn holds(&self) -> bool {
        matches!(self, Outcome::Residual(r, _) if super::tolerance::within_tolerance(*r))
    }
    pub fn residual(&self) -> Option<f64> {
        match self {
            Outcome::Residual(r, _) => Some(*r),
            _ => None,
        }
    }
}

/// A line's outcome from its residual at each sample, in order (`stop_early`: at the first
/// that fails). A shape or an unsupported construct decides at once; samples where the line
/// is undefined are passed over, and a line undefined at every sample is not checkable.
pub fn fold(residuals: impl Iterator<Item = Result<f64, crate::eval::EvalError>>, stop_early: bool) -> Outcome {
    use crate::eval::EvalError;
    let mut worst: Option<(f64, usize)> = None;
    let mut undefined = None;
    for (k, r) in residuals.enumerate() {
        match r {
            Ok(x) => {
                if worst.is_none_or(|(w, _)| x > w) {
                    worst = Some((x, k));
                }
                if stop_early && !super::tolerance::within_tolerance(x) {
                    break;
                }
            }
            Err(EvalError::Shape { message, .. }) => return Outcome::Shape(message),
            Err(EvalError::Unsupported { message, .. }) => return Outcome::Unsupported(message),
            Err(EvalError::Undefined { message }) => undefined = Some(message),
        }
    }
    match worst {
        Some((x, k)) => Outcome::Residual(x, k),
        None => Outcome::Unsupported(undefined.unwrap_or_else(|| "no sample".into())),
    }
}

/// The report of one line from its outcome; `consistent`: against the line before.
pub fn line_report(l: &Step, o: &Outcome, consistent: Option<bool>) -> LineReport {
    let (holds, residual, note) = match o {
        Outcome::Residual(x, _) => (Some(super::tolerance::within_tolerance(*x)), *x, None),
        Outcome::Shape(m) => (Some(false), f64::NAN, Some(format!("as printed: {m}"))),
        Outcome::Unsupported(m) => (None, f64::NAN, Some(format!("not checkable: {m}"))),
    };
    LineReport {
        index: l.index,
        latex: l.latex.clone(),
        side_claim: l.side_claim,
        holds: holds.unwrap_or(false),
        checkable: holds.is_some(),
        max_rel_residual: residual,
        consistent_with_previous: consistent,
        note,
        at: None,
        rel_error: None,
        component: None,
    }
}

/// The lines to check, and those that could not be read: (line, printed text, why).
pub fn collect<'a>(c: &'a Compiled, p: &Program) -> (Vec<Step<'a>>, Vec<(usize, String, String)>) {
    let mut lines = Vec::new();
    let mut unreadable = Vec::new();
    for ch in &c.chains {
        if let (Ok(l), Some((first, _, _))) = (&ch.lhs, ch.steps.first()) {
            side_claims(&l.expr, *first, p, &mut lines);
        }
        let mut previous = None;
        for (index, span, step) in &ch.steps {
            let latex = p.source(*span).trim().to_string();
            match (&ch.lhs, step) {
                (Ok(l), Ok(s)) => {
                    lines.push(Step {
                        index: *index,
                        span: *span,
                        latex,
                        lhs: &l.expr,
                        rhs: &s.expr,
                        previous,
                        side_claim: false,
                        first_of_equation: *index == 1,
                    });
                    side_claims(&s.expr, *index, p, &mut lines);
                    previous = Some(&s.expr);
                }
                (Err(e), _) => {
                    unreadable.push((*index, latex, format!("its left side is unreadable: {}", p.located(e))));
                    previous = None;
                }
                (_, Err(e)) => {
                    unreadable.push((*index, latex, p.located(e)));
                    previous = None;
                }
            }
        }
    }
    (lines, unreadable)
}

/// The unreadable lines added, the lines in order, and the verdict: fails where a checkable
/// line fails (the first is where the error enters), not checkable where a line is, holds
/// where every line holds.
pub fn finish(r: &mut EquationReport, unreadable: Vec<(usize, String, String)>) {
    for (index, latex, why) in unreadable {
        r.lines.push(LineReport {
            index,
            latex,
            side_claim: false,
            holds: false,
            checkable: false,
            max_rel_residual: f64::NAN,
            consistent_with_previous: None,
            note: Some(format!("not checkable: {why}")),
            at: None,
            rel_error: None,
            component: None,
        });
    }
    r.lines.sort_by_key(|l| l.index);
    let failing: Vec<usize> = r.lines.iter().filter(|l| l.checkable && !l.holds).map(|l| l.index).collect();
    r.enters = failing.first().copied();
    r.verdict = if !failing.is_empty() {
        Verdict::Fails
    } else if r.lines.is_empty() || r.lines.iter().any(|l| !l.checkable) {
        Verdict::NotCheckable
    } else {
        Verdict::Holds
    };
    if r.verdict == Verdict::NotCheckable {
        r.reason = r
            .lines
            .iter()
            .find_map(|l| l.note.clone().map(|n| format!("line {}: {n}", l.index)))
            .or(Some("no step to check".into()));
    }
}
