//! The report in its forms: text for a terminal, JSON, CI annotations and JUnit, one HTML
//! page (its mathematics as MathML), and the derivations/ records.
pub mod ci;
pub mod derivations;
pub mod html;
pub mod json;
pub mod mathml;
pub mod text;
pub mod view;

pub use crate::check::findings::sci;
