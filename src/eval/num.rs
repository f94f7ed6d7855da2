//! A number with its dual parts (∂τ, ∂x, ∂y) and a first-order rounding scale for each.

/// `v` and its derivative parts `d`; `sv`, `sd` their rounding scales (the magnitudes of
/// the products formed, propagated to first order); `exact`: `d` are true derivatives (a
/// derivative's own parts are not: it is differentiated once).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num {
    pub v: f64,
    pub d: [f64; 3],
    pub sv: f64,
    pub sd: [f64; 3],
    pub exact: bool,
}

impl Num {
    pub fn constant(x: f64) -> Num {
        Num { v: x, d: [0.0; 3], sv: x.abs(), sd: [0.0; 3], exact: true }
    }
    /// A coordinate: derivative 1 in its own direction.
    pub fn variable(x: f64, k: usize) -> Num {
        let mut d = [0.0; 3];
        d[k] = 1.0;
        Num { v: x, d, sv: x.abs(), sd: [0.0; 3], exact: true }
    }
    /// Derivative part `k` as a number of its own (no further derivative).
    pub fn part(&self, k: usize) -> Num {
        Num { v: self.d[k], d: [0.0; 3], sv: self.sd[k], sd: [0.0; 3], exact: false }
    }
    pub fn neg(&self) -> Num {
        Num { v: -self.v, d: self.d.map(|x| -x), ..*self }
    }
    pub fn add(&self, o: &Num) -> Num {
        Num {
            v: self.v + o.v,
            d: [0, 1, 2].map(|k| self.d[k] + o.d[k]),
            sv: self.sv + o.sv,
            sd: [0, 1, 2].map(|k| self.sd[k] + o.sd[k]),
            exact: self.exact && o.exact,
        }
    }
    pub fn mul(&self, o: &Num) -> Num {
        Num {
            v: self.v * o.v,
            d: [0, 1, 2].map(|k| self.d[k] * o.v + self.v * o.d[k]),
            sv: self.sv * o.v.abs() + self.v.abs() * o.sv,
            sd: [0, 1, 2].map(|k| {
                self.sd[k] * o.v.abs() + self.d[k].abs() * o.sv + self.sv * o.d[k].abs() + self.v.abs() * o.sd[k]
            }),
            exact: self.exact && o.exact,
        }
    }
    /// f(self) given f, f', f'' at self.v.
    pub fn unary(&self, f: f64, f1: f64, f2: f64) -> Num {
        Num {
            v: f,
            d: self.d.map(|x| f1 * x),
            sv: f1.abs() * self.sv + f.abs(),
            sd: [0, 1, 2].map(|k| f1.abs() * self.sd[k] + (f2 * self.d[k]).abs() * self.sv + (f1 * self.d[k]).abs()),
            exact: self.exact,
        }
    }
    pub fn recip(&self) -> Num {
        let x = self.v;
        self.unary(1.0 / x, -1.0 / (x * x), 2.0 / (x * x * x))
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
            let f1 = if n == 0 { 0.0 } else { p * x.powi(n - 1) };
            let f2 = if n <= 1 { 0.0 } else { p * (p - 1.0) * x.powi(n - 2) };
            return Some(self.unary(x.powi(n), f1, f2));
        }
        if x < 0.0 || (x == 0.0 && (p < 1.0 && self.d != [0.0; 3])) {
            return None;
        }
        if x == 0.0 {
            return Some(Num { v: 0.0, d: [0.0; 3], sv: 0.0, sd: [0.0; 3], exact: self.exact });
        }
        Some(self.unary(x.powf(p), p * x.powf(p - 1.0), p * (p - 1.0) * x.powf(p - 2.0)))
    }
    pub fn abs(&self) -> Option<Num> {
        if self.v == 0.0 {
            return (self.d == [0.0; 3]).then_some(*self);
        }
        let s = self.v.signum();
        Some(self.unary(self.v.abs(), s, 0.0))
    }
    /// |v| of a 2-vector (its norm); None at 0 with a nonzero derivative (a kink).
    pub fn norm(v: &[Num; 2]) -> Option<Num> {
        let n2 = v[0].mul(&v[0]).add(&v[1].mul(&v[1]));
        if n2.v == 0.0 {
            return (n2.d == [0.0; 3] && v[0].d == [0.0; 3] && v[1].d == [0.0; 3]).then_some(Num {
                v: 0.0,
                d: [0.0; 3],
                sv: 0.0,
                sd: [0.0; 3],
                exact: v[0].exact && v[1].exact,
            });
        }
        n2.powf(0.5)
    }
    pub fn is_finite(&self) -> bool {
        self.v.is_finite() && self.sv.is_finite() && self.d.iter().chain(&self.sd).all(|x| x.is_finite())
    }
}

/// A scalar or a spatial 2-vector (x, y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Val {
    S(Num),
    V([Num; 2]),
}

impl From<Num> for Val {
    fn from(n: Num) -> Val {
        Val::S(n)
    }
}

impl Val {
    pub fn shape_name(&self) -> &'static str {
        match self {
            Val::S(_) => "scalar",
            Val::V(_) => "vector",
        }
    }
    pub fn neg(&self) -> Val {
        match self {
            Val::S(a) => Val::S(a.neg()),
            Val::V(v) => Val::V([v[0].neg(), v[1].neg()]),
        }
    }
    pub fn add(&self, o: &Val) -> Result<Val, String> {
        match (self, o) {
            (Val::S(a), Val::S(b)) => Ok(Val::S(a.add(b))),
            (Val::V(a), Val::V(b)) => Ok(Val::V([a[0].add(&b[0]), a[1].add(&b[1])])),
            _ => Err(format!("a {} added to a {}", o.shape_name(), self.shape_name())),
        }
    }
    pub fn mul(&self, o: &Val) -> Result<Val, String> {
        match (self, o) {
            (Val::S(a), Val::S(b)) => Ok(Val::S(a.mul(b))),
            (Val::S(a), Val::V(v)) | (Val::V(v), Val::S(a)) => Ok(Val::V([v[0].mul(a), v[1].mul(a)])),
            _ => Err("two vectors side by side: a product of vectors needs `\\cdot`".into()),
        }
    }
    pub fn scale(&self, k: &Num) -> Val {
        match self {
            Val::S(a) => Val::S(a.mul(k)),
            Val::V(v) => Val::V([v[0].mul(k), v[1].mul(k)]),
        }
    }
    pub fn components(&self) -> Vec<&Num> {
        match self {
            Val::S(a) => vec![a],
            Val::V(v) => v.iter().collect(),
        }
    }
    pub fn is_finite(&self) -> bool {
        self.components().iter().all(|n| n.is_finite())
    }
}

/// |a − b| relative to the rounding scales of both, the largest over components; Err when
/// the shapes differ.
pub fn relative_residual(a: &Val, b: &Val) -> Result<f64, String> {
    let (x, y) = match (a, b) {
        (Val::S(p), Val::S(q)) => (vec![*p], vec![*q]),
        (Val::V(p), Val::V(q)) => (p.to_vec(), q.to_vec()),
        _ => return Err(format!("a {} set equal to a {}", b.shape_name(), a.shape_name())),
    };
    let mut worst = 0.0f64;
    for (p, q) in x.iter().zip(&y) {
        let diff = (p.v - q.v).abs();
        if diff == 0.0 {
            continue;
        }
        let scale = p.sv + q.sv;
        // Both sides exactly representable yet different: as far from holding as can be.
        worst = worst.max(if scale > 0.0 { diff / scale } else { f64::MAX });
    }
    Ok(worst)
}
