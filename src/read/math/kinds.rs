//! The kinds of symbol a notation can declare, from the model's fixed menu: what an index
//! ranges over, the functions, the tensors. Both the notation (which declares them) and the
//! expression tree (which carries them) name these; neither owns them.

use serde::Deserialize;

/// What an index of index notation on the fields ranges over, as the notation says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IndexRange {
    Spacetime,
    Spatial,
    /// One coordinate's component (τ, x, y, η: 0–3).
    Component(usize),
}

/// The functions the model offers a notation to name: the menu is fixed (the kernel, the
/// natural logarithm and the exponential).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Function {
    /// The SPH kernel W of a separation's norm.
    Kernel,
    /// ln x, x > 0.
    Ln,
    /// e^x.
    Exp,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TensorKind {
    /// g, in any index positions: g_{μν}, g^{μν}, δ mixed.
    Metric,
    /// u^μ, the sampled unit timelike 4-velocity.
    Velocity,
    /// Defined by its `definitions`.
    Defined,
    /// δ^μ_ν, the Kronecker delta (one index up, one down).
    Kronecker,
    /// Γ^λ_{μν}, the Christoffel symbols of the metric at the field point, computed from the
    /// metric's derivatives (on the fields only: a sampled metric has no derivatives).
    Christoffel,
}
