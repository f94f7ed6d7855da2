//! Small edits of a parsed line, applied to the tree (to evaluate) and to the printed text
//! (to propose): flip the sign of one summand, drop one, multiply or divide one by a factor
//! printed nearby (γ, τ, σ_i, as the notation lists them), |v⃗| → v⃗, ∂τX → X, and the
//! particle-position reading of ∇. The text edit is the smallest splice of the printed
//! line in the author's own spelling: a factor joins a fraction's denominator, or raises
//! the power it already has there (`\tau \gamma_\alpha` → `\tau \gamma_\alpha^2`).

use crate::read::expr::{ParticleQ, format_num};
use crate::read::notation::Notation;
use crate::read::{Expr, Kind, Span};

/// A path from the root: child indices (as `Expr::children` orders them).
pub type Path = Vec<usize>;

#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    FlipSign(Summand),
    Drop(Summand),
    Multiply(Summand, Factor),
    Divide(Summand, Factor),
    /// |v⃗| → v⃗ at this node.
    StripAbs(Path),
    /// ∂τX → X at this node.
    StripDeriv(Path),
    ParticleGradient,
    /// ∂_μ ↔ D_μ at this node (a Christoffel term missing or extra); the covariant symbol is
    /// the notation's first.
    SwapCovariant(Path, String),
    /// Every index of this tensor, or the operator's index, moved to the other position
    /// (g^{μν} ↔ g_{μν}, ∂^μ ↔ ∂_μ).
    FlipIndices(Path),
}

/// Summand `term` of the sum at `sum` (None: the whole side, which is no sum).
#[derive(Clone, Debug, PartialEq)]
pub struct Summand {
    pub sum: Option<Path>,
    pub term: usize,
}

/// A factor to multiply by: its tree (a particle factor's sum variable is filled in when
/// applied) and its printed spelling.
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    pub expr: Kind,
    pub latex: String,
}

fn node<'a>(root: &'a Expr, path: &[usize]) -> &'a Expr {
    path.iter().fold(root, |e, &k| e.children()[k])
}

fn node_mut<'a>(root: &'a mut Expr, path: &[usize]) -> &'a mut Expr {
    let mut e = root;
    for &k in path {
        e = child_mut(e, k);
    }
    e
}

fn child_mut(e: &mut Expr, k: usize) -> &mut Expr {
    e.children_mut().swap_remove(k)
}

/// Sums whose summands are edit sites: reached through products, sums, numerators, sum
/// bodies, derivative operands and tuples (not inside kernels, norms, powers, roots or
/// denominators, where a sum is part of one quantity).
fn sites(e: &Expr, path: &mut Path, out: &mut Vec<Path>) {
    let descend: Vec<usize> = match &e.kind {
        Kind::Sum(ts) => {
            out.push(path.clone());
            (0..ts.len()).collect()
        }
        Kind::Prod(fs) | Kind::Tuple(fs) => (0..fs.len()).collect(),
        Kind::Frac(..) => vec![0],
        Kind::SphSum { .. }
        | Kind::IndexSum { .. }
        | Kind::Deriv { .. }
        | Kind::Grad { .. }
        | Kind::Partial { .. }
        | Kind::Covariant { .. }
        | Kind::Div { .. } => vec![0],
        Kind::Dot(..) => vec![0, 1],
        _ => vec![],
    };
    for k in descend {
        path.push(k);
        sites(e.children()[k], path, out);
        path.pop();
    }
}

/// The factors of the notation's diagnosis list printed in `line`, each once, with the
/// spelling of its first occurrence.
pub fn factors(line: &Expr, text: &str, nt: &Notation) -> Vec<Factor> {
    let mut out: Vec<Factor> = Vec::new();
    line.walk(&mut |n| {
        let (wanted, kind) = match &n.kind {
            Kind::Field(k) => (crate::model::FIELD_NAMES[*k], n.kind.clone()),
            Kind::Coord(0) => ("tau", n.kind.clone()),
            Kind::Particle(ParticleQ::Sigma, _) => ("sigma", Kind::Particle(ParticleQ::Sigma, usize::MAX)),
            _ => return,
        };
        if nt.diagnosis.factors.iter().any(|f| f == wanted) && !out.iter().any(|f| f.expr == kind) {
            out.push(Factor { expr: kind, latex: symbol_text(n, text) });
        }
    });
    // Listed factors the line does not print are still candidates (Eq. 317 lacks a 1/τ it
    // never prints), in their plain spelling; not in a tensor identity (a line of tensors
    // and coordinates: a field beside u^μ, as in Eq. 324, is no identity).
    let (mut tensor, mut scalar) = (false, false);
    line.walk(&mut |n| {
        tensor |= matches!(n.kind, Kind::Tensor { .. });
        scalar |= matches!(n.kind, Kind::Field(_) | Kind::FlowField { .. } | Kind::Particle(..));
    });
    let identity = tensor && !scalar;
    for name in nt.diagnosis.factors.iter().filter(|_| !identity) {
        let (kind, latex) = match name.as_str() {
            "tau" => (Kind::Coord(0), r"\tau".to_string()),
            "sigma" => (Kind::Particle(ParticleQ::Sigma, usize::MAX), r"\sigma_i".to_string()),
            field => match crate::read::expr::FIELD_LATEX.iter().position(|(n, _)| *n == field) {
                Some(k) => (Kind::Field(k), crate::read::expr::FIELD_LATEX[k].1.to_string()),
                None => continue,
            },
        };
        if !out.iter().any(|f| f.expr == kind) {
            out.push(Factor { expr: kind, latex });
        }
    }
    out
}

/// The printed symbol of a leaf without a power it may carry (`\gamma_\alpha^2` → `\gamma_\alpha`).
fn symbol_text(n: &Expr, text: &str) -> String {
    let s = &text[n.span.start..n.span.end];
    match s.rfind('^') {
        Some(k) if !s[k..].starts_with("^*") => s[..k].trim_end().to_string(),
        _ => s.to_string(),
    }
}

/// Every single edit that applies to `line`.
pub fn candidates(line: &Expr, text: &str, nt: &Notation) -> Vec<Edit> {
    let mut sums = Vec::new();
    sites(line, &mut Vec::new(), &mut sums);
    let mut summands: Vec<Summand> = Vec::new();
    if !matches!(line.kind, Kind::Sum(_)) {
        summands.push(Summand { sum: None, term: 0 });
    }
    for s in &sums {
        let Kind::Sum(ts) = &node(line, s).kind else { unreachable!() };
        summands.extend((0..ts.len()).map(|t| Summand { sum: Some(s.clone()), term: t }));
    }
    let pool = factors(line, text, nt);
    let mut out = Vec::new();
    for s in &summands {
        out.push(Edit::FlipSign(s.clone()));
        if let Some(p) = &s.sum {
            let Kind::Sum(ts) = &node(line, p).kind else { unreachable!() };
            if can_drop_from(ts.len()) {
                out.push(Edit::Drop(s.clone()));
            }
        }
        let in_sum = first_sum(summand(line, s)).is_some();
        for f in &pool {
            if matches!(f.expr, Kind::Particle(..)) && !in_sum {
                continue;
            }
            out.push(Edit::Multiply(s.clone(), f.clone()));
            out.push(Edit::Divide(s.clone(), f.clone()));
        }
    }
    let mut path = Vec::new();
    strips(line, &mut path, &mut out);
    index_edits(line, &mut Vec::new(), nt, &mut out);
    if offers_particle_gradient(line, nt) {
        out.push(Edit::ParticleGradient);
    }
    out
}

/// A term can be dropped from a sum of more than one (`apply` keeps a one-term sum whole,
/// so offering it there would only add an identity edit to the search).
fn can_drop_from(terms: usize) -> bool {
    terms > 1
}

/// The particle-position reading is an edit where a ∇ sits in a sum and the notation names
/// the alternative (elsewhere it changes nothing: an identity edit, only time).
fn offers_particle_gradient(line: &Expr, nt: &Notation) -> bool {
    crate::check::program::has_gradient_in_sum(line) && nt.gradient.alternative.is_some()
}

fn strips(e: &Expr, path: &mut Path, out: &mut Vec<Edit>) {
    match &e.kind {
        Kind::Abs(inner) if matches!(inner.kind, Kind::Particle(ParticleQ::Velocity, _)) => {
            out.push(Edit::StripAbs(path.clone()))
        }
        Kind::Deriv { .. } => out.push(Edit::StripDeriv(path.clone())),
        _ => {}
    }
    for (k, c) in e.children().into_iter().enumerate() {
        path.push(k);
        strips(c, path, out);
        path.pop();
    }
}

/// The index edits: ∂_μ ↔ D_μ on one operator, one factor's indices moved to the other
/// position (a tensor the notation declares, or an operator's index).
fn index_edits(e: &Expr, path: &mut Path, nt: &Notation, out: &mut Vec<Edit>) {
    match &e.kind {
        Kind::Partial { .. } => {
            if let Some(d) = nt.index_notation.covariant.first() {
                out.push(Edit::SwapCovariant(path.clone(), d.clone()));
            }
            out.push(Edit::FlipIndices(path.clone()));
        }
        Kind::Covariant { .. } => {
            out.push(Edit::SwapCovariant(path.clone(), "\\partial".into()));
            out.push(Edit::FlipIndices(path.clone()));
        }
        Kind::Tensor { .. } => out.push(Edit::FlipIndices(path.clone())),
        _ => {}
    }
    for (k, c) in e.children().into_iter().enumerate() {
        path.push(k);
        index_edits(c, path, nt, out);
        path.pop();
    }
}

fn summand<'a>(line: &'a Expr, s: &Summand) -> &'a Expr {
    match &s.sum {
        None => line,
        Some(p) => node(line, p).children()[s.term],
    }
}

/// The outermost SPH sum among a summand's product factors.
fn first_sum(e: &Expr) -> Option<&Expr> {
    match &e.kind {
        Kind::SphSum { .. } => Some(e),
        Kind::Prod(fs) => fs.iter().find_map(first_sum),
        _ => None,
    }
}

fn first_sum_path(e: &Expr) -> Option<Path> {
    match &e.kind {
        Kind::SphSum { .. } => Some(Vec::new()),
        Kind::Prod(fs) => fs.iter().enumerate().find_map(|(k, f)| {
            first_sum_path(f).map(|mut p| {
                p.insert(0, k);
                p
            })
        }),
        _ => None,
    }
}

/// `line` with `edits` applied; the second value says whether ∇ is read at the particle.
/// Paths refer to the printed tree: the tree is rebuilt bottom-up, each node taking the
/// edits addressed to it after its children are rebuilt.
pub fn apply(line: &Expr, edits: &[Edit]) -> (Expr, bool) {
    let particle_gradient = edits.contains(&Edit::ParticleGradient);
    let mut e = rebuild(line, &mut Vec::new(), edits);
    for ed in edits {
        match ed {
            Edit::FlipSign(Summand { sum: None, .. }) => {
                let span = e.span;
                e = Expr::new(Kind::Sum(vec![(true, e)]), span);
            }
            Edit::Multiply(Summand { sum: None, .. }, f) | Edit::Divide(Summand { sum: None, .. }, f) => {
                e = multiply(e, f, matches!(ed, Edit::Divide(..)));
            }
            _ => {}
        }
    }
    (e, particle_gradient)
}

fn rebuild(e: &Expr, path: &mut Path, edits: &[Edit]) -> Expr {
    let mut out = e.clone();
    let n = e.children().len();
    for k in 0..n {
        path.push(k);
        let child = rebuild(e.children()[k], path, edits);
        path.pop();
        *child_mut(&mut out, k) = child;
    }
    let here = |s: &Summand| s.sum.as_deref() == Some(path.as_slice());
    let mut drops = Vec::new();
    for ed in edits {
        match ed {
            Edit::Multiply(s, f) | Edit::Divide(s, f) if here(s) => {
                let t = child_mut(&mut out, s.term);
                let old = std::mem::replace(t, Expr::new(Kind::Num(0.0), Span::default()));
                *t = multiply(old, f, matches!(ed, Edit::Divide(..)));
            }
            Edit::FlipSign(s) if here(s) => {
                if let Kind::Sum(ts) = &mut out.kind {
                    ts[s.term].0 = !ts[s.term].0;
                }
            }
            Edit::Drop(s) if here(s) => drops.push(s.term),
            Edit::StripAbs(p) | Edit::StripDeriv(p) if p == path => {
                out = child_mut(&mut out, 0).clone();
            }
            Edit::SwapCovariant(p, op) if p == path => {
                out.kind = match std::mem::replace(&mut out.kind, Kind::Num(0.0)) {
                    Kind::Partial { of, index } => Kind::Covariant { of, index, op: op.clone() },
                    Kind::Covariant { of, index, .. } => Kind::Partial { of, index },
                    other => other,
                };
            }
            Edit::FlipIndices(p) if p == path => match &mut out.kind {
                Kind::Partial { index, .. } | Kind::Covariant { index, .. } => index.up = !index.up,
                Kind::Tensor { indices, .. } => indices.iter_mut().for_each(|i| i.1 = !i.1),
                _ => {}
            },
            _ => {}
        }
    }
    drops.sort_unstable_by(|a, b| b.cmp(a));
    if let Kind::Sum(ts) = &mut out.kind {
        for t in drops {
            if ts.len() > 1 {
                ts.remove(t);
            }
        }
    }
    out
}

/// `target` times (or over) the factor; a particle factor joins the body of the summand's
/// outermost sum, bound to that sum's particle.
fn multiply(mut target: Expr, f: &Factor, divide: bool) -> Expr {
    let mut kind = f.expr.clone();
    let spot: &mut Expr = if let Kind::Particle(q, _) = kind {
        let Some(path) = first_sum_path(&target) else { return target };
        let sum = node_mut(&mut target, &path);
        let Kind::SphSum { var, .. } = sum.kind else { unreachable!() };
        kind = Kind::Particle(q, var);
        return {
            let body = child_mut(sum, 0);
            let old = std::mem::replace(body, Expr::new(Kind::Num(0.0), Span::default()));
            *body = wrap(old, kind, divide);
            target
        };
    } else {
        &mut target
    };
    let old = std::mem::replace(spot, Expr::new(Kind::Num(0.0), Span::default()));
    wrap(old, kind, divide)
}

fn wrap(old: Expr, kind: Kind, divide: bool) -> Expr {
    let span = old.span;
    let factor = Expr::new(kind, span);
    let factor = if divide {
        Expr::new(Kind::Frac(Box::new(Expr::new(Kind::Num(1.0), span)), Box::new(factor)), span)
    } else {
        factor
    };
    Expr::new(Kind::Prod(vec![factor, old]), span)
}

/// Whether two edits conflict (the same summand dropped and edited).
pub fn conflicting(a: &Edit, b: &Edit) -> bool {
    let target = |e: &Edit| match e {
        Edit::FlipSign(s) | Edit::Drop(s) | Edit::Multiply(s, _) | Edit::Divide(s, _) => Some(s.clone()),
        _ => None,
    };
    let drop = |e: &Edit| matches!(e, Edit::Drop(_));
    (drop(a) || drop(b)) && target(a).is_some() && target(a) == target(b)
        || matches!((a, b), (Edit::Multiply(s, f), Edit::Divide(t, g)) | (Edit::Divide(s, f), Edit::Multiply(t, g)) if s == t && f == g)
}

/// In words, against the printed line.
pub fn describe(line: &Expr, text: &str, ed: &Edit) -> String {
    let term = |s: &Summand| {
        let t = summand(line, s);
        format!("`{}`", text[t.span.start..t.span.end].trim())
    };
    let at = |p: &Path| {
        let n = node(line, p);
        format!("`{}`", &text[n.span.start..n.span.end])
    };
    match ed {
        Edit::FlipSign(s) => format!("flip the sign of {}", term(s)),
        Edit::Drop(s) => format!("drop {}", term(s)),
        Edit::Multiply(s, f) => format!("multiply {} by {}", term(s), f.latex),
        Edit::Divide(s, f) => format!("divide {} by {}", term(s), f.latex),
        Edit::StripAbs(p) => {
            let n = node(line, p);
            let inner = n.children()[0];
            format!("replace {} by `{}` (a vector)", at(p), &text[inner.span.start..inner.span.end])
        }
        Edit::StripDeriv(p) => {
            let n = node(line, p);
            let inner = n.children()[0];
            format!("replace {} by `{}`", at(p), &text[inner.span.start..inner.span.end])
        }
        Edit::ParticleGradient => {
            "read \\nabla inside the sums as the gradient with respect to the particle position \\mathbf{r}_i".into()
        }
        Edit::SwapCovariant(p, op) => {
            let n = node(line, p);
            let what = if matches!(n.kind, Kind::Partial { .. }) {
                "the covariant derivative"
            } else {
                "the partial derivative"
            };
            format!("replace the operator of {} by {what} `{op}`", at(p))
        }
        Edit::FlipIndices(p) => format!("move the indices of {} to the other position", at(p)),
    }
}

/// A replacement of `text[start..end]`.
#[derive(Clone, Debug)]
struct Splice {
    start: usize,
    end: usize,
    with: String,
}

/// The printed side `side` (a span of `text`) with the edits spliced in.
pub fn splice(line: &Expr, side: Span, text: &str, edits: &[Edit]) -> String {
    let mut splices: Vec<Splice> = Vec::new();
    for ed in edits {
        splices.extend(splices_for(line, side, text, ed));
    }
    splices.sort_by(|a, b| b.start.cmp(&a.start).then(b.end.cmp(&a.end)));
    let mut out = text[side.start..side.end].to_string();
    for s in splices {
        let (a, b) = (s.start - side.start, s.end - side.start);
        if a <= b && b <= out.len() {
            out.replace_range(a..b, &s.with);
        }
    }
    // The first summand dropped and the next one's `-` flipped leave a leading `+`.
    match out.trim_start().strip_prefix('+') {
        Some(rest) => rest.trim_start().to_string(),
        None => out,
    }
}

/// Where the sign of summand `s` is printed: Some(offset of '+'/'-') or None (no sign).
fn sign_at(line: &Expr, text: &str, side: Span, s: &Summand) -> Option<usize> {
    let t = summand(line, s);
    let before = text[side.start..t.span.start].trim_end();
    let k = side.start + before.len();
    (k > side.start && matches!(text.as_bytes()[k - 1], b'+' | b'-')).then(|| k - 1)
}

fn splices_for(line: &Expr, side: Span, text: &str, ed: &Edit) -> Vec<Splice> {
    let ins = |at: usize, with: String| Splice { start: at, end: at, with };
    match ed {
        Edit::FlipSign(s) => {
            let t = summand(line, s);
            match sign_at(line, text, side, s) {
                Some(k) if text.as_bytes()[k] == b'+' => vec![Splice { start: k, end: k + 1, with: "-".into() }],
                Some(k) => {
                    let first = s.term == 0 && s.sum.as_ref().is_none_or(|p| node(line, p).span.start <= k);
                    if first {
                        // A leading minus (a sign within the sum's span, after a bracket, say) goes away.
                        let end = k + 1 + text[k + 1..].len() - text[k + 1..].trim_start().len();
                        vec![Splice { start: k, end, with: String::new() }]
                    } else {
                        vec![Splice { start: k, end: k + 1, with: "+".into() }]
                    }
                }
                None => vec![ins(t.span.start, "-".into())],
            }
        }
        Edit::Drop(s) => {
            let t = summand(line, s);
            match sign_at(line, text, side, s) {
                // Every summand after the first has its sign printed before it; the space
                // before the sign (after the previous summand) goes with it.
                Some(k) if s.term > 0 => {
                    vec![Splice { start: text[..k].trim_end().len(), end: t.span.end, with: String::new() }]
                }
                _ => {
                    // The first summand: remove up to the next summand, and a '+' before it.
                    let p = s.sum.as_ref().expect("a dropped summand is in a sum");
                    let next = node(line, p).children()[s.term + 1];
                    let mut end = next.span.start;
                    let between = text[t.span.end..end].trim();
                    if between == "+" {
                        return vec![Splice {
                            start: sign_at(line, text, side, s).unwrap_or(t.span.start),
                            end,
                            with: String::new(),
                        }];
                    }
                    end = t.span.end + text[t.span.end..end].find('-').unwrap_or(0);
                    vec![Splice {
                        start: sign_at(line, text, side, s).unwrap_or(t.span.start),
                        end,
                        with: String::new(),
                    }]
                }
            }
        }
        Edit::Multiply(s, f) | Edit::Divide(s, f) => {
            let divide = matches!(ed, Edit::Divide(..));
            let mut t = summand(line, s);
            if matches!(f.expr, Kind::Particle(..)) {
                if let Some(sum) = first_sum(t) {
                    t = sum.children()[0];
                }
            }
            // The factor already printed among the summand's factors: change its power.
            if let Some(sp) = raise_power(t, text, &f.expr, if divide { -1 } else { 1 }) {
                return vec![sp];
            }
            // A fraction among the summand's leading factors takes the factor.
            let frac = match &t.kind {
                Kind::Frac(..) => Some(t),
                Kind::Prod(fs) => fs.iter().find(|f| matches!(f.kind, Kind::Frac(..))),
                _ => None,
            };
            if let Some(fr) = frac {
                let Kind::Frac(num, den) = &fr.kind else { unreachable!() };
                let into = if divide { den } else { num };
                if let Some(sp) = raise_power(into, text, &f.expr, 1) {
                    return vec![sp];
                }
                if !divide {
                    if let Some(sp) = raise_power(den, text, &f.expr, -1) {
                        return vec![sp];
                    }
                }
                if matches!(into.kind, Kind::Num(x) if x == 1.0) {
                    return vec![Splice { start: into.span.start, end: into.span.end, with: f.latex.clone() }];
                }
                return vec![ins(into.span.end, format!(" {}", f.latex))];
            }
            if divide {
                vec![ins(t.span.start, format!("\\frac{{1}}{{{}}} ", f.latex))]
            } else {
                vec![ins(t.span.start, format!("{} ", f.latex))]
            }
        }
        Edit::StripAbs(p) | Edit::StripDeriv(p) => {
            let n = node(line, p);
            let inner = n.children()[0];
            vec![Splice {
                start: n.span.start,
                end: n.span.end,
                with: text[inner.span.start..inner.span.end].to_string(),
            }]
        }
        Edit::ParticleGradient => vec![],
        Edit::SwapCovariant(p, op) => {
            // The operator's own text (`\\partial_\\mu`), before its operand.
            let n = node(line, p);
            let (Kind::Partial { of, index } | Kind::Covariant { of, index, .. }) = &n.kind else { return vec![] };
            vec![Splice { start: n.span.start, end: of.span.start, with: format!("{op}{} ", index.script()) }]
        }
        Edit::FlipIndices(p) => {
            let n = node(line, p);
            match &n.kind {
                Kind::Partial { of, index } | Kind::Covariant { of, index, .. } => {
                    let op = match &n.kind {
                        Kind::Covariant { op, .. } => op.clone(),
                        _ => "\\partial".to_string(),
                    };
                    let flipped = crate::read::expr::FieldIndex { up: !index.up, ..index.clone() };
                    vec![Splice { start: n.span.start, end: of.span.start, with: format!("{op}{} ", flipped.script()) }]
                }
                Kind::Tensor { symbol, indices, .. } => {
                    let flipped: Vec<(String, bool)> = indices.iter().map(|(n, u)| (n.clone(), !*u)).collect();
                    vec![Splice { start: n.span.start, end: n.span.end, with: tensor_latex(symbol, &flipped) }]
                }
                _ => vec![],
            }
        }
    }
}

/// A tensor symbol with its indices, each run of one position in one script
/// (`g^{\mu \nu}`, `\Gamma^{\lambda}_{\mu \nu}`).
fn tensor_latex(symbol: &str, indices: &[(String, bool)]) -> String {
    let mut s = symbol.to_string();
    let mut k = 0;
    while k < indices.len() {
        let up = indices[k].1;
        let run: Vec<&str> = indices[k..].iter().take_while(|i| i.1 == up).map(|i| i.0.as_str()).collect();
        k += run.len();
        // `\mu\nu` as authors write it; a space only where a command meets a letter (`\mu x`).
        let mut names = String::new();
        let mut after_command = false;
        for n in run {
            if after_command && !n.starts_with('\\') {
                names.push(' ');
            }
            names.push_str(n);
            after_command = n.starts_with('\\');
        }
        s += &format!("{}{{{names}}}", if up { "^" } else { "_" });
    }
    s
}

/// In a product (or single factor) `e`, the factor bound like `f`, raised by `by` in its
/// power: `\gamma_\alpha` → `\gamma_\alpha^2`; a power lowered to 0 removes the factor.
fn raise_power(e: &Expr, text: &str, f: &Kind, by: i32) -> Option<Splice> {
    let same = |k: &Kind| match (k, f) {
        (Kind::Particle(a, _), Kind::Particle(b, _)) => a == b,
        (a, b) => a == b,
    };
    let factors: Vec<&Expr> = match &e.kind {
        Kind::Prod(fs) => fs.iter().collect(),
        _ => vec![e],
    };
    for x in factors {
        let (base, power) = match &x.kind {
            Kind::Pow(b, p) => match p.kind {
                Kind::Num(n) if n.fract() == 0.0 => (&**b, n as i32),
                _ => continue,
            },
            k if same(k) => (x, 1),
            _ => continue,
        };
        if !same(&base.kind) {
            continue;
        }
        let spelled = symbol_text(base, text);
        let new = power + by;
        let with = match new {
            0 => {
                if matches!(e.kind, Kind::Prod(_)) {
                    String::new()
                } else {
                    "1".into()
                }
            }
            1 => spelled,
            n if (2..10).contains(&n) => format!("{spelled}^{n}"),
            n => format!("{spelled}^{{{}}}", format_num(n as f64)),
        };
        return Some(Splice { start: x.span.start, end: x.span.end, with });
    }
    None
}
