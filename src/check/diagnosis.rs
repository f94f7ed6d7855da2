//! Small edits of a printed line, searched for the ones under which it holds: flip one
//! term's sign, drop one term, multiply one term by a factor already present nearby (γ, τ,
//! σ_i and their inverses), replace a particle factor by another of the same line,
//! replace |v| by v⃗, or read ∇ as the particle-position gradient.

use crate::catalogue::Line;
use crate::catalogue::terms::{G, K, P, Term};

use super::lines::Variant;

#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    FlipSign(usize),
    Drop(usize),
    Multiply(usize, G),
    MultiplyParticle(usize, P),
    Substitute(usize, P, P),
    SpeedToVelocity(usize),
    ParticleGradient,
}

const GLOBAL_POOL: [G; 4] = [G::Gamma, G::InvGamma, G::Tau, G::InvTau];
const PARTICLE_POOL: [P; 2] = [P::SigmaI, P::InvSigmaI];

impl Edit {
    /// In words, with the 1-based term number.
    pub fn describe(&self, line: &Line) -> String {
        let t = |k: &usize| format!("term {} ({})", k + 1, line.terms[*k].latex);
        match self {
            Edit::FlipSign(k) => format!("flip the sign of {}", t(k)),
            Edit::Drop(k) => format!("drop {}", t(k)),
            Edit::Multiply(k, g) => format!("multiply {} by {}", t(k), g.latex()),
            Edit::MultiplyParticle(k, p) => {
                format!("multiply the summand of {} by {}", t(k), p.latex())
            }
            Edit::Substitute(k, from, to) => {
                format!("in {} replace {} by {}", t(k), from.latex(), to.latex())
            }
            Edit::SpeedToVelocity(k) => format!(r"in {} replace |\vec{{v}}| by \vec{{v}} (a dot product)", t(k)),
            Edit::ParticleGradient => {
                r"read \nabla W as the gradient with respect to the particle position \mathbf{r}_i".to_string()
            }
        }
    }
}

/// Every single edit that applies to `line`.
pub fn candidate_edits(line: &Line) -> Vec<Edit> {
    let mut out = Vec::new();
    let in_line: Vec<P> =
        line.terms.iter().filter_map(|t| t.sum.as_ref()).flat_map(|(ps, _)| ps.iter().copied()).collect();
    for (k, t) in line.terms.iter().enumerate() {
        out.push(Edit::FlipSign(k));
        if line.terms.len() > 1 {
            out.push(Edit::Drop(k));
        }
        if t.app.is_some() {
            continue;
        }
        out.extend(GLOBAL_POOL.iter().map(|g| Edit::Multiply(k, *g)));
        if let Some((ps, kernel)) = &t.sum {
            out.extend(PARTICLE_POOL.iter().map(|p| Edit::MultiplyParticle(k, *p)));
            for from in ps {
                for to in &in_line {
                    if to != from && !ps.contains(to) {
                        out.push(Edit::Substitute(k, *from, *to));
                    }
                }
            }
            if *kernel == K::SpeedRadialW {
                out.push(Edit::SpeedToVelocity(k));
            }
        }
    }
    if line.terms.iter().any(|t| t.sum.as_ref().is_some_and(|(_, k)| k.has_gradient())) {
        out.push(Edit::ParticleGradient);
    }
    out
}

/// `line` with `edits` applied (term indices refer to the original line).
pub fn apply(line: &Line, edits: &[Edit]) -> Variant {
    let mut terms: Vec<Option<Term>> = line.terms.iter().cloned().map(Some).collect();
    let mut particle_gradient = false;
    for e in edits {
        match e {
            Edit::FlipSign(k) => {
                if let Some(t) = &mut terms[*k] {
                    t.sign = -t.sign;
                }
            }
            Edit::Drop(k) => terms[*k] = None,
            Edit::Multiply(k, g) => {
                if let Some(t) = &mut terms[*k] {
                    t.globals.push(*g);
                    t.latex = format!(r"{} \left[{}\right]", g.latex(), t.latex);
                }
            }
            Edit::MultiplyParticle(k, p) => {
                if let Some(t) = &mut terms[*k] {
                    if let Some((ps, _)) = &mut t.sum {
                        ps.push(*p);
                    }
                    t.latex = render(t);
                }
            }
            Edit::Substitute(k, from, to) => {
                if let Some(t) = &mut terms[*k] {
                    if let Some((ps, _)) = &mut t.sum {
                        for p in ps.iter_mut().filter(|p| *p == from) {
                            *p = *to;
                        }
                    }
                    t.latex = render(t);
                }
            }
            Edit::SpeedToVelocity(k) => {
                if let Some(t) = &mut terms[*k] {
                    if let Some((_, kernel)) = &mut t.sum {
                        *kernel = K::VelDotGradW;
                    }
                    t.latex = render(t);
                }
            }
            Edit::ParticleGradient => particle_gradient = true,
        }
    }
    let terms: Vec<Term> = terms.into_iter().flatten().collect();
    let mut edited = Line { terms, ..line.clone() };
    edited.latex = render_line(&edited.terms);
    Variant { line: edited, particle_gradient }
}

/// A term's LaTeX from its structure (used once an edit has changed it).
pub fn render(t: &Term) -> String {
    let mut parts: Vec<String> = t.globals.iter().map(|g| g.latex().to_string()).collect();
    if let Some((ps, k)) = &t.sum {
        let factors: Vec<&str> = ps.iter().map(|p| p.latex()).collect();
        parts.push(format!(r"\sum_i \nu_i {} {}", factors.join(" "), k.latex()));
    }
    parts.join(" ")
}

pub fn render_line(terms: &[Term]) -> String {
    let mut s = String::new();
    for (i, t) in terms.iter().enumerate() {
        let sign = if t.sign < 0.0 {
            "-"
        } else if i > 0 {
            "+"
        } else {
            ""
        };
        if i > 0 {
            s.push(' ');
        }
        s.push_str(sign);
        if !sign.is_empty() {
            s.push(' ');
        }
        s.push_str(&t.latex);
    }
    if s.is_empty() { "0".into() } else { s }
}

/// The edit sets (single edits first; pairs only where no single edit works) under which
/// `holds` accepts the edited line.
pub fn search(line: &Line, holds: impl Fn(&Variant) -> bool + Sync) -> Vec<Vec<Edit>> {
    use rayon::prelude::*;
    let singles = candidate_edits(line);
    let found: Vec<Vec<Edit>> =
        singles.par_iter().filter(|e| holds(&apply(line, std::slice::from_ref(e)))).map(|e| vec![e.clone()]).collect();
    if !found.is_empty() {
        return found;
    }
    let pairs: Vec<(usize, usize)> =
        (0..singles.len()).flat_map(|a| (a + 1..singles.len()).map(move |b| (a, b))).collect();
    pairs
        .par_iter()
        .filter(|(a, b)| !conflicting(&singles[*a], &singles[*b]))
        .map(|(a, b)| vec![singles[*a].clone(), singles[*b].clone()])
        .filter(|edits| holds(&apply(line, edits)))
        .collect()
}

/// Pairs that are no edit (flip twice) or where one undoes the other's term.
fn conflicting(a: &Edit, b: &Edit) -> bool {
    let term = |e: &Edit| match e {
        Edit::FlipSign(k)
        | Edit::Drop(k)
        | Edit::Multiply(k, _)
        | Edit::MultiplyParticle(k, _)
        | Edit::Substitute(k, _, _)
        | Edit::SpeedToVelocity(k) => Some(*k),
        Edit::ParticleGradient => None,
    };
    matches!((a, b), (Edit::Drop(_), _) | (_, Edit::Drop(_))) && term(a) == term(b)
}
