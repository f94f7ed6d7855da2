//! The excerpt's equations, each implemented as printed, term by term.
pub mod normal_vector;
