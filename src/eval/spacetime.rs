//! Index notation on the fields. The coordinates are (τ, x, y, η) and the scene is boost
//! invariant, so every field is independent of η (∂_η X = 0). The metric is Milne's at the
//! field point, g = diag(1, −1, −1, −τ²) — a field of τ like any other, carried as `Num`s
//! with their derivatives — so the Christoffel symbols are computed from its derivatives,
//! Γ^λ_{μν} = ½ g^{λσ}(∂_μ g_{σν} + ∂_ν g_{σμ} − ∂_σ g_{μν}), not typed in, and a
//! covariant derivative adds one Γ term per index of what it acts on.

use super::index::{Index, Indexed};
use super::num::{FieldTensor, Num};
use super::{EvalError, Val};
use crate::read::expr::{FieldIndex, IndexRange};
use crate::read::{Expr, Kind, Span, TensorKind};
use std::collections::BTreeMap;

/// The coordinates' names in components' order, for messages.
pub const COMPONENT_NAMES: [&str; 4] = ["τ", "x", "y", "η"];

/// Derivative part `k` of `n` in (τ, x, y, η): η's is zero (boost invariance).
pub fn d(n: &Num, k: usize) -> Num {
    if k < 3 { n.part(k) } else { Num::constant(0.0).capped(n.order.saturating_sub(1)) }
}

/// The Milne metric at proper time `tau` (a coordinate, with its derivatives): g_{μν} and
/// g^{μν} as arrays of components.
type Gamma = [[[Num; 4]; 4]; 4];
type TauKey = [u64; 27];

fn key_of(n: &Num) -> TauKey {
    let mut k = [0u64; 27];
    let all = [n.v, n.sv]
        .into_iter()
        .chain(n.d)
        .chain(n.sd)
        .chain(n.h.into_iter().flatten())
        .chain(n.sh.into_iter().flatten());
    for (slot, x) in k.iter_mut().zip(all) {
        *slot = x.to_bits();
    }
    k[26] = u64::from(n.order);
    k
}

pub struct Metric {
    pub down: [[Num; 4]; 4],
    pub up: [[Num; 4]; 4],
    /// The τ it is made from (its Christoffel symbols are kept by it).
    tau: Num,
}

impl Metric {
    pub fn milne(tau: &Num) -> Metric {
        let zero = Num::constant(0.0);
        let one = Num::constant(1.0);
        let minus = Num::constant(-1.0);
        let tau2 = tau.mul(tau);
        let diag_down = [one, minus, minus, tau2.neg()];
        let diag_up = [one, minus, minus, tau2.recip().neg()];
        let make = |diag: [Num; 4]| {
            let mut m = [[zero; 4]; 4];
            for (k, x) in diag.into_iter().enumerate() {
                m[k][k] = x;
            }
            m
        };
        Metric { down: make(diag_down), up: make(diag_up), tau: *tau }
    }

    /// The determinant of g_{μν}.
    pub fn determinant(&self) -> Num {
        (0..4).fold(Num::constant(1.0), |acc, k| acc.mul(&self.down[k][k]))
    }

    /// Γ^λ_{μν}, indices (λ up, μ down, ν down) named by `names`.
    pub fn christoffel(&self, names: [String; 3]) -> FieldTensor {
        let gamma = self.christoffel_components();
        let idx = vec![(names[0].clone(), true), (names[1].clone(), false), (names[2].clone(), false)];
        Indexed::from_fn(idx, |at| gamma[at[0]][at[1]][at[2]])
    }

    /// Γ^λ_{μν} = ½ g^{λσ}(∂_μ g_{σν} + ∂_ν g_{σμ} − ∂_σ g_{μν}), every component. The same
    /// metric comes back at every evaluation at a point (a flow's solve evaluates its equations
    /// some twenty times there): the last few are kept per thread, by the bits of the τ the
    /// Milne metric is made from (its value, parts, scales and order).
    fn christoffel_components(&self) -> std::sync::Arc<Gamma> {
        thread_local! {
            static KEPT: std::cell::RefCell<Vec<(TauKey, std::sync::Arc<Gamma>)>> = const { std::cell::RefCell::new(Vec::new()) };
        }
        let key = key_of(&self.tau);
        if let Some(g) = KEPT.with(|k| k.borrow().iter().find(|(k, _)| *k == key).map(|(_, g)| g.clone())) {
            return g;
        }
        let half = Num::constant(0.5);
        let g = &self.down;
        let component = |l: usize, m: usize, n: usize| {
            let mut acc = Num::constant(0.0).capped(g[0][0].order.saturating_sub(1));
            for s in 0..4 {
                let bracket = d(&g[s][n], m).add(&d(&g[s][m], n)).add(&d(&g[m][n], s).neg());
                acc = acc.add(&self.up[l][s].mul(&bracket));
            }
            half.mul(&acc)
        };
        let gamma = std::sync::Arc::new(std::array::from_fn(|l| {
            std::array::from_fn(|m| std::array::from_fn(|n| component(l, m, n)))
        }));
        KEPT.with(|k| {
            let mut k = k.borrow_mut();
            if k.len() >= 8 {
                k.remove(0);
            }
            k.push((key, gamma.clone()));
        });
        gamma
    }

    /// The metric as a tensor with the use's index positions (mixed: δ).
    pub fn tensor(&self, idx: Vec<Index>) -> FieldTensor {
        let (a, b) = (idx[0].1, idx[1].1);
        Indexed::from_fn(idx, |at| match (a, b) {
            (false, false) => self.down[at[0]][at[1]],
            (true, true) => self.up[at[0]][at[1]],
            _ => Num::constant(f64::from(u8::from(at[0] == at[1]))),
        })
    }
}

fn unsupported(span: Span, m: impl Into<String>) -> EvalError {
    EvalError::Unsupported { span, message: m.into() }
}

/// The operand of a covariant derivative with its coordinate-named indices (`V_\eta`,
/// `\partial_\eta T`, `B^{\mu\tau}`) made free under fresh names, and those names with their
/// components: D_μ needs the whole tensor (its Γ terms mix components), so the components are
/// selected after it. The names count each component's occurrences left to right through a
/// product (V_η W^η is rank 2, not a trace) and alike in every term of a sum (V_η + W_η).
pub fn lift_components(e: &Expr) -> Result<(Expr, Vec<(String, usize)>), EvalError> {
    let mut e = e.clone();
    let mut lifted = Vec::new();
    lift(&mut e, &mut BTreeMap::new(), &mut lifted);
    // A component left where an index cannot be free (inside a root, a function, a power, a
    // denominator): its covariant derivative would need the tensor it came from.
    let mut left = None;
    e.walk(&mut |n| {
        let component = match &n.kind {
            Kind::Partial { index, .. } | Kind::Covariant { index, .. } => {
                matches!(index.range, IndexRange::Component(_))
            }
            Kind::Def { indices, .. } => indices.iter().any(|i| matches!(i.range, IndexRange::Component(_))),
            Kind::Tensor { ranges, .. } => ranges.iter().any(|r| matches!(r, Some(IndexRange::Component(_)))),
            _ => false,
        };
        if component && left.is_none() {
            left = Some(n.span);
        }
    });
    match left {
        Some(span) => Err(unsupported(
            span,
            "a coordinate-named index inside a root, function, power or denominator under a covariant derivative: write the index free (V_\\nu) and name the component outside",
        )),
        None => Ok((e, lifted)),
    }
}

fn lift(e: &mut Expr, seen: &mut BTreeMap<usize, usize>, out: &mut Vec<(String, usize)>) {
    let mut rename = |i: &mut FieldIndex, seen: &mut BTreeMap<usize, usize>| {
        if let IndexRange::Component(c) = i.range {
            let k = seen.entry(c).or_insert(0);
            let name = format!("#{c}.{k}");
            *k += 1;
            if !out.iter().any(|(n, _)| *n == name) {
                out.push((name.clone(), c));
            }
            *i = FieldIndex { name, up: i.up, range: IndexRange::Spacetime };
        }
    };
    match &mut e.kind {
        Kind::Sum(ts) => {
            let start = seen.clone();
            let mut end = start.clone();
            for (_, t) in ts.iter_mut() {
                let mut here = start.clone();
                lift(t, &mut here, out);
                for (c, k) in here {
                    let e = end.entry(c).or_insert(0);
                    *e = (*e).max(k);
                }
            }
            *seen = end;
        }
        Kind::Prod(fs) => fs.iter_mut().for_each(|f| lift(f, seen, out)),
        Kind::IndexSum { body, .. } => lift(body, seen, out),
        Kind::Frac(num, _) | Kind::Underbrace(num, _) => lift(num, seen, out),
        Kind::Partial { of, index } | Kind::Covariant { of, index, .. } => {
            rename(index, seen);
            lift(of, seen, out);
        }
        Kind::Def { indices, .. } => indices.iter_mut().for_each(|i| rename(i, seen)),
        Kind::Tensor { indices, ranges, .. } => {
            for (i, r) in indices.iter_mut().zip(ranges.iter_mut()) {
                if let Some(IndexRange::Component(c)) = *r {
                    let mut f = FieldIndex { name: i.0.clone(), up: i.1, range: IndexRange::Component(c) };
                    rename(&mut f, seen);
                    i.0 = f.name;
                    *r = Some(IndexRange::Spacetime);
                }
            }
        }
        _ => {}
    }
}

/// The slots of `t` named in `lifted` fixed at their components (`lift_components`).
pub fn select_lifted(mut t: FieldTensor, lifted: &[(String, usize)]) -> FieldTensor {
    for (name, c) in lifted {
        if let Some(slot) = t.idx.iter().position(|x| x.0 == *name) {
            t = select(&t, slot, *c);
        }
    }
    t
}

/// The name a component index is carried under until it is selected.
fn placeholder(k: usize) -> String {
    format!("#{k}")
}

/// What each printed index becomes while a tensor is built: its own name (a free index), or
/// a placeholder for a component selected afterwards.
pub fn working(indices: &[FieldIndex]) -> Vec<Index> {
    indices
        .iter()
        .enumerate()
        .map(|(k, i)| match i.range {
            IndexRange::Component(_) => (placeholder(k), i.up),
            _ => (i.name.clone(), i.up),
        })
        .collect()
}

/// The printed indices applied to a tensor built over their working names (`working`):
/// spatial slots projected onto (x, y), component slots selected, then repeated names
/// traced (a spatial trace sums over x and y only).
pub fn finish(mut t: FieldTensor, indices: &[FieldIndex], names: &[Index], span: Span) -> Result<Val, EvalError> {
    for (i, n) in indices.iter().zip(names) {
        if i.range == IndexRange::Spatial {
            if let Some(slot) = t.idx.iter().position(|x| x.0 == n.0) {
                t = project_spatial(t, slot);
                // ∂_i ∂_i X: a spatial index twice in one position is the plane's Euclidean
                // sum (δ_ij), so the new slot is moved without a change of its values.
                if t.idx.iter().enumerate().any(|(k, x)| k != slot && *x == t.idx[slot]) {
                    t.idx[slot].1 = !t.idx[slot].1;
                }
            }
        }
    }
    for (i, n) in indices.iter().zip(names) {
        if let IndexRange::Component(c) = i.range {
            if let Some(slot) = t.idx.iter().position(|x| x.0 == n.0) {
                t = select(&t, slot, c);
            }
        }
    }
    Ok(t.traced(span)?.into())
}

/// Whether an index named `name` is printed anywhere in `e` (an operator's, a tensor's, a
/// defined tensor's, a sum's).
pub fn mentions(e: &Expr, name: &str) -> bool {
    let mut found = false;
    e.walk(&mut |n| {
        found |= match &n.kind {
            Kind::Partial { index, .. } | Kind::Covariant { index, .. } | Kind::IndexSum { index, .. } => {
                index.name == name
            }
            Kind::Def { indices, .. } => indices.iter().any(|i| i.name == name),
            Kind::Tensor { indices, .. } => indices.iter().any(|i| i.0 == name),
            _ => false,
        }
    });
    found
}

/// Σ over the free index in `slot`, over the components `comps` (one index fewer).
pub fn sum_slot(t: &FieldTensor, slot: usize, comps: std::ops::Range<usize>) -> FieldTensor {
    let mut acc: Option<FieldTensor> = None;
    for c in comps {
        let part = select(t, slot, c);
        acc = Some(match acc {
            None => part,
            Some(a) => Indexed { idx: a.idx.clone(), c: a.c.iter().zip(&part.c).map(|(x, y)| x.add(y)).collect() },
        });
    }
    acc.expect("a range of components is not empty")
}

/// The components with `slot` = τ or η set to zero (a spatial index runs over x, y).
fn project_spatial(mut t: FieldTensor, slot: usize) -> FieldTensor {
    let stride = 4usize.pow((t.rank() - 1 - slot) as u32);
    for (off, c) in t.c.iter_mut().enumerate() {
        let d = (off / stride) % 4;
        if d == 0 || d == 3 {
            *c = Num::constant(0.0).capped(c.order);
        }
    }
    t
}

/// The tensor with `slot` fixed at component `c` (one index fewer).
fn select(t: &FieldTensor, slot: usize, c: usize) -> FieldTensor {
    let mut idx = t.idx.clone();
    idx.remove(slot);
    Indexed::from_fn(idx, |at| {
        let mut full = at.to_vec();
        full.insert(slot, c);
        *t.get(&full)
    })
}

/// A value as a tensor: a scalar is rank 0; a 2-vector has no index to contract.
fn as_tensor(v: Val, span: Span, what: &str) -> Result<FieldTensor, EvalError> {
    match v {
        Val::S(n) => Ok(Indexed::scalar(n)),
        Val::T(t) => Ok(t),
        Val::V(_) => Err(EvalError::Shape {
            span,
            message: format!("{what} of a 2-vector expression: write it in index notation, or use \\nabla \\cdot"),
        }),
    }
}

/// ∂_μ X (before μ is raised, projected or selected): the new index first.
pub fn partial(x: Val, name: &str, span: Span) -> Result<FieldTensor, EvalError> {
    let t = as_tensor(x, span, "∂")?;
    if t.c.iter().any(|n| !n.exact()) {
        return Err(unsupported(span, super::NOT_DIFFERENTIABLE));
    }
    let mut idx = vec![(name.to_string(), false)];
    idx.extend(t.idx.iter().cloned());
    Ok(Indexed::from_fn(idx, |at| d(&t.c[super::index::flatten(&at[1..])], at[0])))
}

/// D_μ X: ∂_μ X plus Γ^a_{μλ} X^{…λ…} for each upper index a of X, minus Γ^λ_{μb} X_{…λ…}
/// for each lower index b (the new index first, lower).
pub fn covariant(x: Val, name: &str, g: &Metric, span: Span) -> Result<FieldTensor, EvalError> {
    let t = as_tensor(x, span, "D")?;
    let mut out = partial(Val::T(t.clone()), name, span)?;
    if t.rank() == 0 {
        return Ok(out);
    }
    let gamma = g.christoffel(["#l".into(), "#m".into(), "#n".into()]);
    let r = t.rank();
    let mut at_x = vec![0usize; r];
    for (off, c) in out.c.iter_mut().enumerate() {
        let mut at = vec![0usize; r + 1];
        super::index::unflatten(off, &mut at);
        let m = at[0];
        for (s, (_, up)) in t.idx.iter().enumerate() {
            for l in 0..4 {
                at_x.copy_from_slice(&at[1..]);
                at_x[s] = l;
                let g = if *up { gamma.get(&[at[1 + s], m, l]) } else { gamma.get(&[l, m, at[1 + s]]) };
                // Most of Milne's Γ vanish with all their parts and scales: their terms add nothing.
                if g.is_zero() {
                    continue;
                }
                let x = t.get(&at_x);
                let term = if *up { g.mul(x) } else { g.mul(x).neg() };
                *c = c.add(&term);
            }
        }
    }
    Ok(out)
}

/// Slot 0 raised through g^{μν} (for ∂^μ, D^μ).
pub fn raise_first(t: FieldTensor, g: &Metric) -> FieldTensor {
    t.moved(0, true, &g.up)
}

/// A use's indices with their ranges on the fields (each must be declared).
pub fn field_indices(
    symbol: &str,
    indices: &[(String, bool)],
    ranges: &[Option<IndexRange>],
    span: Span,
) -> Result<Vec<FieldIndex>, EvalError> {
    let mut fi = Vec::with_capacity(indices.len());
    for ((name, up), range) in indices.iter().zip(ranges) {
        let Some(range) = range else {
            return Err(unsupported(
                span,
                format!(
                    "`{name}` in `{symbol}` is not an index the notation's index notation declares (on the fields)"
                ),
            ));
        };
        fi.push(FieldIndex { name: name.clone(), up: *up, range: *range });
    }
    Ok(fi)
}

/// A flow's four-velocity u^μ (components (u^τ, u^x, u^y, 0)) with the use's index: lowered
/// through the metric where it is printed down.
pub fn velocity(
    u: &[Num; 4],
    symbol: &str,
    indices: &[(String, bool)],
    ranges: &[Option<IndexRange>],
    g: &Metric,
    span: Span,
) -> Result<Val, EvalError> {
    let fi = field_indices(symbol, indices, ranges, span)?;
    let work = working(&fi);
    let mut t = Indexed::from_fn(vec![(work[0].0.clone(), true)], |at| u[at[0]]);
    if !work[0].1 {
        t = t.moved(0, false, &g.down);
    }
    finish(t, &fi, &work, span)
}

/// A tensor of the notation at the field point, with the use's indices.
pub fn symbol(
    kind: TensorKind,
    symbol: &str,
    indices: &[(String, bool)],
    ranges: &[Option<IndexRange>],
    g: &Metric,
    span: Span,
) -> Result<Val, EvalError> {
    let fi = field_indices(symbol, indices, ranges, span)?;
    let work = working(&fi);
    let t = match kind {
        TensorKind::Metric => g.tensor(work.clone()),
        TensorKind::Kronecker => {
            if work[0].1 == work[1].1 {
                return Err(unsupported(
                    span,
                    format!(
                        "`{symbol}` with both indices {}: the Kronecker delta is δ^μ_ν (g_{{μν}} lowers both)",
                        if work[0].1 { "upper" } else { "lower" }
                    ),
                ));
            }
            Indexed::from_fn(work.clone(), |at| Num::constant(f64::from(u8::from(at[0] == at[1]))))
        }
        TensorKind::Christoffel => {
            let names = [work[0].0.clone(), work[1].0.clone(), work[2].0.clone()];
            let natural = g.christoffel(names);
            // Γ's natural positions are (up, down, down); others move through the metric.
            let mut t = natural;
            for (k, (_, up)) in work.iter().enumerate() {
                if t.idx[k].1 != *up {
                    t = t.moved(k, *up, if *up { &g.up } else { &g.down });
                }
            }
            t
        }
        TensorKind::Velocity | TensorKind::Defined => {
            return Err(unsupported(
                span,
                format!(
                    "`{symbol}` at the field point: the scene model has no four-velocity field (its fields are T, s, s*, σ*, ṽ and γ; ṽ is a speed), so {symbol} is read only in tensor identities"
                ),
            ));
        }
    };
    finish(t, &fi, &work, span)
}
