//! The pieces Appendix A's transcribed lines are made of: a term is a function of (g, u)
//! with its rounding scale. (Sections VII–VIII are read from the printed text instead; this
//! remains for the appendix until tensor index notation is read.)

use super::appendix_a::AppCtx;
use nalgebra::DMatrix;

/// A value a term can take: a scalar, or a tensor laid out as a matrix (4×4, or 16×16 for
/// the rank-4 projector).
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    S(f64),
    M(DMatrix<f64>),
}

/// A term of Appendix A, computed from (g, u): value and rounding scale.
pub type AppFn = fn(&AppCtx) -> (Value, f64);

impl Value {
    pub fn zero_like(&self) -> Value {
        match self {
            Value::S(_) => Value::S(0.0),
            Value::M(m) => Value::M(DMatrix::zeros(m.nrows(), m.ncols())),
        }
    }

    pub fn scale(&self, k: f64) -> Value {
        match self {
            Value::S(a) => Value::S(k * a),
            Value::M(m) => Value::M(m * k),
        }
    }

    pub fn sub(&self, o: &Value) -> Value {
        self.clone().add(o.scale(-1.0))
    }

    pub fn add(self, o: Value) -> Value {
        match (self, o) {
            (Value::S(a), Value::S(b)) => Value::S(a + b),
            (Value::M(a), Value::M(b)) => Value::M(a + b),
            _ => panic!("catalogue bug: sum of values of different shapes"),
        }
    }

    /// Largest absolute component.
    pub fn norm_inf(&self) -> f64 {
        match self {
            Value::S(a) => a.abs(),
            Value::M(m) => m.amax(),
        }
    }
}

/// One transcribed term: sign × f(g, u).
#[derive(Clone, Debug)]
pub struct Term {
    pub sign: f64,
    pub app: AppFn,
    /// The term as printed, without its sign.
    pub latex: String,
}

pub fn app_term(sign: f64, f: AppFn, latex: &str) -> Term {
    Term { sign, app: f, latex: latex.to_string() }
}

impl Term {
    pub fn eval(&self, ctx: &AppCtx) -> (Value, f64) {
        let (v, s) = (self.app)(ctx);
        (v.scale(self.sign), s)
    }
}
