//! A number with its derivative parts in (τ, x, y) — first order, and second order where an
//! expression needs them — and a rounding scale for each part (a truncated Taylor jet with
//! the magnitudes of the products formed beside it).

/// Second-order parts: H[k][l] = ∂_k∂_l, symmetric.
pub type Hessian = [[f64; 3]; 3];

const ZERO_H: Hessian = [[0.0; 3]; 3];

/// `v`, its first derivative parts `d` and second `h`; `sv`, `sd`, `sh` their rounding scales
/// (the magnitudes of the products formed, propagated to the order carried); `order`: how
/// many orders of parts are true derivatives (2: `d` and `h`; 1: `d`, and `h` is unset; 0:
/// neither, a derivative of it is not defined). A derivative lowers the order by one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num {
    pub v: f64,
    pub d: [f64; 3],
    pub sv: f64,
    pub sd: [f64; 3],
    pub h: Hessian,
    pub sh: Hessian,
    pub order: u8,
}

/// The highest order carried.
pub const MAX_ORDER: u8 = 2;

/// A result of nonzero operands that falls below the smallest normal f64: its digits are gone
/// (both sides of `x^{10^6} = 2 x^{10^6}` would be 0, and the equation hold), so the value is
/// made NaN and the sample is undefined.
fn underflows(result: f64) -> bool {
    result.abs() < f64::MIN_POSITIVE
}

const UNDERFLOW: Num =
    Num { v: f64::NAN, d: [0.0; 3], sv: f64::NAN, sd: [0.0; 3], h: ZERO_H, sh: ZERO_H, order: MAX_ORDER };

fn map2(f: impl Fn(usize, usize) -> f64) -> Hessian {
    [0, 1, 2].map(|k| [0, 1, 2].map(|l| f(k, l)))
}

impl Num {
    /// A constant: every derivative is 0, to every order carried.
    pub fn constant(x: f64) -> Num {
        Num { v: x, d: [0.0; 3], sv: x.abs(), sd: [0.0; 3], h: ZERO_H, sh: ZERO_H, order: MAX_ORDER }
    }
    /// A coordinate: derivative 1 in its own direction.
    pub fn variable(x: f64, k: usize) -> Num {
        let mut d = [0.0; 3];
        d[k] = 1.0;
        Num { v: x, d, sv: x.abs(), sd: [0.0; 3], h: ZERO_H, sh: ZERO_H, order: MAX_ORDER }
    }
    /// A value known to first order (its second parts unset).
    pub fn first_order(v: f64, d: [f64; 3], sv: f64, sd: [f64; 3]) -> Num {
        Num { v, d, sv, sd, h: ZERO_H, sh: ZERO_H, order: 1 }
    }
    /// A value known to second order.
    pub fn second_order(v: f64, d: [f64; 3], h: Hessian, sv: f64, sd: [f64; 3], sh: Hessian) -> Num {
        Num { v, d, sv, sd, h, sh, order: 2 }
    }
    /// The same value with its order capped (parts past it are not derivatives).
    pub fn capped(&self, order: u8) -> Num {
        Num { order: self.order.min(order), ..*self }
    }
    /// Whether its first parts are derivatives (it can be differentiated once).
    pub fn exact(&self) -> bool {
        self.order >= 1
    }
    /// Derivative part `k` as a number of its own, one order lower.
    pub fn part(&self, k: usize) -> Num {
        Num {
            v: self.d[k],
            d: self.h[k],
            sv: self.sd[k],
            sd: self.sh[k],
            h: ZERO_H,
            sh: ZERO_H,
            order: self.order.saturating_sub(1),
        }
    }
    pub fn neg(&self) -> Num {
        Num { v: -self.v, d: self.d.map(|x| -x), h: self.h.map(|r| r.map(|x| -x)), ..*self }
    }
    pub fn add(&self, o: &Num) -> Num {
        let order = self.order.min(o.order);
        let second = order >= 2;
        Num {
            v: self.v + o.v,
            d: [0, 1, 2].map(|k| self.d[k] + o.d[k]),
            sv: self.sv + o.sv,
            sd: [0, 1, 2].map(|k| self.sd[k] + o.sd[k]),
            h: if second { map2(|k, l| self.h[k][l] + o.h[k][l]) } else { ZERO_H },
            sh: if second { map2(|k, l| self.sh[k][l] + o.sh[k][l]) } else { ZERO_H },
            order,
        }
    }
    pub fn mul(&self, o: &Num) -> Num {
        let order = self.order.min(o.order);
        let (a, b) = (self, o);
        let (h, sh) = if order >= 2 {
            (
                map2(|k, l| a.h[k][l] * b.v + a.d[k] * b.d[l] + a.d[l] * b.d[k] + a.v * b.h[k][l]),
                // Each product's scale, s_x|y| + |x|s_y, summed over the four products.
                map2(|k, l| {
                    a.sh[k][l] * b.v.abs()
                        + a.h[k][l].abs() * b.sv
                        + a.sd[k] * b.d[l].abs()
                        + a.d[k].abs() * b.sd[l]
                        + a.sd[l] * b.d[k].abs()
                        + a.d[l].abs() * b.sd[k]
                        + a.sv * b.h[k][l].abs()
                        + a.v.abs() * b.sh[k][l]
                }),
            )
        } else {
            (ZERO_H, ZERO_H)
        };
        if a.v != 0.0 && b.v != 0.0 && underflows(a.v * b.v) {
            return UNDERFLOW;
        }
        Num {
            v: a.v * b.v,
            d: [0, 1, 2].map(|k| a.d[k] * b.v + a.v * b.d[k]),
            sv: a.sv * b.v.abs() + a.v.abs() * b.sv,
            sd: [0, 1, 2]
                .map(|k| a.sd[k] * b.v.abs() + a.d[k].abs() * b.sv + a.sv * b.d[k].abs() + a.v.abs() * b.sd[k]),
            h,
            sh,
            order,
        }
    }
    /// f(self) given f, f', f'' and f''' at self.v (f''' enters only the second parts' scale).
    pub fn unary(&self, f: f64, f1: f64, f2: f64, f3: f64) -> Num {
        let x = self;
        let (h, sh) = if x.order >= 2 {
            (
                map2(|k, l| f1 * x.h[k][l] + f2 * x.d[k] * x.d[l]),
                // f'·x_kl: f' moves by |f''|s_x, x_kl by s(x_kl), the product rounds;
                // f''·x_k x_l: f'' moves by |f'''|s_x, each factor by its scale.
                map2(|k, l| {
                    let xkl = (x.d[k] * x.d[l]).abs();
                    f1.abs() * x.sh[k][l]
                        + (f2 * x.h[k][l]).abs() * x.sv
                        + (f1 * x.h[k][l]).abs()
                        + f2.abs() * (x.sd[k] * x.d[l].abs() + x.d[k].abs() * x.sd[l])
                        + f3.abs() * xkl * x.sv
                        + 2.0 * f2.abs() * xkl
                }),
            )
        } else {
            (ZERO_H, ZERO_H)
        };
        Num {
            v: f,
            d: x.d.map(|dx| f1 * dx),
            sv: f1.abs() * x.sv + f.abs(),
            sd: [0, 1, 2].map(|k| f1.abs() * x.sd[k] + (f2 * x.d[k]).abs() * x.sv + (f1 * x.d[k]).abs()),
            h,
            sh,
            order: x.order,
        }
    }
    pub fn recip(&self) -> Num {
        let x = self.v;
        let x2 = x * x;
        self.unary(1.0 / x, -1.0 / x2, 2.0 / (x2 * x), -6.0 / (x2 * x2))
    }
    fn has_parts(&self) -> bool {
        self.d != [0.0; 3] || (self.order >= 2 && self.h != ZERO_H)
    }
    /// x^p; None where it is undefined (a negative base to a fractional power, 0 to a
    /// power whose derivative is infinite while the base varies).
    pub fn powf(&self, p: f64) -> Option<Num> {
        let x = self.v;
        if p == 1.0 {
            return Some(*self);
        }
        if p.fract() == 0.0 && p.abs() <= 64.0 {
            let n = p as i32;
            if x == 0.0 && n < 0 {
                return None;
            }
            // p(p−1)…(p−j+1) x^(n−j), zero once the power is used up (n ≥ 0).
            let der = |j: i32| -> f64 {
                if n >= 0 && j > n {
                    return 0.0;
                }
                let c: f64 = (0..j).map(|i| p - f64::from(i)).product();
                c * x.powi(n - j)
            };
            if x != 0.0 && underflows(x.powi(n)) {
                return Some(UNDERFLOW);
            }
            return Some(self.unary(x.powi(n), der(1), der(2), der(3)));
        }
        // At 0, x^p has a finite derivative of each order carried only for p ≥ that order.
        let limit = if self.order >= 2 { 2.0 } else { 1.0 };
        if x < 0.0 || (x == 0.0 && (p < limit && self.has_parts())) {
            return None;
        }
        if x == 0.0 {
            return Some(Num { v: 0.0, d: [0.0; 3], sv: 0.0, sd: [0.0; 3], h: ZERO_H, sh: ZERO_H, order: self.order });
        }
        let der = |j: i32| -> f64 {
            let c: f64 = (0..j).map(|i| p - f64::from(i)).product();
            c * x.powf(p - f64::from(j))
        };
        if underflows(x.powf(p)) {
            return Some(UNDERFLOW);
        }
        Some(self.unary(x.powf(p), der(1), der(2), der(3)))
    }
    pub fn abs(&self) -> Option<Num> {
        if self.v == 0.0 {
            return (!self.has_parts()).then_some(*self);
        }
        let s = self.v.signum();
        Some(self.unary(self.v.abs(), s, 0.0, 0.0))
    }
    /// e^x.
    pub fn exp(&self) -> Num {
        let e = self.v.exp();
        if underflows(e) {
            return UNDERFLOW;
        }
        self.unary(e, e, e, e)
    }
    /// ln x; None for x ≤ 0.
    pub fn ln(&self) -> Option<Num> {
        let x = self.v;
        (x > 0.0).then(|| self.unary(x.ln(), 1.0 / x, -1.0 / (x * x), 2.0 / (x * x * x)))
    }
    /// |v| of a 2-vector (its norm); None at 0 with a nonzero derivative (a kink).
    pub fn norm(v: &[Num; 2]) -> Option<Num> {
        let n2 = v[0].mul(&v[0]).add(&v[1].mul(&v[1]));
        if n2.v == 0.0 {
            let flat = !n2.has_parts() && !v[0].has_parts() && !v[1].has_parts();
            return flat.then_some(Num {
                v: 0.0,
                d: [0.0; 3],
                sv: 0.0,
                sd: [0.0; 3],
                h: ZERO_H,
                sh: ZERO_H,
                order: v[0].order.min(v[1].order),
            });
        }
        n2.powf(0.5)
    }
    /// Zero with every part and scale zero (a term it multiplies adds nothing, not even rounding).
    pub fn is_zero(&self) -> bool {
        self.v == 0.0
            && self.sv == 0.0
            && self.d == [0.0; 3]
            && self.sd == [0.0; 3]
            && (self.order < 2 || (self.h == ZERO_H && self.sh == ZERO_H))
    }
    pub fn is_finite(&self) -> bool {
        let second = self.order < 2 || self.h.iter().chain(&self.sh).flatten().all(|x| x.is_finite());
        second && self.v.is_finite() && self.sv.is_finite() && self.d.iter().chain(&self.sd).all(|x| x.is_finite())
    }
}

impl super::index::Component for Num {
    fn zero() -> Self {
        Num::constant(0.0)
    }
    fn add(&self, o: &Self) -> Self {
        Num::add(self, o)
    }
    fn mul(&self, o: &Self) -> Self {
        Num::mul(self, o)
    }
    fn neg(&self) -> Self {
        Num::neg(self)
    }
}

/// A tensor on the fields: a `Num` per component, over its free indices.
pub type FieldTensor = super::index::Indexed<Num>;

/// A scalar, a spatial 2-vector (x, y), or a tensor with free indices (index notation on
/// the fields; a tensor with no free index is a scalar).
#[derive(Clone, Debug, PartialEq)]
pub enum Val {
    S(Num),
    V([Num; 2]),
    T(FieldTensor),
}

impl From<Num> for Val {
    fn from(n: Num) -> Val {
        Val::S(n)
    }
}

impl From<FieldTensor> for Val {
    /// A tensor with no free index is the scalar it is.
    fn from(t: FieldTensor) -> Val {
        if t.rank() == 0 { Val::S(t.c[0]) } else { Val::T(t) }
    }
}

fn free_indices(t: &FieldTensor) -> String {
    super::index::index_set(&t.idx).join(" ")
}

impl Val {
    pub fn shape_name(&self) -> &'static str {
        match self {
            Val::S(_) => "scalar",
            Val::V(_) => "vector",
            Val::T(_) => "tensor",
        }
    }
    /// The shape in words, with a tensor's free indices.
    pub fn described(&self) -> String {
        match self {
            Val::T(t) => format!("tensor with free indices {{{}}}", free_indices(t)),
            other => other.shape_name().to_string(),
        }
    }
    pub fn neg(&self) -> Val {
        match self {
            Val::S(a) => Val::S(a.neg()),
            Val::V(v) => Val::V([v[0].neg(), v[1].neg()]),
            Val::T(t) => Val::T(t.negated()),
        }
    }
    /// The sum of two values. In index notation a scalar is a tensor with no index, and terms
    /// whose free indices differ break its rules (`Unsupported`: refused); a scalar added to a
    /// 2-vector is a wrong formula (`Shape`). The error's span is the caller's (`EvalError::at`).
    pub fn add(&self, o: &Val) -> Result<Val, super::EvalError> {
        let span = Default::default();
        match (self, o) {
            (Val::S(a), Val::S(b)) => Ok(Val::S(a.add(b))),
            (Val::V(a), Val::V(b)) => Ok(Val::V([a[0].add(&b[0]), a[1].add(&b[1])])),
            (Val::T(a), Val::T(b)) => a.plus(b, false, span).map(Val::from),
            (Val::T(a), Val::S(b)) => a.plus(&FieldTensor::scalar(*b), false, span).map(Val::from),
            (Val::S(a), Val::T(b)) => FieldTensor::scalar(*a).plus(b, false, span).map(Val::from),
            _ => Err(super::EvalError::Shape {
                span,
                message: format!("a {} added to a {}", o.described(), self.described()),
            }),
        }
    }
    /// The product of two values; tensors are contracted by their indices.
    pub fn mul(&self, o: &Val) -> Result<Val, String> {
        match (self, o) {
            (Val::S(a), Val::S(b)) => Ok(Val::S(a.mul(b))),
            (Val::S(a), Val::V(v)) | (Val::V(v), Val::S(a)) => Ok(Val::V([v[0].mul(a), v[1].mul(a)])),
            (Val::S(a), Val::T(t)) | (Val::T(t), Val::S(a)) => Ok(Val::T(t.map(|x| x.mul(a)))),
            (Val::T(a), Val::T(b)) => {
                a.times(b, Default::default()).map(Val::from).map_err(|e| e.message().to_string())
            }
            (Val::V(_), Val::T(_)) | (Val::T(_), Val::V(_)) => {
                Err("a 2-vector times a tensor: write the vector's components in index notation".into())
            }
            _ => Err("two vectors side by side: a product of vectors needs `\\cdot`".into()),
        }
    }
    pub fn scale(&self, k: &Num) -> Val {
        match self {
            Val::S(a) => Val::S(a.mul(k)),
            Val::V(v) => Val::V([v[0].mul(k), v[1].mul(k)]),
            Val::T(t) => Val::T(t.map(|x| x.mul(k))),
        }
    }
    pub fn components(&self) -> Vec<&Num> {
        match self {
            Val::S(a) => vec![a],
            Val::V(v) => v.iter().collect(),
            Val::T(t) => t.c.iter().collect(),
        }
    }
    pub fn is_finite(&self) -> bool {
        self.components().iter().all(|n| n.is_finite())
    }
}

/// The component of a tensor residual that is worst, named by its indices' values
/// (`\mu = \tau, \nu = \eta`).
pub fn worst_component(a: &Val, b: &Val) -> Option<String> {
    let (Val::T(p), Val::T(q)) = (a, b) else { return None };
    let q = (super::index::index_set(&p.idx) == super::index::index_set(&q.idx)).then(|| q.permuted(&p.idx))?;
    let k = worst_of(&p.c, &q.c).1?;
    let mut at = vec![0; p.rank()];
    super::index::unflatten(k, &mut at);
    const NAMES: [&str; 4] = ["\\tau", "x", "y", "\\eta"];
    Some(p.idx.iter().zip(&at).map(|((n, _), c)| format!("{n} = {}", NAMES[*c])).collect::<Vec<_>>().join(", "))
}

/// The largest |x − y| relative to both rounding scales over paired components, and where
/// (None where every pair is equal).
fn worst_of(x: &[Num], y: &[Num]) -> (f64, Option<usize>) {
    let mut worst = (0.0f64, None);
    for (k, (p, q)) in x.iter().zip(y).enumerate() {
        let diff = (p.v - q.v).abs();
        if diff == 0.0 {
            continue;
        }
        let scale = p.sv + q.sv;
        // Both sides exactly representable yet different: as far from holding as can be.
        let r = if scale > 0.0 { diff / scale } else { f64::MAX };
        if r > worst.0 {
            worst = (r, Some(k));
        }
    }
    worst
}

/// |a − b| relative to the rounding scales of both, the largest over components; Err when
/// the shapes (or a tensor's free indices) differ.
pub fn relative_residual(a: &Val, b: &Val) -> Result<f64, String> {
    let (x, y): (Vec<Num>, Vec<Num>) = match (a, b) {
        (Val::S(p), Val::S(q)) => (vec![*p], vec![*q]),
        (Val::V(p), Val::V(q)) => (p.to_vec(), q.to_vec()),
        (Val::T(p), Val::T(q)) => {
            if super::index::index_set(&p.idx) != super::index::index_set(&q.idx) {
                return Err(format!("a {} set equal to a {}", b.described(), a.described()));
            }
            (p.c.clone(), q.permuted(&p.idx).c)
        }
        _ => return Err(format!("a {} set equal to a {}", b.described(), a.described())),
    };
    Ok(worst_of(&x, &y).0)
}
