//! The model the formulas talk about: kernel, scene, EOS and the SPH fields.
pub mod columns;
pub mod eos;
pub mod fields;
pub mod flow;
pub mod gubser;
pub mod kernel;
pub mod neighbours;
pub mod normal;
pub mod random;
pub mod scene;
pub mod scene_file;

pub use eos::{Conformal, Eos, EquationOfState};
pub use fields::{FIELD_NAMES, FieldGradients, Fields, OwnDensities, fields, fields_with, own_density};
pub use kernel::CubicSpline2D;
pub use scene::{Particle, Scene};

/// A number the field definitions can be written over: f64 itself, or any num-dual type
/// built on f64 (`DualNum<Primitive = f64>`), so one definition yields values or derivatives.
pub trait DualF64: num_dual::DualNum<Primitive = f64> + Copy {}
impl<T: num_dual::DualNum<Primitive = f64> + Copy> DualF64 for T {}
