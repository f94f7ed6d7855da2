//! Binding: each printed symbol through the notation — coordinates, fields (at the field
//! point or at a particle), particle quantities (a sum's, or a particle index's), EOS
//! constants, defined symbols, the kernel — and the readings that need more than a symbol:
//! a field's arguments, the kernel's free index (rule `free-index-in-sum`), a time argument.
//! The grammar that calls these is `parse`.

use super::expr::{Expr, Function, Kind, ParticleQ};
use super::lex::Tok;
use super::parse::{PENDING, Parser, Pres};
use super::symbols::{Entry, SubPattern, split_indices};
use super::tree::{is_thermo, literal_sub};
use crate::read::{ReadError, Span};

impl<'a> Parser<'a> {
    pub(super) fn symbol(&mut self) -> Result<Expr, ReadError> {
        let pres = self.presentation(true)?.expect("atom() checked a symbol starts here");
        let (bound, powered) = self.bind_symbol(&pres)?;
        let bound = match pres.power {
            Some(p) if !powered => {
                let span = bound.span.join(p.span);
                Expr::new(Kind::Pow(Box::new(bound), Box::new(p)), span)
            }
            _ => bound,
        };
        // A bracket after a field that holds only its arguments (rule field-arguments); after
        // any other symbol that is not a function, a product (rule juxtaposition).
        if self.is(&Tok::LParen) && matches!(bound.kind, Kind::Field(_)) {
            if let Some(at) = self.field_arguments()? {
                return Ok(match at {
                    None => bound,
                    Some(var) => {
                        let span = bound.span.join(Span { start: bound.span.start, end: self.prev_end() });
                        Expr::new(Kind::At { of: Box::new(bound), var }, span)
                    }
                });
            }
        }
        if self.is(&Tok::LParen) && !matches!(bound.kind, Kind::Kernel(_)) {
            self.rule("juxtaposition");
        }
        Ok(bound)
    }

    /// `(…)` after a field holding only coordinates, fields and at most one position: the
    /// field's arguments, consumed. Some(None): the field point, so the field itself (T(s),
    /// s^*(\tau, \mathbf{r})); Some(Some(var)): at a particle's position (T(\tau, \mathbf{r}_i),
    /// T_i); None: not arguments, nothing read.
    fn field_arguments(&mut self) -> Result<Option<Option<usize>>, ReadError> {
        let (pos, reading, pending, next_var) = (self.pos, self.reading.clone(), self.pending.len(), self.next_var);
        let open = self.toks[self.pos].span;
        let restore = |p: &mut Self| {
            p.pos = pos;
            p.reading = reading.clone();
            p.pending.truncate(pending);
            p.next_var = next_var;
        };
        let Ok(e) = self.group(false) else {
            restore(self);
            return Ok(None);
        };
        let items = match e.kind {
            Kind::Tuple(items) => items,
            _ => vec![e],
        };
        let mut at: Option<Option<usize>> = None;
        for item in &items {
            match item.kind {
                Kind::Coord(_) | Kind::Field(_) => {}
                Kind::Point if at.is_none() => at = Some(None),
                Kind::Particle(ParticleQ::Position, var) if at.is_none() && var < PENDING => at = Some(Some(var)),
                _ => {
                    restore(self);
                    return Ok(None);
                }
            }
        }
        self.rule("field-arguments");
        let span = open.join(Span { start: open.start, end: self.prev_end() });
        let at = at.flatten();
        self.bind(
            span,
            match at {
                None => "the field's arguments (the field point): the field itself".into(),
                Some(v) => {
                    format!("the field's arguments: the field at particle {}'s position", super::expr::var_name(v))
                }
            },
        );
        Ok(Some(at))
    }

    /// Rule `free-index-in-sum`, for the pattern it exists for: in W(|r − r_j|) under a sum
    /// over another index, j bound by no sum is the summed particle (Eqs. 313–325 name the
    /// kernel's particle j under Σ_i). Only a position pending in a field-point separation.
    pub(super) fn kernel(&mut self, arg: &mut Expr) {
        let d = match &mut arg.kind {
            Kind::Abs(inner) => inner.as_mut(),
            _ => arg,
        };
        let Kind::Sum(ts) = &mut d.kind else { return };
        let [(na, a), (nb, b)] = ts.as_mut_slice() else { return };
        if na == nb {
            return;
        }
        let particle = match (&a.kind, &b.kind) {
            (Kind::Point, Kind::Particle(ParticleQ::Position, v)) if *v >= PENDING => b,
            (Kind::Particle(ParticleQ::Position, v), Kind::Point) if *v >= PENDING => a,
            _ => return,
        };
        let Kind::Particle(_, v) = &mut particle.kind else { unreachable!() };
        let k = *v - PENDING;
        let (name, sub_span, var, _) = self.pending[k].clone();
        *v = var;
        self.pending[k].2 = usize::MAX; // resolved
        let as_name = self.scopes.iter().rev().find(|(_, x)| *x == var).map_or(String::new(), |(n, _)| n.clone());
        self.rule("free-index-in-sum");
        self.reading.renamed.push((name.clone(), sub_span, as_name.clone()));
        self.reading.lenient.push(("indices.free_index_in_sum", sub_span));
        let text = self.text(particle.span).to_string();
        self.bind(particle.span, format!("position of the particle summed as {as_name} (`{text}`: the index {name} read as {as_name}, rule free-index-in-sum)"));
    }

    /// Every pending position resolved, or an error at the first that is not.
    pub(super) fn resolve_pending(&self) -> Result<(), ReadError> {
        match self.pending.iter().find(|p| p.2 != usize::MAX) {
            None => Ok(()),
            Some((name, sp, _, span)) => Err(ReadError::new(
                *sp,
                format!(
                    "`{}`: the index `{name}` is bound by no sum (a free index is read as the sum's only as the particle of W(|r − r_{name}|))",
                    self.text(*span)
                ),
            )),
        }
    }

    pub(super) fn lookup_var(&self, name: &str) -> Option<usize> {
        self.scopes.iter().rev().find(|(n, _)| n == name).map(|(_, v)| *v)
    }

    /// Whether the notation or the document gives `key` any meaning (the symbols
    /// `bind_symbol` reads).
    pub(super) fn declares(&self, key: &str) -> bool {
        key.starts_with("\\dot{")
            || self.nt.coordinate(key).is_some()
            || self.nt.eos.kinds.values().any(|k| k.constants.contains_key(key))
            || self.nt.fields.contains_key(key)
            || self.nt.particles.contains_key(key)
            || self.nt.definitions.by_equation.contains_key(key)
            || self.nt.functions.contains_key(key)
            || self.nt.tensors.contains_key(key)
            || self.nt.flow.fields.contains_key(key)
            || self.nt.flow.constant(key, None).is_some()
            || self.syms.with_base(key).next().is_some()
    }

    /// The bound symbol, and whether its power was read with it (a symbol defined with a
    /// power, c_s^2).
    pub(super) fn bind_symbol(&mut self, pres: &Pres) -> Result<(Expr, bool), ReadError> {
        let text = self.text(pres.span).to_string();
        // A tensor the text defines (V^\mu \equiv …) is bound as a definition, below.
        if let Some(indices) = pres.indices.as_ref().filter(|_| self.nt.tensors.contains_key(&pres.key)) {
            let ranks = self.nt.tensor_ranks(&pres.key);
            if !ranks.contains(&indices.len()) {
                return Err(ReadError::new(
                    pres.span,
                    format!(
                        "`{text}` has {}; the notation declares `{}` with {ranks:?} indices",
                        count_indices(indices.len()),
                        pres.key
                    ),
                ));
            }
            self.bind(
                pres.span,
                format!(
                    "tensor {} with indices {}",
                    pres.key,
                    indices
                        .iter()
                        .map(|(n, u)| format!("{n}{}", if *u { "↑" } else { "↓" }))
                        .collect::<Vec<_>>()
                        .join(" ")
                ),
            );
            if indices.is_empty() {
                // A bare metric symbol: its determinant (√−g).
                self.bind(pres.span, format!("the determinant of the metric {}", pres.key));
                return Ok((Expr::new(Kind::MetricDet { symbol: pres.key.clone() }, pres.span), false));
            }
            let ranges = indices.iter().map(|(n, _)| self.nt.index_notation.range(n)).collect();
            let kind = self.nt.tensors[&pres.key].kind;
            let e =
                Expr::new(Kind::Tensor { symbol: pres.key.clone(), indices: indices.clone(), ranges, kind }, pres.span);
            return Ok((e, false));
        }
        // A tensor the notation defines over a field's letter (T^{\mu\nu}, T the
        // temperature): the index scripts decide.
        if pres.indices.is_some() && !self.nt.tensors.contains_key(&pres.key) {
            if let Some(bound) = self.bind_defined(pres)? {
                return Ok(bound);
            }
        }
        if let Some(name) = self.nt.flow.constant(&pres.key, pres.sub.as_ref().map(|s| s.0.as_str())) {
            let name = name.to_string();
            self.rule("flow");
            self.bind(pres.span, format!("the flow constant {name} (drawn per flow)"));
            return Ok((Expr::new(Kind::Constant { name: name.clone(), latex: name }, pres.span), false));
        }
        if let (Some(f), None) = (self.nt.flow.fields.get(&pres.key), &pres.sub) {
            let var = crate::model::flow::FLOW_FIELD_NAMES.iter().find(|(n, _)| n == f).expect("validated").1;
            self.rule("flow");
            self.bind(pres.span, format!("the flow field {f}"));
            return Ok((Expr::new(Kind::FlowField { var, latex: pres.key.clone() }, pres.span), false));
        }
        if let Some(inner) = pres.key.strip_prefix("\\dot{").and_then(|k| k.strip_suffix('}')) {
            return self.dotted_symbol(pres, inner).map(|e| (e, false));
        }
        if let Some(k) = self.nt.coordinate(&pres.key) {
            if let Some((s, sp)) = &pres.sub {
                return Err(ReadError::new(*sp, format!("the coordinate `{}` takes no subscript `{s}`", pres.key)));
            }
            self.bind(pres.span, format!("coordinate {}", super::expr::COORD_LATEX[k]));
            return Ok((Expr::new(Kind::Coord(k), pres.span), false));
        }
        if let Some(name) = self.nt.eos.kinds.values().find_map(|k| k.constants.get(&pres.key)).cloned() {
            if let Some((s, sp)) = &pres.sub {
                return Err(ReadError::new(*sp, format!("the EOS constant `{}` takes no subscript `{s}`", pres.key)));
            }
            self.rule("eos");
            self.bind(pres.span, format!("the EOS constant {name}"));
            let e = Expr::new(Kind::Constant { name, latex: pres.key.clone() }, pres.span);
            return Ok((e, false));
        }
        if let Some(f) = self.nt.fields.get(&pres.key).cloned() {
            let k = crate::model::FIELD_NAMES.iter().position(|n| *n == f.field).expect("validated");
            let field = Expr::new(Kind::Field(k), pres.span);
            if let Some((s, sp)) = &pres.sub {
                if let Some(var) = self.particle_subscript(s, *sp)? {
                    self.bind(pres.span, format!("field {} at the position of particle {s}", f.field));
                    return Ok((Expr::new(Kind::At { of: Box::new(field), var }, pres.span), false));
                }
                // One index names the field point (T_α, ṽ_j) where the notation says so;
                // anything else is no reading: a field is a scalar and takes no index.
                if split_indices(s).len() != 1 {
                    return Err(ReadError::new(
                        *sp,
                        format!(
                            "`{text}`: a field's subscript is one index (the field point's, or a particle's); `{s}` is not"
                        ),
                    ));
                }
                if !self.point.contains(s) {
                    return Err(ReadError::new(*sp, self.field_takes_no_index(&pres.key, &f.field, s)));
                }
                self.rule("field-subscript");
                self.lenient_point(s, *sp);
            }
            self.bind(pres.span, format!("field {} at the field point", f.field));
            return Ok((field, false));
        }
        if let Some(sym) = self.nt.particles.get(&pres.key).cloned() {
            return self.bind_particle(pres, &sym).map(|e| (e, false));
        }
        if let Some(eq) = self.nt.definitions.by_equation.get(&pres.key).cloned() {
            if let Some((s, sp)) = &pres.sub {
                if !self.point.contains(s) {
                    // Another symbol of the same letter may be defined with this subscript (c_s).
                    if let Some(bound) = self.bind_defined(pres)? {
                        return Ok(bound);
                    }
                    return Err(ReadError::new(
                        *sp,
                        format!("`{text}`: subscript `{s}` does not name the field point"),
                    ));
                }
                self.lenient_point(s, *sp);
            }
            self.rule("definition");
            self.bind(pres.span, format!("defined by Eq. {eq}"));
            self.used_definition(&text, &format!("Eq. {eq}"));
            let e = Expr::new(
                Kind::Def { symbol: pres.key.clone(), key: format!("Eq. {eq}"), args: Vec::new(), indices: Vec::new() },
                pres.span,
            );
            return Ok((e, false));
        }
        if let Some(bound) = self.bind_defined(pres)? {
            return Ok(bound);
        }
        if let Some(f @ (Function::Ln | Function::Exp)) = self.nt.functions.get(&pres.key).copied() {
            return self.elementary(pres, f).map(|e| (e, false));
        }
        if self.nt.functions.contains_key(&pres.key) {
            if pres.sub.is_some() || pres.power.is_some() {
                return Err(ReadError::new(pres.span, format!("the function `{}` takes no scripts", pres.key)));
            }
            let mut arg = if self.is(&Tok::LParen) || self.is_cmd("left") {
                self.kernel_depth += 1;
                let arg = self.group(self.is_cmd("left"));
                self.kernel_depth -= 1;
                arg?
            } else {
                return Err(ReadError::new(
                    self.here(),
                    format!("the function `{}` needs an argument in brackets", pres.key),
                ));
            };
            self.kernel(&mut arg);
            let span = pres.span.join(arg.span);
            // W(r − r_b) without bars: the kernel is isotropic, a function of the distance.
            let of = if matches!(arg.kind, Kind::Abs(_)) {
                "the SPH kernel W"
            } else {
                "the SPH kernel W, of its argument's length: W(d) is W(|d|) (the kernel is isotropic)"
            };
            self.bind(pres.span, of.into());
            return Ok((Expr::new(Kind::Kernel(Box::new(arg)), span), false));
        }
        // Declared symbols with a script that makes them no symbol: say which part is wrong.
        if let Some((sub, sub_span)) = &pres.sub {
            let ix = &self.nt.index_notation;
            if ix.covariant.contains(&pres.key) {
                return Err(ReadError::new(
                    *sub_span,
                    format!(
                        "`{text}`: `{}` takes an index of index notation, and `{sub}` is not one (spacetime: {}; spatial: {}; components: {})",
                        pres.key,
                        ix.spacetime.join(" "),
                        ix.spatial.join(" "),
                        ix.components.join(" ")
                    ),
                ));
            }
            if self.nt.flow.fields.contains_key(&pres.key) {
                return Err(ReadError::new(
                    pres.span,
                    format!(
                        "`{text}`: `{}` is a field of flows, and takes no subscript (a flow has no particles)",
                        pres.key
                    ),
                ));
            }
        }
        Err(ReadError::new(pres.span, format!("unbound symbol `{text}`: the notation does not declare `{}`", pres.key)))
    }

    /// `\ln X`, `\exp(X)`: the function of a bracketed argument, or of the next factor.
    fn elementary(&mut self, pres: &Pres, f: Function) -> Result<Expr, ReadError> {
        if pres.sub.is_some() || pres.power.is_some() {
            return Err(ReadError::new(
                pres.span,
                format!("`{}` with a script: write the power after its argument, (\\ln x)^2", pres.key),
            ));
        }
        if self.at_terminator() || self.is_cmd("cdot") {
            return Err(ReadError::new(pres.span, format!("the function `{}` needs an argument", pres.key)));
        }
        let arg = if self.is(&Tok::LParen) || self.is_cmd("left") {
            self.group(self.is_cmd("left"))?
        } else {
            self.factor()?
        };
        let span = pres.span.join(arg.span);
        self.bind(pres.span, format!("the function {}", pres.key));
        Ok(Expr::new(Kind::Func { f, name: pres.key.clone(), arg: Box::new(arg) }, span))
    }

    /// A subscript naming a particle: a sum's index, or a particle index the notation declares
    /// (then the equation is about every particle). None for any other subscript.
    /// Why a field's subscript or superscript `s` has no reading: the field is a scalar.
    pub(super) fn field_takes_no_index(&self, key: &str, field: &str, s: &str) -> String {
        let what = match self.nt.index_notation.range(s) {
            Some(_) => format!(
                "`{s}` is an index of index notation, and a field has no components: its derivative is \\partial_{{{s}}} {key}"
            ),
            None => format!(
                "`{s}` is not a particle index ({}) or a point index the notation declares",
                self.nt.indices.particle.join(", ")
            ),
        };
        format!("`{key}` is a scalar field ({field}) and takes no index: {what}")
    }

    pub(super) fn particle_subscript(&mut self, s: &str, span: Span) -> Result<Option<usize>, ReadError> {
        if let Some(v) = self.lookup_var(s) {
            self.rule("particle-field");
            return Ok(Some(v));
        }
        if self.nt.indices.particle.iter().any(|p| p == s) {
            let c = s.chars().next().expect("one letter");
            self.reading.particles.insert(c);
            self.rule("particle-index");
            self.rule("particle-field");
            return Ok(Some(super::expr::particle_var(c)));
        }
        let _ = span;
        Ok(None)
    }

    fn used_definition(&mut self, printed: &str, origin: &str) {
        if !self.reading.definitions.iter().any(|(p, _)| p == printed) {
            self.reading.definitions.push((printed.to_string(), origin.to_string()));
        }
    }

    /// `\dot{X}_a`: the rate of a particle quantity along its trajectory.
    fn dotted_symbol(&mut self, pres: &Pres, inner: &str) -> Result<Expr, ReadError> {
        let text = self.text(pres.span).to_string();
        let Some(sym) = self.nt.particles.get(inner).cloned() else {
            return Err(ReadError::new(
                pres.span,
                format!(
                    "`{text}`: \\dot is read on particle quantities only (the notation declares no particle `{inner}`)"
                ),
            ));
        };
        let undotted =
            Pres { key: inner.to_string(), sub: pres.sub.clone(), power: None, span: pres.span, indices: None };
        let of = self.bind_particle(&undotted, &sym)?;
        if !matches!(of.kind, Kind::Particle(..)) {
            return Err(ReadError::new(pres.span, format!("`{text}`: \\dot of a quantity that is not a particle's")));
        }
        self.rule("total-derivative");
        Ok(Expr::new(Kind::Deriv { wrt: 0, of: Box::new(of), total: true }, pres.span))
    }

    /// A symbol the text or the notation defines, bound through its entry.
    fn bind_defined(&mut self, pres: &Pres) -> Result<Option<(Expr, bool)>, ReadError> {
        let text = self.text(pres.span).to_string();
        let sub = pres.sub.clone();
        let candidates: Vec<Entry> = self.syms.with_base(&pres.key).cloned().collect();
        if candidates.is_empty() {
            return Ok(None);
        }
        let tensor_use = pres.indices.is_some();
        let fits = |e: &Entry| {
            (!e.indices.is_empty()) == tensor_use
                && match (&e.sub, &sub) {
                    (SubPattern::Plain, None) => true,
                    (SubPattern::Plain, Some((s, _))) => {
                        self.point.contains(s) || self.nt.indices.particle.contains(s) || self.lookup_var(s).is_some()
                    }
                    (SubPattern::Literal(l), Some((s, _))) => l == s,
                    (SubPattern::Params(ps), Some((s, _))) => split_indices(s).len() == ps.len(),
                    _ => false,
                }
        };
        let Some(entry) = candidates.iter().find(|e| fits(e)).cloned() else {
            // W without subscripts is the function, W_{ab} its shorthand; c_α is Eq. 308's.
            if self.nt.functions.contains_key(&pres.key) || self.nt.definitions.by_equation.contains_key(&pres.key) {
                return Ok(None);
            }
            let forms: Vec<String> = candidates.iter().map(|e| format!("`{}`", e.spelled())).collect();
            return Err(ReadError::new(
                pres.span,
                format!("`{text}`: the defined symbol is written {}", forms.join(" or ")),
            ));
        };
        if let Some(why) = &entry.broken {
            return Err(ReadError::new(
                pres.span,
                format!("`{text}`: its definition ({}) does not read: {why}", entry.origin),
            ));
        }
        match entry.at {
            Some(k) if k == self.at => {
                return Err(ReadError::new(
                    pres.span,
                    format!("`{text}` is defined in terms of itself ({}): a circle", entry.origin),
                ));
            }
            Some(k) if k > self.at => {
                return Err(ReadError::new(
                    pres.span,
                    format!("`{text}` is used before its definition ({})", entry.origin),
                ));
            }
            _ => {}
        }
        let mut args = Vec::new();
        let mut at_var = None;
        match (&entry.sub, &pres.sub) {
            (SubPattern::Params(ps), Some((s, sp))) => {
                for (p, name) in ps.iter().zip(split_indices(s)) {
                    let Some(v) = self.particle_subscript(&name, *sp)? else {
                        return Err(ReadError::new(
                            *sp,
                            format!("`{text}`: `{name}` names no particle (a sum's index, or a particle index)"),
                        ));
                    };
                    args.push((super::expr::particle_var(*p), v));
                }
            }
            (SubPattern::Plain, Some((s, sp))) if !self.point.contains(s) => {
                at_var = self.particle_subscript(s, *sp)?;
            }
            (SubPattern::Plain, Some((s, sp))) => self.lenient_point(s, *sp),
            _ => {}
        }
        self.rule("definition");
        self.used_definition(&text, &entry.origin);
        let indices = match &pres.indices {
            None => Vec::new(),
            Some(ix) => {
                if ix.len() != entry.indices.len() {
                    return Err(ReadError::new(
                        pres.span,
                        format!(
                            "`{text}` has {}; it is defined with {}: `{}`",
                            count_indices(ix.len()),
                            count_indices(entry.indices.len()),
                            entry.spelled()
                        ),
                    ));
                }
                ix.iter()
                    .map(|(name, up)| super::expr::FieldIndex {
                        name: name.clone(),
                        up: *up,
                        range: self.nt.index_notation.range(name).expect("read as a declared index"),
                    })
                    .collect()
            }
        };
        let mut e = Expr::new(
            // c_s^2 is one symbol: its power is part of its name (`read` prints what reads back).
            Kind::Def {
                symbol: pres.key.clone()
                    + &literal_sub(&entry)
                    + &entry.power.map(|p| format!("^{{{}}}", super::expr::format_num(p))).unwrap_or_default(),
                key: entry.key.clone(),
                args,
                indices,
            },
            pres.span,
        );
        self.bind(pres.span, format!("defined by {}", entry.origin));
        if let Some(var) = at_var {
            e = Expr::new(Kind::At { of: Box::new(e), var }, pres.span);
        }
        // A symbol defined with a power: c_s^2 is the symbol, c_s^4 its square.
        let Some(def_power) = entry.power else { return Ok(Some((e, false))) };
        let Some(p) = &pres.power else {
            return Err(ReadError::new(pres.span, format!("`{text}` is defined only as `{}`", entry.spelled())));
        };
        let Kind::Num(q) = p.kind else {
            return Err(ReadError::new(p.span, format!("`{text}`: a power of `{}` must be a number", entry.spelled())));
        };
        if q == def_power {
            return Ok(Some((e, true)));
        }
        let span = e.span.join(p.span);
        let ratio = Expr::new(Kind::Num(q / def_power), p.span);
        Ok(Some((Expr::new(Kind::Pow(Box::new(e), Box::new(ratio)), span), true)))
    }

    pub(super) fn bind_particle(
        &mut self,
        pres: &Pres,
        sym: &super::notation::ParticleSymbol,
    ) -> Result<Expr, ReadError> {
        let q = ParticleQ::from_name(&sym.quantity).expect("validated");
        let text = self.text(pres.span).to_string();
        let mut span = pres.span;
        // A time argument `(t)` or `(τ)`: the quantity at the current time.
        if self.is(&Tok::LParen) && self.time_argument_follows() {
            self.pos += 3;
            span = span.join(Span { start: span.start, end: self.prev_end() });
            self.rule("time-argument");
        }
        if let Some(value) = self.premise.and_then(|p| p.sets.get(&sym.quantity)) {
            self.rule("premise-sets");
            self.bind(span, format!("{} ≡ {} (premise)", sym.quantity, super::expr::format_num(*value)));
            return Ok(Expr::new(Kind::Num(*value), span));
        }
        let var = match &pres.sub {
            Some((s, sp)) => {
                if let Some(v) = self.lookup_var(s) {
                    Some(v)
                } else if self.nt.indices.particle.contains(s) {
                    let c = s.chars().next().expect("one letter");
                    self.reading.particles.insert(c);
                    self.rule("particle-index");
                    Some(super::expr::particle_var(c))
                } else if self.point.contains(s) {
                    if q == ParticleQ::Position {
                        self.rule("point-index");
                        self.lenient_point(s, *sp);
                        self.bind(span, "the field point r".into());
                        return Ok(Expr::new(Kind::Point, span));
                    }
                    return Err(ReadError::new(
                        *sp,
                        format!("`{text}`: `{s}` names the field point, where {} is not defined", sym.quantity),
                    ));
                } else if self.nt.indices.free_index_in_sum
                    && !self.scopes.is_empty()
                    && self.kernel_depth > 0
                    && q == ParticleQ::Position
                {
                    // Only as the particle of W(|r − r_j|): decided once the kernel's argument
                    // is read (`kernel`); anywhere else the index is bound by no sum.
                    let var = PENDING + self.pending.len();
                    self.pending.push((s.clone(), *sp, self.scopes.last().expect("in a sum").1, span));
                    return Ok(Expr::new(Kind::Particle(q, var), span));
                } else if self.nt.index_notation.range(s).is_some_and(|r| {
                    r != crate::read::notation::IndexRange::Spatial || !self.nt.indices.bare_sum_particles
                }) {
                    return Err(ReadError::new(
                        *sp,
                        format!(
                            "`{text}`: a particle quantity takes a particle's index, and `{s}` is an index of index notation here (a sum over it runs over coordinates); sum over the particles with \\sum_b or \\sum_{{{s}=1}}^{{N}}"
                        ),
                    ));
                } else {
                    return Err(ReadError::new(*sp, format!("`{text}`: the index `{s}` is bound by no sum")));
                }
            }
            None => {
                if sym.unsubscripted_is_point && (self.scopes.is_empty() || !sym.unsubscripted_in_sum) {
                    self.rule("point-unsubscripted");
                    self.bind(span, "the field point r".into());
                    return Ok(Expr::new(Kind::Point, span));
                }
                if sym.unsubscripted_in_sum && !self.scopes.is_empty() {
                    self.rule("unsubscripted-in-sum");
                    Some(self.scopes.last().expect("in a sum").1)
                } else {
                    None
                }
            }
        };
        let Some(var) = var else {
            return Err(ReadError::new(
                span,
                format!("`{text}`: a particle quantity outside any sum names no particle"),
            ));
        };
        let whose = match (super::expr::particle_letter(var), &pres.sub) {
            (Some(c), _) => format!("particle {c}"),
            (None, Some((s, _))) => format!("the particle summed as {s}"),
            (None, None) => format!("the particle summed as {}", super::expr::var_name(var)),
        };
        self.bind(span, format!("{} of {whose}", sym.quantity));
        Ok(Expr::new(Kind::Particle(q, var), span))
    }

    /// `(t)` or `(τ)` next: the time argument.
    fn time_argument_follows(&self) -> bool {
        let t = self.nt.indices.time_argument.as_deref();
        let arg = self.toks.get(self.pos + 1).map(|t| &t.tok);
        let is_time = match arg {
            Some(Tok::Letter(c)) => t.is_some_and(|t| c.to_string() == t),
            Some(Tok::Cmd(c)) => self.nt.coordinate(&format!("\\{c}")) == Some(0),
            _ => false,
        };
        is_time && matches!(self.toks.get(self.pos + 2).map(|t| &t.tok), Some(Tok::RParen))
    }

    pub(super) fn thermo(&self, e: &Expr) -> bool {
        is_thermo(e, self.nt, self.syms)
    }
}

/// "1 index", "2 indices".
fn count_indices(n: usize) -> String {
    if n == 1 { "1 index".into() } else { format!("{n} indices") }
}
