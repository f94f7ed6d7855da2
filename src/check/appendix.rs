//! The checker for the transcribed Appendix A lines: each against its truth and the line
//! before, over random timelike u in two metrics, with the residual profile as γ grows.

use super::lines::{absolute_residual, relative_residual, relative_step, tolerance};
use super::samples::Samples;
use super::verify::{EquationReport, GammaBin, LineReport, Verdict};
use crate::catalogue::appendix_a::AppCtx;
use crate::catalogue::{Check, Domain, Entry, Group, Line};

fn worst(line: &Line, ctxs: &[AppCtx]) -> f64 {
    ctxs.iter().map(|c| relative_residual(line, c)).fold(0.0, f64::max)
}

pub fn check_entry(entry: &Entry, samples: &Samples, _fresh: &Samples) -> EquationReport {
    let mut r = EquationReport::new(entry.id, entry.numbered, Group::AppendixA, entry.latex, Domain::Projector);
    r.claim = entry.claim.to_string();
    r.reading = entry.reading.to_string();
    let Check::Lines(lines) = &entry.check;
    let ctxs = &samples.projector;
    r.samples = ctxs.len();
    let mut worst_all = 0.0f64;
    for (k, line) in lines.iter().enumerate() {
        let w = worst(line, ctxs);
        worst_all = worst_all.max(w);
        let chained = k > 0 && !line.side_claim;
        let consistent = chained.then(|| ctxs.iter().all(|c| relative_step(&lines[k - 1], line, c) <= tolerance()));
        r.lines.push(LineReport {
            index: k + 1,
            latex: line.latex.clone(),
            side_claim: line.side_claim,
            holds: w <= tolerance(),
            checkable: true,
            max_rel_residual: w,
            consistent_with_previous: consistent,
            note: None,
        });
    }
    r.max_rel_residual = Some(worst_all);
    r.verdict = if r.lines.iter().all(|l| l.holds) { Verdict::Holds } else { Verdict::Fails };
    r.enters = r.lines.iter().find(|l| !l.holds).map(|l| l.index);
    r.gamma_profile = gamma_profile(lines, ctxs);
    r
}

fn gamma_profile(lines: &[Line], ctxs: &[AppCtx]) -> Vec<GammaBin> {
    let edges = [1.0, 3.0, 10.0, 30.0, 100.0 + 1e-9];
    edges
        .windows(2)
        .map(|w| {
            let in_bin: Vec<_> = ctxs.iter().filter(|c| c.gamma >= w[0] && c.gamma < w[1]).collect();
            let (mut abs, mut rel) = (0.0f64, 0.0f64);
            for c in &in_bin {
                for l in lines {
                    abs = abs.max(absolute_residual(l, c));
                    rel = rel.max(relative_residual(l, c));
                }
            }
            GammaBin { lo: w[0], hi: w[1].floor(), samples: in_bin.len(), max_abs_residual: abs, max_rel_residual: rel }
        })
        .collect()
}
