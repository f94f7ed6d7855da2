//! Evaluating a parsed side on the scene model by forward-mode differentiation: every
//! value carries its three dual parts (∂τ, ∂x, ∂y) at the sample's point, so ∇(expression)
//! and ∂τ(expression) of any parsed expression are the dual parts of the expression itself.
//! Beside each part it carries a rounding scale, propagated to first order (the magnitudes
//! of the products formed, with the cancellation in r − r_i counted at the size of the
//! coordinates), against which a residual is judged.
//!
//! The inputs are the model's: the fields and their derivatives by the dual path
//! (`diff::dual`, the generic definitions on a 3-direction num-dual), the kernel by its
//! generic `w_of_d2` on a second-order num-dual, σ_i and dσ_i/dτ by a one-direction dual.

pub mod flow;
pub mod index;
pub mod num;
pub mod sample;
pub mod second;
pub mod spacetime;
pub mod tensor;
pub mod thermo;

pub use num::{Num, Val};
pub use sample::Sample;

use crate::read::expr::Function;
use crate::read::symbols::Definition;
use crate::read::{Expr, Kind, Span, TensorKind, expr::ParticleQ};
use std::collections::BTreeMap;

#[derive(Clone, Debug, PartialEq)]
pub enum EvalError {
    /// The printed expression combines shapes that do not fit (a scalar dotted into a
    /// vector): as printed, the line cannot be right.
    Shape { span: Span, message: String },
    /// Outside what the evaluator does (a second derivative): not checkable.
    Unsupported { span: Span, message: String },
    /// Undefined at this sample (a kink, a division by zero, an overflow).
    Undefined { message: String },
}

impl EvalError {
    /// The error placed at `span` (where the value that raised it was printed).
    pub fn at(self, span: Span) -> EvalError {
        match self {
            EvalError::Shape { message, .. } => EvalError::Shape { span, message },
            EvalError::Unsupported { message, .. } => EvalError::Unsupported { span, message },
            undefined => undefined,
        }
    }
    pub fn message(&self) -> &str {
        match self {
            EvalError::Shape { message, .. }
            | EvalError::Unsupported { message, .. }
            | EvalError::Undefined { message } => message,
        }
    }
}

fn shape(span: Span, m: impl Into<String>) -> EvalError {
    EvalError::Shape { span, message: m.into() }
}
fn unsupported(span: Span, m: impl Into<String>) -> EvalError {
    EvalError::Unsupported { span, message: m.into() }
}

/// What an evaluation needs besides the tree: the sample, the document's definitions, and
/// the gradient reading.
pub struct Env<'a> {
    pub sample: &'a Sample,
    pub defs: &'a BTreeMap<String, Definition>,
    /// ∇ inside a sum read as ∂/∂r_i (the particle position): every such ∇ flips.
    pub particle_gradient: bool,
    /// The particle each variable is bound to, and whether it is bound as the particle the
    /// sample's point sits on (an equation's particle a, or a definition's index bound to it),
    /// not through a sum.
    vars: Vec<(usize, usize, bool)>,
    def_depth: usize,
    /// The order of derivatives the values carry: 1, or 2 for an expression that takes a
    /// second derivative (chosen from the tree; `at_order` fixes it for a pair of sides).
    order: Option<u8>,
    current: u8,
}

/// The derivative parts of a value that are not the quantity's derivatives (a field at
/// another particle's position): a derivative of it is not checkable.
fn inexact(v: Val) -> Val {
    let off = |n: Num| n.capped(0);
    match v {
        Val::S(a) => Val::S(off(a)),
        Val::V([a, b]) => Val::V([off(a), off(b)]),
        Val::T(t) => Val::T(t.map(|n| off(*n))),
    }
}

impl<'a> Env<'a> {
    /// An evaluation at the sample; the particle indices it assigns (an equation about every
    /// particle) are bound from the start.
    pub fn new(sample: &'a Sample, defs: &'a BTreeMap<String, Definition>, particle_gradient: bool) -> Self {
        let vars = sample
            .assignment
            .iter()
            .enumerate()
            .map(|(k, &(v, i))| (v, i, k == 0 && sample.point_particle == Some(i)))
            .collect();
        Env { sample, defs, particle_gradient, vars, def_depth: 0, order: None, current: 1 }
    }

    /// Evaluations at this derivative order (the larger of two sides' depths, so that both
    /// sides of a line carry the same values).
    pub fn at_order(mut self, order: u8) -> Self {
        self.order = Some(order.clamp(1, num::MAX_ORDER));
        self
    }

    fn metric(&self) -> spacetime::Metric {
        spacetime::Metric::milne(&Num::variable(self.sample.point[0], 0))
    }

    /// Whether `var` is bound as the particle the sample's point sits on (not through a sum).
    fn at_point(&self, var: usize, span: Span) -> Result<bool, EvalError> {
        self.binding(var, span).map(|b| b.1)
    }

    fn particle_of(&self, var: usize, span: Span) -> Result<usize, EvalError> {
        self.binding(var, span).map(|b| b.0)
    }

    fn binding(&self, var: usize, span: Span) -> Result<(usize, bool), EvalError> {
        self.vars
            .iter()
            .rev()
            .find(|(v, _, _)| *v == var)
            .map(|(_, i, here)| (*i, *here))
            .ok_or_else(|| unsupported(span, "a particle quantity outside its sum"))
    }

    /// In an equation about particle a, a derivative of another particle's density is
    /// refused (the notation decides neither reading).
    fn point_gradient_allowed(&self, of: &Expr, span: Span) -> Result<(), EvalError> {
        if self.sample.point_particle.is_some() && self.densities_of_others(of) {
            return Err(unsupported(span, AMBIGUOUS_GRADIENT));
        }
        Ok(())
    }

    /// A tensor the text defines, at its use: the right side's value (free indices as the
    /// left side prints them) renamed to the use's indices, each moved through the metric
    /// to the use's position, components selected and repeated names traced.
    fn defined_tensor(
        &self,
        v: Val,
        def_indices: &[crate::read::expr::FieldIndex],
        use_indices: &[crate::read::expr::FieldIndex],
        symbol: &str,
        span: Span,
    ) -> Result<Val, EvalError> {
        let want: Vec<index::Index> = def_indices.iter().map(|i| (i.name.clone(), i.up)).collect();
        let t = match v {
            Val::T(t) if index::index_set(&t.idx) == index::index_set(&want) => t,
            other => {
                return Err(shape(
                    span,
                    format!(
                        "`{symbol}`: its definition's right side is a {}, its left side has free indices {{{}}}",
                        other.described(),
                        index::index_set(&want).join(" ")
                    ),
                ));
            }
        };
        let g = self.metric();
        let names = spacetime::working(use_indices);
        let mut t = t.permuted(&want);
        for (k, (_, up)) in names.iter().enumerate() {
            if t.idx[k].1 != *up {
                t = t.moved(k, *up, if *up { &g.up } else { &g.down });
            }
        }
        t.idx = names.clone();
        spacetime::finish(t, use_indices, &names, span)
    }

    /// Whether `e` names the density of a particle other than the one the point sits on
    /// (a sum's particle, or another particle index).
    fn densities_of_others(&self, e: &Expr) -> bool {
        let mut found = false;
        e.walk(&mut |n| {
            if let Kind::Particle(ParticleQ::Sigma, v) = n.kind {
                found |= !self.vars.iter().rev().find(|(x, _, _)| *x == v).is_some_and(|b| b.2);
            }
            if let Kind::Def { .. } = n.kind {
                // A definition's right side may name densities too; looked at when it is reached.
            }
        });
        found
    }

    pub fn eval(&mut self, e: &Expr) -> Result<Val, EvalError> {
        self.current =
            self.order.unwrap_or_else(|| derivative_depth(e, self.defs).clamp(1, num::MAX_ORDER as usize) as u8);
        let v = self.eval_inner(e)?;
        if !v.is_finite() {
            return Err(EvalError::Undefined {
                message: format!(
                    "the value overflows, underflows (below the smallest normal number, 2.2e-308) or is undefined at this point ({})",
                    self.sample.describe()
                ),
            });
        }
        Ok(v)
    }

    fn eval_inner(&mut self, e: &Expr) -> Result<Val, EvalError> {
        let s = self.sample;
        if s.flow.is_some()
            && matches!(e.kind, Kind::Particle(..) | Kind::At { .. } | Kind::SphSum { .. } | Kind::Kernel(_))
        {
            return Err(unsupported(e.span, ON_A_FLOW));
        }
        Ok(match &e.kind {
            Kind::Num(x) => Val::S(Num::constant(*x)),
            Kind::Coord(k) => Val::S(Num::variable(s.point[*k], *k)),
            Kind::Field(k) => Val::S(s.field_at(*k, self.current).map_err(|m| EvalError::Undefined { message: m })?),
            Kind::Point => Val::V([Num::variable(s.point[1], 1), Num::variable(s.point[2], 2)]),
            Kind::Particle(q, var) => {
                let (i, here) = self.binding(*var, e.span)?;
                let p = s.particle_at(i, self.current).map_err(|m| EvalError::Undefined { message: m })?;
                match q {
                    ParticleQ::Nu => Val::S(Num::constant(p.nu)),
                    // The particle the point sits on: its density is σ* there (to first order;
                    // its own kernel's derivatives vanish at q = 0), so ∇_aσ_a = Σ_b ν_b ∇_aW_ab.
                    ParticleQ::Sigma if here => Val::S(s.field(3)),
                    // Every other particle's quantities depend on τ alone, as in a sum over i
                    // (Eq. 319's ∂σ_i/∂τ is σ_i's rate).
                    ParticleQ::Sigma => Val::S(p.sigma),
                    ParticleQ::SOverSigma => Val::S(p.s_over_sigma),
                    ParticleQ::Velocity => Val::V(p.velocity),
                    ParticleQ::Position if here => Val::V([Num::variable(s.point[1], 1), Num::variable(s.point[2], 2)]),
                    ParticleQ::Position => Val::V(p.position),
                }
            }
            Kind::At { of, var } => {
                if self.at_point(*var, e.span)? {
                    return self.eval_inner(of);
                }
                let i = self.particle_of(*var, e.span)?;
                let there = s.at_particle(i).map_err(|m| EvalError::Undefined { message: m })?;
                let mut env = Env {
                    sample: &there,
                    defs: self.defs,
                    particle_gradient: false,
                    vars: Vec::new(),
                    def_depth: self.def_depth,
                    order: Some(1),
                    current: 1,
                };
                inexact(env.eval_inner(of)?)
            }
            Kind::Constant { name, latex } => {
                match s.flow.as_ref().and_then(|f| f.flow.constant(name)).or_else(|| s.scene.eos.parameter(name)) {
                    Some(x) => Val::S(Num::constant(x)),
                    None if s.flow.is_none()
                        && !crate::model::Eos::parameters(s.scene.eos.kind_name())
                            .is_some_and(|p| p.contains(&name.as_str())) =>
                    {
                        return Err(unsupported(
                            e.span,
                            format!(
                                "`{latex}` is a constant of flows (a premise with scenes = \"flow\"); an SPH scene has none"
                            ),
                        ));
                    }
                    None => {
                        return Err(unsupported(
                            e.span,
                            format!("`{latex}`: the scene's EOS ({}) has no constant {name}", s.scene.eos.kind_name()),
                        ));
                    }
                }
            }
            Kind::Def { symbol, key, args, indices } => {
                let Some(def) = self.defs.get(key) else {
                    return Err(unsupported(
                        e.span,
                        format!("`{symbol}` is defined by {key}, which is not in the document"),
                    ));
                };
                let kind = s.scene.eos.kind_name();
                let Some(body) = def.body(kind) else {
                    return Err(unsupported(e.span, format!("`{symbol}` is not defined for the EOS kind {kind}")));
                };
                if self.def_depth > 8 {
                    return Err(unsupported(
                        e.span,
                        format!("`{symbol}`: definitions refer to each other in a circle"),
                    ));
                }
                // The definition's particle indices, bound to the use's particles (the point's
                // particle stays the point's).
                let mut bound = Vec::new();
                for (def_var, use_var) in args {
                    let (i, here) = self.binding(*use_var, e.span)?;
                    bound.push((*def_var, i, here));
                }
                self.def_depth += 1;
                let saved = std::mem::replace(&mut self.vars, bound);
                let v = self.eval_inner(body);
                self.vars = saved;
                self.def_depth -= 1;
                let v = v.map_err(|err| through_definition(err, symbol, e.span))?;
                if def.indices.is_empty() { v } else { self.defined_tensor(v, &def.indices, indices, symbol, e.span)? }
            }
            Kind::Sum(ts) => {
                let mut acc: Option<Val> = None;
                for (neg, t) in ts {
                    let v = self.eval_inner(t)?;
                    let v = if *neg { v.neg() } else { v };
                    acc = Some(match acc {
                        None => v,
                        Some(a) => a.add(&v).map_err(|e| e.at(t.span))?,
                    });
                }
                acc.expect("a sum has a term")
            }
            Kind::Prod(fs) => {
                let vals = fs.iter().map(|f| self.eval_inner(f)).collect::<Result<Vec<_>, _>>()?;
                if vals.iter().any(|v| matches!(v, Val::T(_))) {
                    return contracted(vals, fs, e.span);
                }
                let mut it = vals.into_iter().zip(fs);
                let mut acc = it.next().expect("a product has a factor").0;
                for (v, f) in it {
                    acc = acc.mul(&v).map_err(|m| shape(f.span, m))?;
                }
                acc
            }
            Kind::Dot(a, b) => {
                let (x, y) = (self.eval_inner(a)?, self.eval_inner(b)?);
                match (&x, &y) {
                    (Val::V(p), Val::V(q)) => Val::S(p[0].mul(&q[0]).add(&p[1].mul(&q[1]))),
                    (Val::S(p), Val::S(q)) => Val::S(p.mul(q)),
                    // Index notation contracts by a repeated index; `\cdot` between indexed
                    // objects breaks its rules (a 2-vector dotted into a scalar is a wrong
                    // formula, Eq. 323: a shape error below).
                    (Val::T(_), _) | (_, Val::T(_)) => {
                        return Err(unsupported(
                            e.span,
                            "ill-formed index notation: `\\cdot` between indexed objects; contract by repeating an index, once up and once down (\\partial_\\mu T \\partial^\\mu T)",
                        ));
                    }
                    _ => {
                        return Err(shape(
                            e.span,
                            format!(
                                "`\\cdot` between a {} and a {}: a dot product needs two vectors",
                                x.shape_name(),
                                y.shape_name()
                            ),
                        ));
                    }
                }
            }
            Kind::Frac(a, b) => {
                let (x, y) = (self.eval_inner(a)?, self.eval_inner(b)?);
                let Val::S(d) = y else { return Err(shape(b.span, "a vector in a denominator")) };
                if d.v == 0.0 {
                    return Err(EvalError::Undefined { message: format!("a denominator is 0 ({})", s.describe()) });
                }
                x.scale(&d.recip())
            }
            Kind::Pow(a, b) => {
                let x = self.eval_inner(a)?;
                let Val::S(p) = self.eval_inner(b)? else { return Err(shape(b.span, "a vector exponent")) };
                // A derivative within the rounding of its scale is zero: a constant the EOS
                // computes (c_s^2 = 1/3, conformal) is a constant exponent.
                if (0..3).any(|k| p.d[k].abs() > EXPONENT_ULPS * f64::EPSILON * p.sd[k]) {
                    return Err(unsupported(b.span, "an exponent that varies: only constant exponents are read"));
                }
                // (A value with no free index is a scalar: `Val::from`.)
                if let Val::T(_) = &x {
                    return Err(unsupported(
                        a.span,
                        "ill-formed index notation: a free index under a power; write the product with the index repeated, once up and once down (X_\\mu X^\\mu)",
                    ));
                }
                let Val::S(x) = x else {
                    return Err(shape(a.span, "a vector raised to a power: write |v|^2 or v \\cdot v"));
                };
                x.powf(p.v)
                    .ok_or_else(|| EvalError::Undefined {
                        message: format!("a negative number to a fractional power ({})", s.describe()),
                    })?
                    .into()
            }
            Kind::Sqrt(a) => {
                let Val::S(x) = self.eval_inner(a)? else { return Err(shape(a.span, "the square root of a vector")) };
                x.powf(0.5)
                    .ok_or_else(|| EvalError::Undefined {
                        message: format!("the square root of a negative number ({})", s.describe()),
                    })?
                    .into()
            }
            Kind::Abs(a) => match self.eval_inner(a)? {
                Val::S(x) => Val::S(x.abs().ok_or_else(|| kink(s))?),
                Val::V(v) => Val::S(Num::norm(&v).ok_or_else(|| kink(s))?),
                Val::T(_) => return Err(shape(a.span, "the absolute value of an expression with free indices")),
            },
            Kind::Tuple(items) => {
                if items.len() != 2 {
                    return Err(unsupported(e.span, format!("a tuple of {}: vectors are (x, y)", items.len())));
                }
                let (Val::S(a), Val::S(b)) = (self.eval_inner(&items[0])?, self.eval_inner(&items[1])?) else {
                    return Err(shape(e.span, "a tuple of vectors"));
                };
                Val::V([a, b])
            }
            Kind::SphSum { var, body, kernel_weighted } => {
                // Outside the support a kernel-weighted summand is exactly zero.
                let all = 0..s.particle_count();
                let particles: Box<dyn Iterator<Item = usize>> =
                    if *kernel_weighted { Box::new(s.in_support().iter().copied()) } else { Box::new(all) };
                let mut acc: Option<Val> = None;
                for i in particles {
                    self.vars.push((*var, i, false));
                    let v = self.eval_inner(body);
                    self.vars.pop();
                    let v = v?;
                    acc = Some(match acc {
                        None => v,
                        Some(a) => a.add(&v).map_err(|e| e.at(body.span))?,
                    });
                }
                match acc {
                    Some(a) => a,
                    None => Val::S(Num::constant(0.0)),
                }
            }
            Kind::Kernel(arg) => {
                // W(|d|) is evaluated as a function of |d|² (no square root at d = 0).
                let inner = match &arg.kind {
                    Kind::Abs(inner) => inner,
                    _ => arg,
                };
                let d2 = match self.eval_inner(inner)? {
                    Val::S(x) => x.mul(&x),
                    Val::V(v) => v[0].mul(&v[0]).add(&v[1].mul(&v[1])),
                    Val::T(_) => return Err(shape(inner.span, "a kernel of an expression with free indices")),
                };
                Val::S(s.kernel_of_d2(&d2))
            }
            Kind::Grad { of, in_sum, wrt } => {
                if s.point_particle.is_some() {
                    if let Some(v) = wrt {
                        if !self.at_point(*v, e.span)? {
                            return Err(unsupported(
                                e.span,
                                "∇ with respect to the position of a particle the equation is not checked at (∇_b, or ∇_i of a sum's i): in an equation about particle a, ∇ and ∇_a are the gradient with respect to r_a",
                            ));
                        }
                    }
                    if self.densities_of_others(of) {
                        return Err(unsupported(e.span, AMBIGUOUS_GRADIENT));
                    }
                }
                let x = self.eval_inner(of)?;
                let Val::S(x) = x else { return Err(unsupported(e.span, "the gradient of a vector")) };
                if !x.exact() {
                    return Err(unsupported(e.span, NOT_DIFFERENTIABLE));
                }
                let flip = *in_sum && self.particle_gradient;
                let g = [x.part(1), x.part(2)];
                Val::V(if flip { [g[0].neg(), g[1].neg()] } else { g })
            }
            Kind::Deriv { wrt, of, total } => {
                let x = self.eval_inner(of)?;
                if !x.components().iter().all(|n| n.exact()) {
                    return Err(unsupported(e.span, NOT_DIFFERENTIABLE));
                }
                // Along the trajectory of the particle the point sits on: ∂τ + v_a·∇.
                // On a flow, along the flow (the reader reads d/dτ so only there): v^i = u^i/u^τ.
                let along = match (*total, s.point_particle, &s.flow) {
                    (true, Some(a), _) => Some(s.particle(a).velocity),
                    // (d/dx, d/dy are refused by the reader: a total derivative is in τ.)
                    (true, None, Some(f)) => {
                        let u = f.u.map(|n| n.capped(self.current));
                        let inv = u[0].recip();
                        Some([u[1].mul(&inv), u[2].mul(&inv)])
                    }
                    _ => None,
                };
                let d = |n: &Num| match along {
                    Some(v) => n.part(0).add(&v[0].mul(&n.part(1))).add(&v[1].mul(&n.part(2))),
                    None => n.part(*wrt),
                };
                match x {
                    Val::S(n) => Val::S(d(&n)),
                    Val::V(v) => Val::V([d(&v[0]), d(&v[1])]),
                    Val::T(t) => Val::T(t.map(d)),
                }
            }
            Kind::EosDeriv => Val::S(s.eos_derivative()),
            Kind::ThermoDeriv { of, wrt } => {
                let kind = s.scene.eos.kind_name();
                let g = thermo::derivative(of, wrt, s, self.defs, kind).map_err(|m| unsupported(e.span, m))?;
                Val::S(g)
            }
            Kind::Underbrace(a, _) => self.eval_inner(a)?,
            Kind::Tensor { symbol, indices, ranges, kind: TensorKind::Velocity } if s.flow.is_some() => {
                let u = s.flow.as_ref().expect("a flow").u.map(|n| n.capped(self.current));
                spacetime::velocity(&u, symbol, indices, ranges, &self.metric(), e.span)?
            }
            Kind::Tensor { symbol, indices, ranges, kind: TensorKind::Defined } => {
                // A tensor the notation defines (Δ^{μν}), read through its definition.
                let key = crate::read::symbols::defined_tensor_key(symbol, indices.len());
                let Some(def) = self.defs.get(&key) else {
                    return Err(unsupported(
                        e.span,
                        format!(
                            "`{symbol}` with {} indices: the notation defines it on the fields with no such rank (or with an index name index notation on the fields does not declare)",
                            indices.len()
                        ),
                    ));
                };
                let use_indices = spacetime::field_indices(symbol, indices, ranges, e.span)?;
                let body = def.body(s.scene.eos.kind_name()).expect("a tensor's definition is for every EOS");
                let saved = std::mem::take(&mut self.vars);
                self.def_depth += 1;
                let v = self.eval_inner(body);
                self.def_depth -= 1;
                self.vars = saved;
                let v = v.map_err(|err| through_definition(err, symbol, e.span))?;
                self.defined_tensor(v, &def.indices, &use_indices, symbol, e.span)?
            }
            Kind::Tensor { symbol, indices, ranges, kind } => {
                spacetime::symbol(*kind, symbol, indices, ranges, &self.metric(), e.span)?
            }
            Kind::FlowField { var, latex } => match &s.flow {
                Some(f) => Val::S(f.vars[*var].capped(self.current)),
                None => {
                    return Err(unsupported(
                        e.span,
                        format!(
                            "`{latex}`, unsubscripted, is a field of flows (a premise with scenes = \"flow\"): the SPH scenes have none (a particle's quantity takes its particle's subscript)"
                        ),
                    ));
                }
            },
            Kind::Comoving { of, op } => {
                let Some(f) = &s.flow else {
                    return Err(unsupported(
                        e.span,
                        format!(
                            "`{op}` = u^mu D_mu: the SPH scenes have no four-velocity field; it is read on flows (a premise with scenes = \"flow\")"
                        ),
                    ));
                };
                let (lifted, names) = spacetime::lift_components(of)?;
                let x = self.eval_inner(&lifted)?;
                let t = spacetime::covariant(x, COMOVING_INDEX, &self.metric(), e.span)?;
                let u = index::Indexed::from_fn(vec![(COMOVING_INDEX.to_string(), true)], |at| {
                    f.u[at[0]].capped(self.current)
                });
                let t = index::Indexed::product(vec![u, t], &[e.span, of.span], e.span)?;
                let t = spacetime::select_lifted(t, &names);
                Val::from(t)
            }
            Kind::MetricDet { .. } => Val::S(self.metric().determinant()),
            Kind::Partial { of, index } | Kind::Covariant { of, index, .. } => {
                self.point_gradient_allowed(of, e.span)?;
                let covariant = matches!(e.kind, Kind::Covariant { .. });
                // D_μ V_η is (DV)_{μη}: the operand's components are taken after D.
                let (x, names) = if covariant {
                    let (lifted, names) = spacetime::lift_components(of)?;
                    (self.eval_inner(&lifted)?, names)
                } else {
                    (self.eval_inner(of)?, Vec::new())
                };
                let work = spacetime::working(std::slice::from_ref(index));
                let g = self.metric();
                let t = if covariant {
                    spacetime::covariant(x, &work[0].0, &g, e.span)?
                } else {
                    spacetime::partial(x, &work[0].0, e.span)?
                };
                let t = if index.up { spacetime::raise_first(t, &g) } else { t };
                let t = spacetime::select_lifted(t, &names);
                spacetime::finish(t, std::slice::from_ref(index), &work, e.span)?
            }
            Kind::IndexSum { index, body } => {
                use crate::read::notation::IndexRange;
                let comps = if index.range == IndexRange::Spatial { 1..3 } else { 0..4 };
                match self.eval_inner(body)? {
                    // Free in the summand: its components summed.
                    Val::T(t) if t.idx.iter().any(|i| i.0 == index.name) => {
                        let slot = t.idx.iter().position(|i| i.0 == index.name).expect("found");
                        spacetime::sum_slot(&t, slot, comps).into()
                    }
                    // Contracted in the summand already: the sum is that contraction, written out.
                    v if spacetime::mentions(body, &index.name) => v,
                    // Not in the summand: each component adds the same value.
                    v => {
                        let mut acc = v.clone();
                        for _ in 1..comps.len() {
                            acc = acc.add(&v).map_err(|err| err.at(e.span))?;
                        }
                        acc
                    }
                }
            }
            Kind::Div { of, in_sum } => {
                self.point_gradient_allowed(of, e.span)?;
                let Val::V([a, b]) = self.eval_inner(of)? else {
                    return Err(shape(of.span, "`\\nabla \\cdot` of an expression that is not a 2-vector"));
                };
                if !(a.exact() && b.exact()) {
                    return Err(unsupported(e.span, NOT_DIFFERENTIABLE));
                }
                let div = a.part(1).add(&b.part(2));
                Val::S(if *in_sum && self.particle_gradient { div.neg() } else { div })
            }
            Kind::Func { f, name, arg } => {
                let Val::S(x) = self.eval_inner(arg)? else {
                    return Err(shape(arg.span, format!("`{name}` of a value that is not a scalar")));
                };
                Val::S(match f {
                    Function::Exp => x.exp(),
                    Function::Ln => x.ln().ok_or_else(|| EvalError::Undefined {
                        message: format!("the logarithm of a number that is not positive ({})", s.describe()),
                    })?,
                    Function::Kernel => unreachable!("the kernel is Kind::Kernel"),
                })
            }
        })
    }
}

/// The names of the spatial indices printed in `fs` (the notation's `spatial` list).
fn spatial_names(fs: &[Expr]) -> Vec<String> {
    use crate::read::notation::IndexRange;
    let mut out = Vec::new();
    for f in fs {
        f.walk(&mut |n| match &n.kind {
            Kind::Partial { index, .. } | Kind::Covariant { index, .. } | Kind::IndexSum { index, .. }
                if index.range == IndexRange::Spatial =>
            {
                out.push(index.name.clone())
            }
            Kind::Def { indices, .. } => {
                out.extend(indices.iter().filter(|i| i.range == IndexRange::Spatial).map(|i| i.name.clone()))
            }
            Kind::Tensor { indices, ranges, .. } => out.extend(
                indices.iter().zip(ranges).filter(|(_, r)| **r == Some(IndexRange::Spatial)).map(|(i, _)| i.0.clone()),
            ),
            _ => {}
        });
    }
    out
}

/// A product with a tensor among its factors: contracted by the indices (Einstein's
/// convention); a 2-vector among them has no index to contract.
fn contracted(vals: Vec<Val>, fs: &[Expr], span: Span) -> Result<Val, EvalError> {
    let mut factors = Vec::with_capacity(vals.len());
    for (v, f) in vals.into_iter().zip(fs) {
        factors.push(match v {
            Val::S(n) => index::Indexed::scalar(n),
            Val::T(t) => t,
            Val::V(_) => {
                return Err(shape(
                    f.span,
                    "a 2-vector times a tensor: write the vector's components in index notation",
                ));
            }
        });
    }
    // A spatial index twice in the same position (∂_i ∂_i across factors) is the plane's
    // Euclidean sum: the second is moved by δ_ij (values unchanged on the projected slots).
    let spatial = spatial_names(fs);
    let mut seen: Vec<index::Index> = Vec::new();
    for t in &mut factors {
        for i in &mut t.idx {
            if spatial.contains(&i.0) && seen.contains(i) {
                i.1 = !i.1;
            }
        }
        seen.extend(t.idx.iter().cloned());
    }
    let spans: Vec<Span> = fs.iter().map(|f| f.span).collect();
    Ok(index::Indexed::product(factors, &spans, span)?.into())
}

/// How many derivatives deep an expression is (definitions included): the order its values
/// must carry. A derivative along the EOS counts one (its values are carried to first order).
pub fn derivative_depth(e: &Expr, defs: &BTreeMap<String, Definition>) -> usize {
    derivative_depth_in(e, defs, 0)
}

fn derivative_depth_in(e: &Expr, defs: &BTreeMap<String, Definition>, guard: usize) -> usize {
    let inner = |x: &Expr| derivative_depth_in(x, defs, guard);
    match &e.kind {
        Kind::Grad { of, .. }
        | Kind::Deriv { of, .. }
        | Kind::Partial { of, .. }
        | Kind::Covariant { of, .. }
        | Kind::Div { of, .. }
        | Kind::Comoving { of, .. } => 1 + inner(of),
        Kind::EosDeriv | Kind::ThermoDeriv { .. } => 1,
        Kind::Def { key, .. } if guard < 8 => defs
            .get(key)
            .map_or(0, |d| d.bodies.iter().map(|(_, b)| derivative_depth_in(b, defs, guard + 1)).max().unwrap_or(0)),
        _ => e.children().into_iter().map(inner).max().unwrap_or(0),
    }
}

/// The operator that would take a third derivative (values carry derivatives to second
/// order): the innermost derivative whose depth passes `num::MAX_ORDER`, or, where that lies
/// inside a definition, the definition's use.
pub fn beyond_order(e: &Expr, defs: &BTreeMap<String, Definition>) -> Option<Span> {
    let mut found = None;
    e.walk(&mut |n| {
        if found.is_none() && derivative_depth(n, defs) > num::MAX_ORDER as usize {
            let deeper = n.children().into_iter().any(|c| derivative_depth(c, defs) > num::MAX_ORDER as usize);
            if !deeper {
                found = Some(n.span);
            }
        }
    });
    found
}

/// The contracted index of D X = u^μ D_μ X: a name no document can print.
const COMOVING_INDEX: &str = "#comoving";

/// An error inside a definition's body, placed at the use (a notation's definition has no
/// place in the document; a document's is named by the symbol). The body's spans are the
/// definition's, never inside the use.
fn through_definition(err: EvalError, symbol: &str, at: Span) -> EvalError {
    match err {
        EvalError::Unsupported { message, .. } => {
            unsupported(at, format!("`{symbol}`, through its definition: {message}"))
        }
        other => other,
    }
}

/// The rounding, in units of ε of its scale, under which an exponent's derivative is zero.
const EXPONENT_ULPS: f64 = 64.0;

/// What a flow has no reading of.
const ON_A_FLOW: &str = "a flow has no particles: an SPH sum, a particle's quantity or the kernel, in an equation decided on flows (a document mixing a flow's fields with SPH sums is not checkable)";

/// ∇_a of another particle's density: two readings, and the notation decides neither.
const AMBIGUOUS_GRADIENT: &str = "∇ of another particle's density σ_b in an equation about particle a: the SPH derivative ∂σ_b/∂r_a (= ν_a ∇_a W_ab) or the field-point gradient (0, as a sum over i reads σ_i)? The notation decides neither: write the terms out";

/// Why a value's derivative parts are not its derivatives.
const NOT_DIFFERENTIABLE: &str = "a third derivative, or a derivative of a quantity at another particle's position: values carry derivatives up to second order, at the field point";

fn kink(s: &Sample) -> EvalError {
    EvalError::Undefined { message: format!("|…| of zero with a nonzero derivative (a kink) at {}", s.describe()) }
}
