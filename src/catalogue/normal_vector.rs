//! Section VII: the normal vector, Eqs. 307–308, as printed.

use super::{Check, Domain, Entry, Group};
use crate::error::NormalError;

/// Eqs. 307–308 as printed: (n_τ, n_x, n_y) = c (∂τT, ∂xT, −∂yT),
/// c = 1/sqrt((∂τT)² + (∂xT)² + (∂yT)²) (Euclidean, printed signs).
pub fn normal_as_printed(d_t: [f64; 3]) -> Result<[f64; 3], NormalError> {
    normal_with_signs(d_t, PRINTED_SIGNS)
}

/// The signs Eq. 307 prints in front of c ∂_μT, for (n_τ, n_x, n_y).
pub const PRINTED_SIGNS: [f64; 3] = [1.0, 1.0, -1.0];

/// Eq. 307 with the given component signs (the diagnosis flips them one at a time).
pub fn normal_with_signs(d_t: [f64; 3], signs: [f64; 3]) -> Result<[f64; 3], NormalError> {
    let norm2 = d_t[0] * d_t[0] + d_t[1] * d_t[1] + d_t[2] * d_t[2];
    if norm2 == 0.0 || !norm2.is_normal() {
        return Err(NormalError::GradientVanishes);
    }
    let c = 1.0 / norm2.sqrt(); // Eq. 308
    Ok([0, 1, 2].map(|k| signs[k] * c * d_t[k])) // Eq. 307
}

pub const LATEX_307: &str = r"(n_\tau)_\alpha = c_\alpha \frac{\partial T_\alpha}{\partial \tau},\quad (n_x)_\alpha = c_\alpha \frac{\partial T_\alpha}{\partial x},\quad (n_y)_\alpha = -c_\alpha \frac{\partial T_\alpha}{\partial y}";
pub const LATEX_308: &str = r"c_\alpha = \frac{1}{\sqrt{\left(\frac{\partial T_\alpha}{\partial \tau}\right)^2 + \left(\frac{\partial T_\alpha}{\partial x}\right)^2 + \left(\frac{\partial T_\alpha}{\partial y}\right)^2}}";

/// The printed component lines of Eq. 307, for reporting where an error enters.
pub const COMPONENT_LATEX: [&str; 3] = [
    r"(n_\tau)_\alpha = c_\alpha \frac{\partial T_\alpha}{\partial \tau}",
    r"(n_x)_\alpha = c_\alpha \frac{\partial T_\alpha}{\partial x}",
    r"(n_y)_\alpha = -c_\alpha \frac{\partial T_\alpha}{\partial y}",
];

pub fn entries() -> Vec<Entry> {
    vec![
        Entry {
            id: "307",
            numbered: true,
            group: Group::NormalVector,
            latex: LATEX_307,
            claim: "n is the normal of the isotherm T = const through the point (the freeze-out hypersurface).",
            reading: "The printed components carry lower indices, so the covariant reading n_μ is the printed one; the contravariant reading n^μ is checked beside it. Decided from properties, not from an assumed answer: n must be orthogonal to every tangent t of the isotherm (t^μ ∂_μT = 0), as n_μ t^μ = 0 (covariant) or g_μν n^μ t^ν = 0 (contravariant), and rotating the whole scene about the origin must rotate (n_x, n_y) with it and leave n_τ unchanged.",
            domain: Domain::Bulk,
            check: Check::NormalProperties,
            alternatives: Vec::new(),
        },
        Entry {
            id: "308",
            numbered: true,
            group: Group::NormalVector,
            latex: LATEX_308,
            claim: "c normalizes the vector of Eq. 307.",
            reading: "Normalized in the Euclidean sense, as printed: Σ_μ n_μ² = 1. This is not the Minkowski normalization |g^{μν} n_μ n_ν| = 1 of a covariant unit normal; the report gives the size of that difference.",
            domain: Domain::Bulk,
            check: Check::Normalization,
            alternatives: Vec::new(),
        },
    ]
}
