//! Section VII: the normal vector, Eqs. 307–308, as printed.

use crate::error::NormalError;

/// Eqs. 307–308 as printed: (n_τ, n_x, n_y) = c (∂τT, ∂xT, −∂yT),
/// c = 1/sqrt((∂τT)² + (∂xT)² + (∂yT)²) (Euclidean, printed signs).
pub fn normal_as_printed(d_t: [f64; 3]) -> Result<[f64; 3], NormalError> {
    let norm2 = d_t[0] * d_t[0] + d_t[1] * d_t[1] + d_t[2] * d_t[2];
    if norm2 == 0.0 || !norm2.is_normal() {
        return Err(NormalError::GradientVanishes);
    }
    let c = 1.0 / norm2.sqrt(); // Eq. 308
    Ok([c * d_t[0], c * d_t[1], -c * d_t[2]]) // Eq. 307
}
