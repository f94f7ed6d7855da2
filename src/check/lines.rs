//! Evaluating a printed line at a sample, and its residual against the truth.

use crate::catalogue::Line;
use crate::catalogue::terms::{Ctx, Value};

/// A line, or an edited copy of one, with the gradient convention it is read under.
#[derive(Clone, Debug)]
pub struct Variant {
    pub line: Line,
    /// ∇W read as ∂/∂r_i (particle position) instead of ∂/∂r (field point).
    pub particle_gradient: bool,
}

/// Roundings in a printed line relative to the magnitudes of its products: a product of
/// ≤ 8 factors, a sum over ≤ 40 particles, and the reference's own rounding: 64 ε.
pub const CATALOGUE_ULPS: f64 = 64.0;

pub fn tolerance() -> f64 {
    CATALOGUE_ULPS * f64::EPSILON
}

/// The line's value and its rounding scale (the sum of its terms' scales).
pub fn eval(v: &Variant, ctx: &Ctx) -> (Value, f64) {
    let mut value: Option<Value> = None;
    let mut scale = 0.0;
    for t in &v.line.terms {
        let (tv, ts) = t.eval(ctx, v.particle_gradient);
        scale += ts;
        value = Some(match value {
            None => tv,
            Some(x) => x.add(tv),
        });
    }
    // Only a line without terms needs the truth, for its shape.
    (value.unwrap_or_else(|| v.line.truth.eval(ctx).0.zero_like()), scale)
}

/// |line − truth| relative to the rounding scale of both (0 where everything is 0).
pub fn relative_residual(v: &Variant, ctx: &Ctx) -> f64 {
    let (value, scale) = eval(v, ctx);
    let (truth, truth_scale) = v.line.truth.eval(ctx);
    relative(&value, &truth, scale + truth_scale)
}

/// |a − b| relative to `scale`.
pub fn relative(a: &Value, b: &Value, scale: f64) -> f64 {
    let diff = a.sub(b).norm_inf();
    if diff == 0.0 {
        0.0
    } else if scale > 0.0 {
        diff / scale
    } else {
        f64::INFINITY
    }
}

/// The absolute residual |line − truth| (for the γ profile of Appendix A).
pub fn absolute_residual(v: &Variant, ctx: &Ctx) -> f64 {
    let (value, _) = eval(v, ctx);
    let (truth, _) = v.line.truth.eval(ctx);
    value.sub(&truth).norm_inf()
}

/// Line k against line k − 1, relative to both scales.
pub fn relative_step(prev: &Variant, next: &Variant, ctx: &Ctx) -> f64 {
    let (a, sa) = eval(prev, ctx);
    let (b, sb) = eval(next, ctx);
    relative(&a, &b, sa + sb)
}
