//! Tensor expressions in index notation (Appendix A), evaluated over a sampled metric and a
//! unit timelike 4-velocity: each value is a dense array over its free indices (name and
//! position, in order), with a second array, the rounding scale: the sum of the magnitudes
//! of the products contracted into each component. A repeated index, once up and once
//! down, is summed; raising and lowering go through the metric.

use super::EvalError;
use crate::read::Notation;
use crate::read::{Expr, Kind, Span};
use nalgebra::{Matrix4, Vector4};

/// A metric and a normalized timelike 4-velocity.
#[derive(Clone, Debug)]
pub struct TensorCtx {
    pub metric: &'static str,
    /// g_{μν}
    pub g: Matrix4<f64>,
    /// g^{μν}
    pub ginv: Matrix4<f64>,
    /// u^μ
    pub u: Vector4<f64>,
    /// u_μ
    pub ul: Vector4<f64>,
    /// u^0 (u^τ), the Lorentz factor in the frame of the coordinates.
    pub gamma: f64,
}

impl TensorCtx {
    /// Minkowski (t, x, y, z): u = γ(1, β n̂), |n̂| = 1.
    pub fn minkowski(gamma: f64, dir: [f64; 3]) -> Self {
        let g = Matrix4::from_diagonal(&Vector4::new(1.0, -1.0, -1.0, -1.0));
        Self::with(g, "Minkowski (t,x,y,z)", gamma, dir, 1.0)
    }

    /// Milne (τ, x, y, η), g = diag(1, −1, −1, −τ²): u^η = p n̂_3/τ so that u·u = 1.
    pub fn milne(gamma: f64, dir: [f64; 3], tau: f64) -> Self {
        let g = Matrix4::from_diagonal(&Vector4::new(1.0, -1.0, -1.0, -tau * tau));
        Self::with(g, "Milne (tau,x,y,eta)", gamma, dir, tau)
    }

    fn with(g: Matrix4<f64>, metric: &'static str, gamma: f64, dir: [f64; 3], eta_scale: f64) -> Self {
        let p = (gamma * gamma - 1.0).max(0.0).sqrt();
        let u = Vector4::new(gamma, p * dir[0], p * dir[1], p * dir[2] / eta_scale);
        let ginv = Matrix4::from_diagonal(&g.diagonal().map(|d| 1.0 / d));
        TensorCtx { metric, ul: g * u, g, ginv, u, gamma }
    }
}

pub use super::index::Index;
use super::index::{Component, Indexed, index_set};

/// A component of a tensor over a sampled metric and u: its value, and its rounding scale
/// (the sum of the magnitudes of the products contracted into it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plain {
    pub v: f64,
    pub s: f64,
}

impl Component for Plain {
    fn zero() -> Self {
        Plain { v: 0.0, s: 0.0 }
    }
    fn add(&self, o: &Self) -> Self {
        Plain { v: self.v + o.v, s: self.s + o.s }
    }
    fn mul(&self, o: &Self) -> Self {
        Plain { v: self.v * o.v, s: self.s * o.s }
    }
    fn neg(&self) -> Self {
        // A sign change rounds nothing.
        Plain { v: -self.v, s: self.s }
    }
}

/// A tensor over a sampled metric and u.
pub type Tensor = Indexed<Plain>;

impl Tensor {
    /// A rank-0 tensor: a value with its scale.
    pub fn number(v: f64, s: f64) -> Tensor {
        Indexed::scalar(Plain { v, s })
    }
    fn exact(x: f64) -> Plain {
        Plain { v: x, s: x.abs() }
    }
    pub fn is_finite(&self) -> bool {
        self.c.iter().all(|x| x.v.is_finite() && x.s.is_finite())
    }
}

fn metric_components(m: &Matrix4<f64>) -> [[Plain; 4]; 4] {
    [0, 1, 2, 3].map(|i| [0, 1, 2, 3].map(|j| Tensor::exact(m[(i, j)])))
}

fn shape(span: Span, message: String) -> EvalError {
    EvalError::Shape { span, message }
}

fn ill_formed(span: Span, message: String) -> EvalError {
    EvalError::Unsupported { span, message }
}

/// Keeps a defined tensor for its sample; the cache is bounded (cleared past 64 entries),
/// which decides only the time.
fn remember(entry: ((u64, String), usize, [u64; 8], Tensor)) {
    MEMO.with(|m| {
        let mut m = m.borrow_mut();
        if m.len() > 64 {
            m.clear();
        }
        m.push(entry);
    });
}

pub struct TensorEnv<'a> {
    pub ctx: &'a TensorCtx,
    pub nt: &'a Notation,
}

thread_local! {
    /// Defined tensors at their definitions' index positions, per notation and sample (keyed
    /// by the notation's number and the sample's u and metric, which fix them), so that Δ is
    /// built once per sample.
    static MEMO: std::cell::RefCell<Vec<((u64, String), usize, [u64; 8], Tensor)>> = const { std::cell::RefCell::new(Vec::new()) };
}

fn key(c: &TensorCtx) -> [u64; 8] {
    let mut k = [0u64; 8];
    for i in 0..4 {
        k[i] = c.u[i].to_bits();
        k[4 + i] = c.g[(i, i)].to_bits();
    }
    k
}

impl TensorEnv<'_> {
    pub fn eval(&self, e: &Expr) -> Result<Tensor, EvalError> {
        let t = self.eval_inner(e, 0)?;
        if !t.is_finite() {
            return Err(EvalError::Undefined {
                message: format!("a component overflows in the {} metric", self.ctx.metric),
            });
        }
        Ok(t)
    }

    fn eval_inner(&self, e: &Expr, depth: usize) -> Result<Tensor, EvalError> {
        Ok(match &e.kind {
            Kind::Num(x) => Tensor::number(*x, x.abs()),
            Kind::Tensor { symbol, indices, .. } => self.symbol(symbol, indices, e.span, depth)?,
            Kind::Sum(ts) => {
                let mut acc: Option<Tensor> = None;
                for (neg, t) in ts {
                    let v = self.eval_inner(t, depth)?;
                    acc = Some(match acc {
                        None => {
                            if *neg {
                                v.negated()
                            } else {
                                v
                            }
                        }
                        Some(a) => a.plus(&v, *neg, t.span)?,
                    });
                }
                acc.expect("a sum has a term")
            }
            Kind::Prod(fs) => {
                let factors = fs.iter().map(|f| self.eval_inner(f, depth)).collect::<Result<Vec<_>, _>>()?;
                let spans: Vec<Span> = fs.iter().map(|f| f.span).collect();
                Tensor::product(factors, &spans, e.span)?
            }
            Kind::Frac(a, b) => {
                let d = self.eval_inner(b, depth)?;
                if d.rank() > 0 {
                    return Err(shape(b.span, "a tensor in a denominator".into()));
                }
                let d = d.c[0];
                if d.v == 0.0 {
                    return Err(EvalError::Undefined { message: "a denominator is 0".into() });
                }
                let n = self.eval_inner(a, depth)?;
                // 1/d carries d's relative rounding.
                let k = 1.0 / d.v;
                let rel = d.s / d.v.abs();
                n.map(|x| Plain { v: x.v * k, s: (x.s + x.v.abs() * rel) * k.abs() })
            }
            Kind::Pow(a, b) => {
                let (x, p) = (self.eval_inner(a, depth)?, self.eval_inner(b, depth)?);
                if x.rank() > 0 || p.rank() > 0 {
                    return Err(shape(e.span, "a power of a tensor: write the contraction".into()));
                }
                let v = x.c[0].v.powf(p.c[0].v);
                Tensor::number(v, v.abs())
            }
            Kind::Underbrace(a, _) => self.eval_inner(a, depth)?,
            // The scalar reader's `\cdot` is the 2-vector dot product; among indexed factors
            // the indices decide every contraction, so the notation leaves it unread.
            Kind::Dot(..) => {
                return Err(ill_formed(
                    e.span,
                    "`\\cdot` in a tensor expression: write the factors side by side (their indices decide the contraction)".into(),
                ));
            }
            _ => return Err(ill_formed(e.span, "an SPH quantity in a tensor expression".into())),
        })
    }

    fn symbol(&self, symbol: &str, indices: &[Index], span: Span, depth: usize) -> Result<Tensor, EvalError> {
        let c = self.ctx;
        use crate::read::notation::TensorKind;
        let t = match self.nt.tensors.get(symbol).map(|t| t.kind) {
            Some(TensorKind::Metric) => {
                let (a, b) = (indices[0].1, indices[1].1);
                Tensor::from_fn(indices.to_vec(), |at| {
                    Tensor::exact(match (a, b) {
                        (false, false) => c.g[(at[0], at[1])],
                        (true, true) => c.ginv[(at[0], at[1])],
                        _ => f64::from(u8::from(at[0] == at[1])),
                    })
                })
            }
            Some(TensorKind::Kronecker) => {
                Tensor::from_fn(indices.to_vec(), |at| Tensor::exact(f64::from(u8::from(at[0] == at[1]))))
            }
            Some(TensorKind::Velocity) => {
                let low = !indices[0].1;
                Tensor::from_fn(indices.to_vec(), |at| Tensor::exact(if low { c.ul[at[0]] } else { c.u[at[0]] }))
            }
            Some(_) => {
                let def = self
                    .nt
                    .tensor_defs
                    .iter()
                    .find(|d| d.symbol == symbol && d.indices.len() == indices.len())
                    .ok_or_else(|| {
                    ill_formed(span, format!("`{symbol}` with {} indices is not defined", indices.len()))
                })?;
                if depth > 8 {
                    return Err(ill_formed(
                        span,
                        format!("`{symbol}` is defined in a circle (or more than 9 definitions deep)"),
                    ));
                }
                let memo = MEMO.with(|m| {
                    m.borrow()
                        .iter()
                        .find(|(s, r, k, _)| {
                            s.0 == self.nt.tensor_defs_id && s.1 == symbol && *r == indices.len() && *k == key(c)
                        })
                        .map(|e| e.3.clone())
                });
                let value = match memo {
                    Some(t) => t,
                    None => {
                        let t = self.eval_inner(&def.rhs, depth + 1)?;
                        remember(((self.nt.tensor_defs_id, symbol.to_string()), indices.len(), key(c), t.clone()));
                        t
                    }
                };
                let (want, got) = (index_set(&def.indices), index_set(&value.idx));
                if want != got {
                    return Err(shape(
                        span,
                        format!(
                            "the definition of `{symbol}` has free indices {{{}}}, its left side {{{}}}",
                            got.join(" "),
                            want.join(" ")
                        ),
                    ));
                }
                // The use-site's names and positions; a name repeated within the symbol is a trace.
                let (up, down) = (metric_components(&c.ginv), metric_components(&c.g));
                return value.permuted(&def.indices).as_used(indices, &up, &down, span);
            }
            None => return Err(ill_formed(span, format!("`{symbol}` is not a tensor of the notation"))),
        };
        t.traced(span)
    }
}

/// |a − b| relative to both scales, the largest over components; a bare 0 stands for the
/// zero tensor of the other side's indices.
pub fn relative_residual(a: &Tensor, b: &Tensor, span: Span) -> Result<f64, EvalError> {
    let d = difference(a, b, span)?;
    let mut worst = 0.0f64;
    for x in &d.c {
        if x.v != 0.0 {
            worst = worst.max(if x.s > 0.0 { x.v.abs() / x.s } else { f64::MAX });
        }
    }
    Ok(worst)
}

/// a − b, a bare 0 on either side taken as the zero tensor of the other's indices.
fn difference(a: &Tensor, b: &Tensor, span: Span) -> Result<Tensor, EvalError> {
    let zero_like = |t: &Tensor, like: &Tensor| t.rank() == 0 && t.c[0].v == 0.0 && like.rank() > 0;
    if zero_like(a, b) {
        return Ok(b.negated());
    }
    if zero_like(b, a) {
        return Ok(a.clone());
    }
    a.plus(b, true, span)
}

/// The largest absolute difference over components.
pub fn absolute_residual(a: &Tensor, b: &Tensor, span: Span) -> Result<f64, EvalError> {
    Ok(difference(a, b, span)?.c.iter().fold(0.0f64, |m, x| m.max(x.v.abs())))
}
