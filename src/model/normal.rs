//! The covariant unit normal of an isotherm, n_μ = ∂_μT / sqrt(|g^{μν} ∂_μT ∂_νT|), in the
//! Milne metric g = diag(1, −1, −1, −τ²); ∂_ηT = 0 (boost invariance), so only (τ, x, y)
//! enter and g^{μν}∂_μT∂_νT = (∂τT)² − (∂xT)² − (∂yT)². This is how production SPH codes
//! normalize it. Eqs. 307–308 as printed are read from the excerpt (`check::normal`).

use crate::error::NormalError;

/// Roundings in forming a square and summing three of them (≤ 3 ε/2 each, with margin):
/// a Minkowski square below this times the Euclidean one is zero to rounding.
pub const SQUARE_ROUNDING_ULPS: f64 = 8.0;

/// The unit normal and whether it is timelike (g^{μν} n_μ n_ν = +1) or spacelike (−1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitNormal {
    pub n: [f64; 3],
    pub timelike: bool,
}

/// `grad` = (∂τT, ∂xT, ∂yT); `grad_uncertainty` bounds each component's absolute error
/// (0 for exact input). The normal is undefined where |∂T| or the Minkowski square is zero
/// within that uncertainty.
pub fn covariant_unit_normal(grad: [f64; 3], grad_uncertainty: [f64; 3]) -> Result<UnitNormal, NormalError> {
    // n is unchanged by scaling ∂T, so it is formed from ∂T/2^k with 2^k near its largest
    // component (exact in binary, bit for bit the same n): no finite gradient's squares
    // overflow or underflow (a scene's units may put |∂T| anywhere in f64's range).
    let largest = grad.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
    if !(largest > 0.0) || !grad.iter().all(|g| g.is_finite()) {
        return Err(NormalError::GradientVanishes);
    }
    let k = largest.log2().floor() as i32;
    // In two factors: 2^-k alone is not an f64 for a subnormal gradient (k < -1022).
    let (f1, f2) = (2f64.powi(-(k / 2)), 2f64.powi(-(k - k / 2)));
    let (grad, grad_uncertainty) = (grad.map(|g| g * f1 * f2), grad_uncertainty.map(|u| u * f1 * f2));
    let euclid2: f64 = grad.iter().map(|g| g * g).sum();
    let unc2: f64 = grad_uncertainty.iter().map(|u| u * u).sum();
    if !(euclid2 > unc2) {
        return Err(NormalError::GradientVanishes);
    }
    let minkowski2 = grad[0] * grad[0] - grad[1] * grad[1] - grad[2] * grad[2];
    // First-order error of the Minkowski square: 2 Σ |g_k| δ_k, plus its own rounding.
    let slack = 2.0 * grad.iter().zip(grad_uncertainty).map(|(g, u)| g.abs() * u).sum::<f64>()
        + SQUARE_ROUNDING_ULPS * f64::EPSILON * euclid2;
    if minkowski2.abs() <= slack {
        return Err(NormalError::NullSurface { relative_square: minkowski2 / euclid2 });
    }
    let c = 1.0 / minkowski2.abs().sqrt();
    Ok(UnitNormal { n: grad.map(|g| c * g), timelike: minkowski2 > 0.0 })
}

/// g^{μν} a_μ b_ν in (τ, x, y).
pub fn minkowski_dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] - a[1] * b[1] - a[2] * b[2]
}
