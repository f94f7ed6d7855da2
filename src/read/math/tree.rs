//! Predicates on bound trees that the reader and the evaluator share: whether a sum's
//! summand is kernel-weighted (zero outside the point's support), whether an expression
//! depends on the field point, whether it is a function of the thermodynamic state alone.

use super::expr::{Expr, Kind, ParticleQ};
use super::notation::Notation;
use super::symbols::{Entry, SubPattern, Symbols};

/// A function of the thermodynamic state alone: the state's fields, EOS constants, numbers,
/// the defined symbols that are, and derivatives along the EOS.
pub fn is_thermo(e: &Expr, nt: &Notation, syms: &Symbols) -> bool {
    {
        let mut ok = true;
        e.walk(&mut |n| match &n.kind {
            Kind::Field(k) => ok &= nt.eos.state.iter().any(|f| f == crate::model::FIELD_NAMES[*k]),
            Kind::Def { key, args, .. } => {
                ok &= args.is_empty() && syms.entries.iter().any(|x| &x.key == key && x.thermo)
            }
            Kind::Num(_)
            | Kind::Constant { .. }
            | Kind::Sum(_)
            | Kind::Prod(_)
            | Kind::Frac(..)
            | Kind::Pow(..)
            | Kind::Sqrt(_)
            | Kind::EosDeriv
            | Kind::ThermoDeriv { .. } => {}
            _ => ok = false,
        });
        ok
    }
}

/// The literal subscript a defined symbol's name carries (the `_s` of c_s), as printed.
pub(super) fn literal_sub(e: &Entry) -> String {
    match &e.sub {
        SubPattern::Literal(l) => format!("_{{{l}}}"),
        _ => String::new(),
    }
}

/// A bracket's text as the notation keys it: no \\left, \\right or spaces.
pub(super) fn squash(s: &str) -> String {
    s.replace("\\left", "").replace("\\right", "").chars().filter(|c| !c.is_whitespace()).collect()
}

/// The summand carries the kernel of its own particle centred on the field point,
/// W(|r − r_i|), as a factor: only then is it zero outside the point's support (a kernel
/// between two particles, W(|r_j − r_i|), is not).
pub(super) fn kernel_weighted(e: &Expr, var: usize) -> bool {
    match &e.kind {
        Kind::Prod(fs) => fs.iter().any(|f| kernel_weighted(f, var)),
        Kind::Dot(a, b) => kernel_weighted(a, var) || kernel_weighted(b, var),
        Kind::Grad { of, .. } => kernel_weighted(of, var),
        Kind::Kernel(arg) => separates_point_from(arg, var),
        Kind::Frac(a, _) => kernel_weighted(a, var),
        Kind::Sum(ts) => ts.iter().all(|(_, t)| kernel_weighted(t, var)),
        Kind::SphSum { body, .. } => kernel_weighted(body, var),
        _ => false,
    }
}

/// |r − r_i| or |r_i − r| (or the difference without bars) for the particle `var`.
pub(super) fn separates_point_from(arg: &Expr, var: usize) -> bool {
    let d = match &arg.kind {
        Kind::Abs(inner) => inner.as_ref(),
        _ => arg,
    };
    let Kind::Sum(ts) = &d.kind else { return false };
    let point = |e: &Expr| matches!(e.kind, Kind::Point);
    let particle = |e: &Expr| matches!(e.kind, Kind::Particle(ParticleQ::Position, v) if v == var);
    match ts.as_slice() {
        [(na, a), (nb, b)] => na != nb && (point(a) && particle(b) || particle(a) && point(b)),
        _ => false,
    }
}

/// Whether `e` depends on the field point other than through a particle (a quantity at a
/// particle's position, T_a, or a symbol defined from particles, W_{ab}, does not).
pub(super) fn depends_on_field_point(e: &Expr) -> bool {
    match &e.kind {
        Kind::Field(_) | Kind::Point | Kind::Coord(1 | 2) | Kind::EosDeriv | Kind::ThermoDeriv { .. } => true,
        Kind::Def { args, .. } => args.is_empty(),
        Kind::At { .. } => false,
        _ => e.children().into_iter().any(depends_on_field_point),
    }
}

/// The free indices of an expression of index notation on the fields, as printed (name and
/// position, sorted; coordinate-named components are not free): a repeated name, once up and
/// once down (or a spatial one twice), is contracted. None where the terms of a sum disagree
/// (the evaluator names that).
pub fn free_indices(e: &Expr) -> Option<Vec<(String, bool)>> {
    use super::notation::IndexRange;
    let own = |name: &str, up: bool, range: Option<IndexRange>| match range {
        Some(IndexRange::Component(_)) => None,
        _ => Some((name.to_string(), up)),
    };
    let contract = |mut all: Vec<(String, bool)>| {
        let mut out: Vec<(String, bool)> = Vec::new();
        for i in all.drain(..) {
            match out.iter().position(|o| o.0 == i.0) {
                Some(k) => {
                    out.remove(k);
                }
                None => out.push(i),
            }
        }
        out.sort();
        out
    };
    Some(match &e.kind {
        Kind::Partial { of, index } | Kind::Covariant { of, index, .. } => {
            let mut all: Vec<_> = own(&index.name, index.up, Some(index.range)).into_iter().collect();
            all.extend(free_indices(of)?);
            contract(all)
        }
        Kind::Tensor { indices, ranges, .. } => {
            contract(indices.iter().zip(ranges).filter_map(|(i, r)| own(&i.0, i.1, *r)).collect())
        }
        Kind::Def { indices, .. } => {
            contract(indices.iter().filter_map(|i| own(&i.name, i.up, Some(i.range))).collect())
        }
        Kind::Prod(fs) => {
            let mut all = Vec::new();
            for f in fs {
                all.extend(free_indices(f)?);
            }
            contract(all)
        }
        Kind::Sum(ts) => {
            let mut first: Option<Vec<(String, bool)>> = None;
            for (_, t) in ts {
                let f = free_indices(t)?;
                match &first {
                    None => first = Some(f),
                    Some(x) if *x != f => return None,
                    Some(_) => {}
                }
            }
            first.unwrap_or_default()
        }
        Kind::Frac(num, _) | Kind::Underbrace(num, _) => free_indices(num)?,
        Kind::IndexSum { index, body } => free_indices(body)?.into_iter().filter(|i| i.0 != index.name).collect(),
        _ => Vec::new(),
    })
}
