//! The tolerance every verdict uses, and the transcribed Appendix A lines' residuals.

use crate::catalogue::Line;
use crate::catalogue::appendix_a::AppCtx;
use crate::catalogue::terms::Value;

/// Roundings in a printed line relative to the magnitudes of its products: a product of
/// ≤ 8 factors, a sum over ≤ 40 particles, and the reference's own rounding: 64 ε.
pub const CATALOGUE_ULPS: f64 = 64.0;

pub fn tolerance() -> f64 {
    CATALOGUE_ULPS * f64::EPSILON
}

/// The line's value and its rounding scale (the sum of its terms' scales).
pub fn eval(line: &Line, ctx: &AppCtx) -> (Value, f64) {
    let mut value: Option<Value> = None;
    let mut scale = 0.0;
    for t in &line.terms {
        let (tv, ts) = t.eval(ctx);
        scale += ts;
        value = Some(match value {
            None => tv,
            Some(x) => x.add(tv),
        });
    }
    (value.unwrap_or_else(|| line.truth.eval(ctx).0.zero_like()), scale)
}

/// |line − truth| relative to the rounding scale of both (0 where everything is 0).
pub fn relative_residual(line: &Line, ctx: &AppCtx) -> f64 {
    let (value, scale) = eval(line, ctx);
    let (truth, truth_scale) = line.truth.eval(ctx);
    relative(&value, &truth, scale + truth_scale)
}

pub fn relative(a: &Value, b: &Value, scale: f64) -> f64 {
    let diff = a.sub(b).norm_inf();
    if diff == 0.0 {
        0.0
    } else if scale > 0.0 {
        diff / scale
    } else {
        f64::MAX
    }
}

pub fn absolute_residual(line: &Line, ctx: &AppCtx) -> f64 {
    let (value, _) = eval(line, ctx);
    let (truth, _) = line.truth.eval(ctx);
    value.sub(&truth).norm_inf()
}

/// Line k against line k − 1, relative to both scales.
pub fn relative_step(prev: &Line, next: &Line, ctx: &AppCtx) -> f64 {
    let (a, sa) = eval(prev, ctx);
    let (b, sb) = eval(next, ctx);
    relative(&a, &b, sa + sb)
}
