//! Reading definitions: a definiendum's subscript pattern, what the notation already binds,
//! a `symbol \\equiv expression` read through the parser, and the notation's own definitions
//! (its LaTeX ones and each EOS kind's) as symbols and their definitions.

use super::Expr;
use super::symbols::{Definition, Entry, SubPattern, Symbols, split_indices};

/// The subscript pattern of a definiendum: particle indices (each a letter the notation
/// declares) are its parameters; the field point's index, or none, makes it plain; any
/// other subscript is part of the name.
pub fn pattern(sub: Option<&str>, nt: &super::Notation) -> SubPattern {
    let Some(s) = sub else { return SubPattern::Plain };
    if nt.indices.point.iter().any(|p| p == s) {
        return SubPattern::Plain;
    }
    let parts = split_indices(s);
    if !parts.is_empty() && parts.iter().all(|p| nt.indices.particle.contains(p)) {
        return SubPattern::Params(parts.iter().map(|p| p.chars().next().expect("a letter")).collect());
    }
    SubPattern::Literal(s.to_string())
}

/// What the notation binds `base` to already, if anything (a definition may not rebind it).
pub fn bound_by_notation(base: &str, sub: &SubPattern, nt: &super::Notation) -> Option<&'static str> {
    if nt.coordinate(base).is_some() {
        return Some("a coordinate");
    }
    if nt.fields.contains_key(base) {
        return Some("a field");
    }
    if nt.particles.contains_key(base) {
        return Some("a particle quantity");
    }
    if nt.tensors.contains_key(base) {
        return Some("a tensor");
    }
    if nt.eos.kinds.values().any(|k| k.constants.contains_key(base)) {
        return Some("an EOS constant");
    }
    if nt.definitions.by_equation.contains_key(base) && *sub == SubPattern::Plain {
        return Some("a symbol an equation of the document defines");
    }
    // A function takes a subscripted shorthand (W_{ab}), not a plain redefinition.
    if nt.functions.contains_key(base) && !matches!(sub, SubPattern::Params(_)) {
        return Some("a function");
    }
    None
}

/// Reads one definition `symbol \equiv expression` (the notation's, or a document's) with
/// the symbols defined so far: its entry (without key and origin) and right side.
pub fn read_definition(
    latex: &str,
    nt: &super::Notation,
    syms: &Symbols,
) -> Result<(super::parse::Definiendum, SubPattern, Expr), String> {
    use super::lex::{Tok, lex};
    let toks = lex(latex, 0).map_err(|e| e.message)?;
    let Some(k) = toks.iter().position(|t| t.tok == Tok::Define) else {
        return Err(format!("`{latex}`: a definition needs `\\equiv`"));
    };
    let d = super::parse::definiendum(&toks[..k], latex, nt).map_err(|e| format!("`{latex}`: {}", e.message))?;
    let sub = pattern(d.sub.as_ref().map(|s| s.0.as_str()), nt);
    // A tensor over a field's letter (T^{μν}, T the temperature): its index scripts tell
    // it from the field.
    let over_field = !d.indices.is_empty() && nt.fields.contains_key(&d.base);
    if let Some(what) = bound_by_notation(&d.base, &sub, nt).filter(|_| !over_field) {
        return Err(format!("`{latex}`: `{}` is already {what} in the notation", d.base));
    }
    let point = super::parse::point_indices(&toks, latex, nt);
    let cx = super::parse::Context { nt, premise: None, point: &point, syms, at: usize::MAX };
    let (rhs, reading) =
        super::parse::parse_side_in(&toks[k + 1..], latex, &cx).map_err(|e| format!("`{latex}`: {}", e.message))?;
    check_parameters(&sub, &reading).map_err(|m| format!("`{latex}`: {m}"))?;
    Ok((d, sub, rhs))
}

/// A definition's right side uses no particle index its left side does not name.
pub fn check_parameters(sub: &SubPattern, reading: &super::parse::Reading) -> Result<(), String> {
    let params: &[char] = match sub {
        SubPattern::Params(ps) => ps,
        _ => &[],
    };
    match reading.particles.iter().find(|c| !params.contains(c)) {
        Some(c) => Err(format!("its right side uses the particle index {c}, which its left side does not name")),
        None => Ok(()),
    }
}

/// The symbols the notation defines: its LaTeX definitions, then each EOS kind's (one entry
/// a symbol, with a right side for every kind that defines it).
pub fn notation_symbols(
    nt: &super::Notation,
) -> Result<(Symbols, std::collections::BTreeMap<String, Definition>), String> {
    let mut syms = Symbols::default();
    let mut defs = std::collections::BTreeMap::new();
    let general = nt.definitions.latex.iter().map(|d| (None, d));
    let by_eos = nt.eos.kinds.iter().flat_map(|(k, e)| e.definitions.iter().map(move |d| (Some(k.clone()), d)));
    for (kind, d) in general.chain(by_eos) {
        let (dd, sub, rhs) = read_definition(&d.latex, nt, &syms)?;
        let thermo = super::tree::is_thermo(&rhs, nt, &syms);
        let mut entry = Entry {
            key: String::new(),
            base: dd.base.clone(),
            sub: sub.clone(),
            power: dd.power,
            thermo,
            origin: String::new(),
            at: None,
            span: None,
            broken: None,
            indices: dd.indices.clone(),
        };
        let spelled = entry.spelled();
        entry.key = format!("notation: {spelled}");
        entry.origin = format!("the notation ({})", d.prose);
        let params = match &sub {
            SubPattern::Params(ps) => ps.iter().map(|c| super::expr::particle_var(*c)).collect(),
            _ => Vec::new(),
        };
        match syms.entries.iter_mut().find(|e| e.key == entry.key) {
            // Another EOS kind's right side for the same symbol.
            Some(e) if kind.is_some() => {
                let def: &mut Definition = defs.get_mut(&e.key).expect("entered together");
                if def.bodies.iter().any(|(k, _)| *k == kind) {
                    return Err(format!(
                        "`{}` is defined twice for the EOS kind {}",
                        d.latex,
                        kind.unwrap_or_default()
                    ));
                }
                e.thermo &= thermo;
                def.bodies.push((kind, rhs));
            }
            Some(_) => return Err(format!("`{}`: `{spelled}` is defined twice in the notation", d.latex)),
            None => {
                defs.insert(
                    entry.key.clone(),
                    Definition { symbol: spelled, params, bodies: vec![(kind, rhs)], indices: dd.indices.clone() },
                );
                syms.entries.push(entry);
            }
        }
    }
    // The notation's tensors' definitions (Δ^{μν}), for the fields: each rank whose indices
    // index notation on the fields declares.
    for t in &nt.tensor_defs {
        let ranges: Option<Vec<_>> = t.indices.iter().map(|(n, _)| nt.index_notation.range(n)).collect();
        let Some(ranges) = ranges else { continue };
        let indices = t
            .indices
            .iter()
            .zip(ranges)
            .map(|((name, up), range)| super::expr::FieldIndex { name: name.clone(), up: *up, range })
            .collect();
        defs.insert(
            super::symbols::defined_tensor_key(&t.symbol, t.indices.len()),
            Definition { symbol: t.symbol.clone(), params: Vec::new(), bodies: vec![(None, t.rhs.clone())], indices },
        );
    }
    Ok((syms, defs))
}
