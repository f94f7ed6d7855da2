//! The checker for a chain of equal tensor expressions (Appendix A and identities written
//! in index notation): each step against the chain's left side and the step before, each
//! `\underbrace{X}_{=k}` as a side claim, over random timelike u (γ up to 100) in two
//! metrics; the residual profile as γ grows; sign and drop edits where a step fails.

use super::edits::{self, Edit};
use super::findings::{Correction, EquationReport, GammaBin, Verdict};
use super::program::{Compiled, Program};
use super::steps::{self, Outcome, Step};
use super::tolerance::within_tolerance;
use crate::eval::EvalError;
use crate::eval::tensor::{TensorCtx, TensorEnv, absolute_residual, relative_residual};
use crate::read::Expr;

/// (relative residual, absolute residual) of `rhs` against `lhs` at one sample.
fn residual(ctx: &TensorCtx, p: &Program, lhs: &Expr, rhs: &Expr) -> Result<(f64, f64), EvalError> {
    let env = TensorEnv { ctx, nt: &p.notation };
    let (a, b) = (env.eval(lhs)?, env.eval(rhs)?);
    Ok((relative_residual(&a, &b, rhs.span)?, absolute_residual(&a, &b, rhs.span)?))
}

fn outcome(ctxs: &[TensorCtx], p: &Program, lhs: &Expr, rhs: &Expr, stop_early: bool) -> Outcome {
    steps::fold(ctxs.iter().map(|c| residual(c, p, lhs, rhs).map(|(rel, _)| rel)), stop_early)
}

type Line<'a> = Step<'a>;

pub fn check(r: &mut EquationReport, c: &Compiled, p: &Program, ctxs: &[TensorCtx], fresh: &[TensorCtx]) {
    r.samples = ctxs.len();
    let (lines, unreadable) = steps::collect(c, p);
    let mut worst_all = None::<f64>;
    for l in &lines {
        let o = outcome(ctxs, p, l.lhs, l.rhs, false);
        let consistent = l
            .previous
            .map(|prev| ctxs.iter().all(|c| residual(c, p, prev, l.rhs).is_ok_and(|(x, _)| within_tolerance(x))));
        if let Some(x) = o.residual() {
            worst_all = Some(worst_all.unwrap_or(0.0).max(x));
        }
        r.lines.push(steps::line_report(l, &o, consistent));
    }
    r.max_rel_residual = worst_all;
    steps::finish(r, unreadable);
    r.gamma_profile = gamma_profile(&lines, p, ctxs);
    if r.verdict != Verdict::Fails {
        return;
    }
    for l in lines.iter().filter(|l| !l.side_claim) {
        if outcome(ctxs, p, l.lhs, l.rhs, true).holds() {
            continue;
        }
        let singles: Vec<Edit> = edits::candidates(l.rhs, &p.doc.text, &p.notation)
            .into_iter()
            .filter(|e| matches!(e, Edit::FlipSign(_) | Edit::Drop(_) | Edit::FlipIndices(_)))
            .collect();
        for e in singles {
            let (edited, _) = edits::apply(l.rhs, std::slice::from_ref(&e));
            if outcome(ctxs, p, l.lhs, &edited, true).holds() {
                let latex = edits::splice(l.rhs, l.span, &p.doc.text, std::slice::from_ref(&e));
                r.corrections.push(Correction {
                    line: l.index,
                    edits: vec![edits::describe(l.rhs, &p.doc.text, &e)],
                    printed: l.latex.clone(),
                    latex: latex.trim().to_string(),
                    holds_on_fresh_samples: outcome(fresh, p, l.lhs, &edited, true).holds(),
                    reread: false,
                    reading: None,
                    preferred: true,
                });
            }
        }
    }
}

fn gamma_profile(lines: &[Line], p: &Program, ctxs: &[TensorCtx]) -> Vec<GammaBin> {
    let edges = [1.0, 3.0, 10.0, 30.0, 100.0 + 1e-9];
    edges
        .windows(2)
        .map(|w| {
            let in_bin: Vec<&TensorCtx> = ctxs.iter().filter(|c| c.gamma >= w[0] && c.gamma < w[1]).collect();
            let (mut abs, mut rel) = (0.0f64, 0.0f64);
            for c in &in_bin {
                for l in lines {
                    if let Ok((r, a)) = residual(c, p, l.lhs, l.rhs) {
                        abs = abs.max(a);
                        rel = rel.max(r);
                    }
                }
            }
            GammaBin { lo: w[0], hi: w[1].floor(), samples: in_bin.len(), max_abs_residual: abs, max_rel_residual: rel }
        })
        .collect()
}
